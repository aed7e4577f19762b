//! Criterion benchmarks of one controller step (`armgen::Controller::step`: the law, its
//! regressor and, for the adaptive laws, the estimate update) for the two-link DCAL, the two-link
//! Slotine-Li and the PUMA 560 Slotine-Li, with the generated computed torque of the same arm as
//! the reference in the same run (a step that is mostly one inverse-dynamics call).
//!
//! `cargo bench -p armgen-tests --bench controllers`; results in `docs/performance.md`. The steps
//! allocate nothing (`tests/tests/no_alloc.rs` counts heap allocations of every generated step).
//!
//! States and desired samples are drawn once from a fixed-seed ChaCha generator inside the arm's
//! region and cycled (64 of each), so the branch predictor cannot learn one input and nothing is
//! constant-folded.

use std::hint::black_box;
use std::time::Duration;

use armgen::{Controller, Desired, State};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::SVector;
use rand::{Rng, SeedableRng};

/// 64 (state, desired) pairs of an `N`-joint arm with joint ranges `q`.
fn samples<const N: usize>(q: &[[f64; 2]], seed: u64) -> Vec<(State<N>, Desired<N>)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut v = |lo: f64, hi: f64| SVector::<f64, N>::from_fn(|_, _| rng.random_range(lo..=hi));
    let mut out = Vec::new();
    for _ in 0..64 {
        let mut pos = v(0.0, 1.0);
        for (i, p) in pos.iter_mut().enumerate() {
            *p = q[i][0] + *p * (q[i][1] - q[i][0]);
        }
        let state = State {
            q: pos,
            qd: v(-2.0, 2.0),
        };
        let desired = Desired {
            q: pos + v(-0.05, 0.05),
            qd: v(-2.0, 2.0),
            qdd: v(-5.0, 5.0),
            qddd: v(-10.0, 10.0),
            qdddd: v(-20.0, 20.0),
        };
        out.push((state, desired));
    }
    out
}

/// Benchmarks `c.step` over the cycled samples.
fn bench_step<const N: usize>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    c: &mut impl Controller<N>,
    s: &[(State<N>, Desired<N>)],
) {
    let mut k = 0usize;
    g.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % s.len();
            let (state, desired) = &s[k];
            c.step(
                black_box(k as f64 * 1e-3),
                1e-3,
                black_box(state),
                black_box(desired),
            )
        })
    });
}

fn two_link(c: &mut Criterion) {
    use armgen_arms::two_link as a;
    let s = samples::<{ a::DOF }>(&[[-3.1, 3.1], [-3.1, 3.1]], 0x5EED_0002);
    let theta = SVector::from(a::THETA_NOMINAL);
    let mut g = c.benchmark_group("two_link");
    // Gains of the report examples (any positive values exercise the same code).
    let mut ct = a::controllers::ComputedTorque::new(
        a::controllers::computed_torque::Gains::from_fn(|n, i, j| match n {
            "kp" if i == j => 100.0,
            "kv" if i == j => 20.0,
            _ => 0.0,
        }),
        theta,
    );
    bench_step(&mut g, "computed_torque", &mut ct, &s);
    let mut dcal = a::controllers::Dcal::new(
        a::controllers::dcal::Gains::from_fn(|n, i, j| match n {
            "kv" if i == j => 1000.0,
            "kp" if i == j => 200.0,
            "ka" => 10.0,
            "gamma" if i == j => 5.0,
            _ => 0.0,
        }),
        theta,
    );
    bench_step(&mut g, "dcal", &mut dcal, &s);
    let mut sl = a::controllers::SlotineLi::new(
        a::controllers::slotine_li::Gains::from_fn(|n, i, j| match n {
            "kv" if i == j => 20.0,
            "lambda" if i == j => 5.0,
            "gamma" if i == j => 10.0,
            _ => 0.0,
        }),
        theta,
    );
    bench_step(&mut g, "slotine_li", &mut sl, &s);
    g.finish();
}

fn puma560(c: &mut Criterion) {
    use armgen_arms::puma560 as a;
    let s = samples::<{ a::DOF }>(&[[-2.7, 2.7]; 6], 0x5EED_0006);
    let theta = SVector::from(a::THETA_NOMINAL);
    let mut g = c.benchmark_group("puma560");
    let mut ct = a::controllers::ComputedTorque::new(
        a::controllers::computed_torque::Gains::from_fn(|n, i, j| match n {
            "kp" if i == j => 100.0,
            "kv" if i == j => 20.0,
            _ => 0.0,
        }),
        theta,
    );
    bench_step(&mut g, "computed_torque", &mut ct, &s);
    let mut sl = a::controllers::SlotineLi::new(
        a::controllers::slotine_li::Gains::from_fn(|n, i, j| match n {
            "kv" if i == j => 20.0,
            "lambda" if i == j => 5.0,
            "gamma" if i == j => 10.0,
            _ => 0.0,
        }),
        theta,
    );
    bench_step(&mut g, "slotine_li", &mut sl, &s);
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(50)
}

criterion_group! {
    name = benches;
    config = config();
    targets = two_link, puma560
}
criterion_main!(benches);

//! Criterion benchmarks: the generated straight-line dynamics of `armgen-arms` against the plain
//! numeric spatial-algebra RNEA/CRBA of [`armgen_tests::oracle::NumericModel`], side by side in one
//! run, for the two-link arm, the PUMA 560 and the Panda.
//!
//! `cargo bench -p armgen-tests --bench dynamics` (about a minute and a half); results and their
//! comparison with the Pinocchio targets of DESIGN §7 are in `docs/performance.md`.
//!
//! Inputs are drawn once from a fixed-seed ChaCha state inside the arm's operating region (θ
//! nominal) and passed through `black_box` on every call, so nothing is constant-folded.

use std::hint::black_box;
use std::time::Duration;

use armgen_tests::oracle::NumericModel;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, SVector};
use rand::{Rng, SeedableRng};

fn load(rel: &str) -> armgen_gen::model::Arm {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../generated/src")
        .join(rel);
    armgen_gen::describe::load(&path)
        .unwrap_or_else(|d| panic!("{d}"))
        .0
}

macro_rules! bench_arm {
    ($fn_name:ident, $arm:ident, $file:expr) => {
        fn $fn_name(c: &mut Criterion) {
            use armgen_arms::$arm as gen;
            const N: usize = gen::DOF;
            type V = SVector<f64, N>;
            let arm = load($file);
            assert_eq!(
                arm.dof(),
                N,
                "{}: description and generated code disagree",
                $file
            );
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5EED_0000 + N as u64);
            let q = V::from_fn(|i, _| {
                let [lo, hi] = arm.region.q[i];
                rng.random_range(lo..=hi)
            });
            let qd = V::from_fn(|_, _| rng.random_range(-2.0..=2.0));
            let qdd = V::from_fn(|_, _| rng.random_range(-5.0..=5.0));
            let v = V::from_fn(|_, _| rng.random_range(-2.0..=2.0));
            let theta = SVector::<f64, { gen::PARAMS }>::from(gen::THETA_NOMINAL);

            let mut g = c.benchmark_group(stringify!($arm));
            // Generated code.
            g.bench_function("ours/inverse_dynamics", |b| {
                b.iter(|| {
                    gen::inverse_dynamics(
                        black_box(&q),
                        black_box(&qd),
                        black_box(&qdd),
                        black_box(&theta),
                    )
                })
            });
            g.bench_function("ours/mass_matrix", |b| {
                b.iter(|| gen::mass_matrix(black_box(&q), black_box(&theta)))
            });
            g.bench_function("ours/coriolis_matrix", |b| {
                b.iter(|| gen::coriolis_matrix(black_box(&q), black_box(&qd), black_box(&theta)))
            });
            g.bench_function("ours/gravity", |b| {
                b.iter(|| gen::gravity(black_box(&q), black_box(&theta)))
            });
            g.bench_function("ours/regressor", |b| {
                b.iter(|| gen::regressor(black_box(&q), black_box(&qd), black_box(&qdd)))
            });
            g.bench_function("ours/regressor_sl", |b| {
                b.iter(|| {
                    gen::regressor_sl(
                        black_box(&q),
                        black_box(&qd),
                        black_box(&v),
                        black_box(&qdd),
                    )
                })
            });

            // Numeric baseline: θ folded in once, scratch preallocated (rnea/crba/gravity do not
            // allocate; coriolis_matrix allocates its result and temporaries).
            let mut model = NumericModel::new(&arm, &theta.as_slice()[..arm.params.len()]);
            let (qs, qds, qdds) = (
                q.as_slice().to_vec(),
                qd.as_slice().to_vec(),
                qdd.as_slice().to_vec(),
            );
            let mut tau = vec![0.0; N];
            let mut m = DMatrix::zeros(N, N);
            g.bench_function("numeric/rnea", |b| {
                b.iter(|| {
                    model.rnea(
                        black_box(&qs),
                        black_box(&qds),
                        black_box(&qdds),
                        black_box(&mut tau),
                    );
                })
            });
            g.bench_function("numeric/crba", |b| {
                b.iter(|| model.crba(black_box(&qs), black_box(&mut m)))
            });
            g.bench_function("numeric/coriolis_matrix", |b| {
                b.iter(|| model.coriolis_matrix(black_box(&qs), black_box(&qds)))
            });
            g.bench_function("numeric/gravity_torque", |b| {
                b.iter(|| model.gravity_torque(black_box(&qs), black_box(&mut tau)))
            });
            g.finish();
        }
    };
}

bench_arm!(two_link, two_link, "two_link/arm.toml");
bench_arm!(puma560, puma560, "puma560/arm.toml");
bench_arm!(panda, panda, "panda/arm.urdf");

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(50)
}

criterion_group! {
    name = benches;
    config = config();
    targets = two_link, puma560, panda
}
criterion_main!(benches);

//! End-to-end tests of the bounds against independent truths: closed forms minimised finely by
//! plain numerics, and grids.

use super::*;
use armgen_gen::sym::Graph;
use std::f64::consts::PI;
use std::path::PathBuf;

const M1: f64 = 0.8;
const M2: f64 = 2.3;

/// The two-link arm's mass matrix entries at cos q2 = c (a1 = a2 = 1).
fn two_link_m(c: f64) -> [f64; 3] {
    let (a1, a2) = (1.0, 1.0);
    let m11 = (M1 + M2) * a1 * a1 + M2 * a2 * a2 + 2.0 * M2 * a1 * a2 * c;
    let m12 = M2 * a2 * a2 + M2 * a1 * a2 * c;
    let m22 = M2 * a2 * a2;
    [m11, m12, m22]
}

/// Closed-form eigenvalues of the symmetric 2×2 [[a, b], [b, d]].
fn eig2([a, b, d]: [f64; 3]) -> (f64, f64) {
    let mean = 0.5 * (a + d);
    let r = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    (mean - r, mean + r)
}

/// Minimises `f` over [lo, hi] by a fine grid and golden-section refinement around the best node.
fn fine_min(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 200_000;
    let h = (hi - lo) / n as f64;
    let (mut best_x, mut best) = (lo, f(lo));
    for i in 1..=n {
        let x = lo + i as f64 * h;
        let v = f(x);
        if v < best {
            (best_x, best) = (x, v);
        }
    }
    let (mut a, mut b) = ((best_x - h).max(lo), (best_x + h).min(hi));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if f(x1) < f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    best.min(f(0.5 * (a + b)))
}

/// The independent truths μ1 = min λ_min, μ2 = max λ_max over q2 ∈ [−π, π].
fn two_link_truth() -> (f64, f64) {
    let mu1 = fine_min(|q| eig2(two_link_m(q.cos())).0, -PI, PI);
    let mu2 = -fine_min(|q| -eig2(two_link_m(q.cos())).1, -PI, PI);
    (mu1, mu2)
}

/// M(q) of the two-link arm built directly in sym from the closed form.
fn two_link_graph() -> (Graph, Vec<Ex>) {
    let mut g = Graph::new();
    let c2 = g.cos_q(1);
    let (a1, a2) = (1.0, 1.0);
    let k11 = g.constant((M1 + M2) * a1 * a1 + M2 * a2 * a2);
    let k2 = g.constant(2.0 * M2 * a1 * a2);
    let t = g.mul(k2, c2);
    let m11 = g.add(k11, t);
    let k12 = g.constant(M2 * a2 * a2);
    let h = g.constant(M2 * a1 * a2);
    let t = g.mul(h, c2);
    let m12 = g.add(k12, t);
    let m22 = g.constant(M2 * a2 * a2);
    (g, vec![m11, m12, m12, m22])
}

fn full_turn(n: usize) -> VarBox {
    let mut b = VarBox::zeros(n, 0);
    b.q = vec![Interval::new(-PI, PI); n];
    b
}

fn check_enclosure(name: &str, b: &Bound, truth: f64, max_gap: f64) {
    println!(
        "{name}: certified [{:.9}, {:.9}] gap {:.3e} sampled [{:.9}, {:.9}] boxes {} truth {truth:.9}",
        b.certified[0], b.certified[1], b.gap, b.sampled[0], b.sampled[1], b.boxes_explored
    );
    assert!(
        b.certified[0] <= truth && truth <= b.certified[1],
        "{name}: {:?} ∌ {truth}",
        b.certified
    );
    assert!(b.gap < max_gap, "{name}: gap {}", b.gap);
    let gap_hi = (b.certified[1] - b.certified[0]) / b.certified[1].abs();
    assert!(gap_hi < max_gap, "{name}: (hi − lo)/|hi| = {gap_hi}");
}

#[test]
fn two_link_closed_form_eigenvalue_bounds() {
    let (g, m) = two_link_graph();
    let (mu1_true, mu2_true) = two_link_truth();
    let opts = Options {
        gap: 0.005,
        ..Options::default()
    };
    let (mu1, mu2) = bound_eigs_sym(&g, &m, &full_turn(2), &opts).unwrap();
    check_enclosure("mu1", &mu1, mu1_true, 0.02);
    check_enclosure("mu2", &mu2, mu2_true, 0.02);
    assert!(mu1.converged && mu2.converged);
    assert!(mu1.certified[0] > 0.0);
    // The sampled estimate sits above the certified lower bound of an infimum and is close.
    assert!(
        mu1.estimate() >= mu1.certified[0] && (mu1.estimate() - mu1_true).abs() < 0.02 * mu1_true
    );
    let minv = inverse_norm(&mu1);
    assert!(minv.certified[0] <= 1.0 / mu1_true && 1.0 / mu1_true <= minv.certified[1]);
    // The serialized form carries every number.
    let json = serde_json::to_string(&mu1).unwrap();
    assert!(json.contains("\"certified\"") && json.contains("\"method\""));
}

#[test]
fn tight_gap_and_budget_stop() {
    let (g, m) = two_link_graph();
    let (mu1_true, _) = two_link_truth();
    let opts = Options {
        gap: 1e-6,
        ..Options::default()
    };
    let (mu1, _) = bound_eigs_sym(&g, &m, &full_turn(2), &opts).unwrap();
    check_enclosure("mu1 tight", &mu1, mu1_true, 1e-6);
    // A tiny budget still gives a valid, wider enclosure.
    let opts = Options {
        gap: 1e-9,
        max_boxes: 3,
        vertex_dims: 0,
        ..Options::default()
    };
    let (mu1, mu2) = bound_eigs_sym(&g, &m, &full_turn(2), &opts).unwrap();
    assert!(!mu1.converged);
    assert!(mu1.certified[0] <= mu1_true && mu1_true <= mu1.certified[1]);
    assert!(mu2.certified[0] <= two_link_truth().1 && two_link_truth().1 <= mu2.certified[1]);
}

#[test]
fn scalar_expression_extrema() {
    // f = sin(q0)·cos(q1) + 0.3·q2² − q2·θ0 over a box; truth by a grid (f is smooth).
    let mut g = Graph::new();
    let s0 = g.sin_q(0);
    let c1 = g.cos_q(1);
    let q2 = g.var(Var::Q(2));
    let th = g.var(Var::Theta(0));
    let a = g.mul(s0, c1);
    let k = g.constant(0.3);
    let q22 = g.mul(q2, q2);
    let b = g.mul(k, q22);
    let c = g.mul(q2, th);
    let f = g.add(a, b);
    let f = g.sub(f, c);
    let mut region = VarBox::zeros(3, 1);
    region.q = vec![
        Interval::new(-0.4, 2.1),
        Interval::new(0.3, 2.9),
        Interval::new(-1.0, 1.5),
    ];
    region.theta = vec![Interval::new(0.5, 0.7)];
    let eval = |x: [f64; 4]| x[0].sin() * x[1].cos() + 0.3 * x[2] * x[2] - x[2] * x[3];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let steps = 40;
    for i in 0..=steps {
        for j in 0..=steps {
            for k in 0..=steps {
                for l in 0..=2 {
                    let t = |iv: Interval, s: usize, n: usize| {
                        iv.lo() + (iv.hi() - iv.lo()) * s as f64 / n as f64
                    };
                    let v = eval([
                        t(region.q[0], i, steps),
                        t(region.q[1], j, steps),
                        t(region.q[2], k, steps),
                        t(region.theta[0], l, 2),
                    ]);
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
    }
    let opts = Options {
        gap: 1e-4,
        ..Options::default()
    };
    let min = bound_expr(&g, f, &region, Sense::Min, &opts).unwrap();
    let max = bound_expr(&g, f, &region, Sense::Max, &opts).unwrap();
    println!("min {:?}\nmax {:?}\ngrid [{lo}, {hi}]", min, max);
    // The grid value is ≥ the true inf, so only the certified lower end must be below it; the
    // upper end is a certified value at a point, so it is ≥ the true inf (no grid check).
    assert!(min.certified[0] <= lo && min.certified[1] <= lo + 1e-3);
    assert!(max.certified[1] >= hi && max.certified[0] >= hi - 1e-3);
    assert!(min.converged && max.converged && min.gap <= 1e-4 && max.gap <= 1e-4);
    assert_eq!(min.witness.len(), 4);
}

/// C(q, q̇) of the two-link arm: h = m2 a1 a2, C = h s2 [[−q̇2, −(q̇1 + q̇2)], [q̇1, 0]].
fn two_link_coriolis(g: &mut Graph) -> Vec<Ex> {
    let s2 = g.sin_q(1);
    let h = g.constant(M2);
    let hs = g.mul(h, s2);
    let qd1 = g.var(Var::Qd(0));
    let qd2 = g.var(Var::Qd(1));
    let c11 = g.mul(hs, qd2);
    let c11 = g.neg(c11);
    let sum = g.add(qd1, qd2);
    let c12 = g.mul(hs, sum);
    let c12 = g.neg(c12);
    let c21 = g.mul(hs, qd1);
    let z = g.zero();
    vec![c11, c12, c21, z]
}

/// max over unit x, y of ‖C(q2 = π/2, x) y‖ for the two-link C, by brute force over angles
/// (a lower estimate, within ~1e-7 relative of the maximum).
fn two_link_zeta_best() -> f64 {
    let mut best = 0.0f64;
    let steps = 2000;
    for i in 0..steps {
        let a = PI * i as f64 / steps as f64;
        let (x1, x2) = (a.cos(), a.sin());
        // C(x) = M2 [[−x2, −x1 − x2], [x1, 0]]: its spectral norm.
        let m = nalgebra::Matrix2::new(-x2, -x1 - x2, x1, 0.0) * M2;
        best = best.max(m.singular_values().max());
    }
    best
}

#[test]
fn coriolis_constant_of_two_link() {
    let mut g = Graph::new();
    let c = two_link_coriolis(&mut g);
    let opts = Options {
        gap: 1e-3,
        ..Options::default()
    };
    let z = bound_coriolis(&g, &c, &full_turn(2), &opts).unwrap();
    // φ = h |s2| √(‖C̃₁‖² + ‖C̃₂‖²) = h √(1 + φ₂²) with ‖[[−1, −1], [0, 0]]‖ = √2: h√3.
    let phi = M2 * 3f64.sqrt();
    let best = two_link_zeta_best();
    println!("zeta_c {z:?}\nphi sup {phi}, best constant {best}");
    assert!(z.certified[1] >= phi && z.certified[1] <= phi * 1.001);
    assert!(z.certified[0] <= best * (1.0 + 1e-6) && z.certified[0] >= best * 0.999);
    assert!(z.sampled[1] <= best * (1.0 + 1e-6));

    // A velocity sign inside C is refused.
    let qd = g.var(Var::Qd(0));
    let s = g.sign(qd);
    let bad = vec![s, c[1], c[2], c[3]];
    assert!(matches!(
        bound_coriolis(&g, &bad, &full_turn(2), &opts),
        Err(BoundsError::NotLinear(_))
    ));
    let q = g.mul(qd, qd);
    let bad = vec![q, c[1], c[2], c[3]];
    assert!(matches!(
        bound_coriolis(&g, &bad, &full_turn(2), &opts),
        Err(BoundsError::NotLinear(_))
    ));
}

#[test]
fn vector_norm_matches_grid() {
    // G(q) of the two-link arm, g = 9.8: G1 = (m1 + m2) g c1 + m2 g c12, G2 = m2 g c12, with
    // c12 = c1 c2 − s1 s2.
    let mut g = Graph::new();
    let (s1, c1, s2, c2) = (g.sin_q(0), g.cos_q(0), g.sin_q(1), g.cos_q(1));
    let a = g.mul(c1, c2);
    let b = g.mul(s1, s2);
    let c12 = g.sub(a, b);
    let k1 = g.constant((M1 + M2) * 9.8);
    let k2 = g.constant(M2 * 9.8);
    let t1 = g.mul(k1, c1);
    let t2 = g.mul(k2, c12);
    let g1 = g.add(t1, t2);
    let g2 = t2;
    let opts = Options {
        gap: 1e-4,
        ..Options::default()
    };
    let b = bound_matrix_norm(&g, &[g1, g2], 2, 1, &full_turn(2), &opts).unwrap();
    let mut best = 0.0f64;
    let steps = 600;
    for i in 0..=steps {
        for j in 0..=steps {
            let (q1, q2) = (
                -PI + 2.0 * PI * i as f64 / steps as f64,
                -PI + 2.0 * PI * j as f64 / steps as f64,
            );
            let c12 = (q1 + q2).cos();
            let v = (((M1 + M2) * 9.8 * q1.cos() + M2 * 9.8 * c12).powi(2)
                + (M2 * 9.8 * c12).powi(2))
            .sqrt();
            best = best.max(v);
        }
    }
    println!("g_max {b:?} grid {best}");
    assert!(b.certified[1] >= best && b.certified[0] <= best * (1.0 + 1e-6));
    assert!(b.converged && b.gap <= 1e-4);
    assert!(matches!(
        bound_matrix_norm(&g, &[g1, g2], 3, 1, &full_turn(2), &opts),
        Err(BoundsError::Shape(_))
    ));
    let mut empty = full_turn(1);
    empty.q.truncate(1);
    assert_eq!(
        bound_matrix_norm(&g, &[g1, g2], 2, 1, &empty, &opts),
        Err(BoundsError::MissingVar(Var::Q(1)))
    );
}

fn bundled(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../generated/src")
        .join(name)
        .join("arm.toml")
}

#[test]
fn two_link_through_the_dynamics() {
    let (arm, _) = armgen_gen::describe::load(&bundled("two_link")).unwrap();
    assert_eq!(arm.theta_nominal(), vec![M1, M2]);
    let dynamics = armgen_gen::dynamics::derive(&arm);
    let opts = ModelBoundsOptions {
        bounds: Options {
            gap: 0.005,
            ..Options::default()
        },
        theta: ThetaRange::Nominal,
    };
    let mb = arm_bounds(&dynamics, &arm, &opts).unwrap();
    let (mu1_true, mu2_true) = two_link_truth();
    check_enclosure("mu1 (dynamics)", &mb.mu1, mu1_true, 0.02);
    check_enclosure("mu2 (dynamics)", &mb.mu2, mu2_true, 0.02);
    let phi = M2 * 3f64.sqrt();
    assert!(
        mb.zeta_c.certified[1] >= phi && mb.zeta_c.certified[1] <= phi * 1.02,
        "{:?}",
        mb.zeta_c
    );
    assert!(
        mb.zeta_c.certified[0] <= two_link_zeta_best() * (1.0 + 1e-6),
        "{:?} vs {}",
        mb.zeta_c,
        two_link_zeta_best()
    );
    // sup ‖G‖ = g·‖((m1 + m2) c1 + m2 c12, m2 c12)‖, attained at q = 0: g·√((m1 + 2 m2)² + m2²).
    let g_true = 9.8 * ((M1 + 2.0 * M2).powi(2) + M2 * M2).sqrt();
    assert!(
        mb.g_max.certified[0] <= g_true && g_true <= mb.g_max.certified[1],
        "{:?}",
        mb.g_max
    );
    assert!(mb.g_max.gap < 0.02);
    println!("{}", serde_json::to_string_pretty(&mb).unwrap());

    // With the masses uncertain, μ1 can only go down and μ2 up.
    let opts = ModelBoundsOptions {
        theta: ThetaRange::Uncertain,
        ..opts
    };
    let mu = arm_bounds(&dynamics, &arm, &opts).unwrap();
    assert!(
        mu.mu1.certified[0] <= mb.mu1.certified[0] && mu.mu2.certified[1] >= mb.mu2.certified[1]
    );
    assert!(
        mu.mu1.certified[0] > 0.0 && mu.mu1.gap < 0.02 && mu.mu2.gap < 0.02,
        "{:?}",
        (mu.mu1, mu.mu2)
    );
}

/// λ_min and λ_max of M at random points of the region, evaluated independently of the tapes
/// (the graph's own f64 evaluator and nalgebra's eigensolver).
fn sampled_eigs(d: &armgen_gen::dynamics::Dynamics, region: &VarBox, count: usize) -> (f64, f64) {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(77);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let pick = |rng: &mut rand_chacha::ChaCha8Rng, iv: &Interval| {
        iv.lo() + rng.random::<f64>() * (iv.hi() - iv.lo())
    };
    for _ in 0..count {
        let mut env = armgen_gen::sym::eval::Env::zeros(d.n, d.p);
        env.q = region.q.iter().map(|iv| pick(&mut rng, iv)).collect();
        env.theta = region
            .theta
            .iter()
            .map(|iv| {
                if rng.random::<bool>() {
                    iv.lo()
                } else {
                    iv.hi()
                }
            })
            .collect();
        let m = d.graph.eval_all(&d.mass_matrix, &env);
        let e = nalgebra::DMatrix::from_row_slice(d.n, d.n, &m).symmetric_eigenvalues();
        lo = lo.min(e.min());
        hi = hi.max(e.max());
    }
    (lo, hi)
}

/// The bundled PUMA 560 (6 DOF, badly conditioned: μ1 ≈ 4·10⁻⁵ kg·m² from the last link's
/// inertia beside μ2 ≈ 4-5 kg·m²): μ1 and μ2 certified to a 5 % gap, for the nominal masses and
/// for every mass in its ±20 % range, in under 10 s each in release (`cargo test --release`;
/// the dev profile gets a generous allowance).
#[test]
fn puma560_mass_matrix_bounds_to_five_percent() {
    let (arm, _) = armgen_gen::describe::load(&bundled("puma560")).unwrap();
    let d = armgen_gen::dynamics::derive(&arm);
    let budget = if cfg!(debug_assertions) { 300.0 } else { 10.0 };
    for theta in [ThetaRange::Nominal, ThetaRange::Uncertain] {
        let region = region_box(&arm.region, &arm.params, theta);
        let opts = Options {
            gap: 0.05,
            ..Options::default()
        };
        let t = std::time::Instant::now();
        let (mu1, mu2) = bound_eigs_sym(&d.graph, &d.mass_matrix, &region, &opts).unwrap();
        let elapsed = t.elapsed().as_secs_f64();
        println!(
            "PUMA 560 {theta:?}: {elapsed:.2} s; mu1 {:?} gap {:.2e} ({} boxes); mu2 {:?} gap {:.2e} ({} boxes)",
            mu1.certified, mu1.gap, mu1.boxes_explored, mu2.certified, mu2.gap, mu2.boxes_explored
        );
        assert!(mu1.converged && mu2.converged);
        assert!(mu1.gap <= 0.05 && mu2.gap <= 0.05);
        assert!(
            mu1.certified[0] > 0.0,
            "M certified positive definite on the region"
        );
        assert!(elapsed < budget, "{elapsed} s");
        // Independent samples lie inside the certified bounds.
        let (lo, hi) = sampled_eigs(&d, &region, 2000);
        assert!(
            mu1.certified[0] <= lo && hi <= mu2.certified[1],
            "{lo} {hi}"
        );
        assert!(mu1.certified[1] >= mu1.certified[0] && mu2.certified[0] <= mu2.certified[1]);
    }
}

/// All model bounds of the PUMA 560 through the arm-level entry point.
#[test]
fn puma560_model_bounds() {
    let (arm, _) = armgen_gen::describe::load(&bundled("puma560")).unwrap();
    let d = armgen_gen::dynamics::derive(&arm);
    let opts = ModelBoundsOptions {
        bounds: Options {
            gap: 0.05,
            ..Options::default()
        },
        theta: ThetaRange::Uncertain,
    };
    let t = std::time::Instant::now();
    let mb = arm_bounds(&d, &arm, &opts).unwrap();
    println!("PUMA 560 model bounds in {:?}", t.elapsed());
    for (name, b) in [
        ("mu1", &mb.mu1),
        ("mu2", &mb.mu2),
        ("minv_norm", &mb.minv_norm),
        ("zeta_c", &mb.zeta_c),
        ("g_max", &mb.g_max),
        ("f_max", &mb.f_max),
    ] {
        println!(
            "  {name}: certified {:?} gap {:.3e} sampled {:?} boxes {}",
            b.certified, b.gap, b.sampled, b.boxes_explored
        );
        assert!(b.certified[0] <= b.certified[1], "{name}");
        assert!(b.certified[1].is_finite(), "{name}");
    }
    // The sampled estimates sit inside the certified enclosures' side that matters.
    assert!(mb.mu1.estimate() >= mb.mu1.certified[0] && mb.mu2.estimate() <= mb.mu2.certified[1]);
    assert!(
        mb.zeta_c.sampled[1] <= mb.zeta_c.certified[1]
            && mb.g_max.sampled[1] <= mb.g_max.certified[1]
    );
    assert!(mb.g_max.gap <= 0.05 && mb.minv_norm.certified[1] < 1.0 / 3.0e-5);
}

/// sup over q2 and the θ box of ‖M⁻¹ΔM‖₂ (or ‖M̂⁻¹ΔM‖₂) for the two-link arm, by a fine grid in closed form
/// (2×2 inverse written out, singular values from the 2×2 formula).
fn two_link_beta_truth(hat: [f64; 2], lo: [f64; 2], hi: [f64; 2], model_inverse: bool) -> f64 {
    let m =
        |m1: f64, m2: f64, c: f64| [(m1 + m2) + m2 + 2.0 * m2 * c, m2 + m2 * c, m2 + m2 * c, m2];
    let mut best = 0.0f64;
    for iq in 0..=720 {
        let c = (PI * iq as f64 / 720.0).cos();
        for i1 in 0..=8 {
            for i2 in 0..=8 {
                let m1 = lo[0] + (hi[0] - lo[0]) * i1 as f64 / 8.0;
                let m2 = lo[1] + (hi[1] - lo[1]) * i2 as f64 / 8.0;
                let a = m(m1, m2, c);
                let h = m(hat[0], hat[1], c);
                let w = if model_inverse { h } else { a };
                let det = w[0] * w[3] - w[1] * w[2];
                let inv = [w[3] / det, -w[1] / det, -w[2] / det, w[0] / det];
                let d = [a[0] - h[0], a[1] - h[1], a[2] - h[2], a[3] - h[3]];
                let p = [
                    inv[0] * d[0] + inv[1] * d[2],
                    inv[0] * d[1] + inv[1] * d[3],
                    inv[2] * d[0] + inv[3] * d[2],
                    inv[2] * d[1] + inv[3] * d[3],
                ];
                // Largest singular value of a 2×2: √((s + √(s² − 4 det²))/2), s = ‖P‖_F².
                let s = p.iter().map(|x| x * x).sum::<f64>();
                let dt = p[0] * p[3] - p[1] * p[2];
                best = best.max(((s + (s * s - 4.0 * dt * dt).max(0.0).sqrt()) / 2.0).sqrt());
            }
        }
    }
    best
}

#[test]
fn relative_inertia_error_of_two_link() {
    let (arm, _) = armgen_gen::describe::load(&bundled("two_link")).unwrap();
    let dynamics = armgen_gen::dynamics::derive(&arm);
    let hat = [M1, M2];
    for eps in [0.1, 0.2] {
        let lo = [M1 * (1.0 - eps), M2 * (1.0 - eps)];
        let hi = [M1 * (1.0 + eps), M2 * (1.0 + eps)];
        let mut region = region_box(&arm.region, &arm.params, ThetaRange::Nominal);
        region.theta = vec![Interval::new(lo[0], hi[0]), Interval::new(lo[1], hi[1])];
        let t0 = std::time::Instant::now();
        let b = model_error_bounds(
            &ModelExprs::from(&dynamics),
            &region,
            &hat,
            &Options::default(),
        )
        .unwrap();
        println!("eps {eps}: {:.2} s", t0.elapsed().as_secs_f64());
        let truth_hat = two_link_beta_truth(hat, lo, hi, true);
        check_enclosure("beta_hat", &b.beta_hat, truth_hat, 0.05);
        assert!(
            b.beta_hat.certified[0] > 0.0,
            "certified lower end: {:?}",
            b.beta_hat
        );
        let truth = two_link_beta_truth(hat, lo, hi, false);
        println!("beta: truth {truth}, bound {}", b.beta.certified[1]);
        assert!(truth <= b.beta.certified[1]);
        // ν_G ≥ ‖M̂⁻¹ΔG‖ at q = 0 with both masses at +ε (closed form), and within the gap of it.
        let mh = [(M1 + M2) + M2 + 2.0 * M2, M2 + M2, M2 + M2, M2];
        let dg = [9.8 * eps * (M1 + 2.0 * M2), 9.8 * eps * M2];
        let det = mh[0] * mh[3] - mh[1] * mh[2];
        let y = [
            (mh[3] * dg[0] - mh[1] * dg[1]) / det,
            (-mh[2] * dg[0] + mh[0] * dg[1]) / det,
        ];
        let at_zero = (y[0] * y[0] + y[1] * y[1]).sqrt();
        println!(
            "nu_g {:?} (at q = 0: {at_zero}); nu_c {:?}",
            b.nu_g.certified, b.nu_c.certified
        );
        assert!(at_zero <= b.nu_g.certified[1]);
        assert!(
            b.nu_g.certified[0] <= b.nu_g.certified[1] && b.nu_g.gap <= 0.02,
            "{:?}",
            b.nu_g
        );
        bounds_hold_at_points(&dynamics, &hat, &region, &b, 2000);
    }
}

/// The model-error bounds checked at random (q, q̇, θ) from the plain f64 dynamics, not from the
/// matrices the bounds were computed from: ‖M̂⁻¹ΔM‖ ≤ β̂, ‖M⁻¹ΔM‖ ≤ β, ‖M̂⁻¹ΔG‖ ≤ ν_G and
/// ‖M̂⁻¹(C(θ) − C(θ̂))q̇‖ ≤ ν_C‖q̇‖² (the last checks the symmetric-tensor reduction of D_C). Also
/// that the certified lower ends are not above what the points reach by more than the gap.
fn bounds_hold_at_points(
    dynamics: &armgen_gen::dynamics::Dynamics,
    hat: &[f64],
    region: &VarBox,
    b: &model_error::ModelErrorBounds,
    points: usize,
) {
    use nalgebra::{DMatrix, DVector};
    let n = dynamics.n;
    let outs: Vec<Ex> = dynamics
        .mass_matrix
        .iter()
        .chain(&dynamics.coriolis)
        .chain(&dynamics.gravity)
        .copied()
        .collect();
    let tape = Tape::new(&dynamics.graph, &outs);
    let dims = tape.dims().to_vec();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let eval = |q: &[f64], qd: &[f64], theta: &[f64]| {
        let x: Vec<f64> = dims
            .iter()
            .map(|v| match *v {
                Var::Q(i) => q[i as usize],
                Var::Qd(i) => qd[i as usize],
                Var::Theta(i) => theta[i as usize],
                other => panic!("unexpected {other:?}"),
            })
            .collect();
        let v = tape.eval_f64(&x);
        (
            DMatrix::from_row_slice(n, n, &v[..n * n]),
            DMatrix::from_row_slice(n, n, &v[n * n..2 * n * n]),
            DVector::from_row_slice(&v[2 * n * n..]),
        )
    };
    let mut reached = [0.0f64; 4];
    for k in 0..points {
        let pick = |iv: &Interval, u: f64| iv.lo() + u * (iv.hi() - iv.lo());
        let q: Vec<f64> = region.q.iter().map(|iv| pick(iv, uniform())).collect();
        let qd: Vec<f64> = region.qd.iter().map(|iv| pick(iv, uniform())).collect();
        // Half the plants at corners of Θ, where the suprema are.
        let theta: Vec<f64> = region
            .theta
            .iter()
            .map(|iv| {
                pick(
                    iv,
                    if k % 2 == 0 {
                        uniform().round()
                    } else {
                        uniform()
                    },
                )
            })
            .collect();
        let (m, c, g) = eval(&q, &qd, &theta);
        let (mh, ch, gh) = eval(&q, &qd, hat);
        let mh_inv = mh.clone().try_inverse().unwrap();
        let m_inv = m.clone().try_inverse().unwrap();
        let dm = &m - &mh;
        let qdv = DVector::from_row_slice(&qd);
        let vals = [
            (&mh_inv * &dm).singular_values().max(),
            (&m_inv * &dm).singular_values().max(),
            (&mh_inv * (&g - &gh)).norm(),
            (&mh_inv * ((&c - &ch) * &qdv)).norm() / qdv.norm_squared().max(1e-300),
        ];
        let bounds = [&b.beta_hat, &b.beta, &b.nu_g, &b.nu_c];
        for (i, (&v, bd)) in vals.iter().zip(bounds).enumerate() {
            assert!(
                v <= bd.certified[1] * (1.0 + 1e-9),
                "bound {i}: {v} > {:?}",
                bd.certified
            );
            reached[i] = reached[i].max(v);
        }
    }
    println!("reached at points: {reached:?}");
    for (i, bd) in [&b.beta_hat, &b.nu_g].iter().enumerate() {
        assert!(bd.certified[0] <= bd.certified[1]);
        let r = reached[if i == 0 { 0 } else { 2 }];
        assert!(
            r >= 0.9 * bd.certified[0],
            "bound {i}: points reach {r}, certified lower end {:?}",
            bd.certified
        );
    }
}

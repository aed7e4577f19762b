//! imaginary-robot: on the two-link arm the constant decoupled inertia M̄ is far from M(q)
//! (M12 = m2(1 + cos q2), κ(M) ≈ 80 at q2 = 0), so the small-gain condition fails and the report
//! is FAIL and names it; the certified α̂ = sup‖M̄⁻¹(M − M̄)‖ is checked against an independent grid
//! of the generated M(q). On the one-link arm (decoupled, M constant) with an imaginary inertia
//! 20 % below the true one the report is PASS and the simulated generated closed loop keeps
//! sup|e| below the certified bound γ_e h* and the measured η = ë + K_v ė + K_p e below h*;
//! weak damping there gives FAIL at the small-gain condition.

use armgen::nalgebra::{SMatrix, SVector};
use armgen_arms::{rled_one_link as one, two_link as two};
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_reports::theory::{self, imaginary_robot, Context};
use armgen_reports::verdict::Verdict;
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};

/// ‖A‖₂ of a 2×2 matrix: σ_max² = (t + √(t² − 4 det(A)²))/2, t = trace(AᵀA).
fn spectral(a: &SMatrix<f64, 2, 2>) -> f64 {
    let t = a.iter().map(|x| x * x).sum::<f64>();
    let det = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
    (0.5 * (t + (t * t - 4.0 * det * det).max(0.0).sqrt())).sqrt()
}

fn failed(r: &armgen_reports::render::Report) -> Vec<String> {
    r.conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.clone())
        .collect()
}

#[test]
fn two_link_fails_the_small_gain_condition_and_alpha_is_certified() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("imaginary-robot").unwrap();
    let input = th.default_gains_for(&ctx);
    let r = suite::report(&p, &ctx, "imaginary-robot", Some(&input)).unwrap();
    eprintln!("{}", r.certificates);
    assert!(r.certificates.contains("not decoupled"));
    assert_eq!(r.verdict(), Verdict::Fail);
    let f = failed(&r);
    assert!(f.iter().any(|n| n.starts_with("√n α γ_K < 1")), "{f:?}");

    // The certified α̂ against a grid of the generated M(q) (q2 every 0.01 rad from −π; M does not
    // depend on q1) at the corners of Θ.
    let spec = controllers::find("imaginary-robot").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let mbar = g.diagonal("mbar");
    let sc = th.scenario(&p.arm);
    let region = {
        let mut r = armgen_reports::bounds::region_box(
            &p.arm.region,
            &p.arm.params,
            armgen_reports::bounds::ThetaRange::Nominal,
        );
        r.theta = armgen_reports::theory::approximate_ct::theta_box(&p.arm, &sc.theta_hat, 0.05);
        r
    };
    let al = imaginary_robot::certify_alpha(&p.dynamics, &region, &mbar).unwrap();
    let mb = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::from_fn(|i, _| mbar[i]));
    let (mut hat_sup, mut alpha_sup) = (0.0f64, 0.0f64);
    for k in 0..=628 {
        let q = SVector::from([0.0, -std::f64::consts::PI + 0.01 * k as f64]);
        for corner in 0..4 {
            let theta = SVector::from_fn(|j, _| {
                let iv = region.theta[j];
                if corner >> j & 1 == 1 {
                    iv.hi()
                } else {
                    iv.lo()
                }
            });
            let m = two::mass_matrix(&q, &theta);
            let d = m - mb;
            hat_sup = hat_sup.max(spectral(&(mb.try_inverse().unwrap() * d)));
            alpha_sup = alpha_sup.max(spectral(&(m.try_inverse().unwrap() * d)));
        }
    }
    let ah = al.alpha_hat.certified;
    eprintln!(
        "α̂ certified {ah:?}, grid {hat_sup}; α ∈ {:?}, grid {alpha_sup}",
        al.alpha
    );
    assert!(ah[1] >= hat_sup, "{ah:?} < {hat_sup}");
    assert!(ah[1] <= 1.05 * hat_sup, "{ah:?} loose against {hat_sup}");
    assert!(al.alpha[0] <= alpha_sup * (1.0 + 1e-6) && al.alpha[0] >= 0.95 * alpha_sup);
}

#[test]
fn one_link_with_a_lighter_imaginary_robot_passes_and_the_bound_holds() {
    let p = Prepared::bundled(BundledArm::find("rled_one_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("imaginary-robot").unwrap();
    let m = one::mass_matrix(&SVector::zeros(), &SVector::zeros())[(0, 0)];
    let input = controllers::gains::input(&[
        ("kp", GainValue::Scalar(400.0)),
        ("kv", GainValue::Scalar(60.0)),
        ("mbar", GainValue::Scalar(0.8 * m)),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "imaginary-robot", Some(&input)).unwrap();
    eprintln!("{}", r.certificates);
    assert!(r.certificates.contains("**The arm is decoupled**"));
    assert_eq!(r.verdict(), Verdict::Pass, "{:?}", failed(&r));

    let spec = controllers::find("imaginary-robot").unwrap();
    let g = Gains::resolve(spec, 1, 0, &input).unwrap();
    let (bound, h_star) = imaginary_robot::error_bound(&ctx, &g).unwrap();
    let (kp, kv) = (g.get("kp", 0, 0), g.get("kv", 0, 0));
    let sc = th.scenario(&p.arm);
    let plant = one::Model {
        theta: SVector::zeros(),
    };
    let mut c = one::controllers::imaginary_robot::ImaginaryRobot::new(
        one::controllers::imaginary_robot::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::zeros(),
    );
    let mut run: Vec<(f64, f64, f64)> = Vec::new();
    simulate::run(&plant, &mut c, &sc, |s, _| {
        run.push((
            s.t,
            s.desired.q[0] - s.state.q[0],
            s.desired.qd[0] - s.state.qd[0],
        ));
    })
    .expect("the closed loop runs to the end");
    let e_sup = run.iter().map(|x| x.1.abs()).fold(0.0f64, f64::max);
    eprintln!("sup |e| = {e_sup}, bound {bound}");
    assert!(e_sup <= bound, "{e_sup} > {bound}");
    assert!(e_sup > 1e-6, "the inertia error should be visible: {e_sup}");
    let mut eta_sup = 0.0f64;
    for w in run.windows(3) {
        let edd = (w[2].2 - w[0].2) / (w[2].0 - w[0].0);
        eta_sup = eta_sup.max((edd + kv * w[1].2 + kp * w[1].1).abs());
    }
    eprintln!("sup |η| measured = {eta_sup}, h* = {h_star}");
    assert!(eta_sup <= h_star, "{eta_sup} > {h_star}");

    let weak = controllers::gains::input(&[
        ("kp", GainValue::Scalar(400.0)),
        ("kv", GainValue::Scalar(4.0)),
        ("mbar", GainValue::Scalar(0.8 * m)),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "imaginary-robot", Some(&weak)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let f = failed(&r);
    assert!(f.iter().any(|n| n.starts_with("√n α γ_K < 1")), "{f:?}");
}

//! imaginary-robot: on the two-link arm M(q) ranges from diag(1, 2.3) to a matrix of condition
//! number ≈ 80 (M12 = m2(1 + cos q2)), so no constant M̄ is close to it in the usual sense; armgen's
//! M̄ (an SDP over samples) gets α_M̄ = sup ‖M⁻¹(M − M̄)‖_M̄ ≈ 0.87 (the M̄-norm √(vᵀM̄v)), and the
//! loop gain α_M̄γ_K < 1 then needs a heavily overdamped loop (γ_K → 1). With the example gains the
//! report is PASS; the certified α_M̄ is checked against an independent grid of the generated
//! M(q, θ) (closed-form eigenvalues of M⁻¹M̄); the simulated generated closed loop keeps sup‖e‖₂
//! below κγ_e h*/√λ_min(M̄) and the measured ‖η‖_M̄, η = ë + K_v ė + K_p e, below h*; the
//! literature gains k_p = 400, k_v = 60 give FAIL at the small-gain condition (γ_K = 1.15). On the
//! one-link arm (decoupled, M constant) with an imaginary inertia 20 % below the true one the
//! report is PASS and the bound holds; weak damping there gives FAIL at the small-gain condition.

use armgen::nalgebra::{SMatrix, SVector};
use armgen_arms::{rled_one_link as one, two_link as two};
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, imaginary_robot, Context};

/// max |1 − λ| over the eigenvalues λ of M⁻¹M̄ (real: M⁻¹M̄ is similar to M̄^{½}M⁻¹M̄^{½}), in
/// closed form for 2×2: the α_M̄ of the theorem at one point, computed independently of the
/// report's generalised eigenvalues.
fn alpha_2x2(m: &SMatrix<f64, 2, 2>, mbar: &SMatrix<f64, 2, 2>) -> f64 {
    let x = m.try_inverse().unwrap() * mbar;
    let (tr, det) = (x.trace(), x.determinant());
    let r = (tr * tr - 4.0 * det).max(0.0).sqrt();
    [(tr - r) / 2.0, (tr + r) / 2.0]
        .iter()
        .map(|l| (1.0f64 - l).abs())
        .fold(0.0, f64::max)
}

fn failed(r: &armgen_reports::render::Report) -> Vec<String> {
    r.conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.clone())
        .collect()
}

#[test]
fn two_link_passes_alpha_is_certified_and_the_bound_holds() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("imaginary-robot").unwrap();
    let input = th.default_gains_for(&ctx);
    let r = suite::report(&p, &ctx, "imaginary-robot", Some(&input)).unwrap();
    eprintln!("{}", r.certificates);
    assert!(r.certificates.contains("not decoupled"));
    assert_eq!(r.theorem_verdict(), Verdict::Pass, "{:?}", failed(&r));

    // The certified α_M̄ against a grid of the generated M(q) (q2 every 0.01 rad from −π; M does not
    // depend on q1) and a 5×5 grid of Θ.
    let spec = controllers::find("imaginary-robot").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let mbar = g.matrix("mbar", 2);
    let mb = SMatrix::<f64, 2, 2>::from_fn(|i, j| mbar[(i, j)]);
    let sc = th.scenario(&p.arm);
    let region = {
        let mut r = armgen_certify::bounds::region_box(
            &p.arm.region,
            &p.arm.params,
            armgen_certify::bounds::ThetaRange::Nominal,
        );
        r.theta = armgen_theory::model_error::theta_box(&p.arm, &sc.theta_hat, 0.05);
        r
    };
    let al = imaginary_robot::certify_alpha(&p.dynamics, &region, &mbar).unwrap();
    let mut alpha_sup = 0.0f64;
    for k in 0..=628 {
        let q = SVector::from([0.0, -std::f64::consts::PI + 0.01 * k as f64]);
        for t in 0..25 {
            let theta = SVector::from_fn(|j, _| {
                let iv = region.theta[j];
                let u = [t % 5, t / 5][j] as f64 / 4.0;
                iv.lo() + u * (iv.hi() - iv.lo())
            });
            let m = two::mass_matrix(&q, &theta);
            alpha_sup = alpha_sup.max(alpha_2x2(&m, &mb));
        }
    }
    let c = al.certified;
    eprintln!("α certified {c:?}, grid {alpha_sup}");
    assert!(c[1] >= alpha_sup, "{c:?} < {alpha_sup}");
    assert!(c[1] <= 1.05 * alpha_sup, "{c:?} loose against {alpha_sup}");
    assert!(c[0] >= 0.95 * alpha_sup && c[0] <= c[1], "{c:?}");

    // The generated closed loop against the bound.
    let (bound, h_star) = imaginary_robot::error_bound(&ctx, &g).unwrap();
    let (kp, kv) = (g.get("kp", 0, 0), g.get("kv", 0, 0));
    let plant = two::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut ctl = two::controllers::imaginary_robot::ImaginaryRobot::new(
        two::controllers::imaginary_robot::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let mut run: Vec<(f64, SVector<f64, 2>, SVector<f64, 2>)> = Vec::new();
    simulate::run(&plant, &mut ctl, &sc, |s, _| {
        run.push((s.t, s.desired.q - s.state.q, s.desired.qd - s.state.qd));
    })
    .expect("the closed loop runs to the end");
    let e_sup = run.iter().map(|x| x.1.norm()).fold(0.0f64, f64::max);
    eprintln!("sup ‖e‖₂ = {e_sup}, bound {bound}");
    assert!(e_sup <= bound, "{e_sup} > {bound}");
    assert!(e_sup > 1e-6, "the inertia error should be visible: {e_sup}");
    let mut eta_sup = 0.0f64;
    for w in run.windows(3) {
        let edd = (w[2].2 - w[0].2) / (w[2].0 - w[0].0);
        let eta = edd + kv * w[1].2 + kp * w[1].1;
        eta_sup = eta_sup.max((eta.transpose() * mb * eta)[(0, 0)].sqrt());
    }
    eprintln!("sup ‖η‖_M̄ measured = {eta_sup}, h* = {h_star}");
    assert!(eta_sup <= h_star, "{eta_sup} > {h_star}");

    // The literature's gains: γ_K = 1.15, so αγ_K > 1.
    let soft = controllers::gains::input(&[
        ("kp", GainValue::Scalar(400.0)),
        ("kv", GainValue::Scalar(60.0)),
        (
            "mbar",
            GainValue::Matrix(vec![
                vec![mbar[(0, 0)], mbar[(0, 1)]],
                vec![mbar[(1, 0)], mbar[(1, 1)]],
            ]),
        ),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "imaginary-robot", Some(&soft)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let f = failed(&r);
    assert!(f.iter().any(|n| n.starts_with("κ α_M̄ γ_K < 1")), "{f:?}");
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
    assert_eq!(r.theorem_verdict(), Verdict::Pass, "{:?}", failed(&r));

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
    // h* bounds ‖η‖_M̄ = √m̄ |η| in one dimension.
    let mbar = g.get("mbar", 0, 0);
    let mut eta_sup = 0.0f64;
    for w in run.windows(3) {
        let edd = (w[2].2 - w[0].2) / (w[2].0 - w[0].0);
        eta_sup = eta_sup.max(mbar.sqrt() * (edd + kv * w[1].2 + kp * w[1].1).abs());
    }
    eprintln!("sup ‖η‖_M̄ measured = {eta_sup}, h* = {h_star}");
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
    assert!(f.iter().any(|n| n.starts_with("κ α_M̄ γ_K < 1")), "{f:?}");
}

//! approximate-ct: with the example gains the report is PASS on two_link; the simulated closed
//! loop (generated plant 5 % heavier than the model, generated controller) stays inside the
//! certified ultimate bound after the transient; V = xᵀPx along the simulated trajectory obeys
//! the theorem's V̇ inequality in integrated form; weak gains give FAIL at the small-gain
//! condition.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, approximate_ct, Context};

#[test]
fn approximate_ct() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("approximate-ct").unwrap();

    // (a) example gains: PASS.
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "approximate-ct", Some(&input)).unwrap();
    for c in &r.conditions {
        eprintln!(
            "{} | {} {:?} {} | {}",
            c.name, c.lhs, c.relation, c.rhs, c.verdict
        );
    }
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass);

    let spec = controllers::find("approximate-ct").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let an = approximate_ct::analysis(&ctx, &g).expect("the analysis of a PASS report");

    // (b) simulate the generated controller against the heavier plant.
    let sc = th.scenario(&p.arm);
    assert!(sc
        .theta_plant
        .iter()
        .zip(&sc.theta_hat)
        .all(|(t, h)| (t - h * 1.05).abs() < 1e-12));
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = a::controllers::approximate_ct::ApproximateCt::new(
        a::controllers::approximate_ct::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let mut xs: Vec<(f64, nalgebra::DVector<f64>)> = Vec::new();
    simulate::run(&plant, &mut c, &sc, |s, _| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        xs.push((
            s.t,
            nalgebra::DVector::from_vec(vec![e[0], e[1], ed[0], ed[1]]),
        ));
    })
    .expect("the closed loop runs to the end");

    // The error after the transient stays inside the certified ultimate bound.
    let late = xs
        .iter()
        .filter(|(t, _)| *t >= sc.duration / 2.0)
        .map(|(_, x)| x.rows(0, 2).norm())
        .fold(0.0f64, f64::max);
    eprintln!(
        "max ‖e‖ over the second half: {late}; ultimate bound {}",
        an.e_ultimate
    );
    assert!(late <= an.e_ultimate, "{late} > {}", an.e_ultimate);
    // Not vacuous: the model error is visible in the simulation (computed torque with the exact
    // model reaches 1e-6 here), and the bound is finite and below the speed room.
    assert!(
        late > 1e-5,
        "the model error should leave a visible residual: {late}"
    );
    assert!(an.e_ultimate.is_finite() && an.e_ultimate < std::f64::consts::PI);

    // (c) V = xᵀPx obeys V(t₁) − V(t₀) ≤ ∫ (−δ²‖x‖² + c²r(‖x‖)²) dt (trapezoid) + tolerance.
    let v = |x: &nalgebra::DVector<f64>| (x.transpose() * &an.p * x)[(0, 0)];
    let mut worst = f64::NEG_INFINITY;
    for w in xs.windows(2) {
        let ((t0, x0), (t1, x1)) = (&w[0], &w[1]);
        let bound = 0.5
            * (t1 - t0)
            * (an.vdot_bound(an.weighted_norm(x0.as_slice()))
                + an.vdot_bound(an.weighted_norm(x1.as_slice())));
        let dv = v(x1) - v(x0);
        worst = worst.max(dv - bound);
    }
    let scale = xs.iter().map(|(_, x)| v(x)).fold(0.0f64, f64::max);
    eprintln!("worst excess of ΔV over the integrated bound: {worst} (sup V = {scale})");
    assert!(worst <= 1e-6 * scale, "{worst}");

    // (d) weak gains: FAIL at the small-gain condition.
    let weak = controllers::gains::input(&[
        ("kp", GainValue::Scalar(4.0)),
        ("kv", GainValue::Scalar(1.0)),
        ("theta_error", GainValue::Scalar(0.05)),
    ]);
    let r = suite::report(&p, &ctx, "approximate-ct", Some(&weak)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let failed: Vec<&str> = r
        .conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.as_str())
        .collect();
    assert!(
        failed
            .iter()
            .any(|n| n.starts_with("bounded-real lemma") || n.starts_with("γ < 1")),
        "{failed:?}"
    );
}

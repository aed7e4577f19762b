//! dawson-saturation: with the example gains the report is PASS on two_link; the simulated closed
//! loop (generated plant 2 % heavier than the model, sinusoidal disturbance, generated controller)
//! enters and stays inside the certified ultimate bound after the transient, and from x(0) = 0 it
//! stays inside it for all t; V = xᵀPx along the simulated trajectory obeys the theorem's V̇
//! inequality in integrated form; a too small γ₂ fails its coefficient condition and a too wide
//! boundary layer fails εγ₂/2 < λ_min(Q).

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainInput, GainValue, Gains};
use armgen_sim::simulate::{self, Scenario};
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, dawson_saturation, Context};

fn failed(r: &armgen_reports::render::Report) -> Vec<String> {
    r.conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.clone())
        .collect()
}

/// The example gains with one replaced.
fn with(base: &GainInput, name: &str, v: f64) -> GainInput {
    let mut g = base.clone();
    g.insert(name.into(), (GainValue::Scalar(v), None));
    g
}

/// Simulates the generated controller on the scenario's plant; x = [e; ė] per recorded step.
fn run(g: &Gains, sc: &Scenario) -> Vec<(f64, Vec<f64>)> {
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = a::controllers::dawson_saturation::DawsonSaturation::new(
        a::controllers::dawson_saturation::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let mut xs = Vec::new();
    simulate::run(&plant, &mut c, sc, |s, _| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        xs.push((s.t, vec![e[0], e[1], ed[0], ed[1]]));
    })
    .expect("the closed loop runs to the end");
    xs
}

#[test]
fn dawson_saturation() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("dawson-saturation").unwrap();

    // (a) example gains: PASS.
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "dawson-saturation", Some(&input)).unwrap();
    for c in &r.conditions {
        eprintln!(
            "{} | {} {:?} {} | {}",
            c.name, c.lhs, c.relation, c.rhs, c.verdict
        );
    }
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass);
    let spec = controllers::find("dawson-saturation").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let an = dawson_saturation::analysis(&g).expect("the analysis of a PASS report");

    // (b) the scenario: heavier plant, disturbance, initial error.
    let sc = th.scenario(&p.arm);
    assert!(sc.disturbance.iter().all(|d| *d > 0.0) && sc.disturbance_freq > 0.0);
    let xs = run(&g, &sc);
    let enorm = |x: &[f64]| (x[0] * x[0] + x[1] * x[1]).sqrt();
    let late = xs
        .iter()
        .filter(|(t, _)| *t >= sc.duration / 2.0)
        .map(|(_, x)| enorm(x))
        .fold(0.0f64, f64::max);
    eprintln!(
        "‖e(0)‖ = {}; max ‖e‖ over the second half: {late}; ultimate bound {}",
        enorm(&xs[0].1),
        an.e_ultimate
    );
    assert!(late <= an.e_ultimate, "{late} > {}", an.e_ultimate);
    assert!(enorm(&xs[0].1) > an.e_ultimate);
    assert!(
        late > 1e-7,
        "the model error and disturbance should leave a residual: {late}"
    );

    // (c) V̇ ≤ −λ_min(Q)‖x‖² + (ε/2)ρ(‖x‖) in integrated form (trapezoid per 1 ms step), with an
    // integration allowance of 1e-6·sup V plus the bound's own trapezoid error on the step.
    let xn = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut worst = f64::NEG_INFINITY;
    for w in xs.windows(2) {
        let ((t0, x0), (t1, x1)) = (&w[0], &w[1]);
        let bound = 0.5 * (t1 - t0) * (an.vdot_bound(xn(x0)) + an.vdot_bound(xn(x1)));
        worst = worst.max(an.v(x1) - an.v(x0) - bound);
    }
    let scale = xs.iter().map(|(_, x)| an.v(x)).fold(0.0f64, f64::max);
    eprintln!("worst excess of ΔV over the integrated bound: {worst} (sup V = {scale})");
    assert!(worst <= 1e-6 * scale, "{worst}");

    // (d) x(0) = 0 (the setting of (5.3.15)): the bound holds for all t.
    let mut sc0 = sc.clone();
    sc0.q0 = (0..2).map(|i| sc.trajectory.joint(i, 0.0)[0]).collect();
    sc0.qd0 = (0..2).map(|i| sc.trajectory.joint(i, 0.0)[1]).collect();
    let xs0 = run(&g, &sc0);
    let sup0 = xs0.iter().map(|(_, x)| enorm(x)).fold(0.0f64, f64::max);
    eprintln!("x(0) = 0: sup_t ‖e‖ = {sup0}, bound {}", an.e_ultimate);
    assert!(sup0 <= an.e_ultimate && sup0 > 0.0);

    // (e) γ₂ too small: its coefficient condition fails.
    let r = suite::report(
        &p,
        &ctx,
        "dawson-saturation",
        Some(&with(&input, "gamma2", 1e-3)),
    )
    .unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let f = failed(&r);
    assert!(f.iter().any(|n| n.starts_with("γ₂(1 − β) ≥ d2")), "{f:?}");

    // (f) ε too wide: εγ₂/2 ≥ λ_min(Q) fails.
    let r = suite::report(
        &p,
        &ctx,
        "dawson-saturation",
        Some(&with(&input, "eps", 5.0)),
    )
    .unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let f = failed(&r);
    assert!(f.iter().any(|n| n.starts_with("εγ₂/2 < λ_min(Q)")), "{f:?}");
}

//! lyapunov-spr: with the example gains the report is PASS on two_link; the simulated closed
//! loop (generated plant 2 % heavier than the model, generated controller) enters and stays inside
//! the certified ultimate bound after the transient; V = xᵀPx along the simulated trajectory obeys
//! the theorem's V̇ inequality in integrated form; a ≤ 1 fails the SPR condition and a 10 % (not 2 %)
//! model error fails the decrease-annulus condition.

use armgen::nalgebra::SVector;
use armgen_arms::two_link as a;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainValue, Gains};
use armgen_sim::simulate;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::{self as theory, lyapunov_spr, Context};

fn failed(r: &armgen_reports::render::Report) -> Vec<String> {
    r.conditions
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.name.clone())
        .collect()
}

#[test]
fn lyapunov_spr() {
    let p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = theory::theory("lyapunov-spr").unwrap();

    // (a) example gains: PASS.
    let input = th.default_gains(&p.arm);
    let r = suite::report(&p, &ctx, "lyapunov-spr", Some(&input)).unwrap();
    for c in &r.conditions {
        eprintln!(
            "{} | {} {:?} {} | {}",
            c.name, c.lhs, c.relation, c.rhs, c.verdict
        );
    }
    eprintln!("{}", r.certificates);
    assert_eq!(r.theorem_verdict(), Verdict::Pass);

    let spec = controllers::find("lyapunov-spr").unwrap();
    let g = Gains::resolve(spec, 2, p.arm.params.len(), &input).unwrap();
    let an = lyapunov_spr::analysis(&ctx, &g).expect("the analysis of a PASS report");

    // (b) simulate the generated controller against the heavier plant.
    let sc = th.scenario(&p.arm);
    assert!(sc
        .theta_plant
        .iter()
        .zip(&sc.theta_hat)
        .all(|(t, h)| (t - h * (1.0 + lyapunov_spr::SCENARIO_EPS)).abs() < 1e-12));
    let plant = a::Model {
        theta: SVector::from_fn(|i, _| sc.theta_plant[i]),
    };
    let mut c = a::controllers::lyapunov_spr::LyapunovSpr::new(
        a::controllers::lyapunov_spr::Gains::from_fn(|n, i, j| g.get(n, i, j)),
        SVector::from_fn(|i, _| sc.theta_hat[i]),
    );
    let mut xs: Vec<(f64, Vec<f64>)> = Vec::new();
    simulate::run(&plant, &mut c, &sc, |s, _| {
        let e = s.desired.q - s.state.q;
        let ed = s.desired.qd - s.state.qd;
        xs.push((s.t, vec![e[0], e[1], ed[0], ed[1]]));
    })
    .expect("the closed loop runs to the end");

    // The error enters the ultimate bound and stays there over the second half.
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
    // Not vacuous: the initial error is outside the ultimate bound, the model error leaves a
    // visible residual, and the bound is finite.
    assert!(enorm(&xs[0].1) > an.e_ultimate);
    assert!(
        late > 1e-6,
        "the model error should leave a visible residual: {late}"
    );
    assert!(an.e_ultimate.is_finite());
    // The whole trajectory stays in the region of attraction.
    assert!(xs.iter().all(|(_, x)| an.v(x) < an.v_outer));

    // (c) V = xᵀPx obeys V(t₁) − V(t₀) ≤ ∫ V̇-bound dt (trapezoid over each 1 ms step) + an
    // integration allowance of 1e-6·sup V (RK4 with held command, the bound is smooth in x).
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

    // (d) a ≤ 1: the SPR condition fails (and the KYP LMI with it).
    let weak = controllers::gains::input(&[
        ("a", GainValue::Scalar(0.8)),
        ("theta_error", GainValue::Scalar(lyapunov_spr::SCENARIO_EPS)),
    ]);
    let r = suite::report(&p, &ctx, "lyapunov-spr", Some(&weak)).unwrap();
    assert_eq!(r.verdict(), Verdict::Fail);
    let f = failed(&r);
    assert!(f.iter().any(|n| n.starts_with("a > 1 (SPR")), "{f:?}");
    assert!(r
        .lmis
        .iter()
        .any(|l| l.name.contains("SPR") && l.verdict == Verdict::Fail));

    // (e) a large model error: the decrease (annulus) condition fails.
    let coarse = controllers::gains::input(&[
        ("a", GainValue::Scalar(172.0)),
        ("theta_error", GainValue::Scalar(0.1)),
    ]);
    let r = suite::report(&p, &ctx, "lyapunov-spr", Some(&coarse)).unwrap();
    eprintln!("{}", r.certificates);
    assert_eq!(r.verdict(), Verdict::Fail);
    let f = failed(&r);
    assert!(
        f.iter()
            .any(|n| n.starts_with("λ_min(Q) − 2μ1‖PB‖ > 0")
                || n.starts_with("(λ_min(Q) − 2μ1‖PB‖)²")),
        "{f:?}"
    );
}

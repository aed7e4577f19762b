//! The implementation check (the loop sampled at the control period) against the simulation of
//! the same loop: a certified implementation must converge when simulated at its period from the
//! scenario's start and from worst-case starts at the edge of the error the scenario allows; an
//! implementation the evidence calls unstable must diverge in simulation. A contradiction either
//! way is a bug in the check.

use armgen_certify::verdict::Verdict;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::Context;

fn prepared(period: f64) -> Prepared {
    let mut p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    p.arm.control_period = Some(period);
    p
}

/// The largest |e_i| over the last second of a report's simulation.
fn tail_error(r: &armgen_reports::render::Report) -> f64 {
    let s = r.simulation.as_ref().expect("simulated");
    let t_end = *s.t.last().unwrap();
    s.t.iter()
        .zip(&s.e)
        .filter(|(t, _)| **t >= t_end - 1.0)
        .flat_map(|(_, e)| e.iter().map(|x| x.abs()))
        .fold(0.0, f64::max)
}

/// Computed torque (K_p = 100, K_v = 20) on two_link: certified at 1 ms, and the simulation at
/// 1 ms converges; at 150 ms the frozen loop has a spectral radius above 1 (T·K_v = 3 > 2), the
/// implementation is FAIL, and the simulation at 150 ms indeed stops (or leaves the region).
#[test]
fn computed_torque_certified_period_converges_and_the_unstable_period_diverges() {
    let p = prepared(1e-3);
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "computed-torque", None).unwrap();
    let imp = r.implementation.as_ref().unwrap();
    assert_eq!(imp.verdict, Verdict::Pass, "{}", imp.summary);
    assert_eq!(r.verdict(), Verdict::Pass, "{}", r.verdict_meaning());
    assert!(r.simulation_stop().is_none());
    // The scenario starts 0.1 rad off; at 1 ms the sampled loop tracks to the order of T.
    assert!(tail_error(&r) < 1e-3, "tail error {}", tail_error(&r));

    let p = prepared(0.15);
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "computed-torque", None).unwrap();
    let imp = r.implementation.as_ref().unwrap();
    assert_eq!(imp.verdict, Verdict::Fail, "{}", imp.summary);
    assert_eq!(r.theorem_verdict(), Verdict::Pass);
    assert_eq!(r.verdict(), Verdict::Fail);
    assert!(
        r.simulation_stop().is_some(),
        "the evidence says unstable but the simulation at 150 ms ran to its end"
    );
}

/// The boundary of the evidence for computed torque: per joint the frozen map is that of
/// ë = −K_p e_k − K_v ė_k held over T, with characteristic polynomial z² + a1 z + a0,
/// a1 = −(2 − T k_v − T² k_p/2), a0 = 1 − T k_v + T² k_p/2 (worked out by hand). Jury's test:
/// 1 + a1 + a0 = T² k_p > 0 always, 1 − a1 + a0 = 4 − 2T k_v > 0 iff T < 2/k_v, and |a0| < 1
/// holds there; so the boundary is T = 2/k_v = 0.1 s. Periods just below and above it must get
/// PASS-or-INCONCLUSIVE and FAIL.
#[test]
fn computed_torque_evidence_flips_at_the_jury_boundary() {
    let kv = 20.0;
    let boundary = 2.0 / kv;
    for (t, unstable) in [(0.95 * boundary, false), (1.05 * boundary, true)] {
        let p = prepared(t);
        let ctx = Context::new(&p.arm, &p.dynamics);
        let r = suite::report(&p, &ctx, "computed-torque", None).unwrap();
        let v = r.implementation_verdict();
        assert_eq!(v == Verdict::Fail, unstable, "T = {t}: {v:?}");
    }
}

/// DCAL's example gains at 1 ms: T·K_v/μ1 ≈ 13, the evidence is FAIL and the simulation at 1 ms
/// leaves the region: the two agree.
#[test]
fn dcal_example_gains_at_one_millisecond_are_unstable_in_both() {
    let p = prepared(1e-3);
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "dcal", None).unwrap();
    assert_eq!(r.theorem_verdict(), Verdict::Pass);
    assert_eq!(r.implementation_verdict(), Verdict::Fail);
    assert!(r.simulation_stop().is_some());
    assert_eq!(r.verdict(), Verdict::Fail);
    // The run stops where the state leaves the speed box, and that state is its last sample,
    // so the table and the plot end where the claim broke.
    let (t, why) = r.simulation_stop().unwrap();
    assert!(why.contains("left the region"), "{why}");
    assert_eq!(r.simulation.as_ref().unwrap().t.last(), Some(&t));
}

/// Craig's small-gain design held at T = 19.3 ms (T·√k_p ≈ 0.2), the plant at the corner of
/// Θ(ε_θ = 0.01): the run of the sampled loop exceeds the continuous-time bound
/// sup‖e‖∞ ≤ γ_e h* (by 23 % when written), which the report claimed before the claims were
/// carried over to the sampled loop. Now the report claims the sampled loop's bound
/// (larger), and the run respects it, or it claims nothing for the sampled loop and is not PASS.
#[test]
fn craig_claims_are_those_of_the_sampled_loop() {
    use armgen_gen::controllers::{gains::input, GainValue, Gains};
    use armgen_theory::checks::Signal;
    let p = prepared(0.0193);
    let ctx = Context::new(&p.arm, &p.dynamics);
    let th = armgen_theory::theory("craig-small-gain").unwrap();
    let given = input(&[
        ("kp", GainValue::Scalar(131.0)),
        ("kv", GainValue::Scalar(16.5)),
        ("theta_error", GainValue::Scalar(0.01)),
    ]);
    let gains = Gains::resolve(th.spec(), 2, p.arm.params.len(), &given).unwrap();
    let continuous = armgen_theory::craig_small_gain::error_bound(&ctx, &gains).unwrap();
    let r = suite::report(&p, &ctx, "craig-small-gain", Some(&given)).unwrap();
    let [peak, _] = r.simulation.as_ref().unwrap().peak(Signal::EInf).unwrap();
    assert!(
        peak > continuous,
        "the run's sup‖e‖∞ = {peak} is within the continuous-time bound {continuous}: this instance no longer shows the difference"
    );
    let claim = r
        .claims
        .iter()
        .find(|c| c.claim.signal == Signal::EInf && c.claim.for_all_t)
        .expect("an ‖e‖∞ claim");
    if r.implementation_verdict() == Verdict::Pass {
        assert!(
            claim.claim.value >= peak,
            "claimed {} < run {peak}",
            claim.claim.value
        );
        assert_eq!(claim.verdict, Some(Verdict::Pass));
        assert_eq!(r.verdict(), Verdict::Pass, "{}", r.verdict_meaning());
    } else {
        assert_ne!(claim.verdict, Some(Verdict::Fail));
        assert_ne!(r.verdict(), Verdict::Pass);
    }
    eprintln!(
        "T = 19.3 ms: run {peak}, continuous bound {continuous}, claimed {} ({:?}), implementation {:?}",
        claim.claim.value,
        claim.claim.name,
        r.implementation_verdict()
    );
}

/// The Lyapunov/SPR design with its example gains at T = 0.2 ms: with the plant's change over a
/// period bounded (certified ‖Ḟ‖ ≤ r0 + r1‖q̈‖), the claims are carried over to the sampled loop
/// and the run respects every one of them; at 1 ms the same bound leaves no root, and the report
/// claims nothing for the sampled loop (implementation INCONCLUSIVE, not PASS).
#[test]
fn lyapunov_spr_claims_carried_with_the_plant_drift_hold_on_the_run() {
    let p = prepared(2e-4);
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "lyapunov-spr", None).unwrap();
    assert_eq!(
        r.implementation_verdict(),
        Verdict::Pass,
        "{}",
        r.verdict_meaning()
    );
    let carried: Vec<_> = r
        .claims
        .iter()
        .filter(|c| c.claim.for_all_t && c.claim.name.contains("the sampled loop"))
        .collect();
    assert!(!carried.is_empty(), "no claim carried over");
    for c in &carried {
        assert_eq!(
            c.verdict,
            Some(Verdict::Pass),
            "{}: {:?}",
            c.claim.name,
            c.observed
        );
    }
    assert_eq!(r.verdict(), Verdict::Pass, "{}", r.verdict_meaning());
    let p = prepared(1e-3);
    let ctx = Context::new(&p.arm, &p.dynamics);
    let r = suite::report(&p, &ctx, "lyapunov-spr", None).unwrap();
    assert_eq!(r.implementation_verdict(), Verdict::Inconclusive);
    let row = r.implementation.as_ref().unwrap().rows.last().unwrap();
    assert!(
        row.note.contains("the plant's change over a period"),
        "{}",
        row.note
    );
}

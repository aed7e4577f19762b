//! Effort limits: the report's simulation delivers at most each joint's declared effort (the
//! command saturated there, as a drive delivers it), records the first command beyond a limit,
//! and a report whose run needed more is not PASS, whatever the theorem and the implementation
//! say: the theorems assume the command is delivered.

use armgen_certify::verdict::Verdict;
use armgen_reports::render::Report;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::Context;

/// Computed torque on two_link at 1 ms with every joint limited to `limit` (None: no limit).
fn report(limit: Option<f64>) -> Report {
    let mut p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    for b in &mut p.arm.bodies {
        b.effort_limit = limit;
    }
    let ctx = Context::new(&p.arm, &p.dynamics);
    suite::report(&p, &ctx, "computed-torque", None).unwrap()
}

fn peak(r: &Report) -> f64 {
    let s = r.simulation.as_ref().unwrap();
    s.tau.iter().flatten().fold(0.0, |m: f64, x| m.max(x.abs()))
}

fn max_error(r: &Report) -> f64 {
    let s = r.simulation.as_ref().unwrap();
    s.e.iter().flatten().fold(0.0, |m: f64, x| m.max(x.abs()))
}

#[test]
fn a_run_that_needs_more_than_the_effort_is_not_pass() {
    let free = report(None);
    assert_eq!(free.verdict(), Verdict::Pass, "{}", free.verdict_meaning());
    let peak = peak(&free);
    assert!(peak > 1.0, "peak |τ| = {peak}");

    // A limit above every command changes nothing: the same run, PASS.
    let roomy = report(Some(2.0 * peak));
    assert!(roomy.simulation.as_ref().unwrap().effort_exceeded.is_none());
    assert_eq!(
        roomy.simulation.as_ref().unwrap().e,
        free.simulation.as_ref().unwrap().e
    );
    assert_eq!(roomy.verdict(), Verdict::Pass);

    // Below the peak: the first excess is recorded where the command first passed the limit, the
    // plant got less torque than the law asked for (the error grows beyond the free run's), and
    // the verdict is not PASS, decided by the simulation.
    let tight = report(Some(0.5 * peak));
    let x = tight
        .simulation
        .as_ref()
        .unwrap()
        .effort_exceeded
        .clone()
        .expect("the command exceeded the limit");
    assert!(x.tau.abs() > x.limit && x.limit == 0.5 * peak, "{x:?}");
    let s = tight.simulation.as_ref().unwrap();
    let first =
        s.t.iter()
            .zip(&s.tau)
            .find(|(_, tau)| tau.iter().any(|v| v.abs() > 0.5 * peak))
            .map(|(t, _)| *t)
            .unwrap();
    assert!(
        x.t <= first,
        "recorded at {} but a kept sample exceeded at {first}",
        x.t
    );
    assert!(max_error(&tight) > max_error(&free));
    assert_eq!(s.effort_limits, Some(vec![Some(0.5 * peak); 2]));
    assert!(free.simulation.as_ref().unwrap().effort_limits.is_none());
    assert_eq!(tight.theorem_verdict(), Verdict::Pass);
    assert_eq!(tight.implementation_verdict(), Verdict::Pass);
    assert_ne!(tight.verdict(), Verdict::Pass);
    assert_eq!(tight.deciding_part(), Some("simulation"));
    assert!(
        tight
            .verdict_meaning()
            .contains("exceeded the effort limit"),
        "{}",
        tight.verdict_meaning()
    );
}

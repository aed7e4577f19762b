//! Effort limits: the report's simulation delivers at most each joint's declared effort (the
//! command saturated there, as a drive delivers it), records the first command beyond a limit,
//! and a report whose run needed more is not PASS, whatever the theorem and the implementation
//! say: the theorems assume the command is delivered. The laws of the inverse-dynamics form
//! whose theorem claims error bounds also certify sup |τᵢ| over the claimed error box against each
//! limit, before any simulation.

use armgen_certify::verdict::Verdict;
use armgen_reports::render::Report;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::Context;

/// Computed torque on two_link at 1 ms with every joint limited to `limit` (None: no limit).
fn report(limit: Option<f64>) -> Report {
    report_of("computed-torque", limit)
}

/// `slug` on two_link at 1 ms with every joint limited to `limit` (None: no limit).
fn report_of(slug: &str, limit: Option<f64>) -> Report {
    let mut p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    for b in &mut p.arm.bodies {
        b.effort_limit = limit;
    }
    let ctx = Context::new(&p.arm, &p.dynamics);
    suite::report(&p, &ctx, slug, None).unwrap()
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

/// The certified sup |τᵢ| of the effort rows bounds every command of the report's own run (the
/// run stays inside the claims' error box, which the theorem certifies), so it is at least the
/// run's peak; a limit above it passes the row, a limit between the run's peak and it leaves the
/// row INCONCLUSIVE (the box is larger than the motion) and the report not PASS; an arm without
/// limits has no such row.
#[test]
fn the_certified_command_bound_covers_the_run_and_decides_the_effort_rows() {
    let rows = |r: &Report| {
        r.conditions
            .iter()
            .filter(|c| c.name.starts_with("sup |τ_"))
            .cloned()
            .collect::<Vec<_>>()
    };
    let mut undecided_seen = 0;
    for slug in ["approximate-ct", "lyapunov-spr", "craig-small-gain"] {
        let free = report_of(slug, None);
        assert!(rows(&free).is_empty(), "{slug}: no limit, no row");
        let run_peak: Vec<f64> = (0..2)
            .map(|j| {
                let s = free.simulation.as_ref().unwrap();
                s.tau.iter().fold(0.0, |m: f64, r| m.max(r[j].abs()))
            })
            .collect();
        let roomy = report_of(slug, Some(1e6));
        let r = rows(&roomy);
        assert_eq!(r.len(), 2, "{slug}: one row per limited joint");
        for (j, c) in r.iter().enumerate() {
            assert_eq!(c.verdict, Verdict::Pass, "{slug}: {c:?}");
            assert!(
                c.lhs >= run_peak[j],
                "{slug} joint {}: certified sup {} below the run's peak {}",
                j + 1,
                c.lhs,
                run_peak[j]
            );
            let entry = &roomy.bounds[&format!("tau_max_{}", j + 1)];
            assert_eq!(entry.certified.map(|b| b[1]), Some(c.lhs));
        }
        assert_eq!(
            roomy.verdict(),
            free.verdict(),
            "{slug}: a roomy limit changes nothing"
        );
        // Between the run's peak and the certified bound: the run is not saturated, the row is
        // not decided.
        let sup = r.iter().map(|c| c.lhs).fold(f64::INFINITY, f64::min);
        let top = run_peak.iter().copied().fold(0.0, f64::max);
        eprintln!(
            "{slug}: run peak |τ| = {run_peak:?}, certified sup = {:?}",
            r.iter().map(|c| c.lhs).collect::<Vec<_>>()
        );
        if sup > 1.05 * top {
            undecided_seen += 1;
            // Halfway between the run's peak (with 2 % room) and the certified bound.
            let mid = report_of(slug, Some((0.5 * (sup + 1.02 * top)).min(sup * 0.99)));
            assert!(
                mid.simulation.as_ref().unwrap().effort_exceeded.is_none(),
                "{slug}: {:?}",
                mid.simulation.as_ref().unwrap().effort_exceeded
            );
            let undecided = rows(&mid)
                .iter()
                .any(|c| c.verdict == Verdict::Inconclusive);
            assert!(undecided, "{slug}: {:?}", rows(&mid));
            assert_ne!(mid.verdict(), Verdict::Pass, "{slug}");
        }
    }
    assert!(
        undecided_seen > 0,
        "no law had a certified bound above its run's peak"
    );
}

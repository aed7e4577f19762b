//! What a PASS rests on, checked over the whole catalogue on the two-link arm: every theory's
//! declared conclusion conditions are carried by rows of its checks, removing any one of them
//! turns a PASS into INCONCLUSIVE, and rows that cannot fail (gain signs) are inputs, not checks.
//! A DCAL check on a two-link arm with a narrow joint box shows the containment condition
//! deciding the verdict.

use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::Gains;
use armgen_theory::checks::{overall_verdict, Role};
use armgen_theory::{self as theory, run_check, Context};

const TWO_LINK: &str = include_str!("../../generated/src/two_link/arm.toml");

fn arm(text: &str) -> armgen_gen::model::Arm {
    armgen_gen::describe::parse_toml("arm.toml", text).expect("two-link description parses")
}

#[test]
fn removing_any_conclusion_condition_turns_pass_into_inconclusive() {
    let arm = arm(TWO_LINK);
    let dynamics = armgen_gen::dynamics::derive(&arm);
    let ctx = Context::new(&arm, &dynamics);
    let mut passes = 0;
    let mut mutations = 0;
    for th in theory::all() {
        let slug = th.spec().slug;
        let input = th.default_gains_for(&ctx);
        let gains = Gains::resolve(th.spec(), arm.dof(), arm.params.len(), &input)
            .unwrap_or_else(|e| panic!("{slug}: example gains refused: {e:?}"));
        let checks = run_check(th, &ctx, &gains);
        let ids: Vec<String> = th
            .conclusions(&arm)
            .iter()
            .map(|c| c.id.to_string())
            .collect();
        assert!(!ids.is_empty(), "{slug} declares no conclusion condition");
        // Gain signs are refused before a theory runs: they are inputs, never counted checks.
        for g in th.spec().gains {
            if g.sign == armgen_gen::controllers::Sign::Positive {
                for c in &checks.conditions {
                    if c.name.ends_with(&format!("{} > 0", g.symbol)) && c.name.len() < 40 {
                        assert_eq!(
                            c.role,
                            Role::Input,
                            "{slug}: `{}` counted as a check",
                            c.name
                        );
                    }
                }
            }
        }
        if overall_verdict(&checks.conditions, &checks.lmis, &ids) != Verdict::Pass {
            continue;
        }
        passes += 1;
        for id in &ids {
            let carried = checks
                .conditions
                .iter()
                .filter(|c| c.id.as_deref() == Some(id))
                .count()
                + checks
                    .lmis
                    .iter()
                    .filter(|l| l.id.as_deref() == Some(id))
                    .count();
            assert!(
                carried > 0,
                "{slug}: conclusion `{id}` is carried by no row"
            );
            let mut mutated = checks.clone();
            mutated.conditions.retain(|c| c.id.as_deref() != Some(id));
            mutated.lmis.retain(|l| l.id.as_deref() != Some(id));
            assert_eq!(
                overall_verdict(&mutated.conditions, &mutated.lmis, &ids),
                Verdict::Inconclusive,
                "{slug}: PASS without its conclusion `{id}`"
            );
            mutations += 1;
        }
    }
    // The two-link reports: 19 of the 21 theories PASS there (the two corrective controllers
    // need motor / elasticity models the arm does not have).
    assert!(passes >= 19, "only {passes} theories PASS on two_link");
    assert!(mutations >= 80, "only {mutations} mutations");
}

/// The same arm with both joint boxes narrowed to ±`half` rad around 0 (the desired trajectory
/// swings ±1 rad), so the model is no longer periodic over the box and the constants hold on it
/// only.
fn narrowed(half: f64) -> String {
    let full =
        "q = [[-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793]]";
    assert!(TWO_LINK.contains(full));
    TWO_LINK.replace(full, &format!("q = [[-{half}, {half}], [-{half}, {half}]]"))
}

#[test]
fn dcal_on_a_narrow_box_is_decided_by_containment() {
    let th = theory::theory("dcal").unwrap();
    for (half, expect) in [(1.5, Verdict::Pass), (1.02, Verdict::Fail)] {
        let arm = arm(&narrowed(half));
        let dynamics = armgen_gen::dynamics::derive(&arm);
        let ctx = Context::new(&arm, &dynamics);
        let gains = Gains::resolve(
            th.spec(),
            arm.dof(),
            arm.params.len(),
            &th.default_gains_for(&ctx),
        )
        .unwrap();
        let checks = run_check(th, &ctx, &gains);
        let ids: Vec<String> = th
            .conclusions(&arm)
            .iter()
            .map(|c| c.id.to_string())
            .collect();
        assert!(ids.iter().any(|i| i == "containment"), "{ids:?}");
        let c = checks
            .conditions
            .iter()
            .find(|c| c.id.as_deref() == Some("containment"))
            .expect("a containment row");
        // The room is the box's half-width minus the trajectory's amplitude (1 rad).
        assert!((c.rhs - (half - 1.0)).abs() < 1e-12, "{c:?}");
        assert_eq!(c.verdict, expect, "{c:?}");
        assert_eq!(
            overall_verdict(&checks.conditions, &checks.lmis, &ids),
            expect,
            "half-width {half}: {:#?}",
            checks.conditions
        );
    }
}

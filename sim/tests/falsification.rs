//! The guard against the next wrong PASS: for every controller of the catalogue on the two-link
//! arm, gain sets and control periods are drawn around the example gains (every gain scaled by a
//! common factor in [1/4, 4] and its own in [0.7, 1.4], the period in [0.2, 20] ms, all
//! log-uniform, seeded; the implementation model cycles through q̇ measured or differenced, with
//! a one-period delay or none); for each instance whose theorem and implementation are both PASS, the
//! sampled loop is simulated at its period from worst-case starts: the scenario's initial error
//! with every sign pattern (the same per-joint magnitudes, so the same norm the initial-condition
//! rows bound), against the plant at every corner of the verified parameter set (the model θ̂
//! alone for a law that assumes an exact model). Each run must reach its end inside the region
//! the certified constants hold on (the joint box and the speed bound: the simulation stops
//! where it leaves them), and a run that starts off the trajectory must end with a tracking error
//! below its initial one (every PASS here claims convergence to a set smaller than the start's),
//! and no sample may exceed a bound the theorem claims for all t (its `Checks::claims`: sup ‖e‖,
//! sup ‖ė‖ on the invariant set, L∞ bounds). An ultimate bound (as t → ∞) cannot be contradicted
//! by a finite run and is not checked. A PASS that a run contradicts is a bug in a check, not a
//! tolerance to widen.
//!
//! `cargo test` draws 6 instances per controller; `ARMGEN_FALSIFY_INSTANCES=50` draws 50.

use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{GainInput, GainValue, Gains};
use armgen_gen::model::{Sampling, Velocity};
use armgen_reports::render::ClaimCheck;
use armgen_sim::suite::{self, BundledArm, Prepared};
use armgen_theory::checks::overall_verdict;
use armgen_theory::scenario::Scenario;
use armgen_theory::{self as theory, Context, Theory};
use rand::{Rng, SeedableRng};

/// Instances drawn per controller.
fn instances() -> usize {
    std::env::var("ARMGEN_FALSIFY_INSTANCES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(6)
}

fn log_uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

/// The example gains with every value scaled by `common` and a factor of its own.
fn scaled(input: &GainInput, common: f64, rng: &mut impl Rng) -> GainInput {
    let mut out = input.clone();
    for (value, _) in out.values_mut() {
        let f = common * log_uniform(rng, 0.7, 1.4);
        *value = match value {
            GainValue::Scalar(x) => GainValue::Scalar(*x * f),
            GainValue::Vector(v) => GainValue::Vector(v.iter().map(|x| x * f).collect()),
            GainValue::Matrix(m) => GainValue::Matrix(
                m.iter()
                    .map(|r| r.iter().map(|x| x * f).collect())
                    .collect(),
            ),
        };
    }
    out
}

/// The plants a PASS must hold for: the corners of the verified set Θ(ε_θ) around θ̂ when the
/// law verifies a parameter error `theta_error`, else the model itself.
fn plants(p: &Prepared, gains: &Gains, sc: &Scenario) -> Vec<Vec<f64>> {
    let Some(eps) = gains.values.get("theta_error").and_then(|v| match v {
        GainValue::Scalar(x) => Some(*x),
        _ => None,
    }) else {
        return vec![sc.theta_hat.clone()];
    };
    let boxes = theory::model_error::theta_box(&p.arm, &sc.theta_hat, eps);
    (0..1usize << boxes.len())
        .map(|mask| {
            boxes
                .iter()
                .enumerate()
                .map(|(i, b)| if mask >> i & 1 == 1 { b.hi() } else { b.lo() })
                .collect()
        })
        .collect()
}

/// The scenario with the initial error `signs ⊙ e(0)` (and `signs ⊙ ė(0)`) and the plant `theta`.
fn start(sc: &Scenario, signs: &[f64], theta: &[f64]) -> Scenario {
    let mut s = sc.clone();
    for (i, sign) in signs.iter().enumerate() {
        let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
        s.q0[i] = qd - sign * (qd - sc.q0[i]);
        s.qd0[i] = qdd - sign * (qdd - sc.qd0[i]);
    }
    s.theta_plant = theta.to_vec();
    s
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// One drawn instance: `None` when it is not a PASS (nothing to falsify), else the runs that
/// contradict it.
fn falsify(
    th: &dyn Theory,
    (period, sampling): (f64, Sampling),
    input: &GainInput,
) -> Option<Vec<String>> {
    let mut p = Prepared::bundled(BundledArm::find("two_link").unwrap());
    p.arm.control_period = Some(period);
    p.arm.sampling = sampling;
    let ctx = Context::new(&p.arm, &p.dynamics);
    let gains = Gains::resolve(th.spec(), p.arm.dof(), p.arm.params.len(), input).ok()?;
    // The report's theorem and implementation verdicts, without its own run: the runs below
    // are the test.
    // The sampled-loop certificate first: it is cheap, and not PASS for any law whose sampled
    // loop is not modelled. Then the theorem, and the implementation with its claims.
    let no_claims = theory::Checks::default();
    if theory::implementation(th, &ctx, &gains, period, &no_claims).verdict != Verdict::Pass {
        return None;
    }
    let checks = theory::run_check(th, &ctx, &gains);
    if theory::implementation(th, &ctx, &gains, period, &checks).verdict != Verdict::Pass {
        return None;
    }
    let ids: Vec<String> = th
        .conclusions(&p.arm)
        .iter()
        .map(|c| c.id.to_string())
        .collect();
    if overall_verdict(&checks.conditions, &checks.lmis, &ids) != Verdict::Pass {
        return None;
    }
    let sc = th.scenario(&p.arm);
    let n = p.arm.dof();
    let mut contradictions = Vec::new();
    let effort = armgen_sim::simulate::effort_limits(&p.arm);
    let limits = armgen_sim::simulate::Limits::of(&p.arm.region, &effort);
    // A start on the trajectory has one sign pattern.
    let e0 = (0..n).any(|i| {
        let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
        qd != sc.q0[i] || qdd != sc.qd0[i]
    });
    let patterns = if e0 { 1usize << n } else { 1 };
    for theta in plants(&p, &gains, &sc) {
        for mask in 0..patterns {
            let signs: Vec<f64> = (0..n)
                .map(|i| if mask >> i & 1 == 1 { -1.0 } else { 1.0 })
                .collect();
            let s = start(&sc, &signs, &theta);
            let run = suite::simulate_bundled("two_link", th, &gains, &s, limits)
                .expect("every two-link controller is simulated");
            let what = format!(
                "{} at T = {period:e} s ({}), gains {:?}, θ = {theta:?}, signs {signs:?}",
                th.spec().slug,
                sampling.describe(),
                gains.values
            );
            if let Some(t) = run.stopped_at {
                let cause = run.stop_cause.as_deref().unwrap_or("stopped");
                contradictions.push(format!("{what}: the run stopped at t = {t} s: {cause}"));
                continue;
            }
            // Every bound the theorem claims for all t holds at every sample of the run: the
            // report's own rule, with the theorem PASS as it is here.
            for c in &checks.claims {
                let check = ClaimCheck::of(c.clone(), Some(&run), Verdict::Pass);
                if let (Some(Verdict::Fail), Some([peak, t])) = (check.verdict, check.observed) {
                    contradictions.push(format!(
                        "{what}: {} reached {peak:e} at t = {t} s above the claimed {} ({})",
                        c.signal.symbol(),
                        c.value,
                        c.name
                    ));
                }
            }
            let (first, last) = (norm(&run.e[0]), norm(run.e.last().unwrap()));
            if e0 && last >= first {
                contradictions.push(format!(
                    "{what}: ‖e‖ grew from {first:e} to {last:e} over the run"
                ));
            }
        }
    }
    Some(contradictions)
}

#[test]
fn no_simulation_contradicts_a_pass() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed_f415);
    let prep = Prepared::bundled(BundledArm::find("two_link").unwrap());
    let ctx = Context::new(&prep.arm, &prep.dynamics);
    let (mut tried, mut simulated) = (0, 0);
    let mut passes = Vec::new();
    let mut contradictions = Vec::new();
    for th in theory::all()
        .into_iter()
        .filter(|t| t.spec().applies_to(&prep.arm))
    {
        let base = th.default_gains_for(&ctx);
        let mut passed = 0;
        for _ in 0..instances() {
            let period = log_uniform(&mut rng, 2e-4, 2e-2);
            let common = log_uniform(&mut rng, 0.25, 4.0);
            let input = scaled(&base, common, &mut rng);
            // Each implementation model (q̇ measured or differenced, a delay or none) in turn.
            let sampling = Sampling {
                velocity: if tried % 2 == 1 {
                    Velocity::Difference
                } else {
                    Velocity::Measured
                },
                delay: tried % 4 >= 2,
            };
            tried += 1;
            if let Some(c) = falsify(th, (period, sampling), &input) {
                passed += 1;
                contradictions.extend(c);
            }
        }
        simulated += passed;
        passes.push(format!("{}: {passed}", th.spec().slug));
    }
    eprintln!("{tried} instances drawn; PASS instances simulated per controller: {passes:?}");
    assert!(
        contradictions.is_empty(),
        "{} runs contradict a PASS:\n{}",
        contradictions.len(),
        contradictions.join("\n")
    );
    // The test must have something to falsify: computed torque passes over most of the drawn
    // range (per joint the held loop is stable for T < 2/k_v, and k_v ≤ 4·1.4·20 here), about
    // one instance in every controller's count; the model-error laws pass only at periods near
    // the bottom of the range (their drift bound), rarely drawn.
    assert!(
        simulated * 2 >= instances(),
        "only {simulated} PASS instances: {passes:?}"
    );
}

//! The flexible robot model of Campion & Bastin (1989), (6)-(7), closed with a generated
//! controller, and the μ sweep that finds where tracking is actually lost.
//!
//! Plant: M(q, p) q̈ + f(q, q̇, p) = v + μC1 v̇ (6), μ²C2 v̈ + μC1 v̇ + v = u (7), with diagonal
//! C1 = c1·I, C2 = c2·I (the numbers of `armgen_theory::campion_bastin::FLEX_C1/C2`). The
//! controller runs at the period `dt` and its command u is held over the period, the plant is
//! integrated with error control in between (the kernel [`armgen::closed_loop`], as in
//! [`crate::simulate::run`]; the step follows the parasitic mode ω = 1/(μ√c2) by itself).
//! v(0) = u(0), v̇(0) = 0 (y(0) = 0 in the paper's variables), q(0), q̇(0) from the scenario.

use crate::simulate::{desired, Scenario, SimFailure};
use armgen::closed_loop::{self, LoopOptions};
use armgen::{Controller, Desired, Dynamics, State, Vector};
use armgen_reports::render::fmt_num;
use armgen_theory::campion_bastin::{FLEX_C1, FLEX_C2};
use armgen_theory::Checks;

/// What one flexible run did.
#[derive(Clone, Debug, PartialEq)]
pub struct FlexRun {
    /// μ.
    pub mu: f64,
    /// sup over the run of ‖x‖ = ‖[e; ė]‖.
    pub max_x: f64,
    /// max |eᵢ| over the last period (the tail), rad.
    pub tail_err: f64,
    /// The run stopped early (diverged), with why.
    pub failure: Option<SimFailure>,
}

/// Tracking counts as lost when the run diverges or max |eᵢ| over the last period exceeds this, rad.
pub const LOST_TOL: f64 = 0.05;

impl FlexRun {
    /// Whether tracking was kept.
    pub fn kept(&self) -> bool {
        self.failure.is_none() && self.tail_err <= LOST_TOL
    }
}

/// Runs the flexible closed loop for `duration` s; `observe(t, state, desired, controller)` sees
/// every controller step. The tail is the last `tail` seconds.
#[allow(clippy::too_many_arguments)]
pub fn run_flexible<const N: usize, const P: usize, D, C>(
    plant: &D,
    controller: &mut C,
    sc: &Scenario,
    mu: f64,
    duration: f64,
    tail: f64,
    mut observe: impl FnMut(f64, &State<N>, &Desired<N>, &C),
) -> FlexRun
where
    D: Dynamics<N, P>,
    C: Controller<N>,
{
    let (c1, c2) = (FLEX_C1, FLEX_C2);
    let q0 = Vector::<N>::from_fn(|i, _| sc.q0[i]);
    let qd0 = Vector::<N>::from_fn(|i, _| sc.qd0[i]);
    let mut out = FlexRun {
        mu,
        max_x: 0.0,
        tail_err: 0.0,
        failure: None,
    };
    // The transmission starts at rest under the first command (v(0) = u(0), v̇(0) = 0), so the
    // first sample is taken before the loop starts.
    let d0: Desired<N> = desired(&sc.trajectory, 0.0);
    // q̇ and the command as the implementation model gives them.
    let mut sampler = crate::simulate::sampler(sc, &q0, &qd0);
    let m0 = sampler.measure(&q0, &qd0);
    let mut first = Some(sampler.apply(controller.step(0.0, sc.dt, &m0, &d0)));
    let v0 = first.unwrap_or_else(Vector::<N>::zeros);
    let opts = LoopOptions::new(sc.dt, duration);
    let mut why = None;
    let result = closed_loop::run(
        [q0, qd0, v0, Vector::<N>::zeros()],
        &opts,
        |_, t, x| {
            let des: Desired<N> = desired(&sc.trajectory, t);
            let state = State { q: x[0], qd: x[1] };
            let u = match first.take() {
                Some(u) => u,
                None => {
                    let m = sampler.measure(&state.q, &state.qd);
                    sampler.apply(controller.step(t, sc.dt, &m, &des))
                }
            };
            observe(t, &state, &des, controller);
            let e = des.q - state.q;
            let ed = des.qd - state.qd;
            out.max_x = out.max_x.max((e.norm_squared() + ed.norm_squared()).sqrt());
            if t >= duration - tail - 1e-12 {
                out.tail_err = out.tail_err.max(e.amax());
            }
            if !u.iter().all(|x| x.is_finite()) || state.qd.amax() > 1e3 {
                why = Some(
                    "the closed loop diverged (|q̇| > 1000 rad/s or a non-finite command)"
                        .to_string(),
                );
                return None;
            }
            Some(u)
        },
        |_, x, u| {
            let (v, w) = (x[2], x[3]);
            let qdd = plant.forward_dynamics(&x[0], &x[1], &(v + w * (mu * c1)))?;
            let wd = (u - v - w * (mu * c1)) / (mu * mu * c2);
            Some([x[1], qdd, w, wd])
        },
    );
    if let Err(stop) = result {
        out.failure = Some(SimFailure {
            t: stop.t,
            why: why.unwrap_or_else(|| stop.cause.describe().to_string()),
        });
    }
    out
}

/// Duration of each sweep run, s (five periods of the book trajectory).
pub const SWEEP_DURATION: f64 = 10.0;
/// Smallest μ of the sweep.
pub const SWEEP_START: f64 = 1e-2;

/// The sweep: μ = SWEEP_START·2^k until tracking is lost (or μ > 10), then 6 bisections between
/// the last kept and the first lost μ. `run(μ)` simulates one μ. Returns the runs in order and the
/// bracket [last kept, first lost] (`None` if tracking was never lost or lost at the start).
pub fn sweep(mut run: impl FnMut(f64) -> FlexRun) -> (Vec<FlexRun>, Option<[f64; 2]>) {
    let mut runs = Vec::new();
    let mut mu = SWEEP_START;
    let mut last_ok = None;
    let mut first_lost = None;
    while mu <= 10.0 {
        let r = run(mu);
        let kept = r.kept();
        runs.push(r);
        if kept {
            last_ok = Some(mu);
            mu *= 2.0;
        } else {
            first_lost = Some(mu);
            break;
        }
    }
    let (Some(mut lo), Some(mut hi)) = (last_ok, first_lost) else {
        return (runs, None);
    };
    for _ in 0..6 {
        let mid = (lo * hi).sqrt();
        let r = run(mid);
        let kept = r.kept();
        runs.push(r);
        if kept {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (runs, Some([lo, hi]))
}

macro_rules! sweep_arm {
    ($arm:ident, $gains:expr, $sc:expr) => {{
        use a::controllers::campion_bastin as cb;
        use armgen_arms::$arm as a;
        let theta_hat =
            armgen::nalgebra::SVector::<f64, { a::PARAMS }>::from_fn(|i, _| $sc.theta_hat[i]);
        let plant = a::Model {
            theta: armgen::nalgebra::SVector::from_fn(|i, _| $sc.theta_plant[i]),
        };
        let gains = cb::Gains::from_fn(|name: &str, i: usize, j: usize| $gains.get(name, i, j));
        let tail = $sc.trajectory.period().unwrap_or(2.0);
        Some(sweep(|mu| {
            let mut c = cb::CampionBastin::new(gains, theta_hat);
            run_flexible(
                &plant,
                &mut c,
                $sc,
                mu,
                SWEEP_DURATION,
                tail,
                |_, _, _, _| {},
            )
        }))
    }};
}

/// Runs the sweep for a bundled arm with the generated controller, `None` for other arms.
pub fn sweep_bundled(
    arm: &str,
    gains: &armgen_gen::controllers::Gains,
    sc: &Scenario,
) -> Option<(Vec<FlexRun>, Option<[f64; 2]>)> {
    match arm {
        "two_link" => sweep_arm!(two_link, gains, sc),
        "puma560" => sweep_arm!(puma560, gains, sc),
        "panda" => sweep_arm!(panda, gains, sc),
        _ => None,
    }
}

/// Appends the simulated sweep to the report beside the computed μ* (bound `mu_star`).
pub fn side_by_side(
    arm: &str,
    gains: &armgen_gen::controllers::Gains,
    sc: &Scenario,
    checks: &mut Checks,
) {
    let mu_star = checks
        .bounds
        .get("mu_star")
        .and_then(|b| b.certified)
        .map(|c| c[0]);
    let Some((runs, bracket)) = sweep_bundled(arm, gains, sc) else {
        return;
    };
    let mut s = format!(
        "\n\n**Computed μ* beside the simulated limit (flexible model (6)-(7), C1 = {} s·I, C2 = {} s²·I).** \
         Each run: {} s of the scenario above with the flexible plant, RK4 with sub-steps (ω h ≤ 0.25), \
         the same generated controller; tracking counts as lost when the run diverges or max |eᵢ| over the last \
         period exceeds {} rad. Sweep μ = {}·2^k, then 6 geometric bisections ({} runs).\n\n\
         | μ | sup ‖x‖ | max |e| over the last period (rad) | tracking |\n|---|---|---|---|\n",
        fmt_num(FLEX_C1),
        fmt_num(FLEX_C2),
        fmt_num(SWEEP_DURATION),
        fmt_num(LOST_TOL),
        fmt_num(SWEEP_START),
        runs.len()
    );
    let mut sorted = runs.clone();
    sorted.sort_by(|a, b| a.mu.total_cmp(&b.mu));
    for r in &sorted {
        s.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            fmt_num(r.mu),
            fmt_num(r.max_x),
            fmt_num(r.tail_err),
            match &r.failure {
                Some(f) => format!("lost (diverged at t = {} s)", fmt_num(f.t)),
                None if r.kept() => "kept".into(),
                None => "lost".into(),
            }
        ));
    }
    let sim = match bracket {
        Some([lo, hi]) => {
            checks.bounds.insert(
                "mu_sim".into(),
                armgen_reports::render::BoundEntry {
                    certified: None,
                    sampled: Some([lo, hi]),
                    method: format!(
                        "simulation sweep of the flexible model: tracking kept at μ = {}, lost at μ = {}",
                        fmt_num(lo),
                        fmt_num(hi)
                    ),
                    description: Some(
                        "simulated flexibility limit μ_sim (sampled: one trajectory, one initial condition; not a bound)"
                            .into(),
                    ),
                },
            );
            format!("between {} and {}", fmt_num(lo), fmt_num(hi))
        }
        None => "not found in the sweep range".into(),
    };
    let ratio = match (mu_star, bracket) {
        (Some(m), Some([lo, _])) if m > 0.0 => format!(
            " The certified μ* is {} times smaller than the simulated limit: the sufficient condition is conservative \
             by that factor (the sweep is one trajectory and one initial condition, so μ_sim is not a bound; μ* is).",
            fmt_num(lo / m)
        ),
        _ => String::new(),
    };
    let ratio = match mu_star {
        Some(m) if m < 1e-6 => format!(
            "{ratio} **In practice the certified result is vacuous for this arm and these gains**: μ* = {} is far below \
             any physical transmission (and below what an explicit simulation resolves). The causes are visible in the \
             bounds: k1 (Lemma 1) is dominated by products of worst-case norms over D(c) (see its breakdown), and in \
             armgen's Lemma 3 the bound on ‖x‖ grows like √μ·‖P‖k1, so μ* scales like δ*²α1α2/(2(‖P‖k1)²).",
            fmt_num(m)
        ),
        _ => ratio,
    };
    s.push_str(&format!(
        "\n| | μ |\n|---|---|\n| computed μ* (certified, Theorem 1 as derived by armgen) | {} |\n| simulated limit μ_sim | {} |\n\n{}",
        mu_star.map(fmt_num).unwrap_or_else(|| "not computed".into()),
        sim,
        ratio
    ));
    checks.certificates.push_str(&s);
}

//! Closed-loop simulation of a generated plant with a generated controller.
//!
//! The controller runs at the scenario's control period T (`Scenario::dt`) and its command is
//! held over the period (zero-order hold, as a digital controller runs), given q̇ and applied as
//! the scenario's implementation model says (`Scenario::sampling`, [`Sampler`]); the plant is integrated
//! in between with error control ([`armgen::closed_loop`], the kernel every armgen simulation
//! shares). The plant sees the command minus a bounded disturbance τ_d (robot:
//! M q̈ + C q̇ + G + F + τ_d = τ). A non-finite or diverging state, a non-finite command or a
//! singular mass matrix stops the run and says when and why.

use armgen::closed_loop::{self, LoopOptions, Sampler, Stop};
use armgen::{Controller, Desired, Dynamics, State, Vector};
use armgen_gen::model::{Region, Velocity};
use armgen_reports::render::{EffortExceeded, Simulation};
pub use armgen_theory::scenario::Scenario;
use armgen_theory::trajectory::Trajectory;
use serde::Serialize;

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimFailure {
    /// Time of the failure, s.
    pub t: f64,
    /// What happened.
    pub why: String,
}

/// One step as seen by an observer: time, measured state, desired sample, command.
pub struct Step<'a, const N: usize> {
    /// Time, s.
    pub t: f64,
    /// Plant state at `t`.
    pub state: &'a State<N>,
    /// Desired sample at `t`.
    pub desired: &'a Desired<N>,
    /// Command held over [t, t + T).
    pub tau: &'a Vector<N>,
    /// Disturbance at `t`.
    pub tau_d: &'a Vector<N>,
}

/// Runs the closed loop on [`armgen::closed_loop`]: the controller at the period `sc.dt`, its
/// command held, the plant integrated with error control in between; `observe` sees every sample
/// together with the controller right after the `step` call that computed `tau` (so an adaptive
/// controller's estimate is already θ̂(t + T)). The disturbance acts continuously in time.
pub fn run<const N: usize, const P: usize, D, C>(
    plant: &D,
    controller: &mut C,
    sc: &Scenario,
    observe: impl FnMut(&Step<'_, N>, &C),
) -> Result<(), SimFailure>
where
    D: Dynamics<N, P>,
    C: Controller<N>,
{
    run_in_region(plant, controller, sc, Limits::default(), observe).map(|_| ())
}

/// The sampler of `sc`'s implementation model for a run from `q0`, `qd0` (every harness's).
pub fn sampler<const N: usize>(sc: &Scenario, q0: &Vector<N>, qd0: &Vector<N>) -> Sampler<N> {
    Sampler::new(
        sc.dt,
        sc.sampling.velocity == Velocity::Difference,
        sc.sampling.delay,
        q0,
        qd0,
    )
}

/// What a run is held to besides its scenario.
#[derive(Clone, Copy, Debug, Default)]
pub struct Limits<'a> {
    /// The region the report's certified bounds hold on: the run stops where the state leaves it.
    pub region: Option<&'a Region>,
    /// Each joint's effort limit, |τ_i| ≤ this (N·m, or N for a prismatic joint;
    /// `f64::INFINITY` where none is declared): the plant receives the command saturated there,
    /// as a drive delivers it, and the first sample whose command exceeded a limit is recorded.
    pub effort: Option<&'a [f64]>,
}

impl<'a> Limits<'a> {
    /// The region and the effort limits an arm declares.
    pub fn of(region: &'a Region, effort: &'a [f64]) -> Limits<'a> {
        Limits {
            region: Some(region),
            effort: Some(effort),
        }
    }
}

/// Each joint's effort limit (`f64::INFINITY` where the description gives none), for [`Limits`].
pub fn effort_limits(arm: &armgen_gen::model::Arm) -> Vec<f64> {
    arm.bodies
        .iter()
        .map(|b| b.effort_limit.unwrap_or(f64::INFINITY))
        .collect()
}

/// [`run`] held to `limits`: stopped at the first sample whose state leaves the region (when
/// given): q outside a joint's box (joints whose box is a full turn or more are not bounded in q)
/// or |q̇ᵢ| above its speed bound; the command saturated at the effort limits (when given), the
/// first excess returned. The region is where the report's certified bounds hold; a run that
/// leaves it is evidence against the report's claim, as a diverging one is; `observe` sees the
/// state that left it last, with the command held up to it. `observe` sees the command as the
/// controller computed it (before saturation).
pub fn run_in_region<const N: usize, const P: usize, D, C>(
    plant: &D,
    controller: &mut C,
    sc: &Scenario,
    limits: Limits<'_>,
    mut observe: impl FnMut(&Step<'_, N>, &C),
) -> Result<Option<EffortExceeded>, SimFailure>
where
    D: Dynamics<N, P>,
    C: Controller<N>,
{
    let mut left: Option<String> = None;
    let mut exceeded: Option<EffortExceeded> = None;
    let x0 = [
        Vector::<N>::from_fn(|i, _| sc.q0[i]),
        Vector::<N>::from_fn(|i, _| sc.qd0[i]),
    ];
    let opts = LoopOptions::new(sc.dt, sc.duration);
    let tau_d = |t: f64| Vector::<N>::from_fn(|i, _| sc.tau_d(i, t));
    let effort = Vector::<N>::from_fn(|i, _| {
        limits
            .effort
            .and_then(|e| e.get(i).copied())
            .unwrap_or(f64::INFINITY)
    });
    // The command held over the last period: what drove the state where it is.
    let mut held = Vector::<N>::zeros();
    let mut sampler = sampler(sc, &x0[0], &x0[1]);
    closed_loop::run(
        x0,
        &opts,
        |_, t, x| {
            let state = State { q: x[0], qd: x[1] };
            let desired: Desired<N> = desired(&sc.trajectory, t);
            if let Some(why) = limits.region.and_then(|r| outside(r, &x[0], &x[1])) {
                // The state that left the region is the run's last sample, with the command
                // that was held up to it; no new command is computed.
                observe(
                    &Step {
                        t,
                        state: &state,
                        desired: &desired,
                        tau: &held,
                        tau_d: &tau_d(t),
                    },
                    controller,
                );
                left = Some(why);
                return None;
            }
            // The controller sees the state as the implementation model gives it; the command
            // held is the one that acts in this period.
            let measured = sampler.measure(&x[0], &x[1]);
            let tau = sampler.apply(controller.step(t, sc.dt, &measured, &desired));
            held = tau;
            observe(
                &Step {
                    t,
                    state: &state,
                    desired: &desired,
                    tau: &tau,
                    tau_d: &tau_d(t),
                },
                controller,
            );
            if exceeded.is_none() {
                exceeded = (0..N)
                    .find(|&i| tau[i].abs() > effort[i])
                    .map(|i| EffortExceeded {
                        t,
                        joint: i,
                        tau: tau[i],
                        limit: effort[i],
                    });
            }
            // A NaN command stays NaN (the kernel stops on it); a finite one is clamped.
            Some(Vector::<N>::from_fn(|i, _| {
                if tau[i].is_nan() {
                    tau[i]
                } else {
                    tau[i].clamp(-effort[i], effort[i])
                }
            }))
        },
        |t, x, tau| {
            Some([
                x[1],
                plant.forward_dynamics(&x[0], &x[1], &(tau - tau_d(t)))?,
            ])
        },
    )
    .map(|_| exceeded.clone())
    .map_err(|stop| SimFailure {
        t: stop.t,
        why: left
            .take()
            .unwrap_or_else(|| stop.cause.describe().to_string()),
    })
}

/// Why the state `(q, qd)` is outside `region`, if it is (the first joint that is, q before q̇).
pub fn outside<const N: usize>(region: &Region, q: &Vector<N>, qd: &Vector<N>) -> Option<String> {
    let fmt = armgen_reports::render::fmt_num;
    for (i, [lo, hi]) in region.q.iter().enumerate().take(N) {
        let full_turn = hi - lo >= 2.0 * std::f64::consts::PI - 1e-9;
        if !full_turn && !(*lo..=*hi).contains(&q[i]) {
            return Some(format!(
                "the state left the region: q{} = {} outside its box [{}, {}]",
                i + 1,
                fmt(q[i]),
                fmt(*lo),
                fmt(*hi)
            ));
        }
    }
    for (i, bound) in region.qd.iter().enumerate().take(N) {
        if qd[i].abs() > *bound {
            return Some(format!(
                "the state left the region: |q̇{}| = {} above its speed bound {}",
                i + 1,
                fmt(qd[i].abs()),
                fmt(*bound)
            ));
        }
    }
    None
}

impl From<Stop> for SimFailure {
    fn from(s: Stop) -> SimFailure {
        SimFailure {
            t: s.t,
            why: s.cause.describe().into(),
        }
    }
}

/// Collects the report's samples (every `record_every`-th step).
pub struct Recorder {
    sim: Simulation,
    count: usize,
    every: usize,
    /// The last step seen when it was not kept: [`Recorder::finish`] keeps it, so the samples
    /// end at the run's last state (the last state before a stop).
    skipped: Option<Simulation>,
}

impl Recorder {
    /// A recorder keeping every `every`-th step.
    pub fn new(every: usize, description: String) -> Recorder {
        Recorder {
            sim: Simulation::empty(description),
            count: 0,
            every: every.max(1),
            skipped: None,
        }
    }

    /// Records the effort limits the run is held to (none when every one is infinite), for
    /// the torque plot.
    pub fn effort_limits(&mut self, limits: Option<&[f64]>) {
        self.sim.effort_limits = limits
            .filter(|l| l.iter().any(|x| x.is_finite()))
            .map(|l| l.iter().map(|&x| x.is_finite().then_some(x)).collect());
    }

    /// Records a step; `theta_hat` is the controller's estimate, if it has one.
    pub fn record<const N: usize>(&mut self, s: &Step<'_, N>, theta_hat: Option<&[f64]>) {
        let keep = self.count.is_multiple_of(self.every);
        self.count += 1;
        let sim = if keep {
            self.skipped = None;
            &mut self.sim
        } else {
            self.skipped.insert(self.sim.clone_empty())
        };
        let v = |x: &Vector<N>| x.iter().copied().collect::<Vec<f64>>();
        sim.t.push(s.t);
        sim.q.push(v(&s.state.q));
        sim.q_des.push(v(&s.desired.q));
        sim.qd_des.push(v(&s.desired.qd));
        sim.qd.push(v(&s.state.qd));
        sim.e.push(v(&(s.desired.q - s.state.q)));
        sim.tau.push(v(s.tau));
        if let Some(th) = theta_hat {
            sim.theta_hat.get_or_insert_with(Vec::new).push(th.to_vec());
        }
    }

    /// The samples, with the failure (if any) recorded (`stopped_at`, `stop_cause`) and appended to
    /// the description.
    pub fn finish(mut self, outcome: &Result<Option<EffortExceeded>, SimFailure>) -> Simulation {
        // The samples end at the run's last state, whether it ran to the end or stopped.
        if let Some(last) = self.skipped.take() {
            self.sim.append(last);
        }
        match outcome {
            Err(f) => {
                self.sim.description.push_str(&format!(
                    "\n\n**The simulation stopped at t = {} s: {}.**",
                    armgen_reports::render::fmt_num(f.t),
                    f.why
                ));
                self.sim.stopped_at = Some(f.t);
                self.sim.stop_cause = Some(f.why.clone());
            }
            Ok(Some(x)) => {
                self.sim
                    .description
                    .push_str(&format!("\n\n{}", x.sentence()));
                self.sim.effort_exceeded = Some(x.clone());
            }
            Ok(None) => {}
        }
        self.sim
    }
}

/// The desired sample of `traj` at time `t` (s), for `N` joints.
pub fn desired<const N: usize>(traj: &Trajectory, t: f64) -> Desired<N> {
    let j: [[f64; 5]; N] = core::array::from_fn(|i| traj.joint(i, t));
    let v = |k: usize| Vector::<N>::from_fn(|i, _| j[i][k]);
    Desired {
        q: v(0),
        qd: v(1),
        qdd: v(2),
        qddd: v(3),
        qdddd: v(4),
    }
}

//! Closed-loop simulation of a generated plant with a generated controller.
//!
//! The plant is integrated with classical RK4 at step `dt`; the controller runs once per step and
//! its command is held over the step (zero-order hold, as a digital controller would). The plant
//! sees the command minus a bounded disturbance τ_d (robot: M q̈ + C q̇ + G + F + τ_d = τ). A
//! non-finite state or a singular mass matrix stops the run and says when and why.

use armgen::{Controller, Desired, Dynamics, State, Vector};
use armgen_reports::render::Simulation;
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
    /// Command applied over [t, t + dt).
    pub tau: &'a Vector<N>,
    /// Disturbance at `t`.
    pub tau_d: &'a Vector<N>,
}

/// Runs the closed loop; `observe` sees every step together with the controller right after
/// the `step` call that computed `tau` (so an adaptive controller's estimate is already θ̂(t + dt)).
pub fn run<const N: usize, const P: usize, D, C>(
    plant: &D,
    controller: &mut C,
    sc: &Scenario,
    mut observe: impl FnMut(&Step<'_, N>, &C),
) -> Result<(), SimFailure>
where
    D: Dynamics<N, P>,
    C: Controller<N>,
{
    let mut state = State {
        q: Vector::<N>::from_fn(|i, _| sc.q0[i]),
        qd: Vector::<N>::from_fn(|i, _| sc.qd0[i]),
    };
    let steps = (sc.duration / sc.dt).round() as usize;
    let h = sc.dt;
    for k in 0..=steps {
        let t = k as f64 * h;
        let desired: Desired<N> = desired(&sc.trajectory, t);
        let tau = controller.step(t, h, &state, &desired);
        if !tau.iter().all(|x| x.is_finite()) {
            return Err(SimFailure {
                t,
                why: "the controller's command is not finite".into(),
            });
        }
        let tau_d = Vector::<N>::from_fn(|i, _| sc.tau_d(i, t));
        observe(
            &Step {
                t,
                state: &state,
                desired: &desired,
                tau: &tau,
                tau_d: &tau_d,
            },
            controller,
        );
        if k == steps {
            break;
        }
        let u = tau - tau_d;
        let f = |q: &Vector<N>, qd: &Vector<N>| plant.forward_dynamics(q, qd, &u);
        let fail = |t: f64| SimFailure {
            t,
            why: "the mass matrix is not positive definite (or the state is not finite)".into(),
        };
        let a1 = f(&state.q, &state.qd).ok_or_else(|| fail(t))?;
        let (q2, v2) = (state.q + state.qd * (0.5 * h), state.qd + a1 * (0.5 * h));
        let a2 = f(&q2, &v2).ok_or_else(|| fail(t))?;
        let (q3, v3) = (state.q + v2 * (0.5 * h), state.qd + a2 * (0.5 * h));
        let a3 = f(&q3, &v3).ok_or_else(|| fail(t))?;
        let (q4, v4) = (state.q + v3 * h, state.qd + a3 * h);
        let a4 = f(&q4, &v4).ok_or_else(|| fail(t))?;
        state.q += (state.qd + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
        state.qd += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
        if !(state.q.iter().chain(state.qd.iter()).all(|x| x.is_finite())) {
            return Err(SimFailure {
                t: t + h,
                why: "the state is not finite (the closed loop diverged)".into(),
            });
        }
    }
    Ok(())
}

/// Collects the report's samples (every `record_every`-th step).
pub struct Recorder {
    sim: Simulation,
    count: usize,
    every: usize,
    /// The last step seen when it was not kept: a run that stops keeps it, so the samples end
    /// at the last state before the stop.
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
        sim.e.push(v(&(s.desired.q - s.state.q)));
        sim.tau.push(v(s.tau));
        if let Some(th) = theta_hat {
            sim.theta_hat.get_or_insert_with(Vec::new).push(th.to_vec());
        }
    }

    /// The samples, with the failure (if any) recorded (`stopped_at`, `stop_cause`) and appended to
    /// the description.
    pub fn finish(mut self, outcome: &Result<(), SimFailure>) -> Simulation {
        if let Err(f) = outcome {
            if let Some(last) = self.skipped.take() {
                self.sim.append(last);
            }
            self.sim.description.push_str(&format!(
                "\n\n**The simulation stopped at t = {} s: {}.**",
                armgen_reports::render::fmt_num(f.t),
                f.why
            ));
            self.sim.stopped_at = Some(f.t);
            self.sim.stop_cause = Some(f.why.clone());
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

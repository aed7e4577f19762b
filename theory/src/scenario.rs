//! What a report simulates, as data: duration, step, desired trajectory, the plant's θ against
//! the controller's θ̂, initial state and disturbance. The theories state it; `armgen-sim` runs it
//! with the generated code.

use crate::trajectory::Trajectory;
use serde::Serialize;

/// What to simulate besides the plant and the controller.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scenario {
    /// Simulated time, s.
    pub duration: f64,
    /// The control period T, s: the controller runs at t = kT and its command is held over the
    /// period; the plant is integrated with error control in between (`armgen::closed_loop`).
    /// The arm's `control_period`, or `--period`, or 1 ms.
    pub dt: f64,
    /// How the controller obtains q̇ and when its command acts (the arm's, or `--velocity`,
    /// `--delay`): the simulation runs the loop that way.
    pub sampling: armgen_gen::model::Sampling,
    /// The desired trajectory.
    pub trajectory: Trajectory,
    /// θ of the simulated plant (the "true" parameters).
    pub theta_plant: Vec<f64>,
    /// θ̂ the controller starts from (its model, or its initial estimate).
    pub theta_hat: Vec<f64>,
    /// Initial q (rad or m).
    pub q0: Vec<f64>,
    /// Initial q̇.
    pub qd0: Vec<f64>,
    /// Disturbance amplitude per joint, N·m: τ_d,i(t) = d_i sin(ω_d t + i).
    pub disturbance: Vec<f64>,
    /// Disturbance angular frequency ω_d, rad/s.
    pub disturbance_freq: f64,
    /// Keep every k-th sample in the report's samples ([`record_every`]).
    pub record_every: usize,
    /// One paragraph: what is simulated and what differs from the controller's model.
    pub description: String,
}

/// How many samples of a run of `duration` s at period `period` s a report keeps: every k-th, so
/// that about [`RECORDED_SAMPLES`] are kept (all of them for a short run).
pub fn record_every(duration: f64, period: f64) -> usize {
    ((duration / period) / RECORDED_SAMPLES as f64)
        .round()
        .max(1.0) as usize
}

/// The number of samples a report's simulation keeps, about.
pub const RECORDED_SAMPLES: usize = 1000;

impl Scenario {
    /// The scenario's description followed by one sentence on the loop (control period, hold,
    /// plant integration), as a report prints it.
    pub fn described_loop(&self) -> String {
        format!(
            "{} The loop: the controller runs every T = {} s (the control period) and its command is \
             held over the period; between samples the plant is integrated by the Dormand–Prince 5(4) \
             method with error control (relative tolerance 1e-9, absolute 1e-10).",
            self.description,
            crate::format::fmt_num(self.dt)
        )
    }

    /// The disturbance of joint `i` at time `t`, N·m.
    pub fn tau_d(&self, i: usize, t: f64) -> f64 {
        self.disturbance.get(i).copied().unwrap_or(0.0)
            * (self.disturbance_freq * t + i as f64).sin()
    }
}

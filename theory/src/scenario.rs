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
    /// Step (controller period and RK4 step), s.
    pub dt: f64,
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
    /// Keep every k-th step in the report's samples.
    pub record_every: usize,
    /// One paragraph: what is simulated and what differs from the controller's model.
    pub description: String,
}

impl Scenario {
    /// The disturbance of joint `i` at time `t`, N·m.
    pub fn tau_d(&self, i: usize, t: f64) -> f64 {
        self.disturbance.get(i).copied().unwrap_or(0.0)
            * (self.disturbance_freq * t + i as f64).sin()
    }
}

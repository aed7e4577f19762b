//! The whole journey of a user who instantiates a checked controller in their own code, in one file: describe an arm (here the
//! book's two-link arm, `generated/src/two_link/arm.toml`), generate its code at compile time,
//! instantiate a computed-torque controller verified by the compiler at the loop's period (its
//! theorem and its sampled loop), and a DCAL and a Slotine-Li controller whose gains are checked
//! against their theorems (armgen does not model their sampled loops: `continuous_only`), and
//! run each against the generated plant for a few seconds.
//!
//! `cargo run -p armgen-macros --example journey`

use armgen::nalgebra::SVector;
use armgen::{Controller, Desired, Dynamics, State};
use std::f64::consts::PI;

armgen::arm!(pub mod two_link = "../generated/src/two_link/arm.toml");

/// The book's desired trajectory q_d = [sin(πt), cos(πt)].
fn desired(t: f64) -> Desired<2> {
    let (s, c) = (PI * t).sin_cos();
    Desired {
        q: SVector::from([s, c]),
        qd: SVector::from([PI * c, -PI * s]),
        qdd: SVector::from([-PI * PI * s, -PI * PI * c]),
        qddd: SVector::from([-PI.powi(3) * c, PI.powi(3) * s]),
        qdddd: SVector::from([PI.powi(4) * s, PI.powi(4) * c]),
    }
}

/// Runs `ctl` on the plant for `seconds` (semi-implicit Euler at 0.1 ms) and returns the final
/// tracking error.
fn run(ctl: &mut impl Controller<2>, seconds: f64) -> f64 {
    let plant = two_link::Model::default();
    let dt = 1e-4;
    let mut s = State {
        q: desired(0.0).q,
        qd: SVector::zeros(),
    };
    let steps = (seconds / dt) as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        let tau = ctl.step(t, dt, &s, &desired(t));
        let qdd = plant
            .forward_dynamics(&s.q, &s.qd, &tau)
            .expect("M is positive definite");
        s.qd += qdd * dt;
        s.q += s.qd * dt;
    }
    (desired(steps as f64 * dt).q - s.q).norm()
}

fn main() {
    // Every instance is checked at compile time against its theorem (certified bounds of this
    // arm, the gain conditions): a too-small gain would be a compile error at that gain. The
    // computed-torque loop is also certified sampled at `period`, the step `run` uses; the
    // adaptive laws' sampled loops are not modelled, which `continuous_only` says.
    let mut ct = armgen::controller!(crate::two_link @ "../generated/src/two_link/arm.toml",
        computed_torque { kp: 100.0, kv: 20.0 }, period = 0.0001);
    let mut dcal = armgen::controller!(crate::two_link @ "../generated/src/two_link/arm.toml",
        dcal { kv: 1000.0, kp: 200.0, ka: 10.0, gamma: 5.0 }, continuous_only);
    let mut sl = armgen::controller!(crate::two_link @ "../generated/src/two_link/arm.toml",
        slotine_li { kv: 20.0, lambda: 5.0, gamma: 10.0 }, continuous_only);
    // Start the estimates 30 % low, as in the reports.
    dcal.theta_hat *= 0.7;
    sl.theta_hat *= 0.7;
    let e_ct = run(&mut ct, 5.0);
    let e_dcal = run(&mut dcal, 5.0);
    let e_sl = run(&mut sl, 5.0);
    println!("after 5 s: computed torque ‖e‖ = {e_ct:.3e} rad");
    println!(
        "after 5 s: DCAL ‖e‖ = {e_dcal:.3e} rad, θ̂ = {:?}",
        dcal.theta_hat.as_slice()
    );
    println!(
        "after 5 s: Slotine-Li ‖e‖ = {e_sl:.3e} rad, θ̂ = {:?}",
        sl.theta_hat.as_slice()
    );
    assert!(
        e_ct < 1e-2 && e_dcal < 1e-2 && e_sl < 1e-2,
        "tracking failed"
    );
}

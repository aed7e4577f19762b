//! armgen-sim: closed-loop simulation of generated arm and controller code, and the verification
//! reports of the bundled arms (theory checks from `armgen-theory` + simulation of the code in
//! `armgen-arms`, rendered by `armgen-reports`).
//!
//! A crate of its own because the verifier (`armgen-theory`, `armgen-certify`) must not depend on
//! the runtime: the runtime re-exports the `armgen::controller!` proc-macro, which runs the
//! verifier.
//!
//! * [`simulate`]: RK4 with a zero-order-held controller, disturbances, failure detection.
//! * [`suite`]: one report per (bundled arm, controller).
//! * [`friction`]: a plant wrapper adding friction the controller does not know.
//! * [`actuated`]: the same for arms with motor (RLED) or joint-elasticity (RLFJ) dynamics.
//! * [`flexible`]: the flexible-joint model of Campion & Bastin (1989) and its μ sweep.

pub mod actuated;
pub mod flexible;
pub mod friction;
pub mod simulate;
pub mod suite;

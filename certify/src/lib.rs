//! armgen-certify: the certified mathematics behind armgen's verification reports, with no
//! presentation and no proc-macro dependency.
//!
//! * [`bounds`]: certified model bounds (interval arithmetic, branch and bound) over an arm's
//!   operating region: μ1, μ2, ζ_c, ‖G‖, ‖F‖, model-error bounds, and any expression a theorem
//!   needs.
//! * [`lmi`]: a typed LMI/SDP toolkit over clarabel with solver-independent re-checks: Lyapunov,
//!   SPR (KYP), L2 gain (bounded-real lemma), L∞ gain.
//! * [`verdict`]: PASS / FAIL / INCONCLUSIVE, and when each may be given.
pub mod bounds;
pub mod lmi;
pub mod verdict;

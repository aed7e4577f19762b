//! armgen-reports: the verification side of armgen.
//!
//! * [`bounds`]: certified model bounds (interval arithmetic, branch and bound) over an arm's
//!   operating region: μ1, μ2, ζ_c, ‖G‖, ‖F‖, and any expression a theorem needs.
//! * [`lmi`]: a typed LMI/SDP toolkit over clarabel with solver-independent re-checks: Lyapunov,
//!   SPR (KYP), L2 gain (bounded-real lemma), L∞ gain.
//! * [`theory`]: one module per catalogue controller: its theorem and the evaluation of its
//!   conditions.
//! * [`trajectory`], [`simulate`]: desired trajectories and closed-loop simulation of generated
//!   plants and controllers.
//! * [`suite`]: reports of the bundled arms (checks + simulation of the generated code).
//! * [`render`]: Markdown / JSON / SVG rendering; [`verdict`]: PASS / FAIL / INCONCLUSIVE.
pub mod bounds;
pub mod lmi;
pub mod render;
pub mod simulate;
pub mod suite;
pub mod theory;
pub mod trajectory;
pub mod verdict;

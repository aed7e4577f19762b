//! armgen-reports: the verification side of armgen.
//!
//! * [`bounds`]: certified model bounds (interval arithmetic, branch and bound) over an arm's
//!   operating region: μ1, μ2, ζ_c, ‖G‖, ‖F‖, and any expression a theorem needs.
//! * [`lmi`]: a typed LMI/SDP toolkit over clarabel with solver-independent re-checks: Lyapunov,
//!   SPR (KYP), L2 gain (bounded-real lemma), L∞ gain.
//! * [`theory`]: one module per catalogue controller: its theorem and the evaluation of its
//!   conditions.
//! * [`trajectory`], [`scenario`]: desired trajectories and what a report simulates (the crate
//!   `armgen-sim` runs it with the generated code: this crate does not depend on the runtime, so
//!   that the `armgen::controller!` proc-macro can use it).
//! * [`macro_api`]: the library side of `armgen::controller!` (compile-time checked controllers).
//! * [`render`]: Markdown / JSON / SVG rendering; [`verdict`]: PASS / FAIL / INCONCLUSIVE.
//! * [`report`]: one report (checks + simulation from a [`report::SampleSource`]) and its files,
//!   the one function `armgen report` and a generated crate's `verify` example both call;
//!   [`samples`]: the samples a generated crate's example records, read into a report.
pub mod bounds;
pub mod lmi;
pub mod macro_api;
pub mod render;
pub mod report;
pub mod samples;
pub mod scenario;
pub mod theory;
pub mod trajectory;
pub mod verdict;

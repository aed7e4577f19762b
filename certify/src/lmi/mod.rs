//! LMI toolkit: certified stability and gain conditions for verification
//! reports, solved with the conic solver clarabel and re-checked
//! independently with nalgebra.
//!
//! Parts:
//! * [`problem`] — a typed modelling layer over clarabel (symmetric matrix and
//!   scalar variables, affine matrix expressions, LMIs, equalities, linear
//!   objective) with an independent eigenvalue re-check of every solution.
//! * [`lyapunov`] — `AᵀP + PA = −Q`: direct (Kronecker/LU) and LMI solutions.
//! * [`spr`] — strict positive realness via the KYP lemma, cross-checked in
//!   the frequency domain.
//! * [`l2gain`] — the H∞ norm (L2 gain) via the bounded-real lemma, bracketed
//!   by a frequency sweep.
//! * [`sampled`] — the sampled (zero-order-hold) error loop of a joint-space law and a
//!   quadratic certificate robust to the inertia range and the model error.
//! * [`sampled_linf`] — the peak-to-peak gains of one joint's sampled PD loop (command held),
//!   from a continuous input to e(t), ė(t) and the held feedback, and its free response.
//! * [`linf`] — the L∞ (peak-to-peak) gain, i.e. the L1 norm of the impulse
//!   response, as a certified interval.
//! * [`linalg`], [`statespace`] — dense helpers and LTI systems.
//!
//! Every verdict follows [`crate::verdict::Verdict`]: PASS only with a
//! certificate re-checked outside the solver, FAIL only with positive
//! evidence, INCONCLUSIVE otherwise.

#![warn(missing_docs)]

// clarabel's SDP code calls BLAS/LAPACK through Fortran symbols (`dsyevr_`,
// `dgemm_`, …) that the workspace provides from the faer-based `lapack-shim`
// crate. Nothing references that crate by name, so without this line the
// linker would drop it and the symbols would be missing.
use lapack_shim as _;

pub mod l2gain;
pub mod linalg;
pub mod linf;
pub mod lyapunov;
pub mod problem;
pub mod sampled;
pub mod sampled_linf;
pub mod spr;
pub mod statespace;

pub use problem::{
    AffineMat, Lmi, LmiProblem, LmiSolution, ScalarVar, SolveOptions, SolverStatus, SymVar,
};
pub use statespace::StateSpace;

use std::fmt;

/// Errors of the LMI toolkit: malformed input, not solver outcomes (those are
/// reported as statuses and verdicts).
#[derive(Debug, Clone, PartialEq)]
pub enum LmiError {
    /// Inconsistent or unsupported dimensions.
    Dimension(String),
    /// An LMI expression is not symmetric beyond rounding.
    NotSymmetric {
        /// Name of the LMI.
        name: String,
        /// Largest `|Fᵢⱼ − Fⱼᵢ|` found.
        asymmetry: f64,
    },
    /// NaN or infinite input data.
    NonFinite(String),
    /// A linear system that must be solved is singular.
    Singular(String),
    /// clarabel rejected the problem data.
    Solver(String),
    /// The operation needs a Hurwitz `A` and it is not (spectral abscissa given).
    NotHurwitz(f64),
}

impl fmt::Display for LmiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LmiError::Dimension(s) => write!(f, "dimension error: {s}"),
            LmiError::NotSymmetric { name, asymmetry } => {
                write!(f, "LMI '{name}' is not symmetric (asymmetry {asymmetry:e})")
            }
            LmiError::NonFinite(s) => write!(f, "non-finite data in {s}"),
            LmiError::Singular(s) => write!(f, "singular: {s}"),
            LmiError::Solver(s) => write!(f, "clarabel rejected the problem: {s}"),
            LmiError::NotHurwitz(a) => {
                write!(f, "A is not Hurwitz (max Re eigenvalue {a:e})")
            }
        }
    }
}

impl std::error::Error for LmiError {}

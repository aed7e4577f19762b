//! Lyapunov stability certificates for `ẋ = Ax`.
//!
//! Theorem used: if `P = Pᵀ ≻ 0` and `AᵀP + PA ≺ 0`, then `V(x) = xᵀPx`
//! decreases strictly along every non-zero trajectory, so `A` is Hurwitz
//! (the origin is globally exponentially stable). Conversely, for Hurwitz `A`
//! and any `Q ≻ 0` the unique solution of `AᵀP + PA = −Q` is `P ≻ 0`.
//!
//! Two independent computations are made:
//! * **direct**: `AᵀP + PA = −Q` solved by Kronecker vectorisation and LU
//!   ([`super::linalg::solve_lyapunov`]), residual reported;
//! * **LMI**: `min tr P  s.t.  −(AᵀP + PA) ⪰ Q,  P ⪰ 0`. Every feasible `P`
//!   satisfies `AᵀP + PA = −Q − S` with `S ⪰ 0`, hence `P = P* + ∫e^{Aᵀt}Se^{At}dt
//!   ⪰ P*` for the Lyapunov solution `P*`; the unique minimiser of the trace
//!   is therefore `P*` itself, so the LMI reproduces the direct solution and
//!   the two can be compared entry by entry.
//!
//! The certificate is the LMI's `P`, re-checked by eigenvalues: `λ_min(P) >
//! tol` and `λ_min(−(AᵀP + PA)) > tol` (tolerances as in [`super::problem`]).
//! The eigenvalues of `A` are the independent cross-check.

use nalgebra::DMatrix;
use serde::Serialize;

use super::linalg::{
    asymmetry, eigenvalues, rows, solve_lyapunov, spectral_abscissa, sym_eigenvalues, sym_min_eig,
    UNIT_ROUNDOFF,
};
use super::problem::{AffineMat, Lmi, LmiProblem, LmiSolution, SolveOptions, REL_TOL_STRICT};
use super::LmiError;
use crate::verdict::Verdict;

/// Direct solution of `AᵀP + PA = −Q` and its re-check.
#[derive(Debug, Clone, Serialize)]
pub struct LyapunovDirect {
    /// `P` (`n × n`, row-major).
    pub p: Vec<Vec<f64>>,
    /// Eigenvalues of `P`, ascending.
    pub p_eigenvalues: Vec<f64>,
    /// Eigenvalues of `−(AᵀP + PA)`, ascending.
    pub decrease_eigenvalues: Vec<f64>,
    /// `‖AᵀP + PA + Q‖_F`.
    pub residual_fro: f64,
    /// `‖AᵀP + PA + Q‖_F / (2‖A‖_F‖P‖_F + ‖Q‖_F)`.
    pub relative_residual: f64,
    /// Tolerance used for the strict checks of `P` and `−(AᵀP+PA)`
    /// ([`REL_TOL_STRICT`] times the respective term magnitude).
    pub tol_p: f64,
    /// Tolerance for `−(AᵀP + PA)`.
    pub tol_decrease: f64,
    /// `λ_min(P) > tol_p` and `λ_min(−(AᵀP+PA)) > tol_decrease`: the direct
    /// `P` is itself a valid Lyapunov certificate.
    pub certificate_ok: bool,
}

/// Result of the LMI formulation.
#[derive(Debug, Clone, Serialize)]
pub struct LyapunovLmi {
    /// The LMI's `P` (`n × n`, row-major).
    pub p: Vec<Vec<f64>>,
    /// Eigenvalues of `P`, ascending.
    pub p_eigenvalues: Vec<f64>,
    /// Eigenvalues of `−(AᵀP + PA)`, ascending.
    pub decrease_eigenvalues: Vec<f64>,
    /// `‖AᵀP + PA + Q‖_F` (≈ 0 at the trace-minimal solution).
    pub residual_fro: f64,
    /// Full solver result with the generic re-check.
    pub solution: LmiSolution,
}

/// Lyapunov certificate with cross-checks.
#[derive(Debug, Clone, Serialize)]
pub struct LyapunovReport {
    /// State dimension `n`.
    pub n: usize,
    /// `A` (`n × n`).
    pub a: Vec<Vec<f64>>,
    /// `Q` (`n × n`).
    pub q: Vec<Vec<f64>>,
    /// Eigenvalues of `A` as `[re, im]`, by decreasing real part.
    pub poles: Vec<[f64; 2]>,
    /// `max Re λ(A)`.
    pub spectral_abscissa: f64,
    /// Direct solution (absent if the Lyapunov operator is singular or `n`
    /// is too large; see `direct_error`).
    pub direct: Option<LyapunovDirect>,
    /// Why there is no direct solution.
    pub direct_error: Option<String>,
    /// LMI solution.
    pub lmi: LyapunovLmi,
    /// `‖P_lmi − P_direct‖_F / ‖P_direct‖_F` when both exist.
    pub lmi_vs_direct_rel_diff: Option<f64>,
    /// Overall verdict on "A is Hurwitz, certified by P".
    pub verdict: Verdict,
    /// Why that verdict.
    pub reason: String,
}

fn check_inputs(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<(), LmiError> {
    let n = a.nrows();
    if n == 0 || a.ncols() != n || q.shape() != (n, n) {
        return Err(LmiError::Dimension(format!(
            "Lyapunov: A {:?}, Q {:?}",
            a.shape(),
            q.shape()
        )));
    }
    if a.iter().chain(q.iter()).any(|v| !v.is_finite()) {
        return Err(LmiError::NonFinite("A or Q".into()));
    }
    if asymmetry(q) > 1e-12 * q.amax().max(1.0) || sym_min_eig(q) <= 0.0 {
        return Err(LmiError::Dimension(
            "Q must be symmetric positive definite".into(),
        ));
    }
    Ok(())
}

/// `(eig(P), eig(−(AᵀP+PA)), tol_P, tol_decrease, ok)` for a candidate `P`.
fn strict_check(a: &DMatrix<f64>, p: &DMatrix<f64>) -> (Vec<f64>, Vec<f64>, f64, f64, bool) {
    let pa = p * a;
    let dec = -(&pa + pa.transpose());
    let pe = sym_eigenvalues(p);
    let de = sym_eigenvalues(&dec);
    // Term magnitudes: ‖P‖_F for P; 2‖P‖_F‖A‖_F bounds the terms of AᵀP + PA.
    let tol_p = REL_TOL_STRICT * p.norm();
    let tol_d = REL_TOL_STRICT * 2.0 * p.norm() * a.norm();
    let ok = pe[0] > tol_p && de[0] > tol_d;
    (pe, de, tol_p, tol_d, ok)
}

/// Solves `AᵀP + PA = −Q` directly (`A`, `Q`: `n × n`, `Q ≻ 0`,
/// `n ≤` [`super::linalg::MAX_DIRECT_LYAPUNOV_STATES`]) and re-checks the
/// solution as a Lyapunov certificate.
pub fn lyapunov_direct(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<LyapunovDirect, LmiError> {
    check_inputs(a, q)?;
    let p = solve_lyapunov(a, q)?;
    let r = a.transpose() * &p + &p * a + q;
    let residual_fro = r.norm();
    let relative_residual = residual_fro / (2.0 * a.norm() * p.norm() + q.norm());
    let (pe, de, tol_p, tol_d, ok) = strict_check(a, &p);
    Ok(LyapunovDirect {
        p: rows(&p),
        p_eigenvalues: pe,
        decrease_eigenvalues: de,
        residual_fro,
        relative_residual,
        tol_p,
        tol_decrease: tol_d,
        certificate_ok: ok,
    })
}

/// LMI `min tr P s.t. −(AᵀP + PA) ⪰ Q, P ⪰ 0` for `n × n` `A` and `Q ≻ 0`;
/// both LMIs are posed as strict (`P ≻ 0`, `AᵀP + PA ≺ 0`) for the re-check.
pub fn lyapunov_lmi(
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
    opts: &SolveOptions,
) -> Result<LyapunovLmi, LmiError> {
    check_inputs(a, q)?;
    let n = a.nrows();
    let mut prob = LmiProblem::new();
    let p = prob.sym_var("P", n);
    let pe = p.expr();
    let decrease = -pe.rmul(a).sym2();
    prob.add_lmi(Lmi::strict("P > 0", pe.clone(), 0.0))?;
    prob.add_lmi(Lmi::strict_with_bound(
        "-(A'P + PA) > 0",
        decrease,
        AffineMat::constant(q.clone()),
    ))?;
    prob.minimize(pe.trace())?;
    let solution = prob.solve_with(opts)?;
    let pm = solution.sym_value(&p);
    let r = a.transpose() * &pm + &pm * a + q;
    let pa = &pm * a;
    Ok(LyapunovLmi {
        p: rows(&pm),
        p_eigenvalues: sym_eigenvalues(&pm),
        decrease_eigenvalues: sym_eigenvalues(&(-(&pa + pa.transpose()))),
        residual_fro: r.norm(),
        solution,
    })
}

/// Certifies that `A` (`n × n`) is Hurwitz with a Lyapunov matrix for the
/// given `Q ≻ 0` (`n × n`; use the identity if in doubt).
///
/// * PASS: the LMI solution re-checks (`P ≻ 0`, `AᵀP + PA ≺ 0`), the
///   eigenvalues of `A` all have negative real part, and the direct solution
///   does not contradict (it is not indefinite).
/// * FAIL: the solver's infeasibility certificate re-checks and `A` has an
///   eigenvalue with real part ≥ `−n·u·‖A‖_F` (on or right of the imaginary
///   axis to working precision).
/// * INCONCLUSIVE otherwise.
pub fn certify_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<LyapunovReport, LmiError> {
    check_inputs(a, q)?;
    let n = a.nrows();
    let poles = eigenvalues(a);
    let abscissa = spectral_abscissa(a);
    let (direct, direct_error) = match lyapunov_direct(a, q) {
        Ok(d) => (Some(d), None),
        Err(e) => (None, Some(e.to_string())),
    };
    let lmi = lyapunov_lmi(a, q, &SolveOptions::default())?;
    let rel_diff = direct.as_ref().map(|d| {
        let pd = DMatrix::from_fn(n, n, |i, j| d.p[i][j]);
        let pl = DMatrix::from_fn(n, n, |i, j| lmi.p[i][j]);
        (pl - &pd).norm() / pd.norm()
    });
    let eig_slack = n as f64 * UNIT_ROUNDOFF * a.norm() * 16.0;
    let direct_indefinite = direct
        .as_ref()
        .is_some_and(|d| d.p_eigenvalues[0] < -d.tol_p);
    let (verdict, reason) = match lmi.solution.verdict {
        Verdict::Pass if abscissa < 0.0 && !direct_indefinite => (
            Verdict::Pass,
            format!(
                "P from the LMI re-checked: min eig P = {:.3e}, min eig -(A'P+PA) = {:.3e}; \
                 cross-check: max Re eig(A) = {:.3e} < 0",
                lmi.p_eigenvalues[0], lmi.decrease_eigenvalues[0], abscissa
            ),
        ),
        Verdict::Pass => (
            Verdict::Inconclusive,
            format!(
                "LMI certificate re-checks but the cross-check disagrees: max Re eig(A) = \
                 {abscissa:.3e}, direct P indefinite: {direct_indefinite}"
            ),
        ),
        Verdict::Fail if abscissa >= -eig_slack => (
            Verdict::Fail,
            format!(
                "{}; independent: A has an eigenvalue with Re = {abscissa:.3e} >= 0 \
                 (to working precision), so no Lyapunov matrix exists",
                lmi.solution.verdict_reason
            ),
        ),
        Verdict::Fail => (
            Verdict::Inconclusive,
            format!(
                "solver certifies infeasibility but max Re eig(A) = {abscissa:.3e} < 0 \
                 (a Lyapunov matrix must exist): disagreement"
            ),
        ),
        Verdict::Inconclusive => (
            Verdict::Inconclusive,
            format!(
                "{} (max Re eig(A) = {abscissa:.3e})",
                lmi.solution.verdict_reason
            ),
        ),
    };
    Ok(LyapunovReport {
        n,
        a: rows(a),
        q: rows(q),
        poles,
        spectral_abscissa: abscissa,
        direct,
        direct_error,
        lmi,
        lmi_vs_direct_rel_diff: rel_diff,
        verdict,
        reason,
    })
}

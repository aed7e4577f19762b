//! Strict positive realness (SPR) of a square system `G(s) = C(sI − A)⁻¹B + D`.
//!
//! # Definition certified
//!
//! `G` is SPR if `G(s − ε)` is positive real for some `ε > 0` (Tao & Ioannou
//! 1988; Khalil, *Nonlinear Systems*, 3rd ed., Def. 6.4). Khalil's Lemma 6.1
//! characterises this in the frequency domain: `G` Hurwitz, `G(jω) + G(jω)* ≻
//! 0` for all real `ω`, and either `G(∞) + G(∞)ᵀ ≻ 0`, or `G(∞) + G(∞)ᵀ = 0`
//! and `lim_{ω→∞} ω²(G(jω) + G(jω)*) ≻ 0`.
//!
//! # Certificate (KYP lemma, Khalil Lemma 6.3, sufficiency direction)
//!
//! The sufficiency direction holds for *any* realisation (no minimality
//! needed), which is what makes a PASS sound:
//!
//! * **`D + Dᵀ ≻ 0` — strict KYP LMI.** `P ≻ 0` and
//!   `[[AᵀP + PA, PB − Cᵀ], [BᵀP − C, −(D + Dᵀ)]] ≺ 0`. By the Schur
//!   complement this gives `AᵀP + PA + LᵀL ≺ 0` with `W = (D + Dᵀ)^{1/2}`,
//!   `L = −W⁻¹(BᵀP − C)`, and Khalil's conditions follow with a small `ε`.
//! * **`D = 0` — Lefschetz–Kalman–Yakubovich form.** `P ≻ 0`, `AᵀP + PA ≺
//!   0`, `PB = Cᵀ` (Khalil's conditions with `W = 0`). The equality cannot
//!   be handed to an interior-point solver without losing the strictness
//!   argument, so it is **eliminated**: with `[B I] = QR`, `Q = [Q₁ Q₂]`
//!   orthogonal, `B = Q₁R₁₁`, every symmetric solution of `PB = Cᵀ` is
//!   `P = Q [[P₁₁, P₂₁ᵀ], [P₂₁, X]] Qᵀ` with `P₁₁ = Q₁ᵀCᵀR₁₁⁻¹`,
//!   `P₂₁ = Q₂ᵀCᵀR₁₁⁻¹` fixed and `X` free. `P₁₁` must be symmetric, i.e.
//!   `CB` must be symmetric (then `CB = BᵀPB ≻ 0` is also necessary). The
//!   residual `‖PB − Cᵀ‖` of the returned `P` is at rounding level and is
//!   reported; PASS requires it below `1e−9·(‖P‖‖B‖ + ‖C‖)`.
//! * `D + Dᵀ` with a negative eigenvalue: not SPR (`G(jω) + G(jω)*` is
//!   indefinite for large `ω`) — FAIL without a solver.
//! * `D + Dᵀ ⪰ 0` singular but `D ≠ 0`, or `B` (for `D = 0`) without full
//!   column rank: not supported → INCONCLUSIVE, unless the frequency check
//!   alone refutes SPR (FAIL).
//!
//! The LMIs are solved for the largest common margin `t`
//! (`P ⪰ tI`, `−K(P) ⪰ tI`, maximise `t`), which is bounded above by the
//! fixed blocks (`D + Dᵀ`, resp. `Bᵀ(AᵀP+PA)B = CAB + (CAB)ᵀ`), so no cap is
//! needed. A clearly negative optimal margin — the solver's *dual* objective,
//! an upper bound on `t`, below `−1e−6` times the data scale — is the
//! solver's evidence that no certificate exists.
//!
//! # Cross-check (frequency domain)
//!
//! `g(ω) = λ_min(G(jω) + G(jω)*) / (2‖G(jω)‖_F)` on a log sweep (see
//! [`StateSpace::frequency_grid`]) plus `ω = 0`, with golden-section
//! refinement of the lowest local minima; the limit at infinity (`λ_min(D +
//! Dᵀ)`, or for `D = 0` the symmetry of `CB` and `λ_min(−(CAB + (CAB)ᵀ))`);
//! the eigenvalues of `A`; and whether `G` has a closed right half-plane pole
//! that the PBH test shows to be controllable and observable
//! ([`StateSpace::visible_unstable_pole`]). `|g| ≤ 1e−11` and limits within
//! rounding of 0 count as *boundary* — neither confirming nor refuting.
//! Sampling cannot prove positivity on the whole axis, which is why the
//! sweep only confirms or refutes the certificate.
//!
//! # Verdict
//!
//! PASS: certificate re-checked **and** the sweep, the limit at infinity and
//! the eigenvalues agree. FAIL: no certificate (negative margin, or the
//! structural obstruction above) **and** a frequency-domain witness (a
//! sampled `ω` with `g(ω) < −1e−11`, a violated limit at infinity, or a
//! visible unstable pole).
//! INCONCLUSIVE: everything else, including all boundary cases.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::linalg::{
    asymmetry, rows, spectral_abscissa, sym_eigenvalues, sym_min_eig, UNIT_ROUNDOFF,
};
use super::problem::{AffineMat, Lmi, LmiProblem, LmiSolution, SolveOptions};
use super::statespace::{sweep_extremum, StateSpace, SweepExtremum};
use super::LmiError;
use crate::verdict::Verdict;

/// The definition of SPR that [`certify_spr`] certifies, for reports.
pub const SPR_DEFINITION: &str = "G(s) is strictly positive real (SPR) if G(s - eps) is positive \
real for some eps > 0 (Tao & Ioannou 1988; Khalil, Nonlinear Systems, 3rd ed., Def. 6.4); \
certified by the sufficiency direction of the KYP lemma (Khalil Lemma 6.3), valid for any \
realisation.";

/// Relative threshold below which the normalised frequency function or a
/// limit counts as zero (boundary).
pub const FREQ_REL_TOL: f64 = 1e-11;

/// Which form of the KYP lemma was used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum KypForm {
    /// `D + Dᵀ ≻ 0`: `P ≻ 0`, `[[AᵀP+PA, PB−Cᵀ],[BᵀP−C, −(D+Dᵀ)]] ≺ 0`.
    StrictKyp,
    /// `D = 0`: `P ≻ 0`, `AᵀP + PA ≺ 0`, `PB = Cᵀ` (equality eliminated).
    Lky,
    /// `D + Dᵀ` has a negative eigenvalue: SPR is impossible, no LMI solved.
    FeedthroughIndefinite,
    /// `D + Dᵀ ⪰ 0` singular with `D ≠ 0`, or `B` rank deficient: unsupported.
    Unsupported,
}

/// Frequency-domain cross-check of SPR.
#[derive(Debug, Clone, Serialize)]
pub struct SprFrequencyCheck {
    /// Minimum of `g(ω) = λ_min(G(jω)+G(jω)*)/(2‖G(jω)‖_F)` over the sweep
    /// (including `ω = 0`), with refinement.
    pub min_normalized: SweepExtremum,
    /// `λ_min(G(0) + G(0)ᵀ)` (`None` if `A` is singular).
    pub dc_value: Option<f64>,
    /// Limit at infinity: `λ_min(D + Dᵀ)` (D ≠ 0) or, for `D = 0`,
    /// `λ_min(−(CAB + (CAB)ᵀ)) = lim ω² λ_min(G(jω)+G(jω)*)` (needs `CB`
    /// symmetric; see `cb_symmetric`).
    pub infinity_value: f64,
    /// Rounding tolerance used to call `infinity_value` zero.
    pub infinity_tol: f64,
    /// For `D = 0`: whether `CB` is symmetric to rounding (otherwise the
    /// Hermitian part has an indefinite `1/ω` term).
    pub cb_symmetric: Option<bool>,
    /// For `D = 0`: `λ_min((CB + (CB)ᵀ)/2)`.
    pub cb_min_eig: Option<f64>,
    /// A closed right half-plane pole of `G` (see
    /// [`StateSpace::visible_unstable_pole`]), which rules out SPR.
    pub visible_unstable_pole: Option<[f64; 2]>,
    /// All sampled `g > FREQ_REL_TOL`, the limit at infinity positive and
    /// `CB` symmetric positive definite (D = 0).
    pub positive: bool,
    /// A sampled frequency, the limit at infinity or a visible unstable pole
    /// clearly violates SPR.
    pub violation: bool,
    /// Human-readable summary.
    pub summary: String,
}

/// Result of [`certify_spr`].
#[derive(Debug, Clone, Serialize)]
pub struct SprReport {
    /// The definition certified ([`SPR_DEFINITION`]).
    pub definition: &'static str,
    /// Which KYP form was used.
    pub form: KypForm,
    /// The system.
    pub system: StateSpace,
    /// Eigenvalues of `A` as `[re, im]`.
    pub poles: Vec<[f64; 2]>,
    /// `max Re λ(A)`.
    pub spectral_abscissa: f64,
    /// The KYP matrix `P` (`n × n`) at the solver's point, if an LMI was solved.
    pub p: Option<Vec<Vec<f64>>>,
    /// Eigenvalues of `P`, ascending.
    pub p_eigenvalues: Option<Vec<f64>>,
    /// Optimal common margin `t` (primal objective).
    pub margin: Option<f64>,
    /// Dual objective: an upper bound on the achievable margin.
    pub margin_upper_bound: Option<f64>,
    /// For the LKY form: `‖PB − Cᵀ‖_F` and the tolerance it must meet.
    pub equality_residual: Option<(f64, f64)>,
    /// Whether the KYP certificate re-checked (strict LMIs and equality).
    pub certificate_ok: bool,
    /// The LMI solve (absent for forms that need none).
    pub lmi: Option<LmiSolution>,
    /// The frequency-domain cross-check.
    pub frequency: SprFrequencyCheck,
    /// Overall verdict on "G is SPR".
    pub verdict: Verdict,
    /// Why that verdict.
    pub reason: String,
}

/// Frequency-domain cross-check (independent of the solver).
pub fn spr_frequency_check(sys: &StateSpace) -> SprFrequencyCheck {
    let (a, b, c, d) = (&sys.a, &sys.b, &sys.c, &sys.d);
    let g = |w: f64| -> Option<f64> {
        let gm = sys.freq_response(w)?;
        let h = &gm + gm.adjoint();
        let lam = if h.nrows() == 1 {
            h[(0, 0)].re
        } else {
            h.symmetric_eigenvalues()
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
        };
        let s = 2.0 * gm.norm();
        Some(if s > 0.0 { lam / s } else { 0.0 })
    };
    let mut grid = sys.frequency_grid(400);
    grid.retain(|w| *w > 0.0);
    let mut min_norm = sweep_extremum(&grid, g, false, 6);
    if let Some(v0) = g(0.0) {
        min_norm.evaluations += 1;
        if v0 < min_norm.value {
            min_norm.value = v0;
            min_norm.omega = 0.0;
        }
    }
    let dc_value = sys.eval(Complex::new(0.0, 0.0)).map(|g0| {
        let h = &g0 + g0.adjoint();
        h.symmetric_eigenvalues()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    });
    let n = sys.states() as f64;
    let d_zero = d.iter().all(|v| *v == 0.0);
    let (infinity_value, infinity_tol, cb_symmetric, cb_min_eig) = if d_zero {
        let cb = c * b;
        let cab = c * a * b;
        let scale_cb = c.norm() * b.norm();
        let sym = asymmetry(&cb) <= 64.0 * n * UNIT_ROUNDOFF * scale_cb;
        let inf = sym_min_eig(&(-(&cab + cab.transpose())));
        let tol = 64.0 * n * UNIT_ROUNDOFF * c.norm() * a.norm() * b.norm();
        (inf, tol, Some(sym), Some(sym_min_eig(&cb)))
    } else {
        let dd = d + d.transpose();
        (
            sym_min_eig(&dd),
            64.0 * UNIT_ROUNDOFF * dd.norm(),
            None,
            None,
        )
    };
    let cb_ok = cb_symmetric.unwrap_or(true) && cb_min_eig.is_none_or(|v| v > infinity_tol);
    let positive = min_norm.failed_evaluations == 0
        && min_norm.value > FREQ_REL_TOL
        && infinity_value > infinity_tol
        && cb_ok;
    let visible_unstable_pole = sys.visible_unstable_pole();
    let violation = min_norm.value < -FREQ_REL_TOL
        || infinity_value < -infinity_tol
        || cb_symmetric == Some(false)
        || visible_unstable_pole.is_some();
    let summary = format!(
        "min over {} frequencies of lambda_min(G+G*)/(2|G|) = {:.4e} at w = {:.4e} rad/s; \
         limit at infinity {} = {:.4e} (zero within {:.1e}){}{}",
        min_norm.evaluations,
        min_norm.value,
        min_norm.omega,
        if d_zero {
            "lambda_min(-(CAB+(CAB)'))"
        } else {
            "lambda_min(D+D')"
        },
        infinity_value,
        infinity_tol,
        match (cb_symmetric, cb_min_eig) {
            (Some(s), Some(e)) => format!("; CB symmetric: {s}, lambda_min(CB) = {e:.4e}"),
            _ => String::new(),
        },
        visible_unstable_pole.map_or(String::new(), |z| format!(
            "; G has the pole {:.4e} {:+.4e}j with Re >= 0 (PBH: controllable and observable)",
            z[0], z[1]
        ))
    );
    SprFrequencyCheck {
        min_normalized: min_norm,
        dc_value,
        infinity_value,
        infinity_tol,
        cb_symmetric,
        cb_min_eig,
        visible_unstable_pole,
        positive,
        violation,
        summary,
    }
}

/// Certifies SPR of a square (`m = p`) system; see the module docs for the
/// method and verdict rules.
pub fn certify_spr(sys: &StateSpace) -> Result<SprReport, LmiError> {
    certify_spr_with(sys, &SolveOptions::default())
}

/// [`certify_spr`] with explicit solver options.
pub fn certify_spr_with(sys: &StateSpace, opts: &SolveOptions) -> Result<SprReport, LmiError> {
    let (n, m) = (sys.states(), sys.inputs());
    if sys.outputs() != m {
        return Err(LmiError::Dimension(format!(
            "SPR needs a square system, got {} outputs and {m} inputs",
            sys.outputs()
        )));
    }
    let (a, b, c, d) = (&sys.a, &sys.b, &sys.c, &sys.d);
    let frequency = spr_frequency_check(sys);
    let poles = sys.poles();
    let abscissa = spectral_abscissa(a);
    let d_zero = d.iter().all(|v| *v == 0.0);
    let dd = d + d.transpose();
    let dd_min = sym_min_eig(&dd);

    let mut report = SprReport {
        definition: SPR_DEFINITION,
        form: KypForm::Unsupported,
        system: sys.clone(),
        poles,
        spectral_abscissa: abscissa,
        p: None,
        p_eigenvalues: None,
        margin: None,
        margin_upper_bound: None,
        equality_residual: None,
        certificate_ok: false,
        lmi: None,
        frequency,
        verdict: Verdict::Inconclusive,
        reason: String::new(),
    };

    // Structural cases that need no solver.
    if !d_zero && dd_min < -report.frequency.infinity_tol {
        report.form = KypForm::FeedthroughIndefinite;
        report.verdict = Verdict::Fail;
        report.reason = format!(
            "D + D' has eigenvalue {dd_min:.4e} < 0, so G(jw) + G(jw)* is indefinite for large w: \
             not SPR; {}",
            report.frequency.summary
        );
        return Ok(report);
    }
    // Unsupported structures can still be refuted by a frequency-domain
    // witness (a sampled ω with λ_min(G + G*) < 0 beyond rounding, or a
    // visible unstable pole): that alone disproves SPR.
    let witness_verdict = if report.frequency.violation {
        Verdict::Fail
    } else {
        Verdict::Inconclusive
    };
    if !d_zero && dd_min <= report.frequency.infinity_tol {
        report.verdict = witness_verdict;
        report.reason = format!(
            "D + D' is singular but D != 0 (lambda_min = {dd_min:.3e}): this case of the KYP \
             lemma is not implemented; {}",
            report.frequency.summary
        );
        return Ok(report);
    }

    let mut prob = LmiProblem::new();
    let t = prob.scalar_var("t");
    let p_expr: AffineMat;
    let kyp_expr: AffineMat;
    if d_zero {
        report.form = KypForm::Lky;
        if m > n {
            report.verdict = witness_verdict;
            report.reason = format!(
                "B has more columns than rows: the LKY parametrisation needs full column rank; {}",
                report.frequency.summary
            );
            return Ok(report);
        }
        // Eliminate PB = Cᵀ (see module docs).
        let mut bi = DMatrix::<f64>::zeros(n, m + n);
        bi.view_mut((0, 0), (n, m)).copy_from(b);
        bi.view_mut((0, m), (n, n))
            .copy_from(&DMatrix::identity(n, n));
        let qr = bi.qr();
        let q = qr.q();
        let r = qr.r();
        let r11 = r.view((0, 0), (m, m)).into_owned();
        let rank_ok = (0..m).all(|i| r11[(i, i)].abs() > 1e-12 * b.norm());
        if !rank_ok {
            report.verdict = witness_verdict;
            report.reason = format!(
                "B does not have full column rank: the LKY parametrisation needs it; {}",
                report.frequency.summary
            );
            return Ok(report);
        }
        let r11_inv = r11
            .clone()
            .try_inverse()
            .ok_or_else(|| LmiError::Singular("R11 of B".into()))?;
        let ct = c.transpose();
        let q1 = q.view((0, 0), (n, m)).into_owned();
        let q2 = q.view((0, m), (n, n - m)).into_owned();
        let p11 = q1.transpose() * &ct * &r11_inv;
        let p21 = q2.transpose() * &ct * &r11_inv;
        if report.frequency.cb_symmetric == Some(false)
            || asymmetry(&p11) > 1e-9 * p11.amax().max(1e-300)
        {
            // PB = Cᵀ with symmetric P forces CB = BᵀPB symmetric.
            let witness = report.frequency.violation;
            report.verdict = if witness {
                Verdict::Fail
            } else {
                Verdict::Inconclusive
            };
            report.reason = format!(
                "CB is not symmetric, so no symmetric P satisfies PB = C' (and the Hermitian part \
                 of G(jw) has an indefinite 1/w term); {}",
                report.frequency.summary
            );
            return Ok(report);
        }
        let p11 = (&p11 + p11.transpose()) * 0.5;
        let ptilde = if n > m {
            let x = prob.sym_var("X", n - m);
            AffineMat::block(&[
                vec![
                    AffineMat::constant(p11),
                    AffineMat::constant(p21.transpose()),
                ],
                vec![AffineMat::constant(p21), x.expr()],
            ])
        } else {
            AffineMat::constant(p11)
        };
        p_expr = ptilde.congruence(&q);
        kyp_expr = -p_expr.rmul(a).sym2();
    } else {
        report.form = KypForm::StrictKyp;
        let p = prob.sym_var("P", n);
        p_expr = p.expr();
        let pb_c = p_expr.rmul(b) - AffineMat::constant(c.transpose());
        kyp_expr = -AffineMat::block(&[
            vec![p_expr.rmul(a).sym2(), pb_c.clone()],
            vec![pb_c.transpose(), AffineMat::constant(-&dd)],
        ]);
    }
    let dim_k = kyp_expr.shape().0;
    prob.add_lmi(Lmi::strict_with_bound(
        "P > 0",
        p_expr.clone(),
        t.identity(n),
    ))?;
    prob.add_lmi(Lmi::strict_with_bound(
        if d_zero {
            "-(A'P + PA) > 0"
        } else {
            "-[[A'P+PA, PB-C'],[B'P-C, -(D+D')]] > 0"
        },
        kyp_expr,
        t.identity(dim_k),
    ))?;
    prob.maximize(t.expr())?;
    let sol = prob.solve_with(opts)?;
    let pm = sol.value(&p_expr);
    let p_eigs = sym_eigenvalues(&pm);
    let lmi_ok = sol.recheck.lmis.iter().all(|l| l.satisfied)
        && sol.status == super::problem::SolverStatus::Solved;
    let eq_ok = if d_zero {
        let res = (&pm * b - c.transpose()).norm();
        let tol = 1e-9 * (pm.norm() * b.norm() + c.norm());
        report.equality_residual = Some((res, tol));
        res <= tol
    } else {
        true
    };
    report.certificate_ok = lmi_ok && eq_ok;
    report.p = Some(rows(&pm));
    report.p_eigenvalues = Some(p_eigs);
    report.margin = sol.objective;
    report.margin_upper_bound = sol.dual_objective;
    // Data scale for deciding whether the optimal margin is clearly negative.
    let scale = sol
        .recheck
        .lmis
        .iter()
        .map(|l| l.scale)
        .fold(0.0f64, f64::max)
        .max(1e-300);
    let margin_negative = sol.status == super::problem::SolverStatus::Solved
        && sol.dual_objective.is_some_and(|u| u < -1e-6 * scale)
        && sol.objective.is_some_and(|o| o < -1e-6 * scale);
    let freq = &report.frequency;
    let hurwitz = abscissa < 0.0;
    let (verdict, reason) = if report.certificate_ok && freq.positive && hurwitz {
        (
            Verdict::Pass,
            format!(
                "KYP certificate re-checked (margin t = {:.4e}, min eig P = {:.4e}{}); \
                 cross-check agrees: max Re eig(A) = {abscissa:.3e} < 0; {}",
                sol.objective.unwrap_or(f64::NAN),
                report.p_eigenvalues.as_ref().map_or(f64::NAN, |e| e[0]),
                report
                    .equality_residual
                    .map_or(String::new(), |(r, _)| format!(", |PB - C'| = {r:.2e}")),
                freq.summary
            ),
        )
    } else if report.certificate_ok {
        (
            Verdict::Inconclusive,
            format!(
                "KYP certificate re-checks but the cross-check disagrees (Hurwitz: {hurwitz}); {}",
                freq.summary
            ),
        )
    } else if margin_negative && freq.violation {
        (
            Verdict::Fail,
            format!(
                "no KYP certificate: optimal margin t <= {:.4e} < 0 (dual bound); independent \
                 frequency-domain witness: {}",
                sol.dual_objective.unwrap_or(f64::NAN),
                freq.summary
            ),
        )
    } else {
        (
            Verdict::Inconclusive,
            format!(
                "no certificate and no decisive counter-evidence (solver {:?}, margin {:?}, \
                 {}); {}",
                sol.status, sol.objective, sol.verdict_reason, freq.summary
            ),
        )
    };
    report.verdict = verdict;
    report.reason = reason;
    report.lmi = Some(sol);
    Ok(report)
}

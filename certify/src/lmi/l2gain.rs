//! L2 gain (H∞ norm) of `G(s) = C(sI − A)⁻¹B + D` via the bounded-real lemma.
//!
//! # Certificate (strict bounded-real lemma)
//!
//! If `P ≻ 0` and
//! `M(P, γ) = [[AᵀP + PA, PB, Cᵀ], [BᵀP, −γI, Dᵀ], [C, D, −γI]] ≺ 0`,
//! then `A` is Hurwitz and `‖G‖∞ < γ`, i.e. the L2 gain from `u` to `y`
//! (zero initial state) is below `γ`. This direction needs no minimality.
//! By a Schur complement on the `−γI` block and `P ↦ γP`, this is
//! equivalent to the smaller `γ²` form used here,
//! `P ≻ 0, [[AᵀP + PA + CᵀC, PB + CᵀD], [BᵀP + DᵀC, DᵀD − γ²I]] ≺ 0`,
//! of size `n + m` instead of `n + m + p` (solve time grows steeply with the
//! LMI size).
//!
//! # Procedure
//!
//! 1. *Optimise* (not a certificate): `min g s.t. P ⪰ 0, M(P, g) ⪯ 0` with
//!    `g = γ²`, giving `γ₁ = √g ≈ ‖G‖∞`. At the optimum the LMI is
//!    singular, so this point cannot be re-checked as strict.
//! 2. *Certify*: for `γ_c = γ_b(1 + δ)`, `γ_b = γ₁` (or the sweep lower
//!    bound if `γ₁` is missing or below it by more than 1e−6 relative),
//!    starting from `δ = 1e−7`, solve `max t s.t. P ⪰ tI, −M(P, γ_c²) ⪰ tI`
//!    (bounded by the `−γ²I` block) and re-check `P ≻ 0`, `M ≺ 0` by
//!    eigenvalues. If the re-check fails, the achieved margin (about linear
//!    in `δ`) is extrapolated to 3× the re-check tolerance to choose the next
//!    `δ` (at least doubling, at most ×10; up to 8 solves, `δ ≤ 1e−2`). The
//!    first `γ_c` that re-checks is the certified upper bound (`√g` rounded
//!    up, so squaring/rooting cannot make the claim optimistic).
//!
//! Both stages work on an exactly equivalent, better conditioned
//! realisation (see `Conditioned` in the source): the dual `(Aᵀ, Cᵀ, Bᵀ, Dᵀ)`
//! when it has fewer inputs, the input scaled by a power of two `s` so that
//! the gain is near 1, and the states balanced by [`StateSpace::balanced`]
//! (power-of-two diagonal scaling). Powers of two and transposition are
//! exact in floating point, so certified bounds transfer without rounding
//! (`γ = γ'/s`), which matters for companion-form data such as
//! `[[0, 1], [−ω², −2ζω]]` with small gains.
//!
//! # Cross-check
//!
//! `σ_max(G(jω))` on a log sweep plus `ω = 0` and `ω = ∞` (`σ_max(D)`), with
//! golden-section refinement of the largest local maxima. Every sampled
//! value is attained, so the sweep maximum is a *lower* bound on `‖G‖∞`. A
//! lower bound above the certified upper bound (beyond rounding) is a
//! contradiction and makes the verdict INCONCLUSIVE.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::linalg::{max_singular_value, rows, spectral_abscissa, spectral_norm, sym_eigenvalues};
use super::problem::{
    AffineMat, Lmi, LmiProblem, LmiSolution, ScalarVar, SolveOptions, SolverStatus, SymVar,
};
use super::statespace::{sweep_extremum, StateSpace, SweepExtremum};
use super::LmiError;
use crate::verdict::Verdict;

/// First relative excess `δ` tried for the certified `γ_c = γ_b(1 + δ)`.
pub const CERTIFY_FIRST_STEP: f64 = 1e-7;
/// Largest relative excess tried before giving up.
pub const CERTIFY_MAX_STEP: f64 = 1e-2;
/// Relative tolerance within which the stage-1 optimum may lie below the
/// sweep lower bound (solver accuracy) and still count as consistent.
pub const STAGE1_REL_TOL: f64 = 1e-6;
/// Maximal number of certification solves.
pub const CERTIFY_MAX_ATTEMPTS: usize = 8;

/// Relative slack for comparing the sweep lower bound with an LMI bound
/// (covers rounding in evaluating `G(jω)`).
pub const SWEEP_REL_TOL: f64 = 1e-10;

/// Frequency-sweep lower bound on `‖G‖∞`.
#[derive(Debug, Clone, Serialize)]
pub struct HinfSweep {
    /// `max σ_max(G(jω))` found: a lower bound on `‖G‖∞`.
    pub lower_bound: f64,
    /// Frequency (rad/s) of `lower_bound` (`None` = attained as ω → ∞).
    pub omega_peak: Option<f64>,
    /// `σ_max(G(0))` (`None` if `A` is singular).
    pub dc_gain: Option<f64>,
    /// `σ_max(D)` = the gain as ω → ∞.
    pub infinity_gain: f64,
    /// The refined sweep maximum over finite positive frequencies.
    pub sweep: SweepExtremum,
}

/// Result of [`certify_l2_gain`].
#[derive(Debug, Clone, Serialize)]
pub struct L2GainReport {
    /// The system.
    pub system: StateSpace,
    /// `max Re λ(A)`.
    pub spectral_abscissa: f64,
    /// Stage-1 optimum `γ₁` (not a certificate).
    pub gamma_optimal: Option<f64>,
    /// Whether `γ₁ ≥ sweep lower bound · (1 − STAGE1_REL_TOL)`; if not, the
    /// optimiser was inaccurate and certification started from the sweep
    /// value instead (the certificate is re-checked either way).
    pub stage1_consistent: bool,
    /// Certified upper bound `γ_c` with `‖G‖∞ < γ_c` (re-checked; `None`
    /// unless the verdict is PASS).
    pub gamma_certified: Option<f64>,
    /// Relative excess `δ` used for `gamma_certified`.
    pub certified_rel_excess: Option<f64>,
    /// The certificate `P` (`n × n`) for `gamma_certified`.
    pub p: Option<Vec<Vec<f64>>>,
    /// Eigenvalues of `P`, ascending.
    pub p_eigenvalues: Option<Vec<f64>>,
    /// Frequency-sweep lower bound.
    pub sweep: HinfSweep,
    /// `(γ_c − lower)/lower` when both exist.
    pub relative_gap: Option<f64>,
    /// Stage-1 solve.
    pub stage1: Option<LmiSolution>,
    /// The stage-2 solve that certified (or the last one tried).
    pub stage2: Option<LmiSolution>,
    /// Number of stage-2 solves made.
    pub stage2_attempts: usize,
    /// Diagonal of the power-of-two state scaling `T`. The LMIs are solved
    /// for the exactly equivalent realisation `(T⁻¹AT, T⁻¹sB, CT, sD)`;
    /// `p` is mapped back, `P = s·T⁻ᵀP'T⁻¹`, and certifies the original
    /// realisation by congruence.
    pub balancing: Vec<f64>,
    /// The power-of-two input scaling `s` (chosen so that `s·‖G‖∞ ≈ 1`).
    pub input_scaling: f64,
    /// Whether the LMIs were solved for the dual realisation
    /// `(Aᵀ, Cᵀ, Bᵀ, Dᵀ)` (fewer inputs than outputs); `p` then belongs to it.
    pub dual_realisation: bool,
    /// Verdict on "the L2 gain is finite and below `gamma_certified`".
    pub verdict: Verdict,
    /// Why that verdict.
    pub reason: String,
}

/// Result of [`certify_l2_gain_below`].
#[derive(Debug, Clone, Serialize)]
pub struct L2BoundReport {
    /// The bound `γ` tested.
    pub gamma: f64,
    /// Frequency-sweep lower bound.
    pub sweep: HinfSweep,
    /// The BRL feasibility solve at `γ`.
    pub lmi: LmiSolution,
    /// Optimal margin `t` (primal) and its dual upper bound.
    pub margin: (Option<f64>, Option<f64>),
    /// The certificate `P` (`n × n`, original coordinates; see
    /// [`L2GainReport::balancing`]).
    pub p: Vec<Vec<f64>>,
    /// Verdict on "‖G‖∞ < γ".
    pub verdict: Verdict,
    /// Why that verdict.
    pub reason: String,
}

/// Frequency sweep of `σ_max(G(jω))` (lower bound on `‖G‖∞`).
pub fn hinf_sweep(sys: &StateSpace) -> HinfSweep {
    let f = |w: f64| sys.freq_response(w).map(|g| max_singular_value(&g));
    let mut grid = sys.frequency_grid(400);
    grid.retain(|w| *w > 0.0);
    let sweep = sweep_extremum(&grid, f, true, 6);
    let dc_gain = sys
        .eval(Complex::new(0.0, 0.0))
        .map(|g| max_singular_value(&g));
    let infinity_gain = spectral_norm(&sys.d);
    let mut best = (sweep.value, Some(sweep.omega));
    if let Some(g0) = dc_gain {
        if g0 > best.0 {
            best = (g0, Some(0.0));
        }
    }
    if infinity_gain > best.0 {
        best = (infinity_gain, None);
    }
    HinfSweep {
        lower_bound: best.0,
        omega_peak: best.1,
        dc_gain,
        infinity_gain,
        sweep,
    }
}

/// `M(P, g)` of the bounded-real lemma in its `γ²` form (`(n+m) × (n+m)`,
/// affine in `P` and `g = γ²`):
/// `[[AᵀP + PA + CᵀC, PB + CᵀD], [BᵀP + DᵀC, DᵀD − gI]]`.
fn brl_matrix(sys: &StateSpace, p: &AffineMat, g: &AffineMat) -> AffineMat {
    let (b, c, d) = (&sys.b, &sys.c, &sys.d);
    let off = p.rmul(b) + AffineMat::constant(c.transpose() * d);
    AffineMat::block(&[
        vec![
            p.rmul(&sys.a).sym2() + AffineMat::constant(c.transpose() * c),
            off.clone(),
        ],
        vec![
            off.transpose(),
            AffineMat::constant(d.transpose() * d) - g.times_identity(sys.inputs()),
        ],
    ])
}

/// The realisation the LMIs are solved for, exactly equivalent to the
/// given one but better conditioned:
/// * the dual `(Aᵀ, Cᵀ, Bᵀ, Dᵀ)` if it has fewer inputs (same `‖G‖∞`; the
///   LMI has size `n + min(m, p)`),
/// * its input scaled by a power of two `s` so that the gain is near 1
///   (`‖G'‖∞ = s‖G‖∞`; in the `γ²` form the certificate `P` is unchanged,
///   by the congruence `diag(I, I/s)`),
/// * states balanced by the power-of-two diagonal `T` of
///   [`StateSpace::balanced`] (`P = T⁻ᵀP'T⁻¹`).
///
/// Powers of two and transposition are exact in floating point, so bounds
/// transfer without rounding.
struct Conditioned {
    sys: StateSpace,
    t: Vec<f64>,
    s: f64,
    dual: bool,
}

impl Conditioned {
    fn new(sys: &StateSpace, gain_hint: f64) -> Self {
        let dual = sys.outputs() < sys.inputs();
        let base = if dual {
            StateSpace {
                a: sys.a.transpose(),
                b: sys.c.transpose(),
                c: sys.b.transpose(),
                d: sys.d.transpose(),
            }
        } else {
            sys.clone()
        };
        let s = if gain_hint > 0.0 && gain_hint.is_finite() {
            2f64.powi(-(gain_hint.log2().round() as i32))
        } else {
            1.0
        };
        let scaled = StateSpace {
            b: &base.b * s,
            d: &base.d * s,
            ..base
        };
        let (bal, t) = scaled.balanced();
        Conditioned {
            sys: bal,
            t,
            s,
            dual,
        }
    }

    /// `P = T⁻ᵀP'T⁻¹`: the certificate for the (possibly dual) unscaled,
    /// unbalanced realisation.
    fn p_original(&self, pt: &DMatrix<f64>) -> DMatrix<f64> {
        let n = pt.nrows();
        DMatrix::from_fn(n, n, |i, j| pt[(i, j)] / (self.t[i] * self.t[j]))
    }

    /// `g' = (sγ)²` for the conditioned system, and the bound on `‖G‖∞`
    /// that a certificate at `g'` proves: `√g'/s` rounded up.
    fn g_for(&self, gamma: f64) -> (f64, f64) {
        let g = (self.s * gamma) * (self.s * gamma);
        (g, sqrt_up(g) / self.s)
    }
}

/// `√x` rounded up to the next double (IEEE `sqrt` is correctly rounded, so
/// the result is ≥ the exact root).
fn sqrt_up(x: f64) -> f64 {
    let r = x.sqrt();
    if r > 0.0 && r.is_finite() {
        f64::from_bits(r.to_bits() + 1)
    } else {
        r
    }
}

/// Stage-2 problem: `max t s.t. P ⪰ tI, −M(P, g) ⪰ tI` at fixed `g = γ²`.
fn brl_feasibility(
    sys: &StateSpace,
    g: f64,
    opts: &SolveOptions,
) -> Result<(LmiSolution, SymVar, ScalarVar), LmiError> {
    let n = sys.states();
    let mut prob = LmiProblem::new();
    let p = prob.sym_var("P", n);
    let t = prob.scalar_var("t");
    let pe = p.expr();
    let m = brl_matrix(
        sys,
        &pe,
        &AffineMat::constant(DMatrix::from_element(1, 1, g)),
    );
    let d = m.shape().0;
    prob.add_lmi(Lmi::strict_with_bound("P > 0", pe, t.identity(n)))?;
    prob.add_lmi(Lmi::strict_with_bound(
        "-[[A'P+PA+C'C, PB+C'D],[B'P+D'C, D'D-g I]] > 0",
        -m,
        t.identity(d),
    ))?;
    prob.maximize(t.expr())?;
    Ok((prob.solve_with(opts)?, p, t))
}

fn certified(sol: &LmiSolution) -> bool {
    sol.status == SolverStatus::Solved && sol.recheck.all_satisfied
}

/// Computes a certified upper bound on the L2 gain `‖G‖∞` (see the module
/// docs) and brackets it with the frequency-sweep lower bound.
///
/// PASS: some `γ_c` re-checked and the sweep lower bound does not exceed it.
/// FAIL: only when there is no finite gain — `G` has a closed right
/// half-plane pole ([`StateSpace::visible_unstable_pole`]). INCONCLUSIVE
/// otherwise (e.g. `A` not Hurwitz with possibly hidden modes, solver
/// failure, or a contradiction). For a given threshold use
/// [`certify_l2_gain_below`].
pub fn certify_l2_gain(sys: &StateSpace) -> Result<L2GainReport, LmiError> {
    certify_l2_gain_with(sys, &SolveOptions::default())
}

/// [`certify_l2_gain`] with explicit solver options.
pub fn certify_l2_gain_with(
    sys: &StateSpace,
    opts: &SolveOptions,
) -> Result<L2GainReport, LmiError> {
    let n = sys.states();
    let sweep = hinf_sweep(sys);
    let abscissa = spectral_abscissa(&sys.a);
    let cond = Conditioned::new(sys, sweep.lower_bound);
    let mut report = L2GainReport {
        system: sys.clone(),
        spectral_abscissa: abscissa,
        gamma_optimal: None,
        stage1_consistent: false,
        gamma_certified: None,
        certified_rel_excess: None,
        p: None,
        p_eigenvalues: None,
        sweep,
        relative_gap: None,
        stage1: None,
        stage2: None,
        stage2_attempts: 0,
        balancing: cond.t.clone(),
        input_scaling: cond.s,
        dual_realisation: cond.dual,
        verdict: Verdict::Inconclusive,
        reason: String::new(),
    };
    if abscissa >= 0.0 {
        if let Some(z) = sys.visible_unstable_pole() {
            report.verdict = Verdict::Fail;
            report.reason = format!(
                "G has the pole {:.6e} {:+.6e}j with Re >= 0 (controllable and observable by \
                 the PBH test): the L2 gain is infinite",
                z[0], z[1]
            );
        } else {
            report.reason = format!(
                "A is not Hurwitz (max Re eig = {abscissa:.3e}): no bounded-real certificate \
                 exists for this realisation, and the unstable modes may be hidden"
            );
        }
        return Ok(report);
    }

    // Stage 1: minimise g = γ'² of the conditioned system.
    let mut prob = LmiProblem::new();
    let p = prob.sym_var("P", n);
    let g = prob.scalar_var("gamma^2");
    let pe = p.expr();
    let m = brl_matrix(&cond.sys, &pe, &g.expr());
    prob.add_lmi(Lmi::nonstrict("P >= 0", pe))?;
    prob.add_lmi(Lmi::nonstrict("-M(P, g) >= 0", -m))?;
    prob.minimize(g.expr())?;
    let s1 = prob.solve_with(opts)?;
    // γ₁ = √g'/s.
    let g1 = matches!(s1.status, SolverStatus::Solved | SolverStatus::AlmostSolved)
        .then(|| s1.scalar_value(&g).max(0.0).sqrt() / cond.s)
        .filter(|v| v.is_finite() && *v > 0.0);
    report.gamma_optimal = g1;
    report.stage1 = Some(s1);

    // Stage 2: certify slightly above.
    let lower = report.sweep.lower_bound;
    // Certify just above the LMI optimum, so that comparing the certified
    // bound with the (independent) sweep lower bound is a real check. Only
    // if stage 1 failed or lies below an attained gain (it should be ≥
    // ‖G‖∞ up to solver tolerance) is the sweep value used as the base.
    report.stage1_consistent = g1.is_some_and(|g| g >= lower * (1.0 - STAGE1_REL_TOL));
    let base = match g1 {
        Some(g) if report.stage1_consistent => g,
        _ => g1.unwrap_or(0.0).max(lower),
    };
    if base <= 0.0 {
        // G ≡ 0 to working precision: nothing to certify.
        report.reason = "sweep and optimisation found zero gain; nothing to certify".into();
        return Ok(report);
    }
    let mut delta = CERTIFY_FIRST_STEP;
    while delta <= CERTIFY_MAX_STEP && report.stage2_attempts < CERTIFY_MAX_ATTEMPTS {
        let (gprime, gc) = cond.g_for(base * (1.0 + delta));
        let (sol, pv, _) = brl_feasibility(&cond.sys, gprime, opts)?;
        report.stage2_attempts += 1;
        let ok = certified(&sol);
        if ok {
            let pm = cond.p_original(&sol.sym_value(&pv));
            report.gamma_certified = Some(gc);
            report.certified_rel_excess = Some(delta);
            report.p_eigenvalues = Some(sym_eigenvalues(&pm));
            report.p = Some(rows(&pm));
        }
        // The achievable margin grows about linearly with δ: extrapolate
        // to 3x the re-check tolerance of the binding LMI (at least doubling
        // δ, at most x10).
        let factor = sol
            .recheck
            .lmis
            .iter()
            .filter(|l| !l.satisfied)
            .map(|l| {
                if l.min_eig > 0.0 {
                    (3.0 * l.tol / l.min_eig).clamp(2.0, 10.0)
                } else {
                    10.0
                }
            })
            .fold(2.0, f64::max);
        report.stage2 = Some(sol);
        if ok {
            break;
        }
        delta *= factor;
    }
    match report.gamma_certified {
        Some(gc) if lower <= gc * (1.0 + SWEEP_REL_TOL) => {
            report.relative_gap = Some((gc - lower) / lower.max(f64::MIN_POSITIVE));
            report.verdict = Verdict::Pass;
            report.reason = format!(
                "L2 gain certified: ||G||_inf < {gc:.10e} (strict BRL re-checked at gamma = \
                 {} x (1 + {:.0e})); sweep lower bound {lower:.10e} at w = {}; \
                 relative gap {:.2e}",
                if report.stage1_consistent {
                    "LMI optimum"
                } else {
                    "sweep lower bound (LMI optimum inconsistent)"
                },
                report.certified_rel_excess.unwrap_or(f64::NAN),
                report
                    .sweep
                    .omega_peak
                    .map_or("inf".to_string(), |w| format!("{w:.6e} rad/s")),
                report.relative_gap.unwrap_or(f64::NAN)
            );
        }
        Some(gc) => {
            // Withdrawn: a re-checked bound below an attained gain means
            // something is wrong (data or software); claim nothing.
            report.gamma_certified = None;
            report.reason = format!(
                "contradiction: the re-checked BRL bound {gc:.10e} is below the sweep lower \
                 bound {lower:.10e}; bound withdrawn"
            );
        }
        None => {
            report.reason = format!(
                "no gamma up to {:.6e} re-checked as a strict BRL certificate ({}); sweep lower \
                 bound {lower:.10e}",
                base * (1.0 + CERTIFY_MAX_STEP),
                report
                    .stage2
                    .as_ref()
                    .map_or(String::new(), |s| s.verdict_reason.clone())
            );
        }
    }
    Ok(report)
}

/// Tests `‖G‖∞ < γ` for a given bound `γ > 0`.
///
/// PASS: the strict BRL at `γ` re-checks (and the sweep lower bound does not
/// contradict). FAIL: the optimal BRL margin at `γ` is clearly negative (dual
/// bound below `−1e−6` × data scale) **and** the sweep found a frequency with
/// `σ_max(G(jω)) ≥ γ(1 + 1e−10)`, or `G` has a visible closed right
/// half-plane pole ([`StateSpace::visible_unstable_pole`]). INCONCLUSIVE otherwise (e.g. `γ` within rounding of `‖G‖∞`).
pub fn certify_l2_gain_below(sys: &StateSpace, gamma: f64) -> Result<L2BoundReport, LmiError> {
    if !(gamma > 0.0 && gamma.is_finite()) {
        return Err(LmiError::Dimension(format!(
            "gamma must be positive and finite, got {gamma}"
        )));
    }
    let sweep = hinf_sweep(sys);
    let cond = Conditioned::new(sys, gamma);
    // Certify at g' = (sγ)² rounded *down*, so that the bound proven,
    // √g'/s, does not exceed γ.
    let mut gprime = cond.g_for(gamma).0;
    while sqrt_up(gprime) / cond.s > gamma {
        gprime = f64::from_bits(gprime.to_bits() - 1);
    }
    let (sol, pv, _) = brl_feasibility(&cond.sys, gprime, &SolveOptions::default())?;
    let pm = cond.p_original(&sol.sym_value(&pv));
    let scale = sol
        .recheck
        .lmis
        .iter()
        .map(|l| l.scale)
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let negative = sol.status == SolverStatus::Solved
        && sol.dual_objective.is_some_and(|u| u < -1e-6 * scale)
        && sol.objective.is_some_and(|o| o < -1e-6 * scale);
    let witness = sweep.lower_bound >= gamma * (1.0 + SWEEP_REL_TOL);
    let unstable_pole = sys.visible_unstable_pole();
    let (verdict, reason) = if certified(&sol) && !witness {
        (
            Verdict::Pass,
            format!(
                "strict BRL re-checked at gamma = {gamma:.10e} (margin t = {:.3e}); sweep lower \
                 bound {:.10e}",
                sol.objective.unwrap_or(f64::NAN),
                sweep.lower_bound
            ),
        )
    } else if certified(&sol) {
        (
            Verdict::Inconclusive,
            format!(
                "contradiction: BRL certificate at gamma = {gamma:.10e} but sweep reaches {:.10e}",
                sweep.lower_bound
            ),
        )
    } else if negative && (witness || unstable_pole.is_some()) {
        (
            Verdict::Fail,
            format!(
                "no BRL certificate at gamma = {gamma:.10e}: optimal margin <= {:.3e} < 0; \
                 independent: {}",
                sol.dual_objective.unwrap_or(f64::NAN),
                if witness {
                    format!(
                        "sigma_max(G(jw)) = {:.10e} >= gamma at w = {}",
                        sweep.lower_bound,
                        sweep
                            .omega_peak
                            .map_or("inf".to_string(), |w| format!("{w:.6e} rad/s"))
                    )
                } else {
                    let z = unstable_pole.unwrap_or([f64::NAN; 2]);
                    format!(
                        "G has the pole {:.6e} {:+.6e}j with Re >= 0 (controllable and \
                         observable by the PBH test)",
                        z[0], z[1]
                    )
                }
            ),
        )
    } else {
        (
            Verdict::Inconclusive,
            format!(
                "no certificate at gamma = {gamma:.10e} and no decisive counter-evidence \
                 (solver {:?}, margin {:?}); sweep lower bound {:.10e}",
                sol.status, sol.objective, sweep.lower_bound
            ),
        )
    };
    Ok(L2BoundReport {
        gamma,
        margin: (sol.objective, sol.dual_objective),
        p: rows(&pm),
        sweep,
        lmi: sol,
        verdict,
        reason,
    })
}

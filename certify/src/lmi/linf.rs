//! L∞ (peak-to-peak) gain of `G(s) = C(sI − A)⁻¹B + D` as a certified
//! interval.
//!
//! With signals measured by `‖u‖_∞ = sup_t max_j |u_j(t)|`, the induced gain
//! of a stable LTI system (zero initial state) is
//! `max_i Σ_j (|D_ij| + ∫₀^∞ |h_ij(t)| dt)`, `h(t) = C e^{At} B`: the L1
//! norm of the impulse response, row sums for MIMO.
//!
//! # Method (per entry `h = c e^{At} b`)
//!
//! * **Exact interval integrals.** `[0, T]` is split into steps of
//!   `Δ₀ = 0.5/‖A‖₂`; `(e^{AΔ}, ∫₀^Δ e^{Aτ}dτ)` come from one exponential of
//!   the augmented matrix `[[A, I], [0, 0]]Δ` (Van Loan), so `v_I = ∫_I h =
//!   c F x_a` with the state `x_a = e^{Aa} b` propagated step by step.
//!   `Σ |v_I| ≤ ∫|h|` is the **lower bound**.
//! * **Sign-change localisation.** On `I = [a, a+Δ]`,
//!   `|h'(t)| ≤ M₁ = |cA x_a| + ‖cA²‖₂ · max(1, e^{μ₂(A)Δ}) · ‖x_a‖₂ · Δ`
//!   (`μ₂` the logarithmic norm). If `|h(a)| > M₁Δ` or `|h(a+Δ)| > M₁Δ`,
//!   `h` has no zero in `I` and `∫_I|h| = |v_I|` exactly. Otherwise
//!   `∫_I|h| ≤ max(|v_I|, M₁Δ²/2)` (with a zero `z ∈ I`, `|h(t)| ≤ M₁|t−z|`;
//!   without one, `∫_I|h| = |v_I|`), and the interval is bisected (down to
//!   `Δ₀/2⁴⁰`) until that excess is below its share `10⁻¹⁰·L₀·Δ/T` of the
//!   target, `L₀` being a first-pass estimate of the lower bound.
//! * **Tail.** `P ≻ 0` solves `AᵀP + PA = −I`; with `P = LLᵀ` and the
//!   re-checked decay rate `α` (`AᵀP + PA + 2αP ≺ 0`, verified by
//!   eigenvalues), `‖x(t)‖_P ≤ e^{−α(t−T)}‖x(T)‖_P`, hence
//!   `∫_T^∞ |h| ≤ ‖cL⁻ᵀ‖₂ ‖Lᵀx(T)‖₂ / α`. Integration stops once this is
//!   below `10⁻¹²·L₀`.
//! * **Rounding allowance.** Not interval arithmetic: the upper bound adds
//!   `32·n·u·Σ_I |c||F||x_a|` (a-priori dot-product bound) plus the drift of
//!   the state recursion measured against fresh exponentials `e^{At}b` every
//!   64 steps, propagated to the integrals. It is reported separately.
//!
//! The **simple certified upper bound** `‖cL⁻ᵀ‖₂‖Lᵀb‖₂/α + |d|` (the tail
//! bound from `t = 0`) is reported as well.

use nalgebra::DMatrix;
use serde::Serialize;

use super::linalg::{
    expm_with_integral, log_norm, rows, solve_lyapunov, spectral_abscissa, spectral_norm,
    sym_eigenvalues, UNIT_ROUNDOFF,
};
use super::statespace::StateSpace;
use super::LmiError;
use crate::verdict::Verdict;

/// Maximal bisection depth below the base step.
pub const MAX_DEPTH: usize = 40;
/// Relative target for the total discretisation excess (upper − lower).
pub const REL_TARGET: f64 = 1e-10;
/// Relative target for the tail bound.
pub const TAIL_REL_TARGET: f64 = 1e-12;
/// Cap on base steps per entry (the bound stays valid, only wider, if hit).
pub const MAX_STEPS: usize = 5_000_000;

/// Certified interval for one entry `∫|h_ij| + |D_ij|`.
#[derive(Debug, Clone, Serialize)]
pub struct LinfEntry {
    /// Output index `i`.
    pub output: usize,
    /// Input index `j`.
    pub input: usize,
    /// `|D_ij|`, included in `lower` and `upper`.
    pub feedthrough: f64,
    /// Lower bound on `|D_ij| + ∫₀^∞ |h_ij|`.
    pub lower: f64,
    /// Upper bound on `|D_ij| + ∫₀^∞ |h_ij|`.
    pub upper: f64,
    /// Integration horizon `T` (seconds).
    pub horizon: f64,
    /// Base step `Δ₀` (seconds).
    pub base_step: f64,
    /// Number of base steps.
    pub steps: usize,
    /// Leaf intervals after bisection.
    pub leaves: usize,
    /// Leaves on which a sign change could not be excluded.
    pub flagged_leaves: usize,
    /// Deepest bisection level used.
    pub max_depth: usize,
    /// Sum over flagged leaves of `max(|v|, M₁Δ²/2) − |v|`.
    pub discretisation_excess: f64,
    /// Tail bound `∫_T^∞ |h|`.
    pub tail_bound: f64,
    /// Rounding allowance added to `upper`.
    pub rounding_allowance: f64,
    /// Whether [`MAX_STEPS`] was hit before the tail target.
    pub step_cap_reached: bool,
}

/// Result of [`linf_gain`].
#[derive(Debug, Clone, Serialize)]
pub struct LinfReport {
    /// Lower bound on the peak-to-peak gain (max row sum of entry lower bounds).
    pub lower: f64,
    /// Upper bound on the peak-to-peak gain (max row sum of entry upper bounds).
    pub upper: f64,
    /// `(upper − lower)/lower` (`None` if `lower = 0`).
    pub relative_width: Option<f64>,
    /// The simple certified upper bound from the Lyapunov decay estimate.
    pub simple_upper_bound: f64,
    /// The decay rate `α` used in the tail bounds (`AᵀP + PA + 2αP ≺ 0`).
    pub decay_rate: f64,
    /// Per-entry intervals, row-major over (output, input).
    pub entries: Vec<LinfEntry>,
    /// Description of the method for reports.
    pub method: &'static str,
}

/// Method text for [`LinfReport::method`].
pub const LINF_METHOD: &str = "L1 norm of the impulse response h(t) = C exp(At) B (plus |D|), \
max row sum for MIMO. Exact integrals on intervals from the exponential of the augmented matrix \
[[A, I],[0, 0]]dt; sign changes excluded by the derivative bound |h'| <= |cAx| + |cA^2| \
exp(mu(A)dt) |x| dt, otherwise the interval is bisected and bounded by M1 dt^2/2; tail bounded \
by |c L^-T| |L^T x(T)| / alpha with A'P + PA + 2 alpha P < 0 (P = LL' from A'P + PA = -I, \
checked by eigenvalues); an a-priori rounding allowance plus the measured recursion drift is \
added to the upper bound.";

impl LinfReport {
    /// Verdict on "peak-to-peak gain < `bound`": PASS if `upper < bound`,
    /// FAIL if `lower > bound`, INCONCLUSIVE otherwise.
    pub fn check_below(&self, bound: f64) -> (Verdict, String) {
        if self.upper < bound {
            (
                Verdict::Pass,
                format!("certified L-inf gain <= {:.10e} < {bound:.10e}", self.upper),
            )
        } else if self.lower > bound {
            (
                Verdict::Fail,
                format!("certified L-inf gain >= {:.10e} > {bound:.10e}", self.lower),
            )
        } else {
            (
                Verdict::Inconclusive,
                format!(
                    "bound {bound:.10e} lies inside the certified interval [{:.10e}, {:.10e}]",
                    self.lower, self.upper
                ),
            )
        }
    }
}

/// Precomputed data shared by all entries.
struct Shared {
    levels: Vec<(DMatrix<f64>, DMatrix<f64>)>,
    /// `levels` row-major, for the allocation-free leaves.
    rows: Vec<(Vec<f64>, Vec<f64>)>,
    dt0: f64,
    mu: f64,
    /// Cholesky factor `L` of `P` (`P = LLᵀ`).
    l: DMatrix<f64>,
    alpha: f64,
    a: DMatrix<f64>,
}

/// Tail-bound ingredients: `P` from `AᵀP + PA = −I` and a decay rate `α`
/// re-checked by eigenvalues.
fn decay_certificate(a: &DMatrix<f64>) -> Result<(DMatrix<f64>, f64), LmiError> {
    let n = a.nrows();
    let p = solve_lyapunov(a, &DMatrix::identity(n, n))?;
    let chol = p
        .clone()
        .cholesky()
        .ok_or_else(|| LmiError::Singular("Lyapunov P not positive definite".into()))?;
    let l = chol.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| LmiError::Singular("Cholesky factor".into()))?;
    let lyap = a.transpose() * &p + &p * a;
    let s = &linv * &lyap * linv.transpose();
    let lam_max = sym_eigenvalues(&s).last().copied().unwrap_or(0.0);
    if lam_max >= 0.0 {
        return Err(LmiError::NotHurwitz(spectral_abscissa(a)));
    }
    let mut alpha = -0.5 * lam_max * (1.0 - 1e-6);
    // Re-check AᵀP + PA + 2αP ≺ 0 directly, shrinking α if rounding bites.
    for _ in 0..60 {
        let m = &lyap + &p * (2.0 * alpha);
        let tol = 1e-9 * (lyap.norm() + 2.0 * alpha * p.norm());
        if sym_eigenvalues(&m).last().copied().unwrap_or(0.0) < -tol {
            return Ok((l, alpha));
        }
        alpha *= 0.5;
    }
    Err(LmiError::Singular("no decay rate could be verified".into()))
}

/// Running totals of one entry.
#[derive(Default)]
struct Acc {
    lower: f64,
    upper: f64,
    excess: f64,
    leaves: usize,
    flagged: usize,
    depth: usize,
    abs_terms: f64,
}

/// `y = m x` for a row-major `n × n` matrix `m` (`y` and `x` of length `n`).
// Hand-written: the leaves run millions of times on 3-state systems, where nalgebra's dynamic
// products spend most of their time allocating the result.
fn matvec(m: &[f64], x: &[f64], y: &mut [f64]) {
    let n = x.len();
    for (i, yi) in y.iter_mut().enumerate() {
        *yi = m[i * n..(i + 1) * n]
            .iter()
            .zip(x)
            .map(|(a, b)| a * b)
            .sum();
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

fn norm(x: &[f64]) -> f64 {
    dot(x, x).sqrt()
}

/// Row-major copy of a square matrix.
fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    rows(m).concat()
}

/// Per-level buffers of the bisection: `F x`, `E x` and the midpoint state.
struct Scratch {
    fx: Vec<f64>,
    xb: Vec<f64>,
    xm: Vec<f64>,
}

struct EntryCtx<'a> {
    /// `(e^{AΔ}, ∫₀^Δ e^{Aτ}dτ)` per level, row-major.
    levels: &'a [(Vec<f64>, Vec<f64>)],
    dt0: f64,
    mu: f64,
    c: Vec<f64>,
    ca: Vec<f64>,
    ca2_norm: f64,
    /// Allowed excess per unit time.
    density: f64,
}

impl EntryCtx<'_> {
    /// Integrates `|h|` over the level-`level` interval starting in state `x`; `scratch[0]`
    /// belongs to this level, the rest to the deeper ones.
    fn leaf(&self, x: &[f64], level: usize, acc: &mut Acc, scratch: &mut [Scratch]) {
        let (here, deeper) = scratch.split_at_mut(1);
        let s = &mut here[0];
        let (e, f) = &self.levels[level];
        let dt = self.dt0 / 2f64.powi(level as i32);
        matvec(f, x, &mut s.fx);
        let v = dot(&self.c, &s.fx);
        matvec(e, x, &mut s.xb);
        let ha = dot(&self.c, x);
        let hb = dot(&self.c, &s.xb);
        let growth = (self.mu * dt).exp().max(1.0);
        let m1 = dot(&self.ca, x).abs() + self.ca2_norm * growth * norm(x) * dt;
        let excluded = ha.abs() > m1 * dt || hb.abs() > m1 * dt;
        if excluded {
            self.finish_leaf(acc, v, v.abs(), &s.fx, level);
            return;
        }
        let up = v.abs().max(0.5 * m1 * dt * dt);
        let excess = up - v.abs();
        if excess > self.density * dt && level < MAX_DEPTH {
            let (eh, _) = &self.levels[level + 1];
            self.leaf(x, level + 1, acc, deeper);
            matvec(eh, x, &mut s.xm);
            self.leaf(&s.xm, level + 1, acc, deeper);
            return;
        }
        acc.flagged += 1;
        acc.excess += excess;
        self.finish_leaf(acc, v, up, &s.fx, level);
    }

    fn finish_leaf(&self, acc: &mut Acc, v: f64, up: f64, fx: &[f64], level: usize) {
        acc.lower += v.abs();
        acc.upper += up;
        acc.leaves += 1;
        acc.depth = acc.depth.max(level);
        // |c|·|F x| as the a-priori rounding scale of the dot product.
        acc.abs_terms += self
            .c
            .iter()
            .zip(fx)
            .map(|(c, y)| (c * y).abs())
            .sum::<f64>();
    }
}

fn entry_interval(
    sh: &Shared,
    c: DMatrix<f64>,
    b: DMatrix<f64>,
    d: f64,
    (i, j): (usize, usize),
) -> LinfEntry {
    let n = sh.a.nrows();
    let f0 = &sh.levels[0].1;
    // ‖cL⁻ᵀ‖₂ = ‖L⁻¹cᵀ‖₂ and ‖x‖_P = ‖Lᵀx‖₂.
    let cl =
        sh.l.solve_lower_triangular(&c.transpose())
            .map_or(f64::INFINITY, |w| w.norm());
    let lt = row_major(&sh.l.transpose());
    let mut ltx = vec![0.0; n];
    let mut p_norm = |x: &[f64]| {
        matvec(&lt, x, &mut ltx);
        norm(&ltx)
    };
    let (e0r, f0r) = &sh.rows[0];
    let cr: Vec<f64> = c.iter().copied().collect();
    let b0: Vec<f64> = b.iter().copied().collect();
    let mut fx = vec![0.0; n];
    let mut next = vec![0.0; n];

    // Pass 1: coarse lower bound L₀ and the number of steps to the tail target.
    let mut x = b0.clone();
    let mut l0 = 0.0;
    let mut steps = 0;
    let simple = cl * p_norm(&b0) / sh.alpha;
    loop {
        matvec(f0r, &x, &mut fx);
        l0 += dot(&cr, &fx).abs();
        matvec(e0r, &x, &mut next);
        std::mem::swap(&mut x, &mut next);
        steps += 1;
        let scale = if l0 > 0.0 { l0 } else { simple };
        if cl * p_norm(&x) / sh.alpha <= TAIL_REL_TARGET * scale || steps >= MAX_STEPS {
            break;
        }
    }
    let horizon = steps as f64 * sh.dt0;
    let scale = if l0 > 0.0 { l0 } else { simple };
    let ctx = EntryCtx {
        levels: &sh.rows,
        dt0: sh.dt0,
        mu: sh.mu,
        ca: (&c * &sh.a).iter().copied().collect(),
        ca2_norm: (&c * &sh.a * &sh.a).norm(),
        c: cr,
        density: REL_TARGET * scale / horizon.max(f64::MIN_POSITIVE),
    };
    let mut scratch: Vec<Scratch> = (0..=MAX_DEPTH)
        .map(|_| Scratch {
            fx: vec![0.0; n],
            xb: vec![0.0; n],
            xm: vec![0.0; n],
        })
        .collect();

    // Pass 2: the certified sums, with a drift check every 64 steps.
    let mut acc = Acc::default();
    let mut x = b0.clone();
    let mut drift: f64 = 0.0;
    let b_p = p_norm(&b0);
    for k in 0..steps {
        ctx.leaf(&x, 0, &mut acc, &mut scratch);
        matvec(e0r, &x, &mut next);
        std::mem::swap(&mut x, &mut next);
        if (k + 1) % 64 == 0 || k + 1 == steps {
            let t = (k + 1) as f64 * sh.dt0;
            let direct = (&sh.a * t).exp() * &b;
            if b_p > 0.0 {
                let diff: Vec<f64> = x.iter().zip(direct.iter()).map(|(p, q)| p - q).collect();
                drift = drift.max(p_norm(&diff) / b_p);
            }
        }
    }
    let tail_bound = cl * p_norm(&x) / sh.alpha;
    // Drift δ (relative to ‖b‖_P) in every state perturbs each base-step
    // integral by at most ‖c F₀ L⁻ᵀ‖₂·δ·‖b‖_P.
    let cf_l =
        sh.l.solve_lower_triangular(&(&c * f0).transpose())
            .map_or(f64::INFINITY, |w| w.norm());
    let rounding =
        32.0 * n as f64 * UNIT_ROUNDOFF * acc.abs_terms + steps as f64 * cf_l * drift * b_p;
    LinfEntry {
        output: i,
        input: j,
        feedthrough: d.abs(),
        lower: d.abs() + (acc.lower - rounding).max(0.0),
        upper: d.abs() + acc.upper + tail_bound + rounding,
        horizon,
        base_step: sh.dt0,
        steps,
        leaves: acc.leaves,
        flagged_leaves: acc.flagged,
        max_depth: acc.depth,
        discretisation_excess: acc.excess,
        tail_bound,
        rounding_allowance: rounding,
        step_cap_reached: steps >= MAX_STEPS,
    }
}

/// Certified interval for the L∞ (peak-to-peak) gain of a system with
/// Hurwitz `A` (`n ≤` [`super::linalg::MAX_DIRECT_LYAPUNOV_STATES`]).
///
/// Errors with [`LmiError::NotHurwitz`] if no decay certificate exists
/// (the gain may then be infinite; no finite upper bound can be given).
pub fn linf_gain(sys: &StateSpace) -> Result<LinfReport, LmiError> {
    let a = &sys.a;
    let abscissa = spectral_abscissa(a);
    if abscissa >= 0.0 {
        return Err(LmiError::NotHurwitz(abscissa));
    }
    let (l, alpha) = decay_certificate(a)?;
    let dt0 = 0.5 / spectral_norm(a);
    let levels: Vec<_> = (0..=MAX_DEPTH)
        .map(|k| expm_with_integral(a, dt0 / 2f64.powi(k as i32)))
        .collect();
    let row_levels = levels
        .iter()
        .map(|(e, f)| (row_major(e), row_major(f)))
        .collect();
    let sh = Shared {
        levels,
        rows: row_levels,
        dt0,
        mu: log_norm(a),
        l,
        alpha,
        a: a.clone(),
    };
    let (p, m) = (sys.outputs(), sys.inputs());
    let mut entries = Vec::with_capacity(p * m);
    let mut simple_rows = vec![0.0; p];
    let lt = sh.l.transpose();
    for (i, simple_row) in simple_rows.iter_mut().enumerate() {
        let c = sys.c.rows(i, 1).into_owned();
        let cl =
            sh.l.solve_lower_triangular(&c.transpose())
                .map_or(f64::INFINITY, |w| w.norm());
        for j in 0..m {
            let b = sys.b.columns(j, 1).into_owned();
            *simple_row += cl * (&lt * &b).norm() / alpha + sys.d[(i, j)].abs();
            entries.push(entry_interval(&sh, c.clone(), b, sys.d[(i, j)], (i, j)));
        }
    }
    let row_sum = |f: &dyn Fn(&LinfEntry) -> f64| {
        (0..p)
            .map(|i| entries[i * m..(i + 1) * m].iter().map(f).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let lower = row_sum(&|e| e.lower);
    let upper = row_sum(&|e| e.upper);
    Ok(LinfReport {
        lower,
        upper,
        relative_width: (lower > 0.0).then(|| (upper - lower) / lower),
        simple_upper_bound: simple_rows.iter().copied().fold(0.0, f64::max),
        decay_rate: alpha,
        entries,
        method: LINF_METHOD,
    })
}

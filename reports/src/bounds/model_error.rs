//! Bounds of the model error of a controller that computes with θ̂ while the plant has θ.
//!
//! Computed torque with a model, τ = M̂(q)a + N̂(q, q̇) with M̂ = M(q, θ̂), N̂ = N(q, q̇, θ̂), gives
//! the error equation `ë + K_v ė + K_p e = M⁻¹(ΔM a + ΔN)` with `ΔM = M − M̂`, `ΔN = N − N̂`
//! (derivation in `docs/controllers/approximate-ct.md`). The theorems of the approximate
//! computed-torque and the small-gain designs need, over the region and every θ in a box Θ:
//!
//! * `β = sup ‖M⁻¹ΔM‖₂ = sup ‖I − M⁻¹M̂‖₂`, the relative inertia error;
//! * `sup ‖M⁻¹‖₂` over Θ, and `sup ‖ΔG‖₂`, `sup ‖ΔF‖₂`, the Coriolis constant `ζ_Δc` of ΔC.
//!
//! **β is certified through a symmetric matrix inequality**, not as ‖M⁻¹‖·‖ΔM‖ (which is off by
//! the condition number of M, a factor 10-40 on the bundled arms). First the error relative to
//! the *model*, `β̂ = sup ‖M̂⁻¹ΔM‖₂`: with M̂ symmetric positive definite and ΔM symmetric,
//! `‖ΔM M̂⁻¹‖₂ ≤ β̂ ⟺ ΔM² ⪯ β̂²M̂² ⟺ S = [[β̂M̂², ΔM], [ΔM, β̂I]] ⪰ 0` (congruence by M̂, then a
//! Schur complement), and `‖M̂⁻¹ΔM‖₂ = ‖(ΔM M̂⁻¹)ᵀ‖₂`. M̂ does not depend on θ and ΔM is affine in
//! θ, so S is affine in θ: its λ_min is concave there and the θ box is covered by its corners,
//! leaving only q to branch on. A trial β̂ is certified when the branch and bound of
//! [`super::bound_eigs_sym`] proves `inf λ_min(S) > 0`; a trial whose certified *upper* end of that
//! infimum is negative proves β̂ below the supremum (a certified lower end). Trials start at a
//! sampled estimate and grow geometrically. Then, with X = M̂⁻¹ΔM, `M⁻¹ΔM = (I + X)⁻¹X`, so
//! `β ≤ β̂/(1 − β̂)` when β̂ < 1 (Neumann series).

use super::{bound_coriolis, bound_eigs_sym, bound_matrix_norm, inverse_norm, Bound};
use super::{BoundsError, ModelExprs, Options, Sense, Tape, VarBox};
use armgen_gen::sym::{Ex, Graph, Var};
use nalgebra::DMatrix;
use serde::Serialize;
use std::collections::HashMap;

/// Model-error bounds over a region whose θ box is the set Θ of admissible plants.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelErrorBounds {
    /// β̂ = sup ‖M̂⁻¹ΔM‖₂ = sup ‖M(q,θ̂)⁻¹M(q,θ) − I‖₂ (dimensionless), certified by the
    /// matrix inequality of the module docs.
    pub beta_hat: Bound,
    /// β = sup ‖M⁻¹ΔM‖₂ = sup ‖I − M(q,θ)⁻¹M(q,θ̂)‖₂ ≤ β̂/(1 − β̂) (dimensionless; +∞ unless
    /// β̂ < 1): `certified[1]` is the bound to use.
    pub beta: Bound,
    /// μ1 over Θ, kg·m².
    pub mu1: Bound,
    /// sup ‖M⁻¹‖₂ over Θ, 1/(kg·m²).
    pub minv_norm: Bound,
    /// sup ‖ΔN‖₂ over the region (q̇ in its speed box), ΔN = ΔC(q,q̇)q̇ + ΔG + ΔF, N·m.
    /// (The sharper sup ‖M̂⁻¹ΔN‖₂ by the matrix inequality of β̂ costs ~40 s on the two-link arm
    /// for a factor-2 enclosure, because q̇ must be branched on too; not worth it yet.)
    pub dn_max: Bound,
    /// ν_G = sup ‖M̂⁻¹ΔG‖₂ over q and Θ, rad/s² (certified like β̂).
    pub nu_g: Bound,
    /// ν_C = sup ‖M̂⁻¹D_C‖₂ with ΔC(q, q̇)q̇ = D_C(q)(q̇ ⊗ q̇), D_C n×n² (half the Hessian in q̇),
    /// so ‖M̂⁻¹ΔC(q, q̇)q̇‖ ≤ ν_C‖q̇‖², 1 (rad⁻¹; certified like β̂).
    pub nu_c: Bound,
    /// ζ_Δc with ‖ΔC(q, x)y‖ ≤ ζ_Δc‖x‖‖y‖, kg·m².
    pub dzeta_c: Bound,
    /// sup ‖G(q,θ) − G(q,θ̂)‖₂, N·m.
    pub dg_max: Bound,
    /// sup ‖F(q̇,θ) − F(q̇,θ̂)‖₂, N·m.
    pub df_max: Bound,
}

/// The model-error bounds of `m` over `region` (its θ box is Θ) against the model θ̂.
pub fn model_error_bounds(
    m: &ModelExprs<'_>,
    region: &VarBox,
    theta_hat: &[f64],
    opts: &Options,
) -> Result<ModelErrorBounds, BoundsError> {
    let n = m.n;
    let mut g = m.graph.clone();
    let map: HashMap<Var, Ex> = theta_hat
        .iter()
        .enumerate()
        .map(|(i, &v)| (Var::Theta(i as u16), g.constant(v)))
        .collect();
    let diff = |g: &mut Graph, es: &[Ex]| -> (Vec<Ex>, Vec<Ex>) {
        let hat = g.substitute(es, &map);
        let d = es.iter().zip(&hat).map(|(&a, &b)| g.sub(a, b)).collect();
        (hat, d)
    };
    let (m_hat, dm) = diff(&mut g, m.mass_matrix);
    let (_, dc) = diff(&mut g, m.coriolis);
    let (_, dgv) = diff(&mut g, m.gravity);
    let (_, dfv) = diff(&mut g, m.friction);
    let (mu1, _) = bound_eigs_sym(&g, m.mass_matrix, region, opts)?;
    let minv_norm = inverse_norm(&mu1);
    let beta_hat = relative_inertia_error(&mut g, &m_hat, &dm, n, region, opts)?;
    // The sampled sup of ‖M⁻¹ΔM‖ itself (M at θ), to show beside the bound.
    let (beta_est, _, _) = sampled_sup(&g, m.mass_matrix, &dm, n, n, region, opts)?;
    let beta = through_inverse(&beta_hat, beta_est);
    let dn: Vec<Ex> = (0..n)
        .map(|i| {
            let terms: Vec<Ex> = (0..n)
                .map(|j| {
                    let qd = g.var(Var::Qd(j as u16));
                    g.mul(dc[i * n + j], qd)
                })
                .chain([dgv[i], dfv[i]])
                .collect();
            g.sum(terms)
        })
        .collect();
    let dn_max = bound_matrix_norm(&g, &dn, n, 1, region, opts)?;
    let nu_g = model_inverse_gain(&mut g, &m_hat, &dgv, n, 1, region, opts)?;
    // D_C[i, (j, k)] = ½ ∂²(ΔC q̇)_i/∂q̇_j∂q̇_k: (ΔC q̇)_i is a quadratic form in q̇.
    let cq: Vec<Ex> = (0..n)
        .map(|i| {
            let terms: Vec<Ex> = (0..n)
                .map(|j| {
                    let qd = g.var(Var::Qd(j as u16));
                    g.mul(dc[i * n + j], qd)
                })
                .collect();
            g.sum(terms)
        })
        .collect();
    let half = g.constant(0.5);
    let mut d_c = vec![g.zero(); n * n * n];
    for j in 0..n {
        let dj = g.diff_all(&cq, Var::Qd(j as u16));
        for k in 0..n {
            let djk = g.diff_all(&dj, Var::Qd(k as u16));
            for i in 0..n {
                d_c[i * n * n + j * n + k] = g.mul(half, djk[i]);
            }
        }
    }
    let nu_c = model_inverse_gain(&mut g, &m_hat, &d_c, n, n * n, region, opts)?;
    let dzeta_c = bound_coriolis(&g, &dc, region, opts)?;
    let dg_max = bound_matrix_norm(&g, &dgv, n, 1, region, opts)?;
    let df_max = bound_matrix_norm(&g, &dfv, n, 1, region, opts)?;
    Ok(ModelErrorBounds {
        beta_hat,
        beta,
        mu1,
        minv_norm,
        dn_max,
        nu_g,
        nu_c,
        dzeta_c,
        dg_max,
        df_max,
    })
}

/// Trial bounds, as multiples of the (pattern-searched) sampled supremum, with the
/// branch-and-bound budget of each: close trials are cheap to give up on, wide ones get more.
const TRIALS: [(f64, usize); 7] = [
    (1.005, 2_000),
    (1.02, 4_000),
    (1.05, 4_000),
    (1.2, 20_000),
    (1.5, 20_000),
    (2.0, 50_000),
    (3.0, 50_000),
];

/// Row-major product of two n×n expression matrices.
fn mat_mul(g: &mut Graph, a: &[Ex], b: &[Ex], n: usize) -> Vec<Ex> {
    let mut out = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let terms: Vec<Ex> = (0..n).map(|k| g.mul(a[i * n + k], b[k * n + j])).collect();
            out.push(g.sum(terms));
        }
    }
    out
}

/// `β ≤ β̂/(1 − β̂)` from a bound of β̂ (unbounded unless β̂ < 1).
fn through_inverse(beta_hat: &Bound, sampled: f64) -> Bound {
    let f = |b: f64| {
        if b < 1.0 {
            // Round up: the bound must stay a bound.
            (b / (1.0 - b)) * (1.0 + 4.0 * f64::EPSILON)
        } else {
            f64::INFINITY
        }
    };
    let [lo, hi] = beta_hat.certified;
    Bound {
        sense: Sense::Max,
        // The lower end of β is not implied by β̂'s; the trivially valid 0 is reported.
        certified: [0.0, f(hi)],
        sampled: [0.0, sampled],
        gap: 1.0,
        boxes_explored: beta_hat.boxes_explored,
        converged: beta_hat.converged && hi < 1.0,
        method: format!(
            "β ≤ β̂/(1 − β̂) (M⁻¹ΔM = (I + M̂⁻¹ΔM)⁻¹M̂⁻¹ΔM) with β̂ ∈ [{lo:.6e}, {hi:.6e}] from: {}",
            beta_hat.method
        ),
        witness: beta_hat.witness.clone(),
    }
}

/// Certified enclosure of `sup ‖M̂⁻¹ΔM‖₂` (see the module docs); `mass_hat` must not depend on θ.
pub fn relative_inertia_error(
    g: &mut Graph,
    mass: &[Ex],
    dm: &[Ex],
    n: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    model_inverse_gain(g, mass, dm, n, n, region, opts)
}

/// Certified enclosure of `sup ‖M̂⁻¹D‖₂` for an n×m expression matrix D (row-major; a vector
/// when m = 1) through `[[sM̂², D], [Dᵀ, sI]] ⪰ 0 ⟺ DᵀM̂⁻²D ⪯ s²I` (see the module docs).
/// `mass` (M̂) must not depend on θ; D may, affinely for the θ corners to apply.
pub fn model_inverse_gain(
    g: &mut Graph,
    mass: &[Ex],
    dm: &[Ex],
    n: usize,
    m: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    let (est, witness, samples) = sampled_sup(g, mass, dm, n, m, region, opts)?;
    let method_base = "sup ‖M̂⁻¹D‖₂ via [[sM̂², D], [Dᵀ, sI]] ⪰ 0 (congruence and Schur complement; affine in θ, \
                       so the θ corners suffice), each trial s certified by the branch and bound of its inf λ_min > 0";
    if est == 0.0 && dm.iter().all(|&e| g.is_const(e, 0.0)) {
        return Ok(Bound {
            sense: Sense::Max,
            certified: [0.0, 0.0],
            sampled: [0.0, 0.0],
            gap: 0.0,
            boxes_explored: 0,
            converged: true,
            method: "ΔM ≡ 0: θ̂ is the only admissible θ".into(),
            witness: Vec::new(),
        });
    }
    let m2 = mat_mul(g, mass, mass, n);
    let k = n + m;
    let schur = |beta: f64, m2: &DMatrix<f64>, d: &DMatrix<f64>| {
        let mut s = DMatrix::zeros(k, k);
        s.view_mut((0, 0), (n, n)).copy_from(&(m2 * beta));
        s.view_mut((0, n), (n, m)).copy_from(d);
        s.view_mut((n, 0), (m, n)).copy_from(&d.transpose());
        s.view_mut((n, n), (m, m)).fill_with_identity();
        s.view_mut((n, n), (m, m)).scale_mut(beta);
        s
    };
    // The smallest sampled λ_min(S): the search only has to prove the infimum positive, so it
    // may stop once its enclosure is narrower than half of that (`abs_tol`).
    let sampled_lambda = |beta: f64| {
        samples
            .iter()
            .map(|(mm, dd)| schur(beta, &(mm * mm), dd).symmetric_eigenvalues().min())
            .fold(f64::INFINITY, f64::min)
    };
    let gap_of = |g: &mut Graph, beta: f64, budget: usize| -> Result<Bound, BoundsError> {
        let trial = Options {
            abs_tol: (0.5 * sampled_lambda(beta)).max(opts.abs_tol),
            // A trial too close to the supremum cannot be decided; a small budget moves on to
            // the next, wider one sooner.
            max_boxes: opts.max_boxes.min(budget),
            ..opts.clone()
        };
        let b = g.constant(beta);
        let zero = g.zero();
        let mut s = vec![zero; k * k];
        for i in 0..n {
            for j in 0..n {
                s[i * k + j] = g.mul(b, m2[i * n + j]);
            }
            for j in 0..m {
                s[i * k + n + j] = dm[i * m + j];
                s[(n + j) * k + i] = dm[i * m + j];
            }
        }
        for j in 0..m {
            s[(n + j) * k + n + j] = b;
        }
        Ok(bound_eigs_sym(g, &s, region, &trial)?.0)
    };
    let base = est.max(1e-12);
    // Certified lower end: a trial just under the estimate whose λ_min is certified negative
    // somewhere (a Rayleigh quotient at a point) proves the supremum exceeds it.
    let below = base * (1.0 - 1e-6);
    let lower = if gap_of(g, below, 2_000)?.certified[1] < 0.0 {
        below
    } else {
        0.0
    };
    let mut boxes = 0;
    for (k, &(factor, budget)) in TRIALS.iter().enumerate() {
        let beta = base * factor;
        let b = gap_of(g, beta, budget)?;
        boxes += b.boxes_explored;
        if b.certified[0] > 0.0 {
            let certified = [lower, beta];
            return Ok(Bound {
                sense: Sense::Max,
                certified,
                sampled: [0.0, est],
                gap: (beta - lower) / beta,
                boxes_explored: boxes,
                converged: true,
                method: format!(
                    "{method_base}; certified at s = {beta:.6e} (trial {k}, {factor}× the sampled sup: λ_min ≥ {:.3e}); lower end: {}",
                    b.certified[0],
                    if lower > 0.0 {
                        "a trial below the estimate with a certified negative eigenvalue at a point"
                    } else {
                        "0 (the trial below the estimate was not decided)"
                    }
                ),
                witness: witness.clone(),
            });
        }
    }
    Ok(Bound {
        sense: Sense::Max,
        certified: [lower, f64::INFINITY],
        sampled: [0.0, est],
        gap: f64::INFINITY,
        boxes_explored: boxes,
        converged: false,
        method: format!(
            "{method_base}; no trial up to {:.3e} was certified",
            base * TRIALS[TRIALS.len() - 1].0
        ),
        witness,
    })
}

/// Sampled estimate of sup ‖M⁻¹ΔM‖₂: random points and the corners of the region, in floating
/// point (a starting point for the certified trials, never a bound). Returns the value, where, and
/// the sampled (M, ΔM).
#[allow(clippy::type_complexity)]
fn sampled_sup(
    g: &Graph,
    mass: &[Ex],
    dm: &[Ex],
    n: usize,
    m: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<(f64, Vec<(String, f64)>, Vec<(DMatrix<f64>, DMatrix<f64>)>), BoundsError> {
    let outs: Vec<Ex> = mass.iter().chain(dm).copied().collect();
    let tape = Tape::new(g, &outs);
    let root = tape.root_box(region)?;
    let dims = tape.dims().to_vec();
    // A deterministic xorshift stream: reports must be byte-identical across runs.
    let mut state = opts.seed | 1;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let d = root.len();
    // θ enters M affinely, so the worst plants tend to sit at corners of the θ box: random
    // samples snap each θ to an end half of the time.
    let is_theta: Vec<bool> = dims.iter().map(|v| matches!(v, Var::Theta(_))).collect();
    let corners = if d <= 12 { 1usize << d } else { 0 };
    let samples = opts.samples.max(64) * 8;
    let (mut best, mut at) = (0.0f64, vec![0.0; d]);
    let mut kept = Vec::new();
    for s in 0..corners + samples {
        let x: Vec<f64> = root
            .iter()
            .enumerate()
            .map(|(k, iv)| {
                if s < corners {
                    if s >> k & 1 == 1 {
                        iv.hi()
                    } else {
                        iv.lo()
                    }
                } else if is_theta[k] && uniform() < 0.5 {
                    if uniform() < 0.5 {
                        iv.lo()
                    } else {
                        iv.hi()
                    }
                } else {
                    iv.lo() + uniform() * (iv.hi() - iv.lo())
                }
            })
            .collect();
        let v = tape.eval_f64(&x);
        let mm = DMatrix::from_row_slice(n, n, &v[..n * n]);
        let dd = DMatrix::from_row_slice(n, m, &v[n * n..]);
        let Some(minv) = mm.clone().try_inverse() else {
            continue;
        };
        let val = (minv * &dd).singular_values().max();
        if val > best {
            best = val;
            at = x;
        }
        kept.push((mm, dd));
    }
    // Pattern search from the best sample: the trials should start just above the supremum.
    let value = |x: &[f64]| {
        let v = tape.eval_f64(x);
        let mm = DMatrix::from_row_slice(n, n, &v[..n * n]);
        let dd = DMatrix::from_row_slice(n, m, &v[n * n..]);
        mm.try_inverse()
            .map_or(0.0, |minv| (minv * dd).singular_values().max())
    };
    let mut step: Vec<f64> = root.iter().map(|iv| 0.05 * (iv.hi() - iv.lo())).collect();
    for _ in 0..40 {
        let mut improved = false;
        for k in 0..d {
            for sgn in [-1.0, 1.0] {
                let mut y = at.clone();
                y[k] = (y[k] + sgn * step[k]).clamp(root[k].lo(), root[k].hi());
                let v = value(&y);
                if v > best {
                    (best, at, improved) = (v, y, true);
                }
            }
        }
        if !improved {
            step.iter_mut().for_each(|s| *s *= 0.5);
        }
    }
    let witness = dims
        .iter()
        .zip(at)
        .map(|(&v, x)| (super::var_name(v), x))
        .collect();
    Ok((best, witness, kept))
}

//! Bounds of the model error of a controller that computes with θ̂ while the plant has θ.
//!
//! Computed torque with a model, τ = M̂(q)a + N̂(q, q̇) with M̂ = M(q, θ̂), N̂ = N(q, q̇, θ̂), gives
//! the error equation `ë + K_v ė + K_p e = M⁻¹(ΔM a + ΔN)` with `ΔM = M − M̂`, `ΔN = N − N̂`
//! (derivation in `docs/controllers/approximate-ct.md`). The theorems of the approximate
//! computed-torque and the small-gain designs need, over the region and every θ in a box Θ:
//!
//! * `β = sup ‖M⁻¹ΔM‖₂ = sup ‖I − M⁻¹M̂‖₂`, the relative inertia error;
//! * `sup ‖M⁻¹‖₂` over Θ, `ν_G = sup ‖M̂⁻¹ΔG‖₂`, `ν_C` of `M̂⁻¹ΔC(q, q̇)q̇` and `sup ‖ΔF‖₂`.
//!
//! **The norms of `M̂⁻¹D` are bounded directly**, not as ‖M̂⁻¹‖·‖D‖ (which is off by the
//! condition number of M, a factor 10-40 on the bundled arms): [`bound_inverse_product_norm`]
//! encloses F = M̂⁻¹D on each box of a branch and bound over q by interval linear algebra on the
//! canonical-form enclosures of M̂ and D (see [`super::solve`]), and bounds ‖F‖₂ with the
//! first-order vertex bound of the other norms. M̂ does not depend on θ and D is affine in θ, so
//! F is affine there, −‖F‖ concave, and the θ box is covered by its corners: only q is branched
//! on. First the error relative to the *model*, `β̂ = sup ‖M̂⁻¹ΔM‖₂`; then, with X = M̂⁻¹ΔM,
//! `M⁻¹ΔM = (I + X)⁻¹X`, so `β ≤ β̂/(1 − β̂)` when β̂ < 1 (Neumann series).
//!
//! (Until 2026-12 these constants were certified through the matrix inequality
//! `[[sM̂², D], [Dᵀ, sI]] ⪰ 0` for a ladder of trial s; on the PUMA 560 ν_C alone did not finish
//! in 15 minutes, because M̂² has ~10⁵ trigonometric terms and the 42 × 42 pencil is costly. The
//! direct enclosure gives all of them, tighter, in ~4 minutes.)

use super::{bound_eig_min, bound_inverse_product_norm, bound_matrix_norm, inverse_norm, Bound};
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
    /// ν_G = sup ‖M̂⁻¹ΔG‖₂ over q and Θ, rad/s² (certified like β̂).
    pub nu_g: Bound,
    /// ν_C with ‖M̂⁻¹ΔC(q, q̇)q̇‖ ≤ ν_C‖q̇‖² (1, i.e. rad⁻¹; certified like β̂): ΔC(q, q̇)q̇ =
    /// D_C(q)(q̇ ⊗ q̇) with D_C n×n² (half the Hessian in q̇), restricted to the symmetric tensors
    /// (the n × n(n+1)/2 matrix D_s of `model_error_bounds`), ν_C = sup ‖M̂⁻¹D_s‖₂.
    pub nu_c: Bound,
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
    let mu1 = bound_eig_min(&g, m.mass_matrix, region, opts)?;
    let minv_norm = inverse_norm(&mu1);
    let beta_hat = relative_inertia_error(&g, &m_hat, &dm, n, region, opts)?;
    // The sampled sup of ‖M⁻¹ΔM‖ itself (M at θ), to show beside the bound.
    let beta_est = sampled_sup(&g, m.mass_matrix, &dm, n, n, region, opts)?;
    let beta = through_inverse(&beta_hat, beta_est);
    let nu_g = model_inverse_gain(&g, &m_hat, &dgv, n, 1, region, opts)?;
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
    // D_C q̇⊗q̇ only sees the symmetric part of q̇⊗q̇, whose coordinates v_jj = q̇_j²,
    // v_jk = √2 q̇_j q̇_k (j < k) have ‖v‖ = ‖q̇‖²: so ν_C = sup ‖M̂⁻¹D_s‖₂ with D_s the n × n(n+1)/2
    // matrix of columns D_C[:, jj] and √2·D_C[:, jk] (exact: both columns of a pair are equal),
    // which is no larger and cheaper to bound (6 DOF: 21 columns instead of 36).
    let half = g.constant(0.5);
    // The f64 nearest √2 rounded up: a column scale ≥ √2 only enlarges the norm.
    let root2 = g.constant(std::f64::consts::SQRT_2.next_up());
    let cols = n * (n + 1) / 2;
    let mut d_s = vec![g.zero(); n * cols];
    let mut col = 0;
    for j in 0..n {
        let dj = g.diff_all(&cq, Var::Qd(j as u16));
        for k in j..n {
            let djk = g.diff_all(&dj, Var::Qd(k as u16));
            for i in 0..n {
                let e = g.mul(half, djk[i]);
                d_s[i * cols + col] = if k == j { e } else { g.mul(root2, e) };
            }
            col += 1;
        }
    }
    let nu_c = model_inverse_gain(&g, &m_hat, &d_s, n, cols, region, opts)?;
    let df_max = bound_matrix_norm(&g, &dfv, n, 1, region, opts)?;
    Ok(ModelErrorBounds {
        beta_hat,
        beta,
        mu1,
        minv_norm,
        nu_g,
        nu_c,
        df_max,
    })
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
    g: &Graph,
    mass: &[Ex],
    dm: &[Ex],
    n: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    model_inverse_gain(g, mass, dm, n, n, region, opts)
}

/// Certified enclosure of `sup ‖M̂⁻¹D‖₂` for an n×m expression matrix D (row-major; a vector
/// when m = 1), by [`bound_inverse_product_norm`]: D may depend on θ, affinely for the θ corners
/// to apply; `mass` (M̂) must not.
pub fn model_inverse_gain(
    g: &Graph,
    mass: &[Ex],
    dm: &[Ex],
    n: usize,
    m: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    if dm.iter().all(|&e| g.is_const(e, 0.0)) {
        return Ok(Bound {
            sense: Sense::Max,
            certified: [0.0, 0.0],
            sampled: [0.0, 0.0],
            gap: 0.0,
            boxes_explored: 0,
            converged: true,
            method: "D ≡ 0: θ̂ is the only admissible θ".into(),
            witness: Vec::new(),
        });
    }
    bound_inverse_product_norm(g, mass, dm, n, m, region, opts)
}

/// Sampled estimate of sup ‖M⁻¹D‖₂ (M depending on θ): random points, the corners of the region
/// and a pattern search from the best, in floating point (shown beside a bound, never one).
fn sampled_sup(
    g: &Graph,
    mass: &[Ex],
    dm: &[Ex],
    n: usize,
    m: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<f64, BoundsError> {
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
    }
    // Pattern search from the best sample, so that the estimate comes close to the supremum.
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
    Ok(best)
}

//! Arm-level model bounds: μ1, μ2, ‖M⁻¹‖, ζ_c, sup ‖G‖, sup ‖F‖ over the operating region.
//!
//! The expressions are those of the arm's symbolic dynamics (the same graph the generated code is
//! emitted from), so the bounds are bounds of the code the controller runs against.

use super::{
    bound_coriolis, bound_eigs_sym, bound_matrix_norm, inverse_norm, Bound, BoundsError, Interval,
    Options, VarBox,
};
use armgen_gen::dynamics::Dynamics;
use armgen_gen::model::{Arm, Param, Region};
use armgen_gen::sym::{Ex, Graph};
use serde::Serialize;

/// The expressions the model bounds are computed from: a view of the arm's dynamics.
/// Matrices are row-major n×n, vectors have n entries, all in `graph`.
#[derive(Clone, Copy, Debug)]
pub struct ModelExprs<'a> {
    /// The expression graph.
    pub graph: &'a Graph,
    /// Degrees of freedom.
    pub n: usize,
    /// M(q, θ), kg·m² (kg for prismatic rows/columns).
    pub mass_matrix: &'a [Ex],
    /// C(q, q̇, θ), Christoffel form, linear in q̇.
    pub coriolis: &'a [Ex],
    /// G(q, θ), N·m (N).
    pub gravity: &'a [Ex],
    /// F(q̇, θ), N·m (N).
    pub friction: &'a [Ex],
}

impl<'a> From<&'a Dynamics> for ModelExprs<'a> {
    fn from(d: &'a Dynamics) -> ModelExprs<'a> {
        ModelExprs {
            graph: &d.graph,
            n: d.n,
            mass_matrix: &d.mass_matrix,
            coriolis: &d.coriolis,
            gravity: &d.gravity,
            friction: &d.friction,
        }
    }
}

/// Which θ the bounds hold for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ThetaRange {
    /// θ at its nominal value (bounds of the nominal model).
    Nominal,
    /// Every θ in its `[min, max]` range (bounds of every admissible model).
    Uncertain,
}

/// Settings of [`model_bounds`].
#[derive(Clone, Debug, PartialEq)]
pub struct ModelBoundsOptions {
    /// Branch-and-bound settings, shared by every bound.
    pub bounds: Options,
    /// Which θ.
    pub theta: ThetaRange,
}

impl Default for ModelBoundsOptions {
    fn default() -> ModelBoundsOptions {
        ModelBoundsOptions {
            bounds: Options::default(),
            theta: ThetaRange::Nominal,
        }
    }
}

/// Certified model bounds over the operating region, each with its sampled estimate and method.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelBounds {
    /// The region the bounds hold on: q box (rad or m), q̇ box (rad/s or m/s), θ box.
    pub region: VarBox,
    /// Which θ.
    pub theta: ThetaRange,
    /// μ1 = inf λ_min(M(q, θ)), kg·m²: `certified[0]` is the bound to use.
    pub mu1: Bound,
    /// μ2 = sup λ_max(M(q, θ)) = sup ‖M‖₂, kg·m²: `certified[1]` is the bound to use.
    pub mu2: Bound,
    /// sup ‖M⁻¹(q, θ)‖₂ = 1/μ1, 1/(kg·m²).
    pub minv_norm: Bound,
    /// ζ_c with ‖C(q, x)y‖ ≤ ζ_c‖x‖‖y‖, kg·m² (per rad): `certified[1]` is a valid ζ_c,
    /// `certified[0]` a certified lower bound of the best one, so `gap` includes the slack of the
    /// Cauchy–Schwarz step (see [`bound_coriolis`]).
    pub zeta_c: Bound,
    /// sup ‖G(q, θ)‖₂, N·m.
    pub g_max: Bound,
    /// sup ‖F(q̇, θ)‖₂ over |q̇ᵢ| ≤ q̇_max,i, N·m.
    pub f_max: Bound,
}

/// The region box of an arm: q from `region.q`, q̇ ∈ [−q̇_max, q̇_max], θ per `theta`.
/// q̈, v and a are left out: the model bounds do not use them (an expression that did would be
/// reported as a missing variable rather than silently taken as 0).
pub fn region_box(region: &Region, params: &[Param], theta: ThetaRange) -> VarBox {
    VarBox {
        q: region
            .q
            .iter()
            .map(|&[lo, hi]| Interval::new(lo, hi))
            .collect(),
        qd: region
            .qd
            .iter()
            .map(|&m| Interval::symmetric(m.abs()))
            .collect(),
        qdd: Vec::new(),
        v: Vec::new(),
        a: Vec::new(),
        theta: params
            .iter()
            .map(|p| match theta {
                ThetaRange::Nominal => Interval::point(p.nominal),
                ThetaRange::Uncertain => Interval::new(p.min, p.max),
            })
            .collect(),
    }
}

/// Computes every model bound of `m` over `region` (see [`ModelBounds`]).
pub fn model_bounds(
    m: &ModelExprs<'_>,
    region: &VarBox,
    theta: ThetaRange,
    opts: &Options,
) -> Result<ModelBounds, BoundsError> {
    let n = m.n;
    let check = |what: &str, len: usize, want: usize| {
        if len == want {
            Ok(())
        } else {
            Err(BoundsError::Shape(format!(
                "{what}: {len} entries, want {want}"
            )))
        }
    };
    check("mass matrix", m.mass_matrix.len(), n * n)?;
    check("coriolis matrix", m.coriolis.len(), n * n)?;
    check("gravity", m.gravity.len(), n)?;
    check("friction", m.friction.len(), n)?;
    let (mu1, mu2) = bound_eigs_sym(m.graph, m.mass_matrix, region, opts)?;
    let minv_norm = inverse_norm(&mu1);
    let zeta_c = bound_coriolis(m.graph, m.coriolis, region, opts)?;
    let g_max = bound_matrix_norm(m.graph, m.gravity, n, 1, region, opts)?;
    let f_max = bound_matrix_norm(m.graph, m.friction, n, 1, region, opts)?;
    Ok(ModelBounds {
        region: region.clone(),
        theta,
        mu1,
        mu2,
        minv_norm,
        zeta_c,
        g_max,
        f_max,
    })
}

/// The model bounds of an arm from its derived dynamics, over `arm.region` (q box, speed bound)
/// and the θ set chosen in `opts`.
pub fn arm_bounds(
    dynamics: &Dynamics,
    arm: &Arm,
    opts: &ModelBoundsOptions,
) -> Result<ModelBounds, BoundsError> {
    let region = region_box(&arm.region, &arm.params, opts.theta);
    model_bounds(
        &ModelExprs::from(dynamics),
        &region,
        opts.theta,
        &opts.bounds,
    )
}

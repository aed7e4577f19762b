//! The model-error prologue shared by the theories whose controller evaluates a model θ̂ ≠ θ
//! (approximate computed torque, the small-gain and Lyapunov designs built on it): the set Θ of
//! admissible plants, the certified model-error bounds over the region and Θ
//! ([`armgen_certify::bounds::model_error`]), the terms d0, d1, d2 of
//! ‖η‖ ≤ β‖Kx‖ + d0 + d1‖x‖ + d2‖x‖² built from them, and the report rows and conditions every
//! such theory shows for them.

use crate::checks::{Condition, Relation};
use crate::common;
use crate::scenario::Scenario;
use crate::trajectory::Trajectory;
use crate::{Checks, Context};
use armgen_certify::bounds::{
    model_error_bounds, region_box, Bound, Interval, ModelErrorBounds, ModelExprs, Options,
    ThetaRange,
};
use armgen_gen::model::Arm;

/// The set Θ of admissible plants: θ̂ᵢ ± ε|θ̂ᵢ| within the description's range.
pub fn theta_box(arm: &Arm, theta_hat: &[f64], eps: f64) -> Vec<Interval> {
    arm.params
        .iter()
        .zip(theta_hat)
        .map(|(p, &t)| {
            let r = eps * t.abs();
            Interval::new((t - r).max(p.min.min(t)), (t + r).min(p.max.max(t)))
        })
        .collect()
}

/// Per-joint sup norms of the desired trajectory as vector 2-norms: (V_M, Q_M).
fn trajectory_norms(traj: &Trajectory) -> (f64, f64) {
    let (_, v, a) = traj.sup_norms();
    let norm = |x: &[f64]| x.iter().map(|y| y * y).sum::<f64>().sqrt();
    (norm(&v), norm(&a))
}

/// The model-error terms of the theorem (upper ends of the certified bounds).
#[derive(Clone, Copy, Debug)]
pub struct Terms {
    /// β̂.
    pub bh: f64,
    /// β.
    pub beta: f64,
    /// d0, d1, d2.
    pub d: [f64; 3],
    /// V_M, rad/s.
    pub vm: f64,
    /// Q_M, rad/s².
    pub qm: f64,
    /// ν_G.
    pub nu_g: f64,
    /// ν_C.
    pub nu_c: f64,
    /// 1/μ1 over Θ.
    pub minv: f64,
}

/// The certified model-error bounds over the region and Θ(ε_θ) around the scenario's θ̂, and the
/// terms d0, d1, d2 built from them.
pub fn error_terms(
    ctx: &Context<'_>,
    sc: &Scenario,
    eps: f64,
) -> Result<(ModelErrorBounds, Terms), String> {
    let mb = ctx.model_error_bounds(&sc.theta_hat, eps, || {
        let mut region = region_box(&ctx.arm.region, &ctx.arm.params, ThetaRange::Nominal);
        region.theta = theta_box(ctx.arm, &sc.theta_hat, eps);
        model_error_bounds(
            &ModelExprs::from(ctx.dynamics),
            &region,
            &sc.theta_hat,
            &Options::default(),
        )
        .map_err(|e| e.to_string())
    })?;
    let bh = mb.beta_hat.certified[1];
    let beta = mb.beta.certified[1];
    let (vm, qm) = trajectory_norms(&sc.trajectory);
    let nu_g = mb.nu_g.certified[1];
    let nu_c = mb.nu_c.certified[1];
    let minv = if mb.mu1.certified[0] > 0.0 {
        1.0 / mb.mu1.certified[0]
    } else {
        f64::INFINITY
    };
    let df = if mb.df_max.certified[1] == 0.0 {
        0.0
    } else {
        mb.df_max.certified[1] * minv
    };
    let up = 1.0 + 1e-12;
    let d = [
        (beta * qm + (nu_g + nu_c * vm * vm) / (1.0 - bh) + df) * up,
        (2.0 * nu_c * vm / (1.0 - bh)) * up,
        (nu_c / (1.0 - bh)) * up,
    ];
    Ok((
        mb,
        Terms {
            bh,
            beta,
            d,
            vm,
            qm,
            nu_g,
            nu_c,
            minv,
        },
    ))
}

/// Pushes the two conditions every nominal-model theory starts from: μ1 > 0 (M(q) uniformly
/// positive definite over Θ) and β̂ = sup ‖M̂⁻¹ΔM‖ < 1, the latter labelled with `why` (what
/// finiteness of β means for this theorem). Both are decided by `theta_error`: Θ is the box of
/// relative size ε_θ around θ̂, and a smaller ε_θ is the fix.
pub fn inertia_error_conditions(
    conditions: &mut Vec<Condition>,
    mb: &ModelErrorBounds,
    source: &str,
    why: &str,
) {
    conditions.push(
        common::enclosed(
            "μ1 > 0 over Θ (M(q) uniformly positive definite)",
            source,
            mb.mu1.certified,
            Relation::Gt,
            [0.0, 0.0],
        )
        .decided_by("theta_error"),
    );
    conditions.push(
        common::enclosed(
            &format!("β̂ = sup ‖M̂⁻¹ΔM‖ < 1 ({why})"),
            source,
            mb.beta_hat.certified,
            Relation::Lt,
            [1.0, 1.0],
        )
        .decided_by("theta_error"),
    );
}

/// The condition reported when the model-error bounds could not be computed: `name` with an
/// uncomputed (NaN) left side, decided by `gain`, its note saying `what` failed and why.
pub fn unavailable(name: &str, source: &str, gain: &str, what: &str, err: &str) -> Condition {
    let mut c = common::exact(name, source, f64::NAN, Relation::Lt, 1.0).decided_by(gain);
    c.note = Some(format!("{what} could not be computed: {err}"));
    c
}

/// The standard condition when the model-error bounds fail: "β̂ < 1", decided by `theta_error`.
pub fn bounds_unavailable(source: &str, err: &str) -> Condition {
    unavailable(
        "β̂ < 1",
        source,
        "theta_error",
        "the model-error bounds",
        err,
    )
}

/// The report rows of the model-error bounds, `(key, bound, description with unit)`.
pub fn bound_rows(mb: &ModelErrorBounds) -> [(&'static str, &Bound, &'static str); 6] {
    [
        (
            "beta_hat",
            &mb.beta_hat,
            "sup ‖M̂⁻¹ΔM‖₂ over the region and Θ, 1",
        ),
        ("beta", &mb.beta, "sup ‖M⁻¹ΔM‖₂ ≤ β̂/(1 − β̂), 1"),
        (
            "mu1_theta",
            &mb.mu1,
            "inf λ_min(M) over the region and Θ, kg·m²",
        ),
        (
            "nu_g",
            &mb.nu_g,
            "sup ‖M̂⁻¹ΔG‖₂ over the region and Θ, rad/s²",
        ),
        ("nu_c", &mb.nu_c, "ν_C with ‖M̂⁻¹ΔC(q,q̇)q̇‖ ≤ ν_C‖q̇‖², 1/rad"),
        (
            "df_max",
            &mb.df_max,
            "sup ‖ΔF‖₂ over the speed box and Θ, N·m",
        ),
    ]
}

/// Adds the rows of [`bound_rows`] to a report's bounds.
pub fn insert_bounds(out: &mut Checks, mb: &ModelErrorBounds) {
    for (k, b, d) in bound_rows(mb) {
        out.bounds.insert(k.into(), common::bound_entry(b, d));
    }
}

/// The prologue of a model-error theory's report: the bound rows and the conditions μ1 > 0 and
/// β̂ < 1 over Θ (`why` says what β̂ < 1 gives this theorem). Returns whether β̂ < 1 holds at the
/// certified upper end (the theories that need it stop otherwise).
pub fn report(out: &mut Checks, mb: &ModelErrorBounds, source: &str, why: &str) -> bool {
    insert_bounds(out, mb);
    inertia_error_conditions(&mut out.conditions, mb, source, why);
    mb.beta_hat.certified[1] < 1.0
}

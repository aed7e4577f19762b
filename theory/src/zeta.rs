//! The certified constants ζ1..ζ4 of the desired-compensation bound (7.2.41) of Lewis et al.
//! (2004) §7.2, with the model bounds they are built from: shared by DCAL and its robust
//! variant RCL, whose χ obeys the same bound.
use crate::checks::BoundEntry;
use crate::common::{self, num};
use crate::trajectory::Trajectory;
use crate::Context;
use armgen_certify::bounds::{
    bound_matrix_norm, region_box, Bound, Interval, Options, ThetaRange, VarBox,
};
use armgen_gen::model::Arm;
use armgen_gen::sym::{Node, Var};
use std::collections::BTreeMap;

/// The certified constants of the bound (7.2.41), as enclosures of the defining sups.
#[derive(Clone, Debug)]
pub struct ZetaBounds {
    /// ζ1..ζ4.
    pub zeta: [Interval; 4],
    /// μ1 (inf λ_min M over the region, every θ in its range).
    pub mu1: Interval,
    /// μ2 (sup λ_max M).
    pub mu2: Interval,
    /// ζ_c (‖C(q,x)y‖ ≤ ζ_c‖x‖‖y‖).
    pub zeta_c: Interval,
    /// L_τ = sup ‖∂τ/∂q(q, q̇_d, q̈_d)‖₂ over the region × desired box.
    pub l_tau: Interval,
    /// L_F = sup ‖∂F/∂q̇‖₂ (0 without friction).
    pub l_f: Interval,
    /// v̄_d ≥ sup ‖q̇_d‖.
    pub vd: f64,
    /// Report entries of every bound used.
    pub entries: BTreeMap<String, BoundEntry>,
}

fn iv(b: &Bound) -> Interval {
    Interval::new(b.certified[0], b.certified[1])
}

/// The desired-trajectory box (sup |q̇_d,i|, sup |q̈_d,i|): the arm's stated bounds, widened to
/// cover `traj` if it exceeds them.
pub fn desired_box(arm: &Arm, traj: &Trajectory) -> (Vec<f64>, Vec<f64>) {
    let (_, vd, ad) = traj.sup_norms();
    let tb = &arm.region.trajectory;
    let wid = |stated: &Option<Vec<f64>>, actual: Vec<f64>| -> Vec<f64> {
        actual
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let s = stated
                    .as_ref()
                    .and_then(|v| v.get(i))
                    .copied()
                    .unwrap_or(0.0);
                s.max(*a)
            })
            .collect()
    };
    (wid(&tb.qd, vd), wid(&tb.qdd, ad))
}

/// Certifies ζ1..ζ4 of (7.2.41) for the arm over its region, every θ in its range, and the
/// desired-trajectory box of `traj`:
///
/// χ = [τ(q, q̇_d, q̈_d) − τ(q_d, q̇_d, q̈_d)] + M(q)ė + C(q, ė... ) (see the docs), giving
/// ζ1 = L_τ + L_F + μ2 + 2ζ_c v̄_d, ζ2 = ζ_c, ζ3 = μ2 + ζ_c v̄_d + L_F, ζ4 = ζ_c.
pub fn zeta_bounds(ctx: &Context<'_>, traj: &Trajectory) -> Result<ZetaBounds, String> {
    let d = ctx.dynamics;
    let n = d.n;
    let mb = ctx
        .bounds(ThetaRange::Uncertain)
        .map_err(|e| e.to_string())?;
    let mut entries = BTreeMap::new();
    entries.insert(
        "mu1".into(),
        common::bound_entry(
            &mb.mu1,
            "inf λ_min(M(q)) over the region, every θ in its range, kg·m²",
        ),
    );
    entries.insert(
        "mu2".into(),
        common::bound_entry(
            &mb.mu2,
            "sup λ_max(M(q)) over the region, every θ in its range, kg·m²",
        ),
    );
    entries.insert(
        "zeta_c".into(),
        common::bound_entry(
            &mb.zeta_c,
            "ζ_c: ‖C(q, x)y‖ ≤ ζ_c‖x‖‖y‖, every θ in its range",
        ),
    );
    let (vbox, abox) = desired_box(ctx.arm, traj);
    let mut g = d.graph.clone();
    // Coulomb friction (sign of a velocity) is not Lipschitz: no bound of the form (7.2.41).
    let has_sign = g
        .reachable(&d.friction)
        .into_iter()
        .any(|e| matches!(g.node(e), Node::Sign(_)));
    if has_sign {
        return Err(
            "the friction model has a Coulomb term F_c sign(q̇), which is not Lipschitz in q̇: no bound of the \
             form (7.2.41) exists"
                .into(),
        );
    }
    let opts = Options::default();
    let mut region: VarBox = region_box(&ctx.arm.region, &ctx.arm.params, ThetaRange::Uncertain);
    region.qd = vbox.iter().map(|&v| Interval::symmetric(v)).collect();
    region.qdd = abox.iter().map(|&a| Interval::symmetric(a)).collect();
    // L_τ: the Jacobian ∂τ/∂q (row-major n×n) of the inverse dynamics at (q, q̇_d, q̈_d).
    let mut jac = vec![g.zero(); n * n];
    for j in 0..n {
        let col = g.diff_all(&d.inverse_dynamics, Var::Q(j as u16));
        for i in 0..n {
            jac[i * n + j] = col[i];
        }
    }
    let l_tau_b = bound_matrix_norm(&g, &jac, n, n, &region, &opts).map_err(|e| e.to_string())?;
    entries.insert(
        "l_tau".into(),
        common::bound_entry(
            &l_tau_b,
            "L_τ = sup ‖∂τ/∂q(q, q̇_d, q̈_d)‖₂: q over the region, |q̇_d,i|, |q̈_d,i| within the desired box, every θ in \
             its range (Lipschitz constant of the desired inverse dynamics in q), N·m/rad",
        ),
    );
    // L_F: the friction Jacobian ∂F/∂q̇ (viscous friction: constant).
    let fric_zero = d.friction.iter().all(|&e| g.is_const(e, 0.0));
    let l_f = if fric_zero {
        Interval::point(0.0)
    } else {
        let mut fj = vec![g.zero(); n * n];
        for j in 0..n {
            let col = g.diff_all(&d.friction, Var::Qd(j as u16));
            for i in 0..n {
                fj[i * n + j] = col[i];
            }
        }
        let mut fr = region_box(&ctx.arm.region, &ctx.arm.params, ThetaRange::Uncertain);
        fr.qd = ctx
            .arm
            .region
            .qd
            .iter()
            .map(|&v| Interval::symmetric(v.abs().max(1.0)))
            .collect();
        let b = bound_matrix_norm(&g, &fj, n, n, &fr, &opts).map_err(|e| e.to_string())?;
        entries.insert(
            "l_f".into(),
            common::bound_entry(&b, "L_F = sup ‖∂F/∂q̇‖₂ (viscous friction), N·m·s/rad"),
        );
        iv(&b)
    };
    let vd = Interval::sum(vbox.iter().map(|&v| Interval::point(v).sqr()))
        .sqrt()
        .hi();
    let (mu1, mu2, zc, lt) = (iv(&mb.mu1), iv(&mb.mu2), iv(&mb.zeta_c), iv(&l_tau_b));
    let vdi = Interval::point(vd);
    let two = Interval::point(2.0);
    let zeta = [
        lt + l_f + mu2 + two * zc * vdi,
        zc,
        mu2 + zc * vdi + l_f,
        zc,
    ];
    let descr = [
        "ζ1 = L_τ + L_F + μ2 + 2ζ_c v̄_d",
        "ζ2 = ζ_c",
        "ζ3 = μ2 + ζ_c v̄_d + L_F",
        "ζ4 = ζ_c",
    ];
    for (k, z) in zeta.iter().enumerate() {
        entries.insert(
            format!("zeta{}", k + 1),
            BoundEntry {
                certified: Some([z.lo(), z.hi()]),
                sampled: None,
                method: format!(
                    "{}, interval arithmetic on the certified enclosures of its terms (v̄_d = {} ≥ sup ‖q̇_d‖)",
                    descr[k],
                    num(vd)
                ),
                description: Some(format!(
                    "ζ{} of (7.2.41): ‖χ‖ ≤ ζ1‖e‖ + ζ2‖e‖² + ζ3‖r‖ + ζ4‖r‖‖e‖",
                    k + 1
                )),
            },
        );
    }
    Ok(ZetaBounds {
        zeta,
        mu1,
        mu2,
        zeta_c: zc,
        l_tau: lt,
        l_f,
        vd,
        entries,
    })
}

//! RCL, the repetitive control law (Sadegh, Horowitz, Kao & Tomizuka 1990; Lewis et al. §7.2,
//! Table 7.2.2), in the saturated-learning form of Lewis et al. (2004) Table 7.2.2:
//! τ = û + K_v r + K_p e + k_a‖e‖²r, û(t) = sat_β(û(t − T)) + k_L r(t).
//!
//! The learned signal replaces u_d = τ(q_d, q̇_d, q̈_d) (periodic); the saturation level must
//! exceed the certified sup |u_d,i| (bounded with `bound_expr` over the desired box and every θ).
//! χ obeys the bound (7.2.41) of DCAL, certified by [`crate::zeta::zeta_bounds`]. The gain
//! conditions are derived by armgen: the book keeps k_a and k_p as DCAL's (7.2.22), (7.2.25) and
//! sets k_v with k_L by (7.2.48), whose exact forms were not found. The constants hold on the
//! region's q box only, so the report shows that q stays in it ([`common::containment`]).

use super::common::{self, num};
use super::zeta::{self, desired_box, zeta_bounds};
use super::{needs, Checks, Conclusion, Context, Theory};
use crate::checks::{BoundEntry, Claim, Condition, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::{bound_expr, region_box, Interval, Options, Sense, ThetaRange};
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The RCL theory.
pub struct Rcl;

const SOURCE: &str =
    "derived by armgen after Sadegh, Horowitz, Kao & Tomizuka (1990); Lewis et al. (2004) §7.2";
/// Samples of the learning memory per period (the simulation steps at T / MEMORY_SLOTS).
pub const MEMORY_SLOTS: usize = 10_000;
/// Name of the K_p condition.
pub const KP_CONDITION: &str =
    "K_p condition (k_a and k_p, after (7.2.22), (7.2.25)): λ_min(K_p) > ζ1/2 + ζ2²/(4k_a)";
/// Name of the K_v condition.
pub const KV_CONDITION: &str =
    "K_v condition (after (7.2.48)): λ_min(K_v) + k_L/2 > ζ1/2 + ζ3 + ζ4·√(2V(0)/λ_min(K_p))";
/// Prefix of the saturation conditions (one per joint).
pub const SAT_CONDITION: &str = "saturation level above the certified sup |u_d|";
/// Initial position error of the simulation, rad, every joint.
pub const E0: f64 = 0.05;
/// The literature's saturation levels β (the two-link arm's), N·m.
const BETA_LITERATURE: [f64; 2] = [400.0, 200.0];

/// `x` rounded up to two significant digits (a gain that is printed and re-read).
fn round_up_2(x: f64) -> f64 {
    if x <= 0.0 {
        return 1e-3;
    }
    let p = 10f64.powi(1 - x.log10().floor() as i32);
    (x * p).ceil() / p
}

/// Certified enclosures of sup |u_d,i|, u_d = τ(q_d, q̇_d, q̈_d), over the desired box and every θ.
pub fn ud_bounds(
    ctx: &Context<'_>,
    traj: &Trajectory,
) -> Result<(Vec<Interval>, Vec<BoundEntry>), String> {
    let d = ctx.dynamics;
    let n = d.n;
    let (vbox, abox) = desired_box(ctx.arm, traj);
    let (qsup, _, _) = traj.sup_norms();
    let mut region = region_box(&ctx.arm.region, &ctx.arm.params, ThetaRange::Uncertain);
    let tq = &ctx.arm.region.trajectory.q;
    region.q = (0..n)
        .map(|i| {
            let [mut lo, mut hi] = tq
                .as_ref()
                .and_then(|b| b.get(i))
                .copied()
                .unwrap_or(ctx.arm.region.q[i]);
            // Widen to cover the simulated trajectory (|q_d,i| ≤ |offset| + amplitude).
            lo = lo.min(-qsup[i]);
            hi = hi.max(qsup[i]);
            Interval::new(lo, hi)
        })
        .collect();
    region.qd = vbox.iter().map(|&v| Interval::symmetric(v)).collect();
    region.qdd = abox.iter().map(|&a| Interval::symmetric(a)).collect();
    let opts = Options::default();
    let mut out = Vec::new();
    let mut entries = Vec::new();
    for i in 0..n {
        let e = d.inverse_dynamics[i];
        let hi = bound_expr(&d.graph, e, &region, Sense::Max, &opts).map_err(|e| e.to_string())?;
        let lo = bound_expr(&d.graph, e, &region, Sense::Min, &opts).map_err(|e| e.to_string())?;
        // sup |u| = max(sup u, −inf u): enclosure from the two enclosures.
        let s = Interval::new(
            hi.certified[0].max(-lo.certified[1]),
            hi.certified[1].max(-lo.certified[0]),
        );
        entries.push(BoundEntry {
            certified: Some([s.lo(), s.hi()]),
            sampled: Some([0.0, hi.sampled[1].max(-lo.sampled[0])]),
            method: format!(
                "max(sup u_d,{i}, −inf u_d,{i}), each by {} ({} + {} boxes)",
                hi.method, hi.boxes_explored, lo.boxes_explored
            ),
            description: Some(format!(
                "sup |u_d,{i}|, u_d = τ(q_d, q̇_d, q̈_d) over the desired box (q_d, q̇_d, q̈_d) and every θ in its range, N·m"
            )),
        });
        out.push(s);
    }
    Ok((out, entries))
}

/// The numbers of the RCL theorem.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// ζ constants.
    pub zeta: zeta::ZetaBounds,
    /// sup |u_d,i| enclosures.
    pub ud: Vec<Interval>,
    /// V(0) upper bound.
    pub v0: f64,
    /// sup ‖e‖ ≤ √(2V(0)/λ_min K_p) (upper end).
    pub e_sup: f64,
    /// α: V̇ ≤ −α‖e‖² − β‖r‖².
    pub alpha: f64,
    /// β.
    pub beta: f64,
    /// Conditions (saturation per joint, K_p, K_v).
    pub conditions: Vec<Condition>,
}

/// Evaluates the RCL theorem for these gains and the scenario's initial state.
pub fn analyse(ctx: &Context<'_>, gains: &Gains, sc: &Scenario) -> Result<Analysis, String> {
    let n = ctx.n();
    let z = zeta_bounds(ctx, &sc.trajectory)?;
    let (ud, entries) = ud_bounds(ctx, &sc.trajectory)?;
    let mut z = z;
    for (i, e) in entries.into_iter().enumerate() {
        z.entries.insert(format!("ud_sup_{i}"), e);
    }
    let kp = gains.diagonal("kp");
    let kv = gains.diagonal("kv");
    let beta_g = gains.diagonal("beta");
    let ka = gains.scalar("ka");
    let kl = gains.scalar("kl");
    let period = gains.scalar("period");
    let kp_min = kp.iter().copied().fold(f64::INFINITY, f64::min);
    let kp_max = kp.iter().copied().fold(0.0, f64::max);
    let kv_min = kv.iter().copied().fold(f64::INFINITY, f64::min);
    let mut conditions = Vec::new();
    for i in 0..n {
        conditions.push(
            common::enclosed(
                &format!("{SAT_CONDITION}: β_{i} > sup |u_d,{i}|"),
                SOURCE,
                [beta_g[i], beta_g[i]],
                Relation::Gt,
                [ud[i].lo(), ud[i].hi()],
            )
            .decided_by("beta"),
        );
    }
    let p = |x: f64| Interval::point(x);
    let half = p(0.5);
    // V(0) = ½r(0)ᵀMr(0) + ½e(0)ᵀK_p e(0) + 1/(2k_L)∫_{−T}^0 ‖u_d‖² (û = 0 before t = 0).
    let mut er = (p(0.0), p(0.0));
    for i in 0..n {
        let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
        let e = p(qd) - p(sc.q0[i]);
        let r = (p(qdd) - p(sc.qd0[i])) + e;
        er.0 += e.sqr();
        er.1 += r.sqr();
    }
    let ud2 = Interval::sum(ud.iter().map(|u| Interval::new(0.0, u.hi()).sqr()));
    let v0 =
        (half * z.mu2 * er.1 + half * p(kp_max) * er.0 + p(period) * ud2 / (p(2.0) * p(kl))).hi();
    let e_sup = (p(2.0) * p(v0) / p(kp_min)).sqrt().hi();
    let [z1, z2, z3, z4] = z.zeta;
    let rhs_kp = half * z1 + z2.sqr() / (p(4.0) * p(ka));
    let rhs_kv = half * z1 + z3 + z4 * p(e_sup);
    let lhs_kv = p(kv_min) + half * p(kl);
    conditions.push(
        common::enclosed(
            KP_CONDITION,
            SOURCE,
            [kp_min, kp_min],
            Relation::Gt,
            [rhs_kp.lo(), rhs_kp.hi()],
        )
        .decided_by("kp"),
    );
    conditions.push(
        common::enclosed(
            KV_CONDITION,
            SOURCE,
            [lhs_kv.lo(), lhs_kv.hi()],
            Relation::Gt,
            [rhs_kv.lo(), rhs_kv.hi()],
        )
        .decided_by("kv"),
    );
    Ok(Analysis {
        alpha: (p(kp_min) - rhs_kp).lo(),
        beta: (lhs_kv - rhs_kv).lo(),
        zeta: z,
        ud,
        v0,
        e_sup,
        conditions,
    })
}

impl Theory for Rcl {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("rcl").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "RCL: asymptotic tracking of a periodic trajectory by saturated repetitive learning".into(),
            statement: "For q_d of period T, u_d(t) = τ(q_d, q̇_d, q̈_d) is T-periodic with |u_d,i| ≤ ū_i (certified). \
                        With τ = û + K_v r + K_p e + k_a‖e‖²r, û(t) = sat_β(û(t − T)) + k_L r(t), û = 0 on [−T, 0), \
                        β_i > ū_i and ũ = u_d − û, the functional V = ½rᵀMr + ½eᵀK_pe + 1/(2k_L)∫_{t−T}^t ‖ũ‖² \
                        gives V̇ ≤ −eᵀK_pe − (λ_min K_v + k_L/2)‖r‖² − k_a‖e‖²‖r‖² + rᵀχ (the saturation \
                        property (a_i − sat(b_i))² ≤ (a_i − b_i)² for |a_i| ≤ β_i), and with the certified \
                        (7.2.41) V̇ ≤ −α‖e‖² − β‖r‖², α = λ_min K_p − ζ1/2 − ζ2²/(4k_a), β = λ_min K_v + k_L/2 − \
                        ζ1/2 − ζ3 − ζ4 sup‖e‖, sup‖e‖ ≤ √(2V(0)/λ_min K_p). If α, β > 0: e, r → 0."
                .into(),
            source: "Sadegh, Horowitz, Kao & Tomizuka (1990), ASME J. Dyn. Sys. Meas. Control 112; Lewis, Dawson, \
                     Abdallah (2004), §7.2, Table 7.2.2; conditions derived by armgen (the book keeps k_a, k_p by \
                     (7.2.22), (7.2.25) and sets k_v with k_L by (7.2.48); their exact forms were not found)"
                .into(),
            derivation_link: "../../../docs/controllers/rcl.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant is the arm's rigid model with θ unknown but constant in its range; no disturbance.".into(),
            "q_d is T-periodic (T the gain `period`) with q_d, q̇_d, q̈_d in the desired box; q, q̇ measured.".into(),
            "q(t) stays in the region's q box (automatic for full-turn revolute joints, shown by the \
             containment condition for the others); friction, if any, viscous."
                .into(),
            "The learning memory samples one period at dt = T/S (S slots); the analysis is in continuous time.".into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(300.0)),
            ("kp", GainValue::Scalar(200.0)),
            ("ka", GainValue::Scalar(10.0)),
            ("kl", GainValue::Scalar(200.0)),
            ("beta", GainValue::Vector(BETA_LITERATURE.to_vec())),
            ("period", GainValue::Scalar(2.0)),
        ])
    }

    /// The literature's gains; β is the literature's where it has one entry per joint above the
    /// arm's certified sup |u_d,i|, else 1.25 × that bound, rounded up to two digits (so that
    /// `armgen report` runs on any arm without `--gains`).
    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        let mut g = self.default_gains(ctx.arm);
        let sc = self.scenario(ctx.arm);
        if let Ok((ud, _)) = ud_bounds(ctx, &sc.trajectory) {
            let fits = ud.len() == BETA_LITERATURE.len()
                && ud.iter().zip(BETA_LITERATURE).all(|(u, b)| b > u.hi());
            if !fits {
                let beta = ud.iter().map(|u| round_up_2(1.25 * u.hi())).collect();
                g.insert("beta".into(), (GainValue::Vector(beta), None));
            }
        }
        g
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let period = traj.period().unwrap_or(2.0);
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0] - E0).collect();
        let qd0 = (0..n).map(|i| traj.joint(i, 0.0)[1]).collect();
        let theta = arm.theta_nominal();
        Scenario {
            duration: 15.0 * period,
            dt: arm.period(),
            sampling: arm.sampling,
            q0,
            qd0,
            theta_plant: theta.clone(),
            theta_hat: theta,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(15.0 * period, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` at the nominal θ (the controller uses no model: it \
                 learns u_d). Desired trajectory {}; q(0) = q_d(0) − {} rad per joint, q̇(0) = q̇_d(0); 15 \
                 periods. Command held over each control period.",
                arm.name,
                traj.describe(),
                num(E0),
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
            needs("saturation", SAT_CONDITION),
            needs("kp", "K_p condition"),
            needs("kv", "K_v condition"),
        ];
        if common::position_room(arm, &self.scenario(arm).trajectory).is_some() {
            c.push(needs("containment", common::CONTAINMENT));
        }
        c
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let (mu, _) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 1", &mut out.bounds);
        out.conditions.push(mu);
        let sc = self.scenario(ctx.arm);
        let period = gains.scalar("period");
        let tp = sc.trajectory.period().unwrap_or(f64::NAN);
        // An input: the scenario takes T from the trajectory, so with the example gains this
        // row cannot fail; a user's `period` that differs makes the report INCONCLUSIVE.
        let mut pc = common::exact(
            "T equals the period of the desired trajectory",
            "assumption 2",
            period,
            Relation::Le,
            tp,
        )
        .decided_by("period")
        .input();
        if tp.is_nan() {
            pc.note =
                Some("the desired trajectory is not periodic: no period to compare T with".into());
        } else if (period - tp).abs() > 1e-12 * tp.abs() {
            pc.verdict = armgen_certify::verdict::Verdict::Fail;
            pc.note = Some(format!(
                "T = {} s but the trajectory's period is {} s",
                num(period),
                num(tp)
            ));
        }
        out.conditions.push(pc);
        match analyse(ctx, gains, &sc) {
            Ok(a) => {
                out.bounds.extend(a.zeta.entries.clone());
                out.conditions.extend(a.conditions.iter().cloned());
                let contained = common::containment(
                    ctx.arm,
                    &sc.trajectory,
                    SOURCE,
                    "√(2V(0)/λ_min K_p)",
                    a.e_sup,
                )
                .map(|c| c.decided_by("kp"));
                out.claims.push(Claim::sup(
                    "sup ‖e‖ ≤ √(2V(0)/λ_min K_p) (V̇ ≤ 0 while q is in the box)",
                    Signal::E,
                    a.e_sup,
                ));
                let contained_text = match &contained {
                    Some(c) => format!(
                        "\n\n**Staying in the region.** The constants hold on the region's q box; sup‖e‖ ≤ {} \
                         against a room of {} between the desired trajectory and the box's edge ({}).",
                        num(a.e_sup),
                        num(c.rhs),
                        c.verdict
                    ),
                    None => "\n\n**Staying in the region.** Every joint is revolute with a full-turn box: the \
                             model is 2π-periodic and the constants hold for every q."
                        .into(),
                };
                out.conditions.extend(contained);
                let z = &a.zeta.zeta;
                out.certificates = format!(
                    "**Bound (7.2.41), certified** (as for DCAL): ζ1 ≤ {}, ζ2 ≤ {}, ζ3 ≤ {}, ζ4 ≤ {}.\n\n\
                     **Learned signal.** sup |u_d,i| ≤ {} N·m (certified); the saturation levels β = {:?} \
                     exceed them.\n\n**Initial functional.** V(0) ≤ {} (û = 0 over [−T, 0), so its integral \
                     term is ≤ T‖ū‖²/(2k_L)), hence sup‖e‖ ≤ {}.\n\n**Conclusion.** V̇ ≤ −α‖e‖² − β‖r‖² \
                     with α ≥ {} and β ≥ {}: e, r → 0; û stays bounded by β + k_L‖r‖.",
                    num(z[0].hi()),
                    num(z[1].hi()),
                    num(z[2].hi()),
                    num(z[3].hi()),
                    a.ud.iter().map(|u| num(u.hi())).collect::<Vec<_>>().join(", "),
                    gains.diagonal("beta"),
                    num(a.v0),
                    num(a.e_sup),
                    num(a.alpha),
                    num(a.beta)
                ) + &contained_text;
            }
            Err(why) => {
                for (name, gain) in [(KP_CONDITION, "kp"), (KV_CONDITION, "kv")] {
                    let mut c =
                        common::exact(name, SOURCE, f64::NAN, Relation::Gt, 0.0).decided_by(gain);
                    c.note = Some(format!("the bounds could not be certified: {why}"));
                    out.conditions.push(c);
                }
                out.certificates = format!("The bounds could not be certified: {why}");
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_up_keeps_two_digits_and_never_rounds_down() {
        assert_eq!(round_up_2(677.875), 680.0);
        assert_eq!(round_up_2(0.008_612), 0.0087);
        assert_eq!(round_up_2(40.0), 40.0);
        for x in [1.2345e-4, 0.051, 7.77, 123.4, 9.99e5] {
            let r = round_up_2(x);
            assert!(r >= x && r <= x * 1.1, "{x} → {r}");
        }
    }

    #[test]
    fn beta_has_one_entry_per_joint_above_the_certified_sup() {
        let arm = armgen_gen::describe::parse_toml(
            "t.toml",
            include_str!("../../generated/src/rled_one_link/arm.toml"),
        )
        .unwrap();
        let d = armgen_gen::dynamics::derive(&arm);
        let ctx = Context::new(&arm, &d);
        let g = Rcl.default_gains_for(&ctx);
        let (ud, _) = ud_bounds(&ctx, &Rcl.scenario(&arm).trajectory).unwrap();
        match &g["beta"].0 {
            GainValue::Vector(b) => {
                assert_eq!(b.len(), 1);
                assert!(
                    b[0] > ud[0].hi() && b[0] <= 1.25 * 1.1 * ud[0].hi(),
                    "{b:?} vs {ud:?}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
}

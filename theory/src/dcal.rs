//! DCAL, the desired compensation adaptation law (Sadegh & Horowitz 1990; Lewis et al. §7.2,
//! Table 7.2.1), in the Dawson-style form of Lewis et al. (2004) Table 7.2.1:
//! τ = Y_d θ̂ + K_v r + K_p e + k_a‖e‖²r, θ̂̇ = Γ Y_dᵀ r, r = ė + e, Y_d = Y(q_d, q̇_d, q̈_d).
//!
//! The bound ‖χ‖ ≤ ζ1‖e‖ + ζ2‖e‖² + ζ3‖r‖ + ζ4‖r‖‖e‖ on the difference χ between the actual and
//! the desired dynamics (the book's (7.2.41)) is *certified* here for the arm: each ζ_i is a sum
//! of certified model bounds (μ2, ζ_c, a Lipschitz constant of the inverse dynamics in q over the
//! desired-trajectory box, one of the friction in q̇), see [`zeta_bounds`] and
//! `docs/controllers/dcal.md`. The gain conditions are derived by armgen after Sadegh & Horowitz
//! (the book sets k_a by (7.2.22) and k_p by (7.2.25); their exact forms were not found).
//!
//! The ζ constants, μ1 and μ2 are certified over the region's q box only, so the report also
//! shows that q stays in the box ([`common::containment`], from sup‖e‖ ≤ √(2V(0)/λ_min K_p)).

use super::common::{self, num};
use super::zeta::{zeta_bounds, ZetaBounds};
use super::{needs, Checks, Conclusion, Context, Theory};
use crate::checks::{BoundEntry, Claim, Condition, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::{Interval, ThetaRange};
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The DCAL theory.
pub struct Dcal;

const SOURCE: &str = "derived by armgen after Sadegh & Horowitz (1990); Lewis et al. (2004) §7.2";
/// Name of the K_p condition (the FAIL a too-small K_p gives names it).
/// (The book adjusts k_a by (7.2.22) and k_p by (7.2.25); armgen's condition couples the two.)
pub const KP_CONDITION: &str =
    "K_p condition (k_a and k_p, after (7.2.22), (7.2.25)): λ_min(K_p) > ζ1/2 + ζ2²/(4k_a)";
/// Name of the K_v condition (derived by armgen; the seed text gives no k_v equation for DCAL).
pub const KV_CONDITION: &str =
    "K_v condition (derived by armgen): λ_min(K_v) > ζ1/2 + ζ3 + ζ4·√(λ2/λ1)·‖y(0)‖";

/// Relative factor by which θ̂(0) is off the plant's θ in the report's simulation.
pub const ESTIMATE_ERROR: f64 = -0.3;
/// Initial position error of the simulation, rad, every joint (q(0) = q_d(0) − E0).
pub const E0: f64 = 0.05;

/// The numbers of the DCAL theorem for given gains and initial condition.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The ζ constants.
    pub zeta: ZetaBounds,
    /// λ1 = ½ min{μ1, λ_min K_p, λ_min Γ⁻¹} (enclosure).
    pub lambda1: Interval,
    /// λ2 = ½ max{μ2, λ_max K_p, λ_max Γ⁻¹}.
    pub lambda2: Interval,
    /// ‖y(0)‖ (upper bound, with the worst θ̃(0) over the θ range).
    pub y0: f64,
    /// sup ‖θ − θ̂(0)‖ over the θ range.
    pub theta_err: f64,
    /// α: V̇ ≤ −α‖e‖² − β‖r‖² (certified lower end of the margin of the K_p condition).
    pub alpha: f64,
    /// β (certified lower end of the margin of the K_v condition).
    pub beta: f64,
    /// Radius R: every y(0) with ‖y(0)‖ < R is covered (certified lower end).
    pub radius: f64,
    /// V(0) ≤ ½μ2‖r(0)‖² + ½λ_max(K_p)‖e(0)‖² + ½λ_max(Γ⁻¹)‖θ̃(0)‖² (upper end).
    pub v0: f64,
    /// sup_t ‖e(t)‖ ≤ √(2V(0)/λ_min K_p) while q stays in the box (upper end): V̇ ≤ 0 there and
    /// V ≥ ½eᵀK_p e.
    pub e_sup: f64,
    /// The conditions.
    pub conditions: Vec<Condition>,
}

fn imin(a: Interval, b: Interval) -> Interval {
    Interval::new(a.lo().min(b.lo()), a.hi().min(b.hi()))
}
fn imax(a: Interval, b: Interval) -> Interval {
    Interval::new(a.lo().max(b.lo()), a.hi().max(b.hi()))
}

/// sup over θ in its range of ‖θ − θ̂‖ (the farthest corner), rounded up.
pub fn theta_error_bound(arm: &Arm, theta_hat: &[f64]) -> f64 {
    Interval::sum(arm.params.iter().zip(theta_hat).map(|(p, &h)| {
        let w = (p.min - h).abs().max((p.max - h).abs());
        Interval::point(w).sqr()
    }))
    .sqrt()
    .hi()
}

/// ‖y(0)‖ for the scenario's initial state (e(0), r(0)) and the worst θ̃(0), rounded up.
pub fn initial_y(arm: &Arm, sc: &Scenario) -> (f64, f64) {
    let n = arm.dof();
    let mut s = Interval::point(0.0);
    for i in 0..n {
        let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
        let e = Interval::point(qd) - Interval::point(sc.q0[i]);
        let ed = Interval::point(qdd) - Interval::point(sc.qd0[i]);
        s += e.sqr() + (ed + e).sqr();
    }
    let th = theta_error_bound(arm, &sc.theta_hat);
    ((s + Interval::point(th).sqr()).sqrt().hi(), th)
}

/// Evaluates the DCAL theorem for these gains and initial condition.
pub fn analyse(ctx: &Context<'_>, gains: &Gains, sc: &Scenario) -> Result<Analysis, String> {
    let z = zeta_bounds(ctx, &sc.trajectory)?;
    let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().copied().fold(init, f);
    let kp = gains.diagonal("kp");
    let kv = gains.diagonal("kv");
    let gm = gains.diagonal("gamma");
    let ka = gains.scalar("ka");
    let (kp_min, kp_max) = (fold(&kp, f64::min, f64::INFINITY), fold(&kp, f64::max, 0.0));
    let kv_min = fold(&kv, f64::min, f64::INFINITY);
    let ginv_min = Interval::ONE / Interval::point(fold(&gm, f64::max, 0.0));
    let ginv_max = Interval::ONE / Interval::point(fold(&gm, f64::min, f64::INFINITY));
    let half = Interval::point(0.5);
    let lambda1 = half * imin(imin(z.mu1, Interval::point(kp_min)), ginv_min);
    let lambda2 = half * imax(imax(z.mu2, Interval::point(kp_max)), ginv_max);
    let (y0, theta_err) = initial_y(ctx.arm, sc);
    let [z1, z2, z3, z4] = z.zeta;
    let rhs_kp = half * z1 + z2.sqr() / (Interval::point(4.0) * Interval::point(ka));
    let ratio = if lambda1.lo() > 0.0 {
        (lambda2 / lambda1).sqrt()
    } else {
        Interval::new(0.0, f64::INFINITY)
    };
    let gain_kv = z4 * ratio;
    let base_kv = half * z1 + z3;
    let rhs_kv = base_kv + gain_kv * Interval::point(y0);
    let c_kp = common::enclosed(
        KP_CONDITION,
        SOURCE,
        [kp_min, kp_min],
        Relation::Gt,
        [rhs_kp.lo(), rhs_kp.hi()],
    )
    .decided_by("kp");
    let c_kv = common::enclosed(
        KV_CONDITION,
        SOURCE,
        [kv_min, kv_min],
        Relation::Gt,
        [rhs_kv.lo(), rhs_kv.hi()],
    )
    .decided_by("kv");
    // V(0) from the scenario's e(0), r(0) and the worst θ̃(0).
    let mut er = (Interval::point(0.0), Interval::point(0.0));
    for i in 0..ctx.n() {
        let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
        let e = Interval::point(qd) - Interval::point(sc.q0[i]);
        let r = (Interval::point(qdd) - Interval::point(sc.qd0[i])) + e;
        er.0 += e.sqr();
        er.1 += r.sqr();
    }
    let v0 = (half * z.mu2 * er.1
        + half * Interval::point(kp_max) * er.0
        + half * ginv_max * Interval::point(theta_err).sqr())
    .hi();
    let e_sup = (Interval::point(2.0) * Interval::point(v0) / Interval::point(kp_min))
        .sqrt()
        .hi();
    let alpha = (Interval::point(kp_min) - rhs_kp).lo();
    let beta = (Interval::point(kv_min) - rhs_kv).lo();
    let radius = ((Interval::point(kv_min) - base_kv) / gain_kv).lo();
    Ok(Analysis {
        zeta: z,
        lambda1,
        lambda2,
        y0,
        theta_err,
        alpha,
        beta,
        radius,
        v0,
        e_sup,
        conditions: vec![c_kp, c_kv],
    })
}

/// DCAL's gain conditions as `controller!` checks them: the sign conditions, μ1 > 0, the K_p condition
/// (after (7.2.22)) and the K_v condition (after (7.2.25)) for the report's scenario (its initial
/// condition enters the K_v condition through ‖y(0)‖), each with both sides and its margin.
pub fn dcal_conditions(ctx: &Context<'_>, gains: &Gains) -> Vec<Condition> {
    Dcal.check(ctx, gains).conditions
}

impl Theory for Dcal {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("dcal").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "DCAL: semi-global asymptotic tracking with the desired-trajectory regressor".into(),
            statement: "With e = q_d − q, r = ė + e, Y_d = Y(q_d, q̇_d, q̈_d), τ = Y_dθ̂ + K_v r + K_p e + \
                        k_a‖e‖²r and θ̂̇ = ΓY_dᵀr, the closed loop is M ṙ = −C r + Y_dθ̃ + χ − K_v r − K_p e − \
                        k_a‖e‖²r with ‖χ‖ ≤ ζ1‖e‖ + ζ2‖e‖² + ζ3‖r‖ + ζ4‖r‖‖e‖ (7.2.41; ζ_i certified for the \
                        arm). V = ½rᵀMr + ½eᵀK_pe + ½θ̃ᵀΓ⁻¹θ̃ gives V̇ ≤ −α‖e‖² − β‖r‖² with \
                        α = λ_min(K_p) − ζ1/2 − ζ2²/(4k_a) and β = λ_min(K_v) − ζ1/2 − ζ3 − ζ4 sup‖e‖; \
                        since λ1‖y‖² ≤ V ≤ λ2‖y‖² (y = [e; r; θ̃]), sup‖e‖ ≤ √(λ2/λ1)‖y(0)‖. If both \
                        conditions hold, e, r → 0 (Barbalat) and θ̂ stays bounded, for every y(0) with \
                        ‖y(0)‖ < R = (λ_min(K_v) − ζ1/2 − ζ3)/(ζ4√(λ2/λ1)). Y_d depends on the desired \
                        trajectory only and can be computed off-line."
                .into(),
            source: "Sadegh & Horowitz (1990), Int. J. Robotics Research 9(3); Lewis, Dawson, Abdallah (2004), \
                     §7.2, Table 7.2.1; conditions and ζ constants derived by armgen (the book adjusts k_a by (7.2.22) \
                     and k_p by (7.2.25); their exact forms were not found)"
                .into(),
            derivation_link: "../../../docs/controllers/dcal.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant is the arm's rigid model with θ unknown but constant in its range; no disturbance.".into(),
            "q, q̇ are measured; |q̇_d,i|, |q̈_d,i| stay within the desired box (the arm's stated trajectory \
             bounds, widened to the simulated trajectory)."
                .into(),
            "q(t) stays in the region's q box: automatic for full-turn revolute joints (the model is \
             2π-periodic), shown by the containment condition for the others; q̇ is not restricted \
             (μ2, ζ_c do not depend on q̇)."
                .into(),
            "Friction, if any, is viscous (a Coulomb term is not Lipschitz and breaks (7.2.41)).".into(),
            "θ̂(0) is given; θ̃(0) is bounded by the farthest corner of the θ range.".into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(1000.0)),
            ("kp", GainValue::Scalar(200.0)),
            ("ka", GainValue::Scalar(10.0)),
            ("gamma", GainValue::Scalar(5.0)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0] - E0).collect();
        let qd0 = (0..n).map(|i| traj.joint(i, 0.0)[1]).collect();
        let theta = arm.theta_nominal();
        let theta_hat = theta.iter().map(|t| t * (1.0 + ESTIMATE_ERROR)).collect();
        Scenario {
            duration: 20.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0,
            qd0,
            theta_plant: theta,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(20.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` at the nominal θ; the controller starts from \
                 θ̂(0) = {}·θ ({} % off) and adapts. Desired trajectory {}; q(0) = q_d(0) − {} rad per \
                 joint, q̇(0) = q̇_d(0). Command held over each control period, θ̂ updated by the explicit Euler rule per step. Y_d is \
                 computed on line from the desired sample (it depends on nothing else; the generated \
                 `step_with_regressor` takes a precomputed one).",
                arm.name,
                num(1.0 + ESTIMATE_ERROR),
                num(ESTIMATE_ERROR * 100.0),
                traj.describe(),
                num(E0)
            ),
            trajectory: traj,
        }
    }

    fn sampled_loop(
        &self,
        _ctx: &Context<'_>,
        gains: &Gains,
    ) -> Result<crate::sampled::SampledLoop, String> {
        // K_v r + K_p e with r = ė + e: (K_v + K_p) on e, K_v on ė.
        let (kp, kv) = (gains.diagonal("kp"), gains.diagonal("kv"));
        let ke: Vec<f64> = kp.iter().zip(&kv).map(|(p, v)| p + v).collect();
        Ok(crate::sampled::SampledLoop::as_torque(
            &ke,
            &kv,
            "DCAL: K_v r + K_p e (r = ė + e) is applied as torque; the feedforward Y_d θ̂ + τ₀ depends \
             on the desired trajectory only, and k_a‖e‖²r vanishes to first order at e = 0.",
        ))
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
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
        match analyse(ctx, gains, &sc) {
            Ok(a) => {
                out.bounds.extend(a.zeta.entries.clone());
                out.bounds.insert(
                    "region_radius".into(),
                    BoundEntry {
                        certified: Some([a.radius, a.radius]),
                        sampled: None,
                        method: "R = (λ_min(K_v) − ζ1/2 − ζ3)/(ζ4√(λ2/λ1)), lower end in interval arithmetic"
                            .into(),
                        description: Some(
                            "radius of the covered initial conditions: ‖e(0)‖² + ‖r(0)‖² + ‖θ̃(0)‖² < R²".into(),
                        ),
                    },
                );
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
                        "\n\n**Staying in the region.** The constants hold on the region's q box; V(0) ≤ {}, so \
                         sup‖e‖ ≤ √(2V(0)/λ_min K_p) = {} (V̇ ≤ 0 in the box, V ≥ ½eᵀK_pe) against a room of {} \
                         between the desired trajectory and the box's edge ({}).",
                        num(a.v0),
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
                let e_room = (a.radius * a.radius - a.theta_err * a.theta_err)
                    .max(0.0)
                    .sqrt();
                out.certificates = format!(
                    "**Bound (7.2.41), certified.** ζ1 ≤ {}, ζ2 ≤ {}, ζ3 ≤ {}, ζ4 ≤ {} from μ2 ≤ {}, \
                     ζ_c ≤ {}, L_τ ≤ {}, L_F ≤ {}, v̄_d = {} (derivation: docs/controllers/dcal.md).\n\n\
                     **Lyapunov constants.** λ1 ∈ [{}, {}], λ2 ∈ [{}, {}]; ‖y(0)‖ ≤ {} for the simulated \
                     initial state with the worst θ̃(0) (‖θ̃(0)‖ ≤ {}).\n\n\
                     **Conclusion.** V̇ ≤ −α‖e‖² − β‖r‖² with α ≥ {} and β ≥ {} (the margins); so e, r → 0.\n\n\
                     **Region of initial conditions covered:** ‖e(0)‖² + ‖r(0)‖² + ‖θ̃(0)‖² < R², R ≥ {}; with \
                     θ̂(0) as simulated (every θ in its range), ‖(e(0), r(0))‖ < {}.\n\n\
                     **Off-line regressor.** Y_d = Y(q_d, q̇_d, q̈_d) depends on the desired trajectory only: \
                     the generated `Dcal::desired_regressor` tabulates it and `Dcal::step_with_regressor` runs \
                     the law from the table (the test checks both give the same torques).",
                    num(z[0].hi()),
                    num(z[1].hi()),
                    num(z[2].hi()),
                    num(z[3].hi()),
                    num(a.zeta.mu2.hi()),
                    num(a.zeta.zeta_c.hi()),
                    num(a.zeta.l_tau.hi()),
                    num(a.zeta.l_f.hi()),
                    num(a.zeta.vd),
                    num(a.lambda1.lo()),
                    num(a.lambda1.hi()),
                    num(a.lambda2.lo()),
                    num(a.lambda2.hi()),
                    num(a.y0),
                    num(a.theta_err),
                    num(a.alpha),
                    num(a.beta),
                    num(a.radius),
                    num(e_room)
                ) + &contained_text;
            }
            Err(why) => {
                for (name, gain) in [(KP_CONDITION, "kp"), (KV_CONDITION, "kv")] {
                    let mut c =
                        common::exact(name, SOURCE, f64::NAN, Relation::Gt, 0.0).decided_by(gain);
                    c.note = Some(format!(
                        "the ζ bound (7.2.41) could not be certified: {why}"
                    ));
                    out.conditions.push(c);
                }
                out.certificates = format!("The ζ bound (7.2.41) could not be certified: {why}");
            }
        }
        out
    }
}

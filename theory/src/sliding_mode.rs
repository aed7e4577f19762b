//! Slotine's sliding-mode controller with boundary layer (Lewis et al., Theorem 5.3-2), in
//! passivity form and Lewis's sign: r = ė + Λe, Y = Y_sl(q, q̇, q̇_d + Λe, q̈_d + Λė),
//! τ = Yθ̂ + τ₀ + K_v r + s, s_i = k_i sat(k_i r_i/ε_i), k_i = ρ‖Y_i‖ + d̄_i + η_i.
//!
//! Closed loop M ṙ + C r + K_v r = Yθ̃ + τ_d − s; V = ½rᵀMr gives
//! V̇ ≤ −rᵀK_v r − Σ_{|k_i r_i| > ε_i} η_i|r_i| + Σ_i ε_i/4, hence (certified μ1, μ2) an explicit
//! exponential envelope and ultimate bound of ‖r‖ and |e_i| (derived by armgen after Slotine;
//! see `docs/controllers/sliding-mode.md`).

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The sliding-mode theory.
pub struct SlidingMode;

const SOURCE: &str =
    "Slotine (1985); Slotine & Li (1991); Lewis et al. (2004) Theorem 5.3-2 (reconstructed)";
const DERIVED: &str =
    "derived by armgen after Slotine & Li (1991): envelope of V̇ ≤ −rᵀK_v r + Σε_i/4";

/// Where in its range the simulated plant's θ lies: θ_plant = θ̂ + PLANT_OFFSET·(θ_max − θ̂).
pub const PLANT_OFFSET: f64 = 0.75;
/// Disturbance amplitude of the report's simulation, N·m per joint.
pub const DISTURBANCE: f64 = 2.0;
/// Disturbance angular frequency, rad/s.
pub const DISTURBANCE_FREQ: f64 = 3.0;

/// The explicit consequences of V̇ ≤ −rᵀK_v r + Σε/4 and ½μ1‖r‖² ≤ V ≤ ½μ2‖r‖².
#[derive(Clone, Copy, Debug)]
pub struct Envelope {
    /// μ1 used (lower end).
    pub mu1: f64,
    /// α = 2 min K_v / μ2: V̇ ≤ −αV + Σε/4.
    pub alpha: f64,
    /// Σε_i/4.
    pub offset: f64,
    /// V_∞ = Σε/(4α).
    pub v_inf: f64,
    /// Ultimate bound of ‖r‖: √(2V_∞/μ1).
    pub r_ultimate: f64,
}

impl Envelope {
    /// V(t) ≤ V0 e^{−αt} + V_∞(1 − e^{−αt}).
    pub fn v_bound(&self, v0: f64, t: f64) -> f64 {
        let d = (-self.alpha * t).exp();
        v0 * d + self.v_inf * (1.0 - d)
    }
    /// ‖r(t)‖ ≤ √(2V(t)/μ1).
    pub fn r_bound(&self, v0: f64, t: f64) -> f64 {
        (2.0 * self.v_bound(v0, t) / self.mu1).sqrt()
    }
}

/// The envelope for K_v (diagonal), ε (diagonal) and μ1 ≤ λ(M) ≤ μ2.
pub fn envelope(kv: &[f64], eps: &[f64], mu1: f64, mu2: f64) -> Option<Envelope> {
    let kmin = kv.iter().copied().fold(f64::INFINITY, f64::min);
    if !(mu1 > 0.0 && mu2.is_finite() && kmin > 0.0) {
        return None;
    }
    let alpha = 2.0 * kmin / mu2 * (1.0 - 1e-12);
    let offset = eps.iter().sum::<f64>() / 4.0 * (1.0 + 1e-12);
    let v_inf = offset / alpha;
    Some(Envelope {
        mu1,
        alpha,
        offset,
        v_inf,
        r_ultimate: (2.0 * v_inf / mu1).sqrt(),
    })
}

impl Theory for SlidingMode {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("sliding-mode").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Sliding-mode control with boundary layer: uniform ultimate boundedness with an explicit bound"
                .into(),
            statement: "With r = ė + Λe, Y = Y_sl(q, q̇, q̇_d + Λe, q̈_d + Λė), τ = Yθ̂ + τ₀ + K_v r + s, \
                        s_i = k_i sat(k_i r_i/ε_i), k_i = ρ‖Y_i‖ + d̄_i + η_i, where ‖θ − θ̂‖ ≤ ρ and \
                        |τ_d,i| ≤ d̄_i, the closed loop is M ṙ + C r + K_v r = Yθ̃ + τ_d − s. Since \
                        |[Yθ̃]_i + τ_d,i| ≤ k_i − η_i, V = ½rᵀM(q)r gives V̇ ≤ −rᵀK_v r − Σ_{out} η_i|r_i| \
                        + Σ_{in} ε_i/4 (outside the layer |k_i r_i| > ε_i the switching term dominates by \
                        η_i|r_i|; inside, u − u²/ε_i ≤ ε_i/4 with u = k_i|r_i|). With μ1 ≤ λ(M) ≤ μ2 \
                        (certified), V̇ ≤ −αV + Σε/4, α = 2 min K_v/μ2, so V(t) ≤ V(0)e^{−αt} + \
                        V_∞(1 − e^{−αt}), V_∞ = Σε/(4α), ‖r‖ ≤ √(2V/μ1), ultimately ‖r‖ ≤ √(2V_∞/μ1) =: r_∞ \
                        and |e_i| ≤ r_∞/λ_i (ė = −Λe + r), provided q stays in the certified box (checked). \
                        [Explicit envelope derived by armgen after Slotine & Li (1991).]"
                .into(),
            source: "Slotine (1985), Int. J. Control 42(6); Slotine & Li (1991), Applied Nonlinear \
                     Control, §7.2, §9.3; Lewis, Dawson, Abdallah (2004), Theorem 5.3-2 \
                     (reconstructed)"
                .into(),
            derivation_link: "../../../docs/controllers/sliding-mode.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant is the arm's model with θ constant, unknown, anywhere in its [min, max] range; the \
             controller uses the nominal θ̂ (constant)."
                .into(),
            "ρ ≥ sup over the θ box of ‖θ − θ̂‖ (checked exactly from the parameter ranges).".into(),
            "A bounded disturbance |τ_d,i(t)| ≤ d̄_i (checked against the simulated disturbance's amplitude)."
                .into(),
            "M(q) uniformly positive definite for every admissible θ: μ1 > 0, μ2 < ∞ certified over the q box."
                .into(),
            "C in Christoffel form (Ṁ − 2C skew-symmetric); q, q̇ measured; q must stay in the q box \
             (checked through the envelope)."
                .into(),
        ]
    }

    fn default_gains(&self, arm: &Arm) -> GainInput {
        let rho = common::rho_required(arm, &arm.theta_nominal()) * 1.05;
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(20.0)),
            ("lambda", GainValue::Scalar(5.0)),
            ("rho", GainValue::Scalar(rho)),
            ("dbar", GainValue::Scalar(DISTURBANCE * 1.1)),
            ("eta", GainValue::Scalar(0.5)),
            ("eps", GainValue::Scalar(0.2)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0] - 0.05).collect();
        let qd0 = (0..n).map(|i| traj.joint(i, 0.0)[1]).collect();
        let theta_hat = arm.theta_nominal();
        let theta_plant: Vec<f64> = arm
            .params
            .iter()
            .map(|p| p.nominal + PLANT_OFFSET * (p.max - p.nominal))
            .collect();
        let off: Vec<String> = arm
            .params
            .iter()
            .zip(&theta_plant)
            .take(6)
            .map(|(p, t)| format!("{} {} → {}", p.name, num(p.nominal), num(*t)))
            .collect();
        Scenario {
            duration: 10.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0,
            qd0,
            theta_plant,
            theta_hat,
            disturbance: vec![DISTURBANCE; n],
            disturbance_freq: DISTURBANCE_FREQ,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with θ_plant = θ̂ + {}·(θ_max − θ̂) (model error {}{}); \
                 the controller uses the nominal θ̂. Disturbance τ_d,i = {} sin({} t + i) N·m. Desired \
                 trajectory {}; q(0) = q_d(0) − 0.05 rad per joint, q̇(0) = q̇_d(0). Command held over each control period, 10 s.",
                arm.name,
                num(PLANT_OFFSET),
                off.join(", "),
                if arm.params.len() > 6 { ", …" } else { "" },
                num(DISTURBANCE),
                num(DISTURBANCE_FREQ),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![
            needs("rho", "ρ ≥ sup_θ"),
            needs("disturbance", "min_i (d̄_i"),
            needs("mu1", "μ1 > 0"),
            needs("containment", "sup_t ‖e(t)‖_∞ ≤ room"),
        ]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let sc = self.scenario(ctx.arm);
        let kv = gains.diagonal("kv");
        let lambda = gains.diagonal("lambda");
        let rho = gains.scalar("rho");
        let dbar = gains.diagonal("dbar");
        let eps = gains.diagonal("eps");
        out.conditions.push(
            common::exact(
                "ρ ≥ sup_θ ‖θ − θ̂‖ (parameter-error bound)",
                "assumption 2",
                rho,
                Relation::Ge,
                common::rho_required(ctx.arm, &sc.theta_hat),
            )
            .decided_by("rho"),
        );
        let dmin = dbar
            .iter()
            .zip(&sc.disturbance)
            .map(|(d, a)| d - a.abs())
            .fold(f64::INFINITY, f64::min);
        out.conditions.push(
            common::exact(
                "min_i (d̄_i − amplitude of τ_d,i) ≥ 0 (disturbance bound)",
                "assumption 3",
                dmin,
                Relation::Ge,
                0.0,
            )
            .decided_by("dbar"),
        );
        let (mu, mub) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 4", &mut out.bounds);
        out.conditions.push(mu);
        let room = common::trajectory_room(ctx.arm, &sc.trajectory);
        let name = "sup_t ‖e(t)‖_∞ ≤ room of q_d in the q box (q stays where the bounds hold)";
        let r0 = (0..n)
            .map(|i| {
                let [q, qd, ..] = sc.trajectory.joint(i, 0.0);
                ((qd - sc.qd0[i]) + lambda[i] * (q - sc.q0[i])).powi(2)
            })
            .sum::<f64>()
            .sqrt();
        let e0 = (0..n)
            .map(|i| (sc.trajectory.joint(i, 0.0)[0] - sc.q0[i]).abs())
            .fold(0.0, f64::max);
        let sup_e = |e: &Envelope, mu2: f64| {
            let v0 = 0.5 * mu2 * r0 * r0;
            let rbar = (2.0 * v0.max(e.v_inf) / e.mu1).sqrt();
            let lmin = lambda.iter().copied().fold(f64::INFINITY, f64::min);
            (e0.max(rbar / lmin), rbar)
        };
        let env = mub.and_then(|(m1, m2)| {
            let lo = envelope(&kv, &eps, m1[0], m2[1])?;
            let hi = envelope(&kv, &eps, m1[1], m2[0]).unwrap_or(lo);
            Some(((lo, m2[1]), (hi, m2[0])))
        });
        match env {
            Some(((e, mu2), (best, mu2b))) => {
                let (se, rbar) = sup_e(&e, mu2);
                let (seb, _) = sup_e(&best, mu2b);
                out.conditions.push(
                    common::enclosed(name, DERIVED, [seb.min(se), se], Relation::Le, [room, room])
                        // K_v, ε and Λ all enter; the bound is r̄/λ_i per joint, so Λ is named.
                        .decided_by("lambda"),
                );
                let lmin = lambda.iter().copied().fold(f64::INFINITY, f64::min);
                out.certificates = format!(
                    "With μ1 = {} and μ2 = {} (certified, every θ in its range): α = 2 min K_v/μ2 = {} 1/s, \
                     Σε/4 = {}, V_∞ = {}.\n\n**Ultimate bounds:** ‖r‖ ≤ r_∞ = √(2V_∞/μ1) = {}, |e_i| ≤ \
                     r_∞/λ_i ≤ {} rad; envelope V(t) ≤ V(0)e^(−{} t) + {}(1 − e^(−{} t)). From ‖r(0)‖ = {}: \
                     sup_t ‖r‖ ≤ {}, sup_t |e_i| ≤ {}, to compare with the room {} that q_d leaves in the \
                     q box. Switching gains k_i = ρ‖Y_i‖ + d̄_i + η_i are evaluated on line from the \
                     generated regressor (ρ = {}, d̄ = {:?}).",
                    num(e.mu1),
                    num(mu2),
                    num(e.alpha),
                    num(e.offset),
                    num(e.v_inf),
                    num(e.r_ultimate),
                    num(e.r_ultimate / lmin),
                    num(e.alpha),
                    num(e.v_inf),
                    num(e.alpha),
                    num(r0),
                    num(rbar),
                    num(se),
                    num(room),
                    num(rho),
                    dbar
                );
                out.claims = vec![
                    Claim::sup(
                        "sup_t max_i |e_i(t)| from r(0) (the envelope)",
                        Signal::EInf,
                        se,
                    ),
                    Claim::ultimate(
                        "ultimate bound on max_i |e_i|",
                        Signal::EInf,
                        e.r_ultimate / lmin,
                    ),
                ];
            }
            None => {
                let mut c =
                    common::exact(name, DERIVED, f64::NAN, Relation::Le, room).decided_by("lambda");
                c.note = Some("no envelope: μ1 not certified positive or K_v not positive".into());
                out.conditions.push(c);
                out.certificates = "No envelope could be computed.".into();
            }
        }
        out
    }
}

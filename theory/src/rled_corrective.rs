//! Corrective (backstepping) controller for a rigid-link electrically driven (RLED) arm, the
//! setting of Table 7.4.1 of Lewis, Dawson & Abdallah (2004). The book's equations were lost in
//! extraction; the law, its Lyapunov function and the conditions below are armgen's derivation
//! after Dawson, Carroll & Schneider (1994) (integrator backstepping through the motor current,
//! known parameters, full state q, q̇, I measured).
//!
//! With V = ½ rᵀM r + ½ ηᵀL η the closed loop has V̇ = −rᵀK_v r − ηᵀK_η η exactly, so the
//! conditions are K_v > 0, K_η > 0, M uniformly positive definite (certified μ1 > 0) and a
//! physical motor model (L, K_T > 0); the report gives the certified exponential rate
//! λ = min(2 min k_v / μ2, 2 min k_η / max L) of V.

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Relation, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The RLED corrective-controller theory.
pub struct RledCorrective;

const SOURCE: &str =
    "derived by armgen after Dawson, Carroll & Schneider (1994); setting of Lewis et al. (2004) Table 7.4.1";

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// The certified decay rate of V, λ = min(2 min k_v/μ2, 2 min k_η/max L), from the gains, the
/// certified μ2 and the inductances (used by the report and the tests).
pub fn rate(kv: &[f64], keta: &[f64], mu2: f64, inductance: &[f64]) -> f64 {
    (2.0 * min(kv) / mu2).min(2.0 * min(keta) / max(inductance))
}

impl Theory for RledCorrective {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("rled-corrective").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "RLED corrective controller: exponential tracking with known parameters (backstepping)".into(),
            statement: "Plant M(q)q̈ + C(q, q̇)q̇ + G(q) + F(q̇) = K_T I, L İ + R I + K_B q̇ = u_E (L, R, K_B, \
                        K_T diagonal, positive). With e = q_d − q, r = ė + e, the desired current \
                        I_d = K_T⁻¹[M(q)(q̈_d + ė) + C(q, q̇)(q̇_d + e) + G(q) + F(q̇) + K_v r], η = I_d − I and \
                        the voltage u_E = L İ_d + R I + K_B q̇ + K_η η + K_T r give M ṙ = −C r − K_v r + K_T η, \
                        L η̇ = −K_η η − K_T r, and V = ½ rᵀM r + ½ ηᵀL η satisfies \
                        V̇ = −rᵀK_v r − ηᵀK_η η ≤ −λ V with λ = min(2 min k_v/μ2, 2 min k_η/max L). \
                        Hence r, η → 0 exponentially (‖r(t)‖² ≤ 2V(0)e^(−λt)/μ1), and e → 0 exponentially \
                        through the stable filter ė = −e + r. Conditions: K_v > 0, K_η > 0, μ1 > 0, \
                        L > 0, K_T > 0."
                .into(),
            source: "derived by armgen (integrator backstepping through the current) after Dawson, Carroll \
                     & Schneider (1994), IEEE TCST 2(3), for the setting of Lewis, Dawson, Abdallah (2004) \
                     §7.4, Table 7.4.1; the book's printed form was not recovered"
                .into(),
            derivation_link: "../../../docs/controllers/rled-corrective.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "Known parameters: the controller's rigid-body model and motor model (L, R, K_B, K_T) equal \
             the plant's. A mismatch is outside the theorem (the tests show one as a robustness \
             illustration only)."
                .into(),
            "Full state measured: q, q̇ and the motor currents I; no disturbance.".into(),
            "q_d has bounded derivatives up to q⃛_d (İ_d uses q⃛_d and q̈ from the model).".into(),
            "Continuous-time law: the generated code evaluates İ_d by a central difference of the \
             generated model functions (step 1e-4 s, error O(s²)) and the simulation holds the \
             voltage over each step; both are small perturbations the theorem does not cover."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(10.0)),
            ("keta", GainValue::Scalar(10.0)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let n = arm.dof();
        let traj = Trajectory::Sinusoid {
            amplitude: vec![1.0; n],
            offset: vec![0.0; n],
            phase: vec![0.0; n],
            period: 2.0 * std::f64::consts::PI,
        };
        let theta = arm.theta_nominal();
        Scenario {
            duration: 10.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0: vec![0.2; n],
            qd0: vec![0.0; n],
            theta_plant: theta.clone(),
            theta_hat: theta,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated rigid-body dynamics of `{}` plus the armature circuit \
                 L İ + R I + K_B q̇ = u_E of its description, with exactly the parameters the \
                 controller uses (the theorem's known-parameter case). q_d = sin t (the reference \
                 simulation's trajectory); q(0) = 0.2 rad (e(0) = −0.2 rad), q̇(0) = 0, I(0) = 0. \
                 Voltage held over each control period. The `tau` signal \
                 of this report is the armature voltage u_E, V.",
                arm.name
            ),
            trajectory: traj,
        }
    }

    // The theorem is stated for the known-parameter case: no parameter error is covered.
    fn assumes_exact_model(&self) -> bool {
        true
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![needs("mu1", "μ1 > 0")]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let mut out = Checks::default();
        let kv = gains.diagonal("kv");
        let keta = gains.diagonal("keta");
        out.conditions.push(
            common::exact(
                "min K_v > 0 (r is damped: V̇ ≤ −λV needs it)",
                SOURCE,
                min(&kv),
                Relation::Gt,
                0.0,
            )
            .decided_by("kv")
            .input(),
        );
        out.conditions.push(
            common::exact(
                "min K_η > 0 (η is damped: V̇ ≤ −λV needs it)",
                SOURCE,
                min(&keta),
                Relation::Gt,
                0.0,
            )
            // The catalogue accepts 0 for this gain, so the condition can fail: it counts.
            .decided_by("keta"),
        );
        let (mu, mus) = common::mass_matrix_bounds(
            ctx,
            ThetaRange::Nominal,
            "V positive definite in r",
            &mut out.bounds,
        );
        out.conditions.push(mu);
        let Some(motors) = ctx.arm.motors.as_ref() else {
            let mut c = common::exact(
                "the arm has a motor model on every joint",
                SOURCE,
                0.0,
                Relation::Gt,
                0.0,
            );
            c.note = Some("no `motor` in the description: the RLED theorem does not apply".into());
            out.conditions.push(c);
            out.certificates = "The arm has no motor model; nothing to certify.".into();
            return out;
        };
        let l: Vec<f64> = motors.iter().map(|m| m.inductance).collect();
        let kt: Vec<f64> = motors.iter().map(|m| m.torque_constant).collect();
        out.conditions.push(
            common::exact(
                "min L > 0 (V positive definite in η)",
                "description (motor model)",
                min(&l),
                Relation::Gt,
                0.0,
            )
            .input(),
        );
        out.conditions.push(
            common::exact(
                "min K_T > 0 (I_d defined)",
                "description (motor model)",
                min(&kt),
                Relation::Gt,
                0.0,
            )
            .input(),
        );
        out.certificates = match mus {
            Some((mu1, mu2)) => {
                let lam = rate(&kv, &keta, mu2[1], &l);
                format!(
                    "V = ½ rᵀM r + ½ ηᵀL η with μ1 = {} ≤ λ(M) ≤ μ2 = {} (certified) and L ∈ [{}, {}] H \
                     has V̇ = −rᵀK_v r − ηᵀK_η η ≤ −λ V with λ = min(2·{}/{}, 2·{}/{}) = {} 1/s \
                     (so ‖(r, η)‖ decays at least like e^(−{} t)). The tracking error follows from \
                     ė = −e + r: |e(t)| ≤ |e(0)|e^(−t) + ∫₀ᵗ e^(−(t−τ))|r(τ)|dτ → 0.",
                    num(mu1[0]),
                    num(mu2[1]),
                    num(min(&l)),
                    num(max(&l)),
                    num(min(&kv)),
                    num(mu2[1]),
                    num(min(&keta)),
                    num(max(&l)),
                    num(lam),
                    num(lam / 2.0)
                )
            }
            None => "The mass-matrix bounds could not be certified; no rate.".into(),
        };
        out
    }
}

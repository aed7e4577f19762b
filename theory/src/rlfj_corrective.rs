//! Corrective (backstepping) controller for a rigid-link flexible-joint (RLFJ) arm, the setting
//! of Table 7.4.2 of Lewis, Dawson & Abdallah (2004). The book's equations were lost in
//! extraction; the law, its Lyapunov function and the conditions below are armgen's derivation
//! (integrator backstepping through the joint spring, known parameters, full state q, q̇, q_m, q̇_m
//! measured) after Spong (1987), Lozano & Brogliato (1992) and Nicosia & Tomei (1990).
//!
//! With V = ½ rᵀM r + ½ ηᵀη + ½ sᵀJ s the closed loop has V̇ = −rᵀK_v r − ηᵀη − sᵀK_s s, so the
//! conditions are K_v > 0, K_s > 0, μ1 > 0 and a physical joint model (K, J > 0); the report
//! gives the certified exponential rate λ = min(2 min k_v/μ2, 2, 2 min k_s/max J) of V.

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Relation, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The RLFJ corrective-controller theory.
pub struct RlfjCorrective;

const SOURCE: &str = "derived by armgen after Spong (1987), Lozano & Brogliato (1992); setting of Lewis et al. (2004) Table 7.4.2";

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// The certified decay rate of V, λ = min(2 min k_v/μ2, 2, 2 min k_s/max J) (the 2 is the unit
/// weight of η: V ∋ ½‖η‖², V̇ ∋ −‖η‖²).
pub fn rate(kv: &[f64], ks: &[f64], mu2: f64, rotor_inertia: &[f64]) -> f64 {
    (2.0 * min(kv) / mu2)
        .min(2.0)
        .min(2.0 * min(ks) / max(rotor_inertia))
}

impl Theory for RlfjCorrective {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("rlfj-corrective").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "RLFJ corrective controller: exponential tracking with known parameters (backstepping)".into(),
            statement: "Plant M(q)q̈ + C(q, q̇)q̇ + G(q) + F(q̇) = K(q_m − q), J q̈_m + B q̇_m + K(q_m − q) = τ \
                        (K, J, B diagonal, K, J positive). With e = q_d − q, r = ė + e, the desired motor \
                        position q_md = q + K⁻¹[M(q)(q̈_d + ė) + C(q, q̇)(q̇_d + e) + G(q) + F(q̇) + K_v r], \
                        η = q_md − q_m, s = η̇ + η + K r and τ = J(q̈_md + η̇ + K ṙ) + B q̇_m + K(q_m − q) + \
                        K_s s + η give M ṙ = −C r − K_v r + K η, η̇ = −η − K r + s, J ṡ = −K_s s − η, and \
                        V = ½ rᵀM r + ½ ηᵀη + ½ sᵀJ s satisfies V̇ = −rᵀK_v r − ηᵀη − sᵀK_s s ≤ −λV with \
                        λ = min(2 min k_v/μ2, 2, 2 min k_s/max J). Hence r, η, s → 0 exponentially and \
                        e → 0 through ė = −e + r. Conditions: K_v > 0, K_s > 0, μ1 > 0, K > 0, J > 0. \
                        (η enters V and τ with the unit weight 1 N·m/rad, as in the reference form.)"
                .into(),
            source: "derived by armgen (integrator backstepping through the joint spring) after Spong \
                     (1987), ASME JDSMC 109, Lozano & Brogliato (1992), IEEE TAC 37(2), Nicosia & Tomei \
                     (1990), for the setting of Lewis, Dawson, Abdallah (2004) §7.4, Table 7.4.2; the \
                     book's printed form was not recovered"
                .into(),
            derivation_link: "../../../docs/controllers/rlfj-corrective.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "Known parameters: the controller's rigid-body model and joint model (K, J, B) equal the \
             plant's. A mismatch is outside the theorem (the tests show one as a robustness \
             illustration only)."
                .into(),
            "Full state measured: q, q̇, q_m, q̇_m; no disturbance.".into(),
            "q_d has bounded derivatives up to q_d⁽⁴⁾ (q̈_md needs them) and M, C, G, F are twice \
             continuously differentiable along the motion (no Coulomb friction)."
                .into(),
            "Continuous-time law: the generated code evaluates q⃛, q̇_md and q̈_md by central \
             differences of the generated model functions (step 5e-4 s, error O(s²)) and the \
             simulation holds τ over each step; both are small perturbations the theorem does not \
             cover."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(5.0)),
            ("ks", GainValue::Scalar(5.0)),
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
                "Plant: the generated rigid-body dynamics of `{}` plus the joint spring and rotor \
                 J q̈_m + B q̇_m + K(q_m − q) = τ of its description, with exactly the parameters \
                 the controller uses (the theorem's known-parameter case). q_d = sin t (the \
                 reference simulation's trajectory); q(0) = q_m(0) = 0.2 rad (e(0) = −0.2 rad, \
                 spring unloaded), q̇(0) = q̇_m(0) = 0. Motor torque held over each control period. The `tau` signal of this report is the motor torque τ.",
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
        let ks = gains.diagonal("ks");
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
                "min K_s > 0 (s is damped: V̇ ≤ −λV needs it)",
                SOURCE,
                min(&ks),
                Relation::Gt,
                0.0,
            )
            // The catalogue accepts 0 for this gain, so the condition can fail: it counts.
            .decided_by("ks"),
        );
        let (mu, mus) = common::mass_matrix_bounds(
            ctx,
            ThetaRange::Nominal,
            "V positive definite in r",
            &mut out.bounds,
        );
        out.conditions.push(mu);
        let Some(joints) = ctx.arm.elasticity.as_ref() else {
            let mut c = common::exact(
                "the arm has an elasticity on every joint",
                SOURCE,
                0.0,
                Relation::Gt,
                0.0,
            );
            c.note =
                Some("no `elasticity` in the description: the RLFJ theorem does not apply".into());
            out.conditions.push(c);
            out.certificates = "The arm has no joint elasticity; nothing to certify.".into();
            return out;
        };
        let k: Vec<f64> = joints.iter().map(|j| j.stiffness).collect();
        let jr: Vec<f64> = joints.iter().map(|j| j.rotor_inertia).collect();
        out.conditions.push(
            common::exact(
                "min K > 0 (q_md defined)",
                "description (elasticity)",
                min(&k),
                Relation::Gt,
                0.0,
            )
            .input(),
        );
        out.conditions.push(
            common::exact(
                "min J > 0 (V positive definite in s)",
                "description (elasticity)",
                min(&jr),
                Relation::Gt,
                0.0,
            )
            .input(),
        );
        out.certificates = match mus {
            Some((mu1, mu2)) => {
                let lam = rate(&kv, &ks, mu2[1], &jr);
                format!(
                    "V = ½ rᵀM r + ½ ηᵀη + ½ sᵀJ s with μ1 = {} ≤ λ(M) ≤ μ2 = {} (certified) and \
                     J ∈ [{}, {}] has V̇ = −rᵀK_v r − ηᵀη − sᵀK_s s ≤ −λ V with \
                     λ = min(2·{}/{}, 2, 2·{}/{}) = {} 1/s (so ‖(r, η, s)‖ decays at least like \
                     e^(−{} t)). The tracking error follows from ė = −e + r.",
                    num(mu1[0]),
                    num(mu2[1]),
                    num(min(&jr)),
                    num(max(&jr)),
                    num(min(&kv)),
                    num(mu2[1]),
                    num(min(&ks)),
                    num(max(&jr)),
                    num(lam),
                    num(lam / 2.0)
                )
            }
            None => "The mass-matrix bounds could not be certified; no rate.".into(),
        };
        out
    }
}

//! Computed-torque control: with the exact model the error obeys ë + K_v ė + K_p e = 0, a
//! linear system, exponentially stable iff every k_p,i > 0 and k_v,i > 0. The report certifies
//! it with a Lyapunov matrix P (AᵀP + PA = −I, re-checked) and gives the decay rate it implies.

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::Theorem;
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The computed-torque theory.
pub struct ComputedTorque;

const SOURCE: &str = "theorem (exponential stability iff), Lewis et al. (2004) §4.4";

impl Theory for ComputedTorque {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("computed-torque").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Computed-torque tracking: global exponential stability with the exact model".into(),
            statement: "With τ = M(q)(q̈_d + K_v ė + K_p e) + C(q, q̇)q̇ + G(q) + F(q̇), e = q_d − q, and the \
                        controller's model equal to the plant, the tracking error obeys \
                        ë + K_v ė + K_p e = 0. For diagonal K_p, K_v this is exponentially stable iff \
                        k_p,i > 0 and k_v,i > 0; with x = [e; ė], A = [[0, I], [−K_p, −K_v]] and \
                        AᵀP + PA = −I, V = xᵀPx gives V̇ = −‖x‖² ≤ −V/λ_max(P), so \
                        ‖x(t)‖ ≤ √(λ_max(P)/λ_min(P)) ‖x(0)‖ e^{−t/(2λ_max(P))}."
                .into(),
            source: "Lewis, Dawson, Abdallah (2004), §4.4; the Lyapunov form is standard (e.g. Spong, \
                     Hutchinson, Vidyasagar, §8.3)"
                .into(),
            derivation_link: "../../../docs/controllers/computed-torque.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The controller's θ̂ equals the plant's θ (no model error, no disturbance); model error is \
             the subject of `approximate-ct` and the robust controllers."
                .into(),
            "q and q̇ are measured; q_d is twice differentiable with bounded q̈_d.".into(),
            "M(q) is invertible along the motion: certified here as μ1 > 0 over the region.".into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(100.0)),
            ("kv", GainValue::Scalar(20.0)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let d0: Vec<f64> = (0..arm.dof()).map(|i| traj.joint(i, 0.0)[0]).collect();
        let theta = arm.theta_nominal();
        Scenario {
            duration: 5.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0: d0.iter().map(|x| x - 0.1).collect(),
            qd0: vec![0.0; arm.dof()],
            theta_plant: theta.clone(),
            theta_hat: theta,
            disturbance: vec![0.0; arm.dof()],
            disturbance_freq: 0.0,
            record_every: record_every(5.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` at the nominal θ, which the controller also uses \
                 (the theorem's exact-model case). Desired trajectory {}; initial error 0.1 rad per \
                 joint, q̇(0) = 0. Command held over each control period.",
                arm.name,
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn sampled_loop(
        &self,
        _ctx: &Context<'_>,
        gains: &Gains,
    ) -> Result<crate::sampled::SampledLoop, String> {
        Ok(crate::sampled::SampledLoop::through_model(
            &gains.diagonal("kp"),
            &gains.diagonal("kv"),
            0.0,
            "Computed torque: the feedback K_p e + K_v ė acts through M̂, which the theorem assumes \
             exact (θ̂ = θ, β = 0).",
        ))
    }

    // The theorem is stated for the exact model: no parameter error is covered.
    fn assumes_exact_model(&self) -> bool {
        true
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![
            needs("mu1", "μ1 > 0"),
            needs("lyapunov", "Lyapunov matrix of the error system"),
        ]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let (mu, _) =
            common::mass_matrix_bounds(ctx, ThetaRange::Nominal, "assumption 3", &mut out.bounds);
        out.conditions.push(mu);
        let kp = gains.diagonal("kp");
        let kv = gains.diagonal("kv");
        let a = common::pd_error_system(&kp, &kv);
        let (entry, p) = common::lyapunov(
            "Lyapunov matrix of the error system ẋ = Ax, x = [e; ė]",
            &a,
            &DMatrix::identity(2 * n, 2 * n),
        );
        // A is Hurwitz iff k_p, k_v > 0, so this fails only with a non-positive gain, which
        // `positive_gains` already reports at its own gain; k_v (the damping) is named here.
        out.lmis.push(entry.decided_by("kv"));
        out.certificates = match p {
            Some(p) => {
                let e = p.symmetric_eigenvalues();
                let (lo, hi) = (e.min(), e.max());
                format!(
                    "P certifies V = xᵀPx with V̇ = −‖x‖²: λ_min(P) = {}, λ_max(P) = {}, so \
                     ‖x(t)‖ ≤ {} ‖x(0)‖ e^(−{} t) (overshoot factor √(λ_max/λ_min), rate 1/(2λ_max)).",
                    num(lo),
                    num(hi),
                    num((hi / lo).sqrt()),
                    num(1.0 / (2.0 * hi))
                )
            }
            None => {
                "No certified Lyapunov matrix: the error system is not certified stable.".into()
            }
        };
        out
    }
}

/// The decay envelope the theorem gives: (overshoot factor, rate) with ‖x(t)‖ ≤ k‖x(0)‖e^(−rate·t),
/// from the certified P (used by the tests and the macro's messages).
pub fn envelope(kp: &[f64], kv: &[f64]) -> Option<(f64, f64)> {
    let n = kp.len();
    let a = common::pd_error_system(kp, kv);
    let (_, p) = common::lyapunov("", &a, &DMatrix::identity(2 * n, 2 * n));
    p.map(|p| {
        let e = p.symmetric_eigenvalues();
        ((e.max() / e.min()).sqrt(), 1.0 / (2.0 * e.max()))
    })
}

//! PD control with gravity compensation for a constant set point (Takegaki & Arimoto 1981):
//! V = ½q̇ᵀM(q)q̇ + ½eᵀK_p e is a Lyapunov function with V̇ = −q̇ᵀK_v q̇ − q̇ᵀF(q̇) ≤ 0 (the
//! skew-symmetry of Ṁ − 2C cancels the Coriolis term), and LaSalle's invariance principle gives
//! global asymptotic stability of (e, q̇) = 0.

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Relation, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::{Affine, Arm};

/// The PD + gravity theory.
pub struct PdGravity;

const SOURCE: &str = "Takegaki & Arimoto (1981), Thm. 1";

/// The smallest value of an affine parameter over the θ box.
fn affine_min(a: &Affine, arm: &Arm) -> f64 {
    a.constant
        + a.coeffs
            .iter()
            .map(|(&j, &c)| (c * arm.params[j].min).min(c * arm.params[j].max))
            .sum::<f64>()
}

impl Theory for PdGravity {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("pd-gravity").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "PD + gravity compensation: global asymptotic stability of a set point".into(),
            statement: "With τ = K_p e + K_v ė + G(q), e = q_d − q, q_d constant, symmetric positive definite \
                        K_p and K_v, exact gravity compensation and dissipative friction (q̇ᵀF(q̇) ≥ 0), \
                        V = ½q̇ᵀM(q)q̇ + ½eᵀK_p e satisfies V̇ = −q̇ᵀK_v q̇ − q̇ᵀF(q̇) ≤ 0; the largest \
                        invariant set in {q̇ = 0} is {e = 0}, so (e, q̇) = 0 is globally asymptotically \
                        stable (LaSalle)."
                .into(),
            source: "Takegaki & Arimoto (1981), J. Dyn. Sys. Meas. Control 103; Lewis, Dawson, Abdallah \
                     (2004), §4.5 (PD-gravity)"
                .into(),
            derivation_link: "../../../docs/controllers/pd-gravity.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "q_d is constant (regulation). A moving q_d is outside this theorem.".into(),
            "The gravity model is exact: θ̂ = θ in Ĝ(q). With a gravity error the equilibrium shifts \
             (K_p e = G(q) − Ĝ(q) at rest)."
                .into(),
            "Friction is dissipative: every viscous coefficient and Coulomb level ≥ 0 over the θ range \
             (checked below)."
                .into(),
            "M(q) is uniformly positive definite (certified as μ1 > 0), so V is positive definite in q̇.".into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(100.0)),
            ("kv", GainValue::Scalar(20.0)),
        ])
    }

    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        match common::example_scale(ctx) {
            None => self.default_gains(ctx.arm),
            Some(s) => controllers::gains::input(&[
                ("kp", common::scaled(100.0, &s)),
                ("kv", common::scaled(20.0, &s)),
            ]),
        }
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let (centre, amp) = match Trajectory::book(arm) {
            Trajectory::Sinusoid {
                amplitude, offset, ..
            } => (offset, amplitude),
            Trajectory::SetPoint { q } => (q.clone(), vec![0.0; q.len()]),
        };
        let n = arm.dof();
        let set: Vec<f64> = (0..n)
            .map(|i| centre[i] + if i % 2 == 0 { 0.5 } else { -0.5 } * amp[i])
            .collect();
        let traj = Trajectory::SetPoint { q: set };
        let theta = arm.theta_nominal();
        Scenario {
            duration: 10.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0: centre,
            qd0: vec![0.0; n],
            theta_plant: theta.clone(),
            theta_hat: theta,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` at the nominal θ; the controller's gravity model \
                 uses the same θ (the theorem's case). Regulation from rest at the centre of the \
                 trajectory box to the {}. Command held over each control period.",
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
        Ok(crate::sampled::SampledLoop::as_torque(
            &gains.diagonal("kp"),
            &gains.diagonal("kv"),
            "PD with gravity compensation: K_p e + K_v ė is applied as torque, Ĝ(q) taken to cancel \
             gravity over each period.",
        ))
    }

    // The theorem is stated for exact gravity compensation: no parameter error is covered.
    fn assumes_exact_model(&self) -> bool {
        true
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![
            needs("mu1", "μ1 > 0"),
            needs("friction", "min friction coefficient"),
        ]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let (mu, _) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 4", &mut out.bounds);
        out.conditions.push(mu);
        let mut fmin = f64::INFINITY;
        for b in &ctx.arm.bodies {
            fmin = fmin
                .min(affine_min(&b.viscous, ctx.arm))
                .min(affine_min(&b.coulomb, ctx.arm));
        }
        out.conditions.push(common::exact(
            "min friction coefficient (viscous, Coulomb) ≥ 0",
            "assumption 3",
            fmin,
            Relation::Ge,
            0.0,
        ));
        out.certificates = format!(
            "V = ½q̇ᵀM(q)q̇ + ½eᵀK_p e is positive definite: ½μ1‖q̇‖² + ½·{}‖e‖² ≤ V, with μ1 the \
             certified bound below and λ_min(K_p) = {}. V̇ = −q̇ᵀK_v q̇ − q̇ᵀF(q̇) ≤ −{}‖q̇‖² uses \
             the skew-symmetry of Ṁ − 2C, which holds by construction of the generated C (Christoffel \
             form) and is tested on the generated code. Convergence (not its rate) follows from \
             LaSalle's principle.",
            num(gains.diagonal("kp").iter().copied().fold(f64::INFINITY, f64::min)),
            num(gains.diagonal("kp").iter().copied().fold(f64::INFINITY, f64::min)),
            num(gains.diagonal("kv").iter().copied().fold(f64::INFINITY, f64::min)),
        );
        out
    }
}

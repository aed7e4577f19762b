//! The adaptive inertia-related controller of Slotine & Li (1987), Lewis et al. §6.3:
//! closed loop M ṙ = −C r − K_v r + Y_sl θ̃, V = ½rᵀMr + ½θ̃ᵀΓ⁻¹θ̃, V̇ = −rᵀK_v r. Tracking is
//! asymptotic for any positive gains; the estimates converge to θ when the desired regressor is
//! persistently exciting, which the report evaluates (λ_min of ∫ Y_dᵀY_d over a period).

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{BoundEntry, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use armgen_gen::sym::eval::Env;
use nalgebra::DMatrix;

/// The Slotine-Li theory.
pub struct SlotineLi;

const SOURCE: &str = "Slotine & Li (1987), Lewis et al. (2004) §6.3";

/// Relative factor by which θ̂(0) is off the plant's θ in the report's simulation.
pub const ESTIMATE_ERROR: f64 = -0.4;

impl Theory for SlotineLi {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("slotine-li").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Slotine-Li adaptive control: global asymptotic tracking, bounded estimates".into(),
            statement: "With r = ė + Λe, q̇_r = q̇_d + Λe, q̈_r = q̈_d + Λė, τ = Y_sl(q, q̇, q̇_r, q̈_r)θ̂ + K_v r \
                        and θ̂̇ = Γ Y_slᵀ r, the closed loop is M ṙ = −C r − K_v r + Y_sl θ̃ (θ̃ = θ − θ̂). \
                        V = ½rᵀM(q)r + ½θ̃ᵀΓ⁻¹θ̃ gives V̇ = −rᵀK_v r ≤ 0 (Ṁ − 2C skew-symmetric), so r, θ̃ \
                        are bounded, r ∈ L2, and by Barbalat r → 0, hence e, ė → 0, for any K_v, Λ, Γ ≻ 0 \
                        and any initial condition. θ̂ → θ if Y_d = Y(q_d, q̇_d, q̈_d) is persistently \
                        exciting."
                .into(),
            source: "Slotine & Li (1987), Int. J. Robotics Research 6(3); Lewis, Dawson, Abdallah (2004), §6.3, \
                     Table 6.3.1"
                .into(),
            derivation_link: "../../../docs/controllers/slotine-li.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant is the arm's model with θ unknown but constant; θ may be anywhere in its range.".into(),
            "q, q̇ are measured (no q̈); q_d, q̇_d, q̈_d are bounded.".into(),
            "M(q) is uniformly positive definite for every admissible θ (certified as μ1 > 0), so V is \
             positive definite."
                .into(),
            "C is in Christoffel form, so Ṁ − 2C is skew-symmetric (by construction, tested on the \
             generated code)."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        // robot1.m's values.
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(20.0)),
            ("lambda", GainValue::Scalar(5.0)),
            ("gamma", GainValue::Scalar(10.0)),
        ])
    }

    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        match common::example_scale(ctx) {
            None => self.default_gains(ctx.arm),
            Some(s) => controllers::gains::input(&[
                ("kv", common::scaled(20.0, &s)),
                ("lambda", GainValue::Scalar(5.0)),
                (
                    "gamma",
                    GainValue::Vector(
                        common::parameter_scale(ctx.arm)
                            .iter()
                            .map(|p| 10.0 * p)
                            .collect(),
                    ),
                ),
            ]),
        }
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0]).collect();
        let theta = arm.theta_nominal();
        let theta_hat = theta.iter().map(|t| t * (1.0 + ESTIMATE_ERROR)).collect();
        Scenario {
            duration: 20.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0,
            qd0: vec![0.0; n],
            theta_plant: theta,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(20.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` at the nominal θ; the controller starts from \
                 θ̂(0) = {}·θ ({} % off) and adapts. Desired trajectory {}; q(0) = q_d(0), q̇(0) = 0. \
                 Command held over each control period, θ̂ updated by the explicit Euler rule \
                 per step.",
                arm.name,
                num(1.0 + ESTIMATE_ERROR),
                num(ESTIMATE_ERROR * 100.0),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![needs("mu1", "μ1 > 0")]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let (mu, _) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 3", &mut out.bounds);
        out.conditions.push(mu);
        let traj = self.scenario(ctx.arm).trajectory;
        let pe = excitation(ctx, &traj);
        out.bounds.insert(
            "pe_lambda_min".into(),
            BoundEntry {
                certified: None,
                sampled: Some([pe.lambda_min, pe.lambda_min]),
                method: format!(
                    "composite Simpson rule, {} and {} intervals over one period T = {} s; \
                     difference {} (quadrature error estimate); not a certified bound",
                    pe.intervals,
                    pe.intervals / 2,
                    num(pe.period),
                    num(pe.error)
                ),
                description: Some(
                    "λ_min(∫₀ᵀ Y_dᵀY_d dt): persistency of excitation of the desired regressor (units of Y² · s)"
                        .into(),
                ),
            },
        );
        let converge = if pe.lambda_min > 100.0 * pe.error && pe.lambda_min > 1e-9 * pe.trace {
            format!(
                "**Parameter convergence: expected.** Y_d is persistently exciting over one period \
                 (λ_min(∫Y_dᵀY_d) = {} ≫ quadrature error {}), so θ̂ → θ in addition to e → 0.",
                num(pe.lambda_min),
                num(pe.error)
            )
        } else {
            format!(
                "**Parameter convergence: not expected.** λ_min(∫Y_dᵀY_d) = {} is not clearly above zero \
                 (quadrature error {}, trace {}): the trajectory does not excite every parameter \
                 direction, so θ̂ need not converge to θ (tracking still converges).",
                num(pe.lambda_min),
                num(pe.error),
                num(pe.trace)
            )
        };
        out.certificates = format!(
            "The Lyapunov function V = ½rᵀM(q)r + ½θ̃ᵀΓ⁻¹θ̃ is positive definite since μ1 > 0 (certified) \
             and Γ ≻ 0; V̇ = −rᵀK_v r ≤ −{}‖r‖². No LMI is needed: the conditions are the signs of \
             the gains.\n\n{converge}",
            num(gains.diagonal("kv").iter().copied().fold(f64::INFINITY, f64::min))
        );
        out
    }
}

/// The excitation of the desired regressor over one period.
pub struct Excitation {
    /// λ_min(∫₀ᵀ Y_dᵀY_d dt).
    pub lambda_min: f64,
    /// trace of the same matrix.
    pub trace: f64,
    /// |λ_min(m intervals) − λ_min(m/2 intervals)|.
    pub error: f64,
    /// Intervals of the finer rule.
    pub intervals: usize,
    /// The period, s.
    pub period: f64,
}

/// λ_min(∫₀ᵀ Y_dᵀY_d dt) by the composite Simpson rule on the symbolic regressor.
pub fn excitation(ctx: &Context<'_>, traj: &Trajectory) -> Excitation {
    let d = ctx.dynamics;
    let (n, p) = (d.n, d.p);
    let period = traj.period().unwrap_or(1.0);
    let gram = |m: usize| -> DMatrix<f64> {
        let h = period / m as f64;
        let mut acc = DMatrix::zeros(p, p);
        for k in 0..=m {
            let t = k as f64 * h;
            let w = if k == 0 || k == m {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let mut env = Env::zeros(n, p);
            for i in 0..n {
                let [q, qd, qdd, _, _] = traj.joint(i, t);
                env.q[i] = q;
                env.qd[i] = qd;
                env.qdd[i] = qdd;
            }
            let y = d.graph.eval_all(&d.regressor, &env);
            let y = DMatrix::from_row_slice(n, p, &y);
            acc += y.transpose() * y * (w * h / 3.0);
        }
        acc
    };
    let m = 400;
    let fine = gram(m);
    let coarse = gram(m / 2);
    let lf = fine.symmetric_eigenvalues().min();
    let lc = coarse.symmetric_eigenvalues().min();
    Excitation {
        lambda_min: lf,
        trace: fine.trace(),
        error: (lf - lc).abs(),
        intervals: m,
        period,
    }
}

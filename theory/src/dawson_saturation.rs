//! The saturation-type robust controller with a quadratic bounding function of Dawson, Qu, Lewis
//! and Dorsey (1990) (Lewis et al., Theorem 5.3-5; reconstructed):
//! τ = M̂(q)(q̈_d + K_v ė + K_p e + v_R) + N̂(q, q̇), w = BᵀPx (AᵀP + PA = −Q, here Q = I),
//! v_R = ρ w/‖w‖ (‖w‖ > ε), ρ w/ε (‖w‖ ≤ ε), ρ(x) = γ₀ + γ₁‖x‖ + γ₂‖x‖² with user-chosen γᵢ.
//!
//! The theorem checked here is armgen's (see `docs/controllers/dawson-saturation.md`): with
//! η = M⁻¹(ΔM a_cmd + ΔN + τ_d), the certified bounds give
//! ‖η‖ ≤ β‖v_R‖ + β‖K‖‖x‖ + d0 + d_τ + d1‖x‖ + d2‖x‖², ‖v_R‖ ≤ ρ, so ‖η‖ ≤ ρ(x) whenever the γ's
//! dominate coefficientwise: γ₀(1 − β) ≥ d0 + d_τ, γ₁(1 − β) ≥ d1 + β‖K‖, γ₂(1 − β) ≥ d2. Then
//! 2wᵀ(η − v_R) ≤ ρε/2 and V̇ ≤ −λ_min(Q)‖x‖² + (ε/2)(γ₀ + γ₁‖x‖ + γ₂‖x‖²): if εγ₂/2 < λ_min(Q),
//! x is uniformly ultimately bounded, globally over the region where the bounds hold.

use super::common::{self, num};
use super::model_error::{self, error_terms, theta_box, Terms};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The Dawson et al. saturation theory.
pub struct DawsonSaturation;

const SOURCE: &str =
    "derived by armgen after Dawson, Qu, Lewis, Dorsey (1990); Lewis et al. (2004) \
                      Theorem 5.3-5 (reconstructed)";

/// Relative safety on floating-point eigenvalues (lower ends shrunk, upper ends grown).
const EIG_SAFETY: f64 = 1e-9;

/// The model error of the simulated plant (and of the example `theta_error`), relative.
pub const SCENARIO_EPS: f64 = 0.02;

/// Amplitude of the simulated disturbance τ_d,i = d sin(3t + i), N·m.
pub const DIST: f64 = 0.2;

/// P of AᵀP + PA = −I for A = [[0, I], [−K_p, −K_v]], diagonal gains, closed form per joint:
/// [[k_v/(2k_p) + (1 + k_p)/(2k_v), 1/(2k_p)], [1/(2k_p), (1 + k_p)/(2k_p k_v)]] (x = [e; ė]).
pub fn closed_form_p(kp: &[f64], kv: &[f64]) -> DMatrix<f64> {
    let n = kp.len();
    let mut p = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        let (k, v) = (kp[i], kv[i]);
        let p2 = 0.5 / k;
        let p3 = (1.0 + k) * 0.5 / (k * v);
        p[(i, i)] = v * p2 + k * p3;
        p[(i, n + i)] = p2;
        p[(n + i, i)] = p2;
        p[(n + i, n + i)] = p3;
    }
    p
}

/// ‖K‖₂ of K = [K_p, K_v] for diagonal gains: max over joints of √(k_p² + k_v²).
pub fn k_norm(kp: &[f64], kv: &[f64]) -> f64 {
    kp.iter()
        .zip(kv)
        .map(|(p, v)| (p * p + v * v).sqrt())
        .fold(0.0, f64::max)
}

/// The numbers of the theorem for one gain set.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// P (closed form, re-checked).
    pub p: DMatrix<f64>,
    /// λ_min(−(AᵀP + PA)) from the full matrices (rounded down): the decrease rate.
    pub q_min: f64,
    /// λ_min(P), λ_max(P) (rounded outwards).
    pub p_eigs: [f64; 2],
    /// λ_max of the e- and ė-blocks of P⁻¹ (rounded up).
    pub pinv_blocks: [f64; 2],
    /// γ₀, γ₁, γ₂.
    pub gamma: [f64; 3],
    /// ε.
    pub eps: f64,
    /// Radius outside which V̇ < 0: the positive root of (λ − εγ₂/2)r² − (εγ₁/2)r − εγ₀/2.
    pub r_star: f64,
    /// The ultimate level V ≤ λ_max(P) r*².
    pub v_ultimate: f64,
    /// Ultimate bound of ‖e‖: √(λ_max(P) r*² λ_max((P⁻¹)_ee)), rad.
    pub e_ultimate: f64,
}

impl Analysis {
    /// V = xᵀPx.
    pub fn v(&self, x: &[f64]) -> f64 {
        let x = nalgebra::DVector::from_column_slice(x);
        (x.transpose() * &self.p * &x)[(0, 0)]
    }

    /// The theorem's bound on V̇ at ‖x‖ = `s`: −λ_min(Q)s² + (ε/2)(γ₀ + γ₁s + γ₂s²).
    pub fn vdot_bound(&self, s: f64) -> f64 {
        let [g0, g1, g2] = self.gamma;
        -self.q_min * s * s + 0.5 * self.eps * (g0 + g1 * s + g2 * s * s)
    }

    /// The bound on sup_t ‖e(t)‖ from V(x(0)) = `v0`: √(max(V0, V_ult) λ_max((P⁻¹)_ee)).
    pub fn e_sup(&self, v0: f64) -> f64 {
        (v0.max(self.v_ultimate) * self.pinv_blocks[0]).sqrt()
    }
}

/// The analysis for diagonal gains K_p, K_v, the bounding function's γ and the layer ε; `None` if
/// P or the decrease is not certified positive, or εγ₂/2 ≥ λ_min(Q).
pub fn analyse(kp: &[f64], kv: &[f64], gamma: [f64; 3], eps: f64) -> Option<Analysis> {
    let n = kp.len();
    let a = common::pd_error_system(kp, kv);
    let p = closed_form_p(kp, kv);
    let q = -(a.transpose() * &p + &p * &a);
    let q = (&q + q.transpose()) * 0.5;
    let q_min = q.symmetric_eigenvalues().min() * (1.0 - EIG_SAFETY) - 1e-14 * q.norm();
    let pe = p.symmetric_eigenvalues();
    let p_eigs = [pe.min() * (1.0 - EIG_SAFETY), pe.max() * (1.0 + EIG_SAFETY)];
    if !(q_min > 0.0 && p_eigs[0] > 0.0) {
        return None;
    }
    let pinv = p.clone().try_inverse()?;
    let blk = |o: usize| {
        let b = pinv.view((o, o), (n, n)).clone_owned();
        ((&b + b.transpose()) * 0.5).symmetric_eigenvalues().max() * (1.0 + EIG_SAFETY)
    };
    let pinv_blocks = [blk(0), blk(n)];
    let a2 = q_min - 0.5 * eps * gamma[2];
    if a2 <= 0.0 {
        return None;
    }
    let (b1, c0) = (0.5 * eps * gamma[1], 0.5 * eps * gamma[0]);
    let r_star = (b1 + (b1 * b1 + 4.0 * a2 * c0).sqrt()) / (2.0 * a2) * (1.0 + 1e-12);
    let v_ultimate = p_eigs[1] * r_star * r_star;
    Some(Analysis {
        q_min,
        p_eigs,
        pinv_blocks,
        gamma,
        eps,
        r_star,
        v_ultimate,
        e_ultimate: (v_ultimate * pinv_blocks[0]).sqrt(),
        p,
    })
}

/// ‖τ_d‖₂ bound of a scenario's disturbance (amplitudes, rounded up).
pub fn disturbance_bound(sc: &Scenario) -> f64 {
    sc.disturbance.iter().map(|x| x * x).sum::<f64>().sqrt() * (1.0 + 1e-12)
}

/// The γ each coefficient condition needs: [(d0 + d_τ), (d1 + β‖K‖), d2]/(1 − β).
pub fn gamma_required(t: &Terms, d_tau: f64, k_norm: f64) -> [f64; 3] {
    let s = 1.0 - t.beta;
    [
        (t.d[0] + d_tau) / s,
        (t.d[1] + t.beta * k_norm) / s,
        t.d[2] / s,
    ]
}

/// The analysis of the report for these gains (recomputes the bounds only for the γ conditions'
/// callers; the analysis itself depends on the gains alone).
pub fn analysis(gains: &Gains) -> Option<Analysis> {
    analyse(
        &gains.diagonal("kp"),
        &gains.diagonal("kv"),
        [
            gains.scalar("gamma0"),
            gains.scalar("gamma1"),
            gains.scalar("gamma2"),
        ],
        gains.scalar("eps"),
    )
}

impl Theory for DawsonSaturation {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("dawson-saturation").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Saturation-type robust control with a quadratic bounding function: uniform ultimate boundedness with an explicit bound"
                .into(),
            statement: "With τ = M̂(q)(q̈_d + K_v ė + K_p e + v_R) + N̂(q, q̇) (the model at θ̂), the plant at any \
                        θ ∈ Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} and a disturbance ‖τ_d‖ ≤ d̄, x = [e; ė] obeys \
                        ẋ = Ax + B(η − v_R), η = M⁻¹(ΔM a_cmd + ΔN + τ_d), a_cmd = q̈_d + Kx + v_R. With P from \
                        AᵀP + PA = −Q (Q = I, closed form), w = BᵀPx, v_R = ρw/‖w‖ (‖w‖ > ε), ρw/ε (‖w‖ ≤ ε), \
                        ρ = γ₀ + γ₁‖x‖ + γ₂‖x‖²: the certified bounds give ‖η‖ ≤ β‖v_R‖ + β‖K‖‖x‖ + d0 + d_τ + \
                        d1‖x‖ + d2‖x‖² (d_τ = d̄/μ1), and ‖v_R‖ ≤ ρ. If γ₀(1 − β) ≥ d0 + d_τ, \
                        γ₁(1 − β) ≥ d1 + β‖K‖ and γ₂(1 − β) ≥ d2, then ‖η‖ ≤ ρ, 2wᵀ(η − v_R) ≤ ρε/2 and \
                        V = xᵀPx has V̇ ≤ −λ_min(Q)‖x‖² + (ε/2)(γ₀ + γ₁‖x‖ + γ₂‖x‖²). If εγ₂/2 < λ_min(Q), \
                        V̇ < 0 for ‖x‖ > r*, the positive root of (λ_min(Q) − εγ₂/2)r² − (εγ₁/2)r − εγ₀/2, and \
                        x is uniformly ultimately bounded from every x(0) for which the invariant set stays in \
                        the region of the bounds (checked): ‖e‖ ≤ r*√(λ_max(P) λ_max((P⁻¹)_ee)) after a \
                        finite time; for x(0) = 0 this bound holds for all t (the role of (5.3.15), whose \
                        book form was not recovered). [Derived by armgen after Dawson et al. (1990).]"
                .into(),
            source: "Dawson, Qu, Lewis, Dorsey (1990), \"Robust control for the tracking of robot motion\", \
                     Int. J. Control 52(3); Lewis, Dawson, Abdallah (2004), Theorem 5.3-5 (reconstructed; \
                     (5.3.15) not recovered)"
                .into(),
            derivation_link: "../../../docs/controllers/dawson-saturation.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "A bounded disturbance τ_d (M q̈ + N + τ_d = τ) with ‖τ_d‖ ≤ d̄, d̄ the norm of the scenario's \
             amplitudes."
                .into(),
            "q, q̇ measured; q_d with bounded q̇_d, q̈_d (V_M, Q_M from the trajectory).".into(),
            "The bounds hold on the region: q in its box, q̇ in the speed box (checked along the \
             invariant set from x(0))."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(100.0)),
            ("kv", GainValue::Scalar(20.0)),
            ("gamma0", GainValue::Scalar(DEFAULT_GAMMA[0])),
            ("gamma1", GainValue::Scalar(DEFAULT_GAMMA[1])),
            ("gamma2", GainValue::Scalar(DEFAULT_GAMMA[2])),
            ("eps", GainValue::Scalar(DEFAULT_EPS)),
            ("theta_error", GainValue::Scalar(SCENARIO_EPS)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let theta_hat = arm.theta_nominal();
        let theta_plant: Vec<f64> = theta_box(arm, &theta_hat, SCENARIO_EPS)
            .iter()
            .map(|iv| iv.hi())
            .collect();
        Scenario {
            duration: 10.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0: (0..n).map(|i| traj.joint(i, 0.0)[0] - 0.1).collect(),
            qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
            theta_plant,
            theta_hat,
            disturbance: vec![DIST; n],
            disturbance_freq: 3.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ the \
                 controller uses (a corner of Θ for ε_θ = {}), and the disturbance τ_d,i = {} sin(3t + i) \
                 N·m. Desired trajectory {}; q(0) = q_d(0) − 0.1 rad per joint, q̇(0) = q̇_d(0). Command held over each control period.",
                arm.name,
                num(100.0 * SCENARIO_EPS),
                num(SCENARIO_EPS),
                num(DIST),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
            needs("beta_hat", "β̂ = sup"),
            needs("gamma0", "γ₀(1 − β) ≥"),
            needs("gamma1", "γ₁(1 − β) ≥"),
            needs("gamma2", "γ₂(1 − β) ≥"),
            needs("uub", "εγ₂/2 <"),
            needs("speed_room", "sup ‖ė‖ on the invariant set"),
            needs(
                "lyapunov",
                "Lyapunov equation AᵀP + PA = −Q of the nominal error loop",
            ),
        ];
        if !common::every_box_full_turn(arm) {
            c.push(needs("containment", "sup ‖e‖ on the invariant set"));
        }
        c
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let sc = self.scenario(ctx.arm);
        let kp = gains.diagonal("kp");
        let kv = gains.diagonal("kv");
        let gamma = [
            gains.scalar("gamma0"),
            gains.scalar("gamma1"),
            gains.scalar("gamma2"),
        ];
        let eps = gains.scalar("eps");
        let eps_theta = gains.scalar("theta_error");

        // The Lyapunov equation AᵀP + PA = −I: the solver's certificate, compared with the closed form.
        let a = common::pd_error_system(&kp, &kv);
        let (entry, ps) = common::lyapunov(
            "Lyapunov equation AᵀP + PA = −Q of the nominal error loop, Q = I",
            &a,
            &DMatrix::identity(2 * n, 2 * n),
        );
        // A is Hurwitz iff k_p, k_v > 0 (checked on their own); k_v, the damping, is named.
        out.lmis.push(entry.decided_by("kv"));
        let pc = closed_form_p(&kp, &kv);
        let compare = ps.map_or(String::new(), |ps| {
            format!(
                "The Lyapunov solver's P agrees with the closed form (per joint [[k_v/(2k_p) + (1 + k_p)/(2k_v), \
                 1/(2k_p)], [1/(2k_p), (1 + k_p)/(2k_p k_v)]]): ‖P_solver − P_closed‖_F/‖P_closed‖_F = {}.\n\n",
                num((&ps - &pc).norm() / pc.norm())
            )
        });

        let (mb, t) = match error_terms(ctx, &sc, eps_theta) {
            Ok(x) => x,
            Err(e) => {
                out.conditions
                    .push(model_error::bounds_unavailable(SOURCE, &e));
                return out;
            }
        };
        model_error::report(
            &mut out,
            &mb,
            SOURCE,
            "the model's inertia error is invertible: β finite",
        );
        if !(t.bh < 1.0 && t.d.iter().all(|x| x.is_finite()) && t.minv.is_finite()) {
            out.certificates = format!("{compare}β̂ ≥ 1 or an unbounded constant: no bound on η.");
            return out;
        }
        let d_bar = disturbance_bound(&sc);
        let d_tau = d_bar * t.minv * (1.0 + 1e-12);
        let kn = k_norm(&kp, &kv);
        let req = gamma_required(&t, d_tau, kn);
        let s = 1.0 - t.beta;
        out.conditions.push(common::exact(
            "γ₀(1 − β) ≥ d0 + d_τ (the constant term of ρ dominates the model and disturbance terms)",
            SOURCE,
            gamma[0] * s,
            Relation::Ge,
            t.d[0] + d_tau,
        ).decided_by("gamma0"));
        out.conditions.push(common::exact(
            "γ₁(1 − β) ≥ d1 + β‖K‖ (the linear term of ρ dominates the speed and servo-gain terms)",
            SOURCE,
            gamma[1] * s,
            Relation::Ge,
            t.d[1] + t.beta * kn,
        ).decided_by("gamma1"));
        out.conditions.push(
            common::exact(
                "γ₂(1 − β) ≥ d2 (the quadratic term of ρ dominates the Coriolis term)",
                SOURCE,
                gamma[2] * s,
                Relation::Ge,
                t.d[2],
            )
            .decided_by("gamma2"),
        );
        let Some(an) = analyse(&kp, &kv, gamma, eps) else {
            let q_min = {
                let q = -(a.transpose() * &pc + &pc * &a);
                q.symmetric_eigenvalues().min()
            };
            out.conditions.push(
                common::exact(
                    "εγ₂/2 < λ_min(Q) (the boundary layer's quadratic leak is dominated: UUB)",
                    SOURCE,
                    0.5 * eps * gamma[2],
                    Relation::Lt,
                    q_min,
                )
                .decided_by("eps"),
            );
            out.certificates = format!(
                "{compare}No ultimate bound: εγ₂/2 = {} is not below λ_min(Q) = {} (or P is not \
                 positive definite); reduce ε or γ₂.",
                num(0.5 * eps * gamma[2]),
                num(q_min)
            );
            return out;
        };
        out.conditions.push(
            common::exact(
                "εγ₂/2 < λ_min(Q) (the boundary layer's quadratic leak is dominated: UUB)",
                SOURCE,
                0.5 * eps * gamma[2],
                Relation::Lt,
                an.q_min,
            )
            .decided_by("eps"),
        );
        // The invariant set's size below scales with the boundary layer ε (V_ultimate ∝ ε), the
        // gain a user shrinks; γ and K enter too.
        let x0 = common::initial_error(&sc);
        let v0 = an.v(&x0);
        let vc = v0.max(an.v_ultimate);
        let ed_sup = (vc * an.pinv_blocks[1]).sqrt();
        let speed_room = common::speed_room(ctx.arm, &sc.trajectory);
        out.conditions.push(common::exact(
            "sup ‖ė‖ on the invariant set ≤ room of q̇_d in the speed box (the bounds stay valid)",
            SOURCE,
            ed_sup,
            Relation::Le,
            speed_room,
        ).decided_by("eps"));
        let e_sup = an.e_sup(v0);
        let full_turn = common::every_box_full_turn(ctx.arm);
        if !full_turn {
            out.conditions.push(
                common::exact(
                    "sup ‖e‖ on the invariant set ≤ room of q_d in the q box",
                    SOURCE,
                    e_sup,
                    Relation::Le,
                    common::trajectory_room(ctx.arm, &sc.trajectory),
                )
                .decided_by("eps"),
            );
        }
        // Where the γ's come from: the book's claim that ρ does not involve the servo gains holds
        // for γ₀, γ₂ but not γ₁ (β‖K‖ is the model error of the servo term).
        out.certificates = format!(
            "{compare}Model error over Θ (ε_θ = {}): β̂ ≤ {}, β ≤ {}, 1/μ1 ≤ {}; trajectory V_M = {}, Q_M = {}; \
             disturbance ‖τ_d‖ ≤ {} N·m, d_τ = {}. ‖η‖ ≤ β‖v_R‖ + β‖K‖‖x‖ + {} + {} + {}‖x‖ + {}‖x‖² \
             (‖K‖ = {}).\n\n\
             Required γ (coefficientwise, divided by 1 − β): γ₀ ≥ {}, γ₁ ≥ {} (of which β‖K‖/(1 − β) = {} \
             from the servo gains), γ₂ ≥ {}; given γ = [{}, {}, {}].\n\n\
             P (closed form, re-checked): λ(P) ∈ [{}, {}], λ_min(Q) = {}; V̇ ≤ −{}‖x‖² + ({}/2)(γ₀ + γ₁‖x‖ + γ₂‖x‖²) \
             < 0 for ‖x‖ > r* = {}. **Ultimate bound: ‖e‖ ≤ {} rad** (‖x‖ ≤ {}); from x(0) (V(x(0)) = {}): \
             sup_t ‖e‖ ≤ {}, sup_t ‖ė‖ ≤ {}. For x(0) = 0 the ultimate bound holds for all t.",
            num(eps_theta),
            num(t.bh),
            num(t.beta),
            num(t.minv),
            num(t.vm),
            num(t.qm),
            num(d_bar),
            num(d_tau),
            num(t.d[0]),
            num(d_tau),
            num(t.d[1]),
            num(t.d[2]),
            num(kn),
            num(req[0]),
            num(req[1]),
            num(t.beta * kn / s),
            num(req[2]),
            num(gamma[0]),
            num(gamma[1]),
            num(gamma[2]),
            num(an.p_eigs[0]),
            num(an.p_eigs[1]),
            num(an.q_min),
            num(an.q_min),
            num(eps),
            num(an.r_star),
            num(an.e_ultimate),
            num((an.v_ultimate / an.p_eigs[0]).sqrt()),
            num(v0),
            num(e_sup),
            num(ed_sup)
        );
        out.claims = vec![
            Claim::sup("sup ‖e‖ on the invariant set from x(0)", Signal::E, e_sup),
            Claim::sup("sup ‖ė‖ on the invariant set from x(0)", Signal::Ed, ed_sup),
            Claim::ultimate("ultimate bound on ‖e‖", Signal::E, an.e_ultimate),
        ];
        out
    }
}

/// The example γ (rad/s², rad/s² per ‖x‖, per ‖x‖²) for K_p = 100, K_v = 20: on two_link at
/// ε_θ = 2 % with the scenario's disturbance the conditions need about [7.4, 11.5, 0.12] (see the
/// report); these leave a margin of 20 % or more.
const DEFAULT_GAMMA: [f64; 3] = [9.0, 14.0, 0.5];

/// The example boundary layer: inside it v_R is the linear gain ρ/ε on w ≈ e/(2k_p) + ė/(2k_v),
/// ≈ 600 1/s on ė, which the 0.5 ms RK4 step resolves (|λ|dt ≈ 0.3).
const DEFAULT_EPS: f64 = 4e-4;

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form P solves AᵀP + PA = −I (and agrees with the general Lyapunov solver).
    #[test]
    fn closed_form_solves_lyapunov() {
        let (kp, kv) = (vec![100.0, 30.0], vec![20.0, 7.0]);
        let a = common::pd_error_system(&kp, &kv);
        let p = closed_form_p(&kp, &kv);
        let r = a.transpose() * &p + &p * &a + DMatrix::identity(4, 4);
        assert!(r.norm() < 1e-12 * p.norm(), "{r}");
        let d =
            armgen_certify::lmi::lyapunov::lyapunov_direct(&a, &DMatrix::identity(4, 4)).unwrap();
        let ps = DMatrix::from_fn(4, 4, |i, j| d.p[i][j]);
        assert!((&ps - &p).norm() < 1e-9 * p.norm());
        assert!((k_norm(&kp, &kv) - (100f64.powi(2) + 400.0).sqrt()).abs() < 1e-12);
    }

    /// r* is the root of the quadratic, V̇-bound vanishes there, and εγ₂/2 ≥ λ_min(Q) gives none.
    #[test]
    fn ultimate_radius() {
        let an = analyse(&[100.0, 100.0], &[20.0, 20.0], [3.0, 5.0, 2.0], 0.01).unwrap();
        assert!((an.q_min - 1.0).abs() < 1e-6);
        assert!(an.vdot_bound(an.r_star).abs() < 1e-9);
        assert!(an.vdot_bound(1.01 * an.r_star) < 0.0);
        // Small ε: r* ≈ √(εγ₀/2).
        let small = analyse(&[100.0, 100.0], &[20.0, 20.0], [3.0, 5.0, 2.0], 1e-8).unwrap();
        assert!((small.r_star / (0.5e-8 * 3.0f64).sqrt() - 1.0).abs() < 1e-2);
        assert!(analyse(&[100.0], &[20.0], [3.0, 5.0, 2.0], 1.0).is_none());
    }
}

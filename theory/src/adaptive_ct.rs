//! The adaptive computed-torque controller of Craig, Hsu & Sastry (1987), Lewis et al. §6.2,
//! with parameter projection onto the description's parameter box:
//! τ = M(q, θ̂)(q̈_d + K_v ė + K_p e) + N(q, q̇, θ̂) gives ë + K_v ė + K_p e = M̂⁻¹ W(q, q̇, q̈) θ̃;
//! with E₁ = ė + Ψe and θ̂̇ = Proj(Γ Wᵀ M̂⁻¹ E₁), V = Σᵢ xᵢᵀPᵢxᵢ + θ̃ᵀΓ⁻¹θ̃ (xᵢ = [eᵢ, ėᵢ]) gives
//! V̇ ≤ −xᵀQx when each (s + ψᵢ)/(s² + k_v,i s + k_p,i) is SPR (⟺ 0 < ψᵢ < k_v,i), with the KYP
//! matrix Pᵢ = [[k_p,i + ψᵢk_v,i, ψᵢ], [ψᵢ, 1]] and Q = diag(2ψᵢk_p,i, 2(k_v,i − ψᵢ)).
//! The projection needs M(θ̂) ≻ 0 on the whole box: certified as μ1 > 0 over θ's range.

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{LmiEntry, LmiKind, Relation, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_certify::lmi::linalg::rows;
use armgen_certify::lmi::spr::certify_spr;
use armgen_certify::lmi::statespace::StateSpace;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The adaptive computed-torque theory.
pub struct AdaptiveCt;

const SOURCE: &str =
    "Craig, Hsu & Sastry (1987); Lewis et al. (2004) §6.2; SPR/projection form derived by armgen";

/// Name of the lower SPR condition.
pub const SPR_LOW: &str = "min_i ψ_i > 0 (SPR of (s + ψ_i)/(s² + k_v,i s + k_p,i), lower end)";
/// Name of the upper SPR condition.
pub const SPR_HIGH: &str =
    "min_i (k_v,i − ψ_i) > 0 (SPR of (s + ψ_i)/(s² + k_v,i s + k_p,i), upper end)";
/// Name of the projection condition.
pub const PROJ_CONDITION: &str =
    "μ1 > 0 over the parameter box (M(θ̂) ≻ 0 for every θ̂ the projection allows)";

/// The per-joint KYP matrix Pᵢ = [[k_p + ψk_v, ψ], [ψ, 1]] (rows), exact.
pub fn kyp_p(kp: f64, kv: f64, psi: f64) -> [[f64; 2]; 2] {
    [[kp + psi * kv, psi], [psi, 1.0]]
}

/// The per-joint decrease matrix Q = diag(2ψk_p, 2(k_v − ψ)) of −(AᵀP + PA) at [`kyp_p`].
pub fn kyp_q(kp: f64, kv: f64, psi: f64) -> [f64; 2] {
    [2.0 * psi * kp, 2.0 * (kv - psi)]
}

/// The error filter E₁ = [Ψ I] x over ẋ = A x + B w, x = [e; ė] (2n states, n inputs).
pub fn filter_system(kp: &[f64], kv: &[f64], psi: &[f64]) -> Option<StateSpace> {
    let n = kp.len();
    let a = common::pd_error_system(kp, kv);
    let b = DMatrix::from_fn(2 * n, n, |i, j| if i == n + j { 1.0 } else { 0.0 });
    let c = DMatrix::from_fn(n, 2 * n, |i, j| {
        if j == i {
            psi[i]
        } else if j == n + i {
            1.0
        } else {
            0.0
        }
    });
    StateSpace::new(a, b, c, DMatrix::zeros(n, n)).ok()
}

impl Theory for AdaptiveCt {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("adaptive-ct").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Adaptive computed torque with parameter projection: asymptotic tracking, bounded estimates"
                .into(),
            statement: "With e = q_d − q, τ = M(q, θ̂)(q̈_d + K_v ė + K_p e) + N(q, q̇, θ̂) the error obeys \
                        ë + K_v ė + K_p e = M̂⁻¹W(q, q̇, q̈)θ̃ (θ̃ = θ − θ̂, W the regressor). With \
                        E₁ = ė + Ψe and θ̂̇ = Proj_box(Γ Wᵀ M̂⁻¹ E₁) (Γ diagonal, projection onto the \
                        parameter box, which contains θ), if every (s + ψ_i)/(s² + k_v,i s + k_p,i) is SPR \
                        (⟺ 0 < ψ_i < k_v,i for k_p,i > 0; KYP matrix P_i = [[k_p,i + ψ_i k_v,i, ψ_i], \
                        [ψ_i, 1]], P_i b = c_iᵀ) and M(θ̂) ≻ 0 on the whole box, then \
                        V = Σ_i x_iᵀP_i x_i + θ̃ᵀΓ⁻¹θ̃ gives V̇ ≤ −Σ_i [2ψ_i k_p,i e_i² + 2(k_v,i − ψ_i)ė_i²] \
                        (the projection only removes terms of the right sign), so x = (e, ė) ∈ L2 ∩ L∞, \
                        θ̂ stays in the box, and e, ė → 0 (Barbalat). This assumes the exact q̈ in W; the \
                        generated controller uses the backward difference of q̇ over its sample period, \
                        which adds −2E₁ᵀM̂⁻¹(M(θ) − M(θ̂))(q̈̂ − q̈) to V̇ (see the certificates)."
                .into(),
            source: "Craig, Hsu & Sastry (1987), Int. J. Robotics Research 6(2); Lewis, Dawson, Abdallah \
                     (2004), §6.2 (controller and SPR update); the projection, the certified box condition \
                     and the q̈-difference perturbation bound are derived by armgen"
                .into(),
            derivation_link: "../../../docs/controllers/adaptive-ct.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant is the arm's model with θ unknown, constant and inside the description's \
             parameter box [θ_min, θ_max]; θ̂(0) is in the box."
                .into(),
            "q, q̇ are measured; q̈ is required by the adaptation law. The theorem assumes it exact; \
             the generated controller uses q̈̂ = (q̇(t) − q̇(t − dt))/dt, so the certified conclusion is \
             the one for exact q̈ and the difference error is a perturbation, quantified below."
                .into(),
            "M(q, θ) is positive definite for every θ in the box and every q in the region \
             (certified as μ1 > 0 over the box), so M̂ = M(q, θ̂) is invertible whatever the \
             projected estimate is."
                .into(),
            "q_d, q̇_d, q̈_d are bounded; no disturbance (the theorem does not cover one).".into(),
        ]
    }

    fn default_gains(&self, arm: &Arm) -> GainInput {
        let gamma = if arm.dof() <= 2 {
            GainValue::Scalar(GAMMA)
        } else {
            GainValue::Vector(
                common::parameter_scale(arm)
                    .iter()
                    .map(|p| GAMMA * p)
                    .collect(),
            )
        };
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(100.0)),
            ("kv", GainValue::Scalar(20.0)),
            ("psi", GainValue::Scalar(10.0)),
            ("gamma", gamma),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0]).collect();
        let theta = arm.theta_nominal();
        let theta_hat: Vec<f64> = arm.params.iter().map(|p| p.min).collect();
        let off: Vec<String> = arm
            .params
            .iter()
            .map(|p| {
                format!(
                    "{} {} (true {}, {} %)",
                    p.name,
                    num(p.min),
                    num(p.nominal),
                    num(
                        ((p.min - p.nominal) / p.nominal.abs().max(f64::MIN_POSITIVE) * 100.0)
                            .round()
                    )
                )
            })
            .collect();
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
                 θ̂(0) = θ_min, the bottom of every parameter range ({}), and adapts with projection \
                 onto the box. q̈ for the update law: backward difference of q̇ over the 1 ms sample \
                 period. Desired trajectory {}; q(0) = q_d(0), q̇(0) = 0. Command held over each control period, θ̂ updated by the explicit Euler rule and clamped to the box.",
                arm.name,
                off.join(", "),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![
            needs("mu1", "μ1 > 0"),
            needs("spr", "SPR of"),
            needs("lyapunov", "Lyapunov P:"),
        ]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let (mut mu, mub) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 3", &mut out.bounds);
        mu.name = PROJ_CONDITION.into();
        out.conditions.push(mu);
        let kp = gains.diagonal("kp");
        let kv = gains.diagonal("kv");
        let psi = gains.diagonal("psi");
        let low = psi.iter().copied().fold(f64::INFINITY, f64::min);
        let high = kv
            .iter()
            .zip(&psi)
            .map(|(v, p)| v - p)
            .fold(f64::INFINITY, f64::min);
        // ψ, the filter's zero, is what a user moves into (0, k_v) (k_v also sets the servo).
        out.conditions
            .push(common::exact(SPR_LOW, SOURCE, low, Relation::Gt, 0.0).decided_by("psi"));
        out.conditions
            .push(common::exact(SPR_HIGH, SOURCE, high, Relation::Gt, 0.0).decided_by("psi"));

        // KYP certificate per distinct joint filter (the filter is diagonal, so it is SPR iff every
        // diagonal entry is; per-joint 2-state LMIs are also better conditioned than one 2n-state
        // LMI).
        let mut groups: Vec<((f64, f64, f64), Vec<usize>)> = Vec::new();
        for i in 0..n {
            let key = (kp[i], kv[i], psi[i]);
            match groups.iter_mut().find(|(k, _)| *k == key) {
                Some((_, js)) => js.push(i + 1),
                None => groups.push((key, vec![i + 1])),
            }
        }
        let mut spr_ok = true;
        for ((p_, v_, s_), joints) in &groups {
            let name = format!(
                "SPR of (s + ψ)/(s² + k_v s + k_p), ψ = {}, k_v = {}, k_p = {} (joints {:?}; KYP, D = 0)",
                num(*s_),
                num(*v_),
                num(*p_),
                joints
            );
            match filter_system(&[*p_], &[*v_], &[*s_]) {
                Some(sys) => {
                    let entry = spr_entry(&name, &sys);
                    spr_ok &= entry.verdict == Verdict::Pass;
                    out.lmis.push(entry.decided_by("psi"));
                }
                None => {
                    spr_ok = false;
                    out.lmis.push(LmiEntry {
                        id: None,
                        role: crate::checks::Role::Check,
                        gain: Some("psi".into()),
                        name,
                        kind: LmiKind::Spr,
                        a: None,
                        b: None,
                        c: None,
                        d: None,
                        p: None,
                        value: None,
                        verdict: Verdict::Inconclusive,
                        min_eig: None,
                        tolerance: None,
                        note: Some("the filter's realisation has non-finite entries".into()),
                    });
                }
            }
        }
        // The Lyapunov matrix of the theorem, by LMI, with the Q the KYP choice gives.
        let a = common::pd_error_system(&kp, &kv);
        let q_ok = low > 0.0 && high > 0.0;
        let q = if q_ok {
            DMatrix::from_fn(2 * n, 2 * n, |i, j| {
                if i != j {
                    0.0
                } else if i < n {
                    kyp_q(kp[i], kv[i], psi[i])[0]
                } else {
                    kyp_q(kp[i - n], kv[i - n], psi[i - n])[1]
                }
            })
        } else {
            DMatrix::identity(2 * n, 2 * n)
        };
        let (entry, p) = common::lyapunov(
            if q_ok {
                "Lyapunov P: AᵀP + PA = −diag(2ψk_p, 2(k_v − ψ))"
            } else {
                "Lyapunov P: AᵀP + PA = −I (ψ outside (0, k_v): no KYP-compatible Q)"
            },
            &a,
            &q,
        );
        // A is Hurwitz iff k_p, k_v > 0 (checked on their own); k_v, the damping, is named.
        out.lmis.push(entry.decided_by("kv"));
        let closed = DMatrix::from_fn(2 * n, 2 * n, |i, j| {
            let (ji, jj) = (i % n, j % n);
            if ji != jj {
                return 0.0;
            }
            let pm = kyp_p(kp[ji], kv[ji], psi[ji]);
            pm[i / n][j / n]
        });
        let dev = p.as_ref().map(|p| (p - &closed).norm() / closed.norm());
        let pb = p.as_ref().map(|p| {
            let b = DMatrix::from_fn(2 * n, n, |i, j| if i == n + j { 1.0 } else { 0.0 });
            let c = DMatrix::from_fn(n, 2 * n, |i, j| {
                if j == i {
                    psi[i]
                } else if j == n + i {
                    1.0
                } else {
                    0.0
                }
            });
            (p * b - c.transpose()).norm()
        });

        let kappa = if q_ok {
            kp.iter()
                .zip(&kv)
                .zip(&psi)
                .flat_map(|((p, v), s)| kyp_q(*p, *v, *s))
                .fold(f64::INFINITY, f64::min)
        } else {
            f64::NAN
        };
        let c_e = psi.iter().map(|p| (1.0 + p * p).sqrt()).fold(0.0, f64::max);
        let pert = match mub {
            Some((mu1, mu2)) if mu1[0] > 0.0 => {
                let a_f = 2.0 * c_e * (mu2[1] - mu1[0]) / mu1[0];
                format!(
                    "**q̈ by differencing.** The update uses q̈̂ = (q̇(t) − q̇(t − dt))/dt. Since \
                     W(q, q̇, a)θ̃ = (M(θ) − M(θ̂))a + (N(θ) − N(θ̂)), the update with q̈̂ instead of q̈ adds \
                     −2E₁ᵀM̂⁻¹(M(θ) − M(θ̂))(q̈̂ − q̈) to V̇. With the certified μ1 ≥ {} and μ2 ≤ {} over the \
                     box (‖M(θ) − M(θ̂)‖ ≤ μ2 − μ1, ‖M̂⁻¹‖ ≤ 1/μ1) and ‖E₁‖ ≤ c_E‖x‖, c_E = max_i √(1 + ψ_i²) = {}: \
                     V̇ ≤ −κ‖x‖² + a‖x‖·δ̄, κ = λ_min(Q) = {}, a = 2c_E(μ2 − μ1)/μ1 = {}, \
                     δ̄ = sup‖q̈̂ − q̈‖. So with differencing the guarantee is no longer e → 0: θ̃ stays \
                     bounded (projection) and the mean of ‖x‖² is ultimately ≤ (a δ̄/κ)² (RMS radius \
                     {}·δ̄); δ̄ is not certified (it depends on the closed loop and on dt, \
                     δ̄ ≈ (dt/2) sup‖q⃛‖ plus the command steps of the zero-order hold); the tests \
                     measure it along the simulated motion. e → 0 is the exact-q̈ limit.",
                    num(mu1[0]),
                    num(mu2[1]),
                    num(c_e),
                    num(kappa),
                    num(a_f),
                    num(a_f / kappa)
                )
            }
            _ => "**q̈ by differencing**: the model bounds are not available, the perturbation is not \
                  quantified."
                .into(),
        };
        out.certificates = if spr_ok && q_ok && p.is_some() {
            format!(
                "The error filter is SPR (KYP certificate above), and the Lyapunov LMI with \
                 Q = diag(2ψ_i k_p,i, 2(k_v,i − ψ_i)) returns P, which agrees with the closed form \
                 P_i = [[k_p,i + ψ_i k_v,i, ψ_i], [ψ_i, 1]] to relative {} and satisfies PB = Cᵀ to {} \
                 (so BᵀPx = E₁ = ė + Ψe: the update law uses the KYP output). With M(θ̂) ≻ 0 on the \
                 box (certified), V = xᵀPx + θ̃ᵀΓ⁻¹θ̃ gives V̇ ≤ −xᵀQx ≤ −{}‖x‖², hence e, ė → 0 and \
                 θ̂ bounded (in the box), for exact q̈.\n\n{pert}",
                num(dev.unwrap_or(f64::NAN)),
                num(pb.unwrap_or(f64::NAN)),
                num(kappa)
            )
        } else {
            format!(
                "The SPR condition or the Lyapunov certificate does not hold: the update law's \
                 cancellation of the cross term 2xᵀPBM̂⁻¹Wθ̃ needs PB = Cᵀ with AᵀP + PA ≺ 0, which \
                 exists only for 0 < ψ_i < k_v,i. No conclusion.\n\n{pert}"
            )
        };
        out
    }
}

/// The adaptation gain of the example (per unit of the largest parameter).
pub const GAMMA: f64 = 2.0;

fn spr_entry(name: &str, sys: &StateSpace) -> LmiEntry {
    match certify_spr(sys) {
        Ok(r) => LmiEntry {
            id: None,
            role: crate::checks::Role::Check,
            gain: None,
            name: name.into(),
            kind: LmiKind::Spr,
            a: Some(rows(&sys.a)),
            b: Some(rows(&sys.b)),
            c: Some(rows(&sys.c)),
            d: Some(rows(&sys.d)),
            p: r.p.clone(),
            value: r.margin,
            verdict: r.verdict,
            min_eig: r.p_eigenvalues.as_ref().and_then(|e| e.first().copied()),
            tolerance: r.equality_residual.map(|(_, tol)| tol),
            note: Some(format!(
                "KYP form {:?}; value = the LMI's common margin t (P ⪰ tI, −(AᵀP + PA) ⪰ tI). {} \
                 Frequency-domain cross-check: {}",
                r.form, r.reason, r.frequency.summary
            )),
        },
        Err(e) => LmiEntry {
            id: None,
            role: crate::checks::Role::Check,
            gain: None,
            name: name.into(),
            kind: LmiKind::Spr,
            a: Some(rows(&sys.a)),
            b: Some(rows(&sys.b)),
            c: Some(rows(&sys.c)),
            d: Some(rows(&sys.d)),
            p: None,
            value: None,
            verdict: Verdict::Inconclusive,
            min_eig: None,
            tolerance: None,
            note: Some(format!("the SPR LMI could not be set up: {e}")),
        },
    }
}

//! Spong's (1992) saturation-type robust controller (Lewis et al., Theorem 5.3-4), in Lewis's
//! sign: r = ė + Λe, Y = Y_sl(q, q̇, q̇_d + Λe, q̈_d + Λė), w = Yᵀr,
//! τ = Y(θ̂ + v) + τ₀ + K_v r, v = ρw/‖w‖ (‖w‖ > ε), (ρ/ε)w (‖w‖ ≤ ε), ‖θ − θ̂‖ ≤ ρ.
//!
//! Closed loop M ṙ + C r + K_v r = Y(θ − θ̂ − v). With x = [e; ė],
//! V = ½rᵀM(q)r + eᵀΛK_v e = xᵀP(q)x and V̇ = −xᵀQx + wᵀ(θ − θ̂ − v) ≤ −xᵀQx + ερ/4,
//! Q = diag(ΛK_vΛ, K_v). The certified μ1, μ2 (every θ in its range) sandwich
//! V between xᵀP(μ1)x and xᵀP(μ2)x, which turns this into an explicit exponential envelope and
//! ultimate bound (derived by armgen; see `docs/controllers/spong-saturation.md`).

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use armgen_gen::sym::eval::Env;
use nalgebra::DMatrix;

/// The Spong saturation theory.
pub struct SpongSaturation;

const SOURCE: &str = "Spong (1992) §III; Lewis et al. (2004) Theorem 5.3-4 (reconstructed)";
const DERIVED: &str = "derived by armgen after Spong (1992): envelope of V̇ ≤ −xᵀQx + ερ/4";

/// Where in its range the simulated plant's θ lies: θ_plant = θ̂ + PLANT_OFFSET·(θ_max − θ̂).
pub const PLANT_OFFSET: f64 = 0.75;

/// Relative safety applied to floating-point eigenvalues (lower ends shrunk, upper ends grown).
const EIG_SAFETY: f64 = 1e-9;

/// The closed-form P(M) of V = xᵀPx, x = [e; ė]: ½[[ΛMΛ + 2ΛK_v, ΛM], [MΛ, M]].
pub fn closed_form_p(m: &DMatrix<f64>, kv: &[f64], lambda: &[f64]) -> DMatrix<f64> {
    let n = kv.len();
    let l = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(lambda));
    let k = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(kv));
    let mut p = DMatrix::zeros(2 * n, 2 * n);
    let p11 = (&l * m * &l + &l * &k * 2.0) * 0.5;
    let p12 = (&l * m) * 0.5;
    p.view_mut((0, 0), (n, n)).copy_from(&p11);
    p.view_mut((0, n), (n, n)).copy_from(&p12.transpose());
    p.view_mut((n, 0), (n, n)).copy_from(&p12);
    p.view_mut((n, n), (n, n)).copy_from(&(m * 0.5));
    p
}

/// Q = diag(ΛK_vΛ, K_v).
pub fn q_matrix(kv: &[f64], lambda: &[f64]) -> DMatrix<f64> {
    let n = kv.len();
    let mut q = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        q[(i, i)] = lambda[i] * lambda[i] * kv[i];
        q[(n + i, n + i)] = kv[i];
    }
    q
}

/// The error system of the loop with M frozen at `m` and C = 0, no model error:
/// ẋ = A x, A = [[0, I], [−M⁻¹K_vΛ, −(M⁻¹K_v + Λ)]]. Its Lyapunov equation AᵀP + PA = −Q has the
/// closed-form solution [`closed_form_p`] (the frozen form of (5.3.12)-(5.3.13)).
pub fn frozen_error_system(m: &DMatrix<f64>, kv: &[f64], lambda: &[f64]) -> Option<DMatrix<f64>> {
    let n = kv.len();
    let minv = m.clone().try_inverse()?;
    let l = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(lambda));
    let k = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(kv));
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n))
        .copy_from(&DMatrix::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-(&minv * &k * &l)));
    a.view_mut((n, n), (n, n)).copy_from(&(-(&minv * &k + &l)));
    Some(a)
}

/// The explicit consequences of V̇ ≤ −xᵀQx + ερ/4 and xᵀP(μ1)x ≤ V ≤ xᵀP(μ2)x.
#[derive(Clone, Copy, Debug)]
pub struct Envelope {
    /// λ_min(P(μ1)) (lower sandwich constant, rounded down).
    pub p1: f64,
    /// λ_max(P(μ2)) (upper sandwich constant, rounded up).
    pub p2: f64,
    /// min eigenvalue of ΛK_v (V ≥ eᵀΛK_v e ≥ this·‖e‖²).
    pub lk: f64,
    /// α = λ_min(Q relative to P(μ2)): xᵀQx ≥ α xᵀP(μ2)x ≥ αV (rounded down).
    pub alpha: f64,
    /// ερ/4.
    pub offset: f64,
    /// V_∞ = ερ/(4α): limsup V ≤ V_∞.
    pub v_inf: f64,
    /// Ultimate bound of ‖x‖ = ‖[e; ė]‖: √(V_∞/p1).
    pub x_ultimate: f64,
    /// Ultimate bound of ‖e‖: √(V_∞/λ_min(ΛK_v)).
    pub e_ultimate: f64,
}

impl Envelope {
    /// The certified bound on V(t) given V(0) = `v0`: V0 e^{−αt} + V_∞(1 − e^{−αt}).
    pub fn v_bound(&self, v0: f64, t: f64) -> f64 {
        let d = (-self.alpha * t).exp();
        v0 * d + self.v_inf * (1.0 - d)
    }

    /// The bound on ‖x(t)‖ given V(0) = `v0`.
    pub fn x_bound(&self, v0: f64, t: f64) -> f64 {
        (self.v_bound(v0, t) / self.p1).sqrt()
    }

    /// The bound on ‖e(t)‖ given V(0) = `v0`.
    pub fn e_bound(&self, v0: f64, t: f64) -> f64 {
        (self.v_bound(v0, t) / self.lk).sqrt()
    }
}

/// λ_min of Q relative to P (generalised eigenvalue, P ≻ 0), by Cholesky.
fn relative_min_eig(q: &DMatrix<f64>, p: &DMatrix<f64>) -> Option<f64> {
    let l = p.clone().cholesky()?.l();
    let li = l.try_inverse()?;
    let s = &li * q * li.transpose();
    let s = (&s + s.transpose()) * 0.5;
    Some(s.symmetric_eigenvalues().min())
}

/// The envelope for gains (diagonal K_v, Λ), ρ, ε and mass-matrix bounds μ1 ≤ λ(M) ≤ μ2.
pub fn envelope(
    kv: &[f64],
    lambda: &[f64],
    rho: f64,
    eps: f64,
    mu1: f64,
    mu2: f64,
) -> Option<Envelope> {
    let n = kv.len();
    if mu1 <= 0.0 || !mu2.is_finite() {
        return None;
    }
    let i = DMatrix::identity(n, n);
    let p1 = closed_form_p(&(&i * mu1), kv, lambda);
    let p2m = closed_form_p(&(&i * mu2), kv, lambda);
    let q = q_matrix(kv, lambda);
    let p1 = p1.symmetric_eigenvalues().min() * (1.0 - EIG_SAFETY);
    let p2 = p2m.symmetric_eigenvalues().max() * (1.0 + EIG_SAFETY);
    let alpha = relative_min_eig(&q, &p2m)? * (1.0 - EIG_SAFETY);
    let lk = kv
        .iter()
        .zip(lambda)
        .map(|(k, l)| k * l)
        .fold(f64::INFINITY, f64::min)
        * (1.0 - EIG_SAFETY);
    if !(p1 > 0.0 && alpha > 0.0 && lk > 0.0) {
        return None;
    }
    let offset = eps * rho / 4.0;
    let v_inf = offset / alpha;
    Some(Envelope {
        p1,
        p2,
        lk,
        alpha,
        offset,
        v_inf,
        x_ultimate: (v_inf / p1).sqrt(),
        e_ultimate: (v_inf / lk).sqrt(),
    })
}

/// M(q, θ) from the symbolic model (row-major evaluation of the same expressions as the code).
pub fn mass_matrix_at(ctx: &Context<'_>, q: &[f64], theta: &[f64]) -> DMatrix<f64> {
    let d = ctx.dynamics;
    let mut env = Env::zeros(d.n, d.p);
    env.q.copy_from_slice(q);
    env.theta.copy_from_slice(theta);
    let m = d.graph.eval_all(&d.mass_matrix, &env);
    DMatrix::from_row_slice(d.n, d.n, &m)
}

impl Theory for SpongSaturation {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("spong-saturation").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Spong's saturation-type robust control: uniform ultimate boundedness with an explicit bound"
                .into(),
            statement: "With r = ė + Λe, Y = Y_sl(q, q̇, q̇_d + Λe, q̈_d + Λė), w = Yᵀr and \
                        τ = Y(θ̂ + v) + τ₀ + K_v r, v = ρw/‖w‖ for ‖w‖ > ε and v = (ρ/ε)w for ‖w‖ ≤ ε, \
                        where ‖θ − θ̂‖ ≤ ρ, the closed loop is M ṙ + C r + K_v r = Y(θ − θ̂ − v). \
                        V = ½rᵀM(q)r + eᵀΛK_v e = xᵀP(q)x, x = [e; ė], \
                        P = ½[[ΛMΛ + 2ΛK_v, ΛM], [MΛ, M]] (5.3.12), gives \
                        V̇ = −xᵀQx + wᵀ(θ − θ̂ − v) ≤ −xᵀQx + ερ/4 with Q = diag(ΛK_vΛ, K_v) (5.3.13) \
                        (ρ‖w‖ − (ρ/ε)‖w‖² ≤ ερ/4 in the layer, ≤ 0 outside). With μ1 ≤ λ(M) ≤ μ2 \
                        (certified over the q box and the θ range), xᵀP(μ1)x ≤ V ≤ xᵀP(μ2)x, so with \
                        α = λ_min(P(μ2)^{-1/2} Q P(μ2)^{-1/2}): V(t) ≤ V(0)e^{−αt} + (ερ/(4α))(1 − e^{−αt}), \
                        and ‖x‖ is ultimately bounded by √(ερ/(4α λ_min(P(μ1)))), ‖e‖ by \
                        √(ερ/(4α min ΛK_v)), provided q stays in the certified box (checked: \
                        sup_t ‖e(t)‖ ≤ the room the desired trajectory leaves). [Explicit envelope \
                        derived by armgen after Spong (1992).]"
                .into(),
            source: "Spong (1992), \"On the robust control of robot manipulators\", IEEE TAC 37(11), \
                     1782-1786; Lewis, Dawson, Abdallah (2004), Theorem 5.3-4, (5.3.12)-(5.3.14) \
                     (reconstructed)"
                .into(),
            derivation_link: "../../../docs/controllers/spong-saturation.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant is the arm's model with θ constant, unknown, anywhere in its [min, max] range; the \
             controller uses the nominal θ̂ (constant). No disturbance (the theorem covers parametric \
             uncertainty only)."
                .into(),
            "ρ ≥ sup over the θ box of ‖θ − θ̂‖ (checked exactly from the parameter ranges).".into(),
            "M(q) is uniformly positive definite for every admissible θ: μ1 > 0 and μ2 < ∞, certified \
             over the q box."
                .into(),
            "C is in Christoffel form (Ṁ − 2C skew-symmetric, by construction).".into(),
            "q, q̇ are measured; q_d, q̇_d, q̈_d bounded. The bounds hold on the q box, so q must stay in \
             it: checked through the envelope."
                .into(),
        ]
    }

    fn default_gains(&self, arm: &Arm) -> GainInput {
        let rho = common::rho_required(arm, &arm.theta_nominal()) * 1.05;
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(20.0)),
            ("lambda", GainValue::Scalar(5.0)),
            ("rho", GainValue::Scalar(rho)),
            ("eps", GainValue::Scalar(0.05)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0] - 0.1).collect();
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
            .map(|(p, t)| {
                format!(
                    "{} {} → {} ({:+.1} %)",
                    p.name,
                    num(p.nominal),
                    num(*t),
                    if p.nominal != 0.0 {
                        100.0 * (t - p.nominal) / p.nominal
                    } else {
                        0.0
                    }
                )
            })
            .collect();
        Scenario {
            duration: 20.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0,
            qd0,
            theta_plant,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(20.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with θ_plant = θ̂ + {}·(θ_max − θ̂) (model error \
                 {}{}); the controller uses the nominal θ̂. No disturbance. Desired trajectory {}; \
                 q(0) = q_d(0) − 0.1 rad per joint, q̇(0) = q̇_d(0). Command held over each control period, 20 s.",
                arm.name,
                num(PLANT_OFFSET),
                off.join(", "),
                if arm.params.len() > 6 { ", …" } else { "" },
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![
            needs("rho", "ρ ≥ sup_θ"),
            needs("mu1", "μ1 > 0"),
            needs("containment", "sup_t ‖e(t)‖ ≤ room"),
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
        let eps = gains.scalar("eps");
        let rho_req = common::rho_required(ctx.arm, &sc.theta_hat);
        out.conditions.push(
            common::exact(
                "ρ ≥ sup_θ ‖θ − θ̂‖ (parameter-error bound)",
                "assumption 2; Spong (1992) (5)",
                rho,
                Relation::Ge,
                rho_req,
            )
            .decided_by("rho"),
        );
        let (mu, mub) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 3", &mut out.bounds);
        out.conditions.push(mu);

        // The Lyapunov equation of the frozen loop, and the closed form it must reproduce.
        let m0 = mass_matrix_at(ctx, &sc.q0, &sc.theta_hat);
        let q = q_matrix(&kv, &lambda);
        let mut compare = String::new();
        if let Some(a) = frozen_error_system(&m0, &kv, &lambda) {
            let (entry, _) = common::lyapunov(
                "Lyapunov equation (5.3.12)-(5.3.13) of the frozen loop (M = M(q(0), θ̂), C = 0): AᵀP + PA = −Q",
                &a,
                &q,
            );
            // Q ≻ 0 and the frozen A Hurwitz need only K_v, Λ ≻ 0 (checked on their own).
            out.lmis.push(entry.decided_by("kv"));
            if let Ok(d) = armgen_certify::lmi::lyapunov::lyapunov_direct(&a, &q) {
                let ps = DMatrix::from_fn(2 * n, 2 * n, |i, j| d.p[i][j]);
                let pc = closed_form_p(&m0, &kv, &lambda);
                compare = format!(
                    "The Lyapunov-equation solver's P for the frozen loop agrees with the closed form \
                     ½[[ΛMΛ + 2ΛK_v, ΛM], [MΛ, M]]: ‖P_solver − P_closed‖_F / ‖P_closed‖_F = {}.\n\n",
                    num((&ps - &pc).norm() / pc.norm())
                );
            }
        }

        let env = mub.and_then(|(m1, m2)| {
            let lo = envelope(&kv, &lambda, rho, eps, m1[0], m2[1])?;
            let hi = envelope(&kv, &lambda, rho, eps, m1[1], m2[0]).unwrap_or(lo);
            Some((lo, hi))
        });
        let room = common::trajectory_room(ctx.arm, &sc.trajectory);
        match env {
            Some((e, best)) => {
                let x0 = common::initial_error_norm(&sc);
                // V(0) ≤ x0ᵀP(μ2)x0 ≤ p2‖x0‖²; sup V ≤ max(V(0), V_∞).
                let v0 = e.p2 * x0 * x0;
                let sup_x = (v0.max(e.v_inf) / e.lk).sqrt();
                let v0b = best.p2 * x0 * x0;
                let sup_x_best = (v0b.max(best.v_inf) / best.lk).sqrt();
                out.conditions.push(
                    common::enclosed(
                        "sup_t ‖e(t)‖ ≤ room of q_d in the q box (q stays where the bounds hold)",
                        DERIVED,
                        // K_v and Λ enter as the product ΛK_v (and in P); K_v is named.
                        [sup_x_best.min(sup_x), sup_x],
                        Relation::Le,
                        [room, room],
                    )
                    .decided_by("kv"),
                );
                out.certificates = format!(
                    "{compare}With μ1 = {} and μ2 = {} (certified, every θ in its range): \
                     λ_min(P(μ1)) = {}, λ_max(P(μ2)) = {}, α = λ_min(Q rel. P(μ2)) = {} 1/s, \
                     ερ/4 = {}, V_∞ = ερ/(4α) = {}.\n\n\
                     **Ultimate bounds:** ‖x‖ = ‖[e; ė]‖ ≤ {} and ‖e‖ ≤ {} rad (min ΛK_v = {}); \
                     envelope V(t) ≤ V(0)e^(−{} t) + {}(1 − e^(−{} t)). From ‖x(0)‖ = {}: \
                     sup_t ‖e(t)‖ ≤ √(max(V(0), V_∞)/min ΛK_v) = {}, to compare with the room {} that q_d leaves in the q box.",
                    num(mub.map(|m| m.0[0]).unwrap_or(f64::NAN)),
                    num(mub.map(|m| m.1[1]).unwrap_or(f64::NAN)),
                    num(e.p1),
                    num(e.p2),
                    num(e.alpha),
                    num(e.offset),
                    num(e.v_inf),
                    num(e.x_ultimate),
                    num(e.e_ultimate),
                    num(e.lk),
                    num(e.alpha),
                    num(e.v_inf),
                    num(e.alpha),
                    num(x0),
                    num(sup_x),
                    num(room)
                );
                out.claims = vec![
                    Claim::sup("sup_t ‖e(t)‖ from x(0) (the envelope)", Signal::E, sup_x),
                    Claim::ultimate("ultimate bound on ‖e‖", Signal::E, e.e_ultimate),
                ];
            }
            None => {
                let mut c = common::exact(
                    "sup_t ‖e(t)‖ ≤ room of q_d in the q box (q stays where the bounds hold)",
                    DERIVED,
                    f64::NAN,
                    Relation::Le,
                    room,
                )
                .decided_by("kv");
                c.note =
                    Some("no envelope: μ1 not certified positive or gains not positive".into());
                out.conditions.push(c);
                out.certificates = format!("{compare}No envelope could be computed.");
            }
        }
        out
    }
}

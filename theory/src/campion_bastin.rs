//! The adaptive computed-torque controller of Campion & Bastin (1989) with parameter projection,
//! and its robustness to joint flexibility (their section 5) made computable.
//!
//! Rigid case (μ = 0): with e = q_d − q, x = [e; ė], p̃ = p − p̂ and Φ = M(q, p̂)⁻¹Y(q, q̇, q̈),
//! ẋ = A1 x + [0; Φ] p̃ and V1 = xᵀRx + p̃ᵀΣ⁻¹p̃ has V̇1 ≤ −xᵀ diag(Q1, Q2) x when
//! A1ᵀR + RA1 = −diag(Q1, Q2) (20)/(21) and p̂ follows (18) (the projection only removes a term
//! of the right sign). Flexible case: the constants of Lemmas 1-3 over D(c) are derived afresh by
//! armgen from (25)-(27) (the seed's forms are garbled) and bounded with certified model bounds,
//! giving μ* (docs/controllers/campion-bastin.md). The report puts μ* beside the μ at which a
//! simulation of the flexible model (6)-(7) actually loses tracking (armgen-sim, `flexible`).

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{BoundEntry, Claim, Condition, LmiEntry, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::{
    bound_matrix_norm, region_box, Bound, Interval, Options, ThetaRange, VarBox,
};
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use armgen_gen::sym::{Node, Var};
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// The Campion-Bastin theory.
pub struct CampionBastin;

/// The example gains K_p, K_v, Q1, Q2 of the literature (the two-link arm's), with σᵢ² = [`SIGMA`].
pub const LITERATURE: [f64; 4] = [25.0, 10.0, 25.0, 1.0];
/// The example adaptation gain σᵢ² of the literature (scaled per parameter on arms with very unequal
/// joints, see [`common::parameter_scale`]).
pub const SIGMA: f64 = 20.0;

/// The example design for arms on which the literature's gains give an invariant set D(c) larger
/// than the region ([`CampionBastin::default_gains_for`]): K_p = 4, K_v = 4 (critically damped at
/// 2 rad/s), Q1 = 1, Q2 = 10. Its R of (20) is well conditioned for x = [e; ė]
/// (R3/λ_min(R) ≈ 4.4 against ≈ 113 for K_p = 25, K_v = 10, Q1 = 25, Q2 = 1), and X̄ grows like
/// √(x(0)ᵀRx(0)/λ_min(R)), so X̄ ≈ 2.3‖e(0)‖ when ρ is a quarter of x(0)ᵀRx(0).
pub const SLOW_DESIGN: [f64; 4] = [4.0, 4.0, 1.0, 10.0];

const SOURCE: &str = "Campion & Bastin (1989), eqs. (17)-(21)";
const SOURCE_SEC5: &str =
    "after Campion & Bastin (1989) sec. 5, Lemmas 1-3 / Theorem 1 (constants derived by armgen)";

/// Relative factor by which p̂(0) is off the plant's p in the report's simulation (then clipped
/// to the parameter box).
pub const ESTIMATE_ERROR: f64 = -0.4;

/// Initial position error e(0) of every joint in the report's simulation, rad (q̇(0) = q̇_d(0)).
pub const INITIAL_ERROR: f64 = 0.1;

/// The flexible transmission the report simulates (sec. 1 of the paper, per joint):
/// μ²C2 = I_a/k and μC1 = c/k. armgen's choice: C2 = 0.01 s², C1 = 0.04 s, i.e. a parasitic mode
/// at ω = 1/(μ√C2) = 10/μ rad/s with damping ratio C1/(2√C2) = 0.2 for every μ (at μ = 1 a
/// rotor of I_a = 0.01 kg·m² on a spring k = 1 N·m/rad with c = 0.04 N·m·s/rad).
pub const FLEX_C1: f64 = 0.04;
/// See [`FLEX_C1`].
pub const FLEX_C2: f64 = 0.01;

/// Everything section 5 needs, for given gains: the certified numbers and μ*.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// R of (21) (2n×2n), closed form of (20).
    pub r: DMatrix<f64>,
    /// P of (26) (2n×2n) from the LMI (None if not certified).
    pub p: Option<DMatrix<f64>>,
    /// α1 = λ_min(diag(Q1, Q2)) minus the residual of (21) at the closed-form R.
    pub alpha1: f64,
    /// α2: certified λ_min(−(A2ᵀP + PA2)).
    pub alpha2: f64,
    /// ρ = max p̃ᵀΣ⁻¹p̃ over the box.
    pub rho: f64,
    /// c0 = x(0)ᵀRx(0) + ½y(0)ᵀPy(0) for the report's initial condition (y(0) = 0), floored at ρ.
    pub c0: f64,
    /// c = c0 + ρ.
    pub c: f64,
    /// X̄ = sup |x| on D(c).
    pub x_bar: f64,
    /// Ȳ = sup |y| on D(c).
    pub y_bar: f64,
    /// k1 of Lemma 1 (k2 = k3 = 0).
    pub k1: f64,
    /// b = 2‖RA3‖ (upper bound).
    pub b: f64,
    /// ‖P‖.
    pub p_norm: f64,
    /// λ_max(diag(R, ½P)).
    pub lambda_max: f64,
    /// δ*² = c0/λ_max.
    pub delta_sq: f64,
    /// μ1: A(μ) positive definite for μ < μ1.
    pub mu1: f64,
    /// μ*.
    pub mu_star: f64,
    /// Bound entries for the report.
    pub entries: BTreeMap<String, BoundEntry>,
    /// LMI entries.
    pub lmis: Vec<LmiEntry>,
    /// Conditions.
    pub conditions: Vec<Condition>,
}

impl Theory for CampionBastin {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("campion-bastin").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Campion-Bastin adaptive computed torque: rigid convergence, robustness to joint flexibility μ ≤ μ*"
                .into(),
            statement: "Law (17) u = f(q, q̇, p̂) + M(q, p̂)(q̈_d + K_p e + K_v ė), adaptation (18) p̂̇ᵢ = σᵢ²φᵢᵀ(R₁e + R₂ė) \
                        projected onto [p_min, p_max], regressor (19) M(q, p̂)Φ = Y(q, q̇, q̈), R₁, R₂ from (20). \
                        Rigid arm (μ = 0): with x = [e; ė], V1 = xᵀRx + p̃ᵀΣ⁻¹p̃ has V̇1 ≤ −xᵀdiag(Q₁, Q₂)x, so x → 0 \
                        and p̂ stays in the box. Flexible arm (6)-(7) with parasitic modes μ²C₂v̈ + μC₁v̇ + v = u: \
                        for every μ ∈ (0, μ*] the closed loop (25) stays in D(c) = {V ≤ c, p̂ ∈ B_p}, \
                        V = V1 + ½yᵀPy (bounded tracking error, |x| ≤ X̄). μ* is computed by armgen from constants \
                        it derived afresh from (25)-(27) for Lemmas 1-3 and bounded with certified model bounds."
                .into(),
            source: "Campion & Bastin (1989), Systems & Control Letters 12:251-258, eqs. (17)-(21), (25)-(27), \
                     Lemmas 1-3, Theorem 1; the explicit constants are armgen's derivation after that paper"
                .into(),
            derivation_link: "../../../docs/controllers/campion-bastin.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The rigid model is the arm's generated model, linear in p = θ (11)-(12), with p constant and inside its \
             box [p_min, p_max] (13); p̂(0) is in the box."
                .into(),
            "M(q, p) is uniformly positive definite for every p in the box (certified μ1 > 0).".into(),
            "q̈ in the regressor (19) is the true acceleration. The generated controller uses the backward \
             difference of q̇ over its sample period instead: that is **not covered** by the theorem (the \
             cancellation in V̇1 becomes approximate, an extra term 2p̃ᵀ(Φ − Φ̂)ᵀ(R₁e + R₂ė) of order dt·‖q⃛‖ \
             remains; its size along the simulation is shown by the tests)."
                .into(),
            "The desired trajectory and its first three derivatives are bounded (assumption (29)).".into(),
            format!(
                "Flexible model (6)-(7): diagonal C₁ = {} s·I, C₂ = {} s²·I (armgen's transmission numbers), \
                 parasitic modes at 1/(μ√C₂) rad/s; the result covers μ ∈ (0, μ*] and the initial conditions \
                 x(0)ᵀRx(0) + ½y(0)ᵀPy(0) ≤ c0.",
                num(FLEX_C1),
                num(FLEX_C2)
            ),
            "Continuous time: the sampled controller (zero-order hold, Euler adaptation) is not covered.".into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        let [kp, kv, q1, q2] = LITERATURE;
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(kp)),
            ("kv", GainValue::Scalar(kv)),
            ("q1", GainValue::Scalar(q1)),
            ("q2", GainValue::Scalar(q2)),
            ("sigma", GainValue::Scalar(SIGMA)),
        ])
    }

    /// The literature's gains (σᵢ² scaled per parameter on arms with very unequal joints), unless
    /// their invariant set D(c) does not fit the arm's region (X̄ above [`region_room`], as on an
    /// arm whose joint boxes are narrower than a turn): then [`SLOW_DESIGN`], with σᵢ² scaled per
    /// parameter and sized so that the parameter-error part ρ of c is a quarter of the scenario's
    /// x(0)ᵀRx(0).
    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        let arm = ctx.arm;
        let (n, np) = (arm.dof(), arm.params.len());
        let mut g = self.default_gains(arm);
        let sigma = match common::example_scale(ctx) {
            None => vec![SIGMA; np],
            Some(_) => {
                let s: Vec<f64> = common::parameter_scale(arm)
                    .iter()
                    .map(|p| SIGMA * p)
                    .collect();
                g.insert("sigma".into(), (GainValue::Vector(s.clone()), None));
                s
            }
        };
        let sc = self.scenario(arm);
        let room = region_room(arm, &sc.trajectory);
        let diag = |x: f64| vec![x; n];
        let [kp, kv, q1, q2] = LITERATURE;
        let lit = [diag(kp), diag(kv), diag(q1), diag(q2)];
        let lit = [&lit[0][..], &lit[1][..], &lit[2][..], &lit[3][..]];
        if x_bar_for(arm, &sc, lit, &sigma) <= room {
            return g;
        }
        let [kp, kv, q1, q2] = SLOW_DESIGN;
        let slow = [diag(kp), diag(kv), diag(q1), diag(q2)];
        let r = r_closed_form(&slow[0], &slow[1], &slow[2], &slow[3]);
        let r_min = r.clone().symmetric_eigenvalues().min();
        let ps = common::parameter_scale(arm);
        // With σᵢ² = σ0·psᵢ, ρ = ρ(ps)/σ0; σ0 makes it x(0)ᵀRx(0)/4.
        let at_ps = invariant(arm, &sc, &r, r_min, &ps);
        let sigma0 = at_ps.rho / (0.25 * at_ps.c0_init);
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(kp)),
            ("kv", GainValue::Scalar(kv)),
            ("q1", GainValue::Scalar(q1)),
            ("q2", GainValue::Scalar(q2)),
            (
                "sigma",
                GainValue::Vector(ps.iter().map(|p| sigma0 * p).collect()),
            ),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n)
            .map(|i| traj.joint(i, 0.0)[0] - INITIAL_ERROR)
            .collect();
        let qd0 = (0..n).map(|i| traj.joint(i, 0.0)[1]).collect();
        let theta = arm.theta_nominal();
        let theta_hat = theta
            .iter()
            .zip(&arm.params)
            .map(|(t, p)| (t * (1.0 + ESTIMATE_ERROR)).clamp(p.min, p.max))
            .collect();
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
                "Rigid plant (μ = 0): the generated dynamics of `{}` at the nominal p; the controller starts from \
                 p̂(0) = {}·p ({} % off, clipped to the box) and adapts with projection. Desired trajectory {}; \
                 q(0) = q_d(0) − {} rad (every joint), q̇(0) = q̇_d(0). Command held over each control period, q̈ in (19) by the \
                 backward difference of q̇, p̂ by the explicit Euler rule, clipped to the box.",
                arm.name,
                num(1.0 + ESTIMATE_ERROR),
                num(ESTIMATE_ERROR * 100.0),
                traj.describe(),
                num(INITIAL_ERROR)
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, _arm: &Arm) -> Vec<Conclusion> {
        vec![
            needs("mu1", "μ1 > 0"),
            needs("r_pos", "λ_min(R) > 0"),
            needs("alpha1", "α1 = "),
            needs("region", "D(c) inside"),
            needs("r_lyapunov", "R of (20)/(21)"),
            needs("p_lyapunov", "P of (26)"),
        ]
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        let (mu, _) =
            common::mass_matrix_bounds(ctx, ThetaRange::Uncertain, "assumption 2", &mut out.bounds);
        out.conditions.push(mu);
        let sc = self.scenario(ctx.arm);
        match analysis(ctx, gains, &sc) {
            Ok(a) => {
                out.conditions.extend(a.conditions.iter().cloned());
                out.lmis.extend(a.lmis.iter().cloned());
                out.bounds.extend(a.entries.clone());
                out.certificates = certificates(&a);
                // The report's run is the rigid arm (μ = 0): V1 ≤ c along it, so ‖x‖ ≤ X̄.
                out.claims.push(Claim::sup(
                    "sup ‖[e; ė]‖ ≤ X̄ = √(c/λ_min(R)) on D(c) (rigid arm)",
                    Signal::X,
                    a.x_bar,
                ));
            }
            Err(why) => {
                let mut c = common::exact(
                    "μ* computable (Lemmas 1-3 constants bounded)",
                    SOURCE_SEC5,
                    f64::NAN,
                    Relation::Gt,
                    0.0,
                );
                c.note = Some(why.clone());
                out.conditions.push(c);
                out.certificates = format!("The section-5 constants could not be bounded: {why}");
            }
        }
        out
    }
}

fn certificates(a: &Analysis) -> String {
    format!(
        "**Rigid case (μ = 0).** R of (21) from the closed form (20) and certified by the LMI: V̇1 ≤ −{}‖x‖² \
         along (25a)-(25c) with y = 0, so x → 0 (Barbalat) and p̂ stays in B_p.\n\n\
         **Flexible case (armgen's derivation of sec. 5, see the doc page).** On D(c), c = c0 + ρ = {} + {} = {}: \
         ‖x‖ ≤ X̄ = {}, ‖y‖ ≤ Ȳ = {}; Lemma 1 with k1 = {} (k2 = k3 = 0: k1 bounds ‖u̇‖ on all of D(c)); \
         Lemma 2 with b = 2‖RA₃‖ ≤ {}, ‖P‖ = {}, α1 = {}, α2 = {}: A(μ) ≻ 0 for μ < μ1 = {}; Lemma 3 with the \
         explicit η(μ); δ*² = c0/λ_max(diag(R, ½P)) = {}/{} = {}. **μ* = {}** (largest μ < μ1 with η(μ) ≤ δ*, \
         by bisection; every interval evaluation on the certified side).\n\n\
         **What the verdict covers.** The arm declares no joint elasticity, so there is no flexibility μ of \
         its own to compare with μ*: the verdict is on the rigid part (μ = 0) alone, and μ* is a figure \
         (bound `mu_star`), not a condition.",
        num(a.alpha1),
        num(a.c0),
        num(a.rho),
        num(a.c),
        num(a.x_bar),
        num(a.y_bar),
        num(a.k1),
        num(a.b),
        num(a.p_norm),
        num(a.alpha1),
        num(a.alpha2),
        num(a.mu1),
        num(a.c0),
        num(a.lambda_max),
        num(a.delta_sq),
        num(a.mu_star)
    )
}

fn iv(b: &Bound) -> Interval {
    Interval::new(b.certified[0], b.certified[1])
}

fn entry(name: &str, value: f64, method: String, descr: &str) -> (String, BoundEntry) {
    (
        name.into(),
        BoundEntry {
            certified: Some([value, value]),
            sampled: None,
            method,
            description: Some(descr.into()),
        },
    )
}

/// The block matrix A1 = [[0, I], [−K_p, −K_v]].
pub fn a1(kp: &[f64], kv: &[f64]) -> DMatrix<f64> {
    common::pd_error_system(kp, kv)
}

/// A2 = [[0, I], [−C2⁻¹, −C2⁻¹C1]] for diagonal C1 = c1·I, C2 = c2·I.
pub fn a2(n: usize, c1: f64, c2: f64) -> DMatrix<f64> {
    let kp = vec![1.0 / c2; n];
    let kv = vec![c1 / c2; n];
    common::pd_error_system(&kp, &kv)
}

/// R of (21) in closed form for diagonal gains: R1 = Q1/(2K_p), R2 = (Q2 + 2R1)/(2K_v),
/// R3 = K_p R2 + R1 K_v; R = [[R3, R1], [R1, R2]].
pub fn r_closed_form(kp: &[f64], kv: &[f64], q1: &[f64], q2: &[f64]) -> DMatrix<f64> {
    let n = kp.len();
    let mut r = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        let r1 = q1[i] / (2.0 * kp[i]);
        let r2 = (q2[i] + 2.0 * r1) / (2.0 * kv[i]);
        r[(i, i)] = kp[i] * r2 + r1 * kv[i];
        r[(i, n + i)] = r1;
        r[(n + i, i)] = r1;
        r[(n + i, n + i)] = r2;
    }
    r
}

/// The sublevel set D(c) of V1 that the report's initial condition starts in.
#[derive(Clone, Copy, Debug)]
pub struct Invariant {
    /// ρ = max p̃ᵀΣ⁻¹p̃ over the parameter box.
    pub rho: f64,
    /// x(0)ᵀRx(0) for the scenario's x(0) (y(0) = 0).
    pub c0_init: f64,
    /// c0 = max(x(0)ᵀRx(0), ρ).
    pub c0: f64,
    /// c = c0 + ρ.
    pub c: f64,
    /// X̄ = √(c/λ_min(R)) = sup ‖x‖ on D(c).
    pub x_bar: f64,
}

/// [`Invariant`] for R (λ_min(R) = `r_min`), the adaptation gains σᵢ² and the scenario's x(0).
pub fn invariant(
    arm: &Arm,
    sc: &Scenario,
    r: &DMatrix<f64>,
    r_min: f64,
    sigma: &[f64],
) -> Invariant {
    let n = arm.dof();
    let rho = arm
        .params
        .iter()
        .zip(sigma)
        .map(|(p, s)| (p.max - p.min).powi(2) / s)
        .sum::<f64>()
        * (1.0 + 1e-12);
    // c0 from the scenario's initial condition (y(0) = 0: v(0) = u(0), v̇(0) = 0).
    let x0: Vec<f64> = (0..n)
        .map(|i| sc.trajectory.joint(i, 0.0)[0] - sc.q0[i])
        .chain((0..n).map(|i| sc.trajectory.joint(i, 0.0)[1] - sc.qd0[i]))
        .collect();
    let c0_init = v1(r, &x0, &vec![0.0; arm.params.len()], sigma);
    let c0 = c0_init.max(rho);
    let c = (c0 + rho) * (1.0 + 1e-12);
    let x_bar = (c / r_min).sqrt() * (1.0 + 1e-12);
    Invariant {
        rho,
        c0_init,
        c0,
        c,
        x_bar,
    }
}

/// X̄ of [`invariant`] for diagonal gains, R in closed form (20).
pub fn x_bar_for(arm: &Arm, sc: &Scenario, gains: [&[f64]; 4], sigma: &[f64]) -> f64 {
    let [kp, kv, q1, q2] = gains;
    let r = r_closed_form(kp, kv, q1, q2);
    let r_min = r.clone().symmetric_eigenvalues().min();
    invariant(arm, sc, &r, r_min, sigma).x_bar
}

/// The largest X̄ the D(c) region conditions admit: the room of q_d in each joint box that is not
/// a full turn, and q̇_max,i − sup |q̇_d,i| in the speed box.
pub fn region_room(arm: &Arm, traj: &Trajectory) -> f64 {
    let (_, vd, _) = traj.sup_norms();
    let q = (0..arm.dof())
        .filter(|&i| !common::revolute_full_turn(arm, i))
        .map(|i| common::joint_room(arm, traj, i));
    let v = vd
        .iter()
        .zip(&arm.region.qd)
        .map(|(v, vmax)| vmax.abs() - v);
    q.chain(v).fold(f64::INFINITY, f64::min)
}

/// V1 = xᵀRx + p̃ᵀΣ⁻¹p̃.
pub fn v1(r: &DMatrix<f64>, x: &[f64], p_err: &[f64], sigma: &[f64]) -> f64 {
    let xv = nalgebra::DVector::from_column_slice(x);
    (xv.transpose() * r * &xv)[(0, 0)]
        + p_err.iter().zip(sigma).map(|(p, s)| p * p / s).sum::<f64>()
}

/// The section-5 analysis for these gains and the scenario's initial condition.
pub fn analysis(ctx: &Context<'_>, gains: &Gains, sc: &Scenario) -> Result<Analysis, String> {
    let n = ctx.n();
    let d = ctx.dynamics;
    let (kp, kv) = (gains.diagonal("kp"), gains.diagonal("kv"));
    let (q1, q2) = (gains.diagonal("q1"), gains.diagonal("q2"));
    let sigma = gains.diagonal("sigma");
    let mut entries = BTreeMap::new();
    let mut conditions = Vec::new();
    let mut lmis = Vec::new();
    // R: closed form, residual of (21), and the LMI certificate.
    let a1m = a1(&kp, &kv);
    let r = r_closed_form(&kp, &kv, &q1, &q2);
    let mut qd = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        qd[(i, i)] = q1[i];
        qd[(n + i, n + i)] = q2[i];
    }
    let resid = (a1m.transpose() * &r + &r * &a1m + &qd).norm();
    let q_min = q1.iter().chain(&q2).copied().fold(f64::INFINITY, f64::min);
    let alpha1 = q_min - resid * (1.0 + 1e-9) - 1e-12 * q_min;
    let (r_lmi, r_cert) = common::lyapunov("R of (20)/(21): A1ᵀR + RA1 = −diag(Q1, Q2)", &a1m, &qd);
    let r_ok = r_lmi.verdict == Verdict::Pass;
    let mut r_lmi = r_lmi;
    if let Some(rl) = &r_cert {
        let rel = (rl - &r).norm() / r.norm();
        let note = r_lmi.note.take().unwrap_or_default();
        r_lmi.note = Some(format!(
            "{note} Closed form (20): R1 = Q1/(2K_p), R2 = (Q2 + 2R1)/(2K_v), R3 = K_pR2 + R1K_v; \
             ‖R_LMI − R_closed‖_F/‖R_closed‖_F = {}; residual ‖A1ᵀR + RA1 + diag(Q1,Q2)‖_F = {} at the closed form \
             (the controller's R1, R2), subtracted from α1.",
            num(rel),
            num(resid)
        ));
    }
    // A1 is Hurwitz iff K_p, K_v ≻ 0 (checked on their own); k_v is named, as is for λ_min(R).
    lmis.push(r_lmi.decided_by("kv"));
    let r_eigs = r.clone().symmetric_eigenvalues();
    let r_min = r_eigs.min();
    let r_max = r_eigs.max();
    conditions.push(
        common::exact(
            "λ_min(R) > 0 (closed-form R of (20)/(21) positive definite)",
            SOURCE,
            r_min,
            Relation::Gt,
            0.0,
        )
        .decided_by("kv"),
    );
    conditions.push(
        common::exact(
            // Q1, Q2 are the user's decrease weights (both positive by their sign checks); Q1 is named.
            "α1 = λ_min(diag(Q1, Q2)) − residual > 0 (V̇1 ≤ −α1‖x‖²)",
            SOURCE,
            alpha1,
            Relation::Gt,
            0.0,
        )
        .decided_by("q1"),
    );
    // P of (26).
    let a2m = a2(n, FLEX_C1, FLEX_C2);
    let (p_lmi, p_cert) = common::lyapunov(
        "P of (26): A2ᵀP + PA2 = −Q3, Q3 = I",
        &a2m,
        &DMatrix::identity(2 * n, 2 * n),
    );
    let alpha2 = p_lmi.value.unwrap_or(f64::NAN);
    let p_ok = p_lmi.verdict == Verdict::Pass;
    lmis.push(p_lmi);
    let (Some(p), true, true) = (p_cert, r_ok, p_ok) else {
        return Err("R or P is not certified by its LMI".into());
    };
    let p_eigs = p.clone().symmetric_eigenvalues();
    let (p_min, p_norm) = (p_eigs.min(), p_eigs.max() * (1.0 + 1e-12));
    let Invariant {
        rho,
        c0_init,
        c0,
        c,
        x_bar,
    } = invariant(ctx.arm, sc, &r, r_min, &sigma);
    let y_bar = (2.0 * c / p_min).sqrt() * (1.0 + 1e-12);
    for (k, v, m, ds) in [
        (
            "rho",
            rho,
            "Σᵢ (p_max,i − p_min,i)²/σᵢ²".to_string(),
            "ρ = max p̃ᵀΣ⁻¹p̃ over the parameter box",
        ),
        (
            "c0",
            c0,
            format!(
                "max(x(0)ᵀRx(0) + ½y(0)ᵀPy(0), ρ) with the scenario's x(0), y(0) = 0 (value {})",
                num(c0_init)
            ),
            "c0: the covered initial conditions have x(0)ᵀRx(0) + ½y(0)ᵀPy(0) ≤ c0",
        ),
        (
            "x_bar",
            x_bar,
            "√(c/λ_min(R))".to_string(),
            "X̄ = sup ‖x‖ on D(c), c = c0 + ρ",
        ),
        (
            "y_bar",
            y_bar,
            "√(2c/λ_min(P))".to_string(),
            "Ȳ = sup ‖y‖ on D(c)",
        ),
    ] {
        let (a, b) = entry(k, v, m, ds);
        entries.insert(a, b);
    }
    // The box of D(c): q over the region (revolute joints with a full-turn box: every q, by
    // periodicity), |q̇ᵢ| ≤ |q̇_d,i| + X̄, |aᵢ| ≤ |q̈_d,i| + (k_p,i + k_v,i)X̄.
    let (_, vd, ad) = sc.trajectory.sup_norms();
    let jd = match &sc.trajectory {
        Trajectory::Sinusoid {
            amplitude, period, ..
        } => {
            let w = 2.0 * std::f64::consts::PI / period;
            amplitude.iter().map(|a| a * w.powi(3)).collect()
        }
        Trajectory::SetPoint { .. } => vec![0.0; n],
    };
    let norm = |v: &[f64]| {
        Interval::sum(v.iter().map(|&x| Interval::point(x).sqr()))
            .sqrt()
            .hi()
    };
    // X̄ = √(c/λ_min(R)) with c = c0 + ρ, ρ = max p̃ᵀΣ⁻¹p̃: the adaptation gain Σ sets the
    // parameter-error part of c, so the D(c) conditions name `sigma`.
    for i in 0..n {
        if !common::revolute_full_turn(ctx.arm, i) {
            // q_d,i(t) ± X̄ must stay in [lo, hi]: X̄ ≤ the room the range of q_d,i leaves to
            // either edge of the box.
            conditions.push(
                common::exact(
                    &format!(
                        "D(c) inside the region: joint {} q_d ± X̄ within its box (X̄ ≤ room of q_d,{})",
                        i + 1,
                        i + 1
                    ),
                    SOURCE_SEC5,
                    x_bar,
                    Relation::Le,
                    common::joint_room(ctx.arm, &sc.trajectory, i),
                )
                .decided_by("sigma"),
            );
        }
    }
    for (i, (v, vmax)) in vd.iter().zip(&ctx.arm.region.qd).enumerate() {
        conditions.push(
            common::exact(
                &format!(
                    "D(c) inside the operating region: sup |q̇_d,{}| + X̄ ≤ q̇_max,{}",
                    i + 1,
                    i + 1
                ),
                SOURCE_SEC5,
                v + x_bar,
                Relation::Le,
                vmax.abs(),
            )
            .decided_by("sigma"),
        );
    }
    let mb = ctx
        .bounds(ThetaRange::Uncertain)
        .map_err(|e| e.to_string())?;
    let (mu2, minv) = (iv(&mb.mu2), iv(&mb.minv_norm));
    let mut g = d.graph.clone();
    let has_sign = g
        .reachable(&d.friction)
        .into_iter()
        .any(|e| matches!(g.node(e), Node::Sign(_)));
    if has_sign {
        return Err(
            "Coulomb friction sign(q̇) is not differentiable: u̇ of Lemma 1 is not bounded".into(),
        );
    }
    let opts = Options {
        gap: 0.05,
        max_boxes: 20_000,
        ..Options::default()
    };
    let vbox: Vec<f64> = vd.iter().map(|v| v + x_bar).collect();
    let abox: Vec<f64> = (0..n).map(|i| ad[i] + (kp[i] + kv[i]) * x_bar).collect();
    let mut region: VarBox = region_box(&ctx.arm.region, &ctx.arm.params, ThetaRange::Uncertain);
    region.qd = vbox.iter().map(|&v| Interval::symmetric(v)).collect();
    // f̄ = sup ‖f(q, q̇, p)‖ (inverse dynamics at q̈ = 0).
    region.qdd = vec![Interval::point(0.0); n];
    let f_b = bound_matrix_norm(&g, &d.inverse_dynamics, n, 1, &region, &opts)
        .map_err(|e| e.to_string())?;
    entries.insert(
        "f_bar".into(),
        common::bound_entry(
            &f_b,
            "f̄ = sup ‖f(q, q̇, p)‖ over the box of D(c), every p in its range, N·m",
        ),
    );
    let f_bar = iv(&f_b);
    let a_norm = Interval::point(norm(&abox));
    let c1n = Interval::point((1.0 + FLEX_C1 * FLEX_C1).sqrt());
    // ‖q̈‖ ≤ ‖M(p)⁻¹‖(μ2‖a‖ + 2f̄ + ‖[I C1]‖Ȳ), from M(p)q̈ = M(p̂)a + f(p̂) − f(p) + [I C1]y.
    let qdd_bar =
        minv * (mu2 * a_norm + Interval::point(2.0) * f_bar + c1n * Interval::point(y_bar));
    let qdd_bar = qdd_bar.hi();
    let qddbox: Vec<f64> = abox.iter().map(|&a| a.max(qdd_bar)).collect();
    // J1 = sup ‖(∂τ/∂q) q̇‖ at q̈ = a; J2 = sup ‖∂τ/∂q̇‖; Ȳ_reg = sup ‖Y(q, q̇, q̈)‖.
    let mut w = vec![g.zero(); n];
    for j in 0..n {
        let col = g.diff_all(&d.inverse_dynamics, Var::Q(j as u16));
        let qdj = g.var(Var::Qd(j as u16));
        for (wi, &ci) in w.iter_mut().zip(&col) {
            let t = g.mul(ci, qdj);
            *wi = g.add(*wi, t);
        }
    }
    region.qdd = abox.iter().map(|&a| Interval::symmetric(a)).collect();
    let j1_b = bound_matrix_norm(&g, &w, n, 1, &region, &opts).map_err(|e| e.to_string())?;
    let mut jac = vec![g.zero(); n * n];
    for j in 0..n {
        let col = g.diff_all(&d.inverse_dynamics, Var::Qd(j as u16));
        for i in 0..n {
            jac[i * n + j] = col[i];
        }
    }
    let j2_b = bound_matrix_norm(&g, &jac, n, n, &region, &opts).map_err(|e| e.to_string())?;
    region.qdd = qddbox.iter().map(|&a| Interval::symmetric(a)).collect();
    let yr_b =
        bound_matrix_norm(&g, &d.regressor, n, d.p, &region, &opts).map_err(|e| e.to_string())?;
    entries.insert(
        "j1".into(),
        common::bound_entry(
            &j1_b,
            "J1 = sup ‖(∂τ/∂q)(q, q̇, a, p̂) q̇‖ over the box of D(c), N·m/s",
        ),
    );
    entries.insert(
        "j2".into(),
        common::bound_entry(
            &j2_b,
            "J2 = sup ‖∂τ/∂q̇(q, q̇, p̂)‖ over the box of D(c), N·m·s/rad",
        ),
    );
    entries.insert(
        "y_reg".into(),
        common::bound_entry(
            &yr_b,
            "Ȳ_reg = sup ‖Y(q, q̇, q̈)‖ over the box of D(c) (q̈ and a boxes), N·m per unit p",
        ),
    );
    let (j1, j2, yr) = (iv(&j1_b), iv(&j2_b), iv(&yr_b));
    // ‖ȧ‖ ≤ ‖q⃛_d‖ + ‖K_p‖X̄ + ‖K_v‖(‖q̈_d‖ + q̈̄).
    let kpn = kp.iter().copied().fold(0.0, f64::max);
    let kvn = kv.iter().copied().fold(0.0, f64::max);
    let adot = Interval::point(norm(&jd))
        + Interval::point(kpn) * Interval::point(x_bar)
        + Interval::point(kvn) * (Interval::point(norm(&ad)) + Interval::point(qdd_bar));
    // ‖p̂̇‖ ≤ ‖Σ‖ ‖M⁻¹‖ Ȳ_reg ‖[R1 R2]‖ X̄.
    let r12 = {
        let blk = r.rows(n, n).into_owned();
        blk.svd(false, false).singular_values.max() * (1.0 + 1e-9)
    };
    let sig_n = sigma.iter().copied().fold(0.0, f64::max);
    let pdot = Interval::point(sig_n) * minv * yr * Interval::point(r12) * Interval::point(x_bar);
    let terms = [
        j1.hi(),
        (j2 * Interval::point(qdd_bar)).hi(),
        (mu2 * adot).hi(),
        (yr * pdot).hi(),
    ];
    let k1 = (j1 + j2 * Interval::point(qdd_bar) + mu2 * adot + yr * pdot).hi();
    // ‖RA3‖ ≤ ‖[R1; R2]‖ ‖M⁻¹‖ ‖[I C1]‖ (A3 = [0; −M(p̂)⁻¹[I C1]]).
    let b = (Interval::point(2.0 * r12) * minv * c1n).hi();
    let lam_max = r_max.max(0.5 * p_norm) * (1.0 + 1e-12);
    let delta_sq = c0 / lam_max * (1.0 - 1e-12);
    for (k, v, m, ds) in [
        ("qdd_bar", qdd_bar, "‖M⁻¹‖(μ2‖a‖ + 2f̄ + ‖[I C1]‖Ȳ)".to_string(), "sup ‖q̈‖ on D(c), rad/s²"),
        ("k1", k1, format!(
            "J1 + J2·q̈̄ + μ2‖ȧ‖ + Ȳ_reg‖p̂̇‖ = {} + {} + {} + {} (interval arithmetic on certified enclosures; \
             ‖ȧ‖ ≤ {}, ‖p̂̇‖ ≤ {})",
            num(terms[0]), num(terms[1]), num(terms[2]), num(terms[3]), num(adot.hi()), num(pdot.hi())
        ),
         "k1 of Lemma 1: ‖A2⁻¹B2u̇‖ = ‖u̇‖ ≤ k1 on D(c) (k2 = k3 = 0)"),
        ("b", b, "2‖[R1; R2]‖‖M⁻¹‖‖[I C1]‖".to_string(), "b ≥ 2‖RA3‖ on D(c)"),
        ("alpha2", alpha2, "λ_min(−(A2ᵀP + PA2)) at the certified P".to_string(), "α2 of (26)"),
        ("lambda_max", lam_max, "max(λ_max R, ½λ_max P)".to_string(), "λ_max(diag(R, ½P))"),
    ] {
        let (a, bb) = entry(k, v, m, ds);
        entries.insert(a, bb);
    }
    let a = alpha1;
    let cl = p_norm * k1;
    let mu1 = 2.0 * a * alpha2 / (b * b) * (1.0 - 1e-9);
    let eta_sq = |mu: f64| -> f64 { eta_sq(mu, a, alpha2, b, cl) };
    let ok = |mu: f64| mu < mu1 && eta_sq(mu) <= delta_sq;
    let mut lo = 0.0;
    let mut hi = mu1;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-9 * hi {
            break;
        }
    }
    let mu_star = lo;
    for (k, v, m, ds) in [
        (
            "mu1_flex",
            mu1,
            "2α1α2/b²".to_string(),
            "μ1 of Lemma 2: A(μ) ≻ 0 for μ < μ1",
        ),
        (
            "delta_star_sq",
            delta_sq,
            "c0/λ_max(diag(R, ½P))".to_string(),
            "δ*² of Theorem 1",
        ),
        (
            "mu_star",
            mu_star,
            "largest μ < μ1 with η(μ)² ≤ δ*² (bisection, interval evaluation)".to_string(),
            "μ*: Theorem 1 covers μ ∈ (0, μ*]",
        ),
    ] {
        let (a, bb) = entry(k, v, m, ds);
        entries.insert(a, bb);
    }
    // μ* is a figure, not a condition: "μ* > 0" decides nothing a user can act on, and an arm
    // that declares no joint elasticity has no μ to compare it with (the verdict is then on the
    // rigid part alone, which the certificates say). A constant of Lemma 1 that is not finite
    // leaves μ* not computed.
    if ![k1, b, alpha2, delta_sq, mu1].iter().all(|x| x.is_finite()) {
        if let Some(e) = entries.get_mut("mu_star") {
            e.certified = None;
            e.method = format!(
                "not computed: a constant of Lemma 1 is not finite (k1 = {}, b = {}, α2 = {}, δ*² = {})",
                num(k1),
                num(b),
                num(alpha2),
                num(delta_sq)
            );
        }
    }
    Ok(Analysis {
        r,
        p: Some(p),
        alpha1,
        alpha2,
        rho,
        c0,
        c,
        x_bar,
        y_bar,
        k1,
        b,
        p_norm,
        lambda_max: lam_max,
        delta_sq,
        mu1,
        mu_star,
        entries,
        lmis,
        conditions,
    })
}

/// η(μ)² (Lemma 3, armgen's form): with g(X, Y) = μα1X² − μbXY + (α2/2)Y² − μcY (c = ‖P‖k1),
/// {g ≤ 0} ⊂ {Y ≤ Y_m, X ≤ X_m}, Y_m = μc/(α2/2 − μb²/(4α1)), X_m = (bY_m + √(b²Y_m² + 4α1cY_m))/(2α1);
/// η² = X_m² + Y_m² (upper end of an interval evaluation; +∞ for μ ≥ μ1).
pub fn eta_sq(mu: f64, alpha1: f64, alpha2: f64, b: f64, c: f64) -> f64 {
    let p = Interval::point;
    let den = p(0.5) * p(alpha2) - p(mu) * p(b).sqr() / (p(4.0) * p(alpha1));
    if den.lo() <= 0.0 {
        return f64::INFINITY;
    }
    let ym = p(mu) * p(c) / den;
    let xm = (p(b) * ym + (p(b).sqr() * ym.sqr() + p(4.0) * p(alpha1) * p(c) * ym).sqrt())
        / (p(2.0) * p(alpha1));
    (xm.sqr() + ym.sqr()).hi()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// λ_min and λ_max of the symmetric 2×2 [[a, b], [b, d]], by the quadratic formula.
    fn eig2(a: f64, b: f64, d: f64) -> (f64, f64) {
        let (m, r) = (0.5 * (a + d), (0.25 * (a - d).powi(2) + b * b).sqrt());
        (m - r, m + r)
    }

    /// The closed form (20) solves A1ᵀR + RA1 = −diag(Q1, Q2) for both example designs (checked
    /// entrywise against A1 = [[0, I], [−K_p, −K_v]]), and the conditioning the doc of
    /// [`SLOW_DESIGN`] states holds: R3/λ_min(R) ≈ 4.4 against ≈ 113 for the literature's gains.
    #[test]
    fn example_designs_solve_the_lyapunov_equation_and_their_conditioning() {
        for ([kp, kv, q1, q2], ratio) in [(SLOW_DESIGN, 4.4026), (LITERATURE, 113.00)] {
            let r = r_closed_form(&[kp], &[kv], &[q1], &[q2]);
            let a = a1(&[kp], &[kv]);
            let res = a.transpose() * &r + &r * &a;
            assert!((res[(0, 0)] + q1).abs() < 1e-12 && (res[(1, 1)] + q2).abs() < 1e-12);
            assert!(res[(0, 1)].abs() < 1e-12 && res[(1, 0)].abs() < 1e-12);
            let (lmin, _) = eig2(r[(0, 0)], r[(0, 1)], r[(1, 1)]);
            assert!(
                (r[(0, 0)] / lmin - ratio).abs() < 1e-3 * ratio,
                "R3/λ_min = {}",
                r[(0, 0)] / lmin
            );
        }
    }
}

//! Approximate computed torque (Lewis et al. §6.2): the computed-torque law evaluated with a
//! model θ̂ ≠ θ, τ = M̂(q)a + N̂(q, q̇), a = q̈_d + K_v ė + K_p e. The error obeys
//! ẋ = Ax + Bη, x = [e; ė], η = M⁻¹(ΔM a + ΔN), and the result is uniform ultimate boundedness.
//!
//! The book states UUB without a computable bound; the theorem here (derived by armgen, see
//! `docs/controllers/approximate-ct.md`) makes it explicit for every plant θ in the box
//! Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]:
//! ‖η‖ ≤ β‖Kx‖ + d0 + d1‖x‖ + d2‖x‖² from the certified model-error bounds
//! ([`armgen_certify::bounds::model_error`]), the bounded-real lemma for C = [βK; δW] (γ < 1, P; W = diag(wI, I)) gives
//! V̇ ≤ −δ²‖x‖² + c²(d0 + d1‖x‖ + d2‖x‖²)², c = γ/√(1 − γ²), hence a decrease annulus
//! ρ₋ < ‖Wx‖ < ρ₊ and the ultimate bound ‖e‖ ≤ ρ₋√(λ_max(P) λ_max((P⁻¹)_ee)).

use super::common::{self, num};
use super::model_error::{self, error_terms, theta_box, Terms};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, Condition, LmiEntry, LmiKind, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::lmi::l2gain::{certify_l2_gain, hinf_sweep};
use armgen_certify::lmi::statespace::StateSpace;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The approximate computed-torque theory.
pub struct ApproximateCt;

const SOURCE: &str =
    "derived by armgen (UUB of approximate computed torque, Lewis et al. (2004) §6.2)";

/// Relative safety on floating-point eigenvalues of P.
const EIG_SAFETY: f64 = 1e-9;

/// The numbers of the theorem for one gain set.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// β̂ = sup ‖M̂⁻¹ΔM‖ (certified upper end).
    pub beta_hat: f64,
    /// β = β̂/(1 − β̂).
    pub beta: f64,
    /// ‖η‖ ≤ β‖Kx‖ + d0 + d1‖x‖ + d2‖x‖².
    pub d: [f64; 3],
    /// δ of C = [βK; δW], W = diag(w I, I).
    pub delta: f64,
    /// w of W = diag(w I, I): the norm ‖Wx‖ = ‖[w e; ė]‖ the annulus is measured in.
    pub w: f64,
    /// Certified γ with ‖C(sI − A)⁻¹B‖∞ < γ.
    pub gamma: f64,
    /// γ/√(1 − γ²).
    pub c: f64,
    /// The BRL certificate P (2n×2n).
    pub p: DMatrix<f64>,
    /// Decrease annulus ρ₋ < ‖Wx‖ < ρ₊ (ρ₊ = ∞ when d2 = 0).
    pub rho: [f64; 2],
    /// λ_min, λ_max of W⁻¹PW⁻¹ (rounded outwards): λ_min‖Wx‖² ≤ V ≤ λ_max‖Wx‖².
    pub p_eigs: [f64; 2],
    /// λ_max of the e- and ė-blocks of P⁻¹ (rounded up).
    pub pinv_blocks: [f64; 2],
    /// Ultimate bound of ‖e‖, rad.
    pub e_ultimate: f64,
    /// The BRL report entry.
    pub lmi: LmiEntry,
}

impl Analysis {
    /// ‖Wx‖ for x = [e; ė].
    pub fn weighted_norm(&self, x: &[f64]) -> f64 {
        let n = x.len() / 2;
        x.iter()
            .enumerate()
            .map(|(i, v)| if i < n { (self.w * v).powi(2) } else { v * v })
            .sum::<f64>()
            .sqrt()
    }

    /// The V̇ bound of the theorem at ‖Wx‖ = `x`: −δ²x² + c²(d0 + d1x + d2x²)².
    pub fn vdot_bound(&self, x: f64) -> f64 {
        let r = self.d[0] + self.d[1] * x + self.d[2] * x * x;
        -self.delta * self.delta * x * x + self.c * self.c * r * r
    }
}

/// ‖[K_p K_v]‖₂ is not needed: the BRL works with K itself. K = [K_p, K_v] (n×2n).
fn k_matrix(kp: &[f64], kv: &[f64]) -> DMatrix<f64> {
    let n = kp.len();
    let mut k = DMatrix::zeros(n, 2 * n);
    for i in 0..n {
        k[(i, i)] = kp[i];
        k[(i, n + i)] = kv[i];
    }
    k
}

/// The error system (A, B, C = [βK; δW]), W = diag(wI, I).
fn loop_system(kp: &[f64], kv: &[f64], beta: f64, delta: f64, w: f64) -> Option<StateSpace> {
    let n = kp.len();
    let a = common::pd_error_system(kp, kv);
    let mut b = DMatrix::zeros(2 * n, n);
    for i in 0..n {
        b[(n + i, i)] = 1.0;
    }
    let mut c = DMatrix::zeros(3 * n, 2 * n);
    c.view_mut((0, 0), (n, 2 * n))
        .copy_from(&(k_matrix(kp, kv) * beta));
    for i in 0..2 * n {
        c[(n + i, i)] = if i < n { delta * w } else { delta };
    }
    StateSpace::new(a, b, c, DMatrix::zeros(3 * n, n)).ok()
}

/// The decrease annulus of δρ > c(d0 + d1ρ + d2ρ²), if any.
fn annulus(delta: f64, c: f64, d: [f64; 3]) -> Option<[f64; 2]> {
    let a1 = delta - c * d[1];
    if a1 <= 0.0 {
        return None;
    }
    if d[2] == 0.0 {
        return Some([c * d[0] / a1, f64::INFINITY]);
    }
    let disc = a1 * a1 - 4.0 * c * c * d[0] * d[2];
    if disc <= 0.0 {
        return None;
    }
    let s = disc.sqrt();
    // ρ₋ = 2c d0/(a1 + √disc): the stable form of the smaller root.
    Some([2.0 * c * d[0] / (a1 + s), (a1 + s) / (2.0 * c * d[2])])
}

/// Candidate δ: a log grid, kept where the frequency sweep (a lower bound of γ, so only a
/// filter) leaves γ < 1 and a decrease annulus; at most `MAX_CANDIDATES`, evenly spread.
fn delta_candidates(kp: &[f64], kv: &[f64], beta: f64, d: [f64; 3], w: f64) -> Vec<f64> {
    let scale = kp.iter().fold(f64::INFINITY, |m, &x| m.min(x));
    let ok: Vec<f64> = (0..40)
        .map(|k| scale * 1e-3 * 10f64.powf(k as f64 * 0.1))
        .filter(|&delta| {
            loop_system(kp, kv, beta, delta, w).is_some_and(|sys| {
                let g = hinf_sweep(&sys).lower_bound;
                g < 1.0 && annulus(delta, g / (1.0 - g * g).sqrt(), d).is_some()
            })
        })
        .collect();
    let step = ok.len().div_ceil(MAX_CANDIDATES).max(1);
    ok.into_iter().step_by(step).collect()
}

/// A necessary condition for the theorem's bounded-real step, with frequency-domain witnesses:
/// whatever δ, w and γ the lemma uses, γ > ‖[βK; δW](sI − A)⁻¹B‖∞ ≥ max(βγ_K, δγ_ė), with
/// γ_K = ‖K(sI − A)⁻¹B‖∞ and γ_ė = ‖[0 I](sI − A)⁻¹B‖∞ (sub-blocks of the stacked response; W
/// leaves ė unweighted). The decrease annulus needs δ > kc, k = d1 + 2√(d0 d2), c = γ/√(1 − γ²),
/// and with x = δγ_ė < 1 that is possible only if (βγ_K)² + (kγ_ė)² < 1 (both cases x ≥ βγ_K
/// and x < βγ_K reduce to it). Values of σ_max at sampled frequencies are attained, so they are
/// lower bounds of γ_K, γ_ė and make [`Obstruction::value`] ≥ 1 a proof that no δ, w works.
#[derive(Clone, Copy, Debug)]
pub struct Obstruction {
    /// β σ_max(K(jω_K I − A)⁻¹B) at the witness ω_K: a lower bound of βγ_K.
    pub beta_gamma_k: f64,
    /// The witness frequency of `beta_gamma_k`, rad/s (`None`: attained as ω → ∞).
    pub omega_k: Option<f64>,
    /// σ_max([0 I](jω_ė I − A)⁻¹B) at the witness ω_ė: a lower bound of γ_ė.
    pub gamma_ed: f64,
    /// The witness frequency of `gamma_ed`, rad/s.
    pub omega_ed: Option<f64>,
    /// k = d1 + 2√(d0 d2).
    pub k: f64,
    /// (βγ_K)² + (kγ_ė)² from the witnesses: ≥ 1 proves the bounded-real step impossible.
    pub value: f64,
}

/// The witnesses of [`Obstruction`] for these gains and model-error terms (frequency sweeps of
/// the two sub-blocks, [`hinf_sweep`]), `None` if a realization is not finite.
pub fn obstruction(kp: &[f64], kv: &[f64], beta: f64, d: [f64; 3]) -> Option<Obstruction> {
    let n = kp.len();
    let a = common::pd_error_system(kp, kv);
    let mut b = DMatrix::zeros(2 * n, n);
    let mut ed = DMatrix::zeros(n, 2 * n);
    for i in 0..n {
        b[(n + i, i)] = 1.0;
        ed[(i, n + i)] = 1.0;
    }
    let zero = || DMatrix::zeros(n, n);
    let sk =
        hinf_sweep(&StateSpace::new(a.clone(), b.clone(), k_matrix(kp, kv) * beta, zero()).ok()?);
    let se = hinf_sweep(&StateSpace::new(a, b, ed, zero()).ok()?);
    let k = d[1] + 2.0 * (d[0] * d[2]).sqrt();
    Some(Obstruction {
        beta_gamma_k: sk.lower_bound,
        omega_k: sk.omega_peak,
        gamma_ed: se.lower_bound,
        omega_ed: se.omega_peak,
        k,
        value: sk.lower_bound.powi(2) + (k * se.lower_bound).powi(2),
    })
}

/// Name of the necessary condition of [`Obstruction`] in the report.
pub const OBSTRUCTION_CONDITION: &str =
    "bounded-real lemma with C = [βK; δW] and a decrease annulus, \
     necessary for some δ, w: (βγ_K)² + (kγ_ė)² < 1, k = d1 + 2√(d0 d2)";

fn omega_text(w: Option<f64>) -> String {
    w.map_or("∞".into(), num)
}

/// Certified analyses tried per weight w (each one bounded-real LMI).
const MAX_CANDIDATES: usize = 6;

/// λ_max of the diagonal blocks of P⁻¹ (e-block, ė-block), rounded up.
fn inverse_blocks(p: &DMatrix<f64>) -> Option<[f64; 2]> {
    let n = p.nrows() / 2;
    let pi = p.clone().try_inverse()?;
    let blk = |o: usize| {
        let b = pi.view((o, o), (n, n)).clone_owned();
        let b = (&b + b.transpose()) * 0.5;
        b.symmetric_eigenvalues().max() * (1.0 + EIG_SAFETY)
    };
    Some([blk(0), blk(n)])
}

impl Theory for ApproximateCt {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("approximate-ct").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Approximate computed torque: uniform ultimate boundedness under parameter error, with an explicit bound"
                .into(),
            statement: "With τ = M̂(q)(q̈_d + K_v ė + K_p e) + N̂(q, q̇) (the model at θ̂) and the plant at any \
                        θ ∈ Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|}, x = [e; ė] obeys ẋ = Ax + Bη, \
                        η = M⁻¹(ΔM a + ΔN), ΔM = M − M̂, ΔN = N − N̂. With β̂ = sup‖M̂⁻¹ΔM‖ < 1, \
                        β = β̂/(1 − β̂), ν_G = sup‖M̂⁻¹ΔG‖, ‖M̂⁻¹ΔC(q,q̇)q̇‖ ≤ ν_C‖q̇‖² and ‖q̇‖ ≤ V_M + ‖x‖: \
                        ‖η‖ ≤ β‖Kx‖ + d0 + d1‖x‖ + d2‖x‖², K = [K_p K_v], d0 = βQ_M + (ν_G + ν_C V_M²)/(1 − β̂) \
                        + ΔF_max/μ1, d1 = 2ν_C V_M/(1 − β̂), d2 = ν_C/(1 − β̂). If the bounded-real lemma \
                        certifies ‖C(sI − A)⁻¹B‖∞ < γ < 1 for C = [βK; δW], W = diag(wI, I), with P, then V = xᵀPx has \
                        V̇ ≤ −δ²‖Wx‖² + c²(d0 + d1‖Wx‖ + d2‖Wx‖²)², c = γ/√(1 − γ²) (r grows with ‖ė‖ ≤ ‖Wx‖), \
                        negative on ρ₋ < ‖Wx‖ < ρ₊. With λ_min‖Wx‖² ≤ V ≤ λ_max‖Wx‖² (eigenvalues of W⁻¹PW⁻¹): if \
                        λ_maxρ₋² < λ_minρ₊² and V(x(0)) < λ_minρ₊², x is uniformly ultimately \
                        bounded: ‖e(t)‖ ≤ ρ₋√(λ_max·λ_max((P⁻¹)_ee)) after a finite time, provided q̇ \
                        stays in the speed box where the bounds hold (checked). [Derived by armgen; the \
                        book states UUB without a bound.]"
                .into(),
            source: "Lewis, Dawson, Abdallah (2004) §6.2 (approximate computed torque, UUB); bounds in the \
                     style of Spong & Vidyasagar (1987); bounded-real lemma"
                .into(),
            derivation_link: "../../../docs/controllers/approximate-ct.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "No disturbance; q, q̇ measured; q_d with bounded q̇_d, q̈_d (V_M, Q_M from the trajectory).".into(),
            "The bounds hold on the region: q in its box, q̇ in the speed box (checked along the \
             invariant set)."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(400.0)),
            ("kv", GainValue::Scalar(60.0)),
            ("theta_error", GainValue::Scalar(0.05)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let eps = 0.05;
        let theta_hat = arm.theta_nominal();
        let theta_plant: Vec<f64> = theta_box(arm, &theta_hat, eps)
            .iter()
            .map(|iv| iv.hi())
            .collect();
        Scenario {
            duration: 10.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0: (0..n).map(|i| traj.joint(i, 0.0)[0] - 0.05).collect(),
            qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
            theta_plant,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ the \
                 controller uses (a corner of Θ for ε_θ = 0.05). No disturbance. Desired trajectory {}; \
                 q(0) = q_d(0) − 0.05 rad per joint, q̇(0) = q̇_d(0). Command held over each control period.",
                arm.name,
                num(100.0 * eps),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn sampled_loop(
        &self,
        ctx: &Context<'_>,
        gains: &Gains,
    ) -> Result<crate::sampled::SampledLoop, String> {
        let (kp, kv) = (gains.diagonal("kp"), gains.diagonal("kv"));
        crate::sampled::model_error_ct(ctx, &self.scenario(ctx.arm), gains, &kp, &kv)
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
            needs("beta_hat", "β̂ = sup"),
            needs("gamma", "γ < 1"),
            needs("decrease", "δ − c d1 > 0"),
            needs("annulus", "λ_max ρ₋²"),
            needs("initial", "V(x(0))"),
            needs("speed_room", "sup ‖ė‖ on the invariant set"),
            needs("bounded_real", "bounded-real lemma of the error loop"),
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
        let eps = gains.scalar("theta_error");
        let (mb, t) = match error_terms(ctx, &sc, eps) {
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
        // This theory's report words two rows more fully than the shared ones.
        for (k, b, d) in [
            (
                "beta_hat",
                &mb.beta_hat,
                "sup ‖M̂⁻¹ΔM‖₂ over the region and Θ (relative inertia error), 1",
            ),
            (
                "nu_c",
                &mb.nu_c,
                "ν_C with ‖M̂⁻¹ΔC(q,q̇)q̇‖ ≤ ν_C‖q̇‖², over the region and Θ, 1/rad",
            ),
        ] {
            out.bounds.insert(k.into(), common::bound_entry(b, d));
        }
        let Terms {
            bh,
            beta,
            d,
            vm,
            qm,
            nu_g,
            nu_c,
            minv,
        } = t;
        if !(bh < 1.0 && d.iter().all(|x| x.is_finite())) {
            out.certificates = "β̂ ≥ 1 or an unbounded constant: no small-gain argument.".into();
            return out;
        }
        let Some(a) = analyse(&kp, &kv, bh, beta, d) else {
            out.conditions
                .push(obstruction_condition(&kp, &kv, beta, d));
            return out;
        };
        out.lmis.push(a.lmi.clone().decided_by("kv"));
        out.conditions.push(common::exact(
            "γ < 1 (bounded-real lemma for C = [βK; δW]: the loop gain of the inertia error is below 1)",
            SOURCE,
            a.gamma,
            Relation::Lt,
            1.0,
        )
        .decided_by("kv"));
        out.conditions.push(
            common::exact(
                "δ − c d1 > 0 (decrease dominates the speed-dependent error)",
                SOURCE,
                a.delta - a.c * d[1],
                Relation::Gt,
                0.0,
            )
            .decided_by("kv"),
        );
        out.conditions.push(common::exact(
            "λ_max ρ₋² < λ_min ρ₊², λ of W⁻¹PW⁻¹ (the ultimate set lies inside the decrease annulus)",
            SOURCE,
            a.p_eigs[1] * a.rho[0] * a.rho[0],
            Relation::Lt,
            a.p_eigs[0] * a.rho[1] * a.rho[1],
        )
        .decided_by("kv"));
        let x0v: Vec<f64> = (0..2 * n)
            .map(|k| {
                let i = k % n;
                let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
                if k < n {
                    qd - sc.q0[i]
                } else {
                    qdd - sc.qd0[i]
                }
            })
            .collect();
        let x0 = a.weighted_norm(&x0v);
        let v0 = a.p_eigs[1] * x0 * x0;
        out.conditions.push(
            common::exact(
                "V(x(0)) ≤ λ_max‖Wx(0)‖² < λ_min ρ₊² (the scenario's initial error is covered)",
                SOURCE,
                v0,
                Relation::Lt,
                a.p_eigs[0] * a.rho[1] * a.rho[1],
            )
            .decided_by("kv"),
        );
        // Speed: |q̇ᵢ| ≤ |q̇_d,i| + ‖ė‖ with ‖ė‖² ≤ V_c λ_max((P⁻¹)_ėė) on V ≤ V_c.
        let vc = v0.max(a.p_eigs[1] * a.rho[0] * a.rho[0]);
        let ed_sup = (vc * a.pinv_blocks[1]).sqrt();
        let speed_room = common::speed_room(ctx.arm, &sc.trajectory);
        out.conditions.push(common::exact(
            "sup ‖ė‖ on the invariant set ≤ room of q̇_d in the speed box (the bounds stay valid)",
            SOURCE,
            ed_sup,
            Relation::Le,
            speed_room,
        )
        .decided_by("kv"));
        let e_sup = (vc * a.pinv_blocks[0]).sqrt();
        let q_room = common::trajectory_room(ctx.arm, &sc.trajectory);
        let full_turn = common::every_box_full_turn(ctx.arm);
        if !full_turn {
            out.conditions.push(
                common::exact(
                    "sup ‖e‖ on the invariant set ≤ room of q_d in the q box",
                    SOURCE,
                    e_sup,
                    Relation::Le,
                    q_room,
                )
                // The position error over the invariant set shrinks with the stiffness k_p.
                .decided_by("kp"),
            );
        }
        out.certificates = format!(
            "Model error over Θ (ε_θ = {}): β̂ ≤ {}, β ≤ {}, ν_G ≤ {}, ν_C ≤ {}, 1/μ1 ≤ {}; trajectory V_M = {}, \
             Q_M = {}. Error-input bound ‖η‖ ≤ β‖Kx‖ + {} + {}‖x‖ + {}‖x‖².\n\n\
             Bounded-real lemma with δ = {}: γ = {} (certified), c = γ/√(1 − γ²) = {}; W⁻¹PW⁻¹ has λ ∈ [{}, {}].\n\n\
             Decrease annulus {} < ‖Wx‖ < {} (w = {}). **Ultimate bound: ‖e‖ ≤ {} rad** (ρ₋√(λ_max λ_max((P⁻¹)_ee))); \
             on the invariant set from x(0) (‖Wx(0)‖ = {}): ‖e‖ ≤ {}, ‖ė‖ ≤ {}.",
            num(eps),
            num(bh),
            num(beta),
            num(nu_g),
            num(nu_c),
            num(minv),
            num(vm),
            num(qm),
            num(d[0]),
            num(d[1]),
            num(d[2]),
            num(a.delta),
            num(a.gamma),
            num(a.c),
            num(a.p_eigs[0]),
            num(a.p_eigs[1]),
            num(a.rho[0]),
            num(a.rho[1]),
            num(a.w),
            num(a.e_ultimate),
            num(x0),
            num(e_sup),
            num(ed_sup)
        );
        out.claims = vec![
            Claim::sup("sup ‖e‖ on the invariant set from x(0)", Signal::E, e_sup),
            Claim::sup("sup ‖ė‖ on the invariant set from x(0)", Signal::Ed, ed_sup),
            Claim::ultimate("ultimate bound on ‖e‖", Signal::E, a.e_ultimate),
        ];
        crate::sampled::carry_claims(&mut out, ctx, &sc, [&kp, &kv], &t);
        let (rows, bounds) =
            crate::effort::inverse_dynamics_rows(ctx, &sc, [&kp, &kv], &out.claims, (SOURCE, "kp"));
        out.conditions.extend(rows);
        out.bounds.extend(bounds);
        out
    }
}

/// The report's condition when no δ of the grid certifies the bounded-real step: the necessary
/// condition of [`Obstruction`] with its witnesses. FAIL when the witnesses violate it (a proof);
/// INCONCLUSIVE when it holds, since the grid is then not known to have missed nothing.
fn obstruction_condition(kp: &[f64], kv: &[f64], beta: f64, d: [f64; 3]) -> Condition {
    let terms = format!(
        "β = {}, d = [{}, {}, {}]",
        num(beta),
        num(d[0]),
        num(d[1]),
        num(d[2])
    );
    let Some(o) = obstruction(kp, kv, beta, d) else {
        let mut c = common::exact(OBSTRUCTION_CONDITION, SOURCE, f64::NAN, Relation::Lt, 1.0);
        c.note = Some(format!(
            "the error loop's realization is not finite ({terms}): no frequency response to bound"
        ));
        return c.decided_by("kv");
    };
    let mut c = common::exact(OBSTRUCTION_CONDITION, SOURCE, o.value, Relation::Lt, 1.0);
    let witnesses = format!(
        "βγ_K ≥ {} at ω = {} rad/s, γ_ė ≥ {} at ω = {} rad/s (witnesses: σ_max of the frequency \
         response there), k = {} ({terms})",
        num(o.beta_gamma_k),
        omega_text(o.omega_k),
        num(o.gamma_ed),
        omega_text(o.omega_ed),
        num(o.k)
    );
    match c.verdict {
        Verdict::Fail => {
            c.note = Some(format!(
                "{witnesses}: every δ, w has γ ≥ max(βγ_K, δγ_ė), and a decrease annulus needs \
                 δ > kγ/√(1 − γ²), so no bounded-real certificate with γ < 1 and an annulus exists; \
                 raise K_v (γ_ė = max_i 1/k_v,i), or reduce ε_θ"
            ));
        }
        Verdict::Pass => {
            c.verdict = Verdict::Inconclusive;
            c.note = Some(format!(
                "{witnesses}: the necessary condition holds, but no δ of the grid gave a certified \
                 γ < 1 with a non-empty decrease annulus, so the theorem's step is not shown"
            ));
        }
        Verdict::Inconclusive => {}
    }
    // γ_ė, the ė-part of the loop's response, peaks at 1/k_v (at ω = √k_p): k_v is what a user raises.
    c.decided_by("kv")
}

/// The analysis of the report for these gains (recomputes the bounds): for tests and tools.
pub fn analysis(ctx: &Context<'_>, gains: &Gains) -> Option<Analysis> {
    let sc = ApproximateCt.scenario(ctx.arm);
    let (_, t) = error_terms(ctx, &sc, gains.scalar("theta_error")).ok()?;
    if t.bh.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    analyse(
        &gains.diagonal("kp"),
        &gains.diagonal("kv"),
        t.bh,
        t.beta,
        t.d,
    )
}

/// The small-gain analysis for given gains and bounds (see the module docs): of the certified
/// candidates δ, the one with the smallest bound on ‖ė‖ over the ultimate set (the speed check
/// is the binding one on the bundled arms).
pub fn analyse(kp: &[f64], kv: &[f64], beta_hat: f64, beta: f64, d: [f64; 3]) -> Option<Analysis> {
    // W = I, and W balancing e against ė at the loop's natural frequency √k_p.
    let wn = kp.iter().fold(f64::INFINITY, |m, &x| m.min(x)).sqrt();
    [1.0, wn]
        .into_iter()
        .flat_map(|w| {
            delta_candidates(kp, kv, beta, d, w)
                .into_iter()
                .map(move |delta| (w, delta))
        })
        .filter_map(|(w, delta)| analyse_at(kp, kv, beta_hat, beta, d, delta, w))
        .min_by(|a, b| {
            let ed = |x: &Analysis| x.rho[0] * (x.p_eigs[1] * x.pinv_blocks[1]).sqrt();
            ed(a).total_cmp(&ed(b))
        })
}

/// The analysis at one δ, if the bounded-real LMI certifies γ < 1 and the annulus exists.
pub fn analyse_at(
    kp: &[f64],
    kv: &[f64],
    beta_hat: f64,
    beta: f64,
    d: [f64; 3],
    delta: f64,
    w: f64,
) -> Option<Analysis> {
    let sys = loop_system(kp, kv, beta, delta, w)?;
    let r = certify_l2_gain(&sys).ok()?;
    let gamma = r.gamma_certified?;
    let n2 = sys.states();
    let p = DMatrix::from_fn(n2, n2, |i, j| r.p.as_ref().map_or(f64::NAN, |p| p[i][j]));
    let entry = LmiEntry {
        id: None,
        role: crate::checks::Role::Check,
        gain: None,
        name: "bounded-real lemma of the error loop, C = [βK; δW]".into(),
        kind: LmiKind::L2Gain,
        a: Some(armgen_certify::lmi::linalg::rows(&sys.a)),
        b: Some(armgen_certify::lmi::linalg::rows(&sys.b)),
        c: Some(armgen_certify::lmi::linalg::rows(&sys.c)),
        d: None,
        p: r.p.clone(),
        value: Some(gamma),
        verdict: r.verdict,
        min_eig: r.p_eigenvalues.as_ref().and_then(|e| e.first().copied()),
        tolerance: None,
        note: Some(format!("δ = {}, w = {}; {}", num(delta), num(w), r.reason)),
    };
    if r.verdict != Verdict::Pass || gamma.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    let c = gamma / (1.0 - gamma * gamma).sqrt() * (1.0 + 1e-12);
    let rho = annulus(delta, c, d)?;
    let n = n2 / 2;
    let winv = DMatrix::from_fn(n2, n2, |i, j| match (i == j, i < n) {
        (true, true) => 1.0 / w,
        (true, false) => 1.0,
        _ => 0.0,
    });
    let pw = &winv * &p * &winv;
    let e = ((&pw + pw.transpose()) * 0.5).symmetric_eigenvalues();
    let p_eigs = [e.min() * (1.0 - EIG_SAFETY), e.max() * (1.0 + EIG_SAFETY)];
    if p_eigs[0].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let pinv_blocks = inverse_blocks(&p)?;
    Some(Analysis {
        beta_hat,
        beta,
        d,
        delta,
        w,
        gamma,
        c,
        e_ultimate: rho[0] * (p_eigs[1] * pinv_blocks[0]).sqrt(),
        p,
        rho,
        p_eigs,
        pinv_blocks,
        lmi: entry,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;
    use std::path::PathBuf;

    fn two_link() -> Arm {
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../generated/src/two_link/arm.toml");
        armgen_gen::describe::load(&path)
            .expect("the bundled two-link arm")
            .0
    }

    /// σ_max(C(jωI − A)⁻¹B) by a complex SVD of nalgebra, for the per-joint loop
    /// ë + k_v ė + k_p e = η written out by hand (not through [`common::pd_error_system`]).
    fn sigma_max(kp: &[f64], kv: &[f64], c: &DMatrix<f64>, omega: f64) -> f64 {
        let n = kp.len();
        let mut a = DMatrix::<Complex<f64>>::zeros(2 * n, 2 * n);
        let mut b = DMatrix::<Complex<f64>>::zeros(2 * n, n);
        for i in 0..n {
            a[(i, n + i)] = Complex::new(1.0, 0.0);
            a[(n + i, i)] = Complex::new(-kp[i], 0.0);
            a[(n + i, n + i)] = Complex::new(-kv[i], 0.0);
            b[(n + i, i)] = Complex::new(1.0, 0.0);
        }
        let jw = DMatrix::<Complex<f64>>::identity(2 * n, 2 * n) * Complex::new(0.0, omega);
        let x = (jw - a).lu().solve(&b).expect("jω is not a pole");
        let g = c.map(|v| Complex::new(v, 0.0)) * x;
        g.svd(false, false).singular_values.max()
    }

    #[test]
    fn a_failed_bounded_real_step_has_a_finite_witnessed_lhs() {
        let arm = two_link();
        let dynamics = armgen_gen::dynamics::derive(&arm);
        let ctx = Context::new(&arm, &dynamics);
        let spec = ApproximateCt.spec();
        let input = controllers::gains::input(&[
            ("kp", GainValue::Scalar(4.0)),
            ("kv", GainValue::Scalar(1.0)),
            ("theta_error", GainValue::Scalar(0.05)),
        ]);
        let gains = Gains::resolve(spec, arm.dof(), arm.params.len(), &input).unwrap();
        let checks = ApproximateCt.check(&ctx, &gains);
        for c in &checks.conditions {
            assert!(
                c.lhs.is_finite() && c.rhs.is_finite() && c.margin.is_finite(),
                "{}: {} {} {}",
                c.name,
                c.lhs,
                c.rhs,
                c.margin
            );
        }
        let c = checks
            .conditions
            .iter()
            .find(|c| c.name == OBSTRUCTION_CONDITION)
            .expect("the bounded-real condition");
        assert_eq!(c.verdict, Verdict::Fail);
        assert!(c.lhs >= 1.0, "{}", c.lhs);
        assert_eq!(c.gain.as_deref(), Some("kv"));
        let note = c.note.as_deref().unwrap();
        assert!(
            note.contains("(witnesses") && !note.contains("NaN"),
            "{note}"
        );

        // Recompute both witnesses at their frequencies, independently of the sweep.
        let sc = ApproximateCt.scenario(&arm);
        let (_, t) = error_terms(&ctx, &sc, 0.05).unwrap();
        let (kp, kv) = (gains.diagonal("kp"), gains.diagonal("kv"));
        let o = obstruction(&kp, &kv, t.beta, t.d).unwrap();
        let n = arm.dof();
        let mut k = DMatrix::zeros(n, 2 * n);
        let mut ed = DMatrix::zeros(n, 2 * n);
        for i in 0..n {
            k[(i, i)] = kp[i] * t.beta;
            k[(i, n + i)] = kv[i] * t.beta;
            ed[(i, n + i)] = 1.0;
        }
        let sk = sigma_max(&kp, &kv, &k, o.omega_k.unwrap());
        let se = sigma_max(&kp, &kv, &ed, o.omega_ed.unwrap());
        assert!((sk - o.beta_gamma_k).abs() <= 1e-9 * sk, "{sk} {o:?}");
        assert!((se - o.gamma_ed).abs() <= 1e-9 * se, "{se} {o:?}");
        let k_ind = t.d[1] + 2.0 * (t.d[0] * t.d[2]).sqrt();
        let value = sk * sk + (k_ind * se).powi(2);
        assert!((value - c.lhs).abs() <= 1e-9 * value, "{value} {}", c.lhs);
        assert!(value >= 1.0);
        // The ė block of a decoupled loop peaks at 1/k_v (at ω = √k_p): the witness is near it.
        assert!(
            se <= 1.0 / kv[0] * (1.0 + 1e-9) && se >= 0.99 / kv[0],
            "{se}"
        );
    }
}

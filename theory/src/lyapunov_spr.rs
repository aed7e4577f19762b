//! Static Lyapunov design with SPR output (Lewis et al., Theorem 5.2-1; the book's statement was
//! not recovered): nominal computed torque τ = M̂(q)(q̈_d + K_v ė + K_p e) + N̂(q, q̇)
//! with K_v = 2aI, K_p = 4aI, so that u = −2a r with r = ė + 2e, and each joint's
//! (s + 2)/(s² + 2as + 4a) is SPR for a > 1.
//!
//! The theorem checked here is armgen's derivation (see `docs/controllers/lyapunov-spr.md`):
//! x = [e; ė], ẋ = Ax + Bη, η = M⁻¹(ΔM a_cmd + ΔN), ‖η‖ ≤ δ + μ1‖x‖ + μ2‖x‖² from the certified
//! model-error bounds ([`crate::model_error::error_terms`]; δ = d0, μ1 = β‖K‖ + d1, μ2 = d2).
//! A KYP solution P ≻ 0, PB = Cᵀ (C = [2I, I], so BᵀPx = r), Q = −(AᵀP + PA) ≻ 0 gives for
//! V = xᵀPx: V̇ ≤ −λ_min(Q)‖x‖² + 2‖PB‖‖x‖(δ + μ1‖x‖ + μ2‖x‖²), negative on an annulus
//! r₋ < ‖x‖ < r₊ iff (λ_min(Q) − 2μ1‖PB‖)² > 16μ2δ‖PB‖²: local uniform ultimate boundedness with
//! the region of attraction V < λ_min(P) r₊² and the ultimate set V ≤ λ_max(P) r₋².
//!
//! P is block-diagonal by joint: P = P₁ ⊗ I with P₁ = [[p, 2], [2, 1]] (every solution of
//! P₁B₁ = C₁ᵀ up to a positive scale, which the condition does not see); p = 8a gives the closed
//! form Q₁ = diag(16a, 4a − 4). p is chosen on a grid to minimise the ultimate bound of ‖e‖, and the
//! chosen P is re-checked on the full 2n × 2n matrices before any PASS.

use super::common::{self, num};
use super::model_error::{self, error_terms, theta_box, Terms};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, LmiEntry, LmiKind, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::lmi::linalg::{kron, rows};
use armgen_certify::lmi::spr::certify_spr;
use armgen_certify::lmi::statespace::StateSpace;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The Lyapunov-SPR theory.
pub struct LyapunovSpr;

const SOURCE: &str = "derived by armgen (Lewis et al. (2004) Theorem 5.2-1 not recovered; \
                      bounds after Spong & Vidyasagar (1987))";

/// Relative safety on floating-point eigenvalues (lower ends shrunk, upper ends grown).
const EIG_SAFETY: f64 = 1e-9;

/// The model error of the simulated plant (and of the example `theta_error`), relative.
pub const SCENARIO_EPS: f64 = 0.02;

/// Candidates for p of P₁ = [[p, 2], [2, 1]] inside the interval where Q₁ ≻ 0.
const P_GRID: usize = 120;

/// The numbers of the theorem for one gain `a` and one set of model-error terms.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The scalar gain a (K_v = 2aI, K_p = 4aI).
    pub a: f64,
    /// p of the per-joint P₁ = [[p, 2], [2, 1]].
    pub p11: f64,
    /// P = P₁ ⊗ I (2n × 2n, x = [e; ė]).
    pub p: DMatrix<f64>,
    /// λ_min(Q), Q = −(AᵀP + PA), from the full matrix (rounded down).
    pub q_min: f64,
    /// ‖PB‖₂ (rounded up).
    pub pb_norm: f64,
    /// ‖PB − Cᵀ‖_F of the full matrices (the KYP equality, at rounding level).
    pub kyp_residual: f64,
    /// δ, μ1, μ2 of ‖η‖ ≤ δ + μ1‖x‖ + μ2‖x‖².
    pub delta: f64,
    /// μ1 = β‖K‖ + d1.
    pub mu1: f64,
    /// μ2 = d2.
    pub mu2: f64,
    /// λ_min(Q) − 2μ1‖PB‖.
    pub slope: f64,
    /// (λ_min(Q) − 2μ1‖PB‖)² − 16μ2δ‖PB‖² (the annulus discriminant).
    pub disc: f64,
    /// The decrease annulus r₋ < ‖x‖ < r₊ (r₊ = ∞ when μ2 = 0); NaN if empty.
    pub radii: [f64; 2],
    /// λ_min(P), λ_max(P) (rounded outwards).
    pub p_eigs: [f64; 2],
    /// λ_max of the e- and ė-blocks of P⁻¹ (rounded up).
    pub pinv_blocks: [f64; 2],
    /// Ultimate bound of ‖e‖: √(λ_max(P) r₋² λ_max((P⁻¹)_ee)), rad.
    pub e_ultimate: f64,
    /// The region of attraction: V < λ_min(P) r₊².
    pub v_outer: f64,
    /// The ultimate level: V ≤ λ_max(P) r₋².
    pub v_inner: f64,
}

impl Analysis {
    /// V = xᵀPx.
    pub fn v(&self, x: &[f64]) -> f64 {
        let x = nalgebra::DVector::from_column_slice(x);
        (x.transpose() * &self.p * &x)[(0, 0)]
    }

    /// The theorem's bound on V̇ at ‖x‖ = `s`: −λ_min(Q)s² + 2‖PB‖s(δ + μ1 s + μ2 s²).
    pub fn vdot_bound(&self, s: f64) -> f64 {
        -self.q_min * s * s
            + 2.0 * self.pb_norm * s * (self.delta + self.mu1 * s + self.mu2 * s * s)
    }

    /// Whether the annulus is non-empty and the ultimate level set lies inside it.
    pub fn annulus_ok(&self) -> bool {
        self.slope > 0.0 && self.disc > 0.0 && self.v_inner < self.v_outer
    }
}

/// The per-joint SPR system (s + 2)/(s² + 2as + 4a): A₁ = [[0, 1], [−4a, −2a]], B₁ = [0; 1],
/// C₁ = [2, 1]; `n` copies of it in the ordering x = [e; ė] (A = pd_error_system(4a, 2a)).
pub fn spr_system(a: f64, n: usize) -> Option<StateSpace> {
    let am = common::pd_error_system(&vec![4.0 * a; n], &vec![2.0 * a; n]);
    let mut b = DMatrix::zeros(2 * n, n);
    let mut c = DMatrix::zeros(n, 2 * n);
    for i in 0..n {
        b[(n + i, i)] = 1.0;
        c[(i, i)] = 2.0;
        c[(i, n + i)] = 1.0;
    }
    StateSpace::new(am, b, c, DMatrix::zeros(n, n)).ok()
}

/// P₁ = [[p, 2], [2, 1]]: with B₁ = [0; 1], P₁B₁ = [2; 1] = C₁ᵀ.
pub fn p1(p: f64) -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[p, 2.0, 2.0, 1.0])
}

/// Q₁ = −(A₁ᵀP₁ + P₁A₁) = [[16a, 8a − p], [8a − p, 4a − 4]] (closed form).
pub fn q1_closed_form(a: f64, p: f64) -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[16.0 * a, 8.0 * a - p, 8.0 * a - p, 4.0 * a - 4.0])
}

/// The interval of p where Q₁ ≻ 0 and P₁ ≻ 0: |p − 8a| < 8√(a(a − 1)), p > 4 (empty for a ≤ 1).
pub fn p_interval(a: f64) -> Option<[f64; 2]> {
    if a <= 1.0 {
        return None;
    }
    let h = 8.0 * (a * (a - 1.0)).sqrt();
    let lo = (8.0 * a - h).max(4.0);
    let hi = 8.0 * a + h;
    (hi > lo).then_some([lo, hi])
}

/// ‖K‖₂ for K = [4aI, 2aI]: a√20.
pub fn k_norm(a: f64) -> f64 {
    a * 20f64.sqrt()
}

/// The analysis at one p (full-matrix eigenvalues; `None` if P or Q is not certified definite).
pub fn analyse_at(a: f64, p: f64, n: usize, beta: f64, d: [f64; 3]) -> Option<Analysis> {
    let sys = spr_system(a, n)?;
    let id = DMatrix::identity(n, n);
    let pm = kron(&p1(p), &id);
    let q = -(sys.a.transpose() * &pm + &pm * &sys.a);
    let q = (&q + q.transpose()) * 0.5;
    let q_min = q.symmetric_eigenvalues().min() * (1.0 - EIG_SAFETY) - 1e-14 * q.norm();
    let pe = pm.symmetric_eigenvalues();
    let p_eigs = [pe.min() * (1.0 - EIG_SAFETY), pe.max() * (1.0 + EIG_SAFETY)];
    if !(q_min > 0.0 && p_eigs[0] > 0.0) {
        return None;
    }
    let pb = &pm * &sys.b;
    let kyp_residual = (&pb - sys.c.transpose()).norm();
    let pb_norm = pb.singular_values().max() * (1.0 + EIG_SAFETY);
    let pinv = pm.clone().try_inverse()?;
    let blk = |o: usize| {
        let b = pinv.view((o, o), (n, n)).clone_owned();
        ((&b + b.transpose()) * 0.5).symmetric_eigenvalues().max() * (1.0 + EIG_SAFETY)
    };
    let pinv_blocks = [blk(0), blk(n)];
    let up = 1.0 + 1e-12;
    let (delta, mu1, mu2) = (d[0], (beta * k_norm(a) + d[1]) * up, d[2]);
    let c = pb_norm;
    let slope = q_min - 2.0 * mu1 * c;
    let disc = slope * slope - 16.0 * mu2 * delta * c * c;
    let radii = if slope <= 0.0 || disc <= 0.0 {
        [f64::NAN, f64::NAN]
    } else if mu2 == 0.0 {
        [2.0 * delta * c / slope, f64::INFINITY]
    } else {
        let s = disc.sqrt();
        // r₋ = 4δc/(slope + √disc): the stable form of the smaller root.
        [4.0 * delta * c / (slope + s), (slope + s) / (4.0 * mu2 * c)]
    };
    let v_inner = p_eigs[1] * radii[0] * radii[0];
    let v_outer = p_eigs[0] * radii[1] * radii[1];
    Some(Analysis {
        a,
        p11: p,
        p: pm,
        q_min,
        pb_norm,
        kyp_residual,
        delta,
        mu1,
        mu2,
        slope,
        disc,
        radii,
        p_eigs,
        pinv_blocks,
        e_ultimate: (v_inner * pinv_blocks[0]).sqrt(),
        v_outer,
        v_inner,
    })
}

/// The analysis with p chosen on a log grid of [`p_interval`] (plus the closed form p = 8a): of
/// the candidates whose annulus holds the ultimate level set and whose region of attraction
/// contains V0 = `x0`ᵀPx0, the one with the smallest ultimate bound of ‖e‖; if none, the closed
/// form (whose λ_min(Q) = 4a − 4 is the largest possible, so it decides the annulus condition).
pub fn analyse(a: f64, n: usize, beta: f64, d: [f64; 3], x0: &[f64]) -> Option<Analysis> {
    let [lo, hi] = p_interval(a)?;
    let (llo, lhi) = ((lo * (1.0 + 1e-6)).ln(), (hi * (1.0 - 1e-6)).ln());
    let closed = analyse_at(a, 8.0 * a, n, beta, d);
    (0..=P_GRID)
        .map(|k| (llo + (lhi - llo) * k as f64 / P_GRID as f64).exp())
        .filter_map(|p| analyse_at(a, p, n, beta, d))
        .chain(closed.clone())
        .filter(|an| an.annulus_ok() && an.v(x0) < an.v_outer)
        .min_by(|x, y| x.e_ultimate.total_cmp(&y.e_ultimate))
        .or(closed)
}

/// The smallest a (to 0.1 %) for which the annulus and region-of-attraction conditions hold, by
/// bisection on [1, 10⁶] (both conditions improve with a for fixed model-error terms); `None` if
/// even 10⁶ does not suffice.
pub fn smallest_a(n: usize, beta: f64, d: [f64; 3], x0: &[f64]) -> Option<f64> {
    let ok = |a: f64| {
        analyse(a, n, beta, d, x0).is_some_and(|an| an.annulus_ok() && an.v(x0) < an.v_outer)
    };
    let (mut lo, mut hi) = (1.0, 1e6);
    if !ok(hi) {
        return None;
    }
    while hi / lo > 1.001 {
        let mid = (lo * hi).sqrt();
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// The analysis of the report for these gains (recomputes the bounds): for tests and tools.
pub fn analysis(ctx: &Context<'_>, gains: &Gains) -> Option<Analysis> {
    let sc = LyapunovSpr.scenario(ctx.arm);
    let (_, t) = error_terms(ctx, &sc, gains.scalar("theta_error")).ok()?;
    if t.bh.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    analyse(
        gains.scalar("a"),
        ctx.n(),
        t.beta,
        t.d,
        &common::initial_error(&sc),
    )
}

/// The SPR certificate of (s + 2)/(s² + 2as + 4a) per joint (KYP lemma) as a report entry.
fn spr_entry(a: f64, n: usize) -> LmiEntry {
    let name = "G(s) = C(sI − A)⁻¹B = diag((s + 2)/(s² + 2as + 4a)) SPR, C = [2I, I] (KYP lemma)";
    let mut entry = LmiEntry {
        id: None,
        role: crate::checks::Role::Check,
        gain: None,
        name: name.into(),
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
        note: None,
    };
    let Some(sys) = spr_system(a, n) else {
        entry.note = Some("the realisation has non-finite entries".into());
        return entry;
    };
    entry.a = Some(rows(&sys.a));
    entry.b = Some(rows(&sys.b));
    entry.c = Some(rows(&sys.c));
    entry.d = Some(rows(&sys.d));
    match certify_spr(&sys) {
        Ok(r) => {
            entry.p = r.p.clone();
            entry.verdict = r.verdict;
            entry.min_eig = r.p_eigenvalues.as_ref().and_then(|e| e.first().copied());
            entry.value = r.margin;
            entry.tolerance = r.equality_residual.map(|(_, tol)| tol);
            entry.note = Some(format!(
                "KYP form {:?}; value = the solver's common margin t (P ⪰ tI, −(AᵀP + PA) ⪰ tI). {} \
                 Frequency-domain cross-check: {}",
                r.form, r.reason, r.frequency.summary
            ));
        }
        Err(e) => entry.note = Some(format!("the KYP LMI could not be set up: {e}")),
    }
    entry
}

impl Theory for LyapunovSpr {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("lyapunov-spr").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Static Lyapunov design with SPR output: local uniform ultimate boundedness with explicit radii"
                .into(),
            statement: "With τ = M̂(q)(q̈_d + K_v ė + K_p e) + N̂(q, q̇) (the model at θ̂), K_v = 2aI, K_p = 4aI, and \
                        the plant at any θ ∈ Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|}, x = [e; ė] obeys ẋ = Ax + Bη, \
                        A = [[0, I], [−4aI, −2aI]], B = [0; I], η = M⁻¹(ΔM a_cmd + ΔN), and the certified bounds \
                        give ‖η‖ ≤ δ + μ1‖x‖ + μ2‖x‖² with δ = d0, μ1 = β‖K‖ + d1 (‖K‖ = a√20), μ2 = d2 (the terms \
                        of approximate-ct). For a > 1, G(s) = C(sI − A)⁻¹B with C = [2I, I] (r = ė + 2e) is SPR; \
                        the KYP solutions P = P₁ ⊗ I, P₁ = [[p, 2], [2, 1]], satisfy PB = Cᵀ and \
                        Q = −(AᵀP + PA) ≻ 0 for |p − 8a| < 8√(a(a − 1)) (p = 8a: Q₁ = diag(16a, 4a − 4)). Then \
                        V = xᵀPx has V̇ ≤ −λ_min(Q)‖x‖² + 2‖PB‖‖x‖(δ + μ1‖x‖ + μ2‖x‖²), negative on \
                        r₋ < ‖x‖ < r₊ iff (λ_min(Q) − 2μ1‖PB‖)² > 16μ2δ‖PB‖², r∓ = ((λ_min(Q) − 2μ1‖PB‖) ∓ √disc)/(4μ2‖PB‖). \
                        If λ_max(P)r₋² < λ_min(P)r₊² and V(x(0)) < λ_min(P)r₊² (region of attraction), x is \
                        uniformly ultimately bounded (locally): ‖e(t)‖ ≤ r₋√(λ_max(P) λ_max((P⁻¹)_ee)) after a \
                        finite time, provided q, q̇ stay in the box where the bounds hold (checked). [Derived by \
                        armgen; the book's statement and its μ1, μ2, δ conditions were not recovered.]"
                .into(),
            source: "Lewis, Dawson, Abdallah (2004), Theorem 5.2-1 (statement not recovered); \
                     setting of Lewis et al. (2004) §5.2 after Spong & Vidyasagar (1987); KYP lemma (Khalil Lemma 6.3)"
                .into(),
            derivation_link: "../../../docs/controllers/lyapunov-spr.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "No disturbance; q, q̇ measured; q_d with bounded q̇_d, q̈_d (V_M, Q_M from the trajectory).".into(),
            "The bounds hold on the region: q in its box, q̇ in the speed box (checked along the \
             invariant set from x(0)). The result is local: x(0) must lie in the region of attraction."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("a", GainValue::Scalar(172.0)),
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
            q0: (0..n).map(|i| traj.joint(i, 0.0)[0] - 0.05).collect(),
            qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
            theta_plant,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ the \
                 controller uses (a corner of Θ for ε_θ = {}). No disturbance. Desired trajectory {}; \
                 q(0) = q_d(0) − 0.05 rad per joint, q̇(0) = q̇_d(0). Command held over each control period.",
                arm.name,
                num(100.0 * SCENARIO_EPS),
                num(SCENARIO_EPS),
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
        // K_v = 2aI, K_p = 4aI.
        let a = gains.scalar("a");
        let n = ctx.n();
        let sc = self.scenario(ctx.arm);
        crate::sampled::model_error_ct(ctx, &sc, gains, &vec![4.0 * a; n], &vec![2.0 * a; n])
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("spr_a", "a > 1"),
            needs("mu1", "μ1 > 0"),
            needs("beta_hat", "β̂ = sup"),
            needs("q_pos", "λ_min(Q) > 0"),
            needs("decrease", "λ_min(Q) − 2μ1‖PB‖ > 0"),
            needs("annulus", "(λ_min(Q) − 2μ1‖PB‖)²"),
            needs("ultimate", "λ_max(P) r₋²"),
            needs("initial", "V(x(0)) <"),
            needs("speed_room", "sup ‖ė‖ on the invariant set"),
            needs("spr", "G(s) = C(sI − A)⁻¹B"),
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
        let a = gains.scalar("a");
        let eps = gains.scalar("theta_error");

        // SPR of the error loop's output r = ė + 2e: 0 < λ = 2 < k_v = 2a.
        out.conditions.push(
            common::exact(
                "a > 1 (SPR of (s + 2)/(s² + 2as + 4a): 0 < λ = 2 < k_v = 2a; KYP-feasible Q ≻ 0)",
                SOURCE,
                a,
                Relation::Gt,
                1.0,
            )
            .decided_by("a"),
        );
        out.lmis.push(spr_entry(a, n).decided_by("a"));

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
        let Terms {
            bh,
            beta,
            d,
            vm,
            qm,
            ..
        } = t;
        if !(bh < 1.0 && d.iter().all(|x| x.is_finite())) {
            out.certificates = "β̂ ≥ 1 or an unbounded constant: no bound on η.".into();
            return out;
        }
        let x0 = common::initial_error(&sc);
        let Some(an) = analyse(a, n, beta, d, &x0) else {
            out.certificates = format!(
                "a = {} ≤ 1: no P with PB = Cᵀ makes AᵀP + PA negative definite (the SPR condition \
                 fails), so the Lyapunov argument does not start. Model error over Θ (ε_θ = {}): β ≤ {}, \
                 d = [{}, {}, {}].",
                num(a),
                num(eps),
                num(beta),
                num(d[0]),
                num(d[1]),
                num(d[2])
            );
            return out;
        };
        // The KYP equality PB = Cᵀ holds by construction of the chosen P (its residual, at
        // rounding level, is in the analysis); it is not a check that could fail.
        out.conditions.push(
            common::exact(
                "λ_min(Q) > 0, Q = −(AᵀP + PA) at the chosen P (re-checked on the full matrices)",
                SOURCE,
                an.q_min,
                Relation::Gt,
                0.0,
            )
            .decided_by("a"),
        );
        out.conditions.push(common::exact(
            "λ_min(Q) − 2μ1‖PB‖ > 0 (decrease dominates the error growing with ‖x‖; μ1 = β‖K‖ + d1)",
            SOURCE,
            an.q_min,
            Relation::Gt,
            2.0 * an.mu1 * an.pb_norm,
        )
        // Raising a does not help once β is large (λ_min(Q) and 2β‖K‖‖PB‖ grow alike with a, see
        // the certificate), so ε_θ decides this one and the annulus below.
        .decided_by("theta_error"));
        out.conditions.push(common::exact(
            "(λ_min(Q) − 2μ1‖PB‖)² > 16μ2δ‖PB‖² (the decrease annulus r₋ < ‖x‖ < r₊ is non-empty)",
            SOURCE,
            an.slope.max(0.0).powi(2),
            Relation::Gt,
            16.0 * an.mu2 * an.delta * an.pb_norm * an.pb_norm,
        ).decided_by("theta_error"));
        if an.slope <= 0.0 || an.disc <= 0.0 {
            out.certificates = format!(
                "Model error over Θ (ε_θ = {}): β ≤ {}, δ = {}, μ1 = β‖K‖ + d1 = {} (β‖K‖ = {}), μ2 = {}; \
                 with p = {}: λ_min(Q) = {}, ‖PB‖ = {}. No decrease annulus: reduce ε_θ. Raising a does not \
                 help once β is large: λ_min(Q) ≤ 4a − 4 and 2β‖K‖‖PB‖ = 20βa grow alike, so the linear \
                 condition needs roughly β < 1/5.",
                num(eps),
                num(beta),
                num(an.delta),
                num(an.mu1),
                num(beta * k_norm(a)),
                num(an.mu2),
                num(an.p11),
                num(an.q_min),
                num(an.pb_norm)
            );
            return out;
        }
        out.conditions.push(common::exact(
            "λ_max(P) r₋² < λ_min(P) r₊² (the ultimate level set lies inside the decrease annulus)",
            SOURCE,
            an.v_inner,
            Relation::Lt,
            an.v_outer,
        )
        // `smallest_a` (the certificate's "smallest a" sentence) solves this and the next for a.
        .decided_by("a"));
        let v0 = an.v(&x0);
        out.conditions.push(common::exact(
            "V(x(0)) < λ_min(P) r₊² (the scenario's initial error lies in the region of attraction)",
            SOURCE,
            v0,
            Relation::Lt,
            an.v_outer,
        ).decided_by("a"));
        // The invariant set V ≤ V_c = max(V(0), λ_max r₋²) must lie where the bounds hold.
        let vc = v0.max(an.v_inner);
        let ed_sup = (vc * an.pinv_blocks[1]).sqrt();
        let speed_room = common::speed_room(ctx.arm, &sc.trajectory);
        out.conditions.push(common::exact(
            "sup ‖ė‖ on the invariant set ≤ room of q̇_d in the speed box (the bounds stay valid)",
            SOURCE,
            ed_sup,
            Relation::Le,
            speed_room,
        ).decided_by("a"));
        let e_sup = (vc * an.pinv_blocks[0]).sqrt();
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
                .decided_by("a"),
            );
        }
        let a_min = smallest_a(n, beta, d, &x0);
        out.certificates = format!(
            "Model error over Θ (ε_θ = {}): β̂ ≤ {}, β ≤ {}; trajectory V_M = {}, Q_M = {}. \
             ‖η‖ ≤ δ + μ1‖x‖ + μ2‖x‖² with δ = d0 = {}, μ1 = β‖K‖ + d1 = {} + {} = {}, μ2 = d2 = {}.\n\n\
             KYP: P = P₁ ⊗ I, P₁ = [[{}, 2], [2, 1]] (p chosen on a grid of the KYP-feasible interval to \
             minimise the ultimate bound; the closed form p = 8a = {} gives Q₁ = diag(16a, 4a − 4)); \
             re-checked: λ(P) ∈ [{}, {}], λ_min(Q) = {}, ‖PB‖ = {}, ‖PB − Cᵀ‖_F = {}.\n\n\
             Decrease annulus {} < ‖x‖ < {}; ultimate level V ≤ {}, region of attraction V < {} \
             (V(x(0)) = {}). **Ultimate bound: ‖e‖ ≤ {} rad** (local UUB); on the invariant set from x(0): \
             ‖e‖ ≤ {}, ‖ė‖ ≤ {}.\n\n\
             Smallest a for which the annulus and region-of-attraction conditions hold at this ε_θ \
             (bisection, same bounds): {}. The book's Example 5.2-1 uses a = 172; how the book arrives \
             at it was not recovered.",
            num(eps),
            num(bh),
            num(beta),
            num(vm),
            num(qm),
            num(an.delta),
            num(beta * k_norm(a)),
            num(d[1]),
            num(an.mu1),
            num(an.mu2),
            num(an.p11),
            num(8.0 * a),
            num(an.p_eigs[0]),
            num(an.p_eigs[1]),
            num(an.q_min),
            num(an.pb_norm),
            num(an.kyp_residual),
            num(an.radii[0]),
            num(an.radii[1]),
            num(an.v_inner),
            num(an.v_outer),
            num(v0),
            num(an.e_ultimate),
            num(e_sup),
            num(ed_sup),
            a_min.map_or("none up to 10⁶".to_string(), num)
        );
        out.claims = vec![
            Claim::sup("sup ‖e‖ on the invariant set from x(0)", Signal::E, e_sup),
            Claim::sup("sup ‖ė‖ on the invariant set from x(0)", Signal::Ed, ed_sup),
            Claim::ultimate("ultimate bound on ‖e‖", Signal::E, an.e_ultimate),
        ];
        // The law commands q̈_d + 2a(ė + 2e): K_v = 2a, K_p = 4a.
        let a_gain = gains.diagonal("a");
        let (kp, kv): (Vec<f64>, Vec<f64>) = a_gain.iter().map(|x| (4.0 * x, 2.0 * x)).unzip();
        crate::sampled::carry_claims(&mut out, ctx, &sc, [&kp, &kv], &t);
        let (rows, bounds) =
            crate::effort::inverse_dynamics_rows(ctx, &sc, [&kp, &kv], &out.claims, (SOURCE, "a"));
        out.conditions.extend(rows);
        out.bounds.extend(bounds);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form P₁ = [[8a, 2], [2, 1]] satisfies the KYP conditions with
    /// Q₁ = diag(16a, 4a − 4), and the solver certifies SPR exactly when a > 1.
    #[test]
    fn closed_form_kyp_and_solver() {
        for a in [1.5, 10.0, 172.0] {
            let sys = spr_system(a, 1).unwrap();
            let p = p1(8.0 * a);
            let q = -(sys.a.transpose() * &p + &p * &sys.a);
            let want = DMatrix::from_row_slice(2, 2, &[16.0 * a, 0.0, 0.0, 4.0 * a - 4.0]);
            assert!((&q - &want).norm() <= 1e-12 * want.norm());
            assert!((&p * &sys.b - sys.c.transpose()).norm() == 0.0);
            assert!(
                (q1_closed_form(a, 3.0 * a)
                    - -(sys.a.transpose() * p1(3.0 * a) + p1(3.0 * a) * &sys.a))
                    .norm()
                    < 1e-9
            );
            // The solver's certificate: SPR, and its P satisfies PB = Cᵀ with −(AᵀP + PA) ≻ 0.
            let r = certify_spr(&sys).unwrap();
            assert_eq!(r.verdict, Verdict::Pass, "a = {a}: {}", r.reason);
            let ps = r.p.as_ref().unwrap();
            let ps = DMatrix::from_fn(2, 2, |i, j| ps[i][j]);
            // Every KYP solution is a P₁(p) of the family (PB = Cᵀ fixes the second column).
            assert!(
                (ps[(0, 1)] - 2.0).abs() < 1e-6 && (ps[(1, 1)] - 1.0).abs() < 1e-6,
                "{ps}"
            );
            let [lo, hi] = p_interval(a).unwrap();
            assert!(
                ps[(0, 0)] > lo && ps[(0, 0)] < hi,
                "{} not in ({lo}, {hi})",
                ps[(0, 0)]
            );
        }
        let r = certify_spr(&spr_system(0.5, 2).unwrap()).unwrap();
        assert_eq!(r.verdict, Verdict::Fail, "{}", r.reason);
        assert!(p_interval(1.0).is_none() && p_interval(0.5).is_none());
    }

    /// With the closed-form P the full-matrix analysis reproduces λ_min(Q) = 4a − 4, ‖PB‖ = √5, and
    /// the annulus radii solve the quadratic.
    #[test]
    fn analysis_at_closed_form() {
        let (a, beta, d) = (50.0, 0.01, [0.5, 0.2, 0.3]);
        let an = analyse_at(a, 8.0 * a, 2, beta, d).unwrap();
        assert!((an.q_min - (4.0 * a - 4.0)).abs() < 1e-6 * a);
        assert!((an.pb_norm - 5f64.sqrt()).abs() < 1e-8);
        assert!((an.mu1 - (beta * a * 20f64.sqrt() + d[1])).abs() < 1e-9);
        for r in an.radii {
            let g = 2.0 * an.mu2 * an.pb_norm * r * r - an.slope * r + 2.0 * an.delta * an.pb_norm;
            assert!(g.abs() < 1e-8 * an.slope * r, "{g}");
            assert!(an.vdot_bound(r).abs() < 1e-6 * an.q_min * r * r);
        }
        assert!(an.vdot_bound(0.5 * (an.radii[0] + an.radii[1])) < 0.0);
        // P₁⁻¹ = [[1, −2], [−2, p]]/(p − 4): the e-block of P⁻¹ is 1/(p − 4).
        assert!((an.pinv_blocks[0] - 1.0 / (8.0 * a - 4.0)).abs() < 1e-9);
        // The linear condition: λ_min(Q) > 2μ1√5 fails when β‖K‖ is too large.
        let big = analyse_at(a, 8.0 * a, 2, 0.25, d).unwrap();
        assert!(big.slope < 0.0 && !big.annulus_ok());
    }
}

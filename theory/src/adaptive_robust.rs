//! The adaptive robust controller of Lewis et al. §7.3 (Table 7.3.1 type; the book's equations
//! were not recovered): a Corless–Leitmann controller whose bounding function
//! ρ = δ₀ + δ₁‖x‖ + δ₂‖x‖² (x = [e; ė]) has its constants estimated on line.
//! τ = K_v r + v_R, v_R = ρ̂² r/(ρ̂‖r‖ + ε), ρ̂ = Sᵀδ̂, δ̂̇ = γS‖r‖, ε̇ = −k_ε ε. With
//! χ = M(q̈_d + Λė) + C(q, q̇)(q̇_d + Λe) + G + F + τ_d the closed loop is Mṙ = −Cr + χ − τ, and
//! V = ½rᵀMr + (1/2γ)‖δ − δ̂‖² + ε/k_ε gives V̇ ≤ −rᵀK_v r whenever ‖χ‖ ≤ Sᵀδ. The law and its
//! constants are armgen's derivation after Corless & Leitmann (1981) and Qu & Dawson.

use super::common::{self, num};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{BoundEntry, Condition, Relation, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::ThetaRange;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The adaptive robust theory.
pub struct AdaptiveRobust;

const SOURCE: &str = "derived by armgen after Corless & Leitmann (1981) and Qu & Dawson; structure of Lewis et al. (2004) Table 7.3.1";

/// Name of the ε-decay condition.
pub const KEPS_CONDITION: &str = "k_ε > 0 (ε decays, so ∫ε dt = ε(0)/k_ε is finite)";
/// Name of the ε(0) condition.
pub const EPS0_CONDITION: &str = "ε(0) > 0 (v_R defined, V̇ ≤ −rᵀK_v r through ε̇ = −k_ε ε)";

/// Viscous friction coefficient of the simulated plant (not known to the controller), N·m·s/rad.
pub const FV: f64 = 2.0;
/// Coulomb friction level of the simulated plant (not known to the controller), N·m.
pub const FC: f64 = 1.0;
/// Disturbance amplitude of the simulated plant, N·m (τ_d,i = D sin(3t + i)).
pub const DIST: f64 = 1.0;

/// The simulated plant's unknown friction per joint (F_v,i, F_c,i): `FV`, `FC` on the first three
/// joints, a tenth of them on a wrist.
pub fn plant_friction(n: usize) -> (Vec<f64>, Vec<f64>) {
    let s = |i: usize| if i < 3 { 1.0 } else { 0.1 };
    (
        (0..n).map(|i| FV * s(i)).collect(),
        (0..n).map(|i| FC * s(i)).collect(),
    )
}

/// The certified bounding constants and what they were built from.
#[derive(Clone, Debug)]
pub struct Deltas {
    /// δ₀, δ₁, δ₂ (upper ends, rounded up).
    pub delta: [f64; 3],
    /// sup‖q̇_d‖, sup‖q̈_d‖, max Λ.
    pub qd: f64,
    /// sup‖q̈_d‖.
    pub qdd: f64,
    /// max_i λ_i.
    pub lambda: f64,
    /// Certified upper μ2, ζ_c, ‖G‖, ‖F‖ (description friction).
    pub model: [f64; 4],
    /// f̄_v = max F_v,i, f̄_c = ‖F_c‖, d̄ = ‖d‖ (the unmodelled class).
    pub unmodelled: [f64; 3],
    /// Whether the bound holds for every state (no description friction, full-turn q boxes).
    pub global: bool,
}

/// δ₀ = μ2 sup‖q̈_d‖ + ζ_c sup‖q̇_d‖² + ‖G‖ + ‖F‖ + f̄_c + f̄_v sup‖q̇_d‖ + d̄,
/// δ₁ = μ2 λ̄ + ζ_c sup‖q̇_d‖(1 + λ̄) + f̄_v, δ₂ = ζ_c λ̄, from certified model bounds over every
/// θ in its range.
pub fn deltas(ctx: &Context<'_>, gains: &Gains, sc: &Scenario) -> Result<Deltas, String> {
    let mb = ctx.bounds(ThetaRange::Uncertain).map_err(str::to_string)?;
    let (_, vd, ad) = sc.trajectory.sup_norms();
    let up = |x: f64| x * (1.0 + 1e-12) + f64::MIN_POSITIVE;
    let qd = up(vd.iter().map(|x| x * x).sum::<f64>().sqrt());
    let qdd = up(ad.iter().map(|x| x * x).sum::<f64>().sqrt());
    let lambda = gains.diagonal("lambda").iter().copied().fold(0.0, f64::max);
    let (fv, fc) = plant_friction(ctx.n());
    let fvb = fv.iter().copied().fold(0.0, f64::max);
    let fcb = up(fc.iter().map(|x| x * x).sum::<f64>().sqrt());
    let db = up(sc.disturbance.iter().map(|x| x * x).sum::<f64>().sqrt());
    let [mu2, zc, g, f] = [
        mb.mu2.certified[1],
        mb.zeta_c.certified[1],
        mb.g_max.certified[1],
        mb.f_max.certified[1],
    ];
    if ![mu2, zc, g, f].iter().all(|x| x.is_finite()) {
        return Err("a model bound is not certified (infinite)".into());
    }
    let d0 = up(up(mu2 * qdd) + up(zc * qd * qd) + g + f + fcb + up(fvb * qd) + db);
    let d1 = up(up(mu2 * lambda) + up(zc * qd * (1.0 + lambda)) + fvb);
    let d2 = up(zc * lambda);
    let full_turn = common::every_box_full_turn(ctx.arm);
    Ok(Deltas {
        delta: [d0, d1, d2],
        qd,
        qdd,
        lambda,
        model: [mu2, zc, g, f],
        unmodelled: [fvb, fcb, db],
        global: full_turn && f == 0.0,
    })
}

/// Whether the bounding function holds for every state without a containment argument: the
/// description has no friction (the only q̇-box-bound term) and every joint is revolute with a
/// full-turn box (the model is then 2π-periodic in q).
pub fn global_bound(arm: &Arm) -> bool {
    let zero =
        |a: &armgen_gen::model::Affine| a.constant == 0.0 && a.coeffs.values().all(|&c| c == 0.0);
    (0..arm.dof()).all(|i| common::revolute_full_turn(arm, i))
        && arm
            .bodies
            .iter()
            .all(|b| zero(&b.viscous) && zero(&b.coulomb))
}

fn positive(name: &str, v: f64) -> Condition {
    common::exact(name, SOURCE, v, Relation::Gt, 0.0)
}

impl Theory for AdaptiveRobust {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("adaptive-robust").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Adaptive robust control with an estimated quadratic bound: asymptotic tracking under \
                   parameter error, unknown friction and bounded disturbance"
                .into(),
            statement: "With e = q_d − q, r = ė + Λe, x = [e; ė], S = [1, ‖x‖, ‖x‖²]ᵀ, \
                        τ = K_v r + v_R, v_R = ρ̂² r/(ρ̂‖r‖ + ε), ρ̂ = Sᵀδ̂, δ̂̇ = γS‖r‖ (δ̂(0) ≥ 0), \
                        ε̇ = −k_ε ε, the closed loop is M ṙ = −C r + χ − τ with \
                        χ = M(q̈_d + Λė) + C(q, q̇)(q̇_d + Λe) + G + F + τ_d. If ‖χ‖ ≤ Sᵀδ for constants \
                        δ = (δ₀, δ₁, δ₂) (certified below over the region and every θ in its range, the \
                        unmodelled friction and disturbance classes included), then \
                        V = ½rᵀM(q)r + (1/2γ)‖δ − δ̂‖² + ε/k_ε obeys V̇ ≤ −rᵀK_v r (using \
                        ρ̂‖r‖ − rᵀv_R = ρ̂‖r‖ε/(ρ̂‖r‖ + ε) ≤ ε and Ṁ − 2C skew-symmetric), so r ∈ L2 ∩ L∞, \
                        δ̂ is bounded, and r → 0, hence e, ė → 0 (Barbalat; e = (sI + Λ)⁻¹r). The \
                        controller needs no model and no knowledge of δ."
                .into(),
            source: "Derived by armgen after Corless & Leitmann (1981), IEEE TAC 26(5), and Qu & Dawson \
                     (adaptive bounding); the structure (adaptive estimate of δ₀ + δ₁‖·‖ + δ₂‖·‖²) follows \
                     Lewis, Dawson, Abdallah (2004), §7.3, Table 7.3.1, whose equations were not recovered: \
                     the law's exact form and the constants δ are armgen's, not the book's."
                .into(),
            derivation_link: "../../../docs/controllers/adaptive-robust.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant is the arm's model with θ unknown, constant, anywhere in its range; plus \
             friction F_v q̇ + F_c sgn(q̇) unknown to the controller with 0 ≤ F_v,i ≤ f̄_v (largest \
             entry) and ‖F_c‖ ≤ f̄_c, and a disturbance with ‖τ_d‖ ≤ d̄ (the values are those of the \
             simulated plant, stated in the bounds)."
                .into(),
            "q, q̇ are measured; q_d, q̇_d, q̈_d are bounded (by their sup norms).".into(),
            "M(q) is uniformly positive definite for every admissible θ (certified as μ1 > 0), so V \
             is positive definite; C is in Christoffel form (Ṁ − 2C skew-symmetric)."
                .into(),
            "The model bounds hold on the arm's region (q box, |q̇_i| ≤ q̇_max,i). μ2, ζ_c and ‖G‖ do \
             not depend on q̇; where the description has no friction and every q box is a full turn \
             (model 2π-periodic), the bound ‖χ‖ ≤ Sᵀδ holds for every state and the result is global \
             (the certificates say whether this is the case); otherwise it holds while the motion \
             stays in the region."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kv", GainValue::Scalar(KV)),
            ("lambda", GainValue::Scalar(5.0)),
            ("gamma", GainValue::Scalar(GAMMA)),
            ("keps", GainValue::Scalar(1.0)),
            ("eps0", GainValue::Scalar(1.0)),
        ])
    }

    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        match common::example_scale(ctx) {
            None => self.default_gains(ctx.arm),
            Some(s) => controllers::gains::input(&[
                ("kv", common::scaled(KV, &s)),
                ("lambda", GainValue::Scalar(5.0)),
                ("gamma", GainValue::Scalar(GAMMA)),
                ("keps", GainValue::Scalar(1.0)),
                ("eps0", GainValue::Scalar(1.0)),
            ]),
        }
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let q0 = (0..n).map(|i| traj.joint(i, 0.0)[0]).collect();
        let theta_plant: Vec<f64> = arm.params.iter().map(|p| p.max).collect();
        let (fv, fc) = plant_friction(n);
        Scenario {
            duration: 20.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0,
            qd0: vec![0.0; n],
            theta_hat: arm.theta_nominal(),
            theta_plant,
            disturbance: (0..n).map(|i| if i < 3 { DIST } else { 0.1 * DIST }).collect(),
            disturbance_freq: 3.0,
            record_every: record_every(20.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter at the top of its range \
                 (the controller uses no model), plus friction unknown to the controller, \
                 F_v,i q̇_i + F_c,i sgn(q̇_i) with F_v = {:?} N·m·s/rad, F_c = {:?} N·m, and the \
                 disturbance τ_d,i = d_i sin(3t + i), d_i = {} N·m ({} on a wrist), as in Example 7.3-1, \
                 which adds both. δ̂(0) = 0, ε(0) = eps0. The estimates plot shows δ̂₀, δ̂₁, δ̂₂. Desired \
                 trajectory {}; q(0) = q_d(0), q̇(0) = 0. Command held over each control period, \
                 δ̂ by the explicit Euler rule, ε ← ε/(1 + k_ε dt).",
                arm.name,
                fv,
                fc,
                num(DIST),
                num(0.1 * DIST),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
            needs("delta0", "δ₀ certified finite"),
            needs("delta1", "δ₁ certified finite"),
            needs("delta2", "δ₂ certified finite"),
        ];
        if !global_bound(arm) {
            c.push(needs("containment", common::CONTAINMENT));
        }
        c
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
        // k_ε and ε(0) may be 0 (the catalogue accepts them ≥ 0), and then the theorem does not
        // apply: these are conditions that can fail, so they count.
        out.conditions
            .push(positive(KEPS_CONDITION, gains.scalar("keps")).decided_by("keps"));
        out.conditions
            .push(positive(EPS0_CONDITION, gains.scalar("eps0")).decided_by("eps0"));
        if !global_bound(ctx.arm) {
            // The bounding constants use the q box (and the description's friction over the q̇
            // box); no level-set bound on the motion is derived for this controller, so the
            // hypothesis that the motion stays in the region is not shown.
            let mut c = common::exact(
                &format!(
                    "{}: the motion stays in the q, q̇ boxes",
                    common::CONTAINMENT
                ),
                SOURCE,
                f64::NAN,
                Relation::Lt,
                f64::NAN,
            );
            c.note = Some(
                "not shown: the bounding constants hold on the region only (a q box smaller than a turn \
                 or friction bounded over the q̇ box) and no bound on the closed-loop motion is derived \
                 for this controller; the conclusion is not reached"
                    .into(),
            );
            out.conditions.push(c);
        }
        let sc = self.scenario(ctx.arm);
        match deltas(ctx, gains, &sc) {
            Ok(d) => {
                if let Ok(mb) = ctx.bounds(ThetaRange::Uncertain) {
                    for (k, b, what) in [
                        (
                            "zeta_c",
                            &mb.zeta_c,
                            "ζ_c: ‖C(q, x)y‖ ≤ ζ_c‖x‖‖y‖, every θ in its range",
                        ),
                        ("g_max", &mb.g_max, "sup ‖G(q)‖, every θ in its range, N·m"),
                        (
                            "f_max",
                            &mb.f_max,
                            "sup ‖F(q̇)‖ of the description's friction over the q̇ box, N·m",
                        ),
                    ] {
                        out.bounds.insert(k.into(), common::bound_entry(b, what));
                    }
                }
                let names = ["delta0", "delta1", "delta2"];
                let what = [
                    "δ₀ = μ2 sup‖q̈_d‖ + ζ_c sup‖q̇_d‖² + ‖G‖ + ‖F‖ + f̄_c + f̄_v sup‖q̇_d‖ + d̄, N·m",
                    "δ₁ = μ2 λ̄ + ζ_c sup‖q̇_d‖(1 + λ̄) + f̄_v, N·m·s/rad",
                    "δ₂ = ζ_c λ̄, N·m·s²/rad²",
                ];
                for k in 0..3 {
                    out.bounds.insert(
                        names[k].into(),
                        BoundEntry {
                            certified: Some([0.0, d.delta[k]]),
                            sampled: None,
                            method: "composed from the certified upper ends of μ2, ζ_c, ‖G‖, ‖F‖ and the \
                                     stated sup‖q̇_d‖, sup‖q̈_d‖, f̄_v, f̄_c, d̄, rounded up"
                                .into(),
                            description: Some(what[k].into()),
                        },
                    );
                    let mut c = common::exact(
                        &format!(
                            "δ{} certified finite (‖χ‖ ≤ δ₀ + δ₁‖x‖ + δ₂‖x‖² exists)",
                            ["₀", "₁", "₂"][k]
                        ),
                        SOURCE,
                        d.delta[k],
                        Relation::Ge,
                        0.0,
                    );
                    c.note = Some(what[k].into());
                    out.conditions.push(c);
                }
                out.certificates = format!(
                    "Bounding function (certified over every θ in its range): ‖χ‖ ≤ {} + {}‖x‖ + {}‖x‖², \
                     from μ2 ≤ {}, ζ_c ≤ {}, ‖G‖ ≤ {}, ‖F‖ ≤ {} (description friction), sup‖q̇_d‖ ≤ {}, \
                     sup‖q̈_d‖ ≤ {}, λ̄ = {}, and the unmodelled class f̄_v = {}, f̄_c = {}, d̄ = {}. {} \
                     The controller does not use these numbers: they only have to exist. With them, \
                     V = ½rᵀMr + (1/2γ)‖δ − δ̂‖² + ε/k_ε obeys V̇ ≤ −rᵀK_v r ≤ −{}‖r‖², so e, ė → 0.",
                    num(d.delta[0]),
                    num(d.delta[1]),
                    num(d.delta[2]),
                    num(d.model[0]),
                    num(d.model[1]),
                    num(d.model[2]),
                    num(d.model[3]),
                    num(d.qd),
                    num(d.qdd),
                    num(d.lambda),
                    num(d.unmodelled[0]),
                    num(d.unmodelled[1]),
                    num(d.unmodelled[2]),
                    if d.global {
                        "The description has no friction and every q box is a full turn, so the bound \
                         holds for every state: the result is global."
                    } else {
                        "The bound uses the description's friction over the q̇ box or a q box smaller \
                         than a turn: the result holds while the motion stays in the region (the \
                         simulation shows whether it does)."
                    },
                    num(gains.diagonal("kv").iter().copied().fold(f64::INFINITY, f64::min))
                );
            }
            Err(why) => {
                let mut c = common::exact(
                    "δ certified finite (‖χ‖ ≤ δ₀ + δ₁‖x‖ + δ₂‖x‖² exists)",
                    SOURCE,
                    f64::NAN,
                    Relation::Ge,
                    0.0,
                );
                c.note = Some(format!("the model bounds could not be computed: {why}"));
                out.conditions.push(c);
                out.certificates = "No bounding function: no conclusion.".into();
            }
        }
        out
    }
}

/// The adaptation gain of the example.
pub const GAMMA: f64 = 20.0;
/// The damping gain of the example, N·m·s/rad.
pub const KV: f64 = 50.0;

//! Craig's input-output design (Lewis et al., Theorem 5.2-2): computed torque with a nominal
//! model, analysed as the feedback loop of the linear error dynamics
//! e = (s²I + K_v s + K_p)⁻¹η with the model-error operator η = M⁻¹(ΔM a + ΔN), and the
//! small-gain theorem in ∞-norms (peak values, the L∞ gains of the linear blocks as certified L1
//! norms of impulse responses).
//!
//! The book's inequality (5.2.28) and its "k_v > 720" were not recovered (NOT
//! FOUND). The condition here is derived by armgen after Craig (1988) and the small-gain theorem
//! (Desoer & Vidyasagar): with x(0) = 0 and the certified model-error bounds of
//! [`crate::model_error::error_terms`],
//! ‖η‖∞ ≤ √n β‖Kx‖∞ + d0 + d1√n‖ė‖∞ + d2 n‖ė‖∞², ‖Kx‖∞ ≤ γ_K‖η‖∞, ‖ė‖∞ ≤ γ_ė‖η‖∞,
//! so h = ‖η‖∞ (on every [0, T]) satisfies h ≤ c + b h + a h², whose smaller root bounds h when
//! b < 1 (this contains the small-gain condition √n β γ_K < 1) and (1 − b)² > 4ac. See
//! `docs/controllers/craig-small-gain.md`.

use super::common::{self, num};
use super::model_error::{self, error_terms, theta_box};
use super::small_gain::{fixed_point, loop_gains};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The Craig small-gain theory.
pub struct CraigSmallGain;

const SOURCE: &str =
    "derived by armgen after Craig (1988) and the small-gain theorem; Lewis et al. (2004) Theorem 5.2-2 (NOT FOUND)";

/// The smallest k_v (to 0.5 %, within damping ratios 0.2 to 20) at which √n β γ_K < 1 for the first joint's k_p, by bisection on
/// the certified upper L∞ gain: the "k_v > …" requirement of the Example 5.2-2 kind.
pub fn smallest_kv(kp: f64, n: usize, beta: f64) -> Option<f64> {
    let ok = |kv: f64| {
        loop_gains(&[kp], &[kv]).is_some_and(|(g, _)| (n as f64).sqrt() * beta * g.k[1] < 1.0)
    };
    // Damping ratios 0.2 to 20: below, the impulse responses ring for long and the certified
    // L1 norms get expensive; the L∞ gain only grows there anyway.
    let (mut lo, mut hi) = (0.4 * kp.sqrt(), 40.0 * kp.sqrt());
    if !ok(hi) {
        return None;
    }
    if ok(lo) {
        return Some(lo);
    }
    while hi / lo > 1.005 {
        let mid = (lo * hi).sqrt();
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

impl Theory for CraigSmallGain {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("craig-small-gain").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Craig's input-output design: small gain in ∞-norms, bounded tracking error".into(),
            statement: "With τ = M̂(q)(q̈_d + K_v ė + K_p e) + N̂(q, q̇) (model θ̂) and the plant at any θ ∈ \
                        Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|}, e = (s²I + K_v s + K_p)⁻¹η with η = M⁻¹(ΔM a + ΔN). \
                        With the certified β = sup‖M⁻¹ΔM‖, d0, d1, d2 of the approximate computed-torque \
                        theorem (‖M⁻¹ΔN‖ + β‖q̈_d‖ ≤ d0 + d1‖ė‖ + d2‖ė‖²) and vector ∞-norms \
                        (‖v‖₂ ≤ √n‖v‖∞): ‖η‖∞ ≤ √nβ‖Kx‖∞ + d0 + d1√n‖ė‖∞ + d2 n‖ė‖∞². With x(0) = 0 the \
                        linear blocks give ‖Kx‖∞ ≤ γ_K‖η‖∞, ‖ė‖∞ ≤ γ_ė‖η‖∞, ‖e‖∞ ≤ γ_e‖η‖∞ (certified \
                        L1 norms of impulse responses), so h = sup_{t≤T}‖η‖∞ obeys h ≤ c + bh + ah², \
                        b = √nβγ_K + d1√nγ_ė, a = d2 n γ_ė², c = d0. If b < 1 (which requires the \
                        small-gain condition √nβγ_K < 1) and (1 − b)² > 4ac, h stays below the smaller \
                        root h* for every T (h is continuous in T and starts below it), hence \
                        sup_t ‖e(t)‖∞ ≤ γ_e h*, provided q̇ stays in the speed box (checked: \
                        sup|q̇_d,i| + γ_ė h* ≤ q̇_max,i). [Derived by armgen; the book's (5.2.28) was \
                        not recovered.]"
                .into(),
            source: "Craig (1988), Adaptive Control of Mechanical Manipulators; Lewis, Dawson, Abdallah \
                     (2004) Theorem 5.2-2 and Example 5.2-2 (statement NOT FOUND); \
                     small-gain theorem (Desoer & Vidyasagar 1975)"
                .into(),
            derivation_link: "../../../docs/controllers/craig-small-gain.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "Zero initial tracking error (x(0) = 0: the zero-state gains of the I/O argument); no \
             disturbance; q, q̇ measured."
                .into(),
            "The bounds hold on the region: q̇ must stay in the speed box (checked).".into(),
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
            q0: (0..n).map(|i| traj.joint(i, 0.0)[0]).collect(),
            qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
            theta_plant,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ the \
                 controller uses (a corner of Θ for ε_θ = 0.05). No disturbance. Desired trajectory {}; \
                 zero initial error (q(0) = q_d(0), q̇(0) = q̇_d(0)), as the theorem assumes. Command held over each control period.",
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
            needs("small_gain", "√n β γ_K < 1"),
            needs("loop_gain", "b = √nβγ_K"),
            needs("quadratic", "(1 − b)² > 4ac"),
            needs("speed_room", "γ_ė h* ≤ room"),
        ];
        if !common::every_box_full_turn(arm) {
            c.push(needs(
                "containment",
                "√n γ_e h* ≤ room of q_d in the joint box",
            ));
        }
        c
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            ..Checks::default()
        };
        if out.conditions.iter().any(|c| c.verdict != Verdict::Pass) {
            return out;
        }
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
        model_error::report(&mut out, &mb, SOURCE, "β finite");
        if t.bh.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) {
            return out;
        }
        let Some((g, entries)) = loop_gains(&kp, &kv) else {
            let mut c =
                common::exact("√n β γ_K < 1", SOURCE, f64::NAN, Relation::Lt, 1.0).decided_by("kv");
            c.note = Some("the L∞ gains of the error loop could not be certified".into());
            out.conditions.push(c);
            return out;
        };
        out.lmis
            .extend(entries.into_iter().map(|e| e.decided_by("kv")));
        let rn = (n as f64).sqrt();
        let beta = t.beta;
        let d = t.d;
        // The ∞-norm form of the ė terms: ‖ė‖₂ ≤ √n‖ė‖∞.
        let sg = [rn * beta * g.k[0], rn * beta * g.k[1]];
        out.conditions.push(
            common::enclosed(
                "√n β γ_K < 1 (small gain in ∞-norms, the (5.2.28) kind)",
                SOURCE,
                sg,
                Relation::Lt,
                [1.0, 1.0],
            )
            // γ_K depends on k_p and k_v together; at given k_p it is k_v that decides (the
            // certificate's "needs k_v > …" sentence solves for it).
            .decided_by("kv"),
        );
        let up = 1.0 + 1e-12;
        let b = (rn * beta * g.k[1] + d[1] * rn * g.ed[1]) * up;
        let a = d[2] * n as f64 * g.ed[1] * g.ed[1] * up;
        let c = d[0];
        out.conditions.push(
            common::exact(
                "b = √nβγ_K + √n d1 γ_ė < 1 (the loop gain including the speed-dependent error)",
                SOURCE,
                b,
                Relation::Lt,
                1.0,
            )
            .decided_by("kv"),
        );
        let disc = (1.0 - b) * (1.0 - b) - 4.0 * a * c;
        out.conditions.push(
            common::exact(
                "(1 − b)² > 4ac (the quadratic growth of the Coriolis error is dominated)",
                SOURCE,
                (1.0 - b).max(0.0).powi(2),
                Relation::Gt,
                4.0 * a * c,
            )
            .decided_by("kv"),
        );
        let h = fixed_point(a, b, c);
        let speed_room = common::speed_room(ctx.arm, &sc.trajectory);
        let kv_min = smallest_kv(kp[0], n, beta);
        let kv_text = match kv_min {
            Some(k) => format!(
                "With k_p = {} the small-gain condition √nβγ_K < 1 alone needs k_v > {} (bisection on the \
                 certified γ_K), the requirement of the kind of Example 5.2-2 (the book's \"k_v > 720\" is for \
                 its own bounds, not recovered).",
                num(kp[0]),
                num(k)
            ),
            None => format!(
                "No k_v with damping ratio 0.2 to 20 satisfies √nβγ_K < 1 at k_p = {}: √nβ = {} ≥ 1/γ_K for every k_v \
                 (γ_K ≥ 1, its DC value).",
                num(kp[0]),
                num(rn * beta)
            ),
        };
        match h {
            Some(h) => {
                let ed_sup = g.ed[1] * h;
                out.conditions.push(
                    common::exact(
                        "γ_ė h* ≤ room of q̇_d in the speed box (the bounds stay valid)",
                        SOURCE,
                        ed_sup,
                        Relation::Le,
                        speed_room,
                    )
                    .decided_by("kv"),
                );
                let e_sup = g.e[1] * h * up;
                // β, d0..d2 are certified over the q box: on an arm whose box is not a full turn,
                // the bound on e must keep q in it (as for spong-vidyasagar).
                if !common::every_box_full_turn(ctx.arm) {
                    out.conditions.push(
                        common::exact(
                            "√n γ_e h* ≤ room of q_d in the joint box",
                            SOURCE,
                            (n as f64).sqrt() * e_sup,
                            Relation::Le,
                            common::trajectory_room(ctx.arm, &sc.trajectory),
                        )
                        .decided_by("kv"),
                    );
                }
                out.certificates = format!(
                    "Model error over Θ (ε_θ = {}): β̂ ≤ {}, β ≤ {}; ‖M⁻¹ΔN‖ + β‖q̈_d‖ ≤ {} + {}‖ė‖ + {}‖ė‖². \
                     Certified L∞ gains of the error loop: γ_K ∈ [{}, {}], γ_ė ∈ [{}, {}], γ_e ∈ [{}, {}].\n\n\
                     h ≤ c + bh + ah² with c = {}, b = {}, a = {}: h* = {} rad/s² (sup ‖η‖∞).\n\n\
                     **Bound: sup_t ‖e(t)‖∞ ≤ γ_e h* = {} rad** (from x(0) = 0); sup ‖ė‖∞ ≤ {} rad/s.\n\n{}",
                    num(eps),
                    num(t.bh),
                    num(beta),
                    num(d[0]),
                    num(d[1]),
                    num(d[2]),
                    num(g.k[0]),
                    num(g.k[1]),
                    num(g.ed[0]),
                    num(g.ed[1]),
                    num(g.e[0]),
                    num(g.e[1]),
                    num(c),
                    num(b),
                    num(a),
                    num(h),
                    num(e_sup),
                    num(ed_sup),
                    kv_text
                );
                out.claims = vec![
                    Claim::sup(
                        "sup_t ‖e(t)‖∞ ≤ γ_e h* (from x(0) = 0)",
                        Signal::EInf,
                        e_sup,
                    ),
                    Claim::sup(
                        "sup_t ‖ė(t)‖∞ ≤ γ_ė h* (from x(0) = 0)",
                        Signal::EdInf,
                        ed_sup,
                    ),
                ];
                crate::sampled::carry_claims(&mut out, ctx, &sc, [&kp, &kv], &t);
                let (rows, bounds) = crate::effort::inverse_dynamics_rows(
                    ctx,
                    &sc,
                    [&kp, &gains.diagonal("kv")],
                    &out.claims,
                    (SOURCE, "kv"),
                );
                out.conditions.extend(rows);
                out.bounds.extend(bounds);
            }
            None => {
                out.certificates = format!(
                    "No bound: b = {} and discriminant {} (need b < 1 and > 0). {kv_text}",
                    num(b),
                    num(disc)
                );
            }
        }
        out
    }
}

/// The bound sup_t ‖e(t)‖∞ of the theorem for these gains (recomputes the bounds; for tests).
pub fn error_bound(ctx: &Context<'_>, gains: &Gains) -> Option<f64> {
    let sc = CraigSmallGain.scenario(ctx.arm);
    let (_, t) = error_terms(ctx, &sc, gains.scalar("theta_error")).ok()?;
    let n = ctx.n();
    let (g, _) = loop_gains(&gains.diagonal("kp"), &gains.diagonal("kv"))?;
    let rn = (n as f64).sqrt();
    let b = rn * t.beta * g.k[1] + t.d[1] * rn * g.ed[1];
    let a = t.d[2] * n as f64 * g.ed[1] * g.ed[1];
    fixed_point(a, b, t.d[0]).map(|h| g.e[1] * h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn a_small_gain_failure_names_kv() {
        let path =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../generated/src/two_link/arm.toml");
        let (arm, _) = armgen_gen::describe::load(&path).unwrap();
        let dynamics = armgen_gen::dynamics::derive(&arm);
        let ctx = Context::new(&arm, &dynamics);
        let input = controllers::gains::input(&[
            ("kp", GainValue::Scalar(400.0)),
            ("kv", GainValue::Scalar(8.0)),
            ("theta_error", GainValue::Scalar(0.05)),
        ]);
        let spec = CraigSmallGain.spec();
        let gains = Gains::resolve(spec, arm.dof(), arm.params.len(), &input).unwrap();
        let checks = CraigSmallGain.check(&ctx, &gains);
        let failed: Vec<_> = checks
            .conditions
            .iter()
            .filter(|c| c.verdict == Verdict::Fail)
            .collect();
        assert!(
            failed.iter().any(|c| c.name.starts_with("√n β γ_K < 1")),
            "{failed:?}"
        );
        for c in &failed {
            assert_eq!(c.gain.as_deref(), Some("kv"), "{}", c.name);
        }
        // The model conditions hold, and would name ε_θ, not a servo gain.
        let model = checks
            .conditions
            .iter()
            .find(|c| c.name.starts_with("β̂ = sup"))
            .unwrap();
        assert_eq!(model.verdict, Verdict::Pass);
        assert_eq!(model.gain.as_deref(), Some("theta_error"));
    }
}

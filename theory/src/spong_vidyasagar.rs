//! Spong & Vidyasagar's dynamic compensator from the factorization approach (Lewis et al.,
//! Theorem 5.2-3): τ = M̂(q)(q̈_d + v) + N̂(q, q̇) with the nominal θ̂, and v = C(s)e a linear
//! compensator per joint designed for the nominal plant, the double integrator.
//!
//! Stable coprime factorization of G(s) = 1/s²: N = 1/(s + a)², D = s²/(s + a)². The Bezout
//! identity X D + Y N = 1 with X = (s + x0)/(s + c), Y = (y1 s + y0)/(s + c) holds iff
//! s²(s + x0) + y1 s + y0 = (s + a)²(s + c), i.e. x0 = c + 2a, y1 = a² + 2ac, y0 = a²c. With the
//! Youla parameter Q = 0 the compensator is C = Y/X = (y1 s + y0)/(s + x0), a lead
//! compensator acting on e only, and the closed loop has the characteristic polynomial
//! (s + a)²(s + c). (A constant Q would move C to (Y + QD)/(X − QN), one more pole pair; it is not
//! used: Q = 0 already places every pole.)
//!
//! The error obeys ë = −v + η, η = M⁻¹(ΔM(q̈_d + v) + ΔN), so η → (v, ė, e) are the stable
//! maps (y1 s + y0)/Δ, s(s + x0)/Δ, (s + x0)/Δ, Δ = (s + a)²(s + c), per joint. The book's
//! statement and its error bound (2) were not recovered (NOT FOUND). The theorem
//! here is derived by armgen after Spong & Vidyasagar (1987) and the small-gain theorem in
//! ∞-norms, exactly as [`super::craig_small_gain`] with K x replaced by v: with the certified
//! terms of [`crate::model_error::error_terms`], h = sup‖η‖∞ obeys
//! h ≤ d0 + (√nβγ_v + √n d1γ_ė)h + n d2γ_ė²h², whose smaller root h* bounds h; then
//! sup‖e‖∞ ≤ γ_e h*. See `docs/controllers/spong-vidyasagar.md`.

use super::common::speed_room;
use super::common::{self, num};
use super::compensator::{compensators, loop_gains, scenario_for, small_gain, smallest_a};
use super::model_error::{self, error_terms};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, Relation, Signal, Theorem};
use crate::scenario::Scenario;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The Spong-Vidyasagar theory.
pub struct SpongVidyasagar;

const SOURCE: &str =
    "derived by armgen after Spong & Vidyasagar (1987) and the small-gain theorem; \
                      Lewis et al. (2004) Theorem 5.2-3 (NOT FOUND)";

impl Theory for SpongVidyasagar {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("spong-vidyasagar").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Spong-Vidyasagar factorization compensator: small gain in ∞-norms, bounded tracking error"
                .into(),
            statement: "With τ = M̂(q)(q̈_d + v) + N̂(q, q̇) (model θ̂), v = C(s)e per joint, \
                        C = (y1 s + y0)/(s + x0), x0 = c + 2a, y1 = a² + 2ac, y0 = a²c (the Q = 0 \
                        compensator of the Bezout identity X D + Y N = 1 for 1/s² = N/D, \
                        N = 1/(s + a)², D = s²/(s + a)²; closed-loop polynomial (s + a)²(s + c)), and \
                        the plant at any θ ∈ Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|}: ë = −v + η, \
                        η = M⁻¹(ΔM(q̈_d + v) + ΔN). With the certified β, d0, d1, d2 of the approximate \
                        computed-torque theorem, ‖η‖∞ ≤ √nβ‖v‖∞ + d0 + √n d1‖ė‖∞ + n d2‖ė‖∞². With zero \
                        initial error and the compensator at rest, ‖v‖∞ ≤ γ_v‖η‖∞, ‖ė‖∞ ≤ γ_ė‖η‖∞, \
                        ‖e‖∞ ≤ γ_e‖η‖∞ (certified L1 norms of the impulse responses of \
                        (y1 s + y0)/Δ, s(s + x0)/Δ, (s + x0)/Δ, Δ = (s + a)²(s + c)), so \
                        h = sup_{t≤T}‖η‖∞ obeys h ≤ d0 + bh + qh², b = √nβγ_v + √n d1γ_ė, \
                        q = n d2γ_ė². If b < 1 (containing the small-gain condition √nβγ_v < 1) and \
                        (1 − b)² > 4q d0, h ≤ h* (the smaller root) for every T and \
                        sup_t‖e(t)‖∞ ≤ γ_e h* (the error bound of the kind of Theorem 5.2-3 (2)), \
                        provided q̇ stays in the speed box (checked: sup|q̇_d,i| + γ_ė h* ≤ q̇_max,i) and \
                        q in the joint box. [Derived by armgen after Spong & Vidyasagar (1987); the \
                        book's statement was not recovered.]"
                .into(),
            source: "Spong & Vidyasagar (1987), Robust linear compensator design for nonlinear robotic \
                     control, IEEE J. Robotics Automat. 3(4); Vidyasagar (1985), Control System \
                     Synthesis: A Factorization Approach; Lewis, Dawson, Abdallah (2004) Theorem 5.2-3 \
                     (statement NOT FOUND)"
                .into(),
            derivation_link: "../../../docs/controllers/spong-vidyasagar.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "Zero initial tracking error and the compensator at rest (the zero-state gains of the I/O \
             argument); no disturbance; q, q̇ measured (q̇ only in N̂)."
                .into(),
            "The bounds hold on the region: q̇ in the speed box and q in the joint box (checked)."
                .into(),
            "The compensator is analysed in continuous time; the generated code advances its state \
             exactly under a zero-order hold of e over each control step (the sampling is not covered \
             by the certificate)."
                .into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("a", GainValue::Scalar(80.0)),
            ("c", GainValue::Scalar(20.0)),
            ("theta_error", GainValue::Scalar(0.05)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        scenario_for(arm, "v = C(s)e")
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
            needs("beta_hat", "β̂ = sup"),
            needs("small_gain", "√n β γ_v < 1"),
            needs("loop_gain", "b = √nβγ_v"),
            needs("quadratic", "(1 − b)² > 4 q d0"),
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
        let a = gains.diagonal("a");
        let c = gains.diagonal("c");
        let eps = gains.scalar("theta_error");
        let (mb, t) = match error_terms(ctx, &sc, eps) {
            Ok(x) => x,
            Err(e) => {
                out.conditions
                    .push(model_error::bounds_unavailable(SOURCE, &e));
                return out;
            }
        };
        if !model_error::report(&mut out, &mb, SOURCE, "β finite") {
            return out;
        }
        let Some((g, entries)) = loop_gains(&a, &c) else {
            let mut c =
                common::exact("√n β γ_v < 1", SOURCE, f64::NAN, Relation::Lt, 1.0).decided_by("a");
            c.note = Some("the L∞ gains of the closed loop could not be certified".into());
            out.conditions.push(c);
            return out;
        };
        // The loop's conditions depend on a and c together; the certificate's "holds for a ≥ …"
        // sentence solves for a at given c, so a is named for all of them.
        out.lmis
            .extend(entries.into_iter().map(|e| e.decided_by("a")));
        let s = small_gain(n, t.beta, t.d, &g);
        out.conditions.push(
            common::enclosed(
                "√n β γ_v < 1 (small gain of the inertia error through the compensator loop)",
                SOURCE,
                s.sg,
                Relation::Lt,
                [1.0, 1.0],
            )
            .decided_by("a"),
        );
        out.conditions.push(
            common::exact(
                "b = √nβγ_v + √n d1 γ_ė < 1 (the loop gain including the speed-dependent error)",
                SOURCE,
                s.b,
                Relation::Lt,
                1.0,
            )
            .decided_by("a"),
        );
        out.conditions.push(
            common::exact(
                "(1 − b)² > 4 q d0 (the quadratic growth of the Coriolis error is dominated)",
                SOURCE,
                (1.0 - s.b).max(0.0).powi(2),
                Relation::Gt,
                4.0 * s.q * s.c0,
            )
            .decided_by("a"),
        );
        let room = speed_room(ctx.arm, &sc.trajectory);
        let a_min = smallest_a(c[0], n, t.beta, t.d, room);
        let a_text = match a_min {
            Some(v) => format!(
                "With c = {} the conditions hold for a ≥ {} (bisection on the certified gains, c/20 … 50c): \
                 the pole-speed requirement of the kind of the book's examples (theirs not recovered).",
                num(c[0]),
                num(v)
            ),
            None => format!(
                "No a in c/20 … 50c meets the conditions at c = {} (√nβ = {}; γ_v ≥ 1, its DC value).",
                num(c[0]),
                num((n as f64).sqrt() * t.beta)
            ),
        };
        let comps: Vec<String> = compensators(&a, &c)
            .iter()
            .map(|k| {
                format!(
                    "C(s) = ({} s + {})/(s + {}) for a = {}, c = {}",
                    num(k.y1),
                    num(k.y0),
                    num(k.x0),
                    num(k.a),
                    num(k.c)
                )
            })
            .collect();
        match s.h {
            Some(h) => {
                let ed_sup = g.ed[1] * h;
                out.conditions.push(
                    common::exact(
                        "γ_ė h* ≤ room of q̇_d in the speed box (the bounds stay valid)",
                        SOURCE,
                        ed_sup,
                        Relation::Le,
                        room,
                    )
                    .decided_by("a"),
                );
                let e_sup = g.e[1] * h * (1.0 + 1e-12);
                if !common::every_box_full_turn(ctx.arm) {
                    out.conditions.push(
                        common::exact(
                            "√n γ_e h* ≤ room of q_d in the joint box",
                            SOURCE,
                            (n as f64).sqrt() * e_sup,
                            Relation::Le,
                            common::trajectory_room(ctx.arm, &sc.trajectory),
                        )
                        .decided_by("a"),
                    );
                }
                out.certificates = format!(
                    "Compensator (Q = 0): {}. Model error over Θ (ε_θ = {}): β̂ ≤ {}, β ≤ {}; \
                     ‖M⁻¹ΔN‖ + β‖q̈_d‖ ≤ {} + {}‖ė‖ + {}‖ė‖². Certified L∞ gains of the closed loop: \
                     γ_v ∈ [{}, {}], γ_ė ∈ [{}, {}], γ_e ∈ [{}, {}].\n\n\
                     h ≤ d0 + bh + qh² with d0 = {}, b = {}, q = {}: h* = {} rad/s² (sup ‖η‖∞).\n\n\
                     **Bound: sup_t ‖e(t)‖∞ ≤ γ_e h* = {} rad** (from zero initial error); \
                     sup ‖ė‖∞ ≤ {} rad/s.\n\n{}",
                    comps.join("; "),
                    num(eps),
                    num(t.bh),
                    num(t.beta),
                    num(t.d[0]),
                    num(t.d[1]),
                    num(t.d[2]),
                    num(g.v[0]),
                    num(g.v[1]),
                    num(g.ed[0]),
                    num(g.ed[1]),
                    num(g.e[0]),
                    num(g.e[1]),
                    num(s.c0),
                    num(s.b),
                    num(s.q),
                    num(h),
                    num(e_sup),
                    num(ed_sup),
                    a_text
                );
                out.claims = vec![
                    Claim::sup(
                        "sup_t ‖e(t)‖∞ ≤ γ_e h* (from zero initial error)",
                        Signal::EInf,
                        e_sup,
                    ),
                    Claim::sup(
                        "sup_t ‖ė(t)‖∞ ≤ γ_ė h* (from zero initial error)",
                        Signal::EdInf,
                        ed_sup,
                    ),
                ];
            }
            None => {
                out.certificates = format!(
                    "Compensator (Q = 0): {}. No bound: b = {}, (1 − b)² − 4q d0 = {} (need b < 1 and > 0). {a_text}",
                    comps.join("; "),
                    num(s.b),
                    num((1.0 - s.b).powi(2) - 4.0 * s.q * s.c0)
                );
            }
        }
        out
    }
}

/// The theorem's bounds for these gains (recomputes the model bounds; for tests): (h*, γ_e h*).
pub fn error_bound(ctx: &Context<'_>, gains: &Gains) -> Option<(f64, f64)> {
    let sc = SpongVidyasagar.scenario(ctx.arm);
    let (_, t) = error_terms(ctx, &sc, gains.scalar("theta_error")).ok()?;
    let (g, _) = loop_gains(&gains.diagonal("a"), &gains.diagonal("c"))?;
    let h = small_gain(ctx.n(), t.beta, t.d, &g).h?;
    Some((h, g.e[1] * h))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compensator::{Compensator, LoopGains, LoopOutput};
    use nalgebra::Complex;

    /// (s + a)²(s + c) expanded by hand.
    fn target(a: f64, c: f64) -> [f64; 4] {
        [1.0, 2.0 * a + c, a * a + 2.0 * a * c, a * a * c]
    }

    #[test]
    fn bezout_identity_and_closed_loop_polynomial() {
        for (a, c) in [(40.0, 20.0), (3.0, 7.5), (0.5, 100.0)] {
            let k = Compensator::new(a, c);
            assert_eq!(k.characteristic(), target(a, c));
            // X D + Y N = 1 at complex points, with the factors written out separately.
            for s in [
                Complex::new(0.3, 1.7),
                Complex::new(-2.0, 5.0),
                Complex::new(10.0, -0.1),
            ] {
                let sa = (s + a) * (s + a);
                let n = Complex::new(1.0, 0.0) / sa;
                let d = s * s / sa;
                let x = (s + k.x0) / (s + c);
                let y = (s * k.y1 + k.y0) / (s + c);
                let r = x * d + y * n;
                assert!((r - 1.0).norm() < 1e-12, "a = {a}, c = {c}: {r}");
                // C(s) stabilises G: 1 + C G = Δ/(s²(s + x0)) with Δ = (s + a)²(s + c).
                let cg = y / x / (s * s);
                let delta = sa * (s + c);
                let lhs = (Complex::new(1.0, 0.0) + cg) * s * s * (s + k.x0);
                assert!((lhs - delta).norm() < 1e-9 * delta.norm());
            }
        }
    }

    #[test]
    fn cascade_realisation_matches_the_physical_loop() {
        let k = Compensator::new(40.0, 20.0);
        for out in [LoopOutput::V, LoopOutput::Ed, LoopOutput::E] {
            let a = k.loop_system(out).unwrap();
            let b = k.physical_loop(out).unwrap();
            for w in [0.0, 0.7, 13.0, 55.0, 400.0] {
                let ga = a.freq_response(w).unwrap()[(0, 0)];
                let gb = b.freq_response(w).unwrap()[(0, 0)];
                assert!(
                    (ga - gb).norm() <= 1e-9 * gb.norm().max(1e-12),
                    "{out:?} at {w}"
                );
            }
            assert!(a.spectral_abscissa() < 0.0);
        }
    }

    /// ∫|h| by the trapezoidal rule on a fine grid of the impulse response C e^{At} B, computed
    /// from the closed-form partial fractions of (n1 s + n0)/((s + a)²(s + c)).
    fn l1_numeric(n1: f64, n0: f64, a: f64, c: f64) -> f64 {
        // (n1 s + n0)/((s+a)²(s+c)) = A/(s+c) + B/(s+a) + C/(s+a)².
        let ca = c - a;
        let big_a = (n0 - n1 * c) / (ca * ca);
        let big_c = (n0 - n1 * a) / (c - a);
        let big_b = -big_a;
        let h =
            |t: f64| big_a * (-c * t).exp() + big_b * (-a * t).exp() + big_c * t * (-a * t).exp();
        let tmax = 40.0 / a.min(c);
        let steps = 400_000;
        let dt = tmax / steps as f64;
        (0..steps)
            .map(|i| 0.5 * (h(i as f64 * dt).abs() + h((i + 1) as f64 * dt).abs()) * dt)
            .sum()
    }

    #[test]
    fn certified_gains_match_a_separate_integration() {
        let (a, c) = (40.0, 20.0);
        let k = Compensator::new(a, c);
        let (g, entries) = loop_gains(&[a, a], &[c, c]).unwrap();
        assert_eq!(entries.len(), 3, "one joint set, three outputs");
        let v = l1_numeric(k.y1, k.y0, a, c);
        let e = l1_numeric(1.0, k.x0, a, c);
        for (name, cert, num) in [("v", g.v, v), ("e", g.e, e)] {
            assert!(cert[0] <= cert[1]);
            assert!(
                cert[0] <= num * (1.0 + 1e-6) && num <= cert[1] * (1.0 + 1e-6),
                "{name}: {cert:?} vs {num}"
            );
        }
        // e has no sign change (positive residues dominate): its L1 norm is the DC gain x0/(a²c).
        assert!((g.e[1] - k.x0 / (a * a * c)).abs() < 1e-8 * g.e[1]);
        // The DC gain of η → v is 1, so γ_v ≥ 1.
        assert!(g.v[0] >= 1.0 - 1e-12);
    }

    #[test]
    fn small_gain_needs_b_below_one() {
        let g = LoopGains {
            v: [1.1, 1.1],
            ed: [0.02, 0.02],
            e: [0.003, 0.003],
        };
        let s = small_gain(2, 0.27, [10.0, 3.0, 0.4], &g);
        let h = s.h.unwrap();
        // h* solves h = d0 + b h + q h².
        assert!((s.c0 + s.b * h + s.q * h * h - h).abs() < 1e-9 * h);
        let s = small_gain(2, 0.7, [10.0, 3.0, 0.4], &g);
        assert!(s.b >= 1.0 && s.h.is_none());
    }
}

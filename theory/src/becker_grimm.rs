//! Becker & Grimm's L2 (energy) version of the factorization-compensator design (Lewis et al.,
//! Theorem 5.2-4): the law and compensator of [`super::spong_vidyasagar`] (v = C(s)e,
//! C = (y1 s + y0)/(s + x0), closed loop (s + a)²(s + c)), analysed by the small-gain theorem in
//! L2 with the H∞ norms of the closed-loop maps (bounded-real lemma, certified and re-checked).
//!
//! The book's statement was not recovered (NOT FOUND); Becker & Grimm (1988)
//! showed how the L2 and L∞ settings differ. The theorem here is derived by armgen:
//! pointwise ‖η‖ ≤ β‖v‖ + d0 + d1‖ė‖ + d2‖ė‖² (vector 2-norms, [`crate::model_error::error_terms`]).
//! The quadratic term has no L2 gain; on the set ‖ė(t)‖ ≤ E it is below d2E‖ė‖, and E is taken
//! from the L∞ theorem of spong-vidyasagar (E = √n γ_ė^∞ h*, valid for all t when its conditions
//! hold). With the H∞ norms ρ_v, ρ_ė, ρ_e and b2 = βρ_v + (d1 + d2E)ρ_ė < 1, the truncations to
//! [0, T] give ‖η‖_{2,T} ≤ d0√T/(1 − b2), so ‖e‖_{2,T} ≤ ρ_e d0√T/(1 − b2): the RMS bound
//! (1/T)∫₀ᵀ‖e‖² ≤ (ρ_e d0/(1 − b2))² for every T. The constant d0 is not in L2 over infinite
//! time; an added finite-energy input w (at η) adds ρ_e‖w‖₂/(1 − b2) to ‖e‖_{2,T}, the L2 gain of
//! the loop. See `docs/controllers/becker-grimm.md`.

use super::common::speed_room;
use super::common::{self, num};
use super::compensator::{self, compensators, loop_gains, small_gain, LoopOutput};
use super::model_error::{self, error_terms};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, LmiEntry, LmiKind, Relation, Signal, Theorem};
use crate::scenario::Scenario;
use armgen_certify::lmi::l2gain::certify_l2_gain;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;

/// The Becker-Grimm theory.
pub struct BeckerGrimm;

const SOURCE: &str =
    "derived by armgen after Becker & Grimm (1988) and the small-gain theorem in L2; \
                      Lewis et al. (2004) Theorem 5.2-4 (NOT FOUND)";

/// Certified H∞ norms (L2 gains) η → v, ė, e of the closed loop (max over joints).
#[derive(Clone, Copy, Debug)]
pub struct L2Gains {
    /// η → v.
    pub v: f64,
    /// η → ė.
    pub ed: f64,
    /// η → e.
    pub e: f64,
}

/// Certified H∞ norms of the closed loop by the bounded-real lemma (cascade realisation of
/// [`compensator::Compensator::loop_system`]); `None` unless every certificate re-checks (PASS).
pub fn l2_gains(a: &[f64], c: &[f64]) -> Option<(L2Gains, Vec<LmiEntry>)> {
    let mut g = L2Gains {
        v: 0.0,
        ed: 0.0,
        e: 0.0,
    };
    let mut entries = Vec::new();
    for k in compensators(a, c) {
        for out in [LoopOutput::V, LoopOutput::Ed, LoopOutput::E] {
            let sys = k.loop_system(out)?;
            let r = certify_l2_gain(&sys).ok()?;
            entries.push(LmiEntry {
                id: None,
                role: crate::checks::Role::Check,
                gain: None,
                name: format!(
                    "H∞ norm (bounded-real lemma) of the closed loop, η → {} (a = {}, c = {})",
                    out.symbol(),
                    num(k.a),
                    num(k.c)
                ),
                kind: LmiKind::L2Gain,
                a: Some(armgen_certify::lmi::linalg::rows(&sys.a)),
                b: Some(armgen_certify::lmi::linalg::rows(&sys.b)),
                c: Some(armgen_certify::lmi::linalg::rows(&sys.c)),
                d: None,
                p: r.p.clone(),
                value: r.gamma_certified,
                verdict: r.verdict,
                min_eig: r.p_eigenvalues.as_ref().and_then(|e| e.first().copied()),
                tolerance: None,
                note: Some(format!(
                    "sweep lower bound {}; {}",
                    num(r.sweep.lower_bound),
                    r.reason
                )),
            });
            if r.verdict != Verdict::Pass {
                return None;
            }
            let gamma = r.gamma_certified?;
            let slot = match out {
                LoopOutput::V => &mut g.v,
                LoopOutput::Ed => &mut g.ed,
                LoopOutput::E => &mut g.e,
            };
            *slot = slot.max(gamma);
        }
    }
    Some((g, entries))
}

/// The L2 numbers of the theorem.
#[derive(Clone, Copy, Debug)]
pub struct L2Bound {
    /// βρ_v + d1ρ_ė: the L2 loop gain of the terms linear in the loop signals.
    pub linear: f64,
    /// E: the pointwise bound of ‖ė(t)‖₂ from the L∞ theorem (∞ if it does not apply).
    pub ed_max: f64,
    /// b2 = βρ_v + (d1 + d2E)ρ_ė.
    pub b2: f64,
    /// The RMS bound ρ_e d0/(1 − b2) of e (vector 2-norm), rad, if b2 < 1.
    pub e_rms: Option<f64>,
    /// The RMS bound of η, d0/(1 − b2), rad/s².
    pub eta_rms: Option<f64>,
}

/// The L2 bound for β, d, the L2 gains and the L∞ bound E of ‖ė(t)‖₂.
pub fn l2_bound(beta: f64, d: [f64; 3], g: &L2Gains, ed_max: f64) -> L2Bound {
    let up = 1.0 + 1e-12;
    let linear = (beta * g.v + d[1] * g.ed) * up;
    let b2 = if ed_max.is_finite() {
        (linear + d[2] * ed_max * g.ed) * up
    } else {
        f64::INFINITY
    };
    let ok = b2 < 1.0;
    L2Bound {
        linear,
        ed_max,
        b2,
        e_rms: ok.then(|| g.e * d[0] / (1.0 - b2) * up),
        eta_rms: ok.then(|| d[0] / (1.0 - b2) * up),
    }
}

impl Theory for BeckerGrimm {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("becker-grimm").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Becker-Grimm: the factorization compensator in L2, RMS bound of the tracking error"
                .into(),
            statement: "Law and compensator of spong-vidyasagar: τ = M̂(q)(q̈_d + v) + N̂(q, q̇), v = C(s)e, \
                        C = (y1 s + y0)/(s + x0), x0 = c + 2a, y1 = a² + 2ac, y0 = a²c; ë = −v + η with \
                        ‖η‖ ≤ β‖v‖ + d0 + d1‖ė‖ + d2‖ė‖² (vector 2-norms, certified over the region and Θ). \
                        Let ρ_v, ρ_ė, ρ_e be the H∞ norms of (y1 s + y0)/Δ, s(s + x0)/Δ, (s + x0)/Δ, \
                        Δ = (s + a)²(s + c) (certified by the bounded-real lemma; diagonal loop, so the \
                        MIMO norms are the largest joint's). If the L∞ conditions of spong-vidyasagar \
                        hold, ‖ė(t)‖ ≤ E = √n γ_ė^∞ h* for all t, so d2‖ė‖² ≤ d2E‖ė‖. If \
                        b2 = βρ_v + (d1 + d2E)ρ_ė < 1, then for every T, with zero initial error and \
                        the compensator at rest, ‖η‖_{2,T} ≤ d0√T/(1 − b2) and \
                        ‖e‖_{2,T} ≤ ρ_e d0√T/(1 − b2): (1/T)∫₀ᵀ‖e‖²dt ≤ (ρ_e d0/(1 − b2))² (RMS bound). \
                        A finite-energy input w added to η adds ρ_e‖w‖₂/(1 − b2) to ‖e‖_{2,T} (finite L2 \
                        gain). [Derived by armgen after Becker & Grimm (1988); the book's statement was \
                        not recovered.]"
                .into(),
            source: "Becker & Grimm (1988), On L2- and L∞-stability approaches for the robust control of \
                     robot manipulators, IEEE Trans. Autom. Control 33(1); Spong & Vidyasagar (1987); \
                     Lewis, Dawson, Abdallah (2004) Theorem 5.2-4 (statement NOT FOUND); \
                     bounded-real lemma"
                .into(),
            derivation_link: "../../../docs/controllers/becker-grimm.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "Zero initial tracking error and the compensator at rest; no disturbance; q, q̇ measured."
                .into(),
            "The pointwise bound E of ‖ė(t)‖ comes from the L∞ small-gain theorem of spong-vidyasagar \
             (checked here), which also keeps q̇ in the speed box and q in the joint box."
                .into(),
            "The compensator is analysed in continuous time; the generated code advances its state \
             exactly under a zero-order hold of e (the sampling is not covered by the certificate)."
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
        compensator::scenario_for(arm, "v = C(s)e (the compensator of spong-vidyasagar)")
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
            needs("beta_hat", "β̂ = sup"),
            needs("l2_small_gain", "βρ_v + d1ρ_ė < 1"),
            needs("loop_gain", "b = √nβγ_v"),
            needs("quadratic", "(1 − b)² > 4 q d0"),
            needs("speed_room", "γ_ė h* ≤ room"),
            needs("l2_on_set", "b2 = βρ_v"),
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
        let Some((g2, entries)) = l2_gains(&a, &c) else {
            let mut c = common::exact(
                "βρ_v + d1ρ_ė < 1 (L2 small gain, terms linear in the loop signals)",
                SOURCE,
                f64::NAN,
                Relation::Lt,
                1.0,
            )
            .decided_by("a");
            c.note = Some("the H∞ norms of the closed loop could not be certified".into());
            out.conditions.push(c);
            return out;
        };
        // As for spong-vidyasagar: a and c decide together, and a (the pole speed at given c)
        // is named for every loop condition.
        out.lmis
            .extend(entries.into_iter().map(|e| e.decided_by("a")));
        // E from the L∞ theorem (‖ė(t)‖₂ ≤ √n‖ė(t)‖∞ ≤ √n γ_ė h*).
        let linf = loop_gains(&a, &c);
        let sg = linf.map(|(g, e)| (g, e, small_gain(n, t.beta, t.d, &g)));
        let room = speed_room(ctx.arm, &sc.trajectory);
        let ed_max = match &sg {
            Some((g, _, s)) => {
                s.h.map_or(f64::INFINITY, |h| (n as f64).sqrt() * g.ed[1] * h)
            }
            None => f64::INFINITY,
        };
        let l2 = l2_bound(t.beta, t.d, &g2, ed_max);
        out.conditions.push(
            common::exact(
                "βρ_v + d1ρ_ė < 1 (L2 small gain, terms linear in the loop signals)",
                SOURCE,
                l2.linear,
                Relation::Lt,
                1.0,
            )
            .decided_by("a"),
        );
        match &sg {
            Some((g, entries, s)) => {
                out.lmis
                    .extend(entries.iter().cloned().map(|e| e.decided_by("a")));
                out.conditions.push(common::exact(
                    "b = √nβγ_v + √n d1 γ_ė < 1 (L∞ loop gain of spong-vidyasagar, for the bound E of ‖ė‖)",
                    SOURCE,
                    s.b,
                    Relation::Lt,
                    1.0,
                ).decided_by("a"));
                out.conditions.push(
                    common::exact(
                        "(1 − b)² > 4 q d0 (the L∞ fixed point h* exists)",
                        SOURCE,
                        (1.0 - s.b).max(0.0).powi(2),
                        Relation::Gt,
                        4.0 * s.q * s.c0,
                    )
                    .decided_by("a"),
                );
                if let Some(h) = s.h {
                    out.claims = vec![
                        Claim::sup(
                            "sup_t ‖e(t)‖∞ ≤ γ_e h* (from zero initial error)",
                            Signal::EInf,
                            g.e[1] * h * (1.0 + 1e-12),
                        ),
                        Claim::sup(
                            "sup_t ‖ė(t)‖∞ ≤ γ_ė h* (from zero initial error)",
                            Signal::EdInf,
                            g.ed[1] * h,
                        ),
                    ];
                    out.conditions.push(
                        common::exact(
                            "γ_ė h* ≤ room of q̇_d in the speed box (the bounds stay valid)",
                            SOURCE,
                            g.ed[1] * h,
                            Relation::Le,
                            room,
                        )
                        .decided_by("a"),
                    );
                    if !common::every_box_full_turn(ctx.arm) {
                        out.conditions.push(
                            common::exact(
                                "√n γ_e h* ≤ room of q_d in the joint box",
                                SOURCE,
                                (n as f64).sqrt() * g.e[1] * h,
                                Relation::Le,
                                common::trajectory_room(ctx.arm, &sc.trajectory),
                            )
                            .decided_by("a"),
                        );
                    }
                }
            }
            None => {
                let mut c = common::exact(
                    "b = √nβγ_v + √n d1 γ_ė < 1 (L∞ loop gain of spong-vidyasagar, for the bound E of ‖ė‖)",
                    SOURCE,
                    f64::NAN,
                    Relation::Lt,
                    1.0,
                ).decided_by("a");
                c.note = Some("the L∞ gains of the closed loop could not be certified".into());
                out.conditions.push(c);
            }
        }
        let mut b2 = common::exact(
            "b2 = βρ_v + (d1 + d2E)ρ_ė < 1 (L2 small gain on the set ‖ė‖ ≤ E)",
            SOURCE,
            l2.b2,
            Relation::Lt,
            1.0,
        )
        .decided_by("a");
        if !ed_max.is_finite() {
            // Without E the L2 argument has no finite b2, but that is no witness that b2 ≥ 1:
            // the L∞ conditions above carry the FAIL (or their own INCONCLUSIVE).
            b2.verdict = Verdict::Inconclusive;
            b2.note = Some(format!(
                "no pointwise bound E of ‖ė‖ (the L∞ conditions do not give one), so b2 has no finite \
                 value; its part without E, βρ_v + d1ρ_ė, is {}",
                num(l2.linear)
            ));
        }
        out.conditions.push(b2);
        out.certificates = match (l2.e_rms, l2.eta_rms) {
            (Some(e_rms), Some(eta_rms)) => format!(
                "Model error over Θ (ε_θ = {}): β ≤ {}; ‖η‖ ≤ β‖v‖ + {} + {}‖ė‖ + {}‖ė‖². Certified H∞ norms \
                 (bounded-real lemma): ρ_v < {}, ρ_ė < {}, ρ_e < {}. Pointwise ‖ė(t)‖ ≤ E = {} rad/s \
                 (L∞ theorem). b2 = {} + {}·{}·{} = {}.\n\n\
                 **RMS bound: ((1/T)∫₀ᵀ‖e‖²dt)^½ ≤ ρ_e d0/(1 − b2) = {} rad for every T** (zero initial \
                 error), ((1/T)∫‖η‖²)^½ ≤ {} rad/s²; L2 gain from an added finite-energy input at η to e: \
                 ρ_e/(1 − b2) = {} s².",
                num(eps),
                num(t.beta),
                num(t.d[0]),
                num(t.d[1]),
                num(t.d[2]),
                num(g2.v),
                num(g2.ed),
                num(g2.e),
                num(ed_max),
                num(l2.linear),
                num(t.d[2]),
                num(ed_max),
                num(g2.ed),
                num(l2.b2),
                num(e_rms),
                num(eta_rms),
                num(g2.e / (1.0 - l2.b2))
            ),
            _ => format!(
                "No L2 bound: βρ_v + d1ρ_ė = {}, b2 = {} (need < 1; ρ_v < {}, ρ_ė < {}, ρ_e < {}, E = {}).",
                num(l2.linear),
                num(l2.b2),
                num(g2.v),
                num(g2.ed),
                num(g2.e),
                num(ed_max)
            ),
        };
        out
    }
}

/// The RMS bound of the theorem for these gains (recomputes the model bounds; for tests).
pub fn rms_bound(ctx: &Context<'_>, gains: &Gains) -> Option<L2Bound> {
    let sc = BeckerGrimm.scenario(ctx.arm);
    let (_, t) = error_terms(ctx, &sc, gains.scalar("theta_error")).ok()?;
    let (a, c) = (gains.diagonal("a"), gains.diagonal("c"));
    let (g2, _) = l2_gains(&a, &c)?;
    let (g, _) = loop_gains(&a, &c)?;
    let h = small_gain(ctx.n(), t.beta, t.d, &g).h?;
    let b = l2_bound(t.beta, t.d, &g2, (ctx.n() as f64).sqrt() * g.ed[1] * h);
    b.e_rms.map(|_| b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    /// |num(jω)/((jω + a)²(jω + c))| written out directly (not through the state space).
    fn magnitude(num1: Complex<f64>, a: f64, c: f64, w: f64) -> f64 {
        let s = Complex::new(0.0, w);
        (num1 / ((s + a) * (s + a) * (s + c))).norm()
    }

    #[test]
    fn certified_hinf_norms_match_an_independent_frequency_sweep() {
        for (a, c) in [(40.0, 20.0), (10.0, 30.0)] {
            let k = compensator::Compensator::new(a, c);
            let (g, entries) = l2_gains(&[a], &[c]).unwrap();
            assert_eq!(entries.len(), 3);
            let sweep = |f: &dyn Fn(Complex<f64>) -> Complex<f64>| {
                (0..=20_000)
                    .map(|i| 10f64.powf(-3.0 + 7.0 * i as f64 / 20_000.0))
                    .map(|w| magnitude(f(Complex::new(0.0, w)), a, c, w))
                    .fold(0.0f64, f64::max)
            };
            let v = sweep(&|s| s * k.y1 + k.y0);
            let ed = sweep(&|s| s * (s + k.x0));
            let e = sweep(&|s| s + k.x0);
            for (name, cert, swept) in [("v", g.v, v), ("ė", g.ed, ed), ("e", g.e, e)] {
                assert!(
                    swept <= cert,
                    "{name}: sweep {swept} above the certificate {cert}"
                );
                assert!(
                    cert <= swept * 1.02,
                    "{name}: certificate {cert} loose against {swept}"
                );
            }
        }
    }

    #[test]
    fn l2_bound_closed_form() {
        let g = L2Gains {
            v: 1.0,
            ed: 0.02,
            e: 0.003,
        };
        let b = l2_bound(0.27, [10.0, 3.0, 0.4], &g, 1.5);
        let b2 = 0.27 + (3.0 + 0.4 * 1.5) * 0.02;
        assert!((b.b2 - b2).abs() < 1e-9);
        assert!((b.e_rms.unwrap() - 0.003 * 10.0 / (1.0 - b2)).abs() < 1e-9);
        assert!(l2_bound(0.27, [10.0, 3.0, 0.4], &g, f64::INFINITY)
            .e_rms
            .is_none());
    }
}

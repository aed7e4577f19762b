//! The implemented loop: the controller runs at the control period T with its command held, not
//! in continuous time as the theorems assume. This module checks that sampled loop, apart from the
//! theorem, for the laws whose feedback near e = 0 is linear in [e; ė] (the theory declares it,
//! [`crate::Theory::sampled_loop`]):
//!
//! * **evidence** (FAIL, "unstable"): the spectral radius of the frozen, discretised error
//!   dynamics, with the model exact and M(q) at the nominal θ, above 1 at a sampled configuration
//!   of the region (the centre and the corners of the q box);
//! * **certificate** (PASS): a quadratic Lyapunov function that decreases at every sample for
//!   every inertia in the certified range [μ1, μ2] over the region and the declared parameter box,
//!   and every model error up to the theory's certified β ([`armgen_certify::lmi::sampled`]),
//!   found by clarabel and re-checked;
//! * otherwise INCONCLUSIVE, and for a law with states or switching the check does not model
//!   (filters, compensators, learning memory, adaptation through the model, sliding terms).
//!
//! Where the model is exact (β = 0, no torque feedback) the certificate is each joint's
//! contraction of its held loop ([`SampledPd::contraction`]), with no inertia range and no solver.
//! Where the theorem claims bounds for all t, [`carry_over`] carries them to the sampled loop (the
//! small-gain argument with the held loop's peak gains) and [`claims_row`] reports it; a theorem
//! whose claims are not carried over leaves the implementation INCONCLUSIVE
//! ([`crate::implementation`]).

use crate::checks::{Claim, Signal};
use crate::checks::{Implementation, ImplementationRow};
use crate::format::fmt_num;
use crate::model_error::Terms;
use crate::scenario::Scenario;
use crate::small_gain::fixed_point;
use crate::Context;
use armgen_certify::bounds::ThetaRange;
use armgen_certify::lmi::sampled::SampledErrorLoop;
use armgen_certify::lmi::sampled_linf::{FreePeaks, SampledGains, SampledPd};
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::Gains;
use armgen_gen::model::{Sampling, Velocity};
use nalgebra::DMatrix;

/// How a law's linear feedback reaches the arm, as the sampled check models it.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledLoop {
    /// Feedback the law applies through its inertia model M̂ (N × 2N on [e; ė]): the error
    /// acceleration it commands is M⁻¹M̂ K_model x.
    pub k_model: DMatrix<f64>,
    /// Feedback applied as torque (N × 2N): the error acceleration is M⁻¹ K_torque x.
    pub k_torque: DMatrix<f64>,
    /// Certified bound β on ‖M⁻¹M̂ − I‖ over the region (0: the theorem assumes the model exact).
    pub beta: f64,
    /// What the law's model terms are taken to do over a period, for the report (one sentence).
    pub note: String,
}

impl SampledLoop {
    /// A law whose only feedback is `[K_p, K_v]` through an exact model (computed torque).
    pub fn through_model(kp: &[f64], kv: &[f64], beta: f64, note: &str) -> SampledLoop {
        let n = kp.len();
        SampledLoop {
            k_model: pd(kp, kv),
            k_torque: DMatrix::zeros(n, 2 * n),
            beta,
            note: note.into(),
        }
    }

    /// A law whose only feedback is the torque `K_e e + K_ė ė` (PD designs).
    pub fn as_torque(ke: &[f64], ked: &[f64], note: &str) -> SampledLoop {
        let n = ke.len();
        SampledLoop {
            k_model: DMatrix::zeros(n, 2 * n),
            k_torque: pd(ke, ked),
            beta: 0.0,
            note: note.into(),
        }
    }
}

/// The certified β = sup ‖M⁻¹ΔM‖ of a model-error design (the model θ̂ of `sc`, the set
/// Θ(ε_θ) of the gain `theta_error`), or why there is none (β̂ ≥ 1, bounds failed).
pub fn model_error_beta(ctx: &Context<'_>, sc: &Scenario, gains: &Gains) -> Result<f64, String> {
    let (_, t) = crate::model_error::error_terms(ctx, sc, gains.scalar("theta_error"))?;
    if t.bh < 1.0 && t.beta.is_finite() {
        Ok(t.beta)
    } else {
        Err(format!(
            "the model error is not bounded (β̂ = {} is not below 1)",
            fmt_num(t.bh)
        ))
    }
}

/// A computed-torque law with the model θ̂ of `sc` (the model-error designs): `[K_p, K_v]`
/// through M̂ = M(q, θ̂), with β certified over the region and Θ(ε_θ).
pub fn model_error_ct(
    ctx: &Context<'_>,
    sc: &Scenario,
    gains: &Gains,
    kp: &[f64],
    kv: &[f64],
) -> Result<SampledLoop, String> {
    let beta = model_error_beta(ctx, sc, gains)?;
    Ok(SampledLoop::through_model(
        kp,
        kv,
        beta,
        "Computed torque with the model θ̂: K_p e + K_v ė acts through M̂ = M(q, θ̂), with \
         ‖M⁻¹M̂ − I‖ ≤ β certified over the region and Θ(ε_θ).",
    ))
}

/// `[diag(ke), diag(ked)]`, N × 2N.
pub fn pd(ke: &[f64], ked: &[f64]) -> DMatrix<f64> {
    let n = ke.len();
    let mut k = DMatrix::zeros(n, 2 * n);
    for i in 0..n {
        k[(i, i)] = ke[i];
        k[(i, n + i)] = ked.get(i).copied().unwrap_or(0.0);
    }
    k
}

/// What the check assumes, whatever the law (Markdown, for the report), in the implementation
/// model `sampling`.
pub fn model_text(sampling: Sampling) -> String {
    if sampling == Sampling::default() {
        return "The controller samples e and ė every T and holds its command until the next \
    sample (zero-order hold; q̇ measured, no computation delay). Over one period the check freezes \
    the inertia M(q) and lets the law's model terms cancel the plant's, so the commanded error \
    acceleration is constant over the period: ë = −M⁻¹M̂ K_model x_k − M⁻¹ K_torque x_k, x = [e; ė]. \
    The certificate holds for every M(q)⁻¹ with its spectrum in [1/μ2, 1/μ1] (certified over the \
    region and the declared parameter box) and every model error ‖M⁻¹M̂ − I‖ ≤ β, also when they \
    change from one sample to the next. Not covered: the change of M(q) and of the model terms \
    within a period, the Coriolis and centrifugal terms, the variation of q̈_d within a period \
    (which leaves a tracking error of order T), saturations, and estimates that adapt."
            .into();
    }
    let mut estimate = Vec::new();
    let mut state = Vec::new();
    let mut not_covered = String::new();
    if sampling.velocity == Velocity::Difference {
        estimate.push("x̂_k = [e_k; (e_k − e_{k−1})/T] (q̇ from the backward difference of q)");
        state.push("e_{k−1}");
        not_covered.push_str(
            " the bias of the difference on a moving q_d (|q̇_d(t_k) − (q_d(t_k) − q_d(t_{k−1}))/T| ≤ \
             T sup|q̈_d|/2) and the estimate's error in the law's velocity terms,",
        );
    } else {
        estimate.push("x̂_k = x_k (q̇ measured)");
    }
    if sampling.delay {
        estimate.push(
            "the command computed from x̂_k is held over [t_{k+1}, t_{k+2}) (a one-period computation \
             delay; the first command acts at once)",
        );
        state.push("the stored estimate x̂_{k−1}");
    }
    format!(
        "The controller samples e every T and holds its command until the next sample (zero-order \
         hold; {}). Over one period the check freezes the inertia M(q) and lets the law's model terms \
         cancel the plant's, so the error acceleration is constant over each period: \
         ë = −M⁻¹M̂ K_model x̂ − M⁻¹ K_torque x̂, x = [e; ė], with {}; the loop's state carries x_k \
         and {}, and the certificate is over that state. It holds for every M(q)⁻¹ with its spectrum \
         in [1/μ2, 1/μ1] (certified over the region and the declared parameter box) and every model \
         error ‖M⁻¹M̂ − I‖ ≤ β, also when they change from one sample to the next. Not covered: the \
         change of M(q) and of the model terms within a period (or two, with the delay), the \
         Coriolis and centrifugal terms,{not_covered} the variation of q̈_d within a period (which \
         leaves a tracking error of order T), saturations, and estimates that adapt.",
        sampling.describe(),
        estimate.join(" and "),
        state.join(" and ")
    )
}

/// The implementation check of a law with no [`SampledLoop`].
pub fn not_modelled(period: f64, sampling: Sampling, why: &str) -> Implementation {
    Implementation {
        period,
        verdict: Verdict::Inconclusive,
        summary: format!("not certified at T = {} s: {why}", fmt_num(period)),
        model: model_text(sampling),
        rows: Vec::new(),
        p: None,
    }
}

/// Checks the sampled loop `lp` at period `period` s on `ctx`'s arm; `sc` is the scenario from
/// whose start the held loop's path is checked where the certificate is a contraction.
pub fn check(ctx: &Context<'_>, lp: &SampledLoop, period: f64, sc: &Scenario) -> Implementation {
    let mut rows = Vec::new();
    let (w_range, mu_note) = match ctx.bounds(ThetaRange::Uncertain) {
        Ok(mb) if mb.mu1.certified[0] > 0.0 && mb.mu2.certified[1].is_finite() => (
            Some([1.0 / mb.mu2.certified[1], 1.0 / mb.mu1.certified[0]]),
            format!(
                "μ1 ≥ {}, μ2 ≤ {} over the region and the declared parameter box",
                fmt_num(mb.mu1.certified[0]),
                fmt_num(mb.mu2.certified[1])
            ),
        ),
        Ok(mb) => (
            None,
            format!(
                "the inertia bounds are not usable (μ1 ≥ {}, μ2 ≤ {})",
                fmt_num(mb.mu1.certified[0]),
                fmt_num(mb.mu2.certified[1])
            ),
        ),
        Err(e) => (None, format!("the inertia bounds failed: {e}")),
    };
    let lp_w = |w: [f64; 2]| SampledErrorLoop {
        period,
        k_model: lp.k_model.clone(),
        k_torque: lp.k_torque.clone(),
        beta: lp.beta,
        w_range: w,
        sampling: ctx.sampling,
    };

    // Evidence: the frozen map at configurations of the region, nominal θ, exact model.
    let probe = lp_w([0.0, 0.0]);
    let mut worst: Option<(f64, Vec<f64>)> = None;
    for q in probe_points(ctx) {
        let w = inverse_mass(ctx, &q);
        let rho = match &w {
            Some(w) => probe.frozen_radius(w),
            None => f64::NAN,
        };
        if worst.as_ref().is_none_or(|(r, _)| rho > *r || rho.is_nan()) {
            worst = Some((rho, q));
        }
    }
    let (rho, q_worst) = worst.unwrap_or((f64::NAN, Vec::new()));
    let unstable = rho > 1.0 + 1e-12;
    let q_text = q_worst
        .iter()
        .map(|x| fmt_num(*x))
        .collect::<Vec<_>>()
        .join(", ");
    rows.push(ImplementationRow {
        name: "frozen, discretised error dynamics: spectral radius < 1".into(),
        value: format!("max ρ = {} (at q = [{q_text}])", fmt_num(rho)),
        verdict: if unstable {
            Verdict::Fail
        } else if rho.is_finite() {
            Verdict::Pass
        } else {
            Verdict::Inconclusive
        },
        note: format!(
            "the one-period map of ë = −(K_model + M(q)⁻¹K_torque)x_k held over T, M(q) at the nominal θ, \
             at the centre and the corners of the q box ({} configurations); ρ > 1 is evidence that the \
             loop as implemented is unstable there",
            probe_points(ctx).len()
        ),
    });
    if unstable {
        return Implementation {
            period,
            verdict: Verdict::Fail,
            summary: format!(
                "unstable at T = {} s: the frozen, discretised error dynamics have spectral radius {} > 1 \
                 at q = [{q_text}]",
                fmt_num(period),
                fmt_num(rho)
            ),
            model: format!("{} {}", model_text(ctx.sampling), lp.note),
            rows,
            p: None,
        };
    }

    // Certificate over the whole inertia range.
    let Some(w) = w_range else {
        return Implementation {
            period,
            verdict: Verdict::Inconclusive,
            summary: format!("not certified at T = {} s: {mu_note}", fmt_num(period)),
            model: format!("{} {}", model_text(ctx.sampling), lp.note),
            rows,
            p: None,
        };
    };
    // A law whose feedback acts through an exact model (β = 0, no torque feedback) commands the
    // error acceleration −K x_k whatever M(q): each joint's held loop is a fixed linear map, and
    // its contraction is the certificate (no inertia range, no solver).
    if lp.beta == 0.0 && lp.k_torque.iter().all(|x| *x == 0.0) {
        if let Some(joints) = decoupled_pd(&lp.k_model) {
            let blocks: Result<Vec<usize>, String> = joints
                .iter()
                .enumerate()
                .map(|(i, &(kp, kv))| {
                    SampledPd::new(kp, kv, period)
                        .with(ctx.sampling)
                        .contraction()
                        .map_err(|e| format!("joint {}: {e}", i + 1))
                })
                .collect();
            if let Ok(blocks) = blocks {
                let p = blocks.iter().copied().max().unwrap_or(1);
                let path = path_row(ctx, sc, &joints, period);
                let contained = path.verdict == Verdict::Pass;
                rows.push(ImplementationRow {
                    name: "contraction of each joint's held loop (exact model: ë = −K x_k)".into(),
                    value: format!("‖Φᵢ^p‖₂ ≤ 1/2 with p ≤ {p} periods"),
                    verdict: Verdict::Pass,
                    note: if ctx.sampling == Sampling::default() {
                        "Φᵢ = [[1 − k_p T²/2, T − k_v T²/2], [−k_p T, 1 − k_v T]], the one-period map of \
                         joint i; a power of it with 2-norm at most 1/2 proves x_k → 0 geometrically \
                         (certify/src/lmi/sampled_linf.rs)"
                            .into()
                    } else {
                        format!(
                            "Φᵢ the one-period map of joint i's held loop with {} (its state carries the \
                             memory the estimate and the delay need); a power of it with 2-norm at most 1/2 \
                             proves the state → 0 geometrically (certify/src/lmi/sampled_linf.rs)",
                            ctx.sampling.describe()
                        )
                    },
                });
                let why = path.note.clone();
                rows.push(path);
                return Implementation {
                    period,
                    verdict: if contained {
                        Verdict::Pass
                    } else {
                        Verdict::Inconclusive
                    },
                    summary: if contained {
                        format!(
                            "certified at T = {} s: each joint's held loop contracts (‖Φᵢ^p‖₂ ≤ 1/2, p ≤ {p})",
                            fmt_num(period)
                        )
                    } else {
                        format!(
                            "stable but not certified in the region at T = {} s: each joint's held loop \
                             contracts, but {why}",
                            fmt_num(period)
                        )
                    },
                    model: format!("{} {}", model_text(ctx.sampling), lp.note),
                    rows,
                    p: None,
                };
            }
        }
    }
    let cert = lp_w(w).certify();
    let (verdict, value, note, p) = match cert {
        Ok(c) => (
            c.verdict,
            format!(
                "λ_min(P) = {}, λ_min(−ΔV form) = {} (re-check tolerance {})",
                fmt_num(c.min_eigs[0]),
                fmt_num(c.min_eigs[1]),
                fmt_num(c.tolerance)
            ),
            format!(
                "{}; {mu_note}, β = {}; λ₁ = {}, λ₂ = {}",
                c.note,
                fmt_num(lp.beta),
                fmt_num(c.lambdas[0]),
                fmt_num(c.lambdas[1])
            ),
            c.p,
        ),
        Err(e) => (
            Verdict::Inconclusive,
            "not computed".into(),
            format!("the certificate search failed: {e}"),
            None,
        ),
    };
    rows.push(ImplementationRow {
        name: "quadratic certificate of the sampled error loop over [μ1, μ2] and the model error"
            .into(),
        value,
        verdict,
        note,
    });
    let summary = match verdict {
        Verdict::Pass => format!(
            "certified at T = {} s: the sampled error loop is quadratically stable for every inertia in \
             [μ1, μ2] and model error up to β = {}",
            fmt_num(period),
            fmt_num(lp.beta)
        ),
        _ => format!(
            "not certified at T = {} s: no quadratic certificate over the inertia range was found (the \
             frozen loop is stable at the configurations tried, max ρ = {})",
            fmt_num(period),
            fmt_num(rho)
        ),
    };
    Implementation {
        period,
        verdict,
        summary,
        model: format!("{} {}", model_text(ctx.sampling), lp.note),
        rows,
        p,
    }
}

/// The held loop's path from the scenario's start, joint by joint in the implementation model
/// ([`SampledPd::free_samples`], the plant frozen as in the contraction certificate): q̇ = q̇_d − ė
/// within the speed bound and, on a bounded joint, q = q_d − e within the joint box, at every
/// time (within a period from its two ends and a slope bound: |q̈| ≤ sup|q̈_d| + |u_k|,
/// |q̇| ≤ sup|q̇_d| + max|ė|; after the samples from their tail bound). The run stops where the
/// state leaves the region, so a certificate whose path leaves it is not a PASS.
fn path_row(
    ctx: &Context<'_>,
    sc: &Scenario,
    joints: &[(f64, f64)],
    period: f64,
) -> ImplementationRow {
    let name = "the held loop's path from the start stays in the region".to_string();
    let (_, qd_sup, qdd_sup) = sc.trajectory.sup_norms();
    let half = 0.5 * period;
    let up = 1.0 + 1e-9;
    let mut peaks = Vec::new();
    for (i, &(kp, kv)) in joints.iter().enumerate() {
        let [qd0, qdd0, ..] = sc.trajectory.joint(i, 0.0);
        let x0 = [qd0 - sc.q0[i], qdd0 - sc.qd0[i]];
        let free = match SampledPd::new(kp, kv, period)
            .with(ctx.sampling)
            .free_samples(x0)
        {
            Ok(f) => f,
            Err(e) => {
                return ImplementationRow {
                    name,
                    value: "not computed".into(),
                    verdict: Verdict::Inconclusive,
                    note: format!("joint {}: {e}", i + 1),
                }
            }
        };
        let speed = ctx.arm.region.qd.get(i).map_or(f64::INFINITY, |v| v.abs());
        let [lo, hi] = ctx.arm.region.q[i];
        let bounded = hi - lo < 2.0 * std::f64::consts::PI - 1e-9;
        // The largest |q̇| and the nearest approach of q to the box over the whole path.
        let (mut top, mut q_lo, mut q_hi) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
        for (k, w) in free.samples.windows(2).enumerate() {
            let ([e0, ed0, u], [e1, ed1, _]) = (w[0], w[1]);
            let (t0, t1) = (k as f64 * period, (k + 1) as f64 * period);
            let (a, b) = (sc.trajectory.joint(i, t0), sc.trajectory.joint(i, t1));
            // ė at the end of the period under the held command: the next sample's.
            let ed_end = ed1;
            let qd_ends = (a[1] - ed0).abs().max((b[1] - ed_end).abs());
            top = top.max(qd_ends + half * (qdd_sup[i] + u.abs()));
            let slope = qd_sup[i] + ed0.abs().max(ed_end.abs());
            for q in [a[0] - e0, b[0] - e1] {
                q_lo = q_lo.min(q - half * slope);
                q_hi = q_hi.max(q + half * slope);
            }
        }
        let [e_tail, ed_tail] = free.tail;
        top = top.max(qd_sup[i] + ed_tail) * up;
        let room_after = crate::common::joint_room(ctx.arm, &sc.trajectory, i);
        peaks.push(format!("{}/{}", fmt_num(top), fmt_num(speed)));
        if top > speed {
            return ImplementationRow {
                name,
                value: "leaves the speed box".into(),
                verdict: Verdict::Inconclusive,
                note: format!(
                    "joint {}'s path from the start reaches |q̇| ≤ {} above its speed bound {} (the held \
                     loop's free response in the implementation model, q̇ = q̇_d − ė)",
                    i + 1,
                    fmt_num(top),
                    fmt_num(speed)
                ),
            };
        }
        if bounded && (q_lo < lo || q_hi > hi || e_tail > room_after) {
            return ImplementationRow {
                name,
                value: "leaves the joint box".into(),
                verdict: Verdict::Inconclusive,
                note: format!(
                    "joint {}'s path from the start reaches q ∈ [{}, {}] against its box [{}, {}] (the held \
                     loop's free response in the implementation model, q = q_d − e)",
                    i + 1,
                    fmt_num(q_lo),
                    fmt_num(q_hi),
                    fmt_num(lo),
                    fmt_num(hi)
                ),
            };
        }
    }
    ImplementationRow {
        name,
        value: format!("sup|q̇ᵢ| against the speed bound: {}", peaks.join(", ")),
        verdict: Verdict::Pass,
        note: "q̇ = q̇_d − ė and q = q_d − e along each joint's held loop from the scenario's start, in \
               the implementation model, at every sample and between them by a slope bound \
               (certify/src/lmi/sampled_linf.rs)"
            .into(),
    }
}

/// The per-joint gains (k_p,i, k_v,i) of a feedback `[diag(k_p), diag(k_v)]`, `None` if it couples
/// joints.
fn decoupled_pd(k: &DMatrix<f64>) -> Option<Vec<(f64, f64)>> {
    let n = k.nrows();
    if k.ncols() != 2 * n {
        return None;
    }
    for i in 0..n {
        for j in 0..2 * n {
            if j != i && j != n + i && k[(i, j)] != 0.0 {
                return None;
            }
        }
    }
    Some((0..n).map(|i| (k[(i, i)], k[(i, n + i)])).collect())
}

/// The configurations the evidence is sought at: the centre of the q box and its corners (a
/// full-turn joint contributes −π/2, 0 and π/2 instead of its two ends, which are the same
/// configuration), at most 3⁷ points.
fn probe_points(ctx: &Context<'_>) -> Vec<Vec<f64>> {
    let values: Vec<Vec<f64>> = ctx
        .arm
        .region
        .q
        .iter()
        .map(|[lo, hi]| {
            let c = 0.5 * (lo + hi);
            if hi - lo >= 2.0 * std::f64::consts::PI - 1e-9 {
                vec![
                    c,
                    c - std::f64::consts::FRAC_PI_2,
                    c + std::f64::consts::FRAC_PI_2,
                ]
            } else {
                vec![c, *lo, *hi]
            }
        })
        .collect();
    let mut points = vec![Vec::new()];
    for v in &values {
        let mut next = Vec::with_capacity(points.len() * v.len());
        for p in &points {
            for x in v {
                let mut q = p.clone();
                q.push(*x);
                next.push(q);
            }
        }
        points = next;
        if points.len() > 2187 {
            points.truncate(2187);
        }
    }
    points
}

/// M(q)⁻¹ at the nominal θ, `None` if M is not positive definite there.
fn inverse_mass(ctx: &Context<'_>, q: &[f64]) -> Option<DMatrix<f64>> {
    let d = ctx.dynamics;
    let mut env = armgen_gen::sym::eval::Env::zeros(d.n, d.p);
    env.q.copy_from_slice(q);
    env.theta = ctx.arm.theta_nominal();
    let m = d.graph.eval_all(&d.mass_matrix, &env);
    let m = DMatrix::from_row_slice(d.n, d.n, &m);
    m.cholesky().map(|c| c.inverse())
}

/// The bounds of a model-error computed-torque law τ = M̂(q)(q̈_d + K_v ė + K_p e) + N̂(q, q̇)
/// for its loop as implemented, by the small-gain argument of the input-output design with the
/// sampled loop's gains (see [`carry_over`]).
#[derive(Clone, Debug)]
pub struct SampledBound {
    /// W* ≥ sup ‖w‖∞, the input of the held PD loop, rad/s².
    pub w: f64,
    /// sup ‖e(t)‖∞, rad.
    pub e: f64,
    /// sup ‖ė(t)‖∞, rad/s.
    pub ed: f64,
    /// The largest gains over the joints (w → e, ė, u).
    pub gains: SampledGains,
    /// The largest free-response peaks over the joints.
    pub free: FreePeaks,
    /// The fixed-point terms [A2, B1, C0] (C0 with the drift).
    pub terms: [f64; 3],
    /// The plant's drift over a period: T‖M⁻¹‖‖b‖ (rad/s²) and T‖M⁻¹‖‖A‖ (1, per ‖q̈‖₂ in rad/s²),
    /// see [`drift_rate`].
    pub drift: [f64; 2],
}

/// [r0, r1] of [`drift_rate`] for a speed box (rad/s per joint).
pub type DriftBound<'a> = dyn Fn(&[f64]) -> Result<[f64; 2], String> + 'a;

/// Carries the bounds of a model-error computed-torque law over to its sampled loop: the held
/// command gives ë = −K x_k + w, w(t) = −η_k + (q̈_d(t) − q̈_d(t_k)) + δ(t), with η_k the model
/// error at the sample (M(q) and the model terms as at t_k), δ(t) = F(t_k) − F(t) the change over
/// the period of the plant's response F = M(q)⁻¹(τ_k − N(q, q̇)) to the held torque,
/// ‖δ(t)‖∞ ≤ T·sup‖Ḟ‖ ≤ T(r0 + r1‖q̈‖₂) ([`drift_rate`], `drift`: certified over the region, the
/// declared parameter box and a box of q̇ that the bounds found must keep q̇ in, searched by
/// iteration; ‖q̈‖₂ ≤ √n(sup|q̈_d| + f_u + (γ_u + 1)W), so it adds to C0 and B1), and η_k bounded as ‖η_k‖∞ ≤ √nβ‖Kx_k‖∞ + d0 + d1√n‖ė_k‖∞ + d2 n‖ė_k‖∞² ([`crate::model_error`]), and
/// ‖q̈_d(t) − q̈_d(t_k)‖∞ ≤ j = T max sup|q⃛_d,i| (with the delay the command, η and the frozen
/// plant are those of the previous sample and T becomes 2T in j and in δ; with q̇ from the
/// difference nothing is carried over, see the error). With the held loop's certified peak gains
/// γ_u, γ_ė, γ_e and free-response peaks f from x(0) ([`SampledPd`], per joint, the largest
/// taken), ‖Kx_k‖∞ ≤ f_u + γ_u W and ‖ė‖∞ ≤ f_ė + γ_ė W on every [0, t_k), so by induction over
/// the samples W = sup‖w‖∞ obeys W ≤ C0 + B1 W + A2 W²; its smaller root W* gives
/// sup‖e‖∞ ≤ f_e + γ_e W*, sup‖ė‖∞ ≤ f_ė + γ_ė W*.
pub fn carry_over(
    kp: &[f64],
    kv: &[f64],
    (period, sampling): (f64, Sampling),
    t: &Terms,
    sc: &Scenario,
    drift: &DriftBound<'_>,
) -> Result<SampledBound, String> {
    let n = kp.len();
    if sampling.velocity == Velocity::Difference {
        return Err(
            "with q̇ from the backward difference the law's velocity terms see the estimate's error \
             (N̂(q, q̂̇) against N(q, q̇), |q̂̇ − q̇| ≤ T sup|q̈|/2 with q̈ not bounded by this check), which \
             the small-gain argument does not bound"
                .into(),
        );
    }
    // A delayed command meets the plant up to two periods after its sample: q̈_d and the plant
    // move against it over 2T (a drawn craig-small-gain instance at T = 18.6 ms whose bound left
    // that out was exceeded by 30 %).
    let hold = if sampling.delay { 2.0 * period } else { period };
    let mut gains = SampledGains {
        e: 0.0,
        ed: 0.0,
        u: 0.0,
        block: 0,
    };
    let mut free = FreePeaks {
        e: 0.0,
        ed: 0.0,
        u: 0.0,
    };
    // Joints with the same gains have the same held loop: its gains are computed once.
    let mut known: Vec<((u64, u64), SampledGains)> = Vec::new();
    for i in 0..n {
        let pd = SampledPd::new(kp[i], kv[i], period).with(sampling);
        let key = (kp[i].to_bits(), kv[i].to_bits());
        let g = match known.iter().find(|(k, _)| *k == key) {
            Some((_, g)) => *g,
            None => {
                let g = pd.gains().map_err(|e| format!("joint {}: {e}", i + 1))?;
                known.push((key, g));
                g
            }
        };
        let [qd, qdd, ..] = sc.trajectory.joint(i, 0.0);
        let f = pd
            .free_response([qd - sc.q0[i], qdd - sc.qd0[i]])
            .map_err(|e| format!("joint {}: {e}", i + 1))?;
        gains = SampledGains {
            e: gains.e.max(g.e),
            ed: gains.ed.max(g.ed),
            u: gains.u.max(g.u),
            block: gains.block.max(g.block),
        };
        free = FreePeaks {
            e: free.e.max(f.e),
            ed: free.ed.max(f.ed),
            u: free.u.max(f.u),
        };
    }
    let rn = (n as f64).sqrt();
    let j = hold
        * sc.trajectory
            .sup_jerk()
            .iter()
            .fold(0.0f64, |m, &x| m.max(x));
    let [d0, d1, d2] = t.d;
    let up = 1.0 + 1e-12;
    let c0 =
        (j + d0 + rn * t.beta * free.u + d1 * rn * free.ed + d2 * n as f64 * free.ed * free.ed)
            * up;
    let b1 =
        (rn * t.beta * gains.u + d1 * rn * gains.ed + 2.0 * d2 * n as f64 * free.ed * gains.ed)
            * up;
    let a2 = d2 * n as f64 * gains.ed * gains.ed * up;
    let root = |a2: f64, b1: f64, c0: f64| {
        fixed_point(a2, b1, c0).ok_or_else(|| {
            format!(
                "the small-gain inequality of the sampled loop, W ≤ {} + {}W + {}W², has no root \
                 (B1 ≥ 1 or (1 − B1)² ≤ 4A2C0; held-loop gains γ_u = {}, γ_ė = {})",
                fmt_num(c0),
                fmt_num(b1),
                fmt_num(a2),
                fmt_num(gains.u),
                fmt_num(gains.ed)
            )
        })
    };
    // The plant's drift: ‖Ḟ‖ ≤ ‖M⁻¹‖(‖b‖ + ‖A‖‖q̈‖₂) ([`drift_rate`]) with
    // ‖q̈‖₂ ≤ √n(max sup|q̈_d,i| + ‖ë‖∞) and ‖ë‖∞ ≤ ‖Kx_k‖∞ + W ≤ f_u + (γ_u + 1)W: affine in W,
    // so it enters C0 and B1. The bound is taken on a box of q̇ that the bounds found must keep q̇
    // in, |q̇ᵢ| ≤ sup|q̇_d,i| + f_ė + γ_ė W, searched from the root without the drift (each box
    // 10 % above the last W) until the root with the drift stays within it.
    let (_, qd_d, qdd_d) = sc.trajectory.sup_norms();
    let qdd_max = qdd_d.iter().fold(0.0f64, |m, &a| m.max(a));
    let qd_box = |w: f64| -> Vec<f64> {
        qd_d.iter()
            .map(|v| (v + free.ed + gains.ed * w) * up)
            .collect()
    };
    let mut guess = root(a2, b1, c0)?;
    let mut last = String::new();
    for _ in 0..DRIFT_ITERATIONS {
        let assumed = guess * 1.1;
        let [r0, r1] = drift(&qd_box(assumed))?;
        let c0_drift = (c0 + hold * (r0 + r1 * rn * (qdd_max + free.u))) * up;
        let b1_drift = (b1 + hold * r1 * rn * (gains.u + 1.0)) * up;
        match root(a2, b1_drift, c0_drift) {
            Ok(w) if w <= assumed => {
                return Ok(SampledBound {
                    w,
                    e: (free.e + gains.e * w) * up,
                    ed: (free.ed + gains.ed * w) * up,
                    gains,
                    free,
                    terms: [a2, b1_drift, c0_drift],
                    drift: [hold * r0, hold * r1],
                });
            }
            Ok(w) => guess = w,
            Err(e) => {
                last = format!(
                    "{e}; the plant's change over a period adds T‖M⁻¹‖‖b‖ = {} rad/s² and \
                     T‖M⁻¹‖‖A‖ = {} /s·‖q̈‖ (both shrink with T)",
                    fmt_num(hold * r0),
                    fmt_num(hold * r1)
                );
                break;
            }
        }
        last =
            "the bounds with the plant's change over a period leave the box of q̇ it was bounded on"
                .to_string();
    }
    Err(last)
}

/// The branch-and-bound budget of each norm in [`drift_rate`], boxes.
const DRIFT_BOXES: usize = 4_000;

/// Rounds of [`carry_over`]'s search for a box of q̇ that its drift bound keeps q̇ in.
const DRIFT_ITERATIONS: usize = 6;

/// The rate Ḟ = −M⁻¹(Ṁq̈ + Ṅ) at which the plant's acceleration under a held torque changes, as
/// ‖Ḟ‖ ≤ r0 + r1‖q̈‖₂ with [r0, r1] = ‖M⁻¹‖·[sup‖b‖, sup‖A‖] (rad/s³, 1/s): along a motion,
/// Ṁq̈ + Ṅ = (∂τ/∂q)q̇ + (∂τ/∂q̇)q̈ = A(q, q̇)q̈ + b(q, q̇) for the inverse dynamics τ = M q̈ + N
/// (A = Σⱼ(∂M/∂qⱼ)q̇ⱼ + ∂N/∂q̇, b = (∂N/∂q)q̇), both bounded by branch and bound on the symbolic
/// derivatives over the region's q box, every θ in the declared box and |q̇ᵢ| ≤ `qd[i]` (at most
/// the region's speed bound); ‖M⁻¹‖ is the certified model bound. Coulomb friction (sign q̇) has
/// no derivative: refused.
pub fn drift_rate(ctx: &Context<'_>, qd: &[f64]) -> Result<[f64; 2], String> {
    Drift::of(ctx)?.rate(ctx, qd)
}

/// The expressions A and b of [`drift_rate`], derived once and bounded on each speed box asked.
pub struct Drift {
    graph: armgen_gen::sym::Graph,
    b: Vec<armgen_gen::sym::Ex>,
    a: Vec<armgen_gen::sym::Ex>,
}

impl Drift {
    /// A and b of `ctx`'s dynamics, or why the drift has no bound (Coulomb friction).
    pub fn of(ctx: &Context<'_>) -> Result<Drift, String> {
        use armgen_gen::sym::{Node, Var};
        let d = ctx.dynamics;
        let n = d.n;
        let mut g = d.graph.clone();
        if g.reachable(&d.friction)
            .into_iter()
            .any(|e| matches!(g.node(e), Node::Sign(_)))
        {
            return Err(
                "Coulomb friction sign(q̇) makes the plant's change over a period unbounded".into(),
            );
        }
        // b = (∂τ/∂q)q̇ at q̈ = 0 (the box of `rate` fixes q̈ = 0); A = ∂/∂q̈ of (∂τ/∂q)q̇ +
        // (∂τ/∂q̇)q̈, column j: (∂/∂q̈ⱼ)(∂τ/∂q)q̇ + ∂τ/∂q̇ⱼ, independent of q̈ (τ is affine in q̈).
        let mut b = vec![g.zero(); n];
        for j in 0..n {
            let by_q = g.diff_all(&d.inverse_dynamics, Var::Q(j as u16));
            let qdj = g.var(Var::Qd(j as u16));
            for i in 0..n {
                let t = g.mul(by_q[i], qdj);
                b[i] = g.add(b[i], t);
            }
        }
        let mut a = vec![g.zero(); n * n];
        for j in 0..n {
            let by_qdd = g.diff_all(&b, Var::Qdd(j as u16));
            let by_qd = g.diff_all(&d.inverse_dynamics, Var::Qd(j as u16));
            for i in 0..n {
                a[i * n + j] = g.add(by_qdd[i], by_qd[i]);
            }
        }
        Ok(Drift { graph: g, b, a })
    }

    /// [r0, r1] of [`drift_rate`] on the speed box `qd` (rad/s per joint, at most the region's).
    pub fn rate(&self, ctx: &Context<'_>, qd: &[f64]) -> Result<[f64; 2], String> {
        use armgen_certify::bounds::{bound_matrix_norm, region_box, Interval, Options};
        let n = self.b.len();
        let mut region = region_box(&ctx.arm.region, &ctx.arm.params, ThetaRange::Uncertain);
        for (bx, &v) in region.qd.iter_mut().zip(qd) {
            *bx = Interval::symmetric(v.min(bx.hi()));
        }
        region.qdd = vec![Interval::point(0.0); n];
        // A smaller budget than the model bounds': the two norms cost minutes at 6 DOF with
        // 20 000 boxes, and a looser enclosure is still an upper bound (its gap is what is lost).
        let opts = Options {
            gap: 0.05,
            max_boxes: DRIFT_BOXES,
            ..Options::default()
        };
        let g = &self.graph;
        let b_b = bound_matrix_norm(g, &self.b, n, 1, &region, &opts).map_err(|e| e.to_string())?;
        let a_b = bound_matrix_norm(g, &self.a, n, n, &region, &opts).map_err(|e| e.to_string())?;
        let mb = ctx.bounds(ThetaRange::Uncertain)?;
        let minv = mb.minv_norm.certified[1];
        let r = [minv * b_b.certified[1], minv * a_b.certified[1]];
        if r.iter().all(|x| x.is_finite()) {
            Ok(r)
        } else {
            Err("the plant's change over a period is not bounded (an infinite bound)".into())
        }
    }
}

/// The claims of a [`SampledBound`], and the implementation row that derives them, once the
/// bounds are shown to keep q̇ in the speed box (`speed_room` of q̇_d) and q in the joint box
/// (`q_room` of q_d, +∞ for full-turn joints): the bounds the terms d0, d1, d2 rest on.
pub fn carried_claims(
    bound: Result<SampledBound, String>,
    period: f64,
    [speed_room, q_room]: [f64; 2],
    n: usize,
) -> (Option<Vec<Claim>>, ImplementationRow) {
    let checked = bound.and_then(|b| {
        let e_room = (n as f64).sqrt() * b.e;
        if b.ed > speed_room {
            Err(format!(
                "sup ‖ė‖∞ ≤ {} of the sampled loop exceeds the room {} of q̇_d in the speed box",
                fmt_num(b.ed),
                fmt_num(speed_room)
            ))
        } else if e_room > q_room {
            Err(format!(
                "√n sup ‖e‖∞ = {} of the sampled loop exceeds the room {} of q_d in the joint box",
                fmt_num(e_room),
                fmt_num(q_room)
            ))
        } else {
            Ok(b)
        }
    });
    match checked {
        Ok(b) => {
            let claims = vec![
                Claim::sup(
                    "sup_t ‖e(t)‖∞ ≤ f_e + γ_e W* (the sampled loop)",
                    Signal::EInf,
                    b.e,
                ),
                Claim::sup(
                    "sup_t ‖ė(t)‖∞ ≤ f_ė + γ_ė W* (the sampled loop)",
                    Signal::EdInf,
                    b.ed,
                ),
            ];
            let [a2, b1, c0] = b.terms;
            let row = claims_row(
                period,
                Ok((
                    format!("‖e‖∞ ≤ {}, ‖ė‖∞ ≤ {} (W* = {} rad/s²)", fmt_num(b.e), fmt_num(b.ed), fmt_num(b.w)),
                    format!(
                        "the held loop's certified peak gains γ_e = {}, γ_ė = {}, γ_u = {} (contraction: ‖Φ^p‖₂ ≤ 1/2 \
                         for p = {} periods) and free-response peaks f_e = {}, f_ė = {}, f_u = {} from x(0); W ≤ {} + {}W + {}W² \
                         (the model error at the samples, the variation of q̈_d over a period and the plant's change over \
                         a period, T‖Ḟ‖ ≤ {} + {}‖q̈‖₂); q̇ and q stay in the boxes the model-error terms are certified on",
                        fmt_num(b.gains.e),
                        fmt_num(b.gains.ed),
                        fmt_num(b.gains.u),
                        b.gains.block,
                        fmt_num(b.free.e),
                        fmt_num(b.free.ed),
                        fmt_num(b.free.u),
                        fmt_num(c0),
                        fmt_num(b1),
                        fmt_num(a2),
                        fmt_num(b.drift[0]),
                        fmt_num(b.drift[1])
                    ),
                )),
            );
            (Some(claims), row)
        }
        Err(why) => (None, claims_row(period, Err(why))),
    }
}

/// The implementation row that carries a theorem's claims over to the sampled loop: PASS with
/// the bounds found and how; INCONCLUSIVE with why they could not be.
pub fn claims_row(period: f64, outcome: Result<(String, String), String>) -> ImplementationRow {
    let name = "the theorem's bounds carried over to the sampled loop".to_string();
    match outcome {
        Ok((value, note)) => ImplementationRow {
            name,
            value,
            verdict: Verdict::Pass,
            note,
        },
        Err(why) => ImplementationRow {
            name,
            value: "not certified".into(),
            verdict: Verdict::Inconclusive,
            note: format!(
                "at T = {} s the bounds the theorem claims are shown for the continuous-time loop only: {why}",
                fmt_num(period)
            ),
        },
    }
}

/// Carries the claims of a model-error computed-torque law with gains `[kp, kv]` over to its
/// loop as implemented at [`Context::period`] ([`carry_over`]): on success they
/// replace the continuous-time bounds in `out.claims` (ultimate bounds stay), and the row that
/// derives them, PASS or INCONCLUSIVE, becomes `out.sampled`.
/// Used by the three theories of that law (approximate computed torque, Craig's small-gain
/// design and the Lyapunov/SPR design).
pub fn carry_claims(
    out: &mut crate::Checks,
    ctx: &Context<'_>,
    sc: &Scenario,
    [kp, kv]: [&[f64]; 2],
    t: &Terms,
) {
    let speed_room = crate::common::speed_room(ctx.arm, &sc.trajectory);
    let q_room = if crate::common::every_box_full_turn(ctx.arm) {
        f64::INFINITY
    } else {
        crate::common::trajectory_room(ctx.arm, &sc.trajectory)
    };
    // The derivatives once; each speed box the carry-over tries is bounded with them.
    let exprs = Drift::of(ctx);
    let drift = |qd: &[f64]| exprs.as_ref().map_err(Clone::clone)?.rate(ctx, qd);
    // The period and the implementation model are the context's (`controller!` may override the
    // arm's); the scenario gives the start and the trajectory.
    let bound = carry_over(kp, kv, (ctx.period, ctx.sampling), t, sc, &drift);
    let (claims, row) = carried_claims(bound, ctx.period, [speed_room, q_room], ctx.n());
    if let Some(mut claims) = claims {
        claims.extend(out.claims.iter().filter(|c| !c.for_all_t).cloned());
        out.claims = claims;
    }
    out.sampled = Some(row);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pendulum: M = I + m c² constant, N = m g c sin q + b q̇, so along a motion Ṁq̈ + Ṅ =
    /// b q̈ + m g c cos(q) q̇: [r0, r1] = [m g c q̇_max, b]/(I + m c²) in closed form. The
    /// certified bounds must enclose them from above within the search's gap.
    #[test]
    fn the_drift_rate_of_a_pendulum_is_its_closed_form() {
        let (m, c, izz, b, g) = (0.94, 0.2229, 0.011, 0.016, 9.81);
        let src = format!(
            r#"
name = "pendulum"
gravity = [0.0, -{g}, 0.0]
kinematics = "dh"
[[link]]
name = "link"
type = "continuous"
dh = {{ a = 0.0, alpha = 0.0, d = 0.0, theta = 0.0 }}
mass = {m}
com = [0.0, -{c}, 0.0]
inertia = {{ ixx = 0.011, iyy = 1.0e-4, izz = {izz} }}
friction = {{ viscous = {b} }}
[region]
q = [[-3.141592653589793, 3.141592653589793]]
qd = [6.0]
[region.trajectory]
q = [1.0]
qd = [1.0]
qdd = [1.0]
"#
        );
        let arm = armgen_gen::describe::parse_toml("p.toml", &src).unwrap();
        let d = armgen_gen::dynamics::derive(&arm);
        let ctx = Context::new(&arm, &d);
        let inertia = izz + m * c * c;
        for qd in [2.0, 6.0, 9.0] {
            let [r0, r1] = drift_rate(&ctx, &[qd]).unwrap();
            // The speed box is the smaller of the one asked and the region's (6 rad/s).
            let want = [m * g * c * qd.min(6.0) / inertia, b / inertia];
            for (got, want) in [r0, r1].iter().zip(want) {
                assert!(
                    *got >= want * (1.0 - 1e-9) && *got <= want * 1.06,
                    "q̇ ≤ {qd}: {got} against the closed form {want}"
                );
            }
        }
    }
}

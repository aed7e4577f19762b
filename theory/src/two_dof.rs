//! The two-degree-of-freedom robust design (Sugie, Yoshikawa, Osuka et al. 1988; Lewis et al.
//! Theorem 5.2-5): a reference prefilter K1(s) shapes the tracking response, a PID feedback K2(s)
//! fixes the robustness.
//!
//! K1(s) = ω_f²/(s² + 2ζ_f ω_f s + ω_f²) per joint (stable, K1(0) = 1) maps q_d to q_f; with
//! e_f = q_f − q, v = K_p e_f + K_v ė_f + K_i ∫e_f and τ = M̂(q)(q̈_f + v) + N̂(q, q̇) (model θ̂),
//! the plant at θ gives ë_f + K_v ė_f + K_p e_f + K_i ∫e_f = η, η = M⁻¹(ΔM(q̈_f + v) + ΔN): with
//! z = [∫e_f; e_f; ė_f], ż = Az + Bη, A Hurwitz iff k_v k_p > k_i per joint (Routh). The book's
//! statement was not recovered (NOT FOUND); the theorem here is derived by armgen
//! like [`super::craig_small_gain`]: ‖η‖∞ ≤ √nβ‖v‖∞ + d0 + d1√n‖ė_f‖∞ + d2 n‖ė_f‖∞² with the
//! certified bounds of [`crate::model_error::error_terms`] and
//! d0 = βQ_f + (ν_G + ν_C V_f²)/(1 − β̂) + ΔF/μ1, where V_f, Q_f bound the prefilter's sup ‖q̇_f‖, ‖q̈_f‖ for the scenario's trajectory
//! (certified L1 norms of K1 and sK1), and the certified L∞ gains γ_v, γ_ė, γ_e of the PID loop
//! give the fixed point h* and sup‖e_f‖∞ ≤ γ_e h*. The robustness margin 1/(√nγ_v) is the largest
//! relative inertia error β the small-gain part tolerates. See `docs/controllers/two-dof.md`.

use super::common::{self, num};
use super::model_error::{self, error_terms, theta_box};
use super::small_gain::fixed_point;
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{LmiEntry, LmiKind, Relation, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::lmi::linf::linf_gain;
use armgen_certify::lmi::statespace::StateSpace;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The two-degree-of-freedom theory.
pub struct TwoDof;

const SOURCE: &str =
    "derived by armgen after Sugie, Yoshikawa, Osuka et al. (1988) and the small-gain theorem; \
                      Lewis et al. (2004) Theorem 5.2-5 (NOT FOUND)";

/// The relative model error of the example gains and the scenario.
const EPS: f64 = 0.05;

/// Certified [lower, upper] L∞ gains of the PID error loop (max over the joints).
#[derive(Clone, Copy, Debug)]
pub struct PidGains {
    /// η → v = K_i ∫e_f + K_p e_f + K_v ė_f.
    pub v: [f64; 2],
    /// η → ė_f.
    pub ed: [f64; 2],
    /// η → e_f.
    pub e: [f64; 2],
}

/// One joint's PID loop ż = Az + bη, z = [∫e_f, e_f, ė_f], with output row `c`.
fn pid_system(kp: f64, kv: f64, ki: f64, c: [f64; 3]) -> Option<StateSpace> {
    let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -ki, -kp, -kv]);
    let b = DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]);
    StateSpace::new(
        a,
        b,
        DMatrix::from_row_slice(1, 3, &c),
        DMatrix::zeros(1, 1),
    )
    .ok()
}

/// Routh-Hurwitz for s³ + k_v s² + k_p s + k_i with positive coefficients: k_v k_p − k_i (> 0 iff
/// Hurwitz), the smallest over the joints.
pub fn routh_margin(kp: &[f64], kv: &[f64], ki: &[f64]) -> f64 {
    (0..kp.len())
        .map(|i| kv[i] * kp[i] - ki[i])
        .fold(f64::INFINITY, f64::min)
}

fn linf_entry(
    name: String,
    sys: &StateSpace,
    r: &armgen_certify::lmi::linf::LinfReport,
) -> LmiEntry {
    LmiEntry {
        id: None,
        role: crate::checks::Role::Figure,
        gain: None,
        name,
        kind: LmiKind::LinfGain,
        a: Some(armgen_certify::lmi::linalg::rows(&sys.a)),
        b: Some(armgen_certify::lmi::linalg::rows(&sys.b)),
        c: Some(armgen_certify::lmi::linalg::rows(&sys.c)),
        d: Some(armgen_certify::lmi::linalg::rows(&sys.d)),
        p: None,
        value: Some(r.upper),
        verdict: Verdict::Pass,
        min_eig: None,
        tolerance: None,
        note: Some(format!(
            "certified [{}, {}]; {}",
            num(r.lower),
            num(r.upper),
            r.method
        )),
    }
}

/// The distinct per-joint values of a tuple of gains, with the joints they belong to.
fn distinct<const K: usize>(rows: Vec<[f64; K]>) -> Vec<([f64; K], Vec<usize>)> {
    let mut out: Vec<([f64; K], Vec<usize>)> = Vec::new();
    for (i, r) in rows.into_iter().enumerate() {
        match out.iter_mut().find(|(x, _)| *x == r) {
            Some((_, js)) => js.push(i),
            None => out.push((r, vec![i])),
        }
    }
    out
}

/// Certified L∞ gains of the PID loop, η → v, ė_f, e_f (block diagonal: the ∞-norm gain is the
/// largest joint's), and the report entries. `None` if a loop is not Hurwitz.
pub fn pid_loop_gains(kp: &[f64], kv: &[f64], ki: &[f64]) -> Option<(PidGains, Vec<LmiEntry>)> {
    let mut g = PidGains {
        v: [0.0; 2],
        ed: [0.0; 2],
        e: [0.0; 2],
    };
    let mut entries = Vec::new();
    let rows = (0..kp.len()).map(|i| [kp[i], kv[i], ki[i]]).collect();
    for ([p, v, i], joints) in distinct(rows) {
        let js = joints
            .iter()
            .map(|j| (j + 1).to_string())
            .collect::<Vec<_>>()
            .join(", ");
        for (name, c, slot) in [
            ("v", [i, p, v], &mut g.v),
            ("ė_f", [0.0, 0.0, 1.0], &mut g.ed),
            ("e_f", [0.0, 1.0, 0.0], &mut g.e),
        ] {
            let sys = pid_system(p, v, i, c)?;
            let r = linf_gain(&sys).ok()?;
            entries.push(
                linf_entry(
                    format!("L∞ gain of the PID loop (joint {js}), η → {name}"),
                    &sys,
                    &r,
                )
                .decided_by("kv"),
            );
            slot[0] = slot[0].max(r.lower);
            slot[1] = slot[1].max(r.upper);
        }
    }
    Some((g, entries))
}

/// Certified sup bounds of the prefilter output for the scenario's start (filter at rest at
/// q_d(0), as the plant): per joint V_f,i ≥ sup|q̇_f,i|, Q_f,i ≥ sup|q̈_f,i|, and the L1 norms
/// ‖K1‖₁, ‖sK1‖₁ (certified upper ends), with their report entries.
///
/// With y = q_f − q_d(0), u = q_d − q_d(0): ÿ + 2ζωẏ + ω²y = ω²u, y(0) = ẏ(0) = 0, so ẏ = k*u̇
/// and ÿ = k*ü + k(t)u̇(0) (k the impulse response of K1, k(0) = 0), |k(t)| ≤ ‖k'‖₁ = ‖sK1‖₁:
/// sup|q̇_f| ≤ ‖K1‖₁ sup|q̇_d|, sup|q̈_f| ≤ ‖K1‖₁ sup|q̈_d| + ‖sK1‖₁|q̇_d(0)|.
pub fn prefilter_bounds(wf: &[f64], zf: &[f64], traj: &Trajectory) -> Option<PrefilterBounds> {
    let (_, vd, ad) = traj.sup_norms();
    let mut entries = Vec::new();
    let (mut vf, mut qf, mut norms) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..wf.len() {
        let (w, z) = (wf[i], zf[i]);
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * z * w]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, w * w]);
        let mut l1 = [0.0; 2];
        for (k, (name, c)) in [("K1", [1.0, 0.0]), ("sK1", [0.0, 1.0])].iter().enumerate() {
            let sys = StateSpace::new(
                a.clone(),
                b.clone(),
                DMatrix::from_row_slice(1, 2, c),
                DMatrix::zeros(1, 1),
            )
            .ok()?;
            let r = linf_gain(&sys).ok()?;
            l1[k] = r.upper;
            entries.push(
                linf_entry(
                    format!(
                        "L1 norm of the prefilter's impulse response (joint {}), {name}",
                        i + 1
                    ),
                    &sys,
                    &r,
                )
                .decided_by("wf"),
            );
        }
        let qd0 = traj.joint(i, 0.0)[1].abs();
        let up = 1.0 + 1e-12;
        vf.push(l1[0] * vd[i] * up);
        qf.push((l1[0] * ad[i] + l1[1] * qd0) * up);
        norms.push(l1);
    }
    Some((vf, qf, norms, entries))
}

/// (V_f,i, Q_f,i, [‖K1‖₁, ‖sK1‖₁] per joint, report entries) of [`prefilter_bounds`].
pub type PrefilterBounds = (Vec<f64>, Vec<f64>, Vec<[f64; 2]>, Vec<LmiEntry>);

fn norm2(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The numbers of the theorem for one gain set.
#[derive(Clone, Debug)]
pub struct Numbers {
    /// β̂, β (upper ends).
    pub beta: [f64; 2],
    /// d0, d1, d2 with the prefilter's V_f, Q_f.
    pub d: [f64; 3],
    /// Per-joint V_f,i, Q_f,i.
    pub vf: Vec<f64>,
    /// Per-joint Q_f,i.
    pub qf: Vec<f64>,
    /// The PID loop gains.
    pub g: PidGains,
    /// (a, b, c) of h ≤ c + bh + ah².
    pub abc: (f64, f64, f64),
    /// h* if it exists.
    pub h: Option<f64>,
}

/// The numbers for these gains (recomputes the bounds): for the check and for tests.
pub fn numbers(
    ctx: &Context<'_>,
    gains: &Gains,
) -> Result<
    (
        Numbers,
        Vec<LmiEntry>,
        armgen_certify::bounds::ModelErrorBounds,
    ),
    String,
> {
    let n = ctx.n();
    let sc = TwoDof.scenario(ctx.arm);
    let eps = gains.scalar("theta_error");
    let (mb, t) = error_terms(ctx, &sc, eps)?;
    let (vf, qf, _, mut entries) =
        prefilter_bounds(&gains.diagonal("wf"), &gains.diagonal("zf"), &sc.trajectory)
            .ok_or("the prefilter's L1 norms could not be certified")?;
    let (g, pid_entries) = pid_loop_gains(
        &gains.diagonal("kp"),
        &gains.diagonal("kv"),
        &gains.diagonal("ki"),
    )
    .ok_or("the L∞ gains of the PID loop could not be certified")?;
    entries.extend(pid_entries);
    let (vm, qm) = (norm2(&vf), norm2(&qf));
    let up = 1.0 + 1e-12;
    let df = if mb.df_max.certified[1] == 0.0 {
        0.0
    } else {
        mb.df_max.certified[1] * t.minv
    };
    let d = [
        (t.beta * qm + (t.nu_g + t.nu_c * vm * vm) / (1.0 - t.bh) + df) * up,
        (2.0 * t.nu_c * vm / (1.0 - t.bh)) * up,
        (t.nu_c / (1.0 - t.bh)) * up,
    ];
    let rn = (n as f64).sqrt();
    let b = (rn * t.beta * g.v[1] + d[1] * rn * g.ed[1]) * up;
    let a = d[2] * n as f64 * g.ed[1] * g.ed[1] * up;
    let c = d[0];
    Ok((
        Numbers {
            beta: [t.bh, t.beta],
            d,
            vf,
            qf,
            g,
            abc: (a, b, c),
            h: if t.bh < 1.0 {
                fixed_point(a, b, c)
            } else {
                None
            },
        },
        entries,
        mb,
    ))
}

/// The bound sup_t ‖e_f(t)‖∞ ≤ γ_e h* and h* (for tests).
pub fn error_bound(ctx: &Context<'_>, gains: &Gains) -> Option<(f64, f64)> {
    let (nb, _, _) = numbers(ctx, gains).ok()?;
    nb.h.map(|h| (nb.g.e[1] * h * (1.0 + 1e-12), h))
}

impl Theory for TwoDof {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("two-dof").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Two-degree-of-freedom robust design: prefilter K1 for tracking, PID K2 for robustness, bounded filtered error"
                .into(),
            statement: "K1(s) = ω_f²/(s² + 2ζ_fω_f s + ω_f²) (stable iff ω_f, ζ_f > 0; K1(0) = 1) maps q_d to q_f; \
                        e_f = q_f − q, v = K_p e_f + K_v ė_f + K_i∫e_f, τ = M̂(q)(q̈_f + v) + N̂(q, q̇) (model θ̂), the \
                        plant at any θ ∈ Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|}. Then z = [∫e_f; e_f; ė_f] obeys ż = Az + Bη, \
                        η = M⁻¹(ΔM(q̈_f + v) + ΔN); A is Hurwitz iff k_v,i k_p,i > k_i,i (Routh). With the \
                        certified β, ν_G, ν_C of the approximate computed-torque theorem and V_f, Q_f ≥ sup‖q̇_f‖, \
                        sup‖q̈_f‖ (from ‖K1‖₁, ‖sK1‖₁ and the trajectory): ‖η‖∞ ≤ √nβ‖v‖∞ + d0 + d1√n‖ė_f‖∞ + \
                        d2 n‖ė_f‖∞², d0 = βQ_f + (ν_G + ν_C V_f²)/(1 − β̂) + ΔF/μ1, d1 = 2ν_C V_f/(1 − β̂), \
                        d2 = ν_C/(1 − β̂). With z(0) = 0 and the certified L∞ gains γ_v, γ_ė, γ_e of the PID loop, \
                        h = sup_{t≤T}‖η‖∞ obeys h ≤ c + bh + ah², b = √nβγ_v + √n d1γ_ė, a = d2 nγ_ė², c = d0; \
                        if b < 1 (it contains the small gain √nβγ_v < 1: robustness margin β < 1/(√nγ_v)) and \
                        (1 − b)² > 4ac, sup_t‖e_f(t)‖∞ ≤ γ_e h*, h* the smaller root, provided q̇ stays in the \
                        speed box (checked). [Derived by armgen after Sugie et al. (1988); the book's statement \
                        was not recovered.]"
                .into(),
            source: "Sugie, Yoshikawa, Osuka et al. (1988), two-degree-of-freedom robust tracking; Lewis, Dawson, \
                     Abdallah (2004) Theorem 5.2-5 (statement NOT FOUND); small-gain theorem (Desoer & Vidyasagar 1975)"
                .into(),
            derivation_link: "../../../docs/controllers/two-dof.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "The prefilter starts from the measured state (q_f(0) = q(0), q̇_f(0) = q̇(0)), so z(0) = 0; the \
             scenario's arm starts at rest at q_d(0) (the V_f, Q_f bounds use that start). No disturbance."
                .into(),
            "The bounds hold on the region: q̇ must stay in the speed box (checked).".into(),
        ]
    }

    fn default_gains(&self, _arm: &Arm) -> GainInput {
        controllers::gains::input(&[
            ("kp", GainValue::Scalar(400.0)),
            ("kv", GainValue::Scalar(60.0)),
            ("ki", GainValue::Scalar(2000.0)),
            ("wf", GainValue::Scalar(10.0)),
            ("zf", GainValue::Scalar(1.0)),
            ("theta_error", GainValue::Scalar(EPS)),
        ])
    }

    fn scenario(&self, arm: &Arm) -> Scenario {
        let traj = Trajectory::book(arm);
        let n = arm.dof();
        let theta_hat = arm.theta_nominal();
        let theta_plant: Vec<f64> = theta_box(arm, &theta_hat, EPS)
            .iter()
            .map(|iv| iv.hi())
            .collect();
        Scenario {
            duration: 10.0,
            dt: arm.period(),
            sampling: arm.sampling,
            q0: (0..n).map(|i| traj.joint(i, 0.0)[0]).collect(),
            qd0: vec![0.0; n],
            theta_plant,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ the \
                 controller uses (a corner of Θ for ε_θ = 0.05). No disturbance. Desired trajectory {}; the arm \
                 starts at rest at q_d(0) and the prefilter starts from the measured state (e_f(0) = ė_f(0) = 0, \
                 as the theorem assumes). Command held over each control period.",
                arm.name,
                num(100.0 * EPS),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("routh", "Routh:"),
            needs("mu1", "μ1 > 0"),
            needs("beta_hat", "β̂ = sup"),
            needs("small_gain", "√n β γ_v < 1"),
            needs("loop_gain", "b = √nβγ_v"),
            needs("quadratic", "(1 − b)² > 4ac"),
            needs("speed_room", "γ_ė h* ≤ room"),
        ];
        if common::has_bounded_joint(arm) {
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
        out.conditions.extend(common::containment_not_shown(
            ctx.arm,
            SOURCE,
            "no bound on q − q_d is derived for the prefiltered loop (only on e_f = q_f − q and ė_f)",
        ));
        if out.conditions.iter().any(|c| c.verdict != Verdict::Pass) {
            return out;
        }
        let (kp, kv, ki) = (
            gains.diagonal("kp"),
            gains.diagonal("kv"),
            gains.diagonal("ki"),
        );
        let (wf, zf) = (gains.diagonal("wf"), gains.diagonal("zf"));
        // K1: stable iff both coefficients of s² + 2ζω s + ω² are positive; K1(0) = ω²/ω². ω_f² > 0
        // holds for any ω_f ≠ 0, so the damping ζ_f decides the first.
        out.conditions.push(
            common::exact(
                "K1 stable: min 2ζ_f ω_f > 0 and ω_f² > 0 (second-order Routh)",
                SOURCE,
                (0..n)
                    .map(|i| (2.0 * zf[i] * wf[i]).min(wf[i] * wf[i]))
                    .fold(f64::INFINITY, f64::min),
                Relation::Gt,
                0.0,
            )
            .decided_by("zf")
            // Implied by the signs of ω_f and ζ_f, which are refused before the theory runs.
            .input(),
        );
        // K1(0) = ω_f²/ω_f² = 1 holds for every ω_f ≠ 0 by construction: no row.
        out.conditions.push(common::exact(
            // k_i is the gain that the PID design adds to a stable PD loop: the one to lower.
            "Routh: min (k_v k_p − k_i) > 0 (s³ + k_v s² + k_p s + k_i Hurwitz, the PID loop is stable)",
            SOURCE,
            routh_margin(&kp, &kv, &ki),
            Relation::Gt,
            0.0,
        ).decided_by("ki"));
        if out.conditions.iter().any(|c| c.verdict != Verdict::Pass) {
            return out;
        }
        let (nb, entries, mb) = match numbers(ctx, gains) {
            Ok(x) => x,
            Err(e) => {
                out.conditions.push(model_error::unavailable(
                    "β̂ < 1",
                    SOURCE,
                    "theta_error",
                    "the bounds",
                    &e,
                ));
                return out;
            }
        };
        out.lmis.extend(entries);
        model_error::report(&mut out, &mb, SOURCE, "β finite");
        if nb.beta[0] >= 1.0 {
            return out;
        }
        let g = nb.g;
        let rn = (n as f64).sqrt();
        let beta = nb.beta[1];
        let margin = 1.0 / (rn * g.v[1]);
        out.conditions.push(
            common::enclosed(
                // γ_v and the terms below depend on k_p, k_v, k_i together; as for craig-small-gain the
                // damping k_v is named.
                "√n β γ_v < 1 (small gain: β below the robustness margin 1/(√n γ_v))",
                SOURCE,
                [rn * beta * g.v[0], rn * beta * g.v[1]],
                Relation::Lt,
                [1.0, 1.0],
            )
            .decided_by("kv"),
        );
        let (a, b, c) = nb.abc;
        out.conditions.push(
            common::exact(
                "b = √nβγ_v + √n d1 γ_ė < 1 (the loop gain including the speed-dependent error)",
                SOURCE,
                b,
                Relation::Lt,
                1.0,
            )
            .decided_by("kv"),
        );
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
        let vf_text = nb.vf.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ");
        let qf_text = nb.qf.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ");
        match nb.h {
            Some(h) => {
                let ed_sup = g.ed[1] * h;
                // |q̇_i| ≤ V_f,i + ‖ė_f‖∞ must stay in the speed box.
                let speed_room = ctx
                    .arm
                    .region
                    .qd
                    .iter()
                    .zip(&nb.vf)
                    .map(|(m, v)| m.abs() - v)
                    .fold(f64::INFINITY, f64::min);
                out.conditions.push(
                    common::exact(
                        "γ_ė h* ≤ room of q̇_f in the speed box (the bounds stay valid)",
                        SOURCE,
                        ed_sup,
                        Relation::Le,
                        speed_room,
                    )
                    .decided_by("kv"),
                );
                out.certificates = format!(
                    "Prefilter K1 (ω_f = {}, ζ_f = {}): sup|q̇_f,i| ≤ V_f = [{}], sup|q̈_f,i| ≤ Q_f = [{}] (certified \
                     L1 norms of K1 and sK1, the arm starting at rest at q_d(0)).\n\n\
                     Model error over Θ (ε_θ = {}): β̂ ≤ {}, β ≤ {}; ‖η‖ ≤ β‖v‖ + {} + {}‖ė_f‖ + {}‖ė_f‖². \
                     Certified L∞ gains of the PID loop: γ_v ∈ [{}, {}], γ_ė ∈ [{}, {}], γ_e ∈ [{}, {}].\n\n\
                     **Robustness margin: the small-gain part tolerates β < 1/(√n γ_v) = {}**; the certified \
                     β is {} (ratio {}).\n\n\
                     h ≤ c + bh + ah² with c = {}, b = {}, a = {}: h* = {} rad/s² (sup ‖η‖∞).\n\n\
                     **Bound: sup_t ‖e_f(t)‖∞ ≤ γ_e h* = {} rad** (e_f = q_f − q, from z(0) = 0); \
                     sup ‖ė_f‖∞ ≤ {} rad/s. The tracking error q_d − q adds the prefilter's own error q_d − q_f, \
                     which K1 alone fixes (it does not depend on the model error).\n",
                    gains.diagonal("wf").iter().map(|x| num(*x)).collect::<Vec<_>>().join(", "),
                    gains.diagonal("zf").iter().map(|x| num(*x)).collect::<Vec<_>>().join(", "),
                    vf_text,
                    qf_text,
                    num(gains.scalar("theta_error")),
                    num(nb.beta[0]),
                    num(beta),
                    num(nb.d[0]),
                    num(nb.d[1]),
                    num(nb.d[2]),
                    num(g.v[0]),
                    num(g.v[1]),
                    num(g.ed[0]),
                    num(g.ed[1]),
                    num(g.e[0]),
                    num(g.e[1]),
                    num(margin),
                    num(beta),
                    num(beta / margin),
                    num(c),
                    num(b),
                    num(a),
                    num(h),
                    num(g.e[1] * h * (1.0 + 1e-12)),
                    num(ed_sup),
                );
            }
            None => {
                out.certificates = format!(
                    "No bound: b = {} and (1 − b)² − 4ac = {} (need b < 1 and > 0). Robustness margin \
                     1/(√n γ_v) = {} against the certified β = {}.\n",
                    num(b),
                    num((1.0 - b) * (1.0 - b) - 4.0 * a * c),
                    num(margin),
                    num(beta)
                );
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routh_condition_matches_the_characteristic_roots() {
        // s³ + 6s² + 11s + 6 = (s + 1)(s + 2)(s + 3): Hurwitz, 6·11 − 6 > 0.
        assert!(routh_margin(&[11.0], &[6.0], &[6.0]) > 0.0);
        assert!(pid_loop_gains(&[11.0], &[6.0], &[6.0]).is_some());
        // k_i = k_v k_p: a pair of imaginary roots ±j√k_p; beyond it unstable, no gain.
        assert_eq!(routh_margin(&[4.0], &[2.0], &[8.0]), 0.0);
        assert!(pid_loop_gains(&[4.0], &[2.0], &[9.0]).is_none());
    }

    #[test]
    fn pid_gains_of_a_real_pole_loop_are_the_closed_forms() {
        // (s + 1)(s + 2)(s + 3): η → e_f is s/((s+1)(s+2)(s+3)), impulse response
        // −½e^{−t} + 2e^{−2t} − (3/2)e^{−3t}; η → ė_f has DC gain 0 and η → v has DC gain 1.
        let (g, _) = pid_loop_gains(&[11.0], &[6.0], &[6.0]).unwrap();
        // L1 norm of h_e by fine quadrature.
        let h = |t: f64| -0.5 * (-t).exp() + 2.0 * (-2.0 * t).exp() - 1.5 * (-3.0 * t).exp();
        let dt = 1e-4;
        let l1: f64 = (0..400_000)
            .map(|k| h((k as f64 + 0.5) * dt).abs() * dt)
            .sum();
        assert!(
            g.e[0] <= l1 * (1.0 + 1e-5) && g.e[1] >= l1 * (1.0 - 1e-5),
            "{:?} vs {l1}",
            g.e
        );
        assert!(g.v[1] >= 1.0, "the DC gain of η → v is 1: {:?}", g.v);
    }

    #[test]
    fn critically_damped_prefilter_norms() {
        // ζ = 1: k(t) = ω²t e^{−ωt} ≥ 0, ‖K1‖₁ = K1(0) = 1; ‖sK1‖₁ = 2 max k = 2ω/e.
        let traj = Trajectory::SetPoint { q: vec![0.3] };
        let (_, _, norms, _) = prefilter_bounds(&[10.0], &[1.0], &traj).unwrap();
        assert!((norms[0][0] - 1.0).abs() < 1e-6, "{norms:?}");
        let s = 2.0 * 10.0 / std::f64::consts::E;
        assert!((norms[0][1] - s).abs() < 1e-5 * s, "{norms:?}");
    }
}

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
//! statement and its error bound (2) were not recovered (reference §2.3, NOT FOUND). The theorem
//! here is derived by armgen after Spong & Vidyasagar (1987) and the small-gain theorem in
//! ∞-norms, exactly as [`super::craig_small_gain`] with K x replaced by v: with the certified
//! terms of [`super::approximate_ct::error_terms`], h = sup‖η‖∞ obeys
//! h ≤ d0 + (√nβγ_v + √n d1γ_ė)h + n d2γ_ė²h², whose smaller root h* bounds h; then
//! sup‖e‖∞ ≤ γ_e h*. See `docs/controllers/spong-vidyasagar.md`.

use super::approximate_ct::{error_terms, theta_box};
use super::common::{self, num};
use super::craig_small_gain::fixed_point;
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::lmi::linf::linf_gain;
use crate::lmi::statespace::StateSpace;
use crate::render::{LmiEntry, LmiKind, Relation, Theorem};
use crate::scenario::Scenario;
use crate::trajectory::Trajectory;
use crate::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::model::Arm;
use nalgebra::DMatrix;

/// The Spong-Vidyasagar theory.
pub struct SpongVidyasagar;

const SOURCE: &str =
    "derived by armgen after Spong & Vidyasagar (1987) and the small-gain theorem; \
                      Lewis et al. (2004) Theorem 5.2-3 (NOT FOUND)";

/// The compensator C(s) = (y1 s + y0)/(s + x0) of one joint, from the Bezout identity of the
/// coprime factorization of 1/s² with the double pole −a and the compensator pole parameter c
/// (both 1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compensator {
    /// Double closed-loop pole −a, 1/s.
    pub a: f64,
    /// Third closed-loop pole −c, 1/s.
    pub c: f64,
    /// Pole of C: x0 = c + 2a, 1/s.
    pub x0: f64,
    /// y1 = a² + 2ac, 1/s².
    pub y1: f64,
    /// y0 = a²c, 1/s³.
    pub y0: f64,
}

impl Compensator {
    /// The Q = 0 compensator for (a, c).
    pub fn new(a: f64, c: f64) -> Self {
        Compensator {
            a,
            c,
            x0: c + 2.0 * a,
            y1: a * a + 2.0 * a * c,
            y0: a * a * c,
        }
    }

    /// Coefficients (descending powers) of the closed-loop characteristic polynomial
    /// s²(s + x0) + y1 s + y0, the numerator of X D + Y N over (s + a)²(s + c).
    pub fn characteristic(&self) -> [f64; 4] {
        [1.0, self.x0, self.y1, self.y0]
    }

    /// The closed-loop maps η → (v, ė, e) in a well-scaled cascade realisation: the states
    /// w₁ = η/(s + c), w₂ = w₁/(s + a), w₃ = w₂/(s + a), so w₃ = η/Δ and
    /// e = (s + x0)w₃ = w₂ + (x0 − a)w₃, ė = s e, v = (y1 s + y0)w₃. The physical realisation
    /// (e, ė, z) has entries up to y1x0 and would make the L1 integration take steps of 1/‖A‖;
    /// the transfer functions are the same (unit test against the physical one).
    pub fn loop_system(&self, output: LoopOutput) -> Option<StateSpace> {
        let (a, c) = (self.a, self.c);
        let am = DMatrix::from_row_slice(3, 3, &[-c, 0.0, 0.0, 1.0, -a, 0.0, 0.0, 1.0, -a]);
        let b = DMatrix::from_row_slice(3, 1, &[1.0, 0.0, 0.0]);
        let k = self.x0 - a;
        // ẇ₂ = w₁ − a w₂, ẇ₃ = w₂ − a w₃: v = y1ẇ₃ + y0w₃, e = w₂ + k w₃,
        // ė = ẇ₂ + k ẇ₃ = w₁ + (k − a)w₂ − a k w₃.
        let row = match output {
            LoopOutput::V => [0.0, self.y1, self.y0 - self.y1 * a],
            LoopOutput::Ed => [1.0, k - a, -a * k],
            LoopOutput::E => [0.0, 1.0, k],
        };
        StateSpace::new(
            am,
            b,
            DMatrix::from_row_slice(1, 3, &row),
            DMatrix::zeros(1, 1),
        )
        .ok()
    }

    /// The closed loop of one joint in the controller's own coordinates (e, ė, z), z the
    /// compensator state (ż = −x0 z + e, v = y1 e + (y0 − y1x0)z), input η: for checking
    /// [`Compensator::loop_system`].
    pub fn physical_loop(&self, output: LoopOutput) -> Option<StateSpace> {
        let kz = self.y0 - self.y1 * self.x0;
        let am = DMatrix::from_row_slice(
            3,
            3,
            &[0.0, 1.0, 0.0, -self.y1, 0.0, -kz, 1.0, 0.0, -self.x0],
        );
        let b = DMatrix::from_row_slice(3, 1, &[0.0, 1.0, 0.0]);
        let row = match output {
            LoopOutput::V => [self.y1, 0.0, kz],
            LoopOutput::Ed => [0.0, 1.0, 0.0],
            LoopOutput::E => [1.0, 0.0, 0.0],
        };
        StateSpace::new(
            am,
            b,
            DMatrix::from_row_slice(1, 3, &row),
            DMatrix::zeros(1, 1),
        )
        .ok()
    }
}

/// Which closed-loop signal a map η → · ends in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopOutput {
    /// The compensator output v.
    V,
    /// The error rate ė.
    Ed,
    /// The error e.
    E,
}

impl LoopOutput {
    /// The symbol in reports.
    pub fn symbol(self) -> &'static str {
        match self {
            LoopOutput::V => "v",
            LoopOutput::Ed => "ė",
            LoopOutput::E => "e",
        }
    }
}

/// Certified [lower, upper] L∞ gains η → v, ė, e of the closed loop (max over joints).
#[derive(Clone, Copy, Debug)]
pub struct LoopGains {
    /// η → v.
    pub v: [f64; 2],
    /// η → ė.
    pub ed: [f64; 2],
    /// η → e.
    pub e: [f64; 2],
}

/// The distinct per-joint compensators of the gains (a, c).
pub fn compensators(a: &[f64], c: &[f64]) -> Vec<Compensator> {
    let mut out: Vec<Compensator> = Vec::new();
    for (&ai, &ci) in a.iter().zip(c) {
        let k = Compensator::new(ai, ci);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

/// Certified L∞ gains of the loop η → v, ė, e: the loop is diagonal, so the MIMO gain in vector
/// ∞-norms is the largest joint's L1 norm. One report entry per distinct joint and output.
pub fn loop_gains(a: &[f64], c: &[f64]) -> Option<(LoopGains, Vec<LmiEntry>)> {
    let mut entries = Vec::new();
    let mut g = LoopGains {
        v: [0.0; 2],
        ed: [0.0; 2],
        e: [0.0; 2],
    };
    for k in compensators(a, c) {
        for out in [LoopOutput::V, LoopOutput::Ed, LoopOutput::E] {
            let sys = k.loop_system(out)?;
            let r = linf_gain(&sys).ok()?;
            entries.push(LmiEntry {
                id: None,
                role: crate::render::Role::Figure,
                gain: None,
                name: format!(
                    "L∞ gain of the closed loop, η → {} (a = {}, c = {})",
                    out.symbol(),
                    num(k.a),
                    num(k.c)
                ),
                kind: LmiKind::LinfGain,
                a: Some(crate::lmi::linalg::rows(&sys.a)),
                b: Some(crate::lmi::linalg::rows(&sys.b)),
                c: Some(crate::lmi::linalg::rows(&sys.c)),
                d: None,
                p: None,
                value: Some(r.upper),
                verdict: Verdict::Pass,
                min_eig: None,
                tolerance: None,
                note: Some(format!(
                    "certified [{}, {}]; cascade realisation w₁ = η/(s + c), w₂ = w₁/(s + a), \
                     w₃ = w₂/(s + a); {}",
                    num(r.lower),
                    num(r.upper),
                    r.method
                )),
            });
            let slot = match out {
                LoopOutput::V => &mut g.v,
                LoopOutput::Ed => &mut g.ed,
                LoopOutput::E => &mut g.e,
            };
            slot[0] = slot[0].max(r.lower);
            slot[1] = slot[1].max(r.upper);
        }
    }
    Some((g, entries))
}

/// The small-gain numbers: h ≤ c0 + b h + q h² in ∞-norms (upper ends of the gains).
#[derive(Clone, Copy, Debug)]
pub struct SmallGain {
    /// √nβγ_v: the small-gain product of the inertia error alone.
    pub sg: [f64; 2],
    /// b = √nβγ_v + √n d1γ_ė.
    pub b: f64,
    /// q = n d2 γ_ė².
    pub q: f64,
    /// c0 = d0.
    pub c0: f64,
    /// The smaller root h* (sup ‖η‖∞), if b < 1 and (1 − b)² > 4 q c0.
    pub h: Option<f64>,
}

/// The small-gain inequality of the theorem for n joints, β and d, and the loop gains.
pub fn small_gain(n: usize, beta: f64, d: [f64; 3], g: &LoopGains) -> SmallGain {
    let rn = (n as f64).sqrt();
    let up = 1.0 + 1e-12;
    let b = (rn * beta * g.v[1] + d[1] * rn * g.ed[1]) * up;
    let q = d[2] * n as f64 * g.ed[1] * g.ed[1] * up;
    SmallGain {
        sg: [rn * beta * g.v[0], rn * beta * g.v[1]],
        b,
        q,
        c0: d[0],
        h: fixed_point(q, b, d[0]),
    }
}

/// Whether (a, c) meets every condition: the fixed point exists and γ_ė h* ≤ `speed_room`.
fn admissible(a: f64, c: f64, n: usize, beta: f64, d: [f64; 3], speed_room: f64) -> bool {
    loop_gains(&[a], &[c]).is_some_and(|(g, _)| {
        small_gain(n, beta, d, &g)
            .h
            .is_some_and(|h| g.ed[1] * h <= speed_room)
    })
}

/// The smallest a (to 0.5 %, searched over c/20 … 50c) for this c at which the theorem's
/// conditions hold (b < 1, (1 − b)² > 4q c0 and the speed box), by bisection on the certified
/// gains; the returned value is itself checked admissible. The "pole speed a > …" requirement of
/// the book's examples' kind (theirs not recovered).
pub fn smallest_a(c: f64, n: usize, beta: f64, d: [f64; 3], speed_room: f64) -> Option<f64> {
    let ok = |a: f64| admissible(a, c, n, beta, d, speed_room);
    let (mut lo, mut hi) = (c / 20.0, 50.0 * c);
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

/// The speed room: min over joints of q̇_max,i − sup|q̇_d,i|.
pub fn speed_room(arm: &Arm, traj: &Trajectory) -> f64 {
    let (_, vd, _) = traj.sup_norms();
    arm.region
        .qd
        .iter()
        .zip(&vd)
        .map(|(m, v)| m.abs() - v)
        .fold(f64::INFINITY, f64::min)
}

/// Whether the joint box spans a full turn on every joint (then no position check is needed).
pub fn full_turn(arm: &Arm) -> bool {
    arm.region
        .q
        .iter()
        .all(|[lo, hi]| hi - lo >= 2.0 * std::f64::consts::PI)
}

/// The scenario shared with becker-grimm: the plant 5 % heavier than the model, zero initial
/// error (q(0) = q_d(0), q̇(0) = q̇_d(0), compensator at rest).
pub fn scenario_for(arm: &Arm, what: &str) -> Scenario {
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
        dt: 1e-3,
        q0: (0..n).map(|i| traj.joint(i, 0.0)[0]).collect(),
        qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
        theta_plant,
        theta_hat,
        disturbance: vec![0.0; n],
        disturbance_freq: 0.0,
        record_every: 10,
        description: format!(
            "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ the \
             controller uses (a corner of Θ for ε_θ = 0.05). No disturbance. Desired trajectory {}; \
             zero initial error (q(0) = q_d(0), q̇(0) = q̇_d(0)) and the compensator at rest, {}. \
             RK4, step 1 ms, command held over each step; the compensator state is advanced by \
             the exact zero-order-hold rule.",
            arm.name,
            num(100.0 * eps),
            traj.describe(),
            what
        ),
        trajectory: traj,
    }
}

/// Pushes the bound entries and the μ1, β̂ conditions shared with becker-grimm.
pub fn model_conditions(
    out: &mut Checks,
    mb: &crate::bounds::ModelErrorBounds,
    source: &str,
) -> bool {
    for (k, b, d) in [
        (
            "beta_hat",
            &mb.beta_hat,
            "sup ‖M̂⁻¹ΔM‖₂ over the region and Θ, 1",
        ),
        ("beta", &mb.beta, "sup ‖M⁻¹ΔM‖₂ ≤ β̂/(1 − β̂), 1"),
        (
            "mu1_theta",
            &mb.mu1,
            "inf λ_min(M) over the region and Θ, kg·m²",
        ),
        (
            "nu_g",
            &mb.nu_g,
            "sup ‖M̂⁻¹ΔG‖₂ over the region and Θ, rad/s²",
        ),
        ("nu_c", &mb.nu_c, "ν_C with ‖M̂⁻¹ΔC(q,q̇)q̇‖ ≤ ν_C‖q̇‖², 1/rad"),
        (
            "df_max",
            &mb.df_max,
            "sup ‖ΔF‖₂ over the speed box and Θ, N·m",
        ),
    ] {
        out.bounds.insert(k.into(), common::bound_entry(b, d));
    }
    common::inertia_error_conditions(&mut out.conditions, mb, source, "β finite");
    mb.beta_hat.certified[1] < 1.0
}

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
                     (statement NOT FOUND, reference §2.3)"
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
        if !full_turn(arm) {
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
                let mut c = common::exact("β̂ < 1", SOURCE, f64::NAN, Relation::Lt, 1.0)
                    .decided_by("theta_error");
                c.note = Some(format!("the model-error bounds could not be computed: {e}"));
                out.conditions.push(c);
                return out;
            }
        };
        if !model_conditions(&mut out, &mb, SOURCE) {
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
                if !full_turn(ctx.arm) {
                    out.conditions.push(
                        common::exact(
                            "√n γ_e h* ≤ room of q_d in the joint box",
                            SOURCE,
                            (n as f64).sqrt() * e_sup,
                            Relation::Le,
                            super::spong_saturation::trajectory_room(ctx.arm, &sc.trajectory),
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

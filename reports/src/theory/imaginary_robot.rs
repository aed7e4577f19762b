//! The imaginary robot (Gu & Loh 1988; Lewis et al. §5.4, Theorem 5.4-1) and the decoupled-design
//! analysis of §5.4.
//!
//! **Decoupled designs.** An arm is *decoupled* (Asada & Youcef-Toumi) when M is diagonal and
//! constant and C = 0: then it is n independent SISO plants. [`structure`] classifies every entry
//! of M(q), C(q, q̇) and G(q) of the symbolic model (the expressions the generated code evaluates)
//! as identically zero, constant (no q, q̇ in it: exact, from the expression graph) or varying
//! (proven by two sample points with different values), and says whether the arm is decoupled.
//!
//! **Imaginary robot.** M(q) = M̄ + M̃(q) with M̄ constant, diagonal, positive (the imaginary robot);
//! the controller of the imaginary robot, τ = M̄(q̈_d + K_v ė + K_p e) + N̂(q, q̇) (N̂ at the model
//! θ̂), applied to the real arm gives ë + K_v ė + K_p e = η with
//! η = M⁻¹((M − M̄)a + ΔN), a = q̈_d + Kx, the structure of Craig's design (Theorem 5.2-2) with ΔM
//! replaced by D = M − M̄. The book's conditions (1)-(3) were not recovered (reference §2.8, NOT
//! FOUND); the condition here is derived by armgen as in [`super::craig_small_gain`]: with
//! α = sup ‖M⁻¹(M − M̄)‖₂ over the region and Θ, and the certified ΔN terms of
//! [`super::approximate_ct::error_terms`], ‖η‖∞ ≤ √n α‖Kx‖∞ + d0 + d1√n‖ė‖∞ + d2 n‖ė‖∞²,
//! d0 = αQ_M + (ν_G + ν_C V_M²)/(1 − β̂) + ΔF/μ1, and the small-gain fixed point h* of
//! h ≤ c + bh + ah² bounds sup‖e‖∞ ≤ γ_e h*.
//!
//! α is certified through α̂ = sup ‖M̄⁻¹(M − M̄)‖₂ by [`model_inverse_gain`] (M̄ is a constant, so
//! the matrix inequality [[sM̄², D], [Dᵀ, sI]] ⪰ 0 is affine in θ) and α ≤ α̂/(1 − α̂)
//! (M⁻¹D = (I + X)⁻¹X, X = M̄⁻¹D). See `docs/controllers/imaginary-robot.md`.

use super::approximate_ct::{error_terms, theta_box, Terms};
use super::common::{self, num};
use super::craig_small_gain::{fixed_point, loop_gains, LoopGains};
use super::{Checks, Context, Theory};
use crate::bounds::model_error::model_inverse_gain;
use crate::bounds::{region_box, Bound, ModelErrorBounds, Options, ThetaRange, VarBox};
use crate::render::{LmiEntry, Relation, Theorem};
use crate::scenario::Scenario;
use crate::trajectory::Trajectory;
use crate::verdict::Verdict;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, GainValue, Gains};
use armgen_gen::dynamics::Dynamics;
use armgen_gen::model::Arm;
use armgen_gen::sym::eval::Env;
use armgen_gen::sym::{Ex, Graph, Node, Var};
use nalgebra::DMatrix;
use std::collections::BTreeSet;

/// The imaginary-robot theory.
pub struct ImaginaryRobot;

const SOURCE: &str =
    "derived by armgen after Gu & Loh (1988) and Theorem 5.2-2 (small gain in ∞-norms); \
                      Lewis et al. (2004) Theorem 5.4-1 (NOT FOUND)";

/// The relative model error the example gains and the scenario assume.
const EPS: f64 = 0.05;

/// How one entry of M, C or G depends on the state (q, q̇).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Dependence {
    /// Identically zero: the expression is the constant 0.
    Zero,
    /// Independent of q and q̇ (no q, q̇, sin qᵢ, cos qᵢ in the expression; it may depend on θ).
    Constant,
    /// Depends on these state variables: the expression contains them and two sample points give
    /// different values (a proof of dependence).
    Varies(Vec<String>),
    /// Contains these state variables but every sample gave the same value: not decided.
    Undecided(Vec<String>),
}

impl Dependence {
    /// The table cell: `0`, `const`, the variables, or `≈ const? (vars)`.
    pub fn cell(&self) -> String {
        match self {
            Dependence::Zero => "0".into(),
            Dependence::Constant => "const".into(),
            Dependence::Varies(v) => v.join(", "),
            Dependence::Undecided(v) => format!("≈ const? ({})", v.join(", ")),
        }
    }
}

/// The decoupled-design analysis of an arm's model.
#[derive(Clone, Debug)]
pub struct Structure {
    /// Degrees of freedom.
    pub n: usize,
    /// M(q), row-major n×n.
    pub mass: Vec<Dependence>,
    /// C(q, q̇), row-major n×n.
    pub coriolis: Vec<Dependence>,
    /// G(q), n.
    pub gravity: Vec<Dependence>,
}

impl Structure {
    /// `Some(true)` if M is diagonal and constant and C ≡ 0 (decoupled, proven), `Some(false)` if
    /// an entry proves otherwise, `None` if undecided entries leave it open.
    pub fn decoupled(&self) -> Option<bool> {
        let n = self.n;
        let mut open = false;
        for i in 0..n {
            for j in 0..n {
                let d = &self.mass[i * n + j];
                let ok = if i == j {
                    matches!(d, Dependence::Zero | Dependence::Constant)
                } else {
                    *d == Dependence::Zero
                };
                match d {
                    Dependence::Undecided(_) => open = true,
                    _ if !ok => return Some(false),
                    _ => {}
                }
            }
        }
        for d in &self.coriolis {
            match d {
                Dependence::Zero => {}
                Dependence::Undecided(_) => open = true,
                _ => return Some(false),
            }
        }
        (!open).then_some(true)
    }

    /// The analysis as Markdown: the three dependence tables and the conclusion.
    pub fn markdown(&self) -> String {
        let n = self.n;
        let header = |out: &mut String| {
            out.push_str("| |");
            for j in 0..n {
                out.push_str(&format!(" {} |", j + 1));
            }
            out.push_str("\n|---|");
            for _ in 0..n {
                out.push_str("---|");
            }
            out.push('\n');
        };
        let mut s = String::from(
            "### Decoupled-design analysis (§5.4)\n\nEach entry of the symbolic model: `0` identically zero, \
             `const` independent of q and q̇ (exact, from the expression), otherwise the state variables \
             it depends on (proven by two sample points with different values).\n\n",
        );
        for (name, es) in [("M(q)", &self.mass), ("C(q, q̇)", &self.coriolis)] {
            s.push_str(&format!("{name}:\n\n"));
            header(&mut s);
            for i in 0..n {
                s.push_str(&format!("| {} |", i + 1));
                for j in 0..n {
                    s.push_str(&format!(" {} |", es[i * n + j].cell()));
                }
                s.push('\n');
            }
            s.push('\n');
        }
        s.push_str("G(q):\n\n| | G |\n|---|---|\n");
        for (i, d) in self.gravity.iter().enumerate() {
            s.push_str(&format!("| {} | {} |\n", i + 1, d.cell()));
        }
        s.push('\n');
        s.push_str(match self.decoupled() {
            Some(true) => "**The arm is decoupled** (M diagonal and constant, C ≡ 0): the imaginary robot with M̄ = M \
                           is the arm itself and only the parameter error remains.\n",
            Some(false) => "**The arm is not decoupled**: M is not diagonal and constant, or C ≢ 0. The imaginary \
                            robot's controller leaves M̃(q) = M(q) − M̄ to the feedback.\n",
            None => "Decoupling is **not decided**: some entries contain q or q̇ but did not vary on the samples.\n",
        });
        s
    }
}

/// The display name of a state variable.
fn var_name(v: Var) -> Option<String> {
    match v {
        Var::Q(i) => Some(format!("q{}", i + 1)),
        Var::Qd(i) => Some(format!("q̇{}", i + 1)),
        Var::Qdd(i) => Some(format!("q̈{}", i + 1)),
        Var::V(i) => Some(format!("v{}", i + 1)),
        Var::A(i) => Some(format!("a{}", i + 1)),
        Var::Theta(_) => None,
    }
}

/// The state variables (not θ) the expression `e` contains, in order.
pub fn state_vars(g: &Graph, e: Ex) -> Vec<String> {
    let mut seen = BTreeSet::new();
    let mut vars = BTreeSet::new();
    let mut stack = vec![e];
    while let Some(x) = stack.pop() {
        if !seen.insert(x) {
            continue;
        }
        match g.node(x) {
            Node::Const(_) => {}
            Node::Var(v) => vars.extend(var_name(v).map(|s| (v, s))),
            Node::Sin(i) | Node::Cos(i) => {
                vars.insert((Var::Q(i), format!("q{}", i + 1)));
            }
            Node::Add(a, b) | Node::Mul(a, b) => stack.extend([a, b]),
            Node::Neg(a) | Node::Sign(a) => stack.push(a),
        }
    }
    // Ordered by variable kind then joint, each once.
    vars.into_iter().map(|(_, s)| s).collect()
}

/// A deterministic xorshift stream in [0, 1) (reports must be byte-identical across runs).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed | 1;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Sample points (q in the region's box, q̇ in its speed box, θ nominal) for the dependence test.
fn state_samples(d: &Dynamics, arm: &Arm, count: usize) -> Vec<Env> {
    let mut u = uniform(0x5eed_1a9e);
    (0..count)
        .map(|_| {
            let mut env = Env::zeros(d.n, d.p);
            for (i, [lo, hi]) in arm.region.q.iter().enumerate() {
                env.q[i] = lo + u() * (hi - lo);
            }
            for (i, m) in arm.region.qd.iter().enumerate() {
                env.qd[i] = m.abs() * (2.0 * u() - 1.0);
            }
            env.theta = arm.theta_nominal();
            env
        })
        .collect()
}

/// Classifies one expression (see [`Dependence`]).
fn classify(g: &Graph, e: Ex, samples: &[Env]) -> Dependence {
    if g.is_const(e, 0.0) {
        return Dependence::Zero;
    }
    let vars = state_vars(g, e);
    if vars.is_empty() {
        return Dependence::Constant;
    }
    let values: Vec<f64> = samples.iter().map(|env| g.eval(e, env)).collect();
    let scale = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let spread = values
        .iter()
        .fold(0.0f64, |m, v| m.max((v - values[0]).abs()));
    // Different values at two points prove the dependence; the threshold only keeps rounding
    // noise of an identically constant expression from counting.
    if spread > 1e-9 * scale.max(f64::MIN_POSITIVE) && spread > 0.0 {
        Dependence::Varies(vars)
    } else {
        Dependence::Undecided(vars)
    }
}

/// The decoupled-design analysis of the model `d` of `arm`.
pub fn structure(d: &Dynamics, arm: &Arm) -> Structure {
    let samples = state_samples(d, arm, 24);
    let g = &d.graph;
    let all = |es: &[Ex]| es.iter().map(|&e| classify(g, e, &samples)).collect();
    Structure {
        n: d.n,
        mass: all(&d.mass_matrix),
        coriolis: all(&d.coriolis),
        gravity: all(&d.gravity),
    }
}

/// Sample points (q, θ) over the region's q box and Θ (θ snapped to an end of its interval half of
/// the time: M is affine in θ), deterministic.
fn mass_samples(d: &Dynamics, q: &[[f64; 2]], theta: &[[f64; 2]], count: usize) -> Vec<Env> {
    let mut u = uniform(0x1a9e_0b07);
    let corners = if d.n + d.p <= 10 {
        1usize << (d.n + d.p)
    } else {
        0
    };
    (0..corners + count)
        .map(|s| {
            let mut env = Env::zeros(d.n, d.p);
            let mut pick = |k: usize, [lo, hi]: [f64; 2], snap: bool| {
                if s < corners {
                    if s >> k & 1 == 1 {
                        hi
                    } else {
                        lo
                    }
                } else if snap && u() < 0.5 {
                    if u() < 0.5 {
                        lo
                    } else {
                        hi
                    }
                } else {
                    lo + u() * (hi - lo)
                }
            };
            for (i, &r) in q.iter().enumerate() {
                env.q[i] = pick(i, r, false);
            }
            for (j, &r) in theta.iter().enumerate() {
                env.theta[j] = pick(d.n + j, r, true);
            }
            env
        })
        .collect()
}

/// The θ box Θ(ε_θ) around the nominal parameters, as plain intervals.
fn theta_intervals(arm: &Arm, eps: f64) -> Vec<[f64; 2]> {
    theta_box(arm, &arm.theta_nominal(), eps)
        .iter()
        .map(|iv| [iv.lo(), iv.hi()])
        .collect()
}

/// armgen's M̄ for the arm: per joint the harmonic mean 2ab/(a + b) of the sampled range [a, b] of
/// M_ii over the region and Θ(ε_θ), the constant m̄ minimising max |1 − m̄/m| over m ∈ [a, b] (the
/// α of a decoupled arm). A design choice, not part of the guarantee: α is certified for any M̄.
pub fn choose_mbar(d: &Dynamics, arm: &Arm, eps: f64) -> Vec<f64> {
    let samples = mass_samples(d, &arm.region.q, &theta_intervals(arm, eps), 2000);
    let n = d.n;
    let mut lo = vec![f64::INFINITY; n];
    let mut hi = vec![0.0f64; n];
    for env in &samples {
        for i in 0..n {
            let m = d.graph.eval(d.mass_matrix[i * n + i], env);
            lo[i] = lo[i].min(m);
            hi[i] = hi[i].max(m);
        }
    }
    lo.iter()
        .zip(&hi)
        .map(|(&a, &b)| {
            let a = a.max(1e-12);
            // Rounded to 6 significant digits: the gain is printed and re-read by `--gains`.
            let m = 2.0 * a * b / (a + b);
            let p = 10f64.powi(5 - m.log10().floor() as i32);
            (m * p).round() / p
        })
        .collect()
}

/// The certified relative inertia error of the imaginary robot.
#[derive(Clone, Debug)]
pub struct Alpha {
    /// α̂ = sup ‖M̄⁻¹(M − M̄)‖₂ over the q box and Θ (certified by [`model_inverse_gain`]).
    pub alpha_hat: Bound,
    /// [lower, upper] of α = sup ‖M⁻¹(M − M̄)‖₂: lower = its value at the worst sample point
    /// (shrunk by 10⁻⁹ for rounding), upper = α̂/(1 − α̂) (∞ unless α̂ < 1).
    pub alpha: [f64; 2],
}

/// The value ‖M⁻¹(M − M̄)‖₂ at one point (M from the symbolic model).
fn alpha_at(d: &Dynamics, env: &Env, mbar: &[f64]) -> Option<f64> {
    let n = d.n;
    let m = DMatrix::from_row_slice(n, n, &d.graph.eval_all(&d.mass_matrix, env));
    let mut dm = m.clone();
    for i in 0..n {
        dm[(i, i)] -= mbar[i];
    }
    Some((m.try_inverse()? * dm).singular_values().max())
}

/// Certifies α̂ and α for the constant diagonal M̄ over `region` (its q and θ boxes).
pub fn certify_alpha(d: &Dynamics, region: &VarBox, mbar: &[f64]) -> Result<Alpha, String> {
    let n = d.n;
    let mut g = d.graph.clone();
    let zero = g.zero();
    let mut mb = vec![zero; n * n];
    let mut dm = d.mass_matrix.clone();
    for i in 0..n {
        let c = g.constant(mbar[i]);
        mb[i * n + i] = c;
        dm[i * n + i] = g.sub(d.mass_matrix[i * n + i], c);
    }
    let alpha_hat = model_inverse_gain(&mut g, &mb, &dm, n, n, region, &Options::default())
        .map_err(|e| e.to_string())?;
    let q: Vec<[f64; 2]> = region.q.iter().map(|iv| [iv.lo(), iv.hi()]).collect();
    let th: Vec<[f64; 2]> = region.theta.iter().map(|iv| [iv.lo(), iv.hi()]).collect();
    let lower = mass_samples(d, &q, &th, 2000)
        .iter()
        .filter_map(|env| alpha_at(d, env, mbar))
        .fold(0.0f64, f64::max)
        * (1.0 - 1e-9);
    let ah = alpha_hat.certified[1];
    let upper = if ah < 1.0 {
        ah / (1.0 - ah) * (1.0 + 4.0 * f64::EPSILON)
    } else {
        f64::INFINITY
    };
    Ok(Alpha {
        alpha_hat,
        alpha: [lower.min(upper), upper],
    })
}

/// Everything the check computes for one gain set.
#[derive(Clone, Debug)]
pub struct Numbers {
    /// The ΔN model-error bounds (relative to θ̂).
    pub mb: ModelErrorBounds,
    /// Their terms.
    pub terms: Terms,
    /// α̂ and α.
    pub alpha: Alpha,
    /// d0, d1, d2 with α in place of β (upper ends; d0 = ∞ when α is unbounded).
    pub d: [f64; 3],
    /// Certified L∞ gains of the error loop and their report entries.
    pub gains: Option<(LoopGains, Vec<LmiEntry>)>,
}

/// The region for α: the q box and Θ(ε_θ) around θ̂ (q̇ does not enter M).
fn alpha_region(arm: &Arm, theta_hat: &[f64], eps: f64) -> VarBox {
    let mut r = region_box(&arm.region, &arm.params, ThetaRange::Nominal);
    r.theta = theta_box(arm, theta_hat, eps);
    r
}

/// The numbers of the theorem for these gains and the scenario's θ̂.
pub fn numbers(ctx: &Context<'_>, sc: &Scenario, gains: &Gains) -> Result<Numbers, String> {
    let eps = gains.scalar("theta_error");
    let mbar = gains.diagonal("mbar");
    let (mb, terms) = error_terms(ctx, sc, eps)?;
    let alpha = certify_alpha(
        ctx.dynamics,
        &alpha_region(ctx.arm, &sc.theta_hat, eps),
        &mbar,
    )?;
    let t = &terms;
    let up = 1.0 + 1e-12;
    let df = if mb.df_max.certified[1] == 0.0 {
        0.0
    } else {
        mb.df_max.certified[1] * t.minv
    };
    let d = [
        (alpha.alpha[1] * t.qm + (t.nu_g + t.nu_c * t.vm * t.vm) / (1.0 - t.bh) + df) * up,
        (2.0 * t.nu_c * t.vm / (1.0 - t.bh)) * up,
        (t.nu_c / (1.0 - t.bh)) * up,
    ];
    Ok(Numbers {
        mb,
        terms,
        alpha,
        d,
        gains: loop_gains(&gains.diagonal("kp"), &gains.diagonal("kv")),
    })
}

/// h ≤ c + bh + ah² of the small-gain argument: (a, b, c) from the numbers (upper ends).
pub fn loop_coefficients(n: usize, alpha: f64, d: [f64; 3], g: &LoopGains) -> (f64, f64, f64) {
    let rn = (n as f64).sqrt();
    let up = 1.0 + 1e-12;
    let b = (rn * alpha * g.k[1] + d[1] * rn * g.ed[1]) * up;
    let a = d[2] * n as f64 * g.ed[1] * g.ed[1] * up;
    (a, b, d[0])
}

/// The bound sup_t ‖e(t)‖∞ ≤ γ_e h* for these gains (recomputes everything; for tests).
pub fn error_bound(ctx: &Context<'_>, gains: &Gains) -> Option<(f64, f64)> {
    let sc = ImaginaryRobot.scenario(ctx.arm);
    let nb = numbers(ctx, &sc, gains).ok()?;
    let (g, _) = nb.gains?;
    let (a, b, c) = loop_coefficients(ctx.n(), nb.alpha.alpha[1], nb.d, &g);
    fixed_point(a, b, c).map(|h| (g.e[1] * h * (1.0 + 1e-12), h))
}

fn example_gains(mbar: Vec<f64>) -> GainInput {
    controllers::gains::input(&[
        ("kp", GainValue::Scalar(400.0)),
        ("kv", GainValue::Scalar(60.0)),
        ("mbar", GainValue::Vector(mbar)),
        ("theta_error", GainValue::Scalar(EPS)),
    ])
}

impl Theory for ImaginaryRobot {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("imaginary-robot").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Imaginary robot: the constant decoupled inertia M̄, small gain in ∞-norms, bounded tracking error"
                .into(),
            statement: "M(q) = M̄ + M̃(q), M̄ constant, diagonal, positive. With τ = M̄(q̈_d + K_v ė + K_p e) + \
                        N̂(q, q̇) (N̂ at the model θ̂) and the plant at any θ ∈ Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|}, \
                        e = (s²I + K_v s + K_p)⁻¹η with η = M⁻¹((M − M̄)a + ΔN), a = q̈_d + K_p e + K_v ė. \
                        With α = sup‖M⁻¹(M − M̄)‖ ≤ α̂/(1 − α̂), α̂ = sup‖M̄⁻¹(M − M̄)‖ (certified, over the \
                        q box and Θ), and the certified ΔN terms of the approximate computed-torque theorem: \
                        ‖η‖∞ ≤ √nα‖Kx‖∞ + d0 + d1√n‖ė‖∞ + d2 n‖ė‖∞², d0 = αQ_M + (ν_G + ν_C V_M²)/(1 − β̂) \
                        + ΔF/μ1. With x(0) = 0 and the certified L∞ gains γ_K, γ_ė, γ_e of the error loop, \
                        h = sup_{t≤T}‖η‖∞ obeys h ≤ c + bh + ah², b = √nαγ_K + √n d1 γ_ė, a = d2 n γ_ė², \
                        c = d0. If b < 1 (it contains the small-gain condition √nαγ_K < 1) and \
                        (1 − b)² > 4ac, sup_t ‖e(t)‖∞ ≤ γ_e h*, h* the smaller root, provided q̇ stays in the \
                        speed box (checked). [Derived by armgen after Gu & Loh (1988) and Theorem 5.2-2; the \
                        book's conditions (1)-(3) of Theorem 5.4-1 were not recovered.]"
                .into(),
            source: "Gu & Loh (1988), IEEE J. Robotics & Automation; Lewis, Dawson, Abdallah (2004) §5.4, \
                     (5.4.4)-(5.4.6) and Theorem 5.4-1 (statement NOT FOUND, reference §2.8); proof \"an \
                     immediate result of Theorem 5.2-2\" (small gain, Desoer & Vidyasagar 1975)"
                .into(),
            derivation_link: "../../../docs/controllers/imaginary-robot.md".into(),
        }
    }

    fn assumptions(&self) -> Vec<String> {
        vec![
            "The plant's θ is constant and lies in Θ = {|θᵢ − θ̂ᵢ| ≤ ε_θ|θ̂ᵢ|} ∩ [θ_min, θ_max]; ε_θ is a \
             design input (gain `theta_error`), not used at run time."
                .into(),
            "M̄ (gain `mbar`) is constant, diagonal and positive; the example is armgen's choice for the arm \
             (harmonic mean of the range of each M_ii)."
                .into(),
            "Zero initial tracking error (x(0) = 0: the zero-state gains of the I/O argument); no \
             disturbance; q, q̇ measured."
                .into(),
            "The bounds hold on the region: q̇ must stay in the speed box (checked).".into(),
        ]
    }

    fn default_gains(&self, arm: &Arm) -> GainInput {
        let d = armgen_gen::dynamics::derive(arm);
        example_gains(choose_mbar(&d, arm, EPS))
    }

    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        example_gains(choose_mbar(ctx.dynamics, ctx.arm, EPS))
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
            dt: 1e-3,
            q0: (0..n).map(|i| traj.joint(i, 0.0)[0]).collect(),
            qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
            theta_plant,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: 10,
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ of N̂ \
                 (a corner of Θ for ε_θ = 0.05); the controller's inertia is the constant M̄. No disturbance. \
                 Desired trajectory {}; zero initial error (q(0) = q_d(0), q̇(0) = q̇_d(0)), as the theorem \
                 assumes. RK4, step 1 ms, command held over each step.",
                arm.name,
                num(100.0 * EPS),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let st = structure(ctx.dynamics, ctx.arm);
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            certificates: st.markdown(),
            ..Checks::default()
        };
        if out.conditions.iter().any(|c| c.verdict != Verdict::Pass) {
            return out;
        }
        let sc = self.scenario(ctx.arm);
        let eps = gains.scalar("theta_error");
        let nb = match numbers(ctx, &sc, gains) {
            Ok(x) => x,
            Err(e) => {
                let mut c =
                    common::exact("α̂ < 1", SOURCE, f64::NAN, Relation::Lt, 1.0).decided_by("mbar");
                c.note = Some(format!("the model-error bounds could not be computed: {e}"));
                out.conditions.push(c);
                return out;
            }
        };
        let mb = &nb.mb;
        for (k, b, d) in [
            (
                "alpha_hat",
                &nb.alpha.alpha_hat,
                "sup ‖M̄⁻¹(M − M̄)‖₂ over the q box and Θ (the imaginary robot's inertia error), 1",
            ),
            (
                "beta_hat",
                &mb.beta_hat,
                "sup ‖M̂⁻¹ΔM‖₂ over the region and Θ (normalises the ΔN terms), 1",
            ),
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
        common::inertia_error_conditions(
            &mut out.conditions,
            mb,
            SOURCE,
            "the ΔN terms relative to M are finite",
        );
        let alpha = nb.alpha.alpha;
        out.conditions.push(common::enclosed(
            "α̂ = sup ‖M̄⁻¹(M − M̄)‖ < 1 (α ≤ α̂/(1 − α̂) finite: the imaginary robot is close to the arm)",
            SOURCE,
            nb.alpha.alpha_hat.certified,
            Relation::Lt,
            [1.0, 1.0],
        ).decided_by("mbar"));
        let Some((g, entries)) = nb.gains.clone() else {
            let mut c = common::exact("√n α γ_K < 1", SOURCE, f64::NAN, Relation::Lt, 1.0)
                .decided_by("mbar");
            c.note = Some("the L∞ gains of the error loop could not be certified".into());
            out.conditions.push(c);
            return out;
        };
        out.lmis
            .extend(entries.into_iter().map(|e| e.decided_by("kv")));
        let rn = (n as f64).sqrt();
        let sg_name = "√n α γ_K < 1 (small gain in ∞-norms, the Theorem 5.4-1 (3) kind)";
        let mut sg = if alpha[1].is_finite() {
            common::enclosed(
                sg_name,
                SOURCE,
                [rn * alpha[0] * g.k[0], rn * alpha[1] * g.k[1]],
                Relation::Lt,
                [1.0, 1.0],
            )
        } else {
            // No upper end: only the lower end can decide, and only against the condition.
            let mut c = common::exact(sg_name, SOURCE, rn * alpha[0] * g.k[0], Relation::Lt, 1.0);
            if c.verdict == Verdict::Pass {
                c.verdict = Verdict::Inconclusive;
            }
            c
        };
        if sg.verdict != Verdict::Pass {
            sg.note = Some(format!(
                "α ∈ [{}, {}] (lower end: ‖M⁻¹(M − M̄)‖ at the worst sample point, a value the supremum \
                 exceeds); with it √nαγ_K ≥ {}",
                num(alpha[0]),
                num(alpha[1]),
                num(rn * alpha[0] * g.k[0])
            ));
        }
        // α (through M̄) and γ_K (through K_p, K_v) decide together; the certificate's "small gain
        // needs α < 1/(√n γ_K)" solves for α, which the choice of M̄ sets.
        out.conditions.push(sg.decided_by("mbar"));
        let alpha_text = format!(
            "Imaginary robot M̄ = diag({}); α̂ = sup ‖M̄⁻¹(M − M̄)‖ ∈ [{}, {}] (certified), α = sup ‖M⁻¹(M − M̄)‖ ∈ \
             [{}, {}] (lower end: at the worst of the sample points; upper: α̂/(1 − α̂)). Small gain needs \
             α < 1/(√n γ_K) = {}.",
            gains
                .diagonal("mbar")
                .iter()
                .map(|x| num(*x))
                .collect::<Vec<_>>()
                .join(", "),
            num(nb.alpha.alpha_hat.certified[0]),
            num(nb.alpha.alpha_hat.certified[1]),
            num(alpha[0]),
            num(alpha[1]),
            num(1.0 / (rn * g.k[1]))
        );
        if !alpha[1].is_finite() {
            out.certificates = format!(
                "{}\n\n{alpha_text}\n\nNo bound: α is not bounded below 1 by this route (α̂ ≥ 1).\n",
                out.certificates
            );
            return out;
        }
        // The loop conditions from here on: k_v, the loop's damping, as for craig-small-gain.
        let (a, b, c) = loop_coefficients(n, alpha[1], nb.d, &g);
        out.conditions.push(
            common::exact(
                "b = √nαγ_K + √n d1 γ_ė < 1 (the loop gain including the speed-dependent error)",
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
        let (_, vd, _) = sc.trajectory.sup_norms();
        let speed_room = ctx
            .arm
            .region
            .qd
            .iter()
            .zip(&vd)
            .map(|(m, v)| m.abs() - v)
            .fold(f64::INFINITY, f64::min);
        let d = nb.d;
        match fixed_point(a, b, c) {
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
                out.certificates = format!(
                    "{}\n\n{alpha_text}\n\nModel error of N̂ over Θ (ε_θ = {}): ‖M⁻¹ΔN‖ + α‖q̈_d‖ ≤ {} + {}‖ė‖ + {}‖ė‖². \
                     Certified L∞ gains of the error loop: γ_K ∈ [{}, {}], γ_ė ∈ [{}, {}], γ_e ∈ [{}, {}].\n\n\
                     h ≤ c + bh + ah² with c = {}, b = {}, a = {}: h* = {} rad/s² (sup ‖η‖∞).\n\n\
                     **Bound: sup_t ‖e(t)‖∞ ≤ γ_e h* = {} rad** (from x(0) = 0); sup ‖ė‖∞ ≤ {} rad/s.\n",
                    out.certificates,
                    num(eps),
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
                    num(g.e[1] * h * (1.0 + 1e-12)),
                    num(ed_sup),
                );
            }
            None => {
                out.certificates = format!(
                    "{}\n\n{alpha_text}\n\nNo bound: b = {} and (1 − b)² − 4ac = {} (need b < 1 and > 0).\n",
                    out.certificates,
                    num(b),
                    num((1.0 - b) * (1.0 - b) - 4.0 * a * c)
                );
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use armgen_gen::describe::parse_toml;

    fn arm_of(src: &str) -> (Arm, Dynamics) {
        let arm = parse_toml("t.toml", src).unwrap();
        let d = armgen_gen::dynamics::derive(&arm);
        (arm, d)
    }

    const TWO_LINK: &str = include_str!("../../../generated/src/two_link/arm.toml");

    /// Two perpendicular prismatic joints (a Cartesian chain): M = diag(m1 + m2, m2), C = 0.
    const CARTESIAN: &str = r#"
name = "xy"
gravity = [0, 0, -9.81]
kinematics = "dh"
[[link]]
name = "z"
type = "prismatic"
dh = { a = 0.0, alpha = -1.5707963267948966, d = 0.0, theta = 0.0 }
limits = { lower = 0.0, upper = 1.0 }
mass = { nominal = 2.0, min = 1.5, max = 2.5 }
[[link]]
name = "y"
type = "prismatic"
dh = { a = 0.0, alpha = 0.0, d = 0.0, theta = 0.0 }
limits = { lower = -0.5, upper = 0.5 }
mass = 1.0
"#;

    #[test]
    fn two_link_is_coupled_through_q2() {
        let (arm, d) = arm_of(TWO_LINK);
        let s = structure(&d, &arm);
        assert_eq!(s.mass[1], Dependence::Varies(vec!["q2".into()]));
        assert_eq!(s.mass[0], Dependence::Varies(vec!["q2".into()]));
        assert_eq!(s.mass[3], Dependence::Constant);
        assert!(matches!(s.coriolis[0], Dependence::Varies(_)));
        assert_eq!(s.decoupled(), Some(false));
        assert!(s.markdown().contains("not decoupled"));
    }

    #[test]
    fn cartesian_chain_is_decoupled() {
        let (arm, d) = arm_of(CARTESIAN);
        let s = structure(&d, &arm);
        assert_eq!(s.mass[0], Dependence::Constant, "{s:?}");
        assert_eq!(s.mass[1], Dependence::Zero, "{s:?}");
        assert!(s.coriolis.iter().all(|c| *c == Dependence::Zero), "{s:?}");
        assert_eq!(s.decoupled(), Some(true));
        // Its α is the scalar one: m ∈ [a, b], M̄ = 2ab/(a + b), α = (b − a)/(b + a) per joint.
        let mbar = choose_mbar(&d, &arm, 0.1);
        let (a, b) = (1.5f64.max(2.0 * 0.9) + 1.0, 2.5f64.min(2.0 * 1.1) + 1.0);
        assert!(
            (mbar[0] - 2.0 * a * b / (a + b)).abs() < 1e-5 * mbar[0],
            "{mbar:?}"
        );
        assert!((mbar[1] - 1.0).abs() < 1e-9);
        let al = certify_alpha(&d, &alpha_region(&arm, &arm.theta_nominal(), 0.1), &mbar).unwrap();
        let exact = (b / mbar[0] - 1.0).max(1.0 - a / mbar[0]);
        assert!(
            al.alpha_hat.certified[0] <= exact * (1.0 + 1e-6),
            "{:?} vs {exact}",
            al.alpha_hat
        );
        assert!(
            al.alpha_hat.certified[1] >= exact,
            "{:?} vs {exact}",
            al.alpha_hat
        );
        assert!(
            al.alpha_hat.certified[1] <= 1.01 * exact,
            "{:?} vs {exact}",
            al.alpha_hat
        );
        // α = max |1 − m̄/m| over m ∈ [a, b] ((b − a)/(b + a) up to the rounding of m̄).
        let alpha_exact = (1.0 - mbar[0] / a).abs().max((1.0 - mbar[0] / b).abs());
        assert!(((b - a) / (b + a) - alpha_exact).abs() < 1e-5);
        assert!(
            al.alpha[0] <= alpha_exact * (1.0 + 1e-6) && al.alpha[1] >= alpha_exact,
            "{:?} vs {alpha_exact}",
            al.alpha
        );
    }

    #[test]
    fn state_vars_sees_trig_atoms() {
        let mut g = Graph::new();
        let c = g.cos_q(1);
        let th = g.var(Var::Theta(0));
        let e = g.mul(c, th);
        assert_eq!(state_vars(&g, e), vec!["q2".to_string()]);
        assert!(state_vars(&g, th).is_empty());
    }
}

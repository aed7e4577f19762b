//! The imaginary robot (Gu & Loh 1988; Lewis et al. §5.4, Theorem 5.4-1) and the decoupled-design
//! analysis of §5.4.
//!
//! **Decoupled designs.** An arm is *decoupled* (Asada & Youcef-Toumi) when M is diagonal and
//! constant and C = 0: then it is n independent SISO plants. [`structure`] classifies every entry
//! of M(q), C(q, q̇) and G(q) of the symbolic model (the expressions the generated code evaluates)
//! as identically zero, constant (no q, q̇ in it: exact, from the expression graph) or varying
//! (proven by two sample points with different values), and says whether the arm is decoupled.
//!
//! **Imaginary robot.** M(q) = M̄ + M̃(q) with M̄ constant, symmetric, positive definite (the
//! imaginary robot's inertia); the controller of the imaginary robot,
//! τ = M̄(q̈_d + K_v ė + K_p e) + N̂(q, q̇) (N̂ at the model θ̂), applied to the real arm gives
//! ë + K_v ė + K_p e = η with η = M⁻¹((M − M̄)a + ΔN), a = q̈_d + Kx: the structure of Craig's
//! design (Theorem 5.2-2) with ΔM replaced by D = M − M̄. The book's conditions (1)-(3) were not
//! recovered (NOT FOUND); the condition here is derived by armgen as a small gain
//! in L∞ with the imaginary robot's norm ‖v‖_M̄ = √(vᵀM̄v) at each instant. In that norm the
//! inertia error is the symmetric I − M̄^{½}M⁻¹M̄^{½}, so α_M̄ = sup max |1 − 1/μ| over the
//! generalised eigenvalues μ of (M, M̄), certified by the eigenvalue branch and bound of L⁻¹ML⁻ᵀ
//! (M̄ = LLᵀ; affine in θ, well conditioned). A constant weight commutes with n identical
//! channels of the error loop, so their scalar L∞ gains hold in the M̄-norm. With the certified ΔN
//! terms of [`crate::model_error::error_terms`], the fixed point h* of h ≤ c + bh + ah² bounds
//! sup ‖η‖_M̄ and sup ‖e‖₂ ≤ κγ_e h*/√λ_min(M̄) ([`loop_coefficients`]).
//!
//! M̄ is armgen's design by an SDP ([`choose_mbar`]), certified afterwards like any user M̄. See
//! `docs/controllers/imaginary-robot.md`.

use super::common::{self, num};
use super::model_error::{self, error_terms, theta_box, Terms};
use super::small_gain::{fixed_point, loop_gains, LoopGains};
use super::{needs, Conclusion};
use super::{Checks, Context, Theory};
use crate::checks::{Claim, LmiEntry, Relation, Signal, Theorem};
use crate::scenario::{record_every, Scenario};
use crate::trajectory::Trajectory;
use armgen_certify::bounds::{
    bound_eigs_sym, region_box, Bound, ModelErrorBounds, Options, ThetaRange, VarBox,
};
use armgen_certify::lmi::problem::{AffineMat, Lmi, LmiProblem};
use armgen_certify::verdict::Verdict;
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
    "derived by armgen after Gu & Loh (1988) and Theorem 5.2-2 (small gain in L∞, M̄-norm); \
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

/// The per-joint fallback M̄ when the SDP of [`choose_mbar`] is not solved: the harmonic mean
/// 2ab/(a + b) of the sampled range [a, b] of each M_ii (the best constant of a decoupled joint).
fn harmonic_diagonal(ms: &[DMatrix<f64>]) -> DMatrix<f64> {
    let n = ms.first().map_or(0, |m| m.nrows());
    DMatrix::from_fn(n, n, |i, j| {
        if i != j {
            return 0.0;
        }
        let (lo, hi) = ms.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), m| {
            (lo.min(m[(i, i)]), hi.max(m[(i, i)]))
        });
        let a = lo.max(1e-12);
        2.0 * a * hi / (a + hi)
    })
}

/// Rounded to 6 significant digits (the gain is printed and re-read by `--gains`), symmetric.
fn round6(m: &DMatrix<f64>) -> DMatrix<f64> {
    let r = |x: f64| {
        if x == 0.0 {
            return 0.0;
        }
        let p = 10f64.powi(5 - x.abs().log10().floor() as i32);
        (x * p).round() / p
    };
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| r(m[(i.min(j), i.max(j))]))
}

/// α_M̄ at one sample: max |1 − 1/μ| over the eigenvalues μ of M̄^{-½}MM̄^{-½} (the eigenvalues of
/// M̄^{½}M⁻¹M̄^{½} are the 1/μ), ∞ if M̄ is not positive definite.
fn alpha_at(m: &DMatrix<f64>, mbar: &DMatrix<f64>) -> f64 {
    let Some(l) = mbar.clone().cholesky() else {
        return f64::INFINITY;
    };
    let linv = l
        .l()
        .try_inverse()
        .expect("a Cholesky factor is invertible");
    (&linv * m * linv.transpose())
        .symmetric_eigenvalues()
        .iter()
        .map(|mu| {
            if *mu > 0.0 {
                (1.0 - 1.0 / mu).abs()
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0f64, f64::max)
}

/// The SDP of [`choose_mbar`] over the samples `ms`: M̄ (rounded) if the solver returned a point.
fn mbar_sdp(ms: &[&DMatrix<f64>], n: usize) -> Option<DMatrix<f64>> {
    let mut prob = LmiProblem::new();
    let mbar = prob.sym_var("Mbar", n);
    let a = prob.scalar_var("a");
    for (k, m) in ms.iter().enumerate() {
        let mk = AffineMat::constant((*m).clone());
        // (1 − a)M_k ⪯ M̄ ⪯ (1 + a)M_k.
        let lower = mbar.expr() - mk.clone() + a.times(m);
        let upper = mk + a.times(m) - mbar.expr();
        prob.add_lmi(Lmi::nonstrict(&format!("sample {k} (lower)"), lower))
            .ok()?;
        prob.add_lmi(Lmi::nonstrict(&format!("sample {k} (upper)"), upper))
            .ok()?;
    }
    prob.minimize(a.expr()).ok()?;
    // The solver's point is only a design, certified afterwards: it is used whatever the status.
    prob.solve().ok().map(|sol| round6(&sol.sym_value(&mbar)))
}

/// armgen's M̄ for the arm: the constant symmetric M̄ minimising the sampled α_M̄ = max_k max
/// |1 − 1/μ| over the generalised eigenvalues μ of (M_k, M̄), M_k = M(q_k, θ_k) at sample points
/// of the q box and Θ(ε_θ) (corners and random points). α_M̄ ≤ a at M_k ⟺
/// (1 − a)M_k ⪯ M̄ ⪯ (1 + a)M_k, affine in (M̄, a): an SDP, solved by clarabel on a working set of
/// samples that grows by the worst points of a larger pool (an exchange method: at most 6 rounds,
/// until the pool's worst exceeds the working set's by < 0.1 %). Any a < 1 makes M̄ positive
/// definite. A design choice, not part of the guarantee: α_M̄ is certified for whatever M̄ is
/// given. Falls back to the per-joint harmonic mean of M_ii if the SDP does not beat it.
pub fn choose_mbar(d: &Dynamics, arm: &Arm, eps: f64) -> DMatrix<f64> {
    let n = d.n;
    let pool: Vec<DMatrix<f64>> = mass_samples(d, &arm.region.q, &theta_intervals(arm, eps), 4000)
        .iter()
        .map(|env| DMatrix::from_row_slice(n, n, &d.graph.eval_all(&d.mass_matrix, env)))
        .collect();
    let worst = |mb: &DMatrix<f64>| pool.iter().map(|m| alpha_at(m, mb)).fold(0.0f64, f64::max);
    let mut working: Vec<usize> = (0..pool.len().min(200)).collect();
    let mut best: Option<(f64, DMatrix<f64>)> = None;
    for _ in 0..6 {
        let ms: Vec<&DMatrix<f64>> = working.iter().map(|&k| &pool[k]).collect();
        let Some(m) = mbar_sdp(&ms, n) else { break };
        let on_set = ms.iter().map(|mk| alpha_at(mk, &m)).fold(0.0f64, f64::max);
        let mut by_value: Vec<(f64, usize)> = (0..pool.len())
            .filter(|k| !working.contains(k))
            .map(|k| (alpha_at(&pool[k], &m), k))
            .collect();
        by_value.sort_by(|a, b| b.0.total_cmp(&a.0));
        let on_pool = by_value.first().map_or(on_set, |x| x.0.max(on_set));
        if best.as_ref().is_none_or(|(v, _)| on_pool < *v) {
            best = Some((on_pool, m));
        }
        if on_pool <= on_set * 1.001 {
            break;
        }
        working.extend(by_value.iter().take(4 * n * n).map(|x| x.1));
    }
    let fallback = round6(&harmonic_diagonal(&pool));
    match best {
        Some((v, m)) if m.clone().cholesky().is_some() && v < worst(&fallback) => m,
        _ => fallback,
    }
}

/// f(μ) = |1 − 1/μ| on an interval [lo, hi] of μ > 0: (inf, sup), rounded outwards (f is
/// decreasing below 1 and increasing above).
fn f_range(lo: f64, hi: f64) -> (f64, f64) {
    let f = |mu: f64| (1.0 - 1.0 / mu).abs();
    let inf = if lo <= 1.0 && hi >= 1.0 {
        0.0
    } else {
        f(lo).min(f(hi))
    };
    (
        inf * (1.0 - 4.0 * f64::EPSILON),
        f(lo).max(f(hi)) * (1.0 + 4.0 * f64::EPSILON),
    )
}

/// Certifies α_M̄ = sup ‖M⁻¹(M − M̄)‖_M̄ = sup max |1 − 1/μ| over `region` (its q and θ boxes;
/// M = M(q, θ), the plant's), μ the eigenvalues of L⁻¹ML⁻ᵀ, M̄ = LLᵀ: the branch and bound of
/// [`bound_eigs_sym`] encloses inf λ_min = μ_lo and sup λ_max = μ_hi of that matrix (affine in θ:
/// the θ corners suffice), and α_M̄ = max(f(μ_lo), f(μ_hi)) with f(μ) = |1 − 1/μ|.
pub fn certify_alpha(d: &Dynamics, region: &VarBox, mbar: &DMatrix<f64>) -> Result<Bound, String> {
    let n = d.n;
    let l = mbar
        .clone()
        .cholesky()
        .ok_or("M̄ is not positive definite")?;
    let linv = l.l().try_inverse().ok_or("M̄ is singular")?;
    let mut g = d.graph.clone();
    // A = L⁻¹ M L⁻ᵀ, entry (i, j) = Σ_kl L⁻¹_ik M_kl L⁻¹_jl.
    let mut a = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let mut terms = Vec::new();
            for k in 0..n {
                for m in 0..n {
                    let c = linv[(i, k)] * linv[(j, m)];
                    if c != 0.0 {
                        let c = g.constant(c);
                        terms.push(g.mul(c, d.mass_matrix[k * n + m]));
                    }
                }
            }
            a.push(g.sum(terms));
        }
    }
    let (lo, hi) =
        bound_eigs_sym(&g, &a, region, &Options::default()).map_err(|e| e.to_string())?;
    let [l0, l1] = lo.certified;
    let [h0, h1] = hi.certified;
    if l0.is_nan() || l0 <= 0.0 {
        return Err(format!(
            "inf λ_min(L⁻¹ML⁻ᵀ) not certified positive: [{l0}, {l1}]"
        ));
    }
    let (lo_inf, lo_sup) = f_range(l0, l1);
    let (hi_inf, hi_sup) = f_range(h0, h1);
    let f = |mu: f64| (1.0 - 1.0 / mu).abs();
    Ok(Bound {
        sense: armgen_certify::bounds::Sense::Max,
        certified: [lo_inf.max(hi_inf), lo_sup.max(hi_sup)],
        sampled: [0.0, f(lo.sampled[0]).max(f(hi.sampled[1]))],
        gap: 0.0,
        boxes_explored: lo.boxes_explored + hi.boxes_explored,
        converged: lo.converged && hi.converged,
        method: format!(
            "max(|1 − 1/μ_lo|, |1 − 1/μ_hi|) with μ_lo = inf λ_min, μ_hi = sup λ_max of L⁻¹M(q, θ)L⁻ᵀ (M̄ = LLᵀ), \
             μ_lo ∈ [{l0:.6e}, {l1:.6e}], μ_hi ∈ [{h0:.6e}, {h1:.6e}]; μ_lo: {}; μ_hi: {}",
            lo.method, hi.method
        ),
        witness: hi.witness.clone(),
    })
}

/// Everything the check computes for one gain set.
#[derive(Clone, Debug)]
pub struct Numbers {
    /// The ΔN model-error bounds (relative to θ̂).
    pub mb: ModelErrorBounds,
    /// Their terms.
    pub terms: Terms,
    /// α_M̄ = sup ‖M⁻¹(M − M̄)‖_M̄ over the q box and Θ, certified.
    pub alpha: Bound,
    /// λ_min(M̄), λ_max(M̄) (rounded outwards), kg·m²: ‖v‖₂ ≤ ‖v‖_M̄/√λ_min, ‖v‖_M̄ ≤ √λ_max‖v‖₂.
    pub weight: [f64; 2],
    /// ΔF/μ1 (0 without friction error), rad/s².
    pub df: f64,
    /// (a, b, c) of h ≤ c + bh + ah², h = sup ‖η‖_M̄ (upper ends; c = ∞ when α is unbounded).
    pub abc: Option<(f64, f64, f64)>,
    /// κ: 1 when every joint has the same (k_p, k_v) (the channels are identical, so the M̄-norm
    /// L∞ gain is the scalar one), else √n·√(λ_max/λ_min)(M̄).
    pub kappa: f64,
    /// Certified L∞ gains of one channel of the error loop and their report entries.
    pub gains: Option<(LoopGains, Vec<LmiEntry>)>,
}

/// The region for α: the q box and Θ(ε_θ) around θ̂ (q̇ does not enter M).
fn alpha_region(arm: &Arm, theta_hat: &[f64], eps: f64) -> VarBox {
    let mut r = region_box(&arm.region, &arm.params, ThetaRange::Nominal);
    r.theta = theta_box(arm, theta_hat, eps);
    r
}

/// λ_min, λ_max of the constant M̄, widened by 10⁻¹² relative for the rounding of the eigensolver.
fn weight(mbar: &DMatrix<f64>) -> [f64; 2] {
    let e = mbar.clone().symmetric_eigenvalues();
    let (lo, hi) = e
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    [lo * (1.0 - 1e-12), hi * (1.0 + 1e-12)]
}

/// κ of [`Numbers::kappa`] for these gains.
fn kappa(kp: &[f64], kv: &[f64], w: [f64; 2]) -> f64 {
    let same = |v: &[f64]| v.iter().all(|x| *x == v[0]);
    if same(kp) && same(kv) {
        1.0
    } else {
        (kp.len() as f64).sqrt() * (w[1] / w[0]).sqrt()
    }
}

/// h ≤ c + bh + ah² of the small-gain argument in the M̄-norm, from α_M̄ (upper end), the terms of
/// the ΔN bound, the weight of M̄ and the loop gains (upper ends, times κ):
/// c = √λ_max (α_M̄ Q_M + (ν_G + ν_C V_M²)/(1 − β̂) + ΔF/μ1), b = α_M̄ γ_K + √(λ_max/λ_min) d1 γ_ė,
/// a = (√λ_max/λ_min) d2 γ_ė², d1 = 2ν_C V_M/(1 − β̂), d2 = ν_C/(1 − β̂).
pub fn loop_coefficients(
    alpha: f64,
    t: &Terms,
    df: f64,
    w: [f64; 2],
    kappa: f64,
    g: &LoopGains,
) -> (f64, f64, f64) {
    let up = 1.0 + 1e-12;
    let (gk, ged) = (kappa * g.k[1], kappa * g.ed[1]);
    let (sl, sh) = (w[0].sqrt(), w[1].sqrt());
    let [_, d1, d2] = t.d;
    let c = sh * (alpha * t.qm + (t.nu_g + t.nu_c * t.vm * t.vm) / (1.0 - t.bh) + df) * up;
    let b = (alpha * gk + sh / sl * d1 * ged) * up;
    let a = sh / (sl * sl) * d2 * ged * ged * up;
    (a, b, c)
}

/// The numbers of the theorem for these gains and the scenario's θ̂.
pub fn numbers(ctx: &Context<'_>, sc: &Scenario, gains: &Gains) -> Result<Numbers, String> {
    let eps = gains.scalar("theta_error");
    let mbar = gains.matrix("mbar", ctx.n());
    let (mb, terms) = error_terms(ctx, sc, eps)?;
    let alpha = certify_alpha(
        ctx.dynamics,
        &alpha_region(ctx.arm, &sc.theta_hat, eps),
        &mbar,
    )?;
    let df = if mb.df_max.certified[1] == 0.0 {
        0.0
    } else {
        mb.df_max.certified[1] * terms.minv
    };
    let (kp, kv) = (gains.diagonal("kp"), gains.diagonal("kv"));
    let w = weight(&mbar);
    let k = kappa(&kp, &kv, w);
    let lg = loop_gains(&kp, &kv);
    let abc = lg
        .as_ref()
        .map(|(g, _)| loop_coefficients(alpha.certified[1], &terms, df, w, k, g));
    Ok(Numbers {
        mb,
        terms,
        alpha,
        weight: w,
        df,
        abc,
        kappa: k,
        gains: lg,
    })
}

/// The bound sup_t ‖e(t)‖₂ ≤ κγ_e h*/√λ_min(M̄) and h* (sup ‖η‖_M̄) for these gains (recomputes
/// everything; for tests).
pub fn error_bound(ctx: &Context<'_>, gains: &Gains) -> Option<(f64, f64)> {
    let sc = ImaginaryRobot.scenario(ctx.arm);
    let nb = numbers(ctx, &sc, gains).ok()?;
    let (g, _) = nb.gains?;
    let (a, b, c) = nb.abc?;
    fixed_point(a, b, c).map(|h| {
        (
            nb.kappa * g.e[1] * h / nb.weight[0].sqrt() * (1.0 + 1e-12),
            h,
        )
    })
}

/// The example's K_p and K_v: high, and overdamped (K_v² = 100 K_p), because the loop gain αγ_K
/// must stay below 1 with α close to 1 on a strongly coupled arm, and γ_K → 1 only for a
/// heavily overdamped loop.
const KP: f64 = 10_000.0;
const KV: f64 = 1_000.0;

/// M̄ as a gain value (rows).
fn mbar_value(m: &DMatrix<f64>) -> GainValue {
    GainValue::Matrix(m.row_iter().map(|r| r.iter().copied().collect()).collect())
}

fn example_gains(mbar: &DMatrix<f64>) -> GainInput {
    controllers::gains::input(&[
        ("kp", GainValue::Scalar(KP)),
        ("kv", GainValue::Scalar(KV)),
        ("mbar", mbar_value(mbar)),
        ("theta_error", GainValue::Scalar(EPS)),
    ])
}

impl Theory for ImaginaryRobot {
    fn spec(&self) -> &'static ControllerSpec {
        controllers::find("imaginary-robot").expect("catalogue entry")
    }

    fn theorem(&self) -> Theorem {
        Theorem {
            name: "Imaginary robot: a constant inertia M̄, small gain in L∞ with the M̄-norm, bounded tracking error"
                .into(),
            statement: "M(q) = M̄ + M̃(q), M̄ constant, symmetric, positive definite. With τ = M̄(q̈_d + K_v ė + \
                        K_p e) + N̂(q, q̇) (N̂ at the model θ̂) and the plant at any θ ∈ Θ = {|θᵢ − θ̂ᵢ| ≤ \
                        ε_θ|θ̂ᵢ|}, e = (s²I + K_v s + K_p)⁻¹η with η = M⁻¹((M − M̄)a + ΔN), a = q̈_d + K_p e \
                        + K_v ė. Measure vectors in the imaginary robot's norm ‖v‖_M̄ = √(vᵀM̄v), with \
                        λ_min ≤ λ(M̄) ≤ λ_max. With α_M̄ = sup ‖M⁻¹(M − M̄)‖_M̄ = sup max|1 − 1/μ| over the \
                        q box and Θ (μ the generalised eigenvalues of (M, M̄); certified) and the certified ΔN \
                        terms of the approximate computed-torque theorem, ‖M⁻¹ΔN‖₂ ≤ d0' + d1‖ė‖₂ + d2‖ė‖₂², \
                        d0' = (ν_G + ν_C V_M²)/(1 − β̂) + ΔF/μ1: the error loop is n identical channels when \
                        every joint has the same K_p, K_v, so its L∞ gains in the M̄-norm are the certified \
                        scalar ones γ_K, γ_ė, γ_e (κ = 1; otherwise κ = √n√(λ_max/λ_min)), and \
                        h = sup_{t≤T}‖η‖_M̄ obeys h ≤ c + bh + ah², c = √λ_max(α_M̄Q_M + d0'), \
                        b = κ(α_M̄γ_K + √(λ_max/λ_min) d1γ_ė), a = (√λ_max/λ_min) d2κ²γ_ė². If b < 1 (it \
                        contains the small-gain condition κα_M̄γ_K < 1) and (1 − b)² > 4ac, then \
                        sup_t ‖e(t)‖₂ ≤ κγ_e h*/√λ_min, h* the smaller root, provided q̇ stays in the speed \
                        box (checked). [Derived by armgen after Gu & Loh (1988) and Theorem 5.2-2; the book's \
                        conditions (1)-(3) of Theorem 5.4-1 were not recovered.]"
                .into(),
            source: "Gu & Loh (1988), IEEE J. Robotics & Automation; Lewis, Dawson, Abdallah (2004) §5.4, \
                     (5.4.4)-(5.4.6) and Theorem 5.4-1 (statement NOT FOUND); proof \"an \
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
            "M̄ (gain `mbar`) is constant, symmetric and positive definite; the example is armgen's choice for \
             the arm (the SDP minimising the sampled α_M̄)."
                .into(),
            "Zero initial tracking error (x(0) = 0: the zero-state gains of the I/O argument); no \
             disturbance; q, q̇ measured."
                .into(),
            "The bounds hold on the region: q̇ must stay in the speed box (checked).".into(),
        ]
    }

    fn default_gains(&self, arm: &Arm) -> GainInput {
        let d = armgen_gen::dynamics::derive(arm);
        example_gains(&choose_mbar(&d, arm, EPS))
    }

    fn default_gains_for(&self, ctx: &Context<'_>) -> GainInput {
        example_gains(&choose_mbar(ctx.dynamics, ctx.arm, EPS))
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
            qd0: (0..n).map(|i| traj.joint(i, 0.0)[1]).collect(),
            theta_plant,
            theta_hat,
            disturbance: vec![0.0; n],
            disturbance_freq: 0.0,
            record_every: record_every(10.0, arm.period()),
            description: format!(
                "Plant: the generated dynamics of `{}` with every parameter {} % above the nominal θ̂ of N̂ \
                 (a corner of Θ for ε_θ = 0.05); the controller's inertia is the constant M̄. No disturbance. \
                 Desired trajectory {}; zero initial error (q(0) = q_d(0), q̇(0) = q̇_d(0)), as the theorem \
                 assumes; command held over each control period.",
                arm.name,
                num(100.0 * EPS),
                traj.describe()
            ),
            trajectory: traj,
        }
    }

    fn conclusions(&self, arm: &Arm) -> Vec<Conclusion> {
        let mut c = vec![
            needs("mu1", "μ1 > 0"),
            needs("beta_hat", "β̂ = sup"),
            needs("small_gain", "κ α_M̄ γ_K < 1"),
            needs("loop_gain", "b = κ("),
            needs("quadratic", "(1 − b)² > 4ac"),
            needs("speed_room", "κγ_ė h*"),
        ];
        if common::has_bounded_joint(arm) {
            c.push(needs("containment", common::CONTAINMENT));
        }
        c
    }

    fn check(&self, ctx: &Context<'_>, gains: &Gains) -> Checks {
        let n = ctx.n();
        let st = structure(ctx.dynamics, ctx.arm);
        let mut out = Checks {
            conditions: common::positive_gains(gains, self.spec(), SOURCE, n),
            certificates: st.markdown(),
            ..Checks::default()
        };
        out.conditions.extend(common::containment_not_shown(
            ctx.arm,
            SOURCE,
            "no bound on ‖e‖ in the joint box is derived for this loop (only on ė, against the speed box)",
        ));
        if out.conditions.iter().any(|c| c.verdict != Verdict::Pass) {
            return out;
        }
        let sc = self.scenario(ctx.arm);
        let eps = gains.scalar("theta_error");
        let nb = match numbers(ctx, &sc, gains) {
            Ok(x) => x,
            Err(e) => {
                out.conditions.push(model_error::unavailable(
                    "α γ_K < 1",
                    SOURCE,
                    "mbar",
                    "the model-error bounds",
                    &e,
                ));
                return out;
            }
        };
        let mb = &nb.mb;
        model_error::report(
            &mut out,
            mb,
            SOURCE,
            "the ΔN terms relative to M are finite",
        );
        // β (the error relative to the plant's inertia) plays no part here: α does, and β̂ only
        // normalises the ΔN terms.
        out.bounds.remove("beta");
        for (k, b, d) in [
            (
                "alpha",
                &nb.alpha,
                "α = sup ‖M⁻¹(M − M̄)‖₂ over the q box and Θ (the imaginary robot's inertia error relative to the plant's), 1",
            ),
            (
                "beta_hat",
                &mb.beta_hat,
                "sup ‖M̂⁻¹ΔM‖₂ over the region and Θ (normalises the ΔN terms), 1",
            ),
        ] {
            out.bounds.insert(k.into(), common::bound_entry(b, d));
        }
        let alpha = nb.alpha.certified;
        let Some((g, entries)) = nb.gains.clone() else {
            let mut c =
                common::exact("α γ_K < 1", SOURCE, f64::NAN, Relation::Lt, 1.0).decided_by("mbar");
            c.note = Some("the L∞ gains of the error loop could not be certified".into());
            out.conditions.push(c);
            return out;
        };
        out.lmis
            .extend(entries.into_iter().map(|e| e.decided_by("kv")));
        let k = nb.kappa;
        let [wl, wh] = nb.weight;
        let sg_name =
            "κ α_M̄ γ_K < 1 (small gain in L∞ with the M̄-norm, the Theorem 5.4-1 (3) kind)";
        let mut sg = common::enclosed(
            sg_name,
            SOURCE,
            [k * alpha[0] * g.k[0], k * alpha[1] * g.k[1]],
            Relation::Lt,
            [1.0, 1.0],
        );
        if sg.verdict != Verdict::Pass {
            sg.note = Some(format!(
                "α_M̄ ∈ [{}, {}] (certified), κ = {}, γ_K ∈ [{}, {}]: the imaginary robot is too far from the \
                 arm for this loop",
                num(alpha[0]),
                num(alpha[1]),
                num(k),
                num(g.k[0]),
                num(g.k[1]),
            ));
        }
        // α (through M̄) and γ_K (through K_p, K_v) decide together; the certificate's "small gain
        // needs α < 1/(κγ_K)" solves for α, which the choice of M̄ sets.
        out.conditions.push(sg.decided_by("mbar"));
        let alpha_text = format!(
            "Imaginary robot M̄ = {} (λ ∈ [{}, {}] kg·m²); α_M̄ = sup ‖M⁻¹(M − M̄)‖_M̄ ∈ [{}, {}] (certified; \
             M = M(q, θ) over the q box and Θ; ‖v‖_M̄ = √(vᵀM̄v)). κ = {} ({}). Small gain needs \
             α_M̄ < 1/(κγ_K) = {}.",
            crate::format::fmt_gain(&crate::checks::GainValue::Matrix(
                gains
                    .matrix("mbar", n)
                    .row_iter()
                    .map(|r| r.iter().copied().collect())
                    .collect()
            )),
            num(wl),
            num(wh),
            num(alpha[0]),
            num(alpha[1]),
            num(k),
            if k == 1.0 {
                "every joint has the same K_p, K_v"
            } else {
                "the joints' gains differ: √n √(λ_max/λ_min)"
            },
            num(1.0 / (k * g.k[1]))
        );
        let Some((a, b, c)) = nb.abc else {
            return out;
        };
        // The loop conditions from here on: k_v, the loop's damping, as for craig-small-gain.
        out.conditions.push(
            common::exact(
                "b = κ(α_M̄ γ_K + √(λ_max/λ_min) d1 γ_ė) < 1 (the loop gain including the speed-dependent error)",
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
        let speed_room = common::speed_room(ctx.arm, &sc.trajectory);
        let t = &nb.terms;
        match fixed_point(a, b, c) {
            Some(h) => {
                // |ė_i| ≤ ‖ė‖₂ ≤ ‖ė‖_M̄/√λ_min ≤ κγ_ė h*/√λ_min.
                let ed_sup = k * g.ed[1] * h / wl.sqrt() * (1.0 + 1e-12);
                out.claims = vec![
                    Claim::sup(
                        "sup_t ‖e(t)‖ ≤ κγ_e h*/√λ_min(M̄) (from x(0) = 0)",
                        Signal::E,
                        k * g.e[1] * h / wl.sqrt() * (1.0 + 1e-12),
                    ),
                    Claim::sup(
                        "sup_t ‖ė(t)‖ ≤ κγ_ė h*/√λ_min(M̄) (from x(0) = 0)",
                        Signal::Ed,
                        ed_sup,
                    ),
                ];
                out.conditions.push(
                    common::exact(
                        "κγ_ė h*/√λ_min(M̄) ≤ room of q̇_d in the speed box (the bounds stay valid)",
                        SOURCE,
                        ed_sup,
                        Relation::Le,
                        speed_room,
                    )
                    .decided_by("kv"),
                );
                out.certificates = format!(
                    "{}\n\n{alpha_text}\n\nModel error of N̂ over Θ (ε_θ = {}): ‖M⁻¹ΔN‖₂ ≤ {} + {} + {}‖ė‖₂ + {}‖ė‖₂² \
                     (ΔF/μ1 second; ν_G = {}, ν_C = {}, β̂ = {}, V_M = {} rad/s, Q_M = {} rad/s²). Certified L∞ gains of one channel \
                     of the error loop: γ_K ∈ [{}, {}], γ_ė ∈ [{}, {}], γ_e ∈ [{}, {}].\n\n\
                     h = sup ‖η‖_M̄ ≤ c + bh + ah² with c = {}, b = {}, a = {}: h* = {}.\n\n\
                     **Bound: sup_t ‖e(t)‖₂ ≤ κγ_e h*/√λ_min(M̄) = {} rad** (from x(0) = 0); sup ‖ė‖₂ ≤ {} rad/s.\n",
                    out.certificates,
                    num(eps),
                    num((t.nu_g + t.nu_c * t.vm * t.vm) / (1.0 - t.bh)),
                    num(nb.df),
                    num(t.d[1]),
                    num(t.d[2]),
                    num(t.nu_g),
                    num(t.nu_c),
                    num(t.bh),
                    num(t.vm),
                    num(t.qm),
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
                    num(k * g.e[1] * h / wl.sqrt() * (1.0 + 1e-12)),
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

    const TWO_LINK: &str = include_str!("../../generated/src/two_link/arm.toml");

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

    /// max |1 − λ| over the eigenvalues λ of M⁻¹M̄ (real: similar to M̄^{½}M⁻¹M̄^{½}) of 2×2
    /// matrices, in closed form: an independent check of the generalised-eigenvalue α.
    fn alpha_2x2(m: &DMatrix<f64>, mbar: &DMatrix<f64>) -> f64 {
        let x = m.clone().try_inverse().unwrap() * mbar;
        let (tr, det) = (
            x[(0, 0)] + x[(1, 1)],
            x[(0, 0)] * x[(1, 1)] - x[(0, 1)] * x[(1, 0)],
        );
        let r = (tr * tr - 4.0 * det).max(0.0).sqrt();
        [(tr - r) / 2.0, (tr + r) / 2.0]
            .iter()
            .map(|l| (1.0 - l).abs())
            .fold(0.0, f64::max)
    }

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
        // Its α is the scalar one: M = diag(m, 1) with m ∈ [a, b]; the best M̄ has m̄ = 2ab/(a + b)
        // and α* = (b − a)/(b + a) (joint 2 is exact; any m̄₂ within α* of 1 is as good).
        let mbar = choose_mbar(&d, &arm, 0.1);
        let (a, b) = (1.5f64.max(2.0 * 0.9) + 1.0, 2.5f64.min(2.0 * 1.1) + 1.0);
        let best = (b - a) / (b + a);
        assert!(
            (mbar[(0, 0)] - 2.0 * a * b / (a + b)).abs() < 1e-3 * mbar[(0, 0)],
            "{mbar}"
        );
        let al = certify_alpha(&d, &alpha_region(&arm, &arm.theta_nominal(), 0.1), &mbar).unwrap();
        // An independent sup over a grid of m for this M̄.
        let grid = (0..=400)
            .map(|k| {
                let m = a + (b - a) * k as f64 / 400.0;
                let mm = DMatrix::from_row_slice(2, 2, &[m, 0.0, 0.0, 1.0]);
                alpha_2x2(&mm, &mbar)
            })
            .fold(0.0f64, f64::max);
        let c = al.certified;
        assert!(
            c[1] >= grid && c[0] <= grid * (1.0 + 1e-6),
            "{c:?} vs {grid}"
        );
        assert!(c[1] <= 1.01 * grid, "{c:?} loose against {grid}");
        assert!(
            grid >= best * (1.0 - 1e-9) && grid <= best * 1.01,
            "{grid} vs the optimum {best}"
        );
    }

    #[test]
    fn two_link_mbar_is_coupled_and_locally_optimal() {
        let (arm, d) = arm_of(TWO_LINK);
        let m = choose_mbar(&d, &arm, 0.05);
        assert!(
            m[(0, 1)] > 0.1 && (m[(0, 1)] - m[(1, 0)]).abs() == 0.0,
            "{m}"
        );
        // The sampled α on three times as many points as the design pool.
        let pts = mass_samples(&d, &arm.region.q, &theta_intervals(&arm, 0.05), 12000);
        let ms: Vec<DMatrix<f64>> = pts
            .iter()
            .map(|env| DMatrix::from_row_slice(2, 2, &d.graph.eval_all(&d.mass_matrix, env)))
            .collect();
        let alpha =
            |mb: &DMatrix<f64>| ms.iter().map(|mm| alpha_2x2(mm, mb)).fold(0.0f64, f64::max);
        let a0 = alpha(&m);
        assert!(a0 < 0.89, "{a0}");
        assert!(a0 < alpha(&harmonic_diagonal(&ms)) - 0.1);
        // No symmetric perturbation of 2 % of an entry improves it by more than 10⁻³.
        for (i, j) in [(0, 0), (0, 1), (1, 1)] {
            for f in [0.98, 1.02] {
                let mut p = m.clone();
                p[(i, j)] *= f;
                p[(j, i)] = p[(i, j)];
                assert!(
                    alpha(&p) > a0 - 1e-3,
                    "({i}, {j}) × {f}: {} < {a0}",
                    alpha(&p)
                );
            }
        }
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

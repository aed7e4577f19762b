//! Certified model bounds over the operating region.
//!
//! The theorems behind the controllers need constants such as μ1 ≤ λ(M(q)) ≤ μ2, the Coriolis
//! constant ζ_c with ‖C(q,x)y‖ ≤ ζ_c‖x‖‖y‖, and sup ‖G‖. A number a control engineer tunes gains
//! against must really be a bound, so every [`Bound`] carries a **certified** enclosure computed
//! with interval arithmetic under outward rounding, on the same `sym` expressions the generated
//! code is emitted from, refined by branch and bound. A **sampled** estimate (the function at
//! random points and at the sub-box midpoints) is reported beside it, never instead of it.
//!
//! Layers:
//! * [`interval`]: the f64 interval type (outward rounding via `next_down`/`next_up`);
//! * [`eval`]: compiled interval evaluation of expression sets over a [`VarBox`]: natural
//!   extension, forward-mode derivative enclosures and the mean-value form;
//! * [`fourier`]: canonical trigonometric-polynomial forms of the expressions (product-to-sum
//!   reduced, so identities cancel exactly), which stay tight on boxes a radian wide where the
//!   natural extension of RNEA-nested expressions explodes, and give tight derivatives;
//! * [`bnb`]: generic branch and bound (priority queue on the lower bound, bisection along the
//!   dimension the objective finds most harmful, relatively widest when that stalls), and the
//!   corner decomposition for variables the objective is concave in;
//! * [`matrix`]: certified eigenvalue / norm bounds of interval matrices (interval Cholesky, in
//!   the eigenbasis and unrotated; Rayleigh quotients; first-order vertex enumeration) and the
//!   matrix objectives;
//! * [`solve`]: enclosures of M⁻¹D over a box by interval linear algebra;
//! * [`arm`]: the arm-level [`ModelBounds`];
//! * [`model_error`]: bounds of the error between the plant at θ and a model at θ̂ (relative
//!   inertia error ‖I − M⁻¹M̂‖₂ by a matrix inequality, ΔG, ΔF, ΔC).
//!
//! Entry points: [`bound_expr`], [`bound_eigs_sym`], [`bound_eig_min`], [`bound_inverse_product_norm`], [`bound_matrix_norm`], [`bound_coriolis`],
//! [`inverse_norm`], [`arm::model_bounds`], [`arm::arm_bounds`].
//!
//! What is assumed: IEEE 754 binary64 with round-to-nearest (the Rust default) and a platform
//! libm whose `sin`/`cos` err by less than one ulp (widened by four, see [`interval`]). What is
//! bounded: the exact real-valued functions defined by the expression graph (its f64 constants
//! taken as exact), not the rounding of the generated code.
//!
//! Measured (this machine class, 2 cores; `cargo test --release -p armgen-certify --lib bounds`): the
//! two-link arm's μ1, μ2 to 0.5 % in milliseconds; the PUMA 560's μ1, μ2 to 5 % in 0.1 s for the
//! nominal masses and 1.5-3 s for masses in their ±20 % ranges (32 θ corners).

pub mod arm;
pub mod bnb;
pub mod eval;
pub mod fourier;
pub mod interval;
pub mod matrix;
pub mod model_error;
pub mod solve;
#[cfg(test)]
mod tests;

pub use arm::{
    arm_bounds, model_bounds, region_box, ModelBounds, ModelBoundsOptions, ModelExprs, ThetaRange,
};
pub use eval::{Tape, VarBox};
pub use interval::Interval;
pub use model_error::{model_error_bounds, ModelErrorBounds};

use armgen_gen::sym::{Ex, Graph, Node, Var};
use bnb::{minimise_corners, BoxBound, Objective, Outcome, PointValue, MAX_CORNER_DIMS};
use matrix::{EigObjective, NormObjective};
use serde::Serialize;
use std::collections::HashMap;
use std::fmt;
use std::time::Duration;

/// Which extremum of a function over the region a [`Bound`] encloses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Sense {
    /// The infimum.
    Min,
    /// The supremum.
    Max,
}

/// Branch-and-bound settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Stop when `(hi − lo) ≤ gap · max(|lo|, |hi|)` for the certified enclosure (relative, e.g.
    /// 0.01 = 1 %).
    pub gap: f64,
    /// … or when `hi − lo ≤ abs_tol` (in the units of the bounded quantity), for extrema at 0.
    pub abs_tol: f64,
    /// Budget: sub-boxes evaluated. Reaching it still returns a valid (wider) enclosure, but
    /// best-first search raises the lower end only late, so a budget-stopped bound is usually far
    /// from the requested gap (`converged` says which). Default 50 000: the PUMA 560's μ1 with
    /// uncertain masses needs ~31 000 at a 1 % gap; a box costs ~0.1-0.3 ms for 6-DOF matrices and
    /// ~2 ms on wide boxes of a 7-DOF arm (whose μ1 is out of reach at any practical budget).
    pub max_boxes: usize,
    /// Budget: wall time (`None`: boxes only, which keeps results deterministic).
    pub time_limit: Option<Duration>,
    /// Random sample points taken before the search (besides every sub-box midpoint).
    pub samples: usize,
    /// Seed of the sampler (ChaCha8), so that reports are reproducible.
    pub seed: u64,
    /// Most dimensions enumerated by the first-order vertex bound of matrix objectives (2^k
    /// vertex matrices per box; 0 disables it). See [`matrix`].
    pub vertex_dims: usize,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            gap: 0.01,
            abs_tol: 1e-12,
            max_boxes: 50_000,
            time_limit: None,
            samples: 256,
            seed: 0x5eed,
            vertex_dims: 5,
        }
    }
}

impl Options {
    /// Relative tolerance of inner searches (λ bisection), small against the requested gap.
    pub(crate) fn inner_tol(&self) -> f64 {
        (self.gap * 0.02).clamp(1e-12, 1e-3)
    }
}

/// A certified enclosure of one extremum (`sense`) of a function over a region, with a sampled
/// estimate beside it. Units are those of the function.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bound {
    /// Which extremum is enclosed.
    pub sense: Sense,
    /// `[lo, hi]`: the true extremum lies in here (certified). For `Min`, `lo` is the bound to
    /// use (e.g. μ1); for `Max`, `hi` is (e.g. μ2, ζ_c).
    pub certified: [f64; 2],
    /// Smallest and largest value of the function seen at the sample points (random points and
    /// sub-box midpoints), in floating point: an inner estimate of the function's range, *not* a
    /// bound. `sampled[0]` estimates an infimum, `sampled[1]` a supremum.
    pub sampled: [f64; 2],
    /// Relative width of the certified enclosure, `(hi − lo) / max(|lo|, |hi|)` (0 when equal,
    /// +∞ when an end is unbounded).
    pub gap: f64,
    /// Sub-boxes whose bound was computed.
    pub boxes_explored: usize,
    /// Whether the requested gap was reached (otherwise the budget stopped the search).
    pub converged: bool,
    /// How the bound was obtained, for the report.
    pub method: String,
    /// Where the extremum was observed: (variable, value) pairs, e.g. `("q[1]", 0.52)`.
    pub witness: Vec<(String, f64)>,
}

impl Bound {
    /// The conservative value: `certified[0]` for an infimum, `certified[1]` for a supremum.
    pub fn value(&self) -> f64 {
        match self.sense {
            Sense::Min => self.certified[0],
            Sense::Max => self.certified[1],
        }
    }

    /// The sampled estimate of the same extremum.
    pub fn estimate(&self) -> f64 {
        match self.sense {
            Sense::Min => self.sampled[0],
            Sense::Max => self.sampled[1],
        }
    }

    /// Builds from a minimisation of g = f (Min) or g = −f (Max).
    fn from_outcome(out: Outcome, sense: Sense, method: String, dims: &[Var]) -> Bound {
        let (certified, sampled) = match sense {
            Sense::Min => ([out.lower, out.upper], out.sampled),
            Sense::Max => ([-out.upper, -out.lower], [-out.sampled[1], -out.sampled[0]]),
        };
        Bound {
            sense,
            certified,
            sampled,
            gap: relative_gap(certified),
            boxes_explored: out.boxes,
            converged: out.converged,
            method,
            witness: dims
                .iter()
                .zip(&out.argmin)
                .map(|(&v, &x)| (var_name(v), x))
                .collect(),
        }
    }
}

/// `(hi − lo) / max(|lo|, |hi|)`.
fn relative_gap([lo, hi]: [f64; 2]) -> f64 {
    if lo == hi {
        0.0
    } else if !(lo.is_finite() && hi.is_finite()) {
        f64::INFINITY
    } else {
        (hi - lo) / lo.abs().max(hi.abs())
    }
}

/// `q[1]`, `qd[0]`, `theta[3]`, …
pub fn var_name(v: Var) -> String {
    match v {
        Var::Q(i) => format!("q[{i}]"),
        Var::Qd(i) => format!("qd[{i}]"),
        Var::Qdd(i) => format!("qdd[{i}]"),
        Var::V(i) => format!("v[{i}]"),
        Var::A(i) => format!("a[{i}]"),
        Var::Theta(i) => format!("theta[{i}]"),
    }
}

/// Why a bound could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum BoundsError {
    /// An expression uses a variable the region does not cover.
    MissingVar(Var),
    /// The region gives a variable an unbounded interval.
    Unbounded(Var),
    /// Matrix dimensions do not match the number of expressions.
    Shape(String),
    /// C(q, q̇) is not linear in q̇, so ζ_c as defined does not exist.
    NotLinear(String),
}

impl fmt::Display for BoundsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BoundsError::MissingVar(v) => {
                write!(f, "the region does not give a range for {}", var_name(*v))
            }
            BoundsError::Unbounded(v) => {
                write!(f, "the region gives {} an unbounded range", var_name(*v))
            }
            BoundsError::Shape(s) => write!(f, "shape mismatch: {s}"),
            BoundsError::NotLinear(s) => write!(f, "not linear: {s}"),
        }
    }
}

impl std::error::Error for BoundsError {}

/// Shared description of the enclosure machinery, for `Bound::method`.
const ENCLOSURE: &str = "branch and bound over the region (bisection, priority on the worst bound) on interval \
enclosures with outward rounding of the generated expressions (natural extension ∩ canonical trigonometric form \
∩ mean-value form)";

/// g = ±f for a scalar expression.
struct ExprObjective {
    tape: Tape,
    sign: f64,
}

impl Objective for ExprObjective {
    fn lower_bound(&mut self, b: &[Interval], _target: f64) -> BoxBound {
        let enc = self.tape.enclose(b);
        let v = enc.best[0];
        let lower = if self.sign > 0.0 { v.lo() } else { -v.hi() };
        BoxBound {
            lower,
            split: matrix::split_by_sensitivity(&enc, 0..1),
        }
    }

    fn at_point(&mut self, x: &[f64]) -> PointValue {
        let v = self.tape.eval_point(x)[0];
        let value = self.tape.eval_f64(x)[0];
        if self.sign > 0.0 {
            PointValue {
                value,
                upper: v.hi(),
            }
        } else {
            PointValue {
                value: -value,
                upper: -v.lo(),
            }
        }
    }
}

/// Certified enclosure of `inf` (`Sense::Min`) or `sup` (`Sense::Max`) of a scalar expression
/// over `region`.
pub fn bound_expr(
    graph: &Graph,
    expr: Ex,
    region: &VarBox,
    sense: Sense,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    let tape = Tape::new(graph, &[expr]);
    let root = tape.root_box(region)?;
    let dims = tape.dims().to_vec();
    let sign = if sense == Sense::Min { 1.0 } else { -1.0 };
    // ±f is affine, so concave, in the affine dimensions: their corners suffice.
    let corners = tape.affine_dims();
    let out = minimise_corners(&root, &corners, opts, |b| ExprObjective {
        tape: tape.specialize(b),
        sign,
    });
    let method = format!(
        "{ENCLOSURE}{}; the other end is a certified point value at the best sample",
        corner_note(&root, &corners, &dims)
    );
    Ok(Bound::from_outcome(out, sense, method, &dims))
}

/// The side length of a square matrix given row-major, or a shape error.
fn square(len: usize, what: &str) -> Result<usize, BoundsError> {
    let n = (len as f64).sqrt().round() as usize;
    if n * n != len || n == 0 {
        return Err(BoundsError::Shape(format!(
            "{what}: {len} entries is not a square matrix"
        )));
    }
    Ok(n)
}

/// Certified enclosures of `inf λ_min(M)` and `sup λ_max(M)` over `region`, for a symmetric
/// matrix expression M (n×n row-major; the bounds are those of the symmetric part (M + Mᵀ)/2).
/// For the mass matrix these are μ1 and μ2 (kg·m²). The two searches run on two threads unless
/// [`worker_threads`] is 1.
pub fn bound_eigs_sym(
    graph: &Graph,
    matrix: &[Ex],
    region: &VarBox,
    opts: &Options,
) -> Result<(Bound, Bound), BoundsError> {
    let search = EigSearch::new(graph, matrix, region)?;
    // Each search is sequential and deterministic: running them side by side changes the
    // wall time only, never a result (tested with ARMGEN_THREADS=1 against 2).
    if worker_threads() < 2 {
        return Ok((search.run(Sense::Min, opts), search.run(Sense::Max, opts)));
    }
    let (lo, hi) = std::thread::scope(|s| {
        let h = s.spawn(|| search.run(Sense::Max, opts));
        let lo = search.run(Sense::Min, opts);
        (lo, h.join().expect("λ_max search panicked"))
    });
    Ok((lo, hi))
}

/// The worker threads the bounds may use: `ARMGEN_THREADS` (at least 1), else 2.
pub fn worker_threads() -> usize {
    std::env::var("ARMGEN_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .map_or(2, |n| n.max(1))
}

/// Certified enclosure of `inf λ_min(M)` alone (see [`bound_eigs_sym`]), on the calling thread,
/// for callers that need no λ_max (μ1 in [`model_error`]).
pub fn bound_eig_min(
    graph: &Graph,
    matrix: &[Ex],
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    Ok(EigSearch::new(graph, matrix, region)?.run(Sense::Min, opts))
}

/// One symmetric matrix expression compiled over a region, ready for either eigenvalue search.
struct EigSearch {
    tape: Tape,
    n: usize,
    root: Vec<Interval>,
    dims: Vec<Var>,
    corners: Vec<usize>,
}

impl EigSearch {
    fn new(graph: &Graph, matrix: &[Ex], region: &VarBox) -> Result<EigSearch, BoundsError> {
        let n = square(matrix.len(), "bound_eigs_sym")?;
        let tape = Tape::new(graph, matrix);
        let root = tape.root_box(region)?;
        let dims = tape.dims().to_vec();
        // λ_min(±M) is a minimum of affine functions of the affine dimensions (θ), so concave.
        let corners = tape.affine_dims();
        Ok(EigSearch {
            tape,
            n,
            root,
            dims,
            corners,
        })
    }

    /// `Sense::Min`: inf λ_min; `Sense::Max`: sup λ_max (as inf λ_min of −M).
    fn run(&self, sense: Sense, opts: &Options) -> Bound {
        let sign = if sense == Sense::Min { 1.0 } else { -1.0 };
        let out = minimise_corners(&self.root, &self.corners, opts, |b| EigObjective {
            tape: self.tape.specialize(b),
            n: self.n,
            sign,
            rel_tol: opts.inner_tol(),
            abs_tol: opts.abs_tol * 0.01,
            vertex_dims: opts.vertex_dims,
        });
        let note = corner_note(&self.root, &self.corners, &self.dims);
        let method = match sense {
            Sense::Min => format!(
                "inf of λ_min: {ENCLOSURE}{note}; per box λ_min ≥ t certified by interval Cholesky of [M] − tI and of the \
                 first-order vertex matrices; upper end: interval Rayleigh quotient at the best sample"
            ),
            Sense::Max => format!(
                "sup of λ_max: {ENCLOSURE}{note}; per box λ_max ≤ t certified by interval Cholesky of tI − [M] and of the \
                 first-order vertex matrices; lower end: interval Rayleigh quotient at the best sample"
            ),
        };
        Bound::from_outcome(out, sense, method, &self.dims)
    }
}

/// Certified enclosure of `sup ‖A‖₂` (spectral norm) over `region` for a rows×cols matrix
/// expression (row-major; a vector is rows×1, giving its Euclidean norm).
pub fn bound_matrix_norm(
    graph: &Graph,
    matrix: &[Ex],
    rows: usize,
    cols: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    if rows * cols != matrix.len() || matrix.is_empty() {
        return Err(BoundsError::Shape(format!(
            "bound_matrix_norm: {} entries for {rows}×{cols}",
            matrix.len()
        )));
    }
    let tape = Tape::new(graph, matrix);
    let root = tape.root_box(region)?;
    let dims = tape.dims().to_vec();
    // −‖A‖₂ is concave in the dimensions A is affine in.
    let corners = tape.affine_dims();
    let out = minimise_corners(&root, &corners, opts, |b| NormObjective {
        tape: tape.specialize(b),
        rows,
        cols,
        blocks: 1,
        rel_tol: opts.inner_tol(),
        vertex_dims: opts.vertex_dims,
        solve: None,
    });
    let method = format!(
        "sup of the spectral norm: {ENCLOSURE}{}; per box ‖A‖₂ ≤ min(‖[A]‖_F, √λ_max([A]ᵀ[A]) by interval Cholesky, \
         first-order vertex bound); lower end: ‖[A]u‖/‖u‖ at the best sample",
        corner_note(&root, &corners, &dims)
    );
    Ok(Bound::from_outcome(out, Sense::Max, method, &dims))
}

/// Certified enclosure of `sup ‖M⁻¹D‖₂` over `region` for an n×n matrix expression M that is
/// nonsingular on the region and an n×cols expression D (both row-major), without forming M⁻¹:
/// per box, F = M⁻¹D is enclosed by interval linear algebra ([`solve`]) and bounded like any
/// matrix norm. The θ corners are used only for dimensions M does not depend on (there F is
/// affine, so −‖F‖ concave).
pub fn bound_inverse_product_norm(
    graph: &Graph,
    mass: &[Ex],
    d: &[Ex],
    n: usize,
    cols: usize,
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    if mass.len() != n * n || d.len() != n * cols || d.is_empty() {
        return Err(BoundsError::Shape(format!(
            "bound_inverse_product_norm: {} and {} entries for {n}×{n} and {n}×{cols}",
            mass.len(),
            d.len()
        )));
    }
    let outputs: Vec<Ex> = mass.iter().chain(d).copied().collect();
    let tape = Tape::new(graph, &outputs);
    let root = tape.root_box(region)?;
    let dims = tape.dims().to_vec();
    let m_deps = (0..n * n).fold(0u64, |acc, i| acc | tape.output_deps(i));
    let corners: Vec<usize> = tape
        .affine_dims()
        .into_iter()
        .filter(|&k| k < 64 && m_deps >> k & 1 == 0)
        .collect();
    let out = minimise_corners(&root, &corners, opts, |b| NormObjective {
        tape: tape.specialize(b),
        rows: n,
        cols,
        blocks: 1,
        rel_tol: opts.inner_tol(),
        vertex_dims: opts.vertex_dims,
        solve: Some(n),
    });
    let method = format!(
        "sup of ‖M⁻¹D‖₂: {ENCLOSURE}{}; per box M⁻¹D enclosed by interval linear algebra (C + [I − C[M]]C ± \
         a second-order remainder, C ≈ mid[M]⁻¹) with the mean-value form of ∂(M⁻¹D) = M⁻¹(∂D − ∂M·M⁻¹D), and \
         bounded by min(‖·‖_F, √λ_max(AᵀA) by interval Cholesky, first-order vertex bound); lower end: \
         ‖[M⁻¹D]u‖/‖u‖ at the best sample",
        corner_note(&root, &corners, &dims)
    );
    Ok(Bound::from_outcome(out, Sense::Max, method, &dims))
}

/// The method note for a corner decomposition, empty when none was made.
fn corner_note(root: &[Interval], corners: &[usize], dims: &[Var]) -> String {
    let used: Vec<String> = corners
        .iter()
        .filter(|&&k| root[k].width() > 0.0)
        .map(|&k| var_name(dims[k]))
        .collect();
    if used.is_empty() || used.len() > MAX_CORNER_DIMS {
        return String::new();
    }
    format!(
        " (the expressions are affine in {}, so the extremum is attained at one of the {} corners of their box; each corner is searched, sharing the incumbent)",
        used.join(", "),
        1usize << used.len()
    )
}

/// Whether expression `e` depends on any `Qd` variable.
fn depends_on_qd(graph: &Graph, e: Ex) -> bool {
    graph
        .reachable(&[e])
        .into_iter()
        .any(|x| matches!(graph.node(x), Node::Var(Var::Qd(_))))
}

/// Certified Coriolis constant ζ_c with `‖C(q, x) y‖ ≤ ζ_c ‖x‖ ‖y‖` for all q in the region and
/// all x, y ∈ ℝⁿ, for a Coriolis matrix expression C(q, q̇) (n×n row-major) linear in q̇.
///
/// With `Cₖ = ∂C/∂q̇ₖ` (a function of q and θ only), `C(q, x) = Σₖ xₖ Cₖ(q)`, so
/// `‖C(q,x)y‖ ≤ Σₖ |xₖ| ‖Cₖ‖₂ ‖y‖ ≤ ‖x‖ √(Σₖ ‖Cₖ‖₂²) ‖y‖` (triangle inequality, then
/// Cauchy–Schwarz over k). The certified upper end is therefore `sup_q √(Σₖ ‖Cₖ(q)‖₂²)`, found by
/// branch and bound. The lower end is a certified lower bound of the *best* constant,
/// `sup_q max_{|x|=|y|=1} ‖C(q,x)y‖`, at sampled q (x, y by alternating maximisation), and
/// `sampled` is the range of that best constant over the samples; so `gap` includes the slack of
/// the Cauchy–Schwarz step.
///
/// Linearity is checked structurally: no `sign(·)` of a velocity, `Cₖ` free of q̇, and C(q, 0)
/// folding to 0 — then C, a polynomial in q̇ of degree ≤ 1 without constant term, is linear.
pub fn bound_coriolis(
    graph: &Graph,
    coriolis: &[Ex],
    region: &VarBox,
    opts: &Options,
) -> Result<Bound, BoundsError> {
    let n = square(coriolis.len(), "bound_coriolis")?;
    let mut g = graph.clone();
    for e in g.reachable(coriolis) {
        if let Node::Sign(a) = g.node(e) {
            if depends_on_qd(&g, a) {
                return Err(BoundsError::NotLinear(
                    "C(q, q̇) contains sign(·) of a velocity".into(),
                ));
            }
        }
    }
    let ck: Vec<Vec<Ex>> = (0..n)
        .map(|k| g.diff_all(coriolis, Var::Qd(k as u16)))
        .collect();
    if ck.iter().flatten().any(|&e| depends_on_qd(&g, e)) {
        return Err(BoundsError::NotLinear(
            "∂C/∂q̇ₖ depends on q̇: C is not linear in q̇".into(),
        ));
    }
    let zero_qd: HashMap<Var, Ex> = (0..n).map(|k| (Var::Qd(k as u16), g.zero())).collect();
    if g.substitute(coriolis, &zero_qd)
        .iter()
        .any(|&e| !g.is_const(e, 0.0))
    {
        return Err(BoundsError::NotLinear(
            "C(q, 0) is not identically 0".into(),
        ));
    }
    let flat: Vec<Ex> = ck.iter().flatten().copied().collect();
    let tape = Tape::new(&g, &flat);
    let root = tape.root_box(region)?;
    let dims = tape.dims().to_vec();
    // −√(Σₖ ‖Cₖ‖₂²) is concave where the Cₖ are affine (a norm of norms of affine maps).
    let corners = tape.affine_dims();
    let out = minimise_corners(&root, &corners, opts, |b| NormObjective {
        tape: tape.specialize(b),
        rows: n,
        cols: n,
        blocks: n,
        rel_tol: opts.inner_tol(),
        vertex_dims: opts.vertex_dims,
        solve: None,
    });
    let phi_upper = -out.lower;

    // The best constant at sampled q: the argmax of φ, then random points.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(opts.seed ^ 0xc0);
    let mut points = vec![out.argmin.clone()];
    for _ in 0..opts.samples.min(64) {
        points.push(
            root.iter()
                .map(|iv| {
                    (iv.lo() + rng.random::<f64>() * (iv.hi() - iv.lo())).clamp(iv.lo(), iv.hi())
                })
                .collect(),
        );
    }
    let mut sampled = [f64::INFINITY, f64::NEG_INFINITY];
    let mut cert_lower = 0.0f64;
    let mut witness = out.argmin.clone();
    for x in &points {
        let vals = tape.eval_f64(x);
        let blocks: Vec<Vec<f64>> = vals.chunks(n * n).map(|c| c.to_vec()).collect();
        let (v, xv, yv) = matrix::bilinear_norm(&blocks, n);
        sampled[0] = sampled[0].min(v);
        sampled[1] = sampled[1].max(v);
        let iv = tape.eval_point(x);
        let iblocks: Vec<Vec<Interval>> = iv.chunks(n * n).map(|c| c.to_vec()).collect();
        let lo = matrix::bilinear_lower(&iblocks, n, &xv, &yv);
        if lo > cert_lower {
            cert_lower = lo;
            witness = x.clone();
        }
    }
    let certified = [cert_lower.min(phi_upper), phi_upper];
    Ok(Bound {
        sense: Sense::Max,
        certified,
        sampled,
        gap: relative_gap(certified),
        boxes_explored: out.boxes,
        converged: out.converged,
        method: format!(
            "ζ_c ≤ sup_q √(Σₖ ‖∂C/∂q̇ₖ(q)‖₂²) (triangle inequality + Cauchy–Schwarz), the sup by {ENCLOSURE}, \
             per box ‖·‖₂ ≤ min(Frobenius, √λ_max of the interval Gram matrix, first-order vertex bound); lower end: \
             certified ‖C(q,x)y‖ at sampled q with x, y from alternating maximisation"
        ),
        witness: dims.iter().zip(&witness).map(|(&v, &x)| (var_name(v), x)).collect(),
    })
}

/// `sup ‖M⁻¹‖₂ = 1 / inf λ_min(M)` for a symmetric positive definite M, from the μ1 bound
/// (units: the inverse of μ1's). Unbounded above when μ1 is not certified positive.
pub fn inverse_norm(mu1: &Bound) -> Bound {
    let [lo, hi] = mu1.certified;
    let recip = |x: f64| Interval::ONE / Interval::point(x);
    let certified = [
        if hi > 0.0 { recip(hi).lo() } else { 0.0 },
        if lo > 0.0 {
            recip(lo).hi()
        } else {
            f64::INFINITY
        },
    ];
    let sampled = [1.0 / mu1.sampled[1], 1.0 / mu1.sampled[0]];
    Bound {
        sense: Sense::Max,
        certified,
        sampled,
        gap: relative_gap(certified),
        boxes_explored: 0,
        converged: mu1.converged && lo > 0.0,
        method: format!(
            "1/μ1 (‖M⁻¹‖₂ = 1/λ_min(M) for M symmetric positive definite), from: {}",
            mu1.method
        ),
        witness: mu1.witness.clone(),
    }
}

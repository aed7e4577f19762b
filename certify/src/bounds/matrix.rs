//! Certified eigenvalue and norm bounds for small interval matrices, and the branch-and-bound
//! objectives built on them (λ_min, λ_max, spectral norm, the Coriolis constant).
//!
//! Matrices are row-major slices of [`Interval`]s. An interval matrix `[A]` stands for every real
//! matrix whose entries lie in the intervals; a bound "of `[A]`" holds for all of them.
//!
//! # Symmetric matrices: the eigenvalue certificate
//!
//! `[S]` is first symmetrised: entries (i, j) and (j, i) both become the hull of the two
//! intervals. The hull contains `(sᵢⱼ + sⱼᵢ)/2`, so the bounds are bounds of the eigenvalues of the
//! symmetric part `(S + Sᵀ)/2`, which for a symmetric S (the mass matrix) is S itself.
//!
//! **λ_min ≥ t** is certified by running the Cholesky factorisation of `[S] − tI` in interval
//! arithmetic ([`cholesky_pd`]). If every pivot interval is strictly positive then, by inclusion
//! isotonicity, the real Cholesky factorisation of every symmetric `S ∈ [S]` has positive pivots,
//! so `S − tI` is positive definite and `λ_min(S) > t`. The test is run twice: on `[S] − tI`
//! itself, and on the congruent pencil `Vᵀ[S]V − t·[VᵀV]` in the approximate eigenbasis V of the
//! midpoint ([`Basis`]; congruence preserves definiteness, and success proves V nonsingular).
//! In the eigenbasis the matrix is nearly diagonal, so the test compares the perturbation of each
//! eigen-direction with the eigenvalue gaps: that is what certifies λ_min ≈ 4·10⁻⁵ kg·m² of a PUMA
//! 560 next to entries of 4 kg·m² on small boxes; on wide boxes the rotation smears the big
//! entries' radii into every direction and the unrotated test wins. The best `t` is searched for
//! (gallop, then bisection) below a floating-point estimate of λ_min (nalgebra's symmetric
//! eigensolver or a first-order estimate: only a starting point, never trusted). Gershgorin's
//! theorem needs no factorisation and is the floor. Unlike Weyl's `λ_min(S_c) − ‖R‖₂`, both tests
//! are invariant under diagonal scaling, which matters for badly scaled mass matrices.
//!
//! **λ_min ≤ u** at a point is certified by the Rayleigh quotient `vᵀSv / vᵀv` of any vector v
//! (taken as nalgebra's eigenvector), evaluated in interval arithmetic.
//!
//! λ_max uses `λ_max(S) = −λ_min(−S)`. The spectral norm uses `‖A‖₂² = λ_max(AᵀA)` with the
//! product formed in interval arithmetic (so it contains AᵀA for every A ∈ `[A]`), capped by the
//! Frobenius norm; at a point, `‖A‖₂ ≥ ‖Au‖/‖u‖` for any u.
//!
//! # Over a box: first-order vertex enumeration
//!
//! On a box with centre c and radii r, the mean-value theorem per entry gives
//! `M(x) = M(c) + Σₖ Dₖ(ξ)(xₖ − cₖ)` with `Dₖ(ξ) ∈ [∂M/∂xₖ](box)`. Writing `Aₖ = mid [∂M/∂xₖ]`,
//! every `M(x)` lies in `{M_c + Σ_{k∈S} Aₖ δₖ + E : |δₖ| ≤ rₖ, |E| ≤ R}` with
//! `R = rad[M(c)] + Σₖ rad[∂M/∂xₖ]·rₖ + Σ_{k∉S} |Aₖ|·rₖ` (entrywise). For fixed E, λ_min of an
//! affine matrix function is concave in δ, so its minimum over the box of δ is attained at a
//! vertex: `inf λ_min ≥ min over the 2^|S| vertices v of λ_min([M_c + Σ Aₖ vₖ] ± R)`, each certified
//! by the Cholesky test. The excess of this bound over the true infimum is O(r²) (R is), where the
//! plain interval matrix loses O(r) to the correlation between entries. λ_max and the spectral norm
//! (convex in δ: maximum at a vertex, plus ‖E‖₂ ≤ ‖R‖_F) are handled the same way. S is the set
//! of up to `vertex_dims` dimensions that matter most: for eigenvalues, measured in the eigenbasis
//! relative to the eigenvalue gaps (see `EigObjective::scaled_scores`; the same score picks the
//! dimension to bisect), for norms by `‖Aₖ‖_F·rₖ`.

use super::bnb::{BoxBound, Objective, PointValue};
use super::eval::{Enclosure, Tape};
use super::interval::Interval;
use nalgebra::DMatrix;

/// Copy of an n×n interval matrix with (i, j) and (j, i) both set to the hull of the two.
pub fn symmetrize(a: &[Interval], n: usize) -> Vec<Interval> {
    assert_eq!(a.len(), n * n, "symmetrize: not {n}×{n}");
    let mut s = a.to_vec();
    for i in 0..n {
        for j in 0..i {
            let h = a[i * n + j].hull(a[j * n + i]);
            s[i * n + j] = h;
            s[j * n + i] = h;
        }
    }
    s
}

/// Entrywise midpoints.
fn mid_matrix(a: &[Interval]) -> Vec<f64> {
    a.iter().map(|x| x.mid()).collect()
}

/// Gershgorin: `λ_min(S) ≥ minᵢ (sᵢᵢ − Σ_{j≠i} |sᵢⱼ|)` for every symmetric S in `[S]` (symmetrised).
pub fn gershgorin_lower(s: &[Interval], n: usize) -> f64 {
    (0..n)
        .map(|i| {
            let r = Interval::sum(
                (0..n)
                    .filter(|&j| j != i)
                    .map(|j| Interval::point(s[i * n + j].mag())),
            );
            (s[i * n + i] - r).lo()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether every symmetric matrix in `[S] − tI` is certified positive definite by interval
/// Cholesky (see the module docs). Reads the lower triangle of a symmetrised `[S]`.
pub fn cholesky_pd(s: &[Interval], n: usize, t: f64) -> bool {
    let mut l = vec![Interval::ZERO; n * n];
    let t = Interval::point(t);
    for j in 0..n {
        let mut d = s[j * n + j] - t;
        for k in 0..j {
            d -= l[j * n + k].sqr();
        }
        // Not `d.lo() <= 0.0`: a NaN must fail too (it cannot occur, but fail safe).
        if d.lo().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let ljj = d.sqrt();
        l[j * n + j] = ljj;
        for i in j + 1..n {
            let mut x = s[i * n + j];
            for k in 0..j {
                x -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = x / ljj;
        }
    }
    true
}

/// Eigen-decomposition of a symmetric f64 matrix: eigenvalues ascending with their eigenvectors
/// (floating point, an estimate).
pub fn sym_eigen(a: &[f64], n: usize) -> Vec<(f64, Vec<f64>)> {
    let m = DMatrix::from_row_slice(n, n, a);
    let m = (&m + m.transpose()) * 0.5;
    let e = m.symmetric_eigen();
    let mut out: Vec<(f64, Vec<f64>)> = (0..n)
        .map(|k| {
            (
                e.eigenvalues[k],
                e.eigenvectors.column(k).iter().copied().collect(),
            )
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// An approximately orthonormal eigenbasis V of a symmetric matrix (floating point) and its
/// eigenvalue estimates, for the congruence test: `S − tI ≻ 0 ⟺ Vᵀ(S − tI)V ≻ 0` for any
/// nonsingular V, and a success of the Cholesky test on `Vᵀ[S]V − t·VᵀV` proves V nonsingular too
/// (a positive definite `VᵀAV` needs V of full rank). In the eigenbasis the interval matrix is
/// nearly diagonal, so the test measures the perturbation of each eigen-direction against the
/// eigenvalue gaps instead of against the raw entries: this keeps λ_min certifiable for badly
/// conditioned matrices (a PUMA wrist's 4·10⁻⁵ kg·m² beside a shoulder's 4 kg·m²).
pub struct Basis {
    n: usize,
    /// `v[i·n + k]`: component i of eigenvector k.
    v: Vec<f64>,
    /// `[VᵀV]`, enclosed.
    w: Vec<Interval>,
    /// Eigenvalue estimates, ascending (eigenvector k belongs to `lam[k]`).
    pub lam: Vec<f64>,
}

impl Basis {
    /// The eigenbasis of the symmetric part of `mid` (n×n row-major).
    pub fn of(mid: &[f64], n: usize) -> Basis {
        let eig = sym_eigen(mid, n);
        let mut v = vec![0.0; n * n];
        for (k, (_, vec)) in eig.iter().enumerate() {
            for i in 0..n {
                v[i * n + k] = vec[i];
            }
        }
        let id: Vec<Interval> = (0..n * n)
            .map(|e| {
                if e / n == e % n {
                    Interval::ONE
                } else {
                    Interval::ZERO
                }
            })
            .collect();
        let mut b = Basis {
            n,
            v,
            w: Vec::new(),
            lam: eig.iter().map(|e| e.0).collect(),
        };
        b.w = b.rotate(&id);
        b
    }

    /// `Vᵀ[S]V` in interval arithmetic, symmetrised.
    pub fn rotate(&self, s: &[Interval]) -> Vec<Interval> {
        let n = self.n;
        let mut t = vec![Interval::ZERO; n * n];
        for i in 0..n {
            for j in 0..n {
                let mut acc = Interval::ZERO;
                for k in 0..n {
                    acc += s[i * n + k] * Interval::point(self.v[k * n + j]);
                }
                t[i * n + j] = acc;
            }
        }
        let mut y = vec![Interval::ZERO; n * n];
        for i in 0..n {
            for j in 0..=i {
                let mut acc = Interval::ZERO;
                for k in 0..n {
                    acc += Interval::point(self.v[k * n + i]) * t[k * n + j];
                }
                y[i * n + j] = acc;
            }
        }
        for i in 0..n {
            for j in 0..i {
                y[j * n + i] = y[i * n + j];
            }
        }
        y
    }

    /// Whether every symmetric S with `VᵀSV ∈ [Y]` has `S − tI ≻ 0` (interval Cholesky of
    /// `[Y] − t[VᵀV]`).
    pub fn pencil_pd(&self, y: &[Interval], t: f64) -> bool {
        let n = self.n;
        let t = Interval::point(t);
        let shifted: Vec<Interval> = y.iter().zip(&self.w).map(|(&a, &b)| a - t * b).collect();
        cholesky_pd(&shifted, n, 0.0)
    }
}

/// The largest `t` in `(floor, lam)` for which `test(t)` succeeds, to absolute tolerance `tol`:
/// gallop down from `lam`, then bisect between the last failure and the first success. Returns
/// `floor` when no trial succeeds. Every returned value other than `floor` passed `test`.
fn search_below(mut test: impl FnMut(f64) -> bool, lam: f64, floor: f64, tol: f64) -> f64 {
    if !lam.is_finite() || lam <= floor {
        return floor;
    }
    let tol = tol.max(lam.abs() * 1e-14).max(1e-300);
    let mut best = floor;
    let mut bad = f64::INFINITY;
    let mut delta = tol;
    for _ in 0..200 {
        let t = lam - delta;
        if t <= best {
            break;
        }
        if test(t) {
            best = t;
            break;
        }
        bad = t;
        delta *= 4.0;
    }
    if bad == f64::INFINITY {
        return best;
    }
    for _ in 0..200 {
        if bad - best <= tol {
            break;
        }
        let t = 0.5 * (best + bad);
        if test(t) {
            best = t;
        } else {
            bad = t;
        }
    }
    best
}

/// Certified lower bound of λ_min over the symmetric matrices in `[S]` (symmetrised by the
/// caller), searched to absolute tolerance `tol` by the congruence test in the eigenbasis of the
/// midpoint. Never worse than Gershgorin.
pub fn lambda_min_lower(s: &[Interval], n: usize, tol: f64) -> f64 {
    let g = gershgorin_lower(s, n);
    if s.iter().any(|x| !x.is_bounded()) {
        return g;
    }
    let basis = Basis::of(&mid_matrix(s), n);
    let y = basis.rotate(s);
    let rotated = search_below(|t| basis.pencil_pd(&y, t), basis.lam[0], g, tol);
    // On wide interval matrices the unrotated test can be the better one.
    search_below(|t| cholesky_pd(s, n, t), basis.lam[0], rotated, tol)
}

/// Certified upper bound of λ_max over the symmetric matrices in `[S]` (symmetrised).
pub fn lambda_max_upper(s: &[Interval], n: usize, tol: f64) -> f64 {
    let neg: Vec<Interval> = s.iter().map(|&x| -x).collect();
    -lambda_min_lower(&neg, n, tol)
}

/// The Rayleigh quotient `vᵀSv / vᵀv` enclosed for every S in `[S]` (entire for v = 0).
pub fn rayleigh(s: &[Interval], n: usize, v: &[f64]) -> Interval {
    let mut num = Interval::ZERO;
    for i in 0..n {
        let mut row = Interval::ZERO;
        for j in 0..n {
            row += s[i * n + j] * Interval::point(v[j]);
        }
        num += Interval::point(v[i]) * row;
    }
    let den = Interval::sum(v.iter().map(|&x| Interval::point(x).sqr()));
    num / den
}

/// `[A]ᵀ[A]` (cols×cols) in interval arithmetic; the diagonal uses squares, not products.
fn gram(a: &[Interval], rows: usize, cols: usize) -> Vec<Interval> {
    let mut g = vec![Interval::ZERO; cols * cols];
    for i in 0..cols {
        for j in 0..=i {
            let mut acc = Interval::ZERO;
            for k in 0..rows {
                acc += if i == j {
                    a[k * cols + i].sqr()
                } else {
                    a[k * cols + i] * a[k * cols + j]
                };
            }
            g[i * cols + j] = acc;
            g[j * cols + i] = acc;
        }
    }
    g
}

/// Transpose of a rows×cols matrix.
fn transpose<T: Copy>(a: &[T], rows: usize, cols: usize) -> Vec<T> {
    (0..cols * rows)
        .map(|idx| a[(idx % rows) * cols + idx / rows])
        .collect()
}

/// Frobenius norm of `[A]`, rounded up: a bound of the spectral norm.
pub fn frobenius_upper(a: &[Interval]) -> f64 {
    Interval::sum(a.iter().map(|x| x.sqr())).sqrt().hi()
}

/// Certified upper bound of `‖A‖₂` over every A in `[A]` (rows×cols): the smaller of the Frobenius
/// norm and `√λ_max` of the interval Gram matrix (of the smaller side), the latter searched to
/// relative tolerance `rel_tol`.
pub fn spectral_norm_upper(a: &[Interval], rows: usize, cols: usize, rel_tol: f64) -> f64 {
    let fro = frobenius_upper(a);
    if !fro.is_finite() {
        return fro;
    }
    let g = if cols <= rows {
        gram(a, rows, cols)
    } else {
        gram(&transpose(a, rows, cols), cols, rows)
    };
    let k = rows.min(cols);
    let lmax = lambda_max_upper(&g, k, rel_tol * fro * fro).max(0.0);
    fro.min(Interval::point(lmax).sqrt().hi())
}

/// Top singular value and right singular vector (floating point, an estimate).
pub fn top_singular(a: &[f64], rows: usize, cols: usize) -> (f64, Vec<f64>) {
    let m = DMatrix::from_row_slice(rows, cols, a);
    let svd = m.svd(false, true);
    let vt = svd.v_t.expect("requested v_t");
    let (k, s) =
        svd.singular_values
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (k, &s)| {
                    if s > acc.1 {
                        (k, s)
                    } else {
                        acc
                    }
                },
            );
    (s, vt.row(k).iter().copied().collect())
}

/// Certified lower bound of `‖A‖₂` for every A in `[A]`: `‖[A]u‖ / ‖u‖` for the given u.
pub fn norm_lower_along(a: &[Interval], rows: usize, cols: usize, u: &[f64]) -> f64 {
    let au =
        Interval::sum((0..rows).map(|i| {
            Interval::sum((0..cols).map(|j| a[i * cols + j] * Interval::point(u[j]))).sqr()
        }));
    let uu = Interval::sum(u.iter().map(|&x| Interval::point(x).sqr()));
    let q = (au / uu).sqrt().lo();
    if q.is_finite() {
        q
    } else {
        0.0
    }
}

/// Interval matrix `k·A` for a point matrix A and a scalar k (exact reals), added to `acc`.
fn add_scaled(acc: &mut [Interval], a: &[f64], k: f64) {
    let k = Interval::point(k);
    for (x, &y) in acc.iter_mut().zip(a) {
        *x += Interval::point(y) * k;
    }
}

/// Chooses the dimension to bisect: the largest `rₖ · maxᵢ |[∂fᵢ/∂xₖ]|` over the outputs in
/// `outputs`; `None` (bisect the widest) when derivatives are unknown or unbounded.
pub(crate) fn split_by_sensitivity(
    enc: &Enclosure,
    outputs: std::ops::Range<usize>,
) -> Option<usize> {
    let d = enc.radius.len();
    if enc.grad.is_empty() || d == 0 {
        return None;
    }
    let mut best: Option<(usize, f64)> = None;
    for k in 0..d {
        if enc.radius[k] <= 0.0 {
            continue;
        }
        let m = outputs
            .clone()
            .map(|i| enc.grad[i * d + k].mag())
            .fold(0.0, f64::max);
        let score = m * enc.radius[k];
        if !score.is_finite() {
            return None;
        }
        if score > 0.0 && best.is_none_or(|(_, s)| score > s) {
            best = Some((k, score));
        }
    }
    best.map(|(k, _)| k)
}

/// The linearisation of a matrix-valued output block over a box (see the module docs).
pub(crate) struct Linearisation {
    /// `mid [M](c)`.
    centre: Vec<f64>,
    /// `(mid [∂M/∂xₖ], rₖ)` for the vertex dimensions S.
    vertex: Vec<(Vec<f64>, f64)>,
    /// `R`, entrywise, rounded up.
    rest: Vec<f64>,
}

/// Builds the linearisation of outputs `block` (an n×n or rows×cols block, `len` entries) of
/// `enc`, with `sign` = ±1 applied to the matrix, symmetrising when `sym_n` is given.
fn linearise(
    enc: &Enclosure,
    block: std::ops::Range<usize>,
    sign: f64,
    sym_n: Option<usize>,
    vertex_dims: usize,
    scores: Option<&[f64]>,
) -> Option<Linearisation> {
    let d = enc.radius.len();
    if enc.grad.is_empty() {
        return None;
    }
    let prep = |m: Vec<Interval>| -> Vec<Interval> {
        let m: Vec<Interval> = if sign < 0.0 {
            m.into_iter().map(|x| -x).collect()
        } else {
            m
        };
        match sym_n {
            Some(n) => symmetrize(&m, n),
            None => m,
        }
    };
    let c = prep(enc.at_centre[block.clone()].to_vec());
    let mut dk: Vec<(usize, Vec<Interval>)> = Vec::new();
    for k in 0..d {
        if enc.radius[k] > 0.0 {
            let m = prep(block.clone().map(|i| enc.grad[i * d + k]).collect());
            if m.iter().any(|x| !x.is_bounded()) {
                return None;
            }
            dk.push((k, m));
        }
    }
    let len = block.len();
    let mut rest: Vec<Interval> = c.iter().map(|x| Interval::point(x.rad())).collect();
    let mut scored: Vec<(f64, usize)> = dk
        .iter()
        .enumerate()
        .map(|(idx, (k, m))| {
            let score = match scores {
                Some(sc) => sc[*k],
                None => {
                    frobenius_upper(
                        &m.iter()
                            .map(|x| Interval::point(x.mid()))
                            .collect::<Vec<_>>(),
                    ) * enc.radius[*k]
                }
            };
            (score, idx)
        })
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    let chosen: Vec<usize> = scored
        .iter()
        .filter(|s| s.0 > 0.0)
        .take(vertex_dims)
        .map(|s| s.1)
        .collect();
    let mut vertex = Vec::new();
    for (idx, (k, m)) in dk.iter().enumerate() {
        let r = Interval::point(enc.radius[*k]);
        let a: Vec<f64> = m.iter().map(|x| x.mid()).collect();
        for e in 0..len {
            rest[e] += Interval::point(m[e].rad()) * r;
            if !chosen.contains(&idx) {
                rest[e] += Interval::point(a[e].abs()) * r;
            }
        }
        if chosen.contains(&idx) {
            vertex.push((a, enc.radius[*k]));
        }
    }
    Some(Linearisation {
        centre: mid_matrix(&c),
        vertex,
        rest: rest.iter().map(|x| x.hi()).collect(),
    })
}

impl Linearisation {
    /// The interval matrix at vertex `v` (bit i of `v` = sign of the i-th vertex dimension),
    /// widened by R.
    fn at_vertex(&self, v: usize) -> Vec<Interval> {
        let mut m: Vec<Interval> = self.centre.iter().map(|&x| Interval::point(x)).collect();
        for (i, (a, r)) in self.vertex.iter().enumerate() {
            let s = if v >> i & 1 == 1 { *r } else { -*r };
            add_scaled(&mut m, a, s);
        }
        for (x, &r) in m.iter_mut().zip(&self.rest) {
            *x += Interval::symmetric(r);
        }
        m
    }
}

/// g(x) = λ_min(±M(x)) for a symmetric matrix expression M (n×n): minimising it gives μ1 (sign
/// +1) or −μ2 (sign −1, since λ_min(−M) = −λ_max(M)).
pub struct EigObjective {
    /// The n² entries of M, row-major (specialised to the search box).
    pub tape: Tape,
    /// Matrix size.
    pub n: usize,
    /// +1 for λ_min(M), −1 for λ_min(−M) = −λ_max(M).
    pub sign: f64,
    /// Tolerance of the λ search relative to the current incumbent.
    pub rel_tol: f64,
    /// Absolute floor of that tolerance.
    pub abs_tol: f64,
    /// Most dimensions of the first-order vertex bound (see the module docs).
    pub vertex_dims: usize,
}

impl EigObjective {
    /// How much each dimension threatens the certificate: `rₖ · maxᵢⱼ (|V|ᵀ|[∂M/∂xₖ]||V|)ᵢⱼ /
    /// √(σᵢσⱼ)` with `σᵢ = λᵢ − λ₀ + δ`, the perturbation of the pencil `Vᵀ(M − tI)V` along
    /// dimension k relative to its diagonal for t just below λ₀ (δ of the order of the requested
    /// precision). Unlike raw entry sensitivities this weighs a wrist joint that moves the smallest
    /// eigenvalue above a parameter that moves only the large entries. Zero for dimensions of
    /// zero width; empty derivatives give all zeros.
    fn scaled_scores(&self, enc: &Enclosure, basis: &Basis, tol: f64) -> Vec<f64> {
        let n = self.n;
        let d = enc.radius.len();
        let mut out = vec![0.0; d];
        if enc.grad.is_empty() {
            return out;
        }
        let delta = (tol * 50.0).max(1e-300);
        let sigma: Vec<f64> = basis
            .lam
            .iter()
            .map(|&l| (l - basis.lam[0]).max(0.0) + delta)
            .collect();
        let av: Vec<f64> = basis.v.iter().map(|x| x.abs()).collect();
        for (k, o) in out.iter_mut().enumerate() {
            if enc.radius[k] <= 0.0 {
                continue;
            }
            let g: Vec<f64> = (0..n * n)
                .map(|e| {
                    let (i, j) = (e / n, e % n);
                    enc.grad[(i * n + j) * d + k]
                        .mag()
                        .max(enc.grad[(j * n + i) * d + k].mag())
                })
                .collect();
            // (|V|ᵀ G |V|)ᵢⱼ scaled by the pencil's diagonal, as two products (n³, not n⁴).
            let mut gv = vec![0.0; n * n];
            for p in 0..n {
                for q in 0..n {
                    let gpq = g[p * n + q];
                    if gpq != 0.0 {
                        for j in 0..n {
                            gv[p * n + j] += gpq * av[q * n + j];
                        }
                    }
                }
            }
            let mut vgv = vec![0.0; n * n];
            for p in 0..n {
                for i in 0..n {
                    let a = av[p * n + i];
                    if a != 0.0 {
                        for j in 0..=i {
                            vgv[i * n + j] += a * gv[p * n + j];
                        }
                    }
                }
            }
            let mut best = 0.0f64;
            for i in 0..n {
                for j in 0..=i {
                    best = best.max(vgv[i * n + j] / (sigma[i] * sigma[j]).sqrt());
                }
            }
            *o = best * enc.radius[k];
        }
        out
    }

    fn signed(&self, m: Vec<Interval>) -> Vec<Interval> {
        let m = if self.sign < 0.0 {
            m.into_iter().map(|x| -x).collect()
        } else {
            m
        };
        symmetrize(&m, self.n)
    }
}

impl Objective for EigObjective {
    fn lower_bound(&mut self, b: &[Interval], target: f64) -> BoxBound {
        let n = self.n;
        let enc = self.tape.enclose(b);
        let split = split_by_sensitivity(&enc, 0..n * n);
        let s = self.signed(enc.best.clone());
        let centre = self.signed(enc.at_centre.clone());
        if s.iter().any(|x| !x.is_bounded()) {
            return BoxBound {
                lower: gershgorin_lower(&s, n),
                split,
            };
        }
        // One eigenbasis, of the matrix at the box centre, serves every test on this box.
        let basis = Basis::of(&mid_matrix(&centre), n);
        let lam = basis.lam[0];
        let scale = if target.is_finite() {
            target.abs()
        } else {
            lam.abs()
        };
        let tol = (self.rel_tol * scale).max(self.abs_tol);
        let scores = self.scaled_scores(&enc, &basis, tol);
        let split = scores
            .iter()
            .enumerate()
            .filter(|(_, &sc)| sc > 0.0 && sc.is_finite())
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, _)| k)
            .or(split);
        let y = basis.rotate(&s);
        let mut lower = search_below(
            |t| basis.pencil_pd(&y, t),
            lam,
            gershgorin_lower(&s, n),
            tol,
        );
        // On wide boxes the rotation spreads the large radii of the big entries into every
        // eigen-direction, and the unrotated test is the better one: try it too.
        lower = search_below(|t| cholesky_pd(&s, n, t), lam, lower, tol);
        if self.vertex_dims > 0 {
            if let Some(lin) = linearise(
                &enc,
                0..n * n,
                self.sign,
                Some(n),
                self.vertex_dims,
                Some(&scores),
            ) {
                let base: Vec<Interval> = lin
                    .centre
                    .iter()
                    .zip(&lin.rest)
                    .map(|(&c, &r)| Interval::point(c) + Interval::symmetric(r))
                    .collect();
                let yc = basis.rotate(&base);
                let yk: Vec<Vec<Interval>> = lin
                    .vertex
                    .iter()
                    .map(|(a, _)| {
                        basis.rotate(&a.iter().map(|&x| Interval::point(x)).collect::<Vec<_>>())
                    })
                    .collect();
                // First-order estimate of λ_min at each vertex: λ_c + Σ sₖ (VᵀAₖV)₀₀. Lowest first:
                // they decide the minimum, and once one cannot beat the plain bound the rest
                // cannot help.
                let signs = |v: usize| {
                    lin.vertex
                        .iter()
                        .enumerate()
                        .map(move |(i, (_, r))| if v >> i & 1 == 1 { *r } else { -*r })
                };
                let mut order: Vec<(f64, usize)> = (0..1usize << lin.vertex.len())
                    .map(|v| {
                        (
                            lam + signs(v)
                                .zip(&yk)
                                .map(|(sk, y)| sk * y[0].mid())
                                .sum::<f64>(),
                            v,
                        )
                    })
                    .collect();
                order.sort_by(|a, b| a.0.total_cmp(&b.0));
                let mut vmin = f64::INFINITY;
                for (est, v) in order {
                    let mut yv = yc.clone();
                    for (sk, y) in signs(v).zip(&yk) {
                        let sk = Interval::point(sk);
                        for (a, &b) in yv.iter_mut().zip(y) {
                            *a += sk * b;
                        }
                    }
                    // Only the minimum over the vertices counts: a vertex that passes the test
                    // at the current minimum cannot lower it (one factorisation); otherwise search
                    // below it, and never below the plain bound (a vertex must beat it to matter).
                    if vmin.is_finite() && basis.pencil_pd(&yv, vmin) {
                        continue;
                    }
                    let start = if vmin.is_finite() {
                        vmin.min(est.max(lam))
                    } else {
                        est.max(lam)
                    };
                    let lv = search_below(|t| basis.pencil_pd(&yv, t), start, lower, tol);
                    vmin = vmin.min(lv);
                    if vmin <= lower {
                        break;
                    }
                }
                lower = lower.max(vmin);
            }
        }
        BoxBound { lower, split }
    }

    fn at_point(&mut self, x: &[f64]) -> PointValue {
        let s = self.signed(self.tape.eval_point(x));
        let eig = sym_eigen(&mid_matrix(&s), self.n);
        let upper = rayleigh(&s, self.n, &eig[0].1).hi();
        PointValue {
            value: eig[0].0,
            upper,
        }
    }
}

/// g(x) = −Σₖ-combined spectral norms: with `blocks` = 1 it is −‖A(x)‖₂ for one rows×cols matrix;
/// with several blocks A₁…A_m it is −√(Σₖ ‖Aₖ(x)‖₂²) (the Coriolis constant's φ). Minimising it
/// gives the supremum of the (combined) norm.
pub(crate) struct NormObjective {
    /// `blocks` matrices of rows×cols entries each, row-major, one after the other.
    pub tape: Tape,
    pub rows: usize,
    pub cols: usize,
    pub blocks: usize,
    /// Relative tolerance of the inner λ searches.
    pub rel_tol: f64,
    /// Most dimensions of the first-order vertex bound.
    pub vertex_dims: usize,
    /// `Some(n)`: the tape's outputs are M (n×n) and then D (n×cols), and the matrix bounded is
    /// `M⁻¹D` (rows = n, one block), enclosed by [`super::solve::inverse_product`].
    pub solve: Option<usize>,
}

impl NormObjective {
    /// Certified upper bound of ‖Aₖ‖₂ over the box for block `k`.
    fn block_upper(&self, enc: &Enclosure, k: usize) -> f64 {
        let len = self.rows * self.cols;
        let range = k * len..(k + 1) * len;
        let a = &enc.best[range.clone()];
        let mut upper = spectral_norm_upper(a, self.rows, self.cols, self.rel_tol);
        if self.vertex_dims > 0 {
            if let Some(lin) = linearise(enc, range, 1.0, None, self.vertex_dims, None) {
                // ‖·‖₂ is convex: over the δ-box its maximum is at a vertex; E adds ‖R‖_F at most.
                let r_norm = frobenius_upper(
                    &lin.rest
                        .iter()
                        .map(|&r| Interval::point(r))
                        .collect::<Vec<_>>(),
                );
                let lin0 = Linearisation {
                    rest: vec![0.0; len],
                    ..lin
                };
                let mut vmax = 0.0f64;
                for v in 0..1usize << lin0.vertex.len() {
                    vmax = vmax.max(spectral_norm_upper(
                        &lin0.at_vertex(v),
                        self.rows,
                        self.cols,
                        self.rel_tol,
                    ));
                    if vmax >= upper {
                        break;
                    }
                }
                upper = upper.min((Interval::point(vmax) + Interval::point(r_norm)).hi());
            }
        }
        upper
    }
}

impl Objective for NormObjective {
    fn lower_bound(&mut self, b: &[Interval], _target: f64) -> BoxBound {
        let mut enc = self.tape.enclose(b);
        if let Some(n) = self.solve {
            match super::solve::inverse_product(&enc, n, self.cols) {
                Some(f) => enc = f,
                // M not shown nonsingular on this box: no bound; split where M varies most.
                None => {
                    return BoxBound {
                        lower: f64::NEG_INFINITY,
                        split: split_by_sensitivity(&enc, 0..n * n),
                    }
                }
            }
        }
        let split = split_by_sensitivity(&enc, 0..enc.best.len());
        let total = Interval::sum(
            (0..self.blocks).map(|k| Interval::point(self.block_upper(&enc, k)).sqr()),
        );
        BoxBound {
            lower: -total.sqrt().hi(),
            split,
        }
    }

    fn at_point(&mut self, x: &[f64]) -> PointValue {
        let mut a = self.tape.eval_point(x);
        if let Some(n) = self.solve {
            let Some(inv) = super::solve::inverse(&a[..n * n], n) else {
                // Singular at the point: only the trivial bounds.
                return PointValue {
                    value: 0.0,
                    upper: 0.0,
                };
            };
            a = super::solve::mat_mul(&inv, &a[n * n..], n, n, self.cols);
        }
        let len = self.rows * self.cols;
        let mut value = 0.0;
        let mut lower = Interval::ZERO;
        for k in 0..self.blocks {
            let blk = &a[k * len..(k + 1) * len];
            let (s, u) = top_singular(&mid_matrix(blk), self.rows, self.cols);
            value += s * s;
            lower += Interval::point(norm_lower_along(blk, self.rows, self.cols, &u)).sqr();
        }
        PointValue {
            value: -value.sqrt(),
            upper: -lower.sqrt().lo(),
        }
    }
}

/// Sampled estimate of the bilinear norm `max ‖Σₖ xₖ Cₖ y‖` over unit x, y, by alternating
/// maximisation from several starts (a lower estimate of the true maximum). Returns the value and
/// the maximising `(x, y)`.
pub fn bilinear_norm(ck: &[Vec<f64>], n: usize) -> (f64, Vec<f64>, Vec<f64>) {
    let m = ck.len();
    let mats: Vec<DMatrix<f64>> = ck
        .iter()
        .map(|c| DMatrix::from_row_slice(n, n, c))
        .collect();
    let mut best = (0.0, vec![0.0; m], vec![0.0; n]);
    for start in 0..m.max(1) + 1 {
        // Starts: each coordinate axis, and the all-ones direction.
        let mut x: Vec<f64> = (0..m)
            .map(|k| if start == m || k == start { 1.0 } else { 0.0 })
            .collect();
        let mut y = vec![0.0; n];
        let mut val = 0.0;
        for _ in 0..50 {
            // y: top right singular vector of C(x) = Σ xₖ Cₖ.
            let mut cx = DMatrix::zeros(n, n);
            for (k, c) in mats.iter().enumerate() {
                cx += c * x[k];
            }
            let (_, yy) = top_singular(cx.transpose().as_slice(), n, n);
            y = yy;
            // x: top right singular vector of W(y) = [C₁y … C_m y] (n×m).
            let yv = nalgebra::DVector::from_column_slice(&y);
            let mut w = DMatrix::zeros(n, m);
            for (k, c) in mats.iter().enumerate() {
                w.set_column(k, &(c * &yv));
            }
            let (s, xx) = top_singular(w.transpose().as_slice(), n, m);
            x = xx;
            if (s - val).abs() <= 1e-14 * s {
                val = s;
                break;
            }
            val = s;
        }
        if val > best.0 {
            best = (val, x, y);
        }
    }
    best
}

/// Certified lower bound of `‖Σₖ xₖ Cₖ y‖ / (‖x‖‖y‖)` for every choice of `Cₖ ∈ [Cₖ]`.
pub fn bilinear_lower(ck: &[Vec<Interval>], n: usize, x: &[f64], y: &[f64]) -> f64 {
    let mut v = vec![Interval::ZERO; n];
    for (k, c) in ck.iter().enumerate() {
        for i in 0..n {
            for j in 0..n {
                v[i] += c[i * n + j] * Interval::point(x[k]) * Interval::point(y[j]);
            }
        }
    }
    let num = Interval::sum(v.iter().map(|z| z.sqr())).sqrt();
    let nx = Interval::sum(x.iter().map(|&z| Interval::point(z).sqr())).sqrt();
    let ny = Interval::sum(y.iter().map(|&z| Interval::point(z).sqr())).sqrt();
    let q = (num / (nx * ny)).lo();
    if q.is_finite() {
        q.max(0.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pt(a: &[f64]) -> Vec<Interval> {
        a.iter().map(|&x| Interval::point(x)).collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Certified bounds bracket nalgebra's eigenvalues of random symmetric matrices (also
        /// badly scaled ones), tightly.
        #[test]
        fn eigen_bounds_bracket(entries in proptest::collection::vec(-1.0..1.0f64, 16), scale in proptest::collection::vec(-4i32..1, 4)) {
            let n = 4;
            let d: Vec<f64> = scale.iter().map(|&e| 10f64.powi(e)).collect();
            let mut a = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    let (p, q) = (i.max(j), i.min(j));
                    a[i * n + j] = entries[p * n + q] * d[i] * d[j] + if i == j { 2.0 * d[i] * d[i] } else { 0.0 };
                }
            }
            let s = pt(&a);
            let eig = sym_eigen(&a, n);
            let (lmin, lmax) = (eig[0].0, eig[n - 1].0);
            let lo = lambda_min_lower(&s, n, 1e-12);
            let hi = lambda_max_upper(&s, n, 1e-12);
            let tol = 1e-12 * lmax.abs();
            prop_assert!(lo <= lmin + tol && lmax <= hi + tol, "{} {} {} {}", lo, lmin, lmax, hi);
            prop_assert!(lmin - lo <= 1e-9 * lmax.abs() + 2e-12, "{} vs {}", lo, lmin);
            prop_assert!(rayleigh(&s, n, &eig[0].1).hi() >= lmin - tol);
            let snorm = spectral_norm_upper(&s, n, n, 1e-12);
            prop_assert!(snorm >= lmax.abs().max(lmin.abs()) * (1.0 - 1e-12));
        }

        /// For interval matrices: the bound holds for random members.
        #[test]
        fn interval_matrix_bound_holds_for_members(entries in proptest::collection::vec((-1.0..1.0f64, 0.0..0.05f64, 0.0..=1.0f64), 9)) {
            let n = 3;
            let mut s = vec![Interval::ZERO; 9];
            let mut member = vec![0.0; 9];
            for i in 0..n {
                for j in 0..=i {
                    let (c, r, t) = entries[i * n + j];
                    let c = c + if i == j { 3.0 } else { 0.0 };
                    let iv = Interval::new(c - r, c + r);
                    s[i * n + j] = iv;
                    s[j * n + i] = iv;
                    let x = c - r + t * 2.0 * r;
                    member[i * n + j] = x;
                    member[j * n + i] = x;
                }
            }
            let lo = lambda_min_lower(&s, n, 1e-10);
            let hi = lambda_max_upper(&s, n, 1e-10);
            let eig = sym_eigen(&member, n);
            prop_assert!(lo <= eig[0].0 + 1e-12 && eig[n - 1].0 <= hi + 1e-12);
            let rect: Vec<Interval> = s[..6].to_vec();
            let m = DMatrix::from_row_slice(2, 3, &member[..6]);
            let sv = m.singular_values().max();
            prop_assert!(spectral_norm_upper(&rect, 2, 3, 1e-10) >= sv * (1.0 - 1e-12));
        }
    }

    #[test]
    fn gershgorin_and_cholesky_agree_on_diagonal() {
        let s = pt(&[2.0, 0.0, 0.0, 5.0]);
        assert!(cholesky_pd(&s, 2, 1.999));
        assert!(!cholesky_pd(&s, 2, 2.0));
        let g = gershgorin_lower(&s, 2);
        assert!(g <= 2.0 && g > 2.0 - 1e-15);
        let lo = lambda_min_lower(&s, 2, 1e-12);
        assert!(lo <= 2.0 && lo > 2.0 - 1e-11);
    }

    #[test]
    fn bilinear_norm_of_a_known_tensor() {
        // C₁ = diag(1, 0), C₂ = [[0, 2], [0, 0]]: max ‖x₁C₁y + x₂C₂y‖ = 2 (x = e₂, y = e₂).
        let ck = vec![vec![1.0, 0.0, 0.0, 0.0], vec![0.0, 2.0, 0.0, 0.0]];
        let (v, x, y) = bilinear_norm(&ck, 2);
        assert!((v - 2.0).abs() < 1e-12, "{v}");
        let iv: Vec<Vec<Interval>> = ck.iter().map(|c| pt(c)).collect();
        let lo = bilinear_lower(&iv, 2, &x, &y);
        assert!(lo <= 2.0 && lo > 2.0 - 1e-12);
    }
}

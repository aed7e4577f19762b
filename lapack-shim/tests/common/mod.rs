//! Shared test helpers: the `s`/`d` routines behind one trait (called
//! through the `blas`/`lapack` crates, i.e. the same declarations clarabel
//! uses), random matrices, padded storage and naive reference operations.
#![allow(dead_code, clippy::too_many_arguments, clippy::needless_range_loop)]

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Value stored in padding / unreferenced parts of output arrays: must come
/// back unchanged.
pub const SENTINEL: f64 = 777.25;

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

macro_rules! real_trait {
    ($(fn $name:ident($($arg:ident: $ty:ty),* $(,)?);)*) => {
        /// `f32` or `f64`, with its BLAS/LAPACK routines.
        pub trait Real: Copy + PartialEq + PartialOrd + std::fmt::Debug + 'static {
            /// Comparison tolerance for O(1) data of small dimension.
            const TOL: f64;
            const NAME: &'static str;
            fn of(x: f64) -> Self;
            fn f(self) -> f64;
            $(
                /// # Safety
                /// BLAS/LAPACK contract (through the `blas`/`lapack` crates).
                unsafe fn $name($($arg: $ty),*);
            )*
        }
        macro_rules! real_impl {
            ($t:ty, $tol:expr, $prefix:ident) => {
                impl Real for $t {
                    const TOL: f64 = $tol;
                    const NAME: &'static str = stringify!($t);
                    fn of(x: f64) -> Self {
                        x as $t
                    }
                    fn f(self) -> f64 {
                        self as f64
                    }
                    $(
                        unsafe fn $name($($arg: $ty),*) {
                            unsafe { paste_call!($prefix, $name)($($arg),*) }
                        }
                    )*
                }
            };
        }
    };
}

/// `paste_call!(d, gemm)` -> `blas::dgemm` (or `lapack::...`).
macro_rules! paste_call {
    (s, gemm) => {
        blas::sgemm
    };
    (d, gemm) => {
        blas::dgemm
    };
    (s, gemv) => {
        blas::sgemv
    };
    (d, gemv) => {
        blas::dgemv
    };
    (s, symv) => {
        blas::ssymv
    };
    (d, symv) => {
        blas::dsymv
    };
    (s, syrk) => {
        blas::ssyrk
    };
    (d, syrk) => {
        blas::dsyrk
    };
    (s, syr2k) => {
        blas::ssyr2k
    };
    (d, syr2k) => {
        blas::dsyr2k
    };
    (s, syevr) => {
        lapack::ssyevr
    };
    (d, syevr) => {
        lapack::dsyevr
    };
    (s, potrf) => {
        lapack::spotrf
    };
    (d, potrf) => {
        lapack::dpotrf
    };
    (s, potrs) => {
        lapack::spotrs
    };
    (d, potrs) => {
        lapack::dpotrs
    };
    (s, gesdd) => {
        lapack::sgesdd
    };
    (d, gesdd) => {
        lapack::dgesdd
    };
    (s, gesvd) => {
        lapack::sgesvd
    };
    (d, gesvd) => {
        lapack::dgesvd
    };
    (s, gesv) => {
        lapack::sgesv
    };
    (d, gesv) => {
        lapack::dgesv
    };
}

real_trait! {
    fn gemm(transa: u8, transb: u8, m: i32, n: i32, k: i32, alpha: Self, a: &[Self], lda: i32,
        b: &[Self], ldb: i32, beta: Self, c: &mut [Self], ldc: i32);
    fn gemv(trans: u8, m: i32, n: i32, alpha: Self, a: &[Self], lda: i32, x: &[Self], incx: i32,
        beta: Self, y: &mut [Self], incy: i32);
    fn symv(uplo: u8, n: i32, alpha: Self, a: &[Self], lda: i32, x: &[Self], incx: i32,
        beta: Self, y: &mut [Self], incy: i32);
    fn syrk(uplo: u8, trans: u8, n: i32, k: i32, alpha: Self, a: &[Self], lda: i32, beta: Self,
        c: &mut [Self], ldc: i32);
    fn syr2k(uplo: u8, trans: u8, n: i32, k: i32, alpha: Self, a: &[Self], lda: i32,
        b: &[Self], ldb: i32, beta: Self, c: &mut [Self], ldc: i32);
    fn syevr(jobz: u8, range: u8, uplo: u8, n: i32, a: &mut [Self], lda: i32, vl: Self,
        vu: Self, il: i32, iu: i32, abstol: Self, m: &mut i32, w: &mut [Self], z: &mut [Self],
        ldz: i32, isuppz: &mut [i32], work: &mut [Self], lwork: i32, iwork: &mut [i32],
        liwork: i32, info: &mut i32);
    fn potrf(uplo: u8, n: i32, a: &mut [Self], lda: i32, info: &mut i32);
    fn potrs(uplo: u8, n: i32, nrhs: i32, a: &[Self], lda: i32, b: &mut [Self], ldb: i32,
        info: &mut i32);
    fn gesdd(jobz: u8, m: i32, n: i32, a: &mut [Self], lda: i32, s: &mut [Self],
        u: &mut [Self], ldu: i32, vt: &mut [Self], ldvt: i32, work: &mut [Self], lwork: i32,
        iwork: &mut [i32], info: &mut i32);
    fn gesvd(jobu: u8, jobvt: u8, m: i32, n: i32, a: &mut [Self], lda: i32, s: &mut [Self],
        u: &mut [Self], ldu: i32, vt: &mut [Self], ldvt: i32, work: &mut [Self], lwork: i32,
        info: &mut i32);
    fn gesv(n: i32, nrhs: i32, a: &mut [Self], lda: i32, ipiv: &mut [i32], b: &mut [Self],
        ldb: i32, info: &mut i32);
}

real_impl!(f32, 2e-4, s);
real_impl!(f64, 1e-11, d);

/// A column-major `rows x cols` matrix stored with leading dimension `ld`,
/// as BLAS sees it; rows `rows..ld` are padding.
#[derive(Clone, Debug)]
pub struct Dense<T> {
    pub rows: usize,
    pub cols: usize,
    pub ld: usize,
    pub data: Vec<T>,
}

impl<T: Real> Dense<T> {
    /// All entries (padding included) set to `fill`; at least one element
    /// so that the buffer pointer is always valid.
    pub fn filled(rows: usize, cols: usize, ld: usize, fill: f64) -> Self {
        assert!(ld >= rows);
        let len = (ld * cols).max(1);
        Dense {
            rows,
            cols,
            ld,
            data: vec![T::of(fill); len],
        }
    }

    /// Uniform entries in [-1, 1); padding set to `pad`.
    pub fn random(rng: &mut StdRng, rows: usize, cols: usize, ld: usize, pad: f64) -> Self {
        let mut m = Self::filled(rows, cols, ld, pad);
        for j in 0..cols {
            for i in 0..rows {
                m.set(i, j, rng.random_range(-1.0..1.0));
            }
        }
        m
    }

    /// From an f64 matrix given as rows.
    pub fn from_rows(rows: &[Vec<f64>], ld: usize, pad: f64) -> Self {
        let (r, c) = (rows.len(), rows.first().map_or(0, Vec::len));
        let mut m = Self::filled(r, c, ld, pad);
        for (i, row) in rows.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                m.set(i, j, v);
            }
        }
        m
    }

    pub fn get(&self, i: usize, j: usize) -> f64 {
        assert!(i < self.ld && j < self.cols);
        self.data[i + j * self.ld].f()
    }

    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        assert!(i < self.ld && j < self.cols);
        self.data[i + j * self.ld] = T::of(v);
    }

    pub fn ld(&self) -> i32 {
        self.ld as i32
    }

    /// The logical entries as f64 rows.
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        (0..self.rows)
            .map(|i| (0..self.cols).map(|j| self.get(i, j)).collect())
            .collect()
    }

    /// Asserts that every padding entry equals `pad` (NaN matches NaN).
    pub fn assert_padding(&self, pad: f64, what: &str) {
        for j in 0..self.cols {
            for i in self.rows..self.ld {
                assert_same(self.get(i, j), pad, &format!("{what}: padding ({i},{j})"));
            }
        }
    }
}

/// Exact equality, with NaN equal to NaN (for untouched storage).
pub fn assert_same(got: f64, want: f64, what: &str) {
    assert!(
        got == want || (got.is_nan() && want.is_nan()),
        "{what}: expected {want} (untouched), got {got}"
    );
}

/// `|got - want| <= tol * (1 + |want|)`.
pub fn assert_close<T: Real>(got: f64, want: f64, scale: f64, what: &str) {
    let tol = T::TOL * scale;
    assert!(
        (got - want).abs() <= tol * (1.0 + want.abs()),
        "{} {what}: got {got}, want {want} (tol {tol})",
        T::NAME
    );
}

pub type Rows = Vec<Vec<f64>>;

pub fn zeros(r: usize, c: usize) -> Rows {
    vec![vec![0.0; c]; r]
}

pub fn eye(n: usize) -> Rows {
    let mut m = zeros(n, n);
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

pub fn transpose(a: &Rows) -> Rows {
    let (r, c) = (a.len(), a.first().map_or(0, Vec::len));
    (0..c).map(|j| (0..r).map(|i| a[i][j]).collect()).collect()
}

/// Naive triple-loop product.
pub fn matmul(a: &Rows, b: &Rows) -> Rows {
    let (r, k) = (a.len(), a.first().map_or(0, Vec::len));
    let c = b.first().map_or(0, Vec::len);
    assert_eq!(b.len(), k);
    let mut out = zeros(r, c);
    for i in 0..r {
        for j in 0..c {
            let mut s = 0.0;
            for l in 0..k {
                s += a[i][l] * b[l][j];
            }
            out[i][j] = s;
        }
    }
    out
}

pub fn max_abs_diff(a: &Rows, b: &Rows) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut m: f64 = 0.0;
    for (ra, rb) in a.iter().zip(b) {
        assert_eq!(ra.len(), rb.len());
        for (x, y) in ra.iter().zip(rb) {
            m = m.max((x - y).abs());
            if x.is_nan() || y.is_nan() {
                return f64::NAN;
            }
        }
    }
    m
}

pub fn assert_mat_close<T: Real>(got: &Rows, want: &Rows, scale: f64, what: &str) {
    let d = max_abs_diff(got, want);
    let norm = want.iter().flatten().fold(1.0f64, |m, &x| m.max(x.abs()));
    assert!(
        d <= T::TOL * scale * norm,
        "{} {what}: max abs diff {d} (tol {})\ngot  {got:?}\nwant {want:?}",
        T::NAME,
        T::TOL * scale * norm
    );
}

/// A random orthogonal matrix: product of a few Householder reflections.
pub fn random_orthogonal(rng: &mut StdRng, n: usize) -> Rows {
    let mut q = eye(n);
    for _ in 0..3 {
        let v: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv < 1e-3 {
            continue;
        }
        let mut h = eye(n);
        for i in 0..n {
            for j in 0..n {
                h[i][j] -= 2.0 * v[i] * v[j] / vv;
            }
        }
        q = matmul(&q, &h);
    }
    q
}

/// `Q diag(lambda) Q^T` for a random orthogonal `Q`.
pub fn symmetric_with_eigenvalues(rng: &mut StdRng, lambda: &[f64]) -> Rows {
    let n = lambda.len();
    let q = random_orthogonal(rng, n);
    let mut qd = q.clone();
    for row in qd.iter_mut() {
        for (x, l) in row.iter_mut().zip(lambda) {
            *x *= l;
        }
    }
    matmul(&qd, &transpose(&q))
}

/// Logical element `i` of a BLAS vector with increment `inc`.
pub fn vec_index(i: usize, len: usize, inc: i32) -> usize {
    if inc > 0 {
        i * inc as usize
    } else {
        (len - 1 - i) * inc.unsigned_abs() as usize
    }
}

/// A strided vector whose logical entries are random and whose gaps are
/// `pad`; returns the storage and the logical values.
pub fn random_vec<T: Real>(rng: &mut StdRng, len: usize, inc: i32, pad: f64) -> (Vec<T>, Vec<f64>) {
    let span = if len == 0 {
        1
    } else {
        1 + (len - 1) * inc.unsigned_abs() as usize
    };
    let mut store = vec![T::of(pad); span + 2];
    let mut vals = Vec::with_capacity(len);
    for i in 0..len {
        let v: f64 = rng.random_range(-1.0..1.0);
        store[vec_index(i, len, inc)] = T::of(v);
        vals.push(v);
    }
    (store, vals)
}

pub fn op(a: &Rows, trans: u8) -> Rows {
    if trans == b'N' {
        a.clone()
    } else {
        transpose(a)
    }
}

impl<T: Real> Dense<T> {
    /// Entry `(i, j)` of `op(self)` (`'N'`: self, else its transpose).
    pub fn op_at(&self, trans: u8, i: usize, j: usize) -> f64 {
        if trans == b'N' {
            self.get(i, j)
        } else {
            self.get(j, i)
        }
    }
}

/// Naive `m x n` product of `a (m x k)` and `b (k x n)` given by entry.
pub fn naive_prod(
    m: usize,
    n: usize,
    k: usize,
    a: impl Fn(usize, usize) -> f64,
    b: impl Fn(usize, usize) -> f64,
) -> Rows {
    (0..m)
        .map(|i| {
            (0..n)
                .map(|j| (0..k).map(|l| a(i, l) * b(l, j)).sum())
                .collect()
        })
        .collect()
}

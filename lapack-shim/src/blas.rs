//! Level 2/3 BLAS: `?gemm`, `?gemv`, `?symv`, `?syrk`, `?syr2k`.
//!
//! Each routine reads its scalar arguments, validates them in the order of
//! the reference implementation, takes the reference quick returns, and only
//! then turns the caller's buffers into slices (sized from the validated
//! dimensions) for the safe faer-based core.

use crate::util::{
    col, col_mut, mat, mat_len, mat_mut, read, read_char, scale, scale_triangle, slice, slice_mut,
    vec_len, xerbla, Real,
};
use core::ffi::c_char;
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::reborrow::ReborrowMut;
use faer::{Accum, MatRef, Par};

fn is_trans(c: u8) -> bool {
    matches!(c, b'N' | b'T' | b'C')
}

fn is_uplo(c: u8) -> bool {
    matches!(c, b'U' | b'L')
}

/// `op(X)` for a stored `nrows x ncols` matrix: `X` for `'N'`, else `X^T`.
fn op<T>(x: MatRef<'_, T>, trans: bool) -> MatRef<'_, T> {
    if trans {
        x.transpose()
    } else {
        x
    }
}

/// `C = alpha * op(A) * op(B) + beta * C`.
///
/// # Safety
/// Fortran `?GEMM` contract: all pointers valid for the documented array
/// sizes, `C` not aliasing `A` or `B`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gemm<T: Real>(
    transa: *const c_char,
    transb: *const c_char,
    m: *const i32,
    n: *const i32,
    k: *const i32,
    alpha: *const T,
    a: *const T,
    lda: *const i32,
    b: *const T,
    ldb: *const i32,
    beta: *const T,
    c: *mut T,
    ldc: *const i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (ta, tb, m, n, k, lda, ldb, ldc, alpha, beta) = unsafe {
        (
            read_char(transa),
            read_char(transb),
            read(m),
            read(n),
            read(k),
            read(lda),
            read(ldb),
            read(ldc),
            read(alpha),
            read(beta),
        )
    };
    let (ta_t, tb_t) = (ta != b'N', tb != b'N');
    let nrowa = if ta_t { k } else { m };
    let nrowb = if tb_t { n } else { k };
    let info = if !is_trans(ta) {
        1
    } else if !is_trans(tb) {
        2
    } else if m < 0 {
        3
    } else if n < 0 {
        4
    } else if k < 0 {
        5
    } else if lda < nrowa.max(1) {
        8
    } else if ldb < nrowb.max(1) {
        10
    } else if ldc < m.max(1) {
        13
    } else {
        0
    };
    if info != 0 {
        return xerbla::<T>("GEMM", info);
    }
    if m == 0 || n == 0 || ((alpha == T::zero() || k == 0) && beta == T::one()) {
        return;
    }
    let (m, n, k) = (m as usize, n as usize, k as usize);
    let (lda, ldb, ldc) = (lda as usize, ldb as usize, ldc as usize);
    let (ra, ca) = if ta_t { (k, m) } else { (m, k) };
    let (rb, cb) = if tb_t { (n, k) } else { (k, n) };

    // SAFETY: C is an ldc x n array (ldc >= m), written only here.
    let c = unsafe { slice_mut(c, mat_len(m, n, ldc)) };
    let mut cm = mat_mut(c, m, n, ldc);
    if alpha == T::zero() || k == 0 {
        // A and B are not referenced.
        return scale(cm, beta);
    }
    // SAFETY: A is lda x ca and B is ldb x cb (leading dimensions checked).
    let (a, b) = unsafe {
        (
            slice(a, mat_len(ra, ca, lda)),
            slice(b, mat_len(rb, cb, ldb)),
        )
    };
    let opa = op(mat(a, ra, ca, lda), ta_t);
    let opb = op(mat(b, rb, cb, ldb), tb_t);
    let accum = if beta == T::zero() {
        Accum::Replace
    } else {
        scale(cm.rb_mut(), beta);
        Accum::Add
    };
    matmul(cm, accum, opa, opb, alpha, Par::Seq);
}

/// `y = alpha * op(A) * x + beta * y`.
///
/// # Safety
/// Fortran `?GEMV` contract: all pointers valid for the documented array
/// sizes, `y` not aliasing `A` or `x`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gemv<T: Real>(
    trans: *const c_char,
    m: *const i32,
    n: *const i32,
    alpha: *const T,
    a: *const T,
    lda: *const i32,
    x: *const T,
    incx: *const i32,
    beta: *const T,
    y: *mut T,
    incy: *const i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (tr, m, n, lda, incx, incy, alpha, beta) = unsafe {
        (
            read_char(trans),
            read(m),
            read(n),
            read(lda),
            read(incx),
            read(incy),
            read(alpha),
            read(beta),
        )
    };
    let info = if !is_trans(tr) {
        1
    } else if m < 0 {
        2
    } else if n < 0 {
        3
    } else if lda < m.max(1) {
        6
    } else if incx == 0 {
        8
    } else if incy == 0 {
        11
    } else {
        0
    };
    if info != 0 {
        return xerbla::<T>("GEMV", info);
    }
    if m == 0 || n == 0 || (alpha == T::zero() && beta == T::one()) {
        return;
    }
    let (m, n, lda) = (m as usize, n as usize, lda as usize);
    let t = tr != b'N';
    let (lenx, leny) = if t { (m, n) } else { (n, m) };

    // SAFETY: y has 1 + (leny - 1) * |incy| elements and is written only here.
    let y = unsafe { slice_mut(y, vec_len(leny, incy)) };
    let mut yv = col_mut(y, leny, incy);
    scale(yv.rb_mut(), beta);
    if alpha == T::zero() {
        return;
    }
    // SAFETY: A is lda x n (lda >= m); x has 1 + (lenx - 1) * |incx| elements.
    let (a, x) = unsafe { (slice(a, mat_len(m, n, lda)), slice(x, vec_len(lenx, incx))) };
    let opa = op(mat(a, m, n, lda), t);
    matmul(yv, Accum::Add, opa, col(x, lenx, incx), alpha, Par::Seq);
}

/// `y = alpha * A * x + beta * y` for symmetric `A`, of which only the
/// `uplo` triangle is read.
///
/// # Safety
/// Fortran `?SYMV` contract: all pointers valid for the documented array
/// sizes, `y` not aliasing `A` or `x`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn symv<T: Real>(
    uplo: *const c_char,
    n: *const i32,
    alpha: *const T,
    a: *const T,
    lda: *const i32,
    x: *const T,
    incx: *const i32,
    beta: *const T,
    y: *mut T,
    incy: *const i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (ul, n, lda, incx, incy, alpha, beta) = unsafe {
        (
            read_char(uplo),
            read(n),
            read(lda),
            read(incx),
            read(incy),
            read(alpha),
            read(beta),
        )
    };
    let info = if !is_uplo(ul) {
        1
    } else if n < 0 {
        2
    } else if lda < n.max(1) {
        5
    } else if incx == 0 {
        7
    } else if incy == 0 {
        10
    } else {
        0
    };
    if info != 0 {
        return xerbla::<T>("SYMV", info);
    }
    if n == 0 || (alpha == T::zero() && beta == T::one()) {
        return;
    }
    let (n, lda) = (n as usize, lda as usize);

    // SAFETY: y has 1 + (n - 1) * |incy| elements and is written only here.
    let y = unsafe { slice_mut(y, vec_len(n, incy)) };
    let mut yv = col_mut(y, n, incy);
    scale(yv.rb_mut(), beta);
    if alpha == T::zero() {
        return;
    }
    // SAFETY: A is lda x n (lda >= n); x has 1 + (n - 1) * |incx| elements.
    let (a, x) = unsafe { (slice(a, mat_len(n, n, lda)), slice(x, vec_len(n, incx))) };
    // `low` holds the referenced triangle as a lower triangle; the symmetric
    // matrix is tril(low) + stril(low)^T.
    let low = op(mat(a, n, n, lda), ul == b'U');
    let xv = col(x, n, incx);
    let rect = BlockStructure::Rectangular;
    triangular::matmul(
        yv.rb_mut(),
        rect,
        Accum::Add,
        low,
        BlockStructure::TriangularLower,
        xv,
        rect,
        alpha,
        Par::Seq,
    );
    triangular::matmul(
        yv,
        rect,
        Accum::Add,
        low.transpose(),
        BlockStructure::StrictTriangularUpper,
        xv,
        rect,
        alpha,
        Par::Seq,
    );
}

fn dst_structure(lower: bool) -> BlockStructure {
    if lower {
        BlockStructure::TriangularLower
    } else {
        BlockStructure::TriangularUpper
    }
}

/// `C = alpha * op(A) * op(A)^T + beta * C` on the `uplo` triangle of `C`
/// (`op(A)` is `A` for `'N'`, `A^T` for `'T'`/`'C'`).
///
/// # Safety
/// Fortran `?SYRK` contract: all pointers valid for the documented array
/// sizes, `C` not aliasing `A`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn syrk<T: Real>(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const T,
    a: *const T,
    lda: *const i32,
    beta: *const T,
    c: *mut T,
    ldc: *const i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (ul, tr, n, k, lda, ldc, alpha, beta) = unsafe {
        (
            read_char(uplo),
            read_char(trans),
            read(n),
            read(k),
            read(lda),
            read(ldc),
            read(alpha),
            read(beta),
        )
    };
    let t = tr != b'N';
    let nrowa = if t { k } else { n };
    let info = if !is_uplo(ul) {
        1
    } else if !is_trans(tr) {
        2
    } else if n < 0 {
        3
    } else if k < 0 {
        4
    } else if lda < nrowa.max(1) {
        7
    } else if ldc < n.max(1) {
        10
    } else {
        0
    };
    if info != 0 {
        return xerbla::<T>("SYRK", info);
    }
    if n == 0 || ((alpha == T::zero() || k == 0) && beta == T::one()) {
        return;
    }
    let (n, k, lda, ldc) = (n as usize, k as usize, lda as usize, ldc as usize);
    let lower = ul == b'L';

    // SAFETY: C is ldc x n (ldc >= n), written only here.
    let c = unsafe { slice_mut(c, mat_len(n, n, ldc)) };
    let mut cm = mat_mut(c, n, n, ldc);
    scale_triangle(cm.rb_mut(), lower, beta);
    if alpha == T::zero() || k == 0 {
        return;
    }
    let (ra, ca) = if t { (k, n) } else { (n, k) };
    // SAFETY: A is lda x ca (leading dimension checked).
    let a = unsafe { slice(a, mat_len(ra, ca, lda)) };
    let opa = op(mat(a, ra, ca, lda), t);
    let rect = BlockStructure::Rectangular;
    triangular::matmul(
        cm,
        dst_structure(lower),
        Accum::Add,
        opa,
        rect,
        opa.transpose(),
        rect,
        alpha,
        Par::Seq,
    );
}

/// `C = alpha * (op(A) * op(B)^T + op(B) * op(A)^T) + beta * C` on the
/// `uplo` triangle of `C`.
///
/// # Safety
/// Fortran `?SYR2K` contract: all pointers valid for the documented array
/// sizes, `C` not aliasing `A` or `B`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn syr2k<T: Real>(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const T,
    a: *const T,
    lda: *const i32,
    b: *const T,
    ldb: *const i32,
    beta: *const T,
    c: *mut T,
    ldc: *const i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (ul, tr, n, k, lda, ldb, ldc, alpha, beta) = unsafe {
        (
            read_char(uplo),
            read_char(trans),
            read(n),
            read(k),
            read(lda),
            read(ldb),
            read(ldc),
            read(alpha),
            read(beta),
        )
    };
    let t = tr != b'N';
    let nrow = if t { k } else { n };
    let info = if !is_uplo(ul) {
        1
    } else if !is_trans(tr) {
        2
    } else if n < 0 {
        3
    } else if k < 0 {
        4
    } else if lda < nrow.max(1) {
        7
    } else if ldb < nrow.max(1) {
        9
    } else if ldc < n.max(1) {
        12
    } else {
        0
    };
    if info != 0 {
        return xerbla::<T>("SYR2K", info);
    }
    if n == 0 || ((alpha == T::zero() || k == 0) && beta == T::one()) {
        return;
    }
    let (n, k) = (n as usize, k as usize);
    let (lda, ldb, ldc) = (lda as usize, ldb as usize, ldc as usize);
    let lower = ul == b'L';

    // SAFETY: C is ldc x n (ldc >= n), written only here.
    let c = unsafe { slice_mut(c, mat_len(n, n, ldc)) };
    let mut cm = mat_mut(c, n, n, ldc);
    scale_triangle(cm.rb_mut(), lower, beta);
    if alpha == T::zero() || k == 0 {
        return;
    }
    let (r, cols) = if t { (k, n) } else { (n, k) };
    // SAFETY: A is lda x cols and B is ldb x cols (leading dimensions checked).
    let (a, b) = unsafe {
        (
            slice(a, mat_len(r, cols, lda)),
            slice(b, mat_len(r, cols, ldb)),
        )
    };
    let opa = op(mat(a, r, cols, lda), t);
    let opb = op(mat(b, r, cols, ldb), t);
    let rect = BlockStructure::Rectangular;
    let structure = dst_structure(lower);
    for (l, r) in [(opa, opb), (opb, opa)] {
        triangular::matmul(
            cm.rb_mut(),
            structure,
            Accum::Add,
            l,
            rect,
            r.transpose(),
            rect,
            alpha,
            Par::Seq,
        );
    }
}

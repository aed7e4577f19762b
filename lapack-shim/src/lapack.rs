//! LAPACK drivers: `?potrf`, `?potrs`, `?gesv`, `?syevr`, `?gesdd`, `?gesvd`.
//!
//! As in `blas.rs`, each routine validates its scalar arguments first (the
//! error code is `-i` for the `i`-th argument, as in reference LAPACK) and
//! only then creates slices over the caller's buffers, sized from the
//! validated dimensions.

use crate::util::{
    lapack_error, mat, mat_len, mat_mut, read, read_char, slice, slice_mut, write, Real,
};
use core::ffi::c_char;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::cholesky::llt::factor::{LltError, LltRegularization};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
use faer::linalg::svd::{svd, svd_scratch, ComputeSvdVectors};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_unit_lower_triangular_in_place,
    solve_upper_triangular_in_place,
};
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Col, Mat, MatMut, MatRef, Par};

fn is_uplo(c: u8) -> bool {
    matches!(c, b'U' | b'L')
}

/// The Cholesky factor's storage seen as a lower triangle: `A` itself for
/// `'L'` (`A = L L^T`), `A^T` for `'U'` (`A = U^T U`, so `L = U^T`).
fn as_lower<T>(a: MatRef<'_, T>, uplo: u8) -> MatRef<'_, T> {
    if uplo == b'U' {
        a.transpose()
    } else {
        a
    }
}

fn stack_buffer(req: StackReq) -> MemBuffer {
    MemBuffer::new(req)
}

/// Cholesky factorization of a symmetric positive definite matrix.
///
/// # Safety
/// Fortran `?POTRF` contract: all pointers valid for the documented sizes.
pub(crate) unsafe fn potrf<T: Real>(
    uplo: *const c_char,
    n: *const i32,
    a: *mut T,
    lda: *const i32,
    info: *mut i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (ul, n, lda) = unsafe { (read_char(uplo), read(n), read(lda)) };
    let code = if !is_uplo(ul) {
        lapack_error::<T>("POTRF", 1)
    } else if n < 0 {
        lapack_error::<T>("POTRF", 2)
    } else if lda < n.max(1) {
        lapack_error::<T>("POTRF", 4)
    } else if n == 0 {
        0
    } else {
        let (n, lda) = (n as usize, lda as usize);
        // SAFETY: A is lda x n (lda >= n), not aliased by the other arguments.
        let a = unsafe { slice_mut(a, mat_len(n, n, lda)) };
        let am = mat_mut(a, n, n, lda);
        let mut low = if ul == b'U' { am.transpose_mut() } else { am };
        // faer factors the lower triangle of its argument but may use the
        // strictly upper one as scratch, which LAPACK must leave untouched:
        // work on a copy of the referenced triangle.
        let mut l = Mat::<T>::zeros(n, n);
        l.copy_from_triangular_lower(low.rb());
        let mut mem = stack_buffer(cholesky_in_place_scratch::<T>(
            n,
            Par::Seq,
            Default::default(),
        ));
        let code = match cholesky_in_place(
            l.as_mut(),
            LltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        ) {
            Ok(_) => 0,
            // The leading minor of order index + 1 is not positive definite.
            Err(LltError::NonPositivePivot { index }) => index as i32 + 1,
        };
        // The factor (partial, on failure) goes back into the triangle.
        for j in 0..n {
            for i in j..n {
                low[(i, j)] = l[(i, j)];
            }
        }
        code
    };
    // SAFETY: info is a writable output scalar.
    unsafe { write(info, code) }
}

/// Solves `A X = B` with the Cholesky factor computed by `?potrf`.
///
/// # Safety
/// Fortran `?POTRS` contract: all pointers valid for the documented sizes.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn potrs<T: Real>(
    uplo: *const c_char,
    n: *const i32,
    nrhs: *const i32,
    a: *const T,
    lda: *const i32,
    b: *mut T,
    ldb: *const i32,
    info: *mut i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (ul, n, nrhs, lda, ldb) =
        unsafe { (read_char(uplo), read(n), read(nrhs), read(lda), read(ldb)) };
    let code = if !is_uplo(ul) {
        lapack_error::<T>("POTRS", 1)
    } else if n < 0 {
        lapack_error::<T>("POTRS", 2)
    } else if nrhs < 0 {
        lapack_error::<T>("POTRS", 3)
    } else if lda < n.max(1) {
        lapack_error::<T>("POTRS", 5)
    } else if ldb < n.max(1) {
        lapack_error::<T>("POTRS", 7)
    } else {
        let (n, nrhs, lda, ldb) = (n as usize, nrhs as usize, lda as usize, ldb as usize);
        if n > 0 && nrhs > 0 {
            // SAFETY: A is lda x n and B is ldb x nrhs (leading dimensions
            // checked); B does not alias A.
            let (a, b) = unsafe {
                (
                    slice(a, mat_len(n, n, lda)),
                    slice_mut(b, mat_len(n, nrhs, ldb)),
                )
            };
            let low = as_lower(mat(a, n, n, lda), ul);
            let mut bm = mat_mut(b, n, nrhs, ldb);
            // A = L L^T: solve L Y = B, then L^T X = Y.
            solve_lower_triangular_in_place(low, bm.rb_mut(), Par::Seq);
            solve_upper_triangular_in_place(low.transpose(), bm, Par::Seq);
        }
        0
    };
    // SAFETY: info is a writable output scalar.
    unsafe { write(info, code) }
}

/// Unblocked LU with partial pivoting exactly as LAPACK's `?GETF2`: used
/// for singular matrices, where faer's LU would divide by the zero pivot.
/// Returns LAPACK's `info` (first zero pivot, 1-based, or 0).
fn getf2<T: Real>(mut a: MatMut<'_, T>, ipiv: &mut [i32]) -> i32 {
    let n = a.nrows();
    let mut info = 0;
    for j in 0..n {
        let mut p = j;
        for i in j + 1..n {
            if a[(i, j)].abs_val() > a[(p, j)].abs_val() {
                p = i;
            }
        }
        ipiv[j] = p as i32 + 1;
        if a[(p, j)] != T::zero() {
            if p != j {
                for c in 0..n {
                    let tmp = a[(j, c)];
                    a[(j, c)] = a[(p, c)];
                    a[(p, c)] = tmp;
                }
            }
            let d = a[(j, j)];
            for i in j + 1..n {
                a[(i, j)] /= d;
            }
        } else if info == 0 {
            info = j as i32 + 1;
        }
        for c in j + 1..n {
            let u = a[(j, c)];
            for i in j + 1..n {
                let l = a[(i, j)];
                a[(i, c)] -= l * u;
            }
        }
    }
    info
}

/// Factors `A = P L U` in place (LAPACK layout: unit `L` below the diagonal,
/// `U` on and above it, `ipiv` the 1-based row interchanges). Returns `info`.
fn getrf_square<T: Real>(mut a: MatMut<'_, T>, ipiv: &mut [i32]) -> i32 {
    let n = a.nrows();
    let original = a.to_owned();
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let mut mem = stack_buffer(lu_in_place_scratch::<usize, T>(
        n,
        n,
        Par::Seq,
        Default::default(),
    ));
    lu_in_place(
        a.rb_mut(),
        &mut perm,
        &mut perm_inv,
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    );
    if (0..n).any(|i| a[(i, i)] == T::zero()) {
        // Exactly singular: redo with LAPACK's own algorithm so that the
        // returned factors are the finite ones LAPACK returns.
        a.copy_from(&original);
        return getf2(a, ipiv);
    }
    // faer returns the permutation (row i of L U is row perm[i] of A), built
    // from the interchanges (i, j >= i); recover them in order.
    let mut at: Vec<usize> = (0..n).collect(); // original row now at position p
    let mut pos: Vec<usize> = (0..n).collect(); // position of original row r
    for i in 0..n {
        let j = pos[perm[i]];
        ipiv[i] = j as i32 + 1;
        at.swap(i, j);
        pos[at[i]] = i;
        pos[at[j]] = j;
    }
    0
}

/// Solves `A X = B` by LU factorization with partial pivoting.
///
/// # Safety
/// Fortran `?GESV` contract: all pointers valid for the documented sizes.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gesv<T: Real>(
    n: *const i32,
    nrhs: *const i32,
    a: *mut T,
    lda: *const i32,
    ipiv: *mut i32,
    b: *mut T,
    ldb: *const i32,
    info: *mut i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (n, nrhs, lda, ldb) = unsafe { (read(n), read(nrhs), read(lda), read(ldb)) };
    let code = if n < 0 {
        lapack_error::<T>("GESV", 1)
    } else if nrhs < 0 {
        lapack_error::<T>("GESV", 2)
    } else if lda < n.max(1) {
        lapack_error::<T>("GESV", 4)
    } else if ldb < n.max(1) {
        lapack_error::<T>("GESV", 7)
    } else if n == 0 {
        0
    } else {
        let (n, nrhs, lda, ldb) = (n as usize, nrhs as usize, lda as usize, ldb as usize);
        // SAFETY: A is lda x n, ipiv has n entries, B is ldb x nrhs; the
        // three arrays are distinct.
        let (a, ipiv, b) = unsafe {
            (
                slice_mut(a, mat_len(n, n, lda)),
                slice_mut(ipiv, n),
                slice_mut(b, mat_len(n, nrhs, ldb)),
            )
        };
        let mut am = mat_mut(a, n, n, lda);
        let code = getrf_square(am.rb_mut(), ipiv);
        if code == 0 && nrhs > 0 {
            let mut bm = mat_mut(b, n, nrhs, ldb);
            for (i, &p) in ipiv.iter().enumerate() {
                let p = p as usize - 1;
                if p != i {
                    for c in 0..nrhs {
                        let tmp = bm[(i, c)];
                        bm[(i, c)] = bm[(p, c)];
                        bm[(p, c)] = tmp;
                    }
                }
            }
            let lu = am.rb();
            solve_unit_lower_triangular_in_place(lu, bm.rb_mut(), Par::Seq);
            solve_upper_triangular_in_place(lu, bm, Par::Seq);
        }
        code
    };
    // SAFETY: info is a writable output scalar.
    unsafe { write(info, code) }
}

/// Selected eigenvalues (and optionally eigenvectors) of a symmetric matrix.
///
/// # Safety
/// Fortran `?SYEVR` contract: all pointers valid for the documented sizes
/// (`Z` needs `max(1, M)` columns, so `N` columns for `RANGE = 'V'`).
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn syevr<T: Real>(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const i32,
    a: *mut T,
    lda: *const i32,
    vl: *const T,
    vu: *const T,
    il: *const i32,
    iu: *const i32,
    _abstol: *const T,
    m: *mut i32,
    w: *mut T,
    z: *mut T,
    ldz: *const i32,
    isuppz: *mut i32,
    work: *mut T,
    lwork: *const i32,
    iwork: *mut i32,
    liwork: *const i32,
    info: *mut i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    // vl/vu and il/iu are only read when RANGE selects them.
    let (jz, rg, ul, n, lda, ldz, lwork, liwork) = unsafe {
        (
            read_char(jobz),
            read_char(range),
            read_char(uplo),
            read(n),
            read(lda),
            read(ldz),
            read(lwork),
            read(liwork),
        )
    };
    let wantz = jz == b'V';
    let lquery = lwork == -1 || liwork == -1;
    let (mut lo, mut hi) = (T::zero(), T::zero());
    let (mut ilo, mut ihi) = (0, 0);
    let mut code = 0;
    if !matches!(jz, b'V' | b'N') {
        code = 1;
    } else if !matches!(rg, b'A' | b'V' | b'I') {
        code = 2;
    } else if !is_uplo(ul) {
        code = 3;
    } else if n < 0 {
        code = 4;
    } else if lda < n.max(1) {
        code = 6;
    } else if rg == b'V' {
        // SAFETY: read only for RANGE = 'V'.
        (lo, hi) = unsafe { (read(vl), read(vu)) };
        if n > 0 && hi <= lo {
            code = 8;
        }
    } else if rg == b'I' {
        // SAFETY: read only for RANGE = 'I'.
        (ilo, ihi) = unsafe { (read(il), read(iu)) };
        if ilo < 1 || ilo > n.max(1) {
            code = 9;
        } else if ihi < n.min(ilo) || ihi > n {
            code = 10;
        }
    }
    if code == 0 {
        if ldz < 1 || (wantz && ldz < n) {
            code = 15;
        } else if lwork < 1 && !lquery {
            code = 18;
        } else if liwork < 1 && !lquery {
            code = 20;
        }
    }
    if code != 0 {
        // SAFETY: info is a writable output scalar.
        return unsafe { write(info, lapack_error::<T>("SYEVR", code)) };
    }
    // Workspace answer (also on normal exit, as LAPACK does): no workspace
    // is needed. SAFETY: work and iwork have at least one element (lwork,
    // liwork >= 1, or a query, which also requires one element).
    unsafe {
        write(work, T::one());
        write(iwork, 1);
    }
    if lquery {
        // SAFETY: info is a writable output scalar.
        return unsafe { write(info, 0) };
    }
    let n = n as usize;
    if n == 0 {
        // SAFETY: m and info are writable output scalars.
        return unsafe {
            write(m, 0);
            write(info, 0);
        };
    }
    let lda = lda as usize;
    // SAFETY: A is lda x n (lda >= n); it is only read.
    let a = unsafe { slice(a.cast_const(), mat_len(n, n, lda)) };
    let low = as_lower(mat(a, n, n, lda), ul);

    let compute = if wantz {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let mut s = Col::<T>::zeros(n);
    let mut u = if wantz {
        Mat::<T>::zeros(n, n)
    } else {
        Mat::<T>::zeros(0, 0)
    };
    let mut mem = stack_buffer(self_adjoint_evd_scratch::<T>(
        n,
        compute,
        Par::Seq,
        Default::default(),
    ));
    let result = self_adjoint_evd(
        low,
        s.as_diagonal_mut(),
        wantz.then(|| u.as_mut()),
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    );
    if result.is_err() {
        // SAFETY: m and info are writable output scalars.
        return unsafe {
            write(m, 0);
            write(info, 1);
        };
    }
    // Ascending order (faer already sorts; a stable sort keeps it robust).
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| {
        s[i].partial_cmp(&s[j])
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    let selected: Vec<usize> = match rg {
        b'A' => order,
        b'I' => order[ilo as usize - 1..ihi as usize].to_vec(),
        // Half-open interval (vl, vu].
        _ => order
            .into_iter()
            .filter(|&i| lo < s[i] && s[i] <= hi)
            .collect(),
    };
    let count = selected.len();
    // SAFETY: W has n >= count elements, distinct from the other arrays.
    let w = unsafe { slice_mut(w, count) };
    for (wk, &i) in w.iter_mut().zip(&selected) {
        *wk = s[i];
    }
    if wantz && count > 0 {
        let ldz = ldz as usize;
        // SAFETY: Z is ldz x max(1, M) (ldz >= n) and ISUPPZ has
        // 2 * max(1, M) elements; both distinct from the other arrays.
        let (z, isuppz) = unsafe {
            (
                slice_mut(z, mat_len(n, count, ldz)),
                slice_mut(isuppz, 2 * count),
            )
        };
        let mut zm = mat_mut(z, n, count, ldz);
        for (k, &i) in selected.iter().enumerate() {
            let mut first = 0;
            let mut last = 0;
            for r in 0..n {
                let v = u[(r, i)];
                zm[(r, k)] = v;
                if v != T::zero() {
                    if first == 0 {
                        first = r as i32 + 1;
                    }
                    last = r as i32 + 1;
                }
            }
            isuppz[2 * k] = first;
            isuppz[2 * k + 1] = last;
        }
    }
    // SAFETY: m and info are writable output scalars.
    unsafe {
        write(m, count as i32);
        write(info, 0);
    }
}

/// Which singular vectors a job character asks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Job {
    /// `'A'`: all of them.
    All,
    /// `'S'`: the first `min(m, n)`.
    Thin,
    /// `'O'`: the first `min(m, n)`, written over `A`.
    Over,
    /// `'N'`: none.
    None,
}

impl Job {
    fn parse(c: u8) -> Option<Job> {
        match c {
            b'A' => Some(Job::All),
            b'S' => Some(Job::Thin),
            b'O' => Some(Job::Over),
            b'N' => Some(Job::None),
            _ => None,
        }
    }

    fn compute(self) -> ComputeSvdVectors {
        match self {
            Job::All => ComputeSvdVectors::Full,
            Job::Thin | Job::Over => ComputeSvdVectors::Thin,
            Job::None => ComputeSvdVectors::No,
        }
    }
}

/// Raw output arrays of an SVD driver.
struct SvdOut<T> {
    s: *mut T,
    u: *mut T,
    ldu: usize,
    vt: *mut T,
    ldvt: usize,
}

/// Computes the SVD of the `m x n` matrix in `a` (already validated, both
/// dimensions positive) and writes `S`, `U` and `VT` as the jobs ask.
/// Returns `info`.
///
/// # Safety
/// `a` is `lda x n` with `lda >= m`; `out.s` has `min(m, n)` elements;
/// `out.u` is `ldu x m` for `All` and `ldu x min(m, n)` for `Thin`, with
/// `ldu >= m`; `out.vt` is `ldvt x n` with `ldvt >= n` for `All` and
/// `ldvt >= min(m, n)` for `Thin`. Arrays for `Over`/`None` are not touched.
/// All arrays are distinct.
#[allow(clippy::too_many_arguments)]
unsafe fn svd_driver<T: Real>(
    ju: Job,
    jv: Job,
    m: usize,
    n: usize,
    a: *mut T,
    lda: usize,
    out: SvdOut<T>,
) -> i32 {
    let k = m.min(n);
    // SAFETY: A is lda x n (lda >= m), see the function contract.
    let a = unsafe { slice_mut(a, mat_len(m, n, lda)) };
    let mut s = Col::<T>::zeros(k);
    let ucols = if ju == Job::All { m } else { k };
    let vcols = if jv == Job::All { n } else { k };
    let mut u = Mat::<T>::zeros(m, if ju == Job::None { 0 } else { ucols });
    let mut v = Mat::<T>::zeros(n, if jv == Job::None { 0 } else { vcols });
    let mut mem = stack_buffer(svd_scratch::<T>(
        m,
        n,
        ju.compute(),
        jv.compute(),
        Par::Seq,
        Default::default(),
    ));
    let result = svd(
        mat(a, m, n, lda),
        s.as_diagonal_mut(),
        (ju != Job::None).then(|| u.as_mut()),
        (jv != Job::None).then(|| v.as_mut()),
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    );
    if result.is_err() {
        return 1;
    }
    // SAFETY: S has min(m, n) elements.
    let sv = unsafe { slice_mut(out.s, k) };
    for (i, x) in sv.iter_mut().enumerate() {
        *x = s[i];
    }
    match ju {
        Job::None => {}
        // U's first k columns over A's (A is m x n, k <= n).
        Job::Over => mat_mut(a, m, k, lda).copy_from(&u),
        Job::All | Job::Thin => {
            // SAFETY: U is ldu x ucols with ldu >= m (function contract).
            let us = unsafe { slice_mut(out.u, mat_len(m, ucols, out.ldu)) };
            mat_mut(us, m, ucols, out.ldu).copy_from(&u);
        }
    }
    match jv {
        Job::None => {}
        // V^T's first k rows over A's (A is m x n, k <= m).
        Job::Over => mat_mut(a, k, n, lda).copy_from(v.transpose()),
        Job::All | Job::Thin => {
            // SAFETY: VT is ldvt x n with ldvt >= vcols (function contract).
            let vts = unsafe { slice_mut(out.vt, mat_len(vcols, n, out.ldvt)) };
            mat_mut(vts, vcols, n, out.ldvt).copy_from(v.transpose());
        }
    }
    0
}

/// SVD by the QR method: `A = U * diag(S) * VT`.
///
/// `JOBU`/`JOBVT` accept `'A'`, `'S'`, `'O'` (not both) and `'N'`.
///
/// # Safety
/// Fortran `?GESVD` contract: all pointers valid for the documented sizes.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gesvd<T: Real>(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut T,
    lda: *const i32,
    s: *mut T,
    u: *mut T,
    ldu: *const i32,
    vt: *mut T,
    ldvt: *const i32,
    work: *mut T,
    lwork: *const i32,
    info: *mut i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (cu, cv, m, n, lda, ldu, ldvt, lwork) = unsafe {
        (
            read_char(jobu),
            read_char(jobvt),
            read(m),
            read(n),
            read(lda),
            read(ldu),
            read(ldvt),
            read(lwork),
        )
    };
    let (ju, jv) = (Job::parse(cu), Job::parse(cv));
    let minmn = m.min(n);
    let code = match (ju, jv) {
        (None, _) => 1,
        (_, None) => 2,
        (Some(Job::Over), Some(Job::Over)) => 2,
        (Some(ju), Some(jv)) => {
            if m < 0 {
                3
            } else if n < 0 {
                4
            } else if lda < m.max(1) {
                6
            } else if ldu < 1 || (matches!(ju, Job::All | Job::Thin) && ldu < m) {
                9
            } else if ldvt < 1 || (jv == Job::All && ldvt < n) || (jv == Job::Thin && ldvt < minmn)
            {
                11
            } else if lwork < 1 && lwork != -1 {
                13
            } else {
                0
            }
        }
    };
    if code != 0 {
        // SAFETY: info is a writable output scalar.
        return unsafe { write(info, lapack_error::<T>("GESVD", code)) };
    }
    // SAFETY: work has at least one element (lwork >= 1 or a query).
    unsafe { write(work, T::one()) };
    let code = if lwork == -1 || m == 0 || n == 0 {
        0
    } else {
        let out = SvdOut {
            s,
            u,
            ldu: ldu as usize,
            vt,
            ldvt: ldvt as usize,
        };
        // SAFETY: the dimensions were validated above as LAPACK requires.
        unsafe {
            svd_driver(
                ju.unwrap(),
                jv.unwrap(),
                m as usize,
                n as usize,
                a,
                lda as usize,
                out,
            )
        }
    };
    // SAFETY: info is a writable output scalar.
    unsafe { write(info, code) }
}

/// SVD by divide and conquer: `A = U * diag(S) * VT`.
///
/// `JOBZ` accepts `'A'`, `'S'`, `'O'` and `'N'`. `IWORK` is not used.
///
/// # Safety
/// Fortran `?GESDD` contract: all pointers valid for the documented sizes.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn gesdd<T: Real>(
    jobz: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut T,
    lda: *const i32,
    s: *mut T,
    u: *mut T,
    ldu: *const i32,
    vt: *mut T,
    ldvt: *const i32,
    work: *mut T,
    lwork: *const i32,
    _iwork: *mut i32,
    info: *mut i32,
) {
    // SAFETY: scalar arguments are passed by reference and must be readable.
    let (cz, m, n, lda, ldu, ldvt, lwork) = unsafe {
        (
            read_char(jobz),
            read(m),
            read(n),
            read(lda),
            read(ldu),
            read(ldvt),
            read(lwork),
        )
    };
    let jz = Job::parse(cz);
    let minmn = m.min(n);
    let code = match jz {
        None => 1,
        Some(jz) => {
            let over = jz == Job::Over;
            if m < 0 {
                2
            } else if n < 0 {
                3
            } else if lda < m.max(1) {
                5
            } else if ldu < 1
                || (matches!(jz, Job::All | Job::Thin) && ldu < m)
                || (over && m < n && ldu < m)
            {
                8
            } else if ldvt < 1
                || (jz == Job::All && ldvt < n)
                || (jz == Job::Thin && ldvt < minmn)
                || (over && m >= n && ldvt < n)
            {
                10
            } else if lwork < 1 && lwork != -1 {
                12
            } else {
                0
            }
        }
    };
    if code != 0 {
        // SAFETY: info is a writable output scalar.
        return unsafe { write(info, lapack_error::<T>("GESDD", code)) };
    }
    // SAFETY: work has at least one element (lwork >= 1 or a query).
    unsafe { write(work, T::one()) };
    let code = if lwork == -1 || m == 0 || n == 0 {
        0
    } else {
        let jz = jz.unwrap();
        // JOBZ = 'O': the larger of U (m >= n) or VT (m < n) overwrites A,
        // the other factor is returned in full (it is square).
        let (ju, jv) = match jz {
            Job::Over if m >= n => (Job::Over, Job::All),
            Job::Over => (Job::All, Job::Over),
            jz => (jz, jz),
        };
        let out = SvdOut {
            s,
            u,
            ldu: ldu as usize,
            vt,
            ldvt: ldvt as usize,
        };
        // SAFETY: the dimensions were validated above as LAPACK requires.
        unsafe { svd_driver(ju, jv, m as usize, n as usize, a, lda as usize, out) }
    };
    // SAFETY: info is a writable output scalar.
    unsafe { write(info, code) }
}

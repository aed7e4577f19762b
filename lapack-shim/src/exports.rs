//! The exported Fortran symbols, with the exact `blas-sys`/`lapack-sys`
//! signatures, generated for `f32` (`s` prefix) and `f64` (`d` prefix).
//!
//! Each symbol forwards to the generic implementation in `blas.rs` or
//! `lapack.rs`, whose contract is exactly the routine's Fortran contract.

use crate::blas::{gemm, gemv, symv, syr2k, syrk};
use crate::lapack::{gesdd, gesv, gesvd, potrf, potrs, syevr};
use core::ffi::c_char;

macro_rules! export {
    ($(
        $(#[$doc:meta])*
        $imp:ident => $single:ident, $double:ident ($($arg:ident: $ty:ty),* $(,)?);
    )*) => {
        /// Single precision (`f32`) symbols.
        pub mod single {
            use super::*;
            type R = f32;
            $(export!(@one $(#[$doc])* $imp, $single, ($($arg: $ty),*));)*
        }
        /// Double precision (`f64`) symbols.
        pub mod double {
            use super::*;
            type R = f64;
            $(export!(@one $(#[$doc])* $imp, $double, ($($arg: $ty),*));)*
        }
    };
    (@one $(#[$doc:meta])* $imp:ident, $name:ident, ($($arg:ident: $ty:ty),*)) => {
        $(#[$doc])*
        ///
        /// # Safety
        ///
        /// Fortran calling convention: every argument is a pointer, valid
        /// for the array sizes the routine documents for the given
        /// dimensions (arrays that the arguments say are not referenced may
        /// be dangling), and arrays the routine writes do not alias any
        /// other argument.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) {
            // SAFETY: the caller's Fortran contract is the implementation's.
            unsafe { $imp::<R>($($arg),*) }
        }
    };
}

export! {
    /// `C = alpha * op(A) * op(B) + beta * C` (BLAS `?GEMM`).
    gemm => sgemm_, dgemm_(
        transa: *const c_char, transb: *const c_char, m: *const i32, n: *const i32,
        k: *const i32, alpha: *const R, a: *const R, lda: *const i32, b: *const R,
        ldb: *const i32, beta: *const R, c: *mut R, ldc: *const i32,
    );
    /// `y = alpha * op(A) * x + beta * y` (BLAS `?GEMV`).
    gemv => sgemv_, dgemv_(
        trans: *const c_char, m: *const i32, n: *const i32, alpha: *const R, a: *const R,
        lda: *const i32, x: *const R, incx: *const i32, beta: *const R, y: *mut R,
        incy: *const i32,
    );
    /// `y = alpha * A * x + beta * y`, `A` symmetric (BLAS `?SYMV`).
    symv => ssymv_, dsymv_(
        uplo: *const c_char, n: *const i32, alpha: *const R, a: *const R, lda: *const i32,
        x: *const R, incx: *const i32, beta: *const R, y: *mut R, incy: *const i32,
    );
    /// `C = alpha * op(A) * op(A)^T + beta * C` on one triangle (BLAS `?SYRK`).
    syrk => ssyrk_, dsyrk_(
        uplo: *const c_char, trans: *const c_char, n: *const i32, k: *const i32,
        alpha: *const R, a: *const R, lda: *const i32, beta: *const R, c: *mut R,
        ldc: *const i32,
    );
    /// `C = alpha * (op(A) op(B)^T + op(B) op(A)^T) + beta * C` on one
    /// triangle (BLAS `?SYR2K`).
    syr2k => ssyr2k_, dsyr2k_(
        uplo: *const c_char, trans: *const c_char, n: *const i32, k: *const i32,
        alpha: *const R, a: *const R, lda: *const i32, b: *const R, ldb: *const i32,
        beta: *const R, c: *mut R, ldc: *const i32,
    );
    /// Selected eigenvalues/eigenvectors of a symmetric matrix (LAPACK `?SYEVR`).
    syevr => ssyevr_, dsyevr_(
        jobz: *const c_char, range: *const c_char, uplo: *const c_char, n: *const i32,
        a: *mut R, lda: *const i32, vl: *const R, vu: *const R, il: *const i32,
        iu: *const i32, abstol: *const R, m: *mut i32, w: *mut R, z: *mut R,
        ldz: *const i32, isuppz: *mut i32, work: *mut R, lwork: *const i32,
        iwork: *mut i32, liwork: *const i32, info: *mut i32,
    );
    /// Cholesky factorization (LAPACK `?POTRF`).
    potrf => spotrf_, dpotrf_(
        uplo: *const c_char, n: *const i32, a: *mut R, lda: *const i32, info: *mut i32,
    );
    /// Solve with a Cholesky factor (LAPACK `?POTRS`).
    potrs => spotrs_, dpotrs_(
        uplo: *const c_char, n: *const i32, nrhs: *const i32, a: *const R, lda: *const i32,
        b: *mut R, ldb: *const i32, info: *mut i32,
    );
    /// Singular value decomposition, divide and conquer (LAPACK `?GESDD`).
    gesdd => sgesdd_, dgesdd_(
        jobz: *const c_char, m: *const i32, n: *const i32, a: *mut R, lda: *const i32,
        s: *mut R, u: *mut R, ldu: *const i32, vt: *mut R, ldvt: *const i32,
        work: *mut R, lwork: *const i32, iwork: *mut i32, info: *mut i32,
    );
    /// Singular value decomposition, QR method (LAPACK `?GESVD`).
    gesvd => sgesvd_, dgesvd_(
        jobu: *const c_char, jobvt: *const c_char, m: *const i32, n: *const i32,
        a: *mut R, lda: *const i32, s: *mut R, u: *mut R, ldu: *const i32, vt: *mut R,
        ldvt: *const i32, work: *mut R, lwork: *const i32, info: *mut i32,
    );
    /// General linear solve by LU with partial pivoting (LAPACK `?GESV`).
    gesv => sgesv_, dgesv_(
        n: *const i32, nrhs: *const i32, a: *mut R, lda: *const i32, ipiv: *mut i32,
        b: *mut R, ldb: *const i32, info: *mut i32,
    );
}

pub use double::*;
pub use single::*;

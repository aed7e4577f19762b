//! The BLAS/LAPACK Fortran symbols that `clarabel`'s SDP (PSD cone) support
//! needs, implemented in pure Rust on top of the [`faer`] crate.
//!
//! `clarabel` (with the `sdp` feature) calls BLAS/LAPACK through the
//! `blas`/`lapack` crates, which declare the Fortran symbols (`dsyevr_`,
//! `dgemm_`, ...) through `blas-sys`/`lapack-sys` and expect some other crate
//! (normally `openblas-src`, `netlib-src`, ...) to link a library providing
//! them. This crate is that provider, without any system package: every
//! routine below is exported under its Fortran name with the exact
//! `blas-sys`/`lapack-sys` signature (all arguments by pointer, `i32`
//! integers, `c_char` flags, no hidden string-length arguments), for both
//! `f32` (`s` prefix) and `f64` (`d` prefix):
//!
//! | BLAS | LAPACK |
//! | --- | --- |
//! | `?gemm_` `?gemv_` `?symv_` `?syrk_` `?syr2k_` | `?syevr_` `?potrf_` `?potrs_` `?gesdd_` `?gesvd_` `?gesv_` |
//!
//! # Linking
//!
//! Nothing in a crate that uses `clarabel` refers to this crate by name, so
//! rustc would not link it and the linker would then report the Fortran
//! symbols as undefined. A crate (binary, test or library) that needs the
//! symbols must therefore reference this crate explicitly:
//!
//! ```
//! use lapack_shim as _;
//! ```
//!
//! # Semantics and deviations from reference LAPACK
//!
//! * Column-major storage, leading dimensions, `'N'`/`'T'`/`'C'` transposes
//!   (`'C'` is `'T'` for real data), `'U'`/`'L'` triangles, `alpha`/`beta`
//!   scaling (`beta = 0` means the output is not read), increments (also
//!   negative) and the reference argument checks follow netlib BLAS/LAPACK.
//! * Bad arguments: LAPACK routines return `info = -i` for the `i`-th
//!   argument; BLAS routines (which have no `info`) print the netlib
//!   `xerbla` message to stderr and return without touching their outputs
//!   (OpenBLAS behaves the same way; netlib's `xerbla` would stop the
//!   program).
//! * Workspace: no routine needs the caller's `work`/`iwork` arrays. A
//!   workspace query (`lwork = -1`, or `liwork = -1` for `?syevr`) answers 1
//!   in `work[0]` (and `iwork[0]`); any `lwork >= 1` is accepted.
//!   Temporary storage is allocated internally.
//! * The input matrix `A` of `?syevr`, `?gesdd` and `?gesvd` (documented as
//!   destroyed on exit) is left unchanged, except where a job `'O'` asks for
//!   results to be written into it.
//! * `?syevr` ignores `abstol` (faer computes eigenvalues to full working
//!   accuracy) and fills `isuppz` with the first and last non-zero row of
//!   each computed eigenvector (1-based).
//!
//! # System OpenBLAS
//!
//! With the cargo feature `system-openblas` none of the functions above are
//! compiled; instead the system's OpenBLAS (which provides all of them) is
//! linked through `openblas-src` with its `system` feature (found with
//! pkg-config, else plain `-lopenblas`), for users who have it installed.
//! `faer` is still a (then unused) dependency. The default build needs no
//! system package at all.

#![deny(unsafe_op_in_unsafe_fn)]

#[cfg(not(feature = "system-openblas"))]
mod blas;
#[cfg(not(feature = "system-openblas"))]
mod exports;
#[cfg(not(feature = "system-openblas"))]
mod lapack;
#[cfg(not(feature = "system-openblas"))]
mod util;

#[cfg(not(feature = "system-openblas"))]
pub use exports::*;

// Referencing the crate makes rustc link `libopenblas` (emitted by
// openblas-src's build script) into whatever uses `lapack_shim`.
#[cfg(feature = "system-openblas")]
extern crate openblas_src as _;

//! Shared helpers: the scalar trait, Fortran argument decoding, and the only
//! place where caller buffers are turned into slices.

use core::ffi::c_char;
use faer::{MatMut, MatRef};
use faer_traits::RealField;

/// The two real scalar types of BLAS/LAPACK (`s` = `f32`, `d` = `f64`).
pub(crate) trait Real:
    RealField + Copy + core::fmt::Debug + core::ops::DivAssign + core::ops::SubAssign + 'static
{
    /// Routine name prefix used in error messages.
    const PREFIX: &'static str;
    fn abs_val(self) -> Self;
}

impl Real for f32 {
    const PREFIX: &'static str = "S";
    fn abs_val(self) -> Self {
        self.abs()
    }
}

impl Real for f64 {
    const PREFIX: &'static str = "D";
    fn abs_val(self) -> Self {
        self.abs()
    }
}

/// Reads a Fortran `CHARACTER*1` argument, upper-cased (LAPACK's `LSAME` is
/// case-insensitive).
///
/// # Safety
/// `p` must point to a readable `c_char` (the BLAS calling convention).
pub(crate) unsafe fn read_char(p: *const c_char) -> u8 {
    // SAFETY: guaranteed by the caller.
    (unsafe { *p } as u8).to_ascii_uppercase()
}

/// Reads a scalar argument passed by reference.
///
/// # Safety
/// `p` must point to a readable, initialised `T`.
pub(crate) unsafe fn read<T: Copy>(p: *const T) -> T {
    // SAFETY: guaranteed by the caller.
    unsafe { *p }
}

/// Writes a scalar output argument.
///
/// # Safety
/// `p` must point to a writable `T`.
pub(crate) unsafe fn write<T>(p: *mut T, value: T) {
    // SAFETY: guaranteed by the caller.
    unsafe { p.write(value) }
}

/// Number of elements a column-major `nrows x ncols` matrix with leading
/// dimension `ld` spans (0 for an empty matrix, whose pointer may dangle).
pub(crate) fn mat_len(nrows: usize, ncols: usize, ld: usize) -> usize {
    if nrows == 0 || ncols == 0 {
        0
    } else {
        ld * (ncols - 1) + nrows
    }
}

/// Number of elements a strided vector of `len` elements spans.
pub(crate) fn vec_len(len: usize, inc: i32) -> usize {
    if len == 0 {
        0
    } else {
        1 + (len - 1) * inc.unsigned_abs() as usize
    }
}

/// Views `len` elements of a caller buffer.
///
/// # Safety
/// If `len > 0`, `p` must be valid for reads of `len` elements, and not be
/// written through any other pointer while the slice lives (Fortran
/// forbids aliasing of arguments that a routine modifies).
pub(crate) unsafe fn slice<'a, T>(p: *const T, len: usize) -> &'a [T] {
    if len == 0 {
        // The pointer of an empty array may be null or dangling.
        &[]
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { core::slice::from_raw_parts(p, len) }
    }
}

/// Mutable version of [`slice`].
///
/// # Safety
/// If `len > 0`, `p` must be valid for reads and writes of `len` elements
/// and not be accessed through any other pointer while the slice lives.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, len: usize) -> &'a mut [T] {
    if len == 0 {
        &mut []
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { core::slice::from_raw_parts_mut(p, len) }
    }
}

/// Column-major matrix view of a slice.
pub(crate) fn mat<T>(s: &[T], nrows: usize, ncols: usize, ld: usize) -> MatRef<'_, T> {
    MatRef::from_column_major_slice_with_stride(s, nrows, ncols, ld)
}

/// Mutable column-major matrix view of a slice.
pub(crate) fn mat_mut<T>(s: &mut [T], nrows: usize, ncols: usize, ld: usize) -> MatMut<'_, T> {
    MatMut::from_column_major_slice_with_stride_mut(s, nrows, ncols, ld)
}

/// A strided BLAS vector as an `len x 1` matrix. For a negative increment
/// BLAS stores element `i` at `(len - 1 - i) * |inc|`.
pub(crate) fn col<T>(s: &[T], len: usize, inc: i32) -> MatRef<'_, T> {
    let v = mat(s, 1, len, inc.unsigned_abs() as usize).transpose();
    if inc < 0 {
        v.reverse_rows()
    } else {
        v
    }
}

/// Mutable version of [`col`].
pub(crate) fn col_mut<T>(s: &mut [T], len: usize, inc: i32) -> MatMut<'_, T> {
    let v = mat_mut(s, 1, len, inc.unsigned_abs() as usize).transpose_mut();
    if inc < 0 {
        v.reverse_rows_mut()
    } else {
        v
    }
}

/// `x <- beta * x` on the whole matrix; `beta = 0` overwrites with zeros
/// without reading (so NaN/Inf in `x` are cleared, as in reference BLAS).
pub(crate) fn scale<T: Real>(mut x: MatMut<'_, T>, beta: T) {
    if beta == T::one() {
        return;
    }
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            let v = &mut x[(i, j)];
            *v = if beta == T::zero() {
                T::zero()
            } else {
                beta * *v
            };
        }
    }
}

/// `x <- beta * x` on the lower (`lower`) or upper triangle of a square
/// matrix, diagonal included; the other triangle is not touched.
pub(crate) fn scale_triangle<T: Real>(mut x: MatMut<'_, T>, lower: bool, beta: T) {
    if beta == T::one() {
        return;
    }
    let n = x.nrows();
    for j in 0..n {
        let rows = if lower { j..n } else { 0..j + 1 };
        for i in rows {
            let v = &mut x[(i, j)];
            *v = if beta == T::zero() {
                T::zero()
            } else {
                beta * *v
            };
        }
    }
}

/// Reports an illegal argument like netlib's `XERBLA`, but returns instead
/// of stopping the program (as OpenBLAS does).
pub(crate) fn xerbla<T: Real>(routine: &str, param: i32) {
    eprintln!(
        " ** On entry to {}{} parameter number {} had an illegal value",
        T::PREFIX,
        routine,
        param
    );
}

/// Reports an illegal argument of a LAPACK routine and returns `-param`,
/// the value to store in `info`.
pub(crate) fn lapack_error<T: Real>(routine: &str, param: i32) -> i32 {
    xerbla::<T>(routine, param);
    -param
}

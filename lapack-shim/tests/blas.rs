//! Level 2/3 BLAS against naive definitions, for f32 and f64, every
//! transpose/uplo variant, padded leading dimensions, positive and negative
//! increments, the alpha/beta special cases and bad arguments.

// Naive index loops are the reference definitions.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

mod common;

use common::*;
use lapack_shim as _;

const TRANS: [u8; 3] = [b'N', b'T', b'C'];
const UPLO: [u8; 2] = [b'U', b'L'];
const ALPHAS: [f64; 3] = [1.0, -0.75, 0.0];
const BETAS: [f64; 3] = [0.0, 1.0, 0.5];

/// Output storage: random logical entries (NaN when `beta = 0`, which must
/// not be read), SENTINEL padding.
fn output<T: Real>(rng: &mut rand::rngs::StdRng, r: usize, c: usize, beta: f64) -> Dense<T> {
    let mut m = Dense::<T>::random(rng, r, c, r + 2, SENTINEL);
    if beta == 0.0 {
        for j in 0..c {
            for i in 0..r {
                m.set(i, j, f64::NAN);
            }
        }
    }
    m
}

/// `beta * c0` with `beta = 0` giving 0 whatever `c0` holds.
fn scaled(beta: f64, c0: f64) -> f64 {
    if beta == 0.0 {
        0.0
    } else {
        beta * c0
    }
}

fn check_gemm<T: Real>() {
    let mut rng = rng(1);
    let shapes = [
        (3, 4, 5),
        (1, 1, 1),
        (5, 2, 3),
        (4, 4, 1),
        (0, 3, 2),
        (3, 0, 2),
        (3, 2, 0),
    ];
    let mut cases = 0;
    for &(m, n, k) in &shapes {
        for ta in TRANS {
            for tb in TRANS {
                for alpha in ALPHAS {
                    for beta in BETAS {
                        let (ra, ca) = if ta == b'N' { (m, k) } else { (k, m) };
                        let (rb, cb) = if tb == b'N' { (k, n) } else { (n, k) };
                        // Inputs padded with NaN: reading the padding shows.
                        let a = Dense::<T>::random(&mut rng, ra, ca, ra.max(1) + 3, f64::NAN);
                        let b = Dense::<T>::random(&mut rng, rb, cb, rb.max(1) + 1, f64::NAN);
                        let mut c = output::<T>(&mut rng, m, n, beta);
                        let c0 = c.to_rows();
                        let prod =
                            naive_prod(m, n, k, |i, l| a.op_at(ta, i, l), |l, j| b.op_at(tb, l, j));
                        let mut want = zeros(m, n);
                        for i in 0..m {
                            for j in 0..n {
                                want[i][j] = alpha * prod[i][j] + scaled(beta, c0[i][j]);
                            }
                        }
                        unsafe {
                            T::gemm(
                                ta,
                                tb,
                                m as i32,
                                n as i32,
                                k as i32,
                                T::of(alpha),
                                &a.data,
                                a.ld(),
                                &b.data,
                                b.ld(),
                                T::of(beta),
                                &mut c.data,
                                c.ld as i32,
                            )
                        };
                        let what = format!(
                            "gemm {} {} {m}x{n}x{k} a={alpha} b={beta}",
                            ta as char, tb as char
                        );
                        assert_mat_close::<T>(&c.to_rows(), &want, 1.0, &what);
                        c.assert_padding(SENTINEL, &what);
                        cases += 1;
                    }
                }
            }
        }
    }
    assert_eq!(cases, shapes.len() * 81);
}

#[test]
fn gemm_f32() {
    check_gemm::<f32>();
}

#[test]
fn gemm_f64() {
    check_gemm::<f64>();
}

/// With `alpha = 0`, A and B are not referenced (NaN there is harmless).
fn check_gemm_alpha_zero_ignores_inputs<T: Real>() {
    let a = Dense::<T>::filled(2, 2, 2, f64::NAN);
    let mut c = Dense::<T>::from_rows(&[vec![1.0, 2.0], vec![3.0, 4.0]], 2, 0.0);
    unsafe {
        T::gemm(
            b'N',
            b'N',
            2,
            2,
            2,
            T::of(0.0),
            &a.data,
            2,
            &a.data,
            2,
            T::of(2.0),
            &mut c.data,
            2,
        )
    };
    assert_eq!(c.to_rows(), vec![vec![2.0, 4.0], vec![6.0, 8.0]]);
}

#[test]
fn gemm_alpha_zero_f32() {
    check_gemm_alpha_zero_ignores_inputs::<f32>();
}

#[test]
fn gemm_alpha_zero_f64() {
    check_gemm_alpha_zero_ignores_inputs::<f64>();
}

/// A larger product, so that faer's blocked kernels are exercised too.
fn check_gemm_large<T: Real>() {
    let mut rng = rng(11);
    let (m, n, k) = (70, 45, 90);
    let a = Dense::<T>::random(&mut rng, k, m, k + 5, f64::NAN);
    let b = Dense::<T>::random(&mut rng, k, n, k + 1, f64::NAN);
    let mut c = Dense::<T>::random(&mut rng, m, n, m + 3, SENTINEL);
    let c0 = c.to_rows();
    let prod = matmul(&transpose(&a.to_rows()), &b.to_rows());
    let want: Rows = (0..m)
        .map(|i| (0..n).map(|j| 2.0 * prod[i][j] - c0[i][j]).collect())
        .collect();
    unsafe {
        T::gemm(
            b'T',
            b'N',
            m as i32,
            n as i32,
            k as i32,
            T::of(2.0),
            &a.data,
            a.ld(),
            &b.data,
            b.ld(),
            T::of(-1.0),
            &mut c.data,
            c.ld as i32,
        )
    };
    assert_mat_close::<T>(&c.to_rows(), &want, 20.0, "gemm large");
    c.assert_padding(SENTINEL, "gemm large");
}

#[test]
fn gemm_large_f32() {
    check_gemm_large::<f32>();
}

#[test]
fn gemm_large_f64() {
    check_gemm_large::<f64>();
}

/// Bad arguments leave C untouched (the routine reports and returns).
fn check_gemm_bad_args<T: Real>() {
    let a = vec![T::of(1.0); 16];
    let run = |ta: u8, m: i32, n: i32, k: i32, lda: i32, ldb: i32, ldc: i32| {
        let mut c = vec![T::of(SENTINEL); 16];
        unsafe {
            T::gemm(
                ta,
                b'N',
                m,
                n,
                k,
                T::of(1.0),
                &a,
                lda,
                &a,
                ldb,
                T::of(0.0),
                &mut c,
                ldc,
            )
        };
        assert!(c.iter().all(|&x| x == T::of(SENTINEL)), "C modified");
    };
    run(b'X', 2, 2, 2, 2, 2, 2); // transa
    run(b'N', -1, 2, 2, 2, 2, 2); // m
    run(b'N', 2, -1, 2, 2, 2, 2); // n
    run(b'N', 2, 2, -1, 2, 2, 2); // k
    run(b'N', 3, 2, 2, 2, 2, 3); // lda < m
    run(b'T', 2, 2, 3, 2, 3, 2); // lda < k for 'T'
    run(b'N', 2, 2, 3, 2, 2, 2); // ldb < k
    run(b'N', 3, 2, 2, 3, 2, 2); // ldc < m
    let mut c = vec![T::of(SENTINEL); 4];
    unsafe {
        T::gemm(
            b'N',
            b'?',
            2,
            2,
            2,
            T::of(1.0),
            &a,
            2,
            &a,
            2,
            T::of(0.0),
            &mut c,
            2,
        )
    };
    assert!(c.iter().all(|&x| x == T::of(SENTINEL)));
}

#[test]
fn gemm_bad_args_f32() {
    check_gemm_bad_args::<f32>();
}

#[test]
fn gemm_bad_args_f64() {
    check_gemm_bad_args::<f64>();
}

fn check_gemv<T: Real>() {
    let mut rng = rng(2);
    for &(m, n) in &[(4, 3), (3, 5), (1, 1), (6, 6), (0, 3), (3, 0)] {
        for tr in TRANS {
            for incx in [1, 2, -1, -3] {
                for incy in [1, -2, 3] {
                    for alpha in ALPHAS {
                        for beta in BETAS {
                            let a = Dense::<T>::random(&mut rng, m, n, m.max(1) + 2, f64::NAN);
                            let (lx, ly) = if tr == b'N' { (n, m) } else { (m, n) };
                            let (x, xv) = random_vec::<T>(&mut rng, lx, incx, f64::NAN);
                            let (mut y, mut yv) = random_vec::<T>(&mut rng, ly, incy, SENTINEL);
                            if beta == 0.0 {
                                for (i, v) in yv.iter_mut().enumerate() {
                                    *v = f64::NAN;
                                    y[vec_index(i, ly, incy)] = T::of(f64::NAN);
                                }
                            }
                            let y0 = y.clone();
                            unsafe {
                                T::gemv(
                                    tr,
                                    m as i32,
                                    n as i32,
                                    T::of(alpha),
                                    &a.data,
                                    a.ld(),
                                    &x,
                                    incx,
                                    T::of(beta),
                                    &mut y,
                                    incy,
                                )
                            };
                            let what = format!(
                                "gemv {} {m}x{n} incx={incx} incy={incy} a={alpha} b={beta}",
                                tr as char
                            );
                            if m == 0 || n == 0 {
                                // Quick return: y untouched (even for beta = 0).
                                assert!(
                                    y.iter()
                                        .zip(&y0)
                                        .all(|(p, q)| p == q || p.f().is_nan() && q.f().is_nan()),
                                    "{what}"
                                );
                                continue;
                            }
                            for i in 0..ly {
                                let mut s = 0.0;
                                for (l, xl) in xv.iter().enumerate() {
                                    s += a.op_at(tr, i, l) * xl;
                                }
                                let want = alpha * s + scaled(beta, yv[i]);
                                assert_close::<T>(y[vec_index(i, ly, incy)].f(), want, 1.0, &what);
                            }
                            // Gaps between the strided elements are untouched.
                            for (p, v) in y.iter().enumerate() {
                                let logical = (0..ly).any(|i| vec_index(i, ly, incy) == p);
                                if !logical {
                                    assert_same(v.f(), SENTINEL, &what);
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn gemv_f32() {
    check_gemv::<f32>();
}

#[test]
fn gemv_f64() {
    check_gemv::<f64>();
}

fn check_gemv_bad_args<T: Real>() {
    let a = vec![T::of(1.0); 16];
    let run = |tr: u8, m: i32, n: i32, lda: i32, incx: i32, incy: i32| {
        let mut y = vec![T::of(SENTINEL); 16];
        unsafe {
            T::gemv(
                tr,
                m,
                n,
                T::of(1.0),
                &a,
                lda,
                &a,
                incx,
                T::of(0.0),
                &mut y,
                incy,
            )
        };
        assert!(y.iter().all(|&v| v == T::of(SENTINEL)), "y modified");
    };
    run(b'Q', 2, 2, 2, 1, 1);
    run(b'N', -1, 2, 2, 1, 1);
    run(b'N', 2, -1, 2, 1, 1);
    run(b'N', 3, 2, 2, 1, 1);
    run(b'N', 2, 2, 2, 0, 1);
    run(b'N', 2, 2, 2, 1, 0);
}

#[test]
fn gemv_bad_args_f32() {
    check_gemv_bad_args::<f32>();
}

#[test]
fn gemv_bad_args_f64() {
    check_gemv_bad_args::<f64>();
}

/// A random symmetric matrix stored in the `uplo` triangle only; the other
/// triangle and the padding hold NaN, which must never be read.
fn symmetric_stored<T: Real>(
    rng: &mut rand::rngs::StdRng,
    n: usize,
    uplo: u8,
    ld: usize,
) -> (Dense<T>, Rows) {
    let full = Dense::<f64>::random(rng, n, n, n, 0.0).to_rows();
    let mut sym = zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            sym[i][j] = if i <= j { full[i][j] } else { full[j][i] };
        }
    }
    let mut a = Dense::<T>::filled(n, n, ld, f64::NAN);
    for i in 0..n {
        for j in 0..n {
            if (uplo == b'U' && i <= j) || (uplo == b'L' && i >= j) {
                a.set(i, j, sym[i][j]);
            }
        }
    }
    (a, sym)
}

fn check_symv<T: Real>() {
    let mut rng = rng(3);
    for n in [0, 1, 4, 7] {
        for uplo in UPLO {
            for (incx, incy) in [(1, 1), (2, -1), (-2, 3)] {
                for alpha in ALPHAS {
                    for beta in BETAS {
                        let (a, sym) = symmetric_stored::<T>(&mut rng, n, uplo, n + 3);
                        let (x, xv) = random_vec::<T>(&mut rng, n, incx, f64::NAN);
                        let (mut y, mut yv) = random_vec::<T>(&mut rng, n, incy, SENTINEL);
                        if beta == 0.0 {
                            for (i, v) in yv.iter_mut().enumerate() {
                                *v = f64::NAN;
                                y[vec_index(i, n, incy)] = T::of(f64::NAN);
                            }
                        }
                        unsafe {
                            T::symv(
                                uplo,
                                n as i32,
                                T::of(alpha),
                                &a.data,
                                a.ld(),
                                &x,
                                incx,
                                T::of(beta),
                                &mut y,
                                incy,
                            )
                        };
                        let what = format!(
                            "symv {} n={n} incx={incx} incy={incy} a={alpha} b={beta}",
                            uplo as char
                        );
                        for i in 0..n {
                            let s: f64 = (0..n).map(|l| sym[i][l] * xv[l]).sum();
                            let want = alpha * s + scaled(beta, yv[i]);
                            assert_close::<T>(y[vec_index(i, n, incy)].f(), want, 1.0, &what);
                        }
                        for (p, v) in y.iter().enumerate() {
                            if !(0..n).any(|i| vec_index(i, n, incy) == p) {
                                assert_same(v.f(), SENTINEL, &what);
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn symv_f32() {
    check_symv::<f32>();
}

#[test]
fn symv_f64() {
    check_symv::<f64>();
}

fn check_symv_bad_args<T: Real>() {
    let a = vec![T::of(1.0); 16];
    let run = |uplo: u8, n: i32, lda: i32, incx: i32, incy: i32| {
        let mut y = vec![T::of(SENTINEL); 16];
        unsafe {
            T::symv(
                uplo,
                n,
                T::of(1.0),
                &a,
                lda,
                &a,
                incx,
                T::of(0.0),
                &mut y,
                incy,
            )
        };
        assert!(y.iter().all(|&v| v == T::of(SENTINEL)), "y modified");
    };
    run(b'N', 2, 2, 1, 1);
    run(b'U', -1, 2, 1, 1);
    run(b'U', 3, 2, 1, 1);
    run(b'L', 2, 2, 0, 1);
    run(b'L', 2, 2, 1, 0);
}

#[test]
fn symv_bad_args_f32() {
    check_symv_bad_args::<f32>();
}

#[test]
fn symv_bad_args_f64() {
    check_symv_bad_args::<f64>();
}

/// Output C for syrk/syr2k: the `uplo` triangle random (NaN for beta = 0),
/// the other triangle and the padding SENTINEL (must stay untouched).
fn triangle_output<T: Real>(
    rng: &mut rand::rngs::StdRng,
    n: usize,
    uplo: u8,
    beta: f64,
) -> Dense<T> {
    let mut c = Dense::<T>::filled(n, n, n + 2, SENTINEL);
    for i in 0..n {
        for j in 0..n {
            if (uplo == b'U' && i <= j) || (uplo == b'L' && i >= j) {
                let v = if beta == 0.0 {
                    f64::NAN
                } else {
                    rand::Rng::random_range(rng, -1.0..1.0)
                };
                c.set(i, j, v);
            }
        }
    }
    c
}

fn check_triangle_result<T: Real>(
    c: &Dense<T>,
    c0: &Dense<T>,
    uplo: u8,
    want_full: &Rows,
    alpha: f64,
    beta: f64,
    what: &str,
) {
    let n = c.rows;
    for i in 0..n {
        for j in 0..n {
            let inside = (uplo == b'U' && i <= j) || (uplo == b'L' && i >= j);
            if inside {
                let want = alpha * want_full[i][j] + scaled(beta, c0.get(i, j));
                assert_close::<T>(c.get(i, j), want, 1.0, &format!("{what} ({i},{j})"));
            } else {
                assert_same(
                    c.get(i, j),
                    SENTINEL,
                    &format!("{what} other triangle ({i},{j})"),
                );
            }
        }
    }
    c.assert_padding(SENTINEL, what);
}

fn check_syrk<T: Real>() {
    let mut rng = rng(4);
    for &(n, k) in &[(4, 3), (5, 1), (1, 4), (6, 6), (3, 0), (0, 2)] {
        for uplo in UPLO {
            for tr in TRANS {
                for alpha in ALPHAS {
                    for beta in BETAS {
                        let (ra, ca) = if tr == b'N' { (n, k) } else { (k, n) };
                        let a = Dense::<T>::random(&mut rng, ra, ca, ra.max(1) + 1, f64::NAN);
                        let mut c = triangle_output::<T>(&mut rng, n, uplo, beta);
                        let c0 = c.clone();
                        let full =
                            naive_prod(n, n, k, |i, l| a.op_at(tr, i, l), |l, j| a.op_at(tr, j, l));
                        unsafe {
                            T::syrk(
                                uplo,
                                tr,
                                n as i32,
                                k as i32,
                                T::of(alpha),
                                &a.data,
                                a.ld(),
                                T::of(beta),
                                &mut c.data,
                                c.ld as i32,
                            )
                        };
                        let what = format!(
                            "syrk {} {} n={n} k={k} a={alpha} b={beta}",
                            uplo as char, tr as char
                        );
                        check_triangle_result(&c, &c0, uplo, &full, alpha, beta, &what);
                    }
                }
            }
        }
    }
}

#[test]
fn syrk_f32() {
    check_syrk::<f32>();
}

#[test]
fn syrk_f64() {
    check_syrk::<f64>();
}

fn check_syr2k<T: Real>() {
    let mut rng = rng(5);
    for &(n, k) in &[(4, 3), (5, 1), (1, 4), (6, 6), (3, 0), (0, 2)] {
        for uplo in UPLO {
            for tr in TRANS {
                for alpha in ALPHAS {
                    for beta in BETAS {
                        let (r, cc) = if tr == b'N' { (n, k) } else { (k, n) };
                        let a = Dense::<T>::random(&mut rng, r, cc, r.max(1) + 2, f64::NAN);
                        let b = Dense::<T>::random(&mut rng, r, cc, r.max(1) + 1, f64::NAN);
                        let mut c = triangle_output::<T>(&mut rng, n, uplo, beta);
                        let c0 = c.clone();
                        let ab =
                            naive_prod(n, n, k, |i, l| a.op_at(tr, i, l), |l, j| b.op_at(tr, j, l));
                        let ba =
                            naive_prod(n, n, k, |i, l| b.op_at(tr, i, l), |l, j| a.op_at(tr, j, l));
                        let full: Rows = (0..n)
                            .map(|i| (0..n).map(|j| ab[i][j] + ba[i][j]).collect())
                            .collect();
                        unsafe {
                            T::syr2k(
                                uplo,
                                tr,
                                n as i32,
                                k as i32,
                                T::of(alpha),
                                &a.data,
                                a.ld(),
                                &b.data,
                                b.ld(),
                                T::of(beta),
                                &mut c.data,
                                c.ld as i32,
                            )
                        };
                        let what = format!(
                            "syr2k {} {} n={n} k={k} a={alpha} b={beta}",
                            uplo as char, tr as char
                        );
                        check_triangle_result(&c, &c0, uplo, &full, alpha, beta, &what);
                    }
                }
            }
        }
    }
}

#[test]
fn syr2k_f32() {
    check_syr2k::<f32>();
}

#[test]
fn syr2k_f64() {
    check_syr2k::<f64>();
}

fn check_syrk_syr2k_bad_args<T: Real>() {
    let a = vec![T::of(1.0); 16];
    let run = |uplo: u8, tr: u8, n: i32, k: i32, lda: i32, ldb: i32, ldc: i32| {
        let mut c = vec![T::of(SENTINEL); 16];
        unsafe { T::syrk(uplo, tr, n, k, T::of(1.0), &a, lda, T::of(0.0), &mut c, ldc) };
        assert!(c.iter().all(|&v| v == T::of(SENTINEL)), "syrk: C modified");
        unsafe {
            T::syr2k(
                uplo,
                tr,
                n,
                k,
                T::of(1.0),
                &a,
                lda,
                &a,
                ldb,
                T::of(0.0),
                &mut c,
                ldc,
            )
        };
        assert!(c.iter().all(|&v| v == T::of(SENTINEL)), "syr2k: C modified");
    };
    run(b'X', b'N', 2, 2, 2, 2, 2);
    run(b'U', b'X', 2, 2, 2, 2, 2);
    run(b'U', b'N', -1, 2, 2, 2, 2);
    run(b'U', b'N', 2, -1, 2, 2, 2);
    run(b'U', b'N', 3, 2, 2, 3, 3); // lda < n
    run(b'L', b'T', 2, 3, 2, 3, 2); // lda < k
    run(b'L', b'N', 2, 2, 2, 2, 1); // ldc < n
                                    // ldb < n is syr2k's argument 9 (syrk has no B and runs fine).
    let mut c = vec![T::of(SENTINEL); 16];
    unsafe {
        T::syr2k(
            b'U',
            b'N',
            3,
            2,
            T::of(1.0),
            &a,
            3,
            &a,
            2,
            T::of(0.0),
            &mut c,
            3,
        )
    };
    assert!(
        c.iter().all(|&v| v == T::of(SENTINEL)),
        "syr2k ldb: C modified"
    );
}

#[test]
fn syrk_syr2k_bad_args_f32() {
    check_syrk_syr2k_bad_args::<f32>();
}

#[test]
fn syrk_syr2k_bad_args_f64() {
    check_syrk_syr2k_bad_args::<f64>();
}

//! LAPACK drivers against naive definitions, for f32 and f64: factor
//! reconstructions, residuals, both triangles, padded leading dimensions,
//! the job/range options, workspace queries and the `info` codes.

// Naive index loops are the reference definitions.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

mod common;

use common::*;
use lapack_shim as _;

const UPLO: [u8; 2] = [b'U', b'L'];

/// A symmetric positive definite matrix `B B^T + n I`.
fn spd(rng: &mut rand::rngs::StdRng, n: usize) -> Rows {
    let b = Dense::<f64>::random(rng, n, n, n, 0.0).to_rows();
    let mut a = matmul(&b, &transpose(&b));
    for i in 0..n {
        a[i][i] += n as f64;
    }
    a
}

/// Stores the `uplo` triangle of `a` with leading dimension `ld`; the other
/// triangle and the padding hold `other`.
fn store_triangle<T: Real>(a: &Rows, uplo: u8, ld: usize, other: f64) -> Dense<T> {
    let n = a.len();
    let mut d = Dense::<T>::filled(n, n, ld, other);
    for i in 0..n {
        for j in 0..n {
            if (uplo == b'U' && i <= j) || (uplo == b'L' && i >= j) {
                d.set(i, j, a[i][j]);
            }
        }
    }
    d
}

fn check_potrf_potrs<T: Real>() {
    let mut rng = rng(20);
    for n in [1, 2, 5, 9] {
        for uplo in UPLO {
            let a = spd(&mut rng, n);
            let mut f = store_triangle::<T>(&a, uplo, n + 2, SENTINEL);
            let mut info = -99;
            unsafe { T::potrf(uplo, n as i32, &mut f.data, f.ld as i32, &mut info) };
            assert_eq!(info, 0, "potrf {} n={n}", uplo as char);
            // The other triangle and the padding are not touched.
            for i in 0..n {
                for j in 0..n {
                    let inside = (uplo == b'U' && i <= j) || (uplo == b'L' && i >= j);
                    if !inside {
                        assert_same(f.get(i, j), SENTINEL, "potrf other triangle");
                    }
                }
            }
            f.assert_padding(SENTINEL, "potrf");
            // L (lower) with A = L L^T; for 'U' the factor is U = L^T.
            let mut l = zeros(n, n);
            for i in 0..n {
                for j in 0..=i {
                    l[i][j] = if uplo == b'L' {
                        f.get(i, j)
                    } else {
                        f.get(j, i)
                    };
                }
                assert!(l[i][i] > 0.0, "positive diagonal");
            }
            let what = format!("potrf {} n={n}: L L^T = A", uplo as char);
            assert_mat_close::<T>(&matmul(&l, &transpose(&l)), &a, 10.0, &what);

            for nrhs in [1, 3] {
                let x = Dense::<f64>::random(&mut rng, n, nrhs, n, 0.0).to_rows();
                let bx = matmul(&a, &x);
                let mut b = Dense::<T>::from_rows(&bx, n + 1, SENTINEL);
                let mut info = -99;
                unsafe {
                    T::potrs(
                        uplo,
                        n as i32,
                        nrhs as i32,
                        &f.data,
                        f.ld as i32,
                        &mut b.data,
                        b.ld as i32,
                        &mut info,
                    )
                };
                assert_eq!(info, 0);
                let what = format!("potrs {} n={n} nrhs={nrhs}", uplo as char);
                assert_mat_close::<T>(&b.to_rows(), &x, 50.0, &what);
                b.assert_padding(SENTINEL, &what);
            }
        }
    }
}

#[test]
fn potrf_potrs_f32() {
    check_potrf_potrs::<f32>();
}

#[test]
fn potrf_potrs_f64() {
    check_potrf_potrs::<f64>();
}

fn check_potrf_failures<T: Real>() {
    for uplo in UPLO {
        // Leading minor of order 3 is indefinite.
        let a = vec![
            vec![4.0, 1.0, 0.0, 0.0],
            vec![1.0, 3.0, 0.0, 0.0],
            vec![0.0, 0.0, -1.0, 0.0],
            vec![0.0, 0.0, 0.0, 2.0],
        ];
        let mut f = store_triangle::<T>(&a, uplo, 5, 0.0);
        let mut info = 0;
        unsafe { T::potrf(uplo, 4, &mut f.data, 5, &mut info) };
        assert_eq!(info, 3, "potrf {} indefinite", uplo as char);
        // Singular leading minor of order 2 (positive semidefinite).
        let a = vec![
            vec![1.0, 1.0, 0.0],
            vec![1.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
        ];
        let mut f = store_triangle::<T>(&a, uplo, 3, 0.0);
        unsafe { T::potrf(uplo, 3, &mut f.data, 3, &mut info) };
        assert_eq!(info, 2, "potrf {} semidefinite", uplo as char);
        // First pivot negative.
        let mut f = vec![T::of(-1.0)];
        unsafe { T::potrf(uplo, 1, &mut f, 1, &mut info) };
        assert_eq!(info, 1);
    }
    // n = 0: quick return.
    let mut info = -5;
    unsafe { T::potrf(b'L', 0, &mut [], 1, &mut info) };
    assert_eq!(info, 0);
    unsafe { T::potrs(b'L', 0, 1, &[], 1, &mut [], 1, &mut info) };
    assert_eq!(info, 0);
    // Bad arguments.
    let mut a = vec![T::of(1.0); 9];
    let mut b = vec![T::of(1.0); 9];
    let cases: [(u8, i32, i32, i32); 3] = [(b'X', 2, 2, -1), (b'U', -1, 2, -2), (b'U', 3, 2, -4)];
    for (uplo, n, lda, want) in cases {
        unsafe { T::potrf(uplo, n, &mut a, lda, &mut info) };
        assert_eq!(info, want, "potrf bad argument");
    }
    let cases: [(u8, i32, i32, i32, i32, i32); 5] = [
        (b'X', 2, 1, 2, 2, -1),
        (b'U', -1, 1, 2, 2, -2),
        (b'U', 2, -1, 2, 2, -3),
        (b'L', 3, 1, 2, 3, -5),
        (b'L', 3, 1, 3, 2, -7),
    ];
    for (uplo, n, nrhs, lda, ldb, want) in cases {
        unsafe { T::potrs(uplo, n, nrhs, &a, lda, &mut b, ldb, &mut info) };
        assert_eq!(info, want, "potrs bad argument");
    }
    assert!(b.iter().all(|&x| x == T::of(1.0)), "B touched on error");
}

#[test]
fn potrf_failures_f32() {
    check_potrf_failures::<f32>();
}

#[test]
fn potrf_failures_f64() {
    check_potrf_failures::<f64>();
}

/// Rebuilds `P L U` from a `?getrf`-layout factor and its `ipiv`.
fn plu(f: &Dense<impl Real>, ipiv: &[i32]) -> Rows {
    let n = f.rows;
    let mut l = eye(n);
    let mut u = zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            if i > j {
                l[i][j] = f.get(i, j);
            } else {
                u[i][j] = f.get(i, j);
            }
        }
    }
    let mut lu = matmul(&l, &u);
    // A = P L U with P = P_1 P_2 ... P_n: undo the interchanges backwards.
    for i in (0..n).rev() {
        lu.swap(i, ipiv[i] as usize - 1);
    }
    lu
}

fn check_gesv<T: Real>() {
    let mut rng = rng(21);
    for n in [1, 2, 3, 6, 20] {
        for nrhs in [1, 2] {
            let a = Dense::<f64>::random(&mut rng, n, n, n, 0.0).to_rows();
            let x = Dense::<f64>::random(&mut rng, n, nrhs, n, 0.0).to_rows();
            let mut f = Dense::<T>::from_rows(&a, n + 2, SENTINEL);
            let mut b = Dense::<T>::from_rows(&matmul(&a, &x), n + 1, SENTINEL);
            let mut ipiv = vec![0i32; n];
            let mut info = -99;
            unsafe {
                T::gesv(
                    n as i32,
                    nrhs as i32,
                    &mut f.data,
                    f.ld as i32,
                    &mut ipiv,
                    &mut b.data,
                    b.ld as i32,
                    &mut info,
                )
            };
            assert_eq!(info, 0);
            let what = format!("gesv n={n} nrhs={nrhs}");
            for (i, &p) in ipiv.iter().enumerate() {
                assert!(p as usize > i && p as usize <= n, "{what}: ipiv {ipiv:?}");
            }
            // Partial pivoting: |L| <= 1.
            for i in 0..n {
                for j in 0..i {
                    assert!(f.get(i, j).abs() <= 1.0 + 1e-6, "{what}: |l| > 1");
                }
            }
            assert_mat_close::<T>(&plu(&f, &ipiv), &a, 10.0, &format!("{what}: P L U = A"));
            // A random matrix is well enough conditioned for this tolerance.
            let residual = matmul(&a, &b.to_rows());
            assert_mat_close::<T>(&residual, &matmul(&a, &x), 1e3, &format!("{what}: A X = B"));
            f.assert_padding(SENTINEL, &what);
            b.assert_padding(SENTINEL, &what);
        }
    }
}

#[test]
fn gesv_f32() {
    check_gesv::<f32>();
}

#[test]
fn gesv_f64() {
    check_gesv::<f64>();
}

fn check_gesv_singular<T: Real>() {
    let cases: Vec<(Rows, i32)> = vec![
        (vec![vec![1.0, 2.0], vec![2.0, 4.0]], 2),
        (vec![vec![0.0, 1.0], vec![0.0, 2.0]], 1),
        (
            vec![
                vec![1.0, 2.0, 0.0],
                vec![3.0, 4.0, 0.0],
                vec![5.0, 6.0, 0.0],
            ],
            3,
        ),
        (zeros(3, 3), 1),
    ];
    for (a, want) in cases {
        let n = a.len();
        let mut f = Dense::<T>::from_rows(&a, n, 0.0);
        let mut b = vec![T::of(1.5); n];
        let mut ipiv = vec![0; n];
        let mut info = 0;
        unsafe {
            T::gesv(
                n as i32,
                1,
                &mut f.data,
                n as i32,
                &mut ipiv,
                &mut b,
                n as i32,
                &mut info,
            )
        };
        assert_eq!(info, want, "gesv singular {a:?}");
        // The factorization is completed (finite, A = P L U); B is untouched.
        assert!(
            f.data.iter().all(|x| x.f().is_finite()),
            "non-finite factor"
        );
        assert_mat_close::<T>(&plu(&f, &ipiv), &a, 10.0, "gesv singular P L U");
        assert!(b.iter().all(|&x| x == T::of(1.5)));
    }
    // Bad arguments and the n = 0 quick return.
    let mut a = vec![T::of(1.0); 9];
    let mut b = vec![T::of(1.0); 9];
    let mut ipiv = vec![0; 3];
    let mut info = 0;
    for (n, nrhs, lda, ldb, want) in [
        (-1, 1, 1, 1, -1),
        (2, -1, 2, 2, -2),
        (3, 1, 2, 3, -4),
        (3, 1, 3, 2, -7),
        (0, 1, 1, 1, 0),
    ] {
        unsafe { T::gesv(n, nrhs, &mut a, lda, &mut ipiv, &mut b, ldb, &mut info) };
        assert_eq!(info, want, "gesv n={n} nrhs={nrhs} lda={lda} ldb={ldb}");
    }
    assert!(a.iter().chain(&b).all(|&x| x == T::of(1.0)));
}

#[test]
fn gesv_singular_f32() {
    check_gesv_singular::<f32>();
}

#[test]
fn gesv_singular_f64() {
    check_gesv_singular::<f64>();
}

/// Calls `?syevr` with a workspace query first (as clarabel does), then the
/// computation; returns `(info, m, w, z, isuppz)`.
fn syevr<T: Real>(
    jobz: u8,
    range: u8,
    uplo: u8,
    a: &mut Dense<T>,
    vl: f64,
    vu: f64,
    il: i32,
    iu: i32,
    z: &mut Dense<T>,
) -> (i32, i32, Vec<f64>, Vec<i32>) {
    let n = a.rows;
    let mut w = vec![T::of(SENTINEL); n.max(1)];
    let mut isuppz = vec![0i32; 2 * n.max(1)];
    let mut work = vec![T::of(0.0)];
    let mut iwork = vec![0i32];
    let (mut m, mut info) = (-1, -99);
    let mut lwork = -1;
    let mut liwork = -1;
    for pass in 0..2 {
        unsafe {
            T::syevr(
                jobz,
                range,
                uplo,
                n as i32,
                &mut a.data,
                a.ld as i32,
                T::of(vl),
                T::of(vu),
                il,
                iu,
                T::of(-1.0),
                &mut m,
                &mut w,
                &mut z.data,
                z.ld as i32,
                &mut isuppz,
                &mut work,
                lwork,
                &mut iwork,
                liwork,
                &mut info,
            )
        };
        if info != 0 {
            return (info, m, vec![], vec![]);
        }
        if pass == 0 {
            lwork = work[0].f() as i32;
            liwork = iwork[0];
            assert!(lwork >= 1 && liwork >= 1);
            work.resize(lwork as usize, T::of(0.0));
            iwork.resize(liwork as usize, 0);
        }
    }
    let w = w.iter().map(|x| x.f()).collect();
    (info, m, w, isuppz)
}

fn check_syevr<T: Real>() {
    let mut rng = rng(22);
    let lambda = [-3.0, -1.5, 0.25, 1.0, 2.0, 4.5];
    let n = lambda.len();
    let a = symmetric_with_eigenvalues(&mut rng, &lambda);
    // (range, vl, vu, il, iu, expected eigenvalues)
    let ranges: Vec<(u8, f64, f64, i32, i32, Vec<f64>)> = vec![
        (b'A', 0.0, 0.0, 0, 0, lambda.to_vec()),
        (b'V', -2.0, 1.5, 0, 0, vec![-1.5, 0.25, 1.0]),
        (b'V', 0.5, 100.0, 0, 0, vec![1.0, 2.0, 4.5]),
        (b'V', 10.0, 11.0, 0, 0, vec![]),
        (b'I', 0.0, 0.0, 2, 4, vec![-1.5, 0.25, 1.0]),
        (b'I', 0.0, 0.0, 1, 6, lambda.to_vec()),
        (b'I', 0.0, 0.0, 6, 6, vec![4.5]),
    ];
    for uplo in UPLO {
        for jobz in [b'N', b'V'] {
            for (range, vl, vu, il, iu, want) in &ranges {
                let what = format!("syevr {} {} {}", jobz as char, *range as char, uplo as char);
                // The other triangle is NaN: it must not be read.
                let mut s = store_triangle::<T>(&a, uplo, n + 2, f64::NAN);
                let mut z = if jobz == b'V' {
                    Dense::<T>::filled(n, n, n + 1, SENTINEL)
                } else {
                    // Not referenced: one element, ldz = 1.
                    Dense::<T>::filled(1, 1, 1, SENTINEL)
                };
                let (info, m, w, isuppz) =
                    syevr(jobz, *range, uplo, &mut s, *vl, *vu, *il, *iu, &mut z);
                assert_eq!(info, 0, "{what}");
                assert_eq!(m as usize, want.len(), "{what}: m");
                let m = m as usize;
                for k in 0..m {
                    assert_close::<T>(w[k], want[k], 10.0, &format!("{what}: w[{k}]"));
                    if k > 0 {
                        assert!(w[k - 1] <= w[k], "{what}: ascending");
                    }
                }
                if jobz == b'N' {
                    assert_same(z.data[0].f(), SENTINEL, &format!("{what}: z untouched"));
                    continue;
                }
                // Residual ||A Z - Z diag(w)|| and orthonormality of Z.
                let zr: Rows = (0..n)
                    .map(|i| (0..m).map(|k| z.get(i, k)).collect())
                    .collect();
                let az = naive_prod(n, m, n, |i, l| a[i][l], |l, k| zr[l][k]);
                let zw: Rows = (0..n)
                    .map(|i| (0..m).map(|k| zr[i][k] * w[k]).collect())
                    .collect();
                assert_mat_close::<T>(&az, &zw, 20.0, &format!("{what}: A Z = Z diag(w)"));
                let ztz = naive_prod(m, m, n, |k, l| zr[l][k], |l, k| zr[l][k]);
                assert_mat_close::<T>(&ztz, &eye(m), 20.0, &format!("{what}: Z^T Z = I"));
                for k in 0..m {
                    let (lo, hi) = (isuppz[2 * k], isuppz[2 * k + 1]);
                    assert!(
                        1 <= lo && lo <= hi && hi as usize <= n,
                        "{what}: isuppz {isuppz:?}"
                    );
                }
                // Columns beyond m and the padding are untouched.
                for k in m..n {
                    for i in 0..n {
                        assert_same(z.get(i, k), SENTINEL, &format!("{what}: z column {k}"));
                    }
                }
                z.assert_padding(SENTINEL, &what);
            }
        }
    }
}

#[test]
fn syevr_f32() {
    check_syevr::<f32>();
}

#[test]
fn syevr_f64() {
    check_syevr::<f64>();
}

/// Exact eigenvalues of a diagonal matrix pin down the half-open interval
/// (vl, vu] of RANGE = 'V'; also 1x1 and n = 0.
fn check_syevr_edges<T: Real>() {
    let d = vec![
        vec![3.0, 0.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0, 0.0],
        vec![0.0, 0.0, 4.0, 0.0],
        vec![0.0, 0.0, 0.0, 2.0],
    ];
    let mut a = store_triangle::<T>(&d, b'L', 4, 0.0);
    let mut z = Dense::<T>::filled(4, 4, 4, 0.0);
    let (info, m, w, _) = syevr(b'V', b'V', b'L', &mut a, 1.0, 3.0, 0, 0, &mut z);
    assert_eq!((info, m), (0, 2));
    assert_eq!(&w[..2], &[2.0, 3.0]);
    // Eigenvectors of distinct eigenvalues of a diagonal matrix: +-e_i.
    assert_eq!(z.get(3, 0).abs(), 1.0);
    assert_eq!(z.get(0, 1).abs(), 1.0);

    let mut a = Dense::<T>::from_rows(&[vec![-2.5]], 1, 0.0);
    let mut z = Dense::<T>::filled(1, 1, 1, 0.0);
    let (info, m, w, _) = syevr(b'V', b'A', b'U', &mut a, 0.0, 0.0, 0, 0, &mut z);
    assert_eq!((info, m, w[0], z.get(0, 0).abs()), (0, 1, -2.5, 1.0));
    let (info, m, _, _) = syevr(b'V', b'V', b'U', &mut a, -2.5, 0.0, 0, 0, &mut z);
    assert_eq!((info, m), (0, 0), "vl itself is excluded");

    let mut a = Dense::<T>::filled(0, 0, 1, 0.0);
    let (info, m, _, _) = syevr(b'V', b'A', b'U', &mut a, 0.0, 0.0, 0, 0, &mut z);
    assert_eq!((info, m), (0, 0));
    // n = 0 with RANGE = 'I' needs il = 1, iu = 0.
    let (info, m, _, _) = syevr(b'N', b'I', b'U', &mut a, 0.0, 0.0, 1, 0, &mut z);
    assert_eq!((info, m), (0, 0));
}

#[test]
fn syevr_edges_f32() {
    check_syevr_edges::<f32>();
}

#[test]
fn syevr_edges_f64() {
    check_syevr_edges::<f64>();
}

fn check_syevr_bad_args<T: Real>() {
    let n = 3;
    let call = |jobz: u8,
                range: u8,
                uplo: u8,
                n: i32,
                lda: i32,
                vl: f64,
                vu: f64,
                il: i32,
                iu: i32,
                ldz: i32,
                lwork: i32,
                liwork: i32| {
        let mut a = vec![T::of(1.0); 16];
        let mut w = vec![T::of(0.0); 4];
        let mut z = vec![T::of(0.0); 16];
        let mut isuppz = vec![0; 8];
        let mut work = vec![T::of(0.0); 4];
        let mut iwork = vec![0; 4];
        let (mut m, mut info) = (0, 0);
        unsafe {
            T::syevr(
                jobz,
                range,
                uplo,
                n,
                &mut a,
                lda,
                T::of(vl),
                T::of(vu),
                il,
                iu,
                T::of(0.0),
                &mut m,
                &mut w,
                &mut z,
                ldz,
                &mut isuppz,
                &mut work,
                lwork,
                &mut iwork,
                liwork,
                &mut info,
            )
        };
        info
    };
    assert_eq!(call(b'X', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 1, 1), -1);
    assert_eq!(call(b'V', b'X', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 1, 1), -2);
    assert_eq!(call(b'V', b'A', b'X', n, 3, 0.0, 0.0, 0, 0, 3, 1, 1), -3);
    assert_eq!(call(b'V', b'A', b'U', -1, 3, 0.0, 0.0, 0, 0, 3, 1, 1), -4);
    assert_eq!(call(b'V', b'A', b'U', n, 2, 0.0, 0.0, 0, 0, 3, 1, 1), -6);
    assert_eq!(call(b'V', b'V', b'U', n, 3, 1.0, 1.0, 0, 0, 3, 1, 1), -8);
    assert_eq!(call(b'V', b'I', b'U', n, 3, 0.0, 0.0, 0, 1, 3, 1, 1), -9);
    assert_eq!(call(b'V', b'I', b'U', n, 3, 0.0, 0.0, 4, 4, 3, 1, 1), -9);
    assert_eq!(call(b'V', b'I', b'U', n, 3, 0.0, 0.0, 2, 1, 3, 1, 1), -10);
    assert_eq!(call(b'V', b'I', b'U', n, 3, 0.0, 0.0, 2, 4, 3, 1, 1), -10);
    assert_eq!(call(b'V', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 2, 1, 1), -15);
    assert_eq!(call(b'N', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 0, 1, 1), -15);
    assert_eq!(call(b'V', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 0, 1), -18);
    assert_eq!(call(b'V', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 1, 0), -20);
    // Accepted: lowercase flags, ldz = 1 without vectors, workspace query.
    assert_eq!(call(b'n', b'a', b'l', n, 3, 0.0, 0.0, 0, 0, 1, 1, 1), 0);
    assert_eq!(call(b'V', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 0, -1), 0);
}

#[test]
fn syevr_bad_args_f32() {
    check_syevr_bad_args::<f32>();
}

#[test]
fn syevr_bad_args_f64() {
    check_syevr_bad_args::<f64>();
}

/// The factors an SVD call returned, as f64 rows (`None` when not computed).
struct Svd {
    s: Vec<f64>,
    u: Option<Rows>,
    vt: Option<Rows>,
}

/// Runs `?gesdd` (`jobvt = None`) or `?gesvd` on a copy of `a`, with a
/// workspace query first, padded output arrays, and checks the padding and
/// unused parts of every output stay untouched.
fn run_svd<T: Real>(a: &Rows, m: usize, n: usize, jobu: u8, jobvt: Option<u8>) -> Svd {
    let k = m.min(n);
    let (ju, jv) = match jobvt {
        Some(jv) => (jobu, jv),
        // gesdd: 'O' overwrites A with U when m >= n, else with VT.
        None if jobu == b'O' => {
            if m >= n {
                (b'O', b'A')
            } else {
                (b'A', b'O')
            }
        }
        None => (jobu, jobu),
    };
    let ucols = if ju == b'A' { m } else { k };
    let vrows = if jv == b'A' { n } else { k };
    let mut ad = Dense::<T>::filled(m, n, m + 2, f64::NAN);
    for i in 0..m {
        for j in 0..n {
            ad.set(i, j, a[i][j]);
        }
    }
    let mut s = vec![T::of(SENTINEL); k + 1];
    let mut u = Dense::<T>::filled(m, m.max(1), m + 1, SENTINEL);
    let mut vt = Dense::<T>::filled(n, n.max(1), n + 2, SENTINEL);
    let mut work = vec![T::of(0.0)];
    let mut iwork = vec![0i32; 8 * k.max(1)];
    let mut info = -99;
    let mut lwork = -1;
    for pass in 0..2 {
        unsafe {
            match jobvt {
                None => T::gesdd(
                    jobu,
                    m as i32,
                    n as i32,
                    &mut ad.data,
                    ad.ld as i32,
                    &mut s,
                    &mut u.data,
                    u.ld as i32,
                    &mut vt.data,
                    vt.ld as i32,
                    &mut work,
                    lwork,
                    &mut iwork,
                    &mut info,
                ),
                Some(jv) => T::gesvd(
                    jobu,
                    jv,
                    m as i32,
                    n as i32,
                    &mut ad.data,
                    ad.ld as i32,
                    &mut s,
                    &mut u.data,
                    u.ld as i32,
                    &mut vt.data,
                    vt.ld as i32,
                    &mut work,
                    lwork,
                    &mut info,
                ),
            }
        };
        assert_eq!(info, 0);
        if pass == 0 {
            lwork = work[0].f() as i32;
            assert!(lwork >= 1);
            work.resize(lwork as usize, T::of(0.0));
        }
    }
    let what = format!("svd {}/{} {m}x{n}", ju as char, jv as char);
    assert_same(s[k].f(), SENTINEL, &what);
    ad.assert_padding(f64::NAN, &what);
    u.assert_padding(SENTINEL, &what);
    vt.assert_padding(SENTINEL, &what);
    let get_u = |src: &Dense<T>| -> Rows {
        (0..m)
            .map(|i| (0..ucols).map(|j| src.get(i, j)).collect())
            .collect()
    };
    let get_vt = |src: &Dense<T>| -> Rows {
        (0..vrows)
            .map(|i| (0..n).map(|j| src.get(i, j)).collect())
            .collect()
    };
    let untouched = |d: &Dense<T>, r0: usize, c0: usize| {
        for j in 0..d.cols {
            for i in 0..d.rows {
                if i >= r0 || j >= c0 {
                    assert_same(
                        d.get(i, j),
                        SENTINEL,
                        &format!("{what}: unused output ({i},{j})"),
                    );
                }
            }
        }
    };
    let uo = match ju {
        b'A' | b'S' => {
            untouched(&u, m, ucols);
            Some(get_u(&u))
        }
        b'O' => {
            untouched(&u, 0, 0);
            Some(get_u(&ad))
        }
        _ => {
            untouched(&u, 0, 0);
            None
        }
    };
    let vto = match jv {
        b'A' | b'S' => {
            untouched(&vt, vrows, n);
            Some(get_vt(&vt))
        }
        b'O' => {
            untouched(&vt, 0, 0);
            Some(get_vt(&ad))
        }
        _ => {
            untouched(&vt, 0, 0);
            None
        }
    };
    if ju != b'O' && jv != b'O' {
        // A is otherwise left as it was.
        assert_eq!(
            ad.to_rows(),
            (0..m)
                .map(|i| (0..n).map(|j| T::of(a[i][j]).f()).collect())
                .collect::<Rows>()
        );
    }
    Svd {
        s: s[..k].iter().map(|x| x.f()).collect(),
        u: uo,
        vt: vto,
    }
}

/// Checks an SVD of `a`: singular values (known ones if given) sorted,
/// orthonormal factors, `A = U S V^T`, or `A^T u_i = s_i v_i`-type norms
/// when only one side was computed.
fn check_svd_result<T: Real>(
    a: &Rows,
    m: usize,
    n: usize,
    r: &Svd,
    known: Option<&[f64]>,
    what: &str,
) {
    let k = m.min(n);
    for i in 0..k {
        assert!(r.s[i] >= 0.0, "{what}: s >= 0");
        if i > 0 {
            assert!(r.s[i - 1] >= r.s[i], "{what}: descending {:?}", r.s);
        }
        if let Some(known) = known {
            assert_close::<T>(r.s[i], known[i], 10.0, &format!("{what}: s[{i}]"));
        }
    }
    if let Some(u) = &r.u {
        let c = u[0].len();
        let utu = naive_prod(c, c, m, |i, l| u[l][i], |l, j| u[l][j]);
        assert_mat_close::<T>(&utu, &eye(c), 20.0, &format!("{what}: U^T U = I"));
    }
    if let Some(vt) = &r.vt {
        let rr = vt.len();
        let vvt = naive_prod(rr, rr, n, |i, l| vt[i][l], |l, j| vt[j][l]);
        assert_mat_close::<T>(&vvt, &eye(rr), 20.0, &format!("{what}: VT VT^T = I"));
    }
    match (&r.u, &r.vt) {
        (Some(u), Some(vt)) => {
            let rec = naive_prod(m, n, k, |i, l| u[i][l] * r.s[l], |l, j| vt[l][j]);
            assert_mat_close::<T>(&rec, a, 20.0, &format!("{what}: A = U S VT"));
        }
        (Some(u), None) => {
            // ||A^T u_i|| = s_i
            for i in 0..k {
                let norm: f64 = (0..n)
                    .map(|j| (0..m).map(|l| a[l][j] * u[l][i]).sum::<f64>().powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert_close::<T>(norm, r.s[i], 20.0, &format!("{what}: |A^T u_{i}|"));
            }
        }
        (None, Some(vt)) => {
            for i in 0..k {
                let norm: f64 = (0..m)
                    .map(|l| (0..n).map(|j| a[l][j] * vt[i][j]).sum::<f64>().powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert_close::<T>(norm, r.s[i], 20.0, &format!("{what}: |A v_{i}|"));
            }
        }
        (None, None) => {}
    }
}

const SHAPES: [(usize, usize); 6] = [(5, 3), (3, 5), (4, 4), (1, 3), (3, 1), (12, 7)];

/// `Q1[:, :k] diag(sigma) Q2[:, :k]^T` with known singular values.
fn with_singular_values(rng: &mut rand::rngs::StdRng, m: usize, n: usize) -> (Rows, Vec<f64>) {
    let k = m.min(n);
    let sigma: Vec<f64> = (0..k).map(|i| 3.0 - 2.5 * i as f64 / k as f64).collect();
    let (q1, q2) = (random_orthogonal(rng, m), random_orthogonal(rng, n));
    let a = naive_prod(m, n, k, |i, l| q1[i][l] * sigma[l], |l, j| q2[j][l]);
    (a, sigma)
}

fn check_gesdd<T: Real>() {
    let mut rng = rng(23);
    for (m, n) in SHAPES {
        let (a, sigma) = with_singular_values(&mut rng, m, n);
        for jobz in [b'A', b'S', b'O', b'N'] {
            let r = run_svd::<T>(&a, m, n, jobz, None);
            check_svd_result::<T>(
                &a,
                m,
                n,
                &r,
                Some(&sigma),
                &format!("gesdd {} {m}x{n}", jobz as char),
            );
            assert_eq!(r.u.is_some(), jobz != b'N');
        }
        // A random (not constructed) matrix too.
        let b = Dense::<f64>::random(&mut rng, m, n, m, 0.0).to_rows();
        let r = run_svd::<T>(&b, m, n, b'S', None);
        check_svd_result::<T>(&b, m, n, &r, None, "gesdd random");
    }
}

#[test]
fn gesdd_f32() {
    check_gesdd::<f32>();
}

#[test]
fn gesdd_f64() {
    check_gesdd::<f64>();
}

fn check_gesvd<T: Real>() {
    let mut rng = rng(24);
    for (m, n) in SHAPES {
        let (a, sigma) = with_singular_values(&mut rng, m, n);
        for ju in [b'A', b'S', b'O', b'N'] {
            for jv in [b'A', b'S', b'O', b'N'] {
                if ju == b'O' && jv == b'O' {
                    continue;
                }
                let r = run_svd::<T>(&a, m, n, ju, Some(jv));
                let what = format!("gesvd {}/{} {m}x{n}", ju as char, jv as char);
                check_svd_result::<T>(&a, m, n, &r, Some(&sigma), &what);
                assert_eq!((r.u.is_some(), r.vt.is_some()), (ju != b'N', jv != b'N'));
            }
        }
        let b = Dense::<f64>::random(&mut rng, m, n, m, 0.0).to_rows();
        let r = run_svd::<T>(&b, m, n, b'A', Some(b'A'));
        check_svd_result::<T>(&b, m, n, &r, None, "gesvd random");
    }
}

#[test]
fn gesvd_f32() {
    check_gesvd::<f32>();
}

#[test]
fn gesvd_f64() {
    check_gesvd::<f64>();
}

fn check_svd_bad_args<T: Real>() {
    let mut a = vec![T::of(1.0); 64];
    let mut s = vec![T::of(0.0); 8];
    let mut u = vec![T::of(0.0); 64];
    let mut vt = vec![T::of(0.0); 64];
    let mut work = vec![T::of(0.0); 8];
    let mut iwork = vec![0; 64];
    let mut info = 0;
    let mut gesvd = |ju: u8, jv: u8, m: i32, n: i32, lda: i32, ldu: i32, ldvt: i32, lwork: i32| {
        unsafe {
            T::gesvd(
                ju, jv, m, n, &mut a, lda, &mut s, &mut u, ldu, &mut vt, ldvt, &mut work, lwork,
                &mut info,
            )
        };
        info
    };
    assert_eq!(gesvd(b'X', b'N', 3, 2, 3, 3, 2, 1), -1);
    assert_eq!(gesvd(b'N', b'X', 3, 2, 3, 3, 2, 1), -2);
    assert_eq!(gesvd(b'O', b'O', 3, 2, 3, 3, 2, 1), -2);
    assert_eq!(gesvd(b'N', b'N', -1, 2, 3, 3, 2, 1), -3);
    assert_eq!(gesvd(b'N', b'N', 3, -1, 3, 3, 2, 1), -4);
    assert_eq!(gesvd(b'N', b'N', 3, 2, 2, 3, 2, 1), -6);
    assert_eq!(gesvd(b'A', b'N', 3, 2, 3, 2, 2, 1), -9);
    assert_eq!(gesvd(b'S', b'N', 3, 2, 3, 2, 2, 1), -9);
    assert_eq!(gesvd(b'N', b'N', 3, 2, 3, 0, 2, 1), -9);
    assert_eq!(gesvd(b'N', b'A', 2, 3, 2, 2, 2, 1), -11);
    assert_eq!(gesvd(b'N', b'S', 3, 2, 3, 3, 1, 1), -11);
    assert_eq!(gesvd(b'N', b'N', 3, 2, 3, 3, 2, 0), -13);
    assert_eq!(gesvd(b'N', b'N', 0, 2, 1, 1, 1, 1), 0);
    assert_eq!(gesvd(b'N', b'N', 3, 2, 3, 1, 1, -1), 0);
    let mut gesdd = |jz: u8, m: i32, n: i32, lda: i32, ldu: i32, ldvt: i32, lwork: i32| {
        unsafe {
            T::gesdd(
                jz, m, n, &mut a, lda, &mut s, &mut u, ldu, &mut vt, ldvt, &mut work, lwork,
                &mut iwork, &mut info,
            )
        };
        info
    };
    assert_eq!(gesdd(b'X', 3, 2, 3, 3, 2, 1), -1);
    assert_eq!(gesdd(b'N', -1, 2, 3, 3, 2, 1), -2);
    assert_eq!(gesdd(b'N', 3, -1, 3, 3, 2, 1), -3);
    assert_eq!(gesdd(b'N', 3, 2, 2, 3, 2, 1), -5);
    assert_eq!(gesdd(b'A', 3, 2, 3, 2, 2, 1), -8);
    assert_eq!(gesdd(b'O', 2, 3, 2, 1, 3, 1), -8);
    assert_eq!(gesdd(b'A', 3, 2, 3, 3, 1, 1), -10);
    assert_eq!(gesdd(b'S', 2, 3, 2, 2, 1, 1), -10);
    assert_eq!(gesdd(b'O', 3, 2, 3, 1, 1, 1), -10);
    assert_eq!(gesdd(b'N', 3, 2, 3, 1, 1, 0), -12);
    assert_eq!(gesdd(b'O', 3, 2, 3, 1, 2, 1), 0);
    assert_eq!(gesdd(b'N', 2, 0, 2, 1, 1, 1), 0);
}

#[test]
fn svd_bad_args_f32() {
    check_svd_bad_args::<f32>();
}

#[test]
fn svd_bad_args_f64() {
    check_svd_bad_args::<f64>();
}

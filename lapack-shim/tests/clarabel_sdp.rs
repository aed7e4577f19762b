//! End to end: clarabel (features `sdp`, `blas-src`, `lapack-src`, no
//! backend) solves SDPs with PSD triangle cones, its BLAS/LAPACK symbols
//! coming from lapack-shim.

mod common;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use common::{rng, symmetric_with_eigenvalues, Rows};
// Without this the linker finds no dsyevr_, dpotrf_, ... for clarabel.
use lapack_shim as _;

/// Position of `X[i][j]` (`i <= j`) in clarabel's PSD triangle vector: the
/// upper triangle, column by column.
fn svec_index(i: usize, j: usize) -> usize {
    j * (j + 1) / 2 + i
}

/// The scaled upper triangle (off-diagonals times sqrt 2) clarabel uses.
fn svec(a: &Rows) -> Vec<f64> {
    let n = a.len();
    let mut v = vec![0.0; n * (n + 1) / 2];
    for j in 0..n {
        for i in 0..=j {
            let scale = if i == j { 1.0 } else { 2f64.sqrt() };
            v[svec_index(i, j)] = a[i][j] * scale;
        }
    }
    v
}

/// `min trace(X)` s.t. `X ⪰ 0` and `X ⪰ A`: the optimum is `A_+`, the
/// positive part of `A`, so the optimal value is the sum of the positive
/// eigenvalues of `A`. Returns `(status, objective, X as svec)`.
fn trace_above<T>(a: &Rows, tol: f64) -> (SolverStatus, f64, Vec<f64>)
where
    T: clarabel::algebra::FloatT,
{
    let n = a.len();
    let nv = n * (n + 1) / 2;
    let of = |x: f64| -> T { T::from_f64(x).unwrap() };
    let p = CscMatrix::<T>::zeros((nv, nv));
    let mut c = vec![of(0.0); nv];
    for i in 0..n {
        c[svec_index(i, i)] = of(1.0);
    }
    // s1 = x (X ⪰ 0) and s2 = x - svec(A) (X - A ⪰ 0): rows [-I; -I].
    let colptr: Vec<usize> = (0..=nv).map(|j| 2 * j).collect();
    let rowval: Vec<usize> = (0..nv).flat_map(|j| [j, nv + j]).collect();
    let nzval = vec![of(-1.0); 2 * nv];
    let amat = CscMatrix::new(2 * nv, nv, colptr, rowval, nzval);
    let mut b = vec![of(0.0); nv];
    b.extend(svec(a).into_iter().map(|x| of(-x)));
    let cones = [
        SupportedConeT::PSDTriangleConeT(n),
        SupportedConeT::PSDTriangleConeT(n),
    ];
    let settings = DefaultSettingsBuilder::<T>::default()
        .verbose(std::env::var("SDP_VERBOSE").is_ok())
        .tol_gap_abs(of(tol))
        .tol_gap_rel(of(tol))
        .tol_feas(of(tol))
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &c, &amat, &b, &cones, settings).unwrap();
    solver.solve();
    let to64 = |x: T| x.to_f64().unwrap();
    let x = solver.solution.x.iter().map(|&v| to64(v)).collect();
    (solver.solution.status, to64(solver.solution.obj_val), x)
}

/// Eigenvalues with a known positive part (sum 5); n = 5 makes clarabel
/// use LAPACK for its eigen, SVD and Cholesky factorizations (it has
/// closed forms for n <= 3).
const LAMBDA: [f64; 5] = [3.0, 1.5, 0.5, -1.0, -2.0];

fn positive_part(a_seed: u64) -> (Rows, Rows) {
    let mut r = rng(a_seed);
    let a = symmetric_with_eigenvalues(&mut r, &LAMBDA);
    // Same Q (same seed), eigenvalues clipped at 0.
    let mut r = rng(a_seed);
    let clipped: Vec<f64> = LAMBDA.iter().map(|&l| l.max(0.0)).collect();
    let a_plus = symmetric_with_eigenvalues(&mut r, &clipped);
    (a, a_plus)
}

#[test]
fn sdp_trace_above_matrix_f64() {
    let (a, a_plus) = positive_part(7);
    let (status, obj, x) = trace_above::<f64>(&a, 1e-9);
    assert_eq!(status, SolverStatus::Solved);
    assert!((obj - 5.0).abs() <= 1e-6, "objective {obj}");
    let want = svec(&a_plus);
    let err = x
        .iter()
        .zip(&want)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(err <= 1e-4, "X differs from A_+ by {err}");
}

/// `min ½‖X − A‖²_F` s.t. `X ⪰ 0` (the nearest PSD matrix) in svec
/// coordinates, where `‖svec(X)‖ = ‖X‖_F`: `P = I`, `q = −svec(A)`,
/// `s = x` in the PSD cone. The optimum is `A_+` and the optimal value
/// `½‖A_−‖² − ½‖A‖²` = ½·(1 + 4) − ½·16.5 = −5.75 for [`LAMBDA`].
/// (With `P = 0`, clarabel's 32-bit initialization is ill-conditioned, so
/// this is the f32 end-to-end problem.)
fn nearest_psd<T>(a: &Rows, tol: f64) -> (SolverStatus, f64, Vec<f64>)
where
    T: clarabel::algebra::FloatT,
{
    let n = a.len();
    let nv = n * (n + 1) / 2;
    let of = |x: f64| -> T { T::from_f64(x).unwrap() };
    let p = CscMatrix::<T>::identity(nv);
    let q: Vec<T> = svec(a).into_iter().map(|x| of(-x)).collect();
    let mut amat = CscMatrix::<T>::identity(nv);
    amat.nzval.iter_mut().for_each(|v| *v = of(-1.0));
    let b = vec![of(0.0); nv];
    let cones = [SupportedConeT::PSDTriangleConeT(n)];
    let settings = DefaultSettingsBuilder::<T>::default()
        .verbose(std::env::var("SDP_VERBOSE").is_ok())
        .tol_gap_abs(of(tol))
        .tol_gap_rel(of(tol))
        .tol_feas(of(tol))
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &q, &amat, &b, &cones, settings).unwrap();
    solver.solve();
    let to64 = |x: T| x.to_f64().unwrap();
    let x = solver.solution.x.iter().map(|&v| to64(v)).collect();
    (solver.solution.status, to64(solver.solution.obj_val), x)
}

fn max_diff(x: &[f64], y: &[f64]) -> f64 {
    x.iter()
        .zip(y)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

#[test]
fn sdp_nearest_psd_f64() {
    let (a, a_plus) = positive_part(9);
    let (status, obj, x) = nearest_psd::<f64>(&a, 1e-9);
    assert_eq!(status, SolverStatus::Solved);
    assert!((obj + 5.75).abs() <= 1e-6, "objective {obj}");
    let err = max_diff(&x, &svec(&a_plus));
    assert!(err <= 1e-5, "X differs from A_+ by {err}");
}

#[test]
fn sdp_nearest_psd_f32() {
    let (a, a_plus) = positive_part(10);
    let (status, obj, x) = nearest_psd::<f32>(&a, 1e-5);
    assert!(
        matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved),
        "status {status:?}"
    );
    assert!((obj + 5.75).abs() <= 1e-3, "objective {obj}");
    let err = max_diff(&x, &svec(&a_plus));
    assert!(err <= 1e-2, "X differs from A_+ by {err}");
}

/// clarabel's own `basic_sdp` problem (3x3 PSD cone, quadratic objective)
/// with its reference objective.
#[test]
fn sdp_clarabel_reference_problem() {
    let p = CscMatrix::<f64>::identity(6);
    let amat = CscMatrix::<f64>::identity(6);
    let c = vec![0.0; 6];
    let b = vec![-3., 1., 4., 1., 2., 5.];
    let cones = [SupportedConeT::PSDTriangleConeT(3)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &c, &amat, &b, &cones, settings).unwrap();
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    assert!((solver.solution.obj_val - 4.840076866013861).abs() <= 1e-6);
}

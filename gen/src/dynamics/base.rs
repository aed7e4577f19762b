//! Base (identifiable) parameters: which columns of the regressor are linearly independent, and
//! how the others regroup into them.
//!
//! The rank is identified numerically: the regressor is evaluated at deterministic pseudo-random
//! states, its columns normalised, and a column is kept when its component orthogonal to the
//! columns kept so far is above a relative tolerance (Gram-Schmidt in file order, so the earliest
//! parameters are the ones kept). Each dropped column is then written as an exact linear
//! combination of the kept ones by least squares, with the residual checked: τ = Y_b θ_b with
//! θ_b,j = θ_kept(j) + Σ_d k_dj θ_d.

use crate::model::Arm;
use crate::sym::{eval::Env, Ex, Graph};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};

/// The result of base-parameter identification.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BaseParams {
    /// Indices into θ of the regressor columns kept (the base regressor is Y[:, columns]).
    pub columns: Vec<usize>,
    /// For each base parameter, the terms (θ index, coefficient) of θ_b,j = Σ coefficient · θ_index.
    pub regroup: Vec<Vec<(usize, f64)>>,
    /// Largest residual of the regrouping over the samples, relative to the column norm.
    pub residual: f64,
    /// Number of random states used.
    pub samples: usize,
}

impl BaseParams {
    /// Number of base parameters.
    pub fn rank(&self) -> usize {
        self.columns.len()
    }
}

/// Evaluates the n×p regressor at `samples` random states, stacked: (samples·n) × p.
pub fn sample_regressor(
    graph: &Graph,
    arm: &Arm,
    regressor: &[Ex],
    samples: usize,
    seed: u64,
) -> DMatrix<f64> {
    let n = arm.dof();
    let p = arm.params.len();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut w = DMatrix::zeros(samples * n, p);
    for s in 0..samples {
        let mut env = Env::zeros(n, p);
        for i in 0..n {
            let [lo, hi] = arm.region.q.get(i).copied().unwrap_or([-3.0, 3.0]);
            env.q[i] = rng.random_range(lo..=hi);
            env.qd[i] = rng.random_range(-2.0..=2.0);
            env.qdd[i] = rng.random_range(-5.0..=5.0);
        }
        let vals = graph.eval_all(regressor, &env);
        for i in 0..n {
            for j in 0..p {
                w[(s * n + i, j)] = vals[i * p + j];
            }
        }
    }
    w
}

/// Identifies the base parameters of the regressor `regressor` (n×p row-major).
pub fn identify(graph: &Graph, arm: &Arm, regressor: &[Ex]) -> BaseParams {
    let n = arm.dof().max(1);
    let p = arm.params.len();
    let samples = (3 * p / n + 12).max(16);
    let w = sample_regressor(graph, arm, regressor, samples, 0x5eed);
    // Relative tolerance on the orthogonal residual of a normalised column.
    const TOL: f64 = 1e-8;
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut columns = Vec::new();
    for j in 0..p {
        let col = w.column(j).into_owned();
        let norm = col.norm();
        if norm == 0.0 {
            continue;
        }
        let mut r = col / norm;
        // Two passes of Gram-Schmidt: one pass loses orthogonality on nearly dependent columns.
        for _ in 0..2 {
            for b in &basis {
                let d = b.dot(&r);
                r -= b * d;
            }
        }
        let rn = r.norm();
        if rn > TOL {
            basis.push(r / rn);
            columns.push(j);
        }
    }
    let mut regroup: Vec<Vec<(usize, f64)>> = columns.iter().map(|&j| vec![(j, 1.0)]).collect();
    let mut residual: f64 = 0.0;
    if !columns.is_empty() {
        let kept = DMatrix::from_columns(
            &columns
                .iter()
                .map(|&j| w.column(j).into_owned())
                .collect::<Vec<_>>(),
        );
        let svd = kept.clone().svd(true, true);
        for d in (0..p).filter(|j| !columns.contains(j)) {
            let target = w.column(d).into_owned();
            let k = svd
                .solve(&target, 1e-13)
                .unwrap_or_else(|_| DVector::zeros(columns.len()));
            let res = (&kept * &k - &target).norm() / target.norm().max(1.0);
            residual = residual.max(res);
            for (slot, &kj) in k.iter().enumerate() {
                // Coefficients below this are round-off of an exact zero.
                if kj.abs() > 1e-10 {
                    regroup[slot].push((d, kj));
                }
            }
        }
    }
    BaseParams {
        columns,
        regroup,
        residual,
        samples,
    }
}

//! The random joint states the dynamics benchmarks cycle through, shared by the criterion bench
//! (tests/benches/dynamics.rs) and the Pinocchio export (tests/examples/pinocchio_export.rs), so
//! that both sides of the comparison evaluate exactly the same inputs.

use armgen_gen::model::Arm;
use rand::{Rng, SeedableRng};

/// One benchmark input: joint positions (rad or m, inside the arm's region), speeds (±2 rad/s),
/// accelerations (±5 rad/s²) and the reference speed `v` of the Slotine-Li regressor (±2 rad/s).
#[derive(Clone, Debug)]
pub struct BenchState {
    /// q, length DOF.
    pub q: Vec<f64>,
    /// q̇, length DOF.
    pub qd: Vec<f64>,
    /// q̈, length DOF.
    pub qdd: Vec<f64>,
    /// v, length DOF.
    pub v: Vec<f64>,
}

/// Number of states a benchmark cycles through: enough that branch predictors and caches do not
/// see one repeated input, few enough (64 × 4 × 7 f64 = 14 KiB) to stay in L1/L2.
pub const BENCH_STATES: usize = 64;

/// The `BENCH_STATES` states of `arm`, from a fixed-seed ChaCha stream (seed depends on the DOF
/// only, so a regenerated arm gets the same inputs).
pub fn bench_states(arm: &Arm) -> Vec<BenchState> {
    let n = arm.dof();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5EED_0000 + n as u64);
    (0..BENCH_STATES)
        .map(|_| BenchState {
            q: (0..n)
                .map(|i| {
                    let [lo, hi] = arm.region.q[i];
                    rng.random_range(lo..=hi)
                })
                .collect(),
            qd: (0..n).map(|_| rng.random_range(-2.0..=2.0)).collect(),
            qdd: (0..n).map(|_| rng.random_range(-5.0..=5.0)).collect(),
            v: (0..n).map(|_| rng.random_range(-2.0..=2.0)).collect(),
        })
        .collect()
}

//! The symbolic derivation on random 3D chains and branching trees (revolute and prismatic
//! joints, uncertain parameters) against the independent numeric RNEA/CRBA oracle.

use armgen_gen::sym::eval::Env;
use armgen_tests::fixtures::random_arm;
use armgen_tests::oracle::NumericModel;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

#[test]
fn random_chains_and_trees_match_the_oracle() {
    for (seed, n, tree) in [(1, 4, false), (2, 6, false), (3, 5, true), (4, 7, true)] {
        let arm = random_arm(seed, n, tree);
        let d = armgen_gen::dynamics::derive(&arm);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 100);
        for _ in 0..20 {
            let mut env = Env::zeros(n, arm.params.len());
            for i in 0..n {
                env.q[i] = rng.random_range(-2.0..2.0);
                env.qd[i] = rng.random_range(-2.0..2.0);
                env.qdd[i] = rng.random_range(-3.0..3.0);
            }
            env.theta = arm
                .params
                .iter()
                .map(|p| rng.random_range(p.min..=p.max))
                .collect();
            let tau = d.graph.eval_all(&d.inverse_dynamics, &env);
            let m = d.graph.eval_all(&d.mass_matrix, &env);
            let mut oracle = NumericModel::new(&arm, &env.theta);
            let mut t_or = vec![0.0; n];
            oracle.rnea(&env.q, &env.qd, &env.qdd, &mut t_or);
            let mut f_or = vec![0.0; n];
            oracle.friction(&env.qd, &mut f_or);
            let mut m_or = DMatrix::zeros(n, n);
            oracle.crba(&env.q, &mut m_or);
            let scale = 1.0 + t_or.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for i in 0..n {
                let want = t_or[i] + f_or[i];
                assert!(
                    (tau[i] - want).abs() < 1e-10 * scale,
                    "seed {seed} τ[{i}]: {} vs {want}",
                    tau[i]
                );
                for j in 0..n {
                    assert!(
                        (m[i * n + j] - m_or[(i, j)]).abs() < 1e-10 * scale,
                        "seed {seed} M[{i},{j}]"
                    );
                }
            }
            // Y θ + τ₀ = τ with random θ inside the ranges.
            let y = d.graph.eval_all(&d.regressor, &env);
            let t0 = d.graph.eval_all(&d.known_torque, &env);
            let p = arm.params.len();
            for i in 0..n {
                let yt: f64 = (0..p).map(|j| y[i * p + j] * env.theta[j]).sum::<f64>() + t0[i];
                assert!((yt - tau[i]).abs() < 1e-10 * scale);
            }
        }
    }
}

//! Every bundled arm, at random states, through its *generated* code: against the symbolic model
//! (`armgen eval`'s path), against the independent numeric RNEA/CRBA of `armgen_tests::oracle`,
//! and against physical laws (M ≻ 0, Ṁ − 2C skew with Ṁ by finite differences, energy balance).

use armgen::Dynamics;
use armgen_gen::sym::eval::Env;
use armgen_tests::oracle::NumericModel;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use rand::{Rng, SeedableRng};

fn rel_close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * scale.max(1.0)
}

fn load(rel: &str) -> armgen_gen::model::Arm {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../generated/src")
        .join(rel);
    armgen_gen::describe::load(&path)
        .unwrap_or_else(|d| panic!("{d}"))
        .0
}

/// Random θ inside the declared ranges.
fn random_theta(arm: &armgen_gen::model::Arm, rng: &mut impl Rng) -> Vec<f64> {
    arm.params
        .iter()
        .map(|p| {
            if p.max > p.min {
                rng.random_range(p.min..=p.max)
            } else {
                p.nominal
            }
        })
        .collect()
}

fn max_abs<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
    m.iter().fold(0.0f64, |a, &x| a.max(x.abs()))
}

macro_rules! bundled_arm_tests {
    ($name:ident, $file:expr) => {
        mod $name {
            use super::*;
            use armgen_arms::$name as arm_mod;
            const N: usize = arm_mod::DOF;
            const P: usize = arm_mod::PARAMS;
            type V = SVector<f64, N>;

            fn random_state(arm: &armgen_gen::model::Arm, rng: &mut impl Rng) -> (V, V, V) {
                let q = V::from_fn(|i, _| {
                    let [lo, hi] = arm.region.q[i];
                    rng.random_range(lo..=hi)
                });
                let qd = V::from_fn(|_, _| rng.random_range(-2.0..=2.0));
                let qdd = V::from_fn(|_, _| rng.random_range(-5.0..=5.0));
                (q, qd, qdd)
            }

            /// Generated code agrees with the symbolic model (`armgen eval`) to 1e-12.
            #[test]
            fn generated_code_matches_symbolic_model() {
                let arm = load($file);
                let d = armgen_gen::dynamics::derive(&arm);
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
                for _ in 0..200 {
                    let (q, qd, qdd) = random_state(&arm, &mut rng);
                    let theta = random_theta(&arm, &mut rng);
                    let th = SVector::<f64, P>::from_column_slice(&theta);
                    let env = Env {
                        q: q.as_slice().to_vec(),
                        qd: qd.as_slice().to_vec(),
                        qdd: qdd.as_slice().to_vec(),
                        v: qd.as_slice().to_vec(),
                        a: qdd.as_slice().to_vec(),
                        theta: theta.clone(),
                    };
                    let ev = |es: &[armgen_gen::sym::Ex]| d.graph.eval_all(es, &env);
                    let pairs: Vec<(Vec<f64>, Vec<f64>)> = vec![
                        (
                            ev(&d.mass_matrix),
                            arm_mod::mass_matrix(&q, &th)
                                .transpose()
                                .as_slice()
                                .to_vec(),
                        ),
                        (
                            ev(&d.coriolis),
                            arm_mod::coriolis_matrix(&q, &qd, &th)
                                .transpose()
                                .as_slice()
                                .to_vec(),
                        ),
                        (
                            ev(&d.gravity),
                            arm_mod::gravity(&q, &th).as_slice().to_vec(),
                        ),
                        (
                            ev(&d.friction),
                            arm_mod::friction(&qd, &th).as_slice().to_vec(),
                        ),
                        (
                            ev(&d.inverse_dynamics),
                            arm_mod::inverse_dynamics(&q, &qd, &qdd, &th)
                                .as_slice()
                                .to_vec(),
                        ),
                        (
                            ev(&d.regressor),
                            arm_mod::regressor(&q, &qd, &qdd)
                                .transpose()
                                .as_slice()
                                .to_vec(),
                        ),
                        (
                            ev(&d.regressor_sl),
                            arm_mod::regressor_sl(&q, &qd, &qd, &qdd)
                                .transpose()
                                .as_slice()
                                .to_vec(),
                        ),
                        (
                            ev(&d.mass_matrix_dot),
                            arm_mod::mass_matrix_dot(&q, &qd, &th)
                                .transpose()
                                .as_slice()
                                .to_vec(),
                        ),
                        (
                            ev(&[d.kinetic_energy, d.potential_energy]),
                            vec![
                                arm_mod::kinetic_energy(&q, &qd, &th),
                                arm_mod::potential_energy(&q, &th),
                            ],
                        ),
                    ];
                    for (k, (sym, gen)) in pairs.iter().enumerate() {
                        assert_eq!(sym.len(), gen.len());
                        for (a, b) in sym.iter().zip(gen) {
                            assert!(
                                rel_close(*a, *b, 1e-12, a.abs()),
                                "function #{k}: symbolic {a} vs generated {b}"
                            );
                        }
                    }
                }
            }

            /// Against the independent numeric RNEA/CRBA and physical laws.
            #[test]
            fn physics_and_independent_rnea() {
                let arm = load($file);
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
                for _ in 0..200 {
                    let (q, qd, qdd) = random_state(&arm, &mut rng);
                    let theta = random_theta(&arm, &mut rng);
                    let model = arm_mod::Model {
                        theta: SVector::<f64, P>::from_column_slice(&theta),
                    };
                    let m = model.mass_matrix(&q);
                    let c = model.coriolis_matrix(&q, &qd);
                    let g = model.gravity(&q);
                    let f = model.friction(&qd);
                    let tau = model.inverse_dynamics(&q, &qd, &qdd);
                    let scale = max_abs(&m) * (1.0 + qdd.amax() + qd.amax() * qd.amax())
                        + g.amax()
                        + f.amax();
                    // M symmetric positive definite.
                    assert!(max_abs(&(m - m.transpose())) <= 1e-12 * max_abs(&m));
                    let eig = m.symmetric_eigenvalues();
                    assert!(eig.min() > 0.0, "M not positive definite: {eig}");
                    // τ = M q̈ + C q̇ + G + F.
                    let sum = m * qdd + c * qd + g + f;
                    assert!(
                        (tau - sum).amax() <= 1e-10 * scale,
                        "τ vs M q̈ + C q̇ + G + F"
                    );
                    // τ = Y θ + τ₀.
                    let yt = model.regressor(&q, &qd, &qdd) * model.theta
                        + model.known_torque(&q, &qd, &qdd);
                    assert!((tau - yt).amax() <= 1e-10 * scale, "τ vs Y θ");
                    // Slotine-Li regressor with v = q̇, a = q̈ reproduces τ.
                    let ysl = model.regressor_sl(&q, &qd, &qd, &qdd) * model.theta
                        + model.known_sl(&q, &qd, &qd, &qdd);
                    assert!((tau - ysl).amax() <= 1e-10 * scale, "τ vs Y_sl θ");
                    // Base regressor reproduces τ.
                    let yb = arm_mod::regressor_base(&q, &qd, &qdd)
                        * arm_mod::base_parameters(&model.theta)
                        + model.known_torque(&q, &qd, &qdd);
                    assert!((tau - yb).amax() <= 1e-8 * scale, "τ vs Y_b θ_b");
                    // Independent numeric RNEA (spatial algebra) and CRBA.
                    let mut oracle = NumericModel::new(&arm, &theta);
                    let mut t_or = vec![0.0; N];
                    oracle.rnea(q.as_slice(), qd.as_slice(), qdd.as_slice(), &mut t_or);
                    let mut f_or = vec![0.0; N];
                    oracle.friction(qd.as_slice(), &mut f_or);
                    for i in 0..N {
                        assert!(
                            rel_close(tau[i], t_or[i] + f_or[i], 1e-10, scale),
                            "τ[{i}] {} vs oracle {}",
                            tau[i],
                            t_or[i] + f_or[i]
                        );
                    }
                    let mut m_or = DMatrix::zeros(N, N);
                    oracle.crba(q.as_slice(), &mut m_or);
                    for i in 0..N {
                        for j in 0..N {
                            assert!(rel_close(m[(i, j)], m_or[(i, j)], 1e-10, max_abs(&m)));
                        }
                    }
                    // Ṁ by central differences of M along q̇; Ṁ − 2C skew-symmetric.
                    let h = 1e-6;
                    let md_fd = (model.mass_matrix(&(q + qd * h))
                        - model.mass_matrix(&(q - qd * h)))
                        / (2.0 * h);
                    let md = arm_mod::mass_matrix_dot(&q, &qd, &model.theta);
                    assert!(
                        max_abs(&(md - md_fd)) <= 1e-6 * max_abs(&m) * (1.0 + qd.amax()),
                        "Ṁ vs finite differences"
                    );
                    let nmat = md - c * 2.0;
                    assert!(
                        max_abs(&(nmat + nmat.transpose()))
                            <= 1e-10 * max_abs(&m) * (1.0 + qd.amax()),
                        "Ṁ − 2C not skew"
                    );
                }
                // Base parameters: full column rank on random samples.
                let mut rows = Vec::new();
                for _ in 0..(4 * arm_mod::BASE_PARAMS / N + 8) {
                    let (q, qd, qdd) = random_state(&arm, &mut rng);
                    let yb = arm_mod::regressor_base(&q, &qd, &qdd);
                    for i in 0..N {
                        rows.push(yb.row(i).iter().copied().collect::<Vec<f64>>());
                    }
                }
                if arm_mod::BASE_PARAMS > 0 {
                    let w = DMatrix::from_fn(rows.len(), arm_mod::BASE_PARAMS, |i, j| rows[i][j]);
                    let sv = w.singular_values();
                    let ratio = sv.min() / sv.max();
                    assert!(
                        ratio > 1e-8,
                        "base regressor rank-deficient: σ_min/σ_max = {ratio:e}"
                    );
                }
            }

            /// d/dt (T + V) = q̇ᵀ(τ − F) along a simulated motion of the generated model.
            #[test]
            fn energy_balance() {
                let model = arm_mod::Model::default();
                // Accelerations of order 1 rad/s² whatever the inertia scale (wrists are light).
                let push = |t: f64| V::from_fn(|i, _| 0.5 * ((1.0 + i as f64) * t).sin());
                let deriv = |t: f64, x: &DVector<f64>| -> DVector<f64> {
                    let q = V::from_fn(|i, _| x[i]);
                    let qd = V::from_fn(|i, _| x[N + i]);
                    // A computed-torque input (q̈ = push, whatever the inertia scale and the
                    // friction of the geared joints, which make the free motion stiff); the
                    // balance still tests M, C, G, F, T and V against each other.
                    let tau = model.mass_matrix(&q) * push(t)
                        + model.coriolis_matrix(&q, &qd) * qd
                        + model.gravity(&q)
                        + model.friction(&qd);
                    let qdd = model.forward_dynamics(&q, &qd, &tau).expect("M ≻ 0");
                    let power = qd.dot(&(tau - model.friction(&qd)));
                    let mut out = DVector::zeros(2 * N + 1);
                    for i in 0..N {
                        out[i] = qd[i];
                        out[N + i] = qdd[i];
                    }
                    out[2 * N] = power;
                    out
                };
                let energy = |x: &DVector<f64>| {
                    let q = V::from_fn(|i, _| x[i]);
                    let qd = V::from_fn(|i, _| x[N + i]);
                    arm_mod::kinetic_energy(&q, &qd, &model.theta)
                        + arm_mod::potential_energy(&q, &model.theta)
                };
                let mut x = DVector::from_fn(2 * N + 1, |i, _| {
                    if i < N {
                        0.3
                    } else if i < 2 * N {
                        0.2
                    } else {
                        0.0
                    }
                });
                let e0 = energy(&x);
                let dt = 1e-3;
                let mut t = 0.0;
                for _ in 0..500 {
                    let k1 = deriv(t, &x);
                    let k2 = deriv(t + dt / 2.0, &(&x + &k1 * (dt / 2.0)));
                    let k3 = deriv(t + dt / 2.0, &(&x + &k2 * (dt / 2.0)));
                    let k4 = deriv(t + dt, &(&x + &k3 * dt));
                    x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
                    t += dt;
                }
                let de = energy(&x) - e0;
                let work = x[2 * N];
                assert!(
                    (de - work).abs() <= 1e-7 * (1.0 + work.abs() + e0.abs()),
                    "ΔE = {de}, work = {work}"
                );
            }
        }
    };
}

bundled_arm_tests!(two_link, "two_link/arm.toml");
bundled_arm_tests!(rled_one_link, "rled_one_link/arm.toml");
bundled_arm_tests!(rlfj_one_link, "rlfj_one_link/arm.toml");
bundled_arm_tests!(puma560, "puma560/arm.toml");
bundled_arm_tests!(panda, "panda/arm.urdf");

//! The oracle against closed forms and against itself (RNEA vs CRBA vs energies).

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use armgen_gen::model::{Arm, Pose};

use crate::fixtures;
use crate::oracle::{self, NumericModel};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

fn assert_vec_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            close(*x, *y, tol),
            "{what}[{i}]: {x} vs {y} (full: {a:?} vs {b:?})"
        );
    }
}

fn assert_mat_close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
    let scale = 1.0 + a.amax().max(b.amax());
    assert!((a - b).amax() <= tol * scale, "{what}:\n{a}\nvs\n{b}");
}

fn random_state(rng: &mut ChaCha8Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut v = || {
        (0..n)
            .map(|_| rng.random_range(-2.0..2.0))
            .collect::<Vec<f64>>()
    };
    (v(), v(), v())
}

/// Lewis et al. Example 3.2.2, closed form from reference/controllers.md §1.1.
#[test]
fn planar_two_link_matches_closed_form() {
    let (m1, m2, a1, a2, g) = (0.8, 2.3, 1.0, 1.0, 9.8);
    let arm = fixtures::planar_two_link(m1, m2, a1, a2, g);
    let theta = arm.theta_nominal();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..20 {
        let (q, qd, qdd) = random_state(&mut rng, 2);
        let (c1, c2, s1, s2) = (q[0].cos(), q[1].cos(), q[0].sin(), q[1].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        let m11 = (m1 + m2) * a1 * a1 + m2 * a2 * a2 + 2.0 * m2 * a1 * a2 * c2;
        let m12 = m2 * a2 * a2 + m2 * a1 * a2 * c2;
        let m22 = m2 * a2 * a2;
        let v1 = -m2 * a1 * a2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) * s2;
        let v2 = m2 * a1 * a2 * qd[0] * qd[0] * s2;
        let g1 = (m1 + m2) * g * a1 * c1 + m2 * g * a2 * c12;
        let g2 = m2 * g * a2 * c12;
        let tau = [
            m11 * qdd[0] + m12 * qdd[1] + v1 + g1,
            m12 * qdd[0] + m22 * qdd[1] + v2 + g2,
        ];
        assert_vec_close(
            &oracle::rnea(&arm, &theta, &q, &qd, &qdd),
            &tau,
            1e-12,
            "tau",
        );
        assert_vec_close(&oracle::gravity(&arm, &theta, &q), &[g1, g2], 1e-12, "G");

        let m = oracle::crba(&arm, &theta, &q);
        assert_mat_close(
            &m,
            &DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]),
            1e-12,
            "M",
        );

        let k = m2 * a1 * a2 * s2;
        let vm = DMatrix::from_row_slice(2, 2, &[-k * qd[1], -k * (qd[0] + qd[1]), k * qd[0], 0.0]);
        assert_mat_close(
            &oracle::coriolis_matrix(&arm, &theta, &q, &qd),
            &vm,
            1e-12,
            "V_m",
        );

        let t = 0.5 * (m11 * qd[0] * qd[0] + 2.0 * m12 * qd[0] * qd[1] + m22 * qd[1] * qd[1]);
        assert!(close(
            oracle::kinetic_energy(&arm, &theta, &q, &qd),
            t,
            1e-12
        ));
        let v = g * (m1 * a1 * s1 + m2 * (a1 * s1 + a2 * s12));
        assert!(close(oracle::potential_energy(&arm, &theta, &q), v, 1e-12));

        let fk = oracle::forward_kinematics(&arm, &q);
        let tip = fk[1].trans;
        assert_vec_close(
            &tip,
            &[a1 * c1 + a2 * c12, a1 * s1 + a2 * s12, 0.0],
            1e-12,
            "tip",
        );
        assert!(close(fk[1].rot[0][0], c12, 1e-12) && close(fk[1].rot[1][0], s12, 1e-12));
    }
    // θ really drives the masses: doubling m2 through θ doubles its contribution.
    let q = [0.3, -0.4];
    let g_nom = oracle::gravity(&arm, &[m1, m2], &q);
    let g_2 = oracle::gravity(&arm, &[m1, 2.0 * m2], &q);
    let g_0 = oracle::gravity(&arm, &[m1, 0.0], &q);
    assert_vec_close(
        &[g_2[0] - g_nom[0]],
        &[g_nom[0] - g_0[0]],
        1e-12,
        "affine in θ",
    );
}

#[test]
fn pendulum_matches_closed_form() {
    let (m, l, izz, g) = (1.7, 0.45, 0.03, 9.81);
    let arm = pendulum_rotated(m, l, izz, g, None);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..10 {
        let (q, qd, qdd) = random_state(&mut rng, 1);
        let tau = (izz + m * l * l) * qdd[0] + m * g * l * q[0].cos();
        assert_vec_close(
            &oracle::rnea(&arm, &[], &q, &qd, &qdd),
            &[tau],
            1e-12,
            "tau",
        );
        assert!(close(
            oracle::crba(&arm, &[], &q)[(0, 0)],
            izz + m * l * l,
            1e-12
        ));
        assert!(close(
            oracle::potential_energy(&arm, &[], &q),
            m * g * l * q[0].sin(),
            1e-12
        ));
        assert!(close(
            oracle::kinetic_energy(&arm, &[], &q, &qd),
            0.5 * (izz + m * l * l) * qd[0] * qd[0],
            1e-12
        ));
    }
}

/// The pendulum with its base (and gravity) rotated by `rb`: the dynamics must not change.
fn pendulum_rotated(m: f64, l: f64, izz: f64, g: f64, rb: Option<Pose>) -> Arm {
    let mut arm = fixtures::pendulum(m, l, izz, g);
    if let Some(rb) = rb {
        arm.bodies[0].pre = rb.compose(&arm.bodies[0].pre);
        let gv = arm.gravity;
        arm.gravity = [0, 1, 2].map(|i| (0..3).map(|k| rb.rot[i][k] * gv[k]).sum());
    }
    arm
}

#[test]
fn base_rotation_invariance() {
    let rb = Pose::from_xyz_rpy([0.3, -0.2, 1.0], [0.7, -1.2, 2.1]);
    for seed in [3, 4] {
        let mut arm = fixtures::random_arm(seed, 5, seed == 4);
        let theta = arm.theta_nominal();
        let (q, qd, qdd) = random_state(&mut ChaCha8Rng::seed_from_u64(seed), 5);
        let tau = oracle::rnea(&arm, &theta, &q, &qd, &qdd);
        let v = oracle::potential_energy(&arm, &theta, &q);
        let gv = arm.gravity;
        arm.gravity = [0, 1, 2].map(|i| (0..3).map(|k| rb.rot[i][k] * gv[k]).sum());
        // Potential energy is defined relative to the base origin: shift it by −m_total gᵀ t.
        let m_total: f64 = (0..5).map(|i| arm.bodies[i].inertia[0].eval(&theta)).sum();
        for b in arm.bodies.iter_mut().filter(|b| b.parent.is_none()) {
            b.pre = rb.compose(&b.pre);
        }
        let shift: f64 = (0..3).map(|i| arm.gravity[i] * rb.trans[i]).sum::<f64>() * m_total;
        assert_vec_close(
            &oracle::rnea(&arm, &theta, &q, &qd, &qdd),
            &tau,
            1e-10,
            "rotated τ",
        );
        assert!(close(
            oracle::potential_energy(&arm, &theta, &q) + shift,
            v,
            1e-10
        ));
    }
    let arm = pendulum_rotated(1.0, 0.5, 0.01, 9.81, Some(rb));
    let tau = oracle::rnea(&arm, &[], &[0.4], &[0.3], &[-0.2]);
    assert!(close(
        tau[0],
        (0.01 + 0.25) * -0.2 + 9.81 * 0.5 * 0.4f64.cos(),
        1e-12
    ));
}

/// Polar R-P arm (prismatic joint, Coriolis 2 m r ṙ θ̇, centrifugal −m r θ̇²).
#[test]
fn polar_rp_matches_closed_form() {
    let (m, g) = (2.0, 9.81);
    let arm = fixtures::polar_rp(m, g);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..10 {
        let (q, qd, qdd) = random_state(&mut rng, 2);
        let (th, r) = (q[0], q[1]);
        let tau1 = m * r * r * qdd[0] + 2.0 * m * r * qd[1] * qd[0] + m * g * r * th.cos();
        let tau2 = m * qdd[1] - m * r * qd[0] * qd[0] + m * g * th.sin();
        assert_vec_close(
            &oracle::rnea(&arm, &[], &q, &qd, &qdd),
            &[tau1, tau2],
            1e-12,
            "tau",
        );
        let mm = oracle::crba(&arm, &[], &q);
        assert_mat_close(
            &mm,
            &DMatrix::from_row_slice(2, 2, &[m * r * r, 0.0, 0.0, m]),
            1e-12,
            "M",
        );
        let fk = oracle::forward_kinematics(&arm, &q);
        assert_vec_close(
            &fk[1].trans,
            &[r * th.cos(), r * th.sin(), 0.0],
            1e-12,
            "FK",
        );
    }
}

fn check_consistency(arm: &Arm, seed: u64) {
    let n = arm.dof();
    let theta = arm.theta_nominal();
    let mut model = NumericModel::new(arm, &theta);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut m = DMatrix::zeros(n, n);
    let (mut tau, mut bias, mut g, mut cv) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for _ in 0..10 {
        let (q, qd, qdd) = random_state(&mut rng, n);
        model.rnea(&q, &qd, &qdd, &mut tau);
        model.bias(&q, &qd, &mut bias);
        model.gravity_torque(&q, &mut g);
        model.coriolis_vector(&q, &qd, &mut cv);
        model.crba(&q, &mut m);

        // M q̈ + RNEA(q, q̇, 0) = RNEA(q, q̇, q̈).
        let mq = &m * DVector::from_column_slice(&qdd);
        let lhs: Vec<f64> = (0..n).map(|i| mq[i] + bias[i]).collect();
        assert_vec_close(&lhs, &tau, 1e-10, "M q̈ + bias");
        // Columns of M from RNEA with unit accelerations, no velocity, no gravity.
        let mut probe = model.clone();
        probe.set_gravity([0.0; 3]);
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let mut col = vec![0.0; n];
            probe.rnea(&q, &vec![0.0; n], &e, &mut col);
            assert_vec_close(&col, m.column(j).as_slice(), 1e-10, "M column");
        }
        // bias = C q̇ + G, and the Christoffel matrix reproduces C q̇.
        let sum: Vec<f64> = (0..n).map(|i| cv[i] + g[i]).collect();
        assert_vec_close(&sum, &bias, 1e-10, "C q̇ + G");
        let c = model.coriolis_matrix(&q, &qd);
        let cq = &c * DVector::from_column_slice(&qd);
        assert_vec_close(cq.as_slice(), &cv, 1e-10, "C(q, q̇) q̇");

        // M symmetric positive definite.
        assert_mat_close(&m, &m.transpose(), 1e-14, "M symmetric");
        let eig = m.clone().symmetric_eigenvalues();
        assert!(eig.min() > 0.0, "M not positive definite: {eig}");

        // T = ½ q̇ᵀ M q̇ (velocities propagated independently of the CRBA).
        let t = model.kinetic_energy(&q, &qd);
        let qdv = DVector::from_column_slice(&qd);
        assert!(close(t, 0.5 * qdv.dot(&(&m * &qdv)), 1e-10));

        // Central differences: G = ∂V/∂q, Ṁ = C + Cᵀ.
        let h = 1e-5;
        let mut mp = DMatrix::zeros(n, n);
        let mut mm = DMatrix::zeros(n, n);
        let qp: Vec<f64> = (0..n).map(|i| q[i] + h * qd[i]).collect();
        let qm: Vec<f64> = (0..n).map(|i| q[i] - h * qd[i]).collect();
        model.crba(&qp, &mut mp);
        model.crba(&qm, &mut mm);
        let mdot = (mp - mm) / (2.0 * h);
        assert_mat_close(&mdot, &(&c + c.transpose()), 1e-7, "Ṁ = C + Cᵀ");
        for i in 0..n {
            let mut qa = q.clone();
            qa[i] += h;
            let vp = model.potential_energy(&qa);
            qa[i] -= 2.0 * h;
            let vm = model.potential_energy(&qa);
            assert!(close((vp - vm) / (2.0 * h), g[i], 1e-7), "∂V/∂q{i} vs G");
        }

        // Power balance: d/dt (T + V) = q̇ᵀ τ along the motion (q̇, q̈), by central differences.
        let h = 1e-4;
        let mut energy = |s: f64| {
            let qs: Vec<f64> = (0..n)
                .map(|i| q[i] + s * qd[i] + 0.5 * s * s * qdd[i])
                .collect();
            let qds: Vec<f64> = (0..n).map(|i| qd[i] + s * qdd[i]).collect();
            model.kinetic_energy(&qs, &qds) + model.potential_energy(&qs)
        };
        let de = (energy(h) - energy(-h)) / (2.0 * h);
        let power: f64 = (0..n).map(|i| qd[i] * tau[i]).sum();
        assert!(close(de, power, 1e-6), "d/dt(T+V) = {de}, q̇ᵀτ = {power}");
    }
}

#[test]
fn rnea_crba_consistent_on_random_chain() {
    for seed in 10..14 {
        check_consistency(&fixtures::random_arm(seed, 6, false), seed);
    }
}

#[test]
fn rnea_crba_consistent_on_random_tree() {
    for seed in 20..24 {
        let arm = fixtures::random_arm(seed, 7, true);
        let roots = arm.bodies.iter().filter(|b| b.parent.is_none()).count();
        let leaves = (0..7)
            .filter(|&i| arm.bodies.iter().all(|b| b.parent != Some(i)))
            .count();
        assert!(leaves > 1 || roots > 1, "seed {seed} did not branch");
        check_consistency(&arm, seed);
        // Bodies on different branches do not couple.
        let m = oracle::crba(&arm, &arm.theta_nominal(), &[0.1; 7]);
        let model = NumericModel::new(&arm, &arm.theta_nominal());
        for i in 0..7 {
            for j in 0..7 {
                if !model.is_ancestor(i, j) && !model.is_ancestor(j, i) {
                    assert_eq!(m[(i, j)], 0.0);
                }
            }
        }
    }
}

#[test]
fn regressor_reproduces_inverse_dynamics() {
    let arm = fixtures::random_arm(30, 6, true);
    assert!(arm.params.len() >= 3);
    let mut rng = ChaCha8Rng::seed_from_u64(30);
    let (q, qd, qdd) = random_state(&mut rng, 6);
    let (y, y0) = oracle::regressor(&arm, &q, &qd, &qdd);
    let theta: Vec<f64> = arm
        .params
        .iter()
        .map(|p| rng.random_range(p.min..p.max))
        .collect();
    let pred = &y * DVector::from_column_slice(&theta);
    let pred: Vec<f64> = (0..6).map(|i| pred[i] + y0[i]).collect();
    assert_vec_close(
        &pred,
        &oracle::inverse_dynamics(&arm, &theta, &q, &qd, &qdd),
        1e-10,
        "Y θ + y0",
    );
}

#[test]
fn friction_is_viscous_plus_coulomb() {
    let mut arm = fixtures::random_arm(40, 3, false);
    for (i, b) in arm.bodies.iter_mut().enumerate() {
        b.viscous = armgen_gen::model::Affine::known(1.0 + i as f64);
        b.coulomb = armgen_gen::model::Affine::known(0.5);
    }
    let theta = arm.theta_nominal();
    let f = oracle::friction(&arm, &theta, &[2.0, 0.0, -0.5]);
    assert_vec_close(&f, &[2.0 + 0.5, 0.0, -1.5 - 0.5], 1e-15, "friction");
}

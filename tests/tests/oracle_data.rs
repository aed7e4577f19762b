//! The bundled arms written from published data (PUMA 560, Franka Emika Panda), read through
//! `armgen_gen::describe` and checked with the independent numeric oracle against values derived
//! by hand or printed in the sources.

// Component-by-component comparisons of small vectors and matrices read best with indices.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use armgen_gen::describe::{self, UrdfOptions};
use armgen_gen::model::{Arm, Pose};
use armgen_tests::oracle::{self, NumericModel};

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

fn load(rel: &str) -> Arm {
    let p = path(rel);
    match describe::load(&p) {
        Ok((arm, _)) => arm,
        Err(e) => panic!("{}", e.render(std::fs::read_to_string(&p).ok().as_deref())),
    }
}

fn puma() -> Arm {
    load("generated/src/puma560/arm.toml")
}

fn panda() -> Arm {
    load("generated/src/panda/arm.urdf")
}

fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tolerance {tol})");
}

fn assert_pose(p: &Pose, rot: [[f64; 3]; 3], trans: [f64; 3], tol: f64, what: &str) {
    for i in 0..3 {
        assert_close(p.trans[i], trans[i], tol, &format!("{what} position[{i}]"));
        for j in 0..3 {
            assert_close(
                p.rot[i][j],
                rot[i][j],
                tol,
                &format!("{what} rot[{i}][{j}]"),
            );
        }
    }
}

/// A uniformly random configuration inside the arm's region box.
fn random_q(arm: &Arm, rng: &mut ChaCha8Rng) -> Vec<f64> {
    arm.region
        .q
        .iter()
        .map(|&[lo, hi]| rng.random_range(lo..hi))
        .collect()
}

// ---------------------------------------------------------------------------------------------
// PUMA 560

/// Standard DH of the PUMA (a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318, α = π/2, 0,
/// −π/2, π/2, −π/2, 0), multiplied out by hand: the wrist centre (origin of frames 4-6) is
///   x = c1 (a2 c2 + a3 c23 − d4 s23) + d3 s1,
///   y = s1 (a2 c2 + a3 c23 − d4 s23) − d3 c1,
///   z = a2 s2 + a3 s23 + d4 c23.
fn puma_wrist(q: &[f64]) -> [f64; 3] {
    let (a2, a3, d3, d4) = (0.4318, 0.0203, 0.15005, 0.4318);
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let (s23, c23) = (q[1] + q[2]).sin_cos();
    let r = a2 * c2 + a3 * c23 - d4 * s23;
    [
        c1 * r + d3 * s1,
        s1 * r - d3 * c1,
        a2 * s2 + a3 * s23 + d4 * c23,
    ]
}

/// Corke's named PUMA poses (`mdl_puma560.m`): qz (zero), qr (ready), qs (stretched), qn (nominal).
const QZ: [f64; 6] = [0.0; 6];
const QR: [f64; 6] = [0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, 0.0];
const QS: [f64; 6] = [0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0];
const QN: [f64; 6] = [0.0, FRAC_PI_4, PI, 0.0, FRAC_PI_4, 0.0];

#[test]
fn puma_forward_kinematics_matches_hand_derived_dh() {
    let arm = puma();
    assert_eq!(arm.dof(), 6);
    // Rotations multiplied out by hand from the DH frames: at qz every frame is parallel to the
    // base; at qn (θ23 = 5π/4, θ5 = π/4) the tool frame has x6 = −z0, y6 = y0, z6 = x0.
    let fk = oracle::forward_kinematics(&arm, &QZ);
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert_pose(&fk[5], identity, [0.4521, -0.15005, 0.4318], 1e-12, "qz");
    let fk = oracle::forward_kinematics(&arm, &QN);
    let r = 0.5f64.sqrt();
    let x = 0.4318 * r - 0.0203 * r + 0.4318 * r; // a2 c2 + a3 c23 − d4 s23
    let z = 0.4318 * r - 0.0203 * r - 0.4318 * r; // a2 s2 + a3 s23 + d4 c23
    let tool = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]];
    assert_pose(&fk[5], tool, [x, -0.15005, z], 1e-12, "qn");
    // Corke's toolbox prints fkine(qn) translation (0.5963, −0.1501, −0.0144).
    assert_close(x, 0.5963, 5e-5, "qn x");
    assert_close(z, -0.0144, 5e-5, "qn z");
    // Random configurations: wrist centre against the closed form.
    let mut rng = ChaCha8Rng::seed_from_u64(560);
    for _ in 0..50 {
        let q = random_q(&arm, &mut rng);
        let fk = oracle::forward_kinematics(&arm, &q);
        let w = puma_wrist(&q);
        for k in 3..6 {
            for i in 0..3 {
                assert_close(fk[k].trans[i], w[i], 1e-12, "wrist centre");
            }
        }
    }
}

/// Gravity torques at Corke's named poses, as printed by his toolbox (`p560.gravload(q)`, shown
/// in Corke, *Robotics, Vision and Control*, 2011, ch. 9) from the same inertial table. Gravity
/// depends only on masses and CoMs, which the bundled file keeps exactly as tabulated.
#[test]
fn puma_gravity_matches_published_toolbox_values() {
    let arm = puma();
    let theta = arm.theta_nominal();
    let cases: [(&[f64; 6], [f64; 6]); 4] = [
        (&QZ, [0.0, 37.4837, 0.2489, 0.0, 0.0, 0.0]),
        (&QR, [0.0, -0.7752, 0.2489, 0.0, 0.0, 0.0]),
        (&QS, [0.0, 46.0069, 8.7722, 0.0, 0.0283, 0.0]),
        (&QN, [0.0, 31.6399, 6.0351, 0.0, 0.0283, 0.0]),
    ];
    for (q, expect) in cases {
        let g = oracle::gravity(&arm, &theta, q);
        for i in 0..6 {
            assert_close(g[i], expect[i], 6e-5, &format!("G{} at {q:?}", i + 1));
        }
    }
}

/// The joint-space inertia at qn, as printed by Corke's toolbox (`p560.inertia(qn)`, same source,
/// armature inertias Jm·G² on the diagonal included, as in the arm file), plus the effect of the
/// link-3 ixx correction documented in the file (+0.008 kg·m² about the link-3 x axis, which at
/// qn is (−1, 0, −1)/√2 in base axes: only M11 changes, by 0.008/2).
#[test]
fn puma_inertia_matches_published_toolbox_values() {
    let arm = puma();
    let m = oracle::crba(&arm, &arm.theta_nominal(), &QN);
    #[rustfmt::skip]
    let published = DMatrix::from_row_slice(6, 6, &[
         3.6594, -0.4044,  0.1006, -0.0025,  0.0000, -0.0000,
        -0.4044,  4.4137,  0.3509,  0.0000,  0.0024,  0.0000,
         0.1006,  0.3509,  0.9378,  0.0000,  0.0015,  0.0000,
        -0.0025,  0.0000,  0.0000,  0.1925,  0.0000,  0.0000,
         0.0000,  0.0024,  0.0015,  0.0000,  0.1713,  0.0000,
        -0.0000,  0.0000,  0.0000,  0.0000,  0.0000,  0.1941,
    ]);
    let mut expect = published;
    expect[(0, 0)] += 0.004;
    for i in 0..6 {
        for j in 0..6 {
            assert_close(
                m[(i, j)],
                expect[(i, j)],
                1.2e-4,
                &format!("M[{i}][{j}] at qn"),
            );
        }
    }
}

#[test]
fn puma_parameters_and_mass() {
    let arm = puma();
    let names: Vec<&str> = arm.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["link2_m", "link3_m", "link4_m", "link5_m", "link6_m"]
    );
    for p in &arm.params {
        assert_close(p.min, 0.8 * p.nominal, 1e-12, &p.name);
        assert_close(p.max, 1.2 * p.nominal, 1e-12, &p.name);
    }
    let theta = arm.theta_nominal();
    let total: f64 = arm.bodies.iter().map(|b| b.inertia[0].eval(&theta)).sum();
    assert_close(
        total,
        0.01 + 17.4 + 4.8 + 0.82 + 0.34 + 0.09,
        1e-12,
        "total mass",
    );
}

// ---------------------------------------------------------------------------------------------
// Franka Emika Panda

#[test]
fn panda_flange_at_zero() {
    let arm = panda();
    assert_eq!(arm.dof(), 7);
    let names: Vec<&str> = arm.bodies.iter().map(|b| b.joint_name.as_str()).collect();
    assert_eq!(
        names,
        [
            "panda_joint1",
            "panda_joint2",
            "panda_joint3",
            "panda_joint4",
            "panda_joint5",
            "panda_joint6",
            "panda_joint7"
        ]
    );
    let fk = oracle::forward_kinematics(&arm, &[0.0; 7]);
    // The link-7 frame (MDH frame 7) at q = 0: x along base x, z pointing down, at the wrist.
    let down = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    assert_pose(
        &fk[6],
        down,
        [0.088, 0.0, 0.333 + 0.316 + 0.384],
        1e-12,
        "link 7",
    );
    // The flange is d = 0.107 further along z7: z = 0.333 + 0.316 + 0.384 − 0.107 = 0.926 m.
    let flange = fk[6].compose(&Pose::translation(0.0, 0.0, 0.107));
    assert_pose(&flange, down, [0.088, 0.0, 0.926], 1e-12, "flange");
    // Elbow frames 4 (at a3 = 0.0825 off the axis) and 5 (back on it) at q = 0.
    assert_close(fk[3].trans[0], 0.0825, 1e-12, "frame 4 x");
    assert_close(fk[3].trans[2], 0.333 + 0.316, 1e-12, "frame 4 z");
    assert_close(fk[4].trans[0], 0.0, 1e-12, "frame 5 x");
    assert_close(fk[4].trans[2], 0.333 + 0.316 + 0.384, 1e-12, "frame 5 z");
}

#[test]
fn panda_masses_and_merged_hand() {
    let arm = panda();
    let theta = arm.theta_nominal();
    let links = [
        4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522,
    ];
    let hand = 0.73 + 2.0 * 0.015;
    for (i, b) in arm.bodies.iter().enumerate() {
        let expect = links[i] + if i == 6 { hand } else { 0.0 };
        assert_close(b.inertia[0].eval(&theta), expect, 1e-12, &b.name);
    }
    let total: f64 = arm.bodies.iter().map(|b| b.inertia[0].eval(&theta)).sum();
    // Franka's datasheet gives about 18 kg for the whole arm including the 0.63 kg base link.
    assert!(
        (15.0..19.0).contains(&total),
        "total moving mass {total} kg"
    );
    // The hand, fingers and TCP (fixed joints, one named literally `${prefix}joint_eef`) are
    // merged into link 7: its first moment is hand-computed from the mounting transforms
    // (flange Tz(0.107), hand Rz(−π/4), fingers 0.0584 above the hand).
    let r = 0.5f64.sqrt();
    let h = [
        0.735522 * 1.0517e-02 + 0.73 * (-0.01 * r),
        0.735522 * -4.252e-03 + 0.73 * (0.01 * r),
        0.735522 * 6.1597e-02 + 0.73 * (0.107 + 0.03) + 0.03 * (0.107 + 0.0584),
    ];
    for k in 0..3 {
        assert_close(
            arm.bodies[6].inertia[1 + k].eval(&theta),
            h[k],
            1e-12,
            "link 7 first moment",
        );
    }
    let src = std::fs::read_to_string(path("generated/src/panda/arm.urdf")).unwrap();
    assert!(src.contains("name=\"${prefix}joint_eef\""));
    assert_eq!(
        armgen_gen::model::ident("${prefix}joint_eef"),
        "prefix_joint_eef"
    );
    let names: Vec<&str> = arm.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names.len(), 8, "{names:?}");
    assert_eq!(names[7], "panda_hand_m");
}

/// Gaz et al. publish their identified model as code (github.com/marcocognetti/
/// FrankaEmikaPandaDynModel, `matlab/dyn_model_panda/get_GravityVector.m`, g0 = 9.80665, arm
/// without hand). The values below were obtained by evaluating that published expression at three
/// configurations. It is built from the identified dynamic coefficients, which the retrieved
/// physical parameters in the URDF reproduce only approximately, so agreement is to a few tenths
/// of a percent of the shoulder torques, not to rounding.
#[test]
fn panda_gravity_agrees_with_gaz_et_al_published_model() {
    let src = std::fs::read_to_string(path("generated/src/panda/arm.urdf")).unwrap();
    // Strip the hand and fingers (not part of Gaz et al.'s model).
    let mut bare = src.clone();
    for link in ["panda_hand", "panda_leftfinger", "panda_rightfinger"] {
        let open = format!("<link name=\"{link}\">");
        let start = bare.find(&open).expect(link);
        let end = start + bare[start..].find("</link>").unwrap() + "</link>".len();
        bare.replace_range(start..end, &format!("<link name=\"{link}\"/>"));
    }
    bare = bare.replace(
        "<mass link=\"panda_hand\" min_factor=\"0.8\" max_factor=\"1.2\"/>",
        "",
    );
    let opts = UrdfOptions {
        gravity: Some([0.0, 0.0, -9.80665]),
        name: None,
    };
    let arm = describe::parse_urdf("panda-bare.urdf", &bare, &opts)
        .unwrap_or_else(|e| panic!("{}", e.render(Some(&bare))));
    let theta = arm.theta_nominal();
    let cases: [([f64; 7], [f64; 7]); 3] = [
        (
            [
                0.0,
                -FRAC_PI_4,
                0.0,
                -3.0 * FRAC_PI_4,
                0.0,
                FRAC_PI_2,
                FRAC_PI_4,
            ],
            [
                0.0,
                -1.73875684,
                -0.66825793,
                18.52397994,
                0.71581432,
                1.67136793,
                0.0,
            ],
        ),
        (
            [0.5, 0.3, -0.2, -2.0, 0.4, 2.0, 0.7],
            [
                0.0,
                -32.44980531,
                -1.28286696,
                17.42437591,
                0.46720193,
                1.34236262,
                -0.00094290,
            ],
        ),
        (
            [-1.0, 1.0, 1.0, -1.0, 1.0, 1.0, 1.0],
            [
                0.0,
                -41.83569624,
                14.45033022,
                12.95177568,
                1.16660272,
                -0.35810260,
                -0.03801359,
            ],
        ),
    ];
    for (q, published) in cases {
        let g = oracle::gravity(&arm, &theta, &q);
        for i in 0..7 {
            assert_close(
                g[i],
                published[i],
                0.1,
                &format!("G{} at {q:?} (oracle {g:?})", i + 1),
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Both arms

fn check_mass_matrix(arm: &Arm, seed: u64) {
    let n = arm.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let thetas = [
        arm.theta_nominal(),
        arm.params.iter().map(|p| p.min).collect(),
        arm.params.iter().map(|p| p.max).collect(),
    ];
    for theta in &thetas {
        let mut model = NumericModel::new(arm, theta);
        let mut m = DMatrix::zeros(n, n);
        for _ in 0..100 {
            let q = random_q(arm, &mut rng);
            model.crba(&q, &mut m);
            assert!(
                (&m - m.transpose()).amax() <= 1e-14 * m.amax(),
                "M not symmetric at {q:?}"
            );
            let eig = m.clone().symmetric_eigenvalues();
            assert!(eig.min() > 0.0, "M not positive definite at {q:?}: {eig}");
            assert!(m.clone().cholesky().is_some());
        }
    }
}

#[test]
fn mass_matrices_are_symmetric_positive_definite() {
    check_mass_matrix(&puma(), 1);
    check_mass_matrix(&panda(), 2);
}

/// RK4 simulation of q̈ = M⁻¹(τ − C q̇ − G) under a smooth input τ = G(q) + a(t), with the input work
/// W = ∫ q̇ᵀτ dt integrated alongside: T + V − (T₀ + V₀) must equal W (no friction in the oracle's
/// RNEA). Also checks d/dt(T + V) = q̇ᵀτ pointwise, by central differences of the trajectory.
fn check_energy(arm: &Arm, q0: &[f64], amplitude: f64) {
    let n = arm.dof();
    let theta = arm.theta_nominal();
    let mut model = NumericModel::new(arm, &theta);
    let mut m0 = DMatrix::zeros(n, n);
    model.crba(q0, &mut m0);
    // Gravity compensation along the motion plus a smooth excitation of about `amplitude` rad/s²
    // per joint (scaled by the diagonal of M(q0), so the light wrists do not spin up), with a
    // different phase on each joint.
    let tau_of = |model: &mut NumericModel, t: f64, q: &[f64]| -> Vec<f64> {
        let mut g = vec![0.0; n];
        model.gravity_torque(q, &mut g);
        (0..n)
            .map(|i| g[i] + amplitude * m0[(i, i)] * (2.0 * PI * 1.3 * t + 0.7 * i as f64).sin())
            .collect()
    };
    // State: q, q̇, W.
    let deriv = |model: &mut NumericModel, t: f64, x: &[f64]| -> Vec<f64> {
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        let tau = tau_of(model, t, q);
        let mut m = DMatrix::zeros(n, n);
        model.crba(q, &mut m);
        let mut h = vec![0.0; n];
        model.bias(q, qd, &mut h);
        let rhs = DVector::from_iterator(n, (0..n).map(|i| tau[i] - h[i]));
        let qdd = m.cholesky().expect("M positive definite").solve(&rhs);
        let mut dx = Vec::with_capacity(2 * n + 1);
        dx.extend_from_slice(qd);
        dx.extend(qdd.iter());
        dx.push((0..n).map(|i| qd[i] * tau[i]).sum());
        dx
    };
    let energy = |model: &mut NumericModel, x: &[f64]| {
        model.kinetic_energy(&x[..n], &x[n..2 * n]) + model.potential_energy(&x[..n])
    };

    let dt = 5e-4;
    let mut x: Vec<f64> = q0
        .iter()
        .copied()
        .chain(std::iter::repeat_n(0.0, n + 1))
        .collect();
    let e0 = energy(&mut model, &x);
    let (mut worst, mut scale) = (0.0f64, 1.0f64);
    let mut t = 0.0;
    for _ in 0..1000 {
        let k1 = deriv(&mut model, t, &x);
        let x2: Vec<f64> = x.iter().zip(&k1).map(|(a, k)| a + 0.5 * dt * k).collect();
        let k2 = deriv(&mut model, t + 0.5 * dt, &x2);
        let x3: Vec<f64> = x.iter().zip(&k2).map(|(a, k)| a + 0.5 * dt * k).collect();
        let k3 = deriv(&mut model, t + 0.5 * dt, &x3);
        let x4: Vec<f64> = x.iter().zip(&k3).map(|(a, k)| a + dt * k).collect();
        let k4 = deriv(&mut model, t + dt, &x4);
        for i in 0..x.len() {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += dt;
        let e = energy(&mut model, &x);
        let work = x[2 * n];
        let kinetic = model.kinetic_energy(&x[..n], &x[n..2 * n]);
        scale = scale.max(kinetic).max(work.abs()).max((e - e0).abs());
        worst = worst.max((e - e0 - work).abs());
    }
    assert!(
        worst <= 1e-8 * scale,
        "energy balance error {worst} J (scale {scale} J)"
    );
    // The arm really moved.
    let moved: f64 = (0..n).map(|i| (x[i] - q0[i]).abs()).fold(0.0, f64::max);
    assert!(moved > 1e-3, "the simulation did not move ({moved} rad)");

    // Pointwise power balance at the final state.
    let (q, qd) = (x[..n].to_vec(), x[n..2 * n].to_vec());
    let qdd = {
        let d = deriv(&mut model, t, &x);
        d[n..2 * n].to_vec()
    };
    let tau = tau_of(&mut model, t, &q);
    let mut along = |s: f64| {
        let xs: Vec<f64> = (0..n)
            .map(|i| q[i] + s * qd[i] + 0.5 * s * s * qdd[i])
            .chain((0..n).map(|i| qd[i] + s * qdd[i]))
            .collect();
        energy(&mut model, &xs)
    };
    // Central differences at h and h/2, Richardson-extrapolated (error O(h⁴)).
    let h = 1e-3;
    let d1 = (along(h) - along(-h)) / (2.0 * h);
    let d2 = (along(0.5 * h) - along(-0.5 * h)) / h;
    let de = (4.0 * d2 - d1) / 3.0;
    let power: f64 = (0..n).map(|i| qd[i] * tau[i]).sum();
    assert!(
        (de - power).abs() <= 1e-8 * (1.0 + power.abs()),
        "d/dt(T+V) = {de}, q̇ᵀτ = {power}"
    );
}

#[test]
fn energy_balance_along_simulations() {
    check_energy(&puma(), &[0.3, 0.8, -2.5, 0.4, 0.6, -0.3], 5.0);
    check_energy(&panda(), &[0.2, -0.5, 0.1, -2.0, 0.3, 1.6, 0.5], 5.0);
}

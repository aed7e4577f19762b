//! Unit tests of the derivation on hand-built arms against closed forms; the workspace tests
//! compare every bundled arm against an independent numeric RNEA.

use super::*;
use crate::model::{Affine, Body, JointKind, Param, ParamKind, Pose, Region};
use crate::sym::eval::Env;
use rand::{Rng, SeedableRng};

/// The book's two-link planar arm (Lewis et al. Example 3.2.2): point masses at the link tips,
/// standard DH with a = 1 m, masses θ = [m1, m2].
pub(crate) fn two_link() -> Arm {
    let body = |i: usize| Body {
        name: format!("link{}", i + 1),
        joint_name: format!("joint{}", i + 1),
        parent: i.checked_sub(1),
        kind: JointKind::Revolute,
        pre: Pose::IDENTITY,
        axis: [0.0, 0.0, 1.0],
        post: Pose::translation(1.0, 0.0, 0.0),
        offset: 0.0,
        inertia: std::array::from_fn(|k| {
            if k == 0 {
                Affine::param(i, 1.0)
            } else {
                Affine::known(0.0)
            }
        }),
        viscous: Affine::known(0.0),
        coulomb: Affine::known(0.0),
        armature: Affine::known(0.0),
        limits: None,
        speed_limit: None,
        effort_limit: None,
    };
    let param = |i: usize, nominal: f64| Param {
        name: format!("link{}_m", i + 1),
        kind: ParamKind::Mass { body: i },
        nominal,
        min: nominal * 0.5,
        max: nominal * 1.5,
    };
    Arm {
        name: "two_link".into(),
        source: "test".into(),
        description: String::new(),
        gravity: [0.0, -9.8, 0.0],
        bodies: vec![body(0), body(1)],
        params: vec![param(0, 0.8), param(1, 2.3)],
        motors: None,
        elasticity: None,
        warnings: Vec::new(),
        control_period: None,
        sampling: Default::default(),
        region: Region {
            q: vec![[-3.2, 3.2]; 2],
            qd: vec![5.0; 2],
            ..Region::default()
        },
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn two_link_matches_closed_form() {
    let arm = two_link();
    let d = derive(&arm);
    let (a1, a2, g) = (1.0, 1.0, 9.8);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    for _ in 0..1000 {
        let mut env = Env::zeros(2, 2);
        for i in 0..2 {
            env.q[i] = rng.random_range(-3.2..3.2);
            env.qd[i] = rng.random_range(-4.0..4.0);
            env.qdd[i] = rng.random_range(-9.0..9.0);
        }
        env.theta = vec![rng.random_range(0.4..1.2), rng.random_range(1.5..3.5)];
        let (m1, m2) = (env.theta[0], env.theta[1]);
        let (q1, q2) = (env.q[0], env.q[1]);
        let (qd1, qd2) = (env.qd[0], env.qd[1]);
        let (c1, c2, s2, c12) = (q1.cos(), q2.cos(), q2.sin(), (q1 + q2).cos());
        let m = [
            (m1 + m2) * a1 * a1 + m2 * a2 * a2 + 2.0 * m2 * a1 * a2 * c2,
            m2 * a2 * a2 + m2 * a1 * a2 * c2,
            m2 * a2 * a2 + m2 * a1 * a2 * c2,
            m2 * a2 * a2,
        ];
        let k = m2 * a1 * a2 * s2;
        let c = [-k * qd2, -k * (qd1 + qd2), k * qd1, 0.0];
        let gv = [
            (m1 + m2) * g * a1 * c1 + m2 * g * a2 * c12,
            m2 * g * a2 * c12,
        ];
        let got_m = d.graph.eval_all(&d.mass_matrix, &env);
        let got_c = d.graph.eval_all(&d.coriolis, &env);
        let got_g = d.graph.eval_all(&d.gravity, &env);
        let got_tau = d.graph.eval_all(&d.inverse_dynamics, &env);
        for i in 0..4 {
            assert!(
                close(got_m[i], m[i], 1e-12),
                "M[{i}] {} vs {}",
                got_m[i],
                m[i]
            );
            assert!(
                close(got_c[i], c[i], 1e-12),
                "C[{i}] {} vs {}",
                got_c[i],
                c[i]
            );
        }
        for i in 0..2 {
            assert!(close(got_g[i], gv[i], 1e-12));
            let tau = (0..2)
                .map(|j| (m[i * 2 + j]) * env.qdd[j] + c[i * 2 + j] * env.qd[j])
                .sum::<f64>()
                + gv[i];
            assert!(
                close(got_tau[i], tau, 1e-12),
                "tau[{i}] {} vs {tau}",
                got_tau[i]
            );
        }
        // τ = Y θ exactly (no known part: both masses are parameters).
        let y = d.graph.eval_all(&d.regressor, &env);
        let tau0 = d.graph.eval_all(&d.known_torque, &env);
        for i in 0..2 {
            let yt = y[i * 2] * m1 + y[i * 2 + 1] * m2 + tau0[i];
            assert!(close(yt, got_tau[i], 1e-12));
            assert!(tau0[i].abs() < 1e-12);
        }
        // The book's plain regressor W (Lewis et al. (2004) Example 3.2.2): W11, W12, W21 = 0, W22.
        let (qdd1, qdd2) = (env.qdd[0], env.qdd[1]);
        let w11 = a1 * a1 * qdd1 + g * a1 * c1;
        let w12 = (a1 * a1 + 2.0 * a1 * a2 * c2 + a2 * a2) * qdd1 + (a2 * a2 + a1 * a2 * c2) * qdd2
            - a1 * a2 * s2 * (2.0 * qd1 * qd2 + qd2 * qd2)
            + g * a1 * c1
            + g * a2 * c12;
        let w22 = (a2 * a2 + a1 * a2 * c2) * qdd1
            + a2 * a2 * qdd2
            + a1 * a2 * s2 * qd1 * qd1
            + g * a2 * c12;
        for (got, want) in y.iter().zip([w11, w12, 0.0, w22]) {
            assert!(close(*got, want, 1e-12), "{got} vs {want}");
        }
    }
    assert_eq!(d.base.rank(), 2);
}

#[test]
fn energy_gradient_is_gravity_and_mdot_minus_2c_is_skew() {
    let arm = two_link();
    let mut d = derive(&arm);
    let dv: Vec<Ex> = (0..2)
        .map(|i| d.graph.diff(d.potential_energy, Var::Q(i as u16)))
        .collect();
    let mut env = Env::zeros(2, 2);
    env.q = vec![0.4, -1.3];
    env.qd = vec![0.7, 2.1];
    env.theta = vec![0.8, 2.3];
    let gv = d.graph.eval_all(&d.gravity, &env);
    let grad = d.graph.eval_all(&dv, &env);
    for i in 0..2 {
        assert!(close(gv[i], grad[i], 1e-12), "{} vs {}", gv[i], grad[i]);
    }
    let md = d.graph.eval_all(&d.mass_matrix_dot, &env);
    let c = d.graph.eval_all(&d.coriolis, &env);
    for i in 0..2 {
        for j in 0..2 {
            let nij = md[i * 2 + j] - 2.0 * c[i * 2 + j];
            let nji = md[j * 2 + i] - 2.0 * c[j * 2 + i];
            assert!((nij + nji).abs() < 1e-12);
        }
    }
}

/// A 3D tree: a revolute root with a tilted axis, a prismatic child and a revolute sibling with an
/// offset, rotated fixed transforms, full inertia tensors and a parameter in both kinds of body.
pub(crate) fn tilted_tree() -> Arm {
    let mut arm = two_link();
    let full = |k: f64| -> [Affine; 10] {
        let v = [
            1.3 * k,
            0.11 * k,
            -0.07 * k,
            0.05 * k,
            0.09 * k,
            0.004 * k,
            0.08 * k,
            -0.003 * k,
            0.002 * k,
            0.05 * k,
        ];
        v.map(Affine::known)
    };
    arm.bodies[0].axis = [0.0, 0.6, 0.8];
    arm.bodies[0].pre = Pose::from_xyz_rpy([0.1, 0.2, 0.3], [0.3, -0.2, 0.5]);
    arm.bodies[0].post = Pose::from_xyz_rpy([0.2, 0.0, 0.1], [0.1, 0.4, -0.3]);
    arm.bodies[0].inertia = full(1.0);
    arm.bodies[1].kind = JointKind::Prismatic;
    arm.bodies[1].axis = [1.0, 0.0, 0.0];
    arm.bodies[1].pre = Pose::from_xyz_rpy([0.0, 0.1, 0.2], [0.0, 0.7, 0.2]);
    let mut third = arm.bodies[1].clone();
    third.name = "link3".into();
    third.joint_name = "joint3".into();
    third.parent = Some(0);
    third.kind = JointKind::Revolute;
    third.axis = [0.0, 0.0, 1.0];
    third.offset = 0.4;
    third.pre = Pose::from_xyz_rpy([0.3, -0.1, 0.0], [1.0, 0.0, 0.3]);
    third.inertia = full(0.7);
    third.inertia[0] = Affine {
        constant: 0.2,
        ..Affine::param(1, 1.0)
    };
    arm.bodies.push(third);
    arm.region.q.push([-3.2, 3.2]);
    arm.region.qd.push(5.0);
    arm
}

/// The CRBA mass matrix equals ∂τ/∂q̈ of the RNEA (exact, τ is linear in q̈) on [`tilted_tree`].
#[test]
fn crba_mass_matrix_is_the_rnea_derivative() {
    let arm = tilted_tree();
    let mut d = derive(&arm);
    let n = 3;
    let cols: Vec<Vec<Ex>> = (0..n)
        .map(|j| d.graph.diff_all(&d.inverse_dynamics, Var::Qdd(j as u16)))
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for _ in 0..200 {
        let mut env = Env::zeros(n, 2);
        for i in 0..n {
            env.q[i] = rng.random_range(-3.2..3.2);
            env.qd[i] = rng.random_range(-4.0..4.0);
        }
        env.theta = vec![rng.random_range(0.4..1.2), rng.random_range(1.5..3.5)];
        let m = d.graph.eval_all(&d.mass_matrix, &env);
        for (j, col) in cols.iter().enumerate() {
            let c = d.graph.eval_all(col, &env);
            for i in 0..n {
                assert!(
                    close(m[i * n + j], c[i], 1e-12),
                    "M[{i}][{j}] {} vs ∂τ/∂q̈ {}",
                    m[i * n + j],
                    c[i]
                );
            }
        }
    }
}

/// Both Coriolis matrices of an arm in one graph: (graph, ½ ∂h/∂q̇, composite recursion).
fn both_coriolis(arm: &Arm) -> (Graph, Vec<Ex>, Vec<Ex>) {
    let mut graph = Graph::new();
    let frames = rnea::JointFrames::new(arm);
    let mut alg = Alg { g: &mut graph };
    let links = rnea::links(&mut alg, arm, &frames);
    let inertia = rnea::inertias(&mut alg, &frames);
    let qd: Vec<Ex> = (0..arm.dof())
        .map(|i| alg.g.var(Var::Qd(i as u16)))
        .collect();
    let by_diff = coriolis_by_diff(&mut alg, arm, &links, &inertia);
    let by_recursion = coriolis::coriolis(&mut alg, arm, &links, &inertia, &qd);
    (graph, by_diff, by_recursion)
}

fn bundled(file: &str) -> Arm {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../generated/src")
        .join(file);
    crate::describe::load(&path)
        .unwrap_or_else(|e| panic!("{file}: {}", e.message))
        .0
}

const BUNDLED: [&str; 5] = [
    "two_link/arm.toml",
    "rled_one_link/arm.toml",
    "rlfj_one_link/arm.toml",
    "puma560/arm.toml",
    "panda/arm.urdf",
];

/// The composite recursion gives the same C as ½ ∂h/∂q̇ (relative 1e-12 of the matrix's
/// largest entry) at random states and parameters, on every bundled arm and on a tree with a
/// prismatic joint and tilted axes.
#[test]
fn coriolis_recursion_matches_the_rnea_derivative() {
    let mut arms: Vec<Arm> = BUNDLED.iter().map(|f| bundled(f)).collect();
    arms.push(tilted_tree());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for arm in &arms {
        let (graph, by_diff, by_recursion) = both_coriolis(arm);
        let (n, p) = (arm.dof(), arm.params.len());
        for _ in 0..100 {
            let mut env = Env::zeros(n, p);
            for i in 0..n {
                env.q[i] = rng.random_range(-3.0..3.0);
                env.qd[i] = rng.random_range(-3.0..3.0);
            }
            for (j, par) in arm.params.iter().enumerate() {
                env.theta[j] = if par.max > par.min {
                    rng.random_range(par.min..par.max)
                } else {
                    par.nominal
                };
            }
            let a = graph.eval_all(&by_diff, &env);
            let b = graph.eval_all(&by_recursion, &env);
            let scale = a.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
            for k in 0..n * n {
                assert!(
                    (a[k] - b[k]).abs() <= 1e-12 * scale,
                    "{}: C[{}][{}] derivative {} vs recursion {}",
                    arm.name,
                    k / n,
                    k % n,
                    a[k],
                    b[k]
                );
            }
        }
    }
}

/// Prints both formulations' operation counts (`cargo test -p armgen-gen coriolis_costs --
/// --nocapture`); derive keeps the cheaper one.
#[test]
fn coriolis_costs() {
    for file in BUNDLED {
        let arm = bundled(file);
        let (graph, by_diff, by_recursion) = both_coriolis(&arm);
        let (a, b) = (graph.op_count(&by_diff), graph.op_count(&by_recursion));
        // Ṁ = C + Cᵀ of each, as derive builds it.
        let mut graph = graph;
        let n = arm.dof();
        let mdot = |g: &mut Graph, c: &[Ex]| -> crate::sym::schedule::OpCount {
            let m: Vec<Ex> = (0..n * n)
                .map(|k| g.add(c[k], c[(k % n) * n + k / n]))
                .collect();
            g.op_count(&m)
        };
        let (ma, mb) = (mdot(&mut graph, &by_diff), mdot(&mut graph, &by_recursion));
        println!(
            "{}: C derivative {}+{}, recursion {}+{}; Ṁ derivative {}+{}, recursion {}+{}",
            arm.name, a.mul, a.add, b.mul, b.add, ma.mul, ma.add, mb.mul, mb.add
        );
        let d = derive(&arm);
        let kept = d.graph.op_count(&d.coriolis).arithmetic();
        assert_eq!(kept, a.arithmetic().min(b.arithmetic()), "{}", arm.name);
    }
}

/// The forms of (∂τ/∂q, ∂τ/∂q̇) of an arm in one graph: (graph, exact derivatives of τ, the
/// recursion with motions carried down, with forces carried up), each the two matrices
/// concatenated.
fn both_derivatives(arm: &Arm) -> (Graph, Vec<Ex>, Vec<Ex>, Vec<Ex>) {
    use super::derivatives::Carry;
    let d = derive(arm);
    let mut graph = d.graph.clone();
    let n = arm.dof();
    let by_diff = super::derivatives(&mut graph, n, &d.inverse_dynamics, &d.friction, &d.coriolis);
    let frames = rnea::JointFrames::new(arm);
    let mut alg = Alg { g: &mut graph };
    let links = rnea::links(&mut alg, arm, &frames);
    let inertia = rnea::inertias(&mut alg, &frames);
    let cat = |(a, b): (Vec<Ex>, Vec<Ex>)| a.into_iter().chain(b).collect::<Vec<Ex>>();
    let rec = [Carry::MotionsDown, Carry::ForcesUp].map(|c| {
        cat(super::derivatives::derivatives(
            &mut alg,
            arm,
            &links,
            &inertia,
            &d.friction,
            c,
        ))
    });
    let [down, up] = rec;
    (graph, cat(by_diff), down, up)
}

/// The derivative recursion gives the exact derivatives of τ (relative 1e-12 of the largest
/// entry) at random states and parameters, on every bundled arm and on a tree with a prismatic
/// joint and tilted axes; prints both forms' operation counts (`cargo test -p armgen-gen
/// derivative_recursion -- --nocapture`), and derive keeps the cheaper.
#[test]
fn derivative_recursion_matches_exact_differentiation() {
    let mut arms: Vec<Arm> = BUNDLED.iter().map(|f| bundled(f)).collect();
    arms.push(tilted_tree());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    for arm in &arms {
        let (graph, by_diff, down, up) = both_derivatives(arm);
        let (n, p) = (arm.dof(), arm.params.len());
        for _ in 0..50 {
            let mut env = Env::zeros(n, p);
            for i in 0..n {
                env.q[i] = rng.random_range(-3.0..3.0);
                env.qd[i] = rng.random_range(-3.0..3.0);
                env.qdd[i] = rng.random_range(-3.0..3.0);
            }
            for (j, par) in arm.params.iter().enumerate() {
                env.theta[j] = if par.max > par.min {
                    rng.random_range(par.min..par.max)
                } else {
                    par.nominal
                };
            }
            let a = graph.eval_all(&by_diff, &env);
            let b = graph.eval_all(&down, &env);
            let c = graph.eval_all(&up, &env);
            let scale = a.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
            for k in 0..2 * n * n {
                assert!(
                    (a[k] - c[k]).abs() <= 1e-12 * scale,
                    "{}: entry {k} derivative {} vs forces-up recursion {}",
                    arm.name,
                    a[k],
                    c[k]
                );
                assert!(
                    (a[k] - b[k]).abs() <= 1e-12 * scale,
                    "{}: {}[{}][{}] derivative {} vs recursion {}",
                    arm.name,
                    ["∂τ/∂q", "∂τ/∂q̇"][k / (n * n)],
                    (k % (n * n)) / n,
                    k % n,
                    a[k],
                    b[k]
                );
            }
        }
        let [ca, cb, cc] = [&by_diff, &down, &up].map(|e| graph.op_count(e));
        println!(
            "{}: derivatives {}+{}, recursion (motions down) {}+{}, (forces up) {}+{}",
            arm.name, ca.mul, ca.add, cb.mul, cb.add, cc.mul, cc.add
        );
        let d = derive(arm);
        let all: Vec<Ex> = d.id_dq.iter().chain(&d.id_dqd).copied().collect();
        let kept = d.graph.op_count(&all).arithmetic();
        let least = [ca, cb, cc].iter().map(|c| c.arithmetic()).min().unwrap();
        assert_eq!(kept, least, "{}", arm.name);
    }
}

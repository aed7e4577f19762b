//! TOML overlays of vendor URDFs (`gen/tests/real-world/overlays/`): a locked joint and a payload
//! give the dynamics of independent descriptions of the same arm. A locked joint is checked
//! against the RNEA run on the raw URDF tree with the joint held at the locked value
//! (`armgen_tests::urdf_oracle`, which merges nothing), and against the URDF with the joint
//! turned `fixed` at that value (written here); a payload's parameters, set to a point mass's
//! standard parameters (computed here from its mass and centre of mass), give the dynamics of the
//! URDF with that point mass added as a link. All to 1e-10 at random states.

use std::path::{Path, PathBuf};

use armgen_gen::describe::{self, UrdfOptions};
use armgen_gen::model::{Arm, ParamKind};
use armgen_gen::sym::eval::Env;
use armgen_tests::oracle::NumericModel;
use armgen_tests::urdf_oracle::UrdfTree;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

fn corpus(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../gen/tests/real-world")
        .join(file)
}

fn read(file: &str) -> String {
    std::fs::read_to_string(corpus(file)).unwrap()
}

/// Parses an overlay written here over a corpus URDF.
fn overlay(text: &str, urdf: &str) -> Arm {
    describe::parse_overlay(
        "test.toml",
        text,
        urdf,
        &read(urdf),
        &UrdfOptions::default(),
    )
    .unwrap_or_else(|d| panic!("{}", d.render(Some(text))))
}

/// The symbolic M, C·q̇, G and τ (with friction) at one state.
struct Eval {
    m: DMatrix<f64>,
    cqd: Vec<f64>,
    g: Vec<f64>,
    tau: Vec<f64>,
}

fn eval(arm: &Arm, env: &Env) -> Eval {
    let n = arm.dof();
    let d = armgen_gen::dynamics::derive(arm);
    let m = d.graph.eval_all(&d.mass_matrix, env);
    let c = d.graph.eval_all(&d.coriolis, env);
    Eval {
        m: DMatrix::from_fn(n, n, |i, j| m[i * n + j]),
        cqd: (0..n)
            .map(|i| (0..n).map(|j| c[i * n + j] * env.qd[j]).sum())
            .collect(),
        g: d.graph.eval_all(&d.gravity, env),
        tau: d.graph.eval_all(&d.inverse_dynamics, env),
    }
}

/// The same quantities from the raw URDF tree, with `extra` joints (the locked ones) held at
/// their values with zero velocity and acceleration; rows and columns of the arm's joints only.
fn tree_eval(tree: &UrdfTree, arm: &Arm, env: &Env, extra: &[f64]) -> Eval {
    let n = arm.dof();
    let ext = |v: &[f64], fill: Option<&[f64]>| -> Vec<f64> {
        let mut out = v.to_vec();
        match fill {
            Some(f) => out.extend_from_slice(f),
            None => out.extend(std::iter::repeat_n(0.0, extra.len())),
        }
        out
    };
    let q = ext(&env.q, Some(extra));
    let zero = vec![0.0; q.len()];
    let mut m = DMatrix::zeros(n, n);
    for j in 0..n {
        let mut e = zero.clone();
        e[j] = 1.0;
        let col = tree.rnea(&q, &zero, &e, [0.0; 3], false);
        for i in 0..n {
            m[(i, j)] = col[i];
        }
    }
    let qd = ext(&env.qd, None);
    let qdd = ext(&env.qdd, None);
    Eval {
        m,
        cqd: tree.rnea(&q, &qd, &zero, [0.0; 3], false)[..n].to_vec(),
        g: tree.rnea(&q, &zero, &zero, arm.gravity, false)[..n].to_vec(),
        tau: tree.rnea(&q, &qd, &qdd, arm.gravity, true)[..n].to_vec(),
    }
}

/// The numeric RNEA/CRBA on the built model, at the state's θ.
fn model_eval(arm: &Arm, env: &Env) -> Eval {
    let n = arm.dof();
    let mut o = NumericModel::new(arm, &env.theta);
    let mut m = DMatrix::zeros(n, n);
    o.crba(&env.q, &mut m);
    let mut cqd = vec![0.0; n];
    o.coriolis_vector(&env.q, &env.qd, &mut cqd);
    let mut g = vec![0.0; n];
    o.gravity_torque(&env.q, &mut g);
    let mut tau = vec![0.0; n];
    o.rnea(&env.q, &env.qd, &env.qdd, &mut tau);
    let mut f = vec![0.0; n];
    o.friction(&env.qd, &mut f);
    for (t, f) in tau.iter_mut().zip(f) {
        *t += f;
    }
    Eval { m, cqd, g, tau }
}

/// Differences beyond 1e-10 (relative to the largest magnitude involved), as messages.
fn compare(what: &str, a: &Eval, b: &Eval) -> Vec<String> {
    let scale = 1.0
        + a.tau
            .iter()
            .chain(&a.g)
            .chain(a.m.iter())
            .fold(0.0f64, |s, x| s.max(x.abs()));
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-10 * scale;
    let mut bad = Vec::new();
    let n = a.tau.len();
    for i in 0..n {
        for j in 0..n {
            if !close(a.m[(i, j)], b.m[(i, j)]) {
                bad.push(format!(
                    "{what}: M[{i},{j}] {} vs {}",
                    a.m[(i, j)],
                    b.m[(i, j)]
                ));
            }
        }
        for (name, x, y) in [
            ("C q̇", a.cqd[i], b.cqd[i]),
            ("G", a.g[i], b.g[i]),
            ("τ", a.tau[i], b.tau[i]),
        ] {
            if !close(x, y) {
                bad.push(format!("{what}: {name}[{i}] {x} vs {y}"));
            }
        }
    }
    bad
}

fn random_env(arm: &Arm, rng: &mut rand_chacha::ChaCha8Rng) -> Env {
    let n = arm.dof();
    let mut env = Env::zeros(n, arm.params.len());
    for i in 0..n {
        let [lo, hi] = arm.region.q[i];
        env.q[i] = rng.random_range(lo..=hi);
        env.qd[i] = rng.random_range(-2.0..2.0);
        env.qdd[i] = rng.random_range(-3.0..3.0);
    }
    env.theta = arm.theta_nominal();
    env
}

/// The vendor Panda's finger joints, as the URDF has them, turned `fixed` at `v` (m): the
/// origin moves along the joint's axis (+y of the finger's joint frame, which for the second
/// finger is turned by π about z).
fn panda_fingers_fixed_at(v: f64) -> String {
    let text = read("overlays/panda-vendor.urdf");
    let f1 = r#"<joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>"#;
    let f2 = r#"<joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 3.141592653589793"/>"#;
    assert!(
        text.contains(f1) && text.contains(f2),
        "the vendor Panda changed"
    );
    let fixed1 = f1
        .replace("prismatic", "fixed")
        .replace("xyz=\"0 0 0.0584\"", &format!("xyz=\"0 {v} 0.0584\""));
    let fixed2 = f2
        .replace("prismatic", "fixed")
        .replace("xyz=\"0 0 0.0584\"", &format!("xyz=\"0 {} 0.0584\"", -v));
    text.replace(f1, &fixed1).replace(f2, &fixed2)
}

#[test]
fn locked_panda_fingers_match_the_raw_tree_and_the_file_with_fixed_fingers() {
    let (arm, _) = describe::load(&corpus("overlays/panda-fingers-locked.toml"))
        .unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(arm.dof(), 7, "the fingers are locked");
    assert!(arm.warnings.is_empty(), "{:?}", arm.warnings);
    assert!(arm.source.ends_with("panda-fingers-locked.toml"));
    // At 0.04 m the locked hand is the corpus's hand-edited `04-panda.urdf`.
    let edited = describe::load(&corpus("04-panda.urdf")).unwrap().0;
    let vendor = read("overlays/panda-vendor.urdf");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut failures = Vec::new();
    for v in [0.04, 0.0, 0.013] {
        let arm = if v == 0.04 {
            arm.clone()
        } else {
            overlay(
                &format!(
                    "urdf = \"overlays/panda-vendor.urdf\"\n\
                     lock = {{ panda_finger_joint1 = {v}, panda_finger_joint2 = {v} }}\n"
                ),
                "overlays/panda-vendor.urdf",
            )
        };
        let joints: Vec<String> = arm
            .bodies
            .iter()
            .map(|b| b.joint_name.clone())
            .chain(["panda_finger_joint1".into(), "panda_finger_joint2".into()])
            .collect();
        let tree = UrdfTree::parse(&vendor, &joints);
        let fixed = describe::parse_urdf(
            "fixed.urdf",
            &panda_fingers_fixed_at(v),
            &UrdfOptions::default(),
        )
        .unwrap();
        for _ in 0..3 {
            let env = random_env(&arm, &mut rng);
            let got = eval(&arm, &env);
            failures.extend(compare(
                &format!("lock {v}, raw tree"),
                &got,
                &tree_eval(&tree, &arm, &env, &[v, v]),
            ));
            failures.extend(compare(
                &format!("lock {v}, fixed file"),
                &got,
                &eval(&fixed, &env),
            ));
            failures.extend(compare(
                &format!("lock {v}, model oracle"),
                &got,
                &model_eval(&arm, &env),
            ));
            if v == 0.04 {
                failures.extend(compare(
                    "lock 0.04, 04-panda.urdf",
                    &got,
                    &eval(&edited, &env),
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_locked_revolute_joint_is_the_raw_tree_at_the_locked_angle() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let text = read("01-ur5.urdf");
    let mut failures = Vec::new();
    let mut taus = Vec::new();
    for v in [0.7, -2.1] {
        let arm = overlay(
            &format!("urdf = \"01-ur5.urdf\"\nlock = {{ wrist_2_joint = {v} }}\n"),
            "01-ur5.urdf",
        );
        assert_eq!(arm.dof(), 5);
        let joints: Vec<String> = arm
            .bodies
            .iter()
            .map(|b| b.joint_name.clone())
            .chain(["wrist_2_joint".into()])
            .collect();
        let tree = UrdfTree::parse(&text, &joints);
        let mut state = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..3 {
            let env = random_env(&arm, &mut state);
            let got = eval(&arm, &env);
            failures.extend(compare(
                &format!("lock {v}"),
                &got,
                &tree_eval(&tree, &arm, &env, &[v]),
            ));
            taus.push(got.tau);
        }
        let env = random_env(&arm, &mut rng);
        failures.extend(compare(
            &format!("lock {v}, model oracle"),
            &eval(&arm, &env),
            &model_eval(&arm, &env),
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The same states at the two angles: the lock value matters (the wrist's mass moves).
    assert!(taus[0]
        .iter()
        .zip(&taus[3])
        .any(|(a, b)| (a - b).abs() > 1e-6));
}

/// The ten standard parameters of a point mass `m` (kg) at `c` (m), written out again here:
/// `[m, m cx, m cy, m cz, ixx, ixy, iyy, ixz, iyz, izz]` about the frame origin, with
/// I = m (‖c‖² 1 − c cᵀ) (so `ixy` = −m cx cy, as URDF writes the tensor).
fn point_mass_params(m: f64, c: [f64; 3]) -> [f64; 10] {
    let i = |a: usize, b: usize| {
        let d = if a == b {
            c.iter().map(|x| x * x).sum::<f64>()
        } else {
            0.0
        };
        m * (d - c[a] * c[b])
    };
    [
        m,
        m * c[0],
        m * c[1],
        m * c[2],
        i(0, 0),
        i(0, 1),
        i(1, 1),
        i(0, 2),
        i(1, 2),
        i(2, 2),
    ]
}

/// The UR5 with a point mass `m` at `c` (in `tool0` coordinates) added as a link.
fn ur5_with_point_mass(m: f64, c: [f64; 3]) -> String {
    let link = format!(
        r#"  <link name="test_payload">
    <inertial>
      <origin xyz="{} {} {}" rpy="0 0 0"/>
      <mass value="{m}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="test_payload_joint" type="fixed">
    <parent link="tool0"/>
    <child link="test_payload"/>
  </joint>
</robot>"#,
        c[0], c[1], c[2]
    );
    read("01-ur5.urdf").replace("</robot>", &link)
}

const NAMES: [&str; 10] = [
    "m", "mcx", "mcy", "mcz", "ixx", "ixy", "iyy", "ixz", "iyz", "izz",
];

#[test]
fn a_payload_enters_the_dynamics_as_the_point_mass_it_stands_for() {
    let (arm, _) =
        describe::load(&corpus("overlays/ur5-payload.toml")).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(arm.control_period, Some(0.002));
    assert_eq!(
        arm.sampling,
        armgen_gen::model::Sampling {
            velocity: armgen_gen::model::Velocity::Difference,
            delay: true
        }
    );
    let names: Vec<String> = arm.params.iter().map(|p| p.name.clone()).collect();
    let want: Vec<String> = NAMES.iter().map(|n| format!("payload_{n}")).collect();
    assert_eq!(names, want);
    let tool_body = arm
        .bodies
        .iter()
        .position(|b| b.name == "wrist_3_link")
        .unwrap();
    for (k, p) in arm.params.iter().enumerate() {
        assert_eq!(
            p.kind,
            ParamKind::Payload {
                body: tool_body,
                which: k
            }
        );
    }
    let (mass, com) = ([0.0, 3.0], [[-0.05, 0.05], [-0.05, 0.05], [0.0, 0.1]]);

    // Every point mass in the ranges is inside the parameter box, and the box is no larger than
    // the point masses need: each bound is reached by one of them.
    let grid = |[lo, hi]: [f64; 2]| {
        let mut v = vec![lo, hi];
        if lo < 0.0 && hi > 0.0 {
            v.push(0.0);
        }
        v
    };
    let mut reached = [[false; 2]; 10];
    for &m in &grid(mass) {
        for &x in &grid(com[0]) {
            for &y in &grid(com[1]) {
                for &z in &grid(com[2]) {
                    for (k, v) in point_mass_params(m, [x, y, z]).into_iter().enumerate() {
                        let p = &arm.params[k];
                        assert!(
                            v >= p.min - 1e-15 && v <= p.max + 1e-15,
                            "{}: {v} outside",
                            p.name
                        );
                        reached[k][0] |= (v - p.min).abs() < 1e-15;
                        reached[k][1] |= (v - p.max).abs() < 1e-15;
                    }
                }
            }
        }
    }
    assert!(reached.iter().all(|r| r[0] && r[1]), "{reached:?}");
    let nominal = point_mass_params(1.5, [0.0, 0.0, 0.05]);
    for (p, v) in arm.params.iter().zip(nominal) {
        assert!(
            (p.nominal - v).abs() < 1e-15,
            "{}: nominal {} vs {v}",
            p.name,
            p.nominal
        );
    }

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let mut failures = Vec::new();
    let mut samples = vec![
        (0.0, [0.0, 0.0, 0.0]),
        (3.0, [0.05, -0.05, 0.1]),
        (1.5, [0.0, 0.0, 0.05]),
    ];
    for _ in 0..3 {
        let m = rng.random_range(mass[0]..=mass[1]);
        let c = com.map(|[lo, hi]| rng.random_range(lo..=hi));
        samples.push((m, c));
    }
    for (m, c) in samples {
        let with_mass = describe::parse_urdf(
            "with-mass.urdf",
            &ur5_with_point_mass(m, c),
            &UrdfOptions::default(),
        )
        .unwrap();
        let joints: Vec<String> = arm.bodies.iter().map(|b| b.joint_name.clone()).collect();
        let tree = UrdfTree::parse(&ur5_with_point_mass(m, c), &joints);
        for _ in 0..2 {
            let mut env = random_env(&arm, &mut rng);
            env.theta = point_mass_params(m, c).to_vec();
            let got = eval(&arm, &env);
            let mut plain = Env::zeros(arm.dof(), 0);
            plain.q.clone_from(&env.q);
            plain.qd.clone_from(&env.qd);
            plain.qdd.clone_from(&env.qdd);
            let what = format!("m = {m}, c = {c:?}");
            failures.extend(compare(
                &format!("{what}, raw tree"),
                &got,
                &tree_eval(&tree, &arm, &env, &[]),
            ));
            failures.extend(compare(
                &format!("{what}, URDF with the mass"),
                &got,
                &eval(&with_mass, &plain),
            ));
            failures.extend(compare(
                &format!("{what}, model oracle"),
                &got,
                &model_eval(&arm, &env),
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_payload_with_a_known_centre_of_mass_is_one_parameter() {
    let arm = overlay(
        "urdf = \"01-ur5.urdf\"\n\
         payload = { link = \"tool0\", mass = [0.5, 2.0], com = [0.01, 0.0, 0.05] }\n",
        "01-ur5.urdf",
    );
    assert_eq!(arm.params.len(), 1);
    assert_eq!(arm.params[0].name, "payload_m");
    assert_eq!(
        (arm.params[0].min, arm.params[0].max, arm.params[0].nominal),
        (0.5, 2.0, 1.25)
    );
    let joints: Vec<String> = arm.bodies.iter().map(|b| b.joint_name.clone()).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
    let mut failures = Vec::new();
    for m in [0.5, 1.1, 2.0] {
        let tree = UrdfTree::parse(&ur5_with_point_mass(m, [0.01, 0.0, 0.05]), &joints);
        let mut env = random_env(&arm, &mut rng);
        env.theta = vec![m];
        failures.extend(compare(
            &format!("m = {m}"),
            &eval(&arm, &env),
            &tree_eval(&tree, &arm, &env, &[]),
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // A known mass at a known point is no parameter at all.
    let known = overlay(
        "urdf = \"01-ur5.urdf\"\n[payload]\nlink = \"tool0\"\nmass = 2.0\ncom = [0.0, 0.0, 0.05]\n",
        "01-ur5.urdf",
    );
    assert!(known.params.is_empty());
}

#[test]
fn the_overlay_wins_over_the_urdfs_own_extension() {
    let file = "22-uncertain-masses-skip-massless.urdf";
    let plain = describe::load(&corpus(file)).unwrap().0;
    let masses = |arm: &Arm| -> Vec<(String, f64, f64)> {
        arm.params
            .iter()
            .filter(|p| p.name.ends_with("_m"))
            .map(|p| (p.name.clone(), p.min / p.nominal, p.max / p.nominal))
            .collect()
    };
    // The URDF says ±20 % on every mass and armature 0.05 on j3.
    assert!(masses(&plain)
        .iter()
        .all(|(_, lo, hi)| (lo - 0.8).abs() < 1e-12 && (hi - 1.2).abs() < 1e-12));
    let j3 = plain
        .bodies
        .iter()
        .position(|b| b.joint_name == "j3")
        .unwrap();
    assert_eq!(plain.bodies[j3].armature.constant, 0.05);
    let arm = overlay(
        &format!(
            "urdf = \"{file}\"\n\
             gravity = [0.0, 0.0, -9.80665]\n\
             [[mass]]\nlink = \"*\"\nmin_factor = 0.9\nmax_factor = 1.1\n\
             [[armature]]\njoint = \"j3\"\nvalue = 0.07\n"
        ),
        file,
    );
    assert_eq!(arm.gravity, [0.0, 0.0, -9.80665]);
    assert_eq!(arm.bodies[j3].armature.constant, 0.07);
    let got = masses(&arm);
    assert_eq!(got.len(), masses(&plain).len());
    for (name, lo, hi) in &got {
        assert!(
            (lo - 0.9).abs() < 1e-12 && (hi - 1.1).abs() < 1e-12,
            "{name}: {lo} {hi}"
        );
    }
    // A `[[param]]` for a mass the URDF made uncertain replaces the URDF's range.
    let arm = overlay(
        &format!(
            "urdf = \"{file}\"\n[[param]]\nlink = \"l3\"\nname = \"m\"\nmin = 0.5\nmax = 4.0\n"
        ),
        file,
    );
    let l3: Vec<_> = arm.params.iter().filter(|p| p.name == "l3_m").collect();
    assert_eq!(l3.len(), 1);
    assert_eq!((l3[0].min, l3[0].max), (0.5, 4.0));
    assert_eq!(l3[0].kind, ParamKind::Inertial { body: j3, which: 0 });
    assert_eq!(masses(&arm).len(), masses(&plain).len());
}

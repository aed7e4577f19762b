//! Positive tests of the description readers (the malformed corpus is in `gen/tests/bad_input.rs`).

use super::*;
use crate::model::{Affine, JointKind, ParamKind, Pose};

/// Frames of all bodies at `q` (world ← body).
fn fk(arm: &Arm, q: &[f64]) -> Vec<Pose> {
    let mut out: Vec<Pose> = Vec::with_capacity(arm.dof());
    for (i, b) in arm.bodies.iter().enumerate() {
        let parent = b.parent.map_or(Pose::IDENTITY, |p| out[p]);
        let f = parent
            .compose(&b.pre)
            .compose(&Pose::joint_motion(b.kind, b.axis, q[i] + b.offset))
            .compose(&b.post);
        out.push(f);
    }
    out
}

fn apply(p: &Pose, x: [f64; 3]) -> [f64; 3] {
    let mut y = p.trans;
    for (i, yi) in y.iter_mut().enumerate() {
        *yi += (0..3).map(|k| p.rot[i][k] * x[k]).sum::<f64>();
    }
    y
}

/// World position of each body's CoM, from its first moment (nominal θ).
fn world_coms(arm: &Arm, q: &[f64]) -> Vec<[f64; 3]> {
    let th = arm.theta_nominal();
    fk(arm, q)
        .iter()
        .zip(&arm.bodies)
        .map(|(f, b)| {
            let m = b.inertia[0].eval(&th);
            apply(
                f,
                [
                    b.inertia[1].eval(&th) / m,
                    b.inertia[2].eval(&th) / m,
                    b.inertia[3].eval(&th) / m,
                ],
            )
        })
        .collect()
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() < tol)
}

const DH2: &str = r#"
name = "planar"
gravity = [0.0, -9.8, 0.0]
kinematics = "dh"

[[link]]
name = "l1"
dh = { a = 1.0 }
mass = 0.8

[[link]]
name = "l2"
dh = { a = 0.7 }
mass = 2.3
"#;

const MDH2: &str = r#"
name = "planar"
gravity = [0.0, -9.8, 0.0]
kinematics = "mdh"

[[link]]
name = "l1"
mdh = {}
mass = 0.8
com = [1.0, 0.0, 0.0]

[[link]]
name = "l2"
mdh = { a = 1.0 }
mass = 2.3
com = [0.7, 0.0, 0.0]
"#;

#[test]
fn dh_and_mdh_give_the_same_planar_arm() {
    let dh = parse_toml("dh.toml", DH2).unwrap();
    let mdh = parse_toml("mdh.toml", MDH2).unwrap();
    assert_eq!(dh.dof(), 2);
    assert_eq!(mdh.dof(), 2);
    for q in [[0.0, 0.0], [0.3, -1.2], [2.0, 0.5], [-3.0, 3.0]] {
        let a = world_coms(&dh, &q);
        let b = world_coms(&mdh, &q);
        for k in 0..2 {
            assert!(
                close(a[k], b[k], 1e-12),
                "{q:?} body {k}: {:?} vs {:?}",
                a[k],
                b[k]
            );
        }
        // Tip of the standard-DH chain is at (a1 c1 + a2 c12, a1 s1 + a2 s12).
        let tip = fk(&dh, &q)[1].trans;
        let expect = [
            q[0].cos() + 0.7 * (q[0] + q[1]).cos(),
            q[0].sin() + 0.7 * (q[0] + q[1]).sin(),
            0.0,
        ];
        assert!(close(tip, expect, 1e-12));
    }
    // Same rotational inertia about the joint axes: izz about body 2's joint in MDH = m a2².
    let th = mdh.theta_nominal();
    assert!((mdh.bodies[1].inertia[9].eval(&th) - 2.3 * 0.49).abs() < 1e-12);
}

#[test]
fn dh_prismatic_and_offsets() {
    let src = r#"
name = "p"
gravity = [0, 0, -9.81]
kinematics = "dh"
[[link]]
name = "slide"
type = "prismatic"
dh = { d = 0.5, theta = 0.25, a = 0.1, alpha = 1.0 }
limits = { lower = 0.0, upper = 1.0 }
mass = 1
"#;
    let arm = parse_toml("p.toml", src).unwrap();
    let b = &arm.bodies[0];
    assert_eq!(b.kind, JointKind::Prismatic);
    assert_eq!(b.offset, 0.5);
    let f = fk(&arm, &[0.2])[0];
    // Rz(θ) Tz(d + q) Tx(a) Rx(α)
    let expect = Pose::rot_z(0.25)
        .compose(&Pose::translation(0.0, 0.0, 0.7))
        .compose(&Pose::translation(0.1, 0.0, 0.0))
        .compose(&Pose::rot_x(1.0));
    for i in 0..3 {
        assert!((f.trans[i] - expect.trans[i]).abs() < 1e-12);
        for j in 0..3 {
            assert!((f.rot[i][j] - expect.rot[i][j]).abs() < 1e-12);
        }
    }
    assert_eq!(arm.region.q, vec![[0.0, 1.0]]);
    assert_eq!(arm.region.qd, vec![DEFAULT_SPEED_PRISMATIC]);
}

#[test]
fn uncertain_mass_makes_every_parameter_affine() {
    let src = r#"
name = "u"
gravity = [0, 0, -9.81]
kinematics = "origin"
[[link]]
name = "l1"
axis = [0, 0, 2]
mass = { nominal = 2.0, min = 1.0, max = 3.0 }
com = [0.1, 0.2, 0.3]
inertia = { ixx = 0.1, iyy = 0.2, izz = 0.25, ixy = 0.01 }
friction = { viscous = { nominal = 0.5, min = 0.1, max = 1.0 }, coulomb = 0.2 }
armature = 0.3
[[link]]
name = "l2"
mass = 1.0
armature = { nominal = 0.2, min = 0.1, max = 0.4 }
uncertain = { izz = { min = 0.0, max = 0.5 }, mcx = { nominal = 0.1, min = 0.0, max = 0.2 } }
"#;
    let arm = parse_toml("u.toml", src).unwrap();
    let names: Vec<&str> = arm.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["l1_m", "joint1_fv", "l2_mcx", "l2_izz", "joint2_ia"]
    );
    assert_eq!(arm.params[4].kind, ParamKind::Armature { joint: 1 });
    assert_eq!(arm.bodies[0].armature, Affine::known(0.3));
    assert_eq!(arm.bodies[1].armature, Affine::param(4, 1.0));
    assert_eq!(arm.params[0].kind, ParamKind::Mass { body: 0 });
    assert_eq!(
        arm.params[3].kind,
        ParamKind::Inertial { body: 1, which: 9 }
    );
    assert_eq!(arm.params[3].nominal, 0.0);
    assert_eq!(arm.bodies[0].axis, [0.0, 0.0, 1.0]);
    let p = &arm.bodies[0].inertia;
    let c = [0.1, 0.2, 0.3];
    assert_eq!(p[0].coeffs.get(&0), Some(&1.0));
    assert!((p[1].coeffs[&0] - c[0]).abs() < 1e-15 && p[1].constant == 0.0);
    // I_xy = Ic_xy − m cx cy (tensor entry); I_zz = Ic_zz + m (cx² + cy²).
    assert!((p[5].constant - 0.01).abs() < 1e-15 && (p[5].coeffs[&0] + c[0] * c[1]).abs() < 1e-15);
    assert!(
        (p[9].constant - 0.25).abs() < 1e-15 && (p[9].coeffs[&0] - (0.01 + 0.04)).abs() < 1e-15
    );
    assert_eq!(arm.bodies[0].viscous.coeffs.get(&1), Some(&1.0));
    assert_eq!(arm.bodies[0].coulomb.constant, 0.2);
    assert_eq!(arm.bodies[1].inertia[1].coeffs.get(&2), Some(&1.0));
    assert_eq!(arm.bodies[1].inertia[0].constant, 1.0);
}

const URDF_ARM: &str = r#"<?xml version="1.0"?>
<robot name="urdf-arm">
  <link name="world"/>
  <link name="a">
    <inertial>
      <origin xyz="0.1 0 0.2" rpy="0 0 1.5707963267948966"/>
      <mass value="2"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://nowhere/never.stl"/></geometry></visual>
  </link>
  <link name="b">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial>
  </link>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="world"/><child link="a"/>
    <origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 1 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
    <dynamics damping="0.4" friction="0.1"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="a"/><child link="b"/>
    <origin xyz="0.5 0 0"/>
  </joint>
  <joint name="${prefix}joint_eef" type="fixed">
    <parent link="b"/><child link="tool"/>
    <origin xyz="0 0.2 0" rpy="1.5707963267948966 0 0"/>
  </joint>
</robot>
"#;

#[test]
fn urdf_rpy_axis_limits_and_friction() {
    let arm = parse_urdf("arm.urdf", URDF_ARM, &UrdfOptions::default()).unwrap();
    assert_eq!(arm.name, "urdf_arm");
    assert_eq!(arm.gravity, URDF_GRAVITY);
    assert_eq!(arm.dof(), 2);
    let b = &arm.bodies[0];
    let s = 0.5f64.sqrt();
    assert!(close(b.axis, [0.0, s, s], 1e-15));
    assert_eq!(b.pre, Pose::from_xyz_rpy([0.0, 0.0, 0.3], [0.1, 0.2, 0.3]));
    assert_eq!(b.limits, Some([-2.0, 2.0]));
    assert_eq!(b.speed_limit, Some(3.0));
    assert_eq!(b.effort_limit, Some(10.0));
    assert_eq!(b.viscous.constant, 0.4);
    assert_eq!(b.coulomb.constant, 0.1);
    assert!(arm.params.is_empty());
    assert_eq!(arm.bodies[1].limits, None);
    assert_eq!(
        arm.region.q[1],
        [-std::f64::consts::PI, std::f64::consts::PI]
    );
    assert_eq!(arm.region.qd, vec![3.0, DEFAULT_SPEED_REVOLUTE]);
    // Inertial frame rotated by 90° about z: ixx and iyy swap in the link frame.
    let p = &b.inertia;
    let th: [f64; 0] = [];
    let (m, c) = (2.0, [0.1, 0.0, 0.2]);
    assert!((p[4].eval(&th) - (0.2 + m * (c[1] * c[1] + c[2] * c[2]))).abs() < 1e-12);
    assert!((p[6].eval(&th) - (0.1 + m * (c[0] * c[0] + c[2] * c[2]))).abs() < 1e-12);
    assert!((p[7].eval(&th) - (-m * c[0] * c[2])).abs() < 1e-12);
    // The same joint written as a TOML `origin` description gives the same frames.
    let toml = r#"
name = "urdf_arm"
gravity = [0, 0, -9.81]
kinematics = "origin"
[[link]]
name = "a"
origin = { xyz = [0, 0, 0.3], rpy = [0.1, 0.2, 0.3] }
axis = [0, 1, 1]
mass = 2
[[link]]
name = "b"
type = "continuous"
origin = { xyz = [0.5, 0, 0] }
axis = [1, 0, 0]
mass = 1
"#;
    let t = parse_toml("a.toml", toml).unwrap();
    for q in [[0.0, 0.0], [0.7, -0.4]] {
        let (f1, f2) = (fk(&arm, &q), fk(&t, &q));
        for k in 0..2 {
            assert!(close(f1[k].trans, f2[k].trans, 1e-12));
            for r in 0..3 {
                assert!(close(f1[k].rot[r], f2[k].rot[r], 1e-12));
            }
        }
    }
}

#[test]
fn fixed_tool_is_merged_and_names_are_kept_raw() {
    let arm = parse_urdf(
        "arm.urdf",
        URDF_ARM,
        &UrdfOptions {
            gravity: Some([0.0, -9.8, 0.0]),
            name: None,
        },
    )
    .unwrap();
    assert_eq!(arm.gravity, [0.0, -9.8, 0.0]);
    // Hand-merged: tool CoM at (0, 0.2, 0) + Rx(90°)·(0, 0, 0.05) = (0, 0.15, 0) in b's frame.
    let b = &arm.bodies[1];
    let th: [f64; 0] = [];
    assert!((b.inertia[0].eval(&th) - 1.5).abs() < 1e-12);
    assert!(close(
        [
            b.inertia[1].eval(&th),
            b.inertia[2].eval(&th),
            b.inertia[3].eval(&th)
        ],
        [0.0, 0.5 * 0.15, 0.0],
        1e-12
    ));
    let merged = r#"
name = "m"
gravity = [0, 0, -9.81]
kinematics = "origin"
[[link]]
name = "b"
mass = 1.5
com = [0.0, 0.05, 0.0]
"#;
    let hand = parse_toml("m.toml", merged).unwrap();
    let hb = &hand.bodies[0];
    for k in 0..4 {
        assert!(
            (hb.inertia[k].eval(&th) - b.inertia[k].eval(&th)).abs() < 1e-12,
            "{k}"
        );
    }
    // izz: b 0.01 + tool (0.001 about its CoM, rotated: izz_link = iyy_tool = 0.001) + 0.5·0.15².
    assert!((b.inertia[9].eval(&th) - (0.01 + 0.001 + 0.5 * 0.0225)).abs() < 1e-12);

    let src = URDF_ARM
        .replace("type=\"fixed\"", "type=\"revolute\"")
        .replace(
            "rpy=\"1.5707963267948966 0 0\"/>\n  </joint>",
            "rpy=\"1.5707963267948966 0 0\"/>\n    <limit lower=\"-1\" upper=\"1\"/>\n  </joint>",
        );
    let ext = src.replace(
        "</robot>",
        "<armgen><mass link=\"*\" min_factor=\"0.5\" max_factor=\"1.5\"/></armgen>\n</robot>",
    );
    let arm = parse_urdf("arm.urdf", &ext, &UrdfOptions::default()).unwrap();
    assert_eq!(arm.bodies[2].joint_name, "${prefix}joint_eef");
    assert_eq!(arm.bodies[2].name, "tool");
    let names: Vec<&str> = arm.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["a_m", "b_m", "tool_m"]);
    assert_eq!((arm.params[2].min, arm.params[2].max), (0.25, 0.75));
}

#[test]
fn fixed_links_in_toml_and_on_the_base() {
    let src = r#"
name = "f"
gravity = [0, 0, -9.81]
kinematics = "origin"
[[link]]
name = "pedestal"
type = "fixed"
origin = { xyz = [0, 0, 1.0] }
mass = 10
[[link]]
name = "l1"
origin = { xyz = [0, 0, 0.5] }
mass = 1
com = [0.2, 0, 0]
[[link]]
name = "flange"
type = "fixed"
origin = { xyz = [0.4, 0, 0], rpy = [0, 0, 1.5707963267948966] }
mass = 0.5
com = [0.1, 0, 0]
[[link]]
name = "l2"
parent = "flange"
origin = { xyz = [0.3, 0, 0] }
mass = 1
"#;
    let arm = parse_toml("f.toml", src).unwrap();
    assert_eq!(arm.dof(), 2);
    assert!(close(arm.bodies[0].pre.trans, [0.0, 0.0, 1.5], 1e-15));
    // l2 attaches to l1 via flange: origin (0.4, 0, 0) then 90° about z then (0.3, 0, 0).
    assert_eq!(arm.bodies[1].parent, Some(0));
    assert!(close(arm.bodies[1].pre.trans, [0.4, 0.3, 0.0], 1e-12));
    let th: [f64; 0] = [];
    let b = &arm.bodies[0];
    assert!((b.inertia[0].eval(&th) - 1.5).abs() < 1e-12);
    assert!(close(
        [b.inertia[1].eval(&th), b.inertia[2].eval(&th), 0.0],
        [0.2 + 0.5 * 0.4, 0.5 * 0.1, 0.0],
        1e-12
    ));
}

#[test]
fn trees_are_ordered_parents_first_and_stable() {
    let src = r#"
name = "tree"
gravity = [0, 0, 0]
kinematics = "dh"
[[link]]
name = "left_finger"
parent = "palm"
dh = { a = 0.1 }
mass = 0.1
[[link]]
name = "palm"
parent = "base"
dh = {}
mass = 1
[[link]]
name = "right_finger"
parent = "palm"
dh = { a = 0.1 }
mass = 0.1
[region]
qd = { joint2 = 1.0 }
"#;
    let arm = parse_toml("t.toml", src).unwrap();
    let names: Vec<&str> = arm.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["palm", "left_finger", "right_finger"]);
    assert_eq!(arm.bodies[1].parent, Some(0));
    assert_eq!(arm.bodies[1].joint_name, "joint1");
    assert_eq!(
        arm.region.qd,
        vec![1.0, DEFAULT_SPEED_REVOLUTE, DEFAULT_SPEED_REVOLUTE]
    );
}

#[test]
fn huge_descriptions_are_refused_quickly() {
    let mut toml = String::from("name = \"big\"\ngravity = [0, 0, 0]\nkinematics = \"dh\"\n");
    for i in 0..10_000 {
        toml.push_str(&format!(
            "[[link]]\nname = \"l{i}\"\ndh = {{ a = 1 }}\nmass = 1\n"
        ));
    }
    let e = parse_toml("big.toml", &toml).unwrap_err();
    assert!(e.message.contains("too many links"), "{e}");
    assert_eq!(e.location.unwrap().line, 4 + 4 * MAX_LINKS);

    let mut urdf = String::from("<robot name=\"big\">\n<link name=\"l0\"/>\n");
    for i in 1..10_000 {
        urdf.push_str(&format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>\n",
            i - 1
        ));
    }
    urdf.push_str("</robot>\n");
    let e = parse_urdf("big.urdf", &urdf, &UrdfOptions::default()).unwrap_err();
    assert!(e.message.contains("too many links"), "{e}");
}

#[test]
fn region_and_trajectory_forms() {
    let src = r#"
name = "r"
gravity = [0, -9.8, 0]
kinematics = "dh"
[[link]]
name = "l1"
dh = { a = 1 }
limits = { lower = -1.0, upper = 2.0, velocity = 4.0 }
mass = 1
[[link]]
name = "l2"
type = "continuous"
dh = { a = 1 }
mass = 1
[region]
q = [-3.0, 3.0]
[region.trajectory]
q = [1.0, [-0.5, 0.25]]
qd = 3.0
qdd = [9.87, 9.87]
"#;
    let arm = parse_toml("r.toml", src).unwrap();
    assert_eq!(arm.region.q, vec![[-3.0, 3.0], [-3.0, 3.0]]);
    assert_eq!(arm.region.qd, vec![4.0, DEFAULT_SPEED_REVOLUTE]);
    assert_eq!(
        arm.region.trajectory.q,
        Some(vec![[-1.0, 1.0], [-0.5, 0.25]])
    );
    assert_eq!(arm.region.trajectory.qd, Some(vec![3.0, 3.0]));
    assert_eq!(arm.region.trajectory.qdd, Some(vec![9.87, 9.87]));
}

#[test]
fn actuators_on_every_joint() {
    let src = r#"
name = "a"
gravity = [0, -9.8, 0]
kinematics = "dh"
[[link]]
name = "l1"
dh = { a = 1 }
mass = 1
motor = { inductance = 0.025, resistance = 5, back_emf = 0.9, torque_constant = 0.9 }
elasticity = { stiffness = 100, rotor_inertia = 1, damping = 0.5 }
"#;
    let arm = parse_toml("a.toml", src).unwrap();
    let m = &arm.motors.as_ref().unwrap()[0];
    assert_eq!((m.inductance, m.gear_ratio), (0.025, 1.0));
    assert_eq!(arm.elasticity.as_ref().unwrap()[0].stiffness, 100.0);
}

fn bundled(rel: &str) -> Arm {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(rel);
    load(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{}",
                e.render(std::fs::read_to_string(&path).ok().as_deref())
            )
        })
        .0
}

#[test]
fn bundled_two_link_arm() {
    let arm = bundled("generated/src/two_link/arm.toml");
    assert_eq!(arm.dof(), 2);
    assert_eq!(arm.gravity, [0.0, -9.8, 0.0]);
    let names: Vec<&str> = arm.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names.len(), 2);
    assert_eq!(arm.theta_nominal(), vec![0.8, 2.3]);
    // Point masses at the frame origins (the link tips).
    for (k, b) in arm.bodies.iter().enumerate() {
        assert_eq!(b.inertia[0].coeffs.get(&k), Some(&1.0));
        for p in &b.inertia[1..] {
            assert!(p.coeffs.values().all(|c| *c == 0.0) && p.constant == 0.0);
        }
    }
    let tip = fk(&arm, &[0.3, 0.4]);
    assert!(close(
        tip[0].trans,
        [0.3f64.cos(), 0.3f64.sin(), 0.0],
        1e-12
    ));
    assert!(close(
        tip[1].trans,
        [
            0.3f64.cos() + 0.7f64.cos(),
            0.3f64.sin() + 0.7f64.sin(),
            0.0
        ],
        1e-12
    ));
    let pi = std::f64::consts::PI;
    assert_eq!(arm.region.q, vec![[-pi, pi], [-pi, pi]]);
    assert_eq!(
        arm.region.trajectory.q,
        Some(vec![[-1.0, 1.0], [-1.0, 1.0]])
    );
    assert_eq!(arm.region.trajectory.qdd.as_ref().unwrap()[0], pi * pi);
}

/// Gravity torque coefficient N (G = N sin q) and inertia about the joint.
fn one_link_constants(arm: &Arm) -> (f64, f64) {
    let b = &arm.bodies[0];
    let th = arm.theta_nominal();
    let g = arm.gravity;
    // G(q) = −d/dq (g · p_com m); at q = π/2 with q measured from the downward vertical, G = N.
    let f = fk(arm, &[std::f64::consts::FRAC_PI_2])[0];
    let h = [
        b.inertia[1].eval(&th),
        b.inertia[2].eval(&th),
        b.inertia[3].eval(&th),
    ];
    let mut hw = [0.0; 3];
    for (i, v) in hw.iter_mut().enumerate() {
        *v = (0..3).map(|k| f.rot[i][k] * h[k]).sum::<f64>();
    }
    // Torque about z of gravity on the first moment: τ = −(h_w × g)_z.
    let n = -(hw[0] * g[1] - hw[1] * g[0]);
    (b.inertia[9].eval(&th), n)
}

#[test]
fn bundled_rled_arm_matches_the_reference() {
    let arm = bundled("generated/src/rled_one_link/arm.toml");
    let (izz, n) = one_link_constants(&arm);
    let m = arm.motors.as_ref().unwrap()[0].clone();
    let kt = m.torque_constant;
    assert!((izz / kt - 0.0642).abs() < 5e-5, "M = {}", izz / kt);
    assert!((n / kt - 2.284).abs() < 5e-4, "N = {}", n / kt);
    assert!((arm.bodies[0].viscous.constant / kt - 0.01806).abs() < 5e-5);
    assert_eq!(
        (m.inductance, m.resistance, m.back_emf, m.torque_constant),
        (25e-3, 5.0, 0.9, 0.9)
    );
    // q measured from the downward vertical: the CoM hangs straight down at q = 0.
    let f = fk(&arm, &[0.0])[0];
    let th = arm.theta_nominal();
    let b = &arm.bodies[0];
    let h = [b.inertia[1].eval(&th), b.inertia[2].eval(&th), 0.0];
    let hw = [
        (0..3).map(|k| f.rot[0][k] * h[k]).sum::<f64>(),
        (0..3).map(|k| f.rot[1][k] * h[k]).sum::<f64>(),
    ];
    let g = arm.gravity;
    assert!(hw[0] * g[0] + hw[1] * g[1] > 0.0 && (hw[0] * g[1] - hw[1] * g[0]).abs() < 1e-12);
}

#[test]
fn bundled_rlfj_arm_matches_the_reference() {
    let arm = bundled("generated/src/rlfj_one_link/arm.toml");
    let (izz, n) = one_link_constants(&arm);
    assert!((izz - 1.0).abs() < 1e-12, "I = {izz}");
    assert!((n - 10.0).abs() < 1e-12, "MgL = {n}");
    let e = &arm.elasticity.as_ref().unwrap()[0];
    assert_eq!((e.stiffness, e.rotor_inertia, e.damping), (100.0, 1.0, 0.5));
}

#[test]
fn the_documented_example_parses() {
    let doc = include_str!("../../../docs/description-format.md");
    let start = doc.find("```toml\n").expect("a toml example") + 8;
    let end = start + doc[start..].find("```").unwrap();
    let arm = parse_toml("example.toml", &doc[start..end])
        .unwrap_or_else(|e| panic!("{}", e.render(Some(&doc[start..end]))));
    assert_eq!(arm.name, "demo_arm");
    assert_eq!(arm.dof(), 3);
    let names: Vec<&str> = arm.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["upper_arm_m", "shoulder_fv", "forearm_izz"]);
    assert_eq!(arm.region.q[0], [-2.0, 2.0]);
    assert_eq!(arm.region.qd, vec![2.5; 3]);
    let th = arm.theta_nominal();
    assert!((arm.bodies[2].inertia[0].eval(&th) - 0.7).abs() < 1e-12);
}

#[test]
fn the_documented_overlay_example_loads() {
    let doc = include_str!("../../../docs/description-format.md");
    let section = &doc[doc.find("## TOML overlays").expect("the overlay section")..];
    let start = section.find("```toml\n").expect("a toml example") + 8;
    let end = start + section[start..].find("```").unwrap();
    let text = &section[start..end];
    let urdf = include_str!("../../tests/real-world/overlays/panda-vendor.urdf");
    let arm = super::parse_overlay(
        "panda.toml",
        text,
        "panda.urdf",
        urdf,
        &UrdfOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(text))));
    assert_eq!(arm.source, "panda.toml");
    assert_eq!(arm.dof(), 7, "the fingers are locked");
    assert!(arm.bodies.iter().all(|b| !b.joint_name.contains("finger")));
    assert_eq!(arm.control_period, Some(0.001));
    assert!(arm.description.starts_with("Panda with its fingers locked"));
    assert_eq!(arm.region.qd, vec![1.5; 7]);
    assert_eq!(arm.region.trajectory.qdd, Some(vec![3.0; 7]));
    let count = |suffix: &str| {
        arm.params
            .iter()
            .filter(|p| p.name.ends_with(suffix))
            .count()
    };
    // Seven moving links, the hand and two fingers have mass; the payload adds its own `_m`.
    assert_eq!(count("_m"), 11);
    assert_eq!(count("_fv"), 7);
    let payload: Vec<&str> = arm
        .params
        .iter()
        .filter(|p| matches!(p.kind, ParamKind::Payload { .. }))
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(payload.len(), 10);
    assert_eq!(payload[0], "payload_m");
    let m = arm.params.iter().find(|p| p.name == "payload_m").unwrap();
    assert_eq!((m.min, m.max, m.nominal), (0.0, 1.5, 0.75));
    assert_eq!(arm.bodies[6].armature.constant, 0.01);
}

#[test]
fn overlay_diagnostics_name_the_file_they_are_about() {
    let opts = UrdfOptions::default();
    // An error in the URDF: located in the URDF, whatever the overlay says.
    let broken = URDF_ARM.replace("<mass value=\"1\"/>", "<mass value=\"-1\"/>");
    let e = super::parse_overlay("o.toml", "urdf = \"x.urdf\"\n", "x.urdf", &broken, &opts)
        .unwrap_err();
    assert_eq!(e.file, "x.urdf");
    assert_eq!(e.location.map(|l| l.line), Some(13), "{e}");
    // An error only the whole arm reveals, about what the overlay wrote: located in the overlay.
    let text = "urdf = \"x.urdf\"\n\n[region]\nq = { j1 = [-1.0, 1.0], j9 = [0.0, 1.0] }\n";
    let e = super::parse_overlay("o.toml", text, "x.urdf", URDF_ARM, &opts).unwrap_err();
    assert_eq!(e.file, "o.toml");
    assert!(e.message.contains("`j9`"), "{e}");
    assert_eq!(e.location.map(|l| (l.line, l.column)), Some((4, 25)), "{e}");
    // A warning of the URDF keeps its file and line.
    let warned = URDF_ARM.replace(
        "<limit lower=\"-2\" upper=\"2\"",
        "<limit lower=\"0\" upper=\"0\"",
    );
    let arm =
        super::parse_overlay("o.toml", "urdf = \"x.urdf\"\n", "x.urdf", &warned, &opts).unwrap();
    assert_eq!(arm.warnings.len(), 1);
    assert_eq!(arm.warnings[0].diagnostic.file, "x.urdf");
    assert_eq!(
        arm.warnings[0].diagnostic.location.map(|l| l.line),
        Some(26)
    );
    // Locking the joint drops what was said about its limits.
    let arm = super::parse_overlay(
        "o.toml",
        "urdf = \"x.urdf\"\nlock = { j1 = 0.3 }\n",
        "x.urdf",
        &warned,
        &opts,
    )
    .unwrap();
    assert!(arm.warnings.is_empty());
    assert_eq!(arm.dof(), 1);
}

#[test]
fn an_overlays_region_replaces_the_urdfs_setting_by_setting() {
    let ext = r#"
  <armgen>
    <region joint="*" qd="2.0"/>
    <region joint="j1" q="-1.5 1.5"/>
  </armgen>
</robot>"#;
    let src = URDF_ARM.replace("</robot>", ext);
    let opts = UrdfOptions::default();
    let plain = parse_urdf("x.urdf", &src, &opts).unwrap();
    assert_eq!(plain.region.q[0], [-1.5, 1.5]);
    assert_eq!(plain.region.qd, vec![2.0, 2.0]);
    let text = "urdf = \"x.urdf\"\n[region]\nqd = { j2 = 0.5 }\n";
    let arm = super::parse_overlay("o.toml", text, "x.urdf", &src, &opts).unwrap();
    // `qd` is the overlay's (j1 falls back to its velocity limit), `q` still the URDF's.
    assert_eq!(arm.region.qd, vec![3.0, 0.5]);
    assert_eq!(arm.region.q[0], [-1.5, 1.5]);
}

#[test]
fn urdf_extension_elements() {
    let ext = r#"
  <armgen gravity="0 -9.8 0">
    <description>two joints</description>
    <mass link="a" min="1" max="3"/>
    <param link="b" name="izz" min="0.001" max="0.1"/>
    <friction joint="j1" viscous="0.5" viscous_min="0.1" viscous_max="1.0" coulomb="0.2"/>
    <armature joint="*" value="0.1"/>
    <armature joint="j2" value="0.2" min="0.1" max="0.3"/>
    <motor joint="*" inductance="0.025" resistance="5" back_emf="0.9" torque_constant="0.9"/>
    <elasticity joint="*" stiffness="100" rotor_inertia="1" damping="0.5"/>
    <region joint="*" qd="2.0"/>
    <region joint="j2" q="-2.9 2.9" qd="1.5"/>
    <trajectory joint="*" q="1.0" qd="3.0" qdd="9.0"/>
  </armgen>
</robot>"#;
    let src = URDF_ARM.replace("</robot>", ext);
    let arm = parse_urdf("x.urdf", &src, &UrdfOptions::default()).unwrap();
    assert_eq!(arm.gravity, [0.0, -9.8, 0.0]);
    assert_eq!(arm.description, "two joints");
    let names: Vec<&str> = arm.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["a_m", "j1_fv", "b_izz", "j2_ia"]);
    assert_eq!(arm.bodies[0].armature.constant, 0.1);
    assert_eq!(arm.bodies[1].armature, Affine::param(3, 1.0));
    assert_eq!(arm.bodies[0].coulomb.constant, 0.2);
    assert_eq!(arm.motors.as_ref().map(Vec::len), Some(2));
    assert_eq!(arm.elasticity.as_ref().map(Vec::len), Some(2));
    assert_eq!(arm.region.qd, vec![2.0, 1.5]);
    assert_eq!(arm.region.q[1], [-2.9, 2.9]);
    assert_eq!(arm.region.trajectory.q, Some(vec![[-1.0, 1.0]; 2]));
    assert_eq!(arm.region.trajectory.qdd, Some(vec![9.0; 2]));
    // The izz parameter of `b` stays about b's origin after merging the fixed tool.
    assert_eq!(arm.bodies[1].inertia[9].coeffs.get(&2), Some(&1.0));
}

#[test]
fn degenerate_inputs_do_not_panic() {
    for src in [
        "",
        "\n",
        "name = 1",
        "[[link]]",
        "link = 3",
        "name=\"x\"\ngravity=[0,0,0]\nkinematics=\"dh\"\nlink=[]",
    ] {
        assert!(parse_toml("x.toml", src).is_err(), "{src:?}");
    }
    for src in ["", "<robot/>", "<robot><link/></robot>", "<notrobot/>", "<!DOCTYPE r [<!ENTITY a \"b\">]><robot/>", "<robot><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint><joint name=\"k\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>"] {
        let e = parse_urdf("x.urdf", src, &UrdfOptions::default()).unwrap_err();
        assert!(e.help.is_some(), "{e}");
    }
}

#[test]
fn armature_errors_point_at_the_value() {
    let base = r#"
name = "a"
gravity = [0, 0, -9.81]
kinematics = "origin"
[[link]]
name = "l1"
mass = 1
"#;
    let e = parse_toml("a.toml", &format!("{base}armature = -0.1\n")).unwrap_err();
    assert!(
        e.message.contains("armature of link `l1` is negative"),
        "{e}"
    );
    let (from, to) = e.span.expect("spanned");
    assert_eq!(&format!("{base}armature = -0.1\n")[from..to], "-0.1");
    let fixed =
        format!("{base}[[link]]\nname = \"tool\"\ntype = \"fixed\"\nmass = 0.1\narmature = 0.2\n");
    let e = parse_toml("a.toml", &fixed).unwrap_err();
    assert!(
        e.message
            .contains("fixed joint, which cannot have an `armature`"),
        "{e}"
    );
    let e = parse_urdf(
        "x.urdf",
        &URDF_ARM.replace(
            "</robot>",
            "<armgen><armature joint=\"j1\"/></armgen></robot>",
        ),
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(e.message.contains("`<armature>` has no `value`"), "{e}");
}

/// `control_period` is read from the TOML top level and from `<armgen control_period>`; without
/// it the arm reports the 1 ms default.
#[test]
fn control_period_is_read_from_both_formats_and_defaults_to_one_millisecond() {
    let plain = parse_toml("t.toml", DH2).unwrap();
    assert_eq!(plain.control_period, None);
    assert_eq!(plain.period(), crate::model::DEFAULT_CONTROL_PERIOD);
    assert_eq!(crate::model::DEFAULT_CONTROL_PERIOD, 1e-3);
    let with = DH2.replace(
        "kinematics = \"dh\"",
        "control_period = 2.5e-4\nkinematics = \"dh\"",
    );
    let arm = parse_toml("t.toml", &with).unwrap();
    assert_eq!(arm.control_period, Some(2.5e-4));
    assert_eq!(arm.period(), 2.5e-4);
    let urdf = r#"<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
  <armgen control_period="0.004"/>
</robot>"#;
    let arm = parse_urdf("r.urdf", urdf, &UrdfOptions::default()).unwrap();
    assert_eq!(arm.period(), 0.004);
}

/// `control_velocity` and `control_delay` are read from the TOML top level and from the
/// `<armgen>` element; without them q̇ is measured and there is no delay.
#[test]
fn the_implementation_model_is_read_from_both_formats() {
    use crate::model::{Sampling, Velocity};
    assert_eq!(
        parse_toml("t.toml", DH2).unwrap().sampling,
        Sampling::default()
    );
    let with = DH2.replace(
        "kinematics = \"dh\"",
        "control_velocity = \"difference\"\ncontrol_delay = 1\nkinematics = \"dh\"",
    );
    let want = Sampling {
        velocity: Velocity::Difference,
        delay: true,
    };
    assert_eq!(parse_toml("t.toml", &with).unwrap().sampling, want);
    let urdf = r#"<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
  <armgen control_velocity="difference" control_delay="1"/>
</robot>"#;
    assert_eq!(
        parse_urdf("r.urdf", urdf, &UrdfOptions::default())
            .unwrap()
            .sampling,
        want
    );
}

//! Writes a bundled arm as a plain-text model for `scripts/pinocchio_bench.cpp`, with the states
//! the criterion bench cycles through, so that Pinocchio and the generated code are timed on the
//! same kinematic tree, inertias and inputs.
//!
//! `cargo run --release -p armgen-tests --example pinocchio_export -- ARM OUT` (ARM: two_link,
//! puma560 or panda); `scripts/pinocchio_side_by_side.sh` runs it.
//!
//! Format (whitespace separated; numbers with 17 significant digits):
//! ```text
//! armgen-pinocchio 2
//! name NAME
//! gravity gx gy gz
//! bodies N
//! (per body) parent kind ax ay az  R00..R22 px py pz  S00..S22 sx sy sz  m cx cy cz  Ixx Ixy Ixz Iyy Iyz Izz  armature
//! states K
//! (per state) q[N] qd[N] qdd[N]
//! check_rnea τ[N]   check_crba M[N·N] (column-major)   check_gravity g[N]   (state 0, oracle)
//! ```
//! `parent` is −1 for the base; `kind` is R (revolute) or P (prismatic), axis in the joint frame;
//! R, p is the joint placement in the parent joint frame (the parent's `post` then this `pre`);
//! S, s is the body placement in the joint frame (`post`); the inertia is about the CoM in body
//! axes; `armature` is the joint's reflected rotor inertia (Pinocchio's `model.armature`). q
//! includes the joint offset (Pinocchio has none). The model is θ nominal.

use std::fmt::Write as _;

use armgen_gen::model::{JointKind, Pose};
use armgen_tests::bench_states::bench_states;
use armgen_tests::oracle;

fn pose(out: &mut String, p: &Pose) {
    for row in &p.rot {
        for x in row {
            write!(out, " {x:.17e}").unwrap();
        }
    }
    for x in &p.trans {
        write!(out, " {x:.17e}").unwrap();
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, arm_name, out_path] = &args[..] else {
        eprintln!("usage: pinocchio_export ARM OUT   (ARM: two_link, puma560 or panda)");
        std::process::exit(2);
    };
    let file = match arm_name.as_str() {
        "panda" => "panda/arm.urdf".to_string(),
        other => format!("{other}/arm.toml"),
    };
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../generated/src")
        .join(file);
    let arm = match armgen_gen::describe::load(&path) {
        Ok((arm, _)) => arm,
        Err(d) => {
            eprintln!("{d}");
            std::process::exit(2);
        }
    };
    let theta: Vec<f64> = arm.params.iter().map(|p| p.nominal).collect();
    let mut out = String::new();
    writeln!(out, "armgen-pinocchio 2\nname {}", arm.name).unwrap();
    let g = arm.gravity;
    writeln!(out, "gravity {:.17e} {:.17e} {:.17e}", g[0], g[1], g[2]).unwrap();
    writeln!(out, "bodies {}", arm.bodies.len()).unwrap();
    for b in &arm.bodies {
        let parent = b.parent.map_or(-1, |p| p as i64);
        let kind = match b.kind {
            JointKind::Revolute => 'R',
            JointKind::Prismatic => 'P',
        };
        write!(out, "{parent} {kind}").unwrap();
        let norm = b.axis.iter().map(|x| x * x).sum::<f64>().sqrt();
        for x in &b.axis {
            write!(out, " {:.17e}", x / norm).unwrap();
        }
        let placement = match b.parent {
            Some(p) => arm.bodies[p].post.compose(&b.pre),
            None => b.pre,
        };
        pose(&mut out, &placement);
        pose(&mut out, &b.post);
        // [m, mcx, mcy, mcz, ixx, ixy, iyy, ixz, iyz, izz] about the body origin (model::INERTIAL_NAMES).
        let p: Vec<f64> = b.inertia.iter().map(|a| a.eval(&theta)).collect();
        let m = p[0];
        let c = [p[1] / m, p[2] / m, p[3] / m];
        // Parallel axes: I_com = I_origin − m (|c|² 1 − c cᵀ).
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let shift = |i: usize, j: usize| m * (if i == j { cc } else { 0.0 } - c[i] * c[j]);
        let i_com = [
            p[4] - shift(0, 0),
            p[5] - shift(0, 1),
            p[7] - shift(0, 2),
            p[6] - shift(1, 1),
            p[8] - shift(1, 2),
            p[9] - shift(2, 2),
        ];
        write!(out, " {m:.17e} {:.17e} {:.17e} {:.17e}", c[0], c[1], c[2]).unwrap();
        for x in i_com {
            write!(out, " {x:.17e}").unwrap();
        }
        write!(out, " {:.17e}", b.armature.eval(&theta)).unwrap();
        out.push('\n');
    }
    let states = bench_states(&arm);
    writeln!(out, "states {}", states.len()).unwrap();
    for s in &states {
        let q = s.q.iter().zip(&arm.bodies).map(|(q, b)| q + b.offset);
        let line: Vec<String> = q
            .chain(s.qd.iter().copied())
            .chain(s.qdd.iter().copied())
            .map(|x| format!("{x:.17e}"))
            .collect();
        writeln!(out, "{}", line.join(" ")).unwrap();
    }
    // Reference values at state 0 from the independent numeric oracle, so the C++ side refuses to
    // time a model that does not match ours (a wrong frame convention would show here).
    let s0 = &states[0];
    let num = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.17e}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let tau = oracle::rnea(&arm, &theta, &s0.q, &s0.qd, &s0.qdd);
    let m = oracle::crba(&arm, &theta, &s0.q);
    let g = oracle::gravity(&arm, &theta, &s0.q);
    writeln!(out, "check_rnea {}", num(&tau)).unwrap();
    writeln!(out, "check_crba {}", num(m.as_slice())).unwrap();
    writeln!(out, "check_gravity {}", num(&g)).unwrap();
    if let Err(e) = std::fs::write(out_path, out) {
        eprintln!("cannot write `{out_path}`: {e}");
        std::process::exit(2);
    }
}

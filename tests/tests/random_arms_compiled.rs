//! Code generated for arms nobody wrote by hand compiles and is right: random 3D chains and
//! branching trees (revolute and prismatic joints, random consistent inertias, viscous and
//! Coulomb friction, armatures, uncertain masses; `armgen_tests::fixtures::random_arm`) are
//! generated with the module generator `armgen generate` uses, compiled with cargo (release, one
//! crate per arm, one shared target folder, the runtime by path as in a generated crate), run at
//! random states and parameters, and M, C, G, τ and the regressor Y (Yθ + the known torque = τ)
//! compared with the independent numeric oracle (`armgen_tests::oracle`, RNEA and CRBA) to 1e-10.
//! The compile time of each arm is printed.
//!
//! `cargo test` compiles [`DEFAULT_ARMS`] arms; `ARMGEN_RANDOM_ARMS=20` compiles 20. The shared
//! target folder is `armgen-random-arms/target` under the system temporary folder (the runtime
//! and nalgebra build once, about 90 s the first time).

use armgen_tests::fixtures::random_arm;
use armgen_tests::oracle::NumericModel;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Arms compiled by a plain `cargo test`.
const DEFAULT_ARMS: usize = 2;
/// States (with parameters) evaluated per arm.
const STATES: usize = 8;

fn arms() -> usize {
    std::env::var("ARMGEN_RANDOM_ARMS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_ARMS)
}

fn runtime() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../runtime")
        .canonicalize()
        .unwrap()
}

/// One drawn evaluation point.
struct Point {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    theta: Vec<f64>,
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// The crate's `main`: for each point, `tau`, `m` (row-major), `g`, `c` (C(q, q̇) row-major),
/// `y` (row-major) and `known` on one line each, as `{:e}` numbers.
fn main_rs(points: &[Point]) -> String {
    let mut s = String::from(
        "// Written by the random-arms test: evaluates the generated module at fixed points.\n\
         #[rustfmt::skip]\n\
         #[allow(dead_code, unused_imports, clippy::all)]\n\
         mod arm;\n\
         use armgen::nalgebra::SVector;\n\
         use armgen::Dynamics;\n\
         fn line(name: &str, v: impl Iterator<Item = f64>) {\n\
             let items: Vec<String> = v.map(|x| format!(\"{x:e}\")).collect();\n\
             println!(\"{name} {}\", items.join(\" \"));\n\
         }\n\
         fn main() {\n",
    );
    for p in points {
        let _ = write!(
            s,
            "    {{\n        let model = arm::Model {{ theta: SVector::from_column_slice(&{theta}) }};\n\
             \x20       let q = SVector::from_column_slice(&{q});\n\
             \x20       let qd = SVector::from_column_slice(&{qd});\n\
             \x20       let qdd = SVector::from_column_slice(&{qdd});\n\
             \x20       line(\"tau\", model.inverse_dynamics(&q, &qd, &qdd).iter().copied());\n\
             \x20       line(\"m\", model.mass_matrix(&q).transpose().iter().copied());\n\
             \x20       line(\"g\", model.gravity(&q).iter().copied());\n\
             \x20       line(\"c\", model.coriolis_matrix(&q, &qd).transpose().iter().copied());\n\
             \x20       line(\"y\", model.regressor(&q, &qd, &qdd).transpose().iter().copied());\n\
             \x20       line(\"known\", model.known_torque(&q, &qd, &qdd).iter().copied());\n\
             \x20   }}\n",
            theta = list(&p.theta),
            q = list(&p.q),
            qd = list(&p.qd),
            qdd = list(&p.qdd),
        );
    }
    s.push_str("}\n");
    s
}

fn cargo_toml(name: &str) -> String {
    // As a generated crate's manifest: the runtime by path without default features.
    format!(
        "[package]\nname = \"{name}\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\nbuild = false\n\n\
         [dependencies]\narmgen = {{ path = \"{}\", default-features = false }}\n\n[workspace]\n",
        runtime().display()
    )
}

fn close(what: &str, ours: &[f64], oracle: &[f64], scale: f64) {
    assert_eq!(ours.len(), oracle.len(), "{what}: sizes");
    for (k, (a, b)) in ours.iter().zip(oracle).enumerate() {
        assert!(
            (a - b).abs() <= 1e-10 * (1.0 + scale),
            "{what}[{k}]: generated {a:e}, oracle {b:e}"
        );
    }
}

/// Generates `arm` into the crate `name` under `root`, compiles and runs it with cargo in the
/// shared `target`, and compares its output at `STATES` random points (seeded by `seed`) with
/// the oracle. Returns the compile-and-run time, s.
fn check_compiled(arm: &armgen_gen::model::Arm, name: &str, seed: u64, root: &Path) -> f64 {
    let target = root.join("target");
    let n = arm.dof();
    let p = arm.params.len();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 1);
    let points: Vec<Point> = (0..STATES)
        .map(|_| Point {
            q: (0..n).map(|_| rng.random_range(-2.0..2.0)).collect(),
            qd: (0..n).map(|_| rng.random_range(-2.0..2.0)).collect(),
            qdd: (0..n).map(|_| rng.random_range(-3.0..3.0)).collect(),
            theta: arm
                .params
                .iter()
                .map(|pp| rng.random_range(pp.min..=pp.max))
                .collect(),
        })
        .collect();

    // The crate: the generated module, a main that evaluates it, a generated crate's manifest.
    let dir = root.join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let module = dir.join("src/arm");
    let generated = armgen_gen::generate::generate(arm, "the compiled-arms test");
    for f in &generated.files {
        let path = module.join(&f.path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &f.contents).unwrap();
    }
    std::fs::write(dir.join("src/main.rs"), main_rs(&points)).unwrap();
    std::fs::write(dir.join("Cargo.toml"), cargo_toml(name)).unwrap();

    let t0 = Instant::now();
    let out = Command::new(env!("CARGO"))
        .args(["run", "--release", "--quiet", "--manifest-path"])
        .arg(dir.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", &target)
        .env_remove("RUSTFLAGS")
        .output()
        .unwrap();
    let secs = t0.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{name} ({n} joints): cargo failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // Compare every line with the oracle.
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    for pt in &points {
        let mut next = |tag: &str| -> Vec<f64> {
            let l = lines
                .next()
                .unwrap_or_else(|| panic!("{name}: output ends before `{tag}`"));
            let (t, rest) = l.split_once(' ').unwrap_or((l, ""));
            assert_eq!(t, tag, "{name}: line order");
            rest.split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect()
        };
        let mut oracle = NumericModel::new(arm, &pt.theta);
        let mut tau = vec![0.0; n];
        oracle.rnea(&pt.q, &pt.qd, &pt.qdd, &mut tau);
        let mut fric = vec![0.0; n];
        oracle.friction(&pt.qd, &mut fric);
        let mut m = DMatrix::zeros(n, n);
        oracle.crba(&pt.q, &mut m);
        let mut g = vec![0.0; n];
        oracle.gravity_torque(&pt.q, &mut g);
        let c = oracle.coriolis_matrix(&pt.q, &pt.qd);
        let scale = tau
            .iter()
            .chain(m.iter())
            .fold(0.0f64, |a, x| a.max(x.abs()));
        let what = |x: &str| format!("{name} ({n} joints) {x}");
        // The oracle's RNEA is the rigid-body torque; the generated τ includes friction.
        let tau_total: Vec<f64> = tau.iter().zip(&fric).map(|(a, b)| a + b).collect();
        close(&what("τ"), &next("tau"), &tau_total, scale);
        let row_major = |mat: &DMatrix<f64>| -> Vec<f64> {
            (0..mat.nrows())
                .flat_map(|i| (0..mat.ncols()).map(move |j| (i, j)))
                .map(|(i, j)| mat[(i, j)])
                .collect()
        };
        close(&what("M"), &next("m"), &row_major(&m), scale);
        close(&what("G"), &next("g"), &g, scale);
        close(&what("C"), &next("c"), &row_major(&c), scale);
        let y = next("y");
        let known = next("known");
        let y_theta: Vec<f64> = (0..n)
            .map(|i| known[i] + (0..p).map(|j| y[i * p + j] * pt.theta[j]).sum::<f64>())
            .collect();
        close(&what("Yθ + known"), &y_theta, &tau_total, scale);
    }
    secs
}

fn root() -> PathBuf {
    let root = std::env::temp_dir().join("armgen-random-arms");
    std::fs::create_dir_all(root.join("target")).unwrap();
    root
}

#[test]
fn random_arms_generate_compile_and_match_the_oracle() {
    let root = root();
    let mut times = Vec::new();
    for k in 0..arms() {
        let seed = 7000 + k as u64;
        let n = 2 + k % 6;
        let tree = k % 2 == 1;
        let mut arm = random_arm(seed, n, tree);
        // The fixture builds the model directly; a description always has a region (defaults:
        // the limits, else a full turn), which the generated constants record.
        arm.region.q = arm
            .bodies
            .iter()
            .map(|b| match b.kind {
                armgen_gen::model::JointKind::Prismatic => [-0.5, 0.5],
                _ => [-std::f64::consts::PI, std::f64::consts::PI],
            })
            .collect();
        arm.region.qd = vec![3.0; n];
        let name = format!("random_arm_{k}");
        let secs = check_compiled(&arm, &name, seed, &root);
        times.push(format!(
            "{name} (n = {n}, tree = {tree}, p = {}): {secs:.1} s",
            arm.params.len()
        ));
    }
    eprintln!("compile and run per arm: {}", times.join("; "));
}

/// The vendor-shaped descriptions of the real-world corpus (massless frames, fixed chains,
/// grippers, branching hands, huge or equal limits, a floating root), read as a user's file is,
/// then compiled and compared the same way: `cargo test` takes the first three in name order,
/// `ARMGEN_RANDOM_ARMS=20` (or more) all of them.
#[test]
fn vendor_shaped_descriptions_compile_and_match_the_oracle() {
    let root = root();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../gen/tests/real-world");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf" || e == "toml"))
        .collect();
    files.sort();
    let take = if arms() >= 20 { files.len() } else { 3 };
    let mut times = Vec::new();
    for (k, path) in files.iter().take(take).enumerate() {
        let (arm, _warnings) = match armgen_gen::describe::load(path) {
            Ok(x) => x,
            Err(e) => panic!("{}: {}", path.display(), e.render(None)),
        };
        let name = format!("vendor_arm_{k}");
        let secs = check_compiled(&arm, &name, 9000 + k as u64, &root);
        times.push(format!(
            "{} (n = {}): {secs:.1} s",
            path.file_name().unwrap().to_string_lossy(),
            arm.dof()
        ));
    }
    eprintln!("compile and run per description: {}", times.join("; "));
}

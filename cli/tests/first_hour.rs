//! The new user's first hour: `new`, `list`, `simulate`, `generate` of a crate, `--json`,
//! `--help` examples, and quiet progress bars when stderr is not a terminal.

mod common;

use common::{armgen, snapshot, Sandbox};
use std::path::Path;

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn new_writes_a_starter_that_check_accepts_and_never_overwrites() {
    let sb = Sandbox::new("new");
    let out = armgen(sb.path(), &["new", "my_arm"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("wrote my_arm.toml"));
    let starter = std::fs::read_to_string(sb.path().join("my_arm.toml")).unwrap();
    for section in [
        "Kinematics",
        "KNOWN",
        "UNCERTAIN",
        "Friction",
        "Motor",
        "Operating region",
        "Desired trajectory",
    ] {
        assert!(starter.contains(section), "the starter lacks `{section}`");
    }
    let out = armgen(sb.path(), &["check", "my_arm.toml"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("arm `my_arm`, 3 DOF, 3 uncertain parameters"),
        "{}",
        text(&out.stdout)
    );
    // Refuses to overwrite, leaves the file as it was.
    std::fs::write(sb.path().join("my_arm.toml"), "# edited\n").unwrap();
    let out = armgen(sb.path(), &["new", "my_arm"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("already exists"));
    assert_eq!(
        std::fs::read_to_string(sb.path().join("my_arm.toml")).unwrap(),
        "# edited\n"
    );
    // `-o` into a new folder.
    let out = armgen(sb.path(), &["new", "second", "-o", "arms/second.toml"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out = armgen(sb.path(), &["check", "arms/second.toml"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
}

#[test]
fn list_shows_every_controller_with_gains_and_theorem() {
    let sb = Sandbox::new("list");
    let out = armgen(sb.path(), &["list"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    for spec in armgen_gen::controllers::CATALOGUE {
        assert!(stdout.contains(spec.slug), "`{}` missing", spec.slug);
        for g in spec.gains {
            assert!(stdout.contains(g.symbol), "{}: {}", spec.slug, g.symbol);
        }
    }
    assert!(stdout.contains("theorem:"));
    let out = armgen(sb.path(), &["list", "dcal"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    for want in [
        "K_v",
        "k_a",
        "Γ",
        "N·m/rad",
        "> 0",
        "theorem: DCAL",
        "example gains",
    ] {
        assert!(
            stdout.contains(want),
            "`list dcal` lacks `{want}`:\n{stdout}"
        );
    }
}

#[test]
fn simulate_runs_the_generated_code_of_a_bundled_arm_and_writes_csv() {
    let sb = Sandbox::new("simulate");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let arm = root.join("generated/src/two_link/arm.toml");
    let arm = arm.to_str().unwrap();
    let out = armgen(
        sb.path(),
        &[
            "simulate",
            arm,
            "--controller",
            "computed-torque",
            "--duration",
            "0.5",
            "-o",
            "sim",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("with its generated code"), "{stdout}");
    assert!(stdout.contains("peak |τ|"), "{stdout}");
    assert!(stdout.contains("joint2"), "{stdout}");
    let csv = std::fs::read_to_string(sb.path().join("sim/two_link_computed_torque.csv")).unwrap();
    assert!(csv.starts_with("t,q_joint1,q_joint2,q_des_joint1"), "{csv}");
    assert!(csv.lines().count() > 10);
    // Progress bars are hidden when stderr is not a terminal.
    assert!(!out.stderr.contains(&b'\r') && !out.stderr.contains(&0x1b));
}

/// `armgen report user_arm.toml --controller dcal --gains GAINS -o reports` in the sandbox (it
/// must succeed); the report's Markdown.
fn user_arm_dcal_report(sb: &Sandbox, gains: &str) -> String {
    let args = [
        "report",
        "user_arm.toml",
        "--controller",
        "dcal",
        "--gains",
        gains,
        "-o",
        "reports",
    ];
    let out = armgen(sb.path(), &args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::read_to_string(sb.path().join("reports/user_arm/dcal.md")).unwrap()
}

/// A new arm's closed loop is simulated by its own generated code: `simulate` and `report` build
/// the generated crate with cargo and run it (the samples are those of the compiled example).
#[test]
fn a_new_arm_is_simulated_by_its_compiled_generated_crate() {
    let sb = Sandbox::new("simulate-user");
    assert!(armgen(sb.path(), &["new", "user_arm"]).status.success());
    let tuned = "kv=30,kp=20,ka=10,gamma=5";
    let args = [
        "simulate",
        "user_arm.toml",
        "--controller",
        "dcal",
        "--gains",
        tuned,
        "--duration",
        "2",
        "-o",
        "sim",
    ];
    let out = armgen(sb.path(), &args);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let csv = std::fs::read_to_string(sb.path().join("sim/user_arm_dcal.csv")).unwrap();
    // Every step of 0.1 ms over 2 s, and the DCAL error decays from the 0.05 rad initial offset.
    assert_eq!(
        csv.lines().count(),
        1 + 20_001,
        "one header and one row per step"
    );
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((last[0] - 2.0).abs() < 1e-9, "t = {}", last[0]);
    // Columns: t, q (3), q_des (3), e (3), τ (3).
    let e: f64 = last[7..10].iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(e < 0.05 && e.is_finite(), "‖e(2 s)‖ = {e}");
    // The report says where its samples come from.
    let md = user_arm_dcal_report(&sb, tuned);
    assert!(
        md.contains("The samples come from the compiled generated code"),
        "{md}"
    );
    assert!(
        md.contains("20001 samples") || md.contains("samples, t ∈ [0, 20] s"),
        "{md}"
    );
}

/// A new arm's run is held to its region as the bundled arms' runs are: with the starter's speed
/// bound lowered to 1.3 rad/s (above the trajectory's 1.2566, below what the tuned DCAL's
/// transient needs), the generated crate's run stops where |q̇3| passes it, `simulate` fails
/// with the cause, the report's simulation says it, and the last samples before the stop move
/// at nearly the bound (a finite difference of q, independent of the stop rule).
#[test]
fn a_new_arms_run_stops_where_it_leaves_the_region() {
    let sb = Sandbox::new("region-user");
    assert!(armgen(sb.path(), &["new", "user_arm"]).status.success());
    let path = sb.path().join("user_arm.toml");
    let starter = std::fs::read_to_string(&path).unwrap();
    let narrow = starter.replacen("qd = 1.5 ", "qd = 1.3 ", 1);
    assert_ne!(narrow, starter, "the starter's speed bound moved");
    std::fs::write(&path, narrow).unwrap();
    let tuned = "kv=30,kp=20,ka=10,gamma=5";
    let out = armgen(
        sb.path(),
        &[
            "simulate",
            "user_arm.toml",
            "--controller",
            "dcal",
            "--gains",
            tuned,
            "-o",
            "sim",
        ],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("the state left the region: |q̇3| = 1.30"),
        "{}",
        text(&out.stderr)
    );
    let csv = std::fs::read_to_string(sb.path().join("sim/user_arm_dcal.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // The last row is the state that left the region, at the stop's time; over the period
    // before it the elbow moved at about the bound.
    let [a, b] = [&rows[rows.len() - 2], &rows[rows.len() - 1]];
    assert!((b[0] - 3e-4).abs() < 1e-12, "last sample at t = {}", b[0]);
    assert!(
        text(&out.stderr).contains("stopped at t = 3e-4 s"),
        "{}",
        text(&out.stderr)
    );
    let speed = ((b[3] - a[3]) / (b[0] - a[0])).abs();
    assert!(
        (1.2..1.4).contains(&speed),
        "|q̇3| ≈ {speed} over the last period"
    );
    let md = user_arm_dcal_report(&sb, tuned);
    assert!(
        md.contains("**Overall verdict: FAIL** — unstable: the simulation stopped at t = "),
        "{md}"
    );
    assert!(md.contains("the state left the region: |q̇3|"), "{md}");
}

/// The file set of a generated crate, with the chosen controllers only.
#[test]
fn generate_into_a_new_directory_writes_a_crate() {
    let sb = Sandbox::new("crate");
    assert!(armgen(sb.path(), &["new", "user_arm"]).status.success());
    let out = armgen(
        sb.path(),
        &[
            "generate",
            "user_arm.toml",
            "-o",
            "user_crate",
            "--controllers",
            "slotine-li,dcal",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let files: Vec<String> = snapshot(&sb.path().join("user_crate"))
        .into_iter()
        .filter(|(_, v)| v.is_some())
        .map(|(k, _)| k.display().to_string())
        .collect();
    assert_eq!(
        files,
        [
            "Cargo.toml",
            "README.md",
            "arm.toml",
            "examples/simulate.rs",
            "src/lib.rs",
            "src/user_arm/controllers/dcal.rs",
            "src/user_arm/controllers/mod.rs",
            "src/user_arm/controllers/slotine_li.rs",
            "src/user_arm/dynamics.rs",
            "src/user_arm/mod.rs",
        ]
    );
    let cargo = std::fs::read_to_string(sb.path().join("user_crate/Cargo.toml")).unwrap();
    assert!(cargo.contains("armgen = { path = "), "{cargo}");
    assert!(cargo.contains("[workspace]"), "{cargo}");
    let example =
        std::fs::read_to_string(sb.path().join("user_crate/examples/simulate.rs")).unwrap();
    assert!(example.contains("fn dcal(") && example.contains("fn slotine_li("));
    assert!(!example.contains("fn rcl("));
    // A second run into the now non-empty directory writes the module files only.
    let out = armgen(
        sb.path(),
        &["generate", "user_arm.toml", "-o", "user_crate/src/user_arm"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
}

/// The generated crate builds (`cargo check`, offline, against the runtime of this checkout).
/// Slow (tens of seconds: nalgebra is checked in a target directory of its own); set
/// `ARMGEN_SKIP_CRATE_BUILD=1` to skip.
#[test]
fn the_generated_crate_builds() {
    if std::env::var_os("ARMGEN_SKIP_CRATE_BUILD").is_some() {
        return;
    }
    let sb = Sandbox::new("crate-build");
    assert!(armgen(sb.path(), &["new", "user_arm"]).status.success());
    let out = armgen(
        sb.path(),
        &["generate", "user_arm.toml", "-o", "user_crate"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("generated-crate");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args(["check", "--offline", "--all-targets", "--quiet"])
        .current_dir(sb.path().join("user_crate"))
        .env("CARGO_TARGET_DIR", &target)
        .env_remove("RUSTFLAGS")
        .output()
        .expect("run cargo");
    assert!(
        out.status.success(),
        "the generated crate does not build:\n{}",
        text(&out.stderr)
    );
    let stderr = text(&out.stderr);
    assert!(!stderr.contains("warning"), "{stderr}");
}

#[test]
fn json_errors_are_one_object_with_location_and_hint() {
    let sb = Sandbox::new("json");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::copy(
        root.join("gen/tests/bad-input/04-negative-mass.toml"),
        sb.path().join("bad.toml"),
    )
    .unwrap();
    let out = armgen(sb.path(), &["--json", "check", "bad.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stderr).expect("one JSON object");
    let e = &v["error"];
    assert!(e["message"].as_str().unwrap().contains("mass"));
    assert_eq!(e["file"], "bad.toml");
    assert!(e["line"].as_u64().unwrap() > 0);
    assert!(e["column"].as_u64().unwrap() > 0);
    assert!(e["hint"].is_string());
    let out = armgen(sb.path(), &["--json", "simulate"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stderr).expect("one JSON object");
    assert!(v["error"]["message"].is_string());
}

#[test]
fn every_subcommand_help_has_examples() {
    let sb = Sandbox::new("help");
    for cmd in [
        "new", "list", "check", "generate", "simulate", "report", "eval",
    ] {
        let out = armgen(sb.path(), &[cmd, "--help"]);
        assert!(out.status.success(), "{cmd}");
        let stdout = text(&out.stdout);
        assert!(
            stdout.contains("Example"),
            "`armgen {cmd} --help` has no example"
        );
        assert!(stdout.contains(&format!("armgen {cmd}")), "{cmd}");
    }
}

/// The tutorial's claims (`docs/tutorial.md`, steps 4 to 6): with the example gains (chosen for
/// the book's two-link arm) DCAL's conditions hold on the starter arm but its sampled loop is
/// unstable at the arm's 0.1 ms period (the implementation check's evidence) and its simulation
/// diverges within a millisecond, so the report is FAIL ("unstable", the theorem's own verdict
/// PASS beside it) and `--deny-fail` exits 1; with the tuned gains the theorem holds and the run
/// goes to its end, but the sampled loop of a PD design has no certificate over the arm's inertia
/// range: INCONCLUSIVE, and `--deny-fail` still exits 1.
#[test]
fn dcal_on_the_starter_arm_fails_with_the_example_gains_and_is_undecided_tuned() {
    let sb = Sandbox::new("tutorial");
    assert!(armgen(sb.path(), &["new", "my_arm"]).status.success());
    for gains in [None, Some("kv=30,kp=20,ka=10,gamma=5")] {
        let mut args = vec![
            "report",
            "my_arm.toml",
            "--controller",
            "dcal",
            "-o",
            "reports",
            "--deny-fail",
        ];
        if let Some(g) = gains {
            args.extend(["--gains", g]);
        }
        let out = armgen(sb.path(), &args);
        let md = std::fs::read_to_string(sb.path().join("reports/my_arm/dcal.md")).unwrap();
        assert!(
            md.contains("| Theorem verdict | PASS (the conditions alone) |"),
            "{gains:?}: {md}"
        );
        if gains.is_none() {
            assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
            assert!(text(&out.stdout).contains("FAIL"), "{}", text(&out.stdout));
            // The sampled loop is unstable (spectral radius ≈ 10 at 0.1 ms); in the simulation,
            // with the drives saturated at the starter's effort limits, the state leaves the
            // region's speed bound within the first periods.
            assert!(
                md.contains("**Overall verdict: FAIL** — unstable: the simulation stopped at t = "),
                "{md}"
            );
            assert!(md.contains("the state left the region"), "{md}");
            assert!(md.contains("| Implementation verdict | FAIL |"), "{md}");
        } else {
            assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
            assert!(
                md.contains("**Overall verdict: INCONCLUSIVE** — not decided: the theorem's conditions hold, but the implemented loop is not certified"),
                "{md}"
            );
            assert!(
                md.contains("| Implementation verdict | INCONCLUSIVE |"),
                "{md}"
            );
            assert!(md.contains("| Simulation | ran to t = 20 s |"), "{md}");
        }
    }
}

/// The tutorial's first report (`docs/tutorial.md`, step 4): computed torque with gains for the
/// starter arm's pace is PASS in all three parts, its run converging, and `--deny-fail` passes.
#[test]
fn the_tutorials_first_report_is_a_true_pass() {
    let sb = Sandbox::new("tutorial-first");
    assert!(armgen(sb.path(), &["new", "my_arm"]).status.success());
    let out = armgen(
        sb.path(),
        &[
            "report",
            "my_arm.toml",
            "--controller",
            "computed-torque",
            "--gains",
            "kp=25,kv=10",
            "-o",
            "reports",
            "--deny-fail",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(sb.path().join("reports/my_arm/computed-torque.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["verdict"], "PASS");
    assert_eq!(json["implementation"]["verdict"], "PASS");
    let joints = json["simulation_summary"]["joints"].as_array().unwrap();
    for j in joints {
        // From 0.1 rad off to far below it: the run converges.
        assert!(j["final_abs_e"].as_f64().unwrap() < 1e-3, "{j}");
    }
    assert_eq!(json["simulation_summary"]["t_end"], 5.0);
}

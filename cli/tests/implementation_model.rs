//! The implementation model (`--velocity`, `--delay`): the report certifies the loop as selected,
//! the simulation runs that loop, and the two agree where the selection decides stability; the
//! choice is recorded in the report and its regeneration command; bad values are refused.

mod common;

use common::{armgen, Sandbox};
use std::path::{Path, PathBuf};

fn two_link() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .join("generated/src/two_link/arm.toml")
}

fn report(sb: &Sandbox, period: &str, extra: &[&str]) -> serde_json::Value {
    let arm = two_link();
    let mut args = vec![
        "report",
        arm.to_str().unwrap(),
        "--controller",
        "computed-torque",
        "--gains",
        "kp=400,kv=60",
        "--period",
        period,
        "-o",
        "out",
    ];
    args.extend_from_slice(extra);
    let out = armgen(sb.path(), &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json =
        std::fs::read_to_string(sb.path().join("out/two_link/computed-torque.json")).unwrap();
    serde_json::from_str(&json).unwrap()
}

/// k_p = 400, k_v = 60 at T = 18 ms: the held loop contracts with q̇ measured (k_v T = 1.08, inside
/// Jury's boundary), a one-period delay makes it unstable. The report certifies the first and
/// finds evidence against the second, and the simulation of each (which runs the selected loop)
/// agrees: it reaches its end in the first case and stops, diverging, in the second.
#[test]
fn the_delay_decides_stability_and_the_simulation_agrees() {
    let sb = Sandbox::new("implementation-model");
    let plain = report(&sb, "0.018", &[]);
    assert_eq!(
        plain["implementation"]["verdict"], "PASS",
        "{}",
        plain["implementation"]
    );
    assert!(plain["simulation"]["stopped_at"].is_null());
    assert_eq!(plain["sampling"]["velocity"], "measured");
    assert_eq!(plain["sampling"]["delay"], false);

    let delayed = report(&sb, "0.018", &["--delay", "1"]);
    assert_eq!(
        delayed["implementation"]["verdict"], "FAIL",
        "{}",
        delayed["implementation"]
    );
    let stopped = delayed["simulation"]["stopped_at"].as_f64();
    assert!(
        stopped.is_some_and(|t| t < 5.0),
        "the delayed run did not stop: {stopped:?}"
    );
    assert_eq!(delayed["verdict"], "FAIL");
    assert_eq!(delayed["sampling"]["delay"], true);
    let regen = delayed["regenerate"].as_str().unwrap();
    assert!(
        regen.contains("--delay 1") && !regen.contains("--velocity"),
        "{regen}"
    );
    let md = std::fs::read_to_string(sb.path().join("out/two_link/computed-torque.md")).unwrap();
    assert!(
        md.contains("a one-period computation delay"),
        "the header does not say so"
    );

    // The difference estimate at a short period: certified, and the run converges.
    let diff = report(&sb, "0.001", &["--velocity", "difference"]);
    assert_eq!(
        diff["implementation"]["verdict"], "PASS",
        "{}",
        diff["implementation"]
    );
    assert!(diff["simulation"]["stopped_at"].is_null());
    assert_eq!(diff["sampling"]["velocity"], "difference");
    assert!(diff["regenerate"]
        .as_str()
        .unwrap()
        .contains("--velocity difference"));
}

#[test]
fn bad_implementation_options_are_refused_with_exit_code_2() {
    let sb = Sandbox::new("implementation-model-bad");
    let arm = two_link();
    for extra in [["--velocity", "estimated"], ["--delay", "2"]] {
        let mut args = vec![
            "report",
            arm.to_str().unwrap(),
            "--controller",
            "pd-gravity",
            "-o",
            "out",
        ];
        args.extend_from_slice(&extra);
        let out = armgen(sb.path(), &args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(extra[0]), "{extra:?}: {err}");
        assert!(!sb.path().join("out").exists(), "{extra:?} wrote output");
    }
}

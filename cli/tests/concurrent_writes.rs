//! Two armgen processes writing the same output directory at the same moment: each run's files
//! are complete and the final set is entirely one run's (no mix, no lost temporaries), and two
//! reports for different controllers both end up in the index (no lost update).
//! `ARMGEN_LONG_TESTS=1` makes more tries (see docs/reliability.md).

mod common;

use common::{armgen, armgen_command, leftovers, snapshot, tries, two_link_with_gravity, Sandbox};
use std::path::Path;

fn ok(out: &std::process::Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Starts both commands before waiting for either.
fn together(cwd: &Path, a: &[&str], b: &[&str]) -> (std::process::Output, std::process::Output) {
    let ca = armgen_command(cwd, a)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let cb = armgen_command(cwd, b)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    (
        ca.wait_with_output().unwrap(),
        cb.wait_with_output().unwrap(),
    )
}

#[test]
fn two_generates_into_one_new_folder_give_one_whole_set() {
    let sb = Sandbox::new("concurrent-generate");
    std::fs::write(sb.path().join("a.toml"), two_link_with_gravity("9.8")).unwrap();
    std::fs::write(sb.path().join("b.toml"), two_link_with_gravity("9.81")).unwrap();
    let a = ["generate", "a.toml", "-o", "out", "--module"];
    let b = ["generate", "b.toml", "-o", "out", "--module"];
    // The two sets, each written alone.
    ok(&armgen(sb.path(), &a), "a alone");
    let set_a = snapshot(&sb.path().join("out"));
    std::fs::remove_dir_all(sb.path().join("out")).unwrap();
    ok(&armgen(sb.path(), &b), "b alone");
    let set_b = snapshot(&sb.path().join("out"));
    assert_ne!(set_a, set_b);
    let n = tries(10, 40);
    let (mut got_a, mut got_b) = (0, 0);
    for k in 0..n {
        std::fs::remove_dir_all(sb.path().join("out")).unwrap();
        let (ra, rb) = together(sb.path(), &a, &b);
        ok(&ra, &format!("try {k}: a"));
        ok(&rb, &format!("try {k}: b"));
        let got = snapshot(&sb.path().join("out"));
        assert!(leftovers(&got).is_empty(), "try {k}: {:?}", leftovers(&got));
        if got == set_a {
            got_a += 1;
        } else if got == set_b {
            got_b += 1;
        } else {
            let mixed: Vec<_> = got
                .iter()
                .filter(|(p, c)| set_a.get(*p) != Some(c))
                .map(|(p, _)| p.clone())
                .collect();
            panic!("try {k}: a mix of both runs (differing from a: {mixed:?})");
        }
    }
    eprintln!("{n} tries: the last writer was a {got_a} times, b {got_b} times");
}

#[test]
fn two_reports_for_different_controllers_both_reach_the_index() {
    let sb = Sandbox::new("concurrent-report");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::copy(
        root.join("generated/src/two_link/arm.toml"),
        sb.path().join("arm.toml"),
    )
    .unwrap();
    let a = [
        "report",
        "arm.toml",
        "--controller",
        "computed-torque",
        "-o",
        "out",
    ];
    let b = [
        "report",
        "arm.toml",
        "--controller",
        "pd-gravity",
        "-o",
        "out",
    ];
    let n = tries(10, 20);
    for k in 0..n {
        let _ = std::fs::remove_dir_all(sb.path().join("out"));
        let (ra, rb) = together(sb.path(), &a, &b);
        ok(&ra, &format!("try {k}: computed-torque"));
        ok(&rb, &format!("try {k}: pd-gravity"));
        let dir = sb.path().join("out/two_link");
        let got = snapshot(&sb.path().join("out"));
        assert!(leftovers(&got).is_empty(), "try {k}: {:?}", leftovers(&got));
        let index = std::fs::read_to_string(dir.join("index.md")).unwrap();
        for slug in ["computed-torque", "pd-gravity"] {
            let json = std::fs::read_to_string(dir.join(format!("{slug}.json"))).unwrap();
            let v: serde_json::Value = serde_json::from_str(&json)
                .unwrap_or_else(|e| panic!("try {k}: {slug}.json is not whole: {e}"));
            assert_eq!(v["controller"], slug);
            let md = std::fs::read_to_string(dir.join(format!("{slug}.md"))).unwrap();
            assert!(
                md.contains("## How to regenerate"),
                "try {k}: {slug}.md cut short"
            );
            assert!(
                index.contains(&format!("[{slug}.md]({slug}.md)")),
                "try {k}: the index lost `{slug}`:\n{index}"
            );
        }
    }
}

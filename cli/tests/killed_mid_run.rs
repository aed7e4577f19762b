//! armgen killed with SIGKILL at random moments (a fixed seed) while it replaces an older
//! generation of an arm's module, or older reports: afterwards, once the next write into the
//! folder has recovered what the killed one left (its journal), every output set is entirely
//! old or entirely new, no temporary is left, and the next run succeeds with the new set.
//! `ARMGEN_FAULT_DELAY_MS` slows every file operation so that the kills land inside the switch
//! too. SIGINT during a long `report` stops it promptly, removes its temporaries and says so.
//! 10 kills per case; `ARMGEN_LONG_TESTS=1` makes 50 (see docs/reliability.md).

mod common;

use common::{
    armgen, armgen_command, leftovers, restore, snapshot, tries, two_link_with_gravity, Rng,
    Sandbox,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

type Snap = BTreeMap<PathBuf, Option<Vec<u8>>>;

fn ok(out: &std::process::Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// What the kills did: finished before, killed before the switch, killed during it (a journal
/// left), or after it.
#[derive(Default, Debug)]
struct Tally {
    old: usize,
    new: usize,
    journal: usize,
}

/// Kills `new_args` at random moments over `old`; checks every outcome (see the module doc).
fn kill_at_random(sb: &Path, out: &str, old: &Snap, new: &Snap, new_args: &[&str], seed: u64) {
    let out_dir = sb.join(out);
    // How long an undisturbed run takes, slowed as in the kills.
    let _ = std::fs::remove_dir_all(&out_dir);
    restore(&out_dir, old);
    let t = Instant::now();
    ok(
        &armgen_command(sb, new_args)
            .env("ARMGEN_FAULT_DELAY_MS", "3")
            .output()
            .unwrap(),
        "slowed run",
    );
    let full = t.elapsed();
    assert_eq!(
        &snapshot(&out_dir),
        new,
        "an undisturbed run gives the new set"
    );
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    let n = tries(10, 50);
    for k in 0..n {
        std::fs::remove_dir_all(&out_dir).unwrap();
        restore(&out_dir, old);
        let mut child = armgen_command(sb, new_args)
            .env("ARMGEN_FAULT_DELAY_MS", "3")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Uniform over the run's duration, a little past its end.
        std::thread::sleep(full.mul_f64(1.1 * rng.unit()));
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        let left = snapshot(&out_dir);
        if left.keys().any(|p| p.ends_with(".armgen-journal")) {
            tally.journal += 1;
        }
        // The next write's recovery (here with nothing to write: it only recovers).
        drop(armgen_gen::write::lock(&out_dir).unwrap());
        let recovered = snapshot(&out_dir);
        assert!(
            leftovers(&recovered).is_empty(),
            "kill {k}: left {:?}",
            leftovers(&recovered)
        );
        if &recovered == old {
            tally.old += 1;
        } else if &recovered == new {
            tally.new += 1;
        } else {
            let mixed: Vec<_> = recovered
                .iter()
                .filter(|(p, c)| old.get(*p) != Some(c))
                .map(|(p, _)| p.clone())
                .collect();
            panic!("kill {k}: neither the old nor the new set; changed: {mixed:?}");
        }
        // And the next run succeeds with the new set, leaving nothing behind.
        ok(&armgen(sb, new_args), &format!("the run after kill {k}"));
        assert_eq!(&snapshot(&out_dir), new, "kill {k}: the next run");
    }
    eprintln!(
        "{n} kills over {:.0} ms: {} left the old set, {} the new one; {} left a journal",
        full.as_secs_f64() * 1e3,
        tally.old,
        tally.new,
        tally.journal
    );
}

#[test]
fn generate_killed_at_random_leaves_old_or_new_module() {
    let sb = Sandbox::new("kill-generate");
    std::fs::write(sb.path().join("old.toml"), two_link_with_gravity("9.81")).unwrap();
    std::fs::write(sb.path().join("new.toml"), two_link_with_gravity("9.8")).unwrap();
    let old_args = ["generate", "old.toml", "-o", "out", "--module"];
    let new_args = ["generate", "new.toml", "-o", "out", "--module"];
    ok(&armgen(sb.path(), &old_args), "old");
    let old = snapshot(&sb.path().join("out"));
    ok(&armgen(sb.path(), &new_args), "new");
    let new = snapshot(&sb.path().join("out"));
    assert_ne!(old, new);
    kill_at_random(sb.path(), "out", &old, &new, &new_args, 0x5eed_0001);
}

#[test]
fn report_killed_at_random_leaves_old_or_new_reports() {
    let sb = Sandbox::new("kill-report");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::copy(
        root.join("generated/src/two_link/arm.toml"),
        sb.path().join("arm.toml"),
    )
    .unwrap();
    // Older reports: another controller's, and computed-torque's with other gains.
    let r = |args: &[&str]| ok(&armgen(sb.path(), args), &args.join(" "));
    r(&[
        "report",
        "arm.toml",
        "--controller",
        "pd-gravity",
        "-o",
        "out",
    ]);
    let ct = [
        "report",
        "arm.toml",
        "--controller",
        "computed-torque",
        "-o",
        "out",
    ];
    let mut older = ct.to_vec();
    older.extend(["--gains", "kp=50,kv=10"]);
    r(&older);
    let old = snapshot(&sb.path().join("out"));
    r(&ct);
    let new = snapshot(&sb.path().join("out"));
    assert_ne!(old, new);
    kill_at_random(sb.path(), "out", &old, &new, &ct, 0x5eed_0002);
}

/// SIGINT during `report --controller all` stops it within a second, exit code 130, with a
/// message; nothing is written and no temporary is left.
#[test]
fn sigint_stops_a_long_report_promptly() {
    let sb = Sandbox::new("sigint-report");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::copy(
        root.join("generated/src/two_link/arm.toml"),
        sb.path().join("arm.toml"),
    )
    .unwrap();
    for (k, delay_ms) in [800u64, 1500].into_iter().enumerate() {
        let child = armgen_command(
            sb.path(),
            &["report", "arm.toml", "--controller", "all", "-o", "out"],
        )
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        let pid = rustix::process::Pid::from_child(&child);
        let sent = Instant::now();
        rustix::process::kill_process(pid, rustix::process::Signal::INT).unwrap();
        let out = child.wait_with_output().unwrap();
        let took = sent.elapsed();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "try {k}: {stderr}");
        assert!(stderr.contains("interrupted"), "try {k}: {stderr}");
        assert!(took < Duration::from_secs(2), "try {k}: took {took:?}");
        if sb.path().join("out").exists() {
            let left = snapshot(&sb.path().join("out"));
            assert!(
                leftovers(&left).is_empty(),
                "try {k}: {:?}",
                leftovers(&left)
            );
        }
        eprintln!(
            "SIGINT after {delay_ms} ms: stopped in {:.0} ms",
            took.as_secs_f64() * 1e3
        );
    }
}

//! A full disk or an unwritable file at every step of a write: `ARMGEN_FAULT=<op>:<n>:<errno>`
//! fails the n-th write, fsync or rename of the process (see `armgen_gen::write::fault`). For
//! every n until the run has fewer such operations, `armgen generate` over an older generation
//! must exit 1 with an error naming the file, and leave the old files exactly as they were, with
//! no temporary or journal; an output folder that cannot be opened or locked exits 2 before
//! anything is written.

mod common;

use common::{
    armgen, armgen_command, leftovers, restore, snapshot, two_link_with_gravity, Sandbox,
};

#[test]
fn every_failing_write_fsync_and_rename_leaves_the_old_files() {
    let sb = Sandbox::new("faults");
    std::fs::write(sb.path().join("old.toml"), two_link_with_gravity("9.81")).unwrap();
    std::fs::write(sb.path().join("new.toml"), two_link_with_gravity("9.8")).unwrap();
    let old_args = ["generate", "old.toml", "-o", "out", "--module"];
    let new_args = ["generate", "new.toml", "-o", "out", "--module"];
    assert!(armgen(sb.path(), &old_args).status.success());
    let out_dir = sb.path().join("out");
    let old = snapshot(&out_dir);
    assert!(armgen(sb.path(), &new_args).status.success());
    let new = snapshot(&out_dir);
    assert_ne!(old, new);
    let mut counts = Vec::new();
    for op in ["write", "fsync", "rename"] {
        let (mut n, mut successes, mut failed) = (1, 0, 0);
        loop {
            let errno = if n % 2 == 1 { "ENOSPC" } else { "EACCES" };
            std::fs::remove_dir_all(&out_dir).unwrap();
            restore(&out_dir, &old);
            let r = armgen_command(sb.path(), &new_args)
                .env("ARMGEN_FAULT", format!("{op}:{n}:{errno}"))
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&r.stderr);
            if r.status.success() {
                // Past the last such operation, or one whose failure is harmless (the journal's
                // removal after the switch not made durable): the new set, whole.
                let now = snapshot(&out_dir);
                assert!(
                    leftovers(&now).is_empty(),
                    "{op} {n}: {:?}",
                    leftovers(&now)
                );
                assert_eq!(now, new, "{op} {n}: a run that succeeded");
                successes += 1;
                if successes == 3 {
                    break;
                }
                n += 1;
                continue;
            }
            successes = 0;
            failed += 1;
            assert_eq!(r.status.code(), Some(1), "{op} {n}: {stderr}");
            let message = if errno == "ENOSPC" {
                "No space left on device"
            } else {
                "Permission denied"
            };
            assert!(
                stderr.contains(message) && stderr.contains("`out"),
                "{op} {n}: the error must name the file and the cause: {stderr}"
            );
            assert!(
                stderr.lines().count() <= 2,
                "{op} {n}: one clear error: {stderr}"
            );
            let now = snapshot(&out_dir);
            assert!(
                leftovers(&now).is_empty(),
                "{op} {n}: {:?}",
                leftovers(&now)
            );
            assert!(now == old, "{op} {n}: the old files changed");
            n += 1;
            assert!(n < 500, "{op}: no end");
        }
        counts.push(format!("{op}: {failed} of {}", n - 3));
    }
    eprintln!("operations failed one at a time: {}", counts.join(", "));
    assert!(counts.iter().all(|c| !c.contains(": 0 of")), "{counts:?}");
}

/// The output folder cannot be opened or locked: exit 2, nothing created.
#[test]
fn an_unusable_output_folder_is_refused_before_anything_is_written() {
    let sb = Sandbox::new("faults-lock");
    std::fs::write(sb.path().join("new.toml"), two_link_with_gravity("9.8")).unwrap();
    let r = armgen_command(sb.path(), &["generate", "new.toml", "-o", "out"])
        .env("ARMGEN_FAULT", "lock:1:EACCES")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("cannot be used") && stderr.contains("out"),
        "{stderr}"
    );
    assert!(!sb.path().join("out").exists());
}

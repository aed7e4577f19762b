//! `armgen generate` of the two-link arm into two fresh directories gives byte-identical files,
//! equal to the checked-in `generated/src/two_link/` (the same relative command is used, so the
//! headers agree too).

mod common;

use common::{armgen, snapshot, Sandbox};
use std::path::Path;

#[test]
fn generate_is_byte_for_byte_deterministic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let rel = "generated/src/two_link";
    let mut outputs = Vec::new();
    let sandboxes: Vec<Sandbox> = (0..2).map(|_| Sandbox::new("determinism")).collect();
    for sb in &sandboxes {
        std::fs::create_dir_all(sb.path().join(rel)).unwrap();
        std::fs::copy(
            root.join(rel).join("arm.toml"),
            sb.path().join(rel).join("arm.toml"),
        )
        .unwrap();
        let out = armgen(
            sb.path(),
            &["generate", &format!("{rel}/arm.toml"), "-o", rel],
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        outputs.push(snapshot(&sb.path().join(rel)));
    }
    for f in ["arm.toml", "mod.rs", "dynamics.rs", "controllers/mod.rs"] {
        assert!(
            outputs[0].contains_key(Path::new(f)),
            "{f} missing: {:?}",
            outputs[0].keys()
        );
    }
    assert!(outputs[0] == outputs[1], "the two runs differ");
    // Every generated file (the arm module and each controller) equals the checked-in one.
    for (f, contents) in &outputs[0] {
        let Some(contents) = contents else { continue };
        let checked_in = std::fs::read(root.join(rel).join(f)).unwrap();
        assert!(
            contents.as_slice() == checked_in.as_slice(),
            "{rel}/{} differs from the checked-in file",
            f.display()
        );
    }
}

/// `armgen report` twice into two fresh folders, and once more with one worker thread for the
/// bounds (`ARMGEN_THREADS=1`), gives byte-identical files (Markdown, JSON, SVG, index), for
/// computed torque and for a controller whose conditions are LMIs solved by clarabel
/// (spong-saturation).
#[test]
fn report_is_byte_for_byte_deterministic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let sb = Sandbox::new("determinism-report");
    std::fs::copy(
        root.join("generated/src/two_link/arm.toml"),
        sb.path().join("arm.toml"),
    )
    .unwrap();
    for slug in ["computed-torque", "spong-saturation"] {
        let mut runs = Vec::new();
        // Twice with the two bound searches side by side, once with one worker thread.
        for (k, threads) in ["2", "2", "1"].iter().enumerate() {
            let out = format!("{slug}-{k}");
            let r = common::armgen_command(
                sb.path(),
                &["report", "arm.toml", "--controller", slug, "-o", &out],
            )
            .env("ARMGEN_THREADS", threads)
            .output()
            .unwrap();
            assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
            runs.push(snapshot(&sb.path().join(&out)));
        }
        assert!(runs[0].len() >= 4, "{slug}: {:?}", runs[0].keys());
        for (k, run) in runs.iter().enumerate().skip(1) {
            for (path, contents) in &runs[0] {
                assert!(
                    run.get(path) == Some(contents),
                    "{slug}: {} differs between run 0 and run {k} ({} worker threads)",
                    path.display(),
                    if k == 2 { 1 } else { 2 }
                );
            }
            assert_eq!(runs[0].len(), run.len());
        }
    }
}

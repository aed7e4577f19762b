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

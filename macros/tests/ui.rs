//! UI tests of the proc-macros with trybuild: `ui/pass/` must compile and run, each case of
//! `ui/bad_description/` (arm!) and `ui/controller_*/` (controller!, one folder per failure class)
//! must fail with exactly its `.stderr` (regenerate with
//! `TRYBUILD=overwrite cargo test -p armgen-macros --test ui`, then read the diff).
//!
//! Compiler messages change between releases, so the compile-fail comparisons only run on the
//! compiler recorded in `ui/RUSTC_VERSION` (the `rustc --version` line the `.stderr` files were
//! made with); on any other compiler they are skipped with a message and the pass cases still run.
//! After regenerating the `.stderr` files on a new compiler, update `RUSTC_VERSION`.
//!
//! Paths in `arm!` are relative to `CARGO_MANIFEST_DIR`, which for trybuild's cases is its scratch
//! crate `<target>/tests/trybuild/armgen-macros/`, not this crate: the fixtures are copied there
//! first so that the cases read `"fixtures/…"` as a user's crate would.

use std::path::{Path, PathBuf};
use std::process::Command;

fn rustc_version() -> Option<String> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let out = Command::new(rustc).arg("--version").output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// trybuild's scratch crate: `<target>/tests/trybuild/<crate name>/`.
fn trybuild_crate_dir() -> PathBuf {
    // CARGO_TARGET_TMPDIR is `<target>/tmp`.
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("CARGO_TARGET_TMPDIR has a parent")
        .to_path_buf();
    target
        .join("tests")
        .join("trybuild")
        .join(env!("CARGO_PKG_NAME"))
}

fn copy_fixtures() {
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ui/fixtures");
    let to = trybuild_crate_dir().join("fixtures");
    std::fs::create_dir_all(&to).unwrap();
    for entry in std::fs::read_dir(&from).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
    }
}

#[test]
fn ui() {
    copy_fixtures();
    let t = trybuild::TestCases::new();
    t.pass("tests/ui/pass/*.rs");
    let pinned = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ui/RUSTC_VERSION"),
    )
    .unwrap();
    let pinned = pinned.trim();
    match rustc_version() {
        Some(v) if v == pinned => {
            t.compile_fail("tests/ui/bad_description/*.rs");
            t.compile_fail("tests/ui/controller_*/*.rs");
        }
        other => {
            eprintln!(
            "SKIPPED the compile-fail UI tests: their .stderr files were made with `{pinned}`, \
             this compiler is `{}`; the pass cases still run. To re-pin, run \
             `TRYBUILD=overwrite cargo test -p armgen-macros --test ui`, review the .stderr \
             diffs and write the new `rustc --version` into macros/tests/ui/RUSTC_VERSION.",
            other.as_deref().unwrap_or("unknown (`rustc --version` failed)")
        )
        }
    }
}

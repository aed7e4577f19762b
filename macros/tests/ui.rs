//! UI tests of the proc-macros with trybuild: `ui/pass/` must compile and run, each case of
//! `ui/bad_description/` (arm!) and `ui/controller_*/` (controller!, one folder per failure class)
//! must fail with exactly its `.stderr` (regenerate with
//! `TRYBUILD=overwrite cargo test -p armgen-macros --test ui`, then read the diff).
//!
//! Compiler messages change between releases, so the `.stderr` files belong to one compiler: the
//! one `rust-toolchain.toml` at the workspace root pins. On any other compiler this test fails
//! and says so (it does not skip: a skipped UI suite looks like a passing one). After moving the
//! pin, regenerate the `.stderr` files and read the diff.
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

/// The `channel` of the workspace's `rust-toolchain.toml`, e.g. `1.95.0`.
fn pinned_channel() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rust-toolchain.toml");
    let text = std::fs::read_to_string(&path).expect("rust-toolchain.toml at the workspace root");
    text.lines()
        .find_map(|l| l.trim().strip_prefix("channel = "))
        .map(|v| v.trim_matches('"').to_string())
        .expect("rust-toolchain.toml names a channel")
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
    let pinned = pinned_channel();
    let found = rustc_version().unwrap_or_else(|| "unknown (`rustc --version` failed)".into());
    assert!(
        found.starts_with(&format!("rustc {pinned} ")),
        "the UI expectations were made with rustc {pinned} (rust-toolchain.toml), this compiler \
         is `{found}`: run the tests with the pinned toolchain, or move the pin and regenerate the \
         .stderr files with `TRYBUILD=overwrite cargo test -p armgen-macros --test ui`"
    );
    t.compile_fail("tests/ui/bad_description/*.rs");
    t.compile_fail("tests/ui/controller_*/*.rs");
}

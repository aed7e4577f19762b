//! UI tests of the proc-macros: each case of `ui/pass/` must compile and run; each case of
//! `ui/bad_description/` (arm!) and `ui/controller_*/` (controller!, one folder per failure class)
//! must fail to compile with exactly its `.stderr` (regenerate with
//! `UI_OVERWRITE=1 cargo test --workspace --test ui`, then read the diff; `--workspace` keeps the
//! features of the workspace build, so nothing is rebuilt).
//!
//! Each case is compiled by `rustc` directly, as a user's crate would be, against the `armgen`
//! library (with its `macros` feature) that cargo already built for this workspace. Written by hand
//! instead of with trybuild: trybuild builds a scratch crate in a target folder of its own with
//! rustflags of its own, which compiled the whole verifier stack (clarabel, faer, nalgebra) a
//! second time, 10-30 minutes of every CI run; here the cases cost what the macros cost.
//!
//! Compiler messages change between releases, so the `.stderr` files belong to one compiler: the
//! one `rust-toolchain.toml` at the workspace root pins. On any other compiler this test fails
//! and says so (it does not skip: a skipped UI suite looks like a passing one). After moving the
//! pin, regenerate the `.stderr` files and read the diff.
//!
//! Paths in `arm!` are relative to `CARGO_MANIFEST_DIR`, which each case gets as `tests/ui/`, so
//! that the cases read `"fixtures/…"` as a user's crate reads files beside its `Cargo.toml`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// This crate's folder (`macros/`): the cases are named relative to it, as rustc prints them.
fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn rustc() -> Command {
    Command::new(std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into()))
}

fn rustc_version() -> Option<String> {
    let out = rustc().arg("--version").output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The `channel` of the workspace's `rust-toolchain.toml`, e.g. `1.95.0`.
fn pinned_channel() -> String {
    let path = crate_dir().join("../rust-toolchain.toml");
    let text = std::fs::read_to_string(&path).expect("rust-toolchain.toml at the workspace root");
    text.lines()
        .find_map(|l| l.trim().strip_prefix("channel = "))
        .map(|v| v.trim_matches('"').to_string())
        .expect("rust-toolchain.toml names a channel")
}

/// The `armgen` rlib with the `macros` feature, from cargo: the command is the one that built
/// this test (`cargo test --workspace`), so it compiles nothing; with `-p armgen` instead, cargo
/// would resolve other features and rebuild a dozen crates.
fn armgen_rlib() -> PathBuf {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(crate_dir().join(".."))
        .args([
            "test",
            "--workspace",
            "--no-run",
            "--offline",
            "--message-format=json",
        ])
        .output()
        .expect("run cargo");
    assert!(
        out.status.success(),
        "cargo test --workspace --no-run failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Cargo names the rlib it copies to `<target>/debug/` and the metadata file in `deps/`; the
    // case needs the rlib beside its dependencies, in `deps/`.
    let stdout = String::from_utf8_lossy(&out.stdout);
    let rmeta = stdout
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|m| {
            m["reason"] == "compiler-artifact"
                && m["target"]["name"] == "armgen"
                && m["features"]
                    .as_array()
                    .is_some_and(|f| f.iter().any(|x| x == "macros"))
        })
        .flat_map(|m| m["filenames"].as_array().cloned().unwrap_or_default())
        .filter_map(|f| f.as_str().map(PathBuf::from))
        .find(|f| f.extension().is_some_and(|e| e == "rmeta" || e == "rlib"))
        .expect("cargo reports the armgen library");
    let rlib = rmeta.with_extension("rlib");
    assert!(rlib.exists(), "{} is missing", rlib.display());
    rlib
}

/// Where the cases' binaries go (`<target>/tmp/ui/`).
fn out_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("ui");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `rustc` on one case (a path relative to this crate), as a binary of edition 2021.
fn compile(case: &Path, rlib: &Path, out: &Path) -> std::process::Output {
    let deps = rlib.parent().expect("the rlib is in a folder");
    rustc()
        .current_dir(crate_dir())
        .env("CARGO_MANIFEST_DIR", crate_dir().join("tests/ui"))
        .args(["--edition", "2021", "--crate-type", "bin"])
        .args(["--error-format", "human", "--diagnostic-width=140"])
        .args(["-A", "dead_code", "-C", "opt-level=1"])
        .arg("--extern")
        .arg(format!("armgen={}", rlib.display()))
        .arg("-L")
        .arg(format!("dependency={}", deps.display()))
        .arg("-o")
        .arg(out)
        .arg(case)
        .output()
        .expect("run rustc")
}

/// The compiler's message without the summary lines that only count the errors.
fn normalize(stderr: &str) -> String {
    let kept: Vec<&str> = stderr
        .lines()
        .filter(|l| {
            !(l.starts_with("error: aborting due to")
                || l.starts_with("For more information about")
                || l.starts_with("Some errors have detailed explanations")
                || (l.starts_with("warning: ") && l.ends_with(" emitted")))
        })
        .map(str::trim_end)
        .collect();
    let mut s = kept.join("\n");
    s.truncate(s.trim_end().len());
    s.push('\n');
    s
}

/// The `.rs` files of `tests/ui/<dir>` for every folder matching `prefix*`, sorted.
fn cases(prefix: &str) -> Vec<PathBuf> {
    let ui = crate_dir().join("tests/ui");
    let mut out = Vec::new();
    for dir in std::fs::read_dir(&ui).unwrap() {
        let dir = dir.unwrap().path();
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        if !dir.is_dir() || !name.starts_with(prefix) {
            continue;
        }
        for f in std::fs::read_dir(&dir).unwrap() {
            let f = f.unwrap().path();
            if f.extension().is_some_and(|e| e == "rs") {
                out.push(f.strip_prefix(crate_dir()).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn ui() {
    let pinned = pinned_channel();
    let found = rustc_version().unwrap_or_else(|| "unknown (`rustc --version` failed)".into());
    assert!(
        found.starts_with(&format!("rustc {pinned} ")),
        "the UI expectations were made with rustc {pinned} (rust-toolchain.toml), this compiler \
         is `{found}`: run the tests with the pinned toolchain, or move the pin and regenerate the \
         .stderr files with `UI_OVERWRITE=1 cargo test --workspace --test ui`"
    );
    let rlib = armgen_rlib();
    let out = out_dir();
    let overwrite = std::env::var_os("UI_OVERWRITE").is_some();
    let mut failures = Vec::new();

    let pass = cases("pass");
    assert!(!pass.is_empty(), "no case in tests/ui/pass");
    for case in &pass {
        let bin = out.join(case.file_stem().unwrap());
        let c = compile(case, &rlib, &bin);
        if !c.status.success() {
            failures.push(format!(
                "{} must compile:\n{}",
                case.display(),
                String::from_utf8_lossy(&c.stderr)
            ));
            continue;
        }
        let r = Command::new(&bin).output().expect("run the case");
        if !r.status.success() {
            failures.push(format!(
                "{} compiled but its run failed:\n{}",
                case.display(),
                String::from_utf8_lossy(&r.stderr)
            ));
        }
    }

    let fail: Vec<PathBuf> = [cases("bad_description"), cases("controller_")].concat();
    assert!(fail.len() >= 10, "the compile-fail cases are missing");
    for case in &fail {
        let c = compile(case, &rlib, &out.join(case.file_stem().unwrap()));
        if c.status.success() {
            failures.push(format!("{} compiled but must fail", case.display()));
            continue;
        }
        let got = normalize(&String::from_utf8_lossy(&c.stderr));
        let expected_path = crate_dir().join(case.with_extension("stderr"));
        if overwrite {
            std::fs::write(&expected_path, &got).unwrap();
            continue;
        }
        let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if got != expected {
            failures.push(format!(
                "{} fails with another message than {}:\n--- expected\n{expected}--- got\n{got}",
                case.display(),
                expected_path.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} UI cases failed (after a deliberate change, regenerate with \
         `UI_OVERWRITE=1 cargo test --workspace --test ui` and read the diff):\n\n{}",
        failures.len(),
        pass.len() + fail.len(),
        failures.join("\n\n")
    );
}

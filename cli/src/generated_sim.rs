//! `armgen report` on an arm that is not bundled: the closed loop is simulated by the generated
//! code itself. This binary contains compiled generated code for the bundled arms only, so for
//! any other arm the crate `armgen generate` writes (with the one controller and the report's
//! gains) is built with cargo (release) and its `simulate` example is run with `ARMGEN_SAMPLES`
//! set, which makes it write the samples that the report plots (`samples/<slug>.json`), read by
//! [`armgen_reports::samples`] as the example's `verify` feature reads them in process.
//!
//! Only the user's own files are built and run:
//!
//! * The build folder is `armgen/report/` under the user's cache directory (`$XDG_CACHE_HOME`,
//!   else `~/.cache`), never a shared folder such as `/tmp`. `armgen/` and `armgen/report/` are
//!   created with mode 0700; an existing one must be a directory (not a symbolic link) owned by
//!   this user with no group or other permissions, else the command stops with exit code 2
//!   before anything is built ([`check_build_folder`]).
//! * The crate folder `armgen/report/<arm>/` is removed and written from scratch on every run, so
//!   no planted `build.rs`, `.cargo/config.toml` or `rust-toolchain.toml` survives in it; its
//!   manifest says `build = false` anyway.
//! * cargo runs in `armgen/report/` (it reads `.cargo/config.toml`, and rustup
//!   `rust-toolchain.toml`, from the folder it runs in and every parent), which must hold
//!   neither, nor may `armgen/`; above them are the user's own folders.
//! * The cargo target folder `armgen/report/target/` is shared by the arms (later runs only
//!   rebuild what changed), inside the private folder; before each build the generated crate's
//!   own artifacts (its fingerprints and the example binaries) are removed, so the example run
//!   is always the one just linked from the sources just written, never a prepared binary.
//! * Everything under `armgen/report/` is written and built under the folder's lock
//!   ([`armgen_gen::write::lock`]): two reports at once take turns.

use crate::crate_gen;
use crate::Failure;
use armgen_gen::controllers::{GainInput, Gains};
use armgen_gen::diag::Diagnostic;
use armgen_reports::render::Simulation;
use armgen_reports::report::SampleSource;
use armgen_reports::samples::GeneratedExample;
use armgen_sim::suite::Prepared;
use armgen_theory::scenario::Scenario;
use armgen_theory::Theory;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The user's cache directory: `$XDG_CACHE_HOME` if absolute, else `$HOME/.cache`.
fn cache_home() -> Option<PathBuf> {
    if let Some(x) = std::env::var_os("XDG_CACHE_HOME").map(PathBuf::from) {
        if x.is_absolute() {
            return Some(x);
        }
    }
    std::env::var_os("HOME")
        .map(PathBuf::from)
        .filter(|h| h.is_absolute())
        .map(|h| h.join(".cache"))
}

/// Creates `dir` with mode 0700 if missing (its parent must exist), then checks that it is a
/// directory, not a symbolic link, owned by this user, with no group or other permissions.
fn private_dir(dir: &Path) -> Result<(), String> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{DirBuilderExt, MetadataExt};
        match std::fs::DirBuilder::new().mode(0o700).create(dir) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(format!("cannot create `{}`: {e}", dir.display())),
        }
        let m = std::fs::symlink_metadata(dir)
            .map_err(|e| format!("cannot read `{}`: {e}", dir.display()))?;
        if m.file_type().is_symlink() {
            return Err(format!(
                "`{}` is a symbolic link; armgen builds only in a folder of its own",
                dir.display()
            ));
        }
        if !m.is_dir() {
            return Err(format!("`{}` is not a directory", dir.display()));
        }
        let me = rustix::process::geteuid().as_raw();
        if m.uid() != me {
            return Err(format!(
                "`{}` belongs to user {}, not to you (user {me}): its contents could be anyone's",
                dir.display(),
                m.uid()
            ));
        }
        if m.mode() & 0o077 != 0 {
            return Err(format!(
                "`{}` has mode {:o}: others may write into it, so its contents could be anyone's",
                dir.display(),
                m.mode() & 0o7777
            ));
        }
        Ok(())
    }
    #[cfg(not(unix))]
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))
}

/// The build folder (`<cache>/armgen/report/`), created or checked (see the module
/// documentation). Bad: exit code 2, nothing built.
pub fn check_build_folder() -> Result<PathBuf, Failure> {
    let fail = |what: String| {
        Failure::Input(
            Box::new(Diagnostic::file("<build folder>", what).help(
                "armgen builds a new arm's generated crate under your cache folder \
                 ($XDG_CACHE_HOME or ~/.cache, `armgen/report/`); remove the folder named (it is \
                 created anew with mode 0700) or point XDG_CACHE_HOME elsewhere",
            )),
            None,
        )
    };
    let cache = cache_home()
        .ok_or_else(|| fail("neither XDG_CACHE_HOME nor HOME is set to an absolute path".into()))?;
    std::fs::create_dir_all(&cache)
        .map_err(|e| fail(format!("cannot create `{}`: {e}", cache.display())))?;
    let armgen = cache.join("armgen");
    let root = armgen.join("report");
    for dir in [&armgen, &root] {
        private_dir(dir).map_err(fail)?;
        for planted in [".cargo", "rust-toolchain", "rust-toolchain.toml"] {
            let p = dir.join(planted);
            if std::fs::symlink_metadata(&p).is_ok() {
                return Err(fail(format!(
                    "`{}` exists: cargo would read it when building the generated crate",
                    p.display()
                )));
            }
        }
    }
    private_dir(&root.join("target")).map_err(fail)?;
    Ok(root)
}

/// Simulates `th` with `gains` on `prep`'s arm by compiling and running its generated crate.
/// `Err` says why there are no samples (it goes into the report).
pub fn simulate(
    prep: &Prepared,
    th: &dyn Theory,
    gains: &Gains,
    sc: &Scenario,
) -> Result<Simulation, String> {
    let run = |_: &str, gains: &Gains, sc: &Scenario| build_and_run(prep, th, gains, sc);
    // The same reading of the samples as the `verify` feature of the example, in process.
    let source = GeneratedExample {
        arm: &prep.arm.name,
        run: &run,
    };
    source.simulate(th, gains, sc)
}

/// Writes, builds and runs the crate for `th` with `gains` and `sc`; the samples' JSON.
fn build_and_run(
    prep: &Prepared,
    th: &dyn Theory,
    gains: &Gains,
    sc: &Scenario,
) -> Result<String, String> {
    let spec = th.spec();
    let arm = &prep.arm;
    let root = check_build_folder().map_err(|f| match f {
        Failure::Input(d, _) => d.message,
        Failure::Other(m) => m,
    })?;
    let lock = armgen_gen::write::lock(&root)
        .map_err(|e| format!("cannot lock `{}`: {e}", root.display()))?;
    let dir = root.join(&arm.name);
    let target = root.join("target");
    let input: GainInput = gains
        .values
        .iter()
        .map(|(k, v)| (k.clone(), (v.clone(), None)))
        .collect();
    let command = armgen_gen::generate::command_line(&[
        "armgen",
        "report",
        &prep.source,
        "--controller",
        spec.slug,
    ]);
    let mut files = crate_gen::crate_files(
        arm,
        Path::new(&prep.source),
        &prep.text,
        &command,
        &[spec],
        Some(&input),
        Some(sc),
    );
    // The checkout's lock file pins the versions already in the local cargo cache, so the build
    // needs no registry access.
    let lock_file = crate_gen::runtime_path().join("../Cargo.lock");
    if let Ok(text) = std::fs::read_to_string(&lock_file) {
        files.push(armgen_gen::write::OutFile {
            path: "Cargo.lock".into(),
            contents: text,
        });
    }
    for f in &mut files {
        f.path = Path::new(&arm.name).join(&f.path);
    }
    // From scratch: nothing planted in the crate folder survives.
    match std::fs::symlink_metadata(&dir) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(&dir),
        Ok(_) => std::fs::remove_file(&dir),
        Err(_) => Ok(()),
    }
    .map_err(|e| format!("cannot clear `{}`: {e}", dir.display()))?;
    lock.write_all(&files).map_err(|e| {
        format!(
            "cannot write the generated crate into `{}`: {e}",
            dir.display()
        )
    })?;
    remove_own_artifacts(&target, &arm.name)
        .map_err(|e| format!("cannot clear the old build in `{}`: {e}", target.display()))?;
    let samples = dir.join("samples");
    let file = samples.join(format!("{}.json", spec.slug));
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let manifest = dir.join("Cargo.toml");
    let out = Command::new(cargo)
        .args(["run", "--release", "--quiet", "--example", "simulate"])
        .arg("--manifest-path")
        .arg(&manifest)
        .current_dir(&root)
        .env("CARGO_TARGET_DIR", &target)
        .env("ARMGEN_SAMPLES", &samples)
        .output()
        .map_err(|e| format!("cannot run cargo to build the generated crate: {e}"))?;
    std::fs::read_to_string(&file).map_err(|_| {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = stderr.lines().rev().take(6).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        format!(
            "building or running the generated crate in `{}` failed ({}): {}",
            dir.display(),
            out.status,
            tail.join(" / ")
        )
    })
}

/// Removes what a previous build of the package `name` left in the target folder: its
/// fingerprints, objects and the example binaries, so cargo compiles and links the example from
/// the sources just written (the dependencies' artifacts stay: they are in the private folder).
fn remove_own_artifacts(target: &Path, name: &str) -> std::io::Result<()> {
    let release = target.join("release");
    let examples = release.join("examples");
    if std::fs::symlink_metadata(&examples).is_ok() {
        std::fs::remove_dir_all(&examples)?;
    }
    let prefixes = [
        format!("{name}-"),
        format!("lib{name}-"),
        format!("lib{name}."),
    ];
    for sub in [".fingerprint", "deps", "build", "incremental"] {
        let Ok(list) = std::fs::read_dir(release.join(sub)) else {
            continue;
        };
        for e in list.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if prefixes.iter().any(|p| n.starts_with(p.as_str())) || n.starts_with("simulate-") {
                let p = e.path();
                if e.file_type()?.is_dir() {
                    std::fs::remove_dir_all(&p)?;
                } else {
                    std::fs::remove_file(&p)?;
                }
            }
        }
    }
    Ok(())
}

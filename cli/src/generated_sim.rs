//! `armgen report` on an arm that is not bundled: the closed loop is simulated by the generated
//! code itself. This binary contains compiled generated code for the bundled arms only, so for
//! any other arm the crate `armgen generate` writes (with the one controller and the report's
//! gains) is written into `armgen-report/<arm>/` under the system's temporary folder, built with
//! cargo (release; one shared target folder beside it, so later runs only rebuild what changed),
//! and its `simulate` example is run with `ARMGEN_SAMPLES` set, which makes it write the samples
//! that the report plots (`samples/<slug>.json`), read by [`armgen_reports::samples`] as the
//! example's `verify` feature reads them in process.

use crate::crate_gen;
use armgen_gen::controllers::{GainInput, Gains};
use armgen_gen::write::write_all;
use armgen_reports::render::Simulation;
use armgen_reports::report::SampleSource;
use armgen_reports::samples::GeneratedExample;
use armgen_sim::suite::Prepared;
use armgen_theory::scenario::Scenario;
use armgen_theory::Theory;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The build folder of `arm`'s crate and the shared cargo target folder.
fn folders(arm: &str) -> (PathBuf, PathBuf) {
    let root = std::env::temp_dir().join("armgen-report");
    (root.join(arm), root.join("target"))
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
    let (dir, target) = folders(&arm.name);
    let input: GainInput = gains
        .values
        .iter()
        .map(|(k, v)| (k.clone(), (v.clone(), None)))
        .collect();
    let command = format!("armgen report {} --controller {}", prep.source, spec.slug);
    let files = crate_gen::crate_files(
        arm,
        Path::new(&prep.source),
        &prep.text,
        &command,
        &[spec],
        Some(&input),
        Some(sc),
    );
    write_all(&dir, &files).map_err(|e| {
        format!(
            "cannot write the generated crate into `{}`: {e}",
            dir.display()
        )
    })?;
    // The checkout's lock file pins the versions already in the local cargo cache, so the build
    // needs no registry access.
    let lock = crate_gen::runtime_path().join("../Cargo.lock");
    if !dir.join("Cargo.lock").exists() && lock.is_file() {
        let _ = std::fs::copy(&lock, dir.join("Cargo.lock"));
    }
    let samples = dir.join("samples");
    let file = samples.join(format!("{}.json", spec.slug));
    let _ = std::fs::remove_file(&file);
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args(["run", "--release", "--quiet", "--example", "simulate"])
        .current_dir(&dir)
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

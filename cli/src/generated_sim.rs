//! `armgen report` on an arm that is not bundled: the closed loop is simulated by the generated
//! code itself. This binary contains compiled generated code for the bundled arms only, so for
//! any other arm the crate `armgen generate` writes (with the one controller and the report's
//! gains) is written into `armgen-report/<arm>/` under the system's temporary folder, built with
//! cargo (release; one shared target folder beside it, so later runs only rebuild what changed),
//! and its `simulate` example is run with `ARMGEN_SAMPLES` set, which makes it write the samples
//! that the report plots (`samples/<slug>.json`).

use crate::crate_gen;
use armgen_gen::controllers::{GainInput, Gains, Needs};
use armgen_gen::write::write_all;
use armgen_reports::render::Simulation;
use armgen_reports::scenario::Scenario;
use armgen_reports::theory::Theory;
use armgen_sim::suite::Prepared;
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
    let spec = th.spec();
    if spec.needs != Needs::Rigid {
        return Err(format!(
            "the generated crate's example simulates rigid arms only, and `{}` needs the motor or \
             elasticity states",
            spec.slug
        ));
    }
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
    let text = std::fs::read_to_string(&file).map_err(|_| {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = stderr.lines().rev().take(6).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        format!(
            "building or running the generated crate in `{}` failed ({}): {}",
            dir.display(),
            out.status,
            tail.join(" / ")
        )
    })?;
    parse(&text, sc, spec.slug, spec.adaptive, &arm.name)
}

/// The example's samples as the report's simulation.
fn parse(
    text: &str,
    sc: &Scenario,
    slug: &str,
    adaptive: bool,
    arm: &str,
) -> Result<Simulation, String> {
    let bad = |e: String| format!("the generated crate's samples are unreadable: {e}");
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
    let get = |k: &str| -> Result<Vec<Vec<f64>>, String> {
        serde_json::from_value(v[k].clone()).map_err(|e| bad(format!("`{k}`: {e}")))
    };
    let t: Vec<f64> = serde_json::from_value(v["t"].clone()).map_err(|e| bad(e.to_string()))?;
    let mut description = format!(
        "{} The samples come from the compiled generated code: the crate `armgen generate` writes \
         for `{arm}` with this controller and these gains, built by cargo (release) in \
         `armgen-report/{arm}/` under the temporary folder and run as its `simulate` example.",
        sc.description
    );
    if slug == "adaptive-robust" {
        description.push_str(
            " Unlike the bundled arms' runs, the example's plant has no friction the controller \
             does not know.",
        );
    }
    if adaptive {
        description.push_str(" The example does not record the parameter estimates.");
    }
    if let Some(ts) = v["stopped_at"].as_f64() {
        description.push_str(&format!(
            "\n\n**The simulation stopped at t = {} s: M not positive definite or the state not finite.**",
            armgen_reports::render::fmt_num(ts)
        ));
    }
    let sim = Simulation {
        t,
        q: get("q")?,
        q_des: get("q_des")?,
        qd_des: get("qd_des")?,
        e: get("e")?,
        tau: get("tau")?,
        theta_hat: None,
        description,
    };
    sim.validate().map_err(bad)?;
    Ok(sim)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_read_back_and_checked() {
        let sc = Scenario {
            duration: 1.0,
            dt: 0.5,
            trajectory: armgen_reports::trajectory::Trajectory::SetPoint { q: vec![0.0] },
            theta_plant: vec![],
            theta_hat: vec![],
            q0: vec![0.0],
            qd0: vec![0.0],
            disturbance: vec![0.0],
            disturbance_freq: 0.0,
            record_every: 1,
            description: "RK4.".into(),
        };
        let ok = r#"{"t":[0.0,0.5],"q":[[0.1],[0.2]],"q_des":[[0.0],[0.0]],"qd_des":[[0.0],[0.0]],"e":[[-0.1],[-0.2]],"tau":[[1.0],[2.0]],"stopped_at":0.5}"#;
        let sim = parse(ok, &sc, "pd-gravity", false, "a").unwrap();
        assert_eq!(sim.e[1], vec![-0.2]);
        assert!(sim.description.contains("stopped at t = 0.5"));
        // One row short, and a non-finite value written as `null`: refused, with the reason.
        let short = ok.replace("\"tau\":[[1.0],[2.0]]", "\"tau\":[[1.0]]");
        assert!(parse(&short, &sc, "pd-gravity", false, "a")
            .unwrap_err()
            .contains("tau"));
        let nan = ok.replace("[[1.0],[2.0]]", "[[1.0],[null]]");
        assert!(parse(&nan, &sc, "pd-gravity", false, "a").is_err());
    }
}

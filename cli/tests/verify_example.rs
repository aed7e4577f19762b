//! The two ways to the verification report of a generated crate's controller write the same
//! files: `armgen report arm.toml …` run in the crate (the CLI builds the crate's code under the
//! user's cache folder and runs its example as a subprocess), and what the example's `verify`
//! feature runs in process: `armgen_reports::report` with the example's gains and
//! `armgen_reports::samples::GeneratedExample`, here fed with the samples that the compiled
//! example code recorded. The example's own build with `verify` takes minutes (the verifier), too
//! long for this suite; the docs give the time measured.

mod common;

use armgen_gen::controllers::{gains::parse_assignments, Gains};
use armgen_reports::report::{output_files, report};
use armgen_reports::samples::GeneratedExample;
use armgen_theory::scenario::Scenario;
use armgen_theory::Context;
use common::{armgen, snapshot, test_cache, Sandbox};

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The `gain_arg` string of the first controller of a generated example.
fn gain_arg(example: &str) -> String {
    let line = example
        .lines()
        .find_map(|l| l.trim().strip_prefix("gain_arg: \""))
        .expect("the example lists its gains");
    // A Rust string literal of `name=value,...` (numbers and brackets only: no escapes).
    line.trim_end_matches(',').trim_end_matches('"').to_string()
}

#[test]
fn the_verify_example_and_armgen_report_write_the_same_files() {
    let sb = Sandbox::new("verify-same");
    // An arm name of its own: the CLI's build folder under the cache folder is per arm, and other
    // tests build theirs at the same time.
    assert!(armgen(sb.path(), &["new", "verify_arm"]).status.success());
    let out = armgen(
        sb.path(),
        &[
            "generate",
            "verify_arm.toml",
            "-o",
            "crate",
            "--controllers",
            "pd-gravity",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let dir = sb.path().join("crate");

    // The CLI, as the crate's README says (default gains: those the example was generated with).
    let out = armgen(
        &dir,
        &[
            "report",
            "arm.toml",
            "--controller",
            "pd-gravity",
            "-o",
            "cli",
        ],
    );
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let build = test_cache().join("armgen/report/verify_arm");
    let recorded = std::fs::read_to_string(build.join("samples/pd-gravity.json")).unwrap();

    // The example's `verify` path: its description copy, its gains, the same functions.
    let example = std::fs::read_to_string(dir.join("examples/simulate.rs")).unwrap();
    let gains = parse_assignments(&gain_arg(&example)).unwrap();
    let description = std::fs::read_to_string(dir.join("arm.toml")).unwrap();
    let arm = armgen_gen::describe::parse_toml("arm.toml", &description).unwrap();
    let dynamics = armgen_gen::dynamics::derive(&arm);
    let ctx = Context::new(&arm, &dynamics);
    let run = |slug: &str, _: &Gains, _: &Scenario| -> Result<String, String> {
        assert_eq!(slug, "pd-gravity");
        Ok(recorded.clone())
    };
    let samples = GeneratedExample {
        arm: "verify_arm",
        run: &run,
    };
    let r = report(&ctx, "arm.toml", "pd-gravity", Some(&gains), &samples).unwrap();
    let lib = dir.join("lib");
    armgen_gen::write::write_all(&lib, &output_files(&lib, "verify_arm", &[r])).unwrap();

    let (cli, lib) = (snapshot(&dir.join("cli")), snapshot(&lib));
    assert_eq!(
        cli.keys().collect::<Vec<_>>(),
        lib.keys().collect::<Vec<_>>()
    );
    for (path, contents) in &cli {
        assert!(contents == &lib[path], "`{}` differs", path.display());
    }
    let md = std::fs::read_to_string(dir.join("cli/verify_arm/pd-gravity.md")).unwrap();
    assert!(
        md.contains("The samples come from the compiled generated code"),
        "{md}"
    );

    // Without `verify`, the example (built and run by the CLI above) wrote a simulation report,
    // which ends with how to get the verified one.
    let sim =
        std::fs::read_to_string(build.join("reports/verify_arm/pd-gravity-simulation.md")).unwrap();
    assert!(sim.contains("| joint | final e |"), "{sim}");
    assert!(sim.contains("--features verify"), "{sim}");
}

//! One verification report, made and laid out the same way wherever it is made.
//!
//! `armgen report` (the CLI: the bundled arms' compiled code, or a generated crate built and run
//! as a subprocess) and the `verify` feature of a generated crate's `simulate` example (its own
//! compiled code, in process) both call [`report`] and then [`output_files`], so for the same
//! description, controller, gains and samples they write the same bytes. Only the
//! [`SampleSource`] differs.

use crate::render::{
    index_file, report_files, slug, ClaimCheck, Provenance, Report, ReportSummary, Simulation,
};
use armgen_gen::controllers::{self, GainError, GainInput, Gains};
use armgen_gen::write::OutFile;
use armgen_theory::scenario::Scenario;
use armgen_theory::{self as theory, common, Checks, Context, Theory};
use std::path::Path;
use std::time::Instant;

/// Where a report's closed-loop samples come from.
pub trait SampleSource {
    /// The samples of `th`'s controller with `gains` in the scenario `sc`, or why there are
    /// none (the reason is written into the report).
    fn simulate(&self, th: &dyn Theory, gains: &Gains, sc: &Scenario)
        -> Result<Simulation, String>;

    /// Evidence beside the simulation, added to the checks after it (the bundled arms add the
    /// flexible-joint μ sweep of `campion-bastin`). Nothing by default.
    fn extend(&self, th: &dyn Theory, gains: &Gains, sc: &Scenario, checks: &mut Checks) {
        let _ = (th, gains, sc, checks);
    }
}

impl<F> SampleSource for F
where
    F: Fn(&dyn Theory, &Gains, &Scenario) -> Result<Simulation, String>,
{
    fn simulate(
        &self,
        th: &dyn Theory,
        gains: &Gains,
        sc: &Scenario,
    ) -> Result<Simulation, String> {
        self(th, gains, sc)
    }
}

/// Why a report could not be made.
#[derive(Debug)]
pub enum ReportError {
    /// No such controller.
    UnknownController(String),
    /// The gains do not fit the controller (shape, sign, names); every problem is listed.
    Gains(Vec<GainError>),
}

/// Checks the theorem of controller `slug` on `ctx`'s arm with `gains` (the theory's example
/// gains when `None`), simulates its closed loop with `samples`, and assembles the report.
/// `source` is the description path as the report cites it (and as its regeneration command
/// passes it to `armgen report`).
pub fn report(
    ctx: &Context<'_>,
    source: &str,
    slug: &str,
    gains: Option<&GainInput>,
    samples: &dyn SampleSource,
) -> Result<Report, ReportError> {
    let arm = ctx.arm;
    let th = theory::theory(slug).ok_or_else(|| ReportError::UnknownController(slug.into()))?;
    let defaults = th.default_gains_for(ctx);
    let gains = Gains::resolve(
        th.spec(),
        arm.dof(),
        arm.params.len(),
        gains.unwrap_or(&defaults),
    )
    .map_err(ReportError::Gains)?;
    let t0 = Instant::now();
    let mut checks = theory::run_check(th, ctx, &gains);
    let t_check = t0.elapsed().as_secs_f64();
    let scenario = theory::scenario_for(th, arm, &gains);
    let t1 = Instant::now();
    let simulation = match samples.simulate(th, &gains, &scenario) {
        Ok(sim) => Some(sim),
        Err(why) => {
            checks
                .certificates
                .push_str(&format!("\n\n_No simulation: {why}._"));
            None
        }
    };
    samples.extend(th, &gains, &scenario, &mut checks);
    let implementation = theory::implementation(th, ctx, &gains, scenario.dt, &checks);
    let t_sim = t1.elapsed().as_secs_f64();
    let spec = th.spec();
    let mut report = Report {
        arm: arm.name.clone(),
        arm_source: source.to_string(),
        controller: spec.slug.into(),
        gains: common::gain_values(&gains),
        theorem: th.theorem(),
        assumptions: th.assumptions(),
        conditions: checks.conditions,
        bounds: checks.bounds,
        lmis: checks.lmis,
        certificates: checks.certificates,
        control_period: Some(scenario.dt),
        sampling: Some(scenario.sampling),
        implementation: Some(implementation),
        uncertainty: Some(theory::uncertainty(th, arm, &gains, &scenario)),
        simulation,
        claims: Vec::new(),
        conclusions: th
            .conclusions(arm)
            .into_iter()
            .map(|c| c.id.to_string())
            .collect(),
        provenance: Provenance::new(&canonical_description(arm)),
        regenerate: format!(
            // The gains are names and JSON numbers: single quotes suffice; the path is quoted.
            "armgen report {} --controller {} --gains '{}' --period {}{} -o reports/out",
            armgen_gen::generate::shell_quote(source),
            spec.slug,
            gain_arg(&gains),
            scenario.dt,
            sampling_args(&scenario.sampling)
        ),
        timing: Some(
            [
                ("check_s".to_string(), t_check),
                ("simulate_s".to_string(), t_sim),
            ]
            .into_iter()
            .collect(),
        ),
    };
    // A claim is established for the simulated (sampled) loop only when the theorem and the
    // implemented loop are PASS, so it is checked once both verdicts are known.
    let basis = report.claims_basis();
    report.claims = checks
        .claims
        .into_iter()
        .map(|c| ClaimCheck::of(c, report.simulation.as_ref(), basis))
        .collect();
    Ok(report)
}

/// The text the description hash is taken of: the validated model (every number in shortest
/// round-trip form), without the path it was read from and without the reader's warnings (a
/// function of the same text, but located by that path), so the same description hashes the
/// same wherever it lies.
pub fn canonical_description(arm: &armgen_gen::model::Arm) -> String {
    let mut a = arm.clone();
    a.source = String::new();
    a.warnings.clear();
    // The period is recorded beside the hash (`--period` may override the declared one).
    a.control_period = None;
    // So is the implementation model (`--velocity`, `--delay`).
    a.sampling = Default::default();
    format!("{a:?}")
}

/// The command-line options that select the implementation model `s` (empty for the default).
pub fn sampling_args(s: &armgen_gen::model::Sampling) -> String {
    let mut out = String::new();
    if s.velocity != armgen_gen::model::Velocity::Measured {
        out.push_str(&format!(" --velocity {}", s.velocity_arg()));
    }
    if s.delay {
        out.push_str(" --delay 1");
    }
    out
}

/// `gains` as `armgen report --gains` takes them: `name=value,...` (values in JSON: a number, a
/// list or a list of rows), in name order.
pub fn gain_arg(gains: &Gains) -> String {
    let items: Vec<String> = gains
        .values
        .iter()
        .map(|(k, v)| format!("{k}={}", serde_json::to_string(v).unwrap_or_default()))
        .collect();
    items.join(",")
}

/// The files of `reports` (all of the arm `arm`) under the output directory `out`:
/// `<arm>/<controller>.md|json|svg` and `<arm>/index.md`. The index also lists the reports
/// already in `<out>/<arm>/` (read back from their JSON), so that reporting one controller does
/// not drop the others from it. Timings are not written (they would make the files differ from
/// run to run).
pub fn output_files(out: &Path, arm: &str, reports: &[Report]) -> Vec<OutFile> {
    let mut files = Vec::new();
    for r in reports {
        let untimed = Report {
            timing: None,
            ..r.clone()
        };
        files.extend(
            report_files(&untimed)
                .into_iter()
                .map(|(path, contents)| OutFile { path, contents }),
        );
    }
    let (path, contents) = index_file(arm, &index_entries(out, arm, reports));
    files.push(OutFile { path, contents });
    files
}

/// The index entries of `<out>/<arm>/`: `fresh` and the reports already there, in catalogue
/// order.
fn index_entries(out: &Path, arm: &str, fresh: &[Report]) -> Vec<ReportSummary> {
    let dir = out.join(slug(arm));
    let mut all: Vec<Report> = fresh.to_vec();
    for spec in controllers::CATALOGUE {
        if all.iter().any(|r| r.controller == spec.slug) {
            continue;
        }
        let path = dir.join(format!("{}.json", spec.slug));
        if let Some(r) = std::fs::read_to_string(&path)
            .ok()
            .and_then(|t| serde_json::from_str::<Report>(&t).ok())
        {
            all.push(r);
        }
    }
    let rank = |r: &Report| {
        controllers::CATALOGUE
            .iter()
            .position(|c| c.slug == r.controller)
            .unwrap_or(usize::MAX)
    };
    all.sort_by_key(rank);
    all.iter().map(ReportSummary::from).collect()
}

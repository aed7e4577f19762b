//! `armgen report` and the demo: verification reports written under an output directory
//! (`<out>/<arm>/<controller>.md|json|svg` and `<out>/<arm>/index.md`), and a summary table.

use crate::Failure;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{self, GainError, GainInput};
use armgen_gen::diag::Diagnostic;
use armgen_reports::render::{Report, ReportSummary};
use armgen_sim::suite::{self, Prepared, SuiteError};
use armgen_theory::Context;
use std::path::Path;

/// Where the gains come from.
pub enum GainsArg<'a> {
    /// The theory's defaults.
    Default,
    /// `k=v,...` or a path to a TOML gain file.
    Given(&'a str),
}

/// `--gains` as given, read once: a TOML gain file if such a file exists, else `k=v,...`. Every
/// later error about these gains (their shapes for a controller, say) points into the same text.
pub(crate) struct GivenGains {
    /// The file's path, or `--gains`.
    label: String,
    /// The file's contents, or the argument.
    text: String,
    /// The gains as written.
    pub(crate) input: GainInput,
}

impl GivenGains {
    /// Reads `--gains ARG`; a syntax error is a located failure.
    pub(crate) fn read(arg: &str) -> Result<GivenGains, Failure> {
        let path = Path::new(arg);
        let (label, text, parsed) = if path.is_file() {
            let text = std::fs::read_to_string(path)
                .map_err(|e| Failure::Other(format!("cannot read `{arg}`: {e}")))?;
            let parsed = controllers::gains::parse_toml(&text);
            (arg.to_string(), text, parsed)
        } else {
            (
                "--gains".to_string(),
                arg.to_string(),
                controllers::gains::parse_assignments(arg),
            )
        };
        match parsed {
            Ok(input) => Ok(GivenGains { label, text, input }),
            Err(errs) => Err(gain_failure(&label, &text, &errs)),
        }
    }

    /// Checks the gains against `spec` for an arm of `n` joints and `p` uncertain parameters.
    pub(crate) fn resolve(
        &self,
        spec: &controllers::ControllerSpec,
        n: usize,
        p: usize,
    ) -> Result<controllers::Gains, Failure> {
        controllers::Gains::resolve(spec, n, p, &self.input).map_err(|errs| self.failure(&errs))
    }

    /// The gain errors as a failure located in this text.
    pub(crate) fn failure(&self, errs: &[GainError]) -> Failure {
        gain_failure(&self.label, &self.text, errs)
    }
}

/// Gain errors as a failure: located in the given gains, or about the defaults (no text).
pub(crate) fn gains_failure(given: Option<&GivenGains>, errs: &[GainError]) -> Failure {
    match given {
        Some(g) => g.failure(errs),
        None => gain_failure("--gains", "", errs),
    }
}

/// The first gain error as a diagnostic (with the count of the others in the help).
fn gain_failure(label: &str, text: &str, errs: &[GainError]) -> Failure {
    let e = &errs[0];
    let mut d = match e.span {
        Some(span) => Diagnostic::at(label, text, span, e.message.clone()),
        None => Diagnostic::file(label, e.message.clone()),
    };
    let more = if errs.len() > 1 {
        let rest: Vec<&str> = errs[1..].iter().map(|e| e.message.as_str()).collect();
        format!("; also: {}", rest.join("; "))
    } else {
        String::new()
    };
    d = d.help(format!("{}{more}", e.help));
    Failure::Input(Box::new(d), Some(text.to_string()))
}

/// Runs the reports of `slugs` for `prep`, writes them (and the arm's index) under `out`, and
/// prints a summary table. Returns the reports.
pub fn run(
    prep: &Prepared,
    slugs: &[&str],
    gains: GainsArg<'_>,
    out: &Path,
) -> Result<Vec<Report>, Failure> {
    let given = match gains {
        GainsArg::Default => None,
        GainsArg::Given(arg) => Some(GivenGains::read(arg)?),
    };
    if prep.bundled.is_none() {
        // Refused (exit 2) before the long checks if the build folder is not the user's own.
        crate::generated_sim::check_build_folder()?;
    }
    let ctx = Context::new(&prep.arm, &prep.dynamics);
    // Unknown controllers and bad gains are refused before anything is printed.
    for slug in slugs {
        let th = armgen_theory::theory(slug).ok_or_else(|| {
            Failure::Input(
                Box::new(
                    Diagnostic::file("--controller", format!("unknown controller `{slug}`"))
                        .help(format!("one of: {}", controllers::slugs().join(", "))),
                ),
                None,
            )
        })?;
        if let Some(g) = &given {
            g.resolve(th.spec(), prep.arm.dof(), prep.arm.params.len())?;
        }
    }
    let mut reports = Vec::new();
    println!(
        "{:<18} {:<13} {:>10} {:<14} {:<24} {:<20} {:>9} {:>9}",
        "controller",
        "verdict",
        "conditions",
        "implementation",
        "simulation",
        "parameter set",
        "checks s",
        "sim s"
    );
    let pb = crate::progress::Progress::bar(slugs.len() as u64, "reports");
    for (k, slug) in slugs.iter().enumerate() {
        pb.set(k as u64);
        let how = if prep.bundled.is_some() {
            "simulation"
        } else {
            "building and running the generated crate"
        };
        pb.message(format!("{slug}: model bounds, LMIs, {how}"));
        let simulate =
            |th: &dyn armgen_theory::Theory,
             g: &controllers::Gains,
             sc: &armgen_theory::scenario::Scenario| match prep.bundled {
                Some(_) => suite::simulate_prepared(prep, th, g, sc),
                None => crate::generated_sim::simulate(prep, th, g, sc),
            };
        let mut r = suite::report_with(
            prep,
            &ctx,
            slug,
            given.as_ref().map(|g| &g.input),
            &simulate,
        )
        .map_err(|e| match e {
            SuiteError::UnknownController(s) => Failure::Input(
                Box::new(
                    Diagnostic::file("--controller", format!("unknown controller `{s}`"))
                        .help(format!("one of: {}", controllers::slugs().join(", "))),
                ),
                None,
            ),
            SuiteError::Gains(errs) => gains_failure(given.as_ref(), &errs),
        })?;
        let timing = r.timing.take().unwrap_or_default();
        let summary = ReportSummary::from(&r);
        pb.suspend(|| {
            println!(
                "{:<18} {:<13} {:>10} {:<14} {:<24} {:<20} {:>9.2} {:>9.2}",
                slug,
                r.verdict().as_str(),
                format!("{}/{}", summary.passed, summary.total),
                summary.implementation_verdict.as_str(),
                summary.simulation,
                summary.parameters,
                timing.get("check_s").copied().unwrap_or(0.0),
                timing.get("simulate_s").copied().unwrap_or(0.0),
            )
        });
        reports.push(r);
    }
    pb.finish();
    // The same files a generated crate's `verify` example writes for these reports. The index
    // lists the reports already there: read under the lock, so that two runs for different
    // controllers cannot drop each other's entry.
    let lock = crate::lock_out(out)?;
    let files = armgen_reports::report::output_files(out, &prep.arm.name, &reports);
    lock.write_all(&files)
        .map_err(|e| crate::write_failure(out, &e))?;
    println!(
        "reports written to {}/{}/ (index.md)",
        out.display(),
        armgen_reports::render::slug(&prep.arm.name)
    );
    Ok(reports)
}

/// Whether every report is PASS.
pub fn all_pass(reports: &[Report]) -> bool {
    reports.iter().all(|r| r.verdict() == Verdict::Pass)
}

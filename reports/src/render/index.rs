//! The per-arm index page (`<arm>/index.md`): per report the theorem's verdict (its conditions
//! alone), the implemented loop's verdict, the simulation's outcome, the parameter set the
//! verdict covers and the overall verdict side by side.

use super::{fmt_num, markdown::render_template, Coverage, Report, Uncertainty};
use armgen_certify::verdict::Verdict;
use serde::Serialize;
use std::path::PathBuf;

const INDEX_TEMPLATE: &str = include_str!("../../templates/index.md.tera");

/// What the index shows about one report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSummary {
    /// Controller name.
    pub controller: String,
    /// Theorem name.
    pub theorem: String,
    /// Overall verdict (computed).
    pub verdict: Verdict,
    /// The verdict of the theorem's conditions alone.
    pub theorem_verdict: Verdict,
    /// The verdict of the implemented loop at the control period.
    pub implementation_verdict: Verdict,
    /// The simulation's outcome in a few words (`ran to t = 10 s`, `stopped at t = … s`).
    pub simulation: String,
    /// The verified parameter set in a few words (`declared box`, `θ̂ only`, `≥ 10 % of
    /// declared`).
    pub parameters: String,
    /// Number of counted checks (conditions and LMIs; not inputs, not figures) that PASS.
    pub passed: usize,
    /// Number of counted checks.
    pub total: usize,
    /// Link to the Markdown report, relative to the index (`<controller>.md`).
    pub link: String,
}

impl From<&Report> for ReportSummary {
    fn from(r: &Report) -> Self {
        let verdicts = r.counted_verdicts().into_iter();
        ReportSummary {
            controller: r.controller.clone(),
            theorem: r.theorem.name.clone(),
            verdict: r.verdict(),
            theorem_verdict: r.theorem_verdict(),
            implementation_verdict: r.implementation_verdict(),
            simulation: r.simulation_outcome(),
            parameters: match r.uncertainty.as_ref().map(Uncertainty::coverage) {
                None => "not recorded".into(),
                Some(_) if r.uncertainty.as_ref().is_some_and(|u| u.names.is_empty()) => {
                    "none uncertain".into()
                }
                Some(Coverage::Declared) => "declared box".into(),
                Some(Coverage::Point) => "θ̂ only".into(),
                Some(Coverage::Smaller(share)) => {
                    format!("≥ {} % of declared", fmt_num(100.0 * share))
                }
            },
            passed: verdicts.clone().filter(|v| v.is_pass()).count(),
            total: verdicts.count(),
            link: format!("{}.md", r.file_stem()),
        }
    }
}

#[derive(Serialize)]
struct Row {
    controller: String,
    theorem: String,
    passed: usize,
    total: usize,
    verdict: &'static str,
    theorem_verdict: &'static str,
    implementation_verdict: &'static str,
    simulation: String,
    parameters: String,
    link: String,
}

#[derive(Serialize)]
struct View<'a> {
    arm: &'a str,
    rows: Vec<Row>,
}

/// Renders the index page of one arm (rows in the given order).
pub fn render_index(arm: &str, reports: &[ReportSummary]) -> String {
    let rows = reports
        .iter()
        .map(|r| Row {
            controller: r.controller.replace('|', "\\|"),
            theorem: super::markdown::cell(&r.theorem),
            passed: r.passed,
            total: r.total,
            verdict: r.verdict.as_str(),
            theorem_verdict: r.theorem_verdict.as_str(),
            implementation_verdict: r.implementation_verdict.as_str(),
            simulation: super::markdown::cell(&r.simulation),
            parameters: super::markdown::cell(&r.parameters),
            link: r.link.clone(),
        })
        .collect();
    render_template("index.md", INDEX_TEMPLATE, &View { arm, rows })
}

/// The index file of one arm: `(<arm>/index.md, contents)`.
pub fn index_file(arm: &str, reports: &[ReportSummary]) -> (PathBuf, String) {
    (
        PathBuf::from(super::slug(arm)).join("index.md"),
        render_index(arm, reports),
    )
}

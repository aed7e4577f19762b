//! JSON rendering: every number exactly (shortest round-trip `f64`), in a fixed
//! key order. `verdict` is the computed overall verdict; `timing`, if present,
//! is the only non-deterministic content and is kept under its own key.

use super::{
    svg, BoundEntry, ClaimCheck, Condition, GainValue, Implementation, LmiEntry, Provenance,
    Report, SimSummary, Simulation, Theorem, Uncertainty,
};
use armgen_certify::verdict::Verdict;
use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Serialize)]
struct JsonView<'a> {
    arm: &'a str,
    arm_source: &'a str,
    controller: &'a str,
    gains: &'a BTreeMap<String, GainValue>,
    verdict: Verdict,
    /// What the verdict means, in words (see [`crate::verdict::Verdict::meaning`]).
    verdict_meaning: String,
    /// Conclusion ids not backed by a PASS check (why a report is INCONCLUSIVE).
    missing_conclusions: Vec<String>,
    conclusions: &'a [String],
    provenance: &'a Provenance,
    theorem: &'a Theorem,
    assumptions: &'a [String],
    conditions: &'a [Condition],
    bounds: &'a BTreeMap<String, BoundEntry>,
    lmis: &'a [LmiEntry],
    certificates: &'a str,
    control_period: Option<f64>,
    sampling: Option<&'a armgen_gen::model::Sampling>,
    implementation: Option<&'a Implementation>,
    uncertainty: Option<&'a Uncertainty>,
    simulation: Option<&'a Simulation>,
    simulation_summary: Option<SimSummary>,
    claims: &'a [ClaimCheck],
    plots: Vec<String>,
    regenerate: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    timing: Option<&'a BTreeMap<String, f64>>,
}

/// Renders the JSON report (pretty-printed, trailing newline).
///
/// The output deserialises back into a [`Report`] (extra keys such as
/// `verdict` and `simulation_summary` are ignored on input). Renders
/// [`Report::normalized`], so condition verdicts are the effective ones.
pub fn render_json(report: &Report) -> String {
    let report = &report.normalized();
    let v = JsonView {
        arm: &report.arm,
        arm_source: &report.arm_source,
        controller: &report.controller,
        gains: &report.gains,
        verdict: report.verdict(),
        verdict_meaning: report.verdict_meaning(),
        missing_conclusions: report.missing_conclusions(),
        conclusions: &report.conclusions,
        provenance: &report.provenance,
        theorem: &report.theorem,
        assumptions: &report.assumptions,
        conditions: &report.conditions,
        bounds: &report.bounds,
        lmis: &report.lmis,
        certificates: &report.certificates,
        control_period: report.control_period,
        sampling: report.sampling.as_ref(),
        implementation: report.implementation.as_ref(),
        uncertainty: report.uncertainty.as_ref(),
        simulation: report.simulation.as_ref(),
        simulation_summary: report.simulation.as_ref().map(Simulation::summary),
        claims: &report.claims,
        plots: svg::plot_specs(report)
            .into_iter()
            .map(|p| p.file)
            .collect(),
        regenerate: &report.regenerate,
        timing: report.timing.as_ref(),
    };
    let mut s = serde_json::to_string_pretty(&v).expect("report serialises");
    s.push('\n');
    s
}

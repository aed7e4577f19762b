//! Markdown rendering through the tera template `templates/report.md.tera`.
//!
//! All numbers are formatted in Rust (6 significant digits; certified
//! intervals outwards) into a view model, so the template only lays them out.

use super::{
    fmt_gain, fmt_interval, fmt_interval_outward, fmt_num, fmt_side, svg, Condition, LmiEntry,
    Matrix, Report, Role,
};
use armgen_certify::verdict::Verdict;
use serde::Serialize;

const REPORT_TEMPLATE: &str = include_str!("../../templates/report.md.tera");

/// Escapes text for a Markdown table cell (pipes, line breaks).
pub fn cell(s: &str) -> String {
    s.replace('|', "\\|")
        .replace("\r\n", "<br>")
        .replace('\n', "<br>")
}

fn opt_num(x: Option<f64>) -> String {
    x.map_or_else(|| "—".to_string(), fmt_num)
}

/// Formats a matrix as aligned rows of numbers (6 significant digits).
pub fn fmt_matrix(m: &Matrix) -> String {
    let cells: Vec<Vec<String>> = m
        .iter()
        .map(|r| r.iter().map(|&x| fmt_num(x)).collect())
        .collect();
    let ncol = cells.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..ncol)
        .map(|j| {
            cells
                .iter()
                .filter_map(|r| r.get(j))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let lines: Vec<String> = cells
        .iter()
        .map(|r| {
            let parts: Vec<String> = r
                .iter()
                .enumerate()
                .map(|(j, s)| format!("{:>w$}", s, w = widths[j]))
                .collect();
            format!("[ {} ]", parts.join("  "))
        })
        .collect();
    if lines.is_empty() {
        "[ ]".to_string()
    } else {
        lines.join("\n")
    }
}

#[derive(Serialize)]
struct ParamRow {
    name: String,
    declared: String,
    verified: String,
    share: String,
}

#[derive(Serialize)]
struct NameValue {
    name: String,
    value: String,
}

#[derive(Serialize)]
struct TheoremView<'a> {
    name: &'a str,
    statement: &'a str,
    source: &'a str,
    derivation_link: &'a str,
}

#[derive(Serialize)]
struct CondRow {
    name: String,
    source: String,
    lhs: String,
    rel: &'static str,
    rhs: String,
    margin: String,
    verdict: &'static str,
    note: Option<String>,
}

#[derive(Serialize)]
struct BoundRow {
    name: String,
    description: String,
    certified: String,
    sampled: String,
    method: String,
}

#[derive(Serialize)]
struct MatrixView {
    label: &'static str,
    text: String,
}

#[derive(Serialize)]
struct LmiRow {
    name: String,
    kind: &'static str,
    value: String,
    min_eig: String,
    tolerance: String,
    verdict: &'static str,
    note: Option<String>,
    note_cell: String,
    matrices: Vec<MatrixView>,
}

#[derive(Serialize)]
struct JointRow {
    joint: usize,
    max_abs_e: String,
    final_abs_e: String,
    max_abs_tau: String,
}

#[derive(Serialize)]
struct PlotLink {
    title: String,
    file: String,
}

#[derive(Serialize)]
struct SimView {
    description: String,
    samples: usize,
    t_start: String,
    t_end: String,
    joints: Vec<JointRow>,
    plots: Vec<PlotLink>,
}

/// One claim of the theorem beside the simulation, as rendered.
#[derive(Serialize)]
struct ClaimRow {
    name: String,
    bound: String,
    observed: String,
    verdict: String,
}

/// One implementation row, as rendered.
#[derive(Serialize)]
struct ImplRow {
    name: String,
    value: String,
    verdict: &'static str,
    note: String,
}

#[derive(Serialize)]
struct View<'a> {
    arm: &'a str,
    arm_source: String,
    controller: &'a str,
    verdict: &'static str,
    verdict_meaning: String,
    theorem_verdict: &'static str,
    simulation_outcome: String,
    control_period: String,
    parameter_set: String,
    parameters: Vec<ParamRow>,
    implementation_verdict: &'static str,
    implementation_summary: String,
    implementation_model: String,
    implementation_rows: Vec<ImplRow>,
    verdict_counts: String,
    non_pass: Vec<String>,
    inputs: Vec<CondRow>,
    figures: Vec<LmiRow>,
    armgen_version: &'a str,
    description_hash: &'a str,
    schema_version: u32,
    gains: Vec<NameValue>,
    theorem: TheoremView<'a>,
    assumptions: &'a [String],
    conditions: Vec<CondRow>,
    bounds: Vec<BoundRow>,
    lmis: Vec<LmiRow>,
    certificates: &'a str,
    simulation: Option<SimView>,
    claims: Vec<ClaimRow>,
    regenerate: &'a str,
}

fn counts(report: &Report) -> String {
    let all = report.counted_verdicts();
    let n = |v: Verdict| all.iter().filter(|&&x| x == v).count();
    let inputs = report
        .conditions
        .iter()
        .filter(|c| c.role == Role::Input)
        .count();
    let mut s = format!(
        "{} checks: {} PASS, {} FAIL, {} INCONCLUSIVE",
        all.len(),
        n(Verdict::Pass),
        n(Verdict::Fail),
        n(Verdict::Inconclusive)
    );
    if inputs > 0 {
        s.push_str(&format!("; {inputs} inputs validated, not counted"));
    }
    s
}

fn non_pass_condition(c: &Condition) -> Option<String> {
    if c.verdict.is_pass() {
        return None;
    }
    let mut s = format!(
        "{} — {} **{}** ({}): {} {} {} required, margin {}",
        c.verdict,
        match c.role {
            Role::Input => "input",
            Role::Evidence => "evidence",
            _ => "condition",
        },
        c.name,
        c.source,
        fmt_side(c.lhs),
        c.relation.symbol(),
        fmt_side(c.rhs),
        fmt_side(c.margin)
    );
    if let Some(n) = &c.note {
        s.push_str(&format!(". {n}"));
    }
    Some(s)
}

fn non_pass_lmi(l: &LmiEntry) -> Option<String> {
    if l.verdict.is_pass() || l.role == Role::Figure {
        return None;
    }
    let mut s = format!(
        "{} — LMI check **{}** (`{}`)",
        l.verdict,
        l.name,
        l.kind.as_str()
    );
    if let Some(n) = &l.note {
        s.push_str(&format!(": {n}"));
    }
    Some(s)
}

fn view(report: &Report) -> View<'_> {
    let verdict = report.verdict();
    let mut non_pass: Vec<String> = report
        .conditions
        .iter()
        .filter_map(non_pass_condition)
        .chain(report.lmis.iter().filter_map(non_pass_lmi))
        .collect();
    for id in report.missing_conclusions() {
        let present = report
            .conditions
            .iter()
            .any(|c| c.id.as_deref() == Some(id.as_str()))
            || report
                .lmis
                .iter()
                .any(|l| l.id.as_deref() == Some(id.as_str()));
        non_pass.push(format!(
            "INCONCLUSIVE — conclusion condition `{id}` {}: the theorem's conclusion is not reached.",
            if present {
                "does not PASS"
            } else {
                "was not evaluated"
            }
        ));
    }
    if report.counted_verdicts().is_empty() {
        non_pass.push("INCONCLUSIVE — nothing was checked.".to_string());
    }
    let gains = report
        .gains
        .iter()
        .map(|(k, v)| NameValue {
            name: k.clone(),
            value: cell(&fmt_gain(v)),
        })
        .collect();
    let cond_row = |c: &Condition| CondRow {
        name: cell(&c.name),
        source: cell(&c.source),
        lhs: fmt_side(c.lhs),
        rel: c.relation.symbol(),
        rhs: fmt_side(c.rhs),
        margin: fmt_side(c.margin),
        verdict: c.verdict.as_str(),
        note: c.note.clone(),
    };
    let conditions = report
        .conditions
        .iter()
        .filter(|c| c.role != Role::Input)
        .map(cond_row)
        .collect();
    let inputs = report
        .conditions
        .iter()
        .filter(|c| c.role == Role::Input)
        .map(cond_row)
        .collect();
    let bounds = report
        .bounds
        .iter()
        .map(|(k, b)| BoundRow {
            name: k.clone(),
            description: cell(b.description.as_deref().unwrap_or("")),
            certified: b
                .certified
                .map_or_else(|| "— (not certified)".to_string(), fmt_interval_outward),
            sampled: b.sampled.map_or_else(|| "—".to_string(), fmt_interval),
            method: cell(&b.method),
        })
        .collect();
    let lmi_row = |l: &LmiEntry| {
        let matrices = [
            ("A", &l.a),
            ("B", &l.b),
            ("C", &l.c),
            ("D", &l.d),
            ("P", &l.p),
        ]
        .into_iter()
        .filter_map(|(label, m)| {
            m.as_ref().map(|m| MatrixView {
                label,
                text: fmt_matrix(m),
            })
        })
        .collect();
        LmiRow {
            name: cell(&l.name),
            kind: l.kind.as_str(),
            value: opt_num(l.value),
            min_eig: opt_num(l.min_eig),
            tolerance: opt_num(l.tolerance),
            verdict: l.verdict.as_str(),
            note: l.note.clone(),
            note_cell: cell(l.note.as_deref().unwrap_or("")),
            matrices,
        }
    };
    let lmis = report
        .lmis
        .iter()
        .filter(|l| l.role != Role::Figure)
        .map(lmi_row)
        .collect();
    let figures = report
        .lmis
        .iter()
        .filter(|l| l.role == Role::Figure)
        .map(lmi_row)
        .collect();
    let simulation = report.simulation.as_ref().map(|s| {
        let sum = s.summary();
        SimView {
            description: s.description.clone(),
            samples: sum.samples,
            t_start: fmt_num(sum.t_start),
            t_end: fmt_num(sum.t_end),
            joints: sum
                .joints
                .iter()
                .map(|j| JointRow {
                    joint: j.joint,
                    max_abs_e: fmt_num(j.max_abs_e),
                    final_abs_e: fmt_num(j.final_abs_e),
                    max_abs_tau: fmt_num(j.max_abs_tau),
                })
                .collect(),
            plots: svg::plot_specs(report)
                .into_iter()
                .map(|p| PlotLink {
                    title: p.title,
                    file: p.file,
                })
                .collect(),
        }
    });
    let claims = report
        .claims
        .iter()
        .map(|c| ClaimRow {
            name: cell(&c.claim.name),
            bound: format!(
                "{} {} {}",
                c.claim.signal.symbol(),
                if c.claim.for_all_t { "≤" } else { "→ ≤" },
                fmt_num(c.claim.value)
            ),
            observed: c.observed.map_or_else(
                || "not observed".into(),
                |[x, t]| {
                    let which = if c.claim.for_all_t { "largest" } else { "last" };
                    format!("{which} {} (t = {} s)", fmt_num(x), fmt_num(t))
                },
            ),
            verdict: match (c.verdict, c.claim.for_all_t) {
                (Some(v), _) => format!("**{}**", v.as_str()),
                (None, false) => "shown (as t → ∞)".into(),
                (None, true) => "—".into(),
            },
        })
        .collect();
    View {
        arm: &report.arm,
        claims,
        // Quoted: a path with a backtick, `|` or a line break cannot end the code span or cell.
        arm_source: armgen_gen::generate::shell_quote(&report.arm_source),
        controller: &report.controller,
        verdict: verdict.as_str(),
        verdict_meaning: report.verdict_meaning(),
        theorem_verdict: report.theorem_verdict().as_str(),
        simulation_outcome: cell(&report.simulation_outcome()),
        control_period: match report.control_period {
            Some(t) => format!(
                "T = {} s: the controller runs every T and its command is held (zero-order hold){}",
                fmt_num(t),
                report
                    .sampling
                    .map_or(String::new(), |s| format!("; {}", s.describe()))
            ),
            None => "not recorded".into(),
        },
        parameter_set: report.uncertainty.as_ref().map_or_else(
            || "not recorded (written before schema 5)".into(),
            |u| u.summary(),
        ),
        parameters: report
            .uncertainty
            .as_ref()
            .map(|u| {
                let range = |r: &[f64; 2]| {
                    if r[0] == r[1] {
                        fmt_num(r[0])
                    } else {
                        format!("[{}, {}]", fmt_num(r[0]), fmt_num(r[1]))
                    }
                };
                u.names
                    .iter()
                    .zip(&u.declared)
                    .zip(&u.verified)
                    .map(|((name, d), v)| ParamRow {
                        name: cell(name),
                        declared: range(d),
                        verified: range(v),
                        share: if d[1] > d[0] {
                            format!("{} %", fmt_num(100.0 * (v[1] - v[0]) / (d[1] - d[0])))
                        } else {
                            "—".into()
                        },
                    })
                    .collect()
            })
            .unwrap_or_default(),
        implementation_verdict: report.implementation_verdict().as_str(),
        implementation_summary: report.implementation.as_ref().map_or_else(
            || "the report has no check of the implemented loop (written before schema 4)".into(),
            |i| i.summary.clone(),
        ),
        implementation_model: report
            .implementation
            .as_ref()
            .map(|i| i.model.clone())
            .unwrap_or_default(),
        implementation_rows: report
            .implementation
            .as_ref()
            .map(|i| {
                i.rows
                    .iter()
                    .map(|r| ImplRow {
                        name: cell(&r.name),
                        value: cell(&r.value),
                        verdict: r.verdict.as_str(),
                        note: r.note.clone(),
                    })
                    .collect()
            })
            .unwrap_or_default(),
        verdict_counts: counts(report),
        non_pass,
        inputs,
        figures,
        armgen_version: &report.provenance.armgen_version,
        description_hash: &report.provenance.description_hash,
        schema_version: report.provenance.schema_version,
        gains,
        theorem: TheoremView {
            name: &report.theorem.name,
            statement: &report.theorem.statement,
            source: &report.theorem.source,
            derivation_link: &report.theorem.derivation_link,
        },
        assumptions: &report.assumptions,
        conditions,
        bounds,
        lmis,
        certificates: &report.certificates,
        simulation,
        regenerate: &report.regenerate,
    }
}

/// Renders a tera template (autoescape off: the output is Markdown).
pub(crate) fn render_template(name: &str, template: &str, ctx: &impl Serialize) -> String {
    let mut tera = tera::Tera::default();
    tera.autoescape_on(vec![]);
    tera.add_raw_template(name, template)
        .unwrap_or_else(|e| panic!("template {name} does not parse: {e:?}"));
    let ctx = tera::Context::from_serialize(ctx).expect("view model serialises");
    tera.render(name, &ctx)
        .unwrap_or_else(|e| panic!("template {name} does not render: {e:?}"))
}

/// Renders the Markdown report.
///
/// Renders [`Report::normalized`]: a stored PASS contradicted by its numbers
/// is shown as INCONCLUSIVE with a note.
pub fn render_markdown(report: &Report) -> String {
    let report = report.normalized();
    render_template("report.md", REPORT_TEMPLATE, &view(&report))
}

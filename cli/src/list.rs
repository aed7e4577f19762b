//! `armgen list [CONTROLLER]`: the catalogue with gains and theorems.

use crate::Failure;
use armgen_gen::controllers::{self, ControllerSpec, GainSpec, GainValue, Needs, Shape, Sign};
use armgen_theory as theory;

fn shape(s: Shape) -> &'static str {
    match s {
        Shape::Scalar => "scalar",
        Shape::Diagonal => "diagonal n×n",
        Shape::Matrix => "matrix n×n",
        Shape::ParamDiagonal => "diagonal p×p",
    }
}

fn sign(s: Sign) -> &'static str {
    match s {
        Sign::Positive => "> 0",
        Sign::NonNegative => "≥ 0",
        Sign::Any => "any",
    }
}

fn needs(n: Needs) -> &'static str {
    match n {
        Needs::Rigid => "a rigid arm",
        Needs::Motors => "a motor on every joint (RLED)",
        Needs::Elasticity => "an elastic joint everywhere (RLFJ)",
    }
}

fn gain_line(g: &GainSpec) -> String {
    format!(
        "    {:<8} {:<6} {:<14} {:<5} {:<28} {}",
        g.name,
        g.symbol,
        shape(g.shape),
        sign(g.sign),
        g.unit,
        g.doc
    )
}

fn value(v: &GainValue) -> String {
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
        format!("[{}]", items.join(","))
    };
    match v {
        GainValue::Scalar(x) => format!("{x}"),
        GainValue::Vector(v) => list(v),
        GainValue::Matrix(m) => {
            let rows: Vec<String> = m.iter().map(|r| list(r)).collect();
            format!("[{}]", rows.join(","))
        }
    }
}

fn summary(spec: &ControllerSpec) -> String {
    let th = theory::theory(spec.slug).map(|t| t.theorem());
    let mut s = format!("{} — {} ({})\n", spec.slug, spec.title, spec.family);
    if let Some(t) = th {
        s.push_str(&format!("  theorem: {}\n", t.name));
    }
    let gains: Vec<String> = spec
        .gains
        .iter()
        .map(|g| {
            format!(
                "{} ({}, {}, {}, {})",
                g.name,
                g.symbol,
                shape(g.shape),
                sign(g.sign),
                g.unit
            )
        })
        .collect();
    s.push_str(&format!("  gains: {}\n", gains.join("; ")));
    s
}

fn detail(spec: &ControllerSpec) -> String {
    let mut s = format!("{} — {}\n", spec.slug, spec.title);
    s.push_str(&format!("  family:    {}\n", spec.family));
    s.push_str(&format!("  law from:  {}\n", spec.source));
    s.push_str(&format!("  needs:     {}\n", needs(spec.needs)));
    s.push_str(&format!(
        "  adaptive:  {}\n",
        if spec.adaptive {
            "yes (estimates θ̂)"
        } else {
            "no"
        }
    ));
    s.push_str(&format!(
        "  type:      controllers::{}::{}\n",
        spec.module(),
        spec.type_name
    ));
    s.push_str(&format!(
        "  docs:      docs/controllers/{}\n",
        spec.doc_page
    ));
    s.push_str("\n  gains (n joints, p uncertain parameters):\n");
    s.push_str(&format!(
        "    {:<8} {:<6} {:<14} {:<5} {:<28} {}\n",
        "name", "symbol", "shape", "sign", "unit", "meaning"
    ));
    for g in spec.gains {
        s.push_str(&gain_line(g));
        s.push('\n');
    }
    if let Some(th) = theory::theory(spec.slug) {
        let t = th.theorem();
        s.push_str(&format!("\n  theorem: {}\n", t.name));
        s.push_str(&format!("  source:  {}\n", t.source));
        s.push_str(&format!("\n  {}\n", t.statement));
        let assumptions = th.assumptions();
        if !assumptions.is_empty() {
            s.push_str("\n  assumptions:\n");
            for a in assumptions {
                s.push_str(&format!("  - {a}\n"));
            }
        }
        if let Some(b) = armgen_sim::suite::BundledArm::find("two_link") {
            let g = th.default_gains(&b.arm());
            let items: Vec<String> = g
                .iter()
                .map(|(k, (v, _))| format!("{k}={}", value(v)))
                .collect();
            s.push_str(&format!(
                "\n  example gains (the book's two-link arm): --gains '{}'\n",
                items.join(",")
            ));
        }
    }
    s
}

/// Prints the catalogue, or one controller.
pub fn run(controller: Option<&str>) -> Result<(), Failure> {
    match controller {
        None => {
            println!(
                "{} catalogue controllers (details: `armgen list NAME`; theorems: docs/controllers/)\n",
                controllers::CATALOGUE.len()
            );
            let all: Vec<String> = controllers::CATALOGUE.iter().map(summary).collect();
            print!("{}", all.join("\n"));
            Ok(())
        }
        Some(slug) => {
            let spec = controllers::CATALOGUE
                .iter()
                .find(|c| c.slug == slug)
                .ok_or_else(|| {
                    Failure::arg(
                        "CONTROLLER",
                        format!("unknown controller `{slug}`"),
                        format!("one of: {}", controllers::slugs().join(", ")),
                    )
                })?;
            print!("{}", detail(spec));
            Ok(())
        }
    }
}

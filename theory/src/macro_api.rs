//! The library side of `armgen::controller!`: parse the invocation, check the gains' names,
//! shapes and signs against the catalogue, run the controller's theory (the same checks, certified
//! bounds and LMIs as the reports) and expand to a plain constructor, or to `compile_error!`s at
//! the tokens that decide the failure.
//!
//! ```text
//! armgen::controller!(crate::two_link @ "arm.toml", computed_torque { kp: 100.0, kv: 20.0 }, period = 0.0005)
//! armgen::controller!(crate::two_link @ "arm.toml", slotine_li { kv: 20.0, lambda: [5.0, 5.0], gamma: 10.0 }, continuous_only)
//! armgen::controller!(crate::two_link @ "arm.toml", dcal { .. }, unverified)
//! ```
//!
//! `crate::two_link` is the arm's module (from `armgen::arm!` or `armgen generate`), the string
//! its description (relative to the crate's `Cargo.toml`), then the controller's module name and
//! its gains: numbers, `[..]` lists (diagonals, per-parameter lists) or `[[..], ..]` matrices.
//! The expansion is `ARM::controllers::MODULE::TYPE::new(Gains { .. }, θ_nominal)` with the gains
//! as literals: no run-time cost.
//!
//! A verified instance needs what a report's PASS needs of the theorem and of the implementation:
//! every condition of the theorem holds, and the sampled loop at the control period (the arm's
//! `control_period`, 1 ms when it declares none, or `period = SECONDS`) is certified. The
//! simulation is the report's and is not run here. Options after the gains, visible in the
//! expansion: `continuous_only` checks the theorem and skips the sampled loop (for the
//! controllers whose sampled loop armgen does not model, or a loop verified elsewhere);
//! `unverified` keeps the shape and sign checks and skips every stability check.

use crate::checks::{Condition, Implementation, LmiEntry};
use crate::Context;
use armgen_certify::verdict::Verdict;
use armgen_gen::controllers::{
    self, ControllerSpec, GainError, GainInput, GainValue, Gains, Shape,
};
use armgen_gen::model::{Sampling, Velocity, MAX_CONTROL_PERIOD, MIN_CONTROL_PERIOD};
use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;
use syn::parse::{Parse, ParseStream};
use syn::{braced, bracketed, Ident, LitStr, Token};

/// A gain as written in the macro, with the spans of its name and value.
pub struct GainArg {
    /// The gain's name.
    pub name: Ident,
    /// Its value.
    pub value: GainValue,
    /// Span of the value's first token.
    pub span: Span,
}

/// The parsed invocation.
pub struct ControllerInput {
    /// The arm's module path.
    pub arm: syn::Path,
    /// The description's path literal.
    pub description: LitStr,
    /// The controller's module name (`slotine_li`).
    pub controller: Ident,
    /// The gains in the order written.
    pub gains: Vec<GainArg>,
    /// `unverified` was given.
    pub unverified: Option<Ident>,
    /// `continuous_only` was given.
    pub continuous_only: Option<Ident>,
    /// `period = SECONDS`: the control period and the span of its value.
    pub period: Option<(f64, Span)>,
    /// `velocity = "measured" | "difference"`: where the controller's q̇ comes from, and the span.
    pub velocity: Option<(Velocity, Span)>,
    /// `delay = 0 | 1`: a one-period computation delay, and the span.
    pub delay: Option<(bool, Span)>,
}

fn number(input: ParseStream) -> syn::Result<(f64, Span)> {
    let neg = input.peek(Token![-]);
    let span = input.span();
    if neg {
        input.parse::<Token![-]>()?;
    }
    let look = input.lookahead1();
    let v = if look.peek(syn::LitFloat) {
        input.parse::<syn::LitFloat>()?.base10_parse::<f64>()?
    } else if look.peek(syn::LitInt) {
        input.parse::<syn::LitInt>()?.base10_parse::<f64>()?
    } else {
        return Err(syn::Error::new(
            input.span(),
            "expected a number, a list `[a, b, ..]` or a matrix `[[..], [..]]`",
        ));
    };
    Ok((if neg { -v } else { v }, span))
}

fn list<T>(
    input: ParseStream,
    item: impl Fn(ParseStream) -> syn::Result<T>,
) -> syn::Result<Vec<T>> {
    let content;
    bracketed!(content in input);
    let mut out = Vec::new();
    while !content.is_empty() {
        out.push(item(&content)?);
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(out)
}

fn value(input: ParseStream) -> syn::Result<(GainValue, Span)> {
    let span = input.span();
    if input.peek(syn::token::Bracket) {
        let fork = input.fork();
        let inner;
        bracketed!(inner in fork);
        if inner.peek(syn::token::Bracket) {
            let rows = list(input, |i| list(i, |j| number(j).map(|n| n.0)))?;
            return Ok((GainValue::Matrix(rows), span));
        }
        let v = list(input, |i| number(i).map(|n| n.0))?;
        return Ok((GainValue::Vector(v), span));
    }
    let (v, span) = number(input)?;
    Ok((GainValue::Scalar(v), span))
}

impl Parse for ControllerInput {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let arm: syn::Path = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the arm's module path, e.g. `crate::two_link @ \"arm.toml\", ..`",
            )
        })?;
        input.parse::<Token![@]>().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected `@ \"path/to/arm.toml\"` after the arm's module path",
            )
        })?;
        let description: LitStr = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the description's path as a string literal",
            )
        })?;
        input.parse::<Token![,]>()?;
        let controller: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the controller's name, e.g. `slotine_li { .. }`",
            )
        })?;
        let content;
        braced!(content in input);
        let mut gains = Vec::new();
        while !content.is_empty() {
            let name: Ident = content.parse()?;
            content.parse::<Token![:]>()?;
            let (value, span) = value(&content)?;
            gains.push(GainArg { name, value, span });
            if content.is_empty() {
                break;
            }
            content.parse::<Token![,]>()?;
        }
        let (mut unverified, mut continuous_only, mut period) = (None, None, None);
        let (mut velocity, mut delay) = (None, None);
        while input.peek(Token![,]) {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let flag: Ident = input.parse()?;
            let seen = if flag == "unverified" {
                unverified.replace(flag.clone()).is_some()
            } else if flag == "continuous_only" {
                continuous_only.replace(flag.clone()).is_some()
            } else if flag == "period" {
                input.parse::<Token![=]>().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        "expected `period = SECONDS`, e.g. `period = 0.001`",
                    )
                })?;
                period.replace(number(input)?).is_some()
            } else if flag == "velocity" {
                let expected = "expected `velocity = \"measured\"` or `velocity = \"difference\"`";
                input
                    .parse::<Token![=]>()
                    .map_err(|e| syn::Error::new(e.span(), expected))?;
                let lit: syn::LitStr = input
                    .parse()
                    .map_err(|e| syn::Error::new(e.span(), expected))?;
                let v: Velocity = lit
                    .value()
                    .parse()
                    .map_err(|e: String| syn::Error::new(lit.span(), e))?;
                velocity.replace((v, lit.span())).is_some()
            } else if flag == "delay" {
                let expected =
                    "expected `delay = 0` or `delay = 1` (control periods of computation delay)";
                input
                    .parse::<Token![=]>()
                    .map_err(|e| syn::Error::new(e.span(), expected))?;
                let (d, span) = number(input)?;
                if d != 0.0 && d != 1.0 {
                    return Err(syn::Error::new(span, format!("`delay = {d}`: {expected}")));
                }
                delay.replace((d == 1.0, span)).is_some()
            } else {
                return Err(syn::Error::new(
                    flag.span(),
                    "unknown option (the options are `period = SECONDS`, `velocity = \"measured\" | \"difference\"`, `delay = 0 | 1`, `continuous_only` and `unverified`)",
                ));
            };
            if seen {
                return Err(syn::Error::new(
                    flag.span(),
                    format!("option `{flag}` is given twice"),
                ));
            }
            // An option that another makes meaningless is refused, at the later of the two, so
            // that what is checked is what the invocation says.
            if unverified.is_some() && continuous_only.is_some() {
                return Err(syn::Error::new(
                    flag.span(),
                    "`unverified` and `continuous_only` exclude each other (help: `unverified` skips every stability check, `continuous_only` only the sampled loop's)",
                ));
            }
        }
        let skip = unverified.as_ref().or(continuous_only.as_ref());
        for (name, span) in [
            ("period", period.map(|(_, s)| s)),
            ("velocity", velocity.map(|(_, s)| s)),
            ("delay", delay.map(|(_, s)| s)),
        ] {
            if let (Some(span), Some(skip)) = (span, skip) {
                return Err(syn::Error::new(
                    span,
                    format!("`{name}` is used only by the check of the sampled loop, which `{skip}` skips (help: remove one of them)"),
                ));
            }
        }
        if !input.is_empty() {
            return Err(syn::Error::new(
                input.span(),
                "unexpected tokens after the controller's gains",
            ));
        }
        Ok(ControllerInput {
            arm,
            description,
            controller,
            gains,
            unverified,
            continuous_only,
            period,
            velocity,
            delay,
        })
    }
}

/// One compile error: where and what.
pub struct Problem {
    /// Span to point at.
    pub span: Span,
    /// The message.
    pub message: String,
}

/// The expansion of `armgen::controller!(input)`; `manifest_dir` is the invoking crate's
/// `CARGO_MANIFEST_DIR`.
pub fn expand_controller(input: TokenStream, manifest_dir: Option<&str>) -> TokenStream {
    let input: ControllerInput = match syn::parse2(input) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    match check(&input, manifest_dir) {
        Ok((spec, gains, n, absolute)) => constructor(&input, spec, &gains, n, &absolute),
        Err(problems) => {
            let errors = problems
                .iter()
                .map(|p| syn::Error::new(p.span, &p.message).to_compile_error());
            // A value of the right type (when the controller is known), so that one mistake gives
            // one error and not a cascade at every use of the controller; made by a generic call
            // rather than an inline `panic!()`, so the user's code gets no unreachable-code warning.
            let dummy = controllers::CATALOGUE
                .iter()
                .find(|c| input.controller == c.module())
                .map(|c| {
                    let arm = &input.arm;
                    let module = format_ident!("{}", c.module());
                    let ty = format_ident!("{}", c.type_name);
                    quote! { { fn __armgen_dummy<T>() -> T { ::core::unreachable!() } __armgen_dummy::<#arm::controllers::#module::#ty>() } }
                })
                .unwrap_or_else(|| quote! { ::core::panic!() });
            quote! { { #(#errors)* #dummy } }
        }
    }
}

/// What a passing check gives: the controller, its gains, the DOF, and the files the description
/// was read from (absolute), for the rebuild trigger.
type Checked = (&'static ControllerSpec, Gains, usize, Vec<String>);

/// Every check, collecting all problems of a stage before giving up.
pub fn check(input: &ControllerInput, manifest_dir: Option<&str>) -> Result<Checked, Vec<Problem>> {
    let at = |span: Span, message: String| vec![Problem { span, message }];
    let Some(spec) = controllers::CATALOGUE
        .iter()
        .find(|c| input.controller == c.module())
    else {
        let names: Vec<String> = controllers::CATALOGUE
            .iter()
            .map(|c| format!("`{}`", c.module()))
            .collect();
        return Err(at(
            input.controller.span(),
            format!(
                "unknown controller `{}` (help: one of {})",
                input.controller,
                names.join(", ")
            ),
        ));
    };
    let path = input.description.value();
    let loaded = armgen_gen::macro_api::load_derived(manifest_dir, &path)
        .map_err(|e| at(input.description.span(), e.message))?;
    let arm = &loaded.arm;
    // The files the description was read from (an overlay's URDF too), for the rebuild trigger.
    let absolute: Vec<String> = std::iter::once(loaded.absolute.clone())
        .chain(loaded.also.iter().cloned())
        .collect();
    let (n, p) = (arm.dof(), arm.params.len());
    let period = match input.period {
        Some((t, span)) if !(MIN_CONTROL_PERIOD..=MAX_CONTROL_PERIOD).contains(&t) => {
            return Err(at(
                span,
                format!(
                    "the control period {t:e} s is out of range: it must be between \
                     {MIN_CONTROL_PERIOD:e} and {MAX_CONTROL_PERIOD} s (help: the controller's \
                     sample period in seconds, e.g. `period = 0.001` for 1 kHz)"
                ),
            ))
        }
        Some((t, _)) => t,
        None => arm.period(),
    };
    let mut seen = BTreeMap::new();
    let mut problems = Vec::new();
    let mut gin = GainInput::new();
    for g in &input.gains {
        let name = g.name.to_string();
        if seen.insert(name.clone(), ()).is_some() {
            problems.push(Problem {
                span: g.name.span(),
                message: format!("gain `{name}` is given twice"),
            });
        }
        gin.insert(name, (g.value.clone(), None));
    }
    let gains = match Gains::resolve(spec, n, p, &gin) {
        Ok(g) => g,
        Err(errs) => {
            problems.extend(errs.iter().map(|e| gain_problem(input, e)));
            return Err(problems);
        }
    };
    if !problems.is_empty() {
        return Err(problems);
    }
    if input.unverified.is_none() {
        let th = crate::theory(spec.slug).ok_or_else(|| {
            at(
                input.controller.span(),
                format!("internal error: no theory for `{}`", spec.slug),
            )
        })?;
        let sampling = Sampling {
            velocity: input.velocity.map_or(arm.sampling.velocity, |(v, _)| v),
            delay: input.delay.map_or(arm.sampling.delay, |(d, _)| d),
        };
        let ctx = Context::new(arm, &loaded.dynamics)
            .with_period(period)
            .with_sampling(sampling);
        let checks = crate::run_check(th, &ctx, &gains);
        let theorem = th.theorem();
        let cite = format!("{} ({})", theorem.name, theorem.source);
        for c in checks
            .conditions
            .iter()
            .filter(|c| c.verdict != Verdict::Pass)
        {
            problems.push(Problem {
                span: deciding_span(input, c.gain.as_deref()),
                message: condition_message(spec, c, &cite),
            });
        }
        for l in checks.lmis.iter().filter(|l| l.verdict != Verdict::Pass) {
            problems.push(Problem {
                span: deciding_span(input, l.gain.as_deref()),
                message: lmi_message(spec, l, &cite),
            });
        }
        if problems.is_empty() {
            // Every row passed; a conclusion the theorem needs may still be missing (a bound
            // that could not be computed ends a theory's check early).
            let ids: Vec<String> = th
                .conclusions(arm)
                .iter()
                .map(|c| c.id.to_string())
                .collect();
            for id in crate::checks::missing_conclusions(&checks.conditions, &checks.lmis, &ids) {
                problems.push(Problem {
                    span: input.controller.span(),
                    message: format!(
                        "the stability conditions of `{}` are not complete: the theorem's conclusion \
                         condition `{id}` was not evaluated; theorem: {cite} (help: see the report \
                         of `armgen report` for why, or write `unverified` after the gains to skip \
                         the stability checks)",
                        spec.slug
                    ),
                });
            }
        }
        if problems.is_empty() && input.continuous_only.is_none() {
            let imp = crate::implementation(th, &ctx, &gains, period, &checks);
            if imp.verdict != Verdict::Pass {
                let span = input
                    .period
                    .map(|p| p.1)
                    .unwrap_or_else(|| input.controller.span());
                problems.push(Problem {
                    span,
                    message: implementation_message(
                        spec,
                        &imp,
                        input.period.is_some(),
                        ctx.sampling,
                    ),
                });
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
    }
    Ok((spec, gains, n, absolute))
}

fn gain_problem(input: &ControllerInput, e: &GainError) -> Problem {
    let span = e
        .gain
        .as_ref()
        .and_then(|name| input.gains.iter().find(|g| g.name == name.as_str()))
        .map(|g| {
            if e.message.starts_with("unknown gain") {
                g.name.span()
            } else {
                g.span
            }
        })
        .unwrap_or_else(|| input.controller.span());
    Problem {
        span,
        message: format!("{} (help: {})", e.message, e.help),
    }
}

/// The span of the value of the gain that decides a failed check (the theory records it, see
/// [`Condition::gain`]), else the controller's name: conditions on the model alone have no gain
/// to point at, and guessing one from the condition's text would point at the wrong token.
fn deciding_span(input: &ControllerInput, gain: Option<&str>) -> Span {
    gain.and_then(|name| input.gains.iter().find(|a| a.name == name))
        .map(|a| a.span)
        .unwrap_or_else(|| input.controller.span())
}

fn condition_message(spec: &ControllerSpec, c: &Condition, cite: &str) -> String {
    let num = crate::format::fmt_side;
    let what = match c.verdict {
        Verdict::Fail => "fails",
        _ => "cannot be verified",
    };
    let mut m = format!(
        "stability condition `{}` of `{}` {what}: {} {} {} (margin {}); theorem: {cite}, {}",
        c.name,
        spec.slug,
        num(c.lhs),
        c.relation.symbol(),
        num(c.rhs),
        num(c.margin),
        c.source
    );
    if let Some(note) = &c.note {
        m.push_str(&format!("; {note}"));
    }
    m.push_str(" (help: change the gain, or write `unverified` after the gains to skip the stability checks)");
    m
}

fn implementation_message(
    spec: &ControllerSpec,
    imp: &Implementation,
    given: bool,
    sampling: Sampling,
) -> String {
    let source = if given {
        "`period`"
    } else {
        "the arm's `control_period`, 1 ms when it declares none"
    };
    let skip = "`continuous_only` after the gains checks the theorem alone, `unverified` skips \
                every stability check";
    let (what, help) = match imp.verdict {
        Verdict::Fail if sampling.delay => (
            "is unstable",
            "shorten the period with `period = SECONDS`, lower the gains, or apply the command \
             without the computation delay (`delay = 0`)"
                .to_string(),
        ),
        Verdict::Fail => (
            "is unstable",
            "shorten the period with `period = SECONDS` or lower the gains".to_string(),
        ),
        // No rows: the law's sampled loop is not modelled, so no period or gain would help.
        _ if imp.rows.is_empty() => ("is not modelled", skip.to_string()),
        _ => (
            "is not certified",
            format!("shorten the period or lower the gains; {skip}"),
        ),
    };
    // The summary restates the period ("unstable at T = … s: why"): keep the why.
    let why = imp
        .summary
        .split_once(": ")
        .map_or(imp.summary.as_str(), |(_, w)| w);
    let model = if sampling == Sampling::default() {
        String::new()
    } else {
        format!(" with {}", sampling.describe())
    };
    format!(
        "the sampled loop of `{}` at the control period T = {} s ({source}){model} {what}: {} (help: {help})",
        spec.slug,
        crate::format::fmt_side(imp.period),
        why.trim_end_matches('.'),
    )
}

fn lmi_message(spec: &ControllerSpec, l: &LmiEntry, cite: &str) -> String {
    format!(
        "stability check `{}` ({}) of `{}` is {}: {}; theorem: {cite} (help: change the gains, or write `unverified` to skip the stability checks)",
        l.name,
        l.kind.as_str(),
        spec.slug,
        l.verdict.as_str(),
        l.note.as_deref().unwrap_or("no certificate")
    )
}

/// `ARM::controllers::MODULE::TYPE::new(Gains { .. }, θ_nominal)`.
fn constructor(
    input: &ControllerInput,
    spec: &ControllerSpec,
    gains: &Gains,
    n: usize,
    absolute: &[String],
) -> TokenStream {
    let arm = &input.arm;
    let module = format_ident!("{}", spec.module());
    let ty = format_ident!("{}", spec.type_name);
    let fields = spec.gains.iter().map(|g| {
        let name = format_ident!("{}", g.name);
        let value = match g.shape {
            Shape::Scalar => {
                let v = gains.scalar(g.name);
                quote! { #v }
            }
            Shape::Diagonal | Shape::ParamDiagonal => {
                let d = gains.diagonal(g.name);
                quote! { armgen::nalgebra::SVector::from_column_slice(&[#(#d),*]) }
            }
            Shape::Matrix => {
                let m = gains.matrix(g.name, n);
                let rows: Vec<f64> = (0..n)
                    .flat_map(|i| (0..n).map(move |j| (i, j)))
                    .map(|(i, j)| m[(i, j)])
                    .collect();
                quote! { armgen::nalgebra::SMatrix::from_row_slice(&[#(#rows),*]) }
            }
        };
        quote! { #name: #value }
    });
    let marker = input.unverified.as_ref().map(|u| {
        quote! { #[doc = "`unverified`: the stability conditions of this instance were not checked."] const _: () = { let #u = (); let _ = #u; }; }
    });
    let marker = marker.or_else(|| input.continuous_only.as_ref().map(|c| {
        quote! { #[doc = "`continuous_only`: the sampled loop of this instance was not checked, only the theorem's conditions."] const _: () = { let #c = (); let _ = #c; }; }
    }));
    quote! {
        {
            // Rebuild when the description changes; refuse a module of another size.
            #(const _: &str = include_str!(#absolute);)*
            const _: () = assert!(#arm::DOF == #n, "the arm module's DOF differs from the description given to `controller!`");
            #marker
            #arm::controllers::#module::#ty::new(
                #arm::controllers::#module::Gains { #(#fields),* },
                armgen::nalgebra::SVector::from_column_slice(&#arm::THETA_NOMINAL),
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/src/two_link");

    fn expand(text: &str) -> String {
        expand_controller(text.parse().unwrap(), Some(DIR)).to_string()
    }

    #[test]
    fn a_passing_instance_expands_to_a_constructor() {
        let out = expand(
            "crate::two_link @ \"arm.toml\", slotine_li { kv: 20.0, lambda: [5, 5], gamma: 10 }, continuous_only",
        );
        assert!(!out.contains("compile_error"), "{out}");
        assert!(
            out.contains("controllers :: slotine_li :: SlotineLi :: new"),
            "{out}"
        );
        assert!(out.contains("from_column_slice (& [5f64 , 5f64])"), "{out}");
    }

    #[test]
    fn shape_errors_point_at_the_value_and_all_are_reported() {
        let out =
            expand("crate::two_link @ \"arm.toml\", computed_torque { kp: [1, 2, 3], kvv: 2 }");
        assert_eq!(out.matches("compile_error").count(), 3, "{out}");
        assert!(out.contains("unknown gain `kvv`"), "{out}");
        assert!(out.contains("did you mean `kv`"), "{out}");
        assert!(
            out.contains("a list of 3 numbers where 2 are needed"),
            "{out}"
        );
        assert!(out.contains("missing gain `kv`"), "{out}");
    }

    #[test]
    fn negative_gains_and_unknown_controllers_are_refused() {
        let out = expand("crate::two_link @ \"arm.toml\", pd_gravity { kp: -1, kv: 2 }");
        assert!(out.contains("is not positive"), "{out}");
        let out = expand("crate::two_link @ \"arm.toml\", pid { kp: 1 }");
        assert!(out.contains("unknown controller `pid`"), "{out}");
    }

    #[test]
    fn unverified_is_visible_in_the_expansion() {
        let out =
            expand("crate::two_link @ \"arm.toml\", computed_torque { kp: 1, kv: 1 }, unverified");
        assert!(out.contains("were not checked"), "{out}");
        let out = expand("crate::two_link @ \"arm.toml\", computed_torque { kp: 1, kv: 1 }, fast");
        assert!(out.contains("unknown option"), "{out}");
        let out = expand(
            "crate::two_link @ \"arm.toml\", slotine_li { kv: 20, lambda: 5, gamma: 10 }, continuous_only",
        );
        assert!(!out.contains("compile_error"), "{out}");
        assert!(
            out.contains("the sampled loop of this instance was not checked"),
            "{out}"
        );
    }

    /// The sampled loop decides beside the theorem. Computed torque with K_p = 100, K_v = 20 on
    /// two_link: per joint the frozen loop ë = −K_p e − K_v ė held over T is unstable for
    /// T > 2/K_v = 0.1 s (Jury's test, worked out in `sim/tests/sampled_loop.rs`), so 0.15 s is
    /// refused at the `period` value while the theorem holds; 1 ms (the arm declares no period)
    /// compiles. Slotine-Li's sampled loop is not modelled: refused unless `continuous_only`.
    #[test]
    fn the_sampled_loop_is_checked_at_the_control_period() {
        let ct = "crate::two_link @ \"arm.toml\", computed_torque { kp: 100, kv: 20 }";
        let out = expand(ct);
        assert!(!out.contains("compile_error"), "{out}");
        let out = expand(&format!("{ct}, period = 0.15"));
        assert_eq!(out.matches("compile_error").count(), 1, "{out}");
        assert!(out.contains("T = 0.15 s (`period`) is unstable"), "{out}");
        let out =
            expand("crate::two_link @ \"arm.toml\", slotine_li { kv: 20, lambda: 5, gamma: 10 }");
        assert_eq!(out.matches("compile_error").count(), 1, "{out}");
        assert!(out.contains("is not modelled"), "{out}");
        assert!(out.contains("`continuous_only`"), "{out}");
    }

    #[test]
    fn options_that_contradict_or_repeat_are_refused() {
        let ct = "crate::two_link @ \"arm.toml\", computed_torque { kp: 100, kv: 20 }";
        for (opts, message) in [
            ("period = 0", "out of range"),
            ("period = 2", "out of range"),
            ("period", "expected `period = SECONDS`"),
            (
                "period = 0.001, period = 0.002",
                "option `period` is given twice",
            ),
            ("unverified, continuous_only", "exclude each other"),
            ("period = 0.001, unverified", "which `unverified` skips"),
            (
                "continuous_only, period = 0.001",
                "which `continuous_only` skips",
            ),
        ] {
            let out = expand(&format!("{ct}, {opts}"));
            assert_eq!(out.matches("compile_error").count(), 1, "{opts}: {out}");
            assert!(out.contains(message), "{opts}: {out}");
        }
    }

    #[test]
    fn a_bad_description_points_at_the_path() {
        let out = expand("crate::two_link @ \"missing.toml\", computed_torque { kp: 1, kv: 1 }");
        assert!(
            out.contains("error in `missing.toml`: the file does not exist"),
            "{out}"
        );
    }
}

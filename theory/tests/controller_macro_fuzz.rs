//! Fuzzing the `armgen::controller!` macro's parsing and checks
//! (`armgen_theory::macro_api::expand_controller`, which the proc-macro calls unchanged) on
//! stable with proptest: random token streams and token edits of valid invocations. The expansion
//! must never panic, and must be an expression: the constructor, or the errors. The valid
//! invocations use the cheap baselines (computed torque, PD + gravity; a verified computed-torque
//! instance also certifies its sampled loop, milliseconds on two_link) and `unverified`.
//!
//! Bounded for CI (256 cases per test). A long run: `PROPTEST_CASES=20000 cargo test -p
//! armgen-theory --test controller_macro_fuzz` (see docs/reliability.md for the count run).

use armgen_theory::macro_api::expand_controller;
use proc_macro2::TokenStream;
use proptest::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The two-link arm's folder: `arm.toml` there is a valid description.
const TWO_LINK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/src/two_link");

/// Tokens the inputs are made of.
const VOCAB: &[&str] = &[
    "crate",
    "::",
    "two_link",
    "@",
    "\"arm.toml\"",
    "\"nope.toml\"",
    "\"\"",
    ",",
    "computed_torque",
    "pd_gravity",
    "{",
    "}",
    "[",
    "]",
    "(",
    ")",
    ":",
    "kp",
    "kv",
    "kd",
    "100.0",
    "20",
    "-1",
    "0",
    "1e309",
    "1e-320",
    "[1, 2]",
    "[1, 2, 3]",
    "[[1, 0], [0, 1]]",
    "\"x\"",
    "true",
    "unverified",
    "continuous_only",
    "period",
    "0.0005",
    "..",
    "=",
    ";",
    "#",
    "!",
    "'a",
    "_",
    "é",
    "r#kp",
    "//",
    "/* c */",
    "$",
    "?",
    "-",
];

/// Valid invocations, as tokens (space-separated so that edits work on token boundaries).
const VALID: [&[&str]; 3] = [
    &[
        "crate",
        "::",
        "two_link",
        "@",
        "\"arm.toml\"",
        ",",
        "computed_torque",
        "{",
        "kp",
        ":",
        "100.0",
        ",",
        "kv",
        ":",
        "20.0",
        "}",
    ],
    &[
        "crate",
        "::",
        "two_link",
        "@",
        "\"arm.toml\"",
        ",",
        "pd_gravity",
        "{",
        "kp",
        ":",
        "[100.0, 50.0]",
        ",",
        "kv",
        ":",
        "10",
        "}",
        ",",
        "unverified",
    ],
    &[
        "two_link",
        "@",
        "\"arm.toml\"",
        ",",
        "computed_torque",
        "{",
        "kv",
        ":",
        "[20, 30]",
        ",",
        "kp",
        ":",
        "100",
        "}",
    ],
];

/// What `expand_controller` returns, checked: no panic, and an expression (the constructor, a
/// `compile_error!`, or a block of errors with a typed dummy value).
fn check(input: &str) -> Result<(), TestCaseError> {
    let Ok(tokens) = input.parse::<TokenStream>() else {
        return Ok(()); // not lexable: the compiler rejects it before the macro runs
    };
    let out = catch_unwind(AssertUnwindSafe(|| {
        expand_controller(tokens, Some(TWO_LINK))
    }))
    .map_err(|_| TestCaseError::fail(format!("expand_controller panicked on: {input}")))?;
    let text = out.to_string();
    syn::parse2::<syn::Expr>(out).map_err(|e| {
        TestCaseError::fail(format!("not an expression ({e}) for: {input}: {text}"))
    })?;
    Ok(())
}

fn config() -> ProptestConfig {
    // `ProptestConfig::default()` reads `PROPTEST_CASES`.
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

#[derive(Clone, Debug)]
enum Edit {
    Delete(prop::sample::Index),
    Insert(prop::sample::Index, &'static str),
    Replace(prop::sample::Index, &'static str),
    Swap(prop::sample::Index, prop::sample::Index),
}

fn edit() -> impl Strategy<Value = Edit> {
    let word = prop::sample::select(VOCAB);
    prop_oneof![
        any::<prop::sample::Index>().prop_map(Edit::Delete),
        (any::<prop::sample::Index>(), word.clone()).prop_map(|(i, w)| Edit::Insert(i, w)),
        (any::<prop::sample::Index>(), word).prop_map(|(i, w)| Edit::Replace(i, w)),
        (any::<prop::sample::Index>(), any::<prop::sample::Index>())
            .prop_map(|(a, b)| Edit::Swap(a, b)),
    ]
}

fn apply(base: &[&str], edits: &[Edit]) -> String {
    let mut toks: Vec<&str> = base.to_vec();
    for e in edits {
        match e {
            Edit::Delete(i) if !toks.is_empty() => {
                toks.remove(i.index(toks.len()));
            }
            Edit::Insert(i, w) => toks.insert(i.index(toks.len() + 1), w),
            Edit::Replace(i, w) if !toks.is_empty() => {
                let at = i.index(toks.len());
                toks[at] = w;
            }
            Edit::Swap(a, b) if !toks.is_empty() => {
                let (a, b) = (a.index(toks.len()), b.index(toks.len()));
                toks.swap(a, b);
            }
            _ => {}
        }
    }
    toks.join(" ")
}

#[test]
fn the_valid_invocations_expand_to_constructors() {
    for v in VALID {
        let out = expand_controller(v.join(" ").parse().unwrap(), Some(TWO_LINK)).to_string();
        assert!(!out.contains("compile_error"), "{out}");
        assert!(syn::parse_str::<syn::Expr>(&out).is_ok(), "{out}");
    }
}

proptest! {
    #![proptest_config(config())]

    /// Random sequences of tokens.
    #[test]
    fn random_token_streams_never_panic(words in prop::collection::vec(prop::sample::select(VOCAB), 0..20)) {
        check(&words.join(" "))?;
    }

    /// Valid invocations under up to four token edits.
    #[test]
    fn mutated_valid_invocations_never_panic(which in 0..VALID.len(), edits in prop::collection::vec(edit(), 0..4)) {
        check(&apply(VALID[which], &edits))?;
    }
}

//! Fuzzing the `armgen::arm!` macro's input parsing and expansion
//! (`armgen_gen::macro_api::expand_arm`, which the proc-macro calls unchanged) on stable with
//! proptest: random token streams, arbitrary text, and mutations of a valid invocation. The
//! expansion must never panic, and must always be well-formed Rust items: the module, or a
//! `compile_error!` (plus the empty module when the input parsed).
//!
//! Bounded for CI (256 cases per test, a few seconds). A long run sets the count per test:
//!
//! ```sh
//! PROPTEST_CASES=100000 cargo test --release -p armgen-gen --test macro_fuzz
//! ```
//!
//! (see docs/reliability.md for the count actually run).

use armgen_gen::macro_api::expand_arm;
use proc_macro2::TokenStream;
use proptest::prelude::*;
use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The two-link arm's folder: `arm.toml` there is a valid description.
const TWO_LINK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../generated/src/two_link");

/// Tokens (and token-ish fragments) the inputs are made of.
const VOCAB: &[&str] = &[
    "mod",
    "pub",
    "crate",
    "in",
    "super",
    "self",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    "#",
    "!",
    "=",
    "==",
    ";",
    ",",
    ":",
    "::",
    "'a",
    "r#mod",
    "r#type",
    "_",
    "two_link",
    "x",
    "é",
    "0",
    "1.5",
    "1e309",
    "\"arm.toml\"",
    "\"\"",
    "\"nope.toml\"",
    "\"../two_link/arm.toml\"",
    "\"/\"",
    "\".\"",
    "\"arm.urdf\"",
    "\"arm.toml\\0\"",
    "r\"arm.toml\"",
    "b\"arm.toml\"",
    "c\"arm.toml\"",
    "'c'",
    "\"\\u{202e}\"",
    "//",
    "/* c */",
    "///",
    "#[doc = \"d\"]",
    "#[cfg(test)]",
    "#![x]",
    "pub(crate)",
    "pub(in crate::a)",
    "mod m = \"arm.toml\"",
    "fn",
    "struct",
    "=>",
    "$",
    "?",
    "\"arm.toml\" \"arm.toml\"",
    "-",
    "@",
    "~",
    "\\",
];

/// What `expand_arm` returns, checked: no panic, and the output parses as a file of items.
fn check(input: &str, manifest_dir: Option<&str>) -> Result<(), TestCaseError> {
    let Ok(tokens) = input.parse::<TokenStream>() else {
        // Not lexable (unbalanced delimiters, bad literal): the compiler rejects it before the
        // macro runs.
        return Ok(());
    };
    let out = catch_unwind(AssertUnwindSafe(|| expand_arm(tokens, manifest_dir)))
        .map_err(|_| TestCaseError::fail(format!("expand_arm panicked on: {input}")))?;
    let text = out.to_string();
    let file: syn::File = syn::parse2(out)
        .map_err(|e| TestCaseError::fail(format!("output is not items ({e}) for: {input}")))?;
    let has_error = text.contains("compile_error");
    let modules = file
        .items
        .iter()
        .filter(|i| matches!(i, syn::Item::Mod(_)))
        .count();
    prop_assert!(modules <= 1, "{modules} modules for: {input}");
    prop_assert!(
        has_error || modules == 1,
        "neither a module nor an error for: {input}"
    );
    Ok(())
}

fn config() -> ProptestConfig {
    // `ProptestConfig::default()` reads `PROPTEST_CASES`.
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A valid invocation, as tokens (space-separated so that edits work on token boundaries).
const VALID: &[&str] = &[
    "#[doc = \"d\"]",
    "pub(crate)",
    "mod",
    "two_link",
    "=",
    "\"arm.toml\"",
    ";",
];

#[derive(Clone, Debug)]
enum Edit {
    Delete(prop::sample::Index),
    Insert(prop::sample::Index, &'static str),
    Replace(prop::sample::Index, &'static str),
    Swap(prop::sample::Index, prop::sample::Index),
    Path(String),
}

fn edit() -> impl Strategy<Value = Edit> {
    let word = prop::sample::select(VOCAB);
    prop_oneof![
        any::<prop::sample::Index>().prop_map(Edit::Delete),
        (any::<prop::sample::Index>(), word.clone()).prop_map(|(i, w)| Edit::Insert(i, w)),
        (any::<prop::sample::Index>(), word).prop_map(|(i, w)| Edit::Replace(i, w)),
        (any::<prop::sample::Index>(), any::<prop::sample::Index>())
            .prop_map(|(a, b)| Edit::Swap(a, b)),
        "[a-z./_\\\\\u{0}-\u{7f}é]{0,24}".prop_map(Edit::Path),
    ]
}

fn apply(edits: &[Edit]) -> String {
    let mut toks: Vec<String> = VALID.iter().map(|s| s.to_string()).collect();
    for e in edits {
        match e {
            Edit::Delete(i) if !toks.is_empty() => {
                toks.remove(i.index(toks.len()));
            }
            Edit::Insert(i, w) => {
                let at = i.index(toks.len() + 1);
                toks.insert(at, w.to_string());
            }
            Edit::Replace(i, w) if !toks.is_empty() => {
                let at = i.index(toks.len());
                toks[at] = w.to_string();
            }
            Edit::Swap(a, b) if !toks.is_empty() => {
                let (a, b) = (a.index(toks.len()), b.index(toks.len()));
                toks.swap(a, b);
            }
            Edit::Path(p) => {
                if let Some(t) = toks.iter_mut().find(|t| t.starts_with('"')) {
                    *t = format!("{p:?}");
                }
            }
            _ => {}
        }
    }
    toks.join(" ")
}

proptest! {
    #![proptest_config(config())]

    /// Random sequences of tokens.
    #[test]
    fn random_token_streams_never_panic(words in prop::collection::vec(prop::sample::select(VOCAB), 0..16)) {
        check(&words.join(" "), Some(TWO_LINK))?;
    }

    /// Arbitrary text that happens to lex.
    #[test]
    fn arbitrary_text_never_panics(s in any::<String>()) {
        check(&s, Some(TWO_LINK))?;
    }
}

/// A valid invocation under token edits and random paths; also without `CARGO_MANIFEST_DIR`.
/// Prints how many cases expanded to a whole module, to an error only, or did not lex.
#[test]
fn mutated_valid_invocations_never_panic() {
    let counts = [Cell::new(0usize), Cell::new(0usize), Cell::new(0usize)];
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let strategy = (
        prop::collection::vec(edit(), 0..4),
        prop::bool::weighted(0.1),
    );
    let started = std::time::Instant::now();
    let result = runner.run(&strategy, |(edits, unset)| {
        let input = apply(&edits);
        let dir = (!unset).then_some(TWO_LINK);
        check(&input, dir)?;
        let k = match input.parse::<TokenStream>() {
            Err(_) => 2,
            Ok(t)
                if expand_arm(t.clone(), dir)
                    .to_string()
                    .contains("compile_error") =>
            {
                1
            }
            Ok(_) => 0,
        };
        counts[k].set(counts[k].get() + 1);
        Ok(())
    });
    eprintln!(
        "mutated `arm!` invocations: {} expanded to the module, {} to a compile error, {} did not lex ({:.1} s)",
        counts[0].get(),
        counts[1].get(),
        counts[2].get(),
        started.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The property checks can fail: the unedited invocation expands to the module (no error), a
/// broken one to an error.
#[test]
fn the_checks_see_modules_and_errors() {
    let ok = expand_arm(apply(&[]).parse().unwrap(), Some(TWO_LINK)).to_string();
    assert!(!ok.contains("compile_error"), "{ok}");
    assert!(ok.contains("mass_matrix"));
    let bad = expand_arm("mod x = 5".parse().unwrap(), Some(TWO_LINK)).to_string();
    assert!(bad.contains("compile_error"), "{bad}");
    assert!(bad.contains("expected the description's path as a string literal"));
    let missing = expand_arm("mod x = \"nope.toml\"".parse().unwrap(), Some(TWO_LINK));
    let missing = missing.to_string();
    assert!(
        missing.contains("does not exist") && missing.contains("mod x"),
        "{missing}"
    );
}

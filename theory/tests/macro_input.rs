//! The macro-input bad-input corpus (`tests/macro-input/cases.txt`): each invocation of
//! `armgen::arm!` or `armgen::controller!` that is wrong gives exactly one `compile_error!` with
//! the expected message, and no panic. The proc-macros call these library functions unchanged
//! (the UI tests in `macros/tests/ui/` check the spans a user sees for a few of them).

use proc_macro2::TokenStream;
use std::path::Path;

const CASES: &str = include_str!("macro-input/cases.txt");

#[test]
fn every_bad_macro_input_gives_one_clear_compile_error() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let descriptions = root.join("gen/tests/bad-input");
    let two_link = root.join("generated/src/two_link");
    let mut failures = Vec::new();
    let mut count = 0;
    for line in CASES.lines() {
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line.split('|').map(str::trim).collect();
        assert_eq!(cols.len(), 4, "malformed case line: {line}");
        let (name, which, input, fragment) = (cols[0], cols[1], cols[2], cols[3]);
        count += 1;
        let tokens: TokenStream = match input.parse() {
            Ok(t) => t,
            Err(e) => {
                failures.push(format!("{name}: the input does not lex: {e}"));
                continue;
            }
        };
        let out = std::panic::catch_unwind(|| match which {
            "arm" => armgen_gen::macro_api::expand_arm(tokens, descriptions.to_str()),
            "controller" => armgen_theory::macro_api::expand_controller(tokens, two_link.to_str()),
            other => panic!("unknown macro `{other}`"),
        });
        let Ok(out) = out else {
            failures.push(format!("{name}: panicked"));
            continue;
        };
        let text = out.to_string();
        let errors = text.matches("compile_error").count();
        if errors != 1 {
            failures.push(format!(
                "{name}: {errors} compile_error!s, want 1: {text:.300}"
            ));
        }
        // Messages are string literals in the expansion: compare with their escapes undone.
        let unescaped = text.replace("\\\"", "\"").replace("\\\\", "\\");
        if !unescaped.contains(fragment) {
            failures.push(format!("{name}: lacks `{fragment}`: {unescaped:.400}"));
        }
    }
    assert!(count >= 35, "the corpus has {count} cases");
    assert!(
        failures.is_empty(),
        "{} of {count} cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

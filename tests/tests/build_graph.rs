//! The build graph compiles each heavy dependency once: every package outside the workspace
//! resolves to one feature set for the proc-macro (host) side and the normal side, which
//! `workspace-hack/` arranges, and to the same one with and without dev-dependencies (the doc
//! build resolves without them). Where two of these differ, cargo compiles that crate and
//! everything above it (clarabel, faer, nalgebra, ...) twice; the message names the fix.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// The workspace root.
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// `cargo tree --offline --locked ARGS --prefix none --format FORMAT` at the workspace root:
/// its output, one line per package.
fn cargo_tree(args: &[&str], format: &str) -> String {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(ROOT)
        .args(["tree", "--offline", "--locked"])
        .args(args)
        .args(["--prefix", "none", "--format", format])
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Each package outside the workspace and the feature sets cargo resolves for it, from
/// `cargo tree` with the given extra arguments.
fn feature_sets(extra: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let out = cargo_tree(
        &[&["--workspace", "--no-dedupe"], extra].concat(),
        "{p}|{f}",
    );
    let mut features: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in out.lines() {
        let Some((package, f)) = line.split_once('|') else {
            continue;
        };
        // Workspace members (a path in the id) may differ on purpose: the runtime's `macros`
        // feature is on for users and off inside the proc-macro's own graph.
        if package.contains(" (/") || package.contains("(proc-macro) (/") {
            continue;
        }
        let package = package.trim_end_matches(" (*)").to_string();
        features.entry(package).or_default().insert(f.to_string());
    }
    assert!(
        features.len() > 100,
        "cargo tree listed only {} packages",
        features.len()
    );
    features
}

#[test]
fn each_dependency_resolves_to_one_feature_set() {
    let features = feature_sets(&[]);
    let split: Vec<String> = features
        .iter()
        .filter(|(_, sets)| sets.len() > 1)
        .map(|(p, sets)| format!("{p}: {sets:?}"))
        .collect();
    assert!(
        split.is_empty(),
        "these dependencies resolve to different features on the proc-macro and the normal side, \
         so they and everything above them compile twice; add the union of their features to \
         workspace-hack/Cargo.toml:\n{}",
        split.join("\n")
    );
}

/// `cargo doc` resolves features without dev-dependencies (`-e no-dev`); where a dependency then
/// gets other features than in the clippy and test builds, the doc step of `.ci/run` compiles it
/// and everything above it (the verifier stack of the proc-macro) once more.
#[test]
fn the_doc_build_resolves_the_features_of_the_test_build() {
    let full = feature_sets(&[]);
    let no_dev = feature_sets(&["-e", "no-dev"]);
    let differ: Vec<String> = no_dev
        .iter()
        .filter(|(p, sets)| full.get(*p).is_some_and(|f| f != *sets))
        .map(|(p, sets)| format!("{p}: {sets:?} without dev-dependencies, {:?} with", full[p]))
        .collect();
    assert!(
        differ.is_empty(),
        "these dependencies get other features without dev-dependencies (as `cargo doc` resolves \
         them), so the doc step compiles them and everything above them again; add the features \
         the dev-dependencies bring to workspace-hack/Cargo.toml:\n{}",
        differ.join("\n")
    );
}

/// The workspace crates the proc-macro links (the verifier behind `controller!`) are built with
/// the build-override profile (`opt-level = 2`, so that checks inside the compiler are fast); the
/// tests link them too, and without a `[profile.dev.package.<name>]` entry with the same settings
/// each of them would compile twice, once per profile.
#[test]
fn the_proc_macros_workspace_dependencies_have_one_profile() {
    let out = cargo_tree(&["-p", "armgen-macros", "-e", "normal"], "{p}");
    let manifest = std::fs::read_to_string(format!("{ROOT}/Cargo.toml")).unwrap();
    let manifest: toml::Table = manifest.parse().expect("the workspace manifest parses");
    let packages = manifest["profile"]["dev"]["package"]
        .as_table()
        .expect("[profile.dev.package.*] entries");
    let mut missing = Vec::new();
    let mut members = 0;
    for line in out.lines() {
        // Workspace members carry their path: `armgen-gen v0.1.0 (/…/gen)`.
        if !line.contains(" (/") || line.contains("(proc-macro)") {
            continue;
        }
        members += 1;
        let name = line.split(' ').next().unwrap();
        let ok = packages.get(name).is_some_and(|p| {
            p.get("opt-level").and_then(|v| v.as_integer()) == Some(2)
                && p.get("debug").and_then(|v| v.as_str()) == Some("line-tables-only")
        });
        if !ok {
            missing.push(name.to_string());
        }
    }
    missing.sort();
    missing.dedup();
    assert!(members >= 2, "armgen-macros links no workspace crate?");
    assert!(
        missing.is_empty(),
        "add `[profile.dev.package.<name>] opt-level = 2, debug = \"line-tables-only\"` to the \
         workspace Cargo.toml for: {}",
        missing.join(", ")
    );
}

/// `[profile.dev.package.<spec>] opt-level = 0` entries (the third-party proc-macros, the
/// libraries only they use, the build scripts' dependencies) must name packages of the graph
/// (after a version bump a stale `syn@1` would silently match nothing) and none that is linked
/// into a test, the CLI or the verifier: those stay at `package."*"`'s opt-level 2.
#[test]
fn unoptimised_dependencies_run_only_inside_the_compiler() {
    let packages = |edges: &str| -> BTreeSet<(String, String)> {
        cargo_tree(&["--workspace", "-e", edges], "{p}")
            .lines()
            .filter(|l| !l.contains(" (/"))
            .filter_map(|l| {
                let mut words = l.split(' ');
                let name = words.next()?.to_string();
                let version = words.next()?.strip_prefix('v')?.to_string();
                Some((name, version))
            })
            .collect()
    };
    let all = packages("normal,build,dev");
    let linked = packages("normal,dev,no-proc-macro");
    let matches = |spec: &str, (name, version): &(String, String)| match spec.split_once('@') {
        None => spec == name,
        Some((n, v)) => n == name && (version == v || version.starts_with(&format!("{v}."))),
    };
    let manifest = std::fs::read_to_string(format!("{ROOT}/Cargo.toml")).unwrap();
    let manifest: toml::Table = manifest.parse().expect("the workspace manifest parses");
    let overrides = manifest["profile"]["dev"]["package"]
        .as_table()
        .expect("[profile.dev.package.*] entries");
    let mut problems = Vec::new();
    let mut unoptimised = 0;
    for (spec, settings) in overrides {
        if settings.get("opt-level").and_then(|v| v.as_integer()) != Some(0) {
            continue;
        }
        unoptimised += 1;
        if !all.iter().any(|p| matches(spec, p)) {
            problems.push(format!("`{spec}` matches no package of the graph"));
        }
        for p in linked.iter().filter(|p| matches(spec, p)) {
            problems.push(format!(
                "`{spec}` is opt-level 0 but {} {} is linked into the workspace's code",
                p.0, p.1
            ));
        }
    }
    assert!(unoptimised > 0, "no opt-level 0 entries found");
    assert!(
        problems.is_empty(),
        "fix these [profile.dev.package] entries in the workspace Cargo.toml:\n{}",
        problems.join("\n")
    );
}

//! The repository stands alone: every relative path that README.md and the pages under docs/ cite
//! exists, and no file cites a document that is not in the repository.
//!
//! Cited paths are the targets of Markdown links (relative to the citing page) and code spans
//! that look like repository paths (relative to the repository root): a span of path characters
//! with a `/` whose first component is a top-level folder of the repository, e.g.
//! `sim/tests/baselines.rs` or `certify/src/bounds/arm.rs::region_box` (the `::item` is dropped).
//! Fenced code blocks (transcripts, file contents) are not scanned.

use std::path::{Path, PathBuf};

/// Folders that a page cites as what a command writes in the reader's own crate (the tutorial's
/// `my_arm`), not as part of this repository.
const WRITTEN_BY_THE_READER: &[&str] = &["reports/my_arm/"];

/// The text of a page outside its fenced code blocks.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// README.md and every `.md` under docs/, recursively, sorted.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    let mut out = vec![root().join("README.md")];
    walk(&root().join("docs"), &mut out);
    out.sort();
    out
}

/// Targets of Markdown links `](target)` that are not URLs or in-page anchors, without anchors.
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for piece in text.split("](").skip(1) {
        let Some(end) = piece.find(')') else { continue };
        let target = piece[..end].trim();
        let target = target.split('#').next().unwrap_or("");
        if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        out.push(target.to_string());
    }
    out
}

/// Code spans that name a path under one of the repository's top-level folders.
fn code_paths(text: &str, top: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for (i, span) in text.split('`').enumerate() {
        if i % 2 == 0 {
            continue;
        }
        let span = span.split("::").next().unwrap_or("");
        let path_like = span.contains('/')
            && span
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-./".contains(c))
            && !span.starts_with('/')
            && !span.contains("//");
        if !path_like {
            continue;
        }
        let first = span.split('/').next().unwrap_or("");
        if top.iter().any(|t| t == first) {
            out.push(span.trim_end_matches('/').to_string());
        }
    }
    out
}

fn top_level_folders() -> Vec<String> {
    std::fs::read_dir(root())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .filter(|n| !n.starts_with('.') && n != "target")
        .collect()
}

#[test]
fn every_cited_path_exists() {
    let top = top_level_folders();
    let mut missing = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = prose(&std::fs::read_to_string(&page).unwrap());
        let dir = page.parent().unwrap();
        let rel = page
            .strip_prefix(root())
            .unwrap_or(&page)
            .display()
            .to_string();
        for t in link_targets(&text) {
            checked += 1;
            if !dir.join(&t).exists() {
                missing.push(format!("{rel}: link `{t}`"));
            }
        }
        for t in code_paths(&text, &top) {
            if WRITTEN_BY_THE_READER.iter().any(|w| t.starts_with(w)) {
                continue;
            }
            checked += 1;
            if !root().join(&t).exists() {
                missing.push(format!("{rel}: path `{t}`"));
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} citations found: is the scan broken?"
    );
    assert!(
        missing.is_empty(),
        "cited paths that do not exist:\n{}",
        missing.join("\n")
    );
}

/// Tracked text files (sources, docs, descriptions, reports, templates), without build output.
fn text_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                if !name.starts_with('.') && name != "target" {
                    walk(&p, out);
                }
            } else if [
                "rs", "md", "toml", "tera", "json", "txt", "in", "urdf", "sh", "py", "stderr",
            ]
            .iter()
            .any(|x| name.ends_with(&format!(".{x}")))
            {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&root(), &mut out);
    out.push(root().join(".ci/run"));
    out
}

#[test]
fn no_file_cites_documents_outside_the_repository() {
    // Spelled in pieces so that this file does not cite them itself.
    let design = ["DES", "IGN"].concat();
    let shared = ["../", "shared"].concat();
    let reference = ["shared/", "reference"].concat();
    // The outside reference document's section numbers, as theory strings used to cite them.
    let reference_section = ["reference ", "§"].concat();
    let mut found = Vec::new();
    for p in text_files() {
        let Ok(text) = std::fs::read_to_string(&p) else {
            continue;
        };
        let rel = p.strip_prefix(root()).unwrap_or(&p).display().to_string();
        for (n, line) in text.lines().enumerate() {
            // The word alone, not inside an identifier such as `SLOW_DES…` (checked by characters).
            let cites_design = line.match_indices(&design).any(|(i, _)| {
                let before = line[..i].chars().next_back();
                let after = line[i + design.len()..].chars().next();
                let ident = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
                !ident(before) && !ident(after)
            });
            if cites_design
                || line.contains(&shared)
                || line.contains(&reference)
                || line.contains(&reference_section)
            {
                found.push(format!("{rel}:{}: {}", n + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "citations of documents outside the repository:\n{}",
        found.join("\n")
    );
}

/// A verdict quoted in a link to a report, `[PASS](../../reports/out/two_link/dcal.md)` or
/// `[rled_one_link: INCONCLUSIVE](…)`, is the verdict of that report's JSON: a page quotes a
/// figure only where a test checks it.
#[test]
fn verdicts_quoted_in_links_are_the_reports_verdicts() {
    let mut wrong = Vec::new();
    let mut checked = 0;
    for page in pages() {
        let text = prose(&std::fs::read_to_string(&page).unwrap());
        let dir = page.parent().unwrap();
        for piece in text.split('[').skip(1) {
            let Some((label, rest)) = piece.split_once("](") else {
                continue;
            };
            let Some(end) = rest.find(')') else { continue };
            let target = &rest[..end];
            let quoted = label.rsplit(' ').next().unwrap_or("");
            if !["PASS", "FAIL", "INCONCLUSIVE"].contains(&quoted)
                || !target.contains("reports/out/")
                || !target.ends_with(".md")
            {
                continue;
            }
            let json = dir.join(target.replace(".md", ".json"));
            let report: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(&json)
                    .unwrap_or_else(|e| panic!("{}: {e}", json.display())),
            )
            .unwrap();
            checked += 1;
            let actual = report["verdict"].as_str().unwrap_or("?");
            if actual != quoted {
                wrong.push(format!(
                    "{}: `[{label}]({target})` but the report says {actual}",
                    page.display()
                ));
            }
        }
    }
    assert!(
        checked >= 20,
        "only {checked} quoted verdicts found: is the scan broken?"
    );
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

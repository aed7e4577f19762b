//! Determinism: generating a bundled arm twice, or in two threads at once, gives byte-identical
//! files. (The CLI's end-to-end determinism is in `cli/tests/determinism.rs`.)

use std::path::{Path, PathBuf};

/// Every bundled description: `generated/src/<arm>/arm.{toml,urdf}`.
fn descriptions() -> Vec<(String, PathBuf)> {
    let arms = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/src");
    let mut out: Vec<_> = std::fs::read_dir(&arms)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .filter_map(|dir| {
            let name = dir.file_name()?.to_string_lossy().into_owned();
            let desc = ["arm.toml", "arm.urdf"]
                .iter()
                .map(|f| dir.join(f))
                .find(|p| p.exists())?;
            Some((name, desc))
        })
        .collect();
    out.sort();
    out
}

fn generate(desc: &Path) -> Vec<(PathBuf, String)> {
    let (arm, _) = armgen_gen::describe::load(desc).unwrap_or_else(|d| panic!("{d}"));
    let cmd = armgen_gen::generate::command("arm.toml", "out");
    armgen_gen::generate::generate(&arm, &cmd)
        .files
        .into_iter()
        .map(|f| (f.path, f.contents))
        .collect()
}

fn first_difference(a: &str, b: &str) -> String {
    match a.lines().zip(b.lines()).position(|(x, y)| x != y) {
        Some(i) => format!("line {}", i + 1),
        None => format!("lengths {} and {}", a.len(), b.len()),
    }
}

#[test]
fn every_bundled_arm_generates_identically_twice_and_concurrently() {
    let descs = descriptions();
    assert!(
        descs.len() >= 3,
        "found only {} bundled descriptions",
        descs.len()
    );
    let mut problems = Vec::new();
    for (name, desc) in &descs {
        let first = generate(desc);
        let second = generate(desc);
        let (t1, t2) = std::thread::scope(|s| {
            let a = s.spawn(|| generate(desc));
            let b = s.spawn(|| generate(desc));
            (a.join().unwrap(), b.join().unwrap())
        });
        for (label, other) in [
            ("second run", &second),
            ("thread 1", &t1),
            ("thread 2", &t2),
        ] {
            if other.len() != first.len() {
                problems.push(format!("{name}: {label} has {} files", other.len()));
                continue;
            }
            for ((p1, c1), (p2, c2)) in first.iter().zip(other.iter()) {
                if p1 != p2 || c1 != c2 {
                    problems.push(format!(
                        "{name}/{}: {label} differs at {}",
                        p1.display(),
                        first_difference(c1, c2)
                    ));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

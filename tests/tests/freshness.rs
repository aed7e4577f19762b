//! Freshness: every bundled arm's checked-in generated files equal what the generator produces
//! now. On failure the message names the command that regenerates the stale arm.

use std::path::Path;

#[test]
fn bundled_arms_are_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let arms_dir = root.join("generated/src");
    let mut checked = 0;
    let mut stale = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(&arms_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for dir in entries.into_iter().filter(|p| p.is_dir()) {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let desc = ["arm.toml", "arm.urdf"]
            .iter()
            .map(|f| dir.join(f))
            .find(|p| p.exists());
        let Some(desc) = desc else {
            panic!("generated/src/{name} has no arm.toml or arm.urdf")
        };
        let label = format!(
            "generated/src/{name}/{}",
            desc.file_name().unwrap().to_string_lossy()
        );
        let out = format!("generated/src/{name}");
        let source = std::fs::read_to_string(&desc).unwrap();
        let arm = if label.ends_with(".toml") {
            armgen_gen::describe::parse_toml(&label, &source)
        } else {
            armgen_gen::describe::parse_urdf(&label, &source, &Default::default())
        }
        .unwrap_or_else(|d| panic!("{d}"));
        let cmd = armgen_gen::generate::command(&label, &out);
        for f in armgen_gen::generate::generate(&arm, &cmd).files {
            let path = dir.join(&f.path);
            if std::fs::read_to_string(&path).ok().as_deref() != Some(f.contents.as_str()) {
                stale.push(format!(
                    "{} (run `cargo run -p armgen-cli -- generate {label} -o {out}`)",
                    path.display()
                ));
            }
        }
        checked += 1;
    }
    assert!(
        checked >= 3,
        "expected the bundled arms under generated/src, found {checked}"
    );
    assert!(
        stale.is_empty(),
        "stale generated files:\n{}",
        stale.join("\n")
    );
}

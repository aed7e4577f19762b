//! Hostile text never reaches generated code unescaped: description paths holding line breaks,
//! carriage returns, bidirectional controls, backticks, quotes and shell syntax, and a
//! description whose text holds control characters, are generated as a crate and as module
//! files. Every `.rs` file must parse (syn) and define exactly the items that the same arm from a
//! plain path defines, `Cargo.toml` must parse (toml) with exactly the same keys, the README must
//! have the same lines, and the command recorded in the header, run by bash, must reproduce the
//! files byte for byte (so every option is recorded and the quoting reads back) without running
//! anything the path holds.

mod common;

use common::{armgen, snapshot, Sandbox};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Paths that would inject code, manifest entries, shell commands or invisible text if written
/// raw.
const HOSTILE: &[&str] = &[
    "a\npub fn pwned() {} //x.toml",
    "b\r\n[dependencies]\npwned = \"1\"\n#.toml",
    "c`\u{202e}|'$(touch pwned)\u{7}\u{2028}.toml",
    "d ${HOME} \\ \"q\" ;touch pwned; `touch pwned` <b>.toml",
];

/// The two-link description with a description string holding a carriage return, a bell, a
/// bidirectional override and a line that looks like code.
fn description() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("generated/src/two_link/arm.toml")).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("description = "))
        .unwrap()
        .to_string();
    text.replace(
        &line,
        r#"description = "plain\rpub fn pwned_cr() {}\u0007\u202Eevil\u2066""#,
    )
}

/// Every item defined in a file, nested ones included: `kind name` per item.
fn items(file: &syn::File) -> Vec<String> {
    fn walk(items: &[syn::Item], prefix: &str, out: &mut Vec<String>) {
        for item in items {
            let (kind, name) = match item {
                syn::Item::Fn(f) => ("fn", f.sig.ident.to_string()),
                syn::Item::Const(c) => ("const", c.ident.to_string()),
                syn::Item::Static(s) => ("static", s.ident.to_string()),
                syn::Item::Struct(s) => ("struct", s.ident.to_string()),
                syn::Item::Enum(e) => ("enum", e.ident.to_string()),
                syn::Item::Type(t) => ("type", t.ident.to_string()),
                syn::Item::Trait(t) => ("trait", t.ident.to_string()),
                syn::Item::Macro(m) => ("macro", quote_path(&m.mac.path)),
                syn::Item::Use(_) => ("use", String::new()),
                syn::Item::Impl(i) => {
                    let name = format!("impl#{}", i.items.len());
                    for it in &i.items {
                        if let syn::ImplItem::Fn(f) = it {
                            out.push(format!("{prefix}{name}::fn {}", f.sig.ident));
                        }
                    }
                    ("impl", name)
                }
                syn::Item::Mod(m) => {
                    if let Some((_, inner)) = &m.content {
                        walk(inner, &format!("{prefix}{}::", m.ident), out);
                    }
                    ("mod", m.ident.to_string())
                }
                other => ("other", format!("{:?}", std::mem::discriminant(other))),
            };
            out.push(format!("{prefix}{kind} {name}"));
        }
    }
    fn quote_path(p: &syn::Path) -> String {
        p.segments
            .iter()
            .map(|s| s.ident.to_string())
            .collect::<Vec<_>>()
            .join("::")
    }
    let mut out = Vec::new();
    walk(&file.items, "", &mut out);
    out
}

/// The keys of a TOML table, recursively, as dotted paths.
fn keys(table: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in table {
        let path = format!("{prefix}{k}");
        if let toml::Value::Table(t) = v {
            keys(t, &format!("{path}."), out);
        }
        out.push(path);
    }
}

/// What must be the same for a plain and a hostile path: per file, its items (Rust), its keys
/// (Cargo.toml) or its line count (anything else).
fn shape(dir: &Path) -> BTreeMap<PathBuf, Vec<String>> {
    let mut out = BTreeMap::new();
    for (rel, contents) in snapshot(dir) {
        let Some(bytes) = contents else { continue };
        let text = String::from_utf8(bytes).unwrap();
        let name = rel.to_string_lossy().into_owned();
        let what = if name.ends_with(".rs") {
            let file = syn::parse_file(&text)
                .unwrap_or_else(|e| panic!("{name} does not parse as Rust: {e}"));
            items(&file)
        } else if name == "Cargo.toml" {
            let table: toml::Table = text
                .parse()
                .unwrap_or_else(|e| panic!("Cargo.toml does not parse: {e}"));
            let mut k = Vec::new();
            keys(&table, "", &mut k);
            k
        } else {
            vec![text.lines().count().to_string()]
        };
        for line in text.lines() {
            let t = line.trim_start();
            assert!(
                !t.starts_with("pub fn pwned") && !t.starts_with("pwned ="),
                "{name}: injected line {line:?}"
            );
            assert!(
                !t.chars()
                    .any(|c| c == '\r' || c == '\u{202e}' || c == '\u{7}'),
                "{name}: raw control character in {line:?}"
            );
        }
        out.insert(rel, what);
    }
    out
}

/// The command in the header of `file` (`// Generated by `CMD`…`).
fn header_command(file: &Path) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    let first = text.lines().next().unwrap();
    let start = first.find('`').unwrap() + 1;
    let end = first.rfind('`').unwrap();
    first[start..end].to_string()
}

/// Runs `cmd` with bash in `cwd`, `armgen` being this build's binary.
fn run_recorded(cwd: &Path, cmd: &str) {
    let script = format!("armgen() {{ \"$ARMGEN_BIN\" \"$@\"; }}\n{cmd}\n");
    let out = std::process::Command::new("bash")
        .arg("-c")
        .arg(&script)
        .current_dir(cwd)
        .env("ARMGEN_BIN", env!("CARGO_BIN_EXE_armgen"))
        .output()
        .expect("run bash");
    assert!(
        out.status.success(),
        "the recorded command {cmd:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn hostile_paths_and_descriptions_stay_escaped() {
    let sb = Sandbox::new("hostile");
    let text = description();
    let crate_args = |src: &str, out: &str| -> Vec<String> {
        [
            "generate",
            src,
            "-o",
            out,
            "--controllers",
            "computed-torque",
            "--gains",
            "kp=100,kv=20",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let module_args = |src: &str, out: &str| -> Vec<String> {
        ["generate", src, "-o", out, "--module"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    std::fs::write(sb.path().join("arm.toml"), &text).unwrap();
    let ok = armgen(sb.path(), &crate_args("arm.toml", "plain-crate"));
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let ok = armgen(sb.path(), &module_args("arm.toml", "plain-mod"));
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let plain_crate = shape(&sb.path().join("plain-crate"));
    let plain_mod = shape(&sb.path().join("plain-mod"));
    assert!(plain_crate.len() > 8 && plain_mod.len() > 4);

    for (k, name) in HOSTILE.iter().enumerate() {
        // `…//x.toml` names a file in a folder whose name holds the rest.
        let path = sb.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &text).unwrap();
        for (kind, args, plain, header) in [
            (
                "crate",
                crate_args(name, &format!("out{k}\nfn x(){{}}")),
                &plain_crate,
                "src/two_link/mod.rs",
            ),
            (
                "module",
                module_args(name, &format!("mod{k} `|")),
                &plain_mod,
                "mod.rs",
            ),
        ] {
            let out = sb.path().join(&args[3]);
            let r = armgen(sb.path(), &args);
            assert!(
                r.status.success(),
                "{kind} from {name:?}: {}",
                String::from_utf8_lossy(&r.stderr)
            );
            assert_eq!(
                &shape(&out),
                plain,
                "{kind} from {name:?} defines something else than from a plain path"
            );
            // The recorded command reproduces the files exactly, and runs nothing of the path.
            let first = snapshot(&out);
            let cmd = header_command(&out.join(header));
            assert!(cmd.starts_with("armgen generate "), "{cmd}");
            std::fs::remove_dir_all(&out).unwrap();
            run_recorded(sb.path(), &cmd);
            assert!(
                snapshot(&out) == first,
                "{kind} from {name:?}: re-running {cmd:?} gave other files"
            );
            assert!(!sb.path().join("pwned").exists(), "{cmd:?} ran a command");
        }
    }
}

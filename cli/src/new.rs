//! `armgen new NAME`: a commented starter description (a 3-link arm) that `armgen check` accepts.

use crate::Failure;
use armgen_gen::write::{write_all, OutFile};
use std::path::{Path, PathBuf};

/// The starter description; `{{name}}` and `{{file}}` are filled in.
const STARTER: &str = include_str!("starter.toml");

/// Rust keywords (strict and reserved, 2021 edition): not usable as a module name.
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen", "union", "core",
    "std", "alloc", "armgen",
];

/// Why `name` cannot name an arm, if it cannot.
pub fn invalid_name(name: &str) -> Option<String> {
    let first = name.chars().next();
    if name.is_empty() {
        Some("the arm name is empty".into())
    } else if name.len() > 64 {
        Some(format!(
            "the arm name is {} bytes long, at most 64 are allowed",
            name.len()
        ))
    } else if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_'))
    {
        Some(format!(
            "the arm name `{name}` contains `{c}`: it must be a snake-case Rust identifier (lower-case letters, digits, `_`)"
        ))
    } else if first.is_some_and(|c| c.is_ascii_digit()) {
        Some(format!("the arm name `{name}` starts with a digit"))
    } else if name.chars().all(|c| c == '_') {
        Some(format!("the arm name `{name}` has no letter"))
    } else if KEYWORDS.contains(&name) {
        Some(format!(
            "the arm name `{name}` is a Rust keyword or a reserved crate name"
        ))
    } else {
        None
    }
}

/// The starter text for arm `name` written to `file`.
pub fn starter(name: &str, file: &str) -> String {
    STARTER.replace("{{name}}", name).replace("{{file}}", file)
}

/// Writes the starter description.
pub fn run(name: &str, out: Option<&Path>) -> Result<(), Failure> {
    if let Some(why) = invalid_name(name) {
        return Err(Failure::arg(
            "NAME",
            why,
            "use a name like `my_arm` (snake case, starting with a letter)",
        ));
    }
    let path: PathBuf =
        out.map_or_else(|| PathBuf::from(format!("{name}.toml")), Path::to_path_buf);
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        return Err(Failure::arg(
            "--out",
            format!(
                "`{}` does not end in `.toml`, so `armgen check` would not read it as a description",
                path.display()
            ),
            format!("write e.g. `-o {name}.toml`"),
        ));
    }
    if std::fs::symlink_metadata(&path).is_ok() {
        return Err(Failure::arg(
            "--out",
            format!(
                "`{}` already exists; `armgen new` never overwrites a file",
                path.display()
            ),
            "choose another file with `-o`, or move the existing one away",
        ));
    }
    let (dir, file_name) = match (path.parent(), path.file_name()) {
        (Some(d), Some(f)) => (
            if d.as_os_str().is_empty() {
                Path::new(".")
            } else {
                d
            },
            PathBuf::from(f),
        ),
        _ => {
            return Err(Failure::arg(
                "--out",
                format!("`{}` is not a file name", path.display()),
                format!("write e.g. `-o {name}.toml`"),
            ))
        }
    };
    if let Some(file) = dir
        .ancestors()
        .filter(|p| !p.as_os_str().is_empty())
        .find(|p| std::fs::metadata(p).is_ok_and(|m| !m.is_dir()))
    {
        return Err(Failure::arg(
            "--out",
            format!(
                "`{}` is under `{}`, which is a file, not a directory",
                path.display(),
                file.display()
            ),
            "give `-o` a path in a directory (missing directories are created)",
        ));
    }
    let text = starter(name, &path.display().to_string());
    // The starter must be valid as written (its own test checks it too).
    if let Err(d) = armgen_gen::describe::parse_toml(&path.display().to_string(), &text) {
        return Err(Failure::Other(format!(
            "the starter description is invalid (a bug): {d}"
        )));
    }
    write_all(
        dir,
        &[OutFile {
            path: file_name,
            contents: text,
        }],
    )
    .map_err(|e| Failure::Other(format!("cannot write `{}`: {e}", path.display())))?;
    println!(
        "wrote {}: a commented 3-link starter arm `{name}`\nnext: armgen check {}",
        path.display(),
        path.display()
    );
    Ok(())
}

//! The generation pipeline as a pure function: description → the files of its module.

use crate::model::Arm;
use crate::write::OutFile;
use crate::{controllers, dynamics, emit};

/// Everything generated for one arm, plus what the CLI reports about it.
pub struct Generated {
    /// The files, relative to the output directory: `mod.rs`, `dynamics.rs` and
    /// `controllers/*.rs`.
    pub files: Vec<OutFile>,
    /// The symbolic dynamics (kept for evaluation, bounds and reports).
    pub dynamics: dynamics::Dynamics,
}

/// The command that regenerates `source` into `out_dir`, as quoted in generated headers (see
/// [`generate_command`]; no controllers, gains or `--module`).
pub fn command(source: &str, out_dir: &str) -> String {
    generate_command(source, out_dir, None, None, false)
}

/// The whole `armgen generate` command line, every argument that changes the output included,
/// each word quoted by [`shell_quote`]: re-running it reproduces the output, and the result has
/// no line break, control character or backtick, so it can go into a comment, a TOML comment,
/// a Markdown code span or a Rust doc comment without escaping.
pub fn generate_command(
    source: &str,
    out_dir: &str,
    controllers: Option<&[String]>,
    gains: Option<&str>,
    module: bool,
) -> String {
    let mut words = vec!["armgen", "generate", source, "-o", out_dir];
    let joined = controllers.map(|c| c.join(","));
    if let Some(c) = &joined {
        words.extend(["--controllers", c]);
    }
    if let Some(g) = gains {
        words.extend(["--gains", g]);
    }
    if module {
        words.push("--module");
    }
    command_line(&words)
}

/// `words` as one shell command line, each quoted by [`shell_quote`].
pub fn command_line(words: &[&str]) -> String {
    words
        .iter()
        .map(|w| shell_quote(w))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Characters that a word may hold unquoted: they mean nothing to a POSIX shell, to Markdown
/// inside a code span, or to a Rust or TOML comment.
fn plain(c: char) -> bool {
    c.is_ascii_alphanumeric() || "_-./,:=@%+^".contains(c)
}

/// Characters that change how text is read without being seen: control characters (C0, DEL,
/// C1), line and paragraph separators, the bidirectional controls that rustc refuses in
/// comments, and the byte-order mark.
fn invisible(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{2028}' | '\u{2029}' | '\u{200e}' | '\u{200f}' | '\u{061c}' | '\u{feff}'
        )
        || ('\u{202a}'..='\u{202e}').contains(&c)
        || ('\u{2066}'..='\u{2069}').contains(&c)
}

/// Characters a quoted word writes as an escape: the [invisible] ones, the quote and backslash,
/// and those that would end a Markdown code span or table cell.
fn needs_escape(c: char) -> bool {
    invisible(c) || matches!(c, '`' | '|' | '\'' | '\\')
}

/// One shell word for `arg`, as bash, zsh and POSIX.1-2024 `sh` read it back:
///
/// * unchanged if every character is [plain](self) (`generated/src/two_link/arm.toml`);
/// * in single quotes if it has only other printable characters (`'my arm.toml'`);
/// * else in ANSI-C quotes, `$'…'`, with every character of `needs_escape` written as `\n`,
///   `\t`, `\r`, `\'`, `\\`, `\xHH` or `\uHHHH` (`$'a\npub fn pwned() {} //x.toml'`).
///
/// The result never holds a line break, a control character or a backtick.
pub fn shell_quote(arg: &str) -> String {
    if !arg.is_empty() && arg.chars().all(plain) {
        return arg.to_string();
    }
    if !arg.chars().any(needs_escape) {
        return format!("'{arg}'");
    }
    let mut s = String::from("$'");
    for c in arg.chars() {
        match c {
            '\n' => s.push_str("\\n"),
            '\t' => s.push_str("\\t"),
            '\r' => s.push_str("\\r"),
            '\'' => s.push_str("\\'"),
            '\\' => s.push_str("\\\\"),
            c if needs_escape(c) && (c as u32) < 0x80 => {
                s.push_str(&format!("\\x{:02x}", c as u32));
            }
            c if needs_escape(c) => s.push_str(&format!("\\u{:04x}", c as u32)),
            c => s.push(c),
        }
    }
    s.push('\'');
    s
}

/// `text` with every invisible character (see `invisible`) written as a Rust-style escape (`\n`, `\u{202e}`),
/// for free text (a description line) placed in a comment of generated code: nothing in it can
/// end the comment, and rustc's lint against bidirectional controls cannot fire.
pub fn comment_safe(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\t' => s.push(c),
            '\n' | '\r' => s.extend(c.escape_default()),
            c if invisible(c) => s.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => s.push(c),
        }
    }
    s
}
/// Generates the module files for an arm. `command` is written into every header.
pub fn generate(arm: &Arm, command: &str) -> Generated {
    let d = dynamics::derive(arm);
    let dynamics_rs = emit::arm_module(arm, &d, command);
    let mod_rs = format!(
        "// Generated by `{command}`, do not edit.\n\
         //! The arm `{name}`: generated dynamics (see `dynamics`) and controllers (see `controllers`).\n\n\
         #[rustfmt::skip]\n\
         pub mod dynamics;\n\
         pub use dynamics::*;\n\n\
         #[rustfmt::skip]\n\
         pub mod controllers;\n",
        name = arm.name
    );
    let mut files = vec![
        OutFile {
            path: "mod.rs".into(),
            contents: mod_rs,
        },
        OutFile {
            path: "dynamics.rs".into(),
            contents: dynamics_rs,
        },
    ];
    files.extend(controllers::controller_files(arm, command));
    Generated { files, dynamics: d }
}

//! Diagnostics: one error with its location (file, line, column or URDF element), what is wrong
//! and what would be right. Every stage that reads user input returns these; the CLI renders them
//! with a source snippet, the macros turn them into `compile_error!`.

use std::fmt;

/// A 1-based line and column in a source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub struct Location {
    /// 1-based line.
    pub line: usize,
    /// 1-based column (in characters).
    pub column: usize,
}

/// One user-facing error.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Diagnostic {
    /// The file as the user named it.
    pub file: String,
    /// Where in the file, if known.
    pub location: Option<Location>,
    /// Byte range in the file of the offending text, if known (for snippets and spans).
    pub span: Option<(usize, usize)>,
    /// What is wrong: lower-case, names in backticks.
    pub message: String,
    /// What would be right.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic at a byte offset range of `source`.
    pub fn at(
        file: &str,
        source: &str,
        span: (usize, usize),
        message: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic {
            file: file.to_string(),
            location: Some(location_of(source, span.0)),
            span: Some(span),
            message: message.into(),
            help: None,
        }
    }

    /// A diagnostic without a position inside the file.
    pub fn file(file: &str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            file: file.to_string(),
            location: None,
            span: None,
            message: message.into(),
            help: None,
        }
    }

    /// Adds the hint of what would be right.
    pub fn help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Renders in the ecosystem's style, with a snippet of the offending line when `source` is given.
    pub fn render(&self, source: Option<&str>) -> String {
        self.render_as("error", source)
    }

    /// [`render`](Self::render), headed `warning:` instead of `error:`.
    pub fn render_warning(&self, source: Option<&str>) -> String {
        self.render_as("warning", source)
    }

    fn render_as(&self, severity: &str, source: Option<&str>) -> String {
        let mut out = format!("{severity}: {}\n", self.message);
        match self.location {
            Some(loc) => out.push_str(&format!(
                "  --> {}:{}:{}\n",
                self.file, loc.line, loc.column
            )),
            None => out.push_str(&format!("  --> {}\n", self.file)),
        }
        if let (Some(src), Some(loc)) = (source, self.location) {
            if let Some(text) = src.lines().nth(loc.line - 1) {
                let gutter = loc.line.to_string().len();
                let width = self
                    .span
                    .map(|(a, b)| {
                        src.get(a..b.max(a))
                            .map_or(1, |s| s.lines().next().unwrap_or("").chars().count())
                    })
                    .unwrap_or(1)
                    .max(1);
                out.push_str(&format!("{:gutter$} |\n", ""));
                out.push_str(&format!("{} | {}\n", loc.line, text));
                out.push_str(&format!(
                    "{:gutter$} | {}{}\n",
                    "",
                    " ".repeat(loc.column - 1),
                    "^".repeat(width)
                ));
            }
        }
        if let Some(help) = &self.help {
            out.push_str(&format!("  = help: {help}\n"));
        }
        out
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Some(loc) => write!(
                f,
                "{}:{}:{}: {}",
                self.file, loc.line, loc.column, self.message
            )?,
            None => write!(f, "{}: {}", self.file, self.message)?,
        }
        if let Some(help) = &self.help {
            write!(f, " (help: {help})")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostic {}

/// Line and column (1-based, in characters) of a byte offset.
pub fn location_of(source: &str, offset: usize) -> Location {
    let offset = offset.min(source.len());
    let before = &source[..source.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Location { line, column }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_count_characters() {
        let src = "a = 1\nbé = [2, x]\n";
        let off = src.find('x').unwrap();
        assert_eq!(
            location_of(src, off),
            Location {
                line: 2,
                column: 10
            }
        );
        let d = Diagnostic::at("arm.toml", src, (off, off + 1), "bad `x`").help("write a number");
        let r = d.render(Some(src));
        assert!(r.contains("arm.toml:2:10"), "{r}");
        assert!(r.contains("         ^"), "{r}");
        assert_eq!(
            d.to_string(),
            "arm.toml:2:10: bad `x` (help: write a number)"
        );
    }
}

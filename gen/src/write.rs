//! The one place that writes files: atomically (write a sibling temporary, then rename), and only
//! when the contents changed, so cargo does not rebuild needlessly and a failed run leaves the
//! old files intact.

use std::io;
use std::path::{Path, PathBuf};

/// One file to write, relative to an output directory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutFile {
    /// Path relative to the output directory (no `..`, not absolute).
    pub path: PathBuf,
    /// Full contents.
    pub contents: String,
}

/// Whether a relative path stays inside its directory (no root, no `..`).
pub fn is_contained(path: &Path) -> bool {
    path.components()
        .all(|c| matches!(c, std::path::Component::Normal(_)))
}

/// Writes every file under `dir` (creating directories), skipping files whose contents are
/// already equal. All contents are checked before anything is written. Returns the paths written.
pub fn write_all(dir: &Path, files: &[OutFile]) -> io::Result<Vec<PathBuf>> {
    if let Some(bad) = files.iter().find(|f| !is_contained(&f.path)) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "refusing to write `{}` outside the output directory",
                bad.path.display()
            ),
        ));
    }
    let mut written = Vec::new();
    for f in files {
        let target = dir.join(&f.path);
        if std::fs::read_to_string(&target).is_ok_and(|old| old == f.contents) {
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = target.with_file_name(format!(".{name}.armgen-tmp"));
        std::fs::write(&tmp, &f.contents)?;
        if let Err(e) = std::fs::rename(&tmp, &target) {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        written.push(target);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_only_changes_and_stays_inside() {
        let dir = std::env::temp_dir().join(format!("armgen-write-{}", std::process::id()));
        let f = |p: &str, c: &str| OutFile {
            path: p.into(),
            contents: c.into(),
        };
        assert_eq!(write_all(&dir, &[f("a/b.rs", "x")]).unwrap().len(), 1);
        assert_eq!(write_all(&dir, &[f("a/b.rs", "x")]).unwrap().len(), 0);
        assert_eq!(std::fs::read_to_string(dir.join("a/b.rs")).unwrap(), "x");
        assert!(write_all(&dir, &[f("../evil.rs", "x")]).is_err());
        assert!(write_all(&dir, &[f("/etc/evil.rs", "x")]).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

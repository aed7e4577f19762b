//! The one place that writes files, all or nothing: every changed file is first written to a
//! sibling temporary `.<name>.armgen-tmp` (created with `create_new`, so a planted file or
//! symbolic link at that name is never followed), and only when every temporary is complete are
//! they renamed over their targets. Files whose contents are unchanged are not touched, so cargo
//! does not rebuild needlessly. A failed run removes the temporaries it created and leaves the
//! existing files exactly as they were (a rename that fails midway, which needs the directory to
//! change under us, is rolled back by restoring the old contents; directories created for new
//! files may remain, empty).

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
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

/// An I/O error that names the path it happened on.
fn at(path: &Path, e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("`{}`: {e}", path.display()))
}

/// One file that will change.
struct Planned<'a> {
    target: PathBuf,
    tmp: PathBuf,
    contents: &'a str,
    /// The current contents (`None`: the file does not exist yet), for rolling back.
    old: Option<String>,
}

fn temp_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.armgen-tmp"))
}

/// Creates `tmp` afresh (removing a stale file or symbolic link of that name first, never
/// following it) and writes `contents` to it. `created` is set as soon as the file exists.
fn write_temp(tmp: &Path, contents: &str, created: &mut bool) -> io::Result<()> {
    match fs::symlink_metadata(tmp) {
        Ok(m) if m.is_dir() => {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!(
                    "`{}`: the temporary path is a directory; remove it",
                    tmp.display()
                ),
            ))
        }
        Ok(_) => fs::remove_file(tmp).map_err(|e| at(tmp, e))?,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(at(tmp, e)),
    }
    // `create_new` is O_CREAT | O_EXCL: it fails on any existing entry, symbolic links included.
    let mut f = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(tmp)
        .map_err(|e| at(tmp, e))?;
    *created = true;
    f.write_all(contents.as_bytes()).map_err(|e| at(tmp, e))?;
    f.flush().map_err(|e| at(tmp, e))
}

/// Writes every file under `dir` (creating directories), skipping files whose contents are
/// already equal; all or nothing (see the module documentation). Returns the paths written.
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
    // Plan: which targets change, and what they hold now. Nothing is written yet.
    let mut plan: Vec<Planned> = Vec::new();
    for f in files {
        let target = dir.join(&f.path);
        let old = match fs::symlink_metadata(&target) {
            Ok(m) if m.is_dir() => {
                return Err(io::Error::new(
                    io::ErrorKind::AlreadyExists,
                    format!("`{}` is a directory, not a file", target.display()),
                ))
            }
            Ok(m) if m.is_file() => Some(fs::read_to_string(&target).map_err(|e| at(&target, e))?),
            // A symbolic link (or other special file) is replaced by the rename, never followed.
            Ok(_) => None,
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(at(&target, e)),
        };
        if old.as_deref() == Some(f.contents.as_str()) {
            continue;
        }
        let tmp = temp_path(&target);
        plan.push(Planned {
            target,
            tmp,
            contents: &f.contents,
            old,
        });
    }
    // Phase 1: every temporary, complete.
    let mut temps: Vec<&Path> = Vec::new();
    for p in &plan {
        let mut created = false;
        let result = match p.target.parent() {
            Some(parent) => fs::create_dir_all(parent).map_err(|e| at(parent, e)),
            None => Ok(()),
        }
        .and_then(|()| write_temp(&p.tmp, p.contents, &mut created));
        if created {
            temps.push(&p.tmp);
        }
        if let Err(e) = result {
            for t in temps {
                let _ = fs::remove_file(t);
            }
            return Err(e);
        }
    }
    // Phase 2: rename them all over their targets.
    for (k, p) in plan.iter().enumerate() {
        if let Err(e) = fs::rename(&p.tmp, &p.target) {
            for q in plan.iter().skip(k) {
                let _ = fs::remove_file(&q.tmp);
            }
            for q in plan.iter().take(k) {
                restore(q);
            }
            return Err(at(&p.target, e));
        }
    }
    Ok(plan.into_iter().map(|p| p.target).collect())
}

/// Best effort: puts the old contents of an already renamed target back (or removes a file that
/// did not exist before).
fn restore(p: &Planned) {
    match &p.old {
        None => {
            let _ = fs::remove_file(&p.target);
        }
        Some(old) => {
            let mut created = false;
            if write_temp(&p.tmp, old, &mut created).is_ok()
                && fs::rename(&p.tmp, &p.target).is_ok()
            {
                return;
            }
            if created {
                let _ = fs::remove_file(&p.tmp);
            }
        }
    }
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

    #[test]
    fn a_stale_temporary_is_replaced_and_a_failed_run_creates_nothing() {
        let dir = std::env::temp_dir().join(format!("armgen-write-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join(".b.rs.armgen-tmp")).unwrap();
        std::fs::write(
            dir.join(".a.rs.armgen-tmp"),
            "stale, longer than the new contents",
        )
        .unwrap();
        let f = |p: &str, c: &str| OutFile {
            path: p.into(),
            contents: c.into(),
        };
        // `b.rs` cannot get its temporary: neither `a.rs` nor its temporary may remain.
        assert!(write_all(&dir, &[f("a.rs", "new"), f("b.rs", "new")]).is_err());
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, [".b.rs.armgen-tmp"]);
        std::fs::remove_dir(dir.join(".b.rs.armgen-tmp")).unwrap();
        std::fs::write(
            dir.join(".a.rs.armgen-tmp"),
            "stale, longer than the new contents",
        )
        .unwrap();
        assert_eq!(write_all(&dir, &[f("a.rs", "new")]).unwrap().len(), 1);
        assert_eq!(std::fs::read_to_string(dir.join("a.rs")).unwrap(), "new");
        assert!(!dir.join(".a.rs.armgen-tmp").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

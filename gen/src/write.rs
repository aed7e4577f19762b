//! The one place that writes files: a set of files switches from old to new as a whole, even
//! when the process is killed part-way, when another armgen writes the same directory at the
//! same moment, or when the disk fills up.
//!
//! A write ([`write_all`], or [`lock`] then [`DirLock::write_all`]) of files under `dir`:
//!
//! 1. **Lock.** `dir` is created if missing and locked (an exclusive `flock` on the directory
//!    itself, so no lock file is left behind): a second writer waits until the first is done.
//! 2. **Recover.** A journal `dir/.armgen-journal` left by a killed run is finished: a run that
//!    had committed is rolled forward (its remaining temporaries renamed over their targets), one
//!    that had not (or that was rolling back) is rolled back (its temporaries removed, the old
//!    files put back). Stale temporaries (`*.armgen-tmp`) in the directories about to be
//!    written are removed: under the lock no live writer owns them.
//! 3. **Plan.** Files whose contents are unchanged are skipped (cargo does not rebuild
//!    needlessly); nothing is written when nothing changes.
//! 4. **Prepare.** The journal is written (state `prepare`: every temporary and backup name),
//!    then every new file's contents go to a sibling temporary `.<name>.<pid>-<k>.armgen-tmp`
//!    (`create_new`, so a planted file or symbolic link is never followed), and every existing
//!    target gets a backup (a hard link, `.<name>.<pid>-<k>.old.armgen-tmp`); each is fsynced.
//! 5. **Commit.** The journal's state becomes `commit` (written to a temporary, fsynced, renamed).
//! 6. **Switch.** The temporaries are renamed over their targets and the directories fsynced.
//!    If a rename fails, the journal's state becomes `rollback` and the renamed targets get their
//!    backups back (new files are removed).
//! 7. **Clean.** Backups and the journal are removed.
//!
//! A failure before the commit leaves the old files as they were and removes what it wrote; a
//! failure while switching rolls back; a kill at any moment leaves a journal whose recovery (the
//! next write into `dir`) yields entirely the old or entirely the new set. Directories created for
//! new files may remain, empty.
//!
//! For tests, `ARMGEN_FAULT=<op>:<n>[:<errno>]` makes the `n`-th operation `op` of the process
//! fail (see [`fault`]).

use serde::{Deserialize, Serialize};
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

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

/// The journal's name inside the locked directory.
pub const JOURNAL: &str = ".armgen-journal";
/// How every temporary name ends; a file so named, under the lock, belongs to no live writer.
pub const TEMP_SUFFIX: &str = ".armgen-tmp";

/// Fault injection for tests: `ARMGEN_FAULT=<op>:<n>[:<errno>]` fails the `n`-th (1-based)
/// operation `op` of this process with `errno` (`ENOSPC`, the default, `EACCES` or `EIO`).
/// `op` is `write` (creating and writing a temporary, a backup or the journal), `fsync`,
/// `rename`, or `lock` (opening and locking the output directory). Without the variable nothing
/// changes; it only ever makes a write fail, so it cannot be used to write anything.
#[doc(hidden)]
pub mod fault {
    use std::io;
    use std::path::Path;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::OnceLock;

    /// The operations that can be made to fail.
    #[derive(Clone, Copy, PartialEq, Eq, Debug)]
    pub enum Op {
        /// Creating or writing a file.
        Write,
        /// `fsync` of a file or directory.
        Fsync,
        /// A rename.
        Rename,
        /// Opening and locking the output directory.
        Lock,
    }

    struct Plan {
        op: Op,
        n: usize,
        errno: i32,
    }

    fn plan() -> Option<&'static Plan> {
        static PLAN: OnceLock<Option<Plan>> = OnceLock::new();
        PLAN.get_or_init(|| {
            let v = std::env::var("ARMGEN_FAULT").ok()?;
            let mut it = v.split(':');
            let op = match it.next()? {
                "write" => Op::Write,
                "fsync" => Op::Fsync,
                "rename" => Op::Rename,
                "lock" => Op::Lock,
                _ => return None,
            };
            let n = it.next()?.parse().ok()?;
            // The same numbers on Linux and macOS.
            let errno = match it.next().unwrap_or("ENOSPC") {
                "EACCES" => 13,
                "EIO" => 5,
                _ => 28,
            };
            Some(Plan { op, n, errno })
        })
        .as_ref()
    }

    /// `ARMGEN_FAULT_DELAY_MS`: a pause before every write, fsync and rename, so that a test
    /// can kill the process while it switches files.
    fn delay() -> Option<std::time::Duration> {
        static DELAY: OnceLock<Option<std::time::Duration>> = OnceLock::new();
        *DELAY.get_or_init(|| {
            let ms: u64 = std::env::var("ARMGEN_FAULT_DELAY_MS").ok()?.parse().ok()?;
            Some(std::time::Duration::from_millis(ms))
        })
    }

    /// Counts one `op` on `path`; the planned one fails (with the path in its message).
    pub(crate) fn check(op: Op, path: &Path) -> io::Result<()> {
        static COUNT: [AtomicUsize; 4] = [const { AtomicUsize::new(0) }; 4];
        if let (Some(d), false) = (delay(), op == Op::Lock) {
            std::thread::sleep(d);
        }
        let Some(p) = plan() else { return Ok(()) };
        if p.op != op {
            return Ok(());
        }
        let k = COUNT[op as usize].fetch_add(1, Ordering::Relaxed) + 1;
        if k == p.n {
            let e = io::Error::from_raw_os_error(p.errno);
            return Err(super::at(path, e));
        }
        Ok(())
    }
}

use fault::{check, Op};

/// Set by [`interrupt`]: a write not yet switching stops and removes what it wrote.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// Held while a set of files is written or recovered.
static WRITING: Mutex<()> = Mutex::new(());

fn writing() -> MutexGuard<'static, ()> {
    WRITING.lock().unwrap_or_else(PoisonError::into_inner)
}

/// For a signal handler (SIGINT): stops the writes of this process. A write still preparing
/// stops and removes its temporaries; one already switching finishes (milliseconds). Returns
/// once no write is under way; while the guard is held none starts, so the caller can exit.
pub fn interrupt() -> MutexGuard<'static, ()> {
    INTERRUPTED.store(true, Ordering::SeqCst);
    writing()
}

fn interrupted() -> io::Result<()> {
    if INTERRUPTED.load(Ordering::SeqCst) {
        return Err(io::Error::new(io::ErrorKind::Interrupted, "interrupted"));
    }
    Ok(())
}

fn rename(from: &Path, to: &Path) -> io::Result<()> {
    check(Op::Rename, to)?;
    fs::rename(from, to).map_err(|e| at(to, e))
}

fn fsync_file(f: &File, path: &Path) -> io::Result<()> {
    check(Op::Fsync, path)?;
    f.sync_all().map_err(|e| at(path, e))
}

fn fsync_dir(dir: &Path) -> io::Result<()> {
    check(Op::Fsync, dir)?;
    File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(|e| at(dir, e))
}

/// Creates `path` (never following or reusing an existing entry) with `contents`, fsynced.
/// `created` is set as soon as the file exists.
fn write_new(path: &Path, contents: &[u8], created: &mut bool) -> io::Result<()> {
    check(Op::Write, path)?;
    // `create_new` is O_CREAT | O_EXCL: it fails on any existing entry, symbolic links included.
    let mut f = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(|e| at(path, e))?;
    *created = true;
    f.write_all(contents).map_err(|e| at(path, e))?;
    fsync_file(&f, path)
}

/// Removes `path` if it is there (a missing file is no error).
fn remove(path: &Path) -> io::Result<()> {
    match fs::remove_file(path) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(at(path, e)),
        _ => Ok(()),
    }
}

/// One file of a write, as the journal records it (paths relative to the locked directory).
#[derive(Serialize, Deserialize, Clone, Debug)]
struct Entry {
    target: PathBuf,
    tmp: PathBuf,
    /// The hard link to the old file (`None`: there was none).
    backup: Option<PathBuf>,
}

#[derive(Serialize, Deserialize, Clone, Copy, PartialEq, Eq, Debug)]
#[serde(rename_all = "lowercase")]
enum State {
    /// Temporaries being written: the old files are intact; recovery removes the temporaries.
    Prepare,
    /// Every temporary complete: recovery renames the remaining ones over their targets.
    Commit,
    /// A switch failed: recovery puts the backups back.
    Rollback,
}

#[derive(Serialize, Deserialize, Debug)]
struct Journal {
    state: State,
    entries: Vec<Entry>,
}

/// An exclusive lock on an output directory, held until dropped. Only one armgen process writes
/// into a directory at a time; what it reads there under the lock (an index rebuilt from the
/// reports on disk) is what it writes over.
pub struct DirLock {
    dir: PathBuf,
    _file: File,
}

/// Creates `dir` if missing, locks it (waiting for another writer to finish) and recovers what a
/// killed writer left (see the module documentation). An error here means the output directory
/// is unusable and nothing was written into it.
pub fn lock(dir: &Path) -> io::Result<DirLock> {
    check(Op::Lock, dir)?;
    fs::create_dir_all(dir).map_err(|e| at(dir, e))?;
    let file = File::open(dir).map_err(|e| at(dir, e))?;
    #[cfg(unix)]
    rustix::fs::flock(&file, rustix::fs::FlockOperation::LockExclusive)
        .map_err(|e| at(dir, e.into()))?;
    let l = DirLock {
        dir: dir.to_path_buf(),
        _file: file,
    };
    let _w = writing();
    interrupted()?;
    l.recover()?;
    Ok(l)
}

/// Writes every file under `dir` (creating directories), skipping files whose contents are
/// already equal; all or nothing (see the module documentation). Returns the paths written.
pub fn write_all(dir: &Path, files: &[OutFile]) -> io::Result<Vec<PathBuf>> {
    lock(dir)?.write_all(files)
}

impl DirLock {
    /// The locked directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn journal_path(&self) -> PathBuf {
        self.dir.join(JOURNAL)
    }

    /// Writes the journal atomically (a temporary, fsynced, renamed, the directory fsynced).
    fn set_journal(&self, j: &Journal) -> io::Result<()> {
        let path = self.journal_path();
        let tmp = self
            .dir
            .join(format!("{JOURNAL}.{}{TEMP_SUFFIX}", std::process::id()));
        remove(&tmp)?;
        let text = serde_json::to_vec(j).map_err(io::Error::other)?;
        let mut created = false;
        let r = write_new(&tmp, &text, &mut created)
            .and_then(|()| rename(&tmp, &path))
            .and_then(|()| fsync_dir(&self.dir));
        if r.is_err() && created {
            let _ = fs::remove_file(&tmp);
        }
        r
    }

    fn clear_journal(&self) -> io::Result<()> {
        remove(&self.journal_path())?;
        fsync_dir(&self.dir)
    }

    /// Finishes the write a killed process left (its journal), then forgets the journal.
    fn recover(&self) -> io::Result<()> {
        // A journal's own temporary, from a writer killed while writing it.
        if let Ok(list) = fs::read_dir(&self.dir) {
            for entry in list.flatten() {
                let name = entry.file_name().to_string_lossy().into_owned();
                if name.starts_with(&format!("{JOURNAL}.")) && name.ends_with(TEMP_SUFFIX) {
                    remove(&entry.path())?;
                }
            }
        }
        let path = self.journal_path();
        let text = match fs::read(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(at(&path, e)),
        };
        // The journal is renamed into place whole, so a torn one is not ours: refuse it.
        let j: Journal = serde_json::from_slice(&text).map_err(|e| {
            at(
                &path,
                io::Error::new(io::ErrorKind::InvalidData, format!("{e}; remove it")),
            )
        })?;
        if j.entries.iter().any(|e| {
            !is_contained(&e.target)
                || !is_contained(&e.tmp)
                || e.backup.as_deref().is_some_and(|b| !is_contained(b))
        }) {
            return Err(at(
                &path,
                io::Error::new(
                    io::ErrorKind::InvalidData,
                    "names a path outside the directory; remove it",
                ),
            ));
        }
        match j.state {
            State::Prepare => {
                for e in &j.entries {
                    remove(&self.dir.join(&e.tmp))?;
                    if let Some(b) = &e.backup {
                        remove(&self.dir.join(b))?;
                    }
                }
            }
            State::Commit => self.roll_forward(&j.entries)?,
            State::Rollback => self.roll_back(&j.entries)?,
        }
        self.clear_journal()
    }

    /// Renames every remaining temporary over its target, then removes the backups.
    fn roll_forward(&self, entries: &[Entry]) -> io::Result<()> {
        for e in entries {
            let tmp = self.dir.join(&e.tmp);
            if tmp.exists() {
                rename(&tmp, &self.dir.join(&e.target))?;
            }
        }
        self.sync_parents(entries)?;
        for e in entries {
            if let Some(b) = &e.backup {
                remove(&self.dir.join(b))?;
            }
        }
        Ok(())
    }

    /// Puts every target back as it was: an unrenamed temporary is removed, a renamed target
    /// gets its backup back, a new file is removed.
    fn roll_back(&self, entries: &[Entry]) -> io::Result<()> {
        for e in entries {
            let tmp = self.dir.join(&e.tmp);
            let target = self.dir.join(&e.target);
            if tmp.exists() {
                remove(&tmp)?;
                if let Some(b) = &e.backup {
                    remove(&self.dir.join(b))?;
                }
            } else if let Some(b) = &e.backup {
                let b = self.dir.join(b);
                if b.exists() {
                    rename(&b, &target)?;
                }
            } else {
                remove(&target)?;
            }
        }
        self.sync_parents(entries)
    }

    fn sync_parents(&self, entries: &[Entry]) -> io::Result<()> {
        let mut dirs: Vec<PathBuf> = entries
            .iter()
            .filter_map(|e| self.dir.join(&e.target).parent().map(Path::to_path_buf))
            .collect();
        dirs.sort();
        dirs.dedup();
        for d in dirs {
            if d.exists() {
                fsync_dir(&d)?;
            }
        }
        Ok(())
    }

    /// Writes every file under the locked directory, skipping files whose contents are already
    /// equal; all or nothing (see the module documentation). Returns the paths written.
    pub fn write_all(&self, files: &[OutFile]) -> io::Result<Vec<PathBuf>> {
        let dir = &self.dir;
        if let Some(bad) = files.iter().find(|f| !is_contained(&f.path)) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "refusing to write `{}` outside the output directory",
                    bad.path.display()
                ),
            ));
        }
        // Plan: which targets change. Nothing is written yet.
        let mut plan: Vec<(Entry, &OutFile)> = Vec::new();
        for (k, f) in files.iter().enumerate() {
            let target = dir.join(&f.path);
            let exists = match fs::symlink_metadata(&target) {
                Ok(m) if m.is_dir() => {
                    return Err(io::Error::new(
                        io::ErrorKind::AlreadyExists,
                        format!("`{}` is a directory, not a file", target.display()),
                    ))
                }
                Ok(m) if m.is_file() => {
                    if fs::read(&target).map_err(|e| at(&target, e))? == f.contents.as_bytes() {
                        continue;
                    }
                    true
                }
                // A symbolic link (or other special file) is replaced by the rename, never
                // followed; it gets no backup.
                Ok(_) => false,
                Err(e) if e.kind() == io::ErrorKind::NotFound => false,
                Err(e) => return Err(at(&target, e)),
            };
            let name = f
                .path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let id = format!("{}-{k}", std::process::id());
            let sibling = |s: String| f.path.with_file_name(s);
            plan.push((
                Entry {
                    target: f.path.clone(),
                    tmp: sibling(format!(".{name}.{id}{TEMP_SUFFIX}")),
                    backup: exists.then(|| sibling(format!(".{name}.{id}.old{TEMP_SUFFIX}"))),
                },
                f,
            ));
        }
        if plan.is_empty() {
            return Ok(Vec::new());
        }
        let _w = writing();
        interrupted()?;
        let entries: Vec<Entry> = plan.iter().map(|(e, _)| e.clone()).collect();
        self.remove_stale_temporaries(&entries)?;
        if let Err(e) = self.set_journal(&Journal {
            state: State::Prepare,
            entries: entries.clone(),
        }) {
            // Renamed into place but not made durable, perhaps: forget it (or the next run does).
            let _ = self.recover();
            return Err(e);
        }
        // Before the switch, a failure removes what was written: the targets are untouched.
        let discard = || {
            let cleaned = entries.iter().all(|e| {
                remove(&dir.join(&e.tmp)).is_ok()
                    && e.backup
                        .as_ref()
                        .is_none_or(|b| remove(&dir.join(b)).is_ok())
            });
            if cleaned {
                // (If this fails, the journal left makes the next run finish the same way.)
                let _ = self.clear_journal();
            }
        };
        if let Err(e) = self.prepare(&plan) {
            discard();
            return Err(e);
        }
        // If the `commit` journal is not durable, it is removed with the temporaries: whatever
        // it says, no target has been touched.
        if let Err(e) = self.set_journal(&Journal {
            state: State::Commit,
            entries: entries.clone(),
        }) {
            discard();
            return Err(e);
        }
        // Switch: every rename, then the directories fsynced. Any failure goes back to the old
        // set, saying so in the journal first, so that a kill during the roll-back is finished
        // the same way (if even that journal cannot be written, the `commit` one makes the next
        // run finish the new set instead).
        let switched = plan
            .iter()
            .try_for_each(|(e, _)| rename(&dir.join(&e.tmp), &dir.join(&e.target)))
            .and_then(|()| self.sync_parents(&entries));
        if let Err(err) = switched {
            if self
                .set_journal(&Journal {
                    state: State::Rollback,
                    entries: entries.clone(),
                })
                .is_ok()
                && self.roll_back(&entries).is_ok()
            {
                let _ = self.clear_journal();
            }
            return Err(err);
        }
        // Switched and durable: drop the backups and the journal. A failure here leaves only
        // leftovers that the next run's recovery removes (the `commit` journal rolls forward,
        // which changes nothing any more).
        for e in &entries {
            if let Some(b) = &e.backup {
                let _ = remove(&dir.join(b));
            }
        }
        let _ = self.clear_journal();
        Ok(plan.into_iter().map(|(e, _)| dir.join(e.target)).collect())
    }

    /// Phase "prepare": the temporaries with the new contents and the backups of the old files.
    fn prepare(&self, plan: &[(Entry, &OutFile)]) -> io::Result<()> {
        for (e, f) in plan {
            interrupted()?;
            let target = self.dir.join(&e.target);
            if let Some(parent) = target.parent() {
                fs::create_dir_all(parent).map_err(|err| at(parent, err))?;
            }
            let mut created = false;
            write_new(&self.dir.join(&e.tmp), f.contents.as_bytes(), &mut created)?;
            if let Some(b) = &e.backup {
                let b = self.dir.join(b);
                check(Op::Write, &b)?;
                fs::hard_link(&target, &b).map_err(|err| at(&b, err))?;
            }
        }
        Ok(())
    }

    /// Removes temporaries (`*.armgen-tmp`) that killed writers left in the directories about
    /// to be written: under the lock, no live writer owns one. A directory of that name is
    /// refused (it is not ours to remove).
    fn remove_stale_temporaries(&self, entries: &[Entry]) -> io::Result<()> {
        let mut dirs: Vec<PathBuf> = entries
            .iter()
            .filter_map(|e| self.dir.join(&e.target).parent().map(Path::to_path_buf))
            .collect();
        dirs.sort();
        dirs.dedup();
        for d in dirs {
            let Ok(list) = fs::read_dir(&d) else { continue };
            for entry in list.flatten() {
                let name = entry.file_name();
                if !name.to_string_lossy().ends_with(TEMP_SUFFIX) {
                    continue;
                }
                let p = entry.path();
                match fs::symlink_metadata(&p) {
                    Ok(m) if m.is_dir() => {
                        return Err(io::Error::new(
                            io::ErrorKind::AlreadyExists,
                            format!(
                                "`{}`: a directory with a temporary file's name; remove it",
                                p.display()
                            ),
                        ))
                    }
                    Ok(_) => remove(&p)?,
                    Err(_) => {}
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(p: &str, c: &str) -> OutFile {
        OutFile {
            path: p.into(),
            contents: c.into(),
        }
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut left: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        left
    }

    #[test]
    fn writes_only_changes_and_stays_inside() {
        let dir = std::env::temp_dir().join(format!("armgen-write-{}", std::process::id()));
        assert_eq!(write_all(&dir, &[f("a/b.rs", "x")]).unwrap().len(), 1);
        assert_eq!(write_all(&dir, &[f("a/b.rs", "x")]).unwrap().len(), 0);
        assert_eq!(std::fs::read_to_string(dir.join("a/b.rs")).unwrap(), "x");
        assert!(write_all(&dir, &[f("../evil.rs", "x")]).is_err());
        assert!(write_all(&dir, &[f("/etc/evil.rs", "x")]).is_err());
        assert_eq!(listing(&dir), ["a"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn stale_temporaries_are_removed_and_a_directory_of_that_name_refused() {
        let dir = std::env::temp_dir().join(format!("armgen-write-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join(".b.rs.1-0.armgen-tmp")).unwrap();
        std::fs::write(dir.join(".a.rs.7-0.armgen-tmp"), "stale").unwrap();
        // A directory named like a temporary is not removed: the write is refused, nothing made.
        assert!(write_all(&dir, &[f("a.rs", "new"), f("b.rs", "new")]).is_err());
        // (The stale file may or may not be gone: that depends on the directory's order.)
        assert!(!dir.join("a.rs").exists() && !dir.join("b.rs").exists());
        assert!(!dir.join(JOURNAL).exists());
        std::fs::remove_dir(dir.join(".b.rs.1-0.armgen-tmp")).unwrap();
        std::fs::write(dir.join(".a.rs.7-0.armgen-tmp"), "stale").unwrap();
        assert_eq!(write_all(&dir, &[f("a.rs", "new")]).unwrap().len(), 1);
        assert_eq!(std::fs::read_to_string(dir.join("a.rs")).unwrap(), "new");
        assert_eq!(listing(&dir), ["a.rs"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A journal left in each state is finished the way its state says.
    #[test]
    fn recovery_rolls_forward_after_commit_and_back_before() {
        let dir = std::env::temp_dir().join(format!("armgen-write-journal-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let entries = vec![
            Entry {
                target: "a.rs".into(),
                tmp: ".a.rs.9-0.armgen-tmp".into(),
                backup: Some(".a.rs.9-0.old.armgen-tmp".into()),
            },
            Entry {
                target: "b.rs".into(),
                tmp: ".b.rs.9-1.armgen-tmp".into(),
                backup: None,
            },
        ];
        for state in [State::Prepare, State::Commit, State::Rollback] {
            // `a.rs` was switched already (its backup holds "old"), `b.rs` (new) was not.
            std::fs::write(dir.join("a.rs"), "new a").unwrap();
            std::fs::write(dir.join(".a.rs.9-0.old.armgen-tmp"), "old a").unwrap();
            std::fs::write(dir.join(".b.rs.9-1.armgen-tmp"), "new b").unwrap();
            let _ = std::fs::remove_file(dir.join("b.rs"));
            let j = serde_json::to_string(&Journal {
                state,
                entries: entries.clone(),
            })
            .unwrap();
            std::fs::write(dir.join(JOURNAL), j).unwrap();
            drop(lock(&dir).unwrap());
            let a = std::fs::read_to_string(dir.join("a.rs")).unwrap();
            let b = std::fs::read_to_string(dir.join("b.rs")).ok();
            match state {
                State::Commit => assert_eq!((a.as_str(), b.as_deref()), ("new a", Some("new b"))),
                State::Rollback => assert_eq!((a.as_str(), b.as_deref()), ("old a", None)),
                // Before the commit no target was switched; this journal is a made-up case
                // where the temporaries go and the targets stay.
                State::Prepare => assert_eq!((a.as_str(), b.as_deref()), ("new a", None)),
            }
            let left = listing(&dir);
            assert!(
                left.iter().all(|n| n == "a.rs" || n == "b.rs"),
                "{state:?}: {left:?}"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

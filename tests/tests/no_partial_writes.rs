//! `armgen_gen::write::write_all` under failure: a run that fails midway must not leave temporary
//! files, truncated files, or (ideally) a mix of old and new files behind.
//!
//! Failures are provoked without permissions (the tests may run as root): a directory squats on
//! a target path or on the temporary path `.<name>.armgen-tmp` that `write_all` uses.

use armgen_gen::write::{write_all, OutFile};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("armgen-writes-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn file(path: &str, contents: &str) -> OutFile {
    OutFile {
        path: path.into(),
        contents: contents.into(),
    }
}

/// Regular files under `dir` (relative path → contents); directories as `None`.
fn tree(dir: &Path) -> BTreeMap<String, Option<String>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let meta = std::fs::symlink_metadata(&p).unwrap();
        out.insert(
            name,
            meta.is_file().then(|| std::fs::read_to_string(&p).unwrap()),
        );
    }
    out
}

fn temp_files(dir: &Path) -> Vec<String> {
    tree(dir)
        .into_keys()
        .filter(|k| k.ends_with(".armgen-tmp"))
        .collect()
}

/// The real output of a generator run: the two-link arm's `mod.rs` and `dynamics.rs`.
fn two_link_files(command: &str) -> Vec<OutFile> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/src/two_link/arm.toml");
    let (arm, _) = armgen_gen::describe::load(&path).unwrap_or_else(|d| panic!("{d}"));
    armgen_gen::generate::generate(&arm, command).files
}

/// The second file's target is an existing directory: the run fails. The error is reported, no
/// temporary file is left, the directory is untouched, and every file is either wholly old or
/// wholly new (never truncated); `a_failed_run_leaves_the_old_files_intact` checks all-or-nothing.
#[test]
fn failure_on_a_later_file_leaves_no_temporary_and_no_torn_file() {
    let t = TempDir::new("rename");
    let old = two_link_files("armgen generate old -o out");
    write_all(&t.0, &old).unwrap();
    std::fs::create_dir(t.0.join("extra.rs")).unwrap();
    std::fs::write(t.0.join("extra.rs/keep"), "keep").unwrap();
    let mut new = two_link_files("armgen generate new -o out");
    new.insert(1, file("extra.rs", "// new extra\n"));
    let err = write_all(&t.0, &new).expect_err("writing over a directory must fail");
    assert!(!err.to_string().is_empty());
    assert_eq!(
        temp_files(&t.0),
        Vec::<String>::new(),
        "temporary files left"
    );
    assert_eq!(
        std::fs::read_to_string(t.0.join("extra.rs/keep")).unwrap(),
        "keep"
    );
    for (o, n) in old
        .iter()
        .zip(new.iter().filter(|f| f.path != Path::new("extra.rs")))
    {
        let now = std::fs::read_to_string(t.0.join(&o.path)).unwrap();
        assert!(
            now == o.contents || now == n.contents,
            "{} is neither the old nor the new file",
            o.path.display()
        );
    }
}

/// The temporary path of `dynamics.rs` is blocked, so its write fails after the temporary of
/// `mod.rs` has been written. All or nothing: the old `mod.rs` must still be there, and no
/// temporary either.
#[test]
fn a_failed_run_leaves_the_old_files_intact() {
    let t = TempDir::new("mixed");
    let old = two_link_files("armgen generate old -o out");
    write_all(&t.0, &old).unwrap();
    let before = tree(&t.0);
    std::fs::create_dir(t.0.join(".dynamics.rs.armgen-tmp")).unwrap();
    let new = two_link_files("armgen generate new -o out");
    assert!(write_all(&t.0, &new).is_err());
    assert_eq!(
        temp_files(&t.0),
        vec![".dynamics.rs.armgen-tmp".to_string()]
    );
    std::fs::remove_dir(t.0.join(".dynamics.rs.armgen-tmp")).unwrap();
    assert!(
        before == tree(&t.0),
        "the old files were changed by a failed run"
    );
}

/// A file under a path whose parent is a regular file: `create_dir_all` fails before anything is
/// written for that file; files already handled stay complete.
#[test]
fn failure_creating_a_directory_writes_nothing_for_that_file() {
    let t = TempDir::new("parent");
    std::fs::write(t.0.join("sub"), "a file, not a directory").unwrap();
    let err = write_all(&t.0, &[file("sub/x.rs", "x")]).expect_err("parent is a file");
    assert!(!err.to_string().is_empty());
    let after = tree(&t.0);
    assert_eq!(after.len(), 1, "{after:?}");
    assert_eq!(after["sub"].as_deref(), Some("a file, not a directory"));
}

/// A symbolic link planted at the temporary path must not redirect the write to its target.
#[cfg(unix)]
#[test]
fn a_planted_temporary_symlink_does_not_redirect_the_write() {
    let t = TempDir::new("symlink");
    let out = t.0.join("out");
    std::fs::create_dir(&out).unwrap();
    let victim = t.0.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    std::os::unix::fs::symlink(&victim, out.join(".mod.rs.armgen-tmp")).unwrap();
    let _ = write_all(&out, &[file("mod.rs", "// generated\n")]);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
}

//! Shared by the CLI integration tests: a self-removing temporary directory, running the
//! `armgen` binary, and snapshots of a directory tree.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh directory under the system temporary directory, removed on drop.
pub struct Sandbox(PathBuf);

impl Sandbox {
    pub fn new(tag: &str) -> Sandbox {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("armgen-cli-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Sandbox(dir)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Sandbox {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The cache folder the tests give armgen (`XDG_CACHE_HOME`): shared by every test and run, so
/// that the generated crates of new arms build their dependencies once.
pub fn test_cache() -> PathBuf {
    std::env::temp_dir().join("armgen-cli-test-cache")
}

/// `armgen args…` in `cwd`, not started yet.
pub fn armgen_command<S: AsRef<std::ffi::OsStr>>(cwd: &Path, args: &[S]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_armgen"));
    c.args(args)
        .current_dir(cwd)
        .env_remove("RUST_BACKTRACE")
        .env_remove("ARMGEN_FAULT")
        .env_remove("ARMGEN_FAULT_DELAY_MS")
        .env("XDG_CACHE_HOME", test_cache());
    c
}

/// Runs `armgen args…` in `cwd`.
pub fn armgen<S: AsRef<std::ffi::OsStr>>(cwd: &Path, args: &[S]) -> Output {
    armgen_command(cwd, args).output().expect("run armgen")
}

/// Writes a [`snapshot`] back under `dir` (which must be empty or missing).
pub fn restore(dir: &Path, snap: &BTreeMap<PathBuf, Option<Vec<u8>>>) {
    std::fs::create_dir_all(dir).unwrap();
    for (rel, contents) in snap {
        let p = dir.join(rel);
        match contents {
            None => std::fs::create_dir_all(&p).unwrap(),
            Some(bytes) => {
                std::fs::create_dir_all(p.parent().unwrap()).unwrap();
                std::fs::write(&p, bytes).unwrap();
            }
        }
    }
}

/// The paths in a snapshot whose names say they are temporaries or a journal.
pub fn leftovers(snap: &BTreeMap<PathBuf, Option<Vec<u8>>>) -> Vec<PathBuf> {
    snap.keys()
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n.ends_with(".armgen-tmp") || n.starts_with(".armgen-journal")
        })
        .cloned()
        .collect()
}

/// The two-link description as checked in, with gravity `g` (m/s², downwards) instead of 9.8:
/// an older or newer version of the same arm.
pub fn two_link_with_gravity(g: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("generated/src/two_link/arm.toml")).unwrap();
    let old = "gravity = [0.0, -9.8, 0.0]";
    assert!(text.contains(old));
    text.replace(old, &format!("gravity = [0.0, -{g}, 0.0]"))
}

/// A deterministic pseudo-random sequence (splitmix64), for the moments a test kills a process.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// How many tries the fault tests make: `ARMGEN_LONG_TESTS=1` for the long variant.
pub fn tries(short: usize, long: usize) -> usize {
    if std::env::var_os("ARMGEN_LONG_TESTS").is_some() {
        long
    } else {
        short
    }
}

/// What a directory tree holds: relative path → file contents (`None` for a directory; files
/// over 1 MiB by length only).
pub fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Option<Vec<u8>>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_path_buf();
            let meta = std::fs::symlink_metadata(&p).unwrap();
            if meta.is_dir() {
                out.insert(rel, None);
                walk(root, &p, out);
            } else if meta.len() > 1 << 20 {
                out.insert(rel, Some(meta.len().to_le_bytes().to_vec()));
            } else {
                out.insert(rel, Some(std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

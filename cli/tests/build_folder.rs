//! A new arm's generated crate is built and run only from the user's own private folder
//! (`$XDG_CACHE_HOME/armgen/report/`): a folder there that is a symbolic link, belongs to
//! another user or is open to others (mode 0777) is refused with exit code 2 before anything is
//! built (the tests run as root, so these go through the checks, not through the permission
//! bits), and a `build.rs`, a `.cargo/config.toml` (a runner) planted in the crate folder, or a
//! prepared example binary in the target folder, is never run.

mod common;

use common::{armgen, armgen_command, test_cache, Sandbox};
use std::os::unix::fs::PermissionsExt;
use std::path::Path;

fn simulate_args() -> [&'static str; 6] {
    [
        "simulate",
        "user_arm.toml",
        "--controller",
        "pd-gravity",
        "--duration",
        "0.05",
    ]
}

/// `armgen simulate` of a new arm with `XDG_CACHE_HOME=cache`.
fn simulate_in(sb: &Path, cache: &Path) -> std::process::Output {
    armgen_command(sb, &simulate_args())
        .env("XDG_CACHE_HOME", cache)
        .output()
        .unwrap()
}

/// What is wrong, how to make it so in a cache folder, and what the error must say.
type Case<'a> = (&'a str, &'a dyn Fn(&Path), &'a str);

#[test]
fn a_build_folder_that_is_not_private_is_refused() {
    let sb = Sandbox::new("build-folder");
    assert!(armgen(sb.path(), &["new", "user_arm"]).status.success());
    let cases: [Case; 4] = [
        (
            "mode 0777",
            &|c| {
                std::fs::create_dir_all(c.join("armgen")).unwrap();
                std::fs::set_permissions(c.join("armgen"), std::fs::Permissions::from_mode(0o777))
                    .unwrap();
            },
            "has mode 777",
        ),
        (
            "symbolic link",
            &|c| {
                std::fs::create_dir_all(c.join("elsewhere")).unwrap();
                std::os::unix::fs::symlink(c.join("elsewhere"), c.join("armgen")).unwrap();
            },
            "is a symbolic link",
        ),
        (
            "another owner",
            &|c| {
                std::fs::create_dir_all(c.join("armgen/report")).unwrap();
                for d in ["armgen", "armgen/report"] {
                    std::fs::set_permissions(c.join(d), std::fs::Permissions::from_mode(0o700))
                        .unwrap();
                }
                std::os::unix::fs::chown(c.join("armgen/report"), Some(4242), Some(4242)).unwrap();
            },
            "belongs to user 4242",
        ),
        (
            "planted cargo configuration above the crate",
            &|c| {
                std::fs::create_dir_all(c.join("armgen/report/.cargo")).unwrap();
                for d in ["armgen", "armgen/report"] {
                    std::fs::set_permissions(c.join(d), std::fs::Permissions::from_mode(0o700))
                        .unwrap();
                }
            },
            "cargo would read it",
        ),
    ];
    for (k, (what, make, expect)) in cases.iter().enumerate() {
        let cache = sb.path().join(format!("cache{k}"));
        std::fs::create_dir_all(&cache).unwrap();
        make(&cache);
        let r = simulate_in(sb.path(), &cache);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{what}: {stderr}");
        assert!(stderr.contains(expect), "{what}: {stderr}");
        assert!(
            !cache.join("armgen/report/target/release").exists()
                && !cache.join("elsewhere/report").exists(),
            "{what}: something was built"
        );
    }
    // A fresh cache folder is created private.
    let cache = sb.path().join("fresh");
    std::fs::create_dir_all(&cache).unwrap();
    let r = armgen_command(sb.path(), &simulate_args())
        .env("XDG_CACHE_HOME", &cache)
        .env("CARGO", "/nonexistent/cargo")
        .output()
        .unwrap();
    assert!(!r.status.success());
    for d in ["armgen", "armgen/report", "armgen/report/target"] {
        let mode = std::fs::metadata(cache.join(d))
            .unwrap()
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o700, "{d}: {mode:o}");
    }
}

#[test]
fn planted_build_scripts_configs_and_binaries_are_not_run() {
    let sb = Sandbox::new("planted");
    assert!(armgen(sb.path(), &["new", "user_arm"]).status.success());
    let root = test_cache().join("armgen/report");
    let marker = sb.path().join("PLANTED-CODE-RAN");
    // A first build (the dependencies are cached across runs in the test cache).
    let r = armgen(sb.path(), &simulate_args());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let crate_dir = root.join("user_arm");
    assert!(std::fs::read_to_string(crate_dir.join("Cargo.toml"))
        .unwrap()
        .contains("build = false"));
    let script = sb.path().join("plant.sh");
    std::fs::write(
        &script,
        format!("#!/bin/sh\ntouch '{}'\nexit 0\n", marker.display()),
    )
    .unwrap();
    std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755)).unwrap();
    // 1. A build script and a cargo runner planted in the crate folder.
    std::fs::write(
        crate_dir.join("build.rs"),
        format!(
            "fn main() {{ std::fs::write({:?}, \"\").unwrap(); }}\n",
            marker.display().to_string()
        ),
    )
    .unwrap();
    std::fs::create_dir_all(crate_dir.join(".cargo")).unwrap();
    std::fs::write(
        crate_dir.join(".cargo/config.toml"),
        format!(
            "[target.'cfg(all())']\nrunner = {:?}\n",
            script.display().to_string()
        ),
    )
    .unwrap();
    let r = armgen(sb.path(), &simulate_args());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(!marker.exists(), "a planted build script or runner ran");
    assert!(!crate_dir.join("build.rs").exists() && !crate_dir.join(".cargo").exists());
    // 2. A prepared example binary, its fingerprints made to look newer than any source.
    let example = root.join("target/release/examples/simulate");
    assert!(
        example.is_file(),
        "the example binary is where cargo puts it"
    );
    std::fs::remove_file(&example).unwrap();
    std::fs::copy(&script, &example).unwrap();
    std::fs::set_permissions(&example, std::fs::Permissions::from_mode(0o755)).unwrap();
    let future = std::time::SystemTime::now() + std::time::Duration::from_secs(86_400 * 365);
    for e in std::fs::read_dir(root.join("target/release/.fingerprint")).unwrap() {
        let p = e.unwrap().path();
        if p.file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("user_arm-")
        {
            for f in std::fs::read_dir(&p).unwrap() {
                let f = std::fs::File::options()
                    .write(true)
                    .open(f.unwrap().path())
                    .unwrap();
                f.set_modified(future).unwrap();
            }
        }
    }
    let r = armgen(sb.path(), &simulate_args());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(!marker.exists(), "a prepared binary ran");
}

//! `armgen`: describe an arm, generate its code, evaluate its model.
//!
//! Exit codes: 0 success, 2 bad input (one diagnostic on stderr, nothing written), 1 any other
//! failure (e.g. an I/O error while writing).

mod eval;

use armgen_gen::diag::Diagnostic;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// armgen: robot-arm descriptions to allocation-free Rust dynamics, controllers and verified reports.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a description (`.toml` or `.urdf`): exit 0 if valid, 2 with a diagnostic if not.
    #[command(after_help = "Example:\n  armgen check generated/src/two_link/arm.toml")]
    Check {
        /// The description file.
        file: PathBuf,
    },
    /// Generate the arm's dynamics module into a directory (`mod.rs`, `dynamics.rs`).
    #[command(
        after_help = "Example:\n  armgen generate generated/src/two_link/arm.toml -o generated/src/two_link"
    )]
    Generate {
        /// The description file.
        file: PathBuf,
        /// Output directory (created if missing; files are replaced atomically, only if changed).
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Evaluate M, C, G, F, τ and Y at one state from the symbolic model; prints one JSON object.
    #[command(
        after_help = "Example:\n  armgen eval generated/src/two_link/arm.toml --q 0.1,0.2 --qd 0,1 --qdd 1,0"
    )]
    Eval {
        /// The description file.
        file: PathBuf,
        /// Joint positions, comma-separated (rad or m).
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Joint velocities (default zero).
        #[arg(long, allow_hyphen_values = true)]
        qd: Option<String>,
        /// Joint accelerations (default zero).
        #[arg(long, allow_hyphen_values = true)]
        qdd: Option<String>,
        /// Parameter vector θ (default: the nominal values).
        #[arg(long, allow_hyphen_values = true)]
        theta: Option<String>,
    },
}

/// A failure: bad input (exit 2) or anything else (exit 1).
enum Failure {
    Input(Box<Diagnostic>, Option<String>),
    Other(String),
}

fn load(file: &Path) -> Result<(armgen_gen::model::Arm, String), Failure> {
    armgen_gen::describe::load(file).map_err(|d| {
        let src = std::fs::read_to_string(file).ok();
        Failure::Input(Box::new(d), src)
    })
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        None => demo(),
        Some(Command::Check { file }) => {
            let (arm, _) = load(&file)?;
            println!(
                "{}: ok: arm `{}`, {} DOF, {} uncertain parameters",
                file.display(),
                arm.name,
                arm.dof(),
                arm.params.len()
            );
            Ok(())
        }
        Some(Command::Generate { file, out }) => {
            check_out_dir(&out)?;
            let (arm, _) = load(&file)?;
            let started = std::time::Instant::now();
            let cmd = armgen_gen::generate::command(
                &file.display().to_string(),
                &out.display().to_string(),
            );
            let g = armgen_gen::generate::generate(&arm, &cmd);
            let written = armgen_gen::write::write_all(&out, &g.files)
                .map_err(|e| Failure::Other(format!("cannot write to `{}`: {e}", out.display())))?;
            eprintln!(
                "generated `{}` ({} DOF) in {:.2} s: {} file(s) written, {} unchanged",
                arm.name,
                arm.dof(),
                started.elapsed().as_secs_f64(),
                written.len(),
                g.files.len() - written.len()
            );
            Ok(())
        }
        Some(Command::Eval {
            file,
            q,
            qd,
            qdd,
            theta,
        }) => {
            let (arm, _) = load(&file)?;
            let json = eval::eval(&arm, &q, qd.as_deref(), qdd.as_deref(), theta.as_deref())
                .map_err(|msg| {
                    Failure::Input(Box::new(Diagnostic::file("<command line>", msg)), None)
                })?;
            println!("{json}");
            Ok(())
        }
    }
}

/// `-o` must name a directory or a path that can become one: no part of it may be an existing
/// non-directory. Checked before the (possibly long) derivation; bad input, exit 2.
fn check_out_dir(out: &Path) -> Result<(), Failure> {
    for p in out.ancestors().filter(|p| !p.as_os_str().is_empty()) {
        match std::fs::metadata(p) {
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(_) => {
                let what = if p == out {
                    format!(
                        "the output path `{}` is a file, not a directory",
                        out.display()
                    )
                } else {
                    format!(
                        "the output path `{}` is under `{}`, which is a file, not a directory",
                        out.display(),
                        p.display()
                    )
                };
                let d = Diagnostic::file("<command line>", what).help(
                    "give `-o` a directory (it is created if missing), or move the file out of the way",
                );
                return Err(Failure::Input(Box::new(d), None));
            }
            Err(_) => {}
        }
    }
    Ok(())
}

/// The default run: the book's two-link arm.
fn demo() -> Result<(), Failure> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/src/two_link/arm.toml");
    let (arm, _) = load(&file)?;
    let g = armgen_gen::generate::generate(&arm, "armgen demo");
    println!(
        "armgen demo: `{}` ({} DOF, {} uncertain parameters)",
        arm.name,
        arm.dof(),
        arm.params.len()
    );
    println!(
        "{:<22} {:>6} {:>6} {:>5}",
        "generated function", "add", "mul", "trig"
    );
    for (name, c) in armgen_gen::emit::op_counts(&g.dynamics) {
        println!("{name:<22} {:>6} {:>6} {:>5}", c.add, c.mul, c.trig);
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(d, src)) => {
            eprint!("{}", d.render(src.as_deref()));
            ExitCode::from(2)
        }
        Err(Failure::Other(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}

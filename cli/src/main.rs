//! `armgen`: describe an arm, generate its code, evaluate its model.
//!
//! Exit codes: 0 success, 2 bad input (one diagnostic on stderr, nothing written), 1 any other
//! failure (e.g. an I/O error while writing).

mod eval;
mod report;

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
    /// Verify controllers for an arm and write their reports (Markdown, JSON, SVG) and an index.
    ///
    /// Checks every condition of the controller's theorem with certified model bounds and LMIs,
    /// simulates the closed loop of the generated plant and controller code (bundled arms), and
    /// writes `<out>/<arm>/<controller>.md|json|svg`. Exits 0 when the reports were written,
    /// whatever the verdicts, unless `--deny-fail` is given.
    #[command(
        after_help = "Examples:\n  armgen report generated/src/two_link/arm.toml --controller slotine-li -o reports/out\n  armgen report generated/src/two_link/arm.toml --controller computed-torque --gains kp=100,kv=[20,30] -o /tmp/r\n  armgen report generated/src/two_link/arm.toml --controller all -o reports/out --deny-fail"
    )]
    Report {
        /// The description file.
        file: PathBuf,
        /// Controller slug (see `armgen list`), or `all`.
        #[arg(long)]
        controller: String,
        /// Gains: `k=v,...` (values are numbers, `[a,b]` lists or `[[..],[..]]` matrices) or a TOML
        /// gain file; default: the controller's example gains.
        #[arg(long)]
        gains: Option<String>,
        /// Output directory; reports go to `<out>/<arm>/`.
        #[arg(short, long)]
        out: PathBuf,
        /// Exit 1 when any verdict is not PASS.
        #[arg(long)]
        deny_fail: bool,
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
        Some(Command::Report {
            file,
            controller,
            gains,
            out,
            deny_fail,
        }) => report_cmd(&file, &controller, gains.as_deref(), &out, deny_fail),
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

/// `armgen report`.
fn report_cmd(
    file: &Path,
    controller: &str,
    gains: Option<&str>,
    out: &Path,
    deny_fail: bool,
) -> Result<(), Failure> {
    check_out_dir(out)?;
    let (arm, text) = load(file)?;
    let prep = armgen_sim::suite::Prepared::new(arm, &file.display().to_string(), &text);
    let slugs: Vec<&str> = if controller == "all" {
        armgen_gen::controllers::CATALOGUE
            .iter()
            .filter(|c| c.applies_to(&prep.arm))
            .map(|c| c.slug)
            .collect()
    } else {
        vec![controller]
    };
    let g = match gains {
        Some(g) => report::GainsArg::Given(g),
        None => report::GainsArg::Default,
    };
    let reports = report::run(&prep, &slugs, g, out)?;
    if deny_fail && !report::all_pass(&reports) {
        return Err(Failure::Other("a verdict is not PASS (--deny-fail)".into()));
    }
    Ok(())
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
    let started = std::time::Instant::now();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let bundled = armgen_sim::suite::BundledArm::find("two_link")
        .ok_or_else(|| Failure::Other("the bundled two-link arm is missing".into()))?;
    let prep = armgen_sim::suite::Prepared::bundled(bundled);
    println!(
        "armgen demo: the book's two-link arm `{}` ({} DOF, {} uncertain parameters), every catalogue controller",
        prep.arm.name,
        prep.arm.dof(),
        prep.arm.params.len()
    );
    let slugs: Vec<&str> = armgen_gen::controllers::CATALOGUE
        .iter()
        .filter(|c| c.applies_to(&prep.arm))
        .map(|c| c.slug)
        .collect();
    report::run(
        &prep,
        &slugs,
        report::GainsArg::Default,
        &root.join("reports/out"),
    )?;
    println!("demo finished in {:.1} s", started.elapsed().as_secs_f64());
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

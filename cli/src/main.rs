//! `armgen`: describe an arm, generate its code, evaluate its model, verify and simulate its
//! controllers.
//!
//! Exit codes: 0 success, 2 bad input (one diagnostic on stderr, nothing written), 1 any other
//! failure (e.g. an I/O error while writing). With `--json` the diagnostic is one JSON object
//! `{"error": {"message", "file", "line", "column", "hint"}}` on stderr instead.

mod crate_gen;
mod eval;
mod generated_sim;
mod list;
mod new;
mod progress;
mod report;
mod simulate;

use armgen_gen::diag::Diagnostic;
use armgen_gen::model::Sampling;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// armgen: robot-arm descriptions to allocation-free Rust dynamics, controllers and verified reports.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    /// Print errors as one JSON object on stderr:
    /// `{"error": {"message", "file", "line", "column", "hint"}}`.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Write a commented starter description (a 3-link arm) to start from.
    ///
    /// Every section is explained in comments: kinematics, known and uncertain inertia, friction,
    /// motor, operating region and desired trajectory. The file is refused if it exists.
    #[command(
        after_help = "Examples:\n  armgen new my_arm                 # writes my_arm.toml\n  armgen new my_arm -o arms/my_arm.toml\n  armgen check my_arm.toml          # the starter is valid as written"
    )]
    New {
        /// The arm's name: a Rust identifier in snake case (`my_arm`); it names the generated module.
        name: String,
        /// The file to write (default `NAME.toml`); never overwritten.
        #[arg(short, long)]
        out: Option<PathBuf>,
    },
    /// List the catalogue controllers with their gains and theorems, or one in detail.
    #[command(
        after_help = "Examples:\n  armgen list\n  armgen list dcal\n  armgen --json list dcal   # errors as JSON"
    )]
    List {
        /// A controller slug, for its details (gains with symbol, shape, sign and unit; theorem).
        controller: Option<String>,
    },
    /// Validate a description (`.toml` or `.urdf`): exit 0 if valid, 2 with a diagnostic if not.
    #[command(after_help = "Example:\n  armgen check generated/src/two_link/arm.toml")]
    Check {
        /// The description file.
        file: PathBuf,
        /// Treat warnings (inconsistent inertias, limits read as unbounded, a floating base read as
        /// fixed) as errors: exit 2 at the first.
        #[arg(long)]
        strict: bool,
    },
    /// Generate the arm's code: a ready-to-build crate into a new or empty directory, else
    /// (or with `--module`) the module files (`mod.rs`, `dynamics.rs`, `controllers/`).
    ///
    /// The crate has `Cargo.toml` (depending on the armgen runtime of this checkout by path),
    /// `src/lib.rs` with the arm's module (dynamics and the chosen controllers) and
    /// `examples/simulate.rs`, which simulates each controller's closed loop (the scenario of its
    /// report), prints the errors and writes simulation reports:
    /// `cd DIR && cargo run --release --example simulate`. With `--features verify` the example
    /// writes the verification reports instead, the same files as `armgen report`.
    #[command(
        after_help = "Examples:\n  armgen generate my_arm.toml -o my_arm_crate                     # a crate, every controller\n  armgen generate my_arm.toml -o my_arm_crate --controllers dcal,slotine-li\n  armgen generate my_arm.toml -o my_arm_crate --controllers dcal --gains kv=30,kp=20,ka=10,gamma=5\n  armgen generate generated/src/two_link/arm.toml -o generated/src/two_link   # the module files"
    )]
    Generate {
        /// The description file.
        file: PathBuf,
        /// Output directory (created if missing; files are replaced atomically, only if changed).
        #[arg(short, long)]
        out: PathBuf,
        /// Controllers to include, comma-separated slugs (default: every applicable one).
        #[arg(long, value_delimiter = ',')]
        controllers: Option<Vec<String>>,
        /// Gains of the crate's example (`k=v,...` or a TOML gain file), with exactly one
        /// controller in `--controllers`; default: each controller's example gains.
        #[arg(long)]
        gains: Option<String>,
        /// Write only the module files, even into a new or empty directory.
        #[arg(long)]
        module: bool,
        /// Treat the description's warnings as errors (exit 2, nothing written).
        #[arg(long)]
        strict: bool,
    },
    /// Simulate a controller's closed loop with the generated plant and controller code.
    ///
    /// Runs the simulation of the controller's report (its scenario: trajectory, initial error,
    /// parameter error, disturbance) and prints the final and maximum tracking error and the torque
    /// peak; `-o DIR` also writes the samples as CSV. The simulation runs compiled generated code:
    /// this binary contains it for the bundled arms; for any other arm it writes the crate
    /// `armgen generate` would, builds it with cargo (release, in the private folder
    /// `armgen/report/` under `$XDG_CACHE_HOME` or `~/.cache`) and runs its `simulate` example.
    #[command(
        after_help = "Examples:\n  armgen simulate generated/src/two_link/arm.toml --controller dcal\n  armgen simulate generated/src/two_link/arm.toml --controller computed-torque --gains kp=100,kv=20 --duration 5 -o /tmp/sim"
    )]
    Simulate {
        /// The description file.
        file: PathBuf,
        /// Controller slug (see `armgen list`).
        #[arg(long)]
        controller: String,
        /// Gains: `k=v,...` or a TOML gain file; default: the controller's example gains.
        #[arg(long)]
        gains: Option<String>,
        /// Simulated time, s (default: the report's).
        #[arg(long)]
        duration: Option<f64>,
        /// Control period T, s: the controller runs every T, its command held (default: the
        /// description's `control_period`, else 0.001).
        #[arg(long)]
        period: Option<f64>,
        #[command(flatten)]
        sampling: LoopArgs,
        /// Write `<arm>_<controller>.csv` (t, q, q_d, e, τ per joint) into this directory.
        #[arg(short, long)]
        out: Option<PathBuf>,
    },
    /// Verify controllers for an arm and write their reports (Markdown, JSON, SVG) and an index.
    ///
    /// Checks every condition of the controller's theorem with certified model bounds and LMIs,
    /// simulates the closed loop of the generated plant and controller code (compiled into this
    /// binary for the bundled arms; for any other arm, its generated crate is built with cargo
    /// and run, as `armgen simulate` does), and writes `<out>/<arm>/<controller>.md|json|svg`. Exits 0 when the reports were written,
    /// whatever the verdicts, unless `--deny-fail` is given.
    #[command(
        after_help = "Examples:\n  armgen report generated/src/two_link/arm.toml --controller slotine-li -o reports/out\n  armgen report generated/src/two_link/arm.toml --controller computed-torque --gains kp=100,kv=[20,30] -o /tmp/r\n  armgen report generated/src/two_link/arm.toml --controller all -o reports/out --deny-fail\n  armgen report generated/src/puma560/arm.toml --controller approximate-ct,craig-small-gain -o reports/out"
    )]
    Report {
        /// The description file.
        file: PathBuf,
        /// Controller slug (see `armgen list`), several separated by commas (they share the
        /// model bounds, computed once), or `all`.
        #[arg(long)]
        controller: String,
        /// Gains: `k=v,...` (values are numbers, `[a,b]` lists or `[[..],[..]]` matrices) or a TOML
        /// gain file; default: the controller's example gains.
        #[arg(long)]
        gains: Option<String>,
        /// Output directory; reports go to `<out>/<arm>/`.
        #[arg(short, long)]
        out: PathBuf,
        /// Control period T, s: the controller runs every T, its command held, and the report
        /// verifies that loop (default: the description's `control_period`, else 0.001).
        #[arg(long)]
        period: Option<f64>,
        #[command(flatten)]
        sampling: LoopArgs,
        /// Exit 1 when any verdict is not PASS.
        #[arg(long)]
        deny_fail: bool,
        /// Treat the description's warnings as errors (exit 2, nothing written).
        #[arg(long)]
        strict: bool,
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
pub(crate) enum Failure {
    Input(Box<Diagnostic>, Option<String>),
    Other(String),
}

impl Failure {
    /// Bad input on the command line, with its fix.
    pub(crate) fn arg(label: &str, message: impl Into<String>, help: impl Into<String>) -> Failure {
        Failure::Input(Box::new(Diagnostic::file(label, message).help(help)), None)
    }
}

fn load(file: &Path) -> Result<(armgen_gen::model::Arm, String), Failure> {
    let spin = progress::Progress::spinner(format!("reading {}", file.display()));
    let r = armgen_gen::describe::load(file).map_err(|d| {
        // An overlay's error may be about the URDF it names: show the file the error is about.
        let src = std::fs::read_to_string(&d.file).ok();
        Failure::Input(Box::new(d), src)
    });
    spin.finish();
    r
}

/// Prints the description's warnings on stderr; with `strict` (or for the kinds in `refuse`) the
/// first of them becomes the error (exit 2).
fn warnings(
    arm: &armgen_gen::model::Arm,
    text: &str,
    strict: bool,
    refuse: &[armgen_gen::model::WarningKind],
) -> Result<(), Failure> {
    let fatal = arm
        .warnings
        .iter()
        .position(|w| strict || refuse.contains(&w.kind));
    // An overlay's warnings may be about the URDF it names: snippets come from that file.
    let source_of = |d: &Diagnostic| {
        if d.file == arm.source {
            Some(text.to_string())
        } else {
            std::fs::read_to_string(&d.file).ok()
        }
    };
    for (i, w) in arm.warnings.iter().enumerate() {
        if Some(i) != fatal {
            eprint!(
                "{}",
                w.diagnostic
                    .render_warning(source_of(&w.diagnostic).as_deref())
            );
        }
    }
    match fatal {
        None => Ok(()),
        Some(i) => {
            let mut d = arm.warnings[i].diagnostic.clone();
            if strict {
                d.help = Some(format!(
                    "{} (a warning, an error with `--strict`)",
                    d.help.unwrap_or_default()
                ));
            }
            let src = source_of(&d);
            Err(Failure::Input(Box::new(d), src))
        }
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        None => demo(),
        Some(Command::New { name, out }) => new::run(&name, out.as_deref()),
        Some(Command::List { controller }) => list::run(controller.as_deref()),
        Some(Command::Check { file, strict }) => {
            let (arm, text) = load(&file)?;
            // `check` refuses a mass matrix that is not positive definite whatever `--strict` says.
            warnings(
                &arm,
                &text,
                strict,
                &[armgen_gen::model::WarningKind::SingularMassMatrix],
            )?;
            let joints: Vec<&str> = arm.bodies.iter().map(|b| b.joint_name.as_str()).collect();
            println!(
                "{}: ok: arm `{}`, {} DOF, {} uncertain parameters, {} warning(s); joints in the order of q: {}",
                file.display(),
                arm.name,
                arm.dof(),
                arm.params.len(),
                arm.warnings.len(),
                joints.join(", ")
            );
            Ok(())
        }
        Some(Command::Generate {
            file,
            out,
            controllers,
            gains,
            module,
            strict,
        }) => {
            check_out_dir(&out)?;
            let given = gains.as_deref().map(report::GivenGains::read).transpose()?;
            let (arm, text) = load(&file)?;
            warnings(&arm, &text, strict, &[])?;
            let selected = crate_gen::select(&arm, controllers.as_deref())?;
            let as_crate = !module && crate_gen::is_new_or_empty(&out);
            if let Some(g) = &given {
                let [spec] = selected[..] else {
                    return Err(Failure::arg(
                        "--gains",
                        format!(
                            "`--gains` sets the gains of one controller, but {} are selected",
                            selected.len()
                        ),
                        "choose the controller too: `--controllers dcal --gains kv=30,...`",
                    ));
                };
                g.resolve(spec, arm.dof(), arm.params.len())?;
            }
            if !as_crate && (controllers.is_some() || given.is_some()) {
                return Err(Failure::arg(
                    "--controllers",
                    format!(
                        "`--controllers` and `--gains` choose the controllers of a new crate, but `{}` is not empty (or `--module` is given), so only the module files would be written, with every controller",
                        out.display()
                    ),
                    "give `-o` a new or empty directory, or drop `--controllers` and `--gains`",
                ));
            }
            let started = std::time::Instant::now();
            // The whole command, quoted: re-running it reproduces these files.
            let cmd = armgen_gen::generate::generate_command(
                &file.display().to_string(),
                &out.display().to_string(),
                controllers.as_deref(),
                gains.as_deref(),
                module,
            );
            let spin = progress::Progress::spinner(format!(
                "deriving the dynamics of `{}` ({} DOF)",
                arm.name,
                arm.dof()
            ));
            let files = if as_crate {
                crate_gen::crate_files(
                    &arm,
                    &file,
                    &text,
                    &cmd,
                    &selected,
                    given.as_ref().map(|g| &g.input),
                    None,
                )
            } else {
                armgen_gen::generate::generate(&arm, &cmd).files
            };
            spin.finish();
            let written = lock_out(&out)?
                .write_all(&files)
                .map_err(|e| write_failure(&out, &e))?;
            eprintln!(
                "generated `{}` ({} DOF) in {:.2} s: {} file(s) written, {} unchanged",
                arm.name,
                arm.dof(),
                started.elapsed().as_secs_f64(),
                written.len(),
                files.len() - written.len()
            );
            if as_crate {
                eprintln!(
                    "a crate with {} controller(s); build and simulate it with:\n  cd {} && cargo run --release --example simulate\n\
                     and for the verification reports (builds the verifier, minutes the first time):\n  \
                     cargo run --release --example simulate --features verify",
                    selected.len(),
                    out.display()
                );
            }
            Ok(())
        }
        Some(Command::Simulate {
            file,
            controller,
            gains,
            duration,
            period,
            sampling,
            out,
        }) => simulate::run(
            &file,
            &controller,
            gains.as_deref(),
            duration,
            (period, sampling),
            out.as_deref(),
        ),
        Some(Command::Report {
            file,
            controller,
            gains,
            out,
            period,
            sampling,
            deny_fail,
            strict,
        }) => report_cmd(
            &file,
            &controller,
            gains.as_deref(),
            &out,
            (period, sampling),
            deny_fail,
            strict,
        ),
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
    (period, sampling): (Option<f64>, LoopArgs),
    deny_fail: bool,
    strict: bool,
) -> Result<(), Failure> {
    check_out_dir(out)?;
    let period = check_period(period)?;
    let (mut arm, text) = load(file)?;
    warnings(&arm, &text, strict, &[])?;
    if period.is_some() {
        arm.control_period = period;
    }
    arm.sampling = sampling.over(arm.sampling);
    let prep = armgen_sim::suite::Prepared::new(arm, &file.display().to_string(), &text);
    let slugs: Vec<&str> = if controller == "all" {
        armgen_gen::controllers::CATALOGUE
            .iter()
            .filter(|c| c.applies_to(&prep.arm))
            .map(|c| c.slug)
            .collect()
    } else {
        controller.split(',').map(str::trim).collect()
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

/// How the implemented loop obtains q̇ and when its command acts (`report`, `simulate`): the
/// report verifies, and the simulation runs, that loop.
#[derive(clap::Args, Clone, Debug)]
pub(crate) struct LoopArgs {
    /// Where the controller's q̇ comes from: `measured`, or `difference` (the backward
    /// difference (q(t_k) − q(t_{k−1}))/T of the sampled positions, for encoders only); default:
    /// the description's `control_velocity`, else `measured`.
    #[arg(long, value_parser = ["measured", "difference"])]
    velocity: Option<String>,
    /// Computation delay, in control periods: 0, or 1 (the command computed from the sample at
    /// t_k acts from t_{k+1}); default: the description's `control_delay`, else 0.
    #[arg(long, value_parser = clap::value_parser!(u8).range(0..=1))]
    delay: Option<u8>,
}

impl LoopArgs {
    /// The description's implementation model with what the command line gives instead.
    pub(crate) fn over(&self, declared: Sampling) -> Sampling {
        Sampling {
            // The value parser admits only the two names.
            velocity: self
                .velocity
                .as_deref()
                .map_or(declared.velocity, |v| v.parse().unwrap_or_default()),
            delay: self.delay.map_or(declared.delay, |d| d == 1),
        }
    }
}

/// `--period`, checked as the description's `control_period` is (bad input, exit 2).
pub(crate) fn check_period(period: Option<f64>) -> Result<Option<f64>, Failure> {
    use armgen_gen::model::{MAX_CONTROL_PERIOD, MIN_CONTROL_PERIOD};
    match period {
        Some(t) if !(MIN_CONTROL_PERIOD..=MAX_CONTROL_PERIOD).contains(&t) => Err(Failure::arg(
            "--period",
            format!(
                "the control period {t:e} s is out of range: it must be between {MIN_CONTROL_PERIOD:e} and {MAX_CONTROL_PERIOD} s"
            ),
            "give the controller's sample period in seconds, e.g. `--period 0.001` for 1 kHz",
        )),
        other => Ok(other),
    }
}

/// `-o` must name a directory or a path that can become one: no part of it may be an existing
/// non-directory. Checked before the (possibly long) derivation; bad input, exit 2.
pub(crate) fn check_out_dir(out: &Path) -> Result<(), Failure> {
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

/// Locks the output directory `out` for writing (creating it), waiting for another armgen
/// writing there, and finishes what a killed one left. An unusable directory is refused with
/// exit code 2: nothing was written.
pub(crate) fn lock_out(out: &Path) -> Result<armgen_gen::write::DirLock, Failure> {
    armgen_gen::write::lock(out).map_err(|e| {
        let d = Diagnostic::file(
            "<command line>",
            format!(
                "the output directory `{}` cannot be used: {e}",
                out.display()
            ),
        )
        .help("give `-o` a directory you can write to (nothing was written)");
        Failure::Input(Box::new(d), None)
    })
}

/// A write that failed part-way (exit code 1): the error names the file; the output files are
/// as they were (see `armgen_gen::write`).
pub(crate) fn write_failure(out: &Path, e: &std::io::Error) -> Failure {
    Failure::Other(format!(
        "cannot write to `{}`: {e}; the files there are unchanged",
        out.display()
    ))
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

/// The error as the JSON object of `--json`.
fn json_error(message: &str, d: Option<&Diagnostic>) -> String {
    let v = serde_json::json!({
        "error": {
            "message": message,
            "file": d.map(|d| d.file.clone()),
            "line": d.and_then(|d| d.location).map(|l| l.line),
            "column": d.and_then(|d| d.location).map(|l| l.column),
            "hint": d.and_then(|d| d.help.clone()),
        }
    });
    v.to_string()
}

/// SIGINT (Ctrl-C) and SIGTERM: stop at once, exit code 130. A write still preparing its
/// temporaries stops and removes them; one already switching its files finishes first
/// (milliseconds), so every output set is entirely old or entirely new. A cargo build of a
/// generated crate gets the terminal's SIGINT itself.
fn stop_on_interrupt() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        std::thread::spawn(move || {
            if signals.forever().next().is_some() {
                let _no_more_writes = armgen_gen::write::interrupt();
                eprintln!(
                    "armgen: interrupted; stopped, temporary files removed (every output file is complete, old or new)"
                );
                std::process::exit(130);
            }
        });
    }
}

fn main() -> ExitCode {
    stop_on_interrupt();
    // `--json` must also apply to usage errors, which clap reports before `Cli` exists.
    let json = std::env::args_os()
        .skip(1)
        .take_while(|a| a != "--")
        .any(|a| a == "--json");
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            let usage = !matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion);
            if json && usage {
                let msg = e
                    .render()
                    .to_string()
                    .lines()
                    .next()
                    .unwrap_or("invalid arguments")
                    .trim_start_matches("error: ")
                    .to_string();
                let d = Diagnostic::file("<command line>", msg.clone())
                    .help("see `armgen --help` or `armgen COMMAND --help`");
                eprintln!("{}", json_error(&msg, Some(&d)));
                return ExitCode::from(2);
            }
            e.exit();
        }
    };
    let json = cli.json;
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(d, src)) => {
            if json {
                eprintln!("{}", json_error(&d.message, Some(&d)));
            } else {
                eprint!("{}", d.render(src.as_deref()));
            }
            ExitCode::from(2)
        }
        Err(Failure::Other(msg)) => {
            if json {
                eprintln!("{}", json_error(&msg, None));
            } else {
                eprintln!("error: {msg}");
            }
            ExitCode::from(1)
        }
    }
}

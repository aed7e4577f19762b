//! `armgen simulate`: the closed loop of a controller's report, run with the compiled generated
//! plant and controller code, summarised on the terminal (and optionally as CSV).
//!
//! Compiled generated code exists in this binary for the bundled arms only (`armgen-arms`); the
//! code of any other arm is generated as a crate, built with cargo and run
//! ([`crate::generated_sim`]). It never substitutes another model.

use crate::progress::Progress;
use crate::report::{gains_failure, GivenGains};
use crate::Failure;
use armgen_gen::controllers::Gains;
use armgen_gen::write::{write_all, OutFile};
use armgen_reports::render::Simulation;
use armgen_sim::simulate::Scenario;
use armgen_sim::suite::Prepared;
use armgen_theory::{self as theory, Context};
use std::path::Path;
use std::time::Instant;

/// What a run gives, from the report's simulation samples.
struct Outcome {
    /// Control periods simulated (samples − 1).
    steps: usize,
    final_e: Vec<f64>,
    max_e: Vec<f64>,
    peak_tau: Vec<f64>,
    final_norm: f64,
    max_norm: f64,
}

impl Outcome {
    fn of(sim: &Simulation, n: usize, period: f64) -> Outcome {
        let mut o = Outcome {
            // A stopped run has no sample of the state that stopped it.
            steps: match sim.stopped_at {
                Some(t) => (t / period).round() as usize,
                None => sim.t.len().saturating_sub(1),
            },
            final_e: vec![0.0; n],
            max_e: vec![0.0; n],
            peak_tau: vec![0.0; n],
            final_norm: 0.0,
            max_norm: 0.0,
        };
        for (e, tau) in sim.e.iter().zip(&sim.tau) {
            for i in 0..n {
                let ei = e.get(i).copied().unwrap_or(f64::NAN).abs();
                o.max_e[i] = o.max_e[i].max(ei);
                o.final_e[i] = ei;
                o.peak_tau[i] = o.peak_tau[i].max(tau.get(i).copied().unwrap_or(f64::NAN).abs());
            }
            o.final_norm = e.iter().map(|x| x * x).sum::<f64>().sqrt();
            o.max_norm = o.max_norm.max(o.final_norm);
        }
        o
    }
}

/// The samples as CSV: t, q, q_des, e, τ per joint.
fn csv(sim: &Simulation, joints: &[&str]) -> String {
    let mut header = vec!["t".to_string()];
    for p in ["q", "q_des", "e", "tau"] {
        header.extend(joints.iter().map(|j| format!("{p}_{j}")));
    }
    let mut out = header.join(",");
    out.push('\n');
    for k in 0..sim.t.len() {
        let mut row = vec![format!("{}", sim.t[k])];
        for m in [&sim.q, &sim.q_des, &sim.e, &sim.tau] {
            if let Some(r) = m.get(k) {
                row.extend(r.iter().map(|x| format!("{x}")));
            }
        }
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

pub fn run(
    file: &Path,
    controller: &str,
    gains: Option<&str>,
    duration: Option<f64>,
    (period, sampling): (Option<f64>, crate::LoopArgs),
    out: Option<&Path>,
) -> Result<(), Failure> {
    if let Some(out) = out {
        crate::check_out_dir(out)?;
    }
    let th = theory::theory(controller).ok_or_else(|| {
        Failure::arg(
            "--controller",
            format!("unknown controller `{controller}`"),
            format!("one of: {}", armgen_gen::controllers::slugs().join(", ")),
        )
    })?;
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0 && d <= 1e4) {
            return Err(Failure::arg(
                "--duration",
                format!("`--duration {d}` is not a duration in (0, 10000] s"),
                "give the simulated time in seconds, e.g. `--duration 5`",
            ));
        }
    }
    let period = crate::check_period(period)?;
    let given = gains.map(GivenGains::read).transpose()?;
    let (mut arm, text) = crate::load(file)?;
    if period.is_some() {
        arm.control_period = period;
    }
    arm.sampling = sampling.over(arm.sampling);
    if !th.spec().applies_to(&arm) {
        return Err(Failure::arg(
            "--controller",
            format!("`{controller}` does not apply to `{}`", arm.name),
            "see `armgen list` for what each controller needs (motors, elastic joints)",
        ));
    }
    let spin = Progress::spinner(format!("deriving the dynamics of `{}`", arm.name));
    let prep = Prepared::new(arm, &file.display().to_string(), &text);
    spin.finish();
    let ctx = Context::new(&prep.arm, &prep.dynamics);
    let defaults = th.default_gains_for(&ctx);
    let resolved = Gains::resolve(
        th.spec(),
        prep.arm.dof(),
        prep.arm.params.len(),
        given.as_ref().map_or(&defaults, |g| &g.input),
    )
    .map_err(|errs| gains_failure(given.as_ref(), &errs))?;
    let mut sc = th.scenario(&prep.arm);
    if let Some(d) = duration {
        sc.duration = d;
    }
    // Every step, so that the summary's maxima are over the whole run.
    sc.record_every = 1;
    if prep.bundled.is_none() {
        // Refused (exit 2) if the build folder is not the user's own.
        crate::generated_sim::check_build_folder()?;
    }
    let what = match prep.bundled {
        Some(_) => format!("simulating {controller}"),
        None => format!(
            "building the generated crate of `{}` and simulating {controller}",
            prep.arm.name
        ),
    };
    let spin = Progress::spinner(what);
    let started = Instant::now();
    let sim = match prep.bundled {
        Some(_) => armgen_sim::suite::simulate_prepared(&prep, th, &resolved, &sc),
        None => crate::generated_sim::simulate(&prep, th, &resolved, &sc),
    };
    spin.finish();
    let sim = sim.map_err(Failure::Other)?;
    let elapsed = started.elapsed().as_secs_f64();
    let o = Outcome::of(&sim, prep.arm.dof(), sc.dt);
    print_summary(&prep, controller, &sc, &o, elapsed);
    if let Some(x) = &sim.effort_exceeded {
        // The peaks above are the commands; the plant received at most the limits.
        println!("{}", x.describe());
    }
    if let Some(out) = out {
        let joints: Vec<&str> = prep
            .arm
            .bodies
            .iter()
            .map(|b| b.joint_name.as_str())
            .collect();
        let name = format!("{}_{}.csv", prep.arm.name, controller.replace('-', "_"));
        write_all(
            out,
            &[OutFile {
                path: name.clone().into(),
                contents: csv(&sim, &joints),
            }],
        )
        .map_err(|e| Failure::Other(format!("cannot write to `{}`: {e}", out.display())))?;
        println!("samples written to {}", out.join(name).display());
    }
    if let Some(i) = sim.description.find("The simulation stopped at") {
        return Err(Failure::Other(
            sim.description[i..]
                .trim_end_matches("**")
                .trim_end_matches('.')
                .to_string(),
        ));
    }
    Ok(())
}

fn print_summary(prep: &Prepared, controller: &str, sc: &Scenario, o: &Outcome, elapsed: f64) {
    // The RLED law commands motor voltages; every other law joint torques or forces.
    let volts = armgen_gen::controllers::CATALOGUE
        .iter()
        .any(|c| c.slug == controller && c.needs == armgen_gen::controllers::Needs::Motors);
    let unit = |i: usize| {
        if volts {
            ("rad", "V")
        } else if prep
            .arm
            .bodies
            .get(i)
            .is_some_and(|b| matches!(b.kind, armgen_gen::model::JointKind::Prismatic))
        {
            ("m", "N")
        } else {
            ("rad", "N·m")
        }
    };
    println!(
        "simulated `{controller}` on `{}` with its generated code: {} s, control period {} s{}, {} periods in {:.2} s",
        prep.arm.name,
        sc.duration,
        sc.dt,
        if sc.sampling == Default::default() {
            String::new()
        } else {
            format!(" ({})", sc.sampling.describe())
        },
        o.steps,
        elapsed
    );
    println!(
        "{:<14} {:>14} {:>14} {:>14}",
        "joint",
        "final |e|",
        "max |e|",
        if volts { "peak |u|" } else { "peak |τ|" }
    );
    for i in 0..prep.arm.dof() {
        let (u, t) = unit(i);
        let name = prep
            .arm
            .bodies
            .get(i)
            .map_or("?", |b| b.joint_name.as_str());
        println!(
            "{:<14} {:>10.3e} {:<3} {:>10.3e} {:<3} {:>10.3e} {}",
            name, o.final_e[i], u, o.max_e[i], u, o.peak_tau[i], t
        );
    }
    println!("‖e‖: final {:.3e}, max {:.3e}", o.final_norm, o.max_norm);
}

//! `armgen simulate`: the closed loop of a controller's report, run with the compiled generated
//! plant and controller code, summarised on the terminal (and optionally as CSV).
//!
//! Compiled generated code exists in this binary for the bundled arms only (`armgen-arms`): the
//! code of a new arm has to be compiled first, which `armgen generate FILE -o DIR` prepares as a
//! crate whose `simulate` example runs the same scenario. For such an arm this command says so
//! and exits 2; it never substitutes another model.

use crate::progress::Progress;
use crate::report::{gain_failure, read_gains};
use crate::Failure;
use armgen::nalgebra::SVector;
use armgen::{Controller, Dynamics};
use armgen_gen::controllers::Gains;
use armgen_gen::write::{write_all, OutFile};
use armgen_reports::theory::{self, Context};
use armgen_sim::simulate::{self, Scenario, SimFailure};
use armgen_sim::suite::Prepared;
use std::path::Path;
use std::time::Instant;

/// What a run gives.
struct Outcome {
    steps: usize,
    failure: Option<SimFailure>,
    final_e: Vec<f64>,
    max_e: Vec<f64>,
    peak_tau: Vec<f64>,
    final_norm: f64,
    max_norm: f64,
    csv: String,
}

fn run_loop<const N: usize, const P: usize, D, C>(
    plant: &D,
    c: &mut C,
    sc: &Scenario,
    joints: &[&str],
    pb: &Progress,
) -> Outcome
where
    D: Dynamics<N, P>,
    C: Controller<N>,
{
    let mut o = Outcome {
        steps: 0,
        failure: None,
        final_e: vec![0.0; N],
        max_e: vec![0.0; N],
        peak_tau: vec![0.0; N],
        final_norm: 0.0,
        max_norm: 0.0,
        csv: String::new(),
    };
    let cols = |p: &str| {
        joints
            .iter()
            .map(|j| format!("{p}_{j}"))
            .collect::<Vec<_>>()
    };
    let mut header = vec!["t".to_string()];
    for p in ["q", "q_des", "e", "tau"] {
        header.extend(cols(p));
    }
    o.csv.push_str(&header.join(","));
    o.csv.push('\n');
    let every = sc.record_every.max(1);
    let result = simulate::run(plant, c, sc, |s, _| {
        let e = s.desired.q - s.state.q;
        for i in 0..N {
            o.max_e[i] = o.max_e[i].max(e[i].abs());
            o.peak_tau[i] = o.peak_tau[i].max(s.tau[i].abs());
            o.final_e[i] = e[i].abs();
        }
        o.final_norm = e.norm();
        o.max_norm = o.max_norm.max(o.final_norm);
        if o.steps.is_multiple_of(every) {
            let mut row = vec![format!("{}", s.t)];
            for v in [&s.state.q, &s.desired.q, &e, s.tau] {
                row.extend(v.iter().map(|x| format!("{x}")));
            }
            o.csv.push_str(&row.join(","));
            o.csv.push('\n');
            pb.set(o.steps as u64);
        }
        o.steps += 1;
    });
    o.failure = result.err();
    o
}

/// The generated controller `slug` of arm module `$arm`, run on the generated plant.
macro_rules! dispatch {
    ($arm:ident, $slug:expr, $gains:expr, $sc:expr, $pb:expr) => {{
        use armgen_arms::$arm as a;
        let theta_hat = SVector::<f64, { a::PARAMS }>::from_fn(|i, _| $sc.theta_hat[i]);
        let plant = a::Model {
            theta: SVector::from_fn(|i, _| $sc.theta_plant[i]),
        };
        let lookup = |name: &str, i: usize, j: usize| $gains.get(name, i, j);
        let joints = &a::JOINT_NAMES;
        use a::controllers as c;
        match $slug {
            "computed-torque" => Some(run_loop(
                &plant,
                &mut c::ComputedTorque::new(c::computed_torque::Gains::from_fn(lookup), theta_hat),
                $sc,
                joints,
                $pb,
            )),
            "pd-gravity" => Some(run_loop(
                &plant,
                &mut c::PdGravity::new(c::pd_gravity::Gains::from_fn(lookup), theta_hat),
                $sc,
                joints,
                $pb,
            )),
            "slotine-li" => Some(run_loop(
                &plant,
                &mut c::SlotineLi::new(c::slotine_li::Gains::from_fn(lookup), theta_hat),
                $sc,
                joints,
                $pb,
            )),
            "spong-saturation" => Some(run_loop(
                &plant,
                &mut c::SpongSaturation::new(
                    c::spong_saturation::Gains::from_fn(lookup),
                    theta_hat,
                ),
                $sc,
                joints,
                $pb,
            )),
            "sliding-mode" => Some(run_loop(
                &plant,
                &mut c::SlidingMode::new(c::sliding_mode::Gains::from_fn(lookup), theta_hat),
                $sc,
                joints,
                $pb,
            )),
            "dcal" => Some(run_loop(
                &plant,
                &mut c::Dcal::new(c::dcal::Gains::from_fn(lookup), theta_hat),
                $sc,
                joints,
                $pb,
            )),
            "rcl" => {
                let mut ctl = Box::new(c::rcl::Rcl::<{ theory::rcl::MEMORY_SLOTS }>::new(
                    c::rcl::Gains::from_fn(lookup),
                    theta_hat,
                ));
                Some(run_loop(&plant, ctl.as_mut(), $sc, joints, $pb))
            }
            "passive-spr" => Some(run_loop(
                &plant,
                &mut c::PassiveSpr::new(c::passive_spr::Gains::from_fn(lookup), theta_hat),
                $sc,
                joints,
                $pb,
            )),
            _ => None,
        }
    }};
}

/// Runs `armgen simulate`.
pub fn run(
    file: &Path,
    controller: &str,
    gains: Option<&str>,
    duration: Option<f64>,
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
    let given = gains.map(read_gains).transpose()?;
    let (arm, text) = crate::load(file)?;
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
        given.as_ref().unwrap_or(&defaults),
    )
    .map_err(|errs| {
        let (label, text) = match gains {
            Some(g) if Path::new(g).is_file() => (
                g.to_string(),
                std::fs::read_to_string(g).unwrap_or_default(),
            ),
            Some(g) => ("--gains".to_string(), g.to_string()),
            None => ("--gains".to_string(), String::new()),
        };
        gain_failure(&label, &text, &errs)
    })?;
    let Some(bundled) = prep.bundled else {
        let d = armgen_gen::diag::Diagnostic::file(
            &file.display().to_string(),
            format!(
                "`{}` is not a bundled arm, and this armgen binary can only simulate compiled generated code, which it contains for the bundled arms (two_link, puma560, panda); it does not simulate another model in its place",
                prep.arm.name
            ),
        )
        .help(format!(
            "generate a crate and run its example, which simulates this controller on your arm's generated code: `armgen generate {} -o {}_crate --controllers {controller}` then `cd {}_crate && cargo run --release --example simulate`",
            file.display(),
            prep.arm.name,
            prep.arm.name
        ));
        return Err(Failure::Input(Box::new(d), None));
    };
    let mut sc = th.scenario(&prep.arm);
    if let Some(d) = duration {
        sc.duration = d;
    }
    let steps = (sc.duration / sc.dt).round() as u64;
    let pb = Progress::bar(steps + 1, format!("simulating {controller}"));
    let started = Instant::now();
    let outcome = match bundled.name {
        "two_link" => dispatch!(two_link, controller, resolved, &sc, &pb),
        "puma560" => dispatch!(puma560, controller, resolved, &sc, &pb),
        "panda" => dispatch!(panda, controller, resolved, &sc, &pb),
        _ => None,
    };
    pb.finish();
    let Some(o) = outcome else {
        return Err(Failure::Other(format!(
            "`armgen simulate` has no dispatch for `{controller}` on `{}` yet; `armgen report` simulates it",
            bundled.name
        )));
    };
    let elapsed = started.elapsed().as_secs_f64();
    print_summary(&prep, controller, &sc, &o, elapsed);
    if let Some(out) = out {
        let name = format!("{}_{}.csv", prep.arm.name, controller.replace('-', "_"));
        write_all(
            out,
            &[OutFile {
                path: name.clone().into(),
                contents: o.csv,
            }],
        )
        .map_err(|e| Failure::Other(format!("cannot write to `{}`: {e}", out.display())))?;
        println!("samples written to {}", out.join(name).display());
    }
    if let Some(f) = &o.failure {
        return Err(Failure::Other(format!(
            "the simulation stopped at t = {} s: {}",
            f.t, f.why
        )));
    }
    Ok(())
}

fn print_summary(prep: &Prepared, controller: &str, sc: &Scenario, o: &Outcome, elapsed: f64) {
    let unit = |i: usize| {
        if prep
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
        "simulated `{controller}` on `{}` with its generated code: {} s, step {} s, {} steps in {:.2} s",
        prep.arm.name, sc.duration, sc.dt, o.steps, elapsed
    );
    println!(
        "{:<14} {:>14} {:>14} {:>14}",
        "joint", "final |e|", "max |e|", "peak |τ|"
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

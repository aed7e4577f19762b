//! `armgen generate FILE -o DIR` into a new or empty directory: a whole crate, ready to build.
//!
//! ```text
//! DIR/Cargo.toml             package NAME, depends on the armgen runtime of this checkout (path)
//! DIR/arm.toml               a copy of the description it was generated from
//! DIR/src/lib.rs             `pub mod NAME;` (no_std without the default feature `std`)
//! DIR/src/NAME/…             mod.rs, dynamics.rs, controllers/ (the chosen ones)
//! DIR/examples/simulate.rs   the report scenario of each chosen controller, simulated
//! DIR/README.md              how to build, use and regenerate it
//! ```
//!
//! The runtime is depended on by path because it is not published on crates.io: the path is the
//! `runtime/` folder of the armgen checkout this binary was built from, made absolute.

use crate::Failure;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, Gains, Needs, Shape};
use armgen_gen::model::Arm;
use armgen_gen::write::OutFile;
use armgen_reports::scenario::Scenario;
use armgen_reports::theory::{self, Context};
use armgen_reports::trajectory::Trajectory;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The controllers chosen by `--controllers` (every applicable one by default).
pub fn select(
    arm: &Arm,
    names: Option<&[String]>,
) -> Result<Vec<&'static ControllerSpec>, Failure> {
    let Some(names) = names else {
        return Ok(controllers::CATALOGUE
            .iter()
            .filter(|c| c.applies_to(arm))
            .collect());
    };
    let mut out: Vec<&'static ControllerSpec> = Vec::new();
    for name in names {
        let name = name.trim();
        if name.is_empty() {
            return Err(Failure::arg(
                "--controllers",
                "`--controllers` has an empty entry",
                format!(
                    "give comma-separated slugs without spaces, e.g. `--controllers dcal,slotine-li`; one of: {}",
                    controllers::slugs().join(", ")
                ),
            ));
        }
        let spec = controllers::CATALOGUE
            .iter()
            .find(|c| c.slug == name)
            .ok_or_else(|| {
                Failure::arg(
                    "--controllers",
                    format!("unknown controller `{name}`"),
                    format!("one of: {}", controllers::slugs().join(", ")),
                )
            })?;
        if !spec.applies_to(arm) {
            return Err(Failure::arg(
                "--controllers",
                format!("`{name}` does not apply to `{}`", arm.name),
                "see `armgen list` for what each controller needs (motors, elastic joints)",
            ));
        }
        if !out.iter().any(|c| c.slug == spec.slug) {
            out.push(spec);
        }
    }
    // Catalogue order, whatever the order given.
    out.sort_by_key(|s| {
        controllers::CATALOGUE
            .iter()
            .position(|c| c.slug == s.slug)
            .unwrap_or(usize::MAX)
    });
    Ok(out)
}

/// Whether `dir` does not exist yet or is an empty directory.
pub fn is_new_or_empty(dir: &Path) -> bool {
    match std::fs::read_dir(dir) {
        Ok(mut entries) => entries.next().is_none(),
        Err(_) => !dir.exists(),
    }
}

/// The armgen runtime the generated crate depends on: `runtime/` of this checkout.
pub fn runtime_path() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../runtime");
    p.canonicalize().unwrap_or(p)
}

/// Every file of the crate for `arm`, with the controllers `selected`. The example simulates
/// each controller's report scenario, or `scenario` if given (`armgen simulate --duration`).
pub fn crate_files(
    arm: &Arm,
    source: &Path,
    text: &str,
    command: &str,
    selected: &[&'static ControllerSpec],
    gains: Option<&GainInput>,
    scenario: Option<&Scenario>,
) -> Vec<OutFile> {
    let g = armgen_gen::generate::generate(arm, command);
    let name = &arm.name;
    let module = |p: &Path| PathBuf::from("src").join(name).join(p);
    let mut files = Vec::new();
    for f in g.files {
        let keep = match f.path.to_str() {
            Some("controllers/mod.rs") => false,
            Some(p) if p.starts_with("controllers/") => selected
                .iter()
                .any(|s| p == format!("controllers/{}.rs", s.module())),
            _ => true,
        };
        if keep {
            files.push(OutFile {
                path: module(&f.path),
                contents: f.contents,
            });
        }
    }
    files.push(OutFile {
        path: module(Path::new("controllers/mod.rs")),
        contents: controllers_mod(arm, selected, command),
    });
    let ext = source
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("toml");
    let desc = format!("arm.{ext}");
    files.push(OutFile {
        path: desc.clone().into(),
        contents: text.to_string(),
    });
    files.push(OutFile {
        path: "Cargo.toml".into(),
        contents: cargo_toml(name, command),
    });
    files.push(OutFile {
        path: "src/lib.rs".into(),
        contents: format!(
            "// Generated by `{command}`, do not edit.\n\
             //! The arm `{name}` (from `{desc}`), generated by armgen: its dynamics ([`{name}::Model`]\n\
             //! implements `armgen::Dynamics`) and controllers ([`{name}::controllers`]).\n\
             //!\n\
             //! `no_std` without the default feature `std` (the generated code needs no heap).\n\
             #![cfg_attr(not(feature = \"std\"), no_std)]\n\
             #![forbid(unsafe_code)]\n\n\
             #[rustfmt::skip]\n\
             pub mod {name};\n"
        ),
    });
    let ctx = Context::new(arm, &g.dynamics);
    files.push(OutFile {
        path: "examples/simulate.rs".into(),
        contents: example(arm, &ctx, selected, command, gains, scenario),
    });
    files.push(OutFile {
        path: "README.md".into(),
        contents: readme(arm, selected, command),
    });
    files.sort_by(|a, b| a.path.cmp(&b.path));
    files
}

/// `controllers/mod.rs` for the selected controllers (the module generator's format).
fn controllers_mod(arm: &Arm, specs: &[&ControllerSpec], command: &str) -> String {
    let mut s = format!(
        "// Generated by `{command}`, do not edit.\n\
         //! Controllers for the arm `{name}`, instantiated from the armgen catalogue templates.\n\
         //! Each implements `armgen::Controller<{dof}>`; see `docs/controllers/` of armgen for the theorems.\n",
        name = arm.name,
        dof = arm.dof()
    );
    for spec in specs {
        let _ = write!(
            s,
            "\n/// {title} (`{slug}`).\n#[rustfmt::skip]\npub mod {module};\npub use {module}::{ty};\n",
            title = spec.title,
            slug = spec.slug,
            module = spec.module(),
            ty = spec.type_name
        );
    }
    s
}

fn cargo_toml(name: &str, command: &str) -> String {
    let runtime = runtime_path().display().to_string();
    let runtime = serde_json::to_string(&runtime).unwrap_or_else(|_| "\"../runtime\"".into());
    format!(
        "# Generated by `{command}`.\n\
         # Edit freely: `armgen generate arm.toml -o src/{name}` regenerates only the module.\n\
         [package]\n\
         name = \"{name}\"\n\
         version = \"0.1.0\"\n\
         edition = \"2021\"\n\
         publish = false\n\n\
         [dependencies]\n\
         # The armgen runtime (traits, state types, nalgebra re-export), by path: it is not on\n\
         # crates.io. This is the runtime/ folder of the armgen checkout that generated the crate;\n\
         # change the path if the checkout moves.\n\
         armgen = {{ path = {runtime}, default-features = false }}\n\n\
         [features]\n\
         # Without `std` the crate is `no_std` (the generated code needs neither std nor a heap).\n\
         default = [\"std\"]\n\
         std = []\n\n\
         # A workspace of its own, so that the crate builds wherever it is generated.\n\
         [workspace]\n"
    )
}

fn f64_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// The lookup table of resolved gains: `(name, i, j, value)` for every entry the generated
/// `Gains::from_fn` reads.
fn gain_table(spec: &ControllerSpec, gains: &Gains, n: usize, p: usize) -> String {
    let mut s = String::new();
    for g in spec.gains {
        let entries: Vec<(usize, usize)> = match g.shape {
            Shape::Scalar => vec![(0, 0)],
            Shape::Diagonal => (0..n).map(|i| (i, i)).collect(),
            Shape::ParamDiagonal => (0..p).map(|i| (i, i)).collect(),
            Shape::Matrix => (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).collect(),
        };
        for (i, j) in entries {
            let _ = writeln!(
                s,
                "        ({:?}, {i}, {j}, {:?}),",
                g.name,
                gains.get(g.name, i, j)
            );
        }
    }
    s
}

/// `examples/simulate.rs`: one run per chosen controller, the scenario of its report.
/// `gains`, if given, are those of the only selected controller (already checked).
fn example(
    arm: &Arm,
    ctx: &Context<'_>,
    selected: &[&ControllerSpec],
    command: &str,
    gains: Option<&GainInput>,
    scenario: Option<&Scenario>,
) -> String {
    let name = &arm.name;
    let (n, p) = (arm.dof(), arm.params.len());
    let mut runs = String::new();
    let mut calls = String::new();
    for spec in selected {
        let Some(th) = theory::theory(spec.slug) else {
            continue;
        };
        if spec.needs != Needs::Rigid {
            let _ = writeln!(
                calls,
                "    println!(\"{}: not simulated by this example (it needs the motor or elasticity states)\");",
                spec.slug
            );
            continue;
        }
        let defaults = th.default_gains_for(ctx);
        let (input, which) = match gains {
            Some(g) => (g, "the gains given to `armgen generate --gains`"),
            None => (
                &defaults,
                "the example gains of its report (`armgen list SLUG`)",
            ),
        };
        let Ok(gains) = Gains::resolve(spec, n, p, input) else {
            continue;
        };
        let sc = scenario.cloned().unwrap_or_else(|| th.scenario(arm));
        let (amp, off, phase, period) = match &sc.trajectory {
            Trajectory::Sinusoid {
                amplitude,
                offset,
                phase,
                period,
            } => (amplitude.clone(), offset.clone(), phase.clone(), *period),
            Trajectory::SetPoint { q } => (vec![0.0; n], q.clone(), vec![0.0; n], 1.0),
        };
        let module = spec.module();
        let ty = if spec.slug == "rcl" {
            format!("{}::<{}>", spec.type_name, theory::rcl::MEMORY_SLOTS)
        } else {
            spec.type_name.to_string()
        };
        let _ = write!(
            runs,
            r#"
/// `{slug}` with {which}.
fn {module}() -> bool {{
    const GAINS: &[(&str, usize, usize, f64)] = &[
{table}    ];
    let sc = Scenario {{
        duration: {duration:?},
        dt: {dt:?},
        amplitude: {amp},
        offset: {off},
        phase: {phase},
        period: {period:?},
        theta_plant: {theta_plant},
        theta_hat: {theta_hat},
        q0: {q0},
        qd0: {qd0},
        disturbance: {dist},
        disturbance_freq: {dfreq:?},
        record_every: {every},
    }};
    let gains = c::{module}::Gains::from_fn(|name, i, j| lookup(GAINS, name, i, j));
    let mut controller = Box::new(c::{ty}::new(gains, Vector::<PARAMS>::from(sc.theta_hat)));
    run("{slug}", &sc, controller.as_mut())
}}
"#,
            slug = spec.slug,
            which = which.replace("SLUG", spec.slug),
            table = gain_table(spec, &gains, n, p),
            duration = sc.duration,
            dt = sc.dt,
            amp = f64_list(&amp),
            off = f64_list(&off),
            phase = f64_list(&phase),
            theta_plant = f64_list(&sc.theta_plant),
            theta_hat = f64_list(&sc.theta_hat),
            q0 = f64_list(&sc.q0),
            qd0 = f64_list(&sc.qd0),
            dist = f64_list(&sc.disturbance),
            dfreq = sc.disturbance_freq,
            every = sc.record_every.max(1),
        );
        let _ = writeln!(calls, "    ok &= {module}();");
    }
    format!(
        r#"// Generated by `{command}`; edit freely.
//! Simulates the closed loop of each generated controller on the generated plant, with the
//! scenario of its armgen report (trajectory, initial error, parameter error, disturbance):
//! classical RK4, the command held over each step. Prints the tracking errors and torque peaks.
//!
//! `cargo run --release --example simulate`

use armgen::{{Controller, Desired, Dynamics, State}};
use {name}::{name}::{{controllers as c, Model, DOF, PARAMS}};

type Vector<const K: usize> = armgen::nalgebra::SVector<f64, K>;

struct Scenario {{
    duration: f64,
    dt: f64,
    amplitude: [f64; DOF],
    offset: [f64; DOF],
    phase: [f64; DOF],
    period: f64,
    theta_plant: [f64; PARAMS],
    theta_hat: [f64; PARAMS],
    q0: [f64; DOF],
    qd0: [f64; DOF],
    disturbance: [f64; DOF],
    disturbance_freq: f64,
    record_every: usize,
}}

/// Samples of a run, kept only when the environment variable `ARMGEN_SAMPLES` names a folder:
/// `armgen report` sets it to read the closed loop of this compiled code back (`<slug>.json`).
#[derive(Default)]
struct Samples {{
    t: Vec<f64>,
    q: Vec<Vector<DOF>>,
    q_des: Vec<Vector<DOF>>,
    qd_des: Vec<Vector<DOF>>,
    e: Vec<Vector<DOF>>,
    tau: Vec<Vector<DOF>>,
}}

impl Samples {{
    /// Writes `dir/<slug>.json` (`stopped`: when the run stopped early, s).
    fn write(&self, dir: &std::path::Path, slug: &str, stopped: Option<f64>) -> std::io::Result<()> {{
        let num = |x: f64| if x.is_finite() {{ format!("{{x:?}}") }} else {{ "null".to_string() }};
        let rows = |m: &[Vector<DOF>]| {{
            let rows: Vec<String> = m
                .iter()
                .map(|v| format!("[{{}}]", v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(",")))
                .collect();
            format!("[{{}}]", rows.join(","))
        }};
        let t: Vec<String> = self.t.iter().map(|&x| num(x)).collect();
        let json = format!(
            "{{{{\"t\":[{{}}],\"q\":{{}},\"q_des\":{{}},\"qd_des\":{{}},\"e\":{{}},\"tau\":{{}},\"stopped_at\":{{}}}}}}\n",
            t.join(","),
            rows(&self.q),
            rows(&self.q_des),
            rows(&self.qd_des),
            rows(&self.e),
            rows(&self.tau),
            stopped.map_or("null".to_string(), num)
        );
        std::fs::create_dir_all(dir)?;
        std::fs::write(dir.join(format!("{{slug}}.json")), json)
    }}
}}

fn lookup(table: &[(&str, usize, usize, f64)], name: &str, i: usize, j: usize) -> f64 {{
    table
        .iter()
        .find(|e| e.0 == name && e.1 == i && e.2 == j)
        .map_or(0.0, |e| e.3)
}}

/// q_d,i = offset_i + amplitude_i sin(ω t + phase_i) and its derivatives.
fn desired(sc: &Scenario, t: f64) -> Desired<DOF> {{
    let w = 2.0 * std::f64::consts::PI / sc.period;
    let d = |k: usize| {{
        Vector::<DOF>::from_fn(|i, _| {{
            let (s, co) = (w * t + sc.phase[i]).sin_cos();
            let a = sc.amplitude[i];
            match k {{
                0 => sc.offset[i] + a * s,
                1 => a * w * co,
                2 => -a * w * w * s,
                3 => -a * w.powi(3) * co,
                _ => a * w.powi(4) * s,
            }}
        }})
    }};
    Desired {{ q: d(0), qd: d(1), qdd: d(2), qddd: d(3), qdddd: d(4) }}
}}

/// Simulates one controller; false if the run stopped early.
fn run(slug: &str, sc: &Scenario, controller: &mut impl Controller<DOF>) -> bool {{
    let plant = Model {{ theta: Vector::<PARAMS>::from(sc.theta_plant) }};
    let mut s = State {{ q: Vector::from(sc.q0), qd: Vector::from(sc.qd0) }};
    let h = sc.dt;
    let steps = (sc.duration / h).round() as usize;
    let (mut max_e, mut peak_tau) = ([0.0f64; DOF], [0.0f64; DOF]);
    let mut final_e = 0.0;
    let record = std::env::var_os("ARMGEN_SAMPLES");
    let mut samples = Samples::default();
    let mut stopped = None;
    let started = std::time::Instant::now();
    for k in 0..=steps {{
        let t = k as f64 * h;
        let d = desired(sc, t);
        let tau = controller.step(t, h, &s, &d);
        let e = d.q - s.q;
        for i in 0..DOF {{
            max_e[i] = max_e[i].max(e[i].abs());
            peak_tau[i] = peak_tau[i].max(tau[i].abs());
        }}
        final_e = e.norm();
        if record.is_some() && (k % sc.record_every == 0 || k == steps) {{
            samples.t.push(t);
            samples.q.push(s.q);
            samples.q_des.push(d.q);
            samples.qd_des.push(d.qd);
            samples.e.push(e);
            samples.tau.push(tau);
        }}
        if k == steps {{
            break;
        }}
        let tau_d = Vector::<DOF>::from_fn(|i, _| {{
            sc.disturbance[i] * (sc.disturbance_freq * t + i as f64).sin()
        }});
        let u = tau - tau_d;
        let f = |q: &Vector<DOF>, qd: &Vector<DOF>| plant.forward_dynamics(q, qd, &u);
        // Classical RK4 with the command held over the step.
        let Some(a1) = f(&s.q, &s.qd) else {{ stopped = Some(t); break }};
        let (q2, v2) = (s.q + s.qd * (0.5 * h), s.qd + a1 * (0.5 * h));
        let Some(a2) = f(&q2, &v2) else {{ stopped = Some(t); break }};
        let (q3, v3) = (s.q + v2 * (0.5 * h), s.qd + a2 * (0.5 * h));
        let Some(a3) = f(&q3, &v3) else {{ stopped = Some(t); break }};
        let (q4, v4) = (s.q + v3 * h, s.qd + a3 * h);
        let Some(a4) = f(&q4, &v4) else {{ stopped = Some(t); break }};
        s.q += (s.qd + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
        s.qd += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
        if !s.q.iter().chain(s.qd.iter()).all(|x| x.is_finite()) {{
            stopped = Some(t + h);
            break;
        }}
    }}
    if let Some(dir) = &record {{
        if let Err(err) = samples.write(std::path::Path::new(dir), slug, stopped) {{
            eprintln!("{{slug}}: cannot write the samples into {{dir:?}}: {{err}}");
        }}
    }}
    if let Some(t) = stopped {{
        return stop(slug, t);
    }}
    println!(
        "{{slug}}: {{}} s in {{:.2}} s; final ‖e‖ = {{final_e:.3e}}; max |e_i| = {{}}; peak |τ_i| = {{}}",
        sc.duration,
        started.elapsed().as_secs_f64(),
        list(&max_e),
        list(&peak_tau)
    );
    true
}}

fn list(v: &[f64]) -> String {{
    let items: Vec<String> = v.iter().map(|x| format!("{{x:.3e}}")).collect();
    format!("[{{}}]", items.join(", "))
}}

fn stop(slug: &str, t: f64) -> bool {{
    println!("{{slug}}: the simulation stopped at t = {{t}} s (M not positive definite or the state not finite)");
    false
}}
{runs}
fn main() -> std::process::ExitCode {{
    println!("closed-loop simulations of `{name}` ({n} DOF, {p} uncertain parameters)");
    let mut ok = true;
{calls}    if ok {{
        std::process::ExitCode::SUCCESS
    }} else {{
        std::process::ExitCode::FAILURE
    }}
}}
"#
    )
}

fn readme(arm: &Arm, selected: &[&ControllerSpec], command: &str) -> String {
    let name = &arm.name;
    let list: Vec<String> = selected
        .iter()
        .map(|s| {
            format!(
                "- `{}` — {} (`{name}::controllers::{}`)",
                s.slug, s.title, s.type_name
            )
        })
        .collect();
    format!(
        "# {name}\n\n\
         Generated by `{command}` from `arm.toml` (a copy of the description): the arm's dynamics\n\
         (`{name}::Model`, an `armgen::Dynamics<{n}, {p}>`: M, C, G, F, inverse dynamics, regressors)\n\
         and these controllers (each an `armgen::Controller<{n}>`):\n\n{list}\n\n\
         ```sh\n\
         cargo build --release\n\
         cargo run --release --example simulate   # each controller's report scenario, simulated\n\
         ```\n\n\
         The generated code is allocation-free and panic-free, and `no_std` without the default\n\
         feature `std` (except the `rcl` controller, see `Cargo.toml`); it depends on the armgen\n\
         runtime by path (see `Cargo.toml`). Regenerate `src/{name}/` after editing the description with\n\
         `armgen generate arm.toml -o src/{name}` (a non-empty directory gets the module files\n\
         only, with every applicable controller). The verification report of a controller:\n\
         `armgen report arm.toml --controller SLUG -o reports`.\n",
        n = arm.dof(),
        p = arm.params.len(),
        list = list.join("\n")
    )
}

//! `armgen generate FILE -o DIR` into a new or empty directory: a whole crate, ready to build.
//!
//! ```text
//! DIR/Cargo.toml             package NAME, depends on the armgen runtime of this checkout (path);
//!                            feature `verify`: also on its verifier (armgen-reports, armgen-theory, armgen-gen)
//! DIR/arm.toml               a copy of the description it was generated from
//! DIR/src/lib.rs             `pub mod NAME;` (no_std without the default feature `std`)
//! DIR/src/NAME/…             mod.rs, dynamics.rs, controllers/ (the chosen ones)
//! DIR/examples/simulate.rs   the report scenario of each chosen controller, simulated
//! DIR/README.md              how to build, use and regenerate it
//! ```
//!
//! The example (its text is `simulate_example.rs.in`, a `format!` string) runs each chosen
//! controller's closed loop with the generated code and:
//!
//! * by default writes a simulation report per controller (`reports/NAME/SLUG-simulation.md`:
//!   gains, duration, step, final and maximum errors, torque peaks, where it stopped if it
//!   diverged), and says how to get the verified one. The crate then builds in seconds: its only
//!   dependency is the runtime, without its proc-macros.
//! * with `--features verify`, verifies each controller with its gains and writes the
//!   verification reports (`reports/NAME/SLUG.md|json|svg`, `index.md`) through
//!   `armgen_reports::report`, the function `armgen report` calls, with the samples of the
//!   compiled example handed over in memory: the same bytes as `armgen report arm.toml
//!   --controller SLUG --gains G -o reports` in DIR. Building the verifier (clarabel, faer) takes
//!   minutes, hence a feature.
//! * with `ARMGEN_SAMPLES=FOLDER` also writes each run's samples there: `armgen report` builds
//!   this crate for an arm that is not bundled and reads them (`generated_sim`).
//!
//! The checkout's crates are depended on by path because they are not published on crates.io:
//! the paths are folders of the armgen checkout this binary was built from, made absolute.

use crate::Failure;
use armgen_gen::controllers::{self, ControllerSpec, GainInput, Gains, Needs, Shape};
use armgen_gen::model::Arm;
use armgen_gen::write::OutFile;
use armgen_theory::scenario::Scenario;
use armgen_theory::trajectory::Trajectory;
use armgen_theory::{self as theory, Context};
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
    checkout_path("runtime")
}

/// The folder `name` of this checkout (a crate the generated crate depends on), absolute.
fn checkout_path(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(name);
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
    // Only `.toml` and `.urdf` are read; the name is written into the crate's code, so it is
    // one of those two whatever the source path holds.
    let urdf = source
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
    let ext = if urdf { "urdf" } else { "toml" };
    let desc = format!("arm.{ext}");
    // An overlay travels with the URDF it names, copied beside it as `arm.urdf`, and its copy
    // names that copy (`urdf = "arm.urdf"`), so that the crate stands alone. The description
    // was just loaded from `source`, so the URDF is readable.
    let overlay = (!urdf && armgen_gen::describe::is_overlay(text))
        .then(|| {
            let (rel, span) =
                armgen_gen::describe::urdf_path(&source.display().to_string(), text).ok()?;
            let u =
                std::fs::read_to_string(source.parent().unwrap_or(Path::new("")).join(rel)).ok()?;
            let copy = format!("{}\"arm.urdf\"{}", &text[..span.0], &text[span.1..]);
            Some((copy, u))
        })
        .flatten();
    let text = overlay.as_ref().map_or(text, |(copy, _)| copy.as_str());
    let overlay_urdf = overlay.as_ref().map(|(_, u)| u);
    files.push(OutFile {
        path: desc.clone().into(),
        contents: text.to_string(),
    });
    if let Some(u) = overlay_urdf {
        files.push(OutFile {
            path: "arm.urdf".into(),
            contents: u.clone(),
        });
    }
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
        contents: example(
            arm,
            &ctx,
            (&desc, text, overlay_urdf.is_some()),
            selected,
            command,
            gains,
            scenario,
        ),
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
    // A TOML basic string, every character TOML forbids raw escaped (the checkout's path can
    // hold anything).
    let path = |p: PathBuf| toml_string(&p.display().to_string());
    let runtime = path(runtime_path());
    let reports = path(checkout_path("reports"));
    let theory = path(checkout_path("theory"));
    let gen = path(checkout_path("gen"));
    format!(
        "# Generated by `{command}`.\n\
         # Edit freely: `armgen generate arm.toml -o src/{name}` regenerates only the module.\n\
         [package]\n\
         name = \"{name}\"\n\
         version = \"0.1.0\"\n\
         edition = \"2021\"\n\
         publish = false\n\
         # No build script, whatever lies beside this manifest.\n\
         build = false\n\n\
         [dependencies]\n\
         # The armgen runtime (traits, state types, nalgebra re-export), by path: it is not on\n\
         # crates.io. This is the runtime/ folder of the armgen checkout that generated the crate;\n\
         # change the paths if the checkout moves.\n\
         armgen = {{ path = {runtime}, default-features = false }}\n\
         # The verifier, for the `verify` feature only (same checkout).\n\
         armgen-reports = {{ path = {reports}, optional = true }}\n\
         armgen-theory = {{ path = {theory}, optional = true }}\n\
         armgen-gen = {{ path = {gen}, optional = true }}\n\n\
         [features]\n\
         # Without `std` the crate is `no_std` (the generated code needs neither std nor a heap).\n\
         default = [\"std\"]\n\
         std = []\n\
         # `cargo run --release --example simulate --features verify`: the example writes the\n\
         # verification reports (`armgen report`'s) instead of simulation reports. Off by default:\n\
         # the verifier (conic solver, linear algebra) takes minutes to build, the crate seconds.\n\
         verify = [\"std\", \"dep:armgen-reports\", \"dep:armgen-theory\", \"dep:armgen-gen\"]\n\n\
         # A workspace of its own, so that the crate builds wherever it is generated.\n\
         [workspace]\n"
    )
}

/// `s` as a TOML basic string: `"`, `\\` and every control character escaped.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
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

/// FNV-1a (64 bit) of `text`: the example's `verify` feature refuses a description that is not
/// the one its code was generated from. Not a security measure, so any stable hash does; the
/// same dozen lines are in the example.
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `examples/simulate.rs`: one run per chosen controller, the scenario of its report; without
/// the crate's `verify` feature it writes a simulation report per controller, with it the
/// verification reports (through `armgen_reports::report`, as `armgen report` does).
/// `gains`, if given, are those of the only selected controller (already checked).
fn example(
    arm: &Arm,
    ctx: &Context<'_>,
    (desc, text, overlay): (&str, &str, bool),
    selected: &[&ControllerSpec],
    command: &str,
    gains: Option<&GainInput>,
    scenario: Option<&Scenario>,
) -> String {
    let name = &arm.name;
    let (n, p) = (arm.dof(), arm.params.len());
    let mut runs = String::new();
    let mut entries = String::new();
    for spec in selected {
        let Some(th) = theory::theory(spec.slug) else {
            continue;
        };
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
        let which = which.replace("SLUG", spec.slug);
        let module = spec.module();
        let simulated = if spec.needs != Needs::Rigid {
            "None".to_string()
        } else {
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
            let ty = if spec.slug == "rcl" {
                format!("{}::<{}>", spec.type_name, theory::rcl::MEMORY_SLOTS)
            } else {
                spec.type_name.to_string()
            };
            let _ = write!(
                runs,
                r#"
/// `{slug}`: the generated controller with the gains `g(name, i, j)`, simulated in `sc`.
fn {module}(sc: &Scenario, g: &dyn Fn(&str, usize, usize) -> f64, record: bool) -> Outcome {{
    let gains = c::{module}::Gains::from_fn(|name, i, j| g(name, i, j));
    let mut controller = Box::new(c::{ty}::new(gains, Vector::<PARAMS>::from(sc.theta_hat)));
    run(sc, controller.as_mut(), record)
}}
"#,
                slug = spec.slug,
            );
            let table: String = gain_table(spec, &gains, n, p)
                .lines()
                .map(|l| format!("                {}\n", l.trim_start()))
                .collect();
            format!(
                r#"Some(Simulated {{
            gains: &[
{table}            ],
            scenario: Scenario {{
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
                difference: {difference},
                delay: {delay},
            }},
            simulate: {module},
        }})"#,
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
                difference = sc.sampling.velocity == armgen_gen::model::Velocity::Difference,
                delay = sc.sampling.delay,
            )
        };
        let _ = write!(
            entries,
            r#"    Entry {{
        slug: {slug:?},
        title: {title:?},
        which: {which:?},
        gain_arg: {gain_arg:?},
        simulated: {simulated},
    }},
"#,
            slug = spec.slug,
            title = spec.title,
            gain_arg = armgen_reports::report::gain_arg(&gains),
        );
    }
    let joints: Vec<String> = arm
        .bodies
        .iter()
        .map(|b| format!("{:?}", b.joint_name))
        .collect();
    let parse = if desc.ends_with(".urdf") {
        "armgen_gen::describe::parse_urdf(SOURCE, DESCRIPTION, &Default::default())"
    } else if overlay {
        "armgen_gen::describe::parse_overlay(SOURCE, DESCRIPTION, \"arm.urdf\", \
         include_str!(\"../arm.urdf\"), &Default::default())"
    } else {
        "armgen_gen::describe::parse_toml(SOURCE, DESCRIPTION)"
    };
    format!(
        include_str!("simulate_example.rs.in"),
        command = command,
        name = name,
        n = n,
        p = p,
        desc = desc,
        dir = armgen_reports::render::slug(name),
        hash = fnv1a(text),
        joints = joints.join(", "),
        effort = arm
            .bodies
            .iter()
            .map(|b| b
                .effort_limit
                .map_or("f64::INFINITY".to_string(), |e| format!("{e:?}")))
            .collect::<Vec<_>>()
            .join(", "),
        region_q = arm
            .region
            .q
            .iter()
            .map(|[lo, hi]| format!("[{}, {}]", literal(*lo), literal(*hi)))
            .collect::<Vec<_>>()
            .join(", "),
        region_qd = arm
            .region
            .qd
            .iter()
            .map(|b| literal(*b))
            .collect::<Vec<_>>()
            .join(", "),
        parse = parse,
        entries = entries,
        runs = runs,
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
         cargo run --release --example simulate                    # simulation reports\n\
         cargo run --release --example simulate --features verify  # verification reports\n\
         ```\n\n\
         The example simulates each controller's closed loop (the scenario of its armgen report)\n\
         with the generated code. By default it prints the errors and writes\n\
         `reports/{dir}/SLUG-simulation.md` (gains, final and maximum errors, torque peaks). With the\n\
         feature `verify` it also checks every condition of each controller's stability theorem\n\
         (certified model bounds, LMIs through a conic solver) and writes the verification reports\n\
         `reports/{dir}/SLUG.md|json|svg` and `index.md`: the same files as\n\
         `armgen report arm.toml --controller SLUG -o reports` with the same gains, the samples\n\
         coming from this crate's compiled code. The feature builds armgen's verifier (minutes the\n\
         first time; the crate alone builds in seconds).\n\n\
         The generated code is allocation-free and panic-free, and `no_std` without the default\n\
         feature `std` (except the `rcl` controller, see `Cargo.toml`); it depends on the armgen\n\
         runtime by path (see `Cargo.toml`). Regenerate `src/{name}/` after editing the description with\n\
         `armgen generate arm.toml -o src/{name}` (a non-empty directory gets the module files\n\
         only, with every applicable controller).\n",
        n = arm.dof(),
        p = arm.params.len(),
        dir = armgen_reports::render::slug(name),
        list = list.join("\n")
    )
}

/// `x` as a Rust `f64` expression (`{:?}` prints `inf`, which is not one).
fn literal(x: f64) -> String {
    match x {
        f64::INFINITY => "f64::INFINITY".into(),
        f64::NEG_INFINITY => "f64::NEG_INFINITY".into(),
        x => format!("{x:?}"),
    }
}

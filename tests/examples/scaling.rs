//! Scaling study: the DH chain of `armgen_tests::fixtures::dh_chain` for n = 2..20 links, with the
//! operation count of every generated function, the generation time, and the ns/call of the
//! generated `inverse_dynamics` and `mass_matrix`, against Featherstone's counts for the numeric
//! RNEA (93n−108 mul, 81n−100 add) and CRBA (10n²+22n−32 mul, 6n²+37n−43 add).
//!
//! ```sh
//! cargo run --release -p armgen-tests --example scaling            # table + docs/scaling.svg
//! ARMGEN_SCALING_NO_TIMING=1 cargo run --release -p armgen-tests --example scaling  # counts only
//! ```
//!
//! ns/call needs the generated code compiled: the example writes a throwaway crate (the two
//! functions of every chain and a timing loop) under `$CARGO_TARGET_DIR/scaling-bench`, builds it
//! in release with cargo (offline, the workspace's Cargo.lock) and parses what it prints.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use plotters::prelude::*;

const MAX_N: usize = 20;

struct Row {
    n: usize,
    gen_s: f64,
    counts: Vec<(&'static str, armgen_gen::sym::schedule::OpCount)>,
    /// (median, min) ns/call.
    id_ns: Option<(f64, f64)>,
    m_ns: Option<(f64, f64)>,
}

fn main() {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut rows = Vec::new();
    let mut sources = Vec::new();
    for n in 2..=MAX_N {
        let arm = armgen_tests::fixtures::dh_chain(n);
        // Generation time: derivation plus emission of the whole module, as `armgen generate`.
        let t = Instant::now();
        let g = armgen_gen::generate::generate(&arm, "scaling");
        let gen_s = t.elapsed().as_secs_f64();
        drop(g);
        let d = armgen_gen::dynamics::derive(&arm);
        let counts = armgen_gen::emit::op_counts(&d);
        sources.push(armgen_gen::emit::functions_module(
            &d,
            &["inverse_dynamics", "mass_matrix"],
        ));
        rows.push(Row {
            n,
            gen_s,
            counts,
            id_ns: None,
            m_ns: None,
        });
        eprintln!("n = {n}: generated in {gen_s:.2} s");
    }
    if std::env::var_os("ARMGEN_SCALING_NO_TIMING").is_none() {
        let timings = time_chains(&ws, &sources);
        for (row, (id, m)) in rows.iter_mut().zip(timings) {
            row.id_ns = Some(id);
            row.m_ns = Some(m);
        }
    }
    print_table(&rows);
    plot(&rows, &ws.join("docs/scaling.svg"));
    eprintln!("wrote docs/scaling.svg");
}

fn count(row: &Row, name: &str) -> armgen_gen::sym::schedule::OpCount {
    row.counts
        .iter()
        .find(|(k, _)| *k == name)
        .map(|(_, c)| *c)
        .expect("known function")
}

fn rnea_featherstone(n: usize) -> (i64, i64) {
    let n = n as i64;
    (93 * n - 108, 81 * n - 100)
}

fn crba_featherstone(n: usize) -> (i64, i64) {
    let n = n as i64;
    (10 * n * n + 22 * n - 32, 6 * n * n + 37 * n - 43)
}

fn print_table(rows: &[Row]) {
    let ns =
        |x: Option<(f64, f64)>| x.map_or("—".to_string(), |(m, lo)| format!("{m:.0} ({lo:.0})"));
    println!(
        "| n | gen s | inverse_dynamics mul+add | RNEA (F.) mul+add | ID ns median (min) | mass_matrix mul+add | CRBA (F.) mul+add | M ns median (min) | coriolis_matrix mul+add | gravity mul+add | regressor_sl mul+add | trig |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let id = count(r, "inverse_dynamics");
        let m = count(r, "mass_matrix");
        let c = count(r, "coriolis_matrix");
        let g = count(r, "gravity");
        let sl = count(r, "regressor_sl");
        let (rm, ra) = rnea_featherstone(r.n);
        let (cm, ca) = crba_featherstone(r.n);
        println!(
            "| {} | {:.2} | {}+{} | {rm}+{ra} | {} | {}+{} | {cm}+{ca} | {} | {}+{} | {}+{} | {}+{} | {} |",
            r.n,
            r.gen_s,
            id.mul,
            id.add,
            ns(r.id_ns),
            m.mul,
            m.add,
            ns(r.m_ns),
            c.mul,
            c.add,
            g.mul,
            g.add,
            sl.mul,
            sl.add,
            id.trig / 2,
        );
    }
}

/// Builds and runs the timing crate; (inverse_dynamics, mass_matrix) (median, min) ns/call per
/// chain.
#[allow(clippy::type_complexity)]
fn time_chains(ws: &Path, sources: &[String]) -> Vec<((f64, f64), (f64, f64))> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| ws.join("target"));
    let dir = target.join("scaling-bench");
    std::fs::create_dir_all(dir.join("src")).expect("scratch dir");
    let runtime = ws.join("runtime").canonicalize().expect("runtime crate");
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"armgen-scaling-bench\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
             [dependencies]\narmgen = {{ path = {:?}, default-features = false }}\n\n\
             [profile.release]\ncodegen-units = 16\n\n[workspace]\n",
            runtime.display().to_string()
        ),
    )
    .expect("write Cargo.toml");
    std::fs::copy(ws.join("Cargo.lock"), dir.join("Cargo.lock")).expect("copy Cargo.lock");
    let mut main = String::from(
        "//! Generated by the armgen-tests `scaling` example.\n\
         use armgen::nalgebra::SVector;\nuse std::hint::black_box;\nuse std::time::Instant;\n\n\
         /// (median, min) over 15 batches of ns per call.\n\
         fn time<F: FnMut()>(mut f: F) -> (f64, f64) {\n\
         \x20   let mut calls = 1u64;\n\
         \x20   loop {\n\
         \x20       let t = Instant::now();\n\
         \x20       for _ in 0..calls { f(); }\n\
         \x20       if t.elapsed().as_secs_f64() > 0.02 { break; }\n\
         \x20       calls *= 2;\n\
         \x20   }\n\
         \x20   let mut v: Vec<f64> = (0..15).map(|_| {\n\
         \x20       let t = Instant::now();\n\
         \x20       for _ in 0..calls { f(); }\n\
         \x20       t.elapsed().as_secs_f64() * 1e9 / calls as f64\n\
         \x20   }).collect();\n\
         \x20   v.sort_by(|a, b| a.total_cmp(b));\n\
         \x20   (v[7], v[0])\n\
         }\n\n",
    );
    for (k, src) in sources.iter().enumerate() {
        let n = k + 2;
        std::fs::write(dir.join(format!("src/chain_{n}.rs")), src).expect("write module");
        writeln!(main, "mod chain_{n};").unwrap();
    }
    main.push_str("\nfn main() {\n");
    for k in 0..sources.len() {
        let n = k + 2;
        // Fixed pseudo-random state, the same recipe for every n; θ = 1 kg payload.
        writeln!(
            main,
            "    {{\n\
             \x20       use chain_{n} as c;\n\
             \x20       let q = SVector::<f64, {n}>::from_fn(|i, _| ((i as f64) * 0.7).sin() * 2.5);\n\
             \x20       let qd = SVector::<f64, {n}>::from_fn(|i, _| ((i as f64) * 1.3 + 0.5).cos());\n\
             \x20       let qdd = SVector::<f64, {n}>::from_fn(|i, _| ((i as f64) * 0.4 + 1.0).sin() * 3.0);\n\
             \x20       let th = SVector::<f64, {{ c::PARAMS }}>::repeat(1.0);\n\
             \x20       let id = time(|| {{ black_box(c::inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd), black_box(&th))); }});\n\
             \x20       let m = time(|| {{ black_box(c::mass_matrix(black_box(&q), black_box(&th))); }});\n\
             \x20       println!(\"{n} {{}} {{}} {{}} {{}}\", id.0, id.1, m.0, m.1);\n\
             \x20   }}"
        )
        .unwrap();
    }
    main.push_str("}\n");
    std::fs::write(dir.join("src/main.rs"), main).expect("write main");
    eprintln!("building the timing crate in {}", dir.display());
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["run", "--release", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", dir.join("target"))
        .output()
        .expect("run cargo");
    if !out.status.success() {
        panic!(
            "timing crate failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    String::from_utf8(out.stdout)
        .expect("utf-8")
        .lines()
        .map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect();
            ((v[1], v[2]), (v[3], v[4]))
        })
        .collect()
}

/// A plotted line: label, colour, value per row.
type Series<'a> = (&'static str, RGBColor, Box<dyn Fn(&Row) -> f64 + 'a>);

fn plot(rows: &[Row], path: &Path) {
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE).unwrap();
    let (left, right) = root.split_horizontally(450);
    let ops = |r: &Row, name: &str| count(r, name).arithmetic() as f64;
    let max_ops = rows
        .iter()
        .map(|r| {
            let (cm, ca) = crba_featherstone(r.n);
            ops(r, "mass_matrix").max((cm + ca) as f64)
        })
        .fold(0.0, f64::max);
    let mut ch = ChartBuilder::on(&left)
        .caption("operations (mul + add) vs n", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(2f64..MAX_N as f64, 0f64..max_ops * 1.05)
        .unwrap();
    ch.configure_mesh().x_desc("n").draw().unwrap();
    let series: [Series; 4] = [
        (
            "inverse_dynamics (ours)",
            RED,
            Box::new(|r| ops(r, "inverse_dynamics")),
        ),
        (
            "RNEA (Featherstone)",
            RGBColor(255, 160, 160),
            Box::new(|r| {
                let (a, b) = rnea_featherstone(r.n);
                (a + b) as f64
            }),
        ),
        (
            "mass_matrix (ours)",
            BLUE,
            Box::new(|r| ops(r, "mass_matrix")),
        ),
        (
            "CRBA (Featherstone)",
            RGBColor(150, 150, 255),
            Box::new(|r| {
                let (a, b) = crba_featherstone(r.n);
                (a + b) as f64
            }),
        ),
    ];
    for (label, color, f) in series {
        ch.draw_series(LineSeries::new(
            rows.iter().map(|r| (r.n as f64, f(r))),
            color.stroke_width(2),
        ))
        .unwrap()
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], color));
    }
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .unwrap();

    let have_ns = rows.iter().all(|r| r.id_ns.is_some());
    let max_ns = rows
        .iter()
        .map(|r| {
            r.id_ns
                .map_or(0.0, |t| t.1)
                .max(r.m_ns.map_or(0.0, |t| t.1))
        })
        .fold(1.0, f64::max);
    let max_gen = rows.iter().map(|r| r.gen_s).fold(0.0, f64::max);
    let caption = if have_ns {
        "min ns/call vs n (generation s × 100 dashed)"
    } else {
        "generation time (s) vs n"
    };
    let ymax = if have_ns {
        max_ns.max(max_gen * 100.0)
    } else {
        max_gen
    };
    let mut ch = ChartBuilder::on(&right)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(2f64..MAX_N as f64, 0f64..ymax * 1.05)
        .unwrap();
    ch.configure_mesh().x_desc("n").draw().unwrap();
    if have_ns {
        ch.draw_series(LineSeries::new(
            rows.iter().map(|r| (r.n as f64, r.id_ns.unwrap().1)),
            RED.stroke_width(2),
        ))
        .unwrap()
        .label("inverse_dynamics ns")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], RED));
        ch.draw_series(LineSeries::new(
            rows.iter().map(|r| (r.n as f64, r.m_ns.unwrap().1)),
            BLUE.stroke_width(2),
        ))
        .unwrap()
        .label("mass_matrix ns")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], BLUE));
    }
    let scale = if have_ns { 100.0 } else { 1.0 };
    ch.draw_series(DashedLineSeries::new(
        rows.iter().map(|r| (r.n as f64, r.gen_s * scale)),
        6,
        4,
        BLACK.stroke_width(1),
    ))
    .unwrap()
    .label(if have_ns {
        "generation time (s) × 100"
    } else {
        "generation time (s)"
    })
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], BLACK));
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .unwrap();
    root.present().unwrap();
}

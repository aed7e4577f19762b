//! Checks one controller on one arm for several gain sets in one process, so that the model
//! bounds (minutes on a 6-DOF arm) are computed once: the way to search for gains that pass
//! before running `armgen report` with them. Prints each set's verdict and its failing
//! conditions; writes nothing.
//!
//! `cargo run --release -p armgen-sim --example gain_sweep -- <arm.toml> <controller> 'k=v,...' ...`
use armgen_gen::controllers::gains::parse_assignments;
use armgen_sim::suite::{report_with, simulate_prepared, Prepared};
use armgen_theory::Context;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [file, slug, sets @ ..] = args.as_slice() else {
        eprintln!("usage: gain_sweep <arm.toml> <controller> 'k=v,...' ...");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(file).expect("readable description");
    let (arm, _) =
        armgen_gen::describe::load(std::path::Path::new(file)).expect("valid description");
    let prep = Prepared::new(arm, file, &text);
    let ctx = Context::new(&prep.arm, &prep.dynamics);
    let sets: Vec<Option<&String>> = if sets.is_empty() {
        vec![None]
    } else {
        sets.iter().map(Some).collect()
    };
    for set in sets {
        let given = set.map(|s| parse_assignments(s).expect("gains parse"));
        let t0 = std::time::Instant::now();
        match report_with(&prep, &ctx, slug, given.as_ref(), &|th, g, sc| {
            simulate_prepared(&prep, th, g, sc)
        }) {
            Ok(r) => {
                let failing: Vec<String> = r
                    .conditions
                    .iter()
                    .filter(|c| c.verdict != armgen_certify::verdict::Verdict::Pass)
                    .map(|c| {
                        format!(
                            "{:?} {} (lhs {:.6}, rhs {:.6})",
                            c.verdict, c.name, c.lhs, c.rhs
                        )
                    })
                    .collect();
                let passed = r.conditions.len() - failing.len();
                let max_e = r
                    .simulation
                    .as_ref()
                    .map(|s| s.e.iter().flatten().fold(0.0f64, |m, &x| m.max(x.abs())));
                println!(
                    "{} | {passed}/{} | max|e| {max_e:?} | {:.1} s\n  {}",
                    r.regenerate,
                    r.conditions.len(),
                    t0.elapsed().as_secs_f64(),
                    failing.join("\n  ")
                );
            }
            Err(e) => println!("{set:?}: error {e:?}"),
        }
    }
}

//! Generation time and operation counts of the generated functions, for the bundled arms and for
//! random serial chains of n links: `cargo run --release -p armgen-tests --example gen_time`.

use std::time::Instant;

fn row(label: &str, arm: &armgen_gen::model::Arm) {
    let t = Instant::now();
    let g = armgen_gen::generate::generate(arm, "x");
    let secs = t.elapsed().as_secs_f64();
    let counts = armgen_gen::emit::op_counts(&g.dynamics);
    let cells: Vec<String> = counts
        .iter()
        .map(|(_, c)| format!("{}+{}", c.mul, c.add))
        .collect();
    println!(
        "| {label} | {} | {} | {secs:.2} | {} |",
        arm.dof(),
        arm.params.len(),
        cells.join(" | ")
    );
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/src");
    let probe = armgen_tests::fixtures::random_arm(2, 2, false);
    let names: Vec<&str> = armgen_gen::emit::op_counts(&armgen_gen::dynamics::derive(&probe))
        .iter()
        .map(|(n, _)| *n)
        .collect();
    println!("| arm | DOF | θ | gen s | {} |", names.join(" | "));
    println!("|---|---|---|---|{}", "---|".repeat(names.len()));
    for file in [
        "two_link/arm.toml",
        "rled_one_link/arm.toml",
        "rlfj_one_link/arm.toml",
        "puma560/arm.toml",
        "panda/arm.urdf",
    ] {
        let (arm, _) = armgen_gen::describe::load(&root.join(file)).expect("bundled arm");
        row(&arm.name, &arm);
    }
    let max_n: usize = std::env::var("ARMGEN_MAX_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    for n in (2..=max_n).step_by(2) {
        row(
            &format!("random chain {n}"),
            &armgen_tests::fixtures::random_arm(n as u64, n, false),
        );
    }
}

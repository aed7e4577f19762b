//! Re-renders the checked-in reports of one arm from their JSON, after a change of the report
//! layout only (a new row, a new column, a new JSON field with its default): the JSON holds
//! every number exactly and the renderers are pure, so the files are those a regeneration
//! would write, without recomputing the certified bounds (minutes per report on the PUMA 560).
//! A change of what is computed needs the real regeneration (`scripts/regenerate_reports.sh`).
//!
//! ```sh
//! cargo run --release -p armgen-reports --example rerender -- reports/out puma560
//! ```

use armgen_reports::render::{Report, SCHEMA_VERSION};
use armgen_reports::report::output_files;
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [out, arm] = args.as_slice() else {
        eprintln!("usage: rerender <output folder> <arm>");
        std::process::exit(2);
    };
    let out = Path::new(out);
    let mut reports = Vec::new();
    let mut paths: Vec<_> = std::fs::read_dir(out.join(arm))
        .unwrap_or_else(|e| panic!("{}: {e}", out.join(arm).display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    for p in &paths {
        let text = std::fs::read_to_string(p).unwrap();
        let mut r: Report =
            serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        r.provenance.schema_version = SCHEMA_VERSION;
        reports.push(r);
    }
    let written = armgen_gen::write::write_all(out, &output_files(out, arm, &reports)).unwrap();
    println!(
        "{} report(s) of `{arm}` re-rendered, {} file(s) written",
        reports.len(),
        written.len()
    );
}

//! Regenerates the bundled arms' code under `generated/src/` exactly as
//! `armgen generate generated/src/<arm>/arm.<toml|urdf> -o generated/src/<arm>` does, without
//! building the CLI: the CLI links the report suite, which links the generated code, so after a
//! catalogue change the CLI cannot be built until the code is regenerated.
//!
//! Run from the workspace root: `cargo run --release -p armgen-gen --example regen_bundled`.

use std::path::Path;

fn main() {
    for (arm, file) in [
        ("two_link", "arm.toml"),
        ("rled_one_link", "arm.toml"),
        ("rlfj_one_link", "arm.toml"),
        ("puma560", "arm.toml"),
        ("panda", "arm.urdf"),
    ] {
        let dir = format!("generated/src/{arm}");
        let source = format!("{dir}/{file}");
        let (model, _) = armgen_gen::describe::load(Path::new(&source))
            .unwrap_or_else(|e| panic!("`{source}`: {}", e.message));
        let cmd = armgen_gen::generate::command(&source, &dir);
        let g = armgen_gen::generate::generate(&model, &cmd);
        let written = armgen_gen::write::write_all(Path::new(&dir), &g.files)
            .unwrap_or_else(|e| panic!("cannot write `{dir}`: {e}"));
        println!(
            "generated `{arm}`: {} file(s) written, {} unchanged",
            written.len(),
            g.files.len() - written.len()
        );
    }
}

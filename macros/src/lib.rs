//! armgen's proc-macros, re-exported by the runtime crate `armgen` (feature `macros`, on by
//! default). Thin wrappers: they parse their input with `syn` and call
//! [`armgen_gen::macro_api`], where the real work is done and tested as ordinary code.

extern crate proc_macro;

use proc_macro::TokenStream;

/// Generates an arm's dynamics module at compile time from its description.
///
/// ```ignore
/// armgen::arm!(pub mod two_link = "arms/two_link.toml");
///
/// let m = two_link::mass_matrix(&q, &theta);
/// ```
///
/// The syntax is a module declaration, optionally with outer attributes (doc comments, `cfg`, ...)
/// and a visibility, whose body is a string literal: the path of a `.toml` or `.urdf` description,
/// relative to the directory of the invoking crate's `Cargo.toml` (`CARGO_MANIFEST_DIR`) unless
/// absolute. The module holds exactly the items `armgen generate` writes to `dynamics.rs` for that
/// description; cargo rebuilds the crate when the description changes. The expansion uses
/// `armgen::…` paths, so the crate must depend on `armgen`.
///
/// A bad description is a compile error at the path literal naming the file, line and column of
/// the problem (`` error in `arm.toml` at 12:9: ... ``); the module is then still declared (empty),
/// so `use two_link::*;` elsewhere adds no second error.
#[proc_macro]
pub fn arm(input: TokenStream) -> TokenStream {
    let manifest_dir = std::env::var("CARGO_MANIFEST_DIR").ok();
    armgen_gen::macro_api::expand_arm(input.into(), manifest_dir.as_deref()).into()
}

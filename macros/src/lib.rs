//! armgen's proc-macros, re-exported by the runtime crate `armgen` (feature `macros`, on by
//! default). Thin wrappers: they parse their input with `syn` and call
//! [`armgen_gen::macro_api`] / [`armgen_theory::macro_api`], where the real work is done and
//! tested as ordinary code.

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

/// Instantiates a catalogue controller for an arm, checked at compile time.
///
/// ```ignore
/// armgen::arm!(pub mod two_link = "arms/two_link.toml");
///
/// let mut ctl = armgen::controller!(crate::two_link @ "arms/two_link.toml",
///     computed_torque { kp: 100.0, kv: 20.0 }, period = 0.0005);
/// let tau = armgen::Controller::step(&mut ctl, t, dt, &state, &desired);
/// ```
///
/// The arm's module path, `@`, its description (relative to the crate's `Cargo.toml`), then the
/// controller's module name (`computed_torque`, `pd_gravity`, `slotine_li`, ...; see `armgen list`)
/// with its gains: numbers, `[..]` lists (a diagonal, or one entry per uncertain parameter) or
/// `[[..], ..]` matrices; a number for a diagonal gain means that multiple of the identity.
///
/// Refuses to compile, with the error at the offending gain, when a gain is unknown, missing, of
/// the wrong shape or sign, or when a stability condition of the controller's theorem fails or
/// cannot be verified for this arm (the same checks, certified bounds and LMIs as `armgen
/// report`); and, with the error at the period (or the controller's name), when the loop sampled
/// at the control period is not certified: the arm's `control_period`, 1 ms when it declares
/// none, or `period = SECONDS` after the gains. The sampled loop is checked as implemented with
/// q̇ measured and no computation delay unless `velocity = "difference"` (q̇ from the backward
/// difference of the sampled q) or `delay = 1` (the command of a sample acts from the next one)
/// says otherwise. Further options after the gains: `continuous_only`
/// checks the theorem and skips the sampled loop (armgen models the sampled loops of the
/// computed-torque and PD designs, not those of the adaptive laws); `unverified` keeps the shape
/// and sign checks and skips every stability check. A passing instance expands to the
/// controller's constructor with the gains as literals and θ̂ = the nominal parameters.
#[proc_macro]
pub fn controller(input: TokenStream) -> TokenStream {
    let manifest_dir = std::env::var("CARGO_MANIFEST_DIR").ok();
    armgen_theory::macro_api::expand_controller(input.into(), manifest_dir.as_deref()).into()
}

//! The bundled arms: each folder holds a description (`arm.toml` or `arm.urdf`) next to the code
//! generated from it (`mod.rs`, `dynamics.rs`). Regenerate one with
//! `cargo run -p armgen-cli -- generate generated/src/<arm>/arm.toml -o generated/src/<arm>`;
//! the workspace test `freshness` fails when a checked-in file is stale.

#![no_std]
#![forbid(unsafe_code)]
// Panic-prone constructs are errors in the generated code (the reliability issue): no runtime
// indexing or slicing, no `unwrap`/`expect`, no `panic!`.
#![deny(
    clippy::indexing_slicing,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic
)]

/// The book's two-link planar arm (Lewis, Dawson, Abdallah, Example 3.2.2), masses uncertain.
#[rustfmt::skip]
pub mod two_link;

/// One-link rigid arm driven by a brushed DC motor (RLED).
#[rustfmt::skip]
pub mod rled_one_link;

/// One-link arm with an elastic joint (RLFJ).
#[rustfmt::skip]
pub mod rlfj_one_link;

/// The PUMA 560, 6 DOF (Armstrong, Khatib & Burdick 1986 data, standard DH).
#[rustfmt::skip]
pub mod puma560;

/// The Franka Emika Panda, 7 DOF, from a URDF written from published data (Gaz et al. 2019).
#[rustfmt::skip]
pub mod panda;

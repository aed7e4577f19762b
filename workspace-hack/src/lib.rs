//! Feature unification only: no code. See `Cargo.toml` for why this crate exists.
#![no_std]

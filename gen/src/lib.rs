//! armgen-gen: arm description → validated model → symbolic expressions → dynamics → Rust code.
//!
//! Stages, one module each: [`describe`] (TOML / DH / URDF with source spans) → [`model`]
//! (validated kinematic tree, affine inertial parameters) → [`sym`] (hash-consed expression DAG)
//! → [`dynamics`] (RNEA, Christoffel, regressors, base parameters) → [`emit`] (Rust source);
//! [`controllers`]: the controller catalogue, gain checks and templates.
//! Generation is pure: functions return file contents; only [`mod@write`] touches the file system.

pub mod controllers;
pub mod describe;
pub mod diag;
pub mod dynamics;
pub mod emit;
pub mod generate;
pub mod macro_api;
pub mod model;
pub mod sym;
pub mod write;

//! Workspace-level integration tests live in `tests/`; this library holds what they share: an
//! independent numeric dynamics oracle ([`oracle`], on [`spatial`] algebra) and hand-built arms
//! ([`fixtures`]), a URDF-level RNEA that reads the tree without the description reader
//! ([`urdf_oracle`]), and the inputs of the dynamics benchmarks ([`bench_states`]).

pub mod bench_states;
pub mod fixtures;
pub mod oracle;
pub mod spatial;
pub mod urdf_oracle;

#[cfg(test)]
mod oracle_tests;

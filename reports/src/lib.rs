//! armgen-reports: the presentation side of armgen's verification.
//!
//! The certified mathematics is `armgen-certify`, the controller theories and the check data
//! they produce are `armgen-theory`; this crate turns them into files.
//!
//! * [`render`]: the data model of one report, and its Markdown / JSON / SVG renderings and the
//!   per-arm index.
//! * [`report`]: one report (checks + simulation from a [`report::SampleSource`]) and its files,
//!   the one function `armgen report` and a generated crate's `verify` example both call;
//!   [`samples`]: the samples a generated crate's example records, read into a report.
pub mod render;
pub mod report;
pub mod samples;

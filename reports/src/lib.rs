//! placeholder
pub mod lmi;
pub mod verdict;

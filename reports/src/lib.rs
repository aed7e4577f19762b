//! placeholder
pub mod bounds;
pub mod lmi;
pub mod verdict;

//! placeholder
pub mod bounds;
pub mod lmi;
pub mod render;
pub mod verdict;

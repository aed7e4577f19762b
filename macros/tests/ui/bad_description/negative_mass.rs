armgen::arm!(pub mod arm = "fixtures/negative_mass.toml");

// The failed expansion still declares the (empty) module: no second error here.
#[allow(unused_imports)]
use arm::*;

fn main() {}

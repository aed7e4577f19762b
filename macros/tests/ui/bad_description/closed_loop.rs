armgen::arm!(pub mod arm = "fixtures/closed_loop.urdf");

// The failed expansion still declares the (empty) module: no second error here.
#[allow(unused_imports)]
use arm::*;

fn main() {}

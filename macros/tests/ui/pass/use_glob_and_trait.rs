// A private module, used through a glob import and the runtime's `Dynamics` trait.

use armgen::Dynamics;

armgen::arm!(mod arm = "fixtures/two_link.toml");

use arm::*;

fn main() {
    let model = Model::default();
    let q = armgen::Vector::<DOF>::new(0.0, 0.0);
    let g = model.gravity(&q);
    // Both links horizontal: G1 = (m1 + m2) g a1 + m2 g a2 with the nominal masses 0.8, 2.3.
    let g1 = (0.8 + 2.3) * 9.8 * 1.0 + 2.3 * 9.8 * 0.7;
    assert!((g[0] - g1).abs() < 1e-9, "G1 = {} != {g1}", g[0]);
}

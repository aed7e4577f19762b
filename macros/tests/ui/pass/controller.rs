// A Slotine-Li controller checked at compile time against its theorem for the arm (its sampled
// loop is not modelled: `continuous_only`), run against the arm's own generated plant: the
// tracking error shrinks.

use armgen::nalgebra::SVector;
use armgen::{Controller, Desired, Dynamics, State};

armgen::arm!(pub mod two_link = "fixtures/two_link.toml");

fn main() {
    let mut ctl = armgen::controller!(crate::two_link @ "fixtures/two_link.toml",
        slotine_li { kv: 20.0, lambda: [5.0, 5.0], gamma: 10.0 }, continuous_only);
    let plant = two_link::Model::default();
    let dt = 1e-3;
    let target = SVector::<f64, 2>::new(0.3, -0.2);
    let desired = Desired { q: target, qd: SVector::zeros(), qdd: SVector::zeros(), qddd: SVector::zeros(), qdddd: SVector::zeros() };
    let mut s = State { q: SVector::zeros(), qd: SVector::zeros() };
    for k in 0..3000 {
        let tau = ctl.step(k as f64 * dt, dt, &s, &desired);
        let qdd = plant.forward_dynamics(&s.q, &s.qd, &tau).unwrap();
        s.qd += qdd * dt;
        s.q += s.qd * dt;
    }
    let e = (target - s.q).norm();
    assert!(e < 1e-2, "error after 3 s: {e}");
}

// Computed torque with k_p = 100, k_v = 20 satisfies its theorem on any arm, but the loop sampled
// at T = 0.15 s is unstable (per joint the held loop ë = −k_p e − k_v ė loses stability at
// T = 2/k_v = 0.1 s), so the instance does not compile, and the error points at the period.
armgen::arm!(pub mod two_link = "fixtures/two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/two_link.toml",
        computed_torque { kp: 100.0, kv: 20.0 }, period = 0.15);
}

// Computed torque with k_p = 400, k_v = 60 at T = 18 ms: the held loop contracts with q̇ measured
// and the command applied at once (k_v T = 1.08, inside Jury's boundary), but with a one-period
// computation delay its spectral radius exceeds 1, so the delayed instance does not compile, and
// the message names the implementation model.
armgen::arm!(pub mod two_link = "fixtures/two_link.toml");

fn main() {
    let _fine = armgen::controller!(crate::two_link @ "fixtures/two_link.toml",
        computed_torque { kp: 400.0, kv: 60.0 }, period = 0.018);
    let _delayed = armgen::controller!(crate::two_link @ "fixtures/two_link.toml",
        computed_torque { kp: 400.0, kv: 60.0 }, period = 0.018, delay = 1);
}

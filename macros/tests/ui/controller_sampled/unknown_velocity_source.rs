// An implementation model the check does not know is refused at its literal.
armgen::arm!(pub mod two_link = "fixtures/two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/two_link.toml",
        computed_torque { kp: 100.0, kv: 20.0 }, velocity = "estimated");
}

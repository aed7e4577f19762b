// Slotine-Li's theorem holds with these gains, but armgen does not model its sampled loop, so a
// verified instance cannot be certified at the control period (the arm declares none: 1 ms);
// the error points at the controller's name and says how to accept the theorem alone.
armgen::arm!(pub mod two_link = "fixtures/two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/two_link.toml",
        slotine_li { kv: 20.0, lambda: [5.0, 5.0], gamma: 10.0 });
}

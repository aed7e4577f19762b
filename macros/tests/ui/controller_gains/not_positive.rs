armgen::arm!(pub mod two_link = "fixtures/two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/two_link.toml",
        slotine_li { kv: [20.0, -1.0], lambda: 5.0, gamma: 10.0 });
}

// DCAL's position gain must dominate the certified bound ζ1/2 + ζ2²/(4k_a) of the arm: k_p = 5
// does not, so the instance does not compile, and the error points at `kp`.
armgen::arm!(pub mod two_link = "fixtures/book_two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/book_two_link.toml",
        dcal { kv: 1000.0, kp: 5.0, ka: 10.0, gamma: 5.0 });
}

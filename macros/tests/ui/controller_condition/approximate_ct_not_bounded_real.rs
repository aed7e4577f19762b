// Approximate computed torque with a slow servo (K_p = 4, K_v = 1) and a 5 % parameter error: no
// δ, w gives a bounded-real certificate for C = [βK; δW] with γ < 1 and a decrease annulus (the
// frequency-response witnesses prove it), so the instance does not compile; the error is at `kv`.
armgen::arm!(pub mod two_link = "fixtures/book_two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/book_two_link.toml",
        approximate_ct { kp: 4.0, kv: 1.0, theta_error: 0.05 });
}

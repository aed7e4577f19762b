// Craig's small-gain condition in ∞-norms, √n β γ_K < 1, needs enough damping for the certified
// model error of a 5 % parameter error: with k_p = 400, k_v = 8 it fails, so the instance does not
// compile, and the errors point at `kv`, the gain that decides the condition at given k_p.
armgen::arm!(pub mod two_link = "fixtures/book_two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/book_two_link.toml",
        craig_small_gain { kp: 400.0, kv: 8.0, theta_error: 0.05 });
}

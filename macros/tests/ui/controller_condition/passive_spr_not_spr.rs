// A negative low-pass gain makes Λ(s) = k_v + k_f a_f/(s + a_f) non-positive at low frequency:
// the KYP certificate of strict positive realness does not exist, so the instance does not
// compile (an LMI check fails, not only a scalar condition).
armgen::arm!(pub mod two_link = "fixtures/book_two_link.toml");

fn main() {
    let _c = armgen::controller!(crate::two_link @ "fixtures/book_two_link.toml",
        passive_spr { kv: 20.0, kf: -30.0, af: 10.0, lambda: 5.0 });
}

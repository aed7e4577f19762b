//! The small-gain machinery of the input-output designs: the certified L∞ gains of the PD
//! error loop ẋ = Ax + Bη, x = [e; ė] (L1 norms of impulse responses), and the fixed point that
//! bounds h = ‖η‖∞ when h ≤ c + bh + ah².
use crate::checks::{LmiEntry, LmiKind};
use crate::common::{self, num};
use armgen_certify::lmi::linf::linf_gain;
use armgen_certify::lmi::statespace::StateSpace;
use armgen_certify::verdict::Verdict;
use nalgebra::DMatrix;

/// The certified L∞ gains of the error loop from η to K x, ė and e.
#[derive(Clone, Copy, Debug)]
pub struct LoopGains {
    /// η → K x = K_p e + K_v ė.
    pub k: [f64; 2],
    /// η → ė.
    pub ed: [f64; 2],
    /// η → e.
    pub e: [f64; 2],
}

/// The error loop ẋ = Ax + Bη, x = [e; ė], with output matrix `c`.
fn error_loop(kp: &[f64], kv: &[f64], c: DMatrix<f64>) -> Option<StateSpace> {
    let n = kp.len();
    let a = common::pd_error_system(kp, kv);
    let mut b = DMatrix::zeros(2 * n, n);
    for i in 0..n {
        b[(n + i, i)] = 1.0;
    }
    let p = c.nrows();
    StateSpace::new(a, b, c, DMatrix::zeros(p, n)).ok()
}

/// Certified [lower, upper] L∞ gains η → Kx, ė, e (and the report entries).
pub fn loop_gains(kp: &[f64], kv: &[f64]) -> Option<(LoopGains, Vec<LmiEntry>)> {
    let n = kp.len();
    let mut k = DMatrix::zeros(n, 2 * n);
    let mut ed = DMatrix::zeros(n, 2 * n);
    let mut e = DMatrix::zeros(n, 2 * n);
    for i in 0..n {
        k[(i, i)] = kp[i];
        k[(i, n + i)] = kv[i];
        ed[(i, n + i)] = 1.0;
        e[(i, i)] = 1.0;
    }
    let mut entries = Vec::new();
    let mut gain = |name: &str, c: DMatrix<f64>| -> Option<[f64; 2]> {
        let sys = error_loop(kp, kv, c)?;
        let r = linf_gain(&sys).ok()?;
        entries.push(LmiEntry {
            id: None,
            // A computed gain that later conditions use: shown, not counted.
            role: crate::checks::Role::Figure,
            gain: None,
            name: format!("L∞ gain of the error loop, η → {name}"),
            kind: LmiKind::LinfGain,
            a: Some(armgen_certify::lmi::linalg::rows(&sys.a)),
            b: Some(armgen_certify::lmi::linalg::rows(&sys.b)),
            c: Some(armgen_certify::lmi::linalg::rows(&sys.c)),
            d: None,
            p: None,
            value: Some(r.upper),
            verdict: Verdict::Pass,
            min_eig: None,
            tolerance: None,
            note: Some(format!(
                "certified [{}, {}]; {}",
                num(r.lower),
                num(r.upper),
                r.method
            )),
        });
        Some([r.lower, r.upper])
    };
    let g = LoopGains {
        k: gain("K x", k)?,
        ed: gain("ė", ed)?,
        e: gain("e", e)?,
    };
    Some((g, entries))
}

/// The smaller root of a h² + (b − 1) h + c = 0, if b < 1 and the discriminant is positive.
pub fn fixed_point(a: f64, b: f64, c: f64) -> Option<f64> {
    if b >= 1.0 {
        return None;
    }
    let disc = (1.0 - b) * (1.0 - b) - 4.0 * a * c;
    if disc <= 0.0 {
        return None;
    }
    // 2c/((1 − b) + √disc): the stable form of the smaller root.
    Some(2.0 * c / ((1.0 - b) + disc.sqrt()))
}

//! Peak-to-peak (L∞) gains of one joint's sampled PD error loop, the command held:
//!
//! ë(t) = −k_p e(t_k) − k_v ė(t_k) + w(t),  t ∈ [t_k, t_k + T),
//!
//! or, in the implementation model the [`Sampling`] selects, with ė(t_k) replaced by the backward
//! difference (e(t_k) − e(t_{k−1}))/T and/or the command of the sample t_k applied one period
//! later (over [t_{k+1}, t_{k+2})),
//! from a bounded input w (continuous time) to e(t) and ė(t) (continuous time, between the
//! samples too) and to the held feedback u_k = k_p e_k + k_v ė_k, and the peaks of the free
//! response from x(0) = [e(0); ė(0)]. As T → 0 the gains tend to the L1 norms of the
//! continuous loop's impulse responses ([`super::linf`]).
//!
//! # Method
//! With x = [e; ė], over one period x(t_k + τ) = E(τ)x_k + ∫₀^τ [τ − σ; 1] w(t_k + σ) dσ,
//! E(τ) = [[1, τ], [0, 1]] − [τ²/2; τ] K, K = [k_p, k_v], and x_{k+1} = Φ x_k + ∫₀^T b(s) w ds
//! with Φ = E(T), b(s) = [s; 1] (s = T − σ). An output y(t_k + τ) = c(τ)x_k + ∫₀^τ g(τ − σ)w dσ
//! (c_e = [1, 0]E(τ), g_e(s) = s; c_ė = [0, 1]E(τ), g_ė = 1) therefore has the peak gain
//!
//! sup_τ F(τ),  F(τ) = Σ_{m≥0} ∫₀^T |c(τ)Φ^m b(s)| ds + ∫₀^τ |g(s)| ds,
//!
//! (attained in the limit by w = sign of the kernel). Each ∫₀^T |α s + β| ds is exact. The sum
//! runs in blocks of p periods, p the smallest power of two with ‖Φ^p‖₂ ≤ 1/2 (the certificate of
//! contraction, found by squaring); since then ‖cΦ^{M+r+jp}b‖ ≤ 2^{−j}‖cΦ^{M+r}‖₂‖b‖₂, the sum from
//! block M on is at most 2T max_s‖b(s)‖₂ Σ_{r<p}‖cΦ^{M+r}‖₂, which is added when it falls below
//! 10⁻¹⁰ of the sum so far. The sup over τ is taken on a grid of
//! [`GRID`] + 1 points plus the largest slope times half a step: F_e' is bounded by the ė gain
//! (c_e' = c_ė, (τ²/2)' = τ) and F_ė' by the u gain plus 1 (c_ė' = −K). The free response's peak
//! in each period is exact (e(τ) is a quadratic, ė(τ) linear in τ), and stops after a block whose
//! largest ‖x_k‖₂, which bounds every later ‖x‖₂, gives peaks below 10⁻¹⁰ of those found. Floating point, not
//! interval arithmetic: a relative allowance of 10⁻⁹ covers the rounding of these small products.
//!
//! **Difference and delay.** The loop's state at a sample becomes ξ_k = [e_k; ė_k; e_{k−1}] with
//! the difference, [e_k; ė_k; ê_{k−1}; ê̇_{k−1}] (the estimate the delayed command uses) with the
//! delay, both with both; the held command is u_a = K_a ξ_k (K_a = K applied to the current or the
//! stored estimate), x(t_k + τ) = [[1, τ], [0, 1]]x_k − [τ²/2; τ]u_a + ∫…w, and the memory moves
//! on exactly, so Φ, c(τ) and b(s) = [s; 1; 0; …] take the same sums (dimension 3 to 5). The
//! slopes are bounded as above with the applied command's gain. The state before t = 0 is taken
//! as a motion at ė(0) (e_{−1} = e(0) − Tė(0)), and the first command acts at once (the stored
//! estimate at t = 0 is the current one): the harness in `armgen::closed_loop` starts the same way.

use armgen_gen::model::{Sampling, Velocity};
use nalgebra::{DMatrix, SMatrix, SVector};

/// τ grid intervals per period for the sup of F(τ).
pub const GRID: usize = 64;
/// Relative allowance for rounding.
const ALLOWANCE: f64 = 1e-9;
/// Relative size of the neglected tail (bounded, and added).
const TAIL: f64 = 1e-10;
/// Cap on the number of periods summed (the tail bound is then added, so the result stays an
/// upper bound, only looser): it keeps a report's check within a fraction of a second.
const MAX_TERMS: usize = 200_000;
/// The longest contraction block accepted: a loop that needs more periods to halve its state
/// (near the stability boundary, or far slower than the period) is not analysed.
const MAX_BLOCK: usize = 1 << 15;

/// One joint's sampled PD loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledPd {
    /// k_p, 1/s².
    pub kp: f64,
    /// k_v, 1/s.
    pub kv: f64,
    /// The period T, s.
    pub period: f64,
    /// How ė is obtained and when the command acts.
    pub sampling: Sampling,
}

/// Upper bounds of the loop's peak gains, and its certificate of contraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledGains {
    /// w → e(t), s².
    pub e: f64,
    /// w → ė(t), s.
    pub ed: f64,
    /// w → u_k = k_p ê_k + k_v ê̇_k (the commands computed and the commands applied), 1.
    pub u: f64,
    /// p, periods: ‖Φ^p‖₂ ≤ 1/2 (the contraction certificate).
    pub block: usize,
}

/// The free response's peaks from x(0): sup |e(t)|, sup |ė(t)|, sup |u_k|.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreePeaks {
    /// sup_t |e(t)|, rad.
    pub e: f64,
    /// sup_t |ė(t)|, rad/s.
    pub ed: f64,
    /// sup_k |k_p ê_k + k_v ê̇_k| (computed and applied), rad/s².
    pub u: f64,
}

/// The free response at the samples: within period k, e(τ) = e_k + τė_k − τ²u_k/2 and
/// ė(τ) = ė_k − τu_k exactly (u_k the command applied over the period).
#[derive(Clone, Debug, PartialEq)]
pub struct FreeSamples {
    /// [e_k, ė_k, u_k] per period from t = 0 (rad, rad/s, rad/s²), until the state is below
    /// 10⁻¹⁰ of its start or the cap.
    pub samples: Vec<[f64; 3]>,
    /// Bounds of |e(t)| and |ė(t)| for every t after the samples.
    pub tail: [f64; 2],
}

/// ∫₀^T |α s + β| ds, exactly.
fn int_abs_linear(alpha: f64, beta: f64, t: f64) -> f64 {
    if alpha == 0.0 {
        return beta.abs() * t;
    }
    let s0 = -beta / alpha;
    if s0 <= 0.0 || s0 >= t {
        (0.5 * alpha * t * t + beta * t).abs()
    } else {
        0.5 * alpha.abs() * (s0 * s0 + (t - s0) * (t - s0))
    }
}

/// ‖A‖₂ = √λ_max(AᵀA): in closed form for 2×2, by the symmetric eigenvalue routine otherwise
/// (its rounding is far inside [`ALLOWANCE`]); +∞ for a non-finite matrix.
fn spectral_norm<const M: usize>(a: &SMatrix<f64, M, M>) -> f64 {
    if !a.iter().all(|x| x.is_finite()) {
        return f64::INFINITY;
    }
    let g = a.transpose() * a;
    let lmax = if M == 2 {
        let (p, q, r) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
        0.5 * (p + r) + (0.25 * (p - r) * (p - r) + q * q).sqrt()
    } else {
        DMatrix::from_column_slice(M, M, g.as_slice())
            .symmetric_eigenvalues()
            .max()
    };
    // NaN.max(0) would be 0: a NaN λ_max (overflow) stays NaN here.
    let norm = if lmax < 0.0 { 0.0 } else { lmax.sqrt() };
    // NaN (from overflow) must not pass for a small norm.
    if norm.is_finite() {
        norm
    } else {
        f64::INFINITY
    }
}

/// The contraction certificate: the block length p (a power of two) with ‖Φ^p‖₂ ≤ 1/2.
fn contraction_block<const M: usize>(phi: &SMatrix<f64, M, M>) -> Result<usize, String> {
    let mut psi = *phi;
    let mut p = 1usize;
    while p <= MAX_BLOCK {
        if !psi.iter().all(|x| x.is_finite()) {
            break;
        }
        if spectral_norm(&psi) * (1.0 + ALLOWANCE) <= 0.5 {
            return Ok(p);
        }
        psi = psi * psi;
        p *= 2;
    }
    Err(format!(
        "the sampled loop does not contract within {MAX_BLOCK} periods: ‖Φ^p‖₂ > 1/2 for every p ≤ {MAX_BLOCK} (spectral radius of Φ {})",
        radius(phi)
    ))
}

/// The spectral radius of `phi` (NaN if the eigenvalue routine fails).
fn radius<const M: usize>(phi: &SMatrix<f64, M, M>) -> f64 {
    DMatrix::from_column_slice(M, M, phi.as_slice())
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0f64, f64::max)
}

/// The loop in the state ξ of dimension `M` (see the module text): the one-period map, the
/// applied and the computed command as rows on ξ, and ξ₀ from x(0).
struct Augmented<const M: usize> {
    period: f64,
    phi: SMatrix<f64, M, M>,
    /// The command held over the period: u_a = `ka` ξ_k.
    ka: SVector<f64, M>,
    /// The command computed at the sample: `kc` ξ_k.
    kc: SVector<f64, M>,
}

impl<const M: usize> Augmented<M> {
    fn new(pd: &SampledPd) -> Augmented<M> {
        let t = pd.period;
        let unit = |i: usize| SVector::<f64, M>::from_fn(|j, _| if i == j { 1.0 } else { 0.0 });
        let diff = pd.sampling.velocity == Velocity::Difference;
        let prev = 2;
        let mem = if diff { 3 } else { 2 };
        // The estimate (ê, ê̇) as rows on ξ.
        let est_e = unit(0);
        let est_ed = if diff {
            (unit(0) - unit(prev)) / t
        } else {
            unit(1)
        };
        let kc = est_e * pd.kp + est_ed * pd.kv;
        let ka = if pd.sampling.delay {
            unit(mem) * pd.kp + unit(mem + 1) * pd.kv
        } else {
            kc
        };
        let mut phi = SMatrix::<f64, M, M>::zeros();
        let row_e = unit(0) + unit(1) * t - ka * (0.5 * t * t);
        let row_ed = unit(1) - ka * t;
        phi.set_row(0, &row_e.transpose());
        phi.set_row(1, &row_ed.transpose());
        if diff {
            phi.set_row(prev, &unit(0).transpose());
        }
        if pd.sampling.delay {
            phi.set_row(mem, &est_e.transpose());
            phi.set_row(mem + 1, &est_ed.transpose());
        }
        Augmented {
            period: t,
            phi,
            ka,
            kc,
        }
    }

    /// ξ₀ for x(0) = `x0`: e_{−1} = e(0) − Tė(0), the stored estimate the current one.
    fn start(&self, x0: [f64; 2], sampling: Sampling) -> SVector<f64, M> {
        let mut xi = SVector::<f64, M>::zeros();
        xi[0] = x0[0];
        xi[1] = x0[1];
        let mut at = 2;
        if sampling.velocity == Velocity::Difference {
            xi[at] = x0[0] - self.period * x0[1];
            at += 1;
        }
        if sampling.delay {
            xi[at] = x0[0];
            xi[at + 1] = x0[1];
        }
        xi
    }

    /// c_e(τ) and c_ė(τ): e(t_k + τ) and ė(t_k + τ) as rows on ξ_k (w = 0).
    fn outputs(&self, tau: f64) -> (SVector<f64, M>, SVector<f64, M>) {
        let mut ce = -self.ka * (0.5 * tau * tau);
        ce[0] += 1.0;
        ce[1] += tau;
        let mut ced = -self.ka * tau;
        ced[1] += 1.0;
        (ce, ced)
    }

    /// Σ_{m≥0} ∫₀^T |cΦ^m b(s)| ds, an upper bound (tail included), summed in blocks of `block`.
    fn kernel_sum(&self, block: usize, c: SVector<f64, M>) -> f64 {
        let t = self.period;
        let phi_t = self.phi.transpose();
        let b_max = (t * t + 1.0).sqrt();
        // v = (cΦ^m)ᵀ, advanced as Φᵀv.
        let mut v = c;
        let mut sum = 0.0;
        for _ in 0..(MAX_TERMS / block).max(1) {
            // This block's integrals, and the bound of everything from its start on.
            let (mut integrals, mut norms) = (0.0, 0.0);
            for _ in 0..block {
                // c Φ^m b(s) = v₀ s + v₁.
                integrals += int_abs_linear(v[0], v[1], t);
                norms += v.norm();
                v = phi_t * v;
            }
            let tail = 2.0 * t * b_max * norms;
            if tail <= TAIL * sum {
                return sum + tail;
            }
            sum += integrals;
        }
        // Unreachable for a contractive Φ within the cap; the bound of the rest is still valid.
        let mut norms = 0.0;
        for _ in 0..block {
            norms += v.norm();
            v = phi_t * v;
        }
        sum + 2.0 * t * b_max * norms
    }

    fn gains(&self) -> Result<SampledGains, String> {
        let block = contraction_block(&self.phi)?;
        let t = self.period;
        let up = 1.0 + ALLOWANCE;
        let ua = self.kernel_sum(block, self.ka);
        let uc = if self.kc == self.ka {
            ua
        } else {
            self.kernel_sum(block, self.kc)
        };
        let u = ua.max(uc) * up;
        let half_step = 0.5 * t / GRID as f64;
        let grid = |f: &dyn Fn(f64) -> f64| {
            (0..=GRID)
                .map(|i| f(t * i as f64 / GRID as f64))
                .fold(0.0f64, f64::max)
        };
        let f_ed = |tau: f64| self.kernel_sum(block, self.outputs(tau).1) + tau;
        // F_ė' is at most the applied command's gain plus 1.
        let ed = (grid(&f_ed) + (ua * up + 1.0) * half_step) * up;
        let f_e = |tau: f64| self.kernel_sum(block, self.outputs(tau).0) + 0.5 * tau * tau;
        let e = (grid(&f_e) + ed * half_step) * up;
        Ok(SampledGains { e, ed, u, block })
    }

    fn free_samples(&self, xi0: SVector<f64, M>) -> Result<FreeSamples, String> {
        let block = contraction_block(&self.phi)?;
        let t = self.period;
        let kan = self.ka.norm();
        let mut x = xi0;
        let mut samples = Vec::new();
        let start = xi0.norm();
        let mut largest = start;
        for _ in 0..(MAX_TERMS / block).max(1) {
            largest = 0.0;
            for _ in 0..block {
                samples.push([x[0], x[1], self.ka.dot(&x)]);
                largest = largest.max(x.norm());
                x = self.phi * x;
            }
            if largest <= TAIL * start {
                break;
            }
        }
        // Every later state is at most `largest` (‖Φ^p‖₂ ≤ 1/2 from each state of the last block).
        let up = 1.0 + ALLOWANCE;
        Ok(FreeSamples {
            samples,
            tail: [
                largest * (1.0 + t + 0.5 * t * t * kan) * up,
                largest * (1.0 + t * kan) * up,
            ],
        })
    }

    fn free_response(&self, xi0: SVector<f64, M>) -> Result<FreePeaks, String> {
        let block = contraction_block(&self.phi)?;
        let t = self.period;
        // Bounds of one period's peaks per unit ‖ξ_k‖₂.
        let kan = self.ka.norm();
        let kn = kan.max(self.kc.norm());
        let per_e = 1.0 + t + 0.5 * t * t * kan;
        let per_ed = 1.0 + t * kan;
        let mut x = xi0;
        let mut peaks = FreePeaks {
            e: 0.0,
            ed: 0.0,
            u: 0.0,
        };
        let mut largest = 0.0f64;
        for _ in 0..(MAX_TERMS / block).max(1) {
            largest = 0.0;
            for _ in 0..block {
                let (e, ed) = (x[0], x[1]);
                let u = self.ka.dot(&x);
                // e(τ) = e + τ ė − τ²u/2 on [0, T]: the ends and the vertex τ = ė/u.
                let at = |tau: f64| (e + tau * ed - 0.5 * tau * tau * u).abs();
                let mut pe = at(0.0).max(at(t));
                if u != 0.0 && ed / u > 0.0 && ed / u < t {
                    pe = pe.max(at(ed / u));
                }
                peaks.e = peaks.e.max(pe);
                peaks.ed = peaks.ed.max(ed.abs()).max((ed - t * u).abs());
                peaks.u = peaks.u.max(u.abs()).max(self.kc.dot(&x).abs());
                largest = largest.max(x.norm());
                x = self.phi * x;
            }
            // Every later state is at most `largest` (‖Φ^p‖₂ ≤ 1/2 from each state of this block).
            if largest == 0.0
                || (largest * per_e <= TAIL * peaks.e
                    && largest * per_ed <= TAIL * peaks.ed
                    && largest * kn <= TAIL * peaks.u)
            {
                largest = 0.0;
                break;
            }
        }
        // Cut off by the cap: every later state is at most `largest` too.
        peaks.e = peaks.e.max(largest * per_e);
        peaks.ed = peaks.ed.max(largest * per_ed);
        peaks.u = peaks.u.max(largest * kn);
        let up = 1.0 + ALLOWANCE + TAIL;
        Ok(FreePeaks {
            e: peaks.e * up,
            ed: peaks.ed * up,
            u: peaks.u * up,
        })
    }
}

/// Runs `$body` with `$aug` the [`Augmented`] loop of `$pd` at its state dimension.
macro_rules! with_augmented {
    ($pd:expr, |$aug:ident| $body:expr) => {
        match ($pd.sampling.velocity, $pd.sampling.delay) {
            (Velocity::Measured, false) => {
                let $aug = Augmented::<2>::new($pd);
                $body
            }
            (Velocity::Difference, false) => {
                let $aug = Augmented::<3>::new($pd);
                $body
            }
            (Velocity::Measured, true) => {
                let $aug = Augmented::<4>::new($pd);
                $body
            }
            (Velocity::Difference, true) => {
                let $aug = Augmented::<5>::new($pd);
                $body
            }
        }
    };
}

impl SampledPd {
    /// The loop with ė measured and no delay.
    pub fn new(kp: f64, kv: f64, period: f64) -> SampledPd {
        SampledPd {
            kp,
            kv,
            period,
            sampling: Sampling::default(),
        }
    }

    /// The same loop in the implementation model `sampling`.
    pub fn with(mut self, sampling: Sampling) -> SampledPd {
        self.sampling = sampling;
        self
    }

    fn check(&self) -> Result<(), String> {
        if !(self.period > 0.0
            && self.period.is_finite()
            && self.kp.is_finite()
            && self.kv.is_finite())
        {
            return Err(format!(
                "the period {} s and the gains must be finite, T > 0",
                self.period
            ));
        }
        Ok(())
    }

    /// The spectral radius of the one-period map Φ (the loop is unstable as implemented when it
    /// exceeds 1; NaN if the eigenvalue routine fails).
    pub fn spectral_radius(&self) -> f64 {
        with_augmented!(self, |a| radius(&a.phi))
    }

    /// The contraction certificate alone: the block p with ‖Φ^p‖₂ ≤ 1/2 (so ξ_k → 0
    /// geometrically), or why there is none within the cap.
    pub fn contraction(&self) -> Result<usize, String> {
        self.check()?;
        with_augmented!(self, |a| contraction_block(&a.phi))
    }

    /// The peak gains w → e, ė, u (upper bounds), or why the loop is not contractive.
    pub fn gains(&self) -> Result<SampledGains, String> {
        self.check()?;
        with_augmented!(self, |a| a.gains())
    }

    /// The free response from `x0` at the samples, for checks of its path (w = 0; the start
    /// as the module text says).
    pub fn free_samples(&self, x0: [f64; 2]) -> Result<FreeSamples, String> {
        self.check()?;
        with_augmented!(self, |a| a.free_samples(a.start(x0, self.sampling)))
    }

    /// The free response's peaks from `x0` = [e(0), ė(0)] (w = 0; the state before t = 0 as the
    /// module text says).
    pub fn free_response(&self, x0: [f64; 2]) -> Result<FreePeaks, String> {
        self.check()?;
        with_augmented!(self, |a| a.free_response(a.start(x0, self.sampling)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lmi::linf::linf_gain;
    use crate::lmi::statespace::StateSpace;
    use nalgebra::DMatrix;

    /// The continuous loop's L1 norms (the independent module), w → e and w → ė.
    fn continuous(kp: f64, kv: f64) -> [f64; 2] {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -kp, -kv]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let c = DMatrix::identity(2, 2);
        let sys = StateSpace::new(a, b, c, DMatrix::zeros(2, 1)).unwrap();
        let r = linf_gain(&sys).unwrap();
        [r.entries[0].upper, r.entries[1].upper]
    }

    #[test]
    fn short_periods_tend_to_the_continuous_gains() {
        for (kp, kv) in [(400.0, 60.0), (100.0, 5.0), (25.0, 10.0)] {
            let [ce, ced] = continuous(kp, kv);
            // The hold changes the gains by O(k_v T): 0.6 % at most here.
            let g = SampledPd::new(kp, kv, 1e-4).gains().unwrap();
            assert!((g.e / ce - 1.0).abs() < 1e-2, "{kp} {kv}: {} vs {ce}", g.e);
            assert!(
                (g.ed / ced - 1.0).abs() < 1e-2,
                "{kp} {kv}: {} vs {ced}",
                g.ed
            );
        }
    }

    /// The brute-force run both tests use, separately written: for a unit input on sub-step `s`
    /// of the first period, (e, ė, u) after every sub-step of `periods` periods of `sub` steps
    /// (exact for a piecewise-constant input; u is the feedback held over the step's period).
    fn unit_responses(pd: &SampledPd, sub: usize, periods: usize) -> Vec<Vec<(f64, f64, f64)>> {
        (0..sub)
            .map(|s| {
                brute_force(pd, [0.0, 0.0], sub, periods * sub, &|o| {
                    (o == s) as u8 as f64
                })
            })
            .collect()
    }

    /// The largest Σ|kernel| over the outputs of the last period: what the bang-bang input
    /// sign(kernel) reaches there, from the unit responses `resp` shifted by whole periods (the
    /// loop is T-periodic), for the output `pick`; `strict`: count only inputs before the output
    /// (a sampled output).
    fn bang_bang(
        resp: &[Vec<(f64, f64, f64)>],
        periods: usize,
        outputs: std::ops::Range<usize>,
        strict: bool,
        pick: &dyn Fn((f64, f64, f64)) -> f64,
    ) -> f64 {
        let sub = resp.len();
        outputs
            .map(|o| {
                let mut sum = 0.0;
                for k in 0..periods {
                    for (s, r) in resp.iter().enumerate() {
                        let j = k * sub + s;
                        if j < o || (!strict && j == o) {
                            sum += pick(r[o - k * sub]).abs();
                        }
                    }
                }
                sum
            })
            .fold(0.0f64, f64::max)
    }

    /// A brute-force run of the held loop, separately written: the response of e to a unit input
    /// on one sub-step (exact for a piecewise-constant input), shifted by whole periods (the loop is
    /// T-periodic); the bang-bang input sign(kernel) reaches Σ|kernel| at each output time.
    #[test]
    fn the_gain_is_reached_by_a_bang_bang_input() {
        let pd = SampledPd::new(131.0, 16.5, 0.0127);
        let g = pd.gains().unwrap();
        let sub = 64;
        let periods = 300;
        let total = periods * sub;
        let resp = unit_responses(&pd, sub, periods);
        let peak = bang_bang(&resp, periods, total - sub..total, false, &|r| r.0);
        assert!(
            peak <= g.e,
            "a bang-bang input reached {peak} above the bound {}",
            g.e
        );
        assert!(
            peak >= 0.98 * g.e,
            "the bound {} is far above the reached {peak}",
            g.e
        );
    }

    /// The ė and u gains and the free-response peaks against the same brute-force run (exact for
    /// a piecewise-constant input), at an underdamped gain pair and a long period.
    #[test]
    fn the_velocity_and_feedback_gains_and_the_free_peaks_match_a_brute_force_run() {
        let pd = SampledPd::new(104.0, 12.0, 0.015);
        let g = pd.gains().unwrap();
        let sub = 64;
        let periods = 300;
        let total = periods * sub;
        let h = pd.period / sub as f64;
        let resp = unit_responses(&pd, sub, periods);
        let ed = bang_bang(&resp, periods, total - sub..total, false, &|r| r.1);
        assert!(
            ed <= g.ed && ed >= 0.97 * g.ed,
            "ė: reached {ed}, bound {}",
            g.ed
        );
        // u is sampled at the start of a period: its kernel for steps of earlier periods.
        let u = bang_bang(&resp, periods, total - sub..total - sub + 1, true, &|r| r.2);
        assert!(u <= g.u && u >= 0.97 * g.u, "u: reached {u}, bound {}", g.u);
        // The free response from x(0), sampled finely: its peaks reach the computed ones.
        let x0 = [0.1, -0.4];
        let f = pd.free_response(x0).unwrap();
        let (mut e, mut edv) = (x0[0], x0[1]);
        let (mut pe, mut ped, mut pu) = (0.0f64, 0.0f64, 0.0f64);
        let mut uu = 0.0;
        for o in 0..total {
            if o % sub == 0 {
                uu = pd.kp * e + pd.kv * edv;
                pu = pu.max(uu.abs());
            }
            pe = pe.max(e.abs());
            ped = ped.max(edv.abs());
            e += edv * h - 0.5 * uu * h * h;
            edv -= uu * h;
        }
        for (reached, bound) in [(pe, f.e), (ped, f.ed), (pu, f.u)] {
            assert!(
                reached <= bound && reached >= 0.999 * bound,
                "free: reached {reached}, bound {bound}"
            );
        }
    }

    #[test]
    fn the_free_response_of_a_slow_loop_is_its_initial_error_or_more() {
        let pd = SampledPd::new(100.0, 20.0, 1e-3);
        let f = pd.free_response([0.1, 0.0]).unwrap();
        // Critically damped: e decays monotonically from 0.1; ė peaks at 0.1·ω/e = 0.368.
        assert!((f.e / 0.1 - 1.0).abs() < 1e-6, "{}", f.e);
        assert!(
            (f.ed / (0.1 * 10.0 / std::f64::consts::E) - 1.0).abs() < 0.02,
            "{}",
            f.ed
        );
        assert!((f.u / 10.0 - 1.0).abs() < 1e-6, "{}", f.u);
    }

    /// Jury's test on z² + a1 z + a0 (a1 = −(2 − T k_v − T² k_p/2), a0 = 1 − T k_v + T² k_p/2,
    /// worked out by hand) puts the stability boundary of k_p = 100, k_v = 20 at T = 2/k_v = 0.1 s.
    #[test]
    fn contraction_is_certified_exactly_inside_the_jury_boundary() {
        let at = |period| SampledPd::new(100.0, 20.0, period).gains();
        assert!(at(0.099).is_ok());
        assert!(at(0.101).is_err());
    }

    #[test]
    fn an_unstable_period_is_refused() {
        // kv T ≥ 2 or so: the held loop is unstable.
        let pd = SampledPd::new(400.0, 60.0, 0.05);
        assert!(pd.gains().is_err());
    }

    /// The held loop in an implementation model, brute force and separately written: sub-steps
    /// exact for a piecewise-constant input; at each sample the estimate (ê̇ from the difference of
    /// the sampled e, e_{−1} = e(0) − Tė(0)), the command, and the command applied (the previous
    /// one with the delay, the first one at once). Returns (e, ė, computed u) after every sub-step
    /// for the input `w(sub-step)`.
    fn brute_force(
        pd: &SampledPd,
        x0: [f64; 2],
        sub: usize,
        total: usize,
        w: &dyn Fn(usize) -> f64,
    ) -> Vec<(f64, f64, f64)> {
        let h = pd.period / sub as f64;
        let (mut e, mut ed) = (x0[0], x0[1]);
        let mut e_prev = e - pd.period * ed;
        let (mut uc, mut ua) = (0.0, 0.0);
        let mut stored: Option<f64> = None;
        let mut out = Vec::with_capacity(total);
        for o in 0..total {
            if o % sub == 0 {
                let ed_hat = match pd.sampling.velocity {
                    Velocity::Measured => ed,
                    Velocity::Difference => (e - e_prev) / pd.period,
                };
                e_prev = e;
                uc = pd.kp * e + pd.kv * ed_hat;
                ua = if pd.sampling.delay {
                    stored.replace(uc).unwrap_or(uc)
                } else {
                    uc
                };
            }
            let a = -ua + w(o);
            e += ed * h + 0.5 * a * h * h;
            ed += a * h;
            out.push((e, ed, uc));
        }
        out
    }

    const MODELS: [Sampling; 3] = [
        Sampling {
            velocity: Velocity::Difference,
            delay: false,
        },
        Sampling {
            velocity: Velocity::Measured,
            delay: true,
        },
        Sampling {
            velocity: Velocity::Difference,
            delay: true,
        },
    ];

    /// In each implementation model: the e and ė gains are reached by the bang-bang input of the
    /// brute-force loop (to within 3 %) and never exceeded, and the free response's peaks match.
    #[test]
    fn difference_and_delay_gains_match_a_brute_force_run() {
        for sampling in MODELS {
            let pd = SampledPd::new(104.0, 12.0, 0.012).with(sampling);
            let g = pd.gains().unwrap();
            let (sub, periods) = (32, 250);
            let total = sub * periods;
            // Unit responses to an input on one sub-step of the first period.
            let resp = unit_responses(&pd, sub, periods);
            let peak = |pick: &dyn Fn((f64, f64, f64)) -> f64| {
                bang_bang(&resp, periods, total - sub..total, false, pick)
            };
            let e = peak(&|r| r.0);
            let ed = peak(&|r| r.1);
            assert!(
                e <= g.e && e >= 0.97 * g.e,
                "{sampling:?} e: reached {e}, bound {}",
                g.e
            );
            assert!(
                ed <= g.ed && ed >= 0.97 * g.ed,
                "{sampling:?} ė: reached {ed}, bound {}",
                g.ed
            );
            let x0 = [0.1, -0.4];
            let f = pd.free_response(x0).unwrap();
            let run = brute_force(&pd, x0, 256, 256 * periods, &|_| 0.0);
            let pe = run.iter().fold(x0[0].abs(), |m, r| m.max(r.0.abs()));
            let ped = run.iter().fold(x0[1].abs(), |m, r| m.max(r.1.abs()));
            for (reached, bound) in [(pe, f.e), (ped, f.ed)] {
                assert!(
                    reached <= bound && reached >= 0.999 * bound,
                    "{sampling:?} free: reached {reached}, bound {bound}"
                );
            }
        }
    }

    /// The loop's stability in each model against the scalar recurrence of the sampled e, derived
    /// by hand: the held double integrator gives e_{k+1} − 2e_k + e_{k−1} = −(T²/2)(a_k + a_{k−1})
    /// for the applied acceleration a_k; with the difference u_k = (k_p + k_v/T)e_k − (k_v/T)e_{k−1},
    /// and a_k = u_k, or u_{k−1} with the delay. Its characteristic roots (companion matrix) decide
    /// stability; the contraction certificate must exist where they are inside the unit circle by
    /// a margin and not where one is outside.
    #[test]
    fn difference_loops_are_stable_exactly_where_their_recurrence_is() {
        let radius = |kp: f64, kv: f64, t: f64, delay: bool| {
            // u(z) = (α − β z⁻¹) e, α = k_p + k_v/T, β = k_v/T; a = z^{−d} u.
            let (al, be, c) = (kp + kv / t, kv / t, 0.5 * t * t);
            // (z − 1)² z^{d}·z = −c (z + 1)(α z − β) up to the powers: written as a polynomial in z.
            let coeffs: Vec<f64> = if delay {
                // z²(z − 1)² ... : z⁴ − 2z³ + z² + c(αz² + (α − β)z − β) = 0
                vec![1.0, -2.0, 1.0 + c * al, c * (al - be), -c * be]
            } else {
                // z(z − 1)² + c(αz² + (α − β)z − β) = 0
                vec![1.0, -2.0 + c * al, 1.0 + c * (al - be), -c * be]
            };
            let n = coeffs.len() - 1;
            let comp = DMatrix::from_fn(n, n, |i, j| {
                if i == 0 {
                    -coeffs[j + 1]
                } else if i == j + 1 {
                    1.0
                } else {
                    0.0
                }
            });
            comp.complex_eigenvalues()
                .iter()
                .map(|z| z.norm())
                .fold(0.0f64, f64::max)
        };
        for (kp, kv) in [(100.0, 20.0), (400.0, 60.0), (25.0, 10.0)] {
            for delay in [false, true] {
                let sampling = Sampling {
                    velocity: Velocity::Difference,
                    delay,
                };
                let mut checked = 0;
                for k in 0..60 {
                    let t = 1e-3 * 1.08f64.powi(k);
                    let r = radius(kp, kv, t, delay);
                    let pd = SampledPd::new(kp, kv, t).with(sampling);
                    assert!(
                        (pd.spectral_radius() - r).abs() < 1e-6,
                        "{kp} {kv} T = {t} delay {delay}: ρ(Φ) = {} against the recurrence's {r}",
                        pd.spectral_radius()
                    );
                    if r < 0.999 {
                        assert!(
                            pd.contraction().is_ok(),
                            "{kp} {kv} T = {t} delay {delay}: ρ = {r}"
                        );
                        checked += 1;
                    } else if r > 1.0 {
                        assert!(
                            pd.contraction().is_err(),
                            "{kp} {kv} T = {t} delay {delay}: ρ = {r}"
                        );
                        checked += 1;
                    }
                }
                assert!(checked > 50);
            }
        }
    }

    /// A period the measured loop tolerates but the delayed one does not: k_p = 400, k_v = 60 at
    /// T = 20 ms (k_v T = 1.2, inside Jury's boundary of the plain hold, beyond the delayed one's).
    #[test]
    fn a_delay_can_make_a_certified_loop_unstable() {
        let pd = SampledPd::new(400.0, 60.0, 0.02);
        assert!(pd.gains().is_ok());
        let delayed = pd.with(Sampling {
            velocity: Velocity::Measured,
            delay: true,
        });
        assert!(delayed.spectral_radius() > 1.0);
        assert!(delayed.gains().is_err());
    }

    /// The free response's samples in every implementation model equal the brute-force run at
    /// the period boundaries, and the tail bounds every later state of it.
    #[test]
    fn free_samples_are_the_brute_force_run_at_the_samples() {
        let x0 = [0.1, -0.4];
        for sampling in std::iter::once(Sampling::default()).chain(MODELS) {
            let pd = SampledPd::new(104.0, 12.0, 0.012).with(sampling);
            let f = pd.free_samples(x0).unwrap();
            let sub = 16;
            let run = brute_force(&pd, x0, sub, sub * (f.samples.len() + 200), &|_| 0.0);
            for (k, s) in f.samples.iter().enumerate().skip(1) {
                let (e, ed, _) = run[k * sub - 1];
                assert!(
                    (s[0] - e).abs() < 1e-9 && (s[1] - ed).abs() < 1e-9,
                    "{sampling:?} k = {k}"
                );
            }
            for r in &run[sub * f.samples.len()..] {
                assert!(
                    r.0.abs() <= f.tail[0] && r.1.abs() <= f.tail[1],
                    "{sampling:?}: tail"
                );
            }
        }
    }
}

//! Peak-to-peak (L∞) gains of one joint's sampled PD error loop, the command held:
//!
//! ë(t) = −k_p e(t_k) − k_v ė(t_k) + w(t),  t ∈ [t_k, t_k + T),
//!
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
//! interval arithmetic: a relative allowance of 10⁻⁹ covers the rounding of these 2×2 products.

use nalgebra::{Matrix2, RowVector2, Vector2};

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
}

/// Upper bounds of the loop's peak gains, and its certificate of contraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledGains {
    /// w → e(t), s².
    pub e: f64,
    /// w → ė(t), s.
    pub ed: f64,
    /// w → u_k = k_p e_k + k_v ė_k, 1.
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
    /// sup_k |k_p e_k + k_v ė_k|, rad/s².
    pub u: f64,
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

/// The contraction certificate: the block length p (a power of two) with ‖Φ^p‖₂ ≤ 1/2.
fn contraction_block(phi: &Matrix2<f64>) -> Result<usize, String> {
    let mut psi = *phi;
    let mut p = 1usize;
    while p <= MAX_BLOCK {
        if !psi.iter().all(|x| x.is_finite()) {
            break;
        }
        if spectral_norm2(&psi) * (1.0 + ALLOWANCE) <= 0.5 {
            return Ok(p);
        }
        psi = psi * psi;
        p *= 2;
    }
    Err(format!(
        "the sampled loop does not contract within {MAX_BLOCK} periods: ‖Φ^p‖₂ > 1/2 for every p ≤ {MAX_BLOCK} (spectral radius of Φ {})",
        phi.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0f64, f64::max)
    ))
}

/// ‖A‖₂ of a 2×2 matrix: √λ_max(AᵀA), in closed form.
fn spectral_norm2(a: &Matrix2<f64>) -> f64 {
    let g = a.transpose() * a;
    let (p, q, r) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
    let half = 0.5 * (p + r);
    let rad = (0.25 * (p - r) * (p - r) + q * q).sqrt();
    let norm = (half + rad).sqrt();
    // NaN (from overflow) must not pass for a small norm.
    if norm.is_finite() {
        norm
    } else {
        f64::INFINITY
    }
}

impl SampledPd {
    /// K = [k_p, k_v].
    fn k(&self) -> RowVector2<f64> {
        RowVector2::new(self.kp, self.kv)
    }

    /// E(τ) = [[1, τ], [0, 1]] − [τ²/2; τ]K.
    fn e_of(&self, tau: f64) -> Matrix2<f64> {
        let k = self.k();
        Matrix2::new(1.0, tau, 0.0, 1.0) - Vector2::new(0.5 * tau * tau, tau) * k
    }

    /// Φ = E(T), the one-period map.
    pub fn phi(&self) -> Matrix2<f64> {
        self.e_of(self.period)
    }

    fn check(&self) -> Result<usize, String> {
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
        contraction_block(&self.phi())
    }

    /// Σ_{m≥0} ∫₀^T |cΦ^m b(s)| ds, an upper bound (tail included), summed in blocks of `block`.
    fn kernel_sum(&self, block: usize, c: RowVector2<f64>) -> f64 {
        let t = self.period;
        let phi = self.phi();
        let b_max = Vector2::new(t, 1.0).norm();
        let mut v = c;
        let mut sum = 0.0;
        for _ in 0..(MAX_TERMS / block).max(1) {
            // This block's integrals, and the bound of everything from its start on.
            let (mut integrals, mut norms) = (0.0, 0.0);
            for _ in 0..block {
                // c Φ^m b(s) = v₀ s + v₁.
                integrals += int_abs_linear(v[0], v[1], t);
                norms += v.norm();
                v *= phi;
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
            v *= phi;
        }
        sum + 2.0 * t * b_max * norms
    }

    /// The contraction certificate alone: the block p with ‖Φ^p‖₂ ≤ 1/2 (so x_k → 0 geometrically),
    /// or why there is none within the cap.
    pub fn contraction(&self) -> Result<usize, String> {
        self.check()
    }

    /// The peak gains w → e, ė, u (upper bounds), or why the loop is not contractive.
    pub fn gains(&self) -> Result<SampledGains, String> {
        let block = self.check()?;
        let t = self.period;
        let up = 1.0 + ALLOWANCE;
        let u = self.kernel_sum(block, self.k()) * up;
        let half_step = 0.5 * t / GRID as f64;
        let grid = |f: &dyn Fn(f64) -> f64| {
            (0..=GRID)
                .map(|i| f(t * i as f64 / GRID as f64))
                .fold(0.0f64, f64::max)
        };
        let f_ed = |tau: f64| {
            let c = RowVector2::new(0.0, 1.0) * self.e_of(tau);
            self.kernel_sum(block, c) + tau
        };
        let ed = (grid(&f_ed) + (u + 1.0) * half_step) * up;
        let f_e = |tau: f64| {
            let c = RowVector2::new(1.0, 0.0) * self.e_of(tau);
            self.kernel_sum(block, c) + 0.5 * tau * tau
        };
        let e = (grid(&f_e) + ed * half_step) * up;
        Ok(SampledGains { e, ed, u, block })
    }

    /// The free response's peaks from `x0` = [e(0), ė(0)] (w = 0).
    pub fn free_response(&self, x0: [f64; 2]) -> Result<FreePeaks, String> {
        let block = self.check()?;
        let t = self.period;
        let phi = self.phi();
        let k = self.k();
        // Bounds of one period's peaks per unit ‖x_k‖₂.
        let kn = k.norm();
        let per_e = 1.0 + t + 0.5 * t * t * kn;
        let per_ed = 1.0 + t * kn;
        let mut x = Vector2::new(x0[0], x0[1]);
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
                let u = (k * x)[0];
                // e(τ) = e + τ ė − τ²u/2 on [0, T]: the ends and the vertex τ = ė/u.
                let at = |tau: f64| (e + tau * ed - 0.5 * tau * tau * u).abs();
                let mut pe = at(0.0).max(at(t));
                if u != 0.0 && ed / u > 0.0 && ed / u < t {
                    pe = pe.max(at(ed / u));
                }
                peaks.e = peaks.e.max(pe);
                peaks.ed = peaks.ed.max(ed.abs()).max((ed - t * u).abs());
                peaks.u = peaks.u.max(u.abs());
                largest = largest.max(x.norm());
                x = phi * x;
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
            let g = SampledPd {
                kp,
                kv,
                period: 1e-4,
            }
            .gains()
            .unwrap();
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
        let total = periods * sub;
        let h = pd.period / sub as f64;
        (0..sub)
            .map(|s| {
                let (mut e, mut ed) = (0.0f64, 0.0f64);
                let mut out = Vec::with_capacity(total);
                let mut u = 0.0;
                for o in 0..total {
                    if o % sub == 0 {
                        u = pd.kp * e + pd.kv * ed;
                    }
                    let a = -u + if o == s { 1.0 } else { 0.0 };
                    e += ed * h + 0.5 * a * h * h;
                    ed += a * h;
                    out.push((e, ed, u));
                }
                out
            })
            .collect()
    }

    /// A brute-force run of the held loop, separately written: the response of e to a unit input
    /// on one sub-step (exact for a piecewise-constant input), shifted by whole periods (the loop is
    /// T-periodic); the bang-bang input sign(kernel) reaches Σ|kernel| at each output time.
    #[test]
    fn the_gain_is_reached_by_a_bang_bang_input() {
        let pd = SampledPd {
            kp: 131.0,
            kv: 16.5,
            period: 0.0127,
        };
        let g = pd.gains().unwrap();
        let sub = 64;
        let periods = 300;
        let total = periods * sub;
        let resp = unit_responses(&pd, sub, periods);
        let peak = (total - sub..total)
            .map(|o| {
                let mut sum = 0.0;
                for k in 0..periods {
                    for (s, r) in resp.iter().enumerate() {
                        let j = k * sub + s;
                        if j <= o {
                            sum += r[o - k * sub].0.abs();
                        }
                    }
                }
                sum
            })
            .fold(0.0f64, f64::max);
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
        let pd = SampledPd {
            kp: 104.0,
            kv: 12.0,
            period: 0.015,
        };
        let g = pd.gains().unwrap();
        let sub = 64;
        let periods = 300;
        let total = periods * sub;
        let h = pd.period / sub as f64;
        let resp: Vec<Vec<(f64, f64)>> = unit_responses(&pd, sub, periods)
            .into_iter()
            .map(|r| r.into_iter().map(|(_, ed, u)| (ed, u)).collect())
            .collect();
        let peak = |pick: &dyn Fn((f64, f64)) -> f64| {
            (total - sub..total)
                .map(|o| {
                    let mut sum = 0.0;
                    for k in 0..periods {
                        for (s, r) in resp.iter().enumerate() {
                            if k * sub + s <= o {
                                sum += pick(r[o - k * sub]).abs();
                            }
                        }
                    }
                    sum
                })
                .fold(0.0f64, f64::max)
        };
        let ed = peak(&|(ed, _)| ed);
        assert!(
            ed <= g.ed && ed >= 0.97 * g.ed,
            "ė: reached {ed}, bound {}",
            g.ed
        );
        // u is sampled at the start of a period: its kernel for steps of earlier periods.
        let u = (0..sub)
            .map(|_| {
                let o = total - sub;
                let mut sum = 0.0;
                for k in 0..periods {
                    for (s, r) in resp.iter().enumerate() {
                        if k * sub + s < o {
                            sum += r[o - k * sub].1.abs();
                        }
                    }
                }
                sum
            })
            .fold(0.0f64, f64::max);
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
        let pd = SampledPd {
            kp: 100.0,
            kv: 20.0,
            period: 1e-3,
        };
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
        let at = |period| {
            SampledPd {
                kp: 100.0,
                kv: 20.0,
                period,
            }
            .gains()
        };
        assert!(at(0.099).is_ok());
        assert!(at(0.101).is_err());
    }

    #[test]
    fn an_unstable_period_is_refused() {
        // kv T ≥ 2 or so: the held loop is unstable.
        let pd = SampledPd {
            kp: 400.0,
            kv: 60.0,
            period: 0.05,
        };
        assert!(pd.gains().is_err());
    }
}

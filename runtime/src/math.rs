//! Scalar functions for `no_std` generated code (core has no transcendental functions).

/// Above this |x| the three-part Cody-Waite reduction below loses bits (k·π/2 must be exact in
/// two 33-bit pieces, so k < 2^20); such angles take libm's exact reduction instead.
const FAST_LIMIT: f64 = 1.0e5;

/// (sin x, cos x), to within about one ulp plus 1e-16·|x|/1e5 absolute error.
///
/// Generated code evaluates the sine and cosine of every joint angle once per call, and on small
/// arms that dominates the call (libm's `sincos` is ~15 ns here: a general reduction, two
/// branches on the range and a quadrant switch). Joint angles are moderate, so this reduces by
/// the nearest multiple of π/2 with a three-part Cody-Waite constant, evaluates musl's minimax
/// kernels on [−π/4, π/4] (the same polynomials libm uses, without the tail term) and applies
/// the quadrant by swap and sign flips, without data-dependent branches. Non-finite and huge
/// arguments fall back to libm.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // Written so that NaN takes the fallback too.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(abs(x) < FAST_LIMIT) {
        return libm::sincos(x);
    }
    let ([s], [c]) = fast([x]);
    (s, c)
}

/// (sin xᵢ, cos xᵢ) for every lane: the same values as [`sin_cos`] bit for bit. The generated
/// code calls it once with all the joint angles a function needs: a reduction and the kernels
/// are ~40 dependent operations, and with the lanes side by side the compiler packs two angles
/// into each SSE2 instruction instead of paying that latency per joint. If any lane is huge or
/// non-finite, every lane takes [`sin_cos`].
#[inline]
pub fn sin_cos_n<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    // `!(a < b)` so that NaN counts as slow.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    let slow = x.iter().any(|&xi| !(abs(xi) < FAST_LIMIT));
    if slow {
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        for ((si, ci), xi) in s.iter_mut().zip(c.iter_mut()).zip(x) {
            (*si, *ci) = sin_cos(xi);
        }
        return (s, c);
    }
    fast(x)
}

#[inline]
fn abs(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & !(1u64 << 63))
}

/// The fast path for |xᵢ| < [`FAST_LIMIT`], stage by stage over all lanes (structure of arrays,
/// so each stage is one operation per lane that the SLP vectorizer packs; a loop over lanes of
/// the whole scalar path was packed only in part): reduction by the nearest multiple k of π/2,
/// musl's `__sin` and `__cos` minimax polynomials on [−π/4, π/4] (tail y = 0), then the quadrant
/// k mod 4 by a swap and sign flips done on the bits.
// The constants are musl's, digit for digit, so they can be checked against the source.
#[allow(clippy::excessive_precision)]
#[inline(always)]
fn fast<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    // π/2 = PIO2_1 + PIO2_2 + PIO2_2T, the first two with 33 significant bits (musl's constants).
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
    const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
    const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
    const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
    // Adding and subtracting 1.5·2^52 rounds to the nearest integer (ties to even) for
    // |t| < 2^51; core has no `round` in `no_std`.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    const S1: f64 = -1.666_666_666_666_663_243_48e-01;
    const S2: f64 = 8.333_333_333_322_489_461_24e-03;
    const S3: f64 = -1.984_126_982_985_794_931_34e-04;
    const S4: f64 = 2.755_731_370_707_006_767_89e-06;
    const S5: f64 = -2.505_076_025_340_686_341_95e-08;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    const C1: f64 = 4.166_666_666_666_660_190_37e-02;
    const C2: f64 = -1.388_888_888_887_410_957_49e-03;
    const C3: f64 = 2.480_158_728_947_672_941_78e-05;
    const C4: f64 = -2.755_731_435_139_066_330_35e-07;
    const C5: f64 = 2.087_572_321_298_174_827_90e-09;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    fn lanes<const N: usize>(f: impl FnMut(usize) -> f64) -> [f64; N] {
        core::array::from_fn(f)
    }
    let t = lanes::<N>(|i| x[i] * FRAC_2_PI + ROUND);
    let kf = lanes::<N>(|i| t[i] - ROUND);
    // |kf| < 2^17, so the products with the 33-bit pieces are exact.
    let r = lanes::<N>(|i| ((x[i] - kf[i] * PIO2_1) - kf[i] * PIO2_2) - kf[i] * PIO2_2T);
    let z = lanes::<N>(|i| r[i] * r[i]);
    let w = lanes::<N>(|i| z[i] * z[i]);
    let rs = lanes::<N>(|i| S2 + z[i] * (S3 + z[i] * S4) + z[i] * w[i] * (S5 + z[i] * S6));
    let sin = lanes::<N>(|i| r[i] + z[i] * r[i] * (S1 + z[i] * rs[i]));
    let rc = lanes::<N>(|i| {
        z[i] * (C1 + z[i] * (C2 + z[i] * C3)) + w[i] * w[i] * (C4 + z[i] * (C5 + z[i] * C6))
    });
    let hz = lanes::<N>(|i| 0.5 * z[i]);
    let one_minus = lanes::<N>(|i| 1.0 - hz[i]);
    let cos = lanes::<N>(|i| one_minus[i] + (((1.0 - one_minus[i]) - hz[i]) + z[i] * rc[i]));
    // t = 1.5·2^52 + k exactly, so the low bits of its mantissa are k in two's complement: the
    // quadrant comes from them by integer lane operations (SSE2 has no f64 → i64 conversion).
    // Quadrant k mod 4: (s, c), (c, −s), (−s, −c), (−c, s).
    let k = t.map(f64::to_bits);
    let odd = k.map(|k| 0u64.wrapping_sub(k & 1));
    let pick = |a: &[f64; N], b: &[f64; N], flip: &dyn Fn(u64) -> u64| {
        lanes::<N>(|i| {
            let bits = (b[i].to_bits() & odd[i]) | (a[i].to_bits() & !odd[i]);
            f64::from_bits(bits ^ flip(k[i]))
        })
    };
    let s = pick(&sin, &cos, &|k| (k & 2) << 62);
    let c = pick(&cos, &sin, &|k| (k.wrapping_add(1) & 2) << 62);
    (s, c)
}

/// sign(x) ∈ {−1, 0, 1}; unlike `f64::signum`, sign(0) = 0, as Coulomb friction needs.
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// √x.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// The least non-negative remainder of `x` modulo `m` > 0, in [0, m): `f64::rem_euclid`, which
/// needs `std`; `%` (IEEE fmod) is available in `core`.
#[inline]
pub fn rem_euclid(x: f64, m: f64) -> f64 {
    let r = x % m;
    if r < 0.0 {
        r + m
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rem_euclid_is_std_rem_euclid() {
        extern crate std;
        for &(x, m) in &[
            (5.3, 2.0),
            (-5.3, 2.0),
            (0.0, 1.5),
            (-0.0, 1.5),
            (-2.0, 2.0),
            (1e9 + 0.25, 0.5),
            (-1e-300, 3.0),
        ] {
            assert_eq!(
                rem_euclid(x, m),
                std::primitive::f64::rem_euclid(x, m),
                "{x} mod {m}"
            );
        }
    }

    #[test]
    fn sign_of_zero_is_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(-3.0), -1.0);
        assert_eq!(sign(1e-300), 1.0);
        let (s, c) = sin_cos(0.5);
        assert!((s * s + c * c - 1.0).abs() < 1e-15);
    }

    /// The fast path against libm's correctly reduced `sincos`: a dense sweep over joint-angle
    /// ranges, points next to multiples of π/4 and π/2 (quadrant and kernel boundaries), tiny and
    /// zero arguments, the fallback range and non-finite inputs.
    #[test]
    fn sin_cos_matches_libm() {
        let check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (ls, lc) = libm::sincos(x);
            if !x.is_finite() {
                assert!(s.is_nan() && c.is_nan(), "{x}");
                return;
            }
            // One ulp of 1 plus the reduction's k·|π/2 − PIO2_1 − PIO2_2 − PIO2_2T| term.
            let tol = 2.3e-16 + 1e-21 * x.abs();
            assert!((s - ls).abs() <= tol, "sin({x}) = {s}, libm {ls}");
            assert!((c - lc).abs() <= tol, "cos({x}) = {c}, libm {lc}");
        };
        let mut x = -40.0;
        while x < 40.0 {
            check(x);
            x += 0.000_731;
        }
        for k in -200..=200 {
            let base = k as f64 * core::f64::consts::FRAC_PI_4;
            for d in [0.0, 1e-300, 1e-17, 1e-9, 1e-3] {
                check(base + d);
                check(base - d);
            }
        }
        for x in [0.0, -0.0, 1e-310, -1e-310, 99_999.9, 1e5, -1e5, 3e7, 1e300] {
            check(x);
        }
        // sin(−0) comes out as +0 (libm: −0); no dynamics term depends on the sign of a zero.
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            check(x);
        }
    }

    /// The lane version is the scalar one, bit for bit, for every lane count the generated code
    /// uses and with a slow lane (huge or NaN) anywhere in the call.
    #[test]
    fn sin_cos_n_is_sin_cos_per_lane() {
        fn same<const N: usize>(x: [f64; N]) {
            let (s, c) = sin_cos_n(x);
            for i in 0..N {
                let (si, ci) = sin_cos(x[i]);
                assert_eq!(s[i].to_bits(), si.to_bits(), "sin lane {i} of {x:?}");
                assert_eq!(c[i].to_bits(), ci.to_bits(), "cos lane {i} of {x:?}");
            }
        }
        // A fixed-seed xorshift stream over ±50 rad, then specials in each lane.
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 100.0 - 50.0
        };
        for _ in 0..20_000 {
            same([next()]);
            same([next(), next()]);
            same([next(), next(), next(), next(), next(), next(), next()]);
        }
        for special in [
            f64::NAN,
            f64::INFINITY,
            -1e6,
            1e5,
            0.0,
            -0.0,
            core::f64::consts::FRAC_PI_4,
        ] {
            for lane in 0..3 {
                let mut x = [0.3, -2.0, 7.5];
                x[lane] = special;
                same(x);
            }
        }
    }
}

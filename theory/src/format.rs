//! Number formatting shared by the theories' notes and the rendered reports: 6 significant
//! digits, and directed (outward) rounding for certified intervals, so that a shown interval
//! still contains the certified one.

use crate::checks::GainValue;

/// Significant digits shown in the Markdown.
pub const SIG_DIGITS: usize = 6;

/// Rounding direction for [`fmt_num_dir`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Round {
    /// Round to nearest.
    Nearest,
    /// Round towards −∞ (for lower ends of certified intervals).
    Down,
    /// Round towards +∞ (for upper ends of certified intervals).
    Up,
}

/// Formats a number with [`SIG_DIGITS`] significant digits, rounded to nearest.
pub fn fmt_num(x: f64) -> String {
    fmt_num_dir(x, Round::Nearest)
}

/// A side or margin of a condition as shown: [`fmt_num`], except that a side the theory could not
/// compute (NaN) reads "not computed" (the condition's note says why) instead of `NaN`.
pub fn fmt_side(x: f64) -> String {
    if x.is_nan() {
        "not computed".into()
    } else {
        fmt_num(x)
    }
}

/// Formats a number with [`SIG_DIGITS`] significant digits in the given
/// rounding direction (directed rounding is exact: the shown value is ≤ `x`
/// for [`Round::Down`] and ≥ `x` for [`Round::Up`]). Plain decimal notation for
/// magnitudes in [1e-3, 1e6), scientific otherwise; trailing zeros trimmed.
pub fn fmt_num_dir(x: f64, dir: Round) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let neg = x < 0.0;
    let a = x.abs();
    // Exact decimal expansion of `a` (an f64 has at most 767 significant digits).
    let exact = format!("{:.780e}", a);
    let (mant, exp) = exact.split_once('e').expect("scientific format");
    let mut exp: i32 = exp.parse().expect("exponent");
    let digits: Vec<u8> = mant
        .bytes()
        .filter(u8::is_ascii_digit)
        .map(|b| b - b'0')
        .collect();
    let mut n: u64 = digits[..SIG_DIGITS]
        .iter()
        .fold(0, |acc, &d| acc * 10 + u64::from(d));
    let rest = &digits[SIG_DIGITS..];
    let rest_nonzero = rest.iter().any(|&d| d != 0);
    // Direction on the magnitude: rounding `x` down means rounding |x| up when x < 0.
    let up = match dir {
        Round::Nearest => {
            rest[0] > 5 || (rest[0] == 5 && (rest[1..].iter().any(|&d| d != 0) || n % 2 == 1))
        }
        Round::Down => neg && rest_nonzero,
        Round::Up => !neg && rest_nonzero,
    };
    if up {
        n += 1;
        if n == 10u64.pow(SIG_DIGITS as u32) {
            n /= 10;
            exp += 1;
        }
    }
    let s = format_digits(n, exp);
    if neg {
        format!("-{s}")
    } else {
        s
    }
}

/// Renders the SIG_DIGITS-digit integer `n` (leading digit nonzero) times
/// 10^(exp - SIG_DIGITS + 1).
fn format_digits(n: u64, exp: i32) -> String {
    let ds = n.to_string();
    debug_assert_eq!(ds.len(), SIG_DIGITS);
    if (-3..6).contains(&exp) {
        let s = if exp >= 0 {
            let int_len = exp as usize + 1;
            format!("{}.{}", &ds[..int_len], &ds[int_len..])
        } else {
            format!("0.{}{}", "0".repeat((-exp - 1) as usize), ds)
        };
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let frac = ds[1..].trim_end_matches('0');
        if frac.is_empty() {
            format!("{}e{}", &ds[..1], exp)
        } else {
            format!("{}.{}e{}", &ds[..1], frac, exp)
        }
    }
}

/// Formats a certified interval outwards: `[lo↓, hi↑]`.
pub fn fmt_interval_outward(iv: [f64; 2]) -> String {
    format!(
        "[{}, {}]",
        fmt_num_dir(iv[0], Round::Down),
        fmt_num_dir(iv[1], Round::Up)
    )
}

/// Formats an interval to nearest: `[lo, hi]`.
pub fn fmt_interval(iv: [f64; 2]) -> String {
    format!("[{}, {}]", fmt_num(iv[0]), fmt_num(iv[1]))
}

/// Formats a vector `[a, b, …]`.
pub fn fmt_vec(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| fmt_num(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// Formats a gain value.
pub fn fmt_gain(g: &GainValue) -> String {
    match g {
        GainValue::Scalar(x) => fmt_num(*x),
        GainValue::Vector(v) => fmt_vec(v),
        GainValue::Matrix(m) => {
            let rows: Vec<String> = m.iter().map(|r| fmt_vec(r)).collect();
            format!("[{}]", rows.join(", "))
        }
    }
}

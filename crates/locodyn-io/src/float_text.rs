//! Numbers as text for the CSV files, fast: `{:.7e}` (8 significant digits, scientific) without
//! the formatting machinery, which is most of the cost of writing `timeseries.csv`.
//!
//! The 8 digits come from one multiplication or division by an exactly representable power of
//! ten (at most 10²²), so the scaled value x ∈ [10⁷, 10⁸) is within 1.2·10⁻⁸ of the exact one.
//! Its rounding is then the exact decimal rounding except where x lies within 10⁻⁶ of a half;
//! those values, and zeros, non-finite and far-out magnitudes, go to `{:.7e}` itself. The text
//! is therefore always byte for byte what `format!("{v:.7e}")` gives (tested on 10⁶ values).

use std::fmt::Write as _;

/// 10^0 … 10^22, the powers of ten that f64 holds exactly.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Appends `v` to `out` exactly as `write!(out, "{v:.7e}")` would.
pub fn push_sci7(out: &mut String, v: f64) {
    match digits(v) {
        Some((mantissa, exponent)) => {
            let mut buf = [0u8; 24];
            let mut n = 0;
            if v < 0.0 {
                buf[0] = b'-';
                n = 1;
            }
            buf[n] = b'0' + (mantissa / 10_000_000) as u8;
            buf[n + 1] = b'.';
            let mut rest = mantissa % 10_000_000;
            for i in (0..7).rev() {
                buf[n + 2 + i] = b'0' + (rest % 10) as u8;
                rest /= 10;
            }
            n += 9;
            buf[n] = b'e';
            n += 1;
            if exponent < 0 {
                buf[n] = b'-';
                n += 1;
            }
            let mut e = exponent.unsigned_abs();
            let start = n;
            loop {
                buf[n] = b'0' + (e % 10) as u8;
                n += 1;
                e /= 10;
                if e == 0 {
                    break;
                }
            }
            buf[start..n].reverse();
            // Only ASCII digits, signs, '.' and 'e' were written.
            out.push_str(std::str::from_utf8(&buf[..n]).unwrap_or_default());
        }
        None => {
            let _ = write!(out, "{v:.7e}");
        }
    }
}

/// The 8 significant digits (10⁷ ≤ m < 10⁸) and the decimal exponent of |v|, or `None` where
/// the fast path cannot guarantee the exact rounding.
fn digits(v: f64) -> Option<(u64, i32)> {
    let a = v.abs();
    if !a.is_normal() {
        return None;
    }
    // Decimal exponent estimate from the binary one (within one of the truth).
    let binary = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let mut e = (binary as f64 * std::f64::consts::LOG10_2).floor() as i32;
    for _ in 0..3 {
        let k = 7 - e;
        let x = if k >= 0 {
            a * *POW10.get(k as usize)?
        } else {
            a / *POW10.get((-k) as usize)?
        };
        if (x - x.floor() - 0.5).abs() < 1e-6 {
            return None;
        }
        if x < 9_999_999.5 {
            e -= 1;
        } else if x >= 99_999_999.5 {
            e += 1;
        } else {
            let m = x.round() as u64;
            return Some(if m >= 100_000_000 {
                (m / 10, e + 1)
            } else {
                (m, e)
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(v: f64) {
        let mut fast = String::new();
        push_sci7(&mut fast, v);
        assert_eq!(fast, format!("{v:.7e}"), "bits {:#x}", v.to_bits());
    }

    /// Byte for byte `{:.7e}` (the standard library's exact formatting is the reference): a
    /// million values spread over 10⁻⁴⁰ … 10⁴⁰ with random mantissas, both signs; the decimal
    /// boundaries and exact ties (9.9999995, 1.00000005·10ⁿ, integers ending in 5 at the 9th
    /// digit); zero, subnormals, infinities and NaN.
    #[test]
    fn equals_the_standard_formatting() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            // SplitMix64 (Steele, Lea & Flood 2014).
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        let mut fast = 0;
        for _ in 0..1_000_000 {
            let r = next();
            let mantissa = 1.0 + (r >> 11) as f64 / (1u64 << 53) as f64 * 9.0;
            let exponent = (next() % 81) as i32 - 40;
            let sign = if r & 1 == 0 { 1.0 } else { -1.0 };
            let v = sign * mantissa * 10f64.powi(exponent);
            check(v);
            fast += usize::from(digits(v).is_some());
        }
        // The fast path, not the fallback, wrote those within its range: 45 of the 81 decimal
        // exponents (|7 − e| ≤ 22, so −15 ≤ e ≤ 29); the others always fall back.
        assert!(
            fast > 550_000,
            "fast path for {fast} of 10⁶ (expected 45/81 of them)"
        );
        for n in -30..30 {
            let p = 10f64.powi(n);
            for v in [
                p,
                p * 9.9999995,
                p * 9.99999949999,
                p * 9.99999950001,
                p * 1.00000005,
                p * 1.000000049999,
                p * 1.2345678,
                -p,
            ] {
                check(v);
                check(f64::from_bits(v.to_bits() + 1));
                check(f64::from_bits(v.to_bits() - 1));
            }
        }
        for v in [
            123_456_785.0,
            123_456_775.0,
            0.5,
            2.5,
            0.0,
            -0.0,
            5e-324,
            2.2e-308,
            1.7976931348623157e308,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ] {
            check(v);
        }
    }
}

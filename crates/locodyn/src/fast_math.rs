//! Inlined exp and ln for the hot loops (roller contacts, traction, per-step fatigue damage):
//! glibc's `exp`, `log` and `pow` cost a call each and about twice the instructions, and
//! `f64::cbrt` is a software routine. Both functions are accurate to a few ulp, so a result
//! computed with them differs from the libm one by rounding only.

/// e^x, inlined and branch-free (vectorisable), for the hot loop of the bearing model; glibc's
/// `exp` costs a call and twice the instructions. Range reduction x = k·ln 2 + r, |r| ≤ ln2/2,
/// e^x = 2^k·p(r) with p the degree-12 Taylor polynomial in Estrin form (truncation < 3·10⁻¹⁶);
/// k is read from the bits of x·log₂e + 1.5·2⁵² (round to nearest). Relative error a few ulp
/// (tested against `f64::exp`); 0 below −700, saturates at e^700.
#[inline(always)]
pub(crate) fn exp_fast(x: f64) -> f64 {
    const LN2_HI: f64 = 0.6931471801362932; // ln 2 to 30 significant bits: k·HI is exact
    const LN2_LO: f64 = 4.236521365809284e-10;
    const ROUND: f64 = 6755399441055744.0; // 1.5·2^52
    let xc = x.clamp(-700.0, 700.0);
    let t = xc * std::f64::consts::LOG2_E + ROUND;
    let kf = t - ROUND;
    let k = (t.to_bits() as i64).wrapping_sub(ROUND.to_bits() as i64);
    let r = (xc - kf * LN2_HI) - kf * LN2_LO;
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let a0 = 1.0 + r;
    let a1 = 1.0 / 2.0 + r * (1.0 / 6.0);
    let a2 = 1.0 / 24.0 + r * (1.0 / 120.0);
    let a3 = 1.0 / 720.0 + r * (1.0 / 5040.0);
    let a4 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
    let a5 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
    let a6 = 1.0 / 479001600.0;
    let b0 = a0 + r2 * a1;
    let b1 = a2 + r2 * a3;
    let b2 = a4 + r2 * a5;
    let p = (b0 + r4 * b1) + r8 * (b2 + r4 * a6);
    let scale = f64::from_bits(((k + 1023) as u64) << 52);
    if x < -700.0 { 0.0 } else { p * scale }
}

/// ln x for finite x > 0 (normal numbers), inlined: x = 2^e·m with m ∈ [√½, √2),
/// ln m = 2·atanh(s), s = (m − 1)/(m + 1), |s| ≤ 0.1716, series to s²¹ (truncation < 10⁻¹⁷).
#[inline(always)]
pub(crate) fn ln_fast(x: f64) -> f64 {
    const LN2_HI: f64 = 0.6931471801362932;
    const LN2_LO: f64 = 4.236521365809284e-10;
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let s4 = s2 * s2;
    // 2·(1 + s²/3 + s⁴/5 + … + s²⁰/21), Estrin in s².
    let q0 = 2.0 + s2 * (2.0 / 3.0);
    let q1 = 2.0 / 5.0 + s2 * (2.0 / 7.0);
    let q2 = 2.0 / 9.0 + s2 * (2.0 / 11.0);
    let q3 = 2.0 / 13.0 + s2 * (2.0 / 15.0);
    let q4 = 2.0 / 17.0 + s2 * (2.0 / 19.0);
    let s8 = s4 * s4;
    let lo = q0 + s4 * q1;
    let hi = q2 + s4 * q3 + s8 * (q4 + s4 * (2.0 / 21.0));
    let ln_m = s * (lo + s8 * hi);
    let ef = e as f64;
    ef * LN2_HI + (ln_m + ef * LN2_LO)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The inlined exp and ln agree with the correctly rounded libm values to a few ulp over the
    /// ranges the models use (traction −c|ΔV| ∈ [−700, 0], approaches δ ∈ [10⁻¹², 1] m, loads and
    /// load ratios up to 10¹²).
    #[test]
    fn fast_exp_and_ln_match_libm() {
        let mut worst_exp: f64 = 0.0;
        let mut x = -700.0;
        while x < 700.0 {
            let rel = (exp_fast(x) / x.exp() - 1.0).abs();
            worst_exp = worst_exp.max(rel);
            x += 0.0137;
        }
        for &x in &[
            0.0,
            -1e-300,
            1e-17,
            -0.5 * std::f64::consts::LN_2 / 32.0,
            -3.0,
            2.0,
        ] {
            worst_exp = worst_exp.max((exp_fast(x) / x.exp() - 1.0).abs());
        }
        assert!(worst_exp < 1e-15, "exp: {worst_exp:e}");
        assert_eq!(exp_fast(-701.0), 0.0);
        assert_eq!(exp_fast(0.0), 1.0);
        let mut worst_ln: f64 = 0.0;
        let mut x: f64 = 1e-12;
        while x < 1e12 {
            let rel = (ln_fast(x) - x.ln()).abs() / x.ln().abs().max(1.0);
            worst_ln = worst_ln.max(rel);
            x *= 1.000_37;
        }
        for &x in &[
            1.0,
            std::f64::consts::SQRT_2,
            2.0,
            1e-300,
            1e300,
            0.999_999_999,
        ] {
            worst_ln = worst_ln.max((ln_fast(x) - x.ln()).abs() / x.ln().abs().max(1.0));
        }
        assert!(worst_ln < 1e-15, "ln: {worst_ln:e}");
    }
}

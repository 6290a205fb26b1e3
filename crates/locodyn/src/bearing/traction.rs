//! Lubricant traction curve of the roller–race contacts.
//!
//! μ(ΔV) = sgn(ΔV)·[(a + b·|ΔV|)·e^(−c·|ΔV|) + d], ΔV the slip velocity (m/s) of the race surface
//! relative to the roller surface at the contact. The form is the one of the source paper
//! (Guo et al. 2021, eq. for μ; its minus sign was lost in the text conversion) and of the
//! skidding literature it cites. Constraints (`docs/bearing.md` §4.5): μ(0) = a + d = 0 (pure
//! rolling transmits no traction), so a = −d; μ(∞) = d, the limiting traction; the peak lies at
//! ΔV* = 1/c − a/b. The function is odd, continuous, and its slope μ'(ΔV) = [b − c·(a + b|ΔV|)]·
//! e^(−c|ΔV|) is even and continuous, which the linearly implicit roller step relies on.

use crate::{Error, Result};

/// Traction coefficient as a function of the slip velocity, with its analytic derivative.
///
/// The coefficients are private so that every value in use has passed [`TractionCurve::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionCurve {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

impl TractionCurve {
    /// Placeholder set a = −0.1, b = 22 s/m, c = 77 s/m, d = 0.1 (ΔV in m/s).
    ///
    /// **Unverified**: recalled from memory of Tu, Shao & Mechefske (J. Mech. Sci. Technol. 2012)
    /// and Liu, Chen et al. (MSSP 2021), not checked against the originals (`docs/bearing.md` §4.5,
    /// tag \[M\]). It gives μ(0) = 0, a slope 29.7 s/m at zero slip, a peak μ ≈ 0.174 at
    /// ΔV ≈ 0.018 m/s and μ → 0.1 at large slip. Replace it by measured values when available.
    pub fn placeholder() -> Self {
        Self {
            a: -0.1,
            b: 22.0,
            c: 77.0,
            d: 0.1,
        }
    }

    /// A curve with μ ≡ 0 (friction off), for static checks.
    pub fn frictionless() -> Self {
        Self {
            a: 0.0,
            b: 0.0,
            c: 1.0,
            d: 0.0,
        }
    }

    /// Builds a curve from its four coefficients and checks the constraints of `docs/bearing.md` §4.5.
    ///
    /// * `a` — dimensionless, must equal −`d` (so that μ(0) = 0), relative tolerance 1e−9;
    /// * `b_s_per_m` — s/m, ≥ 0;
    /// * `c_s_per_m` — s/m, > 0 (the exponential decay of the peak);
    /// * `d` — dimensionless limiting traction, 0 ≤ d ≤ 1.
    ///
    /// The peak coefficient must not exceed 1.
    pub fn new(a: f64, b_s_per_m: f64, c_s_per_m: f64, d: f64) -> Result<Self> {
        let (b, c) = (b_s_per_m, c_s_per_m);
        if !(d.is_finite() && (0.0..=1.0).contains(&d)) {
            return Err(Error::invalid(
                "traction.d",
                d,
                "limiting traction d must lie in [0, 1] (dimensionless)",
            ));
        }
        if !(a.is_finite() && (a + d).abs() <= 1e-9 * d.abs().max(1e-300)) {
            return Err(Error::invalid(
                "traction.a",
                a,
                format!(
                    "a must equal −d = {} so that μ(0) = a + d = 0 (docs/bearing.md §4.5; dimensionless)",
                    -d
                ),
            ));
        }
        if !(b.is_finite() && b >= 0.0) {
            return Err(Error::invalid(
                "traction.b_s_per_m",
                b,
                "b must be finite and ≥ 0 s/m",
            ));
        }
        if !(c.is_finite() && c > 0.0) {
            return Err(Error::invalid(
                "traction.c_s_per_m",
                c,
                "c must be finite and > 0 s/m",
            ));
        }
        let curve = Self { a: -d, b, c, d };
        let (_, mu_max) = curve.peak();
        if mu_max > 1.0 {
            return Err(Error::invalid(
                "traction.b_s_per_m",
                b,
                format!(
                    "the curve's peak coefficient {mu_max:.3} exceeds 1; lower b (s/m) or raise c (s/m)"
                ),
            ));
        }
        Ok(curve)
    }

    /// Coefficient a (dimensionless; equals −d).
    pub fn a(&self) -> f64 {
        self.a
    }

    /// Coefficient b, s/m.
    pub fn b_s_per_m(&self) -> f64 {
        self.b
    }

    /// Coefficient c, s/m.
    pub fn c_s_per_m(&self) -> f64 {
        self.c
    }

    /// Coefficient d, the limiting traction μ(∞) (dimensionless).
    pub fn d(&self) -> f64 {
        self.d
    }

    /// Traction coefficient μ (dimensionless, signed like the slip) at slip velocity `slip_m_s`.
    #[inline]
    pub fn coefficient(&self, slip_m_s: f64) -> f64 {
        self.coefficient_and_slope(slip_m_s).0
    }

    /// μ(ΔV) and dμ/dΔV (s/m) together; one exponential per call (inlined, branch-free).
    #[inline]
    pub fn coefficient_and_slope(&self, slip_m_s: f64) -> (f64, f64) {
        let s = slip_m_s.abs();
        let e = exp_fast(-self.c * s);
        let lin = self.a + self.b * s;
        let mu = (lin * e + self.d).copysign(slip_m_s);
        // Exactly zero slip: copysign keeps μ = ±0, which is 0 either way.
        let slope = (self.b - self.c * lin) * e;
        (mu, slope)
    }

    /// Slope dμ/dΔV at zero slip, b − a·c, s/m.
    pub fn initial_slope_s_per_m(&self) -> f64 {
        self.b - self.a * self.c
    }

    /// Peak of the curve: (slip velocity ΔV* in m/s, μ at the peak). ΔV* = 1/c − a/b; a curve with
    /// b = 0 rises monotonically to d, reported as (∞, d).
    pub fn peak(&self) -> (f64, f64) {
        if self.b <= 0.0 {
            return (f64::INFINITY, self.d);
        }
        let s = (1.0 / self.c - self.a / self.b).max(0.0);
        (s, self.coefficient(s))
    }
}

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

impl Default for TractionCurve {
    /// The unverified placeholder set, [`TractionCurve::placeholder`].
    fn default() -> Self {
        Self::placeholder()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/bearing.md §4.5 constraints and the quoted figures of the placeholder set:
    /// μ(0) = 0, μ(∞) = d, μ_max ≈ 0.174 at ΔV ≈ 0.018 m/s.
    #[test]
    fn placeholder_matches_bearing_md_4_5_figures() {
        let t = TractionCurve::placeholder();
        assert_eq!(t.coefficient(0.0), 0.0);
        assert!((t.coefficient(10.0) - 0.1).abs() < 1e-12);
        let (s, mu) = t.peak();
        assert!((s - 0.018).abs() < 0.0005, "peak slip {s}");
        assert!((mu - 0.174).abs() < 0.0005, "peak μ {mu}");
        assert!((t.initial_slope_s_per_m() - 29.7).abs() < 1e-12);
    }

    #[test]
    fn odd_function_and_analytic_slope_matches_finite_difference() {
        let t = TractionCurve::placeholder();
        for &s in &[-2.0, -0.03, -0.018, -1e-4, 1e-6, 0.005, 0.018, 0.05, 1.0] {
            let (mu, slope) = t.coefficient_and_slope(s);
            let (mun, slopen) = t.coefficient_and_slope(-s);
            assert_eq!(mu, -mun);
            assert_eq!(slope, slopen);
            let h = 1e-7;
            let fd = (t.coefficient(s + h) - t.coefficient(s - h)) / (2.0 * h);
            assert!(
                (fd - slope).abs() < 1e-5 * slope.abs().max(1.0),
                "s {s}: {fd} vs {slope}"
            );
        }
        // The slope is continuous through zero slip (the curve is C¹ because a + d = 0).
        let (_, s0) = t.coefficient_and_slope(0.0);
        let (_, s1) = t.coefficient_and_slope(1e-12);
        assert!((s0 - s1).abs() < 1e-6);
        // Negative slope beyond the peak (falling friction).
        assert!(t.coefficient_and_slope(0.05).1 < 0.0);
    }

    /// The inlined exp and ln agree with the correctly rounded libm values to a few ulp over the
    /// ranges the bearing model uses (traction −c|ΔV| ∈ [−700, 0], loads ln δ for δ ∈ [10⁻¹², 1]).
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
        while x < 1.0 {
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

    #[test]
    fn rejects_curves_that_violate_the_constraints() {
        assert!(TractionCurve::new(-0.1, 22.0, 77.0, 0.1).is_ok());
        assert!(TractionCurve::new(-0.05, 22.0, 77.0, 0.1).is_err()); // μ(0) ≠ 0
        assert!(TractionCurve::new(-0.1, 22.0, 0.0, 0.1).is_err()); // no decay
        assert!(TractionCurve::new(-0.1, -1.0, 77.0, 0.1).is_err());
        assert!(TractionCurve::new(-1.5, 22.0, 77.0, 1.5).is_err());
        assert!(TractionCurve::new(-0.1, 5000.0, 77.0, 0.1).is_err()); // peak > 1
        assert!(TractionCurve::new(f64::NAN, 22.0, 77.0, 0.1).is_err());
        let f = TractionCurve::frictionless();
        assert_eq!(f.coefficient(3.0), 0.0);
        assert_eq!(f.coefficient_and_slope(0.0).1, 0.0);
    }
}

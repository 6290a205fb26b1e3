//! Lubricant traction curve of the roller–race contacts.
//!
//! μ(ΔV) = sgn(ΔV)·[(a + b·|ΔV|)·e^(−c·|ΔV|) + d], ΔV the slip velocity (m/s) of the race surface
//! relative to the roller surface at the contact. The form is the one of the source paper
//! (Guo et al. 2021, eq. for μ; its minus sign was lost in the text conversion) and of the
//! skidding literature it cites. Constraints (`docs/bearing.md` §4.5): μ(0) = a + d = 0 (pure
//! rolling transmits no traction), so a = −d; μ(∞) = d, the limiting traction; the peak lies at
//! ΔV* = 1/c − a/b. The function is odd, continuous, and its slope μ'(ΔV) = [b − c·(a + b|ΔV|)]·
//! e^(−c|ΔV|) is even and continuous, which the linearly implicit roller step relies on.

use crate::fast_math::exp_fast;
use crate::lanes::{self, F, splat};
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

    /// [`TractionCurve::coefficient_and_slope`] for several slips at once (SIMD lanes), with the
    /// scalar version's arithmetic in each lane.
    #[inline(always)]
    pub(crate) fn coefficient_and_slope_lanes(&self, slip_m_s: F) -> (F, F) {
        let s = slip_m_s.abs();
        let e = lanes::exp_fast(splat(-self.c) * s);
        let lin = splat(self.a) + splat(self.b) * s;
        let mu = (lin * e + splat(self.d)).copysign(slip_m_s);
        let slope = (splat(self.b) - splat(self.c) * lin) * e;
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

//! ISO 281:2007 basic and modified rating life of radial roller bearings: L_10, L_10h, a_1,
//! a_ISO (viscosity ratio κ, contamination factor e_C, fatigue load limit C_u), L_nm.
//!
//! Units follow the standard: loads in N, speeds in r/min, viscosities in mm²/s, pitch diameter
//! in mm, lives in 10⁶ revolutions (Mrev) unless a name says otherwise.

use crate::fast_math::{exp_fast, ln_fast};
use crate::lanes::{self, F, LANES, Mask, select, splat};
use crate::{Error, Result};

/// Life exponent p of roller bearings, L_10 = (C/P)^p, dimensionless.
pub const ROLLER_LIFE_EXPONENT: f64 = 10.0 / 3.0;

/// Upper limit of a_ISO (ISO 281:2007), dimensionless.
pub const A_ISO_MAX: f64 = 50.0;

/// Upper limit of a_ISO when κ < 1 is replaced by κ = 1 for EP-doped lubricants, dimensionless.
pub const A_ISO_MAX_EP: f64 = 3.0;

/// Basic rating life L_10 = (C/P)^(10/3), Mrev, for dynamic rating `c_n` C and equivalent load
/// `p_n` P (N). P ≤ 0 gives infinity.
pub fn basic_rating_life_mrev(c_n: f64, p_n: f64) -> f64 {
    if p_n <= 0.0 {
        f64::INFINITY
    } else {
        (c_n / p_n).powf(ROLLER_LIFE_EXPONENT)
    }
}

/// Rating life in operating hours L_h = 10⁶/(60·n)·L, h, for a life `life_mrev` (Mrev) at a
/// constant speed `speed_rpm` n (r/min, > 0).
pub fn life_hours(life_mrev: f64, speed_rpm: f64) -> f64 {
    life_mrev * 1e6 / (60.0 * speed_rpm)
}

/// ISO 281:2007 table of the life adjustment factor for reliability: (S %, a_1). The rows
/// 90/95/96/97/98/99/99.95 are in a public ISO 281 implementation (NREL DG03), the others follow
/// from the standard's Weibull basis (docs/bearing.md §1.7).
pub const A1_TABLE: [(f64, f64); 14] = [
    (90.0, 1.0),
    (95.0, 0.64),
    (96.0, 0.55),
    (97.0, 0.47),
    (98.0, 0.37),
    (99.0, 0.25),
    (99.2, 0.22),
    (99.4, 0.19),
    (99.6, 0.16),
    (99.8, 0.12),
    (99.9, 0.093),
    (99.92, 0.087),
    (99.94, 0.080),
    (99.95, 0.077),
];

/// The Weibull expression behind the a_1 table (slope 1.5, minimum life 0.05·L_10):
/// a_1 = 0.95·[ln(100/S)/ln(100/90)]^(2/3) + 0.05, dimensionless, `reliability_percent` S in %.
pub fn reliability_factor_weibull(reliability_percent: f64) -> f64 {
    let s = reliability_percent;
    0.95 * ((100.0 / s).ln() / (100.0f64 / 90.0).ln()).powf(2.0 / 3.0) + 0.05
}

/// Life adjustment factor for reliability a_1 (ISO 281:2007), dimensionless: the table value at
/// the tabulated reliabilities, the Weibull expression in between. `reliability_percent` S must
/// be in [90, 99.95] % (the standard's range).
pub fn reliability_factor(reliability_percent: f64) -> Result<f64> {
    let s = reliability_percent;
    if !(s.is_finite() && (90.0..=99.95).contains(&s)) {
        return Err(Error::invalid(
            "reliability_percent",
            s,
            "reliability must be in [90, 99.95] % (ISO 281 a_1 range)",
        ));
    }
    Ok(A1_TABLE
        .iter()
        .find(|(t, _)| (t - s).abs() < 1e-9)
        .map(|&(_, a)| a)
        .unwrap_or_else(|| reliability_factor_weibull(s)))
}

/// Rated viscosity ν_1 (ISO 281:2007), mm²/s:
/// ν_1 = 45 000·n^(−0.83)·D_pw^(−0.5) for n < 1 000 r/min,
/// ν_1 = 4 500·n^(−0.5)·D_pw^(−0.5) for n ≥ 1 000 r/min; `speed_rpm` n > 0, `pitch_diameter_mm`
/// D_pw > 0 (docs/bearing.md §1.9).
pub fn reference_viscosity_mm2_s(speed_rpm: f64, pitch_diameter_mm: f64) -> Result<f64> {
    if !(speed_rpm.is_finite() && speed_rpm > 0.0) {
        return Err(Error::invalid(
            "speed_rpm",
            speed_rpm,
            "speed must be finite and > 0 r/min for the rated viscosity ν_1",
        ));
    }
    if !(pitch_diameter_mm.is_finite() && pitch_diameter_mm > 0.0) {
        return Err(Error::invalid(
            "pitch_diameter_mm",
            pitch_diameter_mm,
            "pitch diameter must be finite and > 0 mm",
        ));
    }
    let n = speed_rpm;
    Ok(if n < 1000.0 {
        45_000.0 * n.powf(-0.83) / pitch_diameter_mm.sqrt()
    } else {
        4_500.0 / n.sqrt() / pitch_diameter_mm.sqrt()
    })
}

/// Viscosity ratio κ = ν/ν_1, dimensionless, for the operating viscosity `viscosity_mm2_s` ν
/// (mm²/s, > 0), speed `speed_rpm` (r/min, > 0) and pitch diameter `pitch_diameter_mm` (mm).
pub fn viscosity_ratio(
    viscosity_mm2_s: f64,
    speed_rpm: f64,
    pitch_diameter_mm: f64,
) -> Result<f64> {
    check_viscosity(viscosity_mm2_s)?;
    Ok(viscosity_mm2_s / reference_viscosity_mm2_s(speed_rpm, pitch_diameter_mm)?)
}

/// Contamination level of the ISO 281 guide table (docs/bearing.md §1.10, MESYS manual).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cleanliness {
    /// Particles of the size of the film thickness, laboratory conditions.
    Extreme,
    /// Oil through an extremely fine filter; sealed bearings greased for life.
    High,
    /// Oil through a fine filter; shielded bearings greased for life.
    Normal,
    /// Slight contamination.
    Slight,
    /// Typical contamination: no seals, coarse filter, wear particles from the surroundings.
    Typical,
    /// Severe contamination: heavily contaminated surroundings, inadequate sealing.
    Severe,
    /// Very severe contamination.
    VerySevere,
}

impl Cleanliness {
    /// All levels, cleanest first.
    pub const ALL: [Cleanliness; 7] = [
        Cleanliness::Extreme,
        Cleanliness::High,
        Cleanliness::Normal,
        Cleanliness::Slight,
        Cleanliness::Typical,
        Cleanliness::Severe,
        Cleanliness::VerySevere,
    ];

    /// ISO 281 guide range (min, max) of e_C for this level and pitch diameter (mm),
    /// dimensionless.
    pub fn guide_range(&self, pitch_diameter_mm: f64) -> (f64, f64) {
        let small = pitch_diameter_mm < 100.0;
        match (self, small) {
            (Cleanliness::Extreme, _) => (1.0, 1.0),
            (Cleanliness::High, true) => (0.6, 0.8),
            (Cleanliness::High, false) => (0.8, 0.9),
            (Cleanliness::Normal, true) => (0.5, 0.6),
            (Cleanliness::Normal, false) => (0.6, 0.8),
            (Cleanliness::Slight, true) => (0.3, 0.5),
            (Cleanliness::Slight, false) => (0.4, 0.6),
            (Cleanliness::Typical, true) => (0.1, 0.3),
            (Cleanliness::Typical, false) => (0.2, 0.4),
            (Cleanliness::Severe, _) => (0.0, 0.1),
            (Cleanliness::VerySevere, _) => (0.0, 0.0),
        }
    }

    /// Guide value of e_C: the middle of [`Cleanliness::guide_range`], dimensionless (our
    /// choice of a single value from the standard's range).
    pub fn guide_value(&self, pitch_diameter_mm: f64) -> f64 {
        let (a, b) = self.guide_range(pitch_diameter_mm);
        0.5 * (a + b)
    }

    /// The grease condition of ISO 281 Annex A that matches this level (Extreme has none: the
    /// grease formula's best row is High).
    pub fn grease_condition(&self) -> GreaseCondition {
        match self {
            Cleanliness::Extreme | Cleanliness::High => GreaseCondition::High,
            Cleanliness::Normal => GreaseCondition::Normal,
            Cleanliness::Slight | Cleanliness::Typical => GreaseCondition::SlightToTypical,
            Cleanliness::Severe => GreaseCondition::Severe,
            Cleanliness::VerySevere => GreaseCondition::VerySevere,
        }
    }
}

/// Contamination condition of the ISO 281 Annex A grease-lubrication formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GreaseCondition {
    /// High cleanliness.
    High,
    /// Normal cleanliness.
    Normal,
    /// Slight to typical contamination.
    SlightToTypical,
    /// Severe contamination.
    Severe,
    /// Very severe contamination.
    VerySevere,
}

impl GreaseCondition {
    /// Coefficients (c_1, c_2) of the e_C formula (ISO 281 Annex A, docs/bearing.md §1.10).
    pub fn coefficients(&self) -> (f64, f64) {
        match self {
            GreaseCondition::High => (0.0864, 0.6796),
            GreaseCondition::Normal => (0.0432, 1.141),
            GreaseCondition::SlightToTypical => (0.0177, 1.887),
            GreaseCondition::Severe => (0.0115, 2.662),
            GreaseCondition::VerySevere => (0.00617, 4.06),
        }
    }
}

/// Contamination factor for grease lubrication (ISO 281 Annex A), dimensionless:
/// e_C = min(c_1·κ^0.68·D_pw^0.55, 1)·(1 − c_2/D_pw^(1/3)), floored at 0; `kappa` κ,
/// `pitch_diameter_mm` D_pw in mm.
pub fn contamination_factor_grease(
    condition: GreaseCondition,
    kappa: f64,
    pitch_diameter_mm: f64,
) -> f64 {
    let (c1, c2) = condition.coefficients();
    let d = pitch_diameter_mm;
    ((c1 * kappa.powf(0.68) * d.powf(0.55)).min(1.0) * (1.0 - c2 / d.cbrt())).max(0.0)
}

/// How the contamination factor e_C is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Contamination {
    /// A given value in [0, 1].
    Value(f64),
    /// The middle of the ISO 281 guide range for a cleanliness level.
    Guide(Cleanliness),
    /// The ISO 281 Annex A grease formula (depends on κ and D_pw).
    Grease(GreaseCondition),
}

impl Contamination {
    /// e_C for a viscosity ratio κ and pitch diameter (mm), dimensionless.
    pub fn factor(&self, kappa: f64, pitch_diameter_mm: f64) -> Result<f64> {
        match *self {
            Contamination::Value(v) => {
                if v.is_finite() && (0.0..=1.0).contains(&v) {
                    Ok(v)
                } else {
                    Err(Error::invalid(
                        "contamination_factor",
                        v,
                        "e_C must be in [0, 1], dimensionless",
                    ))
                }
            }
            Contamination::Guide(c) => Ok(c.guide_value(pitch_diameter_mm)),
            Contamination::Grease(g) => {
                Ok(contamination_factor_grease(g, kappa, pitch_diameter_mm))
            }
        }
    }
}

/// a_ISO of radial roller bearings as a function of x = e_C·C_u/P for a fixed viscosity ratio:
/// a_ISO = 0.1·[1 − t(κ)·x^0.4]^(−9.185), capped (ISO 281:2007 eqs. 34–36, docs/bearing.md §1.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AisoCurve {
    /// t(κ) = 1.5859 − b/κ^q of the κ branch, dimensionless.
    term: f64,
    /// Cap of a_ISO, dimensionless (50, or 3 under the EP rule).
    cap: f64,
    /// ln of the cap.
    ln_cap: f64,
}

impl AisoCurve {
    /// The curve for a viscosity ratio κ (≥ 0.1; values above 4 are taken as 4).
    pub fn new(kappa: f64) -> Result<Self> {
        if !(kappa.is_finite() && kappa >= 0.1) {
            return Err(Error::invalid(
                "kappa",
                kappa,
                "viscosity ratio κ = ν/ν_1 must be ≥ 0.1 for the ISO 281 a_ISO method \
                 (dimensionless); raise the viscosity or use a_ISO = 0.1 explicitly",
            ));
        }
        let k = kappa.min(4.0);
        let (b, q) = if k < 0.4 {
            (1.3993, 0.054381)
        } else if k < 1.0 {
            (1.2348, 0.19087)
        } else {
            (1.2348, 0.071739)
        };
        Ok(AisoCurve {
            term: 1.5859 - b / k.powf(q),
            cap: A_ISO_MAX,
            ln_cap: A_ISO_MAX.ln(),
        })
    }

    /// The curve with the EP-additive rule: with effective EP additives and e_C ≥ 0.2, κ < 1 may
    /// be replaced by κ = 1, then a_ISO ≤ 3 (ISO 281:2007, docs/bearing.md §1.8 **[M]**).
    pub fn with_ep_rule(kappa: f64, contamination_factor: f64) -> Result<Self> {
        let plain = Self::new(kappa)?;
        if kappa < 1.0 && contamination_factor >= 0.2 {
            Ok(AisoCurve {
                cap: A_ISO_MAX_EP,
                ln_cap: A_ISO_MAX_EP.ln(),
                ..Self::new(1.0)?
            })
        } else {
            Ok(plain)
        }
    }

    /// a_ISO at x = e_C·C_u/P ≥ 0 (dimensionless). Allocation-free, no checks (hot path).
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        let bracket = 1.0 - self.term * x.powf(0.4);
        if bracket <= 0.0 {
            self.cap
        } else {
            (0.1 * bracket.powf(-9.185)).min(self.cap)
        }
    }

    /// ln a_ISO at ln x (x = e_C·C_u/P), by the inlined exp and ln of [`crate::fast_math`]
    /// (for the per-step damage; equal to `at(x).ln()` to rounding). x = 0 is ln x = −∞.
    #[inline]
    fn ln_at_ln_x(&self, ln_x: f64) -> f64 {
        const LN_0_1: f64 = -std::f64::consts::LN_10;
        let bracket = 1.0 - self.term * exp_fast(0.4 * ln_x);
        if bracket <= 0.0 {
            self.ln_cap
        } else {
            (LN_0_1 - 9.185 * ln_fast(bracket)).min(self.ln_cap)
        }
    }
}

/// a_ISO of a radial roller bearing for viscosity ratio `kappa` κ and load ratio
/// `x` = e_C·C_u/P (both dimensionless); κ < 0.1 is an error, κ > 4 is taken as 4, the result
/// is capped at 50.
pub fn a_iso_roller(kappa: f64, x: f64) -> Result<f64> {
    if !(x.is_finite() && x >= 0.0) {
        return Err(Error::invalid(
            "x",
            x,
            "load ratio e_C·C_u/P must be finite and ≥ 0, dimensionless",
        ));
    }
    Ok(AisoCurve::new(kappa)?.at(x))
}

/// Lubrication conditions of the a_ISO calculation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lubrication {
    /// Kinematic viscosity ν at operating temperature (base oil for grease), mm²/s.
    pub viscosity_mm2_s: f64,
    /// Contamination factor choice.
    pub contamination: Contamination,
    /// Lubricant with effective EP additives (enables the ISO 281 EP rule for κ < 1).
    pub ep_additives: bool,
}

/// ISO 281 inputs of a bearing that do not change during a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso281Params {
    /// Basic dynamic radial load rating C, N.
    pub dynamic_rating_n: f64,
    /// Fatigue load limit C_u, N.
    pub fatigue_limit_n: f64,
    /// Pitch diameter D_pw, mm.
    pub pitch_diameter_mm: f64,
    /// Reliability S, % (90 … 99.95; 90 gives a_1 = 1).
    pub reliability_percent: f64,
    /// Lubrication; None gives the basic life with a_ISO = 1 (only a_1 applied).
    pub lubrication: Option<Lubrication>,
}

impl Iso281Params {
    /// The life model at a constant speed `speed_rpm` (r/min, > 0 when lubrication is given):
    /// resolves a_1, ν_1, κ and e_C once.
    pub fn at_speed(&self, speed_rpm: f64) -> Result<Iso281Life> {
        let kappa = match &self.lubrication {
            Some(l) => {
                check_viscosity(l.viscosity_mm2_s)?;
                Some(
                    l.viscosity_mm2_s
                        / reference_viscosity_mm2_s(speed_rpm, self.pitch_diameter_mm)?,
                )
            }
            None => None,
        };
        self.with_kappa(kappa)
    }

    /// The life model for a given viscosity ratio κ (None: a_ISO = 1).
    pub fn with_kappa(&self, kappa: Option<f64>) -> Result<Iso281Life> {
        let c = self.dynamic_rating_n;
        if !(c.is_finite() && c > 0.0) {
            return Err(Error::invalid(
                "dynamic_rating_n",
                c,
                "dynamic load rating C must be finite and > 0 N",
            ));
        }
        let cu = self.fatigue_limit_n;
        if !(cu.is_finite() && cu >= 0.0) {
            return Err(Error::invalid(
                "fatigue_limit_n",
                cu,
                "fatigue load limit C_u must be finite and ≥ 0 N",
            ));
        }
        let a1 = reliability_factor(self.reliability_percent)?;
        let (curve, ec) = match (&self.lubrication, kappa) {
            (Some(l), Some(k)) => {
                let ec = l.contamination.factor(k, self.pitch_diameter_mm)?;
                let curve = if l.ep_additives {
                    AisoCurve::with_ep_rule(k, ec)?
                } else {
                    AisoCurve::new(k)?
                };
                (Some(curve), ec)
            }
            _ => (None, 1.0),
        };
        Ok(Iso281Life {
            dynamic_rating_n: c,
            a1,
            ec_cu_n: ec * cu,
            ln_ec_cu_per_c: (ec * cu / c).ln(),
            contamination_factor: ec,
            kappa,
            curve,
        })
    }
}

fn check_viscosity(nu: f64) -> Result<()> {
    if nu.is_finite() && nu > 0.0 && nu <= 100_000.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "viscosity_mm2_s",
            nu,
            "kinematic viscosity at operating temperature must be in (0, 100 000] mm²/s",
        ))
    }
}

/// ISO 281 modified rating life L_nm = a_1·a_ISO(P)·(C/P)^(10/3) of a bearing at fixed
/// lubrication conditions; the per-step functions are allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso281Life {
    dynamic_rating_n: f64,
    a1: f64,
    ec_cu_n: f64,
    /// ln(e_C·C_u/C) (−∞ for C_u = 0), for the per-step damage.
    ln_ec_cu_per_c: f64,
    contamination_factor: f64,
    kappa: Option<f64>,
    curve: Option<AisoCurve>,
}

impl Iso281Life {
    /// Reliability factor a_1, dimensionless.
    pub fn a1(&self) -> f64 {
        self.a1
    }

    /// Viscosity ratio κ (None without lubrication data), dimensionless.
    pub fn kappa(&self) -> Option<f64> {
        self.kappa
    }

    /// Contamination factor e_C used (1 without lubrication data), dimensionless.
    pub fn contamination_factor(&self) -> f64 {
        self.contamination_factor
    }

    /// Dynamic load rating C, N.
    pub fn dynamic_rating_n(&self) -> f64 {
        self.dynamic_rating_n
    }

    /// a_ISO at equivalent load `p_n` P (N); 1 without lubrication data.
    #[inline]
    pub fn a_iso(&self, p_n: f64) -> f64 {
        match &self.curve {
            Some(c) => {
                if p_n <= 0.0 {
                    c.cap
                } else {
                    c.at(self.ec_cu_n / p_n)
                }
            }
            None => 1.0,
        }
    }

    /// Basic rating life L_10 at load `p_n` (N), Mrev.
    pub fn basic_life_mrev(&self, p_n: f64) -> f64 {
        basic_rating_life_mrev(self.dynamic_rating_n, p_n)
    }

    /// Modified rating life L_nm = a_1·a_ISO·L_10 at load `p_n` (N), Mrev.
    pub fn modified_life_mrev(&self, p_n: f64) -> f64 {
        self.a1 * self.a_iso(p_n) * self.basic_life_mrev(p_n)
    }

    /// Fatigue damage per revolution 1/L_nm at load `p_n` (N), 1/rev (0 for P ≤ 0).
    /// Allocation-free; evaluates a_ISO at this load (it depends on P).
    #[inline]
    pub fn damage_per_rev(&self, p_n: f64) -> f64 {
        if p_n <= 0.0 {
            return 0.0;
        }
        // (P/C)^(10/3)/a_ISO = exp[(10/3)·ln r − ln a_ISO] with r = P/C and x = e_C·C_u/P, so
        // ln x = ln(e_C·C_u/C) − ln r: one inlined ln and two or three exp/ln instead of the
        // cbrt and two powf calls that were a sixth of the locomotive's time loop.
        let ln_r = ln_fast(p_n / self.dynamic_rating_n);
        let ln_a_iso = match &self.curve {
            Some(c) => c.ln_at_ln_x(self.ln_ec_cu_per_c - ln_r),
            None => 0.0,
        };
        exp_fast(ROLLER_LIFE_EXPONENT * ln_r - ln_a_iso) / (1e6 * self.a1)
    }

    /// [`Self::damage_per_rev`] of four bearings at once (lane l: `models[l]` at `p_n[l]`),
    /// lane l with the bits of `models[l].damage_per_rev(p_n[l])`, and beside it the basic
    /// damage 1/L_10 = (P/C)^(10/3)·10⁻⁶ per revolution (no a_1, no a_ISO; 0 for P ≤ 0) from
    /// the same ln(P/C), 1/rev. The exp and ln run in SIMD lanes.
    #[inline(always)]
    pub(crate) fn damage_per_rev_lanes(
        models: [&Self; LANES],
        p_n: [f64; LANES],
    ) -> ([f64; LANES], [f64; LANES]) {
        const LN_0_1: f64 = -std::f64::consts::LN_10;
        let (p, zero, one) = (F(p_n), splat(0.0), splat(1.0));
        let unloaded = p.simd_le(zero);
        // ln of an unloaded lane is unspecified; a ratio of 1 stands in and the lane gives 0.
        let ratio = select(unloaded, one, p / F(models.map(|m| m.dynamic_rating_n)));
        let ln_r = lanes::ln_fast(ratio);
        let curve = Mask(models.map(|m| if m.curve.is_some() { u64::MAX } else { 0 }));
        let term = F(models.map(|m| m.curve.as_ref().map_or(0.0, |c| c.term)));
        let ln_cap = F(models.map(|m| m.curve.as_ref().map_or(0.0, |c| c.ln_cap)));
        let ln_x = F(models.map(|m| m.ln_ec_cu_per_c)) - ln_r;
        let bracket = one - term * lanes::exp_fast(splat(0.4) * ln_x);
        let capped = bracket.simd_le(zero);
        let on_curve = (splat(LN_0_1)
            - splat(9.185) * lanes::ln_fast(select(capped, one, bracket)))
        .min(ln_cap);
        let ln_a_iso = select(curve, select(capped, ln_cap, on_curve), zero);
        let life_exponent = splat(ROLLER_LIFE_EXPONENT);
        let modified =
            lanes::exp_fast(life_exponent * ln_r - ln_a_iso) / F(models.map(|m| 1e6 * m.a1));
        let basic = lanes::exp_fast(life_exponent * ln_r) / splat(1e6);
        (
            select(unloaded, zero, modified).to_array(),
            select(unloaded, zero, basic).to_array(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 281 eqs. 34–36 reference values of docs/bearing.md §1.8 (κ rows, x columns).
    #[test]
    fn a_iso_reference_table() {
        let xs = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0];
        let table = [
            (0.4, [0.138, 0.154, 0.177, 0.231, 0.307, 0.454]),
            (1.0, [0.280, 0.399, 0.651, 1.714, 5.311, 30.36]),
            (2.0, [0.337, 0.516, 0.934, 3.081, 12.93, 50.0]),
            (4.0, [0.405, 0.664, 1.335, 5.587, 32.92, 50.0]),
        ];
        for (kappa, row) in table {
            for (x, expected) in xs.iter().zip(row) {
                let a = a_iso_roller(kappa, *x).unwrap();
                // The table is printed to 3–4 significant digits.
                assert!(
                    (a / expected - 1.0).abs() < 0.004,
                    "κ {kappa} x {x}: {a} vs {expected}"
                );
            }
        }
    }

    /// docs/bearing.md §1.8: the three branches are continuous at κ = 0.4 and κ = 1.
    #[test]
    fn a_iso_continuous_at_branch_points() {
        for kb in [0.4, 1.0] {
            for x in [0.05, 0.3, 1.0, 1.5] {
                let below = a_iso_roller(kb * (1.0 - 1e-9), x).unwrap();
                let at = a_iso_roller(kb, x).unwrap();
                assert!(
                    (below / at - 1.0).abs() < 5e-4,
                    "κ {kb} x {x}: {below} vs {at}"
                );
            }
        }
    }

    /// docs/bearing.md §1.8: at κ = 0.1 the subtracted term is 1.5859, so a_ISO = 0.1 for all loads;
    /// κ < 0.1 is outside the method; κ > 4 counts as 4; a_ISO ≤ 50.
    #[test]
    fn a_iso_limits() {
        for x in [0.0, 0.01, 0.1, 1.0, 5.0] {
            let a = a_iso_roller(0.1, x).unwrap();
            assert!((a / 0.1 - 1.0).abs() < 2e-3, "x {x}: {a}");
        }
        assert!(a_iso_roller(0.099, 1.0).is_err());
        assert!(a_iso_roller(f64::NAN, 1.0).is_err());
        assert!(a_iso_roller(1.0, -1.0).is_err());
        assert_eq!(
            a_iso_roller(9.0, 0.7).unwrap(),
            a_iso_roller(4.0, 0.7).unwrap()
        );
        assert_eq!(a_iso_roller(4.0, 1e6).unwrap(), 50.0);
        // Monotone in x above κ = 0.1 (at 0.1 the rounded coefficients leave t = −6·10⁻⁵).
        for k in [0.11, 0.3, 0.7, 1.5, 4.0] {
            let mut last = 0.0;
            for i in 0..200 {
                let a = a_iso_roller(k, i as f64 * 0.05).unwrap();
                assert!(a <= 50.0 && a >= last, "monotone in x and capped");
                last = a;
            }
        }
        // EP rule: κ < 1 with e_C ≥ 0.2 uses κ = 1 and caps at 3.
        let ep = AisoCurve::with_ep_rule(0.5, 0.5).unwrap();
        assert_eq!(ep.at(0.5), a_iso_roller(1.0, 0.5).unwrap());
        assert_eq!(ep.at(10.0), 3.0);
        assert_eq!(
            AisoCurve::with_ep_rule(0.5, 0.1).unwrap(),
            AisoCurve::new(0.5).unwrap()
        );
    }

    /// ISO 281:2007 a_1 table (docs/bearing.md §1.7). The Weibull form gives docs/bearing.md's "formula
    /// value" column to its 3 digits, and the table to the table's own rounding (half a unit of
    /// its last printed digit; docs/bearing.md's "±0.003" does not hold for its own 96/97 % rows,
    /// 0.555/0.465 against 0.55/0.47).
    #[test]
    fn a1_table_and_weibull_form() {
        let formula_column = [
            1.000, 0.638, 0.555, 0.465, 0.366, 0.248, 0.221, 0.191, 0.157, 0.118, 0.093, 0.087,
            0.080, 0.077,
        ];
        for ((s, a), f) in A1_TABLE.into_iter().zip(formula_column) {
            assert_eq!(reliability_factor(s).unwrap(), a);
            let w = reliability_factor_weibull(s);
            assert!((w - f).abs() <= 0.0005 + 1e-9, "S {s}: {w} vs {f}");
            let half_unit = if a >= 0.1 { 0.005 } else { 0.0005 };
            assert!((w - a).abs() <= half_unit + 1e-9, "S {s}: {w} vs table {a}");
        }
        let between = reliability_factor(99.5).unwrap();
        assert!(between < 0.19 && between > 0.16);
        assert!(reliability_factor(89.0).is_err());
        assert!(reliability_factor(99.99).is_err());
    }

    /// docs/bearing.md §1.9 examples: ν_1(2000 r/min, 111.3 mm) = 9.54, ν_1(500, 111.3) = 24.5,
    /// ν_1(4000, 98.5) = 7.17 mm²/s.
    #[test]
    fn rated_viscosity_examples() {
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;
        assert!(close(
            reference_viscosity_mm2_s(2000.0, 111.3).unwrap(),
            9.54,
            0.005
        ));
        assert!(close(
            reference_viscosity_mm2_s(500.0, 111.3).unwrap(),
            24.5,
            0.05
        ));
        assert!(close(
            reference_viscosity_mm2_s(4000.0, 98.5).unwrap(),
            7.17,
            0.005
        ));
        assert!(reference_viscosity_mm2_s(0.0, 98.5).is_err());
    }

    #[test]
    fn contamination_factors() {
        assert_eq!(Cleanliness::High.guide_range(98.5), (0.6, 0.8));
        assert_eq!(Cleanliness::High.guide_range(120.0), (0.8, 0.9));
        assert!((Cleanliness::Normal.guide_value(98.5) - 0.55).abs() < 1e-12);
        // Grease formula: rises with κ, saturates in its first factor, cleaner is higher.
        let d = 98.5;
        let e1 = contamination_factor_grease(GreaseCondition::Normal, 1.0, d);
        let e2 = contamination_factor_grease(GreaseCondition::Normal, 2.0, d);
        let e_hi = contamination_factor_grease(GreaseCondition::High, 1.0, d);
        assert!(e2 > e1 && e_hi > e1 && e_hi <= 1.0);
        // Hand value: min(0.0432·98.5^0.55, 1)·(1 − 1.141/98.5^(1/3)).
        let hand = (0.0432 * 98.5f64.powf(0.55)) * (1.0 - 1.141 / 98.5f64.cbrt());
        assert!((e1 - hand).abs() < 1e-12);
        assert_eq!(
            contamination_factor_grease(GreaseCondition::VerySevere, 1.0, 20.0),
            0.0
        );
        assert!(Contamination::Value(1.2).factor(1.0, d).is_err());
    }

    /// docs/bearing.md §5.3: C/P = 11.9 → L_10 = 11.9^(10/3) = 3 847 Mrev; L_10h = 10⁶/(60 n)·L_10.
    #[test]
    fn basic_life_and_hours() {
        let l = basic_rating_life_mrev(119e3, 10e3);
        assert!((l / 3847.0 - 1.0).abs() < 1e-3, "{l}");
        assert!((life_hours(l, 1000.0) - l * 1e6 / 60_000.0).abs() < 1e-9);
        assert_eq!(basic_rating_life_mrev(119e3, 0.0), f64::INFINITY);
    }

    /// The per-step damage (inlined exp/ln) is 1/L_nm of the libm path (`powf`, ISO 281
    /// eqs. 34–36) to rounding, over loads from 10 N to 4·C, on every κ branch, in the capped
    /// region, with the EP rule, with C_u = 0 and without lubrication data.
    /// ISO 281 inputs on every branch of a_ISO (κ from 2.5/ν to 400/ν, with and without the EP
    /// rule), with C_u = 0 and without lubrication data, at reliability `reliability_percent`.
    fn branch_cases(reliability_percent: f64) -> Vec<Iso281Params> {
        let lubricated = |nu: f64, ep: bool, cu: f64| Iso281Params {
            dynamic_rating_n: 119e3,
            fatigue_limit_n: cu,
            pitch_diameter_mm: 98.5,
            reliability_percent,
            lubrication: Some(Lubrication {
                viscosity_mm2_s: nu,
                contamination: Contamination::Value(0.5),
                ep_additives: ep,
            }),
        };
        let mut models = vec![Iso281Params {
            lubrication: None,
            ..lubricated(20.0, false, 16.7e3)
        }];
        for nu in [2.5, 6.0, 12.0, 40.0, 400.0] {
            models.push(lubricated(nu, false, 16.7e3));
            models.push(lubricated(nu, true, 16.7e3));
        }
        models.push(lubricated(20.0, false, 0.0));
        models
    }

    /// The four-lane damage gives each model's scalar bits (every κ branch, the capped region,
    /// the EP rule, C_u = 0, no lubrication data; loads from −1 N and 0 to 4·C), and its basic
    /// damage is 1/L_10 of ISO 281 eq. 1 ((C/P)^(10/3) Mrev) to rounding.
    #[test]
    fn damage_lanes_give_the_scalar_bits() {
        let models = branch_cases(90.0);
        let models: Vec<Iso281Life> = models.iter().map(|p| p.at_speed(2000.0).unwrap()).collect();
        let (mut worst_basic, mut p, mut k) = (0.0_f64, 1.0_f64, 0);
        let mut loads = vec![-1.0, 0.0];
        while p < 4.0 * 119e3 {
            loads.push(p);
            p *= 1.07;
        }
        for n in 0..loads.len() {
            let at: [usize; LANES] = std::array::from_fn(|l| (k + l) % models.len());
            k += 3;
            let p_n: [f64; LANES] = std::array::from_fn(|l| loads[(n + 5 * l) % loads.len()]);
            let (modified, basic) = Iso281Life::damage_per_rev_lanes(at.map(|i| &models[i]), p_n);
            for l in 0..LANES {
                let m = &models[at[l]];
                assert_eq!(
                    modified[l].to_bits(),
                    m.damage_per_rev(p_n[l]).to_bits(),
                    "P {}",
                    p_n[l]
                );
                if p_n[l] > 0.0 {
                    let expected = 1e-6 / m.basic_life_mrev(p_n[l]);
                    worst_basic = worst_basic.max((basic[l] / expected - 1.0).abs());
                } else {
                    assert_eq!(basic[l], 0.0);
                }
            }
        }
        assert!(
            worst_basic < 1e-13,
            "basic damage: worst relative difference {worst_basic:e}"
        );
    }

    #[test]
    fn damage_per_rev_is_one_over_the_modified_life() {
        let models = branch_cases(99.0);
        let mut worst: f64 = 0.0;
        for params in models {
            let m = params.at_speed(2000.0).unwrap();
            let mut p = 10.0;
            while p < 4.0 * 119e3 {
                let d = m.damage_per_rev(p) * m.modified_life_mrev(p) * 1e6;
                worst = worst.max((d - 1.0).abs());
                p *= 1.013;
            }
        }
        assert!(worst < 1e-13, "worst relative difference {worst:e}");
    }

    #[test]
    fn modified_life_consistency() {
        let params = Iso281Params {
            dynamic_rating_n: 119e3,
            fatigue_limit_n: 16.7e3,
            pitch_diameter_mm: 98.5,
            reliability_percent: 99.0,
            lubrication: Some(Lubrication {
                viscosity_mm2_s: 20.0,
                contamination: Contamination::Value(0.5),
                ep_additives: false,
            }),
        };
        let m = params.at_speed(2000.0).unwrap();
        let kappa = 20.0 / reference_viscosity_mm2_s(2000.0, 98.5).unwrap();
        assert!((m.kappa().unwrap() - kappa).abs() < 1e-12);
        let p = 10e3;
        let a = a_iso_roller(kappa, 0.5 * 16.7e3 / p).unwrap();
        let l = 0.25 * a * basic_rating_life_mrev(119e3, p);
        assert!((m.modified_life_mrev(p) / l - 1.0).abs() < 1e-12);
        assert!((m.damage_per_rev(p) * l * 1e6 - 1.0).abs() < 1e-12);
        assert_eq!(m.damage_per_rev(0.0), 0.0);
        // Low speed: κ < 0.1 → error naming κ.
        let slow = Iso281Params {
            lubrication: Some(Lubrication {
                viscosity_mm2_s: 2.0,
                ..params.lubrication.unwrap()
            }),
            ..params
        };
        assert!(slow.at_speed(10.0).is_err());
        // No lubrication data: a_ISO = 1.
        let basic = Iso281Params {
            lubrication: None,
            reliability_percent: 90.0,
            ..params
        };
        let b = basic.at_speed(2000.0).unwrap();
        assert_eq!(b.modified_life_mrev(p), basic_rating_life_mrev(119e3, p));
    }
}

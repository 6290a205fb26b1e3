//! Lundberg–Palmgren rating life of a radial roller (line-contact) bearing from the individual
//! roller loads: raceway capacities Q_ci, Q_co, equivalent roller loads of the rotating and the
//! stationary ring, ring lives and the bearing L_10 (docs/bearing.md §5; Harris & Kotzalas, Rolling
//! Bearing Analysis, fatigue chapter; docs/model.md §6).
//!
//! The per-step function [`LundbergPalmgren::damage_per_rev`] takes the slice of roller loads
//! Q_j (N, all Z rollers, zero outside the load zone) that the dynamics model produces each
//! step; it allocates nothing and uses roots instead of `powf`.

use crate::bearing::BearingGeometry;
use crate::fast_math::{exp_fast, ln_fast};
use crate::lanes::{self, F, LANES, select, splat};
use crate::{Error, Result};

/// Default capacity factor λ = b_m·λν = 1.1 × 0.83 = 0.913, dimensionless: with it the 552
/// formula is consistent with the ISO 281 rating (L_10 ≈ 1 Mrev at F_r = C; docs/bearing.md §5.3,
/// which finds λ_eff = 0.9165 for NU 214 EG15). λ = 1 is the raw Lundberg–Palmgren capacity;
/// λν = 0.83 alone gives lives (0.913/0.83)^4 ≈ 1.46 times shorter.
pub const LAMBDA_DEFAULT: f64 = 0.913;

/// Equivalent-load exponent of a ring rotating relative to the load (line contact).
pub const ROTATING_RING_EXPONENT: f64 = 4.0;
/// Equivalent-load exponent of a ring stationary relative to the load (line contact).
pub const STATIONARY_RING_EXPONENT: f64 = 4.5;
/// Weibull slope e of line contact: L^(−e) adds over rings and rows.
pub const WEIBULL_SLOPE: f64 = 9.0 / 8.0;

/// Which ring rotates relative to the (space-fixed) load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotatingRing {
    /// Inner ring rotates (traction motor rotor): inner raceway exponent 4, outer 4.5.
    #[default]
    Inner,
    /// Outer ring rotates: outer raceway exponent 4, inner 4.5.
    Outer,
}

/// Raceway basic dynamic capacities (Q_ci, Q_co) of one row, N (docs/bearing.md §5.1):
/// Q_c = 552·λ·(1 ∓ γ)^(29/27)/(1 ± γ)^(1/4)·(γ/cos α)^(2/9)·D_w^(29/27)·l^(7/9)·Z^(−1/4)
/// (upper signs inner raceway, lower outer; D_w and l = L_we in mm).
pub fn raceway_capacities_n(g: &BearingGeometry, lambda: f64) -> Result<(f64, f64)> {
    g.validate()?;
    check_lambda(lambda)?;
    let gamma = g.gamma();
    let common = 552.0
        * lambda
        * (gamma / g.contact_angle_rad.cos()).powf(2.0 / 9.0)
        * g.roller_diameter_mm().powf(29.0 / 27.0)
        * g.effective_length_mm().powf(7.0 / 9.0)
        * (g.roller_count as f64).powf(-0.25);
    let inner = common * (1.0 - gamma).powf(29.0 / 27.0) / (1.0 + gamma).powf(0.25);
    let outer = common * (1.0 + gamma).powf(29.0 / 27.0) / (1.0 - gamma).powf(0.25);
    Ok((inner, outer))
}

fn check_lambda(lambda: f64) -> Result<()> {
    if lambda.is_finite() && lambda > 0.0 && lambda <= 1.5 {
        Ok(())
    } else {
        Err(Error::invalid(
            "lambda",
            lambda,
            "capacity factor λ must be in (0, 1.5], dimensionless (default 0.913 = b_m·λν)",
        ))
    }
}

/// Equivalent roller load [(1/Z)·Σ Q_j^p]^(1/p) over all Z rollers of `loads_n` (N), N.
pub fn equivalent_roller_load(loads_n: &[f64], exponent: f64) -> f64 {
    if loads_n.is_empty() {
        return 0.0;
    }
    let s: f64 = loads_n.iter().map(|&q| q.max(0.0).powf(exponent)).sum();
    (s / loads_n.len() as f64).powf(1.0 / exponent)
}

/// Lundberg–Palmgren life model of one bearing, precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LundbergPalmgren {
    inner_capacity_n: f64,
    outer_capacity_n: f64,
    roller_count: usize,
    rows: usize,
    rotating: RotatingRing,
    /// 1/Q_c of the ring with exponent 4 and of the ring with exponent 4.5, 1/N.
    inv_cap_rot: f64,
    inv_cap_stat: f64,
    /// 10⁻⁶·i^(−28/9): Mrev → rev and the row split of the loads.
    scale: f64,
}

impl LundbergPalmgren {
    /// The model of a geometry with capacity factor λ (dimensionless, default
    /// [`LAMBDA_DEFAULT`]) and the rotating ring.
    pub fn new(g: &BearingGeometry, lambda: f64, rotating: RotatingRing) -> Result<Self> {
        let (qci, qco) = raceway_capacities_n(g, lambda)?;
        Self::from_capacities(qci, qco, g.roller_count, g.rows, rotating)
    }

    /// The model from raceway capacities (N, per row), Z rollers per row and i rows.
    pub fn from_capacities(
        inner_capacity_n: f64,
        outer_capacity_n: f64,
        roller_count: usize,
        rows: usize,
        rotating: RotatingRing,
    ) -> Result<Self> {
        for (k, v) in [
            ("inner_capacity_n", inner_capacity_n),
            ("outer_capacity_n", outer_capacity_n),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    k,
                    v,
                    "raceway capacity must be finite and > 0 N",
                ));
            }
        }
        if roller_count == 0 || rows == 0 {
            return Err(Error::invalid(
                "roller_count",
                roller_count,
                "need Z ≥ 1 rollers and i ≥ 1 rows",
            ));
        }
        let (rot, stat) = match rotating {
            RotatingRing::Inner => (inner_capacity_n, outer_capacity_n),
            RotatingRing::Outer => (outer_capacity_n, inner_capacity_n),
        };
        Ok(LundbergPalmgren {
            inner_capacity_n,
            outer_capacity_n,
            roller_count,
            rows,
            rotating,
            inv_cap_rot: 1.0 / rot,
            inv_cap_stat: 1.0 / stat,
            scale: 1e-6 * (rows as f64).powf(-28.0 / 9.0),
        })
    }

    /// Inner raceway capacity Q_ci, N.
    pub fn inner_capacity_n(&self) -> f64 {
        self.inner_capacity_n
    }

    /// Outer raceway capacity Q_co, N.
    pub fn outer_capacity_n(&self) -> f64 {
        self.outer_capacity_n
    }

    /// Number of rollers per row Z the model expects in a load slice.
    pub fn roller_count(&self) -> usize {
        self.roller_count
    }

    /// Equivalent roller loads (Q_e,inner, Q_e,outer) of one row, N: exponent 4 on the rotating
    /// ring, 4.5 on the stationary one, over all Z rollers.
    pub fn equivalent_loads_n(&self, loads_n: &[f64]) -> (f64, f64) {
        let i = self.rows as f64;
        let rot = equivalent_roller_load(loads_n, ROTATING_RING_EXPONENT) / i;
        let stat = equivalent_roller_load(loads_n, STATIONARY_RING_EXPONENT) / i;
        match self.rotating {
            RotatingRing::Inner => (rot, stat),
            RotatingRing::Outer => (stat, rot),
        }
    }

    /// Ring lives (L_i, L_o), Mrev: L = (Q_c/Q_e)^4 per row, rows combined with slope 9/8.
    pub fn ring_lives_mrev(&self, loads_n: &[f64]) -> (f64, f64) {
        let (qei, qeo) = self.equivalent_loads_n(loads_n);
        let i = self.rows as f64;
        let ring = |qc: f64, qe: f64| (qc / qe).powf(4.0) * i.powf(-1.0 / WEIBULL_SLOPE);
        (
            ring(self.inner_capacity_n, qei),
            ring(self.outer_capacity_n, qeo),
        )
    }

    /// Bearing rating life L_10 = [L_i^(−9/8) + L_o^(−9/8)]^(−8/9), Mrev (infinite when no
    /// roller is loaded). `loads_n` holds Q_j (N) of all Z rollers (the load at azimuth j summed
    /// over the rows).
    pub fn life_mrev(&self, loads_n: &[f64]) -> f64 {
        1e-6 / self.damage_per_rev(loads_n)
    }

    /// Fatigue damage per inner–outer relative revolution 1/L_10 under the roller loads
    /// `loads_n` (N, length Z), 1/rev. Allocation-free; 0 when no roller is loaded.
    ///
    /// With r = Q_j/Q_c: 1/L_10 = 10⁻⁶·i^(−28/9)·[((1/Z)Σ r_rot⁴)^(9/8) + (1/Z)Σ r_stat^4.5]^(8/9).
    #[inline]
    pub fn damage_per_rev(&self, loads_n: &[f64]) -> f64 {
        let (s_rot, s_stat) = self.roller_sums(loads_n);
        if s_rot == 0.0 && s_stat == 0.0 {
            return 0.0;
        }
        let inv_z = 1.0 / self.roller_count as f64;
        // x^(9/8) = x·x^(1/8) by square roots; y^(8/9) by the inlined exp and ln (the software
        // cbrt and powf were the per-step damage's main cost).
        let x = s_rot * inv_z;
        let y = x * x.sqrt().sqrt().sqrt() + s_stat * inv_z;
        self.scale * exp_fast((8.0 / 9.0) * ln_fast(y))
    }

    /// Σ r_rot⁴ and Σ r_stat^4.5 over the loaded rollers, in roller order.
    #[inline]
    fn roller_sums(&self, loads_n: &[f64]) -> (f64, f64) {
        let (mut s_rot, mut s_stat) = (0.0, 0.0);
        for &q in loads_n {
            if q > 0.0 {
                let r = q * self.inv_cap_rot;
                let r2 = r * r;
                s_rot += r2 * r2;
                let t = q * self.inv_cap_stat;
                let t2 = t * t;
                s_stat += t2 * t2 * t.sqrt();
            }
        }
        (s_rot, s_stat)
    }

    /// [`Self::damage_per_rev`] of four bearings at once (lane l: `models[l]` under
    /// `loads_n[l]`), 1/rev: the same operations, so lane l has the bits of
    /// `models[l].damage_per_rev(loads_n[l])`; the roots, exp and ln run in SIMD lanes.
    #[inline(always)]
    pub(crate) fn damage_per_rev_lanes(
        models: [&Self; LANES],
        loads_n: [&[f64]; LANES],
    ) -> [f64; LANES] {
        let sums: [(f64, f64); LANES] = std::array::from_fn(|l| models[l].roller_sums(loads_n[l]));
        let (s_rot, s_stat) = (F(sums.map(|s| s.0)), F(sums.map(|s| s.1)));
        let zero = splat(0.0);
        let unloaded = s_rot.simd_eq(zero) & s_stat.simd_eq(zero);
        let inv_z = F(models.map(|m| 1.0 / m.roller_count as f64));
        let x = s_rot * inv_z;
        let y = x * x.sqrt().sqrt().sqrt() + s_stat * inv_z;
        // ln of an unloaded lane's y = 0 is unspecified; 1 stands in and the lane gives 0.
        let y = select(unloaded, splat(1.0), y);
        let d = F(models.map(|m| m.scale)) * lanes::exp_fast(splat(8.0 / 9.0) * lanes::ln_fast(y));
        select(unloaded, zero, d).to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::load_distribution::{StaticLoadDistribution, StiffnessModel};
    use crate::bearing::presets::preset;
    use crate::bearing::rating::dynamic_radial_rating_n;

    /// The four-lane damage gives each bearing's scalar bits: four presets (different Z,
    /// rows and capacities), both rotating rings, loads unloaded, one roller loaded, a static
    /// load distribution and heavy impacts.
    #[test]
    fn damage_lanes_give_the_scalar_bits() {
        let names = ["NU214EG15", "NU2214EG15", "NU2316-EST", "NU318-EST"];
        let mut models = Vec::new();
        for (k, name) in names.iter().enumerate() {
            let g = preset(name)
                .unwrap()
                .geometry_with_clearance_m(2e-5)
                .unwrap();
            let ring = if k % 2 == 0 {
                RotatingRing::Inner
            } else {
                RotatingRing::Outer
            };
            models.push((
                LundbergPalmgren::new(&g, LAMBDA_DEFAULT, ring).unwrap(),
                g.roller_count,
            ));
        }
        let mut checked = 0;
        for case in 0..40 {
            let loads: Vec<Vec<f64>> = models
                .iter()
                .enumerate()
                .map(|(b, (_, z))| {
                    (0..*z)
                        .map(|j| match (case + b) % 4 {
                            0 => 0.0,
                            1 if j > 0 => 0.0,
                            _ => {
                                let phase = (j as f64 * 0.7 + case as f64 * 1.3 + b as f64).sin();
                                (phase * 3e3 * (1 + case) as f64).max(0.0)
                            }
                        })
                        .collect()
                })
                .collect();
            let lanes = LundbergPalmgren::damage_per_rev_lanes(
                std::array::from_fn(|l| &models[l].0),
                std::array::from_fn(|l| loads[l].as_slice()),
            );
            for l in 0..LANES {
                let scalar = models[l].0.damage_per_rev(&loads[l]);
                assert_eq!(lanes[l].to_bits(), scalar.to_bits(), "case {case} lane {l}");
                checked += usize::from(scalar > 0.0);
            }
        }
        assert!(checked > 60, "loaded lanes checked: {checked}");
    }

    fn nu214(clearance_m: f64) -> BearingGeometry {
        preset("NU214EG15")
            .unwrap()
            .geometry_with_clearance_m(clearance_m)
            .unwrap()
    }

    /// docs/bearing.md §5.4: ring capacities of NU 214 EG15 with λ = 1: Q_ci = 21 106 N,
    /// Q_co = 31 689 N; the ratio is [(1+γ)/(1−γ)]^(143/108) = 1.50.
    #[test]
    fn raceway_capacities_nu214eg15() {
        let (qci, qco) = raceway_capacities_n(&nu214(0.0), 1.0).unwrap();
        assert!((qci / 21_106.0 - 1.0).abs() < 5e-4, "Q_ci {qci}");
        assert!((qco / 31_689.0 - 1.0).abs() < 5e-4, "Q_co {qco}");
        let g = nu214(0.0).gamma();
        assert!((qco / qci - ((1.0 + g) / (1.0 - g)).powf(143.0 / 108.0)).abs() < 1e-12);
        let (qci2, _) = raceway_capacities_n(&nu214(0.0), LAMBDA_DEFAULT).unwrap();
        assert!((qci2 / qci - LAMBDA_DEFAULT).abs() < 1e-12);
        assert!(raceway_capacities_n(&nu214(0.0), 0.0).is_err());
    }

    /// docs/bearing.md §5.4 worked example (NU 214 EG15, ISO/TS stiffness, F_r = 10 kN, roller at
    /// ψ = 0, inner ring rotating, λ = 0.913): clearance 0 / 0.02 / 0.05 mm →
    /// Q_e,rot 1 564 / 1 799 / 1 999 N, Q_e,stat 1 622 / 1 881 / 2 103 N,
    /// L_10 19 745 / 11 221 / 7 338 Mrev.
    #[test]
    fn reference_table_nu214eg15_10kn() {
        let rows = [
            (0.0, 1564.0, 1622.0, 19_745.0),
            (0.02e-3, 1799.0, 1881.0, 11_221.0),
            (0.05e-3, 1999.0, 2103.0, 7_338.0),
        ];
        for (e, qrot, qstat, life) in rows {
            let g = nu214(e);
            let dist = StaticLoadDistribution::from_model(&g, StiffnessModel::Iso16281).unwrap();
            let (_, q) = dist.solve_radial(10e3).unwrap();
            let lp = LundbergPalmgren::new(&g, LAMBDA_DEFAULT, RotatingRing::Inner).unwrap();
            let (qei, qeo) = lp.equivalent_loads_n(&q);
            assert!((qei / qrot - 1.0).abs() < 1e-3, "Q_e,rot {qei}");
            assert!((qeo / qstat - 1.0).abs() < 1e-3, "Q_e,stat {qeo}");
            let l = lp.life_mrev(&q);
            assert!((l / life - 1.0).abs() < 2e-3, "clearance {e}: L_10 {l}");
        }
    }

    /// docs/validation.md "Bearing": L-P with λ = 0.913 gives L_10 = 1 Mrev at F_r = C (zero
    /// clearance), C the ISO 281 rating from the geometry. λ = 0.913 is b_m·λν rounded, so
    /// the match is not exact (measured 0.997 Mrev for both NTN rows; docs/bearing.md §5.3 finds
    /// λ_eff = 0.9165 against the catalogue C): ±2 %.
    #[test]
    fn life_is_one_million_revolutions_at_the_rating() {
        for name in ["NU214EG15", "NU2214EG15"] {
            let g = preset(name)
                .unwrap()
                .geometry_with_clearance_m(0.0)
                .unwrap();
            let c = dynamic_radial_rating_n(&g).unwrap();
            let dist = StaticLoadDistribution::from_model(&g, StiffnessModel::Iso16281).unwrap();
            let (_, q) = dist.solve_radial(c).unwrap();
            let lp = LundbergPalmgren::new(&g, LAMBDA_DEFAULT, RotatingRing::Inner).unwrap();
            let l = lp.life_mrev(&q);
            assert!((l - 1.0).abs() < 0.02, "{name}: L_10 at P = C is {l} Mrev");
        }
    }

    /// The allocation-free damage equals the textbook formula written out with ring lives;
    /// zero load gives zero damage; line-contact life scales with load^(−4) at zero clearance.
    #[test]
    fn damage_matches_ring_life_formula_and_scales() {
        let g = nu214(0.0);
        let dist = StaticLoadDistribution::from_model(&g, StiffnessModel::Palmgren).unwrap();
        let lp = LundbergPalmgren::new(&g, LAMBDA_DEFAULT, RotatingRing::Inner).unwrap();
        let lpo = LundbergPalmgren::new(&g, LAMBDA_DEFAULT, RotatingRing::Outer).unwrap();
        // From 100 N to 3·C_r: the per-step damage (inlined exp/ln) equals the powf formula to
        // rounding.
        for load_n in [1e2, 1e3, 5e3, 25e3, 1e5, 4e5] {
            let (_, q) = dist.solve_radial(load_n).unwrap();
            for model in [&lp, &lpo] {
                let (li, lo) = model.ring_lives_mrev(&q);
                let l10 = (li.powf(-9.0 / 8.0) + lo.powf(-9.0 / 8.0)).powf(-8.0 / 9.0);
                let d = model.life_mrev(&q) / l10 - 1.0;
                assert!(d.abs() < 1e-13, "{load_n} N: {d:e}");
            }
        }
        let (_, q) = dist.solve_radial(25e3).unwrap();
        assert_eq!(lp.damage_per_rev(&[0.0; 17]), 0.0);
        assert_eq!(lp.life_mrev(&[0.0; 17]), f64::INFINITY);
        let (_, q2) = dist.solve_radial(50e3).unwrap();
        assert!((lp.life_mrev(&q) / lp.life_mrev(&q2) - 16.0).abs() < 1e-9);
        // Outer ring rotating swaps the exponents: the weaker inner raceway now sees the larger
        // (stationary, 4.5) equivalent load, so the life is shorter.
        assert!(lpo.life_mrev(&q) < lp.life_mrev(&q));
    }

    /// Rows: i rows of length L share the load; the life equals that of one row of length i·L
    /// under the same total load (the i^(7/9) of ISO 281 and the l^(7/9) of Q_c agree).
    #[test]
    fn rows_equal_one_long_row() {
        let g1 = nu214(0.0);
        let g2 = BearingGeometry {
            rows: 2,
            ..g1.clone()
        };
        let glong = BearingGeometry {
            effective_length_m: 2.0 * g1.effective_length_m,
            roller_length_m: 2.0 * g1.roller_length_m,
            ..g1.clone()
        };
        let q: Vec<f64> = (0..17)
            .map(|j| (3000.0 - 400.0 * j as f64).max(0.0))
            .collect();
        let l2 = LundbergPalmgren::new(&g2, 0.913, RotatingRing::Inner)
            .unwrap()
            .life_mrev(&q);
        let ll = LundbergPalmgren::new(&glong, 0.913, RotatingRing::Inner)
            .unwrap()
            .life_mrev(&q);
        assert!((l2 / ll - 1.0).abs() < 1e-12);
    }
}

//! Longitudinal wheel–rail creep force for the planar model (docs/dynamics.md §6).
//!
//! Creepage ξ = (V − ω·R)/V (V forward speed of the wheel centre, ω·R the circumferential speed
//! of the tread). Traction makes ξ < 0 and the rail pushes the wheel forward; the force on the
//! wheel is returned with that sign: `F_x = −F(ξ)` with `F` odd and increasing.

use serde::{Deserialize, Serialize};

/// Kalker's coefficient C11 of the linear theory of rolling contact (Kalker, *Three-dimensional
/// elastic bodies in rolling contact*, Kluwer 1990, Table E.3; also in Knothe & Stichel, *Rail
/// Vehicle Dynamics*, 2017): rows of the semi-axis ratio g = a/b (a along the track) from 0.1 to
/// 1, columns Poisson ratio ν = 0, 0.25, 0.5.
const KALKER_C11_A_OVER_B: [[f64; 3]; 10] = [
    [2.51, 3.31, 4.85],
    [2.59, 3.37, 4.81],
    [2.68, 3.44, 4.80],
    [2.78, 3.53, 4.82],
    [2.88, 3.62, 4.83],
    [2.98, 3.72, 4.91],
    [3.09, 3.81, 4.97],
    [3.19, 3.91, 5.05],
    [3.29, 4.01, 5.12],
    [3.40, 4.12, 5.20],
];

/// The same table for an ellipse longer along the track: rows g = b/a from 0.1 to 1.
const KALKER_C11_B_OVER_A: [[f64; 3]; 10] = [
    [10.7, 11.7, 12.9],
    [6.96, 7.78, 8.82],
    [5.57, 6.34, 7.34],
    [4.84, 5.57, 6.57],
    [4.37, 5.10, 6.11],
    [4.06, 4.78, 5.80],
    [3.82, 4.54, 5.58],
    [3.65, 4.36, 5.42],
    [3.51, 4.22, 5.30],
    [3.40, 4.12, 5.20],
];

/// Kalker's C11 for the contact ellipse with semi-axis ratio `a_over_b` (a along the track) and
/// Poisson ratio `poisson` (0 to 0.5).
///
/// Inside the table (min(a/b, b/a) ≥ 0.1): linear in g between its rows, and in ν the parabola
/// through the three columns taken on 1/C11, which is close to linear in ν (C11 ∝ 1/(1 − ν) for
/// a/b → 0). This is how Kalker's successors' program CONTACT interpolates the table. Beyond it,
/// Kalker's asymptotes for the slender ellipse (Kalker 1990, Appendix E): C11 = π²/(4(1 − ν)) for
/// a/b → 0, and for b/a = g → 0, with Λ = ln(16/g²),
/// C11 = 2π/((Λ − 2ν)g)·[1 + (3 − ln 4)/(Λ − 2ν)].
pub fn kalker_c11(a_over_b: f64, poisson: f64) -> f64 {
    use std::f64::consts::PI;
    let (table, g) = if a_over_b <= 1.0 {
        (&KALKER_C11_A_OVER_B, a_over_b)
    } else {
        (&KALKER_C11_B_OVER_A, 1.0 / a_over_b)
    };
    let nu = poisson;
    if g < 0.1 {
        return if a_over_b <= 1.0 {
            PI * PI / (4.0 * (1.0 - nu))
        } else {
            let lambda = (16.0 / (g * g)).ln() - 2.0 * nu;
            2.0 * PI / (lambda * g) * (1.0 + (3.0 - 4f64.ln()) / lambda)
        };
    }
    // Row i holds g = 0.1(i + 1).
    let pos = 10.0 * g - 1.0;
    let i = (pos.floor() as usize).min(8);
    let w = pos - i as f64;
    let in_nu = |c: &[f64; 3]| {
        let inv = (nu - 0.25) * (nu - 0.5) * 8.0 / c[0] - nu * (nu - 0.5) * 16.0 / c[1]
            + nu * (nu - 0.25) * 8.0 / c[2];
        1.0 / inv
    };
    let lower = in_nu(&table[i]);
    let upper = in_nu(&table[i + 1]);
    lower + w * (upper - lower)
}

/// Creep force laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CreepLaw {
    /// Kalker's linear theory with Shen–Hedrick–Elkins saturation.
    KalkerShe,
    /// Polach (2005), dry-rail parameters (Table 2: k_A 1.0, k_S 0.4, μ0 0.55, A 0.4, B 0.6 s/m).
    PolachDry,
    /// Polach (2005), wet-rail parameters (Table 2: k_A 0.3, k_S 0.1, μ0 0.3, A 0.4, B 0.2 s/m).
    PolachWet,
}

/// Contact geometry and material for the creep force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepParams {
    /// The law.
    pub law: CreepLaw,
    /// Friction coefficient for Kalker + Shen–Hedrick–Elkins (dimensionless).
    pub friction: f64,
    /// Wheel rolling radius, m (longitudinal curvature of the contact).
    pub wheel_radius_m: f64,
    /// Rail head transverse (crown) radius, m.
    pub rail_crown_radius_m: f64,
    /// Young's modulus of wheel and rail, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson ratio of wheel and rail.
    pub poisson_ratio: f64,
}

impl Default for CreepParams {
    /// Steel wheel on a CN60 rail head (crown radius 0.3 m, docs/dynamics.md §6.2 [M]); friction
    /// 0.3 (estimate: a typical locomotive adhesion level).
    fn default() -> Self {
        CreepParams {
            law: CreepLaw::KalkerShe,
            friction: 0.3,
            wheel_radius_m: 0.625,
            rail_crown_radius_m: 0.3,
            youngs_modulus_pa: 2.06e11,
            poisson_ratio: 0.28,
        }
    }
}

/// Precomputed Hertz ellipse and creep constants of one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepModel {
    p: CreepParams,
    /// ab = k_ab·N^(2/3), m²·N^(−2/3).
    k_ab: f64,
    /// a = k_a·N^(1/3) (longitudinal semi-axis), m·N^(−1/3).
    k_a: f64,
    /// Kalker's C11 for the ellipse aspect ratio.
    c11: f64,
    /// Shear modulus, Pa.
    shear_pa: f64,
}

impl CreepModel {
    /// Precomputes the contact constants.
    pub fn new(p: CreepParams) -> Self {
        // Relative curvatures (Greenwood's approximations for Hertz ellipses): A along the
        // track (wheel radius), B across (rail crown; conical wheel tread, no transverse
        // curvature). R_e = 1/(2√(AB)), c = √(ab) = (3 N R_e / (4 E*))^(1/3), a/b ≈ (B/A)^(2/3).
        let a_curv = 0.5 / p.wheel_radius_m;
        let b_curv = 0.5 / p.rail_crown_radius_m;
        let r_e = 1.0 / (2.0 * (a_curv * b_curv).sqrt());
        let e_star = p.youngs_modulus_pa / (2.0 * (1.0 - p.poisson_ratio * p.poisson_ratio));
        let k_c = (3.0 * r_e / (4.0 * e_star)).cbrt();
        let ratio = (b_curv / a_curv).powf(2.0 / 3.0); // a/b
        let k_ab = k_c * k_c;
        let k_a = k_c * ratio.sqrt();
        let c11 = kalker_c11(ratio, p.poisson_ratio);
        let shear_pa = p.youngs_modulus_pa / (2.0 * (1.0 + p.poisson_ratio));
        CreepModel {
            p,
            k_ab,
            k_a,
            c11,
            shear_pa,
        }
    }

    /// Kalker's linear creep coefficient f11 = G·a·b·C11 at normal force `normal_n`, N.
    pub fn f11_n(&self, normal_n: f64) -> f64 {
        self.shear_pa * self.k_ab * normal_n.max(0.0).powf(2.0 / 3.0) * self.c11
    }

    /// Creep force on the wheel (N, positive forward) for normal force `normal_n` (N), wheel
    /// centre speed `speed_m_s` (m/s) and tread speed `tread_speed_m_s` = ω·R (m/s).
    #[inline]
    pub fn force_n(&self, normal_n: f64, speed_m_s: f64, tread_speed_m_s: f64) -> f64 {
        if normal_n <= 0.0 {
            return 0.0;
        }
        let reference = speed_m_s.abs().max(0.1);
        let creepage = (speed_m_s - tread_speed_m_s) / reference;
        let slip_m_s = (speed_m_s - tread_speed_m_s).abs();
        let n23 = normal_n.powf(2.0 / 3.0);
        let f = match self.p.law {
            CreepLaw::KalkerShe => {
                let linear = self.shear_pa * self.k_ab * n23 * self.c11 * creepage.abs();
                let limit = self.p.friction * normal_n;
                let beta = linear / limit;
                if beta <= 3.0 {
                    limit * (beta - beta * beta / 3.0 + beta.powi(3) / 27.0)
                } else {
                    limit
                }
            }
            CreepLaw::PolachDry | CreepLaw::PolachWet => {
                let (k_a, k_s, mu0, a_ratio, b_s_m) = if self.p.law == CreepLaw::PolachDry {
                    (1.0, 0.4, 0.55, 0.4, 0.6)
                } else {
                    (0.3, 0.1, 0.30, 0.4, 0.2)
                };
                let mu = mu0 * ((1.0 - a_ratio) * (-b_s_m * slip_m_s).exp() + a_ratio);
                // C = (3/8)(G/a)·C11 (docs/dynamics.md §6.3); ε = (2/3)·C·π·a²·b/(Q·μ)·s.
                let a = self.k_a * normal_n.cbrt();
                let ab = self.k_ab * n23;
                let c = 0.375 * self.shear_pa / a * self.c11;
                let eps = 2.0 / 3.0 * c * std::f64::consts::PI * a * ab / (normal_n * mu)
                    * creepage.abs();
                2.0 * normal_n * mu / std::f64::consts::PI
                    * (k_a * eps / (1.0 + (k_a * eps).powi(2)) + (k_s * eps).atan())
            }
        };
        -f * creepage.signum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Kalker + SHE: linear at small creepage with slope f11 (Kalker 1967), saturating at μN
    /// (Shen, Hedrick & Elkins 1983); traction (ωR > V) pushes the wheel forward.
    #[test]
    fn kalker_she_limits() {
        let m = CreepModel::new(CreepParams::default());
        let n = 122.6e3;
        let v = 22.0;
        let tiny = 1e-6;
        let f = m.force_n(n, v, v * (1.0 + tiny));
        assert!(f > 0.0, "traction force forward");
        let slope = f / (v * tiny / v);
        assert!((slope / m.f11_n(n) - 1.0).abs() < 1e-3);
        // f11 magnitude: G·ab·C11 ≈ 8e10 · 5e-5 · 5 ≈ 2e7 N for a 122.6 kN wheel.
        assert!(m.f11_n(n) > 1e7 && m.f11_n(n) < 3e7, "{}", m.f11_n(n));
        let big = m.force_n(n, v, 1.5 * v);
        assert!((big - 0.3 * n).abs() < 1e-6 * n, "saturates at μN");
        assert_eq!(m.force_n(0.0, v, 2.0 * v), 0.0);
    }

    /// C11 by a second, simpler reading of Kalker's table (linear in ν between its columns
    /// instead of the library's parabola on 1/C11, linear in g between its rows): equal to the
    /// library's at the table's nodes, apart from it between the ν columns.
    fn kalker_c11_linear_in_nu(a_over_b: f64, nu: f64) -> f64 {
        let (table, g) = if a_over_b <= 1.0 {
            (&KALKER_C11_A_OVER_B, a_over_b)
        } else {
            (&KALKER_C11_B_OVER_A, 1.0 / a_over_b)
        };
        let in_nu = |c: &[f64; 3]| {
            if nu <= 0.25 {
                c[0] + nu / 0.25 * (c[1] - c[0])
            } else {
                c[1] + (nu - 0.25) / 0.25 * (c[2] - c[1])
            }
        };
        let rows: Vec<f64> = (1..=10).map(|k| k as f64 / 10.0).collect();
        let i = rows.iter().rposition(|&r| r <= g + 1e-12).unwrap().min(8);
        let (g0, g1) = (rows[i], rows[i + 1]);
        let (c0, c1) = (in_nu(&table[i]), in_nu(&table[i + 1]));
        c0 + (g - g0) / (g1 - g0) * (c1 - c0)
    }

    /// Kalker (1990) Table E.3, values typed from the table: the library returns them at the
    /// table's nodes.
    #[test]
    fn c11_is_kalkers_table_at_its_nodes() {
        let cases = [
            // (a/b, ν, C11)
            (1.0, 0.25, 4.12),
            (0.1, 0.0, 2.51),
            (0.5, 0.5, 4.83),
            (0.8, 0.25, 3.91),
            (1.0 / 0.5, 0.0, 4.37),
            (1.0 / 0.6, 0.25, 4.78),
            (1.0 / 0.2, 0.5, 8.82),
            (1.0 / 0.1, 0.25, 11.7),
        ];
        for (a_over_b, nu, c11) in cases {
            let got = kalker_c11(a_over_b, nu);
            assert!(
                (got / c11 - 1.0).abs() < 1e-9,
                "a/b {a_over_b}, ν {nu}: {got} vs table {c11}"
            );
        }
    }

    /// Between the nodes the library's interpolation lies at most 4 % below a linear reading
    /// of the table, never above: every row of the table is convex in ν, so a chord between
    /// the columns overestimates it (the largest gap, 3.5 %, is at a/b = 0.1, ν = 0.37). At
    /// a/b = 0.1 the library follows Kalker's slender-ellipse law π²/(4(1 − ν)), whose 1/C11 is
    /// linear in ν, within 2 % for every ν (1.7 %; the chord departs from it by 3.4 %). C11 is
    /// continuous through a/b = 1.
    #[test]
    fn c11_between_the_nodes() {
        for k in 0..=90 {
            let g = 0.1 + 0.01 * k as f64;
            for a_over_b in [g, 1.0 / g] {
                for nu in [0.1, 0.2, 0.28, 0.3, 0.4] {
                    let (lib, lin) = (
                        kalker_c11(a_over_b, nu),
                        kalker_c11_linear_in_nu(a_over_b, nu),
                    );
                    assert!(
                        lib <= lin * (1.0 + 1e-12) && lib > 0.96 * lin,
                        "a/b {a_over_b}, ν {nu}: {lib} vs {lin}"
                    );
                }
            }
        }
        for k in 0..=50 {
            let nu = 0.01 * k as f64;
            let slender = std::f64::consts::PI.powi(2) / (4.0 * (1.0 - nu));
            let lib = kalker_c11(0.1, nu);
            assert!(
                (lib / slender - 1.0).abs() < 0.02,
                "ν {nu}: {lib} vs {slender}"
            );
        }
        let (below, above) = (kalker_c11(1.0 - 1e-9, 0.28), kalker_c11(1.0 + 1e-9, 0.28));
        assert!((below - above).abs() < 1e-6, "{below} vs {above}");
    }

    /// Beyond the table, Kalker's asymptotes for slender ellipses: π²/(4(1 − ν)) for a/b → 0
    /// (within 2 % of the table's first row at a/b = 0.1, as in Kalker's own table), and for
    /// b/a → 0 a C11 growing like 1/(g·ln(16/g²)) (within 5 % of the row b/a = 0.1).
    #[test]
    fn c11_asymptotes_beyond_the_table() {
        use std::f64::consts::PI;
        for (col, nu) in [0.0, 0.25, 0.5].into_iter().enumerate() {
            let narrow = kalker_c11(0.05, nu);
            assert_eq!(narrow, PI * PI / (4.0 * (1.0 - nu)));
            assert!((narrow / KALKER_C11_A_OVER_B[0][col] - 1.0).abs() < 0.02);
            let long = kalker_c11(1.0 / 0.0999, nu);
            assert!(
                (long / KALKER_C11_B_OVER_A[0][col] - 1.0).abs() < 0.05,
                "ν {nu}: {long}"
            );
            // Halving b/a beyond the table less than doubles C11 (the logarithm grows too).
            let ratio = kalker_c11(1.0 / 0.04, nu) / kalker_c11(1.0 / 0.08, nu);
            assert!(ratio > 1.6 && ratio < 2.0, "ν {nu}: {ratio}");
        }
    }

    /// Kalker's f11 = G·a·b·C11 evaluated independently: the Hertz ellipse in Greenwood's
    /// approximation (docs/dynamics.md §6.2: c = √(ab) = (3N·R_e/(4E*))^(1/3), a/b = (B/A)^(2/3),
    /// A = 1/(2R_wheel), B = 1/(2R_crown), R_e = 1/(2√(AB))), C11 from Kalker's table.
    fn kalker_f11(p: &CreepParams, normal_n: f64) -> (f64, f64) {
        let (a_curv, b_curv) = (0.5 / p.wheel_radius_m, 0.5 / p.rail_crown_radius_m);
        let r_e = 0.5 / (a_curv * b_curv).sqrt();
        let e_star = p.youngs_modulus_pa / (2.0 * (1.0 - p.poisson_ratio.powi(2)));
        let c = (3.0 * normal_n * r_e / (4.0 * e_star)).cbrt();
        let a_over_b = (b_curv / a_curv).powf(2.0 / 3.0);
        let g_modulus = p.youngs_modulus_pa / (2.0 * (1.0 + p.poisson_ratio));
        let c11 = kalker_c11(a_over_b, p.poisson_ratio);
        (g_modulus * c * c * c11, a_over_b)
    }

    /// The small-creepage slope of the force law against Kalker's f11 assembled here from the
    /// Hertz ellipse and the tabulated C11, for rail crowns from 0.05 m (a/b = 5.4) to 10 m
    /// (a/b = 0.10): within 0.1 % (the finite-difference slope is exact to ~10⁻⁷).
    #[test]
    fn slope_is_kalkers_tabulated_f11() {
        let n = 122.6e3;
        for crown in [0.05, 0.1, 0.3, 0.7, 1.0, 2.0, 10.0] {
            let p = CreepParams {
                rail_crown_radius_m: crown,
                ..CreepParams::default()
            };
            let m = CreepModel::new(p);
            let (v, tiny) = (22.0, 1e-7);
            let slope = m.force_n(n, v, v * (1.0 + tiny)) / tiny;
            let (f11, a_over_b) = kalker_f11(&p, n);
            assert!(
                (slope / f11 - 1.0).abs() < 1e-3,
                "crown {crown} m, a/b {a_over_b:.3}: slope {slope:e} vs Kalker {f11:e}"
            );
        }
    }

    /// The default contact (wheel 0.625 m on a 0.3 m rail crown: a/b = (0.625/0.3)^(2/3) = 1.631,
    /// ν = 0.28): Kalker's table read by hand gives C11 = 4.852 (rows b/a = 0.6 and 0.7, each
    /// interpolated to ν = 0.28 on 1/C11: 4.883 and 4.644, then 13.1 % of the way in g), and the
    /// force law's slope is the f11 of that C11 within 0.1 %. The quadratic fit in a/b used
    /// before (Open Rails' C11 = 0.32955g² + 0.48538g + 3.4992) gave 5.168 here, 6.5 % high: it
    /// was made for a/b ≤ 1.
    #[test]
    fn slope_is_kalkers_tabulated_f11_at_the_default_contact() {
        let n = 122.6e3;
        let p = CreepParams::default();
        let m = CreepModel::new(p);
        let (v, tiny) = (22.0, 1e-7);
        let slope = m.force_n(n, v, v * (1.0 + tiny)) / tiny;
        let (f11, a_over_b) = kalker_f11(&p, n);
        assert!((a_over_b - 1.631).abs() < 1e-3, "a/b {a_over_b}");
        let c11 = kalker_c11(a_over_b, p.poisson_ratio);
        assert!((c11 - 4.852).abs() < 1e-3, "C11 {c11}");
        assert!(
            (slope / f11 - 1.0).abs() < 1e-3,
            "a/b {a_over_b:.3}: slope {slope:e} vs Kalker {f11:e}"
        );
    }

    /// Polach (2005): small-creep slope equals Kalker's with k_A = k_S = 1 is not the dry set,
    /// so check the published behaviour instead: a maximum near the adhesion limit and falling
    /// friction at large slip (dry 0.55 → 0.4·0.55), and wet below dry.
    #[test]
    fn polach_falling_friction() {
        let dry = CreepModel::new(CreepParams {
            law: CreepLaw::PolachDry,
            ..CreepParams::default()
        });
        let wet = CreepModel::new(CreepParams {
            law: CreepLaw::PolachWet,
            ..CreepParams::default()
        });
        let n = 122.6e3;
        let v = 22.0;
        let at = |m: &CreepModel, s: f64| m.force_n(n, v, v * (1.0 + s)) / n;
        let peak = (1..400)
            .map(|i| at(&dry, i as f64 * 1e-4))
            .fold(0.0, f64::max);
        assert!(peak > 0.3 && peak < 0.55, "dry adhesion peak {peak}");
        assert!(at(&dry, 0.5) < peak, "falling friction at large slip");
        assert!(
            at(&dry, 5.0) < 0.3,
            "tends towards μ∞ = A·μ0 = 0.22 at large slip"
        );
        assert!(at(&wet, 0.01) < at(&dry, 0.01), "wet below dry");
    }
}

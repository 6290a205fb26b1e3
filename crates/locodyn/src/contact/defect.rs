//! Wheel defects as a radius reduction driven by the wheel's own rotation angle (docs/model.md §3.2).
//!
//! A defect reduces the wheel radius at the contact by `Z_f(α)` (m), with α the wheel rotation
//! angle (rad, positive rolling forward). The reduction enters the contact compression like a
//! rail dip: `δZ = Z_wheel − Z_rail − Z_irregularity − Z_f`.

use std::f64::consts::PI;

use crate::{Error, Result};

/// One defect on a wheel tread.
#[derive(Debug, Clone, PartialEq)]
pub enum WheelDefect {
    /// Edge-rounded (haversine) flat, the paper's model:
    /// `Z_f(x_L) = (D/2)·[1 − cos(2π x_L/L)]`, `x_L = L/2 − R·sin(asin(L/2R) − α_w)`.
    RoundedFlat {
        /// Flat length L, m.
        length_m: f64,
        /// Flat depth D, m.
        depth_m: f64,
        /// Wheel rotation angle at which the flat's leading edge reaches the contact, rad.
        start_angle_rad: f64,
    },
    /// Fresh (chord) flat: the wheel pivots over the flat's edges, centre drop
    /// `R·[1 − cos(φ0 − |θ|)]` for `|θ| ≤ φ0 = asin(L/2R)`, θ from the flat centre
    /// (docs/dynamics.md §2.4), scaled to the given depth (the geometric depth is `R(1 − cos φ0)`).
    ChordFlat {
        /// Flat length L (chord), m.
        length_m: f64,
        /// Flat depth D, m.
        depth_m: f64,
        /// Wheel rotation angle at which the flat's leading edge reaches the contact, rad.
        start_angle_rad: f64,
    },
    /// Harmonic out-of-roundness (polygonisation): `Z_f = A·cos(n·α + φ)`.
    Polygon {
        /// Order n (harmonics per revolution).
        order: u32,
        /// Radius amplitude A, m.
        amplitude_m: f64,
        /// Phase φ, rad.
        phase_rad: f64,
    },
}

/// Depth of an edge-rounded flat from its length, D = L²/(16R) (docs/dynamics.md §2.4 [M]), m.
pub fn rounded_flat_depth_m(length_m: f64, radius_m: f64) -> f64 {
    length_m * length_m / (16.0 * radius_m)
}

/// Depth of a fresh chord flat from its length, the sagitta R − √(R² − L²/4) ≈ L²/(8R), m.
pub fn chord_flat_depth_m(length_m: f64, radius_m: f64) -> f64 {
    radius_m - (radius_m * radius_m - 0.25 * length_m * length_m).sqrt()
}

/// A wheel's nominal radius and its defects, with precomputed flat angles.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelProfile {
    /// Nominal rolling radius R0, m.
    pub radius_m: f64,
    defects: Vec<(WheelDefect, f64)>,
}

impl WheelProfile {
    /// A wheel without defects.
    pub fn round(radius_m: f64) -> Self {
        WheelProfile {
            radius_m,
            defects: Vec::new(),
        }
    }

    /// A wheel with defects; checks that every flat fits on the wheel. `key` names the case
    /// table of the defects in error messages.
    pub fn new(radius_m: f64, defects: Vec<WheelDefect>, key: &str) -> Result<Self> {
        let mut list = Vec::with_capacity(defects.len());
        for (i, d) in defects.into_iter().enumerate() {
            let half_angle = match &d {
                WheelDefect::RoundedFlat {
                    length_m, depth_m, ..
                }
                | WheelDefect::ChordFlat {
                    length_m, depth_m, ..
                } => {
                    if !(*length_m > 0.0 && *length_m < 2.0 * radius_m) {
                        return Err(Error::invalid(
                            format!("{key}[{i}].length_mm"),
                            length_m * 1e3,
                            format!(
                                "allowed: 0 < length < the wheel diameter {:.1} mm",
                                2e3 * radius_m
                            ),
                        ));
                    }
                    if !(*depth_m >= 0.0 && *depth_m < 0.05 * radius_m) {
                        return Err(Error::invalid(
                            format!("{key}[{i}].depth_mm"),
                            depth_m * 1e3,
                            format!("allowed: 0 ≤ depth < {:.1} mm (5 % of R)", 50.0 * radius_m),
                        ));
                    }
                    (length_m / (2.0 * radius_m)).asin()
                }
                WheelDefect::Polygon { amplitude_m, .. } => {
                    if amplitude_m.abs() >= 0.01 * radius_m || amplitude_m.is_nan() {
                        return Err(Error::invalid(
                            format!("{key}[{i}].amplitude_mm"),
                            amplitude_m * 1e3,
                            format!(
                                "allowed: |amplitude| < {:.2} mm (1 % of R)",
                                10.0 * radius_m
                            ),
                        ));
                    }
                    0.0
                }
            };
            list.push((d, half_angle));
        }
        Ok(WheelProfile {
            radius_m,
            defects: list,
        })
    }

    /// Whether the wheel has any defect.
    pub fn is_round(&self) -> bool {
        self.defects.is_empty()
    }

    /// The defects.
    pub fn defects(&self) -> impl Iterator<Item = &WheelDefect> {
        self.defects.iter().map(|(d, _)| d)
    }

    /// Radius reduction at the contact, m, for wheel rotation angle `alpha_rad`.
    #[inline]
    pub fn radius_reduction_m(&self, alpha_rad: f64) -> f64 {
        let r0 = self.radius_m;
        let mut z = 0.0;
        for (d, half) in &self.defects {
            match *d {
                WheelDefect::RoundedFlat {
                    length_m,
                    depth_m,
                    start_angle_rad,
                } => {
                    let aw = (alpha_rad - start_angle_rad).rem_euclid(2.0 * PI);
                    if aw <= 2.0 * half {
                        let xl = 0.5 * length_m - r0 * (half - aw).sin();
                        z += 0.5 * depth_m * (1.0 - (2.0 * PI * xl / length_m).cos());
                    }
                }
                WheelDefect::ChordFlat {
                    length_m: _,
                    depth_m,
                    start_angle_rad,
                } => {
                    let aw = (alpha_rad - start_angle_rad).rem_euclid(2.0 * PI);
                    if aw <= 2.0 * half {
                        let theta = (aw - half).abs();
                        let geometric = 1.0 - half.cos();
                        if geometric > 0.0 {
                            z += depth_m * (1.0 - (half - theta).cos()) / geometric;
                        }
                    }
                }
                WheelDefect::Polygon {
                    order,
                    amplitude_m,
                    phase_rad,
                } => {
                    z += amplitude_m * (order as f64 * alpha_rad + phase_rad).cos();
                }
            }
        }
        z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: f64 = 0.625;

    /// docs/model.md §3.2 / docs/validation.md "Flat geometry": x_L(0) = 0, x_L(2·asin(L/2R)) = L, depth
    /// D = L²/(16R) at the flat centre, zero outside, and the same value one revolution later.
    #[test]
    fn rounded_flat_geometry() {
        let l = 0.04;
        let d = rounded_flat_depth_m(l, R);
        assert!(
            (d - 0.16e-3).abs() < 1e-12,
            "docs/dynamics.md §2.4 example: 0.16 mm, got {d}"
        );
        let w = WheelProfile::new(
            R,
            vec![WheelDefect::RoundedFlat {
                length_m: l,
                depth_m: d,
                start_angle_rad: 0.3,
            }],
            "flats",
        )
        .unwrap();
        // The paper's formula, Z_f = (D/2)(1 − cos 2πx_L/L) with x_L = L/2 − R·sin(φ0 − α_w),
        // φ0 = asin(L/2R), inverted by hand: Z_f = 0 at the leading edge (α_w = 0, x_L = 0) and
        // the trailing edge (α_w = 2φ0, x_L = L), D at the centre (α_w = φ0, x_L = L/2), and D/2
        // where x_L = L/4 or 3L/4, i.e. α_w = φ0 ∓ asin(L/4R).
        let phi0 = (l / (2.0 * R)).asin();
        let quarter = (l / (4.0 * R)).asin();
        let z = |aw: f64| w.radius_reduction_m(0.3 + aw);
        assert!(z(0.0).abs() < 1e-18, "leading edge {}", z(0.0));
        assert!(
            z(2.0 * phi0).abs() < 1e-18,
            "trailing edge {}",
            z(2.0 * phi0)
        );
        assert!(
            (z(phi0) - d).abs() < 1e-15 * d.max(1.0),
            "centre {}",
            z(phi0)
        );
        for aw in [phi0 - quarter, phi0 + quarter] {
            assert!(
                (z(aw) / (0.5 * d) - 1.0).abs() < 1e-9,
                "x_L = L/4, 3L/4: {}",
                z(aw)
            );
        }
        assert!((z(phi0 + 2.0 * PI) - d).abs() < 1e-12);
        let half = phi0;
        assert_eq!(w.radius_reduction_m(0.3 + 2.0 * half + 1e-6), 0.0);
        assert_eq!(w.radius_reduction_m(0.29), 0.0);
    }

    /// Fresh flat: depth is the sagitta ≈ L²/(8R); the drop is V-shaped with its maximum at the
    /// centre (docs/dynamics.md §2.4).
    #[test]
    fn chord_flat_geometry() {
        let l = 0.04;
        let d = chord_flat_depth_m(l, R);
        assert!((d / (l * l / (8.0 * R)) - 1.0).abs() < 1e-3);
        let w = WheelProfile::new(
            R,
            vec![WheelDefect::ChordFlat {
                length_m: l,
                depth_m: d,
                start_angle_rad: 0.0,
            }],
            "flats",
        )
        .unwrap();
        let half = (l / (2.0 * R)).asin();
        assert!((w.radius_reduction_m(half) - d).abs() < 1e-12);
        let quarter = w.radius_reduction_m(0.5 * half);
        assert!(
            (quarter / d - 0.25).abs() < 0.01,
            "small-angle drop ∝ (L/2 − |x|)²"
        );
    }

    #[test]
    fn polygon_and_validation() {
        let w = WheelProfile::new(
            R,
            vec![WheelDefect::Polygon {
                order: 20,
                amplitude_m: 1e-5,
                phase_rad: 0.0,
            }],
            "defects",
        )
        .unwrap();
        assert!((w.radius_reduction_m(2.0 * PI / 20.0) - 1e-5).abs() < 1e-15);
        let bad = WheelProfile::new(
            R,
            vec![WheelDefect::RoundedFlat {
                length_m: 1.5,
                depth_m: 0.0,
                start_angle_rad: 0.0,
            }],
            "wheel.defects",
        );
        let msg = bad.unwrap_err().to_string();
        assert!(msg.contains("wheel.defects[0].length_mm"), "{msg}");
    }
}

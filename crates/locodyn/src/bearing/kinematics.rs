//! Pure-rolling kinematics of a radial roller bearing: cage and roller speeds and the
//! characteristic defect frequencies (docs/bearing.md §4.4; Harris & Kotzalas, Rolling Bearing
//! Analysis, kinematics chapter).
//!
//! Sign convention (docs/model.md §5): ring and cage angular speeds are positive in the same sense;
//! the roller spin θ̇ is counted so that pure rolling at the inner contact reads
//! (ω_i − σ̇_c)·R_i = θ̇·R_r and at the outer contact (σ̇_c − ω_o)·R_o = θ̇·R_r, with
//! R_i = (D_pw − D_w)/2, R_o = (D_pw + D_w)/2 the raceway radii and R_r = D_w/2.

use super::BearingGeometry;

/// Defect-frequency factors per unit shaft (inner-ring) frequency, outer ring fixed,
/// dimensionless (the form catalogues print).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KinematicFactors {
    /// Cage (fundamental train) frequency FTF / f_i = (1 − γ)/2.
    pub ftf: f64,
    /// Roller pass frequency on the outer race BPFO / f_i = Z·(1 − γ)/2.
    pub bpfo: f64,
    /// Roller pass frequency on the inner race BPFI / f_i = Z·(1 + γ)/2.
    pub bpfi: f64,
    /// Roller spin frequency BSF / f_i = D_pw/(2·D_w)·(1 − γ²).
    pub bsf: f64,
    /// Roller defect frequency (a roller defect hits both races) 2·BSF / f_i.
    pub two_bsf: f64,
}

impl KinematicFactors {
    /// Factors of a geometry (inner ring rotating, outer fixed).
    pub fn from_geometry(g: &BearingGeometry) -> Self {
        let f = BearingFrequencies::new(g, 1.0, 0.0);
        KinematicFactors {
            ftf: f.cage_hz,
            bpfo: f.bpfo_hz,
            bpfi: f.bpfi_hz,
            bsf: f.bsf_hz,
            two_bsf: 2.0 * f.bsf_hz,
        }
    }
}

/// Characteristic frequencies for given ring speeds (either ring may rotate), Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingFrequencies {
    /// Cage rotation frequency f_c = [f_i·(1 − γ) + f_o·(1 + γ)]/2, Hz (signed).
    pub cage_hz: f64,
    /// Roller pass frequency over a point of the outer race Z·|f_c − f_o|, Hz.
    pub bpfo_hz: f64,
    /// Roller pass frequency over a point of the inner race Z·|f_i − f_c|, Hz.
    pub bpfi_hz: f64,
    /// Roller spin frequency about its own axis D_pw/(2·D_w)·(1 − γ²)·|f_i − f_o|, Hz.
    pub bsf_hz: f64,
}

impl BearingFrequencies {
    /// Frequencies for inner-ring rotation frequency `inner_hz` and outer-ring rotation
    /// frequency `outer_hz` (Hz, signed, same positive sense).
    pub fn new(g: &BearingGeometry, inner_hz: f64, outer_hz: f64) -> Self {
        let gamma = g.gamma();
        let z = g.roller_count as f64;
        let cage = 0.5 * (inner_hz * (1.0 - gamma) + outer_hz * (1.0 + gamma));
        BearingFrequencies {
            cage_hz: cage,
            bpfo_hz: z * (cage - outer_hz).abs(),
            bpfi_hz: z * (inner_hz - cage).abs(),
            bsf_hz: g.pitch_diameter_m / (2.0 * g.roller_diameter_m)
                * (1.0 - gamma * gamma)
                * (inner_hz - outer_hz).abs(),
        }
    }
}

/// Pure-rolling cage angular speed σ̇_c = [ω_i·(1 − γ) + ω_o·(1 + γ)]/2, rad/s, for ring
/// angular speeds `inner_rad_s` ω_i and `outer_rad_s` ω_o (rad/s).
pub fn cage_speed_rad_s(g: &BearingGeometry, inner_rad_s: f64, outer_rad_s: f64) -> f64 {
    let gamma = g.gamma();
    0.5 * (inner_rad_s * (1.0 - gamma) + outer_rad_s * (1.0 + gamma))
}

/// Pure-rolling roller spin speed θ̇ = (ω_i − ω_o)·D_pw/(2·D_w)·(1 − γ²), rad/s, in the sign
/// convention of the module doc (positive for a positive inner-ring speed, outer ring fixed).
pub fn roller_spin_rad_s(g: &BearingGeometry, inner_rad_s: f64, outer_rad_s: f64) -> f64 {
    let gamma = g.gamma();
    (inner_rad_s - outer_rad_s) * g.pitch_diameter_m / (2.0 * g.roller_diameter_m)
        * (1.0 - gamma * gamma)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::presets::preset;

    fn nu214() -> BearingGeometry {
        preset("NU214EG15")
            .unwrap()
            .geometry_with_clearance_m(0.0)
            .unwrap()
    }

    /// NTN catalogue factors of NU 214 EG15 (docs/bearing.md §3): FTF 0.4239, BPFO 7.206,
    /// BPFI 9.794, 2·BSF 6.414 — docs/validation.md "Bearing": within 0.1 %.
    #[test]
    fn catalogue_frequency_factors_nu214eg15() {
        let k = KinematicFactors::from_geometry(&nu214());
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-3;
        assert!(close(k.ftf, 0.4239), "FTF {}", k.ftf);
        assert!(close(k.bpfo, 7.206), "BPFO {}", k.bpfo);
        assert!(close(k.bpfi, 9.794), "BPFI {}", k.bpfi);
        assert!(close(k.two_bsf, 6.414), "2BSF {}", k.two_bsf);
        // NU 2214 EG15 has the same roller set (same factors in the catalogue).
        let g2 = preset("NU2214EG15")
            .unwrap()
            .geometry_with_clearance_m(0.0)
            .unwrap();
        assert_eq!(KinematicFactors::from_geometry(&g2), k);
    }

    /// Pure rolling: the spin satisfies both no-slip conditions of docs/model.md §5, for any
    /// combination of ring speeds (checks the cage and spin formulas against each other).
    #[test]
    fn pure_rolling_has_zero_slip_at_both_contacts() {
        let g = nu214();
        let (ri, ro, rr) = (
            g.inner_race_radius_m(),
            g.outer_race_radius_m(),
            0.5 * g.roller_diameter_m,
        );
        for &(wi, wo) in &[(100.0, 0.0), (0.0, 80.0), (120.0, -30.0), (50.0, 50.0)] {
            let wc = cage_speed_rad_s(&g, wi, wo);
            let th = roller_spin_rad_s(&g, wi, wo);
            let dvi = (wi - wc) * ri - th * rr;
            let dvo = (wc - wo) * ro - th * rr;
            assert!(dvi.abs() < 1e-9 * (1.0 + wi.abs()), "ΔVi {dvi}");
            assert!(dvo.abs() < 1e-9 * (1.0 + wi.abs()), "ΔVo {dvo}");
        }
    }

    /// Outer ring rotating, inner fixed: FTF = f_o(1 + γ)/2 and the pass frequencies follow
    /// the relative speed (docs/bearing.md §4.4).
    #[test]
    fn outer_ring_rotation() {
        let g = nu214();
        let gamma = g.gamma();
        let f = BearingFrequencies::new(&g, 0.0, 10.0);
        assert!((f.cage_hz - 5.0 * (1.0 + gamma)).abs() < 1e-12);
        assert!((f.bpfo_hz - 17.0 * 5.0 * (1.0 - gamma)).abs() < 1e-9);
        assert!((f.bpfi_hz - 17.0 * 5.0 * (1.0 + gamma)).abs() < 1e-9);
        let k = KinematicFactors::from_geometry(&g);
        assert!((f.bsf_hz - 10.0 * k.bsf).abs() < 1e-9);
        // Both rings at the same speed: no relative motion, no passes.
        let s = BearingFrequencies::new(&g, 7.0, 7.0);
        assert!((s.cage_hz - 7.0).abs() < 1e-12 && s.bpfo_hz < 1e-12 && s.bsf_hz < 1e-12);
    }
}

//! Nonlinear Hertz wheel–rail normal contact, P = (δZ/G)^(3/2) for δZ > 0, else 0.
//!
//! G from the tread formulas used in Zhai's model (docs/dynamics.md §2.3 [C]), R in m:
//! conical tread G = 4.57·R^(−0.149)·10⁻⁸, worn (LM) tread G = 3.86·R^(−0.115)·10⁻⁸, m/N^(2/3).

use serde::{Deserialize, Serialize};

/// Wheel tread type, which selects the Hertz contact constant formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Tread {
    /// Conical tread: G = 4.57·R^(−0.149)·10⁻⁸ m/N^(2/3).
    Conical,
    /// Worn (LM-type) tread: G = 3.86·R^(−0.115)·10⁻⁸ m/N^(2/3).
    Worn,
}

impl Tread {
    /// Hertz contact constant G, m/N^(2/3), for wheel radius `radius_m` (m).
    pub fn contact_constant(self, radius_m: f64) -> f64 {
        match self {
            Tread::Conical => 4.57e-8 * radius_m.powf(-0.149),
            Tread::Worn => 3.86e-8 * radius_m.powf(-0.115),
        }
    }
}

/// Hertz normal contact with a given constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Contact constant G, m/N^(2/3).
    pub g_m_n23: f64,
}

impl HertzContact {
    /// Normal force P (N) for compression `delta_m` (m, positive = overlap); 0 without contact.
    #[inline]
    pub fn force(&self, delta_m: f64) -> f64 {
        if delta_m > 0.0 {
            let r = delta_m / self.g_m_n23;
            r * r.sqrt()
        } else {
            0.0
        }
    }

    /// Compression (m) that carries the force `force_n` (N): δ = G·P^(2/3).
    pub fn compression(&self, force_n: f64) -> f64 {
        self.g_m_n23 * force_n.max(0.0).powf(2.0 / 3.0)
    }

    /// Linearised stiffness dP/dδ at the force `force_n`, N/m: 1.5·P^(1/3)/G.
    pub fn stiffness(&self, force_n: f64) -> f64 {
        1.5 * force_n.max(0.0).cbrt() / self.g_m_n23
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/validation.md "Wheel–rail contact": δ0 = G·P0^(2/3) = 0.10 mm for 122.6 kN, R = 0.625 m,
    /// worn tread; docs/dynamics.md §2.3 table (worn 0.101 mm, k_H 1.83e9; conical 0.121 mm, 1.52e9).
    #[test]
    fn hertz_static_compression() {
        let worn = HertzContact {
            g_m_n23: Tread::Worn.contact_constant(0.625),
        };
        assert!((worn.g_m_n23 - 4.074e-8).abs() < 0.002e-8);
        let d = worn.compression(122.6e3);
        assert!((d - 0.101e-3).abs() < 0.001e-3, "{d}");
        assert!((worn.force(d) - 122.6e3).abs() < 1e-6 * 122.6e3);
        assert!((worn.stiffness(122.6e3) / 1.83e9 - 1.0).abs() < 0.01);
        let conical = HertzContact {
            g_m_n23: Tread::Conical.contact_constant(0.625),
        };
        assert!((conical.compression(122.6e3) - 0.121e-3).abs() < 0.001e-3);
        assert!((conical.stiffness(122.6e3) / 1.52e9 - 1.0).abs() < 0.01);
        assert_eq!(conical.force(-1e-6), 0.0);
    }
}

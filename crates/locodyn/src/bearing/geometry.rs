//! Internal geometry of a radial cylindrical roller bearing.

/// Internal geometry of a radial cylindrical roller bearing (NU/NJ type), SI units.
///
/// Shared by the ratings ([`crate::bearing`]), the life methods ([`crate::life`]) and the
/// roller dynamics model.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingGeometry {
    /// Number of rollers per row, Z.
    pub roller_count: usize,
    /// Number of roller rows, i.
    pub rows: usize,
    /// Roller diameter D_we, m.
    pub roller_diameter_m: f64,
    /// Effective roller contact length L_we, m.
    pub effective_length_m: f64,
    /// Overall roller length L_w, m (for the roller mass).
    pub roller_length_m: f64,
    /// Pitch diameter of the roller set D_pw, m.
    pub pitch_diameter_m: f64,
    /// Nominal contact angle α, rad (0 for NU/NJ/N).
    pub contact_angle_rad: f64,
    /// Diametral radial operating clearance e, m.
    pub diametral_clearance_m: f64,
}

impl BearingGeometry {
    /// γ = D_we·cos α / D_pw, dimensionless.
    pub fn gamma(&self) -> f64 {
        self.roller_diameter_m * self.contact_angle_rad.cos() / self.pitch_diameter_m
    }

    /// Inner raceway radius R_i = (D_pw − D_we)/2, m.
    pub fn inner_race_radius_m(&self) -> f64 {
        0.5 * (self.pitch_diameter_m - self.roller_diameter_m)
    }

    /// Outer raceway radius R_o = (D_pw + D_we)/2, m.
    pub fn outer_race_radius_m(&self) -> f64 {
        0.5 * (self.pitch_diameter_m + self.roller_diameter_m)
    }
}

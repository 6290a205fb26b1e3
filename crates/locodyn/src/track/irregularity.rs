//! Track irregularity (temporary minimal profile; replaced by the full module).

/// A sampled vertical profile, elevation positive downward, m.
#[derive(Debug, Clone)]
pub struct IrregularityProfile {
    spacing_m: f64,
    values: Vec<f64>,
}

impl IrregularityProfile {
    /// Elevation at `x_m`, m (linear interpolation; 0 outside).
    pub fn elevation_at(&self, x_m: f64) -> f64 {
        let s = x_m / self.spacing_m;
        if s < 0.0 {
            return 0.0;
        }
        let i = s as usize;
        if i + 1 >= self.values.len() {
            return 0.0;
        }
        let f = s - i as f64;
        self.values[i] * (1.0 - f) + self.values[i + 1] * f
    }
}

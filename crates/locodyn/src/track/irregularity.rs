//! Track irregularity (temporary minimal profile; replaced by the full module).

/// A sampled vertical profile, elevation positive downward, m.
#[derive(Debug, Clone)]
pub struct IrregularityProfile {
    spacing_m: f64,
    values: Vec<f64>,
}

impl IrregularityProfile {
    /// Profile from measured points (position m, elevation m), resampled at 0.05 m.
    pub fn from_points(points: &[(f64, f64)], key: &str) -> crate::Result<Self> {
        if points.len() < 2 {
            return Err(crate::Error::invalid(
                key,
                points.len(),
                "allowed: at least 2 points",
            ));
        }
        let spacing_m = 0.05;
        let end = points[points.len() - 1].0;
        let n = (end / spacing_m) as usize + 1;
        let mut values = Vec::with_capacity(n);
        let mut k = 0;
        for i in 0..n {
            let x = i as f64 * spacing_m;
            while k + 2 < points.len() && points[k + 1].0 < x {
                k += 1;
            }
            let (x0, z0) = points[k];
            let (x1, z1) = points[k + 1];
            let f = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
            values.push(z0 + f * (z1 - z0));
        }
        Ok(IrregularityProfile { spacing_m, values })
    }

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

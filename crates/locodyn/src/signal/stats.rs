//! Statistics of samples: running (streaming) statistics, mean and RMS helpers, and the normal
//! and chi-square quantiles used for spectral confidence bands.

/// Streaming count, mean, variance, RMS, minimum and maximum of a signal.
///
/// Welford's update (Welford 1962, Technometrics 4:419) keeps the mean and the sum of squared
/// deviations `M2`, so the variance does not suffer the cancellation of `Σx² − n·mean²` when the
/// mean is large (a 120 kN wheel load with 1 kN fluctuations). [`push`](Self::push) is
/// allocation-free and branch-light: an observer in the time loop. Values are in the unit of the
/// signal. A NaN pushed propagates into mean, variance and RMS (it is not skipped silently).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunningStats {
    count: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
}

impl Default for RunningStats {
    fn default() -> Self {
        Self::new()
    }
}

impl RunningStats {
    /// No samples yet.
    pub const fn new() -> Self {
        RunningStats {
            count: 0,
            mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Adds one sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    /// Combines the statistics of two disjoint sample sets (Chan, Golub & LeVeque 1979 pairwise
    /// update), e.g. per-thread or per-chunk statistics.
    pub fn merge(&mut self, other: &RunningStats) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let (na, nb) = (self.count as f64, other.count as f64);
        let n = na + nb;
        let delta = other.mean - self.mean;
        self.mean += delta * nb / n;
        self.m2 += other.m2 + delta * delta * na * nb / n;
        self.count += other.count;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Arithmetic mean (NaN if empty).
    pub fn mean(&self) -> f64 {
        if self.count == 0 { f64::NAN } else { self.mean }
    }

    /// Population variance `Σ(x − mean)²/n` (NaN if empty). Unit²: the signal's squared.
    pub fn variance(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.m2 / self.count as f64
        }
    }

    /// Population standard deviation `√(Σ(x − mean)²/n)`: the RMS of the fluctuation about the
    /// mean (NaN if empty).
    pub fn std(&self) -> f64 {
        self.variance().sqrt()
    }

    /// Sample (Bessel-corrected) standard deviation `√(Σ(x − mean)²/(n − 1))` (NaN if n < 2).
    pub fn sample_std(&self) -> f64 {
        if self.count < 2 {
            f64::NAN
        } else {
            (self.m2 / (self.count - 1) as f64).sqrt()
        }
    }

    /// Root mean square `√(Σx²/n) = √(variance + mean²)` (NaN if empty).
    pub fn rms(&self) -> f64 {
        (self.variance() + self.mean() * self.mean()).sqrt()
    }

    /// Smallest sample (NaN if empty).
    pub fn min(&self) -> f64 {
        if self.count == 0 { f64::NAN } else { self.min }
    }

    /// Largest sample (NaN if empty).
    pub fn max(&self) -> f64 {
        if self.count == 0 { f64::NAN } else { self.max }
    }

    /// Statistics of a whole slice.
    pub fn from_slice(x: &[f64]) -> Self {
        let mut s = Self::new();
        for &v in x {
            s.push(v);
        }
        s
    }
}

/// Arithmetic mean of `x` (NaN if empty), in the unit of `x`.
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        f64::NAN
    } else {
        x.iter().sum::<f64>() / x.len() as f64
    }
}

/// Root mean square `√(Σx²/n)` of `x` (NaN if empty), in the unit of `x`.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        f64::NAN
    } else {
        (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
    }
}

/// Quantile `z` of the standard normal distribution, `P(Z ≤ z) = p`, for `0 < p < 1` (NaN
/// outside). Abramowitz & Stegun (1964) 26.2.23, absolute error below 4.5·10⁻⁴.
pub fn normal_quantile(p: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return f64::NAN;
    }
    let upper = |q: f64| {
        // z with upper-tail probability q ≤ 0.5
        let t = (-2.0 * q.ln()).sqrt();
        t - (2.515517 + 0.802853 * t + 0.010328 * t * t)
            / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t)
    };
    if p < 0.5 { -upper(p) } else { upper(1.0 - p) }
}

/// Quantile of the chi-square distribution with `dof` degrees of freedom (real, > 0),
/// `P(χ² ≤ x) = p`, by the Wilson–Hilferty (1931) cube-root normal approximation
/// `ν·(1 − 2/(9ν) + z_p·√(2/(9ν)))³`; within about 1 % for ν ≥ 10 in the 2.5–97.5 % range.
/// NaN for invalid arguments.
pub fn chi_square_quantile(dof: f64, p: f64) -> f64 {
    if dof.is_nan() || dof <= 0.0 {
        return f64::NAN;
    }
    let c = 2.0 / (9.0 * dof);
    let base = 1.0 - c + normal_quantile(p) * c.sqrt();
    dof * base.max(0.0).powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed forms for x_i = i, i = 1..n: mean (n+1)/2, population variance (n² − 1)/12,
    /// mean square (n+1)(2n+1)/6.
    #[test]
    fn arithmetic_sequence_closed_form() {
        let n = 1001_u64;
        let x: Vec<f64> = (1..=n).map(|i| i as f64).collect();
        let s = RunningStats::from_slice(&x);
        let nf = n as f64;
        assert_eq!(s.count(), n);
        assert!((s.mean() - (nf + 1.0) / 2.0).abs() < 1e-12);
        assert!((s.variance() - (nf * nf - 1.0) / 12.0).abs() < 1e-9);
        assert!((s.sample_std() - (nf * (nf + 1.0) / 12.0).sqrt()).abs() < 1e-9);
        let exact_rms = ((nf + 1.0) * (2.0 * nf + 1.0) / 6.0).sqrt();
        assert!((s.rms() - exact_rms).abs() < 1e-9);
        assert!((rms(&x) - exact_rms).abs() < 1e-9);
        assert!((mean(&x) - s.mean()).abs() < 1e-12);
        assert_eq!((s.min(), s.max()), (1.0, nf));
    }

    /// Sine over whole periods: mean 0, RMS A/√2, extrema ±A; with a large offset the Welford
    /// variance stays exact where Σx² − n·mean² would lose digits.
    #[test]
    fn sine_with_large_offset() {
        let (n, a, offset) = (10_000, 1.0, 1.0e9);
        let mut s = RunningStats::new();
        for i in 0..n {
            s.push(offset + a * (std::f64::consts::TAU * i as f64 / 100.0).sin());
        }
        assert!((s.std() - a / 2f64.sqrt()).abs() < 1e-6);
        assert!((s.mean() - offset).abs() < 1e-6);
        assert!((s.max() - offset - a).abs() < 1e-6);
    }

    #[test]
    fn merge_equals_single_pass() {
        let x: Vec<f64> = (0..500)
            .map(|i| ((i * 37) % 101) as f64 * 0.3 - 7.0)
            .collect();
        let whole = RunningStats::from_slice(&x);
        let mut a = RunningStats::from_slice(&x[..123]);
        a.merge(&RunningStats::from_slice(&x[123..]));
        assert_eq!(a.count(), whole.count());
        assert!((a.mean() - whole.mean()).abs() < 1e-12);
        assert!((a.variance() - whole.variance()).abs() < 1e-10);
        assert_eq!((a.min(), a.max()), (whole.min(), whole.max()));
        let mut e = RunningStats::new();
        e.merge(&whole);
        assert_eq!(e, whole);
    }

    #[test]
    fn empty_is_nan_not_zero() {
        let s = RunningStats::new();
        assert!(s.is_empty());
        assert!(s.mean().is_nan() && s.rms().is_nan() && s.min().is_nan());
        assert!(rms(&[]).is_nan() && mean(&[]).is_nan());
    }

    /// Normal quantiles 1.959964 (97.5 %), 1.644854 (95 %), 2.326348 (99 %) and chi-square
    /// quantiles from the NIST/SEMATECH e-Handbook of Statistical Methods, table 1.3.6.7.4:
    /// ν = 10: 3.247 (2.5 %), 20.483 (97.5 %); ν = 100: 74.222 (2.5 %), 129.561 (97.5 %).
    #[test]
    fn quantiles_against_tables() {
        for (p, z) in [(0.975, 1.959964), (0.95, 1.644854), (0.99, 2.326348)] {
            assert!((normal_quantile(p) - z).abs() < 4.5e-4);
            assert!((normal_quantile(1.0 - p) + z).abs() < 4.5e-4);
        }
        assert!(normal_quantile(0.5).abs() < 4.5e-4);
        for (nu, p, x) in [
            (10.0, 0.025, 3.247),
            (10.0, 0.975, 20.483),
            (100.0, 0.025, 74.222),
            (100.0, 0.975, 129.561),
        ] {
            let q = chi_square_quantile(nu, p);
            assert!((q - x).abs() < 0.01 * x, "ν = {nu}, p = {p}: {q} vs {x}");
        }
        assert!(chi_square_quantile(0.0, 0.5).is_nan());
        assert!(normal_quantile(1.0).is_nan());
    }
}

//! Welch power spectral density (one-sided density, SciPy's `scaling="density"` convention).
//!
//! The sample is cut into segments of `nperseg` samples overlapping by `noverlap` (default 50 %);
//! each segment has its mean removed (SciPy's `detrend="constant"`, optional here), is windowed
//! (periodic Hann by default) and transformed; the periodograms
//! `P[k] = c_k·|X[k]|²/(fs·Σw²)`, `c_k = 2` except at DC and (even `nperseg`) Nyquist where
//! `c_k = 1`, are averaged over the segments. A trailing part shorter than one step is not used,
//! as in SciPy.
//!
//! Units: the square of the signal's unit per unit of frequency, e.g. N²/Hz for a force sampled in
//! Hz, or m²/(cycle/m) for an elevation sampled per metre (divide by 2π for m²/(rad/m)).
//! `Σ P[k]·Δf` equals the mean over the segments of `Σ(w·x)²/Σw²`, i.e. the variance of a
//! stationary signal (Parseval; the window's noise bandwidth is accounted for by `Σw²`).
//!
//! Statistics: a PSD estimate at one frequency is distributed approximately as `S·χ²_ν/ν` with the
//! equivalent degrees of freedom ν of Welch's method with overlapping windows (Percival & Walden
//! 1993, *Spectral Analysis for Physical Applications*, eq. 292b), which
//! [`Psd::confidence_factors`] turns into a confidence band.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};

use super::spectrum::Window;
use super::stats::chi_square_quantile;
use super::{check_finite, check_sample_rate};
use crate::{Error, Result};

/// Options of [`welch`], with SciPy's names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WelchOptions {
    /// Samples per segment (≥ 2). Sets the resolution `fs/nperseg`.
    pub nperseg: usize,
    /// Samples shared by consecutive segments (< `nperseg`). Default `nperseg/2`.
    pub noverlap: usize,
    /// Window of each segment. Default Hann.
    pub window: Window,
    /// Remove each segment's mean before windowing (SciPy `detrend="constant"`). Default true.
    pub remove_mean: bool,
}

impl WelchOptions {
    /// `nperseg` samples per segment, 50 % overlap, Hann window, mean removed per segment.
    pub fn new(nperseg: usize) -> Self {
        WelchOptions {
            nperseg,
            noverlap: nperseg / 2,
            window: Window::Hann,
            remove_mean: true,
        }
    }
}

/// A one-sided power spectral density estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Bin frequencies `k·fs/nperseg`, k = 0 … nperseg/2 (Hz, or 1/m).
    pub frequency: Vec<f64>,
    /// One-sided density at each bin (signal unit² per Hz, or per 1/m).
    pub density: Vec<f64>,
    /// Number of segments averaged.
    pub segments: usize,
    /// Equivalent degrees of freedom ν of each bin's estimate (Percival & Walden eq. 292b).
    pub degrees_of_freedom: f64,
}

impl Psd {
    /// Bin spacing (Hz, or 1/m).
    pub fn resolution(&self) -> f64 {
        if self.frequency.len() > 1 {
            self.frequency[1] - self.frequency[0]
        } else {
            0.0
        }
    }

    /// `Σ P[k]·Δf` over all bins: the variance of the (detrended) signal, in signal unit².
    pub fn integral(&self) -> f64 {
        self.density.iter().sum::<f64>() * self.resolution()
    }

    /// `Σ P[k]·Δf` over the bins with `low ≤ f ≤ high`: the power in that band (signal unit²).
    pub fn band_integral(&self, low: f64, high: f64) -> f64 {
        self.frequency
            .iter()
            .zip(&self.density)
            .filter(|(f, _)| **f >= low && **f <= high)
            .map(|(_, p)| p)
            .sum::<f64>()
            * self.resolution()
    }

    /// Factors `(lower, upper)` such that the estimate lies within `[lower·S, upper·S]` of the
    /// true density `S` with probability `level` (two-sided, e.g. 0.95): `χ²_ν(α/2)/ν` and
    /// `χ²_ν(1 − α/2)/ν` (Wilson–Hilferty quantiles). Approximate at DC and Nyquist, which have
    /// half the degrees of freedom.
    pub fn confidence_factors(&self, level: f64) -> Result<(f64, f64)> {
        if !(level > 0.0 && level < 1.0) {
            return Err(Error::invalid(
                "confidence_level",
                level,
                "must lie strictly between 0 and 1 (e.g. 0.95)",
            ));
        }
        let nu = self.degrees_of_freedom;
        let alpha = 1.0 - level;
        Ok((
            chi_square_quantile(nu, 0.5 * alpha) / nu,
            chi_square_quantile(nu, 1.0 - 0.5 * alpha) / nu,
        ))
    }
}

impl WelchOptions {
    /// Checks `nperseg ≥ 2` and `noverlap < nperseg` (both estimators, batch and streaming).
    pub fn validate(&self) -> Result<()> {
        if self.nperseg < 2 {
            return Err(Error::invalid(
                "nperseg",
                self.nperseg,
                "must be at least 2 samples",
            ));
        }
        if self.noverlap >= self.nperseg {
            return Err(Error::invalid(
                "noverlap",
                self.noverlap,
                format!(
                    "must be below nperseg = {} samples (50 % overlap is nperseg/2)",
                    self.nperseg
                ),
            ));
        }
        Ok(())
    }
}

/// A planned Welch estimator for one sample rate and segment length: plan, window and buffers
/// are made once, so [`Welch::process`] does not allocate.
pub struct Welch {
    fft: Arc<dyn RealToComplex<f64>>,
    options: WelchOptions,
    sample_rate: f64,
    window: Vec<f64>,
    /// `1/(fs·Σw²)`, 1/Hz.
    scale: f64,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch")
            .field("options", &self.options)
            .field("sample_rate", &self.sample_rate)
            .finish()
    }
}

impl Welch {
    /// Plans the estimator; checks `nperseg ≥ 2`, `noverlap < nperseg` and the sample rate.
    pub fn new(sample_rate: f64, options: WelchOptions) -> Result<Self> {
        check_sample_rate(sample_rate)?;
        options.validate()?;
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(options.nperseg);
        let window = options.window.coefficients(options.nperseg);
        let energy: f64 = window.iter().map(|w| w * w).sum();
        Ok(Welch {
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            options,
            sample_rate,
            window,
            scale: 1.0 / (sample_rate * energy),
        })
    }

    /// Number of one-sided bins, `nperseg/2 + 1`.
    pub fn bins(&self) -> usize {
        self.options.nperseg / 2 + 1
    }

    /// Bin spacing `fs/nperseg` (Hz, or 1/m).
    pub fn resolution(&self) -> f64 {
        self.sample_rate / self.options.nperseg as f64
    }

    /// Bin frequencies (Hz, or 1/m).
    pub fn frequencies(&self) -> Vec<f64> {
        let df = self.resolution();
        (0..self.bins()).map(|k| k as f64 * df).collect()
    }

    /// Number of segments a sample of `n` values gives (0 if `n < nperseg`).
    pub fn segments_for(&self, n: usize) -> usize {
        let WelchOptions {
            nperseg, noverlap, ..
        } = self.options;
        if n < nperseg {
            0
        } else {
            (n - nperseg) / (nperseg - noverlap) + 1
        }
    }

    /// Equivalent degrees of freedom of an average of `segments` overlapping windowed
    /// periodograms, ν = 2K / (1 + 2·Σ_{m=1}^{K−1} (1 − m/K)·ρ(m)²) with
    /// `ρ(m) = Σ w[t]·w[t + m·step] / Σ w²` (Percival & Walden 1993, eq. 292b).
    pub fn degrees_of_freedom(&self, segments: usize) -> f64 {
        if segments == 0 {
            return 0.0;
        }
        let step = self.options.nperseg - self.options.noverlap;
        let energy: f64 = self.window.iter().map(|w| w * w).sum();
        let k = segments as f64;
        let mut sum = 0.0;
        for m in 1..segments {
            let shift = m * step;
            if shift >= self.window.len() {
                break;
            }
            let rho: f64 = self.window[..self.window.len() - shift]
                .iter()
                .zip(&self.window[shift..])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / energy;
            sum += (1.0 - m as f64 / k) * rho * rho;
        }
        2.0 * k / (1.0 + 2.0 * sum)
    }

    /// Estimates the PSD of `x` into `density` (length [`bins`](Self::bins)); returns the number
    /// of segments averaged. Allocation-free.
    pub fn process(&mut self, x: &[f64], density: &mut [f64]) -> Result<usize> {
        let WelchOptions {
            nperseg,
            noverlap,
            remove_mean,
            ..
        } = self.options;
        if density.len() != self.bins() {
            return Err(Error::invalid(
                "density",
                format!("{} bins", density.len()),
                format!("the plan gives {} bins", self.bins()),
            ));
        }
        let segments = self.segments_for(x.len());
        if segments == 0 {
            return Err(Error::invalid(
                "nperseg",
                nperseg,
                format!(
                    "must not exceed the number of samples ({}); shorten the segment",
                    x.len()
                ),
            ));
        }
        check_finite("signal", x)?;
        density.fill(0.0);
        let step = nperseg - noverlap;
        for s in 0..segments {
            let seg = &x[s * step..s * step + nperseg];
            let offset = if remove_mean {
                seg.iter().sum::<f64>() / nperseg as f64
            } else {
                0.0
            };
            for ((dst, &v), &w) in self.input.iter_mut().zip(seg).zip(&self.window) {
                *dst = (v - offset) * w;
            }
            self.fft
                .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
                .map_err(|e| Error::invalid("nperseg", nperseg, e.to_string()))?;
            for (d, c) in density.iter_mut().zip(&self.output) {
                *d += c.norm_sqr();
            }
        }
        let last = self.bins() - 1;
        let base = self.scale / segments as f64;
        for (k, d) in density.iter_mut().enumerate() {
            let edge = k == 0 || (nperseg.is_multiple_of(2) && k == last);
            *d *= if edge { base } else { 2.0 * base };
        }
        Ok(segments)
    }
}

/// Welch PSD of `x` sampled at `sample_rate` (Hz, or samples per metre). Plans on every call;
/// use [`Welch`] for repeated estimates.
pub fn welch(x: &[f64], sample_rate: f64, options: &WelchOptions) -> Result<Psd> {
    let mut plan = Welch::new(sample_rate, *options)?;
    let mut density = vec![0.0; plan.bins()];
    let segments = plan.process(x, &mut density)?;
    Ok(Psd {
        frequency: plan.frequencies(),
        density,
        segments,
        degrees_of_freedom: plan.degrees_of_freedom(segments),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::TAU;

    /// Uniform white noise on [−h, h): variance h²/3, flat one-sided density 2σ²/fs.
    fn uniform_noise(n: usize, half_width: f64, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| half_width * (2.0 * rng.random::<f64>() - 1.0))
            .collect()
    }

    /// Parseval per segment: Σ P·Δf equals the mean over segments of Σ(w·x)²/Σw² exactly.
    #[test]
    fn parseval_identity_per_segment() {
        let x = uniform_noise(10_000, 1.0, 7);
        let opts = WelchOptions::new(512);
        let psd = welch(&x, 250.0, &opts).unwrap();
        let w = Window::Hann.coefficients(512);
        let energy: f64 = w.iter().map(|v| v * v).sum();
        let step = 256;
        let mut expect = 0.0;
        for s in 0..psd.segments {
            let seg = &x[s * step..s * step + 512];
            let m = seg.iter().sum::<f64>() / 512.0;
            expect += seg
                .iter()
                .zip(&w)
                .map(|(v, w)| ((v - m) * w).powi(2))
                .sum::<f64>()
                / energy;
        }
        expect /= psd.segments as f64;
        assert_eq!(psd.segments, (10_000 - 512) / 256 + 1);
        assert!((psd.integral() - expect).abs() < 1e-12 * expect);
    }

    /// White noise: the PSD integrates to the variance (h²/3 for uniform noise) and is flat at
    /// 2σ²/fs; the per-bin spread matches the equivalent degrees of freedom: about 95 % of the
    /// bins fall inside the 95 % band.
    #[test]
    fn white_noise_integrates_to_its_variance() {
        let fs = 1000.0;
        let x = uniform_noise(1 << 20, 0.5, 11);
        let variance = 0.25 / 3.0;
        let psd = welch(&x, fs, &WelchOptions::new(2048)).unwrap();
        let rel = (psd.integral() - variance).abs() / variance;
        assert!(rel < 0.01, "integral {} vs {variance}", psd.integral());
        let level = 2.0 * variance / fs;
        let (lo, hi) = psd.confidence_factors(0.95).unwrap();
        let inner = &psd.density[1..psd.density.len() - 1];
        let inside = inner
            .iter()
            .filter(|p| **p >= lo * level && **p <= hi * level)
            .count() as f64
            / inner.len() as f64;
        assert!((0.92..=0.98).contains(&inside), "coverage {inside}");
    }

    /// A sine of amplitude A carries power A²/2: the PSD summed over its main lobe, times Δf,
    /// gives A²/2 (on-bin and off-bin).
    #[test]
    fn sine_power() {
        let (fs, n, a) = (512.0, 1 << 16, 3.0);
        for f in [64.0, 64.37] {
            let x: Vec<f64> = (0..n)
                .map(|i| a * (TAU * f * i as f64 / fs).sin())
                .collect();
            let psd = welch(&x, fs, &WelchOptions::new(1024)).unwrap();
            let df = psd.resolution();
            let power = psd.band_integral(f - 4.0 * df, f + 4.0 * df);
            assert!(
                (power - a * a / 2.0).abs() < 1e-3 * a * a / 2.0,
                "f = {f}: {power}"
            );
            assert!((psd.integral() - a * a / 2.0).abs() < 1e-3 * a * a / 2.0);
        }
    }

    /// Hann at 50 % overlap: over the N/2 shared samples Σ sin²·cos² = N/16, and Σ sin⁴ = 3N/8,
    /// so ρ(1) = 1/6 exactly and ρ(m ≥ 2) = 0: ν = 2K/(1 + (1/18)(1 − 1/K)) ≈ 1.89·K, the value
    /// Welch (1967) and Percival & Walden (1993) §6.17 give for this window and overlap.
    #[test]
    fn degrees_of_freedom_hann_half_overlap() {
        let plan = Welch::new(1.0, WelchOptions::new(256)).unwrap();
        for k in [1_usize, 2, 10, 100] {
            let kf = k as f64;
            let expect = 2.0 * kf / (1.0 + (1.0 - 1.0 / kf) / 18.0);
            assert!((plan.degrees_of_freedom(k) - expect).abs() < 1e-9 * expect);
        }
        // No overlap: independent segments, ν = 2K.
        let mut opts = WelchOptions::new(256);
        opts.noverlap = 0;
        let plan = Welch::new(1.0, opts).unwrap();
        assert!((plan.degrees_of_freedom(10) - 20.0).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_options() {
        let x = vec![0.0; 100];
        assert!(welch(&x, 1.0, &WelchOptions::new(1)).is_err());
        assert!(welch(&x, 1.0, &WelchOptions::new(128)).is_err());
        let mut o = WelchOptions::new(16);
        o.noverlap = 16;
        assert!(welch(&x, 1.0, &o).is_err());
        assert!(welch(&x, -1.0, &WelchOptions::new(16)).is_err());
        let psd = welch(&x, 1.0, &WelchOptions::new(16)).unwrap();
        assert!(psd.confidence_factors(1.0).is_err());
    }
}

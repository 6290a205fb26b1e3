//! One-sided amplitude spectrum of a real sample, windows, and peak finding.
//!
//! Scaling: `A[k] = c_k·|X[k]|/Σw`, with `X` the DFT of the windowed sample, `c_k = 2` for the
//! bins strictly between DC and Nyquist and `c_k = 1` at DC and (even length) Nyquist. A sine
//! `A·sin(2π f t)` whose frequency falls on a bin therefore shows `A` at that bin, whatever the
//! window (the division by `Σw` removes the window's coherent gain). Off-bin sines show less
//! (scalloping: down to 0.64·A rectangular, 0.85·A Hann); use [`find_peak_near`] to locate them.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};

use super::{check_finite, check_sample_rate};
use crate::{Error, Result};

/// Data window applied before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// No window (all ones): exact amplitude for on-bin sines, strong leakage otherwise.
    Rectangular,
    /// Periodic (DFT-even) Hann window `0.5 − 0.5·cos(2π·i/n)`, as SciPy's `get_window("hann")`.
    #[default]
    Hann,
}

impl Window {
    /// The `n` window coefficients (dimensionless).
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|i| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos())
                .collect(),
        }
    }
}

/// Options of [`amplitude_spectrum`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumOptions {
    /// Window applied to the whole sample. Default: Hann.
    pub window: Window,
    /// Subtract the sample mean before windowing, so a large static value (a wheel load) does
    /// not leak into the lowest bins. Default: false (the DC bin then shows the mean).
    pub remove_mean: bool,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        SpectrumOptions {
            window: Window::Hann,
            remove_mean: false,
        }
    }
}

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies `k·fs/n`, k = 0 … n/2: Hz for a time history (1/m for a spatial sample).
    pub frequency: Vec<f64>,
    /// Amplitude at each bin, in the unit of the signal (see the module documentation).
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Frequency spacing of the bins (Hz, or 1/m).
    pub fn resolution(&self) -> f64 {
        if self.frequency.len() > 1 {
            self.frequency[1] - self.frequency[0]
        } else {
            0.0
        }
    }

    /// The largest amplitude within `tolerance` of `target` (see [`find_peak_near`]).
    pub fn peak_near(&self, target: f64, tolerance: f64) -> Option<Peak> {
        find_peak_near(&self.frequency, &self.amplitude, target, tolerance)
    }
}

/// A planned amplitude spectrum for samples of one fixed length: plan, window and buffers are
/// made once, so [`AmplitudeSpectrum::process`] does not allocate.
pub struct AmplitudeSpectrum {
    fft: Arc<dyn RealToComplex<f64>>,
    window: Vec<f64>,
    window_sum: f64,
    remove_mean: bool,
    sample_rate: f64,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for AmplitudeSpectrum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AmplitudeSpectrum")
            .field("len", &self.window.len())
            .field("sample_rate", &self.sample_rate)
            .field("remove_mean", &self.remove_mean)
            .finish()
    }
}

impl AmplitudeSpectrum {
    /// Plans a spectrum of `len` samples at `sample_rate` (Hz, or samples per metre).
    /// `len` must be at least 2.
    pub fn new(len: usize, sample_rate: f64, options: SpectrumOptions) -> Result<Self> {
        check_sample_rate(sample_rate)?;
        if len < 2 {
            return Err(Error::invalid(
                "signal",
                format!("{len} samples"),
                "a spectrum needs at least 2 samples",
            ));
        }
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(len);
        let window = options.window.coefficients(len);
        let window_sum = window.iter().sum();
        Ok(AmplitudeSpectrum {
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            window,
            window_sum,
            remove_mean: options.remove_mean,
            sample_rate,
        })
    }

    /// Number of samples the plan takes.
    pub fn len(&self) -> usize {
        self.window.len()
    }

    /// Always false: a plan has at least 2 samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of one-sided bins, `len/2 + 1`.
    pub fn bins(&self) -> usize {
        self.len() / 2 + 1
    }

    /// Bin spacing `fs/len` (Hz, or 1/m).
    pub fn resolution(&self) -> f64 {
        self.sample_rate / self.len() as f64
    }

    /// Bin frequencies (Hz, or 1/m).
    pub fn frequencies(&self) -> Vec<f64> {
        let df = self.resolution();
        (0..self.bins()).map(|k| k as f64 * df).collect()
    }

    /// Computes the amplitudes of `x` (length [`len`](Self::len)) into `amplitude` (length
    /// [`bins`](Self::bins)), in the unit of `x`. Allocation-free.
    pub fn process(&mut self, x: &[f64], amplitude: &mut [f64]) -> Result<()> {
        let n = self.len();
        if x.len() != n || amplitude.len() != self.bins() {
            return Err(Error::invalid(
                "signal",
                format!("{} samples into {} bins", x.len(), amplitude.len()),
                format!("the plan takes {n} samples into {} bins", self.bins()),
            ));
        }
        check_finite("signal", x)?;
        let offset = if self.remove_mean {
            x.iter().sum::<f64>() / n as f64
        } else {
            0.0
        };
        for ((dst, &v), &w) in self.input.iter_mut().zip(x).zip(&self.window) {
            *dst = (v - offset) * w;
        }
        self.fft
            .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
            .map_err(|e| Error::invalid("signal", n, e.to_string()))?;
        let single = 1.0 / self.window_sum;
        for (k, (a, c)) in amplitude.iter_mut().zip(&self.output).enumerate() {
            let edge = k == 0 || (n.is_multiple_of(2) && k == n / 2);
            // √(re² + im²): hypot's overflow guard is not needed here and costs 5×.
            *a = c.norm_sqr().sqrt() * if edge { single } else { 2.0 * single };
        }
        Ok(())
    }
}

/// One-sided amplitude spectrum of `x` sampled at `sample_rate` (Hz, or samples per metre).
/// Plans a new FFT on every call; use [`AmplitudeSpectrum`] for repeated spectra of one length.
pub fn amplitude_spectrum(
    x: &[f64],
    sample_rate: f64,
    options: SpectrumOptions,
) -> Result<Spectrum> {
    let mut plan = AmplitudeSpectrum::new(x.len(), sample_rate, options)?;
    let mut amplitude = vec![0.0; plan.bins()];
    plan.process(x, &mut amplitude)?;
    Ok(Spectrum {
        frequency: plan.frequencies(),
        amplitude,
    })
}

/// A spectral peak found by [`find_peak_near`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Index of the largest bin in the search range.
    pub index: usize,
    /// Frequency of that bin (Hz, or 1/m).
    pub frequency: f64,
    /// Value at that bin (the unit of the spectrum searched).
    pub value: f64,
    /// Peak frequency refined by a parabola through the bin and its two neighbours (Hz, or
    /// 1/m); equal to `frequency` when the bin is not a local maximum or lies at an end.
    pub interpolated_frequency: f64,
    /// True when the bin is larger than both neighbours: a genuine line, not the flank of a
    /// line outside the search range.
    pub local_maximum: bool,
}

/// Finds the largest value among the bins with `|frequency − target| ≤ tolerance`.
///
/// Used to locate the wheel rotation frequency fw and the mesh frequency fm in a spectrum: pass
/// the expected value as `target` and about one to two bin spacings as `tolerance`, since a line
/// between two bins appears in either. Returns `None` when no bin lies in the range, the slices
/// differ in length or `target`/`tolerance` are not finite.
pub fn find_peak_near(
    frequency: &[f64],
    values: &[f64],
    target: f64,
    tolerance: f64,
) -> Option<Peak> {
    if frequency.len() != values.len()
        || !target.is_finite()
        || tolerance.is_nan()
        || tolerance < 0.0
    {
        return None;
    }
    let mut best: Option<usize> = None;
    for (i, (&f, &v)) in frequency.iter().zip(values).enumerate() {
        if (f - target).abs() <= tolerance && v.is_finite() && best.is_none_or(|b| v > values[b]) {
            best = Some(i);
        }
    }
    let i = best?;
    let mut peak = Peak {
        index: i,
        frequency: frequency[i],
        value: values[i],
        interpolated_frequency: frequency[i],
        local_maximum: false,
    };
    if i > 0 && i + 1 < values.len() {
        let (a, b, c) = (values[i - 1], values[i], values[i + 1]);
        if b > a && b > c {
            peak.local_maximum = true;
            let curvature = a - 2.0 * b + c;
            if curvature < 0.0 {
                let delta = (0.5 * (a - c) / curvature).clamp(-0.5, 0.5);
                let df = if delta >= 0.0 {
                    frequency[i + 1] - frequency[i]
                } else {
                    frequency[i] - frequency[i - 1]
                };
                peak.interpolated_frequency = frequency[i] + delta * df;
            }
        }
    }
    Some(peak)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn sine(n: usize, fs: f64, f: f64, a: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (TAU * f * i as f64 / fs + phase).sin())
            .collect()
    }

    /// Closed form: a sine of amplitude A on bin k shows exactly A at bin k (both windows), and
    /// nothing elsewhere with the rectangular window.
    #[test]
    fn on_bin_sine_shows_its_amplitude_and_frequency() {
        let (n, fs) = (1000, 200.0);
        let f = 37.0 * fs / n as f64; // bin 37: 7.4 Hz
        let x = sine(n, fs, f, 2.5, 0.3);
        for window in [Window::Rectangular, Window::Hann] {
            let s = amplitude_spectrum(
                &x,
                fs,
                SpectrumOptions {
                    window,
                    remove_mean: false,
                },
            )
            .unwrap();
            assert_eq!(s.frequency.len(), n / 2 + 1);
            assert!((s.resolution() - 0.2).abs() < 1e-12);
            let p = s.peak_near(7.4, 0.2).unwrap();
            assert_eq!(p.index, 37);
            assert!((p.frequency - 7.4).abs() < 1e-12);
            assert!((p.value - 2.5).abs() < 1e-9, "{window:?}: {}", p.value);
            assert!(p.local_maximum);
            assert!((p.interpolated_frequency - 7.4).abs() < 1e-9);
        }
        let s = amplitude_spectrum(
            &x,
            fs,
            SpectrumOptions {
                window: Window::Rectangular,
                remove_mean: false,
            },
        )
        .unwrap();
        let leak = s
            .amplitude
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != 37)
            .fold(0.0_f64, |m, (_, a)| m.max(*a));
        assert!(leak < 1e-10, "leakage {leak}");
    }

    /// DC shows the mean (single-sided factor 1); remove_mean takes it out.
    #[test]
    fn dc_bin_is_the_mean() {
        let (n, fs) = (512, 100.0);
        let x: Vec<f64> = sine(n, fs, 10.0 * fs / n as f64, 1.0, 0.0)
            .into_iter()
            .map(|v| v + 3.0)
            .collect();
        let s = amplitude_spectrum(&x, fs, SpectrumOptions::default()).unwrap();
        assert!((s.amplitude[0] - 3.0).abs() < 1e-12);
        let s = amplitude_spectrum(
            &x,
            fs,
            SpectrumOptions {
                remove_mean: true,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(s.amplitude[0].abs() < 1e-12);
        assert!((s.amplitude[10] - 1.0).abs() < 1e-12);
    }

    /// Parseval's theorem with the rectangular window: the mean square of the sample equals
    /// A0² + Σ A_k²/2 + A_{N/2}² (DC and Nyquist carry their full power). Odd and even length.
    #[test]
    fn parseval_rectangular() {
        for n in [1024_usize, 999] {
            // A deterministic broadband sample (logistic map, fully chaotic).
            let mut v = 0.3_f64;
            let x: Vec<f64> = (0..n)
                .map(|_| {
                    v = 4.0 * v * (1.0 - v);
                    v
                })
                .collect();
            let ms = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
            let s = amplitude_spectrum(
                &x,
                1.0,
                SpectrumOptions {
                    window: Window::Rectangular,
                    remove_mean: false,
                },
            )
            .unwrap();
            let last = s.amplitude.len() - 1;
            let power: f64 = s
                .amplitude
                .iter()
                .enumerate()
                .map(|(k, a)| {
                    if k == 0 || (n.is_multiple_of(2) && k == last) {
                        a * a
                    } else {
                        a * a / 2.0
                    }
                })
                .sum();
            assert!((power - ms).abs() < 1e-12 * ms, "n = {n}: {power} vs {ms}");
        }
    }

    /// Off-bin sine, Hann window: the amplitude half a bin off is sinc(½)/(1 − ¼) = 0.849, the
    /// textbook Hann scalloping loss of 1.42 dB (Harris 1978, Proc. IEEE 66, Table 1); parabolic
    /// interpolation finds the frequency within a small fraction of a bin.
    #[test]
    fn hann_scalloping_and_interpolated_frequency() {
        let (n, fs) = (4096, 1000.0);
        let df = fs / n as f64;
        let f = 100.5 * df;
        let s =
            amplitude_spectrum(&sine(n, fs, f, 1.0, 0.0), fs, SpectrumOptions::default()).unwrap();
        let p = s.peak_near(f, 1.5 * df).unwrap();
        let loss_db = 20.0 * p.value.log10();
        assert!((loss_db + 1.42).abs() < 0.01, "{loss_db} dB");
        let f2 = 100.3 * df;
        let s =
            amplitude_spectrum(&sine(n, fs, f2, 1.0, 0.0), fs, SpectrumOptions::default()).unwrap();
        let p = s.peak_near(f2, 1.5 * df).unwrap();
        assert!((p.interpolated_frequency - f2).abs() < 0.1 * df);
    }

    #[test]
    fn peak_search_range_and_flank() {
        let f = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [0.0, 1.0, 5.0, 2.0, 1.0];
        assert_eq!(find_peak_near(&f, &v, 2.2, 0.5).unwrap().index, 2);
        // Range [3, 4] holds only the flank of the line at 2.
        let p = find_peak_near(&f, &v, 3.5, 0.5).unwrap();
        assert_eq!(p.index, 3);
        assert!(!p.local_maximum);
        assert!(find_peak_near(&f, &v, 10.0, 0.5).is_none());
        assert!(find_peak_near(&f, &v[..3], 2.0, 0.5).is_none());
    }

    #[test]
    fn rejects_bad_input() {
        assert!(amplitude_spectrum(&[1.0], 1.0, SpectrumOptions::default()).is_err());
        assert!(amplitude_spectrum(&[1.0, 2.0], 0.0, SpectrumOptions::default()).is_err());
        assert!(amplitude_spectrum(&[1.0, f64::NAN], 1.0, SpectrumOptions::default()).is_err());
        let mut plan = AmplitudeSpectrum::new(8, 1.0, SpectrumOptions::default()).unwrap();
        let mut out = vec![0.0; 4];
        assert!(plan.process(&[0.0; 8], &mut out).is_err());
    }
}

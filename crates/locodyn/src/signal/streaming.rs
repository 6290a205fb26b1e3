//! Welch's method on a stream: the same estimate as [`super::welch::welch`] (segments of
//! `nperseg` samples overlapping by `noverlap`, each with its mean removed, windowed and
//! transformed; the periodograms averaged), computed while the samples arrive, in a buffer of
//! one segment. Memory is `O(nperseg)` whatever the length of the stream.
//!
//! Besides the density it gives the Welch-averaged *amplitude* spectrum: the square root of the
//! averaged `|X[k]|²`, scaled by the window's coherent gain as in
//! [`super::spectrum::amplitude_spectrum`] (`2|X|/Σw`, DC and Nyquist not doubled), so that a
//! sine of amplitude `A` at a bin frequency shows `A` (Welch 1967, IEEE Trans. Audio
//! Electroacoust. AU-15, "modified periodograms"; the conventions of `docs/validation.md` and of
//! SciPy's `welch(..., scaling="spectrum")` up to the square root and the factor 2).

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};

use super::check_sample_rate;
use super::welch::WelchOptions;
use crate::Result;

/// A streaming Welch estimator of one signal.
pub struct StreamingWelch {
    fft: Arc<dyn RealToComplex<f64>>,
    options: WelchOptions,
    sample_rate: f64,
    window: Arc<Vec<f64>>,
    ring: Vec<f64>,
    head: usize,
    filled: usize,
    since_segment: usize,
    acc: Vec<f64>,
    segments: usize,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for StreamingWelch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StreamingWelch")
            .field("options", &self.options)
            .field("segments", &self.segments)
            .finish()
    }
}

impl StreamingWelch {
    /// Plans the estimator; checks the sample rate, `nperseg ≥ 2` and `noverlap < nperseg`.
    pub fn new(sample_rate: f64, options: WelchOptions) -> Result<Self> {
        check_sample_rate(sample_rate)?;
        options.validate()?;
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(options.nperseg);
        let window = Arc::new(options.window.coefficients(options.nperseg));
        Ok(Self::with_plan(fft, window, sample_rate, options))
    }

    fn with_plan(
        fft: Arc<dyn RealToComplex<f64>>,
        window: Arc<Vec<f64>>,
        sample_rate: f64,
        options: WelchOptions,
    ) -> Self {
        let n = options.nperseg;
        StreamingWelch {
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
            options,
            sample_rate,
            window,
            ring: vec![0.0; n],
            head: 0,
            filled: 0,
            since_segment: 0,
            acc: vec![0.0; n / 2 + 1],
            segments: 0,
        }
    }

    /// A fresh estimator with the same plan (shares the FFT plan and the window).
    pub fn sibling(&self) -> Self {
        Self::with_plan(
            self.fft.clone(),
            self.window.clone(),
            self.sample_rate,
            self.options,
        )
    }

    /// Adds one sample; completes a segment every `nperseg − noverlap` samples once the first
    /// `nperseg` have arrived. Allocation-free.
    pub fn push(&mut self, x: f64) {
        let n = self.options.nperseg;
        self.ring[self.head] = x;
        self.head = (self.head + 1) % n;
        self.filled = (self.filled + 1).min(n);
        self.since_segment += 1;
        let step = n - self.options.noverlap;
        if self.filled == n && (self.segments == 0 || self.since_segment >= step) {
            self.segment();
            self.since_segment = 0;
        }
    }

    fn segment(&mut self) {
        let n = self.options.nperseg;
        let offset = if self.options.remove_mean {
            self.ring.iter().sum::<f64>() / n as f64
        } else {
            0.0
        };
        for k in 0..n {
            let v = self.ring[(self.head + k) % n];
            self.input[k] = (v - offset) * self.window[k];
        }
        // The plan's lengths match the buffers by construction.
        if self
            .fft
            .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
            .is_ok()
        {
            for (a, c) in self.acc.iter_mut().zip(&self.output) {
                *a += c.norm_sqr();
            }
            self.segments += 1;
        }
    }

    /// Segments averaged so far.
    pub fn segments(&self) -> usize {
        self.segments
    }

    /// Bin frequencies `k·fs/nperseg` (Hz).
    pub fn frequencies(&self) -> Vec<f64> {
        let df = self.sample_rate / self.options.nperseg as f64;
        (0..self.acc.len()).map(|k| k as f64 * df).collect()
    }

    fn edge(&self, k: usize) -> bool {
        k == 0 || (self.options.nperseg.is_multiple_of(2) && k == self.acc.len() - 1)
    }

    /// One-sided density (signal unit²/Hz), as [`super::welch::welch`]; zeros before the first
    /// segment.
    pub fn density(&self) -> Vec<f64> {
        if self.segments == 0 {
            return vec![0.0; self.acc.len()];
        }
        let energy: f64 = self.window.iter().map(|w| w * w).sum();
        let base = 1.0 / (self.sample_rate * energy * self.segments as f64);
        (0..self.acc.len())
            .map(|k| self.acc[k] * if self.edge(k) { base } else { 2.0 * base })
            .collect()
    }

    /// Welch-averaged amplitude spectrum (signal unit): `c_k·sqrt(mean|X[k]|²)/Σw` with
    /// `c_k = 2` except at DC and Nyquist; zeros before the first segment.
    pub fn amplitude(&self) -> Vec<f64> {
        if self.segments == 0 {
            return vec![0.0; self.acc.len()];
        }
        let sum: f64 = self.window.iter().sum();
        (0..self.acc.len())
            .map(|k| {
                let c = if self.edge(k) { 1.0 } else { 2.0 };
                c * (self.acc[k] / self.segments as f64).sqrt() / sum
            })
            .collect()
    }

    /// Bytes held, independent of the number of samples pushed.
    pub fn buffer_bytes(&self) -> usize {
        (self.ring.capacity() + self.acc.capacity() + self.input.capacity())
            * std::mem::size_of::<f64>()
            + (self.output.capacity() + self.scratch.capacity())
                * std::mem::size_of::<Complex<f64>>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{SpectrumOptions, Window, amplitude_spectrum, welch};

    fn signal(n: usize, fs: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                3.0 + 2.0 * (2.0 * std::f64::consts::PI * 50.0 * t).sin()
                    + 0.5 * (2.0 * std::f64::consts::PI * 173.3 * t + 0.3).cos()
                    + 0.1 * ((i * 7919) % 101) as f64 / 101.0
            })
            .collect()
    }

    /// The streamed density equals the batch Welch estimate (itself checked against SciPy's
    /// conventions and Parseval in welch.rs) to rounding, for 50 % and 0 % overlap.
    #[test]
    fn streamed_density_equals_batch_welch() {
        let fs = 1000.0;
        let x = signal(10_000, fs);
        for noverlap in [500, 0, 300] {
            let opts = WelchOptions {
                noverlap,
                ..WelchOptions::new(1000)
            };
            let batch = welch(&x, fs, &opts).unwrap();
            let mut s = StreamingWelch::new(fs, opts).unwrap();
            for v in &x {
                s.push(*v);
            }
            assert_eq!(s.segments(), batch.segments);
            assert_eq!(s.frequencies(), batch.frequency);
            for (a, b) in s.density().iter().zip(&batch.density) {
                assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-12), "{a} vs {b}");
            }
        }
    }

    /// A sine of amplitude 2 at a bin frequency shows 2 in the amplitude spectrum (coherent
    /// gain of the Hann window), and one segment over the whole record equals the one-shot
    /// amplitude spectrum of spectrum.rs.
    #[test]
    fn amplitude_of_a_bin_sine_and_one_segment_equals_amplitude_spectrum() {
        let fs = 1000.0;
        let x = signal(4000, fs);
        let mut s = StreamingWelch::new(fs, WelchOptions::new(1000)).unwrap();
        x.iter().for_each(|v| s.push(*v));
        let a = s.amplitude();
        assert!((a[50] - 2.0).abs() < 0.02, "amplitude at 50 Hz: {}", a[50]);
        let mut one = StreamingWelch::new(fs, WelchOptions::new(4000)).unwrap();
        x.iter().for_each(|v| one.push(*v));
        let batch = amplitude_spectrum(
            &x,
            fs,
            SpectrumOptions {
                window: Window::Hann,
                remove_mean: true,
            },
        )
        .unwrap();
        for (p, q) in one.amplitude().iter().zip(&batch.amplitude) {
            assert!((p - q).abs() <= 1e-9 * q.abs().max(1e-9), "{p} vs {q}");
        }
    }

    /// The buffer does not grow with the number of samples.
    #[test]
    fn memory_is_bounded() {
        let mut s = StreamingWelch::new(100.0, WelchOptions::new(256)).unwrap();
        let before = s.buffer_bytes();
        for i in 0..1_000_000 {
            s.push((i as f64).sin());
        }
        assert_eq!(s.buffer_bytes(), before);
        assert!(s.segments() > 7000);
    }
}

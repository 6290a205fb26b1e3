//! The `track irregularity` calculator (and the Python package's `track.irregularity`): a
//! random sample of a published vertical irregularity PSD, its Welch PSD beside the target, and
//! a typed summary whose JSON is what `--json` prints (the CLI adds `out_dir`).

use serde::{Deserialize, Serialize};

use super::irregularity::{
    FadeIn, FadeShape, IrregularityProfile, IrregularitySpectrum, SampleSettings,
};
use crate::case::IrregularityCase;
use crate::params::ParamTable;
use crate::signal::{RunningStats, WelchOptions, welch};
use crate::{Error, Result};

/// Input of `track irregularity`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IrregularityInput {
    /// Spectrum key ([`IrregularitySpectrum::ALL`]; default: the case's).
    pub spectrum: String,
    /// Sample length from x = 0, m (default 1000).
    pub length_m: f64,
    /// Shortest wavelength of the band, m (default: the case's).
    pub min_wavelength_m: f64,
    /// Longest wavelength of the band, m (default: the case's).
    pub max_wavelength_m: f64,
    /// Grid spacing, m (at most `min_wavelength_m`/4; default 0.05).
    pub spacing_m: f64,
    /// Seed of the ChaCha8 random phases (default: the case's).
    pub seed: u64,
    /// Fade-in: length with zero irregularity at the start, m (default 0).
    pub fade_zero_m: f64,
    /// Fade-in: length of the ramp after the zero part, m (default 0).
    pub fade_ramp_m: f64,
    /// Fade-in ramp shape (default cosine).
    pub fade_shape: FadeShape,
    /// Welch segment length, m (default: 4 × max wavelength, rounded up to a power-of-two
    /// number of samples, at most the analysed sample).
    pub welch_segment_m: Option<f64>,
}

impl Default for IrregularityInput {
    fn default() -> Self {
        let c = IrregularityCase::default();
        IrregularityInput {
            spectrum: c.spectrum,
            length_m: 1000.0,
            min_wavelength_m: c.min_wavelength_m,
            max_wavelength_m: c.max_wavelength_m,
            spacing_m: 0.05,
            seed: c.seed,
            fade_zero_m: 0.0,
            fade_ramp_m: 0.0,
            fade_shape: FadeShape::Cosine,
            welch_segment_m: None,
        }
    }
}

/// Settings of the sample generator and their input fields, longest first.
const FIELDS: [(&str, &str); 6] = [
    ("fade_in.zero_m", "fade_zero_m"),
    ("fade_in.ramp_m", "fade_ramp_m"),
    ("min_wavelength_m", "min_wavelength_m"),
    ("max_wavelength_m", "max_wavelength_m"),
    ("spacing_m", "spacing_m"),
    ("length_m", "length_m"),
];

/// Renames the generator's setting names to input fields: the key, and in the reason every
/// whole-word occurrence, in backticks.
fn to_field_error(err: Error) -> Error {
    match err {
        Error::InvalidInput { key, value, reason } => {
            let field = FIELDS
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, f)| f.to_string())
                .unwrap_or(key);
            Error::InvalidInput {
                key: field,
                value,
                reason: rename_words(&reason),
            }
        }
        other => other,
    }
}

/// Replaces whole identifiers (runs of letters, digits, `_` and inner `.`) that are setting
/// names by their input field in backticks.
fn rename_words(text: &str) -> String {
    let is_word = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '.';
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(is_word) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let len = tail.find(|c: char| !is_word(c)).unwrap_or(tail.len());
        let word = &tail[..len];
        // A sentence's full stop is not part of the name.
        let trimmed = word.trim_end_matches('.');
        match FIELDS.iter().find(|(k, _)| *k == trimmed) {
            Some((_, f)) => {
                out.push('`');
                out.push_str(f);
                out.push('`');
                out.push_str(&word[trimmed.len()..]);
            }
            None => out.push_str(word),
        }
        rest = &tail[len..];
    }
    out.push_str(rest);
    out
}

/// Rounds a grid position for output (0.15 rather than 0.15000000000000002).
pub fn tidy(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// Fade-in of the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FadeReport {
    /// Zero part, m.
    pub zero_m: f64,
    /// Ramp, m.
    pub ramp_m: f64,
    /// Ramp shape.
    pub shape: FadeShape,
}

/// Welch settings of the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WelchReport {
    /// Segment length, m.
    pub segment_m: f64,
    /// Segment length, samples.
    pub segment_samples: usize,
    /// Overlap of segments, fraction.
    pub overlap: f64,
    /// Window.
    pub window: &'static str,
    /// Segments averaged.
    pub segments: usize,
    /// Degrees of freedom of the estimate.
    pub degrees_of_freedom: f64,
    /// Frequency resolution, cycles/m.
    pub resolution_cycles_per_m: f64,
}

/// Summary of `track irregularity` (its `summary.json` less `out_dir`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IrregularityReport {
    /// Library version.
    pub locodyn_version: &'static str,
    /// Spectrum key.
    pub spectrum: &'static str,
    /// Spectrum in words.
    pub description: &'static str,
    /// Confidence tag of the spectrum's source.
    pub confidence: &'static str,
    /// Sign of the elevation.
    pub sign_convention: &'static str,
    /// Sample length, m.
    pub length_m: f64,
    /// Grid spacing, m.
    pub spacing_m: f64,
    /// Samples.
    pub points: usize,
    /// Shortest wavelength, m.
    pub min_wavelength_m: f64,
    /// Longest wavelength, m.
    pub max_wavelength_m: f64,
    /// Lower band edge, rad/m.
    pub omega_min_rad_per_m: f64,
    /// Upper band edge, rad/m.
    pub omega_max_rad_per_m: f64,
    /// Seed.
    pub seed: u64,
    /// How the sample is made.
    pub generator: &'static str,
    /// Harmonic lines.
    pub lines: usize,
    /// Line spacing, rad/m.
    pub line_spacing_rad_per_m: f64,
    /// Period of the harmonic sum, m (of each block when the sample has several).
    pub period_m: f64,
    /// Blocks the sample is made of (1: one period; more: independent blocks cross-faded).
    pub blocks: usize,
    /// Length of each cross-fade between blocks, m (0 for one block).
    pub overlap_m: f64,
    /// Fade-in.
    pub fade_in: FadeReport,
    /// Statistics and PSD from this position on, m.
    pub analysed_from_m: f64,
    /// ∫S dΩ over the band, m².
    pub target_variance_m2: f64,
    /// √∫S dΩ, m.
    pub target_rms_m: f64,
    /// Sample RMS, m.
    pub sample_rms_m: f64,
    /// Sample standard deviation, m.
    pub sample_std_m: f64,
    /// Sample mean, m.
    pub sample_mean_m: f64,
    /// Sample minimum, m.
    pub sample_min_m: f64,
    /// Sample maximum, m.
    pub sample_max_m: f64,
    /// Sample RMS / target RMS.
    pub rms_ratio: f64,
    /// Welch settings.
    pub welch: WelchReport,
}

/// The Welch PSD beside the target, per frequency bin above DC (the rows of psd.csv).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct PsdTable {
    /// Spatial frequency, cycles/m.
    pub spatial_frequency_cycles_per_m: Vec<f64>,
    /// Wavenumber Ω = 2π f, rad/m.
    pub wavenumber_rad_per_m: Vec<f64>,
    /// Sample PSD (Welch), m²/(rad/m).
    pub sample_psd_m2_per_rad_per_m: Vec<f64>,
    /// Target PSD, m²/(rad/m).
    pub target_psd_m2_per_rad_per_m: Vec<f64>,
    /// Lower 95 % band of the estimate around the target, m²/(rad/m).
    pub target_lower_95_m2_per_rad_per_m: Vec<f64>,
    /// Upper 95 % band, m²/(rad/m).
    pub target_upper_95_m2_per_rad_per_m: Vec<f64>,
    /// Whether the bin lies in the wavelength band.
    pub in_band: Vec<bool>,
}

/// Everything `track irregularity` computes.
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularityOutput {
    /// The summary.
    pub report: IrregularityReport,
    /// Elevation of the sample at x = i·`spacing_m`, m (positive downward, a dip).
    pub elevation_m: Vec<f64>,
    /// The PSD table.
    pub psd: PsdTable,
    /// The spectrum.
    pub spectrum: IrregularitySpectrum,
}

/// The Welch segment in samples: a power of two ≥ 4·λ_max/Δx by default, at most `n`.
fn welch_segment(a: &IrregularityInput, n: usize) -> Result<usize> {
    if n < 2 {
        return Err(Error::invalid(
            "length_m",
            a.length_m,
            "leaves fewer than 2 samples after the fade-in",
        ));
    }
    let largest = 1usize << (usize::BITS - 1 - n.leading_zeros());
    match a.welch_segment_m {
        None => {
            let want = (4.0 * a.max_wavelength_m / a.spacing_m).ceil() as usize;
            Ok(want.next_power_of_two().min(largest).max(2))
        }
        Some(seg) => {
            let samples = (seg / a.spacing_m).round();
            if !(seg.is_finite() && samples >= 8.0 && samples <= n as f64) {
                return Err(Error::invalid(
                    "welch_segment_m",
                    seg,
                    format!(
                        "must be at least 8 samples ({} m) and at most the analysed sample ({} m)",
                        tidy(8.0 * a.spacing_m),
                        tidy(n as f64 * a.spacing_m)
                    ),
                ));
            }
            Ok(samples as usize)
        }
    }
}

/// `track irregularity`: the sample (harmonic superposition with random phases, inverse FFT),
/// its statistics and Welch PSD after the fade-in, and the target PSD with its 95 % band.
pub fn irregularity(a: &IrregularityInput) -> Result<IrregularityOutput> {
    let spectrum = IrregularitySpectrum::from_key("spectrum", &a.spectrum)?;
    // The band shares the definitions of the case keys irregularity.min/max_wavelength_m.
    for key in ["min_wavelength_m", "max_wavelength_m"] {
        let v = if key == "min_wavelength_m" {
            a.min_wavelength_m
        } else {
            a.max_wavelength_m
        };
        let doc = IrregularityCase::doc(key);
        if !(v.is_finite() && doc.contains(v)) {
            return Err(Error::invalid(
                key,
                v,
                format!(
                    "must be {} (the range of case key `irregularity.{key}`)",
                    doc.range_text()
                ),
            ));
        }
    }
    let fade_in = FadeIn {
        zero_m: a.fade_zero_m,
        ramp_m: a.fade_ramp_m,
        shape: a.fade_shape,
    };
    let settings = SampleSettings {
        length_m: a.length_m,
        min_wavelength_m: a.min_wavelength_m,
        max_wavelength_m: a.max_wavelength_m,
        spacing_m: Some(a.spacing_m),
        fade_in,
        seed: a.seed,
    };
    let profile =
        IrregularityProfile::from_spectrum(spectrum, &settings).map_err(to_field_error)?;
    let info = *profile
        .info()
        .ok_or_else(|| Error::invalid("spectrum", &a.spectrum, "gave no random sample"))?;
    let dx = a.spacing_m;
    let z = profile.elevations();

    // Statistics and PSD of the stationary part, after the fade-in.
    let first = ((fade_in.end_m() / dx) * (1.0 - 1e-12)).ceil().max(0.0) as usize;
    let analysed = &z[first.min(z.len())..];
    let stats = RunningStats::from_slice(analysed);
    let nperseg = welch_segment(a, analysed.len())?;
    let psd = welch(analysed, 1.0 / dx, &WelchOptions::new(nperseg)).map_err(to_field_error)?;
    let (band_lo, band_hi) = psd.confidence_factors(0.95).map_err(to_field_error)?;
    let (f_min, f_max) = (1.0 / a.max_wavelength_m, 1.0 / a.min_wavelength_m);
    let tau = std::f64::consts::TAU;

    let mut table = PsdTable::default();
    for (&f, &d) in psd.frequency.iter().zip(&psd.density).skip(1) {
        let omega = tau * f;
        let target = spectrum.psd(omega);
        table.spatial_frequency_cycles_per_m.push(f);
        table.wavenumber_rad_per_m.push(omega);
        // m²/(cycle/m) → m²/(rad/m)
        table.sample_psd_m2_per_rad_per_m.push(d / tau);
        table.target_psd_m2_per_rad_per_m.push(target);
        table
            .target_lower_95_m2_per_rad_per_m
            .push(band_lo * target);
        table
            .target_upper_95_m2_per_rad_per_m
            .push(band_hi * target);
        table.in_band.push(f >= f_min && f <= f_max);
    }

    let report = IrregularityReport {
        locodyn_version: crate::VERSION,
        spectrum: spectrum.key(),
        description: spectrum.description(),
        confidence: spectrum.confidence().tag(),
        sign_convention: "elevation positive downward (a dip)",
        length_m: a.length_m,
        spacing_m: dx,
        points: z.len(),
        min_wavelength_m: a.min_wavelength_m,
        max_wavelength_m: a.max_wavelength_m,
        omega_min_rad_per_m: info.omega_min_rad_per_m,
        omega_max_rad_per_m: info.omega_max_rad_per_m,
        seed: a.seed,
        generator: "harmonic superposition A_k = sqrt(2 S dOmega), ChaCha8 phases, inverse FFT; \
                    long samples in cross-faded blocks",
        lines: info.lines,
        line_spacing_rad_per_m: info.line_spacing_rad_per_m,
        period_m: info.period_m,
        blocks: info.blocks,
        overlap_m: info.overlap_m,
        fade_in: FadeReport {
            zero_m: fade_in.zero_m,
            ramp_m: fade_in.ramp_m,
            shape: fade_in.shape,
        },
        analysed_from_m: tidy(first as f64 * dx),
        target_variance_m2: info.target_variance_m2,
        target_rms_m: info.target_rms_m(),
        sample_rms_m: stats.rms(),
        sample_std_m: stats.std(),
        sample_mean_m: stats.mean(),
        sample_min_m: stats.min(),
        sample_max_m: stats.max(),
        rms_ratio: stats.rms() / info.target_rms_m(),
        welch: WelchReport {
            segment_m: nperseg as f64 * dx,
            segment_samples: nperseg,
            overlap: 0.5,
            window: "hann",
            segments: psd.segments,
            degrees_of_freedom: psd.degrees_of_freedom,
            resolution_cycles_per_m: psd.resolution(),
        },
    };
    Ok(IrregularityOutput {
        report,
        elevation_m: z.to_vec(),
        psd: table,
        spectrum,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sample's RMS after the fade matches √∫S dΩ within a few per cent
    /// (docs/validation.md "Irregularity"); the sample starts at zero under the fade-in.
    #[test]
    fn rms_matches_the_target() {
        let out = irregularity(&IrregularityInput {
            spectrum: "german-low".into(),
            length_m: 400.0,
            min_wavelength_m: 1.0,
            max_wavelength_m: 40.0,
            spacing_m: 0.1,
            seed: 7,
            fade_zero_m: 20.0,
            fade_ramp_m: 20.0,
            fade_shape: FadeShape::Linear,
            welch_segment_m: None,
        })
        .unwrap();
        assert!((out.report.rms_ratio - 1.0).abs() < 0.05);
        assert_eq!(out.report.analysed_from_m, 40.0);
        assert_eq!(out.elevation_m.len(), 4001);
        assert_eq!(out.elevation_m[0], 0.0);
    }

    /// The generator's names become input fields, whole words only (`length_m` inside
    /// `min_wavelength_m` is left alone).
    #[test]
    fn settings_become_fields() {
        let e = to_field_error(Error::invalid(
            "fade_in.zero_m",
            1,
            "must be ≤ min_wavelength_m/4 and length_m.",
        ));
        let msg = e.to_string();
        assert!(msg.contains("`fade_zero_m` = 1"), "{msg}");
        assert!(
            msg.contains("≤ `min_wavelength_m`/4 and `length_m`."),
            "{msg}"
        );
    }
}

//! Random vertical track irregularity: the published one-sided PSDs, sample generation, and the
//! profile the time loop reads.
//!
//! # Conventions
//! - **Sign: elevation positive downward** (a dip in the rail top is positive), the library's
//!   z-down convention: the wheel–rail compression is `z_wheel − z_rail − elevation − flat`. Data
//!   measured "positive up" must be negated before [`IrregularityProfile::from_points`].
//! - **Spatial frequency**: `Ω` in rad/m (`Ω = 2π/λ`), `f = Ω/2π` in cycles/m.
//! - **PSDs are one-sided** in Ω: `∫₀^∞ S(Ω) dΩ` is the variance. [`IrregularitySpectrum::psd`]
//!   returns m²/(rad/m) for every spectrum, whatever the unit of its source (see each variant).
//!
//! # Generation (harmonic superposition, evaluated by inverse FFT)
//! `z(x) = Σ_k A_k·cos(Ω_k·x + φ_k)`, `A_k = √(2·S̄_k·ΔΩ_k)`, `φ_k ~ U[0, 2π)` (docs/dynamics.md §5.4).
//! Each term has variance `A_k²/2 = S̄_k·ΔΩ_k`, so `Var z = ∫S dΩ` over the band `[Ω_min, Ω_max]`,
//! `Ω_min = 2π/λ_max`, `Ω_max = 2π/λ_min`. Specifically:
//! - The lines sit on the grid `Ω_k = k·ΔΩ`, `ΔΩ = 2π/L_p`, with `L_p = M·Δx` the *period*:
//!   `M = max(J, ⌈λ_max/Δx⌉)` for a sample of `J = ⌈length/Δx⌉` intervals. A sample at least
//!   λ_max long therefore holds exactly one period, so its variance equals the band integral
//!   whatever the phases (the lines are orthogonal over a period), and the profile would wrap
//!   seamlessly.
//! - Line `k` stands for the band `[(k − ½)ΔΩ, (k + ½)ΔΩ]` clipped to `[Ω_min, Ω_max]`, of width
//!   `ΔΩ_k`; `S̄_k` is the mean of `S` over it (5-point Gauss–Legendre). Using the band mean
//!   instead of `S(Ω_k)` makes the sum equal `∫S dΩ` to quadrature precision, also for the
//!   partial bands at the edges (the midpoint rule would be off by ~ΔΩ/(2Ω_min), 2.5 % for a
//!   1 km FRA sample at λ_max = 50 m).
//! - One phase per line, in ascending `k`, from `ChaCha8Rng::seed_from_u64(seed)`
//!   (`φ = 2π·u`, `u` the `rand` 0.10 standard uniform `f64` in [0, 1)). Same seed, same sample.
//! - Because the lines are on the FFT grid, the sum at the grid points `x_j = j·Δx` is computed
//!   exactly by one inverse real FFT of length `M` (O(M log M) instead of O(M·lines)). Between
//!   grid points the profile is interpolated linearly; `Δx ≤ λ_min/10` (the default) keeps the
//!   interpolation error at the shortest wavelength below 5 % of that line's amplitude, and far
//!   less of the RMS for these steep spectra.
//! - The sample is periodic with period `L_p`; `[0, length]` is kept (`z(length) = z(0)` when the
//!   length is a whole number of grid steps and at least λ_max).
//! - **Long samples are made in blocks.** When the period M exceeds [`BLOCK_POINTS`] points
//!   (6.55 km at 0.1 m), one FFT of the whole distance would need working memory growing with
//!   it (a Bluestein FFT of a prime length about 120 bytes per point). The sample is then made of
//!   independent periodic blocks of `B = max(BLOCK_POINTS, 8·⌈λ_max/Δx⌉ rounded up to a power of
//!   two)` points, each with its own lines at `ΔΩ = 2π/(B·Δx)` and phases drawn in turn from the
//!   same generator, and neighbours overlap by `O = 2·⌈λ_max/Δx⌉` points where the sample is
//!   `cos θ·z_prev + sin θ·z_next`, `θ = ½π·(i + ½)/O`. The squared weights sum to 1, so the
//!   variance is `∫S dΩ` at every point in expectation (exactly within each block's own
//!   period), and the join has no step. Memory is then the sample itself (8 bytes a point) plus
//!   one block. Samples of one block are unchanged by this.
//! - An optional fade-in multiplies the sample by 0 up to `zero_m`, then by a linear or cosine
//!   ramp over `ramp_m`, so the run does not start with a jump (the MATLAB generator of
//!   docs/dynamics.md §5.4 uses 10 % zero then 10 % linear ramp).

use std::f64::consts::{PI, TAU};
use std::fmt;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

use crate::{Error, Result};

/// How far a coefficient set could be checked (the tags of docs/dynamics.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Confidence {
    /// \[C\]: confirmed in one public source.
    Confirmed,
    /// \[C2\]: confirmed in two or more independent public sources.
    ConfirmedTwice,
    /// \[M\]: from memory of the literature, not re-checked; verify before relying on it.
    Memory,
}

impl Confidence {
    /// The tag as written in the reference notes: "C", "C2" or "M".
    pub fn tag(self) -> &'static str {
        match self {
            Confidence::Confirmed => "C",
            Confidence::ConfirmedTwice => "C2",
            Confidence::Memory => "M",
        }
    }
}

/// Factor k of the FRA spectra (dimensionless), the typical value; the range quoted in the
/// literature is 0.25–1.0 (Garg & Dukkipati 1984; docs/dynamics.md §5.1).
pub const FRA_K: f64 = 0.25;

/// One row of the US FRA track-class table (Garg & Dukkipati 1984, via docs/dynamics.md §5.1).
/// Only `a_v` and `omega_c` enter the vertical-profile PSD used here; `a_a` (alignment) and
/// `omega_s` (cross-level) are listed for completeness of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FraRow {
    /// FRA track class, 1 (worst) … 6 (best).
    pub class: u8,
    /// Vertical roughness coefficient A_v, cm²·rad/m.
    pub a_v_cm2_rad_per_m: f64,
    /// Alignment roughness coefficient A_a, cm²·rad/m.
    pub a_a_cm2_rad_per_m: f64,
    /// Break frequency Ω_s of the cross-level spectrum, rad/m.
    pub omega_s_rad_per_m: f64,
    /// Break frequency Ω_c, rad/m.
    pub omega_c_rad_per_m: f64,
    /// Confidence of the vertical-profile values (A_v, Ω_c).
    pub confidence: Confidence,
}

/// The FRA table, classes 1 … 6 (docs/dynamics.md §5.1).
/// - Class 6 (A_v = 0.0339, Ω_c = 0.8245, k = 0.25): **\[C\]**, a public class-6 generator uses
///   exactly these over 0.5–50 m.
/// - Class 5 A_v = 0.2095: **\[C\]**, the STEM/ROSE default (which writes Ω_c = 0.8242; the table
///   value 0.8245 is kept here). Class 5 A_a and Ω_s are \[M\].
/// - Classes 1–4: **\[M\]**, from memory of the literature; verify before relying on them.
pub const FRA_TABLE: [FraRow; 6] = [
    FraRow {
        class: 1,
        a_v_cm2_rad_per_m: 1.2107,
        a_a_cm2_rad_per_m: 3.3634,
        omega_s_rad_per_m: 0.6046,
        omega_c_rad_per_m: 0.8245,
        confidence: Confidence::Memory,
    },
    FraRow {
        class: 2,
        a_v_cm2_rad_per_m: 1.0181,
        a_a_cm2_rad_per_m: 1.2107,
        omega_s_rad_per_m: 0.9308,
        omega_c_rad_per_m: 0.8245,
        confidence: Confidence::Memory,
    },
    FraRow {
        class: 3,
        a_v_cm2_rad_per_m: 0.6816,
        a_a_cm2_rad_per_m: 0.4128,
        omega_s_rad_per_m: 0.8520,
        omega_c_rad_per_m: 0.8245,
        confidence: Confidence::Memory,
    },
    FraRow {
        class: 4,
        a_v_cm2_rad_per_m: 0.5376,
        a_a_cm2_rad_per_m: 0.3027,
        omega_s_rad_per_m: 1.1312,
        omega_c_rad_per_m: 0.8245,
        confidence: Confidence::Memory,
    },
    FraRow {
        class: 5,
        a_v_cm2_rad_per_m: 0.2095,
        a_a_cm2_rad_per_m: 0.0762,
        omega_s_rad_per_m: 0.8209,
        omega_c_rad_per_m: 0.8245,
        confidence: Confidence::Confirmed,
    },
    FraRow {
        class: 6,
        a_v_cm2_rad_per_m: 0.0339,
        a_a_cm2_rad_per_m: 0.0339,
        omega_s_rad_per_m: 0.4380,
        omega_c_rad_per_m: 0.8245,
        confidence: Confidence::Confirmed,
    },
];

/// US FRA track class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FraClass {
    /// Class 1 (worst; \[M\]).
    Class1,
    /// Class 2 (\[M\]).
    Class2,
    /// Class 3 (\[M\]).
    Class3,
    /// Class 4 (\[M\]).
    Class4,
    /// Class 5 (A_v \[C\]).
    Class5,
    /// Class 6 (best; \[C\]).
    Class6,
}

impl FraClass {
    /// The class number 1 … 6.
    pub fn number(self) -> u8 {
        self as u8 + 1
    }

    /// Its row of [`FRA_TABLE`].
    pub fn row(self) -> &'static FraRow {
        &FRA_TABLE[self as usize]
    }
}

/// Level of the German high-speed spectra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GermanLevel {
    /// Low interference (good track): A_v = 4.032·10⁻⁷ m·rad.
    LowInterference,
    /// High interference: A_v = 1.080·10⁻⁶ m·rad.
    HighInterference,
}

/// Ω_c of the German spectra, rad/m (\[C\], docs/dynamics.md §5.2).
pub const GERMAN_OMEGA_C: f64 = 0.8246;
/// Ω_r of the German spectra, rad/m (\[C\], docs/dynamics.md §5.2).
pub const GERMAN_OMEGA_R: f64 = 0.0206;

impl GermanLevel {
    /// Vertical coefficient A_v, m·rad (\[C\], docs/dynamics.md §5.2).
    pub fn a_v(self) -> f64 {
        match self {
            GermanLevel::LowInterference => 4.032e-7,
            GermanLevel::HighInterference => 1.080e-6,
        }
    }
}

/// Coefficients of the Chinese fits `S(f) = A(f² + Bf + C)/(f⁴ + Df³ + Ef² + Ff + G)`, f in
/// cycles/m, S in mm²/(cycle/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChineseCoefficients {
    /// A, mm²·m (with f in 1/m).
    pub a: f64,
    /// B, 1/m.
    pub b: f64,
    /// C, 1/m².
    pub c: f64,
    /// D, 1/m.
    pub d: f64,
    /// E, 1/m².
    pub e: f64,
    /// F, 1/m³.
    pub f: f64,
    /// G, 1/m⁴.
    pub g: f64,
}

const fn cn(a: f64, b: f64, c: f64, d: f64, e: f64, f: f64, g: f64) -> ChineseCoefficients {
    ChineseCoefficients {
        a,
        b,
        c,
        d,
        e,
        f,
        g,
    }
}

/// A fit of the Chinese vertical-profile spectrum (docs/dynamics.md §5.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChineseFit {
    /// China Academy of Railway Sciences 1999 trunk-line fit, left rail vertical.
    /// **\[M\]: coefficients from memory, verify before use.** ≈ 20 mm²·m at f = 0.1 /m.
    Cars1999Left,
    /// CARS 1999 trunk-line fit, right rail vertical. **\[M\]**.
    Cars1999Right,
    /// Chinese main lines, continuously welded 60 kg/m rail (Journal of Chang'an University,
    /// transport.chd.edu.cn article 200203006, Table 1), left rail vertical. \[C\].
    Cwr60Left,
    /// As [`Cwr60Left`](Self::Cwr60Left), right rail vertical. \[C\]. The denominator has a root
    /// at f ≈ 0.0151 /m (λ ≈ 66 m): negative beyond it and growing without bound towards it, so
    /// keep λ_max well below 66 m.
    Cwr60Right,
    /// As [`Cwr60Left`](Self::Cwr60Left), centreline vertical (Table 2). \[C\]. The denominator
    /// has a root at f ≈ 0.0240 /m (λ ≈ 42 m): keep λ_max well below 42 m.
    Cwr60Centreline,
}

impl ChineseFit {
    /// The coefficients of the fit.
    pub fn coefficients(self) -> ChineseCoefficients {
        match self {
            ChineseFit::Cars1999Left => {
                cn(1.1029, -1.4709, 0.5941, 0.8480, 3.8016, -0.2500, 0.0112)
            }
            ChineseFit::Cars1999Right => {
                cn(0.8581, -1.4607, 0.5848, 0.0407, 2.8428, -0.1989, 0.0094)
            }
            ChineseFit::Cwr60Left => cn(0.1270, -2.1531, 1.5503, 4.9835, 1.3891, -0.0327, 0.0018),
            ChineseFit::Cwr60Right => cn(0.3326, -1.3757, 0.5497, 2.4907, 0.4057, 0.0858, -0.0014),
            ChineseFit::Cwr60Centreline => cn(
                0.07419, -0.70793, 1.01944, 20.94917, -3.28779, 0.30976, -0.00584,
            ),
        }
    }

    /// Confidence of the coefficients.
    pub fn confidence(self) -> Confidence {
        match self {
            ChineseFit::Cars1999Left | ChineseFit::Cars1999Right => Confidence::Memory,
            _ => Confidence::Confirmed,
        }
    }

    /// `S(f)` in mm²/(cycle/m) at `f` cycles/m, the fit as published.
    pub fn psd_mm2_per_cycle_per_m(self, f: f64) -> f64 {
        let ChineseCoefficients {
            a,
            b,
            c,
            d,
            e,
            f: ff,
            g,
        } = self.coefficients();
        a * (f * f + b * f + c) / ((((f + d) * f + e) * f + ff) * f + g)
    }
}

/// A one-sided PSD of the vertical track profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IrregularitySpectrum {
    /// US FRA vertical profile `S = k·A_v·Ω_c²/[Ω²(Ω² + Ω_c²)]`, k = [`FRA_K`]. The source is in
    /// cm²/(rad/m) with A_v in cm²·rad/m; converted ×10⁻⁴ to m²/(rad/m). Usually stated as valid
    /// for wavelengths of about 1.5–300 m \[M\].
    FraVertical(FraClass),
    /// German high-speed vertical `S = A_v·Ω_c²/[(Ω² + Ω_r²)(Ω² + Ω_c²)]`, m²/(rad/m) as
    /// published (\[C\]).
    GermanVertical(GermanLevel),
    /// Chinese trunk-line vertical fit `S(f)` in mm²/(cycle/m), converted to m²/(rad/m) by
    /// `S(Ω) = 10⁻⁶·S(f = Ω/2π)/(2π)` (since `S(Ω)dΩ = S(f)df`, `dΩ = 2π df`).
    ChineseVertical(ChineseFit),
}

impl IrregularitySpectrum {
    /// Every spectrum, in the order of [`key`](Self::key)'s list.
    pub const ALL: [IrregularitySpectrum; 13] = [
        Self::FraVertical(FraClass::Class1),
        Self::FraVertical(FraClass::Class2),
        Self::FraVertical(FraClass::Class3),
        Self::FraVertical(FraClass::Class4),
        Self::FraVertical(FraClass::Class5),
        Self::FraVertical(FraClass::Class6),
        Self::GermanVertical(GermanLevel::LowInterference),
        Self::GermanVertical(GermanLevel::HighInterference),
        Self::ChineseVertical(ChineseFit::Cars1999Left),
        Self::ChineseVertical(ChineseFit::Cars1999Right),
        Self::ChineseVertical(ChineseFit::Cwr60Left),
        Self::ChineseVertical(ChineseFit::Cwr60Right),
        Self::ChineseVertical(ChineseFit::Cwr60Centreline),
    ];

    /// The name used in case files and on the command line: `fra-1` … `fra-6`, `german-low`,
    /// `german-high`, `chinese-trunk` (CARS 1999 left rail), `chinese-trunk-right`,
    /// `chinese-cwr60-left`, `chinese-cwr60-right`, `chinese-cwr60-centre`.
    pub fn key(self) -> &'static str {
        use ChineseFit::*;
        use FraClass::*;
        use GermanLevel::*;
        match self {
            Self::FraVertical(Class1) => "fra-1",
            Self::FraVertical(Class2) => "fra-2",
            Self::FraVertical(Class3) => "fra-3",
            Self::FraVertical(Class4) => "fra-4",
            Self::FraVertical(Class5) => "fra-5",
            Self::FraVertical(Class6) => "fra-6",
            Self::GermanVertical(LowInterference) => "german-low",
            Self::GermanVertical(HighInterference) => "german-high",
            Self::ChineseVertical(Cars1999Left) => "chinese-trunk",
            Self::ChineseVertical(Cars1999Right) => "chinese-trunk-right",
            Self::ChineseVertical(Cwr60Left) => "chinese-cwr60-left",
            Self::ChineseVertical(Cwr60Right) => "chinese-cwr60-right",
            Self::ChineseVertical(Cwr60Centreline) => "chinese-cwr60-centre",
        }
    }

    /// Parses a [`key`](Self::key); an unknown name is an error on `key_name` listing the names.
    pub fn from_key(key_name: &str, value: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|s| s.key() == value)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|s| s.key()).collect();
                Error::invalid(
                    key_name,
                    value,
                    format!("must be one of {}", names.join(", ")),
                )
            })
    }

    /// One line for people, naming the source.
    pub fn description(self) -> &'static str {
        use ChineseFit::*;
        use FraClass::*;
        match self {
            Self::FraVertical(Class1) => "US FRA class 1 vertical profile (k = 0.25)",
            Self::FraVertical(Class2) => "US FRA class 2 vertical profile (k = 0.25)",
            Self::FraVertical(Class3) => "US FRA class 3 vertical profile (k = 0.25)",
            Self::FraVertical(Class4) => "US FRA class 4 vertical profile (k = 0.25)",
            Self::FraVertical(Class5) => "US FRA class 5 vertical profile (k = 0.25)",
            Self::FraVertical(Class6) => "US FRA class 6 vertical profile (k = 0.25)",
            Self::GermanVertical(GermanLevel::LowInterference) => {
                "German high-speed vertical, low interference"
            }
            Self::GermanVertical(GermanLevel::HighInterference) => {
                "German high-speed vertical, high interference"
            }
            Self::ChineseVertical(Cars1999Left) => {
                "Chinese trunk line (CARS 1999) left rail vertical"
            }
            Self::ChineseVertical(Cars1999Right) => {
                "Chinese trunk line (CARS 1999) right rail vertical"
            }
            Self::ChineseVertical(Cwr60Left) => {
                "Chinese main line CWR 60 kg/m (Chang'an Univ. 2002) left rail vertical"
            }
            Self::ChineseVertical(Cwr60Right) => {
                "Chinese main line CWR 60 kg/m (Chang'an Univ. 2002) right rail vertical"
            }
            Self::ChineseVertical(Cwr60Centreline) => {
                "Chinese main line CWR 60 kg/m (Chang'an Univ. 2002) centreline vertical"
            }
        }
    }

    /// Confidence of the coefficients (docs/dynamics.md tags).
    pub fn confidence(self) -> Confidence {
        match self {
            Self::FraVertical(c) => c.row().confidence,
            Self::GermanVertical(_) => Confidence::Confirmed,
            Self::ChineseVertical(fit) => fit.confidence(),
        }
    }

    /// One-sided PSD at spatial angular frequency `omega` (rad/m, > 0), in **m²/(rad/m)**.
    /// Even in `omega`; the FRA form is infinite at 0.
    pub fn psd(self, omega: f64) -> f64 {
        let w2 = omega * omega;
        match self {
            Self::FraVertical(class) => {
                let row = class.row();
                let c2 = row.omega_c_rad_per_m * row.omega_c_rad_per_m;
                // cm²/(rad/m) → m²/(rad/m)
                1e-4 * FRA_K * row.a_v_cm2_rad_per_m * c2 / (w2 * (w2 + c2))
            }
            Self::GermanVertical(level) => {
                let c2 = GERMAN_OMEGA_C * GERMAN_OMEGA_C;
                let r2 = GERMAN_OMEGA_R * GERMAN_OMEGA_R;
                level.a_v() * c2 / ((w2 + r2) * (w2 + c2))
            }
            Self::ChineseVertical(fit) => {
                // mm²/(cycle/m) at f = Ω/2π → m²/(rad/m)
                1e-6 * fit.psd_mm2_per_cycle_per_m(omega.abs() / TAU) / TAU
            }
        }
    }

    /// `∫ S(Ω) dΩ` over `[omega_min, omega_max]` (rad/m), m²: the variance of a sample limited to
    /// that band. Composite 5-point Gauss–Legendre on logarithmically spaced panels (64 per
    /// decade), accurate to ~10⁻¹² for these rational spectra.
    pub fn variance_in_band(self, omega_min: f64, omega_max: f64) -> f64 {
        if !(omega_min > 0.0 && omega_max > omega_min) {
            return 0.0;
        }
        let decades = (omega_max / omega_min).log10();
        let panels = ((64.0 * decades).ceil() as usize).max(8);
        let ratio = (omega_max / omega_min).powf(1.0 / panels as f64);
        let mut a = omega_min;
        let mut sum = 0.0;
        for i in 0..panels {
            let b = if i + 1 == panels {
                omega_max
            } else {
                a * ratio
            };
            sum += gauss_legendre_5(|w| self.psd(w), a, b);
            a = b;
        }
        sum
    }

    /// Checks that the PSD is finite and positive across the band (a fit can turn negative
    /// outside its range); errors name `min_wavelength_m` or `max_wavelength_m`.
    pub fn check_band(self, min_wavelength_m: f64, max_wavelength_m: f64) -> Result<()> {
        let (lo, hi) = (TAU / max_wavelength_m, TAU / min_wavelength_m);
        let n = 2000;
        for i in 0..=n {
            let w = lo * (hi / lo).powf(i as f64 / n as f64);
            let s = self.psd(w);
            if !(s.is_finite() && s > 0.0) {
                let lambda = TAU / w;
                let (key, value) = if i < n / 2 {
                    ("max_wavelength_m", max_wavelength_m)
                } else {
                    ("min_wavelength_m", min_wavelength_m)
                };
                return Err(Error::invalid(
                    key,
                    value,
                    format!(
                        "the {} spectrum is not positive at wavelength {lambda:.3} m (PSD {s:.3e} \
                         m²/(rad/m)); narrow the band so the fit stays positive",
                        self.key()
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl fmt::Display for IrregularitySpectrum {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

/// 5-point Gauss–Legendre quadrature of `g` over `[a, b]` (exact for degree ≤ 9).
fn gauss_legendre_5(g: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    h * X.iter().zip(W).map(|(x, w)| w * g(m + h * x)).sum::<f64>()
}

/// Shape of the fade-in ramp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FadeShape {
    /// Linear ramp from 0 to 1 (the MATLAB generator's choice; a kink at both ends).
    Linear,
    /// Raised-cosine ramp `½(1 − cos πt)`: continuous slope at both ends.
    #[default]
    Cosine,
}

/// Fade-in at the start of a profile: factor 0 over `[0, zero_m)`, a ramp to 1 over
/// `[zero_m, zero_m + ramp_m)`, 1 beyond (positions measured from the profile start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FadeIn {
    /// Length with zero irregularity, m (≥ 0).
    pub zero_m: f64,
    /// Length of the ramp, m (≥ 0; > 0 whenever `zero_m > 0`, so the profile has no step).
    pub ramp_m: f64,
    /// Ramp shape.
    pub shape: FadeShape,
}

impl FadeIn {
    /// No fade-in.
    pub const NONE: FadeIn = FadeIn {
        zero_m: 0.0,
        ramp_m: 0.0,
        shape: FadeShape::Cosine,
    };

    /// Factor at distance `s` (m) from the profile start (0 … 1).
    pub fn factor(&self, s: f64) -> f64 {
        if s < self.zero_m {
            0.0
        } else if s < self.zero_m + self.ramp_m {
            let t = (s - self.zero_m) / self.ramp_m;
            match self.shape {
                FadeShape::Linear => t,
                FadeShape::Cosine => 0.5 * (1.0 - (PI * t).cos()),
            }
        } else {
            1.0
        }
    }

    /// Distance from the profile start where the fade-in ends, m.
    pub fn end_m(&self) -> f64 {
        self.zero_m + self.ramp_m
    }

    /// Checks the lengths against a profile of `length_m`; keys `fade_in.zero_m`,
    /// `fade_in.ramp_m`.
    pub fn validate(&self, length_m: f64) -> Result<()> {
        if !(self.zero_m.is_finite() && self.zero_m >= 0.0) {
            return Err(Error::invalid(
                "fade_in.zero_m",
                self.zero_m,
                "must be finite and ≥ 0 m",
            ));
        }
        if !(self.ramp_m.is_finite() && self.ramp_m >= 0.0) {
            return Err(Error::invalid(
                "fade_in.ramp_m",
                self.ramp_m,
                "must be finite and ≥ 0 m",
            ));
        }
        if self.zero_m > 0.0 && self.ramp_m == 0.0 {
            return Err(Error::invalid(
                "fade_in.ramp_m",
                self.ramp_m,
                "must be > 0 m when fade_in.zero_m > 0 (a step in the profile would excite the \
                 contact)",
            ));
        }
        if self.end_m() >= length_m {
            return Err(Error::invalid(
                "fade_in.ramp_m",
                self.ramp_m,
                format!(
                    "fade_in.zero_m + fade_in.ramp_m = {} m must be below the profile length {} m",
                    self.end_m(),
                    length_m
                ),
            ));
        }
        Ok(())
    }
}

impl Default for FadeIn {
    fn default() -> Self {
        Self::NONE
    }
}

/// Largest number of grid points a generated sample may have (2²⁴ ≈ 1.7·10⁷: 838 km at 5 cm).
pub const MAX_SAMPLE_POINTS: usize = 1 << 24;

/// What to generate. Error keys are the field names (`length_m`, …, `fade_in.zero_m`); callers
/// prefix or translate them (a case file's `track.irregularity.`, a command-line flag).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleSettings {
    /// Length of the sample from x = 0, m. Default 1000 m.
    pub length_m: f64,
    /// Shortest wavelength λ_min, m. Default 0.5 m (docs/dynamics.md §5.4: common choice, the Chinese
    /// class-6 generator's).
    pub min_wavelength_m: f64,
    /// Longest wavelength λ_max, m. Default 50 m (same source).
    pub max_wavelength_m: f64,
    /// Grid spacing Δx, m; `None` gives λ_min/10. Must not exceed λ_min/4.
    pub spacing_m: Option<f64>,
    /// Fade-in at the start. Default none.
    pub fade_in: FadeIn,
    /// Seed of the ChaCha8 generator of the phases.
    pub seed: u64,
}

impl Default for SampleSettings {
    fn default() -> Self {
        SampleSettings {
            length_m: 1000.0,
            min_wavelength_m: 0.5,
            max_wavelength_m: 50.0,
            spacing_m: None,
            fade_in: FadeIn::NONE,
            seed: 1,
        }
    }
}

impl SampleSettings {
    /// The grid spacing used, m.
    pub fn spacing(&self) -> f64 {
        self.spacing_m.unwrap_or(self.min_wavelength_m / 10.0)
    }

    /// Checks every field (see the struct documentation for the keys).
    pub fn validate(&self) -> Result<()> {
        let pos = |key: &str, v: f64, unit_reason: &str| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(key, v, unit_reason))
            }
        };
        pos("length_m", self.length_m, "must be finite and > 0 m")?;
        pos(
            "min_wavelength_m",
            self.min_wavelength_m,
            "must be finite and > 0 m (typically 0.5–1 m)",
        )?;
        if !(self.max_wavelength_m.is_finite() && self.max_wavelength_m > self.min_wavelength_m) {
            return Err(Error::invalid(
                "max_wavelength_m",
                self.max_wavelength_m,
                format!(
                    "must be finite and above min_wavelength_m = {} m (typically 50–120 m)",
                    self.min_wavelength_m
                ),
            ));
        }
        let dx = self.spacing();
        let limit = self.min_wavelength_m / 4.0;
        if !(dx.is_finite() && dx > 0.0 && dx <= limit) {
            return Err(Error::invalid(
                "spacing_m",
                dx,
                format!(
                    "must be > 0 and ≤ min_wavelength_m/4 = {limit} m (at least 4 points per \
                     shortest wavelength; min_wavelength_m/10 = {} m recommended)",
                    self.min_wavelength_m / 10.0
                ),
            ));
        }
        let points = (self.length_m.max(self.max_wavelength_m) / dx).ceil() + 1.0;
        if points > MAX_SAMPLE_POINTS as f64 {
            return Err(Error::invalid(
                "spacing_m",
                dx,
                format!(
                    "gives {points:.0} points over max(length_m, max_wavelength_m); at most \
                     {MAX_SAMPLE_POINTS} allowed: use a coarser spacing or a shorter sample"
                ),
            ));
        }
        self.fade_in.validate(self.length_m)
    }
}

/// How a generated sample was made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleInfo {
    /// The spectrum sampled.
    pub spectrum: IrregularitySpectrum,
    /// Lower band edge Ω_min = 2π/λ_max, rad/m.
    pub omega_min_rad_per_m: f64,
    /// Upper band edge Ω_max = 2π/λ_min, rad/m.
    pub omega_max_rad_per_m: f64,
    /// Line spacing ΔΩ = 2π/L_p, rad/m.
    pub line_spacing_rad_per_m: f64,
    /// Number of harmonic lines.
    pub lines: usize,
    /// Period L_p of the harmonic sum, m: ≥ the sample length for a one-block sample, the block
    /// length for a longer one.
    pub period_m: f64,
    /// Number of blocks: 1 when the whole sample is one period; more for a sample longer than
    /// [`BLOCK_POINTS`] grid points, made of independent blocks joined by cross-fades.
    pub blocks: usize,
    /// Length of each cross-fade between blocks, m (0 for one block).
    pub overlap_m: f64,
    /// Target variance `∫S dΩ` over the band, m² (before any fade-in).
    pub target_variance_m2: f64,
    /// Seed of the phases.
    pub seed: u64,
}

impl SampleInfo {
    /// Target RMS `√∫S dΩ`, m.
    pub fn target_rms_m(&self) -> f64 {
        self.target_variance_m2.sqrt()
    }
}

/// One harmonic line of a sample: `amplitude·cos(omega·x + phase)`.
#[derive(Debug, Clone, Copy)]
struct Line {
    /// Grid index k (Ω = k·ΔΩ).
    k: usize,
    /// Amplitude, m.
    amplitude: f64,
    /// Phase, rad.
    phase: f64,
}

/// The harmonic lines of a one-period sample.
struct Harmonics {
    lines: Vec<Line>,
    info: SampleInfo,
}

/// Checks the settings and the band; gives the spacing Δx, the sample intervals J and the period
/// M = max(J, ⌈λ_max/Δx⌉) of a one-period sample.
fn grid(spectrum: IrregularitySpectrum, s: &SampleSettings) -> Result<(f64, usize, usize)> {
    s.validate()?;
    spectrum.check_band(s.min_wavelength_m, s.max_wavelength_m)?;
    let dx = s.spacing();
    // Relative guard: 1000 m / 0.05 m is 20000.000000000004 in floating point, still 20000.
    let intervals = ((s.length_m / dx) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let m = intervals.max((s.max_wavelength_m / dx).ceil() as usize);
    Ok((dx, intervals, m))
}

/// The lines of a one-period sample (the whole sample as one inverse FFT).
fn harmonics(spectrum: IrregularitySpectrum, s: &SampleSettings) -> Result<Harmonics> {
    let (dx, _, m) = grid(spectrum, s)?;
    let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
    let (lines, info) = lines_of_period(spectrum, s, m, dx, &mut rng);
    Ok(Harmonics { lines, info })
}

/// The harmonic lines of one period of `m` points at spacing `dx`, phases drawn from `rng` in
/// ascending line order.
fn lines_of_period(
    spectrum: IrregularitySpectrum,
    s: &SampleSettings,
    m: usize,
    dx: f64,
    rng: &mut ChaCha8Rng,
) -> (Vec<Line>, SampleInfo) {
    let period = m as f64 * dx;
    let d_omega = TAU / period;
    let (lo, hi) = (TAU / s.max_wavelength_m, TAU / s.min_wavelength_m);
    // Line k stands for [(k − ½)ΔΩ, (k + ½)ΔΩ] ∩ [lo, hi]; period ≥ λ_max makes k_lo ≥ 1 and
    // spacing ≤ λ_min/4 keeps k_hi below the Nyquist index M/2.
    let k_lo = ((lo / d_omega) + 0.5).floor().max(1.0) as usize;
    let k_hi = ((hi / d_omega) + 0.5).floor() as usize;
    let mut lines = Vec::with_capacity(k_hi + 1 - k_lo);
    for k in k_lo..=k_hi {
        let phase = TAU * rng.random::<f64>();
        let a = lo.max((k as f64 - 0.5) * d_omega);
        let b = hi.min((k as f64 + 0.5) * d_omega);
        if b > a {
            // A_k = √(2·S̄_k·ΔΩ_k) with S̄_k·ΔΩ_k = ∫ S over the line's band.
            let amplitude = (2.0 * gauss_legendre_5(|w| spectrum.psd(w), a, b)).sqrt();
            lines.push(Line {
                k,
                amplitude,
                phase,
            });
        }
    }
    let info = SampleInfo {
        spectrum,
        omega_min_rad_per_m: lo,
        omega_max_rad_per_m: hi,
        line_spacing_rad_per_m: d_omega,
        lines: lines.len(),
        period_m: period,
        blocks: 1,
        overlap_m: 0.0,
        target_variance_m2: spectrum.variance_in_band(lo, hi),
        seed: s.seed,
    };
    (lines, info)
}

/// Points per block of a long sample (2¹⁶: 6.55 km at the default 0.1 m spacing). A sample
/// whose period fits in one block is one inverse FFT; a longer one is made block by block, so
/// the FFT's working memory stays that of one block whatever the distance.
pub const BLOCK_POINTS: usize = 1 << 16;

/// Block and overlap lengths (points) of a long sample at spacing `dx`: a block holds at least
/// eight longest wavelengths (a power of two, at least [`BLOCK_POINTS`]), and neighbours are
/// cross-faded over two longest wavelengths, so every wavelength of the band passes the join
/// within a slowly varying window.
fn block_layout(max_wavelength_m: f64, dx: f64) -> (usize, usize) {
    let longest = (max_wavelength_m / dx).ceil() as usize;
    let block = (8 * longest).next_power_of_two().max(BLOCK_POINTS);
    (block, 2 * longest)
}

/// One inverse real FFT of the lines of one period, reused across blocks.
struct PeriodSynthesis {
    fft: std::sync::Arc<dyn realfft::ComplexToReal<f64>>,
    spectrum_in: Vec<Complex<f64>>,
    values: Vec<f64>,
}

impl PeriodSynthesis {
    fn new(m: usize) -> Self {
        let fft = RealFftPlanner::<f64>::new().plan_fft_inverse(m);
        let spectrum_in = fft.make_input_vec();
        let values = fft.make_output_vec();
        PeriodSynthesis {
            fft,
            spectrum_in,
            values,
        }
    }

    /// Σ A·cos(Ω_k·x_j + φ_k) at the `m` grid points of one period.
    fn evaluate(&mut self, lines: &[Line], dx: f64) -> Result<&[f64]> {
        self.spectrum_in.fill(Complex::new(0.0, 0.0));
        for line in lines {
            // c2r computes Σ_k X_k e^{+2πijk/M} over the full Hermitian spectrum, i.e.
            // X_0 + 2·Re Σ_{k≥1} X_k e^{…}: X_k = (A/2)e^{iφ} gives Σ A·cos(Ω_k x_j + φ).
            self.spectrum_in[line.k] = Complex::from_polar(0.5 * line.amplitude, line.phase);
        }
        self.fft
            .process(&mut self.spectrum_in, &mut self.values)
            .map_err(|e| Error::invalid("spacing_m", dx, format!("inverse FFT failed: {e}")))?;
        Ok(&self.values)
    }
}

/// A sample of `intervals + 1` points made of independent periodic blocks of `block` points,
/// each joined to the one before over `overlap` points by `cos θ·z_prev + sin θ·z_next`,
/// θ = ½π·(i + ½)/overlap: the weights' squares sum to 1, so for independent blocks the
/// variance is the band integral at every point, and the join has no step.
fn blocked_sample(
    spectrum: IrregularitySpectrum,
    s: &SampleSettings,
    intervals: usize,
    dx: f64,
    block: usize,
    overlap: usize,
) -> Result<(Vec<f64>, SampleInfo)> {
    debug_assert!(overlap > 0 && overlap < block);
    let points = intervals + 1;
    let stride = block - overlap;
    let blocks = 1 + (points.saturating_sub(block)).div_ceil(stride);
    let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
    let mut synthesis = PeriodSynthesis::new(block);
    let mut z = vec![0.0; points];
    let mut info = None;
    for b in 0..blocks {
        let (lines, block_info) = lines_of_period(spectrum, s, block, dx, &mut rng);
        info.get_or_insert(block_info);
        let values = synthesis.evaluate(&lines, dx)?;
        let start = b * stride;
        for (i, &v) in values.iter().enumerate().take(points - start) {
            let g = start + i;
            z[g] = if b > 0 && i < overlap {
                let theta = 0.5 * PI * (i as f64 + 0.5) / overlap as f64;
                z[g] * theta.cos() + v * theta.sin()
            } else {
                v
            };
        }
    }
    let mut info = info.expect("at least one block");
    info.blocks = blocks;
    info.overlap_m = overlap as f64 * dx;
    Ok((z, info))
}

/// How positions map to stored points.
#[derive(Debug, Clone)]
enum Lookup {
    /// Zero elevation everywhere.
    Flat,
    /// Points at `x0 + i·dx`.
    Uniform { x0: f64, inv_dx: f64, dx: f64 },
    /// Arbitrary increasing positions with a bucket index: `bucket[b]` is the last point at or
    /// before `x0 + b·h`.
    Table {
        x: Vec<f64>,
        bucket: Vec<u32>,
        x0: f64,
        inv_h: f64,
    },
}

/// A vertical rail-top profile, elevation positive **downward** (m), as a function of track
/// position x (m), piecewise linear between stored points.
///
/// [`elevation_at`](Self::elevation_at) is O(1) and allocation-free: the time loop calls it for
/// every wheel at every step. **Outside the stored range the elevation is held at the end
/// value** (continuous, so no artificial step excites the contact; the generated samples start at
/// 0 when faded in). A run must not rely on that: call [`ensure_covers`](Self::ensure_covers) at
/// set-up, which fails with a clear message when the wheels' path is longer than the profile.
#[derive(Debug, Clone)]
pub struct IrregularityProfile {
    lookup: Lookup,
    z: Vec<f64>,
    info: Option<SampleInfo>,
}

impl IrregularityProfile {
    /// A perfectly smooth track: zero everywhere, covers any run.
    pub fn flat() -> Self {
        IrregularityProfile {
            lookup: Lookup::Flat,
            z: Vec::new(),
            info: None,
        }
    }

    /// A random sample of `spectrum` on `[0, length_m]` (see the module documentation for the
    /// method, normalisation and seed use). Errors name the [`SampleSettings`] field.
    pub fn from_spectrum(
        spectrum: IrregularitySpectrum,
        settings: &SampleSettings,
    ) -> Result<Self> {
        let (dx, intervals, m) = grid(spectrum, settings)?;
        let (values, info) = if m <= BLOCK_POINTS {
            let h = harmonics(spectrum, settings)?;
            let mut synthesis = PeriodSynthesis::new(m);
            let one_period = synthesis.evaluate(&h.lines, dx)?;
            // One period holds M points; the point at x = M·Δx (when kept) repeats x = 0.
            let values: Vec<f64> = (0..=intervals).map(|j| one_period[j % m]).collect();
            (values, h.info)
        } else {
            let (block, overlap) = block_layout(settings.max_wavelength_m, dx);
            blocked_sample(spectrum, settings, intervals, dx, block, overlap)?
        };
        let mut profile = IrregularityProfile {
            lookup: Lookup::Uniform {
                x0: 0.0,
                inv_dx: 1.0 / dx,
                dx,
            },
            z: values,
            info: Some(info),
        };
        profile.apply_fade_in(&settings.fade_in);
        Ok(profile)
    }

    /// A measured profile from `(position m, elevation m positive down)` points: at least 2,
    /// finite, strictly increasing positions. Errors are reported on `key` (the caller's name for
    /// the data, e.g. `track.irregularity.file`). Evenly spaced points (to 10⁻⁹ of the spacing)
    /// are stored as a uniform grid; others get a bucket index with bucket width
    /// `max(smallest spacing, span/(4n))`, so a lookup scans at most a few points unless the data
    /// are very unevenly spaced.
    pub fn from_points(key: &str, points: &[(f64, f64)]) -> Result<Self> {
        if points.len() < 2 {
            return Err(Error::invalid(
                key,
                format!("{} points", points.len()),
                "a measured profile needs at least 2 points (position m, elevation m)",
            ));
        }
        for (i, &(x, z)) in points.iter().enumerate() {
            if !x.is_finite() || !z.is_finite() {
                return Err(Error::invalid(
                    key,
                    format!("point {} = ({x}, {z})", i + 1),
                    "positions and elevations must be finite numbers (m)",
                ));
            }
            if i > 0 && x <= points[i - 1].0 {
                return Err(Error::invalid(
                    key,
                    format!("point {}: x = {x} m after x = {} m", i + 1, points[i - 1].0),
                    "positions must be strictly increasing (m)",
                ));
            }
        }
        let n = points.len();
        let x0 = points[0].0;
        let span = points[n - 1].0 - x0;
        let dx = span / (n - 1) as f64;
        let z: Vec<f64> = points.iter().map(|p| p.1).collect();
        let uniform = points
            .iter()
            .enumerate()
            .all(|(i, p)| (p.0 - (x0 + i as f64 * dx)).abs() <= 1e-9 * dx);
        let lookup = if uniform {
            Lookup::Uniform {
                x0,
                inv_dx: 1.0 / dx,
                dx,
            }
        } else {
            let x: Vec<f64> = points.iter().map(|p| p.0).collect();
            let min_gap = x
                .windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min);
            let h = min_gap.max(span / (4 * n) as f64);
            let buckets = (span / h).ceil() as usize + 1;
            let mut bucket = Vec::with_capacity(buckets);
            let mut i = 0usize;
            for b in 0..buckets {
                let edge = x0 + b as f64 * h;
                while i + 2 < n && x[i + 1] <= edge {
                    i += 1;
                }
                bucket.push(i as u32);
            }
            Lookup::Table {
                x,
                bucket,
                x0,
                inv_h: 1.0 / h,
            }
        };
        Ok(IrregularityProfile {
            lookup,
            z,
            info: None,
        })
    }

    /// Index `i` of the interval `[x_i, x_{i+1}]` holding `x` and the fraction within it; only
    /// for `x` strictly inside the range (NaN gives a NaN fraction).
    #[inline]
    fn locate(&self, x: f64) -> (usize, f64) {
        match &self.lookup {
            Lookup::Flat => (0, 0.0),
            Lookup::Uniform { x0, inv_dx, .. } => {
                let t = (x - x0) * inv_dx;
                let i = (t as usize).min(self.z.len() - 2);
                (i, t - i as f64)
            }
            Lookup::Table {
                x: xs,
                bucket,
                x0,
                inv_h,
            } => {
                let b = (((x - x0) * inv_h) as usize).min(bucket.len() - 1);
                let mut i = bucket[b] as usize;
                while i + 2 < xs.len() && xs[i + 1] <= x {
                    i += 1;
                }
                while i > 0 && xs[i] > x {
                    i -= 1;
                }
                (i, (x - xs[i]) / (xs[i + 1] - xs[i]))
            }
        }
    }

    /// Elevation at track position `x_m` (m), positive downward, m. O(1), allocation-free.
    /// Held at the end value outside the stored range.
    #[inline]
    pub fn elevation_at(&self, x_m: f64) -> f64 {
        let z = &self.z;
        match &self.lookup {
            Lookup::Flat => return 0.0,
            Lookup::Uniform { x0, inv_dx, .. } => {
                // Fast path of generated samples: one multiply, one truncation, one lerp.
                let t = (x_m - x0) * inv_dx;
                let last = z.len() - 1;
                if t <= 0.0 {
                    return z[0];
                }
                if t >= last as f64 {
                    return z[last];
                }
                let i = t as usize;
                let (a, b) = (z[i], z[i + 1]);
                return a + (t - i as f64) * (b - a);
            }
            Lookup::Table { .. } => {}
        }
        if x_m <= self.start_m() {
            return self.z[0];
        }
        if x_m >= self.end_m() {
            return self.z[self.z.len() - 1];
        }
        let (i, t) = self.locate(x_m);
        self.z[i] + t * (self.z[i + 1] - self.z[i])
    }

    /// Slope dz/dx of the piecewise-linear profile at `x_m` (dimensionless, positive when the
    /// profile dips further ahead); 0 outside the stored range. O(1), allocation-free.
    #[inline]
    pub fn slope_at(&self, x_m: f64) -> f64 {
        if matches!(self.lookup, Lookup::Flat) || x_m < self.start_m() || x_m >= self.end_m() {
            return 0.0;
        }
        let (i, _) = self.locate(x_m);
        (self.z[i + 1] - self.z[i]) / (self.position(i + 1) - self.position(i))
    }

    /// First stored position, m (−∞ for [`flat`](Self::flat)).
    pub fn start_m(&self) -> f64 {
        match &self.lookup {
            Lookup::Flat => f64::NEG_INFINITY,
            Lookup::Uniform { x0, .. } => *x0,
            Lookup::Table { x, .. } => x[0],
        }
    }

    /// Last stored position, m (+∞ for [`flat`](Self::flat)).
    pub fn end_m(&self) -> f64 {
        match &self.lookup {
            Lookup::Flat => f64::INFINITY,
            Lookup::Uniform { x0, dx, .. } => x0 + (self.z.len() - 1) as f64 * dx,
            Lookup::Table { x, .. } => x[x.len() - 1],
        }
    }

    /// Position of stored point `i`, m.
    pub fn position(&self, i: usize) -> f64 {
        match &self.lookup {
            Lookup::Flat => 0.0,
            Lookup::Uniform { x0, dx, .. } => x0 + i as f64 * dx,
            Lookup::Table { x, .. } => x[i],
        }
    }

    /// Number of stored points (0 for [`flat`](Self::flat)).
    pub fn len(&self) -> usize {
        self.z.len()
    }

    /// True for [`flat`](Self::flat).
    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }

    /// Stored elevations, m, positive downward.
    pub fn elevations(&self) -> &[f64] {
        &self.z
    }

    /// Grid spacing when the points are evenly spaced, m.
    pub fn spacing_m(&self) -> Option<f64> {
        match &self.lookup {
            Lookup::Uniform { dx, .. } => Some(*dx),
            _ => None,
        }
    }

    /// How the sample was generated (`None` for measured and flat profiles).
    pub fn info(&self) -> Option<&SampleInfo> {
        self.info.as_ref()
    }

    /// Multiplies the stored elevations by the fade-in factor of their distance from the start.
    pub fn apply_fade_in(&mut self, fade: &FadeIn) {
        if fade.end_m() <= 0.0 {
            return;
        }
        let start = self.start_m();
        for i in 0..self.z.len() {
            let f = fade.factor(self.position(i) - start);
            // Exactly +0 in the zero part (no −0 from negative samples).
            self.z[i] = if f == 0.0 { 0.0 } else { self.z[i] * f };
        }
    }

    /// Checks that the profile covers track positions `from_m … to_m` (m), e.g. the first wheel's
    /// start to the last wheel's end; errors on `key` otherwise.
    pub fn ensure_covers(&self, key: &str, from_m: f64, to_m: f64) -> Result<()> {
        let tol = 1e-9 * (1.0 + to_m.abs().max(from_m.abs()));
        if from_m >= self.start_m() - tol && to_m <= self.end_m() + tol {
            Ok(())
        } else {
            Err(Error::invalid(
                key,
                format!("profile {} … {} m", self.start_m(), self.end_m()),
                format!(
                    "the run needs track positions {from_m} … {to_m} m; lengthen the irregularity \
                     sample (or the measured data) to cover them"
                ),
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{WelchOptions, welch};

    const FRA6: IrregularitySpectrum = IrregularitySpectrum::FraVertical(FraClass::Class6);
    const GERMAN_LOW: IrregularitySpectrum =
        IrregularitySpectrum::GermanVertical(GermanLevel::LowInterference);

    fn settings(length_m: f64, seed: u64) -> SampleSettings {
        SampleSettings {
            length_m,
            seed,
            ..SampleSettings::default()
        }
    }

    /// Closed forms: FRA `k·A·[1/Ω² − 1/(Ω² + Ω_c²)]` integrates to
    /// `k·A·[−1/Ω − atan(Ω/Ω_c)/Ω_c]`; German `A·Ω_c²/(Ω_c² − Ω_r²)·[1/(Ω² + Ω_r²) − 1/(Ω² + Ω_c²)]`
    /// to `A·Ω_c²/(Ω_c² − Ω_r²)·[atan(Ω/Ω_r)/Ω_r − atan(Ω/Ω_c)/Ω_c]` (partial fractions).
    #[test]
    fn band_variance_matches_closed_forms() {
        let (lo, hi) = (TAU / 50.0, TAU / 0.5);
        let row = FraClass::Class6.row();
        let oc = row.omega_c_rad_per_m;
        let prim =
            |w: f64| 1e-4 * FRA_K * row.a_v_cm2_rad_per_m * (-1.0 / w - (w / oc).atan() / oc);
        let exact = prim(hi) - prim(lo);
        let got = FRA6.variance_in_band(lo, hi);
        assert!((got - exact).abs() < 1e-10 * exact, "{got} vs {exact}");
        // FRA class 6 over 0.5–50 m: RMS 2.30 mm.
        assert!((exact.sqrt() - 2.2989e-3).abs() < 1e-6);

        let (c, r) = (GERMAN_OMEGA_C, GERMAN_OMEGA_R);
        let k = GermanLevel::LowInterference.a_v() * c * c / (c * c - r * r);
        let prim = |w: f64| k * ((w / r).atan() / r - (w / c).atan() / c);
        let exact = prim(hi) - prim(lo);
        let got = GERMAN_LOW.variance_in_band(lo, hi);
        assert!((got - exact).abs() < 1e-10 * exact, "{got} vs {exact}");
    }

    /// Units of the Chinese fit: docs/dynamics.md §5.3 evaluates the CARS 1999 left vertical fit to
    /// ≈ 20 mm²·m at f = 0.1 /m; in m²/(rad/m) that is 20·10⁻⁶/(2π) at Ω = 0.2π. FRA class 6 at
    /// the same point is 0.25·0.0339·Ω_c²/(Ω²(Ω² + Ω_c²)) cm²/(rad/m) = 8.53 mm²·m, below it and
    /// class 5 (52.7 mm²·m) above, as the notes say.
    #[test]
    fn unit_conversions() {
        let w = TAU * 0.1;
        let cn = IrregularitySpectrum::ChineseVertical(ChineseFit::Cars1999Left);
        let mm2_m = cn.psd(w) * TAU * 1e6;
        assert!((mm2_m - 20.03).abs() < 0.01, "{mm2_m}");
        let fra6 = FRA6.psd(w) * TAU * 1e6;
        assert!((fra6 - 8.533).abs() < 0.001, "{fra6}");
        let fra5 = IrregularitySpectrum::FraVertical(FraClass::Class5).psd(w) * TAU * 1e6;
        assert!(fra6 < mm2_m && mm2_m < fra5);
        // FRA classes: rougher (lower) class, larger PSD everywhere.
        for w in [0.1, 1.0, 10.0] {
            let s: Vec<f64> = IrregularitySpectrum::ALL[..6]
                .iter()
                .map(|s| s.psd(w))
                .collect();
            assert!(s.windows(2).all(|p| p[0] > p[1]));
        }
    }

    #[test]
    fn keys_round_trip_and_unknown_key_lists_names() {
        for s in IrregularitySpectrum::ALL {
            assert_eq!(
                IrregularitySpectrum::from_key("spectrum", s.key()).unwrap(),
                s
            );
        }
        let e = IrregularitySpectrum::from_key("track.irregularity.spectrum", "fra-7")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("track.irregularity.spectrum") && e.contains("german-high"),
            "{e}"
        );
    }

    /// The CWR 60 centreline fit has a denominator root at f ≈ 0.024 /m (λ ≈ 42 m) and is
    /// negative beyond: the default 0.5–50 m band is refused, naming max_wavelength_m.
    #[test]
    fn fit_negative_in_band_is_refused() {
        let s = IrregularitySpectrum::ChineseVertical(ChineseFit::Cwr60Centreline);
        let e = s.check_band(0.5, 50.0).unwrap_err().to_string();
        assert!(e.contains("max_wavelength_m"), "{e}");
        assert!(s.check_band(0.5, 30.0).is_ok());
        let e = IrregularityProfile::from_spectrum(s, &SampleSettings::default()).unwrap_err();
        assert!(e.to_string().contains("max_wavelength_m"));
        for s in IrregularitySpectrum::ALL[..11].iter() {
            assert!(s.check_band(0.5, 50.0).is_ok(), "{s}");
        }
    }

    /// The inverse-FFT evaluation equals the direct harmonic sum Σ A·cos(Ω_k·x + φ_k) at the
    /// grid points, and linear interpolation between them stays within 1 % of the RMS.
    #[test]
    fn ifft_equals_direct_harmonic_sum() {
        let s = settings(200.0, 3);
        let h = harmonics(FRA6, &s).unwrap();
        let p = IrregularityProfile::from_spectrum(FRA6, &s).unwrap();
        let d_omega = h.info.line_spacing_rad_per_m;
        let direct = |x: f64| -> f64 {
            h.lines
                .iter()
                .map(|l| l.amplitude * (l.k as f64 * d_omega * x + l.phase).cos())
                .sum()
        };
        let rms = h.info.target_rms_m();
        for j in [0_usize, 1, 17, 1234, 3999, 4000] {
            let x = j as f64 * s.spacing();
            assert!(
                (p.elevation_at(x) - direct(x)).abs() < 1e-9 * rms,
                "j = {j}"
            );
        }
        let mut err2 = 0.0;
        let n = 2000;
        for i in 0..n {
            let x = 0.5 + i as f64 * 0.09713;
            err2 += (p.elevation_at(x) - direct(x)).powi(2);
        }
        assert!((err2 / n as f64).sqrt() < 0.01 * rms);
    }

    /// docs/validation.md "Irregularity": the sample variance equals ∫S dΩ over the band for long
    /// samples, for each spectrum family and several seeds, also when the length is not a whole
    /// number of grid steps. A 3 km sample holds one period of its lines, so the variance is
    /// exact up to the sample's end point, which repeats the start (one point of about
    /// N = 30 000 counted twice: a relative deviation of order 1/N); measured 0.7e-5 to 2.5e-5,
    /// checked below 5e-5.
    #[test]
    fn sample_variance_equals_band_integral() {
        for spectrum in [
            FRA6,
            IrregularitySpectrum::FraVertical(FraClass::Class1),
            GERMAN_LOW,
            IrregularitySpectrum::ChineseVertical(ChineseFit::Cars1999Left),
        ] {
            for seed in [1, 2, 3] {
                let length = if seed == 3 { 2999.97 } else { 3000.0 };
                let p =
                    IrregularityProfile::from_spectrum(spectrum, &settings(length, seed)).unwrap();
                let z = p.elevations();
                let var = z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64;
                let target = p.info().unwrap().target_variance_m2;
                let rel = (var - target).abs() / target;
                assert!(rel < 5e-5, "{spectrum} seed {seed}: {var:e} vs {target:e}");
            }
        }
    }

    /// docs/validation.md "Irregularity": the Welch PSD of a long sample follows the target within its
    /// 95 % confidence band (≥ 90 % of the bins inside; a wrong √2 in the amplitude would put
    /// almost none inside) and the band-averaged ratio is 1 within 3 %.
    #[test]
    fn welch_psd_follows_target() {
        let s = settings(10_000.0, 42);
        let p = IrregularityProfile::from_spectrum(FRA6, &s).unwrap();
        let dx = p.spacing_m().unwrap();
        let psd = welch(p.elevations(), 1.0 / dx, &WelchOptions::new(8192)).unwrap();
        let (lo, hi) = psd.confidence_factors(0.95).unwrap();
        let (f_lo, f_hi) = (2.0 / s.max_wavelength_m, 0.8 / s.min_wavelength_m);
        let (mut inside, mut count, mut ratio_sum) = (0, 0, 0.0);
        for (f, d) in psd.frequency.iter().zip(&psd.density) {
            if *f < f_lo || *f > f_hi {
                continue;
            }
            // m²/(cycle/m) → m²/(rad/m)
            let ratio = d / TAU / FRA6.psd(TAU * f);
            count += 1;
            ratio_sum += ratio;
            if ratio >= lo && ratio <= hi {
                inside += 1;
            }
        }
        let coverage = inside as f64 / count as f64;
        assert!(coverage >= 0.90, "coverage {coverage} over {count} bins");
        let mean_ratio = ratio_sum / count as f64;
        assert!((mean_ratio - 1.0).abs() < 0.03, "mean ratio {mean_ratio}");
    }

    /// A long sample is made of blocks (here 4), and the Welch test above runs on it.
    #[test]
    fn ten_km_sample_is_made_in_blocks() {
        let p = IrregularityProfile::from_spectrum(FRA6, &settings(10_000.0, 42)).unwrap();
        let info = p.info().unwrap();
        assert_eq!(info.blocks, 4);
        assert_eq!(p.len(), 200_001);
        assert!((info.period_m - BLOCK_POINTS as f64 * 0.05).abs() < 1e-9);
        assert!((info.overlap_m - 2.0 * 50.0).abs() < 1e-9);
        // Same seed, same sample; the first block's lines are those of a one-block sample of
        // one block's period (same phases in the same order).
        let q = IrregularityProfile::from_spectrum(FRA6, &settings(10_000.0, 42)).unwrap();
        assert_eq!(p.elevations(), q.elevations());
    }

    /// Small blocks for the block tests: λ 0.5–5 m at 0.05 m, block 1024 points (51.2 m),
    /// cross-fade 200 points (10 m = 2 λ_max), 5 blocks (1024 + 4·824 points).
    fn small_blocks(seed: u64) -> (SampleSettings, Vec<f64>, SampleInfo) {
        let s = SampleSettings {
            length_m: 220.0,
            max_wavelength_m: 5.0,
            seed,
            ..SampleSettings::default()
        };
        let (block, overlap) = (1024, 200);
        let intervals = 1024 + 4 * 824 - 1;
        let (z, info) = blocked_sample(FRA6, &s, intervals, 0.05, block, overlap).unwrap();
        (s, z, info)
    }

    /// Inside a cross-fade the sample is `cos θ·(block b−1's harmonic sum) + sin θ·(block b's)`,
    /// each evaluated directly as Σ A·cos(Ω_k·x + φ_k) on its own block's coordinate, with the
    /// blocks' phases drawn in turn from the seed.
    #[test]
    fn blocks_equal_direct_harmonic_sums_joined_by_the_cross_fade() {
        let (s, z, info) = small_blocks(7);
        assert_eq!(info.blocks, 5);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let blocks: Vec<Vec<Line>> = (0..5)
            .map(|_| lines_of_period(FRA6, &s, 1024, 0.05, &mut rng).0)
            .collect();
        let d_omega = info.line_spacing_rad_per_m;
        let sum = |lines: &[Line], i: usize| -> f64 {
            let x = i as f64 * 0.05;
            lines
                .iter()
                .map(|l| l.amplitude * (l.k as f64 * d_omega * x + l.phase).cos())
                .sum()
        };
        let rms = info.target_rms_m();
        let stride = 1024 - 200;
        for g in [
            0_usize, 500, 823, 824, 900, 1023, 1024, 2000, 3296, 3495, 4319,
        ] {
            let b = (g / stride).min(4);
            let i = g - b * stride;
            let expected = if b > 0 && i < 200 {
                let theta = 0.5 * PI * (i as f64 + 0.5) / 200.0;
                theta.cos() * sum(&blocks[b - 1], i + stride) + theta.sin() * sum(&blocks[b], i)
            } else {
                sum(&blocks[b], i)
            };
            assert!((z[g] - expected).abs() < 1e-9 * rms, "point {g}");
        }
    }

    /// The cross-fade keeps the variance and the roughness: over 400 seeds, the mean square in
    /// the cross-fades is the band integral ∫S dΩ within 4 % (weights summing to 1 instead of
    /// their squares would give 2/3 of it), and the mean square of the point-to-point
    /// differences there equals that inside the blocks within 4 % (a hard switch between blocks
    /// would add a step of about √2·RMS at each join).
    #[test]
    fn cross_fades_keep_variance_and_roughness() {
        let stride = 1024 - 200;
        let (mut fade_z2, mut fade_d2, mut inner_d2) = (0.0, 0.0, 0.0);
        let (mut n_fade, mut n_inner) = (0usize, 0usize);
        let mut target = 0.0;
        for seed in 0..400 {
            let (_, z, info) = small_blocks(seed);
            target = info.target_variance_m2;
            for g in 0..z.len() - 1 {
                let (b, i) = (g / stride, g % stride);
                let d2 = (z[g + 1] - z[g]).powi(2);
                if b >= 1 && b < info.blocks && i < 200 {
                    fade_z2 += z[g] * z[g];
                    fade_d2 += d2;
                    n_fade += 1;
                } else {
                    inner_d2 += d2;
                    n_inner += 1;
                }
            }
        }
        let variance_ratio = fade_z2 / n_fade as f64 / target;
        assert!((variance_ratio - 1.0).abs() < 0.04, "{variance_ratio}");
        let roughness_ratio = (fade_d2 / n_fade as f64) / (inner_d2 / n_inner as f64);
        assert!((roughness_ratio - 1.0).abs() < 0.04, "{roughness_ratio}");
    }

    #[test]
    fn deterministic_for_a_seed() {
        let a = IrregularityProfile::from_spectrum(GERMAN_LOW, &settings(500.0, 9)).unwrap();
        let b = IrregularityProfile::from_spectrum(GERMAN_LOW, &settings(500.0, 9)).unwrap();
        let c = IrregularityProfile::from_spectrum(GERMAN_LOW, &settings(500.0, 10)).unwrap();
        assert!(
            a.elevations()
                .iter()
                .zip(b.elevations())
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
        assert!(
            a.elevations()
                .iter()
                .zip(c.elevations())
                .any(|(x, y)| x != y)
        );
        assert_eq!(a.len(), 10_001);
        assert!((a.end_m() - 500.0).abs() < 1e-9);
    }

    /// Fade-in: zero over `zero_m`, the ramp shape over `ramp_m`, untouched beyond.
    #[test]
    fn fade_in() {
        let plain = IrregularityProfile::from_spectrum(FRA6, &settings(400.0, 5)).unwrap();
        for shape in [FadeShape::Linear, FadeShape::Cosine] {
            let mut s = settings(400.0, 5);
            s.fade_in = FadeIn {
                zero_m: 40.0,
                ramp_m: 40.0,
                shape,
            };
            let faded = IrregularityProfile::from_spectrum(FRA6, &s).unwrap();
            assert_eq!(faded.elevation_at(-1.0), 0.0);
            assert_eq!(faded.elevation_at(39.9), 0.0);
            let x = 50.0; // a quarter into the ramp
            let f = match shape {
                FadeShape::Linear => 0.25,
                FadeShape::Cosine => 0.5 * (1.0 - (0.25 * PI).cos()),
            };
            assert!((faded.elevation_at(x) - f * plain.elevation_at(x)).abs() < 1e-15);
            assert_eq!(faded.elevation_at(123.4), plain.elevation_at(123.4));
        }
        let mut s = settings(400.0, 5);
        s.fade_in.zero_m = 10.0;
        let e = IrregularityProfile::from_spectrum(FRA6, &s).unwrap_err();
        assert!(e.to_string().contains("fade_in.ramp_m"));
    }

    #[test]
    fn settings_are_validated_with_keys() {
        type Change = fn(&mut SampleSettings);
        let cases: [(Change, &str); 6] = [
            (|s| s.length_m = -1.0, "length_m"),
            (|s| s.min_wavelength_m = f64::NAN, "min_wavelength_m"),
            (|s| s.max_wavelength_m = 0.3, "max_wavelength_m"),
            (|s| s.spacing_m = Some(0.2), "spacing_m"),
            (|s| s.spacing_m = Some(1e-6), "spacing_m"),
            (|s| s.fade_in.ramp_m = 2000.0, "fade_in.ramp_m"),
        ];
        for (change, key) in cases {
            let mut s = SampleSettings::default();
            change(&mut s);
            match IrregularityProfile::from_spectrum(FRA6, &s) {
                Err(Error::InvalidInput { key: k, .. }) => assert_eq!(k, key),
                other => panic!("{key}: {other:?}"),
            }
        }
    }

    /// Measured points: validation errors carry the caller's key; linear interpolation on
    /// uneven spacing; end values held outside; uniform data detected.
    #[test]
    fn measured_profile() {
        let key = "track.irregularity.file";
        for bad in [
            vec![(0.0, 0.0)],
            vec![(0.0, 0.0), (0.0, 1.0)],
            vec![(0.0, 0.0), (1.0, f64::NAN)],
            vec![(0.0, 0.0), (2.0, 1.0), (1.0, 0.0)],
        ] {
            match IrregularityProfile::from_points(key, &bad) {
                Err(Error::InvalidInput { key: k, .. }) => assert_eq!(k, key),
                other => panic!("{other:?}"),
            }
        }
        let pts = [
            (1.0, 0.0),
            (1.1, 1e-3),
            (3.0, -1e-3),
            (3.05, 0.0),
            (10.0, 2e-3),
        ];
        let p = IrregularityProfile::from_points(key, &pts).unwrap();
        assert_eq!(p.spacing_m(), None);
        assert_eq!(p.elevation_at(0.0), 0.0);
        assert_eq!(p.elevation_at(11.0), 2e-3);
        assert!((p.elevation_at(1.05) - 0.5e-3).abs() < 1e-15);
        assert!((p.elevation_at(2.05) - 0.0).abs() < 1e-15);
        assert!((p.elevation_at(3.025) + 0.5e-3).abs() < 1e-15);
        assert!((p.elevation_at(6.525) - 1e-3).abs() < 1e-15);
        for &(x, z) in &pts {
            assert_eq!(p.elevation_at(x), z);
        }
        assert!((p.slope_at(2.0) + 2e-3 / 1.9).abs() < 1e-12);
        assert!(p.ensure_covers("run", 1.0, 10.0).is_ok());
        assert!(p.ensure_covers("run", 1.0, 10.5).is_err());
        assert!(p.elevation_at(f64::NAN).is_nan());

        let even: Vec<(f64, f64)> = (0..11).map(|i| (i as f64 * 0.25, (i * i) as f64)).collect();
        let q = IrregularityProfile::from_points(key, &even).unwrap();
        assert_eq!(q.spacing_m(), Some(0.25));
        assert!((q.elevation_at(0.375) - 2.5).abs() < 1e-12);

        let flat = IrregularityProfile::flat();
        assert_eq!(flat.elevation_at(123.0), 0.0);
        assert!(flat.ensure_covers("run", -1e6, 1e6).is_ok());
    }
}

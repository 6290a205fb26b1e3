//! `locodyn bearing` subcommands: ISO 281 / ISO 76 ratings and kinematic factors (`rating`),
//! ISO 281 / Lundberg–Palmgren / ISO/TS 16281 lives from a constant load or a load history
//! (`life`), and the list of bearing presets (`presets`).

use crate::exit::user_error;
use crate::params::{default_of, flag_error};
use anyhow::Context;
use clap::{Subcommand, ValueEnum};
use locodyn::bearing::calculator::{
    self, BearingInput, GeometryReport, HistoryLifeReport, LifeInput, LoadHistory, LubricationKind,
    MinerReport, RatingInput,
};
use locodyn::bearing::load_distribution::StiffnessModel;
use locodyn::bearing::presets::{self, ClearanceClass};
use locodyn::case::{InlineBearingGeometry, MotorBearingsParams};
use locodyn::life::iso281::{Cleanliness, life_hours};
use locodyn::life::iso16281::RollerProfile;
use locodyn::life::lundberg_palmgren::RotatingRing;
use locodyn::life::miner::DutyCycle;
use std::path::{Path, PathBuf};

/// Arguments of `locodyn bearing`.
#[derive(Debug, clap::Args)]
pub struct BearingArgs {
    #[command(subcommand)]
    command: BearingCommand,
}

#[derive(Debug, Subcommand)]
enum BearingCommand {
    /// ISO 281 C_r, ISO 76 C_0r, ISO 281 Annex B C_u and the kinematic frequency factors.
    Rating(Box<RatingArgs>),
    /// Rating lives: ISO 281 L_10 / L_10h / L_nm, Lundberg–Palmgren L_10, ISO/TS 16281 L_10r,
    /// for a constant radial load or a load history (Miner's rule).
    Life(Box<LifeArgs>),
    /// Lists the bearing presets with their sources.
    Presets(PresetsArgs),
}

/// Which bearing: a preset or the internal geometry.
#[derive(Debug, clap::Args)]
struct GeometryArgs {
    /// Bearing preset, e.g. NU214EG15 (see `locodyn bearing presets`). Excludes the geometry
    /// flags.
    #[arg(long)]
    preset: Option<String>,
    /// Number of rollers per row Z [count, 3..=200].
    #[arg(long)]
    z: Option<usize>,
    /// Roller diameter D_we [mm].
    #[arg(long = "dw-mm")]
    dw_mm: Option<f64>,
    /// Effective roller contact length L_we [mm].
    #[arg(long = "lwe-mm")]
    lwe_mm: Option<f64>,
    /// Overall roller length L_w [mm] (default: L_we).
    #[arg(long = "lw-mm")]
    lw_mm: Option<f64>,
    /// Pitch diameter of the roller set D_pw [mm].
    #[arg(long = "dpw-mm")]
    dpw_mm: Option<f64>,
    /// Number of roller rows i [count, 1..=8].
    #[arg(long, default_value_t = InlineBearingGeometry::default().rows)]
    rows: usize,
    /// Nominal contact angle α [degrees, 0 ≤ α < 45; 0 for NU/NJ/N].
    #[arg(long = "contact-angle-deg", default_value_t = 0.0)]
    contact_angle_deg: f64,
    /// Bore diameter d [mm] (needed with --clearance-class when no preset is given).
    #[arg(long = "bore-mm")]
    bore_mm: Option<f64>,
    /// Diametral radial operating clearance [µm, ≥ 0] (default 0).
    #[arg(long = "clearance-um", conflicts_with = "clearance_class")]
    clearance_um: Option<f64>,
    /// Radial clearance group (ISO 5753-1, unmounted, mid value of the range for the bore) —
    /// the operating clearance after fits is usually smaller.
    #[arg(long = "clearance-class", value_enum)]
    clearance_class: Option<ClearanceArg>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ClearanceArg {
    C2,
    Cn,
    C3,
    C4,
    C5,
}

impl From<ClearanceArg> for ClearanceClass {
    fn from(c: ClearanceArg) -> Self {
        match c {
            ClearanceArg::C2 => ClearanceClass::C2,
            ClearanceArg::Cn => ClearanceClass::CN,
            ClearanceArg::C3 => ClearanceClass::C3,
            ClearanceArg::C4 => ClearanceClass::C4,
            ClearanceArg::C5 => ClearanceClass::C5,
        }
    }
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
struct RatingArgs {
    #[command(flatten)]
    geometry: GeometryArgs,
    /// Inner-ring speed for the frequencies in Hz [r/min] (optional; factors are always shown).
    #[arg(long = "speed-rpm")]
    speed_rpm: Option<f64>,
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum CleanlinessArg {
    Extreme,
    High,
    Normal,
    Slight,
    Typical,
    Severe,
    VerySevere,
}

impl From<CleanlinessArg> for Cleanliness {
    fn from(c: CleanlinessArg) -> Self {
        match c {
            CleanlinessArg::Extreme => Cleanliness::Extreme,
            CleanlinessArg::High => Cleanliness::High,
            CleanlinessArg::Normal => Cleanliness::Normal,
            CleanlinessArg::Slight => Cleanliness::Slight,
            CleanlinessArg::Typical => Cleanliness::Typical,
            CleanlinessArg::Severe => Cleanliness::Severe,
            CleanlinessArg::VerySevere => Cleanliness::VerySevere,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum LubricationArg {
    /// e_C from the ISO 281 Annex A grease formula (depends on κ and D_pw).
    Grease,
    /// e_C as the middle of the ISO 281 guide range for the cleanliness level.
    Oil,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum StiffnessArg {
    /// ISO/TS 16281: 35 948·L_we^(8/9) N/mm^(10/9).
    Iso16281,
    /// Palmgren, inner and outer contact in series.
    Palmgren,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ProfileArg {
    /// ISO/TS 16281 default logarithmic crowning.
    Logarithmic,
    /// Straight roller without crowning.
    Straight,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum RotatingArg {
    /// Inner ring rotates relative to the load (motor rotor).
    Inner,
    /// Outer ring rotates relative to the load.
    Outer,
}

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
struct LifeArgs {
    #[command(flatten)]
    geometry: GeometryArgs,
    /// Constant radial load F_r on the bearing [N, > 0] (P = F_r for α = 0).
    #[arg(long = "radial-load-n", required_unless_present = "load_history")]
    radial_load_n: Option<f64>,
    /// Constant inner-ring speed relative to the outer ring [r/min, > 0].
    #[arg(long = "speed-rpm", required_unless_present = "load_history")]
    speed_rpm: Option<f64>,
    /// Load history CSV with header `time_s,fx_n,fz_n,speed_rpm` [s, N, N, r/min]; each row's
    /// values hold until the next row's time (Miner's rule per row interval).
    #[arg(long = "load-history", conflicts_with_all = ["radial_load_n", "speed_rpm"])]
    load_history: Option<PathBuf>,
    /// Vehicle speed for the life mileage of a load history [km/h, > 0] (optional).
    #[arg(long = "vehicle-speed-kmh", requires = "load_history")]
    vehicle_speed_kmh: Option<f64>,
    /// Write the load history's duty cycle (load bins, time fraction, mean speed) to this CSV.
    #[arg(long = "duty-cycle-out", requires = "load_history")]
    duty_cycle_out: Option<PathBuf>,
    /// Number of load bins of the duty cycle [count, 1..=10000].
    #[arg(long = "duty-cycle-bins", default_value_t = 20)]
    duty_cycle_bins: usize,
    /// Kinematic viscosity of the (base) oil at operating temperature [mm²/s]; enables a_ISO
    /// and L_nm.
    #[arg(long = "viscosity-mm2s")]
    viscosity_mm2s: Option<f64>,
    /// Contamination level for e_C (ISO 281).
    #[arg(long, value_enum, default_value = "normal")]
    cleanliness: CleanlinessArg,
    /// Lubrication type, selects how e_C follows from the cleanliness level.
    #[arg(long, value_enum, default_value = "grease")]
    lubrication: LubricationArg,
    /// Contamination factor e_C given directly [dimensionless, 0..=1]; overrides --cleanliness.
    #[arg(long = "ec")]
    ec: Option<f64>,
    /// The lubricant has effective EP additives (ISO 281 rule: κ < 1 → κ = 1, a_ISO ≤ 3).
    #[arg(long = "ep-additives")]
    ep_additives: bool,
    /// Reliability for a_1 [%, 90..=99.95].
    #[arg(long = "reliability-percent", default_value_t = default_of::<MotorBearingsParams>("reliability_percent"))]
    reliability_percent: f64,
    /// Lundberg–Palmgren capacity factor λ [dimensionless, (0, 1.5]]; default b_m·λν = 0.913.
    #[arg(long, default_value_t = default_of::<MotorBearingsParams>("lundberg_palmgren_lambda"))]
    lambda: f64,
    /// Roller stiffness model of the load distribution.
    #[arg(long, value_enum, default_value = "iso16281")]
    stiffness: StiffnessArg,
    /// Ring that rotates relative to the load.
    #[arg(long, value_enum, default_value = "inner")]
    rotating: RotatingArg,
    /// ISO/TS 16281 laminae per roller [count, 1..=1000].
    #[arg(long, default_value_t = 30)]
    laminae: usize,
    /// ISO/TS 16281 roller profile.
    #[arg(long, value_enum, default_value = "logarithmic")]
    profile: ProfileArg,
    /// ISO/TS 16281 misalignment of the inner ring in the load plane [mrad, |Θ| ≤ 10].
    #[arg(long = "tilt-mrad", default_value_t = 0.0)]
    tilt_mrad: f64,
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, clap::Args)]
struct PresetsArgs {
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `locodyn bearing`.
pub fn run(args: BearingArgs) -> anyhow::Result<()> {
    match args.command {
        BearingCommand::Rating(a) => run_rating(*a),
        BearingCommand::Life(a) => run_life(*a),
        BearingCommand::Presets(a) => run_presets(a),
    }
}

fn bearing_input(a: &GeometryArgs) -> BearingInput {
    BearingInput {
        preset: a.preset.clone(),
        z: a.z,
        dw_mm: a.dw_mm,
        lwe_mm: a.lwe_mm,
        lw_mm: a.lw_mm,
        dpw_mm: a.dpw_mm,
        rows: a.rows,
        contact_angle_deg: a.contact_angle_deg,
        bore_mm: a.bore_mm,
        clearance_um: a.clearance_um,
        clearance_class: a.clearance_class.map(Into::into),
    }
}

fn life_input(a: &LifeArgs) -> LifeInput {
    LifeInput {
        bearing: bearing_input(&a.geometry),
        radial_load_n: a.radial_load_n,
        speed_rpm: a.speed_rpm,
        vehicle_speed_kmh: a.vehicle_speed_kmh,
        duty_cycle_bins: a.duty_cycle_bins,
        viscosity_mm2s: a.viscosity_mm2s,
        cleanliness: a.cleanliness.into(),
        lubrication: match a.lubrication {
            LubricationArg::Grease => LubricationKind::Grease,
            LubricationArg::Oil => LubricationKind::Oil,
        },
        ec: a.ec,
        ep_additives: a.ep_additives,
        reliability_percent: a.reliability_percent,
        lambda: a.lambda,
        stiffness: match a.stiffness {
            StiffnessArg::Iso16281 => StiffnessModel::Iso16281,
            StiffnessArg::Palmgren => StiffnessModel::Palmgren,
        },
        rotating: match a.rotating {
            RotatingArg::Inner => RotatingRing::Inner,
            RotatingArg::Outer => RotatingRing::Outer,
        },
        laminae: a.laminae,
        profile: match a.profile {
            ProfileArg::Logarithmic => RollerProfile::Logarithmic,
            ProfileArg::Straight => RollerProfile::Straight,
        },
        tilt_mrad: a.tilt_mrad,
    }
}

fn run_rating(a: RatingArgs) -> anyhow::Result<()> {
    let input = RatingInput {
        bearing: bearing_input(&a.geometry),
        speed_rpm: a.speed_rpm,
    };
    let r = calculator::rating(&input).map_err(flag_error::<RatingInput>)?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    outln!("Bearing: {}", r.bearing);
    print_geometry(&r.geometry);
    outln!("Ratings (from the geometry)");
    outln!("  γ = Dw·cos α/Dpw             {:.6}", r.gamma);
    outln!("  f_c (ISO 281 table)          {:.3}", r.fc);
    let dev = |x: f64, c: Option<f64>| match c {
        Some(c) => format!(
            "   catalogue {:.1} kN ({:+.2} %)",
            c / 1e3,
            (x / c - 1.0) * 100.0
        ),
        None => String::new(),
    };
    let p = r.preset.as_ref();
    outln!(
        "  C_r  (ISO 281, b_m = 1.1)    {:8.2} kN{}",
        r.dynamic_rating_n / 1e3,
        dev(
            r.dynamic_rating_n,
            p.and_then(|p| p.catalogue_dynamic_rating_n)
        )
    );
    outln!(
        "  C_0r (ISO 76)                {:8.2} kN{}",
        r.static_rating_n / 1e3,
        dev(
            r.static_rating_n,
            p.and_then(|p| p.catalogue_static_rating_n)
        )
    );
    outln!(
        "  C_u  (ISO 281 Annex B)       {:8.2} kN{}",
        r.fatigue_limit_n / 1e3,
        dev(
            r.fatigue_limit_n,
            p.and_then(|p| p.catalogue_fatigue_limit_n)
        )
    );
    let k = &r.factors_per_shaft_frequency;
    outln!("Kinematic factors (× shaft frequency, outer ring fixed, pure rolling)");
    outln!("  FTF (cage)                   {:.4}", k.ftf);
    outln!("  BPFO (outer race pass)       {:.4}", k.bpfo);
    outln!("  BPFI (inner race pass)       {:.4}", k.bpfi);
    outln!("  BSF (roller spin)            {:.4}", k.bsf);
    outln!("  2·BSF (roller defect)        {:.4}", k.two_bsf);
    if let Some(f) = &r.frequencies_hz {
        outln!(
            "Frequencies at {} r/min (shaft {:.3} Hz)",
            f.speed_rpm,
            f.shaft
        );
        outln!(
            "  FTF {:.3} Hz  BPFO {:.3} Hz  BPFI {:.3} Hz  BSF {:.3} Hz  2·BSF {:.3} Hz",
            f.ftf,
            f.bpfo,
            f.bpfi,
            f.bsf,
            f.two_bsf
        );
    }
    if let Some(p) = p {
        outln!("Source: {}", p.source);
    }
    Ok(())
}

fn print_geometry(g: &GeometryReport) {
    outln!(
        "  Z = {}, i = {}, Dw = {} mm, Lw = {} mm, Lwe = {} mm, Dpw = {} mm, α = {}°, clearance = {} µm",
        g.roller_count,
        g.rows,
        g.roller_diameter_mm,
        g.roller_length_mm,
        g.effective_length_mm,
        g.pitch_diameter_mm,
        g.contact_angle_deg,
        g.diametral_clearance_um
    );
}

fn run_life(a: LifeArgs) -> anyhow::Result<()> {
    let input = life_input(&a);
    if let Some(path) = &a.load_history {
        return run_history(&a, &input, path);
    }
    let r = calculator::life(&input).map_err(flag_error::<LifeInput>)?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    let (f, n) = (r.radial_load_n, r.speed_rpm);
    outln!("Bearing: {}", r.bearing);
    print_geometry(&r.geometry);
    outln!(
        "  C_r = {:.2} kN, C_0r = {:.2} kN, C_u = {:.2} kN (ISO 281/76 from the geometry)",
        r.dynamic_rating_n / 1e3,
        r.static_rating_n / 1e3,
        r.fatigue_limit_n / 1e3
    );
    outln!("Load: F_r = {f} N at {n} r/min");
    let iso = &r.iso281;
    outln!("ISO 281");
    outln!(
        "  L_10   {:>14.4} Mrev   L_10h {:>14.1} h",
        iso.l10_mrev,
        iso.l10h_h
    );
    outln!(
        "  a_1 = {} (reliability {} %)",
        iso.a1,
        a.reliability_percent
    );
    match (iso.kappa, iso.ec, iso.a_iso) {
        (Some(kappa), Some(ec), Some(a_iso)) => outln!(
            "  ν_1 = {:.3} mm²/s, κ = {kappa:.4}, e_C = {ec:.4}, a_ISO = {a_iso:.4}",
            iso.reference_viscosity_mm2s
        ),
        _ => outln!(
            "  a_ISO = 1 (give --viscosity-mm2s for a_ISO; ν_1 = {:.3} mm²/s)",
            iso.reference_viscosity_mm2s
        ),
    }
    outln!(
        "  L_nm   {:>14.4} Mrev   L_nmh {:>14.1} h",
        iso.lnm_mrev,
        iso.lnm_h
    );
    let lp = &r.lundberg_palmgren;
    outln!("Lundberg–Palmgren (λ = {})", lp.lambda);
    outln!(
        "  Q_ci = {:.0} N, Q_co = {:.0} N; δ_r = {:.2} µm, Q_max = {:.1} N (Q_max·Z/F_r = {:.3}), {} rollers loaded",
        lp.inner_capacity_n,
        lp.outer_capacity_n,
        lp.displacement_um,
        lp.max_roller_load_n,
        lp.qmax_z_over_fr,
        lp.loaded_rollers
    );
    outln!(
        "  Q_e inner = {:.1} N, Q_e outer = {:.1} N; L_i = {:.4} Mrev, L_o = {:.4} Mrev",
        lp.equivalent_load_inner_n,
        lp.equivalent_load_outer_n,
        lp.inner_life_mrev,
        lp.outer_life_mrev
    );
    outln!(
        "  L_10   {:>14.4} Mrev   L_10h {:>14.1} h",
        lp.l10_mrev,
        lp.l10h_h
    );
    let ts = &r.iso16281;
    outln!("ISO/TS 16281 ({} laminae)", ts.laminae);
    outln!(
        "  δ_r = {:.2} µm, max lamina load {:.1} N, moment {:.3} N·m, P_ref = {:.1} N",
        ts.displacement_um,
        ts.max_lamina_load_n,
        ts.moment_nm,
        ts.p_ref_n
    );
    outln!(
        "  L_10r  {:>14.4} Mrev   L_10rh {:>13.1} h",
        ts.l10r_mrev,
        ts.l10rh_h
    );
    if let Some(l) = ts.lnmr_mrev {
        outln!(
            "  L_nmr  {:>14.4} Mrev   L_nmrh {:>13.1} h",
            l,
            life_hours(l, n)
        );
    }
    Ok(())
}

/// A load history's columns (time s, F_x N, F_z N, speed r/min).
#[derive(Debug, Default)]
struct HistoryColumns {
    time_s: Vec<f64>,
    fx_n: Vec<f64>,
    fz_n: Vec<f64>,
    speed_rpm: Vec<f64>,
}

impl HistoryColumns {
    fn as_history(&self) -> LoadHistory<'_> {
        LoadHistory {
            time_s: &self.time_s,
            fx_n: &self.fx_n,
            fz_n: &self.fz_n,
            speed_rpm: &self.speed_rpm,
        }
    }
}

fn read_history(path: &Path) -> anyhow::Result<HistoryColumns> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| user_error(format!("--load-history = {}: {e}", path.display())))?;
    let headers = rdr
        .headers()
        .map_err(|e| user_error(format!("--load-history = {}: {e}", path.display())))?
        .clone();
    let col = |name: &str| -> anyhow::Result<usize> {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            user_error(format!(
                "--load-history = {}: header must name the columns time_s, fx_n, fz_n, speed_rpm \
                 (s, N, N, r/min); `{name}` is missing (found: {})",
                path.display(),
                headers.iter().collect::<Vec<_>>().join(",")
            ))
        })
    };
    let cols = [
        (col("time_s")?, "time_s", "s"),
        (col("fx_n")?, "fx_n", "N"),
        (col("fz_n")?, "fz_n", "N"),
        (col("speed_rpm")?, "speed_rpm", "r/min"),
    ];
    let mut h = HistoryColumns::default();
    for (i, rec) in rdr.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| {
            user_error(format!(
                "--load-history = {} line {line}: {e}",
                path.display()
            ))
        })?;
        let mut v = [0.0; 4];
        for (slot, (c, name, unit)) in v.iter_mut().zip(cols) {
            let txt = rec.get(c).unwrap_or("");
            *slot = txt
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    user_error(format!(
                        "--load-history = {} line {line}, column {name}: `{txt}` is not a finite \
                         number ({unit})",
                        path.display()
                    ))
                })?;
        }
        h.time_s.push(v[0]);
        h.fx_n.push(v[1]);
        h.fz_n.push(v[2]);
        h.speed_rpm.push(v[3]);
    }
    Ok(h)
}

/// A load-history error: a `column[row]` key names the file's line and column; other input
/// errors name their flag.
fn history_error(err: locodyn::Error, path: &Path, first_line: usize) -> anyhow::Error {
    if let locodyn::Error::InvalidInput { key, value, reason } = &err
        && let Some((column, row)) = key.strip_suffix(']').and_then(|k| k.split_once('['))
        && let Ok(row) = row.parse::<usize>()
    {
        return user_error(format!(
            "--load-history = {} line {}, column {column} = {value}: {reason}",
            path.display(),
            row + first_line
        ));
    }
    if let locodyn::Error::InvalidInput { key, reason, .. } = &err
        && ["time_s", "fx_n", "fz_n", "speed_rpm"].contains(&key.as_str())
    {
        return user_error(format!("--load-history = {}: {reason}", path.display()));
    }
    flag_error::<LifeInput>(err)
}

fn run_history(a: &LifeArgs, input: &LifeInput, path: &Path) -> anyhow::Result<()> {
    // Validate the flags before reading the file.
    input.setup().map_err(flag_error::<LifeInput>)?;
    let rows = read_history(path)?;
    let out = calculator::history_life(input, &rows.as_history())
        .map_err(|e| history_error(e, path, 2))?;
    let mut r = out.report;
    r.load_history = Some(path.display().to_string());
    if let Some(p) = &a.duty_cycle_out {
        write_duty_cycle(p, &out.duty_cycle)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    print_history(&r, a.vehicle_speed_kmh.is_some());
    if let Some(p) = &a.duty_cycle_out {
        outln!("Duty cycle written to {}", p.display());
    }
    Ok(())
}

fn print_history(r: &HistoryLifeReport, with_km: bool) {
    outln!("Bearing: {}", r.bearing);
    print_geometry(&r.geometry);
    outln!(
        "Load history {}: {} intervals over {} s, {:.1} revolutions, ISO equivalent load {:.1} N",
        r.load_history.as_deref().unwrap_or("-"),
        r.intervals,
        r.duration_s,
        r.revolutions,
        r.equivalent_load_n
    );
    if r.rows_with_kappa_below_0_1 > 0 {
        outln!(
            "  note: {} intervals ran so slowly that κ < 0.1 (outside ISO 281); \
             a_ISO = 0.1 (its floor) was used there",
            r.rows_with_kappa_below_0_1
        );
    }
    outln!(
        "  {:<22} {:>12} {:>12} {:>16} {:>14} {:>12}",
        "method",
        "damage D",
        "mean ε",
        "life rev",
        "life h",
        "life km"
    );
    let rows: [(&str, &MinerReport); 4] = [
        ("ISO 281 L_10 (basic)", &r.iso281_basic),
        ("ISO 281 L_nm", &r.iso281),
        ("Lundberg–Palmgren", &r.lundberg_palmgren),
        ("ISO/TS 16281", &r.iso16281),
    ];
    for (name, m) in rows {
        let km = match (with_km, m.life_km) {
            (true, Some(km)) => format!("{km:.4e}"),
            _ => "-".into(),
        };
        outln!(
            "  {:<22} {:>12.4e} {:>12.4e} {:>16.4e} {:>14.4e} {:>12}",
            name,
            m.damage,
            m.mean_damage_ratio,
            m.life_revolutions,
            m.life_h,
            km
        );
    }
}

fn write_duty_cycle(path: &Path, duty: &DutyCycle) -> anyhow::Result<()> {
    let mut w = csv::Writer::from_path(path)
        .with_context(|| format!("cannot write --duty-cycle-out = {}", path.display()))?;
    w.write_record([
        "load_min_n",
        "load_max_n",
        "load_n",
        "time_fraction",
        "mean_speed_rpm",
        "revolutions",
    ])?;
    for b in duty.bins() {
        w.write_record([
            b.load_min_n.to_string(),
            b.load_max_n.to_string(),
            b.load_n.to_string(),
            b.time_fraction.to_string(),
            b.mean_speed_rpm.to_string(),
            b.revolutions.to_string(),
        ])
        .with_context(|| format!("writing --duty-cycle-out = {}", path.display()))?;
    }
    w.flush()
        .with_context(|| format!("writing --duty-cycle-out = {}", path.display()))?;
    Ok(())
}

fn run_presets(a: PresetsArgs) -> anyhow::Result<()> {
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&calculator::preset_list())?
        );
        return Ok(());
    }
    for p in presets::PRESETS {
        outln!(
            "{:<12} {:<36} d×D×B = {}×{}×{} mm, Z = {}, Dw = {} mm, Lwe = {} mm, Dpw = {} mm{}",
            p.name,
            p.designation,
            p.bore_mm,
            p.outside_diameter_mm,
            p.width_mm,
            p.roller_count,
            p.roller_diameter_mm,
            p.effective_length_mm,
            p.pitch_diameter_mm,
            if p.estimate { "  [ESTIMATE]" } else { "" }
        );
        outln!("             source: {}", p.source);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Wrapper {
        #[command(subcommand)]
        cmd: BearingCommand,
    }

    fn parse(args: &[&str]) -> BearingCommand {
        let mut v = vec!["bearing"];
        v.extend_from_slice(args);
        Wrapper::try_parse_from(v).unwrap().cmd
    }

    fn life_args(args: &[&str]) -> LifeArgs {
        match parse(args) {
            BearingCommand::Life(a) => *a,
            _ => unreachable!(),
        }
    }

    #[test]
    fn bad_input_is_a_user_error_naming_the_flag() {
        let bad: [&[&str]; 5] = [
            &[
                "life",
                "--preset",
                "NU999",
                "--radial-load-n",
                "1",
                "--speed-rpm",
                "1",
            ],
            &[
                "life",
                "--z",
                "17",
                "--dw-mm",
                "15",
                "--radial-load-n",
                "1",
                "--speed-rpm",
                "1",
            ],
            &[
                "life",
                "--preset",
                "NU214EG15",
                "--clearance-um",
                "-3",
                "--radial-load-n",
                "1",
                "--speed-rpm",
                "1",
            ],
            &[
                "life",
                "--preset",
                "NU214EG15",
                "--radial-load-n",
                "-5",
                "--speed-rpm",
                "100",
            ],
            &[
                "life",
                "--preset",
                "NU214EG15",
                "--radial-load-n",
                "5000",
                "--speed-rpm",
                "100",
                "--reliability-percent",
                "80",
            ],
        ];
        let want = [
            "--preset",
            "--lwe-mm",
            "--clearance-um",
            "--radial-load-n",
            "--reliability-percent",
        ];
        for (args, flag) in bad.iter().zip(want) {
            let e = run_life(life_args(args)).unwrap_err();
            assert_eq!(crate::exit::code_for(&e), 2);
            let msg = e.to_string();
            assert!(msg.contains(&format!("invalid {flag} = ")), "{msg}");
        }
    }

    #[test]
    fn load_history_errors_name_file_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("h.csv");
        let a = life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--load-history",
            path.to_str().unwrap(),
        ]);
        let mut text = String::from("time_s,fx_n,fz_n,speed_rpm\n");
        for i in 0..=100 {
            text.push_str(&format!("{},0,10000,1500\n", i as f64 * 0.01));
        }
        std::fs::write(&path, text).unwrap();
        run_life(life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--load-history",
            path.to_str().unwrap(),
        ]))
        .unwrap();
        std::fs::write(&path, "t,fx_n,fz_n,speed_rpm\n0,1,1,1\n1,1,1,1\n").unwrap();
        let e = run_life(life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--load-history",
            path.to_str().unwrap(),
        ]))
        .unwrap_err();
        assert_eq!(crate::exit::code_for(&e), 2);
        assert!(e.to_string().contains("time_s"));
        std::fs::write(&path, "time_s,fx_n,fz_n,speed_rpm\n0,1,1,1\n0,1,1,1\n").unwrap();
        let e = run_life(a).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("line 3, column time_s = 0") && msg.contains("increas"),
            "{msg}"
        );
    }
}

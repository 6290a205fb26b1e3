//! `locodyn bearing` subcommands: ISO 281 / ISO 76 ratings and kinematic factors (`rating`),
//! ISO 281 / Lundberg–Palmgren / ISO/TS 16281 lives from a constant load or a load history
//! (`life`), and the list of bearing presets (`presets`).

use crate::exit::user_error;
use crate::params::{check_flag, default_of};
use anyhow::Context;
use clap::{Subcommand, ValueEnum};
use locodyn::bearing::BearingGeometry;
use locodyn::bearing::kinematics::{BearingFrequencies, KinematicFactors};
use locodyn::bearing::load_distribution::{StaticLoadDistribution, StiffnessModel};
use locodyn::bearing::presets::{self, BearingPreset, Clearance, ClearanceClass};
use locodyn::bearing::rating::Ratings;
use locodyn::case::{InlineBearingGeometry, MotorBearingsParams};
use locodyn::life::iso281::{
    Cleanliness, Contamination, Iso281Life, Iso281Params, Lubrication, life_hours,
    reference_viscosity_mm2_s,
};
use locodyn::life::iso16281::{
    Iso16281, Iso16281Options, Iso16281Result, RollerProfile, modified_reference_life_mrev,
};
use locodyn::life::lundberg_palmgren::{LundbergPalmgren, RotatingRing};
use locodyn::life::miner::{DamageAccumulator, DutyCycle};
use locodyn::params::ParamTable;
use serde_json::{Value, json};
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

/// A bearing resolved from the arguments.
struct Bearing {
    label: String,
    preset: Option<&'static BearingPreset>,
    geometry: BearingGeometry,
}

fn finite_positive(flag: &str, v: f64, unit: &str) -> anyhow::Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(user_error(format!(
            "{flag} = {v}: must be a finite number > 0 {unit}"
        )))
    }
}

fn resolve_bearing(a: &GeometryArgs) -> anyhow::Result<Bearing> {
    let any_geometry =
        a.z.is_some() || a.dw_mm.is_some() || a.lwe_mm.is_some() || a.dpw_mm.is_some();
    let clearance_m = |bore: Option<f64>| -> anyhow::Result<f64> {
        if let Some(um) = a.clearance_um {
            if !(um.is_finite() && (0.0..=1000.0).contains(&um)) {
                return Err(user_error(format!(
                    "--clearance-um = {um}: diametral clearance must be in [0, 1000] µm"
                )));
            }
            return Ok(um * 1e-6);
        }
        match a.clearance_class {
            None => Ok(0.0),
            Some(c) => {
                let bore = bore.ok_or_else(|| {
                    user_error("--clearance-class needs the bore: give --bore-mm (mm) or --preset")
                })?;
                Clearance::Class(c.into()).resolve_m(bore).map_err(|e| {
                    user_error(format!("--clearance-class with bore d = {bore} mm: {e}"))
                })
            }
        }
    };
    if let Some(name) = &a.preset {
        if any_geometry {
            return Err(user_error(
                "--preset excludes the geometry flags --z, --dw-mm, --lwe-mm, --dpw-mm",
            ));
        }
        let p = presets::preset(name).ok_or_else(|| {
            user_error(format!(
                "--preset = {name}: unknown bearing; known presets: {}",
                presets::preset_names().join(", ")
            ))
        })?;
        let c = clearance_m(Some(a.bore_mm.unwrap_or(p.bore_mm)))?;
        let geometry = p
            .geometry_with_clearance_m(c)
            .map_err(|e| user_error(format!("--preset {name} with this clearance: {e}")))?;
        return Ok(Bearing {
            label: p.designation.to_string(),
            preset: Some(p),
            geometry,
        });
    }
    let missing: Vec<&str> = [
        ("--z", a.z.is_none()),
        ("--dw-mm", a.dw_mm.is_none()),
        ("--lwe-mm", a.lwe_mm.is_none()),
        ("--dpw-mm", a.dpw_mm.is_none()),
    ]
    .iter()
    .filter(|(_, m)| *m)
    .map(|(f, _)| *f)
    .collect();
    if !missing.is_empty() {
        return Err(user_error(format!(
            "give --preset NAME or the geometry; missing {}",
            missing.join(", ")
        )));
    }
    let z = a.z.unwrap_or(0);
    if !(3..=200).contains(&z) {
        return Err(user_error(format!(
            "--z = {z}: number of rollers must be 3..=200"
        )));
    }
    if !(1..=8).contains(&a.rows) {
        return Err(user_error(format!(
            "--rows = {}: number of roller rows must be 1..=8",
            a.rows
        )));
    }
    let dw = finite_positive("--dw-mm", a.dw_mm.unwrap_or(0.0), "mm")?;
    let lwe = finite_positive("--lwe-mm", a.lwe_mm.unwrap_or(0.0), "mm")?;
    let dpw = finite_positive("--dpw-mm", a.dpw_mm.unwrap_or(0.0), "mm")?;
    let lw = a.lw_mm.unwrap_or(lwe);
    if !(lw.is_finite() && lw >= lwe) {
        return Err(user_error(format!(
            "--lw-mm = {lw}: overall roller length must be ≥ --lwe-mm = {lwe} mm"
        )));
    }
    if dpw <= dw {
        return Err(user_error(format!(
            "--dpw-mm = {dpw}: pitch diameter must exceed --dw-mm = {dw} mm"
        )));
    }
    let alpha = a.contact_angle_deg;
    if !(alpha.is_finite() && (0.0..45.0).contains(&alpha)) {
        return Err(user_error(format!(
            "--contact-angle-deg = {alpha}: must be in [0, 45) degrees"
        )));
    }
    if let Some(b) = a.bore_mm {
        finite_positive("--bore-mm", b, "mm")?;
    }
    let c = clearance_m(a.bore_mm)?;
    let geometry = BearingGeometry::from_mm(z, a.rows, dw, lw, lwe, dpw, alpha, c * 1e3)
        .map_err(|e| user_error(format!("geometry flags: {e}")))?;
    Ok(Bearing {
        label: format!("Z={z} Dw={dw} mm Lwe={lwe} mm Dpw={dpw} mm i={}", a.rows),
        preset: None,
        geometry,
    })
}

fn ratings_of(b: &Bearing) -> anyhow::Result<Ratings> {
    Ratings::from_geometry(&b.geometry).map_err(|e| {
        user_error(format!(
            "ISO 281 rating of {}: {e} (check --dw-mm/--dpw-mm: γ = Dw/Dpw must be 0.01..0.30)",
            b.label
        ))
    })
}

fn run_rating(a: RatingArgs) -> anyhow::Result<()> {
    let b = resolve_bearing(&a.geometry)?;
    let r = ratings_of(&b)?;
    let k = KinematicFactors::from_geometry(&b.geometry);
    let freq = match a.speed_rpm {
        Some(n) => {
            if !n.is_finite() || n <= 0.0 || n > 100_000.0 {
                return Err(user_error(format!(
                    "--speed-rpm = {n}: must be in (0, 100000] r/min"
                )));
            }
            Some(BearingFrequencies::new(&b.geometry, n / 60.0, 0.0))
        }
        None => None,
    };
    let cat = b.preset.map(|p| {
        (
            p.catalogue_dynamic_n,
            p.catalogue_static_n,
            p.catalogue_fatigue_limit_n,
        )
    });
    if a.json {
        let mut v = json!({
            "bearing": b.label,
            "geometry": geometry_json(&b.geometry),
            "gamma": r.gamma,
            "fc": r.fc,
            "dynamic_rating_n": r.dynamic_n,
            "static_rating_n": r.static_n,
            "fatigue_limit_n": r.fatigue_limit_n,
            "factors_per_shaft_frequency": {
                "ftf": k.ftf, "bpfo": k.bpfo, "bpfi": k.bpfi, "bsf": k.bsf, "two_bsf": k.two_bsf
            },
        });
        if let Some(p) = b.preset {
            v["preset"] = preset_json(p);
        }
        if let Some(f) = freq {
            v["frequencies_hz"] = json!({
                "speed_rpm": a.speed_rpm, "shaft": a.speed_rpm.unwrap_or(0.0) / 60.0,
                "ftf": f.cage_hz, "bpfo": f.bpfo_hz, "bpfi": f.bpfi_hz, "bsf": f.bsf_hz,
                "two_bsf": 2.0 * f.bsf_hz
            });
        }
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    outln!("Bearing: {}", b.label);
    print_geometry(&b.geometry);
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
    let (cc, c0c, cuc) = cat.unwrap_or((None, None, None));
    outln!(
        "  C_r  (ISO 281, b_m = 1.1)    {:8.2} kN{}",
        r.dynamic_n / 1e3,
        dev(r.dynamic_n, cc)
    );
    outln!(
        "  C_0r (ISO 76)                {:8.2} kN{}",
        r.static_n / 1e3,
        dev(r.static_n, c0c)
    );
    outln!(
        "  C_u  (ISO 281 Annex B)       {:8.2} kN{}",
        r.fatigue_limit_n / 1e3,
        dev(r.fatigue_limit_n, cuc)
    );
    outln!("Kinematic factors (× shaft frequency, outer ring fixed, pure rolling)");
    outln!("  FTF (cage)                   {:.4}", k.ftf);
    outln!("  BPFO (outer race pass)       {:.4}", k.bpfo);
    outln!("  BPFI (inner race pass)       {:.4}", k.bpfi);
    outln!("  BSF (roller spin)            {:.4}", k.bsf);
    outln!("  2·BSF (roller defect)        {:.4}", k.two_bsf);
    if let (Some(f), Some(n)) = (freq, a.speed_rpm) {
        outln!("Frequencies at {n} r/min (shaft {:.3} Hz)", n / 60.0);
        outln!(
            "  FTF {:.3} Hz  BPFO {:.3} Hz  BPFI {:.3} Hz  BSF {:.3} Hz  2·BSF {:.3} Hz",
            f.cage_hz,
            f.bpfo_hz,
            f.bpfi_hz,
            f.bsf_hz,
            2.0 * f.bsf_hz
        );
    }
    if let Some(p) = b.preset {
        outln!("Source: {}", p.source);
    }
    Ok(())
}

fn geometry_json(g: &BearingGeometry) -> Value {
    json!({
        "roller_count": g.roller_count,
        "rows": g.rows,
        "roller_diameter_mm": r4(g.roller_diameter_mm()),
        "roller_length_mm": r4(g.roller_length_m * 1e3),
        "effective_length_mm": r4(g.effective_length_mm()),
        "pitch_diameter_mm": r4(g.pitch_diameter_mm()),
        "contact_angle_deg": r4(g.contact_angle_rad.to_degrees()),
        "diametral_clearance_um": r4(g.diametral_clearance_m * 1e6),
    })
}

fn preset_json(p: &BearingPreset) -> Value {
    json!({
        "name": p.name,
        "designation": p.designation,
        "bore_mm": p.bore_mm,
        "outside_diameter_mm": p.outside_diameter_mm,
        "width_mm": p.width_mm,
        "catalogue_dynamic_rating_n": p.catalogue_dynamic_n,
        "catalogue_static_rating_n": p.catalogue_static_n,
        "catalogue_fatigue_limit_n": p.catalogue_fatigue_limit_n,
        "speed_limit_grease_rpm": p.speed_limit_grease_rpm,
        "estimate": p.estimate,
        "source": p.source,
    })
}

/// A value rounded to 4 decimals for display (mm from m loses the last bits).
fn r4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

fn print_geometry(g: &BearingGeometry) {
    outln!(
        "  Z = {}, i = {}, Dw = {} mm, Lw = {} mm, Lwe = {} mm, Dpw = {} mm, α = {}°, clearance = {} µm",
        g.roller_count,
        g.rows,
        r4(g.roller_diameter_mm()),
        r4(g.roller_length_m * 1e3),
        r4(g.effective_length_mm()),
        r4(g.pitch_diameter_mm()),
        r4(g.contact_angle_rad.to_degrees()),
        r4(g.diametral_clearance_m * 1e6)
    );
}

/// Everything of `bearing life` that does not depend on the load.
struct LifeSetup {
    bearing: Bearing,
    ratings: Ratings,
    iso_params: Iso281Params,
    lp: LundbergPalmgren,
    dist: StaticLoadDistribution,
    ts: Iso16281,
}

/// Range check of a flag that is a key of `vehicle.locomotive.motor_bearings`.
fn bearing_flag(flag: &str, v: f64, key: &str) -> anyhow::Result<()> {
    check_flag(
        flag,
        v,
        v,
        MotorBearingsParams::doc(key),
        &format!("vehicle.locomotive.motor_bearings.{key}"),
    )
}

fn life_setup(a: &LifeArgs) -> anyhow::Result<LifeSetup> {
    let bearing = resolve_bearing(&a.geometry)?;
    let ratings = ratings_of(&bearing)?;
    let g = &bearing.geometry;
    // Flags that are motor-bearing case keys share their definitions.
    bearing_flag(
        "--reliability-percent",
        a.reliability_percent,
        "reliability_percent",
    )?;
    bearing_flag("--lambda", a.lambda, "lundberg_palmgren_lambda")?;
    if !(1..=1000).contains(&a.laminae) {
        return Err(user_error(format!(
            "--laminae = {}: must be 1..=1000 laminae per roller",
            a.laminae
        )));
    }
    if !(a.tilt_mrad.is_finite() && a.tilt_mrad.abs() <= 10.0) {
        return Err(user_error(format!(
            "--tilt-mrad = {}: misalignment must be in [-10, 10] mrad",
            a.tilt_mrad
        )));
    }
    let lubrication = match a.viscosity_mm2s {
        None => None,
        Some(nu) => {
            bearing_flag("--viscosity-mm2s", nu, "viscosity_mm2_s")?;
            let contamination = match a.ec {
                Some(ec) => {
                    bearing_flag("--ec", ec, "contamination_factor")?;
                    Contamination::Value(ec)
                }
                None => {
                    let level: Cleanliness = a.cleanliness.into();
                    match a.lubrication {
                        LubricationArg::Grease if level != Cleanliness::Extreme => {
                            Contamination::Grease(level.grease_condition())
                        }
                        _ => Contamination::Guide(level),
                    }
                }
            };
            Some(Lubrication {
                viscosity_mm2_s: nu,
                contamination,
                ep_additives: a.ep_additives,
            })
        }
    };
    if a.ec.is_some() && a.viscosity_mm2s.is_none() {
        return Err(user_error(
            "--ec needs --viscosity-mm2s (a_ISO needs the viscosity ratio κ)",
        ));
    }
    let iso_params = Iso281Params {
        dynamic_rating_n: ratings.dynamic_n,
        fatigue_limit_n: ratings.fatigue_limit_n,
        pitch_diameter_mm: g.pitch_diameter_mm(),
        reliability_percent: a.reliability_percent,
        lubrication,
    };
    let rotating = match a.rotating {
        RotatingArg::Inner => RotatingRing::Inner,
        RotatingArg::Outer => RotatingRing::Outer,
    };
    let lp = LundbergPalmgren::new(g, a.lambda, rotating)?;
    let stiffness = match a.stiffness {
        StiffnessArg::Iso16281 => StiffnessModel::Iso16281,
        StiffnessArg::Palmgren => StiffnessModel::Palmgren,
    };
    let dist = StaticLoadDistribution::from_model(g, stiffness)?;
    let opts = Iso16281Options {
        laminae: a.laminae,
        profile: match a.profile {
            ProfileArg::Logarithmic => RollerProfile::Logarithmic,
            ProfileArg::Straight => RollerProfile::Straight,
        },
        tilt_rad: a.tilt_mrad * 1e-3,
        rotating,
        ..Default::default()
    };
    let ts = Iso16281::new(g, ratings.dynamic_n, &opts)?;
    Ok(LifeSetup {
        bearing,
        ratings,
        iso_params,
        lp,
        dist,
        ts,
    })
}

/// ISO 281 model at a speed, with κ < 0.1 (outside the method) reported as an error naming the
/// flags to change.
fn iso_at_speed(s: &LifeSetup, speed_rpm: f64) -> anyhow::Result<Iso281Life> {
    s.iso_params.at_speed(speed_rpm).map_err(|e| {
        user_error(format!(
            "ISO 281 a_ISO at {speed_rpm} r/min: {e}; raise --viscosity-mm2s or omit it for the \
             basic life"
        ))
    })
}

fn run_life(a: LifeArgs) -> anyhow::Result<()> {
    let s = life_setup(&a)?;
    if let Some(path) = &a.load_history {
        return run_history(&a, &s, path);
    }
    let f = a.radial_load_n.unwrap_or(0.0);
    if !(f.is_finite() && f > 0.0 && f <= 1e8) {
        return Err(user_error(format!(
            "--radial-load-n = {f}: must be in (0, 1e8] N"
        )));
    }
    let n = a.speed_rpm.unwrap_or(0.0);
    if !(n.is_finite() && n > 0.0 && n <= 100_000.0) {
        return Err(user_error(format!(
            "--speed-rpm = {n}: must be in (0, 100000] r/min"
        )));
    }
    let g = &s.bearing.geometry;
    let iso = iso_at_speed(&s, n)?;
    let l10 = iso.basic_life_mrev(f);
    let lnm = iso.modified_life_mrev(f);
    let nu1 = reference_viscosity_mm2_s(n, g.pitch_diameter_mm())?;
    let (eq, q) = s.dist.solve_radial(f)?;
    let (qei, qeo) = s.lp.equivalent_loads_n(&q);
    let (li, lo) = s.lp.ring_lives_mrev(&q);
    let lp_l10 = s.lp.life_mrev(&q);
    let ts = s.ts.solve(f)?;
    let lnmr = s
        .iso_params
        .lubrication
        .map(|_| modified_reference_life_mrev(&ts, &iso));
    let has_lub = s.iso_params.lubrication.is_some();

    if a.json {
        let mut v = json!({
            "bearing": s.bearing.label,
            "geometry": geometry_json(g),
            "radial_load_n": f,
            "speed_rpm": n,
            "dynamic_rating_n": s.ratings.dynamic_n,
            "static_rating_n": s.ratings.static_n,
            "fatigue_limit_n": s.ratings.fatigue_limit_n,
            "iso281": {
                "equivalent_load_n": f,
                "l10_mrev": l10,
                "l10h_h": life_hours(l10, n),
                "a1": iso.a1(),
                "reference_viscosity_mm2s": nu1,
                "kappa": iso.kappa(),
                "ec": if has_lub { Some(iso.contamination_factor()) } else { None },
                "a_iso": if has_lub { Some(iso.a_iso(f)) } else { None },
                "lnm_mrev": lnm,
                "lnm_h": life_hours(lnm, n),
            },
            "lundberg_palmgren": {
                "lambda": a.lambda,
                "inner_capacity_n": s.lp.inner_capacity_n(),
                "outer_capacity_n": s.lp.outer_capacity_n(),
                "displacement_um": eq.displacement_m() * 1e6,
                "max_roller_load_n": eq.max_roller_load_n,
                "qmax_z_over_fr": eq.max_roller_load_n * g.roller_count as f64 / f,
                "loaded_rollers": eq.loaded_rollers,
                "roller_loads_n": q,
                "equivalent_load_inner_n": qei,
                "equivalent_load_outer_n": qeo,
                "inner_life_mrev": li,
                "outer_life_mrev": lo,
                "l10_mrev": lp_l10,
                "l10h_h": life_hours(lp_l10, n),
            },
            "iso16281": ts_json(&ts, lnmr, n, a.laminae),
        });
        if let Some(p) = s.bearing.preset {
            v["preset"] = json!(p.name);
        }
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    outln!("Bearing: {}", s.bearing.label);
    print_geometry(g);
    outln!(
        "  C_r = {:.2} kN, C_0r = {:.2} kN, C_u = {:.2} kN (ISO 281/76 from the geometry)",
        s.ratings.dynamic_n / 1e3,
        s.ratings.static_n / 1e3,
        s.ratings.fatigue_limit_n / 1e3
    );
    outln!("Load: F_r = {f} N at {n} r/min");
    outln!("ISO 281");
    outln!(
        "  L_10   {:>14.4} Mrev   L_10h {:>14.1} h",
        l10,
        life_hours(l10, n)
    );
    outln!(
        "  a_1 = {} (reliability {} %)",
        iso.a1(),
        a.reliability_percent
    );
    if has_lub {
        outln!(
            "  ν_1 = {:.3} mm²/s, κ = {:.4}, e_C = {:.4}, a_ISO = {:.4}",
            nu1,
            iso.kappa().unwrap_or(f64::NAN),
            iso.contamination_factor(),
            iso.a_iso(f)
        );
    } else {
        outln!("  a_ISO = 1 (give --viscosity-mm2s for a_ISO; ν_1 = {nu1:.3} mm²/s)");
    }
    outln!(
        "  L_nm   {:>14.4} Mrev   L_nmh {:>14.1} h",
        lnm,
        life_hours(lnm, n)
    );
    outln!("Lundberg–Palmgren (λ = {})", a.lambda);
    outln!(
        "  Q_ci = {:.0} N, Q_co = {:.0} N; δ_r = {:.2} µm, Q_max = {:.1} N (Q_max·Z/F_r = {:.3}), {} rollers loaded",
        s.lp.inner_capacity_n(),
        s.lp.outer_capacity_n(),
        eq.displacement_m() * 1e6,
        eq.max_roller_load_n,
        eq.max_roller_load_n * g.roller_count as f64 / f,
        eq.loaded_rollers
    );
    outln!(
        "  Q_e inner = {qei:.1} N, Q_e outer = {qeo:.1} N; L_i = {li:.4} Mrev, L_o = {lo:.4} Mrev"
    );
    outln!(
        "  L_10   {:>14.4} Mrev   L_10h {:>14.1} h",
        lp_l10,
        life_hours(lp_l10, n)
    );
    outln!("ISO/TS 16281 ({} laminae)", a.laminae);
    outln!(
        "  δ_r = {:.2} µm, max lamina load {:.1} N, moment {:.3} N·m, P_ref = {:.1} N",
        ts.displacement_m * 1e6,
        ts.max_lamina_load_n,
        ts.moment_nm,
        ts.p_ref_n
    );
    outln!(
        "  L_10r  {:>14.4} Mrev   L_10rh {:>13.1} h",
        ts.l10r_mrev,
        life_hours(ts.l10r_mrev, n)
    );
    if let Some(l) = lnmr {
        outln!(
            "  L_nmr  {:>14.4} Mrev   L_nmrh {:>13.1} h",
            l,
            life_hours(l, n)
        );
    }
    Ok(())
}

fn ts_json(ts: &Iso16281Result, lnmr: Option<f64>, n: f64, laminae: usize) -> Value {
    json!({
        "laminae": laminae,
        "displacement_um": ts.displacement_m * 1e6,
        "moment_nm": ts.moment_nm,
        "max_lamina_load_n": ts.max_lamina_load_n,
        "max_roller_load_n": ts.max_roller_load_n,
        "loaded_rollers": ts.loaded_rollers,
        "p_ref_n": ts.p_ref_n,
        "l10r_mrev": ts.l10r_mrev,
        "l10rh_h": life_hours(ts.l10r_mrev, n),
        "lnmr_mrev": lnmr,
    })
}

/// One row of a load history.
#[derive(Debug, Clone, Copy)]
struct HistoryRow {
    time_s: f64,
    fx_n: f64,
    fz_n: f64,
    speed_rpm: f64,
}

fn read_history(path: &Path) -> anyhow::Result<Vec<HistoryRow>> {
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
    let (ct, cx, cz, cn) = (
        col("time_s")?,
        col("fx_n")?,
        col("fz_n")?,
        col("speed_rpm")?,
    );
    let mut rows = Vec::new();
    for (i, rec) in rdr.records().enumerate() {
        let line = i + 2;
        let rec = rec.map_err(|e| {
            user_error(format!(
                "--load-history = {} line {line}: {e}",
                path.display()
            ))
        })?;
        let get = |c: usize, name: &str, unit: &str| -> anyhow::Result<f64> {
            let txt = rec.get(c).unwrap_or("");
            txt.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    user_error(format!(
                        "--load-history = {} line {line}, column {name}: `{txt}` is not a finite \
                         number ({unit})",
                        path.display()
                    ))
                })
        };
        let row = HistoryRow {
            time_s: get(ct, "time_s", "s")?,
            fx_n: get(cx, "fx_n", "N")?,
            fz_n: get(cz, "fz_n", "N")?,
            speed_rpm: get(cn, "speed_rpm", "r/min")?,
        };
        if row.fx_n.hypot(row.fz_n) > 1e8 {
            return Err(user_error(format!(
                "--load-history = {} line {line}: load {} N exceeds 1e8 N",
                path.display(),
                row.fx_n.hypot(row.fz_n)
            )));
        }
        if row.speed_rpm.abs() > 100_000.0 {
            return Err(user_error(format!(
                "--load-history = {} line {line}, column speed_rpm: {} r/min is outside \
                 [-100000, 100000] r/min",
                path.display(),
                row.speed_rpm
            )));
        }
        if let Some(prev) = rows.last().map(|r: &HistoryRow| r.time_s)
            && row.time_s <= prev
        {
            return Err(user_error(format!(
                "--load-history = {} line {line}, column time_s: {} s does not increase \
                 (previous {prev} s); time must be strictly increasing",
                path.display(),
                row.time_s
            )));
        }
        rows.push(row);
    }
    if rows.len() < 2 {
        return Err(user_error(format!(
            "--load-history = {}: need at least 2 data rows (one interval), found {}",
            path.display(),
            rows.len()
        )));
    }
    Ok(rows)
}

/// Miner sums of a load history for every method.
struct HistoryDamage {
    lp: DamageAccumulator,
    iso: DamageAccumulator,
    ts: DamageAccumulator,
    basic: DamageAccumulator,
    kappa_clamped: usize,
    duty: DutyCycle,
}

fn history_damage(
    a: &LifeArgs,
    s: &LifeSetup,
    rows: &[HistoryRow],
) -> anyhow::Result<HistoryDamage> {
    if let Some(v) = a.vehicle_speed_kmh
        && !(v.is_finite() && v > 0.0 && v <= 1000.0)
    {
        return Err(user_error(format!(
            "--vehicle-speed-kmh = {v}: must be in (0, 1000] km/h"
        )));
    }
    if !(1..=10_000).contains(&a.duty_cycle_bins) {
        return Err(user_error(format!(
            "--duty-cycle-bins = {}: must be 1..=10000",
            a.duty_cycle_bins
        )));
    }
    let g = &s.bearing.geometry;
    let z = g.roller_count;
    let mut q = vec![0.0; z];
    let mut lp_acc = DamageAccumulator::new();
    let mut iso_acc = DamageAccumulator::new();
    let mut ts_acc = DamageAccumulator::new();
    let mut basic_acc = DamageAccumulator::new();
    let mut kappa_clamped = 0usize;
    let max_load = rows
        .iter()
        .map(|r| r.fx_n.hypot(r.fz_n))
        .fold(0.0, f64::max);
    let mut duty = DutyCycle::uniform(max_load.max(1.0), a.duty_cycle_bins)?;
    let v_ms = a.vehicle_speed_kmh.map(|v| v / 3.6);
    // The κ = 0.1 floor for rows slower than the method allows (a_ISO = 0.1 there, its minimum).
    let iso_floor = s
        .iso_params
        .with_kappa(s.iso_params.lubrication.map(|_| 0.1))?;
    for w in rows.windows(2) {
        let (r, dt) = (w[0], w[1].time_s - w[0].time_s);
        let f = r.fx_n.hypot(r.fz_n);
        let revs = r.speed_rpm.abs() / 60.0 * dt;
        let dist = v_ms.map(|v| v * dt).unwrap_or(0.0);
        duty.add(f, r.speed_rpm, dt);
        for acc in [&mut lp_acc, &mut iso_acc, &mut ts_acc, &mut basic_acc] {
            acc.add_travel(dist, dt);
        }
        if revs == 0.0 || f == 0.0 {
            for acc in [&mut lp_acc, &mut iso_acc, &mut ts_acc, &mut basic_acc] {
                acc.add(revs, f64::INFINITY);
            }
            continue;
        }
        // L-P: roller loads with a roller on the load line (docs/bearing.md §5.4 convention).
        let cage = r.fz_n.atan2(r.fx_n);
        s.dist.solve(r.fx_n, r.fz_n, cage, &mut q)?;
        lp_acc.add_rate(revs, s.lp.damage_per_rev(&q));
        // ISO 281 with a_ISO at this row's load and speed.
        let iso = match s.iso_params.at_speed(r.speed_rpm.abs()) {
            Ok(m) => m,
            Err(_) if s.iso_params.lubrication.is_some() => {
                kappa_clamped += 1;
                iso_floor
            }
            Err(e) => return Err(e.into()),
        };
        iso_acc.add_rate(revs, iso.damage_per_rev(f));
        basic_acc.add(revs, iso.basic_life_mrev(f) * 1e6);
        let ts = s.ts.solve(f)?;
        let ts_life = match s.iso_params.lubrication {
            Some(_) => modified_reference_life_mrev(&ts, &iso),
            None => ts.l10r_mrev,
        };
        ts_acc.add(revs, ts_life * 1e6);
    }
    Ok(HistoryDamage {
        lp: lp_acc,
        iso: iso_acc,
        ts: ts_acc,
        basic: basic_acc,
        kappa_clamped,
        duty,
    })
}

fn run_history(a: &LifeArgs, s: &LifeSetup, path: &Path) -> anyhow::Result<()> {
    let rows = read_history(path)?;
    let HistoryDamage {
        lp: lp_acc,
        iso: iso_acc,
        ts: ts_acc,
        basic: basic_acc,
        kappa_clamped,
        duty,
    } = history_damage(a, s, &rows)?;
    let g = &s.bearing.geometry;
    let v_ms = a.vehicle_speed_kmh.map(|v| v / 3.6);
    if let Some(out) = &a.duty_cycle_out {
        write_duty_cycle(out, &duty)?;
    }
    let acc_json = |acc: &DamageAccumulator| {
        json!({
            "damage": acc.damage(),
            "mean_damage_ratio": acc.mean_damage_ratio(),
            "max_damage_ratio": acc.max_damage_ratio(),
            "life_revolutions": finite_or_null(acc.life_revolutions()),
            "life_h": finite_or_null(acc.life_hours()),
            "life_km": if v_ms.is_some() { finite_or_null(acc.life_km()) } else { Value::Null },
        })
    };
    let duration = rows[rows.len() - 1].time_s - rows[0].time_s;
    if a.json {
        let v = json!({
            "bearing": s.bearing.label,
            "geometry": geometry_json(g),
            "load_history": path.display().to_string(),
            "intervals": rows.len() - 1,
            "duration_s": duration,
            "revolutions": lp_acc.revolutions(),
            "distance_m": lp_acc.distance_m(),
            "equivalent_load_n": duty.equivalent_load_n(),
            "rows_with_kappa_below_0_1": kappa_clamped,
            "iso281_basic": acc_json(&basic_acc),
            "iso281": acc_json(&iso_acc),
            "lundberg_palmgren": acc_json(&lp_acc),
            "iso16281": acc_json(&ts_acc),
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    outln!("Bearing: {}", s.bearing.label);
    print_geometry(g);
    outln!(
        "Load history {}: {} intervals over {duration} s, {:.1} revolutions, ISO equivalent load {:.1} N",
        path.display(),
        rows.len() - 1,
        lp_acc.revolutions(),
        duty.equivalent_load_n()
    );
    if kappa_clamped > 0 {
        outln!(
            "  note: {kappa_clamped} intervals ran so slowly that κ < 0.1 (outside ISO 281); \
             a_ISO = 0.1 (its floor) was used there"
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
    for (name, acc) in [
        ("ISO 281 L_10 (basic)", &basic_acc),
        ("ISO 281 L_nm", &iso_acc),
        ("Lundberg–Palmgren", &lp_acc),
        ("ISO/TS 16281", &ts_acc),
    ] {
        let km = if v_ms.is_some() {
            format!("{:.4e}", acc.life_km())
        } else {
            "-".into()
        };
        outln!(
            "  {:<22} {:>12.4e} {:>12.4e} {:>16.4e} {:>14.4e} {:>12}",
            name,
            acc.damage(),
            acc.mean_damage_ratio(),
            acc.life_revolutions(),
            acc.life_hours(),
            km
        );
    }
    if let Some(out) = &a.duty_cycle_out {
        outln!("Duty cycle written to {}", out.display());
    }
    Ok(())
}

fn finite_or_null(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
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
        let v: Vec<Value> = presets::PRESETS.iter().map(preset_json).collect();
        outln!("{}", serde_json::to_string_pretty(&v)?);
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
    fn preset_and_geometry_flags_resolve_to_the_same_bearing() {
        let a = life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--radial-load-n",
            "1",
            "--speed-rpm",
            "1",
        ]);
        let b = life_args(&[
            "life",
            "--z",
            "17",
            "--dw-mm",
            "15",
            "--lwe-mm",
            "14.4",
            "--lw-mm",
            "16",
            "--dpw-mm",
            "98.5",
            "--radial-load-n",
            "1",
            "--speed-rpm",
            "1",
        ]);
        let ga = resolve_bearing(&a.geometry).unwrap().geometry;
        let gb = resolve_bearing(&b.geometry).unwrap().geometry;
        assert_eq!(ga, gb);
        let c3 = life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--clearance-class",
            "c3",
            "--radial-load-n",
            "1",
            "--speed-rpm",
            "1",
        ]);
        let g3 = resolve_bearing(&c3.geometry).unwrap().geometry;
        assert!((g3.diametral_clearance_m - 82.5e-6).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_a_user_error_naming_the_flag() {
        let bad = [
            vec![
                "life",
                "--preset",
                "NU999",
                "--radial-load-n",
                "1",
                "--speed-rpm",
                "1",
            ],
            vec![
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
            vec![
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
        ];
        for args in bad {
            let a = life_args(&args);
            let e = resolve_bearing(&a.geometry).err().expect("must fail");
            assert_eq!(crate::exit::code_for(&e), 2);
            assert!(e.to_string().contains("--"), "{e}");
        }
        let a = life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--radial-load-n",
            "-5",
            "--speed-rpm",
            "100",
        ]);
        let e = run_life(a).unwrap_err();
        assert_eq!(crate::exit::code_for(&e), 2);
        assert!(e.to_string().contains("--radial-load-n") && e.to_string().contains(" N"));
        let a = life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--radial-load-n",
            "5000",
            "--speed-rpm",
            "100",
            "--reliability-percent",
            "80",
        ]);
        let e = run_life(a).unwrap_err();
        assert!(e.to_string().contains("--reliability-percent"));
    }

    #[test]
    fn load_history_miner_equals_constant_load_life() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("h.csv");
        let mut text = String::from("time_s,fx_n,fz_n,speed_rpm\n");
        for i in 0..=100 {
            text.push_str(&format!("{},0,10000,1500\n", i as f64 * 0.01));
        }
        std::fs::write(&path, text).unwrap();
        let a = life_args(&[
            "life",
            "--preset",
            "NU214EG15",
            "--load-history",
            path.to_str().unwrap(),
        ]);
        let s = life_setup(&a).unwrap();
        let rows = read_history(&path).unwrap();
        assert_eq!(rows.len(), 101);
        let d = history_damage(&a, &s, &rows).unwrap();
        // 100 intervals of 0.01 s at 1500 r/min under 10 kN: Miner life = closed-form life.
        let (_, q) = s.dist.solve_radial(10e3).unwrap();
        let lp = s.lp.life_mrev(&q) * 1e6;
        assert!((d.lp.life_revolutions() / lp - 1.0).abs() < 1e-9);
        let iso = s
            .iso_params
            .at_speed(1500.0)
            .unwrap()
            .modified_life_mrev(10e3)
            * 1e6;
        assert!((d.iso.life_revolutions() / iso - 1.0).abs() < 1e-9);
        let ts = s.ts.solve(10e3).unwrap().l10r_mrev * 1e6;
        assert!((d.ts.life_revolutions() / ts - 1.0).abs() < 1e-9);
        assert!((d.lp.revolutions() - 25.0).abs() < 1e-9);
        run_history(&a, &s, &path).unwrap();
        // Bad header and non-increasing time are user errors naming the file.
        std::fs::write(&path, "t,fx_n,fz_n,speed_rpm\n0,1,1,1\n1,1,1,1\n").unwrap();
        let e = read_history(&path).unwrap_err();
        assert_eq!(crate::exit::code_for(&e), 2);
        assert!(e.to_string().contains("time_s"));
        std::fs::write(&path, "time_s,fx_n,fz_n,speed_rpm\n0,1,1,1\n0,1,1,1\n").unwrap();
        assert!(
            read_history(&path)
                .unwrap_err()
                .to_string()
                .contains("increase")
        );
    }
}

//! `locodyn gear` subcommands: `tvms` (time-varying mesh stiffness of a spur pair).

use std::fs;
use std::path::PathBuf;

use anyhow::{Context, Result};
use locodyn::gear::tvms::{MAX_PAIRS, iso6336_stiffness};
use locodyn::gear::{
    GearPair, GearPairParams, GearParams, LoadSharing, MeshStiffness, ProfileDeviation, TvmsOptions,
};
use serde_json::json;

use crate::exit::user_error;
use crate::params::{check_flag, default_of};
use locodyn::case::{LocomotiveParams, RunCase};
use locodyn::params::ParamTable;
use locodyn::params::units;
use locodyn::solver::numerics::NumericsParams;

/// Key path of the locomotive's gear table, whose definitions the flags share.
const GEAR_KEY: &str = "vehicle.locomotive.gear";

fn gear_default(key: &str) -> f64 {
    default_of::<GearParams>(key)
}

fn gear_flag(flag: &str, v: f64, key: &str) -> Result<()> {
    check_flag(
        flag,
        v,
        v,
        GearParams::doc(key),
        &format!("{GEAR_KEY}.{key}"),
    )
}
use locodyn_io::plot::{PlotSpec, Scale, Series, line_plot};

/// Arguments of `locodyn gear`.
#[derive(Debug, clap::Args)]
pub struct GearArgs {
    #[command(subcommand)]
    command: GearCommand,
}

#[derive(Debug, clap::Subcommand)]
enum GearCommand {
    /// Time-varying mesh stiffness of a spur gear pair over its mesh cycle (potential-energy
    /// method with the Sainsot fillet-foundation term), contact ratio and the ISO 6336-1
    /// (method B) cross-check. Writes tvms.csv, tvms.svg, tvms.png and summary.json.
    ///
    /// Defaults are the HXD1C-class traction gear of docs/dynamics.md §3.2–3.4; module, face width and
    /// bores are estimates, not published values.
    #[command(allow_negative_numbers = true)]
    Tvms(Box<TvmsArgs>),
}

/// Arguments of `locodyn gear tvms`.
#[derive(Debug, clap::Args)]
struct TvmsArgs {
    /// Module m, mm [estimate: gear-case clearance of a 1.25 m wheel].
    #[arg(long, default_value_t = gear_default("module_mm"))]
    module_mm: f64,
    /// Number of pinion teeth z1 [inferred from the paper's 680.5 Hz mesh frequency].
    #[arg(long, default_value_t = GearParams::default().teeth_pinion)]
    teeth_pinion: u32,
    /// Number of gear (wheel) teeth z2 [inferred from the paper's 680.5 Hz mesh frequency].
    #[arg(long, default_value_t = GearParams::default().teeth_gear)]
    teeth_gear: u32,
    /// Pressure angle of the basic rack α0, degrees.
    #[arg(long, default_value_t = gear_default("pressure_angle_deg"))]
    pressure_angle_deg: f64,
    /// Addendum coefficient h_a* (ISO 53 profile A: 1), dimensionless.
    #[arg(long, default_value_t = gear_default("addendum_coefficient"))]
    addendum_coeff: f64,
    /// Tip clearance coefficient c* (ISO 53 profile A: 0.25), dimensionless.
    #[arg(long, default_value_t = gear_default("clearance_coefficient"))]
    clearance_coeff: f64,
    /// Face width b, mm [estimate within 120–150 mm].
    #[arg(long, default_value_t = gear_default("face_width_mm"))]
    face_width_mm: f64,
    /// Pinion bore RADIUS r_int1 (motor shaft seat), mm. Default: 50 mm [estimate], or a third
    /// of the root radius when 50 mm exceeds 0.8 × the root radius (a smaller pinion).
    #[arg(long)]
    bore_pinion_mm: Option<f64>,
    /// Gear bore RADIUS r_int2 (axle seat), mm. Default: 115 mm [estimate], or a third of the
    /// root radius when 115 mm exceeds 0.8 × the root radius (a smaller gear).
    #[arg(long)]
    bore_gear_mm: Option<f64>,
    /// Young's modulus of both wheels, GPa (typical gear steel).
    #[arg(long, default_value_t = units::gpa::to_user(GearParams::default().youngs_modulus_pa))]
    youngs_modulus_gpa: f64,
    /// Poisson's ratio of both wheels, dimensionless (typical steel).
    #[arg(long, default_value_t = gear_default("poisson_ratio"))]
    poisson_ratio: f64,
    /// Profile shift coefficient of the pinion x1, dimensionless.
    #[arg(long, default_value_t = gear_default("profile_shift_pinion"))]
    shift_pinion: f64,
    /// Profile shift coefficient of the gear x2, dimensionless.
    #[arg(long, default_value_t = gear_default("profile_shift_gear"))]
    shift_gear: f64,
    /// Operating centre distance a_w, mm (default: the zero-backlash centre distance).
    #[arg(long)]
    centre_distance_mm: Option<f64>,
    /// Running speed for the time column and the mesh frequency, km/h.
    #[arg(long, default_value_t = default_of::<RunCase>("speed_kmh"))]
    speed_kmh: f64,
    /// Wheel rolling radius for the time column, mm (new 1250 mm wheel).
    #[arg(long, default_value_t = units::mm::to_user(LocomotiveParams::default().wheel_radius_m))]
    wheel_radius_mm: f64,
    /// Table samples per base pitch (per mesh cycle).
    #[arg(long, default_value_t = NumericsParams::default().tvms_samples_per_pitch)]
    samples_per_pitch: usize,
    /// Gauss–Legendre points of the tooth-compliance integrals.
    #[arg(long, default_value_t = NumericsParams::default().tvms_quadrature_points)]
    quadrature_points: usize,
    /// Mesh cycles written to tvms.csv and plotted.
    #[arg(long, default_value_t = 3)]
    cycles: usize,
    /// Pinion torque for the loaded mesh with profile deviations, N·m (adds loaded columns).
    #[arg(long)]
    pinion_torque_nm: Option<f64>,
    /// Amplitude of a sinusoidal profile deviation, the same on every pinion tooth, µm.
    #[arg(long, default_value_t = gear_default("profile_waviness_um"))]
    profile_error_um: f64,
    /// Waves of that deviation along the path of contact.
    #[arg(long, default_value_t = 1.0)]
    profile_error_waves: f64,
    /// Output directory (replaced atomically).
    #[arg(long, default_value = "out/gear-tvms")]
    out: PathBuf,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `locodyn gear`.
pub fn run(args: GearArgs) -> Result<()> {
    match args.command {
        GearCommand::Tvms(a) => tvms(*a),
    }
}

/// Flag name, scale from the library's SI value to the flag's unit, and that unit.
fn flag_for(key: &str) -> (&'static str, f64, &'static str) {
    match key {
        "module_m" => ("--module-mm", 1e3, "mm"),
        "teeth_pinion" => ("--teeth-pinion", 1.0, "teeth"),
        "teeth_gear" => ("--teeth-gear", 1.0, "teeth"),
        "pressure_angle_rad" => ("--pressure-angle-deg", 180.0 / std::f64::consts::PI, "deg"),
        "addendum_coeff" => ("--addendum-coeff", 1.0, ""),
        "clearance_coeff" => ("--clearance-coeff", 1.0, ""),
        "face_width_m" => ("--face-width-mm", 1e3, "mm"),
        "bore_radius_pinion_m" => ("--bore-pinion-mm", 1e3, "mm"),
        "bore_radius_gear_m" => ("--bore-gear-mm", 1e3, "mm"),
        "youngs_modulus_pa" => ("--youngs-modulus-gpa", 1e-9, "GPa"),
        "poisson_ratio" => ("--poisson-ratio", 1.0, ""),
        "profile_shift_pinion" => ("--shift-pinion", 1.0, ""),
        "profile_shift_gear" => ("--shift-gear", 1.0, ""),
        "centre_distance_m" => ("--centre-distance-mm", 1e3, "mm"),
        "samples_per_pitch" => ("--samples-per-pitch", 1.0, "samples"),
        "quadrature_points" => ("--quadrature-points", 1.0, "points"),
        _ => ("", 1.0, ""),
    }
}

/// Turns a library input error into a user error naming the flag.
fn to_user_error(err: locodyn::Error) -> anyhow::Error {
    if let locodyn::Error::InvalidInput { key, value, reason } = &err {
        let (flag, scale, unit) = flag_for(key);
        if !flag.is_empty() {
            let shown = value
                .parse::<f64>()
                .map(|v| format!("{} {unit}", v * scale))
                .unwrap_or_else(|_| value.clone());
            return user_error(format!(
                "invalid {flag} = {}: {reason} (library key `{key}` = {value}, SI units)",
                shown.trim_end()
            ));
        }
    }
    anyhow::Error::new(err)
}

/// Range check of one flag: exit status 2 naming the flag, value, range and unit.
fn check(flag: &str, v: f64, lo: f64, hi: f64, unit: &str, open_lo: bool) -> Result<()> {
    let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
    if ok {
        Ok(())
    } else {
        let bracket = if open_lo { "(" } else { "[" };
        Err(user_error(format!(
            "invalid {flag} = {v}: must be in {bracket}{lo}, {hi}] {unit}"
        )))
    }
}

fn root_radius_mm(a: &TvmsArgs, z: u32, x: f64) -> f64 {
    a.module_mm * (z as f64 / 2.0 - a.addendum_coeff - a.clearance_coeff + x)
}

/// Bore radii in mm: as given, else the estimate if it leaves a rim (≤ 0.8 r_f), else r_f / 3
/// (h_f = 3, a solid blank on a shaft of about a third of the root diameter) [estimate].
fn bores_mm(a: &TvmsArgs) -> (f64, f64) {
    let pick = |given: Option<f64>, estimate: f64, root: f64| {
        given.unwrap_or(if estimate <= 0.8 * root {
            estimate
        } else {
            root / 3.0
        })
    };
    (
        pick(
            a.bore_pinion_mm,
            gear_default("pinion_bore_radius_mm"),
            root_radius_mm(a, a.teeth_pinion, a.shift_pinion),
        ),
        pick(
            a.bore_gear_mm,
            gear_default("gear_bore_radius_mm"),
            root_radius_mm(a, a.teeth_gear, a.shift_gear),
        ),
    )
}

fn validate(a: &TvmsArgs) -> Result<()> {
    // Flags that are parameters of the locomotive's gear share its definitions.
    gear_flag("--module-mm", a.module_mm, "module_mm")?;
    gear_flag("--teeth-pinion", a.teeth_pinion as f64, "teeth_pinion")?;
    gear_flag("--teeth-gear", a.teeth_gear as f64, "teeth_gear")?;
    gear_flag(
        "--pressure-angle-deg",
        a.pressure_angle_deg,
        "pressure_angle_deg",
    )?;
    gear_flag("--addendum-coeff", a.addendum_coeff, "addendum_coefficient")?;
    gear_flag(
        "--clearance-coeff",
        a.clearance_coeff,
        "clearance_coefficient",
    )?;
    gear_flag("--face-width-mm", a.face_width_mm, "face_width_mm")?;
    let (bore_p, bore_g) = bores_mm(a);
    gear_flag("--bore-pinion-mm", bore_p, "pinion_bore_radius_mm")?;
    gear_flag("--bore-gear-mm", bore_g, "gear_bore_radius_mm")?;
    for (flag, bore, z, x) in [
        ("--bore-pinion-mm", bore_p, a.teeth_pinion, a.shift_pinion),
        ("--bore-gear-mm", bore_g, a.teeth_gear, a.shift_gear),
    ] {
        let root = root_radius_mm(a, z, x);
        if !(bore.is_finite() && bore > 0.0 && bore < root) {
            return Err(user_error(format!(
                "invalid {flag} = {bore}: the bore radius must be in (0, {root:.3}) mm, \
                 below the root radius of the {z}-tooth wheel"
            )));
        }
    }
    check_flag(
        "--youngs-modulus-gpa",
        a.youngs_modulus_gpa,
        units::gpa::from_user(a.youngs_modulus_gpa),
        GearParams::doc("youngs_modulus_pa"),
        &format!("{GEAR_KEY}.youngs_modulus_pa"),
    )?;
    gear_flag("--poisson-ratio", a.poisson_ratio, "poisson_ratio")?;
    gear_flag("--shift-pinion", a.shift_pinion, "profile_shift_pinion")?;
    gear_flag("--shift-gear", a.shift_gear, "profile_shift_gear")?;
    if let Some(c) = a.centre_distance_mm {
        check("--centre-distance-mm", c, 0.0, 1.0e5, "mm", true)?;
    }
    check_flag(
        "--speed-kmh",
        a.speed_kmh,
        a.speed_kmh,
        RunCase::doc("speed_kmh"),
        "run.speed_kmh",
    )?;
    check_flag(
        "--wheel-radius-mm",
        a.wheel_radius_mm,
        units::mm::from_user(a.wheel_radius_mm),
        LocomotiveParams::doc("wheel_radius_m"),
        "vehicle.locomotive.wheel_radius_m",
    )?;
    check_flag(
        "--samples-per-pitch",
        a.samples_per_pitch as f64,
        a.samples_per_pitch as f64,
        NumericsParams::doc("tvms_samples_per_pitch"),
        "numerics.tvms_samples_per_pitch",
    )?;
    check_flag(
        "--quadrature-points",
        a.quadrature_points as f64,
        a.quadrature_points as f64,
        NumericsParams::doc("tvms_quadrature_points"),
        "numerics.tvms_quadrature_points",
    )?;
    if !(1..=1000).contains(&a.cycles) || a.cycles * a.samples_per_pitch > 5_000_000 {
        return Err(user_error(format!(
            "invalid --cycles = {}: must be in [1, 1000] mesh cycles, and cycles × samples per \
             pitch at most 5000000 rows",
            a.cycles
        )));
    }
    if let Some(t) = a.pinion_torque_nm {
        check("--pinion-torque-nm", t, 0.0, 1.0e7, "N·m", true)?;
    }
    gear_flag(
        "--profile-error-um",
        a.profile_error_um,
        "profile_waviness_um",
    )?;
    check(
        "--profile-error-waves",
        a.profile_error_waves,
        0.0,
        100.0,
        "waves",
        true,
    )?;
    Ok(())
}

fn tvms(a: TvmsArgs) -> Result<()> {
    validate(&a)?;
    let (bore_p, bore_g) = bores_mm(&a);
    let params = GearPairParams {
        module_m: a.module_mm * 1e-3,
        teeth_pinion: a.teeth_pinion,
        teeth_gear: a.teeth_gear,
        pressure_angle_rad: a.pressure_angle_deg.to_radians(),
        addendum_coeff: a.addendum_coeff,
        clearance_coeff: a.clearance_coeff,
        face_width_m: a.face_width_mm * 1e-3,
        bore_radius_pinion_m: bore_p * 1e-3,
        bore_radius_gear_m: bore_g * 1e-3,
        youngs_modulus_pa: a.youngs_modulus_gpa * 1e9,
        poisson_ratio: a.poisson_ratio,
        profile_shift_pinion: a.shift_pinion,
        profile_shift_gear: a.shift_gear,
        centre_distance_m: a.centre_distance_mm.map(|c| c * 1e-3),
        tooth_modulus: locodyn::gear::tvms::ToothModulus::PlaneStress,
    };
    let pair = GearPair::new(params).map_err(to_user_error)?;
    let options = TvmsOptions {
        samples_per_pitch: a.samples_per_pitch,
        quadrature_points: a.quadrature_points,
    };
    let mesh = MeshStiffness::new(&pair, &options).map_err(to_user_error)?;
    let iso = iso6336_stiffness(&pair);

    let speed = a.speed_kmh / 3.6;
    let wheel_radius = a.wheel_radius_mm * 1e-3;
    let omega_p = speed / wheel_radius * pair.gear_ratio();
    let fm = pair.mesh_frequency_hz(speed, wheel_radius);
    let rb1 = pair.pinion.base_radius_m;
    let n_pairs = (pair.contact_ratio.ceil() as usize).min(MAX_PAIRS);

    // Optional loaded mesh: the same sinusoidal deviation on every pinion tooth.
    let loaded = a.pinion_torque_nm.map(|t| {
        let dev = ProfileDeviation::Sinusoidal {
            offset_m: 0.0,
            amplitude_m: a.profile_error_um * 1e-6,
            wavelength_m: pair.path_length_m() / a.profile_error_waves,
            phase_rad: 0.0,
        };
        (t / rb1, [dev])
    });

    let rows = a.cycles * a.samples_per_pitch;
    let step = pair.base_pitch_m / a.samples_per_pitch as f64;
    let mut theta_deg = Vec::with_capacity(rows + 1);
    let mut k_total = Vec::with_capacity(rows + 1);
    let mut k_loaded = Vec::new();
    let mut csv_rows: Vec<Vec<String>> = Vec::with_capacity(rows + 1);
    for i in 0..=rows {
        let roll = i as f64 * step;
        let theta = roll / rb1;
        let u = mesh.phase_of_pinion_angle(theta);
        let mut per = [0.0; MAX_PAIRS];
        let count = mesh.pairs_at_phase(u, &mut per);
        let k = mesh.at_phase(u);
        let mut row = vec![
            u.to_string(),
            (u / pair.base_pitch_m).to_string(),
            theta.to_string(),
            theta.to_degrees().to_string(),
            (theta / omega_p).to_string(),
            k.to_string(),
            count.to_string(),
        ];
        row.extend(per[..n_pairs].iter().map(|v| v.to_string()));
        if let Some((force, devs)) = &loaded {
            let s: LoadSharing = mesh
                .loaded_at_pinion_angle(theta, devs, *force)
                .map_err(to_user_error)?;
            row.push(s.stiffness_n_m.to_string());
            row.push(s.excitation_m.to_string());
            row.push(s.transmission_error_m.to_string());
            k_loaded.push(s.stiffness_n_m);
        }
        theta_deg.push(theta.to_degrees());
        k_total.push(k);
        csv_rows.push(row);
    }
    let mut header: Vec<String> = [
        "mesh_phase_m",
        "mesh_cycle_fraction",
        "pinion_angle_rad",
        "pinion_angle_deg",
        "time_s",
        "stiffness_n_m",
        "pairs_in_contact",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend((1..=n_pairs).map(|j| format!("pair_{j}_n_m")));
    if loaded.is_some() {
        header.extend(
            [
                "loaded_stiffness_n_m",
                "excitation_m",
                "static_transmission_error_m",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
    }

    // One pair along its path, from its entry, for the plot.
    let path_samples = 400;
    let (pair_x, pair_k): (Vec<f64>, Vec<f64>) = (0..=path_samples)
        .map(|i| {
            let x = pair.path_length_m() * i as f64 / path_samples as f64;
            ((x / rb1).to_degrees(), mesh.pair_at_position(x))
        })
        .unzip();

    let summary = json!({
        "locodyn_version": locodyn::VERSION,
        "gear_pair": {
            "teeth_pinion": pair.pinion.teeth,
            "teeth_gear": pair.gear.teeth,
            "module_mm": a.module_mm,
            "pressure_angle_deg": a.pressure_angle_deg,
            "operating_pressure_angle_deg": pair.operating_pressure_angle_rad.to_degrees(),
            "addendum_coeff": a.addendum_coeff,
            "clearance_coeff": a.clearance_coeff,
            "face_width_mm": a.face_width_mm,
            "bore_radius_pinion_mm": bore_p,
            "bore_radius_gear_mm": bore_g,
            "youngs_modulus_gpa": a.youngs_modulus_gpa,
            "poisson_ratio": a.poisson_ratio,
            "profile_shift_pinion": a.shift_pinion,
            "profile_shift_gear": a.shift_gear,
            "centre_distance_mm": pair.centre_distance_m * 1e3,
            "normal_backlash_mm": pair.normal_backlash_m * 1e3,
            "base_radius_pinion_mm": rb1 * 1e3,
            "base_radius_gear_mm": pair.gear.base_radius_m * 1e3,
            "tip_radius_pinion_mm": pair.pinion.tip_radius_m * 1e3,
            "tip_radius_gear_mm": pair.gear.tip_radius_m * 1e3,
            "root_radius_pinion_mm": pair.pinion.root_radius_m * 1e3,
            "root_radius_gear_mm": pair.gear.root_radius_m * 1e3,
            "base_pitch_mm": pair.base_pitch_m * 1e3,
            "path_of_contact_mm": pair.path_length_m() * 1e3,
            "estimates": "module, face width and bore radii of the defaults are estimates (docs/dynamics.md §3.4)",
        },
        "contact_ratio": pair.contact_ratio,
        "pairs_in_contact": [pair.contact_ratio.floor(), pair.contact_ratio.ceil()],
        // Share of each mesh cycle with ceil(ε) pairs: the double-pair share ε − 1 for 1 < ε < 2.
        "double_pair_share": (pair.contact_ratio - pair.contact_ratio.floor()),
        "stiffness_n_m": {
            "min": mesh.min_n_m(),
            "mean": mesh.mean_n_m(),
            "max": mesh.max_n_m(),
        },
        "iso6336": {
            "method": "ISO 6336-1 method B, C_M = 0.8, C_R = C_B = 1",
            "single_pair_n_m": iso.single_pair_n_m,
            "mesh_n_m": iso.mesh_n_m,
            "mean_tvms_to_iso": mesh.mean_n_m() / iso.mesh_n_m,
        },
        "speed_kmh": a.speed_kmh,
        "wheel_radius_mm": a.wheel_radius_mm,
        "mesh_frequency_hz": fm,
        "mesh_period_s": 1.0 / fm,
        "samples_per_pitch": a.samples_per_pitch,
        "quadrature_points": a.quadrature_points,
        "loaded": loaded.as_ref().map(|(force, _)| {
            let mean = k_loaded.iter().sum::<f64>() / k_loaded.len() as f64;
            json!({
                "pinion_torque_nm": a.pinion_torque_nm,
                "line_force_n": force,
                "profile_error_um": a.profile_error_um,
                "profile_error_waves": a.profile_error_waves,
                "mean_loaded_stiffness_n_m": mean,
            })
        }),
        "out_dir": a.out.display().to_string(),
    });

    locodyn_io::folder::write_dir_atomically(&a.out, |dir| {
        let csv_path = dir.join("tvms.csv");
        let mut w = csv::Writer::from_path(&csv_path)
            .with_context(|| format!("creating {}", csv_path.display()))?;
        w.write_record(&header)?;
        for r in &csv_rows {
            w.write_record(r)?;
        }
        w.flush()?;
        let markers: Vec<(f64, String)> = (1..a.cycles)
            .map(|c| {
                (
                    (c as f64 * mesh.mesh_cycle_angle_rad()).to_degrees(),
                    format!("{c}/f_m"),
                )
            })
            .collect();
        let marker_refs: Vec<(f64, &str)> = markers.iter().map(|(v, l)| (*v, l.as_str())).collect();
        let title = format!(
            "Mesh stiffness {}/{}, m = {} mm, b = {} mm, ε = {:.4}",
            pair.pinion.teeth, pair.gear.teeth, a.module_mm, a.face_width_mm, pair.contact_ratio
        );
        let giga = |v: &[f64]| v.iter().map(|k| k * 1e-9).collect::<Vec<f64>>();
        let (k_total_g, pair_k_g, k_loaded_g) = (giga(&k_total), giga(&pair_k), giga(&k_loaded));
        let mut series = vec![
            Series {
                label: "mesh stiffness k_m",
                x: &theta_deg,
                y: &k_total_g,
            },
            Series {
                label: "one tooth pair, from its entry (= k_m in the single-pair zone)",
                x: &pair_x,
                y: &pair_k_g,
            },
        ];
        if !k_loaded.is_empty() {
            series.push(Series {
                label: "loaded k_m with profile deviation",
                x: &theta_deg,
                y: &k_loaded_g,
            });
        }
        line_plot(
            &dir.join("tvms"),
            &PlotSpec {
                title: &title,
                x_label: "pinion rotation, deg",
                y_label: "stiffness, 10^9 N/m",
                x_scale: Scale::Linear,
                y_scale: Scale::Linear,
                markers: &marker_refs,
            },
            &series,
        )?;
        fs::write(
            dir.join("summary.json"),
            serde_json::to_string_pretty(&summary)? + "\n",
        )?;
        Ok(())
    })?;

    if a.json {
        outln!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        outln!(
            "gear pair {}/{}, m = {} mm, α0 = {}°, b = {} mm (defaults: HXD1C-class estimates)",
            pair.pinion.teeth,
            pair.gear.teeth,
            a.module_mm,
            a.pressure_angle_deg,
            a.face_width_mm
        );
        outln!(
            "  bore radii                pinion {bore_p:.3} mm, gear {bore_g:.3} mm{}",
            if a.bore_pinion_mm.is_none() || a.bore_gear_mm.is_none() {
                " (defaulted, estimates)"
            } else {
                ""
            }
        );
        outln!("  contact ratio ε           {:.4}", pair.contact_ratio);
        outln!(
            "  base pitch p_b            {:.4} mm",
            pair.base_pitch_m * 1e3
        );
        outln!(
            "  mesh frequency f_m        {:.2} Hz at {} km/h, wheel radius {} mm",
            fm,
            a.speed_kmh,
            a.wheel_radius_mm
        );
        outln!(
            "  mesh stiffness            min {:.4e}  mean {:.4e}  max {:.4e} N/m",
            mesh.min_n_m(),
            mesh.mean_n_m(),
            mesh.max_n_m()
        );
        outln!(
            "  ISO 6336-1 (method B)     c'·b = {:.4e} N/m (single pair), c_γ·b = {:.4e} N/m (mesh)",
            iso.single_pair_n_m,
            iso.mesh_n_m
        );
        outln!(
            "  mean / ISO c_γ·b          {:.3}",
            mesh.mean_n_m() / iso.mesh_n_m
        );
        if let Some(loaded) = summary.get("loaded").filter(|v| !v.is_null()) {
            outln!(
                "  loaded mean stiffness     {:.4e} N/m at {} N·m pinion torque",
                loaded["mean_loaded_stiffness_n_m"]
                    .as_f64()
                    .unwrap_or(f64::NAN),
                a.pinion_torque_nm.unwrap_or_default()
            );
        }
        outln!(
            "wrote {} (tvms.csv, tvms.svg, tvms.png, summary.json)",
            a.out.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(subcommand)]
        gear: Top,
    }

    #[derive(Debug, clap::Subcommand)]
    enum Top {
        Gear(GearArgs),
    }

    fn run_args(args: &[&str]) -> Result<()> {
        let cli = Cli::try_parse_from(std::iter::once("locodyn").chain(args.iter().copied()))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let Top::Gear(g) = cli.gear;
        run(g)
    }

    #[test]
    fn tvms_writes_csv_plot_and_summary() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("tvms-out");
        let out_s = out.to_str().unwrap();
        run_args(&[
            "gear",
            "tvms",
            "--out",
            out_s,
            "--samples-per-pitch",
            "64",
            "--json",
        ])
        .unwrap();
        let csv = fs::read_to_string(out.join("tvms.csv")).unwrap();
        let mut lines = csv.lines();
        let header = lines.next().unwrap();
        assert!(header.starts_with("mesh_phase_m,mesh_cycle_fraction,pinion_angle_rad"));
        assert!(header.contains("pair_2_n_m"));
        assert_eq!(lines.count(), 3 * 64 + 1);
        for f in ["tvms.svg", "tvms.png", "summary.json"] {
            assert!(out.join(f).exists(), "{f}");
        }
        let s: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        assert!((s["contact_ratio"].as_f64().unwrap() - 1.731).abs() < 5e-4);
        let ratio = s["iso6336"]["mean_tvms_to_iso"].as_f64().unwrap();
        assert!((0.7..=1.0).contains(&ratio));

        // Second run replaces the directory; no temporary directories are left beside it.
        run_args(&[
            "gear",
            "tvms",
            "--out",
            out_s,
            "--samples-per-pitch",
            "32",
            "--cycles",
            "1",
            "--pinion-torque-nm",
            "6500",
            "--profile-error-um",
            "5",
        ])
        .unwrap();
        let csv = fs::read_to_string(out.join("tvms.csv")).unwrap();
        assert_eq!(csv.lines().count(), 32 + 2);
        assert!(csv.lines().next().unwrap().contains("loaded_stiffness_n_m"));
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn bad_input_exits_2_naming_flag_range_and_unit() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("x");
        let out_s = out.to_str().unwrap();
        for (args, want) in [
            (vec!["--module-mm", "-3"], "--module-mm"),
            (vec!["--bore-pinion-mm", "90"], "--bore-pinion-mm"),
            (vec!["--pressure-angle-deg", "50"], "deg"),
            (
                vec!["--teeth-pinion", "12", "--bore-pinion-mm", "20"],
                "--shift-pinion",
            ),
            (vec!["--centre-distance-mm", "500"], "--centre-distance-mm"),
        ] {
            let mut all = vec!["gear", "tvms", "--out", out_s];
            all.extend(args.iter());
            let err = run_args(&all).unwrap_err();
            assert_eq!(crate::exit::code_for(&err), 2, "{err:#}");
            let msg = format!("{err:#}");
            assert!(msg.contains(want), "{msg}");
            assert!(msg.contains("must be") || msg.contains("undercut"), "{msg}");
        }
        assert!(!out.exists());
    }
}

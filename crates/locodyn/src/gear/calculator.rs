//! The `gear tvms` calculator (and the Python package's `gear.tvms`): a typed input with the
//! defaults and ranges of `[vehicle.locomotive.gear]`, the mesh-stiffness table over a few mesh
//! cycles, and a typed summary whose JSON is what `--json` prints (the CLI adds `out_dir`).
//!
//! Sizes in mm, the modulus in GPa, as gear tables print them; every field carries its unit.

use serde::{Deserialize, Serialize};

use super::tvms::{MAX_PAIRS, ToothModulus, iso6336_stiffness};
use super::{GearPair, GearPairParams, GearParams, MeshStiffness, ProfileDeviation, TvmsOptions};
use crate::case::{LocomotiveParams, RunCase};
use crate::params::{ParamDoc, ParamTable, units, user_default_f64};
use crate::solver::numerics::NumericsParams;
use crate::{Error, Result};

/// Key path of the locomotive's gear table, whose definitions the fields share.
const GEAR_KEY: &str = "vehicle.locomotive.gear";

fn gear_default(key: &str) -> f64 {
    user_default_f64::<GearParams>(key)
}

/// Input of `gear tvms`: a spur pair and the running conditions of the time column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TvmsInput {
    /// Module m, mm.
    pub module_mm: f64,
    /// Pinion teeth z1.
    pub teeth_pinion: u32,
    /// Gear (wheel) teeth z2.
    pub teeth_gear: u32,
    /// Pressure angle of the basic rack α0, degrees.
    pub pressure_angle_deg: f64,
    /// Addendum coefficient h_a*, dimensionless.
    pub addendum_coeff: f64,
    /// Tip clearance coefficient c*, dimensionless.
    pub clearance_coeff: f64,
    /// Face width b, mm.
    pub face_width_mm: f64,
    /// Pinion bore RADIUS, mm (default: 50 mm, or a third of the root radius when 50 mm
    /// exceeds 0.8 × the root radius).
    pub bore_pinion_mm: Option<f64>,
    /// Gear bore RADIUS, mm (default: 115 mm, or a third of the root radius likewise).
    pub bore_gear_mm: Option<f64>,
    /// Young's modulus of both wheels, GPa.
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio of both wheels, dimensionless.
    pub poisson_ratio: f64,
    /// Profile shift coefficient of the pinion x1, dimensionless.
    pub shift_pinion: f64,
    /// Profile shift coefficient of the gear x2, dimensionless.
    pub shift_gear: f64,
    /// Operating centre distance a_w, mm (default: the zero-backlash centre distance).
    pub centre_distance_mm: Option<f64>,
    /// Running speed for the time column and the mesh frequency, km/h.
    pub speed_kmh: f64,
    /// Wheel rolling radius for the time column, mm.
    pub wheel_radius_mm: f64,
    /// Table samples per base pitch (per mesh cycle).
    pub samples_per_pitch: usize,
    /// Gauss–Legendre points of the tooth-compliance integrals.
    pub quadrature_points: usize,
    /// Mesh cycles of the table, count (1..=1000).
    pub cycles: usize,
    /// Pinion torque for the loaded mesh with profile deviations, N·m (adds loaded columns).
    pub pinion_torque_nm: Option<f64>,
    /// Amplitude of a sinusoidal profile deviation, the same on every pinion tooth, µm.
    pub profile_error_um: f64,
    /// Waves of that deviation along the path of contact, count (> 0).
    pub profile_error_waves: f64,
}

impl Default for TvmsInput {
    fn default() -> Self {
        let g = GearParams::default();
        let n = NumericsParams::default();
        TvmsInput {
            module_mm: gear_default("module_mm"),
            teeth_pinion: g.teeth_pinion,
            teeth_gear: g.teeth_gear,
            pressure_angle_deg: gear_default("pressure_angle_deg"),
            addendum_coeff: gear_default("addendum_coefficient"),
            clearance_coeff: gear_default("clearance_coefficient"),
            face_width_mm: gear_default("face_width_mm"),
            bore_pinion_mm: None,
            bore_gear_mm: None,
            youngs_modulus_gpa: units::gpa::to_user(g.youngs_modulus_pa),
            poisson_ratio: gear_default("poisson_ratio"),
            shift_pinion: gear_default("profile_shift_pinion"),
            shift_gear: gear_default("profile_shift_gear"),
            centre_distance_mm: None,
            speed_kmh: user_default_f64::<RunCase>("speed_kmh"),
            wheel_radius_mm: units::mm::to_user(LocomotiveParams::default().wheel_radius_m),
            samples_per_pitch: n.tvms_samples_per_pitch,
            quadrature_points: n.tvms_quadrature_points,
            cycles: 3,
            pinion_torque_nm: None,
            profile_error_um: gear_default("profile_waviness_um"),
            profile_error_waves: 1.0,
        }
    }
}

/// Input field, scale from the SI value to the field's unit and that unit, of a key of
/// [`GearPairParams`].
fn field_for(key: &str) -> Option<(&'static str, f64, &'static str)> {
    Some(match key {
        "module_m" => ("module_mm", 1e3, "mm"),
        "teeth_pinion" => ("teeth_pinion", 1.0, "teeth"),
        "teeth_gear" => ("teeth_gear", 1.0, "teeth"),
        "pressure_angle_rad" => ("pressure_angle_deg", 180.0 / std::f64::consts::PI, "deg"),
        "addendum_coeff" => ("addendum_coeff", 1.0, ""),
        "clearance_coeff" => ("clearance_coeff", 1.0, ""),
        "face_width_m" => ("face_width_mm", 1e3, "mm"),
        "bore_radius_pinion_m" => ("bore_pinion_mm", 1e3, "mm"),
        "bore_radius_gear_m" => ("bore_gear_mm", 1e3, "mm"),
        "youngs_modulus_pa" => ("youngs_modulus_gpa", 1e-9, "GPa"),
        "poisson_ratio" => ("poisson_ratio", 1.0, ""),
        "profile_shift_pinion" => ("shift_pinion", 1.0, ""),
        "profile_shift_gear" => ("shift_gear", 1.0, ""),
        "centre_distance_m" => ("centre_distance_mm", 1e3, "mm"),
        "samples_per_pitch" => ("samples_per_pitch", 1.0, "samples"),
        "quadrature_points" => ("quadrature_points", 1.0, "points"),
        _ => return None,
    })
}

/// A library input error re-keyed to the input field, its value in the field's unit.
fn to_field_error(err: Error) -> Error {
    if let Error::InvalidInput { key, value, reason } = &err
        && let Some((field, scale, unit)) = field_for(key)
    {
        let shown = value
            .parse::<f64>()
            .map(|v| format!("{} {unit}", v * scale))
            .unwrap_or_else(|_| value.clone());
        return Error::invalid(
            field,
            shown.trim_end(),
            format!("{reason} (library key `{key}` = {value}, SI units)"),
        );
    }
    err
}

/// Range check of a field that shares the definition of a case key.
fn check_doc(field: &str, v: f64, doc: &ParamDoc, key_path: &str) -> Result<()> {
    if v.is_finite() && doc.contains(v) {
        return Ok(());
    }
    Err(Error::invalid(
        field,
        v,
        format!(
            "must be {} (the range of case key `{key_path}`)",
            doc.range_text()
        ),
    ))
}

fn gear_key(field: &str, v: f64, key: &str) -> Result<()> {
    check_doc(field, v, GearParams::doc(key), &format!("{GEAR_KEY}.{key}"))
}

/// Range check of a field without a case key.
fn check(field: &str, v: f64, lo: f64, hi: f64, unit: &str, open_lo: bool) -> Result<()> {
    let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
    if ok {
        return Ok(());
    }
    let bracket = if open_lo { "(" } else { "[" };
    Err(Error::invalid(
        field,
        v,
        format!("must be in {bracket}{lo}, {hi}] {unit}"),
    ))
}

impl TvmsInput {
    fn root_radius_mm(&self, z: u32, x: f64) -> f64 {
        self.module_mm * (z as f64 / 2.0 - self.addendum_coeff - self.clearance_coeff + x)
    }

    /// Bore radii in mm: as given, else the estimate if it leaves a rim (≤ 0.8 r_f), else r_f/3
    /// (a solid blank on a shaft of about a third of the root diameter) [estimate].
    pub fn bores_mm(&self) -> (f64, f64) {
        let pick = |given: Option<f64>, estimate: f64, root: f64| {
            given.unwrap_or(if estimate <= 0.8 * root {
                estimate
            } else {
                root / 3.0
            })
        };
        (
            pick(
                self.bore_pinion_mm,
                gear_default("pinion_bore_radius_mm"),
                self.root_radius_mm(self.teeth_pinion, self.shift_pinion),
            ),
            pick(
                self.bore_gear_mm,
                gear_default("gear_bore_radius_mm"),
                self.root_radius_mm(self.teeth_gear, self.shift_gear),
            ),
        )
    }

    /// Checks every field; the error names the field, the value, the range and the unit.
    pub fn validate(&self) -> Result<()> {
        gear_key("module_mm", self.module_mm, "module_mm")?;
        gear_key("teeth_pinion", self.teeth_pinion as f64, "teeth_pinion")?;
        gear_key("teeth_gear", self.teeth_gear as f64, "teeth_gear")?;
        gear_key(
            "pressure_angle_deg",
            self.pressure_angle_deg,
            "pressure_angle_deg",
        )?;
        gear_key(
            "addendum_coeff",
            self.addendum_coeff,
            "addendum_coefficient",
        )?;
        gear_key(
            "clearance_coeff",
            self.clearance_coeff,
            "clearance_coefficient",
        )?;
        gear_key("face_width_mm", self.face_width_mm, "face_width_mm")?;
        let (bore_p, bore_g) = self.bores_mm();
        gear_key("bore_pinion_mm", bore_p, "pinion_bore_radius_mm")?;
        gear_key("bore_gear_mm", bore_g, "gear_bore_radius_mm")?;
        for (field, bore, z, x) in [
            (
                "bore_pinion_mm",
                bore_p,
                self.teeth_pinion,
                self.shift_pinion,
            ),
            ("bore_gear_mm", bore_g, self.teeth_gear, self.shift_gear),
        ] {
            let root = self.root_radius_mm(z, x);
            if !(bore.is_finite() && bore > 0.0 && bore < root) {
                return Err(Error::invalid(
                    field,
                    bore,
                    format!(
                        "the bore radius must be in (0, {root:.3}) mm, below the root radius of \
                         the {z}-tooth wheel"
                    ),
                ));
            }
        }
        check_doc(
            "youngs_modulus_gpa",
            units::gpa::from_user(self.youngs_modulus_gpa),
            GearParams::doc("youngs_modulus_pa"),
            &format!("{GEAR_KEY}.youngs_modulus_pa"),
        )
        .map_err(|_| {
            let doc = GearParams::doc("youngs_modulus_pa");
            Error::invalid(
                "youngs_modulus_gpa",
                self.youngs_modulus_gpa,
                format!(
                    "must be {} (the range of case key `{GEAR_KEY}.youngs_modulus_pa`)",
                    doc.range_text()
                ),
            )
        })?;
        gear_key("poisson_ratio", self.poisson_ratio, "poisson_ratio")?;
        gear_key("shift_pinion", self.shift_pinion, "profile_shift_pinion")?;
        gear_key("shift_gear", self.shift_gear, "profile_shift_gear")?;
        if let Some(c) = self.centre_distance_mm {
            check("centre_distance_mm", c, 0.0, 1.0e5, "mm", true)?;
        }
        check_doc(
            "speed_kmh",
            self.speed_kmh,
            RunCase::doc("speed_kmh"),
            "run.speed_kmh",
        )?;
        check_doc(
            "wheel_radius_mm",
            units::mm::from_user(self.wheel_radius_mm),
            LocomotiveParams::doc("wheel_radius_m"),
            "vehicle.locomotive.wheel_radius_m",
        )
        .map_err(|e| match e {
            Error::InvalidInput { key, reason, .. } => {
                Error::invalid(key, self.wheel_radius_mm, reason)
            }
            other => other,
        })?;
        check_doc(
            "samples_per_pitch",
            self.samples_per_pitch as f64,
            NumericsParams::doc("tvms_samples_per_pitch"),
            "numerics.tvms_samples_per_pitch",
        )?;
        check_doc(
            "quadrature_points",
            self.quadrature_points as f64,
            NumericsParams::doc("tvms_quadrature_points"),
            "numerics.tvms_quadrature_points",
        )?;
        if !(1..=1000).contains(&self.cycles) || self.cycles * self.samples_per_pitch > 5_000_000 {
            return Err(Error::invalid(
                "cycles",
                self.cycles,
                "must be in [1, 1000] mesh cycles, and cycles × samples per pitch at most \
                 5000000 rows",
            ));
        }
        if let Some(t) = self.pinion_torque_nm {
            check("pinion_torque_nm", t, 0.0, 1.0e7, "N·m", true)?;
        }
        gear_key(
            "profile_error_um",
            self.profile_error_um,
            "profile_waviness_um",
        )?;
        check(
            "profile_error_waves",
            self.profile_error_waves,
            0.0,
            100.0,
            "waves",
            true,
        )
    }
}

/// The pair's geometry in the summary (mm, degrees, GPa).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearPairReport {
    /// z1.
    pub teeth_pinion: u32,
    /// z2.
    pub teeth_gear: u32,
    /// Module, mm.
    pub module_mm: f64,
    /// α0, degrees.
    pub pressure_angle_deg: f64,
    /// Operating pressure angle α_w, degrees.
    pub operating_pressure_angle_deg: f64,
    /// h_a*.
    pub addendum_coeff: f64,
    /// c*.
    pub clearance_coeff: f64,
    /// b, mm.
    pub face_width_mm: f64,
    /// Pinion bore radius, mm.
    pub bore_radius_pinion_mm: f64,
    /// Gear bore radius, mm.
    pub bore_radius_gear_mm: f64,
    /// E, GPa.
    pub youngs_modulus_gpa: f64,
    /// ν.
    pub poisson_ratio: f64,
    /// x1.
    pub profile_shift_pinion: f64,
    /// x2.
    pub profile_shift_gear: f64,
    /// a_w, mm.
    pub centre_distance_mm: f64,
    /// Geometric normal backlash, mm.
    pub normal_backlash_mm: f64,
    /// r_b1, mm.
    pub base_radius_pinion_mm: f64,
    /// r_b2, mm.
    pub base_radius_gear_mm: f64,
    /// r_a1, mm.
    pub tip_radius_pinion_mm: f64,
    /// r_a2, mm.
    pub tip_radius_gear_mm: f64,
    /// r_f1, mm.
    pub root_radius_pinion_mm: f64,
    /// r_f2, mm.
    pub root_radius_gear_mm: f64,
    /// p_b, mm.
    pub base_pitch_mm: f64,
    /// Path of contact, mm.
    pub path_of_contact_mm: f64,
    /// Which defaults are estimates.
    pub estimates: &'static str,
}

/// Minimum, mean and maximum of the mesh stiffness over a cycle, N/m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StiffnessRange {
    /// Minimum, N/m.
    pub min: f64,
    /// Mean, N/m.
    pub mean: f64,
    /// Maximum, N/m.
    pub max: f64,
}

/// The ISO 6336-1 cross-check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Iso6336Report {
    /// Method and factors.
    pub method: &'static str,
    /// c′·b, single pair, N/m.
    pub single_pair_n_m: f64,
    /// c_γ·b, mesh, N/m.
    pub mesh_n_m: f64,
    /// Mean TVMS / c_γ·b, dimensionless.
    pub mean_tvms_to_iso: f64,
}

/// The loaded mesh with a profile deviation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadedReport {
    /// Pinion torque, N·m.
    pub pinion_torque_nm: f64,
    /// Force along the line of action, N.
    pub line_force_n: f64,
    /// Deviation amplitude, µm.
    pub profile_error_um: f64,
    /// Waves along the path of contact.
    pub profile_error_waves: f64,
    /// Mean loaded stiffness over the table, N/m.
    pub mean_loaded_stiffness_n_m: f64,
}

/// Summary of `gear tvms` (its `summary.json` less `out_dir`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TvmsReport {
    /// Library version.
    pub locodyn_version: &'static str,
    /// The pair.
    pub gear_pair: GearPairReport,
    /// Transverse contact ratio ε.
    pub contact_ratio: f64,
    /// floor(ε) and ceil(ε).
    pub pairs_in_contact: [f64; 2],
    /// Share of each mesh cycle with ceil(ε) pairs (ε − 1 for 1 < ε < 2).
    pub double_pair_share: f64,
    /// Mesh stiffness over a cycle, N/m.
    pub stiffness_n_m: StiffnessRange,
    /// ISO 6336-1 cross-check.
    pub iso6336: Iso6336Report,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Wheel radius, mm.
    pub wheel_radius_mm: f64,
    /// Mesh frequency f_m, Hz.
    pub mesh_frequency_hz: f64,
    /// 1/f_m, s.
    pub mesh_period_s: f64,
    /// Samples per base pitch.
    pub samples_per_pitch: usize,
    /// Gauss–Legendre points.
    pub quadrature_points: usize,
    /// The loaded mesh (null without `pinion_torque_nm`).
    pub loaded: Option<LoadedReport>,
    /// Warnings about the model (the Sainsot fillet-foundation fit used outside the range its
    /// coefficients were fitted on), one line each; empty when there are none.
    pub warnings: Vec<String>,
}

/// The loaded columns of the table.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct LoadedColumns {
    /// Loaded mesh stiffness, N/m.
    pub loaded_stiffness_n_m: Vec<f64>,
    /// Equivalent displacement excitation, m.
    pub excitation_m: Vec<f64>,
    /// Loaded static transmission error, m.
    pub static_transmission_error_m: Vec<f64>,
}

/// The mesh-stiffness table over `cycles` mesh cycles (the rows of tvms.csv).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TvmsTable {
    /// Mesh phase along the line of action, m.
    pub mesh_phase_m: Vec<f64>,
    /// Mesh phase per base pitch, dimensionless.
    pub mesh_cycle_fraction: Vec<f64>,
    /// Pinion rotation, rad.
    pub pinion_angle_rad: Vec<f64>,
    /// Pinion rotation, degrees.
    pub pinion_angle_deg: Vec<f64>,
    /// Time at the running speed, s.
    pub time_s: Vec<f64>,
    /// Mesh stiffness, N/m.
    pub stiffness_n_m: Vec<f64>,
    /// Tooth pairs in contact.
    pub pairs_in_contact: Vec<usize>,
    /// Stiffness of each tooth pair (column j = pair j + 1), N/m.
    pub pair_n_m: Vec<Vec<f64>>,
    /// The loaded columns (with `pinion_torque_nm`).
    pub loaded: Option<LoadedColumns>,
}

/// Everything `gear tvms` computes.
#[derive(Debug, Clone, PartialEq)]
pub struct TvmsOutput {
    /// The summary.
    pub report: TvmsReport,
    /// The table.
    pub table: TvmsTable,
    /// One pair along its path from its entry: pinion angle (degrees) and stiffness (N/m).
    pub single_pair: (Vec<f64>, Vec<f64>),
    /// Pinion rotation of one mesh cycle, rad.
    pub mesh_cycle_angle_rad: f64,
}

/// `gear tvms`: the time-varying mesh stiffness of a spur pair over its mesh cycle
/// (potential-energy method with the Sainsot fillet-foundation term), the contact ratio and
/// the ISO 6336-1 (method B) cross-check.
pub fn tvms(a: &TvmsInput) -> Result<TvmsOutput> {
    a.validate()?;
    let (bore_p, bore_g) = a.bores_mm();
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
        tooth_modulus: ToothModulus::PlaneStress,
    };
    let pair = GearPair::new(params).map_err(to_field_error)?;
    let options = TvmsOptions {
        samples_per_pitch: a.samples_per_pitch,
        quadrature_points: a.quadrature_points,
    };
    let mesh = MeshStiffness::new(&pair, &options).map_err(to_field_error)?;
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

    let rows = a.cycles * a.samples_per_pitch + 1;
    let step = pair.base_pitch_m / a.samples_per_pitch as f64;
    let column = || Vec::with_capacity(rows);
    let mut table = TvmsTable {
        mesh_phase_m: column(),
        mesh_cycle_fraction: column(),
        pinion_angle_rad: column(),
        pinion_angle_deg: column(),
        time_s: column(),
        stiffness_n_m: column(),
        pairs_in_contact: Vec::with_capacity(rows),
        pair_n_m: vec![column(); n_pairs],
        loaded: loaded.as_ref().map(|_| LoadedColumns::default()),
    };
    for i in 0..rows {
        let theta = i as f64 * step / rb1;
        let u = mesh.phase_of_pinion_angle(theta);
        let mut per = [0.0; MAX_PAIRS];
        let count = mesh.pairs_at_phase(u, &mut per);
        table.mesh_phase_m.push(u);
        table.mesh_cycle_fraction.push(u / pair.base_pitch_m);
        table.pinion_angle_rad.push(theta);
        table.pinion_angle_deg.push(theta.to_degrees());
        table.time_s.push(theta / omega_p);
        table.stiffness_n_m.push(mesh.at_phase(u));
        table.pairs_in_contact.push(count);
        for (col, k) in table.pair_n_m.iter_mut().zip(per) {
            col.push(k);
        }
        if let (Some((force, devs)), Some(cols)) = (&loaded, table.loaded.as_mut()) {
            let s = mesh
                .loaded_at_pinion_angle(theta, devs, *force)
                .map_err(to_field_error)?;
            cols.loaded_stiffness_n_m.push(s.stiffness_n_m);
            cols.excitation_m.push(s.excitation_m);
            cols.static_transmission_error_m
                .push(s.transmission_error_m);
        }
    }

    // One pair along its path, from its entry.
    let path_samples = 400;
    let single_pair = (0..=path_samples)
        .map(|i| {
            let x = pair.path_length_m() * i as f64 / path_samples as f64;
            ((x / rb1).to_degrees(), mesh.pair_at_position(x))
        })
        .unzip();

    let report = TvmsReport {
        locodyn_version: crate::VERSION,
        gear_pair: GearPairReport {
            teeth_pinion: pair.pinion.teeth,
            teeth_gear: pair.gear.teeth,
            module_mm: a.module_mm,
            pressure_angle_deg: a.pressure_angle_deg,
            operating_pressure_angle_deg: pair.operating_pressure_angle_rad.to_degrees(),
            addendum_coeff: a.addendum_coeff,
            clearance_coeff: a.clearance_coeff,
            face_width_mm: a.face_width_mm,
            bore_radius_pinion_mm: bore_p,
            bore_radius_gear_mm: bore_g,
            youngs_modulus_gpa: a.youngs_modulus_gpa,
            poisson_ratio: a.poisson_ratio,
            profile_shift_pinion: a.shift_pinion,
            profile_shift_gear: a.shift_gear,
            centre_distance_mm: pair.centre_distance_m * 1e3,
            normal_backlash_mm: pair.normal_backlash_m * 1e3,
            base_radius_pinion_mm: rb1 * 1e3,
            base_radius_gear_mm: pair.gear.base_radius_m * 1e3,
            tip_radius_pinion_mm: pair.pinion.tip_radius_m * 1e3,
            tip_radius_gear_mm: pair.gear.tip_radius_m * 1e3,
            root_radius_pinion_mm: pair.pinion.root_radius_m * 1e3,
            root_radius_gear_mm: pair.gear.root_radius_m * 1e3,
            base_pitch_mm: pair.base_pitch_m * 1e3,
            path_of_contact_mm: pair.path_length_m() * 1e3,
            estimates: "module, face width and bore radii of the defaults are estimates \
                        (docs/dynamics.md §3.4)",
        },
        contact_ratio: pair.contact_ratio,
        pairs_in_contact: [pair.contact_ratio.floor(), pair.contact_ratio.ceil()],
        double_pair_share: pair.contact_ratio - pair.contact_ratio.floor(),
        stiffness_n_m: StiffnessRange {
            min: mesh.min_n_m(),
            mean: mesh.mean_n_m(),
            max: mesh.max_n_m(),
        },
        iso6336: Iso6336Report {
            method: "ISO 6336-1 method B, C_M = 0.8, C_R = C_B = 1",
            single_pair_n_m: iso.single_pair_n_m,
            mesh_n_m: iso.mesh_n_m,
            mean_tvms_to_iso: mesh.mean_n_m() / iso.mesh_n_m,
        },
        speed_kmh: a.speed_kmh,
        wheel_radius_mm: a.wheel_radius_mm,
        mesh_frequency_hz: fm,
        mesh_period_s: 1.0 / fm,
        samples_per_pitch: a.samples_per_pitch,
        quadrature_points: a.quadrature_points,
        loaded: loaded
            .as_ref()
            .zip(table.loaded.as_ref())
            .map(|((force, _), cols)| {
                let k = &cols.loaded_stiffness_n_m;
                LoadedReport {
                    pinion_torque_nm: a.pinion_torque_nm.unwrap_or_default(),
                    line_force_n: *force,
                    profile_error_um: a.profile_error_um,
                    profile_error_waves: a.profile_error_waves,
                    mean_loaded_stiffness_n_m: k.iter().sum::<f64>() / k.len() as f64,
                }
            }),
        warnings: super::tvms::sainsot_range_warnings(&pair),
    };
    Ok(TvmsOutput {
        report,
        table,
        single_pair,
        mesh_cycle_angle_rad: mesh.mesh_cycle_angle_rad(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default pair is the HXD1C-class 23/120 estimate whose contact ratio docs/dynamics.md
    /// §3.4 gives as 1.731; the mean stiffness lies 0.7–1.0 × ISO 6336-1's c_γ·b (the
    /// potential-energy method is known to be softer, docs/validation.md "Gear").
    #[test]
    fn default_pair_and_table_shape() {
        let out = tvms(&TvmsInput {
            samples_per_pitch: 64,
            ..Default::default()
        })
        .unwrap();
        assert!((out.report.contact_ratio - 1.731).abs() < 5e-4);
        assert!((0.7..=1.0).contains(&out.report.iso6336.mean_tvms_to_iso));
        assert_eq!(out.table.stiffness_n_m.len(), 3 * 64 + 1);
        assert_eq!(out.table.pair_n_m.len(), 2);
        assert!(out.report.loaded.is_none() && out.table.loaded.is_none());
    }

    fn field_of(e: Error) -> String {
        match e {
            Error::InvalidInput { key, .. } => key,
            other => panic!("{other}"),
        }
    }

    /// Errors name the input field, also those found by the pair's own checks (undercut).
    #[test]
    fn errors_name_the_field() {
        let bad = [
            (
                TvmsInput {
                    module_mm: -3.0,
                    ..Default::default()
                },
                "module_mm",
            ),
            (
                TvmsInput {
                    teeth_pinion: 12,
                    bore_pinion_mm: Some(20.0),
                    ..Default::default()
                },
                "shift_pinion",
            ),
            (
                TvmsInput {
                    centre_distance_mm: Some(500.0),
                    ..Default::default()
                },
                "centre_distance_mm",
            ),
        ];
        for (input, field) in bad {
            assert_eq!(field_of(tvms(&input).unwrap_err()), field);
        }
    }
}

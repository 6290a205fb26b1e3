//! The case description: what a case file (TOML) may contain, its defaults with their sources,
//! validation with errors that name the key path, the value, the allowed range and the unit, and
//! command-line overrides (`--set key.path=value`).
//!
//! Every key carries its unit in its name (`speed_kmh`, `flat_length_mm`); values are converted
//! to SI once, when the model is built ([`crate::simulation::Simulation::from_case`]).

mod locomotive_case;
mod params;

use serde::{Deserialize, Serialize};

use crate::contact::Tread;
use crate::{Error, Result};

pub use params::{PARAMS, ParamDoc, param_doc};

/// A complete case. Every field has a default: an empty file is the built-in reference case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Case {
    /// Name of the case (used for the output folder).
    pub name: String,
    /// Run settings.
    pub run: RunCase,
    /// The vehicle.
    pub vehicle: VehicleCase,
    /// The ballasted track.
    pub track: TrackCase,
    /// Wheel–rail normal contact.
    pub contact: ContactCase,
    /// Vertical track irregularity.
    pub irregularity: IrregularityCase,
    /// Wheel defects (flats, polygonisation), any number, on any wheel.
    pub defects: Vec<DefectCase>,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            name: "reference".into(),
            run: RunCase::default(),
            vehicle: VehicleCase::default(),
            track: TrackCase::default(),
            contact: ContactCase::default(),
            irregularity: IrregularityCase::default(),
            defects: vec![DefectCase::default()],
        }
    }
}

/// Run settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunCase {
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Forward speed, km/h.
    pub speed_kmh: f64,
    /// Vehicle–track time step, s.
    pub time_step_s: f64,
    /// Interval of the recorded time histories, s (a multiple of the time step).
    pub output_interval_s: f64,
    /// Start-up time excluded from the statistics, s.
    pub settle_time_s: f64,
}

impl Default for RunCase {
    fn default() -> Self {
        RunCase {
            duration_s: 10.0,
            speed_kmh: 80.0,
            time_step_s: 5e-5,
            output_interval_s: 2e-4,
            settle_time_s: 0.5,
        }
    }
}

/// Which vehicle model runs, and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleCase {
    /// Vehicle model: `locomotive` or `single-wheel`.
    pub model: VehicleModel,
    /// Parameters of the locomotive model.
    pub locomotive: LocomotiveCase,
    /// Parameters of the single-wheel model.
    pub single_wheel: SingleWheelCase,
}

impl Default for VehicleCase {
    fn default() -> Self {
        VehicleCase {
            model: VehicleModel::Locomotive,
            locomotive: LocomotiveCase::default(),
            single_wheel: SingleWheelCase::default(),
        }
    }
}

/// Vehicle models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VehicleModel {
    /// The planar Co′Co′ locomotive with its traction drives.
    Locomotive,
    /// Unsprung mass, primary suspension, sprung mass: one wheel on the rail.
    SingleWheel,
}

pub use locomotive_case::{GearCase, LocomotiveCase, MotorBearingsCase, TractionCase};

/// Parameters of the single-wheel vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SingleWheelCase {
    /// Unsprung mass, kg.
    pub unsprung_mass_kg: f64,
    /// Sprung mass, kg.
    pub sprung_mass_kg: f64,
    /// Primary stiffness, N/m.
    pub primary_stiffness_n_m: f64,
    /// Primary damping, N·s/m.
    pub primary_damping_ns_m: f64,
    /// Wheel rolling radius, m.
    pub wheel_radius_m: f64,
}

impl Default for SingleWheelCase {
    fn default() -> Self {
        let p = crate::vehicle::SingleWheelParams::default();
        SingleWheelCase {
            unsprung_mass_kg: p.unsprung_mass_kg,
            sprung_mass_kg: p.sprung_mass_kg,
            primary_stiffness_n_m: p.primary_stiffness_n_m,
            primary_damping_ns_m: p.primary_damping_ns_m,
            wheel_radius_m: p.wheel_radius_m,
        }
    }
}

/// The ballasted track, per rail seat: the library's own parameter struct, whose field names
/// carry their units (`[track]` in the case file).
pub type TrackCase = crate::track::TrackParams;

/// Wheel–rail normal contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactCase {
    /// Tread type for the Hertz constant formula: `conical` or `worn`.
    pub tread: Tread,
    /// Hertz constant G, m/N^(2/3); 0 = from the tread formula.
    pub hertz_constant_m_n23: f64,
}

impl Default for ContactCase {
    fn default() -> Self {
        ContactCase {
            tread: Tread::Conical,
            hertz_constant_m_n23: 0.0,
        }
    }
}

/// Vertical track irregularity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IrregularityCase {
    /// Source: `none`, `spectrum` (random sample from a PSD) or `measured` (a CSV file).
    pub kind: IrregularityKind,
    /// Spectrum name (with `kind = "spectrum"`), e.g. `fra-6`, `german-low`, `chinese-trunk`.
    pub spectrum: String,
    /// Shortest wavelength of the random sample, m.
    pub min_wavelength_m: f64,
    /// Longest wavelength of the random sample, m.
    pub max_wavelength_m: f64,
    /// Seed of the ChaCha random generator.
    pub seed: u64,
    /// Length of the fade-in at the start of the track, m.
    pub fade_in_m: f64,
    /// Measured profile (with `kind = "measured"`): CSV file, columns position m, elevation m
    /// (positive downward), relative to the case file.
    pub file: String,
}

impl Default for IrregularityCase {
    fn default() -> Self {
        IrregularityCase {
            kind: IrregularityKind::Spectrum,
            spectrum: "fra-6".into(),
            min_wavelength_m: 1.0,
            max_wavelength_m: 50.0,
            seed: 1,
            fade_in_m: 20.0,
            file: String::new(),
        }
    }
}

/// Sources of track irregularity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IrregularityKind {
    /// A perfectly smooth rail.
    None,
    /// A random sample of a PSD.
    Spectrum,
    /// A measured profile from a file.
    Measured,
}

/// One wheel defect.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DefectCase {
    /// Wheel number, from 1.
    pub wheel: usize,
    /// Kind: `rounded-flat` (haversine), `chord-flat` (fresh) or `polygon`.
    pub kind: DefectKind,
    /// Flat length, mm.
    pub length_mm: f64,
    /// Flat depth, mm; 0 = from the length (L²/16R rounded, sagitta for a chord flat).
    pub depth_mm: f64,
    /// Wheel rotation angle at which the flat's leading edge reaches the rail, deg.
    pub start_angle_deg: f64,
    /// Polygon order (harmonics per revolution).
    pub order: u32,
    /// Polygon radius amplitude, mm.
    pub amplitude_mm: f64,
    /// Polygon phase, deg.
    pub phase_deg: f64,
}

impl Default for DefectCase {
    fn default() -> Self {
        DefectCase {
            wheel: 1,
            kind: DefectKind::RoundedFlat,
            length_mm: 30.0,
            depth_mm: 0.0,
            start_angle_deg: 90.0,
            order: 0,
            amplitude_mm: 0.0,
            phase_deg: 0.0,
        }
    }
}

/// Kinds of wheel defect.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DefectKind {
    /// Edge-rounded (haversine) flat.
    RoundedFlat,
    /// Fresh chord flat.
    ChordFlat,
    /// Harmonic out-of-roundness.
    Polygon,
}

impl Case {
    /// Parses a case from TOML text, applies `overrides` (`key.path=value`, the value in TOML
    /// syntax or a bare string), fills every default, and validates it.
    pub fn from_toml_str(text: &str, overrides: &[String]) -> Result<Case> {
        let mut table: toml::Table =
            toml::from_str(text).map_err(|e| Error::Parse(format!("case file: {e}")))?;
        for o in overrides {
            apply_override(&mut table, o)?;
        }
        let de = toml::Value::Table(table);
        let case: Case = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            Error::Parse(format!("case key `{path}`: {}", e.into_inner()))
        })?;
        case.validate()?;
        Ok(case)
    }

    /// The fully resolved case as TOML (every default filled in).
    pub fn to_toml_string(&self) -> String {
        // Serialising plain data structs cannot fail.
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every value against its documented range and the cross-checks between keys.
    pub fn validate(&self) -> Result<()> {
        let value = toml::Value::try_from(self)
            .map_err(|e| Error::Parse(format!("case cannot be represented: {e}")))?;
        params::check_ranges(&value)?;
        let name_ok = !self.name.is_empty()
            && self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
        if !name_ok {
            return Err(Error::invalid(
                "name",
                &self.name,
                "allowed: a non-empty name of letters, digits, '-', '_' and '.'",
            ));
        }
        let steps = self.run.output_interval_s / self.run.time_step_s;
        if (steps - steps.round()).abs() > 1e-6 || steps.round() < 1.0 {
            return Err(Error::invalid(
                "run.output_interval_s",
                self.run.output_interval_s,
                format!(
                    "allowed: a whole multiple (≥ 1) of run.time_step_s = {} s",
                    self.run.time_step_s
                ),
            ));
        }
        if self.run.settle_time_s >= self.run.duration_s {
            return Err(Error::invalid(
                "run.settle_time_s",
                self.run.settle_time_s,
                format!(
                    "allowed: less than run.duration_s = {} s",
                    self.run.duration_s
                ),
            ));
        }
        self.track.validate("track")?;
        let wheels = self.wheel_count();
        for (i, d) in self.defects.iter().enumerate() {
            if d.wheel < 1 || d.wheel > wheels {
                return Err(Error::invalid(
                    format!("defects[{i}].wheel"),
                    d.wheel,
                    format!("allowed: 1 to {wheels} (wheels of the vehicle)"),
                ));
            }
            if d.kind != DefectKind::Polygon && d.length_mm <= 0.0 {
                return Err(Error::invalid(
                    format!("defects[{i}].length_mm"),
                    d.length_mm,
                    "allowed: a flat length > 0 mm",
                ));
            }
            if d.kind == DefectKind::Polygon && d.order == 0 {
                return Err(Error::invalid(
                    format!("defects[{i}].order"),
                    d.order,
                    "allowed: a polygon order ≥ 1",
                ));
            }
        }
        match self.irregularity.kind {
            IrregularityKind::Measured if self.irregularity.file.trim().is_empty() => {
                return Err(Error::invalid(
                    "irregularity.file",
                    "\"\"",
                    "allowed: the path of a CSV file (position m, elevation m) when kind = \"measured\"",
                ));
            }
            IrregularityKind::Spectrum
                if self.irregularity.min_wavelength_m >= self.irregularity.max_wavelength_m =>
            {
                return Err(Error::invalid(
                    "irregularity.min_wavelength_m",
                    self.irregularity.min_wavelength_m,
                    format!(
                        "allowed: less than irregularity.max_wavelength_m = {} m",
                        self.irregularity.max_wavelength_m
                    ),
                ));
            }
            _ => {}
        }
        Ok(())
    }

    /// Number of wheels of the selected vehicle.
    pub fn wheel_count(&self) -> usize {
        match self.vehicle.model {
            VehicleModel::SingleWheel => 1,
            VehicleModel::Locomotive => self
                .vehicle
                .locomotive
                .wheelset_positions_m
                .iter()
                .map(Vec::len)
                .sum(),
        }
    }

    /// Rolling radius of wheel `wheel` (from 1), m.
    pub fn wheel_radius_m(&self, _wheel: usize) -> f64 {
        match self.vehicle.model {
            VehicleModel::SingleWheel => self.vehicle.single_wheel.wheel_radius_m,
            VehicleModel::Locomotive => self.vehicle.locomotive.wheel_radius_m,
        }
    }
}

/// Applies one `key.path=value` override to a TOML table. Array items are addressed as
/// `defects.0.length_mm` (index from 0).
fn apply_override(table: &mut toml::Table, text: &str) -> Result<()> {
    let (key, raw) = text.split_once('=').ok_or_else(|| {
        Error::invalid(
            "--set",
            text,
            "allowed: key.path=value, e.g. run.speed_kmh=60",
        )
    })?;
    let key = key.trim();
    let raw = raw.trim();
    let value: toml::Value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(Error::invalid(
            "--set",
            text,
            "allowed: a dotted key path such as run.speed_kmh",
        ));
    }
    let mut node = table;
    let mut i = 0;
    while i + 1 < parts.len() {
        let part = parts[i];
        let next_is_index = parts[i + 1].parse::<usize>().is_ok();
        let entry = node.entry(part.to_string()).or_insert_with(|| {
            if next_is_index {
                toml::Value::Array(Vec::new())
            } else {
                toml::Value::Table(toml::Table::new())
            }
        });
        match entry {
            toml::Value::Table(t) => node = t,
            toml::Value::Array(items) => {
                let idx: usize = parts[i + 1].parse().map_err(|_| {
                    Error::invalid("--set", text, format!("allowed: `{part}.<index>.<key>`"))
                })?;
                if idx > items.len() {
                    return Err(Error::invalid(
                        "--set",
                        text,
                        format!(
                            "`{part}` has {} items; index from 0 to {}",
                            items.len(),
                            items.len()
                        ),
                    ));
                }
                if idx == items.len() {
                    items.push(toml::Value::Table(toml::Table::new()));
                }
                match &mut items[idx] {
                    toml::Value::Table(t) => node = t,
                    _ => {
                        return Err(Error::invalid(
                            "--set",
                            text,
                            format!("`{part}` is not a list of tables"),
                        ));
                    }
                }
                i += 1;
                if i + 1 >= parts.len() {
                    return Err(Error::invalid(
                        "--set",
                        text,
                        "allowed: a key after the index",
                    ));
                }
            }
            _ => {
                return Err(Error::invalid(
                    "--set",
                    text,
                    format!("`{part}` is a value, not a table"),
                ));
            }
        }
        i += 1;
    }
    node.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_file_is_the_reference_case() {
        let c = Case::from_toml_str("", &[]).unwrap();
        assert_eq!(c, Case::default());
        let again = Case::from_toml_str(&c.to_toml_string(), &[]).unwrap();
        assert_eq!(again, c, "the resolved case.toml reproduces the case");
    }

    #[test]
    fn overrides_and_errors_name_the_key() {
        let c = Case::from_toml_str(
            "",
            &[
                "run.speed_kmh=60".into(),
                "defects.0.length_mm=45".into(),
                "name=abc".into(),
            ],
        )
        .unwrap();
        assert_eq!(c.run.speed_kmh, 60.0);
        assert_eq!(c.defects[0].length_mm, 45.0);
        assert_eq!(c.name, "abc");
        let e = Case::from_toml_str("[track]\nsleeper_spacing_m = 0.0\n", &[]).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("track.sleeper_spacing_m") && msg.contains(" m"),
            "{msg}"
        );
        let e = Case::from_toml_str("[track]\npad_stiffnes_n_m = 1.0\n", &[]).unwrap_err();
        assert!(e.to_string().contains("pad_stiffnes_n_m"), "{e}");
        let e = Case::from_toml_str("[run]\nspeed_kmh = nan\n", &[]).unwrap_err();
        assert!(e.to_string().contains("run.speed_kmh"), "{e}");
    }
}

//! One table documents every case key: what it is, its unit, the source of its default, and its
//! allowed range. `locodyn init` writes it as comments; [`check_ranges`] validates against it; a
//! test checks that no key of the case is missing from it.

use crate::{Error, Result};

/// Documentation and allowed range of one case key.
#[derive(Debug, Clone, Copy)]
pub struct ParamDoc {
    /// Key path; array items as `defects[].length_mm`.
    pub key: &'static str,
    /// Unit (as in the key name), or "-" for dimensionless / text.
    pub unit: &'static str,
    /// What the value is.
    pub doc: &'static str,
    /// Where the default comes from, or "estimate".
    pub source: &'static str,
    /// Smallest allowed value (numeric keys), `f64::NAN` for none.
    pub min: f64,
    /// Whether `min` itself is allowed.
    pub min_inclusive: bool,
    /// Largest allowed value (numeric keys), `f64::NAN` for none.
    pub max: f64,
}

const NONE: f64 = f64::NAN;

macro_rules! p {
    ($key:literal, $unit:literal, $doc:literal, $src:expr) => {
        ParamDoc {
            key: $key,
            unit: $unit,
            doc: $doc,
            source: $src,
            min: NONE,
            min_inclusive: true,
            max: NONE,
        }
    };
    ($key:literal, $unit:literal, $doc:literal, $src:expr, > $min:expr, <= $max:expr) => {
        ParamDoc {
            key: $key,
            unit: $unit,
            doc: $doc,
            source: $src,
            min: $min,
            min_inclusive: false,
            max: $max,
        }
    };
    ($key:literal, $unit:literal, $doc:literal, $src:expr, >= $min:expr, <= $max:expr) => {
        ParamDoc {
            key: $key,
            unit: $unit,
            doc: $doc,
            source: $src,
            min: $min,
            min_inclusive: true,
            max: $max,
        }
    };
}

const ZHAI2004: &str = "Zhai, Wang & Lin (2004) J. Sound Vib. 270:673-683, Table 1, per rail seat (dynamics.md §2.1) [C]";
const CN60: &str = "Chinese 60 kg/m rail (dynamics.md §2.1) [C2]";
const ISSUE2: &str =
    "single-wheel flat-impact case of the locodyn validation (25 t axle, 122.6 kN wheel load)";

/// Every key of the case, in file order.
pub const PARAMS: &[ParamDoc] = &[
    p!(
        "name",
        "-",
        "Name of the case; the default output folder is out/<name>",
        "-"
    ),
    p!("run.duration_s", "s", "Simulated duration", "paper Figures 5-9 show 10 s windows (estimate)", > 0.0, <= 3600.0),
    p!("run.speed_kmh", "km/h", "Forward speed", "paper §3: 80 km/h", > 0.0, <= 400.0),
    p!("run.time_step_s", "s", "Vehicle-track time step (Zhai explicit, stable for omega_max*dt < 2)", "paper §2.4: 5e-5 s", > 1e-7, <= 1e-3),
    p!("run.output_interval_s", "s", "Interval of the recorded time histories (a multiple of the time step)", "estimate: 5 kHz sampling, above 3 f_m", > 0.0, <= 1.0),
    p!("run.settle_time_s", "s", "Start-up time excluded from statistics and spectra", "estimate", >= 0.0, <= 3600.0),
    p!(
        "vehicle.model",
        "-",
        "Vehicle model: locomotive (planar Co'Co' with traction drives) or single-wheel",
        "-"
    ),
    p!("vehicle.locomotive.car_body_mass_kg", "kg", "Car body mass", "estimate: 150 t service mass (dynamics.md §3.1 [C]) minus bogies, wheelsets, motors", > 1000.0, <= 1e6),
    p!("vehicle.locomotive.car_body_pitch_inertia_kg_m2", "kg*m^2", "Car body pitch inertia", "estimate (dynamics.md §3.4)", > 1.0, <= 1e9),
    p!("vehicle.locomotive.car_body_cg_height_m", "m", "Height of the car body centre of gravity above the rail", "estimate", >= 0.0, <= 5.0),
    p!("vehicle.locomotive.bogie_mass_kg", "kg", "Bogie frame mass", "estimate (dynamics.md §3.4)", > 10.0, <= 1e5),
    p!("vehicle.locomotive.bogie_pitch_inertia_kg_m2", "kg*m^2", "Bogie frame pitch inertia", "estimate (dynamics.md §3.4)", > 1.0, <= 1e7),
    p!("vehicle.locomotive.bogie_cg_height_m", "m", "Height of the bogie frame centre of gravity above the rail", "estimate", >= 0.0, <= 3.0),
    p!("vehicle.locomotive.bogie_positions_m", "m", "Forward positions of the bogie centres from the car body centre (front first)", "estimate: half bogie spacing 5.65 m", >= -30.0, <= 30.0),
    p!("vehicle.locomotive.wheelset_positions_m", "m", "Forward positions of the wheelsets from their bogie centre, one list per bogie", "HXD1C bogie axle spacing 2250 + 2000 mm (dynamics.md §3.1) [C]", >= -10.0, <= 10.0),
    p!("vehicle.locomotive.wheelset_mass_kg", "kg", "Wheelset mass with gear wheel and axle boxes", "estimate (dynamics.md §3.4)", > 10.0, <= 2e4),
    p!("vehicle.locomotive.wheelset_polar_inertia_kg_m2", "kg*m^2", "Wheelset polar inertia with gear wheel", "estimate (dynamics.md §3.4)", > 0.1, <= 1e4),
    p!("vehicle.locomotive.wheel_radius_m", "m", "Wheel rolling radius", "HXD1C 1250 mm new wheel (dynamics.md §3.1) [C]", > 0.1, <= 1.0),
    p!("vehicle.locomotive.motor_mass_kg", "kg", "Traction motor housing (stator + gear case) mass", "estimate (dynamics.md §3.4)", > 10.0, <= 2e4),
    p!("vehicle.locomotive.motor_pitch_inertia_kg_m2", "kg*m^2", "Motor housing pitch inertia", "estimate (dynamics.md §3.4)", > 0.1, <= 1e5),
    p!("vehicle.locomotive.motor_cg_offset_m", "m", "Horizontal distance from the axle to the motor centre of gravity", "estimate", >= 0.0, <= 3.0),
    p!("vehicle.locomotive.motor_nose_offset_m", "m", "Horizontal distance from the axle to the motor nose (hanger rod)", "estimate", > 0.0, <= 3.0),
    p!("vehicle.locomotive.motor_sides", "-", "Side of each motor: +1 ahead of its axle, -1 behind", "estimate: motors toward the bogie centre, mirrored bogies", >= -1.0, <= 1.0),
    p!("vehicle.locomotive.pinion_elevation_deg", "deg", "Elevation of the pinion (rotor) axis above the axle, seen from the axle", "estimate", >= -60.0, <= 60.0),
    p!("vehicle.locomotive.rotor_mass_kg", "kg", "Rotor mass", "estimate", > 1.0, <= 1e4),
    p!("vehicle.locomotive.rotor_polar_inertia_kg_m2", "kg*m^2", "Rotor polar inertia", "estimate (dynamics.md §3.4: 15-30)", > 0.01, <= 1e3),
    p!("vehicle.locomotive.secondary_vertical_stiffness_n_m", "N/m", "Secondary vertical stiffness per bogie", "estimate (dynamics.md §3.4)", > 1e3, <= 1e9),
    p!("vehicle.locomotive.secondary_vertical_damping_ns_m", "N*s/m", "Secondary vertical damping per bogie", "estimate (dynamics.md §3.4)", >= 0.0, <= 1e8),
    p!("vehicle.locomotive.secondary_height_m", "m", "Height of the secondary springs above the rail", "estimate", >= 0.0, <= 5.0),
    p!("vehicle.locomotive.traction_rod_stiffness_n_m", "N/m", "Traction rod (body-bogie) stiffness per bogie", "estimate (dynamics.md §3.4)", > 1e3, <= 1e10),
    p!("vehicle.locomotive.traction_rod_damping_ns_m", "N*s/m", "Traction rod damping per bogie", "estimate", >= 0.0, <= 1e8),
    p!("vehicle.locomotive.traction_rod_height_m", "m", "Height of the (low-level) traction rods above the rail", "estimate", >= 0.0, <= 5.0),
    p!("vehicle.locomotive.primary_vertical_stiffness_n_m", "N/m", "Primary vertical stiffness per wheelset (two axle boxes)", "estimate (dynamics.md §3.4)", > 1e3, <= 1e10),
    p!("vehicle.locomotive.primary_vertical_damping_ns_m", "N*s/m", "Primary vertical damping per wheelset", "estimate (dynamics.md §3.4)", >= 0.0, <= 1e8),
    p!("vehicle.locomotive.primary_longitudinal_stiffness_n_m", "N/m", "Axle-box pull rod stiffness per wheelset", "estimate", > 1e3, <= 1e10),
    p!("vehicle.locomotive.primary_longitudinal_damping_ns_m", "N*s/m", "Axle-box pull rod damping per wheelset", "estimate", >= 0.0, <= 1e8),
    p!("vehicle.locomotive.motor_hanger_stiffness_n_m", "N/m", "Motor hanger rod (nose suspension) stiffness", "estimate (dynamics.md §3.4)", > 1e3, <= 1e10),
    p!("vehicle.locomotive.motor_hanger_damping_ns_m", "N*s/m", "Motor hanger rod damping", "estimate", >= 0.0, <= 1e8),
    p!("vehicle.locomotive.motor_axle_bearing_stiffness_n_m", "N/m", "Motor suspension (motor-axle) bearing stiffness, both directions", "estimate (dynamics.md §3.4)", > 1e5, <= 1e11),
    p!("vehicle.locomotive.motor_axle_bearing_damping_ns_m", "N*s/m", "Motor suspension bearing damping", "estimate", >= 0.0, <= 1e8),
    p!(
        "vehicle.locomotive.motor_bearings.model",
        "-",
        "Motor bearing model: roller (roller-cage dynamics, MODEL.md §5) or linear (radial springs)",
        "-"
    ),
    p!(
        "vehicle.locomotive.motor_bearings.drive_end_preset",
        "-",
        "Drive-end (pinion side) bearing: NU214EG15, NU2214EG15, NU2316-EST, NU318-EST",
        "NTN EG15 catalogue geometry (bearing.md §3) [V]; -EST presets are estimates"
    ),
    p!(
        "vehicle.locomotive.motor_bearings.non_drive_end_preset",
        "-",
        "Non-drive-end bearing preset",
        "NTN EG15 catalogue geometry (bearing.md §3) [V]"
    ),
    p!("vehicle.locomotive.motor_bearings.drive_end_axial_position_m", "m", "Axial position of the drive-end bearing from the rotor centre of gravity (towards the pinion positive)", "estimate", >= -2.0, <= 2.0),
    p!("vehicle.locomotive.motor_bearings.non_drive_end_axial_position_m", "m", "Axial position of the non-drive-end bearing from the rotor centre of gravity", "estimate", >= -2.0, <= 2.0),
    p!("vehicle.locomotive.motor_bearings.pinion_axial_position_m", "m", "Axial position of the pinion from the rotor centre of gravity", "estimate", >= -3.0, <= 3.0),
    p!("vehicle.locomotive.motor_bearings.operating_clearance_um", "um", "Diametral operating clearance of both bearings", "estimate: C3 class after fits and temperature, 20-50 um typical (bearing.md §3)", >= 0.0, <= 500.0),
    p!("vehicle.locomotive.motor_bearings.linear_stiffness_n_m", "N/m", "Radial stiffness of each bearing in the linear model", "estimate: NU 2xx near 10 kN (bearing.md §4)", > 1e5, <= 1e11),
    p!("vehicle.locomotive.motor_bearings.damping_ns_m", "N*s/m", "Radial damping of each bearing (film and housing), both models", "estimate", >= 0.0, <= 1e7),
    p!("vehicle.locomotive.motor_bearings.rotor_tilt_inertia_kg_m2", "kg*m^2", "Rotor moment of inertia about a transverse axis through its centre of gravity", "estimate: a 0.9 m, 500 kg rotor", > 0.01, <= 1e4),
    p!("vehicle.locomotive.motor_bearings.substeps", "-", "Bearing substeps per vehicle step (paper: 1e-5 s inside 5e-5 s)", "2: damage within 0.1 % of 10 substeps, docs/convergence.md", >= 1.0, <= 1000.0),
    p!("vehicle.locomotive.motor_bearings.viscosity_mm2_s", "mm^2/s", "Base-oil viscosity of the grease at operating temperature (ISO 281 kappa)", "estimate", > 1.0, <= 10000.0),
    p!("vehicle.locomotive.motor_bearings.contamination_factor", "-", "ISO 281 contamination factor e_C", "estimate: sealed, greased for life, normal cleanliness (ISO 281 guide, bearing.md §1.10)", >= 0.0, <= 1.0),
    p!("vehicle.locomotive.motor_bearings.reliability_percent", "%", "Reliability of the lives (90 gives a_1 = 1)", "ISO 281", >= 90.0, <= 99.95),
    p!("vehicle.locomotive.motor_bearings.lundberg_palmgren_lambda", "-", "Lundberg-Palmgren reduction factor lambda", "b_m x lambda_nu = 1.1 x 0.83 (bearing.md §5.3)", > 0.1, <= 2.0),
    p!("vehicle.locomotive.gear.module_mm", "mm", "Gear module", "estimate: gear-case clearance of a 1.25 m wheel (dynamics.md §3.4)", > 1.0, <= 30.0),
    p!("vehicle.locomotive.gear.teeth_pinion", "-", "Pinion teeth", "inferred from the 680.5 Hz mesh frequency (dynamics.md §3.2)", >= 8.0, <= 200.0),
    p!("vehicle.locomotive.gear.teeth_gear", "-", "Gear wheel teeth", "inferred from the 680.5 Hz mesh frequency (dynamics.md §3.2)", >= 8.0, <= 400.0),
    p!("vehicle.locomotive.gear.pressure_angle_deg", "deg", "Pressure angle", "dynamics.md §3.4", > 10.0, <= 35.0),
    p!("vehicle.locomotive.gear.addendum_coefficient", "-", "Addendum coefficient h_a*", "ISO 53 profile A", > 0.5, <= 1.5),
    p!("vehicle.locomotive.gear.clearance_coefficient", "-", "Tip clearance coefficient c*", "ISO 53 profile A", >= 0.1, <= 0.5),
    p!("vehicle.locomotive.gear.face_width_mm", "mm", "Face width", "estimate within 120-150 mm (dynamics.md §3.4)", > 5.0, <= 500.0),
    p!("vehicle.locomotive.gear.pinion_bore_radius_mm", "mm", "Pinion bore radius (motor shaft seat)", "estimate", > 5.0, <= 200.0),
    p!("vehicle.locomotive.gear.gear_bore_radius_mm", "mm", "Gear bore radius (axle seat)", "estimate", > 5.0, <= 400.0),
    p!("vehicle.locomotive.gear.youngs_modulus_pa", "Pa", "Young's modulus of the gears", "typical gear steel", > 1e10, <= 5e11),
    p!("vehicle.locomotive.gear.poisson_ratio", "-", "Poisson ratio of the gears", "typical gear steel", > 0.0, <= 0.5),
    p!("vehicle.locomotive.gear.half_backlash_mm", "mm", "Half backlash along the line of action", "estimate", >= 0.0, <= 2.0),
    p!("vehicle.locomotive.gear.mesh_damping_ratio", "-", "Mesh damping ratio", "dynamics.md §4.4 [M]: 0.07-0.1 typical", >= 0.0, <= 1.0),
    p!("vehicle.locomotive.gear.profile_waviness_um", "um", "Tooth profile waviness amplitude of every pinion tooth (load sharing, Chen et al. 2020); 0 = ideal involutes", "-", >= -50.0, <= 50.0),
    p!("vehicle.locomotive.gear.profile_waviness_wavelength_mm", "mm", "Wavelength of the profile waviness along the line of action", "estimate", > 0.1, <= 100.0),
    p!("vehicle.locomotive.gear.eccentricity_error_um", "um", "Manufacturing/assembly error: amplitude of a once-per-pinion-revolution error along the line of action", "-", >= 0.0, <= 200.0),
    p!(
        "vehicle.locomotive.traction.creep_law",
        "-",
        "Creep law: kalker-she, polach-dry, polach-wet",
        "dynamics.md §6"
    ),
    p!("vehicle.locomotive.traction.friction_coefficient", "-", "Friction coefficient of the Kalker + Shen-Hedrick-Elkins law", "estimate: locomotive adhesion level", > 0.0, <= 1.0),
    p!("vehicle.locomotive.traction.rail_crown_radius_m", "m", "Rail head crown radius (contact ellipse)", "CN60 (dynamics.md §6.2) [M]", > 0.01, <= 10.0),
    p!("vehicle.locomotive.traction.locomotive_resistance_a_n_kn", "N/kN", "Locomotive running resistance w = a + b v + c v^2: a", "[M] TB/T 1407 as commonly quoted; verify", >= 0.0, <= 20.0),
    p!("vehicle.locomotive.traction.locomotive_resistance_b_n_kn_per_kmh", "N/kN/(km/h)", "Locomotive running resistance: b", "[M] TB/T 1407; verify", >= 0.0, <= 1.0),
    p!("vehicle.locomotive.traction.locomotive_resistance_c_n_kn_per_kmh2", "N/kN/(km/h)^2", "Locomotive running resistance: c", "[M] TB/T 1407; verify", >= 0.0, <= 0.1),
    p!("vehicle.locomotive.traction.trailing_mass_t", "t", "Mass of the hauled train", "estimate: a 5000 t heavy-haul train", >= 0.0, <= 1e5),
    p!("vehicle.locomotive.traction.trailing_resistance_a_n_kn", "N/kN", "Wagon running resistance: a", "[M] TB/T 1407 loaded freight wagons; verify", >= 0.0, <= 20.0),
    p!("vehicle.locomotive.traction.trailing_resistance_b_n_kn_per_kmh", "N/kN/(km/h)", "Wagon running resistance: b", "[M] TB/T 1407; verify", >= 0.0, <= 1.0),
    p!("vehicle.locomotive.traction.trailing_resistance_c_n_kn_per_kmh2", "N/kN/(km/h)^2", "Wagon running resistance: c", "[M] TB/T 1407; verify", >= 0.0, <= 0.1),
    p!("vehicle.locomotive.traction.speed_gain_nm_s_m", "N*m*s/m", "Speed controller proportional gain per motor", "estimate: about 1 s response", >= 0.0, <= 1e7),
    p!("vehicle.locomotive.traction.speed_integral_gain_nm_m", "N*m/m", "Speed controller integral gain per motor", "estimate", >= 0.0, <= 1e7),
    p!("vehicle.locomotive.traction.torque_ramp_s", "s", "Ramp-up time of the feed-forward torque; 0 = start in steady traction (torque in the static solve)", "-", >= 0.0, <= 100.0),
    p!("vehicle.single_wheel.unsprung_mass_kg", "kg", "Unsprung mass on the rail", ISSUE2, > 0.0, <= 1e5),
    p!("vehicle.single_wheel.sprung_mass_kg", "kg", "Sprung mass on the primary suspension", ISSUE2, > 0.0, <= 1e6),
    p!("vehicle.single_wheel.primary_stiffness_n_m", "N/m", "Primary suspension stiffness", ISSUE2, > 0.0, <= 1e10),
    p!("vehicle.single_wheel.primary_damping_ns_m", "N*s/m", "Primary suspension damping", ISSUE2, >= 0.0, <= 1e8),
    p!("vehicle.single_wheel.wheel_radius_m", "m", "Wheel rolling radius", "HXD1C 1250 mm new wheel (dynamics.md §3.1) [C]", > 0.1, <= 1.0),
    p!("track.rail_youngs_modulus_pa", "Pa", "Rail Young's modulus", CN60, > 1e9, <= 1e13),
    p!("track.rail_second_moment_m4", "m^4", "Rail second moment of area", CN60, > 1e-7, <= 1e-3),
    p!("track.rail_mass_kg_m", "kg/m", "Rail mass per metre", CN60, > 1.0, <= 1000.0),
    p!("track.rail_modal_damping_ratio", "-", "Modal damping ratio of the rail bending modes", "Zhai's model has none (dynamics.md §2.2)", >= 0.0, <= 0.5),
    p!("track.rail_min_wavelength_m", "m", "Shortest rail mode wavelength kept (sets the number of modes)", "2 sleeper bays, f_max about 1.75 kHz: converged, docs/convergence.md", > 0.0, <= 1e4),
    p!("track.pad_stiffness_n_m", "N/m", "Rail pad stiffness", ZHAI2004, > 1e5, <= 1e11),
    p!("track.pad_damping_ns_m", "N*s/m", "Rail pad damping", ZHAI2004, >= 0.0, <= 1e8),
    p!("track.sleeper_mass_kg", "kg", "Half-sleeper mass", ZHAI2004, > 1.0, <= 1e4),
    p!("track.sleeper_spacing_m", "m", "Sleeper spacing", ZHAI2004, > 0.3, <= 1.0),
    p!("track.sleeper_count", "-", "Sleeper bays of the periodic (ring) track; even", "estimate: 128 bays = 69.8 m, converged, docs/convergence.md", >= 8.0, <= 8192.0),
    p!("track.ballast_mass_kg", "kg", "Vibrating ballast mass per rail seat", ZHAI2004, > 1.0, <= 1e5),
    p!("track.ballast_stiffness_n_m", "N/m", "Ballast vertical stiffness", ZHAI2004, > 1e5, <= 1e11),
    p!("track.ballast_damping_ns_m", "N*s/m", "Ballast vertical damping", ZHAI2004, >= 0.0, <= 1e8),
    p!("track.ballast_shear_stiffness_n_m", "N/m", "Shear stiffness between adjacent ballast blocks", "Zhai 2004 [M]; 7.8e7 in a public Zhai-model code [C]", >= 0.0, <= 1e11),
    p!("track.ballast_shear_damping_ns_m", "N*s/m", "Shear damping between adjacent ballast blocks", "Zhai 2004 [M]; 8e4 in a public Zhai-model code [C]", >= 0.0, <= 1e8),
    p!("track.subgrade_stiffness_n_m", "N/m", "Subgrade stiffness", ZHAI2004, > 1e5, <= 1e11),
    p!("track.subgrade_damping_ns_m", "N*s/m", "Subgrade damping", ZHAI2004, >= 0.0, <= 1e8),
    p!(
        "contact.tread",
        "-",
        "Tread type for the Hertz constant: conical (G = 4.57 R^-0.149 1e-8) or worn (G = 3.86 R^-0.115 1e-8)",
        "Zhai's model (dynamics.md §2.3) [C]"
    ),
    p!("contact.hertz_constant_m_n23", "m/N^(2/3)", "Hertz contact constant G; 0 = from the tread formula", "dynamics.md §2.3", >= 0.0, <= 1e-6),
    p!(
        "irregularity.kind",
        "-",
        "Track irregularity: none, spectrum (random sample of a PSD) or measured (CSV file)",
        "the paper runs on a measured irregularity; an FRA class-6 sample stands in (estimate)"
    ),
    p!(
        "irregularity.spectrum",
        "-",
        "PSD with kind = spectrum: fra-1 ... fra-6, german-low, german-high, chinese-trunk, chinese-trunk-right, chinese-cwr60-left, chinese-cwr60-right",
        "FRA class 6 (dynamics.md §5.1 [C])"
    ),
    p!("irregularity.min_wavelength_m", "m", "Shortest wavelength of the random sample", "dynamics.md §5.4: 0.5-50 m or 1-50 m common", > 0.01, <= 1000.0),
    p!("irregularity.max_wavelength_m", "m", "Longest wavelength of the random sample", "dynamics.md §5.4", > 0.01, <= 1000.0),
    p!("irregularity.seed", "-", "Seed of the ChaCha random generator", "-", >= 0.0, <= 1.8446744073709552e19),
    p!("irregularity.fade_in_m", "m", "Fade-in length at the start of the track", "estimate (dynamics.md §5.4 ramps the first 10-20 %)", >= 0.0, <= 1e5),
    p!(
        "irregularity.file",
        "-",
        "Measured profile with kind = measured: CSV, columns position m, elevation m (down), relative to the case file",
        "-"
    ),
    p!("defects[].wheel", "-", "Wheel number, from 1", "-", >= 1.0, <= 64.0),
    p!(
        "defects[].kind",
        "-",
        "rounded-flat (haversine), chord-flat (fresh) or polygon",
        "MODEL.md §3.2"
    ),
    p!("defects[].length_mm", "mm", "Flat length", "paper §3: 30 mm", >= 0.0, <= 200.0),
    p!("defects[].depth_mm", "mm", "Flat depth; 0 = from the length (L^2/16R rounded, sagitta chord)", "dynamics.md §2.4 [M]", >= 0.0, <= 10.0),
    p!("defects[].start_angle_deg", "deg", "Wheel rotation angle at which the flat's leading edge reaches the rail", "estimate", >= -360000.0, <= 360000.0),
    p!("defects[].order", "-", "Polygon order (harmonics per revolution)", "-", >= 0.0, <= 1000.0),
    p!("defects[].amplitude_mm", "mm", "Polygon radius amplitude", "-", >= -5.0, <= 5.0),
    p!("defects[].phase_deg", "deg", "Polygon phase", "-", >= -360000.0, <= 360000.0),
];

/// The documentation of `key` (array items as `defects[].x`).
pub fn param_doc(key: &str) -> Option<&'static ParamDoc> {
    // Items of arrays of numbers (`bogie_positions_m[]`) share the array's entry.
    let mut k = key;
    loop {
        if let Some(p) = PARAMS.iter().find(|p| p.key == k) {
            return Some(p);
        }
        k = k.strip_suffix("[]")?;
    }
}

fn range_text(p: &ParamDoc) -> String {
    let lo = if p.min_inclusive { "≥" } else { ">" };
    format!("allowed: {lo} {} and ≤ {} {}", p.min, p.max, p.unit)
}

/// Checks every numeric key of the serialised case against its range.
pub(super) fn check_ranges(case: &toml::Value) -> Result<()> {
    fn walk(v: &toml::Value, key: &str, doc_key: &str) -> Result<()> {
        match v {
            toml::Value::Table(t) => {
                for (k, child) in t {
                    let key2 = if key.is_empty() {
                        k.clone()
                    } else {
                        format!("{key}.{k}")
                    };
                    let doc2 = if doc_key.is_empty() {
                        k.clone()
                    } else {
                        format!("{doc_key}.{k}")
                    };
                    walk(child, &key2, &doc2)?;
                }
                Ok(())
            }
            toml::Value::Array(items) => {
                for (i, child) in items.iter().enumerate() {
                    walk(child, &format!("{key}[{i}]"), &format!("{doc_key}[]"))?;
                }
                Ok(())
            }
            toml::Value::Float(_) | toml::Value::Integer(_) => {
                let x = match v {
                    toml::Value::Float(f) => *f,
                    toml::Value::Integer(i) => *i as f64,
                    _ => unreachable!(),
                };
                let Some(p) = param_doc(doc_key) else {
                    return Ok(());
                };
                if p.min.is_nan() {
                    return Ok(());
                }
                let low_ok = if p.min_inclusive {
                    x >= p.min
                } else {
                    x > p.min
                };
                if !(low_ok && x <= p.max) {
                    return Err(Error::invalid(key, x, range_text(p)));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
    walk(case, "", "")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;

    /// Every key of the default case is documented (and nothing documented is stale).
    #[test]
    fn every_key_documented() {
        let v = toml::Value::try_from(Case::default()).unwrap();
        let mut keys = Vec::new();
        fn collect(v: &toml::Value, key: &str, out: &mut Vec<String>) {
            match v {
                toml::Value::Table(t) => {
                    for (k, c) in t {
                        let k2 = if key.is_empty() {
                            k.clone()
                        } else {
                            format!("{key}.{k}")
                        };
                        collect(c, &k2, out);
                    }
                }
                toml::Value::Array(items) => {
                    for c in items {
                        collect(c, &format!("{key}[]"), out);
                    }
                }
                _ => out.push(key.to_string()),
            }
        }
        collect(&v, "", &mut keys);
        for k in &keys {
            assert!(param_doc(k).is_some(), "undocumented case key {k}");
        }
        for p in PARAMS {
            assert!(
                keys.iter()
                    .any(|k| k.trim_end_matches("[]") == p.key || k == p.key),
                "documented key {} not in the case",
                p.key
            );
        }
    }
}

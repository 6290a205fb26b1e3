//! Case keys of the locomotive model, with conversion to [`LocomotiveParams`].

use serde::{Deserialize, Serialize};

use crate::bearing::presets::{preset, preset_names};
use crate::contact::creep::{CreepLaw, CreepParams};
use crate::gear::geometry::GearPairParams;
use crate::vehicle::LocomotiveParams;
use crate::vehicle::locomotive::default_bearing;
use crate::vehicle::motor_bearings::{BearingLifeSettings, MotorBearingModel, MotorBearingParams};
use crate::{Error, Result};

/// The locomotive (defaults: [`LocomotiveParams::default`], an HXD1C-class estimate).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct LocomotiveCase {
    pub car_body_mass_kg: f64,
    pub car_body_pitch_inertia_kg_m2: f64,
    pub car_body_cg_height_m: f64,
    pub bogie_mass_kg: f64,
    pub bogie_pitch_inertia_kg_m2: f64,
    pub bogie_cg_height_m: f64,
    pub bogie_positions_m: Vec<f64>,
    pub wheelset_positions_m: Vec<Vec<f64>>,
    pub wheelset_mass_kg: f64,
    pub wheelset_polar_inertia_kg_m2: f64,
    pub wheel_radius_m: f64,
    pub motor_mass_kg: f64,
    pub motor_pitch_inertia_kg_m2: f64,
    pub motor_cg_offset_m: f64,
    pub motor_nose_offset_m: f64,
    pub motor_sides: Vec<f64>,
    pub pinion_elevation_deg: f64,
    pub rotor_mass_kg: f64,
    pub rotor_polar_inertia_kg_m2: f64,
    pub secondary_vertical_stiffness_n_m: f64,
    pub secondary_vertical_damping_ns_m: f64,
    pub secondary_height_m: f64,
    pub traction_rod_stiffness_n_m: f64,
    pub traction_rod_damping_ns_m: f64,
    pub traction_rod_height_m: f64,
    pub primary_vertical_stiffness_n_m: f64,
    pub primary_vertical_damping_ns_m: f64,
    pub primary_longitudinal_stiffness_n_m: f64,
    pub primary_longitudinal_damping_ns_m: f64,
    pub motor_hanger_stiffness_n_m: f64,
    pub motor_hanger_damping_ns_m: f64,
    pub motor_axle_bearing_stiffness_n_m: f64,
    pub motor_axle_bearing_damping_ns_m: f64,
    /// The two bearings of every traction motor.
    pub motor_bearings: MotorBearingsCase,
    /// The traction gear pair.
    pub gear: GearCase,
    /// Creep, resistance and speed control.
    pub traction: TractionCase,
}

/// The traction gear pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct GearCase {
    pub module_mm: f64,
    pub teeth_pinion: u32,
    pub teeth_gear: u32,
    pub pressure_angle_deg: f64,
    pub addendum_coefficient: f64,
    pub clearance_coefficient: f64,
    pub face_width_mm: f64,
    pub pinion_bore_radius_mm: f64,
    pub gear_bore_radius_mm: f64,
    pub youngs_modulus_pa: f64,
    pub poisson_ratio: f64,
    pub half_backlash_mm: f64,
    pub mesh_damping_ratio: f64,
    pub profile_waviness_um: f64,
    pub profile_waviness_wavelength_mm: f64,
    pub eccentricity_error_um: f64,
}

/// Creep, running resistance and speed control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct TractionCase {
    pub creep_law: CreepLaw,
    pub friction_coefficient: f64,
    pub rail_crown_radius_m: f64,
    pub locomotive_resistance_a_n_kn: f64,
    pub locomotive_resistance_b_n_kn_per_kmh: f64,
    pub locomotive_resistance_c_n_kn_per_kmh2: f64,
    pub trailing_mass_t: f64,
    pub trailing_resistance_a_n_kn: f64,
    pub trailing_resistance_b_n_kn_per_kmh: f64,
    pub trailing_resistance_c_n_kn_per_kmh2: f64,
    pub speed_gain_nm_s_m: f64,
    pub speed_integral_gain_nm_m: f64,
    pub torque_ramp_s: f64,
}

impl Default for LocomotiveCase {
    fn default() -> Self {
        let p = LocomotiveParams::default();
        let g = &p.gear;
        LocomotiveCase {
            car_body_mass_kg: p.car_body_mass_kg,
            car_body_pitch_inertia_kg_m2: p.car_body_pitch_inertia_kg_m2,
            car_body_cg_height_m: p.car_body_cg_height_m,
            bogie_mass_kg: p.bogie_mass_kg,
            bogie_pitch_inertia_kg_m2: p.bogie_pitch_inertia_kg_m2,
            bogie_cg_height_m: p.bogie_cg_height_m,
            bogie_positions_m: p.bogie_positions_m.clone(),
            wheelset_positions_m: p.wheelset_positions_m.clone(),
            wheelset_mass_kg: p.wheelset_mass_kg,
            wheelset_polar_inertia_kg_m2: p.wheelset_polar_inertia_kg_m2,
            wheel_radius_m: p.wheel_radius_m,
            motor_mass_kg: p.motor_mass_kg,
            motor_pitch_inertia_kg_m2: p.motor_pitch_inertia_kg_m2,
            motor_cg_offset_m: p.motor_cg_offset_m,
            motor_nose_offset_m: p.motor_nose_offset_m,
            motor_sides: p.motor_sides.clone(),
            pinion_elevation_deg: p.pinion_elevation_rad.to_degrees(),
            rotor_mass_kg: p.rotor_mass_kg,
            rotor_polar_inertia_kg_m2: p.rotor_polar_inertia_kg_m2,
            secondary_vertical_stiffness_n_m: p.secondary_vertical_stiffness_n_m,
            secondary_vertical_damping_ns_m: p.secondary_vertical_damping_ns_m,
            secondary_height_m: p.secondary_height_m,
            traction_rod_stiffness_n_m: p.traction_rod_stiffness_n_m,
            traction_rod_damping_ns_m: p.traction_rod_damping_ns_m,
            traction_rod_height_m: p.traction_rod_height_m,
            primary_vertical_stiffness_n_m: p.primary_vertical_stiffness_n_m,
            primary_vertical_damping_ns_m: p.primary_vertical_damping_ns_m,
            primary_longitudinal_stiffness_n_m: p.primary_longitudinal_stiffness_n_m,
            primary_longitudinal_damping_ns_m: p.primary_longitudinal_damping_ns_m,
            motor_hanger_stiffness_n_m: p.motor_hanger_stiffness_n_m,
            motor_hanger_damping_ns_m: p.motor_hanger_damping_ns_m,
            motor_axle_bearing_stiffness_n_m: p.motor_axle_bearing_stiffness_n_m,
            motor_axle_bearing_damping_ns_m: p.motor_axle_bearing_damping_ns_m,
            motor_bearings: MotorBearingsCase {
                model: p.motor_bearing_model,
                drive_end_preset: "NU2214EG15".into(),
                non_drive_end_preset: "NU214EG15".into(),
                drive_end_axial_position_m: p.drive_end_bearing.axial_position_m,
                non_drive_end_axial_position_m: p.non_drive_end_bearing.axial_position_m,
                pinion_axial_position_m: p.pinion_axial_position_m,
                operating_clearance_um: p.drive_end_bearing.geometry.diametral_clearance_m * 1e6,
                linear_stiffness_n_m: p.drive_end_bearing.linear_stiffness_n_m,
                damping_ns_m: p.drive_end_bearing.damping_ns_m,
                rotor_tilt_inertia_kg_m2: p.rotor_tilt_inertia_kg_m2,
                substeps: p.bearing_substeps,
                viscosity_mm2_s: p.bearing_life.viscosity_mm2_s,
                contamination_factor: p.bearing_life.contamination_factor,
                reliability_percent: p.bearing_life.reliability_percent,
                lundberg_palmgren_lambda: p.bearing_life.lp_lambda,
            },
            gear: GearCase {
                module_mm: g.module_m * 1e3,
                teeth_pinion: g.teeth_pinion,
                teeth_gear: g.teeth_gear,
                pressure_angle_deg: g.pressure_angle_rad.to_degrees(),
                addendum_coefficient: g.addendum_coeff,
                clearance_coefficient: g.clearance_coeff,
                face_width_mm: g.face_width_m * 1e3,
                pinion_bore_radius_mm: g.bore_radius_pinion_m * 1e3,
                gear_bore_radius_mm: g.bore_radius_gear_m * 1e3,
                youngs_modulus_pa: g.youngs_modulus_pa,
                poisson_ratio: g.poisson_ratio,
                half_backlash_mm: p.gear_half_backlash_m * 1e3,
                mesh_damping_ratio: p.gear_mesh_damping_ratio,
                profile_waviness_um: p.gear_profile_waviness_m * 1e6,
                profile_waviness_wavelength_mm: p.gear_profile_waviness_wavelength_m * 1e3,
                eccentricity_error_um: p.gear_eccentricity_error_m * 1e6,
            },
            traction: TractionCase {
                creep_law: p.creep.law,
                friction_coefficient: p.creep.friction,
                rail_crown_radius_m: p.creep.rail_crown_radius_m,
                locomotive_resistance_a_n_kn: p.locomotive_resistance_n_kn[0],
                locomotive_resistance_b_n_kn_per_kmh: p.locomotive_resistance_n_kn[1],
                locomotive_resistance_c_n_kn_per_kmh2: p.locomotive_resistance_n_kn[2],
                trailing_mass_t: p.trailing_mass_kg / 1e3,
                trailing_resistance_a_n_kn: p.trailing_resistance_n_kn[0],
                trailing_resistance_b_n_kn_per_kmh: p.trailing_resistance_n_kn[1],
                trailing_resistance_c_n_kn_per_kmh2: p.trailing_resistance_n_kn[2],
                speed_gain_nm_s_m: p.speed_gain_nm_s_m,
                speed_integral_gain_nm_m: p.speed_integral_gain_nm_m,
                torque_ramp_s: p.torque_ramp_s,
            },
        }
    }
}

impl Default for GearCase {
    fn default() -> Self {
        LocomotiveCase::default().gear
    }
}

impl Default for TractionCase {
    fn default() -> Self {
        LocomotiveCase::default().traction
    }
}

impl LocomotiveCase {
    /// The locomotive parameters in SI at the reference speed `speed_m_s`.
    pub fn to_params(&self, speed_m_s: f64) -> Result<LocomotiveParams> {
        let g = &self.gear;
        let t = &self.traction;
        Ok(LocomotiveParams {
            car_body_mass_kg: self.car_body_mass_kg,
            car_body_pitch_inertia_kg_m2: self.car_body_pitch_inertia_kg_m2,
            car_body_cg_height_m: self.car_body_cg_height_m,
            bogie_mass_kg: self.bogie_mass_kg,
            bogie_pitch_inertia_kg_m2: self.bogie_pitch_inertia_kg_m2,
            bogie_cg_height_m: self.bogie_cg_height_m,
            bogie_positions_m: self.bogie_positions_m.clone(),
            wheelset_positions_m: self.wheelset_positions_m.clone(),
            wheelset_mass_kg: self.wheelset_mass_kg,
            wheelset_polar_inertia_kg_m2: self.wheelset_polar_inertia_kg_m2,
            wheel_radius_m: self.wheel_radius_m,
            motor_mass_kg: self.motor_mass_kg,
            motor_pitch_inertia_kg_m2: self.motor_pitch_inertia_kg_m2,
            motor_cg_offset_m: self.motor_cg_offset_m,
            motor_nose_offset_m: self.motor_nose_offset_m,
            motor_sides: self.motor_sides.clone(),
            pinion_elevation_rad: self.pinion_elevation_deg.to_radians(),
            rotor_mass_kg: self.rotor_mass_kg,
            rotor_polar_inertia_kg_m2: self.rotor_polar_inertia_kg_m2,
            secondary_vertical_stiffness_n_m: self.secondary_vertical_stiffness_n_m,
            secondary_vertical_damping_ns_m: self.secondary_vertical_damping_ns_m,
            secondary_height_m: self.secondary_height_m,
            traction_rod_stiffness_n_m: self.traction_rod_stiffness_n_m,
            traction_rod_damping_ns_m: self.traction_rod_damping_ns_m,
            traction_rod_height_m: self.traction_rod_height_m,
            primary_vertical_stiffness_n_m: self.primary_vertical_stiffness_n_m,
            primary_vertical_damping_ns_m: self.primary_vertical_damping_ns_m,
            primary_longitudinal_stiffness_n_m: self.primary_longitudinal_stiffness_n_m,
            primary_longitudinal_damping_ns_m: self.primary_longitudinal_damping_ns_m,
            motor_hanger_stiffness_n_m: self.motor_hanger_stiffness_n_m,
            motor_hanger_damping_ns_m: self.motor_hanger_damping_ns_m,
            motor_axle_bearing_stiffness_n_m: self.motor_axle_bearing_stiffness_n_m,
            motor_axle_bearing_damping_ns_m: self.motor_axle_bearing_damping_ns_m,
            motor_bearing_model: self.motor_bearings.model,
            drive_end_bearing: self.motor_bearings.bearing(true)?,
            non_drive_end_bearing: self.motor_bearings.bearing(false)?,
            pinion_axial_position_m: self.motor_bearings.pinion_axial_position_m,
            rotor_tilt_inertia_kg_m2: self.motor_bearings.rotor_tilt_inertia_kg_m2,
            bearing_substeps: self.motor_bearings.substeps,
            bearing_life: BearingLifeSettings {
                viscosity_mm2_s: self.motor_bearings.viscosity_mm2_s,
                contamination_factor: self.motor_bearings.contamination_factor,
                reliability_percent: self.motor_bearings.reliability_percent,
                lp_lambda: self.motor_bearings.lundberg_palmgren_lambda,
            },
            gear: GearPairParams {
                module_m: g.module_mm * 1e-3,
                teeth_pinion: g.teeth_pinion,
                teeth_gear: g.teeth_gear,
                pressure_angle_rad: g.pressure_angle_deg.to_radians(),
                addendum_coeff: g.addendum_coefficient,
                clearance_coeff: g.clearance_coefficient,
                face_width_m: g.face_width_mm * 1e-3,
                bore_radius_pinion_m: g.pinion_bore_radius_mm * 1e-3,
                bore_radius_gear_m: g.gear_bore_radius_mm * 1e-3,
                youngs_modulus_pa: g.youngs_modulus_pa,
                poisson_ratio: g.poisson_ratio,
                profile_shift_pinion: 0.0,
                profile_shift_gear: 0.0,
                centre_distance_m: None,
            },
            gear_half_backlash_m: g.half_backlash_mm * 1e-3,
            gear_mesh_damping_ratio: g.mesh_damping_ratio,
            gear_profile_waviness_m: g.profile_waviness_um * 1e-6,
            gear_profile_waviness_wavelength_m: g.profile_waviness_wavelength_mm * 1e-3,
            gear_eccentricity_error_m: g.eccentricity_error_um * 1e-6,
            creep: CreepParams {
                law: t.creep_law,
                friction: t.friction_coefficient,
                wheel_radius_m: self.wheel_radius_m,
                rail_crown_radius_m: t.rail_crown_radius_m,
                ..CreepParams::default()
            },
            locomotive_resistance_n_kn: [
                t.locomotive_resistance_a_n_kn,
                t.locomotive_resistance_b_n_kn_per_kmh,
                t.locomotive_resistance_c_n_kn_per_kmh2,
            ],
            trailing_mass_kg: t.trailing_mass_t * 1e3,
            trailing_resistance_n_kn: [
                t.trailing_resistance_a_n_kn,
                t.trailing_resistance_b_n_kn_per_kmh,
                t.trailing_resistance_c_n_kn_per_kmh2,
            ],
            speed_m_s,
            speed_gain_nm_s_m: t.speed_gain_nm_s_m,
            speed_integral_gain_nm_m: t.speed_integral_gain_nm_m,
            torque_ramp_s: t.torque_ramp_s,
        })
    }
}

/// The two bearings of every traction motor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct MotorBearingsCase {
    pub model: MotorBearingModel,
    pub drive_end_preset: String,
    pub non_drive_end_preset: String,
    pub drive_end_axial_position_m: f64,
    pub non_drive_end_axial_position_m: f64,
    pub pinion_axial_position_m: f64,
    pub operating_clearance_um: f64,
    pub linear_stiffness_n_m: f64,
    pub damping_ns_m: f64,
    pub rotor_tilt_inertia_kg_m2: f64,
    pub substeps: usize,
    pub viscosity_mm2_s: f64,
    pub contamination_factor: f64,
    pub reliability_percent: f64,
    pub lundberg_palmgren_lambda: f64,
}

impl Default for MotorBearingsCase {
    fn default() -> Self {
        LocomotiveCase::default().motor_bearings
    }
}

impl MotorBearingsCase {
    fn bearing(&self, drive_end: bool) -> Result<MotorBearingParams> {
        let (key, name, pos) = if drive_end {
            (
                "drive_end_preset",
                &self.drive_end_preset,
                self.drive_end_axial_position_m,
            )
        } else {
            (
                "non_drive_end_preset",
                &self.non_drive_end_preset,
                self.non_drive_end_axial_position_m,
            )
        };
        let p = preset(name).ok_or_else(|| {
            Error::invalid(
                format!("vehicle.locomotive.motor_bearings.{key}"),
                name,
                format!("allowed: one of {}", preset_names().join(", ")),
            )
        })?;
        let mut b = default_bearing(p.name, pos);
        b.geometry = p.geometry_with_clearance_m(self.operating_clearance_um * 1e-6)?;
        b.linear_stiffness_n_m = self.linear_stiffness_n_m;
        b.damping_ns_m = self.damping_ns_m;
        Ok(b)
    }
}

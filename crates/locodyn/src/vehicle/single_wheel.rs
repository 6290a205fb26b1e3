//! Single-wheel vehicle: unsprung mass on the rail, primary spring–damper, sprung mass, gravity,
//! constant forward speed (the classic flat-impact model).
//!
//! DOFs: `[z_unsprung, z_sprung]`, m, positive downward. The wheel rolls without slip at the
//! prescribed speed, so its rotation angle is `x/R`.

use super::{Vehicle, WheelForce, WheelKinematics};
use crate::Result;
use crate::channels::{ChannelWriter, Entity, Quantity};
use crate::constants::GRAVITY_M_S2;

const SINGLE_WHEEL_CASE: &str =
    "single-wheel flat-impact case of the locodyn validation (25 t axle, 122.6 kN wheel load)";

crate::param_table! {
    /// Parameters of the single-wheel vehicle, SI (`[vehicle.single_wheel]`). Defaults: the
    /// issue-2 flat-impact case: 1200 kg unsprung, 11.3 t sprung on 1.0 MN/m and 10 kN·s/m,
    /// R = 0.625 m, 80 km/h; wheel load (m_u + m_s)·g = 122.6 kN (25 t axle).
    pub struct SingleWheelParams {
        /// Unsprung mass on the rail (half wheelset + axle box share)
        unsprung_mass_kg: f64 = 1200.0 => "unsprung_mass_kg" via "crate::params::units::si" ["kg"]
            (> 0.0, <= 1e5) SINGLE_WHEEL_CASE;
        /// Sprung mass on the primary suspension
        sprung_mass_kg: f64 = 11300.0 => "sprung_mass_kg" via "crate::params::units::si" ["kg"]
            (> 0.0, <= 1e6) SINGLE_WHEEL_CASE;
        /// Primary suspension stiffness
        primary_stiffness_n_m: f64 = 1.0e6 => "primary_stiffness_n_m"
            via "crate::params::units::si" ["N/m"] (> 0.0, <= 1e10) SINGLE_WHEEL_CASE;
        /// Primary suspension damping
        primary_damping_ns_m: f64 = 1.0e4 => "primary_damping_ns_m"
            via "crate::params::units::si" ["N*s/m"] (>= 0.0, <= 1e8) SINGLE_WHEEL_CASE;
        /// Wheel rolling radius
        wheel_radius_m: f64 = 0.625 => "wheel_radius_m" via "crate::params::units::si" ["m"]
            (> 0.1, <= 1.0) "HXD1C 1250 mm new wheel (docs/dynamics.md §3.1) [C]";
    }
    skip {
        /// Forward speed, m/s (from `run.speed_kmh`, set by the simulation builder).
        speed_m_s: f64 = 80.0 / 3.6;
        /// Position of the wheel on the track at t = 0, m (set by the simulation builder).
        start_position_m: f64 = 0.0;
    }
}

/// The single-wheel vehicle.
#[derive(Debug, Clone)]
pub struct SingleWheel {
    /// Its parameters.
    pub p: SingleWheelParams,
}

impl SingleWheel {
    /// A single-wheel vehicle.
    pub fn new(p: SingleWheelParams) -> Self {
        SingleWheel { p }
    }
}

impl Vehicle for SingleWheel {
    fn dof(&self) -> usize {
        2
    }

    fn wheel_count(&self) -> usize {
        1
    }

    fn wheel_radius_m(&self, _j: usize) -> f64 {
        self.p.wheel_radius_m
    }

    fn wheel_kinematics(&self, t_s: f64, x: &[f64], v: &[f64], _j: usize) -> WheelKinematics {
        let travelled = self.p.speed_m_s * t_s;
        WheelKinematics {
            position_m: self.p.start_position_m + travelled,
            z_m: x[0],
            vz_m_s: v[0],
            rotation_rad: travelled / self.p.wheel_radius_m,
        }
    }

    fn accelerations(
        &mut self,
        _t_s: f64,
        x: &[f64],
        v: &[f64],
        wheel_forces: &[WheelForce],
        a: &mut [f64],
    ) -> Result<()> {
        let p = &self.p;
        let spring =
            p.primary_stiffness_n_m * (x[1] - x[0]) + p.primary_damping_ns_m * (v[1] - v[0]);
        a[0] = GRAVITY_M_S2 + (spring - wheel_forces[0].normal_n) / p.unsprung_mass_kg;
        a[1] = GRAVITY_M_S2 - spring / p.sprung_mass_kg;
        Ok(())
    }

    fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        let p = &self.p;
        let static_spring = p.sprung_mass_kg * GRAVITY_M_S2 / p.primary_stiffness_n_m;
        (vec![0.0, static_spring], vec![0.0, 0.0])
    }

    fn static_dofs(&self) -> Vec<bool> {
        vec![true, true]
    }

    fn static_wheel_load_n(&self, _j: usize) -> f64 {
        self.weight_n()
    }

    fn weight_n(&self) -> f64 {
        (self.p.unsprung_mass_kg + self.p.sprung_mass_kg) * GRAVITY_M_S2
    }

    fn speed_m_s(&self) -> f64 {
        self.p.speed_m_s
    }

    fn write_channels(&self, x: &[f64], _v: &[f64], a: &[f64], w: &mut ChannelWriter) {
        use Quantity::{Acceleration, Displacement};
        let (wheel, body) = (Entity::Wheel(1), Entity::SprungMass);
        w.channel(
            wheel,
            Displacement,
            || "wheel_1_displacement_m".into(),
            x[0],
        );
        w.channel(
            wheel,
            Acceleration,
            || "wheel_1_acceleration_m_s2".into(),
            a[0],
        );
        w.channel(
            body,
            Displacement,
            || "sprung_mass_displacement_m".into(),
            x[1],
        );
        w.channel(
            body,
            Acceleration,
            || "sprung_mass_acceleration_m_s2".into(),
            a[1],
        );
    }
}

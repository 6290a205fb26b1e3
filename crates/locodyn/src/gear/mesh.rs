//! Mesh force element of a spur pair in the planar (x forward, z downward) model.
//!
//! # Sign conventions
//! - Coordinates: `x` forward (direction of travel), `z` **downward** (the library convention).
//!   Translations of the pinion and gear centres are `(x, z)` pairs in m from their nominal
//!   positions.
//! - Rotations: the gear angle θ_g (rad) is positive in the direction the gear turns when the
//!   locomotive runs forward: the wheelset's rolling sense, which turns +x towards +z (the front
//!   of the wheel goes down; "nose-down", the library's positive pitch). The pinion angle θ_p is
//!   positive in the direction *it* turns when the locomotive runs forward, which is the opposite
//!   sense (+z towards +x). So both angles grow when running forward, and pure rolling is
//!   r_b1 θ̇_p = r_b2 θ̇_g. To express a pinion quantity in the library's nose-down pitch sense,
//!   negate it.
//! - Centre line: the unit vector c from the gear centre to the pinion centre,
//!   c = (cos γ, sin γ) with γ the centre-line angle from +x towards +z (γ = 0: pinion level with
//!   and ahead of the axle; γ = −π/2: pinion straight above it).
//! - Lines of action: with t = (−c_z, c_x) (the gear's forward pitch-point velocity direction),
//!   the force of the pinion on the gear acts along n_f = t cos α_w − c sin α_w on the forward
//!   (traction) flanks and along n_b = −t cos α_w − c sin α_w on the back (braking) flanks; both
//!   push the gears apart.
//! - Transmission error (docs/dynamics.md §4.4): δ_r = r_b1 θ_p − r_b2 θ_g − e (e the error
//!   excitation, m), forward compression Δ_f = δ_r + (u_p − u_g)·n_f, back compression
//!   Δ_b = −δ_r + (u_p − u_g)·n_b. With b the half backlash, the forward flanks touch when
//!   Δ_f > b, the back flanks when Δ_b > b; inside the backlash there is no force. In pure
//!   rotation this is the classic f(Δ) = Δ − b, 0, Δ + b with Δ = δ_r; with translations it also
//!   closes the backlash on both sides when the centre distance shrinks.
//! - Traction: the motor drives, the pinion leads (δ_r > b): forward flanks, the gear torque
//!   +F r_b2 drives the wheelset forward and the pinion torque −F r_b1 resists the motor.
//!   Braking (electric brake): the wheelset drives the pinion (δ_r < −b): back flanks, gear torque
//!   −F r_b2, pinion torque +F r_b1.
//! - Force: F = k_m(t)·(Δ − b) + c_m·Δ̇ on the flank in contact, damping only while in contact,
//!   and never tensile (a contact cannot pull: F is clipped at 0).

use super::geometry::GearPair;
use crate::{Error, Result};

/// Which flanks are in contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// Inside the backlash: no contact, no force.
    None,
    /// Forward (traction) flanks.
    Forward,
    /// Back (braking) flanks.
    Backward,
    /// Both flank sets at once (the centre distance closed by more than the backlash).
    Both,
}

/// Positions and velocities of the pinion and gear seen by the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshState {
    /// Pinion rotation θ_p (positive in its forward-running sense), rad.
    pub pinion_angle_rad: f64,
    /// Gear rotation θ_g (positive in the wheelset's forward rolling sense), rad.
    pub gear_angle_rad: f64,
    /// Pinion angular velocity, rad/s.
    pub pinion_rate_rad_s: f64,
    /// Gear angular velocity, rad/s.
    pub gear_rate_rad_s: f64,
    /// Pinion centre displacement (x, z), m.
    pub pinion_displacement_m: [f64; 2],
    /// Gear centre displacement (x, z), m.
    pub gear_displacement_m: [f64; 2],
    /// Pinion centre velocity (x, z), m/s.
    pub pinion_velocity_m_s: [f64; 2],
    /// Gear centre velocity (x, z), m/s.
    pub gear_velocity_m_s: [f64; 2],
}

/// Mesh stiffness and error excitation at the current instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshExcitation {
    /// Forward-flank mesh stiffness k_m, N/m (e.g. `MeshStiffness::at_pinion_angle`).
    pub forward_stiffness_n_m: f64,
    /// Back-flank mesh stiffness, N/m (e.g. `MeshStiffness::back_flank_at_pinion_angle`).
    pub backward_stiffness_n_m: f64,
    /// Error excitation e along the line of action (manufacturing/assembly error or the
    /// load-sharing e_m), m.
    pub error_m: f64,
    /// Its rate ė, m/s.
    pub error_rate_m_s: f64,
}

/// Result of a mesh force evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshForce {
    /// Which flanks are in contact.
    pub contact: Contact,
    /// Rotational transmission error δ_r = r_b1 θ_p − r_b2 θ_g − e, m.
    pub transmission_error_m: f64,
    /// Forward-flank compression Δ_f (before subtracting the half backlash), m.
    pub forward_compression_m: f64,
    /// Back-flank compression Δ_b (before subtracting the half backlash), m.
    pub backward_compression_m: f64,
    /// Forward-flank force along n_f, N (≥ 0).
    pub forward_force_n: f64,
    /// Back-flank force along n_b, N (≥ 0).
    pub backward_force_n: f64,
    /// Signed line force: forward minus back, N (> 0 traction, < 0 braking).
    pub line_force_n: f64,
    /// Force on the pinion (x, z), N.
    pub pinion_force_n: [f64; 2],
    /// Force on the gear (x, z), N.
    pub gear_force_n: [f64; 2],
    /// Torque on the pinion about its centre, in θ_p's positive sense, N·m.
    pub pinion_torque_nm: f64,
    /// Torque on the gear about its centre, in θ_g's positive sense, N·m.
    pub gear_torque_nm: f64,
}

/// The mesh force element: geometry of the lines of action, backlash, damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearMesh {
    pinion_base_radius_m: f64,
    gear_base_radius_m: f64,
    centre_line: [f64; 2],
    forward_normal: [f64; 2],
    backward_normal: [f64; 2],
    half_backlash_m: f64,
    damping_n_s_m: f64,
}

impl GearMesh {
    /// Mesh of `pair` with the centre-line angle γ (`centre_line_angle_rad`, from +x towards +z,
    /// gear centre to pinion centre), half backlash b (`half_backlash_m`, m, ≥ 0; the total
    /// backlash along the line of action is 2b) and mesh damping c_m (`damping_n_s_m`, N·s/m, ≥ 0).
    pub fn new(
        pair: &GearPair,
        centre_line_angle_rad: f64,
        half_backlash_m: f64,
        damping_n_s_m: f64,
    ) -> Result<Self> {
        if !centre_line_angle_rad.is_finite() {
            return Err(Error::invalid(
                "centre_line_angle_rad",
                centre_line_angle_rad,
                "must be finite (rad, any angle)",
            ));
        }
        if !(half_backlash_m.is_finite() && (0.0..=0.01).contains(&half_backlash_m)) {
            return Err(Error::invalid(
                "half_backlash_m",
                half_backlash_m,
                "must be in [0, 0.01] m",
            ));
        }
        if !(damping_n_s_m.is_finite() && damping_n_s_m >= 0.0) {
            return Err(Error::invalid(
                "damping_n_s_m",
                damping_n_s_m,
                "must be finite and ≥ 0 N·s/m",
            ));
        }
        let (sg, cg) = centre_line_angle_rad.sin_cos();
        let c = [cg, sg];
        let t = [-c[1], c[0]];
        let (sa, ca) = pair.operating_pressure_angle_rad.sin_cos();
        Ok(Self {
            pinion_base_radius_m: pair.pinion.base_radius_m,
            gear_base_radius_m: pair.gear.base_radius_m,
            centre_line: c,
            forward_normal: [t[0] * ca - c[0] * sa, t[1] * ca - c[1] * sa],
            backward_normal: [-t[0] * ca - c[0] * sa, -t[1] * ca - c[1] * sa],
            half_backlash_m,
            damping_n_s_m,
        })
    }

    /// Unit vector of the forward line of action (direction of the force on the gear), (x, z).
    pub fn forward_normal(&self) -> [f64; 2] {
        self.forward_normal
    }

    /// Unit vector of the back line of action (direction of the force on the gear), (x, z).
    pub fn backward_normal(&self) -> [f64; 2] {
        self.backward_normal
    }

    /// Unit vector from the gear centre to the pinion centre, (x, z).
    pub fn centre_line(&self) -> [f64; 2] {
        self.centre_line
    }

    /// Half backlash b, m.
    pub fn half_backlash_m(&self) -> f64 {
        self.half_backlash_m
    }

    /// Mesh damping c_m, N·s/m.
    pub fn damping_n_s_m(&self) -> f64 {
        self.damping_n_s_m
    }

    /// Pinion base radius r_b1, m.
    pub fn pinion_base_radius_m(&self) -> f64 {
        self.pinion_base_radius_m
    }

    /// Gear base radius r_b2, m.
    pub fn gear_base_radius_m(&self) -> f64 {
        self.gear_base_radius_m
    }

    /// Mesh forces for `state` and the instantaneous `excitation`. Allocation-free.
    #[inline]
    pub fn evaluate(&self, state: &MeshState, excitation: &MeshExcitation) -> MeshForce {
        let (rp, rg) = (self.pinion_base_radius_m, self.gear_base_radius_m);
        let dr = rp * state.pinion_angle_rad - rg * state.gear_angle_rad - excitation.error_m;
        let dr_rate =
            rp * state.pinion_rate_rad_s - rg * state.gear_rate_rad_s - excitation.error_rate_m_s;
        let du = [
            state.pinion_displacement_m[0] - state.gear_displacement_m[0],
            state.pinion_displacement_m[1] - state.gear_displacement_m[1],
        ];
        let dv = [
            state.pinion_velocity_m_s[0] - state.gear_velocity_m_s[0],
            state.pinion_velocity_m_s[1] - state.gear_velocity_m_s[1],
        ];
        let (nf, nb) = (self.forward_normal, self.backward_normal);
        let comp_f = dr + du[0] * nf[0] + du[1] * nf[1];
        let rate_f = dr_rate + dv[0] * nf[0] + dv[1] * nf[1];
        let comp_b = -dr + du[0] * nb[0] + du[1] * nb[1];
        let rate_b = -dr_rate + dv[0] * nb[0] + dv[1] * nb[1];
        let b = self.half_backlash_m;
        let flank = |k: f64, comp: f64, rate: f64| {
            if comp > b {
                (k * (comp - b) + self.damping_n_s_m * rate).max(0.0)
            } else {
                0.0
            }
        };
        let ff = flank(excitation.forward_stiffness_n_m, comp_f, rate_f);
        let fb = flank(excitation.backward_stiffness_n_m, comp_b, rate_b);
        let contact = match (comp_f > b, comp_b > b) {
            (false, false) => Contact::None,
            (true, false) => Contact::Forward,
            (false, true) => Contact::Backward,
            (true, true) => Contact::Both,
        };
        let gear_force = [ff * nf[0] + fb * nb[0], ff * nf[1] + fb * nb[1]];
        MeshForce {
            contact,
            transmission_error_m: dr,
            forward_compression_m: comp_f,
            backward_compression_m: comp_b,
            forward_force_n: ff,
            backward_force_n: fb,
            line_force_n: ff - fb,
            pinion_force_n: [-gear_force[0], -gear_force[1]],
            gear_force_n: gear_force,
            pinion_torque_nm: -(ff - fb) * rp,
            gear_torque_nm: (ff - fb) * rg,
        }
    }
}

/// Backlash function f(Δ) = Δ − b for Δ > b, 0 for |Δ| ≤ b, Δ + b for Δ < −b (docs/dynamics.md §4.4);
/// `delta_m` and `half_backlash_m` in m.
#[inline]
pub fn backlash_function(delta_m: f64, half_backlash_m: f64) -> f64 {
    if delta_m > half_backlash_m {
        delta_m - half_backlash_m
    } else if delta_m < -half_backlash_m {
        delta_m + half_backlash_m
    } else {
        0.0
    }
}

/// Signed torsional mesh force along the line of action, N: k·f(Δ) + c·Δ̇ while a flank is in
/// contact (positive forward flank, negative back flank), 0 inside the backlash, never tensile.
/// `stiffness_n_m` N/m, `damping_n_s_m` N·s/m, `half_backlash_m` m, `delta_m` m (Δ = δ_r, the
/// rotational transmission error), `delta_rate_m_s` m/s.
#[inline]
pub fn line_force(
    stiffness_n_m: f64,
    damping_n_s_m: f64,
    half_backlash_m: f64,
    delta_m: f64,
    delta_rate_m_s: f64,
) -> f64 {
    let f = backlash_function(delta_m, half_backlash_m);
    if f > 0.0 {
        (stiffness_n_m * f + damping_n_s_m * delta_rate_m_s).max(0.0)
    } else if f < 0.0 {
        (stiffness_n_m * f + damping_n_s_m * delta_rate_m_s).min(0.0)
    } else {
        0.0
    }
}

/// Equivalent mass of the torsional mesh m_e = I_p I_g / (I_p r_b2² + I_g r_b1²), kg
/// (docs/dynamics.md §4.4); inertias in kg·m², base radii in m.
pub fn equivalent_mass(
    pinion_inertia_kg_m2: f64,
    gear_inertia_kg_m2: f64,
    pinion_base_radius_m: f64,
    gear_base_radius_m: f64,
) -> Result<f64> {
    for (key, v, unit) in [
        ("pinion_inertia_kg_m2", pinion_inertia_kg_m2, "kg·m²"),
        ("gear_inertia_kg_m2", gear_inertia_kg_m2, "kg·m²"),
        ("pinion_base_radius_m", pinion_base_radius_m, "m"),
        ("gear_base_radius_m", gear_base_radius_m, "m"),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(
                key,
                v,
                format!("must be finite and > 0 {unit}"),
            ));
        }
    }
    let (ip, ig) = (pinion_inertia_kg_m2, gear_inertia_kg_m2);
    Ok(ip * ig / (ip * gear_base_radius_m.powi(2) + ig * pinion_base_radius_m.powi(2)))
}

/// Mesh damping c_m = 2ζ √(k̄_m m_e), N·s/m (docs/dynamics.md §4.4; ζ ≈ 0.03–0.17, 0.07–0.1 typical
/// [M]). `damping_ratio` ζ in [0, 1], `mean_stiffness_n_m` k̄_m in N/m, `equivalent_mass_kg` m_e
/// in kg.
pub fn mesh_damping(
    damping_ratio: f64,
    mean_stiffness_n_m: f64,
    equivalent_mass_kg: f64,
) -> Result<f64> {
    if !(damping_ratio.is_finite() && (0.0..=1.0).contains(&damping_ratio)) {
        return Err(Error::invalid(
            "damping_ratio",
            damping_ratio,
            "must be in [0, 1] (dimensionless)",
        ));
    }
    if !(mean_stiffness_n_m.is_finite() && mean_stiffness_n_m > 0.0) {
        return Err(Error::invalid(
            "mean_stiffness_n_m",
            mean_stiffness_n_m,
            "must be finite and > 0 N/m",
        ));
    }
    if !(equivalent_mass_kg.is_finite() && equivalent_mass_kg > 0.0) {
        return Err(Error::invalid(
            "equivalent_mass_kg",
            equivalent_mass_kg,
            "must be finite and > 0 kg",
        ));
    }
    Ok(2.0 * damping_ratio * (mean_stiffness_n_m * equivalent_mass_kg).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::geometry::GearPairParams;
    use crate::gear::tvms::{MeshStiffness, TvmsOptions};

    fn pair() -> GearPair {
        GearPair::new(GearPairParams::hxd1c_estimate()).unwrap()
    }

    fn excitation(k: f64) -> MeshExcitation {
        MeshExcitation {
            forward_stiffness_n_m: k,
            backward_stiffness_n_m: k,
            error_m: 0.0,
            error_rate_m_s: 0.0,
        }
    }

    /// docs/dynamics.md §4.4 / docs/validation.md "Gear": zero inside the backlash, side change beyond it.
    #[test]
    fn backlash_dead_zone_and_side_change() {
        let b = 0.1e-3;
        let k = 3e9;
        for d in [-b, -0.5 * b, 0.0, 0.3 * b, b] {
            assert_eq!(backlash_function(d, b), 0.0);
            assert_eq!(
                line_force(k, 1e4, b, d, 0.05),
                0.0,
                "damping acts only in contact"
            );
        }
        assert!((backlash_function(b + 2e-6, b) - 2e-6).abs() < 1e-18);
        assert!((backlash_function(-b - 2e-6, b) + 2e-6).abs() < 1e-18);
        assert!((line_force(k, 0.0, b, b + 2e-6, 0.0) - k * 2e-6).abs() < 1e-6);
        assert!((line_force(k, 0.0, b, -b - 2e-6, 0.0) + k * 2e-6).abs() < 1e-6);

        // Planar element, pure rotation sweep through the backlash: None, then the back flank.
        let p = pair();
        let mesh = GearMesh::new(&p, -0.3, b, 0.0).unwrap();
        let rp = p.pinion.base_radius_m;
        let at = |delta: f64| {
            let s = MeshState {
                pinion_angle_rad: delta / rp,
                ..MeshState::default()
            };
            mesh.evaluate(&s, &excitation(k))
        };
        let f = at(b + 5e-6);
        assert_eq!(f.contact, Contact::Forward);
        assert!((f.line_force_n - k * 5e-6).abs() < 1e-3);
        assert!(f.gear_torque_nm > 0.0 && f.pinion_torque_nm < 0.0);
        let f = at(0.2 * b);
        assert_eq!(f.contact, Contact::None);
        assert_eq!(f.line_force_n, 0.0);
        assert_eq!(f.gear_force_n, [0.0, 0.0]);
        let f = at(-b - 5e-6);
        assert_eq!(f.contact, Contact::Backward);
        assert!((f.line_force_n + k * 5e-6).abs() < 1e-3);
        assert!(f.gear_torque_nm < 0.0 && f.pinion_torque_nm > 0.0);
    }

    /// Static equilibrium (docs/validation.md "Whole system"): a pinion torque T is balanced by the
    /// mesh when F·r_b1 = T, at the transmission error δ = b + F/k_m.
    #[test]
    fn static_torque_balance() {
        let p = pair();
        let tvms = MeshStiffness::new(&p, &TvmsOptions::default()).unwrap();
        let b = 0.05e-3;
        let mesh = GearMesh::new(&p, 0.1, b, 5e3).unwrap();
        let torque = 6.5e3; // docs/dynamics.md §3.3, 80 km/h at full power
        let theta_g = 3.7;
        let rp = p.pinion.base_radius_m;
        let rg = p.gear.base_radius_m;
        let mut theta_p = rg * theta_g / rp + b / rp;
        // Newton on the pinion equilibrium −T_mesh = T (stiffness at the current angle).
        for _ in 0..50 {
            let k = tvms.at_pinion_angle(theta_p);
            let s = MeshState {
                pinion_angle_rad: theta_p,
                gear_angle_rad: theta_g,
                ..MeshState::default()
            };
            let f = mesh.evaluate(&s, &excitation(k));
            let resid = torque + f.pinion_torque_nm;
            theta_p += resid / (k * rp * rp);
        }
        let k = tvms.at_pinion_angle(theta_p);
        let s = MeshState {
            pinion_angle_rad: theta_p,
            gear_angle_rad: theta_g,
            ..MeshState::default()
        };
        let f = mesh.evaluate(&s, &excitation(k));
        let force = torque / rp;
        assert!((f.line_force_n * rp / torque - 1.0).abs() < 1e-9);
        assert!((f.transmission_error_m - (b + force / k)).abs() < 1e-12);
        assert!((f.gear_torque_nm - force * rg).abs() < 1e-6 * force * rg);
        // Newton's third law.
        assert_eq!(f.pinion_force_n, [-f.gear_force_n[0], -f.gear_force_n[1]]);
    }

    /// Energy consistency: the element's generalised forces are −∂V/∂q of V = ½ k (Δ − b)² on
    /// the flank in contact (central differences in every coordinate), for both flanks and with
    /// translations; torques equal the moment of the line force about each centre.
    #[test]
    fn forces_derive_from_the_mesh_potential() {
        let p = pair();
        let k = 2.7e9;
        let b = 0.08e-3;
        let mesh = GearMesh::new(&p, 2.4, b, 0.0).unwrap();
        let rp = p.pinion.base_radius_m;
        let rg = p.gear.base_radius_m;
        let base = |sign: f64| MeshState {
            pinion_angle_rad: 1.0 + sign * (b + 12e-6) / rp,
            gear_angle_rad: rp / rg,
            pinion_displacement_m: [3e-6, -2e-6],
            gear_displacement_m: [-1e-6, 4e-6],
            ..MeshState::default()
        };
        let energy = |s: &MeshState| {
            let f = mesh.evaluate(s, &excitation(k));
            let pf = (f.forward_compression_m - b).max(0.0);
            let pb = (f.backward_compression_m - b).max(0.0);
            0.5 * k * (pf * pf + pb * pb)
        };
        for sign in [1.0, -1.0] {
            let s0 = base(sign);
            let f0 = mesh.evaluate(&s0, &excitation(k));
            assert_ne!(f0.contact, Contact::None);
            let h = 1e-9;
            let d =
                |mut plus: MeshState, mut minus: MeshState, set: &dyn Fn(&mut MeshState, f64)| {
                    set(&mut plus, h);
                    set(&mut minus, -h);
                    -(energy(&plus) - energy(&minus)) / (2.0 * h)
                };
            let q_tp = d(s0, s0, &|s, e| s.pinion_angle_rad += e);
            let q_tg = d(s0, s0, &|s, e| s.gear_angle_rad += e);
            let q_px = d(s0, s0, &|s, e| s.pinion_displacement_m[0] += e);
            let q_pz = d(s0, s0, &|s, e| s.pinion_displacement_m[1] += e);
            let q_gx = d(s0, s0, &|s, e| s.gear_displacement_m[0] += e);
            let q_gz = d(s0, s0, &|s, e| s.gear_displacement_m[1] += e);
            let tol = 1e-4 * f0.line_force_n.abs() * rg;
            assert!(
                (q_tp - f0.pinion_torque_nm).abs() < tol,
                "{q_tp} {}",
                f0.pinion_torque_nm
            );
            assert!(
                (q_tg - f0.gear_torque_nm).abs() < tol,
                "{q_tg} {}",
                f0.gear_torque_nm
            );
            let tol = 1e-4 * f0.line_force_n.abs();
            assert!((q_px - f0.pinion_force_n[0]).abs() < tol);
            assert!((q_pz - f0.pinion_force_n[1]).abs() < tol);
            assert!((q_gx - f0.gear_force_n[0]).abs() < tol);
            assert!((q_gz - f0.gear_force_n[1]).abs() < tol);

            // Moment of the gear force about the gear centre, taken at the operating pitch point
            // (on both lines of action): r × F with the x → z sense positive.
            let rw = p.centre_distance_m * rg / (rp + rg);
            let c = mesh.centre_line();
            let r = [rw * c[0], rw * c[1]];
            let m = r[0] * f0.gear_force_n[1] - r[1] * f0.gear_force_n[0];
            assert!((m - f0.gear_torque_nm).abs() < 1e-9 * m.abs());
        }
    }

    /// Moving the pinion towards the gear along the centre line by ε closes both flanks by
    /// ε sin α_w (the backlash shrinks from both sides).
    #[test]
    fn centre_distance_change_closes_both_flanks() {
        let p = pair();
        let mesh = GearMesh::new(&p, -0.7, 0.1e-3, 0.0).unwrap();
        let c = mesh.centre_line();
        let eps = 10e-6;
        let s = MeshState {
            pinion_displacement_m: [-eps * c[0], -eps * c[1]],
            ..MeshState::default()
        };
        let f = mesh.evaluate(&s, &excitation(1e9));
        let want = eps * p.operating_pressure_angle_rad.sin();
        assert!((f.forward_compression_m - want).abs() < 1e-15);
        assert!((f.backward_compression_m - want).abs() < 1e-15);
        // Level pinion ahead of the gear (γ = 0): n_f = (−sin α_w, cos α_w), the projection
        // (Z_p − Z_g) cos α − (X_p − X_g) sin α of the paper's transmission error (Guo 2021 eq. 15).
        let level = GearMesh::new(&p, 0.0, 0.0, 0.0).unwrap();
        let (sa, ca) = p.operating_pressure_angle_rad.sin_cos();
        let n = level.forward_normal();
        assert!((n[0] + sa).abs() < 1e-15 && (n[1] - ca).abs() < 1e-15);
        // Unit normals, symmetric about the centre line.
        for n in [mesh.forward_normal(), mesh.backward_normal()] {
            assert!((n[0].hypot(n[1]) - 1.0).abs() < 1e-15);
            let along = n[0] * c[0] + n[1] * c[1];
            assert!((along + p.operating_pressure_angle_rad.sin()).abs() < 1e-15);
        }
    }

    /// Damping acts only in contact and never makes the contact pull; power balance: the mesh
    /// power on both bodies equals −(k Δ + c Δ̇)·Δ̇.
    #[test]
    fn damping_in_contact_and_no_tension() {
        let p = pair();
        let b = 0.05e-3;
        let c_m = 4e4;
        let k = 2.5e9;
        let mesh = GearMesh::new(&p, 0.0, b, c_m).unwrap();
        let rp = p.pinion.base_radius_m;
        let s = MeshState {
            pinion_angle_rad: (b + 1e-6) / rp,
            pinion_rate_rad_s: 0.01 / rp,
            gear_velocity_m_s: [0.002, -0.001],
            ..MeshState::default()
        };
        let f = mesh.evaluate(&s, &excitation(k));
        let nf = mesh.forward_normal();
        let rate = 0.01 - (0.002 * nf[0] - 0.001 * nf[1]);
        assert!((f.forward_force_n - (k * 1e-6 + c_m * rate)).abs() < 1e-6);
        let power = f.pinion_torque_nm * s.pinion_rate_rad_s
            + f.gear_force_n[0] * s.gear_velocity_m_s[0]
            + f.gear_force_n[1] * s.gear_velocity_m_s[1];
        assert!((power + f.forward_force_n * rate).abs() < 1e-9);
        // Separating fast: the damper would pull; the force is clipped to 0.
        let s = MeshState {
            pinion_rate_rad_s: -1.0 / rp,
            ..s
        };
        let f = mesh.evaluate(&s, &excitation(k));
        assert_eq!(f.contact, Contact::Forward);
        assert_eq!(f.forward_force_n, 0.0);
        assert_eq!(line_force(k, c_m, b, b + 1e-6, -1.0), 0.0);
        assert_eq!(line_force(k, c_m, b, -b - 1e-6, 1.0), 0.0);
    }

    /// c_m = 2ζ√(k̄ m_e) with m_e = I_p I_g/(I_p r_bg² + I_g r_bp²): m_e reduces to I/r² for one
    /// body when the other is rigidly held (I → ∞).
    #[test]
    fn damping_helpers() {
        let me = equivalent_mass(20.0, 1e12, 0.0865, 0.451).unwrap();
        assert!((me - 20.0 / 0.0865f64.powi(2)).abs() < 1e-6 * me);
        let me = equivalent_mass(20.0, 220.0, 0.0865, 0.451).unwrap();
        let c = mesh_damping(0.07, 2.7e9, me).unwrap();
        assert!((c - 2.0 * 0.07 * (2.7e9 * me).sqrt()).abs() < 1e-9 * c);
        assert!(mesh_damping(1.5, 1e9, 1.0).is_err());
        assert!(equivalent_mass(0.0, 1.0, 1.0, 1.0).is_err());
        assert!(GearMesh::new(&pair(), 0.0, -1.0, 0.0).is_err());
        assert!(GearMesh::new(&pair(), f64::NAN, 0.0, 0.0).is_err());
    }
}

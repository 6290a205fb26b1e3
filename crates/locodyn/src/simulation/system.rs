//! The coupled system: a vehicle, the ballasted track, and the wheel–rail contacts between them.

use crate::channels::{ChannelDesc, ChannelWriter, Entity, Quantity};
use crate::contact::{HertzContact, WheelProfile};
use crate::lanes::{F, LANES, splat};
use crate::solver::SecondOrderModel;
use crate::track::BallastedTrack;
use crate::track::irregularity::IrregularityProfile;
use crate::vehicle::{Vehicle, WheelForce, WheelKinematics};
use crate::{Error, Result};

/// Ranges of the blocks in the global state vector.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SystemLayout {
    /// Vehicle DOFs.
    pub vehicle: std::ops::Range<usize>,
    /// Track DOFs (rail modes, sleepers, ballast).
    pub track: std::ops::Range<usize>,
}

/// Contact quantities of one wheel at the last evaluated step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactState {
    /// Wheel–rail normal force, N.
    pub force_n: f64,
    /// Contact compression δZ, m.
    pub compression_m: f64,
    /// Rail displacement under the wheel, m (down).
    pub rail_displacement_m: f64,
    /// Track irregularity at the contact, m (down).
    pub irregularity_m: f64,
    /// Radius reduction of the wheel defects at the contact, m.
    pub defect_m: f64,
}

/// The coupled vehicle–track system.
pub struct System<V: Vehicle> {
    /// The vehicle.
    pub vehicle: V,
    /// The track.
    pub track: BallastedTrack,
    /// Wheel profiles (radius and defects), one per wheel.
    pub wheels: Vec<WheelProfile>,
    /// Hertz contact of each wheel.
    pub hertz: Vec<HertzContact>,
    /// Track irregularity (the same rail under every wheel), if any.
    pub irregularity: Option<IrregularityProfile>,
    /// When false, defects and irregularity are switched off (static equilibrium).
    pub excitations: bool,
    /// Largest admissible contact compression before the run is stopped, m
    /// (`numerics.max_contact_compression_m`; far above any physical value, reaching it means
    /// the step is too large or the case unphysical).
    pub max_compression_m: f64,
    layout: SystemLayout,
    /// Mode shapes at the wheels, four wheels per group (lane l of group g is wheel 4g + l).
    shapes: Vec<Vec<F>>,
    kinematics: Vec<WheelKinematics>,
    rails: Vec<f64>,
    forces: Vec<WheelForce>,
    contacts: Vec<ContactState>,
}

impl<V: Vehicle> System<V> {
    /// What to change when wheel `j` passes the contact guard: its own defect, if it has one,
    /// else the irregularity or the defects of the other wheels that reach it through the
    /// vehicle (the static compression and the time step were checked before the run).
    fn contact_guard_advice(&self, j: usize) -> String {
        let defective: Vec<String> = (0..self.wheels.len())
            .filter(|&i| !self.wheels[i].is_round())
            .map(|i| (i + 1).to_string())
            .collect();
        let cause = if !self.wheels[j].is_round() {
            format!("the impact of wheel {}'s defect or the irregularity", j + 1)
        } else if defective.is_empty() {
            format!(
                "wheel {}'s response to the irregularity (no wheel has a defect)",
                j + 1
            )
        } else {
            format!(
                "wheel {}'s response (it has no defect) to the irregularity or to the defect of \
                 wheel {} through the vehicle",
                j + 1,
                defective.join(", ")
            )
        };
        let defect = if defective.is_empty() {
            ""
        } else {
            "a shorter or shallower defect (defects[].length_mm, depth_mm), "
        };
        format!(
            "The static compression and the time step were checked before the run, so {cause} \
             exceeds the contact guard: {defect}a milder irregularity (irregularity.spectrum, or \
             irregularity.kind = \"none\" to check), a lower run.speed_kmh, or a larger \
             numerics.max_contact_compression_m"
        )
    }

    /// Assembles the system.
    pub fn new(
        vehicle: V,
        track: BallastedTrack,
        wheels: Vec<WheelProfile>,
        hertz: Vec<HertzContact>,
        irregularity: Option<IrregularityProfile>,
    ) -> Self {
        let nw = vehicle.wheel_count();
        assert_eq!(wheels.len(), nw, "one wheel profile per wheel");
        assert_eq!(hertz.len(), nw, "one contact per wheel");
        let nv = vehicle.dof();
        let layout = SystemLayout {
            vehicle: 0..nv,
            track: nv..nv + track.dof(),
        };
        let modes = track.mode_count();
        System {
            vehicle,
            wheels,
            hertz,
            irregularity,
            excitations: true,
            max_compression_m: crate::solver::numerics::NumericsParams::default()
                .max_contact_compression_m,
            layout,
            shapes: vec![vec![splat(0.0); modes]; nw.div_ceil(LANES)],
            kinematics: vec![WheelKinematics::default(); nw],
            rails: vec![0.0; nw],
            forces: vec![WheelForce::default(); nw],
            contacts: vec![ContactState::default(); nw],
            track,
        }
    }

    /// Block layout of the state.
    pub fn layout(&self) -> &SystemLayout {
        &self.layout
    }

    /// Contact state of every wheel at the last evaluation.
    pub fn contacts(&self) -> &[ContactState] {
        &self.contacts
    }

    /// Initial state guess: vehicle initial state, wheels pressed in by their static Hertz
    /// compression, track at rest.
    pub fn initial_guess(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.dof();
        let (xv, vv) = self.vehicle.initial_state();
        let mut x = vec![0.0; n];
        let mut v = vec![0.0; n];
        x[self.layout.vehicle.clone()].copy_from_slice(&xv);
        v[self.layout.vehicle.clone()].copy_from_slice(&vv);
        (x, v)
    }

    /// Which DOFs the static solve determines.
    pub fn static_dofs(&self) -> Vec<bool> {
        let mut mask = self.vehicle.static_dofs();
        mask.resize(self.dof(), true);
        mask
    }

    /// Writes every output channel through `w`: three per wheel (rail force, rail displacement,
    /// excitation), then the vehicle's own.
    pub fn write_channels(&self, x: &[f64], v: &[f64], a: &[f64], w: &mut ChannelWriter) {
        for (j, c) in self.contacts.iter().enumerate() {
            let n = j + 1;
            let e = Entity::Wheel(n);
            let name = || format!("wheel_{n}_rail_force_n");
            w.channel(e, Quantity::RailForce, name, c.force_n);
            let name = || format!("wheel_{n}_rail_displacement_m");
            w.channel(e, Quantity::RailDisplacement, name, c.rail_displacement_m);
            let name = || format!("wheel_{n}_excitation_m");
            w.channel(e, Quantity::Excitation, name, c.irregularity_m + c.defect_m);
        }
        let r = self.layout.vehicle.clone();
        self.vehicle
            .write_channels(&x[r.clone()], &v[r.clone()], &a[r], w);
    }

    /// Descriptions of all output channels, in the order of [`System::channels`].
    pub fn channel_descs(&self) -> Vec<ChannelDesc> {
        let zero = vec![0.0; self.dof()];
        let mut descs = Vec::new();
        self.write_channels(
            &zero,
            &zero,
            &zero,
            &mut ChannelWriter::describe(&mut descs),
        );
        descs
    }

    /// Number of output channels.
    pub fn channel_count(&self) -> usize {
        self.channel_descs().len()
    }

    /// Writes all output channels for the current state (after an acceleration evaluation).
    pub fn channels(&self, x: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        self.write_channels(x, v, a, &mut ChannelWriter::record(out));
    }
}

impl<V: Vehicle> SecondOrderModel for System<V> {
    fn dof(&self) -> usize {
        self.layout.track.end
    }

    fn dof_label(&self, i: usize) -> String {
        System::dof_label(self, i)
    }

    fn accelerations(&mut self, t_s: f64, x: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
        let (rv, rt) = (self.layout.vehicle.clone(), self.layout.track.clone());
        let modes = self.track.mode_count();
        let (xv, xt) = (&x[rv.clone()], &x[rt.clone()]);
        let (vv, vt) = (&v[rv.clone()], &v[rt.clone()]);
        // Contact forces from the current state; the mode shapes and rail displacements of
        // four wheels at a time.
        let nw = self.vehicle.wheel_count();
        for j in 0..nw {
            self.kinematics[j] = self.vehicle.wheel_kinematics(t_s, xv, vv, j);
        }
        for (g, shapes) in self.shapes.iter_mut().enumerate() {
            let first = g * LANES;
            let positions =
                std::array::from_fn(|l| self.kinematics[(first + l).min(nw - 1)].position_m);
            let wheels = LANES.min(nw - first);
            let rails = self
                .track
                .shapes_and_rail_at(positions, wheels, &xt[..modes], shapes);
            self.rails[first..first + wheels].copy_from_slice(&rails[..wheels]);
        }
        for j in 0..nw {
            let (k, rail) = (self.kinematics[j], self.rails[j]);
            let (irr, defect) = if self.excitations {
                let irr = self
                    .irregularity
                    .as_ref()
                    .map_or(0.0, |p| p.elevation_at(k.position_m));
                (irr, self.wheels[j].radius_reduction_m(k.rotation_rad))
            } else {
                (0.0, 0.0)
            };
            let compression = k.z_m - rail - irr - defect;
            if compression > self.max_compression_m || !compression.is_finite() {
                return Err(Error::Numerical {
                    time_s: t_s,
                    what: format!(
                        "wheel {} compresses the rail by {:.3} mm (limit {:.3} mm)",
                        j + 1,
                        compression * 1e3,
                        self.max_compression_m * 1e3
                    ),
                    advice: self.contact_guard_advice(j),
                });
            }
            let force = self.hertz[j].force(compression);
            self.forces[j] = WheelForce { normal_n: force };
            self.contacts[j] = ContactState {
                force_n: force,
                compression_m: compression,
                rail_displacement_m: rail,
                irregularity_m: irr,
                defect_m: defect,
            };
        }
        let (av, at) = a.split_at_mut(rt.start);
        self.vehicle
            .accelerations(t_s, xv, vv, &self.forces, &mut av[rv])?;
        self.track.accelerations(xt, vt, at);
        for (g, shapes) in self.shapes.iter().enumerate() {
            let first = g * LANES;
            let forces = std::array::from_fn(|l| self.forces[(first + l).min(nw - 1)].normal_n);
            BallastedTrack::add_point_forces(
                shapes,
                forces,
                LANES.min(nw - first),
                &mut at[..modes],
            );
        }
        Ok(())
    }

    fn start_substates(&mut self, t_s: f64, x: &[f64], v: &[f64]) {
        let r = self.layout.vehicle.clone();
        self.vehicle.start_substates(t_s, &x[r.clone()], &v[r]);
    }

    fn advance_substates(&mut self, t_s: f64, dt_s: f64, x: &[f64], v: &[f64]) -> Result<()> {
        let r = self.layout.vehicle.clone();
        self.vehicle
            .advance_substates(t_s, dt_s, &x[r.clone()], &v[r])
    }
}

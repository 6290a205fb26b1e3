//! From a case to a running simulation and its results.

use super::damage::MinerObserver;
use super::observer::{
    ChannelStats, MemorySink, Observer, PlotObserver, Recorder, SampleSink, SpectrumObserver,
    StatsObserver,
};
use super::static_solve::static_equilibrium;
use super::system::System;
use super::time_loop::{RunSettings, RunStats, run};
use crate::case::{Case, DefectKind, IrregularityKind, VehicleModel};
use crate::channels::{ChannelDesc, ChannelWriter, Entity, Quantity};
use crate::contact::defect::{chord_flat_depth_m, rounded_flat_depth_m};
use crate::contact::{HertzContact, WheelDefect, WheelProfile};
use crate::solver::SecondOrderModel;
use crate::solver::zhai::State;
use crate::track::BallastedTrack;
use crate::track::irregularity::{
    FadeIn, FadeShape, IrregularityProfile, IrregularitySpectrum, SampleSettings,
};
use crate::vehicle::motor_bearings::BearingLifeSettings;
use crate::vehicle::{
    Locomotive, LocomotiveParams, SingleWheel, SingleWheelParams, Vehicle, WheelForce,
    WheelKinematics,
};
use crate::{Error, Result};

/// Inputs that come from outside the case text (read by the caller, e.g. from files).
#[derive(Debug, Clone, Default)]
pub struct ExternalInputs {
    /// Measured irregularity points (position m, elevation m positive downward), for
    /// `irregularity.kind = "measured"`.
    pub measured_profile: Option<Vec<(f64, f64)>>,
}

/// A simulation built from a case, at static equilibrium, ready to run.
pub struct Simulation {
    /// The resolved case.
    pub case: Case,
    /// The coupled system.
    pub system: System<Box<dyn Vehicle>>,
    /// The state (at static equilibrium before the run).
    pub state: State,
    /// Run settings in SI.
    pub settings: RunSettings,
    /// Static wheel–rail force of every wheel, N.
    pub static_wheel_forces_n: Vec<f64>,
    /// Newton iterations of the static equilibrium.
    pub static_iterations: usize,
    /// Lubrication and life settings of the motor bearings (for the Miner observer).
    pub bearing_life: BearingLifeSettings,
}

/// Results of a run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Description of every channel (name, unit, quantity, entity), in the order of `data`
    /// and `stats`.
    pub channels: Vec<ChannelDesc>,
    /// Recorded sample times, s, from t = 0 (empty when the samples went to another
    /// [`SampleSink`] than memory).
    pub time_s: Vec<f64>,
    /// Recorded channels, one vector each, in the order of `recorded` (with
    /// [`Simulation::run`]: every channel, so `data[i]` is `channels[i]`).
    pub data: Vec<Vec<f64>>,
    /// Positions in `channels` of the recorded channels (the columns given to the sink).
    pub recorded: Vec<usize>,
    /// Welch-averaged spectra of the channels selected by `[output]` (from the settle time on).
    pub spectra: Option<Spectra>,
    /// Data of the figures of the channels selected by `[output]`.
    pub plots: Option<PlotData>,
    /// Statistics of every channel over every step after the settle time.
    pub stats: Vec<ChannelStats>,
    /// Static wheel–rail forces, N.
    pub static_wheel_forces_n: Vec<f64>,
    /// Speed, m/s.
    pub speed_m_s: f64,
    /// Distance run over the whole duration, m.
    pub distance_m: f64,
    /// Wheel rotation frequency f_w = v/(2πR) of wheel 1, Hz.
    pub wheel_rotation_hz: f64,
    /// Gear mesh frequency f_m = z_gear·f_w, Hz, for vehicles with gears.
    pub mesh_frequency_hz: Option<f64>,
    /// Work and speed of the run.
    pub performance: RunStats,
    /// Fatigue results of every motor bearing (from the settle time on).
    pub bearings: Vec<crate::vehicle::BearingReport>,
}

/// Welch-averaged spectra of a run (Hann window, 50 % overlap, mean removed per segment), from
/// the settle time on.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectra {
    /// Bin frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Samples per segment.
    pub segment_samples: usize,
    /// Segment length, s.
    pub segment_s: f64,
    /// Segments averaged.
    pub segments: usize,
    /// Positions in `RunOutput::channels` of the analysed channels.
    pub channels: Vec<usize>,
    /// Amplitude spectrum of each analysed channel (its unit).
    pub amplitude: Vec<Vec<f64>>,
    /// One-sided power spectral density of each analysed channel (its unit² per Hz).
    pub density: Vec<Vec<f64>>,
}

/// What the figures of a run need, bounded whatever the duration.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotData {
    /// Positions in `RunOutput::channels` of the plotted channels.
    pub channels: Vec<usize>,
    /// Min/max envelope `(time s, value)` of the whole history (from t = 0) of each.
    pub envelope: Vec<(Vec<f64>, Vec<f64>)>,
    /// Times of one wheel revolution centred on the largest wheel-1 rail force after the
    /// settle time, s.
    pub zoom_time_s: Vec<f64>,
    /// The plotted channels over that revolution, at the recording interval.
    pub zoom: Vec<Vec<f64>>,
}

/// Points of the envelope of a whole history (twice this many at most).
pub const ENVELOPE_BUCKETS: usize = 2000;

impl RunOutput {
    /// Position of the channel that is `quantity` of `entity`, if the model has it.
    pub fn find(&self, entity: Entity, quantity: Quantity) -> Option<usize> {
        crate::channels::find(&self.channels, entity, quantity)
    }

    /// Position of the channel named `name` (for tools that select by name; the library's own
    /// outputs select by [`RunOutput::find`]).
    pub fn position(&self, name: &str) -> Option<usize> {
        self.channels.iter().position(|c| c.name == name)
    }

    /// Names of every channel, in order.
    pub fn channel_names(&self) -> Vec<&str> {
        self.channels.iter().map(|c| c.name.as_str()).collect()
    }
}

impl Vehicle for Box<dyn Vehicle> {
    fn dof(&self) -> usize {
        (**self).dof()
    }
    fn wheel_count(&self) -> usize {
        (**self).wheel_count()
    }
    fn wheel_radius_m(&self, j: usize) -> f64 {
        (**self).wheel_radius_m(j)
    }
    fn wheel_kinematics(&self, t_s: f64, x: &[f64], v: &[f64], j: usize) -> WheelKinematics {
        (**self).wheel_kinematics(t_s, x, v, j)
    }
    fn accelerations(
        &mut self,
        t_s: f64,
        x: &[f64],
        v: &[f64],
        f: &[WheelForce],
        a: &mut [f64],
    ) -> Result<()> {
        (**self).accelerations(t_s, x, v, f, a)
    }
    fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        (**self).initial_state()
    }
    fn static_dofs(&self) -> Vec<bool> {
        (**self).static_dofs()
    }
    fn static_wheel_load_n(&self, j: usize) -> f64 {
        (**self).static_wheel_load_n(j)
    }
    fn weight_n(&self) -> f64 {
        (**self).weight_n()
    }
    fn speed_m_s(&self) -> f64 {
        (**self).speed_m_s()
    }
    fn mesh_frequency_hz(&self) -> Option<f64> {
        (**self).mesh_frequency_hz()
    }
    fn start_substates(&mut self, t_s: f64, x: &[f64], v: &[f64]) {
        (**self).start_substates(t_s, x, v)
    }
    fn advance_substates(&mut self, t_s: f64, dt_s: f64, x: &[f64], v: &[f64]) -> Result<()> {
        (**self).advance_substates(t_s, dt_s, x, v)
    }
    fn bearing_sites(&self) -> Vec<crate::vehicle::BearingSite> {
        (**self).bearing_sites()
    }
    fn bearing_load(&self, i: usize) -> crate::vehicle::BearingLoad<'_> {
        (**self).bearing_load(i)
    }
    fn static_stages(&self) -> usize {
        (**self).static_stages()
    }
    fn set_static_stage(&mut self, stage: usize, x: &mut [f64]) {
        (**self).set_static_stage(stage, x)
    }
    fn write_channels(&self, x: &[f64], v: &[f64], a: &[f64], w: &mut ChannelWriter) {
        (**self).write_channels(x, v, a, w)
    }
}

/// Distance before the first wheel at t = 0 where the vehicle starts on the track, m: the
/// irregularity fade-in lies ahead of it.
const START_POSITION_M: f64 = 0.0;

/// The locomotive's parameters as the simulation builds it from `case`: the case table with
/// the speed (`run.speed_kmh`) and the bearing substeps (`numerics.bearing_substeps`) filled in.
pub fn locomotive_params(case: &Case) -> LocomotiveParams {
    LocomotiveParams {
        speed_m_s: case.run.speed_kmh / 3.6,
        bearing_substeps: case.numerics.bearing_substeps,
        tvms_options: case.numerics.tvms_options(),
        ..case.vehicle.locomotive.clone()
    }
}

fn wheel_defects(case: &Case, wheel: usize, radius_m: f64) -> Vec<WheelDefect> {
    case.defects
        .iter()
        .filter(|d| d.wheel == wheel && !d.is_no_flat())
        .map(|d| {
            let length_m = d.length_mm * 1e-3;
            let start_angle_rad = d.start_angle_deg.to_radians();
            match d.kind {
                DefectKind::RoundedFlat => WheelDefect::RoundedFlat {
                    length_m,
                    depth_m: if d.depth_mm > 0.0 {
                        d.depth_mm * 1e-3
                    } else {
                        rounded_flat_depth_m(length_m, radius_m)
                    },
                    start_angle_rad,
                },
                DefectKind::ChordFlat => WheelDefect::ChordFlat {
                    length_m,
                    depth_m: if d.depth_mm > 0.0 {
                        d.depth_mm * 1e-3
                    } else {
                        chord_flat_depth_m(length_m.min(2.0 * radius_m), radius_m)
                    },
                    start_angle_rad,
                },
                DefectKind::Polygon => WheelDefect::Polygon {
                    order: d.order,
                    amplitude_m: d.amplitude_mm * 1e-3,
                    phase_rad: d.phase_deg.to_radians(),
                },
            }
        })
        .collect()
}

impl Simulation {
    fn build_parts(case: &Case, inputs: &ExternalInputs) -> Result<Parts> {
        case.validate()?;
        let speed_m_s = case.run.speed_kmh / 3.6;
        let vehicle: Box<dyn Vehicle> = match case.vehicle.model {
            VehicleModel::SingleWheel => Box::new(SingleWheel::new(SingleWheelParams {
                speed_m_s,
                start_position_m: START_POSITION_M,
                ..case.vehicle.single_wheel.clone()
            })),
            VehicleModel::Locomotive => Box::new(Locomotive::new(
                locomotive_params(case),
                "vehicle.locomotive",
            )?),
        };
        let track = BallastedTrack::new(case.track.to_params())?;
        // Zhai's method is stable for ω·Δt < 2 (docs/dynamics.md §1.2); keep a margin for damping.
        let omega_dt =
            2.0 * std::f64::consts::PI * track.max_rail_frequency_hz() * case.numerics.time_step_s;
        let margin = case.numerics.stability_margin;
        if omega_dt > margin {
            let limit = margin / (2.0 * std::f64::consts::PI * track.max_rail_frequency_hz());
            return Err(Error::invalid(
                "numerics.time_step_s",
                case.numerics.time_step_s,
                format!(
                    "the rail modes reach {:.0} Hz (track.rail_min_wavelength_m = {} m) and Zhai's \
                     method needs ω·Δt < 2: allowed ≤ {limit:.2e} s, or a longer shortest wavelength",
                    track.max_rail_frequency_hz(),
                    case.track.rail_min_wavelength_m
                ),
            ));
        }
        let nw = vehicle.wheel_count();
        let mut wheels = Vec::with_capacity(nw);
        let mut hertz = Vec::with_capacity(nw);
        for j in 0..nw {
            let radius = vehicle.wheel_radius_m(j);
            wheels.push(WheelProfile::new(
                radius,
                wheel_defects(case, j + 1, radius),
                "defects",
            )?);
            let g = if case.contact.hertz_constant_m_n23 > 0.0 {
                case.contact.hertz_constant_m_n23
            } else {
                case.contact.tread.contact_constant(radius)
            };
            hertz.push(HertzContact { g_m_n23: g });
        }
        let span_m = (0..nw)
            .map(|j| {
                vehicle
                    .wheel_kinematics(0.0, &vec![0.0; vehicle.dof()], &vec![0.0; vehicle.dof()], j)
                    .position_m
            })
            .fold(0.0_f64, f64::max);
        if span_m + 20.0 > track.length_m() {
            return Err(Error::invalid(
                "track.sleeper_count",
                case.track.sleeper_count,
                format!(
                    "the periodic track ({:.1} m) must exceed the wheel span ({span_m:.1} m) by 20 m: allowed ≥ {}",
                    track.length_m(),
                    (((span_m + 20.0) / case.track.sleeper_spacing_m) / 2.0).ceil() as usize * 2
                ),
            ));
        }
        let irregularity = build_irregularity(case, inputs, speed_m_s, span_m)?;
        // The static Hertz compression must lie inside the contact guard, or the run fails at
        // t = 0 whatever the time step.
        for (j, h) in hertz.iter().enumerate() {
            let load = vehicle.static_wheel_load_n(j);
            let delta = h.compression(load);
            if delta > case.numerics.max_contact_compression_m {
                return Err(Error::invalid(
                    "contact.hertz_constant_m_n23",
                    h.g_m_n23,
                    format!(
                        "wheel {}: the static load {:.1} kN compresses the contact by {:.3} mm \
                         (δ = G·P^(2/3)), beyond numerics.max_contact_compression_m = {:.1} mm; \
                         allowed: G < {:.3e} m/N^(2/3) at this load (0 takes the tread's own \
                         constant), or a larger numerics.max_contact_compression_m",
                        j + 1,
                        load / 1e3,
                        delta * 1e3,
                        case.numerics.max_contact_compression_m * 1e3,
                        case.numerics.max_contact_compression_m / load.max(1.0).powf(2.0 / 3.0)
                    ),
                ));
            }
        }
        Ok(Parts {
            vehicle,
            track,
            wheels,
            hertz,
            irregularity,
        })
    }

    /// Every check of `case` that needs no static solve: the case's own ranges, the vehicle
    /// layout, the track, the time step against the rail modes, the wheel span, the
    /// irregularity (spectrum name, measured profile) and the static contact compression. A
    /// study calls it on every case before it writes anything.
    pub fn check(case: &Case, inputs: &ExternalInputs) -> Result<()> {
        Self::build_parts(case, inputs).map(|_| ())
    }

    /// Builds the model of `case`, solves its static equilibrium and sets up the run.
    pub fn from_case(case: &Case, inputs: &ExternalInputs) -> Result<Self> {
        let Parts {
            vehicle,
            track,
            wheels,
            hertz,
            irregularity,
        } = Self::build_parts(case, inputs)?;
        let bearing_life = case.vehicle.locomotive.motor_bearings.life();
        let mut system = System::new(vehicle, track, wheels, hertz, irregularity);
        system.max_compression_m = case.numerics.max_contact_compression_m;

        // Static equilibrium without excitations, starting with the wheels pressed into a rail
        // lifted by the static Hertz compression (so every contact starts closed).
        let (mut x, v) = system.initial_guess();
        let lift = system.hertz[0].compression(system.vehicle.static_wheel_load_n(0));
        let q0 = system.layout().track.start;
        x[q0] = -system.track.uniform_mode_coordinate(lift);
        system.excitations = false;
        let free = system.static_dofs();
        let mut static_iterations = 0;
        let vr = system.layout().vehicle.clone();
        for stage in 0..system.vehicle.static_stages() {
            system.vehicle.set_static_stage(stage, &mut x[vr.clone()]);
            static_iterations +=
                static_equilibrium(&mut system, &mut x, &v, &free, &case.numerics)?;
        }
        let running = system.vehicle.static_stages();
        system.vehicle.set_static_stage(running, &mut x[vr.clone()]);
        let mut a = vec![0.0; x.len()];
        system.accelerations(0.0, &x, &v, &mut a)?;
        check_time_step(&mut system, &x, &v, case)?;
        let static_wheel_forces_n: Vec<f64> = system.contacts().iter().map(|c| c.force_n).collect();
        system.excitations = true;
        let state = State::new(&mut system, 0.0, x, v)?;
        Ok(Simulation {
            case: case.clone(),
            system,
            state,
            settings: RunSettings {
                duration_s: case.run.duration_s,
                numerics: case.numerics.clone(),
            },
            static_wheel_forces_n,
            static_iterations,
            bearing_life,
        })
    }

    /// Runs the simulation keeping every channel in memory ([`MemorySink`]; `data[i]` is
    /// `channels[i]`): for short runs, tests and examples. `progress(fraction)` is called about
    /// a hundred times.
    pub fn run(&mut self, progress: &mut dyn FnMut(f64)) -> Result<RunOutput> {
        let mut sink = MemorySink::default();
        let all: Vec<usize> = (0..self.system.channel_count()).collect();
        let mut out = self.run_with(&mut sink, all, progress)?;
        out.time_s = sink.time_s;
        out.data = sink.data;
        Ok(out)
    }

    /// Positions of the channels `[output]` selects (`output.channels`).
    pub fn selected_channels(&self) -> Vec<usize> {
        self.case.output.select(&self.system.channel_descs())
    }

    /// Positions of the channels that get figures by `output.plots`, among `recorded`.
    pub fn plotted_channels(&self, recorded: &[usize]) -> Vec<usize> {
        let descs = self.system.channel_descs();
        match self.case.output.plots {
            crate::case::PlotSelection::None => Vec::new(),
            crate::case::PlotSelection::All => recorded.to_vec(),
            crate::case::PlotSelection::Key => recorded
                .iter()
                .copied()
                .filter(|&i| crate::channels::is_key(&descs[i]))
                .collect(),
        }
    }

    /// Runs the simulation, handing the channels at `recorded` (every
    /// `output.interval_s`, from t = 0) to `sink` in chunks; statistics, lives, spectra
    /// (`output.spectra`, of the channels `[output]` selects) and figure data (`output.plots`)
    /// are computed in bounded buffers, so memory does not grow with the duration unless the
    /// sink keeps the samples. `RunOutput::time_s` and `data` are left empty.
    pub fn run_with(
        &mut self,
        sink: &mut dyn SampleSink,
        recorded: Vec<usize>,
        progress: &mut dyn FnMut(f64),
    ) -> Result<RunOutput> {
        let descs = self.system.channel_descs();
        let channels = descs.len();
        let output = &self.case.output;
        let interval_s = output.interval_s;
        let every = (interval_s / self.case.numerics.time_step_s).round() as u64;
        let settle = self.case.run.settle_time_s;
        let duration = self.case.run.duration_s;
        let selected = self.selected_channels();
        let plotted = self.plotted_channels(&selected);
        let speed_m_s = self.system.vehicle.speed_m_s();
        let wheel_rotation_hz =
            speed_m_s / (2.0 * std::f64::consts::PI * self.system.vehicle.wheel_radius_m(0));
        let fs = 1.0 / interval_s;
        // Samples in the statistics window: the segment is shortened to it when longer.
        let window_samples = ((duration - settle) / interval_s).floor() as usize;
        let nperseg = ((output.spectrum_segment_s / interval_s).round() as usize)
            .min(window_samples)
            .max(2);
        let spectra_on = output.spectra && window_samples >= 2 && !selected.is_empty();
        let mut spectrum = if spectra_on {
            Some(SpectrumObserver::new(
                selected.clone(),
                every,
                fs,
                crate::signal::WelchOptions::new(nperseg),
                settle,
            )?)
        } else {
            None
        };
        let total_samples = (duration / interval_s).round() as usize + 1;
        let revolution = if wheel_rotation_hz > 0.0 {
            ((1.0 / wheel_rotation_hz) / interval_s).round() as usize
        } else {
            0
        };
        let trigger = crate::channels::find(
            &descs,
            crate::channels::Entity::Wheel(1),
            Quantity::RailForce,
        );
        let mut plots = if plotted.is_empty() {
            None
        } else {
            Some(PlotObserver::new(
                plotted,
                every,
                total_samples,
                ENVELOPE_BUCKETS,
                trigger,
                revolution.clamp(2, total_samples.max(2)),
                settle,
            )?)
        };
        let mut recorder = Recorder::new(&descs, recorded.clone(), every, sink)?;
        let mut stats = StatsObserver::new(channels, settle);
        let mut damage = MinerObserver::new(&self.system.vehicle, &self.bearing_life, settle)?;
        let performance = {
            let mut observers: Vec<&mut dyn Observer> = vec![&mut recorder, &mut stats];
            if let Some(s) = spectrum.as_mut() {
                observers.push(s);
            }
            if let Some(p) = plots.as_mut() {
                observers.push(p);
            }
            run(
                &mut self.system,
                &mut self.state,
                &self.settings,
                &mut damage,
                &mut observers,
                progress,
            )?
        };
        recorder.finish()?;
        let spectra = spectrum.map(|s| {
            let first = &s.estimators[0];
            Spectra {
                frequency_hz: first.frequencies(),
                segment_samples: nperseg,
                segment_s: nperseg as f64 * interval_s,
                segments: first.segments(),
                amplitude: s.estimators.iter().map(|e| e.amplitude()).collect(),
                density: s.estimators.iter().map(|e| e.density()).collect(),
                channels: s.selection,
            }
        });
        let plots = plots.map(|p| {
            let (envelope, p) = p.finish();
            PlotData {
                channels: p.selection,
                envelope,
                zoom_time_s: p.zoom_time_s,
                zoom: p.zoom,
            }
        });
        Ok(RunOutput {
            channels: descs,
            time_s: Vec::new(),
            data: Vec::new(),
            recorded,
            spectra,
            plots,
            stats: stats.stats,
            static_wheel_forces_n: self.static_wheel_forces_n.clone(),
            speed_m_s,
            distance_m: speed_m_s * duration,
            wheel_rotation_hz,
            mesh_frequency_hz: self.system.vehicle.mesh_frequency_hz(),
            bearings: damage.reports(),
            performance,
        })
    }
}

/// What `Simulation::build_parts` assembles before the static solve.
struct Parts {
    vehicle: Box<dyn Vehicle>,
    track: BallastedTrack,
    wheels: Vec<WheelProfile>,
    hertz: Vec<HertzContact>,
    irregularity: Option<IrregularityProfile>,
}

/// Power iterations of the highest-frequency estimate.
const OMEGA_ITERATIONS: usize = 60;

/// Highest natural angular frequency ω_max (rad/s) of the model linearised at the state
/// `(x, v)`, and the position of the largest component of its mode: the spectral radius of
/// the stiffness part J = −∂a/∂x (central differences of the pure derivative) by power
/// iteration (Golub & Van Loan's power method; every stiffness of the model is in J: Hertz
/// contacts, rail pads and modes, the mesh, the bearing contacts, the suspensions).
pub fn highest_frequency_rad_s<V: Vehicle>(
    system: &mut System<V>,
    x: &[f64],
    v: &[f64],
) -> Result<(f64, usize)> {
    let n = x.len();
    let mut u: Vec<f64> = (0..n).map(|i| 1.0 + 0.5 * (1.3 * i as f64).sin()).collect();
    let norm = |u: &[f64]| u.iter().map(|c| c * c).sum::<f64>().sqrt();
    let scale = norm(&u);
    u.iter_mut().for_each(|c| *c /= scale);
    let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
    let (mut ap, mut am) = (vec![0.0; n], vec![0.0; n]);
    let h = 1e-9;
    let mut lambda = 0.0;
    for _ in 0..OMEGA_ITERATIONS {
        for i in 0..n {
            xp[i] = x[i] + h * u[i];
            xm[i] = x[i] - h * u[i];
        }
        system.accelerations(0.0, &xp, v, &mut ap)?;
        system.accelerations(0.0, &xm, v, &mut am)?;
        for i in 0..n {
            u[i] = -(ap[i] - am[i]) / (2.0 * h);
        }
        lambda = norm(&u);
        if !(lambda.is_finite() && lambda > 0.0) {
            return Ok((0.0, 0));
        }
        u.iter_mut().for_each(|c| *c /= lambda);
    }
    // Leave the contacts and sub-models as at the state itself.
    system.accelerations(0.0, x, v, &mut ap)?;
    let top = (0..n)
        .max_by(|&i, &j| u[i].abs().total_cmp(&u[j].abs()))
        .unwrap_or(0);
    Ok((lambda.sqrt(), top))
}

/// Zhai's explicit method is stable for ω·Δt < 2 (docs/dynamics.md §1.2): checks the time step
/// against the stiffest element of the whole model at static equilibrium, not only the rail.
fn check_time_step<V: Vehicle>(
    system: &mut System<V>,
    x: &[f64],
    v: &[f64],
    case: &Case,
) -> Result<()> {
    let (omega, top) = highest_frequency_rad_s(system, x, v)?;
    let dt = case.numerics.time_step_s;
    let margin = case.numerics.stability_margin;
    if omega * dt > margin {
        let layout = system.layout();
        let part = if layout.track.contains(&top) {
            "the rail modes under the Hertz contacts (contact.hertz_constant_m_n23, track.rail_min_wavelength_m)"
        } else {
            "the vehicle (Hertz contacts on the wheelsets, gear mesh on the rotors, motor-bearing contacts, suspensions)"
        };
        return Err(Error::invalid(
            "numerics.time_step_s",
            dt,
            format!(
                "the stiffest mode of the model at static equilibrium has ω_max = {omega:.4e} rad/s \
                 ({:.0} Hz, dominated by {part}); Zhai's method needs ω_max·Δt < {margin} \
                 (numerics.stability_margin): allowed ≤ {:.3e} s",
                omega / (2.0 * std::f64::consts::PI),
                margin / omega
            ),
        ));
    }
    Ok(())
}

fn build_irregularity(
    case: &Case,
    inputs: &ExternalInputs,
    speed_m_s: f64,
    span_m: f64,
) -> Result<Option<IrregularityProfile>> {
    let irr = &case.irregularity;
    // The wheels stand on a smooth rail at the start (the static equilibrium has no
    // irregularity), then the profile fades in over `fade_in_m`.
    let fade = FadeIn {
        zero_m: span_m + 1.0,
        ramp_m: irr.fade_in_m.max(1.0),
        shape: FadeShape::Cosine,
    };
    let end_m = span_m + speed_m_s * case.run.duration_s + 1.0;
    let mut profile = match irr.kind {
        IrregularityKind::None => return Ok(None),
        IrregularityKind::Measured => {
            let points = inputs.measured_profile.as_ref().ok_or_else(|| {
                Error::invalid(
                    "irregularity.file",
                    &irr.file,
                    "the measured profile was not read",
                )
            })?;
            let p = IrregularityProfile::from_points("irregularity.file", points)?;
            p.ensure_covers("irregularity.file", 0.0, end_m)?;
            p
        }
        IrregularityKind::Spectrum => {
            let spectrum = IrregularitySpectrum::from_key("irregularity.spectrum", &irr.spectrum)?;
            let settings = SampleSettings {
                length_m: end_m.max(irr.max_wavelength_m) + 1.0,
                min_wavelength_m: irr.min_wavelength_m,
                max_wavelength_m: irr.max_wavelength_m,
                spacing_m: None,
                fade_in: FadeIn::NONE,
                seed: irr.seed,
            };
            IrregularityProfile::from_spectrum(spectrum, &settings).map_err(|e| match e {
                Error::InvalidInput { key, value, reason } => Error::InvalidInput {
                    key: format!("irregularity.{key}"),
                    value,
                    reason,
                },
                other => other,
            })?
        }
    };
    profile.apply_fade_in(&fade);
    Ok(Some(profile))
}

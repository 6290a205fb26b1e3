//! The time loop: steps of a coupled system (Zhai's method, or RK4 as a check), the sub-models
//! advanced once per accepted step by the integrator (the multi-rate contract of
//! [`crate::solver::SecondOrderModel`]), the Miner damage observer and the channel observers after
//! every step, a non-finite guard, and progress reporting.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::damage::MinerObserver;
use super::observer::Observer;
use super::system::System;
use crate::channels::{self, Entity, Quantity};
use crate::solver::numerics::NumericsParams;
use crate::solver::rk4::Rk4Second;
use crate::solver::zhai::{State, Zhai};
use crate::vehicle::Vehicle;
use crate::{Error, Result};

/// Steps between two looks at the stop flag of [`run`] (about 13 ms of simulated time at the
/// default step; a few ms of wall time).
pub const STOP_CHECK_STEPS: u64 = 256;

/// Settings of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Time step, integrator and guards (`[numerics]`).
    pub numerics: NumericsParams,
}

/// Time integrators of the vehicle–track system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Zhai's explicit two-step method (one derivative per step; the production choice).
    #[default]
    Zhai,
    /// Classical Runge–Kutta, four derivatives per step: a cross-check of Zhai's method.
    Rk4,
}

enum Stepper {
    Zhai(Zhai),
    Rk4(Rk4Second),
}

impl Stepper {
    fn step<V: Vehicle>(
        &mut self,
        system: &mut System<V>,
        state: &mut State,
        dt_s: f64,
    ) -> Result<()> {
        match self {
            Stepper::Zhai(z) => z.step(system, state, dt_s),
            Stepper::Rk4(r) => r.step(system, state, dt_s),
        }
    }
}

/// Where the Miner observer's per-step damage goes among the output channels (found by their
/// descriptions).
fn damage_channels<V: Vehicle>(system: &System<V>, damage: &MinerObserver) -> Vec<[usize; 2]> {
    let descs = system.channel_descs();
    damage
        .sites()
        .iter()
        .filter_map(|s| {
            let e = Entity::Bearing {
                motor: s.motor,
                end: s.end,
            };
            Some([
                channels::find(&descs, e, Quantity::DamageRatioLp)?,
                channels::find(&descs, e, Quantity::DamageRatioIso)?,
            ])
        })
        .collect()
}

/// Work and speed of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunStats {
    /// Number of vehicle–track steps.
    pub steps: u64,
    /// Wall-clock time of the time loop, s.
    pub wall_s: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
}

/// Runs `system` from `state` for `settings.duration_s`: after every step the Miner observer
/// `damage` adds the bearings' damage, then every observer sees the output channels;
/// `progress(fraction)` is called about a hundred times. When `stop` is raised the run ends
/// with [`Error::Interrupted`] (checked every [`STOP_CHECK_STEPS`] steps).
pub fn run<V: Vehicle>(
    system: &mut System<V>,
    state: &mut State,
    settings: &RunSettings,
    damage: &mut MinerObserver,
    observers: &mut [&mut dyn Observer],
    progress: &mut dyn FnMut(f64),
    stop: Option<&AtomicBool>,
) -> Result<RunStats> {
    let num = &settings.numerics;
    let dt_s = num.time_step_s;
    let steps = (settings.duration_s / dt_s).round() as u64;
    let n = state.x.len();
    let mut stepper = match num.integrator {
        Integrator::Zhai => Stepper::Zhai(Zhai::with_parameters(n, num.zhai_psi, num.zhai_phi)),
        Integrator::Rk4 => Stepper::Rk4(Rk4Second::new(n)),
    };
    let check_every = num.nonfinite_check_interval_steps.max(1);
    let mut channels = vec![0.0; system.channel_count()];
    let damage_at = damage_channels(system, damage);
    let started = Instant::now();
    let report_every = (steps / 100).max(1);
    crate::solver::SecondOrderModel::start_substates(system, state.t_s, &state.x, &state.v);
    system.channels(&state.x, &state.v, &state.a, &mut channels);
    for o in observers.iter_mut() {
        o.observe(0, state.t_s, &channels);
    }
    let mut t_prev = state.t_s;
    for step in 1..=steps {
        stepper.step(system, state, dt_s)?;
        // The accepted interval as the clock represents it (the sub-models step over the same).
        damage.observe(state.t_s, state.t_s - t_prev, &system.vehicle);
        t_prev = state.t_s;
        system.channels(&state.x, &state.v, &state.a, &mut channels);
        for (i, &[lp, iso]) in damage_at.iter().enumerate() {
            let r = damage.last_ratio(i);
            channels[lp] = r[0];
            channels[iso] = r[1];
        }
        if channels.iter().any(|c| !c.is_finite())
            || (step % check_every == 0 && state.x.iter().chain(&state.v).any(|c| !c.is_finite()))
        {
            // Name the component: the first channel that is not finite.
            let descs = system.channel_descs();
            let first = channels
                .iter()
                .position(|c| !c.is_finite())
                .and_then(|i| descs.get(i))
                .map(|d| format!(" (first in `{}`, {})", d.name, d.label()))
                .unwrap_or_default();
            return Err(Error::Numerical {
                time_s: state.t_s,
                what: format!("the state became non-finite (NaN or infinity){first}"),
                advice: "The time step passed the stability check of every stiffness at static \
                         equilibrium, so a stiffness grew during the run (a bearing's rollers \
                         closing their clearance, a deep flat's impact): if the channel is a \
                         bearing's, give it damping (vehicle.locomotive.motor_bearings) or a \
                         smaller clearance; otherwise halve numerics.time_step_s"
                    .into(),
            });
        }
        for o in observers.iter_mut() {
            o.observe(step, state.t_s, &channels);
        }
        if step % STOP_CHECK_STEPS == 0
            && let Some(flag) = stop
            && flag.load(Ordering::Relaxed)
        {
            return Err(Error::Interrupted { time_s: state.t_s });
        }
        if step % report_every == 0 {
            progress(step as f64 / steps as f64);
            if let Some(e) = observers.iter_mut().find_map(|o| o.take_error()) {
                return Err(e);
            }
        }
    }
    if let Some(e) = observers.iter_mut().find_map(|o| o.take_error()) {
        return Err(e);
    }
    let wall_s = started.elapsed().as_secs_f64();
    Ok(RunStats {
        steps,
        wall_s,
        real_time_factor: if wall_s > 0.0 {
            settings.duration_s / wall_s
        } else {
            f64::INFINITY
        },
    })
}

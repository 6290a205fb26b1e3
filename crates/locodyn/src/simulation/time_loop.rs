//! The time loop: Zhai steps of a coupled system, observers after every step, a non-finite
//! guard, and progress reporting.

use std::time::Instant;

use super::observer::Observer;
use super::system::System;
use crate::solver::zhai::{State, Zhai};
use crate::vehicle::Vehicle;
use crate::{Error, Result};

/// Settings of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Vehicle–track time step, s.
    pub time_step_s: f64,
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

/// Runs `system` from `state` for `settings.duration_s`, calling every observer after every
/// step with the output channels, and `progress(fraction)` about a hundred times.
pub fn run<V: Vehicle>(
    system: &mut System<V>,
    state: &mut State,
    settings: &RunSettings,
    observers: &mut [&mut dyn Observer],
    progress: &mut dyn FnMut(f64),
) -> Result<RunStats> {
    let steps = (settings.duration_s / settings.time_step_s).round() as u64;
    let mut zhai = Zhai::new(state.x.len());
    let mut channels = vec![0.0; system.channel_count()];
    let started = Instant::now();
    let report_every = (steps / 100).max(1);
    system.channels(&state.x, &state.v, &state.a, &mut channels);
    for o in observers.iter_mut() {
        o.observe(0, state.t_s, &channels);
    }
    for step in 1..=steps {
        zhai.step(system, state, settings.time_step_s)?;
        system.channels(&state.x, &state.v, &state.a, &mut channels);
        if channels.iter().any(|c| !c.is_finite())
            || (step % 64 == 0 && state.x.iter().chain(&state.v).any(|c| !c.is_finite()))
        {
            return Err(Error::Numerical {
                time_s: state.t_s,
                what: "the state became non-finite (NaN or infinity)".into(),
                advice: "The integration is unstable: reduce run.time_step_s, or reduce \
                         track.rail_min_wavelength_m's mode count (a longer shortest wavelength)"
                    .into(),
            });
        }
        for o in observers.iter_mut() {
            o.observe(step, state.t_s, &channels);
        }
        if step % report_every == 0 {
            progress(step as f64 / steps as f64);
        }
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

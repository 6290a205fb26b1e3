//! Assembly of the coupled vehicle–track model, its static equilibrium, and the time loop with
//! its observers.

pub mod damage;
pub mod observer;
pub mod scenario;
pub mod static_solve;
pub mod system;
pub mod time_loop;

pub use damage::MinerObserver;
pub use observer::{
    CHUNK_SAMPLES, ChannelStats, MemorySink, NullSink, Observer, PlotObserver, Recorder,
    SampleSink, SpectrumObserver, StatsObserver,
};
pub use scenario::{
    ExternalInputs, PlotData, RunOutput, Simulation, Spectra, StepLimit, highest_frequency_rad_s,
    locomotive_params, stable_time_step, zhai_critical_step_s, zhai_spectral_radius,
};
pub use system::{System, SystemLayout};
pub use time_loop::{Integrator, RunSettings, RunStats, run};

//! Rolling-bearing fatigue life: ISO 281 basic and modified rating life, Lundberg–Palmgren life
//! from the roller loads, ISO/TS 16281 reference rating life from the lamina load distribution,
//! and Miner damage accumulation over a simulated run (docs/model.md §6).

pub mod iso16281;
pub mod iso281;
pub mod lundberg_palmgren;
pub mod miner;

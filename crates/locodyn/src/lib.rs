//! # locodyn
//!
//! Locomotive–track coupled dynamics with a traction drive (gear mesh, traction motor, motor
//! bearings) and rolling-bearing fatigue life prediction.
//!
//! The library computes; it never reads files or prints. SI units everywhere inside: metres,
//! seconds, kilograms, newtons, radians. Configuration keys carry their unit in their name and are
//! converted once, in [`case`].
//!
//! Sign conventions of the planar model: `x` forward (direction of travel), `z` **downward**
//! (Zhai's convention, so gravity is `+z`), pitch positive nose-down: a
//! positive pitch turns +x towards +z. Wheels roll in the same sense when running forward.

pub mod bearing;
pub mod case;
pub mod channels;
pub mod constants;
pub mod contact;
pub mod error;
pub(crate) mod fast_math;
pub mod gear;
pub(crate) mod lanes;
pub mod life;
pub mod params;
pub mod signal;
pub mod simulation;
pub mod solver;
pub mod study;
pub mod summary;
pub mod track;
pub mod vehicle;

pub use error::{Error, Result};

/// Version of the library, written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

//! Track: Zhai's ballasted track on a periodic (ring) layout, and the track irregularity.

pub mod ballasted;
pub mod calculator;
pub mod irregularity;

pub use ballasted::{BallastedTrack, TrackParams};

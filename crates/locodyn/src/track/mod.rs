//! Track: Zhai's ballasted track and the track irregularity.

pub mod irregularity;

//! Wheel–rail interaction: Hertz normal contact and wheel defects.

pub mod creep;
pub mod defect;
pub mod hertz;

pub use defect::{WheelDefect, WheelProfile};
pub use hertz::{HertzContact, Tread};

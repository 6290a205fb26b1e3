//! Physical constants used across the models.

/// Standard gravitational acceleration, m/s² (ISO 80000-3 / CGPM 1901 conventional value).
pub const GRAVITY_M_S2: f64 = 9.80665;

/// Density of bearing steel, kg/m³ (typical for 100Cr6; docs/bearing.md §4.3).
pub const STEEL_DENSITY_KG_M3: f64 = 7850.0;

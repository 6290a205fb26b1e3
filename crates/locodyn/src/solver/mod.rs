//! Time integrators, separate from the models they integrate.
//!
//! - [`zhai`]: Zhai's explicit two-step method for second-order systems `M·a = F(x, v, t)` with a
//!   diagonal mass matrix (the vehicle–track model).
//! - [`rk4`]: classical fourth-order Runge–Kutta for first-order systems `y' = f(t, y)`.

pub mod numerics;
pub mod rk4;
pub mod zhai;

use crate::Result;

/// A second-order model `a = M⁻¹·F(t, x, v)` in flat state vectors.
///
/// Explicit integrators such as [`zhai::Zhai`] call [`SecondOrderModel::accelerations`] exactly
/// once per step, in time order, so a model may advance internal sub-models (the roller bearings)
/// inside that call.
pub trait SecondOrderModel {
    /// Number of degrees of freedom.
    fn dof(&self) -> usize;

    /// Accelerations at time `t_s` (s) for displacements `x` and velocities `v` (SI units of each
    /// DOF: m, rad; m/s, rad/s). Writes `a` (m/s², rad/s²).
    fn accelerations(&mut self, t_s: f64, x: &[f64], v: &[f64], a: &mut [f64]) -> Result<()>;
}

/// A first-order system `y' = f(t, y)`.
pub trait FirstOrderRhs {
    /// Length of the state.
    fn len(&self) -> usize;

    /// Whether the state is empty.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Writes `dy = f(t, y)`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

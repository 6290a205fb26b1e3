//! Time integrators, separate from the models they integrate.
//!
//! - [`zhai`]: Zhai's explicit two-step method for second-order systems `M·a = F(x, v, t)` with a
//!   diagonal mass matrix (the vehicle–track model).
//! - [`rk4`]: classical fourth-order Runge–Kutta, for first-order systems `y' = f(t, y)` and,
//!   through [`rk4::Rk4Second`], for second-order models (a check of Zhai's method).
//! - [`dense_lu`]: the dense linear solve of the static equilibrium's Newton steps.
//!
//! Both second-order integrators drive the sub-models of a [`SecondOrderModel`] through the one
//! multi-rate mechanism of that trait: once per accepted step.

pub mod dense_lu;
pub mod numerics;
pub mod rk4;
pub mod zhai;

use crate::Result;

/// A second-order model `a = M⁻¹·F(t, x, v)` in flat state vectors, with sub-models that step
/// on their own clock.
///
/// # The multi-rate contract
/// [`SecondOrderModel::accelerations`] is the derivative and is pure: it may be called any number
/// of times, on trial states too (Runge–Kutta stages, Newton perturbations of the static solve),
/// and never advances anything. Sub-models with their own state and clock (the roller–cage
/// dynamics of the bearings integrated in ROS2 substeps, the speed controller's integral) are
/// advanced by [`SecondOrderModel::advance_substates`], which every integrator calls exactly
/// once per accepted step, with the accepted end state, before it evaluates the derivative there.
/// Over the step the sub-model states are held (explicit co-simulation of the fast sub-models).
pub trait SecondOrderModel {
    /// Number of degrees of freedom.
    fn dof(&self) -> usize;

    /// Accelerations at time `t_s` (s) for displacements `x` and velocities `v` (SI units of each
    /// DOF: m, rad; m/s, rad/s). Writes `a` (m/s², rad/s²). Pure (see the trait documentation).
    fn accelerations(&mut self, t_s: f64, x: &[f64], v: &[f64], a: &mut [f64]) -> Result<()>;

    /// What DOF `i` is, for messages (the component and the keys that act on it).
    fn dof_label(&self, i: usize) -> String {
        format!("DOF {i}")
    }

    /// Marks (x, v) at `t_s` as the accepted start state of the sub-models.
    fn start_substates(&mut self, _t_s: f64, _x: &[f64], _v: &[f64]) {}

    /// Advances the sub-models over the accepted step of `dt_s` (s) ending at (x, v) at `t_s`.
    fn advance_substates(&mut self, _t_s: f64, _dt_s: f64, _x: &[f64], _v: &[f64]) -> Result<()> {
        Ok(())
    }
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

/// Models with closed-form solutions for the integrators' tests.
#[cfg(test)]
pub(crate) mod test_models {
    use super::SecondOrderModel;
    use crate::Result;

    /// x'' + 2ξω x' + ω² x = 0.
    pub struct Oscillator {
        pub omega: f64,
        pub xi: f64,
    }

    impl SecondOrderModel for Oscillator {
        fn dof(&self) -> usize {
            1
        }
        fn accelerations(&mut self, _t: f64, x: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
            a[0] = -2.0 * self.xi * self.omega * v[0] - self.omega * self.omega * x[0];
            Ok(())
        }
    }

    /// Closed-form free response with x(0) = 1, v(0) = 0 (underdamped; any vibration textbook,
    /// e.g. Meirovitch, Elements of Vibration Analysis, §2.4).
    pub fn exact(omega: f64, xi: f64, t: f64) -> f64 {
        let wd = omega * (1.0 - xi * xi).sqrt();
        (-xi * omega * t).exp() * ((wd * t).cos() + xi * omega / wd * (wd * t).sin())
    }
}

//! Zhai's explicit two-step integration method (Zhai 1996, IJNME 39:4199–4214).
//!
//! ```text
//! x_{n+1} = x_n + v_n·Δt + (1/2 + ψ)·a_n·Δt² − ψ·a_{n−1}·Δt²
//! v_{n+1} = v_n + (1 + φ)·a_n·Δt − φ·a_{n−1}·Δt
//! a_{n+1} = M⁻¹·F(x_{n+1}, v_{n+1}, t_{n+1})
//! ```
//! With ψ = φ = 1/2 the scheme is second-order accurate and, undamped, stable for ω·Δt ≤ 2
//! (docs/dynamics.md §1.2). The start-up step uses ψ = φ = 0 because a_{−1} does not exist.

use super::SecondOrderModel;
use crate::Result;

/// Zhai's explicit integrator with its own work buffers (no allocation per step).
#[derive(Debug, Clone)]
pub struct Zhai {
    /// Parameter ψ (dimensionless), 1/2 by default.
    pub psi: f64,
    /// Parameter φ (dimensionless), 1/2 by default.
    pub phi: f64,
    a_prev: Vec<f64>,
    a_next: Vec<f64>,
    first: bool,
}

/// The integrated state: displacements, velocities and accelerations of every DOF.
#[derive(Debug, Clone)]
pub struct State {
    /// Time, s.
    pub t_s: f64,
    /// Displacements (m or rad).
    pub x: Vec<f64>,
    /// Velocities (m/s or rad/s).
    pub v: Vec<f64>,
    /// Accelerations (m/s² or rad/s²).
    pub a: Vec<f64>,
}

impl State {
    /// Initial state at `t_s` with accelerations evaluated from the model.
    pub fn new<M: SecondOrderModel>(
        model: &mut M,
        t_s: f64,
        x: Vec<f64>,
        v: Vec<f64>,
    ) -> Result<Self> {
        let mut a = vec![0.0; x.len()];
        model.accelerations(t_s, &x, &v, &mut a)?;
        Ok(State { t_s, x, v, a })
    }
}

impl Zhai {
    /// Integrator for `n` DOFs with the recommended ψ = φ = 1/2.
    pub fn new(n: usize) -> Self {
        Self::with_parameters(n, 0.5, 0.5)
    }

    /// Integrator for `n` DOFs with given ψ and φ (keep ψ = φ ≥ 1/2, docs/dynamics.md §1.2).
    pub fn with_parameters(n: usize, psi: f64, phi: f64) -> Self {
        Zhai {
            psi,
            phi,
            a_prev: vec![0.0; n],
            a_next: vec![0.0; n],
            first: true,
        }
    }

    /// Advances `state` by `dt_s` seconds.
    pub fn step<M: SecondOrderModel>(
        &mut self,
        model: &mut M,
        state: &mut State,
        dt_s: f64,
    ) -> Result<()> {
        let (psi, phi) = if self.first {
            (0.0, 0.0)
        } else {
            (self.psi, self.phi)
        };
        let dt2 = dt_s * dt_s;
        let cx_a = (0.5 + psi) * dt2;
        let cx_p = psi * dt2;
        let cv_a = (1.0 + phi) * dt_s;
        let cv_p = phi * dt_s;
        for (((x, v), a), ap) in state
            .x
            .iter_mut()
            .zip(state.v.iter_mut())
            .zip(state.a.iter())
            .zip(self.a_prev.iter())
        {
            *x += *v * dt_s + cx_a * a - cx_p * ap;
            *v += cv_a * a - cv_p * ap;
        }
        let t0 = state.t_s;
        state.t_s += dt_s;
        // The sub-models step over the accepted interval as the clock represents it.
        model.advance_substates(state.t_s, state.t_s - t0, &state.x, &state.v)?;
        model.accelerations(state.t_s, &state.x, &state.v, &mut self.a_next)?;
        // a_{n-1} <- a_n, a_n <- a_{n+1}
        std::mem::swap(&mut self.a_prev, &mut state.a);
        std::mem::swap(&mut state.a, &mut self.a_next);
        self.first = false;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::test_models::{Oscillator, exact};

    /// Largest error over the run (a single instant can hide the order at a peak).
    fn error_at(omega: f64, xi: f64, dt: f64, t_end: f64) -> f64 {
        let mut m = Oscillator { omega, xi };
        let mut s = State::new(&mut m, 0.0, vec![1.0], vec![0.0]).unwrap();
        let mut z = Zhai::new(1);
        let n = (t_end / dt).round() as usize;
        let mut worst: f64 = 0.0;
        for _ in 0..n {
            z.step(&mut m, &mut s, dt).unwrap();
            worst = worst.max((s.x[0] - exact(omega, xi, s.t_s)).abs());
        }
        worst
    }

    /// docs/validation.md "Integrators": global error falls 4× per halving of the step (second
    /// order), undamped and damped, against the closed-form SDOF response.
    #[test]
    fn zhai_second_order() {
        for xi in [0.0, 0.05] {
            let omega = 2.0 * std::f64::consts::PI;
            let e1 = error_at(omega, xi, 1e-2, 2.0);
            let e2 = error_at(omega, xi, 5e-3, 2.0);
            let e3 = error_at(omega, xi, 2.5e-3, 2.0);
            let r1 = e1 / e2;
            let r2 = e2 / e3;
            assert!(
                (r1 - 4.0).abs() < 0.3 && (r2 - 4.0).abs() < 0.2,
                "xi={xi}: ratios {r1} {r2}"
            );
        }
    }

    fn amplitude_after(omega_dt: f64, steps: usize) -> f64 {
        let omega = 1.0;
        let mut m = Oscillator { omega, xi: 0.0 };
        let mut s = State::new(&mut m, 0.0, vec![1.0], vec![0.0]).unwrap();
        let mut z = Zhai::new(1);
        let mut peak: f64 = 0.0;
        for _ in 0..steps {
            z.step(&mut m, &mut s, omega_dt / omega).unwrap();
            peak = peak.max(s.x[0].abs());
        }
        peak
    }

    /// Stability limit ω·Δt = 2 for ψ = φ = 1/2 undamped (docs/dynamics.md §1.2): bounded just below,
    /// growing just above.
    #[test]
    fn zhai_stability_limit() {
        assert!(amplitude_after(1.95, 5000) < 10.0);
        assert!(amplitude_after(1.5, 5000) < 3.0);
        assert!(amplitude_after(2.05, 5000) > 1e6);
    }
}

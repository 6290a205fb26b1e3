//! Classical fourth-order Runge–Kutta with preallocated stages.

use super::zhai::State;
use super::{FirstOrderRhs, SecondOrderModel};
use crate::Result;

/// Classical RK4 (Kutta 1901) for `y' = f(t, y)`; no allocation per step.
#[derive(Debug, Clone)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Stepper for a state of length `n`.
    pub fn new(n: usize) -> Self {
        Rk4 {
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            tmp: vec![0.0; n],
        }
    }

    /// Advances `y` from `t` by `h` (s).
    pub fn step<F: FirstOrderRhs>(&mut self, f: &mut F, t: f64, h: f64, y: &mut [f64]) {
        let n = y.len();
        f.rhs(t, y, &mut self.k1);
        for i in 0..n {
            self.tmp[i] = y[i] + 0.5 * h * self.k1[i];
        }
        f.rhs(t + 0.5 * h, &self.tmp, &mut self.k2);
        for i in 0..n {
            self.tmp[i] = y[i] + 0.5 * h * self.k2[i];
        }
        f.rhs(t + 0.5 * h, &self.tmp, &mut self.k3);
        for i in 0..n {
            self.tmp[i] = y[i] + h * self.k3[i];
        }
        f.rhs(t + h, &self.tmp, &mut self.k4);
        for i in 0..n {
            y[i] += h / 6.0 * (self.k1[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
    }
}

/// Classical RK4 for a second-order model, on the first-order form (x, v)' = (v, a(t, x, v)).
/// The sub-models are held over the four stages and advanced once at the accepted end state,
/// then the derivative there is evaluated for the state's accelerations (the multi-rate
/// contract of [`SecondOrderModel`]). No allocation per step.
#[derive(Debug, Clone)]
pub struct Rk4Second {
    kx: [Vec<f64>; 4],
    kv: [Vec<f64>; 4],
    x: Vec<f64>,
    v: Vec<f64>,
}

impl Rk4Second {
    /// Stepper for `n` DOFs.
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        Rk4Second {
            kx: [z(), z(), z(), z()],
            kv: [z(), z(), z(), z()],
            x: z(),
            v: z(),
        }
    }

    /// Advances `state` by `dt_s` seconds.
    pub fn step<M: SecondOrderModel>(
        &mut self,
        model: &mut M,
        state: &mut State,
        dt_s: f64,
    ) -> Result<()> {
        let n = state.x.len();
        let t0 = state.t_s;
        // Stage 1 is the state's own derivative.
        self.kx[0].copy_from_slice(&state.v);
        self.kv[0].copy_from_slice(&state.a);
        for (stage, c) in [(1, 0.5), (2, 0.5), (3, 1.0)] {
            for i in 0..n {
                self.x[i] = state.x[i] + c * dt_s * self.kx[stage - 1][i];
                self.v[i] = state.v[i] + c * dt_s * self.kv[stage - 1][i];
            }
            let (kx, kv) = (&mut self.kx[stage], &mut self.kv[stage]);
            kx.copy_from_slice(&self.v);
            model.accelerations(t0 + c * dt_s, &self.x, &self.v, kv)?;
        }
        for i in 0..n {
            let w = |k: &[Vec<f64>; 4]| k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i];
            state.x[i] += dt_s / 6.0 * w(&self.kx);
            state.v[i] += dt_s / 6.0 * w(&self.kv);
        }
        state.t_s = t0 + dt_s;
        model.advance_substates(state.t_s, state.t_s - t0, &state.x, &state.v)?;
        model.accelerations(state.t_s, &state.x, &state.v, &mut state.a)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::test_models::{Oscillator, exact};

    /// y' = −y + sin t, y(0) = 1: y = 1.5 e^{−t} + (sin t − cos t)/2.
    struct Forced;
    impl FirstOrderRhs for Forced {
        fn len(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -y[0] + t.sin();
        }
    }

    fn error(h: f64) -> f64 {
        let mut rk = Rk4::new(1);
        let mut y = [1.0];
        let n = (4.0 / h).round() as usize;
        let mut worst: f64 = 0.0;
        for i in 0..n {
            rk.step(&mut Forced, i as f64 * h, h, &mut y);
            let t = (i + 1) as f64 * h;
            worst = worst.max((y[0] - (1.5 * (-t).exp() + 0.5 * (t.sin() - t.cos()))).abs());
        }
        worst
    }

    /// docs/validation.md "Integrators": order of convergence on a closed-form problem (16× per halving).
    #[test]
    fn rk4_fourth_order() {
        let r = error(0.1) / error(0.05);
        assert!((r - 16.0).abs() < 1.5, "ratio {r}");
    }

    fn oscillator_error(dt: f64) -> f64 {
        let (omega, xi) = (2.0 * std::f64::consts::PI, 0.05);
        let mut m = Oscillator { omega, xi };
        let mut s = State::new(&mut m, 0.0, vec![1.0], vec![0.0]).unwrap();
        let mut rk = Rk4Second::new(1);
        let mut worst: f64 = 0.0;
        for _ in 0..(2.0 / dt).round() as usize {
            rk.step(&mut m, &mut s, dt).unwrap();
            worst = worst.max((s.x[0] - exact(omega, xi, s.t_s)).abs());
        }
        worst
    }

    /// The second-order form is fourth-order accurate too: 16× per halving against the
    /// closed-form damped free response (any dynamics textbook, e.g. Meirovitch, Elements of
    /// Vibration Analysis, §2.4).
    #[test]
    fn rk4_second_order_model_fourth_order() {
        let r = oscillator_error(1e-2) / oscillator_error(5e-3);
        assert!((r - 16.0).abs() < 1.0, "ratio {r}");
    }
}

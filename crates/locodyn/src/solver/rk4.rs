//! Classical fourth-order Runge–Kutta with preallocated stages.

use super::FirstOrderRhs;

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

#[cfg(test)]
mod tests {
    use super::*;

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

    /// VALIDATION.md "Integrators": order of convergence on a closed-form problem (16× per halving).
    #[test]
    fn rk4_fourth_order() {
        let r = error(0.1) / error(0.05);
        assert!((r - 16.0).abs() < 1.5, "ratio {r}");
    }
}

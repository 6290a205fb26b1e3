//! Gauss–Legendre quadrature for the tooth-compliance integrals.
//!
//! The potential-energy integrands of [`super::tvms`] are analytic on their closed interval (the
//! tooth half-thickness never vanishes on a non-pointed tooth), so Gauss–Legendre converges
//! exponentially in the number of points; the tests of `tvms` show the convergence.

/// Nodes and weights of an n-point Gauss–Legendre rule on [−1, 1].
///
/// Exact for polynomials of degree ≤ 2n − 1 (Abramowitz & Stegun 25.4.29). Nodes are the roots of
/// the Legendre polynomial P_n, found by Newton's method from the asymptotic first guess
/// cos(π(i − 1/4)/(n + 1/2)); weights w_i = 2 / ((1 − x_i²) P_n′(x_i)²).
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// Largest supported number of points.
    pub const MAX_POINTS: usize = 512;

    /// An `n`-point rule, 1 ≤ n ≤ [`Self::MAX_POINTS`] (clamped into that range).
    pub fn new(n: usize) -> Self {
        let n = n.clamp(1, Self::MAX_POINTS);
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            // Root i (descending from +1), Newton on P_n.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let (_, d) = legendre(n, x);
            if d != 0.0 {
                dp = d;
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            nodes[i] = x;
            weights[i] = w;
            nodes[n - 1 - i] = -x;
            weights[n - 1 - i] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
        Self { nodes, weights }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false: a rule has at least one point.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// ∫ₐᵇ f(x) dx by the rule mapped onto [a, b].
    #[inline]
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        let mut sum = 0.0;
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            sum += w * f(mid + half * x);
        }
        sum * half
    }

    /// Like [`Self::integrate`] for three integrands sharing one evaluation of the abscissa.
    #[inline]
    pub fn integrate3(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> [f64; 3]) -> [f64; 3] {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        let mut sum = [0.0; 3];
        for (x, w) in self.nodes.iter().zip(&self.weights) {
            let v = f(mid + half * x);
            for k in 0..3 {
                sum[k] += w * v[k];
            }
        }
        sum.map(|s| s * half)
    }
}

/// (P_n(x), P_n′(x)) by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    // P_n′(x) = n (x P_n − P_{n−1}) / (x² − 1)
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exactness for degree 2n − 1 (A&S 25.4.29): ∫₀¹ x^k dx = 1/(k + 1).
    #[test]
    fn gauss_legendre_exact_to_degree_2n_minus_1() {
        for n in [1, 2, 3, 5, 8, 16, 33] {
            let rule = GaussLegendre::new(n);
            for k in 0..2 * n {
                let got = rule.integrate(0.0, 1.0, |x| x.powi(k as i32));
                let want = 1.0 / (k as f64 + 1.0);
                assert!((got - want).abs() < 1e-13, "n={n} k={k}: {got} vs {want}");
            }
        }
    }

    /// Weights sum to 2 and the 3-point rule matches the tabulated nodes ±√(3/5), weights 5/9, 8/9.
    #[test]
    fn gauss_legendre_tabulated_three_point_rule() {
        let rule = GaussLegendre::new(3);
        assert!((rule.nodes[0] - (0.6f64).sqrt()).abs() < 1e-15);
        assert!(rule.nodes[1].abs() < 1e-15);
        assert!((rule.weights[0] - 5.0 / 9.0).abs() < 1e-15);
        assert!((rule.weights[1] - 8.0 / 9.0).abs() < 1e-15);
        let big = GaussLegendre::new(200);
        let s: f64 = big.weights.iter().sum();
        assert!((s - 2.0).abs() < 1e-12);
    }

    /// Exponential convergence on an analytic integrand: ∫₀^π sin x dx = 2.
    #[test]
    fn gauss_legendre_converges_on_sine() {
        let err =
            |n| (GaussLegendre::new(n).integrate(0.0, std::f64::consts::PI, f64::sin) - 2.0).abs();
        assert!(err(4) < 1e-3);
        assert!(err(8) < 1e-9);
        assert!(err(12) < 1e-14);
    }
}

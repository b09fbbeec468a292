//! Gauss–Legendre quadrature.
//!
//! An n-point rule integrates polynomials of degree ≤ 2n − 1 exactly, which is what lets a kernel integrate the
//! St. Venant–Kirchhoff force of a prismatic element without error. Points come from Newton's method on the
//! Legendre polynomial (deterministic, ~1e-15), so every kernel — generic or generated — sees the same numbers.

use std::f64::consts::PI;

/// Quadrature points and weights on one interval, points ascending.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussRule {
    /// Abscissae, ascending.
    pub points: Vec<f64>,
    /// Weights, one per point; they sum to the interval length.
    pub weights: Vec<f64>,
}

impl GaussRule {
    /// The n-point Gauss–Legendre rule on [−1, 1]. `n = 0` gives the empty rule (integrates to 0).
    ///
    /// Roots of Pₙ by Newton from the Tricomi guess cos(π(i + 3/4)/(n + 1/2)); weights
    /// wᵢ = 2 / ((1 − xᵢ²) Pₙ'(xᵢ)²). Roots are computed on one half and mirrored, so the rule is exactly
    /// symmetric and the middle point of an odd rule is exactly 0.
    pub fn legendre(n: usize) -> Self {
        let mut points = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            let mut x = (PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre_and_derivative(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() <= 1e-16 * x.abs().max(1.0) {
                    break;
                }
            }
            // One more evaluation at the converged root for the weight.
            let (_, d) = legendre_and_derivative(n, x);
            if d.is_finite() && d != 0.0 {
                dp = d;
            }
            if 2 * i + 1 == n {
                x = 0.0;
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            // Descending x for ascending i: store mirrored so `points` ascends.
            points[i] = -x;
            weights[i] = w;
            points[n - 1 - i] = x;
            weights[n - 1 - i] = w;
        }
        GaussRule { points, weights }
    }

    /// The n-point Gauss–Legendre rule mapped affinely to [a, b]: x = (a + b)/2 + (b − a)/2 · t, w scaled by (b − a)/2.
    pub fn legendre_on(n: usize, a: f64, b: f64) -> Self {
        Self::legendre(n).mapped(a, b)
    }

    /// This rule (assumed to be on [−1, 1]) mapped affinely to [a, b].
    pub fn mapped(&self, a: f64, b: f64) -> Self {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        GaussRule {
            points: self.points.iter().map(|t| mid + half * t).collect(),
            weights: self.weights.iter().map(|w| half * w).collect(),
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True for the 0-point rule.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Σ wᵢ f(xᵢ).
    pub fn integrate(&self, mut f: impl FnMut(f64) -> f64) -> f64 {
        self.points.iter().zip(&self.weights).map(|(&x, &w)| w * f(x)).sum()
    }
}

/// (Pₙ(x), Pₙ'(x)) by the three-term recurrence (k+1)P_{k+1} = (2k+1) x P_k − k P_{k−1}.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let kf = k as f64;
        let p2 = ((2.0 * kf + 1.0) * x * p1 - kf * p0) / (kf + 1.0);
        p0 = p1;
        p1 = p2;
    }
    // Pₙ' = n (x Pₙ − P_{n−1}) / (x² − 1); roots are strictly inside (−1, 1).
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_two_and_points_symmetric() {
        for n in 1..=40 {
            let r = GaussRule::legendre(n);
            assert_eq!(r.len(), n);
            let s: f64 = r.weights.iter().sum();
            assert!((s - 2.0).abs() < 1e-14, "n={n}: sum={s}");
            for i in 0..n {
                assert_eq!(r.points[i], -r.points[n - 1 - i]);
                assert!(r.weights[i] > 0.0);
                if i > 0 {
                    assert!(r.points[i] > r.points[i - 1]);
                }
            }
        }
    }

    #[test]
    fn exact_for_degree_2n_minus_1() {
        for n in 1..=30 {
            let r = GaussRule::legendre(n);
            for d in 0..2 * n {
                let got = r.integrate(|x| x.powi(d as i32));
                let exact = if d % 2 == 0 { 2.0 / (d as f64 + 1.0) } else { 0.0 };
                assert!((got - exact).abs() < 2e-15 * (1.0 + n as f64), "n={n} d={d}: {got} vs {exact}");
            }
            // and not for degree 2n (the rule is exactly Gauss, not something stronger); the error shrinks
            // fast with n, so only check where it is well above round-off
            if n <= 6 {
                let d = 2 * n;
                let got = r.integrate(|x| x.powi(d as i32));
                assert!((got - 2.0 / (d as f64 + 1.0)).abs() > 1e-8, "n={n}");
            }
        }
    }

    #[test]
    fn known_values() {
        let r = GaussRule::legendre(2);
        assert!((r.points[1] - 1.0 / 3f64.sqrt()).abs() <= 2.3e-16);
        let r = GaussRule::legendre(3);
        assert_eq!(r.points[1], 0.0);
        assert!((r.points[2] - 0.6f64.sqrt()).abs() <= 2.3e-16);
        assert!((r.weights[1] - 8.0 / 9.0).abs() < 1e-15);
        assert!((r.weights[0] - 5.0 / 9.0).abs() < 1e-15);
        assert!(GaussRule::legendre(0).is_empty());
    }

    #[test]
    fn mapped_interval() {
        let r = GaussRule::legendre_on(3, 0.0, 1.0);
        let s: f64 = r.weights.iter().sum();
        assert!((s - 1.0).abs() < 1e-15);
        // ∫_2^5 x^5 dx = (5^6 − 2^6)/6
        let r = GaussRule::legendre_on(3, 2.0, 5.0);
        let got = r.integrate(|x| x.powi(5));
        let exact = (5f64.powi(6) - 2f64.powi(6)) / 6.0;
        assert!((got - exact).abs() < 1e-12 * exact);
    }
}

//! Polynomial interpolation through sampled values: the derivative of the interpolant, for quantities (such as
//! a displacement field along one material axis) known only by sampling.

/// Weights w_k with p'(x) = Σ w_k f(t_k) for the polynomial p interpolating f at the distinct points t.
pub fn derivative_weights(t: &[f64], x: f64) -> Vec<f64> {
    (0..t.len())
        .map(|k| {
            let denominator: f64 = (0..t.len()).filter(|&l| l != k).map(|l| t[k] - t[l]).product();
            let numerator: f64 = (0..t.len())
                .filter(|&m| m != k)
                .map(|m| (0..t.len()).filter(|&l| l != k && l != m).map(|l| x - t[l]).product::<f64>())
                .sum();
            numerator / denominator
        })
        .collect()
}

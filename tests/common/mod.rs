//! Analytical references shared by the validation tests. Each function cites its source.
#![allow(dead_code)]

/// Tip deflection of a cantilever under a tip force P (Timoshenko beam theory, e.g. Timoshenko & Gere,
/// *Mechanics of Materials*): δ = P L³/(3 E I) + P L/(κ G A).
pub fn timoshenko_tip_deflection(p: f64, l: f64, e: f64, i: f64, kappa: f64, g: f64, a: f64) -> f64 {
    p * l.powi(3) / (3.0 * e * i) + p * l / (kappa * g * a)
}

/// Tip deflection of a cantilever under a uniform line load q (Euler–Bernoulli): δ = q L⁴/(8 E I).
pub fn euler_bernoulli_uniform_load(q: f64, l: f64, e: f64, i: f64) -> f64 {
    q * l.powi(4) / (8.0 * e * i)
}

/// Tip displacement (horizontal shortening u, vertical deflection v) of the inextensible elastica: a cantilever
/// of length L with a tip force of fixed direction perpendicular to the undeformed axis, α = P L²/(E I).
///
/// Shooting method on EI θ'' = −P cos θ, θ(0) = 0, θ'(L) = 0 (Bisshopp & Drucker 1945 give the same problem
/// in elliptic integrals): RK4 in s with 4000 steps, bisection on θ'(0) ∈ [0, α/L] to 1e-14.
/// Returns (u/L, v/L).
pub fn elastica_tip(alpha: f64) -> (f64, f64) {
    let steps = 4000;
    // Nondimensional: s ∈ [0, 1], θ'' = −α cos θ.
    let integrate = |kappa0: f64| -> (f64, f64, f64) {
        let h = 1.0 / steps as f64;
        let (mut theta, mut kappa, mut x, mut y) = (0.0f64, kappa0, 0.0f64, 0.0f64);
        let f = |theta: f64, kappa: f64| (kappa, -alpha * theta.cos(), theta.cos(), theta.sin());
        for _ in 0..steps {
            let k1 = f(theta, kappa);
            let k2 = f(theta + 0.5 * h * k1.0, kappa + 0.5 * h * k1.1);
            let k3 = f(theta + 0.5 * h * k2.0, kappa + 0.5 * h * k2.1);
            let k4 = f(theta + h * k3.0, kappa + h * k3.1);
            theta += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            kappa += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            x += h / 6.0 * (k1.2 + 2.0 * k2.2 + 2.0 * k3.2 + k4.2);
            y += h / 6.0 * (k1.3 + 2.0 * k2.3 + 2.0 * k3.3 + k4.3);
        }
        (kappa, x, y)
    };
    let (mut lo, mut hi) = (0.0, alpha);
    // θ'(1) < 0 at κ0 = 0; find the first sign change scanning upwards (the fundamental branch).
    let n_scan = 200;
    for i in 1..=n_scan {
        let k = alpha * i as f64 / n_scan as f64;
        if integrate(k).0 > 0.0 {
            hi = k;
            lo = alpha * (i - 1) as f64 / n_scan as f64;
            break;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if integrate(mid).0 > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo < 1e-14 {
            break;
        }
    }
    let (_, x, y) = integrate(0.5 * (lo + hi));
    (1.0 - x, y)
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

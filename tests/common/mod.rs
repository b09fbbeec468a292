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
    // Nondimensional: s ∈ [0, 1], θ'' = −α cos θ.
    let integrate = |kappa0: f64| rod_rk4(1.0, kappa0, |theta| -alpha * theta.cos());
    // θ'(1) < 0 at κ0 = 0; the first sign change scanning upwards is the fundamental branch.
    let (_, x, y) = integrate(shoot(0.0, alpha, 200, |k| integrate(k).0));
    (1.0 - x, y)
}

/// RK4 (4000 steps) of a planar rod from the clamp (θ = 0 at the origin along +x) over length `l`, with
/// θ'(0) = `kappa0` and θ'' = `accel`(θ): returns (θ'(l), x(l), y(l)).
fn rod_rk4(l: f64, kappa0: f64, accel: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let steps = 4000;
    let h = l / steps as f64;
    let (mut theta, mut kappa, mut x, mut y) = (0.0f64, kappa0, 0.0f64, 0.0f64);
    let f = |theta: f64, kappa: f64| (kappa, accel(theta), theta.cos(), theta.sin());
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
}

/// The first root of `miss` scanning [lo, hi] upwards in `scan` steps (the first sign change), refined by
/// bisection to 1e-14 (200 halvings at most).
fn shoot(lo: f64, hi: f64, scan: usize, miss: impl Fn(f64) -> f64) -> f64 {
    let start = miss(lo).signum();
    let (mut a, mut b) = (lo, hi);
    for i in 1..=scan {
        let k = lo + (hi - lo) * i as f64 / scan as f64;
        if miss(k).signum() != start {
            b = k;
            a = lo + (hi - lo) * (i - 1) as f64 / scan as f64;
            break;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if miss(mid).signum() == start {
            a = mid;
        } else {
            b = mid;
        }
        if b - a < 1e-14 {
            break;
        }
    }
    0.5 * (a + b)
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ---------------------------------------------------------------------------------------------------------------
// Laminates: transformed-section beam theory and classical laminate theory (CLT), the oracles of tests/laminates.rs.
// ---------------------------------------------------------------------------------------------------------------

/// Bending stiffness E I of a layered section about its neutral axis by the transformed-section method (Gere &
/// Timoshenko, *Mechanics of Materials*, §6.2 composite beams): layers (thickness, E) bottom to top, width b;
/// neutral axis ȳ = Σ E_k A_k y_k / Σ E_k A_k, E I = Σ E_k (I_k + A_k (y_k − ȳ)²). Returns (E I, ȳ measured from the
/// bottom face).
pub fn transformed_section_ei(layers: &[(f64, f64)], width: f64) -> (f64, f64) {
    let mut y = 0.0;
    let mut parts = Vec::new();
    for &(h, e) in layers {
        parts.push((h, e, y + 0.5 * h));
        y += h;
    }
    let ea: f64 = parts.iter().map(|&(h, e, _)| e * h * width).sum();
    let ybar = parts.iter().map(|&(h, e, yc)| e * h * width * yc).sum::<f64>() / ea;
    let ei = parts.iter().map(|&(h, e, yc)| e * (width * h.powi(3) / 12.0 + width * h * (yc - ybar).powi(2))).sum();
    (ei, ybar)
}

/// Reduced (plane-stress, σ_3 = 0) stiffness Q of an orthotropic lamina in its material axes, Voigt [1, 2, 12]
/// (Jones, *Mechanics of Composite Materials*, 2nd ed., eq. 2.63; Reddy, *Mechanics of Laminated Composite Plates
/// and Shells*, eq. 3.3.9): Q11 = E1/(1 − ν12ν21), Q12 = ν12E2/(1 − ν12ν21), Q22 = E2/(1 − ν12ν21), Q66 = G12.
pub fn clt_q(e1: f64, e2: f64, nu12: f64, g12: f64) -> [[f64; 3]; 3] {
    let nu21 = nu12 * e2 / e1;
    let d = 1.0 - nu12 * nu21;
    [[e1 / d, nu12 * e2 / d, 0.0], [nu12 * e2 / d, e2 / d, 0.0], [0.0, 0.0, g12]]
}

/// Transformed reduced stiffness Q̄(θ) of a lamina whose fibre is at θ (degrees) from the laminate x axis (Jones
/// eq. 2.84; Reddy eq. 3.3.24), Voigt [x, y, xy] of the laminate plane.
pub fn clt_qbar(q: &[[f64; 3]; 3], theta_deg: f64) -> [[f64; 3]; 3] {
    let (s, c) = theta_deg.to_radians().sin_cos();
    let (q11, q12, q22, q66) = (q[0][0], q[0][1], q[1][1], q[2][2]);
    let (c2, s2) = (c * c, s * s);
    let b11 = q11 * c2 * c2 + 2.0 * (q12 + 2.0 * q66) * s2 * c2 + q22 * s2 * s2;
    let b12 = (q11 + q22 - 4.0 * q66) * s2 * c2 + q12 * (s2 * s2 + c2 * c2);
    let b22 = q11 * s2 * s2 + 2.0 * (q12 + 2.0 * q66) * s2 * c2 + q22 * c2 * c2;
    let b16 = (q11 - q12 - 2.0 * q66) * s * c2 * c + (q12 - q22 + 2.0 * q66) * s2 * s * c;
    let b26 = (q11 - q12 - 2.0 * q66) * s2 * s * c + (q12 - q22 + 2.0 * q66) * s * c2 * c;
    let b66 = (q11 + q22 - 2.0 * q12 - 2.0 * q66) * s2 * c2 + q66 * (s2 * s2 + c2 * c2);
    [[b11, b12, b16], [b12, b22, b26], [b16, b26, b66]]
}

/// A 3×3 matrix (Voigt [x, y, xy] stiffnesses).
pub type Mat3 = [[f64; 3]; 3];

/// CLT extensional, coupling and bending stiffnesses (per unit width) of plies (thickness, Q̄) bottom to top,
/// z measured from the mid-plane (Jones eq. 4.28; Reddy eq. 3.3.17): A = Σ Q̄ (z_k − z_{k−1}),
/// B = ½ Σ Q̄ (z_k² − z_{k−1}²), D = ⅓ Σ Q̄ (z_k³ − z_{k−1}³).
pub fn clt_abd(plies: &[(f64, Mat3)]) -> (Mat3, Mat3, Mat3) {
    let total: f64 = plies.iter().map(|p| p.0).sum();
    let (mut a, mut b, mut d) = ([[0.0; 3]; 3], [[0.0; 3]; 3], [[0.0; 3]; 3]);
    let mut z0 = -0.5 * total;
    for (h, q) in plies {
        let z1 = z0 + h;
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += q[i][j] * (z1 - z0);
                b[i][j] += q[i][j] * (z1 * z1 - z0 * z0) / 2.0;
                d[i][j] += q[i][j] * (z1.powi(3) - z0.powi(3)) / 3.0;
            }
        }
        z0 = z1;
    }
    (a, b, d)
}

/// Narrow-beam CLT bending stiffness per unit width, 1/d11: with N = 0 and M_y = M_xy = 0 (free lateral edges), the
/// bending compliance is the lower-right block d of the inverse of the 6×6 [[A, B], [B, D]] (Reddy §4.2, laminated
/// beams; Jones §4.5). Equals 1/(D⁻¹)11 for a symmetric laminate.
pub fn clt_narrow_beam(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3], d: &[[f64; 3]; 3]) -> f64 {
    let m = nalgebra::Matrix6::<f64>::from_fn(|i, j| match (i < 3, j < 3) {
        (true, true) => a[i][j],
        (true, false) => b[i][j - 3],
        (false, true) => b[i - 3][j],
        (false, false) => d[i - 3][j - 3],
    });
    let inv = m.try_inverse().expect("ABD is invertible");
    1.0 / inv[(3, 3)]
}

/// Moduli of one ply of a planar beam (beam axes: x along the beam, y the stacking direction = the ply's material
/// axis 3, z the width; the fibre turns in the x–z plane by θ). Returns (E_x(θ), C11):
/// - E_x(θ) = 1/S̄11, the off-axis modulus of the ply plane (Jones eq. 2.97):
///   1/E_x = cos⁴θ/E1 + (1/G12 − 2ν12/E1) sin²θ cos²θ + sin⁴θ/E2 — the axial modulus of a ply under σ_xx alone
///   (σ_yy = σ_zz = τ_xz = τ_yz = 0);
/// - C11 = 1/(S_xx − S_xy²/S_yy) with S_xy = −(ν13/E1) cos²θ − (ν23/E2) sin²θ and S_yy = 1/E3: the axial modulus with
///   the thickness strain ε_yy held (σ_zz = τ_xz = τ_yz = 0 still), which is what a Beam2D12 element sees in bending
///   (its ε_yy is constant through the thickness: Poisson locking). Equal to E_x when ν13 = ν23 = 0.
pub fn ply_beam_moduli(e: [f64; 3], nu: [f64; 3], g: [f64; 3], theta_deg: f64) -> (f64, f64) {
    let (s, c) = theta_deg.to_radians().sin_cos();
    let (c2, s2) = (c * c, s * s);
    let sxx = c2 * c2 / e[0] + (1.0 / g[0] - 2.0 * nu[0] / e[0]) * s2 * c2 + s2 * s2 / e[1];
    let sxy = -nu[1] / e[0] * c2 - nu[2] / e[1] * s2;
    let syy = 1.0 / e[2];
    (1.0 / sxx, 1.0 / (sxx - sxy * sxy / syy))
}

// ---------------------------------------------------------------------------------------------------------------
// Spatial beams: Saint-Venant torsion, the oracle of tests/beam3d_validation.rs.
// ---------------------------------------------------------------------------------------------------------------

/// Saint-Venant torsion constant J of a solid a × b rectangle (any order of the sides), from the series of
/// Timoshenko & Goodier, *Theory of Elasticity* (3rd ed., §109): with a ≥ b,
/// J = a b³ [1/3 − (64/π⁵)(b/a) Σ_{n = 1, 3, 5, …} tanh(nπa/2b)/n⁵] (β = J/(a b³) = 0.1406 for a square,
/// 0.2287 at a/b = 2, → 1/3 for a thin strip; Roark's table agrees to the digits it gives). 200 odd terms.
pub fn rectangle_torsion_constant(a: f64, b: f64) -> f64 {
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    let pi = std::f64::consts::PI;
    let sum: f64 = (0..200)
        .map(|k| {
            let n = (2 * k + 1) as f64;
            (n * pi * a / (2.0 * b)).tanh() / n.powi(5)
        })
        .sum();
    a * b.powi(3) * (1.0 / 3.0 - 64.0 / pi.powi(5) * (b / a) * sum)
}

// ---------------------------------------------------------------------------------------------------------------
// Plates: Kirchhoff plate theory, the oracles of tests/plate_validation.rs.
// ---------------------------------------------------------------------------------------------------------------

/// Flexural rigidity of an isotropic plate D = E t³ / (12 (1 − ν²)) (Timoshenko & Woinowsky-Krieger, *Theory of
/// Plates and Shells*, 2nd ed., §2 eq. 3).
pub fn plate_rigidity(e: f64, t: f64, nu: f64) -> f64 {
    e * t.powi(3) / (12.0 * (1.0 - nu * nu))
}

/// Navier solution for a simply supported a × b plate under a uniform load q (Timoshenko & Woinowsky-Krieger
/// §28, eq. 131): w(x, y) = 16 q / (π⁶ D) Σ_{m, n odd} sin(mπx/a) sin(nπy/b) / (m n (m²/a² + n²/b²)²), summed
/// over m, n ≤ 2·terms − 1 (the terms fall as 1/(m n (m² + n²)²): 200 odd terms each way converge to ~1e-10).
/// For the centre of a square plate w = 0.00406235 q a⁴ / D (their Table 8).
pub fn navier_uniform_load(q: f64, a: f64, b: f64, d: f64, x: f64, y: f64, terms: usize) -> f64 {
    let pi = std::f64::consts::PI;
    let mut sum = 0.0;
    for i in 0..terms {
        let m = (2 * i + 1) as f64;
        for j in 0..terms {
            let n = (2 * j + 1) as f64;
            let k = m * m / (a * a) + n * n / (b * b);
            sum += (m * pi * x / a).sin() * (n * pi * y / b).sin() / (m * n * k * k);
        }
    }
    16.0 * q / (pi.powi(6) * d) * sum
}

// ---------------------------------------------------------------------------------------------------------------
// Curved beams: Castigliano's theorem for a thin circular arc, the oracle of tests/curved_validation.rs.
// ---------------------------------------------------------------------------------------------------------------

/// Tip displacement [δx, δy] of a circular-arc cantilever by Castigliano's second theorem for a thin curved bar
/// (Timoshenko, *Strength of Materials*, Part I, "Deflection of curved bars"; Roark's *Formulas for Stress and
/// Strain*, ch. 9, curved beams): the arc of radius R starts at the origin along +x (clamped), bends towards +y
/// (centre (0, R)) through the opening angle φ, and carries the tip force F = (Fx, Fy). At the section θ the
/// free part gives M = R(sin φ − sin θ) Fy − R(cos θ − cos φ) Fx, N = F·t, V = F·n with t = (cos θ, sin θ),
/// n = (−sin θ, cos θ), and δᵢ = ∂U*/∂Fᵢ with U* = ∫ (M²/2EI + N²/2EA + V²/2κGA) R dθ — bending, axial and
/// shear flexibility, without the curved-bar M–N coupling and the Winkler correction (both relative O((h/R)²)).
/// Integrated by composite Simpson with 2000 intervals (the integrand is a trigonometric polynomial: error
/// ~1e-13 relative).
pub fn curved_cantilever_tip(r: f64, phi: f64, ei: f64, ea: f64, kga: f64, f: [f64; 2]) -> [f64; 2] {
    let n = 2000;
    let h = phi / n as f64;
    let mut d = [0.0; 2];
    for i in 0..=n {
        let th = i as f64 * h;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (dx, dy) = (r * (phi.sin() - th.sin()), r * (th.cos() - phi.cos()));
        let (t, nn) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
        let m = dx * f[1] - dy * f[0];
        let axial = f[0] * t[0] + f[1] * t[1];
        let shear = f[0] * nn[0] + f[1] * nn[1];
        let dm = [-dy, dx];
        for c in 0..2 {
            d[c] += w * (m * dm[c] / ei + axial * t[c] / ea + shear * nn[c] / kga) * r;
        }
    }
    [d[0] * h / 3.0, d[1] * h / 3.0]
}

/// Tip position (x, y) of an inextensible, unshearable planar rod (Kirchhoff–Euler elastica) with natural
/// curvature κ0 (κ0 = 0: the straight elastica), clamped at the origin along +x, length L, under a tip force
/// F = (Fx, Fy) of fixed direction (Frisch-Fay, *Flexible Bars*, 1962, initially curved bars; Antman, *Nonlinear
/// Problems of Elasticity*, §4.1). With M = EI(θ' − κ0) = (r_tip − r) × F: θ'' = (Fx sin θ − Fy cos θ)/EI,
/// θ(0) = 0, θ'(L) = κ0 (free end). Shooting on θ'(0): RK4 with 4000 steps, the first sign change of
/// θ'(L) − κ0 scanning θ'(0) upwards from κ0 − 20/L, then bisection to 1e-14.
pub fn curved_elastica_tip(l: f64, kappa0: f64, ei: f64, f: [f64; 2]) -> (f64, f64) {
    let integrate = |k0: f64| rod_rk4(l, k0, |th| (f[0] * th.sin() - f[1] * th.cos()) / ei);
    let k0 = shoot(kappa0 - 20.0 / l, kappa0 + 20.0 / l, 4000, |k| integrate(k).0 - kappa0);
    let (_, x, y) = integrate(k0);
    (x, y)
}

/// How the layers of a laminated body form it: the `[body]` connection, continuity, layer_elements and
/// layer_supports, applied to a [`Problem`](laminate_ancf::Problem) by [`Route::apply`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Route {
    pub connection: laminate_ancf::Connection,
    pub continuity: laminate_ancf::Continuity,
    pub layer_elements: laminate_ancf::LayerElements,
    pub layer_supports: Option<laminate_ancf::SupportLayers>,
}

impl Route {
    /// `connection`, `continuity` and `layer_elements`, default layer supports.
    pub const fn new(
        connection: laminate_ancf::Connection,
        continuity: laminate_ancf::Continuity,
        layer_elements: laminate_ancf::LayerElements,
    ) -> Self {
        Route { connection, continuity, layer_elements, layer_supports: None }
    }

    /// This route with `layer_supports`.
    pub fn layer_supports(self, layer_supports: laminate_ancf::SupportLayers) -> Self {
        Route { layer_supports: Some(layer_supports), ..self }
    }

    /// `problem` with this route's body settings (replacing any set before).
    pub fn apply(self, problem: laminate_ancf::Problem) -> laminate_ancf::Problem {
        let mut problem =
            problem.connection(self.connection).continuity(self.continuity).layer_elements(self.layer_elements);
        problem.body.layer_supports = self.layer_supports;
        problem
    }
}

/// The scene defaults: type 1, C1, layer elements auto (combined for type 1), default layer supports.
pub const DEFAULT: Route =
    Route::new(laminate_ancf::Connection::Type1, laminate_ancf::Continuity::C1, laminate_ancf::LayerElements::Auto);
/// Type 1, C1, separate layer elements tied by constraint rows.
pub const SEPARATE_C1: Route =
    Route::new(laminate_ancf::Connection::Type1, laminate_ancf::Continuity::C1, laminate_ancf::LayerElements::Separate);
/// Type 1, C1, the multi-layer element.
pub const COMBINED: Route =
    Route::new(laminate_ancf::Connection::Type1, laminate_ancf::Continuity::C1, laminate_ancf::LayerElements::Combined);
/// Type 1, C0 (beam2d: the C0 column kernel; 3D: separate layer elements).
pub const TYPE1_C0: Route =
    Route::new(laminate_ancf::Connection::Type1, laminate_ancf::Continuity::C0, laminate_ancf::LayerElements::Auto);
/// Type 1, C0, separate layer elements.
pub const SEPARATE_C0: Route =
    Route::new(laminate_ancf::Connection::Type1, laminate_ancf::Continuity::C0, laminate_ancf::LayerElements::Separate);
/// Type 2, C1.
pub const TYPE2_C1: Route =
    Route::new(laminate_ancf::Connection::Type2, laminate_ancf::Continuity::C1, laminate_ancf::LayerElements::Auto);
/// Type 2, C0.
pub const TYPE2_C0: Route =
    Route::new(laminate_ancf::Connection::Type2, laminate_ancf::Continuity::C0, laminate_ancf::LayerElements::Auto);
/// Every layout of a laminated beam without C0 column kernels, named: connection type 1 (the combined element,
/// separate layer elements tied C1, C0 — which runs separate layers) and type 2 (C1, C0).
pub const BEAM_LAYOUTS: [(&str, Route); 5] = [
    ("type1 C1 combined", COMBINED),
    ("type1 C1 separate", SEPARATE_C1),
    ("type1 C0", TYPE1_C0),
    ("type2 C1", TYPE2_C1),
    ("type2 C0", TYPE2_C0),
];

/// A mesh convergence study: `at(n)` solves on `n` elements and returns (value, free coordinates); for each of
/// `counts`, (n, free coordinates, relative error against the value at `converged` elements).
pub fn convergence(at: impl Fn(usize) -> (f64, usize), counts: &[usize], converged: usize) -> Vec<(usize, usize, f64)> {
    let (reference, _) = at(converged);
    counts
        .iter()
        .map(|&n| {
            let (value, coordinates) = at(n);
            (n, coordinates, rel(value, reference))
        })
        .collect()
}

/// The observed order of convergence between two entries of [`convergence`]: log(e_a/e_b) / log(n_b/n_a).
pub fn convergence_order(a: (usize, usize, f64), b: (usize, usize, f64)) -> f64 {
    (a.2 / b.2).log2() / (b.0 as f64 / a.0 as f64).log2()
}

//! Layer materials and the constants kernels take from them.
//!
//! Kernels never see a material struct: they take plain numbers in their parameter vector (for isotropic SVK,
//! the planar Lamé pair (λ̄, μ) per layer; for anisotropic SVK the upper triangle of a Voigt stiffness,
//! [`voigt_upper`]). This module is where user-facing constants (E, ν, ρ, plane stress/strain, ply moduli and
//! fibre angle) become those numbers.
//!
//! Orthotropic plies: [`OrthotropicPly::element_stiffness`] gives the 3D stiffness in element axes for a fibre
//! angle, [`planar_stiffness`] reduces it to a Beam2D plane (stress or strain), [`voigt_upper`] makes kernel
//! parameters. Isotropic layers enter the same route through [`IsotropicSvk::stiffness_3d`].
//!
//! Voigt order: 3D [11, 22, 33, 23, 13, 12], planar [11, 22, 12], engineering shear strains (2E_ij) throughout.
//!
//! The decoupled hyperelastic laws (Neo-Hookean, Mooney–Rivlin) live in [`hyperelastic`]: their stress and
//! tangent are functions of the strain, evaluated per point by the generic continuum kernel.

pub mod hyperelastic;

pub use hyperelastic::{Hyperelastic, LawPart, Response};

/// How a planar (2D) element treats the out-of-plane direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Plane {
    /// σ33 = 0 (thin in z, e.g. a beam of small width): λ is condensed to λ* = 2λμ/(λ + 2μ) = Eν/(1 − ν²).
    Stress,
    /// ε33 = 0 (long in z): the 3D λ is used as is.
    Strain,
}

/// Isotropic St. Venant–Kirchhoff material, S = λ tr(E) I + 2μ E.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsotropicSvk {
    /// Young's modulus E (> 0).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (−1 < ν < 1/2; plane stress tolerates ν → 1/2, plane strain does not).
    pub poisson_ratio: f64,
    /// Mass density ρ per reference volume (for the mass matrix and gravity).
    pub density: f64,
    /// Planar assumption, used by planar elements only.
    pub plane: Plane,
}

impl IsotropicSvk {
    /// 3D Lamé constants (λ, μ): λ = Eν/((1 + ν)(1 − 2ν)), μ = E/(2(1 + ν)).
    pub fn lame(&self) -> (f64, f64) {
        let (e, nu) = (self.youngs_modulus, self.poisson_ratio);
        (e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)))
    }

    /// Lamé pair a planar kernel takes: (λ*, μ) for plane stress with λ* = Eν/(1 − ν²) (written without going
    /// through λ, so it stays finite at ν = 1/2), (λ, μ) for plane strain.
    pub fn planar_lame(&self) -> (f64, f64) {
        let (e, nu) = (self.youngs_modulus, self.poisson_ratio);
        let mu = e / (2.0 * (1.0 + nu));
        match self.plane {
            Plane::Stress => (e * nu / (1.0 - nu * nu), mu),
            Plane::Strain => (self.lame().0, mu),
        }
    }

    /// Planar stiffness in Voigt form, S_v = C E_v with E_v = (E11, E22, 2E12) and S_v = (S11, S22, S12):
    /// C = [[λ̄ + 2μ, λ̄, 0], [λ̄, λ̄ + 2μ, 0], [0, 0, μ]] with λ̄ from [`planar_lame`](Self::planar_lame).
    pub fn planar_voigt_stiffness(&self) -> [[f64; 3]; 3] {
        let (l, m) = self.planar_lame();
        [[l + 2.0 * m, l, 0.0], [l, l + 2.0 * m, 0.0], [0.0, 0.0, m]]
    }

    /// 3D stiffness in Voigt form (order [11, 22, 33, 23, 13, 12], engineering shear strains), so isotropic
    /// layers can enter anisotropic kernels: λ + 2μ on the normal diagonal, λ off it, μ on the shear diagonal.
    /// Uses the 3D λ (the `plane` field is ignored; [`planar_stiffness`] applies the planar assumption), so it is
    /// infinite at ν = 1/2.
    pub fn stiffness_3d(&self) -> [[f64; 6]; 6] {
        let (l, m) = self.lame();
        let mut c = [[0.0; 6]; 6];
        for i in 0..3 {
            c[i][..3].fill(l);
            c[i][i] = l + 2.0 * m;
            c[i + 3][i + 3] = m;
        }
        c
    }
}

/// Orthotropic St. Venant–Kirchhoff ply, S = C : E with C the orthotropic stiffness in the ply's material axes
/// (1 = fibre, 2 = in-plane transverse, 3 = ply normal). Voigt order throughout this module:
/// [11, 22, 33, 23, 13, 12] with engineering shear strains (γ23 = 2E23 …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrthotropicPly {
    /// Young's moduli [E1, E2, E3] (> 0).
    pub youngs_modulus: [f64; 3],
    /// Major Poisson's ratios [ν12, ν13, ν23] (ν_ij = −ε_j/ε_i under uniaxial σ_i; ν_ji = ν_ij E_j/E_i).
    pub poisson_ratio: [f64; 3],
    /// Shear moduli [G12, G13, G23] (> 0).
    pub shear_modulus: [f64; 3],
    /// Mass density ρ per reference volume (≥ 0).
    pub density: f64,
}

impl OrthotropicPly {
    /// Checks that the ply is a stable material: finite values, positive moduli, density ≥ 0, and a positive
    /// definite compliance, i.e. ν12² < E1/E2, ν13² < E1/E3, ν23² < E2/E3 and
    /// Δ = 1 − ν12ν21 − ν13ν31 − ν23ν32 − 2ν21ν32ν13 > 0 (Jones, Mechanics of Composite Materials, §2.4.2).
    /// The message names the first condition that fails.
    pub fn check(&self) -> Result<(), String> {
        let [e1, e2, e3] = self.youngs_modulus;
        let [n12, n13, n23] = self.poisson_ratio;
        for (name, v) in [("E1", e1), ("E2", e2), ("E3", e3)].into_iter().chain([
            ("G12", self.shear_modulus[0]),
            ("G13", self.shear_modulus[1]),
            ("G23", self.shear_modulus[2]),
        ]) {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("orthotropic ply: {name} = {v} must be a positive finite modulus"));
            }
        }
        for (name, v) in [("nu12", n12), ("nu13", n13), ("nu23", n23)] {
            if !v.is_finite() {
                return Err(format!("orthotropic ply: {name} = {v} must be finite"));
            }
        }
        if !(self.density.is_finite() && self.density >= 0.0) {
            return Err(format!("orthotropic ply: density = {} must be finite and >= 0", self.density));
        }
        for (name, nu, ei, ej, ni, nj) in
            [("nu12", n12, e1, e2, "E1", "E2"), ("nu13", n13, e1, e3, "E1", "E3"), ("nu23", n23, e2, e3, "E2", "E3")]
        {
            if nu * nu >= ei / ej {
                return Err(format!(
                    "orthotropic ply: compliance not positive definite: {name}^2 = {} must be < {ni}/{nj} = {}",
                    nu * nu,
                    ei / ej
                ));
            }
        }
        let (n21, n31, n32) = (n12 * e2 / e1, n13 * e3 / e1, n23 * e3 / e2);
        let delta = 1.0 - n12 * n21 - n13 * n31 - n23 * n32 - 2.0 * n21 * n32 * n13;
        if delta <= 0.0 {
            return Err(format!(
                "orthotropic ply: compliance not positive definite: \
                 1 - nu12 nu21 - nu13 nu31 - nu23 nu32 - 2 nu21 nu32 nu13 = {delta} must be > 0"
            ));
        }
        Ok(())
    }

    /// Compliance S in material axes 1, 2, 3 (ε = S σ, Voigt [11, 22, 33, 23, 13, 12], engineering shears):
    /// S11 = 1/E1, S12 = −ν12/E1, S13 = −ν13/E1, S22 = 1/E2, S23 = −ν23/E2, S33 = 1/E3,
    /// S44 = 1/G23, S55 = 1/G13, S66 = 1/G12.
    pub fn compliance(&self) -> [[f64; 6]; 6] {
        let [e1, e2, e3] = self.youngs_modulus;
        let [n12, n13, n23] = self.poisson_ratio;
        let [g12, g13, g23] = self.shear_modulus;
        let mut s = [[0.0; 6]; 6];
        s[0][0] = 1.0 / e1;
        s[1][1] = 1.0 / e2;
        s[2][2] = 1.0 / e3;
        s[0][1] = -n12 / e1;
        s[1][0] = s[0][1];
        s[0][2] = -n13 / e1;
        s[2][0] = s[0][2];
        s[1][2] = -n23 / e2;
        s[2][1] = s[1][2];
        s[3][3] = 1.0 / g23;
        s[4][4] = 1.0 / g13;
        s[5][5] = 1.0 / g12;
        s
    }

    /// Stiffness C = S⁻¹ in material axes (same Voigt order). All entries are NaN if the compliance is singular;
    /// call [`check`](Self::check) first on user input.
    pub fn stiffness(&self) -> [[f64; 6]; 6] {
        invert(&self.compliance()).unwrap_or([[f64::NAN; 6]; 6])
    }

    /// Stiffness in element axes (x, y, z) = (0, 1, 2) for a ply whose normal (material axis 3) is element axis
    /// `normal` (1 = y for beams, 2 = z for plates) and whose fibre (axis 1) lies in the layer plane at
    /// `angle_deg` degrees from the reference direction d = x (d = y when `normal` = 0), turned right-handedly
    /// about the normal n: fibre m1 = cos θ d + sin θ (n × d), m2 = n × m1, m3 = n. So for plates (n = z) a
    /// positive angle turns the fibre from x towards +y; for beams (n = y) from x towards −z (since y × x = −z).
    /// `normal` > 2 is read as 2.
    pub fn element_stiffness(&self, normal: usize, angle_deg: f64) -> [[f64; 6]; 6] {
        rotate_stiffness(&self.stiffness(), &ply_axes(normal, angle_deg))
    }
}

/// Columns of the returned matrix are the ply's material axes m1, m2, m3 in element components (see
/// [`OrthotropicPly::element_stiffness`]): `r[i][a]` = e_i · m_a.
pub fn ply_axes(normal: usize, angle_deg: f64) -> [[f64; 3]; 3] {
    let n_axis = normal.min(2);
    let mut n = [0.0; 3];
    n[n_axis] = 1.0;
    let mut d = [0.0; 3];
    d[if n_axis == 0 { 1 } else { 0 }] = 1.0;
    let nd = cross(&n, &d);
    let (s, c) = angle_deg.to_radians().sin_cos();
    let m1 = [c * d[0] + s * nd[0], c * d[1] + s * nd[1], c * d[2] + s * nd[2]];
    let m2 = cross(&n, &m1);
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        r[i] = [m1[i], m2[i], n[i]];
    }
    r
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Index pairs of the 3D Voigt entries [11, 22, 33, 23, 13, 12] (0-based axes).
const VOIGT_PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];

/// Rotation of a Voigt stiffness (Bond 1943): C' = M C Mᵀ.
///
/// Conventions: Voigt order [11, 22, 33, 23, 13, 12] with engineering shear strains (the order of this module
/// and of the kernels). `r` maps components in the frame of `c` (the "old" frame, e.g. material axes) to
/// components in the new frame (e.g. element axes): v_new = R v_old, i.e. the columns of R are the old base
/// vectors written in the new frame (`r[i][a]` = e_i · m_a). Tensors transform as σ' = R σ Rᵀ, ε' = R ε Rᵀ;
/// M is the Voigt form of σ ↦ R σ Rᵀ (σ'_v = M σ_v), and the strain map is M⁻ᵀ, so ε'ᵀC'ε' = εᵀCε.
/// `r` must be orthogonal (for a general matrix this is the push-forward of the stress form, not a rotation).
pub fn rotate_stiffness(c: &[[f64; 6]; 6], r: &[[f64; 3]; 3]) -> [[f64; 6]; 6] {
    let mut m = [[0.0; 6]; 6];
    for (row, &(i, j)) in m.iter_mut().zip(&VOIGT_PAIRS) {
        for (mij, &(k, l)) in row.iter_mut().zip(&VOIGT_PAIRS) {
            // σ'_ij = Σ_kl R_ik R_jl σ_kl, with σ_kl = σ_lk grouped into one Voigt entry when k ≠ l.
            *mij = if k == l { r[i][k] * r[j][k] } else { r[i][k] * r[j][l] + r[i][l] * r[j][k] };
        }
    }
    let mut mc = [[0.0; 6]; 6];
    for a in 0..6 {
        for b in 0..6 {
            mc[a][b] = (0..6).map(|k| m[a][k] * c[k][b]).sum();
        }
    }
    let mut out = [[0.0; 6]; 6];
    for a in 0..6 {
        for b in 0..6 {
            out[a][b] = (0..6).map(|k| mc[a][k] * m[b][k]).sum();
        }
    }
    out
}

/// Voigt indices (in the 3D order) of the planar entries [11, 22, 12].
const PLANAR: [usize; 3] = [0, 1, 5];

/// Beam2D (x–y plane) reduction of a 3D element-axes stiffness to Voigt [E11, E22, 2E12] (stresses
/// [S11, S22, S12]): `Plane::Stress` condenses σ33 = σ23 = σ13 = 0 (inverts the (11, 22, 12) block of the
/// compliance C⁻¹), `Plane::Strain` keeps the (11, 22, 12) rows and columns of C (ε33 = γ23 = γ13 = 0).
/// Entries are NaN if a needed inverse does not exist.
pub fn planar_stiffness(c: &[[f64; 6]; 6], plane: Plane) -> [[f64; 3]; 3] {
    let pick = |m: &[[f64; 6]; 6]| {
        let mut out = [[0.0; 3]; 3];
        for (a, &i) in PLANAR.iter().enumerate() {
            for (b, &j) in PLANAR.iter().enumerate() {
                out[a][b] = m[i][j];
            }
        }
        out
    };
    match plane {
        Plane::Strain => pick(c),
        Plane::Stress => invert(c).and_then(|s| invert(&pick(&s))).unwrap_or([[f64::NAN; 3]; 3]),
    }
}

/// Upper triangle, row-major, of a symmetric Voigt matrix: the kernels' anisotropic material parameters
/// (N = 3: [C11, C12, C16, C22, C26, C66] in planar Voigt [E11, E22, 2E12]; N = 6: 21 entries).
pub fn voigt_upper<const N: usize>(c: &[[f64; N]; N]) -> Vec<f64> {
    let mut v = Vec::with_capacity(N * (N + 1) / 2);
    for (i, row) in c.iter().enumerate() {
        v.extend_from_slice(&row[i..]);
    }
    v
}

/// Poisson-locking split of a Voigt stiffness C (3D [11, 22, 33, 23, 13, 12], or planar [11, 22, 12]):
/// D0 = diag(1/S_11, …) with S = C⁻¹ (for an isotropic material diag(E, E, E, G, G, G), the ν = 0 part of
/// Chrono's ANCF elements; planar plane stress diag(E, E, G), plane strain diag(E/(1 − ν²), E/(1 − ν²), G)),
/// returned as its diagonal, and Dv = C − diag(D0), so C = diag(D0) + Dv. D0 is integrated with the full rule,
/// Dv (the Poisson coupling) at reduced points. NaN if C is singular.
pub fn poisson_split<const N: usize>(c: &[[f64; N]; N]) -> ([f64; N], [[f64; N]; N]) {
    let s = invert(c).unwrap_or([[f64::NAN; N]; N]);
    let d0: [f64; N] = std::array::from_fn(|i| 1.0 / s[i][i]);
    let mut dv = *c;
    for (i, d) in d0.iter().enumerate() {
        dv[i][i] -= d;
    }
    (d0, dv)
}

/// Inverse of a small dense matrix (LU with partial pivoting), `None` if singular or non-finite.
fn invert<const N: usize>(a: &[[f64; N]; N]) -> Option<[[f64; N]; N]> {
    let m = nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| a[i][j]);
    let inv = m.try_inverse()?;
    if inv.iter().all(|v| v.is_finite()) {
        Some(std::array::from_fn(|i| std::array::from_fn(|j| inv[(i, j)])))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat(plane: Plane) -> IsotropicSvk {
        IsotropicSvk { youngs_modulus: 210e9, poisson_ratio: 0.3, density: 7850.0, plane }
    }

    #[test]
    fn lame_constants() {
        let (l, m) = mat(Plane::Strain).lame();
        assert!((m - 210e9 / 2.6).abs() < 1e-3);
        assert!((l - 210e9 * 0.3 / (1.3 * 0.4)).abs() < 1e-3);
        // E = μ(3λ + 2μ)/(λ + μ)
        assert!((m * (3.0 * l + 2.0 * m) / (l + m) - 210e9).abs() < 1e-3);
    }

    #[test]
    fn plane_stress_condensation() {
        let (l, m) = mat(Plane::Stress).lame();
        let (ls, ms) = mat(Plane::Stress).planar_lame();
        assert_eq!(ms, m);
        assert!((ls - 2.0 * l * m / (l + 2.0 * m)).abs() < 1e-6 * ls);
        // uniaxial plane stress modulus: (λ* + 2μ) − λ*²/(λ* + 2μ) = E
        let c = ls + 2.0 * ms;
        assert!((c - ls * ls / c - 210e9).abs() < 1e-6 * 210e9);
        let (lp, _) = mat(Plane::Strain).planar_lame();
        assert_eq!(lp, l);
        // ν = 1/2 stays finite in plane stress
        let inc = IsotropicSvk { poisson_ratio: 0.5, ..mat(Plane::Stress) };
        assert!(inc.planar_lame().0.is_finite());
    }

    /// Carbon/epoxy-like ply (T300/5208-ish, Pa).
    fn ply() -> OrthotropicPly {
        OrthotropicPly {
            youngs_modulus: [181e9, 10.3e9, 10.3e9],
            poisson_ratio: [0.28, 0.28, 0.45],
            shear_modulus: [7.17e9, 7.17e9, 3.55e9],
            density: 1600.0,
        }
    }

    fn max_abs6(c: &[[f64; 6]; 6]) -> f64 {
        c.iter().flatten().fold(0.0, |m, v| m.max(v.abs()))
    }

    fn assert_close6(a: &[[f64; 6]; 6], b: &[[f64; 6]; 6], tol: f64, what: &str) {
        let scale = max_abs6(a).max(max_abs6(b));
        for i in 0..6 {
            for j in 0..6 {
                assert!((a[i][j] - b[i][j]).abs() <= tol * scale, "{what}: [{i}][{j}] {} vs {}", a[i][j], b[i][j]);
            }
        }
    }

    /// Voigt strain (engineering shears) of a symmetric tensor, and back.
    fn to_voigt(t: &[[f64; 3]; 3]) -> [f64; 6] {
        [t[0][0], t[1][1], t[2][2], 2.0 * t[1][2], 2.0 * t[0][2], 2.0 * t[0][1]]
    }

    fn energy(c: &[[f64; 6]; 6], e: &[f64; 6]) -> f64 {
        (0..6).map(|i| (0..6).map(|j| e[i] * c[i][j] * e[j]).sum::<f64>()).sum::<f64>() * 0.5
    }

    /// R ε Rᵀ.
    fn push(r: &[[f64; 3]; 3], t: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| (0..3).map(|l| r[i][k] * t[k][l] * r[j][l]).sum::<f64>()).sum())
        })
    }

    /// A general rotation R = Rz(a) Ry(b) Rx(c).
    fn rotation(a: f64, b: f64, c: f64) -> [[f64; 3]; 3] {
        let (sa, ca) = a.sin_cos();
        let (sb, cb) = b.sin_cos();
        let (sc, cc) = c.sin_cos();
        let rz = [[ca, -sa, 0.0], [sa, ca, 0.0], [0.0, 0.0, 1.0]];
        let ry = [[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]];
        let rx = [[1.0, 0.0, 0.0], [0.0, cc, -sc], [0.0, sc, cc]];
        let mul = |x: &[[f64; 3]; 3], y: &[[f64; 3]; 3]| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| x[i][k] * y[k][j]).sum()))
        };
        mul(&mul(&rz, &ry), &rx)
    }

    #[test]
    fn compliance_and_stiffness_are_inverse_and_symmetric() {
        let (s, c) = (ply().compliance(), ply().stiffness());
        for i in 0..6 {
            for j in 0..6 {
                let sc: f64 = (0..6).map(|k| s[i][k] * c[k][j]).sum();
                assert!((sc - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12, "S C [{i}][{j}] = {sc}");
                assert!((c[i][j] - c[j][i]).abs() <= 1e-12 * c[0][0]);
            }
        }
        // reciprocity: S21 = −ν21/E2 = −ν12/E1
        assert_eq!(s[1][0], -0.28 / 181e9);
        assert!(ply().check().is_ok());
    }

    #[test]
    fn check_names_the_failing_condition() {
        // ν12² > E1/E2
        let mut p = OrthotropicPly { youngs_modulus: [10e9, 40e9, 10e9], poisson_ratio: [0.6, 0.2, 0.2], ..ply() };
        let err = p.check().unwrap_err();
        assert!(err.contains("nu12") && err.contains("E1/E2"), "{err}");
        p.poisson_ratio = [0.3, 0.2, 0.2];
        assert!(p.check().is_ok());
        // pairwise conditions pass but the determinant does not (isotropic-like ν = 0.6 in all pairs)
        let q = OrthotropicPly { youngs_modulus: [1e9; 3], poisson_ratio: [0.6; 3], shear_modulus: [1e9; 3], ..ply() };
        let err = q.check().unwrap_err();
        assert!(err.contains("2 nu21 nu32 nu13"), "{err}");
        for bad in [
            OrthotropicPly { youngs_modulus: [0.0, 1e9, 1e9], ..ply() },
            OrthotropicPly { shear_modulus: [1e9, -1e9, 1e9], ..ply() },
            OrthotropicPly { poisson_ratio: [f64::NAN, 0.2, 0.2], ..ply() },
            OrthotropicPly { density: -1.0, ..ply() },
        ] {
            assert!(bad.check().is_err());
        }
        let err = OrthotropicPly { shear_modulus: [1e9, -1e9, 1e9], ..ply() }.check().unwrap_err();
        assert!(err.contains("G13"), "{err}");
    }

    #[test]
    fn rotation_by_zero_is_identity() {
        for normal in [0, 1, 2] {
            let c = ply().element_stiffness(normal, 0.0);
            // material axes (1, 2, 3) = (d, n × d, n): for normal z that is (x, y, z) itself
            if normal == 2 {
                assert_close6(&c, &ply().stiffness(), 1e-15, "normal z, 0°");
            }
            // fibre along d: the modulus along x (beams, plates) or y (normal x) is the fibre one
            let axis = if normal == 0 { 1 } else { 0 };
            assert!((c[axis][axis] - ply().stiffness()[0][0]).abs() <= 1e-15 * c[axis][axis]);
        }
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert_close6(&rotate_stiffness(&ply().stiffness(), &id), &ply().stiffness(), 0.0, "R = I");
    }

    #[test]
    fn rotation_by_90_swaps_fibre_and_transverse_moduli() {
        let c0 = ply().stiffness();
        for normal in [1, 2] {
            let c = ply().element_stiffness(normal, 90.0);
            // the in-plane axis the fibre turns to: y for plates, z for beams
            let t = if normal == 2 { 1 } else { 2 };
            assert!((c[0][0] - c0[1][1]).abs() <= 1e-12 * c0[0][0]);
            assert!((c[t][t] - c0[0][0]).abs() <= 1e-12 * c0[0][0]);
            // compliance moduli: E_x = E2, E_t = E1
            let s = invert(&c).unwrap();
            assert!((1.0 / s[0][0] - 10.3e9).abs() < 1e-6 * 10.3e9);
            assert!((1.0 / s[t][t] - 181e9).abs() < 1e-6 * 181e9);
        }
    }

    #[test]
    fn rotation_by_180_is_invariant() {
        for normal in [0, 1, 2] {
            for th in [0.0, 17.0, 45.0, -63.0] {
                let a = ply().element_stiffness(normal, th);
                let b = ply().element_stiffness(normal, th + 180.0);
                assert_close6(&a, &b, 1e-14, "θ + 180°");
            }
        }
    }

    #[test]
    fn isotropic_stiffness_is_rotation_invariant() {
        let iso = mat(Plane::Strain).stiffness_3d();
        for (a, b, c) in [(0.3, -1.1, 2.0), (1.7, 0.4, -0.2), (std::f64::consts::FRAC_PI_2, 0.0, 0.0)] {
            assert_close6(&rotate_stiffness(&iso, &rotation(a, b, c)), &iso, 1e-14, "isotropic");
        }
        // an isotropic "ply" has the same stiffness
        let e = 210e9;
        let g = e / 2.6;
        let p = OrthotropicPly { youngs_modulus: [e; 3], poisson_ratio: [0.3; 3], shear_modulus: [g; 3], density: 1.0 };
        assert_close6(&p.stiffness(), &iso, 1e-12, "isotropic ply");
        assert_close6(&p.element_stiffness(1, 33.0), &iso, 1e-12, "rotated isotropic ply");
    }

    /// Energy is frame-independent: ε'ᵀ C' ε' = εᵀ C ε with ε' = R ε Rᵀ. This fixes the direction of `r`.
    #[test]
    fn rotation_preserves_energy_and_fixes_the_convention() {
        let c = ply().stiffness();
        let eps = [[0.01, -0.003, 0.002], [-0.003, 0.004, 0.005], [0.002, 0.005, -0.006]];
        for (a, b, g) in [(0.3, -1.1, 2.0), (1.7, 0.4, -0.2)] {
            let r = rotation(a, b, g);
            let u0 = energy(&c, &to_voigt(&eps));
            let u1 = energy(&rotate_stiffness(&c, &r), &to_voigt(&push(&r, &eps)));
            assert!((u0 - u1).abs() < 1e-12 * u0, "{u0} vs {u1}");
        }
        // element_stiffness: a unit stretch along the fibre direction stores ½ C11 (material), whatever θ.
        let th = 30f64.to_radians();
        for (normal, fibre) in
            [(2, [th.cos(), th.sin(), 0.0]), (1, [th.cos(), 0.0, -th.sin()]), (0, [0.0, th.cos(), th.sin()])]
        {
            let ce = ply().element_stiffness(normal, 30.0);
            let t: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| fibre[i] * fibre[j]));
            let u = energy(&ce, &to_voigt(&t));
            assert!((u - 0.5 * c[0][0]).abs() < 1e-12 * c[0][0], "normal {normal}: {u} vs {}", 0.5 * c[0][0]);
        }
    }

    /// 1/E_x(θ) = cos⁴θ/E1 + (1/G12 − 2ν12/E1) sin²θ cos²θ + sin⁴θ/E2 (Jones, eq. 2.97).
    #[test]
    fn off_axis_modulus_matches_jones() {
        let p = ply();
        let [e1, e2, _] = p.youngs_modulus;
        let (n12, g12) = (p.poisson_ratio[0], p.shear_modulus[0]);
        for th in [45.0f64, 30.0, -20.0, 75.0] {
            let (s, c) = th.to_radians().sin_cos();
            let inv_ex = c.powi(4) / e1 + (1.0 / g12 - 2.0 * n12 / e1) * s * s * c * c + s.powi(4) / e2;
            for normal in [1, 2] {
                let sx = invert(&p.element_stiffness(normal, th)).unwrap();
                assert!((1.0 / sx[0][0] - 1.0 / inv_ex).abs() < 1e-10 / inv_ex, "θ = {th}, normal {normal}");
            }
        }
        // the 45° value by hand: 1/E_x = (1/E1 + 1/E2 + 1/G12 − 2ν12/E1)/4
        let ex45 = 4.0 / (1.0 / e1 + 1.0 / e2 + 1.0 / g12 - 2.0 * n12 / e1);
        let planar = planar_stiffness(&p.element_stiffness(2, 45.0), Plane::Stress);
        let s = invert(&planar).unwrap();
        assert!((1.0 / s[0][0] - ex45).abs() < 1e-10 * ex45);
    }

    #[test]
    fn planar_reduction_of_isotropic_matches_planar_voigt() {
        for plane in [Plane::Stress, Plane::Strain] {
            let m = mat(plane);
            let a = planar_stiffness(&m.stiffness_3d(), plane);
            let b = m.planar_voigt_stiffness();
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (a[i][j] - b[i][j]).abs() <= 1e-12 * b[0][0],
                        "{plane:?} [{i}][{j}]: {} vs {}",
                        a[i][j],
                        b[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn planar_stress_of_a_ply_in_its_axes() {
        // fibre along x, normal y: plane stress in x–y gives the classical reduced stiffness in the (1, 3) plane
        let p = ply();
        let q = planar_stiffness(&p.element_stiffness(1, 0.0), Plane::Stress);
        let (e1, e3, n13) = (p.youngs_modulus[0], p.youngs_modulus[2], p.poisson_ratio[1]);
        let n31 = n13 * e3 / e1;
        let d = 1.0 - n13 * n31;
        assert!((q[0][0] - e1 / d).abs() < 1e-12 * e1);
        assert!((q[1][1] - e3 / d).abs() < 1e-12 * e1);
        assert!((q[0][1] - n13 * e3 / d).abs() < 1e-12 * e1);
        assert!((q[2][2] - p.shear_modulus[1]).abs() < 1e-12 * e1);
        assert_eq!((q[0][2], q[1][2]), (0.0, 0.0));
    }

    #[test]
    fn voigt_upper_is_row_major_upper_triangle() {
        let c = [[1.0, 2.0, 3.0], [2.0, 4.0, 5.0], [3.0, 5.0, 6.0]];
        assert_eq!(voigt_upper(&c), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(voigt_upper(&ply().stiffness()).len(), 21);
    }

    #[test]
    fn poisson_split_of_isotropic_is_chrono_split() {
        let m = mat(Plane::Strain);
        let (e, g) = (210e9, 210e9 / 2.6);
        let c = m.stiffness_3d();
        let (d0, dv) = poisson_split(&c);
        for i in 0..6 {
            let want = if i < 3 { e } else { g };
            assert!((d0[i] - want).abs() < 1e-10 * e, "D0[{i}] = {} vs {want}", d0[i]);
            for j in 0..6 {
                let sum = dv[i][j] + if i == j { d0[i] } else { 0.0 };
                assert!((sum - c[i][j]).abs() < 1e-10 * e);
            }
        }
        // ν = 0: nothing left for the Poisson part
        let (_, dv0) = poisson_split(&IsotropicSvk { poisson_ratio: 0.0, ..m }.stiffness_3d());
        assert!(max_abs6(&dv0) < 1e-12 * e);
        // orthotropic: D0 holds the axial moduli and shear moduli
        let (d0, _) = poisson_split(&ply().stiffness());
        assert!((d0[0] - 181e9).abs() < 1e-6 * 181e9 && (d0[3] - 3.55e9).abs() < 1e-6 * 3.55e9);
    }
}

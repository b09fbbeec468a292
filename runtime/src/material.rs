//! Layer materials and the constants kernels take from them.
//!
//! Kernels never see a material struct: they take plain numbers in their parameter vector (for isotropic SVK,
//! the planar Lamé pair (λ̄, μ) per layer). This module is where user-facing constants (E, ν, ρ, plane
//! stress/strain) become those numbers. An orthotropic ply (E1, E2, E3, ν12, ν13, ν23, G12, G13, G23, fibre angle)
//! is meant to sit next to [`IsotropicSvk`] as its own struct producing its own kernel parameters (a rotated
//! stiffness); [`IsotropicSvk::planar_voigt_stiffness`] is the common currency both can provide.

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
}

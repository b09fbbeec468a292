//! Decoupled compressible hyperelastic laws: Neo-Hookean and Mooney–Rivlin, in closed form.
//!
//! With C = FᵀF = I + 2E, J = √det C, I1 = tr C, I2 = ½(I1² − tr C²), a = J^(−2/3), b = J^(−4/3),
//! Ī1 = a I1, Ī2 = b I2, the strain energy per unit reference volume is
//!
//! Ψ = Ψ_iso + Ψ_vol,  Ψ_iso = c10 (Ī1 − 3) + c01 (Ī2 − 3),  Ψ_vol = (κ/2)(J − 1)²
//!
//! (Neo-Hookean: c10 = μ/2, c01 = 0). With ∂I1/∂C = I, ∂I2/∂C = H := I1 I − C, ∂J/∂C = ½ J C⁻¹ and
//! ∂C⁻¹/∂C = −𝕀_C⁻¹ (𝕀_C⁻¹,ijkl = ½(C⁻¹_ik C⁻¹_jl + C⁻¹_il C⁻¹_jk)), the second Piola–Kirchhoff stress
//! S = 2 ∂Ψ/∂C and the material tangent ℂ = ∂S/∂E = 2 ∂S/∂C are
//!
//! S_iso = 2c10 a (I − (I1/3) C⁻¹) + 2c01 b (H − (2/3) I2 C⁻¹),  S_vol = κ J (J − 1) C⁻¹,
//!
//! ℂ_c10 = 4c10 a [−⅓(I ⊗ C⁻¹ + C⁻¹ ⊗ I) + (I1/9) C⁻¹ ⊗ C⁻¹ + (I1/3) 𝕀_C⁻¹],
//! ℂ_c01 = 4c01 b [−⅔(H ⊗ C⁻¹ + C⁻¹ ⊗ H) + (4/9) I2 C⁻¹ ⊗ C⁻¹ + I ⊗ I − 𝕀 + ⅔ I2 𝕀_C⁻¹],
//! ℂ_vol = κ [J(2J − 1) C⁻¹ ⊗ C⁻¹ − 2J(J − 1) 𝕀_C⁻¹]
//!
//! (𝕀 the symmetric fourth-order identity). At E = 0 this is the linear-elastic tangent with shear modulus
//! μ = 2(c10 + c01) and bulk modulus κ (λ = κ − 2μ/3). Written by hand from the formulas; the generator derives
//! the same law symbolically, and the unit tests check S = ∂Ψ/∂E and ℂ = ∂S/∂E by finite differences.
//!
//! Voigt order [11, 22, 33, 23, 13, 12] with engineering shear strains, so dΨ = S_v · dε_v. Planar elements
//! use plane strain (F33 = 1, E33 = E13 = E23 = 0): [`Hyperelastic::response_plane_strain`] takes [E11, E22,
//! 2E12] and returns the [11, 22, 12] parts of the 3D stress and tangent. A state with det C ≤ 0 (not a
//! deformation) gives NaN, which the assembly reports as a non-finite element result.

/// Which part of the decoupled energy a quadrature point evaluates (selective reduced integration and F-bar
/// integrate the volumetric part on its own points).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawPart {
    /// Ψ_iso + Ψ_vol.
    Whole,
    /// Ψ_iso only.
    Isochoric,
    /// Ψ_vol only.
    Volumetric,
}

impl LawPart {
    fn has_iso(self) -> bool {
        self != LawPart::Volumetric
    }

    fn has_vol(self) -> bool {
        self != LawPart::Isochoric
    }
}

/// Energy, Voigt stress and Voigt tangent of a law at one strain (N = 6 in 3D, 3 planar).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Response<const N: usize> {
    /// Ψ per unit reference volume.
    pub energy: f64,
    /// S in Voigt order.
    pub stress: [f64; N],
    /// ℂ = ∂S/∂ε (symmetric).
    pub tangent: [[f64; N]; N],
}

/// A decoupled compressible Mooney–Rivlin law (Neo-Hookean when c01 = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hyperelastic {
    /// c10, Pa.
    pub c10: f64,
    /// c01, Pa.
    pub c01: f64,
    /// Bulk modulus κ, Pa.
    pub kappa: f64,
}

/// Voigt index → tensor index pair.
const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];
/// The planar Voigt components [11, 22, 12] in the 3D order.
const PLANAR: [usize; 3] = [0, 1, 5];

impl Hyperelastic {
    /// Neo-Hookean Ψ = (μ/2)(Ī1 − 3) + (κ/2)(J − 1)²: c10 = μ/2, c01 = 0.
    pub fn neo_hookean(shear_modulus: f64, bulk_modulus: f64) -> Self {
        Hyperelastic { c10: 0.5 * shear_modulus, c01: 0.0, kappa: bulk_modulus }
    }

    /// Mooney–Rivlin Ψ = c10 (Ī1 − 3) + c01 (Ī2 − 3) + (κ/2)(J − 1)².
    pub fn mooney_rivlin(c10: f64, c01: f64, bulk_modulus: f64) -> Self {
        Hyperelastic { c10, c01, kappa: bulk_modulus }
    }

    /// (μ, κ) of the small-strain limit from Young's modulus and Poisson's ratio: μ = E/(2(1 + ν)),
    /// κ = E/(3(1 − 2ν)).
    pub fn moduli_from_youngs(youngs_modulus: f64, poisson_ratio: f64) -> (f64, f64) {
        let (e, nu) = (youngs_modulus, poisson_ratio);
        (e / (2.0 * (1.0 + nu)), e / (3.0 * (1.0 - 2.0 * nu)))
    }

    /// Small-strain shear modulus μ = 2(c10 + c01).
    pub fn shear_modulus(&self) -> f64 {
        2.0 * (self.c10 + self.c01)
    }

    /// Small-strain Young's modulus E = 9μκ/(3κ + μ).
    pub fn youngs_modulus(&self) -> f64 {
        let mu = self.shear_modulus();
        9.0 * mu * self.kappa / (3.0 * self.kappa + mu)
    }

    /// Energy, stress and tangent of `part` at the Voigt Green–Lagrange strain `strain` (engineering shear).
    pub fn response(&self, strain: &[f64; 6], part: LawPart) -> Response<6> {
        let [e1, e2, e3, g23, g13, g12] = *strain;
        let c = [[1.0 + 2.0 * e1, g12, g13], [g12, 1.0 + 2.0 * e2, g23], [g13, g23, 1.0 + 2.0 * e3]];
        let cof = [
            [
                c[1][1] * c[2][2] - c[1][2] * c[2][1],
                c[0][2] * c[2][1] - c[0][1] * c[2][2],
                c[0][1] * c[1][2] - c[0][2] * c[1][1],
            ],
            [
                c[1][2] * c[2][0] - c[1][0] * c[2][2],
                c[0][0] * c[2][2] - c[0][2] * c[2][0],
                c[0][2] * c[1][0] - c[0][0] * c[1][2],
            ],
            [
                c[1][0] * c[2][1] - c[1][1] * c[2][0],
                c[0][1] * c[2][0] - c[0][0] * c[2][1],
                c[0][0] * c[1][1] - c[0][1] * c[1][0],
            ],
        ];
        let det = c[0][0] * cof[0][0] + c[0][1] * cof[1][0] + c[0][2] * cof[2][0];
        if !(det > 0.0) {
            return Response { energy: f64::NAN, stress: [f64::NAN; 6], tangent: [[f64::NAN; 6]; 6] };
        }
        let ci: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cof[i][j] / det));
        let j = det.sqrt();
        let i1 = c[0][0] + c[1][1] + c[2][2];
        let tr_c2: f64 = (0..3).flat_map(|i| (0..3).map(move |k| (i, k))).map(|(i, k)| c[i][k] * c[k][i]).sum();
        let i2 = 0.5 * (i1 * i1 - tr_c2);
        let delta = |i: usize, k: usize| if i == k { 1.0 } else { 0.0 };
        let h = |i: usize, k: usize| i1 * delta(i, k) - c[i][k];
        let a = j.powf(-2.0 / 3.0);
        let b = a * a;
        let (iso, vol) = (part.has_iso(), part.has_vol());
        let (c10, c01, kappa) = (self.c10, self.c01, self.kappa);

        let mut energy = 0.0;
        if iso {
            energy += c10 * (a * i1 - 3.0) + c01 * (b * i2 - 3.0);
        }
        if vol {
            energy += 0.5 * kappa * (j - 1.0) * (j - 1.0);
        }
        let stress = std::array::from_fn(|m| {
            let (p, q) = PAIRS[m];
            let mut s = 0.0;
            if iso {
                s += 2.0 * c10 * a * (delta(p, q) - i1 / 3.0 * ci[p][q]);
                s += 2.0 * c01 * b * (h(p, q) - 2.0 / 3.0 * i2 * ci[p][q]);
            }
            if vol {
                s += kappa * j * (j - 1.0) * ci[p][q];
            }
            s
        });
        let sym_ci = |i: usize, j: usize, k: usize, l: usize| 0.5 * (ci[i][k] * ci[j][l] + ci[i][l] * ci[j][k]);
        let sym_id =
            |i: usize, j: usize, k: usize, l: usize| 0.5 * (delta(i, k) * delta(j, l) + delta(i, l) * delta(j, k));
        let mut tangent = [[0.0; 6]; 6];
        for m in 0..6 {
            let (i, jj) = PAIRS[m];
            for n in m..6 {
                let (k, l) = PAIRS[n];
                let mut d = 0.0;
                if iso {
                    d += 4.0
                        * c10
                        * a
                        * (-(delta(i, jj) * ci[k][l] + ci[i][jj] * delta(k, l)) / 3.0
                            + i1 / 9.0 * ci[i][jj] * ci[k][l]
                            + i1 / 3.0 * sym_ci(i, jj, k, l));
                    d += 4.0
                        * c01
                        * b
                        * (-2.0 / 3.0 * (h(i, jj) * ci[k][l] + ci[i][jj] * h(k, l))
                            + 4.0 / 9.0 * i2 * ci[i][jj] * ci[k][l]
                            + delta(i, jj) * delta(k, l)
                            - sym_id(i, jj, k, l)
                            + 2.0 / 3.0 * i2 * sym_ci(i, jj, k, l));
                }
                if vol {
                    d += kappa
                        * (j * (2.0 * j - 1.0) * ci[i][jj] * ci[k][l] - 2.0 * j * (j - 1.0) * sym_ci(i, jj, k, l));
                }
                tangent[m][n] = d;
                tangent[n][m] = d;
            }
        }
        Response { energy, stress, tangent }
    }

    /// Plane strain (F33 = 1): energy, [S11, S22, S12] and their tangent at [E11, E22, 2E12].
    pub fn response_plane_strain(&self, strain: &[f64; 3], part: LawPart) -> Response<3> {
        let full = self.response(&[strain[0], strain[1], 0.0, 0.0, 0.0, strain[2]], part);
        Response {
            energy: full.energy,
            stress: PLANAR.map(|m| full.stress[m]),
            tangent: PLANAR.map(|m| PLANAR.map(|n| full.tangent[m][n])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Laws with distinct constants: a Neo-Hookean, a Mooney–Rivlin, a nearly incompressible rubber.
    fn laws() -> Vec<Hyperelastic> {
        vec![
            Hyperelastic::neo_hookean(1.3, 4.1),
            Hyperelastic::mooney_rivlin(0.7, 0.35, 2.9),
            Hyperelastic::mooney_rivlin(0.4, 0.1, 500.0),
        ]
    }

    /// Moderately large, non-coaxial strains (stretches up to ~1.4, shears ~0.3).
    fn strains() -> Vec<[f64; 6]> {
        vec![
            [0.12, -0.05, 0.08, 0.21, -0.13, 0.3],
            [-0.2, 0.35, 0.02, -0.1, 0.05, -0.25],
            [0.01, 0.0, -0.03, 0.0, 0.02, 0.0],
        ]
    }

    const H: f64 = 1e-6;

    /// S = ∂Ψ/∂ε and ℂ = ∂S/∂ε (engineering Voigt) by central differences, for every part; relative 1e-7 to
    /// the largest entry (truncation h² ≈ 1e-12, round-off ≈ 1e-16/h).
    #[test]
    fn stress_and_tangent_are_derivatives() {
        for law in laws() {
            for strain in strains() {
                for part in [LawPart::Whole, LawPart::Isochoric, LawPart::Volumetric] {
                    let r = law.response(&strain, part);
                    let s_scale = r.stress.iter().fold(1e-3 * law.kappa, |m: f64, v| m.max(v.abs()));
                    let d_scale = r.tangent.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
                    for n in 0..6 {
                        let (mut p, mut m) = (strain, strain);
                        p[n] += H;
                        m[n] -= H;
                        let (rp, rm) = (law.response(&p, part), law.response(&m, part));
                        let ds = (rp.energy - rm.energy) / (2.0 * H);
                        assert!(
                            (ds - r.stress[n]).abs() < 1e-7 * s_scale,
                            "{law:?} {part:?} S[{n}]: {ds} vs {}",
                            r.stress[n]
                        );
                        for k in 0..6 {
                            let dd = (rp.stress[k] - rm.stress[k]) / (2.0 * H);
                            let err = (dd - r.tangent[k][n]).abs();
                            assert!(err < 1e-7 * d_scale, "{law:?} {part:?} C[{k}][{n}]: {dd} vs {}", r.tangent[k][n]);
                        }
                    }
                }
            }
        }
    }

    /// At E = 0: Ψ = 0, S = 0 and ℂ the linear-elastic stiffness with μ = 2(c10 + c01), λ = κ − 2μ/3; for the
    /// Neo-Hookean law given by (E, ν) that is exactly the isotropic Hooke stiffness of (E, ν).
    #[test]
    fn zero_strain_tangent_is_linear_elastic() {
        let (e, nu) = (3.0e6, 0.45);
        let (mu, kappa) = Hyperelastic::moduli_from_youngs(e, nu);
        let mut all = laws();
        all.push(Hyperelastic::neo_hookean(mu, kappa));
        for law in all {
            let r = law.response(&[0.0; 6], LawPart::Whole);
            let mu = law.shear_modulus();
            let lam = law.kappa - 2.0 * mu / 3.0;
            assert!(r.energy.abs() < 1e-15 * law.kappa);
            assert!(r.stress.iter().all(|s| s.abs() < 1e-14 * law.kappa), "{:?}", r.stress);
            for m in 0..6 {
                for n in 0..6 {
                    let want = match (m < 3, n < 3) {
                        (true, true) if m == n => lam + 2.0 * mu,
                        (true, true) => lam,
                        _ if m == n => mu,
                        _ => 0.0,
                    };
                    assert!((r.tangent[m][n] - want).abs() < 1e-12 * law.kappa.max(mu), "{law:?} [{m}][{n}]");
                }
            }
        }
        let nh = Hyperelastic::neo_hookean(mu, kappa);
        let lam_hooke = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        let r = nh.response(&[0.0; 6], LawPart::Whole);
        assert!((r.tangent[0][1] - lam_hooke).abs() < 1e-9 * lam_hooke);
        assert!((nh.youngs_modulus() - e).abs() < 1e-9 * e);
    }

    /// Isotropy (frame indifference of the material description): for a rotation Q, E ↦ Qᵀ E Q gives
    /// S ↦ Qᵀ S Q and the same energy; the isochoric part of a pure dilatation (C = s² I) is stress-free and the
    /// volumetric part gives S = κ J(J − 1) C⁻¹ with J = s³.
    #[test]
    fn isotropy_and_volumetric_split() {
        let q = {
            let (a, b) = (0.7f64, -0.4f64);
            let rz = [[a.cos(), -a.sin(), 0.0], [a.sin(), a.cos(), 0.0], [0.0, 0.0, 1.0]];
            let rx = [[1.0, 0.0, 0.0], [0.0, b.cos(), -b.sin()], [0.0, b.sin(), b.cos()]];
            let mut r = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    r[i][j] = (0..3).map(|k| rz[i][k] * rx[k][j]).sum();
                }
            }
            r
        };
        let tensor = |v: &[f64; 6], shear: f64| -> [[f64; 3]; 3] {
            [[v[0], shear * v[5], shear * v[4]], [shear * v[5], v[1], shear * v[3]], [shear * v[4], shear * v[3], v[2]]]
        };
        let rotate = |t: &[[f64; 3]; 3]| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    (0..3).flat_map(|k| (0..3).map(move |l| (k, l))).map(|(k, l)| q[k][i] * t[k][l] * q[l][j]).sum()
                })
            })
        };
        for law in laws() {
            for strain in strains() {
                let e = rotate(&tensor(&strain, 0.5));
                let rotated = [e[0][0], e[1][1], e[2][2], 2.0 * e[1][2], 2.0 * e[0][2], 2.0 * e[0][1]];
                let (r0, r1) = (law.response(&strain, LawPart::Whole), law.response(&rotated, LawPart::Whole));
                assert!((r0.energy - r1.energy).abs() < 1e-12 * r0.energy.abs().max(1.0));
                let s0 = rotate(&tensor(&r0.stress, 1.0));
                let s1 = tensor(&r1.stress, 1.0);
                for i in 0..3 {
                    for j in 0..3 {
                        assert!((s0[i][j] - s1[i][j]).abs() < 1e-11 * law.kappa, "{law:?}");
                    }
                }
            }
            let s: f64 = 1.07;
            let ed = 0.5 * (s * s - 1.0);
            let dil = [ed, ed, ed, 0.0, 0.0, 0.0];
            let iso = law.response(&dil, LawPart::Isochoric);
            assert!(iso.stress.iter().all(|v| v.abs() < 1e-13 * law.kappa) && iso.energy.abs() < 1e-13);
            let vol = law.response(&dil, LawPart::Volumetric);
            let j = s * s * s;
            let want = law.kappa * j * (j - 1.0) / (s * s);
            assert!((vol.stress[0] - want).abs() < 1e-12 * want);
        }
    }

    /// Mooney–Rivlin with c01 = 0 is the Neo-Hookean law with μ = 2 c10; plane strain is the 3D response with
    /// E33 = E13 = E23 = 0; det C ≤ 0 gives NaN.
    #[test]
    fn special_cases() {
        let nh = Hyperelastic::neo_hookean(2.0, 7.0);
        let mr = Hyperelastic::mooney_rivlin(1.0, 0.0, 7.0);
        let strain = strains()[0];
        assert_eq!(nh.response(&strain, LawPart::Whole), mr.response(&strain, LawPart::Whole));
        let p = mr.response_plane_strain(&[0.1, -0.05, 0.2], LawPart::Whole);
        let f = mr.response(&[0.1, -0.05, 0.0, 0.0, 0.0, 0.2], LawPart::Whole);
        assert_eq!(p.stress, [f.stress[0], f.stress[1], f.stress[5]]);
        assert_eq!(p.tangent[2][0], f.tangent[5][0]);
        assert!(nh.response(&[-0.5, 0.0, 0.0, 0.0, 0.0, 0.0], LawPart::Whole).energy.is_nan());
    }
}

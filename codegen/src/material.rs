//! Constitutive laws in Voigt form, built once in a small graph of their own: strain variables are
//! `Input(0..n)`, layer constants are `Param(base + k)`. A kernel imports the law at each quadrature point's
//! strain ([`Graph::import`]); the tangent ∂S/∂ε comes from differentiating the law on the DAG.
//!
//! Voigt order: 2D ε = [E11, E22, 2E12], S = [S11, S22, S12]; 3D ε = [E11, E22, E33, 2E23, 2E13, 2E12],
//! S = [S11, S22, S33, S23, S13, S12].
//!
//! The hyperelastic laws (Neo-Hookean, Mooney–Rivlin; [`energy`]) are written as their strain energy Ψ(ε)
//! per unit reference volume: C = I + 2E from the Voigt strain (planar elements: plane strain, C33 = 1), the
//! invariants tr C, I2 and det C as polynomials, J = √det C and J^(−2/3) = (det C)^(−1/3) as one cube root
//! whose integer powers carry every derivative, so J^(−2/3), J^(−4/3) and their derivatives share one `cbrt`
//! and one `sqrt` per point. S = ∂Ψ/∂ε and C = ∂S/∂ε are differentiated on the DAG (with engineering shear
//! ε_v = 2E_αβ, ∂Ψ/∂ε_v is exactly S_αβ). A point integrates the whole law, its isochoric part or its
//! volumetric part U(J) = (κ/2)(J − 1)² ([`LawPart`]).

use crate::diff::{jacobian, jacobian_upper};
use crate::element::LawPart;
use crate::expr::{ExprId, Graph};
use crate::spec::Material;

/// A law S(ε) and its tangent C = ∂S/∂ε, as nodes of `graph`.
pub struct Law {
    /// The law's own graph (inputs: Voigt strain; params: the kernel's parameter vector).
    pub graph: Graph,
    /// Voigt stress.
    pub stress: Vec<ExprId>,
    /// Tangent, `tangent[i][j] = ∂S_i/∂ε_j`.
    pub tangent: Vec<Vec<ExprId>>,
}

/// Voigt size for a spatial dimension.
pub fn voigt_size(dim: usize) -> usize {
    dim * (dim + 1) / 2
}

/// Index pairs (α, β) of the Voigt entries, in Voigt order.
pub fn voigt_pairs(dim: usize) -> Vec<(usize, usize)> {
    match dim {
        2 => vec![(0, 0), (1, 1), (0, 1)],
        _ => vec![(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)],
    }
}

/// Parameters per layer of a material model (after the layer's two thickness bounds).
pub fn params_per_layer(material: Material, dim: usize) -> usize {
    ancf_spec::ParamLayout::law_params(material, dim)
}

pub use ancf_spec::SplitLayout;

/// The law of `material` in `dim` dimensions with its constants at `Param(base..)`; for a part of the
/// Poisson split the block follows `split` whatever the material.
pub fn law(material: Material, dim: usize, base: usize, part: LawPart, split: SplitLayout) -> Law {
    let mut g = Graph::new();
    let n = voigt_size(dim);
    let strain: Vec<ExprId> = (0..n).map(|i| g.input(i)).collect();
    let stress = match part {
        LawPart::Whole => whole_law(&mut g, material, dim, base, &strain),
        // S = D0 ε.
        LawPart::NuZero => match split {
            SplitLayout::Diagonal => (0..n)
                .map(|i| {
                    let d = g.param(base + i);
                    g.mul(d, strain[i])
                })
                .collect(),
            SplitLayout::Full => symmetric_law(&mut g, n, base, &strain),
        },
        // S = Dv ε.
        LawPart::Poisson => {
            let offset = split.d0_params(dim);
            symmetric_law(&mut g, n, base + offset, &strain)
        }
        LawPart::Isochoric | LawPart::Volumetric => {
            assert!(material.is_hyperelastic(), "{material}: only the hyperelastic laws have an {part:?} part");
            let psi = energy(&mut g, material, dim, base, &strain, part);
            jacobian(&mut g, &[psi], n).remove(0)
        }
    };
    // The tangent is symmetric (every law here has an energy): form the upper triangle and mirror it, so the
    // kernel imports n(n + 1)/2 distinct entries, not n² structurally different copies.
    let upper = jacobian_upper(&mut g, &stress, n);
    let entry = |i: usize, j: usize| upper[i.min(j)][i.max(j)].expect("the upper triangle is formed");
    let tangent: Vec<Vec<ExprId>> = (0..n).map(|i| (0..n).map(|j| entry(i, j)).collect()).collect();
    Law { graph: g, stress, tangent }
}

/// Strain energy Ψ(ε) per unit reference volume of a hyperelastic `material` (or of its isochoric or
/// volumetric `part`), constants at `Param(base..)`: Neo-Hookean [μ, κ], Mooney–Rivlin [c10, c01, κ].
///
/// Ψ = (μ/2)(Ī1 − 3) + U(J), Ψ = c10 (Ī1 − 3) + c01 (Ī2 − 3) + U(J), U = (κ/2)(J − 1)², Ī1 = J^(−2/3) tr C,
/// Ī2 = J^(−4/3) I2, I2 = ½((tr C)² − tr C²); in 2D (plane strain) C33 = 1 and J = det F₂.
pub fn energy(g: &mut Graph, material: Material, dim: usize, base: usize, strain: &[ExprId], part: LawPart) -> ExprId {
    let one = g.one();
    // C = I + 2E: normal entries 1 + 2ε_α, shear entries ε_v (engineering shear).
    let mut c = vec![vec![g.zero(); 3]; 3];
    for (v, &(a, b)) in voigt_pairs(dim).iter().enumerate() {
        c[a][b] = if a == b { g.sum(&[one, strain[v], strain[v]]) } else { strain[v] };
        c[b][a] = c[a][b];
    }
    if dim == 2 {
        c[2][2] = one;
    }
    let trace = g.sum(&[c[0][0], c[1][1], c[2][2]]);
    // det C and I2 as polynomials (cofactor expansion; the zero entries of plane strain vanish).
    let cof = |g: &mut Graph, i: usize, j: usize, k: usize, l: usize| {
        let a = g.mul(c[i][k], c[j][l]);
        let b = g.mul(c[i][l], c[j][k]);
        g.sub(a, b)
    };
    let minors = [cof(g, 1, 2, 1, 2), cof(g, 1, 2, 0, 2), cof(g, 1, 2, 0, 1)];
    let det = {
        let terms = [g.mul(c[0][0], minors[0]), g.mul(c[0][1], minors[1]), g.mul(c[0][2], minors[2])];
        let neg = g.neg(terms[1]);
        g.sum(&[terms[0], neg, terms[2]])
    };
    let i2 = {
        let (m01, m02) = (cof(g, 0, 1, 0, 1), cof(g, 0, 2, 0, 2));
        g.sum(&[minors[0], m01, m02])
    };
    let constant = |g: &mut Graph, k: usize| g.param(base + k);
    // Ī − 3 for an invariant scaled by J^(power) = det^(power/2).
    let deviation = |g: &mut Graph, invariant: ExprId, power: f64| {
        let scale = g.powf(det, 0.5 * power);
        let bar = g.mul(scale, invariant);
        let three = g.constant(-3.0);
        g.add(bar, three)
    };
    let (iso, kappa) = match material {
        Material::NeoHookean => {
            let mu = constant(g, 0);
            let d1 = deviation(g, trace, -2.0 / 3.0);
            let half_mu = g.scale(0.5, mu);
            (g.mul(half_mu, d1), constant(g, 1))
        }
        Material::MooneyRivlin => {
            let (c10, c01) = (constant(g, 0), constant(g, 1));
            let d1 = deviation(g, trace, -2.0 / 3.0);
            let d2 = deviation(g, i2, -4.0 / 3.0);
            let (t1, t2) = (g.mul(c10, d1), g.mul(c01, d2));
            (g.add(t1, t2), constant(g, 2))
        }
        Material::SvkIsotropic | Material::SvkAnisotropic => unreachable!("{material} has no strain-energy graph"),
    };
    let volumetric = {
        let j = g.sqrt(det);
        let m1 = g.constant(-1.0);
        let jm1 = g.add(j, m1);
        let sq = g.powi(jm1, 2);
        let half_kappa = g.scale(0.5, kappa);
        g.mul(half_kappa, sq)
    };
    match part {
        LawPart::Isochoric => iso,
        LawPart::Volumetric => volumetric,
        _ => g.add(iso, volumetric),
    }
}

/// S = C ε with C symmetric, its upper triangle read row-major from `Param(base..)`.
fn symmetric_law(g: &mut Graph, n: usize, base: usize, strain: &[ExprId]) -> Vec<ExprId> {
    let mut c = vec![vec![g.zero(); n]; n];
    let mut k = base;
    for i in 0..n {
        for j in i..n {
            let p = g.param(k);
            c[i][j] = p;
            c[j][i] = p;
            k += 1;
        }
    }
    (0..n).map(|i| g.dot(&c[i], strain)).collect()
}

fn whole_law(g: &mut Graph, material: Material, dim: usize, base: usize, strain: &[ExprId]) -> Vec<ExprId> {
    let n = voigt_size(dim);
    match material {
        // S = λ tr(E) I + 2μ E; in Voigt the shear entries are μ γ.
        Material::SvkIsotropic => {
            let (lambda, mu) = (g.param(base), g.param(base + 1));
            let trace = g.sum(&strain[..dim]);
            let lambda_trace = g.mul(lambda, trace);
            let two_mu = g.scale(2.0, mu);
            (0..n)
                .map(|i| {
                    if i < dim {
                        let t = g.mul(two_mu, strain[i]);
                        g.add(lambda_trace, t)
                    } else {
                        g.mul(mu, strain[i])
                    }
                })
                .collect()
        }
        Material::SvkAnisotropic => symmetric_law(g, n, base, strain),
        Material::NeoHookean | Material::MooneyRivlin => {
            let psi = energy(g, material, dim, base, strain, LawPart::Whole);
            jacobian(g, &[psi], n).remove(0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schedule::count_ops;

    const HYPER: [Material; 2] = [Material::NeoHookean, Material::MooneyRivlin];

    /// Constants per layer: Neo-Hookean [μ, κ], Mooney–Rivlin [c10, c01, κ].
    fn constants(material: Material) -> Vec<f64> {
        match material {
            Material::NeoHookean => vec![0.8, 2.9],
            _ => vec![0.3, 0.15, 2.9],
        }
    }

    /// Shear modulus and bulk modulus of the law at zero strain: μ (Neo-Hookean), 2(c10 + c01) (Mooney–Rivlin).
    fn moduli(material: Material, c: &[f64]) -> (f64, f64) {
        match material {
            Material::NeoHookean => (c[0], c[1]),
            _ => (2.0 * (c[0] + c[1]), c[2]),
        }
    }

    /// A moderate strain (|ε| ≤ 0.15, det C > 0).
    fn strain(n: usize) -> Vec<f64> {
        (0..n).map(|i| 0.15 * (((i * 7 + 3) % 11) as f64 / 11.0 - 0.4)).collect()
    }

    /// Ψ, S and C of a law at the Voigt strain `eps`.
    fn evaluate(material: Material, dim: usize, part: LawPart, eps: &[f64]) -> (f64, Vec<f64>, Vec<f64>) {
        let p = constants(material);
        let l = law(material, dim, 0, part, SplitLayout::Diagonal);
        let mut g = l.graph.clone();
        let n = voigt_size(dim);
        let inputs: Vec<ExprId> = (0..n).map(|i| g.input(i)).collect();
        let psi = energy(&mut g, material, dim, 0, &inputs, part);
        let flat: Vec<ExprId> = l.tangent.iter().flatten().copied().collect();
        (g.eval(&[psi], eps, &p)[0], g.eval(&l.stress, eps, &p), g.eval(&flat, eps, &p))
    }

    /// Ψ by hand from C = I + 2E (plain f64): the formulas, independent of the graph.
    fn psi_by_hand(material: Material, dim: usize, part: LawPart, eps: &[f64]) -> f64 {
        let mut c = [[0.0f64; 3]; 3];
        c[2][2] = 1.0;
        for (v, &(a, b)) in voigt_pairs(dim).iter().enumerate() {
            c[a][b] = if a == b { 1.0 + 2.0 * eps[v] } else { eps[v] };
            c[b][a] = c[a][b];
        }
        let det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) - c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0])
            + c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
        let j = det.sqrt();
        let tr = c[0][0] + c[1][1] + c[2][2];
        let tr2: f64 = (0..3).flat_map(|a| (0..3).map(move |b| (a, b))).map(|(a, b)| c[a][b] * c[b][a]).sum();
        let (i1, i2) = (j.powf(-2.0 / 3.0) * tr, j.powf(-4.0 / 3.0) * 0.5 * (tr * tr - tr2));
        let k = constants(material);
        let (iso, kappa) = match material {
            Material::NeoHookean => (0.5 * k[0] * (i1 - 3.0), k[1]),
            _ => (k[0] * (i1 - 3.0) + k[1] * (i2 - 3.0), k[2]),
        };
        let vol = 0.5 * kappa * (j - 1.0) * (j - 1.0);
        match part {
            LawPart::Isochoric => iso,
            LawPart::Volumetric => vol,
            _ => iso + vol,
        }
    }

    /// Ψ of the graph equals the formulas by hand (1e-14), S = ∂Ψ/∂ε and C = ∂S/∂ε against central finite
    /// differences (h = 1e-6, relative 1e-7), for both laws, 2D (plane strain) and 3D, every part; the parts
    /// add up to the whole law.
    #[test]
    fn stress_and_tangent_are_the_derivatives_of_the_energy() {
        let h = 1e-6;
        for material in HYPER {
            for dim in [2, 3] {
                let n = voigt_size(dim);
                let eps = strain(n);
                let (whole, s_whole, c_whole) = evaluate(material, dim, LawPart::Whole, &eps);
                let (iso, s_iso, c_iso) = evaluate(material, dim, LawPart::Isochoric, &eps);
                let (vol, s_vol, c_vol) = evaluate(material, dim, LawPart::Volumetric, &eps);
                assert!((whole - iso - vol).abs() <= 1e-14 * whole.abs().max(1.0), "{material} {dim}D: parts");
                for i in 0..n {
                    assert!((s_whole[i] - s_iso[i] - s_vol[i]).abs() <= 1e-13, "{material} {dim}D: S parts");
                }
                for i in 0..n * n {
                    assert!((c_whole[i] - c_iso[i] - c_vol[i]).abs() <= 1e-12, "{material} {dim}D: C parts");
                }
                for part in [LawPart::Whole, LawPart::Isochoric, LawPart::Volumetric] {
                    let (psi, s, c) = evaluate(material, dim, part, &eps);
                    let by_hand = psi_by_hand(material, dim, part, &eps);
                    assert!((psi - by_hand).abs() <= 1e-14 * by_hand.abs().max(1.0), "{material} {dim}D {part:?}: Ψ");
                    for v in 0..n {
                        let (mut up, mut down) = (eps.clone(), eps.clone());
                        up[v] += h;
                        down[v] -= h;
                        let fd = (psi_by_hand(material, dim, part, &up) - psi_by_hand(material, dim, part, &down))
                            / (2.0 * h);
                        assert!(
                            (s[v] - fd).abs() <= 1e-7 * s[v].abs().max(1.0),
                            "{material} {dim}D {part:?}: S[{v}] {} vs {fd}",
                            s[v]
                        );
                        let (_, s_up, _) = evaluate(material, dim, part, &up);
                        let (_, s_down, _) = evaluate(material, dim, part, &down);
                        for u in 0..n {
                            let fd = (s_up[u] - s_down[u]) / (2.0 * h);
                            let got = c[u * n + v];
                            assert!(
                                (got - fd).abs() <= 1e-7 * got.abs().max(1.0),
                                "{material} {dim}D {part:?}: C[{u}][{v}] {got} vs {fd}"
                            );
                            assert_eq!(got.to_bits(), c[v * n + u].to_bits(), "{material} {dim}D: C symmetric");
                        }
                    }
                }
            }
        }
    }

    /// At zero strain the stress vanishes and the tangent is the linear-elastic one with λ = κ − 2μ/3 and the
    /// shear modulus μ (μ = 2(c10 + c01) for Mooney–Rivlin): the small-strain limit of the decoupled laws
    /// (Holzapfel, Nonlinear Solid Mechanics, §6.5). Plane strain keeps the 3D λ and μ. Relative 1e-14.
    #[test]
    fn zero_strain_tangent_is_linear_elastic() {
        for material in HYPER {
            let (mu, kappa) = moduli(material, &constants(material));
            let lambda = kappa - 2.0 * mu / 3.0;
            for dim in [2, 3] {
                let n = voigt_size(dim);
                let (psi, s, c) = evaluate(material, dim, LawPart::Whole, &vec![0.0; n]);
                assert!(psi.abs() <= 1e-15, "{material} {dim}D: Ψ(0) = {psi}");
                assert!(s.iter().all(|x| x.abs() <= 1e-15), "{material} {dim}D: S(0) = {s:?}");
                for u in 0..n {
                    for v in 0..n {
                        let want = match (u < dim, v < dim) {
                            (true, true) => lambda + if u == v { 2.0 * mu } else { 0.0 },
                            (false, false) if u == v => mu,
                            _ => 0.0,
                        };
                        let got = c[u * n + v];
                        assert!((got - want).abs() <= 1e-14 * kappa, "{material} {dim}D: C[{u}][{v}] {got} vs {want}");
                    }
                }
            }
        }
    }

    /// The symbolic expansion stays compact: one `cbrt` and one `sqrt` carry J^(−2/3), J^(−4/3) and every
    /// derivative (no `powf`), and stress + tangent (6 + 21 entries in 3D) cost at most 1.25× what was measured
    /// (Neo-Hookean 2D 160 flops, 3D 495; Mooney–Rivlin 273 and 880) — an expression swell would multiply them.
    #[test]
    fn law_flops_stay_small() {
        for (material, dim, bound) in [
            (Material::NeoHookean, 2, 200),
            (Material::NeoHookean, 3, 620),
            (Material::MooneyRivlin, 2, 340),
            (Material::MooneyRivlin, 3, 1100),
        ] {
            let l = law(material, dim, 0, LawPart::Whole, SplitLayout::Diagonal);
            let mut roots = l.stress.clone();
            roots.extend(l.tangent.iter().flatten());
            let ops = count_ops(&l.graph, &roots);
            println!("{material} {dim}D: stress + tangent {ops:?} = {} flops", ops.flops());
            assert!(ops.special <= 2, "{material} {dim}D: {ops:?} (one cbrt, one sqrt)");
            assert!(ops.flops() <= bound, "{material} {dim}D: {} flops > {bound}", ops.flops());
        }
    }
}

//! Constitutive laws in Voigt form, built once in a small graph of their own: strain variables are
//! `Input(0..n)`, layer constants are `Param(base + k)`. A kernel imports the law at each quadrature point's
//! strain ([`Graph::import`]); the tangent ∂S/∂ε comes from differentiating the law on the DAG.
//!
//! Voigt order: 2D ε = [E11, E22, 2E12], S = [S11, S22, S12]; 3D ε = [E11, E22, E33, 2E23, 2E13, 2E12],
//! S = [S11, S22, S33, S23, S13, S12].

use crate::diff::jacobian;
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
    };
    let tangent = jacobian(&mut g, &stress, n);
    Law { graph: g, stress, tangent }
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
        Material::NeoHookean | Material::MooneyRivlin => unreachable!("refused by the catalogue check"),
    }
}

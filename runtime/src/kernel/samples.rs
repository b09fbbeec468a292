//! Deterministic sample states for kernel checks and benchmarks: element parameters with distinct layers and
//! a deformed configuration near a rigidly placed reference. Shared by the kernel tests and the benches so both
//! exercise exactly the same inputs.

use super::{ElementKind, Geometry, KernelKey, MaterialKind};
use crate::element::{BodyKind, Element, ElementFn};
use crate::material::OrthotropicPly;

/// Deterministic xorshift64 generator of numbers in [−1, 1).
#[derive(Clone, Debug)]
pub struct SampleRng(u64);

impl SampleRng {
    /// A generator from a non-zero seed (zero is replaced by a fixed constant).
    pub fn new(seed: u64) -> Self {
        SampleRng(if seed == 0 { 0x9e37_79b9_7f4a_7c15 } else { seed })
    }

    /// Next number in [−1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A sample (coordinates, parameters) for `key`: the reference rotated by a random angle, then every coordinate
/// perturbed by `amplitude` × U(−1, 1). `None` if no sample is defined for the combination. A C0 column key
/// (`key.column`) gives its column sample ([`sample_column`]).
///
/// On [`Geometry::General`] the reference is that straight sample bent by [`curved_reference`], the parameters
/// are the prismatic ones followed by it, and the perturbation is applied to it; at `amplitude` 0 the
/// coordinates are the (stress-free) reference itself.
pub fn sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    if key.column.is_some() {
        return sample_column(key, rng, amplitude);
    }
    match key.geometry {
        Geometry::Prismatic => prismatic_sample(key, rng, amplitude),
        Geometry::General => {
            let (straight, p) = prismatic_sample(&KernelKey { geometry: Geometry::Prismatic, ..*key }, rng, 0.0)?;
            let e0 = curved_reference(key.element, &straight);
            let e = e0.iter().map(|v| v + amplitude * rng.next()).collect();
            Some((e, p.into_iter().chain(e0).collect()))
        }
    }
}

/// A curved, non-orthonormal reference: the straight element `e0` bent by X ↦ X + c (X₀², X₀X₁, ½X₀X₂ in 3D),
/// c = 0.8 (a smooth non-affine map, applied to the positions and, through its Jacobian, to the gradients), so
/// J0 varies over the element and is neither orthonormal nor constant.
pub fn curved_reference(element: ElementKind, e0: &[f64]) -> Vec<f64> {
    let d = element.dim();
    let per_node = crate::element::BodyKind::of_element(element).map_or(d + 1, |k| k.facts().node_vectors);
    let c = 0.8;
    let mut out = e0.to_vec();
    for node in out.chunks_mut(d * per_node) {
        let x = [node[0], node[1], if d == 3 { node[2] } else { 0.0 }];
        // ∂φ/∂X of φ(X) = X + c (X₀², X₀ X₁, ½ X₀ X₂).
        let mut m = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        m[0][0] += 2.0 * c * x[0];
        m[1][0] += c * x[1];
        m[1][1] += c * x[0];
        if d == 3 {
            m[2][0] += 0.5 * c * x[2];
            m[2][2] += 0.5 * c * x[0];
        }
        node[0] += c * x[0] * x[0];
        node[1] += c * x[0] * x[1];
        if d == 3 {
            node[2] += 0.5 * c * x[0] * x[2];
        }
        for v in 1..per_node {
            let g: Vec<f64> = (0..d).map(|i| node[d * v + i]).collect();
            for i in 0..d {
                node[d * v + i] = (0..d).map(|j| m[i][j] * g[j]).sum();
            }
        }
    }
    out
}

/// [`sample`] on the prismatic reference: the continuum kernel's keys through [`continuum_sample`], the others
/// from the element's own sample ([`Element::kernel_sample`], reached through the registry).
fn prismatic_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    if key.material.is_hyperelastic() || key.integration == super::Integration::Reduced {
        return continuum_sample(key, rng, amplitude);
    }
    struct Sample<'a> {
        key: &'a KernelKey,
        rng: &'a mut SampleRng,
        amplitude: f64,
    }
    impl ElementFn for Sample<'_> {
        type Output = Option<(Vec<f64>, Vec<f64>)>;
        fn call<E: Element>(self) -> Self::Output {
            E::kernel_sample(self.key, self.rng, self.amplitude)
        }
    }
    BodyKind::of_element(key.element)?.dispatch(Sample { key, rng, amplitude })
}

/// Samples of the continuum kernel's keys ([`crate::kernel::generic::GenericContinuum`]): the SVK full-rule
/// sample of the same element and layers (SVK `reduced` takes it as is), for the hyperelastic laws with each
/// layer's constants replaced by distinct valid ones: Neo-Hookean μ ∈ 1.6e9 ± 0.8e9, κ ∈ (3..5) μ;
/// Mooney–Rivlin c10 ∈ 0.6e9 ± 0.3e9, c01 ∈ 0.2e9 ± 0.1e9, κ ∈ 6e9 ± 3e9 (Pa).
fn continuum_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let hyper = key.material.is_hyperelastic();
    let material = if hyper { MaterialKind::SvkIsotropic } else { key.material };
    let base = KernelKey { material, integration: super::Integration::Full, ..*key };
    let (e, p) = prismatic_sample(&base, rng, amplitude)?;
    if !hyper {
        return Some((e, p));
    }
    let from = base.params();
    let blocks: Vec<(f64, f64, Vec<f64>)> = (0..key.layers)
        .map(|k| {
            let s = from.layer_start(k);
            let constants = match key.material {
                MaterialKind::NeoHookean => {
                    let mu = 0.8e9 * (2.0 + rng.next());
                    vec![mu, mu * (4.0 + rng.next())]
                }
                _ => vec![0.3e9 * (2.0 + rng.next()), 0.1e9 * (2.0 + rng.next()), 3.0e9 * (2.0 + rng.next())],
            };
            (p[s], p[s + 1], constants)
        })
        .collect();
    let blocks: Vec<(f64, f64, &[f64])> = blocks.iter().map(|(b, t, c)| (*b, *t, c.as_slice())).collect();
    Some((e, key.params().write([p[0], p[1]], &blocks, &[])))
}

/// The symmetric 3 × 3 matrix from its row-major upper triangle.
pub(crate) fn from_upper3(u: &[f64; 6]) -> [[f64; 3]; 3] {
    [[u[0], u[1], u[2]], [u[1], u[3], u[4]], [u[2], u[4], u[5]]]
}

/// `layers` layer bounds of thickness h (±30%) stacked upwards from −hL/2 (shifted by up to ±`shift`).
pub(crate) fn random_bounds(rng: &mut SampleRng, layers: usize, h: f64, shift: f64) -> Vec<(f64, f64)> {
    let mut y = -0.5 * h * layers as f64 + shift * rng.next();
    (0..layers)
        .map(|_| {
            let bottom = y;
            y += h * (1.0 + 0.3 * rng.next());
            (bottom, y)
        })
        .collect()
}

/// A distinct orthotropic ply (carbon/epoxy-like moduli, random within ±25%) turned by a random angle about
/// element axis `normal`: every one of its 21 stiffness entries is non-zero.
pub(crate) fn random_ply(rng: &mut SampleRng, normal: usize) -> [[f64; 6]; 6] {
    OrthotropicPly {
        youngs_modulus: [1.0e10 * (4.0 + rng.next()), 1.0e9 * (2.0 + rng.next()), 1.0e9 * (2.5 + rng.next())],
        poisson_ratio: [0.25 + 0.05 * rng.next(), 0.25, 0.35 + 0.05 * rng.next()],
        shear_modulus: [0.8e9 * (2.0 + rng.next()), 1.5e9, 0.7e9],
        density: 1500.0,
    }
    .element_stiffness(normal, 90.0 * rng.next())
}

/// An isotropic layer (bottom, top, λ, μ) with a random 3D Lamé pair.
pub(crate) fn random_lame(rng: &mut SampleRng, bottom: f64, top: f64) -> (f64, f64, f64, f64) {
    (bottom, top, 1.0e9 * (2.0 + rng.next()), 0.8e9 * (2.0 + rng.next()))
}

/// A sample for a C0 column kernel of `key` (any reference layer): the column coordinates of a perturbed
/// element (per node r, r_x, r_y, then each other layer's r_y, perturbed independently) and the layer
/// parameters of [`sample`]. On [`Geometry::General`] the column's reference is made the same way from the
/// curved sample reference, with every other layer's r_y turned off the reference layer's by up to 0.02 (so
/// the layers' references differ), and follows the prismatic parameters.
pub fn sample_column(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let ElementKind::Beam2D12 = key.element else { return None };
    let key = &KernelKey { column: None, ..*key };
    let column = |e: &[f64], rng: &mut SampleRng, amplitude: f64| {
        let mut q = Vec::with_capacity(2 * (6 + 2 * (key.layers - 1)));
        for node in 0..2 {
            q.extend_from_slice(&e[6 * node..6 * node + 6]);
            for _ in 1..key.layers {
                q.push(e[6 * node + 4] + amplitude * rng.next());
                q.push(e[6 * node + 5] + amplitude * rng.next());
            }
        }
        q
    };
    match key.geometry {
        Geometry::Prismatic => {
            let (e, p) = sample(key, rng, amplitude)?;
            Some((column(&e, rng, amplitude), p))
        }
        Geometry::General => {
            let (straight, p) = prismatic_sample(&KernelKey { geometry: Geometry::Prismatic, ..*key }, rng, 0.0)?;
            let q0 = column(&curved_reference(key.element, &straight), rng, 0.02);
            let q = q0.iter().map(|v| v + amplitude * rng.next()).collect();
            Some((q, p.into_iter().chain(q0).collect()))
        }
    }
}

//! Deterministic sample states for kernel checks and benchmarks: element parameters with distinct layers and
//! a deformed configuration near a rigidly placed reference. Shared by the kernel tests and the benches so both
//! exercise exactly the same inputs.

use super::{ElementKind, Geometry, KernelKey, MaterialKind};
use crate::element::beam2d12;
use crate::material::{OrthotropicPly, Plane, planar_stiffness, voigt_upper};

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
/// perturbed by `amplitude` × U(−1, 1). `None` if no sample is defined for the combination.
///
/// On [`Geometry::General`] the reference is that straight sample bent by [`curved_reference`], the parameters
/// are the prismatic ones followed by it, and the perturbation is applied to it; at `amplitude` 0 the
/// coordinates are the (stress-free) reference itself.
pub fn sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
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

/// [`sample`] on the prismatic reference.
fn prismatic_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    if key.material.is_hyperelastic() || key.integration == super::Integration::Reduced {
        return continuum_sample(key, rng, amplitude);
    }
    if key.element == ElementKind::Beam2D3Q {
        // Beam2D12's parameters (the same layout) and its straight element as three nodes (r, r_y).
        let (e, p) = prismatic_sample(&KernelKey { element: ElementKind::Beam2D12, ..*key }, rng, 0.0)?;
        let mid = [0.5 * (e[0] + e[6]), 0.5 * (e[1] + e[7])];
        let mut q = vec![e[0], e[1], e[4], e[5], mid[0], mid[1], e[4], e[5], e[6], e[7], e[10], e[11]];
        q.iter_mut().for_each(|v| *v += amplitude * rng.next());
        return Some((q, p));
    }
    if key.element == ElementKind::Beam3D3Q {
        // BE24's parameters (the same layout) and its straight element as three nodes (r, r_y, r_z).
        let (e, p) = prismatic_sample(&KernelKey { element: ElementKind::Beam3D24, ..*key }, rng, 0.0)?;
        let mid: Vec<f64> = (0..3).map(|i| 0.5 * (e[i] + e[12 + i])).collect();
        let mut q = [&e[0..3], &e[6..12], &mid, &e[6..12], &e[12..15], &e[18..24]].concat();
        q.iter_mut().for_each(|v| *v += amplitude * rng.next());
        return Some((q, p));
    }
    match (key.element, key.material) {
        (ElementKind::Beam2D12, MaterialKind::SvkIsotropic) => {
            let l = 0.3 + 0.05 * rng.next();
            let h = 0.02;
            let mut y = -0.5 * h * key.layers as f64 + 0.003 * rng.next();
            let layers: Vec<(f64, f64, f64, f64)> = (0..key.layers)
                .map(|_| {
                    let t = h * (1.0 + 0.3 * rng.next());
                    let b = (y, y + t, 1.0e9 * (2.0 + rng.next()), 0.8e9 * (2.0 + rng.next()));
                    y += t;
                    b
                })
                .collect();
            let p = beam2d12::param_vector(l, 0.05, &layers);
            let angle = 0.4 * rng.next();
            let mut e = beam2d12::straight_reference([0.1, -0.2], [angle.cos(), angle.sin()], l).to_vec();
            e.iter_mut().for_each(|v| *v += amplitude * rng.next());
            Some((e, p))
        }
        (ElementKind::Beam2D12, MaterialKind::SvkAnisotropic) => {
            // Distinct orthotropic plies turned in the x–y plane (normal z) so every entry of the planar
            // stiffness, C16 and C26 included, is non-zero; plane stress (for `PoissonSplit` their D0/Dv split).
            let l = 0.3 + 0.05 * rng.next();
            let h = 0.02;
            let mut y = -0.5 * h * key.layers as f64 + 0.003 * rng.next();
            let layers: Vec<(f64, f64, [f64; 6])> = (0..key.layers)
                .map(|_| {
                    let t = h * (1.0 + 0.3 * rng.next());
                    let ply = OrthotropicPly {
                        youngs_modulus: [1.0e10 * (4.0 + rng.next()), 1.0e9 * (2.0 + rng.next()), 1.0e9 * 2.0],
                        poisson_ratio: [0.25 + 0.05 * rng.next(), 0.25, 0.4],
                        shear_modulus: [0.8e9 * (2.0 + rng.next()), 1.5e9, 0.7e9],
                        density: 1500.0,
                    };
                    let c = planar_stiffness(&ply.element_stiffness(2, 90.0 * rng.next()), Plane::Stress);
                    let upper = voigt_upper(&c);
                    let b = (y, y + t, std::array::from_fn(|i| upper.get(i).copied().unwrap_or(0.0)));
                    y += t;
                    b
                })
                .collect();
            let p = if key.integration == super::Integration::PoissonSplit {
                // The same plies as their D0/Dv split.
                let split: Vec<_> = layers.iter().map(|&(b, t, c)| (b, t, from_upper3(&c))).collect();
                beam2d12::param_vector_poisson_split(l, 0.05, &split)
            } else {
                beam2d12::param_vector_anisotropic(l, 0.05, &layers)
            };
            let angle = 0.4 * rng.next();
            let mut e = beam2d12::straight_reference([0.1, -0.2], [angle.cos(), angle.sin()], l).to_vec();
            e.iter_mut().for_each(|v| *v += amplitude * rng.next());
            Some((e, p))
        }
        (ElementKind::Beam2D12 | ElementKind::Beam2D3Q, _) => None,
        (ElementKind::Beam3D24, _) => beam3d24_sample(key, rng, amplitude),
        (ElementKind::Beam3D3Q, _) => None,
        (ElementKind::Plate48, _) => plate48_sample(key, rng, amplitude),
    }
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

/// Beam3D24 samples: distinct layers (isotropic 3D Lamé pairs, or orthotropic plies turned about y so all 21
/// stiffness entries are non-zero; for `PoissonSplit` their D0/Dv split), a reference along a random direction
/// with a random cross-section orientation, every coordinate perturbed by `amplitude`.
fn beam3d24_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    use super::Integration;
    use crate::element::beam3d24::{self, upper21};
    let (l, width, h) = (0.3 + 0.05 * rng.next(), 0.04 + 0.01 * rng.next(), 0.02);
    let bounds = random_bounds(rng, key.layers, h, 0.003);
    let ply = |rng: &mut SampleRng| random_ply(rng, 1);
    let p = match (key.material, key.integration) {
        (MaterialKind::SvkIsotropic, Integration::Full) => {
            let layers: Vec<_> = bounds.iter().map(|&(b, t)| random_lame(rng, b, t)).collect();
            beam3d24::param_vector(l, width, &layers)
        }
        (MaterialKind::SvkAnisotropic, Integration::Full) => {
            let layers: Vec<_> = bounds.iter().map(|&(b, t)| (b, t, upper21(&ply(rng)))).collect();
            beam3d24::param_vector_anisotropic(l, width, &layers)
        }
        (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => {
            let layers: Vec<_> = bounds
                .iter()
                .map(|&(b, t)| {
                    let (d0, dv) = crate::material::poisson_split(&ply(rng));
                    (b, t, d0, upper21(&dv))
                })
                .collect();
            beam3d24::param_vector_poisson_split(l, width, &layers)
        }
        _ => return None,
    };
    let tangent = [1.0 + 0.3 * rng.next(), 0.4 * rng.next(), 0.4 * rng.next()];
    let normal = [0.5 * rng.next(), 1.0, 0.5 * rng.next()];
    let mut e = beam3d24::straight_reference([0.1, -0.2, 0.05], tangent, normal, l).to_vec();
    e.iter_mut().for_each(|v| *v += amplitude * rng.next());
    Some((e, p))
}

/// Plate48 samples: an a × b element (a ≈ 0.3, b ≈ 0.2) with distinct layers along z (isotropic 3D Lamé pairs,
/// or orthotropic plies turned about z so all 21 stiffness entries of each layer are non-zero; for
/// `PoissonSplit` their plane-stress D0/Dv split, see `element::plate48::plane_stress_split`), the flat
/// reference rotated by a random rotation, every coordinate perturbed by `amplitude`.
fn plate48_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    use super::Integration;
    use crate::element::plate48;
    let (a, b, h) = (0.3 + 0.05 * rng.next(), 0.2 + 0.05 * rng.next(), 0.01);
    let bounds = random_bounds(rng, key.layers, h, 0.002);
    let ply = |rng: &mut SampleRng| random_ply(rng, 2);
    let p = match (key.material, key.integration) {
        (MaterialKind::SvkIsotropic, Integration::Full) => {
            let layers: Vec<_> = bounds.iter().map(|&(b, t)| random_lame(rng, b, t)).collect();
            plate48::isotropic_params(a, b, &layers)
        }
        (MaterialKind::SvkAnisotropic, Integration::Full) => {
            let layers: Vec<_> = bounds.iter().map(|&(b, t)| (b, t, ply(rng))).collect();
            plate48::anisotropic_params(a, b, &layers)
        }
        (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => {
            let layers: Vec<_> = bounds
                .iter()
                .map(|&(b, t)| {
                    let (d0, dv) = plate48::plane_stress_split(&ply(rng));
                    (b, t, d0, dv)
                })
                .collect();
            plate48::split_params(a, b, &layers)
        }
        _ => return None,
    };
    // Random rotation: Rodrigues about a random axis.
    let mut u = [rng.next(), rng.next(), rng.next() + 1.5];
    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    u.iter_mut().for_each(|x| *x /= n);
    let (s, c) = (0.8 * rng.next()).sin_cos();
    let cross = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
    let frame: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| if i == j { c } else { 0.0 } + s * cross[i][j] + (1.0 - c) * u[i] * u[j])
    });
    let mut e = plate48::placed_reference([0.1, -0.2, 0.05], frame, a, b).to_vec();
    e.iter_mut().for_each(|v| *v += amplitude * rng.next());
    Some((e, p))
}

/// The symmetric 3 × 3 matrix from its row-major upper triangle.
fn from_upper3(u: &[f64; 6]) -> [[f64; 3]; 3] {
    [[u[0], u[1], u[2]], [u[1], u[3], u[4]], [u[2], u[4], u[5]]]
}

/// `layers` layer bounds of thickness h (±30%) stacked upwards from −hL/2 (shifted by up to ±`shift`).
fn random_bounds(rng: &mut SampleRng, layers: usize, h: f64, shift: f64) -> Vec<(f64, f64)> {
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
fn random_ply(rng: &mut SampleRng, normal: usize) -> [[f64; 6]; 6] {
    OrthotropicPly {
        youngs_modulus: [1.0e10 * (4.0 + rng.next()), 1.0e9 * (2.0 + rng.next()), 1.0e9 * (2.5 + rng.next())],
        poisson_ratio: [0.25 + 0.05 * rng.next(), 0.25, 0.35 + 0.05 * rng.next()],
        shear_modulus: [0.8e9 * (2.0 + rng.next()), 1.5e9, 0.7e9],
        density: 1500.0,
    }
    .element_stiffness(normal, 90.0 * rng.next())
}

/// An isotropic layer (bottom, top, λ, μ) with a random 3D Lamé pair.
fn random_lame(rng: &mut SampleRng, bottom: f64, top: f64) -> (f64, f64, f64, f64) {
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

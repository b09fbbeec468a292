//! General (curved or otherwise non-prismatic) stress-free references for the generic kernels: the map from an
//! element's parametric shape gradients to the gradients its material law sees.
//!
//! # What is computed
//!
//! Every generic kernel integrates over the element's parametric coordinates (Beam2D12: (x = ξl, y); BE24 and
//! Plate48: (x, y, z)) with the same quadrature points, weights and per-layer material blocks in both geometries.
//! At a point, with G the n_shape × d table of parametric shape derivatives ∂Sₖ/∂(x, y[, z]) — the table the
//! prismatic kernel uses — and ē0 the d × n_shape matrix of the reference coordinates e0:
//!
//! J0 = ē0 G = ∂X/∂(x, y[, z])  (the reference Jacobian),  J0 = R0 U (Gram–Schmidt: R0 orthonormal, U upper
//! triangular with a positive diagonal), G_loc = G U⁻¹, F_loc = ē G_loc, E_loc = ½(F_locᵀ F_loc − I),
//! S_loc from the layer law, weight × det U (= |det J0|).
//!
//! F_loc = F R0 with F = ∂r/∂X the deformation gradient (F = ē G J0⁻¹), so E_loc = R0ᵀ E R0 is the
//! Green–Lagrange strain of the global reference coordinates X rotated into the **local orthonormal frame R0 of
//! the reference gradients**: its first axis is the reference x-gradient (a beam's local tangent, a plate's
//! local x-direction), the second lies in the plane of the first two gradients (a Beam2D12's normal r_y; BE24
//! the cross-section's y; Plate48 the in-plane y), the third completes them (right-handed when J0 is, i.e.
//! when det J0 > 0). The layer stiffness C — given in the element's parametric axes exactly as for a prismatic
//! element — acts on E_loc in that frame: "fibre along the beam axis" means along the local tangent of a curved
//! beam. This is the consistent choice: an anisotropic C applied to the global E would rotate with nothing, and
//! the pull-back J0ᵀ E J0 to the parametric frame is a strain in non-orthonormal axes (it equals E_loc only
//! when J0 is orthonormal). Isotropic layers are unaffected by the frame (the energy is invariant under
//! R0). For a prismatic (rigidly placed, straight) e0, J0 = R0 and U = I: the general kernel is then the
//! prismatic one, which the tests check to 1e-12.
//!
//! Because F_loc = ē G_loc has the prismatic form with G replaced by G_loc, every formula of the prismatic
//! kernels (Q̄ = Σ w P G_locᵀ, K = Σ w (BᵀCB + geometric)) applies unchanged: the kernels are generic over a
//! `PointMap`, identity (`Prismatic`, compiled away) or `Curved`. No allocation per call.
//!
//! A degenerate reference (a zero or non-finite gradient, or J0 singular) maps to NaN, so the kernel output is
//! non-finite and the assembly reports the element, never a panic or a silently wrong number.

use nalgebra::SMatrix;

/// How a kernel turns the parametric shape-gradient table of a quadrature point into the table its law sees,
/// and the factor its weight takes.
pub(crate) trait PointMap<const D: usize, const NS: usize> {
    /// Maps `g` (rows: shape functions, columns: parametric derivatives) in place and returns the volume factor
    /// det U = |det J0| (NaN for a degenerate reference).
    fn map(&self, g: &mut SMatrix<f64, NS, D>) -> f64;
}

/// The prismatic reference: J0 orthonormal, nothing to map.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prismatic;

impl<const D: usize, const NS: usize> PointMap<D, NS> for Prismatic {
    #[inline(always)]
    fn map(&self, _g: &mut SMatrix<f64, NS, D>) -> f64 {
        1.0
    }
}

/// A general reference given by its element coordinates e0.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Curved<const D: usize, const NS: usize> {
    /// ē0: column k is the reference coordinate block k.
    e0: SMatrix<f64, D, NS>,
}

impl<const D: usize, const NS: usize> Curved<D, NS> {
    /// The reference from the element-order coordinates `e0` (block k at e0[D k .. D k + D]); missing entries
    /// read as NaN (never a panic).
    pub(crate) fn new(e0: &[f64]) -> Self {
        Curved { e0: SMatrix::from_fn(|i, k| e0.get(D * k + i).copied().unwrap_or(f64::NAN)) }
    }

    /// The reference coordinates that follow `prismatic` parameters in a general kernel's parameter vector.
    pub(crate) fn from_params(p: &[f64], prismatic: usize) -> Self {
        Self::new(p.get(prismatic..).unwrap_or(&[]))
    }
}

impl<const D: usize, const NS: usize> PointMap<D, NS> for Curved<D, NS> {
    #[inline(always)]
    fn map(&self, g: &mut SMatrix<f64, NS, D>) -> f64 {
        let j0 = self.e0 * *g;
        match upper_inverse(&j0) {
            Some((u_inv, det)) => {
                *g = *g * u_inv;
                det
            }
            None => {
                g.fill(f64::NAN);
                f64::NAN
            }
        }
    }
}

/// U of the Gram–Schmidt factorisation J = R U (R orthonormal, U upper triangular with a positive diagonal), or
/// `None` if a column of J is (numerically) dependent on the previous ones or not finite. U maps the reference's
/// parametric gradients to its local orthonormal frame (first axis along the first column): the frame every
/// general-geometry kernel and the probe strains use.
pub(crate) fn gram_schmidt_upper<const D: usize>(j: &SMatrix<f64, D, D>) -> Option<SMatrix<f64, D, D>> {
    let scale = j.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut q = SMatrix::<f64, D, D>::zeros();
    let mut u = SMatrix::<f64, D, D>::zeros();
    for c in 0..D {
        let mut v = j.column(c).into_owned();
        // Modified Gram–Schmidt against the previous axes.
        for a in 0..c {
            let r = q.column(a).dot(&v);
            u[(a, c)] = r;
            v -= q.column(a) * r;
        }
        let norm = v.norm();
        if !(norm.is_finite() && norm > 1e-12 * scale) {
            return None;
        }
        u[(c, c)] = norm;
        q.set_column(c, &(v / norm));
    }
    Some(u)
}

/// U⁻¹ and det U of [`gram_schmidt_upper`]'s factor.
fn upper_inverse<const D: usize>(j: &SMatrix<f64, D, D>) -> Option<(SMatrix<f64, D, D>, f64)> {
    let u = gram_schmidt_upper(j)?;
    // Back substitution column by column: U X = I.
    let mut inv = SMatrix::<f64, D, D>::zeros();
    for c in 0..D {
        for r in (0..=c).rev() {
            let mut s = if r == c { 1.0 } else { 0.0 };
            for k in r + 1..=c {
                s -= u[(r, k)] * inv[(k, c)];
            }
            inv[(r, c)] = s / u[(r, r)];
        }
    }
    let det: f64 = (0..D).map(|i| u[(i, i)]).product();
    Some((inv, det))
}

#[cfg(test)]
mod tests {
    //! The general kernels of all three elements: equal to the prismatic kernel for a straight, rigidly placed
    //! e0; Jacobian = central differences and force = energy gradient (tolerances in
    //! [`checks`](crate::kernel::generic::checks)); zero force at e = e0 and under finite rigid motion of a
    //! curved e0.

    use super::*;
    use crate::kernel::generic::checks::{Rng, assert_force_is_energy_gradient, assert_jacobian_matches_fd, max_abs};
    use crate::kernel::samples::{SampleRng, sample};
    use crate::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, MaterialKind, generic};
    use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

    /// Every general key the generic kernels serve: Beam2D12 svk / svk_aniso full; BE24 and Plate48 svk full,
    /// svk_aniso full and poisson_split; every key of the continuum kernel (hyperelastic laws, SVK reduced);
    /// 1 and 3 layers.
    fn keys() -> Vec<KernelKey> {
        let mut v = Vec::new();
        for layers in [1, 3] {
            for (element, material, integration) in [
                (ElementKind::Beam2D12, MaterialKind::SvkIsotropic, Integration::Full),
                (ElementKind::Beam2D12, MaterialKind::SvkAnisotropic, Integration::Full),
                (ElementKind::Beam3D24, MaterialKind::SvkIsotropic, Integration::Full),
                (ElementKind::Beam3D24, MaterialKind::SvkAnisotropic, Integration::Full),
                (ElementKind::Beam3D24, MaterialKind::SvkAnisotropic, Integration::PoissonSplit),
                (ElementKind::Plate48, MaterialKind::SvkIsotropic, Integration::Full),
                (ElementKind::Plate48, MaterialKind::SvkAnisotropic, Integration::Full),
                (ElementKind::Plate48, MaterialKind::SvkAnisotropic, Integration::PoissonSplit),
            ] {
                v.push(KernelKey { element, material, integration, layers, geometry: Geometry::General, column: None });
            }
        }
        v.extend(crate::kernel::generic::continuum::tests::served_keys(Geometry::General));
        v
    }

    /// The general kernel for `key` and its prismatic twin.
    fn kernels(key: &KernelKey) -> (std::sync::Arc<dyn ElementKernel>, std::sync::Arc<dyn ElementKernel>) {
        let general = generic(*key).expect("a general generic kernel");
        let prismatic = generic(KernelKey { geometry: Geometry::Prismatic, ..*key }).expect("a prismatic kernel");
        (general, prismatic)
    }

    fn dim(key: &KernelKey) -> usize {
        key.element.dim()
    }

    /// Position blocks of the element (the only coordinates a translation moves): each node's first.
    fn positions(key: &KernelKey) -> Vec<usize> {
        let facts = crate::element::BodyKind::of_element(key.element).expect("registered").facts();
        (0..facts.nodes).map(|n| n * facts.node_vectors).collect()
    }

    /// A rigid rotation (2D: about z) applied to every block, and a translation of the position blocks.
    fn rigid(key: &KernelKey, e: &[f64], r: &Matrix3<f64>, t: [f64; 3]) -> Vec<f64> {
        let d = dim(key);
        let mut out = e.to_vec();
        for (k, block) in out.chunks_mut(d).enumerate() {
            let v = Vector3::new(block[0], block[1], if d == 3 { block[2] } else { 0.0 });
            let w = r * v;
            let shift = if positions(key).contains(&k) { t } else { [0.0; 3] };
            for i in 0..d {
                block[i] = w[i] + shift[i];
            }
        }
        out
    }

    /// The shared curved sample reference ([`crate::kernel::samples::curved_reference`]).
    fn curved(key: &KernelKey, e0: &[f64]) -> Vec<f64> {
        crate::kernel::samples::curved_reference(key.element, e0)
    }

    /// The prismatic twin of a general key (its samples are the straight references).
    fn prismatic_key(key: &KernelKey) -> KernelKey {
        KernelKey { geometry: Geometry::Prismatic, ..*key }
    }

    /// Prismatic parameters followed by e0.
    fn with_reference(p: &[f64], e0: &[f64]) -> Vec<f64> {
        p.iter().chain(e0).copied().collect()
    }

    fn eval(k: &dyn ElementKernel, e: &[f64], p: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = k.n_coords();
        let (mut q, mut kk) = (vec![0.0; n], vec![0.0; n * n]);
        k.force_jacobian(e, p, &mut q, &mut kk);
        (q, kk)
    }

    #[test]
    fn keys_names_and_parameter_layout() {
        for key in keys() {
            let (general, prismatic) = kernels(&key);
            assert_eq!(general.key(), key);
            assert!(key.to_string().ends_with("-general"), "{key}");
            assert_eq!(general.n_params(), prismatic.n_params() + prismatic.n_coords(), "{key}");
            assert_eq!(general.n_coords(), prismatic.n_coords());
        }
    }

    /// A straight e0 placed by a random rigid motion (the sample reference, rotated in 3D for the spatial
    /// elements): general == prismatic for Q and K on deformed states, relative 1e-12 to the largest entry.
    #[test]
    fn straight_reference_equals_prismatic() {
        let mut rng = SampleRng::new(0x51ce_cafe_0bad_f00d);
        for key in keys() {
            let (general, prismatic) = kernels(&key);
            let mut worst = (0.0f64, 0.0f64);
            for _ in 0..4 {
                let (e0, p) = sample(&prismatic_key(&key), &mut rng, 0.0).expect("sample");
                let e: Vec<f64> = e0.iter().map(|v| v + 0.05 * rng.next()).collect();
                let pg = with_reference(&p, &e0);
                let (q1, k1) = eval(prismatic.as_ref(), &e, &p);
                let (q2, k2) = eval(general.as_ref(), &e, &pg);
                let (sq, sk) = (max_abs(&q1), max_abs(&k1));
                let dq = q1.iter().zip(&q2).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / sq;
                let dk = k1.iter().zip(&k2).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / sk;
                assert!(dq <= 1e-12 && dk <= 1e-12, "{key}: Q rel {dq:e}, K rel {dk:e}");
                worst = (worst.0.max(dq), worst.1.max(dk));
            }
            println!("{key}: general vs prismatic, max rel difference Q {:.1e}, K {:.1e}", worst.0, worst.1);
        }
    }

    /// On a curved reference: K = central differences of Q, Q = central differences of the energy.
    #[test]
    fn curved_jacobian_and_energy_gradient() {
        let mut rng = SampleRng::new(0x0123_4567_89ab_cdef);
        let mut fd = Rng(0x9E37_79B9_7F4A_7C15);
        for key in keys() {
            let (general, _) = kernels(&key);
            let (e0, p) = sample(&prismatic_key(&key), &mut rng, 0.0).expect("sample");
            let e0 = curved(&key, &e0);
            let pg = with_reference(&p, &e0);
            let label = format!("{key} (curved)");
            for _ in 0..2 {
                let e: Vec<f64> = e0.iter().map(|v| v + 0.1 * fd.next()).collect();
                assert_jacobian_matches_fd(general.as_ref(), &e, &pg, &label);
                let energy = |x: &[f64]| super::super::energy(&key, x, &pg).expect("energy");
                assert_force_is_energy_gradient(general.as_ref(), energy, &e, &pg, &label);
            }
        }
    }

    /// A curved reference is stress-free: Q(e0) = 0, and Q = 0 under finite rigid motions of it (rotation up to
    /// 2.3 rad, translation), relative 1e-10 to the force of a 1% stretch of the same reference; zero energy.
    #[test]
    fn curved_reference_is_stress_free_under_rigid_motion() {
        let mut rng = SampleRng::new(0x7777_1234_5678_9abc);
        for key in keys() {
            let (general, _) = kernels(&key);
            let (e0, p) = sample(&prismatic_key(&key), &mut rng, 0.0).expect("sample");
            let e0 = curved(&key, &e0);
            let pg = with_reference(&p, &e0);
            let stretched: Vec<f64> = e0.iter().map(|v| 1.01 * v).collect();
            let scale = max_abs(&eval(general.as_ref(), &stretched, &pg).0);
            // The reference is genuinely not prismatic: the prismatic kernel sees it strained.
            let (_, prismatic) = kernels(&key);
            assert!(max_abs(&eval(prismatic.as_ref(), &e0, &p).0) > 1e-2 * scale, "{key}: curved e0 is prismatic");
            let axis = |a: [f64; 3]| Unit::new_normalize(Vector3::from(a));
            let motions: Vec<(Matrix3<f64>, [f64; 3])> = if dim(&key) == 2 {
                vec![
                    (Matrix3::identity(), [0.0; 3]),
                    (*Rotation3::from_axis_angle(&Vector3::z_axis(), 2.3).matrix(), [1.5, -0.7, 0.0]),
                ]
            } else {
                vec![
                    (Matrix3::identity(), [0.0; 3]),
                    (*Rotation3::from_axis_angle(&axis([0.3, -1.0, 0.5]), 2.3).matrix(), [1.5, -0.7, 0.4]),
                    (*Rotation3::from_axis_angle(&axis([1.0, 1.0, 1.0]), -1.1).matrix(), [0.0, 3.0, -2.0]),
                ]
            };
            for (r, t) in motions {
                let e = rigid(&key, &e0, &r, t);
                let (q, _) = eval(general.as_ref(), &e, &pg);
                assert!(max_abs(&q) <= 1e-10 * scale, "{key}: |Q| = {:e} vs {scale:e}", max_abs(&q));
                let u = super::super::energy(&key, &e, &pg).expect("energy");
                // A hyperelastic energy c10 (J^(−2/3) I1 − 3) cancels 3 − 3 at a rigid state: |U| ~ μ V ε_mach
                // (≈ 1e-10 J for the samples), not the exact zero of SVK's quadratic ½ S:E.
                let bound = if key.material.is_hyperelastic() { 1e-12 } else { 1e-16 };
                assert!(u.abs() <= bound * scale, "{key}: U = {u:e}");
            }
        }
    }

    /// The map itself: for J = R U with a known U the factor is recovered, and a degenerate J gives NaN.
    #[test]
    fn gram_schmidt_factor() {
        let r = *Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.2, 1.0, -0.4)), 0.9).matrix();
        let u = Matrix3::new(1.3, 0.2, -0.1, 0.0, 0.8, 0.3, 0.0, 0.0, 1.1);
        let (inv, det) = upper_inverse(&(r * u)).expect("regular");
        assert!((det - 1.3 * 0.8 * 1.1).abs() < 1e-14);
        assert!((u * inv - Matrix3::identity()).abs().max() < 1e-14);
        let singular = Matrix3::new(1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert!(upper_inverse(&singular).is_none());
        let mut g = SMatrix::<f64, 2, 3>::zeros();
        let c: Curved<3, 2> = Curved::new(&[f64::NAN; 6]);
        assert!(c.map(&mut g).is_nan() && g[(0, 0)].is_nan());
    }
}

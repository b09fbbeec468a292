//! A test kernel: a 1-D nonlinear spring between two coordinates, for the assembly and solver tests (its
//! force, tangent, limit load and failure are known in closed form).

use crate::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, KernelOrigin, MaterialKind};

/// 1-D nonlinear spring between two coordinates; params (L, k, c, break), d = e1 − e0 − L: tension
/// T(d) = k d + c d³ for c ≥ 0 (stiffening), T(d) = k d / (1 + |c| d²) for c < 0 (softening, limit load
/// k / (2√|c|) at d = 1/√|c|); NaN once d > break.
pub(crate) struct Spring;
impl ElementKernel for Spring {
    fn key(&self) -> KernelKey {
        KernelKey {
            element: ElementKind::Beam2D12,
            material: MaterialKind::SvkIsotropic,
            integration: Integration::Full,
            layers: 1,
            geometry: Geometry::Prismatic,
            column: None,
        }
    }
    fn origin(&self) -> KernelOrigin {
        KernelOrigin::Generic
    }
    fn n_coords(&self) -> usize {
        2
    }
    fn n_params(&self) -> usize {
        4
    }
    fn force(&self, e: &[f64], p: &[f64], q: &mut [f64]) {
        let d = e[1] - e[0] - p[0];
        let t = if d > p[3] {
            f64::NAN
        } else if p[2] >= 0.0 {
            p[1] * d + p[2] * d * d * d
        } else {
            p[1] * d / (1.0 - p[2] * d * d)
        };
        q[0] = -t;
        q[1] = t;
    }
    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        self.force(e, p, q);
        let d = e[1] - e[0] - p[0];
        let s = if p[2] >= 0.0 {
            p[1] + 3.0 * p[2] * d * d
        } else {
            let a = -p[2];
            p[1] * (1.0 - a * d * d) / ((1.0 + a * d * d) * (1.0 + a * d * d))
        };
        k.copy_from_slice(&[s, -s, -s, s]);
    }
}

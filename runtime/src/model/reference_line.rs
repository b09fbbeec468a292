//! The stress-free reference line of a beam body, and of the x-direction lines of a cylindrical plate panel: a
//! straight line or a circular arc, written once for Beam2D12 (x–y plane), Beam3D24 (the arc in the x–y plane,
//! width along z) and Plate48 (the arc in the x–z plane, straight along y). Every curved body runs on the
//! general-geometry kernels, whose parameters end with the element's reference coordinates e0: these nodal
//! blocks are that e0, and [`Element::gravity_force`](crate::element::Element::gravity_force) weighs the
//! self-weight with its volume measure det J0.

use crate::kernel::Geometry;

/// The body's reference line (its laminate mid-surface y = 0) in the stress-free configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReferenceLine {
    /// Straight along +x from the origin: material point (x, y) at (x, y).
    Straight,
    /// Circular arc of radius `radius` (m) in the x–y plane, starting at the origin along +x and bending towards
    /// +y (centre (0, R)). The body's x is the arc length s; the material point (s, y) sits at
    /// c(s) + y n(s) with θ = s/R, c = (R sin θ, R(1 − cos θ)), tangent t = (cos θ, sin θ) and normal
    /// n = (−sin θ, cos θ) (pointing to the centre; the straight line's +y). A node's reference block is
    /// r = c + y n, r_x = ∂r/∂s = (1 − y/R) t, r_y = n. The elements interpolate these nodal values with their
    /// cubic Hermite shape functions, so the element's reference is that interpolated curve (a circle to
    /// O((l_e/R)⁴) in position), which is also the stress-free state. Its normal r_y is linear between the unit
    /// nodal normals, so mid-element it is shorter, cos(θ_e/2) with θ_e = l_e/R: the reference section is up to
    /// θ_e²/8 thinner there (1% at 18° per element, 2e-4 at 2.25°), which the volume, mass and stiffness follow.
    ///
    /// The spatial elements use the same arc in their own plane: Beam3D24 in the x–y plane with r_z = ẑ (the
    /// width), Plate48 in the x–z plane (bending towards +z, r_y = ŷ along the straight generator, r_z = the
    /// surface normal) — see [`spatial_node`](Self::spatial_node).
    Arc {
        /// Radius R > 0 (m).
        radius: f64,
    },
}

/// Why a curved laminate (any element) cannot be connection type 2: its layers share nodes along offset
/// surfaces, whose gradients cannot match the neighbouring elements' shifted fields and the interface ties at
/// once on an interpolated arc (the same limit as curved beam2d bodies).
pub(crate) const CURVED_TYPE2: &str = "a curved laminate takes connection \"type1\" (any continuity and \
    layer_elements); connection \"type2\" with more than one layer is not available curved";

/// The plane a spatial element's reference line lies in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArcPlane {
    /// Beam3D24: the arc in the x–y plane (normal r_y in it), r_z = ẑ.
    XY,
    /// Plate48: the arc in the x–z plane (normal r_z in it), r_y = ŷ.
    XZ,
}

impl ReferenceLine {
    /// Volume per unit arc length and width of the slab between normal offsets `bottom` and `top` of the true
    /// body: t − b straight, ∫ (1 − y/R) dy = (t − b) − (t² − b²)/(2R) on an arc (y towards the centre). The
    /// elements' interpolated reference is up to θ_e²/8 thinner mid-element (see [`ReferenceLine::Arc`]).
    pub fn slab_volume_factor(&self, bottom: f64, top: f64) -> f64 {
        match *self {
            ReferenceLine::Straight => top - bottom,
            ReferenceLine::Arc { radius } => (top - bottom) - (top * top - bottom * bottom) / (2.0 * radius),
        }
    }

    /// The line given by an optional radius (a scene's `body.radius`): `None` is straight.
    pub fn from_radius(radius: Option<f64>) -> Self {
        radius.map_or(ReferenceLine::Straight, |radius| ReferenceLine::Arc { radius })
    }

    /// Whether the line is curved (needs a general-geometry kernel).
    pub fn is_curved(&self) -> bool {
        matches!(self, ReferenceLine::Arc { .. })
    }

    /// An error message when a body cannot be built on this line with a kernel of reference geometry
    /// `geometry`: a non-positive or non-finite radius, or a curved line with a prismatic kernel (which would
    /// take the curved reference for a straight one and report stresses in the stress-free state).
    pub fn check(&self, geometry: Geometry) -> Result<(), String> {
        match *self {
            ReferenceLine::Arc { radius } if !(radius.is_finite() && radius > 0.0) => {
                Err(format!("the arc radius must be positive and finite, got {radius}"))
            }
            ReferenceLine::Arc { .. } if geometry != Geometry::General => {
                Err(format!("a curved body needs a general-geometry kernel, got a {geometry:?} one"))
            }
            _ => Ok(()),
        }
    }

    /// Nodal reference block [r, r_x, r_y] of the material point at (s, y).
    pub fn node_reference(&self, s: f64, y: f64) -> [f64; 6] {
        match *self {
            ReferenceLine::Straight => [s, y, 1.0, 0.0, 0.0, 1.0],
            ReferenceLine::Arc { radius } => {
                let (sin, cos) = (s / radius).sin_cos();
                let (t, n) = ([cos, sin], [-sin, cos]);
                let stretch = 1.0 - y / radius;
                [radius * sin + y * n[0], radius * (1.0 - cos) + y * n[1], stretch * t[0], stretch * t[1], n[0], n[1]]
            }
        }
    }

    /// Nodal reference block [r, r_x, r_y, r_z] ∈ R¹² of a Beam3D24 or Plate48 node on the line at arc length
    /// `s` (normal offset 0), with `across` its coordinate along the straight direction (beam: 0, the width
    /// centre; plate: y). The planar block [c, t, n] of [`node_reference`](Self::node_reference) is placed in
    /// `plane`; the triad (t, n, ẑ) resp. (t, ŷ, n) is right-handed and orthonormal.
    pub fn spatial_node(&self, plane: ArcPlane, s: f64, across: f64) -> [f64; 12] {
        let [cx, cy, tx, ty, nx, ny] = self.node_reference(s, 0.0);
        match plane {
            ArcPlane::XY => [cx, cy, across, tx, ty, 0.0, nx, ny, 0.0, 0.0, 0.0, 1.0],
            ArcPlane::XZ => [cx, across, cy, tx, 0.0, ty, 0.0, 1.0, 0.0, nx, 0.0, ny],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slab volume of an arc is the annular sector's: between radii R − t and R − b (y towards the centre),
    /// area per unit angle ((R − b)² − (R − t)²)/2, per unit arc length of the reference line divided by R.
    #[test]
    fn slab_volume_is_the_annular_sector() {
        let (r, b, t) = (0.5, -0.012, 0.02);
        let sector = ((r - b) * (r - b) - (r - t) * (r - t)) / (2.0 * r);
        let arc = ReferenceLine::Arc { radius: r }.slab_volume_factor(b, t);
        assert!((arc - sector).abs() < 1e-15, "{arc} vs {sector}");
        assert_eq!(ReferenceLine::Straight.slab_volume_factor(b, t), t - b);
    }
}

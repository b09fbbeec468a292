//! `[body]`: one laminated body meshed along x (and y for plates), with its element choices.

use super::{Connection, Continuity, Integration, KernelChoice, Layup, SupportLayers};

/// `body.element`: the element family the body is meshed with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// Planar fully parameterized beam (Beam2D12, 12 coordinates); layers stack along y, points are [x, y].
    Beam2d,
    /// Planar three-node beam with quadratic interpolation (Beam2D3Q, Nachbagauer et al. 2011, 12 coordinates
    /// per element over 2N + 1 nodes): converges far faster in bending than Beam2D12; points are [x, y].
    Beam2d3q,
    /// Spatial fully parameterized beam (BE24, Shabana & Yakoub 2001, 24 coordinates); layers stack along y,
    /// the width runs along z, points are [x, y, z].
    Beam3d,
    /// Spatial three-node beam with quadratic interpolation (Beam3D3Q, Nachbagauer, Gruber & Gerstmayr 2013;
    /// Chrono's ANCF 3333; 27 coordinates per element over 2N + 1 nodes): converges far faster in bending than
    /// BE24; layers stack along y, the width runs along z, points are [x, y, z].
    Beam3d3q,
    /// Fully parameterized plate (Mikkola & Shabana 2003, 48 coordinates); layers stack along z, points are
    /// [x, y, z] on [0, L] × [0, W].
    Plate,
}

impl BodyKind {
    /// The name used in scene files (`"beam2d"`, …).
    pub fn name(self) -> &'static str {
        match self {
            BodyKind::Beam2d => "beam2d",
            BodyKind::Beam2d3q => "beam2d3q",
            BodyKind::Beam3d => "beam3d",
            BodyKind::Beam3d3q => "beam3d3q",
            BodyKind::Plate => "plate",
        }
    }

    /// Components of points and vectors (2 for beam2d, 3 otherwise).
    pub fn dimension(self) -> usize {
        match self {
            BodyKind::Beam2d | BodyKind::Beam2d3q => 2,
            BodyKind::Beam3d | BodyKind::Beam3d3q | BodyKind::Plate => 3,
        }
    }

    /// The integration a body of this kind with St. Venant–Kirchhoff layers (isotropic or orthotropic) uses
    /// when none is given: the Poisson-locking remedy [`Integration::PoissonSplit`] for every element (beam2d:
    /// bending with E in plane stress and E/(1 − ν²) in plane strain, where `full` is too stiff by 1/(1 − ν²)
    /// and more). Hook for other laws: a layup whose law needs its own scheme (the hyperelastic laws: plane
    /// strain and their volumetric point sets) picks it in [`Body::integration_kind`], not here.
    pub fn default_integration(self) -> Integration {
        match self {
            BodyKind::Beam2d | BodyKind::Beam2d3q | BodyKind::Beam3d | BodyKind::Beam3d3q | BodyKind::Plate => {
                Integration::PoissonSplit
            }
        }
    }
}

/// `body.elements`: an element count along x (beams), or `[nx, ny]` (plates).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elements {
    /// `elements = n`: n elements along x (1 ..= [`MAX_COUNT`](super::MAX_COUNT)).
    Count(usize),
    /// `elements = [nx, ny]`: an nx × ny grid of plate elements.
    Grid([usize; 2]),
}

/// `body.layer_elements`: how layers become elements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LayerElements {
    /// `combined` for connection type 1, `separate` for type 2.
    #[default]
    Auto,
    /// One element per column: for C1 the multi-layer element integrating every layer, for C0 (beam2d) the C0
    /// column kernel on the column's own coordinates. Connection type 1 only.
    Combined,
    /// Every layer its own single-layer elements, tied by constraint rows.
    Separate,
}

/// `[body]`: geometry, mesh, layup and element choices. [`Body::new`] gives the scene file's defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// `element`: the element family.
    pub kind: BodyKind,
    /// `length`: size along x, m (> 0); for a curved body the arc length of its reference line.
    pub length: f64,
    /// `width`: m (> 0). Beams: out-of-plane size (z); plates: size along y.
    pub width: f64,
    /// `radius`: m (> 0, larger than half the laminate thickness); `None` = straight (default). beam2d and
    /// beam3d: the reference line is a circular arc of this radius in the x–y plane, starting at the origin along
    /// +x and bending towards +y; material points are [s, y(, z)] with s the arc length. plate: a cylindrical
    /// panel, every x-line an arc in the x–z plane bending towards +z. Connection type 1, or a single layer.
    pub radius: Option<f64>,
    /// `elements`: a count along x for beams, `[nx, ny]` for plates.
    pub elements: Elements,
    /// `integration`: `None` (default) picks [`Body::integration_kind`]'s default. `full` and `reduced` serve
    /// every law; `poisson_split` SVK layers of every element; `sri` and `fbar` hyperelastic layers.
    pub integration: Option<Integration>,
    /// `kernel`: which element kernel evaluates forces and Jacobians (default [`KernelChoice::Auto`]).
    pub kernel: KernelChoice,
    /// `connection`: how multi-layer elements form the body (default [`Connection::Type1`]).
    pub connection: Connection,
    /// `continuity`: between neighbouring layers (default [`Continuity::C1`]).
    pub continuity: Continuity,
    /// `layer_elements`: how layers become elements (default [`LayerElements::Auto`]).
    pub layer_elements: LayerElements,
    /// `layer_supports`: which layers a support holds when layers are separate elements (`None`, the default:
    /// [`SupportLayers::EveryLayer`] for type 2, [`SupportLayers::Reference`] for type 1). Only for layers with
    /// their own fields (separate layer elements, type 2, or C0).
    pub layer_supports: Option<SupportLayers>,
    /// `[[body.layers]]`: the layers, bottom (lowest y, plates z) to top; the reference surface y = 0 (z = 0)
    /// is the laminate's mid-surface.
    pub layup: Layup,
}

impl Body {
    /// A straight body of `kind`, `length` × `width` (m), meshed with `elements`, layup `layup`, and the scene
    /// defaults for everything else.
    pub fn new(kind: BodyKind, length: f64, width: f64, elements: Elements, layup: Layup) -> Self {
        Body {
            kind,
            length,
            width,
            radius: None,
            elements,
            integration: None,
            kernel: KernelChoice::Auto,
            connection: Connection::Type1,
            continuity: Continuity::C1,
            layer_elements: LayerElements::Auto,
            layer_supports: None,
            layup,
        }
    }

    /// The integration used: [`Body::integration`] or the default — the kind's
    /// ([`BodyKind::default_integration`]) for SVK layups; for a layup of hyperelastic layers only `full` on
    /// beam2d and the volumetric-locking remedy `sri` on beam3d and plate (as `poisson_split` is for SVK).
    pub fn integration_kind(&self) -> Integration {
        let hyperelastic =
            !self.layup.is_empty() && self.layup.layers.iter().all(|l| l.material.hyperelastic().is_some());
        match self.integration {
            Some(integration) => integration,
            None if hyperelastic && self.kind.dimension() != 2 => Integration::Sri,
            None if hyperelastic => Integration::Full,
            None => self.kind.default_integration(),
        }
    }

    /// Total laminate thickness H = Σ h_k, m.
    pub fn total_thickness(&self) -> f64 {
        self.layup.total_thickness()
    }

    /// Element count along x (for a plate, nx).
    pub fn elements_along_x(&self) -> usize {
        match self.elements {
            Elements::Count(n) => n,
            Elements::Grid([nx, _]) => nx,
        }
    }

    /// Components of points and vectors in this body (2 for beam2d, 3 otherwise).
    pub fn dimension(&self) -> usize {
        self.kind.dimension()
    }
}

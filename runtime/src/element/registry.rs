//! The registry: the one list of the elements a problem can name. Each line gives a [`BodyKind`] variant, its
//! scene name (`body.element`) and the [`Element`] type that implements it; the macro turns the list into the
//! enum, its names and the one `match` from a kind to code generic over the element ([`BodyKind::dispatch`]).
//! Everything the problem, its validation and the pipeline want to know about an element (dimension, surface
//! directions, stacking axis, section moments, C0 columns) is asked of the element's trait implementation
//! through [`BodyKind::facts`], never matched on a kind.

use super::{Beam2d3q, Beam2d12, Beam3d3q, Beam3d24, Element, Plate48};
use crate::kernel::{ElementKind, Integration};

/// Code generic over the element type, run for the element a [`BodyKind`] names ([`BodyKind::dispatch`]).
pub trait ElementFn {
    /// What the code returns.
    type Output;
    /// Run the code for element `E`.
    fn call<E: Element>(self) -> Self::Output;
}

/// Code generic over the element type and its fixed sizes, run for the element a [`BodyKind`] names
/// ([`BodyKind::dispatch_sized`]): `D` = [`Element::DIM`], `NS` = [`Element::N_SHAPE`], `NC` = D · NS
/// coordinates and `NV` = D (D + 1) / 2 Voigt strain components. Stable Rust cannot write `E::DIM` as a const
/// argument inside generic code, so the registry spells the sizes once for each concrete element type.
pub trait SizedElementFn {
    /// What the code returns.
    type Output;
    /// Run the code for element `E` with its sizes.
    fn call<E: Element, const D: usize, const NS: usize, const NC: usize, const NV: usize>(self) -> Self::Output;
}

/// Defines [`BodyKind`] from the registry's list: the enum, `ALL`, `NAMES`, `name`, `of_element`, `dispatch`
/// and `dispatch_sized`.
macro_rules! registry {
    ($($(#[$doc:meta])* $variant:ident => $name:literal, $element:ty;)+) => {
        /// `body.element`: the element family the body is meshed with (scene names in [`BodyKind::NAMES`]).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum BodyKind {
            $($(#[$doc])* $variant),+
        }

        impl BodyKind {
            /// Every kind, in registry order.
            pub const ALL: &'static [BodyKind] = &[$(BodyKind::$variant),+];
            /// The scene names, in registry order.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The name used in scene files and reports (`"beam2d"`, …).
            pub fn name(self) -> &'static str {
                match self {
                    $(BodyKind::$variant => $name),+
                }
            }

            /// The registered kind whose element has kernel kind `kind` (the first, in registry order).
            pub fn of_element(kind: ElementKind) -> Option<BodyKind> {
                $(if <$element as Element>::KIND == kind {
                    return Some(BodyKind::$variant);
                })+
                None
            }

            /// Run `f` for this kind's element type: the one place a kind becomes a type.
            pub fn dispatch<F: ElementFn>(self, f: F) -> F::Output {
                match self {
                    $(BodyKind::$variant => f.call::<$element>()),+
                }
            }

            /// Run `f` for this kind's element type with its fixed sizes ([`SizedElementFn`]).
            pub fn dispatch_sized<F: SizedElementFn>(self, f: F) -> F::Output {
                match self {
                    $(BodyKind::$variant => f.call::<
                        $element,
                        { <$element as Element>::DIM },
                        { <$element as Element>::N_SHAPE },
                        { <$element as Element>::DIM * <$element as Element>::N_SHAPE },
                        { <$element as Element>::DIM * (<$element as Element>::DIM + 1) / 2 },
                    >()),+
                }
            }
        }
    };
}

registry! {
    /// Planar fully parameterized beam (Beam2D12, 12 coordinates); layers stack along y, points are [x, y].
    Beam2d => "beam2d", Beam2d12;
    /// Planar three-node beam with quadratic interpolation (Beam2D3Q, Nachbagauer et al. 2011, 12 coordinates
    /// per element over 2N + 1 nodes): converges far faster in bending than Beam2D12; points are [x, y].
    Beam2d3q => "beam2d3q", Beam2d3q;
    /// Spatial fully parameterized beam (BE24, Shabana & Yakoub 2001, 24 coordinates); layers stack along y,
    /// the width runs along z, points are [x, y, z].
    Beam3d => "beam3d", Beam3d24;
    /// Spatial three-node beam with quadratic interpolation (Beam3D3Q, Nachbagauer, Gruber & Gerstmayr 2013;
    /// Chrono's ANCF 3333; r, r_y, r_z at 2N + 1 nodes): converges far faster in bending than BE24; points are
    /// [x, y, z].
    Beam3d3q => "beam3d3q", Beam3d3q;
    /// Fully parameterized plate (Mikkola & Shabana 2003, 48 coordinates); layers stack along z, points are
    /// [x, y, z] on [0, L] × [0, W].
    Plate => "plate", Plate48;
}

/// What the problem, its validation and the pipeline ask of a body's element, read off its [`Element`]
/// implementation ([`ElementFacts::of`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ElementFacts {
    /// The kernel element kind.
    pub kind: ElementKind,
    /// Components of points and vectors (2: planar).
    pub dim: usize,
    /// Directions the body's cells span (1: a beam meshed along x; 2: a plate meshed along x and y, with edges
    /// `y=0`, `y=W`, `simply_supported` supports and an `[nx, ny]` grid).
    pub surface_dims: usize,
    /// The stacking axis of layers in local points and in space (beams 1 = y, plates 2 = z).
    pub normal_axis: usize,
    /// Nodes per element.
    pub nodes: usize,
    /// Vectors per node (r and its gradients).
    pub node_vectors: usize,
    /// Whether the element defines a cross-section moment and rotation (moment loads, rotation probes).
    pub section_moments: bool,
    /// Whether connection-type-1, C0 column kernels exist for it.
    pub c0_columns: bool,
}

/// The geometric class of a body, which decides its material coordinates and what its boundary is: what
/// code that depends on the body's geometry (point checks, visualisation meshes, messages) matches on, so that
/// an element of an existing class needs no new arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyShape {
    /// A planar beam: points [x, y], layers along y.
    PlanarBeam,
    /// A spatial beam: points [x, y, z], layers along y, the width along z.
    SpatialBeam,
    /// A plate (two surface directions): points [x, y, z] on [0, L] × [0, W], layers along z.
    Plate,
}

impl ElementFacts {
    /// The body's geometric class: planar when 2D, a plate when its cells span two directions.
    pub fn shape(&self) -> BodyShape {
        match (self.dim, self.surface_dims) {
            (2, _) => BodyShape::PlanarBeam,
            (_, 2) => BodyShape::Plate,
            _ => BodyShape::SpatialBeam,
        }
    }

    /// The facts of element `E`.
    pub fn of<E: Element>() -> Self {
        let element = E::sized(1.0, 1.0, [1, 1]);
        ElementFacts {
            kind: E::KIND,
            dim: E::KIND.dim(),
            surface_dims: E::SURFACE_DIMS,
            normal_axis: E::NORMAL_AXIS,
            nodes: element.corners().len(),
            node_vectors: element.node_vectors().len(),
            section_moments: E::SECTION_MOMENTS,
            c0_columns: E::KIND.has_c0_columns(),
        }
    }
}

impl BodyKind {
    /// The kind with scene name `name`.
    pub fn from_name(name: &str) -> Option<BodyKind> {
        BodyKind::ALL.iter().copied().find(|k| k.name() == name)
    }

    /// The scene names of the kinds whose element has `fact`, joined by " / " (for messages: `"beam3d"`).
    pub fn names_with(fact: impl Fn(&ElementFacts) -> bool) -> String {
        let names: Vec<&str> = BodyKind::ALL.iter().filter(|k| fact(&k.facts())).map(|k| k.name()).collect();
        names.join(" / ")
    }

    /// The facts of this kind's element.
    pub fn facts(self) -> ElementFacts {
        struct Facts;
        impl ElementFn for Facts {
            type Output = ElementFacts;
            fn call<E: Element>(self) -> ElementFacts {
                ElementFacts::of::<E>()
            }
        }
        self.dispatch(Facts)
    }

    /// Components of points and vectors (2 for the planar beams, 3 otherwise).
    pub fn dimension(self) -> usize {
        self.facts().dim
    }

    /// The integration a body of this kind with St. Venant–Kirchhoff layers (isotropic or orthotropic) uses
    /// when none is given: the Poisson-locking remedy [`Integration::PoissonSplit`] for every element (beam2d:
    /// bending with E in plane stress and E/(1 − ν²) in plane strain, where `full` is too stiff by 1/(1 − ν²)
    /// and more). Hook for other laws: a layup whose law needs its own scheme (the hyperelastic laws: plane
    /// strain and their volumetric point sets) picks it in
    /// [`Body::integration_kind`](crate::problem::Body::integration_kind), not here.
    pub fn default_integration(self) -> Integration {
        Integration::PoissonSplit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scene names and element kinds are one-to-one with the registry's kinds, and the facts agree with the
    /// elements' sizes (nodes × vectors × dim = coordinates).
    #[test]
    fn names_and_kinds_are_one_to_one() {
        for &kind in BodyKind::ALL {
            assert_eq!(BodyKind::from_name(kind.name()), Some(kind));
            let facts = kind.facts();
            assert_eq!(BodyKind::of_element(facts.kind), Some(kind), "{kind:?}");
            assert_eq!(facts.nodes * facts.node_vectors * facts.dim, facts.kind.coords(), "{kind:?}");
        }
        assert_eq!(BodyKind::from_name("beam2d12"), None, "scene names, not kernel names");
        assert_eq!(BodyKind::Plate.facts().shape(), BodyShape::Plate);
        assert_eq!(BodyKind::Beam2d3q.facts().shape(), BodyShape::PlanarBeam);
        assert_eq!(BodyKind::names_with(|f| f.section_moments), "beam3d / beam3d3q");
    }

    /// The sizes [`BodyKind::dispatch_sized`] passes are the element's own.
    #[test]
    fn dispatched_sizes_are_the_elements() {
        struct Sizes;
        impl SizedElementFn for Sizes {
            type Output = ();
            fn call<E: Element, const D: usize, const NS: usize, const NC: usize, const NV: usize>(self) {
                let element = E::sized(1.0, 1.0, [1, 1]);
                assert_eq!((D, NS, NC), (element.dim(), element.n_shape(), E::KIND.coords()), "{:?}", E::KIND);
                assert_eq!(NV, if D == 2 { 3 } else { 6 });
                assert_eq!(E::from_head(element.head()).head(), element.head());
            }
        }
        for &kind in BodyKind::ALL {
            kind.dispatch_sized(Sizes);
        }
    }
}

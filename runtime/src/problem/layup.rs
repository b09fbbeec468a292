//! `[[body.layers]]` and `[materials.NAME]`: the layup, its layers and their materials.

use super::Plane;
use crate::material::{Hyperelastic, IsotropicSvk, OrthotropicPly};

/// The constitutive law of a material (`materials.NAME.model` selects the variant). More laws may be added.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum MaterialLaw {
    /// `model = "svk"`: isotropic St. Venant–Kirchhoff.
    Svk {
        /// `youngs_modulus`: E, Pa (> 0).
        youngs_modulus: f64,
        /// `poisson_ratio`: ν (−1 < ν < 0.5).
        poisson_ratio: f64,
        /// `density`: ρ, kg/m³ (≥ 0).
        density: f64,
        /// `plane`: the planar assumption of a beam2d layer (`None`: plane stress); beam2d only.
        plane: Option<Plane>,
    },
    /// `model = "orthotropic"`: an orthotropic St. Venant–Kirchhoff ply in its material axes (1 = fibre), turned
    /// by its layer's angle.
    Orthotropic {
        /// `youngs_modulus`: [E1, E2, E3], Pa (each > 0).
        youngs_modulus: [f64; 3],
        /// `poisson_ratio`: [ν12, ν13, ν23] (a stable ply: positive definite compliance).
        poisson_ratio: [f64; 3],
        /// `shear_modulus`: [G12, G13, G23], Pa (each > 0).
        shear_modulus: [f64; 3],
        /// `density`: ρ, kg/m³ (≥ 0).
        density: f64,
        /// `plane`: the planar assumption of a beam2d layer (`None`: plane stress); beam2d only.
        plane: Option<Plane>,
    },
    /// `model = "neo-hookean"`: Ψ = (μ/2)(Ī1 − 3) + (κ/2)(J − 1)² ([`Hyperelastic`]); beam2d in plane strain.
    /// The scene gives `shear_modulus` + `bulk_modulus`, or `youngs_modulus` + `poisson_ratio`
    /// (μ = E/2(1 + ν), κ = E/3(1 − 2ν), converted when the scene is read).
    NeoHookean {
        /// `shear_modulus`: μ, Pa (> 0).
        shear_modulus: f64,
        /// `bulk_modulus`: κ, Pa (> 0).
        bulk_modulus: f64,
        /// `density`: ρ, kg/m³ (≥ 0).
        density: f64,
    },
    /// `model = "mooney-rivlin"`: Ψ = c10 (Ī1 − 3) + c01 (Ī2 − 3) + (κ/2)(J − 1)²; beam2d in plane strain.
    MooneyRivlin {
        /// `c10`, Pa (c10 + c01 > 0).
        c10: f64,
        /// `c01`, Pa.
        c01: f64,
        /// `bulk_modulus`: κ, Pa (> 0).
        bulk_modulus: f64,
        /// `density`: ρ, kg/m³ (≥ 0).
        density: f64,
    },
}

/// A named material (`[materials.NAME]`); the name appears in messages (`materials.NAME.poisson_ratio`).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// `NAME`.
    pub name: String,
    /// The law and its constants.
    pub law: MaterialLaw,
}

impl Material {
    /// Isotropic St. Venant–Kirchhoff: E (Pa), ν, ρ (kg/m³).
    pub fn svk(name: impl Into<String>, youngs_modulus: f64, poisson_ratio: f64, density: f64) -> Self {
        Material { name: name.into(), law: MaterialLaw::Svk { youngs_modulus, poisson_ratio, density, plane: None } }
    }

    /// Orthotropic ply: [E1, E2, E3] (Pa), [ν12, ν13, ν23], [G12, G13, G23] (Pa), ρ (kg/m³).
    pub fn orthotropic(
        name: impl Into<String>,
        youngs_modulus: [f64; 3],
        poisson_ratio: [f64; 3],
        shear_modulus: [f64; 3],
        density: f64,
    ) -> Self {
        let law = MaterialLaw::Orthotropic { youngs_modulus, poisson_ratio, shear_modulus, density, plane: None };
        Material { name: name.into(), law }
    }

    /// Neo-Hookean: μ, κ (Pa), ρ (kg/m³).
    pub fn neo_hookean(name: impl Into<String>, shear_modulus: f64, bulk_modulus: f64, density: f64) -> Self {
        Material { name: name.into(), law: MaterialLaw::NeoHookean { shear_modulus, bulk_modulus, density } }
    }

    /// Neo-Hookean from Young's modulus and Poisson's ratio: μ = E/2(1 + ν), κ = E/3(1 − 2ν) (a ν outside
    /// (−1, 0.5) gives a non-positive modulus, which validation names).
    pub fn neo_hookean_from_youngs(
        name: impl Into<String>,
        youngs_modulus: f64,
        poisson_ratio: f64,
        density: f64,
    ) -> Self {
        let (mu, kappa) = Hyperelastic::moduli_from_youngs(youngs_modulus, poisson_ratio);
        Self::neo_hookean(name, mu, kappa, density)
    }

    /// Mooney–Rivlin: c10, c01, κ (Pa), ρ (kg/m³).
    pub fn mooney_rivlin(name: impl Into<String>, c10: f64, c01: f64, bulk_modulus: f64, density: f64) -> Self {
        Material { name: name.into(), law: MaterialLaw::MooneyRivlin { c10, c01, bulk_modulus, density } }
    }

    /// This material with the beam2d planar assumption `plane` (the hyperelastic laws are always plane strain in
    /// beam2d: unchanged).
    pub fn with_plane(mut self, plane: Plane) -> Self {
        match &mut self.law {
            MaterialLaw::Svk { plane: p, .. } | MaterialLaw::Orthotropic { plane: p, .. } => *p = Some(plane),
            MaterialLaw::NeoHookean { .. } | MaterialLaw::MooneyRivlin { .. } => {}
        }
        self
    }

    /// ρ, kg/m³.
    pub fn density(&self) -> f64 {
        match self.law {
            MaterialLaw::Svk { density, .. }
            | MaterialLaw::Orthotropic { density, .. }
            | MaterialLaw::NeoHookean { density, .. }
            | MaterialLaw::MooneyRivlin { density, .. } => density,
        }
    }

    /// The planar assumption of a beam2d layer (plane stress unless given; plane strain for the hyperelastic
    /// laws).
    pub fn plane(&self) -> Plane {
        match self.law {
            MaterialLaw::Svk { plane, .. } | MaterialLaw::Orthotropic { plane, .. } => plane.unwrap_or(Plane::Stress),
            MaterialLaw::NeoHookean { .. } | MaterialLaw::MooneyRivlin { .. } => Plane::Strain,
        }
    }

    /// The `model` name used in scene files (`"svk"`, `"orthotropic"`, `"neo-hookean"`, `"mooney-rivlin"`).
    pub fn model_name(&self) -> &'static str {
        match self.law {
            MaterialLaw::Svk { .. } => "svk",
            MaterialLaw::Orthotropic { .. } => "orthotropic",
            MaterialLaw::NeoHookean { .. } => "neo-hookean",
            MaterialLaw::MooneyRivlin { .. } => "mooney-rivlin",
        }
    }

    /// The hyperelastic law, if this is a `neo-hookean` or `mooney-rivlin` material.
    pub fn hyperelastic(&self) -> Option<Hyperelastic> {
        match self.law {
            MaterialLaw::NeoHookean { shear_modulus, bulk_modulus, .. } => {
                Some(Hyperelastic::neo_hookean(shear_modulus, bulk_modulus))
            }
            MaterialLaw::MooneyRivlin { c10, c01, bulk_modulus, .. } => {
                Some(Hyperelastic::mooney_rivlin(c10, c01, bulk_modulus))
            }
            MaterialLaw::Svk { .. } | MaterialLaw::Orthotropic { .. } => None,
        }
    }

    /// The isotropic constants, if this is an `svk` material.
    pub fn isotropic_svk(&self) -> Option<IsotropicSvk> {
        match self.law {
            MaterialLaw::Svk { youngs_modulus, poisson_ratio, density, .. } => {
                Some(IsotropicSvk { youngs_modulus, poisson_ratio, density, plane: self.plane() })
            }
            _ => None,
        }
    }

    /// The ply constants, if this is an `orthotropic` material (not checked for stability: see
    /// [`OrthotropicPly::check`]).
    pub fn orthotropic_ply(&self) -> Option<OrthotropicPly> {
        match self.law {
            MaterialLaw::Orthotropic { youngs_modulus, poisson_ratio, shear_modulus, density, .. } => {
                Some(OrthotropicPly { youngs_modulus, poisson_ratio, shear_modulus, density })
            }
            _ => None,
        }
    }
}

/// One layer (`[[body.layers]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// `thickness`, m (> 0).
    pub thickness: f64,
    /// `material`: the layer's material (the scene names a `[materials.NAME]` table).
    pub material: Material,
    /// `angle`: fibre angle in degrees about the stacking direction (default 0; only orthotropic plies use it).
    pub angle_deg: f64,
}

impl Layer {
    /// A layer of `thickness` (m) and `material` with fibre angle 0.
    pub fn new(thickness: f64, material: Material) -> Self {
        Layer { thickness, material, angle_deg: 0.0 }
    }

    /// This layer with its fibre turned by `angle_deg` degrees about the stacking direction.
    pub fn at_angle(mut self, angle_deg: f64) -> Self {
        self.angle_deg = angle_deg;
        self
    }
}

/// The layers of a body, bottom to top (at least one).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Layup {
    /// The layers, bottom (lowest y, plates z) to top.
    pub layers: Vec<Layer>,
}

impl Layup {
    /// A layup of `layers`, bottom to top.
    pub fn new(layers: Vec<Layer>) -> Self {
        Layup { layers }
    }

    /// One layer of `thickness` (m) and `material`.
    pub fn single(thickness: f64, material: Material) -> Self {
        Layup { layers: vec![Layer::new(thickness, material)] }
    }

    /// Total thickness H = Σ h_k, m.
    pub fn total_thickness(&self) -> f64 {
        self.layers.iter().map(|l| l.thickness).sum()
    }

    /// Coordinates of the layer interfaces along the stacking direction, bottom to top (`layers.len() + 1`
    /// values from −H/2 to H/2).
    pub fn interfaces(&self) -> Vec<f64> {
        let mut y = -0.5 * self.total_thickness();
        let mut out = Vec::with_capacity(self.layers.len() + 1);
        out.push(y);
        for layer in &self.layers {
            y += layer.thickness;
            out.push(y);
        }
        out
    }

    /// Number of layers.
    pub fn len(&self) -> usize {
        self.layers.len()
    }

    /// `true` if there are no layers.
    pub fn is_empty(&self) -> bool {
        self.layers.is_empty()
    }
}

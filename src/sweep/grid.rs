//! The grid of a scene's `[sweep]` table: its axes (each key's values, checked and typed), the points in grid
//! order, and each point's [`Problem`], built from the lowered scene in code.
//!
//! Grid order: the material axes outermost (`[sweep.materials.NAME]` by name, then key), then `elements`,
//! `sublayers`, `integration`, `continuity`, `connection`, `kernel` (fastest). An absent key is one value: the
//! scene's own. Point `i` is the mixed-radix digit string of `i` over those axes.

use ancf_runtime::problem::{Connection, Continuity, Elements, Integration, KernelChoice, Layer, MAX_COUNT, Problem};
use ancf_runtime::scene::{self, Constants, Scene, Sweep};

use super::reference::Reference;
use crate::Error;

/// Numeric keys of `[materials.NAME]` a sweep may vary.
pub const MATERIAL_KEYS: [&str; 7] =
    ["youngs_modulus", "poisson_ratio", "shear_modulus", "bulk_modulus", "c10", "c01", "density"];

/// One `[sweep.materials.NAME]` key and its values.
#[derive(Clone, Debug)]
struct MaterialAxis {
    material: String,
    key: String,
    values: Vec<Constants>,
}

/// The choices of one grid point (index into each axis).
#[derive(Clone, Debug, PartialEq)]
pub struct Choices {
    /// `elements`.
    pub elements: Elements,
    /// `sublayers`: each scene layer split into this many equal layers.
    pub sublayers: usize,
    /// `integration` (`None`: the scene's default for its layup).
    pub integration: Option<Integration>,
    /// `continuity`.
    pub continuity: Continuity,
    /// `connection`.
    pub connection: Connection,
    /// `kernel`.
    pub kernel: KernelChoice,
    /// `(material, key, value)` of every material axis.
    pub materials: Vec<(String, String, Constants)>,
}

/// A scene's sweep: the scene, its axes and its reference.
#[derive(Clone, Debug)]
pub struct Grid {
    file: String,
    scene: Scene,
    base: Problem,
    materials: Vec<MaterialAxis>,
    elements: Vec<Elements>,
    sublayers: Vec<usize>,
    integration: Vec<Option<Integration>>,
    continuity: Vec<Continuity>,
    connection: Vec<Connection>,
    kernel: Vec<KernelChoice>,
    reference: Option<Reference>,
}

impl Grid {
    /// Reads the scene file at `path` and its `[sweep]` table ([`Grid::from_str`]).
    pub fn from_file(path: &std::path::Path) -> Result<Grid, Error> {
        let text = scene::read_file(path)?;
        Grid::from_str(&text, &path.display().to_string())
    }

    /// Parses and lowers the scene `text` (`file` names it in errors) and checks its `[sweep]` values: an
    /// unknown name, a count of zero, a material or key the scene does not have, a material value the scene
    /// refuses, or a bad reference is an error naming the entry (`sweep.integration[2]`). Combinations the
    /// program refuses are not errors here: they are failed points of the sweep.
    pub fn from_str(text: &str, file: &str) -> Result<Grid, Error> {
        let scene = scene::parse_str(text, file)?;
        let base = scene::lower(&scene, file)?;
        let sweep = scene.sweep.clone().unwrap_or_default();
        let bad = |key: String, message: String| Error::SceneValue { file: file.to_owned(), key, message };
        let body = &base.body;
        let elements = match &sweep.elements {
            None => vec![body.elements],
            Some(v) => {
                non_empty(v, "sweep.elements", &bad)?;
                for (i, e) in v.iter().enumerate() {
                    let counts: &[usize] = match e {
                        Elements::Count(n) => std::slice::from_ref(n),
                        Elements::Grid(g) => g,
                    };
                    if counts.iter().any(|&n| n == 0 || n > MAX_COUNT) {
                        return Err(bad(format!("sweep.elements[{i}]"), format!("must lie in 1 ..= {MAX_COUNT}")));
                    }
                }
                v.clone()
            }
        };
        let sublayers = match &sweep.sublayers {
            None => vec![1],
            Some(v) => {
                non_empty(v, "sweep.sublayers", &bad)?;
                if let Some(i) = v.iter().position(|&n| n == 0 || n > MAX_COUNT) {
                    return Err(bad(format!("sweep.sublayers[{i}]"), format!("must lie in 1 ..= {MAX_COUNT}")));
                }
                v.clone()
            }
        };
        let integration = match &sweep.integration {
            None => vec![body.integration],
            Some(v) => names(v, "sweep.integration", INTEGRATIONS, &bad)?.into_iter().map(Some).collect(),
        };
        let continuity = match &sweep.continuity {
            None => vec![body.continuity],
            Some(v) => names(v, "sweep.continuity", CONTINUITIES, &bad)?,
        };
        let connection = match &sweep.connection {
            None => vec![body.connection],
            Some(v) => names(v, "sweep.connection", CONNECTIONS, &bad)?,
        };
        let kernel = match &sweep.kernel {
            None => vec![body.kernel],
            Some(v) => names(v, "sweep.kernel", KERNELS, &bad)?,
        };
        let materials = material_axes(&scene, &sweep, file)?;
        let reference = match &sweep.reference {
            None => None,
            Some(r) => Some(Reference::from_scene(r, &base, file)?),
        };
        let grid = Grid {
            file: file.to_owned(),
            scene,
            base,
            materials,
            elements,
            sublayers,
            integration,
            continuity,
            connection,
            kernel,
            reference,
        };
        // The product of the axis lengths, checked: it must not wrap (a wrapped count would skip points).
        let points = grid.radices().iter().try_fold(1usize, |n, &r| n.checked_mul(r)).filter(|&n| n <= MAX_COUNT);
        if points.is_none() {
            let count = grid.radices().iter().map(|&r| r as f64).product::<f64>();
            return Err(bad(
                "sweep".into(),
                format!("the grid has {count:.3e} points (the product of the axis lengths); at most {MAX_COUNT}"),
            ));
        }
        Ok(grid)
    }

    /// The scene file's name as given.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The reference of the `error` column, if the scene gives one.
    pub fn reference(&self) -> Option<&Reference> {
        self.reference.as_ref()
    }

    /// The scene's problem without any sweep choice applied.
    pub fn base(&self) -> &Problem {
        &self.base
    }

    /// Number of grid points (the product of the axis lengths).
    pub fn len(&self) -> usize {
        self.radices().iter().product()
    }

    /// `true` if the grid has no point (never: every axis has at least one value).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Axis lengths, outermost first.
    fn radices(&self) -> Vec<usize> {
        let mut r: Vec<usize> = self.materials.iter().map(|m| m.values.len()).collect();
        r.extend([
            self.elements.len(),
            self.sublayers.len(),
            self.integration.len(),
            self.continuity.len(),
            self.connection.len(),
            self.kernel.len(),
        ]);
        r
    }

    /// The choices of point `index` (< [`Grid::len`]).
    pub fn choices(&self, index: usize) -> Choices {
        let radices = self.radices();
        let mut digits = vec![0; radices.len()];
        let mut rest = index;
        for (d, r) in digits.iter_mut().zip(&radices).rev() {
            *d = rest % r;
            rest /= r;
        }
        let m = self.materials.len();
        Choices {
            materials: self
                .materials
                .iter()
                .zip(&digits)
                .map(|(a, &d)| (a.material.clone(), a.key.clone(), a.values[d].clone()))
                .collect(),
            elements: self.elements[digits[m]],
            sublayers: self.sublayers[digits[m + 1]],
            integration: self.integration[digits[m + 2]],
            continuity: self.continuity[digits[m + 3]],
            connection: self.connection[digits[m + 4]],
            kernel: self.kernel[digits[m + 5]],
        }
    }

    /// Names of the choice columns: `elements`, `sublayers`, `integration`, `continuity`, `connection`,
    /// `kernel`, then `materials.NAME.KEY` per material axis.
    pub fn choice_columns(&self) -> Vec<String> {
        let mut out: Vec<String> = CHOICE_COLUMNS.iter().map(|s| (*s).to_owned()).collect();
        out.extend(self.materials.iter().map(|a| format!("materials.{}.{}", a.material, a.key)));
        out
    }

    /// The choice cells of a point, in [`Grid::choice_columns`] order (an integration the scene leaves to its
    /// default is written as that default).
    pub fn choice_cells(&self, c: &Choices) -> Vec<String> {
        let integration = match c.integration {
            Some(i) => i,
            None => self.base.body.integration_kind(),
        };
        let mut out = vec![
            match c.elements {
                Elements::Count(n) => n.to_string(),
                Elements::Grid([nx, ny]) => format!("{nx}x{ny}"),
            },
            c.sublayers.to_string(),
            integration.name().to_owned(),
            name_of(CONTINUITIES, c.continuity).to_owned(),
            name_of(CONNECTIONS, c.connection).to_owned(),
            name_of(KERNELS, c.kernel).to_owned(),
        ];
        out.extend(c.materials.iter().map(|(_, _, v)| constant_cell(v)));
        out
    }

    /// The problem of a point: the scene with the point's material values, lowered, then the body choices set
    /// and every layer split into `sublayers` equal layers. Not validated here (solving validates it): an
    /// error is a lowering error of a combination of material values.
    pub fn problem(&self, c: &Choices) -> Result<Problem, Error> {
        let mut problem = if c.materials.is_empty() {
            self.base.clone()
        } else {
            let mut scene = self.scene.clone();
            for (material, key, value) in &c.materials {
                if let Some(m) = scene.materials.get_mut(material) {
                    set_constant(m, key, value).map_err(|message| Error::SceneValue {
                        file: self.file.clone(),
                        key: format!("sweep.materials.{material}.{key}"),
                        message,
                    })?;
                }
            }
            scene::lower(&scene, &self.file)?
        };
        let body = &mut problem.body;
        body.elements = c.elements;
        body.integration = c.integration;
        body.continuity = c.continuity;
        body.connection = c.connection;
        body.kernel = c.kernel;
        if c.sublayers > 1 {
            let n = c.sublayers;
            // The split layup is allocated here, before the solve's own memory check: ask first.
            let layers = body.layup.layers.len().saturating_mul(n);
            ancf_runtime::memory::check_layers(&problem, layers, &self.file).map_err(|e| match e {
                Error::SceneValue { file, message, .. } => Error::SceneValue {
                    file,
                    key: "sweep.sublayers".into(),
                    message: format!("{n} sublayers of each of the scene's layers ({layers} layers): {message}"),
                },
                other => other,
            })?;
            let body = &mut problem.body;
            body.layup.layers = body
                .layup
                .layers
                .iter()
                .flat_map(|l| {
                    std::iter::repeat_n(
                        Layer {
                            thickness: l.thickness / n as f64,
                            material: l.material.clone(),
                            angle_deg: l.angle_deg,
                        },
                        n,
                    )
                })
                .collect();
        }
        Ok(problem)
    }
}

/// The fixed choice columns, in order.
pub const CHOICE_COLUMNS: [&str; 6] = ["elements", "sublayers", "integration", "continuity", "connection", "kernel"];

const INTEGRATIONS: &[(&str, Integration)] = &[
    ("full", Integration::Full),
    ("poisson_split", Integration::PoissonSplit),
    ("reduced", Integration::Reduced),
    ("sri", Integration::Sri),
    ("fbar", Integration::Fbar),
];
const CONTINUITIES: &[(&str, Continuity)] = &[("C0", Continuity::C0), ("C1", Continuity::C1)];
const CONNECTIONS: &[(&str, Connection)] = &[("type1", Connection::Type1), ("type2", Connection::Type2)];
const KERNELS: &[(&str, KernelChoice)] =
    &[("auto", KernelChoice::Auto), ("generated", KernelChoice::Generated), ("generic", KernelChoice::Generic)];

fn name_of<T: PartialEq + Copy>(table: &[(&'static str, T)], value: T) -> &'static str {
    table.iter().find(|(_, v)| *v == value).map_or("?", |(n, _)| n)
}

fn non_empty<T>(v: &[T], key: &str, bad: &impl Fn(String, String) -> Error) -> Result<(), Error> {
    if v.is_empty() {
        Err(bad(key.to_owned(), "is empty: give at least one value or leave the key out".into()))
    } else {
        Ok(())
    }
}

/// The values of a key of names, each looked up in `table` (`C0`/`c0` alike for continuity).
fn names<T: Copy>(
    v: &[String],
    key: &str,
    table: &[(&str, T)],
    bad: &impl Fn(String, String) -> Error,
) -> Result<Vec<T>, Error> {
    non_empty(v, key, bad)?;
    v.iter()
        .enumerate()
        .map(|(i, name)| {
            table.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)).map(|(_, t)| *t).ok_or_else(|| {
                let accepted: Vec<String> = table.iter().map(|(n, _)| format!("{n:?}")).collect();
                bad(format!("{key}[{i}]"), format!("unknown value {name:?} (accepted: {})", accepted.join(", ")))
            })
        })
        .collect()
}

/// The material axes, each value checked alone against the scene (lowered with it).
fn material_axes(scene: &Scene, sweep: &Sweep, file: &str) -> Result<Vec<MaterialAxis>, Error> {
    let bad = |key: String, message: String| Error::SceneValue { file: file.to_owned(), key, message };
    let mut axes = Vec::new();
    for (material, keys) in &sweep.materials {
        let Some(m) = scene.materials.get(material) else {
            let defined: Vec<String> = scene.materials.keys().map(|k| format!("{k:?}")).collect();
            return Err(bad(
                format!("sweep.materials.{material}"),
                format!("the scene has no [materials.{material}] (defined: {})", defined.join(", ")),
            ));
        };
        for (key, values) in keys {
            let at = format!("sweep.materials.{material}.{key}");
            if !MATERIAL_KEYS.contains(&key.as_str()) {
                return Err(bad(at, format!("not a numeric material key (keys: {})", MATERIAL_KEYS.join(", "))));
            }
            non_empty(values, &at, &bad)?;
            for (i, v) in values.iter().enumerate() {
                let mut variant = scene.clone();
                let mut changed = m.clone();
                set_constant(&mut changed, key, v).map_err(|message| bad(format!("{at}[{i}]"), message))?;
                variant.materials.insert(material.clone(), changed);
                if let Err(e) = scene::lower(&variant, file) {
                    let message = match e {
                        Error::SceneValue { key, message, .. } => format!("with this value, {key}: {message}"),
                        other => format!("with this value: {other}"),
                    };
                    return Err(bad(format!("{at}[{i}]"), message));
                }
            }
            axes.push(MaterialAxis { material: material.clone(), key: key.clone(), values: values.clone() });
        }
    }
    Ok(axes)
}

/// Sets `key` of a scene material to `value` (one number for the keys that take one).
fn set_constant(m: &mut scene::Material, key: &str, value: &Constants) -> Result<(), String> {
    let number = || match value {
        Constants::Scalar(x) => Ok(*x),
        Constants::Vector(_) => Err(format!("{key} takes one number")),
    };
    match key {
        "youngs_modulus" => m.youngs_modulus = Some(value.clone()),
        "poisson_ratio" => m.poisson_ratio = Some(value.clone()),
        "shear_modulus" => m.shear_modulus = Some(value.clone()),
        "bulk_modulus" => m.bulk_modulus = Some(number()?),
        "c10" => m.c10 = Some(number()?),
        "c01" => m.c01 = Some(number()?),
        "density" => m.density = number()?,
        _ => return Err(format!("not a numeric material key (keys: {})", MATERIAL_KEYS.join(", "))),
    }
    Ok(())
}

/// A material value as a CSV cell: the number (`4.5e8`), or `[a, b, c]`.
fn constant_cell(v: &Constants) -> String {
    match v {
        Constants::Scalar(x) => format!("{x:e}"),
        Constants::Vector(xs) => {
            let parts: Vec<String> = xs.iter().map(|x| format!("{x:e}")).collect();
            format!("[{}]", parts.join(", "))
        }
    }
}

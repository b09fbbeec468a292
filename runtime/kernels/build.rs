//! Runs the kernel generator over the catalogue and writes the generated modules plus the registry table to
//! `$OUT_DIR/generated_kernels.rs`, which `src/lib.rs` includes.
//!
//! The catalogue is the union of
//! - the base file: the one named by `ANCF_KERNELS` (replacing the default), else `runtime/kernels.toml` while
//!   the crate feature `default-catalogue` is on (it is by default), else nothing;
//! - every file named by `ANCF_KERNELS_EXTRA` (one path, or several joined by the platform's path separator,
//!   `:` on Unix), appended — how a depending project adds the kernels its scenes need.
//!
//! Relative paths are taken from this crate's directory: give absolute ones, or set the variables in the
//! depending project's `.cargo/config.toml` as `[env] ANCF_KERNELS_EXTRA = { value = "kernels.toml", relative =
//! true }`. Set `ANCF_DUMP_KERNELS=<dir>` to also write each module there for review.

use std::path::PathBuf;

use ancf_codegen::catalogue::render;
use ancf_codegen::kernel::{generate, generate_batched};
use ancf_codegen::spec::{Element, Geometry, Integration, KernelSpec, Material};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Catalogue {
    #[serde(default)]
    kernel: Vec<Entry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    element: String,
    material: String,
    integration: String,
    geometry: String,
    layers: Vec<usize>,
    /// Also generate the connection-type-1, C0 column kernels (reference layer ⌊L/2⌋) for L ≥ 2.
    #[serde(default)]
    c0_columns: bool,
    /// Also generate the batched entries `force_jacobian_x4` and `force_x4` (four elements per call, AVX2 +
    /// FMA); costs about the compile time of the scalar force and Jacobian again.
    #[serde(default)]
    batched: bool,
}

fn fail(message: String) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1);
}

fn parse_entry(file: &str, index: usize, entry: &Entry) -> Vec<(KernelSpec, bool)> {
    let place = |key: &str| format!("{file}: kernel[{index}].{key}");
    let element = Element::from_name(&entry.element).unwrap_or_else(|e| fail(format!("{}: {e}", place("element"))));
    let material = Material::from_name(&entry.material).unwrap_or_else(|e| fail(format!("{}: {e}", place("material"))));
    let integration =
        Integration::from_name(&entry.integration).unwrap_or_else(|e| fail(format!("{}: {e}", place("integration"))));
    let geometry = Geometry::from_name(&entry.geometry).unwrap_or_else(|e| fail(format!("{}: {e}", place("geometry"))));
    if entry.c0_columns && !element.has_c0_columns() {
        fail(format!("{}: C0 column kernels exist for beam2d12 only", place("c0_columns")));
    }
    if integration == Integration::PoissonSplit && material != Material::SvkAnisotropic {
        fail(format!(
            "{}: poisson_split kernels take the split stiffness blocks: use material = \"svk_aniso\"",
            place("material")
        ));
    }
    // SRI and F-bar integrate the volumetric energy of a decoupled hyperelastic law on its own points: an SVK
    // law has no such split.
    if integration.splits_volume() && !material.is_hyperelastic() {
        fail(format!(
            "{}: integration `{integration}` splits a hyperelastic law's volumetric energy: use material = \
             \"neo_hookean\" or \"mooney_rivlin\" (or integration = \"full\" | \"reduced\")",
            place("integration")
        ));
    }
    let mut specs = Vec::new();
    for &layers in &entry.layers {
        if !(1..=16).contains(&layers) {
            fail(format!("{}: layer count {layers} outside 1..=16", place("layers")));
        }
        let batched = entry.batched;
        specs.push((KernelSpec { element, material, integration, layers, geometry, column: None }, batched));
        if entry.c0_columns && layers >= 2 {
            let column = Some(layers / 2);
            specs.push((KernelSpec { element, material, integration, layers, geometry, column }, batched));
        }
    }
    specs
}

/// The catalogue files of this build, in order (see the crate docs): the base file, then the extra ones.
fn catalogue_files() -> Vec<PathBuf> {
    for variable in ["ANCF_KERNELS", "ANCF_KERNELS_EXTRA", "ANCF_DUMP_KERNELS"] {
        println!("cargo:rerun-if-env-changed={variable}");
    }
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into()));
    let base = match std::env::var_os("ANCF_KERNELS") {
        Some(path) => Some(manifest.join(path)),
        None if std::env::var_os("CARGO_FEATURE_DEFAULT_CATALOGUE").is_some() => Some(manifest.join("../kernels.toml")),
        None => None,
    };
    let extra = std::env::var_os("ANCF_KERNELS_EXTRA").unwrap_or_default();
    let extra = std::env::split_paths(&extra).filter(|p| !p.as_os_str().is_empty()).map(|p| manifest.join(p));
    base.into_iter().chain(extra).collect()
}

fn main() {
    let mut specs = Vec::new();
    for path in catalogue_files() {
        println!("cargo:rerun-if-changed={}", path.display());
        let file = path.display().to_string();
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| fail(format!("{file}: {e}")));
        let catalogue: Catalogue = toml::from_str(&text).unwrap_or_else(|e| fail(format!("{file}: {e}")));
        specs.extend(catalogue.kernel.iter().enumerate().flat_map(|(i, entry)| parse_entry(&file, i, entry)));
    }
    // One module per key; listed twice, it is batched if any entry asks for it.
    specs.sort();
    specs.dedup_by(|later, earlier| {
        let same = later.0 == earlier.0;
        earlier.1 |= same && later.1;
        same
    });

    let dump = std::env::var("ANCF_DUMP_KERNELS").ok().map(PathBuf::from);
    let kernels: Vec<_> =
        specs.iter().map(|(spec, batched)| if *batched { generate_batched(spec) } else { generate(spec) }).collect();
    if let Some(dir) = &dump {
        let _ = std::fs::create_dir_all(dir);
        for kernel in &kernels {
            let _ = std::fs::write(dir.join(format!("{}.rs", kernel.module)), &kernel.source);
        }
    }
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_else(|_| fail("OUT_DIR is not set".into())));
    std::fs::write(out_dir.join("generated_kernels.rs"), render(&kernels))
        .unwrap_or_else(|e| fail(format!("writing generated kernels: {e}")));
}

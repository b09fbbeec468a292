//! Runs the kernel generator over the catalogue (`kernels.toml`, or the file named by `ANCF_KERNELS`) and writes
//! the generated modules plus a registry table to `$OUT_DIR/generated_kernels.rs`, which `src/kernel/generated.rs`
//! includes. Set `ANCF_DUMP_KERNELS=<dir>` to also write each module there for review.

use std::fmt::Write as _;
use std::path::PathBuf;

use ancf_codegen::kernel::generate;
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
}

fn fail(message: String) -> ! {
    eprintln!("error: {message}");
    std::process::exit(1);
}

fn parse_entry(file: &str, index: usize, entry: &Entry) -> Vec<KernelSpec> {
    let place = |key: &str| format!("{file}: kernel[{index}].{key}");
    let element = match entry.element.as_str() {
        "beam2d12" => Element::Beam2D12,
        "beam3d24" => Element::Beam3D24,
        "plate48" => Element::Plate48,
        other => {
            fail(format!("{}: unknown element `{other}` (expected beam2d12 | beam3d24 | plate48)", place("element")))
        }
    };
    let material = match entry.material.as_str() {
        "svk" => Material::SvkIsotropic,
        "svk_aniso" => Material::SvkAnisotropic,
        other => fail(format!("{}: unknown material `{other}` (expected svk | svk_aniso)", place("material"))),
    };
    let integration = match entry.integration.as_str() {
        "full" => Integration::Full,
        "poisson_split" => Integration::PoissonSplit,
        other => {
            fail(format!("{}: unknown integration `{other}` (expected full | poisson_split)", place("integration")))
        }
    };
    let geometry = match entry.geometry.as_str() {
        "prismatic" => Geometry::Prismatic,
        "general" => Geometry::General,
        other => fail(format!("{}: unknown geometry `{other}` (expected prismatic | general)", place("geometry"))),
    };
    if entry.c0_columns && element != Element::Beam2D12 {
        fail(format!("{}: C0 column kernels exist for beam2d12 only", place("c0_columns")));
    }
    if integration == Integration::PoissonSplit && material != Material::SvkAnisotropic {
        fail(format!(
            "{}: poisson_split kernels take the split stiffness blocks: use material = \"svk_aniso\"",
            place("material")
        ));
    }
    let mut specs = Vec::new();
    for &layers in &entry.layers {
        if !(1..=16).contains(&layers) {
            fail(format!("{}: layer count {layers} outside 1..=16", place("layers")));
        }
        specs.push(KernelSpec { element, material, integration, layers, geometry, column: None });
        if entry.c0_columns && layers >= 2 {
            specs.push(KernelSpec { element, material, integration, layers, geometry, column: Some(layers / 2) });
        }
    }
    specs
}

/// Rust expression of the runtime's `KernelKey` for a spec.
fn runtime_key(spec: &KernelSpec) -> String {
    let element = match spec.element {
        Element::Beam2D12 => "Beam2D12",
        Element::Beam3D24 => "Beam3D24",
        Element::Plate48 => "Plate48",
    };
    let material = match spec.material {
        Material::SvkIsotropic => "SvkIsotropic",
        Material::SvkAnisotropic => "SvkAnisotropic",
    };
    let integration = match spec.integration {
        Integration::Full => "Full",
        Integration::PoissonSplit => "PoissonSplit",
    };
    let geometry = match spec.geometry {
        Geometry::Prismatic => "Prismatic",
        Geometry::General => "General",
    };
    format!(
        "KernelKey {{ element: ElementKind::{element}, material: MaterialKind::{material}, \
         integration: Integration::{integration}, layers: {}, geometry: Geometry::{geometry} }}",
        spec.layers
    )
}

fn main() {
    println!("cargo:rerun-if-changed=kernels.toml");
    println!("cargo:rerun-if-env-changed=ANCF_KERNELS");
    println!("cargo:rerun-if-env-changed=ANCF_DUMP_KERNELS");
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into()));
    let path = std::env::var("ANCF_KERNELS").map(PathBuf::from).unwrap_or_else(|_| manifest.join("kernels.toml"));
    println!("cargo:rerun-if-changed={}", path.display());
    let file = path.display().to_string();
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| fail(format!("{file}: {e}")));
    let catalogue: Catalogue = toml::from_str(&text).unwrap_or_else(|e| fail(format!("{file}: {e}")));
    let mut specs: Vec<KernelSpec> =
        catalogue.kernel.iter().enumerate().flat_map(|(i, entry)| parse_entry(&file, i, entry)).collect();
    specs.sort();
    specs.dedup();

    let dump = std::env::var("ANCF_DUMP_KERNELS").ok().map(PathBuf::from);
    let mut out = String::from("// @generated by runtime/build.rs from the kernel catalogue — do not edit.\n\n");
    let mut table = String::new();
    for spec in &specs {
        let kernel = generate(spec);
        if let Some(dir) = &dump {
            let _ = std::fs::create_dir_all(dir);
            let _ = std::fs::write(dir.join(format!("{}.rs", kernel.module)), &kernel.source);
        }
        out.push_str(&kernel.source);
        out.push('\n');
        let m = &kernel.module;
        let _ = write!(
            table,
            "    GeneratedEntry {{\n        key: {key},\n        column: {column:?},\n        name: \"{m}\",\n        n_coords: {m}::N_COORDS,\n        \
             n_params: {m}::N_PARAMS,\n        flops_force: {m}::FLOPS_FORCE,\n        flops_jacobian: {m}::FLOPS_JACOBIAN,\n        \
             force: |e, p, q| {m}::force(fixed(e), fixed(p), fixed_mut(q)),\n        \
             force_jacobian: |e, p, q, k| {m}::force_jacobian(fixed(e), fixed(p), fixed_mut(q), fixed_mut(k)),\n    }},\n",
            key = runtime_key(spec),
            column = spec.column,
        );
    }
    let _ = write!(
        out,
        "/// Every kernel of the catalogue, sorted by key.\npub static CATALOGUE: &[GeneratedEntry] = &[\n{table}];\n"
    );
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_else(|_| fail("OUT_DIR is not set".into())));
    std::fs::write(out_dir.join("generated_kernels.rs"), out)
        .unwrap_or_else(|e| fail(format!("writing generated kernels: {e}")));
}

//! Choosing the kernel for a combination: generated where the catalogue has it, the generic kernel otherwise.

use std::sync::Arc;

use super::generic::{GenericBeam2D12Svk, GenericBeam3D24Svk, GenericColumn, GenericContinuum, GenericPlate48Svk};
use super::{ElementKernel, ElementKind, Integration, KernelKey, MaterialKind, generated};

/// What the scene asked for (`body.kernel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelChoice {
    /// Generated if catalogued, else generic with a notice.
    Auto,
    /// Generated, or an error naming the catalogue entry to add.
    Generated,
    /// The generic reference kernel.
    Generic,
}

/// The kernel for `key` under `choice`, and a one-line notice when `Auto` fell back to the generic kernel.
pub fn select(key: KernelKey, choice: KernelChoice) -> Result<(Arc<dyn ElementKernel>, Option<String>), String> {
    let generated = || generated::find(&key).map(|entry| Arc::new(entry) as Arc<dyn ElementKernel>);
    match choice {
        KernelChoice::Generic => Ok((generic(key).ok_or_else(|| no_kernel(&key))?, None)),
        KernelChoice::Generated => generated()
            .map(|k| (k, None))
            .ok_or_else(|| format!("kernel {key} is not generated in this build; {}", catalogue_hint(&key))),
        KernelChoice::Auto => match generated() {
            Some(k) => Ok((k, None)),
            None => {
                let k = generic(key).ok_or_else(|| no_kernel(&key))?;
                Ok((k, Some(format!("kernel {key} runs generic; {}", catalogue_hint(&key)))))
            }
        },
    }
}

/// The C0 column kernel for `key` with reference layer `reference` under `choice` (generated where the
/// catalogue has this key *and* reference layer, generic otherwise), and a notice when `Auto` fell back.
pub fn select_column(
    key: KernelKey,
    reference: usize,
    choice: KernelChoice,
) -> Result<(Arc<dyn ElementKernel>, Option<String>), String> {
    let column_key = KernelKey { column: Some(reference), ..key };
    let generated = || generated::find(&column_key).map(|entry| Arc::new(entry) as Arc<dyn ElementKernel>);
    let generic = || generic_column(key, reference).ok_or_else(|| no_kernel(&key));
    let hint = || column_hint(&key, reference);
    match choice {
        KernelChoice::Generic => Ok((generic()?, None)),
        KernelChoice::Generated => generated().map(|k| (k, None)).ok_or_else(|| {
            format!("C0 column kernel {key} (reference layer {reference}) is not generated; {}", hint())
        }),
        KernelChoice::Auto => match generated() {
            Some(k) => Ok((k, None)),
            None => Ok((generic()?, Some(format!("C0 column kernel {key} runs generic; {}", hint())))),
        },
    }
}

/// How to generate the C0 column kernel for `key` and `reference`, or why the catalogue cannot.
fn column_hint(key: &KernelKey, reference: usize) -> String {
    let generated_reference = key.layers / 2;
    if reference != generated_reference {
        format!(
            "the catalogue generates columns whose reference layer (the layer holding the laminate mid-surface \
             y = 0) is layer {generated_reference}, this layup's is layer {reference}"
        )
    } else {
        format!("{} c0_columns = true", catalogue_hint(key))
    }
}

/// The generic kernel serving `key`, if the runtime implements that combination. Every combination below exists
/// on both reference geometries ([`Geometry::General`](crate::kernel::Geometry::General): the prismatic layout followed by e0).
pub fn generic(key: KernelKey) -> Option<Arc<dyn ElementKernel>> {
    if key.layers == 0 {
        return None;
    }
    if let Some(reference) = key.column {
        return generic_column(key, reference);
    }
    // The hyperelastic laws (every integration) and SVK under `reduced`: the shared continuum kernel.
    if let Some(k) = GenericContinuum::for_key(&key) {
        return Some(Arc::new(k));
    }
    match (key.element, key.material, key.integration) {
        (ElementKind::Beam2D12, MaterialKind::SvkIsotropic, Integration::Full) => {
            Some(Arc::new(GenericBeam2D12Svk::full(key.layers).with_geometry(key.geometry)))
        }
        (ElementKind::Beam2D12, MaterialKind::SvkAnisotropic, Integration::Full) => {
            Some(Arc::new(GenericBeam2D12Svk::full_anisotropic(key.layers).with_geometry(key.geometry)))
        }
        (ElementKind::Beam2D12, MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => {
            Some(Arc::new(GenericBeam2D12Svk::poisson_split(key.layers).with_geometry(key.geometry)))
        }
        // (SvkIsotropic, Full), (SvkAnisotropic, Full) and (SvkAnisotropic, PoissonSplit).
        (ElementKind::Beam3D24, _, _) => {
            GenericBeam3D24Svk::for_key(&key).map(|k| Arc::new(k) as Arc<dyn ElementKernel>)
        }
        // (SvkIsotropic, Full), (SvkAnisotropic, Full) and (SvkAnisotropic, PoissonSplit).
        (ElementKind::Plate48, material, integration) => GenericPlate48Svk::new(key.layers, material, integration)
            .map(|k| Arc::new(k.with_geometry(key.geometry)) as Arc<dyn ElementKernel>),
        _ => None,
    }
}

/// The generic C0 column kernel for `key` with reference layer `reference`: L single-layer generic kernels
/// plus the transform to the column's coordinates (on a general geometry each layer's reference is the column
/// reference mapped by its T_k).
pub fn generic_column(key: KernelKey, reference: usize) -> Option<Arc<dyn ElementKernel>> {
    let layer_key = KernelKey { layers: 1, column: None, ..key };
    let layer_kernel = generic(layer_key)?;
    Some(Arc::new(GenericColumn::new(key, layer_kernel, reference)))
}

fn no_kernel(key: &KernelKey) -> String {
    format!("no kernel implements {key}")
}

/// How to generate `key`: the catalogue entry to add.
pub fn catalogue_hint(key: &KernelKey) -> String {
    let text = key.to_string();
    let parts: Vec<&str> = text.split('-').collect();
    match parts.as_slice() {
        [element, material, integration, layers, geometry] => format!(
            "to generate it add to runtime/kernels.toml: [[kernel]] element = \"{element}\" material = \"{material}\" \
             integration = \"{integration}\" geometry = \"{geometry}\" layers = [{}]",
            layers.trim_start_matches('L')
        ),
        _ => format!("to generate it add {text} to runtime/kernels.toml"),
    }
}

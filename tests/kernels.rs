//! Every generated kernel of the catalogue against the generic reference kernel, finite differences and
//! rigid-body invariance.

use laminate_ancf::runtime::kernel::generated::{CATALOGUE, GeneratedEntry};
use std::sync::Arc;

use laminate_ancf::BodyKind;
use laminate_ancf::runtime::kernel::samples::{SampleRng, sample};
use laminate_ancf::runtime::kernel::{ElementKernel, ElementKind, generic, generic_column};

fn case(entry: &GeneratedEntry, rng: &mut SampleRng, amplitude: f64) -> (Vec<f64>, Vec<f64>) {
    sample(&entry.key, rng, amplitude).expect("a sample state for every catalogued kernel")
}

/// The generic kernel the generated `entry` must reproduce.
fn reference_kernel(entry: &GeneratedEntry) -> Arc<dyn ElementKernel> {
    let kernel = match entry.key.column {
        None => generic(entry.key),
        Some(reference) => generic_column(entry.key, reference),
    };
    kernel.expect("a generic kernel for every catalogued key")
}

/// Spatial dimension of the element's vectors.
fn dim(entry: &GeneratedEntry) -> usize {
    entry.key.element.dim()
}

/// Raw indices of the position blocks (the only coordinates a rigid translation moves).
fn position_blocks(entry: &GeneratedEntry) -> Vec<usize> {
    let kind = BodyKind::of_element(entry.key.element).expect("every catalogued element is registered");
    let nodes = kind.facts().nodes;
    let per_node = entry.n_coords / nodes;
    (0..nodes).map(|i| i * per_node).collect()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Generated == generic for Q and K on random deformed states, relative 1e-12 to the largest entry.
#[test]
fn generated_equals_generic() {
    assert!(!CATALOGUE.is_empty(), "the catalogue generated no kernel");
    for entry in CATALOGUE {
        let reference = reference_kernel(entry);
        let n = entry.n_coords;
        let mut rng = SampleRng::new(0x9e37_79b9_7f4a_7c15);
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..20 {
            let (e, p) = case(entry, &mut rng, 0.05);
            let (mut q1, mut k1) = (vec![0.0; n], vec![0.0; n * n]);
            let (mut q2, mut k2) = (vec![0.0; n], vec![0.0; n * n]);
            let mut q3 = vec![0.0; n];
            (&entry).force_jacobian(&e, &p, &mut q1, &mut k1);
            (&entry).force(&e, &p, &mut q3);
            reference.force_jacobian(&e, &p, &mut q2, &mut k2);
            let (sq, sk) = (max_abs(&q2), max_abs(&k2));
            for i in 0..n {
                assert!((q1[i] - q2[i]).abs() <= 1e-12 * sq, "{}: Q[{i}] {} vs {}", entry.name, q1[i], q2[i]);
                assert!((q3[i] - q2[i]).abs() <= 1e-12 * sq, "{}: force-only Q[{i}]", entry.name);
            }
            for i in 0..n * n {
                assert!((k1[i] - k2[i]).abs() <= 1e-12 * sk, "{}: K[{i}] {} vs {}", entry.name, k1[i], k2[i]);
            }
            let rel = |a: &[f64], b: &[f64], s: f64| a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / s;
            worst = (worst.0.max(rel(&q1, &q2, sq)), worst.1.max(rel(&k1, &k2, sk)));
        }
        println!("{}: generated vs generic, max rel difference Q {:.1e}, K {:.1e}", entry.name, worst.0, worst.1);
    }
}

/// K == central finite differences of the generated Q (step 1e-6 relative to the coordinates' scale,
/// tolerance 1e-6 of the largest entry: the truncation error of the central difference is O(h²)).
#[test]
fn jacobian_equals_finite_differences() {
    assert!(!CATALOGUE.is_empty(), "the catalogue generated no kernel");
    for entry in CATALOGUE {
        let n = entry.n_coords;
        let mut rng = SampleRng::new(0x2545_f491_4f6c_dd1d);
        for _ in 0..5 {
            let (e, p) = case(entry, &mut rng, 0.05);
            let (mut q, mut k) = (vec![0.0; n], vec![0.0; n * n]);
            (&entry).force_jacobian(&e, &p, &mut q, &mut k);
            let scale = max_abs(&k);
            let h = 1e-6;
            for j in 0..n {
                let (mut ep, mut em) = (e.clone(), e.clone());
                ep[j] += h;
                em[j] -= h;
                let (mut qp, mut qm) = (vec![0.0; n], vec![0.0; n]);
                (&entry).force(&ep, &p, &mut qp);
                (&entry).force(&em, &p, &mut qm);
                for i in 0..n {
                    let fd = (qp[i] - qm[i]) / (2.0 * h);
                    assert!(
                        (k[i * n + j] - fd).abs() <= 1e-6 * scale,
                        "{}: K[{i}][{j}] {} vs FD {fd}",
                        entry.name,
                        k[i * n + j]
                    );
                }
            }
        }
    }
}

/// Zero elastic force under rigid-body translation and rotation of the reference (relative to the force of a
/// 1% stretch, tolerance 1e-10).
#[test]
fn rigid_body_motion_gives_zero_force() {
    assert!(!CATALOGUE.is_empty(), "the catalogue generated no kernel");
    for entry in CATALOGUE {
        let n = entry.n_coords;
        let mut rng = SampleRng::new(0x1234_5678_9abc_def1);
        let (e0, p) = case(entry, &mut rng, 0.0);
        let mut stretched = e0.clone();
        for v in stretched.iter_mut() {
            *v *= 1.01;
        }
        let mut q_ref = vec![0.0; n];
        (&entry).force(&stretched, &p, &mut q_ref);
        let scale = max_abs(&q_ref);
        for angle in [0.3, -1.7, 2.9] {
            let (c, s) = (f64::cos(angle), f64::sin(angle));
            let mut e = e0.clone();
            // Rotation about z: every vector's (x, y) components turn.
            for block in e.chunks_mut(dim(entry)) {
                let (x, y) = (block[0], block[1]);
                block[0] = c * x - s * y;
                block[1] = s * x + c * y;
            }
            // Translate the position blocks only.
            for b in position_blocks(entry) {
                e[b] += 0.37;
                e[b + 1] -= 1.2;
            }
            let mut q = vec![0.0; n];
            (&entry).force(&e, &p, &mut q);
            assert!(
                max_abs(&q) <= 1e-10 * scale,
                "{}: rigid motion force {:.3e} (scale {scale:.3e})",
                entry.name,
                max_abs(&q)
            );
        }
    }
}

/// The catalogue-wide checks above cover hyperelastic kernels: the default catalogue holds the paper's study
/// kernels (BE24 Neo-Hookean, one-layer elements, `full`, `sri`, `fbar`; ARCHITECTURE.md §4.9), so the list of
/// hyperelastic entries the three tests run over is not empty.
#[test]
fn the_checks_cover_hyperelastic_kernels() {
    use laminate_ancf::runtime::kernel::{Geometry, Integration, KernelKey, MaterialKind};
    let hyper: Vec<&str> = CATALOGUE.iter().filter(|e| e.key.material.is_hyperelastic()).map(|e| e.name).collect();
    assert!(!hyper.is_empty(), "the catalogue generated no hyperelastic kernel");
    for integration in [Integration::Full, Integration::Sri, Integration::Fbar] {
        let key =
            KernelKey::element(ElementKind::Beam3D24, MaterialKind::NeoHookean, integration, 1, Geometry::Prismatic);
        assert!(CATALOGUE.iter().any(|e| e.key == key), "{key} is not generated: {hyper:?}");
    }
}

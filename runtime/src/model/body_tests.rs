//! Unit tests of [`super::Body`] for every element and layout (ported from the per-element meshes they replaced).

use std::sync::Arc;

use super::*;
use crate::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use crate::element::{Beam2d12, Beam3d24, Beam3dOptions, Plate48, PlateIntegration, PoissonSampling, beam3d24};
use crate::kernel::generic::GenericPlate48Svk;
use crate::kernel::{ElementKind, Integration, KernelChoice, KernelKey, generic, generic_column, select};
use crate::model::{Layer, ReducedModel, ReferenceLine};
// ---- planar beams (Beam2D12): every layout

fn mesh(thicknesses: &[f64], layout: Layout, support_layers: SupportLayers) -> Body<Beam2d12> {
    let layers = thicknesses.iter().map(|&h| Layer::isotropic(h, 1e9, 1e9, 1000.0 + h)).collect();
    let body = Laminate { support_layers, ..Laminate::new(0.7, 0.05, [3, 1], layers, layout) };
    let key = KernelKey {
        element: ElementKind::Beam2D12,
        material: MaterialKind::SvkIsotropic,
        integration: Integration::Full,
        layers: body.kernel_layers(),
        geometry: Geometry::Prismatic,
        column: None,
    };
    let kernel = match layout {
        Layout::C0Column => generic_column(key, body.reference_layer()).expect("generic column"),
        _ => select(key, KernelChoice::Generic).expect("generic kernel").0,
    };
    Body::new(body, kernel).expect("valid body")
}

/// A quarter circle of radius 0.5 with `thicknesses` on `layout`, general-geometry kernel.
fn curved_mesh(thicknesses: &[f64], layout: Layout, elements: usize) -> Result<Body<Beam2d12>, Error> {
    let layers = thicknesses.iter().map(|&h| Layer::isotropic(h, 1e9, 1e9, 1000.0)).collect();
    let length = 0.25 * std::f64::consts::PI;
    let line = ReferenceLine::Arc { radius: 0.5 };
    let body = Laminate { line, ..Laminate::new(length, 0.05, [elements, 1], layers, layout) };
    let key = KernelKey {
        element: ElementKind::Beam2D12,
        material: MaterialKind::SvkIsotropic,
        integration: Integration::Full,
        layers: body.kernel_layers(),
        geometry: Geometry::General,
        column: None,
    };
    let kernel = match layout {
        Layout::C0Column => generic_column(key, body.reference_layer()).expect("generic column"),
        _ => select(key, KernelChoice::Generic).expect("generic kernel").0,
    };
    Body::new(body, kernel)
}

/// Curved self-weight on every type 1 layout: the virtual work of the y translation is the weight of the
/// curved body, Σ ρ_k g width L (h_k − (y_top² − y_bot²)/(2R)) (∫ (1 − y/R) dy over each layer), to 2e-4 at
/// 40 elements (2.25° each). The interpolated reference is slightly thinner than the arc between nodes (its
/// r_y is linear between the unit nodal normals, |r_y| = cos(θ_e/2) mid-element: −θ_e²/8 = −1.9e-4 here);
/// the straight measure (no det J0) would be off by 1.7e-3.
#[test]
fn curved_gravity_is_the_weight_of_the_curved_body() {
    let h = [0.01, 0.004, 0.02];
    let rho = [1000.0, 7800.0, 2700.0];
    let radius = 0.5;
    for layout in layouts().into_iter().filter(|l| !matches!(l, Layout::Layers { connection: Connection::Type2, .. })) {
        let mut m = curved_mesh(&h, layout, 40).expect("curved mesh");
        m.laminate.layers.iter_mut().zip(rho).for_each(|(l, r)| l.density = r);
        m.gravity(&[0.0, -10.0]);
        let work: f64 = m.rigid_body_modes()[1].1.iter().zip(&m.model.external_force).map(|(a, b)| a * b).sum();
        let bounds = m.laminate.layer_bounds();
        let weight: f64 = bounds
            .iter()
            .zip(rho)
            .map(|(&(b, t), r)| r * m.laminate.width * m.laminate.length * ((t - b) - (t * t - b * b) / (2.0 * radius)))
            .sum::<f64>()
            * -10.0;
        assert!((-10.0 * m.mass() - weight).abs() < 1e-12 * weight.abs(), "{layout:?}: mass() is the arc's");
        let straight = -10.0
            * m.laminate.layers.iter().map(|l| l.density * l.thickness).sum::<f64>()
            * m.laminate.width
            * m.laminate.length;
        println!("{layout:?}: weight {work:.6} vs {weight:.6}, rel {:.2e}", (work - weight) / weight);
        assert!((work - weight).abs() < 2e-4 * weight.abs(), "{layout:?}: {work} vs {weight}");
        assert!((straight - weight).abs() > 1e-3 * weight.abs(), "{layout:?}: the test does not see det J0");
    }
}

/// Curved laminates on every connection type 1 layout: the reference satisfies every tie, join and support
/// row (to 1e-14 m), and every element is stress-free there (|Q(e0)| ≤ 1e-12 of the force of a 1% stretch).
/// Type 2 with several layers is refused.
#[test]
fn curved_reference_satisfies_every_row_and_is_stress_free() {
    let h = [0.01, 0.004, 0.02];
    for layout in layouts() {
        let mesh = curved_mesh(&h, layout, 5);
        let Layout::Layers { connection: Connection::Type2, .. } = layout else {
            let mut m = mesh.expect("curved type 1 mesh");
            m.support_node(0, Support::Clamped, "clamp");
            m.support_node(5, Support::Pinned, "pin");
            for row in &m.model.constraints.rows {
                let v: f64 = row.terms.iter().map(|&(i, a)| a * m.model.reference[i]).sum();
                assert!((v - row.rhs).abs() < 1e-14, "{layout:?}: {} violated by {:e}", row.label, v - row.rhs);
            }
            eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
            for el in &m.model.elements {
                let e0: Vec<f64> = el.dofs.iter().map(|&i| m.model.reference[i]).collect();
                let stretched: Vec<f64> = e0.iter().map(|v| 1.01 * v).collect();
                let n = el.kernel.n_coords();
                let (mut q, mut q_ref) = (vec![0.0; n], vec![0.0; n]);
                el.kernel.force(&e0, &el.params, &mut q);
                el.kernel.force(&stretched, &el.params, &mut q_ref);
                let scale = q_ref.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                let worst = q.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                assert!(worst <= 1e-12 * scale, "{layout:?} {}: |Q(e0)| {worst:e} vs {scale:e}", el.label);
            }
            continue;
        };
        assert!(mesh.is_err(), "{layout:?}");
    }
}

fn layouts() -> Vec<Layout> {
    let mut v = vec![Layout::MultiLayerElement, Layout::C0Column];
    for connection in [Connection::Type1, Connection::Type2] {
        for continuity in [Continuity::C0, Continuity::C1] {
            v.push(Layout::Layers { connection, continuity });
        }
    }
    v
}

#[test]
fn reference_satisfies_every_row_and_dofs_follow_design() {
    let h = [0.01, 0.004, 0.02];
    for layout in layouts() {
        for support_layers in [SupportLayers::Reference, SupportLayers::EveryLayer, SupportLayers::EveryCoordinate] {
            let mut m = mesh(&h, layout, support_layers);
            let free = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
            let per_node = match layout {
                Layout::Layers { continuity: Continuity::C0, .. } | Layout::C0Column => 6 + 2 * (h.len() - 1),
                _ => 6,
            };
            assert_eq!(free.n_reduced(), per_node * 4, "{layout:?}");
            assert_eq!(free.redundant(), 0, "{layout:?}");
            m.support_node(0, Support::Clamped, "clamp");
            m.support_node(3, Support::Pinned, "pin");
            for row in &m.model.constraints.rows {
                let v: f64 = row.terms.iter().map(|&(i, a)| a * m.model.reference[i]).sum();
                assert!((v - row.rhs).abs() < 1e-14, "{layout:?}: {} violated by {}", row.label, v - row.rhs);
            }
            eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("supports consistent");
        }
    }
}

#[test]
fn reference_layer_is_the_one_containing_y0_or_above_it() {
    let sep = Layout::Layers { connection: Connection::Type1, continuity: Continuity::C0 };
    assert_eq!(mesh(&[0.01, 0.01], sep, SupportLayers::Reference).reference_layer(), 1);
    assert_eq!(mesh(&[0.01, 0.01, 0.01], sep, SupportLayers::Reference).reference_layer(), 1);
    assert_eq!(mesh(&[0.03, 0.01, 0.01], sep, SupportLayers::Reference).reference_layer(), 0);
    assert_eq!(mesh(&[0.01, 0.01, 0.03], sep, SupportLayers::Reference).reference_layer(), 2);
    let m = mesh(&[0.01, 0.01], sep, SupportLayers::Reference);
    assert!((m.reference_local() + 0.005).abs() < 1e-15);
}

#[test]
fn loads_and_gravity_land_on_the_layer_elements() {
    let h = [0.01, 0.004, 0.02];
    for layout in layouts() {
        let mut m = mesh(&h, layout, SupportLayers::Reference);
        m.gravity(&[0.0, -10.0]);
        m.point_load(&[0.7, 0.016], &[3.0, 0.0]);
        // translation along y / x: the virtual work of the loads is the resultant
        let modes = m.rigid_body_modes();
        let work = |v: &[f64]| -> f64 { v.iter().zip(&m.model.external_force).map(|(a, b)| a * b).sum() };
        let weight = -10.0 * m.mass();
        assert!((work(&modes[1].1) - weight).abs() < 1e-12 * weight.abs(), "{layout:?}");
        assert!((work(&modes[0].1) - 3.0).abs() < 1e-12, "{layout:?}");
        // the top of the top layer displaces with its own element
        let mut e = m.model.reference.clone();
        for (x, t) in e.iter_mut().zip(&modes[1].1) {
            *x += 1e-3 * t; // every nodal position up by 1 mm
        }
        let d = m.displacement(&e, &[0.35, 0.017]);
        assert!((d[1] - 1e-3).abs() < 1e-15 && d[0].abs() < 1e-15, "{layout:?}: {d:?}");
    }
}

// ---- spatial beams (BE24): keys, parameters, the multi-layer mesh

fn body3(integration: Integration) -> Laminate<Beam3d24> {
    let iso = Layer { shear_correction: beam3d24::cowper(0.3), ..Layer::isotropic(0.01, 1.0e9, 0.8e9, 1000.0) };
    let options = Beam3dOptions { integration, poisson_sampling: PoissonSampling::LayerCentres };
    Laminate { options, ..Laminate::new(2.0, 0.03, [4, 1], vec![iso, iso], Layout::MultiLayerElement) }
}

/// The kernel parameters of a BE24 laminate for element length `le` (its multi-layer element's).
fn params3(b: &Laminate<Beam3d24>, le: f64) -> Vec<f64> {
    let key = b.kernel_key().unwrap();
    let element = Beam3d24 { length: le, width: b.width };
    let blocks = Beam3d24::material_blocks(&b.layers, &b.layer_bounds(), &b.options, key.material);
    element.params(&key, &blocks, &[])
}

#[test]
fn keys_params_and_mesh() {
    let b = body3(Integration::Full);
    assert_eq!(b.kernel_key().unwrap().to_string(), "beam3d24-svk-full-L2-prismatic");
    assert_eq!(params3(&b, 0.5), vec![0.5, 0.03, -0.01, 0.0, 1.0e9, 0.8e9, 0.0, 0.01, 1.0e9, 0.8e9]);
    let s = body3(Integration::PoissonSplit);
    assert_eq!(s.kernel_key().unwrap().to_string(), "beam3d24-svk_aniso-poisson_split-L2-prismatic");
    let p = params3(&s, 0.5);
    assert_eq!(p.len(), beam3d24::n_params_poisson_split(2));
    // D0 shear entries carry κ, the normal ones are E = μ(3λ + 2μ)/(λ + μ)
    let e = 0.8e9 * (3.0e9 + 1.6e9) / 1.8e9;
    assert!((p[4] - e).abs() < 1e-6 * e && (p[7] - 0.8e9).abs() < 1.0);
    assert!((p[8] - 0.8e9 * beam3d24::cowper(0.3)).abs() < 1.0);
    // the neutral-axis region: one more kernel layer, spanning the section about y_n = 0, D0 = 0
    let mut na = body3(Integration::PoissonSplit);
    na.options.poisson_sampling = PoissonSampling::NeutralAxis;
    assert_eq!(na.kernel_key().unwrap().to_string(), "beam3d24-svk_aniso-poisson_split-L3-prismatic");
    let q = params3(&na, 0.5);
    assert_eq!(q.len(), beam3d24::n_params_poisson_split(3));
    assert_eq!(&q[2 + 58..2 + 58 + 8], &[-0.01, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(q[2 + 8..2 + 29].iter().all(|&v| v == 0.0)); // layer 0: Dv = 0
    assert!((q[2 + 58 + 8] - p[10]).abs() < 1e-6 * p[10].abs()); // Dv11: same height-weighted value
    let key = s.kernel_key().unwrap();
    let mut mesh = Body::new(s, generic(key).unwrap()).unwrap();
    assert_eq!(mesh.model.n_coords, 60);
    assert_eq!(mesh.model.elements[3].dofs, (36..60).collect::<Vec<_>>());
    assert_eq!(&mesh.model.reference[12..24], &[0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    mesh.support_node(0, Support::Clamped, "x=0");
    mesh.support_node(4, Support::Pinned, "x=L");
    assert_eq!(mesh.model.constraints.len(), 15);
    assert!((mesh.mass() - 1000.0 * 0.02 * 0.03 * 2.0).abs() < 1e-12);
    assert_eq!(mesh.locate(&[2.0]).0, 3);
    assert_eq!(mesh.locate(&[2.0]).1[0], 1.0);
    assert_eq!(mesh.locate(&[0.75]).0, 1);
    assert_eq!(mesh.locate(&[0.75]).1[0], 0.5);
    // rigid modes: each is a zero-energy direction of every element
    for (name, mode) in mesh.rigid_body_modes() {
        for el in &mesh.model.elements {
            let e0: Vec<f64> = el.dofs.iter().map(|&d| mesh.model.reference[d]).collect();
            let v: Vec<f64> = el.dofs.iter().map(|&d| mode[d]).collect();
            let (mut q, mut k) = (vec![0.0; 24], vec![0.0; 576]);
            el.kernel.force_jacobian(&e0, &el.params, &mut q, &mut k);
            let kv: f64 = (0..24).map(|r| (0..24).map(|c| k[r * 24 + c] * v[c]).sum::<f64>().abs()).sum();
            assert!(kv < 1e-3, "{name}: |K v| = {kv}");
        }
    }
    // gravity sums to m g
    mesh.gravity(&[0.0, 0.0, -9.81]);
    let fz: f64 = (0..5).map(|n| mesh.model.external_force[12 * n + 2]).sum();
    assert!((fz + 9.81 * mesh.mass()).abs() < 1e-9);
}

// ---- plates (Plate48): the multi-layer mesh, loads and supports

fn plate_body(integration: PlateIntegration) -> Laminate<Plate48> {
    let layers = vec![Layer::isotropic(0.01, 1e9, 1e9, 1000.0), Layer::isotropic(0.02, 2e9, 1e9, 3000.0)];
    Laminate { options: integration, ..Laminate::new(1.0, 0.5, [3, 2], layers, Layout::MultiLayerElement) }
}

fn plate_mesh(integration: PlateIntegration) -> Body<Plate48> {
    let b = plate_body(integration);
    let key = b.kernel_key().unwrap();
    let kernel = Arc::new(GenericPlate48Svk::new(key.layers, key.material, key.integration).unwrap());
    Body::new(b, kernel).unwrap()
}

#[test]
fn layout_and_kernel_keys() {
    let m = plate_mesh(PlateIntegration::Full);
    assert_eq!(m.model.n_coords, 12 * 12);
    assert_eq!(m.model.elements.len(), 6);
    assert_eq!(m.model.elements[4].dofs[0], 12 * m.node(1, 1));
    assert_eq!(m.model.elements[4].dofs[12], 12 * m.node(2, 1));
    assert_eq!(m.model.elements[4].dofs[24], 12 * m.node(2, 2));
    assert_eq!(m.model.elements[4].dofs[36], 12 * m.node(1, 2));
    assert_eq!(m.laminate.kernel_key().unwrap().to_string(), "plate48-svk-full-L2-prismatic");
    let s = plate_mesh(PlateIntegration::PoissonSplit);
    assert_eq!(s.laminate.kernel_key().unwrap().to_string(), "plate48-svk_aniso-poisson_split-L2-prismatic");
    assert_eq!(s.model.elements[0].params.len(), 2 + 2 * 44);
    // wrong kernel
    let k = Arc::new(GenericPlate48Svk::isotropic(1));
    assert!(Body::new(plate_body(PlateIntegration::Full), k).is_err());
}

#[test]
fn loads_sum_to_their_resultants() {
    let mut m = plate_mesh(PlateIntegration::Full);
    m.gravity(&[0.0, 0.0, -9.81]);
    let fz: f64 = (0..m.model.n_coords / 12).map(|n| m.model.external_force[12 * n + 2]).sum();
    assert!((fz + 9.81 * m.mass()).abs() < 1e-10 * m.mass());
    let mut m = plate_mesh(PlateIntegration::Full);
    m.edge_load(Edge::XEnd, [0.0, 0.0, 2.0]);
    m.point_load(&[0.4, 0.3, 0.0], &[1.0, 0.0, 0.0]);
    let f: Vec<f64> =
        (0..3).map(|c| (0..m.model.n_coords / 12).map(|n| m.model.external_force[12 * n + c]).sum()).collect();
    assert!((f[2] - 1.0).abs() < 1e-12 && (f[0] - 1.0).abs() < 1e-12);
}

#[test]
fn supports_remove_rigid_body_modes() {
    let mut m = plate_mesh(PlateIntegration::Full);
    let modes = m.rigid_body_modes();
    assert_eq!(modes.len(), 6);
    // every mode is an exact rigid motion: zero elastic force to first order
    let red0 = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).unwrap();
    let rm = ReducedModel::new(&m.model, &red0);
    for (name, v) in &modes {
        let q: Vec<f64> = rm.reference_q().iter().zip(v).map(|(x, d)| x + 1e-6 * d).collect();
        let (f, _) = rm.evaluate(&q, false).unwrap();
        let fmax = f.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(fmax < 1e-3, "{name}: {fmax}");
    }
    assert!(check_supported(m.model.n_coords, &m.model.constraints, &modes).is_err());
    for edge in [Edge::XStart, Edge::XEnd, Edge::YStart, Edge::YEnd] {
        m.support(edge, Support::SimplySupported, "ss");
    }
    check_supported(m.model.n_coords, &m.model.constraints, &modes).unwrap();
    let red = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).unwrap();
    assert_eq!(red.redundant(), 4); // r.z of each corner is held by both of its edges
    let mut c = plate_mesh(PlateIntegration::Full);
    c.support(Edge::XStart, Support::Clamped, "clamp");
    check_supported(c.model.n_coords, &c.model.constraints, &c.rigid_body_modes()).unwrap();
}

// ---- separate layer elements of the spatial elements

const H: [f64; 3] = [0.01, 0.004, 0.02];

fn separate_layouts() -> Vec<(Connection, Continuity)> {
    let mut v = Vec::new();
    for connection in [Connection::Type1, Connection::Type2] {
        for continuity in [Continuity::C0, Continuity::C1] {
            v.push((connection, continuity));
        }
    }
    v
}

fn separate<E: Element>(
    length: f64,
    width: f64,
    elements: [usize; 2],
    (connection, continuity): (Connection, Continuity),
    support_layers: SupportLayers,
) -> Body<E> {
    let layers = H.iter().map(|&h| Layer::isotropic(h, 1e9, 1e9, 1000.0 + 1e4 * h)).collect();
    let layout = Layout::Layers { connection, continuity };
    let body = Laminate { support_layers, ..Laminate::new(length, width, elements, layers, layout) };
    let kernel = generic(body.kernel_key().unwrap()).expect("generic kernel");
    Body::new(body, kernel).expect("valid body")
}

fn beam(layout: (Connection, Continuity), support_layers: SupportLayers) -> Body<Beam3d24> {
    separate(0.7, 0.05, [3, 1], layout, support_layers)
}

fn plate(layout: (Connection, Continuity), support_layers: SupportLayers) -> Body<Plate48> {
    separate(0.6, 0.4, [3, 2], layout, support_layers)
}

/// Every row holds in the reference state; (dofs, redundant) after elimination.
fn check(model: &Model, what: &str) -> (usize, usize) {
    for row in &model.constraints.rows {
        let v: f64 = row.terms.iter().map(|&(i, a)| a * model.reference[i]).sum();
        assert!((v - row.rhs).abs() < 1e-13, "{what}: {} violated by {}", row.label, v - row.rhs);
    }
    let red = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent");
    (red.n_reduced(), red.redundant())
}

#[test]
fn dofs_follow_the_design_and_no_tie_is_redundant() {
    let extra = 3 * (H.len() - 1);
    for layout in separate_layouts() {
        let per_node = if layout.1 == Continuity::C0 { 12 + extra } else { 12 };
        let b = beam(layout, SupportLayers::Reference);
        assert_eq!(check(&b.model, "beam"), (per_node * 4, 0), "beam {layout:?}");
        let p = plate(layout, SupportLayers::Reference);
        assert_eq!(check(&p.model, "plate"), (per_node * 12, 0), "plate {layout:?}");
    }
}

#[test]
fn supports_hold_the_reference_surface_and_naive_rows_are_redundant() {
    let l1 = H.len() - 1;
    for layout in separate_layouts() {
        let per_node = if layout.1 == Continuity::C0 { 12 + 3 * l1 } else { 12 };
        let naive = if layout.1 == Continuity::C0 { 3 * l1 } else { 6 * l1 };
        for (support_layers, redundant) in [(SupportLayers::Reference, 0), (SupportLayers::EveryLayer, naive)] {
            let mut b = beam(layout, support_layers);
            b.support_node(0, Support::Clamped, "clamp");
            assert_eq!(check(&b.model, "beam"), (per_node * 3, redundant), "beam {layout:?} {support_layers:?}");
            let mut p = plate(layout, support_layers);
            p.support(Edge::XStart, Support::Clamped, "clamp");
            let held = 3 * redundant;
            assert_eq!(check(&p.model, "plate"), (per_node * 9, held), "plate {layout:?} {support_layers:?}");
            p.support(Edge::XEnd, Support::SimplySupported, "ss");
            check(&p.model, "plate ss");
        }
    }
}

#[test]
fn loads_and_probes_land_on_the_layer_elements() {
    for layout in separate_layouts() {
        let mut b = beam(layout, SupportLayers::Reference);
        b.gravity(&[0.0, -10.0, 0.0]);
        b.point_load(&[0.7, 0.016, 0.01], &[3.0, 0.0, 0.0]);
        let mut p = plate(layout, SupportLayers::Reference);
        p.gravity(&[0.0, 0.0, -10.0]);
        p.point_load(&[0.3, 0.4, 0.016], &[3.0, 0.0, 0.0]);
        for (model, modes, mass, axis) in
            [(&b.model, b.rigid_body_modes(), b.mass(), 1), (&p.model, p.rigid_body_modes(), p.mass(), 2)]
        {
            let work = |v: &[f64]| -> f64 { v.iter().zip(&model.external_force).map(|(a, b)| a * b).sum() };
            assert!((work(&modes[axis].1) + 10.0 * mass).abs() < 1e-12 * mass, "{layout:?}");
            assert!((work(&modes[0].1) - 3.0).abs() < 1e-12, "{layout:?}");
            // every nodal position moved 1 mm along the stacking direction: every material point follows
            let mut e = model.reference.clone();
            for (i, x) in e.iter_mut().enumerate() {
                if i % 12 == axis {
                    *x += 1e-3;
                }
            }
            let d = if axis == 1 {
                b.displacement(&e, &[0.35, 0.017, 0.02])
            } else {
                p.displacement(&e, &[0.5, 0.1, 0.017])
            };
            assert!((d[axis] - 1e-3).abs() < 1e-15 && d[0].abs() < 1e-15, "{layout:?}: {d:?}");
        }
    }
}

// ---- the constant mass matrix M = ∫ ρ SᵀS dV0 of every element and layout

/// Σ_e u_eᵀ M_e u_e for a raw vector u.
fn quadratic(mass: &[(Vec<usize>, Vec<f64>)], u: &[f64]) -> f64 {
    mass.iter()
        .map(|(dofs, m)| {
            let n = dofs.len();
            (0..n).map(|i| (0..n).map(|j| u[dofs[i]] * m[i * n + j] * u[dofs[j]]).sum::<f64>()).sum::<f64>()
        })
        .sum()
}

/// The translation modes' quadratic form of the assembled mass matrices is the body's mass (rigid translation
/// at unit speed: kinetic energy ½ m), for every element and layout (C0 column: T_kᵀ M_k T_k), and each element
/// matrix is symmetric. Reference: ∫ ρ dV0 = Σ ρ_k h_k × width × length; tolerance 1e-12 relative.
#[test]
fn mass_matrices_weigh_the_body_in_every_layout() {
    let check = |mass: Vec<(Vec<usize>, Vec<f64>)>, modes: Vec<(String, Vec<f64>)>, total: f64, what: &str| {
        for (dofs, m) in &mass {
            let n = dofs.len();
            assert!((0..n).all(|i| (0..n).all(|j| m[i * n + j] == m[j * n + i])), "{what}: M symmetric");
        }
        for (name, u) in modes.iter().filter(|(name, _)| name.starts_with("translation")) {
            let got = quadratic(&mass, u);
            assert!((got - total).abs() < 1e-12 * total, "{what} {name}: {got} vs {total}");
        }
    };
    for layout in layouts() {
        let m = mesh(&[0.01, 0.004, 0.02], layout, SupportLayers::Reference);
        check(m.mass_matrices(), m.rigid_body_modes(), m.mass(), &format!("beam2d {layout:?}"));
    }
    for layout in separate_layouts() {
        let b = beam(layout, SupportLayers::Reference);
        check(b.mass_matrices(), b.rigid_body_modes(), b.mass(), &format!("beam3d {layout:?}"));
        let p = plate(layout, SupportLayers::Reference);
        check(p.mass_matrices(), p.rigid_body_modes(), p.mass(), &format!("plate {layout:?}"));
    }
    let p = plate_mesh(PlateIntegration::Full);
    check(p.mass_matrices(), p.rigid_body_modes(), p.mass(), "plate multi-layer");
}

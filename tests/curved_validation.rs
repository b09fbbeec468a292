//! Curved planar beams (beam2d with `body.radius`): a quarter-circle cantilever against Castigliano's theorem,
//! and the stress-free reference. Each test states its reference and tolerance.

mod common;

use std::f64::consts::PI;

use common::{DEFAULT, Route, SEPARATE_C0, SEPARATE_C1, TYPE1_C0, curved_cantilever_tip};
use laminate_ancf::report::Report;
use laminate_ancf::runtime::element::Beam2d12;
use laminate_ancf::runtime::kernel::{
    ElementKind, Geometry, Integration, KernelChoice, KernelKey, MaterialKind, select,
};
use laminate_ancf::runtime::model::{Body, Laminate, Layer, Layout, ReferenceLine};
use laminate_ancf::{Boundary, Load, Material, Plane, Problem, run_scene, scene};

const E: f64 = 2.07e11;
const R: f64 = 0.5;
const H: f64 = 0.01;
const W: f64 = 0.01;

/// A quarter-circle cantilever (R/h = 50, ν = 0), clamped at the arc's start, with `loads`, probing the tip's
/// reference line.
fn quarter_circle(elements: usize, loads: &[Load]) -> Report {
    quarter_circle_steps(elements, 1, loads)
}

/// The isotropic steel of the quarter circle (ν = 0, plane stress), as the material "layer".
fn steel() -> Material {
    Material::svk("layer", 2.07e11, 0.0, 7800.0).with_plane(Plane::Stress)
}

/// [`quarter_circle`] with `steps` load steps.
fn quarter_circle_steps(elements: usize, steps: usize, loads: &[Load]) -> Report {
    quarter_circle_with(elements, steps, steel(), 0.0, loads)
}

/// [`quarter_circle_steps`] with the layer's material `material` and fibre `angle`.
fn quarter_circle_with(elements: usize, steps: usize, material: Material, angle: f64, loads: &[Load]) -> Report {
    quarter_circle_laminate(elements, steps, &[(H, material, angle)], DEFAULT, loads)
}

/// The quarter circle with the layers `layers` (thickness, material, angle in degrees), bottom to top, formed by
/// `route`.
fn quarter_circle_laminate(
    elements: usize,
    steps: usize,
    layers: &[(f64, Material, f64)],
    route: Route,
    loads: &[Load],
) -> Report {
    let l = 0.5 * PI * R;
    let mut problem = route.apply(Problem::beam2d(l, W, elements).curved(R));
    for (h, m, a) in layers {
        problem = problem.ply(*h, m.clone(), *a);
    }
    let mut problem = problem.clamp(Boundary::XStart).probe("tip", [l, 0.0]).load_steps(steps);
    problem.loads.extend_from_slice(loads);
    run_scene(&problem, "quarter_circle.toml").expect("solves")
}

/// A force `force` at the quarter circle's tip (on its reference line).
fn tip_force(force: [f64; 2]) -> [Load; 1] {
    [Load::Point { at: vec![0.5 * PI * R, 0.0], force: force.to_vec() }]
}

/// Quarter-circle cantilever under a tip force, R/h = 50, ν = 0, tip displacement ≈ 1e-4 R (linear range).
/// Reference: Castigliano's theorem for a thin curved bar with bending, axial and shear flexibility
/// ([`curved_cantilever_tip`], κ = 5/6, G = E/2); the shear and axial terms are ~1e-4 of the bending one here.
/// Two load cases (F along x, F along y), both tip components each. Tolerance: 1% of |δ| at 32 and 64 elements
/// (2.8° and 1.4° per element); the error must fall with every refinement from 1 to 64 elements.
///
/// **Membrane locking** is what sets the mesh: a curved Beam2D12 cannot bend inextensibly (its cubic position
/// field cannot keep the arc length while the curvature changes), so coarse curved elements are far too stiff —
/// one element per quarter circle gives 1e-3 of the deflection, 8 elements 25% too little, 16 elements 2%. The
/// error falls like l_e⁴ (≈ 16× per halving) until the mesh resolves it.
#[test]
fn quarter_circle_cantilever_matches_castigliano() {
    let (ei, ea, kga) = (E * W * H.powi(3) / 12.0, E * W * H, 5.0 / 6.0 * 0.5 * E * W * H);
    let p = 1e-4 * ei / (R * R);
    for force in [[p, 0.0], [0.0, p]] {
        let reference = curved_cantilever_tip(R, 0.5 * PI, ei, ea, kga, force);
        let bending_only = curved_cantilever_tip(R, 0.5 * PI, ei, f64::INFINITY, f64::INFINITY, force);
        let size = reference[0].hypot(reference[1]);
        println!(
            "F = {force:?}: Castigliano tip [{:.6e}, {:.6e}] (bending only [{:.6e}, {:.6e}])",
            reference[0], reference[1], bending_only[0], bending_only[1]
        );
        let loads = tip_force(force);
        let mut errors = Vec::new();
        for n in [1, 2, 4, 8, 16, 32, 64] {
            let report = quarter_circle(n, &loads);
            assert_eq!(report.kernel_name, "beam2d12-svk_aniso-poisson_split-L1-general");
            let d = &report.probes[0].displacement;
            let err = (d[0] - reference[0]).hypot(d[1] - reference[1]) / size;
            println!("  elements {n:2}: tip [{:.6e}, {:.6e}], error {err:.3e} of |δ|", d[0], d[1]);
            errors.push(err);
        }
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!("  observed orders {orders:.2?}");
        assert!(errors[5] < 1e-2 && errors[6] < 1e-2, "F = {force:?}: errors {errors:.3?}");
        for pair in errors.windows(2) {
            assert!(pair[1] < pair[0], "F = {force:?}: error does not fall with refinement: {errors:.3?}");
        }
    }
}

/// The curved reference is stress-free: with no load the solve returns zero displacement (tolerance 1e-12 R),
/// and every element's elastic force at e = e0 vanishes (tolerance 1e-12 of the force of a 1% stretch).
#[test]
fn curved_reference_is_stress_free() {
    let report = quarter_circle(8, &[]);
    let d = &report.probes[0].displacement;
    assert!(d[0].abs() <= 1e-12 * R && d[1].abs() <= 1e-12 * R, "{d:?}");

    for layers in [vec![H], vec![0.3 * H, 0.5 * H, 0.2 * H]] {
        let layup = layers.iter().map(|&h| Layer::isotropic(h, 0.0, 0.5 * E, 7800.0)).collect();
        let body = Laminate::<Beam2d12> {
            line: ReferenceLine::Arc { radius: R },
            ..Laminate::new(0.5 * PI * R, W, [6, 1], layup, Layout::MultiLayerElement)
        };
        let key = KernelKey {
            element: ElementKind::Beam2D12,
            material: MaterialKind::SvkIsotropic,
            integration: Integration::Full,
            layers: layers.len(),
            geometry: Geometry::General,
            column: None,
        };
        // The catalogued (generated) kernel where there is one, and the generic reference.
        for choice in [KernelChoice::Auto, KernelChoice::Generic] {
            let (kernel, _) = select(key, choice).expect("a general kernel");
            let mesh = Body::new(body.clone(), kernel.clone()).expect("curved mesh");
            let model = &mesh.model;
            for el in &model.elements {
                let e0: Vec<f64> = el.dofs.iter().map(|&i| model.reference[i]).collect();
                let stretched: Vec<f64> = e0.iter().map(|v| 1.01 * v).collect();
                let (mut q, mut q_ref) = (vec![0.0; 12], vec![0.0; 12]);
                el.kernel.force(&e0, &el.params, &mut q);
                el.kernel.force(&stretched, &el.params, &mut q_ref);
                let scale = q_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let worst = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(worst <= 1e-12 * scale, "{} ({choice:?}): |Q(e0)| = {worst:e} vs {scale:e}", el.label);
            }
            // The arc's end is where the circle puts it (nodes sit exactly on the arc).
            let end = &model.reference[6 * 6..6 * 6 + 6];
            assert!((end[0] - R).abs() < 1e-14 && (end[1] - R).abs() < 1e-14 && end[2].abs() < 1e-15);
        }
    }
}

/// Bad input: a curved type 2 plate or beam3d laminate, a radius inside the half thickness, and a type 2 laminate are rejected with errors
/// naming `body.radius`; a generated kernel for a curved beam the catalogue lacks (4 isotropic layers) is an error
/// naming `body.kernel`.
#[test]
fn curved_bad_input_names_the_key() {
    let base = |extra: &str, element: &str, layers: &str| {
        format!(
            r#"
[analysis]
kind = "static"
[body]
element = "{element}"
length = 1.0
width = 0.1
elements = {}
{extra}
{layers}
[materials.steel]
model = "svk"
youngs_modulus = 2.0e11
poisson_ratio = 0.0
density = 7800.0
"#,
            if element == "plate" { "[2, 2]" } else { "4" }
        )
    };
    let one = "[[body.layers]]\nthickness = 0.01\nmaterial = \"steel\"";
    let two = format!("{one}\n{one}");
    let cases = [
        (base("radius = 1.0\nconnection = \"type2\"", "plate", &two), "body.radius"),
        (base("radius = 1.0\nconnection = \"type2\"", "beam3d", &two), "body.radius"),
        (base("radius = 0.004", "beam2d", one), "body.radius"),
        (base("radius = -1.0", "beam2d", one), "body.radius"),
        (base("radius = 1.0\nconnection = \"type2\"", "beam2d", &two), "body.radius"),
    ];
    for (text, key) in cases {
        let err = scene::load_str(&text, "bad.toml").expect_err("rejected");
        assert!(err.to_string().contains(key), "{err}");
    }
    let four = format!("{two}\n{two}");
    let text = base("radius = 1.0\nkernel = \"generated\"", "beam2d", &four);
    let scene = scene::load_str(&text, "bad.toml").expect("valid scene");
    let err = run_scene(&scene, "bad.toml").err().expect("no generated general kernel");
    assert!(err.to_string().contains("body.kernel") && err.to_string().contains("general"), "{err}");
}

/// Large deflection of the quarter-circle cantilever (R/h = 50, ν = 0): a tip force along +x with
/// F R²/EI = 2 opens the arc (tip displacement ≈ 0.8 R). Reference: the inextensible Kirchhoff rod with natural
/// curvature 1/R by shooting ([`curved_elastica_tip`]); at this slenderness the extension and shear the
/// element carries move the tip by ~1e-4 R. 32 elements (enough for membrane locking, above), 20 load steps.
/// Tolerance: tip displacement within 0.1% of its magnitude (measured 4e-5).
#[test]
fn quarter_circle_large_deflection_matches_the_curved_elastica() {
    let ei = E * W * H.powi(3) / 12.0;
    let p = 2.0 * ei / (R * R);
    let (x, y) = common::curved_elastica_tip(0.5 * PI * R, 1.0 / R, ei, [p, 0.0]);
    let reference = [x - R, y - R];
    let size = reference[0].hypot(reference[1]);
    let loads = tip_force([p, 0.0]);
    let report = quarter_circle_steps(32, 20, &loads);
    let d = &report.probes[0].displacement;
    let err = (d[0] - reference[0]).hypot(d[1] - reference[1]) / size;
    println!(
        "tip [{:.6e}, {:.6e}] vs rod [{:.6e}, {:.6e}]: error {err:.3e} of |δ| = {size:.4e} (R = {R})",
        d[0], d[1], reference[0], reference[1]
    );
    assert!(err < 1e-3, "error {err:.3e}");
}

/// The example scene scenes/curved_cantilever.toml (the large-deflection case above with 10 load steps) loads,
/// runs on the generated general kernel (no notice), and matches the curved elastica to 0.1% of |δ|.
#[test]
fn example_scene_runs() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/curved_cantilever.toml");
    let scene = scene::load_file(std::path::Path::new(path)).expect("valid example scene");
    let report = run_scene(&scene, path).expect("solves");
    assert_eq!(report.kernel_name, "beam2d12-svk_aniso-poisson_split-L1-general");
    assert!(report.notices.is_empty(), "{:?}", report.notices);
    let ei = E * W * H.powi(3) / 12.0;
    let (x, y) = common::curved_elastica_tip(0.5 * PI * R, 1.0 / R, ei, [2.0 * ei / (R * R), 0.0]);
    let d = &report.probes[0].displacement;
    let err = (d[0] - (x - R)).hypot(d[1] - (y - R)) / (x - R).hypot(y - R);
    assert!(err < 1e-3, "error {err:.3e}");
}

/// The material frame of a curved beam is the local tangent frame: an orthotropic ply whose fibre is along the
/// beam axis (angle 0; E1 = E, E2 = E3 = E/10, ν = 0, G = E/2 as the isotropic case) bends the quarter circle
/// like the isotropic E everywhere along the arc — also near the tip, where the tangent is the global y axis
/// (a law applied in global axes would see E2 there). Reference: the Castigliano tip of the isotropic case;
/// tolerance 0.5% of |δ| at 32 elements. Turned by 90° (fibre across the beam: bending modulus E2), the tip
/// moves ~10× as far (checked within 5% of 10× the E1 deflection; E1 still sets the thickness-direction terms).
#[test]
fn orthotropic_fibre_follows_the_tangent() {
    let (ei, ea, kga) = (E * W * H.powi(3) / 12.0, E * W * H, 5.0 / 6.0 * 0.5 * E * W * H);
    let p = 1e-4 * ei / (R * R);
    let force = [p, 0.0];
    let reference = curved_cantilever_tip(R, 0.5 * PI, ei, ea, kga, force);
    let size = reference[0].hypot(reference[1]);
    let (e2, g) = (0.1 * E, 0.5 * E);
    let ply = Material::orthotropic("layer", [E, e2, e2], [0.0, 0.0, 0.0], [g, g, g], 1600.0);
    let loads = tip_force(force);
    let along = quarter_circle_with(32, 1, ply.clone(), 0.0, &loads);
    let d = &along.probes[0].displacement;
    let err = (d[0] - reference[0]).hypot(d[1] - reference[1]) / size;
    println!(
        "fibre along the tangent: tip [{:.6e}, {:.6e}] vs [{:.6e}, {:.6e}], error {err:.3e}",
        d[0], d[1], reference[0], reference[1]
    );
    assert!(err < 5e-3, "error {err:.3e}");
    let across = quarter_circle_with(32, 1, ply, 90.0, &loads);
    let d = &across.probes[0].displacement;
    let ratio = d[0].hypot(d[1]) / size;
    println!("fibre across: |δ| ratio {ratio:.4}");
    assert!((ratio - 10.0).abs() < 0.5, "ratio {ratio}");
}

/// Curved laminates on every connection type 1 layout: three layers of the same steel (0.3 h, 0.5 h, 0.2 h) under
/// the small tip force of the Castigliano test, 32 elements. The multi-layer element (C1, combined) equals separate
/// C1 layer elements, and the C0 column equals separate C0 layer elements, to 1e-9 of |δ| (the same kinematics;
/// ARCHITECTURE.md §7); all four are within 1% of the homogeneous Castigliano tip (C0 adds zig-zag freedom, which a
/// homogeneous section does not use).
#[test]
fn curved_laminate_layouts_agree() {
    let (ei, ea, kga) = (E * W * H.powi(3) / 12.0, E * W * H, 5.0 / 6.0 * 0.5 * E * W * H);
    let force = [1e-4 * ei / (R * R), 0.0];
    let reference = curved_cantilever_tip(R, 0.5 * PI, ei, ea, kga, force);
    let size = reference[0].hypot(reference[1]);
    let layers: Vec<(f64, Material, f64)> = [0.3, 0.5, 0.2].iter().map(|f| (f * H, steel(), 0.0)).collect();
    let loads = tip_force(force);
    let run = |route: Route| {
        let report = quarter_circle_laminate(32, 1, &layers, route, &loads);
        let d = &report.probes[0].displacement;
        [d[0], d[1]]
    };
    let c1 = run(DEFAULT);
    let c1_separate = run(SEPARATE_C1);
    let c0 = run(TYPE1_C0);
    let c0_separate = run(SEPARATE_C0);
    let diff = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) / size;
    println!(
        "C1 combined vs separate {:.2e}, C0 column vs separate {:.2e}",
        diff(c1, c1_separate),
        diff(c0, c0_separate)
    );
    assert!(diff(c1, c1_separate) < 1e-9 && diff(c0, c0_separate) < 1e-9);
    for (name, d) in [("C1", c1), ("C0", c0)] {
        let err = diff(d, reference);
        println!("{name}: tip [{:.6e}, {:.6e}], error {err:.3e} of |δ|", d[0], d[1]);
        assert!(err < 1e-2, "{name}: {err:.3e}");
    }
}

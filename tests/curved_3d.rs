//! Curved spatial bodies (`body.radius` on beam3d and plate): the quarter-circle cantilever of
//! tests/curved_validation.rs on BE24 in and out of its plane, a cylindrical Plate48 strip against the curved
//! beam2d, the stress-free reference and the self-weight of the curved body. Each test states its reference,
//! source and tolerance; the numbers are printed (`cargo test --release --test curved_3d -- --nocapture`).

mod common;

use std::f64::consts::PI;
use std::sync::Arc;

use common::rectangle_torsion_constant;
use laminate_ancf::report::{KernelUsed, Report};
use laminate_ancf::runtime::constraints::{ConstraintRow, DEFAULT_TOLERANCE, check_supported, eliminate};
use laminate_ancf::runtime::element::{Beam2d12, Beam3d24, Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::generic::{Beam3dLayout, GenericBeam3D24Svk, GenericPlate48Svk};
use laminate_ancf::runtime::kernel::{
    ElementKind, Geometry, Integration, KernelChoice, KernelKey, MaterialKind, select,
};
use laminate_ancf::runtime::model::{
    Body, Connection, Continuity, Edge as PlateEdge, Laminate, Layer, Layout as LayerLayout, Model, ReducedModel,
    ReferenceLine, Support, Support as PlateSupport,
};
use laminate_ancf::runtime::solver::{StaticOptions, solve_static};
use laminate_ancf::{BodyKind, Boundary, LayerElements, Load, Material, Plane, Problem, run_scene, scene};

const E: f64 = 2.07e11;
const R: f64 = 0.5;
const H: f64 = 0.01;
const W: f64 = 0.01;

/// Arc length of the quarter circle.
fn quarter() -> f64 {
    0.5 * PI * R
}

/// The quarter circle (R = 0.5) of `element` ("beam2d", "beam3d" or "plate") with `elements` elements along the
/// arc (plates: `[elements, across]`), no layers yet and the element's default integration; spatial elements get
/// `full` in [`quarter_circle`] unless one is set.
fn arc(element: &str, elements: usize, across: usize) -> Problem {
    let l = quarter();
    let body = match element {
        "beam2d" => Problem::beam2d(l, W, elements),
        "beam3d" => Problem::beam3d(l, W, elements),
        "plate" => Problem::plate(l, W, [elements, across]),
        _ => panic!("no element {element:?}"),
    };
    body.curved(R)
}

/// The quarter-circle cantilever `body` (from [`arc`]; clamped at the arc's start, ν = 0 steel) with the layers
/// `layers` (thickness, material "steel" or "alu"), `loads` in `steps` load steps and a probe at the tip's
/// reference line.
fn quarter_circle(body: Problem, steps: usize, layers: &[(f64, &str)], loads: &[Load]) -> Report {
    let l = quarter();
    let planar = body.body.kind == BodyKind::Beam2d;
    let mut problem =
        if !planar && body.body.integration.is_none() { body.integration(Integration::Full) } else { body };
    for &(h, name) in layers {
        let material = match name {
            "steel" => Material::svk("steel", E, 0.0, 7800.0),
            "alu" => Material::svk("alu", 7.0e10, 0.0, 2700.0),
            _ => panic!("no material {name:?}"),
        };
        problem = problem.layer(h, if planar { material.with_plane(Plane::Stress) } else { material });
    }
    let tip = match problem.body.kind {
        BodyKind::Beam2d => vec![l, 0.0],
        BodyKind::Plate => vec![l, 0.5 * W, 0.0],
        _ => vec![l, 0.0, 0.0],
    };
    let mut problem = problem.clamp(Boundary::XStart).probe("tip", tip).load_steps(steps);
    problem.loads.extend_from_slice(loads);
    run_scene(&problem, "curved_3d.toml").expect("solves")
}

/// A point force `force` at `at`.
fn point(at: &[f64], force: &[f64]) -> [Load; 1] {
    [Load::Point { at: at.to_vec(), force: force.to_vec() }]
}

const ONE_LAYER: &[(f64, &str)] = &[(0.01, "steel")];
const TWO_LAYERS: &[(f64, &str)] = &[(0.006, "steel"), (0.004, "alu")];

/// In-plane tip force on the curved beam3d vs the curved beam2d (same quarter circle, 16 elements, ν = 0, full
/// integration, plane stress beam2d; one steel layer and a steel/aluminium laminate on the combined element),
/// for a linear load (F R²/EI = 1e-4, tip ≈ 1e-4 R) and a large one (F R²/EI = 1, tip ≈ 0.5 R, 10 steps).
/// Reference: BE24 restricted to the x–y plane is Beam2D12's kinematics (r_z stays ẑ, E13 = E23 = E33 = 0 at
/// ν = 0), and the general kernels use the same Gram–Schmidt frame. The scenes run each element's own "full"
/// rule — BE24 Chrono's 3 × 2 × 2, Beam2D12 5 × 3 — which are both exact for a prismatic element in the linear
/// range but not on a curved reference (det J0 and J0⁻¹ make the integrand rational): the scenes agree to
/// 1e-4 of |δ| (measured 2.3e-5 at 16 elements); [`matched_rule_beam3d_and_plate_equal_beam2d`] removes the rule
/// difference and agrees to 1e-6.
#[test]
fn curved_beam3d_in_plane_equals_curved_beam2d() {
    let ei = E * W * H.powi(3) / 12.0;
    for (layers, name) in [(ONE_LAYER, "steel"), (TWO_LAYERS, "steel/alu")] {
        for (scale, steps) in [(1e-4, 1), (1.0, 10)] {
            let p = scale * ei / (R * R);
            let at = quarter();
            let load2 = point(&[at, 0.0], &[p, p]);
            let load3 = point(&[at, 0.0, 0.0], &[p, p, 0.0]);
            let planar = quarter_circle(arc("beam2d", 16, 1), steps, layers, &load2);
            let spatial = quarter_circle(arc("beam3d", 16, 1), steps, layers, &load3);
            assert!(spatial.kernel_name.ends_with("-general"), "{}", spatial.kernel_name);
            assert!(spatial.notices.iter().any(|n| n.contains("generic")), "{:?}", spatial.notices);
            let (d2, d3) = (&planar.probes[0].displacement, &spatial.probes[0].displacement);
            let size = d2[0].hypot(d2[1]);
            let err = (d3[0] - d2[0]).hypot(d3[1] - d2[1]).hypot(d3[2]) / size;
            println!(
                "{name}, F R²/EI = {scale:e}: beam2d [{:.9e}, {:.9e}], beam3d [{:.9e}, {:.9e}, {:.1e}], rel {err:.2e}",
                d2[0], d2[1], d3[0], d3[1], d3[2]
            );
            assert!(err < 1e-4, "{name}, scale {scale}: rel {err:e}");
        }
    }
}

/// Tip displacement along z of the quarter-circle cantilever (clamped at θ = 0, tip at φ = π/2) under an
/// out-of-plane tip force P ẑ, by Castigliano's theorem for a thin curved bar (Timoshenko, *Strength of
/// Materials*, Part I, "Deflection of curved bars", out-of-plane loading; Roark ch. 9): at θ the arm to the tip
/// is d = R (sin φ − sin θ, cos θ − cos φ, 0), the moment d × P ẑ splits into torsion T = M·t and bending
/// M_b = M·n about the in-plane normal n, the shear is P: δ = ∫ (T²/GJ + M_b²/EI_n + P²/κGA) R dθ / P.
/// Composite Simpson, 2000 intervals.
fn out_of_plane_tip(p: f64, gj: f64, ei_n: f64, kga: f64) -> f64 {
    let (n, phi) = (2000, 0.5 * PI);
    let h = phi / n as f64;
    let mut d = 0.0;
    for i in 0..=n {
        let th = i as f64 * h;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let arm = [R * (phi.sin() - th.sin()), R * (th.cos() - phi.cos())];
        let m = [arm[1] * p, -arm[0] * p];
        let (t, nn) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
        let torsion = m[0] * t[0] + m[1] * t[1];
        let bending = m[0] * nn[0] + m[1] * nn[1];
        d += w * (torsion * torsion / gj + bending * bending / ei_n + p * p / kga) * R;
    }
    d * h / 3.0 / p
}

/// Out-of-plane tip force on the curved beam3d (quarter circle, square 10 mm section, R/h = 50, ν = 0, full
/// integration, tip ≈ 1e-4 R: linear range). Reference: Castigliano ([`out_of_plane_tip`]) with EI_n = E h⁴/12,
/// shear GA (κ = 1: the full BE24 continuum has no shear correction; the term is ~1e-4 of the others) and two
/// torsion constants: Saint-Venant's J = 0.1406 h⁴ ([`rectangle_torsion_constant`]) and the polar moment
/// I_p = h⁴/6 that BE24 carries — its cross-section cannot warp (r_y, r_z are constant over the section), so its
/// torsional stiffness is G I_p, 18.6% above Saint-Venant's for a square. Tolerances: within 1% of the G I_p
/// reference at 32 elements, and stiffer than the Saint-Venant reference by 3–12% (the known BE24 torsion error,
/// diluted by the bending share of the energy).
#[test]
fn curved_beam3d_out_of_plane_matches_castigliano_with_the_be24_torsion_constant() {
    let g = 0.5 * E;
    let (ei, ip, j) = (E * H.powi(4) / 12.0, H.powi(4) / 6.0, rectangle_torsion_constant(H, H));
    let p = 1e-4 * ei / (R * R);
    let saint_venant = out_of_plane_tip(p, g * j, ei, g * H * H);
    let polar = out_of_plane_tip(p, g * ip, ei, g * H * H);
    println!(
        "Castigliano tip δz: Saint-Venant J {saint_venant:.6e}, BE24 polar I_p {polar:.6e} (J/I_p = {:.4})",
        j / ip
    );
    let at = quarter();
    let loads = point(&[at, 0.0, 0.0], &[0.0, 0.0, p]);
    let mut last = (0.0, 0.0);
    for n in [8, 16, 32] {
        let report = quarter_circle(arc("beam3d", n, 1), 1, ONE_LAYER, &loads);
        let d = &report.probes[0].displacement;
        let rotation = report.probes[0].rotation.clone().unwrap_or_default();
        let (vs_polar, vs_sv) = (d[2] / polar - 1.0, d[2] / saint_venant - 1.0);
        println!(
            "  elements {n:2}: tip δz {:.6e} (in-plane {:.1e}, {:.1e}), rotation {rotation:?}: vs G I_p {vs_polar:+.3e}, vs \
             Saint-Venant {vs_sv:+.3e}",
            d[2], d[0], d[1]
        );
        last = (vs_polar, vs_sv);
    }
    assert!(last.0.abs() < 1e-2, "vs G I_p: {:e}", last.0);
    assert!(-0.12 < last.1 && last.1 < -0.03, "vs Saint-Venant: {:e}", last.1);
}

/// Static solve of a model with its rigid modes; returns the raw coordinates at equilibrium.
fn solve(model: &Model, rigid: &[(String, Vec<f64>)], steps: usize) -> Vec<f64> {
    check_supported(model.n_coords, &model.constraints, rigid).expect("supported");
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    let reduced = ReducedModel::new(model, &reduction);
    let options = StaticOptions { load_steps: steps, max_iterations: 30, ..StaticOptions::default() };
    let solution = solve_static(&reduced, &options).expect("converges");
    reduced.raw_coordinates(&solution.q)
}

/// A cylindrical Plate48 panel (the quarter circle along x in the x–z plane, width W along y) of `layers`,
/// nx × ny elements, ν = 0, full integration, on the generic general kernel.
fn panel(layers: Vec<Layer>, nx: usize, ny: usize) -> Body<Plate48> {
    let body = Laminate::<Plate48> {
        line: ReferenceLine::Arc { radius: R },
        ..Laminate::new(quarter(), W, [nx, ny], layers, LayerLayout::MultiLayerElement)
    };
    let key = body.kernel_key().expect("a plate key");
    let (kernel, _) = select(key, KernelChoice::Generic).expect("generic general plate kernel");
    Body::new(body, kernel).expect("curved plate")
}

fn steel_plate(thickness: f64, density: f64) -> Layer {
    Layer::isotropic(thickness, 0.0, 0.5 * E, density)
}

/// Cylindrical plate strip (width W = 10 mm ≪ R = 0.5, ν = 0, full, 16 × 1 elements) clamped at x = 0 with a
/// line load f (N/m, in the x–z plane, F R²/EI = 1e-4 per unit width) on the free curved end, vs the curved
/// beam2d of the same section (plane stress, width W, 16 elements, tip force f W with (x, z) → (x, y)).
/// Reference: with ν = 0 and r_y = ŷ the plate's y-uniform fields are Beam2D12's (E22 = E12 = E23 = 0), and a
/// y-uniform load keeps them so. Each element on its own full rule (Plate48 4 × 4 × 2, Beam2D12 5 × 3: see
/// [`curved_beam3d_in_plane_equals_curved_beam2d`] for why they differ on a curved reference): tolerance 1e-4
/// of |δ| (measured 2.6e-5), both load directions; on the matched rule 1e-6 (below).
#[test]
fn cylindrical_plate_strip_equals_curved_beam2d() {
    let ei = E * W * H.powi(3) / 12.0;
    let p = 1e-4 * ei / (R * R);
    for dir in [[1.0, 0.0], [0.0, 1.0]] {
        let mut m = panel(vec![steel_plate(H, 7800.0)], 16, 1);
        m.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
        m.edge_load(PlateEdge::XEnd, [dir[0] * p / W, 0.0, dir[1] * p / W]);
        let e = solve(&m.model, &m.rigid_body_modes(), 1);
        let dp = m.displacement(&e, &[quarter(), 0.5 * W, 0.0]);
        let loads = point(&[quarter(), 0.0], &[dir[0] * p, dir[1] * p]);
        let beam = quarter_circle(arc("beam2d", 16, 1), 1, ONE_LAYER, &loads);
        let db = &beam.probes[0].displacement;
        let size = db[0].hypot(db[1]);
        let err = (dp[0] - db[0]).hypot(dp[2] - db[1]).hypot(dp[1]) / size;
        println!(
            "load {dir:?}: plate [{:.9e}, {:.1e}, {:.9e}], beam2d [{:.9e}, {:.9e}], rel {err:.2e}",
            dp[0], dp[1], dp[2], db[0], db[1]
        );
        assert!(err < 1e-4, "{dir:?}: rel {err:e}");
    }
}

/// The curved references are stress-free: with a zero load the beam3d (one and two layers, 8 elements) and the
/// cylindrical plate (8 × 2) scenes return zero displacement, on `full` and (two layers) `poisson_split` — whose
/// beam3d kernel has the extra neutral-axis region — on the combined element and on separate layer elements
/// (C1 and C0, whose references are the mid-surface field shifted along the normal; a single-layer type 2).
/// Tolerance: 1e-12 R.
#[test]
fn curved_spatial_references_are_stress_free() {
    let at = quarter();
    let zero3 = point(&[at, 0.0, 0.0], &[0.0, 0.0, 0.0]);
    let (beam, plate) = (arc("beam3d", 8, 1), arc("plate", 8, 2));
    let split = Integration::PoissonSplit;
    for (element, elements, body, layers) in [
        ("beam3d", "8", beam.clone(), ONE_LAYER),
        ("beam3d", "8", beam.clone(), TWO_LAYERS),
        ("plate", "[8, 2]", plate.clone(), ONE_LAYER),
        ("plate", "[8, 2]", plate.clone(), TWO_LAYERS),
        ("beam3d|poisson_split", "8", beam.clone().integration(split), TWO_LAYERS),
        ("plate|poisson_split", "[8, 2]", plate.clone().integration(split), TWO_LAYERS),
        (
            "beam3d|full|layer_elements = \"separate\"",
            "8",
            beam.clone().layer_elements(LayerElements::Separate),
            TWO_LAYERS,
        ),
        ("beam3d|full|continuity = \"C0\"", "8", beam.clone().continuity(Continuity::C0), TWO_LAYERS),
        (
            "plate|poisson_split|layer_elements = \"separate\"",
            "[8, 2]",
            plate.clone().integration(split).layer_elements(LayerElements::Separate),
            TWO_LAYERS,
        ),
        ("plate|full|continuity = \"C0\"", "[8, 2]", plate.clone().continuity(Continuity::C0), TWO_LAYERS),
        ("beam3d|full|connection = \"type2\"", "8", beam.clone().connection(Connection::Type2), ONE_LAYER),
    ] {
        let report = quarter_circle(body, 1, layers, &zero3);
        let d = &report.probes[0].displacement;
        println!("{element} {elements}: {} on {}, tip {d:?}", report.kernel_name, report.dofs);
        assert!(report.kernel_name.ends_with("-general"), "{}", report.kernel_name);
        assert!(d.iter().all(|v| v.abs() <= 1e-12 * R), "{element}: {d:?}");
    }
}

/// Densities and thicknesses of the asymmetric laminate of the weight test (bottom to top).
const LAMINATE: [(f64, f64); 3] = [(0.01, 1000.0), (0.004, 7800.0), (0.02, 2700.0)];

/// Weight of the curved laminate: Σ ρ_k g W L (h_k − (t_k² − b_k²)/(2R)) (∫ (1 − y/R) dy over each layer, the
/// normal coordinate y towards the centre), and the straight body's Σ ρ_k g W L h_k.
fn curved_weight(g: f64) -> (f64, f64) {
    let total: f64 = LAMINATE.iter().map(|l| l.0).sum();
    let mut bottom = -0.5 * total;
    let (mut curved, mut straight) = (0.0, 0.0);
    for (h, rho) in LAMINATE {
        let top = bottom + h;
        curved += rho * g * W * quarter() * (h - (top * top - bottom * bottom) / (2.0 * R));
        straight += rho * g * W * quarter() * h;
        bottom = top;
    }
    (curved, straight)
}

/// Self-weight of the curved bodies (asymmetric 3-layer laminate, 40 elements along the quarter circle: 2.25°
/// each; the combined element and separate type 1 C0 layer elements): the virtual work of the translation along the gravity direction equals the weight of the curved body
/// ([`curved_weight`], exact for the arc). Tolerance: 2e-4 relative — the interpolated reference is thinner than
/// the arc mid-element by θ_e²/8 = 1.9e-4 (see `ReferenceLine::Arc`); the straight measure (no det J0) is off by
/// more than 1e-3, which the test checks it sees.
#[test]
fn curved_spatial_gravity_is_the_weight_of_the_curved_body() {
    let g = -9.81;
    let (weight, straight) = curved_weight(g);
    assert!((straight - weight).abs() > 1e-3 * weight.abs());
    let work = |mode: &[f64], force: &[f64]| -> f64 { mode.iter().zip(force).map(|(a, b)| a * b).sum() };

    let layers = LAMINATE
        .iter()
        .map(|&(thickness, density)| Layer::isotropic(thickness, 0.0, 0.5 * E, density))
        .collect::<Vec<_>>();
    let line = ReferenceLine::Arc { radius: R };
    let separate = LayerLayout::Layers { connection: Connection::Type1, continuity: Continuity::C0 };
    for layout in [LayerLayout::MultiLayerElement, separate] {
        let body = Laminate::<Beam3d24> { line, ..Laminate::new(quarter(), W, [40, 1], layers.clone(), layout) };
        let key = body.kernel_key().expect("a key");
        let (kernel, _) = select(key, KernelChoice::Generic).expect("generic general BE24 kernel");
        let mut beam = Body::new(body, kernel).expect("beam");
        beam.gravity(&[0.0, g, 0.0]);
        let w_beam = work(&beam.rigid_body_modes()[1].1, &beam.model.external_force);
        println!(
            "beam3d 40 el {layout:?}: weight {w_beam:.8} vs curved body {weight:.8}, rel {:.2e}",
            w_beam / weight - 1.0
        );
        assert!((w_beam / weight - 1.0).abs() < 2e-4, "{layout:?}");

        let layers: Vec<Layer> = LAMINATE.iter().map(|&(h, rho)| steel_plate(h, rho)).collect();
        let plate_body = Laminate::<Plate48> { line, ..Laminate::new(quarter(), W, [40, 2], layers, layout) };
        let key = plate_body.kernel_key().expect("a key");
        let (kernel, _) = select(key, KernelChoice::Generic).expect("generic general plate kernel");
        let mut plate = Body::new(plate_body, kernel).expect("curved plate");
        plate.gravity(&[0.0, 0.0, g]);
        let w_plate = work(&plate.rigid_body_modes()[2].1, &plate.model.external_force);
        println!(
            "plate 40×2 {layout:?}: weight {w_plate:.8} vs curved body {weight:.8}, rel {:.2e}",
            w_plate / weight - 1.0
        );
        assert!((w_plate / weight - 1.0).abs() < 2e-4, "{layout:?}");
    }
}

/// Bad input on curved spatial bodies: a type 2 laminate (beam3d and plate) and a radius inside the half
/// thickness are errors naming `body.radius`; an uncatalogued generated kernel is an error naming `body.kernel`; moments
/// and rotation probes work (no error). (Simply supported curved plate edges: the Scordelis–Lo roof test.)
#[test]
fn curved_spatial_bad_input_names_the_key() {
    let base = |element: &str, extra: &str, support: &str| {
        format!(
            r#"
[analysis]
kind = "static"
[body]
element = "{element}"
length = 1.0
width = 0.1
elements = {}
radius = 1.0
{extra}
[[body.layers]]
thickness = 0.01
material = "steel"
[[body.layers]]
thickness = 0.01
material = "steel"
[materials.steel]
model = "svk"
youngs_modulus = 2.0e11
poisson_ratio = 0.0
density = 7800.0
[[supports]]
at = "x=0"
kind = "{support}"
"#,
            if element == "plate" { "[2, 1]" } else { "4" }
        )
    };
    for element in ["beam3d", "plate"] {
        for extra in ["connection = \"type2\"", "radius = 0.005"] {
            let text = base(element, extra, "clamped").replace("radius = 1.0\nradius = 0.005", "radius = 0.005");
            let err = scene::load_str(&text, "bad.toml").expect_err("rejected");
            assert!(err.to_string().contains("body.radius"), "{element} {extra}: {err}");
        }
        // `full` isotropic curved kernels are not in the default catalogue (the curved 3D defaults use the split).
        let text = base(element, "kernel = \"generated\"\nintegration = \"full\"", "clamped");
        let scene = scene::load_str(&text, "bad.toml").expect("valid scene");
        let err = run_scene(&scene, "bad.toml").err().expect("no generated general kernel");
        assert!(err.to_string().contains("body.kernel"), "{err}");
    }
    // a tip moment about the tangent and a rotation probe on the curved beam3d
    let text = format!(
        "{}\n[[loads]]\nkind = \"moment\"\nat = \"x=L\"\nmoment = [0.0, 0.0, 1.0e-3]\n[[probes]]\nname = \"tip\"\nat = [1.0, 0.0, 0.0]\n",
        base("beam3d", "", "clamped")
    );
    let scene = scene::load_str(&text, "moment.toml").expect("valid scene");
    let report = run_scene(&scene, "moment.toml").expect("solves");
    let rotation = report.probes[0].rotation.clone().expect("rotation probe");
    println!("curved beam3d tip moment: rotation {rotation:?}");
    assert!(rotation[2] > 0.0 && rotation.iter().all(|v| v.is_finite()));
}

/// Tip displacement of the quarter-circle cantilever (16 elements, one ν = 0 steel layer, clamped at the start)
/// under the in-plane tip force `f` in `steps` load steps, for `element` (beam2d: Beam2D12 5 × 3; beam3d: BE24
/// on the matched 5 × 3 × 2 rule; plate: a 16 × 1 Plate48 strip of width W on 5 × 5 × 3, the force as an edge
/// line load, (x, z) → (x, y)); every one the generic general-geometry kernel.
fn matched_rule_tip(element: &str, f: [f64; 2], steps: usize) -> [f64; 3] {
    let (l, n) = (quarter(), 16);
    let line = ReferenceLine::Arc { radius: R };
    let iso = |g: Geometry| KernelKey {
        element: ElementKind::Beam2D12,
        material: MaterialKind::SvkIsotropic,
        integration: Integration::Full,
        layers: 1,
        geometry: g,
        column: None,
    };
    match element {
        "beam2d" => {
            let layers = vec![Layer::isotropic(H, 0.0, 0.5 * E, 7800.0)];
            let body =
                Laminate::<Beam2d12> { line, ..Laminate::new(l, W, [n, 1], layers, LayerLayout::MultiLayerElement) };
            let (kernel, _) = select(iso(Geometry::General), KernelChoice::Generic).expect("beam2d kernel");
            let mut m = Body::new(body, kernel).expect("curved beam2d");
            m.support_node(0, Support::Clamped, "clamp");
            m.point_load(&[l, 0.0], &f);
            let e = solve(&m.model, &m.rigid_body_modes(), steps);
            let d = m.displacement(&e, &[l, 0.0]);
            [d[0], d[1], 0.0]
        }
        "beam3d" => {
            let layers = vec![Layer::isotropic(H, 0.0, 0.5 * E, 7800.0)];
            let body =
                Laminate::<Beam3d24> { line, ..Laminate::new(l, W, [n, 1], layers, LayerLayout::MultiLayerElement) };
            let kernel =
                GenericBeam3D24Svk::with_rule(1, Beam3dLayout::Isotropic, 5, 3, 2).with_geometry(Geometry::General);
            let mut m = Body::new(body, Arc::new(kernel)).expect("curved beam3d");
            m.support_node(0, Support::Clamped, "clamp");
            m.point_load(&[l, 0.0, 0.0], &[f[0], f[1], 0.0]);
            let e = solve(&m.model, &m.rigid_body_modes(), steps);
            let d = m.displacement(&e, &[l, 0.0, 0.0]);
            [d[0], d[1], d[2]]
        }
        _ => {
            let layers = vec![steel_plate(H, 7800.0)];
            let body =
                Laminate::<Plate48> { line, ..Laminate::new(l, W, [n, 1], layers, LayerLayout::MultiLayerElement) };
            let kernel = GenericPlate48Svk::with_rule(1, MaterialKind::SvkIsotropic, Integration::Full, 5, 3)
                .with_geometry(Geometry::General);
            let mut m = Body::new(body, Arc::new(kernel)).expect("curved plate");
            m.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
            m.edge_load(PlateEdge::XEnd, [f[0] / W, 0.0, f[1] / W]);
            let e = solve(&m.model, &m.rigid_body_modes(), steps);
            let d = m.displacement(&e, &[l, 0.5 * W, 0.0]);
            [d[0], d[2], d[1]]
        }
    }
}

/// The in-plane comparisons of [`curved_beam3d_in_plane_equals_curved_beam2d`] and
/// [`cylindrical_plate_strip_equals_curved_beam2d`] on one quadrature rule (5 points along x, 3 through the
/// thickness; BE24 5 × 3 × 2, Plate48 5 × 5 × 3, Beam2D12 5 × 3), linear (F R²/EI = 1e-4) and large (F R²/EI =
/// 1, 10 steps) tip forces at 45°. Reference: the curved Beam2D12. Tolerance: 1e-6 of |δ| (the kinematics are
/// the same: the remaining difference is round-off and the Newton tolerance).
#[test]
fn matched_rule_beam3d_and_plate_equal_beam2d() {
    let ei = E * W * H.powi(3) / 12.0;
    for (scale, steps) in [(1e-4, 1), (1.0, 10)] {
        let p = scale * ei / (R * R);
        let f = [p, p];
        let planar = matched_rule_tip("beam2d", f, steps);
        let size = planar[0].hypot(planar[1]);
        for element in ["beam3d", "plate"] {
            let d = matched_rule_tip(element, f, steps);
            let err = (d[0] - planar[0]).hypot(d[1] - planar[1]).hypot(d[2]) / size;
            println!(
                "F R²/EI = {scale:e}: beam2d [{:.10e}, {:.10e}], {element} [{:.10e}, {:.10e}, {:.1e}], rel {err:.2e}",
                planar[0], planar[1], d[0], d[1], d[2]
            );
            assert!(err < 1e-6, "{element}, scale {scale}: rel {err:e}");
        }
    }
}

/// Separate layer elements on the curved bodies: the steel/aluminium laminate of
/// [`curved_beam3d_in_plane_equals_curved_beam2d`] (linear in-plane tip force, 16 elements; the plate as a
/// 16 × 1 cylindrical strip under a tip point force at mid-width) with `layer_elements = "separate"` (type 1,
/// C1) vs the combined multi-layer element. Reference: with C1 both are the same kinematics (ARCHITECTURE.md §7: "both
/// routes must agree to round-off"); tolerance 1e-9 of |δ|. Type 1 C0 (a zig-zag, more DOFs) is printed and must
/// be within 1% (at this slenderness the layers' own normal gradients barely matter).
#[test]
fn curved_separate_layers_equal_the_combined_element() {
    let ei = E * W * H.powi(3) / 12.0;
    let p = 1e-4 * ei / (R * R);
    let at = quarter();
    for (element, tip, force) in [("beam3d", [at, 0.0, 0.0], [p, p, 0.0]), ("plate", [at, 0.005, 0.0], [p, 0.0, p])] {
        let loads = point(&tip, &force);
        let body = arc(element, 16, 1);
        let combined = quarter_circle(body.clone(), 1, TWO_LAYERS, &loads);
        let dc = &combined.probes[0].displacement;
        let size = dc.iter().map(|v| v * v).sum::<f64>().sqrt();
        for (extra, separate, tol) in [
            ("layer_elements = \"separate\"", body.clone().layer_elements(LayerElements::Separate), 1e-9),
            ("continuity = \"C0\"", body.clone().continuity(Continuity::C0), 1e-2),
        ] {
            let separate = quarter_circle(separate, 1, TWO_LAYERS, &loads);
            let ds = &separate.probes[0].displacement;
            let err = dc.iter().zip(ds).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt() / size;
            println!(
                "{element} {extra}: {} DOFs vs combined {}: tip {ds:?} vs {dc:?}, rel {err:.2e}",
                separate.dofs, combined.dofs
            );
            assert!(err < tol, "{element} {extra}: rel {err:e}");
        }
    }
}

/// Generated vs generic kernels on curved bodies, end to end: the quarter circle under a large tip force
/// (F R²/EI = 1 along x and y in the arc's plane, tip ≈ 0.13 R, 10 load steps) on every curved kernel of the default catalogue — beam2d
/// with one layer, a steel/alu laminate on the combined element and a steel/alu/steel laminate as C0 columns,
/// beam3d and the 16 × 1 cylindrical plate strip, all with the Poisson split (the defaults; the plate also as the
/// steel/alu laminate on the combined element). Reference: the
/// generic general kernels (generated == generic to 1e-12 per element, tests/kernels.rs); the converged tips
/// agree to 1e-9 of |δ| (the Newton tolerance's scale; measured 1e-14 … 7e-14).
#[test]
fn curved_bodies_solve_the_same_on_generated_and_generic_kernels() {
    const THREE_LAYERS: &[(f64, &str)] = &[(0.003, "steel"), (0.004, "alu"), (0.003, "steel")];
    let ei = E * W * H.powi(3) / 12.0;
    let p = ei / (R * R);
    let at = quarter();
    let (beam2d, split) = (arc("beam2d", 16, 1), Integration::PoissonSplit);
    let (beam3d, plate) = (arc("beam3d", 16, 1).integration(split), arc("plate", 16, 1).integration(split));
    let cases = [
        ("beam2d|poisson_split", beam2d.clone(), ONE_LAYER, vec![at, 0.0], vec![p, p]),
        ("beam2d|poisson_split", beam2d.clone(), TWO_LAYERS, vec![at, 0.0], vec![p, p]),
        (
            "beam2d|poisson_split|continuity = \"C0\"",
            beam2d.continuity(Continuity::C0),
            THREE_LAYERS,
            vec![at, 0.0],
            vec![p, p],
        ),
        ("beam3d|poisson_split", beam3d, ONE_LAYER, vec![at, 0.0, 0.0], vec![p, p, 0.0]),
        ("plate|poisson_split", plate.clone(), ONE_LAYER, vec![at, 0.005, 0.0], vec![p, 0.0, p]),
        ("plate|poisson_split", plate, TWO_LAYERS, vec![at, 0.005, 0.0], vec![p, 0.0, p]),
    ];
    for (element, body, layers, tip, force) in cases {
        let loads = point(&tip, &force);
        let generated = quarter_circle(body.clone().kernel(KernelChoice::Generated), 10, layers, &loads);
        let generic = quarter_circle(body.kernel(KernelChoice::Generic), 10, layers, &loads);
        assert_eq!(generated.kernel, KernelUsed::Generated, "{element}: {}", generated.kernel_name);
        assert_eq!(generic.kernel, KernelUsed::Generic);
        assert!(generated.kernel_name.contains("general"), "{}", generated.kernel_name);
        let (dg, dr) = (&generated.probes[0].displacement, &generic.probes[0].displacement);
        let size = dr.iter().map(|v| v * v).sum::<f64>().sqrt();
        let err = dg.iter().zip(dr).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt() / size;
        println!(
            "{element}, {} layers ({}): tip {dg:?}, generated vs generic rel {err:.1e}, solve {:.3} s vs {:.3} s",
            generated.layers, generated.kernel_name, generated.wall_time_s, generic.wall_time_s
        );
        assert!(err < 1e-9, "{element}: rel {err:e}");
    }
}

/// The Scordelis–Lo roof (MacNeal & Harder 1985, "A proposed standard set of problems to test finite element
/// accuracy", Finite Elem. Anal. Des. 1, 3–20): a cylindrical concrete roof, R = 25, length 50 along its straight
/// generator (our y), an 80° arc (our x, arc length 25·4π/9), thickness 0.25, E = 4.32e8, ν = 0, under its
/// self-weight of 90 per unit area, supported at both curved ends by diaphragms rigid in their own plane
/// (`simply_supported` on the arc edges y = 0 and y = W: n·u, t·u and n·r_x held, u_y free) and free along the
/// straight edges. Reference: the vertical deflection at the midpoint of a free edge, 0.3024 (the value
/// MacNeal & Harder list; deep-shell solutions quote up to 0.3086). The full roof is modelled, u_y is held at the
/// crown's centre node to remove the one rigid motion the diaphragms leave (the symmetric solution has u_y = 0
/// there), and the load is scaled by 1e-4 for the linear response. Our arc starts tangent to +x and bends
/// towards +z, so the roof's crown is at s = L/2 and "down" is the direction from the crown to the centre of
/// curvature, (−sin 40°, 0, cos 40°). Tolerance: 1.5% at 32 × 32 elements (measured −0.67%; 24 × 24 gives
/// −1.0%, so the mesh limit is ≈ 0.301, inside the 0.3006–0.3086 of shell theories; HEX20 solids reach 1.043
/// and QUAD4 shells 1.013 of 0.3024 at 10 × 10 in the same benchmark). The ANCF plate **locks in membrane** on
/// this shell: 0.18 / 0.70 / 0.970 of the reference at 4 / 8 / 16 elements per side, asserted to rise
/// monotonically.
#[test]
fn scordelis_lo_roof_matches_macneal_harder() {
    let (radius, span, width, thickness, youngs) = (25.0, 80f64.to_radians(), 50.0, 0.25, 4.32e8);
    let length = radius * span;
    let down = [-(0.5 * span).sin(), 0.0, (0.5 * span).cos()];
    let scale = 1e-4;
    // ρ h |g| = 90 per unit area: ρ = 360, |g| = scale.
    let g = down.map(|c| scale * c);
    let reference = 0.3024;
    let mut last = f64::NAN;
    let mut previous = 0.0;
    for n in [4, 8, 16, 32] {
        let layers = vec![Layer::isotropic(thickness, 0.0, 0.5 * youngs, 360.0)];
        let body = Laminate::<Plate48> {
            options: PlateIntegration::PoissonSplit,
            line: ReferenceLine::Arc { radius },
            ..Laminate::new(length, width, [n, n], layers, LayerLayout::MultiLayerElement)
        };
        let key = body.kernel_key().expect("a key");
        let (kernel, notice) = select(key, KernelChoice::Auto).expect("a general plate kernel");
        let mut m = Body::new(body, kernel).expect("curved plate");
        m.support(PlateEdge::YStart, PlateSupport::SimplySupported, "diaphragm y = 0");
        m.support(PlateEdge::YEnd, PlateSupport::SimplySupported, "diaphragm y = W");
        let crown = 12 * m.node(n / 2, n / 2) + 1;
        let rhs = m.model.reference[crown];
        m.model.constraints.push(ConstraintRow { terms: vec![(crown, 1.0)], rhs, label: "crown u_y".into() });
        m.gravity(&g);
        let e = solve(&m.model, &m.rigid_body_modes(), 1);
        let d = m.displacement(&e, &[0.0, 0.5 * width, 0.0]);
        let other = m.displacement(&e, &[length, 0.5 * width, 0.0]);
        let (w, w_other) = (
            (0..3).map(|c| d[c] * down[c]).sum::<f64>() / scale,
            (0..3).map(|c| other[c] * down[c]).sum::<f64>() / scale,
        );
        println!(
            "{n:2} × {n:2}: free-edge midpoint deflection {w:.5} (other edge {w_other:.5}), {:.4} of 0.3024{}",
            w / reference,
            notice.map(|s| format!(" ({s})")).unwrap_or_default()
        );
        assert!((w - w_other).abs() <= 1e-6 * w.abs(), "symmetry: {w} vs {w_other}");
        // Membrane locking: coarse meshes are far too stiff and converge from below.
        assert!(w > previous, "{n} × {n}: {w} not above the coarser mesh's {previous}");
        previous = w;
        last = w;
    }
    assert!((last / reference - 1.0).abs() < 0.015, "32 × 32: {last} vs {reference}");
}

/// Simply supported edges on a curved plate through the scene file: a cylindrical panel (the quarter circle of
/// R = 0.5 along x, 0.3 wide, steel/aluminium laminate, ν = 0.3) simply supported on all four edges under its
/// self-weight solves, with the combined element and with separate layer elements (type 1, C1: the supports then
/// go through the layer machinery's direction rows). Reference: on the `full` rule both routes are the same
/// kinematics and quadrature, so they agree to 1e-9 of |δ| at the panel centre (with `poisson_split` the
/// separate layers sample their Poisson parts off the neutral axis and differ by 3%, see README).
#[test]
fn curved_plate_simply_supported_on_all_edges() {
    let run = |extra: &str| {
        let text = format!(
            r#"
[analysis]
kind = "static"
[body]
element = "plate"
length = {l}
width = 0.3
radius = {R}
elements = [8, 4]
integration = "full"
{extra}
[[body.layers]]
thickness = 0.006
material = "steel"
[[body.layers]]
thickness = 0.004
material = "alu"
[materials.steel]
model = "svk"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7800.0
[materials.alu]
model = "svk"
youngs_modulus = 7.0e10
poisson_ratio = 0.3
density = 2700.0
[[supports]]
at = "x=0"
kind = "simply_supported"
[[supports]]
at = "x=L"
kind = "simply_supported"
[[supports]]
at = "y=0"
kind = "simply_supported"
[[supports]]
at = "y=W"
kind = "simply_supported"
[[loads]]
kind = "gravity"
acceleration = [0.0, 0.0, -9.81]
[[probes]]
name = "centre"
at = [{c}, 0.15, 0.0]
"#,
            l = quarter(),
            c = 0.5 * quarter()
        );
        let scene = scene::load_str(&text, "ss_panel.toml").expect("valid scene");
        run_scene(&scene, "ss_panel.toml").expect("solves")
    };
    let combined = run("");
    let separate = run("layer_elements = \"separate\"");
    let (dc, ds) = (&combined.probes[0].displacement, &separate.probes[0].displacement);
    let size = dc.iter().map(|v| v * v).sum::<f64>().sqrt();
    let err = dc.iter().zip(ds).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt() / size;
    println!(
        "centre {dc:?} (combined, {}, {} dofs) vs {ds:?} (separate, {} dofs): rel {err:.1e}",
        combined.kernel_name, combined.dofs, separate.dofs
    );
    assert!(size > 0.0 && err < 1e-9, "rel {err:e}");
}

/// The Scordelis–Lo roof as a scene (`scenes/scordelis_lo.toml`): the same model as
/// [`scordelis_lo_roof_matches_macneal_harder`] at 32 × 32, written with scene keys only — the crown's u_y held by
/// a point support (`at = [L/2, W/2, 0]`, `kind = "pinned"`, `components = ["y"]`). Reference: MacNeal & Harder's
/// 0.3024; tolerance 1.5% (measured −0.67%), and the scene must reproduce the in-code model's 0.300383 to 1e-5
/// (its crown row holds the node's r.y, which is the point support's row at a node).
#[test]
fn scordelis_lo_example_scene() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/scordelis_lo.toml");
    let scene = scene::load_file(std::path::Path::new(path)).expect("valid example scene");
    let report = run_scene(&scene, path).expect("solves");
    let span = 80f64.to_radians();
    let down = [-(0.5 * span).sin(), 0.0, (0.5 * span).cos()];
    let d = &report.probes[0].displacement;
    let w = (0..3).map(|c| d[c] * down[c]).sum::<f64>() / 1e-4;
    println!(
        "{}: w = {w:.5} ({:.4} of 0.3024), {} dofs, {:?}",
        report.kernel_name,
        w / 0.3024,
        report.dofs,
        report.notices
    );
    assert!((w / 0.3024 - 1.0).abs() < 0.015, "w = {w}");
    assert!((w - 0.300383).abs() < 1e-5, "the in-code 32 × 32 model gives 0.300383: {w}");
}

//! Plate48 plates against Kirchhoff plate theory and classical laminate theory. Each test states its reference,
//! source and tolerance.
//!
//! The linear-through-thickness Plate48 element locks in bending when ν ≠ 0 (its E33 is constant through the
//! thickness, so the bending strains see the 3D stiffness λ + 2μ instead of the plate's E/(1 − ν²)). The tests show
//! the error of the full rule and of Chrono's diagonal Poisson split, and check the remedy the runtime uses
//! (`integration = "poisson_split"`, the plane-stress split of `element::plate48::plane_stress_split`).

mod common;

use common::{clt_abd, clt_q, clt_qbar, navier_uniform_load, plate_rigidity, rel};
use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use laminate_ancf::runtime::element::{Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::{self, KernelChoice};
use laminate_ancf::runtime::material::OrthotropicPly;
use laminate_ancf::runtime::model::{
    Body, Edge as PlateEdge, Laminate, Layer, LayerMaterial, Layout, ReducedModel, Support as PlateSupport,
};
use laminate_ancf::runtime::solver::{StaticOptions, solve_static};
use laminate_ancf::{Boundary, Integration, LayerElements, Material, Problem, run_scene, scene};

const E: f64 = 2.1e11;
const NU: f64 = 0.3;
const RHO: f64 = 7800.0;

fn steel() -> LayerMaterial {
    let lambda = E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU));
    LayerMaterial::Isotropic { lambda, mu: E / (2.0 * (1.0 + NU)) }
}

/// Mesh a body with the generic kernel of its key.
fn mesh(body: Laminate<Plate48>) -> Body<Plate48> {
    let key = body.kernel_key().expect("a plate key");
    let (kernel, _) = kernel::select(key, KernelChoice::Auto).expect("a kernel for every plate key");
    Body::new(body, kernel).expect("valid plate")
}

/// Static solve of a mesh; returns the raw coordinates at equilibrium and the Newton iteration count.
fn solve(mesh: &Body<Plate48>, load_steps: usize) -> (Vec<f64>, usize) {
    let model = &mesh.model;
    check_supported(model.n_coords, &model.constraints, &mesh.rigid_body_modes()).expect("supported");
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    let reduced = ReducedModel::new(model, &reduction);
    let options = StaticOptions { load_steps, max_iterations: 30, ..StaticOptions::default() };
    let solution = solve_static(&reduced, &options).expect("converges");
    (reduced.raw_coordinates(&solution.q), solution.newton_iterations)
}

/// A plate strip (cylindrical bending, [`Body::plate_strip`]) of span `l` along x and thickness `t`, one
/// element across its width, clamped at x = 0, with a tip line force `f` (N/m) or self-weight `g`; returns the
/// tip deflection (−w at x = L, mid-surface).
fn strip(layers: Vec<Layer>, l: f64, nx: usize, integration: PlateIntegration, f: f64, g: f64) -> f64 {
    let body =
        Laminate { options: integration, ..Laminate::new(l, 0.1 * l, [nx, 1], layers, Layout::MultiLayerElement) };
    let mut m = mesh(body);
    m.plate_strip();
    m.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
    if f != 0.0 {
        m.edge_load(PlateEdge::XEnd, [0.0, 0.0, -f]);
    }
    if g != 0.0 {
        m.gravity(&[0.0, 0.0, -g]);
    }
    let (e, _) = solve(&m, 1);
    -m.displacement(&e, &[l, 0.05 * l, 0.0])[2]
}

fn steel_layer(t: f64) -> Vec<Layer> {
    vec![Layer { thickness: t, material: steel(), density: RHO, shear_correction: 1.0 }]
}

const INTEGRATIONS: [(PlateIntegration, &str); 3] = [
    (PlateIntegration::Full, "full 4x4x2"),
    (PlateIntegration::PoissonSplit, "plane-stress split (remedy)"),
    (PlateIntegration::PoissonSplitDiagonal, "Chrono diagonal split"),
];

/// Plate-strip cantilever under a tip line force F (N/m), ν = 0.3, L/t = 50, 16 elements.
/// Reference: cylindrical bending of a plate strip (Timoshenko & Woinowsky-Krieger §1–2), w = F L³/(3D) with
/// D = E t³/(12(1 − ν²)), plus the transverse shear term F L/(κ G t), κ = 5/6 (0.03% here).
/// Tolerance 2% with the remedy (issue #4); the full rule must show its locking error (> 10%).
#[test]
fn strip_cantilever_tip_line_force() {
    let (l, t): (f64, f64) = (1.0, 0.02);
    let d = plate_rigidity(E, t, NU);
    let f = 3.0 * d * 1e-4 / l.powi(3); // w/L ≈ 1e-4: linear range
    let g_mod = E / (2.0 * (1.0 + NU));
    let reference = f * l.powi(3) / (3.0 * d) + f * l / (5.0 / 6.0 * g_mod * t);
    let mut errors = Vec::new();
    for (integration, name) in INTEGRATIONS {
        let w = strip(steel_layer(t), l, 16, integration, f, 0.0);
        let err = rel(w, reference);
        println!(
            "strip, tip line force, {name:28}: w = {w:.6e}, reference {reference:.6e}, error {:+.3}%",
            100.0 * (w - reference) / reference
        );
        errors.push(err);
    }
    assert!(errors[1] < 0.02, "remedy: error {:.3e} ≥ 2%", errors[1]);
    assert!(errors[0] > 0.1, "the full rule should lock visibly (error {:.3e})", errors[0]);
}

/// Plate-strip cantilever under self-weight q = ρ g t, ν = 0.3, L/t = 50, 16 elements.
/// Reference: w = q L⁴/(8D) + q L²/(2 κ G t) (Timoshenko & Woinowsky-Krieger §1–2; κ = 5/6). Tolerance 2% with the
/// remedy.
#[test]
fn strip_cantilever_gravity() {
    let (l, t): (f64, f64) = (1.0, 0.02);
    let d = plate_rigidity(E, t, NU);
    let g = 8.0 * d * 1e-4 / (RHO * t * l.powi(3));
    let q = RHO * g * t;
    let g_mod = E / (2.0 * (1.0 + NU));
    let reference = q * l.powi(4) / (8.0 * d) + q * l * l / (2.0 * 5.0 / 6.0 * g_mod * t);
    let mut errors = Vec::new();
    for (integration, name) in INTEGRATIONS {
        let w = strip(steel_layer(t), l, 16, integration, 0.0, g);
        let err = rel(w, reference);
        println!(
            "strip, gravity, {name:28}: w = {w:.6e}, reference {reference:.6e}, error {:+.3}%",
            100.0 * (w - reference) / reference
        );
        errors.push(err);
    }
    assert!(errors[1] < 0.02, "remedy: error {:.3e} ≥ 2%", errors[1]);
    assert!(errors[0] > 0.1, "the full rule should lock visibly (error {:.3e})", errors[0]);
}

/// A plate problem on [0, `l`] × [0, `w`] with the layers `layers` (thickness, material, angle in degrees), bottom
/// to top, and no supports, loads or probes yet.
fn plate(
    l: f64,
    w: f64,
    elements: [usize; 2],
    integration: &str,
    layers: &[(f64, &Material, f64)],
    steps: usize,
) -> Problem {
    let integration = match integration {
        "full" => Integration::Full,
        "poisson_split" => Integration::PoissonSplit,
        _ => panic!("no integration rule {integration:?} in these tests"),
    };
    let mut problem = Problem::plate(l, w, elements).integration(integration).load_steps(steps);
    for &(h, m, a) in layers {
        problem = problem.ply(h, m.clone(), a);
    }
    problem
}

/// The steel of these tests as a scene material.
fn steel_material() -> Material {
    Material::svk("steel", E, NU, RHO)
}

/// [`CARBON`] as a scene material.
fn carbon_material() -> Material {
    Material::orthotropic("carbon", CARBON.youngs_modulus, CARBON.poisson_ratio, CARBON.shear_modulus, CARBON.density)
}

/// A plate scene (for the scene-error test); `extra` holds supports, loads and probes.
fn plate_scene(
    l: f64,
    w: f64,
    elements: [usize; 2],
    integration: &str,
    layers: &str,
    extra: &str,
    steps: usize,
) -> String {
    format!(
        r#"
[analysis]
kind = "static"
load_steps = {steps}

[body]
element = "plate"
length = {l}
width = {w}
elements = [{}, {}]
integration = "{integration}"

{layers}

[materials.steel]
model = "svk"
youngs_modulus = {E}
poisson_ratio = {NU}
density = {RHO}

[materials.carbon]
model = "orthotropic"
youngs_modulus = [{}, {}, {}]
poisson_ratio = [{}, {}, {}]
shear_modulus = [{}, {}, {}]
density = {}

{extra}
"#,
        elements[0],
        elements[1],
        CARBON.youngs_modulus[0],
        CARBON.youngs_modulus[1],
        CARBON.youngs_modulus[2],
        CARBON.poisson_ratio[0],
        CARBON.poisson_ratio[1],
        CARBON.poisson_ratio[2],
        CARBON.shear_modulus[0],
        CARBON.shear_modulus[1],
        CARBON.shear_modulus[2],
        CARBON.density,
    )
}

/// A T300/5208-like carbon/epoxy ply (Jones, *Mechanics of Composite Materials*, Table 2.3 order of magnitude),
/// transversely isotropic in 2–3.
const CARBON: OrthotropicPly = OrthotropicPly {
    youngs_modulus: [140e9, 10e9, 10e9],
    poisson_ratio: [0.3, 0.3, 0.45],
    shear_modulus: [5e9, 5e9, 10e9 / (2.0 * 1.45)],
    density: 1600.0,
};

/// Simply supported square plate under a uniform load q (self-weight q = ρ g t), a/t = 100, ν = 0.3, built as a
/// Problem (`integration = "poisson_split"`, `simply_supported` on all four edges).
/// Reference: the Navier double series (Timoshenko & Woinowsky-Krieger §28, eq. 131; 200 × 200 odd terms),
/// w_centre = 0.00406235 q a⁴/D. Tolerance 2% at 16 × 16 elements with the remedy; the error must fall from 8 × 8
/// to 16 × 16; the full rule is shown for comparison (it locks, > 10%).
#[test]
fn simply_supported_square_plate_matches_navier() {
    let (a, t): (f64, f64) = (1.0, 0.01);
    let d = plate_rigidity(E, t, NU);
    // q such that w/t ≈ 0.01: linear range
    let q = 0.01 * t * d / (0.00406235 * a.powi(4));
    let g = q / (RHO * t);
    let reference = navier_uniform_load(q, a, a, d, 0.5 * a, 0.5 * a, 200);
    assert!(rel(reference, 0.00406235 * q * a.powi(4) / d) < 1e-5, "series vs the tabulated coefficient");
    let steel = steel_material();
    let mut errors = Vec::new();
    for (n, integration) in [(8, "poisson_split"), (16, "poisson_split"), (16, "full")] {
        let mut problem = plate(a, a, [n, n], integration, &[(t, &steel, 0.0)], 1);
        for edge in [Boundary::XStart, Boundary::XEnd, Boundary::YStart, Boundary::YEnd] {
            problem = problem.simply_support(edge);
        }
        let problem = problem.gravity([0.0, 0.0, -g]).probe("centre", [0.5 * a, 0.5 * a, 0.0]);
        let report = run_scene(&problem, "ss_plate.toml").expect("solves");
        let w = -report.probes[0].displacement[2];
        let err = rel(w, reference);
        println!(
            "SS square plate {n}x{n}, {integration:13}: w_c = {w:.6e}, Navier {reference:.6e}, error {:+.3}% ({} dofs, {})",
            100.0 * (w - reference) / reference,
            report.dofs,
            report.kernel_name
        );
        errors.push(err);
    }
    assert!(errors[1] < 0.02, "16x16 with the remedy: error {:.3e} ≥ 2%", errors[1]);
    assert!(errors[1] < errors[0], "error does not fall with refinement: {errors:?}");
    assert!(errors[2] > 0.1, "the full rule should lock visibly (error {:.3e})", errors[2]);
}

/// Orthotropic laminated plate strip [0/90/0] (equal plies, carbon/epoxy), cantilever under a tip line force,
/// L/t = 100, 16 elements, cylindrical bending. Reference: CLT (Jones §4.2; Reddy §3.3) with D11 from the ply stack,
/// D11 = ⅓ Σ Q̄11 (z_k³ − z_{k−1}³) with the reduced (σ33 = 0) ply stiffness; in cylindrical bending (κ_y = κ_xy = 0
/// held) of a symmetric laminate w = F L³/(3 D11). Transverse shear adds F L/(κ Ḡ13 t) (≈ 0.3%, included with
/// κ = 5/6 and the thickness average of G13 of the plies). Tolerance 2% with the remedy; [0/0/0] and [0/90/0]
/// agree with their own D11; the full rule is printed.
#[test]
fn orthotropic_strip_matches_clt() {
    let (l, t): (f64, f64) = (1.0, 0.01);
    let [e1, e2, _] = CARBON.youngs_modulus;
    let q = clt_q(e1, e2, CARBON.poisson_ratio[0], CARBON.shear_modulus[0]);
    for (name, angles) in
        [("[0/90/0]", [0.0, 90.0, 0.0]), ("[0/0/0]", [0.0, 0.0, 0.0]), ("[90/0/90]", [90.0, 0.0, 90.0])]
    {
        let plies: Vec<(f64, [[f64; 3]; 3])> = angles.iter().map(|&th| (t / 3.0, clt_qbar(&q, th))).collect();
        let (_, _, dm) = clt_abd(&plies);
        let d11 = dm[0][0];
        // G13 of a ply in the x–z plane: G13 at 0°, G23 at 90°
        let g13: f64 = angles
            .iter()
            .map(|&th| if th == 0.0 { CARBON.shear_modulus[1] } else { CARBON.shear_modulus[2] })
            .sum::<f64>()
            / 3.0;
        let f = 3.0 * d11 * 1e-4 / l.powi(3);
        let reference = f * l.powi(3) / (3.0 * d11) + f * l / (5.0 / 6.0 * g13 * t);
        let layers = |integration| -> (PlateIntegration, Vec<Layer>) {
            let ls = angles
                .iter()
                .map(|&th| Layer {
                    thickness: t / 3.0,
                    material: LayerMaterial::Spatial(CARBON.element_stiffness(2, th)),
                    density: CARBON.density,
                    shear_correction: 1.0,
                })
                .collect();
            (integration, ls)
        };
        let mut errors = Vec::new();
        for (integration, label) in INTEGRATIONS {
            let (integration, ls) = layers(integration);
            let w = strip(ls, l, 16, integration, f, 0.0);
            println!(
                "{name:9} strip, {label:28}: w = {w:.6e}, CLT {reference:.6e} (D11 = {d11:.4e}), error {:+.3}%",
                100.0 * (w - reference) / reference
            );
            errors.push(rel(w, reference));
        }
        assert!(errors[1] < 0.02, "{name}: remedy error {:.3e} ≥ 2%", errors[1]);
    }
}

/// Laminated carbon/epoxy plate cantilever under self-weight, large deflection: 1.5 m × 0.3 m, four 0.5 mm plies
/// ([0/0/0/0] and [0/90/90/0]), clamped at x = 0, 12 × 2 elements, 10 load steps, built as Problems (type 1 + C1
/// multi-layer elements, `poisson_split`). No closed-form reference: the solve must converge, the tip must sag by
/// more than 10% of the span (large deflection, beyond the linear estimate's validity), the two corners at x = L
/// must agree (symmetric layups), and the cross-ply laminate (smaller D11) must sag more. Corner deflections are
/// printed, with the linear CLT estimate q L⁴/(8 D11) for scale.
#[test]
fn laminated_cantilever_self_weight_large_deflection() {
    let (l, w, ply) = (1.5, 0.3, 0.0005);
    let [e1, e2, _] = CARBON.youngs_modulus;
    let q = clt_q(e1, e2, CARBON.poisson_ratio[0], CARBON.shear_modulus[0]);
    let mut tips = Vec::new();
    for (name, angles) in [("[0/0/0/0]", [0.0; 4]), ("[0/90/90/0]", [0.0, 90.0, 90.0, 0.0])] {
        let carbon = carbon_material();
        let layers: Vec<(f64, &Material, f64)> = angles.iter().map(|&th| (ply, &carbon, th)).collect();
        let problem = plate(l, w, [12, 2], "poisson_split", &layers, 10)
            .clamp(Boundary::XStart)
            .gravity([0.0, 0.0, -9.81])
            .probe("corner_y0", [l, 0.0, 0.0])
            .probe("corner_yW", [l, w, 0.0])
            .probe("tip_mid", [l, 0.5 * w, 0.0]);
        let report = run_scene(&problem, "laminated_cantilever.toml").expect("solves");
        let plies: Vec<(f64, [[f64; 3]; 3])> = angles.iter().map(|&th| (ply, clt_qbar(&q, th))).collect();
        let d11 = clt_abd(&plies).2[0][0];
        let linear = CARBON.density * 9.81 * 4.0 * ply * l.powi(4) / (8.0 * d11);
        let c0 = &report.probes[0].displacement;
        let c1 = &report.probes[1].displacement;
        println!(
            "{name:12}: corner (L, 0) u = [{:.5}, {:.5}, {:.5}] m, corner (L, W) u = [{:.5}, {:.5}, {:.5}] m; \
             linear CLT estimate w = {linear:.4} m; {} load steps, {} Newton iterations, {} dofs",
            c0[0], c0[1], c0[2], c1[0], c1[1], c1[2], report.load_steps, report.newton_iterations, report.dofs
        );
        assert!(report.converged);
        assert!(-c0[2] > 0.1 * l, "{name}: tip sag {} is not a large deflection", -c0[2]);
        assert!(-c0[2] < linear, "{name}: large deflection should be below the linear estimate");
        assert!((c0[2] - c1[2]).abs() < 1e-6 * l, "{name}: corners differ: {} vs {}", c0[2], c1[2]);
        tips.push(-c0[2]);
    }
    assert!(tips[1] > tips[0], "cross-ply should sag more: {tips:?}");
}

/// Centre deflection of a simply supported square cross-ply plate [0/90/90/0] under a uniform load, by the Navier
/// series of first-order shear deformation theory (Reddy, *Mechanics of Laminated Composite Plates and Shells*,
/// 2nd ed., §6.3.1: for each odd (m, n) the 3 × 3 system of (w, φx, φy) amplitudes with the load amplitude
/// 16q/(π² m n); shear correction 5/6; 199 × 199 odd terms).
fn fsdt_navier_cross_ply(q: f64, a: f64, d: [f64; 4], a44: f64, a55: f64) -> f64 {
    let [d11, d12, d22, d66] = d;
    let pi = std::f64::consts::PI;
    let k = 5.0 / 6.0;
    let mut w = 0.0;
    for m in (1..400).step_by(2) {
        for n in (1..400).step_by(2) {
            let (al, be) = (m as f64 * pi / a, n as f64 * pi / a);
            let s = nalgebra::Matrix3::new(
                k * (a55 * al * al + a44 * be * be),
                k * a55 * al,
                k * a44 * be,
                k * a55 * al,
                d11 * al * al + d66 * be * be + k * a55,
                (d12 + d66) * al * be,
                k * a44 * be,
                (d12 + d66) * al * be,
                d66 * al * al + d22 * be * be + k * a44,
            );
            let load = 16.0 * q / (pi * pi * (m * n) as f64);
            let amplitude = s.lu().solve(&nalgebra::Vector3::new(load, 0.0, 0.0)).expect("regular")[0];
            let sign = if (m / 2 + n / 2) % 2 == 0 { 1.0 } else { -1.0 }; // sin(mπ/2) sin(nπ/2)
            w += sign * amplitude;
        }
    }
    w
}

/// The speed–accuracy scene `scenes/plate_pareto.toml` (simply supported [0/90/90/0] carbon/epoxy, a/t = 100,
/// self-weight, type 1, C1, one four-layer element per column, `poisson_split`) against first-order shear
/// deformation theory ([`fsdt_navier_cross_ply`], the laminate's D from classical laminate theory with the
/// reduced ply stiffness). The ANCF plate keeps transverse shear and a linear thickness field, so its mesh limit
/// (-1.7316e-4 m, the scene's Richardson extrapolation) sits 0.15% above FSDT; the tolerance is 1% at 16 × 16
/// (measured −0.35%), the 32 × 32 mesh must be closer, and the series itself must reproduce classical laminate
/// theory when the shear stiffness is made large (0.41% stiffer here).
#[test]
fn cross_ply_plate_scene_matches_fsdt_navier() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/plate_pareto.toml")).expect("scene");
    let (q, a, t) = (1600.0 * 9.81 * 0.01, 1.0, 0.01);
    let ply = OrthotropicPly {
        youngs_modulus: [1.4e11, 1.0e10, 1.0e10],
        poisson_ratio: [0.3, 0.3, 0.45],
        shear_modulus: [5.0e9, 5.0e9, 1.0e10 / 2.9],
        density: 1600.0,
    };
    // Reduced (σ33 = 0) ply stiffness; 0° faces at |z| ∈ [t/4, t/2], 90° core |z| < t/4.
    let nu21 = ply.poisson_ratio[0] * ply.youngs_modulus[1] / ply.youngs_modulus[0];
    let den = 1.0 - ply.poisson_ratio[0] * nu21;
    let (q11, q22, q12, q66) = (
        ply.youngs_modulus[0] / den,
        ply.youngs_modulus[1] / den,
        ply.poisson_ratio[0] * ply.youngs_modulus[1] / den,
        ply.shear_modulus[0],
    );
    let faces = 2.0 * ((t / 2.0_f64).powi(3) - (t / 4.0_f64).powi(3)) / 3.0;
    let core = 2.0 * (t / 4.0_f64).powi(3) / 3.0;
    let d = [q11 * faces + q22 * core, q12 * (faces + core), q22 * faces + q11 * core, q66 * (faces + core)];
    let (g13, g23) = (ply.shear_modulus[1], ply.shear_modulus[2]);
    let a55 = g13 * t / 2.0 + g23 * t / 2.0; // 0° plies shear in xz with G13, the 90° core with G23
    let a44 = g23 * t / 2.0 + g13 * t / 2.0;
    let fsdt = fsdt_navier_cross_ply(q, a, d, a44, a55);
    let clpt = fsdt_navier_cross_ply(q, a, d, 1e6 * a44, 1e6 * a55);
    println!("FSDT Navier w_c = {fsdt:.6e} m, CLPT (rigid in shear) {clpt:.6e} m");
    assert!(fsdt > clpt && rel(clpt, 1.724535e-4) < 1e-4, "series: FSDT {fsdt:.6e}, CLPT {clpt:.6e}");
    let mut errors = Vec::new();
    for n in [16, 32] {
        let scene_text = text.replace("elements = [8, 8]", &format!("elements = [{n}, {n}]"));
        let s = scene::load_str(&scene_text, "plate_pareto.toml").expect("the scene parses");
        let report = run_scene(&s, "plate_pareto.toml").expect("solves");
        let w = -report.probes[0].displacement[2];
        println!(
            "cross-ply SS plate {n}x{n}: w_c = {w:.6e}, FSDT {fsdt:.6e}, error {:+.3}% ({} dofs, {})",
            100.0 * (w - fsdt) / fsdt,
            report.dofs,
            report.kernel_name
        );
        errors.push(rel(w, fsdt));
    }
    assert!(errors[0] < 0.01, "16x16: error {:.3e} ≥ 1% against FSDT", errors[0]);
    assert!(errors[1] < errors[0], "error does not fall with refinement: {errors:?}");
}

/// Plate scene errors name their key: a beam element count, an integration plates do not take, a point outside
/// the plate, and a plate with no support (rigid-body motion).
#[test]
fn plate_scene_errors_name_the_key() {
    let layers = "[[body.layers]]\nthickness = 0.01\nmaterial = \"steel\"";
    let clamp = "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n";
    let base = plate_scene(1.0, 0.5, [4, 2], "full", layers, clamp, 1);
    scene::load_str(&base, "ok.toml").expect("valid plate scene");
    let cases = [
        (base.replace("elements = [4, 2]", "elements = 4"), "body.elements"),
        (base.replace("integration = \"full\"", "integration = \"sri\""), "body.integration"),
        (
            format!("{base}\n[[loads]]\nkind = \"point\"\nat = [1.0, 0.7, 0.0]\nforce = [0.0, 0.0, 1.0]\n"),
            "loads[0].at",
        ),
        (format!("{base}\n[[probes]]\nname = \"p\"\nat = [0.5, 0.2]\n"), "probes[0].at"),
    ];
    for (text, key) in cases {
        match scene::load_str(&text, "bad.toml") {
            Err(laminate_ancf::Error::SceneValue { key: k, message, .. }) => {
                assert_eq!(k, key, "{message}");
                println!("{key}: {message}");
            }
            other => panic!("{key}: expected a SceneValue error, got {:?}", other.map(|_| ())),
        }
    }
    let free = plate_scene(1.0, 0.5, [4, 2], "full", layers, "", 1);
    let s = scene::load_str(&free, "free.toml").expect("parses");
    let err = run_scene(&s, "free.toml").expect_err("an unsupported plate cannot be solved");
    println!("no supports: {err}");
    assert!(err.to_string().contains("rotation") || err.to_string().contains("translation"), "{err}");
}

/// The assembly's threads do not change results: a simply supported [0/90/0] carbon plate under self-weight
/// (8 × 8, large enough that each colour group is split; separate layer elements, so the reduction's maps are
/// dense) with `analysis.threads` 1, 2 and 3 gives bit-identical probe displacements, DOFs and iteration counts.
/// Reference: the assembly adds each entry's contributions in colour-group order whatever the thread count
/// (`model/assembly.rs`), so the equality is exact, not a tolerance.
#[test]
fn assembly_threads_do_not_change_results() {
    let carbon = carbon_material();
    let layers = [(0.001, &carbon, 0.0), (0.001, &carbon, 90.0), (0.001, &carbon, 0.0)];
    let mut problem = plate(1.0, 1.0, [8, 8], "poisson_split", &layers, 1).layer_elements(LayerElements::Separate);
    for edge in [Boundary::XStart, Boundary::XEnd, Boundary::YStart, Boundary::YEnd] {
        problem = problem.simply_support(edge);
    }
    let problem = problem.gravity([0.0, 0.0, -9.81]).probe("centre", [0.37, 0.41, 0.0]);
    let reports: Vec<_> = [1, 2, 3]
        .iter()
        .map(|&threads| run_scene(&problem.clone().threads(threads), "threads.toml").expect("solves"))
        .collect();
    let bits = |r: &laminate_ancf::report::Report| -> Vec<u64> {
        r.probes[0].displacement.iter().map(|v| v.to_bits()).collect()
    };
    println!(
        "centre {:?}, {} dofs, {} iterations, threads {:?}",
        reports[0].probes[0].displacement,
        reports[0].dofs,
        reports[0].newton_iterations,
        reports.iter().map(|r| r.timing.threads).collect::<Vec<_>>()
    );
    for r in &reports[1..] {
        assert_eq!(bits(r), bits(&reports[0]), "threads {}", r.timing.threads);
        assert_eq!((r.dofs, r.newton_iterations), (reports[0].dofs, reports[0].newton_iterations));
    }
    assert_eq!(reports.iter().map(|r| r.timing.threads).collect::<Vec<_>>(), vec![1, 2, 3]);
}

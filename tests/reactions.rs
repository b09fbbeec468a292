//! Support reactions (`reactions` in the JSON) against statics: the supports' forces balance the applied load
//! exactly (Σ F = 0 holds for any deformation), and symmetric supports share it equally. Each test states its
//! reference and tolerance; the tolerance is the equilibrium residual of the solve (Newton converges the small
//! loads used here to ~1e-13), not a discretisation error.

mod common;

use common::rel;
use laminate_ancf::report::{Report, total_reaction};
use laminate_ancf::{run_scene, scene};

const E: f64 = 2.0e11;
const RHO: f64 = 7800.0;
const G: f64 = 9.81;

/// A steel body (ν = 0) of `element` with `body` lines (length, width, elements, …) and `extra` TOML (supports,
/// loads, probes).
fn run(element: &str, body: &str, layers: &str, extra: &str) -> Report {
    let text = format!(
        r#"
[analysis]
kind = "static"
load_steps = 1
tolerance = 1e-12

[body]
element = "{element}"
{body}

{layers}

[materials.steel]
model = "svk"
youngs_modulus = {E}
poisson_ratio = 0.0
density = {RHO}

{extra}
"#
    );
    let scene = scene::load_str(&text, "reactions.toml").expect("valid scene");
    run_scene(&scene, "reactions.toml").expect("solves")
}

fn one_layer(h: f64) -> String {
    format!("[[body.layers]]\nthickness = {h}\nmaterial = \"steel\"")
}

/// Largest |a_c − b_c| relative to the largest |b_c|.
fn rel_vec(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// A clamped cantilever with a tip load P (moderately large: δ/L ≈ 0.05, several Newton iterations): the clamp's
/// reaction is −P. Reference: statics (Σ F = 0). Tolerance 1e-9 relative; beam2d, beam3d and a plate strip.
#[test]
fn clamped_cantilever_reaction_is_minus_the_tip_load() {
    let clamp = "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"";
    let cases = [
        ("beam2d", "length = 1.0\nwidth = 0.02\nelements = 8", vec![100.0, -400.0]),
        ("beam3d", "length = 1.0\nwidth = 0.02\nelements = 8", vec![100.0, -400.0, 100.0]),
        ("plate", "length = 1.0\nwidth = 0.1\nelements = [8, 2]", vec![300.0, 0.0, -2000.0]),
    ];
    for (element, body, p) in cases {
        let at = if p.len() == 2 { "[1.0, 0.0]" } else { "[1.0, 0.0, 0.0]" };
        let at = if element == "plate" { "[1.0, 0.05, 0.0]" } else { at };
        let force = format!("{p:?}");
        let loads = format!("{clamp}\n\n[[loads]]\nkind = \"point\"\nat = {at}\nforce = {force}");
        let report = run(element, body, &one_layer(0.02), &loads);
        assert_eq!(report.reactions.len(), 1);
        let reaction = &report.reactions[0].force;
        let minus_p: Vec<f64> = p.iter().map(|f| -f).collect();
        let err = rel_vec(reaction, &minus_p);
        println!("{element}: reaction {reaction:?} vs −P {minus_p:?}: {err:.2e}");
        assert!(err < 1e-9, "{element}: {reaction:?}");
        assert_eq!(report.applied_load.len(), p.len());
        assert!(rel_vec(&report.applied_load, &p) < 1e-14, "{element}: applied {:?}", report.applied_load);
        let j = report.to_json();
        assert_eq!(j["reactions"][0]["at"], "x=0");
        assert_eq!(j["reactions"][0]["force"].as_array().map(Vec::len), Some(p.len()));
        let s = report.summary();
        assert!(s.contains("reaction     at x=0") && s.contains("load         applied"), "{s}");
    }
}

/// A plate (1 m × 0.5 m × 10 mm, 8 × 4 elements) clamped on x = 0 under its own weight: the reaction is minus the
/// weight, (0, 0, ρ g h L W). Reference: statics; tolerance 1e-9 relative.
#[test]
fn plate_clamped_on_one_edge_carries_its_weight() {
    let (l, w, h) = (1.0, 0.5, 0.01);
    let extra = "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, 0.0, -9.81]";
    let report = run("plate", &format!("length = {l}\nwidth = {w}\nelements = [8, 4]"), &one_layer(h), extra);
    let weight = RHO * G * l * w * h;
    let reaction = &report.reactions[0].force;
    println!("plate weight {weight:.9e} N, reaction {reaction:?}");
    assert!(rel_vec(reaction, &[0.0, 0.0, weight]) < 1e-9, "{reaction:?}");
    assert!(rel(-report.applied_load[2], weight) < 1e-12, "{:?}", report.applied_load);
}

/// A beam held at both ends with a midspan load P: by symmetry each end carries P/2 vertically, and the
/// horizontal (membrane) reactions are equal and opposite. Reference: statics and symmetry; tolerance 1e-9
/// relative (to P). A beam2d pinned at both ends (positions held, gradients free) and a beam3d clamped at both
/// (pinned ends would leave the twist about the axis free).
#[test]
fn beam_held_at_both_ends_shares_a_midspan_load_equally() {
    let supports = |kind: &str| {
        format!("[[supports]]\nat = \"x=0\"\nkind = \"{kind}\"\n\n[[supports]]\nat = \"x=L\"\nkind = \"{kind}\"")
    };
    let cases = [
        ("beam2d", "pinned", "[1.0, 0.0]", "[0.0, -500.0]"),
        ("beam3d", "clamped", "[1.0, 0.0, 0.0]", "[0.0, -500.0, 0.0]"),
    ];
    for (element, kind, at, force) in cases {
        let extra = format!("{}\n\n[[loads]]\nkind = \"point\"\nat = {at}\nforce = {force}", supports(kind));
        let report = run(element, "length = 2.0\nwidth = 0.02\nelements = 8", &one_layer(0.02), &extra);
        let (a, b) = (&report.reactions[0].force, &report.reactions[1].force);
        println!("{element} {kind}: x=0 {a:?}, x=L {b:?}");
        let p = 500.0;
        assert!((a[1] - p / 2.0).abs() < 1e-9 * p && (b[1] - p / 2.0).abs() < 1e-9 * p, "{element}: {a:?} {b:?}");
        assert!((a[0] + b[0]).abs() < 1e-9 * p, "{element}: horizontal {a:?} {b:?}");
        if kind == "pinned" {
            // the membrane force of the large deflection (δ/L ≈ 1.5%) is real: the pins hold the ends apart (the
            // pin at x = 0 pulls the body towards −x)
            assert!(a[0] < -1e-3 * p, "{element}: {a:?}");
        }
        let j = report.to_json();
        assert_eq!(j["reactions"][1]["at"], "x=L");
    }
}

/// A simply supported beam2d: pinned at x = 0, a roller (point support holding y) at x = L, load P at L/4 small
/// enough (δ/L ≈ 1e-6) that the lever arms are the reference ones: reactions 3P/4 and P/4 (lever rule). The
/// roller holds no horizontal force, so the pin's is zero too: to the round-off floor of the raw residual,
/// ε·EA per element (the elastic force is computed from strains ½(r_x·r_x − 1) of unit gradients: ε in the
/// strain is ε·EA = 1.8e-8 N here; measured 6e-9 N), bound 10 ε EA. Tolerance 1e-5 on the vertical reactions
/// (the deflection's change of the lever arms; measured 1e-9).
#[test]
fn roller_and_pin_follow_the_lever_rule() {
    let extra = "[[supports]]\nat = \"x=0\"\nkind = \"pinned\"\n\n[[supports]]\nat = [2.0, 0.0]\nkind = \"pinned\"\n\
                 components = [\"y\"]\n\n[[loads]]\nkind = \"point\"\nat = [0.5, 0.0]\nforce = [0.0, -1.0]";
    let report = run("beam2d", "length = 2.0\nwidth = 0.02\nelements = 8", &one_layer(0.02), extra);
    let (a, b) = (&report.reactions[0].force, &report.reactions[1].force);
    println!("pin {a:?}, roller {b:?}");
    assert!(rel(a[1], 0.75) < 1e-5 && rel(b[1], 0.25) < 1e-5, "{a:?} {b:?}");
    let floor = 10.0 * f64::EPSILON * E * 0.02 * 0.02;
    assert!(b[0] == 0.0 && a[0].abs() < floor, "{a:?} {b:?}");
    let j = report.to_json();
    assert_eq!(j["reactions"][1]["at"], serde_json::json!([2.0, 0.0]));
}

/// A type 2 laminate (three layers, C0) with the default `every_layer` supports: the clamp's rows that repeat the
/// layer ties are redundant (λ = 0 there), the reaction still balances tip load + weight. Reference: statics;
/// tolerance 1e-9 relative. Also a 3D beam and a plate of the same kind.
#[test]
fn redundant_support_rows_still_give_the_total() {
    let layers = "[[body.layers]]\nthickness = 0.004\nmaterial = \"steel\"\n\n[[body.layers]]\nthickness = 0.01\n\
                  material = \"steel\"\n\n[[body.layers]]\nthickness = 0.006\nmaterial = \"steel\"";
    let cases = [
        ("beam2d", "length = 1.0\nwidth = 0.02\nelements = 6", "[1.0, 0.01]", "[0.0, -50.0]", "[0.0, -9.81]"),
        (
            "beam3d",
            "length = 1.0\nwidth = 0.02\nelements = 6",
            "[1.0, 0.01, 0.0]",
            "[0.0, -50.0, 20.0]",
            "[0.0, -9.81, 0.0]",
        ),
        (
            "plate",
            "length = 1.0\nwidth = 0.1\nelements = [6, 2]",
            "[1.0, 0.05, 0.01]",
            "[0.0, 20.0, -50.0]",
            "[0.0, 0.0, -9.81]",
        ),
    ];
    for (element, body, at, force, g) in cases {
        let body = format!("{body}\nconnection = \"type2\"\ncontinuity = \"C0\"");
        let extra = format!(
            "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"point\"\nat = {at}\nforce = {force}\n\n\
             [[loads]]\nkind = \"gravity\"\nacceleration = {g}"
        );
        let report = run(element, &body, layers, &extra);
        assert!(report.constraints.redundant > 0, "{element}: no redundant rows");
        let total = total_reaction(&report.reactions, report.applied_load.len());
        let minus: Vec<f64> = report.applied_load.iter().map(|f| -f).collect();
        let err = rel_vec(&total, &minus);
        println!(
            "{element}: {} redundant rows, reaction {total:?} vs {minus:?}: {err:.2e}",
            report.constraints.redundant
        );
        assert!(err < 1e-9, "{element}: {total:?} vs {minus:?}");
        // the applied load is the tip force plus the weight of 20 mm of steel
        let f: Vec<f64> = force.trim_matches(['[', ']']).split(',').map(|v| v.trim().parse().unwrap()).collect();
        let width = if element == "plate" { 0.1 } else { 0.02 };
        let weight = RHO * G * 0.02 * width;
        let vertical = if element == "plate" { 2 } else { 1 };
        assert!(
            rel(report.applied_load[vertical], f[vertical] - weight) < 1e-12,
            "{element}: {:?}",
            report.applied_load
        );
    }
}

/// Cost of the reactions on the 32 × 32 plate of `benches/plate_solve.rs` (four carbon plies [0/90/90/0],
/// 2 mm, clamped at x = 0, self-weight; 12 672 dofs): the time `run_scene` spends after the solve (reactions:
/// one force-only assembly and the sparse LU of the multipliers; probes) against the solve's `wall_time_s`,
/// for the multi-layer element (rows: the clamp) and for type 2 layers (rows: the clamp and every tie).
/// `cargo test --release --test reactions -- --ignored --nocapture`.
#[test]
#[ignore = "timing, about 30 s"]
fn reaction_cost_on_the_32x32_plate() {
    for layout in ["", "connection = \"type2\"\ncontinuity = \"C0\""] {
        let layers: String = [0.0, 90.0, 90.0, 0.0]
            .iter()
            .map(|a| format!("[[body.layers]]\nthickness = 0.0005\nmaterial = \"carbon\"\nangle = {a}\n\n"))
            .collect();
        let text = format!(
            r#"
[analysis]
kind = "static"
load_steps = 1
threads = 1

[body]
element = "plate"
length = 1.0
width = 1.0
elements = [32, 32]
integration = "poisson_split"
{layout}

{layers}

[materials.carbon]
model = "orthotropic"
youngs_modulus = [140e9, 10e9, 10e9]
poisson_ratio = [0.3, 0.3, 0.45]
shear_modulus = [5e9, 5e9, 3.448275862068966e9]
density = 1600.0

[[supports]]
at = "x=0"
kind = "clamped"

[[loads]]
kind = "gravity"
acceleration = [0.0, 0.0, -9.81]
"#
        );
        let scene = scene::load_str(&text, "plate.toml").expect("valid scene");
        let start = std::time::Instant::now();
        let report = run_scene(&scene, "plate.toml").expect("solves");
        let total = start.elapsed().as_secs_f64();
        let after = total - report.wall_time_s;
        println!(
            "{}: {} dofs, {} rows ({} redundant), {} Newton iterations: solve {:.3} s, after the solve {:.1} ms \
             ({:.2}% of the solve); reaction {:?}, weight {:.6}",
            if layout.is_empty() { "multi-layer element" } else { "type 2 layers" },
            report.dofs,
            report.constraints.rows,
            report.constraints.redundant,
            report.newton_iterations,
            report.wall_time_s,
            1e3 * after,
            100.0 * after / report.wall_time_s,
            report.reactions[0].force,
            -report.applied_load[2]
        );
    }
}

//! Probe strains and stresses (`[[probes]] quantities = ["strain", "stress"]`) against analytic references:
//! Green–Lagrange strain E and second Piola–Kirchhoff stress S in the layer's material frame, Voigt order
//! [11, 22, 33, 23, 13, 12] with engineering shear strains. Each test states its reference and tolerance.

mod common;

use common::rel;
use laminate_ancf::report::{ProbeResult, Report};
use laminate_ancf::{run_scene, scene};

const E: f64 = 2.0e11;

fn run(text: &str) -> Report {
    let scene = scene::load_str(text, "probes.toml").expect("valid scene");
    run_scene(&scene, "probes.toml").expect("solves")
}

fn scene_text(element: &str, body: &str, layers: &str, materials: &str, extra: &str) -> String {
    format!(
        r#"
[analysis]
kind = "static"
load_steps = 2
tolerance = 1e-12

[body]
element = "{element}"
{body}

{layers}

{materials}

{extra}
"#
    )
}

fn svk(name: &str, e: f64, nu: f64) -> String {
    format!("[materials.{name}]\nmodel = \"svk\"\nyoungs_modulus = {e}\npoisson_ratio = {nu}\ndensity = 1000.0")
}

/// A carbon/epoxy-like ply (Pa), as in the plate validation.
const E1: f64 = 140e9;
const E2: f64 = 10e9;
const NU12: f64 = 0.3;
const NU23: f64 = 0.45;

fn carbon(name: &str) -> String {
    format!(
        "[materials.{name}]\nmodel = \"orthotropic\"\nyoungs_modulus = [{E1}, {E2}, {E2}]\npoisson_ratio = [{NU12}, {NU12}, {NU23}]\n\
         shear_modulus = [5e9, 5e9, {}]\ndensity = 1600.0",
        E2 / (2.0 * (1.0 + NU23))
    )
}

fn layer(h: f64, material: &str, angle: f64) -> String {
    format!("[[body.layers]]\nthickness = {h}\nmaterial = \"{material}\"\nangle = {angle}\n")
}

fn probe(name: &str, at: &str) -> String {
    format!("[[probes]]\nname = \"{name}\"\nat = {at}\nquantities = [\"displacement\", \"strain\", \"stress\"]\n")
}

fn find<'a>(report: &'a Report, name: &str) -> &'a ProbeResult {
    report.probes.iter().find(|p| p.name == name).expect("probe")
}

fn strain(p: &ProbeResult) -> &[f64] {
    p.strain.as_deref().expect("strain requested")
}

fn stress(p: &ProbeResult) -> &[f64] {
    p.stress.as_deref().expect("stress requested")
}

/// Stretch λ of a uniaxial SVK bar of modulus `e` under the nominal stress σ = P/A (force per reference area):
/// P11 = λ S11 = λ e ½(λ² − 1) = σ (Newton from λ = 1).
fn uniaxial_stretch(sigma: f64, e: f64) -> f64 {
    let mut l = 1.0;
    for _ in 0..50 {
        let f = l * e * 0.5 * (l * l - 1.0) - sigma;
        let df = e * (1.5 * l * l - 0.5);
        l -= f / df;
    }
    l
}

/// Largest |a − b| over components, relative to `scale`.
fn close(a: &[f64], b: &[f64], scale: f64) -> f64 {
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// Uniaxial stretch of a bar by an end force P (5% strain), supported only against rigid motion (pinned at x = 0,
/// a roller at the far end: free lateral contraction, a uniform state). Reference: SVK uniaxial stress,
/// λ S11 = P/A with S11 = E·E11, E11 = ½(λ² − 1); lateral strains −ν E11 (SVK is linear in E: exact at any
/// stretch; beam2d plane stress also E33 = −ν E11); S22 = S33 = shears = 0. The state is in the elements'
/// polynomial space: tolerance 1e-9 (of E11, S11). beam2d (plane stress) and beam3d, ν = 0 and ν = 0.3, at the
/// centre line and off it.
#[test]
fn uniaxial_stretch_matches_svk() {
    let (l, h, w) = (1.0, 0.1, 0.1);
    let area = h * w;
    for nu in [0.0, 0.3] {
        let lambda = 1.05;
        let e11 = 0.5 * (lambda * lambda - 1.0);
        let s11 = E * e11;
        let p = lambda * s11 * area;
        assert!(rel(uniaxial_stretch(p / area, E), lambda) < 1e-14);
        let beam2d = (
            "beam2d",
            "[[supports]]\nat = \"x=0\"\nkind = \"pinned\"\n\n[[supports]]\nat = [1.0, 0.0]\nkind = \"pinned\"\ncomponents = [\"y\"]"
                .to_string(),
            format!("[[loads]]\nkind = \"point\"\nat = [1.0, 0.0]\nforce = [{p}, 0.0]"),
            ["[0.5, 0.0]", "[0.3, 0.04]"],
        );
        let beam3d = (
            "beam3d",
            format!(
                "[[supports]]\nat = \"x=0\"\nkind = \"pinned\"\n\n[[supports]]\nat = [1.0, 0.0, 0.0]\nkind = \"pinned\"\n\
                 components = [\"y\", \"z\"]\n\n[[supports]]\nat = [0.0, {}, 0.0]\nkind = \"pinned\"\ncomponents = [\"z\"]",
                h / 2.0
            ),
            format!("[[loads]]\nkind = \"point\"\nat = [1.0, 0.0, 0.0]\nforce = [{p}, 0.0, 0.0]"),
            ["[0.5, 0.0, 0.0]", "[0.3, 0.04, -0.03]"],
        );
        for (element, supports, load, points) in [beam2d, beam3d] {
            let probes: String = points.iter().enumerate().map(|(i, at)| probe(&format!("p{i}"), at)).collect();
            let text = scene_text(
                element,
                &format!("length = {l}\nwidth = {w}\nelements = 4"),
                &layer(h, "steel", 0.0),
                &svk("steel", E, nu),
                &format!("{supports}\n\n{load}\n\n{probes}"),
            );
            let report = run(&text);
            for (i, _) in points.iter().enumerate() {
                let pr = find(&report, &format!("p{i}"));
                let want_e = [e11, -nu * e11, -nu * e11, 0.0, 0.0, 0.0];
                let want_s = [s11, 0.0, 0.0, 0.0, 0.0, 0.0];
                let (de, ds) = (close(strain(pr), &want_e, e11), close(stress(pr), &want_s, s11));
                println!("{element} ν = {nu} p{i}: E {:?}, S {:?}: errors {de:.1e}, {ds:.1e}", strain(pr), stress(pr));
                assert!(de < 1e-9 && ds < 1e-9, "{element} ν = {nu} p{i}: {:?} {:?}", strain(pr), stress(pr));
                assert_eq!(pr.layer, Some(0));
            }
            let j = report.to_json();
            assert_eq!(j["probes"]["p0"]["strain"].as_array().map(Vec::len), Some(6));
            assert_eq!(j["probes"]["p0"]["stress"].as_array().map(Vec::len), Some(6));
            assert_eq!(j["probes"]["p0"]["layer"], 0);
        }
    }
}

/// A ply at 90° stretched along x, as in [`uniaxial_stretch_matches_svk`]: the fibre (material axis 1) is across
/// the load (beams: m1 = −z, m2 = −x, m3 = y), so the material frame reports the load along axis 2:
/// E22 = ½(λ² − 1) with λ E2 E22 = P/A, S22 = E2 E22, E11 = −ν12 S22/E1, E33 = −ν23 S22/E2, the rest 0 (the
/// orthotropic compliance, exact for SVK). beam3d, and beam2d in plane stress, where E11 (the out-of-plane
/// fibre direction) is the recovered out-of-plane strain. Tolerance 1e-9.
#[test]
fn ply_at_90_degrees_reports_its_material_frame() {
    let (h, w) = (0.02, 0.02);
    let area = h * w;
    let lambda = 1.002;
    let e22 = 0.5 * (lambda * lambda - 1.0);
    let s22 = E2 * e22;
    let p = lambda * s22 * area;
    let want_e = [-NU12 * s22 / E1, e22, -NU23 * s22 / E2, 0.0, 0.0, 0.0];
    let want_s = [0.0, s22, 0.0, 0.0, 0.0, 0.0];
    let cases = [
        (
            "beam2d",
            "[[supports]]\nat = \"x=0\"\nkind = \"pinned\"\n\n[[supports]]\nat = [1.0, 0.0]\nkind = \"pinned\"\ncomponents = [\"y\"]"
                .to_string(),
            format!("[[loads]]\nkind = \"point\"\nat = [1.0, 0.0]\nforce = [{p}, 0.0]"),
            "[0.4, 0.005]",
        ),
        (
            "beam3d",
            format!(
                "[[supports]]\nat = \"x=0\"\nkind = \"pinned\"\n\n[[supports]]\nat = [1.0, 0.0, 0.0]\nkind = \"pinned\"\n\
                 components = [\"y\", \"z\"]\n\n[[supports]]\nat = [0.0, {}, 0.0]\nkind = \"pinned\"\ncomponents = [\"z\"]",
                h / 2.0
            ),
            format!("[[loads]]\nkind = \"point\"\nat = [1.0, 0.0, 0.0]\nforce = [{p}, 0.0, 0.0]"),
            "[0.4, 0.005, 0.004]",
        ),
    ];
    for (element, supports, load, at) in cases {
        let text = scene_text(
            element,
            &format!("length = 1.0\nwidth = {w}\nelements = 4"),
            &layer(h, "carbon", 90.0),
            &carbon("carbon"),
            &format!("{supports}\n\n{load}\n\n{}", probe("p", at)),
        );
        let report = run(&text);
        let pr = find(&report, "p");
        let (de, ds) = (close(strain(pr), &want_e, e22), close(stress(pr), &want_s, s22));
        println!("{element}: E {:?} (want {want_e:?}), S {:?}: errors {de:.1e}, {ds:.1e}", strain(pr), stress(pr));
        assert!(de < 1e-9 && ds < 1e-9, "{element}: {:?} {:?}", strain(pr), stress(pr));
    }
}

/// A plate ply at 90° (m1 = y, m2 = −x, m3 = z) against the same plate in an isotropic svk layer of the same
/// constants (the "ply" has E1 = E2 = E3, ν all equal, G = E/2(1 + ν): the same material, run through the
/// anisotropic kernel): clamped at x = 0, sagging under its own weight (E_xx, E_yy, γ_xy, … all non-zero at
/// the probe). Reference: the isotropic run's element-axes strain E permuted into the ply's frame,
/// [E_yy, E_xx, E_zz, −γ_xz, γ_yz, −γ_xy] (stress likewise). Tolerance 1e-7 of the largest component (two solves
/// through different kernels, each converged to 1e-12).
#[test]
fn plate_ply_at_90_degrees_reports_the_permuted_strain() {
    let nu = 0.3;
    let iso_ply = format!(
        "[materials.iso_ply]\nmodel = \"orthotropic\"\nyoungs_modulus = [{E}, {E}, {E}]\npoisson_ratio = [{nu}, {nu}, {nu}]\n\
         shear_modulus = [{g}, {g}, {g}]\ndensity = 7800.0",
        g = E / (2.0 * (1.0 + nu))
    );
    let materials = format!("{}\n\n{iso_ply}", svk("steel", E, nu).replace("density = 1000.0", "density = 7800.0"));
    let body = "length = 1.0\nwidth = 0.5\nelements = [6, 4]\nintegration = \"full\"";
    let extra = format!(
        "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, 0.0, -50.0]\n\n{}",
        probe("p", "[0.3, 0.15, 0.005]")
    );
    let iso = run(&scene_text("plate", body, &layer(0.01, "steel", 0.0), &materials, &extra));
    let ply = run(&scene_text("plate", body, &layer(0.01, "iso_ply", 90.0), &materials, &extra));
    let (a, b) = (find(&iso, "p"), find(&ply, "p"));
    let permute = |v: &[f64]| [v[1], v[0], v[2], -v[4], v[3], -v[5]];
    let (ea, sa) = (strain(a), stress(a));
    let escale = ea.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let sscale = sa.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (de, ds) = (close(strain(b), &permute(ea), escale), close(stress(b), &permute(sa), sscale));
    println!("isotropic E {ea:?}\n90° ply  E {:?}\nerrors {de:.1e}, {ds:.1e}", strain(b));
    assert!(ea.iter().filter(|x| x.abs() > 1e-3 * escale).count() >= 4, "the test needs a general strain: {ea:?}");
    assert!(de < 1e-7 && ds < 1e-7, "{:?} vs {:?}", strain(b), permute(ea));
}

/// Pure bending of a beam3d cantilever by a tip moment M_z (small: tip rotation 1e-3): the axial strain at the
/// top fibre is E11 = −M c/(EI) (beam theory, c = h/2; the ½κ²c² of the Green–Lagrange strain is 1e-7 of it)
/// along the whole span, and S11 = E·E11. ν = 0. BE24's cross-section vectors vary linearly along each
/// element, which represents a constant curvature: tolerance 1% at 16 elements, at an element's centre and at
/// a node.
#[test]
fn pure_bending_top_fibre_strain_matches_beam_theory() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.02, 0.02);
    let inertia = w * h.powi(3) / 12.0;
    let m = 1e-3 * E * inertia / l;
    let want = -m * (h / 2.0) / (E * inertia);
    let probes = format!(
        "{}{}",
        probe("mid", &format!("[0.53125, {}, 0.0]", h / 2.0)),
        probe("node", &format!("[0.5, {}, 0.0]", h / 2.0))
    );
    let extra = format!(
        "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"moment\"\nat = \"x=L\"\nmoment = [0.0, 0.0, {m}]\n\n{probes}"
    );
    let body = format!("length = {l}\nwidth = {w}\nelements = 16");
    let report = run(&scene_text("beam3d", &body, &layer(h, "steel", 0.0), &svk("steel", E, 0.0), &extra));
    for name in ["mid", "node"] {
        let pr = find(&report, name);
        let (e11, s11) = (strain(pr)[0], stress(pr)[0]);
        println!("{name}: E11 {e11:.6e} vs −Mc/EI {want:.6e}: {:.2e}; S11 {s11:.6e}", rel(e11, want));
        assert!(rel(e11, want) < 0.01, "{name}: {e11} vs {want}");
        assert!(rel(s11, E * e11) < 1e-12, "{name}: S11 {s11} vs E·E11");
    }
}

/// A beam2d cantilever under a small tip force P: the top-fibre strain at x against beam theory
/// E11 = −P (L − x) c/(EI). The Beam2D12 field is linear in y with r_y interpolated linearly along the element, so
/// the bending strain y r_x·r_y,x is constant over each element: it matches the moment at the element's centre
/// (tolerance 1% at 16 elements), while at an element's end it is the mean over the element, off by
/// l_e/(2(L − x)) (6.25% at x = L/2 with 16 elements) — the test asserts that too, so a change of the field shows.
#[test]
fn beam2d_bending_strain_is_the_elements_mean() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.02, 0.02);
    let inertia = w * h.powi(3) / 12.0;
    let p = 3.0 * E * inertia * 1e-4 / l.powi(3); // tip deflection 1e-4 L
    let n = 16;
    let le = l / n as f64;
    let centre = 7.5 * le; // the centre of element 7
    let node = 8.0 * le; // x = L/2, evaluated in element 8 (its start)
    let probes = format!(
        "{}{}",
        probe("centre", &format!("[{centre}, {}]", h / 2.0)),
        probe("node", &format!("[{node}, {}]", h / 2.0))
    );
    let extra = format!(
        "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"point\"\nat = [{l}, 0.0]\nforce = [0.0, {}]\n\n{probes}",
        -p
    );
    let body = format!("length = {l}\nwidth = {w}\nelements = {n}");
    let report = run(&scene_text("beam2d", &body, &layer(h, "steel", 0.0), &svk("steel", E, 0.0), &extra));
    // P downwards: the top fibre is stretched (hogging moment P (L − x)), E11 > 0
    let theory = |x: f64| p * (l - x) * (h / 2.0) / (E * inertia);
    let (c, nd) = (strain(find(&report, "centre"))[0], strain(find(&report, "node"))[0]);
    println!(
        "centre: E11 {c:.6e} vs {:.6e} ({:.2e}); node: {nd:.6e} vs {:.6e} ({:.2e})",
        theory(centre),
        rel(c, theory(centre)),
        theory(node),
        rel(nd, theory(node))
    );
    assert!(rel(c, theory(centre)) < 0.01, "centre {c} vs {}", theory(centre));
    // at the node, the right-hand element's mean: the moment at its centre
    assert!(rel(nd, theory(node + 0.5 * le)) < 0.01, "node {nd} vs {}", theory(node + 0.5 * le));
    assert!(rel(nd, theory(node)) > 0.03, "node {nd}: the element mean no longer differs from the point value");
}

/// A point on an interface reports the lower layer (as loads are applied there): a two-layer beam2d (steel under
/// aluminium, type 1 C1: strain continuous through the thickness) stretched as in
/// [`uniaxial_stretch_matches_svk`]: the probe at the interface y = 0 has `layer` 0 and S11 = E_steel E11, one
/// just above it `layer` 1 and S11 = E_al E11, with the same E11 (to 1e-6: 1 nm above, the bending gradient changes E11 by 1e-7 of it). Also a
/// type 2 laminate (separate layer elements) and a point in the top layer of a three-layer plate.
#[test]
fn interface_point_reports_the_lower_layer() {
    let e_al = 7.0e10;
    let materials = format!("{}\n\n{}", svk("steel", E, 0.0), svk("al", e_al, 0.0));
    let layers = format!("{}{}", layer(0.01, "steel", 0.0), layer(0.01, "al", 0.0));
    let supports = "[[supports]]\nat = \"x=0\"\nkind = \"pinned\"\n\n[[supports]]\nat = [1.0, 0.0]\nkind = \"pinned\"\ncomponents = [\"y\"]";
    let probes = format!("{}{}", probe("interface", "[0.5, 0.0]"), probe("above", "[0.5, 1e-9]"));
    for layout in ["", "connection = \"type2\"\ncontinuity = \"C1\""] {
        let extra =
            format!("{supports}\n\n[[loads]]\nkind = \"point\"\nat = [1.0, 0.0]\nforce = [1000.0, 0.0]\n\n{probes}");
        let body = format!("length = 1.0\nwidth = 0.02\nelements = 4\n{layout}");
        let report = run(&scene_text("beam2d", &body, &layers, &materials, &extra));
        let (a, b) = (find(&report, "interface"), find(&report, "above"));
        println!(
            "{layout:?}: interface layer {:?} E11 {:e} S11 {:e}; above layer {:?} E11 {:e} S11 {:e}",
            a.layer,
            strain(a)[0],
            stress(a)[0],
            b.layer,
            strain(b)[0],
            stress(b)[0]
        );
        assert_eq!((a.layer, b.layer), (Some(0), Some(1)), "{layout:?}");
        assert!(rel(strain(b)[0], strain(a)[0]) < 1e-6, "{layout:?}");
        assert!(
            rel(stress(a)[0], E * strain(a)[0]) < 1e-12 && rel(stress(b)[0], e_al * strain(b)[0]) < 1e-12,
            "{layout:?}"
        );
    }
    // plate: three layers, a probe at the top of the middle layer (an interface) and one inside the top layer
    let layers = format!("{}{}{}", layer(0.002, "steel", 0.0), layer(0.004, "al", 0.0), layer(0.002, "steel", 0.0));
    let extra = format!(
        "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, 0.0, -9.81]\n\n{}{}",
        probe("top_interface", "[0.5, 0.25, 0.002]"),
        probe("top", "[0.5, 0.25, 0.003]")
    );
    let report = run(&scene_text("plate", "length = 1.0\nwidth = 0.5\nelements = [4, 2]", &layers, &materials, &extra));
    assert_eq!(find(&report, "top_interface").layer, Some(1));
    assert_eq!(find(&report, "top").layer, Some(2));
}

/// Probes without `quantities` report what they did before (no strain, stress or layer keys), and an unknown
/// quantity is an error naming `probes[i].quantities[j]`.
#[test]
fn quantities_are_optional_and_checked() {
    let base = scene_text(
        "beam2d",
        "length = 1.0\nwidth = 0.02\nelements = 2",
        &layer(0.02, "steel", 0.0),
        &svk("steel", E, 0.0),
        "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[probes]]\nname = \"tip\"\nat = [1.0, 0.0]\n",
    );
    let j = run(&base).to_json();
    let tip = j["probes"]["tip"].as_object().expect("probe object");
    let mut keys: Vec<&str> = tip.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["displacement", "position"]);
    let bad = base.replace("at = [1.0, 0.0]\n", "at = [1.0, 0.0]\nquantities = [\"strain\", \"strains\"]\n");
    let err = scene::load_str(&bad, "probes.toml").expect_err("unknown quantity");
    assert!(err.to_string().contains("probes[0].quantities[1]"), "{err}");
    let rotation = base.replace("at = [1.0, 0.0]\n", "at = [1.0, 0.0]\nquantities = [\"rotation\"]\n");
    let err = scene::load_str(&rotation, "probes.toml").expect_err("rotation is beam3d only");
    assert!(err.to_string().contains("probes[0].quantities[0]"), "{err}");
}

/// A curved cantilever (quarter circle, R/h = 100, clamped at the arc's start along +x, bending towards +y)
/// under a small tip force F = (0, −P): the strain is in the local frame of the reference (axis 1 along the
/// arc's tangent, 2 along its normal r_y towards the centre). At φ = s/R the section carries the moment
/// M = (X_tip − X) × F = −P R (1 − sin φ), so E11(±c) = ε0 ∓ M c/(EI) (straight-beam formula; the curved-beam
/// correction is O(c/R) = 0.5%, and it shifts the mean ε0 by more than the axial force's N/(EA), so the mean is
/// not checked). Reference: the half difference of top and bottom, −M c/(EI), tolerance 2% at 32 elements, at
/// an element centre near φ = 45°; and E22 small (ν = 0; what remains is the element's: r_y interpolated
/// linearly between the nodal normals of a curved reference changes length to first order when the sections
/// rotate, up to ~κ l_e²/4R, i.e. l_e²/(4Rc) = 12% of the bending strain here; measured 4.2%, and 1.2%, 0.4% at 64, 128 elements), |E22| < 12% of
/// |E11|. In the global frame both would fail by ~50% at 45° (E_xx ≈ E_yy ≈ ½E_tt). beam2d and beam3d.
#[test]
fn curved_beam_strain_is_in_the_local_frame() {
    let (r, h, w): (f64, f64, f64) = (1.0, 0.01, 0.01);
    let inertia = w * h.powi(3) / 12.0;
    let length = 0.5 * std::f64::consts::PI * r;
    let n = 32;
    let s = 15.5 * length / n as f64;
    let phi = s / r;
    let p = 1e-4 * 3.0 * E * inertia / r.powi(3);
    let m = -p * r * (1.0 - phi.sin());
    let want_bending = -m * (h / 2.0) / (E * inertia);
    for (element, tip, force, top, bottom) in [
        (
            "beam2d",
            format!("[{length}, 0.0]"),
            "[0.0, -1.0]",
            format!("[{s}, {}]", h / 2.0),
            format!("[{s}, {}]", -h / 2.0),
        ),
        (
            "beam3d",
            format!("[{length}, 0.0, 0.0]"),
            "[0.0, -1.0, 0.0]",
            format!("[{s}, {}, 0.0]", h / 2.0),
            format!("[{s}, {}, 0.0]", -h / 2.0),
        ),
    ] {
        let force = force.replace("-1.0", &format!("{}", -p));
        let extra = format!(
            "[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"point\"\nat = {tip}\nforce = {force}\n\n{}{}",
            probe("top", &top),
            probe("bottom", &bottom)
        );
        let body = format!("length = {length}\nradius = {r}\nwidth = {w}\nelements = {n}");
        let report = run(&scene_text(element, &body, &layer(h, "steel", 0.0), &svk("steel", E, 0.0), &extra));
        let (top, bottom) = (strain(find(&report, "top")), strain(find(&report, "bottom")));
        let bending = 0.5 * (top[0] - bottom[0]);
        println!(
            "{element}: bending {bending:.6e} vs {want_bending:.6e} ({:.2e}); top E {top:?}",
            rel(bending, want_bending)
        );
        assert!(rel(bending, want_bending) < 0.02, "{element}: {bending} vs {want_bending}");
        assert!(top[1].abs() < 0.12 * top[0].abs(), "{element}: E22 {} vs E11 {}", top[1], top[0]);
    }
}

/// The library API: `Problem::probe_with` asks for the same quantities as a scene's `quantities`; the solution's
/// report carries them and the reactions (a bar under an axial end force P: E11 = ½(λ² − 1), λ E E11 = P/A;
/// reaction −P). Tolerance 1e-9.
#[test]
fn library_problem_reports_strain_stress_and_reactions() {
    use laminate_ancf::problem::{Axis, Boundary, Material, ProbeQuantity, Problem, Support, SupportKind};
    let (h, w) = (0.1, 0.1);
    let p = 1e8;
    let lambda = uniaxial_stretch(p / (h * w), E);
    let e11 = 0.5 * (lambda * lambda - 1.0);
    let problem = Problem::beam2d(1.0, w, 4)
        .layer(h, Material::svk("steel", E, 0.0, 1000.0))
        .support(Support::boundary(Boundary::XStart, SupportKind::Pinned))
        .support(Support::point([1.0, 0.0], Some(vec![Axis::Y])))
        .point_load([1.0, 0.0], [p, 0.0])
        .probe_with("mid", [0.5, 0.0], [ProbeQuantity::Strain, ProbeQuantity::Stress]);
    let report = run_scene(&problem, "api").expect("solves");
    let mid = find(&report, "mid");
    assert!(rel(strain(mid)[0], e11) < 1e-9 && rel(stress(mid)[0], E * e11) < 1e-9, "{:?}", mid.strain);
    assert!(rel(report.reactions[0].force[0], -p) < 1e-9, "{:?}", report.reactions);
}

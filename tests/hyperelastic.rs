//! Hyperelastic layers (Neo-Hookean, Mooney–Rivlin) and the volumetric-locking remedies (`sri`, `fbar`),
//! against closed-form references:
//!
//! - homogeneous uniaxial tension of every element on every integration: the nodal forces of the exact
//!   homogeneous state F = diag(λ, t, t) (plane strain for beam2d: diag(λ, t, 1)) with the lateral stretch t
//!   solved here from the principal-stretch form of the law (τ_lateral = 0), against P11(λ) A, and the
//!   nearly incompressible limit P = μ(λ − λ⁻²) (NH), 2(λ − λ⁻²)(c10 + c01/λ) (MR);
//! - simple shear F = I + γ e1 ⊗ e2: J = 1 and Ī1 = Ī2 = 3 + γ², so U = V (μ/2) γ² (NH), V (c10 + c01) γ² (MR);
//! - a nearly incompressible bar stretched through the Problem API (beam2d and beam3d);
//! - the paper's study (Fig. 3): a BE24 rubber cantilever under self-weight, 16 elements, connection type 2,
//!   C0, 1–8 layers, full / sri / fbar, against a large-deflection elastica under distributed self-weight.

use laminate_ancf::runtime::kernel::generic::GenericContinuum;
use laminate_ancf::runtime::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, MaterialKind};
use laminate_ancf::{Boundary, Connection, Continuity, Material, Problem, solve};

const INTEGRATIONS: [Integration; 4] = [Integration::Full, Integration::Reduced, Integration::Sri, Integration::Fbar];

/// A law by its constants (c10, c01, κ), as the kernel parameters of `material` take them.
#[derive(Clone, Copy, Debug)]
struct Law {
    c10: f64,
    c01: f64,
    kappa: f64,
}

impl Law {
    fn constants(&self, material: MaterialKind) -> Vec<f64> {
        match material {
            MaterialKind::NeoHookean => vec![2.0 * self.c10, self.kappa],
            _ => vec![self.c10, self.c01, self.kappa],
        }
    }

    /// Kirchhoff principal stress τ_i = λ_i² S_i of the decoupled law at principal stretches `l` (the
    /// principal-stretch form: τ_i = 2c10 J^(−2/3)(λ_i² − I1/3) + 2c01 J^(−4/3)(I1 λ_i² − λ_i⁴ − 2 I2/3)
    /// + κ J (J − 1)).
    fn kirchhoff(&self, l: [f64; 3], i: usize) -> f64 {
        let j = l[0] * l[1] * l[2];
        let sq = l.map(|v| v * v);
        let i1 = sq[0] + sq[1] + sq[2];
        let i2 = sq[0] * sq[1] + sq[1] * sq[2] + sq[0] * sq[2];
        let a = j.powf(-2.0 / 3.0);
        2.0 * self.c10 * a * (sq[i] - i1 / 3.0)
            + 2.0 * self.c01 * a * a * (i1 * sq[i] - sq[i] * sq[i] - 2.0 * i2 / 3.0)
            + self.kappa * j * (j - 1.0)
    }

    /// Uniaxial tension at stretch λ: the lateral stretch t with τ_lateral = 0 (bisection on (0.2, 1.5)) and
    /// the first Piola–Kirchhoff stress P11 = τ_1/λ. `plane_strain`: λ3 = 1, only λ2 = t is free.
    fn uniaxial(&self, lambda: f64, plane_strain: bool) -> (f64, f64) {
        let stretches = |t: f64| if plane_strain { [lambda, t, 1.0] } else { [lambda, t, t] };
        let (mut lo, mut hi) = (0.2, 1.5);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.kirchhoff(stretches(mid), 1) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let t = 0.5 * (lo + hi);
        (t, self.kirchhoff(stretches(t), 0) / lambda)
    }
}

/// A law for each hyperelastic material: NH μ = 2c10 and MR, nearly incompressible (κ/μ = 1e4).
fn laws() -> [(MaterialKind, Law); 2] {
    [
        (MaterialKind::NeoHookean, Law { c10: 0.45e6, c01: 0.0, kappa: 9.0e9 }),
        (MaterialKind::MooneyRivlin, Law { c10: 0.3e6, c01: 0.15e6, kappa: 9.0e9 }),
    ]
}

/// A single straight element along x (origin, axes aligned), its parameters for `key` with layers
/// (bounds, law), and which coordinates are positions of the end x = L (beams: node B; plate: nodes 1, 2).
struct Element {
    e0: Vec<f64>,
    p: Vec<f64>,
    /// Indices of the axial (x) components of the position blocks at x = L.
    end_axial: Vec<usize>,
    /// Cross-section area normal to x.
    area: f64,
    volume: f64,
}

fn element(key: &KernelKey, law: Law) -> Element {
    let (l, w, h) = (0.4, 0.05, 0.03);
    let bounds: Vec<(f64, f64)> = match key.layers {
        1 => vec![(-0.5 * h, 0.5 * h)],
        _ => vec![(-0.5 * h, -0.1 * h), (-0.1 * h, 0.2 * h), (0.2 * h, 0.5 * h)],
    };
    let c = law.constants(key.material);
    let blocks: Vec<(f64, f64, &[f64])> = bounds.iter().map(|&(b, t)| (b, t, c.as_slice())).collect();
    let (e0, head, end_axial): (Vec<f64>, [f64; 2], Vec<usize>) = match key.element {
        ElementKind::Beam2D12 => (
            laminate_ancf::runtime::element::beam2d12::straight_reference([0.0, 0.0], [1.0, 0.0], l).to_vec(),
            [l, w],
            vec![6],
        ),
        ElementKind::Beam2D3Q => (vec![0.0, 0.0, 0.0, 1.0, 0.5 * l, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0], [l, w], vec![8]),
        ElementKind::Beam3D24 => (
            laminate_ancf::runtime::element::beam3d24::straight_reference(
                [0.0; 3],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                l,
            )
            .to_vec(),
            [l, w],
            vec![12],
        ),
        ElementKind::Beam3D3Q => {
            let frame = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let e0 = laminate_ancf::runtime::element::beam3d3q::straight_reference([0.0; 3], frame, l);
            (e0.to_vec(), [l, w], vec![18])
        }
        ElementKind::Plate48 => {
            let frame = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            (
                laminate_ancf::runtime::element::plate48::placed_reference([0.0; 3], frame, l, w).to_vec(),
                [l, w],
                vec![12, 24],
            )
        }
    };
    let p = key.params().write(head, &blocks, &[]);
    Element { e0, p, end_axial, area: w * h, volume: l * w * h }
}

/// Applies the homogeneous map x = F X to every block (positions and gradients alike: the blocks are linear in
/// X, and the references start at the origin).
fn deform(e0: &[f64], dim: usize, f: [[f64; 3]; 3]) -> Vec<f64> {
    e0.chunks(dim).flat_map(|b| (0..dim).map(move |i| (0..dim).map(|j| f[i][j] * b[j]).sum::<f64>())).collect()
}

fn key(element: ElementKind, material: MaterialKind, integration: Integration, layers: usize) -> KernelKey {
    KernelKey::element(element, material, integration, layers, Geometry::Prismatic)
}

/// Homogeneous uniaxial tension, every element × law × integration × 1 and 3 layers: every force component is
/// zero except the axial force at x = L, whose sum is P11(λ) A with P11 from [`Law::uniaxial`] (relative 1e-9:
/// a constant state is integrated exactly by the full, reduced and SRI point sets); P11 lies within 1e-3 of the
/// incompressible closed form (κ/μ = 1e4, so J − 1 = O(μ/κ)). F-bar's centre point fails this patch test (see
/// the comment in the loop), which the test asserts so that the defect stays visible.
#[test]
fn homogeneous_uniaxial_tension_every_element_and_scheme() {
    let lambda: f64 = 1.3;
    for element_kind in [ElementKind::Beam2D12, ElementKind::Beam3D24, ElementKind::Plate48] {
        let plane_strain = element_kind == ElementKind::Beam2D12;
        for (material, law) in laws() {
            let (t, p11) = law.uniaxial(lambda, plane_strain);
            let incompressible = if plane_strain {
                // λ2 = 1/λ, λ3 = 1: P = 2(λ − λ⁻³)(c10 + c01).
                2.0 * (lambda - lambda.powi(-3)) * (law.c10 + law.c01)
            } else {
                2.0 * (lambda - lambda.powi(-2)) * (law.c10 + law.c01 / lambda)
            };
            assert!((p11 - incompressible).abs() < 1e-3 * incompressible, "{material}: {p11} vs {incompressible}");
            for integration in INTEGRATIONS {
                for layers in [1, 3] {
                    let key = key(element_kind, material, integration, layers);
                    let kern = GenericContinuum::for_key(&key).expect("served");
                    let el = element(&key, law);
                    let dim = element_kind.dim();
                    let f = match element_kind {
                        ElementKind::Plate48 => [[lambda, 0.0, 0.0], [0.0, t, 0.0], [0.0, 0.0, t]],
                        _ if plane_strain => [[lambda, 0.0, 0.0], [0.0, t, 0.0], [0.0, 0.0, 1.0]],
                        _ => [[lambda, 0.0, 0.0], [0.0, t, 0.0], [0.0, 0.0, t]],
                    };
                    let e = deform(&el.e0, dim, f);
                    let mut q = vec![0.0; kern.n_coords()];
                    kern.force(&e, &el.p, &mut q);
                    let axial: f64 = el.end_axial.iter().map(|&i| q[i]).sum();
                    let want = p11 * el.area;
                    if integration == Integration::Fbar {
                        // Known defect of the centre-point F-bar on cubic Hermite elements (kept visible): the
                        // volumetric force U'(J_c) V ∂J_c/∂e samples ∂S/∂x at ξ = ½ only, and the one-point rule does
                        // not integrate the quadratic ∂S/∂x exactly, so a homogeneous state under end forces is not
                        // an equilibrium (forces remain on the gradient coordinates). The isochoric part alone is
                        // exact, so the error is the pressure's share.
                        let off: f64 = (0..q.len())
                            .filter(|i| !el.end_axial.contains(i) && !is_start_axial(element_kind, *i))
                            .map(|i| q[i].abs())
                            .fold(0.0, f64::max);
                        assert!(off > 1e-3 * want, "{key}: the F-bar patch-test defect disappeared ({off:e})");
                        continue;
                    }
                    assert!((axial - want).abs() < 1e-9 * want, "{key}: axial {axial} vs {want}");
                    // Every other component vanishes except the equal and opposite axial force at x = 0.
                    for (i, v) in q.iter().enumerate() {
                        let is_axial_position = el.end_axial.contains(&i) || is_start_axial(element_kind, i);
                        // The plate's edge tangent r_y carries the consistent force of a uniform edge traction,
                        // ∫ S_ry dy = ± b²/12 per unit traction (the edge Hermite interpolation), x component.
                        if element_kind == ElementKind::Plate48 && (i / 3) % 4 == 2 && i % 3 == 0 {
                            let edge = want * 0.05 / 12.0;
                            assert!((v.abs() - edge).abs() < 1e-9 * want, "{key}: Q[{i}] = {v} vs ±{edge}");
                            continue;
                        }
                        if !is_axial_position {
                            assert!(v.abs() < 1e-9 * want, "{key}: Q[{i}] = {v:e} (want 0 of {want:e})");
                        }
                    }
                }
            }
        }
    }
}

/// The axial position components at x = 0 (beams: node A; plate: nodes 0 and 3).
fn is_start_axial(element: ElementKind, i: usize) -> bool {
    match element {
        ElementKind::Beam2D12 | ElementKind::Beam2D3Q | ElementKind::Beam3D24 | ElementKind::Beam3D3Q => i == 0,
        ElementKind::Plate48 => i == 0 || i == 36,
    }
}

/// Simple shear F = I + γ e1 ⊗ e2 (J = 1, Ī1 = Ī2 = 3 + γ²): U = V (c10 + c01) γ² exactly, on every element,
/// law and integration (relative 1e-12; the volumetric part is zero at every point).
#[test]
fn simple_shear_energy() {
    let gamma = 0.4;
    for element_kind in [ElementKind::Beam2D12, ElementKind::Beam3D24, ElementKind::Plate48] {
        for (material, law) in laws() {
            for integration in INTEGRATIONS {
                let key = key(element_kind, material, integration, 3);
                let kern = GenericContinuum::for_key(&key).expect("served");
                let el = element(&key, law);
                let e = deform(&el.e0, element_kind.dim(), [[1.0, gamma, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
                let u = kern.energy(&e, &el.p);
                let want = el.volume * (law.c10 + law.c01) * gamma * gamma;
                assert!((u - want).abs() < 1e-12 * want, "{key}: U = {u} vs {want}");
            }
        }
    }
}

/// Largest-deflection reference of the paper's cantilever: the inextensible, shear-rigid elastica of length L
/// clamped at s = 0 under its own weight q = ρ g A (fixed direction, normal to the undeformed axis),
/// EI θ'' = −q (L − s) cos θ, θ(0) = 0, θ'(L) = 0, by RK4 (4000 steps) and bisection on θ'(0); returns the tip
/// deflection ∫ sin θ ds. E = 9μκ/(3κ + μ) (the small-strain Young's modulus of the law), I = w h³/12.
fn elastica_self_weight(q_over_ei: f64, l: f64) -> f64 {
    let shoot = |k0: f64| {
        let steps = 4000;
        let h = l / steps as f64;
        let (mut th, mut k, mut y) = (0.0f64, k0, 0.0f64);
        let f = |s: f64, th: f64, k: f64| (k, -q_over_ei * (l - s) * th.cos(), th.sin());
        for i in 0..steps {
            let s = i as f64 * h;
            let a = f(s, th, k);
            let b = f(s + 0.5 * h, th + 0.5 * h * a.0, k + 0.5 * h * a.1);
            let c = f(s + 0.5 * h, th + 0.5 * h * b.0, k + 0.5 * h * b.1);
            let d = f(s + h, th + h * c.0, k + h * c.1);
            th += h / 6.0 * (a.0 + 2.0 * b.0 + 2.0 * c.0 + d.0);
            k += h / 6.0 * (a.1 + 2.0 * b.1 + 2.0 * c.1 + d.1);
            y += h / 6.0 * (a.2 + 2.0 * b.2 + 2.0 * c.2 + d.2);
        }
        (k, y)
    };
    // θ'(0) ∈ [0, q L²/(2EI)] (the linear root moment bounds the curvature at the clamp).
    let (mut lo, mut hi) = (0.0, 0.5 * q_over_ei * l * l + 1e-9);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid).0 < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    -shoot(0.5 * (lo + hi)).1
}

/// The paper's cantilever (L = 1, h = w = 0.1, ρ = 1100, g = 9.81, μ = 9.0e5, κ = 4.5e8) with `layers` equal
/// layers, `elements` elements, connection type 2, C0, on `integration`: the tip deflection (−u_y at
/// (L, 0, 0)).
fn cantilever_tip(integration: Integration, layers: usize, elements: usize, mu: f64, kappa: f64) -> f64 {
    let rubber = Material::neo_hookean("rubber", mu, kappa, 1100.0);
    let mut problem = Problem::beam3d(1.0, 0.1, elements)
        .connection(Connection::Type2)
        .continuity(Continuity::C0)
        .integration(integration);
    for _ in 0..layers {
        problem = problem.layer(0.1 / layers as f64, rubber.clone());
    }
    let problem =
        problem.clamp(Boundary::XStart).gravity([0.0, -9.81, 0.0]).probe("tip", [1.0, 0.0, 0.0]).load_steps(10);
    let solution = solve(&problem).unwrap_or_else(|e| panic!("{integration} L{layers}: {e}"));
    -solution.probe("tip").expect("tip probe").displacement[1]
}

/// The elastica reference of the paper's cantilever for (μ, κ): the plane-strain-across-the-width modulus
/// E' = E/(1 − ν²), E = 9μκ/(3κ + μ), ν = (3κ − 2μ)/(2(3κ + μ)). Why plane strain: a BE24 cross-section cannot
/// contract across the width differently through the thickness — r_z is constant over each layer's section and
/// is an interface tangent, tied between layers for C0 (ARCHITECTURE.md §7.2) — so in bending ε33 is uniform
/// through the thickness and the fibres bend as in plane strain (for ν → ½, E' → 4μ instead of E → 3μ). The
/// layer-wise r_y of C0 lets the thickness contract freely, which is what the layers buy. Inextensible,
/// shear-rigid elastica: the shear share of the deflection is ≈ 4E'I/(κ_s G A L²) ≈ 1.6% (L/h = 10).
fn reference(mu: f64, kappa: f64) -> f64 {
    let e = 9.0 * mu * kappa / (3.0 * kappa + mu);
    let nu = (3.0 * kappa - 2.0 * mu) / (2.0 * (3.0 * kappa + mu));
    let e_plane = e / (1.0 - nu * nu);
    let (w, h) = (0.1, 0.1);
    let q = 1100.0 * 9.81 * w * h;
    elastica_self_weight(q / (e_plane * w * h * h * h / 12.0), 1.0).abs()
}

/// Prints the study table (`cargo test --release --test hyperelastic study_table -- --ignored --nocapture`).
#[test]
#[ignore]
fn study_table() {
    let (mu, kappa) = (9.0e5, 4.5e8);
    let r = reference(mu, kappa);
    println!("elastica reference (plane strain across the width): {r:.5} m");
    for integration in [Integration::Full, Integration::Sri, Integration::Fbar] {
        for layers in [1, 2, 3, 4, 6, 8] {
            let d = cantilever_tip(integration, layers, 16, mu, kappa);
            println!("{integration:>5} L{layers}: {d:.5} m ({:+.2}% vs elastica)", 100.0 * (d / r - 1.0));
        }
    }
    for ratio in [10.0, 100.0, 1000.0, 10000.0] {
        let kappa = ratio * mu;
        let r = reference(mu, kappa);
        let row: Vec<String> = [Integration::Full, Integration::Sri, Integration::Fbar]
            .iter()
            .map(|&i| format!("{i} {:+.1}%", 100.0 * (cantilever_tip(i, 4, 16, mu, kappa) / r - 1.0)))
            .collect();
        println!("κ/μ = {ratio:>6}: reference {r:.5} m; 4 layers: {}", row.join(", "));
    }
}

/// A rubber core (Neo-Hookean, μ = 1e6, κ = 1e9) between steel faces (SVK): through the combined multi-layer
/// element (one element per column evaluated as one SVK kernel plus one Neo-Hookean kernel over the same
/// coordinates) and through separate layer elements tied C1 — the same kinematics — the tip deflections agree
/// to 1e-8 relative; at a small load both agree within 1e-3 with the all-SVK laminate whose core has the
/// Neo-Hookean law's small-strain constants (plane strain, E = 9μκ/(3κ + μ), ν = (3κ − 2μ)/(2(3κ + μ))).
/// Every element: beam2d, beam3d, plate.
#[test]
fn mixed_laminate_rubber_core_between_steel_faces() {
    use laminate_ancf::{LayerElements, Plane};
    let (mu, kappa) = (1.0e6, 1.0e9);
    let e = 9.0 * mu * kappa / (3.0 * kappa + mu);
    let nu = (3.0 * kappa - 2.0 * mu) / (2.0 * (3.0 * kappa + mu));
    let steel = Material::svk("steel", 2.0e11, 0.3, 7800.0).with_plane(Plane::Strain);
    for body in ["beam2d", "beam3d", "plate"] {
        let tip = |core: Material, layer_elements: LayerElements, force: f64| {
            let (start, at, f): (Problem, Vec<f64>, Vec<f64>) = match body {
                "beam2d" => (Problem::beam2d(0.5, 0.02, 8), vec![0.5, 0.0], vec![0.0, -force]),
                "beam3d" => (Problem::beam3d(0.5, 0.02, 8), vec![0.5, 0.0, 0.0], vec![0.0, -force, 0.0]),
                _ => (Problem::plate(0.5, 0.1, [4, 1]), vec![0.5, 0.05, 0.0], vec![0.0, 0.0, -force]),
            };
            let steel = if body == "beam2d" { steel.clone() } else { Material::svk("steel", 2.0e11, 0.3, 7800.0) };
            let integration = if body == "beam2d" { Integration::Full } else { Integration::Full };
            let problem = start
                .integration(integration)
                .layer_elements(layer_elements)
                .layer(0.001, steel.clone())
                .layer(0.01, core)
                .layer(0.001, steel)
                .clamp(Boundary::XStart)
                .point_load(at.clone(), f)
                .probe("tip", at)
                .load_steps(2);
            let s = solve(&problem).unwrap_or_else(|err| panic!("{body}: {err}"));
            let d = s.probe("tip").expect("tip").displacement.clone();
            (d.iter().map(|v| v * v).sum::<f64>().sqrt(), s.notices().to_vec())
        };
        let rubber = Material::neo_hookean("rubber", mu, kappa, 1100.0);
        let force = 2.0;
        let (combined, notices) = tip(rubber.clone(), LayerElements::Combined, force);
        // The core runs on a Neo-Hookean kernel: generic (with its notice) where the catalogue lacks it; beam3d's
        // one-layer `full` kernel is in the default catalogue (the paper's study).
        assert!(body == "beam3d" || notices.iter().any(|n| n.contains("neo_hookean")), "{body}: {notices:?}");
        let (separate, _) = tip(rubber.clone(), LayerElements::Separate, force);
        assert!((combined - separate).abs() < 1e-8 * separate, "{body}: {combined} vs {separate}");
        let small = 1e-3;
        let (hyper, _) = tip(rubber, LayerElements::Combined, small);
        let linear_core = Material::svk("core", e, nu, 1100.0).with_plane(Plane::Strain);
        let linear_core = if body == "beam2d" { linear_core } else { Material::svk("core", e, nu, 1100.0) };
        let (svk, _) = tip(linear_core, LayerElements::Combined, small);
        assert!((hyper - svk).abs() < 1e-3 * svk, "{body}: NH core {hyper} vs SVK core {svk}");
    }
}

/// A beam2d scene with one layer of material `material` (TOML body of `[materials.m]`) and `integration`.
fn scene(material: &str, integration: &str) -> String {
    format!(
        r#"
[analysis]
kind = "static"
[body]
element = "beam2d"
length = 1.0
width = 0.1
elements = 4
integration = "{integration}"
[[body.layers]]
thickness = 0.1
material = "m"
[materials.m]
{material}
[[supports]]
at = "x=0"
kind = "clamped"
[[loads]]
kind = "point"
at = [1.0, 0.0]
force = [0.0, -1.0]
"#
    )
}

/// The scene keys of the issue, verbatim: `neo-hookean` by (shear_modulus, bulk_modulus) or (youngs_modulus,
/// poisson_ratio) lower to the same law (μ = E/2(1 + ν), κ = E/3(1 − 2ν)); `mooney-rivlin` by c10, c01,
/// bulk_modulus; every integration parses; bad input is an error naming the key.
#[test]
fn scene_keys_and_errors_name_the_key() {
    use laminate_ancf::{MaterialLaw, scene};
    let (e, nu) = (3.0e6, 0.45);
    let by_moduli = scene::load_str(
        &scene("model = \"neo-hookean\"\nyoungs_modulus = 3.0e6\npoisson_ratio = 0.45\ndensity = 1100.0", "sri"),
        "h.toml",
    )
    .expect("neo-hookean by E, ν");
    let MaterialLaw::NeoHookean { shear_modulus, bulk_modulus, .. } = by_moduli.body.layup.layers[0].material.law
    else {
        panic!("not neo-hookean")
    };
    assert!((shear_modulus - e / (2.0 * (1.0 + nu))).abs() < 1e-9 * shear_modulus);
    assert!((bulk_modulus - e / (3.0 * (1.0 - 2.0 * nu))).abs() < 1e-9 * bulk_modulus);
    for integration in ["full", "reduced", "sri", "fbar"] {
        let text =
            scene("model = \"mooney-rivlin\"\nc10 = 3e5\nc01 = 1e5\nbulk_modulus = 1e8\ndensity = 1100.0", integration);
        let problem = scene::load_str(&text, "h.toml").unwrap_or_else(|err| panic!("{integration}: {err}"));
        solve(&problem).unwrap_or_else(|err| panic!("{integration}: {err}"));
    }
    let cases = [
        (
            "model = \"neo-hookean\"\nshear_modulus = 1e6\nbulk_modulus = 1e9\ndensity = 1.0\nplane = \"stress\"",
            "full",
            "materials.m.plane",
        ),
        ("model = \"neo-hookean\"\nshear_modulus = 1e6\ndensity = 1.0", "full", "materials.m.bulk_modulus"),
        (
            "model = \"neo-hookean\"\nshear_modulus = -1e6\nbulk_modulus = 1e9\ndensity = 1.0",
            "full",
            "materials.m.shear_modulus",
        ),
        (
            "model = \"neo-hookean\"\nyoungs_modulus = 1e6\npoisson_ratio = 0.5\ndensity = 1.0",
            "full",
            "materials.m.poisson_ratio",
        ),
        (
            "model = \"mooney-rivlin\"\nc10 = 1e5\nc01 = -2e5\nbulk_modulus = 1e9\ndensity = 1.0",
            "full",
            "materials.m.c10",
        ),
        (
            "model = \"mooney-rivlin\"\nc10 = 1e5\nc01 = 1e5\nbulk_modulus = 0.0\ndensity = 1.0",
            "full",
            "materials.m.bulk_modulus",
        ),
        (
            "model = \"mooney-rivlin\"\nc10 = 1e5\nc01 = 1e5\nbulk_modulus = 1e9\nyoungs_modulus = 1e6\ndensity = 1.0",
            "full",
            "materials.m.youngs_modulus",
        ),
        ("model = \"svk\"\nyoungs_modulus = 1e9\npoisson_ratio = 0.3\ndensity = 1.0", "sri", "body.integration"),
        (
            "model = \"neo-hookean\"\nshear_modulus = 1e6\nbulk_modulus = 1e9\ndensity = 1.0",
            "poisson_split",
            "body.integration",
        ),
    ];
    for (material, integration, key) in cases {
        let err = scene::load_str(&scene(material, integration), "h.toml").and_then(|p| solve(&p).map(|_| p));
        let message = err.expect_err(key).to_string();
        assert!(message.contains(key), "{key}: {message}");
    }
}

/// The paper's study (Fig. 3), the fast subset run in CI: 16 BE24 elements, connection type 2, C0, 4 equal
/// layers, μ = 9e5, κ = 4.5e8 (κ/μ = 500), self-weight. Reference: the plane-strain elastica of [`reference`]
/// (0.393 m; why plane strain: see there). Measured (the full table, `study_table`, is in the README):
/// - `fbar` with more than two layers converges to the reference: 3 layers +2.5%, 4 layers −0.1%, 8 layers
///   −2.5% (the remaining difference: shear, extensibility, the 16-element mesh) — asserted within 3%;
/// - `full`, the standard element, locks volumetrically: −87% with 4 layers (−70% with 8) — asserted > 50%;
/// - `sri` with the specified point set (volumetric energy at the 3 stations of the full rule per layer) locks
///   partially: −31% with 4 layers, converging in the layer count to −33%, because 3 volumetric constraints
///   per element and layer along the beam over-constrain the layer-wise thickness stretch (F-bar has one) —
///   asserted between 10% and 60% too stiff, so the finding stays visible. The paper's "SRI converges" is not
///   reproduced with this point set.
#[test]
fn paper_cantilever_locking_and_remedies() {
    let (mu, kappa) = (9.0e5, 4.5e8);
    let r = reference(mu, kappa);
    assert!((r - 0.39317).abs() < 1e-4, "elastica reference {r}");
    let fbar = cantilever_tip(Integration::Fbar, 4, 16, mu, kappa);
    assert!((fbar / r - 1.0).abs() < 0.03, "fbar L4: {fbar} vs {r}");
    let full = cantilever_tip(Integration::Full, 4, 16, mu, kappa);
    assert!(full < 0.5 * r, "full L4 should lock: {full} vs {r}");
    let sri = cantilever_tip(Integration::Sri, 4, 16, mu, kappa);
    assert!(sri < 0.9 * r && sri > 0.4 * r, "sri L4: {sri} vs {r}");
}

/// Volumetric locking as κ/μ grows (10, 100, 1000, 10 000; μ = 9e5, 4 layers, 16 elements): the error of
/// `full` grows monotonically (measured −12%, −60%, −93%, −98%), `fbar` stays within 1% of the plane-strain
/// elastica (measured +0.5%, −0.1%, −0.1%, −0.1%); `sri` degrades with κ/μ (−0.9%, −13%, −42%, −78%). Slow
/// (12 solves): `--ignored`.
#[test]
#[ignore]
fn volumetric_locking_grows_with_bulk_to_shear_ratio() {
    let mu = 9.0e5;
    let mut last_full_error = 0.0;
    for ratio in [10.0, 100.0, 1000.0, 10000.0] {
        let kappa = ratio * mu;
        let r = reference(mu, kappa);
        let full_error = 1.0 - cantilever_tip(Integration::Full, 4, 16, mu, kappa) / r;
        assert!(full_error > last_full_error, "κ/μ = {ratio}: full error {full_error} did not grow");
        last_full_error = full_error;
        let fbar = cantilever_tip(Integration::Fbar, 4, 16, mu, kappa);
        assert!((fbar / r - 1.0).abs() < 0.01, "κ/μ = {ratio}: fbar {fbar} vs {r}");
    }
    assert!(last_full_error > 0.9);
}

/// A nearly incompressible bar (κ/μ = 1e3) in tension through the Problem API: beam2d (plane strain) and beam3d,
/// pinned at the axis of x = 0, the axis of x = L held laterally (beam3d: and a point of the x = 0 section held
/// in z against the rotation about x), 4 elements, an axial force P at x = L on the axis. The state is
/// homogeneous uniaxial tension (plane strain for beam2d), so the tip displacement is (λ − 1) L with P11(λ) A = P
/// from [`Law::uniaxial`] (λ by bisection) — to 1e-6 for `full`, `reduced` (beam2d; BE24's reduced rule has
/// hourglass modes: the solve fails, asserted) and `sri`; two laws, 1 and 3 layers.
#[test]
fn nearly_incompressible_bar_in_tension_through_the_problem_api() {
    use laminate_ancf::Axis;
    let (l, w, h) = (1.0, 0.1, 0.1);
    for (element, plane_strain) in [("beam2d", true), ("beam3d", false)] {
        for (material, law) in [
            (Material::neo_hookean("nh", 2.0e6, 2.0e9, 1000.0), Law { c10: 1.0e6, c01: 0.0, kappa: 2.0e9 }),
            (Material::mooney_rivlin("mr", 0.6e6, 0.4e6, 2.0e9, 1000.0), Law { c10: 0.6e6, c01: 0.4e6, kappa: 2.0e9 }),
        ] {
            let force = 0.5 * 2.0e6 * w * h; // P/A = μ/2: λ ≈ 1.2
            // λ with P11(λ) A = P.
            let (mut lo, mut hi) = (1.0, 2.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if law.uniaxial(mid, plane_strain).1 * w * h < force {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let want = (0.5 * (lo + hi) - 1.0) * l;
            for integration in [Integration::Full, Integration::Reduced, Integration::Sri] {
                for layers in [1, 3] {
                    let mut p = if plane_strain { Problem::beam2d(l, w, 4) } else { Problem::beam3d(l, w, 4) };
                    p = p.integration(integration);
                    for _ in 0..layers {
                        p = p.layer(h / layers as f64, material.clone());
                    }
                    let (origin, end, f): (Vec<f64>, Vec<f64>, Vec<f64>) = if plane_strain {
                        (vec![0.0, 0.0], vec![l, 0.0], vec![force, 0.0])
                    } else {
                        (vec![0.0, 0.0, 0.0], vec![l, 0.0, 0.0], vec![force, 0.0, 0.0])
                    };
                    p = p.pin_point(origin, &[]);
                    p = if plane_strain {
                        p.pin_point(end.clone(), &[Axis::Y])
                    } else {
                        p.pin_point(end.clone(), &[Axis::Y, Axis::Z]).pin_point([0.0, 0.5 * h, 0.0], &[Axis::Z])
                    };
                    let p = p.point_load(end.clone(), f).probe("tip", end).load_steps(4);
                    let label = format!("{element} {} {integration} L{layers}", material.name);
                    if !plane_strain && integration == Integration::Reduced {
                        // BE24's 2 × 1 × 1 rule has zero-energy (hourglass) modes that the point supports of
                        // this bar do not hold: the solve fails (a singular tangent, a first Newton correction
                        // many times the model's size — "not fully supported" —, Newton stalling in the
                        // near-singular directions, or an hourglass folding an element inside out, caught by the
                        // det F check of every accepted state), and says so.
                        // Or, where Newton's residual reaches the round-off floor, the run returns flagged: the
                        // diagnostics count the zero-energy modes and the notices call the result unreliable.
                        match solve(&p) {
                            Err(e) => {
                                let err = e.to_string();
                                assert!(
                                    err.contains("singular")
                                        || err.contains("did not converge")
                                        || err.contains("inside out")
                                        || err.contains("not fully supported"),
                                    "{label}: {err}"
                                );
                            }
                            Ok(s) => {
                                let zero = s.diagnostics().zero_energy_modes.as_ref().map_or(0, |z| z.count);
                                assert!(zero > 0, "{label}: {:?}", s.diagnostics());
                                assert!(
                                    s.notices().iter().any(|n| n.contains("UNRELIABLE")),
                                    "{label}: {:?}",
                                    s.notices()
                                );
                            }
                        }
                        continue;
                    }
                    let s = solve(&p).unwrap_or_else(|e| panic!("{label}: {e}"));
                    let u = s.probe("tip").expect("tip").displacement[0];
                    assert!((u - want).abs() < 1e-6 * want, "{label}: u = {u} vs {want}");
                }
            }
        }
    }
}

/// The beam2d C0 column kernel (connection type 1, C0: one kernel per column on the column's coordinates) with
/// hyperelastic layers equals the same body of separate layer elements tied C0 (the same kinematics), to 1e-8
/// relative in the tip deflection, for Neo-Hookean layers on `full`, `sri` and `fbar`.
#[test]
fn beam2d_c0_column_with_hyperelastic_layers_equals_separate_layers() {
    use laminate_ancf::LayerElements;
    let soft = Material::neo_hookean("soft", 1.0e6, 1.0e8, 1000.0);
    let stiff = Material::neo_hookean("stiff", 5.0e6, 2.0e8, 1000.0);
    for integration in [Integration::Full, Integration::Sri, Integration::Fbar] {
        let tip = |layer_elements: LayerElements| {
            let p = Problem::beam2d(1.0, 0.1, 6)
                .continuity(Continuity::C0)
                .layer_elements(layer_elements)
                .integration(integration)
                .layer(0.03, stiff.clone())
                .layer(0.04, soft.clone())
                .layer(0.03, stiff.clone())
                .clamp(Boundary::XStart)
                .point_load([1.0, 0.0], [0.0, -20.0])
                .probe("tip", [1.0, 0.0])
                .load_steps(2);
            let s = solve(&p).unwrap_or_else(|e| panic!("{integration}: {e}"));
            (s.probe("tip").expect("tip").displacement[1], s.report().kernel_name.clone())
        };
        let (column, name) = tip(LayerElements::Combined);
        assert!(name.ends_with("c0r1"), "{name}");
        let (separate, _) = tip(LayerElements::Separate);
        assert!((column - separate).abs() < 1e-8 * separate.abs(), "{integration}: {column} vs {separate}");
    }
}

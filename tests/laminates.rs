//! Laminates (issue #3): layers as ordinary Beam2D12 elements tied by linear constraint rows that are eliminated
//! before the solve. Each test states its reference, source and tolerance.

mod common;

use common::{
    DEFAULT, Route, SEPARATE_C0, SEPARATE_C1, TYPE1_C0, TYPE2_C0, TYPE2_C1, clt_abd, clt_narrow_beam, clt_q, clt_qbar,
    ply_beam_moduli, rel, transformed_section_ei,
};
use laminate_ancf::report::Report;
use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, eliminate};
use laminate_ancf::runtime::element::Beam2d12;
use laminate_ancf::runtime::kernel::{self, ElementKind, Geometry, Integration, KernelChoice, KernelKey, MaterialKind};
use laminate_ancf::runtime::model::{
    Body, Connection, Continuity, Derivative, Laminate, Layer, Layout as Beam2dLayout, Support, SupportLayers,
};
use laminate_ancf::{Boundary, Error, LayerElements, Material, Problem, run_scene, scene, solve_named};

/// A laminated cantilever: clamped at x = 0, a point force at (L, 0), probe "tip" at (L, 0).
#[derive(Clone)]
struct Lam {
    length: f64,
    width: f64,
    elements: usize,
    /// (thickness, material, angle in degrees), bottom to top.
    layers: Vec<(f64, Material, f64)>,
    route: Route,
    force: [f64; 2],
    steps: usize,
    /// `body.integration` (`None`: the default, `poisson_split`).
    integration: Option<Integration>,
}

impl Lam {
    fn new(length: f64, width: f64, elements: usize, layers: &[(f64, &Material, f64)]) -> Self {
        Lam {
            length,
            width,
            elements,
            layers: layers.iter().map(|&(h, m, a)| (h, m.clone(), a)).collect(),
            route: DEFAULT,
            force: [0.0, 0.0],
            steps: 1,
            integration: None,
        }
    }

    /// This laminate on the plain continuum rule `full`.
    fn full(&self) -> Self {
        Lam { integration: Some(Integration::Full), ..self.clone() }
    }

    fn with(&self, route: Route) -> Self {
        Lam { route, ..self.clone() }
    }

    fn elements(&self, n: usize) -> Self {
        Lam { elements: n, ..self.clone() }
    }

    fn problem(&self) -> Problem {
        let mut problem = self.route.apply(Problem::beam2d(self.length, self.width, self.elements));
        for (h, m, a) in &self.layers {
            problem = problem.ply(*h, m.clone(), *a);
        }
        if let Some(integration) = self.integration {
            problem = problem.integration(integration);
        }
        problem
            .clamp(Boundary::XStart)
            .point_load([self.length, 0.0], self.force)
            .probe("tip", [self.length, 0.0])
            .load_steps(self.steps)
            .tolerance(1e-12)
    }

    fn run(&self) -> Report {
        let problem = self.problem();
        solve_named(&problem, "laminate.toml").unwrap_or_else(|e| panic!("{e}\n{problem:#?}")).into_report()
    }

    fn tip(&self) -> [f64; 2] {
        let r = self.run();
        [r.probes[0].displacement[0], r.probes[0].displacement[1]]
    }
}

/// Layers as (thickness, material, angle in degrees), bottom to top.
type Stack<'a> = Vec<(f64, &'a Material, f64)>;

fn iso(name: &str, e: f64, nu: f64, rho: f64) -> Material {
    Material::svk(name, e, nu, rho)
}

fn ortho(name: &str, e: [f64; 3], nu: [f64; 3], g: [f64; 3]) -> Material {
    Material::orthotropic(name, e, nu, g, 1600.0)
}

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/laminate_type2_c0.toml");

/// L identical layers (same material) are the single-layer body: type 1 + C1 with explicit layer elements vs the
/// one-layer scene. Reference: the one-layer run (ARCHITECTURE.md §7.2: C1 ties leave exactly one layer's coordinates,
/// and the full Gauss rule integrates each layer's slab exactly, so the sum over layers is the one-layer integral).
/// Tolerance 1e-9 relative in the tip displacement, a moderately nonlinear load (δ/L ≈ 5%). DOF counts exact: C1 =
/// 6(N+1) − 6 (the single layer's), C0 = (6 + 2(L−1))(N+1) − (6 + 2(L−1)). On `full`: the identity is kinematic,
/// while the Poisson split (the default) samples each separate layer element's Poisson part on its own centre
/// line, so with ν ≠ 0 C1-tied separate layers lock partly (tests/beam2d_poisson.rs).
#[test]
fn identical_layers_equal_the_single_layer() {
    let (l, h, w, n) = (1.0, 0.02, 0.02, 8);
    let steel = iso("steel", 2.0e11, 0.3, 7800.0);
    let i = w * h * h * h / 12.0;
    let p = 0.15 * 2.0e11 * i / (l * l);
    let mut one = Lam::new(l, w, n, &[(h, &steel, 0.0)]).full();
    one.force = [0.0, -p];
    one.steps = 2;
    let single = one.run();
    let tip1 = single.probes[0].displacement.clone();
    assert_eq!(single.dofs, 6 * (n + 1) - 6);
    println!("single layer: tip {tip1:?}, dofs {}", single.dofs);
    for layers in [2usize, 3, 4] {
        let stack: Stack<'_> = (0..layers).map(|_| (h / layers as f64, &steel, 0.0)).collect();
        let mut lam = Lam::new(l, w, n, &stack).with(SEPARATE_C1).full();
        lam.force = one.force;
        lam.steps = 2;
        let r = lam.run();
        let tip = &r.probes[0].displacement;
        let err = rel(tip[1], tip1[1]).max(rel(tip[0], tip1[0]));
        println!(
            "L = {layers}, type1 C1 separate: tip {tip:?}, rel. error {err:.2e}, dofs {}, rows {}, redundant {}",
            r.dofs, r.constraints.rows, r.constraints.redundant
        );
        assert!(err < 1e-9, "L = {layers}: {tip:?} vs {tip1:?} ({err:.2e})");
        assert_eq!(r.dofs, single.dofs, "C1 keeps one layer's DOFs");
        assert_eq!(r.raw_coordinates, 12 * layers * n);
        assert_eq!(r.constraints.redundant, 0);
        // C0: each extra layer keeps its own r_y at every node (2 per extra layer per node).
        let c0 = Lam::new(l, w, n, &stack).with(TYPE1_C0);
        let mut c0 = c0;
        c0.force = one.force;
        c0.steps = 2;
        let r0 = c0.run();
        let per_node = 6 + 2 * (layers - 1);
        println!("L = {layers}, type1 C0: dofs {} = {per_node}·{} − {per_node}", r0.dofs, n + 1);
        assert_eq!(r0.dofs, per_node * (n + 1) - per_node);
    }
}

/// Type 1 + C1 with explicit layer elements == the multi-layer material element (one element per column
/// integrating each layer's slab with its own material). Reference: the multi-layer element run (ARCHITECTURE.md §7:
/// the two are the same kinematics). Three different isotropic layers (ν ≠ 0), asymmetric, large deflection (δ/L ≈ 8%).
/// Tolerance 1e-9 relative (round-off of the converged states). On `full`: with the Poisson split the combined
/// element samples every layer's Poisson part on y = 0 and separate layers each on their own centre line, which
/// legitimately differ (tests/beam2d_poisson.rs).
#[test]
fn explicit_layer_elements_equal_the_multi_layer_element() {
    let (a, b, c) = (iso("a", 7.0e10, 0.33, 2700.0), iso("b", 2.1e11, 0.3, 7800.0), iso("c", 3.0e9, 0.4, 1200.0));
    let base = Lam::new(1.0, 0.03, 6, &[(0.004, &a, 0.0), (0.01, &c, 0.0), (0.003, &b, 0.0)]).full();
    let mut combined = base.with(common::COMBINED);
    combined.force = [0.0, -300.0];
    combined.steps = 4;
    let mut separate = combined.with(SEPARATE_C1);
    separate.force = combined.force;
    separate.steps = 4;
    let (rc, rs) = (combined.run(), separate.run());
    let (tc, ts) = (&rc.probes[0].displacement, &rs.probes[0].displacement);
    let err = rel(ts[1], tc[1]).max(rel(ts[0], tc[0]));
    println!(
        "combined {tc:?} ({} dofs, kernel {}), separate {ts:?} ({} dofs, {} rows, kernel {}): rel. diff {err:.2e}",
        rc.dofs, rc.kernel_name, rs.dofs, rs.constraints.rows, rs.kernel_name
    );
    assert!(tc[1] < -0.05, "large deflection expected: {tc:?}");
    assert!(err < 1e-9, "{err:.2e}");
    assert_eq!(rc.dofs, rs.dofs);
}

/// Type 1 + C0 on the column's own coordinates (one C0 column kernel per column, no tie rows) == the same body
/// from separate layer elements tied by constraint rows and eliminated. Reference: the separate-layer run (design
/// §4: the column coordinates are an independent set of the tied layer coordinates, so both are the same
/// kinematics). Large deflection (δ/L ≈ 5–10%), ν ≠ 0, layups whose reference layer (holding y = 0) is ⌊L/2⌋
/// (generated column kernels of the default catalogue) and one where it is not (generic column, with a notice).
/// Tolerance 1e-9 relative (round-off of the converged states); DOF counts equal.
#[test]
fn c0_column_equals_separate_layer_elements() {
    let (a, b, c) = (iso("a", 7.0e10, 0.33, 2700.0), iso("b", 2.1e11, 0.3, 7800.0), iso("c", 3.0e9, 0.4, 1200.0));
    let ply = ortho("ply", [181e9, 10.3e9, 10.3e9], [0.28, 0.28, 0.4], [7.17e9, 7.17e9, 3.68e9]);
    let cases: [(&str, Stack<'_>, f64, &str); 5] = [
        ("2 iso", vec![(0.006, &a, 0.0), (0.006, &b, 0.0)], -400.0, "generated"),
        ("3 iso", vec![(0.004, &a, 0.0), (0.01, &c, 0.0), (0.003, &b, 0.0)], -200.0, "generated"),
        ("4 iso", vec![(0.003, &b, 0.0), (0.004, &c, 0.0), (0.004, &c, 0.0), (0.003, &a, 0.0)], -200.0, "generated"),
        ("3 iso, y = 0 in layer 0", vec![(0.012, &b, 0.0), (0.002, &c, 0.0), (0.003, &a, 0.0)], -600.0, "generic"),
        ("[0/90] ply", vec![(0.004, &ply, 0.0), (0.004, &ply, 90.0)], -80.0, "generated"),
    ];
    for (name, layers, force, expected_kernel) in cases {
        let mut column = Lam::new(1.0, 0.03, 6, &layers).with(TYPE1_C0);
        column.force = [0.0, force];
        column.steps = 4;
        let mut separate = column.with(SEPARATE_C0);
        separate.force = column.force;
        separate.steps = 4;
        let (rc, rs) = (column.run(), separate.run());
        let (tc, ts) = (&rc.probes[0].displacement, &rs.probes[0].displacement);
        let err = rel(tc[1], ts[1]).max(rel(tc[0], ts[0]));
        println!(
            "{name}: column {tc:?} ({} dofs, {} rows, {} {}), separate {ts:?} ({} dofs, {} rows): rel. diff {err:.2e}",
            rc.dofs,
            rc.constraints.rows,
            rc.kernel.name(),
            rc.kernel_name,
            rs.dofs,
            rs.constraints.rows
        );
        assert!(tc[1] < -0.04, "{name}: large deflection expected: {tc:?}");
        assert!(err < 1e-9, "{name}: {err:.2e}");
        assert_eq!(rc.dofs, rs.dofs, "{name}");
        assert_eq!(rc.kernel.name(), expected_kernel, "{name}: {}", rc.kernel_name);
        if expected_kernel == "generic" {
            assert!(rc.notices.iter().any(|n| n.contains("reference layer")), "{name}: {:?}", rc.notices);
        }
    }
}

/// Bi-material cantilever (aluminium under steel, ν = 0) vs transformed-section beam theory (Gere & Timoshenko,
/// *Mechanics of Materials*, §6.2: E I about the neutral axis) with the Timoshenko shear term (κ = 5/6 on Σ G_k A_k,
/// an estimate: it is 0.01% of the deflection here). Slender (L/h = 100), small load (δ/L ≈ 1e-4), C1, both
/// routes. Tolerance 0.5% at 32 elements, and the error must fall with refinement (16 → 32 → 64). ν = 0 because a
/// Beam2D12 element's thickness strain is constant through the thickness, so with ν ≠ 0 it bends with E/(1 − ν²)
/// instead of E (Poisson locking).
///
/// Observed: with the neutral axis off the element's reference line the error falls only as O(1/N) (≈ 0.6%, 0.27%,
/// 0.13% at 16, 32, 64 elements), against O(1/N²) for a homogeneous section (0.09%, 0.02%, 0.001%): the axial strain
/// at the reference line then has to follow the linearly varying moment, and the element's ∂r_y/∂x is constant
/// per element.
#[test]
fn bimaterial_beam_matches_transformed_section() {
    let (l, w): (f64, f64) = (1.0, 0.01);
    let (h1, e1, h2, e2) = (0.006, 7.0e10, 0.004, 2.1e11);
    let (ei, ybar) = transformed_section_ei(&[(h1, e1), (h2, e2)], w);
    let p = 3.0 * ei * 1e-4 / l.powi(3);
    let kga = 5.0 / 6.0 * (0.5 * e1 * h1 + 0.5 * e2 * h2) * w;
    let reference = p * l.powi(3) / (3.0 * ei) + p * l / kga;
    let (alu, steel) = (iso("alu", e1, 0.0, 2700.0), iso("steel", e2, 0.0, 7800.0));
    let base = Lam::new(l, w, 32, &[(h1, &alu, 0.0), (h2, &steel, 0.0)]);
    println!("transformed section: EI = {ei:.6e} N m², neutral axis {ybar:.6e} m above the bottom face");
    for (body, route) in [("", DEFAULT), ("type1 C1 separate", SEPARATE_C1)] {
        let mut errors = Vec::new();
        for n in [16, 32, 64] {
            let mut lam = base.with(route).elements(n);
            lam.force = [0.0, -p];
            let tip = lam.tip();
            let err = rel(-tip[1], reference);
            println!("route {body:?}, {n} elements: tip {:.6e}, reference {reference:.6e}, error {err:.3e}", -tip[1]);
            errors.push(err);
        }
        assert!(errors[1] < 5e-3, "{body}: error {:.3e} at 32 elements", errors[1]);
        assert!(errors[2] < errors[1] && errors[1] < errors[0], "{body}: {errors:?}");
    }
}

/// Bending stiffness of a cantilever run: E I = P L³ / (3 (δ − δ_shear)).
fn measured_ei(lam: &Lam, p: f64, kga: f64) -> f64 {
    let mut lam = lam.clone();
    lam.force = [0.0, -p];
    let delta = -lam.tip()[1];
    p * lam.length.powi(3) / (3.0 * (delta - p * lam.length / kga))
}

/// Orthotropic [0/90/0] and [45/−45/−45/45] beams vs classical laminate theory.
///
/// Which CLT stiffness is the oracle: the planar beam stacks its plies along y and turns fibres about y, and every
/// ply is in plane stress σ_zz = τ_xz = τ_yz = 0 (`plane = "stress"`, z the width). A ply then carries σ_xx with its
/// off-axis modulus E_x(θ) = 1/S̄11 = 1/(Q̄⁻¹)11 (Jones eq. 2.97) independently of its neighbours, so the beam's
/// bending stiffness is Σ_k E_x(θ_k) I_k (I_k of ply k about the mid-plane, symmetric layups). The CLT plate
/// quantities assume instead that all plies share one strain field in the x–z plane (ε_zz, γ_xz continuous):
/// the wide-plate D11·b (cylindrical bending, ε_zz = 0: plane strain across the width) and the narrow-beam b/d11
/// (M_z = M_xz = 0, Reddy §4.2) both include the lateral Poisson/shear coupling between plies, which the planar
/// model cannot have; they are printed for comparison ([0/90/0]: within ~0.1%; ±45: several times larger).
///
/// The element: a Beam2D12 element's ε_yy is constant through the thickness, so with `full` the thickness strain
/// is held in bending and a ply bends with C11 = 1/(S_xx − S_xy²/S_yy) rather than E_x (Poisson locking, the
/// planar analogue of the plane strain assumption in y); the Poisson split (the default, ARCHITECTURE.md §9.3)
/// bends each ply with D0_11 = 1/S_xx = E_x. So the default model is asserted against Σ E_x I_k for both ν sets,
/// and `full` against Σ E_x I_k with ν13 = ν23 = 0 (where the two coincide) and against Σ C11 I_k with the carbon
/// ply's ν13 = 0.28, ν23 = 0.4 (the locking, kept visible); separate C1 layer elements equal the combined element
/// on `full` (the kinematic identity). L/h = 100, δ/L ≈ 1e-4, 32 elements; shear term estimated with
/// κ = 5/6 on Σ G_xy,k A_k (≤ 0.3% of δ). Tolerance 1%.
#[test]
fn orthotropic_laminates_match_classical_laminate_theory() {
    let (l, w) = (1.0, 0.01);
    let e = [181e9, 10.3e9, 10.3e9];
    let g = [7.17e9, 7.17e9, 3.68e9];
    for (name, angles) in [("[0/90/0]", vec![0.0, 90.0, 0.0]), ("[45/-45/-45/45]", vec![45.0, -45.0, -45.0, 45.0])] {
        for nu in [[0.28, 0.0, 0.0], [0.28, 0.28, 0.4]] {
            let h = 0.01 / angles.len() as f64;
            let total = h * angles.len() as f64;
            let q = clt_q(e[0], e[1], nu[0], g[0]);
            let plies: Vec<(f64, [[f64; 3]; 3])> = angles.iter().map(|&a| (h, clt_qbar(&q, a))).collect();
            let (a_m, b_m, d_m) = clt_abd(&plies);
            let wide = d_m[0][0] * w;
            let narrow = clt_narrow_beam(&a_m, &b_m, &d_m) * w;
            let (mut ply_sum, mut locked_sum, mut gh) = (0.0, 0.0, 0.0);
            let mut z0 = -0.5 * total;
            for &a in &angles {
                let z1 = z0 + h;
                let i_k = w * (z1.powi(3) - z0.powi(3)) / 3.0;
                let (ex, c11) = ply_beam_moduli(e, nu, g, a);
                // E_x from CLT: 1/(Q̄⁻¹)11
                let qb = nalgebra::Matrix3::from_fn(|i, j| clt_qbar(&q, a)[i][j]);
                let ex_clt = 1.0 / qb.try_inverse().expect("Q̄ invertible")[(0, 0)];
                assert!(rel(ex_clt, ex) < 1e-12, "E_x({a}) {ex_clt} vs {ex}");
                ply_sum += ex * i_k;
                locked_sum += c11 * i_k;
                let (s, c) = a.to_radians().sin_cos();
                gh += h / (c * c / g[1] + s * s / g[2]); // G_xy of the ply: 1/G = cos²/G13 + sin²/G23
                z0 = z1;
            }
            let kga = 5.0 / 6.0 * gh * w;
            let ply = ortho("ply", e, nu, g);
            let plies: Stack<'_> = angles.iter().map(|&a| (h, &ply, a)).collect();
            let base = Lam::new(l, w, 32, &plies);
            let p = 3.0 * ply_sum * 1e-4 / l.powi(3);
            let model = measured_ei(&base, p, kga);
            let full = measured_ei(&base.full(), p, kga);
            let full_sep = measured_ei(&base.with(SEPARATE_C1).full(), p, kga);
            let full_oracle = if nu[1] == 0.0 && nu[2] == 0.0 { ply_sum } else { locked_sum };
            println!(
                "{name} nu = {nu:?}: model EI = {model:.6e} (full {full:.6e}, separate layers {full_sep:.6e}); \
                 Σ E_x I = {ply_sum:.6e} (model {:+.3}%, full {:+.3}%), Σ C11 I = {locked_sum:.6e} (full {:+.3}%), \
                 narrow-beam CLT b/d11 = {narrow:.6e} ({:+.3}%), wide-plate D11 b = {wide:.6e} ({:+.3}%)",
                100.0 * (model / ply_sum - 1.0),
                100.0 * (full / ply_sum - 1.0),
                100.0 * (full / locked_sum - 1.0),
                100.0 * (model / narrow - 1.0),
                100.0 * (model / wide - 1.0)
            );
            assert!(rel(model, ply_sum) < 1e-2, "{name} {nu:?}: {model:.6e} vs {ply_sum:.6e}");
            assert!(rel(full, full_oracle) < 1e-2, "{name} {nu:?} full: {full:.6e} vs {full_oracle:.6e}");
            assert!(rel(full_sep, full) < 1e-8, "{name}: separate {full_sep:.6e} vs combined {full:.6e}");
        }
    }
}

/// A sandwich (stiff faces, soft thick core) where zig-zag kinematics matter.
fn sandwich() -> Lam {
    let (face, core) = (iso("face", 7.0e10, 0.0, 2700.0), iso("core", 7.0e7, 0.0, 100.0));
    let mut lam = Lam::new(0.3, 0.02, 2, &[(0.002, &face, 0.0), (0.016, &core, 0.0), (0.002, &face, 0.0)]);
    lam.force = [0.0, -5.0];
    lam
}

/// Connection type 1 vs type 2, both C0, on a sandwich cantilever (faces 1000× stiffer than the core, L/H = 15).
/// Reference: each other (ARCHITECTURE.md §7.3: the two are not kinematically equivalent: type 1 joins columns only at
/// the reference surface and by r_y, type 2 shares every layer's nodes), so on a coarse mesh their static stiffness
/// differs visibly (> 1% at 2 elements), and the difference falls as the mesh is refined (both converge to the same
/// zig-zag continuum): monotonically over 2…32 elements, to < 1/10 of the coarse difference.
#[test]
fn type1_and_type2_differ_on_coarse_meshes_and_converge() {
    let base = sandwich();
    let mut diffs = Vec::new();
    for n in [2, 4, 8, 16, 32] {
        let t1 = base.elements(n).with(TYPE1_C0).tip()[1];
        let t2 = base.elements(n).with(TYPE2_C0).tip()[1];
        let d = rel(t1, t2);
        println!("{n:2} elements: type 1 tip {t1:.6e}, type 2 tip {t2:.6e}, rel. difference {d:.3e}");
        diffs.push(d);
    }
    assert!(diffs[0] > 1e-2, "coarse meshes should differ visibly: {diffs:?}");
    for pair in diffs.windows(2) {
        assert!(pair[1] < pair[0], "difference does not fall: {diffs:?}");
    }
    assert!(diffs[4] < diffs[0] / 10.0, "{diffs:?}");
}

/// Type 2 with the naive boundary ties (every layer's node held at the clamp, the scene default): the rows the
/// ties already imply are redundant — 4(L−1) for C1, 2(L−1) for C0 — reported, dropped, and the model solves with
/// the same answer as the careful set (only the reference layer held). Tolerance 1e-9 relative between the two.
#[test]
fn type2_naive_supports_report_redundant_rows_and_solve() {
    let base = sandwich().elements(4);
    for (continuity, expect) in [(Continuity::C0, 4), (Continuity::C1, 8)] {
        let naive = base.with(Route::new(Connection::Type2, continuity, LayerElements::Auto));
        let careful = naive.with(naive.route.layer_supports(SupportLayers::Reference));
        let (rn, rc) = (naive.run(), careful.run());
        println!(
            "type 2 {continuity:?}: naive rows {} redundant {} dofs {}; careful rows {} redundant {} dofs {}; notices {:?}",
            rn.constraints.rows,
            rn.constraints.redundant,
            rn.dofs,
            rc.constraints.rows,
            rc.constraints.redundant,
            rc.dofs,
            rn.notices
        );
        assert_eq!(rn.constraints.redundant, expect);
        assert_eq!(rc.constraints.redundant, 0);
        assert_eq!(rn.dofs, rc.dofs);
        assert!(rn.notices.iter().any(|n| n.contains("redundant")), "{:?}", rn.notices);
        let (tn, tc) = (rn.probes[0].displacement[1], rc.probes[0].displacement[1]);
        assert!(rel(tn, tc) < 1e-9, "{tn} vs {tc}");
    }
}

/// A planar beam mesh built through the library (for the cases a scene cannot express): the sandwich, 4 elements.
fn library_mesh(layout: Beam2dLayout, support_layers: SupportLayers) -> Body<Beam2d12> {
    library_mesh_n(layout, support_layers, 4)
}

/// The sandwich of [`library_mesh`] with `elements` elements.
fn library_mesh_n(layout: Beam2dLayout, support_layers: SupportLayers, elements: usize) -> Body<Beam2d12> {
    let layers: Vec<Layer> = [(0.002, 7.0e10), (0.016, 7.0e7), (0.002, 7.0e10)]
        .iter()
        .map(|&(h, e)| Layer::isotropic(h, 0.0, e / 2.0, 1000.0))
        .collect();
    let body = Laminate { support_layers, ..Laminate::new(0.3, 0.02, [elements, 1], layers, layout) };
    let key = KernelKey {
        element: ElementKind::Beam2D12,
        material: MaterialKind::SvkIsotropic,
        integration: Integration::Full,
        layers: body.kernel_layers(),
        geometry: Geometry::Prismatic,
        column: None,
    };
    let (kernel, _) = kernel::select(key, KernelChoice::Generic).expect("generic kernel");
    Body::new(body, kernel).expect("valid body")
}

/// A truly conflicting tie set fails with Error::ConflictingConstraints naming the row: the clamp holds every
/// layer at x = 0, and a second support prescribes layer 2's node there 1 mm higher — the ties cannot hold both.
/// Also the most naive clamp (every nodal coordinate of every layer) is shown to over-constrain: its r_x rows turn
/// the r_x ties at the support into equations on the next node's r_y, removing 2(L−1) more DOFs than the careful
/// set for C0 and 2 for C1 (consistent, so no error — a silently stiffer model; hence not the scene default).
#[test]
fn conflicting_supports_fail_with_the_row_named() {
    for continuity in [Continuity::C0, Continuity::C1] {
        let layout = Beam2dLayout::Layers { connection: Connection::Type2, continuity };
        let mut mesh = library_mesh(layout, SupportLayers::EveryLayer);
        mesh.support_node(0, Support::Clamped, "supports[0] (clamped at x=0)");
        mesh.prescribe_layer(2, 0, Derivative::Value, &[0.0, 1e-3], "supports[1] (displaced)");
        let c = &mesh.model.constraints;
        match eliminate(mesh.model.n_coords, c, DEFAULT_TOLERANCE) {
            Err(Error::ConflictingConstraints { row, residual }) => {
                println!("{continuity:?}: conflicting row `{row}`, residual {residual:.3e}");
                assert_eq!(row, "supports[1] (displaced): layer 2, node 0, r.y");
            }
            other => panic!("expected a conflict, got {:?}", other.map(|r| r.n_reduced())),
        }
        let dofs = |support_layers| {
            let mut m = library_mesh(layout, support_layers);
            m.support_node(0, Support::Clamped, "clamp");
            let red = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
            (red.n_reduced(), red.redundant(), red.rows())
        };
        let (careful, naive, every) =
            (dofs(SupportLayers::Reference), dofs(SupportLayers::EveryLayer), dofs(SupportLayers::EveryCoordinate));
        println!(
            "{continuity:?} (dofs, redundant, rows): careful {careful:?}, naive {naive:?}, every coordinate {every:?}"
        );
        assert_eq!(careful.0, naive.0);
        // C0: each interface's r_x tie becomes an equation on the next node's two r_y vectors: 2(L−1) = 4 extra
        // rows. C1: the r_y ties make the next node's r_y one vector, so all interfaces give the same 2 rows.
        let extra = if continuity == Continuity::C0 { 2 * 2 } else { 2 };
        assert_eq!(every.0, careful.0 - extra, "the every-coordinate clamp over-constrains");
    }
}

/// DOF / row / redundant counts of a 3-layer, 4-element clamped beam in each (connection, continuity), separate
/// layer elements (and the C0 column), default supports. Reference: ARCHITECTURE.md §7.6 counting: raw type 1 = 12·L·N,
/// type 2 = 6·L·(N+1), C0 column (6 + 2(L−1))(N+1); C1 leaves 6(N+1) − 6, C0 leaves 10(N+1) − 10.
#[test]
fn dof_and_row_counts_of_a_three_layer_beam() {
    let base = sandwich().elements(4);
    let cases = [
        ("type1", "C1", SEPARATE_C1, 144, 120, 0, 24),
        ("type1", "C0", SEPARATE_C0, 144, 104, 0, 40),
        // The C0 column on its own coordinates: 10 per node, only the clamp's 10 rows.
        ("type1", "C0 column", TYPE1_C0, 50, 10, 0, 40),
        ("type2", "C1", TYPE2_C1, 90, 74, 8, 24),
        ("type2", "C0", TYPE2_C0, 90, 54, 4, 40),
    ];
    for (connection, continuity, body, raw, rows, redundant, dofs) in cases {
        let r = base.with(body).run();
        println!(
            "{connection} {continuity}: raw {} rows {} redundant {} dofs {}",
            r.raw_coordinates, r.constraints.rows, r.constraints.redundant, r.dofs
        );
        assert_eq!(
            (r.raw_coordinates, r.constraints.rows, r.constraints.redundant, r.dofs),
            (raw, rows, redundant, dofs),
            "{connection} {continuity}"
        );
    }
    let combined = base.run();
    println!(
        "type1 C1 combined: raw {} rows {} dofs {}",
        combined.raw_coordinates, combined.constraints.rows, combined.dofs
    );
    assert_eq!((combined.raw_coordinates, combined.constraints.rows, combined.dofs), (30, 6, 24));
}

/// The example scene scenes/laminate_type2_c0.toml through the CLI: the JSON contract `constraints.rows`,
/// `constraints.redundant` and `dofs` with their exact values (3 layers, 8 elements, type 2, C0, naive clamp:
/// raw 6·3·9 = 162, ties 4·2·9 = 72, support 4·3 + 2 = 14 rows of which 2(L−1) = 4 redundant, dofs 10·9 − 10 = 80).
#[test]
fn example_scene_json_contract() {
    let dir = std::env::temp_dir().join(format!("ancf-laminates-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out_path = dir.join("out.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["run", "scenes/laminate_type2_c0.toml", "--json"])
        .arg(&out_path)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}; stderr:\n{stderr}", out.status.code());
    let text = std::fs::read_to_string(&out_path).expect("JSON written");
    let j: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    println!("{}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(j["converged"], true, "{j}");
    assert_eq!(j["raw_coordinates"], 162, "{j}");
    assert_eq!(j["constraints"]["rows"], 86, "{j}");
    assert_eq!(j["constraints"]["redundant"], 4, "{j}");
    assert_eq!(j["dofs"], 80, "{j}");
    assert_eq!(j["layers"], 3, "{j}");
    let tip = j["probes"]["tip"]["displacement"][1].as_f64().expect("tip uy");
    let top = j["probes"]["tip_top"]["displacement"][1].as_f64().expect("tip_top uy");
    assert!(tip < 0.0 && top < 0.0, "{j}");
    // the same scene through the library API gives the same report numbers
    let scene = scene::load_file(std::path::Path::new(EXAMPLE)).expect("scene");
    let report = run_scene(&scene, "laminate_type2_c0.toml").expect("solves");
    assert_eq!(report.to_json()["dofs"], j["dofs"]);
    assert!(rel(report.probes[0].displacement[1], tip) < 1e-12);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A rough check that the example scene is physically sensible: the sandwich tip deflection lies between
/// the face-only bending stiffness (core carries nothing) with core shear, and the rigid-core value.
/// Reference: sandwich beam theory (Allen 1969; Zenkert, *An Introduction to Sandwich Construction*, §4):
/// D = E_f t d² b / 2 (thin faces), S = G_c b d²/c; δ = P L³/(3D) + P L/S. Tolerance: within 5% (the faces'
/// own bending, the core's axial stiffness and the element's discretisation, a few percent, are left out).
#[test]
fn example_scene_is_close_to_sandwich_theory() {
    let scene = scene::load_file(std::path::Path::new(EXAMPLE)).expect("scene");
    let report = run_scene(&scene, "laminate_type2_c0.toml").expect("solves");
    let (l, b, t, c, p): (f64, f64, f64, f64, f64) = (0.5, 0.02, 0.002, 0.01, 20.0);
    let (ef, gc) = (181e9, 0.2e9 / 2.6);
    let d = t + c;
    let bending = ef * t * d * d * b / 2.0;
    let shear = gc * b * d * d / c;
    let reference = p * l.powi(3) / (3.0 * bending) + p * l / shear;
    let tip = -report.probes[0].displacement[1];
    println!(
        "sandwich: model {tip:.6e}, sandwich theory {reference:.6e} (bending {:.3e}, core shear {:.3e})",
        p * l.powi(3) / (3.0 * bending),
        p * l / shear
    );
    assert!(rel(tip, reference) < 0.05, "{tip} vs {reference}");
}

/// Elimination stays sparse and linear in size for every layout (issue #3 item 3): the rows of T = ∂e/∂q have a
/// bounded number of entries (≤ 8, independent of N) and nnz(T) grows linearly, on a sandwich whose layer ties have
/// coefficients h/2l ≫ 1 on fine meshes (the case where plain partial pivoting chained every node to the first).
/// Reference: counts at N = 100 vs N = 1000; nnz ratio within 10 ± 0.5.
#[test]
fn elimination_stays_sparse_for_every_layout() {
    for connection in [Connection::Type1, Connection::Type2] {
        for continuity in [Continuity::C0, Continuity::C1] {
            let layout = Beam2dLayout::Layers { connection, continuity };
            let mut nnz = Vec::new();
            for n in [100, 1000] {
                let mut m = library_mesh_n(layout, SupportLayers::EveryLayer, n);
                m.support_node(0, Support::Clamped, "clamp");
                let start = std::time::Instant::now();
                let red = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
                let t = start.elapsed().as_secs_f64();
                let widest = (0..m.model.n_coords).map(|i| red.raw_row(i).len()).max().unwrap_or(0);
                println!(
                    "{connection:?} {continuity:?} N = {n}: {} rows, nnz(T) = {}, widest row {widest}, {:.2} ms",
                    red.rows(),
                    red.nnz(),
                    t * 1e3
                );
                assert!(widest <= 8, "{connection:?} {continuity:?} N = {n}: a row of T has {widest} entries");
                nnz.push(red.nnz() as f64);
            }
            let ratio = nnz[1] / nnz[0];
            assert!((ratio - 10.0).abs() < 0.5, "{connection:?} {continuity:?}: nnz ratio {ratio}");
        }
    }
}

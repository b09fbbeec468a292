//! Laminates of the spatial elements (issue #4): Beam3D24 (layers along y) and Plate48 (layers along z) with
//! separate layer elements — connection type 1 or 2, continuity C0 or C1 — against the single layer, the combined
//! multi-layer element and the planar Beam2D12 laminate, built through the Problem API. Each test states its reference,
//! source and tolerance.

mod common;

use common::{COMBINED, DEFAULT, Route, SEPARATE_C1, TYPE1_C0, TYPE2_C0, TYPE2_C1, rel};
use laminate_ancf::report::Report;
use laminate_ancf::{
    Boundary, Connection, Continuity, Error, Integration, Layer, Layup, Material, Plane, Problem, SupportKind,
    SupportLayers, run_scene, scene,
};

/// A laminated body: `element` "beam3d" or "plate", clamped at x = 0, with its loads and probes.
#[derive(Clone)]
struct Body3 {
    element: &'static str,
    problem: Problem,
}

impl Body3 {
    fn with(&self, route: Route) -> Self {
        Body3 { element: self.element, problem: route.apply(self.problem.clone()) }
    }

    /// This body with `change` applied to its problem.
    fn map(&self, change: impl FnOnce(Problem) -> Problem) -> Self {
        Body3 { element: self.element, problem: change(self.problem.clone()) }
    }

    /// This body with the layers `layers` (thickness, material, angle in degrees), bottom to top.
    fn layers(&self, layers: &[(f64, &Material, f64)]) -> Self {
        let layers = layers.iter().map(|&(h, m, a)| Layer::new(h, m.clone()).at_angle(a)).collect();
        let mut b = self.clone();
        b.problem.body.layup = Layup::new(layers);
        b
    }

    fn run(&self) -> Report {
        run_scene(&self.problem, "laminate3d.toml").unwrap_or_else(|e| panic!("{e}\n{:#?}", self.problem))
    }
}

/// `problem` with the layers `layers`, the clamp at x = 0, full integration, one load step and tolerance 1e-12.
fn laminated(problem: Problem, layers: &[(f64, &Material, f64)]) -> Problem {
    let mut problem = problem.integration(Integration::Full).load_steps(1).tolerance(1e-12);
    for &(h, m, a) in layers {
        problem = problem.ply(h, m.clone(), a);
    }
    problem.clamp(Boundary::XStart)
}

fn iso(name: &str, e: f64, nu: f64, rho: f64) -> Material {
    Material::svk(name, e, nu, rho)
}

/// A T300/5208-like carbon/epoxy ply (as in tests/plate_validation.rs), transversely isotropic in 2–3.
fn carbon() -> Material {
    Material::orthotropic("carbon", [140e9, 10e9, 10e9], [0.3, 0.3, 0.45], [5e9, 5e9, 3.4482758620689653e9], 1600.0)
}

/// A beam3d cantilever: probe "tip" at (L, 0, 0) and "top" at (L, H/2, W/2).
fn beam(length: f64, width: f64, n: usize, layers: &[(f64, &Material, f64)]) -> Body3 {
    let h: f64 = layers.iter().map(|l| l.0).sum();
    let problem = laminated(Problem::beam3d(length, width, n), layers)
        .probe("tip", [length, 0.0, 0.0])
        .probe("top", [length, 0.5 * h, 0.5 * width]);
    Body3 { element: "beam3d", problem }
}

fn with_tip_force(b: &Body3, force: [f64; 3]) -> Body3 {
    let length = b.problem.body.length;
    b.map(|p| p.point_load([length, 0.0, 0.0], force))
}

fn with_moment(b: &Body3, moment: [f64; 3]) -> Body3 {
    b.map(|p| p.moment(Boundary::XEnd, moment))
}

/// A plate cantilever [0, L] × [0, W] clamped at x = 0: probes "corner" at (L, 0, 0) and "corner_top" at
/// (L, W, H/2).
fn plate(length: f64, width: f64, grid: [usize; 2], layers: &[(f64, &Material, f64)]) -> Body3 {
    let h: f64 = layers.iter().map(|l| l.0).sum();
    let problem = laminated(Problem::plate(length, width, grid), layers)
        .probe("corner", [length, 0.0, 0.0])
        .probe("corner_top", [length, width, 0.5 * h]);
    Body3 { element: "plate", problem }
}

/// Two point forces f at the tip corners (L, 0, 0) and (L, W, 0) of a plate.
fn with_corner_forces(p: &Body3, f: [f64; 3]) -> Body3 {
    let (length, width) = (p.problem.body.length, p.problem.body.width);
    p.map(|p| p.point_load([length, 0.0, 0.0], f).point_load([length, width, 0.0], f))
}

fn probe(r: &Report, i: usize) -> Vec<f64> {
    r.probes[i].displacement.clone()
}

/// Largest relative difference over the components of two displacements, relative to the largest component of
/// the reference.
fn rel_vec(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / scale))
}

/// The four separate-layer layouts, named.
const LAYOUTS: [(&str, Route); 4] =
    [("type1 C1", SEPARATE_C1), ("type1 C0", TYPE1_C0), ("type2 C1", TYPE2_C1), ("type2 C0", TYPE2_C0)];

/// L identical layers (one steel, ν = 0.3) are the single-layer body: type 1 + C1 separate layer elements vs the
/// one-layer scene, beam3d and plate, L = 2, 3. Reference: the one-layer run (ARCHITECTURE.md §7.2: C1 ties leave
/// exactly one layer's coordinates, and the linear stiffness is integrated exactly per layer by the 2 Gauss points
/// through each layer's thickness). Small load (δ/L ≈ 1e-4, the linear range: 2 points per layer integrate the linear
/// terms exactly, not the y⁴ of the nonlinear ones, so a large load differs by the quadrature of those). Tolerance 1e-9
/// relative on the tip (beam) / corner (plate) displacement. DOF counts exact: C1 = the single layer's; C0 = + 3 (the
/// extra layer's normal gradient) per extra layer per node.
#[test]
fn identical_layers_equal_the_single_layer() {
    let steel = iso("steel", 2.0e11, 0.3, 7800.0);
    let (l, h, w): (f64, f64, f64) = (1.0, 0.02, 0.03);
    let p = 3.0 * 2.0e11 * w * h.powi(3) / 12.0 * 1e-4 / l.powi(3);
    let n = 8;
    let cases = [
        // (name, one-layer scene, nodes, nodes on the clamped edge)
        ("beam3d", with_tip_force(&beam(l, w, n, &[(h, &steel, 0.0)]), [0.0, -p, 0.0]), n + 1, 1),
        ("plate", with_corner_forces(&plate(l, 0.2, [4, 2], &[(h, &steel, 0.0)]), [0.0, 0.0, -p]), 15, 3),
    ];
    for (what, one, nodes, support_nodes) in cases {
        let single = one.run();
        let d1 = probe(&single, 0);
        println!("{what} single layer: {d1:?}, dofs {}", single.dofs);
        assert_eq!(single.dofs, 12 * (nodes - support_nodes));
        for layers in [2usize, 3] {
            let stack: Vec<(f64, &Material, f64)> = (0..layers).map(|_| (h / layers as f64, &steel, 0.0)).collect();
            let lam = one.layers(&stack).with(SEPARATE_C1);
            let r = lam.run();
            let d = probe(&r, 0);
            let err = rel_vec(&d, &d1);
            println!(
                "{what} L = {layers}, type1 C1 separate: {d:?}, rel. diff {err:.2e}, dofs {}, rows {}, redundant {}, {}",
                r.dofs, r.constraints.rows, r.constraints.redundant, r.kernel_name
            );
            assert!(err < 1e-9, "{what} L = {layers}: {d:?} vs {d1:?} ({err:.2e})");
            assert_eq!(r.dofs, single.dofs, "{what}: C1 keeps one layer's DOFs");
            assert_eq!(r.constraints.redundant, 0);
            let r0 = lam.with(TYPE1_C0).run();
            let per_node = 12 + 3 * (layers - 1);
            println!("{what} L = {layers}, type1 C0: dofs {} = {per_node}·({nodes} − {support_nodes})", r0.dofs);
            assert_eq!(r0.dofs, per_node * (nodes - support_nodes), "{what}: C0 DOFs");
        }
    }
}

/// Type 1 + C1 separate layer elements == the combined multi-layer element (one element per column/cell
/// integrating every layer's slab with its own material). Reference: the combined run (ARCHITECTURE.md §7: the same
/// kinematics; with `full` integration both sample each layer on the same Gauss points). Three different
/// isotropic layers (ν ≠ 0), asymmetric, large deflection (δ/L ≈ 8% beam, plate corner ≈ 5% of the span); the
/// beam also carries a tip torque (on the reference layer's cross-section vectors) and reports the tip rotation.
/// Tolerance 1e-9 relative on displacement and rotation (round-off of the converged states).
///
/// With `poisson_split` the two legitimately differ: the combined element samples the Poisson part Dv on the
/// section's neutral axis (beam3d, `PoissonSampling::NeutralAxis`) or the laminate mid-surface (plate), every
/// separate layer element on its own centre line / mid-surface, where the laminate's bending strain is not zero
/// (partial Poisson locking; here the soft core has ν = 0.4). Measured (printed): separate layers stiffer by 40.3%
/// (beam3d) and 16.7% (plate, whose separate split lands within 1% of the locked `full` value); asserted loosely:
/// stiffer, by less than 60%.
#[test]
fn separate_layers_equal_the_multi_layer_element() {
    let (a, b, c) = (iso("a", 7.0e10, 0.33, 2700.0), iso("b", 2.1e11, 0.3, 7800.0), iso("c", 3.0e9, 0.4, 1200.0));
    let stack = [(0.004, &a, 0.0), (0.01, &c, 0.0), (0.003, &b, 0.0)];
    let cases = [
        ("beam3d", with_moment(&with_tip_force(&beam(1.0, 0.03, 6, &stack), [0.0, -300.0, 40.0]), [2.0, 0.0, 0.0])),
        ("plate", with_corner_forces(&plate(1.0, 0.3, [4, 2], &stack), [0.0, 0.0, -1000.0])),
    ];
    for (what, base) in cases {
        for (integration, kind) in [("full", Integration::Full), ("poisson_split", Integration::PoissonSplit)] {
            let combined = base.with(COMBINED).map(|p| p.integration(kind).load_steps(4));
            let separate = combined.with(SEPARATE_C1);
            let (rc, rs) = (combined.run(), separate.run());
            let (dc, ds) = (probe(&rc, 0), probe(&rs, 0));
            let err = rel_vec(&ds, &dc);
            let stiffer = (dc.iter().map(|v| v * v).sum::<f64>() / ds.iter().map(|v| v * v).sum::<f64>()).sqrt() - 1.0;
            println!(
                "{what} {integration}: combined {dc:?} ({} dofs, {}), separate {ds:?} ({} dofs, {} rows, {}): \
                 rel. diff {err:.2e}, separate stiffer by {:+.2}%",
                rc.dofs,
                rc.kernel_name,
                rs.dofs,
                rs.constraints.rows,
                rs.kernel_name,
                100.0 * stiffer
            );
            assert_eq!(rc.dofs, rs.dofs);
            if integration == "full" {
                assert!(err < 1e-9, "{what}: {err:.2e}");
                if let (Some(qc), Some(qs)) = (&rc.probes[0].rotation, &rs.probes[0].rotation) {
                    println!("{what}: tip rotation combined {qc:?}, separate {qs:?}");
                    assert!(rel_vec(qs, qc) < 1e-9, "{what}: rotation {qs:?} vs {qc:?}");
                }
                let sag = if what == "beam3d" { -dc[1] } else { -dc[2] };
                assert!(sag > 0.04, "{what}: a large deflection expected, {dc:?}");
            } else {
                assert!(stiffer > 0.0 && stiffer < 0.6, "{what} poisson_split: {:.3}%", 100.0 * stiffer);
            }
        }
    }
}

/// A sandwich (stiff faces, soft thick core, ν = 0) where zig-zag kinematics matter.
fn sandwich_beam(n: usize) -> Body3 {
    let (face, core) = (iso("face", 7.0e10, 0.0, 2700.0), iso("core", 7.0e7, 0.0, 100.0));
    let b = beam(0.3, 0.02, n, &[(0.002, &face, 0.0), (0.016, &core, 0.0), (0.002, &face, 0.0)]);
    with_tip_force(&b, [0.0, -5.0, 0.0])
}

/// The sandwich as a plate strip 0.3 × 0.06 m, nx × 1 cells, a line of tip forces.
fn sandwich_plate(nx: usize) -> Body3 {
    let (face, core) = (iso("face", 7.0e10, 0.0, 2700.0), iso("core", 7.0e7, 0.0, 100.0));
    let p = plate(0.3, 0.06, [nx, 1], &[(0.002, &face, 0.0), (0.016, &core, 0.0), (0.002, &face, 0.0)]);
    with_corner_forces(&p, [0.0, 0.0, -7.5])
}

/// Connection type 1 vs type 2, both C0, on a sandwich cantilever (faces 1000× stiffer than the core, L/H = 15),
/// beam3d and plate. Reference: each other (ARCHITECTURE.md §7.3: type 1 joins columns only at the reference surface
/// and by the normal gradient, type 2 shares every layer's nodes; not kinematically equivalent, so on a coarse mesh
/// their static stiffness differs visibly, > 1% at 2 elements, and the difference falls as the mesh is refined: both
/// converge to the same zig-zag continuum). Asserted: monotone fall, beam3d over 2…32 elements to < 1/10 of the coarse
/// difference (as tests/laminates.rs for beam2d), plate over 2, 4, 8 cells to < 1/3.
#[test]
fn type1_and_type2_differ_on_coarse_meshes_and_converge() {
    let cases: [(&str, Vec<usize>, f64, fn(usize) -> Body3, usize); 2] =
        [("beam3d", vec![2, 4, 8, 16, 32], 10.0, sandwich_beam, 1), ("plate", vec![2, 4, 8], 3.0, sandwich_plate, 2)];
    for (what, meshes, factor, body, axis) in cases {
        let mut diffs = Vec::new();
        for &n in &meshes {
            let t1 = probe(&body(n).with(TYPE1_C0).run(), 0)[axis];
            let t2 = probe(&body(n).with(TYPE2_C0).run(), 0)[axis];
            let d = rel(t1, t2);
            println!("{what} {n:2} elements: type 1 tip {t1:.6e}, type 2 tip {t2:.6e}, rel. difference {d:.3e}");
            diffs.push(d);
        }
        assert!(diffs[0] > 1e-2, "{what}: coarse meshes should differ visibly: {diffs:?}");
        for pair in diffs.windows(2) {
            assert!(pair[1] < pair[0], "{what}: difference does not fall: {diffs:?}");
        }
        assert!(diffs[diffs.len() - 1] < diffs[0] / factor, "{what}: {diffs:?}");
    }
}

/// Same model, two elements: a beam3d C0 two-material laminate (aluminium under steel, ν = 0) vs the beam2d C0
/// laminate of the same section (plane stress; with ν = 0 plane stress and 3D coincide and `full` has no Poisson
/// locking), type 1 and type 2, under a tip force in the x–y plane. Reference: the beam2d run (the BE24 layer
/// element restricted to the x–y plane is Beam2D12's kinematics, and the C0 ties, joins and supports are the same
/// rows plus the r_z ones). Small load (δ/L ≈ 1e-4): both integrate the linear stiffness exactly; tolerance 1e-6
/// relative (the existing C1 comparison in tests/beam3d_validation.rs agrees to the same level; measured here:
/// printed). No out-of-plane motion (|u_z| < 1e-12).
#[test]
fn beam3d_c0_laminate_equals_the_beam2d_c0_laminate() {
    let (l, b): (f64, f64) = (1.0, 0.02);
    let (h1, e1, h2, e2): (f64, f64, f64, f64) = (0.006, 7.0e10, 0.004, 2.1e11);
    let ei: f64 = 1.0e11 * b * (h1 + h2).powi(3) / 12.0;
    let p = 3.0 * ei * 1e-4 / l.powi(3);
    let problem = |element: &str, route: Route| {
        let mut problem = if element == "beam2d" { Problem::beam2d(l, b, 16) } else { Problem::beam3d(l, b, 16) };
        if element == "beam3d" {
            problem = problem.integration(Integration::Full); // not the split's κ
        }
        for (h, name, e) in [(h1, "alu", e1), (h2, "steel", e2)] {
            let material = Material::svk(name, e, 0.0, 1000.0);
            problem = problem.layer(h, if element == "beam2d" { material.with_plane(Plane::Stress) } else { material });
        }
        let (at, top, force) = if element == "beam2d" {
            (vec![l, 0.0], vec![l, 0.5 * (h1 + h2)], vec![0.0, -p])
        } else {
            (vec![l, 0.0, 0.0], vec![l, 0.5 * (h1 + h2), 0.0], vec![0.0, -p, 0.0])
        };
        route
            .apply(problem)
            .clamp(Boundary::XStart)
            .point_load(at.clone(), force)
            .probe("tip", at)
            .probe("top", top)
            .load_steps(1)
            .tolerance(1e-12)
    };
    let run = |p: Problem| run_scene(&p, "same.toml").unwrap_or_else(|e| panic!("{e}\n{p:#?}"));
    for (layout, route) in [("type1 C0", TYPE1_C0), ("type2 C0", TYPE2_C0)] {
        let (r2, r3) = (run(problem("beam2d", route)), run(problem("beam3d", route)));
        for i in 0..2 {
            let (d2, d3) = (probe(&r2, i), probe(&r3, i));
            let err = rel(d3[0], d2[0]).max(rel(d3[1], d2[1]));
            println!(
                "{layout} probe {i}: beam2d {d2:?} ({} dofs), beam3d {d3:?} ({} dofs), rel. diff {err:.2e}",
                r2.dofs, r3.dofs
            );
            assert!(d3[2].abs() < 1e-12, "out-of-plane motion {}", d3[2]);
            assert!(err < 1e-6, "{layout}: {err:.2e}");
        }
    }
}

/// The laminated carbon/epoxy plate cantilever under self-weight of tests/plate_validation.rs (1.5 m × 0.3 m,
/// four 0.5 mm plies [0/0/0/0] and [0/90/90/0], clamped at x = 0, `poisson_split`, large deflection) with every
/// connection and continuity (type 1 / type 2 × C0 / C1, separate layer elements) and the combined multi-layer
/// element for comparison. No closed-form reference: each run must converge with a finite corner deflection w at
/// (L, 0, 0), a large one (sag > 10% of the span), both tip corners equal (symmetric layups), and every layout
/// within 3% of the type 1 + C1 separate-layer value (C0 and type 2 only add zig-zag freedom and change the
/// column joins; measured spread 1.1% at 6 × 1 and 1.6% at 12 × 2, the combined element's Poisson sampling on the
/// mid-surface included). The default test runs 6 × 1 cells (1.5 s); the ignored variant the 12 × 2 mesh of the
/// plate validation test (6 s).
fn self_weight_plate_every_layout(grid: [usize; 2]) {
    let (l, w, ply): (f64, f64, f64) = (1.5, 0.3, 0.0005);
    for (name, angles) in [("[0/0/0/0]", [0.0; 4]), ("[0/90/90/0]", [0.0, 90.0, 90.0, 0.0])] {
        let carbon = carbon();
        let layers: Vec<(f64, &Material, f64)> = angles.iter().map(|&a| (ply, &carbon, a)).collect();
        let base = plate(l, w, grid, &layers).map(|p| {
            p.integration(Integration::PoissonSplit)
                .load_steps(10)
                .gravity([0.0, 0.0, -9.81])
                .probe("corner_yW", [l, w, 0.0])
        });
        let mut reference = None;
        let mut line = Vec::new();
        for (layout, body) in LAYOUTS.iter().copied().chain([("combined", COMBINED)]) {
            let start = std::time::Instant::now();
            let r = base.with(body).run();
            let (c0, c1) = (probe(&r, 0), probe(&r, 2));
            let wc = c0[2];
            println!(
                "self-weight plate {name:12} {}x{} {layout:9}: corner w = {wc:.6} m (u = {:.6}), {} dofs, {} rows \
                 ({} redundant), {} steps, {} Newton iterations, {:.2} s",
                grid[0],
                grid[1],
                c0[0],
                r.dofs,
                r.constraints.rows,
                r.constraints.redundant,
                r.load_steps,
                r.newton_iterations,
                start.elapsed().as_secs_f64()
            );
            assert!(r.converged && wc.is_finite(), "{name} {layout}");
            assert!(-wc > 0.1 * l, "{name} {layout}: sag {} is not a large deflection", -wc);
            assert!((c0[2] - c1[2]).abs() < 1e-6 * l, "{name} {layout}: corners differ");
            let w1 = *reference.get_or_insert(wc);
            assert!(rel(wc, w1) < 0.03, "{name} {layout}: w = {wc} vs type1 C1 {w1}");
            line.push(format!("{layout} {wc:.5}"));
        }
        println!("self-weight plate {name} corner w (m): {}", line.join(", "));
    }
}

#[test]
fn self_weight_plate_solves_with_every_layout() {
    self_weight_plate_every_layout([6, 1]);
}

/// The 12 × 2 mesh of tests/plate_validation.rs (generic Plate48 kernels, 10 runs: run with `--ignored`).
#[test]
#[ignore]
fn self_weight_plate_solves_with_every_layout_fine() {
    self_weight_plate_every_layout([12, 2]);
}

/// DOF / row / redundant counts of a 3-layer clamped cantilever in each layout, beam3d (4 elements) and plate
/// (2 × 1 cells), default supports. Reference: the counting of ARCHITECTURE.md §7.6 and `LayeredMesh`: raw type 1 =
/// 12·n_e·L per cell, type 2 = 12·L per node; ties 3·(interface derivatives)·(L − 1) per interface point; type 1 joins
/// 12 + 3(L − 1)·[C0] per shared node and cell; free DOFs C1 = 12 per free node, C0 = 12 + 3(L − 1). The naive type-2
/// clamp (every layer held, the scene default) repeats 6(L − 1) rows per clamped node with C1 and 3(L − 1) with C0:
/// reported as redundant, same solution as `layer_supports = "reference"` (tolerance 1e-9 relative).
#[test]
fn dof_and_row_counts_and_naive_type2_supports() {
    let (face, core) = (iso("face", 7.0e10, 0.0, 2700.0), iso("core", 7.0e7, 0.0, 100.0));
    let stack = [(0.002, &face, 0.0), (0.016, &core, 0.0), (0.002, &face, 0.0)];
    let b = with_tip_force(&beam(0.3, 0.02, 4, &stack), [0.0, -5.0, 0.0]);
    let p = with_corner_forces(&plate(0.3, 0.06, [2, 1], &stack), [0.0, 0.0, -7.5]);
    // (element, layout, raw, redundant, dofs): beam 5 nodes (1 clamped), plate 6 nodes (2 clamped)
    let cases = [
        (&b, "type1 C1", 24 * 3 * 4, 0, 12 * 4),
        (&b, "type1 C0", 24 * 3 * 4, 0, 18 * 4),
        (&b, "type2 C1", 12 * 3 * 5, 6 * 2, 12 * 4),
        (&b, "type2 C0", 12 * 3 * 5, 3 * 2, 18 * 4),
        (&p, "type1 C1", 48 * 3 * 2, 0, 12 * 4),
        (&p, "type1 C0", 48 * 3 * 2, 0, 18 * 4),
        (&p, "type2 C1", 12 * 3 * 6, 2 * 6 * 2, 12 * 4),
        (&p, "type2 C0", 12 * 3 * 6, 2 * 3 * 2, 18 * 4),
    ];
    for (body, layout, raw, redundant, dofs) in cases {
        let route = LAYOUTS.iter().find(|(n, _)| *n == layout).map_or(DEFAULT, |l| l.1);
        let r = body.with(route).run();
        println!(
            "{} {layout}: raw {} rows {} redundant {} dofs {}; notices {:?}",
            body.element, r.raw_coordinates, r.constraints.rows, r.constraints.redundant, r.dofs, r.notices
        );
        assert_eq!(
            (r.raw_coordinates, r.constraints.redundant, r.dofs),
            (raw, redundant, dofs),
            "{} {layout}",
            body.element
        );
        if redundant > 0 {
            assert!(r.notices.iter().any(|n| n.contains("redundant")), "{:?}", r.notices);
            let careful = body.with(route.layer_supports(SupportLayers::Reference)).run();
            assert_eq!((careful.constraints.redundant, careful.dofs), (0, r.dofs));
            let (dn, dc) = (probe(&r, 0), probe(&careful, 0));
            assert!(rel_vec(&dn, &dc) < 1e-9, "{dn:?} vs {dc:?}");
        }
    }
    for body in [&b, &p] {
        let r = body.run();
        println!("{} combined: raw {} rows {} dofs {}", body.element, r.raw_coordinates, r.constraints.rows, r.dofs);
        assert_eq!(r.dofs, 48);
    }
}

/// Bad input for the 3D layouts: every combination a scene can name either runs or is an error naming its key.
/// Combined layer elements with C0 or type 2, and `layer_supports` on a combined element, are rejected by
/// validation (key `body.layer_elements` / `body.layer_supports`); a scene built in code that skips validation
/// gets the same keys from the pipeline; a misspelt value is a parse error naming the key.
#[test]
fn unsupported_3d_combinations_name_the_key() {
    // Scene text on purpose: the keys are rejected while the scene is read. A two-layer steel beam3d and plate.
    let text = |element: &str, extra: &str| {
        let (size, layer, tail) = if element == "beam3d" {
            (
                "length = 1\nwidth = 0.02\nelements = 2",
                "0.01",
                "\n[[probes]]\nname = \"tip\"\nat = [1, 0.0, 0.0]\n\n[[probes]]\nname = \"top\"\nat = [1, 0.01, 0.01]\n\
                 \n[[loads]]\nkind = \"point\"\nat = [1, 0.0, 0.0]\nforce = [0, -1, 0]\n",
            )
        } else {
            (
                "length = 1\nwidth = 0.2\nelements = [2, 1]",
                "0.005", // one layer's C0 "combined" is the plain element
                "\n[[probes]]\nname = \"corner\"\nat = [1, 0.0, 0.0]\n\n[[probes]]\nname = \"corner_top\"\n\
                 at = [1, 0.2, 0.005]\n\n[[loads]]\nkind = \"point\"\nat = [1, 0, 0.0]\nforce = [0, 0, -1]\n\
                 \n[[loads]]\nkind = \"point\"\nat = [1, 0.2, 0.0]\nforce = [0, 0, -1]\n",
            )
        };
        let layer = format!("\n[[body.layers]]\nthickness = {layer}\nmaterial = \"steel\"\nangle = 0\n");
        format!(
            "[analysis]\nkind = \"static\"\nload_steps = 1\ntolerance = 1e-12\n\n[body]\nelement = \"{element}\"\n\
             {size}\nintegration = \"full\"\n{extra}\n{layer}{layer}\n[materials.steel]\nmodel = \"svk\"\n\
             youngs_modulus = 2e11\npoisson_ratio = 0.3\ndensity = 7800\n\n[[supports]]\nat = \"x=0\"\n\
             kind = \"clamped\"\n{tail}"
        )
    };
    for element in ["beam3d", "plate"] {
        let cases = [
            ("connection = \"type2\"\nlayer_elements = \"combined\"", "body.layer_elements"),
            ("continuity = \"C0\"\nlayer_elements = \"combined\"", "body.layer_elements"),
            ("layer_supports = \"reference\"", "body.layer_supports"),
            ("connection = \"type3\"", "body.connection"),
        ];
        for (extra, key) in cases {
            let text = text(element, extra);
            match scene::load_str(&text, "bad3d.toml") {
                Err(Error::SceneValue { key: k, message, .. }) => {
                    println!("{element} {key}: {message}");
                    assert_eq!(k, key, "{message}");
                }
                Err(other) => {
                    println!("{element} {key}: {other}");
                    assert!(other.to_string().contains(key.rsplit('.').next().unwrap_or(key)), "{other}");
                }
                Ok(_) => panic!("{element}: `{extra}` should be rejected"),
            }
        }
        // a problem edited in code after lowering: the run validates it and names the key too
        let mut s = scene::load_str(&text(element, ""), "ok.toml").expect("valid scene");
        s.body.continuity = laminate_ancf::problem::Continuity::C0;
        s.body.layer_elements = laminate_ancf::problem::LayerElements::Combined;
        match run_scene(&s, "edited.toml") {
            Err(Error::SceneValue { key, .. }) => assert_eq!(key, "body.layer_elements"),
            other => panic!("expected a SceneValue error, got {:?}", other.map(|r| r.dofs)),
        }
    }
}

/// A simply supported square plate (all four edges `simply_supported`, two isotropic layers, self-weight,
/// `full`, 4 × 4 cells): type 1 + C1 separate layer elements == the combined element (ARCHITECTURE.md §7, as above),
/// and type 2 C1 with the naive `every_layer` supports == type 2 with `reference`; tolerance 1e-9 relative on the
/// centre deflection, same DOFs. Type 2 vs the combined element differs by the connection (measured 3.7% on this coarse
/// mesh; asserted < 10%). The corner nodes are held by two edges: r.z there is repeated, 4 redundant rows in every
/// layout (as for the combined element). A simply supported edge leaves the cross-section free to rotate, so
/// `every_layer` holds it on the reference layer only (holding every layer's position there would also fix the
/// through-thickness fibre: measured 36 DOFs fewer and 9% stiffer before that rule).
#[test]
fn simply_supported_plate_layouts_agree() {
    let (a, b) = (iso("a", 7.0e10, 0.33, 2700.0), iso("b", 2.1e11, 0.3, 7800.0));
    let mut p = laminated(Problem::plate(1.0, 1.0, [4, 4]), &[(0.006, &a, 0.0), (0.004, &b, 0.0)])
        .probe("centre", [0.5, 0.5, 0.0])
        .gravity([0.0, 0.0, -9.81]);
    p.supports[0].kind = SupportKind::SimplySupported;
    for edge in [Boundary::XEnd, Boundary::YStart, Boundary::YEnd] {
        p = p.simply_support(edge);
    }
    let run = |route: Route| {
        let p = route.apply(p.clone());
        run_scene(&p, "ss.toml").unwrap_or_else(|e| panic!("{e}\n{p:#?}"))
    };
    let combined = run(COMBINED);
    let careful = run(TYPE2_C1.layer_supports(SupportLayers::Reference));
    // (layout, its reference run, tolerance)
    let cases = [
        ("type1 C1 separate", SEPARATE_C1, &combined, 1e-9),
        ("type2 C1", TYPE2_C1, &careful, 1e-9),
        ("type2 C1", TYPE2_C1, &combined, 0.1),
    ];
    for (body, route, reference, tol) in cases {
        let r = run(route);
        let (w, wr) = (probe(&r, 0)[2], probe(reference, 0)[2]);
        println!(
            "SS plate {body}: w_c = {w:.9e} (reference {wr:.9e}, rel. diff {:.2e}), {} dofs, {} rows, {} redundant",
            rel(w, wr),
            r.dofs,
            r.constraints.rows,
            r.constraints.redundant
        );
        assert!(rel(w, wr) < tol, "{body}: {w} vs {wr}");
        assert_eq!((r.dofs, r.constraints.redundant), (combined.dofs, 4));
    }
    println!(
        "SS plate combined: {} dofs, {} rows, {} redundant",
        combined.dofs, combined.constraints.rows, combined.constraints.redundant
    );
    assert_eq!(combined.constraints.redundant, 4);
}

/// A pinned end leaves the cross-section free to rotate, so the naive `every_layer` supports (the type 2
/// default) hold a pinned node on the reference layer only, in every element family: a propped sandwich
/// cantilever (clamped at x = 0, pinned at x = L; beam2d and beam3d, type 2, C1 and C0, mid-span force) has the
/// DOFs and the deflection of
/// `layer_supports = "reference"`. Reference: the `reference` run; tolerance 1e-9 relative. (Holding every layer's
/// r at a pin would also fix the normal gradient through the r ties: the beam2d pin was measured 4× too stiff
/// before that rule.)
#[test]
fn naive_pinned_supports_leave_the_section_free() {
    let (face, core) = (iso("face", 7.0e10, 0.0, 2700.0), iso("core", 7.0e7, 0.0, 100.0));
    for (element, at, force) in
        [("beam2d", vec![0.15, 0.0], vec![0.0, -5.0]), ("beam3d", vec![0.15, 0.0, 0.0], vec![0.0, -5.0, 0.0])]
    {
        for continuity in [Continuity::C1, Continuity::C0] {
            let run = |supports: SupportLayers| {
                let body =
                    if element == "beam2d" { Problem::beam2d(0.3, 0.02, 8) } else { Problem::beam3d(0.3, 0.02, 8) };
                let p = body
                    .connection(Connection::Type2)
                    .continuity(continuity)
                    .layer_supports(supports)
                    .layer(0.002, face.clone())
                    .layer(0.016, core.clone())
                    .layer(0.002, face.clone())
                    .clamp(Boundary::XStart)
                    .pin(Boundary::XEnd)
                    .point_load(at.clone(), force.clone())
                    .probe("mid", at.clone())
                    .load_steps(1)
                    .tolerance(1e-12);
                run_scene(&p, "pinned.toml").unwrap_or_else(|e| panic!("{e}\n{p:#?}"))
            };
            let (naive, careful) = (run(SupportLayers::EveryLayer), run(SupportLayers::Reference));
            let (dn, dc) = (probe(&naive, 0), probe(&careful, 0));
            println!(
                "{element} type2 {continuity:?} clamped-pinned: every_layer {dn:?} ({} dofs), reference {dc:?} ({} dofs)",
                naive.dofs, careful.dofs
            );
            assert_eq!(naive.dofs, careful.dofs, "{element} {continuity:?}");
            assert!(rel_vec(&dn, &dc) < 1e-9, "{element} {continuity:?}: {dn:?} vs {dc:?}");
        }
    }
}

/// The support check sees through tied layer elements: a pinned–pinned beam3d laminate (3 layers, type 2, both
/// pins on the beam axis) leaves the rotation about x free — a rigid motion that every tie satisfies up to
/// round-off (row residues ~1e-19) — and must fail with that mode named, as the one-layer beam does. Reference:
/// rigid-body kinematics; exact (an error, not a number).
#[test]
fn free_torsion_of_a_tied_laminate_is_reported() {
    let steel = iso("steel", 2.0e11, 0.0, 7800.0);
    for (layers, body, route) in [(1, "", DEFAULT), (3, "type2 C1", TYPE2_C1), (3, "type1 C0", TYPE1_C0)] {
        let stack: Vec<(f64, &Material, f64)> = (0..layers).map(|_| (0.02 / layers as f64, &steel, 0.0)).collect();
        let mut b = with_tip_force(&beam(0.3, 0.02, 4, &stack), [0.0, -5.0, 0.0]).with(route).problem;
        b.supports[0].kind = SupportKind::Pinned;
        let s = b.pin(Boundary::XEnd);
        match run_scene(&s, "free.toml") {
            Err(e @ Error::RigidBodyMotion { .. }) => {
                println!("{layers} layer(s) {body}: {e}");
                assert!(e.to_string().contains("rotation about x"), "{e}");
            }
            other => panic!("{layers} layers {body}: expected a free rotation, got {:?}", other.map(|r| r.dofs)),
        }
    }
}

/// Why separate layers lock with `poisson_split` (see `separate_layers_equal_the_multi_layer_element`): type 1 + C1
/// separate Beam3D24 layer elements, each its own one-layer split, are exactly the combined element that samples
/// the Poisson part at every layer's centre line (`PoissonSampling::LayerCentres`). Reference: that combined
/// element, built through the library; tolerance 1e-9 relative. One steel section (ν = 0.3) as L = 2, 4 layers;
/// the single layer is printed for scale (measured: both L = 2 routes 20.6% stiffer than one layer, the 20.7% of
/// tests/beam3d_validation.rs).
#[test]
fn poisson_split_separate_layers_equal_layer_centre_sampling() {
    use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, eliminate};
    use laminate_ancf::runtime::element::{Beam3d24, Beam3dOptions, PoissonSampling, beam3d24};
    use laminate_ancf::runtime::kernel::{Integration, generic};
    use laminate_ancf::runtime::model::{
        Body, Connection, Continuity, Laminate, Layer, LayerMaterial, Layout, ReducedModel, Support, SupportLayers,
    };
    use laminate_ancf::runtime::solver::{StaticOptions, solve_static};
    let (e, nu): (f64, f64) = (2.0e11, 0.3);
    let (lambda, mu) = (e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)));
    let p = 3.0 * e * 0.03 * 0.02f64.powi(3) / 12.0 * 1e-4;
    let tip = |layers: usize, separate: bool| {
        let layer = Layer {
            thickness: 0.02 / layers as f64,
            material: LayerMaterial::Isotropic { lambda, mu },
            density: 1.0,
            shear_correction: beam3d24::cowper(nu),
        };
        let layout = if separate {
            Layout::Layers { connection: Connection::Type1, continuity: Continuity::C1 }
        } else {
            Layout::MultiLayerElement
        };
        let body = Laminate::<Beam3d24> {
            options: Beam3dOptions {
                integration: Integration::PoissonSplit,
                poisson_sampling: PoissonSampling::LayerCentres,
            },
            support_layers: SupportLayers::Reference,
            ..Laminate::new(1.0, 0.03, [16, 1], vec![layer; layers], layout)
        };
        let kernel = generic(body.kernel_key().expect("a key")).expect("generic kernel");
        let mut m = Body::new(body, kernel).expect("valid body");
        m.support_node(0, Support::Clamped, "clamp");
        m.point_load(&[1.0, 0.0, 0.0], &[0.0, -p, 0.0]);
        let red = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
        let reduced = ReducedModel::new(&m.model, &red);
        let solution =
            solve_static(&reduced, &StaticOptions { load_steps: 1, ..StaticOptions::default() }).expect("solves");
        m.displacement(&reduced.raw_coordinates(&solution.q), &[1.0, 0.0, 0.0])[1]
    };
    let one = tip(1, false);
    for layers in [2, 4] {
        let (combined, separate) = (tip(layers, false), tip(layers, true));
        println!(
            "poisson_split, {layers} layers: layer-centre combined {combined:.9e}, separate {separate:.9e} \
             (rel. diff {:.2e}); one layer {one:.9e} ({:+.2}%)",
            rel(separate, combined),
            100.0 * (separate / one - 1.0)
        );
        assert!(rel(separate, combined) < 1e-9, "{layers} layers: {separate} vs {combined}");
    }
}

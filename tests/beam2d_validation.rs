//! Beam2D12 cantilevers against beam theory and the elastica. Each test states its reference and tolerance.

mod common;

use common::{elastica_tip, euler_bernoulli_uniform_load, rel, timoshenko_tip_deflection};
use laminate_ancf::report::Report;
use laminate_ancf::{Axis, Boundary, KernelChoice, Load, Material, Plane, Problem, solve};

const E: f64 = 2.07e11;
const RHO: f64 = 7800.0;

/// A clamped planar cantilever of length `l`, thickness `h`, width `w` with `loads` and a probe "tip" at (l, 0).
fn cantilever(l: f64, h: f64, w: f64, elements: usize, steps: usize, kernel: KernelChoice, loads: Vec<Load>) -> Report {
    let mut beam = planar_beam(l, h, w, elements, steps, kernel).clamp(Boundary::XStart);
    beam.loads = loads;
    run(&beam.probe("tip", [l, 0.0]))
}

/// A planar steel beam (ν = 0, plane stress) of length `l`, thickness `h`, width `w`, without supports, loads or
/// probes.
fn planar_beam(l: f64, h: f64, w: f64, elements: usize, steps: usize, kernel: KernelChoice) -> Problem {
    Problem::beam2d(l, w, elements)
        .kernel(kernel)
        .layer(h, Material::svk("steel", E, 0.0, RHO).with_plane(Plane::Stress))
        .load_steps(steps)
}

fn run(problem: &Problem) -> Report {
    solve(problem).expect("solves").into_report()
}

/// A point force `force` at (x, 0).
fn point(x: f64, force: [f64; 2]) -> Vec<Load> {
    vec![Load::Point { at: vec![x, 0.0], force: force.to_vec() }]
}

fn tip(report: &Report) -> [f64; 2] {
    let d = &report.probes[0].displacement;
    [d[0], d[1]]
}

/// Slender cantilever, L/h = 100, ν = 0, small tip load (δ/L ≈ 1e-4).
/// Reference: Timoshenko beam theory δ = PL³/3EI + PL/κGA with κ = 10(1+ν)/(12+11ν) = 5/6 (Cowper 1966).
/// Tolerance 0.5% at 16 elements (issue #2); the error must fall with refinement.
#[test]
fn small_tip_load_matches_timoshenko_and_converges() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.01);
    let i = w * h.powi(3) / 12.0;
    let p = 3.0 * E * i * 1e-4 / l.powi(3);
    let reference = timoshenko_tip_deflection(p, l, E, i, 5.0 / 6.0, E / 2.0, w * h);
    let mut errors = Vec::new();
    for n in [1, 2, 4, 8, 16] {
        let report = cantilever(l, h, w, n, 1, KernelChoice::Auto, point(l, [0.0, -p]));
        let err = rel(-tip(&report)[1], reference);
        println!("elements {n:3}: tip deflection {:.6e}, reference {reference:.6e}, error {err:.3e}", -tip(&report)[1]);
        errors.push(err);
    }
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("observed convergence orders: {orders:.2?}");
    assert!(errors[4] < 5e-3, "16 elements: error {:.3e} ≥ 0.5%", errors[4]);
    for pair in errors.windows(2) {
        assert!(pair[1] < pair[0], "error does not fall with refinement: {errors:?}");
    }
}

/// Large deflection at α = PL²/EI = 10 against the inextensible elastica (shooting method in tests/common,
/// Bisshopp & Drucker 1945: v/L = 0.8106, u/L = 0.5550). L/h = 100 so extension and shear are ~(h/L)² = 1e-4;
/// 32 elements, 20 load steps; tolerance 1% on both tip components.
#[test]
fn large_tip_load_matches_elastica() {
    let (u_ref, v_ref) = elastica_tip(10.0);
    let (u, v) = elastica_run(0.01, 32);
    println!("elastica α = 10, L/h = 100, 32 elements: u/L = {u:.5}, v/L = {v:.5}; reference {u_ref:.5}, {v_ref:.5}");
    assert!(rel(v, v_ref) < 1e-2, "v/L {v} vs {v_ref}");
    assert!(rel(u, u_ref) < 1e-2, "u/L {u} vs {u_ref}");
}

/// Where the method fails: the fully parameterized element locks in large bending of a very thin beam (its
/// cross-section deformation and transverse shear modes are coupled to bending: Gerstmayr & Shabana 2006).
/// At L/h = 1000 the same 32-element mesh is 4% too stiff; the error only falls with refinement. This test
/// keeps the failure visible: if it starts failing, the element stopped locking and the docs must change.
#[test]
fn thin_beam_large_deflection_shows_locking() {
    let (_, v_ref) = elastica_tip(10.0);
    let (_, v32) = elastica_run(0.001, 32);
    let (_, v64) = elastica_run(0.001, 64);
    let (e32, e64) = (rel(v32, v_ref), rel(v64, v_ref));
    println!("L/h = 1000: v/L error {e32:.3e} (32 elements), {e64:.3e} (64 elements)");
    assert!(e32 > 2e-2, "expected visible locking at L/h = 1000 with 32 elements, error {e32:.3e}");
    assert!(e64 < e32 / 2.0, "locking error should fall with refinement: {e32:.3e} → {e64:.3e}");
}

/// Tip (u/L, v/L) of a unit-length cantilever of square section h × h at α = PL²/EI = 10.
fn elastica_run(h: f64, elements: usize) -> (f64, f64) {
    let l = 1.0;
    let i = h * h.powi(3) / 12.0;
    let p = 10.0 * E * i / (l * l);
    let report = cantilever(l, h, h, elements, 20, KernelChoice::Auto, point(l, [0.0, -p]));
    let [ux, uy] = tip(&report);
    (-ux / l, -uy / l)
}

/// Self-weight, small load: Euler–Bernoulli δ = qL⁴/8EI with q = ρ g A (shear part (h/L)² smaller, below the
/// tolerance). Tolerance 0.5% at 16 elements.
#[test]
fn gravity_load_matches_euler_bernoulli() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.01);
    let i = w * h.powi(3) / 12.0;
    // g chosen so that δ/L ≈ 1e-4: linear range.
    let g = 8.0 * E * i * 1e-4 / (RHO * w * h * l.powi(3));
    let reference = euler_bernoulli_uniform_load(RHO * g * w * h, l, E, i);
    let loads = vec![Load::Gravity { acceleration: vec![0.0, -g] }];
    let report = cantilever(l, h, w, 16, 1, KernelChoice::Auto, loads);
    let err = rel(-tip(&report)[1], reference);
    println!("gravity: tip {:.6e}, reference {reference:.6e}, error {err:.3e}", -tip(&report)[1]);
    assert!(err < 5e-3, "error {err:.3e}");
}

/// The generic and the generated kernel give the same solution on the default-like cantilever (they agree to
/// round-off per evaluation, so the converged states agree far below the solver tolerance).
#[test]
fn generic_and_auto_kernels_agree_on_a_solve() {
    let (l, h, w): (f64, f64, f64) = (2.0, 0.1, 0.1);
    let a = cantilever(l, h, w, 16, 10, KernelChoice::Generic, point(2.0, [0.0, -155250.0]));
    let b = cantilever(l, h, w, 16, 10, KernelChoice::Auto, point(2.0, [0.0, -155250.0]));
    let (ta, tb) = (tip(&a), tip(&b));
    assert!(rel(tb[1], ta[1]) < 1e-8 && rel(tb[0], ta[0]) < 1e-8, "{ta:?} vs {tb:?}");
}

/// A point support as a roller: a slender beam (L/h = 100, ν = 0) pinned at x = 0 and held only vertically at
/// its other end's reference line (`at = [L, 0]`, `kind = "pinned"`, `components = ["y"]`), with a small
/// midspan load P. Reference: the simply supported Timoshenko beam, w = PL³/48EI + PL/(4κGA) with κ = 5/6
/// (Cowper 1966); tolerance 0.5% at 16 elements (measured −0.39%: each half is the 8-element cantilever of
/// [`small_tip_load_matches_timoshenko_and_converges`]). The roller holds u_y(L) exactly and leaves u_x(L) free.
#[test]
fn point_support_roller_makes_a_simply_supported_beam() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.01);
    let i = w * h.powi(3) / 12.0;
    let p = 48.0 * E * i * 1e-4 / l.powi(3);
    let reference = p * l.powi(3) / (48.0 * E * i) + p * l / (4.0 * (5.0 / 6.0) * (E / 2.0) * w * h);
    let beam = planar_beam(l, h, w, 16, 1, KernelChoice::Auto)
        .pin(Boundary::XStart)
        .pin_point([l, 0.0], &[Axis::Y])
        .point_load([0.5 * l, 0.0], [0.0, -p])
        .probe("mid", [0.5 * l, 0.0])
        .probe("end", [l, 0.0]);
    let report = run(&beam);
    let (mid, end) = (&report.probes[0].displacement, &report.probes[1].displacement);
    let err = rel(-mid[1], reference);
    println!("midspan {:.6e} vs {reference:.6e} (error {err:.3e}); end u = {end:?}", -mid[1]);
    assert!(err < 5e-3, "error {err:.3e}");
    assert!(end[1].abs() <= 1e-12 * reference, "the roller holds u_y: {end:?}");
}

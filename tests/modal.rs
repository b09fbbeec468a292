//! Modal analysis (`analysis.kind = "modal"`, K_r φ = ω² M_r φ) against beam, plate and laminate theory, the
//! pre-stressed modes of an axially loaded beam, connection type 1 against type 2, and the stability diagnostics.
//! Each test states its reference (formula and source) and its tolerance. Mesh sweeps are `#[ignore]`d.

mod common;

use common::{clt_abd, clt_narrow_beam, clt_q, clt_qbar, plate_rigidity, rel, transformed_section_ei};
use laminate_ancf::{Axis, Boundary, Connection, Continuity, Material, Plane, Problem, Solution, solve};
use std::f64::consts::PI;

const E: f64 = 2.07e11;
const RHO: f64 = 7800.0;

fn steel() -> Material {
    Material::svk("steel", E, 0.0, RHO).with_plane(Plane::Stress)
}

fn run(problem: &Problem) -> Solution {
    solve(problem).expect("solves")
}

/// Euler–Bernoulli frequency f_n = (β_n L)² √(EI / (ρA L⁴)) / 2π (Rao, *Mechanical Vibrations*, §8.5, or
/// Blevins, *Formulas for Natural Frequency and Mode Shape*, Table 8-1).
fn euler_bernoulli_hz(beta_l: f64, l: f64, ei: f64, rho_a: f64) -> f64 {
    beta_l * beta_l * (ei / (rho_a * l.powi(4))).sqrt() / (2.0 * PI)
}

/// β_n L of the clamped–free beam (cos βL cosh βL = −1) and of the free–free beam (cos βL cosh βL = 1), Blevins
/// Table 8-1.
const CANTILEVER_BETA_L: [f64; 3] = [1.875_104_069, 4.694_091_133, 7.854_757_438];
const FREE_BETA_L: [f64; 3] = [4.730_040_745, 7.853_204_624, 10.995_607_838];

/// A planar steel beam L × h (width w) of `n` elements, modal with `modes` modes.
fn beam(l: f64, h: f64, w: f64, n: usize, modes: usize) -> Problem {
    Problem::beam2d(l, w, n).layer(h, steel()).modal(modes)
}

/// Slender cantilever (L/h = 100, ν = 0, 32 elements): the first three bending frequencies within 0.5% of
/// Euler–Bernoulli (the Timoshenko correction at L/h = 100 is < 0.1% for mode 3); the method is stated and no
/// mode is zero.
#[test]
fn cantilever_matches_euler_bernoulli() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.02);
    let solution = run(&beam(l, h, w, 32, 4).clamp(Boundary::XStart).probe("tip", [l, 0.0]));
    let modal = solution.modal().expect("a modal result");
    let f = solution.frequencies_hz();
    assert_eq!(f.len(), 4);
    let (ei, rho_a) = (E * w * h.powi(3) / 12.0, RHO * w * h);
    for (n, beta) in CANTILEVER_BETA_L.iter().enumerate() {
        let reference = euler_bernoulli_hz(*beta, l, ei, rho_a);
        println!(
            "cantilever mode {}: {:.4} Hz, Euler–Bernoulli {reference:.4} Hz, {:+.3}%",
            n + 1,
            f[n],
            100.0 * (f[n] / reference - 1.0)
        );
        assert!(rel(f[n], reference) < 5e-3, "mode {}: {} vs {reference}", n + 1, f[n]);
    }
    assert_eq!(modal.zero_modes, 0);
    assert_eq!(modal.method, "dense");
    // the tip moves transversely in a bending mode, and the shape is the full raw coordinate vector
    let tip = &modal.modes[0].probes[0].1;
    assert!(tip[1].abs() > 100.0 * tip[0].abs(), "{tip:?}");
    assert_eq!(solution.mode_shape(0).map(<[f64]>::len), Some(solution.report().raw_coordinates));
    let at_tip = solution.mode_displacement_at(0, &[l, 0.0]).unwrap().unwrap();
    assert!(rel(at_tip[1], tip[1]) < 1e-12);
    let diagnostics = solution.diagnostics();
    assert_eq!(diagnostics.zero_energy_modes.map(|z| z.count), Some(0));
    let summary = solution.report().summary();
    assert!(
        summary.contains("mode 1") && summary.contains("dense") && summary.contains("0 zero-frequency"),
        "{summary}"
    );
    let json = solution.report().to_json();
    assert_eq!(json["frequencies_hz"].as_array().map(Vec::len), Some(4));
    assert_eq!(json["modes"][2]["frequency_hz"], json["frequencies_hz"][2]);
    assert_eq!(json["modal"]["method"], "dense");
    assert_eq!(json["diagnostics"]["zero_energy_modes"], 0);
}

/// Free–free beam (no supports; L/h = 100, 32 elements): the three planar rigid-body modes come out at ≈ 0 Hz and
/// are counted (zero_modes = 3, no zero-energy mode beyond them), then the first three flexible modes within 0.5%
/// of Euler–Bernoulli (free–free β_n L). The rigid modes are exact null vectors of K_r, deflated and reported at
/// 0 Hz (a direct solve left the rigid rotation at 0.77 Hz from round-off). The sparse method (160 elements, above
/// the dense limit) agrees.
#[test]
fn free_free_beam_has_three_rigid_modes_then_euler_bernoulli() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.02);
    let (ei, rho_a) = (E * w * h.powi(3) / 12.0, RHO * w * h);
    for n in [32, 160] {
        let solution = run(&beam(l, h, w, n, 6));
        let modal = solution.modal().expect("modal");
        let f = solution.frequencies_hz();
        println!("free-free, {n} elements ({}): {f:.4?}", modal.method);
        assert_eq!(modal.zero_modes, 3, "{f:?}");
        assert!(f[..3].iter().all(|&x| x == 0.0), "{f:?}"); // deflated: exact null vectors
        for (k, beta) in FREE_BETA_L.iter().enumerate() {
            let reference = euler_bernoulli_hz(*beta, l, ei, rho_a);
            assert!(rel(f[3 + k], reference) < 5e-3, "{n} elements, mode {}: {} vs {reference}", k + 1, f[3 + k]);
        }
        let z = solution.diagnostics().zero_energy_modes.expect("computed");
        assert_eq!((z.count, z.free_rigid_modes), (0, 3));
        assert!(
            solution.notices().iter().any(|n| n.contains("free body: 3 rigid-body mode")),
            "{:?}",
            solution.notices()
        );
        if n == 160 {
            assert_eq!(modal.method, "shift-invert subspace iteration");
        }
    }
}

/// Timoshenko frequency of a simply supported beam, mode n (Han, Benaroya & Wei, J. Sound Vib. 225 (1999),
/// eq. 41): with α = nπ/L the smaller root ω² of
/// (κGA α² − ρA ω²)(EI α² + κGA − ρI ω²) = (κGA α)².
fn timoshenko_simply_supported_hz(n: usize, l: f64, e: f64, g: f64, kappa: f64, rho: f64, a: f64, i: f64) -> f64 {
    let alpha = n as f64 * PI / l;
    let (s, b) = (kappa * g * a, e * i * alpha * alpha);
    // (s α² − ρA x)(b + s − ρI x) − s² α² = 0 → ρA ρI x² − (ρA (b + s) + ρI s α²) x + s α² b = 0
    let (qa, qb, qc) = (rho * a * rho * i, -(rho * a * (b + s) + rho * i * s * alpha * alpha), s * alpha * alpha * b);
    let x = (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    x.sqrt() / (2.0 * PI)
}

/// Thick simply supported beam (L/h = 5, ν = 0, 32 elements; pinned at x = 0 and a roller at x = L on the
/// reference line): the first three bending frequencies against Timoshenko beam theory (shear and rotary
/// inertia) within 0.5%, with κ = 1: the ANCF section does not warp (r_y is constant over it), so its shear strain
/// is constant through the thickness and carries the full shear stiffness G A. Cowper's κ = 5/6 is 0.6–3% lower
/// (printed), Euler–Bernoulli 4–30% higher (asserted > 2%: the test sees shear and rotary inertia). The bending
/// modes are picked by their motion at x = 0.3 L (axial and thickness modes of a thick beam lie among them).
#[test]
fn thick_beam_matches_timoshenko() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.2, 0.1);
    let solution = run(&beam(l, h, w, 32, 10)
        .pin(Boundary::XStart)
        .pin_point([l, 0.0], &[Axis::Y])
        .probe("quarter", [0.3 * l, 0.0]));
    let modal = solution.modal().expect("modal");
    let bending: Vec<f64> = modal
        .modes
        .iter()
        .filter(|m| {
            let u = &m.probes[0].1;
            u[1].abs() > u[0].abs()
        })
        .map(|m| m.frequency_hz)
        .collect();
    let (a, i) = (w * h, w * h.powi(3) / 12.0);
    for n in 1..=3 {
        let timoshenko = timoshenko_simply_supported_hz(n, l, E, E / 2.0, 1.0, RHO, a, i);
        let cowper = timoshenko_simply_supported_hz(n, l, E, E / 2.0, 5.0 / 6.0, RHO, a, i);
        let eb = (n as f64 * PI / l).powi(2) * (E * i / (RHO * a)).sqrt() / (2.0 * PI);
        let f = bending[n - 1];
        let pct = |r: f64| 100.0 * (f / r - 1.0);
        println!(
            "thick SS beam mode {n}: {f:.2} Hz, Timoshenko κ = 1 {timoshenko:.2} ({:+.3}%), κ = 5/6 {cowper:.2} ({:+.2}%), \
             Euler–Bernoulli {eb:.2} ({:+.2}%)",
            pct(timoshenko),
            pct(cowper),
            pct(eb)
        );
        assert!(rel(f, timoshenko) < 5e-3, "mode {n}: {f} vs Timoshenko {timoshenko}");
        assert!(rel(f, eb) > 2e-2, "mode {n} should differ visibly from Euler–Bernoulli");
    }
}

/// Two-layer cantilever (aluminium under steel, ν = 0, L/h = 50, 32 elements, type 1 C1): the first three
/// frequencies against Euler–Bernoulli with the CLT narrow-beam stiffness EI = b / d11 (Reddy §4.2; for isotropic
/// plies with ν = 0 equal to the transformed section, Gere & Timoshenko §6.2, checked here) and ρA = Σ ρ_k b h_k,
/// within 0.5%.
#[test]
fn laminated_cantilever_matches_clt_beam() {
    let (l, w, h): (f64, f64, f64) = (1.0, 0.02, 0.01);
    let aluminium = Material::svk("aluminium", 7.0e10, 0.0, 2700.0).with_plane(Plane::Stress);
    let problem = Problem::beam2d(l, w, 32).layer(h, aluminium).layer(h, steel()).modal(3).clamp(Boundary::XStart);
    let solution = run(&problem);
    let f = solution.frequencies_hz();
    let plies: Vec<(f64, common::Mat3)> =
        [7.0e10, E].iter().map(|&e| (h, clt_qbar(&clt_q(e, e, 0.0, e / 2.0), 0.0))).collect();
    let (a, b, d) = clt_abd(&plies);
    let ei = w * clt_narrow_beam(&a, &b, &d);
    assert!(rel(ei, transformed_section_ei(&[(h, 7.0e10), (h, E)], w).0) < 1e-12);
    let rho_a = w * h * (2700.0 + RHO);
    for (n, beta) in CANTILEVER_BETA_L.iter().enumerate() {
        let reference = euler_bernoulli_hz(*beta, l, ei, rho_a);
        println!(
            "laminated cantilever mode {}: {:.4} Hz, CLT beam {reference:.4} Hz ({:+.3}%)",
            n + 1,
            f[n],
            100.0 * (f[n] / reference - 1.0)
        );
        assert!(rel(f[n], reference) < 5e-3, "mode {}: {} vs {reference}", n + 1, f[n]);
    }
}

/// The first four frequencies of a simply supported square steel plate (a/t = 100, ν = 0.3, `poisson_split`) on an
/// n × n mesh, and Kirchhoff plate theory's f_mn = (π/2)(m² + n²)/a² √(D/(ρt)) (Leissa, *Vibration of Plates*,
/// NASA SP-160 (1969), §4.1, eq. 4.19) for (1,1), (1,2), (2,1), (2,2).
fn ss_plate(n: usize) -> (Vec<f64>, [f64; 4]) {
    let (a, t, nu): (f64, f64, f64) = (1.0, 0.01, 0.3);
    let steel = Material::svk("steel", E, nu, RHO);
    let mut problem = Problem::plate(a, a, [n, n]).layer(t, steel).modal(4);
    for edge in [Boundary::XStart, Boundary::XEnd, Boundary::YStart, Boundary::YEnd] {
        problem = problem.simply_support(edge);
    }
    let solution = run(&problem);
    let f = solution.frequencies_hz();
    let d = plate_rigidity(E, t, nu);
    let leissa = |m: f64, n: f64| PI / 2.0 * (m * m + n * n) / (a * a) * (d / (RHO * t)).sqrt();
    let reference = [leissa(1.0, 1.0), leissa(1.0, 2.0), leissa(2.0, 1.0), leissa(2.0, 2.0)];
    let errors: Vec<String> =
        f.iter().zip(&reference).map(|(f, r)| format!("{:+.3}%", 100.0 * (f / r - 1.0))).collect();
    println!(
        "SS plate {n}x{n} ({}, {} dofs): {f:.3?} Hz, Leissa {reference:.3?}: {}",
        solution.modal().unwrap().method,
        solution.report().dofs,
        errors.join(", ")
    );
    (f, reference)
}

/// Simply supported square plate on 12 × 12 elements against Leissa (see [`ss_plate`]): mode (1,1) within 1%, the
/// double (1,2)/(2,1) within 2.5% (both equal to 1e-9: the mesh is symmetric), (2,2) within 4.5% — too stiff, the
/// error falling with the mesh (`#[ignore]`d sweep `ss_plate_convergence`: docs/validation.md).
#[test]
fn simply_supported_square_plate_matches_leissa() {
    let (f, reference) = ss_plate(12);
    for (k, tolerance) in [1e-2, 2.5e-2, 2.5e-2, 4.5e-2].iter().enumerate() {
        assert!(rel(f[k], reference[k]) < *tolerance, "mode {}: {} vs {}", k + 1, f[k], reference[k]);
        assert!(f[k] > reference[k], "mode {}: the plate elements are stiff, not soft", k + 1);
    }
    assert!(rel(f[1], f[2]) < 1e-9, "{f:?}");
}

/// The square plate's mesh sweep: 8, 16, 24 elements per side (printed for docs/validation.md).
#[test]
#[ignore]
fn ss_plate_convergence() {
    let errors: Vec<f64> = [8, 16, 24]
        .iter()
        .map(|&n| {
            let (f, r) = ss_plate(n);
            rel(f[0], r[0])
        })
        .collect();
    assert!(errors[2] < errors[1] && errors[1] < errors[0], "{errors:?}");
}

/// A graphite/epoxy-like ply (Reddy, *Mechanics of Laminated Composite Plates and Shells*, 2nd ed., material 2
/// of Table 6.5.1 scaled: E1/E2 = 25, G12 = G13 = 0.5 E2, G23 = 0.2 E2, ν12 = 0.25).
fn ply() -> Material {
    let e2 = 1.0e10;
    Material::orthotropic("ply", [25.0 * e2, e2, e2], [0.25, 0.25, 0.25], [0.5 * e2, 0.5 * e2, 0.2 * e2], 1600.0)
}

/// Simply supported square cross-ply [0/90/0] plate (a/t = 100, 12 × 12 elements): the fundamental frequency
/// against the CLT Navier solution of a specially orthotropic plate (Reddy 2004, §5.3 eq. 5.3.9 / Whitney 1987):
/// ω₁₁² = π⁴ [D11 + 2(D12 + 2 D66) + D22] / (ρ t a⁴), D from the ply stiffnesses, within 2%.
#[test]
fn cross_ply_plate_matches_clt_navier() {
    let (a, t): (f64, f64) = (1.0, 0.01);
    let hk = t / 3.0;
    let mut problem =
        Problem::plate(a, a, [12, 12]).ply(hk, ply(), 0.0).ply(hk, ply(), 90.0).ply(hk, ply(), 0.0).modal(2);
    for edge in [Boundary::XStart, Boundary::XEnd, Boundary::YStart, Boundary::YEnd] {
        problem = problem.simply_support(edge);
    }
    let solution = run(&problem);
    let f = solution.frequencies_hz();
    let e2 = 1.0e10;
    let q = clt_q(25.0 * e2, e2, 0.25, 0.5 * e2);
    let plies: Vec<(f64, common::Mat3)> = [0.0, 90.0, 0.0].iter().map(|&th| (hk, clt_qbar(&q, th))).collect();
    let (_, _, d) = clt_abd(&plies);
    let omega2 = |m: f64, n: f64| {
        PI.powi(4) * (d[0][0] * m.powi(4) + 2.0 * (d[0][1] + 2.0 * d[2][2]) * m * m * n * n + d[1][1] * n.powi(4))
            / (1600.0 * t * a.powi(4))
    };
    let reference = [omega2(1.0, 1.0).sqrt() / (2.0 * PI), omega2(1.0, 2.0).sqrt() / (2.0 * PI)];
    println!("[0/90/0] SS plate: {f:.4?}, CLT Navier (1,1), (1,2): {reference:.4?}");
    assert!(rel(f[0], reference[0]) < 2e-2, "{} vs {}", f[0], reference[0]);
    assert!(rel(f[1], reference[1]) < 3e-2, "{} vs {}", f[1], reference[1]);
}

/// Axially loaded simply supported beam (L/h = 100, 32 elements; pinned at x = 0, a roller at x = L, the axial
/// force at the roller), `prestress = true`: the first frequency follows f₁²(P) = f₁²(0)(1 + P/P_E) with
/// P_E = π² EI/L² (Euler; e.g. Blevins Table 8-1 note, Bokaian 1988): tension stiffens, compression softens, and the
/// extrapolated zero of f₁² (the buckling load) is P_E within 0.5%; at 0.95 P_E, f₁² has fallen below 6%.
#[test]
fn prestressed_beam_stiffens_in_tension_and_softens_to_buckling() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.02);
    let ei = E * w * h.powi(3) / 12.0;
    let p_euler = PI * PI * ei / (l * l);
    let lambda1 = |p: f64| {
        let problem = beam(l, h, w, 32, 1)
            .prestress(true)
            .load_steps(1)
            .pin(Boundary::XStart)
            .pin_point([l, 0.0], &[Axis::Y])
            .point_load([l, 0.0], [p, 0.0]);
        let solution = run(&problem);
        assert!(solution.modal().unwrap().prestress);
        assert_eq!(solution.diagnostics().newton_history.len(), 1);
        solution.frequencies_hz()[0].powi(2)
    };
    let base = lambda1(0.0);
    for ratio in [0.5, -0.5] {
        let got = lambda1(ratio * p_euler) / base;
        println!("P = {ratio:+} P_E: f1²/f1²(0) = {got:.5}, theory {:.5}", 1.0 + ratio);
        assert!((got - (1.0 + ratio)).abs() < 5e-3, "P = {ratio} P_E: {got}");
    }
    let half = lambda1(-0.5 * p_euler);
    let p_critical = 0.5 * p_euler * base / (base - half);
    println!(
        "extrapolated buckling load {p_critical:.6e} N, Euler {p_euler:.6e} N ({:+.3}%)",
        100.0 * (p_critical / p_euler - 1.0)
    );
    assert!(rel(p_critical, p_euler) < 5e-3);
    let near = lambda1(-0.95 * p_euler) / base;
    assert!(near < 0.06 && near > 0.0, "f1² at 0.95 P_E: {near}");
}

/// Connection type 1 vs type 2 on the same laminate and mesh (three layers steel/aluminium/steel, L/h = 10, 8
/// elements, cantilever), C1 and C0: the DOF counts are equal, the frequencies are not (Orzechowski & Frączek:
/// "significantly different linear modal results"). Prints the table of docs/validation.md.
#[test]
fn connection_types_1_and_2_give_different_modes() {
    let (l, w, hk) = (1.0, 0.05, 1.0 / 30.0);
    let aluminium = Material::svk("aluminium", 7.0e10, 0.0, 2700.0).with_plane(Plane::Stress);
    for continuity in [Continuity::C1, Continuity::C0] {
        let modes = |connection: Connection| {
            let problem = Problem::beam2d(l, w, 8)
                .layer(hk, steel())
                .layer(hk, aluminium.clone())
                .layer(hk, steel())
                .connection(connection)
                .continuity(continuity)
                .modal(6)
                .clamp(Boundary::XStart);
            let s = run(&problem);
            (s.report().dofs, s.frequencies_hz())
        };
        let (dofs1, f1) = modes(Connection::Type1);
        let (dofs2, f2) = modes(Connection::Type2);
        assert_eq!(dofs1, dofs2, "{continuity:?}");
        println!("{continuity:?}, {dofs1} dofs: | mode | type 1 (Hz) | type 2 (Hz) | difference |");
        let mut largest = 0.0f64;
        for (k, (a, b)) in f1.iter().zip(&f2).enumerate() {
            let d = (b / a - 1.0) * 100.0;
            largest = largest.max(d.abs());
            println!("| {} | {a:.2} | {b:.2} | {d:+.2}% |", k + 1);
        }
        assert!(largest > 1.0, "{continuity:?}: type 1 and type 2 agree to {largest}%");
    }
}

/// A modal scene reads `modes` and `prestress`, and a static scene refuses them, naming the key.
#[test]
fn modal_scene_keys() {
    let problem = laminate_ancf::scene::load_file(std::path::Path::new("scenes/cantilever_modal.toml")).expect("reads");
    assert_eq!(problem.analysis.kind, laminate_ancf::AnalysisKind::Modal);
    let solution = laminate_ancf::solve_named(&problem, "cantilever_modal.toml").expect("solves");
    assert_eq!(solution.frequencies_hz().len(), problem.analysis.modes);
    let text = std::fs::read_to_string("scenes/cantilever.toml")
        .unwrap()
        .replace("kind = \"static\"", "kind = \"static\"\nmodes = 3");
    let err = laminate_ancf::scene::load_str(&text, "s.toml").expect_err("modes is modal only").to_string();
    assert!(err.contains("analysis.modes") && err.contains("modal"), "{err}");
    let text = std::fs::read_to_string("scenes/cantilever.toml")
        .unwrap()
        .replace("kind = \"static\"", "kind = \"modal\"\nmodes = 0");
    let err = laminate_ancf::scene::load_str(&text, "s.toml").expect_err("0 modes").to_string();
    assert!(err.contains("analysis.modes"), "{err}");
    let massless =
        Problem::beam2d(1.0, 0.1, 4).layer(0.1, Material::svk("m", E, 0.0, 0.0)).clamp(Boundary::XStart).modal(2);
    let err = solve(&massless).expect_err("no mass").to_string();
    assert!(err.contains("body.layers[0].material") && err.contains("density"), "{err}");
}

/// Diagnostics of an ordinary static cantilever: no zero-energy mode, a finite condition estimate below 1/ε,
/// and the Newton history — one converged attempt per load step, residuals falling to the converged one.
#[test]
fn static_cantilever_diagnostics() {
    let problem = Problem::beam2d(1.0, 0.02, 16)
        .layer(0.02, steel())
        .clamp(Boundary::XStart)
        .point_load([1.0, 0.0], [0.0, -1000.0])
        .load_steps(3);
    let solution = run(&problem);
    let d = solution.diagnostics();
    let z = d.zero_energy_modes.expect("computed");
    assert_eq!((z.count, z.complete, z.free_rigid_modes), (0, true, 0));
    let kappa = d.tangent_condition.expect("computed");
    println!("cantilever: κ₁ ≈ {kappa:.3e}");
    assert!(kappa > 1e3 && kappa < laminate_ancf::report::CONDITION_LIMIT, "{kappa}");
    assert_eq!(d.newton_history.len(), 3);
    for attempt in &d.newton_history {
        assert!(attempt.converged && attempt.residuals.len() >= 2);
        assert!(attempt.residuals.last().unwrap() < &(1e-6 * attempt.residuals[0]), "{attempt:?}");
    }
    assert!(!solution.notices().iter().any(|n| n.contains("UNRELIABLE")), "{:?}", solution.notices());
    let json = solution.report().to_json();
    assert_eq!(json["diagnostics"]["newton_history"].as_array().map(Vec::len), Some(3));
    assert!(json["diagnostics"]["tangent_condition"].as_f64().is_some());
    assert!(solution.report().summary().contains("diagnostics  zero-energy modes 0"));
}

/// Mesh convergence of the cantilever frequencies (printed for docs/validation.md).
#[test]
#[ignore]
fn cantilever_frequency_convergence() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.02);
    let (ei, rho_a) = (E * w * h.powi(3) / 12.0, RHO * w * h);
    for n in [4, 8, 16, 32, 64] {
        let f = run(&beam(l, h, w, n, 3).clamp(Boundary::XStart)).frequencies_hz();
        let errors: Vec<String> = CANTILEVER_BETA_L
            .iter()
            .zip(&f)
            .map(|(b, f)| format!("{:+.4}%", 100.0 * (f / euler_bernoulli_hz(*b, l, ei, rho_a) - 1.0)))
            .collect();
        println!("{n:3} elements: {}", errors.join(", "));
    }
}

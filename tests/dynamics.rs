//! Dynamic analysis (`analysis.kind = "dynamic"`): generalized-α and central difference against exact
//! solutions and balances. Each test states its reference and tolerance; the flexible pendulum's full mesh and
//! time-step study is `#[ignore]`d (a fast subset runs).

use laminate_ancf::{
    Boundary, DynamicResult, Integrator, Material, Plane, Problem, Solution, TimeFunction, scene, solve,
};

const E: f64 = 2.07e11;
const RHO: f64 = 7800.0;

fn steel() -> Material {
    Material::svk("steel", E, 0.0, RHO).with_plane(Plane::Stress)
}

fn run(problem: &Problem) -> Solution {
    solve(problem).expect("solves")
}

fn dynamic(s: &Solution) -> &DynamicResult {
    s.dynamic().expect("a dynamic analysis")
}

/// A steel cantilever, L = 1 m, h = 0.01 m, b = 0.02 m, 4 elements (24 dofs), with a tip load applied
/// suddenly at t = 0 (constant afterwards): it vibrates about its static deflection.
fn step_loaded_cantilever(force: f64) -> Problem {
    Problem::beam2d(1.0, 0.02, 4)
        .layer(0.01, steel())
        .clamp(Boundary::XStart)
        .point_load([1.0, 0.0], [0.0, force])
        .probe("tip", [1.0, 0.0])
}

/// Total energy T + U + V − W + D at each output time.
fn totals(d: &DynamicResult) -> Vec<f64> {
    d.energy.iter().map(|e| e.total()).collect()
}

/// ρ∞ = 1 (the trapezoidal rule) conserves energy: a cantilever under a suddenly applied tip load, 10⁴ steps of
/// 1e-4 s (≈ 8 periods of the first mode, 8.2 Hz). Reference: T + U − W = 0 at every output time (it starts at
/// rest in the reference state; W = F·u_tip exactly for a constant load). Tolerance: 1e-8 of the largest strain
/// energy (observed 8e-10: what is left is the Newton tolerance and the nonlinearity of the trapezoidal rule).
#[test]
fn rho_inf_one_conserves_energy_over_ten_thousand_steps() {
    let problem =
        step_loaded_cantilever(-1.0).dynamic(1.0, 1e-4).integrator(Integrator::GeneralizedAlpha, 1.0).output_every(50);
    let s = run(&problem);
    let d = dynamic(&s);
    assert_eq!(d.steps, 10_000);
    let u_max = d.energy.iter().map(|e| e.strain).fold(0.0, f64::max);
    assert!(u_max > 0.0);
    let drift = totals(d).iter().fold(0.0f64, |m, t| m.max(t.abs()));
    eprintln!("rho_inf = 1: drift {drift:e} J of U_max {u_max:e} J");
    assert!(drift <= 1e-8 * u_max, "drift {drift:e} of U_max {u_max:e}");
    // The work of a constant load is F · u_tip at every output.
    for (e, u) in d.energy.iter().zip(&s.probe_history("tip").unwrap().displacement) {
        assert!((e.external_work - (-1.0) * u[1]).abs() <= 1e-9 * u_max.max(e.external_work.abs()), "{e:?}");
    }
}

/// ρ∞ < 1 dissipates: the same cantilever with ρ∞ = 0.5 and a coarse step (h = T₁/25): the total energy
/// sampled every half period of the first mode never rises (tolerance 1e-9 U_max) and has lost more than 1% of
/// the maximum strain energy after 20 periods (ρ∞ = 0.5 damps the first mode at this step by ≈ 0.3 % per
/// period, Chung & Hulbert 1993, Fig. 3).
#[test]
fn rho_inf_below_one_decays_monotonically() {
    let period = 1.0 / 8.2;
    let h = period / 25.0;
    let problem = step_loaded_cantilever(-1.0)
        .dynamic(20.0 * period, h)
        .integrator(Integrator::GeneralizedAlpha, 0.5)
        .output_every(12);
    let s = run(&problem);
    let d = dynamic(&s);
    let u_max = d.energy.iter().map(|e| e.strain).fold(0.0, f64::max);
    let t = totals(d);
    for w in t.windows(2) {
        assert!(w[1] <= w[0] + 1e-9 * u_max, "energy rose: {} → {}", w[0], w[1]);
    }
    let lost = -t.last().unwrap();
    eprintln!("rho_inf = 0.5: lost {lost:e} J of U_max {u_max:e} J");
    assert!(lost > 0.01 * u_max, "lost {lost:e} of {u_max:e}");
}

/// A free body under gravity falls at g exactly: a free steel beam (no supports) released from rest, every
/// material point at u = ½ g t² (generalized-α integrates a constant acceleration exactly: Newmark's
/// displacement update is exact for quadratics), and the work of gravity balances the kinetic energy, T + V = 0
/// (no strain). Tolerance 1e-9 relative.
#[test]
fn a_free_body_under_gravity_accelerates_at_g() {
    let g = -9.81;
    let problem = Problem::beam2d(1.0, 0.02, 2)
        .layer(0.01, steel())
        .gravity([0.0, g])
        .probe("tip", [1.0, 0.0])
        .probe("mid", [0.5, 0.004])
        .dynamic(0.1, 1e-3)
        .integrator(Integrator::GeneralizedAlpha, 0.8)
        .output_every(10);
    let s = run(&problem);
    let d = dynamic(&s);
    for name in ["tip", "mid"] {
        let history = s.probe_history(name).unwrap();
        for (t, u) in d.time.iter().zip(&history.displacement) {
            let exact = 0.5 * g * t * t;
            assert!((u[1] - exact).abs() <= 1e-9 * exact.abs().max(1e-12), "{name} at {t}: {} vs {exact}", u[1]);
            assert!(u[0].abs() <= 1e-9 * exact.abs().max(1e-12), "{name}: ux = {}", u[0]);
        }
    }
    for e in &d.energy {
        assert!((e.kinetic + e.potential).abs() <= 1e-9 * e.kinetic.max(1e-12), "{e:?}");
        assert!(e.strain.abs() <= 1e-9 * e.kinetic.max(1e-12), "{e:?}");
    }
}

/// The initial velocity is the exact rigid rotation of positions and gradients: a beam spinning about its
/// pinned end at ω has T = ½ I ω², I = ρ b (h L³/3 + h³ L/12) (the rectangle's polar moment about the end
/// midpoint). Tolerance 1e-12 relative (the ANCF mass matrix integrates the linear velocity field exactly).
#[test]
fn the_initial_rotation_has_the_kinetic_energy_of_a_rigid_body() {
    let (l, h, b, omega) = (1.0, 0.01, 0.02, 3.0);
    let problem = Problem::beam2d(l, b, 3)
        .layer(h, steel())
        .pin_point([0.0, 0.0], &[])
        .initial_velocity([0.0, 0.0, omega], [0.0, 0.0])
        .dynamic(1e-4, 1e-4);
    let s = run(&problem);
    let t0 = dynamic(&s).energy[0].kinetic;
    let inertia = RHO * b * (h * l.powi(3) / 3.0 + h.powi(3) * l / 12.0);
    let exact = 0.5 * inertia * omega * omega;
    assert!((t0 - exact).abs() <= 1e-12 * exact, "{t0} vs {exact}");
}

/// Zero crossings of `u − mean(u)` (linearly interpolated), from the second one on.
fn period_of(time: &[f64], u: &[f64]) -> f64 {
    let mean = u.iter().sum::<f64>() / u.len() as f64;
    let mut crossings = Vec::new();
    for i in 1..u.len() {
        let (a, b) = (u[i - 1] - mean, u[i] - mean);
        if a < 0.0 && b >= 0.0 {
            crossings.push(time[i - 1] + (time[i] - time[i - 1]) * a / (a - b));
        }
    }
    assert!(crossings.len() >= 3, "{crossings:?}");
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// A linear cantilever's free vibration has the period of its first mode: the tip under a small suddenly
/// applied load (16 elements) oscillates with the frequency the modal analysis of the same model gives.
/// Reference: `analysis.kind = "modal"` on the same mesh; ρ∞ = 1 and h = T₁/400 leave a period error of
/// (ω h)²/12 ≈ 2e-5. Tolerance 0.2 % (the higher modes shift the mean crossings slightly).
#[test]
fn the_free_vibration_period_is_the_first_modal_period() {
    let base = Problem::beam2d(1.0, 0.02, 16).layer(0.01, steel()).clamp(Boundary::XStart).probe("tip", [1.0, 0.0]);
    let f1 = run(&base.clone().modal(1)).frequencies_hz()[0];
    let period = 1.0 / f1;
    let problem = base
        .point_load([1.0, 0.0], [0.0, -1e-3])
        .dynamic(6.0 * period, period / 400.0)
        .integrator(Integrator::GeneralizedAlpha, 1.0);
    let s = run(&problem);
    let d = dynamic(&s);
    let u: Vec<f64> = s.probe_history("tip").unwrap().displacement.iter().map(|u| u[1]).collect();
    let measured = period_of(&d.time, &u);
    eprintln!("period {measured} s vs modal {period} s ({:e} relative)", measured / period - 1.0);
    assert!((measured - period).abs() <= 2e-3 * period, "{measured} vs {period} s");
}

/// Central difference above its critical step stops before running, naming the step and the limit; below it,
/// it agrees with generalized-α (ρ∞ = 1) on the tip history to 0.1 % of the largest tip displacement (observed 3e-5) (both
/// second order; the explicit step is far below the first period, so both are converged).
#[test]
fn central_difference_checks_its_critical_step_and_agrees_below_it() {
    let base = || step_loaded_cantilever(-1.0);
    let probe = base().dynamic(1e-3, 1e-3).integrator(Integrator::CentralDifference, 1.0);
    let err = solve(&probe).expect_err("far above the critical step").to_string();
    assert!(err.contains("analysis.time_step") && err.contains("critical step"), "{err}");
    let limit: f64 = err
        .split("2/ω_max = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("the limit is named: {err}"));
    assert!(limit > 0.0 && limit < 1e-3);
    eprintln!("central difference limit {limit:e} s");
    let end = 2000.0 * 0.9 * limit;
    let explicit =
        run(&base().dynamic(end, 0.9 * limit).integrator(Integrator::CentralDifference, 1.0).output_every(100));
    let implicit =
        run(&base().dynamic(end, 0.9 * limit).integrator(Integrator::GeneralizedAlpha, 1.0).output_every(100));
    let (a, b) = (explicit.probe_history("tip").unwrap(), implicit.probe_history("tip").unwrap());
    let scale = b.displacement.iter().map(|u| u[1].abs()).fold(0.0, f64::max);
    assert!(scale > 0.0);
    let worst = a.displacement.iter().zip(&b.displacement).map(|(x, y)| (x[1] - y[1]).abs()).fold(0.0, f64::max);
    eprintln!("central difference vs generalized-alpha: {:e} of {scale:e}", worst / scale);
    for (x, y) in a.displacement.iter().zip(&b.displacement) {
        assert!((x[1] - y[1]).abs() <= 1e-3 * scale, "{} vs {}", x[1], y[1]);
    }
    // Just above the limit the check still refuses.
    let above =
        solve(&base().dynamic(1.01 * limit * 10.0, 1.01 * limit).integrator(Integrator::CentralDifference, 1.0));
    assert!(above.is_err());
}

/// A ramped load does work ∫ F(t) · u̇ dt: with a slow ramp (10 first periods) the cantilever follows the
/// static deflection quasi-statically, so at the end the tip is within 2 % of the static solution under the
/// full load (observed 1.2 %: the remaining oscillation), and the energy balance holds to 1e-6 of U (observed
/// 3e-11; the trapezoidal work of a time-varying load is second-order accurate).
#[test]
fn a_slow_ramp_reaches_the_static_deflection() {
    let period = 1.0 / 8.2;
    let static_tip = run(&step_loaded_cantilever(-1.0)).probe("tip").unwrap().displacement[1];
    let problem = step_loaded_cantilever(-1.0)
        .time_function(TimeFunction::Ramp { ramp_time: 10.0 * period })
        .dynamic(11.0 * period, period / 100.0)
        .integrator(Integrator::GeneralizedAlpha, 1.0)
        .output_every(10);
    let s = run(&problem);
    let d = dynamic(&s);
    let tip = s.probe_history("tip").unwrap().displacement.last().unwrap()[1];
    eprintln!(
        "ramp: tip {tip:e} vs static {static_tip:e}; worst balance {:e} of U",
        d.energy.iter().map(|e| e.total().abs()).fold(0.0, f64::max)
            / d.energy.iter().map(|e| e.strain).fold(0.0, f64::max)
    );
    assert!((tip - static_tip).abs() <= 0.02 * static_tip.abs(), "{tip} vs {static_tip}");
    let u_max = d.energy.iter().map(|e| e.strain).fold(0.0, f64::max);
    for e in &d.energy {
        assert!(e.total().abs() <= 1e-6 * u_max, "{e:?}");
    }
}

/// The flexible pendulum (scenes/flexible_pendulum.toml) runs from its scene, and the work of gravity balances
/// the kinetic and strain energy: with ρ∞ = 1, T + U + V stays within 0.05 % of the largest kinetic energy over
/// 0.5 s, the fall through ≈ 1 m (observed 8e-5). The JSON carries the contract keys.
#[test]
fn the_flexible_pendulum_balances_the_work_of_gravity() {
    let text = std::fs::read_to_string("scenes/flexible_pendulum.toml").unwrap();
    let text = text.replace("end_time = 1.0 ", "end_time = 0.5 ").replace("rho_inf = 0.8", "rho_inf = 1.0");
    let problem = scene::load_str(&text, "flexible_pendulum.toml").expect("scene");
    let s = laminate_ancf::solve_named(&problem, "flexible_pendulum.toml").expect("runs");
    let d = dynamic(&s);
    let t_max = d.energy.iter().map(|e| e.kinetic).fold(0.0, f64::max);
    assert!(t_max > 1.0);
    eprintln!(
        "pendulum: worst |T+U+V| {:e} of T_max {t_max:e}",
        d.energy.iter().map(|e| e.total().abs()).fold(0.0, f64::max)
    );
    for e in &d.energy {
        assert!(e.total().abs() <= 5e-4 * t_max, "{e:?}");
    }
    let json = s.report().to_json();
    for key in ["time", "displacement"] {
        assert!(json["probes"]["tip"][key].is_array(), "probes.tip.{key}");
    }
    for key in ["time", "kinetic", "strain", "potential", "external_work"] {
        assert!(json["energy"][key].is_array(), "energy.{key}");
    }
}

/// The pendulum's tip position at t = `at` for `elements` elements and step `h` (ρ∞ = 0.8 as in the scene).
fn pendulum_tip(elements: usize, h: f64, end: f64) -> Vec<f64> {
    let text = std::fs::read_to_string("scenes/flexible_pendulum.toml").unwrap();
    let mut problem = scene::load_str(&text, "flexible_pendulum.toml").expect("scene");
    problem.body.elements = laminate_ancf::Elements::Count(elements);
    problem.analysis.dynamic.time_step = h;
    problem.analysis.dynamic.end_time = end;
    problem.analysis.dynamic.output_every = 1_000_000;
    let s = run(&problem);
    let u = s.probe_history("tip").unwrap().displacement.last().unwrap().clone();
    vec![1.2 + u[0], u[1]]
}

/// Convergence of the pendulum's tip position at t = 0.4 s (a fast subset of the study below): halving the
/// mesh size changes it less from 8 to 16 elements than from 4 to 8, and halving the step from 1e-3 to 5e-4 s
/// changes it by less than 1 mm.
#[test]
fn the_pendulum_tip_converges_with_mesh_and_step() {
    let end = 0.4;
    let dist = |a: &[f64], b: &[f64]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let (p4, p8, p16) = (pendulum_tip(4, 1e-3, end), pendulum_tip(8, 1e-3, end), pendulum_tip(16, 1e-3, end));
    eprintln!("pendulum at {end} s: 4 {p4:?}, 8 {p8:?}, 16 {p16:?}");
    assert!(dist(&p16, &p8) < dist(&p8, &p4), "{p4:?} {p8:?} {p16:?}");
    let half = pendulum_tip(8, 5e-4, end);
    eprintln!("pendulum at {end} s, h/2: {half:?}");
    assert!(dist(&half, &p8) < 1e-3, "{half:?} vs {p8:?}");
}

/// The full study (docs/validation.md, "Dynamic analysis"): the tip position at t = 0.5 and 1 s for 4 … 32
/// elements and steps 2e-3 … 2.5e-4 s. Prints the table.
#[test]
#[ignore = "the full convergence study (minutes)"]
fn pendulum_convergence_study() {
    for end in [0.5, 1.0] {
        for elements in [4, 8, 16, 32] {
            let p = pendulum_tip(elements, 5e-4, end);
            println!("t = {end} s, {elements:>2} elements, h = 5e-4 s: tip ({:+.5}, {:+.5}) m", p[0], p[1]);
        }
        for h in [2e-3, 1e-3, 5e-4, 2.5e-4] {
            let p = pendulum_tip(16, h, end);
            println!("t = {end} s, 16 elements, h = {h:e} s: tip ({:+.5}, {:+.5}) m", p[0], p[1]);
        }
    }
}

/// `ancf run SCENE --json OUT --csv OUT`: the CSV has a header and one row per output time (101 for the
/// pendulum scene: t = 0 and every 10 of 1000 steps), matching the JSON's `probes.tip.time`; `--csv` on a
/// static scene is a usage error (exit 2).
#[test]
fn the_command_line_writes_the_histories_as_csv() {
    let dir = std::env::temp_dir().join(format!("ancf-dynamics-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (json, csv) = (dir.join("p.json"), dir.join("p.csv"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["run", "scenes/flexible_pendulum.toml", "--json"])
        .arg(&json)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time,tip.ux,tip.uy,kinetic,strain,potential,external_work,damping,total");
    assert_eq!(lines.len(), 1 + 101);
    let value: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(value["probes"]["tip"]["time"].as_array().unwrap().len(), 101);
    assert_eq!(value["analysis"], "dynamic");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["run", "scenes/cantilever.toml", "--csv"])
        .arg(dir.join("s.csv"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--csv"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Adaptive step reduction: the pendulum with a step of 0.05 s and at most 4 Newton iterations per step fails at
/// the nominal step, is halved where needed (cuts > 0, smallest step below the nominal one) and still reaches
/// t = 1 s; with no halving allowed and one iteration, the error names the time, the time step and the reason.
#[test]
fn a_failing_step_is_halved_and_giving_up_names_time_and_step() {
    let text = std::fs::read_to_string("scenes/flexible_pendulum.toml").unwrap();
    let mut problem = scene::load_str(&text, "flexible_pendulum.toml").expect("scene");
    problem.analysis.dynamic.time_step = 0.05;
    problem.analysis.max_iterations = 4;
    let s = run(&problem);
    let d = dynamic(&s);
    assert!(d.cuts > 0 && d.smallest_step < 0.05, "{} cuts, smallest {}", d.cuts, d.smallest_step);
    assert_eq!(*d.time.last().unwrap(), 1.0);
    problem.analysis.dynamic.time_step = 0.01;
    problem.analysis.dynamic.max_cuts = 0;
    problem.analysis.max_iterations = 1;
    let err = solve(&problem).expect_err("one iteration is not enough").to_string();
    assert!(err.contains("t = 0.000000e0 s") && err.contains("time step 1") && err.contains("Newton"), "{err}");
}

/// Every element and layout through the shared pipeline: a free beam3d, a free plate and a free three-layer
/// beam2d laminate (connection type 2, continuity C0: layers tied at points) fall under gravity at g exactly,
/// u = ½ g t² at a probe (tolerance 1e-9 relative), with T + V = 0.
#[test]
fn every_element_and_layout_falls_at_g() {
    use laminate_ancf::{Connection, Continuity};
    let g = 9.81;
    let aluminium = Material::svk("aluminium", 7.0e10, 0.3, 2700.0);
    let steel3d = Material::svk("steel", E, 0.0, RHO);
    let cases = [
        (
            Problem::beam3d(1.0, 0.02, 2)
                .layer(0.01, steel3d.clone())
                .gravity([0.0, 0.0, -g])
                .probe("p", [1.0, 0.0, 0.0]),
            2,
        ),
        (Problem::plate(0.5, 0.4, [2, 2]).layer(0.01, steel3d).gravity([0.0, 0.0, -g]).probe("p", [0.5, 0.4, 0.0]), 2),
        (
            Problem::beam2d(1.0, 0.02, 3)
                .layer(0.004, steel())
                .layer(0.004, aluminium.with_plane(Plane::Stress))
                .layer(0.004, steel())
                .connection(Connection::Type2)
                .continuity(Continuity::C0)
                .gravity([0.0, -g])
                .probe("p", [1.0, 0.006]),
            1,
        ),
    ];
    for (problem, axis) in cases {
        let s = run(&problem.dynamic(0.05, 1e-3).integrator(Integrator::GeneralizedAlpha, 0.8).output_every(25));
        let d = dynamic(&s);
        for (t, u) in d.time.iter().zip(&s.probe_history("p").unwrap().displacement) {
            let exact = -0.5 * g * t * t;
            assert!((u[axis] - exact).abs() <= 1e-9 * exact.abs().max(1e-12), "{} at {t}: {u:?}", s.report().element);
        }
        for e in &d.energy {
            assert!((e.kinetic + e.potential).abs() <= 1e-9 * e.kinetic.max(1e-12), "{e:?}");
        }
    }
}

/// Mass-proportional Rayleigh damping C = α M decays every mode as exp(−α t / 2) (ζ_n ω_n = α/2): the tip's
/// oscillation about the static deflection of the step-loaded cantilever shrinks between its first and its
/// last peak by exp(−α Δt_peaks / 2), α = 2 /s (tolerance 0.5 %, observed 0.09 %: the higher modes ride on the
/// peaks), and the
/// balance T + U − W + D holds to 1e-7 of U_max (observed 1e-8 at h = T₁/200; ρ∞ = 1: the dissipation Δqᵀ C v̄
/// is the scheme's own, what is left is the trapezoidal rule's error on the nonlinear elastic force).
#[test]
fn rayleigh_damping_decays_as_exp_minus_alpha_t_over_two() {
    let alpha = 2.0;
    let static_tip = run(&step_loaded_cantilever(-1.0)).probe("tip").unwrap().displacement[1];
    let period = 1.0 / 8.2;
    let problem = step_loaded_cantilever(-1.0)
        .dynamic(8.0 * period, period / 200.0)
        .integrator(Integrator::GeneralizedAlpha, 1.0)
        .rayleigh(alpha, 0.0);
    let s = run(&problem);
    let d = dynamic(&s);
    let u: Vec<f64> = s.probe_history("tip").unwrap().displacement.iter().map(|u| u[1] - static_tip).collect();
    // The largest deviation in the first and in the last period.
    let argmax = |from: f64, to: f64| {
        (0..u.len()).filter(|&i| d.time[i] >= from && d.time[i] <= to).fold(None, |b: Option<usize>, i| match b {
            Some(j) if u[j] >= u[i] => Some(j),
            _ => Some(i),
        })
    };
    let (first, last) = (argmax(0.0, period).unwrap(), argmax(7.0 * period, 8.0 * period).unwrap());
    let ratio = u[last] / u[first];
    let exact = (-alpha * (d.time[last] - d.time[first]) / 2.0).exp();
    eprintln!("rayleigh: amplitude ratio {ratio} vs exp(-alpha dt / 2) = {exact}");
    assert!((ratio - exact).abs() <= 0.005 * exact, "{ratio} vs {exact}");
    let u_max = d.energy.iter().map(|e| e.strain).fold(0.0, f64::max);
    assert!(d.energy.last().unwrap().damping > 0.1 * u_max);
    for e in &d.energy {
        assert!(e.total().abs() <= 1e-7 * u_max, "{e:?}");
    }
}

/// Bad dynamic input gets an error naming its key: a record of output states too large for memory, an initial
/// velocity the supports forbid, a time function on gravity, ρ∞ out of range, dynamic keys in a static scene,
/// a missing time step.
#[test]
fn bad_dynamic_input_names_its_key() {
    let text = std::fs::read_to_string("scenes/flexible_pendulum.toml").unwrap();
    let key_of = |text: &str| -> String {
        let err = scene::load_str(text, "p.toml").and_then(|p| laminate_ancf::solve_named(&p, "p.toml").map(|_| ()));
        match err {
            Err(laminate_ancf::Error::SceneValue { key, .. }) => key,
            other => panic!("{other:?}"),
        }
    };
    let huge = text.replace("end_time = 1.0 ", "end_time = 1.0e5 ").replace("output_every = 10 ", "output_every = 1 ");
    assert_eq!(key_of(&huge), "analysis.output_every");
    let translating = text.replace("velocity = [0.0, 0.0]", "velocity = [1.0, 0.0]");
    assert_eq!(key_of(&translating), "initial");
    let timed_gravity = text.replace(
        "acceleration = [0.0, -9.81]",
        "acceleration = [0.0, -9.81]\ntime_function = \"ramp\"\nramp_time = 1.0",
    );
    assert_eq!(key_of(&timed_gravity), "loads[0].time_function");
    assert_eq!(key_of(&text.replace("rho_inf = 0.8", "rho_inf = 1.5")), "analysis.rho_inf");
    let static_scene = text.replace("kind = \"dynamic\"", "kind = \"static\"");
    assert_eq!(key_of(&static_scene), "analysis.end_time");
    assert_eq!(key_of(&text.replace("time_step = 1.0e-3 ", "")), "analysis.time_step");
}

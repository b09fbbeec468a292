//! Property tests over random models built through the Problem API (proptest, shrinking to a small failing
//! model): element (beam2d, beam3d, plate), layers (1–3: isotropic SVK or orthotropic plies at any angle),
//! connection, continuity and layer elements, straight or curved beams, supports, point loads and gravity.
//!
//! - generated == generic: the same model with `kernel = "auto"` (generated where this build's catalogue has
//!   the combination) and `"generic"` either both fail or both solve to the same state, to round-off
//!   ([`SAME_STATE`]), and [`kernels_needed`] (`ancf kernels`) names the kernel the run used;
//! - any model, also with values a user may get wrong (zero, negative or NaN sizes and constants, probes outside
//!   the body, huge loads, missing supports), solves or fails with an [`Error`], never a panic;
//! - the solution does not depend on the thread count: 1 and 2 assembly threads give bit-identical states
//!   (models with colour groups large enough to be split between threads).
//!
//! Sizes are bounded so that a case solves in milliseconds; `PROPTEST_CASES` raises the case count.

use std::panic::{AssertUnwindSafe, catch_unwind};

use laminate_ancf::{
    BodyKind, Boundary, Connection, Continuity, Error, KernelChoice, KernelUsed, LayerElements, Material, Plane,
    Problem, Solution, kernels_needed, solve,
};
use proptest::prelude::*;

/// One layer: thickness (m), its law, fibre angle (degrees).
#[derive(Clone, Debug)]
struct LayerSpec {
    thickness: f64,
    law: Law,
    angle: f64,
}

#[derive(Clone, Debug)]
enum Law {
    Svk {
        youngs_modulus: f64,
        poisson_ratio: f64,
    },
    /// A carbon/epoxy ply (Jones' T300/5208 constants) with its moduli scaled.
    Ply {
        scale: f64,
    },
}

/// A random model, in the terms of the Problem API.
#[derive(Clone, Debug)]
struct Model {
    kind: BodyKind,
    length: f64,
    width: f64,
    elements: [usize; 2],
    layers: Vec<LayerSpec>,
    plane_strain: bool,
    radius: Option<f64>,
    connection: Connection,
    continuity: Continuity,
    layer_elements: LayerElements,
    /// Which support case (see [`Model::problem`]).
    supports: usize,
    /// Transverse load (at the tip of a cantilever, else at mid-length) as a fraction of the load that bends the body by its length (≈ P L² / (3 E I)).
    load: f64,
    gravity: bool,
    load_steps: usize,
}

fn layer() -> impl Strategy<Value = LayerSpec> {
    let svk = (1e9..2e11f64, 0.0..0.45f64).prop_map(|(e, nu)| Law::Svk { youngs_modulus: e, poisson_ratio: nu });
    let ply = (0.05..1.0f64).prop_map(|scale| Law::Ply { scale });
    (0.002..0.01f64, prop_oneof![svk, ply], -90.0..90.0f64).prop_map(|(thickness, law, angle)| LayerSpec {
        thickness,
        law,
        angle,
    })
}

fn kind() -> impl Strategy<Value = BodyKind> {
    prop_oneof![
        Just(BodyKind::Beam2d),
        Just(BodyKind::Beam2d3q),
        Just(BodyKind::Beam3d),
        Just(BodyKind::Beam3d3q),
        Just(BodyKind::Plate)
    ]
}

prop_compose! {
    /// A model of `kind` with `beam_elements` elements along a beam (plates: 1–3 × 1–3).
    fn model_of(kind: BodyKind, beam_elements: std::ops::RangeInclusive<usize>)(
        length in 0.2..2.0f64,
        aspect in 0.05..0.5f64,
        n in beam_elements,
        plate in [1..=3usize, 1..=3usize],
        layers in prop::collection::vec(layer(), 1..=3),
        plane_strain in any::<bool>(),
        curved in prop::option::weighted(0.25, 1.0..4.0f64),
        connection in prop_oneof![Just(Connection::Type1), Just(Connection::Type2)],
        continuity in prop_oneof![Just(Continuity::C1), Just(Continuity::C0)],
        layer_elements in prop_oneof![
            3 => Just(LayerElements::Auto), 1 => Just(LayerElements::Separate), 1 => Just(LayerElements::Combined)
        ],
        supports in 0..3usize,
        load in (0.005..0.05f64, any::<bool>()).prop_map(|(f, down)| if down { -f } else { f }),
        gravity in any::<bool>(),
        load_steps in 1..=2usize,
    ) -> Model {
        let elements = if kind == BodyKind::Plate { plate } else { [n, 1] };
        let radius = curved.filter(|_| kind != BodyKind::Plate).map(|r| r * length);
        Model {
            kind, length, width: aspect * length, elements, layers, plane_strain, radius, connection, continuity,
            layer_elements, supports, load, gravity, load_steps,
        }
    }
}

fn model() -> impl Strategy<Value = Model> {
    kind().prop_flat_map(|kind| model_of(kind, 1..=6))
}

impl Model {
    /// The model as a Problem with `kernel` and `threads`, probed at the tip and mid-length.
    fn problem(&self, kernel: KernelChoice, threads: usize) -> Problem {
        let (l, w) = (self.length, self.width);
        let mut problem = match self.kind {
            BodyKind::Beam2d => Problem::beam2d(l, w, self.elements[0]),
            BodyKind::Beam2d3q => Problem::beam2d3q(l, w, self.elements[0]),
            BodyKind::Beam3d => Problem::beam3d(l, w, self.elements[0]),
            BodyKind::Beam3d3q => Problem::beam3d3q(l, w, self.elements[0]),
            BodyKind::Plate => Problem::plate(l, w, self.elements),
        };
        for (i, layer) in self.layers.iter().enumerate() {
            let name = format!("m{i}");
            let mut material = match layer.law {
                Law::Svk { youngs_modulus, poisson_ratio } => Material::svk(name, youngs_modulus, poisson_ratio, 1e3),
                Law::Ply { scale } => Material::orthotropic(
                    name,
                    [181e9 * scale, 10.3e9 * scale, 10.3e9 * scale],
                    [0.28, 0.28, 0.4],
                    [7.17e9 * scale, 7.17e9 * scale, 3.68e9 * scale],
                    1.6e3,
                ),
            };
            if self.kind.dimension() == 2 {
                material = material.with_plane(if self.plane_strain { Plane::Strain } else { Plane::Stress });
            }
            problem = problem.ply(layer.thickness, material, layer.angle);
        }
        if let Some(radius) = self.radius {
            problem = problem.curved(radius);
        }
        problem = problem.connection(self.connection).continuity(self.continuity).layer_elements(self.layer_elements);
        problem = match (self.kind, self.supports) {
            (BodyKind::Plate, 1) => [Boundary::XStart, Boundary::XEnd, Boundary::YStart, Boundary::YEnd]
                .into_iter()
                .fold(problem, |p, edge| p.simply_support(edge)),
            (_, 0) => problem.clamp(Boundary::XStart),
            (_, 1) => problem.pin(Boundary::XStart).pin(Boundary::XEnd),
            _ => problem.clamp(Boundary::XStart).clamp(Boundary::XEnd),
        };
        // The load that bends a cantilever of the softest layer's modulus by its length: P = 3 E I / L².
        let thickness: f64 = self.layers.iter().map(|l| l.thickness).sum();
        let softest = self.layers.iter().map(|l| l.law.bending_modulus()).fold(f64::INFINITY, f64::min);
        let force = self.load * 3.0 * softest * w * thickness.powi(3) / 12.0 / (l * l);
        let (tip, mid, f, g) = match self.kind {
            BodyKind::Beam2d | BodyKind::Beam2d3q => {
                (vec![l, 0.0], vec![0.5 * l, 0.0], vec![0.0, force], vec![0.0, -9.81])
            }
            BodyKind::Beam3d | BodyKind::Beam3d3q => {
                (vec![l, 0.0, 0.0], vec![0.5 * l, 0.0, 0.0], vec![0.0, force, 0.5 * force], vec![0.0, -9.81, 0.0])
            }
            BodyKind::Plate => {
                (vec![l, 0.5 * w, 0.0], vec![0.5 * l, 0.5 * w, 0.0], vec![0.0, 0.0, force], vec![0.0, 0.0, -9.81])
            }
        };
        // A cantilever is loaded at its tip, a body held at both ends (or all edges) at mid-length.
        let loaded = if self.supports == 0 { tip.clone() } else { mid.clone() };
        problem = problem.point_load(loaded, f);
        if self.gravity {
            problem = problem.gravity(g);
        }
        problem.probe("tip", tip).probe("mid", mid).kernel(kernel).threads(threads).load_steps(self.load_steps)
    }
}

impl Law {
    /// The axial modulus the load scale uses.
    fn bending_modulus(&self) -> f64 {
        match *self {
            Law::Svk { youngs_modulus, .. } => youngs_modulus,
            Law::Ply { scale } => 10.3e9 * scale,
        }
    }
}

/// Solves `problem`, turning a panic into a test failure that names the model.
fn solve_no_panic(problem: &Problem) -> Result<Result<Solution, Error>, TestCaseError> {
    catch_unwind(AssertUnwindSafe(|| solve(problem)))
        .map_err(|panic| TestCaseError::fail(format!("solve panicked: {}", panic_message(&panic))))
}

fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(no message)".into())
}

/// max |a − b| / max |b| over two vectors of the same model, `floor` the smallest scale.
fn relative_difference(a: &[f64], b: &[f64], floor: f64) -> f64 {
    let scale = b.iter().fold(floor, |m, v| m.max(v.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// How far the generated and generic kernels' solves of one model may differ: max |Δu| / max |u| over the nodal
/// displacements. Both Newton solves stop at ‖R‖ ≤ 1e-12 ‖F‖; what remains is the kernels' round-off (they agree
/// to 1e-12 per evaluation, tests/kernels.rs), which the small strains of these models amplify: a Green–Lagrange
/// strain r_x·r_x − 1 of size ε carries an absolute error of ~1e-16, relative 1e-16/ε, and slender bodies (axial
/// to bending stiffness (L/h)² up to 10⁵ here) multiply it again. Measured: at most 2.0e-8 over 400 cases with
/// loads of 0.5–5 % of the bending scale, 1.1e-7 with loads down to zero.
const SAME_STATE: f64 = 1e-6;

/// The nodal displacements e − e0 of a solution.
fn displacements(solution: &Solution) -> Vec<f64> {
    solution.coordinates().iter().zip(solution.reference_coordinates()).map(|(e, e0)| e - e0).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn generated_and_generic_kernels_solve_to_the_same_state(model in model()) {
        let auto = solve_no_panic(&model.problem(KernelChoice::Auto, 1).tolerance(1e-12))?;
        let generic = solve_no_panic(&model.problem(KernelChoice::Generic, 1).tolerance(1e-12))?;
        match (auto, generic) {
            (Ok(a), Ok(b)) => {
                // `ancf kernels` names the kernel the run used and whether it was generated.
                let needs = kernels_needed(&model.problem(KernelChoice::Auto, 1), "model").expect("it solved");
                prop_assert_eq!(&needs[0].key.to_string(), &a.report().kernel_name);
                prop_assert_eq!(needs[0].generated, a.report().kernel == KernelUsed::Generated);
                prop_assert_eq!(a.coordinates().len(), b.coordinates().len());
                // Relative to the largest displacement, at least 1e-9 of the body's size: where the load path is
                // held (a one-element plate simply supported on all four edges, its nodes all on the edges) or
                // the load is near zero, both answers are round-off of the coordinates (ε·|e| ≈ 2e-16 of the
                // size, times the conditioning), and SAME_STATE × floor = 1e-15 of the size is a few ulps of
                // them. A 1e-12 floor asked for 1e-18 of the size, below the coordinates' resolution: such a
                // plate failed with |Δu| = 1.3e-18 m on a 0.2 m body, both kernels giving u ≈ 1e-17 m.
                let floor = 1e-9 * b.reference_coordinates().iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let (ua, ub) = (displacements(&a), displacements(&b));
                let difference = relative_difference(&ua, &ub, floor);
                prop_assert!(difference <= SAME_STATE, "kernel {} ({:?}): states differ by {difference:e}",
                    a.report().kernel_name, a.report().kernel);
                for (pa, pb) in a.probes().iter().zip(b.probes()) {
                    // Relative to the body's largest displacement too (a probe may sit on a support).
                    let largest = ub.iter().fold(floor, |m, v| m.max(v.abs()));
                    let probe = relative_difference(&pa.displacement, &pb.displacement, largest);
                    prop_assert!(probe <= SAME_STATE, "probe {}: {probe:e}", pa.name);
                }
            }
            (Err(_), Err(_)) => {}
            (a, b) => prop_assert!(false, "auto {:?} but generic {:?}", a.err(), b.err()),
        }
    }

    #[test]
    fn any_model_solves_or_fails_with_an_error(model in model(), wild in wild()) {
        let problem = wild.apply(model.problem(KernelChoice::Auto, 1));
        if let Err(e) = solve_no_panic(&problem)? {
            prop_assert!(!e.to_string().is_empty());
        }
    }

    #[test]
    fn one_and_two_threads_give_bit_identical_states(model in model_of(BodyKind::Beam2d, 34..=40)) {
        let one = solve_no_panic(&model.problem(KernelChoice::Auto, 1))?;
        let two = solve_no_panic(&model.problem(KernelChoice::Auto, 2))?;
        match (one, two) {
            (Ok(a), Ok(b)) => {
                prop_assert_eq!(a.coordinates(), b.coordinates());
                prop_assert_eq!(a.probes(), b.probes());
                prop_assert_eq!(a.report().newton_iterations, b.report().newton_iterations);
            }
            (Err(a), Err(b)) => prop_assert_eq!(a.to_string(), b.to_string()),
            (a, b) => prop_assert!(false, "1 thread {:?} but 2 threads {:?}", a.err(), b.err()),
        }
    }
}

/// A value a user may get wrong, put into an otherwise valid model.
#[derive(Clone, Debug)]
enum Wild {
    None,
    Thickness(usize, f64),
    YoungsModulus(f64),
    PoissonRatio(f64),
    Length(f64),
    Width(f64),
    Radius(f64),
    Elements(usize),
    ProbeAt(f64),
    LoadScale(f64),
    NoSupports,
    LoadSteps(usize),
    Tolerance(f64),
    Threads(usize),
}

fn odd_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(-1.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e-300),
        Just(1e300),
        Just(f64::MAX),
        -10.0..10.0f64,
    ]
}

fn wild() -> impl Strategy<Value = Wild> {
    prop_oneof![
        2 => Just(Wild::None),
        1 => (0..3usize, odd_number()).prop_map(|(i, v)| Wild::Thickness(i, v)),
        1 => odd_number().prop_map(Wild::YoungsModulus),
        1 => prop_oneof![odd_number(), -1.5..0.7f64, Just(0.5), Just(-1.0), Just(0.4999999)].prop_map(Wild::PoissonRatio),
        1 => odd_number().prop_map(Wild::Length),
        1 => odd_number().prop_map(Wild::Width),
        1 => odd_number().prop_map(Wild::Radius),
        1 => prop_oneof![Just(0usize), Just(usize::MAX)].prop_map(Wild::Elements),
        1 => odd_number().prop_map(Wild::ProbeAt),
        1 => prop_oneof![Just(1e3), Just(1e9), Just(f64::NAN), Just(-1e6)].prop_map(Wild::LoadScale),
        1 => Just(Wild::NoSupports),
        1 => prop_oneof![Just(0usize), Just(usize::MAX)].prop_map(Wild::LoadSteps),
        1 => odd_number().prop_map(Wild::Tolerance),
        1 => prop_oneof![Just(0usize), Just(3), Just(64)].prop_map(Wild::Threads),
    ]
}

impl Wild {
    /// `problem` with this value put in (sizes that would make a huge model are not applied).
    fn apply(&self, mut problem: Problem) -> Problem {
        use laminate_ancf::{Elements, Load, MaterialLaw};
        let layers = &mut problem.body.layup.layers;
        match *self {
            Wild::None => {}
            Wild::Thickness(i, v) => {
                let n = layers.len();
                layers[i % n].thickness = v;
            }
            Wild::YoungsModulus(v) => match &mut layers[0].material.law {
                MaterialLaw::Svk { youngs_modulus, .. } => *youngs_modulus = v,
                MaterialLaw::Orthotropic { youngs_modulus, .. } => youngs_modulus[1] = v,
                _ => {}
            },
            Wild::PoissonRatio(v) => match &mut layers[0].material.law {
                MaterialLaw::Svk { poisson_ratio, .. } => *poisson_ratio = v,
                MaterialLaw::Orthotropic { poisson_ratio, .. } => poisson_ratio[0] = v,
                _ => {}
            },
            Wild::Length(v) => problem.body.length = v,
            Wild::Width(v) => problem.body.width = v,
            Wild::Radius(v) => problem.body.radius = Some(v),
            Wild::Elements(n) => {
                problem.body.elements = match problem.body.elements {
                    Elements::Count(_) => Elements::Count(n),
                    Elements::Grid([_, ny]) => Elements::Grid([n, ny]),
                }
            }
            Wild::ProbeAt(v) => problem.probes[0].at[0] = v,
            Wild::LoadScale(s) => {
                for load in &mut problem.loads {
                    if let Load::Point { force, .. } = load {
                        force.iter_mut().for_each(|f| *f *= s);
                    }
                }
            }
            Wild::NoSupports => problem.supports.clear(),
            Wild::LoadSteps(n) => problem.analysis.load_steps = n,
            Wild::Tolerance(v) => problem.analysis.tolerance = Some(v),
            Wild::Threads(n) => problem.analysis.threads = Some(n),
        }
        problem
    }
}

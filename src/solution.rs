//! Solving a [`Problem`]: [`solve`] and the [`Solution`] it returns.

use std::path::Path;

use ancf_runtime::interpolation::derivative_weights;
use ancf_runtime::problem::{AnalysisKind, Body, BodyKind, CODE_SOURCE, Elements, Problem};
use ancf_runtime::report::{Diagnostics, DynamicResult, ModalResult, ProbeHistory, ProbeResult, Report};
use ancf_runtime::solver::SolveTiming;
use ancf_runtime::vtk::{VtkFiles, VtkWriter};
use ancf_runtime::{DisplacementField, Error, SolvedState};

/// Validates and solves `problem` (built in code, or read from a scene with [`crate::scene::load_str`] /
/// [`crate::scene::load_file`]). Errors name the problem as `<problem>`; use [`solve_named`] to name it after
/// its scene file.
///
/// ```
/// use laminate_ancf::{Boundary, Material, Problem, solve};
///
/// let steel = Material::svk("steel", 2.0e11, 0.0, 0.0);
/// let problem = Problem::beam2d(1.0, 0.02, 16)
///     .layer(0.02, steel)
///     .clamp(Boundary::XStart)
///     .point_load([1.0, 0.0], [0.0, -1.0])
///     .probe("tip", [1.0, 0.0]);
/// let solution = solve(&problem)?;
/// let tip = solution.probe("tip").expect("probe").displacement[1];
/// // Euler–Bernoulli: δ = P L³ / (3 E I), I = b h³ / 12 (L/h = 50, small load: within 1%)
/// let reference = 1.0 / (3.0 * 2.0e11 * 0.02 * 0.02f64.powi(3) / 12.0);
/// assert!((-tip - reference).abs() < 1e-2 * reference);
/// # Ok::<(), laminate_ancf::Error>(())
/// ```
pub fn solve(problem: &Problem) -> Result<Solution, Error> {
    solve_named(problem, CODE_SOURCE)
}

/// [`solve`] with `source` (e.g. a scene's file name) naming the problem in errors and in the report.
pub fn solve_named(problem: &Problem, source: &str) -> Result<Solution, Error> {
    solve_with_progress(problem, source, &mut |_, _| {})
}

/// [`solve_named`], calling `progress(t, end_time)` after every step of a dynamic analysis (e.g. to drive a
/// progress bar).
pub fn solve_with_progress(
    problem: &Problem,
    source: &str,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<Solution, Error> {
    let (report, SolvedState { coordinates, reference, field, mode_shapes, time_states }) =
        ancf_runtime::run_with_progress(problem, source, progress)?;
    let zeros = vec![0.0; coordinates.len()];
    Ok(Solution {
        report,
        body: problem.body.clone(),
        analysis: problem.analysis.kind,
        source: source.to_owned(),
        coordinates,
        reference,
        field,
        zeros,
        mode_shapes,
        time_states,
    })
}

/// The result of [`solve`]: the [`Report`] (probe results, counts, timing, notices) and the full nodal state,
/// with which the position, gradients and strain of any material point can be evaluated.
///
/// Material points are given as in the problem: [x, y] for beam2d, [x, y, z] otherwise, curved bodies with the
/// arc length first. Matrices are row-major `dim × dim` (`m[i][j]`, i the global component, j the material
/// coordinate).
pub struct Solution {
    report: Report,
    body: Body,
    analysis: AnalysisKind,
    source: String,
    coordinates: Vec<f64>,
    reference: Vec<f64>,
    field: DisplacementField,
    zeros: Vec<f64>,
    mode_shapes: Vec<Vec<f64>>,
    time_states: Vec<(f64, Vec<f64>)>,
}

impl std::fmt::Debug for Solution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solution").field("report", &self.report).finish_non_exhaustive()
    }
}

impl Solution {
    /// The report: probes, element/coordinate/constraint counts, kernel, load steps, timing, notices.
    pub fn report(&self) -> &Report {
        &self.report
    }

    /// The report, consuming the solution.
    pub fn into_report(self) -> Report {
        self.report
    }

    /// The probe named `name`, if the problem has one.
    pub fn probe(&self, name: &str) -> Option<&ProbeResult> {
        self.report.probes.iter().find(|p| p.name == name)
    }

    /// Every probe, in the problem's order.
    pub fn probes(&self) -> &[ProbeResult] {
        &self.report.probes
    }

    /// Notices of the run (a generic-kernel fallback, redundant constraint rows dropped, …).
    pub fn notices(&self) -> &[String] {
        &self.report.notices
    }

    /// Time spent per phase of the solve (kernels, assembly, factorisation, other).
    pub fn timing(&self) -> &SolveTiming {
        &self.report.timing
    }

    /// Stability diagnostics: zero-energy modes at the reference state, the tangent's condition estimate, the
    /// Newton residual history (unreliable results are also named in [`Solution::notices`]).
    pub fn diagnostics(&self) -> &Diagnostics {
        &self.report.diagnostics
    }

    /// A modal analysis (`analysis.kind = "modal"`): the modes, the eigen method and the zero-mode count.
    pub fn modal(&self) -> Option<&ModalResult> {
        self.report.modal.as_ref()
    }

    /// A modal analysis: the frequencies in Hz, ascending (empty for a static analysis).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.report.modal.as_ref().map(ModalResult::frequencies_hz).unwrap_or_default()
    }

    /// A dynamic analysis (`analysis.kind = "dynamic"`): the integrator, the probes' time histories and the
    /// energies at every output time.
    pub fn dynamic(&self) -> Option<&DynamicResult> {
        self.report.dynamic.as_ref()
    }

    /// A dynamic analysis: the output times, s (empty otherwise).
    pub fn times(&self) -> &[f64] {
        self.report.dynamic.as_ref().map_or(&[], |d| d.time.as_slice())
    }

    /// A dynamic analysis: the time history of the probe named `name`.
    pub fn probe_history(&self, name: &str) -> Option<&ProbeHistory> {
        self.report.dynamic.as_ref()?.probes.iter().find(|p| p.name == name)
    }

    /// A dynamic analysis: (t, raw coordinates e) at every output time, for writers of time series (e.g. VTK);
    /// the layout of [`Solution::coordinates`].
    pub fn time_states(&self) -> &[(f64, Vec<f64>)] {
        &self.time_states
    }

    /// A dynamic analysis: the displacement of material point `at` at every output time.
    pub fn displacement_history_at(&self, at: &[f64]) -> Result<Vec<Vec<f64>>, Error> {
        self.body.check_point(at, "point")?;
        Ok(self.time_states.iter().map(|(_, e)| (self.field)(e, at)).collect())
    }

    /// A modal analysis: mode `i`'s shape (0 = lowest) as the full raw nodal coordinates δe (every layer's nodes,
    /// the layout of [`Solution::coordinates`]), M-orthonormal, its largest reduced coordinate positive.
    pub fn mode_shape(&self, i: usize) -> Option<&[f64]> {
        self.mode_shapes.get(i).map(Vec::as_slice)
    }

    /// A modal analysis: the displacement of the material point `at` in mode `i`'s shape (the field is linear in
    /// the coordinates, so this is the shape's δu at the point). An error if `at` is not a point of the body,
    /// `None` if there is no mode `i`.
    pub fn mode_displacement_at(&self, i: usize, at: &[f64]) -> Result<Option<Vec<f64>>, Error> {
        self.body.check_point(at, "point")?;
        Ok(self.mode_shapes.get(i).map(|shape| {
            let shifted: Vec<f64> = self.reference.iter().zip(shape).map(|(a, b)| a + b).collect();
            (self.field)(&shifted, at)
        }))
    }

    /// Writes the solution as VTK files into the directory `dir` (created if missing) for ParaView: a static
    /// analysis as `static.pvd` with the reference state (timestep 0) and the solved state (timestep 1), a modal
    /// one as `modal.pvd` with one dataset per mode (timestep = mode number, the shape scaled so that its largest
    /// displacement is [`ancf_runtime::vtk::MODE_AMPLITUDE`] × the body's size). Every layer is its own cells
    /// with cell data `layer`, `element` and the Green–Lagrange strain at the cell centre; point data
    /// `displacement` (docs/output.md). Errors name `output.vtk` and the path (a file in the way, a directory
    /// that cannot be written). [`solve`] itself never writes files; `ancf run` does when the scene has
    /// `[output] vtk = "DIR"`.
    ///
    /// ```
    /// use laminate_ancf::{Boundary, Material, Problem, solve};
    ///
    /// let steel = Material::svk("steel", 2.0e11, 0.3, 7800.0);
    /// let problem = Problem::beam2d(1.0, 0.02, 4)
    ///     .layer(0.01, steel.clone())
    ///     .layer(0.01, steel)
    ///     .clamp(Boundary::XStart)
    ///     .point_load([1.0, 0.0], [0.0, -10.0]);
    /// let solution = solve(&problem)?;
    /// let dir = std::env::temp_dir().join(format!("ancf-doc-vtk-{}", std::process::id()));
    /// let files = solution.write_vtk(&dir)?;
    /// assert_eq!(files.collection, dir.join("static.pvd"));
    /// assert_eq!(files.datasets, [dir.join("static_0000.vtu"), dir.join("static_0001.vtu")]);
    /// // 2 layers × 4 elements × 4 sub-cells, one quad each through a layer's thickness
    /// let text = std::fs::read_to_string(&files.datasets[1]).expect("written");
    /// assert!(text.contains("NumberOfPoints=\"68\" NumberOfCells=\"32\""));
    /// # std::fs::remove_dir_all(&dir).ok();
    /// # Ok::<(), laminate_ancf::Error>(())
    /// ```
    pub fn write_vtk(&self, dir: impl AsRef<Path>) -> Result<VtkFiles, Error> {
        let writer = VtkWriter::new(&self.body, self.field.clone(), self.reference.len(), &self.source);
        let frequencies = self.frequencies_hz();
        writer.write_run(
            dir.as_ref(),
            self.analysis,
            &self.reference,
            &self.coordinates,
            &self.mode_shapes,
            &frequencies,
            &self.time_states,
        )
    }

    /// Raw nodal coordinates e of the solved state (every layer's nodes; see [`Report::raw_coordinates`]).
    pub fn coordinates(&self) -> &[f64] {
        &self.coordinates
    }

    /// Raw nodal coordinates e0 of the reference (stress-free) state.
    pub fn reference_coordinates(&self) -> &[f64] {
        &self.reference
    }

    /// Displacement u = r − r0 of the material point `at` (m). An error if `at` is not a point of the body.
    pub fn displacement_at(&self, at: &[f64]) -> Result<Vec<f64>, Error> {
        self.body.check_point(at, "point")?;
        Ok((self.field)(&self.coordinates, at))
    }

    /// Current position r of the material point `at` (m).
    pub fn position_at(&self, at: &[f64]) -> Result<Vec<f64>, Error> {
        self.body.check_point(at, "point")?;
        Ok(self.position(&self.coordinates, at))
    }

    /// Reference position r0 of the material point `at` (m): `at` itself for a straight body, its place on the
    /// (interpolated) arc for a curved one.
    pub fn reference_position_at(&self, at: &[f64]) -> Result<Vec<f64>, Error> {
        self.body.check_point(at, "point")?;
        Ok(self.position(&self.reference, at))
    }

    /// The gradients ∂r/∂X_j of the current position with respect to the material coordinates (the ANCF
    /// gradients r_x, r_y(, r_z)): `g[i][j] = ∂r_i/∂X_j`. Evaluated exactly (up to round-off) from the
    /// element's field: each coordinate direction is sampled at four points of the element span (x; plates
    /// also y) or layer (the stacking direction; beam3d z: the width) holding `at`, on which the field is a
    /// polynomial of degree ≤ 3, and the interpolant differentiated. At a layer interface of a C0 laminate the
    /// lower layer's gradient is returned.
    pub fn gradients_at(&self, at: &[f64]) -> Result<Vec<Vec<f64>>, Error> {
        self.body.check_point(at, "point")?;
        Ok(self.gradients(&self.coordinates, at))
    }

    /// Deformation gradient F = ∂r/∂r0 = G G0⁻¹ (G the current gradients of [`Solution::gradients_at`], G0 the
    /// reference ones; a straight body has G0 = I). Beam2d: the in-plane 2 × 2 block.
    pub fn deformation_gradient_at(&self, at: &[f64]) -> Result<Vec<Vec<f64>>, Error> {
        self.body.check_point(at, "point")?;
        let g = self.gradients(&self.coordinates, at);
        let g0 = self.gradients(&self.reference, at);
        let inv = inverse(&g0).ok_or_else(|| Error::NonFinite {
            place: format!("reference gradient inverse at {at:?} (degenerate reference element)"),
        })?;
        Ok(product(&g, &inv))
    }

    /// Green–Lagrange strain E = ½ (Fᵀ F − I) at the material point `at`, in the global axes of the reference
    /// configuration (beam2d: the in-plane 2 × 2 block; `E[0][0]` is the axial strain of a straight beam).
    pub fn green_lagrange_strain_at(&self, at: &[f64]) -> Result<Vec<Vec<f64>>, Error> {
        let f = self.deformation_gradient_at(at)?;
        let n = f.len();
        Ok((0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let ftf: f64 = (0..n).map(|k| f[k][i] * f[k][j]).sum();
                        0.5 * (ftf - if i == j { 1.0 } else { 0.0 })
                    })
                    .collect()
            })
            .collect())
    }

    /// r(e, at): the field is linear in e, so r = u(e) − u(0) with u(e) = r(e) − r(e0).
    fn position(&self, e: &[f64], at: &[f64]) -> Vec<f64> {
        let u = (self.field)(e, at);
        let minus_r0 = (self.field)(&self.zeros, at);
        u.iter().zip(&minus_r0).map(|(a, b)| a - b).collect()
    }

    fn gradients(&self, e: &[f64], at: &[f64]) -> Vec<Vec<f64>> {
        let dim = at.len();
        let mut g = vec![vec![0.0; dim]; dim];
        for j in 0..dim {
            let (a, b) = self.polynomial_span(j, at[j]);
            let t: Vec<f64> = [0.125, 0.375, 0.625, 0.875].iter().map(|f| a + f * (b - a)).collect();
            let weights = derivative_weights(&t, at[j].clamp(a, b));
            for (tk, wk) in t.iter().zip(&weights) {
                let mut p = at.to_vec();
                p[j] = *tk;
                for (gi, ri) in g.iter_mut().zip(self.position(e, &p)) {
                    gi[j] += wk * ri;
                }
            }
        }
        g
    }

    /// The interval of material coordinate `axis` around `v` on which the field is one polynomial: the
    /// element span along x (plates also y), the layer along the stacking direction, the width along beam3d z.
    fn polynomial_span(&self, axis: usize, v: f64) -> (f64, f64) {
        let b = &self.body;
        let element = |size: f64, n: usize| {
            let le = size / n as f64;
            let j = ((v / le).floor().max(0.0) as usize).min(n - 1);
            (j as f64 * le, (j + 1) as f64 * le)
        };
        let layer = || {
            let interfaces = b.layup.interfaces();
            let tol = 1e-9 * b.total_thickness();
            let k = interfaces[1..].iter().position(|&top| v <= top + tol).unwrap_or(interfaces.len() - 2);
            (interfaces[k], interfaces[k + 1])
        };
        let (nx, ny) = match b.elements {
            Elements::Count(n) => (n, 1),
            Elements::Grid([nx, ny]) => (nx, ny),
        };
        match (b.kind, axis) {
            (_, 0) => element(b.length, nx),
            (BodyKind::Plate, 1) => element(b.width, ny),
            (BodyKind::Beam3d | BodyKind::Beam3d3q, 2) => (-0.5 * b.width, 0.5 * b.width),
            _ => layer(),
        }
    }
}

fn product(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    (0..n).map(|i| (0..n).map(|j| (0..n).map(|k| a[i][k] * b[k][j]).sum()).collect()).collect()
}

/// Inverse of a 2 × 2 or 3 × 3 matrix (`None` if singular or non-finite).
fn inverse(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let inv = match m.len() {
        2 => {
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            vec![vec![m[1][1] / det, -m[0][1] / det], vec![-m[1][0] / det, m[0][0] / det]]
        }
        3 => {
            let c = |i: usize, j: usize| {
                let (i1, i2, j1, j2) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
                m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
            };
            let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
            (0..3).map(|i| (0..3).map(|j| c(j, i) / det).collect()).collect()
        }
        _ => return None,
    };
    inv.iter().flatten().all(|v| v.is_finite()).then_some(inv)
}

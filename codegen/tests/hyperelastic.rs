//! The generated hyperelastic kernels (Neo-Hookean, Mooney–Rivlin × full, reduced, SRI, F-bar), compiled with
//! rustc and run: every element × law × scheme at one layer count (plus two layers, a curved reference and a
//! C0 column for Beam2D12). Checked against an energy written here from the formulas and the point sets
//! of the integration contract (`ancf_spec::Integration`), built from Gauss rules in this file — not from the
//! generator's point lists:
//!
//! * Jacobian == central finite differences of the force (relative 1e-6 of the largest entry);
//! * force == central finite differences of that energy (relative 1e-6);
//! * zero force under a rigid motion of the stress-free reference (1e-9 of the deformed force scale);
//! * SRI / F-bar with κ = 0 equal the full rule with κ = 0 (the isochoric part on the full rule, 1e-12).

use ancf_codegen::column::layer_coordinates;
use ancf_codegen::element::{LawPart, Point, point_geometry};
use ancf_codegen::expr::Graph;
use ancf_codegen::kernel::{GeneratedKernel, generate};
use ancf_codegen::quadrature::{gauss_legendre, gauss_legendre_unit};
use ancf_codegen::spec::{Element, Geometry, HEAD_PARAMS, Integration, KernelSpec, Material};
use std::io::Write;
use std::process::{Command, Stdio};

/// Layer thickness, element length (plate: a), width (plate: b).
const H: f64 = 0.08;
const L: f64 = 1.1;
const W: f64 = 0.3;

/// Constants per layer: Neo-Hookean [μ, κ], Mooney–Rivlin [c10, c01, κ]; `kappa` scales κ (0: isochoric only).
fn constants(material: Material, kappa: f64) -> Vec<f64> {
    match material {
        Material::NeoHookean => vec![1.0, 20.0 * kappa],
        _ => vec![0.4, 0.1, 20.0 * kappa],
    }
}

fn spec(element: Element, material: Material, integration: Integration, layers: usize) -> KernelSpec {
    KernelSpec { element, material, integration, layers, geometry: Geometry::Prismatic, column: None }
}

/// Every element × law × scheme (one layer; Beam2D12 also two layers, curved and as a C0 column).
fn every_spec() -> Vec<KernelSpec> {
    let mut out = Vec::new();
    for element in [Element::Beam2D12, Element::Beam3D24, Element::Beam3D3Q, Element::Plate48] {
        for material in [Material::NeoHookean, Material::MooneyRivlin] {
            for integration in [Integration::Full, Integration::Reduced, Integration::Sri, Integration::Fbar] {
                out.push(spec(element, material, integration, 1));
            }
        }
    }
    for integration in [Integration::Full, Integration::Sri, Integration::Fbar] {
        out.push(spec(Element::Beam2D12, Material::NeoHookean, integration, 2));
    }
    out.extend(special_specs());
    out
}

/// A curved reference and C0 columns.
fn special_specs() -> Vec<KernelSpec> {
    vec![
        KernelSpec {
            geometry: Geometry::General,
            ..spec(Element::Beam2D12, Material::MooneyRivlin, Integration::Fbar, 2)
        },
        KernelSpec { column: Some(1), ..spec(Element::Beam2D12, Material::NeoHookean, Integration::Sri, 2) },
        KernelSpec { column: Some(1), ..spec(Element::Beam2D12, Material::NeoHookean, Integration::Full, 2) },
    ]
}

/// The CI subset (every scheme of every element, both laws, a curved reference, C0 columns) — compiling all
/// 29 kernels takes ~40 s of CPU; [`every_combination`] runs them.
fn ci_specs() -> Vec<KernelSpec> {
    let mut out = Vec::new();
    for integration in [Integration::Full, Integration::Reduced, Integration::Sri, Integration::Fbar] {
        out.push(spec(Element::Beam2D12, Material::NeoHookean, integration, 1));
    }
    for integration in [Integration::Full, Integration::Sri, Integration::Fbar] {
        out.push(spec(Element::Beam3D24, Material::MooneyRivlin, integration, 1));
    }
    out.push(spec(Element::Beam3D24, Material::NeoHookean, Integration::Reduced, 1));
    out.push(spec(Element::Plate48, Material::NeoHookean, Integration::Full, 1));
    out.push(spec(Element::Plate48, Material::NeoHookean, Integration::Fbar, 1));
    out.extend(special_specs());
    out
}

// ---------------------------------------------------------------------------------------------------------
// The energy, independently of the generator's kernels.

/// Ψ of the issue per unit reference volume at F (3 × 3; planar elements embed F₂ with F33 = 1).
fn psi(material: Material, k: &[f64], f: &[[f64; 3]; 3], part: LawPart) -> f64 {
    let c = |a: usize, b: usize| (0..3).map(|i| f[i][a] * f[i][b]).sum::<f64>();
    let j = f[0][0] * (f[1][1] * f[2][2] - f[1][2] * f[2][1]) - f[0][1] * (f[1][0] * f[2][2] - f[1][2] * f[2][0])
        + f[0][2] * (f[1][0] * f[2][1] - f[1][1] * f[2][0]);
    let tr = c(0, 0) + c(1, 1) + c(2, 2);
    let tr2: f64 = (0..3).flat_map(|a| (0..3).map(move |b| (a, b))).map(|(a, b)| c(a, b) * c(a, b)).sum();
    let i1 = j.powf(-2.0 / 3.0) * tr;
    let i2 = j.powf(-4.0 / 3.0) * 0.5 * (tr * tr - tr2);
    let (iso, kappa) = match material {
        Material::NeoHookean => (0.5 * k[0] * (i1 - 3.0), k[1]),
        _ => (k[0] * (i1 - 3.0) + k[1] * (i2 - 3.0), k[2]),
    };
    let vol = 0.5 * kappa * (j - 1.0).powi(2);
    match part {
        LawPart::Isochoric => iso,
        LawPart::Volumetric => vol,
        _ => iso + vol,
    }
}

/// The contract's point sets (`ancf_spec::Integration`), from Gauss rules: full Beam2D12 5 × 3, BE24 3 × 2 × 2,
/// Plate48 4 × 4 × 2 per layer; reduced one order less; SRI adds one mid-thickness volumetric point per layer
/// and station; F-bar one volumetric point per layer at the element's centre weighted by the layer's volume
/// (on a curved reference Σ w det J0 over the layer's full rule, [`Energy::value`]).
fn contract_points(spec: &KernelSpec) -> Vec<Point> {
    let (along, cross, planar_stations) = match spec.element {
        Element::Beam2D12 => (5, vec![3], false),
        Element::Beam2D3Q => (2, vec![3], false),
        Element::Beam3D24 => (3, vec![2, 2], false),
        Element::Beam3D3Q => (2, vec![2, 2], false),
        Element::Plate48 => (4, vec![2], true),
    };
    let reduced = spec.integration == Integration::Reduced;
    let shift = usize::from(reduced);
    let line = gauss_legendre_unit(along - shift);
    let stations: Vec<([f64; 2], f64)> = if planar_stations {
        line.iter().flat_map(|&(x, wx)| line.iter().map(move |&(y, wy)| ([x, y], wx * wy))).collect()
    } else {
        line.iter().map(|&(x, w)| ([x, 0.0], w)).collect()
    };
    let t_rule = gauss_legendre(cross[0] - shift);
    let s_rule = if cross.len() > 1 { gauss_legendre(cross[1] - shift) } else { vec![(0.0, 1.0)] };
    let full_part = match spec.integration {
        Integration::Full | Integration::Reduced => LawPart::Whole,
        _ => LawPart::Isochoric,
    };
    let through = if cross.len() > 1 { 4.0 } else { 2.0 };
    let point = |xi, station_weight, layer, t, s, thickness_weight, part| Point {
        xi,
        t,
        s,
        station_weight,
        thickness_weight,
        layer,
        part,
    };
    let mut out = Vec::new();
    for &(xi, w) in &stations {
        for layer in 0..spec.layers {
            for &(t, wt) in &t_rule {
                for &(s, ws) in &s_rule {
                    out.push(point(xi, w, layer, t, s, wt * ws, full_part));
                }
            }
            if spec.integration == Integration::Sri {
                out.push(point(xi, w, layer, 0.0, 0.0, through, LawPart::Volumetric));
            }
        }
    }
    if spec.integration == Integration::Fbar {
        let centre = if planar_stations { [0.5, 0.5] } else { [0.5, 0.0] };
        for layer in 0..spec.layers {
            out.push(point(centre, 1.0, layer, 0.0, 0.0, through, LawPart::Volumetric));
        }
    }
    out
}

/// Parameters: `[l, width, (bottom, top, constants…) per layer]`, then (curved) the reference e0.
fn parameters(spec: &KernelSpec, kappa: f64) -> Vec<f64> {
    let mut p = vec![L, W];
    let total = H * spec.layers as f64;
    for layer in 0..spec.layers {
        let bottom = -0.5 * total + H * layer as f64;
        p.extend([bottom, bottom + H]);
        p.extend(constants(spec.material, kappa));
    }
    if spec.geometry == Geometry::General {
        p.extend(reference(spec, true));
    }
    p
}

/// The slots of position vectors among the nodal vectors (the rest are gradients).
fn is_position(spec: &KernelSpec, vector: usize) -> bool {
    match (spec.element, spec.column) {
        (Element::Beam2D12, None) => vector % 3 == 0,
        (Element::Beam2D12, Some(_)) => vector % (3 + spec.layers - 1) == 0,
        (Element::Beam2D3Q, _) => vector % 2 == 0,
        (Element::Beam3D3Q, _) => vector % 3 == 0,
        _ => vector % 4 == 0,
    }
}

/// The stress-free reference coordinates: the straight (flat) element, or (`curved`) a Beam2D12 bent into an
/// arc-like shape with a sheared end.
fn reference(spec: &KernelSpec, curved: bool) -> Vec<f64> {
    match spec.element {
        Element::Beam2D12 => {
            let node = |x: f64, slope: f64| -> Vec<f64> {
                let (c, s) = (slope.cos(), slope.sin());
                vec![x, if curved { 0.1 * x * x } else { 0.0 }, c, s, -s, c]
            };
            let (a, b) = if curved { (node(0.0, 0.0), node(L, 0.2)) } else { (node(0.0, 0.0), node(L, 0.0)) };
            match spec.column {
                None => [a, b].concat(),
                // r, r_x, r_y of the reference layer, then r_y of the other layers (all equal: C1 reference).
                Some(_) => [&a[..], &a[4..6], &b[..], &b[4..6]].concat(),
            }
        }
        Element::Beam2D3Q => {
            let node = |x: f64| vec![x, if curved { 0.1 * x * x } else { 0.0 }, 0.0, 1.0];
            [node(0.0), node(0.5 * L), node(L)].concat()
        }
        Element::Beam3D24 => {
            let node = |x: f64| vec![x, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
            [node(0.0), node(L)].concat()
        }
        Element::Beam3D3Q => {
            let node = |x: f64| vec![x, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
            [node(0.0), node(0.5 * L), node(L)].concat()
        }
        Element::Plate48 => {
            let node = |x: f64, y: f64| vec![x, y, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
            [node(0.0, 0.0), node(L, 0.0), node(L, W), node(0.0, W)].concat()
        }
    }
}

/// F (embedded in 3 × 3) of the element coordinates `e` at the gradients `grads` (numbers).
fn gradient(d: usize, grads: &[Vec<f64>], e: &[f64]) -> [[f64; 3]; 3] {
    let mut f = [[0.0; 3]; 3];
    f[2][2] = 1.0;
    for c in 0..d {
        for beta in 0..d {
            f[c][beta] = (0..grads.len()).map(|k| e[k * d + c] * grads[k][beta]).sum();
        }
    }
    f
}

fn inverse_det(m: &[[f64; 3]; 3]) -> ([[f64; 3]; 3], f64) {
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let mut inv = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let (r, c) = ([(j + 1) % 3, (j + 2) % 3], [(i + 1) % 3, (i + 2) % 3]);
            inv[i][j] = (m[r[0]][c[0]] * m[r[1]][c[1]] - m[r[0]][c[1]] * m[r[1]][c[0]]) / det;
        }
    }
    (inv, det)
}

/// A point's shape gradients and weight, as numbers.
struct PointNumbers {
    grads: Vec<Vec<f64>>,
    weight: f64,
    layer: usize,
    part: LawPart,
}

/// The element energy Σ_p w_p Ψ_part(F_p) over the contract's points, in each layer's element coordinates
/// (a C0 column: each layer an element of its own).
struct Energy {
    spec: KernelSpec,
    points: Vec<PointNumbers>,
    params: Vec<f64>,
    /// Column: each layer's element coordinates as a linear map of the column coordinates (rows).
    maps: Option<Vec<Vec<Vec<f64>>>>,
}

impl Energy {
    fn new(spec: &KernelSpec, params: &[f64]) -> Self {
        let mut points = Vec::new();
        for pt in contract_points(spec) {
            let mut g = Graph::new();
            let base = HEAD_PARAMS + pt.layer * spec.layer_params();
            let geo = point_geometry(&mut g, spec, &pt, base);
            let grads = geo.grads.iter().map(|row| g.eval(row, &[], params)).collect();
            let weight = g.eval(&[geo.weight], &[], params)[0];
            points.push(PointNumbers { grads, weight, layer: pt.layer, part: pt.part });
        }
        let maps = spec.column.map(|r| {
            let mut g = Graph::new();
            let leaf = |g: &mut Graph, i: usize| g.input(i);
            let coords = layer_coordinates(&mut g, spec, r, &leaf);
            let n = spec.n_coords();
            coords
                .iter()
                .map(|layer| {
                    (0..layer.len())
                        .map(|i| {
                            let unit = |m: usize| (0..n).map(|j| f64::from(j == m)).collect::<Vec<_>>();
                            let zero = g.eval(&[layer[i]], &vec![0.0; n], params)[0];
                            assert_eq!(zero, 0.0, "column map is linear");
                            (0..n).map(|m| g.eval(&[layer[i]], &unit(m), params)[0]).collect()
                        })
                        .collect()
                })
                .collect()
        });
        Energy { spec: *spec, points, params: params.to_vec(), maps }
    }

    fn element_coords(&self, e: &[f64], layer: usize) -> Vec<f64> {
        match &self.maps {
            None => e.to_vec(),
            Some(maps) => maps[layer].iter().map(|row| row.iter().zip(e).map(|(a, b)| a * b).sum()).collect(),
        }
    }

    fn value(&self, e: &[f64]) -> f64 {
        let spec = &self.spec;
        let d = spec.dim();
        let e0 = (spec.geometry == Geometry::General).then(|| self.params[spec.prismatic_params()..].to_vec());
        // F-bar's centre weight on a curved reference: the layer element's reference volume, Σ w |det J0| over
        // the full rule's (isochoric) points of the layer (on a prismatic one, the centre's own weight).
        let mut volume = vec![0.0; spec.layers];
        if let Some(e0) = &e0 {
            for pt in self.points.iter().filter(|p| p.part == LawPart::Isochoric) {
                let (_, det) = inverse_det(&gradient(d, &pt.grads, &self.element_coords(e0, pt.layer)));
                volume[pt.layer] += pt.weight * det.abs();
            }
        }
        let fbar = spec.integration == Integration::Fbar;
        let mut total = 0.0;
        for pt in &self.points {
            let base = HEAD_PARAMS + pt.layer * spec.layer_params() + 2;
            let k = &self.params[base..base + spec.layer_params() - 2];
            let x = self.element_coords(e, pt.layer);
            let f_param = gradient(d, &pt.grads, &x);
            let (f, scale) = match &e0 {
                None => (f_param, 1.0),
                Some(e0) => {
                    let (inv, det) = inverse_det(&gradient(d, &pt.grads, &self.element_coords(e0, pt.layer)));
                    let mut f = [[0.0; 3]; 3];
                    for i in 0..3 {
                        for j in 0..3 {
                            f[i][j] = (0..3).map(|m| f_param[i][m] * inv[m][j]).sum();
                        }
                    }
                    (f, det.abs())
                }
            };
            let weight = if fbar && e0.is_some() && pt.part == LawPart::Volumetric {
                volume[pt.layer]
            } else {
                pt.weight * scale
            };
            total += weight * psi(spec.material, k, &f, pt.part);
        }
        total
    }
}

// ---------------------------------------------------------------------------------------------------------
// Running the generated kernels.

/// All kernels compiled into one program that answers requests `index jacobian e… p…` (f64 bits in hex), one
/// per line, with the force (and the Jacobian) as hex bits.
struct Compiled {
    kernels: Vec<GeneratedKernel>,
    exe: std::path::PathBuf,
    dir: std::path::PathBuf,
}

impl Compiled {
    fn new(specs: &[KernelSpec]) -> Self {
        let kernels: Vec<GeneratedKernel> = specs.iter().map(generate).collect();
        let mut src = String::from("#![allow(warnings)]\nuse std::io::BufRead;\n");
        let mut arms = String::new();
        for (i, k) in kernels.iter().enumerate() {
            src.push_str(&k.source);
            let (n, np, m) = (k.spec.n_coords(), k.spec.n_params(), &k.module);
            arms.push_str(&format!(
                "{i} => {{ let e: [f64; {n}] = v[..{n}].try_into().unwrap(); \
                 let p: [f64; {np}] = v[{n}..].try_into().unwrap(); let mut q = [0.0f64; {n}]; \
                 if jac {{ let mut k = vec![0.0f64; {n} * {n}]; \
                 {m}::force_jacobian(&e, &p, &mut q, (&mut k[..]).try_into().unwrap()); \
                 q.iter().chain(k.iter()).copied().collect::<Vec<f64>>() }} \
                 else {{ {m}::force(&e, &p, &mut q); q.to_vec() }} }}\n"
            ));
        }
        src.push_str(&format!(
            "fn main() {{\n let stdin = std::io::stdin();\n for line in stdin.lock().lines() {{\n \
             let line = line.unwrap();\n let mut it = line.split_whitespace();\n \
             let idx: usize = it.next().unwrap().parse().unwrap();\n let jac = it.next().unwrap() == \"1\";\n \
             let v: Vec<f64> = it.map(|x| f64::from_bits(u64::from_str_radix(x, 16).unwrap())).collect();\n \
             let out: Vec<f64> = match idx {{\n{arms} _ => unreachable!() }};\n \
             let s: Vec<String> = out.iter().map(|x| format!(\"{{:x}}\", x.to_bits())).collect();\n \
             println!(\"{{}}\", s.join(\" \"));\n }}\n}}\n"
        ));
        let dir = std::env::temp_dir().join(format!("ancf-codegen-hyperelastic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let (file, exe) = (dir.join("kernels.rs"), dir.join("kernels"));
        std::fs::write(&file, &src).expect("write source");
        let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
        // Unoptimised without debuginfo: quick to compile, and the checks need only a few hundred evaluations.
        let out = Command::new(rustc)
            .args(["--edition", "2024", "-C", "opt-level=0", "-C", "debuginfo=0", "-o"])
            .arg(&exe)
            .arg(&file)
            .output()
            .expect("run rustc");
        assert!(out.status.success(), "rustc failed:\n{}", String::from_utf8_lossy(&out.stderr));
        Compiled { kernels, exe, dir }
    }

    /// Answers to `requests` (kernel index, Jacobian?, e, p).
    fn run(&self, requests: &[(usize, bool, Vec<f64>, Vec<f64>)]) -> Vec<Vec<f64>> {
        let mut child =
            Command::new(&self.exe).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().expect("run kernels");
        let mut input = String::new();
        for (i, jac, e, p) in requests {
            let hex: Vec<String> = e.iter().chain(p).map(|x| format!("{:x}", x.to_bits())).collect();
            input.push_str(&format!("{i} {} {}\n", u8::from(*jac), hex.join(" ")));
        }
        // Written from a thread of its own: the answers fill the output pipe while requests are still coming.
        let mut stdin = child.stdin.take().expect("stdin");
        let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()).expect("write requests"));
        let out = child.wait_with_output().expect("kernel output");
        writer.join().expect("request writer");
        assert!(out.status.success());
        String::from_utf8(out.stdout)
            .expect("utf-8")
            .lines()
            .map(|l| l.split_whitespace().map(|x| f64::from_bits(u64::from_str_radix(x, 16).unwrap())).collect())
            .collect()
    }
}

impl Drop for Compiled {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// A deformed state: the reference plus a deterministic perturbation of size `amplitude`.
fn deformed(spec: &KernelSpec, amplitude: f64, seed: u64) -> Vec<f64> {
    let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    reference(spec, spec.geometry == Geometry::General)
        .into_iter()
        .map(|v| {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            let r = (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            v + amplitude * r
        })
        .collect()
}

/// A rigid motion of the reference: rotation (about z, then x in 3D) and translation of the positions.
fn rigid(spec: &KernelSpec) -> Vec<f64> {
    let d = spec.dim();
    let e0 = reference(spec, spec.geometry == Geometry::General);
    let (a, b) = (0.7f64, 0.4f64);
    let rz = [[a.cos(), -a.sin(), 0.0], [a.sin(), a.cos(), 0.0], [0.0, 0.0, 1.0]];
    let rx = [[1.0, 0.0, 0.0], [0.0, b.cos(), -b.sin()], [0.0, b.sin(), b.cos()]];
    let r: Vec<Vec<f64>> = (0..d)
        .map(|i| (0..d).map(|j| if d == 2 { rz[i][j] } else { (0..3).map(|k| rx[i][k] * rz[k][j]).sum() }).collect())
        .collect();
    let shift = [0.3, -1.2, 0.5];
    let mut e = vec![0.0; e0.len()];
    for v in 0..e0.len() / d {
        for i in 0..d {
            e[v * d + i] = (0..d).map(|j| r[i][j] * e0[v * d + j]).sum::<f64>()
                + if is_position(spec, v) { shift[i] } else { 0.0 };
        }
    }
    e
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The checks of the module docs on the CI subset.
#[test]
fn hyperelastic_kernels_are_consistent_with_their_energy() {
    check(&ci_specs(), 5);
}

/// The checks of the module docs on every element × law × scheme (slow: `cargo test --release --test
/// hyperelastic -- --ignored`).
#[test]
#[ignore]
fn every_combination() {
    check(&every_spec(), 12);
}

/// Compiles `specs`, runs the checks, and expects at least `min_pairs` SRI/F-bar kernels with a full sibling.
fn check(specs: &[KernelSpec], min_pairs: usize) {
    let compiled = Compiled::new(specs);
    let h = 1e-6;
    // Requests: per kernel the Jacobian at a deformed state, forces at ±h along each coordinate, the force in a
    // rigid motion, and the force with κ = 0.
    let mut requests = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        // The same state for every scheme of one element (the κ = 0 comparison below).
        let sibling =
            specs.iter().position(|s| *s == KernelSpec { integration: Integration::Full, ..*spec }).unwrap_or(i);
        let (e, p, n) = (deformed(spec, 0.04, 7 + sibling as u64), parameters(spec, 1.0), spec.n_coords());
        requests.push((i, true, e.clone(), p.clone()));
        for m in 0..n {
            for sign in [1.0, -1.0] {
                let mut x = e.clone();
                x[m] += sign * h;
                requests.push((i, false, x, p.clone()));
            }
        }
        requests.push((i, false, rigid(spec), p.clone()));
        requests.push((i, false, e, parameters(spec, 0.0)));
    }
    let answers = compiled.run(&requests);
    assert_eq!(answers.len(), requests.len());
    let mut next = 0;
    let mut no_kappa = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let k = &compiled.kernels[i];
        let n = spec.n_coords();
        let (e, p) = (&requests[next].2, &requests[next].3);
        let (q, kk) = answers[next].split_at(n);
        let scale_q = max_abs(q);
        let scale_k = max_abs(kk);
        assert!(scale_q > 1e-3 && q.iter().chain(kk).all(|x| x.is_finite()), "{spec}: force {q:?}");
        // Jacobian == finite differences of the force; symmetric.
        for m in 0..n {
            let (plus, minus) = (&answers[next + 1 + 2 * m], &answers[next + 2 + 2 * m]);
            for r in 0..n {
                let fd = (plus[r] - minus[r]) / (2.0 * h);
                let got = kk[r * n + m];
                assert!((got - fd).abs() <= 1e-6 * scale_k, "{spec}: K[{r}][{m}] {got} vs FD {fd}");
                assert!((got - kk[m * n + r]).abs() <= 1e-12 * scale_k, "{spec}: K symmetric");
            }
        }
        // Force == gradient of the contract's energy.
        let energy = Energy::new(spec, p);
        for m in 0..n {
            let (mut up, mut down) = (e.clone(), e.clone());
            up[m] += h;
            down[m] -= h;
            let fd = (energy.value(&up) - energy.value(&down)) / (2.0 * h);
            assert!((q[m] - fd).abs() <= 1e-6 * scale_q, "{spec}: Q[{m}] {} vs energy gradient {fd}", q[m]);
        }
        // Rigid motion of the stress-free reference: no force.
        let rigid_q = &answers[next + 1 + 2 * n];
        assert!(max_abs(rigid_q) <= 1e-9 * scale_q, "{spec}: rigid-motion force {rigid_q:?}");
        no_kappa.push(answers[next + 2 + 2 * n].clone());
        println!(
            "{spec}: {} points, force {} flops, force + Jacobian {} flops, {} lets; |Q| {scale_q:.3e}, rigid {:.1e}",
            k.points,
            k.flops_force,
            k.flops_jacobian,
            k.lets,
            max_abs(rigid_q)
        );
        next += 3 + 2 * n;
    }
    // SRI and F-bar with κ = 0 are the isochoric energy on the full rule: equal to the full kernel with κ = 0.
    let mut pairs = 0;
    for (i, spec) in specs.iter().enumerate() {
        if !spec.integration.splits_volume() {
            continue;
        }
        let Some(j) = specs.iter().position(|s| *s == KernelSpec { integration: Integration::Full, ..*spec }) else {
            continue;
        };
        let (a, b) = (&no_kappa[i], &no_kappa[j]);
        let scale = max_abs(b);
        for m in 0..a.len() {
            assert!((a[m] - b[m]).abs() <= 1e-12 * scale, "{spec}: κ = 0 force {} vs full {}", a[m], b[m]);
        }
        pairs += 1;
    }
    assert!(pairs >= min_pairs, "{pairs} SRI/F-bar kernels compared with the full rule");
}

/// The generated point sets are the contract's: the same points and parts in some order, weights to 1e-15
/// (relative above 1).
#[test]
fn point_sets_are_the_contract() {
    for spec in every_spec() {
        let key = |p: &Point| (p.layer, p.part, p.xi.map(f64::to_bits), p.t.to_bits(), p.s.to_bits());
        let sorted = |mut pts: Vec<Point>| {
            pts.sort_by_key(key);
            pts
        };
        let got = sorted(ancf_codegen::element::points(&spec));
        let want = sorted(contract_points(&spec));
        assert_eq!(got.len(), want.len(), "{spec}: number of points");
        for (a, b) in got.iter().zip(&want) {
            assert_eq!(key(a), key(b), "{spec}");
            let (wa, wb) = (a.station_weight * a.thickness_weight, b.station_weight * b.thickness_weight);
            // 1e-15 relative to weights above 1 (the F-bar centre of a 2-point axial rule with a 2 × 2 section
            // sums to 4 within 3e-15).
            assert!((wa - wb).abs() <= 1e-15 * wb.abs().max(1.0), "{spec}: weight {wa} vs {wb} at {a:?}");
        }
    }
}

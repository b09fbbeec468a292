//! From a [`KernelSpec`] to a generated Rust module: expansion at each quadrature point, differentiation for the
//! Jacobian, and emission of one force function and one force + Jacobian function per point.
//!
//! Each quadrature point gets its own [`Graph`], so its shape-function numbers are baked in and its DAG stays
//! small. The Jacobian K = ∂Q/∂e is symmetric (Q is the gradient of the strain energy): only its upper triangle
//! is differentiated and emitted, and the entry function mirrors it.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::diff::jacobian_upper;
use crate::element::beam2d12;
use crate::emit::{FunctionSpec, OutputArray, Store, StoreMode, emit_function};
use crate::expr::{ExprId, Graph};
use crate::material::svk_plane;
use crate::quadrature::{gauss_legendre, gauss_legendre_unit};
use crate::schedule::OpCount;
use crate::spec::{Element, Integration, KernelSpec, Material};

/// The generated module of one kernel and what it costs.
#[derive(Clone, Debug)]
pub struct GeneratedKernel {
    /// The combination.
    pub spec: KernelSpec,
    /// Rust module name (`beam2d12_svk_full_l1_prismatic`).
    pub module: String,
    /// The module's source, starting with a header naming the spec and its flop counts.
    pub source: String,
    /// Floating-point operations of one force evaluation.
    pub flops_force: u64,
    /// Floating-point operations of one force + Jacobian evaluation.
    pub flops_jacobian: u64,
    /// Quadrature points (one function pair each).
    pub points: usize,
    /// `let` statements in the module (a proxy for its compile time).
    pub lets: usize,
}

/// A quadrature point: ξ station and weight on [0, 1], layer, through-thickness abscissa and weight on [−1, 1].
#[derive(Clone, Copy, Debug)]
struct Point {
    xi: f64,
    w_xi: f64,
    layer: usize,
    t: f64,
    w_t: f64,
}

/// Quadrature points of a spec, ξ-major then layer then thickness: a fixed order, so output is deterministic.
fn points(spec: &KernelSpec) -> Vec<Point> {
    let (along, through) = match (spec.element, spec.integration) {
        // Integrand degree 8 in ξ and 4 in y for SVK on a prismatic Beam2D12: 5 × 3 points integrate it exactly.
        (Element::Beam2D12, Integration::Full) => (5, 3),
    };
    let mut out = Vec::new();
    for &(xi, w_xi) in &gauss_legendre_unit(along) {
        for layer in 0..spec.layers {
            for &(t, w_t) in &gauss_legendre(through) {
                out.push(Point { xi, w_xi, layer, t, w_t });
            }
        }
    }
    out
}

/// Elastic force contribution Q_g (12 entries) of one quadrature point, as DAG nodes over inputs e and params p.
fn beam2d12_point_force(g: &mut Graph, spec: &KernelSpec, pt: &Point) -> Vec<ExprId> {
    let Material::SvkIsotropic = spec.material;
    let l = g.param(0);
    let width = g.param(1);
    let base = 2 + 4 * pt.layer;
    let (y_bot, y_top, lambda, mu) = (g.param(base), g.param(base + 1), g.param(base + 2), g.param(base + 3));
    let inv_l = g.powi(l, -1);
    // y = (y_bot + y_top)/2 + t (y_top − y_bot)/2,   dV = width · l dξ · (y_top − y_bot)/2 dt
    let height = g.sub(y_top, y_bot);
    let half_height = g.scale(0.5, height);
    let mid = {
        let s = g.add(y_bot, y_top);
        g.scale(0.5, s)
    };
    let y = {
        let t = g.scale(pt.t, half_height);
        g.add(mid, t)
    };
    let weight = {
        let w = g.product(&[l, half_height, width]);
        g.scale(pt.w_xi * pt.w_t, w)
    };
    let grads = beam2d12::shape_gradients(g, pt.xi, y, inv_l);
    // r_x and r_y: the columns of F.
    let column = |g: &mut Graph, pick: fn(&(ExprId, ExprId)) -> ExprId, c: usize| -> ExprId {
        let terms: Vec<ExprId> = (0..beam2d12::SHAPES)
            .map(|k| {
                let e = g.input(2 * k + c);
                g.mul(pick(&grads[k]), e)
            })
            .collect();
        g.sum(&terms)
    };
    let rx = [column(g, |d| d.0, 0), column(g, |d| d.0, 1)];
    let ry = [column(g, |d| d.1, 0), column(g, |d| d.1, 1)];
    // Green strain E = ½(FᵀF − I).
    let half_minus_one = |g: &mut Graph, a: ExprId| {
        let m = g.constant(-1.0);
        let s = g.add(a, m);
        g.scale(0.5, s)
    };
    let rxrx = g.dot(&rx, &rx);
    let ryry = g.dot(&ry, &ry);
    let rxry = g.dot(&rx, &ry);
    let e11 = half_minus_one(g, rxrx);
    let e22 = half_minus_one(g, ryry);
    let e12 = g.scale(0.5, rxry);
    let [s11, s22, s12] = svk_plane(g, [e11, e22, e12], lambda, mu);
    // Weighted first Piola–Kirchhoff stress w·P = w·F S, column a: P[c][a] = Σ_b F[c][b] S[b][a].
    let ws11 = g.mul(weight, s11);
    let ws22 = g.mul(weight, s22);
    let ws12 = g.mul(weight, s12);
    let mut q = vec![g.zero(); 12];
    for c in 0..2 {
        let p1 = {
            let a = g.mul(rx[c], ws11);
            let b = g.mul(ry[c], ws12);
            g.add(a, b)
        };
        let p2 = {
            let a = g.mul(rx[c], ws12);
            let b = g.mul(ry[c], ws22);
            g.add(a, b)
        };
        for (k, &(sx, sy)) in grads.iter().enumerate() {
            let a = g.mul(sx, p1);
            let b = g.mul(sy, p2);
            q[2 * k + c] = g.add(a, b);
        }
    }
    q
}

/// Index of K[i][j] (j ≥ i) in the packed upper triangle, row-major: Σ_{r<i} (n − r) + (j − i).
fn packed_upper(n: usize, i: usize, j: usize) -> usize {
    i * n - i * i.saturating_sub(1) / 2 + (j - i)
}

/// Generate the module for `spec`.
pub fn generate(spec: &KernelSpec) -> GeneratedKernel {
    let n = spec.n_coords();
    let np = spec.n_params();
    let n_upper = n * (n + 1) / 2;
    let pts = points(spec);
    let mut functions = Vec::new();
    let mut force_calls = Vec::new();
    let mut jacobian_calls = Vec::new();
    let mut ops_force = OpCount::default();
    let mut ops_jacobian = OpCount::default();
    let mut lets = 0;
    for (index, pt) in pts.iter().enumerate() {
        let mut g = Graph::new();
        let q = match spec.element {
            Element::Beam2D12 => beam2d12_point_force(&mut g, spec, pt),
        };
        let upper = jacobian_upper(&mut g, &q, n);
        let doc = format!(
            "Quadrature point {index}: ξ = {}, layer {}, t = {} (weights {}, {}).",
            pt.xi, pt.layer, pt.t, pt.w_xi, pt.w_t
        );
        let force_stores: Vec<Store> = q
            .iter()
            .enumerate()
            .map(|(i, &value)| Store { output: 0, index: i, value, mode: StoreMode::Accumulate })
            .collect();
        let mut jacobian_stores = force_stores.clone();
        for (i, row) in upper.iter().enumerate() {
            for (j, entry) in row.iter().enumerate().skip(i) {
                if let Some(value) = *entry {
                    let index = packed_upper(n, i, j);
                    jacobian_stores.push(Store { output: 1, index, value, mode: StoreMode::Accumulate });
                }
            }
        }
        let force_name = format!("force_point_{index}");
        let jacobian_name = format!("jacobian_point_{index}");
        let f = emit_function(
            &g,
            &FunctionSpec {
                name: force_name.clone(),
                public: false,
                inline_never: true,
                doc: Some(doc.clone()),
                inputs: ("e".into(), n),
                params: ("p".into(), np),
                outputs: vec![OutputArray { name: "q".into(), len: n }],
                stores: force_stores,
            },
        );
        let j = emit_function(
            &g,
            &FunctionSpec {
                name: jacobian_name.clone(),
                public: false,
                inline_never: true,
                doc: Some(doc),
                inputs: ("e".into(), n),
                params: ("p".into(), np),
                outputs: vec![
                    OutputArray { name: "q".into(), len: n },
                    OutputArray { name: "k".into(), len: n_upper },
                ],
                stores: jacobian_stores,
            },
        );
        ops_force += f.ops;
        ops_jacobian += j.ops;
        lets += f.lets + j.lets;
        functions.push(f.source);
        functions.push(j.source);
        let fi = Ident::new(&force_name, Span::call_site());
        let ji = Ident::new(&jacobian_name, Span::call_site());
        force_calls.push(quote! { #fi(e, p, q); });
        jacobian_calls.push(quote! { #ji(e, p, q, &mut upper); });
    }
    // Mirroring the packed triangle into the full matrix costs no flops.
    let mut mirror = Vec::new();
    for i in 0..n {
        for j in i..n {
            let idx = packed_upper(n, i, j);
            let ij = i * n + j;
            let ji = j * n + i;
            if i == j {
                mirror.push(quote! { k[#ij] = upper[#idx]; });
            } else {
                mirror.push(quote! { k[#ij] = upper[#idx]; k[#ji] = upper[#idx]; });
            }
        }
    }
    let flops_force = ops_force.flops();
    let flops_jacobian = ops_jacobian.flops();
    let entry: TokenStream = quote! {
        /// Number of element coordinates.
        pub const N_COORDS: usize = #n;
        /// Number of runtime parameters.
        pub const N_PARAMS: usize = #np;
        /// Floating-point operations of [`force`].
        pub const FLOPS_FORCE: u64 = #flops_force;
        /// Floating-point operations of [`force_jacobian`].
        pub const FLOPS_JACOBIAN: u64 = #flops_jacobian;
        /// Elastic force `q = Q(e)`.
        pub fn force(e: &[f64; #n], p: &[f64; #np], q: &mut [f64; #n]) {
            *q = [0.0; #n];
            #(#force_calls)*
        }
        /// Elastic force `q = Q(e)` and Jacobian `k = ∂Q/∂e` (row-major, symmetric).
        pub fn force_jacobian(e: &[f64; #n], p: &[f64; #np], q: &mut [f64; #n], k: &mut [f64; #n * #n]) {
            *q = [0.0; #n];
            let mut upper = [0.0f64; #n_upper];
            #(#jacobian_calls)*
            #(#mirror)*
        }
    };
    let module = spec.module_name();
    let mut source = String::new();
    source.push_str(&format!(
        "// @generated by ancf-codegen — do not edit.\n// spec: {spec}\n// quadrature points: {}\n\
         // flops per element evaluation: force {flops_force} ({ops_force:?}), force + Jacobian {flops_jacobian} ({ops_jacobian:?})\n\
         // let statements: {lets}\n",
        pts.len()
    ));
    source.push_str(&format!("#[allow(clippy::all, unused_parens, non_snake_case)]\npub mod {module} {{\n"));
    source.push_str(&entry.to_string());
    source.push('\n');
    for f in functions {
        source.push_str(&f);
        source.push('\n');
    }
    source.push_str("}\n");
    GeneratedKernel { spec: *spec, module, source, flops_force, flops_jacobian, points: pts.len(), lets }
}

//! From a [`KernelSpec`] to a generated Rust module: expansion at each quadrature point, differentiation for the
//! Jacobian, and emission of one force function and one force + Jacobian function per point.
//!
//! Each quadrature point gets its own [`Graph`], so its shape-function numbers are baked in and its DAG stays
//! small. The Jacobian K = ∂Q/∂e is symmetric (Q is the gradient of the strain energy): only its upper triangle
//! is differentiated and emitted, and the entry function mirrors it.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::column::layer_coordinates;
use crate::element::{LawPart, Point, point_geometry, points};
use crate::emit::{FunctionSpec, OutputArray, Store, StoreMode, emit_function};
use crate::expr::{ExprId, Graph};
use crate::material::{Law, law, voigt_pairs};
use crate::schedule::OpCount;
use crate::spec::{HEAD_PARAMS, KernelSpec};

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

/// Force and upper-triangle Jacobian contributions of one quadrature point.
struct PointKernel {
    /// Q_g, length n.
    force: Vec<ExprId>,
    /// (i, j, K_g[i][j]) for j ≥ i.
    upper: Vec<(usize, usize, ExprId)>,
}

/// Continuum expansion at one point (any dimension, any law S(E)):
///
/// F = Σ_k e_k ⊗ ∇S_k, E = ½(FᵀF − I), S = S(E) with tangent C = ∂S/∂E from the law's DAG,
/// Q_(a,c) = w Σ_α ∇S_a,α (F S)_cα, and the Jacobian in tangent form
/// K_(a,c),(b,d) = Σ_αδ ∇S_a,α ∇S_b,δ Ã_αc,δd with Ã_αc,δd = Σ_vu M_v,αc (wC)_vu M_u,δd + δ_cd wS_αδ,
/// where M_v,αc = ∂ε_v/∂F_cα (Voigt strain). Zero gradients vanish from the DAG, and the geometric part is
/// shared between components — the Kronecker structure r = Σ S_k e_k costs nothing.
fn point_kernel(
    g: &mut Graph,
    spec: &KernelSpec,
    law: &Law,
    pt: &Point,
    coords: &[ExprId],
    jacobian: bool,
) -> PointKernel {
    let d = spec.dim();
    let layer_base = HEAD_PARAMS + pt.layer * spec.layer_params();
    let geo = point_geometry(g, spec, pt, layer_base);
    let shapes = geo.grads.len();
    // F[c][β] = Σ_k e[k d + c] ∂S_k/∂X_β.
    let f: Vec<Vec<ExprId>> = (0..d)
        .map(|c| {
            (0..d)
                .map(|beta| {
                    let terms: Vec<ExprId> =
                        (0..shapes).map(|k| g.mul(geo.grads[k][beta], coords[k * d + c])).collect();
                    g.sum(&terms)
                })
                .collect()
        })
        .collect();
    // Voigt Green strain: normal entries E_αα = ½(F_:α·F_:α − 1), shear entries 2E_αβ = F_:α·F_:β.
    let pairs = voigt_pairs(d);
    let column = |f: &Vec<Vec<ExprId>>, a: usize| -> Vec<ExprId> { (0..d).map(|c| f[c][a]).collect() };
    let strain: Vec<ExprId> = pairs
        .iter()
        .map(|&(a, b)| {
            let (fa, fb) = (column(&f, a), column(&f, b));
            let dot = g.dot(&fa, &fb);
            if a == b {
                let m = g.constant(-1.0);
                let s = g.add(dot, m);
                g.scale(0.5, s)
            } else {
                dot
            }
        })
        .collect();
    let stress = g.import(&law.graph, &law.stress, &strain);
    let ws_voigt: Vec<ExprId> = stress.iter().map(|&s| g.mul(geo.weight, s)).collect();
    let mut ws = vec![vec![g.zero(); d]; d];
    for (v, &(a, b)) in pairs.iter().enumerate() {
        ws[a][b] = ws_voigt[v];
        ws[b][a] = ws_voigt[v];
    }
    // P = F (wS); Q_(a,c) = Σ_α ∇S_a,α P[c][α].
    let p: Vec<Vec<ExprId>> = (0..d).map(|c| (0..d).map(|alpha| g.dot(&f[c], &column(&ws, alpha))).collect()).collect();
    let force: Vec<ExprId> = (0..shapes * d)
        .map(|i| {
            let (a, c) = (i / d, i % d);
            g.dot(&geo.grads[a], &p[c])
        })
        .collect();
    if !jacobian {
        return PointKernel { force, upper: Vec::new() };
    }
    // Tangent imported at this strain (constant for SVK), weighted.
    let flat: Vec<ExprId> = law.tangent.iter().flatten().copied().collect();
    let c_flat = g.import(&law.graph, &flat, &strain);
    let nv = pairs.len();
    let wc: Vec<Vec<ExprId>> =
        (0..nv).map(|u| (0..nv).map(|v| g.mul(geo.weight, c_flat[u * nv + v])).collect()).collect();
    // M_v,(α,c) = ∂ε_v/∂F_cα: normal (γ,γ): δ_αγ 2·½ F_cγ = δ_αγ F_cγ; shear (γ,η): δ_αγ F_cη + δ_αη F_cγ.
    let zero = g.zero();
    let m = |v: usize, alpha: usize, c: usize| -> ExprId {
        let (gm, eta) = pairs[v];
        if gm == eta {
            if alpha == gm { f[c][gm] } else { zero }
        } else if alpha == gm {
            f[c][eta]
        } else if alpha == eta {
            f[c][gm]
        } else {
            zero
        }
    };
    // N_u,(δ,d) = Σ_v wC_uv M_v,(δ,d); Ã_(α,c),(δ,dd) = Σ_u M_u,(α,c) N_u,(δ,dd) + δ_c,dd wS_αδ.
    let slots: Vec<(usize, usize)> = (0..d).flat_map(|alpha| (0..d).map(move |c| (alpha, c))).collect();
    let n_mat: Vec<Vec<ExprId>> = slots
        .iter()
        .map(|&(delta, dd)| {
            let mv: Vec<ExprId> = (0..nv).map(|v| m(v, delta, dd)).collect();
            (0..nv).map(|u| g.dot(&wc[u], &mv)).collect()
        })
        .collect();
    let mut a_tilde = vec![vec![zero; slots.len()]; slots.len()];
    for (i, &(alpha, c)) in slots.iter().enumerate() {
        let mv: Vec<ExprId> = (0..nv).map(|u| m(u, alpha, c)).collect();
        for (j, &(delta, dd)) in slots.iter().enumerate().skip(i) {
            let mut value = g.dot(&mv, &n_mat[j]);
            if c == dd {
                value = g.add(value, ws[alpha][delta]);
            }
            a_tilde[i][j] = value;
            a_tilde[j][i] = value;
        }
    }
    // V_a,(c; δ,dd) = Σ_α ∇S_a,α Ã_(α,c),(δ,dd), then K_(a,c),(b,dd) = Σ_δ V_a,(c;δ,dd) ∇S_b,δ.
    let slot = |alpha: usize, c: usize| alpha * d + c;
    let mut upper = Vec::new();
    for a in 0..shapes {
        let v: Vec<Vec<Vec<ExprId>>> = (0..d)
            .map(|c| {
                (0..d)
                    .map(|delta| {
                        (0..d)
                            .map(|dd| {
                                let col: Vec<ExprId> =
                                    (0..d).map(|alpha| a_tilde[slot(alpha, c)][slot(delta, dd)]).collect();
                                g.dot(&geo.grads[a], &col)
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        for c in 0..d {
            let i = a * d + c;
            for j in i..shapes * d {
                let (b, dd) = (j / d, j % d);
                let col: Vec<ExprId> = (0..d).map(|delta| v[c][delta][dd]).collect();
                let value = g.dot(&col, &geo.grads[b]);
                upper.push((i, j, value));
            }
        }
    }
    PointKernel { force, upper }
}

/// Index of K[i][j] (j ≥ i) in the packed upper triangle, row-major: Σ_{r<i} (n − r) + (j − i).
fn packed_upper(n: usize, i: usize, j: usize) -> usize {
    i * n - i * i.saturating_sub(1) / 2 + (j - i)
}

/// One emitted function: the sum of the contributions of `group`, stored into `q` (and `k`).
fn emit_group(
    spec: &KernelSpec,
    laws: &[[Law; 3]],
    group: &[Point],
    name: &str,
    jacobian: bool,
) -> crate::emit::EmittedFunction {
    let n = spec.n_coords();
    let n_element = spec.element_coords();
    let mut g = Graph::new();
    // Element coordinates of each layer: the kernel inputs, or (C0 column) linear in them.
    let layer_coords: Vec<Vec<ExprId>> = match spec.column {
        None => {
            let e: Vec<ExprId> = (0..n).map(|i| g.input(i)).collect();
            vec![e; spec.layers]
        }
        Some(reference) => layer_coordinates(&mut g, spec, reference),
    };
    let mut force = vec![Vec::new(); n];
    let mut upper: Vec<Vec<ExprId>> = vec![Vec::new(); n * (n + 1) / 2];
    for layer in 0..spec.layers {
        let pts: Vec<&Point> = group.iter().filter(|p| p.layer == layer).collect();
        if pts.is_empty() {
            continue;
        }
        let contributions: Vec<PointKernel> = pts
            .iter()
            .map(|pt| point_kernel(&mut g, spec, &laws[layer][pt.part as usize], pt, &layer_coords[layer], jacobian))
            .collect();
        // Sum over the layer's points in its element coordinates first, then map once to the inputs.
        let q_e: Vec<ExprId> = (0..n_element)
            .map(|i| {
                let terms: Vec<ExprId> = contributions.iter().map(|c| c.force[i]).collect();
                g.sum(&terms)
            })
            .collect();
        let mut k_e = vec![vec![g.zero(); n_element]; n_element];
        if jacobian {
            for (slot, &(i, j, _)) in contributions[0].upper.iter().enumerate() {
                let terms: Vec<ExprId> = contributions.iter().map(|c| c.upper[slot].2).collect();
                let v = g.sum(&terms);
                k_e[i][j] = v;
                k_e[j][i] = v;
            }
        }
        match spec.column {
            None => {
                for i in 0..n {
                    force[i].push(q_e[i]);
                    if jacobian {
                        for j in i..n {
                            upper[packed_upper(n, i, j)].push(k_e[i][j]);
                        }
                    }
                }
            }
            Some(_) => {
                // Q_col = Tᵀ Q_e and K_col = Tᵀ K_e T with T = ∂ê/∂q (linear, thickness-dependent).
                let t = jacobian_of(&mut g, &layer_coords[layer], n);
                for m in 0..n {
                    let col: Vec<ExprId> = (0..n_element).map(|i| t[i][m]).collect();
                    force[m].push(g.dot(&col, &q_e));
                }
                if jacobian {
                    let kt: Vec<Vec<ExprId>> = (0..n_element)
                        .map(|i| {
                            (0..n)
                                .map(|m| {
                                    let col: Vec<ExprId> = (0..n_element).map(|j| t[j][m]).collect();
                                    g.dot(&k_e[i], &col)
                                })
                                .collect()
                        })
                        .collect();
                    for m in 0..n {
                        let tm: Vec<ExprId> = (0..n_element).map(|i| t[i][m]).collect();
                        for mm in m..n {
                            let col: Vec<ExprId> = (0..n_element).map(|i| kt[i][mm]).collect();
                            upper[packed_upper(n, m, mm)].push(g.dot(&tm, &col));
                        }
                    }
                }
            }
        }
    }
    let mut stores: Vec<Store> = force
        .iter()
        .enumerate()
        .map(|(i, terms)| {
            let value = g.sum(terms);
            Store { output: 0, index: i, value, mode: StoreMode::Accumulate }
        })
        .collect();
    let mut outputs = vec![OutputArray { name: "q".into(), len: n }];
    if jacobian {
        for (index, terms) in upper.iter().enumerate() {
            let value = g.sum(terms);
            stores.push(Store { output: 1, index, value, mode: StoreMode::Accumulate });
        }
        outputs.push(OutputArray { name: "k".into(), len: n * (n + 1) / 2 });
    }
    let layers: Vec<String> = group
        .iter()
        .map(|p| format!("(ξ {:?}, layer {}, t {}, s {}, {:?})", p.xi, p.layer, p.t, p.s, p.part))
        .collect();
    emit_function(
        &g,
        &FunctionSpec {
            name: name.into(),
            public: false,
            inline_never: true,
            doc: Some(format!("{} quadrature points: {}.", group.len(), layers.join(", "))),
            inputs: ("e".into(), n),
            params: ("p".into(), spec.n_params()),
            outputs,
            stores,
        },
    )
}

/// `t[i][m] = ∂coords[i]/∂Input(m)` of linear coordinate expressions.
fn jacobian_of(g: &mut Graph, coords: &[ExprId], n: usize) -> Vec<Vec<ExprId>> {
    crate::diff::jacobian(g, coords, n)
}

/// Generate the module for `spec`.
pub fn generate(spec: &KernelSpec) -> GeneratedKernel {
    let n = spec.n_coords();
    let np = spec.n_params();
    let n_upper = n * (n + 1) / 2;
    let pts = points(spec);
    // Points of one ξ station share everything that does not depend on the thickness coordinate (r_y, the
    // ξ-parts of r_x, parameter products): one graph and one function per station keeps that shared.
    let mut stations: Vec<Vec<Point>> = Vec::new();
    for pt in &pts {
        match stations.last_mut() {
            Some(group) if group[0].xi == pt.xi => group.push(*pt),
            _ => stations.push(vec![*pt]),
        }
    }
    // The force alone is small: one function for the whole element unless that gets long.
    let force_groups: Vec<Vec<Point>> = if pts.len() <= 48 { vec![pts.clone()] } else { stations.clone() };
    // laws[layer][part]: the whole law, or the two halves of the Poisson split.
    let laws: Vec<[Law; 3]> = (0..spec.layers)
        .map(|layer| {
            let base = HEAD_PARAMS + layer * spec.layer_params() + 2;
            [LawPart::Whole, LawPart::NuZero, LawPart::Poisson]
                .map(|part| law(spec.material, spec.dim(), base, part, spec.split_layout()))
        })
        .collect();
    let mut functions = Vec::new();
    let mut force_calls = Vec::new();
    let mut jacobian_calls = Vec::new();
    let mut ops_force = OpCount::default();
    let mut ops_jacobian = OpCount::default();
    let mut lets = 0;
    for (index, group) in force_groups.iter().enumerate() {
        let name = format!("force_part_{index}");
        let f = emit_group(spec, &laws, group, &name, false);
        ops_force += f.ops;
        lets += f.lets;
        functions.push(f.source);
        let ident = Ident::new(&name, Span::call_site());
        force_calls.push(quote! { #ident(e, p, q); });
    }
    for (index, group) in stations.iter().enumerate() {
        let name = format!("jacobian_station_{index}");
        let j = emit_group(spec, &laws, group, &name, true);
        ops_jacobian += j.ops;
        lets += j.lets;
        functions.push(j.source);
        let ident = Ident::new(&name, Span::call_site());
        jacobian_calls.push(quote! { #ident(e, p, q, &mut upper); });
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
    source.push_str(&format!(
        "/// Generated kernel `{spec}`.\n#[allow(clippy::all, unused_parens, non_snake_case)]\npub mod {module} {{\n"
    ));
    source.push_str(&entry.to_string());
    source.push('\n');
    for f in functions {
        source.push_str(&f);
        source.push('\n');
    }
    source.push_str("}\n");
    GeneratedKernel { spec: *spec, module, source, flops_force, flops_jacobian, points: pts.len(), lets }
}

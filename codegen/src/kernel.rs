//! From a [`KernelSpec`] to a generated Rust module: expansion at the quadrature points, the Jacobian in
//! tangent form, and emission of the force and one force + Jacobian function per ξ station.
//!
//! Each station gets its own [`Graph`], so its shape-function numbers are baked in and its DAG stays small.
//! On a prismatic reference the gradients are affine in the thickness coordinates over a station
//! ([`crate::element::station_geometry`]), so the points' weighted stress and tangent are summed into
//! thickness moments first and the element-sized contraction is done once per station instead of once per
//! point (which took 1.2–2.3× the flops on every element: see [`station_kernel`]). The Jacobian
//! K = ∂Q/∂e is symmetric (Q is the gradient of the strain energy): only its upper triangle is formed and
//! emitted, and the entry function mirrors it.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::column::layer_coordinates;
use crate::element::{LawPart, Point, StationNumbers, points, station_geometry, thickness};
use crate::emit::{FunctionSpec, OutputArray, Store, StoreMode, emit_function};
use crate::expr::{ExprId, Graph};
use crate::material::{Law, law, voigt_pairs};
use crate::reference::{local_frame, pull_back, to_local};
use crate::schedule::OpCount;
use crate::spec::{Geometry, HEAD_PARAMS, KernelSpec};
use std::ops::Range;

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

/// Force and upper-triangle Jacobian contributions of one quadrature point or one station.
struct PointKernel {
    /// Q_g, length n.
    force: Vec<ExprId>,
    /// (i, j, K_g[i][j]) for j ≥ i.
    upper: Vec<(usize, usize, ExprId)>,
}

/// The material response of one point, weighted by its dV0: P = F (wS) as `p[c][α]`, and (for the
/// Jacobian) the tangent Ã_(α,c),(δ,dd) = Σ_vu M_v,αc (wC)_vu M_u,δdd + δ_c,dd wS_αδ, slot (α, c) = α d + c.
struct Response {
    p: Vec<Vec<ExprId>>,
    a_tilde: Vec<Vec<ExprId>>,
}

/// E = ½(FᵀF − I), S = S(E) with tangent C = ∂S/∂E from the law's DAG, weighted by `weight`; M_v,αc =
/// ∂ε_v/∂F_cα (Voigt strain).
fn response(g: &mut Graph, d: usize, law: &Law, f: &[Vec<ExprId>], weight: ExprId, jacobian: bool) -> Response {
    // Voigt Green strain: normal entries E_αα = ½(F_:α·F_:α − 1), shear entries 2E_αβ = F_:α·F_:β.
    let pairs = voigt_pairs(d);
    let column = |f: &[Vec<ExprId>], a: usize| -> Vec<ExprId> { (0..d).map(|c| f[c][a]).collect() };
    let strain: Vec<ExprId> = pairs
        .iter()
        .map(|&(a, b)| {
            let (fa, fb) = (column(f, a), column(f, b));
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
    let ws_voigt: Vec<ExprId> = stress.iter().map(|&s| g.mul(weight, s)).collect();
    let mut ws = vec![vec![g.zero(); d]; d];
    for (v, &(a, b)) in pairs.iter().enumerate() {
        ws[a][b] = ws_voigt[v];
        ws[b][a] = ws_voigt[v];
    }
    // P = F (wS).
    let p: Vec<Vec<ExprId>> = (0..d).map(|c| (0..d).map(|alpha| g.dot(&f[c], &column(&ws, alpha))).collect()).collect();
    if !jacobian {
        return Response { p, a_tilde: Vec::new() };
    }
    // Tangent imported at this strain (constant for SVK), weighted.
    let flat: Vec<ExprId> = law.tangent.iter().flatten().copied().collect();
    let c_flat = g.import(&law.graph, &flat, &strain);
    let nv = pairs.len();
    let wc: Vec<Vec<ExprId>> = (0..nv).map(|u| (0..nv).map(|v| g.mul(weight, c_flat[u * nv + v])).collect()).collect();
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
    Response { p, a_tilde }
}

/// The element-sized contraction with gradients `grads[a][j]` (j over `grads[a].len()` gradient slots):
/// Q_(a,c) = Σ_j grads_a,j P_c,j and, given `a_hat` (slot (j, c) = j d + c, symmetric),
/// K_(a,c),(b,dd) = Σ_δ V_a,(c;δ,dd) grads_b,δ with V_a,(c;δ,dd) = Σ_j grads_a,j Â_(j,c),(δ,dd).
/// Zero gradients vanish from the DAG. Only the rows of the shapes `rows` are formed (`force` holds the
/// entries of those rows, in order).
fn contract(
    g: &mut Graph,
    d: usize,
    grads: &[Vec<ExprId>],
    p: &[Vec<ExprId>],
    a_hat: Option<&Vec<Vec<ExprId>>>,
    rows: Range<usize>,
) -> PointKernel {
    let shapes = grads.len();
    let slots = grads[0].len();
    let force: Vec<ExprId> = (rows.start * d..rows.end * d)
        .map(|i| {
            let (a, c) = (i / d, i % d);
            g.dot(&grads[a], &p[c])
        })
        .collect();
    let Some(a_hat) = a_hat else {
        return PointKernel { force, upper: Vec::new() };
    };
    let slot = |j: usize, c: usize| j * d + c;
    let mut upper = Vec::new();
    for a in rows {
        let v: Vec<Vec<Vec<ExprId>>> = (0..d)
            .map(|c| {
                (0..slots)
                    .map(|delta| {
                        (0..d)
                            .map(|dd| {
                                let col: Vec<ExprId> = (0..slots).map(|j| a_hat[slot(j, c)][slot(delta, dd)]).collect();
                                g.dot(&grads[a], &col)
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
                let col: Vec<ExprId> = (0..slots).map(|delta| v[c][delta][dd]).collect();
                let value = g.dot(&col, &grads[b]);
                upper.push((i, j, value));
            }
        }
    }
    PointKernel { force, upper }
}

/// F[c][β] = Σ_k e[k d + c] grads[k][β].
fn deformation_gradient(g: &mut Graph, d: usize, grads: &[Vec<ExprId>], coords: &[ExprId]) -> Vec<Vec<ExprId>> {
    (0..d)
        .map(|c| {
            (0..d)
                .map(|beta| {
                    let terms: Vec<ExprId> =
                        (0..grads.len()).map(|k| g.mul(grads[k][beta], coords[k * d + c])).collect();
                    g.sum(&terms)
                })
                .collect()
        })
        .collect()
}

/// The points of one station (same ξ, any layers and law parts) with the thickness summed first.
///
/// With ∇S_a,α(p) = Σ_m t_m(p) Gm_aα (t_0 ≡ 1, [`station_geometry`]): F(p) = Σ_m t_m(p) Fm with
/// Fm = Σ_k e_k ⊗ Gm_k, and
/// Q_(a,c) = Σ_(m,α) Gm_aα P̂_c,(m,α),       P̂_c,(m,α) = Σ_p t_m(p) P(p)_cα,
/// K_(a,c),(b,dd) = Σ_(m,α),(n,δ) Gm_aα Gn_bδ Â_(m,α,c),(n,δ,dd),  Â = Σ_p t_m(p) t_n(p) Ã(p)_(α,c),(δ,dd),
/// i.e. [`contract`] over the extended gradient slots (m, α), once per station instead of once per point.
/// Slots whose G column is zero for every shape (most Gm columns) are never formed.
///
/// Flops of force + Jacobian against contracting every point (the previous generator): Beam2D12 L1 5870 →
/// 3703, L4 22925 → 10423, its C0 column L2 14154 → 9625; BE24 18568 → 10327, BE24 Poisson split L1
/// 23054 → 12500, L3 68498 → 30194; Plate48 L1 263182 → 160286. No element is cheaper per point.
#[allow(clippy::too_many_arguments)]
fn station_kernel(
    g: &mut Graph,
    spec: &KernelSpec,
    laws: &[[Law; 3]],
    pts: &[&Point],
    coords: &[ExprId],
    reference: Option<&[ExprId]>,
    jacobian: bool,
    numbers: &mut StationNumbers,
) -> PointKernel {
    let m = station_moments(g, spec, laws, pts, coords, reference, jacobian, numbers);
    let shapes = m.ext.len();
    contract(g, spec.dim(), &m.ext, &m.p_hat, jacobian.then_some(&m.a_hat), 0..shapes)
}

/// The thickness moments of some points of one station, and the extended gradients they contract with.
struct Moments {
    /// `ext[k][(m, α)]` = Gm_kα.
    ext: Vec<Vec<ExprId>>,
    /// P̂_c,(m,α).
    p_hat: Vec<Vec<ExprId>>,
    /// Â, symmetric (empty for the force alone).
    a_hat: Vec<Vec<ExprId>>,
}

/// The station's gradient basis and its Gauss weight (the number after the gradients' numbers).
fn station_with_weight(
    g: &mut Graph,
    spec: &KernelSpec,
    pt: &Point,
    numbers: &mut StationNumbers,
) -> (crate::element::StationGeometry, ExprId) {
    let station = station_geometry(g, spec, pt.xi, numbers);
    let weight = numbers.number(g, pt.station_weight);
    (station, weight)
}

/// The extended gradients `ext[k][(m, α)]` = Gm_kα and which slots are not zero for every shape.
fn extended(g: &mut Graph, station: &crate::element::StationGeometry) -> (Vec<Vec<ExprId>>, Vec<bool>) {
    let nm = station.basis.len();
    let shapes = station.basis[0].len();
    let ext: Vec<Vec<ExprId>> =
        (0..shapes).map(|k| (0..nm).flat_map(|m| station.basis[m][k].iter().copied()).collect()).collect();
    let zero = g.zero();
    let slots = ext[0].len();
    let active = (0..slots).map(|j| ext.iter().any(|row| row[j] != zero)).collect();
    (ext, active)
}

/// See [`station_kernel`]: the moments P̂ and Â of `pts`. With `reference` (general geometry: the element's
/// reference coordinates e0) each point's response is formed in its local frame and pulled back to the
/// parametric gradients ([`crate::reference`]), so the moments contract exactly as on a prismatic element.
#[allow(clippy::too_many_arguments)]
fn station_moments(
    g: &mut Graph,
    spec: &KernelSpec,
    laws: &[[Law; 3]],
    pts: &[&Point],
    coords: &[ExprId],
    reference: Option<&[ExprId]>,
    jacobian: bool,
    numbers: &mut StationNumbers,
) -> Moments {
    let d = spec.dim();
    let (station, station_weight) = station_with_weight(g, spec, pts[0], numbers);
    let nm = station.basis.len();
    let slots = nm * d;
    let (ext, active) = extended(g, &station);
    let zero = g.zero();
    let one = g.one();
    let fm: Vec<Vec<Vec<ExprId>>> =
        station.basis.iter().map(|basis| deformation_gradient(g, d, basis, coords)).collect();
    // J0 = Σ_m t_m J0m over the station, like F.
    let j0m: Option<Vec<Vec<Vec<ExprId>>>> =
        reference.map(|e0| station.basis.iter().map(|basis| deformation_gradient(g, d, basis, e0)).collect());
    let n_hat = slots * d;
    // Running sums over the points (each point's terms are consumed where they are computed).
    let mut p_hat: Vec<Vec<ExprId>> = vec![vec![zero; slots]; d];
    let mut a_hat: Vec<Vec<ExprId>> = vec![vec![zero; n_hat]; if jacobian { n_hat } else { 0 }];
    for pt in pts {
        let layer_base = HEAD_PARAMS + pt.layer * spec.layer_params();
        debug_assert_eq!(pt.station_weight.to_bits(), pts[0].station_weight.to_bits());
        let (t, volume) = thickness(g, spec, pt, layer_base);
        let weight = g.mul(station_weight, volume);
        let tt: Vec<ExprId> = std::iter::once(one).chain(t).collect();
        let f = at_thickness(g, &tt, &fm);
        let law = &laws[pt.layer][pt.part as usize];
        let r = match &j0m {
            None => response(g, d, law, &f, weight, jacobian),
            Some(j0m) => {
                let j0 = at_thickness(g, &tt, j0m);
                let (a, det) = local_frame(g, &j0);
                let f_local = to_local(g, &f, &a);
                let weight = g.mul(weight, det);
                let r = response(g, d, law, &f_local, weight, jacobian);
                let (p, a_tilde) = pull_back(g, &a, &r.p, &r.a_tilde);
                Response { p, a_tilde }
            }
        };
        for (c, row) in p_hat.iter_mut().enumerate() {
            for j in (0..slots).filter(|&j| active[j]) {
                let (m, alpha) = (j / d, j % d);
                let term = g.mul(tt[m], r.p[c][alpha]);
                row[j] = g.accumulate(row[j], term);
            }
        }
        if !jacobian {
            continue;
        }
        for i in (0..n_hat).filter(|&i| active[i / d]) {
            let (m, alpha, c) = (i / (d * d), (i / d) % d, i % d);
            for j in (i..n_hat).filter(|&j| active[j / d]) {
                let (n, delta, dd) = (j / (d * d), (j / d) % d, j % d);
                let s = g.mul(tt[m], tt[n]);
                let term = g.mul(s, r.a_tilde[alpha * d + c][delta * d + dd]);
                a_hat[i][j] = g.accumulate(a_hat[i][j], term);
            }
        }
    }
    for i in 0..a_hat.len() {
        for j in 0..i {
            a_hat[i][j] = a_hat[j][i];
        }
    }
    Moments { ext, p_hat, a_hat }
}

/// `Σ_m tt[m] fm[m]` of d × d tables.
fn at_thickness(g: &mut Graph, tt: &[ExprId], fm: &[Vec<Vec<ExprId>>]) -> Vec<Vec<ExprId>> {
    let d = fm[0].len();
    (0..d)
        .map(|c| {
            (0..d)
                .map(|beta| {
                    let terms: Vec<ExprId> = (0..tt.len()).map(|m| g.mul(tt[m], fm[m][c][beta])).collect();
                    g.sum(&terms)
                })
                .collect()
        })
        .collect()
}

/// Each region's element coordinates (`coords`) and, on a general geometry, its reference coordinates e0
/// (`Param(prismatic_params + i)` in the inputs' layout, mapped like the inputs for a C0 column).
fn region_coordinates(g: &mut Graph, spec: &KernelSpec) -> (Vec<Vec<ExprId>>, Option<Vec<Vec<ExprId>>>) {
    let n = spec.n_coords();
    let base = spec.prismatic_params();
    let input = |g: &mut Graph, i: usize| g.input(i);
    let reference = move |g: &mut Graph, i: usize| g.param(base + i);
    let map = |g: &mut Graph, leaf: &dyn Fn(&mut Graph, usize) -> ExprId| -> Vec<Vec<ExprId>> {
        match spec.column {
            None => {
                let e: Vec<ExprId> = (0..n).map(|i| leaf(g, i)).collect();
                vec![e; spec.layers]
            }
            Some(r) => layer_coordinates(g, spec, r, leaf),
        }
    };
    let coords = map(g, &input);
    let e0 = (spec.geometry == Geometry::General).then(|| map(g, &reference));
    (coords, e0)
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
    numbers: &mut StationNumbers,
) -> crate::emit::EmittedFunction {
    let n = spec.n_coords();
    let n_element = spec.element_coords();
    let mut g = Graph::new();
    // Element coordinates of each layer: the kernel inputs, or (C0 column) linear in them.
    let (layer_coords, layer_reference) = region_coordinates(&mut g, spec);
    let zero = g.zero();
    let mut force = vec![zero; n];
    let mut upper = vec![zero; n * (n + 1) / 2];
    // Regions of points sharing element coordinates: the whole group, or (C0 column) each layer.
    let regions = if spec.column.is_some() { spec.layers } else { 1 };
    for layer in 0..regions {
        let pts: Vec<&Point> = group.iter().filter(|p| spec.column.is_none() || p.layer == layer).collect();
        if pts.is_empty() {
            continue;
        }
        // Sum over the region's points (or stations) in its element coordinates first, then map once to the
        // inputs; running sums, so each contribution is consumed where it is computed.
        let mut q_e = vec![g.zero(); n_element];
        let mut k_e = vec![vec![g.zero(); n_element]; n_element];
        let mut add = |g: &mut Graph, c: PointKernel| {
            for (i, &v) in c.force.iter().enumerate() {
                q_e[i] = g.accumulate(q_e[i], v);
            }
            for &(i, j, v) in &c.upper {
                k_e[i][j] = g.accumulate(k_e[i][j], v);
            }
        };
        for station in stations(&pts) {
            let reference = layer_reference.as_ref().map(|r| r[layer].as_slice());
            let c = station_kernel(&mut g, spec, laws, &station, &layer_coords[layer], reference, jacobian, numbers);
            add(&mut g, c);
        }
        for i in 0..n_element {
            for j in 0..i {
                k_e[i][j] = k_e[j][i];
            }
        }
        match spec.column {
            None => {
                for i in 0..n {
                    force[i] = g.accumulate(force[i], q_e[i]);
                    if jacobian {
                        for j in i..n {
                            let idx = packed_upper(n, i, j);
                            upper[idx] = g.accumulate(upper[idx], k_e[i][j]);
                        }
                    }
                }
            }
            Some(_) => {
                // Q_col = Tᵀ Q_e and K_col = Tᵀ K_e T with T = ∂ê/∂q (linear, thickness-dependent).
                let t = jacobian_of(&mut g, &layer_coords[layer], n);
                for m in 0..n {
                    let col: Vec<ExprId> = (0..n_element).map(|i| t[i][m]).collect();
                    let v = g.dot(&col, &q_e);
                    force[m] = g.accumulate(force[m], v);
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
                            let v = g.dot(&tm, &col);
                            let idx = packed_upper(n, m, mm);
                            upper[idx] = g.accumulate(upper[idx], v);
                        }
                    }
                }
            }
        }
    }
    let mut stores: Vec<Store> = force
        .iter()
        .enumerate()
        .map(|(i, &value)| Store { output: 0, index: i, value, mode: StoreMode::Accumulate })
        .collect();
    let mut outputs = vec![OutputArray { name: "q".into(), len: n }];
    if jacobian {
        for (index, &value) in upper.iter().enumerate() {
            stores.push(Store { output: 1, index, value, mode: StoreMode::Accumulate });
        }
        outputs.push(OutputArray { name: "k".into(), len: n * (n + 1) / 2 });
    }
    let slots = numbers.values.len();
    let (listed, doc) = if slots == 0 {
        (group.to_vec(), "")
    } else {
        let first: Vec<Point> = group.iter().filter(|p| p.xi == group[0].xi).copied().collect();
        (first, " Run once per station: `p` is the parameters followed by the station's numbers.")
    };
    let layers: Vec<String> = listed
        .iter()
        .map(|p| {
            let xi = if slots == 0 { format!("ξ {:?}, ", p.xi) } else { String::new() };
            format!("({xi}layer {}, t {}, s {}, {:?})", p.layer, p.t, p.s, p.part)
        })
        .collect();
    emit_function(
        &g,
        &FunctionSpec {
            name: name.into(),
            public: false,
            inline_never: true,
            doc: Some(format!("{} quadrature points: {}.{doc}", listed.len(), layers.join(", "))),
            inputs: ("e".into(), n),
            params: ("p".into(), spec.n_params() + slots),
            outputs,
            stores,
        },
    )
}

/// Flops above which one station function's code outgrows the instruction cache: measured here (64 KiB
/// L1i), station functions of ≤ 4.9k flops ran at 9–10 GFLOP/s and of 9–10k flops at ~2 GFLOP/s.
const STATION_FLOPS: u64 = 5000;

/// Flops of each part of a station too long for one function ([`STATION_FLOPS`]): chunks of layers adding
/// into the station's moments, then blocks of rows of the contraction. Plate48 L1 force + Jacobian: 72 µs as
/// one station function, 22 µs in parts of ≤ 5000 flops, 17 µs of ≤ 2500 (single runs on a shared machine).
const PART_FLOPS: u64 = 2500;

/// An entry of the moments array of a split station: P̂_c,j, or Â_i,j (i ≤ j).
#[derive(Clone, Copy)]
enum MomentEntry {
    P(usize, usize),
    A(usize, usize),
}

/// The non-zero moments of a station, in a fixed order.
fn moment_layout(spec: &KernelSpec, pt: &Point) -> Vec<MomentEntry> {
    let d = spec.dim();
    let mut g = Graph::new();
    let (station, _) = station_with_weight(&mut g, spec, pt, &mut StationNumbers::slots(spec.n_params()));
    let (_, active) = extended(&mut g, &station);
    let slots = active.len();
    let mut layout = Vec::new();
    for c in 0..d {
        layout.extend((0..slots).filter(|&j| active[j]).map(|j| MomentEntry::P(c, j)));
    }
    let n_hat = slots * d;
    for i in (0..n_hat).filter(|&i| active[i / d]) {
        layout.extend((i..n_hat).filter(|&j| active[j / d]).map(|j| MomentEntry::A(i, j)));
    }
    layout
}

/// A split station, first part: one function adding the moments of `pts` (some points of one station) into
/// `m` (layout [`moment_layout`]).
fn emit_station_points(
    spec: &KernelSpec,
    laws: &[[Law; 3]],
    pts: &[Point],
    name: &str,
    layout: &[MomentEntry],
) -> crate::emit::EmittedFunction {
    let n = spec.n_coords();
    let mut g = Graph::new();
    assert!(spec.column.is_none(), "{spec}: column stations split by layers, not into moments");
    let (coords, reference) = region_coordinates(&mut g, spec);
    let mut numbers = StationNumbers::slots(spec.n_params());
    let refs: Vec<&Point> = pts.iter().collect();
    let reference = reference.as_ref().map(|r| r[0].as_slice());
    let m = station_moments(&mut g, spec, laws, &refs, &coords[0], reference, true, &mut numbers);
    let stores = layout
        .iter()
        .enumerate()
        .map(|(index, entry)| {
            let value = match *entry {
                MomentEntry::P(c, j) => m.p_hat[c][j],
                MomentEntry::A(i, j) => m.a_hat[i][j],
            };
            Store { output: 0, index, value, mode: StoreMode::Accumulate }
        })
        .collect();
    let listed: Vec<String> =
        pts.iter().map(|p| format!("(layer {}, t {}, s {}, {:?})", p.layer, p.t, p.s, p.part)).collect();
    emit_function(
        &g,
        &FunctionSpec {
            name: name.into(),
            public: false,
            inline_never: true,
            doc: Some(format!(
                "Thickness moments of {} quadrature points of a station: {}. Run once per station: `p` is the \
                 parameters followed by the station's numbers.",
                pts.len(),
                listed.join(", ")
            )),
            inputs: ("e".into(), n),
            params: ("p".into(), spec.n_params() + numbers.values.len()),
            outputs: vec![OutputArray { name: "m".into(), len: layout.len() }],
            stores,
        },
    )
}

/// A split station, second part: one function contracting the moments `m` with the gradients for the rows
/// of the shapes `rows` of Q and of the upper triangle of K.
fn emit_station_rows(
    spec: &KernelSpec,
    pt: &Point,
    name: &str,
    layout: &[MomentEntry],
    rows: Range<usize>,
) -> crate::emit::EmittedFunction {
    let n = spec.n_coords();
    let d = spec.dim();
    let mut g = Graph::new();
    let mut numbers = StationNumbers::slots(spec.n_params());
    let (station, _) = station_with_weight(&mut g, spec, pt, &mut numbers);
    let (ext, _) = extended(&mut g, &station);
    let slots = ext[0].len();
    let zero = g.zero();
    let mut p_hat = vec![vec![zero; slots]; d];
    let mut a_hat = vec![vec![zero; slots * d]; slots * d];
    for (k, entry) in layout.iter().enumerate() {
        let v = g.input(k);
        match *entry {
            MomentEntry::P(c, j) => p_hat[c][j] = v,
            MomentEntry::A(i, j) => {
                a_hat[i][j] = v;
                a_hat[j][i] = v;
            }
        }
    }
    let first = rows.start * d;
    let pk = contract(&mut g, d, &ext, &p_hat, Some(&a_hat), rows.clone());
    let mut stores: Vec<Store> = pk
        .force
        .iter()
        .enumerate()
        .map(|(k, &value)| Store { output: 0, index: first + k, value, mode: StoreMode::Accumulate })
        .collect();
    stores.extend(pk.upper.iter().map(|&(i, j, value)| Store {
        output: 1,
        index: packed_upper(n, i, j),
        value,
        mode: StoreMode::Accumulate,
    }));
    emit_function(
        &g,
        &FunctionSpec {
            name: name.into(),
            public: false,
            inline_never: true,
            doc: Some(format!(
                "Rows of shapes {}..{} of Q and K from a station's thickness moments `m`. Run once per station.",
                rows.start, rows.end
            )),
            inputs: ("m".into(), layout.len()),
            params: ("p".into(), spec.n_params() + numbers.values.len()),
            outputs: vec![
                OutputArray { name: "q".into(), len: n },
                OutputArray { name: "k".into(), len: n * (n + 1) / 2 },
            ],
            stores,
        },
    )
}

/// The numbers of one station, in slot order: what its station function reads after the parameters.
fn station_numbers(spec: &KernelSpec, station: &[Point]) -> Vec<f64> {
    let mut g = Graph::new();
    let mut numbers = StationNumbers::slots(spec.n_params());
    station_geometry(&mut g, spec, station[0].xi, &mut numbers);
    numbers.number(&mut g, station[0].station_weight);
    numbers.values
}

/// Number of shape functions of the spec's element.
fn n_element_shapes(spec: &KernelSpec) -> usize {
    crate::element::shapes(spec.element)
}

/// `ops` run `n` times.
fn times(ops: OpCount, n: u64) -> OpCount {
    OpCount { adds: ops.adds * n, muls: ops.muls * n, divs: ops.divs * n, special: ops.special * n }
}

/// `pts` grouped by station (equal ξ), in order of first appearance.
fn stations<'a>(pts: &[&'a Point]) -> Vec<Vec<&'a Point>> {
    let mut out: Vec<Vec<&Point>> = Vec::new();
    for &pt in pts {
        match out.iter_mut().find(|s| s[0].xi == pt.xi) {
            Some(station) => station.push(pt),
            None => out.push(vec![pt]),
        }
    }
    out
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
    // ξ-parts of r_x, parameter products): one graph per station keeps that shared.
    let mut stations: Vec<Vec<Point>> = Vec::new();
    for pt in &pts {
        match stations.last_mut() {
            Some(group) if group[0].xi == pt.xi => group.push(*pt),
            _ => stations.push(vec![*pt]),
        }
    }
    // laws[layer][part]: the whole law, or the two halves of the Poisson split.
    let laws: Vec<[Law; 3]> = (0..spec.layers)
        .map(|layer| {
            let base = HEAD_PARAMS + layer * spec.layer_params() + 2;
            [LawPart::Whole, LawPart::NuZero, LawPart::Poisson]
                .map(|part| law(spec.material, spec.dim(), base, part, spec.split_layout()))
        })
        .collect();
    // Every station runs the same code: the numbers that depend on ξ (shape-function polynomials, the ξ
    // weight) are read from a table after the parameters instead of being baked in, so one station function
    // serves all of them. Baked per-station functions were as many flops but 2–3× slower once their code
    // outgrew the instruction cache (measured: Beam2D12 L3, BE24, C0 columns at ~4 GFLOP/s).
    let table: Vec<Vec<f64>> = stations.iter().map(|station| station_numbers(spec, station)).collect();
    let slots = table[0].len();
    assert!(table.iter().all(|t| t.len() == slots), "{spec}: stations ask for different numbers");
    for station in &stations[1..] {
        let same = station.len() == stations[0].len()
            && station.iter().zip(&stations[0]).all(|(a, b)| {
                (a.layer, a.part, a.t.to_bits(), a.s.to_bits(), a.thickness_weight.to_bits())
                    == (b.layer, b.part, b.t.to_bits(), b.s.to_bits(), b.thickness_weight.to_bits())
            });
        assert!(same, "{spec}: stations with different thickness points cannot share code");
    }
    let n_stations = stations.len() as u64;
    let np_station = np + slots;
    let rows: Vec<TokenStream> = table
        .iter()
        .map(|row| {
            let v = row.iter().map(|&x| quote! { #x });
            quote! { [#(#v),*] }
        })
        .collect();
    let n_rows = rows.len();
    let mut functions = Vec::new();
    let mut ops_force = OpCount::default();
    let mut ops_jacobian = OpCount::default();
    let mut lets = 0;
    // The force alone: one function for the whole element with every number baked in, unless that gets long.
    let whole_force = (pts.len() <= 48)
        .then(|| emit_group(spec, &laws, &pts, "force_part_0", false, &mut StationNumbers::baked()))
        .filter(|f| f.ops.flops() <= STATION_FLOPS);
    let force_body = if let Some(f) = whole_force {
        ops_force += f.ops;
        lets += f.lets;
        functions.push(f.source);
        quote! { force_part_0(e, p, q); }
    } else {
        let mut numbers = StationNumbers::slots(np);
        let f = emit_group(spec, &laws, &stations[0], "force_station", false, &mut numbers);
        assert_eq!(numbers.values, table[0], "{spec}: force and table disagree on the station numbers");
        ops_force += times(f.ops, n_stations);
        lets += f.lets;
        functions.push(f.source);
        quote! {
            let mut ps = [0.0f64; #np_station];
            ps[..#np].copy_from_slice(p);
            for row in STATIONS.iter() {
                ps[#np..].copy_from_slice(row);
                force_station(e, &ps, q);
            }
        }
    };
    let mut numbers = StationNumbers::slots(np);
    let j = emit_group(spec, &laws, &stations[0], "jacobian_station", true, &mut numbers);
    assert_eq!(numbers.values, table[0], "{spec}: Jacobian and table disagree on the station numbers");
    let jacobian_body = if j.ops.flops() <= STATION_FLOPS {
        ops_jacobian += times(j.ops, n_stations);
        lets += j.lets;
        functions.push(j.source);
        quote! {
            for row in STATIONS.iter() {
                ps[#np..].copy_from_slice(row);
                jacobian_station(e, &ps, q, &mut upper);
            }
        }
    } else if spec.column.is_some() {
        // A C0 column station too long for one function: each layer is its own element (moments, contraction
        // and T-transform), so chunks of whole layers are natural parts; each runs over all stations before the
        // next.
        let first = &stations[0];
        let per_layer = j.ops.flops() / spec.layers as u64;
        let per_chunk = (STATION_FLOPS / per_layer.max(1)).max(1) as usize;
        let layers: Vec<usize> = (0..spec.layers).collect();
        let mut parts = Vec::new();
        for (c, chunk) in layers.chunks(per_chunk).enumerate() {
            let name = format!("jacobian_layers_{c}");
            let pts: Vec<Point> = first.iter().filter(|p| chunk.contains(&p.layer)).copied().collect();
            let mut numbers = StationNumbers::slots(np);
            let f = emit_group(spec, &laws, &pts, &name, true, &mut numbers);
            assert_eq!(numbers.values, table[0], "{spec}: layer chunk and table disagree on the station numbers");
            ops_jacobian += times(f.ops, n_stations);
            lets += f.lets;
            functions.push(f.source);
            let ident = Ident::new(&name, Span::call_site());
            parts.push(quote! {
                for row in STATIONS.iter() {
                    ps[#np..].copy_from_slice(row);
                    #ident(e, &ps, q, &mut upper);
                }
            });
        }
        quote! { #(#parts)* }
    } else {
        // Too long for one function: the station's points in chunks of whole layers, each adding into the
        // station's moments, then the contraction in blocks of rows; each part runs over all stations before
        // the next, so only one part's code is hot at a time.
        let first = &stations[0];
        let layout = moment_layout(spec, &first[0]);
        let n_moments = layout.len();
        let by_layer: Vec<Vec<Point>> =
            (0..spec.layers).map(|layer| first.iter().filter(|p| p.layer == layer).copied().collect()).collect();
        let one_layer = emit_station_points(spec, &laws, &by_layer[0], "station_points_0", &layout);
        let per_chunk = (PART_FLOPS / one_layer.ops.flops().max(1)).max(1) as usize;
        let mut parts = Vec::new();
        for (c, chunk) in by_layer.chunks(per_chunk).enumerate() {
            let name = format!("station_points_{c}");
            let pts: Vec<Point> = chunk.iter().flatten().copied().collect();
            let f = emit_station_points(spec, &laws, &pts, &name, &layout);
            ops_jacobian += times(f.ops, n_stations);
            lets += f.lets;
            functions.push(f.source);
            let ident = Ident::new(&name, Span::call_site());
            parts.push(quote! {
                for (s, row) in STATIONS.iter().enumerate() {
                    ps[#np..].copy_from_slice(row);
                    #ident(e, &ps, &mut m[s]);
                }
            });
        }
        let shapes = n_element_shapes(spec);
        let all_rows = emit_station_rows(spec, &first[0], "station_rows_0", &layout, 0..shapes);
        let blocks = all_rows.ops.flops().div_ceil(PART_FLOPS).max(1) as usize;
        // Blocks of shapes with about equal work: a shape's rows of the upper triangle plus its share of V.
        let d = spec.dim();
        let work: Vec<usize> =
            (0..shapes).map(|a| (0..d).map(|c| n - (a * d + c)).sum::<usize>() + n_moments).collect();
        let total: usize = work.iter().sum();
        let mut bounds = vec![0];
        let mut acc = 0;
        for (a, w) in work.iter().enumerate() {
            acc += w;
            if bounds.len() < blocks && acc * blocks >= total * bounds.len() && a + 1 < shapes {
                bounds.push(a + 1);
            }
        }
        bounds.push(shapes);
        for (b, range) in bounds.windows(2).enumerate() {
            let name = format!("station_rows_{b}");
            let f = emit_station_rows(spec, &first[0], &name, &layout, range[0]..range[1]);
            ops_jacobian += times(f.ops, n_stations);
            lets += f.lets;
            functions.push(f.source);
            let ident = Ident::new(&name, Span::call_site());
            parts.push(quote! {
                for (s, row) in STATIONS.iter().enumerate() {
                    ps[#np..].copy_from_slice(row);
                    #ident(&m[s], &ps, q, &mut upper);
                }
            });
        }
        quote! {
            let mut m = [[0.0f64; #n_moments]; #n_rows];
            #(#parts)*
        }
    };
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
        /// The numbers of each station (ξ-polynomials of the shape functions, Gauss weight), read by the
        /// station functions after the parameters.
        const STATIONS: [[f64; #slots]; #n_rows] = [#(#rows),*];
        /// Elastic force `q = Q(e)`.
        pub fn force(e: &[f64; #n], p: &[f64; #np], q: &mut [f64; #n]) {
            *q = [0.0; #n];
            #force_body
        }
        /// Elastic force `q = Q(e)` and Jacobian `k = ∂Q/∂e` (row-major, symmetric).
        pub fn force_jacobian(e: &[f64; #n], p: &[f64; #np], q: &mut [f64; #n], k: &mut [f64; #n * #n]) {
            *q = [0.0; #n];
            let mut upper = [0.0f64; #n_upper];
            let mut ps = [0.0f64; #np_station];
            ps[..#np].copy_from_slice(p);
            #jacobian_body
            #(#mirror)*
        }
    };
    let module = spec.module_name();
    let mut source = String::new();
    source.push_str(&format!(
        "// @generated by ancf-codegen — do not edit.\n// spec: {spec}\n// quadrature points: {}\n\
         // flops per element evaluation: force {flops_force} ({ops_force:?}), force + Jacobian {flops_jacobian} ({ops_jacobian:?})\n\
         // let statements: {lets}\n// stations: {n_rows} (the station functions run once per station, its numbers from STATIONS)\n",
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

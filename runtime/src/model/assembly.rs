//! Reduced assembly: Q_r = Tᵀ Q(e(q)) and K_r = Tᵀ K T over the independent coordinates q of a
//! [`Reduction`], with e = T q + e_p.
//!
//! Everything that does not change between Newton iterations is precomputed once in [`ReducedModel::new`]:
//! per element the local block T_e (element coordinates × the element's reduced dofs), or a direct scatter map
//! when T_e is a pure selection (every row empty or a single 1.0); the sparse pattern of K_r (all entries,
//! upper and lower, sorted by column then row, with the full diagonal); and, per element, the positions of its
//! reduced block in the value array. An iteration then only evaluates kernels and adds values.
//!
//! Elements are processed in batches: gather the coordinates of a batch, call the kernels of the whole batch,
//! then scatter the batch. That keeps the element results in cache (a batch is a few hundred KiB) and lets
//! [`ReducedModel::evaluate_timed`] time the kernel calls apart from the assembly with two clock reads per batch
//! instead of per element (a kernel call takes 0.5–50 µs, a clock read ~25 ns).
//!
//! Elements are grouped by [`colour_elements`] so that no two of a group share a reduced dof; the groups are
//! assembled one after another, each split between [`ReducedModel::with_threads`] threads. Contributions reach
//! each entry in (group, element) order whatever the thread count or batch size, so results are bit-identical
//! for any number of threads.

use std::sync::Arc;
use std::time::Instant;

use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};

use super::Model;
use super::colouring::colour_elements;
use super::pattern::{Pattern, block_positions, pattern};
use crate::constraints::Reduction;
use crate::error::Error;
use crate::kernel::ElementKernel;
use crate::kernel::batched::{
    batch_elements, force_packed_jacobian_slots, force_slots, leaves_packed_jacobian, unpack_upper,
};

/// Work Σ n_e² (n_e the element's coordinates) a thread of a colour group must get before the group is split:
/// starting a thread costs ~20–50 µs, an element's force + Jacobian 3–15 ns per Jacobian entry (Beam2D12
/// 0.5–1 µs at n_e = 12, Plate48 20–40 µs at 48). 60 000 is ≥ 0.2 ms of kernel work per thread: a 64-element
/// beam (groups of 32 × 144) stays on one thread, a plate's groups (256 × 2 304) are split.
const WORK_PER_THREAD: usize = 60_000;

/// Marks a prescribed coordinate in [`LocalMap::Selection`]'s maps: no reduced force or tangent entry.
const NONE: u32 = u32::MAX;

/// How an element's local coordinates map to its reduced dofs.
enum LocalMap {
    /// T_e is a selection (every row empty or a single 1.0): element force entry a goes to `force[a]` of Q_r and
    /// each element Jacobian entry to one position of K_r's value array, or nowhere ([`NONE`]: a prescribed
    /// coordinate); `all_free` when no entry is [`NONE`]. u32 halves the index traffic (a 32 × 32 plate reads
    /// 2.4 M of them per assembly). The order of `values` is the order the scatter reads K_e in:
    ///
    /// * `packed_order` — the element's kernel leaves its Jacobian packed
    ///   (`kernel::batched::force_packed_jacobian_slots`) and no two of its coordinates share a reduced dof, so
    ///   every entry of K_e has a K_r position of its own: row by row of the upper triangle, for row i the
    ///   diagonal's position p_ii, then for each j > i the pair p_ij, p_ji. The packed Jacobian is read once, in
    ///   order, each entry added to its two places, map and values read in sequence (a full K_e, should one
    ///   come, adds K_ij at p_ij and K_ji at p_ji).
    /// * otherwise (a scalar kernel's full K_e, or a tie inside the element): row-major, entry (a, b) at
    ///   `values[a n_e + b]`, read with K_e in one pass; a packed Jacobian is unpacked first, so colliding
    ///   entries are summed in the row-major order.
    ///
    /// Either way each position receives the same additions in the same order as from the full matrix, so the
    /// same bits.
    Selection { force: Vec<u32>, values: Vec<u32>, all_free: bool, packed_order: bool },
    /// General T_e, n_e × m_e, by rows: `rows[a]` = the (local reduced slot, value) pairs of row a in increasing
    /// slot order. Tie rows leave most rows with one entry, so the products cost O(n_e · nnz(T_e)) instead of
    /// the dense O(n_e² m_e), with the same sums in the same order. `positions[a m_e + b]` is reduced block
    /// entry (a, b)'s position in the K_r value array.
    Sparse { rows: Vec<Vec<(usize, f64)>>, positions: Vec<u32> },
}

/// Precomputed per-element data.
struct ElementMap {
    /// Reduced dofs the element touches (sorted, unique); m_e = len.
    dofs: Vec<usize>,
    map: LocalMap,
    /// 1 + the largest K_r position in `map` (0 when it has none): bounds the unchecked scatter.
    top: usize,
}

/// Scratch of the dense T_e products, sized for the largest element (reused: no allocation per element).
#[derive(Default)]
struct Scratch {
    w: Vec<f64>,
    fr: Vec<f64>,
    kr: Vec<f64>,
    /// A packed element Jacobian unpacked, where the map needs the full matrix.
    full: Vec<f64>,
}

/// Element inputs and results of one batch: slot `s` holds coordinates at `e[s·n..]`, forces at `f[s·n..]` and
/// the Jacobian at `k[s·n²..]`, n the largest element size.
#[derive(Default)]
struct Batch {
    e: Vec<f64>,
    f: Vec<f64>,
    k: Vec<f64>,
    /// Per slot: its Jacobian is the packed upper triangle (a batched kernel's), not the full matrix.
    packed: Vec<bool>,
}

/// One thread's batch and scratch, kept between assemblies.
#[derive(Default)]
struct ShareBuffers {
    batch: Batch,
    scratch: Scratch,
}

/// The buffers of [`ReducedModel::evaluate_into`], reused across Newton iterations and load steps: raw
/// coordinates, Q_r, the values of K_r and each thread's batch. Get them from [`ReducedModel::buffers`].
pub struct AssemblyBuffers {
    e_raw: Vec<f64>,
    force: Vec<f64>,
    values: Vec<f64>,
    shares: Vec<ShareBuffers>,
}

impl AssemblyBuffers {
    /// Q_r = Tᵀ Q(e(q)) of the last evaluation.
    pub fn force(&self) -> &[f64] {
        &self.force
    }

    /// The values of K_r of the last evaluation with a tangent, in the pattern's order (empty before the first;
    /// force-only evaluations leave them as they were).
    pub fn tangent_values(&self) -> &[f64] {
        &self.values
    }
}

/// A [`Model`] seen through a [`Reduction`]: the static problem in independent coordinates q.
pub struct ReducedModel<'a> {
    model: &'a Model,
    reduction: &'a Reduction,
    elements: Vec<ElementMap>,
    pattern: SymbolicSparseColMat<usize>,
    external: Vec<f64>,
    reference_q: Vec<f64>,
    max_n: usize,
    max_m: usize,
    /// Element indices in groups without shared dofs, assembled group after group.
    groups: Vec<Vec<usize>>,
    /// Per group, its work estimate Σ n_e² (element coordinates squared: the Jacobian's entries).
    group_work: Vec<usize>,
    /// Threads each group is split between at most (≥ 1).
    threads: usize,
    /// Work (Σ n_e²) a thread must get before a group is split ([`WORK_PER_THREAD`]).
    work_per_thread: usize,
    /// Inconsistency found while building (reported by `evaluate`, since `new` cannot fail).
    invalid: Option<(String, String)>,
}

/// The force vector and tangent values, added into by several threads at once.
///
/// Safety: threads add only the contributions of elements of one colour group at a time, whose reduced dofs —
/// hence force entries and tangent positions — are disjoint, so no entry is written by two threads; the
/// buffers outlive the scoped threads.
#[derive(Clone, Copy)]
struct Accumulator {
    force: *mut f64,
    n_force: usize,
    values: *mut f64,
    n_values: usize,
}

// SAFETY: see the type's docs; the raw pointers are only dereferenced within the bounds checked in `add_*`.
unsafe impl Send for Accumulator {}
// SAFETY: as above.
unsafe impl Sync for Accumulator {}

impl Accumulator {
    fn new(force: &mut [f64], values: &mut [f64]) -> Self {
        Accumulator {
            force: force.as_mut_ptr(),
            n_force: force.len(),
            values: values.as_mut_ptr(),
            n_values: values.len(),
        }
    }

    fn add_force(&self, i: usize, v: f64) {
        assert!(i < self.n_force, "assembly map out of range (checked at construction)");
        // SAFETY: in bounds; no other thread writes entry i (disjoint colour group).
        unsafe { *self.force.add(i) += v }
    }

    /// The packed upper triangle `upper` (row by row) of an n × n symmetric matrix through a packed-order map
    /// `at` (see [`LocalMap::Selection`]): the diagonal entry of row i to its position, each entry right of it to
    /// its pair of positions. One pass over `upper` and one over `at`, both in sequence.
    fn add_packed_values(&self, at: &[u32], n: usize, upper: &[f64], all_free: bool, top: usize) {
        assert!(
            top <= self.n_values && at.len() >= n * n && upper.len() >= n * (n + 1) / 2,
            "assembly map out of range (checked at construction)"
        );
        let (mut at, mut upper) = (at, upper);
        for i in 0..n {
            let (row_at, rest_at) = at.split_at(1 + 2 * (n - 1 - i));
            let (row, rest) = upper.split_at(n - i);
            self.add_one(row_at[0], row[0], all_free);
            for (pair, &x) in row_at[1..].chunks_exact(2).zip(&row[1..]) {
                self.add_one(pair[0], x, all_free);
                self.add_one(pair[1], x, all_free);
            }
            (at, upper) = (rest_at, rest);
        }
    }

    /// A full row-major n × n matrix `k` through a packed-order map `at`: K_ii, then K_ij and K_ji for j > i.
    fn add_full_in_packed_order(&self, at: &[u32], n: usize, k: &[f64], all_free: bool, top: usize) {
        assert!(top <= self.n_values && at.len() >= n * n && k.len() >= n * n, "assembly map out of range");
        let mut at = at;
        for i in 0..n {
            let (row_at, rest_at) = at.split_at(1 + 2 * (n - 1 - i));
            let (row, column) = (&k[i * n + i..(i + 1) * n], k[i * n + i..].iter().step_by(n));
            self.add_one(row_at[0], row[0], all_free);
            for ((pair, &upper), &lower) in row_at[1..].chunks_exact(2).zip(&row[1..]).zip(column.skip(1)) {
                self.add_one(pair[0], upper, all_free);
                self.add_one(pair[1], lower, all_free);
            }
            at = rest_at;
        }
    }

    /// values[p] += x, unless p is [`NONE`] (`all_free`: there is none). Callers have checked the map's `top`
    /// against the value array once.
    #[inline(always)]
    fn add_one(&self, p: u32, x: f64, all_free: bool) {
        if all_free || p != NONE {
            // SAFETY: p < top ≤ n_values (checked by the caller; NONE skipped); no other thread writes entry p
            // (disjoint colour group).
            unsafe { *self.values.add(p as usize) += x }
        }
    }

    /// values[at[i]] += v[i] for every i (in order), skipping [`NONE`] entries unless `all_free` says there are
    /// none. `top` bounds the indices (1 + the largest, precomputed with the map): one check per call, not per
    /// entry.
    fn add_values(&self, at: &[u32], v: &[f64], all_free: bool, top: usize) {
        assert!(top <= self.n_values && at.len() <= v.len(), "assembly map out of range (checked at construction)");
        // Two loops, so that the NONE test is compiled out of the common all-free one.
        if all_free {
            at.iter().zip(v).for_each(|(&p, &x)| self.add_one(p, x, true));
        } else {
            at.iter().zip(v).for_each(|(&p, &x)| self.add_one(p, x, false));
        }
    }
}

/// What one thread's share of a group cost, and the first (lowest-index) element that failed.
struct Share {
    kernel_s: f64,
    busy_s: f64,
    error: Option<(usize, Error)>,
}

impl<'a> ReducedModel<'a> {
    /// Precomputes element maps, the K_r pattern, Tᵀ F_ext and the reference q. Inconsistent sizes (element
    /// dofs out of range, kernel/parameter length mismatch, reduction of another model) are reported as
    /// [`Error::InvalidModel`] by [`evaluate`](Self::evaluate).
    pub fn new(model: &'a Model, reduction: &'a Reduction) -> Self {
        Self::build(model, reduction, leaves_packed_jacobian)
    }

    /// [`new`](Self::new), with `packed(kernel)` telling whether an element's Jacobian comes packed (tests order
    /// the maps either way for any kernel).
    fn build(model: &'a Model, reduction: &'a Reduction, packed: impl Fn(&Arc<dyn ElementKernel>) -> bool) -> Self {
        let n = reduction.n_reduced();
        let invalid = check_consistency(model, reduction);
        let mut elements = Vec::with_capacity(model.elements.len());
        let (mut max_n, mut max_m) = (0, 0);
        if invalid.is_none() {
            for elem in &model.elements {
                let mut dofs: Vec<usize> =
                    elem.dofs.iter().flat_map(|&d| reduction.raw_row(d).iter().map(|&(j, _)| j)).collect();
                dofs.sort_unstable();
                dofs.dedup();
                let slot = |j: usize| dofs.binary_search(&j).unwrap_or(usize::MAX);
                let m = dofs.len();
                let selection = elem.dofs.iter().all(|&d| match reduction.raw_row(d) {
                    [] => true,
                    [(_, t)] => *t == 1.0,
                    _ => false,
                });
                let map = if selection {
                    // Local reduced slots for now; turned into K_r positions once the pattern exists.
                    let force: Vec<u32> = elem
                        .dofs
                        .iter()
                        .map(|&d| reduction.raw_row(d).first().map_or(NONE, |&(j, _)| slot(j) as u32))
                        .collect();
                    LocalMap::Selection { force, values: Vec::new(), all_free: false, packed_order: false }
                } else {
                    LocalMap::Sparse {
                        rows: elem
                            .dofs
                            .iter()
                            .map(|&d| {
                                let mut row: Vec<(usize, f64)> =
                                    reduction.raw_row(d).iter().map(|&(j, v)| (slot(j), v)).collect();
                                row.sort_by_key(|&(j, _)| j);
                                row.dedup_by(|b, a| {
                                    let same = a.0 == b.0;
                                    if same {
                                        a.1 += b.1;
                                    }
                                    same
                                });
                                row
                            })
                            .collect(),
                        positions: Vec::new(),
                    }
                };
                max_n = max_n.max(elem.dofs.len());
                max_m = max_m.max(m);
                elements.push(ElementMap { dofs, map, top: 0 });
            }
        }
        let element_dofs: Vec<&[usize]> = elements.iter().map(|el: &ElementMap| el.dofs.as_slice()).collect();
        let tangent = pattern(n, &element_dofs);
        let nnz = tangent.row_idx.len();
        let mut invalid = invalid;
        if invalid.is_none() && (nnz >= NONE as usize || n >= NONE as usize) {
            invalid = Some((
                "reduced assembly".into(),
                format!("the tangent has {nnz} stored entries, more than this assembly indexes (2³² − 1)"),
            ));
        }
        let mut blocks = if invalid.is_none() { block_positions(&tangent, &element_dofs) } else { Vec::new() };
        drop(element_dofs);
        if invalid.is_some() {
            elements.clear();
        }
        for ((e, el), block) in elements.iter_mut().enumerate().zip(&mut blocks) {
            let m = el.dofs.len();
            // Position of (row dofs[a], column dofs[b]) in K_r's value array.
            let position = |a: usize, b: usize| block[a * m + b];
            match &mut el.map {
                LocalMap::Selection { force, values, all_free, packed_order } => {
                    let slots = std::mem::take(force);
                    let mut used: Vec<u32> = slots.iter().copied().filter(|&sa| sa != NONE).collect();
                    let free = used.len();
                    used.sort_unstable();
                    used.dedup();
                    *packed_order = used.len() == free && packed(&model.elements[e].kernel);
                    let at = |a: usize, b: usize| {
                        let (sa, sb) = (slots[a], slots[b]);
                        if sa == NONE || sb == NONE { NONE } else { position(sa as usize, sb as usize) }
                    };
                    let n_e = slots.len();
                    values.clear();
                    values.reserve(n_e * n_e);
                    for a in 0..n_e {
                        if *packed_order {
                            values.push(at(a, a));
                            for b in a + 1..n_e {
                                values.extend([at(a, b), at(b, a)]);
                            }
                        } else {
                            values.extend((0..n_e).map(|b| at(a, b)));
                        }
                    }
                    *force =
                        slots.iter().map(|&sa| if sa == NONE { NONE } else { el.dofs[sa as usize] as u32 }).collect();
                    *all_free = !slots.contains(&NONE);
                }
                LocalMap::Sparse { positions, .. } => *positions = std::mem::take(block),
            }
            let at = match &el.map {
                LocalMap::Selection { values, .. } => values,
                LocalMap::Sparse { positions, .. } => positions,
            };
            el.top = at.iter().filter(|&&p| p != NONE).max().map_or(0, |&p| p as usize + 1);
        }
        let Pattern { col_ptr, row_idx } = tangent;
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let (external, reference_q) = if invalid.is_none() {
            (reduction.reduce(&model.external_force), reduction.project(&model.reference))
        } else {
            (vec![0.0; n], vec![0.0; n])
        };
        let groups = colour_elements(elements.iter().map(|el| el.dofs.as_slice()), n);
        let group_work = groups.iter().map(|g| g.iter().map(|&e| model.elements[e].dofs.len().pow(2)).sum()).collect();
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
        Self {
            model,
            reduction,
            elements,
            pattern,
            external,
            reference_q,
            max_n,
            max_m,
            groups,
            group_work,
            threads,
            work_per_thread: WORK_PER_THREAD,
            invalid,
        }
    }

    /// Split each colour group between up to `threads` threads (default: the machine's available parallelism; 0
    /// is taken as 1), as many as give each thread enough work to pay for its start. Results do not depend on it.
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads.max(1);
        self
    }

    /// Split groups down to `work` (Σ n_e² per thread; default [`WORK_PER_THREAD`]): tests use 1 to exercise the
    /// threads on small models.
    #[cfg(test)]
    pub(crate) fn with_work_per_thread(mut self, work: usize) -> Self {
        self.work_per_thread = work.max(1);
        self
    }

    /// Threads the assembly uses.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Number of colour groups (elements sharing no reduced dof), assembled one after another.
    pub fn colour_groups(&self) -> usize {
        self.groups.len()
    }

    /// Number of reduced coordinates (length of q).
    pub fn n(&self) -> usize {
        self.reduction.n_reduced()
    }

    /// The model this reduced view is built on.
    pub fn model(&self) -> &Model {
        self.model
    }

    /// The reduction e = T q + e_p in use.
    pub fn reduction(&self) -> &Reduction {
        self.reduction
    }

    /// Raw coordinates e = T q + e_p.
    pub fn raw_coordinates(&self, q: &[f64]) -> Vec<f64> {
        self.reduction.expand(q)
    }

    /// q of the reference configuration (its independent coordinates; prescribed coordinates that differ from
    /// the reference — prescribed displacements — come from e_p).
    pub fn reference_q(&self) -> Vec<f64> {
        self.reference_q.clone()
    }

    /// Reduced external force F_r = Tᵀ F_ext at load factor 1.
    pub fn external_force(&self) -> &[f64] {
        &self.external
    }

    /// Number of stored entries of K_r (fixed pattern).
    pub fn tangent_nnz(&self) -> usize {
        self.pattern.row_idx().len()
    }

    /// Internal force Q_r = Tᵀ Q(e(q)) and, if wanted, the tangent K_r = Tᵀ K T (faer SparseColMat<usize, f64>,
    /// full symmetric pattern, same pattern on every call so a symbolic factorisation can be reused).
    ///
    /// Errors: [`Error::NonFinite`] naming the element if a kernel returns NaN/∞ (a solver treats it as
    /// divergence), [`Error::InvalidModel`] for inconsistent sizes.
    #[allow(clippy::type_complexity)] // the signature the solvers are written against
    pub fn evaluate(
        &self,
        q: &[f64],
        want_tangent: bool,
    ) -> Result<(Vec<f64>, Option<SparseColMat<usize, f64>>), Error> {
        self.evaluate_timed(q, want_tangent, &mut 0.0)
    }

    /// [`evaluate`](Self::evaluate), adding the seconds spent in element kernel calls to `kernel_s` (also when it
    /// fails). The caller times the whole call; the difference is the assembly: e = T q + e_p, gathering element
    /// coordinates, finiteness checks of the element results, Tᵀ-reduction and scatter into Q_r and K_r.
    #[allow(clippy::type_complexity)]
    pub(crate) fn evaluate_timed(
        &self,
        q: &[f64],
        want_tangent: bool,
        kernel_s: &mut f64,
    ) -> Result<(Vec<f64>, Option<SparseColMat<usize, f64>>), Error> {
        let mut buffers = self.buffers();
        self.evaluate_into(q, want_tangent, &mut buffers, kernel_s)?;
        let tangent = if want_tangent { Some(SparseColMat::new(self.pattern.clone(), buffers.values)) } else { None };
        Ok((buffers.force, tangent))
    }

    /// Buffers for [`evaluate_into`](Self::evaluate_into), sized for this model (allocate once per solve).
    pub fn buffers(&self) -> AssemblyBuffers {
        AssemblyBuffers {
            e_raw: vec![0.0; self.model.n_coords],
            force: vec![0.0; self.n()],
            values: Vec::new(),
            shares: Vec::new(),
        }
    }

    /// The assembly into reused buffers: Q_r into [`AssemblyBuffers::force`] and, if `want_tangent`, the values
    /// of K_r (in the fixed pattern's order) for [`tangent`](Self::tangent) — no allocation and no copy of the
    /// pattern per call. Adds the seconds spent in kernel calls to `kernel_s`; errors as
    /// [`evaluate`](Self::evaluate).
    pub fn evaluate_into(
        &self,
        q: &[f64],
        want_tangent: bool,
        buffers: &mut AssemblyBuffers,
        kernel_s: &mut f64,
    ) -> Result<(), Error> {
        if let Some((place, message)) = &self.invalid {
            return Err(Error::InvalidModel { place: place.clone(), message: message.clone() });
        }
        if q.len() != self.n() {
            return Err(Error::InvalidModel {
                place: "reduced assembly".into(),
                message: format!("q has {} entries, expected {}", q.len(), self.n()),
            });
        }
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite { place: format!("reduced coordinate q[{i}]") });
        }
        let AssemblyBuffers { e_raw, force, values, shares } = buffers;
        e_raw.resize(self.model.n_coords, 0.0);
        self.reduction.expand_into(q, e_raw);
        force.clear();
        force.resize(self.n(), 0.0);
        // A force-only evaluation leaves the last tangent in place (a modified Newton iteration reuses it).
        if want_tangent {
            values.clear();
            values.resize(self.tangent_nnz(), 0.0);
        }
        let acc = Accumulator::new(force, if want_tangent { values.as_mut_slice() } else { &mut [] });
        for (group, &work) in self.groups.iter().zip(&self.group_work) {
            let workers = self.threads.min(work / self.work_per_thread.max(1)).min(group.len()).max(1);
            if shares.len() < workers {
                shares.resize_with(workers, ShareBuffers::default);
            }
            if workers == 1 {
                let share = self.assemble(group, e_raw, want_tangent, acc, &mut shares[0]);
                *kernel_s += share.kernel_s;
                if let Some((_, error)) = share.error {
                    return Err(error);
                }
                continue;
            }
            let start = Instant::now();
            let chunk = group.len().div_ceil(workers);
            let e_raw = e_raw.as_slice();
            let results: Vec<Share> = std::thread::scope(|scope| {
                let handles: Vec<_> = group
                    .chunks(chunk)
                    .zip(shares.iter_mut())
                    .map(|(part, buf)| scope.spawn(move || self.assemble(part, e_raw, want_tangent, acc, buf)))
                    .collect();
                handles
                    .into_iter()
                    .map(|h| {
                        h.join().unwrap_or_else(|_| Share {
                            kernel_s: 0.0,
                            busy_s: 0.0,
                            error: Some((usize::MAX, Error::NonFinite { place: "assembly thread panicked".into() })),
                        })
                    })
                    .collect()
            });
            // The group's wall time, split between kernels and assembly as the threads' own times were.
            let (kernel, busy) = results.iter().fold((0.0, 0.0), |(k, b), s| (k + s.kernel_s, b + s.busy_s));
            *kernel_s += start.elapsed().as_secs_f64() * if busy > 0.0 { kernel / busy } else { 0.0 };
            if let Some((_, error)) = results.into_iter().filter_map(|s| s.error).min_by_key(|(idx, _)| *idx) {
                return Err(error);
            }
        }
        Ok(())
    }

    /// K_r of the last [`evaluate_into`](Self::evaluate_into) with a tangent: the fixed pattern and the buffers'
    /// values, borrowed.
    ///
    /// Panics if `buffers` holds no tangent of this model.
    pub fn tangent<'b>(&'b self, buffers: &'b AssemblyBuffers) -> SparseColMatRef<'b, usize, f64> {
        SparseColMatRef::new(self.pattern.as_ref(), &buffers.values)
    }

    /// Evaluates and adds the elements `indices` (of one colour group, in increasing order) in batches; stops
    /// at the first element whose results are not finite. `buf` is this share's reused batch and scratch.
    fn assemble(
        &self,
        indices: &[usize],
        e_raw: &[f64],
        want_tangent: bool,
        acc: Accumulator,
        buf: &mut ShareBuffers,
    ) -> Share {
        let start = Instant::now();
        let mut share = Share { kernel_s: 0.0, busy_s: 0.0, error: None };
        let n_max = self.max_n;
        let k_len = if want_tangent { n_max * n_max } else { 0 };
        let batch_len = batch_elements(n_max, want_tangent).min(indices.len().max(1));
        let ShareBuffers { batch, scratch: s } = buf;
        batch.e.resize(batch_len * n_max, 0.0);
        batch.f.resize(batch_len * n_max, 0.0);
        batch.k.resize(batch_len * k_len, 0.0);
        batch.packed.resize(batch_len, false);
        s.w.resize(self.max_n * self.max_m, 0.0);
        s.fr.resize(self.max_m, 0.0);
        s.kr.resize(self.max_m * self.max_m, 0.0);
        s.full.resize(self.max_n * self.max_n, 0.0);
        'batches: for part in indices.chunks(batch_len) {
            for (slot, &idx) in part.iter().enumerate() {
                let dofs = &self.model.elements[idx].dofs;
                for (x, &d) in batch.e[slot * n_max..].iter_mut().zip(dofs) {
                    *x = e_raw[d];
                }
            }
            let kernels = Instant::now();
            if want_tangent {
                // The one call site of the element kernels: four elements per call where a batched kernel exists
                // (kernel/batched.rs), else one after another.
                let element = |slot: usize| {
                    let elem = &self.model.elements[part[slot]];
                    (&elem.kernel, &elem.params[..])
                };
                let (e, f, k, packed) = (&batch.e, &mut batch.f, &mut batch.k, &mut batch.packed);
                force_packed_jacobian_slots(part.len(), element, e, f, k, n_max, k_len, packed);
            } else {
                // Force alone: four elements per call where a batched force kernel exists (`force_x4`).
                let element = |slot: usize| {
                    let elem = &self.model.elements[part[slot]];
                    (&elem.kernel, &elem.params[..])
                };
                force_slots(part.len(), element, &batch.e, &mut batch.f, n_max);
            }
            share.kernel_s += kernels.elapsed().as_secs_f64();
            for (slot, &idx) in part.iter().enumerate() {
                let n = self.model.elements[idx].dofs.len();
                let f = &batch.f[slot * n_max..slot * n_max + n];
                let packed = want_tangent && batch.packed[slot];
                let k_n = if packed { n * (n + 1) / 2 } else { n * n };
                let k = if want_tangent { &batch.k[slot * k_len..slot * k_len + k_n] } else { &[][..] };
                if let Err(error) = self.add_element(idx, f, (k, packed), s, acc) {
                    share.error = Some((idx, error));
                    break 'batches;
                }
            }
        }
        share.busy_s = start.elapsed().as_secs_f64();
        share
    }

    /// Checks element `idx`'s results — force `f` and Jacobian `k` (empty when no tangent is wanted; the packed
    /// upper triangle with `packed`, else the full row-major matrix) — and adds its reduced force (and tangent
    /// values).
    fn add_element(
        &self,
        idx: usize,
        f: &[f64],
        (k, packed): (&[f64], bool),
        s: &mut Scratch,
        acc: Accumulator,
    ) -> Result<(), Error> {
        let elem = &self.model.elements[idx];
        let map = &self.elements[idx];
        let (n, m) = (elem.dofs.len(), map.dofs.len());
        if m == 0 {
            return Ok(()); // fully prescribed element: contributes nothing to the reduced system
        }
        let want_tangent = !k.is_empty();
        if f.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFinite { place: format!("elastic force in {}", elem.label) });
        }
        // A branch-free and-reduction (vectorised), not `any`'s early exit: the Jacobian is almost always finite.
        if want_tangent && !k.iter().fold(true, |ok, x| ok & x.is_finite()) {
            return Err(Error::NonFinite { place: format!("tangent stiffness in {}", elem.label) });
        }
        if let LocalMap::Selection { packed_order: true, force, values, all_free } = &map.map
            && packed
        {
            for (&i, &fa) in force.iter().zip(f) {
                if i != NONE {
                    acc.add_force(i as usize, fa);
                }
            }
            acc.add_packed_values(values, n, k, *all_free, map.top);
            return Ok(());
        }
        if !packed {
            return self.add_full(idx, f, k, s, acc);
        }
        // The other maps take the full matrix.
        let mut full = std::mem::take(&mut s.full);
        unpack_upper(k, n, &mut full[..n * n]);
        let result = self.add_full(idx, f, &full[..n * n], s, acc);
        s.full = full;
        result
    }

    /// [`add_element`](Self::add_element) for a full row-major Jacobian `k` (empty when no tangent is wanted).
    fn add_full(&self, idx: usize, f: &[f64], k: &[f64], s: &mut Scratch, acc: Accumulator) -> Result<(), Error> {
        let elem = &self.model.elements[idx];
        let map = &self.elements[idx];
        let (n, m) = (elem.dofs.len(), map.dofs.len());
        let want_tangent = !k.is_empty();
        match &map.map {
            LocalMap::Selection { force, values, all_free, packed_order } => {
                for (&i, &fa) in force.iter().zip(f) {
                    if i != NONE {
                        acc.add_force(i as usize, fa);
                    }
                }
                if want_tangent {
                    if *packed_order {
                        acc.add_full_in_packed_order(values, n, k, *all_free, map.top);
                    } else {
                        acc.add_values(values, &k[..n * n], *all_free, map.top);
                    }
                }
            }
            LocalMap::Sparse { rows: t, positions } => {
                // f_r = T_eᵀ f
                let fr = &mut s.fr[..m];
                fr.iter_mut().for_each(|x| *x = 0.0);
                for (a, row) in t.iter().enumerate() {
                    let fa = f[a];
                    if fa != 0.0 {
                        for &(j, tv) in row {
                            fr[j] += tv * fa;
                        }
                    }
                }
                for (j, &x) in fr.iter().enumerate() {
                    acc.add_force(map.dofs[j], x);
                }
                if want_tangent {
                    // W = K_e T_e (n × m), then K_r = T_eᵀ W (m × m).
                    let w = &mut s.w[..n * m];
                    w.iter_mut().for_each(|x| *x = 0.0);
                    for a in 0..n {
                        let wa = &mut w[a * m..(a + 1) * m];
                        for (c, row) in t.iter().enumerate() {
                            let kac = k[a * n + c];
                            if kac != 0.0 {
                                for &(j, tv) in row {
                                    wa[j] += kac * tv;
                                }
                            }
                        }
                    }
                    let kr = &mut s.kr[..m * m];
                    kr.iter_mut().for_each(|x| *x = 0.0);
                    for (a, row) in t.iter().enumerate() {
                        let wa = &w[a * m..(a + 1) * m];
                        for &(i, tai) in row {
                            if tai != 0.0 {
                                for (x, &wv) in kr[i * m..(i + 1) * m].iter_mut().zip(wa) {
                                    *x += tai * wv;
                                }
                            }
                        }
                    }
                    acc.add_values(positions, kr, true, map.top);
                }
            }
        }
        Ok(())
    }
}

/// The elastic force Q(e) = Σ_elements Q_el(e) in raw coordinates (no reduction, no external force): every
/// element's kernel force added at its raw coordinates, in element order (one thread; the cost of one force-only
/// assembly). For the constraint forces at a converged state: Q(e) − F_ext = Cᵀλ
/// ([`crate::solver::constraint_multipliers`]).
///
/// Errors: [`Error::InvalidModel`] for inconsistent sizes, [`Error::NonFinite`] naming the element whose force is
/// not finite.
pub fn raw_internal_force(model: &Model, e: &[f64]) -> Result<Vec<f64>, Error> {
    let n = model.n_coords;
    if e.len() != n {
        return Err(Error::InvalidModel {
            place: "raw force assembly".into(),
            message: format!("e has {} entries, the model {n} coordinates", e.len()),
        });
    }
    let mut force = vec![0.0; n];
    let (mut local, mut f) = (Vec::new(), Vec::new());
    for elem in &model.elements {
        let m = elem.dofs.len();
        if m != elem.kernel.n_coords() || elem.params.len() != elem.kernel.n_params() {
            return Err(Error::InvalidModel {
                place: elem.label.clone(),
                message: format!("kernel {} does not match the element's coordinates or parameters", elem.kernel.key()),
            });
        }
        local.clear();
        for &d in &elem.dofs {
            let v = e.get(d).copied().ok_or_else(|| Error::InvalidModel {
                place: elem.label.clone(),
                message: format!("coordinate {d} out of range (model has {n})"),
            })?;
            local.push(v);
        }
        f.clear();
        f.resize(m, 0.0);
        elem.kernel.force(&local, &elem.params, &mut f);
        if f.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFinite { place: format!("elastic force in {}", elem.label) });
        }
        for (&d, &v) in elem.dofs.iter().zip(&f) {
            force[d] += v;
        }
    }
    Ok(force)
}

/// Size checks between model and reduction; Some((place, message)) on the first problem.
fn check_consistency(model: &Model, reduction: &Reduction) -> Option<(String, String)> {
    let n = model.n_coords;
    if reduction.n_raw() != n {
        return Some((
            "reduced assembly".into(),
            format!("the reduction has {} raw coordinates, the model {n}", reduction.n_raw()),
        ));
    }
    if model.reference.len() != n || model.external_force.len() != n {
        return Some((
            "model".into(),
            format!(
                "reference ({}) and external force ({}) must have {n} entries",
                model.reference.len(),
                model.external_force.len()
            ),
        ));
    }
    for elem in &model.elements {
        if let Some(&d) = elem.dofs.iter().find(|&&d| d >= n) {
            return Some((elem.label.clone(), format!("coordinate {d} out of range (model has {n})")));
        }
        if elem.dofs.len() != elem.kernel.n_coords() || elem.params.len() != elem.kernel.n_params() {
            return Some((
                elem.label.clone(),
                format!(
                    "kernel {} expects {} coordinates and {} parameters, got {} and {}",
                    elem.kernel.key(),
                    elem.kernel.n_coords(),
                    elem.kernel.n_params(),
                    elem.dofs.len(),
                    elem.params.len()
                ),
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::constraints::{ConstraintRow, DEFAULT_TOLERANCE, LinearConstraints, eliminate};
    use crate::kernel::test_spring::Spring;
    use crate::model::ElementInstance;

    fn chain(n_el: usize) -> Model {
        let n = n_el + 1;
        let elements = (0..n_el)
            .map(|i| ElementInstance {
                dofs: vec![i, i + 1],
                params: vec![1.0, 2.0 + i as f64, 0.5, f64::INFINITY],
                kernel: Arc::new(Spring),
                label: format!("spring {i}"),
            })
            .collect();
        Model {
            n_coords: n,
            reference: (0..n).map(|i| i as f64).collect(),
            elements,
            constraints: LinearConstraints::default(),
            external_force: vec![0.0; n],
        }
    }

    /// Dense full assembly K (raw) by finite sums, for comparison.
    fn raw_force_tangent(model: &Model, e: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = model.n_coords;
        let mut f = vec![0.0; n];
        let mut k = vec![0.0; n * n];
        for el in &model.elements {
            let ne = el.dofs.len();
            let el_e: Vec<f64> = el.dofs.iter().map(|&d| e[d]).collect();
            let mut fe = vec![0.0; ne];
            let mut ke = vec![0.0; ne * ne];
            el.kernel.force_jacobian(&el_e, &el.params, &mut fe, &mut ke);
            for a in 0..ne {
                f[el.dofs[a]] += fe[a];
                for b in 0..ne {
                    k[el.dofs[a] * n + el.dofs[b]] += ke[a * ne + b];
                }
            }
        }
        (f, k)
    }

    fn check_against_dense(model: &Model) {
        let red = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).unwrap();
        let rm = ReducedModel::new(model, &red);
        let m = rm.n();
        let q: Vec<f64> = rm.reference_q().iter().enumerate().map(|(j, x)| x + 0.1 * (j as f64).sin()).collect();
        let (fr, kr) = rm.evaluate(&q, true).unwrap();
        let kr = kr.unwrap();
        let e = rm.raw_coordinates(&q);
        let (f, k) = raw_force_tangent(model, &e);
        let n = model.n_coords;
        // Dense T.
        let mut t = vec![0.0; n * m];
        for i in 0..n {
            for &(j, v) in red.raw_row(i) {
                t[i * m + j] += v;
            }
        }
        for j in 0..m {
            let expect: f64 = (0..n).map(|i| t[i * m + j] * f[i]).sum();
            assert!((fr[j] - expect).abs() < 1e-12, "force {j}: {} vs {expect}", fr[j]);
        }
        let krd = kr.to_dense();
        for a in 0..m {
            for b in 0..m {
                let mut expect = 0.0;
                for i in 0..n {
                    for l in 0..n {
                        expect += t[i * m + a] * k[i * n + l] * t[l * m + b];
                    }
                }
                assert!((krd[(a, b)] - expect).abs() < 1e-12, "K[{a},{b}]: {} vs {expect}", krd[(a, b)]);
            }
        }
        let (fr2, none) = rm.evaluate(&q, false).unwrap();
        assert!(none.is_none());
        assert_eq!(fr, fr2);
    }

    /// A packed Jacobian (a batched kernel's) adds to K_r exactly what its full mirror adds, through a map in
    /// packed order and through a row-major one: the same bits in every position, with prescribed coordinates
    /// (NONE) and without; a map whose coordinates share a reduced dof (a tie) stays row-major and unpacks it
    /// first, to the same result. A full K_e that is not symmetric (a scalar kernel's, rounded differently on
    /// each side) adds the same bits through either order of map.
    #[test]
    fn packed_jacobians_add_what_their_mirrors_add() {
        let mut model = chain(5);
        model.constraints.fix(0, 0.0, "support");
        // The two coordinates of element 3 tied equal: a selection whose slots repeat.
        model.constraints.push(ConstraintRow { terms: vec![(4, 1.0), (3, -1.0)], rhs: 0.0, label: "tie".into() });
        let red = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).unwrap();
        let (packed_maps, row_major_maps) =
            (ReducedModel::build(&model, &red, |_| true), ReducedModel::build(&model, &red, |_| false));
        let order = |rm: &ReducedModel| -> Vec<bool> {
            rm.elements.iter().map(|el| matches!(el.map, LocalMap::Selection { packed_order: true, .. })).collect()
        };
        assert_eq!(order(&packed_maps), [true, true, true, false, true], "the tie keeps element 3 row-major");
        assert_eq!(order(&row_major_maps), [false; 5]);
        let n_values = packed_maps.pattern.row_idx().len();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for (idx, elem) in model.elements.iter().enumerate() {
            let n = elem.dofs.len();
            let mut upper = Vec::new();
            for i in 0..n {
                for j in i..n {
                    upper.push(((i * 7 + j * 3) as f64).sin() / 3.0 + if i == j { 1.0 } else { 0.0 });
                }
            }
            let mut full = vec![0.0; n * n];
            unpack_upper(&upper, n, &mut full);
            let lopsided: Vec<f64> = full.iter().enumerate().map(|(a, x)| x * (1.0 + 1e-9 * a as f64)).collect();
            let f: Vec<f64> = (0..n).map(|a| 0.1 * a as f64).collect();
            let add = |rm: &ReducedModel, k: &[f64], packed: bool| {
                let (mut force, mut values) = (vec![0.25; rm.n()], vec![0.5; n_values]);
                let acc = Accumulator::new(&mut force, &mut values);
                let mut s = Scratch::default();
                s.w.resize(rm.max_n * rm.max_m, 0.0);
                s.fr.resize(rm.max_m, 0.0);
                s.kr.resize(rm.max_m * rm.max_m, 0.0);
                s.full.resize(rm.max_n * rm.max_n, 0.0);
                rm.add_element(idx, &f, (k, packed), &mut s, acc).unwrap();
                (bits(&force), bits(&values))
            };
            let reference = add(&row_major_maps, &full, false);
            for rm in [&packed_maps, &row_major_maps] {
                assert_eq!(add(rm, &upper, true), reference, "element {idx}, packed");
                assert_eq!(add(rm, &full, false), reference, "element {idx}, full");
            }
            let lopsided_reference = add(&row_major_maps, &lopsided, false);
            assert_ne!(lopsided_reference, reference);
            assert_eq!(add(&packed_maps, &lopsided, false), lopsided_reference, "element {idx}, lopsided");
        }
    }

    #[test]
    fn selection_reduction_matches_dense() {
        let mut model = chain(6);
        model.constraints.fix(0, 0.0, "support");
        check_against_dense(&model);
    }

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        // 300 springs (colour groups of ~75–150, split between up to 7 threads) with ties that make maps dense.
        let mut model = chain(300);
        model.constraints.fix(0, 0.0, "support");
        for i in (10..290).step_by(37) {
            model.constraints.push(ConstraintRow {
                terms: vec![(i, 1.0), (i + 3, -0.5), (i + 7, -0.5)],
                rhs: 0.1,
                label: format!("tie {i}"),
            });
        }
        let red = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).unwrap();
        let q: Vec<f64> = {
            let rm = ReducedModel::new(&model, &red);
            rm.reference_q().iter().enumerate().map(|(j, x)| x + 0.1 * (j as f64).sin()).collect()
        };
        let run = |threads: usize| {
            let rm = ReducedModel::new(&model, &red).with_threads(threads).with_work_per_thread(40);
            assert!(rm.colour_groups() >= 2, "{} groups", rm.colour_groups());
            let (f, k) = rm.evaluate(&q, true).unwrap();
            (f, k.unwrap().val().to_vec())
        };
        let one = run(1);
        for threads in [2, 3, 7] {
            let many = run(threads);
            assert!(one.0.iter().zip(&many.0).all(|(a, b)| a.to_bits() == b.to_bits()), "{threads} threads: force");
            assert!(one.1.iter().zip(&many.1).all(|(a, b)| a.to_bits() == b.to_bits()), "{threads} threads: tangent");
        }
        // A non-finite element is reported the same way whatever the thread count.
        model.elements[201].params[1] = f64::NAN;
        model.elements[57].params[1] = f64::NAN;
        let errors: Vec<String> = [1, 2, 7]
            .iter()
            .map(|&t| {
                let rm = ReducedModel::new(&model, &red).with_threads(t).with_work_per_thread(40);
                rm.evaluate(&q, true).unwrap_err().to_string()
            })
            .collect();
        assert!(errors.iter().all(|e| e == &errors[0] && e.contains("spring 57")), "{errors:?}");
    }

    #[test]
    fn general_reduction_matches_dense() {
        let mut model = chain(6);
        model.constraints.fix(0, 0.0, "support");
        // Coordinate 3 is the mean of 2 and 5 and coordinate 6 = 2·coordinate 4 − 1.
        model.constraints.push(ConstraintRow {
            terms: vec![(3, 1.0), (2, -0.5), (5, -0.5)],
            rhs: 0.0,
            label: "mean".into(),
        });
        model.constraints.push(ConstraintRow { terms: vec![(6, 1.0), (4, -2.0)], rhs: -1.0, label: "lever".into() });
        check_against_dense(&model);
    }

    #[test]
    fn external_force_and_reference() {
        let mut model = chain(3);
        model.constraints.fix(0, 0.0, "support");
        model.external_force[3] = 2.0;
        let red = eliminate(4, &model.constraints, DEFAULT_TOLERANCE).unwrap();
        let rm = ReducedModel::new(&model, &red);
        assert_eq!(rm.external_force(), &[0.0, 0.0, 2.0]);
        assert_eq!(rm.reference_q(), vec![1.0, 2.0, 3.0]);
        let (f, _) = rm.evaluate(&rm.reference_q(), false).unwrap();
        assert!(f.iter().all(|&x| x == 0.0));
    }

    #[test]
    fn non_finite_force_names_the_element() {
        let mut model = chain(3);
        model.elements[1].params[1] = f64::NAN;
        let red = eliminate(4, &model.constraints, DEFAULT_TOLERANCE).unwrap();
        let rm = ReducedModel::new(&model, &red);
        match rm.evaluate(&rm.reference_q(), true) {
            Err(Error::NonFinite { place }) => assert_eq!(place, "elastic force in spring 1"),
            other => panic!("expected NonFinite, got {:?}", other.err()),
        }
    }

    #[test]
    fn inconsistent_model_is_an_error() {
        let mut model = chain(3);
        model.elements[0].params.pop();
        let red = eliminate(4, &model.constraints, DEFAULT_TOLERANCE).unwrap();
        let rm = ReducedModel::new(&model, &red);
        assert!(matches!(rm.evaluate(&rm.reference_q(), false), Err(Error::InvalidModel { .. })));
    }
}

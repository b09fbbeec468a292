//! Batched kernel evaluation: four elements per call where the catalogue generated a batched form
//! (`batched = true`, `force_jacobian_x4`) and the CPU has AVX2 + FMA, one element per call otherwise.
//!
//! [`force_jacobian_slots`] takes a run of elements whose coordinates are already gathered (one slot each),
//! groups consecutive elements that share a batched kernel into batches of [`LANES`], transposes their
//! coordinates and parameters into lanes (`e[i][lane]`), calls the batched kernel, and writes each lane's force
//! and mirrored Jacobian back into its slot; [`force_packed_jacobian_slots`], the assembly's, leaves the packed
//! upper triangle instead. A last batch of fewer elements is padded with copies of its last element, whose lanes
//! are discarded. Each lane computes what the scalar kernel computes, with its products
//! fused into the sums that take them (`vfmadd`, rounded once), so the results equal the scalar path's to
//! rounding (1e-12 relative, checked below and in tests/batched.rs) and are bit-identical from run to run,
//! independent of an element's position in a batch and of the other lanes. `ANCF_SCALAR_KERNELS=1` turns
//! batching off (every element on the scalar kernel; see [`ancf_kernels::lanes`]).
//!
//! [`force_slots`] does the same for the force alone (the kernels' `force_x4`), for the evaluations that want
//! no tangent.

use std::sync::Arc;

pub use ancf_kernels::lanes::{LANES, available, force_scalar};
use ancf_kernels::{BatchedFn, BatchedForceFn, GeneratedEntry};

use super::ElementKernel;

/// Target size of one batch's element buffers, in f64 (256 KiB: fits in L2 next to the assembly's pattern data).
const BATCH_VALUES: usize = 32 * 1024;
/// At least this many elements per batch, so the clock reads stay negligible for large elements.
const MIN_BATCH: usize = 16;

/// Elements per batch of slots for elements of at most `n_max` coordinates: the assembly evaluates a colour
/// group in batches of this many (coordinates, force and, with `tangent`, the n_max² Jacobian of each), reusing
/// the buffers, so they stay in L2; the kernel bench times the batched path the same way.
pub fn batch_elements(n_max: usize, tangent: bool) -> usize {
    let k_len = if tangent { n_max * n_max } else { 0 };
    (BATCH_VALUES / (2 * n_max + k_len).max(1)).max(MIN_BATCH)
}

/// The batched form `form` of `kernel`'s generated entry, if it has one and this process may run it.
fn batched_form<F>(
    kernel: &Arc<dyn ElementKernel>,
    on: bool,
    form: impl Fn(&GeneratedEntry) -> Option<F>,
) -> Option<(&'static GeneratedEntry, F)> {
    if !on {
        return None;
    }
    let entry = kernel.generated_entry()?;
    Some((entry, form(entry)?))
}

/// Whether [`force_packed_jacobian_slots`] leaves `kernel`'s Jacobian packed (it has a batched form this process
/// runs): the assembly orders its map for the packed triangle then, and for the full matrix otherwise.
pub fn leaves_packed_jacobian(kernel: &Arc<dyn ElementKernel>) -> bool {
    batched_form::<BatchedFn>(kernel, available(), |entry| entry.force_jacobian_x4).is_some()
}

/// The end of the run of slots from `s` (at most [`LANES`]) whose kernel is `entry`'s.
fn run_end<'a>(
    s: usize,
    slots: usize,
    element: &impl Fn(usize) -> (&'a Arc<dyn ElementKernel>, &'a [f64]),
    entry: &'static GeneratedEntry,
) -> usize {
    let mut end = s + 1;
    while end < slots
        && end - s < LANES
        && element(end).0.generated_entry().is_some_and(|other| std::ptr::eq(other, entry))
    {
        end += 1;
    }
    end
}

/// Lane buffers of one batch, sized for one kernel.
#[derive(Default)]
struct Lanes {
    e: Vec<[f64; LANES]>,
    p: Vec<[f64; LANES]>,
    q: Vec<[f64; LANES]>,
    upper: Vec<[f64; LANES]>,
}

impl Lanes {
    /// Size the coordinate, parameter and force lanes for `entry` and transpose slots `s..end` into them
    /// (`e[i][lane]`); a last batch of fewer elements is padded with the run's last element.
    fn gather<'a>(
        &mut self,
        entry: &GeneratedEntry,
        (s, end): (usize, usize),
        element: &impl Fn(usize) -> (&'a Arc<dyn ElementKernel>, &'a [f64]),
        e: &[f64],
        n_max: usize,
    ) {
        let n = entry.n_coords;
        self.e.resize(n, [0.0; LANES]);
        self.p.resize(entry.n_params, [0.0; LANES]);
        self.q.resize(n, [0.0; LANES]);
        for lane in 0..LANES {
            let slot = (s + lane).min(end - 1); // padding: the run's last element again
            for (x, &v) in self.e.iter_mut().zip(&e[slot * n_max..slot * n_max + n]) {
                x[lane] = v;
            }
            for (x, &v) in self.p.iter_mut().zip(element(slot).1) {
                x[lane] = v;
            }
        }
    }

    /// Lane `lane` of the force lanes into `f`.
    fn scatter_force(&self, lane: usize, f: &mut [f64]) {
        for (x, v) in f.iter_mut().zip(&self.q) {
            *x = v[lane];
        }
    }
}

/// Force and Jacobian of the elements in `slots`: slot `s` holds element `kernel(s)` with parameters
/// `params(s)`, its coordinates at `e[s * n_max..]`; its force goes to `f[s * n_max..]` and its row-major
/// Jacobian to `k[s * k_len..]` (`n_max`, `k_len`: the slot strides, at least n and n²).
pub fn force_jacobian_slots<'a>(
    slots: usize,
    element: impl Fn(usize) -> (&'a Arc<dyn ElementKernel>, &'a [f64]),
    e: &[f64],
    f: &mut [f64],
    k: &mut [f64],
    n_max: usize,
    k_len: usize,
) {
    jacobian_slots(slots, element, e, f, k, (n_max, k_len), None);
}

/// [`force_jacobian_slots`] as the assembly takes it: an element evaluated by a batched kernel leaves its
/// Jacobian as the packed upper triangle (row by row, `k[s * k_len..][..n(n + 1)/2]`) and `packed[s] = true`,
/// one evaluated alone the full row-major matrix and `packed[s] = false`. The assembly adds the packed triangle
/// to both of its places in K_r, which saves mirroring it here (for BE24 a sixth of the batched time: 1.12 µs
/// mirrored, 0.94 µs packed).
#[allow(clippy::too_many_arguments)]
pub fn force_packed_jacobian_slots<'a>(
    slots: usize,
    element: impl Fn(usize) -> (&'a Arc<dyn ElementKernel>, &'a [f64]),
    e: &[f64],
    f: &mut [f64],
    k: &mut [f64],
    n_max: usize,
    k_len: usize,
    packed: &mut [bool],
) {
    jacobian_slots(slots, element, e, f, k, (n_max, k_len), Some(packed));
}

/// The two above: `packed` given, batched Jacobians stay packed and are flagged; else they are mirrored.
fn jacobian_slots<'a>(
    slots: usize,
    element: impl Fn(usize) -> (&'a Arc<dyn ElementKernel>, &'a [f64]),
    e: &[f64],
    f: &mut [f64],
    k: &mut [f64],
    (n_max, k_len): (usize, usize),
    mut packed: Option<&mut [bool]>,
) {
    let on = available();
    let mut lanes = Lanes::default();
    let mut s = 0;
    while s < slots {
        let (kernel, params) = element(s);
        let Some((entry, x4)) = batched_form::<BatchedFn>(kernel, on, |entry| entry.force_jacobian_x4) else {
            let n = kernel.n_coords();
            kernel.force_jacobian(
                &e[s * n_max..s * n_max + n],
                params,
                &mut f[s * n_max..s * n_max + n],
                &mut k[s * k_len..s * k_len + n * n],
            );
            if let Some(flags) = packed.as_deref_mut() {
                flags[s] = false;
            }
            s += 1;
            continue;
        };
        let end = run_end(s, slots, &element, entry);
        let n = entry.n_coords;
        lanes.gather(entry, (s, end), &element, e, n_max);
        lanes.upper.resize(n * (n + 1) / 2, [0.0; LANES]);
        // SAFETY: `batched_form` returns a batched form only when `available()` holds (AVX2 + FMA present);
        // the buffers have the kernel's sizes (n, n_params, n(n+1)/2).
        unsafe { x4(&lanes.e, &lanes.p, &mut lanes.q, &mut lanes.upper) };
        if let Some(flags) = packed.as_deref_mut() {
            for (lane, slot) in (s..end).enumerate() {
                lanes.scatter_force(lane, &mut f[slot * n_max..slot * n_max + n]);
                flags[slot] = true;
            }
            unlane_packed(&lanes.upper, &mut k[s * k_len..end * k_len], k_len);
            s = end;
            continue;
        }
        for (lane, slot) in (s..end).enumerate() {
            lanes.scatter_force(lane, &mut f[slot * n_max..slot * n_max + n]);
            let k = &mut k[slot * k_len..slot * k_len + n * n];
            match n {
                12 => mirror::<12>(&lanes.upper, lane, k),
                24 => mirror::<24>(&lanes.upper, lane, k),
                48 => mirror::<48>(&lanes.upper, lane, k),
                _ => mirror_n(&lanes.upper, lane, k, n),
            }
        }
        s = end;
    }
}

/// Force alone of the elements in `slots` (the evaluations that want no tangent: modified Newton's reused-tangent
/// iterations, residual checks, explicit dynamics): slot `s` holds element `kernel(s)` with parameters
/// `params(s)`, its coordinates at `e[s * n_max..]`, its force goes to `f[s * n_max..]`. Batches as
/// [`force_jacobian_slots`] does, through the kernels' `force_x4`; each lane equals the scalar `force` to rounding.
pub fn force_slots<'a>(
    slots: usize,
    element: impl Fn(usize) -> (&'a Arc<dyn ElementKernel>, &'a [f64]),
    e: &[f64],
    f: &mut [f64],
    n_max: usize,
) {
    let on = available();
    let mut lanes = Lanes::default();
    let mut s = 0;
    while s < slots {
        let (kernel, params) = element(s);
        let Some((entry, x4)) = batched_form::<BatchedForceFn>(kernel, on, |entry| entry.force_x4) else {
            let n = kernel.n_coords();
            kernel.force(&e[s * n_max..s * n_max + n], params, &mut f[s * n_max..s * n_max + n]);
            s += 1;
            continue;
        };
        let end = run_end(s, slots, &element, entry);
        lanes.gather(entry, (s, end), &element, e, n_max);
        // SAFETY: `batched_form` returns a batched form only when `available()` holds (AVX2 + FMA present);
        // the buffers have the kernel's sizes (n, n_params).
        unsafe { x4(&lanes.e, &lanes.p, &mut lanes.q) };
        let n = entry.n_coords;
        for (lane, slot) in (s..end).enumerate() {
            lanes.scatter_force(lane, &mut f[slot * n_max..slot * n_max + n]);
        }
        s = end;
    }
}

/// Each lane's packed triangle out of `upper` into its slot (`k` holds the run's slots, `k_len` apart; lane l
/// to `k[l · k_len..]`). A full run goes in one pass over the lanes, each entry's four values stored to the four
/// slots; a shorter run (the end of a batch) takes one pass per lane.
fn unlane_packed(upper: &[[f64; LANES]], k: &mut [f64], k_len: usize) {
    const _: () = assert!(LANES == 4, "the full-run pass below names four lanes");
    let entries = upper.len();
    if k.len() == LANES * k_len {
        let (a, rest) = k.split_at_mut(k_len);
        let (b, rest) = rest.split_at_mut(k_len);
        let (c, d) = rest.split_at_mut(k_len);
        let (a, b, c, d) = (&mut a[..entries], &mut b[..entries], &mut c[..entries], &mut d[..entries]);
        for ((((u, a), b), c), d) in upper.iter().zip(a).zip(b).zip(c).zip(d) {
            (*a, *b, *c, *d) = (u[0], u[1], u[2], u[3]);
        }
        return;
    }
    for (lane, slot) in k.chunks_exact_mut(k_len).enumerate() {
        for (x, u) in slot[..entries].iter_mut().zip(upper) {
            *x = u[lane];
        }
    }
}

/// The full row-major n × n matrix `k` of the packed upper triangle `upper` (row by row, as
/// [`force_packed_jacobian_slots`] leaves it).
pub fn unpack_upper(upper: &[f64], n: usize, k: &mut [f64]) {
    mirror_packed(upper.iter().copied(), n, k);
}

/// The full row-major n × n matrix `k` of the packed upper triangle `packed` yields row by row (0 past its end).
fn mirror_packed(mut packed: impl Iterator<Item = f64>, n: usize, k: &mut [f64]) {
    for i in 0..n {
        for j in i..n {
            let v = packed.next().unwrap_or(0.0);
            k[i * n + j] = v;
            k[j * n + i] = v;
        }
    }
}

/// Lane `lane` of the packed upper triangle (row by row) into the full row-major n × n Jacobian `k`.
fn mirror_n(upper: &[[f64; LANES]], lane: usize, k: &mut [f64], n: usize) {
    mirror_packed(upper.iter().map(|u| u[lane]), n, k);
}

/// [`mirror_n`] for an element size known at compile time (the catalogue's batched sizes): constant strides,
/// the index checks hoisted.
fn mirror<const N: usize>(upper: &[[f64; LANES]], lane: usize, k: &mut [f64]) {
    if k.len() != N * N || upper.len() < N * (N + 1) / 2 {
        return mirror_n(upper, lane, k, N);
    }
    let mut at = 0;
    for i in 0..N {
        for j in i..N {
            let v = upper[at][lane];
            at += 1;
            k[i * N + j] = v;
            k[j * N + i] = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::generated::CATALOGUE;
    use crate::kernel::samples::{SampleRng, sample};
    use crate::kernel::{KernelOrigin, generic, generic_column};

    /// `count` sampled elements of `entry` (coordinates, parameters).
    fn cases(entry: &'static GeneratedEntry, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
        let mut rng = SampleRng::new(seed);
        (0..count).filter_map(|_| sample(&entry.key, &mut rng, 0.01)).collect()
    }

    /// Force and Jacobian of every case through [`force_jacobian_slots`] (slots of stride n, n²).
    fn through_slots(kernel: &Arc<dyn ElementKernel>, cases: &[(Vec<f64>, Vec<f64>)]) -> (Vec<f64>, Vec<f64>) {
        let n = kernel.n_coords();
        let e: Vec<f64> = cases.iter().flat_map(|(e, _)| e.iter().copied()).collect();
        let mut f = vec![f64::NAN; cases.len() * n];
        let mut k = vec![f64::NAN; cases.len() * n * n];
        force_jacobian_slots(cases.len(), |s| (kernel, &cases[s].1[..]), &e, &mut f, &mut k, n, n * n);
        (f, k)
    }

    fn max_rel(a: &[f64], b: &[f64]) -> f64 {
        let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
        a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
    }

    /// For every catalogued kernel with a batched form and element counts 1..=9 (every remainder of 4): the
    /// batched path equals the scalar kernel and the generic kernel to 1e-12 relative to each result's largest
    /// entry (the lanes fuse multiply–adds the scalar code rounds twice); each element's batched result is the
    /// same bit for bit whatever the count, i.e. its position in a batch and its padding (lanes do not
    /// interact), and on a second run; forced off, the path is the scalar kernel bit for bit.
    #[test]
    fn batched_equals_scalar_and_generic_to_1e_12_and_is_deterministic() {
        let batched: Vec<&'static GeneratedEntry> =
            CATALOGUE.iter().filter(|entry| entry.force_jacobian_x4.is_some()).collect();
        if cfg!(target_arch = "x86_64") && available() {
            assert!(!batched.is_empty(), "the default catalogue batches the plate kernels");
        }
        for entry in batched {
            let kernel: Arc<dyn ElementKernel> = Arc::new(entry);
            let generic_kernel = match entry.key.column {
                None => generic(entry.key),
                Some(reference) => generic_column(entry.key, reference),
            }
            .expect("every generated combination has a generic kernel");
            assert_eq!(generic_kernel.origin(), KernelOrigin::Generic);
            let n = entry.n_coords;
            let all = cases(entry, 9, 0xba7c_4ed0 ^ entry.flops_jacobian);
            // Scalar reference, one element at a time.
            let mut f_scalar = vec![0.0; all.len() * n];
            let mut k_scalar = vec![0.0; all.len() * n * n];
            for (i, (e, p)) in all.iter().enumerate() {
                kernel.force_jacobian(
                    e,
                    p,
                    &mut f_scalar[i * n..(i + 1) * n],
                    &mut k_scalar[i * n * n..(i + 1) * n * n],
                );
            }
            let (f_all, k_all) = through_slots(&kernel, &all);
            let (f_again, k_again) = through_slots(&kernel, &all);
            assert!(f_again == f_all && k_again == k_all, "{}: a second batched run differs", entry.name);
            // Shifted by one element, every element sits in another lane and batch.
            let (f_shift, k_shift) = through_slots(&kernel, &all[1..]);
            assert!(f_shift == f_all[n..] && k_shift == k_all[n * n..], "{}: lane position matters", entry.name);
            for count in 1..=all.len() {
                let (f, k) = through_slots(&kernel, &all[..count]);
                assert!(f == f_all[..count * n], "{}: batched force of {count} elements", entry.name);
                assert!(k == k_all[..count * n * n], "{}: batched Jacobian of {count} elements", entry.name);
            }
            force_scalar(true);
            let (f_off, k_off) = through_slots(&kernel, &all);
            force_scalar(false);
            assert!(f_off == f_scalar && k_off == k_scalar, "{}: forced-off path", entry.name);
            for (i, (e, p)) in all.iter().enumerate() {
                let mut fg = vec![0.0; n];
                let mut kg = vec![0.0; n * n];
                generic_kernel.force_jacobian(e, p, &mut fg, &mut kg);
                let (f, k) = (i * n..(i + 1) * n, i * n * n..(i + 1) * n * n);
                for (what, a, b) in [
                    ("batched force vs scalar", &f_all[f.clone()], &f_scalar[f.clone()]),
                    ("batched Jacobian vs scalar", &k_all[k.clone()], &k_scalar[k.clone()]),
                    ("batched force vs generic", &f_all[f.clone()], &fg[..]),
                    ("batched Jacobian vs generic", &k_all[k.clone()], &kg[..]),
                    ("scalar force vs generic", &f_scalar[f.clone()], &fg[..]),
                    ("scalar Jacobian vs generic", &k_scalar[k.clone()], &kg[..]),
                ] {
                    let rel = max_rel(a, b);
                    assert!(rel < 1e-12, "{}: element {i}, {what}: {rel:e}", entry.name);
                }
            }
            // The lanes do fuse: were they the scalar operations, batched and scalar would agree bit for bit on
            // every element (as they did before fused multiply–adds).
            if available() {
                assert!(f_all != f_scalar || k_all != k_scalar, "{}: no fused rounding anywhere", entry.name);
            }
        }
    }

    /// The assembly's path: for every batched kernel and 1..=9 elements (full runs of four, which leave the lanes
    /// in one pass, and shorter ones), each slot's packed triangle unpacks to the mirrored Jacobian bit for bit,
    /// with the same force, and is flagged packed; interleaved with a kernel without a batched form, that slot
    /// keeps its full matrix and is flagged so.
    #[test]
    fn packed_slots_unpack_to_the_mirrored_jacobians() {
        for entry in CATALOGUE.iter().filter(|entry| entry.force_jacobian_x4.is_some()) {
            let kernel: Arc<dyn ElementKernel> = Arc::new(entry);
            let other: Arc<dyn ElementKernel> = generic(entry.key).expect("generic kernel");
            let n = entry.n_coords;
            let all = cases(entry, 9, 0x9ac6 ^ entry.flops_jacobian);
            for count in [1, 3, 4, 5, 9] {
                for mixed in [false, true] {
                    let which = |s: usize| if mixed && s % 5 == 2 { &other } else { &kernel };
                    let e: Vec<f64> = all[..count].iter().flat_map(|(e, _)| e.iter().copied()).collect();
                    let (mut f, mut k) = (vec![0.0; count * n], vec![0.0; count * n * n]);
                    force_jacobian_slots(count, |s| (which(s), &all[s].1[..]), &e, &mut f, &mut k, n, n * n);
                    let (mut fp, mut kp) = (vec![0.0; count * n], vec![f64::NAN; count * n * n]);
                    let mut packed = vec![false; count];
                    let element = |s: usize| (which(s), &all[s].1[..]);
                    force_packed_jacobian_slots(count, element, &e, &mut fp, &mut kp, n, n * n, &mut packed);
                    assert!(fp == f, "{}: {count} elements, mixed {mixed}: force", entry.name);
                    for s in 0..count {
                        let full = &kp[s * n * n..(s + 1) * n * n];
                        let expect_packed = available() && !(mixed && s % 5 == 2);
                        assert_eq!(packed[s], expect_packed, "{}: slot {s} of {count}", entry.name);
                        let mut unpacked = vec![0.0; n * n];
                        if packed[s] {
                            unpack_upper(full, n, &mut unpacked);
                        } else {
                            unpacked.copy_from_slice(full);
                        }
                        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                        let mirrored = &k[s * n * n..(s + 1) * n * n];
                        assert!(bits(&unpacked) == bits(mirrored), "{}: slot {s} of {count}", entry.name);
                    }
                }
            }
        }
    }

    /// Mixed runs: kernels without a batched form interleaved with batched ones give each slot the results it has
    /// alone, bit for bit (the grouping never batches different kernels together).
    #[test]
    fn mixed_kernels_keep_their_own_results() {
        let Some(batched) = CATALOGUE.iter().find(|entry| entry.force_jacobian_x4.is_some()) else { return };
        let kernel: Arc<dyn ElementKernel> = Arc::new(batched);
        let other: Arc<dyn ElementKernel> = generic(batched.key).expect("generic kernel");
        let all = cases(batched, 7, 7);
        let n = batched.n_coords;
        let which = |s: usize| if s % 3 == 1 { &other } else { &kernel };
        let e: Vec<f64> = all.iter().flat_map(|(e, _)| e.iter().copied()).collect();
        let mut f = vec![0.0; all.len() * n];
        let mut k = vec![0.0; all.len() * n * n];
        force_jacobian_slots(all.len(), |s| (which(s), &all[s].1[..]), &e, &mut f, &mut k, n, n * n);
        for (s, (e, p)) in all.iter().enumerate() {
            // The element alone: its own batch (padded) for the batched kernel, the scalar call for the other.
            let (fs, ks) = if s % 3 == 1 {
                let mut fs = vec![0.0; n];
                let mut ks = vec![0.0; n * n];
                other.force_jacobian(e, p, &mut fs, &mut ks);
                (fs, ks)
            } else {
                through_slots(&kernel, &all[s..=s])
            };
            assert!(f[s * n..(s + 1) * n] == fs[..] && k[s * n * n..(s + 1) * n * n] == ks[..], "slot {s}");
        }
    }
}

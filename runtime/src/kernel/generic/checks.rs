//! Checks every generic kernel's tests run: the Jacobian against central differences of the force, the force
//! against central differences of the energy, and a deterministic random source.
//!
//! Central differences with h = 1e-6 on O(1) coordinates: truncation O(h²) ≈ 1e-12 relative, round-off
//! ≈ 1e-16/h = 1e-10 relative, both far below the 1e-6 tolerance (relative to the largest entry).

use crate::kernel::ElementKernel;

const STEP: f64 = 1e-6;
const TOLERANCE: f64 = 1e-6;

/// Deterministic xorshift64* in [−1, 1).
pub struct Rng(pub u64);

impl Rng {
    /// The next value in [−1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Largest absolute entry.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `force_jacobian` agrees with `force`, K equals central differences of Q, and K is symmetric to 1e-14.
pub fn assert_jacobian_matches_fd(kern: &dyn ElementKernel, e: &[f64], p: &[f64], label: &str) {
    let n = kern.n_coords();
    let (mut q, mut k) = (vec![0.0; n], vec![0.0; n * n]);
    kern.force_jacobian(e, p, &mut q, &mut k);
    let mut q2 = vec![0.0; n];
    kern.force(e, p, &mut q2);
    assert_eq!(q, q2, "{label}: force() and force_jacobian() disagree");
    let scale = max_abs(&k);
    let (mut qp, mut qm) = (vec![0.0; n], vec![0.0; n]);
    for c in 0..n {
        let (mut ep, mut em) = (e.to_vec(), e.to_vec());
        ep[c] += STEP;
        em[c] -= STEP;
        kern.force(&ep, p, &mut qp);
        kern.force(&em, p, &mut qm);
        for r in 0..n {
            let fd = (qp[r] - qm[r]) / (2.0 * STEP);
            let err = (fd - k[r * n + c]).abs() / scale;
            assert!(err < TOLERANCE, "{label}: K[{r},{c}] = {} vs fd {fd} (rel {err:e})", k[r * n + c]);
        }
    }
    for r in 0..n {
        for c in 0..n {
            assert!((k[r * n + c] - k[c * n + r]).abs() <= 1e-14 * scale, "{label}: K not symmetric at ({r},{c})");
        }
    }
}

/// Q equals central differences of the strain energy `energy(e)`.
pub fn assert_force_is_energy_gradient(
    kern: &dyn ElementKernel,
    energy: impl Fn(&[f64]) -> f64,
    e: &[f64],
    p: &[f64],
    label: &str,
) {
    let n = kern.n_coords();
    let mut q = vec![0.0; n];
    kern.force(e, p, &mut q);
    let scale = max_abs(&q);
    for c in 0..n {
        let (mut ep, mut em) = (e.to_vec(), e.to_vec());
        ep[c] += STEP;
        em[c] -= STEP;
        let fd = (energy(&ep) - energy(&em)) / (2.0 * STEP);
        let err = (fd - q[c]).abs() / scale;
        assert!(err < TOLERANCE, "{label}: Q[{c}] = {} vs fd {fd} (rel {err:e})", q[c]);
    }
}

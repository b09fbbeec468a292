//! Deterministic sample states for kernel checks and benchmarks: element parameters with distinct layers and
//! a deformed configuration near a rigidly placed reference. Shared by the kernel tests and the benches so both
//! exercise exactly the same inputs.

use super::{ElementKind, KernelKey, MaterialKind};
use crate::element::beam2d12;

/// Deterministic xorshift64 generator of numbers in [−1, 1).
#[derive(Clone, Debug)]
pub struct SampleRng(u64);

impl SampleRng {
    /// A generator from a non-zero seed (zero is replaced by a fixed constant).
    pub fn new(seed: u64) -> Self {
        SampleRng(if seed == 0 { 0x9e37_79b9_7f4a_7c15 } else { seed })
    }

    /// Next number in [−1, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A sample (coordinates, parameters) for `key`: the reference rotated by a random angle, then every coordinate
/// perturbed by `amplitude` × U(−1, 1). `None` if no sample is defined for the combination.
pub fn sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    match (key.element, key.material) {
        (ElementKind::Beam2D12, MaterialKind::SvkIsotropic) => {
            let l = 0.3 + 0.05 * rng.next();
            let h = 0.02;
            let mut y = -0.5 * h * key.layers as f64 + 0.003 * rng.next();
            let layers: Vec<(f64, f64, f64, f64)> = (0..key.layers)
                .map(|_| {
                    let t = h * (1.0 + 0.3 * rng.next());
                    let b = (y, y + t, 1.0e9 * (2.0 + rng.next()), 0.8e9 * (2.0 + rng.next()));
                    y += t;
                    b
                })
                .collect();
            let p = beam2d12::param_vector(l, 0.05, &layers);
            let angle = 0.4 * rng.next();
            let mut e = beam2d12::straight_reference([0.1, -0.2], [angle.cos(), angle.sin()], l).to_vec();
            e.iter_mut().for_each(|v| *v += amplitude * rng.next());
            Some((e, p))
        }
        _ => None,
    }
}

//! Four elements at once: the lane type [`X4`] the batched kernels compute in, and whether this CPU runs them.
//!
//! A batched kernel (`force_jacobian_x4` or `force_x4` of a module generated with `batched = true`) is the
//! module's scalar code with every `f64` value replaced by an [`X4`]: four doubles, one per element, in one AVX2
//! register. Its functions carry `#[target_feature(enable = "avx2,fma")]`, and the operators below are
//! `#[inline(always)]`, so inside them each `+ − × ÷ √` is one packed instruction, and each product the generator
//! fused into a sum ([`X4::mul_add`] and its three sign variants) one `vfmadd`. Each lane performs the operations
//! of the scalar code in the same order, but a fused product is not rounded before it is added (IEEE-754 packed
//! and scalar arithmetic otherwise round alike; `cbrt`/`ln`/`exp`/`powf` call the scalar functions lane by lane),
//! so a batched result equals the scalar kernel's to rounding, and it is the same bit for bit whatever the
//! element's position in the batch and whatever the other lanes hold.
//!
//! [`available`] says whether the batched code may run: an x86-64 CPU with AVX2 and FMA (checked once at run
//! time), unless `ANCF_SCALAR_KERNELS=1` is set or [`force_scalar`] was called, which route every element
//! through the scalar kernels (which form no fused multiply–add).

use std::sync::atomic::{AtomicU8, Ordering};

/// Lanes of a batch.
pub const LANES: usize = 4;

/// 0 = not decided yet, 1 = batched code runs, 2 = scalar only.
static STATE: AtomicU8 = AtomicU8::new(0);

/// Whether the batched (`_x4`) kernels may be called on this CPU in this process: AVX2 and FMA are present and
/// neither `ANCF_SCALAR_KERNELS=1` nor [`force_scalar`] turned them off.
pub fn available() -> bool {
    match STATE.load(Ordering::Relaxed) {
        1 => true,
        2 => false,
        _ => {
            let off = std::env::var_os("ANCF_SCALAR_KERNELS").is_some_and(|v| v != "0" && !v.is_empty());
            let on = !off && cpu_has_avx2_fma();
            STATE.store(if on { 1 } else { 2 }, Ordering::Relaxed);
            on
        }
    }
}

/// Turns the batched kernels off (`true`) or back to what the CPU and environment allow (`false`) for the rest
/// of the process: the switch the tests use to compare both paths.
pub fn force_scalar(scalar: bool) {
    STATE.store(if scalar { 2 } else { 0 }, Ordering::Relaxed);
}

#[cfg(target_arch = "x86_64")]
fn cpu_has_avx2_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(not(target_arch = "x86_64"))]
fn cpu_has_avx2_fma() -> bool {
    false
}

#[cfg(target_arch = "x86_64")]
pub use x86::X4;

#[cfg(target_arch = "x86_64")]
mod x86 {
    use core::arch::x86_64::*;
    use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

    /// Four doubles, one per element of a batch, in one AVX2 register. Only used inside functions compiled with
    /// `#[target_feature(enable = "avx2,fma")]`, which are only called when [`super::available`] holds.
    #[derive(Clone, Copy)]
    #[repr(transparent)]
    pub struct X4(__m256d);

    impl X4 {
        /// All lanes `v`.
        #[inline(always)]
        pub fn splat(v: f64) -> X4 {
            // SAFETY: only reached from AVX2 code (module docs).
            unsafe { X4(_mm256_set1_pd(v)) }
        }

        /// The lanes of `a`.
        #[inline(always)]
        pub fn load(a: &[f64; 4]) -> X4 {
            // SAFETY: `a` is four readable doubles; only reached from AVX2 code.
            unsafe { X4(_mm256_loadu_pd(a.as_ptr())) }
        }

        /// The lanes as an array.
        #[inline(always)]
        pub fn store(self, a: &mut [f64; 4]) {
            // SAFETY: `a` is four writable doubles; only reached from AVX2 code.
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) }
        }

        /// Lane-wise `f`.
        #[inline(always)]
        fn map(self, f: impl Fn(f64) -> f64) -> X4 {
            let mut a = [0.0; 4];
            self.store(&mut a);
            X4::load(&a.map(f))
        }

        /// `a · b + c`, rounded once (`vfmadd`). Either operand may be an `f64` (broadcast), as with the operators.
        #[inline(always)]
        pub fn mul_add(a: impl Into<X4>, b: impl Into<X4>, c: impl Into<X4>) -> X4 {
            // SAFETY: only reached from AVX2 + FMA code.
            unsafe { X4(_mm256_fmadd_pd(a.into().0, b.into().0, c.into().0)) }
        }

        /// `a · b − c`, rounded once (`vfmsub`).
        #[inline(always)]
        pub fn mul_sub(a: impl Into<X4>, b: impl Into<X4>, c: impl Into<X4>) -> X4 {
            // SAFETY: only reached from AVX2 + FMA code.
            unsafe { X4(_mm256_fmsub_pd(a.into().0, b.into().0, c.into().0)) }
        }

        /// `c − a · b`, rounded once (`vfnmadd`).
        #[inline(always)]
        pub fn neg_mul_add(a: impl Into<X4>, b: impl Into<X4>, c: impl Into<X4>) -> X4 {
            // SAFETY: only reached from AVX2 + FMA code.
            unsafe { X4(_mm256_fnmadd_pd(a.into().0, b.into().0, c.into().0)) }
        }

        /// `−a · b − c`, rounded once (`vfnmsub`).
        #[inline(always)]
        pub fn neg_mul_sub(a: impl Into<X4>, b: impl Into<X4>, c: impl Into<X4>) -> X4 {
            // SAFETY: only reached from AVX2 + FMA code.
            unsafe { X4(_mm256_fnmsub_pd(a.into().0, b.into().0, c.into().0)) }
        }

        /// Square root (correctly rounded, as `f64::sqrt`).
        #[inline(always)]
        pub fn sqrt(self) -> X4 {
            // SAFETY: only reached from AVX2 code.
            unsafe { X4(_mm256_sqrt_pd(self.0)) }
        }

        /// Cube root, lane by lane.
        #[inline(always)]
        pub fn cbrt(self) -> X4 {
            self.map(f64::cbrt)
        }

        /// `self^c`, lane by lane.
        #[inline(always)]
        pub fn powf(self, c: f64) -> X4 {
            self.map(|x| x.powf(c))
        }

        /// Natural logarithm, lane by lane.
        #[inline(always)]
        pub fn ln(self) -> X4 {
            self.map(f64::ln)
        }

        /// Exponential, lane by lane.
        #[inline(always)]
        pub fn exp(self) -> X4 {
            self.map(f64::exp)
        }
    }

    impl From<f64> for X4 {
        /// All lanes `v` (a literal operand of a fused multiply–add).
        #[inline(always)]
        fn from(v: f64) -> X4 {
            X4::splat(v)
        }
    }

    macro_rules! binary {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for X4 {
                type Output = X4;
                #[inline(always)]
                fn $method(self, rhs: X4) -> X4 {
                    // SAFETY: only reached from AVX2 code.
                    unsafe { X4($intrinsic(self.0, rhs.0)) }
                }
            }
            impl $trait<X4> for f64 {
                type Output = X4;
                #[inline(always)]
                fn $method(self, rhs: X4) -> X4 {
                    X4::splat(self).$method(rhs)
                }
            }
            impl $trait<f64> for X4 {
                type Output = X4;
                #[inline(always)]
                fn $method(self, rhs: f64) -> X4 {
                    self.$method(X4::splat(rhs))
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd);
    binary!(Sub, sub, _mm256_sub_pd);
    binary!(Mul, mul, _mm256_mul_pd);
    binary!(Div, div, _mm256_div_pd);

    impl Neg for X4 {
        type Output = X4;
        #[inline(always)]
        fn neg(self) -> X4 {
            // Flipping the sign bit is exactly the scalar negation (also of 0 and NaN).
            // SAFETY: only reached from AVX2 code.
            unsafe { X4(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))) }
        }
    }

    impl AddAssign for X4 {
        #[inline(always)]
        fn add_assign(&mut self, rhs: X4) {
            *self = *self + rhs;
        }
    }

    /// `a` as lanes (batched entry points take and return plain `[f64; 4]` per scalar).
    #[inline(always)]
    pub fn load_all<const N: usize>(a: &[[f64; 4]; N]) -> [X4; N] {
        core::array::from_fn(|i| X4::load(&a[i]))
    }

    /// Writes lanes `x` into `a`.
    #[inline(always)]
    pub fn store_all<const N: usize>(x: &[X4; N], a: &mut [[f64; 4]; N]) {
        for (x, a) in x.iter().zip(a.iter_mut()) {
            x.store(a);
        }
    }

    /// Broadcasts a station's numbers into the lanes after the parameters (the whole-station parts read them
    /// there).
    #[inline(always)]
    pub fn splat_into(dst: &mut [X4], row: &[f64]) {
        for (d, &v) in dst.iter_mut().zip(row) {
            *d = X4::splat(v);
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub use x86::{load_all, splat_into, store_all};

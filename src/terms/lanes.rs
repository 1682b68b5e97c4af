//! Lane-wise arithmetic, so that each pair term is written once for both pair loops: the
//! portable loop evaluates it on one `f64` per candidate, the AVX2 loop on four candidates
//! in a `__m256d` ([`V4`]). Each operation maps to one instruction (or one `f64` method),
//! the fused ones included, so both loops round identically.

/// The operations a pair term may use.
pub trait Lanes: Copy {
    fn splat(x: f64) -> Self;
    fn add(self, b: Self) -> Self;
    fn sub(self, b: Self) -> Self;
    fn mul(self, b: Self) -> Self;
    fn div(self, b: Self) -> Self;
    /// min(self, 0)
    fn min_zero(self) -> Self;
    /// self · a + b, fused
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// b − self · a, fused
    fn neg_mul_add(self, a: Self, b: Self) -> Self;
    /// self · a − b, fused
    fn mul_sub(self, a: Self, b: Self) -> Self;
}

impl Lanes for f64 {
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn add(self, b: f64) -> f64 {
        self + b
    }
    #[inline(always)]
    fn sub(self, b: f64) -> f64 {
        self - b
    }
    #[inline(always)]
    fn mul(self, b: f64) -> f64 {
        self * b
    }
    #[inline(always)]
    fn div(self, b: f64) -> f64 {
        self / b
    }
    #[inline(always)]
    fn min_zero(self) -> f64 {
        self.min(0.0)
    }
    #[inline(always)]
    fn mul_add(self, a: f64, b: f64) -> f64 {
        f64::mul_add(self, a, b)
    }
    #[inline(always)]
    fn neg_mul_add(self, a: f64, b: f64) -> f64 {
        (-self).mul_add(a, b)
    }
    #[inline(always)]
    fn mul_sub(self, a: f64, b: f64) -> f64 {
        self.mul_add(a, -b)
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::V4;

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::Lanes;
    use std::arch::x86_64::*;

    /// Four lanes in an AVX2 register. Only for code inlined into a function compiled with
    /// AVX2 and FMA enabled (the AVX2 pair loop, entered after `simd_available()`).
    #[derive(Clone, Copy)]
    #[repr(transparent)]
    pub struct V4(pub __m256d);

    // SAFETY (every method): V4 values exist only inside the AVX2 pair loop, which runs
    // only on CPUs with AVX2 and FMA.
    impl Lanes for V4 {
        #[inline(always)]
        fn splat(x: f64) -> V4 {
            V4(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn add(self, b: V4) -> V4 {
            V4(unsafe { _mm256_add_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn sub(self, b: V4) -> V4 {
            V4(unsafe { _mm256_sub_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn mul(self, b: V4) -> V4 {
            V4(unsafe { _mm256_mul_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn div(self, b: V4) -> V4 {
            V4(unsafe { _mm256_div_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn min_zero(self) -> V4 {
            V4(unsafe { _mm256_min_pd(self.0, _mm256_setzero_pd()) })
        }
        #[inline(always)]
        fn mul_add(self, a: V4, b: V4) -> V4 {
            V4(unsafe { _mm256_fmadd_pd(self.0, a.0, b.0) })
        }
        #[inline(always)]
        fn neg_mul_add(self, a: V4, b: V4) -> V4 {
            V4(unsafe { _mm256_fnmadd_pd(self.0, a.0, b.0) })
        }
        #[inline(always)]
        fn mul_sub(self, a: V4, b: V4) -> V4 {
            V4(unsafe { _mm256_fmsub_pd(self.0, a.0, b.0) })
        }
    }
}

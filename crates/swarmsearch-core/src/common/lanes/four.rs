//! Four f64 lanes: AVX2's register, on x86-64 CPUs that have it (asked once at run time: `avx2`).
//! The batch functions here are the module's own, compiled for AVX2; each is called only where
//! `avx2` holds.

use super::{Lane, Mask, LANES};
use crate::common::kinematics::{Kinematics, Pose};
use crate::common::moves::Move;
use std::arch::x86_64::*;

/// Whether this CPU has AVX2 (std caches the answer).
#[inline(always)]
pub fn avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

#[target_feature(enable = "avx2")]
pub fn ln_unit(xs: &[f64; LANES]) -> [f64; LANES] {
    super::ln_with::<V>(xs)
}

#[target_feature(enable = "avx2")]
pub fn cos_turn(xs: &[f64; LANES]) -> [f64; LANES] {
    super::cos_with::<V>(xs)
}

#[target_feature(enable = "avx2")]
pub fn box_muller(one_less: &[f64; LANES], u2: &[f64; LANES]) -> [f64; LANES] {
    super::box_muller_with::<V>(one_less, u2)
}

#[target_feature(enable = "avx2")]
pub fn sin_cos_heading(xs: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    super::sin_cos_with::<V>(xs)
}

#[target_feature(enable = "avx2")]
pub fn ends<R: super::euler::Law>(kin: &Kinematics, law: &R, moves: &[Move; LANES], steps: &mut super::euler::Steps) -> [Option<Pose>; LANES] {
    super::euler::ends_with::<V, R>(kin, law, moves, steps)
}

#[derive(Clone, Copy)]
pub struct V(__m256d);
/// A lane mask (all ones or all zeros per lane).
#[derive(Clone, Copy)]
pub struct M(__m256d);

// SAFETY (every block below): only reached from the functions above, compiled for AVX2 and
// called only where the CPU has it (`avx2`).
impl Lane for V {
    type Mask = M;
    const WIDTH: usize = 4;
    #[inline(always)]
    fn load(a: &[f64], i: usize) -> V {
        let a = &a[i..i + 4];
        unsafe { V(_mm256_loadu_pd(a.as_ptr())) }
    }
    #[inline(always)]
    fn store(self, a: &mut [f64], i: usize) {
        let a = &mut a[i..i + 4];
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn splat(c: f64) -> V {
        unsafe { V(_mm256_set1_pd(c)) }
    }
    #[inline(always)]
    fn sqrt(self) -> V {
        unsafe { V(_mm256_sqrt_pd(self.0)) }
    }
    #[inline(always)]
    fn abs(self) -> V {
        unsafe { V(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0)) }
    }
    #[inline(always)]
    fn sign(self) -> V {
        unsafe { V(_mm256_and_pd(_mm256_set1_pd(-0.0), self.0)) }
    }
    #[inline(always)]
    fn or(self, b: V) -> V {
        unsafe { V(_mm256_or_pd(self.0, b.0)) }
    }
    #[inline(always)]
    fn neg_where(self, m: M) -> V {
        unsafe { V(_mm256_xor_pd(self.0, _mm256_and_pd(m.0, _mm256_set1_pd(-0.0)))) }
    }
    #[inline(always)]
    fn lt(self, b: V) -> M {
        unsafe { M(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn ge(self, b: V) -> M {
        unsafe { M(_mm256_cmp_pd::<_CMP_GE_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn eq(self, b: V) -> M {
        unsafe { M(_mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn select(m: M, a: V, b: V) -> V {
        unsafe { V(_mm256_blendv_pd(b.0, a.0, m.0)) }
    }
    #[inline(always)]
    fn one_where(m: M) -> V {
        unsafe { V(_mm256_and_pd(m.0, _mm256_set1_pd(1.0))) }
    }
    #[inline(always)]
    fn log_split(self, add: u64, hi: u64) -> (V, V) {
        unsafe {
            let u = _mm256_add_epi64(_mm256_castpd_si256(self.0), _mm256_set1_epi64x(add as i64));
            let e = _mm256_or_si256(_mm256_srli_epi64::<52>(u), _mm256_set1_epi64x(0x4330_0000_0000_0000));
            let m = _mm256_add_epi64(_mm256_and_si256(u, _mm256_set1_epi64x(0x000f_ffff_ffff_ffff)), _mm256_set1_epi64x(hi as i64));
            (V(_mm256_castsi256_pd(e)), V(_mm256_castsi256_pd(m)))
        }
    }
    #[inline(always)]
    fn high_word_is(self, hi: u32) -> M {
        unsafe {
            let w = _mm256_and_si256(_mm256_castpd_si256(self.0), _mm256_set1_epi64x(0x7fff_ffff_0000_0000));
            M(_mm256_castsi256_pd(_mm256_cmpeq_epi64(w, _mm256_set1_epi64x(((hi as u64) << 32) as i64))))
        }
    }
}

impl Mask for M {
    #[inline(always)]
    fn or(self, b: M) -> M {
        unsafe { M(_mm256_or_pd(self.0, b.0)) }
    }
    #[inline(always)]
    fn and(self, b: M) -> M {
        unsafe { M(_mm256_and_pd(self.0, b.0)) }
    }
    #[inline(always)]
    fn any(self) -> bool {
        unsafe { _mm256_movemask_pd(self.0) != 0 }
    }
    #[inline(always)]
    fn pick(self, a: M, b: M) -> M {
        unsafe { M(_mm256_blendv_pd(b.0, a.0, self.0)) }
    }
}

macro_rules! op {
    ($tr:ident, $f:ident, $i:ident) => {
        impl std::ops::$tr for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, b: V) -> V {
                unsafe { V($i(self.0, b.0)) }
            }
        }
    };
}
op!(Add, add, _mm256_add_pd);
op!(Sub, sub, _mm256_sub_pd);
op!(Mul, mul, _mm256_mul_pd);
op!(Div, div, _mm256_div_pd);

//! Two f64 lanes: SSE2's register on x86-64 (in its baseline: every x86-64 CPU has it, no run-time
//! check), else a pair of floats.

#[cfg(target_arch = "x86_64")]
pub use sse2::V;
#[cfg(not(target_arch = "x86_64"))]
pub use pair::V;

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use super::super::{Lane, Mask};
    use std::arch::x86_64::*;

    #[derive(Clone, Copy)]
    pub struct V(__m128d);
    /// A lane mask (all ones or all zeros per lane).
    #[derive(Clone, Copy)]
    pub struct M(__m128d);

    impl Lane for V {
        type Mask = M;
        const WIDTH: usize = 2;
        #[inline(always)]
        fn load(a: &[f64], i: usize) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                let a = &a[i..i + 2];
                V(_mm_loadu_pd(a.as_ptr()))
            }
        }
        #[inline(always)]
        fn store(self, a: &mut [f64], i: usize) {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                let a = &mut a[i..i + 2];
                _mm_storeu_pd(a.as_mut_ptr(), self.0);
            }
        }
        #[inline(always)]
        fn splat(c: f64) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_set1_pd(c))
            }
        }
        #[inline(always)]
        fn sqrt(self) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_sqrt_pd(self.0))
            }
        }
        #[inline(always)]
        fn abs(self) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_andnot_pd(_mm_set1_pd(-0.0), self.0))
            }
        }
        /// The sign bit alone.
        #[inline(always)]
        fn sign(self) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_and_pd(_mm_set1_pd(-0.0), self.0))
            }
        }
        /// The bits with `b`'s sign bit or'ed in.
        #[inline(always)]
        fn or(self, b: V) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_or_pd(self.0, b.0))
            }
        }
        /// -self where `m`.
        #[inline(always)]
        fn neg_where(self, m: M) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_xor_pd(self.0, _mm_and_pd(m.0, _mm_set1_pd(-0.0))))
            }
        }
        #[inline(always)]
        fn lt(self, b: V) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_cmplt_pd(self.0, b.0))
            }
        }
        #[inline(always)]
        fn ge(self, b: V) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_cmpge_pd(self.0, b.0))
            }
        }
        #[inline(always)]
        fn eq(self, b: V) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_cmpeq_pd(self.0, b.0))
            }
        }
        /// `a` where `m`, else `b`.
        #[inline(always)]
        fn select(m: M, a: V, b: V) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_or_pd(_mm_and_pd(m.0, a.0), _mm_andnot_pd(m.0, b.0)))
            }
        }
        /// 1.0 where `m`, else 0.0.
        #[inline(always)]
        fn one_where(m: M) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_and_pd(m.0, _mm_set1_pd(1.0)))
            }
        }
        /// log's reduction (see `ln_unit`): the bits plus `add`, then (the exponent field as
        /// 2^52 + it, the mantissa with high word `hi` added).
        #[inline(always)]
        fn log_split(self, add: u64, hi: u64) -> (V, V) {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                let u = _mm_add_epi64(_mm_castpd_si128(self.0), _mm_set1_epi64x(add as i64));
                let e = _mm_or_si128(_mm_srli_epi64::<52>(u), _mm_set1_epi64x(0x4330_0000_0000_0000));
                let m = _mm_add_epi64(_mm_and_si128(u, _mm_set1_epi64x(0x000f_ffff_ffff_ffff)), _mm_set1_epi64x(hi as i64));
                (V(_mm_castsi128_pd(e)), V(_mm_castsi128_pd(m)))
            }
        }
        /// Lanes whose high word (sign cleared) is `hi`.
        #[inline(always)]
        fn high_word_is(self, hi: u32) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                let w = _mm_and_si128(_mm_castpd_si128(self.0), _mm_set1_epi64x(0x7fff_ffff_0000_0000));
                // 32-bit compares: the low halves (0 = 0) and the high ones; the mask reads the high
                M(_mm_castsi128_pd(_mm_cmpeq_epi32(w, _mm_set1_epi64x(((hi as u64) << 32) as i64))))
            }
        }
    }

    impl Mask for M {
        #[inline(always)]
        fn or(self, b: M) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_or_pd(self.0, b.0))
            }
        }
        #[inline(always)]
        fn and(self, b: M) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_and_pd(self.0, b.0))
            }
        }
        #[inline(always)]
        fn any(self) -> bool {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                _mm_movemask_pd(self.0) != 0
            }
        }
        /// `a` where `self`, else `b`.
        #[inline(always)]
        fn pick(self, a: M, b: M) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_or_pd(_mm_and_pd(self.0, a.0), _mm_andnot_pd(self.0, b.0)))
            }
        }
    }

    macro_rules! op {
        ($tr:ident, $f:ident, $i:ident) => {
            impl std::ops::$tr for V {
                type Output = V;
                #[inline(always)]
                fn $f(self, b: V) -> V {
                    // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
                    unsafe {
                        V($i(self.0, b.0))
                    }
                }
            }
        };
    }
    op!(Add, add, _mm_add_pd);
    op!(Sub, sub, _mm_sub_pd);
    op!(Mul, mul, _mm_mul_pd);
    op!(Div, div, _mm_div_pd);
}

/// Where there is no SSE2: the same operations on a pair, one lane at a time.
#[cfg(not(target_arch = "x86_64"))]
mod pair {
    use super::super::{Lane, Mask};
    #[derive(Clone, Copy)]
    pub struct V([f64; 2]);
    #[derive(Clone, Copy)]
    pub struct M([bool; 2]);

    impl V {
        #[inline(always)]
        fn map(self, f: impl Fn(f64) -> f64) -> V {
            V([f(self.0[0]), f(self.0[1])])
        }
        #[inline(always)]
        fn test(self, b: V, f: impl Fn(f64, f64) -> bool) -> M {
            M([f(self.0[0], b.0[0]), f(self.0[1], b.0[1])])
        }
    }

    impl Lane for V {
        type Mask = M;
        const WIDTH: usize = 2;
        fn load(a: &[f64], i: usize) -> V {
            V([a[i], a[i + 1]])
        }
        fn store(self, a: &mut [f64], i: usize) {
            a[i..i + 2].copy_from_slice(&self.0);
        }
        fn splat(c: f64) -> V {
            V([c, c])
        }
        fn sqrt(self) -> V {
            self.map(f64::sqrt)
        }
        fn abs(self) -> V {
            self.map(f64::abs)
        }
        fn sign(self) -> V {
            self.map(|x| f64::from_bits(x.to_bits() & (1 << 63)))
        }
        fn or(self, b: V) -> V {
            V([f64::from_bits(self.0[0].to_bits() | b.0[0].to_bits()), f64::from_bits(self.0[1].to_bits() | b.0[1].to_bits())])
        }
        fn neg_where(self, m: M) -> V {
            V([if m.0[0] { -self.0[0] } else { self.0[0] }, if m.0[1] { -self.0[1] } else { self.0[1] }])
        }
        fn lt(self, b: V) -> M {
            self.test(b, |x, y| x < y)
        }
        fn ge(self, b: V) -> M {
            self.test(b, |x, y| x >= y)
        }
        fn eq(self, b: V) -> M {
            self.test(b, |x, y| x == y)
        }
        fn select(m: M, a: V, b: V) -> V {
            V([if m.0[0] { a.0[0] } else { b.0[0] }, if m.0[1] { a.0[1] } else { b.0[1] }])
        }
        fn one_where(m: M) -> V {
            V([f64::from(u8::from(m.0[0])), f64::from(u8::from(m.0[1]))])
        }
        fn log_split(self, add: u64, hi: u64) -> (V, V) {
            let split = |x: f64| {
                let u = x.to_bits().wrapping_add(add);
                (f64::from_bits((u >> 52) | 0x4330_0000_0000_0000), f64::from_bits((u & 0x000f_ffff_ffff_ffff) + hi))
            };
            let ((e0, m0), (e1, m1)) = (split(self.0[0]), split(self.0[1]));
            (V([e0, e1]), V([m0, m1]))
        }
        fn high_word_is(self, hi: u32) -> M {
            M([(self.0[0].to_bits() >> 32) as u32 & 0x7fff_ffff == hi, (self.0[1].to_bits() >> 32) as u32 & 0x7fff_ffff == hi])
        }
    }

    impl Mask for M {
        fn or(self, b: M) -> M {
            M([self.0[0] || b.0[0], self.0[1] || b.0[1]])
        }
        fn and(self, b: M) -> M {
            M([self.0[0] && b.0[0], self.0[1] && b.0[1]])
        }
        fn any(self) -> bool {
            self.0[0] || self.0[1]
        }
        fn pick(self, a: M, b: M) -> M {
            M([if self.0[0] { a.0[0] } else { b.0[0] }, if self.0[1] { a.0[1] } else { b.0[1] }])
        }
    }

    macro_rules! op {
        ($tr:ident, $f:ident, $o:tt) => {
            impl std::ops::$tr for V {
                type Output = V;
                #[inline(always)]
                fn $f(self, b: V) -> V {
                    V([self.0[0] $o b.0[0], self.0[1] $o b.0[1]])
                }
            }
        };
    }
    op!(Add, add, +);
    op!(Sub, sub, -);
    op!(Mul, mul, *);
    op!(Div, div, /);
}

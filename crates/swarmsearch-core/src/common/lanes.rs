//! `LANES` values of a transcendental function at once, with the very float operations of the
//! `libm` function that `common::math` calls (musl's `log`, `cos`, `sincos`), so the same bits:
//! each lane's branches become selects, and two lanes go through each SSE2 instruction (x86-64's
//! baseline; elsewhere the same operations on pairs). Only for the arguments the engine gives them (a
//! Box-Muller draw's, a heading's); a lane off the common path (a cancellation case of the
//! argument reduction, a tiny argument) is recomputed by `common::math`.
//!
//! IEEE 754 makes each addition, multiplication, division and square root exact-rounded the
//! same way in a SIMD lane as in a scalar register, and Rust never fuses them, so a lane gives
//! the bits of the scalar call (tests below, against `libm` itself, on every branch's range).

// musl's constants below keep all the digits musl writes
#![allow(clippy::excessive_precision)]

use crate::common::math;

/// Values per batch.
pub const LANES: usize = 8;

// musl's constants (libm 0.2.16: log.rs, k_sin.rs, k_cos.rs, rem_pio2.rs), digit for digit (its
// literals, kept as written there: clippy's excessive_precision is allowed for them above)
const LN2_HI: f64 = 6.93147180369123816490e-01;
const LN2_LO: f64 = 1.90821492927058770002e-10;
const LG1: f64 = 6.666666666666735130e-01;
const LG2: f64 = 3.999999999940941908e-01;
const LG3: f64 = 2.857142874366239149e-01;
const LG4: f64 = 2.222219843214978396e-01;
const LG5: f64 = 1.818357216161805012e-01;
const LG6: f64 = 1.531383769920937332e-01;
const LG7: f64 = 1.479819860511658591e-01;
const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;
const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_1T: f64 = 6.07710050650619224932e-11;

/// Two f64 lanes: SSE2's register on x86-64 (in its baseline: no run-time check), else a pair.
#[cfg(target_arch = "x86_64")]
mod two {
    use std::arch::x86_64::*;

    #[derive(Clone, Copy)]
    pub struct V(__m128d);
    /// A lane mask (all ones or all zeros per lane).
    #[derive(Clone, Copy)]
    pub struct M(__m128d);

    impl V {
        #[inline(always)]
        pub fn load(a: &[f64], i: usize) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_set_pd(a[i + 1], a[i]))
            }
        }
        #[inline(always)]
        pub fn store(self, a: &mut [f64], i: usize) {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                a[i] = _mm_cvtsd_f64(self.0);
                a[i + 1] = _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0));
            }
        }
        #[inline(always)]
        pub fn splat(c: f64) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_set1_pd(c))
            }
        }
        #[inline(always)]
        pub fn sqrt(self) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_sqrt_pd(self.0))
            }
        }
        #[inline(always)]
        pub fn abs(self) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_andnot_pd(_mm_set1_pd(-0.0), self.0))
            }
        }
        /// The sign bit alone.
        #[inline(always)]
        pub fn sign(self) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_and_pd(_mm_set1_pd(-0.0), self.0))
            }
        }
        /// The bits with `b`'s sign bit or'ed in.
        #[inline(always)]
        pub fn or(self, b: V) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_or_pd(self.0, b.0))
            }
        }
        /// -self where `m`.
        #[inline(always)]
        pub fn neg_where(self, m: M) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_xor_pd(self.0, _mm_and_pd(m.0, _mm_set1_pd(-0.0))))
            }
        }
        #[inline(always)]
        pub fn lt(self, b: V) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_cmplt_pd(self.0, b.0))
            }
        }
        #[inline(always)]
        pub fn ge(self, b: V) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_cmpge_pd(self.0, b.0))
            }
        }
        #[inline(always)]
        pub fn eq(self, b: V) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_cmpeq_pd(self.0, b.0))
            }
        }
        /// `a` where `m`, else `b`.
        #[inline(always)]
        pub fn select(m: M, a: V, b: V) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_or_pd(_mm_and_pd(m.0, a.0), _mm_andnot_pd(m.0, b.0)))
            }
        }
        /// 1.0 where `m`, else 0.0.
        #[inline(always)]
        pub fn one_where(m: M) -> V {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                V(_mm_and_pd(m.0, _mm_set1_pd(1.0)))
            }
        }
        /// log's reduction (see `ln_unit`): the bits plus `add`, then (the exponent field as
        /// 2^52 + it, the mantissa with high word `hi` added).
        #[inline(always)]
        pub fn log_split(self, add: u64, hi: u64) -> (V, V) {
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
        pub fn high_word_is(self, hi: u32) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                let w = _mm_and_si128(_mm_castpd_si128(self.0), _mm_set1_epi64x(0x7fff_ffff_0000_0000));
                // 32-bit compares: the low halves (0 = 0) and the high ones; the mask reads the high
                M(_mm_castsi128_pd(_mm_cmpeq_epi32(w, _mm_set1_epi64x(((hi as u64) << 32) as i64))))
            }
        }
    }

    impl M {
        #[inline(always)]
        pub fn or(self, b: M) -> M {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                M(_mm_or_pd(self.0, b.0))
            }
        }
        #[inline(always)]
        pub fn any(self) -> bool {
            // SAFETY: SSE2 is in x86-64's baseline (every x86-64 CPU has it)
            unsafe {
                _mm_movemask_pd(self.0) != 0
            }
        }
        /// `a` where `self`, else `b`.
        #[inline(always)]
        pub fn pick(self, a: M, b: M) -> M {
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

/// Two f64 lanes as a pair, where there is no SSE2 (the same operations, one lane at a time).
#[cfg(not(target_arch = "x86_64"))]
mod two {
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
        pub fn load(a: &[f64], i: usize) -> V {
            V([a[i], a[i + 1]])
        }
        pub fn store(self, a: &mut [f64], i: usize) {
            a[i..i + 2].copy_from_slice(&self.0);
        }
        pub fn splat(c: f64) -> V {
            V([c, c])
        }
        pub fn sqrt(self) -> V {
            self.map(f64::sqrt)
        }
        pub fn abs(self) -> V {
            self.map(f64::abs)
        }
        pub fn sign(self) -> V {
            self.map(|x| f64::from_bits(x.to_bits() & (1 << 63)))
        }
        pub fn or(self, b: V) -> V {
            V([f64::from_bits(self.0[0].to_bits() | b.0[0].to_bits()), f64::from_bits(self.0[1].to_bits() | b.0[1].to_bits())])
        }
        pub fn neg_where(self, m: M) -> V {
            V([if m.0[0] { -self.0[0] } else { self.0[0] }, if m.0[1] { -self.0[1] } else { self.0[1] }])
        }
        pub fn lt(self, b: V) -> M {
            self.test(b, |x, y| x < y)
        }
        pub fn ge(self, b: V) -> M {
            self.test(b, |x, y| x >= y)
        }
        pub fn eq(self, b: V) -> M {
            self.test(b, |x, y| x == y)
        }
        pub fn select(m: M, a: V, b: V) -> V {
            V([if m.0[0] { a.0[0] } else { b.0[0] }, if m.0[1] { a.0[1] } else { b.0[1] }])
        }
        pub fn one_where(m: M) -> V {
            V([f64::from(u8::from(m.0[0])), f64::from(u8::from(m.0[1]))])
        }
        pub fn log_split(self, add: u64, hi: u64) -> (V, V) {
            let split = |x: f64| {
                let u = x.to_bits().wrapping_add(add);
                (f64::from_bits((u >> 52) | 0x4330_0000_0000_0000), f64::from_bits((u & 0x000f_ffff_ffff_ffff) + hi))
            };
            let ((e0, m0), (e1, m1)) = (split(self.0[0]), split(self.0[1]));
            (V([e0, e1]), V([m0, m1]))
        }
        pub fn high_word_is(self, hi: u32) -> M {
            M([(self.0[0].to_bits() >> 32) as u32 & 0x7fff_ffff == hi, (self.0[1].to_bits() >> 32) as u32 & 0x7fff_ffff == hi])
        }
    }

    impl M {
        pub fn or(self, b: M) -> M {
            M([self.0[0] || b.0[0], self.0[1] || b.0[1]])
        }
        pub fn any(self) -> bool {
            self.0[0] || self.0[1]
        }
        pub fn pick(self, a: M, b: M) -> M {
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

use two::{M, V};

#[inline(always)]
fn k(c: f64) -> V {
    V::splat(c)
}

/// The double whose high word is `hi`, low word 0: |x| < it is musl's `ix < hi` (ix the high
/// word of |x|), for finite x.
#[inline(always)]
fn word(hi: u32) -> V {
    V::splat(f64::from_bits((hi as u64) << 32))
}

/// musl's `log(x)` for x in [2^-1022, 1] (normal, positive, at most 1: `1 - uniform`), each lane.
/// Its reduction to [sqrt(2)/2, sqrt(2)] on the 64-bit word (the high word's arithmetic, which
/// carries into nothing below), and k as a float from the exponent bits: (2^52 + biased) -
/// (2^52 + 0x3ff), exact.
#[inline(always)]
pub fn ln_unit(xs: &[f64; LANES]) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for i in (0..LANES).step_by(2) {
        let (e, x) = V::load(xs, i).log_split((0x3ff0_0000u64 - 0x3fe6_a09e) << 32, 0x3fe6_a09eu64 << 32);
        let dk = e - k(f64::from_bits(0x4330_0000_0000_0000 | 0x3ff));
        let f = x - k(1.0);
        let hfsq = k(0.5) * f * f;
        let s = f / (k(2.0) + f);
        let z = s * s;
        let w = z * z;
        let t1 = w * (k(LG2) + w * (k(LG4) + w * k(LG6)));
        let t2 = z * (k(LG1) + w * (k(LG3) + w * (k(LG5) + w * k(LG7))));
        let r = t2 + t1;
        (s * (hfsq + r) + dk * k(LN2_LO) - hfsq + f + dk * k(LN2_HI)).store(&mut out, i);
    }
    out
}

/// Box-Muller deviates from uniform pairs: sqrt(-2 ln(1 - u1)) cos(2 pi u2) (`navigation::gauss`),
/// each lane, given 1 - u1 and u2.
#[inline(always)]
pub fn box_muller(one_less: &[f64; LANES], u2: &[f64; LANES]) -> [f64; LANES] {
    let mut turn = [0.0; LANES];
    for i in (0..LANES).step_by(2) {
        (k(std::f64::consts::TAU) * V::load(u2, i)).store(&mut turn, i);
    }
    let (l, c) = (ln_unit(one_less), cos_turn(&turn));
    let mut g = [0.0; LANES];
    for i in (0..LANES).step_by(2) {
        ((k(-2.0) * V::load(&l, i)).sqrt() * V::load(&c, i)).store(&mut g, i);
    }
    g
}

/// musl's `__sin(x, y, 1)`, `__cos(x, y)` and `__sin(x, 0, 0)` of a reduced argument (x, y).
#[inline(always)]
fn kernels(x: V, y: V) -> (V, V, V) {
    let z = x * x;
    let w = z * z;
    let r = k(S2) + z * (k(S3) + z * k(S4)) + z * w * (k(S5) + z * k(S6));
    let v = z * x;
    let sin1 = x - ((z * (k(0.5) * y - v * r) - y) - v * k(S1));
    let sin0 = x + v * (k(S1) + z * r);
    let rc = z * (k(C1) + z * (k(C2) + z * k(C3))) + w * w * (k(C4) + z * (k(C5) + z * k(C6)));
    let hz = k(0.5) * z;
    let wc = k(1.0) - hz;
    let cos = wc + (((k(1.0) - wc) - hz) + (z * rc - x * y));
    (sin1, cos, sin0)
}

/// Lanes where musl's `cos`/`sincos` leaves the path of `reduce`: a tiny argument, a reduction
/// by its "medium" case (near a multiple of pi/2, where the simple one cancels), beyond 9 pi / 4.
#[inline(always)]
fn off_path(x: V) -> M {
    let ax = x.abs();
    ax.lt(word(0x3e46_a09e))
        .or(ax.ge(word(0x401c_463c)))
        .or(x.high_word_is(0x3ff9_21fb))
        .or(x.high_word_is(0x4009_21fb))
        .or(x.high_word_is(0x4012_d97c))
        .or(x.high_word_is(0x4019_21fb))
}

/// musl's `rem_pio2(x)` for |x| up to 9 pi / 4 off its medium cases (`off_path`), with |x| <=
/// pi / 4 as m = 0 and (x, 0): m = |n| in 0..=4 as a float, and the reduced argument (y0, y1).
/// Its quadrant by the high word's thresholds (ix <= C is |x| < `word(C + 1)`), and x + m pi/2
/// as x - (-m pi/2) (the same rounding); m pi/2 as m * PIO2_1 in a register is the constant
/// musl folds (one rounded product either way).
#[inline(always)]
fn reduce(x: V) -> (V, V, V) {
    let ax = x.abs();
    let m = V::one_where(ax.ge(word(0x3fe9_21fc)))
        + V::one_where(ax.ge(word(0x4002_d97d)))
        + V::one_where(ax.ge(word(0x400f_6a7b)))
        + V::one_where(ax.ge(word(0x4015_fdbd)));
    let n = m.or(x.sign());
    let (p, t) = (n * k(PIO2_1), n * k(PIO2_1T));
    let z = x - p;
    let y0 = z - t;
    let y1 = (z - y0) - t;
    let small = m.eq(k(0.0));
    (m, V::select(small, x, y0), V::select(small, k(0.0), y1))
}

/// musl's `cos(x)` for x in [0, 2 pi) (`TAU * uniform`), each lane.
#[inline(always)]
pub fn cos_turn(xs: &[f64; LANES]) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    let mut off = false;
    for i in (0..LANES).step_by(2) {
        let x = V::load(xs, i);
        let (m, y0, y1) = reduce(x);
        let (s, c, _) = kernels(y0, y1);
        // n & 3 (n = m >= 0): 0 and 4 cos, 1 -sin, 2 -cos, 3 sin
        let (one, two, three) = (m.eq(k(1.0)), m.eq(k(2.0)), m.eq(k(3.0)));
        V::select(one.or(three), s, c).neg_where(one.or(two)).store(&mut out, i);
        off |= off_path(x).any();
    }
    if off {
        patch(xs, &mut out, math::cos);
    }
    out
}

/// musl's `sincos(x)` for |x| <= pi (a wrapped heading), each lane: (sines, cosines).
#[inline(always)]
pub fn sin_cos_heading(xs: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let (mut sin, mut cos) = ([0.0; LANES], [0.0; LANES]);
    let mut off = false;
    for i in (0..LANES).step_by(2) {
        let x = V::load(xs, i);
        let (m, y0, y1) = reduce(x);
        let (s1, c, s0) = kernels(y0, y1);
        // |x| <= pi / 4 takes __sin(x, 0, 0), the reduced ones __sin(y0, y1, 1); then n & 3
        // (n = -m below 0): 0 (s, c), 1 (c, -s), 2 (-s, -c), 3 (-c, s)
        let s = V::select(m.eq(k(0.0)), s0, s1);
        let (one, two, three) = (m.eq(k(1.0)), m.eq(k(2.0)), m.eq(k(3.0)));
        let neg = x.lt(k(0.0));
        let swap = one.or(three);
        // q in {2, 3}: m 2 or 3 above 0, 1 or 2 below; q in {1, 2}: m 1 or 2 above, 2 or 3 below
        let (up, down) = (two.or(neg.pick(one, three)), two.or(neg.pick(three, one)));
        V::select(swap, c, s).neg_where(up).store(&mut sin, i);
        V::select(swap, s, c).neg_where(down).store(&mut cos, i);
        off |= off_path(x).any();
    }
    if off {
        patch_pairs(xs, &mut sin, &mut cos);
    }
    (sin, cos)
}

/// The off-path lanes of a batch recomputed by `f`.
#[cold]
#[inline(never)]
fn patch(xs: &[f64; LANES], out: &mut [f64; LANES], f: fn(f64) -> f64) {
    for i in 0..LANES {
        if off_path(V::splat(xs[i])).any() {
            out[i] = f(xs[i]);
        }
    }
}

/// The off-path lanes of a sincos batch recomputed by `math::sin_cos`.
#[cold]
#[inline(never)]
fn patch_pairs(xs: &[f64; LANES], sin: &mut [f64; LANES], cos: &mut [f64; LANES]) {
    for i in 0..LANES {
        if off_path(V::splat(xs[i])).any() {
            (sin[i], cos[i]) = math::sin_cos(xs[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::rng::Stream;

    /// Every lane of `f` on `xs` (in batches) against the scalar function `g`, bit for bit.
    fn same(xs: &[f64], f: impl Fn(&[f64; LANES]) -> [f64; LANES], g: impl Fn(f64) -> f64, what: &str) {
        for chunk in xs.chunks(LANES) {
            let mut a = [chunk[0]; LANES];
            a[..chunk.len()].copy_from_slice(chunk);
            let out = f(&a);
            for (x, y) in a.iter().zip(out) {
                assert_eq!(y.to_bits(), g(*x).to_bits(), "{what}({x:e}): {y:e} vs {:e}", g(*x));
            }
        }
    }

    /// Random arguments in [lo, hi), the ends, and every threshold's neighbours (a few ulps).
    fn args(lo: f64, hi: f64, edges: &[f64], n: usize) -> Vec<f64> {
        let mut rng = Stream::new(24, 7);
        let mut xs: Vec<f64> = (0..n).map(|_| rng.range(lo, hi)).collect();
        for &e in edges.iter().chain(&[lo, hi]) {
            for d in -4i64..=4 {
                let b = (e.to_bits() as i64 + d) as u64;
                let x = f64::from_bits(b);
                if x >= lo && x <= hi {
                    xs.push(x);
                }
            }
        }
        xs
    }

    /// The high-word thresholds of musl's cos, sincos and rem_pio2 as arguments.
    fn thresholds() -> Vec<f64> {
        [0x3e46_a09eu64, 0x3fe9_21fb, 0x3fe9_21fc, 0x3ff9_21fb, 0x3ff9_21fc, 0x4002_d97c, 0x4002_d97d, 0x4009_21fb, 0x4009_21fc,
            0x400f_6a7a, 0x400f_6a7b, 0x4012_d97c, 0x4012_d97d, 0x4015_fdbc, 0x4015_fdbd, 0x4019_21fb, 0x4019_21fc]
            .iter()
            .map(|h| f64::from_bits(h << 32))
            .collect()
    }

    #[test]
    fn ln_unit_is_libms_log() {
        // 1 - uniform: multiples of 2^-53 in (0, 1], and the powers of two down to 2^-53
        let mut rng = Stream::new(24, 1);
        let mut xs: Vec<f64> = (0..200_000).map(|_| 1.0 - rng.uniform()).collect();
        xs.extend((0..=53).map(|e| 2f64.powi(-e)));
        xs.extend(args(0.5, 1.0, &[std::f64::consts::FRAC_1_SQRT_2], 50_000));
        xs.extend(args(1e-9, 1e-3, &[], 20_000));
        same(&xs, ln_unit, math::ln, "ln");
    }

    #[test]
    fn cos_turn_is_libms_cos() {
        let tau = std::f64::consts::TAU;
        let mut rng = Stream::new(24, 2);
        let mut xs: Vec<f64> = (0..200_000).map(|_| tau * rng.uniform()).collect();
        xs.extend(args(0.0, tau, &thresholds(), 100_000));
        xs.extend([0.0, 1e-300, 1e-9, tau * (1.0 - f64::EPSILON / 2.0)]);
        same(&xs, cos_turn, math::cos, "cos");
    }

    #[test]
    fn sin_cos_heading_is_libms_sincos() {
        let pi = std::f64::consts::PI;
        let mut edges = thresholds();
        edges.extend(thresholds().iter().map(|x| -x));
        let mut xs = args(-pi, pi, &edges, 300_000);
        xs.extend([0.0, -0.0, 1e-300, -1e-300, 1e-9, -1e-9]);
        same(&xs, |a| sin_cos_heading(a).0, |x| math::sin_cos(x).0, "sin");
        same(&xs, |a| sin_cos_heading(a).1, |x| math::sin_cos(x).1, "cos");
    }
}

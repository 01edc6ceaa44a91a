//! `LANES` values of a transcendental function at once, with the very float operations of the
//! `libm` function that `common::math` calls (musl's `log`, `cos`, `sincos`), so the same bits:
//! each lane's branches become selects, and two lanes go through each SSE2 instruction (x86-64's
//! baseline: two.rs; elsewhere the same operations on pairs), four through each AVX2 one where
//! the CPU has it (four.rs, asked at run time). Only for the arguments the engine gives them (a
//! Box-Muller draw's, a heading's); a lane off the common path (a cancellation case of the
//! argument reduction, a tiny argument) is recomputed by `common::math`.
//!
//! IEEE 754 makes each addition, multiplication, division and square root exact-rounded the
//! same way in a SIMD lane as in a scalar register, and Rust never fuses them, so a lane gives
//! the bits of the scalar call (tests below, against `libm` itself, on every branch's range).

// musl's constants below keep all the digits musl writes
#![allow(clippy::excessive_precision)]

use crate::common::kinematics::{Kinematics, Pose};
use crate::common::math;
use crate::common::moves::Move;
use crate::common::trig::{C1, C2, C3, C4, C5, C6, PIO2_1, PIO2_1T, S1, S2, S3, S4, S5, S6};
use std::ops::{Add, Div, Mul, Sub};

mod arctan;
pub mod euler;
mod two;
#[cfg(target_arch = "x86_64")]
mod four;

/// A register of `WIDTH` f64 lanes and the operations the functions below make on it: IEEE 754's
/// arithmetic lane by lane, bit operations, comparisons into lane masks.
pub(crate) trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> {
    type Mask: Mask;
    const WIDTH: usize;
    fn load(a: &[f64], i: usize) -> Self;
    fn store(self, a: &mut [f64], i: usize);
    fn splat(c: f64) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// The sign bit alone.
    fn sign(self) -> Self;
    /// The bits or'ed with `b`'s.
    fn or(self, b: Self) -> Self;
    /// -self where `m`.
    fn neg_where(self, m: Self::Mask) -> Self;
    fn lt(self, b: Self) -> Self::Mask;
    fn ge(self, b: Self) -> Self::Mask;
    fn eq(self, b: Self) -> Self::Mask;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// 1.0 where `m`, else 0.0.
    fn one_where(m: Self::Mask) -> Self;
    /// log's reduction (see `ln_with`): the bits plus `add`, then (the exponent field as the
    /// double 2^52 + it, the mantissa with `hi` added).
    fn log_split(self, add: u64, hi: u64) -> (Self, Self);
    /// Lanes whose high word, sign cleared, is `hi` (for `any` only).
    fn high_word_is(self, hi: u32) -> Self::Mask;
}

/// A lane mask (all ones or all zeros per lane).
pub(crate) trait Mask: Copy {
    fn or(self, b: Self) -> Self;
    fn and(self, b: Self) -> Self;
    fn any(self) -> bool;
    /// `a` where `self`, else `b`.
    fn pick(self, a: Self, b: Self) -> Self;
}

/// Values per batch.
pub const LANES: usize = 8;

// musl's log constants (libm 0.2.16: log.rs), digit for digit (its literals, kept as written
// there: clippy's excessive_precision is allowed for them above); k_sin's, k_cos's and
// rem_pio2's are the scalar copies' (common/trig.rs)
const LN2_HI: f64 = 6.93147180369123816490e-01;
const LN2_LO: f64 = 1.90821492927058770002e-10;
const LG1: f64 = 6.666666666666735130e-01;
const LG2: f64 = 3.999999999940941908e-01;
const LG3: f64 = 2.857142874366239149e-01;
const LG4: f64 = 2.222219843214978396e-01;
const LG5: f64 = 1.818357216161805012e-01;
const LG6: f64 = 1.531383769920937332e-01;
const LG7: f64 = 1.479819860511658591e-01;

#[inline(always)]
fn k<L: Lane>(c: f64) -> L {
    L::splat(c)
}

/// The double whose high word is `hi`, low word 0: |x| < it is musl's `ix < hi` (ix the high
/// word of |x|), for finite x.
#[inline(always)]
fn word<L: Lane>(hi: u32) -> L {
    L::splat(f64::from_bits((hi as u64) << 32))
}

/// musl's `log(x)` for x in [2^-1022, 1] (normal, positive, at most 1: `1 - uniform`), each lane.
/// Its reduction to [sqrt(2)/2, sqrt(2)] on the 64-bit word (the high word's arithmetic, which
/// carries into nothing below), and k as a float from the exponent bits: (2^52 + biased) -
/// (2^52 + 0x3ff), exact.
#[inline(always)]
pub(crate) fn ln_with<L: Lane>(xs: &[f64; LANES]) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for i in (0..LANES).step_by(L::WIDTH) {
        let (e, x) = L::load(xs, i).log_split((0x3ff0_0000u64 - 0x3fe6_a09e) << 32, 0x3fe6_a09eu64 << 32);
        let dk = e - k::<L>(f64::from_bits(0x4330_0000_0000_0000 | 0x3ff));
        let f = x - k::<L>(1.0);
        let hfsq = k::<L>(0.5) * f * f;
        let s = f / (k::<L>(2.0) + f);
        let z = s * s;
        let w = z * z;
        let t1 = w * (k::<L>(LG2) + w * (k::<L>(LG4) + w * k::<L>(LG6)));
        let t2 = z * (k::<L>(LG1) + w * (k::<L>(LG3) + w * (k::<L>(LG5) + w * k::<L>(LG7))));
        let r = t2 + t1;
        (s * (hfsq + r) + dk * k::<L>(LN2_LO) - hfsq + f + dk * k::<L>(LN2_HI)).store(&mut out, i);
    }
    out
}

/// Box-Muller deviates from uniform pairs: sqrt(-2 ln(1 - u1)) cos(2 pi u2) (`navigation::gauss`),
/// each lane, given 1 - u1 and u2.
#[inline(always)]
pub(crate) fn box_muller_with<L: Lane>(one_less: &[f64; LANES], u2: &[f64; LANES]) -> [f64; LANES] {
    let mut turn = [0.0; LANES];
    for i in (0..LANES).step_by(L::WIDTH) {
        (k::<L>(std::f64::consts::TAU) * L::load(u2, i)).store(&mut turn, i);
    }
    let (l, c) = (ln_with::<L>(one_less), cos_with::<L>(&turn));
    let mut g = [0.0; LANES];
    for i in (0..LANES).step_by(L::WIDTH) {
        ((k::<L>(-2.0) * L::load(&l, i)).sqrt() * L::load(&c, i)).store(&mut g, i);
    }
    g
}

/// musl's `__sin(x, y, 1)`, `__cos(x, y)` and `__sin(x, 0, 0)` of a reduced argument (x, y).
#[inline(always)]
fn kernels<L: Lane>(x: L, y: L) -> (L, L, L) {
    let z = x * x;
    let w = z * z;
    let r = k::<L>(S2) + z * (k::<L>(S3) + z * k::<L>(S4)) + z * w * (k::<L>(S5) + z * k::<L>(S6));
    let v = z * x;
    let sin1 = x - ((z * (k::<L>(0.5) * y - v * r) - y) - v * k::<L>(S1));
    let sin0 = x + v * (k::<L>(S1) + z * r);
    let rc = z * (k::<L>(C1) + z * (k::<L>(C2) + z * k::<L>(C3))) + w * w * (k::<L>(C4) + z * (k::<L>(C5) + z * k::<L>(C6)));
    let hz = k::<L>(0.5) * z;
    let wc = k::<L>(1.0) - hz;
    let cos = wc + (((k::<L>(1.0) - wc) - hz) + (z * rc - x * y));
    (sin1, cos, sin0)
}

/// Lanes where musl's `cos`/`sincos` leaves the path of `reduce`: a tiny argument, a reduction
/// by its "medium" case (near a multiple of pi/2, where the simple one cancels), beyond 9 pi / 4.
#[inline(always)]
fn off_path<L: Lane>(x: L) -> L::Mask {
    let ax = x.abs();
    ax.lt(word::<L>(0x3e46_a09e))
        .or(ax.ge(word::<L>(0x401c_463c)))
        .or(x.high_word_is(0x3ff9_21fb))
        .or(x.high_word_is(0x4009_21fb))
        .or(x.high_word_is(0x4012_d97c))
        .or(x.high_word_is(0x4019_21fb))
}

/// musl's `rem_pio2(x)` for |x| up to 9 pi / 4 off its medium cases (`off_path`), with |x| <=
/// pi / 4 as m = 0 and (x, 0): m = |n| in 0..=4 as a float, and the reduced argument (y0, y1).
/// Its quadrant by the high word's thresholds (ix <= C is |x| < `word::<L>(C + 1)`), and x + m pi/2
/// as x - (-m pi/2) (the same rounding); m pi/2 as m * PIO2_1 in a register is the constant
/// musl folds (one rounded product either way).
#[inline(always)]
fn reduce<L: Lane>(x: L) -> (L, L, L) {
    let ax = x.abs();
    let m = L::one_where(ax.ge(word::<L>(0x3fe9_21fc)))
        + L::one_where(ax.ge(word::<L>(0x4002_d97d)))
        + L::one_where(ax.ge(word::<L>(0x400f_6a7b)))
        + L::one_where(ax.ge(word::<L>(0x4015_fdbd)));
    let n = m.or(x.sign());
    let (p, t) = (n * k::<L>(PIO2_1), n * k::<L>(PIO2_1T));
    let z = x - p;
    let y0 = z - t;
    let y1 = (z - y0) - t;
    let small = m.eq(k::<L>(0.0));
    (m, L::select(small, x, y0), L::select(small, k::<L>(0.0), y1))
}

/// musl's `cos(x)` for x in [0, 2 pi) (`TAU * uniform`), each lane.
#[inline(always)]
pub(crate) fn cos_with<L: Lane>(xs: &[f64; LANES]) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    let mut off = false;
    for i in (0..LANES).step_by(L::WIDTH) {
        let x = L::load(xs, i);
        let (m, y0, y1) = reduce(x);
        let (s, c, _) = kernels(y0, y1);
        // n & 3 (n = m >= 0): 0 and 4 cos, 1 -sin, 2 -cos, 3 sin
        let (one, two, three) = (m.eq(k::<L>(1.0)), m.eq(k::<L>(2.0)), m.eq(k::<L>(3.0)));
        L::select(one.or(three), s, c).neg_where(one.or(two)).store(&mut out, i);
        off |= off_path(x).any();
    }
    if off {
        patch(xs, &mut out, math::cos);
    }
    out
}

/// musl's `sincos(x)` for |x| <= pi (a wrapped heading), each lane: (sines, cosines).
#[inline(always)]
pub(crate) fn sin_cos_with<L: Lane>(xs: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let (mut sin, mut cos) = ([0.0; LANES], [0.0; LANES]);
    let mut off = false;
    for i in (0..LANES).step_by(L::WIDTH) {
        let x = L::load(xs, i);
        let (m, y0, y1) = reduce(x);
        let (s1, c, s0) = kernels(y0, y1);
        // |x| <= pi / 4 takes __sin(x, 0, 0), the reduced ones __sin(y0, y1, 1); then n & 3
        // (n = -m below 0): 0 (s, c), 1 (c, -s), 2 (-s, -c), 3 (-c, s)
        let s = L::select(m.eq(k::<L>(0.0)), s0, s1);
        let (one, two, three) = (m.eq(k::<L>(1.0)), m.eq(k::<L>(2.0)), m.eq(k::<L>(3.0)));
        let neg = x.lt(k::<L>(0.0));
        let swap = one.or(three);
        // q in {2, 3}: m 2 or 3 above 0, 1 or 2 below; q in {1, 2}: m 1 or 2 above, 2 or 3 below
        let (up, down) = (two.or(neg.pick(one, three)), two.or(neg.pick(three, one)));
        L::select(swap, c, s).neg_where(up).store(&mut sin, i);
        L::select(swap, s, c).neg_where(down).store(&mut cos, i);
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
        if off_path(two::V::splat(xs[i])).any() {
            out[i] = f(xs[i]);
        }
    }
}

/// The off-path lanes of a sincos batch recomputed by `math::sin_cos`.
#[cold]
#[inline(never)]
fn patch_pairs(xs: &[f64; LANES], sin: &mut [f64; LANES], cos: &mut [f64; LANES]) {
    for i in 0..LANES {
        if off_path(two::V::splat(xs[i])).any() {
            (sin[i], cos[i]) = math::sin_cos(xs[i]);
        }
    }
}

/// Whether batches go four lanes to an instruction here (AVX2): where they go two (SSE2), a
/// batch's sincos costs more than libm's for the values a caller would use of it (measured,
/// docs/performance.md), so `Nav::heading_sin_cos` predicts only here.
#[inline]
pub fn wide() -> bool {
    #[cfg(target_arch = "x86_64")]
    return four::avx2();
    #[cfg(not(target_arch = "x86_64"))]
    return false;
}

/// musl's `log(x)` for x in [2^-1022, 1], each lane (`ln_with`).
pub fn ln_unit(xs: &[f64; LANES]) -> [f64; LANES] {
    #[cfg(target_arch = "x86_64")]
    if four::avx2() {
        // SAFETY: the CPU has AVX2
        return unsafe { four::ln_unit(xs) };
    }
    ln_with::<two::V>(xs)
}

/// musl's `cos(x)` for x in [0, 2 pi), each lane (`cos_with`).
pub fn cos_turn(xs: &[f64; LANES]) -> [f64; LANES] {
    #[cfg(target_arch = "x86_64")]
    if four::avx2() {
        // SAFETY: the CPU has AVX2
        return unsafe { four::cos_turn(xs) };
    }
    cos_with::<two::V>(xs)
}

/// Box-Muller deviates, each lane (`box_muller_with`).
pub fn box_muller(one_less: &[f64; LANES], u2: &[f64; LANES]) -> [f64; LANES] {
    #[cfg(target_arch = "x86_64")]
    if four::avx2() {
        // SAFETY: the CPU has AVX2
        return unsafe { four::box_muller(one_less, u2) };
    }
    box_muller_with::<two::V>(one_less, u2)
}

/// musl's `sincos(x)` for |x| <= pi, each lane (`sin_cos_with`).
pub fn sin_cos_heading(xs: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    #[cfg(target_arch = "x86_64")]
    if four::avx2() {
        // SAFETY: the CPU has AVX2
        return unsafe { four::sin_cos_heading(xs) };
    }
    sin_cos_with::<two::V>(xs)
}

/// The move ends of `kin`'s `moves` (its response `law`), one a lane (`euler::ends_with`), four to an
/// instruction: None where the CPU has no AVX2.
pub(crate) fn ends<R: euler::Law>(kin: &Kinematics, law: &R, moves: &[Move; LANES], steps: &mut euler::Steps) -> Option<[Option<Pose>; LANES]> {
    #[cfg(target_arch = "x86_64")]
    if four::avx2() {
        // SAFETY: the CPU has AVX2
        return Some(unsafe { four::ends(kin, law, moves, steps) });
    }
    let _ = (kin, law, moves, steps);
    None
}

/// `ends` two lanes to an instruction (SSE2 on x86-64, pairs elsewhere): for tests.
pub(crate) fn ends_in_pairs<R: euler::Law>(kin: &Kinematics, law: &R, moves: &[Move; LANES]) -> [Option<Pose>; LANES] {
    euler::ends_with::<two::V, R>(kin, law, moves, &mut euler::Steps::default())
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

    /// Each way a batch is computed: as dispatched, two lanes, and four where the CPU has AVX2.
    fn ways() -> Vec<&'static str> {
        let mut w = vec!["dispatched", "two"];
        #[cfg(target_arch = "x86_64")]
        if four::avx2() {
            w.push("four");
        }
        w
    }

    fn ln_by(way: &str, a: &[f64; LANES]) -> [f64; LANES] {
        match way {
            "two" => ln_with::<two::V>(a),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `ways` lists four only where the CPU has AVX2
            "four" => unsafe { four::ln_unit(a) },
            _ => ln_unit(a),
        }
    }

    fn cos_by(way: &str, a: &[f64; LANES]) -> [f64; LANES] {
        match way {
            "two" => cos_with::<two::V>(a),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above
            "four" => unsafe { four::cos_turn(a) },
            _ => cos_turn(a),
        }
    }

    fn sin_cos_by(way: &str, a: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
        match way {
            "two" => sin_cos_with::<two::V>(a),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above
            "four" => unsafe { four::sin_cos_heading(a) },
            _ => sin_cos_heading(a),
        }
    }

    #[test]
    fn box_muller_is_gauss() {
        // navigation::gauss's deviates, the same uniforms in the same order, every way
        for way in ways() {
            let (mut a, mut b) = (Stream::new(24, 3), Stream::new(24, 3));
            for _ in 0..5_000 {
                let (mut u1, mut u2) = ([0.0; LANES], [0.0; LANES]);
                for i in 0..LANES {
                    u1[i] = 1.0 - a.uniform();
                    u2[i] = a.uniform();
                }
                let g = match way {
                    "two" => box_muller_with::<two::V>(&u1, &u2),
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: as above
                    "four" => unsafe { four::box_muller(&u1, &u2) },
                    _ => box_muller(&u1, &u2),
                };
                for x in g {
                    assert_eq!(x.to_bits(), crate::common::navigation::gauss(&mut b).to_bits(), "{way}");
                }
            }
        }
    }

    #[test]
    fn ln_unit_is_libms_log() {
        // 1 - uniform: multiples of 2^-53 in (0, 1], and the powers of two down to 2^-53
        let mut rng = Stream::new(24, 1);
        let mut xs: Vec<f64> = (0..200_000).map(|_| 1.0 - rng.uniform()).collect();
        xs.extend((0..=53).map(|e| 2f64.powi(-e)));
        xs.extend(args(0.5, 1.0, &[std::f64::consts::FRAC_1_SQRT_2], 50_000));
        xs.extend(args(1e-9, 1e-3, &[], 20_000));
        for way in ways() {
            same(&xs, |a| ln_by(way, a), math::ln, way);
        }
    }

    #[test]
    fn cos_turn_is_libms_cos() {
        let tau = std::f64::consts::TAU;
        let mut rng = Stream::new(24, 2);
        let mut xs: Vec<f64> = (0..200_000).map(|_| tau * rng.uniform()).collect();
        xs.extend(args(0.0, tau, &thresholds(), 100_000));
        xs.extend([0.0, 1e-300, 1e-9, tau * (1.0 - f64::EPSILON / 2.0)]);
        for way in ways() {
            same(&xs, |a| cos_by(way, a), math::cos, way);
        }
    }

    #[test]
    fn sin_cos_heading_is_libms_sincos() {
        let pi = std::f64::consts::PI;
        let mut edges = thresholds();
        edges.extend(thresholds().iter().map(|x| -x));
        let mut xs = args(-pi, pi, &edges, 300_000);
        xs.extend([0.0, -0.0, 1e-300, -1e-300, 1e-9, -1e-9]);
        for way in ways() {
            same(&xs, |a| sin_cos_by(way, a).0, |x| math::sin_cos(x).0, way);
            same(&xs, |a| sin_cos_by(way, a).1, |x| math::sin_cos(x).1, way);
        }
    }
}

//! libm's `atan` and `tan` (common/trig.rs's inlined copies, `atan_near` and `tan_near`) each lane,
//! for the steered model's moves in lanes (euler.rs): the same operations on each lane's value,
//! the branches on the argument's size made selects, so the same bits; with the lanes where the
//! copy is Some (the argument within its range).

use super::{word, Lane, Mask};
use crate::common::trig::{AT, ATANHI, ATANLO, TAN};

/// Each of `k`'s values four times (a register's worth of lanes). The polynomials' coefficients
/// are loaded from these through an opaque reference (`black_box`): as constants LLVM
/// broadcast each afresh at every step (AVX2 has no broadcast operand, and the step's values
/// fill the registers), 46 of the steered step's 207 instructions; loaded, they are the
/// arithmetic's operands (steered 1320.1 -> 1274.3 instructions per vehicle-step).
const fn splats<const N: usize>(k: [f64; N]) -> [[f64; 4]; N] {
    let mut out = [[0.0; 4]; N];
    let mut i = 0;
    while i < N {
        out[i] = [k[i]; 4];
        i += 1;
    }
    out
}
static AT4: [[f64; 4]; 11] = splats(AT);
static TAN4: [[f64; 4]; 13] = splats(TAN);

/// `trig::atan_near(x)` each lane: (atan x, the lanes where it is Some: 2^-27 <= |x| < 2^66).
#[inline(always)]
pub(crate) fn atan_near<L: Lane>(x: L) -> (L, L::Mask) {
    let c = L::splat;
    let a = x.abs();
    let ok = a.ge(word(0x3e40_0000)).and(a.lt(word(0x4410_0000)));
    // the argument's reduction by its size: below 7/16 none (id -1), then (2a - 1) / (2 + a),
    // (a - 1) / (a + 1), (a - 1.5) / (1 + 1.5 a) and -1 / a (ids 0 to 3), one division
    let (small, id0, id1, id2) = (a.lt(word(0x3fdc_0000)), a.lt(word(0x3fe6_0000)), a.lt(word(0x3ff3_0000)), a.lt(word(0x4003_8000)));
    let num = L::select(id0, c(2.0) * a - c(1.0), L::select(id1, a - c(1.0), L::select(id2, a - c(1.5), c(-1.0))));
    let den = L::select(id0, c(2.0) + a, L::select(id1, a + c(1.0), L::select(id2, c(1.0) + c(1.5) * a, a)));
    let x1 = L::select(small, x, num / den);
    let z = x1 * x1;
    let w = z * z;
    let t = std::hint::black_box(&AT4);
    let at = |i: usize| L::load(&t[i], 0);
    let s1 = z * (at(0) + w * (at(2) + w * (at(4) + w * (at(6) + w * (at(8) + w * at(10))))));
    let s2 = w * (at(1) + w * (at(3) + w * (at(5) + w * (at(7) + w * at(9)))));
    let xs = x1 * (s1 + s2);
    let pick = |t: &[f64; 4]| L::select(id0, c(t[0]), L::select(id1, c(t[1]), L::select(id2, c(t[2]), c(t[3]))));
    let reduced = (pick(&ATANHI) - (xs - pick(&ATANLO) - x1)).neg_where(x.lt(c(0.0)));
    (L::select(small, x1 - xs, reduced), ok)
}

/// `trig::tan_near(x)` each lane: (tan x, the lanes where it is Some: 2^-27 <= |x| < 0.6744).
#[inline(always)]
pub(crate) fn tan_near<L: Lane>(x: L) -> (L, L::Mask) {
    let c = L::splat;
    let a = x.abs();
    let ok = a.ge(word(0x3e40_0000)).and(a.lt(word(0x3fe5_9428)));
    let y = c(0.0);
    let z = x * x;
    let w = z * z;
    let tt = std::hint::black_box(&TAN4);
    let tn = |i: usize| L::load(&tt[i], 0);
    let r = tn(1) + w * (tn(3) + w * (tn(5) + w * (tn(7) + w * (tn(9) + w * tn(11)))));
    let v = z * (tn(2) + w * (tn(4) + w * (tn(6) + w * (tn(8) + w * (tn(10) + w * tn(12))))));
    let s = z * x;
    let r = y + z * (s * (r + v) + y) + s * tn(0);
    (x + r, ok)
}

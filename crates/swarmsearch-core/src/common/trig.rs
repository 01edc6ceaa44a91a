//! Inlinable copies of the `libm` crate's (musl's, FreeBSD's) `sincos`, `atan` and `tan` for the
//! kinematics' hot loop (issue #24): the same operations in the same order on the same constants,
//! so the same bits, for the arguments the loop gives them (a heading, |x| <= 5 pi / 4 but near
//! pi / 2 and pi; a steering angle below 0.6744); every other argument goes to `libm` itself.
//! Inlined into the Euler loop, the calls, their spills and the kernels' repeated x * x go, and
//! the sines and cosines of a move's steps are computed together, vectorised. tests/trig.rs
//! compares the bits with `libm`'s on millions of arguments.

// libm-0.2.16/src/math/k_sin.rs (the bits its comments give)
pub(crate) const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549); // -1.66666666666666324348e-01
pub(crate) const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6); // 8.33333333332248946124e-03
pub(crate) const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5); // -1.98412698298579493134e-04
pub(crate) const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d); // 2.75573137070700676789e-06
pub(crate) const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb); // -2.50507602534068634195e-08
pub(crate) const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c); // 1.58969099521155010221e-10
// libm-0.2.16/src/math/k_cos.rs
pub(crate) const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c); // 4.16666666666666019037e-02
pub(crate) const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177); // -1.38888888888741095749e-03
pub(crate) const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590); // 2.48015872894767294178e-05
pub(crate) const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad); // -2.75573143513906633035e-07
pub(crate) const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4); // 2.08757232129817482790e-09
pub(crate) const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4); // -1.13596475577881948265e-11
// libm-0.2.16/src/math/rem_pio2.rs
pub(crate) const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000); // 1.57079632673412561417e+00
pub(crate) const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331); // 6.07710050650619224932e-11

/// `libm::sincos(x)`, out of line (the arguments the inlined copy leaves to it).
#[cold]
#[inline(never)]
fn sincos_libm(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// `k_sin(x, y, iy)` and `k_cos(x, y)` of one reduced argument: their polynomials share x * x.
#[inline(always)]
fn kernels(x: f64, y: f64, reduced: bool) -> (f64, f64) {
    let z = x * x;
    let w = z * z;
    let rs = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    let s = if reduced { x - ((z * (0.5 * y - v * rs) - y) - v * S1) } else { x + v * (S1 + z * rs) };
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w + (((1.0 - w) - hz) + (z * rc - x * y));
    (s, c)
}

/// `libm::sincos(x)`, the same bits, inlined.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    if ix <= 0x3fe9_21fb {
        // |x| ~<= pi/4: no reduction (below 2^-27 sqrt 2 libm returns (x, 1) and raises inexact)
        if ix < 0x3e46_a09e {
            return sincos_libm(x);
        }
        return kernels(x, 0.0, false);
    }
    // |x| ~<= 5pi/4 but ~= pi/2 or pi (rem_pio2's medium case): one subtraction of n pi/2
    if ix > 0x400f_6a7a || (ix & 0xfffff) == 0x921fb {
        return sincos_libm(x);
    }
    let neg = x.is_sign_negative();
    if ix <= 0x4002_d97c {
        // n = +-1
        let (y0, y1) = if !neg {
            let z = x - PIO2_1;
            let y0 = z - PIO2_1T;
            (y0, (z - y0) - PIO2_1T)
        } else {
            let z = x + PIO2_1;
            let y0 = z + PIO2_1T;
            (y0, (z - y0) + PIO2_1T)
        };
        let (s, c) = kernels(y0, y1, true);
        if !neg { (c, -s) } else { (-c, s) }
    } else {
        // n = +-2
        let (y0, y1) = if !neg {
            let z = x - 2.0 * PIO2_1;
            let y0 = z - 2.0 * PIO2_1T;
            (y0, (z - y0) - 2.0 * PIO2_1T)
        } else {
            let z = x + 2.0 * PIO2_1;
            let y0 = z + 2.0 * PIO2_1T;
            (y0, (z - y0) + 2.0 * PIO2_1T)
        };
        let (s, c) = kernels(y0, y1, true);
        (-s, -c)
    }
}

/// |x| from which `sin_cos` reduces (high word above 0x3fe921fb), n = +-1 then n = +-2
/// (above 0x4002d97c), and the bounds of what `sin_cos_all` computes itself: from 2^-27 sqrt 2
/// (high word 0x3e46a09e) to below 5 pi / 4 (high word 0x400f6a7b), less the medium case's
/// high words 0x3ff921fb and 0x400921fb. (For |x| >= 0, a high word <= h is |x| < (h + 1) << 32.)
const REDUCE: f64 = f64::from_bits(0x3fe9_21fc << 32);
const TWO: f64 = f64::from_bits(0x4002_d97d << 32);
const TINY: f64 = f64::from_bits(0x3e46_a09e << 32);
const HUGE: f64 = f64::from_bits(0x400f_6a7b << 32);
const MEDIUM: [(f64, f64); 2] = [
    (f64::from_bits(0x3ff9_21fb << 32), f64::from_bits(0x3ff9_21fc << 32)),
    (f64::from_bits(0x4009_21fb << 32), f64::from_bits(0x4009_21fc << 32)),
];

/// Whether `sin_cos` takes x to its own reduction or none (not to `libm`): without branches.
#[inline(always)]
#[allow(clippy::manual_range_contains)] // & on both ends, not &&: no branch
fn regular(x: f64) -> bool {
    let a = x.abs();
    (a >= TINY) & (a < HUGE) & !((a >= MEDIUM[0].0) & (a < MEDIUM[0].1)) & !((a >= MEDIUM[1].0) & (a < MEDIUM[1].1))
}

/// `sin_cos(x)` for a regular x without branches, so that a loop over many x is vectorised: the
/// same operations on each x as `sin_cos` (the reduction's x + c as x - (-c), the same sum; the
/// unreduced argument's y0 = x - 0 = x and y1 = (x - x) - 0 = +0, `sin_cos`'s own).
#[inline(always)]
fn sin_cos_regular(x: f64) -> (f64, f64) {
    let a = x.abs();
    let (reduced, two, neg) = (a >= REDUCE, a >= TWO, x < 0.0);
    let k = if two { 2.0 * PIO2_1 } else if reduced { PIO2_1 } else { 0.0 };
    let kt = if two { 2.0 * PIO2_1T } else if reduced { PIO2_1T } else { 0.0 };
    let (k, kt) = if neg { (-k, -kt) } else { (k, kt) };
    let z0 = x - k;
    let y0 = z0 - kt;
    let y = (z0 - y0) - kt;
    let (s, c) = kernels(y0, y, reduced);
    // the quadrant n (0, 1, 2 or 3 = -1): sin is s, c, -s, -c and cos c, -s, -c, s
    let odd = reduced & !two;
    let (a, b) = if odd { (c, s) } else { (s, c) };
    let flip_s = two | (odd & neg);
    let flip_c = two | (odd & !neg);
    (if flip_s { -a } else { a }, if flip_c { -b } else { b })
}

/// `sin_cos` of each of `x`, into `s` and `c`: without branches (vectorised), then again one by
/// one if any x was not regular.
#[inline(always)]
pub fn sin_cos_all<const N: usize>(x: &[f64; N], s: &mut [f64; N], c: &mut [f64; N]) {
    let mut irregular = false;
    for i in 0..N {
        irregular |= !regular(x[i]);
        (s[i], c[i]) = sin_cos_regular(x[i]);
    }
    if irregular {
        for i in 0..N {
            (s[i], c[i]) = sin_cos(x[i]);
        }
    }
}

// libm-0.2.16/src/math/atan.rs, ATANHI
pub(crate) const ATANHI: [f64; 4] = [
    f64::from_bits(0x3fdd_ac67_0561_bb4f), // 4.63647609000806093515e-01
    f64::from_bits(0x3fe9_21fb_5444_2d18), // 7.85398163397448278999e-01
    f64::from_bits(0x3fef_730b_d281_f69b), // 9.82793723247329054082e-01
    f64::from_bits(0x3ff9_21fb_5444_2d18), // 1.57079632679489655800e+00
];
// libm-0.2.16/src/math/atan.rs, ATANLO
pub(crate) const ATANLO: [f64; 4] = [
    f64::from_bits(0x3c7a_2b7f_222f_65e2), // 2.26987774529616870924e-17
    f64::from_bits(0x3c81_a626_3314_5c07), // 3.06161699786838301793e-17
    f64::from_bits(0x3c70_0788_7af0_cbbd), // 1.39033110312309984516e-17
    f64::from_bits(0x3c91_a626_3314_5c07), // 6.12323399573676603587e-17
];
// libm-0.2.16/src/math/atan.rs, AT
pub(crate) const AT: [f64; 11] = [
    f64::from_bits(0x3fd5_5555_5555_550d), // 3.33333333333329318027e-01
    f64::from_bits(0xbfc9_9999_9998_ebc4), // -1.99999999998764832476e-01
    f64::from_bits(0x3fc2_4924_9200_83ff), // 1.42857142725034663711e-01
    f64::from_bits(0xbfbc_71c6_fe23_1671), // -1.11111104054623557880e-01
    f64::from_bits(0x3fb7_45cd_c54c_206e), // 9.09088713343650656196e-02
    f64::from_bits(0xbfb3_b0f2_af74_9a6d), // -7.69187620504482999495e-02
    f64::from_bits(0x3fb1_0d66_a0d0_3d51), // 6.66107313738753120669e-02
    f64::from_bits(0xbfad_de2d_52de_fd9a), // -5.83357013379057348645e-02
    f64::from_bits(0x3fa9_7b4b_2476_0deb), // 4.97687799461593236017e-02
    f64::from_bits(0xbfa2_b444_2c6a_6c2f), // -3.65315727442169155270e-02
    f64::from_bits(0x3f90_ad3a_e322_da11), // 1.62858201153657823623e-02
];
// libm-0.2.16/src/math/k_tan.rs, T
pub(crate) const TAN: [f64; 13] = [
    f64::from_bits(0x3fd5_5555_5555_5563), // 3.33333333333334091986e-01
    f64::from_bits(0x3fc1_1111_1110_fe7a), // 1.33333333333201242699e-01
    f64::from_bits(0x3fab_a1ba_1bb3_41fe), // 5.39682539762260521377e-02
    f64::from_bits(0x3f96_64f4_8406_d637), // 2.18694882948595424599e-02
    f64::from_bits(0x3f82_26e3_e96e_8493), // 8.86323982359930005737e-03
    f64::from_bits(0x3f6d_6d22_c956_0328), // 3.59207910759131235356e-03
    f64::from_bits(0x3f57_dbc8_fee0_8315), // 1.45620945432529025516e-03
    f64::from_bits(0x3f43_44d8_f2f2_6501), // 5.88041240820264096874e-04
    f64::from_bits(0x3f30_26f7_1a8d_1068), // 2.46463134818469906812e-04
    f64::from_bits(0x3f14_7e88_a037_92a6), // 7.81794442939557092300e-05
    f64::from_bits(0x3f12_b80f_32f0_a7e9), // 7.14072491382608190305e-05
    f64::from_bits(0xbef3_75cb_db60_5373), // -1.85586374855275456654e-05
    f64::from_bits(0x3efb_2a70_74bf_7ad4), // 2.59073051863633712884e-05
];

#[cold]
#[inline(never)]
fn atan_libm(x: f64) -> f64 {
    libm::atan(x)
}

#[cold]
#[inline(never)]
fn tan_libm(x: f64) -> f64 {
    libm::tan(x)
}

/// `libm::atan(x)`, the same bits, inlined.
#[inline(always)]
pub fn atan(x: f64) -> f64 {
    match atan_near(x) {
        Some(a) => a,
        None => atan_libm(x),
    }
}

/// `libm::atan(x)` for 2^-27 <= |x| < 2^66 (libm-0.2.16/src/math/atan.rs), without a call:
/// else None.
#[inline(always)]
pub fn atan_near(x: f64) -> Option<f64> {
    let ix = (x.to_bits() >> 32) as u32;
    let sign = ix >> 31;
    let ix = ix & 0x7fff_ffff;
    // |x| >= 2^66 or NaN, and |x| < 2^-27: libm's own branches
    if !(0x3e40_0000..0x4410_0000).contains(&ix) {
        return None;
    }
    let mut x = x;
    let id = if ix < 0x3fdc_0000 {
        // |x| < 0.4375
        -1
    } else {
        x = x.abs();
        if ix < 0x3ff3_0000 {
            if ix < 0x3fe6_0000 {
                // 7/16 <= |x| < 11/16
                x = (2. * x - 1.) / (2. + x);
                0
            } else {
                // 11/16 <= |x| < 19/16
                x = (x - 1.) / (x + 1.);
                1
            }
        } else if ix < 0x4003_8000 {
            // |x| < 2.4375
            x = (x - 1.5) / (1. + 1.5 * x);
            2
        } else {
            // 2.4375 <= |x| < 2^66
            x = -1. / x;
            3
        }
    };
    let z = x * x;
    let w = z * z;
    // s1 = z (AT[0] + w (AT[2] + ... w AT[10])) and s2 = w (AT[1] + w (AT[3] + ... w AT[9])),
    // their last four steps side by side (the same operations, so that they are vectorised)
    let (s1, s2) = atan_polys(z, w);
    if id < 0 {
        return Some(x - x * (s1 + s2));
    }
    let id = id as usize;
    let z = ATANHI[id] - (x * (s1 + s2) - ATANLO[id] - x);
    Some(if sign != 0 { -z } else { z })
}

/// atan's s1 = z (AT[0] + w (AT[2] + ... w AT[10])) and s2 = w (AT[1] + w (AT[3] + ... w AT[9])),
/// their last four steps side by side in one register (the same operations on each lane).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn atan_polys(z: f64, w: f64) -> (f64, f64) {
    use std::arch::x86_64::{_mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set1_pd, _mm_set_pd, _mm_unpackhi_pd};
    // (_mm_set_pd takes the high lane first: lane 0 is s1's, lane 1 s2's)
    // SAFETY: SSE2 is part of x86-64
    unsafe {
        let wv = _mm_set1_pd(w);
        let mut p = _mm_set_pd(AT[9], AT[8] + w * AT[10]);
        for (c1, c2) in [(AT[6], AT[7]), (AT[4], AT[5]), (AT[2], AT[3]), (AT[0], AT[1])] {
            p = _mm_add_pd(_mm_set_pd(c2, c1), _mm_mul_pd(wv, p));
        }
        let s = _mm_mul_pd(_mm_set_pd(w, z), p);
        (_mm_cvtsd_f64(s), _mm_cvtsd_f64(_mm_unpackhi_pd(s, s)))
    }
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn atan_polys(z: f64, w: f64) -> (f64, f64) {
    (z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10]))))), w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9])))))
}

/// `libm::tan(x)`, the same bits, inlined.
#[inline(always)]
pub fn tan(x: f64) -> f64 {
    match tan_near(x) {
        Some(t) => t,
        None => tan_libm(x),
    }
}

/// `libm::tan(x)` for 2^-27 <= |x| < 0.6744 (tan.rs, then k_tan.rs with y = 0, odd = 0 and
/// not `big`), without a call: else None.
#[inline(always)]
pub fn tan_near(x: f64) -> Option<f64> {
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    if !(0x3e40_0000..0x3fe5_9428).contains(&ix) {
        return None;
    }
    let y = 0.0;
    let z = x * x;
    let w = z * z;
    let r = TAN[1] + w * (TAN[3] + w * (TAN[5] + w * (TAN[7] + w * (TAN[9] + w * TAN[11]))));
    let v = z * (TAN[2] + w * (TAN[4] + w * (TAN[6] + w * (TAN[8] + w * (TAN[10] + w * TAN[12])))));
    let s = z * x;
    let r = y + z * (s * (r + v) + y) + s * TAN[0];
    Some(x + r)
}

//! The inlined trigonometry of the kinematics' Euler loop (common/trig.rs: sincos one by one and
//! vectorised, atan, tan) gives the `libm` crate's bits (issue #24: a speed-up, not a change of
//! results): on millions of arguments, on every branch's edges ulp by ulp, and on the arguments
//! it leaves to `libm`.

use swarmsearch_core::common::math;

fn same(x: f64) {
    let (s, c) = math::sin_cos_inline(x);
    let (ls, lc) = math::sin_cos(x);
    assert_eq!((s.to_bits(), c.to_bits()), (ls.to_bits(), lc.to_bits()), "sin_cos({x:e}) = ({s:e}, {c:e}), libm ({ls:e}, {lc:e})");
    // and vectorised, alone and among regular arguments
    let mut v = [x, 0.3, -2.0, 1.0, -0.7, 3.0, 2.2, -1.3];
    same_each(&v);
    v.rotate_left(3);
    same_each(&v);
}

fn same_each(x: &[f64; 8]) {
    let (mut s, mut c) = ([0.0; 8], [0.0; 8]);
    math::sin_cos_each(x, &mut s, &mut c);
    for i in 0..8 {
        let (ls, lc) = math::sin_cos(x[i]);
        assert_eq!((s[i].to_bits(), c[i].to_bits()), (ls.to_bits(), lc.to_bits()), "sin_cos_each at {:e}", x[i]);
    }
}

/// x and the `n` doubles either side of it.
fn around(x: f64, n: i64) {
    for k in -n..=n {
        let b = x.to_bits() as i64 + k;
        same(f64::from_bits(b as u64));
        same(-f64::from_bits(b as u64));
    }
}

#[test]
fn sin_cos_has_libms_bits_on_headings() {
    // a fixed-seed xorshift: 4 million arguments over (-4.5, 4.5), beyond a heading's (-pi, pi]
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    for _ in 0..4_000_000 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        same((s >> 11) as f64 / (1u64 << 53) as f64 * 9.0 - 4.5);
    }
    // small headings, decade by decade down to the subnormals
    let mut x = 1.0f64;
    while x > 1e-310 {
        around(x, 50);
        x *= 0.37;
    }
}

#[test]
fn sin_cos_has_libms_bits_on_every_edge() {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    // the thresholds on the high word (2^-27 sqrt 2, pi/4, 3pi/4, 5pi/4) and the arguments
    // near pi/2 and pi that libm reduces in its medium case
    for hi in [0x3e46_a09eu64, 0x3fe9_21fb, 0x3fe9_21fc, 0x4002_d97c, 0x4002_d97d, 0x400f_6a7a, 0x400f_6a7b] {
        around(f64::from_bits(hi << 32), 2000);
        around(f64::from_bits((hi << 32) - 1), 10);
    }
    for x in [FRAC_PI_4, FRAC_PI_2, 3.0 * FRAC_PI_4, PI, 5.0 * FRAC_PI_4, 1.5 * PI, 2.0 * PI] {
        around(x, 5000);
    }
    for x in [0.0, -0.0, f64::MIN_POSITIVE, 1e-300, 1e300, 1e22, f64::MAX, f64::INFINITY, -f64::INFINITY, f64::NAN] {
        same(x);
    }
}

fn same_atan_tan(x: f64) {
    for x in [x, -x] {
        let (a, la) = (math::atan_inline(x), math::atan(x));
        assert_eq!(a.to_bits(), la.to_bits(), "atan({x:e}) = {a:e}, libm {la:e}");
        let (t, lt) = (math::tan_inline(x), math::tan(x));
        assert_eq!(t.to_bits(), lt.to_bits(), "tan({x:e}) = {t:e}, libm {lt:e}");
    }
}

#[test]
fn atan_and_tan_have_libms_bits() {
    let mut s: u64 = 0x1234_5678_9abc_def1;
    for _ in 0..2_000_000 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        let u = (s >> 11) as f64 / (1u64 << 53) as f64;
        // over (-3, 3) (steering angles, their tangents) and over magnitudes 1e-12 to 1e22
        same_atan_tan(u * 6.0 - 3.0);
        same_atan_tan(math::powf(10.0, u * 34.0 - 12.0));
    }
    // each branch's edge on the high word, ulp by ulp
    for hi in [0x3e40_0000u64, 0x3fdc_0000, 0x3fe5_9428, 0x3fe6_0000, 0x3fe9_21fb, 0x3fe9_21fc, 0x3ff3_0000, 0x4003_8000, 0x4410_0000] {
        for k in -300i64..=300 {
            same_atan_tan(f64::from_bits(((hi << 32) as i64 + k) as u64));
        }
    }
    for x in [0.0, f64::MIN_POSITIVE, 1e-310, 1e300, f64::MAX, f64::INFINITY, f64::NAN] {
        same_atan_tan(x);
    }
}

//! The engine's transcendental functions, in one place and in pure Rust (the `libm` crate, a port of
//! musl's), so that a result's bits depend on neither the C library nor the CPU it dispatches for:
//! the same scenario and seed give the same bits on any Linux, on macOS, on Windows and on a Dask
//! worker of another make. Rust never fuses a multiply and an add on its own, so these give the same
//! bits with and without FMA. docs/performance.md says why `libm` and not a correctly rounded library.
//! `sqrt`, `abs`, `floor` and the like stay on `f64`: IEEE 754 makes them exact everywhere.

#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x), one argument reduction for both.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// `sin_cos`, the same bits, inlined into a hot loop (common/trig.rs).
#[inline(always)]
pub fn sin_cos_inline(x: f64) -> (f64, f64) {
    super::trig::sin_cos(x)
}

/// `atan`, the same bits, inlined into a hot loop (common/trig.rs).
#[inline(always)]
pub fn atan_inline(x: f64) -> f64 {
    super::trig::atan(x)
}

/// `tan`, the same bits, inlined into a hot loop (common/trig.rs).
#[inline(always)]
pub fn tan_inline(x: f64) -> f64 {
    super::trig::tan(x)
}

/// `sin_cos` of each of `x`, into `s` and `c`, the same bits, inlined and vectorised (common/trig.rs).
#[inline(always)]
pub fn sin_cos_each<const N: usize>(x: &[f64; N], s: &mut [f64; N], c: &mut [f64; N]) {
    super::trig::sin_cos_all(x, s, c)
}

#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::disallowed_methods)] // the C library is the yardstick here
    fn agrees_with_the_c_library_to_an_ulp_or_two() {
        let mut x = -3.1_f64;
        while x < 3.2 {
            let (s, c) = sin_cos(x);
            assert_eq!((s, c), (sin(x), cos(x)), "sincos({x}) must equal (sin, cos)");
            for (ours, std) in [(s, x.sin()), (c, x.cos()), (atan2(x, 0.7), x.atan2(0.7)), (hypot(x, 0.7), x.hypot(0.7)),
                (exp(x), x.exp()), (ln(x.abs() + 1e-3), (x.abs() + 1e-3).ln()), (tan(0.45 * x), (0.45 * x).tan()), (atan(x), x.atan())]
            {
                assert!((ours - std).abs() <= 2.0 * f64::EPSILON * std.abs().max(f64::MIN_POSITIVE), "{ours} vs {std} at {x}");
            }
            x += 0.001;
        }
    }
}

//! Cost per call (2·10⁶ arguments in [-3.1, 3.2], ten passes) of sin+cos, atan2, hypot, exp, ln,
//! tan and atan from the C library (std), the libm crate and core-math; `bits` hashes libm's
//! results on 10⁶ arguments, to compare builds with and without FMA.
use std::hint::black_box;
use std::time::Instant;
fn args(n: usize) -> Vec<f64> { let mut s = 0x9E3779B97F4A7C15u64; (0..n).map(|_| { s ^= s << 13; s ^= s >> 7; s ^= s << 17; -3.1 + 6.3 * ((s >> 11) as f64 / (1u64 << 53) as f64) }).collect() }
macro_rules! bench { ($name:expr, $xs:expr, $f:expr) => {{
  let xs = $xs; let t = Instant::now(); let mut acc = 0.0f64;
  for _ in 0..10 { for &x in xs.iter() { acc += $f(black_box(x)); } }
  let ns = t.elapsed().as_secs_f64() * 1e9 / (10.0 * xs.len() as f64);
  println!("{:28} {:6.2} ns/call  (acc {:e})", $name, ns, acc); }}}
fn main() {
  let mode = std::env::args().nth(1).unwrap_or_default();
  let xs = args(2_000_000);
  let pos: Vec<f64> = xs.iter().map(|x| x.abs() + 1e-3).collect();
  if mode == "bits" {
    // hash of libm results on 1e6 args for every function used
    let mut h = 0u64;
    for (i, &x) in xs.iter().take(1_000_000).enumerate() {
      let y = pos[i];
      let (s, c) = libm::sincos(x);
      for v in [libm::sin(x), libm::cos(x), s, c, libm::tan(x*0.45), libm::atan(x*7.0), libm::atan2(x, y - 1.5), libm::exp(x*3.0), libm::log(y), libm::hypot(x, y)] {
        h = h.rotate_left(5) ^ v.to_bits(); h = h.wrapping_mul(0x100000001b3);
      }
    }
    println!("libm bits hash {:016x}", h); return;
  }
  bench!("std sin+cos (sin_cos)", &xs, |x: f64| { let (s, c) = x.sin_cos(); s + c });
  bench!("libm sincos", &xs, |x: f64| { let (s, c) = libm::sincos(x); s + c });
  bench!("libm sin + libm cos", &xs, |x: f64| libm::sin(x) + libm::cos(x));
  bench!("core-math sin + cos", &xs, |x: f64| core_math::sin(x) + core_math::cos(x));
  bench!("std atan2", &xs, |x: f64| x.atan2(0.7));
  bench!("libm atan2", &xs, |x: f64| libm::atan2(x, 0.7));
  bench!("core-math atan2", &xs, |x: f64| core_math::atan2(x, 0.7));
  bench!("std hypot", &xs, |x: f64| x.hypot(0.7));
  bench!("libm hypot", &xs, |x: f64| libm::hypot(x, 0.7));
  bench!("core-math hypot", &xs, |x: f64| core_math::hypot(x, 0.7));
  bench!("std exp", &xs, |x: f64| x.exp());
  bench!("libm exp", &xs, |x: f64| libm::exp(x));
  bench!("core-math exp", &xs, |x: f64| core_math::exp(x));
  bench!("std ln", &pos, |x: f64| x.ln());
  bench!("libm log", &pos, |x: f64| libm::log(x));
  bench!("core-math log", &pos, |x: f64| core_math::log(x));
  bench!("std tan", &xs, |x: f64| (0.45*x).tan());
  bench!("libm tan", &xs, |x: f64| libm::tan(0.45*x));
  bench!("std atan", &xs, |x: f64| x.atan());
  bench!("libm atan", &xs, |x: f64| libm::atan(x));
}

//! Navigation error (IV; appendix C's `gps_vh_err`): what a vehicle believes of its position and
//! heading. "Relatively precise or poor heading control is modeled by an additive random bias to
//! the compass output as it is used in the control command computation"; position fixes are
//! "corrupted by additive random bias where the spectral characteristics of known DGPS errors are
//! used" — here either the program's bounded Gaussian (a fresh draw every fix) or a first-order
//! Gauss-Markov process (exponential autocorrelation, time constant tau).
//!
//! The vehicle steers by what it believes; sensing and metrics use the truth. All randomness is
//! drawn from the vehicle's own navigation streams (`Stream::fork`: one for the compass, one for
//! the position fixes), never from the replication's stream, so that a scenario with no error
//! reproduces every earlier result bit for bit.

use crate::common::kinematics::wrap;
use crate::common::lanes::{self, LANES};
use crate::common::math;
use crate::common::rng::Stream;
use std::cell::RefCell;
use serde::Serialize;

/// How DGPS position fixes are corrupted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gps {
    /// Perfect position fixes (the default).
    None,
    /// Independent each second: Gaussian with s.d. `gps_sigma_m`, redrawn until within
    /// `gps_bound_m` (appendix C, gps_vh_err: randn() redrawn while |err| > 1, times 0.14 m).
    Bounded,
    /// First-order Gauss-Markov on each axis: s.d. `gps_sigma_m`, autocorrelation exp(-dt/tau).
    GaussMarkov,
}

/// The `[navigation]` section.
#[derive(Debug, Clone, Serialize)]
pub struct NavigationSpec {
    pub gps: Gps,
    pub gps_sigma_m: f64,
    pub gps_bound_m: f64,
    pub gps_tau_s: f64,
    /// S.d. of a per-vehicle constant compass bias, drawn at the start, degrees.
    pub compass_bias_deg: f64,
    /// S.d. of a first-order Gauss-Markov compass error, degrees.
    pub compass_noise_deg: f64,
    pub compass_tau_s: f64,
}

impl NavigationSpec {
    /// Whether any navigation error is set.
    pub fn any_error(&self) -> bool {
        self.gps != Gps::None || self.compass_bias_deg > 0.0 || self.compass_noise_deg > 0.0
    }
}

/// A standard normal deviate (Box-Muller; two uniforms per value, the second discarded so that
/// a draw's stream use does not depend on what came before).
pub fn gauss(rng: &mut Stream) -> f64 {
    let u1 = 1.0 - rng.uniform(); // (0, 1]
    let u2 = rng.uniform();
    (-2.0 * math::ln(u1)).sqrt() * math::cos(std::f64::consts::TAU * u2)
}

/// Gaussian with s.d. `sigma`, redrawn until |e| <= `bound` (gps_vh_err).
pub fn bounded_gauss(rng: &mut Stream, sigma: f64, bound: f64) -> f64 {
    if sigma <= 0.0 {
        return 0.0;
    }
    loop {
        let e = sigma * gauss(rng);
        if e.abs() <= bound {
            return e;
        }
    }
}

/// `LANES` standard normal deviates, `gauss`'s draws one after another (the same uniforms in the
/// same order, the same bits: `common::lanes`' log and cos are libm's, each lane).
pub fn gauss_lanes(rng: &mut Stream) -> [f64; LANES] {
    let (mut u1, mut u2) = ([0.0; LANES], [0.0; LANES]);
    for i in 0..LANES {
        u1[i] = 1.0 - rng.uniform();
        u2[i] = rng.uniform();
    }
    lanes::box_muller(&u1, &u2)
}

/// A first-order Gauss-Markov process sampled every `dt`: x' = a x + sigma sqrt(1 - a^2) w,
/// a = exp(-dt / tau), started from its stationary law N(0, sigma^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Markov {
    pub x: f64,
    a: f64,
    q: f64,
}

/// A `Markov` process's next deviates, drawn `LANES` at a time ahead of the steps that take them
/// (`Markov::step_drawn`): its stream gives nothing else, so the k-th step still takes the k-th
/// pair of uniforms, however far ahead they were drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviates {
    g: [f64; 2 * LANES],
    /// The next one to take, and the end of those drawn.
    next: usize,
    end: usize,
}

impl Default for Deviates {
    fn default() -> Deviates {
        Deviates { g: [0.0; 2 * LANES], next: 0, end: 0 }
    }
}

impl Deviates {
    /// At least `n` (at most `LANES`) drawn and not yet taken.
    #[inline(always)]
    fn ensure(&mut self, n: usize, rng: &mut Stream) {
        if self.end - self.next < n {
            self.draw(rng);
        }
    }

    /// `LANES` more, after those left (fewer than `LANES`), moved to the front.
    #[inline(never)]
    fn draw(&mut self, rng: &mut Stream) {
        let left = self.end - self.next;
        for i in 0..left {
            self.g[i] = self.g[self.next + i];
        }
        self.g[left..left + LANES].copy_from_slice(&gauss_lanes(rng));
        (self.next, self.end) = (0, left + LANES);
    }

    #[inline(always)]
    fn take(&mut self, rng: &mut Stream) -> f64 {
        self.ensure(1, rng);
        self.next += 1;
        self.g[self.next - 1]
    }
}

/// The sines and cosines of the true heading for `LANES` seconds from `from` under the command
/// `com` (bits), as predicted from the compass noise's deviates drawn ahead (`Nav::heading_sin_cos`).
#[derive(Debug, Clone, Copy)]
struct Headings {
    com: u64,
    from: i64,
    psi: [u64; LANES],
    sin: [f64; LANES],
    cos: [f64; LANES],
}

impl Default for Headings {
    fn default() -> Headings {
        Headings { com: 0, from: -(LANES as i64) - 1, psi: [0; LANES], sin: [0.0; LANES], cos: [0.0; LANES] }
    }
}

impl Markov {
    pub fn new(sigma: f64, tau: f64, dt: f64, rng: &mut Stream) -> Markov {
        if sigma <= 0.0 {
            return Markov { x: 0.0, a: 1.0, q: 0.0 };
        }
        let a = math::exp(-dt / tau);
        Markov { x: sigma * gauss(rng), a, q: sigma * (1.0 - a * a).sqrt() }
    }

    pub fn step(&mut self, rng: &mut Stream) -> f64 {
        if self.q > 0.0 {
            self.x = self.a * self.x + self.q * gauss(rng);
        }
        self.x
    }

    /// `step` with its deviate from `ahead` (drawn from `rng`, which gives nothing else).
    #[inline(always)]
    pub fn step_drawn(&mut self, ahead: &mut Deviates, rng: &mut Stream) -> f64 {
        if self.q > 0.0 {
            self.x = self.a * self.x + self.q * ahead.take(rng);
        }
        self.x
    }
}

/// Key of a vehicle's position-fix stream, forked from its navigation stream.
const GPS: u64 = 0x0000_0000_4750_5346;

/// The position-fix error, drawn only when a reading is used (the lawnmower and mapping read it;
/// random search never does) and yet a pure function of the second, whoever reads it and when:
/// a bounded fix is drawn from a stream keyed by its second; a Gauss-Markov error is caught up
/// second by second, in order, from its own stream, so the k-th second always takes the k-th draws.
#[derive(Debug, Clone)]
struct Fixes {
    rng: Stream,
    /// The second of `e` (-1: no bounded fix drawn yet).
    t: i64,
    /// The fix's error at second `t`, belief minus truth, m.
    e: (f64, f64),
    /// The Gauss-Markov errors at second `t`.
    gx: Markov,
    gy: Markov,
}

/// One vehicle's navigation errors.
#[derive(Debug, Clone)]
pub struct Nav {
    rng: Stream,
    gps: Gps,
    sigma: f64,
    bound: f64,
    fixes: RefCell<Fixes>,
    /// Seconds since the start (one position fix, one compass update each).
    t: i64,
    /// Constant compass bias, rad.
    pub bias: f64,
    /// Time-varying compass error, rad.
    pub noise: Markov,
    /// Its next deviates, drawn ahead from `rng` (which gives nothing else after `new`).
    ahead: Deviates,
    /// The true heading's sine and cosine predicted for the coming seconds, where it `predicts`
    /// them (compass noise, and lanes four to an instruction: `heading_sin_cos`).
    headings: Headings,
    predicts: bool,
    /// The controller's last results from unchanged inputs (kinematics::Memo; no model state:
    /// kept here, in the per-vehicle state the dynamics own).
    pub memo: crate::common::kinematics::Memo,
}

impl Nav {
    pub fn new(spec: &NavigationSpec, mut rng: Stream) -> Nav {
        let mut gps_rng = rng.fork(GPS);
        let bias = spec.compass_bias_deg.to_radians() * if spec.compass_bias_deg > 0.0 { gauss(&mut rng) } else { 0.0 };
        let noise = Markov::new(spec.compass_noise_deg.to_radians(), spec.compass_tau_s, 1.0, &mut rng);
        let (gx, gy) = match spec.gps {
            Gps::GaussMarkov => (
                Markov::new(spec.gps_sigma_m, spec.gps_tau_s, 1.0, &mut gps_rng),
                Markov::new(spec.gps_sigma_m, spec.gps_tau_s, 1.0, &mut gps_rng),
            ),
            _ => (Markov::new(0.0, 1.0, 1.0, &mut gps_rng), Markov::new(0.0, 1.0, 1.0, &mut gps_rng)),
        };
        let t = if spec.gps == Gps::Bounded { -1 } else { 0 };
        let fixes = RefCell::new(Fixes { rng: gps_rng, t, e: (gx.x, gy.x), gx, gy });
        Nav { rng, gps: spec.gps, sigma: spec.gps_sigma_m, bound: spec.gps_bound_m, fixes, t: 0, bias, noise, ahead: Deviates::default(), headings: Headings::default(), predicts: noise.q > 0.0 && lanes::wide(), memo: Default::default() }
    }

    /// The position-fix error now, belief minus truth, m.
    pub fn position_error(&self) -> (f64, f64) {
        if self.gps == Gps::None {
            return (0.0, 0.0);
        }
        let mut f = self.fixes.borrow_mut();
        if f.t != self.t {
            match self.gps {
                Gps::None => {}
                Gps::Bounded => {
                    let mut at = f.rng.fork(self.t as u64);
                    let ex = bounded_gauss(&mut at, self.sigma, self.bound);
                    f.e = (ex, bounded_gauss(&mut at, self.sigma, self.bound));
                }
                Gps::GaussMarkov => {
                    let Fixes { rng, t, e, gx, gy } = &mut *f;
                    for _ in *t..self.t {
                        gx.step(rng);
                        gy.step(rng);
                    }
                    *e = (gx.x, gy.x);
                }
            }
            f.t = self.t;
        }
        f.e
    }

    /// Advance the errors by one second (one compass update; the position fix moves on too, drawn
    /// when read).
    #[inline]
    pub fn tick(&mut self) {
        self.noise.step_drawn(&mut self.ahead, &mut self.rng);
        self.t += 1;
    }

    /// (sin, cos) of the true heading `psi` now, the ideal kinematics' instant turn to `psi_com`
    /// (`wrap(psi_com - compass_error())`): `math::sin_cos(psi)`'s bits, computed `LANES` seconds
    /// at a time (`lanes::sin_cos_heading`) for the headings the coming seconds take if the
    /// command holds, their compass noise stepped ahead from the deviates drawn ahead with
    /// `tick`'s operations. A second whose command or heading is not the one predicted (its bits)
    /// predicts again from there. With no compass noise the controller's memo (one heading), and
    /// so too where lanes go two to an instruction (`lanes::wide`: there libm's call is cheaper).
    #[inline]
    pub fn heading_sin_cos(&mut self, psi_com: f64, psi: f64) -> (f64, f64) {
        if !self.predicts {
            return self.memo.sin_cos(psi);
        }
        let h = &self.headings;
        let j = (self.t - h.from) as usize;
        if j < LANES && h.com == psi_com.to_bits() && h.psi[j] == psi.to_bits() {
            return (h.sin[j], h.cos[j]);
        }
        self.predict_headings(psi_com, psi)
    }

    /// `heading_sin_cos`'s prediction from now.
    #[inline(never)]
    fn predict_headings(&mut self, psi_com: f64, psi: f64) -> (f64, f64) {
        self.ahead.ensure(LANES - 1, &mut self.rng);
        let mut at = [psi; LANES];
        let Markov { mut x, a, q } = self.noise;
        for (j, p) in at.iter_mut().enumerate().skip(1) {
            // tick's step, then the compass error and the instant turn (lane/motion/dynamics.rs)
            x = a * x + q * self.ahead.g[self.ahead.next + j - 1];
            *p = wrap(psi_com - (self.bias + x));
        }
        let (sin, cos) = lanes::sin_cos_heading(&at);
        self.headings = Headings { com: psi_com.to_bits(), from: self.t, psi: at.map(f64::to_bits), sin, cos };
        (sin[0], cos[0])
    }

    /// The compass error now (measured minus true heading), rad.
    pub fn compass_error(&self) -> f64 {
        self.bias + self.noise.x
    }

    /// The compass error the next `tick` will give (its step, with the deviate drawn ahead),
    /// without ticking: for a move computed before its second (lane/events/ahead.rs).
    #[inline]
    pub fn compass_error_next(&mut self) -> f64 {
        let Markov { x, a, q } = self.noise;
        if q > 0.0 {
            self.ahead.ensure(1, &mut self.rng);
            return self.bias + (a * x + q * self.ahead.g[self.ahead.next]);
        }
        self.bias + x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(gps: Gps) -> NavigationSpec {
        NavigationSpec { gps, gps_sigma_m: 1.0, gps_bound_m: 2.5, gps_tau_s: 30.0, compass_bias_deg: 0.0, compass_noise_deg: 2.0, compass_tau_s: 60.0 }
    }

    #[test]
    fn the_next_compass_error_is_the_next_ticks() {
        // what `compass_error_next` says is what the tick gives, bit for bit, and peeking (which
        // may draw deviates ahead) leaves the sequence as a navigation that never peeks has it
        for noise in [0.0, 2.0] {
            let s = NavigationSpec { compass_noise_deg: noise, compass_bias_deg: 1.5, ..spec(Gps::GaussMarkov) };
            let (mut peeking, mut plain) = (Nav::new(&s, Stream::new(5, 2)), Nav::new(&s, Stream::new(5, 2)));
            for t in 0..200 {
                let next = peeking.compass_error_next();
                assert_eq!(peeking.compass_error_next().to_bits(), next.to_bits());
                peeking.tick();
                plain.tick();
                assert_eq!(peeking.compass_error().to_bits(), next.to_bits(), "second {t}, noise {noise}");
                assert_eq!(plain.compass_error().to_bits(), next.to_bits(), "second {t}, noise {noise}");
            }
        }
    }

    /// The fix at second t, read after ticking to t; `reads` are the seconds read on the way.
    fn fixes(gps: Gps, reads: &[i64], until: i64) -> Vec<(i64, (f64, f64))> {
        let mut nav = Nav::new(&spec(gps), Stream::new(3, 1));
        let mut out = Vec::new();
        for t in 0..=until {
            if reads.contains(&t) {
                out.push((t, nav.position_error()));
            }
            nav.tick();
        }
        out
    }

    #[test]
    fn deviates_drawn_ahead_are_the_steps_own() {
        // the compass noise's steps with deviates drawn LANES at a time: every value's bits,
        // and the stream left where the plain steps leave it at each batch's end
        let (mut rng, mut ahead_rng) = (Stream::new(5, 2), Stream::new(5, 2));
        let mut plain = Markov::new(0.035, 60.0, 1.0, &mut rng);
        let mut drawn = Markov::new(0.035, 60.0, 1.0, &mut ahead_rng);
        let mut ahead = Deviates::default();
        for k in 1..=100 * LANES {
            assert_eq!(plain.step(&mut rng).to_bits(), drawn.step_drawn(&mut ahead, &mut ahead_rng).to_bits(), "step {k}");
            if k % LANES == 0 {
                assert_eq!(rng, ahead_rng);
            }
        }
    }

    #[test]
    fn predicted_headings_are_the_seconds_own() {
        // an instant turn each second to a command held for a while, then changed (one held a
        // whole batch, some shorter, one mid-batch): every (sin, cos) is math::sin_cos's of the
        // heading as try_drive makes it, and the noise steps as plain ticks step it
        let mut nav = Nav::new(&spec(Gps::None), Stream::new(9, 4));
        let mut plain = Nav::new(&spec(Gps::None), Stream::new(9, 4));
        let commands = [0.3, -2.9, 3.1, 1.0, -0.7];
        for t in 0..400 {
            let psi_com = commands[(t / 7 + t / 23) % commands.len()];
            nav.tick();
            plain.tick();
            assert_eq!(nav.compass_error().to_bits(), plain.compass_error().to_bits(), "second {t}");
            let psi = wrap(psi_com - nav.compass_error());
            let (s, c) = nav.heading_sin_cos(psi_com, psi);
            let (ms, mc) = math::sin_cos(psi);
            assert_eq!((s.to_bits(), c.to_bits()), (ms.to_bits(), mc.to_bits()), "second {t}");
        }
    }

    #[test]
    fn a_fix_depends_on_its_second_not_on_who_read_it_before() {
        for gps in [Gps::Bounded, Gps::GaussMarkov] {
            let every: Vec<i64> = (0..=400).collect();
            let all = fixes(gps, &every, 400);
            let sparse = fixes(gps, &[7, 50, 51, 399], 400);
            for (t, e) in sparse {
                assert_eq!(all[t as usize].1, e, "{gps:?} at {t}");
            }
            assert_ne!(all[1].1, all[2].1, "{gps:?}: the fix moves on each second");
        }
    }

    #[test]
    fn the_gauss_markov_fix_has_its_law() {
        // sd sigma = 1 and lag-1 correlation a = exp(-1/30) = 0.967, read every 10th second over
        // 200 000 s (20 000 reads, about 6 700 tau-independent ones): the sample variance's
        // standard error is about sqrt(2 / 6 700) = 0.017 of sigma^2, the lag-10 correlation's
        // (exp(-1/3) = 0.717) about 0.01; tolerances are 4 standard errors
        let reads: Vec<i64> = (0..200_000).step_by(10).collect();
        let xs: Vec<f64> = fixes(Gps::GaussMarkov, &reads, 200_000).into_iter().map(|(_, e)| e.0).collect();
        let n = xs.len() as f64;
        let var = xs.iter().map(|x| x * x).sum::<f64>() / n;
        let lag = xs.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n - 1.0) / var;
        assert!((var - 1.0).abs() < 4.0 * 0.017, "variance {var}");
        assert!((lag - crate::common::math::exp(-10.0 / 30.0)).abs() < 0.04, "lag-10 correlation {lag}");
    }
}

//! Navigation error (IV; appendix C's `gps_vh_err`): what a vehicle believes of its position and
//! heading. "Relatively precise or poor heading control is modeled by an additive random bias to
//! the compass output as it is used in the control command computation"; position fixes are
//! "corrupted by additive random bias where the spectral characteristics of known DGPS errors are
//! used" — here either the program's bounded Gaussian (a fresh draw every fix) or a first-order
//! Gauss-Markov process (exponential autocorrelation, time constant tau).
//!
//! The vehicle steers by what it believes; sensing and metrics use the truth. All randomness is
//! drawn from the vehicle's own navigation stream (`Stream::fork`), never from the replication's
//! stream, so that a scenario with no error reproduces every earlier result bit for bit.

use crate::common::rng::Stream;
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
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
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

/// A first-order Gauss-Markov process sampled every `dt`: x' = a x + sigma sqrt(1 - a^2) w,
/// a = exp(-dt / tau), started from its stationary law N(0, sigma^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Markov {
    pub x: f64,
    a: f64,
    q: f64,
}

impl Markov {
    pub fn new(sigma: f64, tau: f64, dt: f64, rng: &mut Stream) -> Markov {
        if sigma <= 0.0 {
            return Markov { x: 0.0, a: 1.0, q: 0.0 };
        }
        let a = (-dt / tau).exp();
        Markov { x: sigma * gauss(rng), a, q: sigma * (1.0 - a * a).sqrt() }
    }

    pub fn step(&mut self, rng: &mut Stream) -> f64 {
        if self.q > 0.0 {
            self.x = self.a * self.x + self.q * gauss(rng);
        }
        self.x
    }
}

/// One vehicle's navigation errors.
#[derive(Debug, Clone)]
pub struct Nav {
    rng: Stream,
    gps: Gps,
    sigma: f64,
    bound: f64,
    gx: Markov,
    gy: Markov,
    /// Current position error, belief minus truth, m.
    pub ex: f64,
    pub ey: f64,
    /// Constant compass bias, rad.
    pub bias: f64,
    /// Time-varying compass error, rad.
    pub noise: Markov,
    /// The controller's last results from unchanged inputs (kinematics::Memo; no model state:
    /// kept here, in the per-vehicle state the dynamics own).
    pub memo: crate::common::kinematics::Memo,
}

impl Nav {
    pub fn new(spec: &NavigationSpec, mut rng: Stream) -> Nav {
        let bias = spec.compass_bias_deg.to_radians() * if spec.compass_bias_deg > 0.0 { gauss(&mut rng) } else { 0.0 };
        let noise = Markov::new(spec.compass_noise_deg.to_radians(), spec.compass_tau_s, 1.0, &mut rng);
        let (gx, gy) = match spec.gps {
            Gps::GaussMarkov => (
                Markov::new(spec.gps_sigma_m, spec.gps_tau_s, 1.0, &mut rng),
                Markov::new(spec.gps_sigma_m, spec.gps_tau_s, 1.0, &mut rng),
            ),
            _ => (Markov::new(0.0, 1.0, 1.0, &mut rng), Markov::new(0.0, 1.0, 1.0, &mut rng)),
        };
        let mut nav = Nav { rng, gps: spec.gps, sigma: spec.gps_sigma_m, bound: spec.gps_bound_m, gx, gy, ex: 0.0, ey: 0.0, bias, noise, memo: Default::default() };
        nav.fix();
        nav
    }

    fn fix(&mut self) {
        match self.gps {
            Gps::None => {}
            Gps::Bounded => {
                self.ex = bounded_gauss(&mut self.rng, self.sigma, self.bound);
                self.ey = bounded_gauss(&mut self.rng, self.sigma, self.bound);
            }
            Gps::GaussMarkov => {
                self.ex = self.gx.x;
                self.ey = self.gy.x;
            }
        }
    }

    /// Advance the errors by one second (one position fix, one compass update).
    pub fn tick(&mut self) {
        self.noise.step(&mut self.rng);
        if self.gps == Gps::GaussMarkov {
            self.gx.step(&mut self.rng);
            self.gy.step(&mut self.rng);
        }
        self.fix();
    }

    /// The compass error now (measured minus true heading), rad.
    pub fn compass_error(&self) -> f64 {
        self.bias + self.noise.x
    }
}

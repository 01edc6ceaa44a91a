//! Graded detection (issue #26): a detection rate by range drawn per sub-step (`Graded`), for
//! Koopman's inverse-cube law here and a tabulated lateral range curve (table.rs). The inverse-cube law (Koopman, *Search and Screening*,
//! 1946, ch. 3; Washburn, *Search and Detection*, 2002, §2.2). A target at range r is detected at
//! the instantaneous rate gamma(r) = k / r^3 while r < R (`sensor.max_range_m`), drawn once per
//! sub-step of length dt = 1 / substeps s from the detection stream: with candidates at r_i in
//! range, P(some detection in the sub-step) = 1 - exp(-dt sum gamma(r_i)), and the one detected is
//! drawn in proportion to its rate (competing rates; docs/model.md, "Graded detection").
//!
//! The constant k is set so that a straight pass at the search speed v has a lateral range curve
//! l(x) whose integral is the sweep width W (`sensor.sweep_width_m`): over a pass at lateral
//! offset x < R, int gamma dt = (2k / (v x^2)) sqrt(1 - x^2 / R^2), so with a = 2k / (v R^2) and
//! x = R sin(theta),
//!     W = 2R f(a),  f(a) = int_0^{pi/2} (1 - exp(-a cos(theta) / sin^2(theta))) cos(theta) dtheta,
//! and f rises from 0 to 1 with a: a is found by bisection, k = a v R^2 / 2. Without the cut-off
//! (R -> infinity) this is Koopman's W = 2 sqrt(2 pi k / v), k = v W^2 / (8 pi).

use crate::common::math;
use crate::common::rng::Stream;
use crate::lane::world::{Board, Field};
use super::{eligible, Ignore, SensorRules};

/// A graded law of one scenario: its detection rate by range, cut off at a range.
#[derive(Debug, Clone, PartialEq)]
pub struct Graded {
    pub rate: Rate,
    /// The range R beyond which nothing is detected, and its square.
    pub range: f64,
    pub range2: f64,
    /// The seconds one sub-step lasts (1 / substeps).
    pub dt: f64,
}

/// The detection rate (per second) at a range.
#[derive(Debug, Clone, PartialEq)]
pub enum Rate {
    /// gamma(r) = k / r^3 (k in m^3/s).
    InverseCube { k: f64 },
    /// A rate constant on each annulus [edge_j, edge_j+1) of a tabulated lateral range curve
    /// (table.rs): the squared edges, from 0 to R^2, and the rates.
    Annuli { edges2: Vec<f64>, rates: Vec<f64> },
}

/// The closest a target counts as being (its rate k / r^3 stays finite: detection is then certain
/// to rounding).
const MIN_R2: f64 = 1e-12;

impl Graded {
    /// The inverse-cube law of sweep width `w` cut off at `range` for a vehicle at `speed` m/s
    /// taking `substeps` looks a second (w < 2 range: spec/limits bound it).
    pub fn inverse_cube(w: f64, range: f64, speed: f64, substeps: u32) -> Graded {
        let a = solve_a(w / (2.0 * range));
        Graded { rate: Rate::InverseCube { k: a * speed * range * range / 2.0 }, range, range2: range * range, dt: 1.0 / substeps as f64 }
    }

    /// The rate at squared range `d2` (< range2).
    #[inline]
    pub fn rate(&self, d2: f64) -> f64 {
        match &self.rate {
            Rate::InverseCube { k } => {
                let d2 = d2.max(MIN_R2);
                k / (d2 * d2.sqrt())
            }
            Rate::Annuli { edges2, rates } => rates[(edges2.partition_point(|e| *e <= d2) - 1).min(rates.len() - 1)],
        }
    }

    /// The detection draw of one sub-step at `at`: the target detected, if any, among the
    /// eligible ones within range (`nearest`'s rules: memory, the object passed, a missed one).
    pub fn detect(&self, field: &Field, board: &Board, rules: &SensorRules, at: (f64, f64), ig: Ignore, rng: &mut Stream) -> Option<u32> {
        let mut total = 0.0;
        self.for_candidates(field, board, rules, at, ig, |_, rate| total += rate);
        if total == 0.0 {
            return None;
        }
        // both draws only with a candidate in range: the quiet-run planner's bound holds
        if !rng.chance(1.0 - math::exp(-total * self.dt)) {
            return None;
        }
        let pick = rng.uniform() * total;
        let (mut sum, mut chosen) = (0.0, None);
        self.for_candidates(field, board, rules, at, ig, |t, rate| {
            if chosen.is_none() {
                sum += rate;
                if pick < sum {
                    chosen = Some(t);
                }
            }
        });
        // rounding can leave the last candidate's share unpicked
        chosen.or_else(|| {
            let mut last = None;
            self.for_candidates(field, board, rules, at, ig, |t, _| last = Some(t));
            last
        })
    }

    /// `f(t, rate)` for every eligible target within range, in the grid's (fixed) order.
    #[inline]
    fn for_candidates(&self, field: &Field, board: &Board, rules: &SensorRules, (x, y): (f64, f64), ig: Ignore, mut f: impl FnMut(u32, f64)) {
        field.target_grid.for_near(x, y, self.range, |t, d2| {
            if d2 < self.range2 && eligible(board, rules, ig, t) {
                f(t, self.rate(d2));
            }
        });
    }

    /// The lateral range curve of a continuous straight pass at `speed` (what `inverse_cube`
    /// integrates; table.rs has the annuli's).
    pub fn lateral(&self, x: f64, speed: f64) -> f64 {
        let x = x.abs();
        if x >= self.range {
            return 0.0;
        }
        match &self.rate {
            Rate::InverseCube { k } => {
                let x2 = x.max(1e-9).powi(2);
                1.0 - math::exp(-(2.0 * k / (speed * x2)) * (1.0 - x2 / self.range2).sqrt())
            }
            Rate::Annuli { edges2, rates } => 1.0 - math::exp(-super::table::exposure(edges2, rates, x, speed)),
        }
    }
}

/// f(a) = W / 2R for the cut-off inverse-cube law: Simpson's rule in u = ln(theta), where the
/// integrand is smooth whether a is small (it lives below theta ~ sqrt(a)) or not; below
/// theta_0 = 1e-4 min(1, sqrt(a)) it is 1 to 1e-8, so that part is theta_0.
pub fn width_fraction(a: f64) -> f64 {
    const N: usize = 4000;
    let t0 = 1e-4 * a.sqrt().min(1.0);
    let (u0, u1) = (math::ln(t0), math::ln(std::f64::consts::FRAC_PI_2));
    let h = (u1 - u0) / N as f64;
    let g = |u: f64| {
        let th = math::exp(u);
        let (s, c) = math::sin_cos(th);
        (1.0 - math::exp(-a * c / (s * s))) * c * th
    };
    let mut sum = g(u0) + g(u1);
    for i in 1..N {
        sum += g(u0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    t0 + sum * h / 3.0
}

/// The a with f(a) = `fraction` (0 < fraction < 1): bisection in log a.
fn solve_a(fraction: f64) -> f64 {
    let (mut lo, mut hi) = (-60.0f64, 60.0f64);
    // 80 halvings of 120 in ln(a): far below one part in 1e15
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if width_fraction(math::exp(mid)) < fraction { lo = mid } else { hi = mid }
    }
    math::exp(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lateral_range_curve_integrates_to_the_sweep_width() {
        // a fine trapezoid of the continuous curve against W, for ranges near and far
        for (w, range) in [(1.2192, 3.6576), (2.0, 5.0), (3.0, 2.0), (3.6, 2.0), (0.5, 20.0), (0.05, 100.0)] {
            let law = Graded::inverse_cube(w, range, 0.3048, 1);
            let n = 2_000_000;
            let h = range / n as f64;
            let integral: f64 = (0..n).map(|i| law.lateral((i as f64 + 0.5) * h, 0.3048) * h).sum::<f64>() * 2.0;
            assert!((integral - w).abs() < 1e-4 * w, "W {w} R {range}: {integral}");
        }
    }

    #[test]
    fn far_from_the_cut_off_it_is_koopmans_constant() {
        // R >> W: W = 2 sqrt(2 pi k / v), k = v W^2 / (8 pi)
        let (w, v) = (1.0, 0.5);
        let Rate::InverseCube { k } = Graded::inverse_cube(w, 1000.0, v, 1).rate else { unreachable!() };
        let koopman = v * w * w / (8.0 * std::f64::consts::PI);
        assert!((k / koopman - 1.0).abs() < 2e-3, "{k} vs {koopman}");
    }
}

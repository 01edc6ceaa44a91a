//! Rocks (III.C, V.C.1): drawn as the thesis's init_ob draws them, and made rings of point
//! obstacles for the obstacle sensor (sensor.rs) to see.

use super::Obstacles;
use crate::common::reader::FT;
use crate::common::rng::Stream;
use crate::lane::spec::{Rock, Target};

/// Points on the ring of a rock of diameter `d` (init_ob: floor(pi x d_ft) + 1; one for a point).
pub fn ring_points(d: f64) -> usize {
    if d == 0.0 { 1 } else { (std::f64::consts::PI * d / FT).floor() as usize + 1 }
}

/// Point obstacles of a set of rocks.
pub fn point_count(rocks: &[Rock]) -> usize {
    rocks.iter().map(|r| ring_points(r.diameter)).sum()
}

impl Obstacles {
    /// `count` rocks of diameter uniform in [lo, hi], centres uniform in the lane, each redrawn
    /// until no target lies in its box widened by one foot (init_ob) — nor, a correction, any of
    /// the points in `keep_clear` (the release corners: the program could bury them); in a
    /// polygon lane, also until the centre is `inside` it.
    #[allow(clippy::too_many_arguments)]
    pub fn random(width: f64, length: f64, count: u32, diameter: [f64; 2], targets: &[Target], keep_clear: &[(f64, f64)], inside: &dyn Fn(f64, f64) -> bool, rng: &mut Stream) -> Obstacles {
        let mut rocks = Vec::with_capacity(count as usize);
        for _ in 0..count {
            let d = rng.range(diameter[0], diameter[1]);
            let reach = d / 2.0 + FT;
            let mut tries = 0;
            loop {
                let (x, y) = (rng.range(0.0, width), rng.range(0.0, length));
                tries += 1;
                let covers = targets.iter().any(|t| (t.x - x).abs() < reach && (t.y - y).abs() < reach)
                    || keep_clear.iter().any(|p| (p.0 - x).abs() < reach && (p.1 - y).abs() < reach);
                if (!covers || tries > 10_000) && inside(x, y) {
                    rocks.push(Rock { x, y, diameter: d });
                    break;
                }
            }
        }
        Obstacles::from_rocks(width, length, rocks)
    }
}

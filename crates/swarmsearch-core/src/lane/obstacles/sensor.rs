//! The obstacle sensor (srh_ob): the nearest obstacle point within its radius in the +-45 deg
//! sector ahead, rock points and shapes' outlines alike, and the contact it reports.

use crate::common::math;
use super::{Obstacles, MARGIN};
use crate::common::geometry::floor;

/// Where an obstacle was sensed: the point, its obstacle (a rock, or a shape numbered after the
/// rocks), the unit direction to it, its distance and the point's position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The rock's point obstacle (`NO_POINT` for a shape).
    pub point: u32,
    pub rock: u32,
    pub at: (f64, f64),
    pub dir: (f64, f64),
    pub dist: f64,
}

/// `Contact::point` of a shape (no point obstacle).
pub const NO_POINT: u32 = u32::MAX;

const COS45: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl Obstacles {
    /// The nearest point obstacle within `r` in the +-45 deg sector ahead of `heading` (srh_ob).
    #[inline]
    pub fn sense(&self, x: f64, y: f64, heading: (f64, f64), r: f64) -> Option<Contact> {
        let rock = self.sense_points(x, y, heading, r);
        if self.shapes.is_empty() || self.shapes.clearance.at(x, y) > r + MARGIN {
            return rock;
        }
        // the nearer of the rock point and the shape's surface point (the rock on a tie)
        match self.shapes.sense(x, y, heading, r) {
            Some((i, q, d)) if rock.is_none_or(|c| d < c.dist) => {
                let dir = if d > 0.0 { ((q.0 - x) / d.max(1e-12), (q.1 - y) / d.max(1e-12)) } else { heading };
                let n = math::hypot(dir.0, dir.1);
                let dir = if n > 0.0 { (dir.0 / n, dir.1 / n) } else { heading };
                Some(Contact { point: NO_POINT, rock: i + self.rocks.len() as u32, at: q, dir, dist: d })
            }
            _ => rock,
        }
    }

    /// The nearest rock point in the sector (srh_ob).
    #[inline]
    fn sense_points(&self, x: f64, y: f64, heading: (f64, f64), r: f64) -> Option<Contact> {
        // nothing within r where the clearance bound says so (O(1); most calls)
        if self.points.is_empty() || self.clearance.at(x, y) > r + MARGIN {
            return None;
        }
        let mut best: Option<(u32, f64)> = None;
        let r2 = r * r;
        self.point_grid.for_near(x, y, r, |id, d2| {
            if d2 <= r2 && best.is_none_or(|(b, bd2)| d2 < bd2 || (d2 == bd2 && id < b)) {
                let (px, py) = self.points[id as usize];
                let (dx, dy) = (px - x, py - y);
                if dx * heading.0 + dy * heading.1 >= d2.sqrt() * COS45 {
                    best = Some((id, d2));
                }
            }
        });
        best.map(|(id, d2)| {
            let (px, py) = self.points[id as usize];
            let dist = d2.sqrt();
            let dir = if dist > 0.0 { ((px - x) / dist, (py - y) / dist) } else { heading };
            Contact { point: id, rock: self.point_rock[id as usize], at: (px, py), dir, dist }
        })
    }

    /// The seconds (at most `most`, as a float) of a straight run from `at` along the unit
    /// heading `h` at `speed` a second, in still water, that are certainly quiet for the rocks,
    /// exactly where the clearance map's bound is not (a quiet run's, lane/events/quiet.rs): the
    /// sector finds no point at the sensing position of each (the start, then after each move
    /// but the last), and no move ends in a circle. None with shapes (their bound is the map's).
    ///
    /// Along the run a point at cross-track distance c is in the sector within `r` while its
    /// along-track distance lies in [c, sqrt(r² - c²)] (so never if c > r cos 45°), and the
    /// along-track distance only shrinks: each point's first sensing second bounds the run, as
    /// each circle's first move into it does. Margins of EPS only shorten the run.
    pub fn quiet_run(&self, at: (f64, f64), h: (f64, f64), speed: f64, r: f64, most: f64) -> Option<f64> {
        const EPS: f64 = 1e-6;
        if !self.shapes.is_empty() {
            return None;
        }
        let (x, y) = at;
        let half = most * speed / 2.0;
        let (re, sector) = (r + EPS, r * COS45 + EPS);
        let mut j = most;
        // every rock whose circle may come within r of the run (its centre within its half
        // length, r and the widest radius of the run's middle)
        self.centre_grid.for_near(x + h.0 * half, y + h.1 * half, half + r + self.max_radius + EPS, |id, _| {
            let rock = &self.rocks[id as usize];
            let rho = rock.diameter / 2.0 + EPS;
            let (ox, oy) = (rock.x - x, rock.y - y);
            let (a, c) = (ox * h.0 + oy * h.1, (ox * h.1 - oy * h.0).abs());
            if c < rho && a > 0.0 {
                // the k-th move ends k speed along: outside the circle while k speed <= a - S
                j = j.min(floor((a - (rho * rho - c * c).sqrt()) / speed));
            }
            if c > rho + re || a < -(rho + re) {
                return;
            }
            for q in self.points_of(id) {
                let (qx, qy) = (self.points[q].0 - x, self.points[q].1 - y);
                let (aq, cq) = (qx * h.0 + qy * h.1, (qx * h.1 - qy * h.0).abs());
                if cq > sector || aq < cq - EPS {
                    continue; // beside or behind: never in the sector ahead
                }
                // sensed from the first m with aq - m speed <= sqrt(r² - cq²): seconds 1..=m sense before it
                j = j.min((-floor(-(aq - (re * re - cq * cq).sqrt() - EPS) / speed)).max(0.0));
            }
        });
        Some(j.max(0.0))
    }

    /// A contact from (x, y) with the nearest point of `rock`.
    pub fn contact_with(&self, rock: u32, x: f64, y: f64) -> Contact {
        if self.shape_of(rock).is_some() {
            let (q, d) = self.nearest_on(rock, x, y);
            let n = math::hypot(q.0 - x, q.1 - y).max(1e-12);
            return Contact { point: NO_POINT, rock, at: q, dir: ((q.0 - x) / n, (q.1 - y) / n), dist: d.max(0.0) };
        }
        let dist = |i: usize| math::hypot(self.points[i].0 - x, self.points[i].1 - y);
        let point = self.points_of(rock).min_by(|&a, &b| dist(a).total_cmp(&dist(b))).expect("a rock has points");
        let d = dist(point).max(1e-12);
        let (px, py) = self.points[point];
        Contact { point: point as u32, rock, at: (px, py), dir: ((px - x) / d, (py - y) / d), dist: d }
    }
}

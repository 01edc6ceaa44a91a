//! The event engine's avoidance sweep: after a second, the pairs within the avoidance distance
//! (lane/avoidance.rs) found without replaying the quiet vehicles. Each vehicle's quiet run
//! until its next full second (where its straight run, or its wait, puts it: `Quiet::approx_at`)
//! gives its position at any second to within rounding. The fleet, sorted along the lane by
//! planned position, is swept as the plain loop sweeps it (`Crowd`), and only a pair whose
//! planned distance is within the avoidance distance or nearly is replayed (`Quiet::catch_up`)
//! and tested exactly as the plain loop tests it, so the marks are the same.
//!
//! A sweep also lists the pairs that could close in within the next `horizon` seconds (a
//! vehicle moves at most its reach a second, so a pair farther apart than the avoidance
//! distance plus 2 reach horizon cannot); until the next sweep only those are tested. The
//! horizon adapts to what the list costs against the sweep (it changes no mark): long for a
//! sparse fleet, short for a dense one.
//!
//! Per-pair bounds (each pair's next check in a timing wheel of pairs) were built and measured
//! against this: they cost more at every fleet size (docs/performance.md).

use super::quiet::Quiet;
use super::wheel::Wheel;
use crate::lane::avoidance::settle;
use crate::lane::motion::MotionRules;
use crate::lane::vehicle::Vehicle;

/// The planned position of a quiet vehicle differs from its replayed one by rounding only: a
/// few ulps per second (under 1e-7 m over a day within 10 km of the origin). Pairs closer than
/// the avoidance distance plus this are replayed and tested exactly.
const MARGIN: f64 = 1e-4;

/// The most seconds between sweeps (in between only the listed pairs are tested).
const HORIZON: u32 = 16;

/// A vehicle where its plan puts it: (y, x, rank); a vehicle not yet present at y = infinity.
type Spot = (f64, f64, u32);

pub struct Sweep {
    d2: f64,
    /// (dist + MARGIN) and its square: the pairs tested exactly.
    near: f64,
    near2: f64,
    /// The search speed; the most a vehicle moves in a second at it, and before it enters its
    /// zone (at its transit speed, if faster), as motion says (`MotionRules::reach`).
    search: f64,
    slow: f64,
    fast: f64,
    /// The most any vehicle moves in a second from now on (no vehicle speeds up in its zone).
    reach: f64,
    /// The second from which each vehicle takes part (bug_avoid: clock >= 0).
    present: Vec<u32>,
    /// The fleet sorted by y as of the last sweep (kept so by `settle`).
    spots: Vec<Spot>,
    /// The pairs that may come within the avoidance distance before the next sweep.
    near_pairs: Vec<(u32, u32)>,
    /// The second of the next sweep, and the seconds between sweeps.
    next_sweep: u32,
    horizon: u32,
}

impl Sweep {
    /// Off (`None`) when the avoidance distance is 0.
    pub fn new(dist: f64, motion: &MotionRules, fleet: &[Vehicle]) -> Option<Sweep> {
        if dist <= 0.0 {
            return None;
        }
        let near = dist + MARGIN;
        Some(Sweep {
            d2: dist * dist,
            near,
            near2: near * near,
            search: motion.search_speed,
            slow: motion.reach(motion.search_speed),
            fast: motion.reach(motion.search_speed.max(motion.transit_speed)),
            reach: f64::INFINITY,
            present: fleet.iter().map(|v| (-v.clock.s).max(0) as u32).collect(),
            spots: (0..fleet.len() as u32).map(|i| (f64::INFINITY, 0.0, i)).collect(),
            near_pairs: Vec::new(),
            next_sweep: 0,
            horizon: 4,
        })
    }

    /// After second `t`: mark the lower-ranked vehicle of every pair within the avoidance
    /// distance, as the plain loop's sweep would; its wait becomes its next full second (`full`).
    pub fn check(&mut self, t: u32, fleet: &mut [Vehicle], quiet: &mut [Quiet], full: &mut Wheel) {
        if t < self.next_sweep {
            for &(i, j) in &self.near_pairs {
                let (i, j) = (i as usize, j as usize);
                let ((xi, yi), (xj, yj)) = (quiet[i].approx_at(&fleet[i], t), quiet[j].approx_at(&fleet[j], t));
                if (xj - xi) * (xj - xi) + (yj - yi) * (yj - yi) <= self.near2 {
                    exact(self.d2, i, j, t, fleet, quiet, full);
                }
            }
            return;
        }
        // the next second a vehicle still to come takes part: a sweep is due then
        let mut arrival = u32::MAX;
        for s in self.spots.iter_mut() {
            let i = s.2 as usize;
            if self.present[i] > t {
                arrival = arrival.min(self.present[i]);
                s.0 = f64::INFINITY;
            } else if fleet[i].failed() {
                // a failed vehicle takes no part (issue #25)
                s.0 = f64::INFINITY;
            } else {
                (s.1, s.0) = quiet[i].approx_at(&fleet[i], t);
            }
        }
        if self.reach > self.slow {
            // a vehicle's speed, or the search speed it takes at zone entry if that is faster
            self.reach = fleet.iter().map(|v| if v.pose.speed > self.search { self.fast } else { self.slow }).fold(self.slow, f64::max);
        }
        settle(&mut self.spots, |a, b| a.0 > b.0);
        let horizon = self.horizon.min(arrival.saturating_sub(t + 1));
        // a pair farther apart than this cannot come within the avoidance distance before the
        // next sweep
        let radius = self.near + 2.0 * self.reach * horizon as f64;
        let (near2, radius2, d2) = (self.near2, radius * radius, self.d2);
        self.near_pairs.clear();
        let spots = &self.spots;
        for a in 0..spots.len() {
            let (yi, xi, i) = spots[a];
            if yi == f64::INFINITY {
                break;
            }
            for &(yj, xj, j) in &spots[a + 1..] {
                let dy = yj - yi;
                if dy > radius {
                    break;
                }
                let dx = xj - xi;
                let r2 = dx * dx + dy * dy;
                if r2 <= radius2 {
                    // (near <= radius: a pair within the avoidance distance is listed too)
                    self.near_pairs.push((i, j));
                    if r2 <= near2 {
                        exact(d2, i as usize, j as usize, t, fleet, quiet, full);
                    }
                }
            }
        }
        self.next_sweep = t + horizon + 1;
        // a list checked every second should cost about what the sweep costs a second (each
        // listed pair about half a vehicle's share of a sweep)
        let (listed, n) = (self.near_pairs.len() * (horizon as usize + 1), self.spots.len());
        if listed < n {
            self.horizon = (self.horizon + 1).min(HORIZON);
        } else if listed > 2 * n {
            self.horizon = self.horizon.saturating_sub(1).max(1);
        }
    }
}

/// A pair within the avoidance distance or nearly: both replayed to `t` and tested as the
/// plain loop tests them.
#[inline]
fn exact(d2: f64, i: usize, j: usize, t: u32, fleet: &mut [Vehicle], quiet: &mut [Quiet], full: &mut Wheel) {
    if fleet[i].failed() || fleet[j].failed() {
        return;
    }
    quiet[i].catch_up(&mut fleet[i], t);
    quiet[j].catch_up(&mut fleet[j], t);
    let (a, b) = (&fleet[i], &fleet[j]);
    let (dx, dy) = (b.pose.x - a.pose.x, b.pose.y - a.pose.y);
    if dx * dx + dy * dy <= d2 {
        let k = i.max(j);
        mark(&mut fleet[k], &mut quiet[k], t, full);
    }
}

/// The lower-ranked (higher-numbered) vehicle of a close pair waits the next second (bug_avoid),
/// which becomes its next full second (in `full`).
#[cold]
fn mark(v: &mut Vehicle, q: &mut Quiet, t: u32, full: &mut Wheel) {
    v.clock.yield_next = true;
    if q.until > t {
        // its quiet run ends here
        q.until = t;
        q.moves_until = q.moves_until.min(t);
        full.insert(v.id as usize, t + 1, t);
    }
}

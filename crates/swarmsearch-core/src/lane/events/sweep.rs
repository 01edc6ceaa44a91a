//! The event engine's avoidance sweep: after a second, the pairs within the avoidance distance
//! (lane/avoidance.rs) found without replaying the quiet vehicles. Each vehicle's quiet run
//! until its next full second (where its straight run, or its wait, puts it: `Quiet::approx_at`)
//! gives its position at any second to within rounding. The fleet, sorted along the lane by
//! planned position, is swept as the plain loop sweeps it (`Crowd`; a dense fleet split into
//! columns across the lane first, events/columns.rs), and only a pair whose planned distance is
//! within the avoidance distance or nearly is replayed (`Quiet::catch_up`) and tested exactly as
//! the plain loop tests it, so the marks are the same (a mark does not depend on the order the
//! pairs are met in).
//!
//! A sweep also lists the pairs that could close in within the next `horizon` seconds (a
//! vehicle moves at most its reach a second, so a pair farther apart than the avoidance
//! distance plus 2 reach horizon cannot); until the next sweep only those are tested. The
//! horizon adapts to what the list costs against the sweep (it changes no mark): long for a
//! sparse fleet, short for a dense one.
//!
//! Per-pair bounds (each pair's next check in a timing wheel of pairs) were built and measured
//! against this: they cost more at every fleet size (docs/performance.md).

use super::columns::{Across, Columns, Spot};
use super::quiet::Quiet;
use super::wheel::Wheel;
use crate::lane::avoidance::settle;
use crate::lane::motion::current::Water;
use crate::lane::rules::Rules;
use crate::lane::vehicle::Vehicle;

/// The planned position of a quiet vehicle differs from its replayed one by rounding only: a
/// few ulps per second (under 1e-7 m over a day within 10 km of the origin). Pairs closer than
/// the avoidance distance plus this are replayed and tested exactly.
const MARGIN: f64 = 1e-4;

/// The vehicles within the radius ahead of each, on average, from which a sweep splits the fleet
/// into columns (measured: 1 to 8 tried, docs/performance.md).
const DENSE: f64 = 2.0;

/// The most seconds between sweeps (in between only the listed pairs are tested).
const HORIZON: u32 = 16;

pub struct Sweep {
    d2: f64,
    /// (dist + MARGIN) and its square: the pairs tested exactly.
    near: f64,
    near2: f64,
    /// The search speed, and the fastest before a vehicle enters its zone (its transit speed,
    /// if faster).
    search: f64,
    fast: f64,
    /// The fastest any vehicle goes from now on through the water (no vehicle speeds up in its
    /// zone); a second's move is at most this plus the water's (`Water::max_speed_within`).
    speed: f64,
    /// The replication's current, if any (a copy of the world's: passing that into `check`
    /// cost still water's loop 0.3 %, measured).
    water: Option<Water>,
    /// The second from which each vehicle takes part (bug_avoid: clock >= 0), and whether any
    /// may fail (a failed vehicle takes no part).
    present: Vec<u32>,
    failures: bool,
    /// The seconds vehicles still to come take part at, in order, from the next.
    arrivals: Vec<u32>,
    arrived: usize,
    /// The fleet sorted by y as of the last sweep (kept so by `settle`).
    spots: Vec<Spot>,
    /// The pairs that may come within the avoidance distance before the next sweep.
    near_pairs: Vec<(u32, u32)>,
    /// Those of a sweep's pairs within the avoidance distance or nearly.
    close: Vec<(u32, u32)>,
    /// The present vehicles in columns across the lane (its bounding box), for the sweep's scan
    /// of a dense fleet; and how many took part in the last sweep.
    columns: Columns,
    width: f64,
    length: f64,
    took_part: usize,
    /// The second of the next sweep, and the seconds between sweeps.
    next_sweep: u32,
    horizon: u32,
}

impl Sweep {
    /// Off (`None`) when the avoidance distance is 0.
    pub fn new(rules: &Rules, (width, length): (f64, f64), water: Option<&Water>, fleet: &[Vehicle]) -> Option<Sweep> {
        let (dist, motion) = (rules.avoidance.distance, &rules.motion);
        if dist <= 0.0 {
            return None;
        }
        let near = dist + MARGIN;
        let present: Vec<u32> = fleet.iter().map(|v| (-v.clock.s).max(0) as u32).collect();
        Some(Sweep {
            d2: dist * dist,
            near,
            near2: near * near,
            search: motion.search_speed,
            fast: motion.search_speed.max(motion.transit_speed),
            speed: f64::INFINITY,
            water: water.cloned(),
            arrivals: {
                let mut a = present.clone();
                a.sort_unstable();
                a.dedup();
                a
            },
            present,
            failures: rules.failures.on,
            arrived: 0,
            spots: (0..fleet.len() as u32).map(|id| Spot { y: f64::INFINITY, x: 0.0, id, column: 0 }).collect(),
            near_pairs: Vec::new(),
            close: Vec::new(),
            columns: Columns::default(),
            width,
            length,
            took_part: 0,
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
                let ((xi, yi), (xj, yj)) = (quiet[i].approx_at(t), quiet[j].approx_at(t));
                if (xj - xi) * (xj - xi) + (yj - yi) * (yj - yi) <= self.near2 {
                    exact(self.d2, i, j, t, fleet, quiet, full);
                }
            }
            return;
        }
        // the next second a vehicle still to come takes part: a sweep is due then
        while self.arrived < self.arrivals.len() && self.arrivals[self.arrived] <= t {
            self.arrived += 1;
        }
        let arrival = self.arrivals.get(self.arrived).copied().unwrap_or(u32::MAX);
        if self.speed > self.search {
            // a vehicle's speed, or the search speed it takes at zone entry if that is faster
            self.speed = if fleet.iter().any(|v| v.pose.speed > self.search) { self.fast } else { self.search };
        }
        let horizon = self.horizon.min(arrival.saturating_sub(t + 1));
        // the most a vehicle moves in a second before the next sweep, and a pair farther apart
        // than this radius cannot come within the avoidance distance before it
        let reach = self.speed + self.water.as_ref().map_or(0.0, |w| w.max_speed_within(t + 1, t + 1 + horizon));
        let radius = self.near + 2.0 * reach * horizon as f64;
        // columns pay where a sweep along y alone would meet several vehicles within the radius
        // ahead of each (the fleet spread along the lane)
        let dense = self.took_part as f64 * radius >= DENSE * self.length;
        let across = if dense { self.columns.across(self.width, radius) } else { Across::one() };
        for s in self.spots.iter_mut() {
            let i = s.id as usize;
            if self.present[i] > t || (self.failures && fleet[i].failed()) {
                // (a failed vehicle takes no part: issue #25)
                s.y = f64::INFINITY;
            } else {
                (s.x, s.y) = quiet[i].approx_at(t);
                if across.n > 1 {
                    s.column = self.columns.count(s.x, &across);
                }
            }
        }
        settle(&mut self.spots, |a, b| a.y > b.y);
        let present = self.spots.partition_point(|s| s.y < f64::INFINITY);
        self.took_part = present;
        let columns = self.columns.sort(&self.spots[..present], &across);
        columns.pairs(radius, self.near2, &mut self.near_pairs, &mut self.close);
        for &(i, j) in &self.close {
            exact(self.d2, i as usize, j as usize, t, fleet, quiet, full);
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

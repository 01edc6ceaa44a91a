//! The event engine's avoidance: the close pairs of every second found without replaying the
//! quiet vehicles. Each vehicle's plan until its next full second (where its straight run, or
//! its wait, puts it: `Vehicle::approx_at`) gives its position at any second to within
//! rounding; only a pair whose
//! planned distance is within the avoidance distance or nearly is replayed (`Vehicle::catch_up`)
//! and tested exactly as the plain loop's sweep tests it, so the marks are the same.
//!
//! Two ways to find those pairs (`Spacing::new` picks by fleet size; measured in
//! docs/performance.md):
//! * `Pairs` (pairs.rs): per-pair bounds. A vehicle moves at most its reach a second, so a
//!   pair at distance d cannot come within the avoidance distance D for (d - D) / (reach_i +
//!   reach_j) seconds; each pair has its next check in a timing wheel. Pairs far apart cost
//!   almost nothing: for small fleets.
//! * `Sweep` (sweep.rs): the plain loop's sweep along the lane over planned positions, skipped
//!   while the fleet's closest pair cannot have closed in: for large, dense fleets, where some
//!   pair is always near and the pairs would be too many.

use super::pairs::Pairs;
use super::sweep::Sweep;
use crate::lane::schedule::Wheel;
use crate::lane::vehicle::Vehicle;

/// The planned position of a quiet vehicle differs from its replayed one by rounding only: a
/// few ulps per second (under 1e-7 m over a day within 10 km of the origin). Pairs closer than
/// the avoidance distance plus this are replayed and tested exactly.
pub(super) const MARGIN: f64 = 1e-4;

/// Fleets up to this size use per-pair bounds; larger ones the sweep.
const PAIRS_UP_TO: usize = 64;

/// What both ways share: the distances and the speeds that bound a vehicle's move.
pub(super) struct Plans {
    pub dist: f64,
    d2: f64,
    pub near2: f64,
    /// The search speed, and the fastest a vehicle moves before it enters its zone (its
    /// transit speed, if faster).
    slow: f64,
    pub fast: f64,
}

impl Plans {
    /// How far vehicle `v` may move in a second from now on: its speed, or the search speed
    /// it takes at zone entry if that is faster.
    #[inline]
    pub fn reach(&self, v: &Vehicle) -> f64 {
        if v.speed > self.slow { self.fast } else { self.slow }
    }

    /// A pair within the avoidance distance or nearly: both replayed to `t` and tested as the
    /// plain loop tests them.
    #[inline]
    pub fn exact(&mut self, i: usize, j: usize, t: u32, fleet: &mut [Vehicle], full: &mut Wheel) {
        fleet[i].catch_up(t);
        fleet[j].catch_up(t);
        let (a, b) = (&fleet[i], &fleet[j]);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        if dx * dx + dy * dy <= self.d2 {
            mark(&mut fleet[i.max(j)], t, full);
        }
    }
}

/// The lower-ranked (higher-numbered) vehicle of a close pair waits the next second (bug_avoid),
/// which becomes its next full second (in `full`).
#[cold]
fn mark(v: &mut Vehicle, t: u32, full: &mut Wheel) {
    v.yield_next = true;
    if v.quiet.until > t {
        // its quiet run ends here
        v.quiet.until = t;
        v.quiet.moves_until = v.quiet.moves_until.min(t);
        full.insert(v.id as usize, t + 1, t);
    }
}

pub struct Spacing {
    plans: Plans,
    way: Way,
}

enum Way {
    Pairs(Pairs),
    Sweep(Sweep),
}

impl Spacing {
    /// Off (`None`) when the avoidance distance is 0.
    pub fn new(dist: f64, search_speed: f64, transit_speed: f64, fleet: &[Vehicle]) -> Option<Spacing> {
        if dist <= 0.0 {
            return None;
        }
        let fast = search_speed.max(transit_speed);
        let plans = Plans { dist, d2: dist * dist, near2: (dist + MARGIN) * (dist + MARGIN), slow: search_speed, fast };
        // present from the second its clock reaches 0 (bug_avoid: clock >= 0)
        let present: Vec<u32> = fleet.iter().map(|v| (-v.clock).max(0) as u32).collect();
        let way = if fleet.len() <= PAIRS_UP_TO { Way::Pairs(Pairs::new(&present)) } else { Way::Sweep(Sweep::new(present)) };
        Some(Spacing { plans, way })
    }

    /// After second `t`: mark the lower-ranked vehicle of every pair within the avoidance
    /// distance, as the plain loop's sweep would.
    #[inline]
    pub fn check(&mut self, t: u32, fleet: &mut [Vehicle], full: &mut Wheel) {
        match &mut self.way {
            Way::Pairs(p) => p.check(&mut self.plans, t, fleet, full),
            Way::Sweep(s) => s.check(&mut self.plans, t, fleet, full),
        }
    }
}

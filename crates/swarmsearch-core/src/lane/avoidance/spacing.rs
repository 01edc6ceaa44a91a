//! The event engine's avoidance: after a second, the pairs within the avoidance distance found
//! without replaying the quiet vehicles. Each vehicle's plan until its next full second (where
//! its straight run, or its wait, puts it: `Vehicle::approx_at`) gives its position at any
//! second to within rounding. The fleet, sorted along the lane by planned position, is swept as
//! the plain loop sweeps it (mod.rs), and only a pair whose planned distance is within the
//! avoidance distance or nearly is replayed (`Vehicle::catch_up`) and tested exactly as the
//! plain loop tests it, so the marks are the same. The sweep is skipped while the fleet's
//! closest pair cannot have closed in: a vehicle moves at most its reach a second.
//!
//! Per-pair bounds (each pair's next check in a timing wheel of pairs) were built and measured
//! against this: they cost more at every fleet size (docs/performance.md).

use crate::lane::schedule::Wheel;
use crate::lane::vehicle::Vehicle;

/// The planned position of a quiet vehicle differs from its replayed one by rounding only: a
/// few ulps per second (under 1e-7 m over a day within 10 km of the origin). Pairs closer than
/// the avoidance distance plus this are replayed and tested exactly.
const MARGIN: f64 = 1e-4;

/// How far the sweep looks for the closest pair, m.
const LOOK: f64 = 10.0;

/// A vehicle where its plan puts it: (y, x, rank); a vehicle not yet present at y = infinity.
type Spot = (f64, f64, u32);

pub struct Spacing {
    dist: f64,
    d2: f64,
    /// (dist + MARGIN) and its square: the pairs tested exactly.
    near: f64,
    near2: f64,
    /// The search speed, and the fastest a vehicle moves before it enters its zone (its
    /// transit speed, if faster).
    slow: f64,
    fast: f64,
    /// The most any vehicle moves in a second from now on (no vehicle speeds up in its zone).
    reach: f64,
    /// The second from which each vehicle takes part (bug_avoid: clock >= 0).
    present: Vec<u32>,
    /// The fleet sorted by y as of the last sweep (kept so by an insertion sort).
    spots: Vec<Spot>,
    /// No pair can be within the avoidance distance up to this second.
    quiet_until: u32,
}

impl Spacing {
    /// Off (`None`) when the avoidance distance is 0.
    pub fn new(dist: f64, search_speed: f64, transit_speed: f64, fleet: &[Vehicle]) -> Option<Spacing> {
        if dist <= 0.0 {
            return None;
        }
        let near = dist + MARGIN;
        Some(Spacing {
            dist,
            d2: dist * dist,
            near,
            near2: near * near,
            slow: search_speed,
            fast: search_speed.max(transit_speed),
            reach: f64::INFINITY,
            present: fleet.iter().map(|v| (-v.clock).max(0) as u32).collect(),
            spots: (0..fleet.len() as u32).map(|i| (f64::INFINITY, 0.0, i)).collect(),
            quiet_until: 0,
        })
    }

    /// After second `t`: mark the lower-ranked vehicle of every pair within the avoidance
    /// distance, as the plain loop's sweep would; its wait becomes its next full second (`full`).
    pub fn check(&mut self, t: u32, fleet: &mut [Vehicle], full: &mut Wheel) {
        if t <= self.quiet_until {
            return;
        }
        let mut all_present = true;
        for s in self.spots.iter_mut() {
            let i = s.2 as usize;
            if self.present[i] > t {
                all_present = false;
                s.0 = f64::INFINITY;
            } else {
                (s.1, s.0) = fleet[i].approx_at(t);
            }
        }
        if self.reach > self.slow {
            // a vehicle's speed, or the search speed it takes at zone entry if that is faster
            self.reach = fleet.iter().map(|v| if v.speed > self.slow { self.fast } else { self.slow }).fold(self.slow, f64::max);
        }
        // insertion: a nearly sorted fleet costs about one comparison a vehicle
        let o = &mut self.spots;
        for i in 1..o.len() {
            let mut k = i;
            while k > 0 && o[k - 1].0 > o[k].0 {
                o.swap(k - 1, k);
                k -= 1;
            }
        }
        // the sweep looks as far ahead as the closest pair so far (for the skip), and no nearer
        // than `near` (for the marks); once the closest pair rules out any skip, `near` will do
        let (near, near2, d2) = (self.near, self.near2, self.d2);
        let no_skip = near + 2.0 * self.reach;
        let mut closest = LOOK;
        let mut window = LOOK.max(near);
        let spots = &self.spots;
        for a in 0..spots.len() {
            let (yi, xi, i) = spots[a];
            if yi == f64::INFINITY {
                break;
            }
            for &(yj, xj, j) in &spots[a + 1..] {
                let dy = yj - yi;
                if dy > window {
                    break;
                }
                let dx = xj - xi;
                let r2 = dx * dx + dy * dy;
                if r2 <= near2 {
                    exact(d2, i as usize, j as usize, t, fleet, full);
                }
                if r2 < closest * closest {
                    closest = r2.sqrt();
                    window = if closest < no_skip { near } else { closest.max(near) };
                }
            }
        }
        // every pair stays out of the avoidance distance for (closest - D) / (2 reach) seconds
        let k = (closest - self.dist - MARGIN) / (2.0 * self.reach);
        self.quiet_until = if all_present && k >= 1.0 { t + k.min(1e6) as u32 } else { t };
    }
}

/// A pair within the avoidance distance or nearly: both replayed to `t` and tested as the
/// plain loop tests them.
#[inline]
fn exact(d2: f64, i: usize, j: usize, t: u32, fleet: &mut [Vehicle], full: &mut Wheel) {
    fleet[i].catch_up(t);
    fleet[j].catch_up(t);
    let (a, b) = (&fleet[i], &fleet[j]);
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    if dx * dx + dy * dy <= d2 {
        mark(&mut fleet[i.max(j)], t, full);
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

//! The sweep over planned positions (spacing.rs): the plain loop's sweep along the lane, run
//! after a second only once the fleet's closest pair may have closed in.

use super::spacing::{Plans, MARGIN};
use crate::lane::schedule::Wheel;
use crate::lane::vehicle::Vehicle;

/// How far the sweep looks for the closest pair, m.
const LOOK: f64 = 10.0;

/// A vehicle where its plan puts it: (y, x, rank); a vehicle not yet present at y = infinity.
type Spot = (f64, f64, u32);

pub(super) struct Sweep {
    /// The second from which each vehicle takes part.
    present: Vec<u32>,
    /// The fleet sorted by y as of the last sweep (an insertion sort keeps it so: O(vehicles)
    /// when few swap places).
    spots: Vec<Spot>,
    /// No pair can be within the avoidance distance up to this second.
    quiet_until: u32,
}

impl Sweep {
    pub(super) fn new(present: Vec<u32>) -> Sweep {
        let spots = (0..present.len() as u32).map(|i| (f64::INFINITY, 0.0, i)).collect();
        Sweep { present, spots, quiet_until: 0 }
    }

    pub(super) fn check(&mut self, plans: &mut Plans, t: u32, fleet: &mut [Vehicle], full: &mut Wheel) {
        if t <= self.quiet_until {
            return;
        }
        let mut all_present = true;
        let mut reach: f64 = 0.0;
        for s in self.spots.iter_mut() {
            let i = s.2 as usize;
            if self.present[i] > t {
                all_present = false;
                s.0 = f64::INFINITY;
            } else {
                (s.1, s.0) = fleet[i].approx_at(t);
                reach = reach.max(plans.reach(&fleet[i]));
            }
        }
        let o = &mut self.spots;
        for i in 1..o.len() {
            let mut k = i;
            while k > 0 && o[k - 1].0 > o[k].0 {
                o.swap(k - 1, k);
                k -= 1;
            }
        }
        let near = plans.dist + MARGIN;
        let mut closest = LOOK;
        for a in 0..self.spots.len() {
            let (yi, xi, i) = self.spots[a];
            if yi == f64::INFINITY {
                break;
            }
            for &(yj, xj, j) in &self.spots[a + 1..] {
                let dy = yj - yi;
                if dy >= closest && dy > near {
                    break;
                }
                let dx = xj - xi;
                let r2 = dx * dx + dy * dy;
                if r2 <= plans.near2 {
                    plans.exact(i as usize, j as usize, t, fleet, full);
                }
                if r2 < closest * closest {
                    closest = r2.sqrt();
                }
            }
        }
        // every pair stays out of the avoidance distance for (closest - D) / (2 reach) seconds
        let k = (closest - plans.dist - MARGIN) / (2.0 * reach);
        self.quiet_until = if all_present && k >= 1.0 { t + k.min(1e6) as u32 } else { t };
    }
}

//! Vehicle-to-vehicle avoidance by rank (bug_avoid): after every second, a vehicle within the
//! avoidance distance of a higher-ranked (lower-numbered) vehicle waits the next second.
//!
//! The plain loop finds the close pairs with `Crowd` (below): every second, the fleet kept
//! sorted along the lane (y; an insertion sort of a nearly sorted order is O(vehicles)) and
//! swept. The event engine finds the very same pairs with its own sweep (lane/events/sweep.rs)
//! without replaying the quiet vehicles: from each vehicle's quiet run, and only once the
//! closest pair may have closed in.

use crate::lane::vehicle::Vehicle;

/// Sort `o` by insertion, `after(a, b)` saying a belongs after b: a fleet sorted along the lane a
/// second ago is nearly sorted now, and costs about one comparison a vehicle.
#[inline]
pub(crate) fn settle<T>(o: &mut [T], after: impl Fn(&T, &T) -> bool) {
    for i in 1..o.len() {
        let mut k = i;
        while k > 0 && after(&o[k - 1], &o[k]) {
            o.swap(k - 1, k);
            k -= 1;
        }
    }
}

pub struct Crowd {
    dist: f64,
    /// Vehicle indices sorted by y.
    order: Vec<u32>,
}

impl Crowd {
    pub fn new(dist: f64, vehicles: usize) -> Crowd {
        Crowd { dist, order: (0..vehicles as u32).collect() }
    }

    /// Mark every vehicle that must yield next second.
    pub fn apply(&mut self, vehicles: &mut [Vehicle]) {
        if self.dist <= 0.0 {
            return;
        }
        settle(&mut self.order, |a, b| vehicles[*a as usize].pose.y > vehicles[*b as usize].pose.y);
        let d2 = self.dist * self.dist;
        for a in 0..self.order.len() {
            let i = self.order[a] as usize;
            if !vehicles[i].present() {
                continue;
            }
            let (xi, yi) = (vehicles[i].pose.x, vehicles[i].pose.y);
            for &j in &self.order[a + 1..] {
                let j = j as usize;
                let dy = vehicles[j].pose.y - yi;
                if dy > self.dist {
                    break;
                }
                if !vehicles[j].present() {
                    continue;
                }
                let dx = vehicles[j].pose.x - xi;
                if dx * dx + dy * dy <= d2 {
                    // the lower-ranked (higher-numbered) of the two waits
                    vehicles[i.max(j)].clock.yield_next = true;
                }
            }
        }
    }
}

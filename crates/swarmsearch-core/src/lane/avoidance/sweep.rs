//! The sweep over planned positions (spacing.rs): the plain loop's sweep along the lane, run
//! after a second only once the fleet's closest pair may have closed in.

use super::spacing::{Plans, MARGIN};
use crate::lane::schedule::Wheel;
use crate::lane::vehicle::Vehicle;

/// How far the sweep looks for the closest pair, m.
const LOOK: f64 = 10.0;

pub(super) struct Sweep {
    /// The second from which each vehicle takes part.
    present: Vec<u32>,
    /// The planned positions of the last sweep, and the vehicles sorted by y.
    at: Vec<(f64, f64)>,
    order: Vec<u32>,
    /// No pair can be within the avoidance distance up to this second.
    quiet_until: u32,
}

impl Sweep {
    pub(super) fn new(present: Vec<u32>) -> Sweep {
        let n = present.len();
        Sweep { present, at: vec![(0.0, 0.0); n], order: (0..n as u32).collect(), quiet_until: 0 }
    }

    pub(super) fn check(&mut self, plans: &mut Plans, t: u32, fleet: &mut [Vehicle], full: &mut Wheel) {
        if t <= self.quiet_until {
            return;
        }
        for (a, p) in self.at.iter_mut().zip(&plans.plans) {
            *a = p.at(t);
        }
        let (at, o) = (&self.at, &mut self.order);
        for i in 1..o.len() {
            let mut k = i;
            while k > 0 && at[o[k - 1] as usize].1 > at[o[k] as usize].1 {
                o.swap(k - 1, k);
                k -= 1;
            }
        }
        let near = plans.dist + MARGIN;
        let mut closest = LOOK;
        let mut all_present = true;
        for a in 0..self.order.len() {
            let i = self.order[a] as usize;
            if self.present[i] > t {
                all_present = false;
                continue;
            }
            let (xi, yi) = self.at[i];
            for &j in &self.order[a + 1..] {
                let j = j as usize;
                let dy = self.at[j].1 - yi;
                if dy >= closest && dy > near {
                    break;
                }
                if self.present[j] > t {
                    continue;
                }
                let dx = self.at[j].0 - xi;
                let r2 = dx * dx + dy * dy;
                if r2 <= plans.near2 {
                    plans.exact(i, j, t, fleet, full);
                }
                if r2 < closest * closest {
                    closest = r2.sqrt();
                }
            }
        }
        // every pair stays out of the avoidance distance for (closest - D) / (2 fast) seconds
        let k = (closest - plans.dist - MARGIN) / (2.0 * plans.fast);
        self.quiet_until = if all_present && k >= 1.0 { t + k.min(1e6) as u32 } else { t };
    }
}

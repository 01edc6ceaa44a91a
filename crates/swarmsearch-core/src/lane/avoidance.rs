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
/// second ago is nearly sorted now, and costs about one comparison a vehicle. An element out of
/// place is lifted out and the ones before it that belong after it moved up one each (a stable
/// sort: equal elements keep their order).
#[inline]
pub(crate) fn settle<T: Copy>(o: &mut [T], after: impl Fn(&T, &T) -> bool) {
    for i in 1..o.len() {
        if !after(&o[i - 1], &o[i]) {
            continue;
        }
        let x = o[i];
        let mut k = i;
        while k > 0 && after(&o[k - 1], &x) {
            o[k] = o[k - 1];
            k -= 1;
        }
        o[k] = x;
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

#[cfg(test)]
mod tests {
    use super::settle;
    use crate::common::rng::Stream;

    #[test]
    fn settle_is_a_stable_sort() {
        // nearly sorted keys (a fleet a second later), ties included, against the library's
        // stable sort
        let mut rng = Stream::new(7, 0);
        for n in [0, 1, 2, 5, 64, 1000] {
            let mut o: Vec<(f64, u32)> = (0..n).map(|i| ((i / 3) as f64 + (rng.uniform() * 4.0).floor() - 2.0, i)).collect();
            o[..n as usize / 2].reverse();
            let mut want = o.clone();
            want.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
            settle(&mut o, |a, b| a.0 > b.0);
            assert_eq!(o, want, "{n} elements");
        }
    }
}

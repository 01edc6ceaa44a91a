//! Vehicle-to-vehicle avoidance by rank (bug_avoid): after every second, a vehicle within the
//! avoidance distance of a higher-ranked (lower-numbered) vehicle waits the next second.
//!
//! The fleet is kept sorted along the lane (y), which changes little from one second to the next
//! (an insertion sort is then O(vehicles)); a sweep over it finds the close pairs without testing
//! all of them, and the closest pair bounds how many seconds must pass before any pair can be
//! close (the quiet seconds of lane/vehicle/coast.rs).

use crate::lane::vehicle::Vehicle;

pub struct Crowd {
    dist: f64,
    /// Vehicle indices sorted by y.
    order: Vec<u32>,
}

/// How far the sweep looks for the closest pair, m.
const LOOK: f64 = 10.0;

impl Crowd {
    pub fn new(dist: f64, vehicles: usize) -> Crowd {
        Crowd { dist, order: (0..vehicles as u32).collect() }
    }

    fn sort(&mut self, vehicles: &[Vehicle]) {
        let o = &mut self.order;
        for i in 1..o.len() {
            let mut k = i;
            while k > 0 && vehicles[o[k - 1] as usize].y > vehicles[o[k] as usize].y {
                o.swap(k - 1, k);
                k -= 1;
            }
        }
    }

    /// Mark every vehicle that must yield next second; returns the distance of the closest pair
    /// of present vehicles (or LOOK if none is closer).
    pub fn apply(&mut self, vehicles: &mut [Vehicle]) -> f64 {
        if self.dist <= 0.0 {
            return LOOK;
        }
        self.sort(vehicles);
        let d2 = self.dist * self.dist;
        let mut closest = LOOK;
        for a in 0..self.order.len() {
            let i = self.order[a] as usize;
            if !vehicles[i].present() {
                continue;
            }
            let (xi, yi) = (vehicles[i].x, vehicles[i].y);
            for &j in &self.order[a + 1..] {
                let j = j as usize;
                let dy = vehicles[j].y - yi;
                if dy >= closest && dy > self.dist {
                    break;
                }
                if !vehicles[j].present() {
                    continue;
                }
                let dx = vehicles[j].x - xi;
                let r2 = dx * dx + dy * dy;
                if r2 <= d2 {
                    // the lower-ranked (higher-numbered) of the two waits
                    vehicles[i.max(j)].yield_next = true;
                }
                // a root only for a pair that may be the closest (the slack keeps every pair with
                // sqrt(r2) < closest, so the minimum is the one of all the roots)
                if r2 <= closest * closest * (1.0 + 1e-9) {
                    closest = closest.min(r2.sqrt());
                }
            }
        }
        closest
    }

    /// After an `apply` at second `t` that found the closest pair at `closest`: the last second
    /// up to which no two vehicles can come within the avoidance distance, so `apply` would mark
    /// nobody (t itself while any vehicle is still queued at a release corner).
    pub fn quiet_until(&self, t: u32, closest: f64, vehicles: &[Vehicle]) -> u32 {
        if self.dist <= 0.0 {
            return u32::MAX;
        }
        if vehicles.iter().any(|v| !v.present()) {
            return t;
        }
        let closing = 2.0 * vehicles.iter().map(|v| v.speed).fold(0.0, f64::max);
        let k = ((closest - self.dist - 1e-7) / closing).floor();
        if closing > 0.0 && k >= 1.0 { t + k as u32 } else { t }
    }
}

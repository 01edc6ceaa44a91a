//! Per-pair bounds (spacing.rs): each pair's next check, the earliest second at which it may be
//! within the avoidance distance, in a timing wheel of pairs.

use super::spacing::{Plans, MARGIN};
use crate::lane::schedule::{pop, Wheel};
use crate::lane::vehicle::Vehicle;

pub(super) struct Pairs {
    /// Pair p is vehicles pairs[p] (lower rank first); its next check is next[p].
    pairs: Vec<(u32, u32)>,
    next: Vec<u32>,
    checks: Wheel,
}

impl Pairs {
    /// `present[i]`: the second from which vehicle i takes part.
    pub(super) fn new(present: &[u32]) -> Pairs {
        let n = present.len() as u32;
        let pairs: Vec<(u32, u32)> = (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))).collect();
        let mut checks = Wheel::new(pairs.len());
        // a pair is first checked after the first second both are present
        let next: Vec<u32> = pairs.iter().map(|&(i, j)| present[i as usize].max(present[j as usize]).max(1)).collect();
        for (p, &at) in next.iter().enumerate() {
            checks.insert(p, at, 0);
        }
        Pairs { pairs, next, checks }
    }

    /// The pairs due after second `t`: each tested, and given its next check.
    pub(super) fn check(&mut self, plans: &mut Plans, t: u32, fleet: &mut [Vehicle], full: &mut Wheel) {
        for k in 0..self.checks.words() {
            let mut word = self.checks.take(t, k);
            while let Some(p) = pop(&mut word, k) {
                let next = self.next[p];
                if next != t {
                    // parked far ahead
                    self.checks.insert(p, next, t);
                    continue;
                }
                let (i, j) = (self.pairs[p].0 as usize, self.pairs[p].1 as usize);
                let (a, b) = (&fleet[i], &fleet[j]);
                let ((xi, yi), (xj, yj)) = (a.approx_at(t), b.approx_at(t));
                let r2 = (xj - xi) * (xj - xi) + (yj - yi) * (yj - yi);
                let mut seconds = 1;
                if r2 <= plans.near2 {
                    plans.exact(i, j, t, fleet, full);
                } else {
                    let s = (r2.sqrt() - plans.dist - MARGIN) / (plans.reach(a) + plans.reach(b));
                    if s >= 1.0 {
                        seconds = s.min(1e6) as u32;
                    }
                }
                self.next[p] = t + seconds;
                self.checks.insert(p, t + seconds, t);
            }
        }
    }
}

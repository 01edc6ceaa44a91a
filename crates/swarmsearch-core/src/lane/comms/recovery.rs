//! Recovery at the mission's end (issue #25: `failures.reporting = "on-recovery"` with a limited
//! `comms.station_range_m`): which vehicles the station reaches then, through the chains of
//! links of one more exchange. What they found is counted by `vehicle::failure::recover`.

use super::Net;

impl Net {
    /// Whether the station hears a vehicle at `p`: within its range, the link not lost (a draw
    /// only then).
    #[inline]
    pub(super) fn station_hears(&mut self, p: (f64, f64)) -> bool {
        let (sx, sy, r) = (self.rules.station.0, self.rules.station.1, self.rules.station_range);
        let (dx, dy) = (p.0 - sx, p.1 - sy);
        !(dx * dx + dy * dy >= r * r || (self.rules.loss_p > 0.0 && self.rng.chance(self.rules.loss_p)))
    }

    /// Recovery at the mission's end (`failures.reporting = "on-recovery"`), the fleet at `pos`
    /// (silent radios out of range): the vehicles the station reaches, each through a chain of
    /// links within the range (an exchange's links, each lost with `loss_p`) to a vehicle within
    /// its range (that link lost with `loss_p` too). Views are not merged and nothing is
    /// credited: what the recovered vehicles found is counted by `vehicle::failure::recover`.
    /// With an unlimited station range every vehicle is reached (and nothing is drawn).
    pub fn recovered(&mut self, pos: impl Iterator<Item = (f64, f64)>) -> Vec<bool> {
        if !self.rules.station_range.is_finite() {
            return vec![true; self.n];
        }
        let mut at = std::mem::take(&mut self.pos);
        at.clear();
        at.extend(pos);
        self.link(&at);
        self.components();
        for (i, &p) in at.iter().enumerate() {
            let g = self.group[i] as usize;
            if !self.heard[g] && self.station_hears(p) {
                self.heard[g] = true;
            }
        }
        self.pos = at;
        (0..self.n).map(|i| self.heard[self.group[i] as usize]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::rules;
    use super::super::{out_of_range, Net};
    use crate::common::rng::Stream;

    #[test]
    fn at_recovery_the_station_reaches_the_chains_to_it() {
        // station at the origin hearing 5 m; 0 at 3 m, 1 linked to 0, 2 alone, 3 silent (failed)
        let pos = [(3.0, 0.0), (12.0, 0.0), (40.0, 0.0), out_of_range(3)];
        let mut net = Net::new(&rules(10.0, 0, 0.0, 5.0), 4, &[true], 0, &Stream::new(1, 0));
        assert_eq!(net.recovered(pos.iter().copied()), [true, true, false, false]);
        // a station range of 0 reaches no one; an unlimited one every vehicle
        let mut none = Net::new(&rules(10.0, 0, 0.0, 0.0), 4, &[true], 0, &Stream::new(1, 0));
        assert_eq!(none.recovered([(0.0, 0.0); 4].into_iter()), [false; 4]);
        let mut all = Net::new(&rules(10.0, 0, 0.0, f64::INFINITY), 4, &[true], 0, &Stream::new(1, 0));
        assert_eq!(all.recovered(pos.iter().copied()), [true; 4]);
    }
}

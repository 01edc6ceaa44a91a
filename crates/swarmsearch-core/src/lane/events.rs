//! The event engine (issue #13): a replication's seconds with a vehicle visited only at its
//! events, its full seconds (the end of a quiet run, lane/vehicle/coast.rs, or every second while
//! it is not in one), which come out of a timing wheel of seconds (lane/schedule.rs) in rank
//! order. Between them a vehicle is not touched: its quiet seconds are replayed, with the very
//! additions its full seconds would make, when someone needs its state (a pair within the
//! avoidance distance, lane/avoidance/spacing.rs; a watcher; its next full second; the
//! mission's end). Results are bit-identical to `Stepping::Plain`, which visits every vehicle
//! every second (tests/stepping.rs).

use crate::common::rng::Stream;
use crate::lane::avoidance::Spacing;
use crate::lane::replication::{Model, Tally};
use crate::lane::schedule::{pop, Wheel};
use crate::lane::vehicle::{Mode, Vehicle};
use crate::lane::world::{Board, World};

impl Model {
    /// Run the seconds of a replication on the event engine; returns its last second.
    /// `watch`, when `watching`, sees the whole fleet (replayed to the second) after every second.
    pub(crate) fn run_events(
        &self,
        w: &mut World,
        fleet: &mut [Vehicle],
        rng: &mut Stream,
        tally: &mut Tally,
        watching: bool,
        watch: &mut impl FnMut(u32, &[Vehicle], &Board),
    ) -> u32 {
        let rules = &self.rules;
        let coasting = !self.needs_plain();
        let mut full = Wheel::new(fleet.len());
        for (i, v) in fleet.iter_mut().enumerate() {
            // a queued vehicle's seconds until its release only count its clock (clock <= 0)
            v.quiet = Default::default();
            v.quiet.until = if matches!(v.mode, Mode::Queued) { (-v.clock) as u32 } else { 0 };
            full.insert(i, v.quiet.until + 1, 0);
        }
        let mut spacing = Spacing::new(rules.vehicle_distance, rules.search_speed, rules.transit_speed, fleet);
        let duration = self.scenario.mission.duration_s;
        let mut end = duration;
        for t in 1..=duration {
            w.board.now = t;
            for k in 0..full.words() {
                let mut word = full.take(t, k);
                while let Some(i) = pop(&mut word, k) {
                    let v = &mut fleet[i];
                    if v.quiet.until + 1 != t {
                        // parked far ahead, or moved earlier (a wait for avoidance)
                        if v.quiet.until >= t {
                            full.insert(i, v.quiet.until + 1, t);
                        }
                        continue;
                    }
                    v.catch_up(t - 1);
                    v.second(w, rules, rng);
                    v.quiet.synced = t;
                    v.quiet.until = t;
                    v.quiet.moves_until = t;
                    if coasting {
                        v.plan_quiet(t, w, rules);
                    }
                    full.insert(i, v.quiet.until + 1, t);
                }
            }
            if let Some(s) = spacing.as_mut() {
                s.check(t, fleet, &mut full);
            }
            if watching {
                fleet.iter_mut().for_each(|v| v.catch_up(t));
                watch(t, fleet, &w.board);
            }
            tally.second(t, w);
            if self.mission_over(t, &w.board) {
                end = t;
                break;
            }
        }
        fleet.iter_mut().for_each(|v| v.catch_up(end));
        end
    }
}

//! `LandModel` (the scenario compiled once) and one replication's main loop; many replications
//! in chunks through `common::montecarlo`, with the same determinism contract as the lane.

use crate::common::montecarlo;
use crate::common::rng::Stream;
use crate::common::table::Table;
use super::field::{Layout, Pile, Square};
use super::metrics::{chunk_table, LandReplication, TargetOutcome};
use super::rules::Rules;
use super::spec::LandScenario;
use super::vehicle::Vehicle;
use super::world::{TargetState, World};

/// Land streams have their own keys, so they never coincide with the lane's streams.
const LAYOUT_KEY: u64 = 0x4C41_4E44_4C41_594F; // "LANDLAYO"
const MOTION_KEY: u64 = 0x4C41_4E44_4D4F_5645; // "LANDMOVE"

/// The scenario compiled once and shared read-only by all replications.
pub struct LandModel {
    pub scenario: LandScenario,
    pub rules: Rules,
    pub square: Square,
    pub pile: Pile,
}

impl LandModel {
    pub fn new(scenario: LandScenario) -> LandModel {
        let rules = Rules::new(&scenario);
        let f = &scenario.field;
        let square = Square { side: f.side_m, fence_range: f.fence_range_m };
        let pile = Pile { x: f.side_m / 2.0, y: f.side_m / 2.0, radius: f.pile_radius_m };
        LandModel { scenario, rules, square, pile }
    }

    pub fn minutes(&self) -> usize {
        self.scenario.minutes()
    }

    /// Replication `rep`'s layout (obstacles, targets, starts), from its own stream.
    pub fn layout(&self, seed: u64, rep: u64) -> Layout {
        Layout::draw(&self.scenario, &self.square, &self.pile, &mut Stream::new(seed ^ LAYOUT_KEY, rep))
    }

    pub fn replicate(&self, seed: u64, rep: u64) -> LandReplication {
        self.replicate_with(seed, rep, &self.layout(seed, rep), |_, _, _| {})
    }

    /// Run one replication on `layout`, calling `watch(t, fleet, world)` after every second.
    pub fn replicate_with(&self, seed: u64, rep: u64, layout: &Layout, mut watch: impl FnMut(u32, &[Vehicle], &World)) -> LandReplication {
        let r = &self.rules;
        let mut rng = Stream::new(seed ^ MOTION_KEY, rep);
        let n = layout.targets.len();
        let mut fleet: Vec<Vehicle> = layout.starts.iter().enumerate().map(|(i, &p)| Vehicle::new(i as u32, p, &self.square, r, &mut rng, n)).collect();
        let mut w = World { square: self.square, pile: self.pile, obstacles: &layout.obstacles, targets: &layout.targets, state: vec![TargetState::Lying; n], cleared: 0, contacts: 0 };
        let duration = self.scenario.mission.duration_s;
        let minutes = self.minutes();
        let mut curve = vec![0u32; minutes + 1];
        let mut t = 0u32;
        let mut steps = 0u64;
        let count_at = self.scenario.count_cleared_at_s();
        let mut counted = 0u32;
        let all = |w: &World| self.scenario.mission.end_when_all_cleared && w.cleared as usize == n;
        while t < duration && !all(&w) {
            t += 1;
            for v in fleet.iter_mut() {
                v.second(&mut w, r, t, &mut rng);
            }
            steps += fleet.len() as u64;
            if t <= count_at {
                counted = w.cleared; // `cleared` is counted at count_cleared_at_s, or at an earlier end
            }
            if t.is_multiple_of(60) && ((t / 60) as usize) <= minutes {
                curve[(t / 60) as usize] = w.cleared;
            }
            watch(t, &fleet, &w);
        }
        // the curve holds at its last value after an early end
        let last = (t / 60) as usize;
        for c in curve.iter_mut().skip(last + 1) {
            *c = w.cleared;
        }
        let outcomes = layout
            .targets
            .iter()
            .zip(&w.state)
            .map(|(&(x, y), s)| match *s {
                TargetState::Lying => TargetOutcome { x, y, picked_s: -1, cleared_s: -1, by: -1 },
                TargetState::Carried { by, since_s } => TargetOutcome { x, y, picked_s: since_s as i64, cleared_s: -1, by: by as i64 },
                TargetState::Cleared { by, picked_s, at_s } => TargetOutcome { x, y, picked_s: picked_s as i64, cleared_s: at_s as i64, by: by as i64 },
            })
            .collect::<Vec<_>>();
        LandReplication {
            replication: rep,
            end_s: t,
            cleared: counted,
            cleared_end: w.cleared,
            targets: n as u32,
            picked: outcomes.iter().filter(|o| o.picked_s >= 0).count() as u32,
            contacts: w.contacts,
            vehicle_steps: steps,
            curve,
            outcomes,
        }
    }

    /// Replications `first .. first + count` with `threads` threads (0: all cores), in order.
    pub fn run_chunk(&self, seed: u64, first: u64, count: u64, threads: usize) -> Result<Vec<LandReplication>, String> {
        montecarlo::run_chunk(first, count, threads, |k| self.replicate(seed, k))
    }

    /// `run_chunk`'s output tables (metrics.rs).
    pub fn chunk_table(&self, seed: u64, first: u64, count: u64, threads: usize) -> Result<Table, String> {
        Ok(chunk_table(&self.run_chunk(seed, first, count, threads)?, self.minutes()))
    }
}

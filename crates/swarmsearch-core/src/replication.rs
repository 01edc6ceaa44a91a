//! One replication of a mission: release the fleet, step every vehicle once a second, record
//! what was identified, end at the mission time or when every threat is identified (main loop).

use crate::avoidance::Crowd;
use crate::behavior::Rules;
use crate::field::{zone_assignment, Corner};
use crate::metrics::Replication;
use crate::rng::Stream;
use crate::scenario::Scenario;
use crate::vehicle::Vehicle;
use crate::world::{Board, Field};

/// A scenario compiled once and shared read-only by every replication.
pub struct Model {
    pub scenario: Scenario,
    pub rules: Rules,
    pub field: Field,
}

impl Model {
    pub fn new(scenario: Scenario) -> Model {
        let rules = Rules::new(&scenario);
        let lane = crate::field::Lane::new(&scenario);
        let field = Field::new(lane, scenario.target_list.clone(), rules.sensor_r);
        Model { scenario, rules, field }
    }

    /// Minute columns of the clearance curve: 0 ..= ceil(duration / 60).
    pub fn minutes(&self) -> usize {
        (self.scenario.mission.duration_s as usize).div_ceil(60)
    }

    /// The fleet at its release corners (init_veh).
    pub fn fleet(&self) -> Vec<Vehicle> {
        let sc = &self.scenario;
        let zones = zone_assignment(sc.fleet.vehicles, sc.lane.zones);
        zones
            .iter()
            .enumerate()
            .map(|(i, &z)| {
                let corner = if i % 2 == 0 { Corner::Left } else { Corner::Right };
                let start = self.field.lane.release_point(corner);
                Vehicle::new(i, z, sc.fleet.release_interval_s, start, corner, self.field.targets.len(), &self.rules)
            })
            .collect()
    }

    /// Run replication `rep` of the stream `seed`; `watch` sees the fleet after every second.
    pub fn replicate_with(&self, seed: u64, rep: u64, mut watch: impl FnMut(u32, &[Vehicle])) -> Replication {
        let mut rng = Stream::new(seed, rep);
        let mut fleet = self.fleet();
        let mut board = Board::new(self.field.targets.len());
        let lane = &self.field.lane;
        let mut crowd = Crowd::new(lane.width, lane.length, self.rules.vehicle_distance, fleet.len());
        let mission = &self.scenario.mission;
        let threats = self.field.threats;
        let mut curve = vec![0u32; self.minutes() + 1];
        let mut end = mission.duration_s;
        for t in 1..=mission.duration_s {
            for v in fleet.iter_mut() {
                v.second(&self.field, &mut board, &self.rules, &mut rng);
            }
            crowd.apply(&mut fleet);
            watch(t, &fleet);
            if t % 60 == 0 {
                curve[(t / 60) as usize] = board.identified_count;
            }
            if mission.end_when_all_identified && threats > 0 && board.identified_count == threats {
                end = t;
                break;
            }
        }
        // carry the final count over the rest of the mission, the last partial minute included
        let first_open = (end as usize / 60) + 1;
        for c in curve.iter_mut().skip(first_open) {
            *c = board.identified_count;
        }
        Replication::from_board(rep, end, fleet.len() as u64 * end as u64, threats, curve, board)
    }

    pub fn replicate(&self, seed: u64, rep: u64) -> Replication {
        self.replicate_with(seed, rep, |_, _| {})
    }
}

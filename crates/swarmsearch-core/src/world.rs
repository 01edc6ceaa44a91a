//! The world of one replication: the lane, the targets with their spatial grid, and what the
//! fleet has learnt of them so far.

use crate::field::Lane;
use crate::grid::Grid;
use crate::targets::Target;

/// Per-target state and counts for one replication (the thesis's struct target).
#[derive(Debug, Clone, PartialEq)]
pub struct Board {
    /// A threat has been classified TO at least once (sch_flg).
    pub identified: Vec<bool>,
    /// Any vehicle has reported the object as a TO (true or false): what a shared map would hold.
    pub reported: Vec<bool>,
    /// Classifications started (no_enc), TO and NTO outcomes (no_to, no_nto).
    pub encounters: Vec<u32>,
    pub to: Vec<u32>,
    pub nto: Vec<u32>,
    pub identified_count: u32,
    pub false_alarms: u32,
}

impl Board {
    pub fn new(n: usize) -> Board {
        Board {
            identified: vec![false; n],
            reported: vec![false; n],
            encounters: vec![0; n],
            to: vec![0; n],
            nto: vec![0; n],
            identified_count: 0,
            false_alarms: 0,
        }
    }
}

/// The fixed parts of a scenario's world, shared by all replications.
#[derive(Debug, Clone)]
pub struct Field {
    pub lane: Lane,
    pub targets: Vec<Target>,
    pub target_grid: Grid,
    pub threats: u32,
}

impl Field {
    pub fn new(lane: Lane, targets: Vec<Target>, sensor_r: f64) -> Field {
        let pts: Vec<(f64, f64)> = targets.iter().map(|t| (t.x, t.y)).collect();
        let target_grid = Grid::new(lane.width, lane.length, sensor_r.max(0.25), &pts);
        let threats = targets.iter().filter(|t| t.threat).count() as u32;
        Field { lane, targets, target_grid, threats }
    }
}

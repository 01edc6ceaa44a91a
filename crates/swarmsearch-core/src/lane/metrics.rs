//! What a replication reports, and sums over many replications that keep every figure exact
//! (integers only), whatever the order they are merged in.

use crate::lane::spec::obstacles::Rock;
use crate::lane::world::Board;

/// One replication's summary, its clearance curve and its per-target counts.
#[derive(Debug, Clone, PartialEq)]
pub struct Replication {
    pub replication: u64,
    /// Mission end: the second every threat was identified, or the mission time.
    pub end_s: u32,
    pub identified: u32,
    pub threats: u32,
    pub false_alarms: u32,
    pub encounters: u32,
    pub to_classifications: u32,
    pub nto_classifications: u32,
    /// Vehicles x seconds stepped.
    pub vehicle_steps: u64,
    /// Threats identified at t = 0, 60, 120, ... s.
    pub curve: Vec<u32>,
    /// Obstacles mapped at t = 0, 60, 120, ... s.
    pub mapped_curve: Vec<u32>,
    /// This replication's obstacles (their outcomes are in `board.rocks`).
    pub rocks: Vec<Rock>,
    pub mapped: u32,
    pub circumnavigations: u32,
    pub board: Board,
}

impl Replication {
    pub fn from_board(replication: u64, end_s: u32, vehicle_steps: u64, threats: u32, curve: Vec<u32>, board: Board) -> Self {
        Replication {
            replication,
            end_s,
            identified: board.identified_count,
            threats,
            false_alarms: board.false_alarms,
            encounters: board.encounters.iter().sum(),
            to_classifications: board.to.iter().sum(),
            nto_classifications: board.nto.iter().sum(),
            vehicle_steps,
            mapped: board.mapped_count,
            circumnavigations: board.circumnavigations,
            curve,
            mapped_curve: Vec::new(),
            rocks: Vec::new(),
            board,
        }
    }

    pub fn all_identified(&self) -> bool {
        self.identified == self.threats
    }
}

/// Per-target sums over replications (the thesis's panTO file divides them by the count).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TargetTotals {
    pub encounters: Vec<u64>,
    pub to: Vec<u64>,
    pub nto: Vec<u64>,
    /// Replications in which the target was identified.
    pub identified: Vec<u64>,
}

impl TargetTotals {
    pub fn new(n: usize) -> Self {
        TargetTotals { encounters: vec![0; n], to: vec![0; n], nto: vec![0; n], identified: vec![0; n] }
    }

    pub fn add(&mut self, b: &Board) {
        for i in 0..self.encounters.len() {
            self.encounters[i] += b.encounters[i] as u64;
            self.to[i] += b.to[i] as u64;
            self.nto[i] += b.nto[i] as u64;
            self.identified[i] += b.identified[i] as u64;
        }
    }
}

//! What a land replication reports, and the output tables of a chunk: the column schema the
//! Python package reads.

use crate::common::table::{Entry, Matrix, Table};

/// Per target in one replication: where it lay and what became of it (-1: never).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetOutcome {
    pub x: f64,
    pub y: f64,
    pub picked_s: i64,
    pub cleared_s: i64,
    pub by: i64,
}

/// One replication's results.
#[derive(Debug, Clone, PartialEq)]
pub struct LandReplication {
    pub replication: u64,
    /// The second the last target was dropped at the pile, or the mission end.
    pub end_s: u32,
    /// Targets at the pile at `mission.count_cleared_at_s` (by default the run's end).
    pub cleared: u32,
    /// Targets at the pile when the run ended.
    pub cleared_end: u32,
    pub targets: u32,
    /// Targets picked up (cleared plus those still being carried at the end).
    pub picked: u32,
    pub contacts: u32,
    pub vehicle_steps: u64,
    /// Targets cleared at t = 0, 60, 120, ... s.
    pub curve: Vec<u32>,
    pub outcomes: Vec<TargetOutcome>,
}

impl LandReplication {
    pub fn all_cleared(&self) -> bool {
        self.cleared_end == self.targets
    }
}

/// A chunk's tables: `summary` (one row per replication), the cleared-by-minute `curves`
/// (replications x minutes + 1), `targets` (one row per replication and target), `minutes`.
pub fn chunk_table(reps: &[LandReplication], minutes: usize) -> Table {
    let summary = Table::new()
        .with("replication", reps.iter().map(|r| r.replication).collect::<Vec<u64>>())
        .with("end_s", reps.iter().map(|r| r.end_s as f64).collect::<Vec<f64>>())
        .with("cleared", reps.iter().map(|r| r.cleared).collect::<Vec<u32>>())
        .with("targets", reps.iter().map(|r| r.targets).collect::<Vec<u32>>())
        .with("all_cleared", reps.iter().map(|r| r.all_cleared()).collect::<Vec<bool>>())
        .with("picked", reps.iter().map(|r| r.picked).collect::<Vec<u32>>())
        .with("contacts", reps.iter().map(|r| r.contacts).collect::<Vec<u32>>())
        .with("vehicle_steps", reps.iter().map(|r| r.vehicle_steps).collect::<Vec<u64>>());
    let curves = Matrix::from_rows(reps.len(), minutes + 1, reps.iter().flat_map(|r| r.curve.iter().copied()).collect::<Vec<u32>>());
    let rows = || reps.iter().flat_map(|r| r.outcomes.iter().enumerate().map(move |(i, o)| (r.replication, i as u32, o)));
    let targets = Table::new()
        .with("replication", rows().map(|(r, ..)| r).collect::<Vec<u64>>())
        .with("target", rows().map(|(_, i, _)| i).collect::<Vec<u32>>())
        .with("x_m", rows().map(|(.., o)| o.x).collect::<Vec<f64>>())
        .with("y_m", rows().map(|(.., o)| o.y).collect::<Vec<f64>>())
        .with("picked_s", rows().map(|(.., o)| o.picked_s).collect::<Vec<i64>>())
        .with("cleared_s", rows().map(|(.., o)| o.cleared_s).collect::<Vec<i64>>())
        .with("by_vehicle", rows().map(|(.., o)| o.by).collect::<Vec<i64>>());
    Table::new().with("summary", summary).with("curves", curves).with("targets", targets).with("minutes", Entry::Int(minutes as i64))
}

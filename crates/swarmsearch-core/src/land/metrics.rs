//! What a land replication reports.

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
    pub cleared: u32,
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
        self.cleared == self.targets
    }
}

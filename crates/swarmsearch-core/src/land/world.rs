//! What the vehicles of one land replication share: the field, the points and the targets' states.

use super::field::{Pile, Square};

/// A target's state in one replication.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetState {
    Lying,
    Carried { by: u32, since_s: u32 },
    Cleared { by: u32, picked_s: u32, at_s: u32 },
}

/// What the vehicles share in one replication: the field, the points and the targets' states.
pub struct World<'a> {
    pub square: Square,
    pub pile: Pile,
    pub obstacles: &'a [(f64, f64)],
    pub targets: &'a [(f64, f64)],
    pub state: Vec<TargetState>,
    pub cleared: u32,
    /// Avoidance manoeuvres started (obstacle or fence contacts).
    pub contacts: u32,
}

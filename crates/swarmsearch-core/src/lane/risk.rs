//! The landing craft's corridor (issue #26; spec/risk.rs): which threats lie within half the
//! craft's track width of its route, and per replication the corridor's threats not yet
//! identified at each whole minute. MCM evaluation turns percentage clearance into the risk to
//! the vessels that transit afterwards (NATO's MCM EXPERT and DARE); the package turns these
//! counts into that risk, 1 - (1 - actuation_p)^left. Read at the minutes only: nothing here
//! touches a second of the mission.

use crate::common::segment::{closest, d2};
use crate::lane::spec::risk::RiskSpec;
use crate::lane::spec::targets::Target;

/// The corridor: the route's segments and the squared half width.
#[derive(Debug, Clone)]
pub struct Corridor {
    segments: Vec<((f64, f64), (f64, f64))>,
    half2: f64,
}

impl Corridor {
    pub fn new(spec: &RiskSpec) -> Corridor {
        let p: Vec<(f64, f64)> = spec.corridor_m.iter().map(|q| (q[0], q[1])).collect();
        let segments = p.windows(2).map(|s| (s[0], s[1])).collect();
        let half = spec.width_m / 2.0;
        Corridor { segments, half2: half * half }
    }

    /// Whether (x, y) lies within half the track width of the route (its edge included).
    pub fn holds(&self, x: f64, y: f64) -> bool {
        self.segments.iter().any(|&(a, b)| d2((x, y), closest((x, y), a, b)) <= self.half2)
    }

    /// One replication's count of the corridor's threats left, on `targets`.
    pub fn tally(&self, targets: &[Target], minutes: usize) -> CorridorTally {
        let inside: Vec<bool> = targets.iter().map(|t| t.threat && self.holds(t.x, t.y)).collect();
        let threats = inside.iter().filter(|&&b| b).count() as u32;
        CorridorTally { inside, threats, left: vec![threats; minutes + 1] }
    }
}

/// The corridor's threats of one replication and how many were left at each minute.
#[derive(Debug, Clone, PartialEq)]
pub struct CorridorTally {
    inside: Vec<bool>,
    /// Threats in the corridor.
    pub threats: u32,
    /// Threats in the corridor not yet identified at minute 0, 1, 2, ...
    pub left: Vec<u32>,
}

impl CorridorTally {
    /// Minute `m`'s count from the board's identified threats.
    #[inline]
    pub fn read(&mut self, m: usize, identified: &[bool]) {
        let found = self.inside.iter().zip(identified).filter(|&(&i, &d)| i && d).count() as u32;
        self.left[m] = self.threats - found;
    }

    /// The counts from each target's first report (second; u32::MAX: never), as on-recovery
    /// reporting rebuilds the clearance curve (vehicle/failure.rs `recover`).
    pub fn from_first(&mut self, first: &[u32]) {
        for (m, c) in self.left.iter_mut().enumerate() {
            let found = self.inside.iter().zip(first).filter(|&(&i, &s)| i && (s as u64) <= 60 * m as u64).count() as u32;
            *c = self.threats - found;
        }
    }
}

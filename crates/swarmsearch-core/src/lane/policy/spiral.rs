//! The expanding-square search (issue #26; IAMSAR Manual vol. II, the expanding square; the
//! interleaved spirals of Fricke et al., IROS 2016): each vehicle drives from its zone entry to a
//! start point near the zone's centre, then runs legs east, north, west, south, ... of lengths
//! d, d, 2d, 2d, 3d, 3d, ... (d the pitch), turning left at each corner. The n vehicles of a
//! zone interleave their squares: vehicle j starts at the centre + (j - (n - 1)/2) s on both axes
//! and the pitch is d = n s (s the track spacing), so their rings lie s apart. A leg whose corner
//! lies beyond the zone stops at the zone's edge (the next leg runs along it), so the rings go on
//! as rows across the zone; when a corner lies beyond the zone on both axes the square has covered
//! the zone and the vehicle searches at random. Legs go by position fix, as the lawnmower's; with
//! exact navigation the quiet-run planner knows how many seconds a leg has left (`quiet_s`).

use crate::common::geometry::Heading;
use super::Turn;
use super::lawnmower::ON_TRACK;
use crate::lane::lane::Lane;

/// The legs' headings in turn: east, north, west, south.
const DIRS: [(f64, f64); 4] = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];

/// One vehicle's expanding square and its progress.
#[derive(Debug, Clone, PartialEq)]
pub struct Spiral {
    /// The start point (the first corner).
    pub start: (f64, f64),
    /// The pitch d, m.
    pub pitch: f64,
    /// Legs begun: 0 while driving to the start point; leg k >= 1 is the square's (k - 1)-th.
    pub leg: u32,
    /// The corner the current leg heads for, unclipped, and the leg's goal (the corner kept in
    /// the zone).
    pub corner: (f64, f64),
    pub goal: (f64, f64),
    pub dir: Heading,
    /// Where legs may end: x in [x0, x1], y in [y0, y1].
    pub bounds: [f64; 4],
}

/// The squares of a fleet: `zones[i]` is vehicle i's zone; `spacing` the track spacing.
pub fn assign(lane: &Lane, zones: &[usize], spacing: f64) -> Vec<Spiral> {
    let mut rank = vec![0usize; zones.len()];
    let mut count = vec![0usize; lane.zones()];
    for (i, &z) in zones.iter().enumerate() {
        rank[i] = count[z];
        count[z] += 1;
    }
    zones
        .iter()
        .enumerate()
        .map(|(i, &z)| {
            let (lo, hi) = lane.zone(z);
            let bounds = [lane.band, lane.width - lane.band, lo + lane.band, hi - lane.band];
            let off = (rank[i] as f64 - (count[z] as f64 - 1.0) / 2.0) * spacing;
            let start = (lane.width / 2.0 + off, (lo + hi) / 2.0 + off);
            Spiral::new(start, count[z] as f64 * spacing, bounds)
        })
        .collect()
}

impl Spiral {
    pub fn new(start: (f64, f64), pitch: f64, bounds: [f64; 4]) -> Spiral {
        Spiral { start, pitch, leg: 0, corner: start, goal: start, dir: Heading { x: 0.0, y: 1.0 }, bounds }
    }

    /// The heading commanded now.
    pub fn heading(&self) -> Heading {
        self.dir
    }

    /// At zone entry, at the believed (bx, by): head for the start point.
    pub fn enter(&mut self, bx: f64, by: f64) -> Heading {
        match self.aim(bx, by) {
            Some(h) => self.dir = h,
            None => {
                self.next_leg();
            }
        }
        self.dir
    }

    /// The heading from the believed (bx, by) to the start point; None there (within ON_TRACK).
    fn aim(&self, bx: f64, by: f64) -> Option<Heading> {
        let (dx, dy) = (self.start.0 - bx, self.start.1 - by);
        let d = crate::common::math::hypot(dx, dy);
        (d > ON_TRACK).then(|| Heading { x: dx / d, y: dy / d })
    }

    /// What is left of the leg along its heading from the believed (bx, by), m.
    #[inline]
    pub fn left(&self, bx: f64, by: f64) -> f64 {
        (self.goal.0 - bx) * self.dir.x + (self.goal.1 - by) * self.dir.y
    }

    /// Whole seconds of moves of at most `reach` m from (x, y) that certainly neither reach the
    /// leg's goal nor are cut short to end on it (the quiet-run planner's bound, with a margin of
    /// two moves); 0: none (and none on the way to the start, re-aimed after every move).
    #[inline]
    pub fn quiet_s(&self, x: f64, y: f64, reach: f64) -> u32 {
        let k = crate::common::geometry::floor(self.left(x, y) / reach) - 2.0;
        if k >= 1.0 && self.leg > 0 { k.min(1e6) as u32 } else { 0 }
    }

    /// The next leg: its corner, its goal in the zone; Done once the corner lies beyond the zone
    /// on both axes. The legs' corners are the square's, wherever the last leg ended.
    fn next_leg(&mut self) -> Turn {
        let k = self.leg as usize;
        self.leg += 1;
        if k == 0 {
            self.corner = self.start;
        }
        let (ux, uy) = DIRS[k % 4];
        let len = (k / 2 + 1) as f64 * self.pitch;
        let c = (self.corner.0 + ux * len, self.corner.1 + uy * len);
        let [x0, x1, y0, y1] = self.bounds;
        if !(x0..=x1).contains(&c.0) && !(y0..=y1).contains(&c.1) {
            return Turn::Done;
        }
        self.corner = c;
        self.goal = (c.0.clamp(x0, x1), c.1.clamp(y0, y1));
        self.dir = Heading { x: ux, y: uy };
        Turn::Turn(self.dir)
    }

    /// After a move of true displacement `step` to the believed (bx, by): the next leg at the
    /// goal, or where the leg made no headway (a current holding the vehicle: the move cut to end
    /// on the goal, less the drift, would repeat for ever); on the way to the start, re-aimed
    /// at it.
    pub fn after_move(&mut self, bx: f64, by: f64, step: (f64, f64)) -> Turn {
        let headway = step.0 * self.dir.x + step.1 * self.dir.y;
        if self.leg == 0 {
            return match self.aim(bx, by) {
                Some(h) if headway >= ON_TRACK / 2.0 => {
                    self.dir = h;
                    self.goal = self.start;
                    Turn::Turn(h)
                }
                _ => self.next_leg(),
            };
        }
        if self.left(bx, by) <= ON_TRACK || headway < ON_TRACK / 2.0 { self.next_leg() } else { Turn::Hold }
    }

    /// The way is blocked (the lane's edge, a known rock): the next leg.
    pub fn blocked(&mut self) -> Turn {
        self.next_leg()
    }
}

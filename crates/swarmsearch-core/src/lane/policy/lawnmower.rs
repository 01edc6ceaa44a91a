//! The lawnmower (exhaustive, "mowing the lawn") search policy of II.A, for comparison with the
//! random search: parallel tracks across the lane, a fixed spacing apart (2 r, the sensor swath,
//! by default), turns at the lane's sides, the zone split across its vehicles in strips.
//!
//! Vehicle j of the n vehicles of a zone [lo, hi) gets the strip [lo + j h, lo + (j + 1) h),
//! h = (hi - lo) / n. Its tracks lie at y_k = lo + j h + s/2 + k s, the last moved in to the
//! strip's top less s/2, so that every point of the strip is within s/2 of a track. The vehicle
//! transits up its release side to track 0, then runs each track across the lane (leg end: its
//! believed x within one search-speed second of the side, or the lane's edge met), steps up to
//! the next track (until its believed y reaches it), and runs the next track back. Legs hold the
//! commanded heading by compass, leg ends and step-overs go by position fix: compass error skews
//! the legs, GPS error shifts them. A target met is classified and then driven past (like an NTO
//! call after a TO too: the random search's back-off-and-turn would break the pattern). After
//! its last track the vehicle searches at random for the rest of the mission.
//!
//! In a polygon lane (issue #27) the tracks are the same lines, clipped to the zone's polygon:
//! each leg ends where its track meets the polygon's edge less the band (`spans`, one per track),
//! and a step-over heads for the next track's end on the same side (straight up where the two
//! ends are level, diagonally along a slanted edge). A zone that a concave notch cuts (a track
//! line meeting it in more than one interval) is swept from both sides: its vehicles from the
//! left corner share its strips among themselves and run each track's leftmost interval, those
//! from the right its rightmost (so each piece is swept by the vehicles that reach it up its
//! side; tracks that the notch does not cut are run by both). The rectangle is unchanged.

use crate::common::geometry::Heading;
use crate::common::polygon::Polygon;
use super::Turn;
use crate::lane::area::Area;
use crate::lane::lane::Lane;

/// A step-over (or the transit to the first track) ends within this of the track's y, m.
pub const ON_TRACK: f64 = 1e-3;

/// One vehicle's lawnmower plan and progress.
#[derive(Debug, Clone, PartialEq)]
pub struct Lawn {
    /// y of each track, ascending.
    pub tracks: Vec<f64>,
    /// The strip [y0, y1) assigned.
    pub strip: (f64, f64),
    /// Current track.
    pub i: usize,
    /// Direction of the current leg: +1 toward x = width, -1 toward x = 0.
    pub dir: f64,
    /// Stepping over to track i + 1.
    pub stepping: bool,
    /// Leg ends in x (the rectangle's, the same for every track).
    pub x_lo: f64,
    pub x_hi: f64,
    /// A polygon lane's leg ends, one (x_lo, x_hi) per track; empty in the rectangle.
    pub spans: Vec<(f64, f64)>,
    /// The step-over's heading (straight up but along a polygon's slanted edge).
    pub step: Heading,
}

const UP: Heading = Heading { x: 0.0, y: 1.0 };

/// The interval of the line y = `y` in `p` run from the left side (`left`) or the right, less
/// `band` at each end (its middle if narrower than two bands); None if the line misses `p`.
fn span(p: &Polygon, y: f64, left: bool, band: f64) -> Option<(f64, f64)> {
    let iv = p.x_intervals_at(y);
    let (a, b) = if left { *iv.first()? } else { *iv.last()? };
    Some(if b - a > 2.0 * band { (a + band, b - band) } else { ((a + b) / 2.0, (a + b) / 2.0) })
}

/// Whether a concave notch cuts the zone: one of its lines at spacing `s` meets it twice or more.
fn notched(p: &Polygon, lo: f64, hi: f64, s: f64) -> bool {
    tracks(lo, hi, s).iter().any(|&y| p.x_intervals_at(y).len() > 1)
}

/// The tracks of a strip [y0, y1) at spacing s.
pub fn tracks(y0: f64, y1: f64, s: f64) -> Vec<f64> {
    let h = y1 - y0;
    if h <= s {
        return vec![(y0 + y1) / 2.0];
    }
    let m = ((h - s) / s).ceil() as usize + 1;
    (0..m).map(|k| (y0 + s / 2.0 + k as f64 * s).min(y1 - s / 2.0)).collect()
}

/// The plans of a fleet: `zones[i]` is vehicle i's zone, `left[i]` whether it starts at x = 0.
/// A zone's vehicles share it in strips; in a polygon zone a notch cuts, those of each corner
/// share it among themselves (if both corners have one).
pub fn assign(lane: &Lane, zones: &[usize], left: &[bool], spacing: f64) -> Vec<Lawn> {
    let poly = |z: usize| match &lane.zone_areas[z] {
        Area::Poly(p) => Some(p.clone()),
        Area::Rect { .. } => None,
    };
    let by_side: Vec<bool> = (0..lane.zones())
        .map(|z| {
            let (lo, hi) = lane.zone(z);
            let sides = |l: bool| zones.iter().zip(left).any(|(&vz, &vl)| vz == z && vl == l);
            poly(z).is_some_and(|p| notched(&p, lo, hi, spacing)) && sides(true) && sides(false)
        })
        .collect();
    // the group a vehicle shares its zone with: the zone, or the zone and its corner
    let group = |i: usize| 2 * zones[i] + usize::from(by_side[zones[i]] && !left[i]);
    let mut rank = vec![0usize; zones.len()];
    let mut count = vec![0usize; 2 * lane.zones()];
    for i in 0..zones.len() {
        rank[i] = count[group(i)];
        count[group(i)] += 1;
    }
    zones
        .iter()
        .enumerate()
        .map(|(i, &z)| {
            let (lo, hi) = lane.zone(z);
            let h = (hi - lo) / count[group(i)] as f64;
            let strip = (lo + rank[i] as f64 * h, lo + (rank[i] + 1) as f64 * h);
            let tracks = tracks(strip.0, strip.1, spacing);
            let (x_lo, x_hi) = (lane.band, lane.width - lane.band);
            let spans = match poly(z) {
                Some(p) => tracks.iter().map(|&y| span(&p, y, left[i], lane.band).unwrap_or((x_lo, x_hi))).collect(),
                None => Vec::new(),
            };
            Lawn { tracks, strip, i: 0, dir: if left[i] { 1.0 } else { -1.0 }, stepping: false, x_lo, x_hi, spans, step: UP }
        })
        .collect()
}

impl Lawn {
    /// The heading commanded now.
    pub fn heading(&self) -> Heading {
        if self.stepping { self.step } else { Heading { x: self.dir, y: 0.0 } }
    }

    pub fn first_y(&self) -> f64 {
        self.tracks[0]
    }

    /// The ends of the current leg in x.
    #[inline]
    fn leg_ends(&self) -> (f64, f64) {
        if self.spans.is_empty() { (self.x_lo, self.x_hi) } else { self.spans[self.i] }
    }

    /// The length of a step-over's move that ends on the next track (believed y `by`), `len` at most.
    #[inline]
    pub fn step_len(&self, len: f64, by: f64) -> f64 {
        // the rectangle's step is straight up (step.y = 1: the y left, exactly)
        len.min(((self.tracks[self.i + 1] - by) / self.step.y).max(ON_TRACK))
    }

    /// The step-over's heading from the leg's end `at` (believed; None: the way was blocked):
    /// straight up, but toward the next track's end on this side where a polygon's edge slants.
    fn step_from(&self, at: Option<(f64, f64)>) -> Heading {
        let (Some((bx, by)), Some(&here), Some(&next)) = (at, self.spans.get(self.i), self.spans.get(self.i + 1)) else {
            return UP;
        };
        let end = |s: (f64, f64)| if self.dir > 0.0 { s.1 } else { s.0 };
        let (dx, dy) = (end(next) - bx, self.tracks[self.i + 1] - by);
        if end(here) == end(next) || dy <= ON_TRACK {
            return UP;
        }
        let n = (dx * dx + dy * dy).sqrt();
        Heading { x: dx / n, y: dy / n }
    }

    fn end_leg(&mut self, at: Option<(f64, f64)>) -> Turn {
        if self.i + 1 >= self.tracks.len() {
            return Turn::Done;
        }
        self.step = self.step_from(at);
        self.stepping = true;
        Turn::Turn(self.heading())
    }

    fn end_step(&mut self) -> Turn {
        self.i += 1;
        self.dir = -self.dir;
        self.stepping = false;
        Turn::Turn(self.heading())
    }

    /// After a move to the believed position (bx, by).
    pub fn after_move(&mut self, bx: f64, by: f64) -> Turn {
        if self.stepping {
            return if by >= self.tracks[self.i + 1] - ON_TRACK { self.end_step() } else { Turn::Hold };
        }
        let (x_lo, x_hi) = self.leg_ends();
        if (self.dir > 0.0 && bx >= x_hi) || (self.dir < 0.0 && bx <= x_lo) {
            self.end_leg(Some((bx, by)))
        } else {
            Turn::Hold
        }
    }

    /// The way is blocked (the lane's edge, a known rock): end the leg or the step-over (a
    /// step-over after a blocked leg goes straight up).
    pub fn blocked(&mut self) -> Turn {
        if self.stepping { self.end_step() } else { self.end_leg(None) }
    }
}

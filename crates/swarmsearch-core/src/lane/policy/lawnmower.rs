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

use crate::common::geometry::Heading;
use super::Turn;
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
    /// Leg ends in x.
    pub x_lo: f64,
    pub x_hi: f64,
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
pub fn assign(lane: &Lane, zones: &[usize], left: &[bool], spacing: f64) -> Vec<Lawn> {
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
            let h = (hi - lo) / count[z] as f64;
            let strip = (lo + rank[i] as f64 * h, lo + (rank[i] + 1) as f64 * h);
            Lawn {
                tracks: tracks(strip.0, strip.1, spacing),
                strip,
                i: 0,
                dir: if left[i] { 1.0 } else { -1.0 },
                stepping: false,
                x_lo: lane.band,
                x_hi: lane.width - lane.band,
            }
        })
        .collect()
}

impl Lawn {
    /// The heading commanded now.
    pub fn heading(&self) -> Heading {
        if self.stepping { Heading { x: 0.0, y: 1.0 } } else { Heading { x: self.dir, y: 0.0 } }
    }

    pub fn first_y(&self) -> f64 {
        self.tracks[0]
    }

    fn end_leg(&mut self) -> Turn {
        if self.i + 1 >= self.tracks.len() {
            return Turn::Done;
        }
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
            if by >= self.tracks[self.i + 1] - ON_TRACK { self.end_step() } else { Turn::Hold }
        } else if (self.dir > 0.0 && bx >= self.x_hi) || (self.dir < 0.0 && bx <= self.x_lo) {
            self.end_leg()
        } else {
            Turn::Hold
        }
    }

    /// The way is blocked (the lane's edge, a known rock): end the leg or the step-over.
    pub fn blocked(&mut self) -> Turn {
        if self.stepping { self.end_step() } else { self.end_leg() }
    }
}

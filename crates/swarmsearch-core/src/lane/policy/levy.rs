//! The Lévy walk (issue #26; Viswanathan et al., Nature 401:911, 1999): straight flights whose
//! lengths follow a power law p(l) ∝ l^-mu above a shortest flight l0 (1 < mu <= 3), each ended
//! by the position check and a new heading uniform in [-turn_range, +turn_range] (180 deg: a
//! uniform new heading). Reflection at the zone's edges ends the flight: a new one is drawn from
//! the reflected heading. A flight of length l lasts ceil(l / U) seconds of free motion (U the
//! search speed), counted as the "since-turn" clock counts TBHC, so the quiet-run planner knows
//! when it ends (`seconds_left`). Lengths and turns come from the plan's own stream.

use crate::common::geometry::Heading;
use crate::common::math;
use crate::common::rng::Stream;

/// The longest flight, s (a flight that long meets a zone edge long before it ends).
const MAX_FLIGHT_S: f64 = 1e9;

/// One vehicle's Lévy walk: its stream, its law and its current flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Levy {
    pub rng: Stream,
    pub mu: f64,
    /// The shortest flight l0, m.
    pub min_m: f64,
    /// Search speed U, m/s.
    pub speed: f64,
    /// Turns uniform in [-turn_range, +turn_range], radians.
    pub turn_range: f64,
    /// The current flight's seconds of free motion.
    pub flight_s: u32,
}

/// A flight length of the power law p(l) = (mu - 1) / l0 (l / l0)^-mu, l >= l0, by inversion of
/// its survival function (l / l0)^(1 - mu) = u, u uniform in (0, 1].
pub fn flight_length(rng: &mut Stream, mu: f64, l0: f64) -> f64 {
    let u = 1.0 - rng.uniform();
    l0 * math::powf(u, -1.0 / (mu - 1.0))
}

impl Levy {
    pub fn new(rng: Stream, mu: f64, min_m: f64, speed: f64, turn_range: f64) -> Levy {
        let mut l = Levy { rng, mu, min_m, speed, turn_range, flight_s: 0 };
        l.new_flight();
        l
    }

    /// Draw the next flight's length and its seconds.
    pub fn new_flight(&mut self) {
        let l = flight_length(&mut self.rng, self.mu, self.min_m);
        self.flight_s = (l / self.speed).ceil().clamp(1.0, MAX_FLIGHT_S) as u32;
    }

    /// The flight's end: a new heading from `h` and a new flight.
    pub fn turn(&mut self, h: Heading) -> Heading {
        let out = h.rotated(self.rng.range(-self.turn_range, self.turn_range));
        self.new_flight();
        out
    }
}

//! The correlated random walk (issue #26; Dimidov, Oriolo & Trianni, ANTS 2016; Codling et al.,
//! J. R. Soc. Interface 5:813, 2008): random search's rhythm (forward for TBHC, the position
//! check, a turn) with a wrapped-normal turn of standard deviation sigma instead of a uniform one.
//! A heading is an angle modulo 2 pi, so rotating by a normal angle is the wrapped-normal turn.
//! Turns come from the plan's own stream (Box–Muller).

use crate::common::geometry::Heading;
use crate::common::math;
use crate::common::rng::Stream;

/// One vehicle's correlated random walk: its stream and its turn spread.
#[derive(Debug, Clone, PartialEq)]
pub struct Crw {
    pub rng: Stream,
    /// Standard deviation of the turn, radians.
    pub sd: f64,
}

/// A standard normal draw (Box–Muller, the cosine branch; u1 in (0, 1]).
pub fn normal(rng: &mut Stream) -> f64 {
    let u1 = 1.0 - rng.uniform();
    let u2 = rng.uniform();
    (-2.0 * math::ln(u1)).sqrt() * math::cos(2.0 * std::f64::consts::PI * u2)
}

impl Crw {
    /// The turn's angle, radians (before wrapping).
    pub fn turn_angle(&mut self) -> f64 {
        self.sd * normal(&mut self.rng)
    }

    /// A new heading from `h`.
    pub fn turn(&mut self, h: Heading) -> Heading {
        let a = self.turn_angle();
        h.rotated(a)
    }
}

//! Geometry primitives: unit headings, an inline floor.

use crate::common::math;

/// A unit heading vector (cos psi, sin psi): trigonometry only when a vehicle turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heading {
    pub x: f64,
    pub y: f64,
}

/// A turn by an angle: its sine and cosine (`Heading::turned`), as `math::sin_cos` gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turn {
    pub sin: f64,
    pub cos: f64,
}

impl Turn {
    /// (`math::sin_cos`'s bits, inlined: a random search's every heading change is one.)
    pub fn of(delta: f64) -> Turn {
        let (sin, cos) = math::sin_cos_inline(delta);
        Turn { sin, cos }
    }
}

impl Heading {
    pub fn from_angle(psi: f64) -> Heading {
        let (s, c) = math::sin_cos(psi);
        Heading { x: c, y: s }
    }

    /// Angle in [0, 2 pi), as the thesis's psi.
    pub fn angle(self) -> f64 {
        let a = math::atan2(self.y, self.x);
        if a < 0.0 { a + std::f64::consts::TAU } else { a }
    }

    /// Turn by `delta` radians (counter-clockwise positive), renormalised.
    pub fn rotated(self, delta: f64) -> Heading {
        self.turned(Turn::of(delta))
    }

    /// `rotated` by a turn whose sine and cosine are worked out already (a fixed angle's).
    #[inline]
    pub fn turned(self, t: Turn) -> Heading {
        let (s, c) = (t.sin, t.cos);
        let (x, y) = (self.x * c - self.y * s, self.x * s + self.y * c);
        let n = (x * x + y * y).sqrt();
        Heading { x: x / n, y: y / n }
    }

    pub fn reversed(self) -> Heading {
        Heading { x: -self.x, y: -self.y }
    }
}

/// floor(x) inline (no libm call): exact for |x| < 2^63; beyond, it saturates, which only
/// changes bounds that are capped anyway.
#[inline]
pub fn floor(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

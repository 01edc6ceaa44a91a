//! The fenced square, its four electronic fences, the drop-off pile at its centre, and one
//! replication's random layout of point obstacles and targets (II.B, Fig. 2.1).

use crate::common::geometry::Heading;
use crate::common::rng::Stream;
use super::spec::LandScenario;

/// One of the four fences; each emits its own frequency, so the vehicle knows which it approaches (II.B).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fence {
    West,
    East,
    South,
    North,
}

impl Fence {
    pub const ALL: [Fence; 4] = [Fence::West, Fence::East, Fence::South, Fence::North];

    /// Unit normal pointing into the field: the heading bias after meeting this fence (II.B).
    pub fn inward(self) -> Heading {
        match self {
            Fence::West => Heading { x: 1.0, y: 0.0 },
            Fence::East => Heading { x: -1.0, y: 0.0 },
            Fence::South => Heading { x: 0.0, y: 1.0 },
            Fence::North => Heading { x: 0.0, y: -1.0 },
        }
    }
}

/// The fenced square [0, side] x [0, side].
#[derive(Debug, Clone, Copy)]
pub struct Square {
    pub side: f64,
    /// Within this distance of a fence, the vehicle knows which fence it approaches (II.B: 1 m).
    pub fence_range: f64,
}

impl Square {
    pub fn distance_to(&self, f: Fence, x: f64, y: f64) -> f64 {
        match f {
            Fence::West => x,
            Fence::East => self.side - x,
            Fence::South => y,
            Fence::North => self.side - y,
        }
    }

    /// The nearest fence (ties: the first of West, East, South, North).
    pub fn nearest_fence(&self, x: f64, y: f64) -> Fence {
        let mut best = Fence::West;
        for f in Fence::ALL {
            if self.distance_to(f, x, y) < self.distance_to(best, x, y) {
                best = f;
            }
        }
        best
    }

    /// The fence in range that the heading approaches (heading has an outward component), if any.
    pub fn approached(&self, x: f64, y: f64, h: Heading) -> Option<Fence> {
        Fence::ALL.into_iter().find(|&f| self.distance_to(f, x, y) <= self.fence_range && dot(h, f.inward()) < 0.0)
    }

    pub fn contains(&self, x: f64, y: f64) -> bool {
        (0.0..=self.side).contains(&x) && (0.0..=self.side).contains(&y)
    }
}

/// The drop-off pile at the field's centre (II.B: "pile point in the center of the UXO field").
#[derive(Debug, Clone, Copy)]
pub struct Pile {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
}

impl Pile {
    pub fn reached(&self, x: f64, y: f64) -> bool {
        (x - self.x).powi(2) + (y - self.y).powi(2) <= self.radius * self.radius
    }

    /// Unit heading from (x, y) to the pile (II.B: the homing basis).
    pub fn heading_from(&self, x: f64, y: f64) -> Heading {
        let (dx, dy) = (self.x - x, self.y - y);
        let n = (dx * dx + dy * dy).sqrt();
        if n > 0.0 { Heading { x: dx / n, y: dy / n } } else { Heading { x: 1.0, y: 0.0 } }
    }
}

pub fn dot(a: Heading, b: Heading) -> f64 {
    a.x * b.x + a.y * b.y
}

/// Mirror the heading's component along the fence's normal (angle of departure = angle of incidence).
pub fn reflect(h: Heading, f: Fence) -> Heading {
    let n = f.inward();
    let d = dot(h, n);
    if d >= 0.0 { h } else { Heading { x: h.x - 2.0 * d * n.x, y: h.y - 2.0 * d * n.y } }
}

/// Whether moving from a to b brings a centre closer than `radius` to point p. A move that starts
/// inside the radius and does not approach p is allowed (so a vehicle can always back away).
pub fn blocks(p: (f64, f64), a: (f64, f64), b: (f64, f64), radius: f64) -> bool {
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let len2 = ux * ux + uy * uy;
    if len2 == 0.0 {
        return false;
    }
    let t = (((p.0 - a.0) * ux + (p.1 - a.1) * uy) / len2).clamp(0.0, 1.0);
    if t <= 0.0 {
        return false;
    }
    let (cx, cy) = (a.0 + t * ux - p.0, a.1 + t * uy - p.1);
    cx * cx + cy * cy < radius * radius
}

/// One replication's points: obstacles, targets and the fleet's start positions.
#[derive(Debug, Clone, Default)]
pub struct Layout {
    pub obstacles: Vec<(f64, f64)>,
    pub targets: Vec<(f64, f64)>,
    pub starts: Vec<(f64, f64)>,
}

impl Layout {
    /// Points uniform inside the fence band and outside the drop-off area (Fig. 2.1); starts also
    /// keep clear of obstacles by the vehicle radius.
    pub fn draw(sc: &LandScenario, square: &Square, pile: &Pile, rng: &mut Stream) -> Layout {
        let lo = square.fence_range;
        let hi = square.side - square.fence_range;
        let point = |rng: &mut Stream| loop {
            let p = (rng.range(lo, hi), rng.range(lo, hi));
            if !pile.reached(p.0, p.1) {
                return p;
            }
        };
        let obstacles: Vec<(f64, f64)> = (0..sc.obstacles.count).map(|_| point(rng)).collect();
        let targets: Vec<(f64, f64)> = (0..sc.targets.count).map(|_| point(rng)).collect();
        let clear = sc.fleet.vehicle_radius_m * 1.5;
        let starts = (0..sc.fleet.vehicles)
            .map(|_| loop {
                let p = point(rng);
                if obstacles.iter().all(|o| (o.0 - p.0).powi(2) + (o.1 - p.1).powi(2) > clear * clear) {
                    break p;
                }
            })
            .collect();
        Layout { obstacles, targets, starts }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_mirrors_the_normal_component_only() {
        let h = Heading::from_angle(-0.5); // down and right, towards the south fence
        let r = reflect(h, Fence::South);
        assert!((r.x - h.x).abs() < 1e-12 && (r.y + h.y).abs() < 1e-12);
        assert_eq!(reflect(r, Fence::South), r);
    }

    #[test]
    fn a_grazing_move_is_blocked_and_backing_away_is_not() {
        assert!(blocks((1.0, 0.1), (0.0, 0.0), (2.0, 0.0), 0.15));
        assert!(!blocks((1.0, 0.2), (0.0, 0.0), (2.0, 0.0), 0.15));
        assert!(!blocks((0.0, 0.05), (0.0, 0.0), (0.0, -1.0), 0.15));
    }
}

//! Obstacles: rocks drawn as rings of point obstacles, as the thesis's init_ob does, so the
//! obstacle sensor sees points (III.C, V.C.1). A grid over the points keeps a sensor query
//! O(points nearby); a grid over the rock circles answers "would this move enter a rock".
//! Shaped obstacles (hedgehogs, wire, polygons: shapes.rs) come after the rocks in the
//! obstacle numbering; with none, every query is the rocks' own. What a wall following senses
//! of an obstacle is made an estimate of its outline in estimate.rs.

pub mod estimate;
pub mod rocks;
pub mod sensor;
pub mod shapes;
pub mod wrecks;

pub use rocks::{point_count, ring_points};
pub use sensor::{Contact, NO_POINT};

use crate::common::math;
use crate::common::geometry::floor;
use crate::common::grid::{Clearance, Grid};
use crate::lane::area::BOUND_EPS;
use crate::lane::spec::{MappedCounts, MappingTargetStop, Rock, RockMapping, Scenario};
use crate::lane::spec::shapes::Shape;
use shapes::ShapeSet;

/// The obstacles of one replication.
#[derive(Debug, Clone)]
pub struct Obstacles {
    pub rocks: Vec<Rock>,
    /// Point obstacles (x, y), and the rock each belongs to.
    pub points: Vec<(f64, f64)>,
    pub point_rock: Vec<u32>,
    /// Where each rock's points start in `points` (one more entry at the end).
    ring_start: Vec<u32>,
    point_grid: Grid,
    centre_grid: Grid,
    max_radius: f64,
    /// Lower bounds on the distance to the nearest rock's circle (for quiet runs, lane/events/quiet.rs).
    pub clearance: Clearance,
    /// The shaped obstacles, numbered after the rocks.
    pub shapes: ShapeSet,
}

/// Margin on the clearance bound's fast paths against rounding, m (the bound is already a
/// lower bound; this keeps a point at exactly the limit on the slow, exact path).
pub(super) const MARGIN: f64 = 1e-7;

impl Obstacles {
    pub fn none(width: f64, length: f64) -> Obstacles {
        Obstacles::from_rocks(width, length, Vec::new())
    }

    /// Rings of point obstacles: floor(pi x diameter_ft) + 1 points on each circle (init_ob;
    /// rocks.rs draws them).
    pub fn from_rocks(width: f64, length: f64, rocks: Vec<Rock>) -> Obstacles {
        Obstacles::with_shapes(width, length, rocks, Vec::new())
    }

    /// Rocks (as rings of points) and shapes (with their own clearance map: `gap` reads both).
    pub fn with_shapes(width: f64, length: f64, rocks: Vec<Rock>, shapes: Vec<Shape>) -> Obstacles {
        let count = rocks::point_count(&rocks);
        let (mut points, mut point_rock) = (Vec::with_capacity(count), Vec::with_capacity(count));
        let mut ring_start = Vec::with_capacity(rocks.len() + 1);
        for (i, r) in rocks.iter().enumerate() {
            ring_start.push(points.len() as u32);
            let n = ring_points(r.diameter);
            let th = std::f64::consts::TAU / n as f64;
            for k in 0..n {
                // (sin_cos: sin's and cos's kernels on one reduction, the same bits; tested below)
                let (sin, cos) = math::sin_cos(k as f64 * th);
                points.push((r.x + r.diameter / 2.0 * cos, r.y + r.diameter / 2.0 * sin));
                point_rock.push(i as u32);
            }
        }
        ring_start.push(points.len() as u32);
        let max_radius = rocks.iter().map(|r| r.diameter / 2.0).fold(0.0, f64::max);
        // no rocks: one-cell grids (nothing to look up; a replication need not clear big ones)
        let (point_cell, centre_cell) = if rocks.is_empty() { (width.max(length), width.max(length)) } else { (1.25, (2.0 * max_radius).max(1.0)) };
        let point_grid = Grid::new(width, length, point_cell, &points);
        let centres: Vec<(f64, f64)> = rocks.iter().map(|r| (r.x, r.y)).collect();
        let centre_grid = Grid::new(width, length, centre_cell, &centres);
        let shapes = ShapeSet::new(width, length, shapes);
        let mut o = Obstacles { rocks, points, point_rock, ring_start, point_grid, centre_grid, max_radius, clearance: Clearance::none(), shapes };
        if !o.rocks.is_empty() {
            let circles: Vec<(f64, f64, f64)> = o.rocks.iter().map(|r| (r.x, r.y, r.diameter / 2.0)).collect();
            o.clearance = Clearance::around(width, length, 1.0, 6.0, &circles);
        }
        o
    }

    pub fn is_empty(&self) -> bool {
        self.rocks.is_empty() && self.shapes.is_empty()
    }

    /// Obstacles in all: rocks, then shapes.
    pub fn count(&self) -> usize {
        self.rocks.len() + self.shapes.len()
    }

    /// The shape of obstacle `ob`, if it is one.
    pub fn shape_of(&self, ob: u32) -> Option<u32> {
        (ob as usize).checked_sub(self.rocks.len()).map(|i| i as u32)
    }

    /// The kind of obstacle `ob`: "rock", "hedgehog", "wire" or "polygon".
    pub fn kind_name(&self, ob: u32) -> &'static str {
        match self.shape_of(ob) {
            None => "rock",
            Some(i) => self.shapes.shapes[i as usize].kind.name(),
        }
    }

    /// The nearest point of obstacle `ob`'s outline to (x, y) and its distance (exact: a rock's
    /// circle, a shape's widened segments).
    pub fn nearest_on(&self, ob: u32, x: f64, y: f64) -> ((f64, f64), f64) {
        match self.shape_of(ob) {
            Some(i) => self.shapes.nearest_on(i, x, y),
            None => {
                let r = &self.rocks[ob as usize];
                let (dx, dy) = (x - r.x, y - r.y);
                let d = math::hypot(dx, dy);
                let k = if d > 0.0 { r.diameter / 2.0 / d } else { 0.0 };
                ((r.x + dx * k, r.y + dy * k), d - r.diameter / 2.0)
            }
        }
    }

    /// The obstacle (rock or shape) whose outline is nearest to (x, y) within `r`.
    pub fn nearest_obstacle(&self, x: f64, y: f64, r: f64) -> Option<u32> {
        let mut best: Option<(u32, f64)> = None;
        self.centre_grid.for_near(x, y, r + self.max_radius, |id, d2| {
            let d = d2.sqrt() - self.rocks[id as usize].diameter / 2.0;
            if d <= r && best.is_none_or(|(b, bd)| d < bd || (d == bd && id < b)) {
                best = Some((id, d));
            }
        });
        if let Some((i, d)) = self.shapes.nearest_within(x, y, r) {
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((i + self.rocks.len() as u32, d));
            }
        }
        best.map(|(i, _)| i)
    }

    /// A lower bound on the distance from (x, y) to the nearest obstacle, rock or shape (for
    /// quiet runs, lane/events/quiet.rs).
    #[inline]
    pub fn gap(&self, x: f64, y: f64) -> f64 {
        let rocks = if self.rocks.is_empty() { f64::INFINITY } else { self.clearance.at(x, y) };
        if self.shapes.is_empty() { rocks } else { rocks.min(self.shapes.clearance.at(x, y)) }
    }

    /// Whether no obstacle is within `r` of (x, y) (`gap`'s bound): the obstacle sensor finds
    /// none within `r` there, and no straight move of length up to `r` from there is stopped by
    /// one (`blocks`).
    #[inline(always)]
    pub fn clear_within(&self, x: f64, y: f64, r: f64) -> bool {
        self.is_empty() || self.gap(x, y) > r + MARGIN
    }

    /// Whether a straight move from (x, y) to (nx, ny) is stopped by an obstacle: its end in a
    /// rock's circle, or its path touching a shape (a thin beam cannot be jumped).
    #[inline(always)]
    pub fn blocks(&self, x: f64, y: f64, nx: f64, ny: f64) -> bool {
        if self.shapes.is_empty() {
            return self.inside(nx, ny);
        }
        // (the move starts outside every shape, so its path touching none means its end is in none)
        (!self.rocks.is_empty() && self.clearance.at(nx, ny) <= MARGIN && self.inside_near(nx, ny))
            || (self.shapes.clearance.at(nx, ny) <= ((nx - x) * (nx - x) + (ny - y) * (ny - y)).sqrt() + MARGIN && self.shapes.blocking((x, y), (nx, ny)).is_some())
    }

    /// The obstacle that stops the move from (x, y) to (nx, ny), if any (a rock first).
    pub fn blocker(&self, x: f64, y: f64, nx: f64, ny: f64) -> Option<u32> {
        let rock = self.rock_at(nx, ny);
        if rock.is_some() || self.shapes.is_empty() {
            return rock;
        }
        self.shapes.blocking((x, y), (nx, ny)).map(|i| i + self.rocks.len() as u32)
    }

    /// The rock whose circle holds (x, y), if any.
    pub fn rock_at(&self, x: f64, y: f64) -> Option<u32> {
        let mut found = None;
        self.centre_grid.for_near(x, y, self.max_radius, |id, d2| {
            let r = self.rocks[id as usize].diameter / 2.0;
            if d2 < r * r && found.is_none_or(|f| id < f) {
                found = Some(id);
            }
        });
        found
    }

    /// Indices of a rock's points.
    pub fn points_of(&self, rock: u32) -> impl Iterator<Item = usize> + '_ {
        // (a shape has none)
        let at = |i: usize| self.ring_start.get(i).map_or(self.points.len(), |&k| k as usize);
        at(rock as usize)..at(rock as usize + 1)
    }

    /// Call `f` with every point obstacle strictly inside the box [x0, x1] x [y0, y1].
    pub fn for_points_in(&self, [x0, x1, y0, y1]: [f64; 4], mut f: impl FnMut(u32)) {
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let r = ((x1 - x0) / 2.0).max((y1 - y0) / 2.0);
        self.point_grid.for_near(cx, cy, r, |id, _| {
            let (px, py) = self.points[id as usize];
            if px > x0 && px < x1 && py > y0 && py < y1 {
                f(id);
            }
        });
    }

    /// Whether (x, y) lies inside a rock's circle (the common answers inline: no rocks, or the
    /// clearance bound says the point is clear).
    #[inline(always)]
    pub fn inside(&self, x: f64, y: f64) -> bool {
        if self.shapes.is_empty() {
            return !self.rocks.is_empty() && self.clearance.at(x, y) <= MARGIN && self.inside_near(x, y);
        }
        (!self.rocks.is_empty() && self.clearance.at(x, y) <= MARGIN && self.inside_near(x, y)) || (self.shapes.clearance.at(x, y) <= MARGIN && self.shapes.shape_at(x, y).is_some())
    }

    /// The rocks near (x, y): whether one's circle holds it.
    #[inline(never)]
    fn inside_near(&self, x: f64, y: f64) -> bool {
        let mut hit = false;
        self.centre_grid.for_near(x, y, self.max_radius, |id, d2| {
            let r = self.rocks[id as usize].diameter / 2.0;
            hit |= d2 < r * r;
        });
        hit
    }
}

/// The obstacles' rules: the obstacle sensor, mapping, the shared map and escape from pockets.
#[derive(Debug, Clone)]
pub struct ObstacleRules {
    /// Obstacle sensor radius with the program's tolerance (srh_ob: ob_sensor + 0.00005).
    pub r: f64,
    pub shared_map: bool,
    pub operational_d: f64,
    pub max_mapping_s: u32,
    pub mapped_counts: MappedCounts,
    pub mapping_target_stop: MappingTargetStop,
    /// Rocks are mapped by wall following (shapes always are; issue #15).
    pub wall_follow_rocks: bool,
    /// Escape from pockets: on, its disc radius and its time (issue #15).
    pub escape: bool,
    pub escape_r: f64,
    pub escape_s: u32,
}

impl ObstacleRules {
    pub fn new(sc: &Scenario) -> ObstacleRules {
        ObstacleRules {
            r: sc.sensor.obstacle_radius_m + 5e-5,
            shared_map: sc.obstacles.shared_map,
            operational_d: sc.obstacles.operational_diameter_m,
            max_mapping_s: sc.obstacles.max_mapping_s,
            mapped_counts: sc.obstacles.mapped_counts,
            mapping_target_stop: sc.obstacles.mapping_target_stop,
            wall_follow_rocks: sc.obstacles.mapping == RockMapping::WallFollow,
            escape: sc.obstacles.escape_on(),
            escape_r: sc.obstacles.escape_radius_m,
            escape_s: sc.obstacles.escape_after_s,
        }
    }

    /// The quick test of the quiet-run bound (lane/events/quiet.rs): whether an obstacle may
    /// come within the obstacle sensor's range on a straight run of length `reach` from a point
    /// `gap` (`Obstacles::gap`, a lower bound) from every rock's circle.
    #[inline]
    pub fn may_sense_within(&self, gap: f64, reach: f64) -> bool {
        gap - self.r <= reach
    }

    /// The seconds certainly quiet for the obstacles (at most, as a float) on a straight run at
    /// `speed` from a point `gap` from every rock's circle: the sensing position of the last is
    /// out of range of every obstacle point (the sector ignored), and no move reaches a circle.
    #[inline]
    pub fn quiet_s(&self, gap: f64, speed: f64) -> f64 {
        (1.0 + floor((gap - self.r - BOUND_EPS) / speed)).min(self.clear_moves(gap, speed))
    }

    /// The straight moves of `speed` from a point `gap` from every obstacle that certainly end
    /// outside them all (at most, as a float).
    #[inline]
    pub fn clear_moves(&self, gap: f64, speed: f64) -> f64 {
        floor((gap - BOUND_EPS) / speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::reader::FT;
    use crate::common::rng::Stream;

    #[test]
    fn ring_angles_get_the_bits_of_sin_and_cos() {
        // every ring's angles up to the widest rock a lane allows (point_count's n <= ~1000)
        for n in 1..=2000usize {
            let th = std::f64::consts::TAU / n as f64;
            for k in 0..n {
                let a = k as f64 * th;
                let (s, c) = math::sin_cos(a);
                assert!(s.to_bits() == math::sin(a).to_bits() && c.to_bits() == math::cos(a).to_bits(), "angle {k} of {n}");
            }
        }
    }

    #[test]
    fn rings_have_the_programs_point_count() {
        let o = Obstacles::from_rocks(45.72, 384.0, vec![Rock { x: 10.0, y: 10.0, diameter: 4.0 * FT }]);
        assert_eq!(o.points.len(), (std::f64::consts::PI * 4.0).floor() as usize + 1);
        for &(px, py) in &o.points {
            assert!((math::hypot(px - 10.0, py - 10.0) - 2.0 * FT).abs() < 1e-12);
        }
        assert!(o.inside(10.0, 10.0));
        assert!(!o.inside(10.0 + 2.1 * FT, 10.0));
    }

    #[test]
    fn sensor_sees_only_the_sector_ahead() {
        let o = Obstacles::from_rocks(45.72, 384.0, vec![Rock { x: 10.0, y: 10.0, diameter: 0.0 }]);
        // point 1 m ahead: seen; 1 m behind or at 60 deg off the heading: not seen
        assert!(o.sense(9.0, 10.0, (1.0, 0.0), 1.2192).is_some());
        assert!(o.sense(11.0, 10.0, (1.0, 0.0), 1.2192).is_none());
        let a = 60f64.to_radians();
        assert!(o.sense(10.0 - math::cos(a), 10.0 - math::sin(a), (1.0, 0.0), 1.2192).is_none());
        assert!(o.sense(8.0, 10.0, (1.0, 0.0), 1.2192).is_none(), "out of range");
    }

    #[test]
    fn random_rocks_never_cover_a_target() {
        let targets = crate::lane::spec::targets::bands(45.72, 384.048, 3, 57, 3, 2.7432);
        let mut rng = Stream::new(1, 0);
        let o = Obstacles::random(45.72, 384.048, 500, [FT, 10.0 * FT], &targets, &[(0.0, 0.0)], &|_, _| true, &mut rng);
        assert_eq!(o.rocks.len(), 500);
        for k in &o.rocks {
            assert!((FT..=10.0 * FT).contains(&k.diameter));
            assert!(targets.iter().all(|t| (t.x - k.x).abs() >= k.diameter / 2.0 + FT || (t.y - k.y).abs() >= k.diameter / 2.0 + FT));
        }
    }
}

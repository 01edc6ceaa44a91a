//! Shaped obstacles of one replication (hedgehogs, wire, polygons; issue #15) on a grid over
//! their segments: exact distance to a segment widened by its half-width (and to a polygon's
//! ring), the nearest point in the obstacle sensor's +-45 deg sector (III.C's sensor, applied to
//! shapes), "would this move touch a shape", all O(segments nearby).

use crate::common::math;
use crate::common::grid::Clearance;
use crate::common::segment::{self, closest, closest_in_sector, d2, in_ring, seg_dist2, SegGrid, P};
use crate::lane::spec::shapes::{bbox, Shape};

#[derive(Debug, Clone)]
pub struct ShapeSet {
    pub shapes: Vec<Shape>,
    segs: Vec<(P, P)>,
    seg_shape: Vec<u32>,
    seg_hw: Vec<f64>,
    grid: SegGrid,
    max_hw: f64,
    /// Polygons (their index) with their boxes.
    polys: Vec<(u32, [f64; 4])>,
    /// Lower bounds on the distance to the nearest shape, on a 0.5 m grid (finer than the
    /// obstacles' 1 m map, so that fewer moves near a thin beam take the segment test).
    pub clearance: Clearance,
}

impl ShapeSet {
    pub fn new(width: f64, length: f64, shapes: Vec<Shape>) -> ShapeSet {
        let mut segs = Vec::new();
        let (mut seg_shape, mut seg_hw) = (Vec::new(), Vec::new());
        for (i, s) in shapes.iter().enumerate() {
            for &g in &s.segs {
                segs.push(g);
                seg_shape.push(i as u32);
                seg_hw.push(s.half_width);
            }
        }
        let max_hw = seg_hw.iter().copied().fold(0.0, f64::max);
        let cell = if shapes.is_empty() { width.max(length) } else { 2.0 };
        let grid = SegGrid::new(width, length, cell, &segs, &seg_hw);
        let polys = shapes.iter().enumerate().filter(|(_, s)| !s.ring.is_empty()).map(|(i, s)| (i as u32, bbox(&s.ring))).collect();
        let mut set = ShapeSet { shapes, segs, seg_shape, seg_hw, grid, max_hw, polys, clearance: Clearance::none() };
        if !set.shapes.is_empty() {
            set.clearance = Clearance::around(width, length, 0.5, 4.0, &set.covering_circles(0.25));
        }
        set
    }

    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// Circles `(x, y, r)` covering every shape's segments (centres at most `spacing` apart along
    /// each, radius the half-width plus half the spacing): a distance to them is a lower bound
    /// on the distance to the shapes (for the clearance map). A polygon's inside is not covered
    /// (no vehicle is ever inside one).
    fn covering_circles(&self, spacing: f64) -> Vec<(f64, f64, f64)> {
        let mut out = Vec::new();
        for (k, &(a, b)) in self.segs.iter().enumerate() {
            let len = math::hypot(b.0 - a.0, b.1 - a.1);
            let n = (len / spacing).ceil().max(1.0) as usize;
            let step = len / n as f64;
            for i in 0..=n {
                let t = i as f64 / n as f64;
                out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1), self.seg_hw[k] + step / 2.0 + 1e-9));
            }
        }
        out
    }

    /// The nearest point of any shape's surface within `r` in the +-45 deg sector about `h`:
    /// (shape, the point, its distance). Ties go to the lower segment.
    pub fn sense(&self, x: f64, y: f64, h: P, r: f64) -> Option<(u32, P, f64)> {
        let reach = r + self.max_hw;
        let mut best: Option<(u32, P, f64)> = None;
        self.grid.for_box(x - reach, x + reach, y - reach, y + reach, |k| {
            let (a, b) = self.segs[k as usize];
            if let Some(q) = closest_in_sector((x, y), h, a, b) {
                let d0 = d2(q, (x, y)).sqrt();
                let hw = self.seg_hw[k as usize];
                let d = (d0 - hw).max(0.0);
                if d <= r && best.is_none_or(|(bk, _, bd)| d < bd || (d == bd && k < bk)) {
                    let s = if d0 > 0.0 { hw / d0 } else { 0.0 };
                    best = Some((k, (q.0 + (x - q.0) * s, q.1 + (y - q.1) * s), d));
                }
            }
        });
        best.map(|(k, q, d)| (self.seg_shape[k as usize], q, d))
    }

    /// The nearest point of shape `i`'s surface to (x, y) and its distance (exact; O(its segments)).
    pub fn nearest_on(&self, i: u32, x: f64, y: f64) -> (P, f64) {
        let s = &self.shapes[i as usize];
        let mut best = ((x, y), f64::INFINITY);
        for &(a, b) in &s.segs {
            let q = closest((x, y), a, b);
            let d0 = d2(q, (x, y)).sqrt();
            if d0 - s.half_width < best.1 {
                let k = if d0 > 0.0 { s.half_width / d0 } else { 0.0 };
                best = ((q.0 + (x - q.0) * k, q.1 + (y - q.1) * k), d0 - s.half_width);
            }
        }
        best
    }

    /// The shape whose surface is nearest to (x, y) within `r`, and its distance.
    pub fn nearest_within(&self, x: f64, y: f64, r: f64) -> Option<(u32, f64)> {
        let reach = r + self.max_hw;
        let mut best: Option<(u32, f64)> = None;
        self.grid.for_box(x - reach, x + reach, y - reach, y + reach, |k| {
            let (a, b) = self.segs[k as usize];
            let q = closest((x, y), a, b);
            let d = d2(q, (x, y)).sqrt() - self.seg_hw[k as usize];
            let s = self.seg_shape[k as usize];
            if d <= r && best.is_none_or(|(bs, bd)| d < bd || (d == bd && s < bs)) {
                best = Some((s, d));
            }
        });
        best
    }

    /// The shape that holds (x, y), if any (the lowest).
    pub fn shape_at(&self, x: f64, y: f64) -> Option<u32> {
        let mut found: Option<u32> = None;
        self.grid.for_box(x, x, y, y, |k| {
            let (a, b) = self.segs[k as usize];
            let q = closest((x, y), a, b);
            let s = self.seg_shape[k as usize];
            let hw = self.seg_hw[k as usize];
            if d2(q, (x, y)) < hw * hw && found.is_none_or(|f| s < f) {
                found = Some(s);
            }
        });
        for &(i, [x0, x1, y0, y1]) in &self.polys {
            if x > x0 && x < x1 && y > y0 && y < y1 && in_ring((x, y), &self.shapes[i as usize].ring) && found.is_none_or(|f| i < f) {
                found = Some(i);
            }
        }
        found
    }

    /// The shape a straight move from a (outside every shape) to b would touch (its path across
    /// a segment's widened band or a polygon's ring: then also its end in one), if any (the lowest).
    pub fn blocking(&self, a: P, b: P) -> Option<u32> {
        let mut found: Option<u32> = None;
        self.grid.for_box(a.0.min(b.0), a.0.max(b.0), a.1.min(b.1), a.1.max(b.1), |k| {
            let (c, d) = self.segs[k as usize];
            let hw = self.seg_hw[k as usize];
            // the boxes, the segment's widened by its half-width, must meet first
            if c.0.min(d.0) - hw > a.0.max(b.0) || c.0.max(d.0) + hw < a.0.min(b.0) || c.1.min(d.1) - hw > a.1.max(b.1) || c.1.max(d.1) + hw < a.1.min(b.1) {
                return;
            }
            let dd = seg_dist2(a, b, c, d);
            let s = self.seg_shape[k as usize];
            if (dd < hw * hw || (hw == 0.0 && dd == 0.0)) && found.is_none_or(|f| s < f) {
                found = Some(s);
            }
        });
        found
    }

    /// The shape's true footprint, convex: the hull of its segments widened by the half-width
    /// (16 points round each end), or of its ring.
    pub fn true_hull(&self, i: u32) -> Vec<P> {
        let s = &self.shapes[i as usize];
        let mut pts = Vec::new();
        for v in s.vertices() {
            for k in 0..16 {
                let a = k as f64 * std::f64::consts::TAU / 16.0;
                pts.push((v.0 + s.half_width * math::cos(a), v.1 + s.half_width * math::sin(a)));
            }
        }
        segment::convex_hull(&pts)
    }
}

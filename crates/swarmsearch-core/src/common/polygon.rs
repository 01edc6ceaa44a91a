//! Plain polygons in the plane: one or more simple rings (a zone strip clipped from a non-convex
//! lane may be several pieces), each stored counter-clockwise with its edges' outward normals.
//! What an area needs of them: inside?, the distance to the nearest edge, the nearest edge a
//! heading points out of, and the first edge a move crosses.

/// One edge a -> b of a counter-clockwise ring; the area lies to its left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    pub a: (f64, f64),
    pub b: (f64, f64),
    /// The outward unit normal (to the right of a -> b).
    pub n: (f64, f64),
    /// b - a, and 1 / |b - a|^2.
    pub d: (f64, f64),
    pub inv_len2: f64,
}

impl Edge {
    fn new(a: (f64, f64), b: (f64, f64)) -> Edge {
        let d = (b.0 - a.0, b.1 - a.1);
        let len2 = d.0 * d.0 + d.1 * d.1;
        let len = len2.sqrt();
        Edge { a, b, n: (d.1 / len, -d.0 / len), d, inv_len2: 1.0 / len2 }
    }

    /// The squared distance from (x, y) to the segment.
    #[inline]
    pub fn distance2(&self, x: f64, y: f64) -> f64 {
        let (px, py) = (x - self.a.0, y - self.a.1);
        let t = ((px * self.d.0 + py * self.d.1) * self.inv_len2).clamp(0.0, 1.0);
        let (dx, dy) = (px - t * self.d.0, py - t * self.d.1);
        dx * dx + dy * dy
    }

    /// The distance from (x, y) to the segment.
    #[inline]
    pub fn distance(&self, x: f64, y: f64) -> f64 {
        self.distance2(x, y).sqrt()
    }

    /// The distance from (x, y) to the edge's line, if its foot lies on the segment.
    #[inline]
    pub fn beside(&self, x: f64, y: f64) -> Option<f64> {
        let (px, py) = (x - self.a.0, y - self.a.1);
        let t = (px * self.d.0 + py * self.d.1) * self.inv_len2;
        (0.0..=1.0).contains(&t).then(|| (px * self.n.0 + py * self.n.1).abs())
    }

    /// The signed distance from (x, y) to the edge's line (negative on the area's side).
    #[inline]
    pub fn side(&self, x: f64, y: f64) -> f64 {
        (x - self.a.0) * self.n.0 + (y - self.a.1) * self.n.1
    }
}

/// A polygon of one or more rings (pieces side by side; no holes).
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    pub rings: Vec<Vec<(f64, f64)>>,
    pub edges: Vec<Edge>,
}

/// Twice the signed area of a ring (positive counter-clockwise; shoelace).
pub fn signed_area2(ring: &[(f64, f64)]) -> f64 {
    let n = ring.len();
    (0..n).map(|i| {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        a.0 * b.1 - b.0 * a.1
    }).sum()
}

/// The ring without a closing point equal to its first, and without repeated points.
pub fn open_ring(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for &p in points {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

/// Whether two segments p1-p2 and q1-q2 share a point (touching counts).
fn segments_meet(p1: (f64, f64), p2: (f64, f64), q1: (f64, f64), q2: (f64, f64)) -> bool {
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let on = |o: (f64, f64), a: (f64, f64), p: (f64, f64)| {
        p.0 >= o.0.min(a.0) && p.0 <= o.0.max(a.0) && p.1 >= o.1.min(a.1) && p.1 <= o.1.max(a.1)
    };
    let (d1, d2) = (cross(q1, q2, p1), cross(q1, q2, p2));
    let (d3, d4) = (cross(p1, p2, q1), cross(p1, p2, q2));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    (d1 == 0.0 && on(q1, q2, p1)) || (d2 == 0.0 && on(q1, q2, p2)) || (d3 == 0.0 && on(p1, p2, q1)) || (d4 == 0.0 && on(p1, p2, q2))
}

/// Whether an open ring is simple: no two non-adjacent edges meet, adjacent ones only at their
/// shared vertex (O(n^2): rings are short).
pub fn is_simple(ring: &[(f64, f64)]) -> bool {
    let n = ring.len();
    if n < 3 {
        return false;
    }
    for i in 0..n {
        let (a1, a2) = (ring[i], ring[(i + 1) % n]);
        for j in i + 1..n {
            let (b1, b2) = (ring[j], ring[(j + 1) % n]);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // adjacent edges folding back onto each other overlap along a segment
                let shared = if j == i + 1 { a2 } else { a1 };
                let (u, v) = if j == i + 1 { (a1, b2) } else { (a2, b1) };
                let cross = (u.0 - shared.0) * (v.1 - shared.1) - (u.1 - shared.1) * (v.0 - shared.0);
                let dot = (u.0 - shared.0) * (v.0 - shared.0) + (u.1 - shared.1) * (v.1 - shared.1);
                if cross == 0.0 && dot > 0.0 {
                    return false;
                }
            } else if segments_meet(a1, a2, b1, b2) {
                return false;
            }
        }
    }
    true
}

impl Polygon {
    /// The polygon of `rings` (open or closed, either orientation), each made counter-clockwise.
    pub fn new(rings: &[Vec<(f64, f64)>]) -> Polygon {
        let mut out = Vec::with_capacity(rings.len());
        let mut edges = Vec::new();
        for ring in rings {
            let mut r = open_ring(ring);
            if signed_area2(&r) < 0.0 {
                r.reverse();
            }
            for i in 0..r.len() {
                let (a, b) = (r[i], r[(i + 1) % r.len()]);
                if a != b {
                    edges.push(Edge::new(a, b));
                }
            }
            out.push(r);
        }
        Polygon { rings: out, edges }
    }

    /// The area (the sum of the rings').
    pub fn area(&self) -> f64 {
        self.rings.iter().map(|r| signed_area2(r).abs() / 2.0).sum()
    }

    /// Whether (x, y) is strictly inside by the crossing rule (a point on an edge may go either way).
    #[inline]
    pub fn crossing_inside(&self, x: f64, y: f64) -> bool {
        let mut inside = false;
        for e in &self.edges {
            let ((x1, y1), (x2, y2)) = (e.a, e.b);
            if (y1 > y) != (y2 > y) && x < x1 + (y - y1) / (y2 - y1) * (x2 - x1) {
                inside = !inside;
            }
        }
        inside
    }

    /// The distance from (x, y) to the nearest edge.
    #[inline]
    pub fn edge_distance(&self, x: f64, y: f64) -> f64 {
        self.edges.iter().fold(f64::INFINITY, |d, e| d.min(e.distance2(x, y))).sqrt()
    }

    /// Moves j = 1, 2, ... of (dx, dy) from (x, y) whose end stays more than `band` (+ `eps`)
    /// from every edge, a lower bound: per edge the better of two sure bounds, the distance to
    /// the segment over the step's length, and (from the area's side of its line) the distance
    /// to the line over the step's component toward it (none if the step does not approach it).
    pub fn moves_clear(&self, x: f64, y: f64, dx: f64, dy: f64, band: f64, eps: f64) -> f64 {
        let step = (dx * dx + dy * dy).sqrt();
        if step == 0.0 {
            return f64::INFINITY;
        }
        let mut j = f64::INFINITY;
        for e in &self.edges {
            let sphere = crate::common::geometry::floor((e.distance(x, y) - band - eps) / step);
            let s = e.side(x, y);
            let line = if s >= 0.0 {
                sphere
            } else {
                let toward = dx * e.n.0 + dy * e.n.1;
                if toward > 0.0 {
                    crate::common::geometry::floor((-s - band - eps) / toward)
                } else if -s > band + eps {
                    f64::INFINITY
                } else {
                    sphere
                }
            };
            j = j.min(sphere.max(line));
        }
        j.max(0.0)
    }

    /// The squared distance from (x, y) to the nearest edge, and whether the point is inside
    /// when that can be told from the nearest edge alone (its nearest point inside the edge, not
    /// at a vertex: then inside is the area's side of it), else None.
    #[inline]
    pub fn nearest_side(&self, x: f64, y: f64) -> (f64, Option<bool>) {
        let (mut best, mut inside) = (f64::INFINITY, None);
        for e in &self.edges {
            let (px, py) = (x - e.a.0, y - e.a.1);
            let t = (px * e.d.0 + py * e.d.1) * e.inv_len2;
            let tc = t.clamp(0.0, 1.0);
            let (dx, dy) = (px - tc * e.d.0, py - tc * e.d.1);
            let d2 = dx * dx + dy * dy;
            if d2 < best {
                best = d2;
                inside = (t > 0.0 && t < 1.0).then_some(px * e.n.0 + py * e.n.1 < 0.0);
            }
        }
        (best, inside)
    }

    /// Whether (x, y) lies inside or within `tol` of an edge.
    #[inline]
    pub fn contains(&self, x: f64, y: f64, tol: f64) -> bool {
        self.crossing_inside(x, y) || self.edge_distance(x, y) <= tol
    }

    /// Of the edges beside (x, y) within `band` (the foot of the perpendicular on the edge: in
    /// the open quadrant of a concave corner the edge ending there is not met) that the heading
    /// (hx, hy) points out of by at least `least` (h . n >= least), the nearest (the first on a
    /// tie), with whether any edge is beside it within the band.
    #[inline]
    pub fn outward_edge_within(&self, x: f64, y: f64, band: f64, hx: f64, hy: f64, least: f64) -> (Option<&Edge>, bool) {
        let mut best: Option<(&Edge, f64)> = None;
        let mut any = false;
        for e in &self.edges {
            let Some(d) = e.beside(x, y) else { continue };
            if d <= band {
                any = true;
                if hx * e.n.0 + hy * e.n.1 >= least && best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((e, d));
                }
            }
        }
        (best.map(|(e, _)| e), any)
    }

    /// The first edge the move (x, y) -> (nx, ny) crosses outward, else the edge nearest (nx, ny).
    pub fn crossed_edge(&self, x: f64, y: f64, nx: f64, ny: f64) -> Option<&Edge> {
        let (dx, dy) = (nx - x, ny - y);
        let mut best: Option<(&Edge, f64)> = None;
        for e in &self.edges {
            let (ex, ey) = (e.b.0 - e.a.0, e.b.1 - e.a.1);
            let den = dx * ey - dy * ex;
            if den == 0.0 || dx * e.n.0 + dy * e.n.1 <= 0.0 {
                continue;
            }
            let (wx, wy) = (e.a.0 - x, e.a.1 - y);
            let t = (wx * ey - wy * ex) / den;
            let s = (wx * dy - wy * dx) / den;
            if (0.0..=1.0 + 1e-12).contains(&t) && (-1e-12..=1.0 + 1e-12).contains(&s) && best.is_none_or(|(_, bt)| t < bt) {
                best = Some((e, t));
            }
        }
        best.map(|(e, _)| e).or_else(|| {
            self.edges.iter().map(|e| (e, e.distance(nx, ny))).min_by(|a, b| a.1.total_cmp(&b.1)).map(|(e, _)| e)
        })
    }

    /// The bounding box [x0, y0, x1, y1].
    pub fn bbox(&self) -> [f64; 4] {
        let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for &(x, y) in self.rings.iter().flatten() {
            b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
        }
        b
    }

    /// The intervals, left to right, in which the line y = `y` lies inside the polygon (by the
    /// crossing rule: a concave notch splits the line into several; none if it misses).
    pub fn x_intervals_at(&self, y: f64) -> Vec<(f64, f64)> {
        let mut xs: Vec<f64> = self
            .edges
            .iter()
            .filter(|e| (e.a.1 > y) != (e.b.1 > y))
            .map(|e| e.a.0 + (y - e.a.1) / (e.b.1 - e.a.1) * (e.b.0 - e.a.0))
            .collect();
        xs.sort_by(f64::total_cmp);
        xs.chunks_exact(2).map(|c| (c[0], c[1])).filter(|c| c.1 > c.0).collect()
    }

    /// The lowest and highest x where the line y = `y` meets the polygon (None if it misses).
    pub fn x_span_at(&self, y: f64) -> Option<(f64, f64)> {
        let mut span: Option<(f64, f64)> = None;
        for e in &self.edges {
            let ((x1, y1), (x2, y2)) = (e.a, e.b);
            if y < y1.min(y2) || y > y1.max(y2) {
                continue;
            }
            let xs = if y1 == y2 { [x1, x2] } else { let x = x1 + (y - y1) / (y2 - y1) * (x2 - x1); [x, x] };
            for x in xs {
                span = Some(span.map_or((x, x), |(lo, hi)| (lo.min(x), hi.max(x))));
            }
        }
        span
    }
}

/// Mirror the heading (hx, hy) about the edge's normal: h - 2 (h . n) n (angle in = angle out).
#[inline]
pub fn mirror_about(e: &Edge, h: (f64, f64)) -> (f64, f64) {
    let k = 2.0 * (h.0 * e.n.0 + h.1 * e.n.1);
    (h.0 - k * e.n.0, h.1 - k * e.n.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Polygon {
        Polygon::new(&[vec![(0.0, 0.0), (20.0, 0.0), (20.0, 10.0), (10.0, 10.0), (10.0, 30.0), (0.0, 30.0)]])
    }

    #[test]
    fn simple_rings_and_self_intersections() {
        assert!(is_simple(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]));
        // a bow tie
        assert!(!is_simple(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]));
        // a spike folding back along itself
        assert!(!is_simple(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]));
        assert!(is_simple(&l_shape().rings[0]));
    }

    #[test]
    fn clockwise_rings_are_turned_and_normals_point_out() {
        let p = Polygon::new(&[vec![(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)]]);
        assert_eq!(p.rings[0].len(), 4);
        assert!(signed_area2(&p.rings[0]) > 0.0);
        let bottom = p.edges.iter().find(|e| e.a.1 == 0.0 && e.b.1 == 0.0).unwrap();
        assert_eq!(bottom.n, (0.0, -1.0));
        assert_eq!(p.area(), 1.0);
    }

    #[test]
    fn inside_distance_and_spans_of_an_l() {
        let p = l_shape();
        assert!(p.contains(5.0, 25.0, 0.0) && p.contains(15.0, 5.0, 0.0));
        assert!(!p.contains(15.0, 20.0, 0.0));
        assert!(p.contains(20.0, 5.0, 1e-9)); // on an edge
        assert!((p.edge_distance(12.0, 12.0) - 2.0).abs() < 1e-12); // the concave corner's arms
        assert_eq!(p.x_span_at(5.0), Some((0.0, 20.0)));
        assert_eq!(p.x_span_at(20.0), Some((0.0, 10.0)));
        assert_eq!(p.x_intervals_at(5.0), vec![(0.0, 20.0)]);
        assert_eq!(p.x_intervals_at(20.0), vec![(0.0, 10.0)]);
        assert!(p.x_intervals_at(31.0).is_empty());
        // a U: a notch from the top splits the line through it in two
        let u = Polygon::new(&[vec![(0.0, 0.0), (30.0, 0.0), (30.0, 20.0), (20.0, 20.0), (20.0, 5.0), (10.0, 5.0), (10.0, 20.0), (0.0, 20.0)]]);
        assert_eq!(u.x_intervals_at(10.0), vec![(0.0, 10.0), (20.0, 30.0)]);
        assert_eq!(u.x_intervals_at(2.0), vec![(0.0, 30.0)]);
        assert_eq!(p.bbox(), [0.0, 0.0, 20.0, 30.0]);
    }

    #[test]
    fn the_crossed_edge_is_the_first_on_the_way_out() {
        let p = l_shape();
        // from inside the arm, out through the top of the foot's right part is impossible: the
        // move leaves by the arm's right side x = 10 first
        let e = p.crossed_edge(9.0, 15.0, 12.0, 16.0).unwrap();
        assert_eq!(e.n, (1.0, 0.0));
        let e = p.crossed_edge(15.0, 9.0, 15.5, 10.5).unwrap();
        assert_eq!(e.n, (0.0, 1.0));
    }
}

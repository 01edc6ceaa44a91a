//! Plane geometry of segments and convex polygons: exact point-to-segment and segment-to-segment
//! distances, a grid over segments (a query costs O(segments nearby)), point in ring, convex
//! hull, and the area overlap (IoU) of two convex polygons by clipping.


pub type P = (f64, f64);

/// The point of segment a-b nearest to p.
#[inline]
pub fn closest(p: P, a: P, b: P) -> P {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (a.0 + t * dx, a.1 + t * dy)
}

#[inline]
fn cross(o: P, a: P, b: P) -> f64 {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

fn dist(a: P, b: P) -> f64 {
    d2(a, b).sqrt()
}

/// Squared distance (no libm hypot: the hot paths compare squares).
#[inline]
pub fn d2(a: P, b: P) -> f64 {
    let (dx, dy) = (a.0 - b.0, a.1 - b.1);
    dx * dx + dy * dy
}

/// Whether segments a-b and c-d intersect (touching counts).
pub fn intersect(a: P, b: P, c: P, d: P) -> bool {
    let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    let on = |p: P, q: P, r: P, c: f64| c == 0.0 && r.0 >= p.0.min(q.0) && r.0 <= p.0.max(q.0) && r.1 >= p.1.min(q.1) && r.1 <= p.1.max(q.1);
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// Distance between segments a-b and c-d.
pub fn seg_dist(a: P, b: P, c: P, d: P) -> f64 {
    seg_dist2(a, b, c, d).sqrt()
}

/// Squared distance between segments a-b and c-d.
#[inline]
pub fn seg_dist2(a: P, b: P, c: P, d: P) -> f64 {
    if intersect(a, b, c, d) {
        return 0.0;
    }
    d2(a, closest(a, c, d)).min(d2(b, closest(b, c, d))).min(d2(c, closest(c, a, b))).min(d2(d, closest(d, a, b)))
}

/// The point of segment a-b nearest to p among those within the +-45 deg sector about unit `h`
/// from p (the segment clipped to the sector), if any part lies in it.
pub fn closest_in_sector(p: P, h: P, a: P, b: P) -> Option<P> {
    // the sector is the intersection of two half-planes through p: n1 . (q - p) >= 0, n2 . (q - p) >= 0
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let n1 = (s * (h.0 - h.1), s * (h.0 + h.1)); // h rotated +45, then the normal pointing into the sector
    let n1 = (n1.1, -n1.0);
    let n2 = (s * (h.0 + h.1), s * (h.1 - h.0)); // h rotated -45
    let n2 = (-n2.1, n2.0);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    for n in [n1, n2] {
        let f0 = n.0 * (a.0 - p.0) + n.1 * (a.1 - p.1);
        let df = n.0 * dx + n.1 * dy;
        if df == 0.0 {
            if f0 < 0.0 {
                return None;
            }
        } else {
            let t = -f0 / df;
            if df > 0.0 { t0 = t0.max(t) } else { t1 = t1.min(t) }
        }
    }
    if t0 > t1 {
        return None;
    }
    let q = closest(p, (a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy));
    // the clipped piece could lie behind p (the two half-planes also meet behind it): ahead only
    if (q.0 - p.0) * h.0 + (q.1 - p.1) * h.1 < -1e-12 {
        return None;
    }
    Some(q)
}

/// Whether p lies inside the closed ring `pts` (even-odd rule).
pub fn in_ring(p: P, pts: &[P]) -> bool {
    let mut inside = false;
    let n = pts.len();
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1) {
            inside = !inside;
        }
    }
    inside
}

/// Convex hull, counter-clockwise, no repeated first point (Andrew's monotone chain).
pub fn convex_hull(pts: &[P]) -> Vec<P> {
    let mut p: Vec<P> = pts.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut h: Vec<P> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let it: Box<dyn Iterator<Item = &P>> = if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in it {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

/// Area of a simple polygon (positive counter-clockwise).
pub fn area(pts: &[P]) -> f64 {
    let n = pts.len();
    (0..n).map(|i| pts[i].0 * pts[(i + 1) % n].1 - pts[(i + 1) % n].0 * pts[i].1).sum::<f64>() / 2.0
}

/// Perimeter of a closed ring.
pub fn perimeter(pts: &[P]) -> f64 {
    let n = pts.len();
    if n < 2 {
        return 0.0;
    }
    (0..n).map(|i| dist(pts[i], pts[(i + 1) % n])).sum()
}

/// The part of convex polygon `subject` inside convex polygon `clip` (both counter-clockwise;
/// Sutherland-Hodgman).
pub fn clip_convex(subject: &[P], clip: &[P]) -> Vec<P> {
    let mut out = subject.to_vec();
    let n = clip.len();
    for i in 0..n {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[i], clip[(i + 1) % n]);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let (cp, cq) = (cross(a, b, p), cross(a, b, q));
            if cp >= 0.0 {
                out.push(p);
            }
            if (cp >= 0.0) != (cq >= 0.0) {
                let t = cp / (cp - cq);
                out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
            }
        }
    }
    out
}

/// Intersection over union of two convex polygons (counter-clockwise); 0 if either is degenerate.
pub fn iou_convex(a: &[P], b: &[P]) -> f64 {
    if a.len() < 3 || b.len() < 3 {
        return 0.0;
    }
    let (aa, ab) = (area(a), area(b));
    let i = area(&clip_convex(a, b)).max(0.0);
    let u = aa + ab - i;
    if u > 0.0 { i / u } else { 0.0 }
}

/// A grid over segments: each cell lists the segments whose box, widened by `pad`, meets it.
#[derive(Debug, Clone)]
pub struct SegGrid {
    inv: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    ids: Vec<u32>,
}

impl SegGrid {
    pub fn new(width: f64, length: f64, cell: f64, segs: &[(P, P)], pad: &[f64]) -> SegGrid {
        let cell = cell.max(width.max(length) / 4096.0);
        let nx = ((width / cell).ceil() as usize).max(1);
        let ny = ((length / cell).ceil() as usize).max(1);
        let inv = 1.0 / cell;
        let span = |lo: f64, hi: f64, n: usize| ((lo * inv).floor().clamp(0.0, n as f64 - 1.0) as usize)..=((hi * inv).floor().clamp(0.0, n as f64 - 1.0) as usize);
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
        for (k, &(a, b)) in segs.iter().enumerate() {
            let r = pad[k];
            for j in span(a.1.min(b.1) - r, a.1.max(b.1) + r, ny) {
                for i in span(a.0.min(b.0) - r, a.0.max(b.0) + r, nx) {
                    lists[j * nx + i].push(k as u32);
                }
            }
        }
        let mut start = vec![0u32; nx * ny + 1];
        let mut ids = Vec::new();
        for (c, l) in lists.iter().enumerate() {
            ids.extend_from_slice(l);
            start[c + 1] = ids.len() as u32;
        }
        SegGrid { inv, nx, ny, start, ids }
    }

    /// Call `f` with every segment whose widened box may meet the box [x0, x1] x [y0, y1] (a
    /// segment can come more than once).
    #[inline]
    pub fn for_box(&self, x0: f64, x1: f64, y0: f64, y1: f64, mut f: impl FnMut(u32)) {
        let c = |v: f64, n: usize| ((v * self.inv) as i64).clamp(0, n as i64 - 1) as usize;
        for cy in c(y0, self.ny)..=c(y1, self.ny) {
            for cx in c(x0, self.nx)..=c(x1, self.nx) {
                let k = cy * self.nx + cx;
                for &id in &self.ids[self.start[k] as usize..self.start[k + 1] as usize] {
                    f(id);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::math;

    #[test]
    fn hull_area_and_iou_of_squares() {
        let sq = |x: f64| vec![(x, 0.0), (x + 1.0, 0.0), (x + 1.0, 1.0), (x, 1.0)];
        let h = convex_hull(&[(0.0, 0.0), (1.0, 0.0), (0.5, 0.5), (1.0, 1.0), (0.0, 1.0)]);
        assert_eq!(h.len(), 4);
        assert!((area(&h) - 1.0).abs() < 1e-12);
        assert!((iou_convex(&sq(0.0), &sq(0.5)) - 0.5 / 1.5).abs() < 1e-12);
        assert_eq!(iou_convex(&sq(0.0), &sq(2.0)), 0.0);
    }

    #[test]
    fn sector_clipping_matches_sampling() {
        let mut s = crate::common::rng::Stream::new(9, 0);
        for _ in 0..3000 {
            let a = (s.range(-2.0, 2.0), s.range(-2.0, 2.0));
            let b = (s.range(-2.0, 2.0), s.range(-2.0, 2.0));
            let th = s.range(-3.2, 3.2);
            let h = (math::cos(th), math::sin(th));
            let got = closest_in_sector((0.0, 0.0), h, a, b).map(|q| math::hypot(q.0, q.1));
            // brute force: the nearest of many points of the segment inside the sector
            let brute = (0..=4000)
                .map(|k| k as f64 / 4000.0)
                .map(|t| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)))
                .filter(|q| q.0 * h.0 + q.1 * h.1 >= math::hypot(q.0, q.1) * std::f64::consts::FRAC_1_SQRT_2 - 1e-12)
                .map(|q| math::hypot(q.0, q.1))
                .fold(f64::INFINITY, f64::min);
            match got {
                Some(d) => assert!(d <= brute + 1e-9 && (brute.is_infinite() || brute - d < 2e-3), "{d} {brute}"),
                None => assert!(brute.is_infinite() || brute > 1e3, "missed {brute}"),
            }
        }
    }

    #[test]
    fn segment_distance() {
        assert_eq!(seg_dist((0.0, 0.0), (2.0, 0.0), (1.0, -1.0), (1.0, 1.0)), 0.0);
        assert!((seg_dist((0.0, 0.0), (2.0, 0.0), (1.0, 0.5), (1.0, 1.0)) - 0.5).abs() < 1e-12);
        assert!(in_ring((0.5, 0.5), &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]));
        assert!(!in_ring((1.5, 0.5), &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]));
    }
}

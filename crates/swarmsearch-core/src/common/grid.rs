//! A uniform grid over fixed points (targets, later obstacle points), so a sensor query costs
//! O(points nearby) instead of O(all points). Compressed rows: the points of a cell are contiguous.


#[derive(Debug, Clone)]
pub struct Grid {
    /// 1 / cell: cell indices by multiplication (monotonic, so queries and cells agree).
    inv: f64,
    nx: usize,
    ny: usize,
    /// Index into `ids`/`xs`/`ys` where each cell starts; one more entry at the end.
    start: Vec<u32>,
    ids: Vec<u32>,
    xs: Vec<f64>,
    ys: Vec<f64>,
}

impl Grid {
    /// Grid over the rectangle [0, width] x [0, length] with square cells of side `cell`
    /// (points outside the rectangle go to the nearest edge cell).
    pub fn new(width: f64, length: f64, cell: f64, points: &[(f64, f64)]) -> Grid {
        let cell = cell.max(1e-6).max(width.max(length) / 4096.0);
        let nx = ((width / cell).ceil() as usize).max(1);
        let ny = ((length / cell).ceil() as usize).max(1);
        let mut g = Grid { inv: 1.0 / cell, nx, ny, start: vec![0; nx * ny + 1], ids: Vec::new(), xs: Vec::new(), ys: Vec::new() };
        let cells: Vec<usize> = points.iter().map(|&(x, y)| g.cell_of(x, y)).collect();
        for &c in &cells {
            g.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        let n = points.len();
        g.ids = vec![0; n];
        g.xs = vec![0.0; n];
        g.ys = vec![0.0; n];
        for (i, &c) in cells.iter().enumerate() {
            let k = fill[c] as usize;
            fill[c] += 1;
            g.ids[k] = i as u32;
            g.xs[k] = points[i].0;
            g.ys[k] = points[i].1;
        }
        g
    }

    #[inline]
    fn clamp(v: f64, n: usize) -> usize {
        // through i64: cheaper than a saturating f64 -> usize conversion
        (v as i64).clamp(0, n as i64 - 1) as usize
    }

    #[inline]
    fn cell_of(&self, x: f64, y: f64) -> usize {
        Self::clamp(y * self.inv, self.ny) * self.nx + Self::clamp(x * self.inv, self.nx)
    }

    /// Call `f(id, squared distance)` for every point within `r` of (x, y) (and possibly a few farther).
    #[inline]
    pub fn for_near(&self, x: f64, y: f64, r: f64, mut f: impl FnMut(u32, f64)) {
        let (cx0, cx1) = (Self::clamp((x - r) * self.inv, self.nx), Self::clamp((x + r) * self.inv, self.nx));
        let (cy0, cy1) = (Self::clamp((y - r) * self.inv, self.ny), Self::clamp((y + r) * self.inv, self.ny));
        for cy in cy0..=cy1 {
            let row = cy * self.nx;
            let (a, b) = (self.start[row + cx0] as usize, self.start[row + cx1 + 1] as usize);
            // (one range check a row, none a point)
            for ((&px, &py), &id) in self.xs[a..b].iter().zip(&self.ys[a..b]).zip(&self.ids[a..b]) {
                let (dx, dy) = (px - x, py - y);
                f(id, dx * dx + dy * dy);
            }
        }
    }

    /// The nearest point strictly closer than `r` for which `eligible` holds; ties go to the lowest id.
    #[inline]
    pub fn nearest(&self, x: f64, y: f64, r: f64, mut eligible: impl FnMut(u32) -> bool) -> Option<(u32, f64)> {
        let mut best: Option<(u32, f64)> = None;
        let r2 = r * r;
        self.for_near(x, y, r, |id, d2| {
            if d2 < r2 && best.is_none_or(|(bid, bd2)| d2 < bd2 || (d2 == bd2 && id < bid)) && eligible(id) {
                best = Some((id, d2));
            }
        });
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_matches_brute_force() {
        let mut pts = Vec::new();
        let mut s = crate::common::rng::Stream::new(3, 0);
        for _ in 0..500 {
            pts.push((s.range(0.0, 45.0), s.range(0.0, 380.0)));
        }
        let g = Grid::new(45.0, 380.0, 1.5, &pts);
        for _ in 0..2000 {
            let (x, y) = (s.range(-1.0, 46.0), s.range(-1.0, 381.0));
            let r = s.range(0.1, 3.0);
            let brute = pts
                .iter()
                .enumerate()
                .map(|(i, p)| (i as u32, (p.0 - x).powi(2) + (p.1 - y).powi(2)))
                .filter(|&(_, d2)| d2 < r * r)
                .min_by(|a, b| a.1.partial_cmp(&b.1).unwrap().then(a.0.cmp(&b.0)));
            assert_eq!(g.nearest(x, y, r, |_| true), brute);
        }
    }
}

/// A lower bound, cell by cell, on the distance to the nearest of a set of objects: the distance
/// from the cell's centre, less half the cell's diagonal, capped at `cap`. O(1) per look-up.
#[derive(Debug, Clone)]
pub struct Clearance {
    /// 1 / cell side (a point on a cell's edge may get either cell: both bounds hold there).
    inv: f64,
    /// Cells across (a row's length in `bound`).
    nx: usize,
    /// Cells across and along as floats, for the look-up's range test.
    span: (f64, f64),
    bound: Vec<f32>,
}

impl Clearance {
    /// No objects: a bound of 0 everywhere (never used for a quiet run).
    pub fn none() -> Clearance {
        Clearance { inv: 1.0, nx: 1, span: (1.0, 1.0), bound: vec![0.0] }
    }

    /// Bounds for circles `(x, y, radius)` (radius 0: points): per cell, the distance from its
    /// centre to the nearest circle, less half the cell's diagonal, capped at `cap`, rounded down
    /// to f32. Each circle updates only the cells it can bound (O(circles x cells nearby)).
    pub fn around(width: f64, length: f64, cell: f64, cap: f64, circles: &[(f64, f64, f64)]) -> Clearance {
        let nx = ((width / cell).ceil() as usize).max(1);
        let ny = ((length / cell).ceil() as usize).max(1);
        let half_diag = cell * std::f64::consts::FRAC_1_SQRT_2;
        let top = cap + half_diag;
        // a cell's bound from a distance d to its centre: (d capped at top, less the half
        // diagonal) rounded down in f32, so the stored bound never exceeds the true one
        let lower = |d: f64| {
            let b = (d.min(top) - half_diag).max(0.0);
            let f = b as f32;
            if f as f64 > b { f.next_down() } else { f }
        };
        // few circles (stamps under half the cells: targets): stamped in the f32 bounds
        // themselves; many (rocks): in f64 distances a row at a time, rounded once a cell (the
        // same bounds either way, each step being monotone)
        let stamps: f64 = circles.iter().map(|c| (2.0 * (top + c.2) / cell + 3.0).powi(2)).sum();
        let bound = if 2.0 * stamps < (nx * ny) as f64 {
            let mut bound = vec![lower(top); nx * ny];
            stamp(circles, cell, top, (nx, ny), |k, d| bound[k] = bound[k].min(lower(d)));
            bound
        } else {
            let mut near = vec![top; nx * ny];
            stamp_rows(circles, cell, top, (nx, ny), &mut near);
            near.into_iter().map(lower).collect()
        };
        Clearance { inv: 1.0 / cell, nx, span: (nx as f64, ny as f64), bound }
    }

    /// A lower bound on the distance from (x, y) to the nearest object (0 outside the rectangle).
    #[inline(always)]
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let (fx, fy) = (x * self.inv, y * self.inv);
        // outside the rectangle (or not a number): no bound
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.span.0 && fy < self.span.1) {
            return 0.0;
        }
        // SAFETY: 0 <= fx < nx and 0 <= fy < ny, so each truncation is in range (a plain `as`
        // cast would add a saturating cast's checks to the engine's most frequent look-up).
        let (i, j): (u32, u32) = unsafe { (fx.to_int_unchecked(), fy.to_int_unchecked()) };
        self.bound[j as usize * self.nx + i as usize] as f64
    }
}

/// The cells of an `n`-cell axis near a circle's centre `c` (a cell centre farther than `reach`
/// = top + r from a circle's centre cannot get below top).
fn span(c: f64, reach: f64, cell: f64, n: usize) -> std::ops::RangeInclusive<usize> {
    let lo = ((c - reach) / cell - 1.0).floor().max(0.0) as usize;
    let hi = (((c + reach) / cell + 1.0).ceil().max(0.0) as usize).min(n - 1);
    lo..=hi
}

/// `f(cell, distance from its centre to the circle)` for every cell of an `n` = (nx, ny) grid
/// near each circle (x, y, r).
fn stamp(circles: &[(f64, f64, f64)], cell: f64, top: f64, (nx, ny): (usize, usize), mut f: impl FnMut(usize, f64)) {
    for &(ox, oy, r) in circles {
        let reach = top + r;
        for j in span(oy, reach, cell, ny) {
            for i in span(ox, reach, cell, nx) {
                let (cx, cy) = ((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
                let (dx, dy) = (ox - cx, oy - cy);
                f(j * nx + i, (dx * dx + dy * dy).sqrt() - r);
            }
        }
    }
}

/// `stamp` into `near` (each cell: the least distance so far), a row at a time over the cells'
/// centres, so the compiler does it in vector lanes (the same distances, each the least).
fn stamp_rows(circles: &[(f64, f64, f64)], cell: f64, top: f64, (nx, ny): (usize, usize), near: &mut [f64]) {
    let centres: Vec<f64> = (0..nx).map(|i| (i as f64 + 0.5) * cell).collect();
    for &(ox, oy, r) in circles {
        let reach = top + r;
        let cols = span(ox, reach, cell, nx);
        let xs = &centres[cols.clone()];
        for j in span(oy, reach, cell, ny) {
            let dy = oy - (j as f64 + 0.5) * cell;
            let dy2 = dy * dy;
            let row = &mut near[j * nx + cols.start()..=j * nx + cols.end()];
            for (n, &cx) in row.iter_mut().zip(xs) {
                let dx = ox - cx;
                let d = (dx * dx + dy2).sqrt() - r;
                // (no distance is NaN: the plain comparison, a vector minimum)
                *n = if d < *n { d } else { *n };
            }
        }
    }
}

#[cfg(test)]
mod clearance_tests {
    use super::*;
    use crate::common::math;

    #[test]
    fn clearance_never_exceeds_the_true_distance() {
        // 5 circles take the few circles' way (stamped in f32), 60 the many's (rows in f64)
        for n in [5, 60] {
            clearance_of(n);
        }
    }

    fn clearance_of(n: usize) {
        let mut s = crate::common::rng::Stream::new(4, 0);
        let pts: Vec<(f64, f64, f64)> = (0..n).map(|_| (s.range(0.0, 45.0), s.range(0.0, 380.0), s.range(0.0, 1.5))).collect();
        let true_d = |x: f64, y: f64| pts.iter().map(|p| math::hypot(p.0 - x, p.1 - y) - p.2).fold(f64::INFINITY, f64::min);
        let c = Clearance::around(45.0, 380.0, 0.5, 6.0, &pts);
        for _ in 0..20_000 {
            let (x, y) = (s.range(0.0, 45.0), s.range(0.0, 380.0));
            assert!(c.at(x, y) <= true_d(x, y).max(0.0) + 1e-12);
        }
        // outside the rectangle, on its far edges and for a position that is not a number: no bound
        for (x, y) in [(-1e-9, 5.0), (5.0, -1e-9), (45.0, 5.0), (5.0, 380.0), (f64::NAN, 5.0), (5.0, f64::INFINITY)] {
            assert_eq!(c.at(x, y), 0.0, "({x}, {y})");
        }
        // and it is the cell-centre bound exactly: checked against all circles, cell by cell
        let hd = 0.5 * std::f64::consts::FRAC_1_SQRT_2;
        for j in 0..c.bound.len() / c.nx {
            for i in 0..c.nx {
                let (cx, cy) = ((i as f64 + 0.5) * 0.5, (j as f64 + 0.5) * 0.5);
                let d = pts.iter().map(|p| ((p.0 - cx) * (p.0 - cx) + (p.1 - cy) * (p.1 - cy)).sqrt() - p.2).fold(6.0 + hd, f64::min);
                let b = (d - hd).max(0.0);
                assert!(c.bound[j * c.nx + i] as f64 <= b && b - c.bound[j * c.nx + i] as f64 <= 1e-6 * b.max(1.0), "cell {i} {j}");
            }
        }
    }
}

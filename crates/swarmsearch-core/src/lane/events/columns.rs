//! The avoidance sweep's split of the lane into columns (events/sweep.rs): at each sweep the
//! present vehicles, sorted along the lane (y), are split by a stable counting sort into columns
//! across it at least the sweep's radius wide, each still sorted by y. A pair within the radius
//! is then in one column or two neighbouring ones: each vehicle is scanned against its own
//! column ahead of it and against the next column's window around its y, not against the whole
//! width of the lane as a sweep along y alone scans it. A vehicle outside the lane counts in the
//! nearest edge column (the clamp keeps neighbours neighbours).

/// A vehicle where its plan puts it, and its column (`Columns`); a vehicle not yet present (or
/// failed) at y = infinity.
#[derive(Clone, Copy)]
pub struct Spot {
    pub y: f64,
    pub x: f64,
    pub id: u32,
    pub column: u32,
}

/// The most columns a sweep splits the fleet into.
const MAX_COLUMNS: usize = 1024;

/// The present vehicles split into columns (the module's doc), kept between sweeps for their
/// buffers only.
#[derive(Default)]
pub struct Columns {
    /// The spots by column; column c is `spots[start[c]..start[c + 1]]`.
    spots: Vec<Spot>,
    start: Vec<u32>,
}

/// A sweep's split of the lane's width into columns: how many, and per metre.
pub struct Across {
    pub n: usize,
    per: f64,
}

impl Across {
    /// The whole width as one column (nothing to count).
    pub fn one() -> Across {
        Across { n: 1, per: 0.0 }
    }
}

impl Columns {
    /// Columns at least `radius` wide across the lane's `width`, none counted yet.
    pub fn across(&mut self, width: f64, radius: f64) -> Across {
        // a width at least the radius whatever the rounding of the column index
        let n = (width / (radius * (1.0 + 1e-9))).floor();
        let n = if n >= 3.0 { (n as usize).min(MAX_COLUMNS) } else { 1 };
        self.start.clear();
        self.start.resize(n + 2, 0);
        Across { n, per: n as f64 / width }
    }

    /// The column of a vehicle at `x` (outside the lane in the nearest edge column), counted.
    #[inline]
    pub fn count(&mut self, x: f64, across: &Across) -> u32 {
        // (a saturating cast: x < 0 in the first column)
        let c = ((x * across.per) as u32).min(across.n as u32 - 1);
        self.start[c as usize + 2] += 1;
        c
    }

    /// `sorted` (by y, each counted in its column) split into its columns.
    pub fn sort<'a>(&'a mut self, sorted: &'a [Spot], across: &Across) -> ColumnsOf<'a> {
        let n = across.n;
        if n == 1 {
            return ColumnsOf { spots: sorted, start: &[], n: 1 };
        }
        for c in 2..n + 2 {
            self.start[c] += self.start[c - 1];
        }
        self.spots.resize(sorted.len(), Spot { y: 0.0, x: 0.0, id: 0, column: 0 });
        for s in sorted {
            let at = &mut self.start[s.column as usize + 1];
            self.spots[*at as usize] = *s;
            *at += 1;
        }
        ColumnsOf { spots: &self.spots, start: &self.start[..n + 1], n }
    }
}

/// A sweep's columns (one, the whole fleet, where the lane is narrower than two radii).
pub struct ColumnsOf<'a> {
    spots: &'a [Spot],
    start: &'a [u32],
    n: usize,
}

impl ColumnsOf<'_> {
    /// Every pair within `radius` (`listed`), and of those every pair within `near` (`close`,
    /// its square `near2`), each once, in no particular order.
    pub fn pairs(&self, radius: f64, near2: f64, listed: &mut Vec<(u32, u32)>, close: &mut Vec<(u32, u32)>) {
        listed.clear();
        close.clear();
        let radius2 = radius * radius;
        let mut test = |yi: f64, xi: f64, i: u32, after: &[Spot]| {
            for &Spot { y: yj, x: xj, id: j, .. } in after {
                let dy = yj - yi;
                if dy > radius {
                    break;
                }
                let dx = xj - xi;
                let r2 = dx * dx + dy * dy;
                if r2 <= radius2 {
                    // (near <= radius: a pair within the avoidance distance is listed too)
                    listed.push((i, j));
                    if r2 <= near2 {
                        close.push((i, j));
                    }
                }
            }
        };
        for c in 0..self.n {
            let (own, next) = (self.get(c), self.get(c + 1));
            let mut from = 0;
            for (a, &Spot { y: yi, x: xi, id: i, .. }) in own.iter().enumerate() {
                test(yi, xi, i, &own[a + 1..]);
                // the next column's vehicles from radius behind
                while from < next.len() && next[from].y < yi - radius {
                    from += 1;
                }
                test(yi, xi, i, &next[from..]);
            }
        }
    }

    /// Column `c`'s spots, sorted by y (none past the last).
    #[inline]
    fn get(&self, c: usize) -> &[Spot] {
        if self.n == 1 {
            return if c == 0 { self.spots } else { &[] };
        }
        if c >= self.n {
            return &[];
        }
        &self.spots[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::rng::Stream;

    #[test]
    fn every_pair_within_the_radius_once() {
        // against all pairs: vehicles outside the lane, on its edges and stacked, one column
        // and many
        let mut rng = Stream::new(11, 0);
        let (width, near2) = (45.72, 0.5);
        for (n, radius) in [(0, 1.0), (1, 1.0), (2, 50.0), (40, 3.0), (40, 20.0), (300, 0.7), (300, 2.5)] {
            let mut spots: Vec<Spot> = (0..n).map(|id| Spot { y: rng.range(-5.0, 390.0), x: rng.range(-5.0, 50.0), id, column: 0 }).collect();
            if n > 10 {
                (spots[3].x, spots[4].x) = (0.0, width);
                (spots[5].x, spots[5].y) = (spots[6].x, spots[6].y);
            }
            spots.sort_by(|a, b| a.y.partial_cmp(&b.y).unwrap());
            let mut want: Vec<(u32, u32)> = Vec::new();
            for (k, a) in spots.iter().enumerate() {
                for b in &spots[k + 1..] {
                    if (b.x - a.x).powi(2) + (b.y - a.y).powi(2) <= radius * radius {
                        want.push((a.id.min(b.id), a.id.max(b.id)));
                    }
                }
            }
            let mut columns = Columns::default();
            let across = columns.across(width, radius);
            for s in spots.iter_mut() {
                s.column = columns.count(s.x, &across);
            }
            let (mut listed, mut close) = (Vec::new(), Vec::new());
            columns.sort(&spots, &across).pairs(radius, near2, &mut listed, &mut close);
            let key = |v: &[(u32, u32)]| {
                let mut v: Vec<(u32, u32)> = v.iter().map(|&(i, j)| (i.min(j), i.max(j))).collect();
                v.sort();
                v
            };
            want.sort();
            assert_eq!(key(&listed), want, "{n} vehicles, radius {radius}, {} columns", across.n);
            let by_id = |id: u32| spots.iter().find(|s| s.id == id).unwrap();
            let near: Vec<(u32, u32)> = want.iter().copied().filter(|&(i, j)| (by_id(i).x - by_id(j).x).powi(2) + (by_id(i).y - by_id(j).y).powi(2) <= near2).collect();
            assert_eq!(key(&close), near, "{n} vehicles, radius {radius}: the close pairs");
        }
    }
}

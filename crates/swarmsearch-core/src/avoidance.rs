//! Vehicle-to-vehicle avoidance by rank (bug_avoid): after every second, a vehicle within the
//! avoidance distance of a higher-ranked (lower-numbered) vehicle waits the next second.
//! A uniform grid of cells one distance wide makes this O(vehicles), not O(vehicles^2).

use crate::vehicle::Vehicle;

pub struct Crowd {
    dist: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    head: Vec<u32>,
    next: Vec<u32>,
    cells: Vec<usize>,
}

const NONE: u32 = u32::MAX;

impl Crowd {
    pub fn new(width: f64, length: f64, dist: f64, vehicles: usize) -> Crowd {
        let cell = dist.max(width.max(length) / 2048.0).max(1e-6);
        let nx = ((width / cell).ceil() as usize + 1).max(1);
        let ny = ((length / cell).ceil() as usize + 1).max(1);
        Crowd { dist, cell, nx, ny, head: vec![NONE; nx * ny], next: vec![NONE; vehicles], cells: vec![0; vehicles] }
    }

    #[inline]
    fn index(v: f64, cell: f64, n: usize) -> usize {
        if v <= 0.0 { 0 } else { ((v / cell) as usize).min(n - 1) }
    }

    /// Mark every vehicle that must yield next second.
    pub fn apply(&mut self, vehicles: &mut [Vehicle]) {
        if self.dist <= 0.0 {
            return;
        }
        let d2 = self.dist * self.dist;
        // insert in rank order, so each cell's list runs from the lowest rank to the highest
        for i in (0..vehicles.len()).rev() {
            let v = &vehicles[i];
            if !v.present() {
                self.cells[i] = usize::MAX;
                continue;
            }
            let c = Self::index(v.y, self.cell, self.ny) * self.nx + Self::index(v.x, self.cell, self.nx);
            self.cells[i] = c;
            self.next[i] = self.head[c];
            self.head[c] = i as u32;
        }
        for k in 0..vehicles.len() {
            let c = self.cells[k];
            if c == usize::MAX {
                continue;
            }
            let (cx, cy) = (c % self.nx, c / self.nx);
            let (xk, yk) = (vehicles[k].x, vehicles[k].y);
            let mut yield_k = false;
            'cells: for y in cy.saturating_sub(1)..=(cy + 1).min(self.ny - 1) {
                for x in cx.saturating_sub(1)..=(cx + 1).min(self.nx - 1) {
                    let mut j = self.head[y * self.nx + x];
                    while j != NONE && (j as usize) < k {
                        let v = &vehicles[j as usize];
                        let (dx, dy) = (v.x - xk, v.y - yk);
                        if dx * dx + dy * dy <= d2 {
                            yield_k = true;
                            break 'cells;
                        }
                        j = self.next[j as usize];
                    }
                }
            }
            if yield_k {
                vehicles[k].yield_next = true;
            }
        }
        for (i, &c) in self.cells.iter().enumerate() {
            if c != usize::MAX {
                self.head[c] = NONE;
                self.next[i] = NONE;
            }
        }
    }
}

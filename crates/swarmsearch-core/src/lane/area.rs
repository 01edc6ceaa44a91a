//! The shape of a searched area — the lane, or one zone of it — behind one type that answers
//! whether a point is inside, whether a run comes within reach of the edge band, and how a
//! heading reflects off the edge. The rectangle is the first shape; another (a polygon) is
//! another case of `Area`, and the vehicle does not change.
//!
//! Every comparison and every sum is written as the rectangle's code always had it (with the
//! lane's x0 = 0, `x0 + band` is exactly `band`), so results are bit-identical.

use crate::common::geometry::{floor, Heading};
use crate::common::polygon::{mirror_about, Polygon};
use crate::lane::spec::EdgeBandStop;
use std::sync::Arc;

/// Safety margin of the quiet-run bounds against rounding, m.
pub const BOUND_EPS: f64 = 1e-7;

#[derive(Debug, Clone, PartialEq)]
pub enum Area {
    /// The rectangle [x0, x1] x [y0, y1].
    Rect { x0: f64, y0: f64, x1: f64, y1: f64 },
    /// A polygon (`lane.polygon_m`; a zone: its strip, possibly several pieces). Its edge band
    /// is every point within `band` of an edge; it reflects off the nearest edge the heading
    /// points out of, about that edge's normal (V.A: angle in = angle out at any edge).
    Poly(Arc<Polygon>),
}

/// A point this close to a polygon's edge counts as on it (inside), m.
pub const ON_EDGE: f64 = 1e-9;

/// What the boundary check found after a move (chk_bnd_area).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// Clear of the edge band.
    Clear,
    /// In the edge band of the zone or lane: `reflected` if the heading pointed outward and was mirrored.
    Band { reflected: bool },
}

impl Edge {
    /// Whether this edge contact makes the vehicle stop (trafic 4), by the scenario's rule.
    pub fn stops(self, rule: EdgeBandStop) -> bool {
        match (self, rule) {
            (Edge::Clear, _) => false,
            (Edge::Band { .. }, EdgeBandStop::Always) => true,
            (Edge::Band { reflected }, EdgeBandStop::OnReflect) => reflected,
        }
    }
}

impl Area {
    /// Whether (x, y) lies inside (edge included).
    #[inline]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match *self {
            Area::Rect { x0, y0, x1, y1 } => (x0..=x1).contains(&x) && (y0..=y1).contains(&y),
            Area::Poly(ref p) => p.contains(x, y, ON_EDGE),
        }
    }

    /// Whether (x, y) lies outside by more than `margin`.
    #[inline(always)]
    pub fn beyond(&self, x: f64, y: f64, margin: f64) -> bool {
        match *self {
            Area::Rect { x0, y0, x1, y1 } => x < x0 - margin || y < y0 - margin || x > x1 + margin || y > y1 + margin,
            Area::Poly(ref p) => !p.crossing_inside(x, y) && p.edge_distance(x, y) > margin,
        }
    }

    /// A move from (x, y) to (nx, ny) left the area: mirror the heading's components that cross
    /// the edge there (a corner can need both); a polygon mirrors the heading about the normal
    /// of the first edge the move crosses, if it points out of it (V.A).
    pub fn mirror_off(&self, x: f64, y: f64, nx: f64, ny: f64, h: &mut Heading) {
        match *self {
            Area::Rect { x0, y0, x1, y1 } => {
                if nx < x0 || nx > x1 {
                    h.x = -h.x;
                }
                if ny < y0 || ny > y1 {
                    h.y = -h.y;
                }
            }
            Area::Poly(ref p) => mirror_poly(p, x, y, nx, ny, h),
        }
    }

    /// As `mirror_off`, but a component that already points inward is kept (with compass error
    /// the error took the vehicle out, not the command).
    pub fn mirror_outward(&self, x: f64, y: f64, nx: f64, ny: f64, h: &mut Heading) {
        match *self {
            Area::Rect { x0, y0, x1, y1 } => {
                if (nx < x0 && h.x < 0.0) || (nx > x1 && h.x > 0.0) {
                    h.x = -h.x;
                }
                if (ny < y0 && h.y < 0.0) || (ny > y1 && h.y > 0.0) {
                    h.y = -h.y;
                }
            }
            // mirror_poly keeps a heading that already points inward
            Area::Poly(ref p) => mirror_poly(p, x, y, nx, ny, h),
        }
    }

    /// Reflect at the angle of incidence when (x, y) is in the edge band `band` wide (V.A;
    /// chk_bnd_area): the side walls are checked first, then the seaward and beachward bounds;
    /// one wall a step.
    #[inline(always)]
    pub fn reflect(&self, x: f64, y: f64, band: f64, h: &mut Heading) -> Edge {
        match *self {
            Area::Rect { x0, y0, x1, y1 } => {
                let b = band;
                let reflected = if x <= x0 + b {
                    let out = h.x <= 0.0;
                    mirror(&mut h.x, out)
                } else if x >= x1 - b {
                    let out = h.x >= 0.0;
                    mirror(&mut h.x, out)
                } else if y <= y0 + b {
                    let out = h.y <= 0.0;
                    mirror(&mut h.y, out)
                } else if y >= y1 - b {
                    let out = h.y >= 0.0;
                    mirror(&mut h.y, out)
                } else {
                    return Edge::Clear;
                };
                Edge::Band { reflected }
            }
            Area::Poly(ref p) => reflect_poly(p, x, y, band, h),
        }
    }

    /// Whether a point within `reach` of (x, y) may lie in the edge band (a quick, conservative test).
    #[inline]
    pub fn reaches_band(&self, x: f64, y: f64, reach: f64, band: f64) -> bool {
        match *self {
            Area::Rect { x0, y0, x1, y1 } => x - reach <= x0 + band || x + reach >= x1 - band || y - reach <= y0 + band || y + reach >= y1 - band,
            // every point within reach is at least (distance - reach) from every edge
            Area::Poly(ref p) => p.edge_distance(x, y) - reach <= band + BOUND_EPS,
        }
    }

    /// Whether a move's end among `j` moves of (dx, dy) each from (x, y) may lie in the edge band
    /// (a conservative test): a rectangle's run stays clear where its start and its end do, by
    /// twice the bounds' margin (its moves end on the segment between); a polygon's, where
    /// nothing within `reach` (at least the run's length) does, as `reaches_band` tests first.
    #[inline(always)]
    pub fn run_reaches_band(&self, x: f64, y: f64, (dx, dy): (f64, f64), j: f64, reach: f64, band: f64) -> bool {
        if !self.reaches_band(x, y, reach, band) {
            return false;
        }
        let Area::Rect { x0, y0, x1, y1 } = *self else { return true };
        let (ex, ey) = (x + j * dx, y + j * dy);
        let m = band + 2.0 * BOUND_EPS;
        !(x.min(ex) > x0 + m && x.max(ex) < x1 - m && y.min(ey) > y0 + m && y.max(ey) < y1 - m)
    }

    /// Moves j = 1, 2, ... of (dx, dy) each from (x, y) after each of which the boundary check
    /// (`reflect`, heading `h`) neither reflects nor, by `rule`, stops. A wall's band reflects
    /// only a heading pointing out of it (chk_bnd_area), so where only a reflection stops, the
    /// rectangle's run may cross the band of a wall the heading points away from (a current
    /// can hold a vehicle there); every other band stays clear, as `moves_clear_of_band`'s.
    #[inline]
    pub fn moves_unreflected(&self, x: f64, y: f64, (dx, dy): (f64, f64), band: f64, h: Heading, rule: EdgeBandStop) -> f64 {
        match (self, rule) {
            (&Area::Rect { x0, y0, x1, y1 }, EdgeBandStop::OnReflect) => {
                // reflect's `out` for each wall: its band is to be kept clear of
                let mut j = f64::INFINITY;
                if h.x <= 0.0 {
                    j = j.min(moves_between(x, dx, x0 + band, f64::INFINITY));
                }
                if h.x >= 0.0 {
                    j = j.min(moves_between(x, dx, f64::NEG_INFINITY, x1 - band));
                }
                if h.y <= 0.0 {
                    j = j.min(moves_between(y, dy, y0 + band, f64::INFINITY));
                }
                if h.y >= 0.0 {
                    j = j.min(moves_between(y, dy, f64::NEG_INFINITY, y1 - band));
                }
                j
            }
            _ => self.moves_clear_of_band(x, y, dx, dy, band),
        }
    }

    /// Moves j = 1, 2, ... of (dx, dy) each from (x, y) whose end stays strictly clear of the
    /// edge band (infinite if none leaves it).
    #[inline]
    pub fn moves_clear_of_band(&self, x: f64, y: f64, dx: f64, dy: f64, band: f64) -> f64 {
        match *self {
            Area::Rect { x0, y0, x1, y1 } => moves_inside(x, dx, x0 + band, x1 - band).min(moves_inside(y, dy, y0 + band, y1 - band)),
            // conservative, per edge: by the distance to it, or to its line along the move
            Area::Poly(ref p) => p.moves_clear(x, y, dx, dy, band, BOUND_EPS),
        }
    }
}

/// Reflect off the nearest edge in the band the heading points out of (parallel counts, as the
/// rectangle's walls), then off any other it still points out of (a corner: up to three more),
/// so that the next move cannot leave the area (V.A).
fn reflect_poly(p: &Polygon, x: f64, y: f64, band: f64, h: &mut Heading) -> Edge {
    // most calls: inside and clear of every edge's band, told in one pass
    let (d2, inside) = p.nearest_side(x, y);
    if inside == Some(true) && d2 > band * band {
        return Edge::Clear;
    }
    let (mut reflected, mut within) = (false, false);
    if !inside.unwrap_or_else(|| p.crossing_inside(x, y)) {
        // outside (a move after a turn in the band): off the nearest edge, as the rectangle's
        // coordinate test reflects anything beyond a wall
        within = true;
        let nearest = p.edges.iter().min_by(|a, b| a.distance(x, y).total_cmp(&b.distance(x, y)));
        if let Some(e) = nearest.filter(|e| h.x * e.n.0 + h.y * e.n.1 >= 0.0) {
            let (hx, hy) = mirror_about(e, (h.x, h.y));
            *h = Heading { x: hx, y: hy };
            reflected = true;
        }
    }
    for k in 0..4 {
        let (edge, any) = p.outward_edge_within(x, y, band, h.x, h.y, if k == 0 { 0.0 } else { 1e-12 });
        within |= any;
        let Some(e) = edge else { break };
        let (hx, hy) = mirror_about(e, (h.x, h.y));
        *h = Heading { x: hx, y: hy };
        reflected = true;
    }
    if reflected || within { Edge::Band { reflected } } else { Edge::Clear }
}

/// Mirror the heading about the normal of the edge the move (x, y) -> (nx, ny) crossed, if it
/// points out of it (a heading already pointing inward is kept).
fn mirror_poly(p: &Polygon, x: f64, y: f64, nx: f64, ny: f64, h: &mut Heading) {
    if let Some(e) = p.crossed_edge(x, y, nx, ny) {
        if h.x * e.n.0 + h.y * e.n.1 > 0.0 {
            let (hx, hy) = mirror_about(e, (h.x, h.y));
            *h = Heading { x: hx, y: hy };
        }
    }
}

fn mirror(component: &mut f64, outward: bool) -> bool {
    if outward {
        *component = -*component;
    }
    outward
}

/// Moves j = 1, 2, ... along `d` (per move) from `x` that stay strictly inside (lo, hi).
#[inline]
fn moves_inside(x: f64, d: f64, lo: f64, hi: f64) -> f64 {
    if d > 0.0 {
        floor((hi - BOUND_EPS - x) / d)
    } else if d < 0.0 {
        floor((x - lo - BOUND_EPS) / -d)
    } else {
        f64::INFINITY
    }
}

/// Moves j = 1, 2, ... along `d` (per move) from `x` whose ends all lie strictly inside
/// (lo, hi), where `x` itself may lie anywhere (0 if the first does not).
#[inline]
pub fn moves_between(x: f64, d: f64, lo: f64, hi: f64) -> f64 {
    let first = x + d;
    if first <= lo + BOUND_EPS || first >= hi - BOUND_EPS {
        0.0
    } else if d > 0.0 {
        floor((hi - BOUND_EPS - x) / d)
    } else if d < 0.0 {
        floor((x - lo - BOUND_EPS) / -d)
    } else {
        f64::INFINITY
    }
}

/// The lane's boundary rules (boundary).
#[derive(Debug, Clone)]
pub struct BoundaryRules {
    pub edge_band_stop: EdgeBandStop,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_stop_rules() {
        assert!(Edge::Band { reflected: false }.stops(EdgeBandStop::Always));
        assert!(!Edge::Band { reflected: false }.stops(EdgeBandStop::OnReflect));
        assert!(Edge::Band { reflected: true }.stops(EdgeBandStop::OnReflect));
        assert!(!Edge::Clear.stops(EdgeBandStop::Always));
    }
}

//! The estimate of an obstacle mapped by wall following (issue #15), and how good it is: the
//! boundary points sensed reduced to their convex hull (for wire, also a length), compared with
//! the truth by area overlap (IoU, against the true footprint's convex hull: what a hull can
//! reach) and by the fraction of the true outline that a sensed point came near (covered).

use crate::common::math;
use crate::common::segment::{self, P};
use super::Obstacles;
use crate::lane::spec::shapes::{bbox, ShapeKind};

/// A sensed point within this of an outline sample covers it, m.
pub const COVER_TOL: f64 = 0.25;

#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub hull: Vec<P>,
    /// Box centre and largest extent of the points (as the thesis's estimate of a rock).
    pub centre: P,
    pub size: f64,
    /// A wire's estimated length: half the hull's perimeter less the coil's round ends; NaN otherwise.
    pub length: f64,
    pub iou: f64,
    pub covered: f64,
}

/// The estimate of obstacle `ob` from the points sensed on it.
pub fn estimate(o: &Obstacles, ob: u32, sensed: &[P]) -> Estimate {
    let hull = segment::convex_hull(sensed);
    let [x0, x1, y0, y1] = bbox(sensed);
    let (centre, size) = if sensed.is_empty() { ((f64::NAN, f64::NAN), f64::NAN) } else { (((x0 + x1) / 2.0, (y0 + y1) / 2.0), (x1 - x0).max(y1 - y0)) };
    let (truth, samples, hw, wire) = truth(o, ob);
    let length = if wire { ((segment::perimeter(&hull) - std::f64::consts::PI * 2.0 * hw) / 2.0).max(0.0) } else { f64::NAN };
    let iou = segment::iou_convex(&hull, &truth);
    let near = |s: &P| sensed.iter().any(|q| math::hypot(q.0 - s.0, q.1 - s.1) <= hw + COVER_TOL);
    let covered = if samples.is_empty() { 0.0 } else { samples.iter().filter(|s| near(s)).count() as f64 / samples.len() as f64 };
    Estimate { hull, centre, size: if wire { length } else { size }, length, iou, covered }
}

/// The true convex footprint, samples of the outline every 0.1 m (a shape's segments, a rock's
/// circle), the half-width the samples are off the surface by, and whether it is wire.
fn truth(o: &Obstacles, ob: u32) -> (Vec<P>, Vec<P>, f64, bool) {
    match o.shape_of(ob) {
        Some(i) => {
            let s = &o.shapes.shapes[i as usize];
            let mut samples = Vec::new();
            for &(a, b) in &s.segs {
                let n = (math::hypot(a.0 - b.0, a.1 - b.1) / 0.1).ceil().max(1.0) as usize;
                samples.extend((0..=n).map(|k| k as f64 / n as f64).map(|t| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))));
            }
            (o.shapes.true_hull(i), samples, s.half_width, s.kind == ShapeKind::Wire)
        }
        None => {
            let r = &o.rocks[ob as usize];
            let ring = |n: usize| (0..n).map(|k| k as f64 * std::f64::consts::TAU / n as f64).map(|a| (r.x + r.diameter / 2.0 * math::cos(a), r.y + r.diameter / 2.0 * math::sin(a))).collect::<Vec<P>>();
            let n = ((std::f64::consts::PI * r.diameter / 0.1).ceil() as usize).max(8);
            (ring(64), ring(n), 0.0, false)
        }
    }
}

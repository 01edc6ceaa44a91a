//! The `[risk]` section (issue #26): the landing craft's route through the lane, as MCM
//! evaluation turns clearance into the risk to the vessels that transit afterwards (NATO's MCM
//! EXPERT and DARE). `corridor_m` (a polyline in lane metres) or `corridor = "centre"` (the
//! lane's centre line, seaward to shore), `width_m` (the craft's track width), `actuation_p`
//! (the chance that a threat in the corridor not yet identified is actuated by the craft) and
//! `goal` (the transit risk the planner accepts). The engine counts, per replication and minute,
//! the corridor's threats not yet identified (lane/risk.rs); the package turns the counts into
//! the risk. Absent: no corridor, and nothing of it in the output.

use crate::common::polygon::Polygon;
use crate::common::reader::Section;
use serde::Serialize;

/// The most vertices of a corridor polyline.
pub const MAX_CORRIDOR_POINTS: usize = 1000;
/// Levels of the lane's centre line (`corridor = "centre"`): its midpoint at each.
pub const CENTRE_LEVELS: usize = 65;
/// The narrowest and widest craft track, m.
pub const MIN_WIDTH_M: f64 = 0.01;
pub const MAX_WIDTH_M: f64 = 10_000.0;
/// The transit risk accepted when `goal` is not given.
pub const DEFAULT_GOAL: f64 = 0.05;
/// A corridor vertex may lie this far outside the lane (a point written on a projected edge), m.
pub const CORRIDOR_TOL_M: f64 = 0.01;

/// The `[risk]` section, resolved: the corridor is always the polyline (the centre line computed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RiskSpec {
    /// The craft's route, lane metres (x across, y from the sea to the beach).
    pub corridor_m: Vec<[f64; 2]>,
    /// The craft's track width: a threat within width_m / 2 of the route lies in its corridor, m.
    pub width_m: f64,
    /// P(a threat in the corridor not yet identified is actuated by the craft).
    pub actuation_p: f64,
    /// The transit risk accepted: t_risk_min is the first minute the risk is below it.
    pub goal: f64,
}

/// `[risk]` if given (`top.has("risk")`): each key checked, the corridor inside the lane.
pub fn read_risk(s: &Section, poly: Option<&Polygon>, w: f64, l: f64) -> RiskSpec {
    let r = s.reader();
    let width_m = s.length("width", f64::NAN, MIN_WIDTH_M, MAX_WIDTH_M);
    if width_m.is_nan() && !["width_m", "width_ft", "width_yd"].iter().any(|k| s.has(k)) {
        r.problem(&s.path("width_m"), "(absent)", format!("the craft's track width in metres, a number in [{MIN_WIDTH_M}, {MAX_WIDTH_M}] (required with [risk])"));
    }
    let actuation_p = s.f64("actuation_p", 1.0, 0.0, 1.0);
    let goal = match s.value("goal") {
        None => DEFAULT_GOAL,
        Some(v) => match v.as_f64() {
            Some(g) if g > 0.0 && g < 1.0 => g,
            _ => {
                r.problem(&s.path("goal"), v.to_string(), "a number in (0, 1) (the transit risk accepted)");
                DEFAULT_GOAL
            }
        },
    };
    let given = s.value("corridor_m");
    let word = s.value("corridor");
    let corridor_m = match (given, word) {
        (Some(_), Some(_)) => {
            r.problem(&s.path("corridor"), word.map(|v| v.to_string()).unwrap_or_default(), "only one of risk.corridor, risk.corridor_m");
            Vec::new()
        }
        (None, None) => {
            r.problem(&s.path("corridor_m"), "(absent)", "the craft's route: risk.corridor_m (a list of [x, y] points in lane metres), risk.corridor = \"centre\" or, for a lane in lon/lat, risk.corridor_lonlat");
            Vec::new()
        }
        (None, Some(_)) => {
            s.choice("corridor", "centre", &["centre"]);
            centre_line(poly, w, l)
        }
        (Some(v), None) => read_polyline(v, &s.path("corridor_m"), s, poly, w, l),
    };
    RiskSpec { corridor_m, width_m, actuation_p, goal }
}

/// A polyline of 2 to MAX_CORRIDOR_POINTS finite points, every vertex in the lane (within
/// CORRIDOR_TOL_M) and, in a polygon lane, no segment crossing the lane's edge.
fn read_polyline(v: &serde_json::Value, path: &str, s: &Section, poly: Option<&Polygon>, w: f64, l: f64) -> Vec<[f64; 2]> {
    let r = s.reader();
    let Some(pts) = super::area::points(v).filter(|p| (2..=MAX_CORRIDOR_POINTS).contains(&p.len())) else {
        r.problem(path, v.to_string(), format!("a polyline of 2 to {MAX_CORRIDOR_POINTS} [x, y] points in lane metres (finite numbers)"));
        return Vec::new();
    };
    let t = CORRIDOR_TOL_M;
    let mut ok = true;
    for (i, p) in pts.iter().enumerate() {
        let inside = match poly {
            Some(q) => q.contains(p[0], p[1], t),
            None => (-t..=w + t).contains(&p[0]) && (-t..=l + t).contains(&p[1]),
        };
        if !inside {
            r.problem(&format!("{path}[{i}]"), format!("[{}, {}]", p[0], p[1]), format!("a point inside the lane's area (its edge included, or within {t} m of it)"));
            ok = false;
        }
    }
    if let (true, Some(q)) = (ok, poly) {
        for (i, seg) in pts.windows(2).enumerate() {
            let (a, b) = ((seg[0][0], seg[0][1]), (seg[1][0], seg[1][1]));
            if q.edges.iter().any(|e| crosses(a, b, e.a, e.b)) {
                r.problem(&format!("{path}[{i}]"), format!("[{}, {}] to [{}, {}]", a.0, a.1, b.0, b.1), "a segment inside the lane (this one crosses the lane's edge)");
            }
        }
    }
    pts
}

/// Whether segments a-b and c-d cross properly (each one's ends strictly on both sides of the other).
fn crosses(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> bool {
    let side = |o: (f64, f64), p: (f64, f64), q: (f64, f64)| (p.0 - o.0) * (q.1 - o.1) - (p.1 - o.1) * (q.0 - o.0);
    let (d1, d2) = (side(c, d, a), side(c, d, b));
    let (d3, d4) = (side(a, b, c), side(a, b, d));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// The lane's centre line, seaward to shore: the rectangle's x = w / 2 from y = 0 to l; a polygon
/// lane's midpoint of its width at CENTRE_LEVELS levels (the ends just inside the lane), moved
/// onto the lane where a non-convex lane's midpoint falls outside it.
pub fn centre_line(poly: Option<&Polygon>, w: f64, l: f64) -> Vec<[f64; 2]> {
    let Some(q) = poly else {
        return vec![[w / 2.0, 0.0], [w / 2.0, l]];
    };
    let n = CENTRE_LEVELS - 1;
    (0..=n)
        .filter_map(|i| {
            let y = (l * i as f64 / n as f64).clamp(l * 1e-9, l * (1.0 - 1e-9));
            let (lo, hi) = q.x_span_at(y)?;
            let (x, y) = super::area::onto_lane(Some(q), w, l, (lo + hi) / 2.0, y);
            Some([x, y])
        })
        .collect()
}

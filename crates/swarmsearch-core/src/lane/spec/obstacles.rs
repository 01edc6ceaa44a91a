//! Scenario-given obstacles: rocks (circles, or points of diameter 0) from a CSV file, checked
//! against the lane (III.C, V.C.1).

use crate::common::error::Problem;
use crate::common::csv::{read_points, PointRows};
use crate::common::reader::Reader;
use super::sections::{LaneSpec, ObstacleLayout, ObstaclesSpec, Rock};

/// Parse `x_m,y_m,diameter_m` rows (a header first) of scenario-given obstacles; diameter 0 is
/// a single point obstacle (and the column may be left out). Every bad row is reported.
pub fn parse_csv(text: &str, r: &Reader) -> Vec<Rock> {
    let none = "; for none, leave obstacles.layout = \"random\" with count = 0";
    let Some(file) = read_points(text, "obstacles.file", "diameter_m", "obstacle", none, r) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (n, line, cells) in &file.rows {
        let d = match file.extra {
            Some(i) => PointRows::number(cells, i).filter(|d| *d >= 0.0),
            None => Some(0.0),
        };
        match (file.xy(cells), d) {
            (Some((x, y)), Some(diameter)) => out.push(Rock { x, y, diameter }),
            _ => r.problem(&format!("obstacles.file:{n}"), format!("{line:?}"), "x_m,y_m as numbers and diameter_m >= 0"),
        }
    }
    out
}

/// The scenario-given obstacles (layout = "file"), or problems recorded in `r`.
pub fn load(o: &ObstaclesSpec, lane: &LaneSpec, r: &Reader) -> Vec<Rock> {
    if o.layout != ObstacleLayout::File || o.file.is_empty() || o.rows.is_some() {
        return Vec::new();
    }
    let rocks = match std::fs::read_to_string(&o.file) {
        Ok(text) => parse_csv(&text, r),
        Err(e) => {
            r.problem("obstacles.file", format!("{:?}", o.file), format!("a readable CSV file ({e})"));
            return Vec::new();
        }
    };
    for p in check_inside(&rocks, lane.width_m, lane.length_m) {
        r.problem(&p.path, p.value, p.allowed);
    }
    // a polygon lane: every centre inside the polygon too
    if let Some(poly) = super::area::lane_polygon(lane.polygon_m.as_ref()) {
        for (i, k) in rocks.iter().enumerate() {
            let in_box = (0.0..=lane.width_m).contains(&k.x) && (0.0..=lane.length_m).contains(&k.y);
            if in_box && !poly.contains(k.x, k.y, super::area::RELEASE_TOL) {
                r.problem(&format!("obstacles[{i}]"), format!("({}, {})", k.x, k.y), "a centre inside the lane's polygon (lane.polygon_m)");
            }
        }
    }
    // a rock no wider than the lane (an absurd diameter would also need absurd memory)
    let most = lane.width_m.min(lane.length_m);
    for (i, k) in rocks.iter().enumerate().filter(|(_, k)| k.diameter > most) {
        r.problem(&format!("obstacles[{i}].diameter_m"), format!("{}", k.diameter), format!("a diameter <= the lane's width and length, min({}, {}) m", lane.width_m, lane.length_m));
    }
    rocks
}

/// Problems of scenario-given rocks against the lane.
pub fn check_inside(rocks: &[Rock], width: f64, length: f64) -> Vec<Problem> {
    rocks
        .iter()
        .enumerate()
        .filter(|(_, k)| !(0.0..=width).contains(&k.x) || !(0.0..=length).contains(&k.y))
        .map(|(i, k)| Problem {
            path: format!("obstacles[{i}]"),
            value: format!("({}, {})", k.x, k.y),
            allowed: format!("a centre inside the lane, 0 <= x_m <= {width} and 0 <= y_m <= {length}"),
        })
        .collect()
}

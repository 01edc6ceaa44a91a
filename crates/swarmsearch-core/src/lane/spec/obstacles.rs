//! Scenario-given obstacles: rocks (circles, or points of diameter 0) from a CSV file, checked
//! against the lane (III.C, V.C.1).

use crate::common::error::Problem;
use crate::common::reader::Reader;
use super::sections::{LaneSpec, ObstacleLayout, ObstaclesSpec, Rock};

/// Parse `x_m,y_m,diameter_m` rows (a header first) of scenario-given obstacles; diameter 0 is
/// a single point obstacle. Every bad row is reported.
pub fn parse_csv(text: &str, r: &Reader) -> Vec<Rock> {
    let mut out = Vec::new();
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, head)) = lines.next() else {
        r.problem("obstacles.file", "an empty file", "a header x_m,y_m,diameter_m and one row per obstacle");
        return out;
    };
    let header: Vec<String> = head.split(',').map(|c| c.trim().to_ascii_lowercase()).collect();
    let col = |n: &str| header.iter().position(|h| h == n);
    let (Some(ix), Some(iy)) = (col("x_m"), col("y_m")) else {
        r.problem("obstacles.file:1", head.to_string(), "a header with columns x_m, y_m and diameter_m");
        return out;
    };
    let id = col("diameter_m");
    // any other column would be ignored (a misspelt diameter_m would make every rock a point)
    for (i, h) in header.iter().enumerate() {
        if !["x_m", "y_m", "diameter_m"].contains(&h.as_str()) || col(h) != Some(i) {
            r.problem("obstacles.file:1", format!("column {h:?} (header {:?})", header.join(",")), "the columns x_m, y_m and optionally diameter_m, each once (no other column)");
        }
    }
    let mut rows = 0;
    for (n, line) in lines {
        rows += 1;
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |i: usize| cells.get(i).and_then(|c| c.parse::<f64>().ok()).filter(|v| v.is_finite());
        let d = match id {
            Some(i) => num(i).filter(|d| *d >= 0.0),
            None => Some(0.0),
        };
        match (num(ix), num(iy), d) {
            (Some(x), Some(y), Some(diameter)) => out.push(Rock { x, y, diameter }),
            _ => r.problem(&format!("obstacles.file:{}", n + 1), format!("{line:?}"), "x_m,y_m as numbers and diameter_m >= 0"),
        }
    }
    if rows == 0 {
        r.problem("obstacles.file", "a header and no rows (0 obstacles)", "one row per obstacle (at least one; for none, leave obstacles.layout = \"random\" with count = 0)");
    }
    out
}

/// The scenario-given obstacles (layout = "file"), or problems recorded in `r`.
pub fn load(o: &ObstaclesSpec, lane: &LaneSpec, r: &Reader) -> Vec<Rock> {
    if o.layout != ObstacleLayout::File || o.file.is_empty() {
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

//! Polygon lanes (issue #16): reflection at any edge mirrors the heading about the edge's normal
//! (V.A: angle in = angle out), and no vehicle ever leaves an L-shaped or a trapezoid lane, over
//! many seeds, whatever the policy's options; every vehicle reaches its zone and searches it.

use swarmsearch_core::common::math;
use serde_json::{json, Value};
use std::path::Path;
use swarmsearch_core::common::geometry::Heading;
use swarmsearch_core::common::polygon::Polygon;
use swarmsearch_core::lane::area::{Area, Edge};
use swarmsearch_core::lane::spec::shapes::ShapeKind;
use swarmsearch_core::lane::replication::Stepping;
use swarmsearch_core::lane::vehicle::Mode;
use swarmsearch_core::{Model, Scenario};
use std::sync::Arc;

const L: [[f64; 2]; 6] = [[0.0, 0.0], [40.0, 0.0], [40.0, 100.0], [20.0, 100.0], [20.0, 200.0], [0.0, 200.0]];
const TRAPEZOID: [[f64; 2]; 4] = [[0.0, 0.0], [60.0, 0.0], [45.0, 150.0], [15.0, 150.0]];

fn poly(points: &[[f64; 2]]) -> Area {
    Area::Poly(Arc::new(Polygon::new(&[points.iter().map(|p| (p[0], p[1])).collect()])))
}

/// The angle between a heading and an edge's direction, unsigned, in [0, pi/2].
fn angle_to(h: Heading, dir: (f64, f64)) -> f64 {
    let n = (dir.0 * dir.0 + dir.1 * dir.1).sqrt();
    let c = (h.x * dir.0 + h.y * dir.1) / n;
    let a = math::acos(c.clamp(-1.0, 1.0));
    a.min(std::f64::consts::PI - a)
}

#[test]
fn an_oblique_edge_reflects_at_the_angle_of_incidence() {
    // the trapezoid's right side runs from (60, 0) to (45, 150); its outward normal points right-up
    let area = poly(&TRAPEZOID);
    let dir = (-15.0, 150.0);
    let (x, y) = (52.5 - 0.1, 75.0); // just inside the midpoint of that side
    for deg in [0.0f64, 20.0, 45.0, 80.0, -30.0, -60.0] {
        let h0 = Heading::from_angle(deg.to_radians());
        let mut h = h0;
        assert_eq!(area.reflect(x, y, 0.3, &mut h), Edge::Band { reflected: true }, "heading {deg}");
        // angle in = angle out, on the other side of the normal, and now pointing inward
        assert!((angle_to(h0, dir) - angle_to(h, dir)).abs() < 1e-12, "heading {deg}");
        let n = (150.0, 15.0);
        assert!(h.x * n.0 + h.y * n.1 < 0.0 && h0.x * n.0 + h0.y * n.1 > 0.0);
        assert!(((h.x * h.x + h.y * h.y) - 1.0).abs() < 1e-12);
    }
    // heading inward in the band: kept, but in the band
    let mut h = Heading::from_angle(170f64.to_radians());
    assert_eq!(area.reflect(x, y, 0.3, &mut h), Edge::Band { reflected: false });
    assert_eq!(h, Heading::from_angle(170f64.to_radians()));
    assert_eq!(area.reflect(30.0, 75.0, 0.3, &mut h), Edge::Clear);
}

#[test]
fn a_concave_corner_reflects_off_the_edge_it_is_heading_into() {
    let area = poly(&L);
    // near the concave corner (20, 100): under the foot's top edge y = 100 (x > 20) heading up-right
    let mut h = Heading::from_angle(60f64.to_radians());
    assert_eq!(area.reflect(20.2, 99.9, 0.3, &mut h), Edge::Band { reflected: true });
    assert!((h.angle() - 300f64.to_radians()).abs() < 1e-12); // angle in = angle out off y = 100
    // beside the arm's right side x = 20 (y > 100) heading right and up: off x = 20
    let mut h = Heading::from_angle(30f64.to_radians());
    assert_eq!(area.reflect(19.9, 100.2, 0.3, &mut h), Edge::Band { reflected: true });
    assert!((h.angle() - 150f64.to_radians()).abs() < 1e-12);
    // in the open quadrant below the corner, heading down-right: the arm's side x = 20 ends at
    // the corner and is not met (its foot is off the segment); y = 100 is heading-inward
    let mut h = Heading::from_angle(-45f64.to_radians());
    assert_eq!(area.reflect(20.1, 99.9, 0.3, &mut h), Edge::Band { reflected: false });
    // in the convex corner (40, 100) heading out through both edges: both components mirrored
    let mut h = Heading::from_angle(45f64.to_radians());
    assert_eq!(area.reflect(39.9, 99.9, 0.3, &mut h), Edge::Band { reflected: true });
    assert!((h.angle() - 225f64.to_radians()).abs() < 1e-12);
    // a move out through the arm's side is mirrored about that side's normal (first edge crossed)
    let mut h = Heading::from_angle(20f64.to_radians());
    area.mirror_off(19.9, 120.0, 20.3, 120.1, &mut h);
    assert!((h.angle() - 160f64.to_radians()).abs() < 1e-12);
    // the quiet-run bound is the distance to the nearest edge: from (25, 95) the corner's arms are 5 away
    assert!(area.reaches_band(25.0, 95.0, 4.8, 0.3) && !area.reaches_band(25.0, 95.0, 4.6, 0.3));
    assert_eq!(area.moves_clear_of_band(25.0, 95.0, 0.0, 1.0, 0.3), 4.0);
}

/// `points` with zones: the strips [z L / n, (z + 1) L / n] clipped by hand.
fn scenario(points: &[[f64; 2]], zones: Value, extra: Value) -> Value {
    let mut v = json!({
        "lane": {"polygon_m": points, "zones": 1},
        "fleet": {"vehicles": 10},
        "mission": {"duration_s": 1800},
    });
    if !zones.is_null() {
        v["lane"]["zones"] = json!(zones.as_array().unwrap().len());
        v["lane"]["zone_polygons_m"] = zones;
    }
    merge(&mut v, extra);
    v
}

fn merge(a: &mut Value, b: Value) {
    if let (Value::Object(a), Value::Object(b)) = (a, b) {
        for (k, v) in b {
            match (a.get_mut(&k), v) {
                (Some(x @ Value::Object(_)), v @ Value::Object(_)) => merge(x, v),
                (_, v) => {
                    a.insert(k, v);
                }
            }
        }
    }
}

/// Over seeds and replications (both steppers): every vehicle always inside the lane, and once
/// searching always in its zone, or out of it by at most one move (a turn in the band is
/// followed by a move before the boundary check, and the step back after a TO call returns to
/// the last position, which may be the last transit move: as in the rectangle); all reach their zones.
fn never_outside(v: Value, seeds: std::ops::Range<u64>) {
    never_outside_by(v, seeds, true)
}

/// As `never_outside`; `zone_checked` false: the lane only (non-ideal motion turns over a distance,
/// so it overshoots its zone's bounds, which only the lane's edge refuses).
fn never_outside_by(v: Value, seeds: std::ops::Range<u64>, zone_checked: bool) {
    let sc = Scenario::from_value(&v, Path::new(".")).expect("valid scenario");
    for stepping in [Stepping::Events, Stepping::Plain] {
        let mut model = Model::new(sc.clone());
        model.stepping = stepping;
        let lane = &model.field.lane;
        let one_move = sc.fleet.transit_speed_mps.max(sc.fleet.search_speed_mps);
        for seed in seeds.clone() {
            let mut searched = vec![false; sc.fleet.vehicles as usize];
            model.replicate_with(seed, 0, |t, fleet, _| {
                for (i, veh) in fleet.iter().enumerate() {
                    assert!(!lane.area.beyond(veh.pose.x, veh.pose.y, 1e-9), "seed {seed} t {t}: vehicle {i} outside at ({}, {})", veh.pose.x, veh.pose.y);
                    if !matches!(veh.mode, Mode::Queued | Mode::Transit) {
                        searched[i] = true;
                        assert!(!zone_checked || !lane.zone_areas[veh.assignment.zone].beyond(veh.pose.x, veh.pose.y, one_move), "seed {seed} t {t}: vehicle {i} out of zone {} at ({}, {}) {:?} h {:?}", veh.assignment.zone, veh.pose.x, veh.pose.y, veh.mode, veh.pose.heading);
                    }
                }
            });
            assert!(searched.iter().all(|&s| s), "seed {seed} {stepping:?} {v}: a vehicle never reached its zone: {searched:?}");
        }
    }
}

#[test]
fn no_vehicle_leaves_an_l_shaped_lane() {
    // three zones: the middle one is L-shaped itself (the concave corner (20, 100) inside it)
    let (a, b) = (200.0 / 3.0, 2.0 * (200.0 / 3.0));
    let zones = json!([
        [[[0.0, 0.0], [40.0, 0.0], [40.0, a], [0.0, a]]],
        [[[0.0, a], [40.0, a], [40.0, 100.0], [20.0, 100.0], [20.0, b], [0.0, b]]],
        [[[0.0, b], [20.0, b], [20.0, 200.0], [0.0, 200.0]]],
    ]);
    never_outside(scenario(&L, zones.clone(), json!({})), 1..6);
    // wide turns and the text's transit, rocks and uniform targets
    never_outside(scenario(&L, zones.clone(), json!({"search": {"turn_range_deg": 180, "tbhc_s": 3}, "fleet": {"transit": "random-heading"}})), 1..4);
    never_outside(scenario(&L, zones, json!({"targets": {"layout": "uniform", "count": 30}})), 1..4);
    // one zone: the whole L, its concave corner inside; with rocks (a rock against the foot's top
    // edge can pocket a transit sliding along it to the arm: not with one zone, see docs/model.md)
    never_outside(scenario(&L, Value::Null, json!({})), 1..4);
    never_outside(scenario(&L, Value::Null, json!({"obstacles": {"count": 15}})), 1..4);
}

#[test]
fn no_vehicle_leaves_a_trapezoid_lane() {
    let zones = json!([
        [[[0.0, 0.0], [60.0, 0.0], [52.5, 75.0], [7.5, 75.0]]],
        [[[7.5, 75.0], [52.5, 75.0], [45.0, 150.0], [15.0, 150.0]]],
    ]);
    never_outside(scenario(&TRAPEZOID, zones.clone(), json!({})), 1..6);
    never_outside(scenario(&TRAPEZOID, zones.clone(), json!({"fleet": {"start": "uniform"}, "search": {"tbhc_s": 30}})), 1..4);
    never_outside_by(scenario(&TRAPEZOID, zones.clone(), json!({"kinematics": {"model": "tracked"}, "navigation": {"compass_noise_deg": 5}})), 1..3, false);
    never_outside(scenario(&TRAPEZOID, zones, json!({"obstacles": {"count": 15}, "targets": {"layout": "uniform", "count": 30}})), 1..4);
}

#[test]
fn quiet_stepping_is_identical_to_plain_in_a_polygon() {
    // the quiet-run bounds (distance to each edge, or to its line along the move) must never let
    // a coasting vehicle skip a second in which the plain stepper would reflect it
    let cases = [
        scenario(&L, Value::Null, json!({"obstacles": {"count": 10}})),
        scenario(&TRAPEZOID, Value::Null, json!({"search": {"tbhc_s": 30}, "fleet": {"vehicles": 6}, "mission": {"duration_s": 3600}})),
        scenario(&TRAPEZOID, Value::Null, json!({"targets": {"layout": "uniform", "count": 20}, "search": {"tbhc_clock": "since-turn"}})),
    ];
    for v in cases {
        let sc = Scenario::from_value(&v, Path::new(".")).unwrap();
        let mut quiet = Model::new(sc.clone());
        quiet.stepping = Stepping::Events;
        let mut plain = Model::new(sc);
        plain.stepping = Stepping::Plain;
        for seed in 1..6 {
            assert!(format!("{:?}", quiet.replicate(seed, 0)) == format!("{:?}", plain.replicate(seed, 0)), "seed {seed}: {v}");
        }
    }
}

#[test]
fn bad_polygons_are_refused_naming_the_field() {
    let bad = |lane: Value, wanted: &str, words: &str| {
        let err = Scenario::from_value(&json!({"lane": lane}), Path::new(".")).expect_err("refused");
        assert!(err.problems.iter().any(|p| p.path == wanted && p.allowed.contains(words)), "{wanted}: {:?}", err.problems);
    };
    bad(json!({"polygon_m": [[0, 0], [10, 10], [10, 0], [0, 10]], "zones": 1}), "lane.polygon_m", "self-intersecting");
    bad(json!({"polygon_m": [[0, 0], [5, 0], [10, 0]], "zones": 1}), "lane.polygon_m", "degenerate");
    bad(json!({"polygon_m": [[0, 0], [0.5, 0], [0.5, 0.5]], "zones": 1}), "lane.polygon_m", "too small");
    bad(json!({"polygon_m": [[0, 0], [1]], "zones": 1}), "lane.polygon_m", "[x, y] points");
    bad(json!({"polygon_m": L, "zones": 3}), "lane.zone_polygons_m", "Python package");
    bad(json!({"polygon_m": L, "zones": 1, "width_m": 45.72}), "lane.width_m", "extent 40");
    let err = Scenario::from_value(&json!({"lane": {"polygon_m": L, "zones": 1}, "fleet": {"release_points_m": [[0, 0], [30, 150]]}}), Path::new(".")).unwrap_err();
    assert_eq!(err.problems.len(), 1);
    assert_eq!(err.problems[0].path, "fleet.release_points_m[1]");
    // the lawnmower sweeps polygon lanes (issue #27; tests/lawnmower_polygon.rs)
    assert!(Scenario::from_value(&json!({"lane": {"polygon_m": L, "zones": 1}, "search": {"policy": "lawnmower"}}), Path::new(".")).is_ok());
}

#[test]
fn the_rectangle_as_a_polygon_releases_from_its_corners_and_clips_nothing() {
    let rect = [[0.0, 0.0], [45.72, 0.0], [45.72, 384.048], [0.0, 384.048]];
    let sc = Scenario::from_value(&json!({"lane": {"polygon_m": rect, "zones": 1}}), Path::new(".")).unwrap();
    let d = Scenario::thesis_default();
    assert_eq!(sc.target_list, d.target_list);
    let m = Model::new(sc);
    assert_eq!(m.field.lane.release_of(0).0, (0.0, 0.0));
    assert_eq!(m.field.lane.release_of(1).0, (45.72, 0.0));
    // the L's bands are clipped to it: none in the cut-out corner
    let sc = Scenario::from_value(&json!({"lane": {"polygon_m": L, "zones": 1}}), Path::new(".")).unwrap();
    assert!(!sc.target_list.is_empty() && sc.target_list.iter().all(|t| !(t.x > 20.0 && t.y > 100.0)));
}

#[test]
fn random_hedgehogs_and_wire_lie_inside_an_l_shaped_lane() {
    // issue #15 in a polygon lane: a hedgehog's centre and every point of a wire run lie in the
    // lane's polygon, not only in its bounding box (the L leaves a quarter of it outside)
    let v = scenario(&L, Value::Null, json!({"obstacles": {"hedgehogs": 40, "wires": 8, "wire_length_m": [10.0, 30.0]}}));
    let model = Model::new(Scenario::from_value(&v, Path::new(".")).expect("valid"));
    let area = poly(&L);
    for rep in 0..5 {
        let field = model.field_of(9, rep);
        let obstacles = model.obstacles(&field, 9, rep);
        assert_eq!(obstacles.shapes.shapes.len(), 48);
        for shape in &obstacles.shapes.shapes {
            let (x, y) = shape.centre;
            assert!(area.contains(x, y), "replication {rep}: a shape centred at ({x}, {y}) outside the L");
            for &(a, b) in &shape.segs {
                for k in 0..=10 {
                    let f = k as f64 / 10.0;
                    let (px, py) = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
                    if shape.kind == ShapeKind::Wire {  // all of it inside
                        assert!(!area.beyond(px, py, 1e-9), "replication {rep}: wire at ({px}, {py})");
                    }
                }
            }
        }
    }
}

#[test]
fn a_slanted_seaward_edge_releases_from_both_its_ends() {
    // issue #27: only (0, 0) lies on y = 0, yet the fleet leaves from both ends of the seaward side
    let slanted = [[0.0, 0.0], [60.0, 10.0], [60.0, 300.0], [0.0, 300.0]];
    let m = Model::new(Scenario::from_value(&scenario(&slanted, Value::Null, json!({})), Path::new(".")).unwrap());
    assert_eq!(m.field.lane.release_of(0).0, (0.0, 0.0));
    assert_eq!(m.field.lane.release_of(1).0, (60.0, 10.0));
    // a projected rectangle: its seaward vertices millimetres off y = 0, given clockwise
    let projected = [[0.0, 0.002], [0.0, 384.05], [45.72, 384.048], [45.72, 0.0], [20.0, 0.0007]];
    let m = Model::new(Scenario::from_value(&scenario(&projected, Value::Null, json!({})), Path::new(".")).unwrap());
    assert_eq!(m.field.lane.release_of(0).0, (0.0, 0.002));
    assert_eq!(m.field.lane.release_of(1).0, (45.72, 0.0));
    // a lane widening to the beach: its sides face the sea a little, but not its seaward side
    let m = Model::new(Scenario::from_value(&scenario(&[[10.0, 0.0], [50.0, 0.0], [60.0, 300.0], [0.0, 300.0]], Value::Null, json!({})), Path::new(".")).unwrap());
    assert_eq!((m.field.lane.release_of(0).0, m.field.lane.release_of(1).0), ((10.0, 0.0), (50.0, 0.0)));
    // a lane pointed seaward: both at its point
    let m = Model::new(Scenario::from_value(&scenario(&[[30.0, 0.0], [60.0, 100.0], [0.0, 100.0]], Value::Null, json!({})), Path::new(".")).unwrap());
    assert_eq!((m.field.lane.release_of(0).0, m.field.lane.release_of(1).0), ((30.0, 0.0), (30.0, 0.0)));
}

#[test]
fn a_release_point_millimetres_off_the_edge_is_accepted_and_moved_onto_it() {
    let slanted = [[0.0, 0.0], [60.0, 10.0], [60.0, 300.0], [0.0, 300.0]];
    // (30, 5) is on the slanted edge; 4 mm below it is accepted, 2 cm below refused
    let off = |dy: f64| scenario(&slanted, Value::Null, json!({"fleet": {"release_points_m": [[30.0, 5.0 - dy], [0.0, 0.0]]}}));
    let m = Model::new(Scenario::from_value(&off(0.004), Path::new(".")).unwrap());
    let (x, y) = m.field.lane.release_of(0).0;
    assert!(m.field.lane.area.contains(x, y) && (x - 30.0).abs() < 0.004 && (y - 5.0).abs() < 0.004, "({x}, {y})");
    let err = Scenario::from_value(&off(0.02), Path::new(".")).unwrap_err();
    assert_eq!(err.problems[0].path, "fleet.release_points_m[0]");
    assert!(err.problems[0].allowed.contains("within 0.01 m"));
    // the rectangle: 5 mm outside its corner is released from the corner
    let v = json!({"fleet": {"release_points_m": [[-0.005, -0.005], [45.725, 0.0]]}});
    let m = Model::new(Scenario::from_value(&v, Path::new(".")).unwrap());
    assert_eq!((m.field.lane.release_of(0).0, m.field.lane.release_of(1).0), ((0.0, 0.0), (45.72, 0.0)));
}

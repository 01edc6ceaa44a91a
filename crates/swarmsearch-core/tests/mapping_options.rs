//! The obstacle options of issue #14 (part 3): what the mapped count counts
//! (`obstacles.mapped_counts`) and when a circumnavigating vehicle's last target stops it
//! (`obstacles.mapping_target_stop`); each rule on a vehicle (quiet-second stepping under them is
//! checked in tests/stepping.rs).

use swarmsearch_core::common::math;
use serde_json::json;
use std::path::Path;
use swarmsearch_core::common::geometry::Heading;
use swarmsearch_core::common::reader::FT;
use swarmsearch_core::common::rng::Stream;
use swarmsearch_core::lane::obstacles::{point_count, Obstacles};
use swarmsearch_core::lane::rules::Rules;
use swarmsearch_core::lane::spec::{Rock, Target};
use swarmsearch_core::lane::vehicle::circumnavigate::{Mapping, Phase};
use swarmsearch_core::lane::vehicle::{Mode, Vehicle};
use swarmsearch_core::lane::world::{Field, World};
use swarmsearch_core::lane::lane::{Corner, Lane};
use swarmsearch_core::{Model, Scenario};

fn scenario(v: serde_json::Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).expect("valid scenario")
}

/// A vehicle searching at (x, y) along +x.
fn searcher(x: f64, y: f64, n_targets: usize, rules: &Rules) -> Vehicle {
    let mut v = Vehicle::new(0, 0, 3, (x, y), Corner::Left, n_targets, rules);
    v.mode = Mode::Search;
    v.pose.speed = rules.motion.search_speed;
    v.clock.s = 1;
    v.pose.heading = Heading::from_angle(0.0);
    v
}

#[test]
fn points_count_every_point_sensed_and_the_box_of_a_finished_circumnavigation() {
    // one vehicle straight at a lone rock: with "points" every point of its ring is marked found
    // by the end of the circumnavigation (sensed on the way, or inside the estimated box widened
    // by 0.15 m: chk_stob), and the mapped count is in points; with "rocks" it is one rock
    for d_ft in [2.0, 5.0, 10.0] {
        for counts in ["rocks", "points"] {
            let sc = scenario(json!({"search": {"tbhc_s": 86400, "turn_range_deg": 0.0}, "obstacles": {"mapped_counts": counts}}));
            let rules = Rules::new(&sc);
            let field = Field::new(Lane::of(&sc), vec![], rules.sensor.r);
            let d = d_ft * FT;
            let obs = Obstacles::from_rocks(45.72, 384.048, vec![Rock { x: 22.0, y: 40.0, diameter: d }]);
            let mut w = World::new(&field, &obs);
            if counts == "points" {
                w.count_points();
            }
            let mut v = searcher(22.0 - d / 2.0 - 3.0, 40.3, 0, &rules);
            let mut rng = Stream::new(3, 0);
            let mut found_before_finish = 0;
            for t in 1..=3600 {
                w.board.now = t;
                v.second(&mut w, &rules, &mut rng);
                if w.board.rocks[0].mapped_s >= 0 {
                    break;
                }
                found_before_finish = w.points_found;
            }
            assert!(w.board.rocks[0].mapped_s > 0, "{d_ft} ft: never mapped");
            assert_eq!(w.board.mapped_count, 1);
            if counts == "rocks" {
                assert!(w.point_found.is_empty());
                assert_eq!(w.mapped_units(), 1);
            } else {
                let ring = obs.points.len() as u32;
                assert!(found_before_finish > 0 && found_before_finish <= ring, "{d_ft} ft: {found_before_finish} sensed");
                assert_eq!(w.points_found, ring, "{d_ft} ft: {} of {ring} points found", w.points_found);
                assert_eq!(w.mapped_units(), ring);
            }
        }
    }
}

#[test]
fn points_are_the_unit_of_the_summary_and_the_curve() {
    // obstacles.mapped_counts = "points": the replication's obstacles are its point obstacles,
    // the mapped count and curve are points found (never more than there are, never falling);
    // rock outcomes and the rocks themselves are the same as with "rocks" (common random numbers)
    let base = json!({"obstacles": {"count": 30}, "mission": {"duration_s": 3600}});
    let mut pts = base.clone();
    pts["obstacles"]["mapped_counts"] = json!("points");
    let (a, b) = (Model::new(scenario(base)), Model::new(scenario(pts)));
    for rep in 0..3 {
        let (ra, rb) = (a.replicate(2, rep), b.replicate(2, rep));
        let points = a.obstacles(&a.field, 2, rep).points.len() as u32;
        assert_eq!(point_count(&rb.rocks) as u32, points, "the summary's obstacles under \"points\"");
        assert!(rb.mapped <= points && rb.mapped >= ra.mapped);
        assert!(rb.mapped_curve.windows(2).all(|p| p[0] <= p[1]));
        assert_eq!(*rb.mapped_curve.last().unwrap(), rb.mapped);
        // counting is all the option changes
        assert_eq!((ra.identified, ra.end_s, ra.encounters), (rb.identified, rb.end_s, rb.encounters));
        assert_eq!(format!("{:?}", ra.board.rocks), format!("{:?}", rb.board.rocks)); // (NaN estimates)
    }
}

/// A vehicle circumnavigating rock 0 (far away) whose last TO target lies beside it, to its left
/// and in range; returns how far it has moved after each of `secs` seconds, and its last mode.
fn beside_its_last_target(stop: &str, secs: u32) -> (Vec<f64>, Mode) {
    let sc = scenario(json!({"obstacles": {"mapping_target_stop": stop}}));
    let rules = Rules::new(&sc);
    let target = Target { x: 20.0, y: 40.0 + 0.5, threat: true };
    let field = Field::new(Lane::of(&sc), vec![target], rules.sensor.r);
    let obs = Obstacles::from_rocks(45.72, 384.048, vec![Rock { x: 40.0, y: 300.0, diameter: 2.0 * FT }]);
    let mut w = World::new(&field, &obs);
    let mut v = searcher(20.0, 40.0, 1, &rules);
    v.memory.last_to = Some(0);
    let m = Mapping { rock: 0, start: (30.0, 30.0), steps: 0, since: 0, phase: Phase::Hug, bbox: [39.7, 40.3, 299.7, 300.3] };
    v.mode = Mode::Circumnavigate(m);
    w.board.rock_claimed[0] = true;
    let mut rng = Stream::new(1, 0);
    let mut moved = Vec::new();
    for t in 1..=secs {
        w.board.now = t;
        v.second(&mut w, &rules, &mut rng);
        moved.push(math::hypot(v.pose.x - 20.0, v.pose.y - 40.0));
    }
    (moved, v.mode)
}

#[test]
fn a_last_target_beside_a_mapping_vehicle_stops_it_only_in_range_mode() {
    // corrected default: a target beside or behind does not hold the vehicle
    let (moved, _) = beside_its_last_target("ahead", 3);
    assert!(moved[0] > 0.0, "the default drives on past its last target");
    // the program's rule: the target anywhere in range stops it, every second (it may turn,
    // never move) until the circumnavigation is abandoned (obstacles.max_mapping_s = 900)
    let (moved, mode) = beside_its_last_target("in-range", 600);
    assert!(moved.iter().all(|&d| d == 0.0), "held beside its last target");
    assert!(matches!(mode, Mode::Circumnavigate(_)));
    let (moved, mode) = beside_its_last_target("in-range", 1000);
    assert!(!matches!(mode, Mode::Circumnavigate(_)), "abandoned after max_mapping_s");
    assert!(moved[..900].iter().all(|&d| d == 0.0));
}

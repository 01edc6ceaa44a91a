//! Obstacles: circumnavigation of lone rocks, and invariants over many seeds with random rocks.

use serde_json::json;
use std::path::Path;
use swarmsearch_core::common::geometry::Heading;
use swarmsearch_core::common::reader::FT;
use swarmsearch_core::common::rng::Stream;
use swarmsearch_core::lane::obstacles::Obstacles;
use swarmsearch_core::lane::rules::Rules;
use swarmsearch_core::lane::spec::Rock;
use swarmsearch_core::lane::vehicle::{Mode, Vehicle};
use swarmsearch_core::lane::world::{Field, World};
use swarmsearch_core::lane::lane::{Corner, Lane};
use swarmsearch_core::{Model, Scenario};

fn scenario(v: serde_json::Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).expect("valid scenario")
}

#[test]
fn a_lone_rock_of_each_size_is_circumnavigated_and_measured() {
    // one vehicle searching straight at a rock: it maps it, ends near where it began, and its
    // diameter estimate is within 15 % of the truth, for rocks of 1 to 10 ft
    let sc = scenario(json!({"search": {"tbhc_s": 86400, "turn_range_deg": 0.0}}));
    let rules = Rules::new(&sc);
    let field = Field::new(Lane::of(&sc), vec![], rules.sensor.r);
    for d_ft in 1..=10 {
        let d = d_ft as f64 * FT;
        let rock = Rock { x: 22.0, y: 40.0, diameter: d };
        let obs = Obstacles::from_rocks(45.72, 384.048, vec![rock]);
        let mut w = World::new(&field, &obs);
        let mut v = Vehicle::new(0, 0, 3, (22.0 - d / 2.0 - 3.0, 40.3), Corner::Left, 0, &rules);
        v.mode = Mode::Search;
        v.pose.speed = rules.motion.search_speed;
        v.clock.s = 1;
        v.pose.heading = Heading::from_angle(0.0);
        let mut rng = Stream::new(d_ft, 0);
        let mut start = None;
        for t in 1..=3600 {
            w.board.now = t;
            v.second(&mut w, &rules, &mut rng);
            if let (None, Mode::Circumnavigate(m)) = (start, v.mode) {
                start = Some(m.start);
            }
            assert!(!obs.inside(v.pose.x, v.pose.y), "{d_ft} ft: inside the rock at {t} s");
            if w.board.rocks[0].mapped_s >= 0 {
                break;
            }
        }
        let out = w.board.rocks[0];
        assert!(out.mapped_s > 0, "{d_ft} ft rock never mapped");
        let (sx, sy) = start.expect("circumnavigation began");
        assert!((v.pose.x - sx).abs() < rules.obstacles.r && (v.pose.y - sy).abs() < rules.obstacles.r, "{d_ft} ft: ended away from its start");
        assert!((out.est_d - d).abs() <= 0.15 * d, "{d_ft} ft: estimated {:.3} m for {:.3} m", out.est_d, d);
        assert!((out.est_x - rock.x).abs() < 0.15 * d + 0.05 && (out.est_y - rock.y).abs() < 0.15 * d + 0.05);
        assert_eq!(out.operational, out.est_d >= 3.0 * FT);
    }
}

/// Watch replications with random rocks and check, every second, the invariants of the issue.
fn invariants(seed: u64, reps: u64, rocks: u32) -> (u32, f64) {
    let sc = scenario(json!({"obstacles": {"count": rocks}, "mission": {"duration_s": 7200}}));
    let model = Model::new(sc);
    let lane = model.field.lane.clone();
    let mut longest_still = 0;
    let mut mapped = 0.0;
    for rep in 0..reps {
        let obs = model.obstacles(&model.field, seed, rep);
        let mut last_pos: Vec<(f64, f64)> = Vec::new();
        let mut still_since: Vec<u32> = Vec::new();
        let r = model.replicate_with(seed, rep, |t, fleet, _| {
            if last_pos.is_empty() {
                last_pos = fleet.iter().map(|v| (v.pose.x, v.pose.y)).collect();
                still_since = vec![t; fleet.len()];
            }
            for (i, v) in fleet.iter().enumerate() {
                assert!(!obs.inside(v.pose.x, v.pose.y), "seed {seed} rep {rep} t {t}: vehicle {i} inside a rock at ({}, {})", v.pose.x, v.pose.y);
                assert!((0.0..=lane.width).contains(&v.pose.x) && (0.0..=lane.length).contains(&v.pose.y), "vehicle {i} left the lane");
                if v.mode == Mode::Queued || (v.pose.x, v.pose.y) != last_pos[i] {
                    still_since[i] = t;
                    last_pos[i] = (v.pose.x, v.pose.y);
                }
                longest_still = longest_still.max(t - still_since[i]);
            }
        });
        mapped += r.mapped as f64 / reps as f64;
    }
    (longest_still, mapped)
}

#[test]
fn vehicles_never_enter_rocks_leave_the_lane_or_stay_still_long() {
    for (seed, rocks) in [(1, 50), (2, 50), (3, 50), (4, 50), (5, 100)] {
        let (still, mapped) = invariants(seed, 4, rocks);
        // the longest standing time is a TO call (TC + TD = 20 s) held up by vehicles of higher
        // rank; a deadlock would show as thousands of seconds
        assert!(still <= 300, "seed {seed}: a vehicle stood still {still} s");
        assert!(mapped > 0.5 * rocks as f64, "seed {seed}: only {mapped} of {rocks} mapped in 2 h");
    }
}

#[test]
fn shared_map_avoids_mapping_twice() {
    // with the shared map each rock is circumnavigated about once; with each vehicle's own map
    // rocks that others mapped are circumnavigated again
    let base = json!({"obstacles": {"count": 50}, "mission": {"duration_s": 7200}});
    let mut own = base.clone();
    own["obstacles"]["shared_map"] = json!(false);
    let a = Model::new(scenario(base)).run_chunk(5, 0, 16, 0).unwrap();
    let b = Model::new(scenario(own)).run_chunk(5, 0, 16, 0).unwrap();
    // the same rocks (their own stream) in both
    assert_eq!(a.replications[0].rocks, b.replications[0].rocks);
    let per_mapped = |c: &swarmsearch_core::lane::metrics::Chunk| -> f64 {
        let circ: u32 = c.replications.iter().map(|r| r.circumnavigations).sum();
        let mapped: u32 = c.replications.iter().map(|r| r.mapped).sum();
        circ as f64 / mapped as f64
    };
    let (shared, separate) = (per_mapped(&a), per_mapped(&b));
    assert!(shared < 1.2, "shared map: {shared} circumnavigations per mapped rock");
    assert!(separate > shared + 0.2, "own maps: {separate} vs shared {shared}");
}

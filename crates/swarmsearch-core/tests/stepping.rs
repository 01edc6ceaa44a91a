//! The event engine (the default: quiet seconds replayed lazily, avoidance swept over planned
//! positions) against the plain stepper (every check every second):
//! identical per-replication results — summaries, curves, per-target and per-rock outcomes.

use serde_json::json;
use std::path::Path;
use swarmsearch_core::lane::replication::Stepping;
use swarmsearch_core::{Model, Scenario};

fn same(v: serde_json::Value, seeds: std::ops::Range<u64>, reps: u64) {
    let sc = Scenario::from_value(&v, Path::new(".")).expect("valid scenario");
    let mut quiet = Model::new(sc.clone());
    quiet.stepping = Stepping::Events;
    let mut plain = Model::new(sc);
    plain.stepping = Stepping::Plain;
    for seed in seeds {
        for rep in 0..reps {
            let a = quiet.replicate(seed, rep);
            let b = plain.replicate(seed, rep);
            // compared through Debug, which prints the NaN estimates of unmapped rocks alike
            assert!(format!("{a:?}") == format!("{b:?}"), "differ: scenario {v}, seed {seed}, replication {rep}");
        }
    }
}

#[test]
fn thesis_lane_no_obstacles() {
    same(json!({"mission": {"duration_s": 7200}}), 1..4, 2);
}

#[test]
fn wide_turns_short_tbhc_since_turn_and_big_sensor() {
    same(json!({"search": {"turn_range_deg": 120, "tbhc_s": 5, "tbhc_clock": "since-turn"},
                "sensor": {"target_radius_ft": 4, "pcc": 0.8}, "mission": {"duration_s": 5400}}), 1..3, 2);
}

#[test]
fn with_rocks_memory_and_odd_fleet() {
    same(json!({"obstacles": {"count": 50}, "fleet": {"vehicles": 13}, "targets": {"memory": "fleet"},
                "mission": {"duration_s": 7200}}), 1..3, 2);
}

#[test]
fn transit_among_rocks_and_shapes() {
    // quiet transits between obstacles: rocks across both release edges' paths (pockets against
    // the edge, detours), one just clear of the path, a hedgehog and a wire on them, 6 m
    // clearance steps between; the straight and the random-heading transit
    let rows = json!([{"kind": "rock", "x_m": 0.8, "y_m": 40.0, "diameter_m": 2.0},
                      {"kind": "rock", "x_m": 1.5, "y_m": 70.0, "diameter_m": 2.0},
                      {"kind": "rock", "x_m": 44.0, "y_m": 55.0, "diameter_m": 3.0},
                      {"kind": "rock", "x_m": 2.0, "y_m": 100.0, "diameter_m": 0.0},
                      {"kind": "hedgehog", "x_m": 1.0, "y_m": 130.0, "size_m": 1.6, "rotation_deg": 10.0},
                      {"kind": "wire", "points": [[40.0, 150.0], [45.72, 152.0]]}]);
    for transit in ["straight", "random-heading"] {
        same(json!({"obstacles": {"count": 20, "rows": rows}, "fleet": {"vehicles": 30, "transit": transit},
                    "mission": {"duration_s": 2400}}), 1..3, 2);
    }
}

#[test]
fn fast_vehicles_with_a_short_obstacle_sensor() {
    // a move longer than the obstacle sensor's range: rocks entered between two looks (the
    // quiet run's exact rock bound, lane/obstacles/sensor.rs quiet_run, bounds both)
    same(json!({"fleet": {"search_speed_mps": 1.5}, "sensor": {"target_radius_ft": 6, "obstacle_radius_ft": 1},
                "obstacles": {"count": 150}, "mission": {"duration_s": 2400}}), 1..3, 2);
}

#[test]
fn detection_probability_edge_stops_and_no_avoidance() {
    same(json!({"sensor": {"detection_p": 0.7}, "boundary": {"edge_band_stop": "always"},
                "avoidance": {"vehicle_distance_m": 0.0}, "fleet": {"vehicles": 50}, "mission": {"duration_s": 3600}}), 1..3, 1);
}

#[test]
fn small_sensor_with_sub_steps() {
    same(json!({"sensor": {"target_radius_ft": 0.5}, "mission": {"duration_s": 3600}}), 1..2, 2);
}

#[test]
fn idealised_uniform_start_counting_and_uniform_targets() {
    same(json!({"lane": {"zones": 1}, "fleet": {"start": "uniform", "vehicles": 10},
                "sensor": {"on_detection": "count", "pcc": 0.7}, "targets": {"layout": "uniform", "count": 100},
                "obstacles": {"count": 10}, "mission": {"duration_s": 3600}}), 1..3, 2);
}

#[test]
fn long_position_checks_short_classification_no_report() {
    // stopped seconds coast too: position checks and edge stops of 3 s, TC 3 s with no TD
    same(json!({"search": {"position_check_s": 3}, "sensor": {"classify_s": 3, "report_s": 0},
                "boundary": {"edge_band_stop": "always"}, "obstacles": {"count": 20}, "mission": {"duration_s": 5400}}), 1..4, 2);
}

#[test]
fn under_the_mapping_options() {
    same(json!({"obstacles": {"count": 50, "mapped_counts": "points", "mapping_target_stop": "in-range"},
                "sensor": {"target_radius_ft": 4}, "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"obstacles": {"count": 50, "mapped_counts": "points"}, "avoidance": {"vehicle_distance_ft": 4},
                "mission": {"duration_s": 3600}}), 3..4, 2);
}

#[test]
fn avoidance_with_wide_spacing_and_slow_release() {
    // many close pairs (a 3 m avoidance distance), vehicles released one pair every 20 s (the
    // sweep runs every second until all are out), and transit at three times the search speed
    same(json!({"avoidance": {"vehicle_distance_m": 3.0}, "fleet": {"vehicles": 12, "release_interval_s": 20,
                "transit_speed_mps": 0.9144}, "mission": {"duration_s": 3600}}), 1..4, 2);
}

#[test]
fn avoidance_in_a_large_fleet() {
    // 90 vehicles, rocks and a 2 m distance: some pair is always near
    same(json!({"fleet": {"vehicles": 90}, "avoidance": {"vehicle_distance_m": 2.0}, "obstacles": {"count": 20},
                "mission": {"duration_s": 1800}}), 1..3, 1);
}

#[test]
fn avoidance_in_a_dense_fleet() {
    // 400 vehicles: the sweep splits the lane into columns (events/columns.rs); in a current
    // that carries some out of the lane, into its edge columns
    same(json!({"fleet": {"vehicles": 400, "release_interval_s": 1}, "mission": {"duration_s": 1500}}), 1..3, 1);
    same(json!({"fleet": {"vehicles": 400, "release_interval_s": 1}, "avoidance": {"vehicle_distance_m": 1.0},
                "current": {"longshore_mps": 0.5, "sd_mps": 0.2, "update_s": 60}, "mission": {"duration_s": 1500}}), 1..2, 1);
    // a slanted lane: its bounding box wider than the lane at most heights
    same(json!({"lane": {"polygon_m": [[0, 0], [45.72, 8], [60, 384.048], [14, 384.048]], "zones": 1},
                "fleet": {"vehicles": 300, "release_interval_s": 1}, "mission": {"duration_s": 1200}}), 1..2, 1);
}

#[test]
fn avoidance_with_dynamics_and_the_lawnmower() {
    // no quiet runs (every second full), avoidance swept over the same planned positions
    same(json!({"kinematics": {"model": "tracked"}, "fleet": {"vehicles": 20}, "avoidance": {"vehicle_distance_m": 2.0},
                "mission": {"duration_s": 1200}}), 1..3, 1);
    same(json!({"search": {"policy": "lawnmower"}, "fleet": {"vehicles": 10}, "avoidance": {"vehicle_distance_m": 2.0},
                "mission": {"duration_s": 1800}}), 1..2, 2);
}

#[test]
fn a_watcher_sees_every_second_as_the_plain_loop_makes_it() {
    // a watched replication replays every vehicle to the second before the watcher reads it
    let sc = Scenario::from_value(&json!({"fleet": {"vehicles": 10}, "avoidance": {"vehicle_distance_m": 2.0},
                                          "mission": {"duration_s": 1800}}), Path::new(".")).expect("valid scenario");
    let seen = |stepping: Stepping| {
        let mut m = Model::new(sc.clone());
        m.stepping = stepping;
        let mut log = Vec::new();
        let r = m.replicate_with(3, 0, |t, fleet, board| {
            for v in fleet {
                log.push((t, v.id, v.pose.x.to_bits(), v.pose.y.to_bits(), v.clock.s, v.mode.code(), board.identified_count));
            }
        });
        (format!("{r:?}"), log)
    };
    let (a, b) = (seen(Stepping::Events), seen(Stepping::Plain));
    assert_eq!(a.1.len(), 10 * 1800);
    assert!(a == b, "the watched fleet differs");
}

#[test]
fn traces_are_the_plain_loops() {
    // the replay viewer's trace watches every second (as the coverage maps do)
    for v in [json!({"obstacles": {"count": 20}}),
              json!({"fleet": {"vehicles": 8, "release_interval_s": 30}, "mission": {"duration_s": 1800}})] {
        let sc = Scenario::from_value(&v, Path::new(".")).expect("valid scenario");
        let (mut a, mut b) = (Model::new(sc.clone()), Model::new(sc));
        a.stepping = Stepping::Events;
        b.stepping = Stepping::Plain;
        assert_eq!(format!("{:?}", a.trace(2, 1, 7)), format!("{:?}", b.trace(2, 1, 7)), "{v}");
    }
}

#[test]
fn events_parked_beyond_the_wheel() {
    // releases up to 330 s apart and classifications of 300 s: events further ahead than the
    // timing wheel's 256 s are parked and taken again
    same(json!({"fleet": {"vehicles": 12, "release_interval_s": 60}, "sensor": {"classify_s": 300, "report_s": 30},
                "mission": {"duration_s": 3600}}), 1..3, 1);
}

#[test]
fn with_limited_communication() {
    // exchanges read every position (lane/comms): multi-hop components, lost exchanges, a
    // station within range of the release corners, views of rocks and TO calls (period 0);
    // then exchanges every 30 s with a station up the beach
    same(json!({"comms": {"range_m": 20.0, "loss_p": 0.3, "station_range_m": 80.0}, "obstacles": {"count": 30},
                "targets": {"memory": "fleet"}, "fleet": {"vehicles": 15}, "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"comms": {"range_m": 50.0, "period_s": 30, "station_m": [20.0, 380.0], "station_range_m": 100.0},
                "targets": {"memory": "fleet"}, "mission": {"duration_s": 5400}}), 1..3, 2);
}

#[test]
fn vehicles_that_fail_and_vanish() {
    // failures at launch and in operation (issue #25): each failure second is a full second,
    // and a vanished vehicle leaves the avoidance sweep
    same(json!({"failures": {"rate_per_h": 2.0, "release_p": 0.1}, "avoidance": {"vehicle_distance_m": 2.0},
                "obstacles": {"count": 20}, "mission": {"duration_s": 3600}}), 1..4, 2);
    same(json!({"failures": {"rate_per_h": 3.0, "reporting": "on-recovery"}, "targets": {"memory": "fleet"},
                "search": {"position_check_s": 3}, "fleet": {"vehicles": 13}, "mission": {"duration_s": 3600}}), 1..3, 2);
}

#[test]
fn vehicles_that_fail_and_stay_as_obstacles() {
    // a wreck changes what everyone may meet: every quiet run ends before each failure second
    same(json!({"failures": {"rate_per_h": 4.0, "on_failure": "obstacle"}, "avoidance": {"vehicle_distance_m": 2.0},
                "fleet": {"vehicles": 30}, "mission": {"duration_s": 3600}}), 1..4, 2);
    same(json!({"failures": {"rate_per_h": 2.0, "release_p": 0.2, "on_failure": "obstacle", "reporting": "on-recovery"},
                "obstacles": {"count": 30}, "targets": {"memory": "vehicle"}, "sensor": {"target_radius_ft": 4},
                "mission": {"duration_s": 3600}}), 1..3, 2);
    // long straight runs past wrecks that appear meanwhile, seen from afar
    same(json!({"failures": {"rate_per_h": 6.0, "on_failure": "obstacle"}, "search": {"tbhc_s": 120},
                "sensor": {"obstacle_radius_m": 5.0}, "fleet": {"vehicles": 40}, "mission": {"duration_s": 3600}}), 1..3, 2);
    same(json!({"failures": {"rate_per_h": 6.0, "on_failure": "obstacle"}, "lane": {"zones": 1},
                "fleet": {"start": "uniform", "vehicles": 20}, "mission": {"duration_s": 1800}}), 1..3, 2);
}

#[test]
fn in_a_uniform_current() {
    // issue #25: runs between the current's updates are straight (a drift added to each step),
    // and end with the update window; vehicles pushed against the lane's side hold the edge
    let uniform = Scenario::from_value(&json!({"current": {"longshore_mps": 0.15, "sd_mps": 0.05}}), Path::new(".")).expect("valid");
    assert!(!Model::new(uniform).needs_plain(), "a uniform current keeps the quiet runs");
    same(json!({"current": {"longshore_mps": 0.15, "cross_shore_mps": -0.05, "sd_mps": 0.05, "tau_s": 120, "update_s": 45},
                "mission": {"duration_s": 5400}}), 1..4, 2);
    // with rocks and avoidance, a shoreward current (quiet transit) and some swept out
    same(json!({"current": {"cross_shore_mps": 0.1, "coupling": 0.7}, "obstacles": {"count": 30},
                "avoidance": {"vehicle_distance_m": 2.0}, "mission": {"duration_s": 3600}}), 1..3, 2);
    same(json!({"current": {"longshore_mps": -0.7, "sd_mps": 0.2, "update_s": 30}, "mission": {"duration_s": 3600}}), 1..3, 2);
    // quiet runs of vehicles the water holds at the lane's side or shore (a step of 0 on that
    // axis), across the band of a wall the heading points away from, past targets the memory
    // holds, and drifting transits; with edge stops in every band, and an own memory
    same(json!({"current": {"longshore_mps": 0.2}, "mission": {"duration_s": 3600}}), 1..4, 2);
    same(json!({"current": {"cross_shore_mps": 0.2}, "mission": {"duration_s": 3600}}), 1..4, 2);
    same(json!({"current": {"longshore_mps": -0.15, "cross_shore_mps": 0.12}, "search": {"tbhc_s": 30},
                "targets": {"memory": "vehicle"}, "mission": {"duration_s": 3600}}), 1..3, 2);
    same(json!({"current": {"longshore_mps": 0.2, "sd_mps": 0.05}, "boundary": {"edge_band_stop": "always"},
                "mission": {"duration_s": 3600}}), 1..3, 2);
}

#[test]
fn stuck_vehicles_are_counted_alike() {
    // circumnavigations cut off by a short mapping limit: stuck (lane/stuck.rs), the same on both
    // steppings; and some replications have stuck vehicles, others none
    let v = json!({"obstacles": {"count": 60, "max_mapping_s": 20}, "fleet": {"vehicles": 11}, "mission": {"duration_s": 3600}});
    same(v.clone(), 1..3, 2);
    let model = Model::new(Scenario::from_value(&v, Path::new(".")).expect("valid scenario"));
    let stuck: Vec<u32> = (0..6).map(|r| model.replicate(1, r).stuck).collect();
    assert!(stuck.iter().any(|&s| s > 0), "{stuck:?}");
    assert!(stuck.iter().all(|&s| s <= 11), "{stuck:?}");
    // the thesis's default lane: nobody stuck
    let model = Model::new(Scenario::thesis_default());
    assert_eq!((0..3).map(|r| model.replicate(1, r).stuck).sum::<u32>(), 0);
}

#[test]
fn with_a_current_failures_and_limited_communication_together() {
    // issue #25's three pieces at once: drift, wrecks appearing, views merged over links
    same(json!({"current": {"longshore_mps": 0.1, "sd_mps": 0.05, "update_s": 60},
                "failures": {"rate_per_h": 1.0, "on_failure": "obstacle", "reporting": "on-recovery"},
                "comms": {"range_m": 20.0, "station_range_m": 60.0}, "obstacles": {"count": 20},
                "targets": {"memory": "fleet"}, "mission": {"duration_s": 3600}}), 1..3, 2);
}

#[test]
fn the_one_pass_turn_second_at_its_limits() {
    // issue #24 (lane/events/turn.rs serves the last second of a position check in open water):
    // a heading change due right after the turn (TBHC 1 s, 2 s since the turn), a stop on
    // entering the edge band, and pocket checks on in open water (escape "on": a vehicle that
    // stayed within 3 m for 30 s heads for its zone's middle before it turns)
    same(json!({"search": {"tbhc_s": 1}, "mission": {"duration_s": 1800}}), 1..3, 2);
    same(json!({"search": {"tbhc_s": 2, "tbhc_clock": "since-turn"}, "boundary": {"edge_band_stop": "always"},
                "mission": {"duration_s": 3600}}), 1..3, 2);
    same(json!({"obstacles": {"escape": "on", "escape_radius_m": 3.0, "escape_after_s": 30}, "search": {"tbhc_s": 3},
                "mission": {"duration_s": 3600}}), 1..3, 2);
}

#[test]
fn the_one_pass_second_after_an_edge_stop_and_while_searching() {
    // issue #24/#25 (lane/events/turn.rs also serves an edge stop's last second and a searching
    // second): edge stops on every band entry with pocket checks on (an escape toward the
    // zone's middle, or along a rock), in still water, among rocks, and in a current that holds
    // vehicles against the lane's side and changes every 20 s (runs cut at each update)
    let stops = json!({"boundary": {"edge_band_stop": "always"}, "obstacles": {"escape": "on", "escape_radius_m": 3.0, "escape_after_s": 20},
                       "search": {"tbhc_s": 5}, "mission": {"duration_s": 2400}});
    same(stops.clone(), 1..3, 2);
    let mut among = stops.clone();
    among["obstacles"]["count"] = json!(40);
    same(among, 1..3, 2);
    let mut current = stops;
    current["current"] = json!({"longshore_mps": 0.25, "sd_mps": 0.1, "update_s": 20});
    same(current.clone(), 1..3, 2);
    // with views merged every 10 s over 20 m links (a run that goes on at an update is planned
    // after that second's exchange: what a vehicle knows only grows)
    let mut linked = current.clone();
    linked["comms"] = json!({"range_m": 20.0, "period_s": 10, "loss_p": 0.2});
    linked["targets"] = json!({"memory": "fleet"});
    same(linked, 1..3, 2);
    // the same current in a slanted polygon lane (its runs planned by Quiet::plan)
    current["lane"] = json!({"polygon_m": [[0, 0], [45.72, 8], [60, 384.048], [14, 384.048]], "zones": 1});
    same(current, 1..3, 2);
}

#[test]
fn the_lawnmower_in_polygon_lanes() {
    // issue #27: a slanted lane (its step-overs run along the edges) and a notched one (its
    // notched zones swept from both sides), with rocks and a position-fix error
    for polygon in [json!([[0, 0], [45.72, 8], [60, 384.048], [14, 384.048]]),
                    json!([[0, 0], [45.72, 0], [45.72, 384.048], [30, 384.048], [30, 200], [15, 200], [15, 384.048], [0, 384.048]])] {
        same(json!({"lane": {"polygon_m": polygon, "zones": 1}, "search": {"policy": "lawnmower"}, "obstacles": {"count": 20},
                    "navigation": {"gps": "bounded"}, "fleet": {"vehicles": 8}, "mission": {"duration_s": 3600}}), 1..3, 1);
    }
}

#[test]
fn on_recovery_reporting_to_a_limited_station() {
    // issue #25: the finds counted at recovery, of the vehicles the station reaches then (a
    // chain of lossy links), with and without failures
    for rate in [1.5, 0.0] {
        same(json!({"failures": {"rate_per_h": rate, "reporting": "on-recovery"},
                    "comms": {"range_m": 15.0, "period_s": 10, "loss_p": 0.2, "station_range_m": 80.0},
                    "fleet": {"vehicles": 15}, "mission": {"duration_s": 3600}}), 1..3, 2);
    }
}

#[test]
fn levy_walks_of_each_exponent() {
    // flights ended by reflection and by their length; uniform new headings or within +-60 deg
    same(json!({"search": {"policy": "levy", "levy_mu": 1.5, "turn_range_deg": 180}, "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"search": {"policy": "levy", "levy_mu": 2.0, "levy_min_m": 1.0, "turn_range_deg": 60},
                "fleet": {"vehicles": 10}, "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"search": {"policy": "levy", "levy_mu": 3.0}, "obstacles": {"count": 20}, "sensor": {"detection_p": 0.8},
                "mission": {"duration_s": 3600}}), 1..3, 1);
}

#[test]
fn correlated_random_walks() {
    same(json!({"search": {"policy": "crw", "turn_sd_deg": 30}, "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"search": {"policy": "crw", "turn_sd_deg": 200, "tbhc_s": 4, "tbhc_clock": "since-turn"},
                "obstacles": {"count": 20}, "fleet": {"vehicles": 50}, "mission": {"duration_s": 3600}}), 1..3, 1);
}

#[test]
fn expanding_squares() {
    same(json!({"search": {"policy": "spiral"}, "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"search": {"policy": "spiral", "track_spacing_m": 2.0}, "fleet": {"vehicles": 12}, "obstacles": {"count": 20},
                "mission": {"duration_s": 3600}}), 1..3, 1);
}

#[test]
fn strategies_in_a_longshore_current() {
    for policy in [json!({"policy": "levy", "levy_mu": 2.0, "turn_range_deg": 180}), json!({"policy": "crw"}), json!({"policy": "spiral"})] {
        same(json!({"search": policy, "current": {"longshore_mps": 0.2}, "mission": {"duration_s": 3600}}), 1..2, 2);
    }
}

#[test]
fn under_a_graded_sensor_with_clutter() {
    // the inverse-cube law (issue #26): draws only with a candidate within max_range_m, so quiet
    // runs stay exact; a short range, a long one (past the clearance map's usual 3 m cap), with
    // clutter and fleet memory, and counting in passing with uniform targets
    same(json!({"sensor": {"detection": "inverse-cube", "sweep_width_m": 1.5, "max_range_m": 2.0},
                "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"sensor": {"detection": "inverse-cube", "sweep_width_m": 3.0, "max_range_m": 6.0, "clutter_to_p": 0.3},
                "targets": {"clutter": 40, "memory": "fleet"}, "obstacles": {"count": 20}, "mission": {"duration_s": 5400}}), 1..3, 2);
    same(json!({"lane": {"zones": 1}, "fleet": {"start": "uniform", "vehicles": 10},
                "sensor": {"detection": "inverse-cube", "sweep_width_m": 2.0, "on_detection": "count", "pcc": 0.7},
                "targets": {"layout": "uniform", "count": 100, "clutter": 30}, "mission": {"duration_s": 3600}}), 1..3, 2);
    // circumnavigating vehicles sense by the law too (a draw, not the circle)
    same(json!({"sensor": {"detection": "inverse-cube", "sweep_width_m": 2.0, "max_range_m": 3.0},
                "obstacles": {"count": 50, "mapping_target_stop": "in-range"}, "mission": {"duration_s": 5400}}), 1..3, 2);
    // a tabulated lateral range curve (lane/sensor/table.rs)
    same(json!({"sensor": {"detection": "table", "lateral_range_m": [[0.0, 0.9], [0.6, 0.7], [1.5, 0.2], [2.5, 0.0]]},
                "targets": {"memory": "vehicle"}, "mission": {"duration_s": 5400}}), 1..3, 2);
}

#[test]
fn navigation_error_in_open_water_one_pass() {
    // issue #24: with compass noise every second is a full one, served in one pass in open water
    // (events/dynamic.rs) where Plain goes through the mode machine: a Gauss-Markov fix and compass
    // noise with a bias; with detection misses, edge stops, pocket checks and a short TBHC; with
    // failures (wrecks end the one-pass second); and plans it leaves to the mode machine
    let nav = json!({"gps": "gauss-markov", "gps_sigma_m": 1, "compass_noise_deg": 2, "compass_bias_deg": 1});
    same(json!({"navigation": nav, "mission": {"duration_s": 3600}}), 1..4, 2);
    same(json!({"navigation": nav, "sensor": {"detection_p": 0.7}, "boundary": {"edge_band_stop": "always"},
                "obstacles": {"escape": "on", "escape_radius_m": 3.0, "escape_after_s": 30}, "search": {"tbhc_s": 3},
                "fleet": {"vehicles": 30}, "mission": {"duration_s": 3600}}), 1..3, 2);
    same(json!({"navigation": {"compass_noise_deg": 5, "compass_tau_s": 10}, "failures": {"rate_per_h": 1.5},
                "mission": {"duration_s": 3600}}), 1..3, 2);
    for policy in ["lawnmower", "levy"] {
        same(json!({"navigation": nav, "search": {"policy": policy}, "mission": {"duration_s": 2400}}), 1..3, 1);
    }
    // tracked and steered vehicles (every second full, the same one pass; edge stops, a short
    // TBHC, failures, the move out of the lane left to the mode machine), exact and with noise
    for model in ["tracked", "steered"] {
        same(json!({"kinematics": {"model": model}, "boundary": {"edge_band_stop": "always"}, "search": {"tbhc_s": 4},
                    "fleet": {"vehicles": 30}, "mission": {"duration_s": 3600}}), 1..3, 2);
        same(json!({"kinematics": {"model": model}, "navigation": nav, "failures": {"rate_per_h": 1.5},
                    "mission": {"duration_s": 2400}}), 1..3, 1);
        // moves computed ahead in lanes (lane/events/ahead.rs): a compass bias (an error that
        // holds), and a high gain and long legs (headings that settle within a move)
        same(json!({"kinematics": {"model": model, "heading_gain_per_s": 8}, "navigation": {"compass_bias_deg": 3},
                    "search": {"tbhc_s": 30}, "mission": {"duration_s": 2400}}), 1..3, 1);
    }
}

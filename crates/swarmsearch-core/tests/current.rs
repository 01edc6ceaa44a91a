//! Currents (issue #25, lane/motion/current.rs) through whole replications: still water at its
//! limits, vehicles swept out of the lane, every key validated.

use serde_json::json;
use std::path::Path;
use swarmsearch_core::lane::replication::Stepping;
use swarmsearch_core::lane::vehicle::Mode;
use swarmsearch_core::{Model, Scenario};

fn scenario(v: serde_json::Value) -> Scenario {
    Scenario::from_value(&v, Path::new(".")).expect("valid scenario")
}

fn reps(v: serde_json::Value, seed: u64, n: u64) -> Vec<String> {
    let m = Model::new(scenario(v));
    (0..n).map(|r| format!("{:?}", m.replicate(seed, r))).collect()
}

#[test]
fn still_water_stated_explicitly_gives_the_defaults_bits() {
    let base = json!({"mission": {"duration_s": 3600}, "obstacles": {"count": 10}});
    let want = reps(base.clone(), 7, 3);
    for current in [
        json!({"longshore_mps": 0.0}),
        json!({"longshore_mps": 0.0, "cross_shore_mps": 0.0, "sd_mps": 0.0, "rips": 0, "coupling": 1.0, "update_s": 60}),
        // the limit coupling = 0: the water moves no vehicle
        json!({"longshore_mps": 0.5, "sd_mps": 0.2, "rips": 2, "coupling": 0.0}),
        // rips of no speed
        json!({"rips": 3, "rip_speed_mps": 0.0}),
    ] {
        let mut v = base.clone();
        v["current"] = current.clone();
        assert_eq!(reps(v, 7, 3), want, "current {current}");
    }
    // and a resolved still-water scenario has no [current] section
    assert!(scenario(json!({"current": {"longshore_mps": 0.0}})).to_json_value().get("current").is_none());
    assert!(scenario(json!({"current": {"longshore_mps": 0.1}})).to_json_value().get("current").is_some());
}

#[test]
fn the_three_sections_stated_at_their_defaults_give_the_defaults_bits() {
    // issue #25's first done-means: still water, no failures and unlimited communication stated
    // together (with rocks and the fleet's memory, so the shared map and board are in play)
    let base = json!({"mission": {"duration_s": 3600}, "obstacles": {"count": 10}, "targets": {"memory": "fleet"}});
    let mut stated = base.clone();
    stated["current"] = json!({"longshore_mps": 0.0});
    stated["failures"] = json!({"rate_per_h": 0.0});
    stated["comms"] = json!({"range_m": "unlimited"});
    assert_eq!(reps(stated, 11, 3), reps(base, 11, 3));
}

#[test]
fn a_current_changes_the_results_and_its_own_stream_keeps_the_rocks() {
    let still = Model::new(scenario(json!({"mission": {"duration_s": 1800}, "obstacles": {"count": 10}})));
    let water = Model::new(scenario(json!({"mission": {"duration_s": 1800}, "obstacles": {"count": 10},
                                            "current": {"longshore_mps": 0.1, "sd_mps": 0.05}})));
    let (a, b) = (still.replicate(3, 0), water.replicate(3, 0));
    assert_ne!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(a.rocks, b.rocks);
    assert_eq!(a.swept_out, None);
    assert_eq!(b.swept_out, Some(0), "0.1 m/s is beaten by a 0.61 m/s vehicle");
}

#[test]
fn a_longshore_current_faster_than_the_vehicles_sweeps_them_out() {
    // 0.8 m/s against 0.3 m/s search and 0.6 m/s transit: vehicles are carried out of the lane
    let m = Model::new(scenario(json!({"mission": {"duration_s": 3600}, "current": {"longshore_mps": 0.8}})));
    let swept: u32 = (0..4).map(|r| m.replicate(1, r).swept_out.expect("a current")).sum();
    assert!(swept > 0, "none swept out");
    // and a swept-out vehicle searches no more: it ends outside the lane
    let mut out = 0;
    m.replicate_with(1, 0, |t, fleet, _| {
        if t == 3600 {
            for v in fleet.iter().filter(|v| v.mode == Mode::SweptOut) {
                assert!(v.pose.x > 45.72 || v.pose.x < 0.0 || v.pose.y < 0.0 || v.pose.y > 384.048, "inside: {:?}", v.pose);
                out += 1;
            }
        }
    });
    assert!(out > 0);
    // a current the vehicles beat sweeps none out, though it pushes them against the lane's side
    let weak = Model::new(scenario(json!({"mission": {"duration_s": 3600}, "current": {"longshore_mps": 0.25}})));
    assert!((0..4).all(|r| weak.replicate(1, r).swept_out == Some(0)));
}

#[test]
fn a_longshore_current_drifts_searching_vehicles_downstream() {
    // the fleet's mean x at the end is further down a +x current than in still water
    let mean_x = |current: serde_json::Value| {
        let m = Model::new(scenario(json!({"mission": {"duration_s": 1800}, "targets": {"count": 0}, "current": current})));
        let mut sum = 0.0;
        let mut n = 0.0;
        for r in 0..4 {
            m.replicate_with(2, r, |t, fleet, _| {
                if t == 1800 {
                    sum += fleet.iter().map(|v| v.pose.x).sum::<f64>();
                    n += fleet.len() as f64;
                }
            });
        }
        sum / n
    };
    let (still, drift) = (mean_x(json!({})), mean_x(json!({"longshore_mps": 0.2})));
    assert!(drift > still + 5.0, "still {still}, drift {drift}");
}

#[test]
fn rips_and_a_band_run_on_the_plain_loop_alike() {
    // a field that is not uniform: every second is a full one; the event engine gives Plain's bits
    let v = json!({"mission": {"duration_s": 2400}, "obstacles": {"count": 10},
                   "current": {"rips": 2, "rip_speed_mps": 0.4, "rip_width_m": 10, "band_m": [0, 200], "longshore_mps": 0.05}});
    let sc = scenario(v);
    let mut ev = Model::new(sc.clone());
    ev.stepping = Stepping::Events;
    let mut plain = Model::new(sc);
    plain.stepping = Stepping::Plain;
    assert!(ev.needs_plain());
    for r in 0..2 {
        assert_eq!(format!("{:?}", ev.replicate(5, r)), format!("{:?}", plain.replicate(5, r)));
    }
}

#[test]
fn every_key_is_validated() {
    let bad = json!({"current": {
        "longshore_mps": 11.0, "cross_shore_mps": f64::NAN.to_string(), "band_m": [10.0, 5.0], "sd_mps": -1.0,
        "tau_s": 0.0, "update_s": 0, "rips": 1001, "rip_speed_mps": 20.0, "rip_width_m": 0.0, "coupling": 1.5, "speed": 1
    }});
    let e = Scenario::from_value(&bad, Path::new(".")).expect_err("invalid");
    let paths: Vec<&str> = e.problems.iter().map(|p| p.path.as_str()).collect();
    for p in ["current.longshore_mps", "current.cross_shore_mps", "current.band_m", "current.sd_mps", "current.tau_s", "current.update_s",
              "current.rips", "current.rip_speed_mps", "current.rip_width_m", "current.coupling", "current.speed"] {
        assert!(paths.contains(&p), "{p} missing from {paths:?}");
    }
    // the band lies within the lane; the fluctuation's windows are bounded
    let e = Scenario::from_value(&json!({"current": {"band_m": [0, 400]}}), Path::new(".")).expect_err("beyond the lane");
    assert_eq!(e.problems[0].path, "current.band_m");
    let e = Scenario::from_value(&json!({"mission": {"duration_s": 2_000_000}, "current": {"sd_mps": 0.1, "update_s": 1}}), Path::new(".")).expect_err("windows");
    assert_eq!(e.problems[0].path, "current.update_s");
    // lengths take their units
    let sc = scenario(json!({"current": {"band_ft": [0, 300], "rip_width_ft": 50, "longshore_mps": 0.1}}));
    assert!((sc.current.band_m.unwrap()[1] - 91.44).abs() < 1e-9 && (sc.current.rip_width_m - 15.24).abs() < 1e-9);
}

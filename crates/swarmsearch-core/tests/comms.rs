//! Communication limits (issue #25 [comms], lane/comms): their exact limits against today's
//! settings, bit for bit (the shared board, own maps and own target memory), the station, and
//! the section's validation (the event engine against the plain loop: tests/stepping.rs).

use serde_json::{json, Value};
use std::path::Path;
use swarmsearch_core::Scenario;
mod common;
use common::{model, problems, runs, with};

fn rocks_and_memory() -> Value {
    json!({"obstacles": {"count": 50}, "targets": {"memory": "fleet"}, "fleet": {"vehicles": 12},
           "sensor": {"target_radius_m": 1.2}, "mission": {"duration_s": 7200}})
}

#[test]
fn unlimited_stated_is_the_default() {
    let base = rocks_and_memory();
    let stated = with(&base, json!({"comms": {"range_m": "unlimited", "station_range_m": "unlimited", "period_s": 0, "loss_p": 0.0}}));
    assert_eq!(runs(&base, 5, 3), runs(&stated, 5, 3));
    // nor is the default section written to the resolved scenario
    let sc = Scenario::from_value(&stated, Path::new(".")).unwrap();
    assert!(sc.to_json_value().get("comms").is_none());
    assert!(model(&stated).rules.comms.is_none());
}

#[test]
fn range_zero_is_own_maps_and_own_memory() {
    // no vehicle hears another: each keeps its own map and its own TO calls, exactly
    let shared = rocks_and_memory();
    let own = with(&shared, json!({"obstacles": {"shared_map": false}, "targets": {"memory": "vehicle"}}));
    let zero = with(&shared, json!({"comms": {"range_m": 0.0}}));
    let (a, b) = (runs(&zero, 7, 4), runs(&own, 7, 4));
    assert_eq!(a, b);
    // ... and differs from the shared board (the limit is not vacuous)
    assert_ne!(a, runs(&shared, 7, 4));
    // every exchange lost is the same as no link
    let lost = with(&shared, json!({"comms": {"range_m": 30.0, "loss_p": 1.0}}));
    assert_eq!(runs(&lost, 7, 4), b);
}

#[test]
fn range_beyond_the_diagonal_is_the_shared_board() {
    // the lane is 45.72 m by 384.048 m: a 400 m range links every pair, every second
    let shared = rocks_and_memory();
    let wide = with(&shared, json!({"comms": {"range_m": 400.0}}));
    assert_eq!(runs(&wide, 9, 4), runs(&shared, 9, 4));
    // a station that hears the whole lane credits every call at once, as the board does
    let station = with(&shared, json!({"comms": {"station_range_m": 400.0}}));
    assert_eq!(runs(&station, 9, 4), runs(&shared, 9, 4));
    // wall-followed rocks share their claims the same way
    let wall = with(&shared, json!({"obstacles": {"mapping": "wall-follow"}}));
    assert_eq!(runs(&with(&wall, json!({"comms": {"range_m": 400.0}})), 3, 2), runs(&wall, 3, 2));
}

#[test]
fn a_short_range_maps_rocks_again() {
    // rocks mapped more than once (each vehicle its own circumnavigation) at 5 m, not at 400 m
    let base = rocks_and_memory();
    let total = |v: &Value| -> (u64, u64) {
        let m = model(v);
        (0..6).map(|r| m.replicate(21, r)).fold((0, 0), |(c, k), s| (c + s.circumnavigations as u64, k + s.mapped as u64))
    };
    let (near, wide) = (total(&with(&base, json!({"comms": {"range_m": 5.0}}))), total(&with(&base, json!({"comms": {"range_m": 400.0}}))));
    let extra = |(c, k): (u64, u64)| c as f64 / k.max(1) as f64;
    assert!(extra(near) > extra(wide), "circumnavigations per rock mapped: 5 m {near:?}, 400 m {wide:?}");
}

#[test]
fn the_station_hears_only_what_reaches_it() {
    let base = json!({"fleet": {"vehicles": 10}, "mission": {"duration_s": 5400}});
    // a deaf station (range 0): nothing identified, though vehicles called threats TO
    let deaf = model(&with(&base, json!({"comms": {"range_m": 10.0, "station_range_m": 0.0}})));
    let mut onboard = 0;
    for r in 0..3 {
        let s = deaf.replicate(4, r);
        assert_eq!(s.identified, 0);
        assert!(s.curve.iter().all(|&c| c == 0));
        assert!(s.board.identified.iter().all(|&i| !i));
        onboard += s.identified_onboard.unwrap();
    }
    assert!(onboard > 0);
    // a station at the seaward corners hearing 60 m: fewer identified than called, never more
    let near = model(&with(&base, json!({"comms": {"range_m": 10.0, "station_range_m": 60.0}})));
    let (mut heard, mut called) = (0, 0);
    for r in 0..3 {
        let s = near.replicate(4, r);
        assert!(s.identified <= s.identified_onboard.unwrap());
        heard += s.identified;
        called += s.identified_onboard.unwrap();
    }
    assert!(heard > 0 && heard < called, "heard {heard}, called {called}");
    // the on-board count is the board's own: the same calls as an unlimited station's run
    let free = model(&with(&base, json!({"comms": {"range_m": 10.0}})));
    for r in 0..3 {
        let s = free.replicate(4, r);
        assert_eq!(s.identified_onboard, Some(s.identified));
    }
}

#[test]
fn every_key_is_validated() {
    let p = problems(json!({"comms": {"range_m": -1.0, "period_s": 1.5, "loss_p": 1.5, "station_m": [1.0],
                                      "station_range_m": "far", "colour": 1}}));
    let paths: Vec<&str> = p.iter().map(|(a, _)| a.as_str()).collect();
    assert_eq!(paths, ["comms.range_m", "comms.period_s", "comms.loss_p", "comms.station_m", "comms.station_range_m", "comms.colour"], "{p:?}");
    assert!(p[4].1.contains("unlimited"), "{p:?}");
    assert_eq!(problems(json!({"comms": {"range_m": f64::NAN}})).len(), 1);
    assert_eq!(problems(json!({"comms": {"range_m": 2e7}})).len(), 1);
    assert_eq!(problems(json!({"comms": {"station_m": [0.0, 2e7]}})).len(), 1);
    // units as elsewhere; one key per length
    let sc = Scenario::from_value(&json!({"comms": {"range_ft": 100.0}}), Path::new(".")).unwrap();
    assert!((sc.comms.range_m - 30.48).abs() < 1e-9);
    assert_eq!(problems(json!({"comms": {"range_ft": 100.0, "range_m": 30.0}})).len(), 1);
    assert_eq!(problems(json!({"comms": {"range_ft": "unlimited", "range_m": 30.0}})).len(), 1);
    // a limited section is written back, an unlimited range as the word
    let sc = Scenario::from_value(&json!({"comms": {"range_m": 25.0}}), Path::new(".")).unwrap();
    assert_eq!(sc.to_json_value()["comms"]["station_range_m"], json!("unlimited"));
    let again = Scenario::from_value(&sc.to_json_value(), Path::new(".")).unwrap();
    assert_eq!(again.comms, sc.comms);
}

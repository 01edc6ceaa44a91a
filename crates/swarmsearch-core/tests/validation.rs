//! Bad scenarios: every problem is reported at once, with its path, value and what is allowed.

use serde_json::json;
use std::path::Path;
use swarmsearch_core::Scenario;
mod common;
use common::problems;

#[test]
fn every_problem_at_once() {
    let p = problems(json!({
        "fleet": {"vehicles": 0, "search_speed_mps": -1.0, "colour": "red"},
        "sensor": {"pcc": 1.5, "target_radius_m": "two feet"},
        "lane": {"zones": 0},
        "mission": {"duration_s": 3.5, "end_when_all_identified": "yes"},
        "search": {"tbhc_clock": "sometimes"},
        "bogus": {}
    }));
    let paths: Vec<&str> = p.iter().map(|(a, _)| a.as_str()).collect();
    for expect in [
        "fleet.vehicles",
        "fleet.search_speed_mps",
        "fleet.colour",
        "sensor.pcc",
        "sensor.target_radius_m",
        "lane.zones",
        "mission.duration_s",
        "mission.end_when_all_identified",
        "search.tbhc_clock",
        "bogus",
    ] {
        assert!(paths.contains(&expect), "{expect} missing from {paths:?}");
    }
    assert_eq!(paths.len(), 10, "{p:?}");
    let pcc = p.iter().find(|(a, _)| a == "sensor.pcc").unwrap();
    assert_eq!(pcc.1, "a number in [0, 1]");
}

#[test]
fn units_by_field_name() {
    let sc = Scenario::from_value(&json!({"sensor": {"target_radius_ft": 4.0}, "lane": {"width_yd": 50}}), Path::new(".")).unwrap();
    assert!((sc.sensor.target_radius_m - 1.2192).abs() < 1e-12);
    assert!((sc.lane.width_m - 45.72).abs() < 1e-12);
    let p = problems(json!({"sensor": {"target_radius_ft": 4.0, "target_radius_m": 1.0}}));
    assert_eq!(p.len(), 1);
    let sc = Scenario::from_value(&json!({"obstacles": {"diameter_range_ft": [2.0, 4.0]}}), Path::new(".")).unwrap();
    assert!((sc.obstacles.diameter_range_m[0] - 0.6096).abs() < 1e-12 && (sc.obstacles.diameter_range_m[1] - 1.2192).abs() < 1e-12);
    let p = problems(json!({"obstacles": {"diameter_range_ft": [2.0, 4.0], "diameter_range_m": [1.0, 2.0]}}));
    assert_eq!(p.len(), 1, "{p:?}");
    let p = problems(json!({"obstacles": {"diameter_range_ft": [4.0, 2.0]}}));
    assert_eq!(p[0].0, "obstacles.diameter_range_ft");
}

#[test]
fn targets_outside_the_lane_and_bad_csv_rows() {
    let dir = std::env::temp_dir().join(format!("swarmsearch-validation-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("t.csv"), "x_m,y_m,kind\n10,10,threat\n50,10,threat\n10,abc,threat\n").unwrap();
    let p = Scenario::from_value(&json!({"targets": {"layout": "file", "file": "t.csv"}}), &dir).unwrap_err().problems;
    let paths: Vec<&str> = p.iter().map(|x| x.path.as_str()).collect();
    assert_eq!(paths, vec!["targets.file:4", "targets.file:3"], "the bad row, then the target outside the lane");
    std::fs::write(dir.join("t.csv"), "x_m,y_m,kind\n10,10,threat\n50,10,threat\n").unwrap();
    let p = Scenario::from_value(&json!({"targets": {"layout": "file", "file": "t.csv"}}), &dir).unwrap_err().problems;
    assert_eq!(p[0].path, "targets.file:3");
    assert!(p[0].allowed.contains("inside the lane"));
    let p = Scenario::from_value(&json!({"targets": {"layout": "file", "file": "missing.csv"}}), &dir).unwrap_err().problems;
    assert_eq!(p[0].path, "targets.file");
}

#[test]
fn resolved_scenario_round_trips() {
    let sc = Scenario::thesis_default();
    let text = sc.to_toml_string();
    let again = Scenario::from_toml_str(&text, Path::new(".")).unwrap();
    assert_eq!(again.to_json_value(), sc.to_json_value());
    assert_eq!(again.target_list, sc.target_list);
}

#[test]
fn a_pair_with_a_non_number_is_a_problem_not_dropped() {
    // ["a", 2, 3] once read as [2, 3], and [true, "q", 1, 2] as [1, 2]
    let p = problems(json!({
        "search": {"dispersal_heading_deg": ["a", 2, 3]},
        "obstacles": {"diameter_range_m": [true, "q", 1, 2]}
    }));
    let paths: Vec<&str> = p.iter().map(|(a, _)| a.as_str()).collect();
    assert!(paths.contains(&"search.dispersal_heading_deg"), "{p:?}");
    assert!(paths.contains(&"obstacles.diameter_range_m"), "{p:?}");
    assert!(problems(json!({"search": {"dispersal_heading_deg": [10, 80]}})).is_empty());
}

#[test]
fn a_resolved_scenario_reads_back_to_the_same_bits() {
    // issue #27: serde_json's default float parser read "0.9144000000000001" (3 ft, the default
    // operational diameter as resolved) as 0.9144; with float_roundtrip every number written by
    // to_json_value reads back exactly, so resolving a resolved scenario changes nothing
    let sc = Scenario::from_json_str("{\"obstacles\": {\"count\": 5}}", Path::new(".")).unwrap();
    assert_eq!(sc.obstacles.operational_diameter_m, 3.0 * 0.3048);
    let text = sc.to_json_value().to_string();
    assert!(text.contains("0.9144000000000001"));
    let again = Scenario::from_json_str(&text, Path::new(".")).unwrap();
    assert_eq!(again.obstacles.operational_diameter_m.to_bits(), sc.obstacles.operational_diameter_m.to_bits());
    assert_eq!(again.to_json_value(), sc.to_json_value());
}

//! Issue #18: bounds and up-front memory limits. Each case is refused with a problem at its
//! path; the default, the bundled scenario and a big-but-legal lane still validate.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use swarmsearch_core::lane::spec::limits::{memory_need, ring_points, MEMORY_BUDGET, VEHICLE_BYTES};
use swarmsearch_core::Scenario;

fn problems_in(v: Value, dir: &Path) -> Vec<(String, String, String)> {
    match Scenario::from_value(&v, dir) {
        Ok(_) => Vec::new(),
        Err(e) => e.problems.into_iter().map(|p| (p.path, p.value, p.allowed)).collect(),
    }
}

fn problems(v: Value) -> Vec<(String, String, String)> {
    problems_in(v, Path::new("."))
}

fn paths(p: &[(String, String, String)]) -> Vec<&str> {
    p.iter().map(|(a, _, _)| a.as_str()).collect()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("swarmsearch-limits-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn defaults_and_the_bundled_scenario_validate() {
    let sc = Scenario::thesis_default();
    assert!(memory_need(&sc) < 1e8, "{}", memory_need(&sc));
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../python/swarmsearch/scenarios/surf-zone-thesis.toml");
    let text = std::fs::read_to_string(&root).unwrap();
    Scenario::from_toml_str(&text, root.parent().unwrap()).expect("bundled scenario is valid");
}

#[test]
fn csv_targets_with_an_unknown_column_or_no_rows_are_refused() {
    let d = tmp("targets");
    std::fs::write(d.join("kind.csv"), "x_m,y_m,kïnd\n10,10,non-threat\n").unwrap();
    std::fs::write(d.join("extra.csv"), "x_m,y_m,kind,depth_m\n10,10,threat,3\n").unwrap();
    std::fs::write(d.join("empty.csv"), "x_m,y_m,kind\n").unwrap();
    std::fs::write(d.join("ok.csv"), "x_m,y_m,kind\n10,10,threat\n").unwrap();
    for (f, col) in [("kind.csv", "kïnd"), ("extra.csv", "depth_m")] {
        let p = problems_in(json!({"targets": {"layout": "file", "file": f}}), &d);
        assert_eq!(paths(&p), vec!["targets.file:1"], "{f}: {p:?}");
        assert!(p[0].1.contains(col), "{p:?}");
    }
    let p = problems_in(json!({"targets": {"layout": "file", "file": "empty.csv"}}), &d);
    assert_eq!(paths(&p), vec!["targets.file"], "{p:?}");
    assert!(problems_in(json!({"targets": {"layout": "file", "file": "ok.csv"}}), &d).is_empty());
}

#[test]
fn a_targets_file_with_another_layout_is_refused() {
    let d = tmp("layout");
    std::fs::write(d.join("ok.csv"), "x_m,y_m,kind\n10,10,threat\n").unwrap();
    for layout in [None, Some("bands"), Some("uniform")] {
        let mut t = json!({"file": "ok.csv"});
        if let Some(l) = layout {
            t["layout"] = json!(l);
        }
        let p = problems_in(json!({"targets": t}), &d);
        assert_eq!(paths(&p), vec!["targets.file"], "{layout:?}: {p:?}");
        assert!(p[0].2.contains("targets.layout = ") && p[0].2.contains("\"file\""), "{p:?}");
    }
    let p = problems_in(json!({"obstacles": {"file": "ok.csv"}}), &d);
    assert_eq!(paths(&p), vec!["obstacles.file"], "{p:?}");
}

#[test]
fn obstacle_csv_unknown_columns_no_rows_and_absurd_diameters_are_refused() {
    let d = tmp("rocks");
    std::fs::write(d.join("col.csv"), "x_m,y_m,diametre_m\n10,10,1\n").unwrap();
    std::fs::write(d.join("empty.csv"), "x_m,y_m,diameter_m\n").unwrap();
    std::fs::write(d.join("huge.csv"), "x_m,y_m,diameter_m\n10,10,1e9\n20,20,1e300\n30,30,1\n").unwrap();
    std::fs::write(d.join("ok.csv"), "x_m,y_m,diameter_m\n10,10,1.5\n").unwrap();
    let file = |f: &str| json!({"obstacles": {"layout": "file", "file": f}});
    let p = problems_in(file("col.csv"), &d);
    assert_eq!(paths(&p), vec!["obstacles.file:1"], "{p:?}");
    assert!(p[0].1.contains("diametre_m"));
    assert_eq!(paths(&problems_in(file("empty.csv"), &d)), vec!["obstacles.file"]);
    let p = problems_in(file("huge.csv"), &d);
    assert_eq!(paths(&p), vec!["obstacles[0].diameter_m", "obstacles[1].diameter_m"], "{p:?}");
    assert!(problems_in(file("ok.csv"), &d).is_empty());
    let p = problems(json!({"obstacles": {"count": 3, "diameter_range_m": [1.0, 1e4]}}));
    assert_eq!(paths(&p), vec!["obstacles.diameter_range_m"], "{p:?}");
}

#[test]
fn sensor_and_avoidance_lengths_are_bounded_by_the_lane() {
    // the default lane: 45.72 m wide, zones 76.8 m long
    for (sec, key) in [("sensor", "target_radius_m"), ("sensor", "obstacle_radius_m"), ("avoidance", "vehicle_distance_m")] {
        let p = problems(json!({sec: {key: 50.0}}));
        assert_eq!(paths(&p), vec![format!("{sec}.{key}").as_str()], "{p:?}");
        assert!(problems(json!({sec: {key: 45.0}})).is_empty());
        // a narrow zone bounds it too
        let p = problems(json!({sec: {key: 10.0}, "lane": {"zones": 50}}));
        assert_eq!(paths(&p), vec![format!("{sec}.{key}").as_str()], "{p:?}");
    }
}

#[test]
fn a_huge_lane_is_refused_before_it_is_allocated() {
    let p = problems(json!({"lane": {"width_m": 100000.0, "length_m": 100000.0}}));
    assert_eq!(paths(&p), vec!["lane.width_m"], "{p:?}");
    assert!(p[0].1.contains("lane.width_m × lane.length_m") && p[0].1.contains("GB"), "{p:?}");
    assert!(p[0].2.contains("2 GiB"), "{p:?}");
    // 10 km x 10 km: 4e8 cells of 0.5 m, about 4.8 GB
    assert_eq!(paths(&problems(json!({"lane": {"width_m": 10000.0, "length_m": 10000.0}}))), vec!["lane.width_m"]);
}

#[test]
fn a_big_but_legal_lane_validates() {
    // 2 km x 2 km: 1.6e7 cells, about 200 MB of grids
    let sc = Scenario::from_value(&json!({"lane": {"width_m": 2000.0, "length_m": 2000.0}}), Path::new(".")).expect("legal");
    let need = memory_need(&sc);
    assert!(need > 1.9e8 && need < MEMORY_BUDGET as f64, "{need}");
    // and with rocks: another 1 m grid, still legal
    let sc = Scenario::from_value(&json!({"lane": {"width_m": 2000.0, "length_m": 2000.0}, "obstacles": {"count": 100}}), Path::new(".")).expect("legal");
    assert!(memory_need(&sc) > need + 4.8e7);
}

#[test]
fn per_vehicle_target_memories_are_refused_when_too_big() {
    let v = json!({"targets": {"layout": "uniform", "count": 1_000_000, "memory": "vehicle"}, "fleet": {"vehicles": 100_000}});
    let p = problems(v);
    assert_eq!(paths(&p), vec!["targets.memory"], "{p:?}");
    assert!(p[0].1.contains("fleet.vehicles × targets"), "{p:?}");
    // the same without per-vehicle memories is legal
    assert!(problems(json!({"targets": {"layout": "uniform", "count": 1_000_000}, "fleet": {"vehicles": 100_000}})).is_empty());
}

#[test]
fn many_huge_rocks_are_refused() {
    let v = json!({"lane": {"width_m": 20000.0, "length_m": 20000.0, "zones": 1},
                   "obstacles": {"count": 100_000, "diameter_range_m": [9000.0, 10000.0]}});
    let p = problems(v);
    assert!(paths(&p).contains(&"obstacles.count"), "{p:?}");
    // a few small rocks on a small lane are fine
    assert!(problems(json!({"obstacles": {"count": 100_000}})).is_empty());
}

#[test]
fn the_estimate_follows_the_runtime() {
    for d in [0.0, 0.3, 1.0, 3.05, 10.0, 123.4] {
        assert_eq!(ring_points(d) as usize, swarmsearch_core::lane::obstacles::ring_points(d));
    }
    assert!((std::mem::size_of::<swarmsearch_core::lane::vehicle::Vehicle>() as u64) * 2 <= VEHICLE_BYTES);
}

#[test]
fn a_tiny_sensor_at_a_high_speed_is_refused_for_its_sub_steps() {
    // sub-steps = floor(speed / radius) + 1: 1000 at 99.9 m/s and a 0.1 m sensor, 1001 at 100 m/s
    assert!(problems(json!({"fleet": {"search_speed_mps": 99.9}, "sensor": {"target_radius_m": 0.1}})).is_empty());
    let p = problems(json!({"fleet": {"search_speed_mps": 100.0}, "sensor": {"target_radius_m": 0.1}}));
    assert_eq!(paths(&p), vec!["fleet.search_speed_mps"], "{p:?}");
    assert!(p[0].1.contains("1001 sub-steps") && p[0].2.contains("1000 x the sensor radius"), "{p:?}");
}

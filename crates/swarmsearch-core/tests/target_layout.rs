//! The target layout family (issue #29): `targets.band_centres_m`, `band_counts` and `stagger`
//! give any banded layout, and each reduces exactly to `targets.bands` at its default.

use serde_json::{json, Value};
use std::path::Path;
use swarmsearch_core::lane::spec::targets::Target;
use swarmsearch_core::Scenario;
mod common;
use common::problems;

fn targets(v: Value) -> Vec<Target> {
    Scenario::from_value(&v, Path::new(".")).unwrap().target_list
}

#[test]
fn even_centres_counts_and_full_stagger_written_out_are_the_default_bit_for_bit() {
    let length = 384.048;
    for (n, counts) in [(3u32, vec![19u32, 19, 19]), (5, vec![11, 11, 11, 12, 12])] {
        // the even centres, written in shortest round-trip form as a user would copy them
        let centres: Vec<Value> = (0..n).map(|b| format!("{:?}", (b as f64 + 0.5) * length / n as f64).parse::<f64>().unwrap()).map(Value::from).collect();
        let stated = targets(json!({"targets": {"band_centres_m": centres, "band_counts": counts, "stagger": 1.0}}));
        let default = targets(json!({"targets": {"bands": n}}));
        assert_eq!(stated, default, "{n} bands");
        assert_eq!(default.len(), 57);
    }
}

#[test]
fn centres_and_counts_place_the_bands_where_they_say() {
    // make_targets.py --bands 3: 19 at the centres of zones 0, 2 and 4
    let t = targets(json!({"targets": {"band_centres_m": [38.4048, 192.024, 345.6432], "band_counts": [19, 19, 19]}}));
    assert_eq!(t.len(), 57);
    for (b, yc) in [38.4048, 192.024, 345.6432].iter().enumerate() {
        let band = &t[19 * b..19 * (b + 1)];
        let mean = band.iter().map(|p| p.y).sum::<f64>() / 19.0;
        // rows 7, 6, 6 at yc - 3 yd, yc, yc + 3 yd
        assert!((mean - (yc + (6.0 - 7.0) / 19.0 * 2.7432)).abs() < 1e-9, "band {b}: {mean}");
    }
    // counts not given: the even split of `count` over the given centres (remainder beachward)
    let t = targets(json!({"targets": {"band_centres_m": [60.0, 200.0, 300.0, 350.0]}}));
    let per: Vec<usize> = [60.0, 200.0, 300.0, 350.0].iter().map(|yc| t.iter().filter(|p| (p.y - yc).abs() < 3.0).count()).collect();
    assert_eq!(per, vec![14, 14, 14, 15]);
    // counts alone set the band count and the total
    let t = targets(json!({"targets": {"band_counts": [10, 20, 30, 40]}}));
    assert_eq!(t.len(), 100);
    // yards accepted like every length
    let yd = targets(json!({"targets": {"band_centres_yd": [42, 210, 378]}}));
    assert!((yd[0].y - (42.0 * 0.9144 - 2.7432)).abs() < 1e-9);
}

#[test]
fn stagger_zero_lines_the_rows_up_in_columns() {
    let t = targets(json!({"targets": {"bands": 3, "stagger": 0.0}}));
    let band: Vec<&Target> = t.iter().take(19).collect();
    // every row's targets sit at the x's of row 0
    let row0: Vec<f64> = band.iter().step_by(3).map(|p| p.x).collect();
    for p in &band {
        assert!(row0.iter().any(|x| (x - p.x).abs() < 1e-9), "{} not in a column", p.x);
    }
    let half = targets(json!({"targets": {"bands": 3, "stagger": 0.5}}));
    let full = targets(json!({"targets": {"bands": 3}}));
    let spacing = 45.72 / 19.0;
    // row 1 moves back half a spacing, row 2 a whole one
    assert!((full[1].x - half[1].x - 0.5 * spacing).abs() < 1e-9);
    assert!((full[2].x - half[2].x - spacing).abs() < 1e-9);
}

#[test]
fn bad_layouts_are_refused_naming_the_key() {
    let p = problems(json!({"targets": {"bands": 3, "band_centres_m": [100.0, 200.0]}}));
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].0, "targets.band_centres_m");
    let p = problems(json!({"targets": {"band_centres_m": [100.0, 200.0], "band_counts": [10, 20, 27]}}));
    assert!(p.iter().any(|(k, _)| k == "targets.band_centres_m" || k == "targets.band_counts"), "{p:?}");
    let p = problems(json!({"targets": {"count": 57, "band_counts": [10, 20]}}));
    assert_eq!(p[0].0, "targets.band_counts");
    assert!(p[0].1.contains("add up to targets.count (57"), "{p:?}");
    // a band whose outer row leaves the lane
    let p = problems(json!({"targets": {"band_centres_m": [1.0, 200.0, 300.0]}}));
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].0, "targets.band_centres_m");
    for bad in [json!({"stagger": 1.5}), json!({"stagger": "x"}), json!({"band_counts": [1.5, 2]}), json!({"band_centres_m": []}), json!({"band_centres_m": [10, "a"]})] {
        let key = bad.as_object().unwrap().keys().next().unwrap().clone();
        let p = problems(json!({ "targets": bad }));
        assert_eq!(p.len(), 1, "{key}: {p:?}");
        assert_eq!(p[0].0, format!("targets.{key}"));
    }
}

#[test]
fn the_default_scenario_does_not_write_the_new_keys() {
    let text = Scenario::thesis_default().to_toml_string();
    for key in ["band_centres_m", "band_counts", "stagger"] {
        assert!(!text.contains(key), "{key} in the resolved default");
    }
    // and a layout given by them survives resolving
    let sc = Scenario::from_value(&json!({"targets": {"band_centres_m": [50.0, 190.0, 330.0], "band_counts": [18, 20, 19], "stagger": 0.25}}), Path::new(".")).unwrap();
    let again = Scenario::from_toml_str(&sc.to_toml_string(), Path::new(".")).unwrap();
    assert_eq!(again.target_list, sc.target_list);
}

#[test]
fn a_layout_from_the_keys_runs_as_the_same_layout_from_a_file() {
    // the free oracle: the keys' targets written to a CSV (shortest round-trip form) give the same run
    let keys = json!({"targets": {"band_centres_m": [38.4048, 192.024, 345.6432], "band_counts": [19, 19, 19], "stagger": 0.5}, "mission": {"duration_s": 3600}});
    let sc = Scenario::from_value(&keys, Path::new(".")).unwrap();
    let dir = std::env::temp_dir().join(format!("swarmsearch-layout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rows: String = sc.target_list.iter().map(|t| format!("{:?},{:?},threat\n", t.x, t.y)).collect();
    std::fs::write(dir.join("t.csv"), format!("x_m,y_m,kind\n{rows}")).unwrap();
    let file = Scenario::from_value(&json!({"targets": {"layout": "file", "file": "t.csv"}, "mission": {"duration_s": 3600}}), &dir).unwrap();
    assert_eq!(file.target_list, sc.target_list);
    let (a, b) = (swarmsearch_core::Model::new(sc), swarmsearch_core::Model::new(file));
    for rep in 0..3 {
        assert_eq!(format!("{:?}", a.replicate(7, rep)), format!("{:?}", b.replicate(7, rep)), "replication {rep}");
    }
}

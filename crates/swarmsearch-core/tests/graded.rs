//! Graded detection and clutter (issue #26) through the engine: the definite sensor stated is the
//! default, bit for bit; a graded run is the same whatever the thread count; clutter comes from
//! its own stream, leaving the targets, rocks and starts where they were.

use serde_json::{json, Value};
use std::path::Path;
use swarmsearch_core::{Model, Scenario};

fn model(v: Value) -> Model {
    Model::new(Scenario::from_value(&v, Path::new(".")).expect("valid scenario"))
}

#[test]
fn the_definite_sensor_stated_is_the_default() {
    let a = model(json!({"mission": {"duration_s": 3600}, "obstacles": {"count": 10}}));
    let b = model(json!({"mission": {"duration_s": 3600}, "obstacles": {"count": 10}, "sensor": {"detection": "definite"}}));
    for rep in 0..3 {
        assert_eq!(format!("{:?}", a.replicate(5, rep)), format!("{:?}", b.replicate(5, rep)));
    }
}

#[test]
fn a_graded_run_with_clutter_is_the_same_on_any_thread_count() {
    let m = model(json!({"sensor": {"detection": "inverse-cube", "sweep_width_m": 2.0, "max_range_m": 4.0},
                         "targets": {"clutter": 30}, "mission": {"duration_s": 1800}}));
    let one = m.run_chunk(3, 0, 6, 1).expect("runs");
    let four = m.run_chunk(3, 0, 6, 4).expect("runs");
    assert_eq!(format!("{:?}", one.replications), format!("{:?}", four.replications));
    assert!(one.replications.iter().all(|r| r.clutter_false_alarms.is_some()));
    assert!(one.replications.iter().any(|r| r.clutter_false_alarms > Some(0)));
}

#[test]
fn clutter_is_drawn_from_its_own_stream() {
    let base = json!({"targets": {"layout": "uniform", "count": 40}, "obstacles": {"count": 8}, "fleet": {"start": "uniform"}});
    let mut with = base.clone();
    with["targets"]["clutter"] = json!(25);
    let (a, b) = (model(base), model(with));
    for rep in 0..3 {
        let (fa, fb) = (a.field_of(9, rep), b.field_of(9, rep));
        assert_eq!(fa.targets[..], fb.targets[..40]);
        assert_eq!((fb.targets.len(), fb.clutter), (65, 25));
        assert!(fb.targets[40..].iter().all(|t| !t.threat) && (40..65).all(|t| fb.is_clutter(t)) && !fb.is_clutter(39));
        assert_eq!(a.obstacles(&fa, 9, rep).rocks, b.obstacles(&fb, 9, rep).rocks);
        let (sa, sb) = (a.fleet(9, rep, 8), b.fleet(9, rep, 8));
        assert!(sa.iter().zip(&sb).all(|(u, v)| (u.pose.x, u.pose.y) == (v.pose.x, v.pose.y)));
    }
    // the bands' fixed targets too: the field is the scenario's, with the clutter after it
    let c = model(json!({"targets": {"clutter": 5}}));
    let f = c.field_of(1, 0);
    assert_eq!(f.targets[..57], c.field.targets[..]);
}

#[test]
fn a_circumnavigating_vehicle_senses_by_the_law_not_the_range() {
    // a sensor that almost never detects (W = 1 mm) but reaches 5 m: vehicles mapping rocks come
    // within 5 m of targets often, and must not classify them for being in range
    let m = model(json!({"sensor": {"detection": "inverse-cube", "sweep_width_m": 0.001, "max_range_m": 5.0},
                         "obstacles": {"count": 100}, "mission": {"duration_s": 3600}}));
    let reps: Vec<_> = (0..4).map(|r| m.replicate(2, r)).collect();
    assert!(reps.iter().map(|r| r.circumnavigations).sum::<u32>() > 20);
    // expected about 0.1 an hour: 25 vehicles x 0.3 m/s x 1 mm x 3600 s over 57 targets in 17 559 m^2
    assert!(reps.iter().map(|r| r.encounters).sum::<u32>() <= 3, "{:?}", reps.iter().map(|r| r.encounters).collect::<Vec<_>>());
}

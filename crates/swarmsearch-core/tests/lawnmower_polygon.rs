//! The lawnmower in polygon lanes (issue #27): tracks clipped to the zone's polygon, step-overs
//! along a slanted edge, a notched zone swept from both sides; the rectangle as a polygon sweeps
//! as the rectangle does, bit for bit.

use serde_json::{json, Value};
use std::path::Path;
use swarmsearch_core::lane::vehicle::Mode;
use swarmsearch_core::{Model, Scenario};

const RECT: [[f64; 2]; 4] = [[0.0, 0.0], [45.72, 0.0], [45.72, 384.048], [0.0, 384.048]];
/// Its seaward edge and both sides slanted (14 m across over the lane's length).
const SLANT: [[f64; 2]; 4] = [[0.0, 0.0], [45.72, 8.0], [60.0, 384.048], [14.0, 384.048]];
/// The rectangle with a notch 15 m wide cut from the beach down to y = 200 (a groyne's pocket).
const NOTCH: [[f64; 2]; 8] = [[0.0, 0.0], [45.72, 0.0], [45.72, 384.048], [30.0, 384.048], [30.0, 200.0], [15.0, 200.0], [15.0, 384.048], [0.0, 384.048]];

fn model(v: Value) -> Model {
    Model::new(Scenario::from_value(&v, Path::new(".")).expect("valid scenario"))
}

/// The lawnmower with `extra` merged in (one level deep).
fn lawnmower(polygon: Option<&[[f64; 2]]>, extra: Value) -> Value {
    let mut v = json!({"search": {"policy": "lawnmower"}, "lane": {"zones": 1}});
    if let Some(p) = polygon {
        v["lane"]["polygon_m"] = json!(p);
    }
    for (k, val) in extra.as_object().unwrap() {
        match (v.get_mut(k), val) {
            (Some(Value::Object(a)), Value::Object(b)) => a.extend(b.clone()),
            _ => v[k] = val.clone(),
        }
    }
    v
}

#[test]
fn the_rectangle_as_a_polygon_sweeps_as_the_rectangle_bit_for_bit() {
    // every vehicle's pose, every second, while the fleet is on its tracks: the legs end at the
    // same x (0 + band is band), the step-overs go straight up (the two ends level), and the
    // lawnmower turns at its own ends, never at the zone's edge. After a vehicle's last track it
    // searches at random, where a corner reflects otherwise in a polygon (one wall a step in the
    // rectangle, every wall the heading points out of in a polygon: tests/test_polygon.py), so
    // the comparison stops at the first vehicle done. With a position-fix error and rocks too.
    for extra in [json!({"mission": {"duration_s": 2400}}),
                  json!({"navigation": {"gps": "bounded", "compass_bias_deg": 2}, "obstacles": {"count": 30}, "mission": {"duration_s": 2400}})] {
        let (a, b) = (model(lawnmower(None, extra.clone())), model(lawnmower(Some(&RECT), extra.clone())));
        for rep in 0..3 {
            let record = |m: &Model| {
                let mut poses: Vec<Vec<(u64, u64)>> = Vec::new();
                let mut on_tracks = true;
                m.replicate_with(7, rep, |_, fleet, _| {
                    on_tracks &= fleet.iter().all(|v| v.assignment.plan.lawn().is_some());
                    if on_tracks {
                        poses.push(fleet.iter().map(|v| (v.pose.x.to_bits(), v.pose.y.to_bits())).collect());
                    }
                });
                poses
            };
            let (pa, pb) = (record(&a), record(&b));
            assert!(pa.len() > 600, "{extra}: the fleet left its tracks after {} s", pa.len());
            assert_eq!(pa.len(), pb.len(), "{extra} rep {rep}");
            for (t, (x, y)) in pa.iter().zip(&pb).enumerate() {
                assert!(x == y, "{extra} rep {rep}: poses differ at second {t}");
            }
        }
    }
}

/// Per replication, the fraction of threats identified by the second the last vehicle finished
/// its tracks (p = 1: the sweep's own coverage), and whether every vehicle finished.
fn sweep_coverage(m: &Model, seed: u64, reps: u64) -> Vec<f64> {
    (0..reps)
        .map(|rep| {
            let n = m.scenario.fleet.vehicles as usize;
            let mut done = vec![false; n];
            let mut at_done = None;
            let mut dbg = Vec::new();
            let r = m.replicate_with(seed, rep, |_, fleet, board| {
                for (i, v) in fleet.iter().enumerate() {
                    done[i] |= v.assignment.plan.lawn().is_none() && !matches!(v.mode, Mode::Queued | Mode::Transit);
                }
                dbg = fleet.iter().enumerate().filter(|(i, _)| !done[*i]).map(|(_, v)| format!("{:?} {:?} {:?} {:?}", v.mode, v.pose.x, v.pose.y, v.assignment.plan.lawn().map(|l| (l.i, l.tracks.len(), l.stepping, l.dir)))).collect::<Vec<_>>();
                if at_done.is_none() && done.iter().all(|&d| d) {
                    at_done = Some(board.identified_count);
                }
            });
            let found = at_done.unwrap_or_else(|| panic!("rep {rep}: a vehicle never finished its tracks: {done:?} {:?}", dbg));
            found as f64 / r.threats as f64
        })
        .collect()
}

fn mean_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (m, (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt())
}

#[test]
fn the_sweep_covers_a_slanted_and_a_notched_lane_as_it_covers_the_rectangle() {
    // p = 1 (detection and pcc), 200 threats uniform over the lane, each vehicle remembering its
    // calls, the mission run on until every vehicle is done: the fraction the sweep itself found.
    // The rectangle's is near 1 (a vehicle that yields to another leaves its track for a moment);
    // the clipped tracks of a slanted lane and of a notched one must find as much, within 3
    // standard errors of the difference, or at most 1.5 points less (the slivers a polygon's
    // sweep leaves: the first track's part behind the release point, a corner a step-over cuts).
    let exhaustive = |p: Option<&[[f64; 2]]>| {
        model(lawnmower(p, json!({"sensor": {"pcc": 1.0, "detection_p": 1.0}, "targets": {"layout": "uniform", "count": 200, "memory": "vehicle"},
                                  "mission": {"duration_s": 7200, "end_when_all_identified": false}})))
    };
    let (rect, rse) = mean_se(&sweep_coverage(&exhaustive(None), 3, 10));
    eprintln!("rectangle: the sweep found {rect:.4} +- {rse:.4} (SE) of the threats");
    assert!(rect > 0.97, "{rect}");
    for (name, p) in [("slanted", &SLANT[..]), ("notched", &NOTCH[..])] {
        let (m, se) = mean_se(&sweep_coverage(&exhaustive(Some(p)), 3, 10));
        eprintln!("{name}: the sweep found {m:.4} +- {se:.4} (SE) of the threats");
        assert!(m >= rect - 3.0 * (se * se + rse * rse).sqrt() || m >= rect - 0.015, "{name}: {m} +- {se} against {rect} +- {rse}");
    }
    // random search in the same time finds far less (what the comparison is worth)
    let random = model(json!({"lane": {"zones": 1, "polygon_m": SLANT}, "sensor": {"pcc": 1.0, "detection_p": 1.0},
                              "targets": {"layout": "uniform", "count": 200, "memory": "vehicle"}, "mission": {"duration_s": 2400}}));
    let (m, _) = mean_se(&(0..10).map(|rep| { let r = random.replicate(3, rep); r.identified as f64 / r.threats as f64 }).collect::<Vec<_>>());
    eprintln!("slanted, random search by 2400 s: {m:.4}");
    assert!(m < rect - 0.1, "{m}");
}

#[test]
fn a_notched_zone_is_swept_from_both_sides() {
    // the notch cuts every track above y = 200: the vehicles from the left corner run each
    // track's leftmost interval (the left arm), those from the right its rightmost; below the
    // notch both run the whole width; no leg crosses the notch
    let m = model(lawnmower(Some(&NOTCH), json!({"fleet": {"vehicles": 6}})));
    let mut f = m.fleet(1, 0, 0);
    m.equip(&mut f, &swarmsearch_core::common::rng::Stream::new(1, 0));
    let band = m.field.lane.band;
    let mut sides = [0usize; 2];
    for v in &f {
        let l = v.assignment.plan.lawn().expect("a lawnmower plan");
        let left = l.dir > 0.0;
        sides[usize::from(!left)] += 1;
        for (&y, &(a, b)) in l.tracks.iter().zip(&l.spans) {
            let want = match (y > 200.0, left) {
                (false, _) => (band, 45.72 - band),
                (true, true) => (band, 15.0 - band),
                (true, false) => (30.0 + band, 45.72 - band),
            };
            assert!((a - want.0).abs() < 1e-9 && (b - want.1).abs() < 1e-9, "track y {y} (left {left}): {a}..{b}, not {want:?}");
        }
    }
    // each side's three strips tile the zone
    assert_eq!(sides, [3, 3]);
    for side in [true, false] {
        let mut strips: Vec<(f64, f64)> = f.iter().filter_map(|v| v.assignment.plan.lawn()).filter(|l| (l.dir > 0.0) == side).map(|l| l.strip).collect();
        strips.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(strips[0].0, 0.0);
        assert!((strips[2].1 - 384.048).abs() < 1e-9 && strips.windows(2).all(|w| (w[0].1 - w[1].0).abs() < 1e-9), "{strips:?}");
    }
    // and a slanted lane's legs end at its edges less the band
    let m = model(lawnmower(Some(&SLANT), json!({})));
    let mut f = m.fleet(1, 0, 0);
    m.equip(&mut f, &swarmsearch_core::common::rng::Stream::new(1, 0));
    let l = f[0].assignment.plan.lawn().unwrap();
    let k = l.tracks.iter().position(|&y| y > 8.0).unwrap();
    let (y, (a, b)) = (l.tracks[k], l.spans[k]);
    let (left, right) = (y / 384.048 * 14.0, 45.72 + (y - 8.0) / 376.048 * 14.28);
    assert!((a - (left + band)).abs() < 1e-9 && (b - (right - band)).abs() < 1e-9, "{a}..{b} at y {y}");
}

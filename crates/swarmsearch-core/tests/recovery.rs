//! On-recovery reporting with a limited station range (issue #25, `failures.reporting =
//! "on-recovery"` with `comms.station_range_m`): a threat counts as identified only if a vehicle
//! that called it TO is still working at the mission's end and the station reaches it then,
//! within its range or through a chain of links within `comms.range_m`; a failed vehicle's
//! finds are lost. Its limits, bit for bit, and the rule checked against the fleet's last second.

use serde_json::{json, Value};
mod common;
use common::{model, runs, with};

/// A vehicle at the last second: silent (failed or swept out), where, its TO calls (target, second).
type LastSecond = (bool, (f64, f64), Vec<(u32, u32)>);

fn failing() -> Value {
    json!({"failures": {"rate_per_h": 1.0, "reporting": "on-recovery"}, "fleet": {"vehicles": 12},
           "targets": {"memory": "fleet"}, "mission": {"duration_s": 5400, "end_when_all_identified": false}})
}

#[test]
fn a_station_that_hears_the_whole_lane_is_plain_on_recovery() {
    // a station range longer than the lane's diagonal (400 m on the 45.72 m x 384 m lane): every
    // working vehicle is reached at recovery, so the results are plain on-recovery's, bit for bit
    // (with the shared board, and with a 400 m link range too); and stated unlimited, the same
    let plain = failing();
    for comms in [json!({"station_range_m": 400.0}), json!({"station_range_m": 400.0, "range_m": 400.0}),
                  json!({"station_range_m": "unlimited"})] {
        assert_eq!(runs(&with(&plain, json!({"comms": comms})), 3, 6), runs(&plain, 3, 6), "{comms}");
    }
    // and the same holds with no failure: on-recovery is then the immediate board
    let whole = with(&plain, json!({"failures": {"rate_per_h": 0.0}, "comms": {"station_range_m": 400.0}}));
    let immediate = with(&plain, json!({"failures": {"rate_per_h": 0.0, "reporting": "immediate"}}));
    assert_eq!(runs(&whole, 3, 4), runs(&immediate, 3, 4));
}

#[test]
fn a_deaf_station_identifies_nothing_at_recovery() {
    // station range 0: the station reaches no vehicle, so nothing counts, though threats were
    // called TO (with failures, and without: on-recovery then still waits for the recovery)
    for rate in [1.0, 0.0] {
        let deaf = model(&with(&failing(), json!({"failures": {"rate_per_h": rate}, "comms": {"range_m": 10.0, "station_range_m": 0.0}})));
        let mut onboard = 0;
        for r in 0..4 {
            let s = deaf.replicate(2, r);
            assert_eq!((s.identified, s.false_alarms), (0, 0), "rate {rate}");
            assert!(s.curve.iter().all(|&c| c == 0) && s.board.identified.iter().all(|&i| !i));
            onboard += s.identified_onboard.unwrap();
        }
        assert!(onboard > 0);
    }
}

#[test]
fn what_counts_is_what_the_vehicles_the_station_reaches_at_the_end_found() {
    // the station mid-lane hearing 60 m, links of 10 m: at the last second, the working vehicles
    // within 60 m of it, and those linked to them through chains of working vehicles closer than
    // 10 m, are recovered; the identified threats are exactly those they called TO, each counted
    // from the minute of its first such call; the finds of the others (failed, or out of reach)
    // are lost. Checked against the fleet as a watcher sees it at the end (both engines).
    let v = with(&failing(), json!({"comms": {"range_m": 10.0, "station_m": [22.86, 192.0], "station_range_m": 60.0}}));
    for stepping in [swarmsearch_core::lane::replication::Stepping::Events, swarmsearch_core::lane::replication::Stepping::Plain] {
        let mut m = model(&v);
        m.stepping = stepping;
        let (mut reached_any, mut lost_any) = (false, false);
        for r in 0..6 {
            let mut last: Vec<LastSecond> = Vec::new();
            let s = m.replicate_with(8, r, |_, fleet, _| {
                last = fleet.iter().map(|v| (v.failed() || v.radio().is_none(), (v.pose.x, v.pose.y), v.memory.finds.clone())).collect();
            });
            // the recovered: from those in the station's range, along links of working vehicles
            let n = last.len();
            let near = |a: (f64, f64), b: (f64, f64), d: f64| (a.0 - b.0).powi(2) + (a.1 - b.1).powi(2) < d * d;
            let mut reached: Vec<bool> = last.iter().map(|(down, p, _)| !down && near(*p, (22.86, 192.0), 60.0)).collect();
            loop {
                let before = reached.clone();
                for i in 0..n {
                    for j in 0..n {
                        if before[i] && !last[j].0 && near(last[i].1, last[j].1, 10.0) {
                            reached[j] = true;
                        }
                    }
                }
                if reached == before {
                    break;
                }
            }
            let threat: Vec<bool> = m.field_of(8, r).targets.iter().map(|t| t.threat).collect();
            let mut first = vec![u32::MAX; threat.len()];
            let mut false_alarms = 0;
            for (i, (_, _, finds)) in last.iter().enumerate() {
                for &(t, at) in finds {
                    if !reached[i] {
                        lost_any |= threat[t as usize];
                    } else if threat[t as usize] {
                        first[t as usize] = first[t as usize].min(at);
                    } else {
                        false_alarms += 1;
                    }
                }
            }
            let want: Vec<bool> = first.iter().map(|&f| f != u32::MAX).collect();
            reached_any |= want.iter().any(|&w| w);
            assert_eq!(s.board.identified, want, "{stepping:?} rep {r}");
            assert_eq!(s.identified as usize, want.iter().filter(|&&w| w).count());
            assert_eq!(s.false_alarms, false_alarms);
            for (k, &c) in s.curve.iter().enumerate() {
                assert_eq!(c as usize, first.iter().filter(|&&f| (f as u64) <= 60 * k as u64).count(), "{stepping:?} rep {r} minute {k}");
            }
            assert!(s.identified <= s.identified_onboard.unwrap());
        }
        assert!(reached_any && lost_any, "{stepping:?}: the case shows both");
    }
}

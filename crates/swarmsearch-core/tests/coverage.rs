//! Coverage maps (issue #16): a hand-computed sweep, the replication's results unchanged by
//! recording it, and the sums independent of threads and chunking.

use serde_json::json;
use std::path::Path;
use swarmsearch_core::common::table::{Column, Entry, Matrix, Table};
use swarmsearch_core::lane::coverage::{CellGrid, CoverageSpec};
use swarmsearch_core::{Model, Scenario};

fn model(v: serde_json::Value) -> Model {
    Model::new(Scenario::from_value(&v, Path::new(".")).expect("valid scenario"))
}

/// One vehicle released at (0, 0): its first 0.5 m sub-step of transit (1 m/s, two sub-steps a
/// second) enters the single zone at (0, 0.5); then dispersal at 45 deg and 1 m/s for the rest of
/// the 10 s mission: no target, no turn, no edge (it ends at (6.36, 6.86) in a 20 m square).
fn straight_run() -> Model {
    model(json!({
        "lane": {"width_m": 20.0, "length_m": 20.0, "zones": 1},
        "fleet": {"vehicles": 1, "transit_speed_mps": 1.0, "search_speed_mps": 1.0},
        "search": {"dispersal_s": 1000, "dispersal_heading_deg": [45.0, 45.0], "tbhc_s": 1000},
        "sensor": {"target_radius_m": 0.6},
        "targets": {"count": 0},
        "mission": {"duration_s": 10}
    }))
}

#[test]
fn a_straight_run_sweeps_the_hand_computed_cells_at_the_hand_computed_seconds() {
    // The path is the line y = x + 0.5 from (0, 0.5) at 1 m/s: at the end of second t the vehicle
    // is at arc length t - 1. The 1 m cell centres (i + 0.5, j + 0.5) lie |i - j + 0.5| / sqrt 2
    // from the line: 0.354 m for j = i and j = i + 1, at least 1.06 m for the others, so only
    // those two diagonals can be swept by the 0.6 m sensor. Such a centre is within 0.6 m of the
    // points of the line within h = sqrt(0.36 - 0.125) = 0.485 m of its foot, at arc length
    // s = (2i + 0.5) / sqrt 2 (j = i) or (2i + 1.5) / sqrt 2 (j = i + 1); it is first swept in the
    // second t = max(1, ceil(s - h + 1)), if s - h <= 9 (the end):
    //   j = i:     s = 0.35, 1.77, 3.18, 4.60, 6.01, 7.42, 8.84 -> t = 1, 3, 4, 6, 7, 8, 10 (i = 0..6)
    //   j = i + 1: s = 1.06, 2.47, 3.89, 5.30, 6.72, 8.13      -> t = 2, 3, 5, 6, 8, 9     (i = 0..5)
    // (i = 7 on the first, s = 10.25, and i = 6 on the second, s = 9.55, lie beyond the end).
    let m = straight_run();
    let grid = CellGrid::new(&m.field.lane, 1.0);
    let (rep, cov) = m.replicate_covered(1, 0, &grid);
    assert_eq!(rep, m.replicate(1, 0), "recording coverage changes nothing in the replication");
    let swept: Vec<((f64, f64), u32)> = (0..grid.centres.len()).filter(|&k| cov.first_s[k] < u32::MAX - 1).map(|k| (grid.centres[k], cov.first_s[k])).collect();
    let on = |i: usize, j: usize, t: u32| ((i as f64 + 0.5, j as f64 + 0.5), t);
    let mut want: Vec<((f64, f64), u32)> = [1, 3, 4, 6, 7, 8, 10].iter().enumerate().map(|(i, &t)| on(i, i, t)).collect();
    want.extend([2, 3, 5, 6, 8, 9].iter().enumerate().map(|(i, &t)| on(i, i + 1, t)));
    want.sort_by(|a, b| (a.0 .1, a.0 .0).partial_cmp(&(b.0 .1, b.0 .0)).unwrap());
    assert_eq!(swept, want);
    assert_eq!(cov.swept, 13);
}

fn entry<'a>(t: &'a Table, name: &str) -> &'a Entry {
    &t.entries.iter().find(|(n, _)| *n == name).unwrap_or_else(|| panic!("no entry {name}")).1
}

fn u64s(m: &Matrix) -> &[u64] {
    match &m.data {
        Column::U64(v) => v,
        other => panic!("not u64: {other:?}"),
    }
}

#[test]
fn the_chunk_reports_the_fractions_at_the_chosen_times() {
    let m = straight_run();
    let t = m.chunk_table_covered(1, 0, 3, 1, &CoverageSpec { cell_m: 1.0, times_s: vec![5, 10] }).unwrap();
    let Entry::Table(c) = entry(&t, "coverage") else { panic!("coverage is a table") };
    let Entry::Matrix(swept) = entry(c, "swept") else { panic!("swept is a matrix") };
    assert_eq!((swept.rows, swept.cols), (2, 400));
    // every replication is the same straight run (the only draw is the 45 deg dispersal heading)
    assert_eq!(u64s(swept)[..400].iter().sum::<u64>(), 3 * 6, "6 cells by t = 5 s in each of 3 replications");
    assert_eq!(u64s(swept)[400..].iter().sum::<u64>(), 3 * 13, "13 cells by the end");
    assert!(c.entries.iter().all(|(n, _)| *n != "identified"), "no identification map without uniform targets");
}

fn coverage_of(m: &Model, splits: &[(u64, u64)], threads: usize, spec: &CoverageSpec) -> Vec<(Vec<u64>, Vec<u64>, Vec<u64>)> {
    splits
        .iter()
        .map(|&(first, count)| {
            let t = m.chunk_table_covered(3, first, count, threads, spec).unwrap();
            let Entry::Table(c) = entry(&t, "coverage") else { panic!() };
            let get = |n: &str| match entry(c, n) {
                Entry::Matrix(x) => u64s(x).to_vec(),
                Entry::Column(Column::U64(v)) => v.clone(),
                Entry::Column(Column::U32(v)) => v.iter().map(|&x| x as u64).collect(),
                other => panic!("{n}: {other:?}"),
            };
            let curves = match entry(c, "swept_curves") {
                Entry::Matrix(Matrix { data: Column::U32(v), .. }) => v.iter().map(|&x| x as u64).collect(),
                other => panic!("{other:?}"),
            };
            (get("swept"), get("identified"), curves)
        })
        .collect()
}

#[test]
fn sums_are_the_same_for_any_threads_and_chunking() {
    let m = model(json!({"targets": {"layout": "uniform", "count": 20}, "mission": {"duration_s": 1800}}));
    let spec = CoverageSpec { cell_m: 2.0, times_s: vec![600, 1800] };
    let whole = coverage_of(&m, &[(0, 6)], 1, &spec).remove(0);
    let parts = coverage_of(&m, &[(0, 2), (2, 4)], 2, &spec);
    let add = |a: &[u64], b: &[u64]| a.iter().zip(b).map(|(x, y)| x + y).collect::<Vec<u64>>();
    assert_eq!(whole.0, add(&parts[0].0, &parts[1].0));
    assert_eq!(whole.1, add(&parts[0].1, &parts[1].1));
    let mut curves = parts[0].2.clone();
    curves.extend(&parts[1].2);
    assert_eq!(whole.2, curves);
    // swept counts never exceed the replications and never fall with time
    let cells = whole.0.len() / 2;
    assert!(whole.0.iter().all(|&n| n <= 6));
    assert!((0..cells).all(|k| whole.0[k] <= whole.0[cells + k]));
    assert!(whole.0.iter().any(|&n| n > 0));
}

#[test]
fn bad_options_are_refused_naming_them() {
    let m = straight_run();
    let e = m.chunk_table_covered(1, 0, 1, 1, &CoverageSpec { cell_m: 0.0, times_s: vec![10] }).unwrap_err();
    assert!(e.contains("coverage cell"), "{e}");
    let e = m.chunk_table_covered(1, 0, 1, 1, &CoverageSpec { cell_m: 0.001, times_s: vec![10] }).unwrap_err();
    assert!(e.contains("more than"), "{e}");
    let e = m.chunk_table_covered(1, 0, 1, 1, &CoverageSpec { cell_m: 1.0, times_s: vec![11] }).unwrap_err();
    assert!(e.contains("coverage times"), "{e}");
    let e = m.chunk_table_covered(1, 0, 1, 1, &CoverageSpec { cell_m: 1.0, times_s: vec![5, 5] }).unwrap_err();
    assert!(e.contains("increasing"), "{e}");
}


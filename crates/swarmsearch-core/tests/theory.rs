//! The engine against random-search geometry (issue #5): specular reflection with uniform
//! turning keeps the occupancy of the field flat, and the mean path length of a sub-region per
//! entry equals pi A / P whatever the turn range and TBHC (Cauchy's mean-chord formula, extended
//! to random walks by Blanco & Fournier, 2003). Each tolerance is stated with its test.

use swarmsearch_core::common::math;
use serde_json::json;
use std::path::Path;
use swarmsearch_core::{Model, Scenario};

/// An idealised lane: one zone, the fleet searching from uniform points at t = 0, no targets,
/// no vehicle-to-vehicle avoidance (so vehicles are independent).
fn idealised(width: f64, length: f64, vehicles: u32, turn_deg: f64, tbhc: u32, duration: u32) -> Model {
    let v = json!({
        "lane": {"width_m": width, "length_m": length, "zones": 1},
        "fleet": {"vehicles": vehicles, "start": "uniform"},
        "search": {"turn_range_deg": turn_deg, "tbhc_s": tbhc},
        "targets": {"layout": "uniform", "count": 0},
        "avoidance": {"vehicle_distance_m": 0.0},
        "mission": {"duration_s": duration},
    });
    Model::new(Scenario::from_value(&v, Path::new(".")).expect("valid scenario"))
}

/// Wilson–Hilferty: the standard normal deviate of a chi-square value with `df` degrees of freedom.
fn chi_square_z(chi2: f64, df: f64) -> f64 {
    let c = 2.0 / (9.0 * df);
    (math::powf(chi2 / df, 1.0 / 3.0) - (1.0 - c)) / c.sqrt()
}

#[test]
fn uniform_start_starts_every_vehicle_searching_inside_its_zone() {
    let m = idealised(45.72, 76.8, 40, 90.0, 9, 10);
    let fleet = m.fleet(3, 0, 0);
    assert!(fleet.iter().all(|v| (0.0..=45.72).contains(&v.pose.x) && (0.0..=76.8).contains(&v.pose.y)));
    assert!(fleet.iter().all(|v| v.mode == swarmsearch_core::lane::vehicle::Mode::Search && v.pose.speed == m.rules.motion.search_speed));
    // the same (seed, replication) gives the same start; another replication another
    let again = m.fleet(3, 0, 0);
    assert!(fleet.iter().zip(&again).all(|(a, b)| (a.pose.x, a.pose.y) == (b.pose.x, b.pose.y)));
    assert_ne!((fleet[0].pose.x, fleet[0].pose.y), (m.fleet(3, 1, 0)[0].pose.x, m.fleet(3, 1, 0)[0].pose.y));
}

#[test]
fn reflection_with_uniform_turning_keeps_the_occupancy_flat() {
    // Each vehicle's position at t = 2 h in each replication: independent samples (vehicles do
    // not interact, replications are independent). 30 vehicles x 600 replications = 18 000
    // samples in 6 x 8 = 48 equal cells; chi-square against the flat histogram, the test failing
    // at z > 3.5 (Wilson–Hilferty; p ~ 2e-4). Headings in 12 equal sectors likewise (isotropy).
    let (w, l) = (45.72, 76.8);
    for (turn, tbhc) in [(180.0, 9), (90.0, 9)] {
        let m = idealised(w, l, 30, turn, tbhc, 7200);
        let (nx, ny, nh) = (6usize, 8usize, 12usize);
        let mut cells = vec![0f64; nx * ny];
        let mut sectors = vec![0f64; nh];
        for rep in 0..600 {
            m.replicate_with(11, rep, |t, fleet, _| {
                if t == 7200 {
                    for v in fleet {
                        let i = ((v.pose.x / w * nx as f64) as usize).min(nx - 1);
                        let j = ((v.pose.y / l * ny as f64) as usize).min(ny - 1);
                        cells[j * nx + i] += 1.0;
                        let a = v.pose.heading.angle().rem_euclid(std::f64::consts::TAU);
                        sectors[((a / std::f64::consts::TAU * nh as f64) as usize).min(nh - 1)] += 1.0;
                    }
                }
            });
        }
        for (name, bins) in [("cells", &cells), ("headings", &sectors)] {
            let n: f64 = bins.iter().sum();
            assert_eq!(n, 18_000.0);
            let e = n / bins.len() as f64;
            let chi2: f64 = bins.iter().map(|o| (o - e).powi(2) / e).sum();
            let z = chi_square_z(chi2, bins.len() as f64 - 1.0);
            eprintln!("{name} chi2 {chi2:.1} z {z:.2}");
            assert!(z < 3.5, "turn {turn} tbhc {tbhc}: {name} chi2 {chi2:.1} (z {z:.2}): {bins:?}");
        }
    }
}

/// Length of the part of segment a -> b inside the rectangle (Liang–Barsky clipping).
fn clipped(a: (f64, f64), b: (f64, f64), r: [f64; 4]) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - r[0]), (dx, r[1] - a.0), (-dy, a.1 - r[2]), (dy, r[3] - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return 0.0;
            }
        } else {
            let t = q / p;
            if p < 0.0 { t0 = t0.max(t) } else { t1 = t1.min(t) }
        }
    }
    if t1 > t0 { (t1 - t0) * (dx * dx + dy * dy).sqrt() } else { 0.0 }
}

fn inside(p: (f64, f64), r: [f64; 4]) -> bool {
    p.0 > r[0] && p.0 < r[1] && p.1 > r[2] && p.1 < r[3]
}

#[test]
fn mean_path_length_per_entry_is_pi_area_over_perimeter_whatever_the_turns() {
    // A 20 m x 30 m sub-region in the middle of a 45.72 m x 76.8 m zone: pi A / P = 18.85 m.
    // Every second's move is a straight segment; the path inside the sub-region is clipped
    // exactly, and entries are counted where a move starts outside and reaches inside. The fleet
    // starts uniform, so the process is stationary and E[length inside] / E[entries] over any
    // time window is the mean path length per entry (no end correction: paths in progress at
    // either end are counted as they are). Mean = total length / entries over all replications;
    // its standard error by the delta method over replications (ratio estimator). Tolerance:
    // 3 SE, and no tighter than 2 %.
    let region = [12.86, 32.86, 23.4, 53.4];
    let expected = std::f64::consts::PI * 600.0 / 100.0;
    for (turn, tbhc) in [(90.0, 9), (180.0, 3), (30.0, 30), (120.0, 60)] {
        let m = idealised(45.72, 76.8, 10, turn, tbhc, 7200);
        let (mut lens, mut entries) = (Vec::new(), Vec::new());
        for rep in 0..300 {
            let mut last: Vec<(f64, f64)> = m.fleet(5, rep, 0).iter().map(|v| (v.pose.x, v.pose.y)).collect();
            let (mut len, mut n) = (0.0, 0.0);
            m.replicate_with(5, rep, |_, fleet, _| {
                for (i, v) in fleet.iter().enumerate() {
                    let (a, b) = (last[i], (v.pose.x, v.pose.y));
                    let inner = clipped(a, b, region);
                    len += inner;
                    if !inside(a, region) && inner > 0.0 {
                        n += 1.0;
                    }
                    last[i] = b;
                }
            });
            lens.push(len);
            entries.push(n);
        }
        let k = lens.len() as f64;
        let (sl, sn) = (lens.iter().sum::<f64>(), entries.iter().sum::<f64>());
        let mean = sl / sn;
        // delta method: var(ratio) ~ sum (L_r - mean N_r)^2 / (k (k-1)) / (N_bar)^2
        let nbar = sn / k;
        let var = lens.iter().zip(&entries).map(|(l, n)| (l - mean * n).powi(2)).sum::<f64>() / (k * (k - 1.0)) / (nbar * nbar);
        let se = var.sqrt();
        let tol = (3.0 * se).max(0.02 * expected);
        eprintln!("turn {turn} tbhc {tbhc}: mean {mean:.3} vs {expected:.3} (SE {se:.3}, {sn} entries)");
        assert!(sn > 10_000.0, "too few entries: {sn}");
        assert!((mean - expected).abs() < tol, "turn {turn} tbhc {tbhc}: mean {mean:.3} vs {expected:.3} (SE {se:.3}, {sn} entries)");
    }
}

//! A tabulated lateral range curve (issue #26): `sensor.lateral_range_m = [[x, p], ...]`, the
//! probability p of detection on a straight pass at lateral offset x, from x = 0 to the range R
//! where p = 0. The engine needs a detection *rate* whose passes give that curve: it takes the
//! rate constant on each annulus between consecutive offsets, gamma_j on [x_j, x_j+1), and solves
//! for them from the outside in. A pass at offset x_i crosses annuli j >= i, each for a half-chord
//! c_ij = sqrt(x_j+1^2 - x_i^2) - sqrt(max(x_j, x_i)^2 - x_i^2) either side of its closest point,
//! so its expected detections are E_i = -ln(1 - p_i) = (2 / v) sum_j>=i gamma_j c_ij: triangular
//! in gamma (an Abel transform in steps; Washburn, *Search and Detection*, §2.2). A curve that
//! never rises with x gives rates >= 0. Between the table's offsets the law's curve is the one
//! these rates give (close to the table's straight lines where its points are close).

use super::graded::{Graded, Rate};

/// Annuli the table's range is cut into at least (beside its own offsets), so that the law's
/// curve follows the table's straight lines between its points, not only at them.
pub const FINE: usize = 400;

/// The law of the table `points` ([x, p], x from 0 rising to R, p falling to 0, p < 1) for a
/// vehicle at `speed` m/s taking `substeps` looks a second: the curve read at the table's
/// offsets and at `FINE` equal steps of its range, linearly between its points.
pub fn law(points: &[[f64; 2]], speed: f64, substeps: u32) -> Graded {
    law_at(&refined(points), speed, substeps)
}

/// The table's points and the straight lines between them read at `FINE` equal steps of its range.
fn refined(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let range = points[points.len() - 1][0];
    let mut out: Vec<[f64; 2]> = points.to_vec();
    for k in 1..FINE {
        let x = range * k as f64 / FINE as f64;
        let j = points.partition_point(|p| p[0] <= x);
        let (a, b) = (points[j - 1], points[j.min(points.len() - 1)]);
        if a[0] != x && b[0] != x {
            out.push([x, a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])]);
        }
    }
    out.sort_by(|a, b| a[0].total_cmp(&b[0]));
    out
}

/// The annuli's law of exactly `points`.
fn law_at(points: &[[f64; 2]], speed: f64, substeps: u32) -> Graded {
    let x: Vec<f64> = points.iter().map(|p| p[0]).collect();
    let n = x.len() - 1;
    let mut rates = vec![0.0; n];
    for i in (0..n).rev() {
        let e = -crate::common::math::ln(1.0 - points[i][1]);
        let outer: f64 = (i + 1..n).map(|j| rates[j] * half_chord(&x, i, j)).sum();
        rates[i] = ((speed * e / 2.0 - outer) / half_chord(&x, i, i)).max(0.0);
    }
    let edges2 = x.iter().map(|x| x * x).collect();
    let range = x[n];
    Graded { rate: Rate::Annuli { edges2, rates }, range, range2: range * range, dt: 1.0 / substeps as f64 }
}

/// The half-chord through annulus j of a pass at offset x_i (j >= i).
fn half_chord(x: &[f64], i: usize, j: usize) -> f64 {
    let xi2 = x[i] * x[i];
    (x[j + 1] * x[j + 1] - xi2).sqrt() - (x[j].max(x[i]).powi(2) - xi2).max(0.0).sqrt()
}

/// The expected detections of a continuous pass at offset `x` (< R) at `speed` through annuli
/// with squared edges `edges2` and `rates`.
pub fn exposure(edges2: &[f64], rates: &[f64], x: f64, speed: f64) -> f64 {
    let x2 = x * x;
    let mut sum = 0.0;
    for (j, rate) in rates.iter().enumerate() {
        let (a2, b2) = (edges2[j].max(x2), edges2[j + 1]);
        if b2 > x2 {
            sum += rate * ((b2 - x2).sqrt() - (a2 - x2).sqrt());
        }
    }
    2.0 * sum / speed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rates_give_the_table_back_at_its_offsets() {
        let table = [[0.0, 0.95], [0.5, 0.9], [1.0, 0.6], [1.5, 0.3], [2.0, 0.1], [3.0, 0.0]];
        let law = law_at(&table, 0.3048, 1);
        for [x, p] in table.iter().take(table.len() - 1) {
            assert!((law.lateral(*x, 0.3048) - p).abs() < 1e-12, "at {x}: {} vs {p}", law.lateral(*x, 0.3048));
        }
        assert_eq!(law.lateral(3.0, 0.3048), 0.0);
        let Rate::Annuli { rates, .. } = &law.rate else { unreachable!() };
        assert!(rates.iter().all(|r| *r >= 0.0), "{rates:?}");
        // a finer look between the offsets: the curve falls, never rising between points
        let fine: Vec<f64> = (0..300).map(|i| law.lateral(i as f64 * 0.01, 0.3048)).collect();
        assert!(fine.windows(2).all(|w| w[1] <= w[0] + 1e-12));
    }

    #[test]
    fn refined_the_curve_follows_the_tables_lines_and_integrates_to_its_trapezoid() {
        let table = [[0.0, 0.95], [0.5, 0.9], [1.0, 0.6], [1.5, 0.3], [2.0, 0.1], [3.0, 0.0]];
        let law = law(&table, 0.3048, 1);
        let line = |x: f64| {
            let j = table.partition_point(|p| p[0] <= x).min(table.len() - 1);
            let (a, b) = (table[j - 1], table[j]);
            a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
        };
        let worst = (0..3000).map(|i| i as f64 * 0.001).map(|x| (law.lateral(x, 0.3048) - line(x)).abs()).fold(0.0, f64::max);
        assert!(worst < 0.01, "{worst}");
        let trapezoid: f64 = table.windows(2).map(|w| (w[1][0] - w[0][0]) * (w[0][1] + w[1][1])).sum();
        let h = 1e-4;
        let integral = 2.0 * (0..30_000).map(|i| law.lateral((i as f64 + 0.5) * h, 0.3048) * h).sum::<f64>();
        assert!((integral / trapezoid - 1.0).abs() < 2e-3, "{integral} vs {trapezoid}");
    }
}

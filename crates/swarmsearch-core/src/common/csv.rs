//! Point files as the scenario's CSV files are written: a header of `x_m`, `y_m` and one
//! optional column, then a row per point; blank and `#` lines are skipped. Every problem of the
//! header (missing columns, any other column, none of the rows) is recorded at its line.

use crate::common::reader::Reader;

/// The rows of a point file whose header could be read.
pub struct PointRows<'a> {
    x: usize,
    y: usize,
    /// Where the optional column is, if the header has it.
    pub extra: Option<usize>,
    /// Every row: its line in the file (from 1), the line, its trimmed cells.
    pub rows: Vec<(usize, &'a str, Vec<&'a str>)>,
}

impl PointRows<'_> {
    /// Cell `i` of a row as a finite number.
    pub fn number(cells: &[&str], i: usize) -> Option<f64> {
        cells.get(i).and_then(|c| c.parse::<f64>().ok()).filter(|v| v.is_finite())
    }

    /// The row's (x_m, y_m), if both are finite numbers.
    pub fn xy(&self, cells: &[&str]) -> Option<(f64, f64)> {
        Some((Self::number(cells, self.x)?, Self::number(cells, self.y)?))
    }
}

/// Read the header and rows of the file given at `field` (e.g. `targets.file`), a row per
/// `what` (e.g. "target") with the optional column `extra`; `none` ends the message of a file
/// with no rows. None: the header cannot be used (recorded in `r`).
pub fn read_points<'a>(text: &'a str, field: &str, extra: &str, what: &str, none: &str, r: &Reader) -> Option<PointRows<'a>> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, head)) = lines.next() else {
        r.problem(field, "an empty file", format!("a header x_m,y_m[,{extra}] and one row per {what}"));
        return None;
    };
    let header: Vec<String> = head.split(',').map(|c| c.trim().to_ascii_lowercase()).collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(x), Some(y)) = (col("x_m"), col("y_m")) else {
        r.problem(&format!("{field}:1"), header.join(","), format!("a header with columns x_m and y_m (and optionally {extra})"));
        return None;
    };
    // any other column would be ignored: a misspelt optional column would be taken as absent
    for (i, h) in header.iter().enumerate() {
        if !["x_m", "y_m", extra].contains(&h.as_str()) || col(h) != Some(i) {
            r.problem(
                &format!("{field}:1"),
                format!("column {h:?} (header {:?})", header.join(",")),
                format!("the columns x_m, y_m and optionally {extra}, each once (no other column)"),
            );
        }
    }
    let rows: Vec<_> = lines.map(|(n, line)| (n + 1, line, line.split(',').map(str::trim).collect())).collect();
    if rows.is_empty() {
        r.problem(field, format!("a header and no rows (0 {what}s)"), format!("one row per {what} (at least one{none})"));
    }
    Some(PointRows { x, y, extra: col(extra), rows })
}

//! Clutter (issue #26): benign mine-like objects that the sensor detects like targets and the
//! classifier calls TO with probability `sensor.clutter_to_p` (MOOS-IvP's uFldHazardSensor: false
//! alarms on benign objects that resemble mines). `targets.clutter` of them are placed uniformly
//! over the lane anew in every replication, from their own stream, after the replication's
//! targets in the field's list (`Field::clutter` counts them): they are never threats, have no
//! row in the per-target tables, and a TO call of one is a false alarm.

use crate::common::rng::Stream;
use crate::lane::spec::targets::{uniform, Target};
use crate::lane::world::Field;

/// Key of the clutter's placement stream (its own: the targets, rocks and starts stay as drawn).
const CLUTTER: u64 = 0xC1_0773_2600_0026;

/// `targets` with `count` clutter objects of replication `rep` appended, as the field.
pub fn field_with(field: &Field, mut targets: Vec<Target>, count: u32, seed: u64, rep: u64, sensor_r: f64) -> Field {
    let lane = &field.lane;
    let mut rng = Stream::new(seed ^ CLUTTER, rep);
    let inside = |x: f64, y: f64| lane.area.contains(x, y);
    targets.extend(uniform(lane.width, lane.length, count, &inside, &mut rng).into_iter().map(|t| Target { threat: false, ..t }));
    let mut out = Field::with_cap(lane.clone(), targets, sensor_r, field.cap);
    out.clutter = count;
    out
}

/// No clutter (`targets.clutter` is then not written).
pub fn none(n: &u32) -> bool {
    *n == 0
}

/// The TO calls of clutter in a replication: its false alarms on clutter (board.to past the targets).
pub fn to_calls(field: &Field, to: &[u32]) -> u32 {
    to[field.targets.len() - field.clutter as usize..].iter().sum()
}

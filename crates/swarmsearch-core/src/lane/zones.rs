//! The search field: the approach lane split into zones, its release points and its boundaries.

use crate::common::geometry::Heading;
use crate::lane::spec::{EdgeBandStop, LaneSpec, Scenario};

/// Which release corner a vehicle starts from (the two buoys of II.C).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    Left,
    Right,
}

/// What the boundary check found after a move (chk_bnd_area).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// Clear of the edge band.
    Clear,
    /// In the edge band of the zone or lane: `reflected` if the heading pointed outward and was mirrored.
    Band { reflected: bool },
}

impl Edge {
    /// Whether this edge contact makes the vehicle stop (trafic 4), by the scenario's rule.
    pub fn stops(self, rule: EdgeBandStop) -> bool {
        match (self, rule) {
            (Edge::Clear, _) => false,
            (Edge::Band { .. }, EdgeBandStop::Always) => true,
            (Edge::Band { reflected }, EdgeBandStop::OnReflect) => reflected,
        }
    }
}

/// The approach lane: x across (0..width), y from the sea (0) to the beach (length).
#[derive(Debug, Clone)]
pub struct Lane {
    pub width: f64,
    pub length: f64,
    /// Seaward (lower) y bound of each zone, plus the beach as the last entry.
    pub zone_bounds: Vec<f64>,
    /// Width of the edge band in which the boundary reflects a vehicle (one second at search speed).
    pub band: f64,
}

impl Lane {
    /// The lane of `spec`, its edge band `band` wide (one second at search speed).
    pub fn new(spec: &LaneSpec, band: f64) -> Lane {
        let z = spec.zones as usize;
        let dz = spec.length_m / z as f64;
        let mut zone_bounds: Vec<f64> = (0..z).map(|j| j as f64 * dz).collect();
        zone_bounds.push(spec.length_m);
        Lane { width: spec.width_m, length: spec.length_m, zone_bounds, band }
    }

    /// The lane of scenario `sc`.
    pub fn of(sc: &Scenario) -> Lane {
        Lane::new(&sc.lane, sc.fleet.search_speed_mps)
    }

    pub fn zones(&self) -> usize {
        self.zone_bounds.len() - 1
    }

    /// (seaward, beachward) y of a zone.
    pub fn zone(&self, z: usize) -> (f64, f64) {
        (self.zone_bounds[z], self.zone_bounds[z + 1])
    }

    pub fn release_point(&self, c: Corner) -> (f64, f64) {
        match c {
            Corner::Left => (0.0, 0.0),
            Corner::Right => (self.width, 0.0),
        }
    }

    /// Reflect at the angle of incidence when in the edge band of zone `z` (V.A; chk_bnd_area):
    /// the side walls are checked first, then the zone's seaward and beachward bounds; one wall a step.
    pub fn reflect(&self, z: usize, x: f64, y: f64, h: &mut Heading) -> Edge {
        let (lo, hi) = self.zone(z);
        let b = self.band;
        let reflected = if x <= b {
            { let out = h.x <= 0.0; mirror(&mut h.x, out) }
        } else if x >= self.width - b {
            { let out = h.x >= 0.0; mirror(&mut h.x, out) }
        } else if y <= lo + b {
            { let out = h.y <= 0.0; mirror(&mut h.y, out) }
        } else if y >= hi - b {
            { let out = h.y >= 0.0; mirror(&mut h.y, out) }
        } else {
            return Edge::Clear;
        };
        Edge::Band { reflected }
    }
}

fn mirror(component: &mut f64, outward: bool) -> bool {
    if outward {
        *component = -*component;
    }
    outward
}

/// Zone of each vehicle: the same number per zone, beachward zones filled first (init_veh);
/// when the fleet is not a multiple of the zone count the beachward zones get one more.
pub fn zone_assignment(vehicles: u32, zones: u32) -> Vec<usize> {
    let (base, extra) = (vehicles / zones, vehicles % zones);
    let mut out = Vec::with_capacity(vehicles as usize);
    for k in 0..zones {
        let z = (zones - 1 - k) as usize;
        let n = base + u32::from(k < extra);
        out.extend(std::iter::repeat_n(z, n as usize));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn lane() -> Lane {
        Lane::of(&Scenario::thesis_default())
    }

    #[test]
    fn zones_fill_beachward_first() {
        assert_eq!(zone_assignment(10, 5), vec![4, 4, 3, 3, 2, 2, 1, 1, 0, 0]);
        assert_eq!(zone_assignment(7, 5), vec![4, 4, 3, 3, 2, 1, 0]);
        assert_eq!(zone_assignment(3, 5), vec![4, 3, 2]);
    }

    #[test]
    fn reflection_keeps_the_angle_of_incidence() {
        let l = lane();
        // heading 120 deg (up and left) at the left wall leaves at 60 deg
        let mut h = Heading::from_angle(120f64.to_radians());
        assert_eq!(l.reflect(0, 0.1, 40.0, &mut h), Edge::Band { reflected: true });
        assert!((h.angle() - 60f64.to_radians()).abs() < 1e-12);
        // heading 30 deg at the zone's beachward bound leaves at -30 deg (330)
        let (_, hi) = l.zone(0);
        let mut h = Heading::from_angle(30f64.to_radians());
        assert_eq!(l.reflect(0, 20.0, hi - 0.1, &mut h), Edge::Band { reflected: true });
        assert!((h.angle() - (2.0 * PI - 30f64.to_radians())).abs() < 1e-12);
        // heading inward in the band: not reflected, but in the band
        let mut h = Heading::from_angle(10f64.to_radians());
        assert_eq!(l.reflect(0, 0.1, 40.0, &mut h), Edge::Band { reflected: false });
        assert!((h.angle() - 10f64.to_radians()).abs() < 1e-12);
        let mut h = Heading::from_angle(1.0);
        assert_eq!(l.reflect(0, 20.0, 40.0, &mut h), Edge::Clear);
    }

    #[test]
    fn edge_stop_rules() {
        assert!(Edge::Band { reflected: false }.stops(EdgeBandStop::Always));
        assert!(!Edge::Band { reflected: false }.stops(EdgeBandStop::OnReflect));
        assert!(Edge::Band { reflected: true }.stops(EdgeBandStop::OnReflect));
        assert!(!Edge::Clear.stops(EdgeBandStop::Always));
    }
}

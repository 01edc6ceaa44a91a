//! The approach lane split into zones, its release points and its boundaries.

use crate::common::geometry::Heading;
use crate::lane::area::{Area, Edge};
use crate::lane::spec::{LaneSpec, Scenario};

/// Which release corner a vehicle starts from (the two buoys of II.C).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    Left,
    Right,
}

/// The approach lane: x across (0..width), y from the sea (0) to the beach (length).
#[derive(Debug, Clone)]
pub struct Lane {
    /// The lane's bounding box (grids, release corners, placement).
    pub width: f64,
    pub length: f64,
    /// The lane's shape, and each zone's.
    pub area: Area,
    pub zone_areas: Vec<Area>,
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
        let (width, length) = (spec.width_m, spec.length_m);
        let rect = |y0: f64, y1: f64| Area::Rect { x0: 0.0, y0, x1: width, y1 };
        let zone_areas = zone_bounds.windows(2).map(|b| rect(b[0], b[1])).collect();
        Lane { width, length, area: rect(0.0, length), zone_areas, zone_bounds, band }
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

    /// Reflect at the angle of incidence when in the edge band of zone `z` (V.A; chk_bnd_area).
    #[inline]
    pub fn reflect(&self, z: usize, x: f64, y: f64, h: &mut Heading) -> Edge {
        self.zone_areas[z].reflect(x, y, self.band, h)
    }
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
}

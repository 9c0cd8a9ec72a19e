//! A car's footprint against the world's bodies: the one clearance test
//! that the episode (its collision test and clearance) and the manoeuvre
//! planner (every check of a candidate move) share. A separating-axis
//! lower bound decides where it can; parry's exact distance decides the
//! rest.
//!
//! A low body (the kerb, [`Body::low`]) meets only the wheels: the body
//! overhangs it, as a car's bumpers and corners overhang a kerb some 12-15
//! cm high. Against it the footprint is the wheels' rectangle, from a tyre
//! radius behind the rear axle to a tyre radius ahead of the front one
//! (never beyond the body) and [`TYRE_INSET_M`] inside each side.

use parry2d_f64::math::{Pose as PPose, Rotation, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Cuboid;

use super::Body;
use crate::vehicle::VehicleSpec;

/// Tyre radius, metres: how far the wheels' rectangle reaches beyond each
/// axle (a passenger-car tyre of 0.6-0.7 m diameter).
pub const TYRE_RADIUS_M: f64 = 0.3;
/// How far the outer face of a tyre lies inside the body's side, metres.
pub const TYRE_INSET_M: f64 = 0.05;

/// The parry pose of a rectangle centred at `center` (metres) whose axis is
/// `axis`, the cosine and sine of its heading: exactly `PPose::new(..,
/// heading)` when `axis` is the heading's `sin_cos`, without computing it
/// again.
#[inline]
pub fn parry_pose(center: [f64; 2], axis: [f64; 2]) -> PPose {
    PPose::from_parts(
        Vector::new(center[0], center[1]),
        Rotation::from_cos_sin_unchecked(axis[0], axis[1]),
    )
}

/// A rectangle of the car: half length and width, and its centre's
/// distance ahead of the body centre along the heading.
#[derive(Debug, Clone)]
struct Rect {
    shape: Cuboid,
    half: [f64; 2],
    /// From the body centre to this rectangle's centre along the heading,
    /// metres.
    shift: f64,
}

/// The footprint of a car: the body's rectangle centred on the body
/// centre, and the wheels' rectangle inside it.
#[derive(Debug, Clone)]
pub struct Footprint {
    /// The body's rectangle as parry tests it.
    pub shape: Cuboid,
    /// Half length and half width of the body, metres.
    pub half: [f64; 2],
    /// Distance from the rear axle to the body centre along the heading,
    /// metres.
    pub center_offset: f64,
    wheels: Rect,
}

impl Footprint {
    /// The footprint of `vehicle`: its body (length × width, centred
    /// [`VehicleSpec::center_offset_m`] ahead of the rear axle) and its
    /// wheels.
    pub fn of(vehicle: &VehicleSpec) -> Self {
        let half = [0.5 * vehicle.length_m, 0.5 * vehicle.width_m];
        let center_offset = vehicle.center_offset_m();
        // The wheels' extent along the heading from the rear axle, inside
        // the body.
        let rear = (-TYRE_RADIUS_M).max(-vehicle.rear_overhang_m);
        let front = (vehicle.wheelbase_m + TYRE_RADIUS_M)
            .min(vehicle.length_m - vehicle.rear_overhang_m)
            .max(rear);
        let wheels_half = [
            0.5 * (front - rear),
            (half[1] - TYRE_INSET_M).max(0.5 * half[1]),
        ];
        Footprint {
            shape: Cuboid::new(Vector::new(half[0], half[1])),
            half,
            center_offset,
            wheels: Rect {
                shape: Cuboid::new(Vector::new(wheels_half[0], wheels_half[1])),
                half: wheels_half,
                shift: 0.5 * (front + rear) - center_offset,
            },
        }
    }

    /// Half length and half width of the wheels' rectangle, metres, and
    /// its centre's distance ahead of the body centre.
    pub fn wheels(&self) -> ([f64; 2], f64) {
        (self.wheels.half, self.wheels.shift)
    }

    /// The body centre (metres) of the car whose rear axle is at `(x, y)`
    /// (metres), its heading's sine and cosine `(s, c)`.
    #[inline]
    pub fn center(&self, x: f64, y: f64, (s, c): (f64, f64)) -> [f64; 2] {
        [x + self.center_offset * c, y + self.center_offset * s]
    }

    /// A lower bound of the distance (metres) from the footprint centred at
    /// `center` with unit axis `axis` (the heading's cosine and sine) to
    /// `body`: the separating-axis bound, zero where they may touch.
    #[inline]
    pub fn lower_bound(&self, body: &Body, center: [f64; 2], axis: [f64; 2]) -> f64 {
        if body.low {
            let w = &self.wheels;
            let c = [center[0] + w.shift * axis[0], center[1] + w.shift * axis[1]];
            body.shape.box_distance_lower_bound(c, axis, w.half)
        } else {
            body.shape.box_distance_lower_bound(center, axis, self.half)
        }
    }

    /// The rectangle that meets `body` and its parry pose, given the body
    /// rectangle's pose `at`.
    #[inline]
    fn against(&self, at: &PPose, body: &Body) -> (&Cuboid, PPose) {
        if body.low {
            let t = at.translation + at.rotation * Vector::new(self.wheels.shift, 0.0);
            (&self.wheels.shape, PPose::from_parts(t, at.rotation))
        } else {
            (&self.shape, *at)
        }
    }

    /// parry's distance (metres) from the footprint at `at` (the body
    /// rectangle's pose) to `body`; `None` where parry does not support
    /// the pair.
    #[inline]
    pub fn distance(&self, at: &PPose, body: &Body) -> Option<f64> {
        let (shape, at) = self.against(at, body);
        query::distance(&at, shape, &body.pose(), body.parry.as_ref())
            .ok()
            .map(|d| d.distance)
    }

    /// True when the footprint at `at` (the body rectangle's pose) overlaps
    /// `body` (parry's test; false where parry does not support the pair).
    #[inline]
    pub fn intersects(&self, at: &PPose, body: &Body) -> bool {
        let (shape, at) = self.against(at, body);
        query::intersection_test(&at, shape, &body.pose(), body.parry.as_ref())
            .map(|r| r.intersecting)
            .unwrap_or(false)
    }

    /// True when the footprint centred at `center` with axis `axis` keeps
    /// at least `margin_m` metres from `body`: the lower bound first, then
    /// parry's distance at the pose `at` gives (an unsupported pair counts
    /// as touching).
    #[inline]
    pub fn keeps(
        &self,
        body: &Body,
        center: [f64; 2],
        axis: [f64; 2],
        at: impl FnOnce() -> PPose,
        margin_m: f64,
    ) -> bool {
        self.lower_bound(body, center, axis) >= margin_m
            || self.distance(&at(), body).unwrap_or(0.0) >= margin_m
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::vehicle::preset;
    use crate::world::{embedded, World};

    #[test]
    fn the_bound_never_exceeds_the_distance_and_keeps_agrees_with_it() {
        let world = World::new(Arc::new(embedded("paper-static").unwrap()));
        assert!(
            world.bodies.iter().any(|b| b.low),
            "paper-static has a kerb"
        );
        let vehicle = preset("range-rover").unwrap();
        let fp = Footprint::of(&vehicle);
        let off = vehicle.center_offset_m();
        for k in 0..200 {
            let (x, y, h) = (
                2.0 + 0.08 * k as f64,
                5.2 + 0.03 * k as f64,
                0.03 * k as f64,
            );
            let (s, c) = f64::sin_cos(h);
            let center = fp.center(x, y, (s, c));
            assert_eq!(center, [x + off * c, y + off * s]);
            let at = PPose::new(Vector::new(center[0], center[1]), h);
            for body in &world.bodies {
                let d = fp.distance(&at, body).unwrap();
                assert!(fp.lower_bound(body, center, [c, s]) <= d + 1e-9);
                assert_eq!(fp.intersects(&at, body), d <= 0.0);
                for margin in [0.0, 0.05, 0.3] {
                    assert_eq!(fp.keeps(body, center, [c, s], || at, margin), d >= margin);
                }
            }
        }
    }

    #[test]
    fn the_kerb_meets_the_wheels_and_the_body_overhangs_it() {
        let world = World::new(Arc::new(embedded("paper-static").unwrap()));
        let kerb = world.bodies.iter().find(|b| b.low).unwrap();
        let wall = world
            .bodies
            .iter()
            .find(|b| (b.shape.bounding_box()[1] - 12.0).abs() < 1e-9)
            .unwrap();
        let vehicle = preset("range-rover").unwrap();
        let fp = Footprint::of(&vehicle);
        let ([wl, ww], shift) = fp.wheels();
        // The wheels' rectangle lies inside the body's.
        assert!(shift.abs() + wl <= fp.half[0] + 1e-12 && ww < fp.half[1]);
        assert!((2.0 * wl - (vehicle.wheelbase_m + 2.0 * TYRE_RADIUS_M)).abs() < 1e-12);
        assert_eq!(ww, fp.half[1] - TYRE_INSET_M);
        let kerb_y = world.scenario.slot.kerb_y_m;
        let body_meets = |at: &PPose, body: &Body| {
            query::intersection_test(at, &fp.shape, &body.pose(), body.parry.as_ref())
                .unwrap()
                .intersecting
        };
        // Backing out at 20°, the rear corner nearest the kerb 0.1 m over
        // it: the body overlaps the kerb, the wheels keep clear of it.
        let h: f64 = 0.35;
        let (s, c) = h.sin_cos();
        let corner_y = -vehicle.rear_overhang_m * s - 0.5 * vehicle.width_m * c;
        let center = fp.center(12.0, kerb_y - 0.1 - corner_y, (s, c));
        let at = PPose::new(Vector::new(center[0], center[1]), h);
        assert!(body_meets(&at, kerb));
        assert!(!fp.intersects(&at, kerb));
        assert!(fp.distance(&at, kerb).unwrap() > 0.1);
        // Parallel to it, the wheels 1 cm above it: clear; 2 cm into it: a
        // collision.
        for (above, hits) in [(0.01, false), (-0.02, true)] {
            let at = PPose::new(Vector::new(12.0 + shift, kerb_y + ww + above), 0.0);
            assert!(body_meets(&at, kerb));
            assert_eq!(fp.intersects(&at, kerb), hits);
        }
        // The upper wall is not low: the body's side 2 cm into it is a
        // collision.
        let at = PPose::new(Vector::new(12.0, 12.0 + 0.02 - fp.half[1]), 0.0);
        assert!(!wall.low && fp.intersects(&at, wall));
    }
}

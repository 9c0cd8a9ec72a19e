//! A car's footprint against the world's bodies: the one clearance test
//! that the episode (its collision test and clearance) and the manoeuvre
//! planner (every check of a candidate move) share. A separating-axis
//! lower bound decides where it can; parry's exact distance decides the
//! rest.

use parry2d_f64::math::{Pose as PPose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Cuboid;

use super::Body;

/// The footprint of a car: a rectangle centred on the body centre.
#[derive(Debug, Clone)]
pub struct Footprint {
    /// The rectangle as parry tests it.
    pub shape: Cuboid,
    /// Half length and half width, metres.
    pub half: [f64; 2],
    /// Distance from the rear axle to the body centre along the heading,
    /// metres.
    pub center_offset: f64,
}

impl Footprint {
    /// The footprint of a car `length_m` × `width_m` (metres) whose body
    /// centre is `center_offset_m` metres ahead of its rear axle.
    pub fn new(length_m: f64, width_m: f64, center_offset_m: f64) -> Self {
        let half = [0.5 * length_m, 0.5 * width_m];
        Footprint {
            shape: Cuboid::new(Vector::new(half[0], half[1])),
            half,
            center_offset: center_offset_m,
        }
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
        body.shape.box_distance_lower_bound(center, axis, self.half)
    }

    /// parry's distance (metres) from the footprint at `at` to `body`;
    /// `None` where parry does not support the pair.
    #[inline]
    pub fn distance(&self, at: &PPose, body: &Body) -> Option<f64> {
        query::distance(at, &self.shape, &body.pose(), body.parry.as_ref())
            .ok()
            .map(|d| d.distance)
    }

    /// True when the footprint at `at` overlaps `body` (parry's test; false
    /// where parry does not support the pair).
    #[inline]
    pub fn intersects(&self, at: &PPose, body: &Body) -> bool {
        query::intersection_test(at, &self.shape, &body.pose(), body.parry.as_ref())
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
    use crate::world::{embedded, World};

    #[test]
    fn the_bound_never_exceeds_the_distance_and_keeps_agrees_with_it() {
        let world = World::new(Arc::new(embedded("paper-static").unwrap()));
        let fp = Footprint::new(4.0, 1.8, 1.3);
        for k in 0..200 {
            let (x, y, h) = (
                2.0 + 0.08 * k as f64,
                6.0 + 0.02 * k as f64,
                0.03 * k as f64,
            );
            let (s, c) = f64::sin_cos(h);
            let center = fp.center(x, y, (s, c));
            assert_eq!(center, [x + 1.3 * c, y + 1.3 * s]);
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
}

//! The footprint against the world's bodies: the collision test and the
//! clearance of an episode's car (the bounds that let most bodies go
//! untested by parry, and parry's exact distance for the rest).

use parry2d_f64::math::Pose as PPose;

use crate::world::parry_pose;

use super::{Episode, PointBounds, BOUNDED_BODIES, BOUND_MARGIN_M};

impl Episode {
    /// The footprint's parry pose, its centre and the heading's sine and
    /// cosine.
    #[inline]
    pub(super) fn footprint_frame(&self) -> (PPose, [f64; 2], [f64; 2]) {
        let (s, co) = self.heading_sin_cos();
        let c = self.center_with(s, co);
        (parry_pose(c, [co, s]), c, [co, s])
    }

    /// A lower bound of the distance from the footprint (centre `c`, unit
    /// axis `axis`) to `body`, metres: the cheap one from the centre and the
    /// footprint's circumradius when it already exceeds `threshold`, else
    /// the separating-axis one.
    #[inline]
    pub(super) fn lower_bound(
        &self,
        body: &crate::world::Body,
        c: [f64; 2],
        axis: [f64; 2],
        threshold: f64,
    ) -> f64 {
        self.lower_bound_from(
            body,
            body.shape.point_distance_lower_bound(c),
            c,
            axis,
            threshold,
        )
    }

    /// [`lower_bound`](Self::lower_bound) given `point` =
    /// `body.shape.point_distance_lower_bound(c)`.
    #[inline]
    pub(super) fn lower_bound_from(
        &self,
        body: &crate::world::Body,
        point: f64,
        c: [f64; 2],
        axis: [f64; 2],
        threshold: f64,
    ) -> f64 {
        let [hl, hw] = self.footprint.half;
        let quick = point - (hl * hl + hw * hw).sqrt();
        if quick > threshold {
            return quick;
        }
        self.footprint.lower_bound(body, c, axis)
    }

    pub(super) fn colliding_body(&self) -> Option<usize> {
        self.colliding_body_except(&[])
    }

    /// The first active body that intersects the footprint, leaving out
    /// those whose index is flagged in `cleared` (known not to be reachable).
    pub(super) fn colliding_body_except(&self, cleared: &[bool]) -> Option<usize> {
        let (fp, c, axis) = self.footprint_frame();
        for (i, body) in self.world.bodies.iter().enumerate() {
            if !body.active || cleared.get(i).copied().unwrap_or(false) {
                continue;
            }
            // Clearly apart: parry could only agree.
            if self.lower_bound(body, c, axis, BOUND_MARGIN_M) > BOUND_MARGIN_M {
                continue;
            }
            if self.footprint.intersects(&fp, body) {
                return Some(i);
            }
        }
        None
    }

    /// parry's distance from the footprint at `fp` to `body`, if parry
    /// supports the pair.
    #[inline]
    pub(super) fn parry_distance(&self, fp: &PPose, body: &crate::world::Body) -> Option<f64> {
        self.footprint.distance(fp, body)
    }

    /// The smaller of `known` and the clearance (see
    /// [`clearance`](Self::clearance)), asking parry only about bodies whose
    /// lower bound does not already exceed the smallest distance so far:
    /// those cannot lower the result.
    pub(super) fn clearance_below(&self, known: f64) -> f64 {
        self.clearance_below_from(known, None)
    }

    /// [`clearance_below`](Self::clearance_below) reusing the point bounds
    /// that [`sense`](Self::sense) returned for the current pose and world
    /// (used only when their centre is the footprint's).
    pub(super) fn clearance_below_from(&self, known: f64, sensed: Option<&PointBounds>) -> f64 {
        let (fp, c, axis) = self.footprint_frame();
        let sensed = sensed.filter(|p| {
            p.center[0].to_bits() == c[0].to_bits() && p.center[1].to_bits() == c[1].to_bits()
        });
        // Bounds of the first bodies, kept for the second pass.
        let mut bounds = [f64::NEG_INFINITY; BOUNDED_BODIES];
        // The most promising body first, so that it prunes the others.
        let mut first = None;
        let mut first_bound = f64::INFINITY;
        for (i, body) in self.world.bodies.iter().enumerate() {
            if body.active {
                let threshold = known + BOUND_MARGIN_M;
                let lb = match sensed.and_then(|p| p.bounds.get(i)) {
                    Some(&point) => self.lower_bound_from(body, point, c, axis, threshold),
                    None => self.lower_bound(body, c, axis, threshold),
                };
                if let Some(b) = bounds.get_mut(i) {
                    *b = lb;
                }
                if lb < first_bound || first.is_none() {
                    first_bound = lb;
                    first = Some(i);
                }
            }
        }
        let Some(first) = first else { return known };
        if first_bound - BOUND_MARGIN_M > known {
            return known;
        }
        let mut best = known;
        if let Some(d) = self.parry_distance(&fp, &self.world.bodies[first]) {
            best = best.min(d);
        }
        for (i, body) in self.world.bodies.iter().enumerate() {
            if i == first || !body.active {
                continue;
            }
            let lb = match bounds.get(i) {
                Some(&b) => b,
                None => self.lower_bound(body, c, axis, known + BOUND_MARGIN_M),
            };
            if lb - BOUND_MARGIN_M > best {
                continue;
            }
            if let Some(d) = self.parry_distance(&fp, body) {
                best = best.min(d);
            }
        }
        best
    }

    /// Smallest distance from the footprint to any wall or obstacle, metres.
    pub fn clearance(&self) -> f64 {
        self.clearance_below(f64::INFINITY)
    }
}

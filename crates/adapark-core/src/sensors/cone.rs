//! Exact distance from a sensor to convex shapes inside its beam.
//!
//! A beam is the wedge of half-angle β (< 90°) around the sensor's axis. The
//! echo distance is the distance from the sensor to the nearest point of an
//! obstacle that lies inside the wedge: for a polygon, the nearest point of
//! each front-facing edge clipped to the wedge; for a disc, the nearest point
//! of the disc inside the wedge.

use crate::world::ConvexShape;

/// A sensor beam in world coordinates.
#[derive(Debug, Clone, Copy)]
pub struct Beam {
    /// Sensor position, metres.
    pub origin: [f64; 2],
    /// Unit vector of the right edge of the wedge (axis rotated by −β).
    pub right: [f64; 2],
    /// Unit vector of the left edge of the wedge (axis rotated by +β).
    pub left: [f64; 2],
    /// Unit axis.
    pub axis: [f64; 2],
}

impl Beam {
    /// The beam at `origin` (metres) pointing along `angle_rad` with half
    /// opening `half_angle_rad` (radians, below π/2).
    #[inline]
    pub fn new(origin: [f64; 2], angle_rad: f64, half_angle_rad: f64) -> Beam {
        Beam {
            origin,
            right: right_edge(angle_rad, half_angle_rad),
            left: left_edge(angle_rad, half_angle_rad),
            axis: unit(angle_rad),
        }
    }

    /// Distance to the nearest point of `shape` inside the wedge, metres, or
    /// `f64::INFINITY` when none is; 0 when the sensor is inside the shape.
    #[inline]
    pub fn distance_to(&self, shape: &ConvexShape) -> f64 {
        match shape {
            ConvexShape::Polygon {
                vertices, normals, ..
            } => self.distance_to_polygon(vertices, normals),
            ConvexShape::Circle { center, radius } => self.distance_to_circle(*center, *radius),
        }
    }

    fn distance_to_polygon(&self, vertices: &[[f64; 2]], normals: &[[f64; 2]]) -> f64 {
        nearest_front_edge(self.origin, vertices, normals, |rel, e| {
            self.edge_distance(rel, e)
        })
    }

    /// Distance to the nearest point inside the wedge of the front-facing
    /// edge from `rel` (its first vertex relative to the origin, metres)
    /// along `e` (metres), or `None` when no point of it is inside.
    #[inline]
    fn edge_distance(&self, rel: [f64; 2], e: [f64; 2]) -> Option<f64> {
        // Constraints cross(right, p) >= 0 and cross(p, left) >= 0 with
        // p(t) = rel + t e, linear in t.
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (c0, c1) in [
            right_terms(self.right, rel, e),
            left_terms(self.left, rel, e),
        ] {
            // c0 + c1 t >= 0
            if c1.abs() < PARALLEL {
                if c0 < 0.0 {
                    t0 = 1.0;
                    t1 = 0.0;
                }
            } else {
                let t = -c0 / c1;
                if c1 > 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        if t0 > t1 {
            return None;
        }
        let ee = e[0] * e[0] + e[1] * e[1];
        let t_star = if ee > 0.0 {
            projection(rel, e, ee).clamp(t0, t1)
        } else {
            t0
        };
        let p = [rel[0] + t_star * e[0], rel[1] + t_star * e[1]];
        // The wedge test above also admits the opposite wedge only when
        // β >= 90°; ahead-of-sensor check for safety.
        if dot(p, self.axis) < 0.0 {
            return None;
        }
        Some(norm(p))
    }

    fn distance_to_circle(&self, c: [f64; 2], r: f64) -> f64 {
        let rel = [c[0] - self.origin[0], c[1] - self.origin[1]];
        let d = (rel[0] * rel[0] + rel[1] * rel[1]).sqrt();
        if d <= r {
            return 0.0;
        }
        if cross(self.right, rel) >= 0.0 && cross(rel, self.left) >= 0.0 {
            return d - r;
        }
        // Otherwise the nearest point inside the wedge lies on an edge ray.
        let mut best = f64::INFINITY;
        for u in [self.right, self.left] {
            let along = rel[0] * u[0] + rel[1] * u[1];
            let perp2 = d * d - along * along;
            if along > 0.0 && perp2 <= r * r {
                best = best.min(along - (r * r - perp2).sqrt());
            }
        }
        best
    }
}

/// Relative error bound, per metre of the vectors involved, of the cheap
/// direction vectors of a [`SensorBeam`] against the exact ones of a
/// [`Beam`]. They differ by a few 1e-15 (a handful of roundings of angles
/// below 25 rad and of unit vectors); this is a thousand times that.
const DIRECTION_TOLERANCE: f64 = 1e-12;

/// Largest |angle| (radians) of a heading or a mount for which a
/// [`SensorBeam`] uses its cheap directions (within [`DIRECTION_TOLERANCE`]).
pub(crate) const CHEAP_ANGLE_LIMIT: f64 = 10.0;

/// Margin of the culls, metres: a polygon is skipped only when a lower bound
/// of its distance exceeds the limit by more than this, or all its vertices
/// lie this far outside one edge of the wedge by the cheap directions.
pub(crate) const CULL_MARGIN_M: f64 = 1e-9;

/// Outcome of the cheap evaluation of one edge.
enum Cheap {
    /// Certainly no point of the edge is inside the wedge.
    Skip,
    /// The exact distance, computed with the very operations of
    /// [`Beam::edge_distance`].
    Distance(f64),
    /// The nearest point lies on a wedge edge, so its exact distance needs
    /// that edge's exact direction; this is what it would be, within bounds.
    OnWedgeEdge(Pending),
    /// Too close to call: evaluate with the exact directions.
    Unsure,
}

/// An edge whose nearest point inside the wedge lies on a wedge edge, kept
/// until the reading is known to within the bounds of its distance: most
/// such edges are beaten by a nearer one, or lie beyond the range, and
/// never need the exact (trigonometric) direction.
#[derive(Debug, Clone, Copy)]
struct Pending {
    /// The edge's first vertex relative to the origin and the edge vector,
    /// metres.
    rel: [f64; 2],
    e: [f64; 2],
    /// 1: the nearest point lies on the right wedge edge, 2: on the left.
    source: u8,
    /// Bounds of the exact distance, metres; `upper` is infinite unless the
    /// point is certainly ahead of the sensor (the exact evaluation could
    /// otherwise drop it).
    lower: f64,
    upper: f64,
}

/// Edges a [`SensorBeam`] keeps pending at most; more are evaluated at once.
const PENDING_CAPACITY: usize = 8;

/// A clip bound of the parameter t on an edge: a constant (0 or 1, or the
/// empty interval's) or the root of a wedge-edge constraint.
#[derive(Clone, Copy)]
struct TBound {
    /// The value by the cheap directions.
    value: f64,
    /// Bound of its difference from the exact value.
    slack: f64,
    /// 0: constant (exact), 1: right edge, 2: left edge.
    source: u8,
}

impl TBound {
    const fn constant(value: f64) -> Self {
        TBound {
            value,
            slack: 0.0,
            source: 0,
        }
    }
    fn lo(&self) -> f64 {
        self.value - self.slack
    }
    fn hi(&self) -> f64 {
        self.value + self.slack
    }
}

/// The beam of one sensor for one reading, giving exactly the distances of
/// [`Beam::new`]`(origin, angle_rad, half_angle_rad)` at a fraction of the
/// cost: its wedge directions come from the mount's directions in the body
/// frame rotated by the heading (a few multiplications), and every decision
/// of the exact algorithm is taken with them only when the tolerance
/// [`DIRECTION_TOLERANCE`] cannot change it; a distance that depends on a
/// wedge edge (the nearest point lies on it) is computed with that edge's
/// exact direction, built on first use. Anything too close to call falls
/// back to the exact beam.
#[derive(Debug, Clone)]
pub(crate) struct SensorBeam {
    origin: [f64; 2],
    angle_rad: f64,
    half_angle_rad: f64,
    /// The cheap directions (right, left, axis) are within tolerance.
    cheap_ok: bool,
    cheap: [[f64; 2]; 3],
    exact: [Option<[f64; 2]>; 3],
    /// The pending edges, `pending[..pending_len]`.
    pending: [Option<Pending>; PENDING_CAPACITY],
    pending_len: usize,
    /// Least `upper` of the pending edges, metres.
    pending_upper: f64,
}

impl SensorBeam {
    /// The beam at `origin` (metres) along `angle_rad` with half opening
    /// `half_angle_rad`; `cheap` holds its right edge, left edge and axis by
    /// another computation, within [`DIRECTION_TOLERANCE`] of the exact ones
    /// (ignored, and the exact beam used throughout, when `None`).
    #[inline]
    pub(crate) fn new(
        origin: [f64; 2],
        angle_rad: f64,
        half_angle_rad: f64,
        cheap: Option<[[f64; 2]; 3]>,
    ) -> Self {
        SensorBeam {
            origin,
            angle_rad,
            half_angle_rad,
            cheap_ok: cheap.is_some(),
            cheap: cheap.unwrap_or([[0.0; 2]; 3]),
            exact: [None; 3],
            pending: [None; PENDING_CAPACITY],
            pending_len: 0,
            pending_upper: f64::INFINITY,
        }
    }

    /// Makes this the beam [`new`](Self::new) gives for these arguments,
    /// keeping the storage of the pending edges (none is pending after
    /// [`finish`](Self::finish), and entries past the count are never read),
    /// so that the readings of one array reuse one beam.
    #[inline]
    pub(crate) fn reset(
        &mut self,
        origin: [f64; 2],
        angle_rad: f64,
        half_angle_rad: f64,
        cheap: Option<[[f64; 2]; 3]>,
    ) {
        self.origin = origin;
        self.angle_rad = angle_rad;
        self.half_angle_rad = half_angle_rad;
        self.cheap_ok = cheap.is_some();
        self.cheap = cheap.unwrap_or([[0.0; 2]; 3]);
        self.exact = [None; 3];
        self.pending_len = 0;
        self.pending_upper = f64::INFINITY;
    }

    /// An upper bound of the least distance of the edges left pending by
    /// [`distance_to`](Self::distance_to), metres (infinite when none is
    /// certain to count).
    #[inline]
    pub(crate) fn pending_upper(&self) -> f64 {
        self.pending_upper
    }

    /// `best` lowered by the pending edges that can change the reading
    /// `clamp(best, .., max_range)`: `best` is the least distance returned by
    /// [`distance_to`](Self::distance_to) (metres), and the result is the
    /// least distance of every shape measured, exactly, unless both exceed
    /// `max_range` (then it is above `max_range` too). Edges whose lower
    /// bound exceeds the reading so far or `max_range` are never evaluated
    /// exactly; the rest are, nearest bound first.
    pub(crate) fn finish(&mut self, mut best: f64, max_range: f64) -> f64 {
        let len = std::mem::take(&mut self.pending_len).min(PENDING_CAPACITY);
        if len == 0 {
            return best;
        }
        self.pending_upper = f64::INFINITY;
        loop {
            let mut next: Option<(usize, Pending)> = None;
            for (k, p) in self.pending[..len].iter().enumerate() {
                if let Some(p) = *p {
                    if next.is_none_or(|(_, n)| p.lower < n.lower) {
                        next = Some((k, p));
                    }
                }
            }
            let Some((k, p)) = next else { break };
            // Beyond the reading so far, or beyond the range (clamped away):
            // so are the rest.
            if p.lower > least(best, max_range) {
                break;
            }
            self.pending[k] = None;
            if let Some(d) = self.on_wedge_edge(p.rel, p.e, p.source) {
                best = least(best, d);
            }
        }
        best
    }

    /// The exact direction `which` (0 right, 1 left, 2 axis), as [`Beam::new`]
    /// computes it.
    #[inline]
    fn exact_direction(&mut self, which: usize) -> [f64; 2] {
        match self.exact[which] {
            Some(d) => d,
            None => {
                let d = exact_direction(which, self.angle_rad, self.half_angle_rad);
                self.exact[which] = Some(d);
                d
            }
        }
    }

    /// The exact beam.
    fn beam(&mut self) -> Beam {
        Beam {
            origin: self.origin,
            right: self.exact_direction(0),
            left: self.exact_direction(1),
            axis: self.exact_direction(2),
        }
    }

    /// Exactly [`Beam::distance_to`], or `f64::INFINITY` for a polygon
    /// whose distance certainly exceeds `limit` (metres) or that certainly
    /// lies outside the wedge: such a body cannot lower a reading that is
    /// already `limit` or clamped to it. Except that the edges of a polygon
    /// whose nearest point lies on a wedge edge are left pending (see
    /// [`finish`](Self::finish), which gives the reading over every shape
    /// measured) unless the beam has no room for more.
    #[inline]
    pub(crate) fn distance_to(&mut self, shape: &ConvexShape, limit: f64) -> f64 {
        match shape {
            ConvexShape::Polygon {
                vertices, normals, ..
            } => self.distance_to_polygon(vertices, normals, limit),
            ConvexShape::Circle { center, radius } => self.distance_to_circle(*center, *radius),
        }
    }

    fn distance_to_polygon(
        &mut self,
        vertices: &[[f64; 2]],
        normals: &[[f64; 2]],
        limit: f64,
    ) -> f64 {
        // Boxes (four vertices) by one pass over the vertices instead of
        // three; the same decisions on the same values.
        if let (Ok(v4), Ok(n4)) = (
            <&[[f64; 2]; 4]>::try_from(vertices),
            <&[[f64; 2]; 4]>::try_from(normals),
        ) {
            return self.distance_to_small_polygon(v4, n4, limit);
        }
        let o = self.origin;
        // Culls: the signed distance beyond any edge line bounds the
        // distance from below (their largest is `point_distance_lower_bound`),
        // and a polygon with every vertex beyond one wedge edge reads nothing.
        let cutoff = limit + CULL_MARGIN_M;
        let mut lb = f64::NEG_INFINITY;
        for (a, nrm) in vertices.iter().zip(normals) {
            let beyond = -(nrm[0] * (a[0] - o[0]) + nrm[1] * (a[1] - o[1]));
            if beyond > cutoff {
                return f64::INFINITY;
            }
            lb = lb.max(beyond);
        }
        if self.cheap_ok && lb > CULL_MARGIN_M {
            let [right, left, _] = self.cheap;
            let (mut right_of, mut left_of) = (true, true);
            for a in vertices {
                let rel = [a[0] - o[0], a[1] - o[1]];
                right_of &= cross(right, rel) < -CULL_MARGIN_M;
                left_of &= cross(rel, left) < -CULL_MARGIN_M;
                if !(right_of || left_of) {
                    break;
                }
            }
            if right_of || left_of {
                return f64::INFINITY;
            }
        }
        // As `Beam::distance_to_polygon`, edge by edge.
        nearest_front_edge(o, vertices, normals, |rel, e| self.front_edge(rel, e))
    }

    /// [`distance_to_polygon`](Self::distance_to_polygon) for a polygon of
    /// `N` vertices, each vertex's offset from the sensor and its edge's
    /// facing value computed once (with the very operations of the general
    /// path, which computes them in each of its passes).
    #[inline]
    fn distance_to_small_polygon<const N: usize>(
        &mut self,
        vertices: &[[f64; 2]; N],
        normals: &[[f64; 2]; N],
        limit: f64,
    ) -> f64 {
        let o = self.origin;
        let cutoff = limit + CULL_MARGIN_M;
        let mut rels = [[0.0f64; 2]; N];
        let mut facing = [0.0f64; N];
        let mut lb = f64::NEG_INFINITY;
        for i in 0..N {
            let (a, nrm) = (vertices[i], normals[i]);
            let rel = [a[0] - o[0], a[1] - o[1]];
            let f = nrm[0] * rel[0] + nrm[1] * rel[1];
            let beyond = -f;
            if beyond > cutoff {
                return f64::INFINITY;
            }
            lb = lb.max(beyond);
            rels[i] = rel;
            facing[i] = f;
        }
        if self.cheap_ok && lb > CULL_MARGIN_M {
            let [right, left, _] = self.cheap;
            let (mut right_of, mut left_of) = (true, true);
            for rel in rels {
                right_of &= cross(right, rel) < -CULL_MARGIN_M;
                left_of &= cross(rel, left) < -CULL_MARGIN_M;
                if !(right_of || left_of) {
                    break;
                }
            }
            if right_of || left_of {
                return f64::INFINITY;
            }
        }
        // As `nearest_front_edge`.
        let mut best = f64::INFINITY;
        let mut inside = true;
        for i in 0..N {
            if facing[i] >= 0.0 {
                continue;
            }
            inside = false;
            let (a, b) = (vertices[i], vertices[(i + 1) % N]);
            if let Some(d) = self.front_edge(rels[i], [b[0] - a[0], b[1] - a[1]]) {
                best = least(best, d);
            }
        }
        if inside {
            0.0
        } else {
            best
        }
    }

    /// The distance of one front-facing edge as `distance_to_polygon`
    /// takes it, pending edges kept.
    #[inline(always)]
    fn front_edge(&mut self, rel: [f64; 2], e: [f64; 2]) -> Option<f64> {
        match self.cheap_edge(rel, e) {
            Cheap::Skip => None,
            Cheap::Distance(d) => Some(d),
            Cheap::OnWedgeEdge(p) => {
                if let Some(slot) = self.pending.get_mut(self.pending_len) {
                    *slot = Some(p);
                    self.pending_len += 1;
                    self.pending_upper = least(self.pending_upper, p.upper);
                    None
                } else {
                    self.on_wedge_edge(p.rel, p.e, p.source)
                }
            }
            Cheap::Unsure => self.beam().edge_distance(rel, e),
        }
    }

    /// [`Beam::edge_distance`] by the cheap directions where they certainly
    /// agree with the exact ones.
    #[inline]
    fn cheap_edge(&mut self, rel: [f64; 2], e: [f64; 2]) -> Cheap {
        if !self.cheap_ok {
            return Cheap::Unsure;
        }
        let tol_rel = DIRECTION_TOLERANCE * (rel[0].abs() + rel[1].abs());
        let tol_e = DIRECTION_TOLERANCE * (e[0].abs() + e[1].abs());
        // t0 = max(0, roots of lower bounds), t1 = min(1, roots of upper
        // bounds), each kept only when it is the extreme whatever the exact
        // roots within their slack.
        let mut t0 = TBound::constant(0.0);
        let mut t1 = TBound::constant(1.0);
        for source in [1u8, 2] {
            let (c0, c1) = if source == 1 {
                right_terms(self.cheap[0], rel, e)
            } else {
                left_terms(self.cheap[1], rel, e)
            };
            let a1 = c1.abs();
            if a1 - tol_e >= PARALLEL {
                let t = -c0 / c1;
                let b = TBound {
                    value: t,
                    slack: 2.0 * ((tol_rel + t.abs() * tol_e) / (a1 - tol_e) + 1e-15 * t.abs()),
                    source,
                };
                if c1 > 0.0 {
                    if b.lo() > t0.hi() {
                        t0 = b;
                    } else if b.hi() >= t0.lo() {
                        return Cheap::Unsure;
                    }
                } else if b.hi() < t1.lo() {
                    t1 = b;
                } else if b.lo() <= t1.hi() {
                    return Cheap::Unsure;
                }
            } else if a1 + tol_e < PARALLEL {
                // Parallel: the interval empties when the edge is outside.
                if c0 < -tol_rel {
                    return Cheap::Skip;
                }
                if c0 <= tol_rel {
                    return Cheap::Unsure;
                }
            } else {
                return Cheap::Unsure;
            }
        }
        if t0.lo() > t1.hi() {
            return Cheap::Skip;
        }
        if t0.hi() > t1.lo() {
            return Cheap::Unsure;
        }
        let ee = e[0] * e[0] + e[1] * e[1];
        if ee.is_nan() || ee <= 0.0 {
            return Cheap::Unsure;
        }
        // `clamp(proj, t0, t1)` as `f64::clamp` takes it.
        let proj = projection(rel, e, ee);
        let chosen = if proj < t0.lo() {
            t0
        } else if proj >= t0.hi() && proj <= t1.lo() {
            TBound::constant(proj)
        } else if proj > t1.hi() {
            t1
        } else {
            return Cheap::Unsure;
        };
        if chosen.source != 0 {
            // The point by the cheap root is within `slack · |e|` of the
            // exact one; the rest of `delta` covers rounding, 1e-12 of the
            // lengths involved where a few 1e-16 would do.
            let t = chosen.value;
            let p = [rel[0] + t * e[0], rel[1] + t * e[1]];
            let (abs_rel, abs_e) = (rel[0].abs() + rel[1].abs(), e[0].abs() + e[1].abs());
            let delta = chosen.slack * abs_e + 1e-12 * (1.0 + abs_rel + abs_e);
            let d = norm(p);
            // Certainly ahead, by the margin of the exact evaluation's test.
            let ahead = dot(p, self.cheap[2])
                > 2.0 * delta + 3.0 * DIRECTION_TOLERANCE * (1.0 + p[0].abs() + p[1].abs());
            return Cheap::OnWedgeEdge(Pending {
                rel,
                e,
                source: chosen.source,
                lower: d - delta,
                upper: if ahead { d + delta } else { f64::INFINITY },
            });
        }
        self.finish_edge(rel, e, chosen.value)
    }

    /// The distance of an edge whose nearest point inside the wedge lies on
    /// wedge edge `source` (1 right, 2 left), computed with that edge's
    /// exact direction, or `None` when the point is behind the sensor:
    /// exactly what [`Beam::edge_distance`] gives.
    ///
    /// Kept out of line: inlined into the reading loop, the compiler would
    /// evaluate the trigonometry of the exact directions speculatively, for
    /// edges that never need it.
    #[inline(never)]
    fn on_wedge_edge(&mut self, rel: [f64; 2], e: [f64; 2], source: u8) -> Option<f64> {
        let t_star = if source == 1 {
            let (c0, c1) = right_terms(self.exact_direction(0), rel, e);
            -c0 / c1
        } else {
            let (c0, c1) = left_terms(self.exact_direction(1), rel, e);
            -c0 / c1
        };
        match self.finish_edge(rel, e, t_star) {
            Cheap::Distance(d) => Some(d),
            _ => None,
        }
    }

    /// The point at the exact parameter `t_star` and its distance, or
    /// `Skip` when it is behind the sensor.
    #[inline]
    fn finish_edge(&mut self, rel: [f64; 2], e: [f64; 2], t_star: f64) -> Cheap {
        let p = [rel[0] + t_star * e[0], rel[1] + t_star * e[1]];
        let ahead = dot(p, self.cheap[2]);
        let tol_p = DIRECTION_TOLERANCE * (p[0].abs() + p[1].abs());
        let behind = if ahead >= tol_p {
            false
        } else if ahead < -tol_p {
            true
        } else {
            dot(p, self.exact_direction(2)) < 0.0
        };
        if behind {
            Cheap::Skip
        } else {
            Cheap::Distance(norm(p))
        }
    }

    fn distance_to_circle(&mut self, c: [f64; 2], r: f64) -> f64 {
        let rel = [c[0] - self.origin[0], c[1] - self.origin[1]];
        let d = (rel[0] * rel[0] + rel[1] * rel[1]).sqrt();
        if d <= r {
            return 0.0;
        }
        let tol = DIRECTION_TOLERANCE * (rel[0].abs() + rel[1].abs());
        if self.cheap_ok && cross(self.cheap[0], rel) > tol && cross(rel, self.cheap[1]) > tol {
            return d - r;
        }
        self.beam().distance_to_circle(c, r)
    }
}

/// The exact direction `which` (0 right edge, 1 left edge, 2 axis) of the
/// wedge at `angle_rad` with half opening `half_angle_rad`.
#[inline]
fn exact_direction(which: usize, angle_rad: f64, half_angle_rad: f64) -> [f64; 2] {
    match which {
        0 => right_edge(angle_rad, half_angle_rad),
        1 => left_edge(angle_rad, half_angle_rad),
        _ => unit(angle_rad),
    }
}

/// `acc.min(x)` for an accumulator `acc` that is not NaN, in one
/// instruction: `x` when it is below `acc`, else `acc` (so `acc` never
/// becomes NaN, and a NaN `x` is ignored as `f64::min` ignores it). Equal
/// values give `acc`, which `f64::min` may also give.
#[inline(always)]
pub(crate) fn least(acc: f64, x: f64) -> f64 {
    if x < acc {
        x
    } else {
        acc
    }
}

#[inline]
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline]
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

#[inline]
fn norm(p: [f64; 2]) -> f64 {
    (p[0] * p[0] + p[1] * p[1]).sqrt()
}

/// `|c1|` below this counts as an edge parallel to a wedge edge.
const PARALLEL: f64 = 1e-15;

/// The unit vector at `angle_rad`.
#[inline]
fn unit(angle_rad: f64) -> [f64; 2] {
    let (s, c) = angle_rad.sin_cos();
    [c, s]
}

/// The right edge of the wedge at `angle_rad` (axis rotated by −β).
#[inline]
fn right_edge(angle_rad: f64, half_angle_rad: f64) -> [f64; 2] {
    unit(angle_rad - half_angle_rad)
}

/// The left edge of the wedge at `angle_rad` (axis rotated by +β).
#[inline]
fn left_edge(angle_rad: f64, half_angle_rad: f64) -> [f64; 2] {
    unit(angle_rad + half_angle_rad)
}

/// `(c0, c1)` of the right-edge constraint `c0 + c1 t >= 0` on
/// `rel + t e`.
#[inline]
fn right_terms(right: [f64; 2], rel: [f64; 2], e: [f64; 2]) -> (f64, f64) {
    (cross(right, rel), cross(right, e))
}

/// `(c0, c1)` of the left-edge constraint.
#[inline]
fn left_terms(left: [f64; 2], rel: [f64; 2], e: [f64; 2]) -> (f64, f64) {
    (-cross(left, rel), -cross(left, e))
}

/// Parameter of the point of the line `rel + t e` nearest the origin.
#[inline]
fn projection(rel: [f64; 2], e: [f64; 2], ee: f64) -> f64 {
    -(rel[0] * e[0] + rel[1] * e[1]) / ee
}

/// The least of `edge(rel, e)` over the front-facing edges of a convex
/// polygon seen from `origin` (metres): `rel` is an edge's first vertex
/// relative to `origin`, `e` the edge vector. 0 when no edge faces the origin
/// (it is inside), infinity when `edge` finds nothing.
#[inline]
fn nearest_front_edge(
    origin: [f64; 2],
    vertices: &[[f64; 2]],
    normals: &[[f64; 2]],
    mut edge: impl FnMut([f64; 2], [f64; 2]) -> Option<f64>,
) -> f64 {
    let n = vertices.len();
    let mut best = f64::INFINITY;
    let mut inside = true;
    for (i, (&a, &nrm)) in vertices.iter().zip(normals).enumerate() {
        let rel = [a[0] - origin[0], a[1] - origin[1]];
        // Front-facing edges only: the sensor is on the outer side.
        if nrm[0] * rel[0] + nrm[1] * rel[1] >= 0.0 {
            continue;
        }
        inside = false;
        let b = if i + 1 < n {
            vertices[i + 1]
        } else {
            vertices[0]
        };
        if let Some(d) = edge(rel, [b[0] - a[0], b[1] - a[1]]) {
            best = best.min(d);
        }
    }
    if inside {
        0.0
    } else {
        best
    }
}

#[cfg(test)]
mod tests;

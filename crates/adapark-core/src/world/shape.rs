//! Obstacle shapes: the serde form and the convex geometry the sensors and
//! the collision test use (a non-convex polygon becomes several convex
//! parts, see [`ShapeSpec::convex_parts`]).

use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, SharedShape};
use serde::{Deserialize, Serialize};

use super::{decompose, ScenarioError};

/// Thinnest obstacle accepted, metres. Together with the collision
/// sub-step (see [`crate::sim::MAX_SUBSTEP_M`]) it rules out tunnelling.
pub const MIN_THICKNESS_M: f64 = 0.1;

/// Largest coordinate accepted anywhere in a scenario, metres.
pub const MAX_COORDINATE_M: f64 = 1000.0;

/// Most vertices accepted in one polygon.
pub const MAX_POLYGON_VERTICES: usize = 64;

/// The shape of an obstacle as written in a scenario file (metres, radians).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// A rectangle of `size` = [length along its own x, width], centred at
    /// `center`, rotated by `angle_rad` counter-clockwise.
    Box {
        /// Centre, metres.
        center: [f64; 2],
        /// Full extents [x, y] before rotation, metres.
        size: [f64; 2],
        /// Rotation, radians counter-clockwise.
        #[serde(default)]
        angle_rad: f64,
    },
    /// A disc.
    Circle {
        /// Centre, metres.
        center: [f64; 2],
        /// Radius, metres.
        radius: f64,
    },
    /// A simple polygon (its edges neither cross nor touch, no vertex
    /// repeated), convex or not, vertices in metres, in either orientation
    /// (made counter-clockwise when loaded); at most
    /// [`MAX_POLYGON_VERTICES`] vertices. Vertices on a straight line
    /// between their neighbours are dropped. A non-convex one (an L- or
    /// U-shaped building) is split into convex parts, see
    /// [`ShapeSpec::convex_parts`].
    ///
    /// Thickness, as drawn (never that of the parts): a convex polygon must
    /// be at least [`MIN_THICKNESS_M`] wide; a non-convex one must have,
    /// behind every edge, a convex piece of itself that holds the whole
    /// edge and reaches [`MIN_THICKNESS_M`] deep straight behind it, and no
    /// inward corner closer than [`MIN_THICKNESS_M`] to an edge it is not
    /// on, straight across the inside. An L or U with arms at least that
    /// thick passes.
    Polygon {
        /// Vertices, metres.
        points: Vec<[f64; 2]>,
    },
}

impl ShapeSpec {
    /// Checks sizes and coordinates; `path` names the field in errors.
    pub fn validate(&self, path: &str) -> Result<(), ScenarioError> {
        let coord = |p: [f64; 2], what: &str| -> Result<(), ScenarioError> {
            if !p[0].is_finite()
                || !p[1].is_finite()
                || p[0].abs() > MAX_COORDINATE_M
                || p[1].abs() > MAX_COORDINATE_M
            {
                return Err(ScenarioError::field(
                    format!("{path}.{what}"),
                    format!("must be finite and within ±{MAX_COORDINATE_M} m, got {p:?}"),
                ));
            }
            Ok(())
        };
        match self {
            ShapeSpec::Box {
                center,
                size,
                angle_rad,
            } => {
                coord(*center, "center")?;
                if !angle_rad.is_finite() {
                    return Err(ScenarioError::field(
                        format!("{path}.angle_rad"),
                        "must be finite".into(),
                    ));
                }
                for s in size {
                    if !s.is_finite() || *s < MIN_THICKNESS_M || *s > MAX_COORDINATE_M {
                        return Err(ScenarioError::field(
                            format!("{path}.size"),
                            format!("each side must be between {MIN_THICKNESS_M} and {MAX_COORDINATE_M} m, got {size:?}"),
                        ));
                    }
                }
            }
            ShapeSpec::Circle { center, radius } => {
                coord(*center, "center")?;
                if !radius.is_finite()
                    || *radius < 0.5 * MIN_THICKNESS_M
                    || *radius > MAX_COORDINATE_M
                {
                    return Err(ScenarioError::field(
                        format!("{path}.radius"),
                        format!(
                            "must be between {} and {MAX_COORDINATE_M} m, got {radius}",
                            0.5 * MIN_THICKNESS_M
                        ),
                    ));
                }
            }
            ShapeSpec::Polygon { points } => {
                if points.len() < 3 || points.len() > MAX_POLYGON_VERTICES {
                    return Err(ScenarioError::field(
                        format!("{path}.points"),
                        format!(
                            "needs 3 to {MAX_POLYGON_VERTICES} vertices, got {}",
                            points.len()
                        ),
                    ));
                }
                for (i, p) in points.iter().enumerate() {
                    coord(*p, &format!("points[{i}]"))?;
                }
                match ConvexShape::from_spec(self) {
                    // Convex, no straight corner: the rule as it always was.
                    Some(ConvexShape::Polygon { min_width, .. }) => {
                        if min_width < MIN_THICKNESS_M {
                            return Err(ScenarioError::field(
                                format!("{path}.points"),
                                format!("polygon is {min_width:.3} m thin; the minimum is {MIN_THICKNESS_M} m"),
                            ));
                        }
                    }
                    Some(ConvexShape::Circle { .. }) => {}
                    None => {
                        decompose::check(points).map_err(|flaw| {
                            ScenarioError::field(format!("{path}.points"), flaw.to_string())
                        })?;
                    }
                }
            }
        }
        Ok(())
    }

    /// The convex parts of the shape in world coordinates: the one
    /// [`ConvexShape::from_spec`] gives for a box, a disc or a convex
    /// polygon (bit for bit), else the exact convex decomposition of the
    /// polygon (parts that do not overlap and whose union is the polygon;
    /// method and thickness rule in the `decompose` module). Empty for a
    /// shape that [`validate`](Self::validate) rejects.
    pub fn convex_parts(&self) -> Vec<ConvexShape> {
        match (ConvexShape::from_spec(self), self) {
            (Some(shape), _) => vec![shape],
            (None, ShapeSpec::Polygon { points }) => {
                decompose::convex_parts(points).unwrap_or_default()
            }
            (None, _) => Vec::new(),
        }
    }

    /// The same shape moved by `offset` (metres).
    pub fn translated(&self, offset: [f64; 2]) -> ShapeSpec {
        let m = |p: [f64; 2]| [p[0] + offset[0], p[1] + offset[1]];
        match self {
            ShapeSpec::Box {
                center,
                size,
                angle_rad,
            } => ShapeSpec::Box {
                center: m(*center),
                size: *size,
                angle_rad: *angle_rad,
            },
            ShapeSpec::Circle { center, radius } => ShapeSpec::Circle {
                center: m(*center),
                radius: *radius,
            },
            ShapeSpec::Polygon { points } => ShapeSpec::Polygon {
                points: points.iter().map(|p| m(*p)).collect(),
            },
        }
    }

    /// A reference point of the shape (its centre or first vertex), metres.
    pub fn anchor(&self) -> [f64; 2] {
        match self {
            ShapeSpec::Box { center, .. } | ShapeSpec::Circle { center, .. } => *center,
            ShapeSpec::Polygon { points } => points.first().copied().unwrap_or([0.0, 0.0]),
        }
    }
}

/// A convex obstacle in world coordinates, ready for sensing and collision.
///
/// `repr(C)` with `center` and `radius` first in both variants: they sit
/// at the same place whatever the variant, so that
/// [`bounding_circle`](Self::bounding_circle), asked some forty times a
/// tick, is two loads without a branch.
#[derive(Debug, Clone)]
#[repr(C)]
pub enum ConvexShape {
    /// Counter-clockwise convex polygon.
    Polygon {
        /// Centre of the bounding circle, metres.
        center: [f64; 2],
        /// Radius of the bounding circle, metres.
        radius: f64,
        /// Vertices, counter-clockwise, metres.
        vertices: Vec<[f64; 2]>,
        /// Outward unit normal of the edge from vertex i to i+1.
        normals: Vec<[f64; 2]>,
        /// Smallest width across the polygon, metres.
        min_width: f64,
    },
    /// Disc.
    Circle {
        /// Centre, metres.
        center: [f64; 2],
        /// Radius, metres.
        radius: f64,
    },
}

impl ConvexShape {
    /// Builds the world geometry of a spec; `None` for a degenerate or
    /// non-convex polygon, or one with a straight corner (see
    /// [`ShapeSpec::convex_parts`] for those).
    pub fn from_spec(spec: &ShapeSpec) -> Option<ConvexShape> {
        match spec {
            ShapeSpec::Box {
                center,
                size,
                angle_rad,
            } => {
                let (s, c) = angle_rad.sin_cos();
                let (hx, hy) = (0.5 * size[0], 0.5 * size[1]);
                let corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
                    .map(|(x, y)| [center[0] + c * x - s * y, center[1] + s * x + c * y]);
                Self::polygon(corners.to_vec())
            }
            ShapeSpec::Circle { center, radius } => Some(ConvexShape::Circle {
                center: *center,
                radius: *radius,
            }),
            ShapeSpec::Polygon { points } => Self::polygon(points.clone()),
        }
    }

    /// The convex polygon of `vertices` (metres, either orientation);
    /// `None` unless every corner turns the same way by more than 1e-12 m²
    /// (edge cross product).
    pub(super) fn polygon(mut vertices: Vec<[f64; 2]>) -> Option<ConvexShape> {
        let n = vertices.len();
        if n < 3 {
            return None;
        }
        let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
            (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
        };
        let area2: f64 = (0..n)
            .map(|i| cross([0.0, 0.0], vertices[i], vertices[(i + 1) % n]))
            .sum();
        if area2.abs() < 1e-12 {
            return None;
        }
        if area2 < 0.0 {
            vertices.reverse();
        }
        for i in 0..n {
            if cross(vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]) <= 1e-12 {
                return None;
            }
        }
        let mut normals = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = (dx * dx + dy * dy).sqrt();
            normals.push([dy / len, -dx / len]);
        }
        let cx = vertices.iter().map(|v| v[0]).sum::<f64>() / n as f64;
        let cy = vertices.iter().map(|v| v[1]).sum::<f64>() / n as f64;
        let radius = vertices
            .iter()
            .map(|v| ((v[0] - cx).powi(2) + (v[1] - cy).powi(2)).sqrt())
            .fold(0.0, f64::max);
        // Width of a convex polygon: the smallest, over edges, of the
        // largest distance of a vertex behind that edge.
        let min_width = (0..n)
            .map(|i| {
                let a = vertices[i];
                vertices
                    .iter()
                    .map(|v| -((v[0] - a[0]) * normals[i][0] + (v[1] - a[1]) * normals[i][1]))
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        Some(ConvexShape::Polygon {
            vertices,
            normals,
            center: [cx, cy],
            radius,
            min_width,
        })
    }

    /// The axis-aligned box that bounds the shape: x min, y min, x max,
    /// y max, metres.
    pub fn bounding_box(&self) -> [f64; 4] {
        match self {
            ConvexShape::Polygon { vertices, .. } => vertices.iter().fold(
                [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ],
                |a, v| {
                    [
                        a[0].min(v[0]),
                        a[1].min(v[1]),
                        a[2].max(v[0]),
                        a[3].max(v[1]),
                    ]
                },
            ),
            ConvexShape::Circle { center, radius } => [
                center[0] - radius,
                center[1] - radius,
                center[0] + radius,
                center[1] + radius,
            ],
        }
    }

    /// Centre and radius of a circle that contains the shape, metres.
    #[inline]
    pub fn bounding_circle(&self) -> ([f64; 2], f64) {
        match self {
            ConvexShape::Polygon { center, radius, .. }
            | ConvexShape::Circle { center, radius } => (*center, *radius),
        }
    }

    /// A lower bound of the distance from `point` to the shape, metres:
    /// the largest signed distance of the point beyond an edge's line for a
    /// polygon, the distance to the disc for a circle. Zero or below when
    /// the point is inside.
    #[inline]
    pub fn point_distance_lower_bound(&self, point: [f64; 2]) -> f64 {
        match self {
            ConvexShape::Polygon {
                vertices, normals, ..
            } => {
                let mut best = f64::NEG_INFINITY;
                for (v, n) in vertices.iter().zip(normals) {
                    best = max(best, n[0] * (point[0] - v[0]) + n[1] * (point[1] - v[1]));
                }
                best
            }
            ConvexShape::Circle { center, radius } => {
                let (dx, dy) = (point[0] - center[0], point[1] - center[1]);
                (dx * dx + dy * dy).sqrt() - radius
            }
        }
    }

    /// For a polygon, [`point_distance_lower_bound`]
    /// (Self::point_distance_lower_bound)`(point)` (bit for bit, metres)
    /// with the outward unit normal of the first edge whose line gives it:
    /// from `point + w` the distance is at least `bound + normal · w`
    /// (less rounding), the signed distance beyond that same line. `None`
    /// for a circle.
    #[inline]
    pub fn nearest_edge_line(&self, point: [f64; 2]) -> Option<(f64, [f64; 2])> {
        match self {
            ConvexShape::Polygon {
                vertices, normals, ..
            } => {
                let mut best = f64::NEG_INFINITY;
                let mut normal = [0.0; 2];
                for (v, n) in vertices.iter().zip(normals) {
                    // As `max` in `point_distance_lower_bound`.
                    let beyond = n[0] * (point[0] - v[0]) + n[1] * (point[1] - v[1]);
                    if beyond > best {
                        best = beyond;
                        normal = *n;
                    }
                }
                Some((best, normal))
            }
            ConvexShape::Circle { .. } => None,
        }
    }

    /// A lower bound of the distance from the shape to the rectangle
    /// centred at `center` with unit x axis `axis` (`[cos, sin]` of its
    /// heading) and half extents `half` along its own x and y, metres; zero
    /// or below when they may overlap.
    ///
    /// For a polygon it is the largest separation along the separating-axis
    /// candidates (the polygon's edge normals and the rectangle's axes), for
    /// a circle the distance from the centre to the rectangle less the
    /// radius. Cheap enough to skip exact queries that cannot matter.
    #[inline]
    pub fn box_distance_lower_bound(
        &self,
        center: [f64; 2],
        axis: [f64; 2],
        half: [f64; 2],
    ) -> f64 {
        let (u, v) = (axis, [-axis[1], axis[0]]);
        match self {
            ConvexShape::Polygon {
                vertices, normals, ..
            } => {
                let mut best = f64::NEG_INFINITY;
                let (mut pmin, mut pmax) = (f64::INFINITY, f64::NEG_INFINITY);
                let (mut qmin, mut qmax) = (f64::INFINITY, f64::NEG_INFINITY);
                for (a, n) in vertices.iter().zip(normals) {
                    let rel = [a[0] - center[0], a[1] - center[1]];
                    // The rectangle's lowest point along the edge normal,
                    // beyond the edge's line.
                    let sep = -(n[0] * rel[0] + n[1] * rel[1])
                        - half[0] * (n[0] * u[0] + n[1] * u[1]).abs()
                        - half[1] * (n[0] * v[0] + n[1] * v[1]).abs();
                    best = max(best, sep);
                    // Vertex coordinates in the rectangle's frame.
                    let p = u[0] * rel[0] + u[1] * rel[1];
                    let q = v[0] * rel[0] + v[1] * rel[1];
                    pmin = min(pmin, p);
                    pmax = max(pmax, p);
                    qmin = min(qmin, q);
                    qmax = max(qmax, q);
                }
                let along = max(pmin, -pmax) - half[0];
                let across = max(qmin, -qmax) - half[1];
                max(best, max(along, across))
            }
            ConvexShape::Circle { center: c, radius } => {
                let rel = [c[0] - center[0], c[1] - center[1]];
                let p = max((u[0] * rel[0] + u[1] * rel[1]).abs() - half[0], 0.0);
                let q = max((v[0] * rel[0] + v[1] * rel[1]).abs() - half[1], 0.0);
                (p * p + q * q).sqrt() - radius
            }
        }
    }

    /// Moves the shape by `offset`, metres.
    pub fn translate(&mut self, offset: [f64; 2]) {
        match self {
            ConvexShape::Polygon {
                vertices, center, ..
            } => {
                for v in vertices.iter_mut() {
                    v[0] += offset[0];
                    v[1] += offset[1];
                }
                center[0] += offset[0];
                center[1] += offset[1];
            }
            ConvexShape::Circle { center, .. } => {
                center[0] += offset[0];
                center[1] += offset[1];
            }
        }
    }

    /// The parry2d shape and pose of this obstacle, for collision tests.
    pub fn to_parry(&self) -> (SharedShape, Pose) {
        match self {
            ConvexShape::Circle { center, radius } => (
                SharedShape::new(Ball::new(*radius)),
                Pose::translation(center[0], center[1]),
            ),
            ConvexShape::Polygon { vertices, .. } => {
                let pts: Vec<Vector> = vertices.iter().map(|v| Vector::new(v[0], v[1])).collect();
                match ConvexPolygon::from_convex_polyline(pts) {
                    Some(poly) => (SharedShape::new(poly), Pose::IDENTITY),
                    // Unreachable for validated shapes; a tiny cuboid keeps
                    // the caller total.
                    None => (
                        SharedShape::new(Cuboid::new(Vector::new(1e-3, 1e-3))),
                        Pose::translation(vertices[0][0], vertices[0][1]),
                    ),
                }
            }
        }
    }
}

/// Larger of two finite numbers (no NaN handling, unlike `f64::max`).
#[inline]
fn max(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// Smaller of two finite numbers.
#[inline]
fn min(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_edge_line_bounds_the_distance_from_moved_points() {
        let shape = ConvexShape::from_spec(&ShapeSpec::Polygon {
            points: vec![[0.0, 0.0], [4.0, -1.0], [5.0, 2.0], [1.0, 3.0]],
        })
        .unwrap();
        let mut unit = crate::testing::uniform(5);
        let mut rnd = || unit() * 20.0 - 10.0;
        for _ in 0..2000 {
            let p = [rnd(), rnd()];
            let (bound, n) = shape.nearest_edge_line(p).unwrap();
            let want = shape.point_distance_lower_bound(p);
            assert_eq!(bound.to_bits(), want.to_bits());
            assert!((n[0].hypot(n[1]) - 1.0).abs() < 1e-12);
            // From a moved point, at least the signed distance beyond the
            // same line, which bounds its own lower bound from below.
            let w = [rnd() * 0.3, rnd() * 0.3];
            let moved = shape.point_distance_lower_bound([p[0] + w[0], p[1] + w[1]]);
            assert!(bound + n[0] * w[0] + n[1] * w[1] <= moved + 1e-12);
        }
        let disc = ConvexShape::Circle {
            center: [0.0, 0.0],
            radius: 1.0,
        };
        assert_eq!(disc.nearest_edge_line([3.0, 0.0]), None);
    }

    #[test]
    fn box_becomes_ccw_polygon() {
        let s = ConvexShape::from_spec(&ShapeSpec::Box {
            center: [1.0, 2.0],
            size: [2.0, 1.0],
            angle_rad: 0.0,
        })
        .unwrap();
        match s {
            ConvexShape::Polygon {
                vertices,
                normals,
                min_width,
                radius,
                ..
            } => {
                assert_eq!(vertices[0], [0.0, 1.5]);
                assert_eq!(normals[0], [0.0, -1.0]);
                assert!((min_width - 1.0).abs() < 1e-12);
                assert!((radius - 1.25f64.sqrt()).abs() < 1e-12);
            }
            ConvexShape::Circle { .. } => panic!("expected polygon"),
        }
    }

    #[test]
    fn lower_bounds_never_exceed_the_distance() {
        // Dense boundary sampling gives an upper bound of the true distance.
        let mut rnd = crate::testing::uniform(99);
        for i in 0..300 {
            let shape = if i % 3 == 0 {
                ConvexShape::Circle {
                    center: [rnd() * 8.0 - 4.0, rnd() * 8.0 - 4.0],
                    radius: 0.1 + rnd(),
                }
            } else {
                ConvexShape::from_spec(&ShapeSpec::Box {
                    center: [rnd() * 8.0 - 4.0, rnd() * 8.0 - 4.0],
                    size: [0.2 + rnd() * 3.0, 0.2 + rnd() * 3.0],
                    angle_rad: rnd() * 3.0,
                })
                .unwrap()
            };
            let boundary: Vec<[f64; 2]> = match &shape {
                ConvexShape::Polygon { vertices, .. } => (0..vertices.len())
                    .flat_map(|k| {
                        let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
                        (0..200).map(move |j| {
                            let t = f64::from(j) / 200.0;
                            [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
                        })
                    })
                    .collect(),
                ConvexShape::Circle { center, radius } => (0..800)
                    .map(|j| {
                        let (s, c) = (f64::from(j) * std::f64::consts::TAU / 800.0).sin_cos();
                        [center[0] + radius * c, center[1] + radius * s]
                    })
                    .collect(),
            };
            let point = [rnd() * 10.0 - 5.0, rnd() * 10.0 - 5.0];
            let lb = shape.point_distance_lower_bound(point);
            let near = boundary
                .iter()
                .map(|p| (p[0] - point[0]).hypot(p[1] - point[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(lb <= near + 1e-12, "point: {lb} > {near}");
            let (angle, half) = (rnd() * 6.0, [0.2 + rnd() * 2.5, 0.2 + rnd()]);
            let axis = [angle.cos(), angle.sin()];
            let lb = shape.box_distance_lower_bound(point, axis, half);
            // Distance from the rectangle to the sampled boundary.
            let to_box = |p: &[f64; 2]| {
                let rel = [p[0] - point[0], p[1] - point[1]];
                let x = (axis[0] * rel[0] + axis[1] * rel[1]).abs() - half[0];
                let y = (-axis[1] * rel[0] + axis[0] * rel[1]).abs() - half[1];
                x.max(0.0).hypot(y.max(0.0))
            };
            let near = boundary.iter().map(to_box).fold(f64::INFINITY, f64::min);
            assert!(lb <= near + 1e-12, "box: {lb} > {near}");
            if near > 0.0 {
                // Not everything is pruned: a far shape has a positive bound.
                assert!(lb > 0.0 || near < 3.0, "weak bound {lb} for {near}");
            }
        }
    }

    #[test]
    fn rejects_bad_shapes() {
        let thin = ShapeSpec::Box {
            center: [0.0, 0.0],
            size: [2.0, 0.01],
            angle_rad: 0.0,
        };
        assert!(thin
            .validate("obstacles[0].shape")
            .unwrap_err()
            .to_string()
            .contains("obstacles[0].shape.size"));
        // A notch leaving 0.2 m of material behind the bottom edge passes;
        // one leaving 0.05 m does not.
        let concave = ShapeSpec::Polygon {
            points: vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.2], [2.0, 2.0], [0.0, 2.0]],
        };
        assert!(concave.validate("p").is_ok());
        assert_eq!(concave.convex_parts().len(), 2);
        let notched = ShapeSpec::Polygon {
            points: vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.05], [2.0, 2.0], [0.0, 2.0]],
        };
        let e = notched
            .validate("obstacles[1].shape")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("obstacles[1].shape.points") && e.contains("thin"),
            "{e}"
        );
        let bow = ShapeSpec::Polygon {
            points: vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]],
        };
        let e = bow.validate("obstacles[2].shape").unwrap_err().to_string();
        assert!(
            e.contains("obstacles[2].shape.points") && e.contains("simple"),
            "{e}"
        );
        assert!(bow.convex_parts().is_empty());
        let repeated = ShapeSpec::Polygon {
            points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        };
        let e = repeated.validate("o.shape").unwrap_err().to_string();
        assert!(e.contains("o.shape.points") && e.contains("repeat"), "{e}");
        let nan = ShapeSpec::Circle {
            center: [f64::NAN, 0.0],
            radius: 1.0,
        };
        assert!(nan.validate("p").is_err());
        let cw = ShapeSpec::Polygon {
            points: vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]],
        };
        assert!(cw.validate("p").is_ok());
    }
}

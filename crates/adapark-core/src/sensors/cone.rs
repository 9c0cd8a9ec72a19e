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
        let (s, c) = angle_rad.sin_cos();
        let (sr, cr) = (angle_rad - half_angle_rad).sin_cos();
        let (sl, cl) = (angle_rad + half_angle_rad).sin_cos();
        Beam {
            origin,
            right: [cr, sr],
            left: [cl, sl],
            axis: [c, s],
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
        let o = self.origin;
        let n = vertices.len();
        let mut best = f64::INFINITY;
        let mut inside = true;
        for (i, (&a, &nrm)) in vertices.iter().zip(normals).enumerate() {
            let rel = [a[0] - o[0], a[1] - o[1]];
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
            let e = [b[0] - a[0], b[1] - a[1]];
            // Constraints cross(right, p) >= 0 and cross(p, left) >= 0 with
            // p(t) = rel + t e, linear in t.
            let (mut t0, mut t1) = (0.0f64, 1.0f64);
            for (c0, c1) in [
                (cross(self.right, rel), cross(self.right, e)),
                (-cross(self.left, rel), -cross(self.left, e)),
            ] {
                // c0 + c1 t >= 0
                if c1.abs() < 1e-15 {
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
                continue;
            }
            let ee = e[0] * e[0] + e[1] * e[1];
            let t_star = if ee > 0.0 {
                (-(rel[0] * e[0] + rel[1] * e[1]) / ee).clamp(t0, t1)
            } else {
                t0
            };
            let p = [rel[0] + t_star * e[0], rel[1] + t_star * e[1]];
            // The wedge test above also admits the opposite wedge only when
            // β >= 90°; ahead-of-sensor check for safety.
            if p[0] * self.axis[0] + p[1] * self.axis[1] < 0.0 {
                continue;
            }
            best = best.min((p[0] * p[0] + p[1] * p[1]).sqrt());
        }
        if inside {
            0.0
        } else {
            best
        }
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

#[inline]
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::ShapeSpec;

    fn square(cx: f64, cy: f64) -> ConvexShape {
        ConvexShape::from_spec(&ShapeSpec::Box {
            center: [cx, cy],
            size: [1.0, 1.0],
            angle_rad: 0.0,
        })
        .unwrap()
    }

    #[test]
    fn straight_ahead_and_outside_the_beam() {
        let beam = Beam::new([0.0, 0.0], 0.0, 0.26);
        assert!((beam.distance_to(&square(3.5, 0.0)) - 3.0).abs() < 1e-12);
        assert_eq!(beam.distance_to(&square(-3.5, 0.0)), f64::INFINITY);
        assert_eq!(beam.distance_to(&square(0.0, 4.0)), f64::INFINITY);
        assert_eq!(beam.distance_to(&square(0.2, 0.0)), 0.0);
    }

    #[test]
    fn edge_of_the_beam_sees_an_offset_box() {
        // Box whose nearest corner is off-axis but inside a 30° half-angle.
        let beam = Beam::new([0.0, 0.0], 0.0, 30f64.to_radians());
        let d = beam.distance_to(&square(3.5, 1.6));
        // Nearest visible point: on the left wedge edge or the near face.
        assert!(d > 3.0 && d < 3.6, "{d}");
        let narrow = Beam::new([0.0, 0.0], 0.0, 5f64.to_radians());
        assert_eq!(narrow.distance_to(&square(3.5, 1.6)), f64::INFINITY);
    }

    #[test]
    fn brute_force_agrees() {
        // Compare with a dense fan of rays against boxes at random places.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64)
        };
        for _ in 0..200 {
            let shape = ConvexShape::from_spec(&ShapeSpec::Box {
                center: [rnd() * 8.0 - 4.0, rnd() * 8.0 - 4.0],
                size: [0.2 + rnd() * 2.0, 0.2 + rnd() * 2.0],
                angle_rad: rnd() * 3.0,
            })
            .unwrap();
            let angle = rnd() * std::f64::consts::TAU;
            let half = 0.05 + rnd() * 0.6;
            let beam = Beam::new([0.0, 0.0], angle, half);
            let exact = beam.distance_to(&shape);
            let mut brute = f64::INFINITY;
            for k in 0..=2000 {
                let a = angle - half + 2.0 * half * k as f64 / 2000.0;
                let (s, c) = a.sin_cos();
                let mut r = 0.0;
                while r < 12.0 {
                    let p = [r * c, r * s];
                    let inside = match &shape {
                        ConvexShape::Polygon {
                            vertices, normals, ..
                        } => vertices
                            .iter()
                            .zip(normals)
                            .all(|(v, n)| (p[0] - v[0]) * n[0] + (p[1] - v[1]) * n[1] <= 0.0),
                        ConvexShape::Circle { .. } => false,
                    };
                    if inside {
                        brute = brute.min(r);
                        break;
                    }
                    r += 0.002;
                }
            }
            if exact.is_finite() || brute.is_finite() {
                assert!((exact - brute).abs() < 0.01, "exact {exact} brute {brute}");
            }
        }
    }

    #[test]
    fn circle_inside_and_beside_the_beam() {
        let beam = Beam::new([0.0, 0.0], 0.0, 0.3);
        let c = ConvexShape::Circle {
            center: [3.0, 0.0],
            radius: 0.5,
        };
        assert!((beam.distance_to(&c) - 2.5).abs() < 1e-12);
        let c = ConvexShape::Circle {
            center: [3.0, 1.3],
            radius: 0.5,
        };
        let d = beam.distance_to(&c);
        assert!(d.is_finite() && d > 2.5);
        let c = ConvexShape::Circle {
            center: [0.0, 3.0],
            radius: 0.5,
        };
        assert_eq!(beam.distance_to(&c), f64::INFINITY);
    }
}

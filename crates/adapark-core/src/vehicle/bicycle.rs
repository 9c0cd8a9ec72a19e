//! Kinematic bicycle model with the rear axle as reference point.

use serde::{Deserialize, Serialize};

/// Planar pose: position of the rear-axle centre (metres) and heading
/// (radians, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// x position, metres.
    pub x: f64,
    /// y position, metres.
    pub y: f64,
    /// Heading, radians, counter-clockwise from the +x axis.
    pub heading: f64,
}

/// Advances a pose along the arc driven at constant speed and steering angle.
///
/// `speed_m_s` is signed (negative in reverse), `steer_rad` is the virtual
/// front-wheel angle (positive turns left), `wheelbase_m` in metres and
/// `dt_s` in seconds. The integration is exact for the kinematic model: the
/// rear axle moves on a circle of curvature tan(δ)/wheelbase, or on a
/// straight line when the curvature is below 1e-9 1/m.
#[inline]
pub fn advance(pose: Pose, speed_m_s: f64, steer_rad: f64, wheelbase_m: f64, dt_s: f64) -> Pose {
    drive(pose, speed_m_s * dt_s, steer_rad.tan() / wheelbase_m)
}

/// The rear-axle pose after driving `signed_m` metres (negative in reverse)
/// on an arc of signed `curvature` (1/metres, positive left; a straight
/// below 1e-9) from `pose`: the arc of [`advance`].
#[inline]
pub fn drive(pose: Pose, signed_m: f64, curvature: f64) -> Pose {
    drive_with(pose, pose.heading.sin_cos(), signed_m, curvature).0
}

/// [`drive`] given the sine and cosine of `pose.heading` (`sc0`, as
/// `f64::sin_cos` gives them), also returning the sine and cosine of the
/// end pose's heading: bit for bit what `sin_cos` would give for it, so a
/// caller driving many distances from one pose, or checking the end pose,
/// computes each only once.
#[inline]
pub fn drive_with(
    pose: Pose,
    sc0: (f64, f64),
    signed_m: f64,
    curvature: f64,
) -> (Pose, (f64, f64)) {
    let (s0, c0) = sc0;
    if curvature.abs() < 1e-9 {
        return (
            Pose {
                x: pose.x + signed_m * c0,
                y: pose.y + signed_m * s0,
                heading: pose.heading,
            },
            sc0,
        );
    }
    let heading = pose.heading + signed_m * curvature;
    let (s1, c1) = heading.sin_cos();
    let wrapped = wrap_angle(heading);
    // The wrapped heading is the same number unless it was out of range.
    let sc1 = if wrapped.to_bits() == heading.to_bits() {
        (s1, c1)
    } else {
        wrapped.sin_cos()
    };
    (
        Pose {
            x: pose.x + (s1 - s0) / curvature,
            y: pose.y + (c0 - c1) / curvature,
            heading: wrapped,
        },
        sc1,
    )
}

/// Wraps an angle into (−π, π], radians.
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::PI;
    // In range already: `%` would give the angle back unchanged.
    if angle > -PI && angle <= PI {
        return angle;
    }
    let mut a = angle % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_line_forward_and_reverse() {
        let p = advance(Pose::default(), 2.0, 0.0, 2.5, 0.5);
        assert!((p.x - 1.0).abs() < 1e-12 && p.y.abs() < 1e-12);
        let p = advance(Pose::default(), -2.0, 0.0, 2.5, 0.5);
        assert!((p.x + 1.0).abs() < 1e-12);
    }

    #[test]
    fn arc_matches_many_small_steps() {
        let start = Pose {
            x: 1.0,
            y: 2.0,
            heading: 0.3,
        };
        let exact = advance(start, 1.5, 0.4, 2.6, 1.0);
        let mut p = start;
        let n = 100_000;
        for _ in 0..n {
            let (s, c) = p.heading.sin_cos();
            let v = 1.5;
            let dt = 1.0 / n as f64;
            p.x += v * c * dt;
            p.y += v * s * dt;
            p.heading += v * 0.4f64.tan() / 2.6 * dt;
        }
        assert!((exact.x - p.x).abs() < 1e-4);
        assert!((exact.y - p.y).abs() < 1e-4);
        assert!((exact.heading - p.heading).abs() < 1e-6);
    }

    #[test]
    fn full_circle_returns_home() {
        let wb = 2.5;
        let delta: f64 = 0.5;
        let radius = wb / delta.tan();
        let circumference = 2.0 * std::f64::consts::PI * radius;
        let p = advance(Pose::default(), circumference, delta, wb, 1.0);
        assert!(p.x.abs() < 1e-9 && p.y.abs() < 1e-9);
        // Reverse with left lock turns clockwise.
        let q = advance(Pose::default(), -1.0, delta, wb, 0.1);
        assert!(q.heading < 0.0);
    }

    #[test]
    fn wrap_angle_range() {
        use std::f64::consts::PI;
        for a in [-10.0, -PI, 0.0, PI, 3.5, 100.0] {
            let w = wrap_angle(a);
            assert!(w > -PI - 1e-12 && w <= PI + 1e-12);
            assert!(
                ((a - w) / (2.0 * PI)).fract().abs() < 1e-9
                    || ((a - w) / (2.0 * PI)).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}

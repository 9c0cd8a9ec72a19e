//! Unit tests of the exact and cheap beam distances of `cone.rs`.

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
    let mut rnd = crate::testing::uniform(12345);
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

/// The cheap directions as the sensor array makes them: body-frame
/// directions rotated by the heading.
fn cheap_directions(heading: f64, mount: f64, half: f64) -> [[f64; 2]; 3] {
    let (s, c) = heading.sin_cos();
    let rot = |a: f64| {
        let (sa, ca) = a.sin_cos();
        [c * ca - s * sa, s * ca + c * sa]
    };
    [rot(mount - half), rot(mount + half), rot(mount)]
}

#[test]
fn sensor_beam_is_the_exact_beam_bit_for_bit() {
    let mut rnd = crate::testing::uniform(424242);
    let mounts = [0.0, 0.5, -1.0, 1.5, 3.0, -2.6];
    let (mut finite, mut on_edge) = (0, 0);
    for i in 0..40_000 {
        let heading = (rnd() - 0.5) * 2.0 * std::f64::consts::PI;
        let mount = mounts[i % mounts.len()];
        let half = 0.05 + rnd() * 0.5;
        let origin = [rnd() * 10.0, rnd() * 10.0];
        let angle = heading + mount;
        let exact = Beam::new(origin, angle, half);
        // Boxes placed along the wedge edges and the axis, some of them
        // aligned with an edge, so that nearest points often lie on a
        // wedge edge or close to the decisions' thresholds.
        // One case in five behind the sensor instead.
        let behind = if i % 5 == 4 {
            std::f64::consts::PI
        } else {
            0.0
        };
        let along = [angle - half, angle + half, angle][i % 3] + behind;
        let r = 0.3 + rnd() * 6.0;
        let center = [origin[0] + r * along.cos(), origin[1] + r * along.sin()];
        let box_angle = if i % 4 == 0 { along } else { rnd() * 3.0 };
        let shape = if i % 7 == 0 {
            ConvexShape::Circle {
                center,
                radius: 0.05 + rnd(),
            }
        } else if i % 7 == 3 {
            // Polygons of 3 to 6 vertices: the general path and the
            // four-vertex one without a box's symmetry.
            let k = 3 + (i / 7) % 4;
            let (size, turn) = (0.1 + rnd() * 2.0, rnd() * 3.0);
            let points = (0..k)
                .map(|j| {
                    let a = turn + std::f64::consts::TAU * j as f64 / k as f64;
                    let r = size * (0.6 + 0.4 * rnd());
                    [center[0] + r * a.cos(), center[1] + r * a.sin()]
                })
                .collect();
            ConvexShape::from_spec(&ShapeSpec::Polygon { points }).unwrap()
        } else {
            ConvexShape::from_spec(&ShapeSpec::Box {
                center,
                size: [0.1 + rnd() * 4.0, 0.1 + rnd() * 2.0],
                angle_rad: box_angle,
            })
            .unwrap()
        };
        let want = exact.distance_to(&shape);
        let cheap = Some(cheap_directions(heading, mount, half));
        let mut beam = SensorBeam::new(origin, angle, half, cheap);
        let limit = if i % 2 == 0 { f64::INFINITY } else { r };
        let got = beam.distance_to(&shape, limit);
        let got = beam.finish(got, limit);
        if want < limit {
            assert_eq!(got.to_bits(), want.to_bits(), "case {i}: {got} vs {want}");
        } else {
            assert!(got >= limit, "case {i}: {got} below the limit {limit}");
        }
        // Without cheap directions it is the exact beam throughout.
        let mut plain = SensorBeam::new(origin, angle, half, None);
        let got = plain.distance_to(&shape, f64::INFINITY);
        assert_eq!(plain.pending_upper(), f64::INFINITY);
        let got = plain.finish(got, f64::INFINITY);
        assert_eq!(got.to_bits(), want.to_bits(), "case {i} (exact)");
        if want.is_finite() {
            finite += 1;
            on_edge += usize::from(beam.exact[0].is_some() || beam.exact[1].is_some());
        }
    }
    // The cases do exercise both kinds of nearest point.
    assert!(finite > 10_000 && on_edge > 2_000, "{finite} {on_edge}");
}

#[test]
fn pending_edges_beyond_the_reading_need_no_trigonometry() {
    // A wall parallel to the axis, 1.5 m to the right: the nearest point
    // inside the 15° wedge lies on its right edge, 1.5 / sin 15° ≈ 5.8 m
    // away.
    let half = 15f64.to_radians();
    let wall = ConvexShape::from_spec(&ShapeSpec::Box {
        center: [10.0, -1.6],
        size: [20.0, 0.2],
        angle_rad: 0.0,
    })
    .unwrap();
    let want = Beam::new([0.0, 0.0], 0.0, half).distance_to(&wall);
    assert!((want - 1.5 / half.sin()).abs() < 1e-9, "{want}");
    let beam = || {
        SensorBeam::new(
            [0.0, 0.0],
            0.0,
            half,
            Some(cheap_directions(0.0, 0.0, half)),
        )
    };

    // Within range: resolved exactly, with the exact right edge.
    let mut b = beam();
    let d = b.distance_to(&wall, f64::INFINITY);
    assert_eq!(d, f64::INFINITY, "left pending");
    assert!(b.pending_upper() >= want && b.pending_upper() < want + 1e-6);
    assert_eq!(b.finish(d, 10.0).to_bits(), want.to_bits());
    assert!(b.exact[0].is_some());

    // Beyond a 5 m range, or beyond a nearer reading: never evaluated.
    for (best, range) in [(f64::INFINITY, 5.0), (2.0, 10.0)] {
        let mut b = beam();
        let d = b.distance_to(&wall, f64::INFINITY).min(best);
        let got = b.finish(d, range);
        assert!(got >= range.min(best), "{got}");
        assert_eq!(got.clamp(0.15, range), best.clamp(0.15, range));
        assert!(b.exact.iter().all(Option::is_none));
    }
}

#[test]
fn least_is_f64_min_for_an_accumulator_that_is_not_nan() {
    let values = [
        f64::NEG_INFINITY,
        -3.5,
        -1e-300,
        1e-300,
        0.15,
        2.0,
        5.0,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
    ];
    for acc in values.into_iter().filter(|a| !a.is_nan()) {
        for x in values {
            let got = least(acc, x);
            assert_eq!(got.to_bits(), acc.min(x).to_bits(), "{acc} {x}");
            assert!(!got.is_nan());
        }
    }
    // A tie of zeros keeps the accumulator.
    assert_eq!(least(0.0, -0.0).to_bits(), 0.0f64.to_bits());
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

//! The 12-sensor array against known geometry.

use std::sync::Arc;

use adapark_core::sensors::{group_distances, SensorConfig, UltrasonicArray};
use adapark_core::vehicle::preset;
use adapark_core::world::{embedded, Obstacle, ShapeSpec, World};
use rand::SeedableRng;

#[test]
fn front_sensor_reads_a_box_ahead_and_groups_follow_the_direction_of_travel() {
    let mut sc = embedded("empty").unwrap();
    sc.obstacles.push(Obstacle {
        name: "box".into(),
        shape: ShapeSpec::Box {
            center: [8.0, 8.6],
            size: [1.0, 1.0],
            angle_rad: 0.0,
        },
        appear: Default::default(),
        motion: None,
    });
    let world = World::new(Arc::new(sc));
    let v = preset("i20").unwrap();
    let array = UltrasonicArray::new(SensorConfig::default(), &v);
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(0);
    let mut out = [0.0; 12];
    // Body centre at x = 4, facing +x: the front bumper at 4 + L/2.
    array.read(&world, [4.0, 8.6], 0.0, &mut rng, &mut out);
    let expected = 7.5 - (4.0 + 0.5 * v.length_m);
    assert!(
        (out[3] - expected).abs() < 1e-9,
        "S4 {} vs {expected}",
        out[3]
    );
    let fwd = group_distances(&out, false);
    assert!((fwd[1] - expected).abs() < 1e-9);
    // Facing −x, the box is behind: the rear sensor S10 sees it and the
    // reverse front group d2 reads it.
    array.read(
        &world,
        [4.0 + 2.0 * (4.0 - 0.0) - 4.0, 8.6],
        std::f64::consts::PI,
        &mut rng,
        &mut out,
    );
    let rev = group_distances(&out, true);
    assert!(rev[1] < 5.0);
    for r in out {
        assert!((0.15..=5.0).contains(&r));
    }
}

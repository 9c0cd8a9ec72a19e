//! Collisions: detected, final, and never tunnelled through.

use std::sync::Arc;

use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome, SimError};
use adapark_core::vehicle::preset;
use adapark_core::world::{embedded, Obstacle, ShapeSpec};

fn with_thin_wall(x: f64) -> Arc<adapark_core::world::Scenario> {
    let mut sc = embedded("empty").unwrap();
    sc.obstacles.push(Obstacle {
        name: "thin wall".into(),
        shape: ShapeSpec::Box {
            center: [x, 8.6],
            size: [0.1, 3.0],
            angle_rad: 0.0,
        },
        appear: Default::default(),
        motion: None,
    });
    Arc::new(sc)
}

#[test]
fn full_speed_into_a_thin_wall_is_a_collision_not_a_pass() {
    for dt in [0.05, 0.2, 1.0] {
        let config = EpisodeConfig {
            dt_s: dt,
            ..Default::default()
        };
        let mut ep = Episode::new(with_thin_wall(9.0), preset("i20").unwrap(), config, 0).unwrap();
        while ep.outcome == Outcome::Running {
            ep.tick(Control::Direct {
                steer: 0.0,
                speed: 1.0,
            })
            .unwrap();
        }
        assert_eq!(ep.outcome, Outcome::Collision, "dt {dt}");
        let front = ep.corners()[0][0];
        assert!(
            front < 9.0 + 0.05 + 1e-9,
            "front bumper {front} passed the wall at dt {dt}"
        );
        assert!(ep
            .metrics
            .collided_with
            .as_deref()
            .unwrap_or("")
            .contains("thin wall"));
        let err = ep
            .tick(Control::Direct {
                steer: 0.0,
                speed: 1.0,
            })
            .unwrap_err();
        assert!(matches!(err, SimError::Finished { .. }));
    }
}

#[test]
fn start_inside_an_obstacle_is_an_error() {
    let err = Episode::new(
        with_thin_wall(3.1),
        preset("i20").unwrap(),
        EpisodeConfig::default(),
        0,
    )
    .unwrap_err();
    assert!(err.to_string().contains("thin wall"), "{err}");
}

#[test]
fn non_finite_direct_actions_are_rejected() {
    let mut ep = Episode::new(
        Arc::new(embedded("empty").unwrap()),
        preset("i20").unwrap(),
        EpisodeConfig::default(),
        0,
    )
    .unwrap();
    assert!(ep
        .tick(Control::Direct {
            steer: f64::NAN,
            speed: 0.0
        })
        .is_err());
    assert_eq!(ep.outcome, Outcome::Running);
}

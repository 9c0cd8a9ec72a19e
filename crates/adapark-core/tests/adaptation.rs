//! The adaptive factors: eq. (8) bounds, eq. (12) signs, external inputs.

mod common;

use std::sync::Arc;

use adapark_core::control::{k_bounds, Adaptation, PlannerVariant};
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::preset;
use adapark_core::world::embedded;

#[test]
fn factors_stay_within_eq8_under_any_delta_k() {
    let sc = Arc::new(embedded("paper-static").unwrap());
    let v = preset("range-rover").unwrap();
    let (lo, hi) = k_bounds(v.length_m, v.width_m);
    let mut ep = Episode::new(sc, v, EpisodeConfig::default(), 3).unwrap();
    let mut i = 0u32;
    while ep.outcome == Outcome::Running && i < 400 {
        let big = if i % 7 < 3 { 50.0 } else { -50.0 };
        ep.tick(Control::Planner(Adaptation::DeltaK([
            big,
            -big,
            0.01 * i as f64,
        ])))
        .unwrap();
        for k in ep.planner.factors.k {
            assert!((lo..=hi).contains(&k), "{k} outside [{lo}, {hi}]");
        }
        i += 1;
    }
}

#[test]
fn k_drifts_down_while_the_way_is_clear() {
    let ep = common::run("empty", "i20", PlannerVariant::Adaptive, false);
    let early = &ep.trace[20];
    assert!(early.k[1] < 1.0 && early.k[2] < 1.0, "{:?}", early.k);
    assert!(ep.trace.windows(2).take(20).all(|w| w[1].k[1] <= w[0].k[1]));
}

#[test]
fn k2_rises_when_the_front_group_reads_below_its_safe_distance() {
    // Reverse parking ends with the rear (leading) sensors close to the
    // slot's end: d2 < d2s = 1 m, so eq. (12) makes K2 grow.
    let ep = common::run("empty", "i20", PlannerVariant::Adaptive, true);
    let rising = ep
        .trace
        .windows(2)
        .filter(|w| w[1].groups_m[1] < 1.0 && w[1].k[1] > w[0].k[1])
        .count();
    assert!(rising > 0);
}

#[test]
fn eta_zero_is_the_dimension_aware_planner() {
    let sc = Arc::new(embedded("paper-static").unwrap());
    let v = preset("golf").unwrap();
    let mut a = Episode::new(Arc::clone(&sc), v.clone(), EpisodeConfig::default(), 0).unwrap();
    let mut cfg = EpisodeConfig::default();
    cfg.planner.variant = PlannerVariant::DimensionAware;
    let mut b = Episode::new(sc, v, cfg, 0).unwrap();
    while a.outcome == Outcome::Running && b.outcome == Outcome::Running {
        a.tick(Control::Planner(Adaptation::Eta([0.0; 3]))).unwrap();
        b.tick(Control::Planner(Adaptation::Configured)).unwrap();
        assert_eq!(a.pose, b.pose);
    }
    assert_eq!(a.outcome, b.outcome);
}

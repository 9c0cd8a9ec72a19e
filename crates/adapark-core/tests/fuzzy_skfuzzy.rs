//! Compares the Mamdani engine with scikit-fuzzy on 30 random systems × 20 inputs.
//!
//! Reference data `tests/data/skfuzzy_reference.json` is produced, from the crate root, by
//!
//!     python3 tools/gen_skfuzzy_reference.py
//!
//! (numpy, scikit-fuzzy 0.5.0 and scipy; fixed seed, see the script's docstring for how the
//! systems are built and evaluated). The command is also recorded in the file's `command` field.

use adapark_core::fuzzy::{Defuzzifier, EvalScratch, MamdaniSystem};
use serde::Deserialize;

#[derive(Deserialize)]
struct Reference {
    command: String,
    skfuzzy_version: String,
    output_resolution: usize,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    id: usize,
    /// Deserialising validates the system (`MamdaniSystem::new`).
    system: MamdaniSystem,
    evaluations: Vec<Point>,
}

#[derive(Deserialize)]
struct Point {
    x: Vec<f64>,
    /// scikit-fuzzy's centroid, `None` where it raised `EmptyMembershipError` (nothing fired).
    expected: Option<f64>,
    max_strength: f64,
}

fn reference() -> Reference {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/skfuzzy_reference.json"
    );
    let text = std::fs::read_to_string(path).expect("reference data present");
    let r: Reference = serde_json::from_str(&text).expect("reference data parses");
    assert_eq!(r.command, "python3 tools/gen_skfuzzy_reference.py");
    assert!(!r.skfuzzy_version.is_empty());
    assert_eq!(r.cases.len(), 30);
    r
}

/// Runs every reference point through `defuzzifier` and returns, per fired point, the Rust and
/// scikit-fuzzy outputs divided by the output range. No-fire points must report `fired == false`.
fn outputs(defuzzifier: Defuzzifier) -> Vec<(f64, f64)> {
    let reference = reference();
    let mut outputs = Vec::new();
    for case in reference.cases {
        let mut system = case.system;
        system.defuzzifier = defuzzifier;
        let (lo, hi) = system.output.universe;
        let ones = vec![1.0; system.inputs.len()];
        let mut scratch = EvalScratch::new(&system);
        for (i, p) in case.evaluations.iter().enumerate() {
            let e = system.evaluate(&p.x).expect("valid input");
            assert_eq!(
                system.evaluate_scaled(&p.x, &ones, &mut scratch),
                e,
                "case {} point {i}: hot path differs",
                case.id
            );
            assert!(
                (e.max_strength - p.max_strength).abs() <= 1e-12,
                "case {} point {i}: max strength {} vs {}",
                case.id,
                e.max_strength,
                p.max_strength
            );
            match p.expected {
                None => {
                    assert!(
                        !e.fired,
                        "case {} point {i}: fired, skfuzzy did not",
                        case.id
                    );
                    assert_eq!(e.output, system.no_fire_output);
                }
                Some(y) => {
                    assert!(e.fired, "case {} point {i}: did not fire", case.id);
                    outputs.push((e.output / (hi - lo), y / (hi - lo)));
                }
            }
        }
    }
    outputs
}

/// Largest `|a - b|`.
fn max_gap(pairs: impl Iterator<Item = (f64, f64)>) -> f64 {
    pairs.map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
}

#[test]
fn discrete_centroid_matches_skfuzzy() {
    let resolution = reference().output_resolution;
    let out = outputs(Defuzzifier::CentroidDiscrete { resolution });
    let worst = max_gap(out.iter().copied());
    println!(
        "CentroidDiscrete({resolution}): max |Δ| / range = {worst:.3e} over {} points",
        out.len()
    );
    // Same samples, same per-segment integration: only rounding differs.
    assert!(worst <= 1e-9, "{worst:e}");
}

#[test]
fn exact_centroid_matches_skfuzzy_within_discretisation_error() {
    let resolution = reference().output_resolution;
    let exact = outputs(Defuzzifier::CentroidExact);
    let worst = max_gap(exact.iter().copied());
    println!(
        "CentroidExact: max |Δ| / range = {worst:.3e} over {} points",
        exact.len()
    );
    // scikit-fuzzy integrates the polyline through `resolution` samples, spacing
    // h = range / (resolution - 1). It follows the exact piecewise-linear aggregate except in
    // the cells holding a corner, which it cuts: O(h²) area for a kink, up to h·s/2 for a
    // vertical edge of height s. Moving that area across the range shifts the centroid by up to
    // (h·s/2)·range / area, i.e. a few h when a vertical edge sits far from a small fired area
    // (the worst case here, 2.8 h, is such a point). Hence the bound of 4 h.
    let h = 1.0 / (resolution - 1) as f64;
    assert!(worst <= 4.0 * h, "{worst:e} > 4 h = {:e}", 4.0 * h);
    // And that gap is discretisation only: sampling ten times finer lands ten times closer.
    let fine = outputs(Defuzzifier::CentroidDiscrete {
        resolution: 10 * (resolution - 1) + 1,
    });
    let gap = max_gap(exact.iter().zip(&fine).map(|(e, f)| (e.0, f.0)));
    println!("CentroidExact vs 10x finer sampling: max |Δ| / range = {gap:.3e}");
    assert!(gap <= 0.4 * h, "{gap:e}");
}

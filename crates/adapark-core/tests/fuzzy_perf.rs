//! Timing of the allocation-free hot path; prints, never asserts on time.
//!
//! Run: `cargo test --release --test fuzzy_perf -- --ignored --nocapture`

use std::hint::black_box;
use std::time::Instant;

use adapark_core::fuzzy::{
    Defuzzifier, EvalScratch, LinguisticVariable, MamdaniSystem, MembershipFunction, Rule, Term,
};

/// `n` evenly spaced terms on `[lo, hi]`: shoulders at both ends, triangles between.
fn partition(name: &str, (lo, hi): (f64, f64), n: usize) -> LinguisticVariable {
    let step = (hi - lo) / (n - 1) as f64;
    let terms = (0..n)
        .map(|i| {
            let c = lo + step * i as f64;
            let mf = if i == 0 {
                MembershipFunction::Trapezoid {
                    a: lo - step,
                    b: lo,
                    c: lo + 0.25 * step,
                    d: c + step,
                }
            } else if i == n - 1 {
                MembershipFunction::Trapezoid {
                    a: c - step,
                    b: hi - 0.25 * step,
                    c: hi,
                    d: hi + step,
                }
            } else {
                MembershipFunction::Triangle {
                    a: c - step,
                    b: c,
                    c: c + step,
                }
            };
            Term::new(format!("t{i}"), mf)
        })
        .collect();
    LinguisticVariable::new(name, (lo, hi), terms)
}

/// 4 inputs with 3, 3, 3, 5 terms, the full 135-rule table, 7 output terms.
///
/// `scattered == false`: the consequent grows with the input terms, as in a real controller,
/// so a handful of neighbouring output terms fire. `scattered == true`: consequents are spread
/// pseudo-randomly, so most of the 7 output terms fire at once (a worst case for the exact
/// centroid).
fn parking_like_system(scattered: bool) -> MamdaniSystem {
    let inputs = vec![
        partition("x", (0.0, 10.0), 3),
        partition("y", (-5.0, 5.0), 3),
        partition("phi", (-90.0, 90.0), 3),
        partition("e", (0.0, 1.0), 5),
    ];
    let mut rules = Vec::new();
    for a in 0..3 {
        for b in 0..3 {
            for c in 0..3 {
                for d in 0..5 {
                    let consequent = if scattered {
                        (a + 2 * b + c + d) % 7
                    } else {
                        ((a + b + c + d) * 6 + 5) / 10
                    };
                    let weight = if (a + b + c + d) % 4 == 0 { 0.8 } else { 1.0 };
                    rules.push(
                        Rule::new(vec![Some(a), Some(b), Some(c), Some(d)], consequent)
                            .with_weight(weight),
                    );
                }
            }
        }
    }
    MamdaniSystem::new(
        inputs,
        partition("steer", (-40.0, 40.0), 7),
        rules,
        Defuzzifier::CentroidExact,
        0.0,
    )
    .expect("valid system")
}

/// Best-of-rounds time per `evaluate_scaled` call, in ns, and the mean number of fired output
/// terms.
fn time_per_call(sys: &MamdaniSystem) -> (f64, f64) {
    // Deterministic pseudo-random inputs covering the universes (and a little beyond).
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = |lo: f64, hi: f64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let points: Vec<[f64; 4]> = (0..1024)
        .map(|_| {
            [
                next(-1.0, 11.0),
                next(-6.0, 6.0),
                next(-100.0, 100.0),
                next(0.0, 1.0),
            ]
        })
        .collect();
    let scales = [1.0, 1.3, 1.0, 0.8];
    let mut scratch = EvalScratch::new(sys);

    let mut fired_terms = 0;
    for p in &points {
        sys.evaluate_scaled(p, &scales, &mut scratch);
        fired_terms += scratch
            .output_strengths()
            .iter()
            .filter(|&&s| s > 0.0)
            .count();
    }
    // The machine may be shared: report the best of many short rounds (1e6 calls in all), so
    // that some round runs undisturbed.
    let calls = 5_000;
    let mut best = f64::INFINITY;
    let mut checksum = 0.0;
    for _ in 0..200 {
        let start = Instant::now();
        for i in 0..calls {
            let p = black_box(&points[i % points.len()]);
            let e = sys.evaluate_scaled(p, black_box(&scales), &mut scratch);
            checksum += black_box(e.output);
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / calls as f64);
    }
    black_box(checksum);
    (best, fired_terms as f64 / points.len() as f64)
}

/// Best-of-rounds time of a dependent multiply-add chain, in ns per step: a yardstick for how
/// fast (or how contended) the machine is while timing (about 8 cycles per step).
fn yardstick() -> f64 {
    let mut best = f64::INFINITY;
    let mut x = black_box(1.0_f64);
    for _ in 0..50 {
        let start = Instant::now();
        for _ in 0..100_000 {
            x = x * 1.000_000_000_1 + 1e-12;
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / 100_000.0);
    }
    black_box(x);
    best
}

#[test]
#[ignore = "timing; run in release with --ignored --nocapture"]
fn evaluate_scaled_timing() {
    println!(
        "yardstick: {:.2} ns per dependent multiply-add",
        yardstick()
    );
    for (label, scattered) in [("coherent", false), ("scattered", true)] {
        let sys = parking_like_system(scattered);
        assert_eq!(sys.rules.len(), 135);
        let (ns, fired) = time_per_call(&sys);
        println!(
            "evaluate_scaled, {label} rule table: {ns:.0} ns/call \
             ({fired:.1} output terms fired on average; best of 200 rounds x 5000 calls)"
        );
    }
}

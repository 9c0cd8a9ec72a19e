//! Prints the generated scenario of a seed as JSON, with its corridor.
//!
//! `cargo run --release -p adapark-core --example show_random -- SEED`

use adapark_core::world::GeneratorConfig;

fn main() {
    let seed: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0);
    let g = GeneratorConfig::default();
    let scenario = g.generate(seed).expect("generated scenario");
    println!("{}", scenario.to_json());
}

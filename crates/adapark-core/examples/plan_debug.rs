//! temp
use std::sync::Arc;
use adapark_core::control::PlannerConfig;
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::preset;
use adapark_core::world::{load, GeneratorConfig};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let v = preset(&args[2]).unwrap();
    let generator: GeneratorConfig = match std::env::var("GENERATOR") {
        Ok(text) => serde_json::from_str(&text).unwrap(),
        Err(_) => GeneratorConfig::default(),
    };
    let sc = Arc::new(match args[1].strip_prefix("random-").map(str::parse::<u64>) {
        Some(Ok(seed)) => generator.generate_for(seed, v.length_m).unwrap(),
        _ => load(&args[1]).unwrap(),
    });
    let reverse = args.get(3).is_some_and(|a| a == "reverse");
    let config = EpisodeConfig { reverse, planner: PlannerConfig::default(), ..Default::default() };
    let mut ep = Episode::new(sc.clone(), v.clone(), config, 0).unwrap();
    println!("slot {:?} goal {:?}", sc.slot, ep.planner.parking.goal);
    let mut plans = 0;
    while ep.outcome == Outcome::Running {
        ep.tick(Control::Planner(Default::default())).unwrap();
        let p = &ep.planner.parking;
        if p.plans != plans {
            plans = p.plans;
            println!("t{} plan {} pose {:?} known {:?} ok={}", ep.ticks, plans, ep.pose, p.supervisor.known, p.tracker.is_some());
            if p.tracker.is_none() {
                let clear = p.supervisor.clearance(&ep.world, &v);
                let m = p.planner.margin_m();
                println!("  margin {m} dist {}", clear.distance(ep.pose));
                let roots = p.planner.roots(&clear, m);
                println!("  parked roots {}", roots.len());
                for r in &roots { for g in [1.0,-1.0] { let e = p.planner.escape(r, g, &clear, m); println!("   root {:?} gear {g} exits {}", r.pose, e.len()); for x in &e { println!("      exit {:?} cost {:.2} tail {}", x.pose, x.cost, x.tail.len()); } } }
                let all = p.planner.all_roots(&clear, m);
                println!("  join {:?}", p.planner.join(ep.pose, &all, &clear, m, 1000).map(|x| x.1));
            }
            if let Some(t) = &p.tracker {
                for m in &t.path.moves { println!("   move gear {} len {:.2} end {:?}", m.gear, m.length_m(), m.end()); }
            }
        }
    }
    println!("{:?} {:?}", ep.outcome, ep.metrics);
}

//! Developer tool: one vehicle on one route, simulated RUNS times, for a
//! profiler (`valgrind --tool=callgrind`, `perf record`): instructions or
//! samples per node are the total over RUNS × the route's nodes.
//! `cargo run --release -p ecoroute-lab --example sim_profile -- camaro-phev
//! routes/cycles/udds.csv 200 [balance] [trace]`.
use ecoroute_io::route_csv;
use ecoroute_model::sim::{simulate, SimOptions};
use ecoroute_model::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let id = args.get(1).map(String::as_str).unwrap_or("camaro-bev");
    let path = args.get(2).map(String::as_str).unwrap_or("routes/cycles/udds.csv");
    let runs: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(100);
    let flag = |f: &str| args.iter().skip(4).any(|a| a == f);
    let v = Vehicle::from_spec(&ecoroute_model::presets::preset(id)?)?;
    let route = route_csv::parse(path, &std::fs::read_to_string(path)?)?;
    let opts = SimOptions { soc_initial_pct: None, charge_balance: flag("balance"), record_trace: flag("trace") };
    let t0 = std::time::Instant::now();
    let mut energy = 0.0;
    for _ in 0..runs {
        energy += simulate(&v, std::hint::black_box(&route), &opts)?.summary.energy_kj;
    }
    let ns = t0.elapsed().as_nanos() as f64 / (runs * route.nodes.len()) as f64;
    println!("{id} {path}: {} nodes, {runs} runs, {ns:.1} ns per node (energy {:.6} kJ)", route.nodes.len(), energy / runs as f64);
    Ok(())
}

//! ecoroute's side of bench/compass (docs/routing.md, "Against RouteE
//! Compass"): for each `from,to` vertex pair of a file, the fastest and the
//! least-energy routes of `plan` on downtown Denver, one JSON object a line
//! (times s and energies kJ of the whole-route simulation, the edges, the
//! query's wall time), and the least-energy search checked against a plain
//! Bellman–Ford over every arc of the same graph (an independent reference:
//! exact with negative costs).
//!
//!     cargo run --release -p ecoroute-routing --example bench_pairs -- leaf-2013 pairs.csv

use std::time::Instant;

use ecoroute_model::rank::Objective;
use ecoroute_model::{presets, Vehicle};
use ecoroute_routing::cost::Costs;
use ecoroute_routing::graph::{Cost, Graph};
use ecoroute_routing::plan::{plan, Request, MAX_LABELS};

const DENVER: &str = include_str!("../../../routes/networks/denver.json");

fn dot(k: &Cost, c: &Cost) -> f64 {
    k.iter().zip(c).map(|(a, b)| a * b).sum()
}

/// The least k·cost from the starts to the ends by plain Bellman–Ford:
/// every arc relaxed in every round until a round changes nothing.
fn bellman_ford(g: &Graph, k: &Cost) -> f64 {
    let n = g.len();
    let mut d = vec![f64::INFINITY; n];
    for (s, c) in &g.starts {
        d[*s] = d[*s].min(dot(k, c));
    }
    for _ in 0..n {
        let mut changed = false;
        for u in 0..n {
            if d[u].is_finite() {
                for (v, c) in g.out(u) {
                    let x = d[u] + dot(k, c);
                    if x < d[*v] - 1e-12 * (1.0 + d[*v].abs().min(x.abs())) {
                        d[*v] = x;
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    g.ends.iter().map(|(s, c)| d[*s] + dot(k, c)).fold(f64::INFINITY, f64::min)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (id, file) = (args.first().expect("a vehicle id"), args.get(1).expect("a pairs file"));
    let net = ecoroute_io::network::parse("denver.json", DENVER).unwrap();
    let v = Vehicle::from_spec(&presets::preset(id).expect("a preset id")).unwrap();
    let t = Instant::now();
    let costs = Costs::new(&net, &v).unwrap();
    eprintln!("{id}: every piece costed in {:.0} ms", t.elapsed().as_secs_f64() * 1e3);
    let text = std::fs::read_to_string(file).expect("the pairs file");
    let k = [0.0, 1.0, 0.0, 0.0];
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let (a, b) = line.split_once(',').expect("from,to");
        let (a, b): (usize, usize) = (a.trim().parse().unwrap(), b.trim().parse().unwrap());
        let r = Request { origin: a, destination: b, weight: 0.5, objective: Objective::Energy, pareto: false, max_labels: MAX_LABELS };
        let t = Instant::now();
        let p = match plan(&net, &costs, &v, &r) {
            Ok(p) => p,
            Err(e) => {
                println!("{{\"from\":{a},\"to\":{b},\"error\":\"{}\"}}", e.to_string().replace('"', "'"));
                continue;
            }
        };
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let g = costs.between(&net, a, b);
        let spfa = dot(&k, &g.shortest(&k).unwrap().unwrap().cost);
        let reference = bellman_ford(&g, &k);
        let route = |f: &ecoroute_routing::plan::Found| {
            let s = &f.result.summary;
            format!("{{\"time_s\":{},\"energy_kj\":{},\"estimate_kj\":{},\"distance_m\":{},\"edges\":{:?}}}", s.time_s, s.energy_kj, f.estimate[1], s.distance_m, f.edges)
        };
        println!(
            "{{\"from\":{a},\"to\":{b},\"query_ms\":{ms},\"fastest\":{},\"least\":{},\"search_kj\":{spfa},\"bellman_ford_kj\":{reference}}}",
            route(&p.fastest),
            route(&p.least)
        );
    }
}

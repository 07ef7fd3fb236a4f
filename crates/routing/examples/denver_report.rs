//! The figures of docs/routing.md on downtown Denver: the time to simulate
//! every piece for a vehicle, each search's time, and the agreement of the
//! search's estimate with the whole route's simulation over random pairs.
//!
//!     cargo run --release -p ecoroute-routing --example denver_report

use std::time::Instant;

use ecoroute_model::rank::Objective;
use ecoroute_model::{presets, Vehicle};
use ecoroute_routing::cost::Costs;
use ecoroute_routing::plan::{found, index};

const DENVER: &str = include_str!("../../../routes/networks/denver.json");

fn main() {
    let net = ecoroute_io::network::parse("denver.json", DENVER).unwrap();
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % net.vertices.len() as u64) as usize
    };
    let pairs: Vec<(usize, usize)> = (0..300).map(|_| (next(), next())).filter(|(a, b)| a != b).collect();
    println!("| vehicle | pieces simulated | fastest | least energy | least GHG | least PEU | weighted (0.5) | Pareto | Pareto size (median, max) | routes | median abs Δ | 95th pct | worst | within 3 % |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for id in ["camaro-bev", "camaro-conv", "camaro-phev", "leaf-2013", "camry-2018", "volt-2012"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        let t0 = Instant::now();
        let costs = Costs::new(&net, &v).unwrap();
        let build_ms = t0.elapsed().as_secs_f64() * 1e3;
        let mut times = [0.0f64; 6];
        let (mut deltas, mut sizes, mut n_pairs) = (Vec::new(), Vec::new(), 0usize);
        for &(a, b) in &pairs {
            let g = costs.between(&net, a, b);
            let mut k = [0.0; 4];
            k[0] = 1.0;
            let t = Instant::now();
            let Some(fast) = g.shortest(&k).unwrap() else { continue };
            times[0] += t.elapsed().as_secs_f64();
            n_pairs += 1;
            let mut least = None;
            for (i, o) in [Objective::Energy, Objective::Ghg, Objective::Peu].into_iter().enumerate() {
                let mut k = [0.0; 4];
                k[index(o)] = 1.0;
                let t = Instant::now();
                let p = g.shortest(&k).unwrap().unwrap();
                times[1 + i] += t.elapsed().as_secs_f64();
                if i == 0 {
                    least = Some(p);
                }
            }
            let least = least.unwrap();
            let k = [0.5 / fast.cost[0], 0.5 / least.cost[1].abs().max(1.0), 0.0, 0.0];
            let t = Instant::now();
            let w = g.shortest(&k).unwrap().unwrap();
            times[4] += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let front = g.pareto(&[0.0, 1.0, 0.0, 0.0], 2_000_000).unwrap();
            times[5] += t.elapsed().as_secs_f64();
            sizes.push(front.len());
            for (kind, p) in [("fastest", fast), ("least", least), ("weighted", w)] {
                deltas.push(found(&net, &v, kind, p).unwrap().energy_delta_pct().abs());
            }
        }
        deltas.sort_by(f64::total_cmp);
        sizes.sort();
        let n = deltas.len();
        let ms = |x: f64| format!("{:.2} ms", 1e3 * x / n_pairs as f64);
        println!(
            "| {id} | {build_ms:.0} ms | {} | {} | {} | {} | {} | {} | {}, {} | {n} | {:.3} % | {:.3} % | {:.3} % | {} |",
            ms(times[0]), ms(times[1]), ms(times[2]), ms(times[3]), ms(times[4]), ms(times[5]),
            sizes[sizes.len() / 2], sizes[sizes.len() - 1],
            deltas[n / 2], deltas[n * 95 / 100], deltas[n - 1], deltas.iter().filter(|d| **d < 3.0).count()
        );
    }
    println!("\n{} random pairs drawn, {} vertices, {} edges", pairs.len(), net.vertices.len(), net.edges.len());
}

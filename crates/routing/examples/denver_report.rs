//! The figures of docs/routing.md on downtown Denver: the time to simulate
//! every piece for a vehicle, each search's time, and the agreement of the
//! search's estimate with the whole route's simulation over random pairs.
//!
//!     cargo run --release -p ecoroute-routing --example denver_report

use std::time::Instant;

use ecoroute_model::rank::Objective;
use ecoroute_model::{presets, Vehicle};
use ecoroute_routing::cost::Costs;
use ecoroute_routing::plan::{found, index, least_path, Request};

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
        let mut times = [0.0f64; 7];
        let (mut first, mut searches, mut gain, mut misses, mut fastest_kept) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), 0usize);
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
            // The routes `plan` returns: each re-costed along the state it carries.
            let r = Request { origin: a, destination: b, weight: 0.5, objective: Objective::Energy, pareto: false, max_labels: 0 };
            let t = Instant::now();
            let cf = least_path(&net, &v, &costs, &[1.0, 0.0, 0.0, 0.0], &[], &r).unwrap();
            let cl = least_path(&net, &v, &costs, &[0.0, 1.0, 0.0, 0.0], &[&cf.path], &r).unwrap();
            let cw = least_path(&net, &v, &costs, &[0.5 / cf.path.cost[0], 0.5 / cl.path.cost[1].abs().max(1.0), 0.0, 0.0], &[&cf.path, &cl.path], &r).unwrap();
            let (nf, nl, nw) = (cf.searches, cl.searches, cw.searches);
            let (cf, cl, cw) = (cf.path, cl.path, cw.path);
            times[6] += t.elapsed().as_secs_f64();
            searches.extend([nf, nl, nw]);
            let first_least = found(&net, &v, "least", least).unwrap();
            let fast_edges = cf.states.clone();
            for (kind, p) in [("fastest", fast), ("weighted", w)] {
                first.push(found(&net, &v, kind, p).unwrap().energy_delta_pct().abs());
            }
            first.push(first_least.energy_delta_pct().abs());
            for (kind, p) in [("fastest", cf), ("least", cl), ("weighted", cw)] {
                let f = found(&net, &v, kind, p).unwrap();
                if kind == "least" {
                    gain.push(first_least.result.summary.energy_kj - f.result.summary.energy_kj);
                    // A reference the re-costing did not see: every route of the
                    // pieces' Pareto front, simulated whole.
                    let best = front.iter().map(|q| found(&net, &v, "pareto", q.clone()).unwrap().result.summary.energy_kj).fold(f64::INFINITY, f64::min);
                    let s = f.result.summary.energy_kj;
                    if best < s - 1e-6 * s.abs() {
                        misses.push(100.0 * (s - best) / s.abs().max(1.0));
                    }
                    fastest_kept += usize::from(f.edges == fast_edges);
                }
                deltas.push(f.energy_delta_pct().abs());
            }
        }
        deltas.sort_by(f64::total_cmp);
        first.sort_by(f64::total_cmp);
        searches.sort();
        sizes.sort();
        let m = first.len();
        eprintln!(
            "{id}: first search alone: median {:.3} %, 95th {:.3} %, worst {:.3} %, {} of {m} within 3 %; searches per route median {} max {}; re-costed least vs first least simulated: lower on {}, higher on {}, worst higher {:.3} kJ; fastest+least+weighted re-costed {:.2} ms per pair; least route vs the whole-route simulation of every Pareto-front route: one carries less on {} pairs (worst {:.2} %); the least is the fastest route on {} pairs",
            first[m / 2], first[m * 95 / 100], first[m - 1], first.iter().filter(|d| **d < 3.0).count(),
            searches[searches.len() / 2], searches[searches.len() - 1],
            gain.iter().filter(|g| **g > 1e-9).count(), gain.iter().filter(|g| **g < -1e-9).count(),
            -gain.iter().copied().fold(0.0f64, f64::min), 1e3 * times[6] / n_pairs as f64, misses.len(), misses.iter().copied().fold(0.0f64, f64::max), fastest_kept
        );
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

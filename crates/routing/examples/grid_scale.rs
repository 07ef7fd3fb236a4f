//! The search at scale (docs/routing.md, "Scale"): a generated grid city of
//! n × n vertices and 4·n·(n − 1) directed edges, costed for one vehicle
//! and routed between seeded random vertex pairs.
//!
//!     cargo run --release -p ecoroute-routing --example grid_scale -- camaro-bev 51 159 501
//!
//! The grid is deterministic (xorshift from a fixed seed): blocks of 80,
//! 100 or 120 m by row and by column; every 8th street a primary road at
//! 72 km/h with signals where two meet, the others residential at 40 km/h
//! with a stop sign at one crossing in ten; the elevation a sum of two
//! waves (±15 m over a few km) plus noise, each edge's grade rounded to
//! 0.5 %. Printed per size: edges, the time to cost every piece (and how
//! many distinct pieces it simulated), then per pair (median): one SPFA
//! search of the least energy, and a whole `plan` (fastest, least and
//! weighted, re-costed along the carried state, each simulated whole).

use std::time::Instant;

use ecoroute_model::rank::Objective;
use ecoroute_model::{presets, Vehicle};
use ecoroute_routing::cost::Costs;
use ecoroute_routing::plan::{plan, Request, MAX_LABELS};
use ecoroute_spec::network::{Edge, Network, Vertex, EARTH_RADIUS_M};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The grid city of n × n vertices.
pub fn grid(n: usize) -> Network {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let gap = |i: usize| [80.0, 100.0, 120.0][(i * 7 + 3) % 3];
    let mut xs = vec![0.0; n];
    for i in 1..n {
        xs[i] = xs[i - 1] + gap(i);
    }
    let arterial = |i: usize| i % 8 == 0;
    let z = |x: f64, y: f64, noise: f64| 10.0 * (x / 1700.0).sin() + 5.0 * (y / 900.0 + 1.0).cos() + noise;
    let (lat0, lon0) = (39.74f64, -104.99f64);
    let deg = 180.0 / std::f64::consts::PI / EARTH_RADIUS_M;
    let mut vertices = Vec::with_capacity(n * n);
    let mut elev = Vec::with_capacity(n * n);
    for r in 0..n {
        for c in 0..n {
            let signal = arterial(r) && arterial(c);
            let stop = !arterial(r) && !arterial(c) && rng.unit() < 0.1;
            vertices.push(Vertex { lon_deg: lon0 + xs[c] * deg / lat0.to_radians().cos(), lat_deg: lat0 + xs[r] * deg, stop: signal || stop });
            elev.push(z(xs[c], xs[r], rng.unit() - 0.5));
        }
    }
    let mut edges = Vec::with_capacity(4 * n * (n - 1));
    let mut add = |a: usize, b: usize, len: f64, major: bool, heading: f64| {
        let grade = (100.0 * (elev[b] - elev[a]) / len * 2.0).round() / 2.0;
        let speed = if major { 20.0 } else { 40.0 / 3.6 };
        edges.push(Edge { from: a, to: b, length_m: len, speed_mps: speed, grade_pct: grade, class: usize::from(major), heading_start_deg: heading, heading_end_deg: heading, geometry: Vec::new() });
    };
    for r in 0..n {
        for c in 0..n {
            let v = r * n + c;
            if c + 1 < n {
                let len = xs[c + 1] - xs[c];
                add(v, v + 1, len, arterial(r), 90.0);
                add(v + 1, v, len, arterial(r), 270.0);
            }
            if r + 1 < n {
                let len = xs[r + 1] - xs[r];
                add(v, v + n, len, arterial(c), 0.0);
                add(v + n, v, len, arterial(c), 180.0);
            }
        }
    }
    Network { name: format!("grid-{n}"), attribution: String::new(), classes: vec!["residential".into(), "primary".into()], vertices, edges }
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let id = args.first().map_or("camaro-bev", |s| s.as_str());
    let sizes: Vec<usize> = args.iter().skip(1).map(|s| s.parse().expect("a grid size")).collect();
    let v = Vehicle::from_spec(&presets::preset(id).expect("a preset id")).unwrap();
    println!("| vehicle | vertices | edges | cost every piece | distinct pieces simulated | one search (median) | plan: 3 routes (median) | pairs |");
    println!("|---|---|---|---|---|---|---|---|");
    for n in if sizes.is_empty() { vec![51, 159, 501] } else { sizes } {
        let net = grid(n);
        let t = Instant::now();
        let costs = Costs::new(&net, &v).unwrap();
        let build_s = t.elapsed().as_secs_f64();
        let mut rng = Rng(0x2545_F491_4F6C_DD1D ^ n as u64);
        let (mut search, mut whole) = (Vec::new(), Vec::new());
        let pairs = 20;
        for _ in 0..pairs {
            let (a, b) = ((rng.next() % net.vertices.len() as u64) as usize, (rng.next() % net.vertices.len() as u64) as usize);
            if a == b {
                continue;
            }
            let t = Instant::now();
            let g = costs.between(&net, a, b);
            g.shortest(&[0.0, 1.0, 0.0, 0.0]).unwrap().expect("a grid is connected");
            search.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            let r = Request { origin: a, destination: b, weight: 0.5, objective: Objective::Energy, pareto: false, max_labels: MAX_LABELS };
            plan(&net, &costs, &v, &r).unwrap();
            whole.push(t.elapsed().as_secs_f64() * 1e3);
        }
        println!(
            "| {id} | {} | {} | {build_s:.2} s | {} | {:.1} ms | {:.1} ms | {} |",
            net.vertices.len(), net.edges.len(), costs.simulated, median(search.clone()), median(whole), search.len()
        );
    }
}

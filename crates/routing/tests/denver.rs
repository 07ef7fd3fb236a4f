//! The routes found on downtown Denver: the search's estimate of the
//! fastest, least and weighted routes agrees with the whole route's
//! simulation within 3 % for a BEV, a conventional car and both PHEVs on
//! many random origin–destination pairs, and so do the Pareto routes';
//! the time always agrees; the least-energy route is the least of the
//! Pareto set and the fastest its first.

use ecoroute_model::rank::Objective;
use ecoroute_model::{presets, Vehicle};
use ecoroute_routing::cost::Costs;
use ecoroute_routing::plan::{plan, Request, MAX_LABELS};

const DENVER: &str = include_str!("../../../routes/networks/denver.json");

fn pairs(n: usize, count: usize) -> Vec<(usize, usize)> {
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % n as u64) as usize
    };
    (0..count).map(|_| (next(), next())).filter(|(a, b)| a != b).collect()
}

#[test]
fn estimates_agree_with_the_simulation_within_3_pct() {
    let net = ecoroute_io::network::parse("denver.json", DENVER).unwrap();
    for id in ["camaro-bev", "camaro-conv", "camaro-phev", "volt-2012"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        let costs = Costs::new(&net, &v).unwrap();
                let (mut n, mut within, mut worst, mut deltas) = (0, 0, 0.0f64, Vec::new());
        for (i, (a, b)) in pairs(net.vertices.len(), 40).into_iter().enumerate() {
            let r = Request { origin: a, destination: b, weight: 0.5, objective: Objective::Energy, pareto: i % 8 == 0, max_labels: MAX_LABELS };
            let p = match plan(&net, &costs, &v, &r) {
                Ok(p) => p,
                Err(e) if e.to_string().contains("no path") => continue,
                Err(e) => panic!("{id} {a}->{b}: {e}"),
            };
            for f in [&p.fastest, &p.least, &p.weighted].into_iter().chain(&p.pareto) {
                let d = f.energy_delta_pct();
                deltas.push(d.abs());
                assert!(d.abs() < 3.0, "{id} {a}->{b} {}: simulated {} kJ, estimate {} kJ ({d:.2} %)", f.kind, f.result.summary.energy_kj, f.estimate[1]);
                assert!((f.result.summary.time_s - f.estimate[0]).abs() < 1e-6 * f.estimate[0], "{id}: time");
                worst = worst.max(d.abs());
                within += usize::from(d.abs() < 3.0);
                n += 1;
            }
            assert!(p.least.estimate[1] <= p.fastest.estimate[1] + 1e-9 && p.fastest.estimate[0] <= p.least.estimate[0] + 1e-9);
            if let (Some(first), Some(last)) = (p.pareto.first(), p.pareto.last()) {
                assert!((first.estimate[0] - p.fastest.estimate[0]).abs() < 1e-9 && (last.estimate[1] - p.least.estimate[1]).abs() < 1e-9, "{id} {a}->{b}: Pareto ends");
                assert!(p.pareto.iter().any(|f| (f.estimate[0] - p.weighted.estimate[0]).abs() < 1e-9), "{id} {a}->{b}: the weighted route is Pareto-optimal");
            }
        }
        deltas.sort_by(f64::total_cmp);
        eprintln!("{id}: {n} routes, median |Δ| {:.3} % , worst {worst:.3} %, {within} within 3 %", deltas[deltas.len() / 2]);
        assert_eq!(within, n, "{id}");
        assert!(n > 60, "{id}: {n} routes");
    }
}


#[test]
fn no_piece_changes_speed_faster_than_the_cost_model_allows() {
    // Every start, transition and end piece of Denver, from its nodes: the
    // middle speeds keep each change within ACCEL_MPS2 and DECEL_MPS2.
    use ecoroute_routing::cost::{piece_nodes, ACCEL_MPS2, DECEL_MPS2};
    let net = ecoroute_io::network::parse("denver.json", DENVER).unwrap();
    let out = net.out_edges();
    let mut pieces = 0;
    for (a, e) in net.edges.iter().enumerate() {
        let mut ends: Vec<(Option<usize>, Option<usize>)> = out[e.to].iter().map(|&b| (Some(a), Some(b))).collect();
        ends.extend([(None, Some(a)), (Some(a), None)]);
        for (x, y) in ends {
            let n = piece_nodes(&net, x, y);
            for w in n.windows(2) {
                let (dx, v0, v1) = (w[1].distance_m - w[0].distance_m, w[0].speed_mps, w[1].speed_mps);
                let acc = (v1 * v1 - v0 * v0) / (2.0 * dx);
                assert!((-DECEL_MPS2 * (1.0 + 1e-9)..=ACCEL_MPS2 * (1.0 + 1e-9)).contains(&acc), "piece {x:?} -> {y:?}: {acc} m/s² over {dx} m");
            }
            pieces += 1;
        }
    }
    assert!(pieces > 5000, "{pieces}");
}

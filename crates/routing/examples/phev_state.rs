//! Which powertrain state carried across pieces matters for a PHEV's cost
//! (docs/routing.md, "Agreement"): the fastest and least routes of 298
//! Denver pairs, each cut into its pieces and run piece by piece
//! (`sim::run_from`) with the state at every piece boundary replaced in
//! part, against the whole route's simulation:
//! 0 the state carried exactly; 1 the SOC reset to the initial one;
//! 2 also the gear and throttle memory from a short cruise lead-in (mode
//! and timer kept); 3 as 2 with the timer rounded down to 1 s; 4 the mode
//! kept, its timer elapsed; 5 everything reset (CD, timer elapsed).
//!
//!     cargo run --release -p ecoroute-routing --example phev_state
use ecoroute_model::sim::{run_from, State};
use ecoroute_model::flows::Mode;
use ecoroute_model::{presets, simulate, Route, SimOptions, Vehicle};
use ecoroute_routing::cost::{piece_nodes, route_of, Costs};

const DENVER: &str = include_str!("../../../routes/networks/denver.json");

fn main() {
    let net = ecoroute_io::network::parse("denver.json", DENVER).unwrap();
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || { s ^= s << 13; s ^= s >> 7; s ^= s << 17; (s % net.vertices.len() as u64) as usize };
    let pairs: Vec<(usize, usize)> = (0..300).map(|_| (next(), next())).filter(|(a, b)| a != b).collect();
    for id in ["camaro-phev", "volt-2012"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        let soc0 = v.battery.as_ref().unwrap().soc_initial_pct;
        let tdel = v.control.as_ref().unwrap().t_delay_s;
        let eta = v.battery.as_ref().unwrap().charger_efficiency;
        let costs = Costs::new(&net, &v).unwrap();
        let mut d: Vec<Vec<f64>> = vec![Vec::new(); 6];
        let mut negnet = 0;
        let mut modes = [0usize; 3];
        let mut timers = Vec::new();
        for &(a, b) in &pairs {
            let g = costs.between(&net, a, b);
            for k in [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]] {
                let Some(p) = g.shortest(&k).unwrap() else { continue };
                let whole = simulate(&v, &route_of(&net, &p.states, "w").unwrap(), &SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: false }).unwrap().summary;
                if whole.battery_internal_net_kj < 0.0 { negnet += 1; }
                let mut pieces = vec![(None, Some(p.states[0]))];
                for w in p.states.windows(2) { pieces.push((Some(w[0]), Some(w[1]))); }
                pieces.push((Some(*p.states.last().unwrap()), None));
                for (var, dv) in d.iter_mut().enumerate() {
                    let mut st = State::new(soc0);
                    let mut e = 0.0;
                    for (i, &(pa, pb)) in pieces.iter().enumerate() {
                        if i > 0 {
                            if var == 0 { modes[st.mode as usize] += 1; if st.mode_timer_s < tdel { timers.push(st.mode_timer_s); } }
                            let keep = st.clone();
                            if var >= 1 { st.e_int_j = 0.0; st.soc_pct = soc0; }
                            if var >= 2 {
                                // gear/throttle from a cruise lead-in at the piece's start speed in the carried mode
                                let n0 = piece_nodes(&net, pa, pb)[0];
                                let mut l = State::new(soc0);
                                l.mode = keep.mode; l.mode_timer_s = -100.0; l.engine_on = keep.mode != Mode::Cd;
                                let lead = Route::new("l", vec![ecoroute_model::Node { distance_m: 0.0, ..n0 }, ecoroute_model::Node { distance_m: 3.0 * n0.speed_mps, ..n0 }]).unwrap();
                                let _ = run_from(&v, &lead, &mut l);
                                let lead2 = Route::new("l", vec![ecoroute_model::Node { distance_m: 0.0, ..n0 }, ecoroute_model::Node { distance_m: 1.0 * n0.speed_mps, ..n0 }]).unwrap();
                                let _ = run_from(&v, &lead2, &mut l);
                                let _ = run_from(&v, &lead2, &mut l);
                                l.mode = keep.mode; l.mode_timer_s = keep.mode_timer_s; l.e_int_j = 0.0; l.soc_pct = soc0; l.starts = 0;
                                st = l;
                            }
                            if var == 3 { st.mode_timer_s = st.mode_timer_s.floor(); }
                            if var == 4 { st.mode_timer_s = 1e9; }
                            if var == 5 { st.mode = Mode::Cd; st.mode_timer_s = 1e9; st.engine_on = false; }
                        }
                        let r = Route::new("p", piece_nodes(&net, pa, pb)).unwrap();
                        let x = run_from(&v, &r, &mut st);
                        e += x.fuel_j + x.battery_internal_j / eta;
                    }
                    let e = e / 1000.0;
                    dv.push((100.0 * (whole.energy_kj - e) / whole.energy_kj.abs().max(1.0)).abs());
                }
            }
        }
        println!("{id}: net-negative battery routes {negnet}, boundary modes {modes:?}, undelayed timers {}", timers.len());
        for (var, x) in d.iter_mut().enumerate() {
            x.sort_by(f64::total_cmp);
            let n = x.len();
            println!("  var {var}: n {n} median {:.3} p95 {:.3} worst {:.3} within3 {}", x[n / 2], x[n * 95 / 100], x[n - 1], x.iter().filter(|d| **d < 3.0).count());
        }
    }
}

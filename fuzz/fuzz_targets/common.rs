//! Shared checks of the fuzz targets.
#![allow(dead_code)]

use ecoroute::sim::{simulate, SimOptions};
use ecoroute::{presets, Route, Vehicle};

fn finite(res: &ecoroute::SimResult) {
    let s = &res.summary;
    for x in [s.time_s, s.distance_m, s.fuel_kj, s.grid_kj, s.soc_final_pct, s.soc_corrected_fuel_kj, s.energy_kj, s.ghg_g, s.peu_kwh] {
        assert!(x.is_finite(), "non-finite summary value {x}");
    }
    for b in &res.balance {
        assert!(b.propel_kj.is_finite() && b.brake_kj.is_finite() && b.idle_kj.is_finite() && b.net_kj.is_finite(), "{b:?}");
    }
    for c in &res.closure {
        assert!(c.relative_error < 1e-6, "{} does not balance: {}", c.component, c.relative_error);
    }
}

pub fn check_route(route: &Route) {
    if route.nodes.len() > 5000 {
        return;
    }
    let mut summaries = Vec::new();
    for id in ["camaro-bev", "camaro-conv", "camaro-phev", "insight-2010"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        let res = simulate(&v, route, &SimOptions { record_trace: false, ..SimOptions::default() }).unwrap();
        finite(&res);
        summaries.push(res.summary);
    }
    // Ranking the results at any weight: finite scores, ranks 1..n (the drivable routes).
    for w in [0.0, 0.37, 1.0] {
        let ranked = ecoroute::rank::rank(&summaries, w, ecoroute::rank::Objective::Energy).unwrap();
        assert!(ranked.iter().all(|r| r.score.is_finite()), "rank score not finite");
        let mut ranks: Vec<usize> = ranked.iter().filter_map(|r| r.rank).collect();
        ranks.sort();
        assert!(ranks.first().map_or(true, |&k| k == 1), "ranks start at 1");
    }
}

pub fn check_vehicle(v: &Vehicle) {
    let nodes = vec![
        ecoroute::Node { distance_m: 0.0, speed_mps: 0.0, grade_pct: 3.0, idle_s: 5.0 },
        ecoroute::Node { distance_m: 100.0, speed_mps: 15.0, grade_pct: -4.0, idle_s: 0.0 },
        ecoroute::Node { distance_m: 600.0, speed_mps: 30.0, grade_pct: 0.0, idle_s: 0.0 },
        ecoroute::Node { distance_m: 900.0, speed_mps: 0.0, grade_pct: 0.0, idle_s: 2.0 },
    ];
    let route = Route::new("fuzz", nodes).unwrap();
    let res = simulate(v, &route, &SimOptions { record_trace: false, ..SimOptions::default() }).unwrap();
    finite(&res);
}

//! Tests of the synthetic-trip generator (its realism report:
//! `cargo run -p ecoroute-lab --example synth_report`).

use super::*;
use ecoroute_spec::presets::preset;

fn route(name: &str) -> Route {
    let path = format!("{}/../../routes/cycles/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("bundled route");
    ecoroute_io::route_csv::parse(&path, &text).expect("route parses")
}

fn target(name: &str) -> Target {
    Target::from_route(&route(name))
}

fn car(id: &str) -> SynthCar {
    SynthCar::from_spec(&preset(id).expect("preset")).expect("synthetic car")
}

const EPS: f64 = 1e-3;

#[test]
fn same_seed_same_csv_other_seed_other_csv() {
    for id in ["i3-2014", "camry-2018"] {
        let c = car(id);
        let t = target("udds");
        let a = generate(&c, &t, Injection::None, Noise { level: 1.0 }, 7);
        let b = generate(&c, &t, Injection::None, Noise { level: 1.0 }, 7);
        let d = generate(&c, &t, Injection::None, Noise { level: 1.0 }, 8);
        assert_eq!(a, b, "{id}");
        assert_ne!(a.csv, d.csv, "{id}");
    }
}

#[test]
fn csv_headers_rates_and_signs() {
    let t = target("udds");
    let bev = generate(&car("i3-2014"), &t, Injection::None, Noise { level: 1.0 }, 1);
    let mut lines = bev.csv.lines();
    assert_eq!(lines.next(), Some("time_s,speed_kmh,elevation_m,battery_voltage_v,battery_current_a,soc_pct,ambient_c"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    assert!((rows[1][0] - rows[0][0] - 0.1).abs() < 1e-9, "10 Hz");
    assert!(rows.len() as f64 >= 13690.0);
    // Discharge is positive: the trip as a whole discharges, and SOC falls.
    let net_ah: f64 = rows.iter().map(|r| r[4] * 0.1 / 3600.0).sum();
    assert!(net_ah > 0.0 && rows.last().unwrap()[5] < rows[0][5]);
    assert!(rows.iter().any(|r| r[4] < -20.0), "regen currents are negative");
    let conv = generate(&car("camry-2018"), &t, Injection::None, Noise { level: 1.0 }, 1);
    let mut lines = conv.csv.lines();
    assert_eq!(lines.next(), Some("time_s,speed_mph,elevation_m,fuel_rate_ccps,ambient_c"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows[1][0] - rows[0][0], 1.0, "1 Hz");
    assert!(rows.iter().all(|r| r[3] >= 0.0));
}

#[test]
fn energy_balance_closes_for_every_injection() {
    let hills = target("udds").hilly(15.0, 1500.0);
    for (id, injections) in [("i3-2014", injections(true)), ("camry-2018", injections(false))] {
        let c = car(id);
        for t in [target("udds"), target("us06"), hills.clone()] {
            for inj in &injections {
                let tr = simulate_truth(&c, &t, *inj, 3).unwrap();
                let l = &tr.ledger;
                assert!(l.closure().abs() < EPS, "{id} {} {}: closure {}", t.name, inj.name(), l.closure());
                // Every loss row is a loss (small bookkeeping slack of the lock-up clutch allowed).
                for (name, v) in [("r0", l.battery_r0_j), ("rc", l.battery_rc_j), ("motor", l.motor_inverter_j), ("gear", l.gearbox_j), ("tc", l.torque_converter_j + 1.0), ("brake", l.friction_brake_j), ("road", l.road_load_j), ("thermal", l.engine_thermal_j)] {
                    assert!(v >= 0.0, "{id} {name} {v}");
                }
                if c.is_bev() {
                    // Terminal = chemical − battery losses, to rounding.
                    assert!((l.source_j - l.battery_r0_j - l.battery_rc_j - l.battery_terminal_j).abs() < 1e-6 * l.source_j);
                }
            }
        }
    }
}

fn injections(bev: bool) -> Vec<Injection> {
    Injection::samples(bev)
}

#[test]
fn each_injection_raises_the_energy_and_sets_its_truth() {
    for (id, bev) in [("i3-2014", true), ("camry-2018", false)] {
        let c = car(id);
        for name in ["udds", "hwfet"] {
            let t = target(name);
            for inj in injections(bev) {
                let trip = generate(&c, &t, inj, Noise { level: 1.0 }, 11);
                if inj == Injection::None {
                    assert_eq!(trip.truth_magnitude, None);
                    assert_eq!(trip.energy_j, trip.energy_without_j);
                    continue;
                }
                let rise = trip.energy_j / trip.energy_without_j - 1.0;
                assert!(rise > 0.005, "{id} {name} {}: {rise}", inj.name());
                let truth = trip.truth_magnitude.expect("truth set");
                if let Injection::ColdStart { .. } = inj {
                    assert!(truth > 100.0, "{id} {name} cold start {truth} kJ");
                    // The measured difference agrees with the true one within the sensor noise.
                    let measured_kj = (trip.energy_j - trip.energy_without_j) / 1000.0;
                    assert!((measured_kj - truth).abs() < 0.1 * truth, "{measured_kj} vs {truth}");
                } else {
                    assert!(truth > 0.0);
                }
            }
        }
    }
}

#[test]
fn stronger_injections_move_the_energy_further() {
    let c = car("i3-2014");
    let t = target("udds");
    let e = |inj| simulate_truth(&c, &t, inj, 5).unwrap().ledger.battery_terminal_j;
    assert!(e(Injection::RegenFraction { fraction: 0.3 }) > e(Injection::RegenFraction { fraction: 0.6 }));
    assert!(e(Injection::RegenFraction { fraction: 0.6 }) > e(Injection::None));
    assert!(e(Injection::Mass { kg: 400.0 }) > e(Injection::Mass { kg: 100.0 }));
    assert!(e(Injection::Headwind { mps: 8.0 }) > e(Injection::Headwind { mps: 3.0 }));
    let c = car("camry-2018");
    let e = |inj| simulate_truth(&c, &t, inj, 5).unwrap().ledger.source_j;
    assert!(e(Injection::ColdStart { ambient_c: -5.0 }) > e(Injection::ColdStart { ambient_c: 25.0 }));
    assert!(e(Injection::AccessoryPower { watts: 4000.0 }) > e(Injection::AccessoryPower { watts: 1500.0 }));
}

#[test]
fn regen_fraction_truth_is_the_captured_share_of_wheel_braking() {
    let c = car("i3-2014");
    let t = target("udds");
    let l = simulate_truth(&c, &t, Injection::RegenFraction { fraction: 0.45 }, 2).unwrap().ledger;
    let share = l.regen_wheel_j / l.braking_wheel_j;
    // Below the fraction only by the low-speed fade-out and the motor's limits.
    assert!(share <= 0.45 + 1e-9 && share > 0.38, "{share}");
}

#[test]
fn speed_tracks_the_target() {
    for id in ["i3-2014", "camry-2018", "leaf-2013"] {
        let c = car(id);
        for name in ["udds", "hwfet", "us06"] {
            let tr = simulate_truth(&c, &target(name), Injection::None, 4).unwrap();
            let n = tr.samples.len() as f64;
            let rms = (tr.samples.iter().map(|s| (s.v_mps - s.target_mps).powi(2)).sum::<f64>() / n).sqrt();
            let limit = if name == "udds" { 0.5 } else { 0.8 };
            assert!(rms < limit && rms > 0.05, "{id} {name}: rms {rms}");
            let dist = target(name).distance_m();
            assert!((tr.ledger.distance_m / dist - 1.0).abs() < 0.01, "{id} {name} distance");
        }
    }
}

#[test]
fn noise_changes_the_csv_not_the_energy() {
    for id in ["i3-2014", "camry-2018"] {
        let c = car(id);
        for name in ["udds", "hwfet"] {
            let t = target(name);
            let a = generate(&c, &t, Injection::None, Noise { level: 0.0 }, 9);
            let b = generate(&c, &t, Injection::None, Noise { level: 1.0 }, 9);
            let d = generate(&c, &t, Injection::None, Noise { level: 2.0 }, 9);
            assert_ne!(a.csv, b.csv);
            for x in [&b, &d] {
                let rel = (x.energy_j / a.energy_j - 1.0).abs();
                assert!(rel < 0.01, "{id} {name}: {rel}");
            }
            // Level 0 is the truth itself.
            let tr = simulate_truth(&c, &t, Injection::None, 9).unwrap();
            let truth = if c.is_bev() { tr.ledger.battery_terminal_j } else { tr.ledger.source_j };
            assert!((a.energy_j / truth - 1.0).abs() < 2e-3, "{id} {name}: {} vs {truth}", a.energy_j);
        }
    }
}

#[test]
fn cold_start_warms_up_in_minutes() {
    let tr = simulate_truth(&car("camry-2018"), &target("udds"), Injection::ColdStart { ambient_c: 20.0 }, 1).unwrap();
    let warm = tr.samples.iter().find(|s| s.coolant_c >= 89.9).map(|s| s.t_s).expect("warms up");
    assert!((200.0..900.0).contains(&warm), "warm after {warm} s");
    // The gearbox uses several gears and reaches a high one on the highway.
    let h = simulate_truth(&car("camry-2018"), &target("hwfet"), Injection::None, 1).unwrap();
    let top = h.samples.iter().map(|s| s.gear).max().unwrap();
    assert!(top >= 7, "top gear {top}");
}

#[test]
fn hills_add_grade_but_no_net_climb_and_cost_energy() {
    let t = target("udds");
    let h = t.hilly(10.0, 1000.0);
    assert_eq!(h.time_s, t.time_s);
    let x = t.distances_m();
    let climb: f64 = (0..x.len() - 1).map(|k| h.grade_pct[k] / 100.0 * (x[k + 1] - x[k])).sum();
    let expected = 10.0 * (2.0 * std::f64::consts::PI * x[x.len() - 1] / 1000.0).sin();
    assert!((climb - expected).abs() < 1e-6, "{climb} vs {expected}");
    let c = car("camry-2018");
    let flat = simulate_truth(&c, &t, Injection::None, 1).unwrap().ledger.source_j;
    let hilly = simulate_truth(&c, &h, Injection::None, 1).unwrap().ledger.source_j;
    assert!(hilly > flat);
}

#[test]
fn the_way_back_is_the_same_road_with_the_climbs_turned_round() {
    let out = target("udds").hilly(15.0, 2000.0);
    let back = out.reversed();
    let n = out.time_s.len();
    assert_eq!(back.time_s.len(), n);
    assert_eq!(back.time_s[0], 0.0);
    assert!((back.distance_m() - out.distance_m()).abs() < 1e-6 * out.distance_m());
    // Elevation along the way back, from its far end, is the way out's.
    let elevation = |t: &Target| {
        let x = t.distances_m();
        let mut h = vec![0.0; n];
        for k in 1..n {
            h[k] = h[k - 1] + t.grade_pct[k - 1] / 100.0 * (x[k] - x[k - 1]);
        }
        h
    };
    let (h_out, h_back) = (elevation(&out), elevation(&back));
    for k in 0..n {
        let (a, b) = (h_out[k] - h_out[n - 1], h_back[n - 1 - k]);
        assert!((a - b).abs() < 1e-6, "sample {k}: {a} vs {b}");
    }
    assert_eq!(back.speed_mps[0], out.speed_mps[n - 1]);
    let again = back.reversed();
    assert!(again.time_s.iter().zip(&out.time_s).all(|(a, b)| (a - b).abs() < 1e-9) && again.grade_pct == out.grade_pct, "driven back twice is the way out");
}

#[test]
fn unsupported_combinations_are_errors() {
    let t = target("udds");
    assert!(try_generate(&car("camry-2018"), &t, Injection::RegenFraction { fraction: 0.5 }, Noise { level: 1.0 }, 1).is_err());
    assert!(try_generate(&car("i3-2014"), &t, Injection::ColdStart { ambient_c: 0.0 }, Noise { level: 1.0 }, 1).is_err());
    assert!(try_generate(&car("i3-2014"), &t, Injection::Mass { kg: f64::NAN }, Noise { level: 1.0 }, 1).is_err());
    assert!(SynthCar::from_spec(&preset("volt-2012").unwrap()).is_err());
}

#[test]
fn target_from_route_keeps_grades_per_sample() {
    let path = format!("{}/../../routes/thesis/town1.csv", env!("CARGO_MANIFEST_DIR"));
    let r = ecoroute_io::route_csv::parse(&path, &std::fs::read_to_string(&path).unwrap()).unwrap();
    let t = Target::from_route(&r);
    assert_eq!(t.time_s.len(), t.grade_pct.len());
    assert!((t.distance_m() - r.total_distance_m()).abs() < 1e-6 * r.total_distance_m().max(1.0));
    let tr = simulate_truth(&car("leaf-2013"), &t, Injection::None, 1).unwrap();
    assert!(tr.ledger.closure().abs() < EPS);
}

/// Energy per km of the synthetic i3 and Camry on UDDS and HWFET, baseline and each injection.
#[test]
fn the_road_load_of_a_cold_day_is_higher() {
    // Its own laws (ideal gas; tyres −0.85 %/K, exponential), not the model's.
    let c = car("i3-2014");
    let (warm, cold) = (drive::Road::new(&c, Injection::None, drive::ROAD_LOAD_AT_C), drive::Road::new(&c, Injection::None, -5.0));
    let v = 25.0;
    let ratio = cold.force(v) / warm.force(v);
    let rr = (0.0085f64 * 25.0).exp();
    let air = 293.15 / 268.15;
    assert!(ratio > rr.min(air) && ratio < rr.max(air), "{ratio}: between the rolling ({rr}) and aero ({air}) factors");
    assert!((warm.force(v) - (c.a_n + c.b_n_per_mps * v + c.c_n_per_mps2 * v * v)).abs() < 1e-9, "at 20 °C the car's own A, B, C");
}

#[test]
fn a_cold_starts_truth_is_the_warm_up_alone_on_the_same_cold_day() {
    // The "without" trip of a cold start keeps the cold day's road load and
    // only warms the engine: at -7 °C the truth is well below the difference
    // to the default (22 °C) day, which also holds the denser air and stiffer tyres.
    let c = car("camry-2018");
    let t = target("udds");
    let cold = generate(&c, &t, Injection::ColdStart { ambient_c: -7.0 }, Noise { level: 0.0 }, 3);
    let warm_cold_day = simulate_truth(&SynthCar { ambient_c: Some(-7.0), ..c.clone() }, &t, Injection::None, 3).unwrap().ledger.source_j;
    let default_day = simulate_truth(&c, &t, Injection::None, 3).unwrap().ledger.source_j;
    let truth_kj = cold.truth_magnitude.unwrap();
    let with_kj = simulate_truth(&c, &t, Injection::ColdStart { ambient_c: -7.0 }, 3).unwrap().ledger.source_j / 1000.0;
    assert!((truth_kj - (with_kj - warm_cold_day / 1000.0)).abs() < 1e-6, "{truth_kj} vs {}", with_kj - warm_cold_day / 1000.0);
    assert!(warm_cold_day > default_day, "the cold day's road load costs fuel: {warm_cold_day} vs {default_day}");
    assert!(truth_kj < with_kj - default_day / 1000.0);
    assert!(cold.csv.lines().nth(1).is_some_and(|l| l.trim_end().ends_with(",-7.00")), "ambient column: {:?}", cold.csv.lines().nth(1));
}

//! The diagnosis' machinery: effects, fitting, choosing, errors. The proof on
//! independent data (synthetic trips from `synth`, real trips) is in
//! crates/lab/tests/diagnosis_check.rs; here the model is its own "measurement", so a
//! fit must find exactly what was put in (a test of the fitting, not a
//! golden value).

use ecoroute::diagnosis::effects::{EffectKind, Verdict};
use ecoroute::diagnosis::{carry_reading, diagnose, diagnose_with, table, Adjusted, Carry, TurnedWind};
use ecoroute::io::{measured, route_csv};
use ecoroute::sim::{simulate, SimOptions, Step};
use ecoroute::{presets, Route, Vehicle};

fn vehicle(id: &str) -> Vehicle {
    Vehicle::from_spec(&presets::preset(id).unwrap().in_form(ecoroute::model::Form::Thesis)).unwrap()
}

fn cycle(name: &str) -> Route {
    let p = format!("{}/routes/cycles/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    route_csv::parse(&p, &std::fs::read_to_string(&p).unwrap()).unwrap()
}

/// The model's own trip on a cycle as a 10 Hz measured-trip CSV: speed
/// interpolated linearly, the channel's power held over each step.
fn verdict(name: &str) -> Verdict {
    Verdict::parse(name).expect("a verdict")
}

fn model_trip_csv(v: &Vehicle, r: &Route, effects: &[(EffectKind, f64)]) -> String {
    model_trip_csv_logging(v, r, effects, false)
}

/// [`model_trip_csv`], with `engine_speed` also the model's own engine speed
/// (`engine_speed_rpm`).
fn model_trip_csv_logging(v: &Vehicle, r: &Route, effects: &[(EffectKind, f64)], engine_speed: bool) -> String {
    model_trip_csv_adding(v, r, effects, engine_speed, &|trace| vec![0.0; trace.len()])
}

/// [`model_trip_csv_logging`] with `extra_w(trace)` added to the channel's
/// power of each step, W.
fn model_trip_csv_adding(v: &Vehicle, r: &Route, effects: &[(EffectKind, f64)], engine_speed: bool, extra_w: &dyn Fn(&[Step]) -> Vec<f64>) -> String {
    let mut v = v.clone();
    for &(e, x) in effects {
        e.apply(&mut v, x);
    }
    let (t, s) = r.to_time_series();
    let route = Route::from_cycle("model-trip", &t, &s, None).unwrap();
    let res = simulate(&v, &route, &SimOptions::default()).unwrap();
    let extra = extra_w(&res.trace);
    let bev = v.engine.is_none();
    // A PHEV's log has both channels.
    let phev = v.engine.is_some() && v.motor.is_some();
    let mut out = String::from(if phev { "time_s,speed_mps,fuel_power_kw,battery_power_kw" } else if bev { "time_s,speed_mps,battery_power_kw" } else { "time_s,speed_mps,fuel_power_kw" });
    out += if engine_speed { ",engine_speed_rpm\n" } else { "\n" };
    let end = *t.last().unwrap();
    let mut k = 0usize;
    let n = (end * 10.0).round() as usize;
    for i in 0..=n {
        let ti = i as f64 / 10.0;
        while k + 1 < res.trace.len() && res.trace[k].time_s < ti {
            k += 1;
        }
        let st = &res.trace[k];
        let p = if bev { st.battery_terminal_w } else { st.fuel_w } + extra[k];
        let j = t.partition_point(|&x| x <= ti).clamp(1, t.len() - 1);
        let (t0, t1) = (t[j - 1], t[j]);
        let sp = s[j - 1] + (s[j] - s[j - 1]) * ((ti - t0) / (t1 - t0)).clamp(0.0, 1.0);
        out += &format!("{ti:.1},{sp:.4},{:.6}", p / 1000.0);
        if phev {
            out += &format!(",{:.6}", st.battery_terminal_w / 1000.0);
        }
        if engine_speed {
            out += &format!(",{:.3}", st.engine_speed_rpm);
        }
        out.push('\n');
    }
    out
}

/// Every figure of a diagnosis is finite (serde_json would write a NaN as
/// `null`, which a text search cannot tell from an absent optional value).
fn assert_finite(d: &ecoroute::diagnosis::Diagnosis) {
    let mut xs = vec![d.measured_kj, d.simulated_kj, d.gap_before_pct, d.gap_after_pct, d.duration_s, d.distance_m];
    for w in &d.where_ {
        xs.extend([w.time_s, w.measured_kj, w.simulated_kj, w.residual_kj, w.gap_share_pct, w.residual_after_kj, w.residual_after_heldout_kj]);
    }
    for e in &d.effects {
        xs.extend([e.explained_pct, e.heldout_gap_after_pct, e.fit_improvement_pct, e.cv_rmse_kj, e.score_rel]);
        xs.extend(e.params.iter().flat_map(|p| [p.magnitude, p.uncertainty]));
    }
    for s in [&d.windows.end_time_s, &d.windows.end_distance_m, &d.windows.measured_kj, &d.windows.simulated_kj, &d.windows.corrected_kj] {
        xs.extend(s.iter().copied());
    }
    assert!(xs.iter().all(|x| x.is_finite()), "non-finite figure in the diagnosis of {}", d.trip);
}

#[test]
fn neutral_values_leave_the_model_as_it_is() {
    let r = cycle("udds");
    for id in ["i3-2014", "camry-2018", "camaro-phev"] {
        let v = vehicle(id);
        let base = simulate(&v, &r, &SimOptions { record_trace: false, ..Default::default() }).unwrap().summary;
        for e in ecoroute::diagnosis::effects::candidates(&v) {
            if e.is_post() {
                continue;
            }
            let mut w = v.clone();
            e.apply(&mut w, e.neutral(&v));
            let s = simulate(&w, &r, &SimOptions { record_trace: false, ..Default::default() }).unwrap().summary;
            assert_eq!(s.energy_kj, base.energy_kj, "{id}: {} at its neutral value changed the energy", e.name());
        }
    }
}

#[test]
fn every_effect_moves_energy_the_physical_way() {
    let r = cycle("udds");
    // (effect, magnitude that must cost energy on UDDS)
    let cases = [
        (EffectKind::AccessoryPower, 1000.0),
        (EffectKind::Mass, 200.0),
        (EffectKind::AeroDrag, 1.3),
        (EffectKind::Headwind, 5.0),
        (EffectKind::RollingResistance, 1.3),
        (EffectKind::RegenFraction, 0.2),
        (EffectKind::MotorEfficiency, 1.5),
        (EffectKind::DrivelineLoss, 2.0),
        (EffectKind::BatteryResistance, 3.0),
        (EffectKind::EngineEfficiency, 0.9),
        (EffectKind::EngineFriction, 1.5),
    ];
    for id in ["i3-2014", "camry-2018"] {
        let v = vehicle(id);
        let base = simulate(&v, &r, &SimOptions { record_trace: false, ..Default::default() }).unwrap().summary.energy_kj;
        for (e, x) in cases {
            if !e.applies(&v) {
                continue;
            }
            let mut w = v.clone();
            e.apply(&mut w, x);
            let s = simulate(&w, &r, &SimOptions { record_trace: false, ..Default::default() }).unwrap().summary.energy_kj;
            assert!(s > base * 1.001, "{id}: {} = {x} gives {s:.0} kJ, not more than {base:.0} kJ", e.name());
        }
    }
}

/// The trip's CSV with a constant ambient column.
fn with_ambient(csv: &str, c: f64) -> String {
    let mut lines = csv.lines();
    let mut out = format!("{},ambient_c\n", lines.next().unwrap());
    for l in lines {
        out += &format!("{l},{c}\n");
    }
    out
}

#[test]
fn a_cold_days_road_load_is_the_ambient_temperatures_not_an_effect() {
    let v = vehicle("i3-2014");
    let mut cold = v.clone();
    cold.glider = cold.glider.at_ambient(0.0);
    let csv = model_trip_csv(&cold, &cycle("udds"), &[]);
    // Logged with its 0 °C, the cold day's trip needs nothing more.
    let trip = measured::parse("cold.csv", &with_ambient(&csv, 0.0)).unwrap();
    let d = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
    assert!(d.gap_before_pct.abs() < 0.5, "gap {}", d.gap_before_pct);
    assert_eq!(d.verdict, "none", "{}", d.verdict_reason);
    assert!(d.notes.iter().any(|n| n.contains("mean ambient 0.0 °C") && n.contains("× 1.073") && n.contains("× 1.200")), "{:?}", d.notes);
    // Without it, the extra road load is a gap the model does not explain by itself.
    let trip = measured::parse("cold.csv", &csv).unwrap();
    let d = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
    assert!(d.gap_before_pct > 3.0, "gap {}", d.gap_before_pct);
    assert_ne!(d.verdict, "none");
    // Without a column, a vehicle set to 0 °C drives the trip at 0 °C, and says so.
    let mut cold_spec = presets::preset("i3-2014").unwrap().in_form(ecoroute::model::Form::Thesis);
    cold_spec.glider.ambient_c = Some(0.0);
    let d = diagnose(&Adjusted::new(&Vehicle::from_spec(&cold_spec).unwrap()), &measured::parse("cold.csv", &csv).unwrap(), None).unwrap();
    assert!(d.gap_before_pct.abs() < 0.5 && d.verdict == "none", "gap {} verdict {}", d.gap_before_pct, d.verdict);
    assert!(d.notes.iter().any(|n| n.contains("the vehicle's 0.0 °C")), "{:?}", d.notes);
    // At the coast-down's 20 °C an ambient column changes nothing.
    let warm = model_trip_csv(&v, &cycle("udds"), &[]);
    let with = diagnose(&Adjusted::new(&v), &measured::parse("w.csv", &with_ambient(&warm, 20.0)).unwrap(), None).unwrap();
    let without = diagnose(&Adjusted::new(&v), &measured::parse("w.csv", &warm).unwrap(), None).unwrap();
    assert_eq!(with.simulated_kj, without.simulated_kj);
}

/// A PHEV's own trips, fuel and battery logged, are compared as
/// fuel-equivalent energy (`trip::PHEV_BATTERY_FUEL_EQUIVALENT`): the few
/// engine starts the per-second averaging of the 10 Hz log moves no longer
/// swing the compared energy. Summed one to one, the camaro-phev's own US06
/// was +3.9 % off and `unexplained`, with a 2 kW load `unexplained`, and its
/// HWFET with a 5 m/s headwind was called `rolling_resistance`
/// (`crates/lab/examples/phev_own_trips.rs`: 24 of 45 cases named right, 39 weighted).
#[test]
fn a_phevs_own_trip_is_diagnosed_on_its_fuel_equivalent_energy() {
    let v = vehicle("camaro-phev");
    // (cycle, effect, magnitude; 0 = none)
    let cases = [("us06", EffectKind::AccessoryPower, 0.0), ("us06", EffectKind::AccessoryPower, 2000.0), ("hwfet", EffectKind::Headwind, 5.0)];
    for (c, e, x) in cases {
        let csv = model_trip_csv(&v, &cycle(c), &[(e, x)]);
        let d = diagnose(&Adjusted::new(&v), &measured::parse("phev-trip.csv", &csv).unwrap(), None).unwrap();
        assert_eq!(d.channel, ecoroute::diagnosis::Channel::FuelAndBattery);
        assert!(d.notes.iter().any(|n| n.contains("fuel-equivalent energy, fuel + 3 × battery")), "{:?}", d.notes);
        if x == 0.0 {
            assert!(d.gap_before_pct.abs() < 1.0, "{c}: gap {:+.2} %", d.gap_before_pct);
            assert_eq!(d.verdict, "none", "{c}: {} ({})", d.verdict, d.verdict_reason);
            continue;
        }
        assert_eq!(d.verdict, e.name(), "{c}: {} ({})", d.verdict, d.verdict_reason);
        let p = d.verdict_params.iter().find(|p| p.name == e.name()).unwrap();
        assert!((p.magnitude - x).abs() <= 0.10 * x, "{c} {}: fitted {} for {x}", e.name(), p.magnitude);
        // The hybrid modes are among the parts of the trip the gap is split by.
        assert!(d.where_.iter().any(|s| s.group == "mode"), "no mode rows");
        assert_finite(&d);
    }
    // One channel alone: compared as it is, with a caution in the notes.
    let csv = model_trip_csv(&v, &cycle("us06"), &[]);
    let fuel_only: String = csv.lines().map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n").collect();
    assert!(fuel_only.starts_with("time_s,speed_mps,fuel_power_kw\n"));
    let d = diagnose(&Adjusted::new(&v), &measured::parse("phev-fuel-only.csv", &fuel_only).unwrap(), None).unwrap();
    assert_eq!(d.channel, ecoroute::diagnosis::Channel::Fuel);
    assert!(d.notes.iter().any(|n| n.contains("only fuel was measured") && n.contains("read the verdict with care")), "{:?}", d.notes);
}

#[test]
fn the_model_as_its_own_measurement_needs_no_effect() {
    for (id, c) in [("i3-2014", "udds"), ("camry-2018", "hwfet")] {
        let v = vehicle(id);
        let csv = model_trip_csv(&v, &cycle(c), &[]);
        let trip = measured::parse("model-trip.csv", &csv).unwrap();
        let d = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
        assert!(d.gap_before_pct.abs() < 0.5, "{id}: gap {}", d.gap_before_pct);
        assert_eq!(d.verdict, "none", "{id}: {} ({})", d.verdict, d.verdict_reason);
    }
}

/// The model as its own measurement with its own engine speed logged: the
/// conventional engine runs at it and still needs no effect; a BEV's log
/// with an engine speed column says it is not used.
#[test]
fn the_model_with_its_own_engine_speed_logged_needs_no_effect() {
    for (id, c) in [("camry-2018", "udds"), ("camry-2018", "hwfet"), ("i3-2014", "udds")] {
        let v = vehicle(id);
        let csv = model_trip_csv_logging(&v, &cycle(c), &[], true);
        let trip = measured::parse("model-trip.csv", &csv).unwrap();
        assert!(trip.engine_speed_rad_s.is_some());
        let d = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
        assert!(d.gap_before_pct.abs() < 0.5, "{id} {c}: gap {}", d.gap_before_pct);
        assert_eq!(d.verdict, "none", "{id} {c}: {} ({})", d.verdict, d.verdict_reason);
        let note = if v.engine.is_some() { "the log's engine speed is used" } else { "the log's engine speed is not used: the vehicle has no engine" };
        assert!(d.notes.iter().any(|n| n.contains(note)), "{id}: {:?}", d.notes);
    }
}

#[test]
fn an_effect_put_into_the_model_is_found_with_its_magnitude() {
    // (vehicle, cycle, effect, magnitude, relative tolerance on the magnitude)
    let cases = [
        ("i3-2014", "udds", EffectKind::AccessoryPower, 2000.0, 0.03),
        ("i3-2014", "udds", EffectKind::Mass, 300.0, 0.10),
        ("i3-2014", "udds", EffectKind::RegenFraction, 0.3, 0.05),
        ("i3-2014", "hwfet", EffectKind::Headwind, 6.0, 0.05),
        ("camry-2018", "udds", EffectKind::AccessoryPower, 2000.0, 0.03),
        ("camry-2018", "hwfet", EffectKind::AeroDrag, 1.3, 0.05),
    ];
    for (id, c, e, x, tol) in cases {
        let v = vehicle(id);
        let csv = model_trip_csv(&v, &cycle(c), &[(e, x)]);
        let trip = measured::parse("model-trip.csv", &csv).unwrap();
        let d = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
        assert_eq!(d.verdict, e.name(), "{id} {c}: {} ({})", d.verdict, d.verdict_reason);
        let best = &d.effects[0];
        let p = best.params.iter().find(|p| p.name == e.name()).unwrap();
        assert!((p.magnitude - x).abs() <= tol * x.abs(), "{id} {c} {}: fitted {} vs {x}", e.name(), p.magnitude);
        assert!(d.gap_after_pct.abs() < 0.25 * d.gap_before_pct.abs(), "{id} {c}: gap {} -> {}", d.gap_before_pct, d.gap_after_pct);
        // Per regime too, on held-out data: each regime holding a tenth of the
        // gap or more shrinks to a quarter or less.
        let gap_kj = (d.measured_kj - d.simulated_kj).abs();
        for r in d.where_.iter().filter(|r| r.group == "regime" && r.residual_kj.abs() > 0.1 * gap_kj) {
            assert!(r.residual_after_heldout_kj.abs() <= 0.25 * r.residual_kj.abs(), "{id} {c} {}: {} kJ -> {} kJ held out", r.regime, r.residual_kj, r.residual_after_heldout_kj);
        }
        // Each candidate's explained share, pairs too, is the gap before
        // against its held-out gap after, over the same samples (for one
        // trip: the trip's gap).
        assert!(d.effects.iter().any(|r| r.params.len() == 2), "{id} {c}: no pair among the candidates");
        for r in &d.effects {
            let expected = 100.0 * (d.gap_before_pct - r.heldout_gap_after_pct) / d.gap_before_pct;
            assert!((r.explained_pct - expected).abs() < 1e-6, "{id} {c} {}: explained {} % vs {expected} %", r.name, r.explained_pct);
        }
        // The best explains most of the gap on held-out windows.
        assert!(best.explained_pct > 75.0, "{id} {c}: {} explains {} %", best.name, best.explained_pct);
        assert_finite(&d);
    }
}

#[test]
fn the_json_report_has_the_documented_keys() {
    let v = vehicle("i3-2014");
    let csv = model_trip_csv(&v, &cycle("udds"), &[(EffectKind::AccessoryPower, 1500.0)]);
    let trip = measured::parse("model-trip.csv", &csv).unwrap();
    let d = diagnose(&Adjusted::new(&v), &trip, Some(&trip)).unwrap();
    let j: serde_json::Value = serde_json::to_value(&d).unwrap();
    for k in ["measured_kj", "simulated_kj", "gap_before_pct", "gap_after_pct", "verdict", "where", "effects", "verdict_ties", "noise_band_pct"] {
        assert!(j.get(k).is_some(), "missing {k}");
    }
    for w in j["where"].as_array().unwrap() {
        assert!(w.get("regime").is_some() && w.get("gap_share_pct").is_some() && w.get("residual_after_heldout_kj").is_some());
    }
    assert!(j["validation"]["by_regime"].as_array().is_some_and(|r| !r.is_empty()), "validation.by_regime");
    for e in j["effects"].as_array().unwrap() {
        for k in ["name", "magnitude", "unit", "explained_pct", "heldout_gap_after_pct"] {
            assert!(e.get(k).is_some(), "effect missing {k}");
        }
    }
    // Each group's shares add up to the whole gap.
    for g in ["regime", "speed", "acceleration", "grade", "distance"] {
        let sum: f64 = d.where_.iter().filter(|s| s.group == g).map(|s| s.gap_share_pct).sum();
        assert!((sum - 100.0).abs() < 1e-6, "{g}: shares add to {sum}");
    }
    // Validating on the same trip carries the effect over exactly.
    let val = d.validation.unwrap();
    assert!(val.gap_after_pct.abs() < 1.0, "{val:?}");
}

#[test]
fn a_trip_without_the_vehicles_energy_channel_is_refused_clearly() {
    let v = vehicle("i3-2014");
    let mut csv = String::from("time_s,speed_mps,fuel_rate_gps\n");
    for k in 0..200 {
        csv += &format!("{k},{},0.5\n", (k % 20) as f64 * 0.5);
    }
    let trip = measured::parse("fuel-only.csv", &csv).unwrap();
    let e = diagnose(&Adjusted::new(&v), &trip, None).unwrap_err().to_string();
    assert!(e.contains("fuel-only.csv") && e.contains("battery"), "{e}");
    let short = "time_s,speed_mps,battery_power_kw\n0,0,1\n1,1,2\n2,2,3\n";
    let trip = measured::parse("short.csv", short).unwrap();
    let e = diagnose(&Adjusted::new(&v), &trip, None).unwrap_err().to_string();
    assert!(e.contains("short.csv") && e.contains("at least"), "{e}");
}

#[test]
fn component_tables_parse_and_name_bad_lines() {
    let mut resolve = |name: &str| -> ecoroute::Result<Route> { Ok(cycle(name)) };
    let text = "# x\nroute,quantity,measured_kwh\nudds,inertia_propel,0.9\nhwfet,banana,1\n";
    let (routes, rows) = table::parse_table("t.csv", text, &mut resolve).unwrap();
    let v = vehicle("leaf-2013");
    let e = table::TableData::new("t.csv", &v, routes, rows).err().unwrap().to_string();
    assert!(e.contains("t.csv: line 4") && e.contains("banana"), "{e}");
    let e = table::parse_table("t.csv", "route,quantity,measured\nudds,inertia_propel,abc\n", &mut resolve).unwrap_err().to_string();
    assert!(e.contains("line 2") && e.contains("abc"), "{e}");
    assert!(table::looks_like_table("# c\nroute,quantity,measured_kwh\n"));
    assert!(!table::looks_like_table("time_s,speed_mps\n"));
}

#[test]
fn a_compact_trip_round_trips_through_its_csv() {
    // The share link's 1 Hz copy keeps every second's energy (the page keeps
    // the copy as it came, so a re-shared link is the same; compacting a copy
    // again averages neighbouring seconds once more and is not the identity).
    let v = vehicle("i3-2014");
    let csv = model_trip_csv(&v, &cycle("udds"), &[(EffectKind::AccessoryPower, 1500.0)]);
    let trip = measured::parse("model-trip.csv", &csv).unwrap();
    let c = ecoroute::api::CompactTrip::from_trip(&trip, &v).unwrap();
    let text = c.to_csv().unwrap();
    let back = ecoroute::api::CompactTrip::from_trip(&measured::parse("model-trip.csv", &text).unwrap(), &v).unwrap();
    assert_eq!(back.speed_cmps.len(), c.speed_cmps.len());
    let sum = |x: &[i64]| x.iter().sum::<i64>() as f64;
    assert!((sum(&back.battery_dw) - sum(&c.battery_dw)).abs() < 0.005 * sum(&c.battery_dw).abs());
    // …and the diagnosis of the copy is the diagnosis of the original.
    let a = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
    let b = diagnose(&Adjusted::new(&v), &measured::parse("copy.csv", &text).unwrap(), None).unwrap();
    assert_eq!(a.verdict, b.verdict);
    assert!((a.measured_kj - b.measured_kj).abs() < 0.005 * a.measured_kj.abs(), "{} vs {}", a.measured_kj, b.measured_kj);
}

#[test]
fn a_compact_trip_keeps_the_motor_torque_and_so_the_split() {
    // The e2e fixture: the generator's i3 with its torque logged, at 1 Hz.
    let v = vehicle("i3-2014");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/e2e/fixtures");
    let read = |f: &str| measured::parse(f, &std::fs::read_to_string(dir.join(f)).unwrap()).unwrap();
    let trip = read("i3-town1-heater-2500w-torque.csv");
    let c = ecoroute::api::CompactTrip::from_trip(&trip, &v).unwrap();
    assert_eq!(c.torque_dnm.len(), c.speed_cmps.len());
    let copy = measured::parse("copy.csv", &c.to_csv().unwrap()).unwrap();
    let tq = copy.motor_torque_nm.as_ref().expect("the copy has the torque");
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    assert!((mean(tq) - mean(trip.motor_torque_nm.as_ref().unwrap())).abs() < 0.5, "mean torque kept within 0.5 N·m");
    let (adj, _) = ecoroute::diagnosis::calibrate(&v, &read("i3-hwfet-calibration-torque.csv")).unwrap();
    let a = diagnose(&adj, &trip, None).unwrap();
    let b = diagnose(&adj, &copy, None).unwrap();
    let (sa, sb) = (a.shaft.unwrap(), b.shaft.unwrap());
    assert_eq!((sa.powertrain.verdict.as_str(), sb.powertrain.verdict.as_str()), ("accessory_power", "accessory_power"));
    let (wa, wb) = (sa.powertrain.effects[0].magnitude, sb.powertrain.effects[0].magnitude);
    assert!((wa - wb).abs() < 0.02 * wa, "{wa} W from the log, {wb} W from its copy");
}

#[test]
fn every_preset_round_trips_through_its_json() {
    for spec in presets::all().unwrap() {
        let text = serde_json::to_string_pretty(&spec).unwrap();
        let back = ecoroute::vehicle::parse_spec("x.json", &text).unwrap();
        assert_eq!(back, spec, "{}", spec.id);
    }
}

/// Adds independent noise of standard deviation `sigma_kw` to every sample
/// of the power column (the last) of a trip CSV (a fixed LCG: repeatable).
fn with_power_noise(csv: &str, sigma_kw: f64) -> String {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut uniform = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut out = String::new();
    for (i, line) in csv.lines().enumerate() {
        if i == 0 {
            out += line;
        } else {
            let (head, p) = line.rsplit_once(',').unwrap();
            // Box–Muller.
            let z = (-2.0 * uniform().ln()).sqrt() * (2.0 * std::f64::consts::PI * uniform()).cos();
            out += &format!("{head},{:.6}", p.parse::<f64>().unwrap() + sigma_kw * z);
        }
        out.push('\n');
    }
    out
}

/// At one steady speed extra rolling resistance, a headwind and more aero
/// drag are all just a constant extra force: a trip of nothing but cruise
/// cannot tell them apart, and the diagnosis must say so (name the others
/// as ties) rather than present its pick as certain.
#[test]
fn effects_a_steady_cruise_cannot_separate_are_reported_as_ties() {
    let v = vehicle("i3-2014");
    // 20 s to 20 m/s, 20 minutes at 20 m/s, 20 s to a stop.
    let mut t = Vec::new();
    let mut s = Vec::new();
    for i in 0..=1240 {
        let ti = i as f64;
        t.push(ti);
        s.push(if ti <= 20.0 { ti } else if ti <= 1220.0 { 20.0 } else { (1240.0 - ti).max(0.0) });
    }
    let route = Route::from_cycle("steady cruise", &t, &s, None).unwrap();
    let csv = with_power_noise(&model_trip_csv(&v, &route, &[(EffectKind::RollingResistance, 1.3)]), 3.0);
    let trip = measured::parse("steady-cruise.csv", &csv).unwrap();
    let d = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
    let named: Vec<&str> = std::iter::once(d.verdict.as_str()).chain(d.verdict_ties.iter().map(|s| s.as_str())).collect();
    assert!(named.contains(&"rolling_resistance") && named.contains(&"headwind"), "verdict {} with ties {:?} ({})", d.verdict, d.verdict_ties, d.verdict_reason);
    assert!(d.verdict_reason.contains("hard to tell apart"), "{}", d.verdict_reason);
    assert!(d.verdict_hint.as_deref().is_some_and(|h| h.contains("driven the other way")) && d.verdict_hint_way_back, "{:?}", d.verdict_hint);
    // On UDDS (speeds from 0 to 25 m/s) the same tyres are told apart.
    let csv = with_power_noise(&model_trip_csv(&v, &cycle("udds"), &[(EffectKind::RollingResistance, 1.3)]), 3.0);
    let d = diagnose(&Adjusted::new(&v), &measured::parse("udds.csv", &csv).unwrap(), None).unwrap();
    assert_eq!(d.verdict, "rolling_resistance", "{}", d.verdict_reason);
    assert!(!d.verdict_ties.iter().any(|t| t == "headwind"), "UDDS ties {:?}", d.verdict_ties);
    assert!(!d.verdict_hint_way_back, "{:?}", d.verdict_hint);
    assert_eq!(d.verdict_hint.is_some(), !d.verdict_ties.is_empty(), "{:?} with ties {:?}", d.verdict_hint, d.verdict_ties);
}

/// What the tie's hint promises: the same steady road driven back. Tyres
/// carry over to the return leg, so whichever of the tied effects is chosen
/// leaves little gap there; a headwind turns into a tailwind, and the
/// effect carried over leaves a gap of the opposite sign, about as large
/// as the first leg's.
#[test]
fn the_same_road_driven_back_tells_a_headwind_from_tyres() {
    let v = vehicle("i3-2014");
    let (t, s): (Vec<f64>, Vec<f64>) = (0..=1240)
        .map(|i| {
            let ti = i as f64;
            (ti, if ti <= 20.0 { ti } else if ti <= 1220.0 { 20.0 } else { (1240.0 - ti).max(0.0) })
        })
        .unzip();
    let route = Route::from_cycle("steady cruise", &t, &s, None).unwrap();
    let leg = |effect: (EffectKind, f64), name: &str| measured::parse(name, &with_power_noise(&model_trip_csv(&v, &route, &[effect]), 3.0)).unwrap();
    let adj = Adjusted::new(&v);
    let tyres = diagnose_with(&adj, &leg((EffectKind::RollingResistance, 1.3), "out.csv"), Some(&leg((EffectKind::RollingResistance, 1.3), "back.csv")), true).unwrap();
    let wind = diagnose_with(&adj, &leg((EffectKind::Headwind, 4.0), "out.csv"), Some(&leg((EffectKind::Headwind, -4.0), "back.csv")), true).unwrap();
    // Without saying it is the way back, the two are not fitted together.
    let plain = diagnose(&adj, &leg((EffectKind::Headwind, 4.0), "out.csv"), Some(&leg((EffectKind::Headwind, -4.0), "back.csv"))).unwrap();
    assert!(plain.validation.as_ref().unwrap().out_and_back.is_none());
    for d in [&tyres, &wind] {
        assert!(d.gap_before_pct > 4.0, "{}: first leg's gap {:+.1} %", d.verdict, d.gap_before_pct);
        assert!(d.verdict_hint.as_deref().is_some_and(|h| h.contains("driven the other way")), "{}: {:?} (ties {:?})", d.verdict, d.verdict_hint, d.verdict_ties);
    }
    let (vt, vw) = (tyres.validation.as_ref().unwrap(), wind.validation.as_ref().unwrap());
    // Tyres: the return leg's gap is closed by what the first leg fitted.
    assert!(vt.gap_before_pct > 4.0 && vt.gap_after_pct.abs() < 1.0, "tyres back: {:+.1} % -> {:+.1} %", vt.gap_before_pct, vt.gap_after_pct);
    // Wind: the return leg needs less than the model, and the carried
    // effect makes it worse, of the opposite sign to the first leg's gap.
    assert!(vw.gap_before_pct < -2.0 && vw.gap_after_pct < -0.5 * wind.gap_before_pct, "wind back: {:+.1} % -> {:+.1} % (out {:+.1} %)", vw.gap_before_pct, vw.gap_after_pct, wind.gap_before_pct);
    // And the report reads it so.
    assert_eq!(vt.carry, Some(Carry::CarriesOver), "{}", vt.carry_text);
    assert_eq!(vw.carry, Some(Carry::DoesNotCarryOver), "{}", vw.carry_text);
    assert!(vw.carry_text.contains("wind that turned"), "{}", vw.carry_text);
    // The headwind turned round on the way back: it closes the wind's
    // return leg, and not the tyres' (both first legs tie a headwind).
    let TurnedWind { headwind_mps: w, gap_after_pct: g } = vw.turned_wind.expect("a headwind among the wind leg's verdict and ties");
    assert!((w - 4.0).abs() < 0.5 && g.abs() < 1.0, "wind: {w:+.2} m/s turned: {g:+.1} %");
    assert!(vw.carry_text.contains("a wind that turned explains"), "{}", vw.carry_text);
    let g = vt.turned_wind.expect("a headwind among the tyres leg's verdict and ties").gap_after_pct;
    // (a tailwind lowers the model on a leg that needs more than it: the gap grows)
    assert!(g > vt.gap_before_pct + 2.0, "tyres with the headwind turned: {g:+.1} % (plain {:+.1} %)", vt.gap_before_pct);
    assert!(vt.carry_text.contains("does not explain"), "{}", vt.carry_text);
    // Fitted together as one road out and back, the wind parts from the
    // tyres: one wind turning round names itself, with its size, and no
    // road-load factor ties it; the tyres' pair no longer ties a headwind
    // (on a steady flat cruise tyres stay tied with the motor's and the
    // driveline's losses, each a constant extra power here: that is not
    // what the way back tells apart).
    let (jt, jw) = (vt.out_and_back.as_ref().expect("tyres pair fitted together"), vw.out_and_back.as_ref().expect("wind pair fitted together"));
    eprintln!("tyres: {}\nwind: {}", jt.text, jw.text);
    assert_eq!(jw.verdict, "headwind", "{}", jw.text);
    assert_eq!(jw.params.len(), 1, "{}", jw.text);
    assert!((jw.params[0].magnitude - 4.0).abs() < 0.3, "{}", jw.text);
    assert!(!jw.ties.iter().any(|t| t == "rolling_resistance" || t == "aero_drag"), "{}", jw.text);
    let named = |j: &ecoroute::diagnosis::out_and_back::OutAndBack| std::iter::once(j.verdict.name()).chain(j.ties.iter().map(|t| t.name())).collect::<Vec<_>>();
    assert!(named(jt).contains(&"rolling_resistance") && !named(jt).contains(&"headwind"), "{}", jt.text);
    for j in [jt, jw] {
        assert!(j.out_gap_before_pct > 4.0 && j.back_gap_before_pct.abs() > 4.0 && j.out_gap_after_pct.abs() < 1.0 && j.back_gap_after_pct.abs() < 1.0, "{}", j.text);
        assert!(j.text.contains("out and back"), "{}", j.text);
    }
    assert!(jw.text.contains("against the first trip, behind the second"), "{}", jw.text);
}

#[test]
fn a_validation_is_read_against_the_second_trips_noise_band() {
    let r = |v: &str, b: f64, a: f64| carry_reading(verdict(v), &[], b, a, 3.0, None).0;
    assert_eq!(r("mass", 8.0, 1.0), Some(Carry::CarriesOver));
    assert_eq!(r("mass", 8.0, -2.9), Some(Carry::CarriesOver));
    assert_eq!(r("mass", 8.0, 4.0), Some(Carry::InPart));
    assert_eq!(r("mass", 8.0, -9.0), Some(Carry::DoesNotCarryOver));
    // Made worse from inside the band: not carried over either.
    assert_eq!(r("accessory_power", 1.0, 6.0), Some(Carry::DoesNotCarryOver));
    // Nothing fitted: nothing to carry.
    assert_eq!(r("none", 5.0, 5.0), None);
    assert_eq!(r("unexplained", 5.0, 5.0), None);
    assert!(carry_reading(verdict("none"), &[], 5.0, 5.0, 3.0, None).1.contains("no effect was fitted"));
    // The turned wind read against the band and the plain gap.
    let turned = |g: f64| carry_reading(verdict("headwind"), &[], -9.0, -20.0, 3.0, Some(TurnedWind { headwind_mps: 4.0, gap_after_pct: g })).1;
    assert!(turned(0.5).contains("explains the second trip"), "{}", turned(0.5));
    assert!(turned(-4.0).contains("explains part of it"), "{}", turned(-4.0));
    assert!(turned(6.0).contains("does not explain it"), "{}", turned(6.0));
    // A wind among the first trip's ties is named as a reason.
    assert!(carry_reading(verdict("rolling_resistance"), &[EffectKind::Headwind], 8.0, -9.0, 3.0, None).1.contains("wind that turned"));
    assert!(!carry_reading(verdict("rolling_resistance"), &[], 8.0, -9.0, 3.0, None).1.contains("wind"));
}

/// On the independent generator's trips (its own tyre law, its battery at
/// the cold day's temperature): a 2.5 kW heater on a 0 °C UDDS, the
/// model calibrated on a 24 °C HWFET drive. With the log's ambient column
/// the heater comes out within 5 %; with the column removed the cold day's
/// road load is taken for part of the heater.
#[test]
fn a_heater_on_a_cold_day_is_found_with_its_size_when_the_ambient_is_logged() {
    use ecoroute_synth::{generate, Injection, Noise, SynthCar, Target};
    let v = vehicle("i3-2014");
    let mut spec = presets::preset("i3-2014").unwrap().in_form(ecoroute::model::Form::Thesis);
    let warm = SynthCar::from_spec(&spec).unwrap();
    spec.glider.ambient_c = Some(0.0);
    let cold = SynthCar::from_spec(&spec).unwrap();
    let cal = generate(&warm, &Target::from_route(&cycle("hwfet")), Injection::None, Noise { level: 1.0 }, 5);
    let heater = generate(&cold, &Target::from_route(&cycle("udds")), Injection::AccessoryPower { watts: 2500.0 }, Noise { level: 1.0 }, 3);
    let (adj, _) = ecoroute::diagnosis::calibrate(&v, &measured::parse("cal.csv", &cal.csv).unwrap()).unwrap();
    let watts = |csv: &str| {
        let d = diagnose(&adj, &measured::parse("heater.csv", csv).unwrap(), None).unwrap();
        assert_eq!(d.verdict, "accessory_power", "{}", d.verdict_reason);
        d.effects[0].params[0].magnitude
    };
    let with = watts(&heater.csv);
    // The same log without its last column (ambient_c).
    let without_csv: String = heater.csv.lines().map(|l| format!("{}\n", &l[..l.rfind(',').unwrap()])).collect();
    assert!(without_csv.starts_with("time_s,speed_kmh,elevation_m,battery_voltage_v,battery_current_a,soc_pct\n"));
    let without = watts(&without_csv);
    assert!((with - 2500.0).abs() < 125.0, "with the ambient: {with:.0} W");
    assert!((without - 2500.0).abs() > (with - 2500.0).abs() + 100.0, "without the ambient: {without:.0} W, with: {with:.0} W");
}

/// A conventional car's log with its engine speed (an OBD channel): the
/// model's engine runs at it, so the car's own shift timing and converter
/// slip, the largest part of the calibrated Camry's window error, are no
/// longer a source of gap. Measured on the generator's Camry (its own
/// shift schedule, dwell, converter), calibrated and diagnosed with and
/// without the column at noise level 1 (fuel σ 2 % stays): the window error
/// of a no-effect trip falls on every route, and by at least a fifth on
/// the stop-and-go ones, where the car shifts most. When written: UDDS
/// 17.7 → 12.7 kJ, Town 1 24.0 → 17.9, HWFET 21.3 → 18.7, Bypass 1
/// 44.0 → 35.4 (its two full-load climbs, where the generator's engine
/// burns more than the model's at the same speed, stay).
#[test]
fn a_logged_engine_speed_takes_the_shift_schedule_out_of_the_gap() {
    use ecoroute_lab::check::calibration_target;
    use ecoroute_synth::{generate, Injection, Noise, SynthCar, Target};
    let v = vehicle("camry-2018");
    let spec = presets::preset("camry-2018").unwrap().in_form(ecoroute::model::Form::Thesis);
    let routes = [("routes/cycles/udds.csv", 0.8), ("routes/thesis/town1.csv", 0.8), ("routes/cycles/hwfet.csv", 1.0), ("routes/thesis/bypass1.csv", 1.0)];
    let rms = |log_engine_speed: bool| -> Vec<f64> {
        let car = SynthCar { log_engine_speed, ..SynthCar::from_spec(&spec).unwrap() };
        let cal = generate(&car, &calibration_target(), Injection::None, Noise { level: 1.0 }, 5);
        assert_eq!(cal.csv.lines().next().unwrap().ends_with(",engine_speed_rpm"), log_engine_speed);
        let (adj, _) = ecoroute::diagnosis::calibrate(&v, &measured::parse("cal.csv", &cal.csv).unwrap()).unwrap();
        routes
            .iter()
            .map(|(route, _)| {
                let text = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(route)).unwrap();
                let trip = generate(&car, &Target::from_route(&route_csv::parse(route, &text).unwrap()), Injection::None, Noise { level: 1.0 }, 3);
                let d = diagnose(&adj, &measured::parse("trip.csv", &trip.csv).unwrap(), None).unwrap();
                assert_eq!(d.notes.iter().any(|n| n.contains("the log's engine speed is used")), log_engine_speed, "{:?}", d.notes);
                let w = &d.windows;
                (w.measured_kj.iter().zip(&w.simulated_kj).map(|(m, s)| (m - s).powi(2)).sum::<f64>() / w.measured_kj.len() as f64).sqrt()
            })
            .collect()
    };
    let (without, with) = (rms(false), rms(true));
    for (((route, bound), a), b) in routes.iter().zip(&without).zip(&with) {
        assert!(*b < bound * a, "{route}: window error {b:.1} kJ with the engine speed, {a:.1} kJ without (bound × {bound})");
    }
}

#[test]
fn a_cold_start_is_found_on_its_trip_and_never_calibrated_into_the_car() {
    // The Camry's own UDDS on a 0 °C day, with 900 kJ of warm-up fuel put in
    // where the candidate puts it (a test of the fit, not of the physics: the
    // synthetic check's engine has its own warm-up).
    let v = vehicle("camry-2018");
    let mut cold = v.clone();
    cold.glider = cold.glider.at_ambient(0.0);
    let total_j = 900e3;
    let extra = |trace: &[Step]| {
        let fuel: Vec<f64> = trace.iter().map(|s| s.fuel_w * s.dt_s).collect();
        let w = ecoroute::diagnosis::effects::cold_start_shape(&cold, trace, &fuel, 0.0);
        let sum: f64 = w.iter().sum();
        trace.iter().zip(&w).map(|(s, x)| total_j * x / sum / s.dt_s).collect::<Vec<f64>>()
    };
    let csv = with_ambient(&model_trip_csv_adding(&cold, &cycle("udds"), &[], false, &extra), 0.0);
    let trip = measured::parse("cold-start.csv", &csv).unwrap();
    let d = diagnose(&Adjusted::new(&v), &trip, None).unwrap();
    assert_finite(&d);
    assert_eq!(d.verdict, "cold_start", "{}", d.verdict_reason);
    let m = d.effects[0].magnitude;
    assert!((m - 900.0).abs() < 0.1 * 900.0, "cold_start {m:.0} kJ, put in 900");
    // Calibrating on such a trip fits the car's constants around the warm-up
    // but never a cold start: carried over, it would add warm-up fuel to
    // every later trip.
    let (adj, cal) = ecoroute::diagnosis::calibrate(&v, &trip).unwrap();
    assert!(cal.effects.iter().all(|p| p.name != "cold_start"), "{:?}", cal.effects.iter().map(|p| &p.name).collect::<Vec<_>>());
    assert!(adj.post.iter().all(|(e, _)| *e != EffectKind::ColdStart));
}

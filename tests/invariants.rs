//! Invariants of the model on every preset and bundled route: each
//! component's energy balance closes, outputs are finite, kinematics are
//! those of the route, and physically ordered inputs give ordered outputs.

use ecoroute::model::{Form, ModelSpec};
use ecoroute::io::route_csv;
use ecoroute::presets;
use ecoroute::rank::{rank, Objective};
use ecoroute::sim::{simulate, SimOptions, SimResult};
use ecoroute::vehicle::{PowertrainKind, Vehicle, VehicleSpec};
use ecoroute::Route;

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn route(rel: &str) -> Route {
    let text = std::fs::read_to_string(root().join(rel)).unwrap();
    route_csv::parse(rel, &text).unwrap()
}

fn bundled_routes() -> Vec<String> {
    let mut out = Vec::new();
    for dir in ["routes/cycles", "routes/demo", "routes/thesis", "routes/thesis/sensitivity"] {
        for e in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "csv") {
                out.push(format!("{dir}/{}", p.file_name().unwrap().to_string_lossy()));
            }
        }
    }
    out.sort();
    out
}

fn all_finite(r: &SimResult) -> Result<(), String> {
    let v = serde_json::to_value(r).unwrap();
    fn walk(v: &serde_json::Value, path: &str) -> Result<(), String> {
        match v {
            serde_json::Value::Number(n) if !n.as_f64().is_some_and(f64::is_finite) => Err(format!("{path} = {n}")),
            serde_json::Value::Null if !path.ends_with("mpg") && !path.ends_with("mpgge") && !path.contains("l_per_100km") && !path.contains("mean_engine_speed") && !path.contains("fuel_share") && !path.contains("charge_balanced") && !path.ends_with(".mode") => Err(format!("{path} is null (NaN?)")),
            serde_json::Value::Array(a) => a.iter().enumerate().try_for_each(|(i, x)| walk(x, &format!("{path}[{i}]"))),
            serde_json::Value::Object(m) => m.iter().try_for_each(|(k, x)| walk(x, &format!("{path}.{k}"))),
            _ => Ok(()),
        }
    }
    walk(&v, "result")
}

#[test]
fn every_component_balances_on_every_preset_and_route() {
    let routes = bundled_routes();
    assert!(routes.len() >= 40, "expected the bundled routes, found {}", routes.len());
    let mut checked = 0;
    for spec in presets::all().unwrap() {
        let mut ids = vec![spec.id.clone()];
        if let Some(v) = &spec.variants {
            ids.extend(v.keys().map(|k| format!("{}:{k}", spec.id)));
        }
        for (id, form) in ids.iter().flat_map(|id| [Form::Default, Form::Thesis].map(|f| (id.clone(), f))) {
            let v = Vehicle::from_spec(&presets::preset(&id).unwrap().in_form(form)).unwrap();
            for rel in &routes {
                let r = route(rel);
                let res = simulate(&v, &r, &SimOptions::default()).unwrap();
                for c in &res.closure {
                    assert!(c.relative_error < 1e-9, "{id} on {rel}: {} does not balance ({:e})", c.component, c.relative_error);
                }
                all_finite(&res).unwrap_or_else(|e| panic!("{id} on {rel}: {e}"));
                let s = &res.summary;
                assert!((s.time_s - r.total_time_s()).abs() < 1e-6 * s.time_s.max(1.0), "{id} on {rel}: time");
                assert!((s.distance_m - r.total_distance_m()).abs() < 1e-6, "{id} on {rel}: distance");
                let trace_t: f64 = res.trace.iter().map(|x| x.dt_s).sum();
                assert!((trace_t - s.time_s).abs() < 1e-6 * s.time_s.max(1.0));
                checked += 1;
            }
        }
    }
    assert!(checked > 800, "{checked}");
}

#[test]
fn the_net_balance_rows_close_between_components() {
    // In = out + loss chained from the wheels to the fuel/grid, e.g. for the BEV:
    // grid = tractive + friction + driveline + motor + accessory + battery + charging losses.
    let v = Vehicle::from_spec(&presets::preset("camaro-bev").unwrap()).unwrap();
    let res = simulate(&v, &route("routes/cycles/udds.csv"), &SimOptions::default()).unwrap();
    let net = |n: &str| res.balance.iter().find(|b| b.row == n).unwrap().net_kj;
    let sum = net("tractive") + net("friction_brake_loss") + net("driveline_loss") + net("motor_loss") + net("accessory_load") + net("battery_loss") + net("charging_loss");
    assert!((net("grid_electric") - sum).abs() < 1e-9 * sum.abs());
    assert!((net("grid_electric") - res.summary.grid_kj).abs() < 1e-6);
}

fn with(id: &str, f: impl Fn(&mut VehicleSpec)) -> Vehicle {
    let mut s = presets::preset(id).unwrap();
    f(&mut s);
    Vehicle::from_spec(&s).unwrap()
}

#[test]
fn more_mass_accessory_drag_or_rolling_resistance_never_saves_energy() {
    let r = route("routes/cycles/hwfet.csv");
    for id in ["camaro-bev", "camaro-conv", "leaf-2013", "fusion-2012"] {
        let e = |v: &Vehicle| simulate(v, &r, &SimOptions::default()).unwrap().summary.energy_kj;
        let base = e(&with(id, |_| {}));
        let heavier = e(&with(id, |s| s.glider.mass_kg *= 1.2));
        let hvac = e(&with(id, |s| s.accessory_w = Some(s.accessory_w.unwrap_or(600.0) + 2000.0)));
        let draggier = e(&with(id, |s| s.glider.epa_c_lbf_per_mph2 *= 1.2));
        let tyres = e(&with(id, |s| s.glider.epa_a_lbf *= 1.3));
        let cold = e(&with(id, |s| s.glider.ambient_c = Some(-10.0)));
        for (what, x) in [("mass", heavier), ("accessory", hvac), ("drag", draggier), ("rolling", tyres), ("cold (−10 °C)", cold)] {
            assert!(x > base, "{id}: more {what} gave {x:.0} kJ vs {base:.0} kJ");
        }
        // A warm day costs less; the coefficients' own 20 °C is the thesis' model exactly.
        assert!(e(&with(id, |s| s.glider.ambient_c = Some(35.0))) < base, "{id}: 35 °C");
        assert_eq!(e(&with(id, |s| s.glider.ambient_c = Some(20.0))), base, "{id}: 20 °C");
    }
    // An ambient outside the corrections' range is refused, naming the field.
    let mut s = presets::preset("leaf-2013").unwrap();
    s.glider.ambient_c = Some(-60.0);
    let e = Vehicle::from_spec(&s).unwrap_err().to_string();
    assert!(e.contains("glider.ambient_c"), "{e}");
}

#[test]
fn a_drive_cycle_and_its_node_form_give_the_same_result() {
    let cycle = route("routes/cycles/us06.csv");
    let nodes = route_csv::parse("written.csv", &route_csv::write(&cycle)).unwrap();
    assert_eq!(cycle.nodes, nodes.nodes);
    for id in ["camaro-phev", "fusion-2012", "i3-2014"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        let a = simulate(&v, &cycle, &SimOptions::default()).unwrap();
        let b = simulate(&v, &nodes, &SimOptions::default()).unwrap();
        assert_eq!(a.balance, b.balance, "{id}");
    }
}

#[test]
fn charge_balancing_ends_where_it_starts() {
    // The thesis form: in the default form the UDDS's final SOC jumps by
    // 2 points where an engine start drops out (21.5 → 22 % initial), so
    // balancing there ends 0.6 points apart and says so (next test).
    let v = Vehicle::from_spec(&presets::preset("camaro-phev").unwrap().in_form(Form::Thesis)).unwrap();
    for rel in ["routes/cycles/udds.csv", "routes/cycles/hwfet.csv", "routes/thesis/town1.csv"] {
        let r = simulate(&v, &route(rel), &SimOptions { charge_balance: true, ..SimOptions::default() }).unwrap();
        let s = &r.summary;
        assert_eq!(s.charge_balanced, Some(true), "{rel}");
        assert!((s.soc_final_pct - s.soc_initial_pct).abs() <= ecoroute::sim::CHARGE_BALANCE_TOL_PCT, "{rel}: {} -> {}", s.soc_initial_pct, s.soc_final_pct);
        // Charge balanced: the SOC correction barely changes the fuel.
        assert!((s.soc_corrected_fuel_kj - s.fuel_kj).abs() < 0.02 * s.fuel_kj, "{rel}");
    }
}

#[test]
fn soc_correction_credits_charging_and_charges_depletion() {
    // Eq 3-81 with the sign of Table G-2: ending with more charge lowers the
    // corrected fuel, ending with less raises it.
    let v = Vehicle::from_spec(&presets::preset("camaro-phev").unwrap()).unwrap();
    let r = route("routes/cycles/udds.csv");
    let low = simulate(&v, &r, &SimOptions { soc_initial_pct: Some(18.0), ..SimOptions::default() }).unwrap().summary;
    assert!(low.soc_final_pct > low.soc_initial_pct);
    assert!(low.soc_corrected_fuel_kj < low.fuel_kj);
    let high = simulate(&v, &r, &SimOptions { soc_initial_pct: Some(60.0), ..SimOptions::default() }).unwrap().summary;
    assert!(high.soc_final_pct < high.soc_initial_pct);
    assert!(high.soc_corrected_fuel_kj > high.fuel_kj);
    assert!((high.soc_corrected_fuel_kj - high.fuel_kj - v.k_soc * high.battery_internal_net_kj).abs() < 1e-6);
}

#[test]
fn powertrain_limits_are_warnings_with_a_place() {
    // A 1.0 L engine cannot climb a steep grade at speed: the result says where.
    let v = with("fusion-2012", |s| {
        let e = s.engine.as_mut().unwrap();
        e.displacement_l = 1.0;
        e.max_torque_nm = None;
    });
    let r = Route::new("hill", vec![
        ecoroute::Node { distance_m: 0.0, speed_mps: 0.0, grade_pct: 12.0, idle_s: 0.0 },
        ecoroute::Node { distance_m: 200.0, speed_mps: 25.0, grade_pct: 12.0, idle_s: 0.0 },
        ecoroute::Node { distance_m: 2000.0, speed_mps: 25.0, grade_pct: 0.0, idle_s: 0.0 },
    ]).unwrap();
    let res = simulate(&v, &r, &SimOptions::default()).unwrap();
    let w = res.warnings.iter().find(|w| w.kind == ecoroute::sim::WarningKind::EngineTorque).expect("engine torque warning");
    assert!(w.first_distance_m > 0.0 && w.first_distance_m <= 2000.0 && w.steps >= 1);
}

#[test]
fn ranking_follows_the_weight() {
    let v = Vehicle::from_spec(&presets::preset("camaro-conv").unwrap()).unwrap();
    let sums: Vec<_> = ["routes/thesis/town1.csv", "routes/thesis/bypass1.csv", "routes/cycles/hwfet.csv"]
        .iter()
        .map(|p| simulate(&v, &route(p), &SimOptions { record_trace: false, ..SimOptions::default() }).unwrap().summary)
        .collect();
    let fastest = sums.iter().enumerate().min_by(|a, b| a.1.time_s.total_cmp(&b.1.time_s)).unwrap().0;
    let leanest = sums.iter().enumerate().min_by(|a, b| a.1.energy_kj.total_cmp(&b.1.energy_kj)).unwrap().0;
    assert_eq!(rank(&sums, 0.0, Objective::Energy).unwrap()[0].index, fastest);
    assert_eq!(rank(&sums, 1.0, Objective::Energy).unwrap()[0].index, leanest);
    assert!(rank(&sums, 1.5, Objective::Energy).is_err());
    assert!(rank(&sums, f64::NAN, Objective::Energy).is_err());
    let r = rank(&sums, 0.5, Objective::Ghg).unwrap();
    assert_eq!(r.iter().map(|x| x.rank).collect::<Vec<_>>(), vec![Some(1), Some(2), Some(3)]);
}

#[test]
fn impossible_vehicles_are_refused_naming_the_field() {
    let cases: Vec<(&str, Box<dyn Fn(&mut VehicleSpec)>, &str)> = vec![
        ("camaro-bev", Box::new(|s| s.glider.mass_kg = 0.0), "glider.mass_kg"),
        ("camaro-bev", Box::new(|s| s.battery.as_mut().unwrap().capacity_kwh = -5.0), "battery.capacity_kwh"),
        ("camaro-conv", Box::new(|s| s.transmission.as_mut().unwrap().gear_ratios = vec![3.0, 2.0, 1.0]), "transmission.gear_ratios"),
        ("camaro-conv", Box::new(|s| s.engine.as_mut().unwrap().displacement_l = f64::NAN), "engine.displacement_l"),
        // An N/V that would make the top gear no taller than the one below it.
        ("insight-2010", Box::new(|s| s.transmission.as_mut().unwrap().n_per_v_rpm_per_mph = Some(60.0)), "transmission.n_per_v_rpm_per_mph"),
        ("camaro-phev", Box::new(|s| s.control = None), "control"),
        ("camaro-bev", Box::new(|s| s.powertrain = PowertrainKind::Conventional), "engine"),
    ];
    for (id, f, field) in cases {
        let mut s = presets::preset(id).unwrap();
        f(&mut s);
        let e = Vehicle::from_spec(&s).unwrap_err().to_string();
        assert!(e.contains(field), "{id}: `{e}` should name {field}");
    }
    let e = ecoroute::vehicle::parse_spec("v.json", "{\"id\": \"x\", \"nmae\": 1}").unwrap_err().to_string();
    assert!(e.contains("v.json") && e.contains("line 1") && e.contains("nmae"), "{e}");
}

#[test]
fn an_accessory_load_the_diagnosis_adds_costs_an_engine_no_fuel_while_it_brakes() {
    // `extra_accessory_w` (the diagnosis' accessory_power effect): while a
    // conventional car brakes, the braking power drives it (the friction
    // brakes take that much less) and the fuel is the thesis' braking fuel;
    // while it drives or idles, the engine supplies it as `accessory_w`.
    let r = route("routes/cycles/udds.csv");
    let opts = SimOptions { record_trace: true, ..SimOptions::default() };
    // The thesis form, which the diagnosis runs on (its own overrun has no
    // fuel cut-off; the default form's is checked by the sub-model test).
    let base = Vehicle::from_spec(&presets::preset("camry-2018").unwrap().in_form(Form::Thesis)).unwrap();
    let added = Vehicle { extra_accessory_w: 2000.0, ..base.clone() };
    let on_engine = Vehicle { accessory_w: base.accessory_w + 2000.0, ..base.clone() };
    let (a, b, c) = (simulate(&base, &r, &opts).unwrap(), simulate(&added, &r, &opts).unwrap(), simulate(&on_engine, &r, &opts).unwrap());
    let mut braking = 0;
    for ((x, y), z) in a.trace.iter().zip(&b.trace).zip(&c.trace) {
        if x.case == ecoroute::balance::Case::Brake {
            assert!((x.friction_brake_w - y.friction_brake_w - 2000.0_f64.min(x.friction_brake_w)).abs() < 1e-6, "at {} s", x.time_s);
            if x.friction_brake_w >= 2000.0 {
                braking += 1;
                assert_eq!(y.fuel_w, x.fuel_w, "at {} s", x.time_s);
            } else {
                // What the brakes do not cover is on the engine.
                assert!(y.fuel_w > x.fuel_w && y.fuel_w < z.fuel_w, "at {} s", x.time_s);
            }
        } else {
            assert_eq!(y.fuel_w, z.fuel_w, "at {} s", x.time_s);
        }
    }
    assert!(braking > 100, "{braking} braking steps with at least 2 kW of friction braking");
    for c in &b.closure {
        assert!(c.relative_error < 1e-9, "{} does not balance ({:e})", c.component, c.relative_error);
    }
    assert!(b.summary.energy_kj > a.summary.energy_kj && b.summary.energy_kj < c.summary.energy_kj);
    // Battery cars draw it as any accessory load.
    for id in ["i3-2014", "camaro-phev"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        let added = Vehicle { extra_accessory_w: 2000.0, ..v.clone() };
        let on = Vehicle { accessory_w: v.accessory_w + 2000.0, ..v.clone() };
        assert_eq!(simulate(&added, &r, &opts).unwrap().balance, simulate(&on, &r, &opts).unwrap().balance, "{id}");
    }
}

/// A logged engine speed (the diagnosis of a measured trip with an OBD
/// engine speed): the engine runs at it. Logged at the model's own engine
/// speed it gives the model's own fuel; a faster-turning engine (a lower
/// gear held, a slipping converter) burns more, every balance still closes;
/// a BEV ignores it.
#[test]
fn a_logged_engine_speed_runs_the_engine_and_its_own_speed_changes_nothing() {
    use ecoroute::sim::{simulate_logged, EngineSpeedLog};
    let r = route("routes/cycles/udds.csv");
    let opts = SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: true };
    // The log as step-constant speeds: two samples just inside each step.
    let log_of = |trace: &[ecoroute::sim::Step], scale: f64| {
        let (mut t, mut w) = (Vec::new(), Vec::new());
        for s in trace {
            let rad = ecoroute::units::rad_per_s(s.engine_speed_rpm) * scale;
            for x in [s.time_s - s.dt_s + 1e-7, s.time_s - 1e-7] {
                t.push(x);
                w.push(rad);
            }
        }
        EngineSpeedLog::new(&t, &w).unwrap()
    };
    for id in ["camry-2018", "fusion-2012"] {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap();
        let plain = simulate(&v, &r, &opts).unwrap();
        let own = simulate_logged(&v, &r, &opts, Some(&log_of(&plain.trace, 1.0))).unwrap();
        let (f0, f1) = (plain.summary.fuel_kj, own.summary.fuel_kj);
        assert!((f1 - f0).abs() < 1e-4 * f0, "{id}: {f0} vs {f1} kJ at the model's own engine speed");
        let fast = simulate_logged(&v, &r, &opts, Some(&log_of(&plain.trace, 1.3))).unwrap();
        assert!(fast.summary.fuel_kj > 1.02 * f0, "{id}: {} kJ at 1.3 × the engine speed vs {f0}", fast.summary.fuel_kj);
        for c in &fast.closure {
            assert!(c.relative_error < 1e-9, "{id}: {} does not balance: {:e}", c.component, c.relative_error);
        }
        assert!(all_finite(&fast).is_ok());
        // The engine runs at the logged speed wherever the car moves.
        for (s, p) in fast.trace.iter().zip(&plain.trace) {
            if s.case != ecoroute::balance::Case::Idle && p.engine_speed_rpm * 1.3 > 700.0 {
                assert!((s.engine_speed_rpm - 1.3 * p.engine_speed_rpm).abs() < 1e-3 * s.engine_speed_rpm, "{id} at {} s: {} rpm", s.time_s, s.engine_speed_rpm);
            }
        }
    }
    let bev = Vehicle::from_spec(&presets::preset("leaf-2013").unwrap()).unwrap();
    let plain = simulate(&bev, &r, &opts).unwrap();
    let log = EngineSpeedLog::new(&[0.0, 5000.0], &[300.0, 300.0]).unwrap();
    assert_eq!(simulate_logged(&bev, &r, &opts, Some(&log)).unwrap().summary.grid_kj, plain.summary.grid_kj);
}

#[test]
fn charge_balancing_that_cannot_close_says_so() {
    let v = Vehicle::from_spec(&presets::preset("camaro-phev").unwrap()).unwrap();
    let r = simulate(&v, &route("routes/cycles/udds.csv"), &SimOptions { charge_balance: true, ..SimOptions::default() }).unwrap();
    let s = &r.summary;
    let closed = (s.soc_final_pct - s.soc_initial_pct).abs() <= ecoroute::sim::CHARGE_BALANCE_TOL_PCT;
    assert_eq!(s.charge_balanced, Some(closed));
}

/// Table A-1's charger: energy drawn goes through it as E/η, energy
/// returned as E·η (−1271 → −1106 kJ), so no drive case has a negative
/// charging loss, in either form; the default form charges the net.
#[test]
fn no_drive_case_has_a_negative_charging_loss() {
    for form in [Form::Thesis, Form::Default] {
        let v = Vehicle::from_spec(&presets::preset("camaro-bev").unwrap().in_form(form)).unwrap();
        let r = simulate(&v, &route("routes/cycles/udds.csv"), &SimOptions::default()).unwrap();
        let row = |name: &str| r.balance.iter().find(|b| b.row == name).unwrap().clone();
        let (loss, int, grid) = (row("charging_loss"), row("battery_internal"), row("grid_electric"));
        for x in [loss.propel_kj, loss.brake_kj, loss.idle_kj] {
            assert!(x >= -1e-9, "{form:?}: {x}");
        }
        let eta = v.battery.as_ref().unwrap().charger_efficiency;
        match form {
            Form::Thesis => assert!((grid.brake_kj - int.brake_kj * eta).abs() < 1e-9, "{} vs {}", grid.brake_kj, int.brake_kj),
            Form::Default => assert!((grid.net_kj - int.net_kj / eta).abs() < 1e-6 * int.net_kj.abs()),
        }
        assert!((r.summary.grid_kj - int.net_kj / eta).abs() < 1e-6 * int.net_kj.abs());
    }
}

/// 5.3: "the PHEV always starts in CD mode and then holds for at least
/// eight seconds due to the mode time delay", even below SOC_min.
#[test]
fn a_phev_starts_in_charge_depleting_for_its_time_delay() {
    for form in [Form::Thesis, Form::Default] {
        let v = Vehicle::from_spec(&presets::preset("camaro-phev").unwrap().in_form(form)).unwrap();
        let delay = v.control.as_ref().unwrap().t_delay_s;
        let r = simulate(&v, &route("routes/thesis/town1.csv"), &SimOptions { soc_initial_pct: Some(15.0), ..SimOptions::default() }).unwrap();
        let early: Vec<_> = r.trace.iter().filter(|s| s.time_s <= delay).collect();
        assert!(!early.is_empty());
        assert!(early.iter().all(|s| s.mode == Some(ecoroute::powertrain::phev::Mode::Cd)), "{form:?}");
        assert!(r.trace.iter().any(|s| s.mode != Some(ecoroute::powertrain::phev::Mode::Cd)), "{form:?}: the engine never starts");
    }
}

/// Each sub-model's switch changes its own rows: the default form with
/// one sub-model in the thesis form differs from the default exactly there.
#[test]
fn each_sub_model_switch_moves_its_own_loss() {
    let run = |id: &str, sub: Option<&str>| {
        let mut spec = presets::preset(id).unwrap();
        let mut m = ModelSpec::default();
        if let Some(sub) = sub {
            *m.sub_mut(sub).expect("a sub-model") = Some(Form::Thesis);
        }
        spec.model = Some(m);
        let r = simulate(&Vehicle::from_spec(&spec).unwrap(), &route("routes/cycles/udds.csv"), &SimOptions::default()).unwrap();
        move |row: &str| r.balance.iter().find(|b| b.row == row).map_or(0.0, |b| b.net_kj)
    };
    for (id, sub, row) in [
        ("i3-2014", "driveline", "driveline_loss"),
        ("i3-2014", "motor", "motor_loss"),
        ("i3-2014", "regen", "friction_brake_loss"),
        ("camry-2018", "transmission", "transmission_loss"),
        ("camry-2018", "overrun", "engine_decel_loss"),
        ("insight-2010", "gearing", "engine_loss"),
    ] {
        let (d, t) = (run(id, None), run(id, Some(sub)));
        assert!((d(row) - t(row)).abs() > 1.0, "{id} {sub}: {row} {} vs {}", d(row), t(row));
        assert_eq!(d("road_load"), t("road_load"), "{id} {sub}: the road load is not a sub-model's");
    }
}

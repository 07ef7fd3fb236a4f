//! Property tests (proptest) of the model's invariants on random inputs:
//! energy closes per component on random routes, presets and perturbed
//! vehicles; more load never costs less energy; a drive cycle and its node
//! form have the same kinematics; route CSV/JSON round-trip exactly; drawn
//! profiles obey their limits; measured trips joined end to end keep each
//! trip's samples, grade and energy.
//!
//! Strategies build valid inputs by construction from plain numbers and
//! vectors (the only filter is the cycle's "some driving"), so failures
//! shrink to short routes and round numbers. `failure_persistence` is off:
//! the tests write no files. Tests marked `#[ignore = "bug: ..."]` reproduce
//! model bugs the properties found (`cargo test --test properties --
//! --ignored` runs them; they fail until the bugs are fixed).

use ecoroute::io::{route_csv, route_json};
use ecoroute::presets;
use ecoroute::profile::{Profile, Stretch};
use ecoroute::route::segment;
use ecoroute::sim::{simulate, SimOptions, SimResult};
use ecoroute::vehicle::{PowertrainKind, Vehicle, VehicleSpec};
use ecoroute::{Node, Route};
use proptest::prelude::*;
use proptest::test_runner::Config as ProptestConfig;

// ---------------------------------------------------------------- helpers

/// Every preset id and every named variant (`id:variant`).
fn vehicle_ids() -> Vec<String> {
    let mut ids = Vec::new();
    for (id, _) in presets::PRESETS {
        let spec = presets::preset(id).unwrap();
        ids.push(id.to_string());
        if let Some(v) = &spec.variants {
            ids.extend(v.keys().map(|k| format!("{id}:{k}")));
        }
    }
    ids
}

/// Options that may be null in a result (serde writes `None` as null; a NaN
/// f64 also becomes null, so nulls anywhere else are failures).
fn may_be_null(path: &str) -> bool {
    path.ends_with(".mpg")
        || path.ends_with(".mpgge")
        || path.ends_with(".l_per_100km")
        || path.ends_with(".mean_engine_speed_moving_rpm")
        || path.ends_with(".fuel_share_pct")
        || path.ends_with(".charge_balanced")
        || path.ends_with(".mode")
}

/// Every number in the serialized result is finite.
fn all_finite(r: &SimResult) -> Result<(), String> {
    fn walk(v: &serde_json::Value, path: &str) -> Result<(), String> {
        use serde_json::Value;
        match v {
            Value::Number(n) if !n.as_f64().is_some_and(f64::is_finite) => Err(format!("{path} = {n}")),
            Value::Null if !may_be_null(path) => Err(format!("{path} is null (NaN or infinity?)")),
            Value::Array(a) => a.iter().enumerate().try_for_each(|(i, x)| walk(x, &format!("{path}[{i}]"))),
            Value::Object(m) => m.iter().try_for_each(|(k, x)| walk(x, &format!("{path}.{k}"))),
            _ => Ok(()),
        }
    }
    walk(&serde_json::to_value(r).map_err(|e| e.to_string())?, "result")
}

/// The whole-result checks of properties 1 and 2.
fn check_result(route: &Route, res: &SimResult) -> Result<(), TestCaseError> {
    prop_assert!(!res.closure.is_empty());
    for c in &res.closure {
        prop_assert!(c.relative_error < 1e-9, "{} does not balance: {:e}", c.component, c.relative_error);
    }
    if let Err(e) = all_finite(res) {
        return Err(TestCaseError::fail(e));
    }
    let s = &res.summary;
    let t = route.total_time_s();
    prop_assert!((s.time_s - t).abs() <= 1e-9 * t.max(1.0), "time {} vs route {}", s.time_s, t);
    prop_assert!((s.distance_m - route.total_distance_m()).abs() <= 1e-9 * s.distance_m.abs().max(1.0));
    let trace_t: f64 = res.trace.iter().map(|x| x.dt_s).sum();
    prop_assert!((trace_t - s.time_s).abs() <= 1e-9 * t.max(1.0), "trace time {trace_t} vs {}", s.time_s);
    Ok(())
}

// ------------------------------------------------------------- strategies

/// One drawn node before it is made consistent: a step to it, a speed
/// (`None`: stopped), its grade and, if stopped, its idle time.
type RawNode = (f64, Option<f64>, f64, f64);

/// Turns raw nodes into a route that obeys `Route::validate` by construction:
/// two stopped nodes in a row share a distance (the zero-length segment
/// `validate` allows), every other step is positive; idle only at stops.
fn build_route(name: String, start_m: f64, raw: Vec<RawNode>) -> Route {
    let mut nodes: Vec<Node> = Vec::with_capacity(raw.len());
    let mut x = start_m;
    for (i, (step, speed, grade, idle)) in raw.into_iter().enumerate() {
        let v = speed.unwrap_or(0.0);
        if i > 0 {
            let prev_stopped = nodes[i - 1].speed_mps == 0.0;
            if !(prev_stopped && v == 0.0) {
                x += step;
            }
        }
        nodes.push(Node { distance_m: x, speed_mps: v, grade_pct: grade, idle_s: if v == 0.0 { idle } else { 0.0 } });
    }
    Route::new(name, nodes).expect("strategy builds valid routes")
}

/// Structurally valid routes for the simulation: 2–300 nodes, steps of
/// 1–500 m, speeds 0 or 0.1–40 m/s, grades −15..15 %, idle 0–600 s.
fn sim_route() -> impl Strategy<Value = Route> {
    let speed = prop_oneof![1 => Just(None), 4 => (0.1f64..40.0).prop_map(Some)];
    let idle = prop_oneof![Just(0.0), 0.0f64..600.0];
    prop::collection::vec((1.0f64..500.0, speed, -15.0f64..15.0, idle), 2..=300)
        .prop_map(|raw| build_route("random".into(), 0.0, raw))
}

/// A full-precision f64 of magnitude up to `hi`, spread over many decades
/// (so the shortest round-trip form of small and large numbers is exercised).
fn wide(hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        0.0..hi,
        (0.0..hi, 0i32..15).prop_map(|(m, e)| m * 10f64.powi(-e)),
        Just(0.0),
    ]
}

fn signed_wide(hi: f64) -> impl Strategy<Value = f64> {
    (wide(hi), any::<bool>()).prop_map(|(x, neg)| if neg { -x } else { x })
}

/// Awkward route names: unicode, quotes, commas, `#`, backslashes, JSON and
/// CSV syntax, tabs and inner spaces (no newlines; see property 5).
fn awkward_name() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("\"".to_string()),
        Just("'".to_string()),
        Just(",".to_string()),
        Just("#".to_string()),
        Just("\\".to_string()),
        Just("name:".to_string()),
        Just("{\"x\": [1, 2]}".to_string()),
        Just(" ".to_string()),
        Just("\t".to_string()),
        Just("Zürich–Genève".to_string()),
        Just("東京".to_string()),
        Just("🚗💨".to_string()),
        Just("\u{feff}".to_string()),
        Just("\u{200b}".to_string()),
        "[a-zA-Z0-9]{1,6}",
        "\\PC{1,4}",
    ];
    prop::collection::vec(piece, 0..8).prop_map(|v| v.concat())
}

/// Valid routes with full-precision values anywhere in the accepted ranges.
fn io_route() -> impl Strategy<Value = Route> {
    let moving = prop_oneof![1e-3f64..=100.0, (1.0f64..10.0, 0i32..9).prop_map(|(m, e)| m * 10f64.powi(-e))];
    let speed = prop_oneof![1 => Just(None), 4 => moving.prop_map(Some)];
    // Steps of at least 1e-5 m: with starts up to 1e5 m a smaller step
    // could vanish in the addition and make a zero-length moving segment.
    let step = prop_oneof![1e-3f64..1000.0, (1.0f64..10.0, 0i32..6).prop_map(|(m, e)| m * 10f64.powi(-e))];
    let raw = prop::collection::vec((step, speed, signed_wide(60.0), wide(1e6)), 2..=60);
    (awkward_name(), signed_wide(1e5), raw).prop_map(|(name, start, raw)| build_route(name, start, raw))
}

// ------------------------------------------------------------------ tests

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, failure_persistence: None, ..ProptestConfig::default() })]

    /// 1. Every component closes, every number is finite and the time is the
    /// route's, on random routes × every preset and variant × random SOC.
    #[test]
    fn energy_closes_on_random_routes_and_presets(
        route in sim_route(),
        id in prop::sample::select(vehicle_ids()),
        soc in prop::option::of(0.0f64..=100.0),
        balance in prop::bool::weighted(0.15),
    ) {
        let v = Vehicle::from_spec(&presets::preset(&id).unwrap()).unwrap();
        let opts = SimOptions {
            soc_initial_pct: if v.battery.is_some() { soc } else { None },
            charge_balance: balance,
            record_trace: true,
        };
        let res = simulate(&v, &route, &opts);
        prop_assert!(res.is_ok(), "{id}: {:?}", res.err());
        check_result(&route, &res.unwrap())?;
    }
}

/// A random, physically bounded perturbation of a vehicle spec.
#[derive(Debug, Clone)]
struct Perturbation {
    mass: f64,
    a: f64,
    b: f64,
    c: f64,
    accessory_w: Option<f64>,
    motor_torque: f64,
    battery_capacity: f64,
    displacement: Option<f64>,
}

fn perturbation() -> impl Strategy<Value = Perturbation> {
    (
        0.7f64..1.5,
        (0.5f64..2.0, 0.5f64..2.0, 0.5f64..2.0),
        prop::option::of(0.0f64..5000.0),
        0.5f64..2.0,
        0.3f64..3.0,
        prop::option::of(0.5f64..2.0),
    )
        .prop_map(|(mass, (a, b, c), accessory_w, motor_torque, battery_capacity, displacement)| Perturbation {
            mass,
            a,
            b,
            c,
            accessory_w,
            motor_torque,
            battery_capacity,
            displacement,
        })
}

fn perturb(spec: &mut VehicleSpec, p: &Perturbation) {
    spec.glider.mass_kg *= p.mass;
    spec.glider.epa_a_lbf *= p.a;
    spec.glider.epa_b_lbf_per_mph *= p.b;
    spec.glider.epa_c_lbf_per_mph2 *= p.c;
    if p.accessory_w.is_some() {
        spec.accessory_w = p.accessory_w;
    }
    if let Some(m) = spec.motor.as_mut() {
        m.max_torque_nm *= p.motor_torque;
    }
    if let Some(b) = spec.battery.as_mut() {
        b.capacity_kwh *= p.battery_capacity;
    }
    if let (Some(e), Some(k)) = (spec.engine.as_mut(), p.displacement) {
        e.displacement_l *= k;
        e.max_torque_nm = None; // derived from the displacement
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 768, failure_persistence: None, ..ProptestConfig::default() })]

    /// 2. Perturbed vehicles (within physical bounds) are accepted and still
    /// close every balance with finite outputs.
    #[test]
    fn energy_closes_for_perturbed_vehicles(
        route in sim_route(),
        id in prop::sample::select(vehicle_ids()),
        p in perturbation(),
        soc in prop::option::of(0.0f64..=100.0),
    ) {
        let mut spec = presets::preset(&id).unwrap();
        perturb(&mut spec, &p);
        let v = Vehicle::from_spec(&spec);
        prop_assert!(v.is_ok(), "{id} {p:?}: {:?}", v.err());
        let v = v.unwrap();
        let opts = SimOptions { soc_initial_pct: if v.battery.is_some() { soc } else { None }, ..SimOptions::default() };
        let res = simulate(&v, &route, &opts);
        prop_assert!(res.is_ok(), "{id}: {:?}", res.err());
        check_result(&route, &res.unwrap())?;
    }
}

/// Cruise-heavy drawn routes on flat or uphill ground: 1–5 stretches of
/// 300–3000 m, limits 10–35 m/s, grades 0–6 %, no stops but the end.
fn propel_profile() -> impl Strategy<Value = Profile> {
    prop::collection::vec((300.0f64..3000.0, 10.0f64..35.0, prop_oneof![Just(0.0), 0.0f64..6.0]), 1..=5).prop_map(|s| Profile {
        name: "uphill".into(),
        stretches: s.into_iter().map(|(length_m, speed_limit_mps, grade_pct)| Stretch { length_m, speed_limit_mps, grade_pct, stop_s: None }).collect(),
        accel_mps2: None,
        decel_mps2: None,
    })
}

fn run_spec(spec: &VehicleSpec, route: &Route) -> SimResult {
    let v = Vehicle::from_spec(spec).unwrap();
    simulate(&v, route, &SimOptions::default()).unwrap()
}

/// Base spec and the four heavier-load variants of property 3.
fn loaded_variants(id: &str, mass: f64, extra_w: f64, drag: f64, rolling: f64) -> (VehicleSpec, Vec<(&'static str, VehicleSpec)>) {
    let base = presets::preset(id).unwrap();
    let default_acc = if base.powertrain == PowertrainKind::Bev { 200.0 } else { 600.0 };
    let mut heavier = base.clone();
    heavier.glider.mass_kg *= mass;
    let mut hvac = base.clone();
    hvac.accessory_w = Some(base.accessory_w.unwrap_or(default_acc) + extra_w);
    let mut draggier = base.clone();
    draggier.glider.epa_c_lbf_per_mph2 *= drag;
    let mut tyres = base.clone();
    tyres.glider.epa_a_lbf *= rolling;
    (base, vec![("mass", heavier), ("accessory", hvac), ("drag", draggier), ("rolling", tyres)])
}

/// `x` is not below `base` (a relative 1e-12 allows for rounding when a
/// factor is ~1).
fn not_below(x: f64, base: f64) -> bool {
    x >= base - 1e-12 * base.abs()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, failure_persistence: None, ..ProptestConfig::default() })]

    /// 3. On propel-dominated routes more mass, accessory power, aero drag
    /// (EPA C) or rolling resistance (EPA A) never lowers the energy.
    ///
    /// BEVs (camaro-bev, leaf-2013): `summary.energy_kj` never drops.
    ///
    /// Conventional vehicles (camaro-conv, fusion-2012): the same. This
    /// held only once the gear is chosen with the throttle of the gear
    /// considered and the transmission kicks down beyond WOT
    /// (`Transmission::select_gear`, `kickdown`): with the thesis' throttle
    /// of the two previous nodes the gear hunted and could lock into top
    /// gear beyond WOT, and more load gave less fuel (2–3 in 1,200 cases;
    /// `conventional_energy_never_drops_with_more_load` keeps the two found).
    /// Where both runs are in the same gear and drive case on an
    /// accelerating or climbing step, the fuel power of that step never
    /// drops either (same engine speed: more power, more fuel).
    ///
    /// Not for camaro-phev: its three-mode strategy (3.4.4.3) switches the
    /// engine and the charge/discharge modes on thresholds and timers, so a
    /// larger load may shift a mode change and end with a different SOC;
    /// its `energy_kj` (fuel + grid, or SOC-corrected fuel) is allowed to be
    /// non-monotonic in the load.
    #[test]
    fn more_load_never_lowers_energy(
        profile in propel_profile(),
        id in prop::sample::select(vec!["camaro-bev", "camaro-conv", "leaf-2013", "fusion-2012"]),
        mass in 1.0f64..1.5,
        extra_w in 0.0f64..3000.0,
        drag in 1.0f64..2.0,
        rolling in 1.0f64..2.0,
    ) {
        let route = profile.to_route().unwrap();
        let (base_spec, loaded) = loaded_variants(id, mass, extra_w, drag, rolling);
        let base = run_spec(&base_spec, &route);
        let e0 = base.summary.energy_kj;
        prop_assert!(e0 > 0.0, "{id}: {e0}");
        for (what, spec) in loaded {
            let r = run_spec(&spec, &route);
            let e = r.summary.energy_kj;
            prop_assert!(not_below(e, e0), "{id}: more {what} gave {e} kJ < {e0} kJ");
            if base_spec.powertrain == PowertrainKind::Bev {
                continue;
            }
            prop_assert_eq!(r.trace.len(), base.trace.len());
            for (a, b) in r.trace.iter().zip(&base.trace) {
                if a.gear == b.gear && a.case == b.case && a.accel_mps2 >= 0.0 && a.grade_pct >= 0.0 {
                    prop_assert!(not_below(a.fuel_w, b.fuel_w),
                        "{id}: more {what} gave {} W < {} W of fuel at {} m in gear {}", a.fuel_w, b.fuel_w, a.distance_m, a.gear);
                }
            }
        }
    }
}

/// The whole-route monotonicity of property 3 for conventional vehicles,
/// on the two inputs property 3 found (shrunk) while the gear followed the
/// thesis' throttle of the two previous nodes; more rolling resistance then
/// lowered the fuel:
/// - fusion-2012, 1000 m at 19 m/s on 3 %, EPA A ×1.1: 4089.2 → 4070.4 kJ:
///   in the 19 m/s climb the gear hunted with period 3 (6, 6, 4, 6, 6, 4, …)
///   and which lower gear it hunted to changed with the load. Now it holds
///   5th: 4083.9 → 4109.5 kJ.
/// - camaro-conv, 1590 m at 34.86 m/s on 5.19 %, EPA A ×1.655: 12124 →
///   11575 kJ: Table D-3's 7th/8th-gear rows ran the gear up to 8th, where
///   the engine was asked for ~750 N·m (beyond WOT) at ~2000 rpm instead of
///   ~280 N·m at ~5000 rpm in 4th. Now it kicks down: 12147 → 12824 kJ.
#[test]
fn conventional_energy_never_drops_with_more_load() {
    let cases = [("fusion-2012", 1000.0, 19.0, 3.0, 1.1), ("camaro-conv", 1590.007713612159, 34.86387254299738, 5.192399032014976, 1.6552691733637235)];
    for (id, length_m, speed_limit_mps, grade_pct, rolling) in cases {
        let route = Profile { name: "hill".into(), stretches: vec![Stretch { length_m, speed_limit_mps, grade_pct, stop_s: None }], accel_mps2: None, decel_mps2: None }.to_route().unwrap();
        let (base, loaded) = loaded_variants(id, 1.0, 0.0, 1.0, rolling);
        let e0 = run_spec(&base, &route).summary.energy_kj;
        let e = run_spec(&loaded[3].1, &route).summary.energy_kj;
        assert!(not_below(e, e0), "{id}: EPA A ×{rolling} gave {e} kJ < {e0} kJ");
    }
}

/// 1 Hz cycles: runs of standstill (zeros) and of driving (0.1–35 m/s).
fn cycle() -> impl Strategy<Value = Vec<f64>> {
    let run = prop_oneof![
        (1usize..20).prop_map(|n| vec![0.0; n]),
        prop::collection::vec(0.1f64..35.0, 1..40),
    ];
    // At least one moving sample: an all-standstill cycle is refused by
    // `from_cycle` (see `an_all_standstill_cycle_is_a_route`).
    prop::collection::vec(run, 1..20)
        .prop_map(|runs| runs.concat())
        .prop_filter("a cycle needs 2 samples and some driving", |v| v.len() >= 2 && v.iter().any(|&x| x > 0.0))
}

/// A cycle that only stands still is a valid drive (idle at one place; a
/// route of two stopped nodes at one distance passes `Route::validate`).
#[test]
fn an_all_standstill_cycle_is_a_route() {
    let r = Route::from_cycle("wait", &[0.0, 1.0], &[0.0, 0.0], None).unwrap();
    assert_eq!(r.total_time_s(), 1.0);
    assert_eq!(r.total_distance_m(), 0.0);
}

/// Linear interpolation of a time series (times non-decreasing).
fn speed_at(t: &[f64], v: &[f64], at: f64) -> f64 {
    let k = t.partition_point(|&x| x < at);
    if k == 0 {
        return v[0];
    }
    if k == t.len() {
        return v[k - 1];
    }
    if t[k] == at {
        return v[k];
    }
    let (t0, t1, v0, v1) = (t[k - 1], t[k], v[k - 1], v[k]);
    v0 + (v1 - v0) * (at - t0) / (t1 - t0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, failure_persistence: None, ..ProptestConfig::default() })]

    /// 4. A cycle and its node form give the same kinematics: the node
    /// form's time series is the cycle with the inside of each standstill
    /// run merged into idle time (only its first and last samples remain:
    /// the instant the car stops and the instant it leaves), and its speed
    /// is the cycle's at every sample time.
    #[test]
    fn cycle_and_node_form_have_the_same_kinematics(speeds in cycle()) {
        let n = speeds.len();
        let times: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let r = Route::from_cycle("cycle", &times, &speeds, None);
        prop_assert!(r.is_ok(), "{:?}", r.err());
        let r = r.unwrap();
        let duration = (n - 1) as f64;
        prop_assert!((r.total_time_s() - duration).abs() < 1e-9, "{} vs {duration}", r.total_time_s());
        let (t, v) = r.to_time_series();
        // Expected: drop samples strictly inside a standstill run.
        let keep = |k: usize| !(speeds[k] == 0.0 && k > 0 && k + 1 < n && speeds[k - 1] == 0.0 && speeds[k + 1] == 0.0);
        let (et, ev): (Vec<f64>, Vec<f64>) = (0..n).filter(|&k| keep(k)).map(|k| (times[k], speeds[k])).unzip();
        prop_assert_eq!(t.len(), et.len(), "{:?} vs {:?}", t, et);
        prop_assert_eq!(&v, &ev);
        for (a, b) in t.iter().zip(&et) {
            prop_assert!((a - b).abs() < 1e-9, "time {a} vs {b}");
        }
        for k in 0..n {
            let s = speed_at(&t, &v, times[k]);
            prop_assert!((s - speeds[k]).abs() < 1e-9, "at {} s: {s} vs {}", times[k], speeds[k]);
        }
        let dist: f64 = speeds.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
        prop_assert!((r.total_distance_m() - dist).abs() < 1e-9 * dist.max(1.0));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, failure_persistence: None, ..ProptestConfig::default() })]

    /// 5a. Route JSON: parse(write(r)) == r, names included.
    #[test]
    fn route_json_round_trips(route in io_route()) {
        let text = route_json::write(&route);
        let back = route_json::parse("r.json", &text);
        prop_assert!(back.is_ok(), "{:?}\n{text}", back.err());
        prop_assert_eq!(back.unwrap(), route, "{}", text);
    }

    /// 5b. Route CSV: parse(write(r)) == r; `write` puts the name in a
    /// `# name:` comment with newlines replaced by spaces. The name is
    /// exact (names with outer white space are written quoted; see
    /// `route_csv_round_trips_names_with_outer_spaces` below).
    #[test]
    fn route_csv_round_trips(route in io_route()) {
        let text = route_csv::write(&route);
        let back = route_csv::parse("r.csv", &text);
        prop_assert!(back.is_ok(), "{:?}\n{text}", back.err());
        let back = back.unwrap();
        prop_assert_eq!(&back.nodes, &route.nodes, "{}", text);
        let expected = route.name.replace(['\n', '\r'], " ");
        prop_assert_eq!(back.name.as_str(), expected.as_str(), "{}", text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, failure_persistence: None, ..ProptestConfig::default() })]

    /// 5c. The exact CSV round trip `write`'s doc promises, for names that
    /// begin or end with white space (written quoted since this test found
    /// that a plain `# name:` value lost it).
    #[test]
    fn route_csv_round_trips_names_with_outer_spaces(
        route in io_route(),
        pad in prop_oneof![Just(" "), Just("\t"), Just("\u{a0}"), Just("\u{3000}")],
    ) {
        let route = Route { name: format!("{pad}{}{pad}", route.name), ..route };
        let back = route_csv::parse("r.csv", &route_csv::write(&route)).unwrap();
        prop_assert_eq!(back.name, route.name);
    }
}

/// Drawn profiles: 1–8 stretches of 50–5000 m, limits 3–35 m/s, grades
/// −8..8 %, an optional stop of 0–60 s, default or random driver rates.
fn drawn_profile() -> impl Strategy<Value = Profile> {
    let stretch = (50.0f64..5000.0, 3.0f64..35.0, prop_oneof![Just(0.0), -8.0f64..8.0], prop::option::of(prop_oneof![Just(0.0), 0.0f64..60.0]))
        .prop_map(|(length_m, speed_limit_mps, grade_pct, stop_s)| Stretch { length_m, speed_limit_mps, grade_pct, stop_s });
    (prop::collection::vec(stretch, 1..=8), prop::option::of(0.1f64..5.0), prop::option::of(0.1f64..8.0))
        .prop_map(|(stretches, accel_mps2, decel_mps2)| Profile { name: "drawn".into(), stretches, accel_mps2, decel_mps2 })
}

/// Property 6's checks on one profile (also replayed on the cases CI found).
fn check_drawn_profile(p: &Profile) -> Result<(), TestCaseError> {
    let r = p.to_route();
    prop_assert!(r.is_ok(), "{:?}", r.err());
    let r = r.unwrap();
    let a_max = p.accel_mps2.unwrap_or(1.0).max(p.decel_mps2.unwrap_or(1.5));
    let mut ends = vec![0.0];
    for s in &p.stretches {
        ends.push(ends.last().unwrap() + s.length_m);
    }
    let total = *ends.last().unwrap();
    prop_assert!((r.total_distance_m() - total).abs() <= 1e-9 * total, "{} vs {total}", r.total_distance_m());
    prop_assert_eq!(r.nodes.first().unwrap().speed_mps, 0.0);
    prop_assert_eq!(r.nodes.last().unwrap().speed_mps, 0.0);
    for w in r.nodes.windows(2) {
        if w[1].distance_m == w[0].distance_m {
            continue;
        }
        // The stretch holding this segment (by its midpoint).
        let mid = 0.5 * (w[0].distance_m + w[1].distance_m);
        let k = ends.partition_point(|&e| e <= mid).clamp(1, p.stretches.len()) - 1;
        let limit = p.stretches[k].speed_limit_mps;
        let tol = 1e-9 + 1e-12 * limit;
        prop_assert!(w[0].speed_mps <= limit + tol && w[1].speed_mps <= limit + tol,
            "stretch {k} (limit {limit}): {} -> {} m/s at {} m", w[0].speed_mps, w[1].speed_mps, w[0].distance_m);
        let s = segment(&w[0], &w[1]);
        // a = Δ(v²)/(2·dx): on a millimetre segment far along the route
        // the rounding of the two distances (a few ulps of ~km) is a
        // relative error of ε·x/dx in a (CI found 1.2e-9 over 5.15 m/s²
        // at 4,545 m over 1.6 mm); the bound allows for it.
        let a_tol = 1e-9 + a_max * 8.0 * f64::EPSILON * w[1].distance_m / s.dx_m.max(f64::MIN_POSITIVE);
        prop_assert!(s.accel_mps2.abs() <= a_max + a_tol, "accel {} > {a_max} at {} m (dx {})", s.accel_mps2, w[0].distance_m, s.dx_m);
    }
    // Every requested stop is a node at speed 0 holding its idle time.
    for (k, s) in p.stretches.iter().enumerate() {
        if let Some(stop) = s.stop_s {
            let at = ends[k + 1];
            let node = r.nodes.iter().find(|n| (n.distance_m - at).abs() <= 1e-9 * at);
            prop_assert!(node.is_some_and(|n| n.speed_mps == 0.0 && n.idle_s == stop), "stop {k} at {at} m: {:?}", node);
        }
    }
    let idle: f64 = p.stretches.iter().filter_map(|s| s.stop_s).sum();
    let route_idle: f64 = r.nodes.iter().map(|n| n.idle_s).sum();
    prop_assert!((idle - route_idle).abs() <= 1e-9 * idle.max(1.0));
    Ok(())
}

/// A case CI's random run found (2026-12-15): 1.6 mm segments 4.5 km along,
/// where the distances' rounding shows in the computed acceleration.
#[test]
fn drawn_profile_with_a_millimetre_segment_far_along() {
    let st = |length_m: f64, speed_limit_mps: f64| Stretch { length_m, speed_limit_mps, grade_pct: 0.0, stop_s: None };
    let p = Profile { name: "drawn".into(), stretches: vec![st(4495.338290525338, 3.0), st(50.0, 5.688307757687182), st(50.0, 5.686852536453748)], accel_mps2: None, decel_mps2: Some(5.154046514961909) };
    check_drawn_profile(&p).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, failure_persistence: None, ..ProptestConfig::default() })]

    /// 6. A drawn profile becomes a valid route that keeps to every limit
    /// and to the driver's rates and is exactly as long as its stretches.
    #[test]
    fn drawn_profiles_keep_their_limits(p in drawn_profile()) {
        check_drawn_profile(&p)?;
    }
}

/// A measured trip of 3–200 samples: time steps 0.1–5 s from a random
/// start, speeds 0–40 m/s, battery power −60…120 kW, elevation on a random
/// walk, ambient optional.
fn measured_trip() -> impl Strategy<Value = ecoroute::io::measured::MeasuredTrip> {
    (3usize..200, -1.0e4f64..1.0e4, any::<bool>()).prop_flat_map(|(n, t0, with_ambient)| {
        (
            prop::collection::vec(0.1f64..5.0, n),
            prop::collection::vec(0.0f64..40.0, n),
            prop::collection::vec(-60.0f64..120.0, n),
            prop::collection::vec(-2.0f64..2.0, n),
            -20.0f64..35.0,
        )
            .prop_map(move |(dt, v, p, dz, amb)| {
                let mut rows = Vec::with_capacity(n);
                let (mut t, mut z) = (t0, 300.0);
                for k in 0..n {
                    t += dt[k];
                    z += dz[k];
                    rows.push(if with_ambient { format!("{t},{},{z},{},{amb}", v[k], p[k]) } else { format!("{t},{},{z},{}", v[k], p[k]) });
                }
                let head = if with_ambient { "time_s,speed_mps,elevation_m,battery_power_kw,ambient_c" } else { "time_s,speed_mps,elevation_m,battery_power_kw" };
                ecoroute::io::measured::parse("p.csv", &format!("{head}\n{}\n", rows.join("\n"))).unwrap()
            })
    })
}

/// Trapezoidal energy of a trip's battery power between its first and last sample, J.
fn battery_energy_j(t: &ecoroute::io::measured::MeasuredTrip) -> f64 {
    let p = t.battery_power_w.as_ref().unwrap();
    t.time_s.windows(2).zip(p.windows(2)).map(|(w, q)| 0.5 * (q[0] + q[1]) * (w[1] - w[0])).sum()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// 7. Trips joined end to end keep every sample of each, in order, with
    /// time strictly increasing; each trip's own energy is there, plus the
    /// one JOIN_GAP_S step between trips; each trip keeps its own grade; the
    /// ambient stays only if every trip has it; the CSV text reads back.
    #[test]
    fn joined_trips_keep_each_trip(trips in prop::collection::vec(measured_trip(), 1..4)) {
        use ecoroute::io::measured::{MeasuredTrip, JOIN_GAP_S};
        let j = MeasuredTrip::join(&trips).unwrap();
        let n: usize = trips.iter().map(|t| t.time_s.len()).sum();
        prop_assert_eq!(j.time_s.len(), n);
        prop_assert!(j.time_s.windows(2).all(|w| w[1] > w[0]));
        let (mut at, mut gaps_j) = (0usize, 0.0);
        // (One trip is returned as it is, with its elevation.)
        let p = j.battery_power_w.as_ref().unwrap();
        for (i, t) in trips.iter().enumerate() {
            let m = t.time_s.len();
            prop_assert_eq!(&j.speed_mps[at..at + m], &t.speed_mps[..]);
            prop_assert_eq!(&p[at..at + m], &t.battery_power_w.as_ref().unwrap()[..]);
            let w = ecoroute::io::measured::DEFAULT_GRADE_WINDOW_M;
            prop_assert_eq!(&j.grade_series_pct(w)[at..at + m], &t.grade_series_pct(w)[..]);
            for k in 1..m {
                let (a, b) = (j.time_s[at + k] - j.time_s[at + k - 1], t.time_s[k] - t.time_s[k - 1]);
                prop_assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()) + 1e-6, "step {} of trip {}: {} vs {}", k, i, a, b);
            }
            if i > 0 {
                prop_assert!((j.time_s[at] - j.time_s[at - 1] - JOIN_GAP_S).abs() < 1e-6);
                gaps_j += 0.5 * (p[at - 1] + p[at]) * (j.time_s[at] - j.time_s[at - 1]);
            }
            at += m;
        }
        let parts: f64 = trips.iter().map(battery_energy_j).sum();
        let whole = battery_energy_j(&j);
        prop_assert!((whole - parts - gaps_j).abs() <= 1e-6 * (1.0 + whole.abs()), "{} vs {} + {}", whole, parts, gaps_j);
        prop_assert_eq!(j.ambient_c.is_some(), trips.iter().all(|t| t.ambient_c.is_some()));
        let back = ecoroute::io::measured::parse("j.csv", &j.to_csv(&j.notes)).unwrap();
        prop_assert_eq!(&back.time_s, &j.time_s);
        prop_assert_eq!(&back.battery_power_w, &j.battery_power_w);
    }
}

/// A preset's JSON with random edits: numbers scaled, optional keys dropped,
/// a key the preset lacks added (what the page's vehicle form does to it).
fn edited_preset() -> impl Strategy<Value = (serde_json::Value, serde_json::Value)> {
    let ids: Vec<&'static str> = presets::PRESETS.iter().map(|(id, _)| *id).collect();
    (prop::sample::select(ids), prop::collection::vec((0usize..64, 0.5f64..2.0, 0u8..3), 0..8)).prop_map(|(id, edits)| {
        let base = serde_json::to_value(presets::preset(id).unwrap()).unwrap();
        let mut cur = base.clone();
        /// Edits the `at`-th leaf (depth first); returns how many leaves it passed.
        fn edit(v: &mut serde_json::Value, at: usize, f: &mut dyn FnMut(&mut serde_json::Value)) -> usize {
            match v {
                serde_json::Value::Object(m) => m.values_mut().fold(0, |n, x| n + if n <= at { edit(x, at - n, f) } else { 0 }),
                leaf => {
                    if at == 0 {
                        f(leaf);
                    }
                    1
                }
            }
        }
        for (at, scale, how) in edits {
            let n = edit(&mut cur.clone(), usize::MAX, &mut |_| {});
            edit(&mut cur, at % n, &mut |leaf| match how {
                0 => if let Some(x) = leaf.as_f64() { *leaf = serde_json::json!(x * scale) },
                1 => *leaf = serde_json::json!({ "added_w": scale }),
                _ => *leaf = serde_json::Value::Null,
            });
        }
        fn drop_nulls(v: &mut serde_json::Value) {
            if let serde_json::Value::Object(m) = v {
                m.retain(|_, x| !x.is_null());
                m.values_mut().for_each(drop_nulls);
            }
        }
        drop_nulls(&mut cur);
        (base, cur)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// 8. The page's vehicle overrides: `patch` is the inverse of `merge`
    /// (merging the patch from a preset to an edited spec gives the edited
    /// spec), and a spec patched against itself is the empty patch.
    #[test]
    fn patch_inverts_merge((base, cur) in edited_preset()) {
        use ecoroute::vehicle::{merge, patch};
        let p = patch(&base, &cur);
        let mut back = base.clone();
        merge(&mut back, &p);
        prop_assert_eq!(&back, &cur);
        prop_assert_eq!(patch(&cur, &cur), serde_json::json!({}));
    }
}

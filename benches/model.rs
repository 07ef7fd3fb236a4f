//! Native benchmarks of the model (criterion). `bench/run.sh` runs them with
//! the browser and FASTSim benchmarks and writes docs/performance.md.
//! Smoke run (each case once): `cargo bench --bench model -- --test`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ecoroute::io::route_csv;
use ecoroute::rank::{rank, Objective};
use ecoroute::sim::{simulate, SimOptions};
use ecoroute::{presets, Route, Vehicle};

fn route(rel: &str) -> Route {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    route_csv::parse(rel, &std::fs::read_to_string(root.join(rel)).unwrap()).unwrap()
}

fn vehicle(id: &str) -> Vehicle {
    Vehicle::from_spec(&presets::preset(id).unwrap()).unwrap()
}

/// A long route made of whole UDDS runs, cut to `nodes` nodes.
fn long_route(nodes: usize) -> Route {
    let udds = route("routes/cycles/udds.csv");
    let times = nodes.div_ceil(udds.nodes.len() - 1) + 1;
    let mut r = udds.repeat(times).unwrap();
    r.nodes.truncate(nodes);
    if let Some(last) = r.nodes.last_mut() {
        last.speed_mps = last.speed_mps.max(0.1);
    }
    r
}

const NO_TRACE: SimOptions = SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: false };

fn cycles(c: &mut Criterion) {
    let mut g = c.benchmark_group("cycle");
    for cyc in ["udds", "hwfet", "us06"] {
        let r = route(&format!("routes/cycles/{cyc}.csv"));
        g.throughput(Throughput::Elements(r.nodes.len() as u64));
        for id in ["camaro-bev", "camaro-conv", "camaro-phev"] {
            let v = vehicle(id);
            g.bench_with_input(BenchmarkId::new(id, cyc), &r, |b, r| b.iter(|| simulate(&v, black_box(r), &NO_TRACE).unwrap()));
        }
    }
    g.finish();
    // The page's call natively: the same request as the browser benchmark's
    // `evaluate <cycle>` (vehicle built from its spec, trace, plot series of
    // up to 2000 points, balance table, ranking), without the wasm boundary.
    let mut g = c.benchmark_group("evaluate");
    for cyc in ["udds", "hwfet", "us06"] {
        let r = route(&format!("routes/cycles/{cyc}.csv"));
        g.throughput(Throughput::Elements(r.nodes.len() as u64));
        for id in ["camaro-bev", "camaro-conv", "camaro-phev"] {
            let req = ecoroute::api::EvaluateRequest {
                vehicle: presets::preset(id).unwrap(),
                routes: vec![r.clone()],
                soc_initial_pct: None,
                charge_balance: false,
                weight: 0.5,
                objective: Objective::Energy,
                max_series_points: None,
            };
            g.bench_with_input(BenchmarkId::new(id, cyc), &req, |b, req| b.iter(|| ecoroute::api::evaluate(black_box(req)).unwrap()));
        }
    }
    g.finish();
    let mut g = c.benchmark_group("charge_balanced");
    let r = route("routes/cycles/udds.csv");
    let v = vehicle("camaro-phev");
    let cb = SimOptions { charge_balance: true, ..NO_TRACE };
    g.bench_function("camaro-phev/udds", |b| b.iter(|| simulate(&v, black_box(&r), &cb).unwrap()));
    g.finish();
}

fn long_and_scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("route_length");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    for n in [1_000usize, 10_000, 100_000, 1_000_000] {
        let r = long_route(n);
        g.throughput(Throughput::Elements(n as u64));
        for id in ["camaro-bev", "camaro-phev"] {
            let v = vehicle(id);
            g.bench_with_input(BenchmarkId::new(id, n), &r, |b, r| b.iter(|| simulate(&v, black_box(r), &NO_TRACE).unwrap()));
        }
    }
    g.finish();
    // The page's case: with the per-node trace recorded.
    let mut g = c.benchmark_group("with_trace");
    let r = long_route(100_000);
    g.sample_size(10).throughput(Throughput::Elements(100_000));
    let v = vehicle("camaro-bev");
    let t = SimOptions { record_trace: true, ..NO_TRACE };
    g.bench_function("camaro-bev/100000", |b| b.iter(|| simulate(&v, black_box(&r), &t).unwrap()));
    g.finish();
}

fn ranking(c: &mut Criterion) {
    let files = ["routes/thesis/town1.csv", "routes/thesis/bypass1.csv", "routes/thesis/town2.csv", "routes/thesis/bypass2.csv", "routes/cycles/udds.csv", "routes/cycles/hwfet.csv", "routes/cycles/us06.csv", "routes/cycles/us06-city.csv", "routes/cycles/us06-hwy.csv", "routes/thesis/sensitivity/H.csv"];
    let routes: Vec<Route> = files.iter().map(|f| route(f)).collect();
    let nodes: usize = routes.iter().map(|r| r.nodes.len()).sum();
    let v = vehicle("camaro-conv");
    let mut g = c.benchmark_group("rank");
    g.throughput(Throughput::Elements(nodes as u64));
    g.bench_function("simulate_and_rank_10_routes", |b| {
        b.iter(|| {
            let s: Vec<_> = routes.iter().map(|r| simulate(&v, r, &NO_TRACE).unwrap().summary).collect();
            rank(&s, 0.5, Objective::Energy).unwrap()
        })
    });
    let s: Vec<_> = routes.iter().map(|r| simulate(&v, r, &NO_TRACE).unwrap().summary).collect();
    g.throughput(Throughput::Elements(10));
    g.bench_function("rerank_10_summaries", |b| b.iter(|| rank(black_box(&s), 0.7, Objective::Energy).unwrap()));
    for n in [1usize, 10, 100] {
        let many: Vec<&Route> = routes.iter().cycle().take(n).collect();
        let nodes: usize = many.iter().map(|r| r.nodes.len()).sum();
        g.throughput(Throughput::Elements(nodes as u64));
        g.bench_with_input(BenchmarkId::new("routes", n), &many, |b, many| {
            b.iter(|| {
                let s: Vec<_> = many.iter().map(|r| simulate(&v, r, &NO_TRACE).unwrap().summary).collect();
                rank(&s, 0.5, Objective::Energy).unwrap()
            })
        });
    }
    g.finish();
}

/// One diagnosis of a measured trip: a synthetic i3 UDDS trip (10 Hz, a
/// 2.5 kW heater injected), parsed, prepared and diagnosed (about 1800
/// model runs of the 1370 s trip); and the preparation alone.
fn diagnosis(c: &mut Criterion) {
    use ecoroute::diagnosis::{diagnose, Adjusted, TripData};
    use ecoroute_synth::{self as synth, Injection, Noise, SynthCar, Target};
    let spec = ecoroute::presets::preset("i3-2014").unwrap();
    let v = Vehicle::from_spec(&spec).unwrap();
    let t = synth::generate(&SynthCar::from_spec(&spec).unwrap(), &Target::from_route(&route("routes/cycles/udds.csv")), Injection::AccessoryPower { watts: 2500.0 }, Noise { level: 1.0 }, 3);
    let trip = ecoroute::io::measured::parse("udds.csv", &t.csv).unwrap();
    let mut g = c.benchmark_group("diagnosis");
    g.sample_size(10);
    g.bench_function("parse_10hz_trip", |b| b.iter(|| ecoroute::io::measured::parse("udds.csv", black_box(&t.csv)).unwrap()));
    g.bench_function("prepare_trip", |b| b.iter(|| TripData::new(black_box(&trip), &v).unwrap()));
    g.bench_function("diagnose_udds_trip", |b| b.iter(|| diagnose(&Adjusted::new(&v), black_box(&trip), None).unwrap()));
    // The same with the vehicle calibrated as the withheld-effect check does
    // (its discrepancy term and drift whitening on every model run).
    let car = SynthCar::from_spec(&spec).unwrap();
    let cal = synth::generate(&car, &ecoroute_lab::check::calibration_target(), Injection::None, Noise { level: 1.0 }, 1000);
    let (adj, _) = ecoroute::diagnosis::calibrate(&v, &ecoroute::io::measured::parse("cal.csv", &cal.csv).unwrap()).unwrap();
    g.bench_function("diagnose_udds_trip_calibrated", |b| b.iter(|| diagnose(&adj, black_box(&trip), None).unwrap()));
    // With the same road driven back as the second trip: validated on it
    // alone, and fitted together with it (`--way-back`).
    let back_t = synth::generate(&car, &Target::from_route(&route("routes/cycles/udds.csv")).reversed(), Injection::AccessoryPower { watts: 2500.0 }, Noise { level: 1.0 }, 4);
    let back = ecoroute::io::measured::parse("udds-back.csv", &back_t.csv).unwrap();
    g.bench_function("diagnose_udds_trip_calibrated_validated", |b| b.iter(|| ecoroute::diagnosis::diagnose_with(&adj, black_box(&trip), Some(&back), false).unwrap()));
    g.bench_function("diagnose_udds_trip_calibrated_way_back", |b| b.iter(|| ecoroute::diagnosis::diagnose_with(&adj, black_box(&trip), Some(&back), true).unwrap()));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = cycles, long_and_scaling, ranking, diagnosis
}
criterion_main!(benches);

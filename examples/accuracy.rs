//! Writes docs/accuracy.md: the model's thesis and default forms, uncalibrated,
//! against EPA's dynamometer results and real trips, with FASTSim 3.1.0
//! where it bundles the same car, and the effect of each sub-model switch.
//!
//!   cargo run --release --example accuracy             # rewrite the report
//!   cargo run --release --example accuracy -- --check docs/accuracy.md
//!
//! Measurements are read from ../shared/reference (EPA Test Car List rows,
//! TU Munich i3 trips, ANL Camry tests); FASTSim's figures from
//! bench/fastsim/accuracy.csv (`bash bench/fastsim/accuracy.sh` rewrites it).

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;

use ecoroute::diagnosis::trip::TripData;
use ecoroute::io::{measured, route_csv};
use ecoroute::model::{Form, ModelSpec, SUB_MODELS};
use ecoroute::sim::{simulate, SimOptions};
use ecoroute::units::{J_PER_KWH, KG_PER_LB, KWH_PER_GGE, M_PER_MILE};
use ecoroute::vehicle::{PowertrainKind, Vehicle, VehicleSpec};
use ecoroute::{presets, Route};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn reference() -> PathBuf {
    root().join("../shared/reference")
}

// ---------------------------------------------------------------------------
// EPA rows

/// One EPA test the model is compared with: the Test Car List rows of the
/// preset's configuration and test procedure.
struct EpaTest {
    preset: &'static str,
    /// Rows: `query` column, `Represented Test Veh Model`, displacement, ETW.
    query: &'static str,
    model: &'static str,
    displacement: &'static str,
    etw: &'static str,
    procedure: &'static str,
    fuel: &'static str,
    cycle: Cycle,
}

#[derive(Clone, Copy, PartialEq)]
enum Cycle {
    Udds,
    Hwfet,
    Us06,
    /// FTP-75: bags 1 (transient), 2 (stabilized), 3 (transient), EPA's
    /// 0.43/0.57 weighting. The model has no cold start: bag 1 runs hot.
    Ftp,
}

impl Cycle {
    fn name(self) -> &'static str {
        match self {
            Cycle::Udds => "UDDS",
            Cycle::Hwfet => "HWFET",
            Cycle::Us06 => "US06",
            Cycle::Ftp => "FTP-75",
        }
    }

    /// The cycle's file in routes/cycles and its id in bench/fastsim/accuracy.csv.
    fn id(self) -> &'static str {
        match self {
            Cycle::Udds => "udds",
            Cycle::Hwfet => "hwfet",
            Cycle::Us06 => "us06",
            Cycle::Ftp => "ftp",
        }
    }
}

const GAS: &str = "Tier 2 Cert Gasoline";
const ELEC: &str = "Electricity";

/// The preset × test rows of the issue: each preset's own TCL configuration
/// (presets/README.md says which row each preset was built from).
const EPA_TESTS: &[EpaTest] = &[
    EpaTest { preset: "leaf-2013", query: "2013 Nissan Leaf", model: "NISSAN LEAF S", displacement: "99.999", etw: "3625", procedure: "Charge Depleting UDDS", fuel: ELEC, cycle: Cycle::Udds },
    EpaTest { preset: "leaf-2013", query: "2013 Nissan Leaf", model: "NISSAN LEAF S", displacement: "99.999", etw: "3625", procedure: "Charge Depleting Highway", fuel: ELEC, cycle: Cycle::Hwfet },
    EpaTest { preset: "i3-2014", query: "2014 BMW i3 (holdout dataset vehicle)", model: "I3 BEV", displacement: "0.01", etw: "3125", procedure: "Charge Depleting UDDS", fuel: ELEC, cycle: Cycle::Udds },
    EpaTest { preset: "i3-2014", query: "2014 BMW i3 (holdout dataset vehicle)", model: "I3 BEV", displacement: "0.01", etw: "3125", procedure: "Charge Depleting Highway", fuel: ELEC, cycle: Cycle::Hwfet },
    EpaTest { preset: "fusion-2012", query: "2012 Ford Fusion", model: "Fusion", displacement: "3.0", etw: "3750", procedure: "Federal fuel 2-day exhaust (w/can load)", fuel: GAS, cycle: Cycle::Ftp },
    EpaTest { preset: "fusion-2012", query: "2012 Ford Fusion", model: "Fusion", displacement: "3.0", etw: "3750", procedure: "HWFE", fuel: GAS, cycle: Cycle::Hwfet },
    EpaTest { preset: "chrysler300-2012", query: "2012 Dodge Charger 8-spd (300 twin, context)", model: "Charger", displacement: "3.6", etw: "4250", procedure: "Federal fuel 2-day exhaust (w/can load)", fuel: GAS, cycle: Cycle::Ftp },
    EpaTest { preset: "chrysler300-2012", query: "2012 Dodge Charger 8-spd (300 twin, context)", model: "Charger", displacement: "3.6", etw: "4250", procedure: "HWFE", fuel: GAS, cycle: Cycle::Hwfet },
    EpaTest { preset: "sonata-2013", query: "2013 Hyundai Sonata", model: "SONATA", displacement: "2.4", etw: "3500", procedure: "Federal fuel 2-day exhaust (w/can load)", fuel: GAS, cycle: Cycle::Ftp },
    EpaTest { preset: "sonata-2013", query: "2013 Hyundai Sonata", model: "SONATA", displacement: "2.4", etw: "3500", procedure: "HWFE", fuel: GAS, cycle: Cycle::Hwfet },
    EpaTest { preset: "camry-2018", query: "2018 Toyota Camry (holdout dataset vehicle)", model: "CAMRY XLE/XSE", displacement: "2.487", etw: "3625", procedure: "Federal fuel 2-day exhaust (w/can load)", fuel: GAS, cycle: Cycle::Ftp },
    EpaTest { preset: "camry-2018", query: "2018 Toyota Camry (holdout dataset vehicle)", model: "CAMRY XLE/XSE", displacement: "2.487", etw: "3625", procedure: "HWFE", fuel: GAS, cycle: Cycle::Hwfet },
    EpaTest { preset: "insight-2010", query: "2010 Honda Insight", model: "INSIGHT", displacement: "1.3", etw: "3000", procedure: "Federal fuel 2-day exhaust (w/can load)", fuel: GAS, cycle: Cycle::Ftp },
    EpaTest { preset: "insight-2010", query: "2010 Honda Insight", model: "INSIGHT", displacement: "1.3", etw: "3000", procedure: "HWFE", fuel: GAS, cycle: Cycle::Hwfet },
    EpaTest { preset: "volt-2012", query: "2012 Chevrolet Volt", model: "VOLT", displacement: "1.4", etw: "4000", procedure: "Federal fuel 3-day exhaust", fuel: GAS, cycle: Cycle::Ftp },
    EpaTest { preset: "volt-2012", query: "2012 Chevrolet Volt", model: "VOLT", displacement: "1.4", etw: "4000", procedure: "HWFE", fuel: GAS, cycle: Cycle::Hwfet },
    EpaTest { preset: "volt-2012", query: "2012 Chevrolet Volt", model: "VOLT", displacement: "1.4", etw: "4000", procedure: "US06", fuel: GAS, cycle: Cycle::Us06 },
];

/// A minimal CSV split with double-quoted fields (the TCL extract has
/// quoted cells with commas).
fn split_csv(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    for ch in line.chars() {
        match ch {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(ch),
        }
    }
    out.push(cur);
    out
}

/// Every matching row's RND_ADJ_FE (mpg or MPGe).
fn epa_values(rows: &[BTreeMap<String, String>], t: &EpaTest) -> Vec<f64> {
    rows.iter()
        .filter(|r| {
            r["query"] == t.query
                && r["Represented Test Veh Model"] == t.model
                && r["Test Veh Displacement (L)"] == t.displacement
                && r["Equivalent Test Weight (lbs.)"] == t.etw
                && r["Test Procedure Description"] == t.procedure
                && r["Test Fuel Type Description"] == t.fuel
        })
        .map(|r| r["RND_ADJ_FE"].parse::<f64>().expect("RND_ADJ_FE is a number"))
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

fn cycle_route(name: &str) -> Route {
    let p = format!("routes/cycles/{name}.csv");
    let text = std::fs::read_to_string(root().join(&p)).unwrap_or_else(|e| panic!("{p}: {e}"));
    route_csv::parse(&p, &text).unwrap_or_else(|e| panic!("{e}"))
}

/// The spec as EPA tests it: at its equivalent test weight (the inertia
/// the dynamometer simulates), in the given form.
fn epa_spec(preset: &str, form: &ModelSpec) -> VehicleSpec {
    let mut s = presets::preset(preset).unwrap();
    s.glider.mass_kg = s.glider.etw_lb * KG_PER_LB;
    s.model = Some(form.clone());
    s
}

/// (energy per distance the way EPA reports it: mpg or MPGe) of one run.
fn run_epa(spec: &VehicleSpec, cycle: Cycle) -> f64 {
    let v = Vehicle::from_spec(spec).unwrap();
    // A hybrid's test is charge-sustaining: the model balances its charge.
    let cb = v.kind == PowertrainKind::Phev;
    let opts = SimOptions { soc_initial_pct: None, charge_balance: cb, record_trace: false };
    // (energy J, distance m) of a route: wall electricity or fuel.
    let energy = |r: &Route| -> (f64, f64) {
        let s = simulate(&v, r, &opts).unwrap().summary;
        let e = match v.kind {
            PowertrainKind::Bev => s.grid_kj,
            PowertrainKind::Conventional => s.fuel_kj,
            // Charge-balanced; what is left is corrected as the thesis does (Eq 3-81).
            PowertrainKind::Phev => s.soc_corrected_fuel_kj,
        };
        (e * 1000.0, s.distance_m)
    };
    let gasoline_kwh_per_gal = ecoroute::fuel::Fuel::Gasoline.properties().energy_kwh_per_gal;
    let kwh_per_unit = if v.kind == PowertrainKind::Bev { KWH_PER_GGE } else { gasoline_kwh_per_gal };
    let per_mile = match cycle {
        Cycle::Ftp => {
            let (f1, d1) = energy(&cycle_route("ftp-transient"));
            let (f2, d2) = energy(&cycle_route("ftp-stabilized"));
            let (f3, d3) = (f1, d1);
            0.43 * (f1 + f2) / (d1 + d2) + 0.57 * (f3 + f2) / (d3 + d2)
        }
        c => {
            let (e, d) = energy(&cycle_route(c.id()));
            e / d
        }
    } * M_PER_MILE;
    // miles per unit = 1 / (J per mile / J per unit)
    kwh_per_unit * J_PER_KWH / per_mile
}

/// FASTSim's (preset, cycle, mpg or MPGe) rows, for the cars it bundles.
fn fastsim_rows() -> Vec<(String, String, f64)> {
    let Ok(text) = std::fs::read_to_string(root().join("bench/fastsim/accuracy.csv")) else { return Vec::new() };
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let Some(header) = lines.next().map(split_csv) else { return Vec::new() };
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("bench/fastsim/accuracy.csv: no column {name}"));
    let (ip, ic, im, ie) = (col("preset"), col("cycle"), col("mpg"), col("mpge"));
    lines
        .map(split_csv)
        .filter_map(|r| Some((r[ip].clone(), r[ic].clone(), r[im].parse().ok().or_else(|| r[ie].parse().ok())?)))
        .collect()
}

fn fastsim(rows: &[(String, String, f64)], preset: &str, cycle: Cycle) -> Option<f64> {
    rows.iter().find(|(p, c, _)| p == preset && c == cycle.id()).map(|r| r.2)
}

// ---------------------------------------------------------------------------
// Real trips

struct Trip {
    name: String,
    label: &'static str,
    preset: &'static str,
    trip: measured::MeasuredTrip,
    /// The logged heating and A/C power per sample of an i3 log, W (empty
    /// for the Camry): a known accessory input, or removed from the
    /// measurement (accuracy only; the diagnosis never sees it).
    hvac: Vec<f64>,
    /// Its mean, W.
    hvac_w: f64,
}

/// The real trips, each read once.
fn trips() -> Vec<Trip> {
    let tum = reference().join("measured/bmw_i3_tum/trips");
    let anl = reference().join("measured/anl_d3_2018_toyota_camry");
    let mut files: Vec<(PathBuf, &str, &str)> = Vec::new();
    for t in ["TripA15", "TripA16", "TripA22", "TripA26"] {
        files.push((tum.join(format!("{t}.csv")), "i3, summer, no HVAC (its fan's logged power as a known load)", "i3-2014"));
    }
    files.push((tum.join("TripA07.csv"), "i3, summer, A/C (logged power as a known load)", "i3-2014"));
    for t in ["TripB16", "TripB17", "TripB23", "TripB26"] {
        files.push((tum.join(format!("{t}.csv")), "i3, winter, heating (logged power as a known load)", "i3-2014"));
    }
    files.push((anl.join("61811012 Test Data.txt"), "Camry, ANL hot UDDS", "camry-2018"));
    files.push((anl.join("61811013 Test Data.txt"), "Camry, ANL 2×HWFET", "camry-2018"));
    files
        .into_iter()
        .map(|(file, label, preset)| {
            let bytes = std::fs::read(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            let trip = measured::parse_bytes(&file.to_string_lossy(), &bytes).unwrap_or_else(|e| panic!("{e}"));
            let hvac = if preset == "i3-2014" { logged_hvac(&bytes) } else { Vec::new() };
            assert!(hvac.is_empty() || hvac.len() == trip.time_s.len(), "{}: HVAC column and the log differ in length", file.display());
            let hvac_w = if hvac.is_empty() { 0.0 } else { hvac.iter().sum::<f64>() / hvac.len() as f64 };
            let name = file.file_stem().unwrap().to_string_lossy().replace(" Test Data", "");
            Trip { name, label, preset, trip, hvac, hvac_w }
        })
        .collect()
}

/// Logged heating + A/C power per row of a TU Munich log, W.
fn logged_hvac(bytes: &[u8]) -> Vec<f64> {
    let (text, _) = measured::text_from_bytes(bytes);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(';').collect();
    let col = |p: &str| header.iter().position(|h| h.starts_with(p));
    let (ih, ia) = (col("Heating Power CAN"), col("AirCon Power"));
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split(';').collect();
            let kw = |i: Option<usize>| i.and_then(|i| c.get(i)).and_then(|x| x.trim().parse::<f64>().ok()).unwrap_or(0.0);
            1000.0 * (kw(ih) + kw(ia))
        })
        .collect()
}

/// The trip's vehicle in a form, with its known HVAC load.
fn trip_vehicle(t: &Trip, form: &ModelSpec) -> Vehicle {
    let mut spec = presets::preset(t.preset).unwrap();
    spec.model = Some(form.clone());
    if t.hvac_w > 0.0 {
        let v = Vehicle::from_spec(&spec).unwrap();
        spec.accessory_w = Some(v.accessory_w + t.hvac_w);
    }
    Vehicle::from_spec(&spec).unwrap()
}

/// (measured, model) energy of a trip's channel (battery terminal or fuel),
/// J, and the model's trace.
fn run_trip(t: &Trip, form: &ModelSpec) -> (f64, f64, Vec<ecoroute::sim::Step>) {
    let v = trip_vehicle(t, form);
    let data = TripData::new(&t.trip, &v).unwrap();
    let (trace, e) = data.step_energies(&v, &[]);
    (data.measured_j.iter().sum(), e.iter().sum(), trace)
}

/// (logged, model) motor shaft energy of an i3 log, J: the logged motor
/// torque × the motor speed its wheel speed gives, against the model's
/// motor mechanical power on the same drive. Splits a trip's gap into the
/// road's side (up to the shaft) and the powertrain's (behind it).
fn shaft_split(t: &Trip, form: &ModelSpec) -> Option<(f64, f64)> {
    let tq = t.trip.motor_torque_nm.as_ref()?;
    let v = trip_vehicle(t, form);
    let k = v.driveline.final_drive / v.driveline.wheel_radius_m;
    let (time, speed) = (&t.trip.time_s, &t.trip.speed_mps);
    let logged: f64 = (1..time.len()).map(|i| tq[i] * speed[i] * k * (time[i] - time[i - 1])).sum();
    let (_, _, trace) = run_trip(t, form);
    let model: f64 = trace.iter().map(|s| s.motor_mech_w * s.dt_s).sum();
    Some((logged, model))
}

// ---------------------------------------------------------------------------
// Report

fn form(f: Form) -> ModelSpec {
    ModelSpec { form: Some(f), ..Default::default() }
}

/// The default form with one sub-model in the thesis form.
fn default_but(sub: &str) -> ModelSpec {
    let mut m = form(Form::Default);
    *m.sub_mut(sub).expect("a sub-model") = Some(Form::Thesis);
    m
}

fn pct(r: f64) -> String {
    format!("{:+.1} %", 100.0 * (r - 1.0))
}

/// Model energy over measured energy for every EPA row and trip, in one form.
struct Ratios {
    epa: Vec<f64>,
    trips: Vec<f64>,
}

fn ratios(forms: &ModelSpec, epa: &[(usize, f64)], trip_list: &[Trip]) -> Ratios {
    Ratios {
        // EPA's figure is distance per energy: model energy / measured = measured FE / model FE.
        epa: epa.iter().map(|(i, m)| m / run_epa(&epa_spec(EPA_TESTS[*i].preset, forms), EPA_TESTS[*i].cycle)).collect(),
        trips: trip_list.iter().map(|t| { let (meas, model, _) = run_trip(t, forms); model / meas }).collect(),
    }
}

fn abs_err(v: &[f64]) -> Vec<f64> {
    v.iter().map(|r| (r - 1.0).abs()).collect()
}

fn worst(v: &[f64]) -> f64 {
    abs_err(v).into_iter().fold(0.0, f64::max)
}

fn build() -> String {
    let csv = std::fs::read_to_string(reference().join("epa_testcar_rows.csv")).expect("../shared/reference/epa_testcar_rows.csv");
    let mut lines = csv.lines();
    let header = split_csv(lines.next().unwrap());
    let rows: Vec<BTreeMap<String, String>> = lines.map(|l| header.iter().cloned().zip(split_csv(l)).collect()).collect();
    let epa: Vec<(usize, f64)> = EPA_TESTS.iter().enumerate().map(|(i, t)| {
        let v = epa_values(&rows, t);
        assert!(!v.is_empty(), "no EPA row for {} {}", t.preset, t.procedure);
        (i, median(v))
    }).collect();
    let trip_list = trips();
    let fs_rows = fastsim_rows();

    let thesis = ratios(&form(Form::Thesis), &epa, &trip_list);
    let default = ratios(&form(Form::Default), &epa, &trip_list);

    let mut o = String::new();
    let w = &mut o;
    writeln!(w, "# Accuracy: the model against measured energy, uncalibrated\n").unwrap();
    writeln!(w, "Written by `cargo run --release --example accuracy` (CI checks it is current). Two forms of the model run side by side on the same inputs (`crates/model/src/model.rs`):\n").unwrap();
    writeln!(w, "- **thesis**: every sub-model exactly as the thesis states it; `docs/validation.md` compares it with the thesis' tables.").unwrap();
    writeln!(w, "- **default**: the thesis' structure, inputs and Appendix A rows, with the sub-models that public measurements show wrong replaced by physical ones (listed below, each with its own switch).\n").unwrap();
    writeln!(w, "Ratios are the model's energy over the measured energy (1.000 = exact; above 1 the model uses more). No vehicle's parameters are fitted to these measurements; the one fitted sub-model, the default form's motor reference, is fitted on three of the i3 trips (A15, A22, A26; *Where the default form's motor comes from*), and every other row is out of its fit. The `charger` switch moves only how the charging loss is split among the drive cases (the route's grid energy is Eq 3-53 on the net in both forms), so it leaves every figure here unchanged.\n").unwrap();

    let ep_d = median(abs_err(&default.epa));
    let ep_t = median(abs_err(&thesis.epa));
    let tr_d = median(abs_err(&default.trips));
    let tr_t = median(abs_err(&thesis.trips));
    writeln!(w, "## Targets\n").unwrap();
    writeln!(w, "| target | thesis form | default form | met |").unwrap();
    writeln!(w, "|---|---|---|---|").unwrap();
    let met = |b: bool| if b { "yes" } else { "**no**" };
    writeln!(w, "| EPA rows: median \\|ratio − 1\\| ≤ 5 % | {:.1} % | {:.1} % | {} |", 100.0 * ep_t, 100.0 * ep_d, met(ep_d <= 0.05)).unwrap();
    writeln!(w, "| EPA rows: every row within ±10 % | worst {:.1} % | worst {:.1} % | {} |", 100.0 * worst(&thesis.epa), 100.0 * worst(&default.epa), met(worst(&default.epa) <= 0.10)).unwrap();
    let not_worse: Vec<bool> = epa.iter().zip(&default.epa).filter_map(|((i, m), r)| fastsim(&fs_rows, EPA_TESTS[*i].preset, EPA_TESTS[*i].cycle).map(|f| (r - 1.0).abs() <= (m / f - 1.0).abs())).collect();
    writeln!(w, "| EPA rows: not worse than FASTSim on any row it has | | {} of {} rows | {} |", not_worse.iter().filter(|b| **b).count(), not_worse.len(), met(not_worse.iter().all(|b| *b))).unwrap();
    writeln!(w, "| real trips: median \\|ratio − 1\\| ≤ 5 % | {:.1} % | {:.1} % | {} |", 100.0 * tr_t, 100.0 * tr_d, met(tr_d <= 0.05)).unwrap();
    writeln!(w, "| real trips: worst ≤ 10 % | {:.1} % | {:.1} % | {} |\n", 100.0 * worst(&thesis.trips), 100.0 * worst(&default.trips), met(worst(&default.trips) <= 0.10)).unwrap();

    writeln!(w, "## EPA dynamometer results\n").unwrap();
    writeln!(w, "`../shared/reference/epa_testcar_rows.csv`, `RND_ADJ_FE`: EPA's measured, unadjusted result (mpg; MPGe at the wall for electricity, 33.705 kWh per gallon-equivalent); the median of the preset's configuration rows. The model drives the EPA schedule at the equivalent test weight (the inertia the dynamometer simulates) and the Test Car List's target road load. FTP-75 is bags 1–3 with EPA's 0.43/0.57 weighting; the model has no cold start, so bag 1 runs hot in both forms. Hybrids are charge-balanced. FASTSim 3.1.0's bundled cars (`bench/fastsim/accuracy.csv`): its 2012 Fusion is the 2.5 L I4 (the preset is the 3.0 L V6 row), its Leaf the 2016 30 kWh car.\n").unwrap();
    writeln!(w, "| preset | test | EPA rows | EPA | thesis form | default form | FASTSim |").unwrap();
    writeln!(w, "|---|---|---|---|---|---|---|").unwrap();
    for (k, (i, m)) in epa.iter().enumerate() {
        let t = &EPA_TESTS[*i];
        let n = epa_values(&rows, t).len();
        let unit = if t.fuel == ELEC { "MPGe" } else { "mpg" };
        let fs = fastsim(&fs_rows, t.preset, t.cycle).map_or("—".to_string(), |f| format!("{:.3} ({})", m / f, pct(m / f)));
        writeln!(w, "| {} | {} | {n} | {m:.1} {unit} | {:.3} ({}) | {:.3} ({}) | {fs} |", t.preset, t.cycle.name(), thesis.epa[k], pct(thesis.epa[k]), default.epa[k], pct(default.epa[k])).unwrap();
    }
    writeln!(w).unwrap();

    writeln!(w, "## Real trips\n").unwrap();
    writeln!(w, "The model drives each log's speed and grade (the diagnosis' route for it, `diagnosis::trip`), at the log's mean ambient temperature, and is compared on the same channel: the i3's battery terminal energy (∫V·I), the Camry's fuel energy. On every i3 trip the logged heating and A/C power (on the summer trips only the fan's, 30–180 W) is added as a known accessory load, which is the same as removing it from the measurement (accuracy only: the diagnosis never sees it). TU Munich i3 trips and ANL Camry tests from `../shared/reference/measured`.\n").unwrap();
    writeln!(w, "| trip | what | measured | thesis form | default form |").unwrap();
    writeln!(w, "|---|---|---|---|---|").unwrap();
    for (k, t) in trip_list.iter().enumerate() {
        let (meas, _, _) = run_trip(t, &form(Form::Default));
        let unit = if t.preset == "camry-2018" { "fuel" } else { "battery" };
        writeln!(w, "| {} | {} | {:.3} kWh {unit} | {:.3} ({}) | {:.3} ({}) |", t.name, t.label, meas / J_PER_KWH, thesis.trips[k], pct(thesis.trips[k]), default.trips[k], pct(default.trips[k])).unwrap();
    }
    writeln!(w).unwrap();
    writeln!(w, "Where the i3's gap is: its logs have the motor torque, so the energy at the motor shaft (torque × the motor speed of the wheel speed) splits each trip's gap into the road's side (glider and driveline, up to the shaft) and the powertrain's (motor, inverter, accessories and battery behind it).\n").unwrap();
    writeln!(w, "| trip | logged shaft energy | default form's shaft energy | road side | powertrain side (battery energy per shaft energy, model / logged) |").unwrap();
    writeln!(w, "|---|---|---|---|---|").unwrap();
    for (k, t) in trip_list.iter().enumerate() {
        let Some((logged, model)) = shaft_split(t, &form(Form::Default)) else { continue };
        let road = model / logged;
        writeln!(w, "| {} | {:.3} kWh | {:.3} kWh | {:.3} ({}) | {:.3} ({}) |", t.name, logged / J_PER_KWH, model / J_PER_KWH, road, pct(road), default.trips[k] / road, pct(default.trips[k] / road)).unwrap();
    }
    writeln!(w).unwrap();

    diagnosis_section(w, &trip_list);

    let [kc, kw, c] = refit_i3_motor(&trip_list);
    let used = ecoroute::components::motor::MotorCoefficients::i3_trips();
    // The constants are the fit, rounded to 3 significant digits.
    for (name, fit, u) in [("kc", kc, used.kc), ("kw", kw, used.kw), ("C", c, used.c_w)] {
        assert!((u / fit - 1.0).abs() < 0.005, "MotorCoefficients::i3_trips {name} = {u}, but the logs fit {fit}: update it");
    }
    writeln!(w, "## Where the default form's motor comes from\n").unwrap();
    writeln!(w, "The TU Munich logs have the motor torque, so the i3's motor and inverter loss is measured: battery power less the logged fan and HVAC power less 200 W of other accessories less torque × motor speed. Fitted by least squares on 1 s means of the summer trips A15, A22 and A26 (A16, in rain, loses twice as much and is left out) to Eq 3-31 without its iron term (which fits to zero): kc = {kc:.4} W/(N·m)², kw = {kw:.3e} W/(rad/s)³, C = {c:.0} W while the motor carries torque. The reference the default form scales by Eq 3-38 (`MotorCoefficients::i3_trips`) holds these to 3 digits ({} / {:.3e} / {:.0}; the report fails if they drift). The Leaf's EPA rows, the i3's HVAC trips and A16 above are out of this fit.\n", used.kc, used.kw, used.c_w).unwrap();

    writeln!(w, "## Chapter 5's route orders\n").unwrap();
    writeln!(w, "Section 5.3: the town route needs less energy than the bypass for all three Camaro powertrains, in both iterations (Tables 5-13/5-14). The PHEV is charge-balanced, as in Section 5; the energy is what routes are ranked by (`Summary::energy_kj`).\n").unwrap();
    writeln!(w, "| vehicle | routes | thesis form | default form | order kept |").unwrap();
    writeln!(w, "|---|---|---|---|---|").unwrap();
    for id in ["camaro-bev", "camaro-conv", "camaro-phev"] {
        for (a, b) in [("town1", "bypass1"), ("town2", "bypass2")] {
            let e = |f: Form, r: &str| {
                let v = Vehicle::from_spec(&presets::preset(id).unwrap().in_form(f)).unwrap();
                let opts = SimOptions { soc_initial_pct: None, charge_balance: v.kind == PowertrainKind::Phev, record_trace: false };
                let p = format!("routes/thesis/{r}.csv");
                let route = route_csv::parse(&p, &std::fs::read_to_string(root().join(&p)).unwrap()).unwrap();
                simulate(&v, &route, &opts).unwrap().summary.energy_kj
            };
            let (ta, tb, da, db) = (e(Form::Thesis, a), e(Form::Thesis, b), e(Form::Default, a), e(Form::Default, b));
            let kept = if (ta < tb) == (da < db) { "yes" } else { "**no**" };
            writeln!(w, "| {id} | {a} vs {b} | {ta:.0} vs {tb:.0} kJ | {da:.0} vs {db:.0} kJ | {kept} |").unwrap();
        }
    }
    writeln!(w).unwrap();

    writeln!(w, "## Each sub-model alone\n").unwrap();
    writeln!(w, "The default form with one sub-model switched back to the thesis' (`--set model.<sub-model>=thesis`): the median and worst \\|ratio − 1\\| over the EPA rows and the trips above.\n").unwrap();
    writeln!(w, "| form | EPA median | EPA worst | trips median | trips worst |").unwrap();
    writeln!(w, "|---|---|---|---|---|").unwrap();
    let line = |w: &mut String, name: &str, r: &Ratios| {
        writeln!(w, "| {name} | {:.1} % | {:.1} % | {:.1} % | {:.1} % |", 100.0 * median(abs_err(&r.epa)), 100.0 * worst(&r.epa), 100.0 * median(abs_err(&r.trips)), 100.0 * worst(&r.trips)).unwrap();
    };
    line(w, "default", &default);
    for sub in SUB_MODELS {
        let r = ratios(&default_but(sub), &epa, &trip_list);
        line(w, &format!("default, {sub}: thesis"), &r);
    }
    line(w, "thesis", &thesis);
    writeln!(w).unwrap();

    writeln!(w, "## Where the default form misses, and why\n").unwrap();
    writeln!(w, "- **Conventional cars on the FTP-75** read low, and a cold start is only 3–7 points of it. EPA's FTP-75 against ANL's hot UDDS for the 2018 Camry puts the cold start at 4.4 % of the city fuel (7.1 % allowing for the two cars' 2.6 % difference on the HWFET): all of the Camry's −5.7 %, but not the Fusion's, the 300's or the Sonata's. Against ANL's measurements of those three (Tables 4-7/4-8), the model's UDDS fuel is 25–33 % low, the gap spread over acceleration (40–45 % of it), deceleration (27–35 %), cruise (7–19 %) and idle (9–14 %); their measured fuel-to-traction efficiency is 15.6–18.4 % against the model's 22.0–23.1 %, while the Camry matches its own log in every drive case. The Willans engine scaled by displacement alone (3.3.7: the same η and friction per litre for a 2012 V6 as for a 2018 Atkinson-cycle four) is right for the 2018 car and 20–30 % too efficient for the 2012–13 cars at city load. These cars burn 10–11 % of their UDDS fuel decelerating, the Camry 4.8 %, and the thesis' 1 kW deceleration draw was fitted to them: with it in place of the fuel cut-off (`overrun: thesis`) their FTP-75 rows read −20.3 / −14.1 / −10.5 %. Friction per litre and η move city and highway alike and do not close a 15–19-point city/highway spread; no idle fuel rate, friction or efficiency map for these engines is in the references. No knob is turned to hide it (`cargo run --release -p ecoroute-lab --example conv_probe`).").unwrap();
    writeln!(w, "- **Real i3 trips** spread both ways. The shaft split above puts the spread on the road's side: the logged shaft energy differs from the model's by up to ±18 %, with either sign from trip to trip (wind, wet roads, grade from logged elevation), while behind the shaft model and log agree within a few per cent on most trips. The motor's reference was fitted on A15, A22 and A26, so their powertrain side is in-sample; the winter trips, A07, A16, the Leaf and the PHEVs are not.").unwrap();
    writeln!(w, "- **The BEVs' HWFET rows** read high against UDDS rows that match, and the excess rides on the motor's speed term (`cargo run --release -p ecoroute-lab --example miss_probe`). On the Leaf's HWFET the kw·ω³ loss is 0.141 kWh (6.4 % of the grid energy), on its UDDS 0.043 kWh (3.7 %); without it the rows read −1.9 % and −4.5 %, so it carries 3.3 of the 5.9-point spread. FASTSim's Leaf loses as much in its motor on the HWFET (0.206 against 0.202 kWh) but more on the UDDS (0.256 against 0.158), and ANL's measured Leaf (Tables 4-1/4-2) loses less on the HWFET than on the UDDS (0.459 against 0.495 kWh battery to wheel). Part of the Leaf's speed term is Eq 3-38's (ω_base,ref/ω_base)³ on the 2011–12 motor's 280 N·m in the preset (Table 4-1's car): with the MY2013 car's 254 N·m (vehicles.md) the HWFET row reads +3.3 % and the UDDS −1.1 %. On the i3's own fit trips the measured motor and inverter loss is 32–34 % below the fitted Eq 3-31 at 60–90 km/h and 15–26 % above it below 40 km/h (`--example motor_speed_probe`); weighted by each cycle's time per speed that is −1.1 % of the i3's HWFET battery energy and +1.0 % of its UDDS, 2.2 of its 2.8 points, though with the rainy A16 in the fit the sign turns. Road load (within 0.2 % of ANL's on the HWFET), the 200 W accessory load (ANL: 198 W), the battery (0.12 Ω measured against 0.107 Ω) and the charger are not highway-specific.").unwrap();
    writeln!(w, "- **The Insight's HWFET** reads 4 % high. Without the `gearing` sub-model it reads 10 % high, because the thesis' stand-in for its CVT, the Fusion 6-speed with the Insight's final drive 4.2, gives 44.0 engine rpm per mph in top gear against the Test Car List's N/V of 32.5 (a mean moving engine speed on the HWFET of 2241 rpm instead of about 1715); the default form takes the top gear from N/V. What remains is mostly the charge-balanced strategy's electric path: 116 s of electric-only driving at up to 11 kW from a 0.22 Ω pack (Table B-1 measures 0.23 Ω) costs 0.106 kWh in battery and motor losses, 5.2 % of the engine's output; the strategy's mode changes also move the Insight's rows by about ±1 % for small input changes.").unwrap();
    writeln!(w, "- **FASTSim's Leaf** is a 2016 30 kWh car with its own thermal models; its Fusion is the 2.5 L I4, compared here with EPA's V6 row, so its two Fusion rows are not like for like.").unwrap();
    writeln!(w, "- **The diagnosis** runs on the thesis form unless told otherwise (`diagnosis::diagnosis_spec`): its candidate effects, noise band and synthetic check were built and measured on that model. Run in the default form (table above), its calibration starts from a much smaller gap and it names the same effects on the HVAC trips. Its synthetic check on the default form (`ecoroute diagnose-check --model default`) is in `docs/diagnosis.md`: the check's generator was built from the thesis' numbers, so it measures the diagnosis against a thesis-like world.").unwrap();
    o
}

/// The default form's motor reference refitted from the logs, as
/// `MotorCoefficients::i3_trips` was: on the TU Munich summer trips A15,
/// A22 and A26, 1 s means of the motor and inverter loss (battery power
/// less the 200 W accessory load less torque × motor speed) fitted by least
/// squares to kc·T² + kw·ω³ + C·[|T| > 0.5 N·m] (Eq 3-31 without its iron
/// term, which fits to zero), the logged fan/HVAC power removed too.
/// Returns (kc, kw, C).
fn refit_i3_motor(trips: &[Trip]) -> [f64; 3] {
    let v = Vehicle::from_spec(&presets::preset("i3-2014").unwrap()).unwrap();
    let k = v.driveline.final_drive / v.driveline.wheel_radius_m;
    let (mut ata, mut atb) = ([[0.0; 3]; 3], [0.0; 3]);
    for t in trips.iter().filter(|t| ["TripA15", "TripA22", "TripA26"].contains(&t.name.as_str())) {
        let m = &t.trip;
        let (tq, p) = (m.motor_torque_nm.as_ref().unwrap(), m.battery_power_w.as_ref().unwrap());
        let mut second = f64::NAN;
        let (mut x, mut y, mut n) = ([0.0; 3], 0.0, 0.0);
        let mut flush = |x: &mut [f64; 3], y: &mut f64, n: &mut f64| {
            if *n > 0.0 {
                let (r, b) = (x.map(|c| c / *n), *y / *n);
                for i in 0..3 {
                    for j in 0..3 {
                        ata[i][j] += r[i] * r[j];
                    }
                    atb[i] += r[i] * b;
                }
            }
            (*x, *y, *n) = ([0.0; 3], 0.0, 0.0);
        };
        for i in 0..m.time_s.len() {
            if m.time_s[i].floor() != second {
                flush(&mut x, &mut y, &mut n);
                second = m.time_s[i].floor();
            }
            let w = m.speed_mps[i] * k;
            x[0] += tq[i] * tq[i];
            x[1] += w * w * w;
            x[2] += if tq[i].abs() > 0.5 { 1.0 } else { 0.0 };
            y += p[i] - t.hvac[i] - 200.0 - tq[i] * w;
            n += 1.0;
        }
        flush(&mut x, &mut y, &mut n);
    }
    solve3(ata, atb)
}

/// Solves a 3×3 linear system by Cramer's rule (well conditioned here).
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    [0, 1, 2].map(|c| {
        let mut m = a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        det(m) / d
    })
}

/// The diagnosis' real-data findings re-run in both forms: the i3
/// calibrated on its four summer trips joined, then each HVAC trip (whose
/// logged heating and A/C the diagnosis never sees); the Camry's two ANL
/// tests, each calibrated on the other.
fn diagnosis_section(w: &mut String, trips: &[Trip]) {
    writeln!(w, "## The diagnosis on the real trips, in both forms\n").unwrap();
    writeln!(w, "The diagnosis runs on the thesis form unless a form is chosen (`diagnosis::diagnosis_spec`); here it runs in both (`ecoroute diagnose --model …`). The i3 is calibrated on its four summer trips joined (A15, A16, A22, A26), then each HVAC trip is diagnosed; its logged heating and A/C power is the truth the verdict is judged by, not an input. The Camry's two ANL tests are each calibrated on the other. A verdict's magnitude is its fitted size (accessory power in W; a factor for the others).\n").unwrap();
    writeln!(w, "| trip | logged HVAC | form | calibration gap | gap before → after | verdict | magnitude |").unwrap();
    writeln!(w, "|---|---|---|---|---|---|---|").unwrap();
    let by = |name: &str| trips.iter().find(|t| t.name == name).expect("trip");
    let cases: Vec<(Vec<&Trip>, Vec<&Trip>)> = vec![
        (["TripA15", "TripA16", "TripA22", "TripA26"].map(by).to_vec(), ["TripA07", "TripB16", "TripB17", "TripB23", "TripB26"].map(by).to_vec()),
        (vec![by("61811012")], vec![by("61811013")]),
        (vec![by("61811013")], vec![by("61811012")]),
    ];
    for (cal, diag) in &cases {
        for f in [Form::Thesis, Form::Default] {
            let spec = presets::preset(cal[0].preset).unwrap().in_form(f);
            let v = Vehicle::from_spec(&spec).unwrap();
            let joined = ecoroute::diagnosis::trip::join_for_calibration(&cal.iter().map(|t| t.trip.clone()).collect::<Vec<_>>()).unwrap();
            let (adj, c) = ecoroute::diagnosis::calibrate(&v, &joined).unwrap();
            for t in diag {
                let d = ecoroute::diagnosis::diagnose(&adj, &t.trip, None).unwrap();
                let hvac = if t.hvac_w > 0.0 { format!("{:.0} W", t.hvac_w) } else { "—".into() };
                let mag = d.verdict_params.iter().map(|p| p.text()).collect::<Vec<_>>().join(", ");
                writeln!(w, "| {} | {hvac} | {} | {:+.1} % | {:+.1} % → {:+.1} % | {} | {} |", t.name, f.name(), c.gap_before_pct, d.gap_before_pct, d.gap_after_pct, d.verdict, if mag.is_empty() { "—".into() } else { mag }).unwrap();
            }
        }
    }
    writeln!(w).unwrap();
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if !reference().join("epa_testcar_rows.csv").is_file() {
        eprintln!("error: {} not found: docs/accuracy.md is built from ../shared/reference next to the repository", reference().join("epa_testcar_rows.csv").display());
        std::process::exit(1);
    }
    let report = build();
    let path = root().join("docs/accuracy.md");
    if args.get(1).map(String::as_str) == Some("--check") {
        let file = args.get(2).map(|p| root().join(p)).unwrap_or(path);
        let old = std::fs::read_to_string(&file).unwrap_or_default();
        if old != report {
            eprintln!("{} is out of date: run `cargo run --release --example accuracy` and commit it", file.display());
            std::process::exit(1);
        }
        println!("{} is current", file.display());
    } else {
        std::fs::write(&path, report).unwrap();
        println!("wrote {}", path.display());
    }
}

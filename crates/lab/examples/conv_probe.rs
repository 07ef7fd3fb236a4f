//! Developer tool (accuracy misses): the default form's conventional cars
//! on the hot UDDS and the HWFET at ETW against ANL's D3 measurements as
//! the thesis prints them (Table 4-8: FC L/100 km, net vehicle efficiency,
//! mean moving engine speed; Table 4-7: fuel share by drive case), split by
//! drive case; and the fuel the model's engine burns per drive case.
//!   cargo run --release -p ecoroute-lab --example conv_probe [-- --param idle_power_kw=X ...]
use ecoroute_io::route_csv;
use ecoroute_model::model::{Form, ModelSpec};
use ecoroute_model::sim::{simulate, SimOptions};
use ecoroute_model::units::KG_PER_LB;
use ecoroute_model::vehicle::Vehicle;
use ecoroute_model::{presets, Route};

fn route(name: &str) -> Result<Route, Box<dyn std::error::Error>> {
    let p = format!("{}/routes/cycles/{name}.csv", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{p}: {e}"))?;
    Ok(route_csv::parse(&p, &text)?)
}

// (preset, cycle, ANL FC L/100km, net vehicle eff %, mean moving rpm, [accel, cruise, decel, idle] %)
const ANL: &[(&str, &str, f64, f64, f64, [f64; 4])] = &[
    // 2018 Camry: ANL D3 61811012 (hot UDDS) and 61811013 (2×HWFET) logs, shares computed here (1 Hz, |a| < 0.2 m/s² cruise); no E_tr or rpm: 0
    ("camry-2018", "udds", 733.0 / 7.48 / 16.09344, 0.0, 0.0, [57.7, 31.2, 4.8, 6.3]),
    ("camry-2018", "hwfet", 1369.0 / 20.51 / 16.09344, 0.0, 0.0, [23.0, 75.7, 1.0, 0.3]),
    ("fusion-2012", "udds", 9.52, 15.64, 1391.0, [52.7, 29.7, 10.0, 7.6]),
    ("fusion-2012", "hwfet", 6.10, 22.48, 1625.0, [28.7, 62.5, 7.0, 1.9]),
    ("sonata-2013", "udds", 9.33, 17.7, 1326.0, [52.4, 28.7, 11.2, 7.7]),
    ("sonata-2013", "hwfet", 5.07, 26.2, 1498.0, [28.0, 64.3, 5.6, 2.2]),
    ("chrysler300-2012", "udds", 10.09, 18.4, 1126.0, [52.5, 26.8, 10.8, 8.9]),
    ("chrysler300-2012", "hwfet", 6.42, 27.0, 1122.0, [31.8, 59.8, 6.1, 2.3]),
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut extra: Vec<(String, f64)> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--param" {
            let (k, v) = args[i + 1].split_once('=').ok_or_else(|| format!("--param {}: expected NAME=VALUE", args[i + 1]))?;
            extra.push((k.to_string(), v.parse().map_err(|e| format!("--param {k}: `{v}`: {e}"))?));
            i += 2;
        } else {
            i += 1;
        }
    }
    let kwh_per_l = ecoroute_model::fuel::Fuel::Gasoline.properties().energy_kwh_per_gal / 3.785411784;
    println!("preset cycle | fuel kWh ANL / model (ratio) | E_tr+/fuel ANL / model | rpm ANL / model | per drive case kWh ANL / model: accel, cruise, decel, idle | idle s, model idle kW fuel, ANL idle kW fuel");
    for (p, c, fc, eff, rpm, share) in ANL {
        let mut s = presets::preset(p)?;
        s.glider.mass_kg = s.glider.etw_lb * KG_PER_LB;
        s.model = Some(ModelSpec { form: Some(Form::Default), ..Default::default() });
        for (k, x) in &extra {
            let e = s.engine.as_mut().unwrap();
            match k.as_str() {
                "idle_power_kw" => e.idle_power_kw = Some(*x),
                "fmep0_kpa" => e.fmep0_kpa = Some(*x),
                "eta_thermo" => e.eta_thermo = Some(*x),
                _ => return Err(format!("--param {k}: unknown (idle_power_kw, fmep0_kpa or eta_thermo)").into()),
            }
        }
        let v = Vehicle::from_spec(&s)?;
        let r = route(c)?;
        let res = simulate(&v, &r, &SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: true })?;
        let sm = &res.summary;
        let fuel = sm.fuel_kj / 3600.0;
        let anl = fc / 100.0 * sm.distance_m / 1000.0 * kwh_per_l;
        let fs = sm.fuel_share_pct.unwrap();
        let m = [fs.acceleration, fs.cruise, fs.deceleration, fs.idle].map(|x| x / 100.0 * fuel);
        let a = share.map(|x| x / 100.0 * anl);
        let trp = res.balance.iter().find(|b| b.row == "tractive").unwrap().propel_kj / 3600.0;
        println!("{p} {c} | {anl:.3} / {fuel:.3} ({:.3}) | {eff:.2} / {:.2} % | {rpm:.0} / {:.0} | {:.3}/{:.3}, {:.3}/{:.3}, {:.3}/{:.3}, {:.3}/{:.3} | {:.0} s, {:.2} kW, {:.2} kW",
            fuel / anl, 100.0 * trp / fuel, sm.mean_engine_speed_moving_rpm.unwrap_or(0.0), a[0], m[0], a[1], m[1], a[2], m[2], a[3], m[3], sm.idle_time_s, m[3] * 3600.0 / sm.idle_time_s, a[3] * 3600.0 / sm.idle_time_s);
        let gap = anl - fuel;
        println!("    gap {gap:.3} kWh: accel {:.0} %, cruise {:.0} %, decel {:.0} %, idle {:.0} % of it", 100.0 * (a[0] - m[0]) / gap, 100.0 * (a[1] - m[1]) / gap, 100.0 * (a[2] - m[2]) / gap, 100.0 * (a[3] - m[3]) / gap);
    }
    Ok(())
}

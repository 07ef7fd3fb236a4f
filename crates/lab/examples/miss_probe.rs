//! Developer tool (accuracy misses): per-component energy of the default
//! form on the EPA cycles at ETW, per row of docs/accuracy.md.
//!   cargo run --release -p ecoroute-lab --example miss_probe [-- --set sub=form ...]
//! Prints kWh per cycle: rolling (A+Bv), aero (Cv²), friction brakes,
//! driveline, transmission, motor (kc·T², kw·ω³, C), accessory, battery,
//! charger; for engines, fuel split into idle, decel, start, friction
//! (FMEP/η) and work (P_out/η) parts.
use ecoroute_io::route_csv;
use ecoroute_model::model::{Form, ModelSpec};
use ecoroute_model::sim::{simulate, SimOptions};
use ecoroute_model::units::KG_PER_LB;
use ecoroute_model::vehicle::{PowertrainKind, Vehicle};
use ecoroute_model::{presets, Route};

fn route(name: &str) -> Result<Route, Box<dyn std::error::Error>> {
    let p = format!("{}/routes/cycles/{name}.csv", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{p}: {e}"))?;
    Ok(route_csv::parse(&p, &text)?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut form = ModelSpec { form: Some(Form::Default), ..Default::default() };
    let mut presets_sel: Vec<String> = Vec::new();
    let mut extra: Vec<(String, f64)> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--set" {
            let (k, v) = args[i + 1].split_once('=').ok_or_else(|| format!("--set {}: expected SUB=FORM", args[i + 1]))?;
            *form.sub_mut(k).ok_or_else(|| format!("--set {k}: not a sub-model"))? = Form::parse(v);
            i += 2;
        } else if args[i] == "--param" {
            let (k, v) = args[i + 1].split_once('=').ok_or_else(|| format!("--param {}: expected NAME=VALUE", args[i + 1]))?;
            extra.push((k.to_string(), v.parse().map_err(|e| format!("--param {k}: `{v}`: {e}"))?));
            i += 2;
        } else {
            presets_sel.push(args[i].clone());
            i += 1;
        }
    }
    let all = ["leaf-2013", "i3-2014", "fusion-2012", "chrysler300-2012", "sonata-2013", "camry-2018", "insight-2010"];
    let sel: Vec<&str> = if presets_sel.is_empty() { all.to_vec() } else { presets_sel.iter().map(String::as_str).collect() };
    for p in sel {
        let mut s = presets::preset(p)?;
        s.glider.mass_kg = s.glider.etw_lb * KG_PER_LB;
        s.model = Some(form.clone());
        for (k, x) in &extra {
            match k.as_str() {
                "accessory_w" => s.accessory_w = Some(*x),
                "idle_power_kw" => s.engine.as_mut().unwrap().idle_power_kw = Some(*x),
                "fmep0_kpa" => s.engine.as_mut().unwrap().fmep0_kpa = Some(*x),
                "eta_thermo" => s.engine.as_mut().unwrap().eta_thermo = Some(*x),
                "gear_last" => { let g = &mut s.transmission.as_mut().unwrap().gear_ratios; let n = g.len(); g[n - 1] = *x; }
                "gear_add" => s.transmission.as_mut().unwrap().gear_ratios.push(*x),
                "t_eng_extra_nm" => s.control.as_mut().unwrap().t_eng_extra_nm = *x,
                "motor_torque_nm" => { let m = s.motor.as_mut().unwrap(); m.max_torque_nm = *x; }
                "motor_base_rpm" => { let m = s.motor.as_mut().unwrap(); m.base_speed_rpm = Some(*x); }
                "soc_max" => s.battery.as_mut().unwrap().soc_max_pct = Some(*x),
                "r_int_ohm" => s.battery.as_mut().unwrap().r_int_ohm = Some(*x),
                // the default reference motor with kw, C or kc times a factor
                "kw_factor" | "c_factor" | "kc_factor" => {
                    let m = s.motor.as_mut().unwrap();
                    let r = ecoroute_model::components::motor::MotorCoefficients::i3_trips();
                    let mut c = m.coefficients.clone().unwrap_or(ecoroute_model::vehicle::MotorCoefficientsSpec {
                        name: "probe".into(), kc: r.kc, ki: r.ki, kw: r.kw, c_w: r.c_w,
                        ref_max_torque_nm: r.ref_max_torque_nm, ref_base_speed_rpm: ecoroute_model::units::rpm(r.ref_base_speed_rad_s), scaled: true,
                    });
                    match k.as_str() { "kw_factor" => c.kw *= x, "c_factor" => c.c_w *= x, _ => c.kc *= x }
                    m.coefficients = Some(c);
                }
                _ => return Err(format!("--param {k}: unknown").into()),
            }
        }
        let v = Vehicle::from_spec(&s)?;
        let cycles: &[&str] = if v.kind == PowertrainKind::Bev { &["udds", "hwfet"] } else { &["ftp-transient", "ftp-stabilized", "hwfet"] };
        for c in cycles {
            let r = route(c)?;
            let cb = v.kind == PowertrainKind::Phev;
            let res = simulate(&v, &r, &SimOptions { soc_initial_pct: None, charge_balance: cb, record_trace: true })?;
            let net = |name: &str| res.balance.iter().find(|b| b.row == name).map_or(0.0, |b| b.net_kj) / 3600.0;
            let (mut roll, mut aero) = (0.0, 0.0);
            let (mut m_t, mut m_w, mut m_c) = (0.0, 0.0, 0.0);
            let (mut f_fric, mut f_work, mut f_idle, mut eng_secs, mut eng_rpm_t, mut eng_load_t) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for st in &res.trace {
                let vm = 0.5 * (st.speed_start_mps + st.speed_end_mps);
                let fo = v.glider.forces(st.speed_start_mps, st.speed_end_mps, st.accel_mps2, st.grade_pct, 0.0);
                roll += fo.rolling_n * vm * st.dt_s;
                aero += fo.aero_n * vm * st.dt_s;
                if let Some(m) = &v.motor {
                    let t = st.motor_torque_nm;
                    // motor speed: mech power / torque, or the shaft speed
                    let w = if t.abs() > 1e-9 { st.motor_mech_w / t } else { 0.0 };
                    let tiny = 1e-12;
                    let c0 = m.loss_w(tiny, 0.0);
                    if t != 0.0 {
                        m_t += (m.loss_w(t, 0.0) - c0) * st.dt_s;
                        m_w += (m.loss_w(tiny, w) - c0) * st.dt_s;
                        m_c += c0 * st.dt_s;
                    }
                }
                if let Some(e) = &v.engine {
                    if st.fuel_w > 0.0 {
                        let w = st.engine_speed_rpm * std::f64::consts::PI / 30.0;
                        let fr = e.friction_w(w) / e.eta_thermo * st.dt_s;
                        f_fric += fr;
                        f_work += st.fuel_w * st.dt_s - fr;
                        if st.speed_start_mps == 0.0 && st.speed_end_mps == 0.0 { f_idle += st.fuel_w * st.dt_s; }
                        if st.engine_out_w > 0.0 && vm > 0.0 {
                            eng_secs += st.dt_s;
                            eng_rpm_t += st.engine_speed_rpm * st.dt_s;
                            eng_load_t += e.bmep_kpa(st.engine_torque_nm) * st.dt_s;
                        }
                    }
                }
            }
            let k = 1.0 / 3.6e6;
            let sm = &res.summary;
            println!("{p} {c}: dist {:.3} km, grid {:.3} fuel {:.3} socfuel {:.3} kWh, soc {:.2}->{:.2}", sm.distance_m / 1e3, sm.grid_kj / 3600.0, sm.fuel_kj / 3600.0, sm.soc_corrected_fuel_kj / 3600.0, sm.soc_initial_pct, sm.soc_final_pct);
            println!("  road_load {:.4} = rolling {:.4} + aero {:.4}; friction_brake {:.4}; driveline_loss {:.4}; transmission_loss {:.4}", net("road_load"), roll * k, aero * k, net("friction_brake_loss"), net("driveline_loss"), net("transmission_loss"));
            println!("  tractive {:.4} (propel {:.4}); motor_mech {:.4} motor_loss {:.4} = kcT² {:.4} + kwω³ {:.4} + C {:.4} (+ zero-torque {:.4}); accessory {:.4}; battery_loss {:.4}; batt_int {:.4}; charging_loss {:.4}",
                net("tractive"), res.balance.iter().find(|b| b.row == "tractive").unwrap().propel_kj / 3600.0, net("motor_mech"), net("motor_loss"), m_t * k, m_w * k, m_c * k, net("motor_loss") - (m_t + m_w + m_c) * k, net("accessory_load"), net("battery_loss"), net("battery_internal"), net("charging_loss"));
            let brk = |name: &str| res.balance.iter().find(|b| b.row == name).map_or(0.0, |b| b.brake_kj) / 3600.0;
            let prp = |name: &str| res.balance.iter().find(|b| b.row == name).map_or(0.0, |b| b.propel_kj) / 3600.0;
            println!("  brake case: tractive {:.4} friction {:.4} motor_mech {:.4} motor_loss {:.4} motor_elec {:.4} batt_int {:.4}; propel case: motor_loss {:.4} batt_int {:.4}", brk("tractive"), brk("friction_brake_loss"), brk("motor_mech"), brk("motor_loss"), brk("motor_electric"), brk("battery_internal"), prp("motor_loss"), prp("battery_internal"));
            println!("  propel case: dl {:.4} motor {:.4} batt {:.4} acc {:.4} tractive {:.4} => loss/tractive {:.4}; brake case: dl {:.4} batt {:.4} acc {:.4} -> battery gets {:.4} of wheel braking {:.4} = {:.4}", prp("driveline_loss"), prp("motor_loss"), prp("battery_loss"), prp("accessory_load"), prp("tractive"), (prp("driveline_loss")+prp("motor_loss")+prp("battery_loss"))/prp("tractive"), brk("driveline_loss"), brk("battery_loss"), brk("accessory_load"), -(brk("battery_internal") - brk("accessory_load")), -brk("tractive"), (brk("battery_internal") - brk("accessory_load"))/brk("tractive"));
            if v.kind == PowertrainKind::Phev {
                let modes: Vec<String> = sm.time_in_mode.iter().map(|t| format!("{} {:.0} s", t.name, t.time_s)).collect();
                let (mut e_cd, mut p_cd_max, mut batt_out_j, mut batt_in_j) = (0.0, 0.0f64, 0.0, 0.0);
                for st in &res.trace {
                    if !st.engine_on && st.motor_mech_w > 0.0 { e_cd += st.motor_mech_w * st.dt_s; p_cd_max = p_cd_max.max(st.motor_mech_w); if std::env::var("CDLIST").is_ok() { eprintln!("cd t {:.0} v {:.1} km/h P {:.1} kW batt {:.1} kW", st.time_s, 1.8 * (st.speed_start_mps + st.speed_end_mps), st.motor_mech_w / 1e3, st.battery_terminal_w / 1e3); } }
                    if st.battery_internal_w > 0.0 { batt_out_j += st.battery_internal_w * st.dt_s } else { batt_in_j += st.battery_internal_w * st.dt_s }
                }
                println!("  modes: {}; engine on {:.0} s, starts {}; electric-only drive at the motor shaft {:.4} kWh (max {:.1} kW); battery internal out {:.4} / in {:.4} kWh", modes.join(", "), sm.engine_on_time_s, sm.engine_starts, e_cd / 3.6e6, p_cd_max / 1e3, batt_out_j / 3.6e6, batt_in_j / 3.6e6);
            }
            if v.engine.is_some() {
                println!("  engine_out {:.4} engine_loss {:.4} idle_loss {:.4} decel_loss {:.4} start {:.4}; fuel: friction/η {:.4} + work/η {:.4} (standstill fuel {:.4}); moving-on: {:.0} s, mean {:.0} rpm, mean BMEP {:.0} kPa; eff engine_out/fuel {:.3}",
                    net("engine_out"), net("engine_loss"), net("engine_idle_loss"), net("engine_decel_loss"), net("engine_start_loss"), f_fric * k, f_work * k, f_idle * k, eng_secs, eng_rpm_t / eng_secs.max(1e-9), eng_load_t / eng_secs.max(1e-9), net("engine_out") / net("fuel"));
            }
        }
    }
    Ok(())
}

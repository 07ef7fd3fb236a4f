//! Developer tool (accuracy misses): the i3's measured motor+inverter loss
//! on the TU Munich summer trips (battery V·I − logged fan/HVAC − 200 W −
//! torque × motor speed, 1 s means, as `accuracy`'s refit) against the
//! default form's motor (`MotorCoefficients::i3_trips`), binned by speed.
//!   cargo run --release -p ecoroute-lab --example motor_speed_probe
use ecoroute_io::measured;
use ecoroute_model::model::{Form, ModelSpec};
use ecoroute_model::presets;
use ecoroute_model::vehicle::Vehicle;

fn hvac(file: &str, bytes: &[u8]) -> Result<Vec<f64>, String> {
    let (text, _) = measured::text_from_bytes(bytes);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or_else(|| format!("{file}: no header"))?.split(';').collect();
    let col = |p: &str| header.iter().position(|h| h.starts_with(p));
    let (ih, ia) = (col("Heating Power CAN"), col("AirCon Power"));
    Ok(lines.filter(|l| !l.trim().is_empty()).map(|l| {
        let c: Vec<&str> = l.split(';').collect();
        let kw = |i: Option<usize>| i.and_then(|i| c.get(i)).and_then(|x| x.trim().parse::<f64>().ok()).unwrap_or(0.0);
        1000.0 * (kw(ih) + kw(ia))
    }).collect())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut spec = presets::preset("i3-2014")?;
    spec.model = Some(ModelSpec { form: Some(Form::Default), ..Default::default() });
    let v = Vehicle::from_spec(&spec)?;
    let m = v.motor.as_ref().unwrap();
    let k = v.driveline.final_drive / v.driveline.wheel_radius_m;
    let edges = [0.0, 20.0, 40.0, 60.0, 80.0, 90.0, 100.0, 110.0, 200.0];
    let dir = format!("{}/../shared/reference/measured/bmw_i3_tum/trips", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    println!("bins km/h: seconds | measured loss kWh | model loss kWh (of which kw·ω³) | measured/model | shaft kWh");
    let mut tot = vec![[0.0f64; 5]; edges.len() - 1];
    let mut fit = vec![[0.0f64; 5]; edges.len() - 1];
    for name in ["TripA15", "TripA16", "TripA22", "TripA26"] {
        let f = format!("{dir}/{name}.csv");
        let bytes = std::fs::read(&f).map_err(|e| format!("{f}: {e}"))?;
        let t = measured::parse_bytes(&f, &bytes)?;
        let h = hvac(&f, &bytes)?;
        let (tq, p) = (t.motor_torque_nm.as_ref().ok_or_else(|| format!("{f}: no motor torque column"))?, t.battery_power_w.as_ref().ok_or_else(|| format!("{f}: no battery power"))?);
        let mut acc = vec![[0.0f64; 5]; edges.len() - 1];
        // 1 s means
        let mut i = 0;
        while i < t.time_s.len() {
            let s = t.time_s[i].floor();
            let (mut n, mut vs, mut meas, mut model, mut kwp, mut shaft) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            while i < t.time_s.len() && t.time_s[i].floor() == s {
                let w = t.speed_mps[i] * k;
                meas += p[i] - h[i] - 200.0 - tq[i] * w;
                // loss_w with the fit's torque threshold
                let tt = if tq[i].abs() > 0.5 { tq[i] } else { 0.0 };
                model += m.loss_w(tt, w);
                kwp += m.loss_w(1e-12, w) - m.loss_w(1e-12, 0.0);
                shaft += tq[i] * w;
                vs += t.speed_mps[i];
                n += 1.0;
                i += 1;
            }
            let kmh = vs / n * 3.6;
            let b = edges.windows(2).position(|e| kmh >= e[0] && kmh < e[1]).unwrap_or(edges.len() - 2);
            for (j, x) in [1.0, meas / n / 3.6e6, model / n / 3.6e6, kwp / n / 3.6e6, shaft / n / 3.6e6].iter().enumerate() {
                acc[b][j] += x;
                tot[b][j] += x;
                if name != "TripA16" { fit[b][j] += x; }
            }
        }
        // regen and drive, logged vs model, on the same drive (diagnosis::trip's route)
        {
            let data = ecoroute_diagnosis::trip::TripData::new(&t, &v)?;
            let (trace, _) = data.step_energies(&v, &[]);
            let (mut mneg, mut mpos, mut mbatt_neg, mut mfric, mut mtrneg) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for st in &trace {
                if st.motor_mech_w < 0.0 { mneg += st.motor_mech_w * st.dt_s; mbatt_neg += st.motor_electric_w * st.dt_s; } else { mpos += st.motor_mech_w * st.dt_s; }
                mfric += st.friction_brake_w * st.dt_s;
                if st.tractive_w < 0.0 { mtrneg += st.tractive_w * st.dt_s; }
            }
            let (mut lneg, mut lpos, mut lel_neg, mut lel_pos) = (0.0, 0.0, 0.0, 0.0);
            for j in 1..t.time_s.len() {
                let dt = t.time_s[j] - t.time_s[j - 1];
                let sh = tq[j] * t.speed_mps[j] * k;
                let el = p[j] - h[j] - 200.0;
                if tq[j] < -0.5 { lneg += sh * dt; lel_neg += el * dt; } else if tq[j] > 0.5 { lpos += sh * dt; lel_pos += el * dt; }
            }
            let kk = 1.0 / 3.6e6;
            println!("{name}: shaft kWh logged +{:.3} / {:.3} (regen), model +{:.3} / {:.3}; regen electric logged {:.3} (η {:.3}), model motor_electric {:.3} (η {:.3}); model wheel braking {:.3}, friction {:.3}; logged drive electric {:.3} (shaft/elec {:.3})",
                lpos * kk, lneg * kk, mpos * kk, mneg * kk, lel_neg * kk, lel_neg / lneg, mbatt_neg * kk, mbatt_neg / mneg, mtrneg * kk, mfric * kk, lel_pos * kk, lpos / lel_pos);
        }
        println!("{name}");
        for (b, a) in acc.iter().enumerate() {
            if a[0] > 0.0 {
                println!("  {:>3}-{:<3} {:6.0} s | {:7.4} | {:7.4} ({:7.4}) | {:5.3} | {:7.4}", edges[b], edges[b + 1], a[0], a[1], a[2], a[3], a[1] / a[2], a[4]);
            }
        }
    }
    {
        use ecoroute_model::sim::{simulate, SimOptions};
        for pid in ["i3-2014", "leaf-2013"] {
        let mut es = presets::preset(pid)?;
        es.model = spec.model.clone();
        es.glider.mass_kg = es.glider.etw_lb * ecoroute_model::units::KG_PER_LB;
        let ev = Vehicle::from_spec(&es)?;
        for c in ["udds", "hwfet"] {
            print!("{pid} ");
            let pth = format!("{}/routes/cycles/{c}.csv", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
            let text = std::fs::read_to_string(&pth).map_err(|e| format!("{pth}: {e}"))?;
            let r = ecoroute_io::route_csv::parse(&pth, &text)?;
            let res = simulate(&ev, &r, &SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: true })?;
            let mut bins = vec![[0.0f64; 2]; edges.len() - 1];
            for st in &res.trace {
                let kmh = 1.8 * (st.speed_start_mps + st.speed_end_mps);
                let b = edges.windows(2).position(|e| kmh >= e[0] && kmh < e[1]).unwrap_or(edges.len() - 2);
                let loss = st.motor_electric_w - st.motor_mech_w;
                bins[b][0] += st.dt_s;
                bins[b][1] += loss * st.dt_s / 3.6e6;
            }
            let model: f64 = bins.iter().map(|b| b[1]).sum();
            let corr = |w: &Vec<[f64; 5]>| -> f64 { bins.iter().zip(w).map(|(b, a)| if a[2] > 0.0 { b[1] * a[1] / a[2] } else { b[1] }).sum() };
            let (c_fit, c_all) = (corr(&fit), corr(&tot));
            let bi = res.summary.battery_internal_net_kj / 3600.0;
            println!("{c}: model motor loss {model:.4} kWh, with the in-fit trips' measured/model per speed bin {c_fit:.4} ({:+.2} % of battery energy), with all four {c_all:.4} ({:+.2} %)", 100.0 * (c_fit - model) / bi, 100.0 * (c_all - model) / bi);
            for (e, b) in edges.windows(2).zip(&bins) { if b[0] > 0.0 { print!("  {}-{}: {:.0} s {:.4}", e[0], e[1], b[0], b[1]); } }
            println!();
        }
        }
        print!("in-fit three trips:");
        for (e, a) in edges.windows(2).zip(&fit) { if a[0] > 0.0 { print!("  {}-{}: {:.0} s {:.3}", e[0], e[1], a[0], a[1] / a[2]); } }
        println!();
    }
    println!("all four");
    for (b, a) in tot.iter().enumerate() {
        if a[0] > 0.0 {
            println!("  {:>3}-{:<3} {:6.0} s | {:7.4} | {:7.4} ({:7.4}) | {:5.3} | {:7.4} | mean W meas {:5.0} model {:5.0}", edges[b], edges[b + 1], a[0], a[1], a[2], a[3], a[1] / a[2], a[4], a[1] * 3.6e6 / a[0], a[2] * 3.6e6 / a[0]);
        }
    }
    Ok(())
}

// appended: the EPA cycles' model motor loss by the same speed bins, and
// what it would be with the trips' measured/model ratio per bin
#[allow(dead_code)]
fn unused() {}

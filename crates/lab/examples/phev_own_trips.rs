//! Developer tool: the diagnosis of the PHEV presets' own trips (or any
//! presets', `PRESETS=…`) — the
//! model with an effect put in, written as a 10 Hz log of fuel and battery
//! power, diagnosed with the model as it is (`cargo run --release --example
//! phev_own_trips`). Prints one line per case and the count named right
//! (the injected effect, or `none` without one): docs/diagnosis.md.
use ecoroute_diagnosis::{self as diagnosis, effects::EffectKind, Adjusted};
use ecoroute_io::measured;
use ecoroute_model::route::Route;
use ecoroute_model::sim::{simulate, SimOptions};
use ecoroute_model::vehicle::Vehicle;

/// The model's own trip on `cycle` with `effect` at `x`, as a 10 Hz log.
fn own_trip_csv(v: &Vehicle, cycle: &str, effect: EffectKind, x: f64) -> Result<String, Box<dyn std::error::Error>> {
    let p = format!("{}/routes/cycles/{cycle}.csv", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{p}: {e}"))?;
    let r = ecoroute_io::route_csv::parse(&p, &text)?;
    let mut w = v.clone();
    effect.apply(&mut w, x);
    let (t, s) = r.to_time_series();
    let route = Route::from_cycle("own", &t, &s, None)?;
    let res = simulate(&w, &route, &SimOptions::default())?;
    // `ONLY=fuel` or `ONLY=battery`: a log of one of the two channels.
    let only = match (v.engine.is_some(), v.motor.is_some()) {
        (true, false) => "fuel".to_string(),
        (false, true) => "battery".to_string(),
        _ => std::env::var("ONLY").unwrap_or_default(),
    };
    let mut out = String::from(match only.as_str() {
        "fuel" => "time_s,speed_mps,fuel_power_kw\n",
        "battery" => "time_s,speed_mps,battery_power_kw\n",
        _ => "time_s,speed_mps,fuel_power_kw,battery_power_kw\n",
    });
    let mut k = 0;
    // `HZ=1`: logged at the cycle's own seconds instead of at 10 Hz.
    let hz: f64 = std::env::var("HZ").ok().and_then(|x| x.parse().ok()).unwrap_or(10.0);
    let n = (t.last().ok_or_else(|| format!("{p}: no samples"))? * hz).round() as usize;
    for i in 0..=n {
        let ti = i as f64 / hz;
        while k + 1 < res.trace.len() && res.trace[k].time_s < ti {
            k += 1;
        }
        let st = &res.trace[k];
        let j = t.partition_point(|&x| x <= ti).clamp(1, t.len() - 1);
        let sp = s[j - 1] + (s[j] - s[j - 1]) * ((ti - t[j - 1]) / (t[j] - t[j - 1])).clamp(0.0, 1.0);
        out += &match only.as_str() {
            "fuel" => format!("{ti:.1},{sp:.4},{:.6}\n", st.fuel_w / 1000.0),
            "battery" => format!("{ti:.1},{sp:.4},{:.6}\n", st.battery_terminal_w / 1000.0),
            _ => format!("{ti:.1},{sp:.4},{:.6},{:.6}\n", st.fuel_w / 1000.0, st.battery_terminal_w / 1000.0),
        };
    }
    Ok(out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cases = [(EffectKind::AccessoryPower, 0.0), (EffectKind::AccessoryPower, 2000.0), (EffectKind::Mass, 250.0), (EffectKind::Headwind, 5.0), (EffectKind::RollingResistance, 1.3)];
    let (mut right, mut n) = (0, 0);
    // `PRESETS=a,b,…`: other presets (a BEV's log has its battery, a
    // conventional car's its fuel).
    let ids = std::env::var("PRESETS").unwrap_or_else(|_| "camaro-phev,volt-2012,insight-2010".into());
    for id in ids.split(',') {
        let v = Vehicle::from_spec(&ecoroute_diagnosis::diagnosis_spec(&ecoroute_model::presets::preset(id)?))?;
        for cycle in ["udds", "us06", "hwfet"] {
            for (e, x) in cases {
                let csv = own_trip_csv(&v, cycle, e, x)?;
                // `WRITE_DIR=dir`: each case's log is also written there.
                if let Ok(dir) = std::env::var("WRITE_DIR") {
                    let out = format!("{dir}/{id}-{cycle}-{}-{x}.csv", e.name());
                    std::fs::write(&out, &csv).map_err(|e| format!("{out}: {e}"))?;
                }
                let trip = measured::parse("own.csv", &csv)?;
                let d = diagnosis::diagnose(&Adjusted::new(&v), &trip, None)?;
                let expect = if x == 0.0 { "none" } else { e.name() };
                let ok = d.verdict == expect;
                right += ok as usize;
                n += 1;
                let fitted = d.verdict_params.iter().map(|p| format!("{} {:.3}", p.name, p.magnitude)).collect::<Vec<_>>().join(", ");
                println!("{} {id:<13} {cycle:<6} {:<18} {x:>7} gap {:+6.2} % -> {:<18} {fitted}", if ok { "OK" } else { "--" }, e.name(), d.gap_before_pct, d.verdict);
            }
        }
    }
    println!("named right: {right} of {n}");
    Ok(())
}

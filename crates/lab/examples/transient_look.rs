//! Developer tool: the calibrated model's fuel against the synthetic car's,
//! step by step, on a no-effect trip at noise 0, by driving situation:
//! `cargo run --release -p ecoroute-lab -p ecoroute-lab --example transient_look -- ROUTE_INDEX SEED` (the
//! check's routes: 0 UDDS, 1 HWFET, 2 Town 1, 3 Bypass 1, 4/5 hilly UDDS/HWFET,
//! 9 the calibration drive itself on the calibration's seed;
//! `BLOCKS=1` also prints measured and model energy per 300 s block;
//! `ROWS=1` also prints every step with both cars' gear and engine speed;
//! `ENGINE_SPEED=1` gives the logs the engine speed, as an OBD logger has it).
use ecoroute_diagnosis::{self as diagnosis, TripData};
use ecoroute_lab::check;
use ecoroute_io::measured;
use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
use ecoroute_model::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let route_i: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(50_011);
    let spec = ecoroute_model::presets::preset("camry-2018")?;
    let v = Vehicle::from_spec(&ecoroute_diagnosis::diagnosis_spec(&spec))?;
    // `ENGINE_SPEED=1`: the logs also have the engine speed, which the model's engine runs at.
    let car = SynthCar { log_engine_speed: std::env::var("ENGINE_SPEED").is_ok(), ..SynthCar::from_spec(&spec)? };
    // `NOISE=1`: the test trip's sensors at the check's level (the calibration stays at 0).
    let noise = Noise { level: 0.0 };
    let test_noise = Noise { level: std::env::var("NOISE").ok().and_then(|s| s.parse().ok()).unwrap_or(0.0) };
    let cal = synth::generate(&car, &check::calibration_target(), Injection::None, noise, 51_000);
    let (adj, c) = diagnosis::calibrate(&v, &measured::parse(&cal.name, &cal.csv)?)?;
    eprintln!("calibration: {:?}", c.effects.iter().map(|p| (p.name.clone(), p.magnitude)).collect::<Vec<_>>());
    // Route index 9: the calibration drive itself, on the calibration's own seed.
    let cal_target = check::calibration_target();
    let (target, seed) = if route_i == 9 { (&cal_target, 51_000) } else { (&check::targets(false)[route_i], seed) };
    let st = synth::generate(&car, target, Injection::None, test_noise, seed);
    let truth = synth::simulate_truth(&car, target, Injection::None, seed)?;
    // `TRUE_ELEV=1` / `TRUE_SPEED=1`: that column of the noisy log replaced by
    // the synthetic car's truth (which sensor's noise moves the gap).
    let (te, ts) = (std::env::var("TRUE_ELEV").is_ok(), std::env::var("TRUE_SPEED").is_ok());
    let csv: String = st
        .csv
        .lines()
        .enumerate()
        .map(|(i, line)| {
            let mut f: Vec<String> = line.split(',').map(str::to_string).collect();
            let Some(t) = f[0].parse::<f64>().ok().filter(|_| i > 0 && (te || ts)) else {
                return format!("{line}\n");
            };
            let k = ((t * 10.0).round() as usize).min(truth.samples.len() - 1);
            if ts {
                f[1] = format!("{:.4}", truth.samples[k].v_mps / ecoroute_model::units::MPS_PER_MPH);
            }
            if te {
                f[2] = format!("{:.3}", truth.samples[k].z_m);
            }
            format!("{}\n", f.join(","))
        })
        .collect();
    let mt = measured::parse(&st.name, &csv)?;
    let mut data = TripData::new(&mt, &adj.vehicle)?;
    data.discrepancy = adj.discrepancy.clone();
    let (tr, e) = data.step_energies(&adj.vehicle, &adj.post);
    let mut cats: std::collections::BTreeMap<&str, (f64, f64, f64, usize)> = Default::default();
    let mut t = 0.0;
    let mut rows = Vec::new();
    for (s, ej) in tr.iter().zip(&e) {
        let t1 = t + s.dt_s;
        // The measured energy over the model step, from the 1 Hz log.
        let m = data.measured_between(t, t1);
        let r = m - ej;
        let vmid = 0.5 * (s.speed_start_mps + s.speed_end_mps);
        let cat = if vmid < 0.1 { "standstill" } else if s.accel_mps2 > 0.2 && vmid < 6.0 { "launch" } else if s.accel_mps2 > 0.2 { "accel" } else if s.accel_mps2 < -0.2 { "decel" } else if s.grade_pct > 0.5 { "cruise up" } else if s.grade_pct < -0.5 { "cruise down" } else { "cruise" };
        let c = cats.entry(cat).or_default();
        c.0 += m;
        c.1 += ej;
        c.2 += r * r;
        c.3 += 1;
        // synthetic gear / rpm at the step's middle
        let k = truth.samples.partition_point(|x| x.t_s < t + 0.5 * s.dt_s);
        let (g, rpm) = truth.samples.get(k).map_or((0, 0.0), |x| (x.gear, x.engine_rpm));
        rows.push((t, vmid, s.accel_mps2, m / s.dt_s / 1000.0, ej / s.dt_s / 1000.0, s.gear, s.engine_speed_rpm, g, rpm));
        t = t1;
    }
    // Per 300 s block: measured and model energy, gap.
    if std::env::var("BLOCKS").is_ok() {
        let mut t = 0.0;
        let mut blk = vec![(0.0, 0.0); 0];
        for (s, ej) in tr.iter().zip(&e) {
            let k = (t / 300.0) as usize;
            if blk.len() <= k { blk.resize(k + 1, (0.0, 0.0)); }
            blk[k].0 += data.measured_between(t, t + s.dt_s);
            blk[k].1 += ej;
            t += s.dt_s;
        }
        for (k, (m, s)) in blk.iter().enumerate() {
            println!("block {:5}-{:5} s measured {:7.0} kJ model {:7.0} kJ gap {:+5.1} %", k * 300, (k + 1) * 300, m / 1e3, s / 1e3, 100.0 * (m - s) / m);
        }
    }
    for (k, (m, s, r2, n)) in &cats {
        println!("{k:>10}: {n:5} steps measured {:8.0} kJ model {:8.0} kJ diff {:+7.0} kJ, rms per step {:.2} kJ", m / 1e3, s / 1e3, (m - s) / 1e3, (r2 / *n as f64).sqrt() / 1e3);
    }
    if std::env::var("ROWS").is_ok() {
        for r in rows {
            println!("{:7.1} v {:5.2} a {:+5.2} meas {:6.2} kW model {:6.2} kW | model g{} {:5.0} rpm | synth g{} {:5.0} rpm", r.0, r.1, r.2, r.3, r.4, r.5, r.6, r.7, r.8);
        }
    }
    Ok(())
}

//! How much of the synthetic check's misses the logged elevation causes: the
//! check's i3 (or another preset's) trips at noise level 1 on the
//! development seeds (offset 50000), diagnosed once as logged and once with
//! the elevation column replaced by the synthetic car's true elevation (all
//! other sensor noise kept).
//!
//! `cargo run --release -p ecoroute-lab -p ecoroute-lab --example diagnosis_true_elevation -- i3-2014 [true]`
//!
//! With `true`, `ELEV_MODE=quant` logs the true elevation in whole metres
//! (quantisation alone) and `ELEV_MODE=drift` the true elevation plus a drift
//! of the generator's size (σ 1.5 m, τ 300 s; each log its own), unquantised.
use ecoroute_diagnosis::{calibrate, diagnose};
use ecoroute_lab::check;
use ecoroute_io::measured;
use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
use ecoroute_model::vehicle::Vehicle;

fn fix_elev(csv: &str, truth: &synth::Truth) -> Result<String, Box<dyn std::error::Error>> {
    let mode = std::env::var("ELEV_MODE").unwrap_or_default();
    // Each log its own drift: seeded from its own text (FNV-1a).
    let mut state: u64 = csv.bytes().fold(0xcbf29ce484222325, |h, b| (h ^ b as u64).wrapping_mul(0x100000001b3));
    let mut unif = move || { state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64 };
    let mut normal = move || { let (a, b) = (unif(), unif()); (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos() };
    let (tau, sigma) = (300.0_f64, 1.5_f64);
    let mut drift = sigma * normal();
    let mut t_prev = 0.0_f64;
    let mut out = String::new();
    for (i, line) in csv.lines().enumerate() {
        if i == 0 { out.push_str(line); out.push('\n'); continue; }
        let mut f: Vec<String> = line.split(',').map(|s| s.to_string()).collect();
        let t: f64 = f[0].parse().map_err(|e| format!("line {}: time `{}`: {e}", i + 1, f[0]))?;
        let k = ((t * 10.0).round() as usize).min(truth.samples.len() - 1);
        let z = truth.samples[k].z_m;
        let phi = (-(t - t_prev).max(0.0) / tau).exp();
        t_prev = t;
        drift = phi * drift + sigma * (1.0 - phi * phi).sqrt() * normal();
        let z = match mode.as_str() { "quant" => z.round(), "drift" => z + drift, _ => z };
        f[2] = format!("{:.3}", z);
        out.push_str(&f.join(","));
        out.push('\n');
    }
    Ok(out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let id = std::env::args().nth(1).unwrap_or("i3-2014".into());
    let fix = std::env::args().nth(2).is_some_and(|a| a == "true");
    let spec = ecoroute_model::presets::preset(&id)?;
    let v = Vehicle::from_spec(&ecoroute_diagnosis::diagnosis_spec(&spec))?;
    let car = SynthCar::from_spec(&spec)?;
    let noise = Noise { level: 1.0 };
    let bev = v.engine.is_none();
    let ct = check::calibration_target();
    let mut cal = synth::generate(&car, &ct, Injection::None, noise, 51000);
    if fix { cal.csv = fix_elev(&cal.csv, &synth::simulate_truth(&car, &ct, Injection::None, 51000)?)?; }
    let (adj, _) = calibrate(&v, &measured::parse("cal", &cal.csv)?)?;
    let (mut ok, mut n) = (0, 0);
    let mut seed = 50001;
    for target in check::targets(false) {
        for inj in check::injections(bev, false) {
            seed += 1;
            let mut st = synth::generate(&car, &target, inj, noise, seed);
            if fix { st.csv = fix_elev(&st.csv, &synth::simulate_truth(&car, &target, inj, seed)?)?; }
            let d = diagnose(&adj, &measured::parse("t", &st.csv)?, None)?;
            if inj != Injection::None { n += 1; if d.verdict == inj.name() { ok += 1; } }
        }
    }
    println!("{id} fix_elev={fix}: {ok}/{n}");
    Ok(())
}

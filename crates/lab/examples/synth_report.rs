//! The synthetic-trip generator's realism report: energy per km for each
//! injection, speed tracking, ledger closure, regen share and warm-up
//! (`cargo run --release -p ecoroute-lab --example synth_report`).

use ecoroute_model::{fuel::Fuel, presets::preset, units};
use ecoroute_synth::{generate, simulate_truth, Injection, Noise, Sample, SynthCar, Target, Truth};

fn target(name: &str) -> Result<Target, Box<dyn std::error::Error>> {
    let path = format!("{}/../../routes/cycles/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    Ok(Target::from_route(&ecoroute_io::route_csv::parse(&path, &text)?))
}

fn car(id: &str) -> Result<SynthCar, Box<dyn std::error::Error>> {
    Ok(SynthCar::from_spec(&preset(id)?)?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let km = |t: &Target| t.distance_m() / 1000.0;
    println!("\n| car | cycle | injection | truth | energy | per km | vs baseline |");
    println!("|---|---|---|---|---|---|---|");
    for (id, bev) in [("i3-2014", true), ("camry-2018", false)] {
        let c = car(id)?;
        for name in ["udds", "hwfet"] {
            let t = target(name)?;
            let mut base = 0.0;
            for inj in Injection::samples(bev) {
                let trip = generate(&c, &t, inj, Noise { level: 1.0 }, 1);
                if inj == Injection::None {
                    base = trip.energy_j;
                }
                let per_km = if bev {
                    format!("{:.1} Wh/km", trip.energy_j / 3600.0 / km(&t))
                } else {
                    let gal = trip.energy_j / (Fuel::Gasoline.properties().energy_kwh_per_gal * units::J_PER_KWH);
                    format!("{:.2} L/100km ({:.1} mpg)", gal * units::L_PER_GAL / km(&t) * 100.0, km(&t) * 1000.0 / units::M_PER_MILE / gal)
                };
                let truth = trip.truth_magnitude.map_or("-".to_string(), |m| format!("{m:.3}"));
                println!("| {id} | {name} | {} | {truth} | {:.3} MJ | {per_km} | {:+.1} % |", inj.name(), trip.energy_j / 1e6, (trip.energy_j / base - 1.0) * 100.0);
            }
        }
    }
    let rms = |tr: &Truth| (tr.samples.iter().map(|s| (s.v_mps - s.target_mps).powi(2)).sum::<f64>() / tr.samples.len() as f64).sqrt();
    for (id, name) in [("i3-2014", "udds"), ("i3-2014", "hwfet"), ("camry-2018", "udds"), ("camry-2018", "hwfet")] {
        let tr = simulate_truth(&car(id)?, &target(name)?, Injection::None, 1)?;
        let l = &tr.ledger;
        let moving: Vec<&Sample> = tr.samples.iter().filter(|s| s.v_mps > 0.0).collect();
        let mean_rpm = moving.iter().map(|s| s.engine_rpm).sum::<f64>() / moving.len() as f64;
        println!(
            "\n{id} {name}: speed RMS error {:.3} m/s, closure {:.1e}, regen share of wheel braking {:.3}, mean engine rpm moving {mean_rpm:.0}",
            rms(&tr),
            l.closure(),
            if l.braking_wheel_j > 0.0 { l.regen_wheel_j / l.braking_wheel_j } else { 0.0 }
        );
        println!("{l:#?}");
    }
    let cold = simulate_truth(&car("camry-2018")?, &target("udds")?, Injection::ColdStart { ambient_c: 20.0 }, 1)?;
    let warm = cold.samples.iter().find(|s| s.coolant_c >= 89.9).map_or(f64::NAN, |s| s.t_s);
    println!("camry-2018 udds cold start at 20 °C: coolant reaches 90 °C after {warm:.0} s");
    Ok(())
}

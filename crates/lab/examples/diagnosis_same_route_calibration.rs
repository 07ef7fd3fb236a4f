//! Is the conventional car's miss a matter of what the calibration drive
//! covers? Each route's trips of the check (development seeds, offset
//! 50000) are diagnosed with the model calibrated on a no-effect trip of the
//! *same* route (another seed) instead of the dynamometer session.
//!
//! `cargo run --release -p ecoroute-lab -p ecoroute-lab --example diagnosis_same_route_calibration -- camry-2018 [NOISE_LEVEL]`
use ecoroute_diagnosis::{calibrate, diagnose};
use ecoroute_lab::check;
use ecoroute_io::measured;
use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
use ecoroute_model::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let id = std::env::args().nth(1).unwrap_or("camry-2018".into());
    let level: f64 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let spec = ecoroute_model::presets::preset(&id)?;
    let v = Vehicle::from_spec(&ecoroute_diagnosis::diagnosis_spec(&spec))?;
    let car = SynthCar::from_spec(&spec)?;
    let noise = Noise { level };
    let bev = v.engine.is_none();
    let (mut ok, mut n, mut none_ok, mut nn) = (0, 0, 0, 0);
    let mut seed = 50001;
    for target in check::targets(false) {
        let cal = synth::generate(&car, &target, Injection::None, noise, seed + 900_000);
        let (adj, _) = calibrate(&v, &measured::parse("calibration", &cal.csv)?)?;
        let (mut route_ok, mut route_n) = (0, 0);
        for inj in check::injections(bev, false) {
            seed += 1;
            let st = synth::generate(&car, &target, inj, noise, seed);
            let d = diagnose(&adj, &measured::parse("trip", &st.csv)?, None)?;
            if inj == Injection::None {
                nn += 1;
                none_ok += usize::from(d.verdict == "none");
            } else {
                n += 1;
                route_n += 1;
                if d.verdict == inj.name() {
                    ok += 1;
                    route_ok += 1;
                }
            }
        }
        println!("{}: {route_ok}/{route_n}", target.name);
    }
    println!("{id} at noise level {level}, calibrated on the same route: {ok}/{n} identified, none {none_ok}/{nn}");
    Ok(())
}

//! Developer tool: what a calibration's discrepancy term adds, regime by
//! regime, on another trip of the car, beside the model's own energy there
//! (`cargo run --release -p ecoroute-lab -p ecoroute-lab --example discrepancy_look -- camry-2018 CALIBRATION.csv TRIP.csv`).
//! Each column is one term of `trip::Discrepancy` (constant, v, v², v³,
//! positive and negative flat-road power, its square, the three changes per
//! second, a⁺·v, a⁻·v, braking, standstill), kJ.
use ecoroute_model::balance::Case;
use ecoroute_diagnosis::{self as diagnosis, trip};
use ecoroute_io::measured;
use ecoroute_model::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 4 {
        eprintln!("usage: discrepancy_look PRESET CALIBRATION.csv TRIP.csv");
        std::process::exit(2);
    }
    let v = Vehicle::from_spec(&ecoroute_diagnosis::diagnosis_spec(&ecoroute_model::presets::preset(&a[1])?))?;
    let read = |p: &str| -> Result<_, Box<dyn std::error::Error>> {
        let text = std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"))?;
        Ok(measured::parse(p, &text)?)
    };
    let (adj, _) = diagnosis::calibrate(&v, &read(&a[2])?)?;
    let Some(d) = adj.discrepancy.clone() else {
        println!("the calibration kept no discrepancy term");
        return Ok(());
    };
    println!("beta {:?}", d.beta.iter().map(|b| (b * 1000.0).round() / 1000.0).collect::<Vec<_>>());
    println!("speed up to {:.1} m/s, positive flat-road power up to {:.0} W", d.speed_max_mps, d.pos_max_w);
    let data = trip::TripData::new(&read(&a[3])?, &adj.vehicle)?;
    let (trace, _) = data.step_energies(&adj.vehicle, &[]);
    let feats = trip::trace_features_within(&adj.vehicle, &trace, data.channel, d.speed_max_mps, d.pos_max_w);
    let names = ["idle", "brake", "propel"];
    let mut terms = [[0.0f64; trip::DISCREPANCY_FEATURES]; 3];
    let mut model = [0.0f64; 3];
    for (f, s) in feats.iter().zip(&trace) {
        let r = match s.case {
            Case::Idle => 0,
            Case::Brake => 1,
            Case::Propel => 2,
        };
        for j in 0..trip::DISCREPANCY_FEATURES {
            terms[r][j] += f[j] * d.beta[j] * s.dt_s / 1000.0;
        }
        // The model's own energy in the channel compared (without the term).
        model[r] += match data.channel {
            trip::Channel::Fuel => s.fuel_w,
            trip::Channel::Battery => s.battery_terminal_w,
            trip::Channel::FuelAndBattery => s.fuel_w + s.battery_terminal_w,
            trip::Channel::MotorShaft => s.motor_mech_w,
        } * s.dt_s
            / 1000.0;
    }
    for r in 0..3 {
        let sum: f64 = terms[r].iter().sum();
        println!("{:<6} model {:>8.0} kJ, term {:>+8.0} kJ: {:?}", names[r], model[r], sum, terms[r].iter().map(|x| x.round()).collect::<Vec<_>>());
    }
    Ok(())
}

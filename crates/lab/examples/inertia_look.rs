//! Developer tool: the inertia coefficient the logged torque shows on each
//! shared i3 trip (`ecoroute_diagnosis::inertia`), kg.
use ecoroute_io::measured;
use ecoroute_model::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let v = Vehicle::from_spec(&ecoroute_diagnosis::diagnosis_spec(&ecoroute_model::presets::preset("i3-2014")?))?;
    let dir = ecoroute_lab::real_check::default_dir();
    for name in ecoroute_lab::real_check::BASE_TRIPS.iter().chain(&ecoroute_lab::real_check::HVAC_TRIPS) {
        let path = dir.join(format!("{name}.csv"));
        let trip = measured::parse_bytes(&path.display().to_string(), &std::fs::read(&path)?)?;
        println!("{name} {:.0} kg", ecoroute_diagnosis::inertia::coefficient_kg(&trip, &v).unwrap_or(f64::NAN));
    }
    Ok(())
}

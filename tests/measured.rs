//! The measured-trip parser on the real files in `../shared/reference/measured`
//! (TU Munich BMW i3 trip A07, ANL D3 2018 Camry test 61811012). A test fails
//! where that directory is not present.

use ecoroute::io::measured::{self, FuelChannel, MeasuredTrip};
use ecoroute::units::M_PER_MILE;
use std::path::PathBuf;

fn reference() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/measured");
    // Fails loudly without the shared reference data: a missing directory is
    // a broken checkout, not a pass.
    assert!(dir.is_dir(), "{} not found: these tests need ../shared/reference/measured next to the repository", dir.display());
    Some(dir)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// ∫ battery power dt, trapezoidal, kWh.
fn battery_kwh(t: &MeasuredTrip) -> f64 {
    let p = t.battery_power_w.as_ref().expect("battery power");
    let j: f64 = (1..t.len()).map(|k| 0.5 * (p[k - 1] + p[k]) * (t.time_s[k] - t.time_s[k - 1])).sum();
    j / 3.6e6
}

#[test]
fn tum_bmw_i3_trip_a07() {
    let Some(dir) = reference() else { return };
    let path = dir.join("bmw_i3_tum/trips/TripA07.csv");
    let bytes = std::fs::read(&path).unwrap();
    let (text, latin1) = measured::text_from_bytes(&bytes);
    assert!(latin1, "TripA07.csv is Latin-1");
    let trip = measured::parse("TripA07.csv", &text).unwrap();
    assert_eq!(trip.name, "TripA07");
    assert!((trip.len() as i64 - 20933).abs() <= 2, "{} rows", trip.len());
    assert_eq!(trip.time_s[0], 0.0);
    // Speed in m/s: the i3 tops out well below 150 km/h.
    let vmax = trip.speed_mps.iter().cloned().fold(0.0, f64::max);
    assert!(vmax > 10.0 && vmax < 42.0, "v_max {vmax} m/s");
    let used: Vec<(&str, &str)> = trip.columns.iter().map(|c| (c.header.as_str(), c.quantity.as_str())).collect();
    for want in [
        ("Time [s]", "time"),
        ("Velocity [km/h]", "speed"),
        ("Elevation [m]", "elevation"),
        ("Motor Torque [Nm]", "motor_torque"),
        ("Battery Voltage [V]", "battery_voltage"),
        ("Battery Current [A]", "battery_current"),
        ("SoC [%]", "soc"),
        ("Ambient Temperature [°C]", "ambient"),
    ] {
        assert!(used.contains(&want), "{want:?} not in {used:?}");
    }
    assert_eq!(trip.columns.len(), 8, "{used:?}");
    for h in ["displayed SoC [%]", "Heating Power CAN [kW]", "AirCon Power [kW]", "Requested Heating Power [W]"] {
        assert!(trip.ignored.iter().any(|i| i == h), "{h} not ignored: {:?}", trip.ignored);
    }
    assert!(
        trip.notes.iter().any(|n| n.contains("battery current is negative while accelerating: taken as negative = discharge")),
        "{:?}",
        trip.notes
    );
    // The motor torque is read as driving-positive: it is positive on the
    // whole while the car speeds up (the split at the shaft depends on it).
    let tq = trip.motor_torque_nm.as_ref().expect("motor torque");
    let ta: f64 = (1..trip.len()).map(|k| tq[k] * (trip.speed_mps[k] - trip.speed_mps[k - 1])).sum();
    assert!(ta > 0.0, "sum T*dv {ta}");
    let km = trip.distance_m().last().unwrap() / 1000.0;
    assert!(rel(km, 44.34) < 0.01, "{km} km");
    let kwh = battery_kwh(&trip);
    assert!(rel(kwh, 6.55) < 0.02, "{kwh} kWh");
    let amb = trip.ambient_c.as_ref().unwrap();
    assert!((amb[0] - 33.5).abs() < 1e-9);
    assert!((trip.soc_pct.as_ref().unwrap()[0] - 63.4).abs() < 1e-9);

    // Grade from the whole-metre elevation: bounded, and the climb it implies
    // matches the elevation change of the trip.
    let g = trip.grade_series_pct(150.0);
    assert_eq!(g.len(), trip.len());
    assert!(g.iter().all(|g| g.abs() <= 30.0));
    let x = trip.distance_m();
    let climb: f64 = (1..g.len()).map(|k| 0.5 * (g[k - 1] + g[k]) / 100.0 * (x[k] - x[k - 1])).sum();
    let z = trip.elevation_m.as_ref().unwrap();
    let dz = z[z.len() - 1] - z[0];
    assert!((climb - dz).abs() < 10.0, "grade integrates to {climb} m, elevation changes {dz} m");

    // Through parse_bytes: the same trip, read as Latin-1 (a fact, not a note).
    let again = measured::parse_bytes("TripA07.csv", &bytes).unwrap();
    assert_eq!(again.facts, [measured::LATIN1_FACT]);
    assert!(!again.notes.iter().any(|n| n.contains("Latin-1")), "{:?}", again.notes);
    assert_eq!(again.time_s, trip.time_s);
}

#[test]
fn anl_d3_camry_61811012() {
    let Some(dir) = reference() else { return };
    let path = dir.join("anl_d3_2018_toyota_camry/61811012 Test Data.txt");
    let bytes = std::fs::read(&path).unwrap();
    let (text, latin1) = measured::text_from_bytes(&bytes);
    assert!(!latin1);
    let trip = measured::parse("anl_d3_2018_toyota_camry/61811012 Test Data.txt", &text).unwrap();
    assert_eq!(trip.name, "61811012 Test Data");
    assert!((trip.len() as i64 - 1404).abs() <= 1, "{} rows", trip.len());
    let mi = trip.distance_m().last().unwrap() / M_PER_MILE;
    assert!(rel(mi, 7.48) < 0.01, "{mi} mi");
    let Some(FuelChannel::VolumeCcps(f)) = &trip.fuel else { panic!("fuel: {:?}", trip.fuel.as_ref().map(|_| "not volume")) };
    let cm3: f64 = f.iter().sum();
    assert!(rel(cm3, 733.0) < 0.01, "{cm3} cm³");
    assert!(trip.battery_power_w.is_none());
    assert!(trip.ignored.is_empty(), "{:?}", trip.ignored);
    let units: Vec<&str> = trip.columns.iter().map(|c| c.unit.as_str()).collect();
    assert_eq!(units, vec!["s", "cm³/s", "mph"]);
}

#[test]
fn every_reference_trip_parses() {
    let Some(dir) = reference() else { return };
    let mut n = 0;
    for sub in ["bmw_i3_tum/trips", "anl_d3_2018_toyota_camry"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap() {
            let p = e.unwrap().path();
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            if ext != "csv" && ext != "txt" {
                continue;
            }
            let bytes = std::fs::read(&p).unwrap();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            let trip = measured::parse_bytes(&name, &bytes).unwrap_or_else(|e| panic!("{e}"));
            assert!(trip.len() > 1000, "{name}");
            assert!(trip.battery_power_w.is_some() || trip.fuel.is_some(), "{name}");
            if sub.starts_with("bmw") {
                // Every TUM trip logs current negative while discharging.
                assert!(trip.notes.iter().any(|n| n.contains("taken as negative = discharge")), "{name}: {:?}", trip.notes);
                assert!(trip.columns.iter().all(|c| !c.header.contains("Heat") && !c.header.contains("AirCon")), "{name}");
            }
            n += 1;
        }
    }
    assert_eq!(n, 11);
}

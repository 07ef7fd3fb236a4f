//! Measured-trip parser: never panics on any bytes (UTF-8 or Latin-1);
//! whatever it accepts has finite channels of equal length and strictly
//! increasing time, and the diagnosis' preparation of it (route, windows)
//! either works with finite energies or gives an error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(trip) = ecoroute::io::measured::parse_bytes("fuzz.csv", data) else { return };
    let n = trip.time_s.len();
    assert_eq!(trip.speed_mps.len(), n);
    assert!(trip.time_s.windows(2).all(|w| w[1] > w[0]), "time not increasing");
    assert!(trip.speed_mps.iter().all(|v| v.is_finite() && *v >= 0.0));
    for ch in [&trip.battery_power_w, &trip.grade_pct, &trip.elevation_m, &trip.ambient_c, &trip.soc_pct].into_iter().flatten() {
        assert_eq!(ch.len(), n);
        assert!(ch.iter().all(|x| x.is_finite()));
    }
    let g = trip.grade_series_pct(150.0);
    assert!(g.iter().all(|x| x.is_finite()));
    for id in ["i3-2014", "camry-2018"] {
        let v = ecoroute::Vehicle::from_spec(&ecoroute::presets::preset(id).unwrap()).unwrap();
        if let Ok(d) = ecoroute::diagnosis::TripData::new(&trip, &v) {
            assert!(d.measured_j.iter().all(|x| x.is_finite()));
        }
    }
});

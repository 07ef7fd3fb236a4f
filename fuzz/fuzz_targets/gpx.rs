//! GPX parser: never panics; whatever it accepts simulates to finite,
//! balanced results. The timed track (for pairing with a log) is strictly
//! increasing in time, with finite, non-decreasing distance, and pairs with
//! a minimal log without panicking.
#![no_main]
use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(route) = ecoroute::io::gpx::parse("fuzz.gpx", text).map(|g| g.route) {
            common::check_route(&route);
        }
        if let Ok(t) = ecoroute::io::gpx::timed_track("fuzz.gpx", text) {
            assert!(t.time_s.windows(2).all(|w| w[1] > w[0]), "time not increasing");
            assert!(t.distance_m.iter().all(|x| x.is_finite()) && t.distance_m.windows(2).all(|w| w[1] >= w[0]), "distance");
            assert!(t.elevation_m.iter().flatten().all(|z| z.is_finite()));
            let log = b"time_s,battery_power_kw\n0,1\n30,2\n61,3\n90,1\n";
            if let Ok(trip) = ecoroute::io::track::pair_files("fuzz.csv", log, "fuzz.gpx", data) {
                assert!(trip.speed_mps.iter().all(|v| v.is_finite() && *v >= 0.0));
                assert_eq!(trip.speed_mps.len(), trip.time_s.len());
            }
        }
    }
});

//! A calibration's result as a share link carries it (`dg.k`): parsing and
//! rebuilding it never panic, and a state the model accepts gives a vehicle
//! (and a shaft split's vehicle) that simulates to finite, balanced results.
#![no_main]
use ecoroute::diagnosis::calibrated::CalibratedState;
use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(state) = serde_json::from_str::<CalibratedState>(text) else { return };
    for id in ["i3-2014", "camry-2018"] {
        let v = ecoroute::Vehicle::from_spec(&ecoroute::presets::preset(id).unwrap()).unwrap();
        // The key is checked first: fuzz the rest against the preset's own key.
        let s = CalibratedState { vehicle_key: ecoroute::diagnosis::calibrated::vehicle_key(&v), ..state.clone() };
        if let Ok(adj) = s.rebuild(&v, "fuzz") {
            common::check_vehicle(&adj.vehicle);
            if let Some(shaft) = &adj.shaft {
                common::check_vehicle(&shaft.vehicle);
            }
        }
    }
});

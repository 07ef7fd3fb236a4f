//! The coarse calls the page makes, as plain Rust on serde types (so they are
//! tested natively); `ecoroute-wasm-route` and `ecoroute-wasm-diagnose` only wrap them for JavaScript. The boundary has
//! its own request/response types; internal types stay internal.
//!
//! One `evaluate` call simulates every route for a vehicle and returns ranked
//! results with balances and per-node series; `rank` re-scores summaries for a
//! new weighting without re-simulating.
//!
//! `compare` holds the route comparison calls, `diagnose` the diagnosis
//! calls and `link` the trips as a share link carries them; everything
//! public is re-exported here, so callers name `ecoroute_api::evaluate`.

use ecoroute_diagnosis as diagnosis;
use ecoroute_io as io;
use ecoroute_model::{balance, error, presets, profile, rank, route, sim, units, vehicle};

mod compare;
mod diagnose;
mod link;

pub use compare::{
    evaluate, looks_like_gpx, parse_log_route, parse_route_bytes, parse_route_file, parse_route_text, preset_info, preset_list, rank_inputs, rank_summaries,
    route_from_profile, EvaluateRequest, EvaluateResponse, PresetInfo, RouteOut, RouteResult, Series, MAX_ROUTES,
};
pub use diagnose::{
    calibration, compact_trips, diagnose, diagnose_table, diagnose_trip, join_trips, pair_track, Calibrated, DiagnoseRequest, DiagnoseResponse, NamedText,
    RequestCompacts,
};
pub use link::{CompactTrip, OtherCompacts, MAX_COMPACT_SAMPLES};

/// The synthetic trips the tests of every module share.
#[cfg(test)]
mod test_trips {
    /// The i3 and three of its synthetic trips (seeds 1–3) on the quick
    /// check's first route, as CSV text.
    pub(crate) fn i3_trips() -> (crate::vehicle::VehicleSpec, [String; 3]) {
        use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
        let spec = crate::presets::preset("i3-2014").unwrap();
        let car = SynthCar::from_spec(&spec).unwrap();
        let target = ecoroute_lab::check::targets(true).into_iter().next().unwrap();
        let trip = |seed| synth::generate(&car, &target, Injection::None, Noise { level: 1.0 }, seed).csv;
        (spec, [trip(1), trip(2), trip(3)])
    }
}

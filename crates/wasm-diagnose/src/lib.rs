//! The diagnosis view's WebAssembly module, which the page loads only when
//! that view (or GPX import) first needs it, so the first load stays small:
//! measured trips and tracks in, diagnoses out. Each export is one coarse call
//! over `ecoroute-api`, with the boundary rules of `ecoroute-wasm-route`.

use wasm_bindgen::prelude::*;

use ecoroute_api as api;
use ecoroute_wasm_boundary::{err, from_json, to_json};

#[wasm_bindgen(start)]
pub fn start() {
    ecoroute_wasm_boundary::record_panics();
}

/// The message of the last panic, if the module trapped.
#[wasm_bindgen]
pub fn last_panic() -> Option<String> {
    ecoroute_wasm_boundary::last_panic()
}

/// An upload the route parser refused, read again as bytes: a route file,
/// or else a logged drive (a measured-trip CSV) as a route to compare
/// (`RouteOut` JSON; `api::parse_route_bytes`, which also picks the message
/// when neither reads it).
#[wasm_bindgen]
pub fn parse_route_bytes(file: &str, bytes: &[u8]) -> Result<String, JsError> {
    to_json(&api::parse_route_bytes(file, bytes).map_err(err)?)
}

/// The format of an upload: "gpx" for a track, "text" otherwise (a log or
/// a table), by the route module's rule (`api::looks_like_gpx`).
#[wasm_bindgen]
pub fn route_format(file: &str, text: &str) -> String {
    if api::looks_like_gpx(file, text) { "gpx" } else { "text" }.into()
}

/// Parses a GPX track (`RouteOut` JSON, with its outline).
#[wasm_bindgen]
pub fn parse_gpx(file: &str, text: &str) -> Result<String, JsError> {
    to_json(&api::parse_route_file(file, text).map_err(err)?)
}

/// Diagnoses a measured trip (or component table): `request` is a
/// `DiagnoseRequest` (vehicle, file names), the files' bytes cross as
/// `Uint8Array`s (UTF-8 or Latin-1 text).
#[wasm_bindgen]
pub fn diagnose(request: &str, measured: &[u8], calibrate: Option<Box<[u8]>>, validate: Option<Box<[u8]>>) -> Result<String, JsError> {
    let req: api::DiagnoseRequest = from_json("diagnose", request)?;
    to_json(&api::diagnose(&req, measured, calibrate.as_deref(), validate.as_deref()).map_err(err)?)
}

/// The 1 Hz copies of a diagnosis request's trips without diagnosing them
/// (`api::compact_trips`): what the page keeps of a stopped diagnosis.
#[wasm_bindgen]
pub fn compact_trips(request: &str, measured: &[u8], calibrate: Option<Box<[u8]>>, validate: Option<Box<[u8]>>) -> Result<String, JsError> {
    let req: api::DiagnoseRequest = from_json("compact_trips", request)?;
    to_json(&api::compact_trips(&req, measured, calibrate.as_deref(), validate.as_deref()).map_err(err)?)
}

/// A log (CSV bytes) and a GPX track (bytes) of the same trip, paired into
/// one measured-trip CSV text (see `api::pair_track`).
#[wasm_bindgen]
pub fn pair_track(log_name: &str, log: &[u8], track_name: &str, track: &[u8]) -> Result<String, JsError> {
    api::pair_track(log_name, log, track_name, track).map_err(err)
}

/// Several measured trips joined end to end into one measured-trip CSV text
/// (see `api::join_trips`): `names` is a JSON array of the file names and
/// `sizes` their byte counts, the files' bytes one after another in `data`.
#[wasm_bindgen]
pub fn join_trips(names: &str, sizes: &[u32], data: &[u8]) -> Result<String, JsError> {
    let names: Vec<String> = from_json("file names", names)?;
    if names.len() != sizes.len() || sizes.iter().map(|&n| n as usize).sum::<usize>() != data.len() {
        return Err(JsError::new("join_trips: the names, sizes and data do not agree"));
    }
    let mut files = Vec::with_capacity(names.len());
    let mut at = 0usize;
    for (name, &n) in names.iter().zip(sizes) {
        files.push((name.as_str(), &data[at..at + n as usize]));
        at += n as usize;
    }
    api::join_trips(&files).map_err(err)
}

/// A shared (compact) trip back as measured-trip CSV bytes, to diagnose.
#[wasm_bindgen]
pub fn compact_trip_csv(compact: &str) -> Result<String, JsError> {
    let c: api::CompactTrip = from_json("shared trip", compact)?;
    c.to_csv().map_err(err)
}

/// Panics on purpose. Not reachable from the page's UI: it lets the tests
/// check that a panic becomes a readable message (`last_panic`) and that a
/// fresh module instance works afterwards, as the page's restart does.
#[wasm_bindgen]
pub fn self_test_panic() {
    panic!("self-test panic (on purpose)");
}


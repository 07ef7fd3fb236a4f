//! The WebAssembly boundary: the only module that knows about JavaScript.
//! Each export is one coarse call. Structured data crosses as JSON text
//! (serde_json here, `JSON.parse`/`JSON.stringify` in `web/model.js`, both
//! far faster than building JS objects field by field); route nodes go in
//! and plot series come out as one `Float64Array` each (a copy, no
//! per-value crossing). Errors become JS exceptions with the readable
//! message of `crate::Error`; a panic is recorded by the hook and can be read
//! with `last_panic()` after the trap, so the page can report it and
//! re-create the module.
//!
//! Two modules are built from this file: the route comparison's (default)
//! and, with the `diagnose-module` feature, the on-demand one (the diagnosis
//! view and GPX import), which the page loads only when it first needs it,
//! so the first page load stays small.

use std::cell::RefCell;

use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::api;

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        let what = info.payload_as_str().unwrap_or("panic");
        let msg = match info.location() {
            Some(l) => format!("internal error in the model: {what} (at {}:{})", l.file(), l.line()),
            None => format!("internal error in the model: {what}"),
        };
        LAST_PANIC.with(|p| *p.borrow_mut() = Some(msg));
    }));
}

/// The message of the last panic, if the module trapped.
#[wasm_bindgen]
pub fn last_panic() -> Option<String> {
    LAST_PANIC.with(|p| p.borrow().clone())
}

fn to_json<T: Serialize>(v: &T) -> Result<String, JsError> {
    // Every figure is finite (the model refuses NaN), so this cannot fail in
    // practice; if it did, the message says what.
    serde_json::to_string(v).map_err(|e| JsError::new(&format!("internal error in the model: result not representable as JSON ({e})")))
}

fn from_json<T: serde::de::DeserializeOwned>(what: &str, text: &str) -> Result<T, JsError> {
    serde_json::from_str(text).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

fn err(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

#[cfg(not(feature = "diagnose-module"))]
/// One preset file's text (the page fetches `presets/*.json`: data, not
/// code, so it is not compiled into the module) → `{id, name, powertrain,
/// variants, spec}`, checked.
#[wasm_bindgen]
pub fn preset_info(file: &str, text: &str) -> Result<String, JsError> {
    to_json(&api::preset_info(file, text).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// A preset's named variant (a partial spec merged over it).
#[wasm_bindgen]
pub fn apply_variant(spec: &str, variant: &str) -> Result<String, JsError> {
    let s: crate::VehicleSpec = from_json("vehicle", spec)?;
    to_json(&crate::vehicle::apply_variant(&s, variant).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// Checks a vehicle spec; returns it normalised, or throws naming the field.
#[wasm_bindgen]
pub fn check_vehicle(spec: &str) -> Result<String, JsError> {
    let s: crate::VehicleSpec = from_json("vehicle", spec)?;
    crate::Vehicle::from_spec(&s).map_err(err)?;
    to_json(&s)
}

#[cfg(not(feature = "diagnose-module"))]
/// Parses a vehicle JSON file's text.
#[wasm_bindgen]
pub fn parse_vehicle(file: &str, text: &str) -> Result<String, JsError> {
    let s = crate::vehicle::parse_spec(file, text).map_err(err)?;
    crate::Vehicle::from_spec(&s).map_err(|e| JsError::new(&format!("{file}: {e}")))?;
    to_json(&s)
}

#[cfg(not(feature = "diagnose-module"))]
/// The format of a route file: "gpx" (read by the on-demand module's
/// `parse_gpx`) or "text" (CSV or route JSON, `parse_route`).
#[wasm_bindgen]
pub fn route_format(file: &str, text: &str) -> String {
    if api::looks_like_gpx(file, text) { "gpx" } else { "text" }.into()
}

#[cfg(not(feature = "diagnose-module"))]
/// Parses an uploaded route CSV or route JSON file (`RouteOut` JSON).
#[wasm_bindgen]
pub fn parse_route(file: &str, text: &str) -> Result<String, JsError> {
    if api::looks_like_gpx(file, text) {
        return Err(JsError::new(&format!("{file}: a GPX track is read by parse_gpx (the on-demand module)")));
    }
    to_json(&api::parse_route_text(file, text).map_err(err)?)
}

#[cfg(feature = "diagnose-module")]
/// An upload the route parser refused, read again as bytes: a route file,
/// or else a logged drive (a measured-trip CSV) as a route to compare
/// (`RouteOut` JSON; `api::parse_route_bytes`, which also picks the message
/// when neither reads it).
#[wasm_bindgen]
pub fn parse_route_bytes(file: &str, bytes: &[u8]) -> Result<String, JsError> {
    to_json(&api::parse_route_bytes(file, bytes).map_err(err)?)
}

#[cfg(feature = "diagnose-module")]
/// Parses a GPX track (`RouteOut` JSON, with its outline).
#[wasm_bindgen]
pub fn parse_gpx(file: &str, text: &str) -> Result<String, JsError> {
    to_json(&api::parse_route_file(file, text).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// Builds the nodes of a drawn route (`Profile` JSON → `RouteOut` JSON).
#[wasm_bindgen]
pub fn route_from_profile(profile: &str) -> Result<String, JsError> {
    let p: crate::profile::Profile = from_json("drawn route", profile)?;
    to_json(&api::route_from_profile(&p).map_err(err)?)
}

/// Puts the packed nodes (`distance_m, speed_mps, grade_pct, idle_s` per
/// node, `counts[i]` nodes for route `i`) into routes that crossed without
/// them.
#[cfg(not(feature = "diagnose-module"))]
fn unpack_nodes(routes: &mut [crate::Route], counts: &[u32], nodes: &[f64]) -> Result<(), JsError> {
    if counts.len() != routes.len() {
        return Err(JsError::new(&format!("evaluate: {} node counts for {} routes", counts.len(), routes.len())));
    }
    let total: usize = counts.iter().map(|&c| c as usize).sum();
    if total.checked_mul(4) != Some(nodes.len()) {
        return Err(JsError::new(&format!("evaluate: {} packed values for {total} nodes (expected 4 per node)", nodes.len())));
    }
    let mut at = 0;
    for (r, &c) in routes.iter_mut().zip(counts) {
        let c = c as usize;
        r.nodes = nodes[at..at + 4 * c]
            .chunks_exact(4)
            .map(|n| crate::route::Node { distance_m: n[0], speed_mps: n[1], grade_pct: n[2], idle_s: n[3] })
            .collect();
        at += 4 * c;
    }
    Ok(())
}

/// The result of `evaluate`: the response as JSON text, and every route's
/// plot series packed into one array (`Series::CHANNELS` in order, each
/// `series_points[i]` long, route after route).
#[cfg(not(feature = "diagnose-module"))]
#[wasm_bindgen]
pub struct Evaluation {
    json: String,
    series: Vec<f64>,
}

#[cfg(not(feature = "diagnose-module"))]
#[wasm_bindgen]
impl Evaluation {
    /// The response JSON, handed over (a second call returns "").
    pub fn json(&mut self) -> String {
        std::mem::take(&mut self.json)
    }
    /// The packed series, handed over (a second call returns an empty array).
    pub fn series(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.series)
    }
}

#[cfg(not(feature = "diagnose-module"))]
#[derive(Serialize)]
struct EvaluationJson<'a> {
    #[serde(flatten)]
    response: &'a api::EvaluateResponse,
    series_channels: [&'static str; 11],
    series_points: Vec<usize>,
}

#[cfg(not(feature = "diagnose-module"))]
/// Simulates every route and ranks them. `request` is an `EvaluateRequest`
/// as JSON whose routes have empty `nodes`; the nodes come packed in
/// `nodes` (4 values each, `counts[i]` for route `i`).
#[wasm_bindgen]
pub fn evaluate(request: &str, counts: &[u32], nodes: &[f64]) -> Result<Evaluation, JsError> {
    let mut req: api::EvaluateRequest = from_json("evaluate", request)?;
    unpack_nodes(&mut req.routes, counts, nodes)?;
    let mut res = api::evaluate(&req).map_err(err)?;
    let mut series = Vec::new();
    let mut series_points = Vec::with_capacity(res.results.len());
    for r in &mut res.results {
        series_points.push(r.series.len());
        r.series.pack_into(&mut series);
    }
    let json = to_json(&EvaluationJson { response: &res, series_channels: api::Series::CHANNELS, series_points })?;
    Ok(Evaluation { json, series })
}

#[cfg(not(feature = "diagnose-module"))]
/// Re-ranks summaries for a new weighting, without re-simulating.
#[wasm_bindgen]
pub fn rank(summaries: &str, weight: f64, objective: &str) -> Result<String, JsError> {
    let s: Vec<crate::rank::RankInput> = from_json("summaries", summaries)?;
    let o = crate::rank::Objective::parse(objective).map_err(err)?;
    to_json(&api::rank_inputs(&s, weight, o).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// A route as the project's route JSON text (for download).
#[wasm_bindgen]
pub fn route_to_json(route: &str) -> Result<String, JsError> {
    let r: crate::Route = from_json("route", route)?;
    Ok(crate::io::route_json::write(&r))
}

#[cfg(not(feature = "diagnose-module"))]
/// A route as node CSV text (for download).
#[wasm_bindgen]
pub fn route_to_csv(route: &str) -> Result<String, JsError> {
    let r: crate::Route = from_json("route", route)?;
    Ok(crate::io::route_csv::write(&r))
}

#[cfg(not(feature = "diagnose-module"))]
/// The route with every `k`-th node (plus ends and stops) kept, for share
/// links; nodes packed in and out as in `evaluate`.
#[wasm_bindgen]
pub fn simplify_route(nodes: &[f64], k: usize) -> Result<Vec<f64>, JsError> {
    let mut r = [crate::Route { name: String::new(), nodes: Vec::new() }];
    unpack_nodes(&mut r, &[(nodes.len() / 4) as u32], nodes)?;
    let [r] = r;
    Ok(r.decimated(k).nodes.iter().flat_map(|n| [n.distance_m, n.speed_mps, n.grade_pct, n.idle_s]).collect())
}

#[cfg(feature = "diagnose-module")]
/// Diagnoses a measured trip (or component table): `request` is a
/// `DiagnoseRequest` (vehicle, file names), the files' bytes cross as
/// `Uint8Array`s (UTF-8 or Latin-1 text).
#[wasm_bindgen]
pub fn diagnose(request: &str, measured: &[u8], calibrate: Option<Box<[u8]>>, validate: Option<Box<[u8]>>) -> Result<String, JsError> {
    let req: api::DiagnoseRequest = from_json("diagnose", request)?;
    to_json(&api::diagnose(&req, measured, calibrate.as_deref(), validate.as_deref()).map_err(err)?)
}

#[cfg(feature = "diagnose-module")]
/// The 1 Hz copies of a diagnosis request's trips without diagnosing them
/// (`api::compact_trips`): what the page keeps of a stopped diagnosis.
#[wasm_bindgen]
pub fn compact_trips(request: &str, measured: &[u8], calibrate: Option<Box<[u8]>>, validate: Option<Box<[u8]>>) -> Result<String, JsError> {
    let req: api::DiagnoseRequest = from_json("compact_trips", request)?;
    to_json(&api::compact_trips(&req, measured, calibrate.as_deref(), validate.as_deref()).map_err(err)?)
}

#[cfg(feature = "diagnose-module")]
/// A log (CSV bytes) and a GPX track (bytes) of the same trip, paired into
/// one measured-trip CSV text (see `api::pair_track`).
#[wasm_bindgen]
pub fn pair_track(log_name: &str, log: &[u8], track_name: &str, track: &[u8]) -> Result<String, JsError> {
    api::pair_track(log_name, log, track_name, track).map_err(err)
}

#[cfg(feature = "diagnose-module")]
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

#[cfg(feature = "diagnose-module")]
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

//! The WebAssembly boundary: the only module that knows about JavaScript.
//! Each export is one coarse call taking and returning plain JS objects
//! (serde-wasm-bindgen); errors become JS exceptions with the readable message
//! of `crate::Error`; a panic is recorded by the hook and can be read with
//! `last_panic()` after the trap, so the page can report it and re-create the
//! module.
//!
//! Two modules are built from this file: the route comparison's (default)
//! and, with the `diagnose-module` feature, the diagnosis view's, which the
//! page loads only when that view is opened (so the first page load stays
//! small).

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

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible()).map_err(|e| JsError::new(&e.to_string()))
}

fn from_js<T: serde::de::DeserializeOwned>(what: &str, v: JsValue) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(v).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

fn err(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

#[cfg(not(feature = "diagnose-module"))]
/// Every bundled vehicle: `[{id, name, powertrain, variants, spec}]`.
#[wasm_bindgen]
pub fn presets() -> Result<JsValue, JsError> {
    to_js(&api::preset_list().map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// One preset's spec, `id` or `id:variant`.
#[wasm_bindgen]
pub fn preset(id: &str) -> Result<JsValue, JsError> {
    to_js(&crate::presets::preset(id).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// Checks a vehicle spec; returns it normalised, or throws naming the field.
#[wasm_bindgen]
pub fn check_vehicle(spec: JsValue) -> Result<JsValue, JsError> {
    let s: crate::VehicleSpec = from_js("vehicle", spec)?;
    crate::Vehicle::from_spec(&s).map_err(err)?;
    to_js(&s)
}

#[cfg(not(feature = "diagnose-module"))]
/// Parses a vehicle JSON file's text.
#[wasm_bindgen]
pub fn parse_vehicle(file: &str, text: &str) -> Result<JsValue, JsError> {
    let s = crate::vehicle::parse_spec(file, text).map_err(err)?;
    crate::Vehicle::from_spec(&s).map_err(|e| JsError::new(&format!("{file}: {e}")))?;
    to_js(&s)
}

#[cfg(not(feature = "diagnose-module"))]
/// Parses an uploaded route file (CSV, GPX or route JSON).
#[wasm_bindgen]
pub fn parse_route(file: &str, text: &str) -> Result<JsValue, JsError> {
    to_js(&api::parse_route_file(file, text).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// Builds the nodes of a drawn route (`Profile`).
#[wasm_bindgen]
pub fn route_from_profile(profile: JsValue) -> Result<JsValue, JsError> {
    let p: crate::profile::Profile = from_js("drawn route", profile)?;
    to_js(&api::route_from_profile(&p).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// Simulates every route and ranks them (`EvaluateRequest` → `EvaluateResponse`).
#[wasm_bindgen]
pub fn evaluate(request: JsValue) -> Result<JsValue, JsError> {
    let req: api::EvaluateRequest = from_js("evaluate", request)?;
    to_js(&api::evaluate(&req).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// Re-ranks summaries for a new weighting, without re-simulating.
#[wasm_bindgen]
pub fn rank(summaries: JsValue, weight: f64, objective: &str) -> Result<JsValue, JsError> {
    let s: Vec<crate::sim::Summary> = from_js("summaries", summaries)?;
    let o = crate::rank::Objective::parse(objective).map_err(err)?;
    to_js(&api::rank_summaries(&s, weight, o).map_err(err)?)
}

#[cfg(not(feature = "diagnose-module"))]
/// A route as the project's route JSON text (for download).
#[wasm_bindgen]
pub fn route_to_json(route: JsValue) -> Result<String, JsError> {
    let r: crate::Route = from_js("route", route)?;
    Ok(crate::io::route_json::write(&r))
}

#[cfg(not(feature = "diagnose-module"))]
/// A route as node CSV text (for download).
#[wasm_bindgen]
pub fn route_to_csv(route: JsValue) -> Result<String, JsError> {
    let r: crate::Route = from_js("route", route)?;
    Ok(crate::io::route_csv::write(&r))
}

#[cfg(not(feature = "diagnose-module"))]
/// The route with every `k`-th node (plus ends and stops) kept, for share links.
#[wasm_bindgen]
pub fn simplify_route(route: JsValue, k: usize) -> Result<JsValue, JsError> {
    let r: crate::Route = from_js("route", route)?;
    to_js(&r.decimated(k))
}

#[cfg(feature = "diagnose-module")]
/// Diagnoses a measured trip (or component table): `request` is a
/// `DiagnoseRequest` (vehicle, file names), the files' bytes cross as
/// `Uint8Array`s (UTF-8 or Latin-1 text).
#[wasm_bindgen]
pub fn diagnose(request: JsValue, measured: &[u8], calibrate: Option<Box<[u8]>>, validate: Option<Box<[u8]>>) -> Result<JsValue, JsError> {
    let req: api::DiagnoseRequest = from_js("diagnose", request)?;
    to_js(&api::diagnose(&req, measured, calibrate.as_deref(), validate.as_deref()).map_err(err)?)
}

#[cfg(feature = "diagnose-module")]
/// A shared (compact) trip back as measured-trip CSV bytes, to diagnose.
#[wasm_bindgen]
pub fn compact_trip_csv(compact: JsValue) -> Result<String, JsError> {
    let c: api::CompactTrip = from_js("shared trip", compact)?;
    c.to_csv().map_err(err)
}

/// Panics on purpose. Not reachable from the page's UI: it lets the tests
/// check that a panic becomes a readable message (`last_panic`) and that a
/// fresh module instance works afterwards, as the page's restart does.
#[wasm_bindgen]
pub fn self_test_panic() {
    panic!("self-test panic (on purpose)");
}

//! The route comparison's WebAssembly module, loaded with the page: presets,
//! route files and drawn routes in, evaluated and ranked routes out. Each
//! export is one coarse call over `ecoroute-api`. Structured data crosses as
//! JSON text (`JSON.parse`/`JSON.stringify` in `web/model.js`); route nodes
//! go in and plot series come out as one `Float64Array` each. Errors become
//! JS exceptions with the readable message of the library's error; a panic
//! is recorded and can be read with `last_panic()` after the trap, so the
//! page can report it and re-create the module.

use serde::Serialize;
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

/// One preset file's text (the page fetches `presets/*.json`: data, not
/// code, so it is not compiled into the module) → `{id, name, powertrain,
/// variants, spec}`, checked.
#[wasm_bindgen]
pub fn preset_info(file: &str, text: &str) -> Result<String, JsError> {
    to_json(&api::preset_info(file, text).map_err(err)?)
}

/// A preset's named variant (a partial spec merged over it).
#[wasm_bindgen]
pub fn apply_variant(spec: &str, variant: &str) -> Result<String, JsError> {
    let s: ecoroute_model::VehicleSpec = from_json("vehicle", spec)?;
    to_json(&ecoroute_model::vehicle::apply_variant(&s, variant).map_err(err)?)
}

/// Checks a vehicle spec; returns it normalised, or throws naming the field.
#[wasm_bindgen]
pub fn check_vehicle(spec: &str) -> Result<String, JsError> {
    let s: ecoroute_model::VehicleSpec = from_json("vehicle", spec)?;
    ecoroute_model::Vehicle::from_spec(&s).map_err(err)?;
    to_json(&s)
}

/// `patch` merged over `base` (`vehicle::merge`: objects merge key by key,
/// `null` removes, anything else replaces): a preset with the page's overrides.
#[wasm_bindgen]
pub fn merge_vehicle(base: &str, patch: &str) -> Result<String, JsError> {
    let mut b: serde_json::Value = from_json("vehicle", base)?;
    ecoroute_model::vehicle::merge(&mut b, &from_json("overrides", patch)?);
    to_json(&b)
}

/// The overrides that take `base` to `cur` (`vehicle::patch`, the inverse
/// of `merge_vehicle`): what a share link carries of an edited preset.
#[wasm_bindgen]
pub fn vehicle_patch(base: &str, cur: &str) -> Result<String, JsError> {
    let (b, c): (serde_json::Value, serde_json::Value) = (from_json("vehicle", base)?, from_json("vehicle", cur)?);
    to_json(&ecoroute_model::vehicle::patch(&b, &c))
}

/// A spec as the page runs it in the model form `form` ("thesis" or
/// "default"; `VehicleSpec::with_form`: the sub-models it sets apart stay).
#[wasm_bindgen]
pub fn spec_in_form(spec: &str, form: &str) -> Result<String, JsError> {
    let s: ecoroute_model::VehicleSpec = from_json("vehicle", spec)?;
    let f = ecoroute_model::form::Form::parse(form).ok_or_else(|| JsError::new(&format!("model form: `{form}` is not a form; expected `thesis` or `default`")))?;
    to_json(&s.with_form(f))
}

/// Parses a vehicle JSON file's text.
#[wasm_bindgen]
pub fn parse_vehicle(file: &str, text: &str) -> Result<String, JsError> {
    let s = ecoroute_model::vehicle::parse_spec(file, text).map_err(err)?;
    ecoroute_model::Vehicle::from_spec(&s).map_err(|e| JsError::new(&format!("{file}: {e}")))?;
    to_json(&s)
}

/// The format of a route file: "gpx" (read by the on-demand module's
/// `parse_gpx`) or "text" (CSV or route JSON, `parse_route`).
#[wasm_bindgen]
pub fn route_format(file: &str, text: &str) -> String {
    if api::looks_like_gpx(file, text) { "gpx" } else { "text" }.into()
}

/// Parses an uploaded route CSV or route JSON file (`RouteOut` JSON).
#[wasm_bindgen]
pub fn parse_route(file: &str, text: &str) -> Result<String, JsError> {
    if api::looks_like_gpx(file, text) {
        return Err(JsError::new(&format!("{file}: a GPX track is read by parse_gpx (the on-demand module)")));
    }
    to_json(&api::parse_route_text(file, text).map_err(err)?)
}

/// Builds the nodes of a drawn route (`Profile` JSON → `RouteOut` JSON).
#[wasm_bindgen]
pub fn route_from_profile(profile: &str) -> Result<String, JsError> {
    let p: ecoroute_model::profile::Profile = from_json("drawn route", profile)?;
    to_json(&api::route_from_profile(&p).map_err(err)?)
}

/// Puts the packed nodes (`distance_m, speed_mps, grade_pct, idle_s` per
/// node, `counts[i]` nodes for route `i`) into routes that crossed without
/// them.
fn unpack_nodes(routes: &mut [ecoroute_model::Route], counts: &[u32], nodes: &[f64]) -> Result<(), JsError> {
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
            .map(|n| ecoroute_model::route::Node { distance_m: n[0], speed_mps: n[1], grade_pct: n[2], idle_s: n[3] })
            .collect();
        at += 4 * c;
    }
    Ok(())
}

/// The result of `evaluate`: the response as JSON text, and every route's
/// plot series packed into one array (`Series::CHANNELS` in order, each
/// `series_points[i]` long, route after route).
#[wasm_bindgen]
pub struct Evaluation {
    json: String,
    series: Vec<f64>,
}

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

#[derive(Serialize)]
struct EvaluationJson<'a> {
    #[serde(flatten)]
    response: &'a api::EvaluateResponse,
    series_channels: [&'static str; 11],
    series_points: Vec<usize>,
}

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

/// The best route of a ranking (`rank`'s or `evaluate`'s, best first)
/// against the runner-up (`rank::Versus` JSON), or `null` for one route.
#[wasm_bindgen]
pub fn versus(ranking: &str) -> Result<String, JsError> {
    let r: Vec<ecoroute_model::rank::Ranked> = from_json("ranking", ranking)?;
    to_json(&ecoroute_model::rank::versus(&r))
}

/// Re-ranks summaries for a new weighting, without re-simulating.
#[wasm_bindgen]
pub fn rank(summaries: &str, weight: f64, objective: &str) -> Result<String, JsError> {
    let s: Vec<ecoroute_model::rank::RankInput> = from_json("summaries", summaries)?;
    let o = ecoroute_model::rank::Objective::parse(objective).map_err(err)?;
    to_json(&api::rank_inputs(&s, weight, o).map_err(err)?)
}

/// A route as the project's route JSON text (for download).
#[wasm_bindgen]
pub fn route_to_json(route: &str) -> Result<String, JsError> {
    let r: ecoroute_model::Route = from_json("route", route)?;
    Ok(ecoroute_io::route_json::write(&r))
}

/// A route as node CSV text (for download).
#[wasm_bindgen]
pub fn route_to_csv(route: &str) -> Result<String, JsError> {
    let r: ecoroute_model::Route = from_json("route", route)?;
    Ok(ecoroute_io::route_csv::write(&r))
}

/// The route with every `k`-th node (plus ends and stops) kept, for share
/// links; nodes packed in and out as in `evaluate`.
#[wasm_bindgen]
pub fn simplify_route(nodes: &[f64], k: usize) -> Result<Vec<f64>, JsError> {
    let mut r = [ecoroute_model::Route { name: String::new(), nodes: Vec::new() }];
    unpack_nodes(&mut r, &[(nodes.len() / 4) as u32], nodes)?;
    let [r] = r;
    Ok(r.decimated(k).nodes.iter().flat_map(|n| [n.distance_m, n.speed_mps, n.grade_pct, n.idle_s]).collect())
}

/// Panics on purpose. Not reachable from the page's UI: it lets the tests
/// check that a panic becomes a readable message (`last_panic`) and that a
/// fresh module instance works afterwards, as the page's restart does.
#[wasm_bindgen]
pub fn self_test_panic() {
    panic!("self-test panic (on purpose)");
}


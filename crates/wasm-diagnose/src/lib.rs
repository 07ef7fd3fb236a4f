//! The diagnosis view's WebAssembly module, which the page loads only when
//! that view (or GPX import) first needs it, so the first load stays small:
//! measured trips and tracks in, diagnoses out. Each export is one coarse call
//! over `ecoroute-api`, with the boundary rules of `ecoroute-wasm-route`.

use wasm_bindgen::prelude::*;

use ecoroute_api as api;
use ecoroute_routing::cost::Costs;
use ecoroute_routing::plan::{plan, Found, Request, MAX_LABELS};
use ecoroute_spec::network::Network;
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

/// The request of `route_plan`: a vehicle spec (as the page runs it), two
/// vertices of the network, the weight slider, the objective, the model form
/// ("default" or "thesis", applied to the spec) and whether to add the
/// Pareto set.
#[derive(serde::Deserialize)]
struct PlanRequest {
    vehicle: ecoroute_model::VehicleSpec,
    from: usize,
    to: usize,
    #[serde(default = "half")]
    weight: f64,
    #[serde(default)]
    objective: ecoroute_model::rank::Objective,
    #[serde(default)]
    form: Option<String>,
    #[serde(default)]
    pareto: bool,
}

fn half() -> f64 {
    0.5
}

/// The network last read and the piece costs of the vehicle last asked on
/// it: the map asks many routes of one network for one car, and reading the
/// network and simulating every piece is most of a query's time otherwise.
/// Kept while the same text (compared whole) and the same vehicle come.
struct Loaded {
    text: String,
    net: Network,
    /// The vehicle (its spec in the form run, as JSON) and its costs.
    costs: Option<(String, Costs)>,
}

thread_local! {
    static LOADED: std::cell::RefCell<Option<Loaded>> = const { std::cell::RefCell::new(None) };
}

/// Runs `f` on the network of `text`, read once for as long as the same text comes.
fn with_network<R>(text: &str, f: impl FnOnce(&mut Loaded) -> Result<R, JsError>) -> Result<R, JsError> {
    LOADED.with(|cell| {
        let mut slot = cell.borrow_mut();
        if !matches!(slot.as_ref(), Some(l) if l.text == text) {
            *slot = None;
            let net = ecoroute_io::network::parse("network", text).map_err(err)?;
            *slot = Some(Loaded { text: text.to_string(), net, costs: None });
        }
        match slot.as_mut() {
            Some(l) => f(l),
            None => Err(JsError::new("network: not loaded")),
        }
    })
}

/// A found path's drawing: each edge's geometry between its vertices, [lon, lat].
fn path_coordinates(net: &Network, f: &Found) -> Vec<[f64; 2]> {
    let v0 = &net.vertices[f.vertices[0]];
    let mut out = vec![[v0.lon_deg, v0.lat_deg]];
    for e in &f.edges {
        let e = &net.edges[*e];
        out.extend(e.geometry.iter().copied());
        out.push([net.vertices[e.to].lon_deg, net.vertices[e.to].lat_deg]);
    }
    out
}

fn found_json(net: &Network, name: String, f: &Found) -> serde_json::Value {
    let s = &f.result.summary;
    let route = ecoroute_routing::cost::route_of(net, &f.edges, &name).expect("a found path is a route");
    serde_json::json!({
        "name": name,
        "kind": f.kind,
        "nodes": route.nodes,
        "vertices": f.vertices,
        "edges": f.edges,
        "coordinates": path_coordinates(net, f),
        "time_s": s.time_s,
        "distance_m": s.distance_m,
        "energy_kj": s.energy_kj,
        "estimate_kj": f.estimate[1],
        "estimate_time_s": f.estimate[0],
        "delta_pct": f.energy_delta_pct(),
    })
}

/// Eco-routing on a road network (`ecoroute_routing::plan`, docs/routing.md):
/// `network` is the text of a network file (routes/networks/denver.json),
/// `request` a `PlanRequest`. The answer's `routes` are the fastest, the
/// least of the objective and the weighted route (then the Pareto set when
/// asked), each with its nodes (a route as the comparison takes it), its
/// vertices and drawing coordinates, its simulated time, distance and
/// energy, the search's estimate and their difference Δ %.
#[wasm_bindgen]
pub fn route_plan(network: &str, request: &str) -> Result<String, JsError> {
    let r: PlanRequest = from_json("route_plan", request)?;
    let spec = match r.form.as_deref() {
        None => r.vehicle,
        Some(form) => {
            let f = ecoroute_model::form::Form::parse(form).ok_or_else(|| JsError::new(&format!("model form: `{form}` is not a form; expected `thesis` or `default`")))?;
            r.vehicle.with_form(f)
        }
    };
    let v = ecoroute_model::Vehicle::from_spec(&spec).map_err(err)?;
    let key = serde_json::to_string(&spec).map_err(|e| JsError::new(&e.to_string()))?;
    with_network(network, |l| {
        let Loaded { net, costs, .. } = l;
        if !matches!(costs.as_ref(), Some((k, _)) if *k == key) {
            *costs = None;
            *costs = Some((key, Costs::new(net, &v).map_err(err)?));
        }
        let Some((_, costs)) = costs.as_ref() else { return Err(JsError::new("route_plan: no costs")) };
        let req = Request { origin: r.from, destination: r.to, weight: r.weight, objective: r.objective, pareto: r.pareto, max_labels: MAX_LABELS };
        let p = plan(net, costs, &v, &req).map_err(err)?;
        let mut routes = vec![found_json(net, "Fastest".into(), &p.fastest), found_json(net, "Least energy".into(), &p.least), found_json(net, format!("Best at {:.2}", r.weight), &p.weighted)];
        routes.extend(p.pareto.iter().enumerate().map(|(i, f)| found_json(net, format!("Pareto {}", i + 1), f)));
        Ok((net.name.clone(), net.attribution.clone(), routes))
    })
    .and_then(|(name, attribution, routes)| {
        let objective = serde_json::to_value(r.objective).unwrap_or_default();
        to_json(&serde_json::json!({
            "network": name,
            "attribution": attribution,
            "from": r.from,
            "to": r.to,
            "weight": r.weight,
            "objective": objective,
            "routes": routes,
        }))
    })
}

/// The drawing of a network: its vertices [lon, lat], its edges as
/// `{a, b, line}`, the polyline [[lon, lat], …] from vertex a to vertex b
/// through the edge's geometry (the two directions of a road once), the
/// number of directed edges, its name and the attribution to show wherever
/// it is drawn.
#[wasm_bindgen]
pub fn network_outline(network: &str) -> Result<String, JsError> {
    with_network(network, |l| outline(&l.net))
}

fn outline(net: &Network) -> Result<String, JsError> {
    let mut seen = std::collections::HashSet::new();
    let mut edges = Vec::new();
    for e in &net.edges {
        let key = (e.from.min(e.to), e.from.max(e.to), e.geometry.len());
        if !seen.insert(key) {
            continue;
        }
        let (a, b) = (&net.vertices[e.from], &net.vertices[e.to]);
        let mut line = vec![[a.lon_deg, a.lat_deg]];
        line.extend(e.geometry.iter().copied());
        line.push([b.lon_deg, b.lat_deg]);
        edges.push(serde_json::json!({ "a": e.from, "b": e.to, "line": line }));
    }
    let vertices: Vec<[f64; 2]> = net.vertices.iter().map(|v| [v.lon_deg, v.lat_deg]).collect();
    to_json(&serde_json::json!({ "name": net.name, "attribution": net.attribution, "vertices": vertices, "edges": edges, "directed_edges": net.edges.len() }))
}

/// An uploaded RouteE Compass dataset (`files`: a JSON array of
/// `{name, text}`, the files decompressed by the page) as the text of a
/// compact network file (`ecoroute_io::network::write`), which
/// `network_outline` and `route_plan` then take like the bundled one.
#[wasm_bindgen]
pub fn compass_network(name: &str, files: &str) -> Result<String, JsError> {
    #[derive(serde::Deserialize)]
    struct File {
        name: String,
        text: String,
    }
    let files: Vec<File> = from_json("uploaded files", files)?;
    let pairs: Vec<(&str, &str)> = files.iter().map(|f| (f.name.as_str(), f.text.as_str())).collect();
    let net = ecoroute_io::network::parse_compass_named(name, &pairs).map_err(err)?;
    Ok(ecoroute_io::network::write(&net))
}

/// A place named in the page's list.
#[derive(serde::Deserialize)]
struct Place {
    name: String,
    lon: f64,
    lat: f64,
}

/// The request of `snap_point`: the text typed for an end (a place's name
/// or `LON, LAT`), the named places, and which end it is (for messages).
#[derive(serde::Deserialize)]
struct SnapRequest {
    text: String,
    #[serde(default)]
    places: Vec<Place>,
    end: String,
}

/// An end of a route typed as text: a named place of the list (by its
/// name, any case) or `LON, LAT`, snapped to the network's nearest vertex
/// (`ecoroute_routing::points`, refused when the nearest road is beyond the
/// limit). Answers `{vertex, lon, lat, vertex_m, road_m, place}`.
#[wasm_bindgen]
pub fn snap_point(network: &str, request: &str) -> Result<String, JsError> {
    use ecoroute_routing::points::{parse_lon_lat, snap, MAX_SNAP_M};
    let r: SnapRequest = from_json("snap_point", request)?;
    let text = r.text.trim();
    let fail = |m: String| JsError::new(&format!("{}: {m}", r.end));
    let place = r.places.iter().find(|p| p.name.eq_ignore_ascii_case(text));
    let (lon, lat) = match (place, parse_lon_lat(text)) {
        (Some(p), _) => (p.lon, p.lat),
        (None, Some(Ok(p))) => p,
        (None, Some(Err(m))) => return Err(fail(m)),
        (None, None) => return Err(fail(format!("expected a place of the list or LON, LAT in degrees (e.g. -104.99, 39.75), got `{text}`"))),
    };
    with_network(network, |l| {
        let s = snap(&l.net, lon, lat, MAX_SNAP_M).map_err(fail)?;
        let v = &l.net.vertices[s.vertex];
        to_json(&serde_json::json!({ "vertex": s.vertex, "lon": v.lon_deg, "lat": v.lat_deg, "vertex_m": s.vertex_m, "road_m": s.road_m, "place": place.map(|p| p.name.clone()) }))
    })
}

/// Panics on purpose. Not reachable from the page's UI: it lets the tests
/// check that a panic becomes a readable message (`last_panic`) and that a
/// fresh module instance works afterwards, as the page's restart does.
#[wasm_bindgen]
pub fn self_test_panic() {
    panic!("self-test panic (on purpose)");
}


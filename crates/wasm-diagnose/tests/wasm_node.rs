//! The diagnosis module's boundary in Node (wasm-bindgen-test): measured
//! trips and tracks cross as bytes, diagnoses come back as JSON text, and
//! errors arrive as exceptions with readable messages.
#![cfg(target_arch = "wasm32")]

use ecoroute_wasm_diagnose as wasm;
use serde_json::Value;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

const I3: &str = include_str!("../../../presets/i3-2014.json");
const TYRES: &str = include_str!("../../../tests/e2e/fixtures/i3-bypass1-tyres-1.3.csv");
const HILL: &str = include_str!("../../../tests/fixtures/hill_loop.gpx");

fn message(e: wasm_bindgen::JsError) -> String {
    let v: JsValue = e.into();
    js_sys::Error::from(v).message().into()
}

fn request(file: &str) -> String {
    let spec: Value = serde_json::from_str(I3).unwrap();
    serde_json::json!({ "vehicle": spec, "measured_file": file }).to_string()
}

#[wasm_bindgen_test]
fn a_trip_is_diagnosed_and_comes_back_as_json() {
    let out: Value = serde_json::from_str(&wasm::diagnose(&request("tyres.csv"), TYRES.as_bytes(), None, None).unwrap()).unwrap();
    let d = &out["diagnosis"];
    assert!(d["measured_kj"].as_f64().unwrap() > 1000.0, "{d}");
    assert!(d["verdict"].is_string(), "{d}");
    // The trip as a link carries it reads back as a measured trip.
    let csv = wasm::compact_trip_csv(&out["compact"].to_string()).unwrap();
    assert!(csv.lines().count() > 100);
}

#[wasm_bindgen_test]
fn a_gpx_track_becomes_a_route() {
    let r: Value = serde_json::from_str(&wasm::parse_gpx("hill_loop.gpx", HILL).unwrap()).unwrap();
    assert!(r["nodes"].as_array().unwrap().len() > 10, "{r}");
}

#[wasm_bindgen_test]
fn bad_input_is_an_exception_with_a_message() {
    let e = message(wasm::diagnose(&request("bad.csv"), b"time_s,speed_kmh\n0,abc\n", None, None).unwrap_err());
    assert!(e.contains("bad.csv"), "{e}");
    let e = message(wasm::join_trips("[\"a.csv\"]", &[3, 4], b"abc").unwrap_err());
    assert!(e.contains("do not agree"), "{e}");
    let e = message(wasm::diagnose("{", b"", None, None).unwrap_err());
    assert!(e.starts_with("diagnose:"), "{e}");
}

const DENVER: &str = include_str!("../../../routes/networks/denver.json");
const BEV: &str = include_str!("../../../presets/camaro-bev.json");

#[wasm_bindgen_test]
fn a_plan_on_the_network_comes_back_with_routes_to_compare() {
    let spec: Value = serde_json::from_str(BEV).unwrap();
    let req = serde_json::json!({ "vehicle": spec, "from": 10, "to": 400, "weight": 0.5, "objective": "energy", "form": "default" }).to_string();
    let out: Value = serde_json::from_str(&wasm::route_plan(DENVER, &req).unwrap()).unwrap();
    let routes = out["routes"].as_array().unwrap();
    assert_eq!(routes.len(), 3, "{out}");
    assert_eq!(routes[0]["name"], "Fastest");
    assert_eq!(routes[2]["name"], "Best at 0.50");
    for r in routes {
        assert!(r["nodes"].as_array().unwrap().len() > 2, "{r}");
        assert!(r["coordinates"].as_array().unwrap().len() >= 2, "{r}");
        assert!(r["energy_kj"].as_f64().unwrap().is_finite() && r["delta_pct"].as_f64().unwrap().abs() < 1.0, "{r}");
    }
    assert!(routes[0]["time_s"].as_f64().unwrap() <= routes[1]["time_s"].as_f64().unwrap() + 1e-6);
    assert!(out["attribution"].as_str().unwrap().contains("OpenStreetMap contributors"));
    let o: Value = serde_json::from_str(&wasm::network_outline(DENVER).unwrap()).unwrap();
    assert_eq!(o["vertices"].as_array().unwrap().len(), 482);
    assert!(o["edges"].as_array().unwrap().len() > 400);
    let e = message(wasm::route_plan(DENVER, &serde_json::json!({ "vehicle": serde_json::from_str::<Value>(BEV).unwrap(), "from": 3, "to": 3 }).to_string()).unwrap_err());
    assert!(e.contains("same vertex"), "{e}");
}

const CONV: &str = include_str!("../../../presets/camaro-conv.json");

#[wasm_bindgen_test]
fn the_kept_network_and_costs_follow_the_vehicle_and_the_network() {
    // The module keeps the last network and piece costs: a plan after another
    // car's, or after another network's, must be the one a fresh module gives.
    let req = |spec: &str| serde_json::json!({ "vehicle": serde_json::from_str::<Value>(spec).unwrap(), "from": 10, "to": 400, "form": "default" }).to_string();
    let energy = |out: String| serde_json::from_str::<Value>(&out).unwrap()["routes"][1]["energy_kj"].as_f64().unwrap();
    let bev = energy(wasm::route_plan(DENVER, &req(BEV)).unwrap());
    let conv = energy(wasm::route_plan(DENVER, &req(CONV)).unwrap());
    assert!(conv > 2.0 * bev, "petrol {conv} kJ, BEV {bev} kJ");
    let tiny = r#"{"format":"ecoroute-network/1","name":"tiny","classes":["primary"],"vertices":[[0,0,0],[0.001,0,0]],"edges":[[0,1,85,36,0,0,90,90,[]]]}"#;
    let e = message(wasm::route_plan(tiny, &req(BEV)).unwrap_err());
    assert!(e.contains("vertex 10 is not in the network"), "{e}");
    assert_eq!(energy(wasm::route_plan(DENVER, &req(BEV)).unwrap()), bev);
}

#[wasm_bindgen_test]
fn typed_ends_and_uploaded_datasets_come_back_or_say_why() {
    let places = serde_json::json!([{ "name": "Coors Field", "lon": -104.994308, "lat": 39.754306 }]);
    let snap = |text: &str| wasm::snap_point(DENVER, &serde_json::json!({ "text": text, "places": places, "end": "To" }).to_string());
    let s: Value = serde_json::from_str(&snap("coors field").unwrap()).unwrap();
    assert_eq!(s["place"], "Coors Field");
    assert!(s["vertex_m"].as_f64().unwrap() < 30.0, "{s}");
    let p: Value = serde_json::from_str(&snap("-104.9848634, 39.7400593").unwrap()).unwrap();
    assert_eq!(p["vertex"], 0);
    let e = message(snap("-105.1, 39.75").unwrap_err());
    assert!(e.starts_with("To: the point -105.1, 39.75 is 8431 m from the nearest road of downtown-denver"), "{e}");
    let e = message(snap("Mile High").unwrap_err());
    assert!(e.contains("got `Mile High`"), "{e}");
    let files = serde_json::json!([
        { "name": "vertices-compass.csv", "text": "vertex_id,x,y\n0,-104.98,39.74\n1,-104.97,39.74\n" },
        { "name": "edges-compass.csv", "text": "edge_id,src_vertex_id,dst_vertex_id,distance\n0,0,1,855.0\n1,1,0,855.0\n" },
        { "name": "edges-grade-enumerated.txt", "text": "0.01\n-0.01\n" },
        { "name": "edges-posted-speed-enumerated.txt", "text": "48.3\n40.2\n" },
    ]);
    let text = wasm::compass_network("two", &files.to_string()).unwrap();
    let o: Value = serde_json::from_str(&wasm::network_outline(&text).unwrap()).unwrap();
    assert_eq!((o["name"].as_str(), o["directed_edges"].as_u64()), (Some("two"), Some(2)));
    let mut broken = files.clone();
    broken[2]["text"] = "0.01\nsteep\n".into();
    let e = message(wasm::compass_network("two", &broken.to_string()).unwrap_err());
    assert_eq!(e, "edges-grade-enumerated.txt: line 2: grade: expected a number, got `steep`");
}

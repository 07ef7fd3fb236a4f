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

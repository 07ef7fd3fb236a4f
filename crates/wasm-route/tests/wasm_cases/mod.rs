//! The wasm-boundary checks, run in Node (`crates/wasm-route/tests/wasm_node.rs`) and in
//! headless Chromium (`crates/wasm-route/tests/wasm_browser.rs`): JSON text and packed
//! Float64Arrays cross, results parse back, errors are exceptions with
//! readable messages.

use ecoroute_wasm_route as wasm;
use serde_json::Value;
use wasm_bindgen::JsValue;

fn message(e: wasm_bindgen::JsError) -> String {
    let v: JsValue = e.into();
    js_sys::Error::from(v).message().into()
}

const UDDS_HEAD: &str = "time_s,speed_mps\n0,0\n1,2\n2,5\n3,8\n4,8\n5,4\n6,0\n7,0\n";
const LEAF: &str = include_str!("../../../../presets/leaf-2013.json");

fn json(s: &str) -> Value {
    serde_json::from_str(s).unwrap()
}

pub fn presets_cross_as_json() {
    let p = json(&wasm::preset_info("presets/leaf-2013.json", LEAF).unwrap());
    assert_eq!(p["id"], "leaf-2013");
    assert!(p["spec"]["glider"].is_object());
    let variant = p["variants"][0].as_str().unwrap().to_string();
    let v = json(&wasm::apply_variant(&p["spec"].to_string(), &variant).unwrap());
    assert_eq!(v["id"], format!("leaf-2013:{variant}"));
}

pub fn evaluate_and_rerank() {
    let spec = json(&wasm::preset_info("presets/leaf-2013.json", LEAF).unwrap())["spec"].clone();
    let route = json(&wasm::parse_route("c.csv", UDDS_HEAD).unwrap());
    let nodes = route["nodes"].as_array().unwrap();
    let packed: Vec<f64> = nodes.iter().flat_map(|n| ["distance_m", "speed_mps", "grade_pct", "idle_s"].map(|k| n[k].as_f64().unwrap())).collect();
    let req = serde_json::json!({ "vehicle": spec, "routes": [{ "name": route["name"], "nodes": [] }], "weight": 0.5 });
    let mut out = wasm::evaluate(&req.to_string(), &[nodes.len() as u32], &packed).unwrap();
    let res = json(&out.json());
    let summary = &res["results"][0]["summary"];
    assert!(summary["grid_kj"].as_f64().unwrap() > 0.0);
    let points = res["series_points"][0].as_u64().unwrap() as usize;
    assert_eq!(out.series().len(), 11 * points);
    assert_eq!(res["series_channels"][0], "distance_m");
    let ranked = json(&wasm::rank(&Value::Array(vec![summary.clone()]).to_string(), 1.0, "ghg").unwrap());
    assert_eq!(ranked.as_array().unwrap().len(), 1);
    // Packed nodes out of step with the counts are refused by name.
    let e = wasm::evaluate(&req.to_string(), &[nodes.len() as u32 + 1], &packed).err().unwrap();
    assert!(message(e).starts_with("evaluate:"));
}

pub fn errors_are_exceptions_with_messages() {
    let e = wasm::parse_route("bad.csv", "distance_m,speed_mps\n0,0\n10,x\n").unwrap_err();
    let m = message(e);
    assert!(m.contains("bad.csv: line 3"), "{m}");
    let e = wasm::apply_variant("{}", "x").unwrap_err();
    assert!(message(e).starts_with("vehicle:"));
    let e = wasm::rank("\"not a list\"", 0.5, "energy").unwrap_err();
    assert!(message(e).starts_with("summaries:"));
    let e = wasm::parse_route("t.gpx", "<gpx></gpx>").unwrap_err();
    assert!(message(e).contains("parse_gpx"));
    assert!(wasm::last_panic().is_none());
}

/// The vehicle form's overrides: an edited preset goes to a patch and back,
/// and a spec runs in a form with the sub-models it sets apart kept.
pub fn overrides_and_forms() {
    let spec = json(&wasm::preset_info("presets/leaf-2013.json", LEAF).unwrap())["spec"].clone();
    let mut cur = spec.clone();
    cur["glider"]["mass_kg"] = serde_json::json!(1600.0);
    cur["driveline"].as_object_mut().unwrap().remove("n_per_v_rpm_per_mph").unwrap();
    let patch = json(&wasm::vehicle_patch(&spec.to_string(), &cur.to_string()).unwrap());
    assert_eq!(patch["glider"], serde_json::json!({ "mass_kg": 1600.0 }));
    assert_eq!(patch["driveline"], serde_json::json!({ "n_per_v_rpm_per_mph": null }));
    assert_eq!(json(&wasm::merge_vehicle(&spec.to_string(), &patch.to_string()).unwrap()), cur);
    let mut imported = spec.clone();
    imported["model"] = serde_json::json!({ "motor": "thesis" });
    let thesis = json(&wasm::spec_in_form(&imported.to_string(), "thesis").unwrap());
    assert_eq!(thesis["model"], serde_json::json!({ "form": "thesis", "motor": "thesis" }));
    let default = json(&wasm::spec_in_form(&thesis.to_string(), "default").unwrap());
    assert_eq!(default["model"], serde_json::json!({ "motor": "thesis" }));
    assert!(json(&wasm::spec_in_form(&spec.to_string(), "default").unwrap()).get("model").is_none());
    let e = wasm::spec_in_form(&spec.to_string(), "fast").unwrap_err();
    assert!(message(e).contains("expected `thesis` or `default`"));
}

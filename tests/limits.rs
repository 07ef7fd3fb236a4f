//! Every size limit is a clear error naming the input and the limit (never
//! an allocation failure, a hang or a silent cut).

use ecoroute::io::{measured, route_csv};
use ecoroute::route::MAX_NODES;
use ecoroute::{Node, Route};

#[test]
fn a_route_file_over_the_size_limit_is_refused_by_name() {
    let text = "x".repeat(route_csv::MAX_FILE_BYTES + 1);
    let e = route_csv::parse("big.csv", &text).unwrap_err().to_string();
    assert!(e.contains("big.csv") && e.contains(&route_csv::MAX_FILE_BYTES.to_string()), "{e}");
}

#[test]
fn a_route_over_the_node_limit_is_refused() {
    let nodes: Vec<Node> = (0..=MAX_NODES).map(|k| Node { distance_m: k as f64, speed_mps: 10.0, grade_pct: 0.0, idle_s: 0.0 }).collect();
    let e = Route::new("long", nodes).unwrap_err().to_string();
    assert!(e.contains("long") && e.contains("limit") && e.contains(&MAX_NODES.to_string()), "{e}");
}

#[test]
fn an_evaluation_of_more_than_50_routes_is_refused() {
    let r = route_csv::parse("r.csv", "distance_m,speed_mps,grade_pct,idle_s\n0,0,0,0\n100,10,0,0\n200,0,0,0\n").unwrap();
    let req: ecoroute::api::EvaluateRequest = serde_json::from_value(serde_json::json!({
        "vehicle": ecoroute::presets::preset("camaro-bev").unwrap(),
        "routes": vec![r; ecoroute::api::MAX_ROUTES + 1],
        "weight": 0.5,
    }))
    .unwrap();
    let e = ecoroute::api::evaluate(&req).err().unwrap().to_string();
    assert!(e.contains("routes") && e.contains(&format!("at most {}", ecoroute::api::MAX_ROUTES)), "{e}");
}

#[test]
fn a_measured_trip_over_the_size_limit_is_refused_by_name() {
    let bytes = vec![b'1'; measured::MAX_FILE_BYTES + 1];
    let e = measured::parse_bytes("huge.csv", &bytes).unwrap_err().to_string();
    assert!(e.contains("huge.csv") && e.contains("limit"), "{e}");
}

#[test]
fn extreme_vehicle_values_name_the_field_and_the_range() {
    for (path, value) in [("mass_kg", 1e9), ("epa_c_lbf_per_mph2", 1e6), ("etw_lb", -5.0)] {
        let mut spec = serde_json::to_value(ecoroute::presets::preset("camaro-conv").unwrap()).unwrap();
        spec["glider"][path] = serde_json::json!(value);
        let spec: ecoroute::VehicleSpec = serde_json::from_value(spec).unwrap();
        let e = ecoroute::Vehicle::from_spec(&spec).unwrap_err().to_string();
        assert!(e.contains(&format!("glider.{path}")) && e.contains("expected a value from"), "{path}: {e}");
    }
}

//! `ecoroute route` run as a user would: the three routes with their
//! simulation and the search's estimate, the Pareto set, the Compass
//! import, and clear messages with exit 2 for usage and 1 for bad input.

use std::process::Command;

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn ecoroute(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ecoroute")).args(args).current_dir(root()).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

const NET: &str = "routes/networks/denver.json";

#[test]
fn json_has_three_simulated_routes_with_their_estimates() {
    let (code, out, err) = ecoroute(&["route", "--network", NET, "--from", "-104.9848,39.7400", "--to", "250", "--vehicle", "camaro-bev", "--weight", "0.7", "--pareto", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["from"]["vertex"], 0);
    assert!(v["from"]["snapped_m"].as_f64().unwrap() < 20.0);
    // The road is never farther than the vertex the point snaps to.
    assert!(v["from"]["road_m"].as_f64().unwrap() <= v["from"]["snapped_m"].as_f64().unwrap() + 1e-9);
    assert!(v["attribution"].as_str().unwrap().contains("OpenStreetMap contributors"));
    for k in ["fastest", "least", "weighted"] {
        let r = &v[k];
        let sim = r["simulation"]["energy_kj"].as_f64().unwrap();
        let est = r["estimate"]["energy_kj"].as_f64().unwrap();
        assert!((sim - est).abs() <= 0.03 * sim.abs(), "{k}: {sim} vs {est}");
        assert!(r["energy_delta_pct"].is_number() && r["simulation"]["balance"].as_array().unwrap().len() > 5, "{k}");
        assert_eq!(r["vertices"][0], 0);
        assert_eq!(r["vertices"].as_array().unwrap().last().unwrap(), 250);
        assert!(r["coordinates"].as_array().unwrap().len() >= r["vertices"].as_array().unwrap().len());
    }
    let t = |k: &str| v[k]["simulation"]["time_s"].as_f64().unwrap();
    let e = |k: &str| v[k]["estimate"]["energy_kj"].as_f64().unwrap();
    assert!(t("fastest") <= t("weighted") + 1e-9 && t("weighted") <= t("least") + 1e-9);
    assert!(e("least") <= e("weighted") + 1e-9 && e("weighted") <= e("fastest") + 1e-9);
    let pareto = v["pareto"].as_array().unwrap();
    assert!(!pareto.is_empty());
    // The list: each route labelled, with the same figures.
    let routes = v["routes"].as_array().unwrap();
    let labels: Vec<&str> = routes.iter().map(|r| r["label"].as_str().unwrap()).collect();
    assert_eq!(&labels[..3], ["fastest", "least_energy", "weighted"]);
    assert_eq!(routes.len(), 3 + pareto.len());
    assert!(labels[3..].iter().all(|l| *l == "pareto"));
    for (r, k) in routes.iter().zip(["fastest", "least", "weighted"]) {
        assert_eq!(r["energy_kj"], v[k]["simulation"]["energy_kj"], "{k}");
        assert_eq!(r["time_s"], v[k]["simulation"]["time_s"], "{k}");
        assert_eq!(r["edges"], v[k]["edges"], "{k}");
        assert!(r["search_energy_kj"].is_number() && r["distance_m"].is_number() && r["coordinates"].is_array(), "{k}");
    }
    assert!(v["query_ms"].as_f64().unwrap() > 0.0);
}

#[test]
fn text_shows_each_route_its_estimate_and_breakdown() {
    let (code, out, err) = ecoroute(&["route", "--network", NET, "--from", "10", "--to", "400", "--vehicle", "camaro-conv", "--objective", "ghg"]);
    assert_eq!(code, 0, "{err}");
    for s in ["fastest:", "least ghg:", "weighted (0.5):", "search estimate", "Δ", "energy balance (kJ)", "engine_loss", "OpenStreetMap contributors"] {
        assert!(out.contains(s), "{s} missing from:\n{out}");
    }
}

#[test]
fn reads_a_compass_dataset_folder() {
    // A three-edge dataset in Compass' file layout, gzipped as Compass ships it.
    let dir = std::env::temp_dir().join(format!("ecoroute-compass-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gz = |name: &str, text: &str| {
        use std::io::Write;
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        e.write_all(text.as_bytes()).unwrap();
        std::fs::write(dir.join(name), e.finish().unwrap()).unwrap();
    };
    gz("vertices-compass.csv.gz", "vertex_id,x,y\n0,-104.98,39.74\n1,-104.97,39.74\n2,-104.97,39.75\n");
    gz("edges-compass.csv.gz", "edge_id,src_vertex_id,dst_vertex_id,distance\n0,0,1,855.0\n1,1,2,1112.0\n2,0,2,1500.0\n");
    gz("edges-grade-enumerated.txt.gz", "0.01\n0.0\n-0.01\n");
    gz("edges-posted-speed-enumerated.txt.gz", "48.3\n48.3\n40.2\n");
    let d = dir.to_string_lossy().to_string();
    let (code, out, err) = ecoroute(&["route", "--compass", &d, "--from", "0", "--to", "2", "--vehicle", "camaro-bev", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["fastest"]["edges"], serde_json::json!([2]));
    gz("edges-grade-enumerated.txt.gz", "0.01\nsteep\n-0.01\n");
    let (code, _, err) = ecoroute(&["route", "--compass", &d, "--from", "0", "--to", "2", "--vehicle", "camaro-bev"]);
    assert_eq!(code, 1);
    assert!(err.contains("edges-grade-enumerated.txt.gz: line 2: grade: expected a number, got `steep`"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_requests_say_what_is_wrong() {
    let run = |extra: &[&str]| {
        let mut a = vec!["route", "--vehicle", "camaro-bev"];
        a.extend_from_slice(extra);
        ecoroute(&a)
    };
    for (args, code, msg) in [
        (&["--network", NET, "--from", "0"][..], 2, "--to LON,LAT|VERTEX is required"),
        (&["--network", NET, "--from", "0", "--to", "north"][..], 2, "--to: expected LON,LAT in degrees or a vertex id, got `north`"),
        (&["--network", NET, "--from", "0", "--to", "-104.9,95"][..], 2, "latitude within ±90"),
        (&["--network", NET, "--from", "0", "--to", "-105.5,39.74"][..], 1, "m from the nearest road of downtown-denver (more than 500 m): outside the network"),
        (&["--network", NET, "--from", "0", "--to", "99999"][..], 1, "vertex 99999 is not in downtown-denver (vertices 0 to 481)"),
        (&["--network", NET, "--from", "3", "--to", "3"][..], 1, "the origin and the destination are the same vertex (3)"),
        (&["--network", NET, "--from", "0", "--to", "1", "--weight", "2"][..], 1, "expected a number from 0 (fastest) to 1"),
        (&["--network", NET, "--from", "0", "--to", "1", "--route", "x.csv"][..], 2, "route does not take --route"),
        (&["--from", "0", "--to", "1"][..], 2, "exactly one of --network FILE and --compass DIR"),
        (&["--network", "nowhere.json", "--from", "0", "--to", "1"][..], 1, "nowhere.json: cannot read file"),
        (&["--network", NET, "--from", "0", "--to", "300", "--pareto", "--max-labels", "3"][..], 1, "the Pareto search kept more than 3 labels"),
    ] {
        let (c, _, err) = run(args);
        assert_eq!(c, code, "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn no_path_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("ecoroute-net-{}.json", std::process::id()));
    std::fs::write(&dir, "{\"format\":\"ecoroute-network/1\",\"name\":\"two\",\"classes\":[\"residential\"],\"vertices\":[[0,0,0],[0.001,0,0],[0.002,0,0]],\"edges\":[[0,1,100,30,0,0,90,90,[]]]}").unwrap();
    let p = dir.to_string_lossy().to_string();
    let (c, _, err) = ecoroute(&["route", "--network", &p, "--from", "1", "--to", "0", "--vehicle", "camaro-bev"]);
    assert_eq!(c, 1, "{err}");
    assert!(err.contains("no path from vertex 1 to vertex 0"), "{err}");
    std::fs::remove_file(&dir).unwrap();
}

#[test]
fn pairs_give_one_json_object_a_line_and_name_bad_lines() {
    let dir = std::env::temp_dir().join(format!("ecoroute-pairs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pairs.csv");
    // Vertices 0 and 250 of denver.json, then a point 8 km west of the network.
    std::fs::write(&file, "from_lon,from_lat,to_lon,to_lat\n-104.9848634,39.7400593,-104.9860,39.7560\n-104.9848634,39.7400593,-105.1,39.75\n").unwrap();
    let f = file.to_string_lossy().to_string();
    let (code, out, err) = ecoroute(&["route", "--network", NET, "--pairs", &f, "--vehicle", "camaro-bev"]);
    assert_eq!(code, 1, "one pair is off the network: {err}");
    assert!(err.contains("1 of 2 pairs could not be routed"), "{err}");
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 2, "{out}");
    assert_eq!(lines[0]["line"], 2);
    let labels: Vec<&str> = lines[0]["routes"].as_array().unwrap().iter().map(|r| r["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["fastest", "least_energy", "weighted"]);
    for r in lines[0]["routes"].as_array().unwrap() {
        let (sim, est) = (r["energy_kj"].as_f64().unwrap(), r["search_energy_kj"].as_f64().unwrap());
        assert!((sim - est).abs() <= 0.03 * sim.abs(), "{r}");
        assert!(r["edges"].as_array().unwrap().len() >= 1 && r["coordinates"].as_array().unwrap().len() >= 2);
    }
    assert!(lines[0]["query_ms"].as_f64().unwrap() > 0.0);
    assert_eq!(lines[0]["from"]["vertex"], 0);
    assert_eq!(lines[1]["line"], 3);
    assert!(lines[1]["error"].as_str().unwrap().contains("m from the nearest road of downtown-denver (more than 500 m): outside the network"), "{}", lines[1]);
    std::fs::write(&file, "-104.98,39.74,-104.99,north\n").unwrap();
    let (code, out, err) = ecoroute(&["route", "--network", NET, "--pairs", &f, "--vehicle", "camaro-bev"]);
    assert_eq!((code, out.as_str()), (1, ""), "{err}");
    assert!(err.contains("pairs.csv: line 1: to_lat: expected a number, got `north`"), "{err}");
    let (code, _, err) = ecoroute(&["route", "--network", NET, "--pairs", &f, "--from", "0", "--vehicle", "camaro-bev"]);
    assert_eq!(code, 2);
    assert!(err.contains("drop --from, --to and --export"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exported_routes_simulate_to_the_routes_energy() {
    let dir = std::env::temp_dir().join(format!("ecoroute-export-{}", std::process::id()));
    let d = dir.to_string_lossy().to_string();
    let (code, out, err) = ecoroute(&["route", "--network", NET, "--from", "10", "--to", "400", "--vehicle", "camaro-conv", "--pareto", "--json", "--export", &d]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mut files = vec![("fastest.csv".to_string(), v["fastest"].clone()), ("least-energy.csv".into(), v["least"].clone()), ("weighted.csv".into(), v["weighted"].clone())];
    files.extend(v["pareto"].as_array().unwrap().iter().enumerate().map(|(i, p)| (format!("pareto-{}.csv", i + 1), p.clone())));
    for (name, r) in files {
        let path = dir.join(&name).to_string_lossy().to_string();
        let (code, out, err) = ecoroute(&["simulate", "--vehicle", "camaro-conv", "--route", &path, "--json"]);
        assert_eq!(code, 0, "{name}: {err}");
        let s: serde_json::Value = serde_json::from_str(&out).unwrap();
        let (got, want) = (s["energy_kj"].as_f64().unwrap(), r["simulation"]["energy_kj"].as_f64().unwrap());
        // The CSV keeps each node to its written digits: the same route to 0.1 %.
        assert!((got - want).abs() <= 1e-3 * want.abs(), "{name}: simulate {got} kJ, route {want} kJ");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

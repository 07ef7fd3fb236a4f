//! The `ecoroute` command line, run as a user would: good runs print the
//! documented JSON; bad inputs give one line on stderr naming the problem,
//! a non-zero exit code and never a panic.

use std::process::Command;

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn ecoroute(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ecoroute")).args(args).current_dir(root()).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn presets_lists_every_preset() {
    let (code, out, _) = ecoroute(&["presets"]);
    assert_eq!(code, 0);
    for id in ["camaro-phev", "camaro-bev", "camaro-conv", "leaf-2013", "fusion-2012", "chrysler300-2012", "sonata-2013", "insight-2010", "volt-2012", "i3-2014", "camry-2018"] {
        assert!(out.lines().any(|l| l.starts_with(id)), "{id} missing from:\n{out}");
    }
    let (_, json, _) = ecoroute(&["presets", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 11);
}

#[test]
fn simulate_json_has_the_documented_fields_and_rows() {
    for (vehicle, rows) in [
        ("camaro-bev", &["road_load", "inertia", "tractive", "friction_brake_loss", "driveline_loss", "motor_loss", "accessory_load", "battery_loss", "charging_loss", "grid_electric"][..]),
        ("camaro-conv", &["road_load", "inertia", "tractive", "friction_brake_loss", "driveline_loss", "transmission_loss", "accessory_load", "engine_idle_loss", "engine_decel_loss", "engine_loss", "engine_start_loss", "fuel"][..]),
        ("camaro-phev", &["transmission_loss", "motor_loss", "battery_loss", "charging_loss", "grid_electric", "engine_loss", "engine_start_loss", "fuel"][..]),
    ] {
        let (code, out, err) = ecoroute(&["simulate", "--vehicle", vehicle, "--route", "routes/cycles/udds.csv", "--json"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for k in ["time_s", "distance_m", "fuel_kj", "grid_kj", "soc_initial_pct", "soc_final_pct", "soc_corrected_fuel_kj", "ghg_g", "peu_kwh"] {
            assert!(v[k].is_number(), "{vehicle}: {k} missing");
        }
        let balance = v["balance"].as_array().unwrap();
        for r in rows {
            let row = balance.iter().find(|b| b["row"] == *r).unwrap_or_else(|| panic!("{vehicle}: row {r} missing"));
            for c in ["propel_kj", "brake_kj", "idle_kj", "net_kj"] {
                assert!(row[c].is_number());
            }
        }
        assert!((v["time_s"].as_f64().unwrap() - 1369.0).abs() < 1e-6);
    }
}

#[test]
fn simulate_options_change_the_run() {
    let (_, a, _) = ecoroute(&["simulate", "--vehicle", "camaro-phev", "--route", "routes/cycles/udds.csv", "--soc", "55", "--json"]);
    let a: serde_json::Value = serde_json::from_str(&a).unwrap();
    assert_eq!(a["soc_initial_pct"], 55.0);
    // The thesis form balances the UDDS (the default form does not: see
    // charge_balancing_that_does_not_converge_is_said).
    let (_, b, _) = ecoroute(&["simulate", "--vehicle", "camaro-phev", "--route", "routes/cycles/udds.csv", "--charge-balance", "--model", "thesis", "--json"]);
    let b: serde_json::Value = serde_json::from_str(&b).unwrap();
    assert_eq!(b["charge_balanced"], true);
    let (_, c, _) = ecoroute(&["simulate", "--vehicle", "camaro-bev", "--route", "routes/cycles/udds.csv", "--set", "accessory_w=3000", "--json"]);
    let c: serde_json::Value = serde_json::from_str(&c).unwrap();
    let acc = c["balance"].as_array().unwrap().iter().find(|r| r["row"] == "accessory_load").unwrap()["net_kj"].as_f64().unwrap();
    assert!((acc - 3.0 * 1369.0).abs() < 1e-6, "{acc}");
    let (code, out, _) = ecoroute(&["simulate", "--vehicle", "camaro-bev", "--route", "routes/thesis/town1.csv"]);
    assert_eq!(code, 0);
    assert!(out.contains("energy balance") && out.contains("grid_electric"));
}

#[test]
fn gpx_and_route_json_files_are_routes_too() {
    for f in ["tests/fixtures/hill_loop.gpx", "tests/fixtures/route.json"] {
        let (code, out, err) = ecoroute(&["simulate", "--vehicle", "leaf-2013", "--route", f, "--json"]);
        assert_eq!(code, 0, "{f}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!(v["distance_m"].as_f64().unwrap() > 0.0, "{f}");
    }
    let (code, _, err) = ecoroute(&["simulate", "--vehicle", "leaf-2013", "--route", "tests/bad_inputs/not_a_track.gpx"]);
    assert_eq!(code, 1);
    assert!(err.contains("not_a_track.gpx"), "{err}");
}

/// A calibration saved once (`--save-calibration`) and used again
/// (`--calibration`) gives the diagnosis of calibrating on the trip, byte for
/// byte; it is refused for another vehicle, naming the file.
#[test]
fn a_saved_calibration_diagnoses_as_calibrating_again() {
    let saved = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("i3-calibration.json");
    let saved = saved.to_string_lossy().to_string();
    let (cal, trip) = ("tests/e2e/fixtures/i3-hwfet-calibration.csv", "tests/e2e/fixtures/i3-udds-heater-2500w.csv");
    let (code, out, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--calibrate", cal, "--save-calibration", &saved]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("calibrated 2014 BMW i3") && err.contains("saved to"), "{out} / {err}");
    let (code, fitted, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--calibrate", cal, "--measured", trip, "--json"]);
    assert_eq!(code, 0, "{err}");
    let (code, reused, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--calibration", &saved, "--measured", trip, "--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(fitted, reused);
    assert!(reused.contains("\"verdict\": \"accessory_power\""));
    let (code, _, err) = ecoroute(&["diagnose", "--vehicle", "leaf-2013", "--calibration", &saved, "--measured", trip]);
    assert_eq!(code, 1);
    assert!(err.contains("i3-calibration.json") && err.contains("another vehicle"), "{err}");
    // With the calibration trip too, the page's rule: the saved calibration
    // is used for the vehicle it was fitted for ...
    let (code, both, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--calibration", &saved, "--calibrate", cal, "--measured", trip, "--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(both, reused);
    // ... and for another vehicle the trip is calibrated on again.
    let (code, leaf, err) = ecoroute(&["diagnose", "--vehicle", "leaf-2013", "--calibration", &saved, "--calibrate", cal, "--measured", trip, "--json"]);
    assert_eq!(code, 0, "{err}");
    assert!(leaf.contains("\"calibration\""), "{leaf}");
}

/// The text leads with one sentence a driver understands, on a real winter
/// trip of the i3 (TU Munich TripB16, 3 °C, logged heating and A/C 1.45 kW)
/// calibrated on a summer one: the extra load in kW, named as heating, no
/// effect's code name; the figures that are different fits are labelled so
/// (the verdict's behind the motor shaft, the candidates' on the whole gap);
/// the Latin-1 file read correctly is a fact of the trip, not a note.
#[test]
fn diagnose_leads_with_a_sentence_and_labels_its_figures() {
    let m = root().join("../shared/reference/measured/bmw_i3_tum/trips");
    assert!(m.is_dir(), "{} not found: this test needs ../shared/reference next to the repository", m.display());
    let (cal, trip) = (m.join("TripA22.csv"), m.join("TripB16.csv"));
    let args = ["diagnose", "--vehicle", "i3-2014", "--calibrate", cal.to_str().unwrap(), "--measured", trip.to_str().unwrap()];
    let (code, out, err) = ecoroute(&args);
    assert_eq!(code, 0, "{err}");
    let first = out.lines().next().unwrap();
    assert!(first.starts_with("Your i3 used ") && first.contains("% more than predicted: most likely about ") && first.contains(" kW of extra load, at 3 °C probably cabin heating (± "), "{first}");
    assert!(!first.contains('_'), "no code names: {first}");
    assert!(out.lines().any(|l| l.starts_with("  fitted: accessory_power ") && l.ends_with("(behind the motor shaft, fitted on the logged torque)")), "{out}");
    assert!(out.lines().any(|l| l.starts_with("  whole-trip gap on held-out windows: ") && l.ends_with("with the verdict's fits on both sides of the motor shaft")), "{out}");
    assert!(out.contains("\n  candidates for the whole gap, without the split (best first):\n"), "{out}");
    assert!(out.lines().nth(2).unwrap().ends_with("battery terminal energy; read as Latin-1 text (ISO 8859-1)"), "{out}");
    assert!(!out.contains("UTF-8"), "{out}");
    let (code, json, err) = ecoroute(&[&args[..], &["--json"]].concat());
    assert_eq!(code, 0, "{err}");
    let d: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(format!("{}.", d["headline"].as_str().unwrap()), first);
    assert_eq!(d["verdict_behind_shaft"], true);
    assert_eq!(d["verdict_params_where"][0], "behind the motor shaft, fitted on the logged torque");
    assert_eq!(d["facts"][0], "read as Latin-1 text (ISO 8859-1)");
    assert!(!json.contains("UTF-8"), "{json}");
}

/// A logged drive is a route too: a synthetic i3 log (battery and ambient
/// columns) and a TU Munich-style one (`;`, Latin-1, 10 Hz), ranked.
#[test]
fn logged_drives_are_routes_too() {
    let tum = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("TripLike.csv");
    let mut text = b"Time [s];Velocity [km/h];Elevation [m];Battery Temperature [\xb0C]\n".to_vec();
    for k in 0..=6000 {
        let t = k as f64 / 10.0;
        text.extend(format!("{t:.1};{:.2};{:.1};20\n", 50.0 * (t / 600.0 * std::f64::consts::PI).sin().abs(), 500.0 + t / 60.0).into_bytes());
    }
    std::fs::write(&tum, text).unwrap();
    let tum = tum.to_string_lossy().to_string();
    let (code, out, err) = ecoroute(&["rank", "--vehicle", "i3-2014", "--weight", "1", "--json", "tests/e2e/fixtures/i3-udds-heater-2500w.csv", &tum]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let routes: Vec<&str> = v["ranking"].as_array().unwrap().iter().map(|r| r["route"].as_str().unwrap()).collect();
    assert_eq!(routes.len(), 2, "{out}");
    assert!(routes.contains(&"TripLike"), "{routes:?}");
    let t: Vec<f64> = v["ranking"].as_array().unwrap().iter().map(|r| r["time_s"].as_f64().unwrap()).collect();
    assert!(t.iter().any(|t| (t - 600.0).abs() < 1.0) && t.iter().any(|t| (t - 1368.0).abs() < 2.0), "{t:?}");
    // A log with a bad cell: the message names its line and column.
    let bad = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("bad-log.csv");
    std::fs::write(&bad, "time_s,speed_kmh,throttle_pct\n0,0,1\n1,fast,2\n2,3,4\n").unwrap();
    let (code, _, err) = ecoroute(&["simulate", "--vehicle", "i3-2014", "--route", &bad.to_string_lossy()]);
    assert_eq!(code, 1);
    assert!(err.contains("bad-log.csv: line 3") && err.contains("speed_kmh") && err.contains("fast"), "{err}");
}

#[test]
fn rank_orders_routes_by_the_weight() {
    let args = |w: &str| vec!["rank", "--vehicle", "camaro-bev", "--weight", w, "--json", "routes/thesis/town1.csv", "routes/thesis/bypass1.csv", "routes/cycles/udds.csv"].into_iter().map(String::from).collect::<Vec<_>>();
    let run = |w: &str| {
        let a = args(w);
        let (code, out, err) = ecoroute(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let energy = run("1");
    let list = energy["ranking"].as_array().unwrap();
    assert_eq!(list.len(), 3);
    for k in ["route", "rank", "score", "time_s", "energy_kj"] {
        assert!(!list[0][k].is_null(), "{k}");
    }
    let e: Vec<f64> = list.iter().map(|r| r["energy_kj"].as_f64().unwrap()).collect();
    assert!(e.windows(2).all(|w| w[0] <= w[1]), "{e:?}");
    let time = run("0");
    let t: Vec<f64> = time["ranking"].as_array().unwrap().iter().map(|r| r["time_s"].as_f64().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[0] <= w[1]), "{t:?}");
}

#[test]
fn every_bad_input_gets_a_one_line_message() {
    let dir = root().join("tests/bad_inputs");
    let expected = std::fs::read_to_string(dir.join("expected.txt")).unwrap();
    let mut n = 0;
    for line in expected.lines().filter(|l| !l.trim().is_empty()) {
        let (file, want) = line.split_once('\t').unwrap();
        let path = format!("tests/bad_inputs/{file}");
        let args: Vec<&str> = if file.starts_with("measured") {
            vec!["diagnose", "--vehicle", "i3-2014", "--measured", &path]
        } else if file.ends_with(".json") {
            vec!["simulate", "--vehicle", &path, "--route", "routes/cycles/udds.csv"]
        } else {
            vec!["simulate", "--vehicle", "camaro-bev", "--route", &path]
        };
        let (code, out, err) = ecoroute(&args);
        assert_eq!(code, 1, "{file}: exit code {code}, stdout {out}, stderr {err}");
        assert!(out.is_empty(), "{file}: printed {out}");
        assert_eq!(err.trim_end().lines().count(), 1, "{file}: expected one line, got:\n{err}");
        assert!(err.starts_with("ecoroute: error: "), "{file}: {err}");
        assert!(err.contains(want), "{file}: `{}` does not contain `{want}`", err.trim_end());
        assert!(err.contains(file), "{file}: the message does not name the file: {err}");
        assert!(!err.contains("panicked"), "{file}: {err}");
        n += 1;
    }
    assert!(n >= 20);
}

#[test]
fn usage_errors_and_unknown_presets() {
    let (code, _, err) = ecoroute(&["simulate", "--route", "routes/cycles/udds.csv"]);
    assert_eq!(code, 2);
    assert!(err.contains("--vehicle is required"));
    let (code, _, err) = ecoroute(&["simulate", "--vehicle", "camaro-hover", "--route", "routes/cycles/udds.csv"]);
    assert_eq!(code, 1);
    assert!(err.contains("unknown preset `camaro-hover`") && err.contains("camaro-phev"), "{err}");
    let (code, _, err) = ecoroute(&["simulate", "--vehicle", "leaf-2013:turbo", "--route", "routes/cycles/udds.csv"]);
    assert_eq!(code, 1);
    assert!(err.contains("unknown variant `turbo`") && err.contains("unscaled"), "{err}");
    let (code, _, err) = ecoroute(&["simulate", "--vehicle", "camaro-bev", "--route", "no/such/file.csv"]);
    assert_eq!(code, 1);
    assert!(err.contains("no/such/file.csv") && err.contains("cannot read"), "{err}");
    let (code, _, err) = ecoroute(&["rank", "--vehicle", "camaro-bev", "--weight", "2", "routes/cycles/udds.csv"]);
    assert_eq!(code, 1);
    assert!(err.contains("weight"), "{err}");
    let (code, _, err) = ecoroute(&["simulate", "--vehicle", "camaro-bev", "--route", "routes/cycles/udds.csv", "--soc", "150"]);
    assert_eq!(code, 1);
    assert!(err.contains("soc_initial_pct"), "{err}");
    // A day's temperature out of range, for the model and for the generator.
    let (code, _, err) = ecoroute(&["simulate", "--vehicle", "camaro-bev", "--route", "routes/cycles/udds.csv", "--set", "glider.ambient_c=45"]);
    assert_eq!(code, 1);
    assert!(err.contains("glider.ambient_c") && err.contains("-20 to 40"), "{err}");
    let (code, _, err) = ecoroute(&["synth", "--vehicle", "i3-2014", "--route", "routes/cycles/udds.csv", "--set", "glider.ambient_c=-50"]);
    assert_eq!(code, 1);
    assert!(err.contains("glider.ambient_c") && err.contains("-40 to 50"), "{err}");
    let (code, _, _) = ecoroute(&["fly"]);
    assert_eq!(code, 2);
}

/// A battery log without speed or elevation and a phone's GPX track of the
/// same trip (tests/fixtures/pair, made from the e2e heater fixture by
/// make_pair.py) diagnose as the full log does: the track gives speed and
/// elevation, the clocks align them.
#[test]
fn diagnose_pairs_a_log_with_its_gpx_track() {
    let pair = ["--measured", "tests/fixtures/pair/i3-udds-heater-log.csv", "--track", "tests/fixtures/pair/i3-udds-heater-track.gpx"];
    let cal = ["--calibrate", "tests/e2e/fixtures/i3-hwfet-calibration.csv"];
    let run = |measured: &[&str]| -> serde_json::Value {
        let mut args = vec!["diagnose", "--vehicle", "i3-2014", "--json"];
        args.extend_from_slice(measured);
        args.extend_from_slice(&cal);
        let (code, out, err) = ecoroute(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let paired = run(&pair);
    let full = run(&["--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv"]);
    assert_eq!(paired["verdict"], "accessory_power", "{}", paired["verdict_reason"]);
    let watts = |d: &serde_json::Value| d["effects"][0]["magnitude"].as_f64().unwrap();
    // The fixture's injected heater is 2500 W; GPS speed instead of the wheel speed moves the fit by little.
    assert!((watts(&paired) - 2500.0).abs() < 125.0, "paired: {} W", watts(&paired));
    assert!((watts(&paired) - watts(&full)).abs() < 50.0, "paired {} W vs full log {} W", watts(&paired), watts(&full));
    for k in ["measured_kj", "simulated_kj", "distance_m"] {
        let (a, b) = (paired[k].as_f64().unwrap(), full[k].as_f64().unwrap());
        assert!((a - b).abs() <= 0.01 * b.abs(), "{k}: paired {a} vs full {b}");
    }
    let notes = paired["notes"].to_string();
    assert!(notes.contains("aligned by their clocks") && notes.contains("speed from the track"), "{notes}");
    // `pair` writes the paired trip: one row per log sample, with what was done as notes.
    let (code, csv, err) = ecoroute(&["pair", "--measured", pair[1], "--track", pair[3]]);
    assert_eq!(code, 0, "{err}");
    assert!(csv.contains("# note: speed from the track") && csv.contains("\ntime_s,speed_mps,elevation_m,ambient_c,battery_power_w\n"), "{}", &csv[..csv.len().min(600)]);
    let rows = std::fs::read_to_string(root().join(pair[1])).unwrap().lines().filter(|l| !l.starts_with('#')).count() - 1;
    assert_eq!(csv.lines().filter(|l| !l.starts_with('#')).count() - 1, rows);
}

#[test]
fn diagnose_names_what_is_wrong_with_a_pair() {
    // A track given as the measured trip.
    let (code, _, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--measured", "tests/fixtures/pair/i3-udds-heater-track.gpx"]);
    assert_ne!(code, 0);
    assert!(err.contains("i3-udds-heater-track.gpx") && err.contains("GPX track") && err.contains("--track"), "{err}");
    // A log of another day: no overlap, both spans named.
    let dir = std::env::temp_dir().join(format!("ecoroute-cli-pair-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let late = dir.join("next-day.csv");
    let text = std::fs::read_to_string(root().join("tests/fixtures/pair/i3-udds-heater-log.csv")).unwrap().replace("2026-06-01T", "2026-06-02T");
    std::fs::write(&late, text).unwrap();
    let (code, _, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--measured", late.to_str().unwrap(), "--track", "tests/fixtures/pair/i3-udds-heater-track.gpx"]);
    assert_ne!(code, 0);
    assert!(err.contains("next-day.csv + tests/fixtures/pair/i3-udds-heater-track.gpx") && err.contains("2026-06-02T10:00:00Z") && err.contains("2026-06-01T10:00:00Z") && err.contains("share 0 s"), "{err}");
    // A log without speed and no track says what to do.
    let (code, _, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--measured", "tests/fixtures/pair/i3-udds-heater-log.csv"]);
    assert_ne!(code, 0);
    assert!(err.contains("missing speed") && err.contains("GPX track"), "{err}");
    // A track flag without its log.
    let (code, _, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv", "--calibrate-track", "tests/fixtures/pair/i3-udds-heater-track.gpx"]);
    assert_ne!(code, 0);
    assert!(err.contains("--calibrate-track") && err.contains("--calibrate FILE"), "{err}");
    // Two calibration logs and one track: which track goes with which log is unclear.
    let (code, _, err) = ecoroute(&["diagnose", "--vehicle", "i3-2014", "--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv", "--calibrate", "tests/e2e/fixtures/i3-hwfet-calibration.csv", "--calibrate", "tests/e2e/fixtures/i3-town1-calibration.csv", "--calibrate-track", "tests/fixtures/pair/i3-udds-heater-track.gpx"]);
    assert_ne!(code, 0);
    assert!(err.contains("1 track for 2 logs"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Two trips of the car without any effect (HWFET and the thesis' Town 1,
/// synthetic, 1 Hz) calibrate the model together: the heater of the UDDS
/// trip (2500 W injected) comes out within 5 %, and the calibration names
/// both trips. A trip of another kind of car cannot join them.
#[test]
fn diagnose_calibrates_on_several_trips_joined() {
    let (code, out, err) = ecoroute(&[
        "diagnose", "--vehicle", "i3-2014", "--json", "--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv",
        "--calibrate", "tests/e2e/fixtures/i3-hwfet-calibration.csv", "--calibrate", "tests/e2e/fixtures/i3-town1-calibration.csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let d: serde_json::Value = serde_json::from_str(&out).unwrap();
    let trip = d["calibration"]["trip"].as_str().unwrap();
    assert!(trip.contains("HWFET") && trip.contains(" + ") && trip.contains("Town 1"), "{trip}");
    let notes = d["calibration"]["notes"].to_string();
    assert!(notes.contains("2 trips joined end to end, 1 s apart") && notes.contains("mean ambient"), "{notes}");
    assert_eq!(d["verdict"], "accessory_power", "{}", d["verdict_reason"]);
    let w = d["effects"][0]["magnitude"].as_f64().unwrap();
    assert!((w - 2500.0).abs() < 125.0, "{w} W");
    // The same with both files after one flag (as a shell glob gives them).
    let (code, out2, err) = ecoroute(&[
        "diagnose", "--vehicle", "i3-2014", "--json", "--calibrate", "tests/e2e/fixtures/i3-hwfet-calibration.csv", "tests/e2e/fixtures/i3-town1-calibration.csv",
        "--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out2, out);
    let fuel = std::env::temp_dir().join(format!("ecoroute-cli-fuel-{}.csv", std::process::id()));
    std::fs::write(&fuel, "time_s,speed_mps,fuel_rate_gps\n0,0,0.3\n1,1,0.5\n2,2,0.8\n").unwrap();
    let (code, _, err) = ecoroute(&[
        "diagnose", "--vehicle", "i3-2014", "--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv",
        "--calibrate", "tests/e2e/fixtures/i3-hwfet-calibration.csv", "--calibrate", fuel.to_str().unwrap(),
    ]);
    std::fs::remove_file(&fuel).ok();
    assert_ne!(code, 0);
    assert!(err.contains("i3-hwfet-calibration.csv: a battery channel;") && err.contains("no battery channel") && err.contains("must measure the same channels"), "{err}");
    // A gap inside one calibration trip is named in that file, by its own samples.
    let gap = std::env::temp_dir().join(format!("ecoroute-cli-gap-{}.csv", std::process::id()));
    let rows: Vec<String> = (0..=50).chain(200..=300).map(|t| format!("{t},5,2")).collect();
    std::fs::write(&gap, format!("time_s,speed_mps,battery_power_kw\n{}\n", rows.join("\n"))).unwrap();
    let (code, _, err) = ecoroute(&[
        "diagnose", "--vehicle", "i3-2014", "--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv",
        "--calibrate", "tests/e2e/fixtures/i3-hwfet-calibration.csv", "--calibrate", gap.to_str().unwrap(),
    ]);
    std::fs::remove_file(&gap).ok();
    assert_ne!(code, 0);
    assert!(err.contains(&format!("{}: samples 51 and 52 (t = 50 s and 200 s) are 150 s apart", gap.display())), "{err}");
}

/// `diagnose-check --ceiling`: the check's trips, and how many of them any
/// classifier could name right next to what the diagnosis named; only on
/// the standard logs.
#[test]
fn diagnose_check_prints_the_ceiling_next_to_the_diagnosis() {
    let (code, out, err) = ecoroute(&["diagnose-check", "--quick", "--ceiling"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("| vehicle | injected | trips | ceiling (any classifier) | named by the diagnosis |"), "{out}");
    for row in ["| i3-2014 | accessory_power | 3 |", "| camry-2018 | cold_start | 3 |"] {
        assert!(out.contains(row), "{row} missing:\n{out}");
    }
    let all = out.lines().find(|l| l.starts_with("all: ceiling ")).expect("a line for all trips");
    let pct: f64 = all["all: ceiling ".len()..].split(' ').next().unwrap().parse().unwrap();
    assert!((0.0..=100.0).contains(&pct), "{all}");
    let (code, _, err) = ecoroute(&["diagnose-check", "--quick", "--ceiling", "--way-back"]);
    assert_eq!(code, 2);
    assert!(err.contains("--ceiling is computed on the check's standard logs"), "{err}");
    let (code, _, err) = ecoroute(&["diagnose-check", "--quick", "--ceiling", "--model", "default"]);
    assert_eq!(code, 2);
    assert!(err.contains("--ceiling is computed on the thesis form"), "{err}");
}

/// `simulate --json` as a JSON value (exit 0 asserted).
fn simulate_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["simulate", "--json"];
    all.extend_from_slice(args);
    let (code, out, err) = ecoroute(&all);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

/// `--model` picks the model's form; `--set model.SUB=FORM` sets one
/// sub-model apart from it, and survives `--model`; output names the form.
#[test]
fn the_model_form_is_chosen_named_and_set_per_sub_model() {
    let bev = ["--vehicle", "camaro-bev", "--route", "routes/cycles/udds.csv"];
    let run = |extra: &[&str]| simulate_json(&[&bev[..], extra].concat());
    let energy = |v: &serde_json::Value| v["energy_kj"].as_f64().unwrap();
    let default = run(&[]);
    let thesis = run(&["--model", "thesis"]);
    assert_eq!(default["model"], "default");
    assert_eq!(thesis["model"], "thesis");
    assert!((energy(&default) - energy(&thesis)).abs() > 100.0, "{} vs {}", energy(&default), energy(&thesis));
    // The same as naming the form by --set, and as --model default.
    assert_eq!(energy(&run(&["--set", "model.form=thesis"])), energy(&thesis));
    assert_eq!(energy(&run(&["--model", "default"])), energy(&default));
    // One sub-model set apart changes the result, and --model keeps it.
    let motor = run(&["--set", "model.motor=thesis"]);
    assert_eq!(motor["model"], "default, motor: thesis");
    assert!((energy(&motor) - energy(&default)).abs() > 10.0);
    let mixed = run(&["--model", "thesis", "--set", "model.motor=default"]);
    assert_eq!(mixed["model"], "thesis, motor: default");
    assert!((energy(&mixed) - energy(&thesis)).abs() > 10.0);
    // The text output names the form in its header.
    let (code, out, err) = ecoroute(&[&["simulate"], &bev[..], &["--model", "thesis"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().next().unwrap().ends_with(", model: thesis"), "{out}");
    let routes = ["routes/thesis/town1.csv", "routes/thesis/bypass1.csv"];
    let (code, out, err) = ecoroute(&[&["rank", "--vehicle", "camaro-bev", "--weight", "1", "--set", "model.motor=thesis"], &routes[..]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().next().unwrap().contains("model: default, motor: thesis"), "{out}");
    let (code, out, err) = ecoroute(&[&["rank", "--vehicle", "camaro-bev", "--weight", "1", "--json", "--model", "thesis"], &routes[..]].concat());
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["model"], "thesis");
    assert_eq!(v["ranking"].as_array().unwrap().len(), 2);
    // diagnose drives the model in the form asked for too; without one, in
    // the thesis form (its candidate effects were built on it).
    let trip = "tests/e2e/fixtures/i3-udds-heater-2500w.csv";
    let diagnose = |form: &[&str]| {
        let (code, out, err) = ecoroute(&[&["diagnose", "--vehicle", "i3-2014", "--measured", trip, "--json"], form].concat());
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let (d, t, none) = (diagnose(&["--model", "default"]), diagnose(&["--model", "thesis"]), diagnose(&[]));
    assert_eq!((d["model"].as_str(), t["model"].as_str(), none["model"].as_str()), (Some("default"), Some("thesis"), Some("thesis")));
    assert_ne!(d["simulated_kj"], t["simulated_kj"]);
    assert_eq!(none["simulated_kj"], t["simulated_kj"]);
    // A bad form is a usage error naming the flag and the forms.
    let (code, out, err) = ecoroute(&[&["simulate"], &bev[..], &["--model", "thesys"]].concat());
    assert_eq!(code, 2, "{out}");
    assert!(err.contains("--model") && err.contains("thesis or default") && err.contains("`thesys`"), "{err}");
    let (code, _, err) = ecoroute(&[&["simulate"], &bev[..], &["--set", "model.motor=both"]].concat());
    assert_eq!(code, 1);
    assert!(err.contains("--set") && err.contains("both"), "{err}");
}

/// Charge balancing that does not converge says so in the text output, with
/// the SOCs the route starts and ends at (the JSON has `charge_balanced: false`).
#[test]
fn charge_balancing_that_does_not_converge_is_said() {
    let phev = ["--vehicle", "camaro-phev", "--route", "routes/thesis/town2.csv", "--charge-balance"];
    // The thesis form on Town 2: no initial SOC ends where it started (the
    // mode sequence jumps); the route charges the battery.
    for form in ["thesis", "default"] {
        let v = simulate_json(&[&phev[..], &["--model", form]].concat());
        let note = format!("charge balancing did not converge: SOC {:.2} % -> {:.2} %", v["soc_initial_pct"].as_f64().unwrap(), v["soc_final_pct"].as_f64().unwrap());
        let (code, out, err) = ecoroute(&[&["simulate"], &phev[..], &["--model", form]].concat());
        assert_eq!(code, 0, "{err}");
        if form == "thesis" {
            assert_eq!(v["charge_balanced"], false, "{form}: Town 2 now balances: pick another case for this test");
            assert!(out.contains(&format!("{note}; the energy includes the SOC correction")), "{out}");
        }
        // Whatever the form, the text says it exactly when the JSON does.
        assert_eq!(out.contains(&note), v["charge_balanced"] == false, "{form}: {out}");
        let (code, out, err) = ecoroute(&["rank", "--vehicle", "camaro-phev", "--weight", "1", "--charge-balance", "--model", form, "routes/thesis/town2.csv"]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(out.contains(&note), v["charge_balanced"] == false, "{form}: {out}");
    }
    // A route that balances (the UDDS, thesis form) says nothing.
    let (code, out, err) = ecoroute(&["simulate", "--vehicle", "camaro-phev", "--route", "routes/cycles/udds.csv", "--charge-balance", "--model", "thesis"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("did not converge"), "{out}");
}

const COMMANDS: [&str; 7] = ["presets", "simulate", "rank", "diagnose", "pair", "synth", "diagnose-check"];

/// The flags `ecoroute CMD --help` lists (its FLAGS section, without --help).
fn flags_in_help(cmd: &str) -> Vec<String> {
    let (code, out, err) = ecoroute(&[cmd, "--help"]);
    assert_eq!(code, 0, "{cmd} --help: {err}");
    assert!(err.is_empty(), "{cmd} --help: {err}");
    let section = out.lines().skip_while(|l| *l != "FLAGS:").skip(1).take_while(|l| !l.is_empty());
    let flags: Vec<String> = section.filter_map(|l| l.strip_prefix("  --")).map(|l| format!("--{}", l.split([' ', ',']).next().unwrap())).filter(|f| f != "--help").collect();
    assert!(!flags.is_empty(), "{cmd} --help lists no flags:\n{out}");
    flags
}

/// A flag a subcommand does not take is refused before anything runs: exit
/// code 2, naming the flag and the subcommand and listing what it takes.
#[test]
fn a_flag_a_subcommand_does_not_take_is_refused() {
    let (code, out, err) = ecoroute(&["simulate", "--vehicle", "camaro-bev", "--route", "routes/cycles/udds.csv", "--calibrate", "tests/e2e/fixtures/i3-hwfet-calibration.csv"]);
    assert_eq!(code, 2, "{out}");
    assert!(out.is_empty(), "{out}");
    let first = err.lines().next().unwrap();
    assert_eq!(first, "ecoroute: simulate does not take --calibrate; it takes --vehicle, --route, --soc, --charge-balance, --model, --set, --trace and --json (`ecoroute simulate --help` says what each does)");
    assert!(err.contains("USAGE:\n  ecoroute simulate --vehicle") && !err.contains("ecoroute diagnose"), "only simulate's usage follows:\n{err}");
    for (args, refused) in [
        (&["presets", "--vehicle", "i3-2014"][..], "--vehicle"),
        (&["rank", "--vehicle", "camaro-bev", "--weight", "1", "--trace", "routes/cycles/udds.csv"], "--trace"),
        (&["diagnose", "--vehicle", "i3-2014", "--measured", "tests/e2e/fixtures/i3-udds-heater-2500w.csv", "--soc", "50"], "--soc"),
        (&["pair", "--measured", "tests/fixtures/pair/i3-udds-heater-log.csv", "--track", "tests/fixtures/pair/i3-udds-heater-track.gpx", "--json"], "--json"),
        (&["synth", "--vehicle", "i3-2014", "--route", "routes/cycles/udds.csv", "--model", "thesis"], "--model"),
        (&["diagnose-check", "--quick", "--vehicle", "i3-2014"], "--vehicle"),
        (&["simulate", "--vehicle", "camaro-bev", "--route", "routes/cycles/udds.csv", "--no-such-flag"], "--no-such-flag"),
        (&["simulate", "--vehicle", "camaro-bev", "--route", "routes/cycles/udds.csv", "-x"], "-x"),
    ] {
        let (code, out, err) = ecoroute(args);
        assert_eq!(code, 2, "{args:?}: {out}");
        assert!(out.is_empty(), "{args:?} ran: {out}");
        assert!(err.starts_with(&format!("ecoroute: {} does not take {refused}; it takes ", args[0])), "{args:?}: {err}");
    }
    let (_, _, err) = ecoroute(&["presets", "--vehicle", "i3-2014"]);
    assert!(err.starts_with("ecoroute: presets does not take --vehicle; it takes --json (`ecoroute presets --help`"), "{err}");
    let (_, _, err) = ecoroute(&["rank", "--trace"]);
    assert!(err.contains("it takes --vehicle, --weight, --objective, --soc, --charge-balance, --model, --set, --json, --route and ROUTE..."), "{err}");
    // A flag it takes is not refused (the run fails later, for what is missing).
    let (code, _, err) = ecoroute(&["simulate", "--trace"]);
    assert_eq!(code, 2);
    assert!(err.contains("--vehicle is required") && !err.contains("does not take"), "{err}");
}

/// Each subcommand has its own `--help`: its synopsis and the flags it takes,
/// only those (every other subcommand's flag is refused by it); the whole
/// usage is still `ecoroute --help`.
#[test]
fn each_subcommand_has_its_own_help() {
    let all: Vec<(&str, Vec<String>)> = COMMANDS.iter().map(|c| (*c, flags_in_help(c))).collect();
    for (cmd, flags) in &all {
        let (code, usage, _) = ecoroute(&[cmd, "--help"]);
        assert_eq!(code, 0);
        assert!(usage.starts_with(&format!("ecoroute {cmd}: ")) && usage.contains(&format!("USAGE:\n  ecoroute {cmd} ")), "{cmd}:\n{usage}");
        // -h is the same, anywhere on the line.
        let (code, short, _) = ecoroute(&[cmd, "--json", "-h"]);
        if flags.contains(&"--json".to_string()) {
            assert_eq!((code, &short), (0, &usage), "{cmd} --json -h");
        }
        // Every flag another subcommand takes and this one does not is refused.
        let others: std::collections::BTreeSet<&String> = all.iter().flat_map(|(_, f)| f).filter(|f| !flags.contains(f)).collect();
        assert!(!others.is_empty());
        for flag in others {
            let (code, out, err) = ecoroute(&[cmd, flag, "1"]);
            assert_eq!(code, 2, "{cmd} {flag}: {out}");
            assert!(err.starts_with(&format!("ecoroute: {cmd} does not take {flag}; it takes ")), "{cmd} {flag}: {err}");
            assert!(out.is_empty() && !usage.contains(&format!("\n  {flag} ")), "{cmd} --help lists {flag}");
        }
    }
    let help = |cmd: &str| all.iter().find(|(c, _)| *c == cmd).unwrap().1.clone();
    assert_eq!(help("presets"), ["--json"]);
    assert_eq!(help("pair"), ["--measured", "--track"]);
    assert!(help("diagnose").contains(&"--calibrate".to_string()) && !help("diagnose").contains(&"--soc".to_string()));
    assert!(help("synth").contains(&"--set".to_string()) && !help("synth").contains(&"--model".to_string()));
    let (code, out, _) = ecoroute(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.starts_with("ecoroute: route energy") && COMMANDS.iter().all(|c| out.contains(&format!("  ecoroute {c} "))), "{out}");
}

/// Runs the command with stdout piped, reads the first line and closes the
/// pipe (as `| head -1` does); returns that line, the exit code and stderr.
fn first_line_then_close(args: &[&str]) -> (String, i32, String) {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_ecoroute")).args(args).current_dir(root()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut first = String::new();
    // The reader is dropped at the end of this statement: what follows goes to a closed pipe.
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    let out = child.wait_with_output().unwrap();
    (first, out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into())
}

/// `ecoroute synth ... | head -1`: a trip of about a megabyte into a pipe
/// closed after its first line ends quietly with success, as the other
/// subcommands' output does (`say!`), never with a panic.
#[test]
fn synth_into_a_closed_pipe_ends_quietly() {
    let (first, code, err) = first_line_then_close(&["synth", "--vehicle", "i3-2014", "--route", "routes/cycles/udds.csv"]);
    assert!(first.starts_with("# name: "), "{first}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(code, 0, "{err}");
}

/// The same for `pair`, on the pair fixture's log at 10 Hz (each second's
/// row ten times, a tenth of a second apart): a paired trip of about a
/// megabyte, more than a pipe holds (the 1 Hz fixture's fits in one).
#[test]
fn pair_into_a_closed_pipe_ends_quietly() {
    let log = std::fs::read_to_string(root().join("tests/fixtures/pair/i3-udds-heater-log.csv")).unwrap();
    let mut fast = String::new();
    for line in log.lines() {
        match line.split_once("Z,") {
            Some((t, rest)) => (0..10).for_each(|k| fast += &format!("{t}.{k}Z,{rest}\n")),
            None => fast += &format!("{line}\n"),
        }
    }
    let dir = std::env::temp_dir().join(format!("ecoroute-cli-pipe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("log-10hz.csv");
    std::fs::write(&path, fast).unwrap();
    let (first, code, err) = first_line_then_close(&["pair", "--measured", path.to_str().unwrap(), "--track", "tests/fixtures/pair/i3-udds-heater-track.gpx"]);
    std::fs::remove_dir_all(&dir).ok();
    assert!(first.starts_with("# name: "), "{first}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(code, 0, "{err}");
}

/// synth's `--noise` is a level of 0 (perfect sensors) or more: a negative
/// one, or one that is not a finite number, is a usage error naming the flag.
#[test]
fn synth_refuses_a_noise_level_below_zero() {
    let synth = |noise: &str| ecoroute(&["synth", "--vehicle", "i3-2014", "--route", "routes/cycles/udds.csv", "--noise", noise]);
    for bad in ["-1", "-0.5"] {
        let (code, out, err) = synth(bad);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty() && err.starts_with(&format!("ecoroute: --noise: expected a level of 0 (perfect sensors) or more, got {bad}\n")), "{err}");
    }
    for bad in ["x", "inf", "NaN"] {
        let (code, _, err) = synth(bad);
        assert_eq!(code, 2, "{err}");
        assert!(err.starts_with(&format!("ecoroute: --noise: expected a number, got `{bad}`\n")), "{err}");
    }
    let (code, out, err) = synth("0");
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("# name: "), "{out}");
}

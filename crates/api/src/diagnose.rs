//! The sim-to-real diagnosis calls: a trip or a component table diagnosed
//! against a calibration (a trip, or a saved result), the pairing and joining
//! of uploaded files, and the 1 Hz copies of a request's trips without a diagnosis.

use serde::{Deserialize, Serialize};

use crate::compare::parse_route_file;
use crate::error::{Error, Result};
use crate::link::{CompactTrip, OtherCompacts};
use crate::route::Route;
use crate::vehicle::{Vehicle, VehicleSpec};

/// What the page asks the diagnosis for. File contents cross as bytes
/// (separate arguments of the wasm call), named here.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiagnoseRequest {
    pub vehicle: VehicleSpec,
    pub measured_file: String,
    #[serde(default)]
    pub calibrate_file: Option<String>,
    #[serde(default)]
    pub validate_file: Option<String>,
    /// The validation trip is the same road driven the other way: the two
    /// are also fitted together (`diagnosis::out_and_back`).
    #[serde(default)]
    pub validate_way_back: bool,
    /// Route files a component measurement may name (the page passes its
    /// bundled cycles), matched by file name without directory and `.csv`.
    #[serde(default)]
    pub routes: Vec<NamedText>,
    /// A calibration as its result (`diagnosis::calibrated`), as a share
    /// link carries it: used for the vehicle it was fitted for (with or
    /// without the calibration trip), else the trip is calibrated on again.
    #[serde(default)]
    pub calibrated: Option<crate::diagnosis::calibrated::CalibratedState>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedText {
    pub name: String,
    pub text: String,
}

/// A log and a GPX track of the same trip as one measured-trip CSV text
/// (`crate::io::track`), with what the pairing did as `# note:` lines: the
/// page pairs a slot's two files this way and goes on with the text as if
/// it had been uploaded (so share links and re-runs need nothing more).
pub fn pair_track(log_file: &str, log: &[u8], track_file: &str, track: &[u8]) -> Result<String> {
    let trip = crate::io::track::pair_files(log_file, log, track_file, track)?;
    Ok(trip.to_csv(&trip.notes))
}

/// Several measured trips of one car (file name, bytes), joined end to end
/// into one measured-trip CSV text (`MeasuredTrip::join`): what the page
/// calibrates on when several trips are chosen for the calibration.
pub fn join_trips(files: &[(&str, &[u8])]) -> Result<String> {
    let trips = files.iter().map(|(name, bytes)| crate::io::measured::parse_bytes(name, bytes)).collect::<Result<Vec<_>>>()?;
    let trip = crate::diagnosis::trip::join_for_calibration(&trips)?;
    Ok(trip.to_csv(&trip.notes))
}

#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DiagnoseResponse {
    /// A trip log: the diagnosis and the trip as a link carries it.
    Trip {
        diagnosis: Box<crate::diagnosis::Diagnosis>,
        compact: CompactTrip,
        #[serde(flatten)]
        others: OtherCompacts,
    },
    /// A component measurement (`route,quantity,measured`).
    Table {
        diagnosis: Box<crate::diagnosis::table::TableDiagnosis>,
        #[serde(flatten)]
        others: OtherCompacts,
    },
}

/// A route a component table names, from the files given with the request.
fn given_route(routes: &[NamedText], name: &str) -> Result<Route> {
    let key = crate::io::route_name_from_file(name, "csv");
    let known: Vec<String> = routes.iter().map(|r| crate::io::route_name_from_file(&r.name, "csv")).collect();
    match known.iter().position(|k| *k == key) {
        Some(i) => Ok(parse_route_file(&routes[i].name, &routes[i].text)?.route),
        None => Err(Error::input(name, format!("not among the routes given ({})", if known.is_empty() { "none".to_string() } else { known.join(", ") }))),
    }
}

/// Diagnoses an uploaded measured trip (or component table) for a vehicle,
/// with an optional calibration trip and a second trip to validate on.
pub fn diagnose(req: &DiagnoseRequest, measured: &[u8], calibrate: Option<&[u8]>, validate: Option<&[u8]>) -> Result<DiagnoseResponse> {
    use crate::io::measured as m;
    let v = Vehicle::from_spec(&crate::diagnosis::diagnosis_spec(&req.vehicle))?;
    let cal_trip = match calibrate {
        Some(bytes) => Some(m::parse_bytes(req.calibrate_file.as_deref().unwrap_or("calibration trip"), bytes)?),
        None => None,
    };
    let file = req.calibrate_file.as_deref().unwrap_or("calibration");
    let saved_context = format!("{file} (the calibration's fitted constants)");
    let cal = calibration(&v, cal_trip.as_ref(), req.calibrated.as_ref().map(|s| (s, saved_context.as_str())))?;
    let other = validate.map(|b| m::parse_bytes(req.validate_file.as_deref().unwrap_or("validation trip"), b));
    let (text, _) = m::text_from_bytes(measured);
    if crate::diagnosis::table::looks_like_table(&text) {
        // A component table does not use the validation trip (a broken one
        // is no error here); the link still carries it when it can.
        let mut others = OtherCompacts::new(&v, cal_trip.as_ref(), other.as_ref().and_then(|r| r.as_ref().ok()));
        others.calibrated = cal.state.clone();
        if let Some(Err(e)) = &other {
            others.compact_errors.push(("validate".into(), e.to_string()));
        }
        let diagnosis = Box::new(diagnose_table(&cal, &req.measured_file, &text, &mut |n| given_route(&req.routes, n))?);
        return Ok(DiagnoseResponse::Table { diagnosis, others });
    }
    let trip = m::parse_bytes(&req.measured_file, measured)?;
    let other = other.transpose()?;
    let mut others = OtherCompacts::new(&v, cal_trip.as_ref(), other.as_ref());
    others.calibrated = cal.state.clone();
    let diagnosis = Box::new(diagnose_trip(&cal, &trip, other.as_ref(), req.validate_way_back)?);
    let compact = CompactTrip::from_trip(&trip, &v)?;
    Ok(DiagnoseResponse::Trip { diagnosis, compact, others })
}

/// What a diagnosis starts from: the vehicle as calibrated, the
/// calibration's report, and its result as data (what a link or
/// `--save-calibration` keeps).
pub struct Calibrated {
    pub adjusted: crate::diagnosis::Adjusted,
    pub report: Option<crate::diagnosis::Calibration>,
    pub state: Option<crate::diagnosis::calibrated::CalibratedState>,
}

/// The one rule for a saved calibration and a calibration trip, the page's
/// and the command's: a saved calibration is used as it is when it was
/// fitted for this vehicle or when no trip is given (so a link's diagnosis
/// is its sender's); otherwise the trip is calibrated on again. `saved`
/// carries the name its errors give it. Neither: the vehicle as it is.
pub fn calibration(v: &Vehicle, trip: Option<&crate::io::measured::MeasuredTrip>, saved: Option<(&crate::diagnosis::calibrated::CalibratedState, &str)>) -> Result<Calibrated> {
    use crate::diagnosis::{self, calibrated::CalibratedState};
    let reuse = saved.filter(|(s, _)| trip.is_none() || s.vehicle_key == diagnosis::calibrated::vehicle_key(v));
    if let Some((s, context)) = reuse {
        return Ok(Calibrated { adjusted: s.rebuild(v, context)?, report: Some(s.report.clone()), state: Some(s.clone()) });
    }
    if let Some(t) = trip {
        let (a, c) = diagnosis::calibrate(v, t)?;
        return Ok(Calibrated { state: Some(CalibratedState::of(v, &a, &c)), adjusted: a, report: Some(c) });
    }
    Ok(Calibrated { adjusted: diagnosis::Adjusted::new(v), report: None, state: None })
}

/// Diagnoses a component measurement (`route,quantity,measured`, as text)
/// against a calibration; the table names its routes, which `route` finds
/// (the page's bundled cycles, the command's files next to the table).
pub fn diagnose_table(cal: &Calibrated, file: &str, text: &str, route: &mut dyn FnMut(&str) -> Result<Route>) -> Result<crate::diagnosis::table::TableDiagnosis> {
    use crate::diagnosis::table;
    let (routes, rows) = table::parse_table(file, text, route)?;
    let data = table::TableData::new(file, &cal.adjusted.vehicle, routes, rows)?;
    Ok(table::diagnose_table(file, &cal.adjusted, &data))
}

/// Diagnoses a trip against a calibration, with its validation trip if any;
/// with `way_back` the two are also fitted together as one road out and back.
pub fn diagnose_trip(cal: &Calibrated, trip: &crate::io::measured::MeasuredTrip, validate: Option<&crate::io::measured::MeasuredTrip>, way_back: bool) -> Result<crate::diagnosis::Diagnosis> {
    let mut d = crate::diagnosis::diagnose_with(&cal.adjusted, trip, validate, way_back)?;
    d.calibration = cal.report.clone();
    Ok(d)
}

/// The trips of a diagnosis request as a link carries them, without
/// diagnosing them: what the page keeps of a diagnosis stopped (or failed)
/// before it had a result, so that a reload or a link still has the trips.
#[derive(Debug, Clone, Serialize)]
pub struct RequestCompacts {
    /// What the measured file is: `trip` or `table` (a component table is
    /// carried as its text, which the page has).
    pub kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compact: Option<CompactTrip>,
    /// The calibration and validation trips' copies; a trip whose copy
    /// could not be made (the measured one included) is in `compact_errors`.
    #[serde(flatten)]
    pub others: OtherCompacts,
}

/// The 1 Hz copies of a request's trips (see [`RequestCompacts`]). Only a
/// vehicle that cannot be read is an error: a trip that cannot be copied is
/// named with its reason.
pub fn compact_trips(req: &DiagnoseRequest, measured: &[u8], calibrate: Option<&[u8]>, validate: Option<&[u8]>) -> Result<RequestCompacts> {
    use crate::io::measured as m;
    let v = Vehicle::from_spec(&crate::diagnosis::diagnosis_spec(&req.vehicle))?;
    let cal = calibrate.map(|b| m::parse_bytes(req.calibrate_file.as_deref().unwrap_or("calibration trip"), b));
    let val = validate.map(|b| m::parse_bytes(req.validate_file.as_deref().unwrap_or("validation trip"), b));
    let mut others = OtherCompacts::new(&v, cal.as_ref().and_then(|r| r.as_ref().ok()), val.as_ref().and_then(|r| r.as_ref().ok()));
    for (slot, r) in [("calibrate", &cal), ("validate", &val)] {
        if let Some(Err(e)) = r {
            others.compact_errors.push((slot.into(), e.to_string()));
        }
    }
    let (text, _) = m::text_from_bytes(measured);
    if crate::diagnosis::table::looks_like_table(&text) {
        return Ok(RequestCompacts { kind: "table", compact: None, others });
    }
    let compact = match m::parse_bytes(&req.measured_file, measured).and_then(|t| CompactTrip::from_trip(&t, &v)) {
        Ok(c) => Some(c),
        Err(e) => {
            others.compact_errors.insert(0, ("measured".into(), e.to_string()));
            None
        }
    };
    Ok(RequestCompacts { kind: "trip", compact, others })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_trips::i3_trips;

    /// A stopped diagnosis' trips: the same copies the diagnosis makes, with
    /// each trip that cannot be copied named.
    #[test]
    fn a_requests_trips_are_copied_without_a_diagnosis_and_each_failure_is_named() {
        let (spec, [measured, cal, _]) = i3_trips();
        let request = |m: &str, c: Option<&str>, v: Option<&str>| DiagnoseRequest { vehicle: spec.clone(), measured_file: m.into(), calibrate_file: c.map(Into::into), validate_file: v.map(Into::into), validate_way_back: false, routes: Vec::new(), calibrated: None };
        let req = request("trip.csv", Some("cal.csv"), Some("broken.csv"));
        let out = compact_trips(&req, measured.as_bytes(), Some(cal.as_bytes()), Some(b"time_s,speed_mps,battery_power_kw\n0,0,1\n1,abc,1\n")).unwrap();
        assert_eq!(out.kind, "trip");
        // The same copies the diagnosis makes.
        let DiagnoseResponse::Trip { compact, others, .. } = diagnose(&request("trip.csv", Some("cal.csv"), None), measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        assert_eq!(serde_json::to_string(&out.compact).unwrap(), serde_json::to_string(&Some(compact)).unwrap());
        assert_eq!(serde_json::to_string(&out.others.calibrate_compact).unwrap(), serde_json::to_string(&others.calibrate_compact).unwrap());
        assert!(out.others.validate_compact.is_none());
        assert_eq!(out.others.compact_errors.len(), 1, "{:?}", out.others.compact_errors);
        let (slot, why) = &out.others.compact_errors[0];
        assert_eq!(slot, "validate");
        assert!(why.contains("broken.csv") && why.contains("line 3"), "{why}");
        // A measured file that is not a trip is named too, and is no error of the call.
        let out = compact_trips(&request("m.csv", None, None), b"time_s,speed_mps\n", None, None).unwrap();
        assert!(out.compact.is_none());
        assert_eq!(out.others.compact_errors[0].0, "measured");
        assert!(out.others.compact_errors[0].1.contains("m.csv"), "{:?}", out.others.compact_errors);
        // A component table is the page's own text: no copy, and no error.
        let out = compact_trips(&request("t.csv", None, None), b"route,quantity,measured\nudds,battery_out,1000\n", None, None).unwrap();
        assert_eq!(out.kind, "table");
        assert!(out.compact.is_none() && out.others.compact_errors.is_empty());
    }

    /// The calibration and validation trips' 1 Hz copies come with the
    /// diagnosis (the page puts them in the share link without running the
    /// model on them again), as the measured trip's does.
    #[test]
    fn the_other_trips_compact_copies_come_with_the_diagnosis() {
        let (spec, [measured, cal, val]) = i3_trips();
        let req = DiagnoseRequest { vehicle: spec.clone(), measured_file: "m.csv".into(), calibrate_file: Some("c.csv".into()), validate_file: Some("v.csv".into()), validate_way_back: false, routes: Vec::new(), calibrated: None };
        let DiagnoseResponse::Trip { compact, others, .. } = diagnose(&req, measured.as_bytes(), Some(cal.as_bytes()), Some(val.as_bytes())).unwrap() else { panic!("a trip") };
        let (c, v) = (others.calibrate_compact.unwrap(), others.validate_compact.unwrap());
        assert!(others.compact_errors.is_empty());
        assert_eq!(c.speed_cmps.len(), compact.speed_cmps.len(), "same route, same length");
        assert_ne!(c.battery_dw, compact.battery_dw, "each trip's own measurement");
        assert_ne!(v.battery_dw, c.battery_dw);
        // Each copy reads back as a trip of the same energy (to 0.1 %).
        for (k, text) in [(&c, &cal), (&v, &val)] {
            let e = |t: &crate::io::measured::MeasuredTrip| t.battery_power_w.as_ref().unwrap().iter().zip(t.time_s.windows(2)).map(|(p, w)| p * (w[1] - w[0])).sum::<f64>();
            let (a, b) = (e(&crate::io::measured::parse("copy.csv", &k.to_csv().unwrap()).unwrap()), e(&crate::io::measured::parse("orig.csv", text).unwrap()));
            assert!((a - b).abs() < 1e-3 * b.abs(), "{a} vs {b}");
        }
        // Without the other trips, no copies.
        let alone = DiagnoseRequest { calibrate_file: None, validate_file: None, ..req };
        let DiagnoseResponse::Trip { others, .. } = diagnose(&alone, measured.as_bytes(), None, None).unwrap() else { panic!("a trip") };
        assert!(others.calibrate_compact.is_none() && others.validate_compact.is_none());
    }

    /// The calibration comes back as its result, and a request with that
    /// result instead of the calibration trip (what a share link too short
    /// for the trip carries) gives the same diagnosis, calibration report
    /// included; for another vehicle it is refused by name.
    #[test]
    fn a_calibration_carried_as_its_result_diagnoses_as_its_trip() {
        let (spec, [measured, cal, _]) = i3_trips();
        let req = DiagnoseRequest { vehicle: spec.clone(), measured_file: "m.csv".into(), calibrate_file: Some("c.csv".into()), validate_file: None, validate_way_back: false, routes: Vec::new(), calibrated: None };
        let DiagnoseResponse::Trip { diagnosis: a, others, .. } = diagnose(&req, measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        let state = others.calibrated.expect("the calibration's result");
        // Through JSON, as the page and the link carry it.
        let state: crate::diagnosis::calibrated::CalibratedState = serde_json::from_str(&serde_json::to_string(&state).unwrap()).unwrap();
        let by_result = DiagnoseRequest { calibrated: Some(state.clone()), ..req.clone() };
        let DiagnoseResponse::Trip { diagnosis: b, others, .. } = diagnose(&by_result, measured.as_bytes(), None, None).unwrap() else { panic!("a trip") };
        assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
        assert!(b.calibration.is_some());
        assert_eq!(others.calibrated.as_ref(), Some(&state), "kept for the next link");
        assert!(others.calibrate_compact.is_none(), "no trip to copy");
        // Uncalibrated it is another diagnosis: the result is what carries the calibration.
        let plain = DiagnoseRequest { calibrate_file: None, ..req.clone() };
        let DiagnoseResponse::Trip { diagnosis: c, .. } = diagnose(&plain, measured.as_bytes(), None, None).unwrap() else { panic!("a trip") };
        assert_ne!(c.simulated_kj, a.simulated_kj);
        // With the trip too, the result is used for its vehicle: a deliberately
        // altered result shows it was (the trip would calibrate otherwise).
        let mut altered = state.clone();
        altered.noise_gap_pct = crate::diagnosis::BAND_MAX_PCT;
        let both = DiagnoseRequest { calibrated: Some(altered), ..req.clone() };
        let DiagnoseResponse::Trip { diagnosis: d, others, .. } = diagnose(&both, measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        assert_eq!(d.calibration.as_ref().unwrap().noise_gap_pct, state.report.noise_gap_pct, "the report is the result's");
        assert_eq!(others.calibrated.unwrap().noise_gap_pct, crate::diagnosis::BAND_MAX_PCT);
        assert!(others.calibrate_compact.is_some(), "the trip still goes into the link");
        // Another vehicle: without the trip refused, naming the file; with it calibrated again.
        let leaf_spec = crate::presets::preset("leaf-2013").unwrap();
        let leaf = DiagnoseRequest { vehicle: leaf_spec.clone(), ..by_result };
        let e = diagnose(&leaf, measured.as_bytes(), None, None).err().expect("refused").to_string();
        assert!(e.contains("c.csv (the calibration's fitted constants)") && e.contains("another vehicle"), "{e}");
        let DiagnoseResponse::Trip { others, .. } = diagnose(&leaf, measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        let leaf_v = Vehicle::from_spec(&crate::diagnosis::diagnosis_spec(&leaf_spec)).unwrap();
        assert_eq!(others.calibrated.unwrap().vehicle_key, crate::diagnosis::calibrated::vehicle_key(&leaf_v), "calibrated again for the Leaf");
    }

    /// A component table does not use the validation trip, so a broken one
    /// is no error there: the table is diagnosed, the calibration trip's copy
    /// still comes back, and the broken file's reason is given for its slot
    /// (the page tells the user why the link cannot carry it).
    #[test]
    fn a_component_table_names_a_broken_validation_file_instead_of_failing() {
        use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
        let spec = crate::presets::preset("camry-2018").unwrap();
        let car = SynthCar::from_spec(&spec).unwrap();
        let target = ecoroute_lab::check::targets(true).into_iter().next().unwrap();
        let cal = synth::generate(&car, &target, Injection::None, Noise { level: 1.0 }, 2).csv;
        let table = "route,quantity,measured_l_per_100km\nhwfet.csv,fuel_l_per_100km,6.0\nudds.csv,fuel_l_per_100km,8.5\n";
        let routes = vec![
            NamedText { name: "hwfet.csv".into(), text: include_str!("../../../routes/cycles/hwfet.csv").into() },
            NamedText { name: "udds.csv".into(), text: include_str!("../../../routes/cycles/udds.csv").into() },
        ];
        let broken = "time_s,speed_mps,fuel_rate_gps\n0,0,0.2\n1,oops,0.3\n";
        let req = DiagnoseRequest { vehicle: spec, measured_file: "table.csv".into(), calibrate_file: Some("c.csv".into()), validate_file: Some("broken.csv".into()), validate_way_back: false, routes, calibrated: None };
        let r = diagnose(&req, table.as_bytes(), Some(cal.as_bytes()), Some(broken.as_bytes())).unwrap();
        let DiagnoseResponse::Table { diagnosis, others } = r else { panic!("a table") };
        assert_eq!(diagnosis.rows.len(), 2);
        assert!(others.calibrate_compact.is_some(), "the calibration trip's copy is made");
        assert!(others.validate_compact.is_none());
        assert_eq!(others.compact_errors.len(), 1, "{:?}", others.compact_errors);
        let (slot, why) = &others.compact_errors[0];
        assert_eq!(slot, "validate");
        assert!(why.contains("broken.csv") && why.contains("line 3"), "names the file and the line: {why}");
        // The same broken file with a trip log is an error, naming it.
        let trip = synth::generate(&car, &target, Injection::None, Noise { level: 1.0 }, 1).csv;
        let e = diagnose(&req, trip.as_bytes(), Some(cal.as_bytes()), Some(broken.as_bytes())).unwrap_err().to_string();
        assert!(e.contains("broken.csv"), "{e}");
    }

    #[test]
    fn joined_trips_come_back_as_one_csv_text_and_bad_files_are_named() {
        let a = "# name: a\ntime_s,speed_mps,battery_power_kw\n0,0,1\n1,2,3\n";
        let b = "time_s,speed_mps,battery_power_kw\n5,1,2\n6,0,1\n";
        let text = join_trips(&[("a.csv", a.as_bytes()), ("b.csv", b.as_bytes())]).unwrap();
        assert!(text.starts_with("# name: a + b\n# note: 2 trips joined end to end, 1 s apart: a, b\n"), "{text}");
        let t = crate::io::measured::parse("joined.csv", &text).unwrap();
        assert_eq!(t.time_s, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(t.battery_power_w, Some(vec![1000.0, 3000.0, 2000.0, 1000.0]));
        let e = join_trips(&[("a.csv", a.as_bytes()), ("c.csv", b"time_s,speed_mps\n0,x\n")]).unwrap_err().to_string();
        assert!(e.contains("c.csv"), "{e}");
    }
}

//! `diagnose` and `pair`: reading and pairing the files is the command's;
//! the calibration rule and the diagnosis are the library's.

use super::*;

/// A measured file as text: UTF-8, or Latin-1 (as the TU Munich logs are);
/// with a GPX track of the same trip, the pair (`ecoroute::io::track`).
pub(crate) fn read_measured(path: &str, track: Option<&str>) -> Result<MeasuredTrip, Failure> {
    measured_from(path, &read_file(path)?, track)
}

pub(crate) fn read_file(path: &str) -> Result<Vec<u8>, Failure> {
    std::fs::read(path).map_err(|e| Failure::from(Error::input(path, format!("cannot read file: {e}"))))
}

/// [`read_measured`] with the log's bytes already read.
pub(crate) fn measured_from(path: &str, bytes: &[u8], track: Option<&str>) -> Result<MeasuredTrip, Failure> {
    match track {
        Some(t) => Ok(ecoroute::io::track::pair_files(path, bytes, t, &read_file(t)?)?),
        None => Ok(measured::parse_bytes(path, bytes)?),
    }
}

pub(crate) fn cmd_diagnose(a: &DiagnoseArgs) -> Result<(), Failure> {
    // The thesis form unless --model or the spec chooses one (diagnosis_spec).
    let v = vehicle_with(&a.vehicle, ecoroute::diagnosis::diagnosis_spec)?;
    let d = match diagnose_files(&v, a)? {
        Diagnosed::Calibrated(c) => {
            say!("calibrated {} on {}: gap {:+.1} % -> {:+.1} %", v.name, c.trip, shown1(c.gap_before_pct), shown1(c.gap_after_pct));
            return Ok(());
        }
        Diagnosed::Table(d) => {
            print_table(a, &v, &d);
            return Ok(());
        }
        Diagnosed::Trip(d) => *d,
    };
    if a.json {
        say!("{}", with_model(&v.model, &d));
        return Ok(());
    }
    // The sentence first; the figures it rounds follow, named.
    say!("{}.\n", d.headline);
    // The trip's own name may itself say "X on Y" (a generated log does), so
    // the vehicle is on a line of its own rather than joined to it by "on".
    let facts: String = d.facts.iter().map(|f| format!("; {f}")).collect();
    say!("trip {} ({:.1} km, {:.0} min), {}{facts}", d.trip, d.distance_m / 1000.0, d.duration_s / 60.0, d.channel.name());
    say!("  vehicle {}, model: {}", v.name, v.model.describe());
    if let Some(c) = &d.calibration {
        // Stages apply in turn: an effect fitted again acts on top of its first fit.
        let list: Vec<String> = c.effects.iter().enumerate().map(|(i, p)| format!("{} {} {}{}{}", p.name, diagnosis::magnitude_text(p.magnitude), p.unit, if p.at_bound { " (at bound)" } else { "" }, if c.effects[..i].iter().any(|q| q.name == p.name) { " on top of the first" } else { "" })).collect();
        let closing = c.closing_w.map_or(String::new(), |w| format!(", its mean power error kept as {w:+.0} W"));
        say!("  calibrated on {}: {}{closing} (gap {:+.1} % -> {:+.1} %)", c.trip, if list.is_empty() { "no change".to_string() } else { list.join(", ") }, shown1(c.gap_before_pct), shown1(c.gap_after_pct));
        if let Some(sh) = &c.shaft_effects {
            let list: Vec<String> = sh.iter().map(|p| format!("{} {} {}", p.name, diagnosis::magnitude_text(p.magnitude), p.unit)).collect();
            say!("  for the split at the motor shaft (its torque): {}", list.join(", "));
        }
        for n in &c.notes {
            say!("    calibration trip: {n}");
        }
    }
    // The sentence's "more than predicted" is on the model's energy; the gap is on the measured.
    let on_model = if d.simulated_kj.abs() > 0.0 { format!(" ({:+.0} % on the model's)", 100.0 * (d.measured_kj - d.simulated_kj) / d.simulated_kj.abs()) } else { String::new() };
    say!("  measured {:.0} kJ, model {:.0} kJ{on_model}: gap {:+.1} % (measured − model)/measured", d.measured_kj, d.simulated_kj, shown1(d.gap_before_pct));
    say!("\n  where the gap is (share of it, %):");
    let mut last = String::new();
    for s in &d.where_ {
        if s.group != last {
            say!("   {}:", s.group);
            last = s.group.clone();
        }
        say!("     {:<24} {:>7.0} s  measured {:>9.1} kJ  model {:>9.1} kJ  share {:>+7.1} %  gap {:>+8.1} -> {:>+8.1} kJ held out", s.regime, s.time_s, s.measured_kj, s.simulated_kj, s.gap_share_pct, s.residual_kj, s.residual_after_heldout_kj);
    }
    if let Some(s) = &d.shaft {
        say!("\n  split at the motor shaft (the log's motor torque):");
        say!("   road side, {}: measured {:.0} kJ, model {:.0} kJ, gap {:+.1} % -> {:+.1} % held out; {}: {}", s.road.compared, s.road.measured_kj, s.road.simulated_kj, shown1(s.road.gap_before_pct), shown1(s.road.gap_after_pct), s.road.verdict, s.road.verdict_reason);
        say!("   powertrain side, {} on the measured shaft power: measured {:.0} kJ, model {:.0} kJ, gap {:+.1} % -> {:+.1} % held out; {}: {}", s.powertrain.compared, s.powertrain.measured_kj, s.powertrain.simulated_kj, shown1(s.powertrain.gap_before_pct), shown1(s.powertrain.gap_after_pct), s.powertrain.verdict, s.powertrain.verdict_reason);
        say!("   of the battery gap: road side {:+.0} kJ, powertrain side {:+.0} kJ", s.road_part_kj, s.powertrain_part_kj);
    }
    // With the verdict from the split, the candidates below are another fit:
    // the whole gap's, without the split.
    let behind_shaft = d.verdict_behind_shaft;
    print_verdict(if behind_shaft { "candidates for the whole gap, without the split (best first)" } else { "candidates (best first)" }, d.verdict.as_str(), &d.verdict_reason, &d.effects);
    if let Some(h) = &d.verdict_hint {
        say!("  to tell them apart: {h}{}", if d.verdict_hint_way_back { " (--validate FILE --way-back)" } else { "" });
    }
    if !d.verdict_params.is_empty() {
        say!("  fitted: {}", d.verdict_params.iter().zip(&d.verdict_params_where).map(|(p, w)| format!("{} {} ({w})", p.name, p.text())).collect::<Vec<_>>().join(", "));
    }
    let with = if behind_shaft { "with the verdict's fits on both sides of the motor shaft" } else { "with the verdict's fit" };
    say!("  whole-trip gap on held-out windows: {:+.1} % -> {:+.1} % {with}", shown1(d.gap_before_pct), shown1(d.gap_after_pct));
    if let Some(val) = &d.validation {
        say!("  on {}: gap {:+.1} % -> {:+.1} % with the fitted effect", val.trip, shown1(val.gap_before_pct), shown1(val.gap_after_pct));
        say!("     {}", val.carry_text);
        if let Some(j) = &val.out_and_back {
            say!("     {}", j.text);
        }
        if let Some(j) = &val.out_and_back_at_shaft {
            say!("     at the motor shaft (the logged torque against the model's road side), {}", j.text);
        }
        for s in &val.by_regime {
            say!("     {:<24} {:>7.0} s  gap {:>+8.1} -> {:>+8.1} kJ", s.regime, s.time_s, s.residual_kj, s.residual_after_kj);
        }
    }
    for n in &d.notes {
        say!("  note: {n}");
    }
    Ok(())
}

pub(crate) fn print_table(a: &DiagnoseArgs, v: &Vehicle, d: &table::TableDiagnosis) {
    let path = a.measured.as_deref().unwrap_or_default();
    if a.json {
        say!("{}", with_model(&v.model, d));
        return;
    }
    say!("{}.\n", d.headline);
    say!("table {}: {} values, {} folds", path, d.rows.len(), d.n_folds);
    say!("  vehicle {}, model: {}", v.name, v.model.describe());
    say!("  {:<24} {:<20} {:>9} {:>10} {:>10} {:>8} {:>10} {:>8}", "route", "quantity", "unit", "measured", "model", "gap %", "corrected", "gap %");
    for r in &d.rows {
        say!("  {:<24} {:<20} {:>9} {:>10.3} {:>10.3} {:>+8.1} {:>10.3} {:>+8.1}", r.route.chars().take(24).collect::<String>(), r.quantity, r.unit, r.measured, r.simulated, r.gap_pct, r.corrected, r.gap_after_pct);
    }
    print_verdict("candidates (best first)", d.verdict.as_str(), &d.verdict_reason, &d.effects);
    if a.validate.is_some() {
        say!("  note: a component table is diagnosed on its own rows: the --validate trip is not used");
    }
}

// The command's diagnosis: reading and pairing the files is the command's;
// the calibration rule and the diagnosis are the library's
// (`api::calibration`, `api::diagnose_table`, `api::diagnose_trip`), the same as the page's.

/// What `diagnose` found.
pub(crate) enum Diagnosed {
    /// `--calibrate FILE... --save-calibration SAVED` without `--measured`:
    /// the calibration only (saved).
    Calibrated(diagnosis::Calibration),
    /// `--measured` was a component measurement (`route,quantity,measured`).
    Table(Box<table::TableDiagnosis>),
    /// `--measured` was a trip log.
    Trip(Box<diagnosis::Diagnosis>),
}

/// The diagnosis `diagnose`'s arguments ask for, on the vehicle `v`
/// (`diagnosis_spec` applied): the arguments checked together, the
/// calibration fitted (and saved) or read, then the measured file read and
/// diagnosed as a component table or as a trip.
pub(crate) fn diagnose_files(v: &Vehicle, a: &DiagnoseArgs) -> Result<Diagnosed, Failure> {
    if a.measured.is_none() && (a.save_calibration.is_none() || a.calibrate.is_empty()) {
        return Err(Failure::Usage("diagnose needs --measured FILE (or --calibrate FILE... with --save-calibration SAVED, to calibrate only)".into()));
    }
    if a.save_calibration.is_some() && a.calibrate.is_empty() {
        return Err(Failure::Usage("--save-calibration SAVED writes what --calibrate FILE... fits: give --calibrate too".into()));
    }
    if a.validate_track.is_some() && a.validate.is_none() {
        return Err(Failure::Usage("--validate-track pairs a GPX track with the --validate log: give --validate FILE too".into()));
    }
    if a.way_back && a.validate.is_none() {
        return Err(Failure::Usage("--way-back says the --validate trip is the same road driven the other way: give --validate FILE too".into()));
    }
    if !a.calibrate_track.is_empty() && a.calibrate_track.len() != a.calibrate.len() {
        return Err(Failure::Usage(format!(
            "--calibrate-track pairs a GPX track with each --calibrate log, in order: {} for {}; give one --calibrate FILE per --calibrate-track",
            ecoroute::io::plural(a.calibrate_track.len(), "track", "tracks"),
            ecoroute::io::plural(a.calibrate.len(), "log", "logs")
        )));
    }
    // The page's rule (`api::calibration`): a saved calibration fitted for
    // this vehicle is used as it is; for another vehicle the --calibrate
    // trips, when given, are calibrated on again.
    let cal_trip = if a.calibrate.is_empty() {
        None
    } else {
        let trips = a.calibrate.iter().enumerate().map(|(k, c)| read_measured(c, a.calibrate_track.get(k).map(String::as_str))).collect::<Result<Vec<_>, _>>()?;
        Some(diagnosis::trip::join_for_calibration(&trips)?)
    };
    let saved = match &a.calibration {
        Some(saved) => {
            let text = read(saved)?;
            let state: diagnosis::calibrated::CalibratedState = serde_json::from_str(&text).map_err(|e| Error::line(saved, e.line(), format!("not a saved calibration (as --save-calibration writes it): {e}")))?;
            Some((state, saved.as_str()))
        }
        None => None,
    };
    let cal = ecoroute::api::calibration(v, cal_trip.as_ref(), saved.as_ref().map(|(s, f)| (s, *f)))?;
    if let (Some(out), Some(state), Some(report)) = (&a.save_calibration, &cal.state, &cal.report) {
        std::fs::write(out, serde_json::to_string_pretty(state).expect("serializable") + "\n").map_err(|e| Error::input(out, format!("cannot write the calibration: {e}")))?;
        // On stderr: with --json, stdout is the diagnosis alone.
        eprintln!("ecoroute: calibration on {} saved to {out} (for {})", report.trip, v.name);
    }
    let Some(path) = a.measured.as_deref() else {
        return Ok(Diagnosed::Calibrated(cal.report.expect("calibrated above")));
    };
    let bytes = read_file(path)?;
    let text = measured::text_from_bytes(&bytes).0;
    if a.track.is_none() && table::looks_like_table(&text) {
        // The table's routes are files next to it; the --validate trip is not read.
        let dir = std::path::Path::new(path).parent().map(|d| d.to_path_buf()).unwrap_or_default();
        let mut resolve = |name: &str| -> ecoroute::Result<Route> {
            let p = dir.join(name);
            let p = p.to_string_lossy().to_string();
            let t = std::fs::read_to_string(&p).map_err(|e| Error::input(&p, format!("cannot read file: {e}")))?;
            Ok(ecoroute::api::parse_route_file(&p, &t)?.route)
        };
        return Ok(Diagnosed::Table(Box::new(ecoroute::api::diagnose_table(&cal, path, &text, &mut resolve)?)));
    }
    let trip = measured_from(path, &bytes, a.track.as_deref())?;
    let other = a.validate.as_deref().map(|p| read_measured(p, a.validate_track.as_deref())).transpose()?;
    Ok(Diagnosed::Trip(Box::new(ecoroute::api::diagnose_trip(&cal, &trip, other.as_ref(), a.way_back)?)))
}


/// A diagnosis report as pretty JSON with a top-level `model` (the form it
/// was diagnosed in, [`Model::describe`]) next to its own keys.
pub(crate) fn with_model(model: &Model, report: &impl serde::Serialize) -> String {
    let mut v = serde_json::to_value(report).expect("serializable");
    if let Some(m) = v.as_object_mut() {
        m.insert("model".into(), model.describe().into());
    }
    serde_json::to_string_pretty(&v).expect("serializable")
}

/// Writes the measured-trip CSV a log + GPX track pair makes (what
/// `diagnose --measured LOG --track GPX` diagnoses), to inspect or keep.
pub(crate) fn cmd_pair(a: &PairArgs) -> Result<(), Failure> {
    let (Some(log), Some(_)) = (&a.measured, &a.track) else {
        return Err(Failure::Usage("pair needs --measured LOG and --track GPX".into()));
    };
    let trip = read_measured(log, a.track.as_deref())?;
    write_stdout(&[&trip.to_csv(&trip.notes)])
}

pub(crate) fn print_verdict(heading: &str, verdict: &str, reason: &str, effects: &[diagnosis::EffectReport]) {
    say!("\n  {heading}:");
    // Each parameter with its own unit: a pair's second one has another.
    say!("   {:<38} {:>10} {:>12} {:>8}  {}", "effect", "held-out", "gap after %", "z", "magnitude");
    for e in effects.iter().take(8) {
        let mag: Vec<String> = e.params.iter().map(|p| p.text()).collect();
        let flag = if e.at_bound { " (at bound)" } else { "" };
        let z = e.heldout_z.map_or("–".to_string(), |z| format!("{z:.1}"));
        say!("   {:<38} {:>9.0}% {:>+12.1} {z:>8}  {}", format!("{}{flag}", e.name), e.fit_improvement_pct, e.heldout_gap_after_pct, mag.join("; "));
    }
    say!("\n  verdict: {verdict}: {reason}");
}

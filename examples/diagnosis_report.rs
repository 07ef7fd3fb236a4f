//! Writes the figures of docs/diagnosis.md: the withheld-effect check on
//! synthetic trips and the diagnosis of every real measured trip and thesis
//! measurement. Run: `cargo run --release --example diagnosis_report > target/diagnosis-figures.md`
//! (the measured trips are read from ../shared/reference/measured when present).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use ecoroute::diagnosis::{self, table, Adjusted};
use ecoroute::io::measured;
use ecoroute::{presets, Route, Vehicle};

fn vehicle(id: &str) -> Vehicle {
    Vehicle::from_spec(&ecoroute::diagnosis::diagnosis_spec(&presets::preset(id).unwrap())).unwrap()
}

fn trip(p: &Path) -> measured::MeasuredTrip {
    let bytes = std::fs::read(p).unwrap();
    measured::parse_bytes(&p.to_string_lossy(), &bytes).unwrap()
}

fn logged_hvac_kw(p: &Path) -> f64 {
    // Ground truth only: read here, never given to the diagnosis.
    let (text, _) = measured::text_from_bytes(&std::fs::read(p).unwrap());
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(';').collect();
    let ih = header.iter().position(|h| h.starts_with("Heating Power CAN")).unwrap();
    let ia = header.iter().position(|h| h.starts_with("AirCon Power")).unwrap();
    let (mut s, mut n) = (0.0, 0usize);
    for l in lines {
        let c: Vec<&str> = l.split(';').collect();
        if c.len() <= ih.max(ia) {
            continue;
        }
        let f = |x: &str| x.trim().parse::<f64>().unwrap_or(0.0);
        s += f(c[ih]) + f(c[ia]);
        n += 1;
    }
    s / n.max(1) as f64
}

fn effect_of(d: &diagnosis::Diagnosis, name: &str) -> Option<f64> {
    d.verdict_params.iter().find(|p| p.name == name).map(|p| p.magnitude)
}

/// The split at the motor shaft, as a cell.
fn split_text(d: &diagnosis::Diagnosis) -> String {
    d.shaft.as_ref().map_or("–".into(), |s| {
        format!("road {:+.0} kJ ({}, {:+.1} % at the shaft) · powertrain {:+.0} kJ ({})", s.road_part_kj, s.road.verdict, s.road.gap_before_pct, s.powertrain_part_kj, s.powertrain.verdict)
    })
}

fn cal_text(c: &diagnosis::Calibration) -> String {
    let l: Vec<String> = c.effects.iter().map(|p| format!("{} {:.3}", p.name, p.magnitude)).collect();
    let d = match (c.discrepancy_gain_pct, c.closing_w) {
        (Some(g), _) => format!(", discrepancy term: held-out error −{g:.1} %"),
        (None, Some(w)) => format!(", mean power error kept: {w:+.0} W"),
        _ => String::new(),
    };
    let s = c.shaft_effects.as_ref().map_or(String::new(), |s| format!("; at the shaft: {}", s.iter().map(|p| format!("{} {:.3}", p.name, p.magnitude)).collect::<Vec<_>>().join(", ")));
    format!("{} (own gap {:+.1} % → {:+.1} %{d}, noise band ±{:.1} %){s}", l.join(", "), c.gap_before_pct, c.gap_after_pct, c.noise_gap_pct)
}

fn main() {
    let mut out = String::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // 1. The withheld-effect check.
    let r = ecoroute_lab::check::run(&["i3-2014", "camry-2018"], 1.0, false).unwrap();
    writeln!(out, "## Withheld-effect check (noise level 1, {} trips)\n", r.cases.len()).unwrap();
    for c in &r.calibrations {
        writeln!(out, "- calibration on {}: {}", c.trip, cal_text(c)).unwrap();
    }
    writeln!(out, "\n{}", r.confusion_markdown()).unwrap();
    writeln!(out, "| figure | value | target |\n|---|---|---|").unwrap();
    writeln!(out, "| effect identified | {:.1} % | ≥ 90 % |", r.identification_pct).unwrap();
    writeln!(out, "| `none` on no-effect trips | {:.1} % | ≥ 90 % |", r.none_pct).unwrap();
    writeln!(out, "| median magnitude error (identified) | {:.1} % | ≤ 20 % |", r.median_magnitude_error_pct).unwrap();
    writeln!(out, "| median held-out gap before → after | {:.2} % → {:.2} % | |", r.median_gap_before_pct, r.median_gap_after_pct).unwrap();
    writeln!(out, "| median ratio after / before | {:.3} | ≤ 0.333 |", r.median_gap_ratio).unwrap();
    writeln!(out, "| identified among the {} trips whose effect exceeds their noise band | {:.1} % | (not a target) |", r.above_band_n, r.above_band_identification_pct).unwrap();
    writeln!(out, "| the effect is the verdict or one of its ties | {:.1} % | (not a target) |", r.identified_or_tied_pct).unwrap();
    // Per vehicle and per effect.
    writeln!(out, "\n| vehicle | injected | trips | identified | median magnitude error | median gap before → after |\n|---|---|---|---|---|---|").unwrap();
    let mut keys: Vec<(String, String)> = r.cases.iter().map(|c| (c.vehicle.clone(), c.injected.to_string())).collect();
    keys.sort();
    keys.dedup();
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        if v.is_empty() { f64::NAN } else { v[v.len() / 2] }
    };
    for (veh, inj) in &keys {
        let cs: Vec<_> = r.cases.iter().filter(|c| &c.vehicle == veh && &c.injected == inj).collect();
        let ok = cs.iter().filter(|c| c.identified == c.injected).count();
        let me = median(cs.iter().filter_map(|c| c.magnitude_error_pct).collect());
        let gb = median(cs.iter().map(|c| c.gap_before_pct.abs()).collect());
        let ga = median(cs.iter().map(|c| c.gap_after_pct.abs()).collect());
        writeln!(out, "| {veh} | {inj} | {} | {ok} ({:.0} %) | {} | {gb:.1} % → {ga:.1} % |", cs.len(), 100.0 * ok as f64 / cs.len() as f64, if me.is_nan() { "–".into() } else { format!("{me:.1} %") }).unwrap();
    }
    writeln!(out, "\n| vehicle | route | trips with an effect | identified |\n|---|---|---|---|").unwrap();
    let mut rk: Vec<(String, String)> = r.cases.iter().map(|c| (c.vehicle.clone(), c.route.clone())).collect();
    rk.sort();
    rk.dedup();
    for (veh, route) in &rk {
        let cs: Vec<_> = r.cases.iter().filter(|c| &c.vehicle == veh && &c.route == route && c.injected != "none").collect();
        let ok = cs.iter().filter(|c| c.identified == c.injected).count();
        writeln!(out, "| {veh} | {route} | {} | {ok} ({:.0} %) |", cs.len(), 100.0 * ok as f64 / cs.len().max(1) as f64).unwrap();
    }

    // 2. Real trips.
    let measured_dir = root.join("../shared/reference/measured");
    let i3 = measured_dir.join("bmw_i3_tum/trips");
    if i3.is_dir() {
        let v = vehicle("i3-2014");
        let summer = ["TripA15", "TripA16", "TripA22", "TripA26"];
        let hvac = ["TripA07", "TripB16", "TripB17", "TripB23", "TripB26"];
        let path = |t: &str| i3.join(format!("{t}.csv"));
        writeln!(out, "\n## BMW i3, TU Munich trips (preset i3-2014)\n").unwrap();
        writeln!(out, "Uncalibrated: the model as the thesis has it.\n\n| trip | measured kJ | model kJ | gap | verdict |\n|---|---|---|---|---|").unwrap();
        for t in summer.iter().chain(hvac.iter()) {
            let d = diagnosis::diagnose(&Adjusted::new(&v), &trip(&path(t)), None).unwrap();
            writeln!(out, "| {t} | {:.0} | {:.0} | {:+.1} % | {} |", d.measured_kj, d.simulated_kj, d.gap_before_pct, d.verdict).unwrap();
        }
        writeln!(out, "\nCalibrated on one summer trip without HVAC, gap on the other summer trips (target: < 5 %):\n").unwrap();
        writeln!(out, "| calibrated on | calibration | {} |\n|---|---|{}", summer.join(" | "), "---|".repeat(summer.len())).unwrap();
        let mut cals = Vec::new();
        for c in summer {
            let (adj, cal) = diagnosis::calibrate(&v, &trip(&path(c))).unwrap();
            let mut cells = Vec::new();
            for t in summer {
                if t == c {
                    cells.push("–".to_string());
                    continue;
                }
                let d = diagnosis::diagnose(&adj, &trip(&path(t)), None).unwrap();
                cells.push(format!("{:+.1} % ({})", d.gap_before_pct, split_text(&d)));
            }
            writeln!(out, "| {c} | {} | {} |", cal_text(&cal), cells.join(" | ")).unwrap();
            cals.push((c.to_string(), adj));
        }
        // Not the target (which calibrates on one trip only): each summer trip
        // from the other three joined, and all four joined for the HVAC trips.
        writeln!(out, "\nCalibrated on the other three summer trips joined (`--calibrate` given three times; not the target, which allows one):\n").unwrap();
        writeln!(out, "| trip | calibration on the other three | gap |\n|---|---|---|").unwrap();
        for t in summer {
            let others: Vec<_> = summer.iter().filter(|c| **c != t).map(|c| trip(&path(c))).collect();
            let (adj, cal) = diagnosis::calibrate(&v, &diagnosis::trip::join_for_calibration(&others).unwrap()).unwrap();
            let d = diagnosis::diagnose(&adj, &trip(&path(t)), None).unwrap();
            writeln!(out, "| {t} | {} | {:+.1} % ({}) |", cal_text(&cal), d.gap_before_pct, d.verdict).unwrap();
        }
        let all: Vec<_> = summer.iter().map(|c| trip(&path(c))).collect();
        let (adj, cal) = diagnosis::calibrate(&v, &diagnosis::trip::join_for_calibration(&all).unwrap()).unwrap();
        writeln!(out, "\nAll four summer trips joined: {}\n", cal_text(&cal)).unwrap();
        cals.push(("all four".to_string(), adj));
        writeln!(out, "\nTrips with HVAC, diagnosed with the vehicle calibrated on each summer trip and on all four joined; the logged heating + A/C power (never an input) is the ground truth (target: `accessory_power` within 25 %):\n").unwrap();
        writeln!(out, "| trip | logged HVAC kW | calibrated on | gap | verdict | accessory_power fitted kW | error | split at the motor shaft | whole-gap model with accessory_power |\n|---|---|---|---|---|---|---|---|---|").unwrap();
        for t in hvac {
            let truth = logged_hvac_kw(&path(t));
            for (c, adj) in &cals {
                let d = diagnosis::diagnose(adj, &trip(&path(t)), None).unwrap();
                let fitted = effect_of(&d, "accessory_power").map(|w| w / 1000.0);
                let alt = d.effects.iter().find(|e| e.params.iter().any(|p| p.name == "accessory_power")).map(|e| {
                    let w = e.params.iter().find(|p| p.name == "accessory_power").map_or(0.0, |p| p.magnitude) / 1000.0;
                    format!("{}: {w:.2} kW ({:+.0} %)", e.name, 100.0 * (w - truth) / truth)
                });
                writeln!(
                    out,
                    "| {t} | {truth:.2} | {c} | {:+.1} % | {} | {} | {} | {} | {} |",
                    d.gap_before_pct,
                    if d.verdict_effects.len() > 1 { format!("{} ({})", d.verdict, d.verdict_effects.iter().map(|e| e.name()).collect::<Vec<_>>().join("+")) } else { d.verdict.to_string() },
                    fitted.map_or("–".into(), |f| format!("{f:.2}")),
                    fitted.map_or("–".into(), |f| format!("{:+.0} %", 100.0 * (f - truth) / truth)),
                    split_text(&d),
                    alt.unwrap_or_else(|| "–".into())
                )
                .unwrap();
            }
        }
    } else {
        writeln!(out, "\n(BMW i3 trips not found at {})", i3.display()).unwrap();
    }
    let anl = measured_dir.join("anl_d3_2018_toyota_camry");
    if anl.is_dir() {
        let v = vehicle("camry-2018");
        let files = [("61811012 Test Data.txt", "UDDS hot start"), ("61811013 Test Data.txt", "2×HWFET")];
        writeln!(out, "\n## 2018 Toyota Camry, ANL D3 dynamometer tests (preset camry-2018)\n").unwrap();
        writeln!(out, "| test | calibrated on | measured kJ | model kJ | gap | verdict | gap after (held out) |\n|---|---|---|---|---|---|---|").unwrap();
        for (f, what) in files {
            let d = diagnosis::diagnose(&Adjusted::new(&v), &trip(&anl.join(f)), None).unwrap();
            writeln!(out, "| {what} | – | {:.0} | {:.0} | {:+.1} % | {} | {:+.1} % |", d.measured_kj, d.simulated_kj, d.gap_before_pct, d.verdict, d.gap_after_pct).unwrap();
        }
        for (i, (f, what)) in files.iter().enumerate() {
            let (cf, cw) = files[1 - i];
            let (adj, cal) = diagnosis::calibrate(&v, &trip(&anl.join(cf))).unwrap();
            let d = diagnosis::diagnose(&adj, &trip(&anl.join(f)), None).unwrap();
            writeln!(out, "| {what} | {cw}: {} | {:.0} | {:.0} | {:+.1} % | {} | {:+.1} % |", cal_text(&cal), d.measured_kj, d.simulated_kj, d.gap_before_pct, d.verdict, d.gap_after_pct).unwrap();
        }
    }
    // 3. The thesis' measured tables.
    writeln!(out, "\n## The thesis' measured tables (uncalibrated presets)\n").unwrap();
    let tdir = root.join("routes/measured/thesis");
    for (id, f) in [("leaf-2013", "leaf-2013-tables-4-1-4-2.csv"), ("fusion-2012", "fusion-2012-table-4-8.csv"), ("sonata-2013", "sonata-2013-table-4-8.csv"), ("chrysler300-2012", "chrysler300-2012-table-4-8.csv")] {
        let p = tdir.join(f);
        let text = std::fs::read_to_string(&p).unwrap();
        let dir: PathBuf = p.parent().unwrap().to_path_buf();
        let mut resolve = |name: &str| -> ecoroute::Result<Route> {
            let q = dir.join(name);
            let t = std::fs::read_to_string(&q).unwrap();
            Ok(ecoroute::api::parse_route_file(&q.to_string_lossy(), &t)?.route)
        };
        let (routes, rows) = table::parse_table(f, &text, &mut resolve).unwrap();
        let v = vehicle(id);
        let data = table::TableData::new(f, &v, routes, rows).unwrap();
        let d = table::diagnose_table(f, &Adjusted::new(&v), &data);
        writeln!(out, "### {id} ({f})\n\nverdict: **{}** — {}\n", d.verdict, d.verdict_reason).unwrap();
        writeln!(out, "| route | quantity | unit | measured | model | gap | corrected | gap after |\n|---|---|---|---|---|---|---|---|").unwrap();
        for row in &d.rows {
            writeln!(out, "| {} | {} | {} | {:.3} | {:.3} | {:+.1} % | {:.3} | {:+.1} % |", row.route, row.quantity, row.unit, row.measured, row.simulated, row.gap_pct, row.corrected, row.gap_after_pct).unwrap();
        }
        writeln!(out, "\n| candidate | magnitude | held-out improvement | gap after |\n|---|---|---|---|").unwrap();
        for e in d.effects.iter().take(5) {
            let m: Vec<String> = e.params.iter().map(|p| format!("{} {:.3} ± {:.3} {}", p.name, p.magnitude, p.uncertainty, p.unit)).collect();
            writeln!(out, "| {}{} | {} | {:.0} % | {:+.1} % |", e.name, if e.at_bound { " (at bound)" } else { "" }, m.join("; "), e.fit_improvement_pct, e.heldout_gap_after_pct).unwrap();
        }
        writeln!(out).unwrap();
    }
    print!("{out}");
}

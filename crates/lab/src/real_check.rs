//! The diagnosis judged on real trips (docs/diagnosis.md, "On real trips").
//!
//! The shared TU Munich i3 trips (`../shared/reference/measured/bmw_i3_tum`)
//! are cross-validated: the car is calibrated on some trips (joined, as a
//! user calibrates on several) and the others are diagnosed, so no trip is
//! ever diagnosed against a calibration it took part in.
//! - **Effect-free**: each summer trip without HVAC, calibrated on the
//!   other three; the answer is `none`.
//! - **Semi-synthetic**: the same held-out trips with one effect added by
//!   `ecoroute-synth::inject` (physics of its own, not the model's), to the
//!   battery power and, for a road effect, to the logged torque.
//! - **Real HVAC**: the trips with logged heating or A/C (not an input to
//!   the diagnosis), calibrated on each three of the summer trips and on
//!   all four; the answer is `accessory_power` of about the logged power.

use std::path::{Path, PathBuf};

use ecoroute_diagnosis::{self as diagnosis, Adjusted, Diagnosis};

use crate::error::{Error, Result};
use crate::io::measured::{self, MeasuredTrip};
use crate::synth::inject::{self, Added};
use crate::vehicle::Vehicle;

/// The summer trips without HVAC (below 0.2 kW logged).
pub const BASE_TRIPS: [&str; 4] = ["TripA15", "TripA16", "TripA22", "TripA26"];
/// The trips with heating or A/C.
pub const HVAC_TRIPS: [&str; 5] = ["TripA07", "TripB16", "TripB17", "TripB23", "TripB26"];

/// The effects added to the effect-free trips, as issue 26 sizes them.
pub const ADDED: [Added; 6] = [Added::Payload(250.0), Added::Headwind(6.0), Added::Drag(1.5), Added::Tyres(1.35), Added::Load(1500.0), Added::Regen(0.5)];

/// A real HVAC trip is identified when named `accessory_power` within
/// this share of the logged power plus [`HVAC_SLACK_W`].
pub const HVAC_TOLERANCE: f64 = 0.30;
pub const HVAC_SLACK_W: f64 = 200.0;
/// An added effect is identified when named with its size within this
/// share (the size: kg, m/s, W, or the change of a factor from 1).
pub const ADDED_TOLERANCE: f64 = 0.35;

/// One diagnosed trip.
#[derive(Debug, Clone)]
pub struct RealCase {
    pub kind: &'static str,
    pub trip: String,
    pub calibrated_on: Vec<String>,
    /// The effect's name the answer should be (`none` for effect-free).
    pub truth: &'static str,
    /// Its size (W, kg, m/s or the change of a factor), if any.
    pub truth_size: Option<f64>,
    pub verdict: String,
    pub ties: Vec<String>,
    /// The fitted size of the truth's effect, when the verdict names it.
    pub fitted_size: Option<f64>,
    pub gap_before_pct: f64,
    pub gap_after_pct: f64,
    pub band_pct: f64,
    pub mean_ambient_c: Option<f64>,
    /// The best candidates: name, magnitudes, held-out gap after, score
    /// relative to the model as it is.
    pub candidates: Vec<(String, String, f64, f64)>,
    pub reason: String,
}

impl RealCase {
    /// Named as the verdict (not a tie) with its size within the tolerance.
    pub fn identified(&self) -> bool {
        if self.verdict != self.truth {
            return false;
        }
        match (self.truth_size, self.fitted_size) {
            (None, _) => true,
            (Some(t), Some(f)) if self.kind == "hvac" => (f - t).abs() <= HVAC_TOLERANCE * t + HVAC_SLACK_W,
            (Some(t), Some(f)) => (f - t).abs() <= ADDED_TOLERANCE * t.abs(),
            _ => false,
        }
    }

    /// The truth is among the ties (with a verdict that is another effect).
    pub fn tied(&self) -> bool {
        self.verdict != self.truth && self.ties.iter().any(|t| t == self.truth)
    }

    /// Relative error of the fitted size, %.
    pub fn size_error_pct(&self) -> Option<f64> {
        let (t, f) = (self.truth_size?, self.fitted_size?);
        Some(100.0 * (f - t) / t.abs().max(1e-9))
    }
}

/// The folder of the shared i3 trips, from the workspace.
pub fn default_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/reference/measured/bmw_i3_tum/trips")
}

fn read(dir: &Path, name: &str) -> Result<(MeasuredTrip, f64)> {
    let path = dir.join(format!("{name}.csv"));
    let file = path.display().to_string();
    let bytes = std::fs::read(&path).map_err(|e| Error::input(&file, format!("cannot read: {e}")))?;
    let trip = measured::parse_bytes(&file, &bytes)?;
    Ok((trip, logged_hvac_w(&bytes)))
}

/// The mean logged heating + A/C power of a TUM log, W (its "Heating Power
/// CAN [kW]" and "AirCon Power [kW]" columns; the diagnosis never reads them).
pub fn logged_hvac_w(bytes: &[u8]) -> f64 {
    let (text, _) = measured::text_from_bytes(bytes);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(';').collect();
    let col = |name: &str| header.iter().position(|h| h.trim() == name);
    let (Some(h), Some(a)) = (col("Heating Power CAN [kW]"), col("AirCon Power [kW]")) else { return 0.0 };
    let (mut sum, mut n) = (0.0, 0usize);
    for line in lines {
        let cells: Vec<&str> = line.split(';').collect();
        if let (Some(x), Some(y)) = (cells.get(h).and_then(|c| c.trim().parse::<f64>().ok()), cells.get(a).and_then(|c| c.trim().parse::<f64>().ok())) {
            sum += x + y;
            n += 1;
        }
    }
    1000.0 * sum / n.max(1) as f64
}

fn calibrate(v: &Vehicle, trips: &[&MeasuredTrip]) -> Result<Adjusted> {
    let joined = diagnosis::trip::join_for_calibration(&trips.iter().map(|t| (*t).clone()).collect::<Vec<_>>())?;
    Ok(diagnosis::calibrate(v, &joined)?.0)
}

/// The log with an effect added (`inject::add`), as a measured trip.
pub fn with_added(trip: &MeasuredTrip, effect: Added, torque_too: bool) -> MeasuredTrip {
    let log = inject::Log {
        time_s: trip.time_s.clone(),
        speed_mps: trip.speed_mps.clone(),
        elevation_m: trip.elevation_m.clone(),
        ambient_c: trip.ambient_c.clone(),
        battery_w: trip.battery_power_w.clone().unwrap_or_else(|| vec![0.0; trip.time_s.len()]),
        motor_torque_nm: trip.motor_torque_nm.clone(),
    };
    let out = inject::add(&log, &inject::I3_2014, effect, torque_too);
    let mut t = trip.clone();
    t.battery_power_w = Some(out.battery_w);
    t.motor_torque_nm = out.motor_torque_nm;
    t
}

/// The size the diagnosis reports for an added effect, in its units, and
/// the fitted one read back the same way.
fn added_size(effect: Added) -> f64 {
    match effect {
        Added::Load(w) => w,
        Added::Payload(kg) => kg,
        Added::Headwind(w) => w,
        Added::Drag(k) | Added::Tyres(k) => k - 1.0,
        Added::Regen(k) => 1.0 - k,
    }
}

fn fitted_size(d: &Diagnosis, adj: &Adjusted, truth: &str) -> Option<f64> {
    if d.verdict != truth {
        return None;
    }
    let p = d.verdict_params.iter().find(|p| p.name == truth)?;
    // A fraction is set, not scaled: its change is from the vehicle it was
    // fitted on (the split's own, when the split gave the verdict).
    let fitted_on = if d.verdict_reason.starts_with("split at the motor shaft") { adj.shaft.as_deref().unwrap_or(adj) } else { adj };
    Some(match truth {
        "aero_drag" | "rolling_resistance" => p.magnitude - 1.0,
        "regen_fraction" => 1.0 - p.magnitude / fitted_on.vehicle.regen.as_ref().map_or(1.0, |r| r.fraction).max(1e-9),
        _ => p.magnitude,
    })
}

fn case(kind: &'static str, d: &Diagnosis, adj: &Adjusted, cal: &[&str], truth: &'static str, truth_size: Option<f64>) -> RealCase {
    RealCase {
        kind,
        trip: d.trip.clone(),
        calibrated_on: cal.iter().map(|s| s.to_string()).collect(),
        truth,
        truth_size,
        verdict: d.verdict.to_string(),
        ties: d.verdict_ties.iter().map(|e| e.name().to_string()).collect(),
        fitted_size: fitted_size(d, adj, truth),
        gap_before_pct: d.gap_before_pct,
        gap_after_pct: d.gap_after_pct,
        band_pct: d.noise_band_pct,
        mean_ambient_c: d.mean_ambient_c,
        candidates: d.effects.iter().take(6).map(|e| (e.name.clone(), e.params.iter().map(|p| format!("{:.3}", p.magnitude)).collect::<Vec<_>>().join("; "), e.heldout_gap_after_pct, e.score_rel)).collect(),
        reason: d.verdict_reason.clone(),
    }
}

/// What the logs carry of the motor torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Torque {
    /// As logged; an added road effect moves it as it would a real car's.
    Moves,
    /// As logged; an added effect changes the battery power alone.
    Unchanged,
    /// Left out of every trip (a log without it: the whole-gap diagnosis).
    Absent,
}

/// Every case of the check: effect-free and semi-synthetic trips with each
/// summer trip held out, and the HVAC trips against five calibrations.
pub fn run(dir: &Path, torque: Torque) -> Result<Vec<RealCase>> {
    let torque_too = torque == Torque::Moves;
    let strip = |(mut t, w): (MeasuredTrip, f64)| {
        if torque == Torque::Absent {
            t.motor_torque_nm = None;
        }
        (t, w)
    };
    let spec = diagnosis::diagnosis_spec(&crate::presets::preset("i3-2014")?);
    let v = Vehicle::from_spec(&spec)?;
    let base: Vec<(MeasuredTrip, f64)> = BASE_TRIPS.iter().map(|n| read(dir, n).map(strip)).collect::<Result<_>>()?;
    let hvac: Vec<(MeasuredTrip, f64)> = HVAC_TRIPS.iter().map(|n| read(dir, n).map(strip)).collect::<Result<_>>()?;
    let mut cases = Vec::new();
    let mut calibrations: Vec<(Vec<&str>, Adjusted)> = Vec::new();
    for k in 0..base.len() {
        let names: Vec<&str> = (0..base.len()).filter(|&i| i != k).map(|i| BASE_TRIPS[i]).collect();
        let others: Vec<&MeasuredTrip> = (0..base.len()).filter(|&i| i != k).map(|i| &base[i].0).collect();
        let adj = calibrate(&v, &others)?;
        let held = &base[k].0;
        let d = diagnosis::diagnose(&adj, held, None)?;
        cases.push(case("none", &d, &adj, &names, "none", None));
        for effect in ADDED {
            let t = with_added(held, effect, torque_too);
            let d = diagnosis::diagnose(&adj, &t, None)?;
            cases.push(case("added", &d, &adj, &names, effect.effect_name(), Some(added_size(effect))));
        }
        calibrations.push((names, adj));
    }
    calibrations.push((BASE_TRIPS.to_vec(), calibrate(&v, &base.iter().map(|b| &b.0).collect::<Vec<_>>())?));
    for (names, adj) in &calibrations {
        for (trip, logged_w) in &hvac {
            let d = diagnosis::diagnose(adj, trip, None)?;
            cases.push(case("hvac", &d, adj, names, "accessory_power", Some(*logged_w)));
        }
    }
    Ok(cases)
}

/// Counts of one kind of case: identified, tied, `none`, `unexplained`, all.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tally {
    pub identified: usize,
    pub tied: usize,
    pub none: usize,
    pub unexplained: usize,
    pub n: usize,
}

pub fn tally<'a>(cases: impl Iterator<Item = &'a RealCase>) -> Tally {
    cases.fold(Tally::default(), |mut t, c| {
        t.n += 1;
        t.identified += usize::from(c.identified());
        t.tied += usize::from(c.tied());
        t.none += usize::from(c.verdict == "none");
        t.unexplained += usize::from(c.verdict == "unexplained");
        t
    })
}

/// Median of the absolute size errors of the cases named with their truth, %.
pub fn median_size_error_pct<'a>(cases: impl Iterator<Item = &'a RealCase>) -> Option<f64> {
    let mut e: Vec<f64> = cases.filter_map(RealCase::size_error_pct).map(f64::abs).collect();
    if e.is_empty() {
        return None;
    }
    e.sort_by(f64::total_cmp);
    let m = e.len() / 2;
    Some(if e.len() % 2 == 1 { e[m] } else { 0.5 * (e[m - 1] + e[m]) })
}

/// The confusion matrix of the cases as a markdown table: truth by row,
/// verdict by column, with the share identified (size within tolerance).
pub fn confusion_markdown(cases: &[RealCase]) -> String {
    let mut truths: Vec<&str> = cases.iter().map(|c| c.truth).collect();
    truths.sort();
    truths.dedup();
    let mut verdicts: Vec<&str> = cases.iter().map(|c| c.verdict.as_str()).collect();
    verdicts.sort();
    verdicts.dedup();
    let mut s = format!("| truth \\ verdict | {} | n | identified |\n|---|{}---|---|\n", verdicts.join(" | "), "---|".repeat(verdicts.len()));
    for t in truths {
        let row: Vec<&RealCase> = cases.iter().filter(|c| c.truth == t).collect();
        let cells: Vec<String> = verdicts.iter().map(|v| match row.iter().filter(|c| c.verdict == *v).count() { 0 => String::new(), k => k.to_string() }).collect();
        let ok = row.iter().filter(|c| c.identified()).count();
        s += &format!("| {t} | {} | {} | {ok} ({:.0} %) |\n", cells.join(" | "), row.len(), 100.0 * ok as f64 / row.len().max(1) as f64);
    }
    s
}

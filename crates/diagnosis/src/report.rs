//! What a diagnosis reports: the structs the CLI, the page and the tests
//! read, and where on the trip the gap is (speed, acceleration, grade and
//! regime shares).

use crate::effects::Verdict;
use crate::{fit, noise, out_and_back, shaft};
use serde::{Deserialize, Serialize};
use crate::balance::Case;
use crate::sim::Step;
use crate::effects::EffectKind;
use crate::fit::Observer;
use crate::trip::{Channel, TripData};
use crate::text::{digits_for, fixed, magnitude_text, named_effects, shown1};
use crate::selection::Selection;
use crate::adjusted::Adjusted;
use crate::gap_pct;

/// A fitted parameter. Written with `digits`, the decimals its text rounds
/// to (`digits_for`), so the page shows it as the command does.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "ParamWire", from = "ParamWire")]
pub struct ParamReport {
    pub name: String,
    pub magnitude: f64,
    pub unit: String,
    pub uncertainty: f64,
    pub at_bound: bool,
}

/// [`ParamReport`] as JSON: its fields and `digits` (read back and
/// ignored; a file written before it had none).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamWire {
    name: String,
    magnitude: f64,
    unit: String,
    uncertainty: f64,
    at_bound: bool,
    #[serde(default)]
    digits: usize,
}

impl From<ParamReport> for ParamWire {
    fn from(p: ParamReport) -> Self {
        let digits = digits_for(p.magnitude, p.uncertainty);
        ParamWire { name: p.name, magnitude: p.magnitude, unit: p.unit, uncertainty: p.uncertainty, at_bound: p.at_bound, digits }
    }
}

impl From<ParamWire> for ParamReport {
    fn from(p: ParamWire) -> Self {
        ParamReport { name: p.name, magnitude: p.magnitude, unit: p.unit, uncertainty: p.uncertainty, at_bound: p.at_bound }
    }
}

impl ParamReport {
    /// `magnitude ± uncertainty unit` for text, rounded as the page rounds
    /// it (`T.param` in web/text.js, from `digits`): the uncertainty to two
    /// significant digits and the magnitude to the same decimal place, so a
    /// heater reads "1835 ± 177 W added" and a regen fraction "0.807 ± 0.032".
    pub fn text(&self) -> String {
        let d = digits_for(self.magnitude, self.uncertainty);
        format!("{} ± {:.d$} {}", fixed(self.magnitude, d), self.uncertainty, self.unit).trim_end().to_string()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EffectReport {
    /// Effect name, or `a+b` for a pair.
    pub name: String,
    /// First (or only) parameter's fitted magnitude, unit and ±1σ.
    pub magnitude: f64,
    pub unit: String,
    pub uncertainty: f64,
    pub params: Vec<ParamReport>,
    /// Share of the gap the effect closes on held-out windows, %.
    pub explained_pct: f64,
    /// Gap left on held-out windows with the effect fitted on the others, %.
    pub heldout_gap_after_pct: f64,
    /// Reduction of the held-out squared error per window vs the model as is, %.
    pub fit_improvement_pct: f64,
    /// Held-out RMS error per window, kJ.
    pub cv_rmse_kj: f64,
    /// CV error × (1 + 0.1 × parameters), relative to the model as is (1 = no better).
    pub score_rel: f64,
    /// Significance of the held-out improvement over the model as is: mean
    /// gain per block of a fold / its standard error (`fit::heldout_z`).
    pub heldout_z: Option<f64>,
    pub at_bound: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Share {
    /// What the split is by: regime, speed, acceleration, grade, mode, distance.
    pub group: String,
    pub regime: String,
    pub time_s: f64,
    pub measured_kj: f64,
    pub simulated_kj: f64,
    /// The part of `simulated_kj` that is the calibration's discrepancy term
    /// (`trip::Discrepancy`), kJ; 0 without one. The term is a linear fit
    /// across the calibration trip's windows: its sum there is vouched for,
    /// its split by regime is not physics (it can take more fuel off a
    /// regime than the model burns there).
    pub correction_kj: f64,
    /// Measured − simulated, kJ.
    pub residual_kj: f64,
    /// This part's share of the whole gap, % (signed; a group sums to 100).
    pub gap_share_pct: f64,
    /// Residual with the verdict's effect added (parameters from all data), kJ.
    pub residual_after_kj: f64,
    /// The same on held-out data: each step with the parameters fitted
    /// without its window's fold, kJ (what the issue's "how far it shrinks,
    /// per regime, on the held-out part" asks).
    pub residual_after_heldout_kj: f64,
}

/// Per-window series for plots.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct WindowSeries {
    pub end_time_s: Vec<f64>,
    pub end_distance_m: Vec<f64>,
    pub measured_kj: Vec<f64>,
    pub simulated_kj: Vec<f64>,
    /// With the verdict's effect (held-out predictions).
    pub corrected_kj: Vec<f64>,
    pub fold: Vec<usize>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    pub trip: String,
    pub measured_kj: f64,
    pub simulated_kj: f64,
    pub corrected_kj: f64,
    pub gap_before_pct: f64,
    pub gap_after_pct: f64,
    /// The second trip's gap by driving regime, before and with the effect
    /// fitted on the first trip (all of this trip is held out).
    pub by_regime: Vec<Share>,
    /// When a headwind was the verdict or one of its ties: the second trip
    /// run as the way back, with that headwind from behind.
    pub turned_wind: Option<TurnedWind>,
    /// When the second trip is the way back (`diagnose_with`): both trips
    /// fitted together as one road out and back (`out_and_back`).
    pub out_and_back: Option<out_and_back::OutAndBack>,
    /// The same at the motor shaft, when both logs have the motor torque
    /// (`shaft::out_and_back`): the road sides of the two trips together.
    pub out_and_back_at_shaft: Option<out_and_back::OutAndBack>,
    /// What the second trip says of the effect (None when none was fitted).
    pub carry: Option<Carry>,
    /// The same in words, for reports.
    pub carry_text: String,
}

/// The second trip as the way back of the first: the first trip's headwind
/// turned round (a tailwind of the same speed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TurnedWind {
    /// The headwind fitted on the first trip, m/s.
    pub headwind_mps: f64,
    /// The second trip's gap with it turned round, %.
    pub gap_after_pct: f64,
}

/// Whether an effect fitted on one trip holds on a second trip of the car.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Carry {
    /// The second trip's gap ends within its noise band.
    CarriesOver,
    /// Smaller, but still outside the band.
    InPart,
    /// Larger than without it: not a constant of the car on both trips.
    DoesNotCarryOver,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub trip: String,
    pub effects: Vec<ParamReport>,
    pub gap_before_pct: f64,
    pub gap_after_pct: f64,
    /// The noise band it sets for diagnoses, ± % (for a 5-minute stretch;
    /// a trip's band scales with its length, `trip_band_pct`).
    pub noise_gap_pct: f64,
    /// How much the discrepancy term lowered the calibration trip's held-out
    /// squared error, % (None if it was not kept).
    pub discrepancy_gain_pct: Option<f64>,
    /// Without such a term: the constant power, W, that the model is given
    /// instead, the calibrated model's mean power error on its own trip
    /// (`closing_power`).
    pub closing_w: Option<f64>,
    /// The drift of the calibrated model's window errors (the elevation's),
    /// which later fits are whitened for; None when the trip has too few
    /// windows to estimate it.
    pub drift: Option<noise::DriftNoise>,
    /// What the user should know about the calibration trip (as a
    /// diagnosis' `notes`: how it was read, joined, its ambient).
    pub notes: Vec<String>,
    /// The constants fitted for the shaft split when the calibration trip
    /// has a motor torque (`shaft::calibrate`): regen fraction on the road
    /// side, motor loss factor and base accessory load on the powertrain side.
    pub shaft_effects: Option<Vec<ParamReport>>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// The diagnosis in one sentence a driver understands (`words::headline`),
    /// which the page and the command's text lead with.
    pub headline: String,
    pub trip: String,
    pub vehicle: String,
    pub channel: Channel,
    pub duration_s: f64,
    pub distance_m: f64,
    pub mean_ambient_c: Option<f64>,
    pub measured_kj: f64,
    pub simulated_kj: f64,
    /// (measured − simulated) / measured, %.
    pub gap_before_pct: f64,
    /// The same on held-out windows with the verdict's effect, %.
    pub gap_after_pct: f64,
    /// An effect name, `none` or `unexplained`.
    pub verdict: Verdict,
    /// The verdict in a driver's words (`Verdict::words`).
    pub verdict_words: &'static str,
    /// The effects of the chosen model (one, or two for a pair, or one of
    /// each side of the shaft split).
    pub verdict_effects: Vec<EffectKind>,
    /// Their fitted magnitudes (from whichever fit chose them).
    pub verdict_params: Vec<ParamReport>,
    /// Where each of them was fitted, as a label for its figure
    /// (`words::fitted_where`: behind the motor shaft, in front of it, or on
    /// the whole gap as the candidates are).
    pub verdict_params_where: Vec<String>,
    /// The verdict is the split's at the motor shaft (`words::verdict_behind_shaft`):
    /// its magnitudes and `gap_after_pct` are then not the candidates' whole-gap fits.
    pub verdict_behind_shaft: bool,
    pub verdict_reason: String,
    /// Single candidates that score within [`RUNNER_UP_MARGIN`] of the
    /// verdict's model: this trip cannot tell them apart from it (e.g.
    /// rolling resistance and headwind at one steady speed).
    pub verdict_ties: Vec<EffectKind>,
    /// What kind of trip would tell the verdict from its ties, when it has
    /// any (`tie_hint`).
    pub verdict_hint: Option<String>,
    /// The hint is the same road driven back (`--validate FILE --way-back`).
    pub verdict_hint_way_back: bool,
    /// The noise band the gap was judged against, ±%.
    pub noise_band_pct: f64,
    #[serde(rename = "where")]
    pub where_: Vec<Share>,
    /// Candidates, best first.
    pub effects: Vec<EffectReport>,
    pub windows: WindowSeries,
    pub n_windows: usize,
    pub n_folds: usize,
    pub calibration: Option<Calibration>,
    pub validation: Option<Validation>,
    /// The gap split at the motor shaft, when the log has the motor torque
    /// of a BEV (`shaft`); the verdict is then taken from its two sides.
    pub shaft: Option<shaft::ShaftSplit>,
    pub notes: Vec<String>,
    /// How the trip's file was read where nothing needs attention (its
    /// text encoding: `MeasuredTrip::facts`), shown quietly.
    pub facts: Vec<String>,
}

pub fn effect_reports(sel: &Selection, obs: &dyn Observer) -> Vec<EffectReport> {
    let m = obs.measured();
    let m_sum: f64 = m.iter().sum();
    let n = m.len().max(1) as f64;
    // The gap before, over the same samples as the gap after: all of them.
    // (For one trip this is `sel.gap_before_pct`; for several fitted
    // together that is the gap of the one furthest outside its band.)
    let before = gap_pct(m_sum, sel.baseline.full_sim.iter().sum());
    sel.ranked
        .iter()
        .map(|c| {
            let after = gap_pct(m_sum, c.heldout_sim.iter().sum());
            let params: Vec<ParamReport> = c
                .params
                .iter()
                .map(|p| ParamReport { name: p.effect.name().into(), magnitude: p.value, unit: p.effect.unit().into(), uncertainty: p.uncertainty, at_bound: p.at_bound })
                .collect();
            EffectReport {
                name: c.name(),
                magnitude: params[0].magnitude,
                unit: params[0].unit.clone(),
                uncertainty: params[0].uncertainty,
                explained_pct: if before.abs() > 1e-9 { 100.0 * (before - after) / before } else { 0.0 },
                heldout_gap_after_pct: after,
                fit_improvement_pct: 100.0 * (1.0 - c.cv_sse / sel.baseline.cv_sse.max(1e-300)),
                cv_rmse_kj: (c.cv_sse / n).sqrt() / 1000.0,
                score_rel: c.score / sel.baseline.score.max(1e-300),
                heldout_z: fit::heldout_z(obs, &sel.baseline.full_sim, &c.heldout_sim),
                at_bound: c.any_at_bound(),
                params,
            }
        })
        .collect()
}

/// The label of the band `x` falls in: `bands` are (upper edge, label) in
/// increasing order, the last label takes the rest.
pub(crate) fn band(x: f64, bands: &[(f64, &'static str)], last: &'static str) -> &'static str {
    bands.iter().find(|(edge, _)| x < *edge).map_or(last, |(_, label)| label)
}

pub(crate) fn speed_band(v_mps: f64) -> &'static str {
    band(v_mps * 3.6, &[(30.0, "0–30 km/h"), (60.0, "30–60 km/h"), (90.0, "60–90 km/h")], "90+ km/h")
}

/// ±0.2 m/s² is ANL's cruise (4.8.3).
pub(crate) fn accel_band(a: f64) -> &'static str {
    band(a, &[(-1.0, "< −1 m/s²"), (-0.2, "−1…−0.2 m/s²"), (0.2, "−0.2…0.2 m/s²"), (1.0, "0.2…1 m/s²")], "> 1 m/s²")
}

pub(crate) fn grade_band(g: f64) -> &'static str {
    band(g, &[(-3.0, "< −3 %"), (-1.0, "−3…−1 %"), (1.0, "−1…1 %"), (3.0, "1…3 %")], "> 3 %")
}

/// Drive regime of a step: idle, brake, cruise (|a| < 0.2 m/s², ANL's
/// definition as in 4.8.3) or propel.
pub(crate) fn regime(s: &Step) -> &'static str {
    match s.case {
        Case::Idle => "idle",
        Case::Brake => "brake",
        Case::Propel if s.accel_mps2.abs() < 0.2 => "cruise",
        Case::Propel => "propel",
    }
}

/// Splits the residual by regime and along the trip.
/// `correction`: the discrepancy term's part of each step of `sim`.
pub(crate) fn shares(trip: &TripData, trace: &[Step], sim: &[f64], correction: &[f64], sim_after: &[f64], sim_heldout: &[f64]) -> Vec<Share> {
    let total_d = trace.last().map_or(0.0, |s| s.distance_m).max(1e-9);
    type Key = (&'static str, String);
    let mut acc: Vec<(Key, [f64; 6])> = Vec::new();
    let mut add = |k: Key, x: [f64; 6]| {
        if let Some(e) = acc.iter_mut().find(|e| e.0 == k) {
            for (a, b) in e.1.iter_mut().zip(x) {
                *a += b;
            }
        } else {
            acc.push((k, x));
        }
    };
    for (i, st) in trace.iter().enumerate() {
        let m = trip.measured_between(st.time_s - st.dt_s, st.time_s);
        let s = sim[i];
        let x = [st.dt_s, m, s, sim_after.get(i).copied().unwrap_or(s), sim_heldout.get(i).copied().unwrap_or(s), correction.get(i).copied().unwrap_or(0.0)];
        let v = 0.5 * (st.speed_start_mps + st.speed_end_mps);
        add(("regime", regime(st).into()), x);
        add(("speed", speed_band(v).into()), x);
        add(("acceleration", accel_band(st.accel_mps2).into()), x);
        add(("grade", grade_band(st.grade_pct).into()), x);
        if let Some(mode) = st.mode {
            add(("mode", mode.name().into()), x);
        }
        let bin = ((st.distance_m / total_d * 10.0).ceil() as usize).clamp(1, 10);
        let (a_km, b_km) = ((bin - 1) as f64 * total_d / 10_000.0, bin as f64 * total_d / 10_000.0);
        add(("distance", format!("{bin:02}: {a_km:.1}–{b_km:.1} km")), x);
    }
    let total_res: f64 = trace.iter().enumerate().map(|(i, st)| trip.measured_between(st.time_s - st.dt_s, st.time_s) - sim[i]).sum();
    let order = ["regime", "speed", "acceleration", "grade", "mode", "distance"];
    let mut out: Vec<Share> = acc
        .into_iter()
        .map(|((g, r), [t, m, s, a, h, c])| Share {
            group: g.into(),
            regime: r,
            time_s: t,
            measured_kj: m / 1000.0,
            simulated_kj: s / 1000.0,
            correction_kj: c / 1000.0,
            residual_kj: (m - s) / 1000.0,
            gap_share_pct: if total_res.abs() > 0.0 { 100.0 * (m - s) / total_res } else { 0.0 },
            residual_after_kj: (m - a) / 1000.0,
            residual_after_heldout_kj: (m - h) / 1000.0,
        })
        .collect();
    out.sort_by(|a, b| {
        let ga = order.iter().position(|g| *g == a.group);
        let gb = order.iter().position(|g| *g == b.group);
        ga.cmp(&gb).then(a.regime.cmp(&b.regime))
    });
    out
}

/// The chosen model's step energies on held-out data: each step simulated
/// with the parameters fitted without the fold of its window (one run per
/// fold); `None` when nothing was chosen.
pub(crate) fn heldout_steps(data: &TripData, adj: &Adjusted, trace: &[Step], sel: &Selection) -> Option<Vec<f64>> {
    let c = &sel.ranked[sel.chosen?];
    if c.fold_values.len() != data.n_folds() || data.fold.is_empty() {
        return None;
    }
    let per_fold: Vec<Vec<f64>> = c
        .fold_values
        .iter()
        .map(|vals| {
            let eff: Vec<(EffectKind, f64)> = c.params.iter().map(|p| p.effect).zip(vals.iter().copied()).collect();
            let a = adj.with(&eff);
            data.step_energies(&a.vehicle, &a.post).1
        })
        .collect();
    Some(by_window_fold(data, trace, &per_fold))
}

/// Each step's energy from the run for its window's fold (`per_fold[k]`:
/// the step energies with the values fitted without fold k).
pub(crate) fn by_window_fold(data: &TripData, trace: &[Step], per_fold: &[Vec<f64>]) -> Vec<f64> {
    trace
        .iter()
        .enumerate()
        .map(|(i, st)| {
            let mid = st.time_s - 0.5 * st.dt_s;
            let w = data.edges_s.partition_point(|&e| e <= mid).saturating_sub(1).min(data.fold.len().saturating_sub(1));
            data.fold.get(w).and_then(|&k| per_fold.get(k)).and_then(|v| v.get(i)).copied().unwrap_or(0.0)
        })
        .collect()
}

/// Reads a validation: gaps before and after carrying the effect over, %,
/// and the second trip's noise band, ±%. `verdict` and its `ties` are the
/// first trip's.
pub fn carry_reading(verdict: Verdict, ties: &[EffectKind], before_pct: f64, after_pct: f64, band_pct: f64, turned_wind: Option<TurnedWind>) -> (Option<Carry>, String) {
    let (before_pct, after_pct) = (shown1(before_pct), shown1(after_pct));
    if verdict.effect().is_none() {
        return (None, format!("no effect was fitted on the first trip; the second trip's gap is {before_pct:+.1} % (noise band ±{band_pct:.1} %)"));
    }
    let (carry, mut text) = carry_reading_plain(verdict, ties, before_pct, after_pct, band_pct);
    if let Some(TurnedWind { headwind_mps: w, gap_after_pct: g }) = turned_wind {
        let (w, g) = (shown1(w), shown1(g));
        let verdict = if g.abs() <= band_pct {
            "within the band: a wind that turned explains the second trip"
        } else if g.abs() < 0.5 * before_pct.abs() {
            "outside the band but less than half the gap: a wind that turned explains part of it"
        } else {
            "outside the band: a wind that turned does not explain it"
        };
        text.push_str(&format!("; with the first trip's headwind ({w:+.1} m/s) turned round on the second, its gap is {g:+.1} %, {verdict}"));
    }
    (carry, text)
}

pub(crate) fn carry_reading_plain(verdict: Verdict, ties: &[EffectKind], before_pct: f64, after_pct: f64, band_pct: f64) -> (Option<Carry>, String) {
    if after_pct.abs() <= band_pct {
        (Some(Carry::CarriesOver), format!("the effect carries over: the second trip's gap goes from {before_pct:+.1} % to {after_pct:+.1} %, within its noise band ±{band_pct:.1} %"))
    } else if after_pct.abs() < before_pct.abs() {
        (Some(Carry::InPart), format!("the effect carries over in part: the second trip's gap goes from {before_pct:+.1} % to {after_pct:+.1} %, still outside its noise band ±{band_pct:.1} %"))
    } else {
        // Why it can fail, by effect: what differs between two trips of one
        // car (a wind, when the first trip could not tell one from the verdict).
        let wind = named_effects(verdict, ties).contains(&EffectKind::Headwind);
        let why = match verdict.effect() {
            _ if wind => "a wind that turned (a headwind on one way is a tailwind on the way back), another road surface, or the wrong one of the effects the first trip could not tell apart",
            Some(EffectKind::RollingResistance | EffectKind::AeroDrag) => "another road surface or tyre pressure, a roof load taken off, or another effect taken for this one",
            Some(EffectKind::AccessoryPower) => "the heater or A/C set differently, or another effect taken for a load",
            Some(EffectKind::Mass) => "a load taken off, or another effect taken for mass",
            _ => "what caused the first trip's gap is not on the second",
        };
        (Some(Carry::DoesNotCarryOver), format!("the effect does not carry over: it takes the second trip's gap from {before_pct:+.1} % to {after_pct:+.1} % (noise band ±{band_pct:.1} %); {why}"))
    }
}

/// A note naming each part of the trip (regime, speed, acceleration, ...)
/// whose model fuel is below zero: the calibration's discrepancy term takes
/// more off there than the model burns (e.g. the real Camry calibrated on a
/// highway test, braking on a city one: docs/diagnosis.md). Fuel only: a
/// battery's energy is negative wherever it recovers.
pub(crate) fn negative_fuel_note(channel: Channel, where_: &[Share]) -> Option<String> {
    if channel != Channel::Fuel {
        return None;
    }
    let parts: Vec<String> = where_
        .iter()
        .filter(|s| s.simulated_kj < 0.0)
        .map(|s| format!("{} {} ({:.0} kJ: the calibrated model {:.0} kJ, the term {:+.0} kJ; measured {:.0} kJ)", s.group, s.regime, s.simulated_kj, s.simulated_kj - s.correction_kj, s.correction_kj, s.measured_kj))
        .collect();
    (!parts.is_empty()).then(|| {
        format!(
            "the model's fuel is below zero in {}: the discrepancy term takes more off there than the model burns; it is fitted across the calibration trip's windows, so its split by regime is not physics, and these parts' gaps are the term's as much as the car's",
            parts.join(", ")
        )
    })
}

/// A calibration constant at a bound that no car reaches says the trip holds
/// something the car's constants cannot carry (a wind, a load), which the
/// calibration would take to every later trip. A driveline loss of zero (a
/// coast-down's road load already holds the driveline's drag) and a regen
/// fraction of 0 or 1 are cars, not warnings.
pub(crate) fn bound_note(params: &[ParamReport]) -> Option<String> {
    let plausible = |p: &ParamReport| p.name == EffectKind::DrivelineLoss.name() || p.name == EffectKind::RegenFraction.name();
    let at: Vec<String> = params.iter().filter(|p| p.at_bound && !plausible(p)).map(|p| format!("{} at {} {}", p.name, magnitude_text(p.magnitude), p.unit)).collect();
    (!at.is_empty()).then(|| {
        format!(
            "the calibration put {} at its bound: no car goes further, so the trip holds something the car's constants cannot carry (a wind, a load, a road the log's elevation misses), and the calibration takes it to every trip diagnosed with it; another trip of the car, or several joined, may calibrate it better",
            at.join(", ")
        )
    })
}

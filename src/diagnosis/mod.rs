//! Sim-to-real gap diagnosis: where a measured trip and the model disagree,
//! which unmodelled effect explains it, and how far the gap shrinks once the
//! effect is added — scored on data the fit never saw.
//!
//! 1. The model drives the measured speed and grade (`trip`); measured and
//!    simulated energy are compared in 10 s windows.
//! 2. The residual is split by regime, speed, acceleration, grade, PHEV mode
//!    and distance along the trip (`where`).
//! 3. Every candidate effect (`effects`), and pairs of the best three, are
//!    fitted by cross-validation (`fit`): fitted on two folds of windows,
//!    scored on the third, three times. The winner has the lowest held-out
//!    error with a 10 % penalty per parameter; "none" when no candidate
//!    beats the model as it is and the gap is within ±3 %, "unexplained"
//!    when none beats it, or the best leaves more than half the gap, while
//!    the gap is larger.
//! 4. Optionally the fitted effect is carried to a second trip of the same
//!    car (`validate`).
//!
//! A calibration (`calibrate`) fits the car's constants on an effect-free
//! trip and then a discrepancy term (`trip::Discrepancy`): what the
//! calibrated model still misses there, linear in a few quantities of its own
//! trace. It is added to the model for every later candidate, so the shape
//! of that mismatch no longer competes with the effect being looked for.

pub mod calibrated;
pub mod check;
pub mod effects;
pub mod fit;
pub mod noise;
pub mod out_and_back;
pub mod separability;
pub mod shaft;
pub mod table;
pub mod trip;

use serde::{Deserialize, Serialize};

use crate::balance::Case;
use crate::error::Result;
use crate::io::measured::MeasuredTrip;
use crate::sim::Step;
use crate::vehicle::Vehicle;
use effects::EffectKind;
use fit::{Candidate, Observer};
pub use trip::{Channel, Discrepancy, TripData};

/// The spec the diagnosis runs on: the thesis form of the model unless the
/// spec chooses a form. Its candidate effects, noise band and check were
/// built and measured on the thesis' model; the default form's real-data
/// findings are in docs/accuracy.md until the diagnosis is re-tuned on it.
pub fn diagnosis_spec(spec: &crate::vehicle::VehicleSpec) -> crate::vehicle::VehicleSpec {
    match spec.model {
        Some(_) => spec.clone(),
        None => spec.clone().in_form(crate::model::Form::Thesis),
    }
}

/// A gap within this (|measured − model| / measured) is within what the
/// model and the measurement can be expected to agree to, %: the thesis'
/// own validation counts ±3 % on a cycle's energy as agreement (4.7).
pub const NOISE_GAP_PCT: f64 = 3.0;
/// A candidate that lowers the held-out error by at least this share is
/// chosen even when the gap is within the noise band (a strong signature,
/// e.g. regeneration on a trip whose net gap happens to be small).
pub const STRONG_IMPROVEMENT: f64 = 0.3;
/// After a calibration, the noise band is twice the spread of the calibrated
/// model's gap between 5-minute blocks of the calibration trip (how well the
/// model can follow this car from one stretch to the next), within 3–10 %.
pub const BAND_BLOCK_WINDOWS: usize = 30;
pub const BAND_MAX_PCT: f64 = 10.0;
/// The noise band of a whole trip of `n_windows` windows: the calibration's
/// band is for a 5-minute block; stretch-to-stretch differences partly
/// average out over a longer trip (as 1/√blocks if they were independent),
/// and grow on a shorter one. Never below the thesis' ±3 % nor above the cap.
pub fn trip_band_pct(block_band_pct: f64, n_windows: usize) -> f64 {
    if block_band_pct <= NOISE_GAP_PCT {
        return NOISE_GAP_PCT;
    }
    (block_band_pct * (BAND_BLOCK_WINDOWS as f64 / n_windows.max(1) as f64).sqrt()).clamp(NOISE_GAP_PCT, BAND_MAX_PCT)
}
/// Single candidates scoring within this share of the chosen model are
/// named in the verdict's reason as runners-up.
pub const RUNNER_UP_MARGIN: f64 = 0.05;
/// Pairs are tried among this many best single effects.
pub const PAIR_POOL: usize = 3;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamReport {
    pub name: String,
    pub magnitude: f64,
    pub unit: String,
    pub uncertainty: f64,
    pub at_bound: bool,
}

impl ParamReport {
    /// `magnitude ± uncertainty unit` for text, rounded as the page rounds
    /// it (`paramText` in web/diagnose.js): the uncertainty to two
    /// significant digits and the magnitude to the same decimal place, so a
    /// heater reads "1835 ± 177 W added" and a regen fraction "0.807 ± 0.032".
    pub fn text(&self) -> String {
        let d = digits_for(self.magnitude, self.uncertainty);
        format!("{} ± {:.d$} {}", fixed(self.magnitude, d), self.uncertainty, self.unit).trim_end().to_string()
    }
}

/// Decimals for a magnitude of uncertainty `unc` (two significant digits of
/// it; of the magnitude itself when the uncertainty is unknown), 0 to 4.
pub fn digits_for(magnitude: f64, unc: f64) -> usize {
    let r = if unc.is_finite() && unc > 0.0 { unc } else { magnitude.abs() };
    if !(r > 0.0 && r.is_finite()) {
        return 2;
    }
    (1.0 - r.log10().floor()).clamp(0.0, 4.0) as usize
}

/// A number to `d` decimals without a "-0" when it rounds to zero.
pub fn fixed(x: f64, d: usize) -> String {
    let t = format!("{x:.d$}");
    if t.starts_with('-') && t[1..].chars().all(|c| c == '0' || c == '.') {
        t[1..].to_string()
    } else {
        t
    }
}

/// A magnitude without an uncertainty for text (a calibration's constants):
/// three significant digits, no more than 3 decimals.
pub fn magnitude_text(x: f64) -> String {
    let d = if x.abs() >= 100.0 { 0 } else if x.abs() >= 10.0 { 1 } else if x.abs() >= 1.0 { 2 } else { 3 };
    fixed(x, d)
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

/// Reads a validation: gaps before and after carrying the effect over, %,
/// and the second trip's noise band, ±%. `verdict` and its `ties` are the
/// first trip's.
pub fn carry_reading(verdict: &str, ties: &[String], before_pct: f64, after_pct: f64, band_pct: f64, turned_wind: Option<TurnedWind>) -> (Option<Carry>, String) {
    let (before_pct, after_pct) = (shown1(before_pct), shown1(after_pct));
    if EffectKind::from_name(verdict).is_none() {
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

fn carry_reading_plain(verdict: &str, ties: &[String], before_pct: f64, after_pct: f64, band_pct: f64) -> (Option<Carry>, String) {
    if after_pct.abs() <= band_pct {
        (Some(Carry::CarriesOver), format!("the effect carries over: the second trip's gap goes from {before_pct:+.1} % to {after_pct:+.1} %, within its noise band ±{band_pct:.1} %"))
    } else if after_pct.abs() < before_pct.abs() {
        (Some(Carry::InPart), format!("the effect carries over in part: the second trip's gap goes from {before_pct:+.1} % to {after_pct:+.1} %, still outside its noise band ±{band_pct:.1} %"))
    } else {
        // Why it can fail, by effect: what differs between two trips of one
        // car (a wind, when the first trip could not tell one from the verdict).
        let wind = named_effects(verdict, ties).contains(&EffectKind::Headwind);
        let why = match EffectKind::from_name(verdict) {
            _ if wind => "a wind that turned (a headwind on one way is a tailwind on the way back), another road surface, or the wrong one of the effects the first trip could not tell apart",
            Some(EffectKind::RollingResistance | EffectKind::AeroDrag) => "another road surface or tyre pressure, a roof load taken off, or another effect taken for this one",
            Some(EffectKind::AccessoryPower) => "the heater or A/C set differently, or another effect taken for a load",
            Some(EffectKind::Mass) => "a load taken off, or another effect taken for mass",
            _ => "what caused the first trip's gap is not on the second",
        };
        (Some(Carry::DoesNotCarryOver), format!("the effect does not carry over: it takes the second trip's gap from {before_pct:+.1} % to {after_pct:+.1} % (noise band ±{band_pct:.1} %); {why}"))
    }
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
    pub verdict: String,
    /// The effects of the chosen model (one, or two for a pair, or one of
    /// each side of the shaft split).
    pub verdict_effects: Vec<String>,
    /// Their fitted magnitudes (from whichever fit chose them).
    pub verdict_params: Vec<ParamReport>,
    pub verdict_reason: String,
    /// Single candidates that score within [`RUNNER_UP_MARGIN`] of the
    /// verdict's model: this trip cannot tell them apart from it (e.g.
    /// rolling resistance and headwind at one steady speed).
    pub verdict_ties: Vec<String>,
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
}

/// The outcome of fitting every candidate to one set of observations.
pub struct Selection {
    pub baseline: Candidate,
    /// Best first (eligible ones before those at a bound).
    pub ranked: Vec<Candidate>,
    /// Index into `ranked` of the chosen model, if any.
    pub chosen: Option<usize>,
    pub verdict: String,
    pub reason: String,
    pub gap_before_pct: f64,
    /// Single candidates scoring within [`RUNNER_UP_MARGIN`] of the chosen model.
    pub ties: Vec<EffectKind>,
    /// The trip's noise band, ±%.
    pub band_pct: f64,
}

/// Observer with fixed effects added first (a calibration).
struct WithFixed<'a> {
    inner: &'a dyn Observer,
    post: Vec<(EffectKind, f64)>,
}

impl Observer for WithFixed<'_> {
    fn measured(&self) -> &[f64] {
        self.inner.measured()
    }
    fn fold(&self) -> &[usize] {
        self.inner.fold()
    }
    fn n_folds(&self) -> usize {
        self.inner.n_folds()
    }
    fn weight(&self) -> &[f64] {
        self.inner.weight()
    }
    fn simulate(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> Vec<f64> {
        let mut all = self.post.clone();
        all.extend_from_slice(post);
        self.inner.simulate(v, &all)
    }
    fn noise(&self) -> Option<&noise::DriftNoise> {
        self.inner.noise()
    }
    fn restarts(&self) -> &[usize] {
        self.inner.restarts()
    }
}

/// A vehicle with effects: in-model ones applied, post ones carried.
#[derive(Debug, Clone)]
pub struct Adjusted {
    pub vehicle: Vehicle,
    pub post: Vec<(EffectKind, f64)>,
    pub applied: Vec<(EffectKind, f64)>,
    /// A gap within ± this is within the noise, %.
    pub noise_gap_pct: f64,
    /// Constants of the car a calibration fixed: not offered as a trip's
    /// diagnosis afterwards (they do not change from trip to trip).
    pub fixed: Vec<EffectKind>,
    /// What the calibrated model still misses on the calibration trip, as a
    /// term linear in its own trace (`trip::Discrepancy`), if it predicted
    /// held-out windows of that trip better.
    pub discrepancy: Option<Discrepancy>,
    /// The elevation drift of the calibration trip's windows, which every
    /// later fit's squared error is whitened for (`noise::DriftNoise`).
    pub drift: Option<noise::DriftNoise>,
    /// The vehicle for the shaft split, calibrated on a trip with a motor
    /// torque (`shaft::calibrate`); the split uses this `Adjusted` itself
    /// when there is none.
    pub shaft: Option<Box<Adjusted>>,
}

impl Adjusted {
    pub fn new(v: &Vehicle) -> Adjusted {
        Adjusted { vehicle: v.clone(), post: Vec::new(), applied: Vec::new(), noise_gap_pct: NOISE_GAP_PCT, fixed: Vec::new(), discrepancy: None, drift: None, shaft: None }
    }
    pub fn with(&self, effects: &[(EffectKind, f64)]) -> Adjusted {
        let mut a = self.clone();
        for &(e, x) in effects {
            if e.is_post() {
                a.post.push((e, x));
            } else {
                e.apply(&mut a.vehicle, x);
            }
            a.applied.push((e, x));
        }
        a
    }
}

/// A percentage as text shows it to 0.1: rounded, and a value that rounds
/// to zero as +0.0, not "−0.0" (a sign the figure does not have).
pub fn shown1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0 + 0.0
}

fn gap_pct(measured: f64, simulated: f64) -> f64 {
    if measured.abs() > 0.0 {
        100.0 * (measured - simulated) / measured.abs()
    } else {
        0.0
    }
}

/// Fits all candidates for `adj` to `obs` and chooses.
pub fn select(obs: &dyn Observer, adj: &Adjusted, fuel_kj: f64) -> Selection {
    select_with(obs, adj, fuel_kj, false, &[0])
}

/// Penalty per parameter when calibrating, on the held-out error: a
/// calibration fits the car's constants, so any parameter that predicts
/// unseen windows 2 % better is kept.
pub const CALIBRATION_LAMBDA: f64 = 0.02;

/// `calibrating`: candidates at a bound stay in the ranking by their score
/// and in the pool for pairs (a calibration may need an effect at its limit
/// and another on top; a diagnosis reports such a fit, it does not choose it).
///
/// `legs`: the first observation of each trip when several are fitted
/// together (`[0]` for one). Whether a gap is within the noise is judged
/// per trip, on the one furthest outside its band (two legs of one road
/// out and back can have gaps of opposite signs that cancel in their sum);
/// `gap_before_pct` is that trip's.
fn select_with(obs: &dyn Observer, adj: &Adjusted, fuel_kj: f64, calibrating: bool, legs: &[usize]) -> Selection {
    let wrapped = WithFixed { inner: obs, post: adj.post.clone() };
    let obs: &dyn Observer = &wrapped;
    let v = &adj.vehicle;
    let base = fit::baseline(obs, v);
    let m = obs.measured();
    let n = m.len();
    let ranges: Vec<std::ops::Range<usize>> = legs.iter().enumerate().map(|(k, &a)| a.min(n)..legs.get(k + 1).copied().unwrap_or(n).min(n)).collect();
    let leg_gap = |sim: &[f64], r: &std::ops::Range<usize>| gap_pct(m[r.clone()].iter().sum(), sim[r.clone()].iter().sum());
    // The trip furthest outside its band, its gap and band.
    let (worst, gap_before_pct, band) = ranges
        .iter()
        .enumerate()
        .map(|(k, r)| (k, leg_gap(&base.full_sim, r), trip_band_pct(adj.noise_gap_pct, r.len())))
        .max_by(|a, b| (a.1.abs() / a.2).total_cmp(&(b.1.abs() / b.2)))
        .unwrap_or((0, 0.0, trip_band_pct(adj.noise_gap_pct, n)));
    let mut singles: Vec<Candidate> = offered(adj, fuel_kj, calibrating)
        .into_iter()
        .map(|e| fit::fit_single(obs, v, e, e.bounds(v, fuel_kj), e.neutral(v)))
        .collect();
    let lambda = if calibrating { CALIBRATION_LAMBDA } else { fit::LAMBDA_PER_PARAM };
    for c in singles.iter_mut() {
        c.score = c.cv_sse * (1.0 + lambda * c.params.len() as f64);
    }
    let key = |c: &Candidate| (c.any_at_bound() && !calibrating, c.score);
    singles.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal));
    let pool: Vec<&Candidate> = singles.iter().filter(|c| calibrating || !c.any_at_bound()).take(PAIR_POOL).collect();
    let mut pairs = Vec::new();
    for i in 0..pool.len() {
        for j in i + 1..pool.len() {
            pairs.push(fit::fit_pair(obs, v, pool[i], pool[j]));
        }
    }
    for c in pairs.iter_mut() {
        c.score = c.cv_sse * (1.0 + lambda * c.params.len() as f64);
    }
    let mut ranked: Vec<Candidate> = singles.into_iter().chain(pairs).collect();
    ranked.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal));
    let best = ranked.first().filter(|c| (calibrating || !c.any_at_bound()) && c.score < base.score);
    let improvement = |c: &Candidate| 1.0 - c.cv_sse / base.cv_sse.max(1e-300);
    let best = best.filter(|c| calibrating || gap_before_pct.abs() > band || improvement(c) >= STRONG_IMPROVEMENT);
    let mut ties = Vec::new();
    // Several trips: the one the band was judged on.
    let the_gap = if ranges.len() > 1 { format!("the gap of trip {} of {} (the furthest outside its band)", worst + 1, ranges.len()) } else { "the gap".to_string() };
    let (chosen, verdict, reason) = match best {
        Some(c) => {
            let after = ranges.get(worst).map_or(0.0, |r| leg_gap(&c.heldout_sim, r));
            // (shown as text to 0.1 %; the decisions below use the values themselves)
            let (after_shown, gap_shown) = (shown1(after), shown1(gap_before_pct));
            if !calibrating && gap_before_pct.abs() > band && after.abs() > 0.5 * gap_before_pct.abs() {
                (None, "unexplained".to_string(), format!("the best candidate, {}, leaves {after_shown:+.1} % of a {gap_shown:+.1} % gap on held-out windows", c.name()))
            } else {
                // A pair is named by its member that is best alone.
                let primary = c.params.iter().map(|p| p.effect).min_by(|a, b| {
                    let s = |e: EffectKind| ranked.iter().find(|r| r.params.len() == 1 && r.params[0].effect == e).map_or(f64::INFINITY, |r| r.score);
                    s(*a).total_cmp(&s(*b))
                });
                let name = primary.map_or("unexplained", |e| e.name()).to_string();
                // Near-collinear candidates (rolling resistance, headwind,
                // aero drag, driveline loss on steady driving) can score
                // alike: they are named as runners-up, not hidden.
                ties = ranked
                    .iter()
                    .filter(|r| r.params.len() == 1 && !r.any_at_bound() && r.score <= (1.0 + RUNNER_UP_MARGIN) * c.score)
                    .map(|r| r.params[0].effect)
                    .filter(|e| !c.params.iter().any(|p| p.effect == *e))
                    .collect();
                let close: Vec<&str> = ties.iter().map(|e| e.name()).collect();
                let tie = if close.is_empty() { String::new() } else { format!("; {} score{} within {:.0} % of it (hard to tell apart on this trip)", close.join(", "), if close.len() == 1 { "s" } else { "" }, 100.0 * RUNNER_UP_MARGIN) };
                (Some(0), name, format!("{} lowers the held-out error by {:.0} % (penalty {:.0} % per parameter) and leaves {after_shown:+.1} % of the {gap_shown:+.1} % gap{tie}", c.name(), 100.0 * (1.0 - c.cv_sse / base.cv_sse.max(1e-300)), 100.0 * fit::LAMBDA_PER_PARAM))
            }
        }
        None if gap_before_pct.abs() <= band => (None, "none".to_string(), format!("{the_gap} is {:+.1} %, within the noise band ±{band:.1} %, and no candidate predicts held-out windows more than {:.0} % better", shown1(gap_before_pct), 100.0 * STRONG_IMPROVEMENT)),
        None => (None, "unexplained".to_string(), format!("{the_gap} is {:+.1} % but no candidate predicts held-out windows better than the model as it is", shown1(gap_before_pct))),
    };
    Selection { baseline: base, ranked, chosen, verdict, reason, gap_before_pct, ties, band_pct: band }
}

/// The single effects a diagnosis (or, `calibrating`, a calibration) of a
/// trip fits for `adj`'s vehicle: a cold start and fuel cut-off only with
/// fuel in the comparison; a diagnosis never a constant the calibration
/// fixed or one only a calibration fits; a calibration no road load and no
/// cold start.
fn offered(adj: &Adjusted, fuel_kj: f64, calibrating: bool) -> Vec<EffectKind> {
    effects::candidates(&adj.vehicle)
        .into_iter()
        .filter(|e| !(matches!(e, EffectKind::ColdStart | EffectKind::FuelCutoff) && fuel_kj <= 0.0))
        .filter(|e| calibrating || (!e.is_calibration_only() && !adj.fixed.contains(e)))
        .filter(|e| !calibrating || !e.is_road_load())
        // A cold start is the state of one trip's engine, not a constant of
        // the car: carried into the calibration it would add warm-up fuel to
        // every trip diagnosed with it.
        .filter(|e| !calibrating || *e != EffectKind::ColdStart)
        .collect()
}

/// The verdict and its ties as effects (`none` and `unexplained` are none).
fn named_effects(verdict: &str, ties: &[String]) -> Vec<EffectKind> {
    std::iter::once(verdict).chain(ties.iter().map(String::as_str)).filter_map(EffectKind::from_name).collect()
}

/// What kind of trip would tell the verdict from its ties, and whether it
/// is the same road driven back (`--validate FILE --way-back`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TieHint {
    pub text: &'static str,
    pub way_back: bool,
}

/// What would tell the chosen effect from its ties (None without ties).
/// Each tie is two effects whose signatures this trip cannot separate; what
/// separates them is physics of another kind of driving:
/// - a headwind against extra rolling resistance or aero drag on steady
///   driving, each nearly a constant extra force there (and the elevation's
///   drift, as slow as what separates them, hides the difference,
///   docs/diagnosis.md): wind turns with the direction of travel, tyres and
///   drag do not;
/// - rolling resistance against aero drag: a force the same at every speed
///   against one growing with its square (Eq 3-1's terms);
/// - mass against the rest: a payload costs energy only while accelerating
///   and climbing (Eq 3-1's inertial and grade terms), and returns part of
///   it downhill and under braking;
/// - an accessory load against the rest: it draws per second, at a
///   standstill too, not per metre;
/// - otherwise (driveline, motor, regen, battery, cold start, fuel
///   cut-off against each other): a trip with other speeds, loads and stops.
pub fn tie_hint(verdict: &str, ties: &[String]) -> Option<TieHint> {
    if ties.is_empty() {
        return None;
    }
    let named = named_effects(verdict, ties);
    let has = |e: EffectKind| named.contains(&e);
    let (wind, tyres, drag) = (has(EffectKind::Headwind), has(EffectKind::RollingResistance), has(EffectKind::AeroDrag));
    let hint = |text: &'static str| Some(TieHint { text, way_back: false });
    if wind && (tyres || drag) {
        return Some(TieHint {
            text: "a log of the same road driven the other way, given as the second trip and marked as the way back, tells them apart: tyres and drag are the same on both, but a headwind becomes a tailwind there, and the two trips fitted together then name the one that fits both",
            way_back: true,
        });
    }
    if tyres && drag {
        return hint("a trip at other speeds tells them apart (town and motorway in one log): rolling resistance is the same force at every speed, aero drag grows with the square of the speed");
    }
    if has(EffectKind::Mass) {
        return hint("a trip with more starts, hard accelerations or climbs tells them apart: a payload costs energy only while the car speeds up or climbs, and gives part of it back under braking and downhill");
    }
    if has(EffectKind::AccessoryPower) {
        return hint("a trip with long stops or a slower pace tells them apart: an accessory load draws per second, at a standstill too, not per metre driven");
    }
    hint("a trip with more varied speeds, loads and stops would tell them apart")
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
fn band(x: f64, bands: &[(f64, &'static str)], last: &'static str) -> &'static str {
    bands.iter().find(|(edge, _)| x < *edge).map_or(last, |(_, label)| label)
}

fn speed_band(v_mps: f64) -> &'static str {
    band(v_mps * 3.6, &[(30.0, "0–30 km/h"), (60.0, "30–60 km/h"), (90.0, "60–90 km/h")], "90+ km/h")
}

/// ±0.2 m/s² is ANL's cruise (4.8.3).
fn accel_band(a: f64) -> &'static str {
    band(a, &[(-1.0, "< −1 m/s²"), (-0.2, "−1…−0.2 m/s²"), (0.2, "−0.2…0.2 m/s²"), (1.0, "0.2…1 m/s²")], "> 1 m/s²")
}

fn grade_band(g: f64) -> &'static str {
    band(g, &[(-3.0, "< −3 %"), (-1.0, "−3…−1 %"), (1.0, "−1…1 %"), (3.0, "1…3 %")], "> 3 %")
}

/// Drive regime of a step: idle, brake, cruise (|a| < 0.2 m/s², ANL's
/// definition as in 4.8.3) or propel.
fn regime(s: &Step) -> &'static str {
    match s.case {
        Case::Idle => "idle",
        Case::Brake => "brake",
        Case::Propel if s.accel_mps2.abs() < 0.2 => "cruise",
        Case::Propel => "propel",
    }
}

/// Splits the residual by regime and along the trip.
/// `correction`: the discrepancy term's part of each step of `sim`.
fn shares(trip: &TripData, trace: &[Step], sim: &[f64], correction: &[f64], sim_after: &[f64], sim_heldout: &[f64]) -> Vec<Share> {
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

/// A note naming each part of the trip (regime, speed, acceleration, ...)
/// whose model fuel is below zero: the calibration's discrepancy term takes
/// more off there than the model burns (e.g. the real Camry calibrated on a
/// highway test, braking on a city one: docs/diagnosis.md). Fuel only: a
/// battery's energy is negative wherever it recovers.
fn negative_fuel_note(channel: Channel, where_: &[Share]) -> Option<String> {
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

/// The chosen model's step energies on held-out data: each step simulated
/// with the parameters fitted without the fold of its window (one run per
/// fold); `None` when nothing was chosen.
fn heldout_steps(data: &TripData, adj: &Adjusted, trace: &[Step], sel: &Selection) -> Option<Vec<f64>> {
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
fn by_window_fold(data: &TripData, trace: &[Step], per_fold: &[Vec<f64>]) -> Vec<f64> {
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

/// Simulated fuel energy of a trip (bounds the cold-start penalty), kJ.
fn fuel_kj(trip: &TripData, adj: &Adjusted) -> f64 {
    // No fuel in the comparison (the battery, or the road side at the
    // motor shaft): no model run needed.
    if matches!(trip.channel, Channel::Battery | Channel::MotorShaft) {
        return 0.0;
    }
    let (trace, _) = trip.step_energies(&adj.vehicle, &[]);
    trace.iter().map(|s| s.fuel_w * s.dt_s).sum::<f64>() / 1000.0
}

/// The chosen model's effects (empty for none/unexplained).
pub fn chosen_effects(sel: &Selection) -> Vec<(EffectKind, f64)> {
    sel.chosen.map(|i| sel.ranked[i].effects()).unwrap_or_default()
}

/// The constants a calibration fits first, by powertrain.
fn powertrain_constants(v: &Vehicle) -> Vec<EffectKind> {
    use crate::vehicle::PowertrainKind::*;
    match v.kind {
        Conventional => vec![EffectKind::EngineEfficiency, EffectKind::EngineFriction],
        Bev => vec![EffectKind::MotorEfficiency, EffectKind::DrivelineLoss],
        Phev => vec![EffectKind::EngineEfficiency, EffectKind::MotorEfficiency],
    }
    .into_iter()
    .filter(|e| e.applies(v))
    .collect()
}

/// Ridge of the discrepancy fit (relative to unit-norm columns).
pub const DISCREPANCY_RIDGE: f64 = 1e-3;
/// The discrepancy term is kept when it lowers the calibration trip's
/// held-out error by more than this share (its coefficients are fitted on
/// two folds and scored on the third, as every candidate is). Any held-out
/// gain keeps it: its worth is less in the error (on the i3 the elevation
/// noise dominates the windows) than in the shape it removes from every
/// later residual, a speed-dependent mismatch that looks like an effect.
pub const DISCREPANCY_MIN_GAIN: f64 = 0.0;
/// A term of the discrepancy is fitted only where the calibration trip
/// exercises it in at least this many windows (two of its folds' 60 s
/// blocks). A term seen in a few windows is fitted to their noise, and the
/// cross-validation cannot see what it does elsewhere (e.g. a highway
/// drive's standstill term, from a stop at each end, applied to a city trip).
pub const DISCREPANCY_MIN_SUPPORT_WINDOWS: usize = 2 * trip::BLOCK_WINDOWS;

/// Fits the discrepancy term to the calibrated model's residual on its
/// calibration trip by cross-validation; returns it with the held-out
/// simulated windows, or None if it does not predict unseen windows better.
fn fit_discrepancy(data: &TripData, adj: &Adjusted) -> Option<(Discrepancy, Vec<f64>, f64)> {
    let (trace, e) = data.step_energies(&adj.vehicle, &adj.post);
    let sim = data.windows_from_steps(&trace, &e);
    let feats = trip::trace_features(&adj.vehicle, &trace, data.channel);
    let cols: Vec<Vec<f64>> = (0..trip::DISCREPANCY_FEATURES)
        .map(|j| {
            let ej: Vec<f64> = feats.iter().zip(&trace).map(|(f, s)| f[j] * s.dt_s).collect();
            data.windows_from_steps(&trace, &ej)
        })
        .collect();
    let n = sim.len();
    let r: Vec<f64> = data.measured_j.iter().zip(&sim).map(|(m, s)| m - s).collect();
    let (w, fold) = (&data.weight, &data.fold);
    let sse = |s: &[f64]| (0..n).map(|i| w[i] * (data.measured_j[i] - s[i]).powi(2)).sum::<f64>();
    let e_without = sse(&sim);
    // Each group of terms is used only if it predicts held-out windows of
    // the calibration trip better (the transient terms help the Camry's
    // fuel a lot and the i3's battery energy little).
    let mut best: Option<(Vec<usize>, Vec<f64>, f64)> = None;
    let supported = |j: usize| cols[j].iter().filter(|x| x.abs() > 0.0).count() >= DISCREPANCY_MIN_SUPPORT_WINDOWS;
    for groups in trip::DISCREPANCY_GROUPS {
        let used: Vec<usize> = groups.iter().flat_map(|g| g.iter().copied()).filter(|&j| supported(j)).collect();
        let x: Vec<Vec<f64>> = (0..n).map(|i| used.iter().map(|&j| cols[j][i]).collect()).collect();
        let predict = |beta: &[f64], i: usize| x[i].iter().zip(beta).map(|(a, b)| a * b).sum::<f64>();
        let mut heldout = sim.clone();
        for k in 0..data.n_folds() {
            let beta = fit::ridge_ls(&x, &r, w, &|i| fold[i] != k, DISCREPANCY_RIDGE);
            for i in (0..n).filter(|&i| fold[i] == k) {
                heldout[i] = sim[i] + predict(&beta, i);
            }
        }
        let e_with = sse(&heldout);
        if e_with < (1.0 - DISCREPANCY_MIN_GAIN) * e_without && best.as_ref().map_or(true, |b| e_with < b.2) {
            best = Some((used, heldout, e_with));
        }
    }
    let (used, heldout, e_with) = best?;
    let x: Vec<Vec<f64>> = (0..n).map(|i| used.iter().map(|&j| cols[j][i]).collect()).collect();
    let beta = fit::ridge_ls(&x, &r, w, &|_| true, DISCREPANCY_RIDGE);
    let mut b = [0.0; trip::DISCREPANCY_FEATURES];
    for (&j, v) in used.iter().zip(beta) {
        b[j] = v;
    }
    let speed_max_mps = trace.iter().map(|s| 0.5 * (s.speed_start_mps + s.speed_end_mps)).fold(0.0, f64::max);
    let pos_max_w = feats.iter().map(|f| f[4]).fold(0.0, f64::max);
    Some((Discrepancy { beta: b, speed_max_mps, pos_max_w }, heldout, 100.0 * (1.0 - e_with / e_without.max(1e-300))))
}

/// A calibration constant at a bound that no car reaches says the trip holds
/// something the car's constants cannot carry (a wind, a load), which the
/// calibration would take to every later trip. A driveline loss of zero (a
/// coast-down's road load already holds the driveline's drag) and a regen
/// fraction of 0 or 1 are cars, not warnings.
fn bound_note(params: &[ParamReport]) -> Option<String> {
    let plausible = |p: &ParamReport| p.name == EffectKind::DrivelineLoss.name() || p.name == EffectKind::RegenFraction.name();
    let at: Vec<String> = params.iter().filter(|p| p.at_bound && !plausible(p)).map(|p| format!("{} at {} {}", p.name, magnitude_text(p.magnitude), p.unit)).collect();
    (!at.is_empty()).then(|| {
        format!(
            "the calibration put {} at its bound: no car goes further, so the trip holds something the car's constants cannot carry (a wind, a load, a road the log's elevation misses), and the calibration takes it to every trip diagnosed with it; another trip of the car, or several joined, may calibrate it better",
            at.join(", ")
        )
    })
}

/// When no discrepancy term predicts the calibration trip's held-out
/// windows better, what the calibrated model still misses there on the
/// whole is a bias that every later trip would carry: it is kept as the
/// term's constant alone, a power, so that the calibration reproduces its
/// own trip's energy. Returns the term and the windows' held-out
/// predictions (the constant fitted without each window's fold), as
/// `fit_discrepancy` does.
fn closing_power(data: &TripData, adj: &Adjusted) -> (Discrepancy, Vec<f64>) {
    let (trace, e) = data.step_energies(&adj.vehicle, &adj.post);
    let sim = data.windows_from_steps(&trace, &e);
    let dt: Vec<f64> = trace.iter().map(|s| s.dt_s).collect();
    let window_s = data.windows_from_steps(&trace, &dt);
    // The mean power error over the windows `take` keeps, W.
    let mean_w = |take: &dyn Fn(usize) -> bool| {
        let (r, t) = (0..sim.len()).filter(|&i| take(i)).fold((0.0, 0.0), |(r, t), i| (r + data.measured_j[i] - sim[i], t + window_s[i]));
        if t > 0.0 { r / t } else { 0.0 }
    };
    let mut heldout = sim.clone();
    for k in 0..data.n_folds() {
        let p = mean_w(&|i| data.fold[i] != k);
        for i in (0..sim.len()).filter(|&i| data.fold[i] == k) {
            heldout[i] = sim[i] + p * window_s[i];
        }
    }
    let mut beta = [0.0; trip::DISCREPANCY_FEATURES];
    beta[0] = mean_w(&|_| true);
    // A constant has no speed or power to extrapolate from.
    (Discrepancy { beta, speed_max_mps: f64::INFINITY, pos_max_w: f64::INFINITY }, heldout)
}

/// Stages of a calibration: each adds the best single effect or pair on top
/// of the previous ones while it lowers the held-out error by more than the
/// penalty.
pub const CALIBRATION_STAGES: usize = 3;

/// Calibrates a vehicle on one trip of the car: the effects that best
/// explain its gap are added to it, stage by stage (none if none helps).
pub fn calibrate(v: &Vehicle, trip: &MeasuredTrip) -> Result<(Adjusted, Calibration)> {
    let data = TripData::new(trip, v)?;
    let mut adj = Adjusted::new(v);
    let m_sum: f64 = data.measured_j.iter().sum();
    let mut gap_before = None;
    let mut params = Vec::new();
    // First the powertrain's own constants, which the thesis sets generically
    // (Table 3-4's standard motor, Table 3-9's engine; 4.4 shows the Leaf's
    // motor far better than the standard coefficients), fitted jointly.
    let constants = powertrain_constants(v);
    // The split at the motor shaft keeps its own constants (`adj.shaft`);
    // the whole-gap calibration does not start from them, which costs the
    // synthetic check more than it gains on real trips (docs/decisions.md).
    let shaft_cal = shaft::calibrate(trip, &data, &Adjusted::new(v));
    if constants.len() == 2 {
        let wrapped = WithFixed { inner: &data, post: Vec::new() };
        let fuel = fuel_kj(&data, &adj);
        let fit1 = |e: EffectKind| fit::fit_single(&wrapped, v, e, e.bounds(v, fuel), e.neutral(v));
        let (a, b) = (fit1(constants[0]), fit1(constants[1]));
        let pair = fit::fit_pair(&wrapped, v, &a, &b);
        let base = fit::baseline(&wrapped, v);
        gap_before = Some(gap_pct(m_sum, base.full_sim.iter().sum()));
        params.extend(pair.params.iter().map(|p| ParamReport { name: p.effect.name().into(), magnitude: p.value, unit: p.effect.unit().into(), uncertainty: p.uncertainty, at_bound: p.at_bound }));
        adj = adj.with(&pair.effects());
        adj.fixed = constants.clone();
    }
    for _ in 0..CALIBRATION_STAGES {
        let sel = select_with(&data, &adj, fuel_kj(&data, &adj), true, &[0]);
        gap_before.get_or_insert(sel.gap_before_pct);
        let Some(i) = sel.chosen else { break };
        let c = &sel.ranked[i];
        params.extend(effect_reports(&sel, &data)[i].params.clone());
        adj = adj.with(&c.effects());
    }
    // The discrepancy term, fitted on the calibrated model's residual; the
    // noise band is then judged on its held-out predictions.
    let mut discrepancy_gain_pct = None;
    let mut closing_w = None;
    let sim = match fit_discrepancy(&data, &adj) {
        Some((d, heldout, gain)) => {
            adj.discrepancy = Some(d);
            discrepancy_gain_pct = Some(gain);
            heldout
        }
        None => {
            let (d, heldout) = closing_power(&data, &adj);
            closing_w = Some(d.beta[0]);
            adj.discrepancy = Some(d);
            heldout
        }
    };
    // The noise band from how the calibrated model's gap varies between
    // 5-minute blocks of the calibration trip.
    let gaps: Vec<f64> = data
        .measured_j
        .chunks(BAND_BLOCK_WINDOWS)
        .zip(sim.chunks(BAND_BLOCK_WINDOWS))
        .filter(|(m, _)| m.len() * 2 >= BAND_BLOCK_WINDOWS)
        .map(|(m, s)| gap_pct(m.iter().sum(), s.iter().sum()))
        .collect();
    let mean = gaps.iter().sum::<f64>() / gaps.len().max(1) as f64;
    let sd = if gaps.len() > 1 { (gaps.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (gaps.len() - 1) as f64).sqrt() } else { 0.0 };
    adj.noise_gap_pct = (2.0 * sd).clamp(NOISE_GAP_PCT, BAND_MAX_PCT);
    // Its own trip's gap left on held-out windows.
    let gap_after = gap_pct(m_sum, sim.iter().sum());
    // The correlated part of what is left (the elevation's drift), from the
    // same held-out residual.
    let resid: Vec<f64> = data.measured_j.iter().zip(&sim).map(|(m, s)| m - s).collect();
    adj.drift = noise::DriftNoise::estimate(&resid, trip::WINDOW_S);
    // The split's own constants, on the shaft and the battery, when the
    // trip has a motor torque.
    let shaft_effects = shaft_cal.map(|(s, reports)| {
        adj.shaft = Some(Box::new(s));
        reports
    });
    let mut notes = data.notes.clone();
    notes.extend(bound_note(&params));
    let cal = Calibration { trip: data.name.clone(), effects: params, gap_before_pct: gap_before.unwrap_or(0.0), gap_after_pct: gap_after, noise_gap_pct: adj.noise_gap_pct, discrepancy_gain_pct, closing_w, drift: adj.drift, notes, shaft_effects };
    Ok((adj, cal))
}

/// A measured trip's windows for the vehicle, with the calibration's
/// discrepancy term and drift noise (as every diagnosis fits them).
fn prepared(adj: &Adjusted, trip: &MeasuredTrip) -> Result<TripData> {
    let mut data = TripData::new(trip, &adj.vehicle)?;
    data.discrepancy = adj.discrepancy.clone();
    data.drift = adj.drift;
    Ok(data)
}

/// Diagnoses a measured trip for an (optionally calibrated) vehicle, and
/// carries the chosen effect to a second trip when one is given.
pub fn diagnose(adj: &Adjusted, trip: &MeasuredTrip, validate: Option<&MeasuredTrip>) -> Result<Diagnosis> {
    diagnose_with(adj, trip, validate, false)
}

/// [`diagnose`], and with `way_back` (the second trip is the same road
/// driven the other way) the two trips also fitted together as one road out
/// and back (`Validation.out_and_back`).
pub fn diagnose_with(adj: &Adjusted, trip: &MeasuredTrip, validate: Option<&MeasuredTrip>, way_back: bool) -> Result<Diagnosis> {
    let data = prepared(adj, trip)?;
    let fuel = fuel_kj(&data, adj);
    let sel = select(&data, adj, fuel);
    let reports = effect_reports(&sel, &data);
    let m_sum: f64 = data.measured_j.iter().sum();
    let s_sum: f64 = sel.baseline.full_sim.iter().sum();
    let chosen = chosen_effects(&sel);
    let mut corrected = sel.chosen.map_or_else(|| sel.baseline.full_sim.clone(), |i| sel.ranked[i].heldout_sim.clone());
    let mut verdict = (sel.verdict.clone(), chosen.iter().map(|(e, _)| e.name().to_string()).collect::<Vec<_>>(), sel.reason.clone(), sel.ties.iter().map(|e| e.name().to_string()).collect::<Vec<_>>());
    let mut verdict_params = sel.chosen.map(|i| reports[i].params.clone()).unwrap_or_default();
    // The split at the motor shaft, when the log has the torque: each side
    // diagnosed on its own; an effect found on either side is the verdict.
    let shaft_adj = adj.shaft.as_deref().unwrap_or(adj);
    let split = shaft::split(trip, &data, shaft_adj);
    let mut split_steps = None;
    let mut split_effects = None;
    if let Some((sp, road_sel, pt_sel)) = &split {
        if let Some(c) = shaft::combined(&data, shaft_adj, sp, road_sel, pt_sel) {
            split_steps = Some((c.steps_all, c.steps_heldout));
            split_effects = Some(c.effects_all);
            corrected = c.heldout_sim;
            verdict = (c.verdict, c.effects, c.reason, c.ties);
            verdict_params = c.params;
        }
    }
    let gap_after_pct = gap_pct(m_sum, corrected.iter().sum());
    // Where: step residuals before and with the chosen effect (all-data fit),
    // and held out; from the split's model when the split gave the verdict.
    let mut post = adj.post.clone();
    let (trace, e0) = data.step_energies(&adj.vehicle, &post);
    let correction = data.discrepancy_steps_j(&adj.vehicle, &trace);
    let after = adj.with(&chosen);
    post = after.post.clone();
    let where_ = match &split_steps {
        // Before: the model as the whole gap sees it (as `simulated_kj`);
        // after: the split's model with its effects (as `corrected_kj`).
        Some((s1, sh)) => shares(&data, &trace, &e0, &correction, s1, sh),
        None => {
            let (_, e1) = data.step_energies(&after.vehicle, &post);
            let e_heldout = heldout_steps(&data, adj, &trace, &sel).unwrap_or_else(|| e1.clone());
            shares(&data, &trace, &e0, &correction, &e1, &e_heldout)
        }
    };
    let end_distance_m = data.edges_s[1..].iter().map(|&t| {
        let i = trace.partition_point(|s| s.time_s < t);
        trace.get(i.min(trace.len().saturating_sub(1))).map_or(0.0, |s| s.distance_m)
    });
    let windows = WindowSeries {
        end_time_s: data.edges_s[1..].to_vec(),
        end_distance_m: end_distance_m.collect(),
        measured_kj: data.measured_j.iter().map(|x| x / 1000.0).collect(),
        simulated_kj: sel.baseline.full_sim.iter().map(|x| x / 1000.0).collect(),
        corrected_kj: corrected.iter().map(|x| x / 1000.0).collect(),
        fold: data.fold.clone(),
    };
    let validation = match validate {
        Some(other) => {
            let d2 = prepared(adj, other)?;
            let m2: f64 = d2.measured_j.iter().sum();
            // One run before and one with the effect: the totals (over the
            // windows, as every fit counts them) and the regimes from them.
            let (trace2, v0) = d2.step_energies(&adj.vehicle, &adj.post);
            // With the split's verdict, its effects on its own vehicle (the
            // whole model without the calibration's battery terms).
            let v1 = match &split_effects {
                Some(eff) => {
                    let a = shaft_adj.with(eff);
                    shaft::plain(&d2).step_energies(&a.vehicle, &a.post).1
                }
                None => d2.step_energies(&after.vehicle, &after.post).1,
            };
            let s_before: f64 = d2.windows_from_steps(&trace2, &v0).iter().sum();
            let s_after: f64 = d2.windows_from_steps(&trace2, &v1).iter().sum();
            let by_regime = shares(&d2, &trace2, &v0, &d2.discrepancy_steps_j(&adj.vehicle, &trace2), &v1, &v1).into_iter().filter(|s| s.group == "regime").collect();
            let (gap_before_pct, gap_after_pct) = (gap_pct(m2, s_before), gap_pct(m2, s_after));
            // A headwind the first trip could not tell from the verdict: the
            // second trip as the way back, with that wind from behind.
            let wind_named = named_effects(&verdict.0, &verdict.3).contains(&EffectKind::Headwind);
            let headwind = sel.ranked.iter().filter(|_| wind_named).find(|c| c.params.len() == 1 && c.params[0].effect == EffectKind::Headwind && !c.any_at_bound());
            let turned_wind = headwind.map(|c| {
                let w = c.params[0].value;
                let a = adj.with(&[(EffectKind::Headwind, -w)]);
                let e = d2.step_energies(&a.vehicle, &a.post).1;
                TurnedWind { headwind_mps: w, gap_after_pct: gap_pct(m2, d2.windows_from_steps(&trace2, &e).iter().sum()) }
            });
            let out_and_back = way_back.then(|| out_and_back::fit(adj, &data, &d2));
            let out_and_back_at_shaft = if way_back { shaft::out_and_back((trip, &data), (other, &d2), shaft_adj) } else { None };
            let (carry, carry_text) = carry_reading(&verdict.0, &verdict.3, gap_before_pct, gap_after_pct, trip_band_pct(adj.noise_gap_pct, d2.measured_j.len()), turned_wind);
            Some(Validation { trip: d2.name.clone(), measured_kj: m2 / 1000.0, simulated_kj: s_before / 1000.0, corrected_kj: s_after / 1000.0, gap_before_pct, gap_after_pct, by_regime, turned_wind, out_and_back, out_and_back_at_shaft, carry, carry_text })
        }
        None => None,
    };
    let mut notes = data.notes.clone();
    notes.insert(0, match adj.vehicle.model.form {
        crate::model::Form::Thesis => "model: the thesis form, which the diagnosis' candidate effects and check were built on (`--model default`, or a vehicle file's `model`, picks the default form)".to_string(),
        crate::model::Form::Default => format!("model: {} (the diagnosis' candidate effects and check were built on the thesis form)", adj.vehicle.model.describe()),
    });
    if !adj.applied.is_empty() {
        notes.push(format!("vehicle calibrated first with {}", adj.applied.iter().map(|(e, x)| format!("{} = {x:.3}", e.name())).collect::<Vec<_>>().join(", ")));
    }
    if let Some(p) = adj.discrepancy.as_ref().and_then(Discrepancy::constant_w) {
        notes.push(format!("the calibrated model's mean power error on its own trip ({p:+.0} W; no term in speed or power predicted its windows better) is added to the model, so the calibration reproduces its trip's energy"));
    } else if adj.discrepancy.is_some() {
        notes.push("the calibration's discrepancy term (what the calibrated model still missed on its trip, linear in speed, flat-road power and, where they helped, its changes and transients) is added to the model".into());
    }
    if adj.discrepancy.is_some() {
        notes.extend(negative_fuel_note(data.channel, &where_));
    }
    if let Some(n) = &adj.drift {
        notes.push(format!("fits are whitened for the calibration's drifting window error ({:.1} kJ, correlation time {:.0} s; e.g. the elevation's)", n.drift_j / 1000.0, n.tau_s));
    }
    let hint = tie_hint(&verdict.0, &verdict.3);
    Ok(Diagnosis {
        trip: data.name.clone(),
        vehicle: adj.vehicle.id.clone(),
        channel: data.channel,
        duration_s: data.route.total_time_s(),
        distance_m: data.route.total_distance_m(),
        mean_ambient_c: data.mean_ambient_c,
        measured_kj: m_sum / 1000.0,
        simulated_kj: s_sum / 1000.0,
        gap_before_pct: sel.gap_before_pct,
        gap_after_pct,
        verdict: verdict.0,
        verdict_effects: verdict.1,
        verdict_params,
        verdict_reason: verdict.2,
        verdict_ties: verdict.3,
        verdict_hint: hint.map(|h| h.text.to_string()),
        verdict_hint_way_back: hint.is_some_and(|h| h.way_back),
        noise_band_pct: sel.band_pct,
        where_,
        effects: reports,
        windows,
        n_windows: data.measured_j.len(),
        n_folds: data.n_folds(),
        calibration: None,
        validation,
        shaft: split.map(|s| s.0),
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hint(verdict: &str, ties: &[&str]) -> Option<TieHint> {
        tie_hint(verdict, &ties.iter().map(|s| s.to_string()).collect::<Vec<_>>())
    }

    /// Without a term in speed or power, a calibration keeps its model's
    /// mean power error: on the model's own UDDS measured with 150 W more
    /// throughout, the constant is that 150 W, and fitted without each
    /// fold it predicts the fold's windows with about the same.
    #[test]
    fn the_closing_power_is_the_calibrated_models_mean_power_error() {
        let v = Vehicle::from_spec(&crate::presets::preset("i3-2014").unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        let p = format!("{}/routes/cycles/udds.csv", env!("CARGO_MANIFEST_DIR"));
        let route = crate::io::route_csv::parse(&p, &std::fs::read_to_string(&p).unwrap()).unwrap();
        let res = crate::sim::simulate(&v, &route, &crate::sim::SimOptions::default()).unwrap();
        let mut csv = String::from("time_s,speed_mps,battery_power_kw\n0,0,0\n");
        for s in &res.trace {
            // The step's mean speed and power, at its end (1 Hz cycle steps).
            csv += &format!("{},{},{}\n", s.time_s, s.speed_end_mps, (s.battery_terminal_w + 150.0) / 1000.0);
        }
        let trip = crate::io::measured::parse("udds-150w.csv", &csv).unwrap();
        let data = TripData::new(&trip, &v).unwrap();
        let (d, heldout) = closing_power(&data, &Adjusted::new(&v));
        let w = d.constant_w().expect("a constant alone");
        // (149.7 W: the log read as trapezoids between its 1 Hz samples)
        assert!((w - 150.0).abs() < 2.0, "closing power {w:.1} W");
        // The held-out predictions close the trip's total as well.
        let (m, h): (f64, f64) = (data.measured_j.iter().sum(), heldout.iter().sum());
        assert!(gap_pct(m, h).abs() < 0.1, "held-out gap {:+.3} %", gap_pct(m, h));
    }

    fn param(magnitude: f64, uncertainty: f64, unit: &str) -> String {
        ParamReport { name: "x".into(), magnitude, unit: unit.into(), uncertainty, at_bound: false }.text()
    }

    /// A fitted magnitude is shown to the decimal its uncertainty's second
    /// significant digit sits at (as the page shows it), never as "-0".
    #[test]
    fn a_magnitude_is_shown_to_its_uncertainty() {
        assert_eq!(param(1835.235, 177.205, "W added"), "1835 ± 177 W added");
        assert_eq!(param(0.80678, 0.03214, "fraction captured"), "0.807 ± 0.032 fraction captured");
        assert_eq!(param(5.0912, 2.675, "m/s"), "5.1 ± 2.7 m/s");
        assert_eq!(param(139.077, 29.743, "kg added"), "139 ± 30 kg added");
        assert_eq!(param(1.4999, 0.187, "× c_rr"), "1.50 ± 0.19 × c_rr");
        // Unknown uncertainty: the magnitude's own two digits.
        assert_eq!(param(-0.0004, 0.0, ""), "-0.0004 ± 0.0000");
        assert_eq!(param(-0.00004, 0.02, "m/s"), "0.000 ± 0.020 m/s");
        assert_eq!(magnitude_text(420.0), "420");
        assert_eq!(magnitude_text(0.2491), "0.249");
        assert_eq!(magnitude_text(-0.0001), "0.000");
        assert_eq!(digits_for(f64::NAN, f64::NAN), 2);
    }

    fn share(group: &str, regime: &str, measured_kj: f64, simulated_kj: f64, correction_kj: f64) -> Share {
        Share { group: group.into(), regime: regime.into(), time_s: 100.0, measured_kj, simulated_kj, correction_kj, residual_kj: measured_kj - simulated_kj, gap_share_pct: 0.0, residual_after_kj: 0.0, residual_after_heldout_kj: 0.0 }
    }

    /// A part of the trip whose model fuel is below zero is named with what
    /// the model and the discrepancy term each put there; a battery's
    /// negative energy (recovered) is not a fault, nor is fuel at or above
    /// zero.
    #[test]
    fn fuel_below_zero_in_a_regime_is_explained_by_its_discrepancy_term() {
        let rows = [share("regime", "brake", 1687.0, -191.0, -1936.0), share("regime", "idle", 1622.0, 1152.0, 146.0), share("acceleration", "< −1 m/s²", 309.0, -585.0, -1142.0)];
        let note = negative_fuel_note(Channel::Fuel, &rows).expect("a note");
        assert!(note.contains("regime brake (-191 kJ: the calibrated model 1745 kJ, the term -1936 kJ; measured 1687 kJ)"), "{note}");
        assert!(note.contains("acceleration < −1 m/s² (-585 kJ: the calibrated model 557 kJ"), "{note}");
        assert!(!note.contains("idle"), "{note}");
        assert_eq!(negative_fuel_note(Channel::Battery, &rows), None);
        assert_eq!(negative_fuel_note(Channel::Fuel, &rows[1..2]), None);
    }

    /// Every tie gets the kind of trip that separates its effects, and only
    /// a wind against the car's own road load is sent to the way back.
    #[test]
    fn each_tie_names_the_trip_that_separates_it() {
        assert_eq!(hint("rolling_resistance", &[]), None);
        assert_eq!(hint("none", &[]), None);
        for (v, t) in [("headwind", "rolling_resistance"), ("aero_drag", "headwind"), ("headwind", "aero_drag")] {
            let h = hint(v, &[t]).unwrap();
            assert!(h.way_back && h.text.contains("driven the other way"), "{v}/{t}: {h:?}");
        }
        let h = hint("rolling_resistance", &["aero_drag"]).unwrap();
        assert!(!h.way_back && h.text.contains("square of the speed"), "{h:?}");
        let h = hint("accessory_power", &["mass"]).unwrap();
        assert!(!h.way_back && h.text.contains("accelerations"), "{h:?}");
        let h = hint("driveline_loss", &["accessory_power"]).unwrap();
        assert!(!h.way_back && h.text.contains("standstill"), "{h:?}");
        let h = hint("regen_fraction", &["motor_efficiency"]).unwrap();
        assert!(!h.way_back && h.text.contains("varied speeds"), "{h:?}");
        // A pair verdict's ties: the wind is found among all of them.
        assert!(hint("rolling_resistance", &["driveline_loss", "headwind"]).unwrap().way_back);
    }
}

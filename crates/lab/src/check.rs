//! The withheld-effect check: synthetic "measured" trips from an independent
//! forward-facing simulation (`crate::synth`), each with one effect injected
//! at a realistic magnitude (or none), diagnosed without being told which.
//! The confusion matrix, magnitude errors and held-out gaps are what show
//! the diagnosis works.
//!
//! Procedure per car, as a user would do it: calibrate the model once on a
//! trip of the car without any effect (a dynamometer session of UDDS, HWFET
//! and US06, as ANL's D3 tests are), then diagnose every test trip with the
//! calibrated vehicle: UDDS and HWFET driven again (other seeds: other
//! driver wander and sensor noise), the thesis' Town 1 and Bypass 1, and
//! hilly variants — routes the calibration never saw.

use std::collections::BTreeMap;

use serde::Serialize;

use ecoroute_diagnosis::effects::{EffectKind, Verdict};
use ecoroute_diagnosis::{calibrate, diagnose_with, Adjusted};
use crate::error::Result;
use crate::io::{measured, route_csv};
use crate::route::Route;
use crate::synth::{self, Injection, Noise, SynthCar, Target};
use crate::vehicle::Vehicle;

const UDDS: &str = include_str!("../../../routes/cycles/udds.csv");
const HWFET: &str = include_str!("../../../routes/cycles/hwfet.csv");
const US06: &str = include_str!("../../../routes/cycles/us06.csv");
const TOWN1: &str = include_str!("../../../routes/thesis/town1.csv");
const BYPASS1: &str = include_str!("../../../routes/thesis/bypass1.csv");

/// Rolling hills for the hilly variants: ±15 m over 2 km (grades up to ±4.7 %).
pub const HILL_AMPLITUDE_M: f64 = 15.0;
pub const HILL_WAVELENGTH_M: f64 = 2000.0;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    pub vehicle: String,
    pub route: String,
    pub injected: Verdict,
    pub truth_magnitude: Option<f64>,
    pub identified: Verdict,
    pub verdict_effects: Vec<EffectKind>,
    /// The identified effect's fitted magnitude (when it is the injected one).
    pub fitted_magnitude: Option<f64>,
    pub magnitude_error_pct: Option<f64>,
    pub gap_before_pct: f64,
    pub gap_after_pct: f64,
    pub seed: u64,
    /// The best-ranked candidate and the significance of its held-out gain.
    pub best_candidate: Option<String>,
    pub best_z: Option<f64>,
    pub best_improvement_pct: Option<f64>,
    /// Candidates the verdict could not be told apart from on this trip.
    pub ties: Vec<EffectKind>,
    /// The injected effect's true size: (energy with − without it, same
    /// seed) / without, % — what the diagnosis would have to see.
    pub effect_pct: Option<f64>,
    /// The noise band the trip's gap was judged against, ±%.
    pub band_pct: f64,
    /// Every single candidate ranked: name, fitted magnitude, score
    /// relative to the best (for the developer tools; not in the JSON).
    #[serde(skip)]
    pub candidates: Vec<(String, f64, f64)>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    pub noise_level: f64,
    pub calibrations: Vec<ecoroute_diagnosis::Calibration>,
    pub cases: Vec<CaseResult>,
    /// injected → identified → count.
    pub confusion: BTreeMap<String, BTreeMap<String, usize>>,
    /// Share of trips with an effect whose effect was identified, %.
    pub identification_pct: f64,
    /// Share of no-effect trips diagnosed `none`, %.
    pub none_pct: f64,
    pub median_magnitude_error_pct: f64,
    /// Median over trips with an effect of |gap after| / |gap before| (held out).
    pub median_gap_ratio: f64,
    pub median_gap_before_pct: f64,
    pub median_gap_after_pct: f64,
    /// Share of trips with an effect whose effect is the verdict or one of
    /// the candidates the diagnosis says it cannot tell apart from it, %
    /// (not the target: a measure of how many misses are such ties).
    pub identified_or_tied_pct: f64,
    /// Trips with an effect larger than their noise band, and the share of
    /// them identified, % (the others are within what the calibrated model
    /// can be expected to agree to, unless their signature is strong).
    pub above_band_n: usize,
    pub above_band_identification_pct: f64,
}

fn route(name: &str, text: &str) -> Route {
    route_csv::parse(name, text).expect("bundled routes parse")
}

/// The test routes: three cycles, two thesis routes, two hilly variants.
pub fn targets(quick: bool) -> Vec<Target> {
    let udds = Target::from_route(&route("udds", UDDS));
    let hwfet = Target::from_route(&route("hwfet", HWFET));
    let mut t = vec![udds.clone(), hwfet.clone()];
    if !quick {
        t.push(Target::from_route(&route("town1", TOWN1)));
        t.push(Target::from_route(&route("bypass1", BYPASS1)));
    }
    t.push(udds.hilly(HILL_AMPLITUDE_M, HILL_WAVELENGTH_M));
    if !quick {
        t.push(hwfet.hilly(HILL_AMPLITUDE_M, HILL_WAVELENGTH_M));
    }
    t
}

/// Injections at realistic magnitudes (the ranges of the issue: heater
/// 1.5–4 kW, 100–400 kg, headwind 3–8 m/s, regen fraction 0.3–0.6, tyres
/// +20–40 %, cold start), and no effect twice.
pub fn injections(bev: bool, quick: bool) -> Vec<Injection> {
    let mut v = vec![Injection::None, Injection::None];
    let pick = |xs: [f64; 3]| -> Vec<f64> { if quick { vec![xs[1]] } else { xs.to_vec() } };
    for w in pick([1500.0, 2500.0, 4000.0]) {
        v.push(Injection::AccessoryPower { watts: w });
    }
    for kg in pick([100.0, 250.0, 400.0]) {
        v.push(Injection::Mass { kg });
    }
    for mps in pick([3.0, 5.0, 8.0]) {
        v.push(Injection::Headwind { mps });
    }
    for f in pick([1.2, 1.3, 1.4]) {
        v.push(Injection::RollingResistance { factor: f });
    }
    if bev {
        for f in pick([0.3, 0.45, 0.6]) {
            v.push(Injection::RegenFraction { fraction: f });
        }
    } else {
        for c in pick([20.0, 5.0, -7.0]) {
            v.push(Injection::ColdStart { ambient_c: c });
        }
    }
    v
}

/// Ambient of the BEV's heater trips, °C: a heater runs in winter (the TU
/// Munich winter trips were at 3–6 °C), so those trips are driven on a cold
/// day, road load and battery included, while the calibration drive and
/// every other trip keep the generator's default day (24 °C BEV, 22 °C
/// conventional). The conventional car's accessory load stays at 22 °C.
pub const HEATER_DAY_C: f64 = 2.0;

/// The calibration drive: a dynamometer session of UDDS, HWFET and US06
/// (as ANL's D3 tests are), driven once with its own seed.
pub fn calibration_target() -> Target {
    let parts = [route("udds", UDDS), route("hwfet", HWFET), route("us06", US06)];
    let r = Route::concat("calibration drive (UDDS + HWFET + US06)", &[&parts[0], &parts[1], &parts[2]]).expect("bundled routes join");
    Target::from_route(&r)
}

fn median(mut xs: Vec<f64>) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

fn trip_of(t: &synth::SynthTrip) -> Result<measured::MeasuredTrip> {
    measured::parse(&t.name, &t.csv)
}

/// Runs the check for the given presets (ids) at a noise level.
pub fn run(vehicle_ids: &[&str], noise_level: f64, quick: bool) -> Result<CheckReport> {
    run_seeded(vehicle_ids, noise_level, quick, 0)
}

/// [`run`] with every seed (calibration drive and test trips) shifted by
/// `offset`: other driver wander and sensor noise, the same cars and effects.
/// Method work is tuned on other offsets than the reported set (0); the CLI
/// takes it from `ECOROUTE_CHECK_SEED_OFFSET`.
pub fn run_seeded(vehicle_ids: &[&str], noise_level: f64, quick: bool, offset: u64) -> Result<CheckReport> {
    run_with(vehicle_ids, noise_level, quick, offset, Logs::default())
}

/// Channels the synthetic logs have beyond the standard set (speed,
/// elevation, ambient and the energy channel), and whether each trip comes
/// with its way back.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Logs {
    /// The BEV's logs also have the motor torque, as the TU Munich logs do,
    /// so its diagnoses split the gap at the motor shaft (`ecoroute_diagnosis::shaft`).
    pub motor_torque: bool,
    /// The conventional car's logs also have the engine speed, as an OBD
    /// logger reads it, which the model's engine then runs at.
    pub engine_speed: bool,
    /// Each trip is also driven back (`Target::reversed`, its own seed
    /// [`WAY_BACK_SEED`] later, a headwind turned round, every other effect
    /// the same), and the verdict is the two fitted together
    /// (`ecoroute_diagnosis::out_and_back`). Not the one-trip check.
    pub way_back: bool,
    /// The model's form the diagnosis runs on; None: the thesis form, as
    /// `ecoroute_diagnosis::diagnosis_spec` picks it.
    pub model: Option<crate::model::Form>,
}

/// Seed distance between a check trip and its way back.
pub const WAY_BACK_SEED: u64 = 500_000;

/// The effect on the way back: the same, with a headwind turned round.
pub fn way_back_injection(inj: Injection) -> Injection {
    match inj {
        Injection::Headwind { mps } => Injection::Headwind { mps: -mps },
        other => other,
    }
}

/// One case of the check: a car calibrated on its own synthetic drive, and
/// a synthetic trip of it on a target with one injection.
pub struct Case<'a> {
    pub vehicle_id: &'a str,
    pub bev: bool,
    pub adj: &'a Adjusted,
    /// The car the trip was driven with (a BEV's heater trips: a cold day).
    pub car: &'a SynthCar,
    pub target: &'a Target,
    pub injection: Injection,
    pub seed: u64,
    pub trip: synth::SynthTrip,
}

/// The check's experiment loop, shared by the check and its ceiling: every
/// car calibrated on its calibration drive (`on_calibration` gets each
/// calibration), then every target × injection driven with its seed.
pub fn each_case(vehicle_ids: &[&str], noise: Noise, quick: bool, offset: u64, logs: Logs, mut on_calibration: impl FnMut(ecoroute_diagnosis::Calibration), mut f: impl FnMut(Case) -> Result<()>) -> Result<()> {
    for (vi, id) in vehicle_ids.iter().enumerate() {
        let spec = crate::presets::preset(id)?.in_form(logs.model.unwrap_or(crate::model::Form::Thesis));
        let v = Vehicle::from_spec(&spec)?;
        let car = SynthCar { log_motor_torque: logs.motor_torque, log_engine_speed: logs.engine_speed, ..SynthCar::from_spec(&spec)? };
        let bev = v.engine.is_none();
        let cal_trip = synth::generate(&car, &calibration_target(), Injection::None, noise, offset + 1000 + vi as u64);
        let (adj, cal) = calibrate(&v, &trip_of(&cal_trip)?)?;
        on_calibration(cal);
        let mut k = 0;
        for target in targets(quick) {
            for inj in injections(bev, quick) {
                let seed = case_seed(offset, vi, k);
                k += 1;
                let c = case_car(&car, bev, inj);
                let trip = synth::generate(&c, &target, inj, noise, seed);
                f(Case { vehicle_id: id, bev, adj: &adj, car: &c, target: &target, injection: inj, seed, trip })?;
            }
        }
    }
    Ok(())
}

/// [`run_seeded`] with more channels in the logs (calibration drive and
/// test trips alike).
pub fn run_with(vehicle_ids: &[&str], noise_level: f64, quick: bool, offset: u64, logs: Logs) -> Result<CheckReport> {
    let noise = Noise { level: noise_level };
    let mut cases = Vec::new();
    let mut calibrations = Vec::new();
    each_case(vehicle_ids, noise, quick, offset, logs, |cal| calibrations.push(cal), |c| {
        let back = if logs.way_back { Some(trip_of(&synth::generate(c.car, &c.target.reversed(), way_back_injection(c.injection), noise, c.seed + WAY_BACK_SEED))?) } else { None };
        cases.push(one(c.adj, c.vehicle_id, &c.target.name, &c.trip, back.as_ref(), c.seed)?);
        Ok(())
    })?;
    Ok(summarise(noise_level, calibrations, cases))
}

/// The seed of case `k` (routes × injections in order) of the `vi`-th car.
pub fn case_seed(offset: u64, vi: usize, k: usize) -> u64 {
    offset + 1 + 10_000 * vi as u64 + k as u64 + 1
}

/// The car a case is driven with: a BEV's heater trips on the cold day.
pub fn case_car(car: &SynthCar, bev: bool, inj: Injection) -> SynthCar {
    if bev && matches!(inj, Injection::AccessoryPower { .. }) {
        SynthCar { ambient_c: Some(HEATER_DAY_C), ..car.clone() }
    } else {
        car.clone()
    }
}

/// The verdict a case's injection calls for: the effect the generator added
/// (its own physics, named as the diagnosis names the effect).
pub fn truth(inj: Injection) -> Verdict {
    Verdict::Effect(match inj {
        Injection::None => return Verdict::None,
        Injection::AccessoryPower { .. } => EffectKind::AccessoryPower,
        Injection::Mass { .. } => EffectKind::Mass,
        Injection::Headwind { .. } => EffectKind::Headwind,
        Injection::RegenFraction { .. } => EffectKind::RegenFraction,
        Injection::RollingResistance { .. } => EffectKind::RollingResistance,
        Injection::AeroDrag { .. } => EffectKind::AeroDrag,
        Injection::ColdStart { .. } => EffectKind::ColdStart,
    })
}

/// One trip's case; with `back` (its way back) judged on the two fitted
/// together, the gaps the first trip's (held out).
fn one(adj: &Adjusted, id: &str, route: &str, st: &synth::SynthTrip, back: Option<&measured::MeasuredTrip>, seed: u64) -> Result<CaseResult> {
    let mut d = diagnose_with(adj, &trip_of(st)?, back, back.is_some())?;
    if let Some(j) = d.validation.take().and_then(|v| v.out_and_back) {
        (d.verdict, d.verdict_params, d.verdict_ties) = (j.verdict, j.params, j.ties);
        d.verdict_effects = d.verdict_params.iter().filter_map(|p| EffectKind::from_name(&p.name)).collect();
        (d.gap_before_pct, d.gap_after_pct) = (j.out_gap_before_pct, j.out_gap_after_pct);
    }
    let injected = truth(st.injection);
    let fitted_magnitude = if d.verdict == injected {
        d.verdict_params.iter().find(|p| p.name == injected.name()).map(|p| p.magnitude)
    } else {
        None
    };
    let magnitude_error_pct = match (fitted_magnitude, st.truth_magnitude) {
        (Some(f), Some(t)) if t != 0.0 => Some(100.0 * (f - t).abs() / t.abs()),
        _ => None,
    };
    Ok(CaseResult {
        vehicle: id.to_string(),
        route: route.to_string(),
        injected,
        truth_magnitude: st.truth_magnitude,
        identified: d.verdict,
        verdict_effects: d.verdict_effects.clone(),
        fitted_magnitude,
        magnitude_error_pct,
        gap_before_pct: d.gap_before_pct,
        gap_after_pct: d.gap_after_pct,
        seed,
        best_candidate: d.effects.first().map(|e| e.name.clone()),
        best_z: d.effects.first().and_then(|e| e.heldout_z),
        best_improvement_pct: d.effects.first().map(|e| e.fit_improvement_pct),
        ties: d.verdict_ties.clone(),
        effect_pct: st.truth_magnitude.map(|_| 100.0 * (st.energy_j - st.energy_without_j) / st.energy_without_j.abs().max(1e-9)),
        band_pct: d.noise_band_pct,
        candidates: d.effects.iter().filter(|e| e.params.len() == 1).map(|e| (e.name.clone(), e.magnitude, e.score_rel)).collect(),
    })
}

fn summarise(noise_level: f64, calibrations: Vec<ecoroute_diagnosis::Calibration>, cases: Vec<CaseResult>) -> CheckReport {
    let mut confusion: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    for c in &cases {
        *confusion.entry(c.injected.to_string()).or_default().entry(c.identified.to_string()).or_default() += 1;
    }
    let with: Vec<&CaseResult> = cases.iter().filter(|c| c.injected != "none").collect();
    let without: Vec<&CaseResult> = cases.iter().filter(|c| c.injected == "none").collect();
    let pct = |n: usize, d: usize| if d > 0 { 100.0 * n as f64 / d as f64 } else { f64::NAN };
    let above: Vec<&&CaseResult> = with.iter().filter(|c| c.effect_pct.is_some_and(|e| e.abs() > c.band_pct)).collect();
    CheckReport {
        identified_or_tied_pct: pct(with.iter().filter(|c| c.identified == c.injected || c.injected.effect().is_some_and(|e| c.ties.contains(&e))).count(), with.len()),
        above_band_n: above.len(),
        above_band_identification_pct: pct(above.iter().filter(|c| c.identified == c.injected).count(), above.len()),
        noise_level,
        identification_pct: pct(with.iter().filter(|c| c.identified == c.injected).count(), with.len()),
        none_pct: pct(without.iter().filter(|c| c.identified == "none").count(), without.len()),
        median_magnitude_error_pct: median(with.iter().filter_map(|c| c.magnitude_error_pct).collect()),
        median_gap_ratio: median(with.iter().filter(|c| c.gap_before_pct.abs() > 0.0).map(|c| c.gap_after_pct.abs() / c.gap_before_pct.abs()).collect()),
        median_gap_before_pct: median(with.iter().map(|c| c.gap_before_pct.abs()).collect()),
        median_gap_after_pct: median(with.iter().map(|c| c.gap_after_pct.abs()).collect()),
        calibrations,
        cases,
        confusion,
    }
}

impl CheckReport {
    /// The confusion matrix as a Markdown table (rows injected, columns identified).
    pub fn confusion_markdown(&self) -> String {
        let mut cols: Vec<String> = self.confusion.values().flat_map(|m| m.keys().cloned()).collect();
        cols.sort();
        cols.dedup();
        let mut s = format!("| injected \\ identified | {} | n | correct |\n|---|{}---|---|\n", cols.join(" | "), "---|".repeat(cols.len()));
        for (inj, row) in &self.confusion {
            let n: usize = row.values().sum();
            let ok = row.get(inj).copied().unwrap_or(0);
            let cells: Vec<String> = cols.iter().map(|c| row.get(c).map_or(String::new(), |k| k.to_string())).collect();
            s += &format!("| {inj} | {} | {n} | {:.0} % |\n", cells.join(" | "), 100.0 * ok as f64 / n.max(1) as f64);
        }
        s
    }
}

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

pub mod adjusted;
pub mod calibrated;
pub mod calibration;
pub mod discrepancy;
pub mod effects;
pub mod fit;
pub mod inertia;
pub mod noise;
pub mod out_and_back;
pub mod report;
pub mod selection;
pub mod shaft;
pub mod table;
pub mod text;
pub mod trip;
pub mod words;

use ecoroute_io as io;
use ecoroute_model::{balance, error, glider, model, route, sim, units, vehicle};


use crate::error::Result;
use crate::io::measured::MeasuredTrip;
use effects::{EffectKind, Verdict};
use fit::Observer;
pub use trip::{Channel, Discrepancy, TripData};

pub use adjusted::*;
pub use calibration::*;
pub use discrepancy::*;
pub use report::*;
pub use selection::*;
pub use text::*;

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

/// Below this mean ambient a trip is cold, °C: a heater runs, and the road
/// load departs from the 20 °C coast-down by more than the air density and
/// ISO 28580's tyre correction say (tyres that warm up over the trip, wet
/// or snowy roads).
pub const COLD_C: f64 = 10.0;

/// The combined cold-weather reading: on a cold trip a load alone would
/// absorb the cold road's extra rolling resistance as heater watts (the
/// whole-gap fit read 1.77, 1.55 and 2.40 kW for the 1.45, 1.27 and
/// 1.94 kW logged on TripB16, B17 and B23), so a load is read together
/// with the rolling resistance, the pair fitted on the same folds, when it
/// is among the candidates and at no bound. The verdict stays the load;
/// the pair's ties and score are reported as they are.
fn cold_reading(sel: &mut Selection, ambient_c: Option<f64>) {
    let cold = ambient_c.is_some_and(|t| t < COLD_C);
    let Some(i) = sel.chosen.filter(|_| cold) else { return };
    let is = |c: &fit::Candidate, kinds: &[EffectKind]| c.params.len() == kinds.len() && kinds.iter().all(|k| c.params.iter().any(|p| p.effect == *k));
    if !is(&sel.ranked[i], &[EffectKind::AccessoryPower]) {
        return;
    }
    if let Some(j) = sel.ranked.iter().position(|c| is(c, &[EffectKind::AccessoryPower, EffectKind::RollingResistance]) && !c.any_at_bound()) {
        sel.chosen = Some(j);
        sel.reason = format!("{}; read at {:.1} °C together with the rolling resistance (a combined cold-weather reading: the heater and the cold road, which a load alone absorbs)", sel.reason, ambient_c.unwrap_or(f64::NAN));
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

/// Student's t, 97.5 % quantile, for `df` degrees of freedom: a 95 %
/// interval for one more trip from the spread of a few.
pub fn student_t975(df: usize) -> f64 {
    const T: [f64; 10] = [12.71, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228];
    T.get(df.wrapping_sub(1)).copied().unwrap_or(1.96 + 2.4 / df.max(1) as f64)
}

fn gap_pct(measured: f64, simulated: f64) -> f64 {
    if measured.abs() > 0.0 {
        100.0 * (measured - simulated) / measured.abs()
    } else {
        0.0
    }
}

/// Simulated fuel energy of a trip (bounds the cold-start penalty), kJ.
pub fn fuel_kj(trip: &TripData, adj: &Adjusted) -> f64 {
    // No fuel in the comparison (the battery, or the road side at the
    // motor shaft): no model run needed.
    if matches!(trip.channel, Channel::Battery | Channel::MotorShaft) {
        return 0.0;
    }
    let (trace, _) = trip.step_energies(&adj.vehicle, &[]);
    trace.iter().map(|s| s.fuel_w * s.dt_s).sum::<f64>() / 1000.0
}

/// A measured trip's windows for the vehicle, with the calibration's
/// discrepancy term and drift noise (as every diagnosis fits them).
pub fn prepared(adj: &Adjusted, trip: &MeasuredTrip) -> Result<TripData> {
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

/// What a diagnosis names: the verdict, the effects of the chosen model, why,
/// and the effects that score within [`RUNNER_UP_MARGIN`] of it.
struct Named {
    verdict: Verdict,
    effects: Vec<EffectKind>,
    reason: String,
    ties: Vec<EffectKind>,
}

/// [`diagnose`], and with `way_back` (the second trip is the same road
/// driven the other way) the two trips also fitted together as one road out
/// and back (`Validation.out_and_back`).
pub fn diagnose_with(adj: &Adjusted, trip: &MeasuredTrip, validate: Option<&MeasuredTrip>, way_back: bool) -> Result<Diagnosis> {
    let data = prepared(adj, trip)?;
    let fuel = fuel_kj(&data, adj);
    let mut sel = select(&data, adj, fuel);
    cold_reading(&mut sel, data.mean_ambient_c);
    let reports = effect_reports(&sel, &data);
    let m_sum: f64 = data.measured_j.iter().sum();
    let s_sum: f64 = sel.baseline.full_sim.iter().sum();
    let mut chosen = chosen_effects(&sel);
    let mut corrected = sel.chosen.map_or_else(|| sel.baseline.full_sim.clone(), |i| sel.ranked[i].heldout_sim.clone());
    let mut verdict = Named { verdict: sel.verdict, effects: chosen.iter().map(|(e, _)| *e).collect(), reason: sel.reason.clone(), ties: sel.ties.clone() };
    let mut verdict_params = sel.chosen.map(|i| reports[i].params.clone()).unwrap_or_default();
    // The split at the motor shaft, when the log has the torque: each side
    // diagnosed on its own; an effect found on either side is the verdict.
    let shaft_adj = adj.shaft.as_deref().unwrap_or(adj);
    let split = shaft::split(trip, &data, shaft_adj);
    let mut split_steps = None;
    let mut split_effects = None;
    let mut none_by_split = false;
    if let Some((sp, road_sel, pt_sel)) = &split {
        if sp.road.verdict == Verdict::None && sp.powertrain.verdict == Verdict::None {
            // Both sides within their noise: the gap is too (the two parts
            // add up to it), whatever the whole-gap fit with its narrower
            // one-trip band would make of it.
            none_by_split = true;
            chosen.clear();
            corrected = sel.baseline.full_sim.clone();
            verdict_params.clear();
            verdict = Named { verdict: Verdict::None, effects: Vec::new(), reason: format!("split at the motor shaft (the log's torque): powertrain side {:+.0} kJ (none: {}); road side {:+.0} kJ (none: {})", sp.powertrain_part_kj, sp.powertrain.verdict_reason, sp.road_part_kj, sp.road.verdict_reason), ties: Vec::new() };
        } else if let Some(c) = shaft::combined(&data, shaft_adj, sp, road_sel, pt_sel) {
            split_steps = Some((c.steps_all, c.steps_heldout));
            split_effects = Some(c.effects_all);
            corrected = c.heldout_sim;
            verdict = Named { verdict: c.verdict, effects: c.effects, reason: c.reason, ties: c.ties };
            verdict_params = c.params;
        }
    }
    // A payload the torque shows (`inertia`): the trip's inertia beyond the
    // calibration trips' band is the verdict, read from the torque before
    // any energy fit, so the battery gap after it is out of sample; an
    // effect the powertrain side chose joins it.
    if let Some(p) = inertia::payload(trip, &shaft_adj.vehicle, &shaft_adj.inertia_kg).filter(inertia::Payload::read) {
        let mass = |kg: f64| kg * adj.vehicle.glider.mass_kg / p.calibration_kg;
        let mut eff = vec![(EffectKind::Mass, p.added_kg)];
        let mut params = vec![ParamReport { name: EffectKind::Mass.name().into(), magnitude: p.added_kg, unit: EffectKind::Mass.unit().into(), uncertainty: mass(p.band_kg / 2.0), at_bound: false }];
        let mut also = String::new();
        if let Some(c) = split.as_ref().and_then(|(_, _, pt)| pt.chosen.map(|i| &pt.ranked[i])).filter(|c| c.params.iter().all(|q| q.effect != EffectKind::Mass)) {
            eff.extend(c.effects());
            params.extend(c.params.iter().map(shaft::param_report));
            also = format!("; behind the shaft also {}", c.params.iter().map(|q| q.effect.name()).collect::<Vec<_>>().join(" + "));
        }
        let a = adj.with(&eff);
        let (tr, e) = data.step_energies(&a.vehicle, &a.post);
        corrected = data.windows_from_steps(&tr, &e);
        split_steps = Some((e.clone(), e));
        split_effects = None;
        none_by_split = false;
        let reason = format!(
            "the logged torque shows {:+.0} kg of inertia against the calibration trips' {:.0} kg, beyond the ±{:.0} kg one more trip of theirs stays within (95 %): a payload of {:+.0} kg (a wind, tyres or a wet road do not move the inertia){also}",
            p.trip_kg - p.calibration_kg,
            p.calibration_kg,
            p.band_kg,
            p.added_kg
        );
        verdict = Named { verdict: Verdict::Effect(EffectKind::Mass), effects: eff.iter().map(|(k, _)| *k).collect(), reason, ties: Vec::new() };
        verdict_params = params;
        chosen = eff;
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
        None if none_by_split => shares(&data, &trace, &e0, &correction, &e0, &e0),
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
            let wind_named = named_effects(verdict.verdict, &verdict.ties).contains(&EffectKind::Headwind);
            let headwind = sel.ranked.iter().filter(|_| wind_named).find(|c| c.params.len() == 1 && c.params[0].effect == EffectKind::Headwind && !c.any_at_bound());
            let turned_wind = headwind.map(|c| {
                let w = c.params[0].value;
                let a = adj.with(&[(EffectKind::Headwind, -w)]);
                let e = d2.step_energies(&a.vehicle, &a.post).1;
                TurnedWind { headwind_mps: w, gap_after_pct: gap_pct(m2, d2.windows_from_steps(&trace2, &e).iter().sum()) }
            });
            let out_and_back = way_back.then(|| out_and_back::fit(adj, &data, &d2));
            let out_and_back_at_shaft = if way_back { shaft::out_and_back((trip, &data), (other, &d2), shaft_adj) } else { None };
            let (carry, carry_text) = carry_reading(verdict.verdict, &verdict.ties, gap_before_pct, gap_after_pct, trip_band_pct(adj.noise_gap_pct, d2.measured_j.len()), turned_wind);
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
    let hint = tie_hint(verdict.verdict, &verdict.ties);
    let mut d = Diagnosis {
        headline: String::new(),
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
        verdict: verdict.verdict,
        verdict_words: verdict.verdict.words(),
        verdict_effects: verdict.effects,
        verdict_params,
        verdict_params_where: Vec::new(),
        verdict_behind_shaft: false,
        verdict_reason: verdict.reason,
        verdict_ties: verdict.ties,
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
        facts: trip.facts.clone(),
    };
    words::fill(&mut d);
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hint(verdict: &str, ties: &[&str]) -> Option<TieHint> {
        tie_hint(Verdict::parse(verdict).unwrap(), &ties.iter().map(|s| EffectKind::from_name(s).unwrap()).collect::<Vec<_>>())
    }

    /// Without a term in speed or power, a calibration keeps its model's
    /// mean power error: on the model's own UDDS measured with 150 W more
    /// throughout, the constant is that 150 W, and fitted without each
    /// fold it predicts the fold's windows with about the same.
    #[test]
    fn the_closing_power_is_the_calibrated_models_mean_power_error() {
        let v = crate::vehicle::Vehicle::from_spec(&ecoroute_model::presets::preset("i3-2014").unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        let p = format!("{}/routes/cycles/udds.csv", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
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

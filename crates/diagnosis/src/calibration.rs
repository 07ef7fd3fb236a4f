//! A calibration: the car's constants fitted on a trip of its own, staged
//! (powertrain constants, then the discrepancy term), and the adjusted
//! vehicle later trips are diagnosed against.

use crate::{fit, noise, shaft, trip};
use crate::adjusted::Adjusted;
use crate::error::Result;
use crate::io::measured::MeasuredTrip;
use crate::vehicle::Vehicle;
use crate::effects::EffectKind;
use crate::trip::TripData;
use crate::report::bound_note;
use crate::report::{Calibration, ParamReport, effect_reports};
use crate::selection::{WithFixed, powertrain_constants, select_with};
use crate::discrepancy::{closing_power, fit_discrepancy};
use crate::{BAND_BLOCK_WINDOWS, BAND_MAX_PCT, NOISE_GAP_PCT, fuel_kj, gap_pct};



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
            closing_w = Some(d.beta[trip::feature::CONSTANT]);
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
    let shaft_effects = shaft_cal.map(|(mut s, reports)| {
        s.side_bands = shaft::between_trip_bands(trip, v);
        s.inertia_kg = crate::inertia::per_trip_kg(trip, v);
        adj.shaft = Some(Box::new(s));
        reports
    });
    let mut notes = data.notes.clone();
    notes.extend(bound_note(&params));
    let cal = Calibration { trip: data.name.clone(), effects: params, gap_before_pct: gap_before.unwrap_or(0.0), gap_after_pct: gap_after, noise_gap_pct: adj.noise_gap_pct, discrepancy_gain_pct, closing_w, drift: adj.drift, notes, shaft_effects };
    Ok((adj, cal))
}

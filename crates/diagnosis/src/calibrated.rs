//! A calibration as data: what [`super::calibrate`] fixed of the car, enough
//! to rebuild its [`Adjusted`] on the same base vehicle without the
//! calibration trip. A share link carries it when the calibration trip's
//! 1 Hz copy would make the link longer than 16 KB (a real 10 Hz i3 trip of
//! half an hour already does): without it, the link's diagnosis ran on the
//! uncalibrated model and named another effect than its sender saw (TripB16
//! calibrated on TripA22: `accessory_power` for the sender, `motor_efficiency`
//! from the link).
//!
//! A state comes from a link, so it is checked as any input is: it must be
//! for the same base vehicle ([`vehicle_key`]), every effect must apply to
//! the car and lie within its physical bounds at the point it is applied,
//! and the noise band, drift and discrepancy term must be finite and in
//! their ranges.

use serde::{Deserialize, Serialize};

use super::effects::EffectKind;
use super::noise::DriftNoise;
use super::{Adjusted, Calibration, Discrepancy, BAND_MAX_PCT, NOISE_GAP_PCT};
use crate::error::{Error, Result};
use crate::vehicle::Vehicle;

/// More effects than any calibration applies (two constants, then at most
/// `CALIBRATION_STAGES` stages of a pair each): a longer list is not one.
const MAX_APPLIED: usize = 32;
/// Far beyond any fitted state (a real calibration's coefficients are watts
/// per unit of features of order 1–10⁴, its drift kilojoules), yet small
/// enough that nothing overflows on a day of driving: a diagnosis on an
/// accepted state is finite, however odd.
const MAX_BETA: f64 = 1e7;
/// A calibration trip's inertia coefficient (`inertia::coefficient_kg`) within this, kg.
const MIN_INERTIA_KG: f64 = 50.0;
const MAX_INERTIA_KG: f64 = 100_000.0;
const MAX_SPEED_MPS: f64 = 1000.0;
const MAX_POWER_W: f64 = 1e9;
const MAX_DRIFT_J: f64 = 1e12;
const MAX_TAU_S: f64 = 1e6;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibratedState {
    /// The base vehicle it was fitted for ([`vehicle_key`]).
    pub vehicle_key: String,
    /// The effects the calibration applied, in order (each on the vehicle
    /// the ones before it made).
    pub applied: Vec<(EffectKind, f64)>,
    /// Constants of the car it fixed (not offered as a diagnosis after).
    pub fixed: Vec<EffectKind>,
    pub noise_gap_pct: f64,
    pub discrepancy: Option<Discrepancy>,
    pub drift: Option<DriftNoise>,
    /// The shaft split's own constants, when the calibration trip had a
    /// motor torque.
    pub shaft: Option<ShaftState>,
    /// What the page and the CLI report of the calibration.
    pub report: Calibration,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftState {
    pub applied: Vec<(EffectKind, f64)>,
    pub fixed: Vec<EffectKind>,
    /// The between-trip bands (a calibration on three trips or more).
    #[serde(default)]
    pub bands: Option<super::SideBands>,
    /// The inertia the torque shows on each calibration trip, kg.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inertia_kg: Vec<f64>,
}

/// Identifies a base vehicle: FNV-1a (64 bit) of its derived parameters'
/// debug text, which prints every number to its exact value. Another
/// vehicle, an override or a page built with another model gives another
/// key.
pub fn vehicle_key(v: &Vehicle) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in format!("{v:?}").bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl CalibratedState {
    /// The state of a calibration: `adj` as [`super::calibrate`] returned it
    /// for `base`, with its report.
    pub fn of(base: &Vehicle, adj: &Adjusted, report: &Calibration) -> CalibratedState {
        CalibratedState {
            vehicle_key: vehicle_key(base),
            applied: adj.applied.clone(),
            fixed: adj.fixed.clone(),
            noise_gap_pct: adj.noise_gap_pct,
            discrepancy: adj.discrepancy.clone(),
            drift: adj.drift,
            shaft: adj.shaft.as_ref().map(|s| ShaftState { applied: s.applied.clone(), fixed: s.fixed.clone(), bands: s.side_bands, inertia_kg: s.inertia_kg.clone() }),
            report: report.clone(),
        }
    }

    /// The calibrated vehicle again, on `base`; `context` names where the
    /// state came from in an error.
    pub fn rebuild(&self, base: &Vehicle, context: &str) -> Result<Adjusted> {
        let bad = |m: String| Error::input(context, m);
        if self.vehicle_key != vehicle_key(base) {
            return Err(bad(format!(
                "the calibration on {} was made for another vehicle (or another version of the model) than the one selected; choose that vehicle, or calibrate again with the calibration trip",
                self.report.trip
            )));
        }
        let mut adj = with_checked(Adjusted::new(base), &self.applied, &self.fixed, "", &bad)?;
        if !self.noise_gap_pct.is_finite() || !(NOISE_GAP_PCT..=BAND_MAX_PCT).contains(&self.noise_gap_pct) {
            return Err(bad(format!("noise_gap_pct: expected {NOISE_GAP_PCT} to {BAND_MAX_PCT} %, got {}", self.noise_gap_pct)));
        }
        adj.noise_gap_pct = self.noise_gap_pct;
        if let Some(d) = &self.discrepancy {
            let coefficients = d.beta.iter().all(|b| b.abs() <= MAX_BETA);
            let limit = |x: f64, hi: f64| x == f64::INFINITY || (0.0..=hi).contains(&x);
            if !coefficients || !limit(d.speed_max_mps, MAX_SPEED_MPS) || !limit(d.pos_max_w, MAX_POWER_W) {
                return Err(bad(format!("discrepancy: expected coefficients within ±{MAX_BETA:e}, a speed limit of 0 to {MAX_SPEED_MPS} m/s and a power limit of 0 to {MAX_POWER_W:e} W (or none)")));
            }
            adj.discrepancy = Some(d.clone());
        }
        if let Some(n) = self.drift {
            let ok = n.white_j > 0.0 && n.white_j <= MAX_DRIFT_J && (0.0..=MAX_DRIFT_J).contains(&n.drift_j) && (1.0..=MAX_TAU_S).contains(&n.tau_s) && n.window_s == super::trip::WINDOW_S;
            if !ok {
                return Err(bad(format!("drift: expected a white error of more than 0 to {MAX_DRIFT_J:e} J, a drift of 0 to {MAX_DRIFT_J:e} J, a correlation time of 1 to {MAX_TAU_S} s and {} s windows", super::trip::WINDOW_S)));
            }
            adj.drift = Some(n);
        }
        if let Some(s) = &self.shaft {
            let mut shaft = with_checked(Adjusted::new(base), &s.applied, &s.fixed, "shaft.", &bad)?;
            if let Some(b) = s.bands {
                let ok = |x: f64| x.is_finite() && (NOISE_GAP_PCT..=super::shaft::MAX_SIDE_BAND_PCT).contains(&x);
                if !ok(b.road_pct) || !ok(b.powertrain_pct) || b.trips < super::shaft::MIN_TRIPS_FOR_BANDS || b.trips > MAX_APPLIED {
                    return Err(bad(format!("shaft.bands: expected bands of {NOISE_GAP_PCT} to {} % from {} to {MAX_APPLIED} trips", super::shaft::MAX_SIDE_BAND_PCT, super::shaft::MIN_TRIPS_FOR_BANDS)));
                }
                shaft.side_bands = Some(b);
            }
            if s.inertia_kg.len() > MAX_APPLIED || s.inertia_kg.iter().any(|m| !m.is_finite() || !(MIN_INERTIA_KG..=MAX_INERTIA_KG).contains(m)) {
                return Err(bad(format!("shaft.inertia_kg: expected at most {MAX_APPLIED} inertias of {MIN_INERTIA_KG} to {MAX_INERTIA_KG} kg")));
            }
            shaft.inertia_kg = s.inertia_kg.clone();
            adj.shaft = Some(Box::new(shaft));
        }
        Ok(adj)
    }
}

/// `adj` with `applied` applied one by one, each checked against the car it
/// is applied to.
fn with_checked(mut adj: Adjusted, applied: &[(EffectKind, f64)], fixed: &[EffectKind], prefix: &str, bad: &dyn Fn(String) -> Error) -> Result<Adjusted> {
    if applied.len() > MAX_APPLIED || fixed.len() > MAX_APPLIED {
        return Err(bad(format!("{prefix}applied: more than {MAX_APPLIED} effects")));
    }
    for (k, &(e, x)) in applied.iter().enumerate() {
        // A cold start is never calibrated (a state of the trip); its bound
        // needs the trip's fuel, so only its sign is checked here.
        let (lo, hi) = e.bounds(&adj.vehicle, f64::MAX);
        if !e.applies(&adj.vehicle) {
            return Err(bad(format!("{prefix}applied[{k}]: {} does not apply to this vehicle", e.name())));
        }
        if !x.is_finite() || x < lo || x > hi {
            return Err(bad(format!("{prefix}applied[{k}]: {} {x} is outside its bounds {lo} to {hi}", e.name())));
        }
        adj = adj.with(&[(e, x)]);
    }
    adj.fixed = fixed.to_vec();
    Ok(adj)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{calibrate, diagnose};
    use crate::io::measured;
    use ecoroute_model::presets;

    fn trip(name: &str, text: &str) -> crate::io::measured::MeasuredTrip {
        measured::parse(name, text).expect("fixture parses")
    }

    fn fixture(name: &str) -> String {
        std::fs::read_to_string(format!("{}/tests/e2e/fixtures/{name}", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))).expect("fixture")
    }

    /// The diagnosis on a rebuilt state is the diagnosis on the calibration
    /// itself, number for number (JSON round trip included), with and
    /// without a motor torque (the shaft split's own constants).
    #[test]
    fn a_rebuilt_calibration_diagnoses_exactly_as_the_calibration() {
        let v = Vehicle::from_spec(&presets::preset("i3-2014").unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        for (cal, meas) in [("i3-hwfet-calibration.csv", "i3-udds-heater-2500w.csv"), ("i3-hwfet-calibration-torque.csv", "i3-town1-heater-2500w-torque.csv")] {
            let (adj, report) = calibrate(&v, &trip(cal, &fixture(cal))).unwrap();
            let state = CalibratedState::of(&v, &adj, &report);
            let json = serde_json::to_string(&state).unwrap();
            let back: CalibratedState = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}: {json}"));
            assert_eq!(back, state, "{cal}: JSON round trip");
            let rebuilt = back.rebuild(&v, "link").unwrap();
            assert_eq!(rebuilt.shaft.is_some(), cal.contains("torque"), "{cal}");
            let m = trip(meas, &fixture(meas));
            let a = serde_json::to_string(&diagnose(&adj, &m, None).unwrap()).unwrap();
            let b = serde_json::to_string(&diagnose(&rebuilt, &m, None).unwrap()).unwrap();
            assert_eq!(a, b, "{cal}: the same diagnosis");
            assert!(a.contains("\"verdict\":\"accessory_power\""), "{cal}: {}", &a[..300.min(a.len())]);
        }
    }

    /// The furthest corners a state may have: diagnosed, nothing is NaN or
    /// infinite (a link is untrusted input).
    #[test]
    fn a_state_at_its_limits_gives_a_finite_diagnosis() {
        let v = Vehicle::from_spec(&presets::preset("i3-2014").unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        let cal = "i3-hwfet-calibration.csv";
        let (adj, report) = calibrate(&v, &trip(cal, &fixture(cal))).unwrap();
        let state = CalibratedState::of(&v, &adj, &report);
        let m = trip("m.csv", &fixture("i3-udds-heater-2500w.csv"));
        let mut corners = Vec::new();
        for sign in [1.0, -1.0] {
            let mut s = state.clone();
            s.discrepancy = Some(Discrepancy { beta: [sign * MAX_BETA; crate::trip::DISCREPANCY_FEATURES], speed_max_mps: f64::INFINITY, pos_max_w: f64::INFINITY });
            s.drift = Some(DriftNoise { white_j: 1e-9, drift_j: MAX_DRIFT_J, tau_s: 1.0, window_s: crate::trip::WINDOW_S });
            s.noise_gap_pct = BAND_MAX_PCT;
            corners.push(s);
        }
        let mut big = state.clone();
        big.drift = Some(DriftNoise { white_j: MAX_DRIFT_J, drift_j: 0.0, tau_s: MAX_TAU_S, window_s: crate::trip::WINDOW_S });
        corners.push(big);
        for s in corners {
            let d = diagnose(&s.rebuild(&v, "link").unwrap(), &m, None).unwrap();
            let mut numbers = vec![d.measured_kj, d.simulated_kj, d.gap_before_pct, d.gap_after_pct, d.noise_band_pct];
            numbers.extend(d.effects.iter().flat_map(|e| [e.magnitude, e.explained_pct, e.heldout_gap_after_pct]));
            assert!(numbers.iter().all(|x| x.is_finite()), "{numbers:?}");
        }
        let mut s = state;
        s.drift.as_mut().unwrap().white_j = 0.0;
        assert!(s.rebuild(&v, "link").unwrap_err().to_string().contains("drift"));
    }

    #[test]
    fn a_state_for_another_vehicle_or_out_of_bounds_is_refused_by_name() {
        let v = Vehicle::from_spec(&presets::preset("i3-2014").unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        let cal = "i3-hwfet-calibration.csv";
        let (adj, report) = calibrate(&v, &trip(cal, &fixture(cal))).unwrap();
        let state = CalibratedState::of(&v, &adj, &report);
        let other = Vehicle::from_spec(&presets::preset("leaf-2013").unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        let e = state.rebuild(&other, "the link's calibration").unwrap_err().to_string();
        assert!(e.contains("the link's calibration") && e.contains("another vehicle") && e.contains(&report.trip), "{e}");
        let mut far = state.clone();
        far.applied[0].1 = 1e6;
        let e = far.rebuild(&v, "link").unwrap_err().to_string();
        assert!(e.contains("applied[0]") && e.contains("outside its bounds"), "{e}");
        let mut band = state.clone();
        band.noise_gap_pct = 0.5;
        assert!(band.rebuild(&v, "link").unwrap_err().to_string().contains("noise_gap_pct"));
        let mut wrong = state.clone();
        wrong.applied.push((EffectKind::FuelCutoff, 0.5));
        assert!(wrong.rebuild(&v, "link").unwrap_err().to_string().contains("does not apply"));
        // An unknown field or effect name is refused by the parser.
        let json = serde_json::to_string(&state).unwrap();
        assert!(serde_json::from_str::<CalibratedState>(&json.replace("\"fixed\"", "\"fixd\"")).is_err());
        assert!(serde_json::from_str::<CalibratedState>(&json.replacen("motor_efficiency", "warp_drive", 1)).is_err());
    }
}

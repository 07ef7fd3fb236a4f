//! The vehicle a diagnosis runs: the model's with effects applied (or, for
//! the fuel series, carried), and what a calibration fixed about the car.

use serde::{Deserialize, Serialize};

use crate::effects::EffectKind;
use crate::noise;
use crate::trip::Discrepancy;
use crate::vehicle::Vehicle;
use crate::NOISE_GAP_PCT;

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
    /// How far one trip strays from the others on each side of the motor
    /// shaft (`shaft::between_trip_bands`), on the split's vehicle when
    /// the calibration joined at least three trips.
    pub side_bands: Option<SideBands>,
    /// The noise band is never narrower than this, % (a side's
    /// between-trip band while that side is diagnosed).
    pub band_floor_pct: f64,
    /// The inertia the logged torque shows on each calibration trip
    /// (`inertia::per_trip_kg`), kg; empty without a torque.
    pub inertia_kg: Vec<f64>,
}

/// The between-trip noise band of each side of the motor shaft, ±%: the
/// root mean square of the gap of each calibration trip held out from a
/// split calibrated on the others, times Student's t (95 %).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SideBands {
    pub road_pct: f64,
    pub powertrain_pct: f64,
    /// How many trips were held out in turn.
    pub trips: usize,
}

impl Adjusted {
    pub fn new(v: &Vehicle) -> Adjusted {
        Adjusted { vehicle: v.clone(), post: Vec::new(), applied: Vec::new(), noise_gap_pct: NOISE_GAP_PCT, fixed: Vec::new(), discrepancy: None, drift: None, shaft: None, side_bands: None, band_floor_pct: 0.0, inertia_kg: Vec::new() }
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

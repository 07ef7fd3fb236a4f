//! The vehicle a diagnosis runs: the model's with effects applied (or, for
//! the fuel series, carried), and what a calibration fixed about the car.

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

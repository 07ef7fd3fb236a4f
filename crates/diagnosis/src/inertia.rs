//! The car's inertia as its logged motor torque shows it.
//!
//! In traction the force the torque puts at the wheels, F = T·ω_motor/v
//! (the motor speed from the vehicle speed, Eq 3-24), is m_i·dv/dt +
//! m·g·sin θ + the road load (Eqs 3-10 to 3-17), over the driveline's
//! efficiency. Regressed per trip on the acceleration, the grade and the
//! speed in bands (the road load whatever its shape), the coefficient of
//! the acceleration is the inertial mass over that efficiency. A wind,
//! tyres or a wet road act in the speed bands, not in it, so it carries
//! from trip to trip where the road side's energy does not: between the
//! four shared i3 summer trips its standard deviation is 2.7 % (1,544–
//! 1,647 kg, the grade from the elevation log; the winter trips 1,568–
//! 1,620), while a 250 kg payload moves it by 17 %. A payload is read from
//! it directly (`diagnose_with`), before any energy fit. The thesis fits no
//! mass (its masses are the test weights of Appendix A); the regression is
//! ours.

use crate::io::measured::MeasuredTrip;
use crate::trip::GRADE_WINDOW_M;
use crate::vehicle::Vehicle;

/// Samples below this speed are left out (the torque at creeping speed is
/// mostly the motor's own drag and the creep controller), m/s.
pub const MIN_SPEED_MPS: f64 = 3.0;
/// Traction only: a torque above this (braking shares the force with the
/// friction brakes, which the torque does not show), N·m.
pub const MIN_TORQUE_NM: f64 = 5.0;
/// Speed and torque are averaged over this, and the acceleration taken
/// across it (a 10 Hz speed differentiated as it is is mostly its noise), s.
pub const SMOOTH_S: f64 = 1.0;
/// The road load's speed bands, m/s: [3, 6), [6, 9), … and the last open.
pub const BAND_MPS: f64 = 3.0;
pub const BANDS: usize = 7;
/// Fewest traction samples a coefficient is taken from.
pub const MIN_SAMPLES: usize = 300;
/// A payload is read when the coefficient departs from the calibration
/// trips' mean by more than the 95 % prediction interval of one more trip
/// (Student's t with their spread); with fewer than [`MIN_TRIPS`] there is
/// no spread to judge by, and the interval is this share of the mean (about
/// three times the summer trips' standard deviation).
pub const FEW_TRIPS_SHARE: f64 = 0.08;
pub const MIN_TRIPS: usize = 3;

/// Centred moving average over about `span_s`.
fn smooth(t: &[f64], x: &[f64], span_s: f64) -> Vec<f64> {
    let (mut lo, mut hi, mut sum) = (0usize, 0usize, 0.0);
    let mut out = Vec::with_capacity(x.len());
    for i in 0..x.len() {
        while hi < x.len() && t[hi] <= t[i] + span_s / 2.0 {
            sum += x[hi];
            hi += 1;
        }
        while t[lo] < t[i] - span_s / 2.0 {
            sum -= x[lo];
            lo += 1;
        }
        out.push(sum / (hi - lo) as f64);
    }
    out
}

/// The trip's inertia coefficient, kg (the inertial mass over the
/// driveline's efficiency): None without a motor torque, for a vehicle
/// without a motor, or with too little traction to tell.
pub fn coefficient_kg(trip: &MeasuredTrip, v: &Vehicle) -> Option<f64> {
    v.motor.as_ref()?;
    let tq = trip.motor_torque_nm.as_ref()?;
    let t = &trip.time_s;
    let speed = smooth(t, &trip.speed_mps, SMOOTH_S);
    let torque = smooth(t, tq, SMOOTH_S);
    let grade = trip.grade_series_pct(GRADE_WINDOW_M);
    let g = v.glider.gravity_mps2;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 1..t.len().saturating_sub(1) {
        let (s, f) = (speed[i], torque[i]);
        if s < MIN_SPEED_MPS || f < MIN_TORQUE_NM {
            continue;
        }
        // The acceleration over the same span, so that a speed sensor's
        // noise (which would bias the coefficient low) is averaged out.
        let (a, b) = (t.partition_point(|x| *x < t[i] - SMOOTH_S / 2.0), t.partition_point(|x| *x <= t[i] + SMOOTH_S / 2.0) - 1);
        let dt = t[b] - t[a];
        if dt < SMOOTH_S / 2.0 {
            continue;
        }
        let mut row = vec![0.0; 2 + BANDS];
        row[0] = (speed[b] - speed[a]) / dt;
        let gr = grade[i] / 100.0;
        row[1] = g * gr / (1.0 + gr * gr).sqrt();
        row[2 + (((s - MIN_SPEED_MPS) / BAND_MPS) as usize).min(BANDS - 1)] = 1.0;
        x.push(row);
        y.push(f * v.driveline.shaft_speed_rad_s(s) / s);
    }
    if y.len() < MIN_SAMPLES {
        return None;
    }
    let w = vec![1.0; y.len()];
    let beta = crate::fit::ridge_ls(&x, &y, &w, &|_| true, 1e-9);
    beta.first().copied().filter(|c| c.is_finite() && *c > 0.0)
}

/// The coefficient of each trip of a calibration (each of several joined,
/// `MeasuredTrip::parts`), kg; empty when none has one.
pub fn per_trip_kg(trip: &MeasuredTrip, v: &Vehicle) -> Vec<f64> {
    trip.split_parts().iter().filter_map(|p| coefficient_kg(p, v)).collect()
}

/// A trip's inertia against its calibration's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// The trip's coefficient and the calibration trips' mean, kg.
    pub trip_kg: f64,
    pub calibration_kg: f64,
    /// The 95 % prediction interval of one more trip's coefficient, ± kg.
    pub band_kg: f64,
    /// The mass added (negative: taken out), kg: the change of the
    /// coefficient as a share of the calibration's, of the vehicle's mass.
    pub added_kg: f64,
}

impl Payload {
    /// Beyond the between-trip band.
    pub fn read(&self) -> bool {
        (self.trip_kg - self.calibration_kg).abs() > self.band_kg
    }
}

/// The trip's inertia against the calibration trips' coefficients; None
/// when either has none.
pub fn payload(trip: &MeasuredTrip, v: &Vehicle, calibration_kg: &[f64]) -> Option<Payload> {
    if calibration_kg.is_empty() {
        return None;
    }
    let c = coefficient_kg(trip, v)?;
    let n = calibration_kg.len();
    let mean = calibration_kg.iter().sum::<f64>() / n as f64;
    let band_kg = if n >= MIN_TRIPS {
        let sd = (calibration_kg.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        crate::student_t975(n - 1) * sd * (1.0 + 1.0 / n as f64).sqrt()
    } else {
        FEW_TRIPS_SHARE * mean
    };
    Some(Payload { trip_kg: c, calibration_kg: mean, band_kg, added_kg: v.glider.mass_kg * (c - mean) / mean })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log whose torque is exactly m_i/η·a + a constant road load at the
    /// wheels gives back m_i/η, whatever the road load; 20 % more inertia
    /// is read as 20 % of the vehicle's mass.
    #[test]
    fn the_coefficient_is_the_inertia_the_torque_shows() {
        let v = crate::vehicle::Vehicle::from_spec(&ecoroute_model::presets::preset("i3-2014").unwrap()).unwrap();
        let log = |inertia_kg: f64| {
            let mut csv = String::from("time_s,speed_mps,motor_torque_nm,battery_power_kw\n");
            for i in 0..6000 {
                let t = i as f64 * 0.1;
                // 5–20 m/s with accelerations of ±0.6 m/s².
                let (s, a) = (12.5 + 7.5 * (t / 20.0).sin(), 7.5 / 20.0 * (t / 20.0).cos() + 0.3 * (t / 3.0).sin());
                let s = s + 0.3 * 3.0 * (1.0 - (t / 3.0).cos());
                let f = inertia_kg * a + 180.0 + 0.3 * s * s;
                csv += &format!("{t},{s},{},10\n", if f > 0.0 { f * s / v.driveline.shaft_speed_rad_s(s) } else { 0.0 });
            }
            crate::io::measured::parse("synthetic.csv", &csv).unwrap()
        };
        let c = coefficient_kg(&log(1500.0), &v).unwrap();
        assert!((c - 1500.0).abs() < 15.0, "coefficient {c:.1} kg");
        let p = payload(&log(1800.0), &v, &[1500.0, 1490.0, 1510.0]).unwrap();
        assert!(p.read(), "{p:?}");
        let want = 0.2 * v.glider.mass_kg;
        assert!((p.added_kg - want).abs() < 0.05 * want, "{p:?}, want {want:.0} kg");
        assert!(!payload(&log(1510.0), &v, &[1500.0, 1490.0, 1510.0]).unwrap().read());
    }
}

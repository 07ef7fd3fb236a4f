//! What a share link carries of a diagnosis: each trip as a quantised 1 Hz
//! copy that reads back as a measured trip, and the calibration and
//! validation trips' copies made with the diagnosis.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::vehicle::Vehicle;

/// A trip as a share link carries it: 1 Hz, quantised (speed cm/s, grade
/// 0.01 %, power 10 W), the channels the diagnosis used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactTrip {
    pub name: String,
    pub speed_cmps: Vec<i64>,
    pub grade_cpct: Vec<i64>,
    /// Battery terminal power, 10 W (discharge positive); empty if not measured.
    #[serde(default)]
    pub battery_dw: Vec<i64>,
    /// Fuel power, 10 W; empty if not measured.
    #[serde(default)]
    pub fuel_dw: Vec<i64>,
    /// Motor torque, 0.1 N·m (the mean over each second); empty if not
    /// measured. Kept so a link's diagnosis splits the gap at the shaft too.
    #[serde(default)]
    pub torque_dnm: Vec<i64>,
    /// Engine speed, rpm (the mean over each second); empty if not
    /// measured. Kept so a link's diagnosis runs the engine at the logged speed too.
    #[serde(default)]
    pub engine_rpm: Vec<i64>,
    /// The log's mean ambient temperature, °C, if it has one, as it is (one
    /// number): the model drives at that day's road load
    /// (`TripData::mean_ambient_c`), so a link's diagnosis of a winter trip
    /// runs at the upload's temperature, not at 20 °C.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ambient_c: Option<f64>,
}

/// The coldest and hottest mean ambient a compact trip may give, °C.
const COMPACT_AMBIENT_C: (f64, f64) = (-80.0, 80.0);

/// Most samples of a compact trip (a day of 1 Hz driving).
pub const MAX_COMPACT_SAMPLES: usize = 86_400;

impl CompactTrip {
    /// The compact trip as measured-trip CSV text (what `diagnose` reads).
    pub fn to_csv(&self) -> Result<String> {
        let n = self.speed_cmps.len();
        let ctx = format!("shared trip `{}`", self.name);
        if !(3..=MAX_COMPACT_SAMPLES).contains(&n) {
            return Err(Error::input(&ctx, format!("expected 3 to {MAX_COMPACT_SAMPLES} samples, got {n}")));
        }
        for (what, col) in [("grade_cpct", &self.grade_cpct), ("battery_dw", &self.battery_dw), ("fuel_dw", &self.fuel_dw), ("torque_dnm", &self.torque_dnm), ("engine_rpm", &self.engine_rpm)] {
            if !col.is_empty() && col.len() != n {
                return Err(Error::field(&ctx, what, format!("{} values for {n} samples", col.len())));
            }
        }
        if self.battery_dw.is_empty() && self.fuel_dw.is_empty() {
            return Err(Error::input(&ctx, "no energy channel (battery_dw or fuel_dw)"));
        }
        let ambient_c = self.ambient_c;
        if let Some(a) = ambient_c.filter(|a| !(COMPACT_AMBIENT_C.0..=COMPACT_AMBIENT_C.1).contains(a)) {
            return Err(Error::field(&ctx, "ambient_c", format!("expected {} to {} °C, got {a} °C", COMPACT_AMBIENT_C.0, COMPACT_AMBIENT_C.1)));
        }
        let mut out = format!("# name: {}\ntime_s,speed_mps,grade_pct", self.name.replace(['\n', '\r'], " "));
        if !self.battery_dw.is_empty() {
            out += ",battery_power_kw";
        }
        if !self.fuel_dw.is_empty() {
            out += ",fuel_power_kw";
        }
        if !self.torque_dnm.is_empty() {
            out += ",motor_torque_nm";
        }
        if !self.engine_rpm.is_empty() {
            out += ",engine_speed_rpm";
        }
        if ambient_c.is_some() {
            out += ",ambient_c";
        }
        out.push('\n');
        for k in 0..n {
            out += &format!("{k},{},{}", self.speed_cmps[k] as f64 / 100.0, self.grade_cpct.get(k).copied().unwrap_or(0) as f64 / 100.0);
            if !self.battery_dw.is_empty() {
                out += &format!(",{}", self.battery_dw[k] as f64 / 100.0);
            }
            if !self.fuel_dw.is_empty() {
                out += &format!(",{}", self.fuel_dw[k] as f64 / 100.0);
            }
            if !self.torque_dnm.is_empty() {
                out += &format!(",{}", self.torque_dnm[k] as f64 / 10.0);
            }
            if !self.engine_rpm.is_empty() {
                out += &format!(",{}", self.engine_rpm[k]);
            }
            if let Some(a) = ambient_c {
                out += &format!(",{a}");
            }
            out.push('\n');
        }
        Ok(out)
    }

    /// A measured trip reduced to what the diagnosis uses, at 1 Hz.
    pub fn from_trip(trip: &crate::io::measured::MeasuredTrip, v: &Vehicle) -> Result<CompactTrip> {
        let data = crate::diagnosis::TripData::new(trip, v)?;
        let end = data.route.total_time_s().floor() as usize;
        let (t_route, v_route) = data.route.to_time_series();
        let grade: Vec<f64> = trip.grade_series_pct(crate::diagnosis::trip::GRADE_WINDOW_M);
        let t_raw: Vec<f64> = trip.time_s.iter().map(|t| t - trip.time_s[0]).collect();
        let mut c = CompactTrip { name: trip.name.clone(), speed_cmps: Vec::new(), grade_cpct: Vec::new(), battery_dw: Vec::new(), fuel_dw: Vec::new(), torque_dnm: Vec::new(), engine_rpm: Vec::new(), ambient_c: data.mean_ambient_c };
        // Mean power over each second of the measured channel(s), so the
        // energy is kept; speed and grade as the model drove them.
        let per_second = |series: &[f64], unit: f64| -> Vec<i64> {
            let cum = crate::diagnosis::trip::cumulative(&t_raw, series);
            (0..=end).map(|k| {
                let (a, b) = ((k as f64 - 0.5).max(0.0), (k as f64 + 0.5).min(end as f64));
                let e = crate::diagnosis::trip::interp(&t_raw, &cum, b) - crate::diagnosis::trip::interp(&t_raw, &cum, a);
                let dt = (b - a).max(1e-9);
                (e / dt / unit).round() as i64
            }).collect()
        };
        for k in 0..=end {
            let t = k as f64;
            c.speed_cmps.push((crate::diagnosis::trip::interp(&t_route, &v_route, t) * 100.0).round() as i64);
            c.grade_cpct.push((crate::diagnosis::trip::interp(&t_raw, &grade, t) * 100.0).round() as i64);
        }
        if let Some(b) = &trip.battery_power_w {
            c.battery_dw = per_second(b, 10.0);
        }
        if let Some(f) = &trip.fuel {
            let w = crate::diagnosis::trip::fuel_power_w(f, v).ok_or_else(|| Error::input(&trip.file, "fuel measured but the vehicle has no engine"))?;
            c.fuel_dw = per_second(&w, 10.0);
        }
        if let Some(tq) = &trip.motor_torque_nm {
            c.torque_dnm = per_second(tq, 0.1);
        }
        if let Some(w) = &trip.engine_speed_rad_s {
            c.engine_rpm = per_second(w, crate::units::rad_per_s(1.0));
        }
        Ok(c)
    }
}

/// The calibration and validation trips as a link carries them, made with
/// the diagnosis (so the page need not run the model on them again), or why
/// one could not be made.
#[derive(Debug, Clone, Default, Serialize)]
pub struct OtherCompacts {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibrate_compact: Option<CompactTrip>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validate_compact: Option<CompactTrip>,
    /// A trip whose 1 Hz copy could not be made: (slot, message).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub compact_errors: Vec<(String, String)>,
    /// The calibration as its result, for the share link (which uses it
    /// instead of fitting the trip's 1 Hz copy again, or of the trip itself
    /// when that does not fit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibrated: Option<crate::diagnosis::calibrated::CalibratedState>,
}

impl OtherCompacts {
    pub(crate) fn new(v: &Vehicle, calibrate: Option<&crate::io::measured::MeasuredTrip>, validate: Option<&crate::io::measured::MeasuredTrip>) -> OtherCompacts {
        let mut o = OtherCompacts::default();
        for (slot, trip) in [("calibrate", calibrate), ("validate", validate)] {
            let Some(trip) = trip else { continue };
            match CompactTrip::from_trip(trip, v) {
                Ok(c) if slot == "calibrate" => o.calibrate_compact = Some(c),
                Ok(c) => o.validate_compact = Some(c),
                Err(e) => o.compact_errors.push((slot.to_string(), e.to_string())),
            }
        }
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trip's 1 Hz copy carries its mean ambient temperature, so the
    /// model drives the copy at the same day's road load as the upload (the
    /// TU Munich winter trips: 3 °C, tyres × 1.16, air × 1.06).
    #[test]
    fn a_compact_copy_keeps_a_cold_days_road_load() {
        use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
        let spec = crate::presets::preset("i3-2014").unwrap();
        let car = SynthCar::from_spec(&spec).unwrap();
        let cold = SynthCar { ambient_c: Some(3.0), ..car };
        let target = ecoroute_lab::check::targets(true).into_iter().next().unwrap();
        let v = Vehicle::from_spec(&spec).unwrap();
        let trip = crate::io::measured::parse("cold.csv", &synth::generate(&cold, &target, Injection::None, Noise { level: 1.0 }, 4).csv).unwrap();
        let c = CompactTrip::from_trip(&trip, &v).unwrap();
        let mean = crate::diagnosis::TripData::new(&trip, &v).unwrap().mean_ambient_c.unwrap();
        assert!((mean - 3.0).abs() < 0.5, "{mean}");
        assert_eq!(c.ambient_c, Some(mean));
        let back = crate::io::measured::parse("copy.csv", &c.to_csv().unwrap()).unwrap();
        let adj = crate::diagnosis::Adjusted::new(&v);
        let sim = |t: &crate::io::measured::MeasuredTrip| crate::diagnosis::diagnose(&adj, t, None).unwrap().simulated_kj;
        let (upload, copy) = (sim(&trip), sim(&back));
        assert!((copy - upload).abs() < 0.005 * upload, "copy {copy} kJ, upload {upload} kJ");
        // Without it (as before), the copy ran at the coefficients' 20 °C.
        let warm = CompactTrip { ambient_c: None, ..c.clone() };
        let lost = sim(&crate::io::measured::parse("warm.csv", &warm.to_csv().unwrap()).unwrap());
        assert!((upload - lost) > 0.02 * upload, "upload {upload} kJ, without the ambient {lost} kJ");
        // A link's value out of any weather is refused by field.
        let hot = CompactTrip { ambient_c: Some(120.0), ..c };
        let e = hot.to_csv().unwrap_err().to_string();
        assert!(e.contains("ambient_c") && e.contains("120 °C"), "{e}");
    }
}

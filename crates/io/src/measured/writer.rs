//! A trip written back as measured-trip CSV that the reader reads to the
//! same samples.

use super::{FuelChannel, MeasuredTrip};

impl MeasuredTrip {
    /// The trip as measured-trip CSV text that [`parse`](super::parse) reads back to the
    /// same samples: time from 0 (s), speed (m/s), grade (%) and elevation
    /// (m) when present, ambient (°C), battery power (W, positive =
    /// discharge), fuel in its own kind (g/s, cm³/s or W), SoC (%); numbers
    /// in their shortest exact form. The name and `notes` become `# name:`
    /// and `# note:` comments.
    pub fn to_csv(&self, notes: &[String]) -> String {
        let mut cols: Vec<(&str, &[f64])> = vec![("time_s", &self.time_s), ("speed_mps", &self.speed_mps)];
        if let Some(g) = &self.grade_pct {
            cols.push(("grade_pct", g));
        }
        if let Some(z) = &self.elevation_m {
            cols.push(("elevation_m", z));
        }
        if let Some(a) = &self.ambient_c {
            cols.push(("ambient_c", a));
        }
        if let Some(p) = &self.battery_power_w {
            cols.push(("battery_power_w", p));
        }
        match &self.fuel {
            Some(FuelChannel::MassGps(v)) => cols.push(("fuel_rate_gps", v)),
            Some(FuelChannel::VolumeCcps(v)) => cols.push(("fuel_rate_ccps", v)),
            Some(FuelChannel::PowerW(v)) => cols.push(("fuel_power_w", v)),
            None => {}
        }
        if let Some(s) = &self.soc_pct {
            cols.push(("soc_pct", s));
        }
        if let Some(s) = &self.motor_torque_nm {
            cols.push(("motor_torque_nm", s));
        }
        let rpm: Option<Vec<f64>> = self.engine_speed_rad_s.as_ref().map(|w| w.iter().map(|&x| crate::units::rpm(x)).collect());
        if let Some(s) = &rpm {
            cols.push(("engine_speed_rpm", s));
        }
        let one_line = |s: &str| s.replace(['\n', '\r'], " ");
        let mut out = format!("# name: {}\n", one_line(&self.name));
        for n in notes {
            out += &format!("# note: {}\n", one_line(n));
        }
        if !self.parts.is_empty() {
            out += &format!("# parts: {}\n", self.parts.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(" "));
        }
        out += &cols.iter().map(|c| c.0).collect::<Vec<_>>().join(",");
        out.push('\n');
        for k in 0..self.time_s.len() {
            let row: Vec<String> = cols.iter().map(|(_, v)| format!("{}", v.get(k).copied().unwrap_or(f64::NAN))).collect();
            out += &row.join(",");
            out.push('\n');
        }
        out
    }
}

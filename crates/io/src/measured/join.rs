//! Several trips of one car end to end as one trip (what a calibration on
//! more than one trip fits).

use super::{FuelChannel, MeasuredTrip, DEFAULT_GRADE_WINDOW_M, JOIN_GAP_S, MAX_ROWS};
use crate::error::{show, Error, Result};

impl MeasuredTrip {
    /// Several trips of one car end to end, as one trip (what a calibration
    /// on more than one trip fits): each trip's times shifted to start
    /// [`JOIN_GAP_S`] after the previous one's last sample; the grade taken
    /// per trip (from its elevation over [`DEFAULT_GRADE_WINDOW_M`], as the
    /// diagnosis takes it) since the elevations of two trips need not meet;
    /// ambient and SoC kept only if every trip has them. The trips must
    /// measure the same energy channels, fuel in the same kind, and make at
    /// most [`MAX_ROWS`] samples together.
    pub fn join(trips: &[MeasuredTrip]) -> Result<MeasuredTrip> {
        let Some(first) = trips.first() else {
            return Err(Error::input("trips", "no trip to join"));
        };
        if trips.len() == 1 {
            return Ok(first.clone());
        }
        let ctx = trips.iter().map(|t| t.file.as_str()).collect::<Vec<_>>().join(" + ");
        let names = |f: &dyn Fn(&MeasuredTrip) -> bool| trips.iter().filter(|t| f(t)).map(|t| t.file.as_str()).collect::<Vec<_>>().join(", ");
        let fuel_kind = |t: &MeasuredTrip| match &t.fuel {
            None => "no fuel channel",
            Some(FuelChannel::MassGps(_)) => "fuel in g/s",
            Some(FuelChannel::VolumeCcps(_)) => "fuel in cm³/s",
            Some(FuelChannel::PowerW(_)) => "fuel as power",
        };
        let battery = |t: &MeasuredTrip| if t.battery_power_w.is_some() { "a battery channel" } else { "no battery channel" };
        for what in [&battery as &dyn Fn(&MeasuredTrip) -> &'static str, &fuel_kind] {
            let a = what(first);
            if let Some(other) = trips.iter().find(|t| what(t) != a) {
                let b = what(other);
                return Err(Error::input(&ctx, format!("{}: {a}; {}: {b}. Trips joined into one must measure the same channels", names(&|t| what(t) == a), names(&|t| what(t) == b))));
            }
        }
        let total: usize = trips.iter().map(|t| t.len()).sum();
        if total > MAX_ROWS {
            return Err(Error::input(&ctx, format!("the trips have {total} samples together; the limit is {MAX_ROWS}")));
        }
        // Optional channels, kept only if every trip has them.
        let has_ambient = |t: &MeasuredTrip| t.ambient_c.is_some();
        let has_soc = |t: &MeasuredTrip| t.soc_pct.is_some();
        let has_torque = |t: &MeasuredTrip| t.motor_torque_nm.is_some();
        let has_engine_speed = |t: &MeasuredTrip| t.engine_speed_rad_s.is_some();
        let keep_engine_speed = trips.iter().all(has_engine_speed);
        let keep_ambient = trips.iter().all(has_ambient);
        let keep_soc = trips.iter().all(has_soc);
        let keep_torque = trips.iter().all(has_torque);
        let list = trips.iter().map(|t| t.name.as_str()).collect::<Vec<_>>();
        let mut out = MeasuredTrip {
            name: list.join(" + "),
            file: ctx,
            time_s: Vec::with_capacity(total),
            time_origin_s: None,
            speed_mps: Vec::with_capacity(total),
            grade_pct: Some(Vec::with_capacity(total)),
            elevation_m: None,
            ambient_c: keep_ambient.then(Vec::new),
            battery_power_w: first.battery_power_w.as_ref().map(|_| Vec::with_capacity(total)),
            fuel: None,
            soc_pct: keep_soc.then(Vec::new),
            motor_torque_nm: keep_torque.then(Vec::new),
            engine_speed_rad_s: keep_engine_speed.then(Vec::new),
            columns: first.columns.clone(),
            ignored: Vec::new(),
            parts: Vec::with_capacity(trips.len()),
            facts: Vec::new(),
            notes: vec![format!("{} trips joined end to end, {} s apart: {}", trips.len(), show(JOIN_GAP_S), list.join(", "))],
        };
        for (what, has, kept) in [("ambient temperature", &has_ambient as &dyn Fn(&MeasuredTrip) -> bool, keep_ambient), ("SoC", &has_soc, keep_soc), ("motor torque", &has_torque, keep_torque), ("engine speed", &has_engine_speed, keep_engine_speed)] {
            if !kept && trips.iter().any(has) {
                let lacking = trips.iter().filter(|t| !has(t)).count();
                out.notes.push(format!("{what} left out: {} ha{} none", names(&|t| !has(t)), if lacking == 1 { "s" } else { "ve" }));
            }
        }
        let mut fuel: Option<Vec<f64>> = first.fuel.as_ref().map(|_| Vec::with_capacity(total));
        let ext = |dst: &mut Option<Vec<f64>>, src: Option<&Vec<f64>>| {
            if let (Some(d), Some(s)) = (dst.as_mut(), src) {
                d.extend_from_slice(s);
            }
        };
        let mut start = 0.0;
        for t in trips {
            out.parts.push(out.time_s.len());
            let t0 = t.time_s.first().copied().unwrap_or(0.0);
            out.time_s.extend(t.time_s.iter().map(|x| x - t0 + start));
            start = out.time_s.last().copied().unwrap_or(start) + JOIN_GAP_S;
            out.speed_mps.extend_from_slice(&t.speed_mps);
            ext(&mut out.grade_pct, Some(&t.grade_series_pct(DEFAULT_GRADE_WINDOW_M)));
            ext(&mut out.ambient_c, t.ambient_c.as_ref());
            ext(&mut out.battery_power_w, t.battery_power_w.as_ref());
            ext(&mut out.soc_pct, t.soc_pct.as_ref());
            ext(&mut out.motor_torque_nm, t.motor_torque_nm.as_ref());
            ext(&mut out.engine_speed_rad_s, t.engine_speed_rad_s.as_ref());
            ext(&mut fuel, t.fuel.as_ref().map(|f| match f {
                FuelChannel::MassGps(v) | FuelChannel::VolumeCcps(v) | FuelChannel::PowerW(v) => v,
            }));
            out.notes.extend(t.notes.iter().map(|n| format!("{}: {n}", t.name)));
        }
        out.fuel = match (&first.fuel, fuel) {
            (Some(FuelChannel::MassGps(_)), Some(v)) => Some(FuelChannel::MassGps(v)),
            (Some(FuelChannel::VolumeCcps(_)), Some(v)) => Some(FuelChannel::VolumeCcps(v)),
            (Some(FuelChannel::PowerW(_)), Some(v)) => Some(FuelChannel::PowerW(v)),
            _ => None,
        };
        Ok(out)
    }
}

impl MeasuredTrip {
    /// The trips a joined trip was made of ([`MeasuredTrip::parts`]), each
    /// with its own samples, times from 0 and its grade as joined; the trip
    /// itself when it is one.
    pub fn split_parts(&self) -> Vec<MeasuredTrip> {
        if self.parts.len() < 2 {
            return vec![self.clone()];
        }
        let ends: Vec<usize> = self.parts[1..].iter().copied().chain(std::iter::once(self.len())).collect();
        self.parts
            .iter()
            .zip(ends)
            .enumerate()
            .map(|(k, (&a, b))| {
                let cut = |v: &Option<Vec<f64>>| v.as_ref().map(|v| v[a.min(v.len())..b.min(v.len())].to_vec());
                let t0 = self.time_s[a];
                MeasuredTrip {
                    name: self.name.split(" + ").nth(k).unwrap_or(&self.name).to_string(),
                    file: self.file.split(" + ").nth(k).unwrap_or(&self.file).to_string(),
                    time_s: self.time_s[a..b].iter().map(|t| t - t0).collect(),
                    time_origin_s: None,
                    speed_mps: self.speed_mps[a..b].to_vec(),
                    grade_pct: cut(&self.grade_pct),
                    elevation_m: cut(&self.elevation_m),
                    ambient_c: cut(&self.ambient_c),
                    battery_power_w: cut(&self.battery_power_w),
                    fuel: self.fuel.as_ref().map(|f| match f {
                        FuelChannel::MassGps(v) => FuelChannel::MassGps(v[a..b].to_vec()),
                        FuelChannel::VolumeCcps(v) => FuelChannel::VolumeCcps(v[a..b].to_vec()),
                        FuelChannel::PowerW(v) => FuelChannel::PowerW(v[a..b].to_vec()),
                    }),
                    soc_pct: cut(&self.soc_pct),
                    motor_torque_nm: cut(&self.motor_torque_nm),
                    engine_speed_rad_s: cut(&self.engine_speed_rad_s),
                    columns: self.columns.clone(),
                    ignored: Vec::new(),
                    notes: Vec::new(),
                    facts: Vec::new(),
                    parts: Vec::new(),
                }
            })
            .collect()
    }
}

//! A log and a GPX track of the same trip, paired: many loggers (a BMS or
//! OBD reader, a fuel meter) record the energy but not the road, while a
//! phone records where and when (and how high) the car was. The pair is one
//! measured trip for the diagnosis.
//!
//! - **Alignment.** A log whose time column is absolute (ISO 8601 cells, or
//!   seconds since 1970: [`MeasuredTrip::time_origin_s`]) is placed on the
//!   track by its clock; a log with relative time is taken to start with
//!   the track's first timed point (said in the notes). Only the log's
//!   samples within the track's time span are kept; fewer than
//!   [`MIN_OVERLAP_S`] of overlap is an error that names both spans.
//! - **Speed.** The log's own speed column when it has one (a wheel speed
//!   is better than GPS); otherwise the track's: the distance along it
//!   (see [`gpx::timed_track`]), differenced over ±[`SPEED_HALF_WINDOW_S`]
//!   around each sample.
//! - **Elevation.** The log's own grade or elevation when it has one;
//!   otherwise the track's elevation at each sample (the diagnosis smooths
//!   it over distance as for any logged elevation).

use crate::error::{Error, Result};
use crate::gpx::{self, format_time, TimedTrack};
use crate::interp;
use crate::measured::{self, Column, FuelChannel, MeasuredTrip};

/// Least time the log and the track must share, s.
pub const MIN_OVERLAP_S: f64 = 60.0;
/// Speed from the track: distance differenced over ± this around a sample, s.
pub const SPEED_HALF_WINDOW_S: f64 = 1.0;
/// The log may start or end this much outside the track without a note, s
/// (a logger and a phone started by hand).
const END_SLACK_S: f64 = 2.0;

/// Pairs a log (parsed with [`crate::measured::parse_log_bytes`]) with a
/// GPX track of the same trip (module docs).
pub fn with_track(log: &MeasuredTrip, track: &TimedTrack) -> Result<MeasuredTrip> {
    let both = format!("{} + {}", log.file, track.file);
    let (a, b) = (track.time_s[0], track.time_s[track.time_s.len() - 1]);
    let mut notes = Vec::new();
    let by_clock = log.time_origin_s.unwrap_or(a);
    // A log with its own speed can be placed by matching it to the track's.
    let matched = if log.speed_mps.is_empty() { None } else { speed_offset(log, track, by_clock) };
    let origin = match (matched, log.time_origin_s) {
        (Some((o, rms)), clock) => {
            let ahead = by_clock - o;
            let what = match clock {
                Some(_) => format!("its clock is {:.0} s {} the track's", ahead.abs(), if ahead > 0.0 { "ahead of" } else { "behind" }),
                None => "its times are relative".to_string(),
            };
            notes.push(format!("{} placed on {} by matching its speed to the track's ({what}; speeds then differ by {rms:.2} m/s rms); the log starts {}", log.file, track.file, format_time(o)));
            o
        }
        (None, Some(o)) => {
            notes.push(format!("{} and {} aligned by their clocks (the log starts {})", log.file, track.file, format_time(o)));
            o
        }
        (None, None) => {
            notes.push(format!("{} has relative times: taken to start with the first timed point of {} ({}); give the log absolute times (ISO 8601 or seconds since 1970) to align by the clock", log.file, track.file, format_time(a)));
            a
        }
    };
    let n = log.time_s.len();
    let keep: Vec<usize> = (0..n).filter(|&k| (a..=b).contains(&(origin + log.time_s[k]))).collect();
    let span = |k: &[usize]| if k.len() >= 2 { log.time_s[k[k.len() - 1]] - log.time_s[k[0]] } else { 0.0 };
    if keep.len() < 3 || span(&keep) < MIN_OVERLAP_S {
        let log_end = origin + log.time_s[n - 1];
        // A clock off by whole quarter hours (up to 14 h) is a log written in local time.
        let off_s = origin - a;
        let quarters = (off_s / 900.0).round();
        let zone = if log.time_origin_s.is_some() && quarters != 0.0 && quarters.abs() <= 56.0 && (off_s - 900.0 * quarters).abs() <= 120.0 {
            format!(" (the log's clock is {:+.2} h from the track's: if it is local time, give its times with their UTC offset, e.g. 2026-06-01T12:00:00+02:00)", quarters / 4.0)
        } else {
            String::new()
        };
        return Err(Error::input(
            &both,
            format!(
                "the log ({} to {}) and the track ({} to {}) share {:.0} s; pairing needs at least {MIN_OVERLAP_S:.0} s of the same trip{zone}",
                format_time(origin),
                format_time(log_end),
                format_time(a),
                format_time(b),
                span(&keep)
            ),
        ));
    }
    let (first, last) = (keep[0], keep[keep.len() - 1]);
    let before = log.time_s[first];
    let after = log.time_s[n - 1] - log.time_s[last];
    if before > END_SLACK_S || after > END_SLACK_S {
        notes.push(format!("the log runs {before:.0} s before and {after:.0} s after the track: those samples are left out"));
    }
    let slice = |v: &[f64]| -> Vec<f64> { v[first..=last].to_vec() };
    let epoch: Vec<f64> = (first..=last).map(|k| origin + log.time_s[k]).collect();
    let mut out = log.clone();
    out.file = both;
    out.time_s = (first..=last).map(|k| log.time_s[k] - before).collect();
    out.time_origin_s = Some(origin + before);
    if log.speed_mps.is_empty() {
        out.speed_mps = epoch.iter().map(|&t| track_speed(track, t)).collect();
        out.columns.push(Column { header: format!("{}: positions", track.file), quantity: "speed".into(), unit: "m/s".into() });
        notes.push(format!("speed from the track's positions ({} s differences): GPS speed, noisier than a wheel speed", 2.0 * SPEED_HALF_WINDOW_S));
    } else {
        out.speed_mps = slice(&log.speed_mps);
        notes.push(format!("speed from the log's column; {} gives the elevation only", track.file));
    }
    if log.grade_pct.is_none() && log.elevation_m.is_none() {
        match &track.elevation_m {
            Some(z) => {
                out.elevation_m = Some(epoch.iter().map(|&t| interp(&track.time_s, z, t)).collect());
                out.columns.push(Column { header: format!("{}: <ele>", track.file), quantity: "elevation".into(), unit: "m".into() });
            }
            None => notes.push(format!("{} has no elevation and the log no grade: the trip is taken as flat", track.file)),
        }
    } else {
        out.grade_pct = log.grade_pct.as_deref().map(slice);
        out.elevation_m = log.elevation_m.as_deref().map(slice);
        notes.push("grade from the log's own column, not the track's elevation".to_string());
    }
    out.ambient_c = log.ambient_c.as_deref().map(slice);
    out.battery_power_w = log.battery_power_w.as_deref().map(slice);
    if log.speed_mps.is_empty() {
        // The log's battery sign could not be judged without a speed: now it can.
        if let Some(p) = out.battery_power_w.as_mut() {
            match log.columns.iter().find(|c| c.quantity == "battery_power") {
                Some(c) => measured::check_battery_sign(&out.time_s, &out.speed_mps, p, &c.header, &mut notes),
                None => measured::orient_battery_current(&out.time_s, &out.speed_mps, p, &mut notes),
            }
        }
    }
    out.soc_pct = log.soc_pct.as_deref().map(slice);
    out.motor_torque_nm = log.motor_torque_nm.as_deref().map(slice);
    out.engine_speed_rad_s = log.engine_speed_rad_s.as_deref().map(slice);
    if log.speed_mps.is_empty() {
        if let (Some(tq), Some(c)) = (out.motor_torque_nm.as_mut(), log.columns.iter().find(|c| c.quantity == "motor_torque")) {
            measured::orient_motor_torque(&out.time_s, &out.speed_mps, tq, &c.header, &mut notes);
        }
    }
    out.fuel = log.fuel.as_ref().map(|f| match f {
        FuelChannel::MassGps(v) => FuelChannel::MassGps(slice(v)),
        FuelChannel::VolumeCcps(v) => FuelChannel::VolumeCcps(slice(v)),
        FuelChannel::PowerW(v) => FuelChannel::PowerW(slice(v)),
    });
    notes.extend(track.notes.iter().cloned());
    notes.extend(log.notes.iter().cloned());
    out.notes = notes;
    Ok(out)
}

/// The track's speed at `t`: its distance differenced over
/// ±[`SPEED_HALF_WINDOW_S`] (one-sided at its ends), m/s.
fn track_speed(track: &TimedTrack, t: f64) -> f64 {
    let (a, b) = (track.time_s[0], track.time_s[track.time_s.len() - 1]);
    let d = |t: f64| interp(&track.time_s, &track.distance_m, t);
    let (lo, hi) = ((t - SPEED_HALF_WINDOW_S).max(a), (t + SPEED_HALF_WINDOW_S).min(b));
    if hi > lo { ((d(hi) - d(lo)) / (hi - lo)).max(0.0) } else { 0.0 }
}

/// Offsets searched around the clock's (or the track's start), s.
pub const OFFSET_SEARCH_S: f64 = 600.0;

/// Where the log (with its own speed) fits the track best: the log's start
/// time, searched in whole seconds within ±[`OFFSET_SEARCH_S`] of `around`,
/// by the mean squared difference of the two speeds (1 Hz) over at least
/// [`MIN_OVERLAP_S`] of overlap. Taken only when it clearly beats `around`
/// (less than half its mean squared difference) and the speed varies
/// enough to tell (a steady cruise matches anywhere); with the rms speed
/// difference there.
fn speed_offset(log: &MeasuredTrip, track: &TimedTrack, around: f64) -> Option<(f64, f64)> {
    let (a, b) = (track.time_s[0], track.time_s[track.time_s.len() - 1]);
    let v_track: Vec<f64> = (0..=((b - a).floor() as usize)).map(|k| track_speed(track, a + k as f64)).collect();
    let t_log = log.time_s[log.time_s.len() - 1];
    let v_log: Vec<f64> = (0..=(t_log.floor() as usize)).map(|k| interp(&log.time_s, &log.speed_mps, k as f64)).collect();
    let mean = v_log.iter().sum::<f64>() / v_log.len() as f64;
    let var = v_log.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / v_log.len() as f64;
    if var < 1.0 {
        return None; // under 1 m/s of spread: nothing to match
    }
    // Mean squared difference with the log starting at a + j seconds, and the overlap.
    let msd = |j: i64| -> Option<f64> {
        // Log sample k meets track sample j + k.
        let (k0, i0) = if j < 0 { ((-j) as usize, 0) } else { (0, j as usize) };
        let pairs = v_log.get(k0..).unwrap_or(&[]).iter().zip(v_track.get(i0..).unwrap_or(&[]));
        let n = pairs.len();
        (n as f64 >= MIN_OVERLAP_S).then(|| pairs.map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n as f64)
    };
    let j0 = (around - a).round() as i64;
    let reach = OFFSET_SEARCH_S as i64;
    let (mut best_j, mut best) = (j0, f64::INFINITY);
    for j in j0 - reach..=j0 + reach {
        if let Some(m) = msd(j) {
            if m < best {
                best = m;
                best_j = j;
            }
        }
    }
    let at_clock = msd(j0).unwrap_or(f64::INFINITY);
    if best_j != j0 && best.is_finite() && best < 0.5 * at_clock {
        Some((a + best_j as f64 + (around - a - j0 as f64), best.sqrt()))
    } else {
        None
    }
}

/// [`with_track`] from the two files' contents.
pub fn pair_files(log_file: &str, log: &[u8], track_file: &str, track: &[u8]) -> Result<MeasuredTrip> {
    let trip = crate::measured::parse_log_bytes(log_file, log)?;
    let (text, _) = crate::measured::text_from_bytes(track);
    let t = gpx::timed_track(track_file, &text)?;
    with_track(&trip, &t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measured::parse_log_bytes;

    /// A 200 s track east along the equator from 2026-06-01T10:00:00Z, one
    /// point a second: at `x_m(k)` metres at second k, with elevation
    /// `z_m(k)` when given.
    fn equator_track(file: &str, x_m: impl Fn(usize) -> f64, z_m: Option<fn(usize) -> f64>) -> TimedTrack {
        let mut g = String::from("<gpx version=\"1.1\"><trk><trkseg>\n");
        for k in 0..=200 {
            let lon = x_m(k) / (gpx::EARTH_RADIUS_M * std::f64::consts::PI / 180.0);
            let ele = z_m.map_or(String::new(), |z| format!("<ele>{}</ele>", z(k)));
            g += &format!("<trkpt lat=\"0\" lon=\"{lon:.9}\">{ele}<time>2026-06-01T10:{:02}:{:02}Z</time></trkpt>\n", k / 60, k % 60);
        }
        g += "</trkseg></trk></gpx>\n";
        gpx::timed_track(file, &g).unwrap()
    }

    /// At 10 m/s throughout, climbing 0.1 m a second when `with_ele`.
    fn track(with_ele: bool) -> TimedTrack {
        equator_track("t.gpx", |k| 10.0 * k as f64, with_ele.then_some((|k| 100.0 + 0.1 * k as f64) as fn(usize) -> f64))
    }

    fn log(header: &str, rows: impl Fn(usize) -> String, n: usize) -> MeasuredTrip {
        let mut s = format!("{header}\n");
        for k in 0..n {
            s += &rows(k);
            s.push('\n');
        }
        parse_log_bytes("log.csv", s.as_bytes()).unwrap()
    }

    #[test]
    fn a_relative_log_takes_speed_and_elevation_from_the_track() {
        let l = log("time_s,battery_power_kw", |k| format!("{k},{}", 5.0), 150);
        let p = with_track(&l, &track(true)).unwrap();
        assert_eq!(p.time_s.len(), 150);
        assert_eq!(p.time_origin_s, gpx::parse_time("2026-06-01T10:00:00Z"));
        // 10 m/s inside (the first sample's window is one-sided, still 10 m/s).
        assert!(p.speed_mps.iter().all(|v| (v - 10.0).abs() < 0.01), "{:?}", &p.speed_mps[..5]);
        let z = p.elevation_m.as_ref().unwrap();
        assert!((z[100] - 110.0).abs() < 1e-6, "{}", z[100]);
        assert!(p.notes.iter().any(|n| n.contains("relative times")), "{:?}", p.notes);
        assert_eq!(p.battery_power_w.as_ref().unwrap().len(), 150);
    }

    #[test]
    fn an_absolute_log_is_placed_by_its_clock_and_cut_to_the_track() {
        // Starts 20 s before the track, ends 20 s after it: 201 of 241 samples kept.
        let start = gpx::parse_time("2026-06-01T09:59:40Z").unwrap();
        let l = log("time_s,speed_kmh,fuel_rate_gps", |k| format!("{},36,1.0", start + k as f64), 241);
        assert_eq!(l.time_origin_s, Some(start));
        let p = with_track(&l, &track(false)).unwrap();
        assert_eq!(p.time_s.len(), 201);
        assert_eq!(p.time_s[0], 0.0);
        assert_eq!(p.time_origin_s, gpx::parse_time("2026-06-01T10:00:00Z"));
        // The log's own speed is kept; no elevation anywhere: flat, said so.
        assert!(p.speed_mps.iter().all(|v| (v - 10.0).abs() < 1e-9));
        assert!(p.elevation_m.is_none() && p.grade_pct.is_none());
        assert!(p.notes.iter().any(|n| n.contains("taken as flat")), "{:?}", p.notes);
        assert!(p.notes.iter().any(|n| n.contains("20 s before and 20 s after")), "{:?}", p.notes);
    }

    #[test]
    fn too_little_overlap_names_both_files_and_spans() {
        let start = gpx::parse_time("2026-06-01T10:02:50Z").unwrap();
        let l = log("time_s,speed_mps,battery_power_kw", |k| format!("{},10,5", start + k as f64), 100);
        let e = with_track(&l, &track(true)).unwrap_err().to_string();
        assert!(e.starts_with("log.csv + t.gpx:"), "{e}");
        assert!(e.contains("2026-06-01T10:02:50Z") && e.contains("2026-06-01T10:03:20Z") && e.contains("share 30 s"), "{e}");
    }

    #[test]
    fn a_log_with_its_own_speed_is_placed_by_matching_it() {
        // A track that stops and goes: 0–50 s standing, 50–150 s at 10 m/s, then standing.
        let t = equator_track("stop-go.gpx", |k| 10.0 * (k.clamp(49, 149) - 49) as f64, None);
        // The logger's clock is 37 s ahead: its speed rises at "10:01:27".
        let start = gpx::parse_time("2026-06-01T10:00:37Z").unwrap();
        let v = |k: usize| if (50..150).contains(&k) { 10.0 } else { 0.0 };
        let l = log("time_s,speed_mps,battery_power_kw", |k| format!("{},{},5", start + k as f64, v(k)), 180);
        // Within a second: 1 Hz samples, and the track's speed is a ±1 s difference (a step
        // in speed is two samples wide there), so a half-second shift can tie.
        let near = |p: &MeasuredTrip, at: &str| (p.time_origin_s.unwrap() - gpx::parse_time(at).unwrap()).abs() <= 1.0;
        let p = with_track(&l, &t).unwrap();
        assert!(near(&p, "2026-06-01T10:00:00Z"), "{:?}", p.notes);
        assert!(p.notes.iter().any(|n| n.contains("by matching its speed") && (n.contains("37 s ahead of") || n.contains("36 s ahead of") || n.contains("38 s ahead of"))), "{:?}", p.notes);
        // Relative times are matched too.
        let l = log("time_s,speed_mps,battery_power_kw", |k| format!("{},{},5", k, v(k + 20)), 150);
        let p = with_track(&l, &t).unwrap();
        assert!(near(&p, "2026-06-01T10:00:20Z"), "{:?}", p.notes);
        // A steady log cannot be matched: the clock stands.
        let l = log("time_s,speed_mps,battery_power_kw", |k| format!("{},10,5", start + k as f64), 100);
        let p = with_track(&l, &t).unwrap();
        assert!(p.notes.iter().any(|n| n.contains("aligned by their clocks")), "{:?}", p.notes);
    }

    #[test]
    fn a_log_in_local_time_is_told_so() {
        let start = gpx::parse_time("2026-06-01T12:00:00Z").unwrap();
        let l = log("time_s,speed_mps,battery_power_kw", |k| format!("{},10,5", start + k as f64), 200);
        let e = with_track(&l, &track(true)).unwrap_err().to_string();
        assert!(e.contains("share 0 s") && e.contains("+2.00 h from the track's") && e.contains("UTC offset"), "{e}");
    }

    #[test]
    fn a_paired_trip_round_trips_through_its_csv() {
        // 2 Hz with ISO 8601 stamps between the track's seconds, for 100 s.
        let stamp = |k: usize| {
            let t = 0.25 + 0.5 * k as f64;
            format!("2026-06-01T10:{:02}:{:05.2}Z", (t / 60.0) as usize, t % 60.0)
        };
        let l = log("timestamp,battery_voltage_v,battery_current_a", |k| format!("{},350,{}", stamp(k), if k % 7 == 0 { -20.0 } else { 30.0 }), 200);
        let p = with_track(&l, &track(true)).unwrap();
        let text = p.to_csv(&p.notes);
        let back = crate::measured::parse("back.csv", &text).unwrap();
        assert_eq!(back.time_s, p.time_s);
        assert_eq!(back.speed_mps, p.speed_mps);
        assert_eq!(back.elevation_m, p.elevation_m);
        assert_eq!(back.battery_power_w, p.battery_power_w);
        // What the pairing did is kept as `# note:` lines.
        for n in &p.notes {
            assert!(back.notes.contains(n), "{n} lost: {:?}", back.notes);
        }
    }
}

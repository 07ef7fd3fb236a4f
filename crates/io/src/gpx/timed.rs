//! A track as a function of time (no route built), for pairing with a log
//! of the same trip.

use super::read::read;
use super::{haversine_m, RUN_LIMIT, STANDSTILL_M};
use crate::error::{Error, Result};
use crate::route::MAX_SPEED_MPS;

/// A recorded track as a function of time, for pairing with a log of the
/// same trip (`crate::track`): no route is built.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedTrack {
    pub file: String,
    /// Seconds since 1970, strictly increasing.
    pub time_s: Vec<f64>,
    /// Distance travelled along the track, m (haversine; a move of less
    /// than [`STANDSTILL_M`] from the last position counted is GPS drift
    /// while standing and adds nothing).
    pub distance_m: Vec<f64>,
    /// Elevation, m; missing values interpolated over time (held at the
    /// ends); `None` when no point has one.
    pub elevation_m: Option<Vec<f64>>,
    pub notes: Vec<String>,
}

/// Reads a GPX track's timed points. Points without `<time>` are dropped,
/// as are points whose time does not increase and GPS glitches (faster
/// than [`MAX_SPEED_MPS`] from the last kept point); [`RUN_LIMIT`] drops in
/// a row is an error, as in [`parse`](super::parse).
pub fn timed_track(file: &str, text: &str) -> Result<TimedTrack> {
    let g = read(file, text)?;
    let mut notes = Vec::new();
    let (mut time_s, mut distance_m, mut ele): (Vec<f64>, Vec<f64>, Vec<Option<f64>>) = (Vec::new(), Vec::new(), Vec::new());
    let (mut untimed, mut dropped, mut run) = (0usize, 0usize, 0usize);
    let mut at: Option<(f64, f64)> = None; // the last position counted
    for p in &g.points {
        let Some(t) = p.time else {
            untimed += 1;
            continue;
        };
        if let (Some(&t_last), Some(&x_last), Some((lat, lon))) = (time_s.last(), distance_m.last(), at) {
            let dx = haversine_m(lat, lon, p.lat, p.lon);
            if t <= t_last || dx / (t - t_last) > MAX_SPEED_MPS {
                dropped += 1;
                run += 1;
                if run >= RUN_LIMIT {
                    return Err(Error::line(file, p.line, format!("{RUN_LIMIT} points in a row go back in time or jump faster than {MAX_SPEED_MPS} m/s: the file joins recordings that do not follow each other")));
                }
                continue;
            }
            run = 0;
            let moved = dx >= STANDSTILL_M;
            time_s.push(t);
            distance_m.push(x_last + if moved { dx } else { 0.0 });
            if moved {
                at = Some((p.lat, p.lon));
            }
        } else {
            time_s.push(t);
            distance_m.push(0.0);
            at = Some((p.lat, p.lon));
        }
        ele.push(p.ele);
    }
    if time_s.len() < 2 {
        return Err(Error::input(file, format!("the {} has {} timed points; pairing it with a log needs at least 2 points with <time>", g.kind, time_s.len())));
    }
    if untimed > 0 {
        notes.push(format!("{file}: {untimed} points without <time> left out"));
    }
    if dropped > 0 {
        notes.push(format!("{file}: {dropped} points dropped (time not increasing, or a jump faster than {MAX_SPEED_MPS} m/s)"));
    }
    let known: Vec<usize> = (0..ele.len()).filter(|&i| ele[i].is_some()).collect();
    let elevation_m = if known.is_empty() {
        None
    } else {
        let (tk, zk): (Vec<f64>, Vec<f64>) = known.iter().map(|&i| (time_s[i], ele[i].unwrap_or(0.0))).unzip();
        if known.len() < ele.len() {
            notes.push(format!("{file}: {} of {} points have no elevation: interpolated over time", ele.len() - known.len(), ele.len()));
        }
        Some(time_s.iter().map(|&t| crate::interp(&tk, &zk, t)).collect())
    };
    Ok(TimedTrack { file: file.to_string(), time_s, distance_m, elevation_m, notes })
}

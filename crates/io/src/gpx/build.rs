//! A track to a route: cleaning the points, the nodes' speeds and idle
//! times, and the per-run time scaling (see the module doc).

use super::elevation::{elevations, smooth};
use super::read::{read, RawPoint};
use super::simplify::simplify;
use super::time::looks_like_a_time;
use super::*;
use crate::error::{show, Error, Result};
use crate::plural;
use crate::route::{Node, Route, MAX_SPEED_MPS};

/// A kept point: where it is along the track and when it was reached/left.
#[derive(Debug, Clone, Copy)]
pub(super) struct Sample {
    pub(super) x: f64,
    pub(super) t_arr: f64,
    pub(super) t_dep: f64,
    pub(super) ele: Option<f64>,
    pub(super) lat: f64,
    pub(super) lon: f64,
}

impl Sample {
    fn at(p: &RawPoint, x: f64) -> Sample {
        let t = p.time.unwrap_or(0.0);
        Sample { x, t_arr: t, t_dep: t, ele: p.ele, lat: p.lat, lon: p.lon }
    }
}

pub(super) fn build(file: &str, text: &str, cruise_mps: Option<f64>) -> Result<GpxRoute> {
    let g = read(file, text)?;
    let mut notes = Vec::new();
    let n_read = g.points.len();
    notes.push(format!(
        "read {} from {} ({})",
        plural(n_read, "point", "points"),
        plural(g.paths, g.kind, if g.kind == "track" { "tracks" } else { "routes" }),
        plural(g.segments, "segment", "segments joined in order, each gap a straight line")
    ));
    if g.ignored_route_points > 0 {
        notes.push(format!("ignored {} (<rtept>): the file has a track", plural(g.ignored_route_points, "route point", "route points")));
    }
    if g.implausible_ele > 0 {
        notes.push(format!("{} outside {}..{} m taken as missing", plural(g.implausible_ele, "elevation", "elevations"), PLAUSIBLE_ELE_M.0, PLAUSIBLE_ELE_M.1));
    }
    let timed: Vec<RawPoint> = g.points.iter().filter(|p| p.time.is_some()).copied().collect();
    // A track most of whose points have no time is not a timed track with a
    // few glitches: its timed points would make a route of a fraction of it.
    let mostly_untimed = (n_read - timed.len()) as f64 > MAX_UNTIMED_SHARE * n_read as f64;
    if timed.len() >= 2 && mostly_untimed {
        let first = g.points.iter().find(|p| p.time.is_none()).map_or(0, |p| p.line);
        match cruise_mps {
            None => {
                return Err(Error::line(file, first, format!(
                    "{} of the {} points have no <time> (the first here): speed cannot be derived from the {} timed ones; export the track with timestamps on every point, or give the route as a CSV",
                    n_read - timed.len(), n_read, timed.len())))
            }
            Some(_) => notes.push(format!("{} of the {n_read} points have no <time>: the whole track is driven at the cruising speed", n_read - timed.len())),
        }
    }
    let samples = if timed.len() >= 2 && !mostly_untimed {
        if timed.len() < n_read {
            let first = g.points.iter().find(|p| p.time.is_none()).map_or(0, |p| p.line);
            notes.push(format!("dropped {} without <time> (first at line {first})", plural(n_read - timed.len(), "point", "points")));
        }
        if cruise_mps.is_some() {
            notes.push("the points have times: speed comes from them, not from the cruising speed".into());
        }
        clean_timed(file, &timed, &mut notes)?
    } else {
        let Some(_) = cruise_mps else {
            let have = if timed.len() == 1 { format!(" (only 1 of {n_read} points has one)") } else { String::new() };
            return Err(Error::input(file, format!(
                "GPX has no <time> on its points{have}: speed cannot be derived from it; export the track with timestamps (GPS loggers and most apps record them), or give the route as a CSV")));
        };
        // The few times a mostly untimed track has are not used either.
        let untimed: Vec<RawPoint> = g.points.iter().map(|p| RawPoint { time: None, ..*p }).collect();
        clean_untimed(file, &untimed, &mut notes)?
    };
    let m = samples.len();
    let x: Vec<f64> = samples.iter().map(|s| s.x).collect();

    // Elevation: fill gaps, smooth.
    let zbar = match elevations(&samples) {
        None => {
            notes.push("no <ele> on the points: grade 0 everywhere".into());
            None
        }
        Some((z, filled)) => {
            if filled > 0 {
                notes.push(format!("interpolated {} over distance", plural(filled, "missing elevation", "missing elevations")));
            }
            Some(smooth(&x, &z))
        }
    };

    // Speed of each sample (before the per-run time scaling).
    let timed_mode = cruise_mps.is_none() || (timed.len() >= 2 && !mostly_untimed);
    let v: Vec<f64> = if timed_mode {
        let u: Vec<f64> = (0..m - 1).map(|j| (x[j + 1] - x[j]) / (samples[j + 1].t_arr - samples[j].t_dep)).collect();
        let idle = |j: usize| samples[j].t_dep > samples[j].t_arr;
        (0..m)
            .map(|j| {
                if idle(j) {
                    0.0
                } else if j == 0 {
                    if u[0] < START_STOP_MPS { 0.0 } else { u[0] }
                } else if j == m - 1 {
                    if u[m - 2] < START_STOP_MPS { 0.0 } else { u[m - 2] }
                } else {
                    0.5 * (u[j - 1] + u[j])
                }
            })
            .collect()
    } else {
        let c = cruise_mps.unwrap_or(0.0);
        (0..m).map(|j| if j == 0 || j == m - 1 { 0.0 } else { c }).collect()
    };
    if timed_mode {
        if v[0] > 0.0 {
            notes.push(format!("the track starts moving ({} m/s): the first node keeps that speed", show(round3(v[0]))));
        }
        if v[m - 1] > 0.0 {
            notes.push(format!("the track ends moving ({} m/s): the last node keeps that speed", show(round3(v[m - 1]))));
        }
    }

    // Simplification.
    let kept: Vec<usize> = if m > SIMPLIFY_ABOVE_POINTS {
        let k = simplify(&samples, zbar.as_deref(), if timed_mode { Some(&v) } else { None });
        notes.push(format!(
            "simplified {m} points to {} (Douglas–Peucker: elevation within {SIMPLIFY_ELEVATION_M} m, speed within {SIMPLIFY_SPEED_MPS} m/s, shape within {SIMPLIFY_SHAPE_M} m; every stop and at least every {SIMPLIFY_CHUNK}th point kept)",
            k.len()
        ));
        k
    } else {
        (0..m).collect()
    };

    // Nodes, with a halfway node between two stops.
    let mut nodes: Vec<Node> = Vec::with_capacity(kept.len() + 16);
    let mut outline: Vec<[f64; 2]> = Vec::with_capacity(kept.len() + 16);
    let mut dts: Vec<f64> = Vec::with_capacity(kept.len() + 16);
    let (mut clamped, mut inserted) = (0usize, 0usize);
    for (w, &a) in kept.iter().enumerate() {
        let sa = &samples[a];
        let grade = match (&zbar, kept.get(w + 1)) {
            (Some(z), Some(&b)) => {
                let g = (z[b] - z[a]) / (x[b] - x[a]) * 100.0;
                if g.abs() > MAX_GRADE_PCT {
                    clamped += 1;
                }
                g.clamp(-MAX_GRADE_PCT, MAX_GRADE_PCT)
            }
            (Some(_), None) => nodes.last().map_or(0.0, |n: &Node| n.grade_pct),
            (None, _) => 0.0,
        };
        let idle = if timed_mode { sa.t_dep - sa.t_arr } else { 0.0 };
        nodes.push(Node { distance_m: sa.x, speed_mps: v[a], grade_pct: grade, idle_s: idle });
        outline.push([sa.lat, sa.lon]);
        let Some(&b) = kept.get(w + 1) else { break };
        let sb = &samples[b];
        let dx = sb.x - sa.x;
        let dt = sb.t_arr - sa.t_dep;
        if v[a] == 0.0 && v[b] == 0.0 {
            // Stop to stop in one segment: peak halfway, exactly dt.
            let vm = if timed_mode { 2.0 * dx / dt } else { cruise_mps.unwrap_or(1.0) };
            nodes.push(Node { distance_m: sa.x + 0.5 * dx, speed_mps: vm.min(MAX_SPEED_MPS), grade_pct: grade, idle_s: 0.0 });
            outline.push(midpoint(sa.lat, sa.lon, sb.lat, sb.lon));
            dts.extend([0.5 * dt, 0.5 * dt]);
            inserted += 1;
        } else {
            dts.push(dt);
        }
    }
    if inserted > 0 {
        notes.push(format!("inserted {} between two stops (peak speed 2·dx/dt)", plural(inserted, "halfway node", "halfway nodes")));
    }
    if zbar.is_some() {
        notes.push(format!(
            "grade: elevation averaged over distance in a {} m window (at least {SMOOTH_MIN_POINTS} points; sliding inwards at the ends, with a local linear fit where it is lopsided), then differenced per segment; |grade| capped at {MAX_GRADE_PCT} % on {}",
            2.0 * SMOOTH_HALF_WINDOW_M,
            plural(clamped, "segment", "segments")
        ));
    }

    if timed_mode {
        scale_runs(&mut nodes, &dts, &mut notes);
    } else {
        notes.push(format!("no <time>: driven at a constant {} m/s, from a stop at the start to a stop at the end", show(cruise_mps.unwrap_or(0.0))));
    }

    // A recording app's track name is often its start time: the file's name
    // tells routes apart better then.
    let name = match g.name.clone() {
        Some(n) if !looks_like_a_time(&n) => n,
        _ => crate::route_name_from_file(file, "gpx"),
    };
    let route = Route { name, nodes };
    route.validate(file, None)?;
    if timed_mode {
        let track_s = samples[m - 1].t_dep - samples[0].t_arr;
        notes.push(format!(
            "{} nodes, {} m, {} s (track: {} s)",
            route.nodes.len(),
            show(round3(route.total_distance_m())),
            show(round3(route.total_time_s())),
            show(round3(track_s))
        ));
    } else {
        notes.push(format!("{} nodes, {} m, {} s", route.nodes.len(), show(round3(route.total_distance_m())), show(round3(route.total_time_s()))));
    }
    Ok(GpxRoute { route, outline, notes })
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

fn midpoint(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> [f64; 2] {
    let mut l2 = lon2;
    if l2 - lon1 > 180.0 {
        l2 -= 360.0;
    } else if lon1 - l2 > 180.0 {
        l2 += 360.0;
    }
    let mut lon = 0.5 * (lon1 + l2);
    if lon > 180.0 {
        lon -= 360.0;
    } else if lon < -180.0 {
        lon += 360.0;
    }
    [0.5 * (lat1 + lat2), lon]
}

fn clean_timed(file: &str, pts: &[RawPoint], notes: &mut Vec<String>) -> Result<Vec<Sample>> {
    let mut s: Vec<Sample> = Vec::with_capacity(pts.len());
    let (mut dup, mut still, mut glitch, mut back) = (0usize, 0usize, 0usize, 0usize);
    let (mut glitch_line, mut back_line) = (0usize, 0usize);
    let (mut glitch_run, mut back_run, mut back_run_line) = (0usize, 0usize, 0usize);
    let speed = |a: &RawPoint, b: &RawPoint| {
        let dt = b.time.unwrap_or(0.0) - a.time.unwrap_or(0.0);
        if dt > 0.0 { haversine_m(a.lat, a.lon, b.lat, b.lon) / dt } else { f64::INFINITY }
    };
    for (i, p) in pts.iter().enumerate() {
        let t = p.time.unwrap_or(0.0);
        let Some(k) = s.last().copied() else {
            s.push(Sample::at(p, 0.0));
            continue;
        };
        let d = haversine_m(k.lat, k.lon, p.lat, p.lon);
        let dt = t - k.t_dep;
        if dt == 0.0 && d < STANDSTILL_M {
            dup += 1;
            continue;
        }
        if dt < 0.0 {
            back += 1;
            back_run += 1;
            if back_run == 1 {
                back_run_line = p.line;
            }
            if back_line == 0 {
                back_line = p.line;
            }
            if back_run >= RUN_LIMIT {
                return Err(Error::line(file, p.line, format!("time goes backwards for {RUN_LIMIT} points in a row (since line {back_run_line}): the file joins recordings out of order; split it or sort its segments")));
            }
            continue;
        }
        back_run = 0;
        if d < STANDSTILL_M {
            still += 1;
            if let Some(last) = s.last_mut() {
                last.t_dep = t;
            }
            continue;
        }
        let u = if dt > 0.0 { d / dt } else { f64::INFINITY };
        if u > MAX_SPEED_MPS {
            glitch += 1;
            if glitch_line == 0 {
                glitch_line = p.line;
            }
            // The first point itself may be the glitch: the next hop is plausible.
            if s.len() == 1 && k.t_dep == k.t_arr && pts.get(i + 1).is_some_and(|q| speed(p, q) <= MAX_SPEED_MPS) {
                s[0] = Sample::at(p, 0.0);
                glitch_run = 0;
                continue;
            }
            glitch_run += 1;
            if glitch_run >= RUN_LIMIT {
                return Err(Error::line(file, p.line, format!(
                    "{RUN_LIMIT} points in a row are reached faster than {MAX_SPEED_MPS} m/s from the last good point ({} m in {} s here): the track jumps; split the file where it does",
                    show(d.round()), show(dt))));
            }
            continue;
        }
        glitch_run = 0;
        s.push(Sample { x: k.x + d, t_arr: t, t_dep: t, ele: p.ele, lat: p.lat, lon: p.lon });
    }
    if dup > 0 {
        notes.push(format!("dropped {} (same time and place)", plural(dup, "duplicate point", "duplicate points")));
    }
    if glitch > 0 {
        notes.push(format!("dropped {} as GPS glitches (faster than {MAX_SPEED_MPS} m/s from the previous point; first at line {glitch_line})", plural(glitch, "point", "points")));
    }
    if back > 0 {
        notes.push(format!("dropped {} whose time is before the previous point's (first at line {back_line})", plural(back, "point", "points")));
    }
    let (s, hops) = merge_drift_hops(s);
    if hops > 0 {
        notes.push(format!("merged {} of less than {DRIFT_HOP_M} m between two stops (GPS drift while standing) into the stops", plural(hops, "hop", "hops")));
    }
    if s.len() < 2 {
        return Err(Error::input(file, format!("the track never moves: all {} timed points are within {STANDSTILL_M} m of the first (or were dropped)", pts.len())));
    }
    let stops = s.iter().filter(|k| k.t_dep > k.t_arr).count();
    if still > 0 {
        let idle: f64 = s.iter().map(|k| k.t_dep - k.t_arr).sum();
        notes.push(format!(
            "merged {} within {STANDSTILL_M} m of the previous one into {} ({} s idle in all)",
            plural(still, "standing point", "standing points"),
            plural(stops, "stop", "stops"),
            show(round3(idle))
        ));
    }
    Ok(s)
}

/// Merges consecutive stops less than DRIFT_HOP_M apart (see the module doc).
fn merge_drift_hops(s: Vec<Sample>) -> (Vec<Sample>, usize) {
    let mut out: Vec<Sample> = Vec::with_capacity(s.len());
    let mut offset = 0.0;
    let mut last_stop: Option<usize> = None;
    let mut hops = 0;
    for mut p in s {
        p.x -= offset;
        let stop = p.t_dep > p.t_arr;
        if let (true, Some(k)) = (stop, last_stop) {
            let hop = p.x - out[k].x;
            if hop < DRIFT_HOP_M {
                offset += hop;
                out[k].t_dep = p.t_dep;
                out.truncate(k + 1);
                hops += 1;
                continue;
            }
        }
        out.push(p);
        if stop {
            last_stop = Some(out.len() - 1);
        }
    }
    (out, hops)
}

fn clean_untimed(file: &str, pts: &[RawPoint], notes: &mut Vec<String>) -> Result<Vec<Sample>> {
    let mut s: Vec<Sample> = Vec::with_capacity(pts.len());
    let mut dup = 0usize;
    for p in pts {
        match s.last() {
            None => s.push(Sample::at(p, 0.0)),
            Some(k) => {
                let d = haversine_m(k.lat, k.lon, p.lat, p.lon);
                if d < STANDSTILL_M {
                    dup += 1;
                } else {
                    s.push(Sample { x: k.x + d, t_arr: 0.0, t_dep: 0.0, ele: p.ele, lat: p.lat, lon: p.lon });
                }
            }
        }
    }
    if dup > 0 {
        notes.push(format!("dropped {} within {STANDSTILL_M} m of the previous one", plural(dup, "point", "points")));
    }
    notes.push("no times: no glitch filtering and no stops other than at the ends".into());
    if s.len() < 2 {
        return Err(Error::input(file, format!("the track has no length: all {} points are within {STANDSTILL_M} m of the first", pts.len())));
    }
    Ok(s)
}

/// Scales the speeds of each run between stops so that the run's node
/// kinematics take exactly its recorded time `dts` (one per segment).
fn scale_runs(nodes: &mut [Node], dts: &[f64], notes: &mut Vec<String>) {
    let n = nodes.len();
    let (mut lo_f, mut hi_f) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut capped = 0usize;
    let mut start = 0;
    while start < n - 1 {
        let mut end = start + 1;
        while end < n - 1 && nodes[end].speed_mps != 0.0 {
            end += 1;
        }
        let (mut t_track, mut t_model) = (0.0, 0.0);
        for j in start..end {
            let vs = nodes[j].speed_mps + nodes[j + 1].speed_mps;
            t_track += dts[j];
            t_model += 2.0 * (nodes[j + 1].distance_m - nodes[j].distance_m) / vs;
        }
        let f = t_model / t_track;
        if f.is_finite() && f > 0.0 {
            lo_f = lo_f.min(f);
            hi_f = hi_f.max(f);
            for node in &mut nodes[start..=end] {
                if node.speed_mps > 0.0 {
                    let v = node.speed_mps * f;
                    if v > MAX_SPEED_MPS {
                        capped += 1;
                    }
                    node.speed_mps = v.min(MAX_SPEED_MPS);
                }
            }
        }
        start = end;
    }
    if lo_f.is_finite() {
        notes.push(format!(
            "speed: node speed = mean of its two intervals' speeds (0 at stops), then scaled per run between stops by {}..{} so each run takes its recorded time",
            show(round3(lo_f)),
            show(round3(hi_f))
        ));
    }
    if capped > 0 {
        notes.push(format!("{} capped at {MAX_SPEED_MPS} m/s after scaling: the route is slightly slower than the track", plural(capped, "speed", "speeds")));
    }
}

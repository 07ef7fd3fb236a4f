//! GPX 1.0/1.1 tracks to routes. A recorded track (points with position,
//! time and elevation) becomes nodes of distance, speed, grade and idle time.
//!
//! Reading
//! - XML by `roxmltree`, with DTDs refused (no entity expansion, so no XML
//!   bombs) and a node limit. Elements are matched by local name only, so
//!   GPX 1.0, 1.1 and unnamespaced files read alike: `gpx/trk/trkseg/trkpt`
//!   (all segments of all tracks, in document order) or, when the file has
//!   no track points, `gpx/rte/rtept`. Per point: attributes `lat`, `lon`;
//!   children `ele` and `time`; anything else is ignored.
//! - Times: `YYYY-MM-DDTHH:MM:SS[.fff]` followed by `Z`, `±HH:MM`, `±HHMM`,
//!   `±HH` or nothing (GPX times are UTC). Elevations outside −1000..10 000 m
//!   are taken as "unknown" markers (devices write −9999 or 99999) and
//!   treated as missing.
//! - Limits: [`MAX_FILE_BYTES`], [`MAX_POINTS`] points (an error beyond).
//!
//! Cleaning (distances are haversine on a sphere of radius [`EARTH_RADIUS_M`];
//! each point is compared with the last *kept* point)
//! - Same time and within [`STANDSTILL_M`]: a duplicate, dropped.
//! - Later time but within [`STANDSTILL_M`]: standing still; the point is
//!   merged into the kept one, whose departure time moves on. The time between
//!   arrival and departure is the node's idle time (speed 0).
//! - Standing GPS drifts: a position wandering off by more than 1 m splits a
//!   stop into stops with hops between. Two stops with less than
//!   [`DRIFT_HOP_M`] of travel between them are therefore merged into one
//!   (the hop's distance is removed and its time becomes idle time).
//! - Faster than [`MAX_SPEED_MPS`] (100 m/s) from the kept point: a GPS glitch,
//!   dropped. If it is the very first point that is off (the second point is
//!   far from it but the third is close to the second), the first is dropped.
//! - Time not increasing: dropped. [`RUN_LIMIT`] such drops (glitch or time)
//!   in a row is an error: the file joins recordings that do not follow each
//!   other, and dropping the rest would silently cut the route.
//! - Points without `<time>` when others have one are dropped. With fewer than
//!   2 timed points there is no speed: [`parse`] is an error and
//!   [`parse_with_speed`] drives the track at a constant cruising speed
//!   (speed 0 at the first and last node only).
//! - Gaps between segments are ordinary intervals: the straight line between
//!   the last point of one segment and the first of the next, at the time
//!   between them.
//!
//! Speed (timed tracks). Each interval between kept points has a mean speed
//! u = Δdistance/Δtime (Δtime from the departure of one to the arrival at the
//! next). A node's speed is the mean of the speeds of its two intervals; it
//! is 0 where the track stands still (idle), and at the first/last node when
//! the track stands still there or its first/last interval is slower than
//! [`START_STOP_MPS`] (the recording starts/ends at a stop); otherwise the
//! end node takes its interval's speed (a track cut out of a drive). The node
//! kinematics (constant acceleration, dt = 2·dx/(va+vb)) then give almost,
//! not exactly, the recorded time, so the speeds of each run between two
//! stops (nodes of speed 0, or the ends) are scaled by one factor so that the
//! run takes exactly its recorded time. Stops therefore happen when they
//! happened, and the route's total time equals the track's (moving + idle),
//! unless a scaled speed had to be capped at 100 m/s (noted). Two stops in a
//! row (a hop of a few metres between two standstills) get a node halfway
//! with speed 2·dx/dt: a triangular profile that takes exactly dt.
//!
//! Grade. Elevation is resampled over distance (linear between points) and
//! averaged over a window centred on each point: ±[`SMOOTH_HALF_WINDOW_M`]
//! (100 m in all), widened to reach at least 2 points on each side
//! ([`SMOOTH_MIN_POINTS`] = 5 points in all); within half a window of an end
//! of the track the window slides inwards, keeping its length. Where the
//! window is lopsided (near the ends, or widened on one side) the
//! least-squares line through z(x) over the window, taken at the point,
//! replaces the plain mean (for a centred window they are equal), so a
//! uniform slope keeps its grade up to the ends. The grade of node i (for
//! segment i → i+1, see `route.rs`) is the smoothed elevation change over the
//! segment length, clamped to ±[`MAX_GRADE_PCT`] %. Missing elevations are
//! interpolated over distance between their neighbours (held at the ends);
//! with no elevation at all the grade is 0. All of this is in `notes`.
//!
//! Simplification. Tracks with more than [`SIMPLIFY_ABOVE_POINTS`] kept
//! points are reduced by Douglas–Peucker, keeping the union of the points
//! needed for (distance, smoothed elevation) within [`SIMPLIFY_ELEVATION_M`],
//! (distance, speed) within [`SIMPLIFY_SPEED_MPS`] and the horizontal shape
//! (for drawing `outline`) within [`SIMPLIFY_SHAPE_M`]. Every stop and every
//! [`SIMPLIFY_CHUNK`]-th point is always kept (this also bounds the
//! worst-case cost). Distances of kept points are those of the full track, so
//! simplification never changes the route length, and speeds are scaled
//! per run after it, so it never changes the time either.
//!
//! `outline` has one `[lat, lon]` per route node (an inserted halfway node
//! gets the midpoint of its neighbours), so it can be coloured node by node.

use roxmltree::{Document, Node as XmlNode, ParsingOptions};

use crate::error::{show, Error, Result};
use crate::route::{Node, Route, MAX_SPEED_MPS};
use super::plural;

/// Largest accepted GPX file, bytes.
pub const MAX_FILE_BYTES: usize = 128 * 1024 * 1024;
/// Most track (or route) points accepted.
pub const MAX_POINTS: usize = 200_000;
/// Limit on XML nodes (elements, text...), a memory guard before counting points.
pub const MAX_XML_NODES: u32 = 8_000_000;
/// Mean Earth radius (IUGG), m.
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;
/// A point closer than this to the last kept point is standing still (or a duplicate), m.
pub const STANDSTILL_M: f64 = 1.0;
/// Between two stops, a move shorter than this is GPS drift while standing: the stops merge, m.
pub const DRIFT_HOP_M: f64 = 5.0;
/// A first/last interval slower than this means the track starts/ends at a stop, m/s.
pub const START_STOP_MPS: f64 = 3.0;
/// Dropped points in a row (glitches, or time going backwards) that make an error.
pub const RUN_LIMIT: usize = 10;
/// Half of the elevation smoothing window, m.
pub const SMOOTH_HALF_WINDOW_M: f64 = 50.0;
/// Fewest points in the elevation smoothing window.
pub const SMOOTH_MIN_POINTS: usize = 5;
/// Largest grade magnitude produced from elevation, %.
pub const MAX_GRADE_PCT: f64 = 30.0;
/// Tracks with more kept points than this are simplified.
pub const SIMPLIFY_ABOVE_POINTS: usize = 20_000;
/// Douglas–Peucker tolerance on smoothed elevation, m.
pub const SIMPLIFY_ELEVATION_M: f64 = 2.0;
/// Douglas–Peucker tolerance on speed, m/s.
pub const SIMPLIFY_SPEED_MPS: f64 = 0.5;
/// Douglas–Peucker tolerance on the horizontal shape, m.
pub const SIMPLIFY_SHAPE_M: f64 = 5.0;
/// At least every this many points one is kept when simplifying.
pub const SIMPLIFY_CHUNK: usize = 500;
/// Elevations outside this range are "unknown" markers, m.
const PLAUSIBLE_ELE_M: (f64, f64) = (-1000.0, 10_000.0);

/// A route read from GPX, with the shape of the track and what was done.
#[derive(Debug, Clone, PartialEq)]
pub struct GpxRoute {
    pub route: Route,
    /// `[lat, lon]` in degrees, one per route node, for drawing the track.
    pub outline: Vec<[f64; 2]>,
    /// What was done: points read, dropped, merged, smoothing, simplification.
    pub notes: Vec<String>,
}

/// Reads a GPX track with timestamps. Without `<time>` on the points this is
/// an error (see [`parse_with_speed`]). `file` names the source in errors and
/// gives the route its name when the track has none.
pub fn parse(file: &str, text: &str) -> Result<GpxRoute> {
    build(file, text, None)
}

/// Like [`parse`], but a track without times is driven at `speed_mps`
/// (stopped at the first and last node). A track with times uses its times.
pub fn parse_with_speed(file: &str, text: &str, speed_mps: f64) -> Result<GpxRoute> {
    if !(speed_mps.is_finite() && speed_mps > 0.0 && speed_mps <= MAX_SPEED_MPS) {
        return Err(Error::input(file, format!("cruising speed must be above 0 and at most {MAX_SPEED_MPS} m/s, got {}", show(speed_mps))));
    }
    build(file, text, Some(speed_mps))
}

// ---------------------------------------------------------------- reading

#[derive(Debug, Clone, Copy)]
struct RawPoint {
    lat: f64,
    lon: f64,
    ele: Option<f64>,
    /// Seconds since 1970-01-01T00:00:00Z.
    time: Option<f64>,
    line: usize,
}

struct Gpx {
    name: Option<String>,
    points: Vec<RawPoint>,
    /// "track" or "route".
    kind: &'static str,
    paths: usize,
    segments: usize,
    ignored_route_points: usize,
    implausible_ele: usize,
}

fn line_of(doc: &Document, pos: usize) -> usize {
    doc.text_pos_at(pos).row as usize
}

/// Line numbers of increasing byte positions in O(file) overall
/// (`Document::text_pos_at` scans from the start on every call).
struct Lines<'t> {
    text: &'t [u8],
    pos: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, pos: usize) -> usize {
        let pos = pos.min(self.text.len());
        if pos < self.pos {
            self.pos = 0;
            self.line = 1;
        }
        self.line += self.text[self.pos..pos].iter().filter(|&&c| c == b'\n').count();
        self.pos = pos;
        self.line
    }
}

fn is_elem(n: &XmlNode, name: &str) -> bool {
    n.is_element() && n.tag_name().name() == name
}

fn child<'a, 'i>(n: XmlNode<'a, 'i>, name: &str) -> Option<XmlNode<'a, 'i>> {
    n.children().find(|c| is_elem(c, name))
}

fn child_text(n: XmlNode, name: &str) -> Option<String> {
    let t = child(n, name)?.text()?;
    let t: String = t.split_whitespace().collect::<Vec<_>>().join(" ");
    if t.is_empty() {
        None
    } else {
        Some(t.chars().take(200).collect())
    }
}

fn read(file: &str, text: &str) -> Result<Gpx> {
    if text.len() > MAX_FILE_BYTES {
        return Err(Error::input(file, format!("file is {} bytes; the limit for GPX is {MAX_FILE_BYTES}", text.len())));
    }
    let opts = ParsingOptions { allow_dtd: false, nodes_limit: MAX_XML_NODES, ..ParsingOptions::default() };
    let doc = Document::parse_with_options(text, opts).map_err(|e| match e {
        roxmltree::Error::DtdDetected => Error::input(file, "not a GPX file: it has a DTD (<!DOCTYPE ...>), which is refused (GPX has none, and DTD entities can expand without bound)"),
        roxmltree::Error::NodesLimitReached => Error::input(file, format!("more than {MAX_XML_NODES} XML nodes: too large (the limit is {MAX_POINTS} points)")),
        e => Error::line(file, e.pos().row as usize, format!("not a GPX file: not well-formed XML ({e})")),
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "gpx" {
        return Err(Error::line(file, line_of(&doc, root.range().start), format!("not a GPX file: the root element is <{}>, expected <gpx>", root.tag_name().name())));
    }
    let mut lines = Lines { text: text.as_bytes(), pos: 0, line: 1 };
    let mut g = Gpx { name: None, points: Vec::new(), kind: "track", paths: 0, segments: 0, ignored_route_points: 0, implausible_ele: 0 };
    for trk in root.children().filter(|n| is_elem(n, "trk")) {
        let before = g.points.len();
        for seg in trk.children().filter(|n| is_elem(n, "trkseg")) {
            let seg_before = g.points.len();
            for pt in seg.children().filter(|n| is_elem(n, "trkpt")) {
                push_point(&doc, &mut lines, file, pt, &mut g)?;
            }
            if g.points.len() > seg_before {
                g.segments += 1;
            }
        }
        if g.points.len() > before {
            g.paths += 1;
            if g.name.is_none() {
                g.name = child_text(trk, "name");
            }
        }
    }
    let routes = root.children().filter(|n| is_elem(n, "rte"));
    if g.points.is_empty() {
        g.kind = "route";
        for rte in routes {
            let before = g.points.len();
            for pt in rte.children().filter(|n| is_elem(n, "rtept")) {
                push_point(&doc, &mut lines, file, pt, &mut g)?;
            }
            if g.points.len() > before {
                g.paths += 1;
                g.segments += 1;
                if g.name.is_none() {
                    g.name = child_text(rte, "name");
                }
            }
        }
    } else {
        g.ignored_route_points = routes.map(|r| r.children().filter(|n| is_elem(n, "rtept")).count()).sum();
    }
    if g.points.is_empty() {
        let wpts = root.children().filter(|n| is_elem(n, "wpt")).count();
        let extra = if wpts > 0 { format!("; it has {wpts} waypoints (<wpt>), which are places, not a path") } else { String::new() };
        return Err(Error::input(file, format!("GPX has no track points (<trk><trkseg><trkpt>) and no route points (<rte><rtept>){extra}")));
    }
    Ok(g)
}

fn push_point(doc: &Document, lines: &mut Lines, file: &str, pt: XmlNode, g: &mut Gpx) -> Result<()> {
    let line = lines.at(pt.range().start);
    if g.points.len() >= MAX_POINTS {
        return Err(Error::line(file, line, format!("more than {MAX_POINTS} points: too many for one route; split the track or thin it out")));
    }
    let tag = pt.tag_name().name();
    let coord = |attr: &str, limit: f64| -> Result<f64> {
        let a = pt.attribute_node(attr).ok_or_else(|| Error::line(file, line, format!("{tag} has no `{attr}` attribute")))?;
        let aline = || line_of(doc, a.range().start);
        let raw = a.value();
        let v: f64 = raw.trim().parse().map_err(|_| Error::line(file, aline(), format!("{tag} {attr} `{raw}` is not a number")))?;
        if !v.is_finite() || v.abs() > limit {
            return Err(Error::line(file, aline(), format!("{tag} {attr} `{raw}` is out of range: it must be from -{limit} to {limit} degrees")));
        }
        Ok(v)
    };
    let lat = coord("lat", 90.0)?;
    let lon = coord("lon", 180.0)?;
    let mut ele = None;
    if let Some(e) = child(pt, "ele") {
        let raw = e.text().unwrap_or("").trim();
        if !raw.is_empty() {
            let v: f64 = raw.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| Error::line(file, line_of(doc, e.range().start), format!("{tag} <ele> `{raw}` is not a number")))?;
            if (PLAUSIBLE_ELE_M.0..=PLAUSIBLE_ELE_M.1).contains(&v) {
                ele = Some(v);
            } else {
                g.implausible_ele += 1;
            }
        }
    }
    let mut time = None;
    if let Some(t) = child(pt, "time") {
        let raw = t.text().unwrap_or("").trim();
        if !raw.is_empty() {
            time = Some(parse_time(raw).ok_or_else(|| {
                Error::line(file, line_of(doc, t.range().start), format!("{tag} <time> `{raw}` is not an ISO 8601 time; expected YYYY-MM-DDTHH:MM:SS[.fff] followed by Z or an offset such as +02:00"))
            })?);
        }
    }
    g.points.push(RawPoint { lat, lon, ele, time, line });
    Ok(())
}
/// A name that is only a date or time ("2026-06-01 10:00", "10:00:00Z").
fn looks_like_a_time(name: &str) -> bool {
    let n = name.trim();
    parse_time(n).is_some() || (n.chars().any(|c| c.is_ascii_digit()) && n.chars().all(|c| c.is_ascii_digit() || " -:./TZ+,".contains(c)))
}


/// Seconds since 1970-01-01T00:00:00Z of `YYYY-MM-DDTHH:MM:SS[.fff](Z|±HH:MM|±HHMM|±HH)?`
/// (no zone means UTC, as GPX prescribes). `None` if malformed or out of range.
pub fn parse_time(s: &str) -> Option<f64> {
    let b = s.as_bytes();
    let num = |from: usize, len: usize| -> Option<i64> {
        let d = b.get(from..from + len)?;
        d.iter().try_fold(0i64, |acc, c| if c.is_ascii_digit() { Some(acc * 10 + (c - b'0') as i64) } else { None })
    };
    let sep = |at: usize, ok: &[u8]| b.get(at).is_some_and(|c| ok.contains(c));
    if !(sep(4, b"-") && sep(7, b"-") && sep(10, b"Tt ") && sep(13, b":") && sep(16, b":")) {
        return None;
    }
    let (y, mo, d, h, mi, sec) = (num(0, 4)?, num(5, 2)?, num(8, 2)?, num(11, 2)?, num(14, 2)?, num(17, 2)?);
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let mdays = [31, if leap { 29 } else { 28 }, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
    if !(1..=12).contains(&mo) || d < 1 || d > mdays[(mo - 1) as usize] || h > 23 || mi > 59 || sec > 60 {
        return None;
    }
    let mut i = 19;
    let mut frac = 0.0;
    if sep(i, b".,") {
        let start = i + 1;
        i = start;
        while b.get(i).is_some_and(|c| c.is_ascii_digit()) {
            i += 1;
        }
        if i == start {
            return None;
        }
        frac = format!("0.{}", &s[start..i]).parse().ok()?;
    }
    let offset_s = match b.get(i) {
        None => 0,
        Some(b'Z' | b'z') if i + 1 == b.len() => 0,
        Some(c @ (b'+' | b'-')) => {
            let sign = if *c == b'-' { -1 } else { 1 };
            let rest = &b[i + 1..];
            let (oh, om) = match rest.len() {
                2 => (num(i + 1, 2)?, 0),
                4 => (num(i + 1, 2)?, num(i + 3, 2)?),
                5 if rest[2] == b':' => (num(i + 1, 2)?, num(i + 4, 2)?),
                _ => return None,
            };
            if oh > 23 || om > 59 {
                return None;
            }
            sign * (oh * 3600 + om * 60)
        }
        _ => return None,
    };
    // Days from civil (H. Hinnant's algorithm), proleptic Gregorian.
    let yy = if mo <= 2 { y - 1 } else { y };
    let era = yy.div_euclid(400);
    let yoe = yy - era * 400;
    let doy = (153 * (if mo > 2 { mo - 3 } else { mo + 9 }) + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some((days * 86_400 + h * 3600 + mi * 60 + sec - offset_s) as f64 + frac)
}

/// `YYYY-MM-DDTHH:MM:SSZ` of seconds since 1970 (whole seconds, UTC): the
/// inverse of [`parse_time`], for messages.
pub fn format_time(t: f64) -> String {
    if !t.is_finite() {
        return show(t);
    }
    let secs = t.floor() as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil from days (H. Hinnant's algorithm), proleptic Gregorian.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem / 60 % 60, rem % 60)
}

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

/// Share of a file's points that may lack `<time>` (dropped with a note);
/// beyond it the file is refused as untimed (or driven at a cruising speed).
pub const MAX_UNTIMED_SHARE: f64 = 0.1;

/// Reads a GPX track's timed points. Points without `<time>` are dropped,
/// as are points whose time does not increase and GPS glitches (faster
/// than [`MAX_SPEED_MPS`] from the last kept point); [`RUN_LIMIT`] drops in
/// a row is an error, as in [`parse`].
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
        Some(time_s.iter().map(|&t| super::interp(&tk, &zk, t)).collect())
    };
    Ok(TimedTrack { file: file.to_string(), time_s, distance_m, elevation_m, notes })
}

/// Great-circle distance, m (haversine on a sphere of [`EARTH_RADIUS_M`]).
pub fn haversine_m(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let (p1, p2) = (lat1.to_radians(), lat2.to_radians());
    let dp = p2 - p1;
    let dl = (lon2 - lon1).to_radians();
    let h = (dp / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
    2.0 * EARTH_RADIUS_M * h.clamp(0.0, 1.0).sqrt().asin()
}

// ---------------------------------------------------------------- building

/// A kept point: where it is along the track and when it was reached/left.
#[derive(Debug, Clone, Copy)]
struct Sample {
    x: f64,
    t_arr: f64,
    t_dep: f64,
    ele: Option<f64>,
    lat: f64,
    lon: f64,
}

impl Sample {
    fn at(p: &RawPoint, x: f64) -> Sample {
        let t = p.time.unwrap_or(0.0);
        Sample { x, t_arr: t, t_dep: t, ele: p.ele, lat: p.lat, lon: p.lon }
    }
}

fn build(file: &str, text: &str, cruise_mps: Option<f64>) -> Result<GpxRoute> {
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
        _ => super::route_name_from_file(file, "gpx"),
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

/// Elevation of every sample, missing ones interpolated over distance (held
/// at the ends), and how many were filled; `None` without any elevation.
fn elevations(s: &[Sample]) -> Option<(Vec<f64>, usize)> {
    let known: Vec<usize> = (0..s.len()).filter(|&i| s[i].ele.is_some()).collect();
    let (&first, &last) = (known.first()?, known.last()?);
    let mut z = vec![0.0; s.len()];
    let mut filled = 0;
    let mut next_known = 0; // index into `known`
    for i in 0..s.len() {
        if let Some(e) = s[i].ele {
            z[i] = e;
            continue;
        }
        filled += 1;
        while known[next_known] < i && next_known + 1 < known.len() {
            next_known += 1;
        }
        z[i] = if i < first {
            s[first].ele.unwrap_or(0.0)
        } else if i > last {
            s[last].ele.unwrap_or(0.0)
        } else {
            let (a, b) = (known[next_known - 1], known[next_known]);
            let (za, zb) = (s[a].ele.unwrap_or(0.0), s[b].ele.unwrap_or(0.0));
            za + (zb - za) * (s[i].x - s[a].x) / (s[b].x - s[a].x)
        };
    }
    Some((z, filled))
}

/// Smoothed elevation at each point: z(x) (linear between points) averaged
/// over a window around the point: ±SMOOTH_HALF_WINDOW_M, widened to reach 2
/// neighbours on each side; near the ends of the track the window slides
/// inwards (same length). The value is that of the least-squares line
/// through z(x) over the window, at the point: a local linear fit, equal to
/// the plain mean where the window is centred, so that a lopsided window
/// neither biases the elevation nor flattens a uniform slope (near the ends,
/// where the window stops sliding, the grade is that line's slope). `x`
/// strictly increases.
fn smooth(x: &[f64], z: &[f64]) -> Vec<f64> {
    let n = x.len();
    let half_pts = SMOOTH_MIN_POINTS / 2;
    let z_at = |j: usize, q: f64| z[j] + (z[j + 1] - z[j]) * ((q - x[j]) / (x[j + 1] - x[j]));
    (0..n)
        .map(|i| {
            let c = x[i];
            let mut a = (c - SMOOTH_HALF_WINDOW_M).min(x[i.saturating_sub(half_pts)]);
            let mut b = (c + SMOOTH_HALF_WINDOW_M).max(x[(i + half_pts).min(n - 1)]);
            // Near an end the window slides inwards, keeping its length.
            if a < x[0] {
                b += x[0] - a;
                a = x[0];
            }
            if b > x[n - 1] {
                a = (a - (b - x[n - 1])).max(x[0]);
                b = x[n - 1];
            }
            // Moments of 1, s and z over [a, b], with s = x − c (exact for linear z).
            let (mut s0, mut s1, mut s2, mut sz, mut ssz) = (0.0, 0.0, 0.0, 0.0, 0.0);
            let mut j = x.partition_point(|&xi| xi <= a).clamp(1, n - 1) - 1;
            while j < n - 1 && x[j] < b {
                let (p, q) = (a.max(x[j]), b.min(x[j + 1]));
                if q > p {
                    let (zp, zq) = (z_at(j, p), z_at(j, q));
                    let (sp, sq) = (p - c, q - c);
                    let l = q - p;
                    s0 += l;
                    s1 += l * (sp + sq) / 2.0;
                    s2 += l * (sp * sp + sp * sq + sq * sq) / 3.0;
                    sz += l * (zp + zq) / 2.0;
                    ssz += l * (2.0 * sp * zp + sp * zq + sq * zp + 2.0 * sq * zq) / 6.0;
                }
                j += 1;
            }
            let det = s0 * s2 - s1 * s1;
            if s0 > 0.0 && det > 1e-12 * s0 * s2 {
                (sz * s2 - s1 * ssz) / det
            } else if s0 > 0.0 {
                sz / s0
            } else {
                z[i]
            }
        })
        .collect()
}

/// Indices of the samples kept by the simplification (see the module doc).
fn simplify(s: &[Sample], zbar: Option<&[f64]>, v: Option<&[f64]>) -> Vec<usize> {
    let n = s.len();
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    for (i, k) in keep.iter_mut().enumerate() {
        let stop = v.is_some_and(|v| v[i] == 0.0) || s[i].t_dep > s[i].t_arr;
        if stop || i % SIMPLIFY_CHUNK == 0 {
            *k = true;
        }
    }
    let anchors: Vec<usize> = (0..n).filter(|&i| keep[i]).collect();
    let x: Vec<f64> = s.iter().map(|p| p.x).collect();
    // Local plane for the shape (m), longitude unwrapped across ±180°.
    let lat0 = s.iter().map(|p| p.lat).sum::<f64>() / n as f64;
    let kx = EARTH_RADIUS_M * lat0.to_radians().cos() * std::f64::consts::PI / 180.0;
    let ky = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
    let mut plane = Vec::with_capacity(n);
    let mut lon_prev = s[0].lon;
    let mut lon_acc = s[0].lon;
    for p in s {
        let mut dl = p.lon - lon_prev;
        if dl > 180.0 {
            dl -= 360.0;
        } else if dl < -180.0 {
            dl += 360.0;
        }
        lon_acc += dl;
        lon_prev = p.lon;
        plane.push((kx * (lon_acc - s[0].lon), ky * (p.lat - lat0)));
    }
    let vertical = |y: &[f64], a: usize, b: usize, k: usize| {
        let f = (x[k] - x[a]) / (x[b] - x[a]);
        (y[k] - (y[a] + f * (y[b] - y[a]))).abs()
    };
    let perpendicular = |a: usize, b: usize, k: usize| {
        let (ax, ay) = plane[a];
        let (bx, by) = plane[b];
        let (px, py) = plane[k];
        let (dx, dy) = (bx - ax, by - ay);
        let len2 = dx * dx + dy * dy;
        if len2 == 0.0 {
            ((px - ax).powi(2) + (py - ay).powi(2)).sqrt()
        } else {
            let t = (((px - ax) * dx + (py - ay) * dy) / len2).clamp(0.0, 1.0);
            ((px - ax - t * dx).powi(2) + (py - ay - t * dy).powi(2)).sqrt()
        }
    };
    for w in anchors.windows(2) {
        let (a, b) = (w[0], w[1]);
        if let Some(z) = zbar {
            douglas_peucker(a, b, SIMPLIFY_ELEVATION_M, &mut keep, &|a, b, k| vertical(z, a, b, k));
        }
        if let Some(v) = v {
            douglas_peucker(a, b, SIMPLIFY_SPEED_MPS, &mut keep, &|a, b, k| vertical(v, a, b, k));
        }
        douglas_peucker(a, b, SIMPLIFY_SHAPE_M, &mut keep, &perpendicular);
    }
    (0..n).filter(|&i| keep[i]).collect()
}

/// Marks in `keep` the points between `lo` and `hi` that deviate more than
/// `tol` (by `dev(a, b, k)`) from the line between kept neighbours. No recursion.
fn douglas_peucker(lo: usize, hi: usize, tol: f64, keep: &mut [bool], dev: &dyn Fn(usize, usize, usize) -> f64) {
    let mut stack = vec![(lo, hi)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (mut worst, mut at) = (0.0, a);
        for k in a + 1..b {
            let d = dev(a, b, k);
            if d > worst {
                worst = d;
                at = k;
            }
        }
        if worst > tol {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_time_is_the_inverse_of_parse_time() {
        for s in ["1970-01-01T00:00:00Z", "2000-02-29T23:59:59Z", "2026-12-15T05:40:01Z", "1969-07-20T20:17:40Z", "2100-03-01T00:00:00Z"] {
            assert_eq!(format_time(parse_time(s).unwrap()), s);
        }
        assert_eq!(format_time(parse_time("2026-06-01T12:00:00+02:00").unwrap()), "2026-06-01T10:00:00Z");
    }

    #[test]
    fn a_timed_track_drops_untimed_and_backward_points_and_ignores_standing_drift() {
        let g = r#"<gpx><trk><trkseg>
<trkpt lat="0" lon="0"><time>2026-06-01T10:00:00Z</time></trkpt>
<trkpt lat="0" lon="0.000001"><time>2026-06-01T10:00:01Z</time></trkpt>
<trkpt lat="0" lon="0.001"></trkpt>
<trkpt lat="0" lon="0.001"><time>2026-06-01T10:00:00Z</time></trkpt>
<trkpt lat="0" lon="0.001"><ele>12</ele><time>2026-06-01T10:00:11Z</time></trkpt>
</trkseg></trk></gpx>"#;
        let t = timed_track("d.gpx", g).unwrap();
        assert_eq!(t.time_s.len(), 3);
        // 0.11 m of drift adds nothing; then 111 m.
        assert_eq!(t.distance_m[1], 0.0);
        assert!((t.distance_m[2] - 111.19).abs() < 0.1, "{}", t.distance_m[2]);
        assert_eq!(t.elevation_m, Some(vec![12.0, 12.0, 12.0]));
        assert!(t.notes.iter().any(|n| n.contains("1 points without <time>")) && t.notes.iter().any(|n| n.contains("1 points dropped")), "{:?}", t.notes);
        assert!(timed_track("one.gpx", r#"<gpx><trk><trkseg><trkpt lat="0" lon="0"><time>2026-06-01T10:00:00Z</time></trkpt></trkseg></trk></gpx>"#).unwrap_err().to_string().contains("1 timed points"));
    }

    /// A GPX 1.1 document around `body` (the inside of <trkseg>).
    fn gpx(body: &str) -> String {
        format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<gpx version=\"1.1\" creator=\"test\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk><name>Test track</name><trkseg>\n{body}</trkseg></trk>\n</gpx>\n"
        )
    }

    /// Points going north along a meridian, `step` m apart, one per second,
    /// with an optional elevation function of the index.
    fn straight(n: usize, step_m: f64, ele: Option<&dyn Fn(usize) -> f64>, t0: &str) -> String {
        let base = parse_time(t0).unwrap();
        let dlat = step_m / (EARTH_RADIUS_M * std::f64::consts::PI / 180.0);
        let mut s = String::new();
        for i in 0..n {
            let t = base + i as f64;
            s.push_str(&format!("<trkpt lat=\"{:.8}\" lon=\"8.5\">", 47.0 + dlat * i as f64));
            if let Some(e) = ele {
                s.push_str(&format!("<ele>{:.2}</ele>", e(i)));
            }
            s.push_str(&format!("<time>{}</time></trkpt>\n", iso(t)));
        }
        s
    }

    fn iso(t: f64) -> String {
        format_time(t.round())
    }

    #[test]
    fn times_parse_with_zones_and_fractions() {
        assert_eq!(parse_time("1970-01-01T00:00:00Z"), Some(0.0));
        assert_eq!(parse_time("2000-03-01T00:00:00Z"), Some(951_868_800.0));
        assert_eq!(parse_time("2024-02-29T12:34:56Z"), Some(1_709_210_096.0));
        assert_eq!(parse_time("2024-02-29T14:34:56+02:00"), Some(1_709_210_096.0));
        assert_eq!(parse_time("2024-02-29T07:04:56-0530"), Some(1_709_210_096.0));
        assert_eq!(parse_time("2024-02-29T12:34:56"), Some(1_709_210_096.0));
        assert!((parse_time("2024-02-29T12:34:56.250Z").unwrap() - 1_709_210_096.25).abs() < 1e-6);
        for bad in ["2023-02-29T00:00:00Z", "2024-13-01T00:00:00Z", "2024-01-01 00:00Z", "2024-01-01T24:00:00Z", "2024-01-01T00:00:00.Z", "2024-01-01T00:00:00Q", "yesterday", ""] {
            assert_eq!(parse_time(bad), None, "{bad}");
        }
        assert_eq!(iso(1_709_210_096.0), "2024-02-29T12:34:56Z");
    }

    #[test]
    fn haversine_matches_a_known_distance() {
        // One degree of latitude on the mean sphere.
        let d = haversine_m(0.0, 0.0, 1.0, 0.0);
        assert!((d - EARTH_RADIUS_M * std::f64::consts::PI / 180.0).abs() < 1e-6, "{d}");
        assert!(haversine_m(10.0, 179.9999, 10.0, -179.9999) < 25.0);
    }

    #[test]
    fn track_with_elevation_has_grade_and_exact_time() {
        // 121 points, 10 m apart at 1 Hz: a 10 m/s drive over 1200 m up a 5 % ramp.
        let ele = |i: usize| 100.0 + 0.5 * i as f64;
        let text = gpx(&straight(121, 10.0, Some(&ele), "2024-05-01T10:00:00Z"));
        let g = parse("ramp.gpx", &text).unwrap();
        let r = &g.route;
        assert_eq!(r.name, "Test track");
        assert_eq!(g.outline.len(), r.nodes.len());
        assert!((r.total_distance_m() - 1200.0).abs() < 0.5, "{}", r.total_distance_m());
        assert!((r.total_time_s() - 120.0).abs() < 1e-6, "{}", r.total_time_s());
        // Starts and ends moving at 10 m/s (faster than START_STOP_MPS).
        assert!((r.nodes[0].speed_mps - 10.0).abs() < 0.05);
        // A uniform ramp keeps its grade through the smoothing, ends included.
        for n in &r.nodes[..r.nodes.len() - 1] {
            assert!((n.grade_pct - 5.0).abs() < 0.05, "{n:?}");
        }
        assert!(g.notes.iter().any(|n| n.contains("read 121 points")), "{:?}", g.notes);
    }

    #[test]
    fn track_without_elevation_is_flat_with_a_note() {
        let g = parse("flat.gpx", &gpx(&straight(20, 8.0, None, "2024-05-01T10:00:00Z"))).unwrap();
        assert!(g.route.nodes.iter().all(|n| n.grade_pct == 0.0));
        assert!(g.notes.iter().any(|n| n.contains("no <ele>")), "{:?}", g.notes);
    }

    #[test]
    fn a_stop_becomes_idle_time_at_a_node_of_speed_zero() {
        // Drive 30 points north, stand 20 s (with sub-metre jitter), drive on.
        let t0 = parse_time("2024-05-01T10:00:00Z").unwrap();
        let dlat = 10.0 / (EARTH_RADIUS_M * std::f64::consts::PI / 180.0);
        let mut body = String::new();
        let mut t = t0;
        let mut lat = 47.0;
        let mut push = |lat: f64, t: f64| body.push_str(&format!("<trkpt lat=\"{lat:.8}\" lon=\"8.5\"><ele>400</ele><time>{}</time></trkpt>\n", iso(t)));
        for _ in 0..30 {
            push(lat, t);
            lat += dlat;
            t += 1.0;
        }
        let stop_lat = lat;
        for k in 0..21 {
            push(stop_lat + (k % 3) as f64 * 2e-6, t); // ±0.2 m
            t += 1.0;
        }
        lat = stop_lat;
        for _ in 0..30 {
            lat += dlat;
            push(lat, t);
            t += 1.0;
        }
        let g = parse("stop.gpx", &gpx(&body)).unwrap();
        let r = &g.route;
        let stops: Vec<&Node> = r.nodes.iter().filter(|n| n.idle_s > 0.0).collect();
        assert_eq!(stops.len(), 1, "{:?}", r.nodes);
        assert_eq!(stops[0].speed_mps, 0.0);
        assert!((stops[0].idle_s - 20.0).abs() < 1e-9, "{}", stops[0].idle_s);
        let track_s = t - 1.0 - t0;
        assert!((r.total_time_s() - track_s).abs() < 1e-6, "{} vs {track_s}", r.total_time_s());
        assert!(g.notes.iter().any(|n| n.contains("into 1 stop")), "{:?}", g.notes);
    }

    #[test]
    fn timezone_offsets_are_honoured() {
        // The same instants, half in +02:00 and half in Z: no time jump.
        let mut body = straight(10, 10.0, None, "2024-05-01T10:00:00Z");
        body = body.replacen("2024-05-01T10:00:00Z", "2024-05-01T12:00:00+02:00", 1);
        body = body.replacen("2024-05-01T10:00:01Z", "2024-05-01T05:00:01-05:00", 1);
        let g = parse("tz.gpx", &gpx(&body)).unwrap();
        assert!((g.route.total_time_s() - 9.0).abs() < 1e-9, "{}", g.route.total_time_s());
    }

    #[test]
    fn glitches_and_duplicates_are_dropped_and_noted() {
        let mut body = straight(30, 10.0, None, "2024-05-01T10:00:00Z");
        // A point 5 km off at line 11 (the 10th point) and a duplicate of the 20th.
        let lines: Vec<String> = body.lines().map(String::from).collect();
        let mut out = Vec::new();
        for (i, l) in lines.iter().enumerate() {
            if i == 9 {
                out.push(l.replace("lat=\"47.", "lat=\"48."));
            } else {
                out.push(l.clone());
            }
            if i == 19 {
                out.push(l.clone());
            }
        }
        body = out.join("\n") + "\n";
        let g = parse("glitch.gpx", &gpx(&body)).unwrap();
        assert!(g.notes.iter().any(|n| n.contains("1 point as GPS glitches") && n.contains("line 13")), "{:?}", g.notes);
        assert!(g.notes.iter().any(|n| n.contains("1 duplicate point")), "{:?}", g.notes);
        assert!((g.route.total_distance_m() - 290.0).abs() < 0.5, "{}", g.route.total_distance_m());
        assert!((g.route.total_time_s() - 29.0).abs() < 1e-6);
    }

    #[test]
    fn a_bad_first_point_is_dropped() {
        let body = straight(10, 10.0, None, "2024-05-01T10:00:00Z").replacen("lat=\"47.", "lat=\"12.", 1);
        let g = parse("first.gpx", &gpx(&body)).unwrap();
        assert!((g.route.total_distance_m() - 80.0).abs() < 0.5, "{}", g.route.total_distance_m());
    }

    #[test]
    fn a_jumping_track_is_an_error() {
        let mut body = straight(15, 10.0, None, "2024-05-01T10:00:00Z");
        body.push_str(&straight(15, 10.0, None, "2024-05-01T10:00:20Z").replace("lon=\"8.5\"", "lon=\"9.5\""));
        let e = parse("jump.gpx", &gpx(&body)).unwrap_err().to_string();
        assert!(e.starts_with("jump.gpx: line ") && e.contains("jumps"), "{e}");
    }

    #[test]
    fn bad_values_name_the_line() {
        let body = "<trkpt lat=\"47.0\" lon=\"8.5\"><time>2024-05-01T10:00:00Z</time></trkpt>\n<trkpt\n lat=\"abc\" lon=\"8.5\"><time>2024-05-01T10:00:01Z</time></trkpt>\n";
        let e = parse("track.gpx", &gpx(body)).unwrap_err().to_string();
        assert_eq!(e, "track.gpx: line 6: trkpt lat `abc` is not a number");
        let e = parse("t.gpx", &gpx("<trkpt lat=\"47\" lon=\"8\"><time>noon</time></trkpt>")).unwrap_err().to_string();
        assert!(e.starts_with("t.gpx: line 4: trkpt <time> `noon` is not an ISO 8601 time"), "{e}");
        let e = parse("t.gpx", &gpx("<trkpt lat=\"47\" lon=\"8\"><ele>high</ele></trkpt>")).unwrap_err().to_string();
        assert!(e.contains("line 4") && e.contains("<ele> `high`"), "{e}");
        let e = parse("t.gpx", &gpx("<trkpt lat=\"91\" lon=\"8\"/>")).unwrap_err().to_string();
        assert!(e.contains("out of range"), "{e}");
        let e = parse("t.gpx", &gpx("<trkpt lon=\"8\"/>")).unwrap_err().to_string();
        assert!(e.contains("no `lat` attribute"), "{e}");
    }

    #[test]
    fn empty_and_non_gpx_inputs_are_clear_errors() {
        let e = parse("e.gpx", &gpx("")).unwrap_err().to_string();
        assert!(e.starts_with("e.gpx: GPX has no track points"), "{e}");
        let e = parse("w.gpx", "<gpx><wpt lat=\"1\" lon=\"2\"/></gpx>").unwrap_err().to_string();
        assert!(e.contains("1 waypoints"), "{e}");
        for text in ["", "hello, world", "distance_m,speed_mps\n0,0\n", "<gpx><trk>", "\0\0\0"] {
            let e = parse("x.gpx", text).unwrap_err().to_string();
            assert!(e.contains("not a GPX file"), "{text:?}: {e}");
        }
        let e = parse("k.kml", "<kml><Document/></kml>").unwrap_err().to_string();
        assert!(e.contains("root element is <kml>"), "{e}");
        let bomb = "<?xml version=\"1.0\"?><!DOCTYPE gpx [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;\">]><gpx><trk><name>&b;</name></trk></gpx>";
        let e = parse("bomb.gpx", bomb).unwrap_err().to_string();
        assert!(e.contains("DTD"), "{e}");
    }

    #[test]
    fn missing_time_is_an_error_unless_a_speed_is_given() {
        let body = "<trkpt lat=\"47.0\" lon=\"8.5\"><ele>400</ele></trkpt><trkpt lat=\"47.001\" lon=\"8.5\"><ele>410</ele></trkpt><trkpt lat=\"47.002\" lon=\"8.5\"><ele>410</ele></trkpt>";
        let e = parse("nt.gpx", &gpx(body)).unwrap_err().to_string();
        assert!(e.starts_with("nt.gpx: GPX has no <time> on its points: speed cannot be derived"), "{e}");
        let g = parse_with_speed("nt.gpx", &gpx(body), 10.0).unwrap();
        let r = &g.route;
        assert_eq!(r.nodes.first().unwrap().speed_mps, 0.0);
        assert_eq!(r.nodes.last().unwrap().speed_mps, 0.0);
        assert!(r.nodes[1..r.nodes.len() - 1].iter().all(|n| n.speed_mps == 10.0));
        assert!((r.total_distance_m() - 222.4).abs() < 0.5, "{}", r.total_distance_m());
        // Two points only: a halfway node at the cruising speed.
        let two = "<trkpt lat=\"47.0\" lon=\"8.5\"/><trkpt lat=\"47.01\" lon=\"8.5\"/>";
        let g = parse_with_speed("two.gpx", &gpx(two), 15.0).unwrap();
        assert_eq!(g.route.nodes.len(), 3);
        assert_eq!(g.route.nodes[1].speed_mps, 15.0);
        assert_eq!(g.outline.len(), 3);
        assert!(parse_with_speed("two.gpx", &gpx(two), 0.0).is_err());
    }

    /// A 296-point track with 5 timed points was a 53 m route, ranked first.
    #[test]
    fn a_track_mostly_without_times_is_refused_not_shortened() {
        let mut body = String::new();
        for i in 0..40 {
            let time = if i < 3 { format!("<time>2026-06-01T10:00:0{i}Z</time>") } else { String::new() };
            body.push_str(&format!("<trkpt lat=\"{}\" lon=\"8.5\">{time}</trkpt>\n", 47.0 + 0.0001 * i as f64));
        }
        let e = parse("few.gpx", &gpx(&body)).unwrap_err().to_string();
        assert!(e.starts_with("few.gpx: line 7: ") && e.contains("37 of the 40 points have no <time>"), "{e}");
        let g = parse_with_speed("few.gpx", &gpx(&body), 10.0).unwrap();
        assert!((g.route.total_distance_m() - 433.7).abs() < 1.0, "{}", g.route.total_distance_m());
        assert!(g.notes.iter().any(|n| n.contains("37 of the 40 points have no <time>")), "{:?}", g.notes);
        // One untimed point in 40 is a glitch: dropped with a note.
        let body: String = (0..40).map(|i| {
            let time = if i == 5 { String::new() } else { format!("<time>2026-06-01T10:{:02}:{:02}Z</time>", i / 60, i % 60) };
            format!("<trkpt lat=\"{}\" lon=\"8.5\">{time}</trkpt>\n", 47.0 + 0.0001 * i as f64)
        }).collect();
        let g = parse("glitch.gpx", &gpx(&body)).unwrap();
        assert!(g.notes.iter().any(|n| n.contains("dropped 1 point without <time>")), "{:?}", g.notes);
    }

    #[test]
    fn a_track_named_by_its_start_time_is_named_after_its_file() {
        for (name, want) in [("2026-06-01 10:00", "morning ride"), ("2026-06-01T10:00:00Z", "morning ride"), ("Commute 3", "Commute 3")] {
            let body = straight(20, 10.0, None, "2026-06-01T10:00:00Z");
            let text = gpx(&body).replace("<name>Test track</name>", &format!("<name>{name}</name>"));
            assert_eq!(parse("rides/morning ride.gpx", &text).unwrap().route.name, want, "{name}");
        }
    }

    #[test]
    fn gpx_1_0_route_points_and_file_stem_name() {
        let text = "<?xml version=\"1.0\"?>\n<gpx version=\"1.0\" xmlns=\"http://www.topografix.com/GPX/1/0\"><rte>\
            <rtept lat=\"47.0\" lon=\"8.5\"><time>2024-05-01T10:00:00Z</time></rtept>\
            <rtept lat=\"47.001\" lon=\"8.5\"><time>2024-05-01T10:00:10Z</time></rtept>\
            <rtept lat=\"47.002\" lon=\"8.5\"><time>2024-05-01T10:00:20Z</time></rtept></rte></gpx>";
        let g = parse("dir/My Ride.GPX", text).unwrap();
        assert_eq!(g.route.name, "My Ride");
        assert!((g.route.total_time_s() - 20.0).abs() < 1e-9);
        assert!(g.notes[0].contains("1 route"), "{:?}", g.notes);
    }

    #[test]
    fn prefixed_namespace_bom_segments_and_a_stop_at_the_start() {
        // Two segments with a 60 s pause in between at the same place, the
        // first starting with 5 s standing; a BOM and a namespace prefix.
        let seg = |t0: &str, lat0: f64| {
            let base = parse_time(t0).unwrap();
            let mut s = String::from("<g:trkseg>\n");
            for i in 0..20 {
                let moved = (i as f64 - 5.0).max(0.0) * 9e-5; // 10 m per second after 5 s
                s.push_str(&format!("<g:trkpt lat=\"{:.7}\" lon=\"8.5\"><g:time>{}</g:time></g:trkpt>\n", lat0 + moved, iso(base + i as f64)));
            }
            s + "</g:trkseg>\n"
        };
        let text = format!(
            "\u{feff}<?xml version=\"1.0\"?>\n<g:gpx xmlns:g=\"http://www.topografix.com/GPX/1/1\"><g:trk>\n{}{}</g:trk></g:gpx>",
            seg("2024-05-01T10:00:00Z", 47.0),
            seg("2024-05-01T10:01:19Z", 47.0 + 14.0 * 9e-5)
        );
        let g = parse("ns.gpx", &text).unwrap();
        let r = &g.route;
        assert_eq!(r.name, "ns");
        assert_eq!(r.nodes[0].speed_mps, 0.0);
        assert!((r.nodes[0].idle_s - 5.0).abs() < 1e-9, "{:?}", &r.nodes[..3]);
        let pause: Vec<&Node> = r.nodes.iter().filter(|n| n.idle_s > 50.0).collect();
        assert_eq!(pause.len(), 1, "{:?}", r.nodes);
        assert!((pause[0].idle_s - 65.0).abs() < 1e-9, "{}", pause[0].idle_s);
        assert!((r.total_time_s() - 98.0).abs() < 1e-6, "{}", r.total_time_s());
        assert!(g.notes[0].contains("2 segments"), "{:?}", g.notes);
    }

    #[test]
    fn long_tracks_are_simplified_and_keep_length_and_time() {
        // 30 000 points at 1 Hz, 15 m apart, gentle hills.
        let ele = |i: usize| 300.0 + 30.0 * (i as f64 / 400.0).sin();
        let text = gpx(&straight(30_000, 15.0, Some(&ele), "2024-05-01T10:00:00Z"));
        let g = parse("long.gpx", &text).unwrap();
        let r = &g.route;
        assert!(r.nodes.len() < 10_000, "{}", r.nodes.len());
        assert!((r.total_distance_m() - 15.0 * 29_999.0).abs() < 5.0, "{}", r.total_distance_m());
        assert!((r.total_time_s() - 29_999.0).abs() < 1e-3, "{}", r.total_time_s());
        assert!(g.notes.iter().any(|n| n.starts_with("simplified 30000 points to ")), "{:?}", g.notes);
        // The climb survives: Σ grade·dx within the tolerance of the smoothed profile.
        let climb: f64 = r.nodes.windows(2).map(|w| w[0].grade_pct / 100.0 * (w[1].distance_m - w[0].distance_m)).filter(|c| *c > 0.0).sum();
        assert!(climb > 30.0 * 2.0 * 8.0, "{climb}");
    }

    #[test]
    fn too_many_points_is_an_error() {
        let mut body = String::with_capacity(26 * (MAX_POINTS + 1));
        for _ in 0..=MAX_POINTS {
            body.push_str("<trkpt lat=\"1\" lon=\"2\"/>\n");
        }
        let e = parse("big.gpx", &gpx(&body)).unwrap_err().to_string();
        assert!(e.contains("more than 200000 points"), "{e}");
    }

    #[test]
    fn hill_loop_fixture() {
        let text = include_str!("../../../tests/fixtures/hill_loop.gpx");
        let g = parse("tests/fixtures/hill_loop.gpx", text).unwrap();
        let r = &g.route;
        assert_eq!(r.name, "Hill loop");
        assert_eq!(g.outline.len(), r.nodes.len());
        // ~3 km loop, back where it started.
        assert!((r.total_distance_m() - 3000.0).abs() < 100.0, "{}", r.total_distance_m());
        let (a, b) = (g.outline[0], g.outline[g.outline.len() - 1]);
        assert!(haversine_m(a[0], a[1], b[0], b[1]) < 20.0);
        // The time of the track, and one stop of about 20 s.
        let first = parse_time("2024-05-01T09:00:00Z").unwrap();
        let times: Vec<f64> = text.match_indices("<time>").map(|(i, _)| parse_time(&text[i + 6..i + 26]).unwrap()).collect();
        let track_s = times.last().unwrap() - first;
        assert!((r.total_time_s() - track_s).abs() < 1e-6, "{} vs {track_s}", r.total_time_s());
        let stops: Vec<&Node> = r.nodes.iter().filter(|n| n.idle_s > 0.0).collect();
        let idle: f64 = stops.iter().map(|n| n.idle_s).sum();
        assert!((idle - 20.0).abs() <= 3.0, "{idle} s idle at {stops:?}");
        assert_eq!(r.nodes[0].speed_mps, 0.0);
        assert_eq!(r.nodes.last().unwrap().speed_mps, 0.0);
        // The elevation profile the fixture was made from (plus correlated
        // noise of 1.5 m): 420 m, a 2 m undulation once round the loop, and
        // a 40 m hill between 500 m and 1700 m.
        let truth = |s: f64| {
            let hill = if (500.0..=1700.0).contains(&s) { 40.0 * (std::f64::consts::PI * (s - 500.0) / 1200.0).sin().powi(2) } else { 0.0 };
            420.0 + 2.0 * (2.0 * std::f64::consts::PI * s / 3000.0).sin() + hill
        };
        let mut z = vec![0.0];
        for w in r.nodes.windows(2) {
            z.push(z[z.len() - 1] + w[0].grade_pct / 100.0 * (w[1].distance_m - w[0].distance_m));
        }
        let offset = r.nodes.iter().zip(&z).map(|(n, z)| truth(n.distance_m) - z).sum::<f64>() / z.len() as f64;
        let rms = (r.nodes.iter().zip(&z).map(|(n, z)| (truth(n.distance_m) - z - offset).powi(2)).sum::<f64>() / z.len() as f64).sqrt();
        assert!(rms < 2.0, "elevation rms error {rms} m");
        let at = |x: f64| z[r.nodes.iter().position(|n| n.distance_m >= x).unwrap()];
        let hill = at(1100.0) - at(500.0);
        assert!((hill - (truth(1100.0) - truth(500.0))).abs() < 4.0, "hill {hill} m");
        assert!(z[z.len() - 1].abs() < 3.0, "net climb {} m on a loop", z[z.len() - 1]);
        assert!(r.nodes.iter().all(|n| n.grade_pct.abs() < 15.0));
        assert!(r.nodes.iter().all(|n| n.speed_mps < 20.0));
    }
}

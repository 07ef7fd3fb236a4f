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

mod build;
mod elevation;
mod read;
mod simplify;
mod time;
mod timed;
#[cfg(test)]
mod tests;

use crate::error::{show, Error, Result};
use crate::route::{Route, MAX_SPEED_MPS};

pub use time::{format_time, parse_time};
pub use timed::{timed_track, TimedTrack};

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

/// Share of a file's points that may lack `<time>` (dropped with a note);
/// beyond it the file is refused as untimed (or driven at a cruising speed).
pub const MAX_UNTIMED_SHARE: f64 = 0.1;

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
    build::build(file, text, None)
}

/// Like [`parse`], but a track without times is driven at `speed_mps`
/// (stopped at the first and last node). A track with times uses its times.
pub fn parse_with_speed(file: &str, text: &str, speed_mps: f64) -> Result<GpxRoute> {
    if !(speed_mps.is_finite() && speed_mps > 0.0 && speed_mps <= MAX_SPEED_MPS) {
        return Err(Error::input(file, format!("cruising speed must be above 0 and at most {MAX_SPEED_MPS} m/s, got {}", show(speed_mps))));
    }
    build::build(file, text, Some(speed_mps))
}

/// Great-circle distance, m (haversine on a sphere of [`EARTH_RADIUS_M`]).
pub fn haversine_m(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let (p1, p2) = (lat1.to_radians(), lat2.to_radians());
    let dp = p2 - p1;
    let dl = (lon2 - lon1).to_radians();
    let h = (dp / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
    2.0 * EARTH_RADIUS_M * h.clamp(0.0, 1.0).sqrt().asin()
}

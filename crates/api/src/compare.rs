//! The route comparison calls: presets, uploaded routes (CSV, GPX, route
//! JSON, a logged drive), `evaluate` (every route simulated and ranked,
//! with balances and plot series) and re-ranking without re-simulating.

use serde::{Deserialize, Serialize};

use crate::balance::BalanceRow;
use crate::error::{Error, Result};
use crate::io::route_csv;
use crate::presets;
use crate::profile::Profile;
use crate::rank::{rank, Objective, Ranked};
use crate::route::Route;
use crate::sim::{simulate, SimOptions, Summary, Warning};
use crate::vehicle::{Vehicle, VehicleSpec};

/// Most routes one evaluation accepts.
pub const MAX_ROUTES: usize = 50;

#[derive(Debug, Clone, Serialize)]
pub struct PresetInfo {
    pub id: String,
    pub name: String,
    pub powertrain: crate::vehicle::PowertrainKind,
    pub variants: Vec<String>,
    pub spec: VehicleSpec,
}

pub fn preset_list() -> Result<Vec<PresetInfo>> {
    presets::all()?.into_iter().map(Ok).map(|s| s.map(preset_info_of)).collect()
}

fn preset_info_of(spec: VehicleSpec) -> PresetInfo {
    PresetInfo {
        id: spec.id.clone(),
        name: spec.name.clone(),
        powertrain: spec.powertrain,
        variants: spec.variants.as_ref().map(|v| v.keys().cloned().collect()).unwrap_or_default(),
        spec,
    }
}

/// One preset file (as the page fetches it from `presets/`), checked.
pub fn preset_info(file: &str, text: &str) -> Result<PresetInfo> {
    let spec = crate::vehicle::parse_spec(file, text)?;
    Vehicle::from_spec(&spec).map_err(|e| Error::input(file, e.to_string()))?;
    Ok(preset_info_of(spec))
}

/// A parsed route as the page keeps it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RouteOut {
    #[serde(flatten)]
    pub route: Route,
    /// lat/lon of a GPX track, for drawing its outline.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub outline: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    pub distance_m: f64,
    pub time_s: f64,
}

fn route_out(route: Route, outline: Vec<[f64; 2]>, notes: Vec<String>) -> RouteOut {
    let (distance_m, time_s) = (route.total_distance_m(), route.total_time_s());
    RouteOut { route, outline, notes, distance_m, time_s }
}

/// Parses an uploaded route file: CSV (node or time form), GPX or the
/// project's route JSON, by extension and then by content.
pub fn parse_route_file(file: &str, text: &str) -> Result<RouteOut> {
    if looks_like_gpx(file, text) {
        let g = crate::io::gpx::parse(file, text)?;
        return Ok(route_out(g.route, g.outline, g.notes));
    }
    parse_route_text(file, text)
}

/// A logged drive (a measured-trip CSV: time, speed, optional elevation or
/// grade, any other columns) as a route to compare: driven at 1 Hz as the
/// diagnosis drives it (`diagnosis::trip::driven_route`); its energy
/// channels, if any, are not used here.
pub fn parse_log_route(file: &str, bytes: &[u8]) -> Result<RouteOut> {
    let trip = crate::io::measured::parse_trace_bytes(file, bytes)?;
    let route = crate::diagnosis::trip::driven_route(&trip)?;
    let mut notes = vec![format!(
        "read as a trip log: its speed{} per second, as the diagnosis drives it; the log's energy channels are not used here (diagnose it to compare them)",
        if trip.elevation_m.is_some() { " and the grade from its elevation (over 150 m)" } else if trip.grade_pct.is_some() { " and grade" } else { ", on the flat (no elevation or grade column)" }
    )];
    if let Some(t) = trip.mean_ambient_c() {
        notes.push(format!("the log's mean ambient temperature, {t:.1} °C, is not part of a route: set the vehicle's ambient temperature (`glider.ambient_c`; the page's Ambient temperature) to drive at that day's road load"));
    }
    // How the trace was read; what the parser said about energy channels
    // (a current's sign, a second fuel column) does not concern a route.
    let about_energy = |n: &str| ["battery", "fuel", "torque", "engine speed", "current", "voltage"].iter().any(|w| n.contains(w));
    notes.extend(trip.notes.iter().filter(|n| !about_energy(n)).cloned());
    notes.extend(trip.facts.iter().cloned());
    Ok(route_out(route, Vec::new(), notes))
}

/// A route file as bytes (what the CLI reads): [`parse_route_file`] for a
/// UTF-8 route file; a file that is not one but reads as a logged drive
/// (other columns, `;` separators, Latin-1) as [`parse_log_route`]. When
/// neither reads it, the route parser's error stands (the log parser's for
/// a file that is not UTF-8).
pub fn parse_route_bytes(file: &str, bytes: &[u8]) -> Result<RouteOut> {
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(_) => return parse_log_route(file, bytes),
    };
    let route_err = match parse_route_file(file, text) {
        Ok(r) => return Ok(r),
        Err(e) if looks_like_gpx(file, text) => return Err(e),
        Err(e) => e,
    };
    match parse_log_route(file, bytes) {
        Ok(r) => Ok(r),
        // The log parser read the header as a log's and stopped further down
        // (a bad cell): its error is the one about this file.
        Err(log_err @ Error::Line { line: log_line, .. }) if matches!(route_err, Error::Line { line, .. } if line < log_line) => Err(log_err),
        Err(_) => Err(route_err),
    }
}

/// Whether a route file is GPX (by name, or by an XML start).
pub fn looks_like_gpx(file: &str, text: &str) -> bool {
    let head = text.trim_start_matches('\u{feff}').trim_start();
    file.to_ascii_lowercase().ends_with(".gpx") || head.starts_with("<?xml") || head.starts_with("<gpx")
}

/// A route CSV or route JSON file (every format but GPX).
pub fn parse_route_text(file: &str, text: &str) -> Result<RouteOut> {
    let head = text.trim_start_matches('\u{feff}').trim_start();
    if file.to_ascii_lowercase().ends_with(".json") || head.starts_with('{') {
        return Ok(route_out(crate::io::route_json::parse(file, text)?, Vec::new(), Vec::new()));
    }
    Ok(route_out(route_csv::parse(file, text)?, Vec::new(), Vec::new()))
}

pub fn route_from_profile(p: &Profile) -> Result<RouteOut> {
    Ok(route_out(p.to_route()?, Vec::new(), Vec::new()))
}

/// What the page asks for.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateRequest {
    pub vehicle: VehicleSpec,
    pub routes: Vec<Route>,
    #[serde(default)]
    pub soc_initial_pct: Option<f64>,
    #[serde(default)]
    pub charge_balance: bool,
    pub weight: f64,
    #[serde(default)]
    pub objective: Objective,
    /// Most points per series (decimated beyond); default 2000.
    #[serde(default)]
    pub max_series_points: Option<usize>,
}

/// Per-node series for plots (column arrays: the chart draws, never computes).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Series {
    pub distance_m: Vec<f64>,
    pub time_s: Vec<f64>,
    pub speed_mps: Vec<f64>,
    pub elevation_m: Vec<f64>,
    pub tractive_kw: Vec<f64>,
    pub battery_kw: Vec<f64>,
    pub fuel_kw: Vec<f64>,
    pub soc_pct: Vec<f64>,
    pub gear: Vec<u8>,
    /// PHEV mode: 0 CD, 1 Engine Loading, 2 Engine Efficiency; -1 none.
    pub mode: Vec<i8>,
    pub engine_rpm: Vec<f64>,
}

impl Series {
    /// The channels in the order `pack` writes them.
    pub const CHANNELS: [&'static str; 11] =
        ["distance_m", "time_s", "speed_mps", "elevation_m", "tractive_kw", "battery_kw", "fuel_kw", "soc_pct", "gear", "mode", "engine_rpm"];

    pub fn len(&self) -> usize {
        self.distance_m.len()
    }

    pub fn is_empty(&self) -> bool {
        self.distance_m.is_empty()
    }

    /// Appends the channels one after the other (`CHANNELS` order, `len()`
    /// values each) and empties them: the page's series cross the wasm
    /// boundary as one `Float64Array`, not as JS arrays built value by value.
    pub fn pack_into(&mut self, out: &mut Vec<f64>) {
        out.reserve(Self::CHANNELS.len() * self.len());
        for c in [&mut self.distance_m, &mut self.time_s, &mut self.speed_mps, &mut self.elevation_m, &mut self.tractive_kw, &mut self.battery_kw, &mut self.fuel_kw, &mut self.soc_pct] {
            out.append(c);
        }
        out.extend(self.gear.drain(..).map(f64::from));
        out.extend(self.mode.drain(..).map(f64::from));
        out.append(&mut self.engine_rpm);
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct RouteResult {
    pub summary: Summary,
    pub balance: Vec<BalanceRow>,
    pub warnings: Vec<Warning>,
    pub series: Series,
}

#[derive(Debug, Clone, Serialize)]
pub struct EvaluateResponse {
    pub vehicle: String,
    pub results: Vec<RouteResult>,
    pub ranking: Vec<Ranked>,
}

pub fn evaluate(req: &EvaluateRequest) -> Result<EvaluateResponse> {
    if req.routes.is_empty() {
        return Err(Error::field("evaluate", "routes", "add at least one route"));
    }
    if req.routes.len() > MAX_ROUTES {
        return Err(Error::field("evaluate", "routes", format!("{} routes; at most {MAX_ROUTES}", req.routes.len())));
    }
    let v = Vehicle::from_spec(&req.vehicle)?;
    let opts = SimOptions { soc_initial_pct: req.soc_initial_pct, charge_balance: req.charge_balance, record_trace: true };
    let max_points = req.max_series_points.unwrap_or(2000).clamp(10, 1_000_000);
    let mut results = Vec::with_capacity(req.routes.len());
    for r in &req.routes {
        r.validate(&format!("route `{}`", r.name), None)?;
        let res = simulate(&v, r, &opts)?;
        let series = series(&res.trace, r.nodes.first().map_or(0.0, |n| n.distance_m), max_points);
        results.push(RouteResult { summary: res.summary, balance: res.balance, warnings: res.warnings, series });
    }
    let summaries: Vec<Summary> = results.iter().map(|r| r.summary.clone()).collect();
    let ranking = rank(&summaries, req.weight, req.objective)?;
    Ok(EvaluateResponse { vehicle: v.id, results, ranking })
}

/// The steps a plot keeps: all of them up to `max_points`; beyond, the
/// trace is cut into buckets of equal step count and each keeps its steps of
/// least and of most tractive power (in time order), plus the very last
/// step. A stride would drop a short peak, a hill crest or a hard
/// acceleration on a long route, which is what a user looks for in the plot;
/// the powers (battery, fuel) follow the tractive power, and the speed is
/// smooth enough either way.
fn kept_steps(trace: &[crate::sim::Step], max_points: usize) -> Vec<usize> {
    let n = trace.len();
    if n <= max_points {
        return (0..n).collect();
    }
    let buckets = ((max_points.saturating_sub(1)) / 2).max(1);
    let size = n.div_ceil(buckets);
    let mut keep = Vec::with_capacity(2 * buckets + 1);
    for start in (0..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if trace[i].tractive_w < trace[lo].tractive_w {
                lo = i;
            }
            if trace[i].tractive_w > trace[hi].tractive_w {
                hi = i;
            }
        }
        keep.push(lo.min(hi));
        if hi != lo {
            keep.push(lo.max(hi));
        }
    }
    if keep.last() != Some(&(n - 1)) {
        keep.push(n - 1);
    }
    keep
}

fn series(trace: &[crate::sim::Step], _origin: f64, max_points: usize) -> Series {
    let keep = kept_steps(trace, max_points);
    let n = keep.len();
    let mut s = Series {
        distance_m: Vec::with_capacity(n),
        time_s: Vec::with_capacity(n),
        speed_mps: Vec::with_capacity(n),
        elevation_m: Vec::with_capacity(n),
        tractive_kw: Vec::with_capacity(n),
        battery_kw: Vec::with_capacity(n),
        fuel_kw: Vec::with_capacity(n),
        soc_pct: Vec::with_capacity(n),
        gear: Vec::with_capacity(n),
        mode: Vec::with_capacity(n),
        engine_rpm: Vec::with_capacity(n),
    };
    let mut elevation = 0.0;
    let mut prev_x = 0.0;
    let push = |s: &mut Series, st: &crate::sim::Step, elevation: f64| {
        s.distance_m.push(st.distance_m);
        s.time_s.push(st.time_s);
        s.speed_mps.push(st.speed_end_mps);
        s.elevation_m.push(elevation);
        s.tractive_kw.push(st.tractive_w / 1000.0);
        s.battery_kw.push(st.battery_terminal_w / 1000.0);
        s.fuel_kw.push(st.fuel_w / 1000.0);
        s.soc_pct.push(st.soc_pct);
        s.gear.push(st.gear);
        s.mode.push(st.mode.map_or(-1, |m| m as i8));
        s.engine_rpm.push(st.engine_speed_rpm);
    };
    let mut next = keep.iter().copied().peekable();
    for (i, st) in trace.iter().enumerate() {
        let dx = st.distance_m - prev_x;
        prev_x = st.distance_m;
        // dx·sin(atan(g)) = dx·g/√(1 + g²) (as the glider's grade force).
        let g = st.grade_pct / 100.0;
        elevation += dx * g / (1.0 + g * g).sqrt();
        if next.peek() == Some(&i) {
            next.next();
            push(&mut s, st, elevation);
        }
    }
    s
}

pub fn rank_summaries(summaries: &[Summary], weight: f64, objective: Objective) -> Result<Vec<Ranked>> {
    rank(summaries, weight, objective)
}

/// Re-ranks what the page sends back of its summaries (`RankInput`).
pub fn rank_inputs(inputs: &[crate::rank::RankInput], weight: f64, objective: Objective) -> Result<Vec<Ranked>> {
    crate::rank::rank_inputs(inputs, weight, objective)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_trips::i3_trips;

    /// A logged drive uploaded as a route is the route the diagnosis drives
    /// for it (so both views drive one trace), whatever else the log holds:
    /// a TU Munich-style log (`;`, Latin-1, 10 Hz, no energy column needed)
    /// reads too. A file neither parser reads keeps the message about it.
    #[test]
    fn a_logged_drive_uploads_as_the_route_the_diagnosis_drives() {
        let (spec, [log, ..]) = i3_trips();
        let v = Vehicle::from_spec(&spec).unwrap();
        let out = parse_route_bytes("drive.csv", log.as_bytes()).unwrap();
        let trip = crate::io::measured::parse("drive.csv", &log).unwrap();
        assert_eq!(out.route, crate::diagnosis::TripData::new(&trip, &v).unwrap().route);
        assert!(out.notes[0].starts_with("read as a trip log: its speed and the grade from its elevation"), "{:?}", out.notes);
        assert!(out.notes[1].starts_with("the log's mean ambient temperature, ") && out.notes[1].contains("glider.ambient_c"), "{:?}", out.notes);
        // (the log's battery current sign note is the diagnosis', not the route's)
        assert!(trip.notes.iter().any(|n| n.contains("battery current")) && !out.notes.iter().any(|n| n.contains("battery")), "{:?}", out.notes);
        // 20 s at 10 Hz, as the TU Munich i3 logs are written.
        let mut tum = b"Time [s];Velocity [km/h];Elevation [m];Battery Temperature [\xb0C];Throttle [%]\n".to_vec();
        for k in 0..=200 {
            let t = k as f64 / 10.0;
            tum.extend(format!("{t:.1};{:.2};{:.1};20;5\n", 36.0 * (t / 20.0 * std::f64::consts::PI).sin().abs(), 500.0 + t * 0.1).into_bytes());
        }
        let out = parse_route_bytes("TripX.csv", &tum).unwrap();
        assert!((out.time_s - 20.0).abs() < 1e-9, "{} s", out.time_s);
        assert!((out.distance_m - 127.3).abs() < 2.0, "{} m: 10 m/s peak, half a sine over 20 s", out.distance_m);
        assert!(out.notes.iter().any(|n| n.contains("Latin-1")), "{:?}", out.notes);
        // Neither: the message is about the file as what it looks like.
        let bad_log = parse_route_bytes("bad.csv", b"time_s,speed_kmh,throttle\n0,0,1\n1,oops,2\n1,3,4\n").unwrap_err().to_string();
        assert!(bad_log.contains("line 3") && bad_log.contains("speed_kmh") && bad_log.contains("oops"), "{bad_log}");
        let bad_route = parse_route_bytes("bad.csv", b"distance_m,speed_mps,grade_pct,idle_s\n0,0,0,0\n10,x,0,0\n").unwrap_err().to_string();
        assert!(bad_route.contains("line 3: column 2: expected a number, got `x`"), "{bad_route}");
        let neither = parse_route_bytes("notes.csv", b"hello,world\n1,2\n").unwrap_err().to_string();
        assert!(neither.contains("expected a header such as `distance_m,speed_mps,grade_pct,idle_s`"), "{neither}");
    }

    #[test]
    fn evaluate_ranks_and_rescoring_matches() {
        let spec = presets::preset("camaro-bev").unwrap();
        let town = crate::profile::Profile {
            name: "short slow".into(),
            stretches: vec![crate::profile::Stretch { length_m: 3000.0, speed_limit_mps: 12.0, grade_pct: 0.0, stop_s: None }],
            accel_mps2: None,
            decel_mps2: None,
        };
        let fast = crate::profile::Profile {
            name: "long fast".into(),
            stretches: vec![crate::profile::Stretch { length_m: 4000.0, speed_limit_mps: 30.0, grade_pct: 0.0, stop_s: None }],
            accel_mps2: None,
            decel_mps2: None,
        };
        let routes = vec![town.to_route().unwrap(), fast.to_route().unwrap()];
        let req = EvaluateRequest { vehicle: spec, routes, soc_initial_pct: None, charge_balance: false, weight: 1.0, objective: Objective::Energy, max_series_points: Some(50) };
        let res = evaluate(&req).unwrap();
        assert_eq!(res.results.len(), 2);
        assert!(res.results[0].series.distance_m.len() <= 51);
        // Energy: the slow short route wins; time: the fast one.
        assert_eq!(res.ranking[0].route, "short slow");
        let sums: Vec<Summary> = res.results.iter().map(|r| r.summary.clone()).collect();
        let by_time = rank_summaries(&sums, 0.0, Objective::Energy).unwrap();
        assert_eq!(by_time[0].route, "long fast");
    }

    /// A one-second spike of power on a long route survives the plot's
    /// decimation (a stride of 25 steps would keep it 1 time in 25).
    #[test]
    fn decimated_series_keep_the_peaks() {
        let spec = presets::preset("i3-2014").unwrap();
        // 2 hours at 15 m/s (after 15 s at 1 m/s²) with one steep
        // 1 s hill (30 %) in the middle.
        let n = 7200;
        let t: Vec<f64> = (0..=n).map(|i| i as f64).collect();
        let v: Vec<f64> = (0..=n).map(|i| (i as f64).min(15.0)).collect();
        let g: Vec<f64> = (0..=n).map(|i| if i == 3613 { 30.0 } else { 0.0 }).collect();
        let route = crate::route::Route::from_cycle("long with one steep step", &t, &v, Some(&g)).unwrap();
        let req = EvaluateRequest { vehicle: spec, routes: vec![route], soc_initial_pct: None, charge_balance: false, weight: 1.0, objective: Objective::Energy, max_series_points: Some(300) };
        let full = simulate(&Vehicle::from_spec(&req.vehicle).unwrap(), &req.routes[0], &SimOptions { record_trace: true, ..Default::default() }).unwrap();
        let peak_kw = full.trace.iter().map(|s| s.tractive_w).fold(f64::MIN, f64::max) / 1000.0;
        let low_kw = full.trace.iter().map(|s| s.tractive_w).fold(f64::MAX, f64::min) / 1000.0;
        // (at step 3613: a stride of 24 would have dropped it)
        let res = evaluate(&req).unwrap();
        let s = &res.results[0].series;
        assert!(s.distance_m.len() <= 300, "{} points", s.distance_m.len());
        assert!(s.tractive_kw.iter().any(|&p| p == peak_kw), "the {peak_kw:.1} kW peak was dropped");
        assert!(s.tractive_kw.iter().any(|&p| p == low_kw), "the {low_kw:.1} kW low was dropped");
        assert!(s.time_s.windows(2).all(|w| w[1] > w[0]), "points in time order");
        assert_eq!(s.time_s.last(), full.trace.last().map(|x| &x.time_s), "the last step is kept");
        // The elevation still climbs by the step's rise (Σ dx·g/√(1+g²) over every step, kept or not).
        let rise = s.elevation_m.last().unwrap();
        assert!((rise - 15.0 * 0.3 / (1.0f64 + 0.09).sqrt()).abs() < 0.5, "rise {rise}");
    }

    #[test]
    fn uploads_are_recognised_by_name_and_content() {
        let csv = "time_s,speed_mps\n0,0\n1,2\n2,0\n";
        assert_eq!(parse_route_file("a.csv", csv).unwrap().route.nodes.len(), 3);
        let e = parse_route_file("b.csv", "nonsense\n1,2\n").unwrap_err().to_string();
        assert!(e.contains("b.csv: line 1"), "{e}");
    }
}

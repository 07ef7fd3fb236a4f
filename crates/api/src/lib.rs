//! The coarse calls the page makes, as plain Rust on serde types (so they are
//! tested natively); `ecoroute-wasm-route` and `ecoroute-wasm-diagnose` only wrap them for JavaScript. The boundary has
//! its own request/response types; internal types stay internal.
//!
//! One `evaluate` call simulates every route for a vehicle and returns ranked
//! results with balances and per-node series; `rank` re-scores summaries for a
//! new weighting without re-simulating.

use serde::{Deserialize, Serialize};

use ecoroute_diagnosis as diagnosis;
use ecoroute_io as io;
use ecoroute_model::{balance, error, presets, profile, rank, route, sim, units, vehicle};

use crate::balance::BalanceRow;
use crate::error::{Error, Result};
use crate::io::route_csv;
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

// ---- the sim-to-real diagnosis ----

/// What the page asks the diagnosis for. File contents cross as bytes
/// (separate arguments of the wasm call), named here.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiagnoseRequest {
    pub vehicle: VehicleSpec,
    pub measured_file: String,
    #[serde(default)]
    pub calibrate_file: Option<String>,
    #[serde(default)]
    pub validate_file: Option<String>,
    /// The validation trip is the same road driven the other way: the two
    /// are also fitted together (`diagnosis::out_and_back`).
    #[serde(default)]
    pub validate_way_back: bool,
    /// Route files a component measurement may name (the page passes its
    /// bundled cycles), matched by file name without directory and `.csv`.
    #[serde(default)]
    pub routes: Vec<NamedText>,
    /// A calibration as its result (`diagnosis::calibrated`), as a share
    /// link carries it: used for the vehicle it was fitted for (with or
    /// without the calibration trip), else the trip is calibrated on again.
    #[serde(default)]
    pub calibrated: Option<crate::diagnosis::calibrated::CalibratedState>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedText {
    pub name: String,
    pub text: String,
}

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

/// A log and a GPX track of the same trip as one measured-trip CSV text
/// (`crate::io::track`), with what the pairing did as `# note:` lines: the
/// page pairs a slot's two files this way and goes on with the text as if
/// it had been uploaded (so share links and re-runs need nothing more).
pub fn pair_track(log_file: &str, log: &[u8], track_file: &str, track: &[u8]) -> Result<String> {
    let trip = crate::io::track::pair_files(log_file, log, track_file, track)?;
    Ok(trip.to_csv(&trip.notes))
}

/// Several measured trips of one car (file name, bytes), joined end to end
/// into one measured-trip CSV text (`MeasuredTrip::join`): what the page
/// calibrates on when several trips are chosen for the calibration.
pub fn join_trips(files: &[(&str, &[u8])]) -> Result<String> {
    let trips = files.iter().map(|(name, bytes)| crate::io::measured::parse_bytes(name, bytes)).collect::<Result<Vec<_>>>()?;
    let trip = crate::diagnosis::trip::join_for_calibration(&trips)?;
    Ok(trip.to_csv(&trip.notes))
}

#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DiagnoseResponse {
    /// A trip log: the diagnosis and the trip as a link carries it.
    Trip {
        diagnosis: Box<crate::diagnosis::Diagnosis>,
        compact: CompactTrip,
        #[serde(flatten)]
        others: OtherCompacts,
    },
    /// A component measurement (`route,quantity,measured`).
    Table {
        diagnosis: Box<crate::diagnosis::table::TableDiagnosis>,
        #[serde(flatten)]
        others: OtherCompacts,
    },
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
    fn new(v: &Vehicle, calibrate: Option<&crate::io::measured::MeasuredTrip>, validate: Option<&crate::io::measured::MeasuredTrip>) -> OtherCompacts {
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

/// A route a component table names, from the files given with the request.
fn given_route(routes: &[NamedText], name: &str) -> Result<Route> {
    let key = crate::io::route_name_from_file(name, "csv");
    let known: Vec<String> = routes.iter().map(|r| crate::io::route_name_from_file(&r.name, "csv")).collect();
    match known.iter().position(|k| *k == key) {
        Some(i) => Ok(parse_route_file(&routes[i].name, &routes[i].text)?.route),
        None => Err(Error::input(name, format!("not among the routes given ({})", if known.is_empty() { "none".to_string() } else { known.join(", ") }))),
    }
}

/// Diagnoses an uploaded measured trip (or component table) for a vehicle,
/// with an optional calibration trip and a second trip to validate on.
pub fn diagnose(req: &DiagnoseRequest, measured: &[u8], calibrate: Option<&[u8]>, validate: Option<&[u8]>) -> Result<DiagnoseResponse> {
    use crate::io::measured as m;
    let v = Vehicle::from_spec(&crate::diagnosis::diagnosis_spec(&req.vehicle))?;
    let cal_trip = match calibrate {
        Some(bytes) => Some(m::parse_bytes(req.calibrate_file.as_deref().unwrap_or("calibration trip"), bytes)?),
        None => None,
    };
    let file = req.calibrate_file.as_deref().unwrap_or("calibration");
    let saved_context = format!("{file} (the calibration's fitted constants)");
    let cal = calibration(&v, cal_trip.as_ref(), req.calibrated.as_ref().map(|s| (s, saved_context.as_str())))?;
    let other = validate.map(|b| m::parse_bytes(req.validate_file.as_deref().unwrap_or("validation trip"), b));
    let (text, _) = m::text_from_bytes(measured);
    if crate::diagnosis::table::looks_like_table(&text) {
        // A component table does not use the validation trip (a broken one
        // is no error here); the link still carries it when it can.
        let mut others = OtherCompacts::new(&v, cal_trip.as_ref(), other.as_ref().and_then(|r| r.as_ref().ok()));
        others.calibrated = cal.state.clone();
        if let Some(Err(e)) = &other {
            others.compact_errors.push(("validate".into(), e.to_string()));
        }
        let diagnosis = Box::new(diagnose_table(&cal, &req.measured_file, &text, &mut |n| given_route(&req.routes, n))?);
        return Ok(DiagnoseResponse::Table { diagnosis, others });
    }
    let trip = m::parse_bytes(&req.measured_file, measured)?;
    let other = other.transpose()?;
    let mut others = OtherCompacts::new(&v, cal_trip.as_ref(), other.as_ref());
    others.calibrated = cal.state.clone();
    let diagnosis = Box::new(diagnose_trip(&cal, &trip, other.as_ref(), req.validate_way_back)?);
    let compact = CompactTrip::from_trip(&trip, &v)?;
    Ok(DiagnoseResponse::Trip { diagnosis, compact, others })
}

/// What a diagnosis starts from: the vehicle as calibrated, the
/// calibration's report, and its result as data (what a link or
/// `--save-calibration` keeps).
pub struct Calibrated {
    pub adjusted: crate::diagnosis::Adjusted,
    pub report: Option<crate::diagnosis::Calibration>,
    pub state: Option<crate::diagnosis::calibrated::CalibratedState>,
}

/// The one rule for a saved calibration and a calibration trip, the page's
/// and the command's: a saved calibration is used as it is when it was
/// fitted for this vehicle or when no trip is given (so a link's diagnosis
/// is its sender's); otherwise the trip is calibrated on again. `saved`
/// carries the name its errors give it. Neither: the vehicle as it is.
pub fn calibration(v: &Vehicle, trip: Option<&crate::io::measured::MeasuredTrip>, saved: Option<(&crate::diagnosis::calibrated::CalibratedState, &str)>) -> Result<Calibrated> {
    use crate::diagnosis::{self, calibrated::CalibratedState};
    let reuse = saved.filter(|(s, _)| trip.is_none() || s.vehicle_key == diagnosis::calibrated::vehicle_key(v));
    if let Some((s, context)) = reuse {
        return Ok(Calibrated { adjusted: s.rebuild(v, context)?, report: Some(s.report.clone()), state: Some(s.clone()) });
    }
    if let Some(t) = trip {
        let (a, c) = diagnosis::calibrate(v, t)?;
        return Ok(Calibrated { state: Some(CalibratedState::of(v, &a, &c)), adjusted: a, report: Some(c) });
    }
    Ok(Calibrated { adjusted: diagnosis::Adjusted::new(v), report: None, state: None })
}

/// Diagnoses a component measurement (`route,quantity,measured`, as text)
/// against a calibration; the table names its routes, which `route` finds
/// (the page's bundled cycles, the command's files next to the table).
pub fn diagnose_table(cal: &Calibrated, file: &str, text: &str, route: &mut dyn FnMut(&str) -> Result<Route>) -> Result<crate::diagnosis::table::TableDiagnosis> {
    use crate::diagnosis::table;
    let (routes, rows) = table::parse_table(file, text, route)?;
    let data = table::TableData::new(file, &cal.adjusted.vehicle, routes, rows)?;
    Ok(table::diagnose_table(file, &cal.adjusted, &data))
}

/// Diagnoses a trip against a calibration, with its validation trip if any;
/// with `way_back` the two are also fitted together as one road out and back.
pub fn diagnose_trip(cal: &Calibrated, trip: &crate::io::measured::MeasuredTrip, validate: Option<&crate::io::measured::MeasuredTrip>, way_back: bool) -> Result<crate::diagnosis::Diagnosis> {
    let mut d = crate::diagnosis::diagnose_with(&cal.adjusted, trip, validate, way_back)?;
    d.calibration = cal.report.clone();
    Ok(d)
}

/// The trips of a diagnosis request as a link carries them, without
/// diagnosing them: what the page keeps of a diagnosis stopped (or failed)
/// before it had a result, so that a reload or a link still has the trips.
#[derive(Debug, Clone, Serialize)]
pub struct RequestCompacts {
    /// What the measured file is: `trip` or `table` (a component table is
    /// carried as its text, which the page has).
    pub kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compact: Option<CompactTrip>,
    /// The calibration and validation trips' copies; a trip whose copy
    /// could not be made (the measured one included) is in `compact_errors`.
    #[serde(flatten)]
    pub others: OtherCompacts,
}

/// The 1 Hz copies of a request's trips (see [`RequestCompacts`]). Only a
/// vehicle that cannot be read is an error: a trip that cannot be copied is
/// named with its reason.
pub fn compact_trips(req: &DiagnoseRequest, measured: &[u8], calibrate: Option<&[u8]>, validate: Option<&[u8]>) -> Result<RequestCompacts> {
    use crate::io::measured as m;
    let v = Vehicle::from_spec(&crate::diagnosis::diagnosis_spec(&req.vehicle))?;
    let cal = calibrate.map(|b| m::parse_bytes(req.calibrate_file.as_deref().unwrap_or("calibration trip"), b));
    let val = validate.map(|b| m::parse_bytes(req.validate_file.as_deref().unwrap_or("validation trip"), b));
    let mut others = OtherCompacts::new(&v, cal.as_ref().and_then(|r| r.as_ref().ok()), val.as_ref().and_then(|r| r.as_ref().ok()));
    for (slot, r) in [("calibrate", &cal), ("validate", &val)] {
        if let Some(Err(e)) = r {
            others.compact_errors.push((slot.into(), e.to_string()));
        }
    }
    let (text, _) = m::text_from_bytes(measured);
    if crate::diagnosis::table::looks_like_table(&text) {
        return Ok(RequestCompacts { kind: "table", compact: None, others });
    }
    let compact = match m::parse_bytes(&req.measured_file, measured).and_then(|t| CompactTrip::from_trip(&t, &v)) {
        Ok(c) => Some(c),
        Err(e) => {
            others.compact_errors.insert(0, ("measured".into(), e.to_string()));
            None
        }
    };
    Ok(RequestCompacts { kind: "trip", compact, others })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The i3 and three of its synthetic trips (seeds 1–3) on the quick
    /// check's first route, as CSV text.
    fn i3_trips() -> (crate::vehicle::VehicleSpec, [String; 3]) {
        use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
        let spec = crate::presets::preset("i3-2014").unwrap();
        let car = SynthCar::from_spec(&spec).unwrap();
        let target = ecoroute_lab::check::targets(true).into_iter().next().unwrap();
        let trip = |seed| synth::generate(&car, &target, Injection::None, Noise { level: 1.0 }, seed).csv;
        (spec, [trip(1), trip(2), trip(3)])
    }

    /// A stopped diagnosis' trips: the same copies the diagnosis makes, with
    /// each trip that cannot be copied named.
    #[test]
    fn a_requests_trips_are_copied_without_a_diagnosis_and_each_failure_is_named() {
        let (spec, [measured, cal, _]) = i3_trips();
        let request = |m: &str, c: Option<&str>, v: Option<&str>| DiagnoseRequest { vehicle: spec.clone(), measured_file: m.into(), calibrate_file: c.map(Into::into), validate_file: v.map(Into::into), validate_way_back: false, routes: Vec::new(), calibrated: None };
        let req = request("trip.csv", Some("cal.csv"), Some("broken.csv"));
        let out = compact_trips(&req, measured.as_bytes(), Some(cal.as_bytes()), Some(b"time_s,speed_mps,battery_power_kw\n0,0,1\n1,abc,1\n")).unwrap();
        assert_eq!(out.kind, "trip");
        // The same copies the diagnosis makes.
        let DiagnoseResponse::Trip { compact, others, .. } = diagnose(&request("trip.csv", Some("cal.csv"), None), measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        assert_eq!(serde_json::to_string(&out.compact).unwrap(), serde_json::to_string(&Some(compact)).unwrap());
        assert_eq!(serde_json::to_string(&out.others.calibrate_compact).unwrap(), serde_json::to_string(&others.calibrate_compact).unwrap());
        assert!(out.others.validate_compact.is_none());
        assert_eq!(out.others.compact_errors.len(), 1, "{:?}", out.others.compact_errors);
        let (slot, why) = &out.others.compact_errors[0];
        assert_eq!(slot, "validate");
        assert!(why.contains("broken.csv") && why.contains("line 3"), "{why}");
        // A measured file that is not a trip is named too, and is no error of the call.
        let out = compact_trips(&request("m.csv", None, None), b"time_s,speed_mps\n", None, None).unwrap();
        assert!(out.compact.is_none());
        assert_eq!(out.others.compact_errors[0].0, "measured");
        assert!(out.others.compact_errors[0].1.contains("m.csv"), "{:?}", out.others.compact_errors);
        // A component table is the page's own text: no copy, and no error.
        let out = compact_trips(&request("t.csv", None, None), b"route,quantity,measured\nudds,battery_out,1000\n", None, None).unwrap();
        assert_eq!(out.kind, "table");
        assert!(out.compact.is_none() && out.others.compact_errors.is_empty());
    }

    /// The calibration and validation trips' 1 Hz copies come with the
    /// diagnosis (the page puts them in the share link without running the
    /// model on them again), as the measured trip's does.
    #[test]
    fn the_other_trips_compact_copies_come_with_the_diagnosis() {
        let (spec, [measured, cal, val]) = i3_trips();
        let req = DiagnoseRequest { vehicle: spec.clone(), measured_file: "m.csv".into(), calibrate_file: Some("c.csv".into()), validate_file: Some("v.csv".into()), validate_way_back: false, routes: Vec::new(), calibrated: None };
        let DiagnoseResponse::Trip { compact, others, .. } = diagnose(&req, measured.as_bytes(), Some(cal.as_bytes()), Some(val.as_bytes())).unwrap() else { panic!("a trip") };
        let (c, v) = (others.calibrate_compact.unwrap(), others.validate_compact.unwrap());
        assert!(others.compact_errors.is_empty());
        assert_eq!(c.speed_cmps.len(), compact.speed_cmps.len(), "same route, same length");
        assert_ne!(c.battery_dw, compact.battery_dw, "each trip's own measurement");
        assert_ne!(v.battery_dw, c.battery_dw);
        // Each copy reads back as a trip of the same energy (to 0.1 %).
        for (k, text) in [(&c, &cal), (&v, &val)] {
            let e = |t: &crate::io::measured::MeasuredTrip| t.battery_power_w.as_ref().unwrap().iter().zip(t.time_s.windows(2)).map(|(p, w)| p * (w[1] - w[0])).sum::<f64>();
            let (a, b) = (e(&crate::io::measured::parse("copy.csv", &k.to_csv().unwrap()).unwrap()), e(&crate::io::measured::parse("orig.csv", text).unwrap()));
            assert!((a - b).abs() < 1e-3 * b.abs(), "{a} vs {b}");
        }
        // Without the other trips, no copies.
        let alone = DiagnoseRequest { calibrate_file: None, validate_file: None, ..req };
        let DiagnoseResponse::Trip { others, .. } = diagnose(&alone, measured.as_bytes(), None, None).unwrap() else { panic!("a trip") };
        assert!(others.calibrate_compact.is_none() && others.validate_compact.is_none());
    }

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

    /// The calibration comes back as its result, and a request with that
    /// result instead of the calibration trip (what a share link too short
    /// for the trip carries) gives the same diagnosis, calibration report
    /// included; for another vehicle it is refused by name.
    #[test]
    fn a_calibration_carried_as_its_result_diagnoses_as_its_trip() {
        let (spec, [measured, cal, _]) = i3_trips();
        let req = DiagnoseRequest { vehicle: spec.clone(), measured_file: "m.csv".into(), calibrate_file: Some("c.csv".into()), validate_file: None, validate_way_back: false, routes: Vec::new(), calibrated: None };
        let DiagnoseResponse::Trip { diagnosis: a, others, .. } = diagnose(&req, measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        let state = others.calibrated.expect("the calibration's result");
        // Through JSON, as the page and the link carry it.
        let state: crate::diagnosis::calibrated::CalibratedState = serde_json::from_str(&serde_json::to_string(&state).unwrap()).unwrap();
        let by_result = DiagnoseRequest { calibrated: Some(state.clone()), ..req.clone() };
        let DiagnoseResponse::Trip { diagnosis: b, others, .. } = diagnose(&by_result, measured.as_bytes(), None, None).unwrap() else { panic!("a trip") };
        assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
        assert!(b.calibration.is_some());
        assert_eq!(others.calibrated.as_ref(), Some(&state), "kept for the next link");
        assert!(others.calibrate_compact.is_none(), "no trip to copy");
        // Uncalibrated it is another diagnosis: the result is what carries the calibration.
        let plain = DiagnoseRequest { calibrate_file: None, ..req.clone() };
        let DiagnoseResponse::Trip { diagnosis: c, .. } = diagnose(&plain, measured.as_bytes(), None, None).unwrap() else { panic!("a trip") };
        assert_ne!(c.simulated_kj, a.simulated_kj);
        // With the trip too, the result is used for its vehicle: a deliberately
        // altered result shows it was (the trip would calibrate otherwise).
        let mut altered = state.clone();
        altered.noise_gap_pct = crate::diagnosis::BAND_MAX_PCT;
        let both = DiagnoseRequest { calibrated: Some(altered), ..req.clone() };
        let DiagnoseResponse::Trip { diagnosis: d, others, .. } = diagnose(&both, measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        assert_eq!(d.calibration.as_ref().unwrap().noise_gap_pct, state.report.noise_gap_pct, "the report is the result's");
        assert_eq!(others.calibrated.unwrap().noise_gap_pct, crate::diagnosis::BAND_MAX_PCT);
        assert!(others.calibrate_compact.is_some(), "the trip still goes into the link");
        // Another vehicle: without the trip refused, naming the file; with it calibrated again.
        let leaf_spec = crate::presets::preset("leaf-2013").unwrap();
        let leaf = DiagnoseRequest { vehicle: leaf_spec.clone(), ..by_result };
        let e = diagnose(&leaf, measured.as_bytes(), None, None).err().expect("refused").to_string();
        assert!(e.contains("c.csv (the calibration's fitted constants)") && e.contains("another vehicle"), "{e}");
        let DiagnoseResponse::Trip { others, .. } = diagnose(&leaf, measured.as_bytes(), Some(cal.as_bytes()), None).unwrap() else { panic!("a trip") };
        let leaf_v = Vehicle::from_spec(&crate::diagnosis::diagnosis_spec(&leaf_spec)).unwrap();
        assert_eq!(others.calibrated.unwrap().vehicle_key, crate::diagnosis::calibrated::vehicle_key(&leaf_v), "calibrated again for the Leaf");
    }

    /// A component table does not use the validation trip, so a broken one
    /// is no error there: the table is diagnosed, the calibration trip's copy
    /// still comes back, and the broken file's reason is given for its slot
    /// (the page tells the user why the link cannot carry it).
    #[test]
    fn a_component_table_names_a_broken_validation_file_instead_of_failing() {
        use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
        let spec = crate::presets::preset("camry-2018").unwrap();
        let car = SynthCar::from_spec(&spec).unwrap();
        let target = ecoroute_lab::check::targets(true).into_iter().next().unwrap();
        let cal = synth::generate(&car, &target, Injection::None, Noise { level: 1.0 }, 2).csv;
        let table = "route,quantity,measured_l_per_100km\nhwfet.csv,fuel_l_per_100km,6.0\nudds.csv,fuel_l_per_100km,8.5\n";
        let routes = vec![
            NamedText { name: "hwfet.csv".into(), text: include_str!("../../../routes/cycles/hwfet.csv").into() },
            NamedText { name: "udds.csv".into(), text: include_str!("../../../routes/cycles/udds.csv").into() },
        ];
        let broken = "time_s,speed_mps,fuel_rate_gps\n0,0,0.2\n1,oops,0.3\n";
        let req = DiagnoseRequest { vehicle: spec, measured_file: "table.csv".into(), calibrate_file: Some("c.csv".into()), validate_file: Some("broken.csv".into()), validate_way_back: false, routes, calibrated: None };
        let r = diagnose(&req, table.as_bytes(), Some(cal.as_bytes()), Some(broken.as_bytes())).unwrap();
        let DiagnoseResponse::Table { diagnosis, others } = r else { panic!("a table") };
        assert_eq!(diagnosis.rows.len(), 2);
        assert!(others.calibrate_compact.is_some(), "the calibration trip's copy is made");
        assert!(others.validate_compact.is_none());
        assert_eq!(others.compact_errors.len(), 1, "{:?}", others.compact_errors);
        let (slot, why) = &others.compact_errors[0];
        assert_eq!(slot, "validate");
        assert!(why.contains("broken.csv") && why.contains("line 3"), "names the file and the line: {why}");
        // The same broken file with a trip log is an error, naming it.
        let trip = synth::generate(&car, &target, Injection::None, Noise { level: 1.0 }, 1).csv;
        let e = diagnose(&req, trip.as_bytes(), Some(cal.as_bytes()), Some(broken.as_bytes())).unwrap_err().to_string();
        assert!(e.contains("broken.csv"), "{e}");
    }

    #[test]
    fn joined_trips_come_back_as_one_csv_text_and_bad_files_are_named() {
        let a = "# name: a\ntime_s,speed_mps,battery_power_kw\n0,0,1\n1,2,3\n";
        let b = "time_s,speed_mps,battery_power_kw\n5,1,2\n6,0,1\n";
        let text = join_trips(&[("a.csv", a.as_bytes()), ("b.csv", b.as_bytes())]).unwrap();
        assert!(text.starts_with("# name: a + b\n# note: 2 trips joined end to end, 1 s apart: a, b\n"), "{text}");
        let t = crate::io::measured::parse("joined.csv", &text).unwrap();
        assert_eq!(t.time_s, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(t.battery_power_w, Some(vec![1000.0, 3000.0, 2000.0, 1000.0]));
        let e = join_trips(&[("a.csv", a.as_bytes()), ("c.csv", b"time_s,speed_mps\n0,x\n")]).unwrap_err().to_string();
        assert!(e.contains("c.csv"), "{e}");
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

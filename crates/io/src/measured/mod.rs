//! Measured trips: CSV logs of real drives (a chassis dynamometer or an
//! on-road logger), read for the sim-to-real diagnosis.
//!
//! The separator (`,`, `;` or tab) is taken from the header line. Columns are
//! found by header name and their units from the name, either bracketed
//! (`Velocity [km/h]`, `Dyno_Spd[mph]`, `Ambient Temperature [°C]`) or as a
//! suffix (`speed_kmh`, `ambient_f`, `battery_power_kw`). Lines starting with
//! `#` are comments and `# name: ...` names the trip; blank lines (or lines of
//! separators only) are skipped. Headers that are not understood are listed in
//! [`MeasuredTrip::ignored`], never an error; their cells are not read, so a
//! text column (a date stamp, a gear letter) does not fail the file.
//!
//! Decisions the brief leaves open, written down here:
//! - A quantity is recognised by an allow-list of words: the core word
//!   (`speed`, `velocity`, `spd`, ...) plus only qualifiers known not to change
//!   its meaning (`vehicle`, `dyno`, `gps`, ...). So `Motor Speed`,
//!   `Heater Voltage`, `Heating Power CAN`, `min. SoC` or `Battery Temperature`
//!   are never read as vehicle speed, battery voltage, battery power or SoC.
//! - A header read as a known quantity whose unit is not understood (or, for
//!   battery power and fuel, missing: W and kW, g/s and cm³/s differ by
//!   1000 or by the fuel density) is ignored with a note, and the missing-column
//!   error then names it.
//! - Unit-less speed is taken as m/s, grade and SoC as %, elevation as m,
//!   ambient temperature as °C, voltage as V, current as A; a note says so for
//!   speed, grade, elevation and ambient temperature.
//! - An empty cell in a slow, optional channel (grade, elevation, ambient
//!   temperature, SoC) takes the previous value, with a note: the TU Munich
//!   winter trips end with rows where the logger has dropped SoC. An empty
//!   cell in time, speed or an energy channel, and any cell that is not a
//!   finite number, stays an error.
//! - A decimal comma is accepted with `;` and with tab (tab-separated German
//!   spreadsheet exports use it too), never with `,`.

mod aliases;
mod join;
mod read;
mod series;
mod sign;
#[cfg(test)]
mod tests;
mod writer;

use crate::error::{Error, Result};
use read::parse_text;

pub(crate) use sign::{check_battery_sign, orient_battery_current, orient_motor_torque};

/// Most data rows accepted.
pub const MAX_ROWS: usize = 5_000_000;
/// Largest accepted file text, bytes.
pub const MAX_FILE_BYTES: usize = 256 * 1024 * 1024;
/// The grade window used when `grade_series_pct` is given one that is not a
/// positive number, m.
pub const DEFAULT_GRADE_WINDOW_M: f64 = 150.0;
/// Gap between two joined trips ([`MeasuredTrip::join`]), s: standing still.
pub const JOIN_GAP_S: f64 = 1.0;
/// Negative speed down to this is logger noise and set to 0, m/s.
pub const NEGATIVE_SPEED_NOISE_MPS: f64 = 0.5;
/// Highest engine speed accepted, rpm: above any road engine's red line;
/// a larger value is a unit mistake.
pub const MAX_ENGINE_SPEED_RPM: f64 = 20_000.0;
/// Grades are clamped to ± this, %.
pub const GRADE_LIMIT_PCT: f64 = 30.0;
/// A time column whose first value is at least this many seconds is read
/// as seconds since 1970 (2001-09-09 on): no trip lasts 30 years.
pub const EPOCH_FROM_S: f64 = 1.0e9;
/// Most `# note:` comments read into [`MeasuredTrip::notes`].
const MAX_COMMENT_NOTES: usize = 50;

/// How the fuel was measured; the diagnosis converts with the vehicle's fuel properties.
#[derive(Debug, Clone, PartialEq)]
pub enum FuelChannel {
    /// Fuel mass flow, g/s.
    MassGps(Vec<f64>),
    /// Fuel volume flow, cm³/s.
    VolumeCcps(Vec<f64>),
    /// Fuel power (flow × heating value), W.
    PowerW(Vec<f64>),
}

impl FuelChannel {
    /// The samples, whatever the kind.
    pub fn values(&self) -> &[f64] {
        match self {
            FuelChannel::MassGps(v) | FuelChannel::VolumeCcps(v) | FuelChannel::PowerW(v) => v,
        }
    }
}

/// One header that was used, and as what.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The header as in the file (trimmed, quotes removed).
    pub header: String,
    /// What it was read as: `time`, `speed`, `grade`, `elevation`, `ambient`,
    /// `battery_power`, `battery_voltage`, `battery_current`, `fuel`, `soc`.
    pub quantity: String,
    /// The unit as understood, e.g. `km/h`.
    pub unit: String,
}

/// A measured trip, SI inside (except the channels whose names say otherwise).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredTrip {
    /// From a `# name:` comment, else the file name without extension.
    pub name: String,
    /// The file it was read from, as given (for messages).
    pub file: String,
    /// Strictly increasing, the first 0, s.
    pub time_s: Vec<f64>,
    /// When the log's time column is absolute (ISO 8601 cells, or numbers
    /// of seconds since 1970 beyond [`EPOCH_FROM_S`]): the first sample's
    /// time, s since 1970-01-01T00:00:00Z. What a GPX track is aligned by.
    pub time_origin_s: Option<f64>,
    /// ≥ 0, m/s.
    pub speed_mps: Vec<f64>,
    pub grade_pct: Option<Vec<f64>>,
    pub elevation_m: Option<Vec<f64>>,
    pub ambient_c: Option<Vec<f64>>,
    /// Positive = discharge, W.
    pub battery_power_w: Option<Vec<f64>>,
    pub fuel: Option<FuelChannel>,
    pub soc_pct: Option<Vec<f64>>,
    /// Traction motor torque, N·m, positive = driving (a BEV's): with the
    /// speed it gives the power at the motor shaft, where the diagnosis
    /// splits the gap into the road's side and the powertrain's.
    pub motor_torque_nm: Option<Vec<f64>>,
    /// Engine speed, rad/s (an OBD or CAN channel of a car with an engine):
    /// with it the diagnosis runs the engine at the speed the car's own
    /// gearbox and converter chose instead of the model's shift schedule.
    pub engine_speed_rad_s: Option<Vec<f64>>,
    /// Which headers were used, and as what.
    pub columns: Vec<Column>,
    /// Headers present but not used.
    pub ignored: Vec<String>,
    /// Things the user should know (a detected sign convention, decimal
    /// commas, assumed units...).
    pub notes: Vec<String>,
    /// Where each trip of several joined into this one starts, as sample
    /// indices (the first 0); empty for one trip. A calibration on several
    /// trips holds each out in turn to measure how far one trip strays from
    /// the others (`# parts:` in the CSV).
    pub parts: Vec<usize>,
    /// How the file was read where nothing needs the user's attention (its
    /// text encoding): facts to show quietly, not among the notes.
    pub facts: Vec<String>,
}

// ---------------------------------------------------------------------------
// Text

/// Text from raw bytes: UTF-8 (BOM stripped) when valid, else Latin-1 (each
/// byte one char). Returns whether Latin-1 was assumed.
pub fn text_from_bytes(bytes: &[u8]) -> (String, bool) {
    match std::str::from_utf8(bytes) {
        Ok(s) => (s.strip_prefix('\u{feff}').unwrap_or(s).to_string(), false),
        Err(_) => (bytes.iter().map(|&b| b as char).collect(), true),
    }
}

/// What a trip's `facts` say of a file read as Latin-1 (not UTF-8): the
/// TU Munich logs are, and they read correctly so.
pub const LATIN1_FACT: &str = "read as Latin-1 text (ISO 8859-1)";

/// [`text_from_bytes`] then [`parse`], with a fact when the text was read
/// as Latin-1.
pub fn parse_bytes(file: &str, bytes: &[u8]) -> Result<MeasuredTrip> {
    parse_bytes_with(file, bytes, Needs { speed: true, energy: true })
}

/// A logged drive read for its trace alone (uploaded as a route to
/// compare): as [`parse_bytes`], but no energy channel is needed.
pub fn parse_trace_bytes(file: &str, bytes: &[u8]) -> Result<MeasuredTrip> {
    parse_bytes_with(file, bytes, Needs { speed: true, energy: false })
}

/// Which columns a log must have besides the time.
#[derive(Debug, Clone, Copy)]
struct Needs {
    speed: bool,
    energy: bool,
}

fn parse_bytes_with(file: &str, bytes: &[u8], need: Needs) -> Result<MeasuredTrip> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(Error::input(file, format!("file is {} bytes; the limit is {MAX_FILE_BYTES}", bytes.len())));
    }
    let (text, latin1) = text_from_bytes(bytes);
    let mut trip = parse_text(file, &text, need)?;
    if latin1 {
        trip.facts.push(LATIN1_FACT.to_string());
    }
    Ok(trip)
}

/// Parses a measured trip. `file` names the file in errors and, without a
/// `# name:` comment, names the trip.
pub fn parse(file: &str, text: &str) -> Result<MeasuredTrip> {
    if text.len() > MAX_FILE_BYTES {
        return Err(Error::input(file, format!("file text is {} bytes; the limit is {MAX_FILE_BYTES}", text.len())));
    }
    parse_text(file, text, Needs { speed: true, energy: true })
}

/// Parses the log half of a log + GPX track pair (see
/// [`crate::track::with_track`]): as [`parse`], but the speed column may
/// be missing (then `speed_mps` is empty and the track gives it).
pub fn parse_log_bytes(file: &str, bytes: &[u8]) -> Result<MeasuredTrip> {
    parse_bytes_with(file, bytes, Needs { speed: false, energy: true })
}

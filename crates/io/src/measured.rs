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

use crate::error::{show, Error, Result};
use crate::csv::{detect_separator, split_cells, unquote};
use crate::units::{CM3_PER_L, L_PER_GAL, MPS_PER_KPH, MPS_PER_MPH, M_PER_FT, NM_PER_LBF_FT, S_PER_H};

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

/// The sign of the battery current is judged on samples accelerating harder
/// than this, m/s², ...
const SIGN_ACCEL_MPS2: f64 = 0.3;
/// ... above this speed, m/s, ...
const SIGN_SPEED_MPS: f64 = 2.0;
/// ... when there are at least this many of them with a non-zero product ...
const SIGN_MIN_SAMPLES: usize = 10;
/// ... and one sign outnumbers the other by this factor.
const SIGN_MAJORITY: usize = 2;
/// Acceleration for the sign check is the speed change over ± this, s.
const SIGN_HALF_WINDOW_S: f64 = 0.5;
/// Below this speed the car stands still for the grade series, m/s.
const STANDING_MPS: f64 = 0.1;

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
    /// commas, Latin-1, assumed units...).
    pub notes: Vec<String>,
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

/// [`text_from_bytes`] then [`parse`], with a note when Latin-1 was assumed.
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
        trip.notes.insert(0, "the file is not valid UTF-8: read as Latin-1 (ISO 8859-1)".to_string());
    }
    Ok(trip)
}

// ---------------------------------------------------------------------------
// Headers: quantities and units

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Q {
    Time,
    Speed,
    Grade,
    Elevation,
    Ambient,
    BatteryPower,
    BatteryVoltage,
    BatteryCurrent,
    Fuel,
    Soc,
    MotorTorque,
    EngineSpeed,
}

const ALL_Q: [Q; 12] = [Q::Time, Q::Speed, Q::Grade, Q::Elevation, Q::Ambient, Q::BatteryPower, Q::BatteryVoltage, Q::BatteryCurrent, Q::Fuel, Q::Soc, Q::MotorTorque, Q::EngineSpeed];

impl Q {
    fn name(self) -> &'static str {
        match self {
            Q::Time => "time",
            Q::Speed => "speed",
            Q::Grade => "grade",
            Q::Elevation => "elevation",
            Q::Ambient => "ambient",
            Q::BatteryPower => "battery_power",
            Q::BatteryVoltage => "battery_voltage",
            Q::BatteryCurrent => "battery_current",
            Q::Fuel => "fuel",
            Q::Soc => "soc",
            Q::MotorTorque => "motor_torque",
            Q::EngineSpeed => "engine_speed",
        }
    }
    /// The accepted units, for messages.
    fn units(self) -> &'static str {
        match self {
            Q::Time => "s, ms, min or h",
            Q::Speed => "m/s, km/h or mph",
            Q::Grade | Q::Soc => "%",
            Q::Elevation => "m or ft",
            Q::Ambient => "°C, °F or K",
            Q::BatteryPower => "W or kW",
            Q::BatteryVoltage => "V",
            Q::BatteryCurrent => "A",
            Q::Fuel => "g/s, kg/h (mass), cm³/s, ml/s, l/h, gal/h (volume), W or kW (fuel power)",
            Q::MotorTorque => "N·m or lbf·ft",
            Q::EngineSpeed => "rpm (1/min) or rad/s",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FuelKind {
    Mass,
    Volume,
    Power,
}

/// How raw values become the field's unit: `raw × scale + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Conv {
    scale: f64,
    offset: f64,
    unit: &'static str,
    fuel: Option<FuelKind>,
}

const fn lin(scale: f64, unit: &'static str) -> Conv {
    Conv { scale, offset: 0.0, unit, fuel: None }
}

const fn fuel(kind: FuelKind, scale: f64, unit: &'static str) -> Conv {
    Conv { scale, offset: 0.0, unit, fuel: Some(kind) }
}

/// The conversion of unit key `key` for quantity `q`; `None` when `q` does
/// not take that unit.
fn conv_for(q: Q, key: &str) -> Option<Conv> {
    Some(match (q, key) {
        (Q::Time, "s" | "sec" | "secs" | "second" | "seconds") => lin(1.0, "s"),
        (Q::Time, "ms") => lin(1e-3, "ms"),
        (Q::Time, "min") => lin(60.0, "min"),
        (Q::Time, "h" | "hr") => lin(S_PER_H, "h"),
        (Q::Speed, "m/s" | "mps") => lin(1.0, "m/s"),
        (Q::Speed, "km/h" | "kmh" | "kph" | "kmph") => lin(MPS_PER_KPH, "km/h"),
        (Q::Speed, "mph" | "mi/h") => lin(MPS_PER_MPH, "mph"),
        (Q::Grade | Q::Soc, "%" | "pct" | "percent") => lin(1.0, "%"),
        (Q::Elevation, "m") => lin(1.0, "m"),
        (Q::Elevation, "ft") => lin(M_PER_FT, "ft"),
        (Q::Ambient, "degc" | "c" | "celsius" | "deg") => lin(1.0, "°C"),
        (Q::Ambient, "degf" | "f" | "fahrenheit") => Conv { scale: 5.0 / 9.0, offset: -32.0 * 5.0 / 9.0, unit: "°F", fuel: None },
        (Q::Ambient, "k" | "kelvin") => Conv { scale: 1.0, offset: -crate::units::CELSIUS_TO_KELVIN, unit: "K", fuel: None },
        (Q::BatteryPower, "w") => lin(1.0, "W"),
        (Q::BatteryPower, "kw") => lin(1e3, "kW"),
        (Q::BatteryVoltage, "v") => lin(1.0, "V"),
        (Q::BatteryCurrent, "a") => lin(1.0, "A"),
        (Q::Fuel, "g/s" | "gps") => fuel(FuelKind::Mass, 1.0, "g/s"),
        (Q::Fuel, "kg/h" | "kgph") => fuel(FuelKind::Mass, 1e3 / S_PER_H, "kg/h"),
        (Q::Fuel, "cc/s" | "ccps" | "cm3/s" | "ml/s" | "mlps") => fuel(FuelKind::Volume, 1.0, "cm³/s"),
        (Q::Fuel, "l/h" | "lph") => fuel(FuelKind::Volume, CM3_PER_L / S_PER_H, "l/h"),
        (Q::Fuel, "gal/h" | "gph") => fuel(FuelKind::Volume, L_PER_GAL * CM3_PER_L / S_PER_H, "gal/h"),
        (Q::Fuel, "w") => fuel(FuelKind::Power, 1.0, "W"),
        (Q::Fuel, "kw") => fuel(FuelKind::Power, 1e3, "kW"),
        (Q::MotorTorque, "nm") => lin(1.0, "N·m"),
        (Q::MotorTorque, "lbft" | "ftlb" | "ftlbf" | "lbfft") => lin(NM_PER_LBF_FT, "lbf·ft"),
        (Q::EngineSpeed, "rpm" | "1/min" | "r/min" | "rev/min" | "u/min" | "min1") => lin(crate::units::rad_per_s(1.0), "rpm"),
        (Q::EngineSpeed, "rad/s" | "rads") => lin(1.0, "rad/s"),
        _ => return None,
    })
}

/// The unit assumed when a header names none: the conversion and whether to
/// tell the user. `None`: this quantity needs a unit.
fn default_conv(q: Q) -> Option<(Conv, bool)> {
    Some(match q {
        Q::Time => (lin(1.0, "s"), false),
        Q::Speed => (lin(1.0, "m/s"), true),
        Q::Grade => (lin(1.0, "%"), true),
        Q::Elevation => (lin(1.0, "m"), true),
        Q::Ambient => (lin(1.0, "°C"), true),
        Q::BatteryVoltage => (lin(1.0, "V"), false),
        Q::BatteryCurrent => (lin(1.0, "A"), false),
        Q::Soc => (lin(1.0, "%"), false),
        Q::MotorTorque => (lin(1.0, "N·m"), true),
        Q::EngineSpeed => (lin(crate::units::rad_per_s(1.0), "rpm"), true),
        Q::BatteryPower | Q::Fuel => return None,
    })
}

fn is_unit_key(key: &str) -> bool {
    ALL_Q.iter().any(|&q| conv_for(q, key).is_some())
}

/// A unit as written (`km/h`, `°C`, `Â°C`, `ccps`, `%`) as a lower-case key.
/// Every spelling of the degree sign (U+00B0, U+00BA, U+02DA, a replacement
/// character, UTF-8 read as Latin-1) becomes `deg`.
fn unit_key(text: &str) -> String {
    let mut s = String::with_capacity(text.len() + 4);
    for c in text.chars() {
        match c {
            c if c.is_ascii_alphanumeric() => s.push(c.to_ascii_lowercase()),
            '/' | '%' => s.push(c),
            '°' | 'º' | '˚' | '\u{fffd}' => s.push_str("deg"),
            '℃' => s.push_str("degc"),
            '℉' => s.push_str("degf"),
            '³' => s.push('3'),
            '²' => s.push('2'),
            _ => {} // spaces, `^`, `.`, `Â` (the first byte of a UTF-8 `°` read as Latin-1), ...
        }
    }
    let s = s.replace("degrees", "deg").replace("degree", "deg");
    let mut s = s;
    while s.contains("degdeg") {
        s = s.replace("degdeg", "deg");
    }
    s
}

const COMMON: &[&str] = &["measured", "meas", "actual", "act", "value", "val", "raw"];
const TIME_CORE: &[&str] = &["time", "t", "seconds", "sec", "timestamp", "datetime"];
const TIME_EXTRA: &[&str] = &["elapsed", "test", "trip", "relative", "rel", "run", "log", "sample", "utc", "gps", "unix", "epoch"];
const SPEED_CORE: &[&str] = &["speed", "velocity", "spd", "vel", "v"];
const SPEED_EXTRA: &[&str] = &["vehicle", "veh", "dyno", "roller", "gps", "ground", "can", "obd", "car", "road"];
const GRADE_CORE: &[&str] = &["grade", "slope", "gradient", "incline", "inclination"];
const GRADE_EXTRA: &[&str] = &["road", "gps"];
const ELEV_CORE: &[&str] = &["elevation", "altitude", "elev", "alt", "ele", "height"];
const ELEV_EXTRA: &[&str] = &["gps", "baro", "barometric", "road", "msl", "amsl"];
const AMB_CORE: &[&str] = &["ambient", "amb", "outside", "outdoor", "exterior", "environment", "env"];
const AMB_EXTRA: &[&str] = &["temperature", "temp", "air", "t", "sensor"];
const TEMP_WORDS: &[&str] = &["temperature", "temp"];
const SOC_CORE: &[&str] = &["soc"];
const SOC_EXTRA: &[&str] = &["battery", "batt", "bat", "hv", "hvb", "bms", "pack", "real", "true", "displayed", "display", "dashboard", "user", "net"];
const BATT_CORE: &[&str] = &["battery", "batt", "bat", "pack", "hvb", "hvbatt"];
const BATT_EXTRA: &[&str] = &["hv", "dc", "terminal", "total", "net", "output", "out", "electric", "elec", "traction", "main", "bms"];
const BATT_POWER: &[&str] = &["power", "pwr", "p"];
const BATT_VOLT: &[&str] = &["voltage", "volt", "volts", "u"];
const BATT_CURR: &[&str] = &["current", "curr", "amps", "amp", "i"];
const MOTOR_CORE: &[&str] = &["motor", "mot", "em", "emachine", "edrive"];
const MOTOR_EXTRA: &[&str] = &["traction", "drive", "electric", "elec", "e", "rear", "front", "shaft", "output", "out", "mech", "mechanical"];
const TORQUE_WORDS: &[&str] = &["torque", "trq", "tq"];
const ENGINE_CORE: &[&str] = &["engine", "eng", "crankshaft", "crank"];
const ENGINE_EXTRA: &[&str] = &["obd", "can", "ice"];
const RPM_WORDS: &[&str] = &["rpm", "revs"];
const FUEL_CORE: &[&str] = &["fuel"];
const FUEL_EXTRA: &[&str] = &[
    "rate", "flow", "flowrate", "consumption", "cons", "eng", "engine", "direct", "di", "port", "pfi", "total", "mass", "volume", "vol", "volumetric",
    "inj", "injected", "injection", "power", "pwr", "instantaneous", "inst",
];

const VOCAB: &[&[&str]] = &[
    COMMON, TIME_CORE, TIME_EXTRA, SPEED_CORE, SPEED_EXTRA, GRADE_CORE, GRADE_EXTRA, ELEV_CORE, ELEV_EXTRA, AMB_CORE, AMB_EXTRA, SOC_CORE, SOC_EXTRA,
    BATT_CORE, BATT_EXTRA, BATT_POWER, BATT_VOLT, BATT_CURR, FUEL_CORE, FUEL_EXTRA, MOTOR_CORE, MOTOR_EXTRA, TORQUE_WORDS,
    ENGINE_CORE, ENGINE_EXTRA, RPM_WORDS,
];

fn in_vocab(w: &str) -> bool {
    VOCAB.iter().any(|set| set.contains(&w))
}

/// Unit suffixes of plain headers (`speed_kmh`, `time_s`): single words ...
const SUFFIX_UNITS: &[&str] = &[
    "s", "sec", "ms", "min", "h", "hr", "mps", "nm", "rpm", "kmh", "kph", "kmph", "mph", "pct", "percent", "m", "ft", "c", "f", "k", "degc", "degf", "w", "kw", "v", "a",
    "gps", "ccps", "mlps", "lph", "kgph", "gph",
];
/// ... and word pairs (`speed_km_h`).
const SUFFIX_PAIRS: &[(&str, &str, &str)] = &[
    ("m", "s", "m/s"),
    ("km", "h", "km/h"),
    ("mi", "h", "mi/h"),
    ("g", "s", "g/s"),
    ("cc", "s", "cc/s"),
    ("ml", "s", "ml/s"),
    ("cm3", "s", "cm3/s"),
    ("l", "h", "l/h"),
    ("kg", "h", "kg/h"),
    ("gal", "h", "gal/h"),
    ("deg", "c", "degc"),
    ("deg", "f", "degf"),
    ("rad", "s", "rad/s"),
];

/// Lower-case words of a name; a word made of two known words
/// (`FuelFlow`, `VehSpd`, `AmbTemp`) is split into them.
fn words_of(name: &str) -> Vec<String> {
    let mut s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    s = s.replace("stateofcharge", "soc").replace("state_of_charge", "soc");
    let mut out = Vec::new();
    for w in s.split('_').filter(|w| !w.is_empty()) {
        if !in_vocab(w) && w.len() >= 4 {
            if let Some(i) = (2..=w.len() - 2).find(|&i| in_vocab(&w[..i]) && in_vocab(&w[i..])) {
                out.push(w[..i].to_string());
                out.push(w[i..].to_string());
                continue;
            }
        }
        out.push(w.to_string());
    }
    out
}

/// A header's name words and its unit key (`None`: no unit given; `Some("")`
/// cannot happen), with the unit text as written for messages.
fn split_header(h: &str) -> (Vec<String>, Option<(String, String)>) {
    // Bracketed groups: `[..]` or `(..)`, closed by either bracket (the TUM
    // files have `max. SoC [%)`) or by the end.
    let mut outside = String::with_capacity(h.len());
    let mut groups: Vec<String> = Vec::new();
    let mut cur: Option<String> = None;
    for c in h.chars() {
        match (&mut cur, c) {
            (None, '[' | '(') => cur = Some(String::new()),
            (Some(g), ']' | ')') => {
                groups.push(std::mem::take(g));
                cur = None;
            }
            (Some(g), c) => g.push(c),
            (None, c) => outside.push(c),
        }
    }
    if let Some(g) = cur {
        groups.push(g);
    }
    let mut unit: Option<(String, String)> = None;
    let mut rest_groups = Vec::new();
    for g in &groups {
        let key = unit_key(g);
        if unit.is_none() && is_unit_key(&key) {
            unit = Some((key, g.trim().to_string()));
        } else {
            rest_groups.push(g.as_str());
        }
    }
    if unit.is_none() {
        // No group is a known unit: the last one is taken as an (unknown)
        // unit, so that `Speed [furlong/h]` is reported, not silently ignored.
        if let Some(last) = rest_groups.pop() {
            let key = unit_key(last);
            if !key.is_empty() {
                unit = Some((key, last.trim().to_string()));
            }
        }
    }
    for g in rest_groups {
        outside.push('_');
        outside.push_str(g);
    }
    let mut words = words_of(&outside);
    if groups.is_empty() && words.len() >= 2 {
        let n = words.len();
        if n >= 3 {
            if let Some((_, _, key)) = SUFFIX_PAIRS.iter().find(|(a, b, _)| words[n - 2] == *a && words[n - 1] == *b) {
                let text = format!("{}_{}", words[n - 2], words[n - 1]);
                words.truncate(n - 2);
                return (words, Some((key.to_string(), text)));
            }
        }
        if SUFFIX_UNITS.contains(&words[n - 1].as_str()) {
            let w = words.pop().unwrap_or_default();
            return (words, Some((w.clone(), w)));
        }
    }
    (words, unit)
}

/// The quantity named by `words` (the unit decides between battery voltage,
/// current and power when the name says only `battery`).
fn quantity_of(words: &[String], unit_key: Option<&str>) -> Option<Q> {
    if words.is_empty() {
        return None;
    }
    let has = |set: &[&str]| words.iter().any(|w| set.contains(&w.as_str()));
    let only = |sets: &[&[&str]]| words.iter().all(|w| COMMON.contains(&w.as_str()) || sets.iter().any(|s| s.contains(&w.as_str())));
    if has(SOC_CORE) && only(&[SOC_CORE, SOC_EXTRA]) {
        return Some(Q::Soc);
    }
    if has(FUEL_CORE) && only(&[FUEL_CORE, FUEL_EXTRA]) {
        return Some(Q::Fuel);
    }
    if has(BATT_CORE) {
        if !only(&[BATT_CORE, BATT_EXTRA, BATT_POWER, BATT_VOLT, BATT_CURR]) {
            return None;
        }
        return match (has(BATT_POWER), has(BATT_VOLT), has(BATT_CURR)) {
            (true, false, false) => Some(Q::BatteryPower),
            (false, true, false) => Some(Q::BatteryVoltage),
            (false, false, true) => Some(Q::BatteryCurrent),
            (false, false, false) => {
                let key = unit_key?;
                [Q::BatteryPower, Q::BatteryVoltage, Q::BatteryCurrent].into_iter().find(|&q| conv_for(q, key).is_some())
            }
            _ => None,
        };
    }
    // A motor's torque only: an engine's or a wheel's is not the motor shaft.
    if has(MOTOR_CORE) && has(TORQUE_WORDS) && only(&[MOTOR_CORE, MOTOR_EXTRA, TORQUE_WORDS]) {
        return Some(Q::MotorTorque);
    }
    // An engine's speed (`Engine Speed [rpm]`, `EngineRPM`, `eng_spd_rpm`),
    // or a bare `RPM` (how OBD loggers name it); a motor's speed is not one.
    let rpm_unit = unit_key.is_some_and(|k| conv_for(Q::EngineSpeed, k).is_some());
    if (has(ENGINE_CORE) && (has(SPEED_CORE) || has(RPM_WORDS) || rpm_unit) && only(&[ENGINE_CORE, ENGINE_EXTRA, SPEED_CORE, RPM_WORDS]))
        || (has(RPM_WORDS) && only(&[RPM_WORDS, ENGINE_EXTRA]))
    {
        return Some(Q::EngineSpeed);
    }
    if has(TIME_CORE) && only(&[TIME_CORE, TIME_EXTRA]) {
        return Some(Q::Time);
    }
    if has(SPEED_CORE) && only(&[SPEED_CORE, SPEED_EXTRA]) {
        return Some(Q::Speed);
    }
    if has(GRADE_CORE) && only(&[GRADE_CORE, GRADE_EXTRA]) {
        return Some(Q::Grade);
    }
    if has(ELEV_CORE) && only(&[ELEV_CORE, ELEV_EXTRA]) {
        return Some(Q::Elevation);
    }
    if (has(AMB_CORE) && only(&[AMB_CORE, AMB_EXTRA])) || (has(TEMP_WORDS) && only(&[TEMP_WORDS, &["air"]])) {
        return Some(Q::Ambient);
    }
    None
}

/// What a header is.
#[derive(Debug, Clone, PartialEq)]
enum Class {
    Used(Q, Conv),
    /// A known quantity with a unit not understood (or none where one is needed).
    Rejected(String),
    Unknown,
}

fn classify(header: &str, notes: &mut Vec<String>) -> Class {
    let (words, unit) = split_header(header);
    let Some(q) = quantity_of(&words, unit.as_ref().map(|u| u.0.as_str())) else {
        return Class::Unknown;
    };
    match unit {
        Some((key, text)) => match conv_for(q, &key) {
            Some(c) => Class::Used(q, c),
            None => Class::Rejected(format!("column `{header}` looks like {} but its unit `{text}` is not understood (expected {}): ignored", q.name(), q.units())),
        },
        None => match default_conv(q) {
            Some((c, tell)) => {
                if tell {
                    notes.push(format!("column `{header}` gives no unit: {} taken as {}", q.name(), c.unit));
                }
                Class::Used(q, c)
            }
            None => Class::Rejected(format!("column `{header}` looks like {} but gives no unit (expected {}): ignored", q.name(), q.units())),
        },
    }
}

// ---------------------------------------------------------------------------
// Lines and cells

/// A cell as a finite number; with `comma_ok`, a decimal comma (`2,5`) is
/// read too. Returns the number and whether it had a decimal comma.
fn number(cell: &str, comma_ok: bool) -> Option<(f64, bool)> {
    let c = cell.trim();
    let c = c.strip_prefix('"').and_then(|c| c.strip_suffix('"')).map_or(c, str::trim);
    if let Ok(v) = c.parse::<f64>() {
        return v.is_finite().then_some((v, false));
    }
    if comma_ok && c.bytes().filter(|&b| b == b',').count() == 1 && !c.contains('.') {
        if let Ok(v) = c.replace(',', ".").parse::<f64>() {
            return v.is_finite().then_some((v, true));
        }
    }
    None
}

/// A cell for a message: at most 40 characters.
fn shown(cell: &str) -> String {
    let c = cell.trim();
    if c.chars().count() > 40 {
        format!("{}...", c.chars().take(40).collect::<String>())
    } else {
        c.to_string()
    }
}

// ---------------------------------------------------------------------------
// Parsing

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

/// A used column: its index in the row, header, quantity, conversion, values.
struct Slot {
    index: usize,
    header: String,
    q: Q,
    conv: Conv,
    values: Vec<f64>,
    /// Empty cells (an optional channel only): how many, and the first line.
    gaps: usize,
    first_gap_line: usize,
}

impl Q {
    /// Channels whose empty cells are filled from their neighbours (loggers
    /// drop slow channels in the last rows); elsewhere an empty cell is an error.
    fn may_have_gaps(self) -> bool {
        matches!(self, Q::Grade | Q::Elevation | Q::Ambient | Q::Soc)
    }
}

/// Fills the NaN gaps of a channel with the previous value (leading gaps with
/// the first value). `false` when the channel has no value at all.
fn fill_gaps(v: &mut [f64]) -> bool {
    let Some(first) = v.iter().copied().find(|x| !x.is_nan()) else {
        return false;
    };
    let mut last = first;
    for x in v.iter_mut() {
        if x.is_nan() {
            *x = last;
        } else {
            last = *x;
        }
    }
    true
}

fn parse_text(file: &str, text: &str, need: Needs) -> Result<MeasuredTrip> {
    if text.contains('\0') {
        return Err(Error::input(file, "the file contains NUL bytes: a binary file or UTF-16 text, not a CSV text file (save it as UTF-8 or Latin-1 CSV)"));
    }
    let mut name: Option<String> = None;
    let mut notes: Vec<String> = Vec::new();
    let mut ignored: Vec<String> = Vec::new();
    let mut header: Option<(usize, char, usize, Vec<String>)> = None; // line, separator, cells, headers
    let mut slots: Vec<Slot> = Vec::new();
    let mut lines_of_rows: Vec<usize> = Vec::new();
    let mut comma_rows = 0usize;
    let mut iso_times = 0usize;
    let mut cells: Vec<&str> = Vec::new();

    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim_start_matches('\u{feff}');
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(c) = trimmed.strip_prefix('#') {
            let c = c.trim();
            if c.len() >= 5 && c.is_char_boundary(5) && c[..5].eq_ignore_ascii_case("name:") && name.is_none() {
                name = Some(c[5..].trim().to_string());
            } else if c.len() >= 5 && c.is_char_boundary(5) && c[..5].eq_ignore_ascii_case("note:") && notes.len() < MAX_COMMENT_NOTES {
                // What was done to the file before (e.g. a pairing with a track), kept for the reader.
                notes.push(c[5..].trim().chars().take(300).collect());
            }
            continue;
        }
        match &header {
            None if trimmed.starts_with('<') => {
                let what = if text.contains("<gpx") { "a GPX track" } else { "XML" };
                return Err(Error::line(file, line_no, format!("this is {what}, not a CSV log: a track has no energy channel; give the log (CSV) of the same trip and the track with it (`--track` on the command line; in the page, choose or drop both files together)")));
            }
            None => {
                let sep = detect_separator(line).ok_or_else(|| {
                    Error::line(file, line_no, format!("the header `{}` has a single column; expected columns separated by `,`, `;` or tab, at least time and speed", shown(trimmed)))
                })?;
                split_cells(line, sep, &mut cells);
                let headers: Vec<String> = cells.iter().map(|c| unquote(c)).collect();
                slots = assign_columns(file, line_no, &headers, &mut notes, &mut ignored, need)?;
                header = Some((line_no, sep, headers.len(), headers));
            }
            Some((_, sep, n_cells, headers)) => {
                let sep = *sep;
                if trimmed.chars().all(|c| c == sep || c.is_whitespace()) {
                    continue; // a row of empty cells, as spreadsheets export
                }
                split_cells(line, sep, &mut cells);
                if cells.len() < *n_cells {
                    return Err(Error::line(file, line_no, format!("expected {n_cells} values as in the header, found {}", cells.len())));
                }
                if cells.len() > *n_cells && cells[*n_cells..].iter().any(|c| !c.trim().is_empty()) {
                    return Err(Error::line(file, line_no, format!("expected {n_cells} values as in the header, found {}", cells.len())));
                }
                if lines_of_rows.len() >= MAX_ROWS {
                    return Err(Error::line(file, line_no, format!("more than {MAX_ROWS} data rows; the limit is {MAX_ROWS}")));
                }
                let comma_ok = sep != ',';
                let mut had_comma = false;
                for s in slots.iter_mut() {
                    let cell = cells[s.index];
                    if s.q.may_have_gaps() && unquote(cell).is_empty() {
                        if s.gaps == 0 {
                            s.first_gap_line = line_no;
                        }
                        s.gaps += 1;
                        s.values.push(f64::NAN);
                        continue;
                    }
                    // A time cell may also be an ISO 8601 stamp (as loggers and GPX write them): seconds since 1970.
                    let iso = || (s.q == Q::Time).then(|| crate::gpx::parse_time(unquote(cell).trim())).flatten();
                    let Some((v, comma, is_iso)) = number(cell, comma_ok).map(|(v, c)| (v * s.conv.scale + s.conv.offset, c, false)).or_else(|| iso().map(|t| (t, false, true))) else {
                        let expected = if s.q == Q::Time { "a number or an ISO 8601 time (YYYY-MM-DDTHH:MM:SS[.fff][Z|±HH:MM])" } else { "a number" };
                        return Err(Error::line(file, line_no, format!("column `{}`: expected {expected}, got {:?}", headers[s.index], shown(&unquote(cell)))));
                    };
                    had_comma |= comma;
                    iso_times += usize::from(is_iso);
                    s.values.push(v);
                }
                if had_comma {
                    comma_rows += 1;
                }
                lines_of_rows.push(line_no);
            }
        }
    }
    let Some((hline, sep, _, _)) = header else {
        return Err(Error::input(file, "empty file: no header and no rows"));
    };
    if lines_of_rows.is_empty() {
        return Err(Error::line(file, hline, "a header but no data rows"));
    }
    if lines_of_rows.len() < 2 {
        return Err(Error::line(file, lines_of_rows[0], "only one data row; a trip needs at least two samples"));
    }
    if comma_rows > 0 {
        notes.push(format!("decimal commas: numbers such as `2,5` were read as 2.5 ({comma_rows} rows; the separator is `{}`)", if sep == '\t' { "tab".to_string() } else { sep.to_string() }));
    }

    let mut k = 0;
    while k < slots.len() {
        let s = &mut slots[k];
        if s.gaps > 0 {
            if fill_gaps(&mut s.values) {
                notes.push(format!(
                    "column `{}`: {} empty cells (the first on line {}) take the previous value",
                    s.header, s.gaps, s.first_gap_line
                ));
            } else {
                notes.push(format!("column `{}` is empty on every row: not used", s.header));
                ignored.push(slots.remove(k).header);
                continue;
            }
        }
        k += 1;
    }
    let columns: Vec<Column> = slots.iter().map(|s| Column { header: s.header.clone(), quantity: s.q.name().to_string(), unit: s.conv.unit.to_string() }).collect();
    let mut take = |q: Q| slots.iter_mut().find(|s| s.q == q).map(|s| (std::mem::take(&mut s.values), s.header.clone(), s.conv));

    // Time: strictly increasing, rebased.
    let (mut time_s, time_header, _) = take(Q::Time).ok_or_else(|| Error::input(file, "internal: no time column"))?;
    for k in 1..time_s.len() {
        if time_s[k] <= time_s[k - 1] {
            return Err(Error::line(
                file,
                lines_of_rows[k],
                format!("column `{time_header}`: time must increase, got {} s after {} s (line {})", show(time_s[k]), show(time_s[k - 1]), lines_of_rows[k - 1]),
            ));
        }
    }
    let t0 = time_s[0];
    for t in time_s.iter_mut() {
        *t -= t0;
    }
    let time_origin_s = if iso_times > 0 || t0 >= EPOCH_FROM_S { Some(t0) } else { None };
    if iso_times > 0 && iso_times < time_s.len() {
        notes.push(format!("column `{time_header}`: {iso_times} of {} cells are ISO 8601 times, the others numbers: all are taken as seconds since 1970", time_s.len()));
    }

    // Speed: small negative noise clamped.
    let (mut speed_mps, speed_header, speed_conv) = match take(Q::Speed) {
        Some(c) => c,
        None if !need.speed => (Vec::new(), String::new(), Conv { scale: 1.0, offset: 0.0, unit: "m/s", fuel: None }),
        None => return Err(Error::input(file, "internal: no speed column")),
    };
    let (mut clamped, mut lowest) = (0usize, 0.0f64);
    for (k, v) in speed_mps.iter_mut().enumerate() {
        if *v < 0.0 {
            if *v < -NEGATIVE_SPEED_NOISE_MPS {
                let raw = (*v - speed_conv.offset) / speed_conv.scale;
                return Err(Error::line(
                    file,
                    lines_of_rows[k],
                    format!(
                        "column `{speed_header}`: speed {} {} ({} m/s) is negative beyond logger noise (down to -{NEGATIVE_SPEED_NOISE_MPS} m/s is set to 0)",
                        show(raw),
                        speed_conv.unit,
                        show(*v)
                    ),
                ));
            }
            clamped += 1;
            lowest = lowest.min(*v);
            *v = 0.0;
        }
    }
    if clamped > 0 {
        notes.push(format!("{clamped} samples of slightly negative speed (down to {} m/s) were set to 0", show(lowest)));
    }

    let grade_pct = take(Q::Grade).map(|c| c.0);
    let elevation_m = take(Q::Elevation).map(|c| c.0);
    let ambient_c = take(Q::Ambient).map(|c| c.0);
    let soc_pct = take(Q::Soc).map(|c| c.0);
    let motor_torque_nm = take(Q::MotorTorque).map(|(mut tq, header, _)| {
        if !speed_mps.is_empty() {
            orient_motor_torque(&time_s, &speed_mps, &mut tq, &header, &mut notes);
        }
        tq
    });
    let engine_speed_rad_s = match take(Q::EngineSpeed) {
        Some((w, header, conv)) => {
            if let Some(k) = w.iter().position(|x| !(0.0..=crate::units::rad_per_s(MAX_ENGINE_SPEED_RPM)).contains(x)) {
                let raw = (w[k] - conv.offset) / conv.scale;
                return Err(Error::line(
                    file,
                    lines_of_rows[k],
                    format!("column `{header}`: engine speed {} {} is outside 0…{MAX_ENGINE_SPEED_RPM:.0} rpm", show(raw), conv.unit),
                ));
            }
            Some(w)
        }
        None => None,
    };
    let fuel = take(Q::Fuel).map(|(v, _, conv)| match conv.fuel {
        Some(FuelKind::Mass) => FuelChannel::MassGps(v),
        Some(FuelKind::Volume) => FuelChannel::VolumeCcps(v),
        _ => FuelChannel::PowerW(v),
    });

    // Without a speed (a log a GPX track completes) the sign is judged once
    // the track has given the speed (`crate::track`).
    let battery_power_w = if let Some((p, header, _)) = take(Q::BatteryPower) {
        if !speed_mps.is_empty() {
            check_battery_sign(&time_s, &speed_mps, &p, &header, &mut notes);
        }
        Some(p)
    } else {
        match (take(Q::BatteryVoltage), take(Q::BatteryCurrent)) {
            (Some((v, _, _)), Some((i, _, _))) => {
                let mut p: Vec<f64> = v.iter().zip(&i).map(|(v, i)| v * i).collect();
                if !speed_mps.is_empty() {
                    orient_battery_current(&time_s, &speed_mps, &mut p, &mut notes);
                }
                Some(p)
            }
            _ => None,
        }
    };

    let name = name.unwrap_or_else(|| {
        let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
        let ext = base.rsplit_once('.').map_or("", |(_, e)| e);
        super::route_name_from_file(file, ext)
    });
    Ok(MeasuredTrip { name, file: file.to_string(), time_s, time_origin_s, speed_mps, grade_pct, elevation_m, ambient_c, battery_power_w, fuel, soc_pct, motor_torque_nm, engine_speed_rad_s, columns, ignored, notes })
}

/// A motor torque logged negative while driving is turned round, with a
/// note: accelerating takes driving torque whatever the road's grade, so
/// the sign of Σ T·a over the moving samples tells the convention.
pub(crate) fn orient_motor_torque(time_s: &[f64], speed_mps: &[f64], tq: &mut [f64], header: &str, notes: &mut Vec<String>) {
    let mut s = 0.0;
    for k in 1..time_s.len().min(speed_mps.len()).min(tq.len()) {
        let dt = time_s[k] - time_s[k - 1];
        if dt > 0.0 && speed_mps[k] > 1.0 {
            s += tq[k] * (speed_mps[k] - speed_mps[k - 1]) / dt;
        }
    }
    if s < 0.0 {
        tq.iter_mut().for_each(|x| *x = -*x);
        notes.push(format!("column `{header}` is negative while accelerating: the motor torque is taken with the opposite sign (positive = driving)"));
    }
}

/// Classifies the headers and picks the columns to read: the first of each
/// quantity; checks that time, speed and an energy channel are there.
fn assign_columns(file: &str, line_no: usize, headers: &[String], notes: &mut Vec<String>, ignored: &mut Vec<String>, need: Needs) -> Result<Vec<Slot>> {
    let mut slots: Vec<Slot> = Vec::new();
    let mut rejected: Vec<String> = Vec::new();
    for (index, h) in headers.iter().enumerate() {
        if h.is_empty() {
            continue;
        }
        match classify(h, notes) {
            Class::Used(q, conv) => {
                if let Some(first) = slots.iter().find(|s| s.q == q) {
                    if q == Q::Fuel {
                        notes.push(format!(
                            "two fuel columns, `{}` and `{h}`: only the first is used (if they are separate injectors, add them into one column)",
                            first.header
                        ));
                    }
                    ignored.push(h.clone());
                } else {
                    slots.push(Slot { index, header: h.clone(), q, conv, values: Vec::new(), gaps: 0, first_gap_line: 0 });
                }
            }
            Class::Rejected(msg) => {
                notes.push(msg.clone());
                rejected.push(msg);
                ignored.push(h.clone());
            }
            Class::Unknown => ignored.push(h.clone()),
        }
    }
    let has = |slots: &[Slot], q: Q| slots.iter().any(|s| s.q == q);
    let header_of = |slots: &[Slot], q: Q| slots.iter().find(|s| s.q == q).map(|s| s.header.clone()).unwrap_or_default();
    if has(&slots, Q::BatteryPower) {
        // A logged battery power wins over voltage × current.
        for q in [Q::BatteryVoltage, Q::BatteryCurrent] {
            if let Some(k) = slots.iter().position(|s| s.q == q) {
                let s = slots.remove(k);
                ignored.push(s.header);
            }
        }
    } else {
        match (has(&slots, Q::BatteryVoltage), has(&slots, Q::BatteryCurrent)) {
            (true, false) => {
                return Err(Error::line(file, line_no, format!(
                    "battery voltage `{}` but no battery current column (e.g. `battery_current_a`, `Battery Current [A]`): battery power is voltage × current and needs both, or give `battery_power_kw`",
                    header_of(&slots, Q::BatteryVoltage)
                )))
            }
            (false, true) => {
                return Err(Error::line(file, line_no, format!(
                    "battery current `{}` but no battery voltage column (e.g. `battery_voltage_v`, `Battery Voltage [V]`): battery power is voltage × current and needs both, or give `battery_power_kw`",
                    header_of(&slots, Q::BatteryCurrent)
                )))
            }
            _ => {}
        }
    }
    let has = |q: Q| has(&slots, q);
    let energy = has(Q::BatteryPower) || (has(Q::BatteryVoltage) && has(Q::BatteryCurrent)) || has(Q::Fuel);
    let mut missing = Vec::new();
    if !has(Q::Time) {
        missing.push("time (e.g. `time_s`, `Time [s]`)");
    }
    if !has(Q::Speed) && need.speed {
        missing.push("speed (e.g. `speed_mps`, `speed_kmh`, `speed_mph`, `Velocity [km/h]`; or pair the log with a GPX track of the trip)");
    }
    if !energy && need.energy {
        missing.push("an energy channel: battery power (`battery_power_kw`, `battery_power_w`), battery voltage and current (`battery_voltage_v` and `battery_current_a`, `Battery Voltage [V]` and `Battery Current [A]`) or fuel (`fuel_rate_gps`, `fuel_rate_ccps`, `fuel_power_kw`)");
    }
    if !missing.is_empty() {
        let found: Vec<String> = slots.iter().map(|s| format!("`{}` as {} [{}]", s.header, s.q.name(), s.conv.unit)).collect();
        let found = if found.is_empty() { "nothing usable".to_string() } else { found.join(", ") };
        let mut msg = format!("missing {}; found {found}", missing.join(", "));
        if !ignored.is_empty() {
            let shown: Vec<String> = ignored.iter().take(12).map(|h| format!("`{h}`")).collect();
            msg.push_str(&format!("; not used: {}{}", shown.join(", "), if ignored.len() > 12 { ", ..." } else { "" }));
        }
        for r in &rejected {
            msg.push_str("; ");
            msg.push_str(r);
        }
        return Err(Error::line(file, line_no, msg));
    }
    Ok(slots)
}

/// A battery power column that is negative while accelerating is probably
/// logged as positive = charge: said in a note (the column is used as it is).
pub(crate) fn check_battery_sign(time_s: &[f64], speed_mps: &[f64], p: &[f64], header: &str, notes: &mut Vec<String>) {
    let (pos, neg) = signs_while(p, &accelerating(time_s, speed_mps));
    if pos + neg >= SIGN_MIN_SAMPLES && neg > SIGN_MAJORITY * pos {
        notes.push(format!(
            "column `{header}` is negative on {neg} of {} accelerating samples; battery power is taken as positive = discharge: check the logger's sign convention",
            pos + neg
        ));
    }
}

/// Battery voltage × current: the current's sign convention is taken from
/// the samples accelerating hard (the battery discharges there), `p`
/// flipped when it says negative = discharge, and said in a note.
pub(crate) fn orient_battery_current(time_s: &[f64], speed_mps: &[f64], p: &mut [f64], notes: &mut Vec<String>) {
    let (pos, neg) = signs_while(p, &accelerating(time_s, speed_mps));
    if pos + neg < SIGN_MIN_SAMPLES {
        notes.push(format!("too few accelerating samples ({}) to tell the sign convention of the battery current: taken as positive = discharge", pos + neg));
    } else if neg > SIGN_MAJORITY * pos {
        for x in p.iter_mut() {
            *x = -*x;
        }
        notes.push(format!("battery current is negative while accelerating: taken as negative = discharge ({neg} of {} accelerating samples)", pos + neg));
    } else if pos > SIGN_MAJORITY * neg {
        notes.push(format!("battery current is positive while accelerating: taken as positive = discharge ({pos} of {} accelerating samples)", pos + neg));
    } else {
        notes.push(format!("the sign convention of the battery current is unclear (positive on {pos} of {} accelerating samples): taken as positive = discharge", pos + neg));
    }
}

/// Whether each sample accelerates (speed change over about ±0.5 s, or over
/// the neighbours on coarser logs) harder than 0.3 m/s² above 2 m/s.
fn accelerating(t: &[f64], v: &[f64]) -> Vec<bool> {
    let n = t.len().min(v.len());
    let mut out = vec![false; n];
    let (mut lo, mut hi) = (0usize, 0usize);
    for k in 0..n {
        while lo < k && t[k] - t[lo] > SIGN_HALF_WINDOW_S {
            lo += 1;
        }
        hi = hi.max(k);
        while hi + 1 < n && t[hi + 1] - t[k] <= SIGN_HALF_WINDOW_S {
            hi += 1;
        }
        let a = if lo == k { k.saturating_sub(1) } else { lo };
        let b = if hi == k { (k + 1).min(n - 1) } else { hi };
        if b > a && t[b] > t[a] {
            let acc = (v[b] - v[a]) / (t[b] - t[a]);
            out[k] = acc > SIGN_ACCEL_MPS2 && v[k] > SIGN_SPEED_MPS;
        }
    }
    out
}

/// How many accelerating samples have a positive and a negative value.
fn signs_while(p: &[f64], accel: &[bool]) -> (usize, usize) {
    let (mut pos, mut neg) = (0, 0);
    for (x, a) in p.iter().zip(accel) {
        if *a {
            if *x > 0.0 {
                pos += 1;
            } else if *x < 0.0 {
                neg += 1;
            }
        }
    }
    (pos, neg)
}

// ---------------------------------------------------------------------------
// Derived series

/// Running weighted sums for a least-squares line, relative to a reference
/// point (kept near the window so nothing cancels).
#[derive(Default)]
struct Sums {
    w: f64,
    x: f64,
    z: f64,
    xx: f64,
    xz: f64,
}

impl Sums {
    fn add(&mut self, w: f64, x: f64, z: f64, sign: f64) {
        let w = w * sign;
        self.w += w;
        self.x += w * x;
        self.z += w * z;
        self.xx += w * x * x;
        self.xz += w * x * z;
    }
    /// dz/dx, when the window holds weight over more than a millimetre.
    fn slope(&self) -> Option<f64> {
        if self.w <= 0.0 {
            return None;
        }
        let mx = self.x / self.w;
        let mz = self.z / self.w;
        let var = self.xx / self.w - mx * mx;
        let cov = self.xz / self.w - mx * mz;
        (var > 1e-6).then(|| cov / var)
    }
}

impl MeasuredTrip {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Distance along the trip at each sample, m (trapezoidal integral of speed).
    pub fn distance_m(&self) -> Vec<f64> {
        let n = self.time_s.len().min(self.speed_mps.len());
        let (t, v) = (&self.time_s, &self.speed_mps);
        let mut x = Vec::with_capacity(n);
        if n == 0 {
            return x;
        }
        x.push(0.0);
        for k in 1..n {
            x.push(x[k - 1] + 0.5 * (v[k - 1] + v[k]) * (t[k] - t[k - 1]));
        }
        x
    }

    /// The mean of the ambient column, °C, if the log has one: the model
    /// drives a trip at that day's road load (`glider::Glider::at_ambient`).
    pub fn mean_ambient_c(&self) -> Option<f64> {
        self.ambient_c.as_ref().map(|a| a.iter().sum::<f64>() / a.len().max(1) as f64).filter(|t| t.is_finite())
    }

    /// Grade at each sample, %: the grade column if present, else from
    /// elevation, smoothed over distance: the least-squares slope of elevation
    /// against distance within ±`window_m`/2 of each sample, each sample
    /// weighted by the distance it stands for (so a long stop, or a
    /// barometer drifting during it, does not count); where the car stands
    /// still the last moving value (before the first, the first). Elevation on
    /// real trips steps in whole metres, so use 100–200 m windows; a window
    /// that is not a positive number means [`DEFAULT_GRADE_WINDOW_M`]. Zeros
    /// if neither column is present. Clamped to ±30 %.
    pub fn grade_series_pct(&self, window_m: f64) -> Vec<f64> {
        let clamp = |g: f64| g.clamp(-GRADE_LIMIT_PCT, GRADE_LIMIT_PCT);
        if let Some(g) = &self.grade_pct {
            return g.iter().map(|&g| clamp(g)).collect();
        }
        let Some(z) = &self.elevation_m else {
            return vec![0.0; self.len()];
        };
        let x = self.distance_m();
        let n = x.len().min(z.len());
        let window_m = if window_m.is_finite() && window_m > 0.0 { window_m } else { DEFAULT_GRADE_WINDOW_M };
        let half = window_m / 2.0;
        // Weight: half the distance to each neighbour.
        let w: Vec<f64> = (0..n).map(|j| 0.5 * (x[(j + 1).min(n - 1)] - x[j.saturating_sub(1)])).collect();
        let mut out = vec![f64::NAN; n];
        let mut sums = Sums::default();
        let (mut lo, mut hi, mut reset_at) = (0usize, 0usize, 0usize);
        let (mut cx, mut cz) = (0.0, 0.0);
        let mut last: Option<f64> = None;
        let mut first: Option<f64> = None;
        for k in 0..n {
            while hi < n && x[hi] <= x[k] + half {
                sums.add(w[hi], x[hi] - cx, z[hi] - cz, 1.0);
                hi += 1;
            }
            while x[lo] < x[k] - half {
                sums.add(w[lo], x[lo] - cx, z[lo] - cz, -1.0);
                lo += 1;
            }
            if lo >= reset_at {
                // Every sample added since the last reset has left the window:
                // start afresh around here (amortised O(1) per sample).
                cx = x[k];
                cz = z[k];
                sums = Sums::default();
                for j in lo..hi {
                    sums.add(w[j], x[j] - cx, z[j] - cz, 1.0);
                }
                reset_at = hi;
            }
            let moving = self.speed_mps.get(k).is_some_and(|&v| v >= STANDING_MPS);
            if moving {
                if let Some(s) = sums.slope() {
                    let g = clamp(100.0 * s);
                    last = Some(g);
                    first.get_or_insert(g);
                }
            }
            if let Some(g) = last {
                out[k] = g;
            }
        }
        let fill = first.unwrap_or(0.0);
        for g in out.iter_mut() {
            if g.is_nan() {
                *g = fill;
            }
        }
        out
    }

    /// The trip as measured-trip CSV text that [`parse`] reads back to the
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
        out += &cols.iter().map(|c| c.0).collect::<Vec<_>>().join(",");
        out.push('\n');
        for k in 0..self.time_s.len() {
            let row: Vec<String> = cols.iter().map(|(_, v)| format!("{}", v.get(k).copied().unwrap_or(f64::NAN))).collect();
            out += &row.join(",");
            out.push('\n');
        }
        out
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    fn err(file: &str, text: &str) -> String {
        parse(file, text).unwrap_err().to_string()
    }

    fn approx(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// A 1 Hz trip: accelerate at 0.5 m/s² for 20 s, cruise, brake; the power
    /// follows the acceleration (plus a base load), so its sign is known.
    fn synthetic(sep: char, current_sign: f64) -> String {
        let mut s = format!("time_s{sep}speed_mps{sep}battery_voltage_v{sep}battery_current_a\n");
        for k in 0..60 {
            let v = if k <= 20 { 0.5 * k as f64 } else if k <= 40 { 10.0 } else { 10.0 - 0.5 * (k - 40) as f64 };
            let a = if (1..=20).contains(&k) { 0.5 } else if k > 40 { -0.5 } else { 0.0 };
            let p = 1500.0 * a * v + 500.0; // W
            let i = current_sign * p / 350.0;
            s.push_str(&format!("{k}{sep}{v}{sep}350{sep}{i}\n"));
        }
        s
    }

    #[test]
    fn plain_headers_and_units() {
        let t = parse("runs/trip1.csv", "time_s,speed_kmh,grade_pct,ambient_c,battery_power_kw,soc_pct\n0,0,1,20,1,90\n1,36,2,21,-2,89.5\n").unwrap();
        assert_eq!(t.name, "trip1");
        assert!(approx(t.speed_mps[1], 10.0, 1e-12));
        assert_eq!(t.grade_pct, Some(vec![1.0, 2.0]));
        assert_eq!(t.ambient_c, Some(vec![20.0, 21.0]));
        assert_eq!(t.battery_power_w, Some(vec![1000.0, -2000.0]));
        assert_eq!(t.soc_pct, Some(vec![90.0, 89.5]));
        assert!(t.ignored.is_empty());
        assert_eq!(t.columns[1], Column { header: "speed_kmh".into(), quantity: "speed".into(), unit: "km/h".into() });

        let t = parse("x.csv", "time_s,speed_kph,battery_power_w\n0,0,5\n1,18,5\n").unwrap();
        assert!(approx(t.speed_mps[1], 5.0, 1e-12));
        assert_eq!(t.battery_power_w, Some(vec![5.0, 5.0]));

        let t = parse("x.csv", "time_s,speed_mph,elevation_ft,ambient_f,fuel_rate_gps\n0,0,0,32,1\n1,10,100,212,2\n").unwrap();
        assert!(approx(t.speed_mps[1], 4.4704, 1e-12));
        assert!(approx(t.elevation_m.as_ref().unwrap()[1], 30.48, 1e-12));
        let amb = t.ambient_c.as_ref().unwrap();
        assert!(approx(amb[0], 0.0, 1e-12) && approx(amb[1], 100.0, 1e-12), "{amb:?}");
        assert_eq!(t.fuel, Some(FuelChannel::MassGps(vec![1.0, 2.0])));

        let t = parse("x.csv", "time_s,speed_mps,elevation_m,fuel_rate_ccps\n0,1,500,0.5\n1,2,501,0.7\n").unwrap();
        assert_eq!(t.fuel, Some(FuelChannel::VolumeCcps(vec![0.5, 0.7])));
        assert_eq!(t.elevation_m, Some(vec![500.0, 501.0]));
        let t = parse("x.csv", "time_s,speed_mps,fuel_flow_ccps\n0,1,0.5\n1,2,0.7\n").unwrap();
        assert_eq!(t.fuel, Some(FuelChannel::VolumeCcps(vec![0.5, 0.7])));
        let t = parse("x.csv", "time_s,speed_mps,fuel_power_kw\n0,1,20\n1,2,30\n").unwrap();
        assert_eq!(t.fuel, Some(FuelChannel::PowerW(vec![20e3, 30e3])));
        let t = parse("x.csv", "time_s,speed_mps,battery_voltage_v,battery_current_a\n0,1,300,10\n1,2,300,10\n").unwrap();
        assert_eq!(t.battery_power_w, Some(vec![3000.0, 3000.0]));
    }

    #[test]
    fn bracketed_headers_and_aliases() {
        let text = "Time [s],Velocity [km/h],Altitude [m],Outside Temp [°F],Battery SOC [%],Batt Pwr [kW]\n0,0,10,50,80,1\n1,72,11,59,79,2\n";
        let t = parse("b.csv", text).unwrap();
        assert!(approx(t.speed_mps[1], 20.0, 1e-12));
        assert_eq!(t.elevation_m, Some(vec![10.0, 11.0]));
        let amb = t.ambient_c.unwrap();
        assert!(approx(amb[0], 10.0, 1e-12) && approx(amb[1], 15.0, 1e-12));
        assert_eq!(t.soc_pct, Some(vec![80.0, 79.0]));
        assert_eq!(t.battery_power_w, Some(vec![1000.0, 2000.0]));

        let t = parse("d.txt", "Time[s],Eng_FuelFlow_Direct_DI[ccps],Dyno_Spd[mph]\n-0.0,0.0,0.0\n1.0,0.004,1.0\n").unwrap();
        assert_eq!(t.name, "d");
        assert_eq!(t.fuel, Some(FuelChannel::VolumeCcps(vec![0.0, 0.004])));
        assert!(approx(t.speed_mps[1], MPS_PER_MPH, 1e-15));
        assert_eq!(t.time_s, vec![0.0, 1.0]);

        // Other spellings: spd, vehicle speed in m/s, elevation, ambient in K, camelCase compounds.
        let t = parse("c.csv", "t [ms],VehSpd [m/s],GPS Elevation [ft],AmbTemp [K],FuelRate [g/s]\n0,1,0,273.15,1\n500,2,10,283.15,1\n").unwrap();
        assert_eq!(t.time_s, vec![0.0, 0.5]);
        assert_eq!(t.speed_mps, vec![1.0, 2.0]);
        assert!(approx(t.elevation_m.as_ref().unwrap()[1], 3.048, 1e-12));
        assert!(approx(t.ambient_c.as_ref().unwrap()[1], 10.0, 1e-9));
        let t = parse("c.csv", "elapsed_time_min,speed_km_h,slope_pct,temperature_degc,fuel_rate_l_h\n0,0,1,20,3.6\n1,36,1,20,3.6\n").unwrap();
        assert_eq!(t.time_s, vec![0.0, 60.0]);
        assert!(approx(t.speed_mps[1], 10.0, 1e-12));
        assert_eq!(t.grade_pct, Some(vec![1.0, 1.0]));
        assert_eq!(t.ambient_c, Some(vec![20.0, 20.0]));
        assert!(t.fuel.as_ref().unwrap().values().iter().all(|&f| approx(f, 1.0, 1e-12)));
        // A bare `speed` is m/s, with a note.
        let t = parse("c.csv", "time,speed,battery_power_w\n0,0,1\n1,3,1\n").unwrap();
        assert_eq!(t.speed_mps, vec![0.0, 3.0]);
        assert!(t.notes.iter().any(|n| n.contains("`speed` gives no unit") && n.contains("m/s")), "{:?}", t.notes);
    }

    #[test]
    fn degree_sign_in_any_encoding() {
        for deg in ["°", "Â°", "º", "\u{fffd}", "deg", " deg ", "˚"] {
            let text = format!("Time [s];Velocity [km/h];Ambient Temperature [{deg}C];Battery Power [kW]\n0;0;21.5;1\n1;10;22;1\n");
            let t = parse("a.csv", &text).unwrap();
            assert_eq!(t.ambient_c, Some(vec![21.5, 22.0]), "{deg}");
            assert_eq!(t.columns[2].unit, "°C");
        }
        // Latin-1 bytes: 0xB0 is the degree sign.
        let mut bytes = b"Time [s];Velocity [km/h];Ambient Temperature [".to_vec();
        bytes.push(0xB0);
        bytes.extend_from_slice(b"C];Battery Power [W]\n0;0;5;1\n1;1;6;1\n");
        let (text, latin1) = text_from_bytes(&bytes);
        assert!(latin1 && text.contains("[°C]"));
        let t = parse_bytes("a.csv", &bytes).unwrap();
        assert_eq!(t.ambient_c, Some(vec![5.0, 6.0]));
        assert!(t.notes[0].contains("Latin-1"), "{:?}", t.notes);
        let (text, latin1) = text_from_bytes("\u{feff}a,b".as_bytes());
        assert!(!latin1 && text == "a,b");
    }

    #[test]
    fn tum_headers_are_not_mistaken() {
        let head = "Time [s];Velocity [km/h];Elevation [m];Throttle [%];Motor Torque [Nm];Longitudinal Acceleration [m/s^2];Regenerative Braking Signal ;Battery Voltage [V];Battery Current [A];Battery Temperature [°C];max. Battery Temperature [°C];SoC [%];displayed SoC [%];min. SoC [%];max. SoC [%);Heating Power CAN [kW];Heating Power LIN [W];Requested Heating Power [W];AirCon Power [kW];Heater Signal;Heater Voltage [V];Heater Current [A];Ambient Temperature [°C];Ambient Temperature Sensor [°C];Coolant Volume Flow +500 [l/h];Cabin Temperature Sensor [°C];Temperature Vent right [°C] ";
        let n = head.split(';').count();
        let row = |t: f64, v: f64, i: f64| {
            let mut cells = vec!["1".to_string(); n];
            cells[0] = t.to_string();
            cells[1] = v.to_string();
            cells[7] = "380".into();
            cells[8] = i.to_string();
            cells[11] = "63.4".into();
            cells[12] = "72".into();
            cells[22] = "30".into();
            cells[23] = "31".into();
            cells.join(";")
        };
        let mut text = format!("{head}\n");
        for k in 0..30 {
            text.push_str(&row(k as f64 * 0.1, 10.0 + 3.6 * k as f64 * 0.1, -20.0));
            text.push('\n');
        }
        let t = parse("TripX.csv", &text).unwrap();
        let used: Vec<(&str, &str)> = t.columns.iter().map(|c| (c.header.as_str(), c.quantity.as_str())).collect();
        assert_eq!(
            used,
            vec![
                ("Time [s]", "time"),
                ("Velocity [km/h]", "speed"),
                ("Elevation [m]", "elevation"),
                ("Motor Torque [Nm]", "motor_torque"),
                ("Battery Voltage [V]", "battery_voltage"),
                ("Battery Current [A]", "battery_current"),
                ("SoC [%]", "soc"),
                ("Ambient Temperature [°C]", "ambient"),
            ]
        );
        for h in ["displayed SoC [%]", "Ambient Temperature Sensor [°C]", "Heating Power CAN [kW]", "AirCon Power [kW]", "Requested Heating Power [W]", "Heater Voltage [V]", "Heater Current [A]", "min. SoC [%]", "Battery Temperature [°C]", "Regenerative Braking Signal"] {
            assert!(t.ignored.iter().any(|i| i == h), "{h} not in {:?}", t.ignored);
        }
        assert_eq!(t.ignored.len(), n - 8);
        assert_eq!(t.soc_pct.as_ref().unwrap()[0], 63.4);
        assert_eq!(t.ambient_c.as_ref().unwrap()[0], 30.0);
        // Current negative while accelerating: flipped.
        assert!(t.battery_power_w.as_ref().unwrap().iter().all(|&p| approx(p, 7600.0, 1e-9)));
        assert!(t.notes.iter().any(|n| n.starts_with("battery current is negative while accelerating: taken as negative = discharge")), "{:?}", t.notes);
    }

    #[test]
    fn separators_and_decimal_commas() {
        for sep in [',', ';', '\t'] {
            let t = parse("s.csv", &synthetic(sep, 1.0)).unwrap();
            assert_eq!(t.len(), 60, "{sep:?}");
            assert!(t.notes.iter().all(|n| !n.contains("decimal")));
        }
        let t = parse("s.csv", "\"Time [s]\";\"Speed [km/h]\";\"Battery Power [kW]\"\n0;0,0;1,5\n0,5;3,6;-2\n").unwrap();
        assert_eq!(t.time_s, vec![0.0, 0.5]);
        assert!(approx(t.speed_mps[1], 1.0, 1e-12));
        assert_eq!(t.battery_power_w, Some(vec![1500.0, -2000.0]));
        assert!(t.notes.iter().any(|n| n.contains("decimal commas")), "{:?}", t.notes);
        let t = parse("s.csv", "time_s\tspeed_mps\tbattery_power_w\n0\t0,5\t1\n1\t1,5\t1\n").unwrap();
        assert_eq!(t.speed_mps, vec![0.5, 1.5]);
        // Quoted cells may hold the separator.
        let t = parse("s.csv", "time_s,speed_mps,note,battery_power_w\n0,0,\"a, b\",1\n1,1,\"c\",2\n").unwrap();
        assert_eq!(t.battery_power_w, Some(vec![1.0, 2.0]));
        assert_eq!(t.ignored, vec!["note".to_string()]);
        // With `,` a decimal comma is a cell count problem, not a number.
        let e = err("s.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,5,2\n");
        assert!(e.contains("line 3") && e.contains("expected 3 values"), "{e}");
    }

    #[test]
    fn comments_names_blank_lines_duplicates() {
        let text = "# logged by X\n# name: Morning run\n\ntime_s,speed_mps,speed_kmh,fuel_rate_gps,fuel_rate_ccps,Gear\n# a comment between rows\n0,0,0,1,2,D\n\n1,1,3.6,1,2,D\n,,,,,\n";
        let t = parse("dir\\f.csv", text).unwrap();
        assert_eq!(t.name, "Morning run");
        assert_eq!(t.len(), 2);
        assert_eq!(t.ignored, vec!["speed_kmh".to_string(), "fuel_rate_ccps".to_string(), "Gear".to_string()]);
        assert_eq!(t.fuel, Some(FuelChannel::MassGps(vec![1.0, 1.0])));
        assert!(t.notes.iter().any(|n| n.contains("two fuel columns")));
        let t = parse("dir\\f.csv", "time_s,speed_mps,battery_power_w\n5,0,1\n6,0,1\n").unwrap();
        assert_eq!(t.name, "f");
        assert_eq!(t.time_s, vec![0.0, 1.0]);
    }

    #[test]
    fn empty_cells_in_slow_channels_take_the_previous_value() {
        let t = parse("g.csv", "time_s;speed_mps;soc_pct;ambient_c;battery_power_w\n0;0;;20;1\n1;1;80;;1\n2;1;;;1\n").unwrap();
        assert_eq!(t.soc_pct, Some(vec![80.0; 3]));
        assert_eq!(t.ambient_c, Some(vec![20.0; 3]));
        assert!(t.notes.iter().any(|n| n == "column `soc_pct`: 2 empty cells (the first on line 2) take the previous value"), "{:?}", t.notes);
        let t = parse("g.csv", "time_s,speed_mps,elevation_m,battery_power_w\n0,0,,1\n1,1,,1\n").unwrap();
        assert_eq!(t.elevation_m, None);
        assert_eq!(t.ignored, vec!["elevation_m".to_string()]);
        assert!(t.columns.iter().all(|c| c.quantity != "elevation"));
        assert!(t.notes.iter().any(|n| n.contains("empty on every row")));
        let e = err("g.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,\n");
        assert_eq!(e, "g.csv: line 3: column `battery_power_w`: expected a number, got \"\"");
        let e = err("g.csv", "time_s,speed_mps,soc_pct,battery_power_w\n0,0,80,1\n1,1,x,1\n");
        assert!(e.starts_with("g.csv: line 3: column `soc_pct`: expected a number"), "{e}");
    }

    #[test]
    fn battery_power_wins_over_voltage_and_current() {
        let t = parse("p.csv", "time_s,speed_mps,battery_voltage_v,battery_power_kw\n0,0,300,1\n1,1,300,2\n").unwrap();
        assert_eq!(t.battery_power_w, Some(vec![1000.0, 2000.0]));
        assert_eq!(t.ignored, vec!["battery_voltage_v".to_string()]);
    }

    #[test]
    fn sign_detection_both_ways() {
        let pos = parse("s.csv", &synthetic(',', 1.0)).unwrap();
        let neg = parse("s.csv", &synthetic(',', -1.0)).unwrap();
        let (p, n) = (pos.battery_power_w.as_ref().unwrap(), neg.battery_power_w.as_ref().unwrap());
        for k in 0..p.len() {
            assert!(approx(p[k], n[k], 1e-9), "{k}: {} vs {}", p[k], n[k]);
        }
        assert!(p[5] > 0.0);
        assert!(pos.notes.iter().any(|n| n.contains("positive while accelerating")), "{:?}", pos.notes);
        assert!(neg.notes.iter().any(|n| n.contains("battery current is negative while accelerating: taken as negative = discharge")), "{:?}", neg.notes);
        // Standing still: nothing to tell by; the sign is kept, with a note.
        let t = parse("s.csv", "time_s,speed_mps,battery_voltage_v,battery_current_a\n0,0,300,-1\n1,0,300,-1\n2,0,300,-1\n").unwrap();
        assert_eq!(t.battery_power_w, Some(vec![-300.0; 3]));
        assert!(t.notes.iter().any(|n| n.contains("too few accelerating samples")), "{:?}", t.notes);
        // A logged battery power is never flipped, but a suspicious sign is noted.
        let text = synthetic(',', -1.0).replace("battery_voltage_v,battery_current_a", "x,battery_power_w");
        let t = parse("s.csv", &text).unwrap();
        assert!(t.battery_power_w.as_ref().unwrap()[5] < 0.0);
        assert!(t.notes.iter().any(|n| n.contains("check the logger's sign convention")), "{:?}", t.notes);
    }

    #[test]
    fn small_negative_speed_is_clamped() {
        let t = parse("n.csv", "time_s,speed_mps,battery_power_w\n0,-0.3,1\n1,2,1\n").unwrap();
        assert_eq!(t.speed_mps, vec![0.0, 2.0]);
        assert!(t.notes.iter().any(|n| n.contains("slightly negative")));
        let e = err("n.csv", "time_s,speed_kmh,battery_power_w\n0,0,1\n1,-3,1\n");
        assert!(e.starts_with("n.csv: line 3: column `speed_kmh`:") && e.contains("negative"), "{e}");
    }

    #[test]
    fn distance_is_trapezoidal() {
        let t = parse("d.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n2,10,1\n3,10,1\n").unwrap();
        assert_eq!(t.distance_m(), vec![0.0, 10.0, 20.0]);
    }

    #[test]
    fn grade_from_quantised_elevation() {
        // 10 m/s on a steady 5 % climb for 20 km, elevation logged in whole
        // metres, with a 60 s stop in the middle.
        let mut text = String::from("time_s,speed_mps,elevation_m,battery_power_w\n");
        let (mut x, mut v_prev) = (0.0f64, 10.0);
        for k in 0..2100 {
            let v = if (1000..1060).contains(&k) { 0.0 } else { 10.0 };
            if k > 0 {
                x += 0.5 * (v_prev + v);
            }
            text.push_str(&format!("{k},{v},{},1\n", (500.0 + 0.05 * x).floor()));
            v_prev = v;
        }
        let trip = parse("g.csv", &text).unwrap();
        let xs = trip.distance_m();
        let total = *xs.last().unwrap();
        for window in [100.0, 150.0, 200.0] {
            let g = trip.grade_series_pct(window);
            assert_eq!(g.len(), trip.len());
            for k in 0..g.len() {
                if xs[k] >= window && xs[k] <= total - window {
                    assert!(approx(g[k], 5.0, 0.3), "window {window}: sample {k} at {} m: {} %", xs[k], g[k]);
                }
            }
        }
        // Standing still: the last moving value.
        let g = trip.grade_series_pct(150.0);
        assert_eq!(g[1030], g[999]);
        // A grade column is used as given, clamped; neither gives zeros.
        let t = parse("g.csv", "time_s,speed_mps,grade_pct,battery_power_w\n0,1,2,1\n1,1,45,1\n").unwrap();
        assert_eq!(t.grade_series_pct(150.0), vec![2.0, 30.0]);
        let t = parse("g.csv", "time_s,speed_mps,battery_power_w\n0,1,1\n1,1,1\n").unwrap();
        assert_eq!(t.grade_series_pct(150.0), vec![0.0, 0.0]);
        // A steep, short ramp is clamped; a bad window falls back to the default.
        let t = parse("g.csv", "time_s,speed_mps,elevation_m,battery_power_w\n0,1,0,1\n1,1,1,1\n2,1,2,1\n").unwrap();
        assert_eq!(t.grade_series_pct(f64::NAN), vec![30.0; 3]);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,abc,1\n");
        assert_eq!(e, "b.csv: line 3: column `speed_mps`: expected a number, got \"abc\"");
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,NaN\n");
        assert_eq!(e, "b.csv: line 3: column `battery_power_w`: expected a number, got \"NaN\"");
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,inf\n");
        assert!(e.contains("line 3") && e.contains("`battery_power_w`") && e.contains("\"inf\""), "{e}");
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,,1\n");
        assert!(e.contains("line 3") && e.contains("got \"\""), "{e}");
        let e = err("b.csv", "time_s;speed_mps;battery_power_w\n0;0;1\n1;1\n");
        assert!(e.starts_with("b.csv: line 3:") && e.contains("expected 3 values"), "{e}");
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,1\n1,1,1\n");
        assert!(e.starts_with("b.csv: line 4: column `time_s`:") && e.contains("increase"), "{e}");
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n1,1,1\n0.5,1,1\n");
        assert!(e.starts_with("b.csv: line 4:") && e.contains("increase"), "{e}");
        let e = err("b.csv", "");
        assert!(e.contains("b.csv") && e.contains("empty"), "{e}");
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n");
        assert!(e.contains("line 1") && e.contains("no data rows"), "{e}");
        let e = err("b.csv", "time_s,speed_mps,battery_power_w\n0,0,1\n");
        assert!(e.contains("line 2") && e.contains("one data row"), "{e}");
        let e = err("b.csv", "time_s\n0\n");
        assert!(e.contains("line 1") && e.contains("single column"), "{e}");
        let e = err("b.csv", "a,b\0,c\n");
        assert!(e.contains("NUL"), "{e}");
    }

    #[test]
    fn missing_channels_are_listed() {
        let e = err("m.csv", "time_s,speed_mps,Heater Power [kW],motor_speed_rpm\n0,0,1,0\n");
        assert!(e.starts_with("m.csv: line 1: missing an energy channel"), "{e}");
        assert!(e.contains("`time_s` as time") && e.contains("`speed_mps` as speed") && e.contains("`Heater Power [kW]`") && e.contains("fuel_rate_gps"), "{e}");
        let e = err("m.csv", "Zeit,speed_mps,battery_power_w\n0,0,1\n");
        assert!(e.contains("missing time") && e.contains("`Zeit`"), "{e}");
        let e = err("m.csv", "time_s,Speed [furlong/h],battery_power_w\n0,0,1\n");
        assert!(e.contains("missing speed") && e.contains("unit `furlong/h` is not understood"), "{e}");
        let e = err("m.csv", "time_s,speed_mps,battery_power\n0,0,1\n");
        assert!(e.contains("missing an energy channel") && e.contains("`battery_power` looks like battery_power but gives no unit"), "{e}");
        let e = err("m.csv", "time_s,speed_mps,Battery Voltage [V]\n0,0,1\n");
        assert!(e.starts_with("m.csv: line 1:") && e.contains("no battery current column"), "{e}");
        let e = err("m.csv", "time_s,speed_mps,battery_current_a\n0,0,1\n");
        assert!(e.contains("no battery voltage column") && e.contains("`battery_current_a`"), "{e}");
    }

    #[test]
    fn limits() {
        let big = "x".repeat(MAX_FILE_BYTES + 1);
        assert!(err("l.csv", &big).contains("limit"));
        assert!(parse_bytes("l.csv", big.as_bytes()).unwrap_err().to_string().contains("limit"));
    }

    #[test]
    fn motor_torque_is_read_by_name_and_unit_and_oriented() {
        // The TU Munich header, N·m written out, lbf·ft, a suffix unit.
        for (h, scale) in [("Motor Torque [Nm]", 1.0), ("motor torque (N·m)", 1.0), ("EM_Trq [lbf·ft]", NM_PER_LBF_FT), ("motor_torque_nm", 1.0), ("MotorTorque", 1.0)] {
            let t = parse("q.csv", &format!("time_s,speed_mps,battery_power_kw,{h}\n0,0,1,0\n1,2,5,100\n2,4,5,100\n3,4,1,10\n")).unwrap();
            let tq = t.motor_torque_nm.as_ref().unwrap_or_else(|| panic!("{h}: {:?}", t.ignored));
            assert!(approx(tq[1], 100.0 * scale, 1e-9), "{h}: {tq:?}");
            assert!(t.columns.iter().any(|c| c.quantity == "motor_torque"), "{h}");
        }
        // An engine's or a wheel's torque is not the motor's; nor is the motor's speed.
        for h in ["Engine Torque [Nm]", "Wheel Torque [Nm]", "torque_nm", "Motor Speed [rpm]"] {
            let t = parse("q.csv", &format!("time_s,speed_mps,battery_power_kw,{h}\n0,0,1,0\n1,2,5,100\n")).unwrap();
            assert!(t.motor_torque_nm.is_none() && t.ignored.iter().any(|i| i == h), "{h}");
        }
        // Logged negative while accelerating: turned round, with a note.
        let t = parse("q.csv", "time_s,speed_mps,battery_power_kw,motor_torque_nm\n0,0,1,0\n1,2,5,-100\n2,4,5,-100\n3,4,1,-10\n4,2,-3,50\n").unwrap();
        assert_eq!(t.motor_torque_nm.as_deref(), Some(&[0.0, 100.0, 100.0, 10.0, -50.0][..]));
        assert!(t.notes.iter().any(|n| n.contains("opposite sign")), "{:?}", t.notes);
        // A unit that is not a torque's is refused by name.
        let t = parse("q.csv", "time_s,speed_mps,battery_power_kw,Motor Torque [kW]\n0,0,1,0\n1,2,5,100\n").unwrap();
        assert!(t.motor_torque_nm.is_none() && t.notes.iter().any(|n| n.contains("N·m or lbf·ft")), "{:?}", t.notes);
        // Written and read back; kept by a join of trips that all have it.
        let back = parse("q.csv", &t2().to_csv(&[])).unwrap();
        assert_eq!(back.motor_torque_nm, t2().motor_torque_nm);
        let j = MeasuredTrip::join(&[t2(), t2()]).unwrap();
        assert_eq!(j.motor_torque_nm.map(|v| v.len()), Some(2 * t2().len()));
        let mut without = t2();
        without.motor_torque_nm = None;
        let j = MeasuredTrip::join(&[t2(), without]).unwrap();
        assert!(j.motor_torque_nm.is_none() && j.notes.iter().any(|n| n.contains("motor torque left out")), "{:?}", j.notes);
    }

    #[test]
    fn engine_speed_is_read_by_name_and_unit() {
        let rad = crate::units::rad_per_s(1.0);
        // OBD and CAN spellings, rpm written several ways, rad/s, a bare `RPM`.
        for (h, scale) in [
            ("Engine Speed [rpm]", rad),
            ("engine_speed_rpm", rad),
            ("EngineRPM", rad),
            ("Eng_Spd [1/min]", rad),
            ("engine_rpm", rad),
            ("RPM", rad),
            ("OBD Engine RPM", rad),
            ("crankshaft speed [rad/s]", 1.0),
        ] {
            let t = parse("e.csv", &format!("time_s,speed_mps,fuel_rate_gps,{h}\n0,0,0.2,650\n1,2,1,1200\n2,4,1,1500\n")).unwrap();
            let w = t.engine_speed_rad_s.as_ref().unwrap_or_else(|| panic!("{h}: {:?} {:?}", t.ignored, t.notes));
            assert!(approx(w[1], 1200.0 * scale, 1e-9), "{h}: {w:?}");
            assert!(t.columns.iter().any(|c| c.quantity == "engine_speed"), "{h}");
        }
        // A motor's or a wheel's speed is not the engine's; the vehicle speed stays the speed.
        for h in ["Motor Speed [rpm]", "Wheel Speed [rpm]"] {
            let t = parse("e.csv", &format!("time_s,speed_mps,fuel_rate_gps,{h}\n0,0,0.2,650\n1,2,1,1200\n")).unwrap();
            assert!(t.engine_speed_rad_s.is_none() && t.ignored.iter().any(|i| i == h), "{h}");
        }
        // No unit: rpm, with a note; a unit that is not a speed's: refused by name.
        let t = parse("e.csv", "time_s,speed_mps,fuel_rate_gps,engine speed\n0,0,0.2,650\n1,2,1,1200\n").unwrap();
        assert!(approx(t.engine_speed_rad_s.as_ref().unwrap()[1], 1200.0 * rad, 1e-9));
        assert!(t.notes.iter().any(|n| n.contains("engine_speed taken as rpm")), "{:?}", t.notes);
        let t = parse("e.csv", "time_s,speed_mps,fuel_rate_gps,Engine Speed [km/h]\n0,0,0.2,650\n1,2,1,1200\n").unwrap();
        assert!(t.engine_speed_rad_s.is_none() && t.notes.iter().any(|n| n.contains("rpm (1/min) or rad/s")), "{:?}", t.notes);
        // Negative, or beyond any engine (a unit mistake): an error naming the line and the value.
        let e = err("e.csv", "time_s,speed_mps,fuel_rate_gps,engine_speed_rpm\n0,0,0.2,650\n1,2,1,-5\n");
        assert!(e.starts_with("e.csv: line 3:") && e.contains("engine speed -5 rpm") && e.contains("0…20000 rpm"), "{e}");
        let e = err("e.csv", "time_s,speed_mps,fuel_rate_gps,engine_speed_rpm\n0,0,0.2,650\n1,2,1,250000\n");
        assert!(e.starts_with("e.csv: line 3:"), "{e}");
        // Written and read back; kept by a join of trips that all have it.
        let e3 = || parse("e.csv", "time_s,speed_mps,fuel_rate_gps,engine_speed_rpm\n0,0,0.2,650\n1,2,1,1200\n2,4,1,1500\n3,4,0.8,1400\n").unwrap();
        let back = parse("e.csv", &e3().to_csv(&[])).unwrap();
        let (a, b) = (back.engine_speed_rad_s.unwrap(), e3().engine_speed_rad_s.unwrap());
        assert!(a.iter().zip(&b).all(|(x, y)| approx(*x, *y, 1e-9)), "{a:?} {b:?}");
        let j = MeasuredTrip::join(&[e3(), e3()]).unwrap();
        assert_eq!(j.engine_speed_rad_s.map(|v| v.len()), Some(2 * e3().len()));
        let mut without = e3();
        without.engine_speed_rad_s = None;
        let j = MeasuredTrip::join(&[e3(), without]).unwrap();
        assert!(j.engine_speed_rad_s.is_none() && j.notes.iter().any(|n| n.contains("engine speed left out")), "{:?}", j.notes);
    }

    fn t2() -> MeasuredTrip {
        parse("t2.csv", "time_s,speed_mps,battery_power_kw,motor_torque_nm\n0,0,1,0\n1,2,5,100\n2,4,5,100\n3,4,1,10\n4,2,-3,-50\n5,0,0.5,0\n").unwrap()
    }

    #[test]
    fn empty_trip_methods_do_not_panic() {
        let t = MeasuredTrip {
            name: String::new(),
            file: String::new(),
            time_s: vec![],
            time_origin_s: None,
            speed_mps: vec![],
            grade_pct: None,
            elevation_m: Some(vec![]),
            ambient_c: None,
            battery_power_w: None,
            fuel: None,
            soc_pct: None,
            motor_torque_nm: None,
            engine_speed_rad_s: None,
            columns: vec![],
            ignored: vec![],
            notes: vec![],
        };
        assert!(t.is_empty() && t.distance_m().is_empty() && t.grade_series_pct(100.0).is_empty());
    }

    #[test]
    fn joined_trips_follow_each_other_with_their_own_grades() {
        // Two climbs at 2 % on different hills: 100 m and 300 m up, 10 m/s.
        let climb = |name: &str, z0: f64, soc: bool| {
            let rows: Vec<String> = (0..=60).map(|k| format!("{k},10,{},{}{}", z0 + 0.2 * k as f64, 1000 + k, if soc { format!(",{}", 90 - k) } else { String::new() })).collect();
            let head = if soc { "time_s,speed_mps,elevation_m,battery_power_w,soc_pct" } else { "time_s,speed_mps,elevation_m,battery_power_w" };
            parse(&format!("{name}.csv"), &format!("{head}\n{}\n", rows.join("\n"))).unwrap()
        };
        let (a, b) = (climb("a", 100.0, true), climb("b", 300.0, false));
        let j = MeasuredTrip::join(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(j.name, "a + b");
        assert_eq!(j.file, "a.csv + b.csv");
        assert_eq!(j.len(), 122);
        // b's first sample comes JOIN_GAP_S after a's last; times increase strictly.
        assert_eq!(j.time_s[61], 60.0 + JOIN_GAP_S);
        assert!(j.time_s.windows(2).all(|w| w[1] > w[0]));
        // The grade is each trip's own (2 %), not the 200 m jump between them.
        let g = j.grade_pct.as_ref().unwrap();
        assert!(g.iter().all(|g| (g - 2.0).abs() < 1e-6), "{g:?}");
        assert!(j.elevation_m.is_none());
        assert_eq!(&j.battery_power_w.as_ref().unwrap()[61..], &b.battery_power_w.as_ref().unwrap()[..]);
        // SoC only a has: dropped, and said.
        assert!(j.soc_pct.is_none());
        assert!(j.notes.iter().any(|n| n == "SoC left out: b.csv has none"), "{:?}", j.notes);
        assert!(j.notes[0].contains("2 trips joined"), "{:?}", j.notes);
        // The CSV text reads back to the same samples.
        let back = parse("j.csv", &j.to_csv(&j.notes)).unwrap();
        assert_eq!((back.time_s.clone(), back.speed_mps.clone(), back.grade_pct.clone(), back.battery_power_w.clone()), (j.time_s.clone(), j.speed_mps.clone(), j.grade_pct.clone(), j.battery_power_w.clone()));
        // One trip is itself.
        assert_eq!(MeasuredTrip::join(&[a.clone()]).unwrap(), a);
        assert!(MeasuredTrip::join(&[]).is_err());
    }

    #[test]
    fn joined_trips_must_measure_the_same_channels() {
        let battery = parse("ev.csv", "time_s,speed_mps,battery_power_kw\n0,0,1\n1,1,2\n").unwrap();
        let grams = parse("car.csv", "time_s,speed_mps,fuel_rate_gps\n0,0,1\n1,1,2\n").unwrap();
        let ccs = parse("car2.csv", "time_s,speed_mps,fuel_rate_ccps\n0,0,1\n1,1,2\n").unwrap();
        let e = MeasuredTrip::join(&[battery.clone(), grams.clone()]).unwrap_err().to_string();
        assert!(e.contains("ev.csv: a battery channel; car.csv: no battery channel"), "{e}");
        let e = MeasuredTrip::join(&[grams.clone(), ccs]).unwrap_err().to_string();
        assert!(e.contains("car.csv: fuel in g/s; car2.csv: fuel in cm³/s"), "{e}");
        let j = MeasuredTrip::join(&[grams.clone(), grams]).unwrap();
        assert_eq!(j.fuel, Some(FuelChannel::MassGps(vec![1.0, 2.0, 1.0, 2.0])));
    }
}

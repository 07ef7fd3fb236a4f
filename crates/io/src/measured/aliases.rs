//! Column headers: the words and units each quantity is recognised by (an
//! allow-list, see the module doc) and the conversion of each unit.

use crate::units::{CM3_PER_L, L_PER_GAL, MPS_PER_KPH, MPS_PER_MPH, M_PER_FT, NM_PER_LBF_FT, S_PER_H};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Q {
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
    pub(super) fn name(self) -> &'static str {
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
    pub(super) fn units(self) -> &'static str {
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
pub(super) enum FuelKind {
    Mass,
    Volume,
    Power,
}

/// How raw values become the field's unit: `raw × scale + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Conv {
    pub(super) scale: f64,
    pub(super) offset: f64,
    pub(super) unit: &'static str,
    pub(super) fuel: Option<FuelKind>,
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
pub(super) enum Class {
    Used(Q, Conv),
    /// A known quantity with a unit not understood (or none where one is needed).
    Rejected(String),
    Unknown,
}

pub(super) fn classify(header: &str, notes: &mut Vec<String>) -> Class {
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

//! The CSV text to a trip: lines and cells, the header's columns, each
//! channel checked and converted.

use super::aliases::{classify, Class, Conv, FuelKind, Q};
use super::sign::{check_battery_sign, orient_battery_current, orient_motor_torque};
use super::*;
use crate::csv::{detect_separator, split_cells, unquote};
use crate::error::{show, Error, Result};

/// A cell as a finite number; with `comma_ok`, a decimal comma (`2,5`) is
/// read too. Returns the number and whether it had a decimal comma.
pub(super) fn number(cell: &str, comma_ok: bool) -> Option<(f64, bool)> {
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

pub(super) fn parse_text(file: &str, text: &str, need: Needs) -> Result<MeasuredTrip> {
    if text.contains('\0') {
        return Err(Error::input(file, "the file contains NUL bytes: a binary file or UTF-16 text, not a CSV text file (save it as UTF-8 or Latin-1 CSV)"));
    }
    let mut name: Option<String> = None;
    let mut notes: Vec<String> = Vec::new();
    let mut parts: (usize, Vec<usize>) = (0, Vec::new());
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
            } else if c.len() >= 6 && c.is_char_boundary(6) && c[..6].eq_ignore_ascii_case("parts:") {
                parts = (line_no, c[6..].split_whitespace().map(|x| x.parse::<usize>().map_err(|_| Error::line(file, line_no, format!("# parts: expected sample indices (whole numbers), got {x:?}")))).collect::<Result<Vec<_>>>()?);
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
                let headers: Vec<String> = cells.iter().map(|c| unquote(c).into_owned()).collect();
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
        crate::route_name_from_file(file, ext)
    });
    let (parts_line, parts) = parts;
    let increasing = parts.windows(2).all(|w| w[0] < w[1]);
    if !parts.is_empty() && (parts[0] != 0 || !increasing || parts.last().is_some_and(|&k| k >= time_s.len())) {
        return Err(Error::line(file, parts_line, format!("# parts: expected increasing sample indices from 0, each below the {} samples read", time_s.len())));
    }
    Ok(MeasuredTrip { name, file: file.to_string(), time_s, time_origin_s, speed_mps, grade_pct, elevation_m, ambient_c, battery_power_w, fuel, soc_pct, motor_torque_nm, engine_speed_rad_s, columns, ignored, notes, facts: Vec::new(), parts })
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

//! Route CSV files: the node form (`distance_m,speed_mps,grade_pct,idle_s`,
//! the thesis' form) and the time form (`time_s,speed_mps[,grade_pct]`, a
//! drive cycle). Columns are found by header name, with units in the name:
//! distance `_m`/`_km`/`_mi`/`_ft`, speed `_mps`/`_kph`(`_kmh`)/`_mph`, time
//! `_s`/`_min`, grade `_pct` or elevation `elevation_m`/`_ft` (the grade of a
//! segment is then its elevation change over its length). Lines starting with
//! `#` are comments; `# name: ...` names the route.

use crate::error::{Error, Result};
use crate::route::{Node, Route, MAX_NODES};
use crate::units::*;

/// Largest accepted file, bytes.
pub const MAX_FILE_BYTES: usize = 64 * 1024 * 1024;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Col {
    Distance(f64),
    Time(f64),
    Speed(f64),
    Grade,
    Elevation(f64),
    Idle,
    Ignored,
}

fn normalise(h: &str) -> String {
    let mut s: String = h.trim().trim_matches('"').to_ascii_lowercase().chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    while s.contains("__") {
        s = s.replace("__", "_");
    }
    s.trim_matches('_').to_string()
}

fn classify(h: &str) -> Option<Col> {
    let n = normalise(h);
    Some(match n.as_str() {
        "distance_m" | "distance" | "dist_m" | "x_m" => Col::Distance(1.0),
        "distance_km" | "dist_km" => Col::Distance(1000.0),
        "distance_mi" | "distance_miles" | "distance_mile" | "dist_mi" => Col::Distance(M_PER_MILE),
        "distance_ft" | "dist_ft" => Col::Distance(M_PER_FT),
        "time_s" | "time" | "t_s" | "time_sec" | "seconds" => Col::Time(1.0),
        "time_min" => Col::Time(60.0),
        "speed_mps" | "speed_m_s" | "speed" | "velocity_mps" | "v_mps" => Col::Speed(1.0),
        "speed_kph" | "speed_kmh" | "speed_km_h" | "velocity_kph" | "speed_kmph" => Col::Speed(MPS_PER_KPH),
        "speed_mph" | "velocity_mph" | "v_mph" => Col::Speed(MPS_PER_MPH),
        "grade_pct" | "grade" | "grade_percent" | "slope_pct" => Col::Grade,
        "elevation_m" | "elevation" | "altitude_m" | "ele_m" => Col::Elevation(1.0),
        "elevation_ft" | "altitude_ft" => Col::Elevation(M_PER_FT),
        "idle_s" | "idle" | "idle_time_s" | "stop_s" => Col::Idle,
        "name" | "note" | "comment" => Col::Ignored,
        _ => return None,
    })
}

/// Parses a route CSV in either form. `file` names the file in errors.
pub fn parse(file: &str, text: &str) -> Result<Route> {
    if text.len() > MAX_FILE_BYTES {
        return Err(Error::input(file, format!("file is {} bytes; the limit is {MAX_FILE_BYTES}", text.len())));
    }
    if text.contains('\0') {
        return Err(Error::input(file, "this is a binary file, not a CSV text file"));
    }
    let mut name: Option<String> = None;
    let mut header: Option<(usize, Vec<Col>)> = None;
    // The rows' values, a column per header column, and each row's line.
    let (mut columns, mut lines) = (Vec::<Vec<f64>>::new(), RowLines::default());
    let mut cells: Vec<&str> = Vec::new();
    for (i, raw) in crate::csv::lines(text).enumerate() {
        let line_no = i + 1;
        let line = crate::csv::trim(raw.strip_prefix('\u{feff}').unwrap_or(raw));
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            if let Some(n) = c.trim().strip_prefix("name:") {
                if name.is_none() {
                    name = Some(unquote(n.trim()));
                }
            }
            continue;
        }
        match &header {
            None => {
                let mut cols = Vec::new();
                let mut heads = Vec::new();
                crate::csv::split_cells(line, ',', &mut heads);
                for h in heads {
                    match classify(h) {
                        Some(c) => cols.push(c),
                        None => {
                            return Err(Error::line(file, line_no, format!(
                                "unknown column `{}`; expected a header such as `distance_m,speed_mps,grade_pct,idle_s` (nodes) or `time_s,speed_mps,grade_pct` (drive cycle); units may be km, mi, ft, kph, mph, and elevation_m may replace grade_pct", h.trim())))
                        }
                    }
                }
                // One row a line, at most: no reallocation while they are read.
                let rows = (memchr::memchr_iter(b'\n', text.as_bytes()).count() + 1).min(MAX_NODES);
                columns = cols.iter().map(|_| Vec::with_capacity(rows)).collect();
                header = Some((line_no, cols));
            }
            Some((_, cols)) => {
                if lines.len() >= MAX_NODES {
                    return Err(Error::line(file, line_no, format!("more than {MAX_NODES} rows")));
                }
                if plain_numbers(line, cols, &mut columns) {
                    lines.push(line_no);
                    continue;
                }
                // Read it cell by cell, with the errors.
                columns.iter_mut().for_each(|c| c.truncate(lines.len()));
                crate::csv::split_cells(line, ',', &mut cells);
                if cells.len() != cols.len() {
                    return Err(Error::line(file, line_no, format!("expected {} values, found {}", cols.len(), cells.len())));
                }
                for (k, c) in cells.iter().enumerate() {
                    if cols[k] == Col::Ignored {
                        columns[k].push(0.0);
                        continue;
                    }
                    let c = crate::csv::unquote(c);
                    let v: f64 = fast_float2::parse(c.as_ref()).map_err(|_| Error::line(file, line_no, format!("column {}: expected a number, got `{c}`", k + 1)))?;
                    if !v.is_finite() {
                        return Err(Error::line(file, line_no, format!("column {}: expected a finite number, got `{c}`", k + 1)));
                    }
                    columns[k].push(v);
                }
                lines.push(line_no);
            }
        }
    }
    let (hline, cols) = header.ok_or_else(|| Error::input(file, "empty file: no header and no rows"))?;
    if lines.is_empty() {
        return Err(Error::line(file, hline, "header but no data rows"));
    }
    let find = |pred: &dyn Fn(Col) -> bool| cols.iter().position(|c| pred(*c));
    let dist = find(&|c| matches!(c, Col::Distance(_)));
    let time = find(&|c| matches!(c, Col::Time(_)));
    let speed = find(&|c| matches!(c, Col::Speed(_))).ok_or_else(|| Error::line(file, hline, "no speed column (speed_mps, speed_kph or speed_mph)"))?;
    let grade = find(&|c| c == Col::Grade);
    let elev = find(&|c| matches!(c, Col::Elevation(_)));
    let idle = find(&|c| c == Col::Idle);
    if grade.is_some() && elev.is_some() {
        return Err(Error::line(file, hline, "give either grade or elevation, not both"));
    }
    let scale = |i: usize| match cols[i] {
        Col::Distance(s) | Col::Time(s) | Col::Speed(s) | Col::Elevation(s) => s,
        _ => 1.0,
    };
    let name = name.unwrap_or_else(|| super::route_name_from_file(file, "csv"));
    // A column in SI units, taken out of `columns`.
    let mut take = |c: usize| {
        let mut v = std::mem::take(&mut columns[c]);
        let s = scale(c);
        v.iter_mut().for_each(|x| *x *= s);
        v
    };
    let speed_mps = take(speed);
    for (k, v) in speed_mps.iter().enumerate() {
        if *v < 0.0 {
            return Err(Error::line(file, lines.line(k), format!("speed must not be negative, got {v} m/s")));
        }
    }
    match (dist, time) {
        (Some(d), None) => {
            let x = take(d);
            let elevation = elev.map(|e| (e, scale(e)));
            let grades = grade_column(&columns, grade, elevation, &x, file, &lines)?;
            let nodes: Vec<Node> = (0..lines.len())
                .map(|k| Node { distance_m: x[k], speed_mps: speed_mps[k], grade_pct: grades[k], idle_s: idle.map_or(0.0, |i| columns[i][k]) })
                .collect();
            let r = Route { name, nodes };
            r.validate(file, Some(&lines.all()))?;
            Ok(r)
        }
        (None, Some(t)) => {
            if idle.is_some() {
                return Err(Error::line(file, hline, "a drive cycle (time_s) has no idle column: standing still is rows with speed 0"));
            }
            let ts = take(t);
            for k in 1..ts.len() {
                if !(ts[k] > ts[k - 1]) {
                    return Err(Error::line(file, lines.line(k), format!("time must increase, got {} s after {} s", ts[k], ts[k - 1])));
                }
            }
            // Without a grade or elevation column the cycle is flat (no
            // grade column to build).
            let grades = if grade.is_none() && elev.is_none() {
                None
            } else {
                // Distance of each sample, for elevation -> grade.
                let mut x = vec![0.0; ts.len()];
                for k in 1..ts.len() {
                    x[k] = x[k - 1] + 0.5 * (speed_mps[k - 1] + speed_mps[k]) * (ts[k] - ts[k - 1]);
                }
                Some(grade_column(&columns, grade, elev.map(|e| (e, scale(e))), &x, file, &lines)?)
            };
            Route::from_cycle(name, &ts, &speed_mps, grades.as_deref()).map_err(|e| match e {
                Error::Input { message, .. } => Error::input(file, message),
                other => other,
            })
        }
        (Some(_), Some(_)) => Err(Error::line(file, hline, "give either a distance column (nodes) or a time column (drive cycle), not both")),
        (None, None) => Err(Error::line(file, hline, "no distance or time column: expected distance_m (nodes) or time_s (drive cycle)")),
    }
}

/// The values of a plain row (`number,number,…`: finite numbers only, no
/// quotes, spaces or text columns), parsed straight from the line's bytes
/// into `out`: the common row, without cutting it into cells first. False
/// for any other row (which `out` may then hold part of), which the caller
/// reads cell by cell; the numbers are the same either way (`parse` is
/// `parse_partial` that used the whole cell).
fn plain_numbers(line: &str, cols: &[Col], out: &mut [Vec<f64>]) -> bool {
    let mut b = line.as_bytes();
    for (k, c) in cols.iter().enumerate() {
        if *c == Col::Ignored {
            return false;
        }
        let Ok((v, used)) = fast_float2::parse_partial::<f64, _>(b) else { return false };
        if !v.is_finite() {
            return false;
        }
        out[k].push(v);
        b = &b[used..];
        match b.split_first() {
            Some((b',', rest)) if k + 1 < cols.len() => b = rest,
            None if k + 1 == cols.len() => {}
            _ => return false,
        }
    }
    true
}

/// The file line of each data row, kept as the rows where a run of
/// consecutive lines starts (blank and comment lines between rows are few):
/// a few bytes instead of a number per row.
#[derive(Default)]
struct RowLines {
    /// (row, its line) where each run starts.
    runs: Vec<(usize, usize)>,
    rows: usize,
}

impl RowLines {
    fn push(&mut self, line: usize) {
        match self.runs.last() {
            Some(&(r, l)) if l + (self.rows - r) == line => {}
            _ => self.runs.push((self.rows, line)),
        }
        self.rows += 1;
    }
    fn len(&self) -> usize {
        self.rows
    }
    fn is_empty(&self) -> bool {
        self.rows == 0
    }
    fn line(&self, row: usize) -> usize {
        let (r, l) = self.runs[self.runs.partition_point(|&(r, _)| r <= row) - 1];
        l + (row - r)
    }
    fn all(&self) -> Vec<usize> {
        (0..self.rows).map(|k| self.line(k)).collect()
    }
}

/// Grade per row: the grade column, or the elevation change to the next row
/// over the distance to it (the last row repeats the previous grade).
fn grade_column(columns: &[Vec<f64>], grade: Option<usize>, elev: Option<(usize, f64)>, x: &[f64], file: &str, lines: &RowLines) -> Result<Vec<f64>> {
    let n = lines.len();
    if let Some(g) = grade {
        return Ok(columns[g].clone());
    }
    let Some((e, s)) = elev else {
        return Ok(vec![0.0; n]);
    };
    let z: Vec<f64> = columns[e].iter().map(|v| v * s).collect();
    let mut out = vec![0.0; n];
    for k in 0..n.saturating_sub(1) {
        let dx = x[k + 1] - x[k];
        out[k] = if dx > 0.0 { (z[k + 1] - z[k]) / dx * 100.0 } else if z[k + 1] != z[k] {
            return Err(Error::line(file, lines.line(k + 1), "elevation changes over zero distance"));
        } else {
            0.0
        };
    }
    if n >= 2 {
        out[n - 1] = out[n - 2];
    }
    Ok(out)
}


/// A `# name:` value: `"…"` (with `\"` and `\\` escapes) keeps outer white
/// space, which a plain value loses to trimming.
fn unquote(v: &str) -> String {
    match v.strip_prefix('"').and_then(|x| x.strip_suffix('"')) {
        Some(inner) if v.len() >= 2 => {
            let mut out = String::with_capacity(inner.len());
            let mut chars = inner.chars();
            while let Some(c) = chars.next() {
                if c == '\\' {
                    if let Some(n) = chars.next() {
                        out.push(n);
                    }
                } else {
                    out.push(c);
                }
            }
            out
        }
        _ => v.to_string(),
    }
}

/// Writes a route in node form; `parse(write(r))` gives back `r`.
pub fn write(route: &Route) -> String {
    let mut s = String::with_capacity(route.nodes.len() * 40 + 64);
    s.push_str("# name: ");
    let name = route.name.replace(['\n', '\r'], " ");
    if name != name.trim() || name.starts_with('"') {
        s.push('"');
        s.push_str(&name.replace('\\', "\\\\").replace('"', "\\\""));
        s.push('"');
    } else {
        s.push_str(&name);
    }
    s.push('\n');
    s.push_str("distance_m,speed_mps,grade_pct,idle_s\n");
    for n in &route.nodes {
        // `{}` on f64 prints the shortest string that parses back exactly.
        s.push_str(&format!("{},{},{},{}\n", n.distance_m, n.speed_mps, n.grade_pct, n.idle_s));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_file_with_units_and_comments() {
        let r = parse("t.csv", "# name: Test\ndistance_mi,speed_mph,grade_pct,idle_s\n0,0,0,5\n1,30,1,0\n2,0,0,0\n").unwrap();
        assert_eq!(r.name, "Test");
        assert_eq!(r.nodes[0].idle_s, 5.0);
        assert!((r.nodes[1].distance_m - 1609.344).abs() < 1e-9);
        assert!((r.nodes[1].speed_mps - 13.4112).abs() < 1e-9);
    }

    #[test]
    fn time_file_becomes_nodes() {
        let r = parse("c.csv", "time_s,speed_kph\n0,0\n1,0\n2,36\n3,36\n4,0\n").unwrap();
        assert_eq!(r.nodes[0].idle_s, 1.0);
        assert!((r.total_distance_m() - 20.0).abs() < 1e-9);
        assert!((r.total_time_s() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn elevation_gives_grade() {
        let r = parse("e.csv", "distance_m,speed_mps,elevation_m\n0,0,100\n100,10,102\n200,0,102\n").unwrap();
        assert!((r.nodes[0].grade_pct - 2.0).abs() < 1e-12);
        assert!(r.nodes[1].grade_pct.abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("b.csv", "distance_m,speed_mps\n0,0\n10,abc\n").unwrap_err().to_string();
        assert!(e.starts_with("b.csv: line 3:") && e.contains("abc"), "{e}");
        let e = parse("b.csv", "distance_m,speed_furlongs\n").unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("speed_furlongs"), "{e}");
        let e = parse("b.csv", "").unwrap_err().to_string();
        assert!(e.contains("empty"), "{e}");
        let e = parse("b.csv", "distance_m,speed_mps\n0,0\n10,5\n5,5\n").unwrap_err().to_string();
        assert!(e.contains("line 4") && e.contains("decreases"), "{e}");
        let e = parse("b.csv", "distance_m,speed_mps\n0,0\n10,5\n20").unwrap_err().to_string();
        assert!(e.contains("line 4") && e.contains("expected 2 values"), "{e}");
        let e = parse("b.csv", "distance_m,speed_mps\n0,0\n10,-5\n").unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("negative"), "{e}");
        // A time far past any drive (found by fuzzing): its distance is refused, not simulated to inf.
        let e = parse("b.csv", "time_s,speed_mps\n0,0\n10,2\n6128e256,0.2\n").unwrap_err().to_string();
        assert!(e.contains("distance must be a number from"), "{e}");
    }

    #[test]
    fn write_then_parse_is_identity() {
        let r = parse("t.csv", "distance_m,speed_mps,grade_pct,idle_s\n0,0,0.3,2.5\n12.345678901,7.1,-1.25,0\n30,0,0,0\n").unwrap();
        let back = parse("t.csv", &write(&r)).unwrap();
        assert_eq!(r, back);
    }
}

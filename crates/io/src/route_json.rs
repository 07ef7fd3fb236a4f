//! The project's own route JSON:
//!
//! ```json
//! {
//!   "format": "ecoroute-route",
//!   "version": 1,
//!   "name": "Hill loop",
//!   "nodes": [
//!     {"distance_m": 0, "speed_mps": 0, "grade_pct": 1.5, "idle_s": 5},
//!     {"distance_m": 120.5, "speed_mps": 11.2, "grade_pct": 0, "idle_s": 0}
//!   ]
//! }
//! ```
//!
//! Units are in the field names (SI, as inside the model). Unknown fields are
//! errors; `name` defaults to the file stem, and a node's `grade_pct` and
//! `idle_s` default to 0 (so hand-written files stay short). The route is
//! validated (`Route::validate`): errors name the file and the line/column
//! for JSON problems, or the node (1-based) for bad values.
//!
//! [`write`] prints one node per line, each number in Rust's shortest form
//! that reads back to the same `f64`, so `parse(write(r)) == r` (serde_json's
//! `float_roundtrip` feature, enabled in Cargo.toml, makes its parser exact).

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::route::{Node, Route};

/// The `format` value of a route JSON file.
pub const FORMAT: &str = "ecoroute-route";
/// The `version` this build reads and writes.
pub const VERSION: u64 = 1;
/// Largest accepted file, bytes (about 2 million nodes).
pub const MAX_FILE_BYTES: usize = 256 * 1024 * 1024;

/// Just enough to tell what the file is before reading it strictly.
#[derive(Deserialize)]
struct Probe {
    #[serde(default)]
    format: Option<serde_json::Value>,
    #[serde(default)]
    version: Option<serde_json::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDe {
    #[allow(dead_code)]
    format: String,
    #[allow(dead_code)]
    version: u64,
    #[serde(default)]
    name: Option<String>,
    nodes: Vec<NodeDe>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NodeDe {
    distance_m: f64,
    speed_mps: f64,
    #[serde(default)]
    grade_pct: f64,
    #[serde(default)]
    idle_s: f64,
}

fn json_error(file: &str, e: &serde_json::Error) -> Error {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let msg = full.strip_suffix(&suffix).unwrap_or(&full);
    if e.line() == 0 {
        Error::input(file, msg.to_string())
    } else {
        Error::line(file, e.line(), format!("column {}: {msg}", e.column()))
    }
}


/// Reads a route JSON. `file` names the file in errors and names the route
/// when it has no `name`.
pub fn parse(file: &str, text: &str) -> Result<Route> {
    if text.len() > MAX_FILE_BYTES {
        return Err(Error::input(file, format!("file is {} bytes; the limit for route JSON is {MAX_FILE_BYTES}", text.len())));
    }
    if text.trim_start_matches('\u{feff}').trim().is_empty() {
        return Err(Error::input(file, "empty file: expected a route JSON object {\"format\": \"ecoroute-route\", \"version\": 1, \"nodes\": [...]}"));
    }
    let text = text.trim_start_matches('\u{feff}');
    if !text.trim_start().starts_with('{') {
        let lead = text.len() - text.trim_start().len();
        return Err(Error::line(file, text[..lead].matches('\n').count() + 1, "expected a JSON object {\"format\": \"ecoroute-route\", \"version\": 1, \"nodes\": [...]}"));
    }
    let probe: Probe = serde_json::from_str(text).map_err(|e| json_error(file, &e))?;
    match &probe.format {
        Some(serde_json::Value::String(f)) if f == FORMAT => {}
        Some(other) => return Err(Error::field(file, "format", format!("is {other}, expected \"{FORMAT}\": this is not an ecoroute route file"))),
        None => return Err(Error::field(file, "format", format!("missing: a route JSON starts with {{\"format\": \"{FORMAT}\", \"version\": {VERSION}, ...}}"))),
    }
    match &probe.version {
        Some(v) if v.as_u64() == Some(VERSION) => {}
        Some(v) => return Err(Error::field(file, "version", format!("{v} is not supported: this build reads version {VERSION}"))),
        None => return Err(Error::field(file, "version", format!("missing: expected \"version\": {VERSION}"))),
    }
    let de: FileDe = serde_json::from_str(text).map_err(|e| json_error(file, &e))?;
    let nodes: Vec<Node> = de.nodes.into_iter().map(|n| Node { distance_m: n.distance_m, speed_mps: n.speed_mps, grade_pct: n.grade_pct, idle_s: n.idle_s }).collect();
    let route = Route { name: de.name.unwrap_or_else(|| super::route_name_from_file(file, "json")), nodes };
    route.validate(file, None)?;
    Ok(route)
}

/// Writes a route JSON; `parse(write(r))` gives back `r` (for any route that
/// passes `Route::validate`; non-finite numbers are written as `null`, which
/// `parse` refuses).
pub fn write(route: &Route) -> String {
    let mut s = String::with_capacity(route.nodes.len() * 80 + 128);
    let name = serde_json::to_string(&route.name).unwrap_or_else(|_| "\"\"".into());
    s.push_str(&format!("{{\n  \"format\": \"{FORMAT}\",\n  \"version\": {VERSION},\n  \"name\": {name},\n  \"nodes\": [\n"));
    for (i, n) in route.nodes.iter().enumerate() {
        s.push_str(&format!(
            "    {{\"distance_m\": {}, \"speed_mps\": {}, \"grade_pct\": {}, \"idle_s\": {}}}{}\n",
            number(n.distance_m),
            number(n.speed_mps),
            number(n.grade_pct),
            number(n.idle_s),
            if i + 1 < route.nodes.len() { "," } else { "" }
        ));
    }
    s.push_str("  ]\n}\n");
    s
}

/// `{}` on f64 prints the shortest decimal that parses back exactly (never
/// with an exponent, which JSON allows but does not need).
fn number(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(x: f64, v: f64, g: f64, idle: f64) -> Node {
        Node { distance_m: x, speed_mps: v, grade_pct: g, idle_s: idle }
    }

    #[test]
    fn fixture_reads() {
        let r = parse("tests/fixtures/route.json", include_str!("../../../tests/fixtures/route.json")).unwrap();
        assert_eq!(r.name, "Short errand");
        assert_eq!(r.nodes.len(), 8);
        assert_eq!(r.nodes[0], node(0.0, 0.0, 0.0, 10.0));
        assert_eq!(r.nodes[3].idle_s, 25.0);
        assert_eq!(r.nodes[2].grade_pct, 0.0); // defaulted
        assert_eq!(parse("r.json", &write(&r)).unwrap(), r);
    }

    #[test]
    fn write_then_parse_is_identity_for_awkward_numbers() {
        let awkward: [f64; 10] = [0.1 + 0.2, 1234.5678901234567, 1e-7, 3000.0000000000005, 2.0 / 3.0, 99.99999999999999, 5e-324, 1e300, -0.0, -12.345678901234567];
        let mut nodes = vec![node(0.0, 0.0, 0.0, 3.25)];
        let mut x = 0.0;
        for &a in &awkward {
            x += (a.abs() % 100.0).max(1e-3) + 1.0 / 3.0;
            nodes.push(node(x, (a.abs() % 90.0) + 0.1, a % 50.0, 0.0));
        }
        nodes.push(node(x + 7.0, 0.0, 0.0, 0.0));
        let r = Route::new("Awk\"ward\nname", nodes).unwrap();
        let text = write(&r);
        assert_eq!(parse("a.json", &text).unwrap(), r, "{text}");
        // Many full-precision values, as a GPX track produces.
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut nodes = vec![node(0.0, 0.0, 0.0, 0.0)];
        let mut x = 0.0;
        for k in 0..50_000 {
            x += next() * 10f64.powi(k % 6 - 2) + 1e-3;
            nodes.push(node(x, next() * 99.0 + 0.01, (next() - 0.5) * 10f64.powi(k % 4 - 2), 0.0));
        }
        nodes.push(node(x + 1.0, 0.0, 0.0, next() * 100.0));
        let r = Route::new("many", nodes).unwrap();
        let back = parse("m.json", &write(&r)).unwrap();
        let bad = r.nodes.iter().zip(&back.nodes).filter(|(a, b)| a != b).count();
        assert_eq!(bad, 0, "{bad} nodes differ");
    }

    #[test]
    fn gpx_route_round_trips() {
        let g = crate::gpx::parse("hill_loop.gpx", include_str!("../../../tests/fixtures/hill_loop.gpx")).unwrap();
        let text = write(&g.route);
        let back = parse("hill_loop.json", &text).unwrap();
        assert_eq!(back.name, g.route.name);
        for (i, (a, b)) in g.route.nodes.iter().zip(&back.nodes).enumerate() {
            assert_eq!(a, b, "node {i}: {}", text.lines().nth(5 + i).unwrap_or(""));
        }
        assert_eq!(back, g.route);
    }

    #[test]
    fn errors_name_the_file_and_place() {
        let e = parse("b.json", "").unwrap_err().to_string();
        assert!(e.starts_with("b.json: empty file"), "{e}");
        let e = parse("b.json", "{\"format\": \"ecoroute-route\",\n \"version\": 1,\n \"nodes\": [\n  {\"distance_m\": 0, \"speed_mps\": 0},\n  {\"distance_m\": 10, \"speed_mps\": 5, \"speed_kph\": 18}\n ]}").unwrap_err().to_string();
        assert!(e.starts_with("b.json: line 5: column ") && e.contains("unknown field `speed_kph`"), "{e}");
        let e = parse("b.json", "{\"format\": \"ecoroute-route\", \"version\": 1,\n \"nodes\": [{\"distance_m\": 0, \"speed_mps\": 0},]}").unwrap_err().to_string();
        assert!(e.starts_with("b.json: line 2: column "), "{e}");
        let e = parse("b.json", "{\"format\": \"ecoroute-route\", \"version\": 1, \"nodes\": [{\"distance_m\": \"ten\", \"speed_mps\": 0}]}").unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("invalid type"), "{e}");
        let e = parse("b.json", "{\"name\": \"x\", \"mass_kg\": 1500}").unwrap_err().to_string();
        assert!(e.contains("field `format`") && e.contains("missing"), "{e}");
        let e = parse("b.json", "{\"format\": \"ecoroute-vehicle\", \"version\": 1}").unwrap_err().to_string();
        assert!(e.contains("not an ecoroute route file"), "{e}");
        let e = parse("b.json", "{\"format\": \"ecoroute-route\", \"version\": 2, \"nodes\": []}").unwrap_err().to_string();
        assert!(e.contains("field `version`") && e.contains("2 is not supported"), "{e}");
        let e = parse("b.json", "[1, 2]").unwrap_err().to_string();
        assert!(e.contains("line 1"), "{e}");
        let e = parse(
            "b.json",
            "{\"format\": \"ecoroute-route\", \"version\": 1, \"nodes\": [{\"distance_m\": 0, \"speed_mps\": 0}, {\"distance_m\": 10, \"speed_mps\": 5}, {\"distance_m\": 5, \"speed_mps\": 5}]}",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("b.json: node 3: distance decreases"), "{e}");
    }

    #[test]
    fn name_defaults_to_the_file_stem() {
        let r = parse("dir/commute.json", "{\"format\": \"ecoroute-route\", \"version\": 1, \"nodes\": [{\"distance_m\": 0, \"speed_mps\": 0, \"idle_s\": 2}, {\"distance_m\": 50, \"speed_mps\": 10}]}").unwrap();
        assert_eq!(r.name, "commute");
        assert_eq!(r.nodes[0].idle_s, 2.0);
    }
}

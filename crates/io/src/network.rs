//! Road networks: the project's compact file (`ecoroute-network/1`, written
//! by `routes/tools/make_network.py`) and a RouteE Compass dataset (its
//! vertex and edge CSVs and the per-edge enumerated files). Text in, a
//! validated [`Network`] out; the command decompresses `.gz` files.
//!
//! Errors name the file, the line and the field.

use ecoroute_spec::network::{Edge, Network, Vertex};

use crate::csv::{split_cells, unquote};
use crate::error::{show, Error, Result};
use crate::units::MPS_PER_KPH;

/// The compact file's format tag.
pub const FORMAT: &str = "ecoroute-network/1";

/// The 1-based line of each top-level element of the array that follows
/// `"key":` in a JSON text (0 when the key is missing).
fn element_lines(text: &str, key: &str) -> Vec<usize> {
    let pat = format!("\"{key}\"");
    let Some(at) = text.find(&pat) else { return Vec::new() };
    let b = text.as_bytes();
    let Some(open) = text[at..].find('[').map(|o| at + o) else { return Vec::new() };
    let mut line = 1 + text[..open].bytes().filter(|&c| c == b'\n').count();
    let (mut depth, mut in_str, mut esc, mut lines, mut want) = (0usize, false, false, Vec::new(), true);
    for &c in &b[open + 1..] {
        if c == b'\n' {
            line += 1;
        }
        if in_str {
            match (esc, c) {
                (true, _) => esc = false,
                (false, b'\\') => esc = true,
                (false, b'"') => in_str = false,
                _ => {}
            }
            continue;
        }
        if want && depth == 0 && !c.is_ascii_whitespace() && c != b']' && c != b',' {
            lines.push(line);
            want = false;
        }
        match c {
            b'"' => in_str = true,
            b'[' | b'{' => depth += 1,
            b']' | b'}' if depth == 0 => break,
            b']' | b'}' => depth -= 1,
            b',' if depth == 0 => want = true,
            _ => {}
        }
    }
    lines
}

fn num(file: &str, line: usize, field: &str, v: &serde_json::Value) -> Result<f64> {
    v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| Error::line(file, line, format!("{field}: expected a number, got {v}")))
}

fn index(file: &str, line: usize, field: &str, v: &serde_json::Value) -> Result<usize> {
    v.as_u64().map(|x| x as usize).ok_or_else(|| Error::line(file, line, format!("{field}: expected a whole number from 0, got {v}")))
}

/// Reads the compact file. `file` names it in errors.
pub fn parse(file: &str, text: &str) -> Result<Network> {
    let doc: serde_json::Value = serde_json::from_str(text).map_err(|e| Error::line(file, e.line(), format!("not valid JSON: {e}")))?;
    let top = doc.as_object().ok_or_else(|| Error::input(file, "expected a JSON object"))?;
    let format = top.get("format").and_then(|f| f.as_str()).unwrap_or("");
    if format != FORMAT {
        return Err(Error::field(file, "format", format!("expected `{FORMAT}`, got `{format}`")));
    }
    let list = |key: &str| top.get(key).and_then(|v| v.as_array()).ok_or_else(|| Error::field(file, key, "expected an array"));
    let classes: Vec<String> = list("classes")?.iter().map(|c| c.as_str().map(str::to_string).ok_or_else(|| Error::field(file, "classes", "expected strings"))).collect::<Result<_>>()?;
    let vlines = element_lines(text, "vertices");
    let elines = element_lines(text, "edges");
    let line_of = |lines: &[usize], i: usize| lines.get(i).copied().unwrap_or(0);
    let mut vertices = Vec::new();
    for (i, v) in list("vertices")?.iter().enumerate() {
        let line = line_of(&vlines, i);
        let a = v.as_array().filter(|a| a.len() == 3).ok_or_else(|| Error::line(file, line, format!("vertex {i}: expected [lon, lat, stop]")))?;
        let stop = index(file, line, &format!("vertex {i}: stop"), &a[2])?;
        if stop > 1 {
            return Err(Error::line(file, line, format!("vertex {i}: stop: expected 0 or 1, got {stop}")));
        }
        let vx = Vertex { lon_deg: num(file, line, &format!("vertex {i}: lon"), &a[0])?, lat_deg: num(file, line, &format!("vertex {i}: lat"), &a[1])?, stop: stop == 1 };
        vertices.push(vx);
    }
    let mut edges = Vec::new();
    for (i, e) in list("edges")?.iter().enumerate() {
        let line = line_of(&elines, i);
        let a = e.as_array().filter(|a| a.len() == 9).ok_or_else(|| Error::line(file, line, format!("edge {i}: expected [from, to, length_m, speed_kph, grade, class, heading_start_deg, heading_end_deg, geometry]")))?;
        let fld = |k: usize, name: &str| num(file, line, &format!("edge {i}: {name}"), &a[k]);
        let steps = a[8].as_array().filter(|s| s.len() % 2 == 0).ok_or_else(|| Error::line(file, line, format!("edge {i}: geometry: expected an even number of micro-degree steps")))?;
        let from = index(file, line, &format!("edge {i}: from"), &a[0])?;
        let mut geometry = Vec::with_capacity(steps.len() / 2);
        if let Some(v) = vertices.get(from) {
            let (mut x, mut y) = ((v.lon_deg * 1e6).round() as i64, (v.lat_deg * 1e6).round() as i64);
            for s in steps.chunks(2) {
                let d = |c: &serde_json::Value| c.as_i64().ok_or_else(|| Error::line(file, line, format!("edge {i}: geometry: expected whole numbers, got {c}")));
                x += d(&s[0])?;
                y += d(&s[1])?;
                geometry.push([x as f64 * 1e-6, y as f64 * 1e-6]);
            }
        }
        edges.push(Edge {
            from,
            to: index(file, line, &format!("edge {i}: to"), &a[1])?,
            length_m: fld(2, "length_m")?,
            speed_mps: fld(3, "speed_kph")? * MPS_PER_KPH,
            grade_pct: fld(4, "grade")? * 100.0,
            class: index(file, line, &format!("edge {i}: class"), &a[5])?,
            heading_start_deg: fld(6, "heading_start_deg")?,
            heading_end_deg: fld(7, "heading_end_deg")?,
            geometry,
        });
    }
    let net = Network {
        name: top.get("name").and_then(|n| n.as_str()).unwrap_or(file).to_string(),
        attribution: top.get("attribution").and_then(|n| n.as_str()).unwrap_or("").to_string(),
        classes,
        vertices,
        edges,
    };
    validate_at_lines(&net, file, &vlines, &elines)?;
    Ok(net)
}

/// [`Network::validate`] with the element's line in the message.
fn validate_at_lines(net: &Network, file: &str, vlines: &[usize], elines: &[usize]) -> Result<()> {
    net.validate(file).map_err(|e| match e {
        Error::Field { field, message, .. } => {
            let (kind, rest) = field.split_once(' ').unwrap_or(("", ""));
            let i: usize = rest.split(':').next().and_then(|s| s.parse().ok()).unwrap_or(usize::MAX);
            let line = if kind == "vertex" { vlines.get(i) } else { elines.get(i) };
            match line {
                Some(&l) => Error::line(file, l, format!("{field}: {message}")),
                None => Error::field(file, &field, message),
            }
        }
        other => other,
    })
}

/// The text of each file a RouteE Compass dataset's graph uses, decompressed.
/// Names are for errors (the dataset's file names).
pub struct CompassFiles<'a> {
    /// `vertices-compass.csv`: vertex_id,x,y (x = longitude).
    pub vertices: (&'a str, &'a str),
    /// `edges-compass.csv`: edge_id,src_vertex_id,dst_vertex_id,distance (m).
    pub edges: (&'a str, &'a str),
    /// `edges-grade-enumerated.txt`: one grade (decimal) a line, in edge order.
    pub grade: (&'a str, &'a str),
    /// `edges-posted-speed-enumerated.txt`: one speed (kph) a line.
    pub speed: (&'a str, &'a str),
    /// `edges-road-class-enumerated.txt` (optional): one OSM class a line.
    pub road_class: Option<(&'a str, &'a str)>,
    /// `edges-headings-enumerated.csv` (optional): arrival_heading,departure_heading.
    pub headings: Option<(&'a str, &'a str)>,
    /// `edges-geometries-enumerated.txt` (optional): one WKT `LINESTRING (lon lat, …)`
    /// a line, for drawing.
    pub geometries: Option<(&'a str, &'a str)>,
}

/// The interior points of a WKT `LINESTRING (lon lat, …)` (its ends are the
/// edge's vertices).
fn linestring(file: &str, line: usize, text: &str) -> Result<Vec<[f64; 2]>> {
    let bad = || {
        let shown: String = text.chars().take(60).collect();
        Error::line(file, line, format!("geometry: expected LINESTRING (lon lat, ...), got `{shown}`"))
    };
    let inner = text.trim().strip_prefix("LINESTRING").map(str::trim).and_then(|t| t.strip_prefix('(')).and_then(|t| t.strip_suffix(')')).ok_or_else(bad)?;
    let mut pts = Vec::new();
    for p in inner.split(',') {
        let mut xy = p.split_whitespace().map(|c| c.parse::<f64>().ok().filter(|x| x.is_finite()));
        match (xy.next().flatten(), xy.next().flatten(), xy.next()) {
            (Some(x), Some(y), None) => pts.push([x, y]),
            _ => return Err(bad()),
        }
    }
    if pts.len() < 2 {
        return Err(bad());
    }
    Ok(pts[1..pts.len() - 1].to_vec())
}

/// A CSV's data rows as cells, with their 1-based lines, after checking the
/// header names the expected columns (in order).
fn csv_rows(file: &str, text: &str, header: &[&str]) -> Result<Vec<(usize, Vec<String>)>> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, h) = lines.next().ok_or_else(|| Error::input(file, "empty file"))?;
    let mut cells = Vec::new();
    split_cells(h.trim_start_matches('\u{feff}'), ',', &mut cells);
    let got: Vec<String> = cells.iter().map(|c| unquote(c).into_owned()).collect();
    if got.len() < header.len() || got[..header.len()].iter().zip(header).any(|(g, w)| g != w) {
        return Err(Error::line(file, 1, format!("expected the header {}, got {}", header.join(","), got.join(","))));
    }
    Ok(lines
        .map(|(i, l)| {
            split_cells(l, ',', &mut cells);
            (i + 1, cells.iter().map(|c| unquote(c).into_owned()).collect())
        })
        .collect())
}

fn cell<T: std::str::FromStr>(file: &str, line: usize, row: &[String], k: usize, name: &str) -> Result<T> {
    let s = row.get(k).map(String::as_str).unwrap_or("");
    s.parse().map_err(|_| Error::line(file, line, format!("{name}: expected a number, got `{s}`")))
}

/// One value a line, in edge order (`n` of them).
fn enumerated(file: &str, text: &str, n: usize) -> Result<Vec<(usize, String)>> {
    let rows: Vec<(usize, String)> = text.lines().enumerate().map(|(i, l)| (i + 1, unquote(l).into_owned())).filter(|(_, l)| !l.is_empty()).collect();
    if rows.len() != n {
        return Err(Error::input(file, format!("{} values for {n} edges", rows.len())));
    }
    Ok(rows)
}

/// Reads a RouteE Compass dataset's graph. Vertices carry no stop (Compass'
/// graph files do not have the OSM node tags).
pub fn parse_compass(f: &CompassFiles) -> Result<Network> {
    let (vf, vt) = f.vertices;
    let mut vertices = Vec::new();
    for (line, row) in csv_rows(vf, vt, &["vertex_id", "x", "y"])? {
        let id: usize = cell(vf, line, &row, 0, "vertex_id")?;
        if id != vertices.len() {
            return Err(Error::line(vf, line, format!("vertex_id: expected {} (ids in order from 0), got {id}", vertices.len())));
        }
        vertices.push(Vertex { lon_deg: cell(vf, line, &row, 1, "x")?, lat_deg: cell(vf, line, &row, 2, "y")?, stop: false });
    }
    let (ef, et) = f.edges;
    let erows = csv_rows(ef, et, &["edge_id", "src_vertex_id", "dst_vertex_id", "distance"])?;
    let n = erows.len();
    let (gf, gt) = f.grade;
    let grade = enumerated(gf, gt, n)?;
    let (sf, st) = f.speed;
    let speed = enumerated(sf, st, n)?;
    let classes_in = match f.road_class {
        Some((cf, ct)) => enumerated(cf, ct, n)?.into_iter().map(|(_, c)| c.trim_matches(['[', ']']).replace('\'', "").split(',').next().unwrap_or("").trim().to_string()).collect(),
        None => vec!["unclassified".to_string(); n],
    };
    let headings = match f.headings {
        Some((hf, ht)) => {
            let rows = csv_rows(hf, ht, &["arrival_heading", "departure_heading"])?;
            if rows.len() != n {
                return Err(Error::input(hf, format!("{} rows for {n} edges", rows.len())));
            }
            let mut out = Vec::with_capacity(n);
            for (line, row) in rows {
                let a: f64 = cell(hf, line, &row, 0, "arrival_heading")?;
                let d: f64 = if row.get(1).is_some_and(|s| !s.is_empty()) { cell(hf, line, &row, 1, "departure_heading")? } else { a };
                out.push((a, d));
            }
            Some(out)
        }
        None => None,
    };
    let geometries = match f.geometries {
        Some((gf, gt)) => Some(enumerated(gf, gt, n)?.into_iter().map(|(line, l)| linestring(gf, line, &l)).collect::<Result<Vec<_>>>()?),
        None => None,
    };
    let mut classes: Vec<String> = Vec::new();
    let mut edges = Vec::with_capacity(n);
    for (k, (line, row)) in erows.into_iter().enumerate() {
        let id: usize = cell(ef, line, &row, 0, "edge_id")?;
        if id != k {
            return Err(Error::line(ef, line, format!("edge_id: expected {k} (ids in order from 0), got {id}")));
        }
        let g: f64 = grade[k].1.parse().map_err(|_| Error::line(gf, grade[k].0, format!("grade: expected a number, got `{}`", grade[k].1)))?;
        let s: f64 = speed[k].1.parse().map_err(|_| Error::line(sf, speed[k].0, format!("speed: expected a number, got `{}`", speed[k].1)))?;
        let c = &classes_in[k];
        let class = classes.iter().position(|x| x == c).unwrap_or_else(|| {
            classes.push(c.clone());
            classes.len() - 1
        });
        let from: usize = cell(ef, line, &row, 1, "src_vertex_id")?;
        let to: usize = cell(ef, line, &row, 2, "dst_vertex_id")?;
        let (h0, h1) = match &headings {
            Some(h) => h[k],
            None => match (vertices.get(from), vertices.get(to)) {
                (Some(a), Some(b)) => {
                    let h = bearing_deg(a, b);
                    (h, h)
                }
                _ => (0.0, 0.0),
            },
        };
        let e = Edge { from, to, length_m: cell(ef, line, &row, 3, "distance")?, speed_mps: s * MPS_PER_KPH, grade_pct: g * 100.0, class, heading_start_deg: h0, heading_end_deg: h1, geometry: geometries.as_ref().map(|g| g[k].clone()).unwrap_or_default() };
        if !(e.speed_mps > 0.0) {
            return Err(Error::line(sf, speed[k].0, format!("speed: expected a posted speed above 0 kph, got {} kph", show(s))));
        }
        edges.push(e);
    }
    let net = Network { name: "routee-compass".into(), attribution: "© OpenStreetMap contributors".into(), classes, vertices, edges };
    let vlines: Vec<usize> = (0..net.vertices.len()).map(|i| i + 2).collect();
    net.validate(ef).map_err(|e| match e {
        Error::Field { field, message, .. } if field.starts_with("vertex") => {
            let i: usize = field["vertex ".len()..].parse().unwrap_or(0);
            Error::line(vf, vlines.get(i).copied().unwrap_or(0), format!("{field}: {message}"))
        }
        other => other,
    })?;
    Ok(net)
}

/// The compact file of a network (what [`parse`] reads): the page turns an
/// uploaded Compass dataset into one, so that it is drawn and routed like
/// the bundled network. Geometry is written as micro-degree steps.
pub fn write(net: &Network) -> String {
    let vertices: Vec<serde_json::Value> = net.vertices.iter().map(|v| serde_json::json!([v.lon_deg, v.lat_deg, u8::from(v.stop)])).collect();
    let micro = |x: f64| (x * 1e6).round() as i64;
    let edges: Vec<serde_json::Value> = net
        .edges
        .iter()
        .map(|e| {
            let v = &net.vertices[e.from];
            let (mut x, mut y) = (micro(v.lon_deg), micro(v.lat_deg));
            let mut steps = Vec::with_capacity(2 * e.geometry.len());
            for p in &e.geometry {
                let (px, py) = (micro(p[0]), micro(p[1]));
                steps.extend([px - x, py - y]);
                (x, y) = (px, py);
            }
            serde_json::json!([e.from, e.to, e.length_m, e.speed_mps / MPS_PER_KPH, e.grade_pct / 100.0, e.class, e.heading_start_deg, e.heading_end_deg, steps])
        })
        .collect();
    serde_json::json!({
        "format": FORMAT,
        "name": net.name,
        "attribution": net.attribution,
        "classes": net.classes,
        "vertex_columns": ["lon", "lat", "stop"],
        "edge_columns": ["from", "to", "length_m", "speed_kph", "grade", "class", "heading_start_deg", "heading_end_deg", "geometry"],
        "vertices": vertices,
        "edges": edges,
    })
    .to_string()
}

/// The files of a dataset Compass' `.gz` or plain, with or without a folder.
const COMPASS_NAMES: [&str; 7] = ["vertices-compass.csv", "edges-compass.csv", "edges-grade-enumerated.txt", "edges-posted-speed-enumerated.txt", "edges-road-class-enumerated.txt", "edges-headings-enumerated.csv", "edges-geometries-enumerated.txt"];

/// Reads a Compass dataset from a set of uploaded files `(name, text)` (the
/// page's folder or files, already decompressed): each file is known by its
/// name without folder and `.gz`; other files are ignored. The network is
/// called `name`.
pub fn parse_compass_named(name: &str, files: &[(&str, &str)]) -> Result<Network> {
    let find = |want: &str| files.iter().find(|(n, _)| n.rsplit(['/', '\\']).next().unwrap_or(n).trim_end_matches(".gz") == want).copied();
    let mut got = COMPASS_NAMES.map(find);
    let missing: Vec<&str> = COMPASS_NAMES[..4].iter().zip(&got).filter(|(_, f)| f.is_none()).map(|(n, _)| *n).collect();
    if !missing.is_empty() {
        return Err(Error::input("RouteE Compass dataset", format!("{} missing (choose the dataset's folder, or all of its files)", missing.iter().map(|n| format!("{n}(.gz)")).collect::<Vec<_>>().join(", "))));
    }
    let mut req = |k: usize| got[k].take().unwrap_or(("", ""));
    let f = CompassFiles { vertices: req(0), edges: req(1), grade: req(2), speed: req(3), road_class: got[4], headings: got[5], geometries: got[6] };
    let mut net = parse_compass(&f)?;
    net.name = name.to_string();
    Ok(net)
}

/// Compass bearing from a to b, degrees (equirectangular).
fn bearing_deg(a: &Vertex, b: &Vertex) -> f64 {
    let k = (0.5 * (a.lat_deg + b.lat_deg)).to_radians().cos();
    ((b.lon_deg - a.lon_deg) * k).atan2(b.lat_deg - a.lat_deg).to_degrees().rem_euclid(360.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"{"format":"ecoroute-network/1","name":"t","attribution":"a","classes":["primary","residential"],
"vertices":[[0.0,0.0,1],
[0.001,0.0,0]],
"edges":[[0,1,85.3,36.0,0.02,0,90,90,[500,1]],
[1,0,85.3,36.0,-0.02,1,270,270,[]]]}"#;

    #[test]
    fn reads_the_compact_file_in_si() {
        let n = parse("t.json", GOOD).unwrap();
        assert_eq!((n.vertices.len(), n.edges.len()), (2, 2));
        assert!(n.vertices[0].stop && !n.vertices[1].stop);
        assert!((n.edges[0].speed_mps - 10.0).abs() < 1e-12);
        assert!((n.edges[0].grade_pct - 2.0).abs() < 1e-12);
        assert_eq!(n.edges[0].geometry, vec![[0.0005, 0.000001]]);
        assert_eq!(n.classes[n.edges[1].class], "residential");
    }

    #[test]
    fn compact_errors_name_file_line_and_field() {
        let e = |t: &str| parse("t.json", t).unwrap_err().to_string();
        assert_eq!(e(&GOOD.replace("[1,0,85.3,36.0", "[1,0,85.3,-4")), "t.json: line 5: edge 1: speed: expected a posted speed above 0 and up to 100 m/s, got -1.1111111111111112 m/s");
        assert_eq!(e(&GOOD.replace("[1,0,85.3", "[1,9,85.3")), "t.json: line 5: edge 1: from/to: vertex 1 -> 9 but the network has 2 vertices");
        assert_eq!(e(&GOOD.replace("[0.001,0.0,0]", "[0.001,\"x\",0]")), "t.json: line 3: vertex 1: lat: expected a number, got \"x\"");
        assert_eq!(e(&GOOD.replace("0.02,0,90", "0.02,0")), "t.json: line 4: edge 0: expected [from, to, length_m, speed_kph, grade, class, heading_start_deg, heading_end_deg, geometry]");
        assert_eq!(e(&GOOD.replace("0.02,0,90", "0.9,0,90")), "t.json: line 4: edge 0: grade: expected a grade from -60 to 60 %, got 90 %");
        assert!(e(&GOOD.replace("ecoroute-network/1", "x")).contains("field `format`"));
        assert!(e("{\"format\":").starts_with("t.json: line 1: not valid JSON"));
    }

    fn compass<'a>(v: &'a str, e: &'a str, g: &'a str, s: &'a str) -> Result<Network> {
        parse_compass(&CompassFiles { vertices: ("vertices-compass.csv", v), edges: ("edges-compass.csv", e), grade: ("edges-grade-enumerated.txt", g), speed: ("edges-posted-speed-enumerated.txt", s), road_class: Some(("edges-road-class-enumerated.txt", "primary\n\"['secondary', 'primary']\"\n")), headings: None, geometries: None })
    }

    const V: &str = "vertex_id,x,y\n0,-104.98,39.74\n1,-104.97,39.74\n";
    const E: &str = "edge_id,src_vertex_id,dst_vertex_id,distance\n0,0,1,855.0\n1,1,0,855.0\n";

    #[test]
    fn reads_a_compass_dataset() {
        let n = compass(V, E, "0.01\n-0.01\n", "48.3\n40.2\n").unwrap();
        assert_eq!(n.edges.len(), 2);
        assert_eq!(n.classes, vec!["primary", "secondary"]);
        assert!((n.edges[0].heading_start_deg - 90.0).abs() < 1e-9 && (n.edges[1].heading_start_deg - 270.0).abs() < 1e-9);
        assert!((n.edges[1].grade_pct + 1.0).abs() < 1e-12);
    }

    #[test]
    fn written_compact_files_read_back() {
        let n = parse("t.json", GOOD).unwrap();
        let back = parse("w.json", &write(&n)).unwrap();
        assert_eq!((back.vertices.clone(), back.classes.clone(), back.name.clone()), (n.vertices.clone(), n.classes.clone(), n.name.clone()));
        for (a, b) in n.edges.iter().zip(&back.edges) {
            assert_eq!((a.from, a.to, a.class, &a.geometry), (b.from, b.to, b.class, &b.geometry));
            assert!((a.speed_mps - b.speed_mps).abs() < 1e-12 && (a.grade_pct - b.grade_pct).abs() < 1e-12 && a.length_m == b.length_m);
        }
    }

    #[test]
    fn an_uploaded_dataset_is_known_by_its_file_names() {
        let files = [("denver/vertices-compass.csv.gz", V), ("denver/edges-compass.csv.gz", E), ("edges-grade-enumerated.txt", "0.01\n-0.01\n"), ("edges-posted-speed-enumerated.txt.gz", "48.3\n40.2\n"), ("osm_default_speed.toml", "x")];
        let n = parse_compass_named("denver", &files).unwrap();
        assert_eq!((n.name.as_str(), n.edges.len()), ("denver", 2));
        assert_eq!(parse_compass_named("d", &files[1..3]).unwrap_err().to_string(), "RouteE Compass dataset: vertices-compass.csv(.gz), edges-posted-speed-enumerated.txt(.gz) missing (choose the dataset's folder, or all of its files)");
        let geo = [files[0], files[1], files[2], files[3], ("edges-geometries-enumerated.txt", "LINESTRING (-104.98 39.74, -104.975 39.7401, -104.97 39.74)\nLINESTRING (-104.97 39.74, -104.98 39.74)\n")];
        let g = parse_compass_named("d", &geo).unwrap();
        assert_eq!((g.edges[0].geometry.clone(), g.edges[1].geometry.len()), (vec![[-104.975, 39.7401]], 0));
        let bad_geo = [geo[0], geo[1], geo[2], geo[3], ("edges-geometries-enumerated.txt", "LINESTRING (-104.98 39.74, -104.97 39.74)\nPOINT (-104.97 39.74)\n")];
        assert_eq!(parse_compass_named("d", &bad_geo).unwrap_err().to_string(), "edges-geometries-enumerated.txt: line 2: geometry: expected LINESTRING (lon lat, ...), got `POINT (-104.97 39.74)`");
        let broken = [files[0], files[1], ("edges-grade-enumerated.txt.gz", "0.01\nsteep\n"), files[3]];
        assert_eq!(parse_compass_named("d", &broken).unwrap_err().to_string(), "edges-grade-enumerated.txt.gz: line 2: grade: expected a number, got `steep`");
    }

    #[test]
    fn compass_errors_name_file_line_and_field() {
        let e = |v: &str, ed: &str, g: &str, s: &str| compass(v, ed, g, s).unwrap_err().to_string();
        assert_eq!(e(V, E, "0.01\nx\n", "48.3\n40.2\n"), "edges-grade-enumerated.txt: line 2: grade: expected a number, got `x`");
        assert_eq!(e(V, E, "0.01\n", "48.3\n40.2\n"), "edges-grade-enumerated.txt: 1 values for 2 edges");
        assert_eq!(e(V, &E.replace("1,1,0,855.0", "1,1,0,far"), "0\n0\n", "48.3\n40.2\n"), "edges-compass.csv: line 3: distance: expected a number, got `far`");
        assert_eq!(e(&V.replace("vertex_id", "id"), E, "0\n0\n", "1\n1\n"), "vertices-compass.csv: line 1: expected the header vertex_id,x,y, got id,x,y");
        assert_eq!(e(V, E, "0\n0\n", "48.3\n0\n"), "edges-posted-speed-enumerated.txt: line 2: speed: expected a posted speed above 0 kph, got 0 kph");
        assert_eq!(e(&V.replace("39.74\n1", "99\n1"), E, "0\n0\n", "1\n1\n"), "vertices-compass.csv: line 2: vertex 0: longitude and latitude must be within ±180 and ±90 degrees, got -104.98, 99");
    }
}

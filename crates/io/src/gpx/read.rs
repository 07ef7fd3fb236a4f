//! Reading the XML: the track (or route) points with their position, time,
//! elevation and line, under the file limits; nothing is cleaned here.

use roxmltree::{Document, Node as XmlNode, ParsingOptions};

use super::time::parse_time;
use super::{MAX_FILE_BYTES, MAX_POINTS, MAX_XML_NODES, PLAUSIBLE_ELE_M};
use crate::error::{Error, Result};

#[derive(Debug, Clone, Copy)]
pub(super) struct RawPoint {
    pub(super) lat: f64,
    pub(super) lon: f64,
    pub(super) ele: Option<f64>,
    /// Seconds since 1970-01-01T00:00:00Z.
    pub(super) time: Option<f64>,
    pub(super) line: usize,
}

pub(super) struct Gpx {
    pub(super) name: Option<String>,
    pub(super) points: Vec<RawPoint>,
    /// "track" or "route".
    pub(super) kind: &'static str,
    pub(super) paths: usize,
    pub(super) segments: usize,
    pub(super) ignored_route_points: usize,
    pub(super) implausible_ele: usize,
}

fn line_of(doc: &Document, pos: usize) -> usize {
    doc.text_pos_at(pos).row as usize
}

/// Line numbers of increasing byte positions in O(file) overall
/// (`Document::text_pos_at` scans from the start on every call).
struct Lines<'t> {
    text: &'t [u8],
    pos: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, pos: usize) -> usize {
        let pos = pos.min(self.text.len());
        if pos < self.pos {
            self.pos = 0;
            self.line = 1;
        }
        self.line += self.text[self.pos..pos].iter().filter(|&&c| c == b'\n').count();
        self.pos = pos;
        self.line
    }
}

fn is_elem(n: &XmlNode, name: &str) -> bool {
    n.is_element() && n.tag_name().name() == name
}

fn child<'a, 'i>(n: XmlNode<'a, 'i>, name: &str) -> Option<XmlNode<'a, 'i>> {
    n.children().find(|c| is_elem(c, name))
}

fn child_text(n: XmlNode, name: &str) -> Option<String> {
    let t = child(n, name)?.text()?;
    let t: String = t.split_whitespace().collect::<Vec<_>>().join(" ");
    if t.is_empty() {
        None
    } else {
        Some(t.chars().take(200).collect())
    }
}

pub(super) fn read(file: &str, text: &str) -> Result<Gpx> {
    if text.len() > MAX_FILE_BYTES {
        return Err(Error::input(file, format!("file is {} bytes; the limit for GPX is {MAX_FILE_BYTES}", text.len())));
    }
    let opts = ParsingOptions { allow_dtd: false, nodes_limit: MAX_XML_NODES, ..ParsingOptions::default() };
    let doc = Document::parse_with_options(text, opts).map_err(|e| match e {
        roxmltree::Error::DtdDetected => Error::input(file, "not a GPX file: it has a DTD (<!DOCTYPE ...>), which is refused (GPX has none, and DTD entities can expand without bound)"),
        roxmltree::Error::NodesLimitReached => Error::input(file, format!("more than {MAX_XML_NODES} XML nodes: too large (the limit is {MAX_POINTS} points)")),
        e => Error::line(file, e.pos().row as usize, format!("not a GPX file: not well-formed XML ({e})")),
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "gpx" {
        return Err(Error::line(file, line_of(&doc, root.range().start), format!("not a GPX file: the root element is <{}>, expected <gpx>", root.tag_name().name())));
    }
    let mut lines = Lines { text: text.as_bytes(), pos: 0, line: 1 };
    let mut g = Gpx { name: None, points: Vec::new(), kind: "track", paths: 0, segments: 0, ignored_route_points: 0, implausible_ele: 0 };
    for trk in root.children().filter(|n| is_elem(n, "trk")) {
        let before = g.points.len();
        for seg in trk.children().filter(|n| is_elem(n, "trkseg")) {
            let seg_before = g.points.len();
            for pt in seg.children().filter(|n| is_elem(n, "trkpt")) {
                push_point(&doc, &mut lines, file, pt, &mut g)?;
            }
            if g.points.len() > seg_before {
                g.segments += 1;
            }
        }
        if g.points.len() > before {
            g.paths += 1;
            if g.name.is_none() {
                g.name = child_text(trk, "name");
            }
        }
    }
    let routes = root.children().filter(|n| is_elem(n, "rte"));
    if g.points.is_empty() {
        g.kind = "route";
        for rte in routes {
            let before = g.points.len();
            for pt in rte.children().filter(|n| is_elem(n, "rtept")) {
                push_point(&doc, &mut lines, file, pt, &mut g)?;
            }
            if g.points.len() > before {
                g.paths += 1;
                g.segments += 1;
                if g.name.is_none() {
                    g.name = child_text(rte, "name");
                }
            }
        }
    } else {
        g.ignored_route_points = routes.map(|r| r.children().filter(|n| is_elem(n, "rtept")).count()).sum();
    }
    if g.points.is_empty() {
        let wpts = root.children().filter(|n| is_elem(n, "wpt")).count();
        let extra = if wpts > 0 { format!("; it has {wpts} waypoints (<wpt>), which are places, not a path") } else { String::new() };
        return Err(Error::input(file, format!("GPX has no track points (<trk><trkseg><trkpt>) and no route points (<rte><rtept>){extra}")));
    }
    Ok(g)
}

fn push_point(doc: &Document, lines: &mut Lines, file: &str, pt: XmlNode, g: &mut Gpx) -> Result<()> {
    let line = lines.at(pt.range().start);
    if g.points.len() >= MAX_POINTS {
        return Err(Error::line(file, line, format!("more than {MAX_POINTS} points: too many for one route; split the track or thin it out")));
    }
    let tag = pt.tag_name().name();
    let coord = |attr: &str, limit: f64| -> Result<f64> {
        let a = pt.attribute_node(attr).ok_or_else(|| Error::line(file, line, format!("{tag} has no `{attr}` attribute")))?;
        let aline = || line_of(doc, a.range().start);
        let raw = a.value();
        let v: f64 = raw.trim().parse().map_err(|_| Error::line(file, aline(), format!("{tag} {attr} `{raw}` is not a number")))?;
        if !v.is_finite() || v.abs() > limit {
            return Err(Error::line(file, aline(), format!("{tag} {attr} `{raw}` is out of range: it must be from -{limit} to {limit} degrees")));
        }
        Ok(v)
    };
    let lat = coord("lat", 90.0)?;
    let lon = coord("lon", 180.0)?;
    let mut ele = None;
    if let Some(e) = child(pt, "ele") {
        let raw = e.text().unwrap_or("").trim();
        if !raw.is_empty() {
            let v: f64 = raw.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| Error::line(file, line_of(doc, e.range().start), format!("{tag} <ele> `{raw}` is not a number")))?;
            if (PLAUSIBLE_ELE_M.0..=PLAUSIBLE_ELE_M.1).contains(&v) {
                ele = Some(v);
            } else {
                g.implausible_ele += 1;
            }
        }
    }
    let mut time = None;
    if let Some(t) = child(pt, "time") {
        let raw = t.text().unwrap_or("").trim();
        if !raw.is_empty() {
            time = Some(parse_time(raw).ok_or_else(|| {
                Error::line(file, line_of(doc, t.range().start), format!("{tag} <time> `{raw}` is not an ISO 8601 time; expected YYYY-MM-DDTHH:MM:SS[.fff] followed by Z or an offset such as +02:00"))
            })?);
        }
    }
    g.points.push(RawPoint { lat, lon, ele, time, line });
    Ok(())
}

//! A road network for routing: vertices (WGS84 longitude and latitude, and
//! whether the road stops there) and directed edges (length, posted speed,
//! grade, road class, headings at both ends, a drawing geometry). SI units
//! inside; the readers (`ecoroute-io::network`) convert. Knows no vehicle.

use crate::error::{show, Error, Result};
use crate::route::{MAX_GRADE_PCT, MAX_SPEED_MPS};

/// Largest accepted number of vertices or of edges.
pub const MAX_ELEMENTS: usize = 1_000_000;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    pub lon_deg: f64,
    pub lat_deg: f64,
    /// The road stops here (OSM `traffic_signals` or `stop`).
    pub stop: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    pub from: usize,
    pub to: usize,
    pub length_m: f64,
    /// Posted speed, m/s (> 0).
    pub speed_mps: f64,
    /// Mean grade over the edge, % (rise over run × 100).
    pub grade_pct: f64,
    /// Index into `Network::classes`.
    pub class: usize,
    /// Compass bearing (0 = north, clockwise) where the edge leaves `from`
    /// and where it arrives at `to`, degrees.
    pub heading_start_deg: f64,
    pub heading_end_deg: f64,
    /// Interior points for drawing, (lon, lat) degrees; the ends are the
    /// vertices'.
    pub geometry: Vec<[f64; 2]>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    pub name: String,
    /// Whom the data must credit wherever it is drawn.
    pub attribution: String,
    /// Road classes (OSM `highway` values), indexed by `Edge::class`.
    pub classes: Vec<String>,
    pub vertices: Vec<Vertex>,
    pub edges: Vec<Edge>,
}

/// OSM classes counted as major roads (a minor road meeting one stops).
pub const MAJOR_CLASSES: [&str; 8] = ["motorway", "trunk", "primary", "secondary", "motorway_link", "trunk_link", "primary_link", "secondary_link"];

impl Network {
    /// Checks every vertex and edge; `file` names the source in errors, and
    /// the element index (0-based, as ids are) says which.
    pub fn validate(&self, file: &str) -> Result<()> {
        if self.vertices.len() > MAX_ELEMENTS || self.edges.len() > MAX_ELEMENTS {
            return Err(Error::input(file, format!("more than {MAX_ELEMENTS} vertices or edges")));
        }
        for (i, v) in self.vertices.iter().enumerate() {
            if !(v.lon_deg.is_finite() && (-180.0..=180.0).contains(&v.lon_deg) && v.lat_deg.is_finite() && (-90.0..=90.0).contains(&v.lat_deg)) {
                return Err(Error::field(file, &format!("vertex {i}"), format!("longitude and latitude must be within ±180 and ±90 degrees, got {}, {}", show(v.lon_deg), show(v.lat_deg))));
            }
        }
        let n = self.vertices.len();
        for (i, e) in self.edges.iter().enumerate() {
            let f = |name: &str, msg: String| Error::field(file, &format!("edge {i}: {name}"), msg);
            if e.from >= n || e.to >= n {
                return Err(f("from/to", format!("vertex {} -> {} but the network has {n} vertices", e.from, e.to)));
            }
            if !(e.length_m.is_finite() && e.length_m > 0.0 && e.length_m < 1e6) {
                return Err(f("length", format!("expected a length above 0 m, got {} m", show(e.length_m))));
            }
            if !(e.speed_mps.is_finite() && e.speed_mps > 0.0 && e.speed_mps <= MAX_SPEED_MPS) {
                return Err(f("speed", format!("expected a posted speed above 0 and up to {MAX_SPEED_MPS} m/s, got {} m/s", show(e.speed_mps))));
            }
            if !(e.grade_pct.is_finite() && e.grade_pct.abs() <= MAX_GRADE_PCT) {
                return Err(f("grade", format!("expected a grade from -{MAX_GRADE_PCT} to {MAX_GRADE_PCT} %, got {} %", show(e.grade_pct))));
            }
            if e.class >= self.classes.len() {
                return Err(f("class", format!("class {} but the network has {} classes", e.class, self.classes.len())));
            }
            for h in [e.heading_start_deg, e.heading_end_deg] {
                if !(h.is_finite() && (-360.0..=360.0).contains(&h)) {
                    return Err(f("heading", format!("expected degrees within ±360, got {}", show(h))));
                }
            }
        }
        Ok(())
    }

    /// Whether an edge is on a major road ([`MAJOR_CLASSES`]).
    pub fn is_major(&self, edge: usize) -> bool {
        MAJOR_CLASSES.contains(&self.classes[self.edges[edge].class].as_str())
    }

    /// The outgoing edges of each vertex, in edge order.
    pub fn out_edges(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.vertices.len()];
        for (i, e) in self.edges.iter().enumerate() {
            out[e.from].push(i);
        }
        out
    }

    /// The vertex nearest to a point and its distance, m (equirectangular
    /// about the point's latitude; exact enough within a city).
    pub fn nearest_vertex(&self, lon_deg: f64, lat_deg: f64) -> Option<(usize, f64)> {
        let k = lat_deg.to_radians().cos();
        self.vertices
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let dx = (v.lon_deg - lon_deg).to_radians() * k;
                let dy = (v.lat_deg - lat_deg).to_radians();
                (i, EARTH_RADIUS_M * dx.hypot(dy))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The distance from a point to the nearest road (any edge's drawing:
    /// its vertices and geometry joined by straight lines), m, in the same
    /// local projection as [`Network::nearest_vertex`].
    pub fn nearest_road_m(&self, lon_deg: f64, lat_deg: f64) -> Option<f64> {
        let k = lat_deg.to_radians().cos();
        // Metres east and north of the point.
        let xy = |p: [f64; 2]| [EARTH_RADIUS_M * (p[0] - lon_deg).to_radians() * k, EARTH_RADIUS_M * (p[1] - lat_deg).to_radians()];
        let to_segment = |a: [f64; 2], b: [f64; 2]| {
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 { (-(a[0] * dx + a[1] * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
            (a[0] + t * dx).hypot(a[1] + t * dy)
        };
        let mut best: Option<f64> = None;
        for e in &self.edges {
            let (a, b) = (&self.vertices[e.from], &self.vertices[e.to]);
            let mut prev = xy([a.lon_deg, a.lat_deg]);
            for p in e.geometry.iter().copied().chain(std::iter::once([b.lon_deg, b.lat_deg])) {
                let q = xy(p);
                let d = to_segment(prev, q);
                best = Some(best.map_or(d, |x: f64| x.min(d)));
                prev = q;
            }
        }
        best
    }
}

/// Mean Earth radius, m (IUGG).
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

#[cfg(test)]
mod tests {
    use super::*;

    fn net() -> Network {
        let v = |lon, lat| Vertex { lon_deg: lon, lat_deg: lat, stop: false };
        let e = |from, to| Edge { from, to, length_m: 100.0, speed_mps: 10.0, grade_pct: 0.0, class: 0, heading_start_deg: 90.0, heading_end_deg: 90.0, geometry: vec![] };
        Network { name: "t".into(), attribution: String::new(), classes: vec!["primary".into()], vertices: vec![v(0.0, 0.0), v(0.001, 0.0)], edges: vec![e(0, 1), e(1, 0)] }
    }

    #[test]
    fn validates_and_names_the_edge_and_field() {
        let mut n = net();
        assert!(n.validate("f").is_ok());
        assert_eq!(n.nearest_vertex(0.0009, 0.0).map(|p| p.0), Some(1));
        assert!(n.is_major(0));
        // 0.0005° north of the middle of the road: 55.6 m (R · 0.0005 · π/180).
        let d = n.nearest_road_m(0.0005, 0.0005).unwrap();
        assert!((d - 55.597).abs() < 0.01, "{d}");
        n.edges[1].to = 7;
        assert_eq!(n.validate("f").unwrap_err().to_string(), "f: field `edge 1: from/to`: vertex 1 -> 7 but the network has 2 vertices");
        n.edges[1].to = 0;
        n.edges[0].speed_mps = 0.0;
        assert!(n.validate("f").unwrap_err().to_string().contains("edge 0: speed"));
    }
}

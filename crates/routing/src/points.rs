//! The ends of a route given as a point: typed `LON, LAT` text or a named
//! place, snapped to the network's nearest vertex, and refused when the
//! nearest road is further than a stated limit (the command and the page's
//! map share the rule, docs/routing.md).

use ecoroute_spec::network::Network;

/// How far a point may be from the nearest road, m.
pub const MAX_SNAP_M: f64 = 500.0;

/// A point snapped to a vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapped {
    pub vertex: usize,
    /// From the point to that vertex, m.
    pub vertex_m: f64,
    /// From the point to the nearest road, m.
    pub road_m: f64,
}

/// `LON,LAT` (or `LON, LAT`, or separated by spaces) in degrees: `None` when
/// the text is not two numbers, an error when they are out of range.
pub fn parse_lon_lat(text: &str) -> Option<Result<(f64, f64), String>> {
    let t = text.trim();
    let (a, b) = t.split_once(',').or_else(|| t.split_once(char::is_whitespace))?;
    let (Ok(lon), Ok(lat)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>()) else { return None };
    if !(lon.is_finite() && lat.is_finite() && lon.abs() <= 180.0 && lat.abs() <= 90.0) {
        return Some(Err(format!("longitude must be within ±180 and latitude within ±90 degrees, got `{t}`")));
    }
    Some(Ok((lon, lat)))
}

/// The vertex nearest to a point, refused when the nearest road is more
/// than `max_m` away (the message says how far it is).
pub fn snap(net: &Network, lon: f64, lat: f64, max_m: f64) -> Result<Snapped, String> {
    let (Some((vertex, vertex_m)), Some(road_m)) = (net.nearest_vertex(lon, lat), net.nearest_road_m(lon, lat)) else {
        return Err(format!("{} has no roads", net.name));
    };
    if road_m > max_m {
        return Err(format!("the point {lon}, {lat} is {road_m:.0} m from the nearest road of {} (more than {max_m:.0} m): outside the network", net.name));
    }
    Ok(Snapped { vertex, vertex_m, road_m })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ecoroute_spec::network::{Edge, Vertex};

    #[test]
    fn reads_points_and_refuses_far_ones_with_the_distance() {
        assert_eq!(parse_lon_lat("-104.99, 39.75"), Some(Ok((-104.99, 39.75))));
        assert_eq!(parse_lon_lat(" -104.99 39.75 "), Some(Ok((-104.99, 39.75))));
        assert_eq!(parse_lon_lat("Union Station"), None);
        assert!(parse_lon_lat("-104.99, 95").unwrap().unwrap_err().contains("within ±90"));
        let v = |lon, lat| Vertex { lon_deg: lon, lat_deg: lat, stop: false };
        let e = Edge { from: 0, to: 1, length_m: 111.0, speed_mps: 10.0, grade_pct: 0.0, class: 0, heading_start_deg: 90.0, heading_end_deg: 90.0, geometry: vec![] };
        let net = Network { name: "t".into(), attribution: String::new(), classes: vec!["primary".into()], vertices: vec![v(0.0, 0.0), v(0.001, 0.0)], edges: vec![e] };
        let s = snap(&net, 0.0007, 0.0001, MAX_SNAP_M).unwrap();
        assert_eq!(s.vertex, 1);
        assert!((s.road_m - 11.12).abs() < 0.01, "{s:?}");
        // 0.01° north of the road: 1112 m.
        assert_eq!(snap(&net, 0.0005, 0.01, MAX_SNAP_M).unwrap_err(), "the point 0.0005, 0.01 is 1112 m from the nearest road of t (more than 500 m): outside the network");
    }
}

//! `route`: eco-routing on a road network (docs/routing.md).

use super::*;
use ecoroute::io::network::{self as netio, CompassFiles};
use ecoroute::routing::cost::Costs;
use ecoroute::routing::plan::{plan, Found, Request, MAX_LABELS};
use ecoroute_spec::network::Network;

/// How far a point may be from the nearest road, m.
const MAX_SNAP_M: f64 = 500.0;

fn gunzip(path: &str) -> Result<String, Failure> {
    use std::io::Read;
    let bytes = read_file(path)?;
    let mut text = String::new();
    flate2::read::GzDecoder::new(&bytes[..]).read_to_string(&mut text).map_err(|e| Error::input(path, format!("cannot decompress: {e}")))?;
    Ok(text)
}

fn load_network(a: &RouteArgs) -> Result<Network, Failure> {
    match (&a.network, &a.compass) {
        (Some(f), None) => Ok(netio::parse(f, &read(f)?)?),
        (None, Some(dir)) => {
            let p = |name: &str| format!("{}/{name}", dir.trim_end_matches('/'));
            let names = ["vertices-compass.csv.gz", "edges-compass.csv.gz", "edges-grade-enumerated.txt.gz", "edges-posted-speed-enumerated.txt.gz"];
            let texts = names.iter().map(|n| gunzip(&p(n))).collect::<Result<Vec<_>, _>>()?;
            let optional = |n: &str| -> Result<Option<(String, String)>, Failure> {
                let path = p(n);
                if std::path::Path::new(&path).is_file() {
                    Ok(Some((gunzip(&path)?, path)))
                } else {
                    Ok(None)
                }
            };
            let class = optional("edges-road-class-enumerated.txt.gz")?;
            let heads = optional("edges-headings-enumerated.csv.gz")?;
            let paths: Vec<String> = names.iter().map(|n| p(n)).collect();
            let f = CompassFiles {
                vertices: (&paths[0], &texts[0]),
                edges: (&paths[1], &texts[1]),
                grade: (&paths[2], &texts[2]),
                speed: (&paths[3], &texts[3]),
                road_class: class.as_ref().map(|(t, n)| (n.as_str(), t.as_str())),
                headings: heads.as_ref().map(|(t, n)| (n.as_str(), t.as_str())),
            };
            Ok(netio::parse_compass(&f)?)
        }
        _ => Err(Failure::Usage("route needs exactly one of --network FILE and --compass DIR".into())),
    }
}

/// A vertex id, or a point `LON,LAT` snapped to the nearest road (edge,
/// by its drawn line) within [`MAX_SNAP_M`] and then to that edge's end
/// nearer along it (the searches run from and to vertices): (vertex,
/// distance from the point to the vertex, to the road, m; 0 for an id).
fn endpoint(net: &Network, flag: &str, value: Option<&String>) -> Result<(usize, f64, f64), Failure> {
    let s = value.ok_or_else(|| Failure::Usage(format!("--{flag} LON,LAT|VERTEX is required")))?;
    if let Some((lon, lat)) = s.split_once(',') {
        let (Ok(lon), Ok(lat)) = (lon.trim().parse::<f64>(), lat.trim().parse::<f64>()) else {
            return Err(Failure::Usage(format!("--{flag}: expected LON,LAT in degrees or a vertex id, got `{s}`")));
        };
        if !(lon.is_finite() && lat.is_finite() && lon.abs() <= 180.0 && lat.abs() <= 90.0) {
            return Err(Failure::Usage(format!("--{flag}: longitude must be within ±180 and latitude within ±90 degrees, got `{s}`")));
        }
        let (e, road, t) = net.nearest_edge(lon, lat).ok_or_else(|| Error::input(&net.name, "the network has no roads"))?;
        if road > MAX_SNAP_M {
            return Err(Error::field("route", flag, format!("the point {lon},{lat} is {road:.0} m from the nearest road of {} (more than {MAX_SNAP_M:.0} m): outside the network", net.name)).into());
        }
        let v = if t < 0.5 { net.edges[e].from } else { net.edges[e].to };
        let x = &net.vertices[v];
        let k = lat.to_radians().cos();
        let d = ecoroute_spec::network::EARTH_RADIUS_M * ((x.lon_deg - lon).to_radians() * k).hypot((x.lat_deg - lat).to_radians());
        return Ok((v, d, road));
    }
    let v: usize = s.trim().parse().map_err(|_| Failure::Usage(format!("--{flag}: expected LON,LAT in degrees or a vertex id, got `{s}`")))?;
    if v >= net.vertices.len() {
        return Err(Error::field("route", flag, format!("vertex {v} is not in {} (vertices 0 to {})", net.name, net.vertices.len().saturating_sub(1))).into());
    }
    Ok((v, 0.0, 0.0))
}

/// The drawing of a found route: each edge's geometry between its vertices.
fn coordinates(net: &Network, f: &Found) -> Vec<[f64; 2]> {
    let v0 = &net.vertices[f.vertices[0]];
    let mut out = vec![[v0.lon_deg, v0.lat_deg]];
    for e in &f.edges {
        let e = &net.edges[*e];
        out.extend(e.geometry.iter().copied());
        out.push([net.vertices[e.to].lon_deg, net.vertices[e.to].lat_deg]);
    }
    out
}

fn found_json(net: &Network, v: &Vehicle, f: &Found) -> serde_json::Value {
    let e = &f.estimate;
    serde_json::json!({
        "kind": f.kind,
        "edges": f.edges,
        "vertices": f.vertices,
        "coordinates": coordinates(net, f),
        "estimate": { "time_s": e[0], "energy_kj": e[1], "ghg_g": e[2], "peu_kwh": e[3] },
        "energy_delta_pct": f.energy_delta_pct(),
        "simulation": to_value(&v.model, &f.result),
    })
}

fn print_found(v: &Vehicle, title: &str, f: &Found) {
    let s = &f.result.summary;
    say!("\n{title}: {} edges, time {:.0} s, distance {:.3} km, energy {:.0} kJ (simulated), search estimate {:.0} kJ, Δ {:+.2} %", f.edges.len(), s.time_s, s.distance_m / 1000.0, s.energy_kj, f.estimate[1], f.energy_delta_pct());
    say!("  vertices {}", f.vertices.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" "));
    print_human(v, &f.result);
}

pub(crate) fn cmd_route(a: &RouteArgs) -> Result<(), Failure> {
    let net = load_network(a)?;
    let (from, from_m, from_road_m) = endpoint(&net, "from", a.from.as_ref())?;
    let (to, to_m, to_road_m) = endpoint(&net, "to", a.to.as_ref())?;
    let v = vehicle(&a.vehicle)?;
    let weight = a.weight.unwrap_or(0.5);
    let max_labels = match a.max_labels {
        None => MAX_LABELS,
        Some(n) if n >= 1.0 && n.fract() == 0.0 => n as usize,
        Some(n) => return Err(Failure::Usage(format!("--max-labels: expected a whole number from 1, got {n}"))),
    };
    let costs = Costs::new(&net, &v)?;
    let req = Request { origin: from, destination: to, weight, objective: a.objective, pareto: a.pareto, max_labels };
    let p = plan(&net, &costs, &v, &req)?;
    let objective = serde_json::to_value(a.objective).expect("serializable");
    let objective = objective.as_str().unwrap_or("");
    if a.json {
        let point = |x: usize, d: f64, road: f64| serde_json::json!({ "vertex": x, "lon": net.vertices[x].lon_deg, "lat": net.vertices[x].lat_deg, "snapped_m": d, "road_m": road });
        let doc = serde_json::json!({
            "vehicle": v.id,
            "model": v.model.describe(),
            "network": net.name,
            "attribution": net.attribution,
            "from": point(from, from_m, from_road_m),
            "to": point(to, to_m, to_road_m),
            "weight": weight,
            "objective": objective,
            "scales": { "time_s": p.time_scale_s, "objective": p.objective_scale },
            "fastest": found_json(&net, &v, &p.fastest),
            "least": found_json(&net, &v, &p.least),
            "weighted": found_json(&net, &v, &p.weighted),
            "pareto": p.pareto.iter().map(|f| found_json(&net, &v, f)).collect::<Vec<_>>(),
        });
        say!("{}", serde_json::to_string_pretty(&doc).expect("serializable"));
        return Ok(());
    }
    say!("{} on {} ({}), model: {}", v.name, net.name, net.attribution, v.model.describe());
    say!("from vertex {from} ({:.0} m from the point, {:.0} m from its road) to vertex {to} ({:.0} m, {:.0} m); weight {weight}, objective {objective}; scales: time {:.0} s, {objective} {:.4}", from_m, from_road_m, to_m, to_road_m, p.time_scale_s, p.objective_scale);
    print_found(&v, "fastest", &p.fastest);
    print_found(&v, &format!("least {objective}"), &p.least);
    print_found(&v, &format!("weighted ({weight})"), &p.weighted);
    if a.pareto {
        say!("\npareto: {} routes no other beats in both time and {objective}", p.pareto.len());
        for (i, f) in p.pareto.iter().enumerate() {
            let s = &f.result.summary;
            say!("  {}. time {:.0} s, distance {:.3} km, energy {:.0} kJ (simulated), estimate {:.0} kJ, Δ {:+.2} %", i + 1, s.time_s, s.distance_m / 1000.0, s.energy_kj, f.estimate[1], f.energy_delta_pct());
        }
    }
    Ok(())
}

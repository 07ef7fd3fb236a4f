//! `route`: eco-routing on a road network (docs/routing.md).

use super::*;
use ecoroute::io::network::{self as netio, CompassFiles};
use ecoroute::routing::cost::Costs;
use ecoroute::routing::cost::route_of;
use ecoroute::routing::plan::{plan, Found, Plan, Request, MAX_LABELS};
use ecoroute::routing::points::{parse_lon_lat, snap, MAX_SNAP_M};
use ecoroute_spec::network::Network;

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
            let geoms = optional("edges-geometries-enumerated.txt.gz")?;
            let paths: Vec<String> = names.iter().map(|n| p(n)).collect();
            let f = CompassFiles {
                vertices: (&paths[0], &texts[0]),
                edges: (&paths[1], &texts[1]),
                grade: (&paths[2], &texts[2]),
                speed: (&paths[3], &texts[3]),
                road_class: class.as_ref().map(|(t, n)| (n.as_str(), t.as_str())),
                headings: heads.as_ref().map(|(t, n)| (n.as_str(), t.as_str())),
                geometries: geoms.as_ref().map(|(t, n)| (n.as_str(), t.as_str())),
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
    if s.contains(',') {
        let (lon, lat) = match parse_lon_lat(s) {
            Some(Ok(p)) => p,
            Some(Err(m)) => return Err(Failure::Usage(format!("--{flag}: {m}"))),
            None => return Err(Failure::Usage(format!("--{flag}: expected LON,LAT in degrees or a vertex id, got `{s}`"))),
        };
        let s = snap(net, lon, lat, MAX_SNAP_M).map_err(|m| Error::field("route", flag, m))?;
        return Ok((s.vertex, s.vertex_m, s.road_m));
    }
    let v: usize = s.trim().parse().map_err(|_| Failure::Usage(format!("--{flag}: expected LON,LAT in degrees or a vertex id, got `{s}`")))?;
    if v >= net.vertices.len() {
        return Err(Error::field("route", flag, format!("vertex {v} is not in {} (vertices 0 to {})", net.name, net.vertices.len().saturating_sub(1))).into());
    }
    Ok((v, 0.0, 0.0))
}

/// A point snapped to its nearest vertex: (vertex, distance to it, m).
fn snap_point(net: &Network, field: &str, lon: f64, lat: f64) -> Result<(usize, f64), Error> {
    let s = snap(net, lon, lat, MAX_SNAP_M).map_err(|m| Error::field("route", field, m))?;
    Ok((s.vertex, s.vertex_m))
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

/// The Pareto search's cap from `--max-labels`.
fn max_labels(a: &RouteArgs) -> Result<usize, Failure> {
    match a.max_labels {
        None => Ok(MAX_LABELS),
        Some(n) if n >= 1.0 && n.fract() == 0.0 => Ok(n as usize),
        Some(n) => Err(Failure::Usage(format!("--max-labels: expected a whole number from 1, got {n}"))),
    }
}

/// The routes of a plan in order, with their labels (`fastest`, `least_energy`
/// (or `_ghg`, `_peu`), `weighted`, `pareto`) and file stems for `--export`.
fn labelled<'p>(p: &'p Plan, objective: &str) -> Vec<(String, String, &'p Found)> {
    let mut out = vec![("fastest".to_string(), "fastest".to_string(), &p.fastest), (format!("least_{objective}"), format!("least-{objective}"), &p.least), ("weighted".into(), "weighted".into(), &p.weighted)];
    out.extend(p.pareto.iter().enumerate().map(|(i, f)| ("pareto".to_string(), format!("pareto-{}", i + 1), f)));
    out
}

/// `--export DIR`: each route as a route CSV that `simulate` reads.
fn export(net: &Network, p: &Plan, objective: &str, dir: &str) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| Error::input(dir, format!("cannot create the folder: {e}")))?;
    for (_, stem, f) in labelled(p, objective) {
        let path = format!("{}/{stem}.csv", dir.trim_end_matches('/'));
        let route = route_of(net, &f.edges, &stem)?;
        std::fs::write(&path, route_csv::write(&route)).map_err(|e| Error::input(&path, format!("cannot write: {e}")))?;
    }
    Ok(())
}

pub(crate) fn cmd_route(a: &RouteArgs) -> Result<(), Failure> {
    let net = load_network(a)?;
    let v = vehicle(&a.vehicle)?;
    let weight = a.weight.unwrap_or(0.5);
    let max_labels = max_labels(a)?;
    if let Some(file) = &a.pairs {
        if a.from.is_some() || a.to.is_some() || a.export.is_some() {
            return Err(Failure::Usage("--pairs FILE takes the points from the file: drop --from, --to and --export".into()));
        }
        let pairs = read_pairs(file, &read(file)?)?;
        let costs = Costs::new(&net, &v)?;
        return run_pairs(&net, &v, &costs, &pairs, &Request { origin: 0, destination: 0, weight, objective: a.objective, pareto: a.pareto, max_labels });
    }
    let (from, from_m, from_road_m) = endpoint(&net, "from", a.from.as_ref())?;
    let (to, to_m, to_road_m) = endpoint(&net, "to", a.to.as_ref())?;
    let costs = Costs::new(&net, &v)?;
    let req = Request { origin: from, destination: to, weight, objective: a.objective, pareto: a.pareto, max_labels };
    let t0 = std::time::Instant::now();
    let p = plan(&net, &costs, &v, &req)?;
    let query_ms = t0.elapsed().as_secs_f64() * 1e3;
    let objective = serde_json::to_value(a.objective).expect("serializable");
    let objective = objective.as_str().unwrap_or("");
    if let Some(dir) = &a.export {
        export(&net, &p, objective, dir)?;
    }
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
            "routes": routes_json(&net, &p, objective),
            "query_ms": query_ms,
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

/// One line of a `--pairs` file: its line and the two points.
struct Pair {
    line: usize,
    from: (f64, f64),
    to: (f64, f64),
}

const PAIRS_HEADER: [&str; 4] = ["from_lon", "from_lat", "to_lon", "to_lat"];

/// A CSV of `from_lon,from_lat,to_lon,to_lat` (the header is optional).
fn read_pairs(file: &str, text: &str) -> Result<Vec<Pair>, Failure> {
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let line = i + 1;
        let cells: Vec<&str> = l.trim_start_matches('\u{feff}').split(',').map(str::trim).collect();
        if l.trim().is_empty() || (out.is_empty() && cells == PAIRS_HEADER) {
            continue;
        }
        if cells.len() != 4 {
            return Err(Error::line(file, line, format!("expected 4 cells {}, got {}", PAIRS_HEADER.join(","), cells.len())).into());
        }
        let mut x = [0.0; 4];
        for (k, c) in cells.iter().enumerate() {
            x[k] = c.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| Error::line(file, line, format!("{}: expected a number, got `{c}`", PAIRS_HEADER[k])))?;
        }
        for (k, lim) in [(0, 180.0), (1, 90.0), (2, 180.0), (3, 90.0)] {
            if x[k].abs() > lim {
                return Err(Error::line(file, line, format!("{}: expected degrees within ±{lim}, got {}", PAIRS_HEADER[k], x[k])).into());
            }
        }
        out.push(Pair { line, from: (x[0], x[1]), to: (x[2], x[3]) });
    }
    if out.is_empty() {
        return Err(Error::input(file, format!("no pairs: expected lines of {}", PAIRS_HEADER.join(","))).into());
    }
    Ok(out)
}

/// One JSON object a line for each pair: its points, routes and the query's
/// time (the search and the simulations; the pieces' costs are computed
/// once for the run). A pair that cannot be routed is a line with its
/// `error`, and the run goes on; the command then fails saying how many.
/// The plan's routes as the list: each with its `label`
/// (`fastest`, `least_energy`, …, `weighted`, `pareto`), its time,
/// distance, simulated and searched energy, edges and drawing.
fn routes_json(net: &Network, p: &Plan, objective: &str) -> Vec<serde_json::Value> {
    labelled(p, objective)
        .into_iter()
        .map(|(label, _, f)| {
            let s = &f.result.summary;
            serde_json::json!({ "label": label, "time_s": s.time_s, "distance_m": s.distance_m, "energy_kj": s.energy_kj, "search_energy_kj": f.estimate[1], "edges": f.edges, "coordinates": coordinates(net, f) })
        })
        .collect()
}

fn run_pairs(net: &Network, v: &Vehicle, costs: &Costs, pairs: &[Pair], base: &Request) -> Result<(), Failure> {
    let objective = serde_json::to_value(base.objective).expect("serializable");
    let objective = objective.as_str().unwrap_or("");
    let mut failed = 0;
    for pair in pairs {
        let t0 = std::time::Instant::now();
        let one = || -> Result<serde_json::Value, Error> {
            let (from, from_m) = snap_point(net, "from", pair.from.0, pair.from.1)?;
            let (to, to_m) = snap_point(net, "to", pair.to.0, pair.to.1)?;
            let p = plan(net, costs, v, &Request { origin: from, destination: to, ..base.clone() })?;
            let query_ms = t0.elapsed().as_secs_f64() * 1e3;
            let routes = routes_json(net, &p, objective);
            let point = |x: usize, d: f64| serde_json::json!({ "vertex": x, "lon": net.vertices[x].lon_deg, "lat": net.vertices[x].lat_deg, "snapped_m": d });
            Ok(serde_json::json!({ "line": pair.line, "from": point(from, from_m), "to": point(to, to_m), "routes": routes, "query_ms": query_ms }))
        };
        let doc = one().unwrap_or_else(|e| {
            failed += 1;
            serde_json::json!({ "line": pair.line, "error": e.to_string() })
        });
        write_stdout(&[&doc.to_string(), "\n"])?;
    }
    if failed > 0 {
        return Err(Error::input("route --pairs", format!("{failed} of {} pairs could not be routed (their lines say why)", pairs.len())).into());
    }
    Ok(())
}

//! The routes between two vertices for one vehicle: the fastest, the least
//! of the objective (energy, GHG or PEU), the best by the weight slider, and
//! on request the time–objective Pareto set. Each is found by search and
//! re-cost along the state the path carries ([`shortest_carried`]), so its
//! estimate is its pieces' carried sum; each found path is simulated again
//! as one route (`cost::route_of`), and that simulation is what a route's
//! energy is, the estimate reported beside it.
//!
//! The weighted route minimises w·O/|O*| + (1 − w)·T/T*, with O* the least
//! objective value and T* the least time of any path between the two
//! vertices (|O*| floored as `rank` floors it). With O* and T* fixed this
//! ranks paths exactly as `rank::rank_inputs` ranks routes when the best of
//! all paths is among them: the same score, less a constant.

use ecoroute_model::rank::Objective;
use ecoroute_model::vehicle::PowertrainKind;
use ecoroute_model::{simulate, Error, Result, SimOptions, SimResult, Vehicle};
use ecoroute_spec::network::Network;

use crate::cost::{carried_pieces, linear, path_cost, route_of, Branch, Costs, Raw};
use crate::graph::{Cost, Graph, Path, SearchError};

/// The default cap on the Pareto search's labels.
pub const MAX_LABELS: usize = 2_000_000;

#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    pub origin: usize,
    pub destination: usize,
    /// 0 = fastest … 1 = least objective.
    pub weight: f64,
    pub objective: Objective,
    pub pareto: bool,
    pub max_labels: usize,
}

/// One found route.
#[derive(Debug, Clone)]
pub struct Found {
    /// `fastest`, `least` (of the objective), `weighted` or `pareto`.
    pub kind: &'static str,
    pub edges: Vec<usize>,
    pub vertices: Vec<usize>,
    /// The search's sum over pieces: time s, energy kJ, GHG g, PEU kWh.
    pub estimate: Cost,
    /// The whole route simulated at once.
    pub result: SimResult,
}

impl Found {
    /// (simulated − estimate) / |simulated| × 100 of the energy, %.
    pub fn energy_delta_pct(&self) -> f64 {
        let s = self.result.summary.energy_kj;
        100.0 * (s - self.estimate[1]) / s.abs().max(Objective::Energy.floor())
    }
}

#[derive(Debug, Clone)]
pub struct Plan {
    pub fastest: Found,
    pub least: Found,
    pub weighted: Found,
    /// Fastest first; empty unless requested.
    pub pareto: Vec<Found>,
    /// T* (s) and |O*| (floored, the objective's unit) of the weighted score.
    pub time_scale_s: f64,
    pub objective_scale: f64,
}

/// The cost vector's index of an objective.
pub fn index(o: Objective) -> usize {
    match o {
        Objective::Energy => 1,
        Objective::Ghg => 2,
        Objective::Peu => 3,
    }
}

fn search_error(net: &Network, e: SearchError) -> Error {
    match e {
        SearchError::NegativeCycle(c) => {
            let edges: Vec<String> = c.iter().take(12).map(|e| format!("{} ({}->{})", e, net.edges[*e].from, net.edges[*e].to)).collect();
            Error::input("route search", format!("the cost model has a cycle of negative cost through edges {}: no least-cost route exists", edges.join(", ")))
        }
        SearchError::TooManyLabels(n) => Error::input("route search", format!("the Pareto search kept more than {n} labels; choose closer points or drop --pareto")),
    }
}

fn shortest(net: &Network, g: &Graph, k: &Cost, r: &Request) -> Result<Path> {
    g.shortest(k).map_err(|e| search_error(net, e))?.ok_or_else(|| Error::input("route", format!("no path from vertex {} to vertex {} in the network", r.origin, r.destination)))
}

/// The most searches [`shortest_carried`] runs for one route.
pub const MAX_RECOST: usize = 50;

fn dot(k: &Cost, c: &Cost) -> f64 {
    k.iter().zip(c).map(|(a, b)| a * b).sum()
}

/// A path found by [`shortest_carried`].
#[derive(Debug, Clone)]
pub struct Carried {
    /// Its edges, and its cost in the search's linear form.
    pub path: Path,
    /// Its pieces' summed time, fuel and battery energy from the carried
    /// state (None for a BEV, whose pieces carry nothing that matters).
    pub raw: Option<Raw>,
    /// How many searches it took.
    pub searches: usize,
}

/// The path of least `k·cost` when every path the search returns has its
/// own pieces costed from the state it really carries (`carried_pieces`):
/// search, re-cost the found path's arcs in a copy of the graph, search
/// again, until the path found is one whose arcs are already re-costed (it
/// is then the least of the copy's costs, and its cost is its pieces'
/// carried sum). A car with an engine carries state across pieces (the
/// PHEV's mode and timer above all, docs/routing.md "Agreement"); a BEV's
/// pieces are already the carried ones. After [`MAX_RECOST`] searches the
/// least re-costed path found is returned.
pub fn shortest_carried(net: &Network, v: &Vehicle, g: &Graph, branch: Branch, k: &Cost, r: &Request) -> Result<Carried> {
    let mut p = shortest(net, g, k, r)?;
    if v.kind == PowertrainKind::Bev {
        return Ok(Carried { path: p, raw: None, searches: 1 });
    }
    let mut g = g.clone();
    let mut best: Option<Carried> = None;
    for n in 1..=MAX_RECOST {
        let raw = carried_pieces(v, net, &p.states)?;
        let pieces: Vec<Cost> = raw.iter().map(|x| linear(v, x, branch)).collect();
        let total = sum(&raw);
        let exact = linear(v, &total, branch);
        let (e, s) = (dot(k, &exact), dot(k, &p.cost));
        let converged = (e - s).abs() <= 1e-9 * (1.0 + e.abs());
        set(&mut g.starts, p.states[0], pieces[0]);
        for (i, w) in p.states.windows(2).enumerate() {
            g.set_arc(w[0], w[1], pieces[i + 1]);
        }
        set(&mut g.ends, *p.states.last().expect("a path has an edge"), pieces[pieces.len() - 1]);
        if best.as_ref().map_or(true, |b| e < dot(k, &b.path.cost)) {
            best = Some(Carried { path: Path { states: p.states.clone(), cost: exact }, raw: Some(total), searches: n });
        }
        if converged || n == MAX_RECOST {
            let mut out = best.expect("one path at least");
            out.searches = n;
            return Ok(out);
        }
        p = shortest(net, &g, k, r)?;
    }
    unreachable!("the loop returns at MAX_RECOST")
}

/// The path of least `k·cost` in the cost the whole route's summary uses:
/// [`shortest_carried`] in each linear form the vehicle's energy has
/// (`cost::Branch`), and the `seeds` (routes already found for the same
/// pair), the least by `cost::path_cost` of their carried sums. The
/// re-costing is exact for each path it costs but not a search over all
/// paths' carried costs, so a route found before (the fastest, for the
/// least) is kept when it carries less. Its `cost` is that path cost.
pub fn least_path(net: &Network, v: &Vehicle, costs: &Costs, k: &Cost, seeds: &[&Path], r: &Request) -> Result<Carried> {
    let mut best: Option<Carried> = None;
    let mut keep = |c: Carried| {
        if best.as_ref().map_or(true, |b| dot(k, &c.path.cost) < dot(k, &b.path.cost)) {
            best = Some(c);
        }
    };
    // Time alone is the same in both forms: one search finds its path.
    let time_only = k[1..].iter().all(|x| *x == 0.0);
    for c in std::iter::once(costs).chain(costs.charged.as_deref().filter(|_| !time_only)) {
        let mut found = shortest_carried(net, v, &c.between(net, r.origin, r.destination), c.branch, k, r)?;
        let raw = match found.raw {
            Some(raw) => raw,
            None => sum(&carried_pieces(v, net, &found.path.states)?),
        };
        found.path.cost = path_cost(v, &raw);
        found.raw = Some(raw);
        keep(found);
    }
    for p in seeds {
        keep(Carried { path: (*p).clone(), raw: None, searches: 0 });
    }
    Ok(best.expect("a vehicle has one linear form at least"))
}

/// The time–objective Pareto set: the bi-criteria search's routes on the
/// pieces' costs and the fastest, least and weighted routes, each costed
/// from the state it carries (a BEV's as found), less those another of them
/// dominates, fastest first. Exact for a BEV; for a car with an engine it
/// is the non-dominated set of these candidates.
fn pareto_carried(net: &Network, v: &Vehicle, costs: &Costs, k: &Cost, found: [&Path; 3], r: &Request) -> Result<Vec<Path>> {
    let front = costs.between(net, r.origin, r.destination).pareto(k, r.max_labels).map_err(|e| search_error(net, e))?;
    let mut all: Vec<Path> = Vec::with_capacity(front.len() + 3);
    for p in front {
        let cost = path_cost(v, &sum(&carried_pieces(v, net, &p.states)?));
        all.push(Path { states: p.states, cost });
    }
    all.extend(found.into_iter().cloned());
    all.sort_by(|a, b| a.cost[0].total_cmp(&b.cost[0]).then(dot(k, &a.cost).total_cmp(&dot(k, &b.cost))));
    all.dedup_by(|a, b| a.states == b.states);
    let mut out: Vec<Path> = Vec::new();
    for p in all {
        // In time order, a path is kept when its objective is below every kept one's.
        if out.last().map_or(true, |q| dot(k, &p.cost) < dot(k, &q.cost) - 1e-12 * (1.0 + dot(k, &q.cost).abs())) {
            out.push(p);
        }
    }
    Ok(out)
}

fn sum(raw: &[Raw]) -> Raw {
    raw.iter().fold([0.0; 3], |s, x| [s[0] + x[0], s[1] + x[1], s[2] + x[2]])
}

/// Sets the cost of the arc to `to` in a list of arcs.
fn set(list: &mut [(usize, Cost)], to: usize, c: Cost) {
    if let Some(x) = list.iter_mut().find(|(t, _)| *t == to) {
        x.1 = c;
    }
}

/// Simulates a found path as one route.
pub fn found(net: &Network, v: &Vehicle, kind: &'static str, p: Path) -> Result<Found> {
    let route = route_of(net, &p.states, kind)?;
    let result = simulate(v, &route, &SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: false })?;
    let mut vertices = vec![net.edges[p.states[0]].from];
    vertices.extend(p.states.iter().map(|e| net.edges[*e].to));
    Ok(Found { kind, edges: p.states, vertices, estimate: p.cost, result })
}

/// The routes of a request (the module's definitions).
pub fn plan(net: &Network, costs: &Costs, v: &Vehicle, r: &Request) -> Result<Plan> {
    if !(0.0..=1.0).contains(&r.weight) {
        return Err(Error::field("route", "weight", format!("expected a number from 0 (fastest) to 1 (least energy), got {}", r.weight)));
    }
    for (name, x) in [("from", r.origin), ("to", r.destination)] {
        if x >= net.vertices.len() {
            return Err(Error::field("route", name, format!("vertex {x} is not in the network (it has {} vertices, 0 to {})", net.vertices.len(), net.vertices.len().saturating_sub(1))));
        }
    }
    if r.origin == r.destination {
        return Err(Error::input("route", format!("the origin and the destination are the same vertex ({})", r.origin)));
    }
    let o = index(r.objective);
    let mut unit = [0.0; 4];
    unit[0] = 1.0;
    // Time is exact piece by piece; the fastest path's energy estimate is
    // its carried pieces' (the tie-break among equal times is the search's).
    let fastest = least_path(net, v, costs, &unit, &[], r)?.path;
    let mut unit_o = [0.0; 4];
    unit_o[o] = 1.0;
    let least = least_path(net, v, costs, &unit_o, &[&fastest], r)?.path;
    let time_scale_s = fastest.cost[0];
    let objective_scale = least.cost[o].abs().max(r.objective.floor());
    let mut k = [0.0; 4];
    k[0] = (1.0 - r.weight) / time_scale_s;
    k[o] = r.weight / objective_scale;
    let weighted = least_path(net, v, costs, &k, &[&fastest, &least], r)?.path;
    let pareto = if r.pareto { pareto_carried(net, v, costs, &unit_o, [&fastest, &least, &weighted], r)? } else { Vec::new() };
    Ok(Plan {
        fastest: found(net, v, "fastest", fastest)?,
        least: found(net, v, "least", least)?,
        weighted: found(net, v, "weighted", weighted)?,
        pareto: pareto.into_iter().map(|p| found(net, v, "pareto", p)).collect::<Result<_>>()?,
        time_scale_s,
        objective_scale,
    })
}

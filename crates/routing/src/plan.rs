//! The routes between two vertices for one vehicle: the fastest, the least
//! of the objective (energy, GHG or PEU), the best by the weight slider, and
//! on request the time–objective Pareto set. Each found path is simulated
//! again as one route (`cost::route_of`), and that simulation is what a
//! route's energy is; the search's own sum is reported beside it.
//!
//! The weighted route minimises w·O/|O*| + (1 − w)·T/T*, with O* the least
//! objective value and T* the least time of any path between the two
//! vertices (|O*| floored as `rank` floors it). With O* and T* fixed this
//! ranks paths exactly as `rank::rank_inputs` ranks routes when the best of
//! all paths is among them: the same score, less a constant.

use ecoroute_model::rank::Objective;
use ecoroute_model::{simulate, Error, Result, SimOptions, SimResult, Vehicle};
use ecoroute_spec::network::Network;

use crate::cost::{route_of, Costs};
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
    let g = costs.between(net, r.origin, r.destination);
    let o = index(r.objective);
    let mut unit = [0.0; 4];
    unit[0] = 1.0;
    let fastest = shortest(net, &g, &unit, r)?;
    let mut unit_o = [0.0; 4];
    unit_o[o] = 1.0;
    let least = shortest(net, &g, &unit_o, r)?;
    let time_scale_s = fastest.cost[0];
    let objective_scale = least.cost[o].abs().max(r.objective.floor());
    let mut k = [0.0; 4];
    k[0] = (1.0 - r.weight) / time_scale_s;
    k[o] = r.weight / objective_scale;
    let weighted = shortest(net, &g, &k, r)?;
    let pareto = if r.pareto { g.pareto(&unit_o, r.max_labels).map_err(|e| search_error(net, e))? } else { Vec::new() };
    Ok(Plan {
        fastest: found(net, v, "fastest", fastest)?,
        least: found(net, v, "least", least)?,
        weighted: found(net, v, "weighted", weighted)?,
        pareto: pareto.into_iter().map(|p| found(net, v, "pareto", p)).collect::<Result<_>>()?,
        time_scale_s,
        objective_scale,
    })
}

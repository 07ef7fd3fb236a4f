//! What driving a network costs a vehicle, piece by piece, so that a path's
//! cost is the sum of its pieces' (docs/routing.md, "Cost model").
//!
//! Each edge is driven at its posted speed with its grade. The speed at a
//! vertex between edge a and edge b (the junction speed) is:
//! - 0 (a stop) at a vertex tagged `traffic_signals` or `stop`, where a
//!   road meets or leaves a major road (`network::MAJOR_CLASSES`) from or to
//!   a minor one, and at a turn of more than [`STOP_TURN_DEG`] (a U-turn);
//! - at most [`TURN_SPEED_MPS`] at a turn of more than [`SLOW_TURN_DEG`]
//!   (the heading a arrives with against the heading b leaves with);
//! - otherwise the lower of the two edges' middle speeds ([`middle_speed`]:
//!   the posted speed, lower on an edge too short to reach it from rest).
//!
//! The speed changes at [`ACCEL_MPS2`] and [`DECEL_MPS2`] next to the
//! vertex; the middle speed keeps every change within them. The trip
//! starts and ends at rest. Cutting every edge at its middle, where the
//! speed is always the edge's middle speed, makes the pieces independent: a start
//! piece (rest → middle of the first edge), one transition piece per pair
//! of consecutive edges (middle of a → vertex → middle of b) and an end
//! piece (middle of the last edge → rest). The route of a path is the
//! concatenation of its pieces' nodes, exactly.

use ecoroute_model::fuel::{ELECTRICITY_GHG_WTW_G_PER_KWH, ELECTRICITY_PEU_WTW_KWH_PER_KWH};
use ecoroute_model::model::Form;
use ecoroute_model::sim::{run_from, State, Summary};
use ecoroute_model::units::{J_PER_KWH, MPS_PER_KPH};
use ecoroute_model::vehicle::{PowertrainKind, Vehicle};
use ecoroute_model::{simulate, Node, Result, Route, SimOptions};
use ecoroute_spec::network::Network;

use std::borrow::Cow;
use std::collections::HashMap;

use crate::graph::{Cost, Graph};

/// Acceleration after a slower vertex, m/s².
pub const ACCEL_MPS2: f64 = 1.0;
/// Deceleration before a slower vertex, m/s².
pub const DECEL_MPS2: f64 = 1.5;
/// A turn sharper than this is a U-turn: a stop, degrees.
pub const STOP_TURN_DEG: f64 = 150.0;
/// A turn sharper than this is taken at [`TURN_SPEED_MPS`] at most, degrees.
pub const SLOW_TURN_DEG: f64 = 45.0;
/// The speed of a turn, m/s (20 km/h).
pub const TURN_SPEED_MPS: f64 = 20.0 * MPS_PER_KPH;

/// The change of heading from a's arrival to b's departure, 0..=180 degrees.
pub fn turn_deg(net: &Network, a: usize, b: usize) -> f64 {
    let d = (net.edges[b].heading_start_deg - net.edges[a].heading_end_deg).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// The speed at the middle of edge e, m/s: its posted speed, or on an edge
/// too short to reach that from rest at [`ACCEL_MPS2`] within half its
/// length, the speed it does reach. Every speed change of a piece then
/// stays within [`ACCEL_MPS2`] (and [`DECEL_MPS2`], which is larger), even
/// from a stop onto a short edge.
pub fn middle_speed(net: &Network, e: usize) -> f64 {
    let e = &net.edges[e];
    e.speed_mps.min((ACCEL_MPS2 * e.length_m).sqrt())
}

/// The speed at the vertex between edges a and b (the module's rule), m/s.
pub fn junction_speed(net: &Network, a: usize, b: usize) -> f64 {
    let ea = &net.edges[a];
    let turn = turn_deg(net, a, b);
    if net.vertices[ea.to].stop || net.is_major(a) != net.is_major(b) || turn > STOP_TURN_DEG {
        return 0.0;
    }
    let v = middle_speed(net, a).min(middle_speed(net, b));
    if turn > SLOW_TURN_DEG {
        v.min(TURN_SPEED_MPS)
    } else {
        v
    }
}

/// Nodes (distance from the piece's start, speed) of edge e's second half,
/// from its middle speed to `j` at its end.
fn exit_half(net: &Network, e: usize, j: f64, out: &mut Vec<Node>, x0: f64) {
    let (half, v, g) = (0.5 * net.edges[e].length_m, middle_speed(net, e), net.edges[e].grade_pct);
    let d = (v * v - j * j) / (2.0 * DECEL_MPS2);
    push(out, x0, v, g);
    if d > 1e-9 && d < half - 1e-9 {
        push(out, x0 + half - d, v, g);
    }
    // The vertex takes the next edge's grade; a caller overwrites it.
    push(out, x0 + half, j, g);
}

/// Nodes of edge e's first half, from `j` at its start to its middle speed
/// (the start node is the caller's).
fn entry_half(net: &Network, e: usize, j: f64, out: &mut Vec<Node>, x0: f64) {
    let (half, v, g) = (0.5 * net.edges[e].length_m, middle_speed(net, e), net.edges[e].grade_pct);
    let d = (v * v - j * j) / (2.0 * ACCEL_MPS2);
    if d > 1e-9 && d < half - 1e-9 {
        push(out, x0 + d, v, g);
    }
    push(out, x0 + half, v, g);
}

fn push(out: &mut Vec<Node>, x: f64, v: f64, g: f64) {
    out.push(Node { distance_m: x, speed_mps: v, grade_pct: g, idle_s: 0.0 });
}

/// The piece between edges: `None` for the trip's start or end.
fn piece(net: &Network, a: Option<usize>, b: Option<usize>, out: &mut Vec<Node>) {
    let x0 = out.last().map_or(0.0, |n| n.distance_m);
    let j = match (a, b) {
        (Some(a), Some(b)) => junction_speed(net, a, b),
        _ => 0.0,
    };
    match a {
        Some(a) => {
            if !out.is_empty() {
                out.pop(); // the middle of a, already there
            }
            exit_half(net, a, j, out, x0);
        }
        None => push(out, x0, 0.0, 0.0),
    }
    if let Some(b) = b {
        out.last_mut().expect("a piece has its first node").grade_pct = net.edges[b].grade_pct;
        let x = out.last().map_or(0.0, |n| n.distance_m);
        entry_half(net, b, j, out, x);
    }
}

/// The nodes of one piece: `None` for the trip's start (a) or end (b).
pub fn piece_nodes(net: &Network, a: Option<usize>, b: Option<usize>) -> Vec<Node> {
    let mut nodes = Vec::with_capacity(6);
    piece(net, a, b, &mut nodes);
    nodes
}

/// The route of a path of edges: its pieces' nodes, concatenated.
pub fn route_of(net: &Network, edges: &[usize], name: &str) -> Result<Route> {
    let mut nodes = Vec::with_capacity(edges.len() * 5 + 2);
    piece(net, None, edges.first().copied(), &mut nodes);
    for w in edges.windows(2) {
        piece(net, Some(w[0]), Some(w[1]), &mut nodes);
    }
    piece(net, edges.last().copied(), None, &mut nodes);
    Route::new(name, nodes)
}

/// What a piece drives: time s, fuel kJ and battery internal energy kJ,
/// which add up over pieces.
pub type Raw = [f64; 3];

/// Which linear form of a PHEV's energy a cost vector uses. A route's
/// energy in the default form is its fuel plus E/η where its net battery
/// energy E ≥ 0, and its SOC-corrected fuel (F + k_soc·E) where the route
/// charged the battery (`sim::Summary::energy_kj`): the lesser of the two
/// linear forms whenever k_soc ≥ 1/η, so the least of it over all paths is
/// the lesser of two additive searches' (`plan`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// Fuel + E/η (a BEV: E/η; a conventional car: fuel; the thesis form's
    /// PHEV: F + k_soc·E, its only form).
    Depleting,
    /// A default-form PHEV's F + k_soc·E, GHG and PEU on the fuel side.
    Charged,
}

/// The search's cost of a simulated piece: time, and energy, GHG and PEU
/// linear in the piece's fuel and battery energy so that they add up over
/// pieces. A BEV's energy is its battery's internal energy through the
/// charger (E/η, negative where it regenerates); a conventional car's its
/// fuel; a PHEV's fuel plus the grid energy of the battery it drew (the
/// default form) or its SOC-corrected fuel (the thesis form), as
/// `sim::Summary::energy_kj` charges a route that depleted the battery.
pub fn linear_cost(v: &Vehicle, s: &Summary) -> Cost {
    linear(v, &[s.time_s, s.fuel_kj, s.battery_internal_net_kj], Branch::Depleting)
}

/// A piece's (or a sum of pieces') cost vector in one linear form.
pub fn linear(v: &Vehicle, r: &Raw, branch: Branch) -> Cost {
    let [time_s, fuel_kj, e_int_kj] = *r;
    let eta = v.battery.as_ref().map_or(1.0, |b| b.charger_efficiency);
    let (fuel, grid) = match v.kind {
        PowertrainKind::Conventional => (fuel_kj, 0.0),
        PowertrainKind::Bev => (0.0, e_int_kj / eta),
        PowertrainKind::Phev if v.model.form == Form::Thesis || branch == Branch::Charged => (fuel_kj + v.k_soc * e_int_kj, 0.0),
        PowertrainKind::Phev => (fuel_kj, e_int_kj / eta),
    };
    sides(v, time_s, fuel, grid)
}

/// The cost vector of a time s and fuel- and grid-side energies kJ.
fn sides(v: &Vehicle, time_s: f64, fuel: f64, grid: f64) -> Cost {
    let fp = v.fuel().map(|f| f.properties());
    let kwh = 1000.0 / J_PER_KWH;
    let ghg = fp.map_or(0.0, |p| p.ghg_wtw_g_per_kwh * fuel * kwh) + ELECTRICITY_GHG_WTW_G_PER_KWH * grid * kwh;
    let peu = fp.map_or(0.0, |p| p.peu_wtw_kwh_per_kwh * fuel * kwh) + ELECTRICITY_PEU_WTW_KWH_PER_KWH * grid * kwh;
    [time_s, fuel + grid, ghg, peu]
}

/// Whether a vehicle's energy has the two linear forms of [`Branch`].
pub fn has_charged_branch(v: &Vehicle) -> bool {
    v.kind == PowertrainKind::Phev && v.model.form == Form::Default
}

/// The cost of a whole path from its summed pieces, in the form the
/// whole route's summary uses: a default-form PHEV route that charged its
/// battery in [`Branch::Charged`]; a BEV route that charged it on the net
/// (downhill) returns the energy through the charger, E·η, in the default
/// form's charger (`sim::finish`). Both are increasing in E, so the path of
/// least energy is the same as in the linear form.
pub fn path_cost(v: &Vehicle, r: &Raw) -> Cost {
    if v.kind == PowertrainKind::Bev && r[2] < 0.0 && v.model.charger == Form::Default {
        let eta = v.battery.as_ref().map_or(1.0, |b| b.charger_efficiency);
        return sides(v, r[0], 0.0, r[2] * eta);
    }
    linear(v, r, if has_charged_branch(v) && r[2] < 0.0 { Branch::Charged } else { Branch::Depleting })
}

/// The pieces of a path (start, each transition, end) each simulated from
/// the state the path really arrives with: the powertrain state carried
/// from the route's start, as the whole route's simulation carries it
/// (gear, throttle memory, the PHEV's mode and its timer, the SOC). Their
/// sum is the whole route's time, fuel and battery energy.
pub fn carried_pieces(v: &Vehicle, net: &Network, edges: &[usize]) -> Result<Vec<Raw>> {
    let mut st = State::new(v.battery.as_ref().map_or(0.0, |b| b.soc_initial_pct));
    let mut out = Vec::with_capacity(edges.len() + 1);
    let mut run = |a: Option<usize>, b: Option<usize>| -> Result<()> {
        let s = run_from(v, &Route::new("piece", piece_nodes(net, a, b))?, &mut st);
        out.push([s.time_s, s.fuel_j / 1000.0, s.battery_internal_j / 1000.0]);
        Ok(())
    };
    run(None, edges.first().copied())?;
    for w in edges.windows(2) {
        run(Some(w[0]), Some(w[1]))?;
    }
    run(edges.last().copied(), None)?;
    Ok(out)
}

/// Every piece of a network simulated for one vehicle: the transitions as
/// the graph's arcs, and each edge's start and end pieces, in one linear
/// form; a default-form PHEV also has them in the charged form.
#[derive(Debug, Clone)]
pub struct Costs {
    /// Arcs between edges (states are edge indices); no starts or ends.
    pub graph: Graph<'static>,
    pub start: Vec<Cost>,
    pub end: Vec<Cost>,
    pub branch: Branch,
    /// The same pieces in [`Branch::Charged`] (a default-form PHEV).
    pub charged: Option<Box<Costs>>,
    /// How many distinct pieces were simulated.
    pub simulated: usize,
}

fn sim_raw(v: &Vehicle, nodes: Vec<Node>) -> Result<Raw> {
    let opts = SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: false };
    let s = simulate(v, &Route::new("piece", nodes)?, &opts)?.summary;
    Ok([s.time_s, s.fuel_kj, s.battery_internal_net_kj])
}

/// The lead-in before a piece of a car with an engine, s (at least the
/// PHEV's mode delay).
pub const LEAD_IN_S: f64 = 10.0;

/// Simulates one piece from the vehicle's initial state. With an engine, the
/// piece is driven after a lead-in of [`LEAD_IN_S`] (or a PHEV's longer mode
/// delay t_delay) at the piece's start speed, standing or cruising, whose
/// cost alone is then subtracted: the lead-in settles what the powertrain
/// carries from one node to the next (the gear, the throttle of the two
/// previous nodes, the PHEV's mode timer: a route begins with t_delay in CD,
/// 3.4.4.3, and without it no piece, being shorter, could leave CD).
fn piece_raw(v: &Vehicle, nodes: Vec<Node>) -> Result<Raw> {
    if v.kind == PowertrainKind::Bev {
        return sim_raw(v, nodes);
    }
    let delay = v.control.as_ref().map_or(0.0, |c| c.t_delay_s).max(LEAD_IN_S);
    let u = nodes[0].speed_mps;
    let lead = u * delay;
    let warm = if u == 0.0 {
        vec![Node { distance_m: 0.0, speed_mps: 0.0, grade_pct: nodes[0].grade_pct, idle_s: delay }, nodes[0]]
    } else {
        vec![nodes[0], Node { distance_m: lead, ..nodes[0] }]
    };
    let mut whole = warm.clone();
    whole.pop();
    whole.extend(nodes.iter().map(|n| Node { distance_m: n.distance_m + lead, ..*n }));
    let (w, p) = (sim_raw(v, warm)?, sim_raw(v, whole)?);
    Ok([p[0] - w[0], p[1] - w[1], p[2] - w[2]])
}

impl Costs {
    /// Simulates every piece of `net` for `v` (each from the vehicle's
    /// initial SOC, its mode timer elapsed: docs/routing.md).
    pub fn new(net: &Network, v: &Vehicle) -> Result<Costs> {
        let out = net.out_edges();
        // Pieces with the same nodes cost the same: each is simulated once
        // (a regular network repeats them; a real one mostly does not).
        let mut seen: HashMap<Vec<u64>, Raw> = HashMap::new();
        let mut raw = |a: Option<usize>, b: Option<usize>| -> Result<Raw> {
            let nodes = piece_nodes(net, a, b);
            let key: Vec<u64> = nodes.iter().flat_map(|n| [n.distance_m.to_bits(), n.speed_mps.to_bits(), n.grade_pct.to_bits()]).collect();
            if let Some(r) = seen.get(&key) {
                return Ok(*r);
            }
            let r = piece_raw(v, nodes)?;
            seen.insert(key, r);
            Ok(r)
        };
        let mut arcs = Vec::with_capacity(net.edges.len());
        let (mut start, mut end) = (Vec::with_capacity(net.edges.len()), Vec::with_capacity(net.edges.len()));
        for (a, e) in net.edges.iter().enumerate() {
            let mut list = Vec::with_capacity(out[e.to].len());
            for &b in &out[e.to] {
                list.push((b, raw(Some(a), Some(b))?));
            }
            arcs.push(list);
            start.push(raw(None, Some(a))?);
            end.push(raw(Some(a), None)?);
        }
        let simulated = seen.len();
        let form = |branch: Branch| {
            let lin = |r: &Raw| linear(v, r, branch);
            let arcs: Vec<Vec<(usize, Cost)>> = arcs.iter().map(|l| l.iter().map(|(b, r)| (*b, lin(r))).collect()).collect();
            Costs { graph: Graph { arcs: arcs.into(), ..Default::default() }, start: start.iter().map(lin).collect(), end: end.iter().map(lin).collect(), branch, charged: None, simulated }
        };
        let mut costs = form(Branch::Depleting);
        if has_charged_branch(v) {
            costs.charged = Some(Box::new(form(Branch::Charged)));
        }
        Ok(costs)
    }

    /// The graph from one vertex to another.
    /// The graph from one vertex to another (borrowing the arcs).
    pub fn between(&self, net: &Network, origin: usize, destination: usize) -> Graph<'_> {
        Graph {
            arcs: Cow::Borrowed(&self.graph.arcs),
            overlay: Default::default(),
            starts: (0..net.edges.len()).filter(|&e| net.edges[e].from == origin).map(|e| (e, self.start[e])).collect(),
            ends: (0..net.edges.len()).filter(|&e| net.edges[e].to == destination).map(|e| (e, self.end[e])).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ecoroute_spec::network::{Edge, Vertex};

    fn net(stop: bool, classes: [usize; 2], h: f64) -> Network {
        let v = |stop| Vertex { lon_deg: 0.0, lat_deg: 0.0, stop };
        let e = |from, to, class, h0: f64, speed| Edge { from, to, length_m: 200.0, speed_mps: speed, grade_pct: 1.0, class, heading_start_deg: h0, heading_end_deg: h0, geometry: vec![] };
        Network { name: "t".into(), attribution: String::new(), classes: vec!["residential".into(), "primary".into()], vertices: vec![v(false), v(stop), v(false)], edges: vec![e(0, 1, classes[0], 0.0, 10.0), e(1, 2, classes[1], h, 15.0)] }
    }

    #[test]
    fn the_junction_rule() {
        assert_eq!(junction_speed(&net(false, [0, 0], 10.0), 0, 1), 10.0);
        assert_eq!(junction_speed(&net(true, [0, 0], 10.0), 0, 1), 0.0);
        assert_eq!(junction_speed(&net(false, [0, 1], 10.0), 0, 1), 0.0);
        assert_eq!(junction_speed(&net(false, [1, 1], 90.0), 0, 1), TURN_SPEED_MPS);
        assert_eq!(junction_speed(&net(false, [1, 1], 180.0), 0, 1), 0.0);
        assert_eq!(turn_deg(&net(false, [0, 0], 350.0), 0, 1), 10.0);
    }

    #[test]
    fn a_path_route_is_its_pieces_and_its_time_their_sum() {
        let n = net(false, [0, 0], 10.0);
        let r = route_of(&n, &[0, 1], "p").unwrap();
        assert_eq!(r.nodes.first().unwrap().speed_mps, 0.0);
        assert_eq!(r.nodes.last().unwrap().speed_mps, 0.0);
        assert!((r.total_distance_m() - 400.0).abs() < 1e-9);
        let v = Vehicle::from_spec(&ecoroute_model::presets::preset("camaro-bev").unwrap()).unwrap();
        let pieces: Vec<Cost> = [(None, Some(0)), (Some(0), Some(1)), (Some(1), None)].iter().map(|&(a, b)| linear(&v, &piece_raw(&v, piece_nodes(&n, a, b)).unwrap(), Branch::Depleting)).collect();
        let whole = simulate(&v, &r, &SimOptions::default()).unwrap().summary;
        let t: f64 = pieces.iter().map(|c| c[0]).sum();
        assert!((t - whole.time_s).abs() < 1e-9, "{t} vs {}", whole.time_s);
        let e: f64 = pieces.iter().map(|c| c[1]).sum();
        assert!((e - whole.energy_kj).abs() < 0.01 * whole.energy_kj, "{e} vs {}", whole.energy_kj);
    }

    #[test]
    fn carried_pieces_add_up_to_the_whole_route() {
        let n = net(false, [0, 0], 10.0);
        let r = route_of(&n, &[0, 1], "p").unwrap();
        for id in ["camaro-phev", "volt-2012", "camaro-conv", "camaro-bev"] {
            let v = Vehicle::from_spec(&ecoroute_model::presets::preset(id).unwrap()).unwrap();
            let whole = simulate(&v, &r, &SimOptions::default()).unwrap().summary;
            let p = carried_pieces(&v, &n, &[0, 1]).unwrap();
            assert_eq!(p.len(), 3);
            let s: Vec<f64> = (0..3).map(|i| p.iter().map(|x| x[i]).sum()).collect();
            for (got, want) in s.iter().zip([whole.time_s, whole.fuel_kj, whole.battery_internal_net_kj]) {
                assert!((got - want).abs() < 1e-9 * (1.0 + want.abs()), "{id}: {s:?} vs {whole:?}");
            }
            let c = path_cost(&v, &[s[0], s[1], s[2]]);
            assert!((c[1] - whole.energy_kj).abs() < 1e-9 * (1.0 + whole.energy_kj.abs()), "{id}: {} vs {}", c[1], whole.energy_kj);
        }
    }
}

//! Eco-routing on a road network (docs/routing.md): per-transition costs
//! for a vehicle from the node model (`cost`), exact searches on the
//! edge-based graph (`graph`), and the fastest, least-energy, weighted and
//! Pareto routes, each re-simulated as one route (`plan`), and points
//! snapped to the network (`points`).

pub mod graph;
pub mod cost;
pub mod plan;
pub mod points;

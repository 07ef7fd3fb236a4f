//! ecoroute: the backward-facing, node-based powertrain energy model of
//! Tamaro (Virginia Tech), "Vehicle Powertrain Model to Predict Energy
//! Consumption for Ecorouting Purposes", for conventional vehicles, BEVs and
//! parallel PHEVs, with its readers, the sim-to-real diagnosis and the JSON
//! API of the page.
//!
//! A facade over the layers in `crates/` (ARCHITECTURE.md): the `ecoroute`
//! command, the tests and the reports use the layers through it. The
//! development tools (`ecoroute-lab`, `ecoroute-synth`) are not part of it.

pub use ecoroute_api as api;
pub use ecoroute_diagnosis as diagnosis;
pub use ecoroute_io as io;
pub use ecoroute_routing as routing;
pub use ecoroute_model::{balance, components, error, flows, form, fuel, glider, model, numeric, powertrain, presets, profile, rank, route, sim, units, vehicle};

pub use error::{Error, Result};
pub use route::{Node, Route};
pub use sim::{simulate, SimOptions, SimResult};
pub use vehicle::{Vehicle, VehicleSpec};

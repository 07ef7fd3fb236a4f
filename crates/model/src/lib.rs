//! The backward-facing, node-based powertrain energy model of Tamaro
//! (Virginia Tech), "Vehicle Powertrain Model to Predict Energy Consumption
//! for Ecorouting Purposes", for conventional vehicles, BEVs and parallel
//! PHEVs. Equation and table numbers in comments refer to it.
//!
//! It does no I/O and has no platform code: it compiles unchanged for the
//! host and for `wasm32-unknown-unknown`. The spec types it simulates come
//! from `ecoroute-spec` and are re-exported here.

pub use ecoroute_spec::{error, form, fuel, numeric, presets, route, units};

pub mod balance;
pub mod components;
pub mod flows;
pub mod glider;
pub mod model;
pub mod powertrain;
pub mod profile;
pub mod rank;
pub mod sim;
pub mod vehicle;

pub use error::{Error, Result};
pub use route::{Node, Route};
pub use sim::{simulate, SimOptions, SimResult};
pub use vehicle::{Vehicle, VehicleSpec};

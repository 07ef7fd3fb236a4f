//! The public description of a car and a route: the vehicle spec (Table
//! H-1's inputs), the model's forms and switches, the route's nodes, fuels,
//! units and errors. Pure data with no physics, so that the synthetic-trip
//! generator (`ecoroute-synth`) can describe the same car as the model
//! without being able to use the model.

pub mod error;
pub mod form;
pub mod fuel;
pub mod network;
pub mod numeric;
pub mod presets;
pub mod route;
pub mod units;
pub mod vehicle;

pub use error::{Error, Result};
pub use route::{Node, Route};
pub use vehicle::VehicleSpec;

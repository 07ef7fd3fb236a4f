//! One module per physical component, each with its parameters (derived from
//! the spec) and the power equations of its thesis section.

pub mod battery;
pub mod driveline;
pub mod engine;
pub mod motor;
pub mod regen;
pub mod transmission;

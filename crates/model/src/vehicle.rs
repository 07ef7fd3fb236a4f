//! Vehicle description: the serialized *spec* (Table H-1 required inputs plus
//! optional overrides, units in the field names) and the derived, validated,
//! SI-only [`Vehicle`] the simulation uses (Table H-2).
//!
//! Internal types are not the serialized types: `VehicleSpec` is what a preset
//! file or the page sends; `Vehicle::from_spec` converts units once, fills
//! every derived parameter from the thesis' rules and rejects impossible values
//! with the name of the field.


pub use ecoroute_spec::vehicle::*;

use crate::components::battery::Battery;
use crate::components::driveline::Driveline;
use crate::components::engine::Engine;
use crate::components::motor::Motor;
use crate::components::regen::Regen;
use crate::components::transmission::Transmission;
use crate::error::{check, Error, Result};
use crate::fuel::Fuel;
use crate::glider::Glider;
use crate::model::Model;

/// Hybrid control parameters in SI (Table 3-15).
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    pub motor_position: MotorPosition,
    pub t_delay_s: f64,
    pub t_eng_extra_nm: f64,
    pub t_eng_min_nm: f64,
}

/// The derived, validated vehicle: SI units, every Table H-2 value filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    pub id: String,
    pub name: String,
    pub kind: PowertrainKind,
    /// The form of each sub-model.
    pub model: Model,
    pub glider: Glider,
    pub driveline: Driveline,
    pub regen: Option<Regen>,
    pub motor: Option<Motor>,
    pub battery: Option<Battery>,
    pub transmission: Option<Transmission>,
    pub engine: Option<Engine>,
    pub control: Option<Control>,
    pub accessory_w: f64,
    /// A load on top of the spec's accessories (a heater, A/C: what a
    /// measured trip adds to the car), W; 0 from a spec. Drawn as
    /// `accessory_w` is, except that an engine braking in overrun drives it
    /// from the braking power, so that it costs no fuel there: a real
    /// engine's closed-throttle (or cut-off) fuel does not rise with the load
    /// it carries while the wheels drive it. The thesis' own load stays on
    /// the engine in every case (3.3.3, 3.3.7.4).
    pub extra_accessory_w: f64,
    /// SOC correction factor (Eq 3-81); 3 for the HEVT Camaro (3.5.2.1).
    pub k_soc: f64,
}


impl Vehicle {
    /// Validates a spec and derives every parameter (Table H-2).
    pub fn from_spec(spec: &VehicleSpec) -> Result<Vehicle> {
        let ctx = format!("vehicle `{}`", spec.id);
        let ctx = ctx.as_str();
        let kind = spec.powertrain;
        let electrified = kind != PowertrainKind::Conventional;
        let has_engine = kind != PowertrainKind::Bev;

        let glider = Glider::from_spec(ctx, &spec.glider)?;
        let model = Model::from_spec(spec.model.as_ref());

        let need = |present: bool, field: &str, why: &str| -> Result<()> {
            if present {
                Ok(())
            } else {
                Err(Error::field(ctx, field, format!("required for a {why}")))
            }
        };
        let not_allowed = |present: bool, field: &str, why: &str| -> Result<()> {
            if present {
                Err(Error::field(ctx, field, format!("not used by a {why}; remove it")))
            } else {
                Ok(())
            }
        };
        let kind_name = match kind {
            PowertrainKind::Conventional => "conventional vehicle",
            PowertrainKind::Bev => "BEV",
            PowertrainKind::Phev => "parallel PHEV",
        };
        need(spec.motor.is_some() || !electrified, "motor", kind_name)?;
        need(spec.battery.is_some() || !electrified, "battery", kind_name)?;
        need(spec.engine.is_some() || !has_engine, "engine", kind_name)?;
        need(spec.transmission.is_some() || !has_engine, "transmission", kind_name)?;
        need(spec.control.is_some() || kind != PowertrainKind::Phev, "control", kind_name)?;
        not_allowed(spec.motor.is_some() && !electrified, "motor", kind_name)?;
        not_allowed(spec.battery.is_some() && !electrified, "battery", kind_name)?;
        not_allowed(spec.engine.is_some() && !has_engine, "engine", kind_name)?;
        not_allowed(spec.transmission.is_some() && !has_engine, "transmission", kind_name)?;
        not_allowed(spec.regen.is_some() && !electrified, "regen", kind_name)?;

        let motor = match &spec.motor {
            Some(m) => Some(Motor::from_spec(ctx, m, model.motor)?),
            None => None,
        };
        let engine = match &spec.engine {
            Some(e) => Some(Engine::from_spec(ctx, e)?),
            None => None,
        };
        let battery = match &spec.battery {
            Some(b) => Some(Battery::from_spec(ctx, b)?),
            None => None,
        };
        let driveline = Driveline::from_spec(
            ctx,
            &spec.driveline,
            motor.as_ref().map(|m| m.max_torque_nm),
            engine.as_ref().map(|e| e.max_torque_nm),
            model.driveline,
        )?;
        let transmission = match &spec.transmission {
            Some(t) => match &engine {
                Some(e) => Some(Transmission::from_spec(ctx, t, e, &driveline, model.transmission, model.gearing)?),
                None => None,
            },
            None => None,
        };
        let regen = if electrified {
            Some(Regen::from_spec(ctx, spec.regen.as_ref(), spec.driveline.driven_axle, model.regen)?)
        } else {
            None
        };
        let control = match &spec.control {
            Some(c) if kind == PowertrainKind::Phev => Some(Control {
                motor_position: c.motor_position,
                t_delay_s: check(ctx, "control.t_delay_s", c.t_delay_s, 0.0, 3600.0)?,
                t_eng_extra_nm: check(ctx, "control.t_eng_extra_nm", c.t_eng_extra_nm, 0.0, 5000.0)?,
                t_eng_min_nm: check(ctx, "control.t_eng_min_nm", c.t_eng_min_nm, 0.0, 5000.0)?,
            }),
            _ => None,
        };
        let k_soc = match spec.control.as_ref().and_then(|c| c.k_soc) {
            Some(k) => check(ctx, "control.k_soc", k, 0.0, 20.0)?,
            // 3.5.2.1: only the Camaro's k_SOC = 3 is stated; it is the default.
            None => 3.0,
        };
        let accessory_w = match spec.accessory_w {
            Some(p) => check(ctx, "accessory_w", p, 0.0, 50_000.0)?,
            // 3.3.3: 200 W for BEVs, 600 W for HEVs and conventional vehicles.
            None if kind == PowertrainKind::Bev => 200.0,
            None => 600.0,
        };
        if let (Some(b), Some(_)) = (&battery, &control) {
            if b.soc_min_pct >= b.soc_max_pct {
                return Err(Error::field(ctx, "battery.soc_min_pct", "must be below battery.soc_max_pct"));
            }
        }
        Ok(Vehicle {
            id: spec.id.clone(),
            name: spec.name.clone(),
            kind,
            model,
            glider,
            driveline,
            regen,
            motor,
            battery,
            transmission,
            engine,
            control,
            accessory_w,
            extra_accessory_w: 0.0,
            k_soc,
        })
    }

    /// The motor's speed per drive-shaft speed (1 for post-transmission and
    /// BEV, the gear ratio for a pre-transmission motor, Eq 3-79/3-80).
    pub fn fuel(&self) -> Option<Fuel> {
        self.engine.as_ref().map(|e| e.fuel)
    }
}

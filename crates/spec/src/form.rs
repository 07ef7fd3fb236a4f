//! The model's two forms and the switch of each sub-model.
//!
//! - **thesis**: the sub-models exactly as the thesis states them (Chapter
//!   3), so that its tables stay reproducible (`docs/validation.md`).
//! - **default**: the same backward node model, inputs, components and
//!   Appendix A rows, with each sub-model that public measurements show
//!   wrong replaced by a physical one (`docs/accuracy.md` has the evidence):
//!   - `driveline`: a gear-mesh loss of 3 % of the power at its wheels' side
//!     (η 0.97 braking, 1/1.03 driving), instead of Eq 3-26's constant torque loss. EPA's
//!     coast-down coefficients already hold the spin losses of the coasting
//!     driveline, so a constant loss counts them twice.
//!   - `transmission`: the same for a stepped automatic, 6 % of the power
//!     at its output shaft,
//!     instead of Eq 3-54's constant 3.2 % of max engine torque.
//!   - `motor`: Eq 3-31 scaled by Eq 3-38 as the thesis does, from a
//!     modern reference motor: the 2014 i3's, fitted on TU Munich trips'
//!     logged torque and battery power, instead of Table 3-4's Standard set
//!     (two motors of 2004, whose iron loss alone is 1.2 kW at 6000 rpm once
//!     scaled to the i3); its constant loss only while the motor carries
//!     torque (an inverter does not switch at zero torque).
//!   - `regen`: the driven axle takes all the braking the motor can absorb
//!     (a dynamometer cycle brakes below 0.2 g), instead of a fixed 60/80 %.
//!   - `overrun`: a braking engine above `OVERRUN_CUTOFF_MIN_SPEED_MPS` is
//!     fuelled only for what the braking power cannot carry (fuel cut-off),
//!     instead of a 1 kW draw (3.3.7.4); below it, as the thesis.
//!   - `charger`: the charger restores the battery's net energy (Eq 3-53 on
//!     the net), instead of on each drive case's own energy.
//!   - `gearing`: where the spec gives the EPA Test Car List's N/V (engine
//!     rpm per mph in top gear, `transmission.n_per_v_rpm_per_mph`), the top
//!     gear's ratio is the one that turns the engine at that speed, instead
//!     of the gearbox's own top ratio (for a car the thesis models with a
//!     stand-in gearbox, the Insight's Fusion 6-speed for its CVT, the two
//!     differ by a quarter). The lower gears keep their ratios: N/V says
//!     nothing about them.
//!
//! A vehicle spec's `model` selects the form and may set any sub-model to
//! the other form, so each one's effect can be measured alone.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Form {
    Thesis,
    #[default]
    Default,
}

impl Form {
    pub fn name(self) -> &'static str {
        match self {
            Form::Thesis => "thesis",
            Form::Default => "default",
        }
    }

    pub fn parse(s: &str) -> Option<Form> {
        match s {
            "thesis" => Some(Form::Thesis),
            "default" => Some(Form::Default),
            _ => None,
        }
    }
}

/// `model` in a vehicle spec: the form, and any sub-model set otherwise.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub form: Option<Form>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driveline: Option<Form>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transmission: Option<Form>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<Form>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regen: Option<Form>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overrun: Option<Form>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub charger: Option<Form>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gearing: Option<Form>,
}

impl ModelSpec {
    /// The field of a sub-model by its name in [`SUB_MODELS`].
    pub fn sub_mut(&mut self, sub: &str) -> Option<&mut Option<Form>> {
        Some(match sub {
            "driveline" => &mut self.driveline,
            "transmission" => &mut self.transmission,
            "motor" => &mut self.motor,
            "regen" => &mut self.regen,
            "overrun" => &mut self.overrun,
            "charger" => &mut self.charger,
            "gearing" => &mut self.gearing,
            _ => return None,
        })
    }
}

/// The sub-models a spec's `model` can switch, in the order reports list them.
pub const SUB_MODELS: [&str; 7] = ["driveline", "transmission", "motor", "regen", "overrun", "charger", "gearing"];

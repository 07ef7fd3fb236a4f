//! The resolved form of every sub-model, and the default form's constants
//! (the forms and their switches: `ecoroute_spec::form`).

pub use ecoroute_spec::form::*;

/// The resolved form of every sub-model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Model {
    pub form: Form,
    pub driveline: Form,
    pub transmission: Form,
    pub motor: Form,
    pub regen: Form,
    pub overrun: Form,
    pub charger: Form,
    pub gearing: Form,
}


impl Model {
    pub fn all(form: Form) -> Model {
        Model { form, driveline: form, transmission: form, motor: form, regen: form, overrun: form, charger: form, gearing: form }
    }

    pub fn from_spec(s: Option<&ModelSpec>) -> Model {
        let Some(s) = s else { return Model::all(Form::Default) };
        let form = s.form.unwrap_or_default();
        Model {
            form,
            driveline: s.driveline.unwrap_or(form),
            transmission: s.transmission.unwrap_or(form),
            motor: s.motor.unwrap_or(form),
            regen: s.regen.unwrap_or(form),
            overrun: s.overrun.unwrap_or(form),
            charger: s.charger.unwrap_or(form),
            gearing: s.gearing.unwrap_or(form),
        }
    }

    /// The form of a sub-model by its name in [`SUB_MODELS`].
    pub fn get(&self, sub: &str) -> Option<Form> {
        Some(match sub {
            "driveline" => self.driveline,
            "transmission" => self.transmission,
            "motor" => self.motor,
            "regen" => self.regen,
            "overrun" => self.overrun,
            "charger" => self.charger,
            "gearing" => self.gearing,
            _ => return None,
        })
    }

    /// "thesis", "default", or the form with the sub-models set otherwise
    /// ("default, motor: thesis").
    pub fn describe(&self) -> String {
        let other: Vec<String> = SUB_MODELS
            .iter()
            .filter(|s| self.get(s) != Some(self.form))
            .map(|s| format!("{s}: {}", self.get(s).map_or("?", Form::name)))
            .collect();
        if other.is_empty() {
            self.form.name().to_string()
        } else {
            format!("{}, {}", self.form.name(), other.join(", "))
        }
    }
}

/// Gear-mesh efficiency of a drive axle's reduction and differential (the
/// `driveline` sub-model's default form): two helical or hypoid meshes at
/// about 98.5 % each under road load.
pub const DRIVELINE_MESH_EFFICIENCY: f64 = 0.97;
/// A stepped automatic in gear, locked up (the `transmission` sub-model's
/// default form): gear meshes, clutch drag and oil pump together.
pub const TRANSMISSION_EFFICIENCY: f64 = 0.94;
/// Vehicle speed above which a braking engine cuts its fuel (the `overrun`
/// sub-model's default form): 10 mph. In ANL's hot-UDDS log of the 2018
/// Camry the fuel flow is zero on 82–100 % of the decelerating seconds in
/// every 5 mph band from 10 to 35 mph, and at the idle rate (0.19–0.25 cm³/s,
/// zero on 6–12 %) below 10 mph, where the converter unlocks.
pub const OVERRUN_CUTOFF_MIN_SPEED_MPS: f64 = 10.0 * crate::units::MPS_PER_MPH;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sub_model_can_be_set_apart_from_the_form() {
        let s = ModelSpec { form: Some(Form::Thesis), motor: Some(Form::Default), ..Default::default() };
        let m = Model::from_spec(Some(&s));
        assert_eq!(m.driveline, Form::Thesis);
        assert_eq!(m.motor, Form::Default);
        assert_eq!(m.describe(), "thesis, motor: default");
        assert_eq!(Model::from_spec(None), Model::all(Form::Default));
        assert_eq!(Model::all(Form::Thesis).describe(), "thesis");
    }
}

//! The vehicle spec: what a preset file or the page sends (Table H-1 required
//! inputs plus optional overrides, units in the field names). The model
//! crate's `Vehicle::from_spec` turns it into the SI-only vehicle it simulates.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::form::{Form, ModelSpec};
use crate::fuel::Fuel;

/// Battery cell chemistry (Table 4-4 categories).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Chemistry {
    #[serde(rename = "li-ion")]
    LiIon,
    #[serde(rename = "nimh")]
    NiMh,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PowertrainKind {
    Conventional,
    Bev,
    Phev,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DrivenAxle {
    Fwd,
    Rwd,
    Awd,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MotorPosition {
    /// Motor on the drive shaft after the transmission (HEVT Camaro, 3.4.4.1).
    Post,
    /// Motor on the engine shaft before the transmission (3.4.4.2).
    Pre,
}

/// A vehicle as written in a preset file or sent by the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    pub id: String,
    pub name: String,
    pub powertrain: PowertrainKind,
    /// Where the numbers come from (free text, shown to users).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sources: Vec<String>,
    /// Estimates and decisions made for this vehicle (free text).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    pub glider: GliderSpec,
    pub driveline: DrivelineSpec,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<MotorSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery: Option<BatterySpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transmission: Option<TransmissionSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSpec>,
    /// Constant accessory load (3.3.3). Default 200 W BEV, 600 W otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accessory_w: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regen: Option<RegenSpec>,
    /// The model's form and sub-model switches (`model.rs`); empty: the
    /// default form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelSpec>,
    /// Named variants: each is a partial spec merged over this one
    /// (e.g. the Table 4-3 motor coefficient sets of the Leaf).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variants: Option<serde_json::Map<String, serde_json::Value>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GliderSpec {
    pub mass_kg: f64,
    pub etw_lb: f64,
    pub epa_a_lbf: f64,
    pub epa_b_lbf_per_mph: f64,
    pub epa_c_lbf_per_mph2: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_inertia: Option<f64>,
    /// Mass in Eq 3-17's m·g term, default `mass_kg`. The thesis' own tables
    /// are closer to rolling resistance at ETW (docs/validation.md); this
    /// exists to show that, not as a tuning knob.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling_resistance_mass_kg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity_mps2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_density_kg_per_m3: Option<f64>,
    /// Ambient temperature to drive at, °C (−20…40): the road load is moved
    /// from the coefficients' 20 °C to it (`Glider::at_ambient`). Empty: as
    /// the thesis, constant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ambient_c: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivelineSpec {
    pub driven_axle: DrivenAxle,
    /// Any two of wheel radius, final drive and N/V give the third (Eq 3-25).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_radius_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_drive: Option<f64>,
    /// Drive-shaft rpm per mph (the thesis' N/V, Eq 3-25). Note: the EPA Test
    /// Car List's N/V is *engine* rpm per mph in top gear; divide it by the
    /// top gear ratio before putting it here.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_per_v_rpm_per_mph: Option<f64>,
    /// Override of the constant torque loss (Eq 3-26).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_loss_nm: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    pub max_torque_nm: f64,
    /// Base speed; if absent it is derived from peak power (Eq 3-40).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_speed_rpm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_power_kw: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed_rpm: Option<f64>,
    /// Loss coefficients; default the Table 3-4 "Standard" set, scaled (Eq 3-38).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coefficients: Option<MotorCoefficientsSpec>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorCoefficientsSpec {
    pub name: String,
    /// Copper loss, W/(N·m)².
    pub kc: f64,
    /// Iron loss, W/(rad/s).
    pub ki: f64,
    /// Windage, W/(rad/s)³.
    pub kw: f64,
    /// Constant loss, W.
    pub c_w: f64,
    pub ref_max_torque_nm: f64,
    pub ref_base_speed_rpm: f64,
    /// true: scale with Eq 3-38; false: use Eq 3-31 as is.
    pub scaled: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatterySpec {
    pub chemistry: Chemistry,
    pub capacity_kwh: f64,
    pub voc_v: f64,
    pub soc_initial_pct: f64,
    /// Override of the Table 4-4 R0 category, in hours.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r0_h: Option<f64>,
    /// Override of R_int (Eq 3-49) in ohm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_int_ohm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soc_min_pct: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub soc_max_pct: Option<f64>,
    /// Grid-to-battery efficiency (3.3.5.4), default 0.87.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub charger_efficiency: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransmissionSpec {
    pub gear_ratios: Vec<f64>,
    /// Engine rpm per mph in top gear: the EPA Test Car List's N/V, as it is
    /// published (unlike `driveline.n_per_v_rpm_per_mph`, the drive shaft's).
    /// The `gearing` sub-model's default form sets the top gear's ratio from
    /// it (`form.rs`); the thesis form does not use it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_per_v_rpm_per_mph: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_loss_nm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta_h_rpm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta_l_rpm: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
    pub displacement_l: f64,
    pub fuel: Fuel,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque_nm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed_rpm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lug_speed_rpm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub idle_speed_rpm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub idle_power_kw: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decel_power_kw: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_energy_kj: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eta_thermo: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fmep0_kpa: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fmep1_kpa_per_rad_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fmep2_kpa_per_rad_s2: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    pub motor_position: MotorPosition,
    pub t_delay_s: f64,
    pub t_eng_extra_nm: f64,
    pub t_eng_min_nm: f64,
    /// SOC correction factor k_SOC (Eq 3-81): kJ fuel per kJ battery internal energy.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_soc: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegenSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fraction: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_speed_mph: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_power_kw: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_wheel_torque_nm: Option<f64>,
}

impl VehicleSpec {
    /// The same vehicle in another form of the model (every sub-model in it).
    pub fn in_form(mut self, form: Form) -> VehicleSpec {
        self.model = Some(ModelSpec { form: Some(form), ..Default::default() });
        self
    }

    /// The spec as the page runs it in `form`: the thesis form is written
    /// (`model.form`), the default form left out (a spec without one runs
    /// it); unlike [`VehicleSpec::in_form`], the sub-models an imported
    /// vehicle sets apart (`model.motor`, ...) stay as it sets them.
    pub fn with_form(mut self, form: Form) -> VehicleSpec {
        let mut model = self.model.take().unwrap_or_default();
        model.form = (form == Form::Thesis).then_some(form);
        self.model = (model != ModelSpec::default()).then_some(model);
        self
    }
}

/// Parses a vehicle spec from JSON, naming the file and position on error.
pub fn parse_spec(file: &str, text: &str) -> Result<VehicleSpec> {
    serde_json::from_str::<VehicleSpec>(text)
        .map_err(|e| Error::line(file, e.line(), format!("column {}: {}", e.column(), e)))
}

/// Applies a named variant (a partial spec) over a base spec.
pub fn apply_variant(spec: &VehicleSpec, variant: &str) -> Result<VehicleSpec> {
    let ctx = format!("vehicle `{}`", spec.id);
    let variants = spec.variants.as_ref();
    let patch = variants.and_then(|v| v.get(variant)).ok_or_else(|| {
        let known: Vec<&str> = variants.map(|v| v.keys().map(|k| k.as_str()).collect()).unwrap_or_default();
        Error::input(&ctx, format!("unknown variant `{variant}`; known variants: {}", if known.is_empty() { "none".to_string() } else { known.join(", ") }))
    })?;
    // Through JSON text rather than `to_value`/`from_value`: the same
    // (de)serializers as every other spec, so the page's WebAssembly does not
    // carry a second, `Value`-based copy of them (about 15 KB).
    let text = serde_json::to_string(spec).map_err(|e| Error::input(&ctx, e.to_string()))?;
    let mut base: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::input(&ctx, e.to_string()))?;
    if let serde_json::Value::Object(m) = &mut base {
        m.remove("variants");
    }
    merge(&mut base, patch);
    let mut out: VehicleSpec = serde_json::from_str(&base.to_string())
        .map_err(|e| Error::input(&format!("{ctx}, variant `{variant}`"), e.to_string()))?;
    out.id = format!("{}:{}", spec.id, variant);
    Ok(out)
}

/// RFC 7386-style merge: objects merge recursively, `null` removes, anything else replaces.
pub fn merge(base: &mut serde_json::Value, patch: &serde_json::Value) {
    use serde_json::Value;
    match (base, patch) {
        (Value::Object(b), Value::Object(p)) => {
            for (k, v) in p {
                if v.is_null() {
                    b.remove(k);
                } else {
                    merge(b.entry(k.clone()).or_insert(Value::Null), v);
                }
            }
        }
        (b, p) => *b = p.clone(),
    }
}

/// The inverse of [`merge`]: the patch that takes `base` to `cur` (a key
/// `cur` lacks is `null`, objects differ key by key, anything else that
/// differs is `cur`'s), so `merge(base, patch(base, cur)) == cur`. Numbers
/// compare by value (`1` equals `1.0`, as in the page's JSON).
pub fn patch(base: &serde_json::Value, cur: &serde_json::Value) -> serde_json::Value {
    use serde_json::{Map, Value};
    fn same(a: &Value, b: &Value) -> bool {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
            (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b)),
            (Value::Object(x), Value::Object(y)) => x.len() == y.len() && x.iter().all(|(k, a)| y.get(k).is_some_and(|b| same(a, b))),
            _ => a == b,
        }
    }
    let (Value::Object(b), Value::Object(c)) = (base, cur) else { return cur.clone() };
    let mut out = Map::new();
    for (k, bv) in b {
        match c.get(k) {
            None => {
                out.insert(k.clone(), Value::Null);
            }
            Some(cv) if bv.is_object() && cv.is_object() => {
                let d = patch(bv, cv);
                if d.as_object().is_some_and(|m| !m.is_empty()) {
                    out.insert(k.clone(), d);
                }
            }
            Some(cv) if !same(bv, cv) => {
                out.insert(k.clone(), cv.clone());
            }
            Some(_) => {}
        }
    }
    for (k, cv) in c {
        if !b.contains_key(k) {
            out.insert(k.clone(), cv.clone());
        }
    }
    Value::Object(out)
}

//! The candidate effects: unmodelled physics the thesis' model leaves out
//! (Chapter 6 names cold starts, fuel cut-off, driveline losses the data did
//! not contain, a motor better than the standard coefficients; 4.4 the test
//! mass and accessory load). Each is one bounded parameter with a neutral
//! value that leaves the model exactly as the thesis has it.
//!
//! Most act inside the model (on the `Vehicle` before simulating), so their
//! signature on the simulated state is the model's own: accessory power at
//! the battery or engine, mass in inertia, grade and rolling (Eq 3-10, 3-12,
//! 3-17), aero drag and headwind in Eq 3-18, the regen fraction in Eq 3-27,
//! the motor loss of Eq 3-38, the battery resistance of Eq 3-44. Cold start
//! and fuel cut-off act on the simulated fuel series afterwards, because the
//! thesis' engine has no thermal state and no cut-off logic to extend.

use serde::{Deserialize, Serialize};

use crate::vehicle::Vehicle;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EffectKind {
    AccessoryPower,
    Mass,
    AeroDrag,
    Headwind,
    RollingResistance,
    RegenFraction,
    MotorEfficiency,
    DrivelineLoss,
    BatteryResistance,
    ColdStart,
    FuelCutoff,
    EngineEfficiency,
    EngineFriction,
}

/// What a diagnosis concludes: the gap is within the noise (`none`), no
/// candidate explains it (`unexplained`), or one effect does (a pair is
/// named by its member that is best alone). It reads and writes as the
/// effect's name, so reports and links carry plain words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Verdict {
    None,
    Unexplained,
    Effect(EffectKind),
}

impl Verdict {
    pub fn name(self) -> &'static str {
        match self {
            Verdict::None => "none",
            Verdict::Unexplained => "unexplained",
            Verdict::Effect(e) => e.name(),
        }
    }

    pub fn as_str(&self) -> &'static str {
        self.name()
    }

    pub fn parse(name: &str) -> Option<Verdict> {
        match name {
            "none" => Some(Verdict::None),
            "unexplained" => Some(Verdict::Unexplained),
            _ => EffectKind::from_name(name).map(Verdict::Effect),
        }
    }

    /// The effect it names in a driver's words; empty for `none` and
    /// `unexplained`, which the page says in its own sentence.
    pub fn words(self) -> &'static str {
        self.effect().map_or("", EffectKind::words)
    }

    /// The effect it names, if any.
    pub fn effect(self) -> Option<EffectKind> {
        match self {
            Verdict::Effect(e) => Some(e),
            _ => None,
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl PartialEq<&str> for Verdict {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

impl PartialEq<str> for Verdict {
    fn eq(&self, other: &str) -> bool {
        self.name() == other
    }
}

impl PartialEq<String> for Verdict {
    fn eq(&self, other: &String) -> bool {
        self.name() == other
    }
}

impl PartialEq<&str> for EffectKind {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

impl PartialEq<str> for EffectKind {
    fn eq(&self, other: &str) -> bool {
        self.name() == other
    }
}

impl std::fmt::Display for EffectKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Verdict {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Verdict {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Verdict, D::Error> {
        let name = String::deserialize(d)?;
        Verdict::parse(&name).ok_or_else(|| serde::de::Error::custom(format!("unknown verdict `{name}`")))
    }
}

/// Where an effect belongs: the road load (measured for the car, so never
/// calibrated), a constant of the car (calibration only), the fuel series
/// after the simulation, or anything else a trip can differ in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    Road,
    Calibration,
    Post,
    Trip,
}

/// One row per effect, in the order of [`EffectKind::ALL`].
struct Info {
    kind: EffectKind,
    name: &'static str,
    /// Unit of the magnitude as reported.
    unit: &'static str,
    /// What it stands for, for reports.
    describe: &'static str,
    /// The same in a driver's words, for the page's verdict.
    words: &'static str,
    family: Family,
}

const INFO: [Info; 13] = [
    Info { kind: EffectKind::AccessoryPower, name: "accessory_power", unit: "W added", describe: "constant extra accessory load (HVAC, heater, A/C)", words: "a constant extra accessory load (heating, A/C, other consumers)", family: Family::Trip },
    Info { kind: EffectKind::Mass, name: "mass", unit: "kg added", describe: "extra mass (payload, passengers, test mass)", words: "extra mass (payload, passengers, equipment)", family: Family::Road },
    Info { kind: EffectKind::AeroDrag, name: "aero_drag", unit: "× C_D·A", describe: "aerodynamic drag different from the coast-down C", words: "aerodynamic drag different from the coast-down coefficients", family: Family::Road },
    Info { kind: EffectKind::Headwind, name: "headwind", unit: "m/s", describe: "constant headwind (air speed = v + w)", words: "a constant headwind or tailwind", family: Family::Road },
    Info { kind: EffectKind::RollingResistance, name: "rolling_resistance", unit: "× c_rr", describe: "rolling resistance different from the coast-down A, B (tyres, road, cold)", words: "rolling resistance different from the coast-down coefficients (tyres, road, cold)", family: Family::Road },
    Info { kind: EffectKind::RegenFraction, name: "regen_fraction", unit: "fraction captured", describe: "share of braking the motor recovers (Eq 3-27)", words: "a different share of braking recovered by the motor", family: Family::Trip },
    Info { kind: EffectKind::MotorEfficiency, name: "motor_efficiency", unit: "× motor loss", describe: "motor/inverter losses different from the Eq 3-38 coefficients", words: "motor and inverter losses different from the model", family: Family::Trip },
    Info { kind: EffectKind::DrivelineLoss, name: "driveline_loss", unit: "× driveline loss", describe: "driveline and transmission torque losses different from the thesis' rule", words: "driveline and transmission losses different from the model", family: Family::Trip },
    Info { kind: EffectKind::BatteryResistance, name: "battery_resistance", unit: "× R_int", describe: "battery internal resistance different from Eq 3-46 (cold or aged battery)", words: "a different battery internal resistance (cold or aged battery)", family: Family::Trip },
    Info { kind: EffectKind::ColdStart, name: "cold_start", unit: "kJ extra fuel", describe: "warm-up fuel of an engine started cold", words: "warm-up fuel of an engine started cold", family: Family::Post },
    Info { kind: EffectKind::FuelCutoff, name: "fuel_cutoff", unit: "fraction of deceleration fuel cut", describe: "deceleration fuel cut-off the thesis' engine does not do (3.3.7.4)", words: "deceleration fuel cut-off the model does not do", family: Family::Post },
    Info { kind: EffectKind::EngineEfficiency, name: "engine_efficiency", unit: "× η_thermo", describe: "an engine more or less efficient at load than Eq 3-71's η_thermo = 0.43 (a calibration constant)", words: "an engine more or less efficient at load than the model", family: Family::Calibration },
    Info { kind: EffectKind::EngineFriction, name: "engine_friction", unit: "× FMEP", describe: "engine friction different from the FMEP of Eq 3-74 (a calibration constant)", words: "engine friction different from the model", family: Family::Calibration },
];

/// Heat capacity of what warms up with an engine's coolant, J/K per litre
/// of displacement (coolant, oil and the metal around the jackets, a lumped
/// mass as in warm-up models), and the share of the fuel energy that reaches
/// it while the thermostat is shut (coolant heat 17–26 % of the fuel at part
/// load, Heywood, plus the friction heat in the oil).
pub const WARMUP_HEAT_CAPACITY_J_PER_K_PER_L: f64 = 20_000.0;
pub const WARMUP_FUEL_SHARE: f64 = 0.30;
/// Coolant temperature of a warm engine (thermostat open), °C.
pub const WARM_COOLANT_C: f64 = 90.0;

impl EffectKind {
    pub const ALL: [EffectKind; 13] = [
        EffectKind::AccessoryPower,
        EffectKind::Mass,
        EffectKind::AeroDrag,
        EffectKind::Headwind,
        EffectKind::RollingResistance,
        EffectKind::RegenFraction,
        EffectKind::MotorEfficiency,
        EffectKind::DrivelineLoss,
        EffectKind::BatteryResistance,
        EffectKind::ColdStart,
        EffectKind::FuelCutoff,
        EffectKind::EngineEfficiency,
        EffectKind::EngineFriction,
    ];

    fn info(self) -> &'static Info {
        let i = &INFO[self as usize];
        debug_assert_eq!(i.kind, self);
        i
    }

    pub fn name(self) -> &'static str {
        self.info().name
    }

    pub fn as_str(&self) -> &'static str {
        self.name()
    }

    pub fn from_name(name: &str) -> Option<EffectKind> {
        EffectKind::ALL.into_iter().find(|e| e.name() == name)
    }

    /// Unit of the magnitude as reported.
    pub fn unit(self) -> &'static str {
        self.info().unit
    }

    /// What it stands for, for reports.
    pub fn describe(self) -> &'static str {
        self.info().describe
    }

    /// The same in a driver's words (the page's verdict).
    pub fn words(self) -> &'static str {
        self.info().words
    }

    /// Does the effect exist on this powertrain?
    pub fn applies(self, v: &Vehicle) -> bool {
        let has_engine = v.engine.is_some();
        match self {
            EffectKind::RegenFraction => v.regen.is_some() && v.motor.is_some(),
            EffectKind::MotorEfficiency => v.motor.is_some(),
            EffectKind::BatteryResistance => v.battery.as_ref().is_some_and(|b| b.r_int_ohm > 0.0),
            EffectKind::ColdStart | EffectKind::FuelCutoff | EffectKind::EngineEfficiency | EffectKind::EngineFriction => has_engine,
            _ => true,
        }
    }

    /// The value that leaves the model as the thesis has it.
    pub fn neutral(self, v: &Vehicle) -> f64 {
        match self {
            EffectKind::AccessoryPower | EffectKind::Mass | EffectKind::Headwind | EffectKind::ColdStart | EffectKind::FuelCutoff => 0.0,
            EffectKind::RegenFraction => v.regen.as_ref().map_or(0.0, |r| r.fraction),
            _ => 1.0,
        }
    }

    /// Physical bounds of the magnitude. `fuel_kj` is the trip's simulated
    /// fuel energy (the cold-start penalty is at most half of it).
    pub fn bounds(self, v: &Vehicle, fuel_kj: f64) -> (f64, f64) {
        match self {
            // No more than removing the model's own accessory load; 8 kW is
            // beyond any cabin heater plus A/C.
            EffectKind::AccessoryPower => (-(v.accessory_w + v.extra_accessory_w), 8000.0),
            // From −30 % of the model mass to +60 % (a full load).
            EffectKind::Mass => (-0.3 * v.glider.mass_kg, 0.6 * v.glider.mass_kg),
            EffectKind::AeroDrag => (0.5, 2.0),
            // Beaufort 7 either way.
            EffectKind::Headwind => (-15.0, 15.0),
            EffectKind::RollingResistance => (0.5, 2.5),
            EffectKind::RegenFraction => (0.0, 1.0),
            // A modern PMSM at part load can lose a tenth of what the scaled standard
            // coefficients give (their speed losses, Eq 3-38, dominate at high rotor speed).
            EffectKind::MotorEfficiency => (0.02, 3.0),
            EffectKind::DrivelineLoss => (0.0, 5.0),
            EffectKind::BatteryResistance => (0.3, 6.0),
            EffectKind::ColdStart => (0.0, 0.5 * fuel_kj.max(0.0)),
            EffectKind::FuelCutoff => (0.0, 1.0),
            // η_thermo 0.30–0.56 around the thesis' 0.43.
            EffectKind::EngineEfficiency => (0.7, 1.3),
            EffectKind::EngineFriction => (0.3, 3.0),
        }
    }

    /// Road load and mass: measured for the car (coast-down A/B/C, test
    /// weight), so a calibration does not fit them — what differs on a trip
    /// (payload, wind, tyres) is what a diagnosis looks for, and a
    /// calibration that fitted them absorbed the powertrain's mismatch into
    /// the road load (the synthetic Camry's C_D·A came out × 0.68, with +151 kg, which
    /// then made every headwind look 1.6× weaker).
    pub fn is_road_load(self) -> bool {
        self.info().family == Family::Road
    }

    /// A constant of the car rather than an effect of a trip: used to
    /// calibrate, not offered as a diagnosis.
    pub fn is_calibration_only(self) -> bool {
        self.info().family == Family::Calibration
    }

    /// Acts after the simulation, on the fuel series?
    pub fn is_post(self) -> bool {
        self.info().family == Family::Post
    }

    /// Applies an in-model effect at magnitude `x` to `v` (post effects are
    /// applied to the series by the caller). Additive effects add, factors
    /// multiply, and the regen fraction is set: so each acts relative to the
    /// vehicle it is given, a calibrated one included.
    pub fn apply(self, v: &mut Vehicle, x: f64) {
        match self {
            EffectKind::AccessoryPower => v.extra_accessory_w = (v.extra_accessory_w + x).max(-v.accessory_w),
            EffectKind::Mass => {
                let g = &mut v.glider;
                let k = g.inertial_mass_kg / g.mass_kg;
                let rolling_extra = g.rolling_mass_kg - g.mass_kg;
                g.mass_kg = (g.mass_kg + x).max(1.0);
                g.inertial_mass_kg = g.mass_kg * k;
                g.rolling_mass_kg = (g.mass_kg + rolling_extra).max(1.0);
            }
            EffectKind::AeroDrag => v.glider.cda_m2 *= x,
            EffectKind::Headwind => v.glider.headwind_mps += x,
            EffectKind::RollingResistance => {
                v.glider.crr0 *= x;
                v.glider.crr1_s_per_m *= x;
            }
            EffectKind::RegenFraction => {
                if let Some(r) = v.regen.as_mut() {
                    r.fraction = x.clamp(0.0, 1.0);
                }
            }
            EffectKind::MotorEfficiency => {
                if let Some(m) = v.motor.as_mut() {
                    m.loss_scale *= x.max(0.0);
                }
            }
            EffectKind::DrivelineLoss => {
                v.driveline.torque_loss_nm *= x.max(0.0);
                if let Some(t) = v.transmission.as_mut() {
                    t.torque_loss_nm *= x.max(0.0);
                }
            }
            EffectKind::BatteryResistance => {
                if let Some(b) = v.battery.as_mut() {
                    b.r_int_ohm *= x.max(0.0);
                }
            }
            EffectKind::EngineEfficiency => {
                if let Some(e) = v.engine.as_mut() {
                    e.eta_thermo *= x.max(0.01);
                }
            }
            EffectKind::EngineFriction => {
                if let Some(e) = v.engine.as_mut() {
                    let k = x.max(0.0);
                    e.fmep0_kpa *= k;
                    e.fmep1_kpa_per_rad_s *= k;
                    e.fmep2_kpa_per_rad_s2 *= k;
                }
            }
            EffectKind::ColdStart | EffectKind::FuelCutoff => {}
        }
    }
}

/// The effects that can exist on `v`, in the order of [`EffectKind::ALL`].
pub fn candidates(v: &Vehicle) -> Vec<EffectKind> {
    EffectKind::ALL.into_iter().filter(|e| e.applies(v)).collect()
}

/// Where a cold engine's extra fuel falls on a trip: a weight per step of
/// `trace` (`fuel_j` its model fuel per step). A cold engine loses more to
/// friction (thick oil), so the extra is taken ∝ the model's friction fuel
/// (FMEP of Eq 3-74 at the step's engine speed, over η_thermo of Eq 3-71),
/// times the share of the warm-up still to go, 1 − Q/Q_warm: Q the fuel
/// energy burnt so far, Q_warm what warms the lumped mass from the ambient
/// to 90 °C. So the penalty ends sooner on a fast, hard drive than at idle,
/// and later on a cold day, as a coolant temperature does; an exponential
/// in time (used before) put a third of it after the engine was warm.
/// Zeros for a car without an engine.
pub fn cold_start_shape(v: &Vehicle, trace: &[crate::sim::Step], fuel_j: &[f64], ambient_c: f64) -> Vec<f64> {
    let Some(eng) = v.engine.as_ref() else { return vec![0.0; trace.len()] };
    let q_warm_j = WARMUP_HEAT_CAPACITY_J_PER_K_PER_L / WARMUP_FUEL_SHARE * eng.displacement_l * (WARM_COOLANT_C - ambient_c).max(0.0);
    let mut burnt_j = 0.0;
    trace
        .iter()
        .zip(fuel_j)
        .map(|(s, &f)| {
            let to_go = if q_warm_j > 0.0 { (1.0 - (burnt_j + 0.5 * f) / q_warm_j).max(0.0) } else { 0.0 };
            burnt_j += f;
            if !s.engine_on {
                return 0.0;
            }
            eng.friction_w(crate::units::rad_per_s(s.engine_speed_rpm)) / eng.eta_thermo * s.dt_s * to_go
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table has one row per effect, in the order of `ALL` (`info`
    /// indexes it by the discriminant), with distinct names that parse back.
    #[test]
    fn the_effect_table_matches_the_effects() {
        for (i, e) in EffectKind::ALL.into_iter().enumerate() {
            assert_eq!(INFO[i].kind, e);
            assert_eq!(EffectKind::from_name(e.name()), Some(e));
            assert!(!e.words().is_empty() && !e.describe().is_empty() && !e.unit().is_empty(), "{e}");
        }
        let mut names: Vec<_> = EffectKind::ALL.iter().map(|e| e.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), EffectKind::ALL.len());
        // Serialized as the same names the JSON always had.
        assert_eq!(serde_json::to_string(&EffectKind::ALL).unwrap(), format!("[{}]", EffectKind::ALL.iter().map(|e| format!("\"{e}\"")).collect::<Vec<_>>().join(",")));
    }

    /// A verdict reads and writes as its name; an unknown name is an error.
    #[test]
    fn verdicts_serialize_as_their_names() {
        for v in [Verdict::None, Verdict::Unexplained, Verdict::Effect(EffectKind::Headwind)] {
            let text = serde_json::to_string(&v).unwrap();
            assert_eq!(text, format!("\"{}\"", v.name()));
            assert_eq!(serde_json::from_str::<Verdict>(&text).unwrap(), v);
        }
        assert!(serde_json::from_str::<Verdict>("\"wind\"").unwrap_err().to_string().contains("unknown verdict `wind`"));
        assert_eq!(Verdict::None.words(), "");
        assert_eq!(Verdict::Effect(EffectKind::Mass).words(), EffectKind::Mass.words());
    }
    use crate::sim::{simulate, SimOptions, Step};
    use ecoroute_model::{presets, Route};

    fn udds_trace(id: &str) -> (Vehicle, Vec<Step>, Vec<f64>) {
        let v = Vehicle::from_spec(&presets::preset(id).unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        let p = format!("{}/routes/cycles/udds.csv", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
        let r: Route = crate::io::route_csv::parse(&p, &std::fs::read_to_string(&p).unwrap()).unwrap();
        let trace = simulate(&v, &r, &SimOptions { record_trace: true, ..Default::default() }).unwrap().trace;
        let fuel = trace.iter().map(|s| s.fuel_w * s.dt_s).collect();
        (v, trace, fuel)
    }

    /// Time at which the warm-up's weights end, s.
    fn warm_after_s(trace: &[Step], w: &[f64]) -> f64 {
        trace.iter().zip(w).filter(|(_, &x)| x > 0.0).map(|(s, _)| s.time_s).fold(0.0, f64::max)
    }

    #[test]
    fn a_cold_engine_warms_up_in_minutes_and_later_on_a_colder_day() {
        let (v, trace, fuel) = udds_trace("camry-2018");
        let mild = cold_start_shape(&v, &trace, &fuel, 20.0);
        let frost = cold_start_shape(&v, &trace, &fuel, -7.0);
        assert!(mild.iter().chain(&frost).all(|x| x.is_finite() && *x >= 0.0));
        let (t_mild, t_frost) = (warm_after_s(&trace, &mild), warm_after_s(&trace, &frost));
        // A coolant reaches its thermostat in 5–10 minutes of town driving
        // (the FTP's cold bag lasts 505 s): the lumped estimate must land there
        // from the preset's displacement alone.
        assert!((200.0..700.0).contains(&t_mild), "warm after {t_mild} s at 20 °C");
        assert!(t_frost > 1.2 * t_mild && t_frost < 1200.0, "warm after {t_frost} s at −7 °C, {t_mild} s at 20 °C");
        // The first minute (a cold engine's oil at its thickest) weighs more
        // than any later minute of the same driving.
        let minute = |w: &[f64], a: f64| -> f64 { trace.iter().zip(w).filter(|(s, _)| s.time_s > a && s.time_s <= a + 60.0).map(|(_, x)| x).sum() };
        assert!(minute(&mild, 0.0) > minute(&mild, 120.0), "{} vs {}", minute(&mild, 0.0), minute(&mild, 120.0));
    }

    #[test]
    fn no_warm_up_without_an_engine_or_on_a_day_as_warm_as_the_coolant() {
        let (v, trace, fuel) = udds_trace("i3-2014");
        assert!(cold_start_shape(&v, &trace, &fuel, -7.0).iter().all(|&x| x == 0.0));
        let (v, trace, fuel) = udds_trace("camry-2018");
        assert!(cold_start_shape(&v, &trace, &fuel, 95.0).iter().all(|&x| x == 0.0));
    }
}

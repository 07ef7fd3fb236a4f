//! `SynthCar`: the synthetic car's own physical description, read from a
//! preset's public numbers only (mass, coast-down A/B/C, wheel radius or N/V,
//! final drive, motor torque/power, battery size/voltage, engine size/torque,
//! fuel, gear ratios). Nothing here calls the model's components.

use super::battery::BatteryParams;
use super::engine::{rad_s, Engine, TorqueConverter};
use super::motor::Motor;
use crate::error::{Error, Result};
use crate::fuel::Fuel;
use crate::units::{J_PER_KWH, L_PER_GAL, MPS_PER_MPH, N_PER_LBF};
use crate::vehicle::{PowertrainKind, VehicleSpec};

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;
/// Polar inertia of one wheel + tyre, kg·m² (17–19" assembly of ~20 kg, radius of gyration ~0.21 m).
const J_WHEEL_KG_M2: f64 = 0.9;
/// PMSM rotor inertia per N·m of peak torque, kg·m² (i3-class rotor: ~10 kg, 80 mm radius → 0.032 for 250 N·m).
const J_ROTOR_PER_NM: f64 = 0.032 / 250.0;
/// Engine crank + flywheel/flexplate + converter impeller and fluid, kg·m² per litre.
const J_ENGINE_PER_L: f64 = 0.1;
/// Single-speed BEV reduction (two helical stages ~98.8 % each + bearings).
const BEV_GEAR_EFF: f64 = 0.975;
/// Automatic gearbox + final drive mesh and clutch-drag efficiency (the oil pump is a separate engine load).
const AT_GEAR_EFF: f64 = 0.965;
/// Largest regenerative power as a share of the motor's peak power (2014 i3: ~50 kW of 125 kW).
const REGEN_POWER_SHARE: f64 = 0.4;
/// Share of the driver's braking the BEV sends to the motor when it can (strong blended regen; the i3 is "one-pedal").
pub const BASE_REGEN_FRACTION: f64 = 0.9;
/// Regen fades out linearly between these speeds, m/s (below ~2 m/s the friction brakes stop the car).
pub const REGEN_FADE_MPS: (f64, f64) = (0.5, 2.5);
/// BEV base load on the HV bus, W: 12 V loads of ~350 W (control units, pumps, fans, lights, infotainment) via a 92 % DC/DC.
const BEV_BASE_ACCESSORY_W: f64 = 380.0;
/// Conventional 12 V electrical load, W (control units, fuel pump, ignition, fans, infotainment) ...
const CONV_ELECTRIC_LOAD_W: f64 = 350.0;
/// ... through a claw-pole alternator of ~60 % efficiency.
pub const ALTERNATOR_EFF: f64 = 0.6;
/// Automatic-transmission oil pump drag on the engine, N·m.
const OIL_PUMP_NM: f64 = 2.0;
/// Idle speed when the preset gives none, rpm (current 2–2.5 L four-cylinders idle at 600–700 rpm).
const IDLE_RPM_DEFAULT: f64 = 650.0;
/// Red line when the preset gives none, rpm.
const MAX_RPM_DEFAULT: f64 = 6600.0;
/// Peak BMEP of a naturally aspirated engine when the preset gives no torque, bar.
const BMEP_MAX_DEFAULT_BAR: f64 = 12.5;

#[derive(Debug, Clone, PartialEq)]
pub struct BevParts {
    pub motor: Motor,
    pub battery: BatteryParams,
    pub soc0: f64,
    pub gear_eff: f64,
    pub regen_power_max_w: f64,
    pub base_accessory_w: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ConvParts {
    pub engine: Engine,
    pub tc: TorqueConverter,
    pub gears: Vec<f64>,
    pub gear_eff: f64,
    pub fuel: Fuel,
    /// Fuel density, g/cm³.
    pub density_g_per_cc: f64,
    /// Mechanical accessory load on the engine (12 V loads / alternator), W.
    pub base_accessory_w: f64,
    pub oil_pump_nm: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    Bev(BevParts),
    Conventional(ConvParts),
}

/// The synthetic car: its own physical description.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthCar {
    pub id: String,
    pub mass_kg: f64,
    /// Equivalent mass of the rotating parts (wheels, rotor or engine side through a middle gear), kg.
    pub rot_mass_kg: f64,
    /// Coast-down road load A + B·v + C·v², SI (N, N/(m/s), N/(m/s)²).
    pub a_n: f64,
    pub b_n_per_mps: f64,
    pub c_n_per_mps2: f64,
    pub wheel_radius_m: f64,
    pub final_drive: f64,
    pub drive: Drive,
    /// The day's ambient temperature, °C (the spec's `glider.ambient_c`):
    /// road load, battery and engine cooling follow it. None: the drive's
    /// defaults ([`super::drive::AMBIENT_BEV_C`], [`super::drive::AMBIENT_CONV_C`]).
    pub ambient_c: Option<f64>,
    /// A BEV's log also has the motor's torque (`motor_torque_nm`, as the
    /// TU Munich logs have it from the CAN bus); off by default.
    pub log_motor_torque: bool,
    /// A conventional car's log also has the engine speed
    /// (`engine_speed_rpm`, as an OBD logger reads it); off by default.
    pub log_engine_speed: bool,
}

fn positive(ctx: &str, field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::field(ctx, field, format!("expected a positive number, got {v}")))
    }
}

impl SynthCar {
    /// From a preset's public numbers. Supports `bev` and `conventional`.
    pub fn from_spec(spec: &VehicleSpec) -> Result<SynthCar> {
        let ctx = format!("synthetic car `{}`", spec.id);
        let ctx = ctx.as_str();
        let g = &spec.glider;
        let mass_kg = positive(ctx, "glider.mass_kg", g.mass_kg)?;
        if let Some(t) = g.ambient_c {
            if !(t.is_finite() && (-40.0..=50.0).contains(&t)) {
                return Err(Error::field(ctx, "glider.ambient_c", format!("expected a day's temperature from -40 to 50 °C, got {t}")));
            }
        }
        let a_n = g.epa_a_lbf * N_PER_LBF;
        let b_n_per_mps = g.epa_b_lbf_per_mph * N_PER_LBF / MPS_PER_MPH;
        let c_n_per_mps2 = g.epa_c_lbf_per_mph2 * N_PER_LBF / (MPS_PER_MPH * MPS_PER_MPH);
        if !(a_n.is_finite() && b_n_per_mps.is_finite() && c_n_per_mps2.is_finite() && a_n >= 0.0 && c_n_per_mps2 > 0.0) {
            return Err(Error::field(ctx, "glider.epa_a_lbf", "coast-down coefficients must be finite, A ≥ 0 and C > 0"));
        }
        // Wheel radius from N/V (drive-shaft rpm per mph) and final drive when not given (wheel rpm/mph = N/V / FD).
        let d = &spec.driveline;
        let (wheel_radius_m, final_drive) = match (d.wheel_radius_m, d.final_drive, d.n_per_v_rpm_per_mph) {
            (Some(r), Some(fd), _) => (r, fd),
            (None, Some(fd), Some(nv)) => (MPS_PER_MPH / (rad_s(nv / fd)), fd),
            (Some(r), None, Some(nv)) => (r, rad_s(nv) * r / MPS_PER_MPH),
            _ => return Err(Error::field(ctx, "driveline", "needs two of wheel_radius_m, final_drive, n_per_v_rpm_per_mph")),
        };
        let wheel_radius_m = positive(ctx, "driveline.wheel_radius_m", wheel_radius_m)?;
        let final_drive = positive(ctx, "driveline.final_drive", final_drive)?;
        let r2 = wheel_radius_m * wheel_radius_m;
        let wheels = 4.0 * J_WHEEL_KG_M2 / r2;
        match spec.powertrain {
            PowertrainKind::Bev => {
                let m = spec.motor.as_ref().ok_or_else(|| Error::field(ctx, "motor", "required for a BEV"))?;
                let b = spec.battery.as_ref().ok_or_else(|| Error::field(ctx, "battery", "required for a BEV"))?;
                let t_max = positive(ctx, "motor.max_torque_nm", m.max_torque_nm)?;
                let p_max = match (m.peak_power_kw, m.base_speed_rpm) {
                    (Some(p), _) => positive(ctx, "motor.peak_power_kw", p)? * 1000.0,
                    (None, Some(n)) => t_max * rad_s(positive(ctx, "motor.base_speed_rpm", n)?),
                    (None, None) => return Err(Error::field(ctx, "motor.peak_power_kw", "needs peak_power_kw or base_speed_rpm")),
                };
                let voc = positive(ctx, "battery.voc_v", b.voc_v)?;
                let cap = positive(ctx, "battery.capacity_kwh", b.capacity_kwh)?;
                let motor = Motor::new(t_max, p_max, voc, m.max_speed_rpm.map(rad_s));
                let rotor = J_ROTOR_PER_NM * t_max * final_drive * final_drive / r2;
                let soc0 = (b.soc_initial_pct / 100.0).clamp(0.05, 1.0);
                Ok(SynthCar {
                    log_motor_torque: false,
                    log_engine_speed: false,
                    ambient_c: g.ambient_c,
                    id: spec.id.clone(),
                    mass_kg,
                    rot_mass_kg: wheels + rotor,
                    a_n,
                    b_n_per_mps,
                    c_n_per_mps2,
                    wheel_radius_m,
                    final_drive,
                    drive: Drive::Bev(BevParts {
                        motor,
                        battery: BatteryParams::new(cap, voc),
                        soc0,
                        gear_eff: BEV_GEAR_EFF,
                        regen_power_max_w: REGEN_POWER_SHARE * p_max,
                        base_accessory_w: BEV_BASE_ACCESSORY_W,
                    }),
                })
            }
            PowertrainKind::Conventional => {
                let e = spec.engine.as_ref().ok_or_else(|| Error::field(ctx, "engine", "required for a conventional vehicle"))?;
                let t = spec.transmission.as_ref().ok_or_else(|| Error::field(ctx, "transmission", "required for a conventional vehicle"))?;
                let disp = positive(ctx, "engine.displacement_l", e.displacement_l)?;
                let t_max = match e.max_torque_nm {
                    Some(t) => positive(ctx, "engine.max_torque_nm", t)?,
                    None => BMEP_MAX_DEFAULT_BAR * 1e5 * disp * 1e-3 / (4.0 * std::f64::consts::PI),
                };
                if t.gear_ratios.is_empty() || t.gear_ratios.iter().any(|g| !(g.is_finite() && *g > 0.0)) {
                    return Err(Error::field(ctx, "transmission.gear_ratios", "expected positive gear ratios"));
                }
                let props = e.fuel.properties();
                let lhv = props.lhv_kwh_per_kg * J_PER_KWH;
                let density_g_per_cc = props.density_kg_per_gal / L_PER_GAL;
                let idle_rpm = e.idle_speed_rpm.unwrap_or(IDLE_RPM_DEFAULT);
                let max_rpm = e.max_speed_rpm.unwrap_or(MAX_RPM_DEFAULT);
                let base_accessory_w = CONV_ELECTRIC_LOAD_W / ALTERNATOR_EFF;
                let idle_load = base_accessory_w + OIL_PUMP_NM * rad_s(idle_rpm);
                let engine = Engine::new(disp, t_max, idle_rpm, max_rpm, lhv, idle_load);
                let mid = t.gear_ratios[t.gear_ratios.len() / 2];
                let eng_side = J_ENGINE_PER_L * disp * (mid * final_drive).powi(2) / r2;
                Ok(SynthCar {
                    log_motor_torque: false,
                    log_engine_speed: false,
                    ambient_c: g.ambient_c,
                    id: spec.id.clone(),
                    mass_kg,
                    rot_mass_kg: wheels + eng_side,
                    a_n,
                    b_n_per_mps,
                    c_n_per_mps2,
                    wheel_radius_m,
                    final_drive,
                    drive: Drive::Conventional(ConvParts {
                        engine,
                        tc: TorqueConverter::new(t_max),
                        gears: t.gear_ratios.clone(),
                        gear_eff: AT_GEAR_EFF,
                        fuel: e.fuel,
                        density_g_per_cc,
                        base_accessory_w,
                        oil_pump_nm: OIL_PUMP_NM,
                    }),
                })
            }
            PowertrainKind::Phev => Err(Error::input(ctx, "the synthetic generator supports `bev` and `conventional` powertrains only, not `phev`")),
        }
    }

    pub fn is_bev(&self) -> bool {
        matches!(self.drive, Drive::Bev(_))
    }
}

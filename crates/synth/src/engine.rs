//! The synthetic conventional car's engine, torque converter and automatic
//! gearbox. Independent of `crate::components::{engine,transmission}`.
//!
//! Engine: fuel from gross indicated work over a part-load indicated
//! efficiency (a Willans-type line whose offset is friction + pumping):
//! IMEP_g = BMEP + FMEP(N, T_coolant) + PMEP(load), fuel power = IMEP_g·V_d·N/2 / η_gi(load, N).
//! A coolant/structure temperature state raises friction when cold.

use super::battery::interp;
use std::f64::consts::PI;

/// Wide-open-throttle torque shape of a modern naturally aspirated 4-cylinder with dual VVT (share of peak torque).
const WOT_RPM: [f64; 8] = [0.0, 1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6000.0, 7000.0];
const WOT_SHARE: [f64; 8] = [0.70, 0.80, 0.92, 0.97, 1.00, 1.00, 0.93, 0.80];
/// Friction MEP, Heywood's SI-engine correlation (bar) 0.97 + 0.15·(N/1000) + 0.05·(N/1000)² ...
const FMEP_HEYWOOD: [f64; 3] = [0.97, 0.15, 0.05];
/// ... × 0.75: current low-friction engines (low-tension rings, roller followers, 0W-16 oil) are ~25 % below it.
const FMEP_MODERN_FACTOR: f64 = 0.75;
/// Pumping MEP at closed throttle, bar (throttled SI ~0.6–0.9; late intake closing / VVT reduce it), → 0 at WOT.
const PMEP0_BAR: f64 = 0.45;
/// Peak gross indicated efficiency: 40 % brake efficiency of a current high-compression engine (Toyota A25A) at
/// ~10 bar BMEP with ~1.1 bar FMEP → 0.40·11.1/10 ≈ 0.445.
const ETA_GI_MAX: f64 = 0.445;
/// Part-load drop of the indicated efficiency: η ∝ 1 − a·(1 − x)^2.5 (heat transfer share and
/// slower, more diluted combustion at light load; x = IMEP/IMEP_max).
const ETA_PART_LOAD_A: f64 = 0.35;
/// Speed dependence: −8 % at 0 and 6000 rpm from the 3000 rpm optimum (heat loss per cycle vs combustion duration).
const ETA_SPEED_DROP: f64 = 0.08;
/// Power enrichment above 90 % load: η × (1 − 0.6·(x − 0.9)).
const ENRICHMENT_SLOPE: f64 = 0.6;
/// Overrun fuelling without fuel cut-off, share of the warm idle fuel flow (closed throttle, retarded spark).
pub const DECEL_FUEL_SHARE: f64 = 0.6;
/// Friction multiplier of a cold engine: 1 + 0.6·((90 − T)/70)^1.3 below 90 °C (×1.6 at 20 °C: oil viscosity).
const COLD_FRICTION_RISE: f64 = 0.6;
pub const T_WARM_C: f64 = 90.0;
/// Heat capacity of what warms up with the coolant, J/K per litre of displacement
/// (coolant ~2.4 L/L·4.1 kJ/kg·K + oil ~1.8 L/L·1.7 kJ/kg·K + ~8 kg/L of metal near the jackets·0.6 kJ/kg·K ≈ 18 kJ/K/L).
const HEAT_CAPACITY_J_PER_K_PER_L: f64 = 18_000.0;
/// Share of fuel energy that crosses the cylinder walls into coolant/structure at part load (Heywood: 17–26 % + exhaust port).
const WALL_HEAT_SHARE: f64 = 0.25;
/// Heat loss of the warm-up mass to under-hood air, W/K (thermostat closed).
const UA_W_PER_K: f64 = 20.0;

#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub displacement_m3: f64,
    pub t_max_nm: f64,
    pub idle_rpm: f64,
    pub max_rpm: f64,
    pub lhv_j_per_kg: f64,
    /// Fuel mass flow in overrun (no cut-off), kg/s; set by `Engine::new`.
    pub decel_fuel_kg_s: f64,
}

/// One engine operating point.
#[derive(Debug, Clone, Copy, Default)]
pub struct EnginePoint {
    pub fuel_w: f64,
    pub indicated_w: f64,
    pub friction_w: f64,
    pub pumping_w: f64,
    pub brake_w: f64,
}

pub fn rad_s(rpm: f64) -> f64 {
    rpm * PI / 30.0
}
pub fn rpm(w: f64) -> f64 {
    w * 30.0 / PI
}

/// Friction multiplier at coolant temperature `t_c`.
pub fn cold_factor(t_c: f64) -> f64 {
    if t_c >= T_WARM_C {
        1.0
    } else {
        1.0 + COLD_FRICTION_RISE * ((T_WARM_C - t_c) / 70.0).powf(1.3)
    }
}

impl Engine {
    /// `base_brake_load_w(w)`: what the warm idling engine drives in neutral (accessories), for the decel fuel flow.
    pub fn new(displacement_l: f64, t_max_nm: f64, idle_rpm: f64, max_rpm: f64, lhv_j_per_kg: f64, idle_load_w: f64) -> Engine {
        let mut e = Engine { displacement_m3: displacement_l * 1e-3, t_max_nm, idle_rpm, max_rpm, lhv_j_per_kg, decel_fuel_kg_s: 0.0 };
        let w = rad_s(idle_rpm);
        let idle = e.point(idle_load_w / w, w, T_WARM_C);
        e.decel_fuel_kg_s = DECEL_FUEL_SHARE * idle.fuel_w / lhv_j_per_kg;
        e
    }

    /// Mean effective pressure (Pa) → power (W) at `w` rad/s (four-stroke: one cycle per two revolutions).
    fn mep_to_w(&self, mep_pa: f64, w: f64) -> f64 {
        mep_pa * self.displacement_m3 * w / (4.0 * PI)
    }

    pub fn t_wot(&self, w: f64) -> f64 {
        self.t_max_nm * interp(&WOT_RPM, &WOT_SHARE, rpm(w))
    }

    fn fmep_pa(&self, w: f64, t_c: f64) -> f64 {
        let n = rpm(w) / 1000.0;
        (FMEP_HEYWOOD[0] + FMEP_HEYWOOD[1] * n + FMEP_HEYWOOD[2] * n * n) * FMEP_MODERN_FACTOR * 1e5 * cold_factor(t_c)
    }

    fn imep_max_pa(&self, w: f64) -> f64 {
        self.t_wot(w) * 4.0 * PI / self.displacement_m3 + self.fmep_pa(w, T_WARM_C)
    }

    fn eta_gi(&self, x: f64, w: f64) -> f64 {
        let x = x.clamp(0.0, 1.0);
        let ns = (rpm(w) - 3000.0) / 3000.0;
        let enrich = 1.0 - ENRICHMENT_SLOPE * (x - 0.9).max(0.0);
        ETA_GI_MAX * (1.0 - ETA_PART_LOAD_A * (1.0 - x).powf(2.5)) * (1.0 - ETA_SPEED_DROP * ns * ns) * enrich
    }

    /// Operating point for brake torque `t_nm` at `w` rad/s and coolant `t_c`.
    pub fn point(&self, t_nm: f64, w: f64, t_c: f64) -> EnginePoint {
        let w = w.max(1.0);
        let bmep = t_nm * 4.0 * PI / self.displacement_m3;
        let fmep = self.fmep_pa(w, t_c);
        let imax = self.imep_max_pa(w);
        // IMEP = BMEP + FMEP + PMEP0·(1 − IMEP/IMEP_max), solved for IMEP.
        let pmep0 = PMEP0_BAR * 1e5;
        let imep = ((bmep + fmep + pmep0) / (1.0 + pmep0 / imax)).max(0.0);
        let x = imep / imax;
        let pmep = pmep0 * (1.0 - x).max(0.0);
        let indicated_w = self.mep_to_w(imep, w);
        EnginePoint {
            fuel_w: indicated_w / self.eta_gi(x, w),
            indicated_w,
            friction_w: self.mep_to_w(fmep, w),
            pumping_w: self.mep_to_w(pmep, w),
            brake_w: indicated_w - self.mep_to_w(fmep, w) - self.mep_to_w(pmep, w),
        }
    }

    /// Overrun point: the decel fuel flow's indicated work less friction and pumping (negative brake torque).
    pub fn overrun(&self, w: f64, t_c: f64) -> EnginePoint {
        let w = w.max(1.0);
        let fuel_w = self.decel_fuel_kg_s * self.lhv_j_per_kg;
        let fmep = self.fmep_pa(w, t_c);
        let imax = self.imep_max_pa(w);
        let pmep0 = PMEP0_BAR * 1e5;
        let mut imep = 0.0;
        for _ in 0..30 {
            let eta = self.eta_gi(imep / imax, w);
            imep = fuel_w * eta / self.mep_to_w(1.0, w);
        }
        let x = imep / imax;
        let indicated_w = self.mep_to_w(imep, w);
        let friction_w = self.mep_to_w(fmep, w);
        let pumping_w = self.mep_to_w(pmep0 * (1.0 - x).max(0.0), w);
        EnginePoint { fuel_w: indicated_w / self.eta_gi(x, w), indicated_w, friction_w, pumping_w, brake_w: indicated_w - friction_w - pumping_w }
    }

    /// Smallest brake torque at `w` (overrun), N·m.
    pub fn t_min(&self, w: f64, t_c: f64) -> f64 {
        self.overrun(w, t_c).brake_w / w.max(1.0)
    }

    /// The operating point for a requested torque, held in [T_min, T_wot].
    pub fn run(&self, t_nm: f64, w: f64, t_c: f64) -> EnginePoint {
        let tmin = self.t_min(w, t_c);
        if t_nm <= tmin {
            self.overrun(w, t_c)
        } else {
            self.point(t_nm.min(self.t_wot(w)), w, t_c)
        }
    }
}

/// Lumped coolant/structure temperature.
#[derive(Debug, Clone, Copy)]
pub struct Thermal {
    pub t_c: f64,
    heat_capacity_j_per_k: f64,
}

impl Thermal {
    pub fn new(displacement_l: f64, t0_c: f64) -> Thermal {
        Thermal { t_c: t0_c, heat_capacity_j_per_k: HEAT_CAPACITY_J_PER_K_PER_L * displacement_l }
    }
    /// Wall heat + friction heat in, loss to ambient out; the thermostat holds 90 °C.
    pub fn step(&mut self, p: &EnginePoint, ambient_c: f64, dt_s: f64) {
        if self.t_c >= T_WARM_C {
            self.t_c = T_WARM_C;
            return;
        }
        let q = WALL_HEAT_SHARE * p.fuel_w + p.friction_w - UA_W_PER_K * (self.t_c - ambient_c);
        self.t_c = (self.t_c + q * dt_s / self.heat_capacity_j_per_k).min(T_WARM_C);
    }
}

/// Torque converter: torque ratio TR(SR) falling linearly from the stall value
/// to 1 at the coupling point, pump torque (n_p/K)²·(1 − SR⁴) (K-factor
/// rising toward coupling, zero torque at SR = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueConverter {
    /// Capacity factor at stall, rpm/√(N·m).
    pub k0: f64,
    pub tr_stall: f64,
    pub sr_coupling: f64,
}

/// Stall speed at peak engine torque, rpm (typical passenger-car converters 2,200–2,600 rpm).
const STALL_RPM: f64 = 2400.0;
/// Stall torque ratio (automotive 3-element converters 1.8–2.2).
const TR_STALL: f64 = 2.0;
/// Coupling point speed ratio.
const SR_COUPLING: f64 = 0.85;

impl TorqueConverter {
    pub fn new(t_max_nm: f64) -> TorqueConverter {
        TorqueConverter { k0: STALL_RPM / t_max_nm.sqrt(), tr_stall: TR_STALL, sr_coupling: SR_COUPLING }
    }
    pub fn tr(&self, sr: f64) -> f64 {
        if sr >= self.sr_coupling {
            1.0
        } else {
            self.tr_stall - (self.tr_stall - 1.0) * sr / self.sr_coupling
        }
    }
    /// Pump (engine-side) torque at pump speed `wp` and turbine speed `wt`, rad/s.
    pub fn pump_torque(&self, wp: f64, wt: f64) -> f64 {
        if wp <= 0.0 {
            return 0.0;
        }
        let sr = (wt / wp).clamp(0.0, 1.0);
        let n = rpm(wp) / self.k0;
        n * n * (1.0 - sr.powi(4))
    }
    pub fn turbine_torque(&self, wp: f64, wt: f64) -> f64 {
        let sr = if wp > 0.0 { (wt / wp).clamp(0.0, 1.0) } else { 1.0 };
        self.tr(sr) * self.pump_torque(wp, wt)
    }
}

/// Economy shift schedule of a current 8AT: a gear is taken once the engine speed in it is above
/// SHIFT_RPM_BASE + SHIFT_RPM_PER_LOAD·load² rpm (load = torque / WOT torque): at light load as soon as
/// the lock-up engine would not lug (~1,100 rpm), at full load holding to ~3,300 rpm.
const SHIFT_RPM_BASE: f64 = 1100.0;
const SHIFT_RPM_PER_LOAD: f64 = 2200.0;
/// Downshift hysteresis, rpm (a gear is held down to 900 rpm at zero load).
const SHIFT_HYSTERESIS_RPM: f64 = 200.0;
/// A gear is only taken if it needs at most this share of the WOT torque.
const SHIFT_TORQUE_RESERVE: f64 = 0.9;
/// Smallest time between shifts, s.
pub const SHIFT_DWELL_S: f64 = 2.0;
/// The gearbox controller decides on the driver's demand filtered over this time, s (no shift hunting on pedal jitter).
pub const SHIFT_DEMAND_TAU_S: f64 = 1.0;
/// Lock-up clutch: closed from this gear and turbine speed on (flex lock-up of current automatics).
pub const LOCKUP_MIN_GEAR: usize = 3;
pub const LOCKUP_MIN_RPM: f64 = 900.0;

/// Shift schedule: the highest gear whose turbine speed is above the load-dependent
/// upshift speed (minus hysteresis for the gear engaged) with enough torque reserve.
/// `t_turbine_req(g)`: the turbine torque gear `g` (0-based) would need; `w_turbine(g)`: its turbine speed.
pub fn choose_gear(engine: &Engine, n_gears: usize, current: usize, w_turbine: &dyn Fn(usize) -> f64, t_turbine_req: &dyn Fn(usize) -> f64) -> usize {
    // The lowest gear below the red line is always acceptable (most wheel
    // torque); a higher one replaces it when its speed and torque reserve allow.
    // (Starting from 1st regardless let a full-throttle demand at 70 mph fall
    // back to 1st gear at the red line, where the car then stayed.)
    let mut best = 0;
    let mut base: Option<usize> = None;
    for g in 0..n_gears {
        let w = w_turbine(g);
        if rpm(w) > 0.95 * engine.max_rpm {
            continue;
        }
        let first_allowed = base.is_none();
        base.get_or_insert(g);
        let t = t_turbine_req(g);
        let wot = engine.t_wot(w.max(rad_s(engine.idle_rpm)));
        let load = (t / wot).clamp(0.0, 1.0);
        let mut n_up = SHIFT_RPM_BASE + SHIFT_RPM_PER_LOAD * load * load;
        if g <= current {
            n_up -= SHIFT_HYSTERESIS_RPM;
        }
        if first_allowed || (rpm(w) >= n_up && t <= SHIFT_TORQUE_RESERVE * wot) {
            best = g;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn a25a() -> Engine {
        Engine::new(2.487, 253.5, 650.0, 6600.0, 11.73 * 3.6e6, 700.0)
    }

    #[test]
    fn bsfc_and_idle_are_those_of_a_current_gasoline_engine() {
        let e = a25a();
        let bsfc = |t: f64, n: f64| {
            let p = e.point(t, rad_s(n), T_WARM_C);
            p.fuel_w / e.lhv_j_per_kg * 1000.0 * 3600.0 / (p.brake_w / 1000.0)
        };
        let best = bsfc(200.0, 2500.0);
        assert!((200.0..235.0).contains(&best), "best bsfc {best}");
        let light = bsfc(40.0, 2000.0);
        assert!((330.0..520.0).contains(&light), "light-load bsfc {light}");
        // Warm idle in neutral: ~0.7–1.1 L/h of gasoline (0.75 kg/L).
        let idle = e.point(700.0 / rad_s(650.0), rad_s(650.0), T_WARM_C);
        let l_per_h = idle.fuel_w / e.lhv_j_per_kg / 0.75 * 3600.0;
        assert!((0.5..1.2).contains(&l_per_h), "idle {l_per_h} L/h");
        // Overrun: engine braking, less fuel than idle.
        let o = e.overrun(rad_s(2000.0), T_WARM_C);
        assert!(o.brake_w < 0.0 && o.fuel_w < idle.fuel_w);
        // Cold friction.
        assert!((cold_factor(20.0) - 1.6).abs() < 1e-12 && cold_factor(95.0) == 1.0);
        let cold = e.point(50.0, rad_s(1500.0), 20.0);
        let warm = e.point(50.0, rad_s(1500.0), T_WARM_C);
        assert!(cold.fuel_w > 1.05 * warm.fuel_w);
    }

    #[test]
    fn converter_multiplies_torque_at_stall_and_couples() {
        let tc = TorqueConverter::new(253.5);
        let stall = tc.turbine_torque(rad_s(2400.0), 0.0);
        assert!((stall - 2.0 * 253.5).abs() < 1e-9);
        assert_eq!(tc.turbine_torque(300.0, 300.0), 0.0);
    }
}

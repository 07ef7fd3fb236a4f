//! The forward-facing 10 Hz simulation: a driver tracks the target speed,
//! pedal → torque, the car's longitudinal dynamics integrate the speed, and
//! every component's energy is booked in a [`Ledger`].
//!
//! Per step (dt = 0.1 s) forces are held constant; each force's work is F·dx
//! with the step's exact distance dx (trapezoidal for constant acceleration,
//! v0²/(2|a|) when the car stops inside the step), so the kinetic, potential
//! and road-load energies close with the drive work exactly; component speeds
//! are the step's mean speeds dx/dt·ratio.

use super::battery::Battery;
use super::car::{BevParts, ConvParts, Drive, SynthCar, ALTERNATOR_EFF, BASE_REGEN_FRACTION, G, REGEN_FADE_MPS};
use super::engine::{choose_gear, rad_s, rpm, Thermal, LOCKUP_MIN_GEAR, LOCKUP_MIN_RPM, SHIFT_DEMAND_TAU_S, SHIFT_DWELL_S, T_WARM_C};
use super::rng::{Ou, Rng};
use super::{Injection, Target};

pub const DT_S: f64 = 0.1;
/// Elevation at the start of every trip, m.
pub const Z0_M: f64 = 150.0;
/// Ambient of the BEV trips (summer day, like the i3 references) and of the conventional dyno tests (FTP cell 20–30 °C), °C.
pub const AMBIENT_BEV_C: f64 = 24.0;
pub const AMBIENT_CONV_C: f64 = 22.0;

pub const STREAM_PHYSICS: u64 = 1;
pub const STREAM_SENSORS: u64 = 2;

/// Driver: proportional gain on the speed error, 1/s.
const KP: f64 = 0.8;
/// Integral gain, 1/s², and the integral's limit, m/s².
const KI: f64 = 0.15;
const I_MAX: f64 = 0.6;
/// Feed-forward: mean target acceleration over a short preview window [t + a, t + b], s
/// (centred ahead of now to make up for the pedal/torque lag).
const PREVIEW_S: (f64, f64) = (-0.5, 1.5);
/// Foot + torque build-up lag of the pedal force, s.
const PEDAL_TAU_S: f64 = 0.3;
/// The driver's own speed wander while cruising: σ, m/s, and correlation time, s.
const WANDER_SIGMA: f64 = 0.2;
const WANDER_TAU_S: f64 = 15.0;
/// Holding the car at a stop: brake force as a share of its weight.
const HOLD_BRAKE_G: f64 = 0.3;
/// Base-load random variation (fans, pumps, lights cycling): σ W, correlation time s.
const ACC_SIGMA_W: f64 = 30.0;
const ACC_TAU_S: f64 = 60.0;

/// Every energy the generator books over a trip, J. Source = sum of the rest.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ledger {
    /// BEV: chemical energy released by the cells (Σ OCV·I·dt); conventional: fuel energy (LHV).
    pub source_j: f64,
    /// BEV: Σ V·I·dt at the battery terminals.
    pub battery_terminal_j: f64,
    pub battery_r0_j: f64,
    pub battery_rc_j: f64,
    /// Base + injected accessory loads (conventional: incl. alternator loss and the gearbox oil pump).
    pub accessory_j: f64,
    pub motor_inverter_j: f64,
    /// Fuel energy not turned into indicated work (exhaust, coolant).
    pub engine_thermal_j: f64,
    pub engine_friction_j: f64,
    pub engine_pumping_j: f64,
    /// Torque-converter slip (and lock-up clutch) losses.
    pub torque_converter_j: f64,
    pub gearbox_j: f64,
    pub friction_brake_j: f64,
    /// Coast-down road load (tyres, aero, bearings) incl. injected changes.
    pub road_load_j: f64,
    /// Change of kinetic energy (incl. rotating parts) over the trip.
    pub kinetic_j: f64,
    /// Change of potential energy over the trip.
    pub potential_j: f64,
    /// Wheel braking energy the driver asked for, and the part the motor took (BEV).
    pub braking_wheel_j: f64,
    pub regen_wheel_j: f64,
    /// Work of the powertrain at the wheels (negative parts = regen / engine braking).
    pub wheel_j: f64,
    pub distance_m: f64,
    pub time_s: f64,
}

impl Ledger {
    pub fn sinks_j(&self) -> f64 {
        self.battery_r0_j
            + self.battery_rc_j
            + self.accessory_j
            + self.motor_inverter_j
            + self.engine_thermal_j
            + self.engine_friction_j
            + self.engine_pumping_j
            + self.torque_converter_j
            + self.gearbox_j
            + self.friction_brake_j
            + self.road_load_j
            + self.kinetic_j
            + self.potential_j
    }
    /// (source − sinks)/source.
    pub fn closure(&self) -> f64 {
        (self.source_j - self.sinks_j()) / self.source_j.abs().max(1.0)
    }
}

/// One 10 Hz sample of the true state (values of the step starting at `t_s`).
#[derive(Debug, Clone, Copy, Default)]
pub struct Sample {
    pub t_s: f64,
    pub v_mps: f64,
    pub target_mps: f64,
    pub x_m: f64,
    pub z_m: f64,
    pub voltage_v: f64,
    pub current_a: f64,
    pub soc: f64,
    /// True fuel flow over the step, cm³/s.
    pub fuel_ccps: f64,
    pub gear: usize,
    pub engine_rpm: f64,
    pub coolant_c: f64,
    /// BEV motor torque, N·m (positive = driving).
    pub motor_torque_nm: f64,
}

#[derive(Debug, Clone)]
pub struct Run {
    pub samples: Vec<Sample>,
    pub ledger: Ledger,
    pub ambient_c: f64,
}

/// The road-load and mass the car really has on this trip.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Road {
    a: f64,
    b: f64,
    c: f64,
    wind: f64,
    pub m_total: f64,
    pub m_eff: f64,
}

/// Temperature the car's road-load coefficients hold for (EPA coast-downs
/// are corrected to 20 °C), °C.
pub const ROAD_LOAD_AT_C: f64 = 20.0;
/// Tyre rolling resistance falls by about this share per kelvin of ambient
/// (drum and coast-down studies find 0.6–1 %/K; the middle, as an
/// exponential law — deliberately not the diagnosis' linear ISO 28580 form).
pub const TYRE_RR_PER_K: f64 = 0.0085;

impl Road {
    /// The road load of the car at `ambient_c`: air density ∝ 1/T (ideal gas,
    /// equal pressure), tyre rolling resistance × exp(−TYRE_RR_PER_K·ΔT).
    pub fn new(car: &SynthCar, inj: Injection, ambient_c: f64) -> Road {
        let t = ambient_c.clamp(-40.0, 50.0);
        let rr = (-TYRE_RR_PER_K * (t - ROAD_LOAD_AT_C)).exp();
        let air = (273.15 + ROAD_LOAD_AT_C) / (273.15 + t);
        let mut r = Road { a: car.a_n * rr, b: car.b_n_per_mps * rr, c: car.c_n_per_mps2 * air, wind: 0.0, m_total: car.mass_kg, m_eff: 0.0 };
        match inj {
            Injection::Mass { kg } => {
                // Payload: translational mass, and rolling resistance ∝ weight (the A part).
                r.a *= (car.mass_kg + kg) / car.mass_kg;
                r.m_total += kg;
            }
            Injection::Headwind { mps } => r.wind = mps,
            Injection::RollingResistance { factor } => {
                r.a *= factor;
                r.b *= factor;
            }
            Injection::AeroDrag { factor } => r.c *= factor,
            _ => {}
        }
        r.m_eff = r.m_total + car.rot_mass_kg;
        r
    }
    /// Road load at speed v > 0 (air speed v + w), N.
    pub fn force(&self, v: f64) -> f64 {
        let air = v + self.wind;
        self.a + self.b * v + self.c * air * air.abs()
    }
    /// Kinematics of one step: (v1, dx, road-load force used).
    fn step(&self, v0: f64, f_applied: f64, f_grade: f64) -> (f64, f64, f64) {
        if v0 <= 0.0 {
            let resist = self.a + self.c * self.wind * self.wind.abs();
            let net = f_applied - f_grade - resist;
            if net <= 0.0 {
                return (0.0, 0.0, resist);
            }
            let v1 = net / self.m_eff * DT_S;
            return (v1, 0.5 * v1 * DT_S, resist);
        }
        let f_rl = self.force(v0);
        let a = (f_applied - f_grade - f_rl) / self.m_eff;
        let v1 = v0 + a * DT_S;
        if v1 < 0.0 {
            (0.0, v0 * v0 / (-2.0 * a), f_rl)
        } else {
            (v1, 0.5 * (v0 + v1) * DT_S, f_rl)
        }
    }
}

/// Target speed and grade lookups.
pub(crate) struct TargetView<'a> {
    t: &'a Target,
    x: Vec<f64>,
}

impl<'a> TargetView<'a> {
    pub fn new(t: &'a Target) -> TargetView<'a> {
        let x = t.distances_m();
        TargetView { t, x }
    }
    pub fn end_s(&self) -> f64 {
        self.t.time_s.last().copied().unwrap_or(0.0)
    }
    /// Speed at time `s` (linear: the route's segments have constant acceleration), 0 outside.
    pub fn speed(&self, s: f64) -> f64 {
        let ts = &self.t.time_s;
        let vs = &self.t.speed_mps;
        if ts.is_empty() || s < ts[0] || s > ts[ts.len() - 1] {
            return if ts.is_empty() || s < ts[0] { vs.first().copied().unwrap_or(0.0) } else { vs[vs.len() - 1] };
        }
        let k = ts.partition_point(|&a| a <= s);
        if k == 0 {
            return vs[0];
        }
        if k >= ts.len() {
            return vs[ts.len() - 1];
        }
        let (t0, t1) = (ts[k - 1], ts[k]);
        if t1 <= t0 {
            return vs[k];
        }
        vs[k - 1] + (vs[k] - vs[k - 1]) * (s - t0) / (t1 - t0)
    }
    /// Grade (%) of the target segment the position `x` is on.
    pub fn grade_pct(&self, x: f64) -> f64 {
        let g = &self.t.grade_pct;
        if g.is_empty() {
            return 0.0;
        }
        let k = self.x.partition_point(|&a| a <= x);
        g[k.saturating_sub(1).min(g.len() - 1)]
    }
}

pub fn sin_of_grade(pct: f64) -> f64 {
    let g = pct / 100.0;
    g / (1.0 + g * g).sqrt()
}

/// The driver: PI speed control with acceleration feed-forward from a short
/// preview and the driver's idea of the car's road load (the nominal car:
/// the driver does not know the injected effect; the PI removes it).
struct Driver {
    integ: f64,
    f_cmd: f64,
    wander: Ou,
}

impl Driver {
    fn new(rng: &mut Rng) -> Driver {
        Driver { integ: 0.0, f_cmd: 0.0, wander: Ou::new(rng, WANDER_SIGMA, WANDER_TAU_S, DT_S) }
    }
    fn force(&mut self, t: f64, v: f64, tv: &TargetView, nominal: &Road, sin: f64, rng: &mut Rng) -> f64 {
        let wander = self.wander.step(rng);
        let vt = tv.speed(t);
        let stop_ahead = vt <= 0.0 && tv.speed(t + 1.0) <= 0.0;
        let raw = if stop_ahead && v < 0.5 {
            self.integ = 0.0;
            -HOLD_BRAKE_G * nominal.m_total * G
        } else {
            let v_ref = vt + wander * (vt / 10.0).clamp(0.0, 1.0);
            let e = v_ref - v;
            let a_ff = (tv.speed(t + PREVIEW_S.1) - tv.speed(t + PREVIEW_S.0)) / (PREVIEW_S.1 - PREVIEW_S.0);
            self.integ = (self.integ + KI * e * DT_S).clamp(-I_MAX, I_MAX);
            let f_rl = if v > 0.0 { nominal.force(v) } else { 0.0 };
            nominal.m_eff * (a_ff + KP * e + self.integ) + f_rl + nominal.m_total * G * sin
        };
        self.f_cmd += (1.0 - (-DT_S / PEDAL_TAU_S).exp()) * (raw - self.f_cmd);
        self.f_cmd
    }
}

fn n_steps(tv: &TargetView) -> usize {
    (tv.end_s() / DT_S - 1e-9).ceil().max(1.0) as usize
}

pub fn run(car: &SynthCar, target: &Target, inj: Injection, seed: u64) -> Run {
    match &car.drive {
        Drive::Bev(p) => run_bev(car, p, target, inj, seed),
        Drive::Conventional(p) => run_conv(car, p, target, inj, seed),
    }
}

fn run_bev(car: &SynthCar, p: &BevParts, target: &Target, inj: Injection, seed: u64) -> Run {
    let tv = TargetView::new(target);
    let ambient = car.ambient_c.unwrap_or(AMBIENT_BEV_C);
    let road = Road::new(car, inj, ambient);
    let nominal = Road::new(car, Injection::None, ambient);
    let mut rng = Rng::new(seed, STREAM_PHYSICS);
    let mut driver = Driver::new(&mut rng);
    let mut acc_ou = Ou::new(&mut rng, ACC_SIGMA_W, ACC_TAU_S, DT_S);
    let mut bat = Battery::new(p.battery.clone(), p.soc0, ambient);
    let frac = match inj {
        Injection::RegenFraction { fraction } => fraction,
        _ => BASE_REGEN_FRACTION,
    };
    let extra = match inj {
        Injection::AccessoryPower { watts } => watts,
        _ => 0.0,
    };
    let (r, fd, eta, m) = (car.wheel_radius_m, car.final_drive, p.gear_eff, &p.motor);
    let n = n_steps(&tv);
    let mut samples = Vec::with_capacity(n + 100);
    let mut l = Ledger::default();
    let (mut v, mut x, mut z) = (0.0f64, 0.0f64, Z0_M);
    let mut k = 0usize;
    while k < n || (v > 0.0 && k < n + 300) {
        let t = k as f64 * DT_S;
        let sin = sin_of_grade(tv.grade_pct(x));
        let f_req = driver.force(t, v, &tv, &nominal, sin, &mut rng);
        let p_acc = (p.base_accessory_w + acc_ou.step(&mut rng)).max(0.0) + extra;
        let w0 = v * fd / r;
        let (p_dis, p_chg) = bat.power_limits();
        let (e_min, e_max) = (-0.98 * p_chg - p_acc, 0.98 * p_dis - p_acc);
        let (t_m, f_drive, f_fric, f_regen) = if f_req >= 0.0 {
            let t_want = (f_req * r / (fd * eta)).min(m.t_limit(w0));
            let t_m = m.limit_to_power(t_want, w0, e_min, e_max);
            (t_m, t_m * fd * eta / r, 0.0, 0.0)
        } else {
            let f_brk = -f_req;
            let fade = ((v - REGEN_FADE_MPS.0) / (REGEN_FADE_MPS.1 - REGEN_FADE_MPS.0)).clamp(0.0, 1.0);
            let mut f_regen = (frac * f_brk * fade).min(m.t_limit(w0) * fd / (eta * r));
            if v > 0.0 {
                f_regen = f_regen.min(p.regen_power_max_w / (eta * v));
            }
            let t_m = m.limit_to_power(-f_regen * r * eta / fd, w0, e_min, e_max);
            let f_regen = -t_m * fd / (eta * r);
            (t_m, -f_regen, f_brk - f_regen, f_regen)
        };
        let f_grade = road.m_total * G * sin;
        let (v1, dx, f_rl) = road.step(v, f_drive - f_fric, f_grade);
        let w = dx / DT_S * fd / r;
        let p_shaft = t_m * w;
        let loss = m.loss(t_m, w);
        let p_term = p_shaft + loss + p_acc;
        let soc = bat.soc;
        let bs = bat.step(p_term, DT_S);
        l.source_j += bs.chemical_j;
        l.battery_r0_j += bs.r0_loss_j;
        l.battery_rc_j += bs.rc_j;
        l.battery_terminal_j += p_term * DT_S;
        l.accessory_j += p_acc * DT_S;
        l.motor_inverter_j += loss * DT_S;
        l.gearbox_j += p_shaft * DT_S - f_drive * dx;
        l.friction_brake_j += f_fric * dx;
        l.road_load_j += f_rl * dx;
        l.potential_j += f_grade * dx;
        l.kinetic_j += 0.5 * road.m_eff * (v1 * v1 - v * v);
        l.wheel_j += f_drive * dx;
        if f_req < 0.0 {
            l.braking_wheel_j += -f_req * dx;
            l.regen_wheel_j += f_regen * dx;
        }
        samples.push(Sample {
            t_s: t,
            v_mps: v,
            target_mps: tv.speed(t),
            x_m: x,
            z_m: z,
            voltage_v: bs.voltage_v,
            current_a: bs.current_a,
            soc,
            motor_torque_nm: t_m,
            ..Sample::default()
        });
        v = v1;
        x += dx;
        z += sin * dx;
        k += 1;
    }
    l.distance_m = x;
    l.time_s = k as f64 * DT_S;
    Run { samples, ledger: l, ambient_c: ambient }
}

fn run_conv(car: &SynthCar, p: &ConvParts, target: &Target, inj: Injection, seed: u64) -> Run {
    let tv = TargetView::new(target);
    let (ambient, t0) = match inj {
        Injection::ColdStart { ambient_c } => (ambient_c, ambient_c),
        _ => (car.ambient_c.unwrap_or(AMBIENT_CONV_C), T_WARM_C),
    };
    // On the road: a cold start's trip also has the cold day's road load (the
    // "without" energy keeps that and only warms the engine).
    let road = Road::new(car, inj, ambient);
    let nominal = Road::new(car, Injection::None, ambient);
    let mut rng = Rng::new(seed, STREAM_PHYSICS);
    let mut driver = Driver::new(&mut rng);
    let mut acc_ou = Ou::new(&mut rng, ACC_SIGMA_W, ACC_TAU_S, DT_S);
    let mut thermal = Thermal::new(p.engine.displacement_m3 * 1e3, t0);
    let extra = match inj {
        Injection::AccessoryPower { watts } => watts,
        _ => 0.0,
    };
    let (r, fd, eta, e, tc) = (car.wheel_radius_m, car.final_drive, p.gear_eff, &p.engine, &p.tc);
    let w_idle = rad_s(e.idle_rpm);
    let w_max = rad_s(e.max_rpm);
    let n = n_steps(&tv);
    let mut samples = Vec::with_capacity(n + 100);
    let mut l = Ledger::default();
    let (mut v, mut x, mut z) = (0.0f64, 0.0f64, Z0_M);
    let mut gear = 0usize;
    let mut last_shift = f64::NEG_INFINITY;
    let mut f_shift = 0.0f64;
    let mut k = 0usize;
    while k < n || (v > 0.0 && k < n + 300) {
        let t = k as f64 * DT_S;
        let sin = sin_of_grade(tv.grade_pct(x));
        let f_req = driver.force(t, v, &tv, &nominal, sin, &mut rng);
        // The alternator's share of the base-load variation is mechanical load / its efficiency.
        let p_acc = (p.base_accessory_w + acc_ou.step(&mut rng) / ALTERNATOR_EFF).max(0.0) + extra;
        let ratio = |g: usize| p.gears[g] * fd;
        let t_req = |g: usize| if f_req >= 0.0 { f_req * r / (ratio(g) * eta) } else { f_req * r * eta / ratio(g) };
        f_shift += (1.0 - (-DT_S / SHIFT_DEMAND_TAU_S).exp()) * (f_req - f_shift);
        let t_shift = |g: usize| f_shift.max(0.0) * r / (ratio(g) * eta);
        if v < 0.1 {
            if gear != 0 {
                gear = 0;
                last_shift = t;
            }
        } else if t - last_shift >= SHIFT_DWELL_S {
            let g = choose_gear(e, p.gears.len(), gear, &|g| v * ratio(g) / r, &t_shift);
            if g != gear {
                gear = g;
                last_shift = t;
            }
        }
        let gr = ratio(gear);
        let wt = v * gr / r;
        let tt_req = t_req(gear);
        let locked = gear + 1 >= LOCKUP_MIN_GEAR && rpm(wt) >= LOCKUP_MIN_RPM;
        let tc_now = thermal.t_c;
        // Engine speed, engine brake torque and turbine torque.
        let (we, te, tt) = if locked {
            let t_acc = p_acc / wt + p.oil_pump_nm;
            let te = (tt_req + t_acc).clamp(e.t_min(wt, tc_now), e.t_wot(wt));
            (wt, te, te - t_acc)
        } else {
            let creep = if wt < w_idle { tc.turbine_torque(w_idle, wt) } else { 0.0 };
            if tt_req <= creep {
                (w_idle, tc.pump_torque(w_idle, wt) + p_acc / w_idle + p.oil_pump_nm, creep)
            } else {
                let lo0 = w_idle.max(wt);
                let bisect = |f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64| {
                    // f(lo) < 0 ≤ f(hi)
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if f(mid) < 0.0 {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    hi
                };
                let need = |wp: f64| tc.turbine_torque(wp, wt) - tt_req;
                let mut wp = if need(w_max) < 0.0 { w_max } else { bisect(&need, lo0, w_max) };
                let headroom = |wp: f64| e.t_wot(wp) - (tc.pump_torque(wp, wt) + p_acc / wp + p.oil_pump_nm);
                if headroom(wp) < 0.0 {
                    // Full throttle: the speed where the converter absorbs all the engine gives.
                    wp = bisect(&|w: f64| -headroom(w), lo0, wp);
                }
                (wp, tc.pump_torque(wp, wt) + p_acc / wp + p.oil_pump_nm, tc.turbine_torque(wp, wt))
            }
        };
        let f_drive = if tt >= 0.0 { tt * gr * eta / r } else { tt * gr / (eta * r) };
        let f_fric = (f_drive - f_req).max(0.0);
        let f_grade = road.m_total * G * sin;
        let (v1, dx, f_rl) = road.step(v, f_drive - f_fric, f_grade);
        let wt_avg = dx / DT_S * gr / r;
        let we_f = if locked { wt_avg.max(w_idle) } else { we };
        let pt = e.run(te, we_f, tc_now);
        let p_acc_total = p_acc + p.oil_pump_nm * we_f;
        let tc_in = pt.brake_w - p_acc_total;
        let tc_out = tt * wt_avg;
        l.source_j += pt.fuel_w * DT_S;
        l.engine_thermal_j += (pt.fuel_w - pt.indicated_w) * DT_S;
        l.engine_friction_j += pt.friction_w * DT_S;
        l.engine_pumping_j += pt.pumping_w * DT_S;
        l.accessory_j += p_acc_total * DT_S;
        l.torque_converter_j += (tc_in - tc_out) * DT_S;
        l.gearbox_j += tc_out * DT_S - f_drive * dx;
        l.friction_brake_j += f_fric * dx;
        l.road_load_j += f_rl * dx;
        l.potential_j += f_grade * dx;
        l.kinetic_j += 0.5 * road.m_eff * (v1 * v1 - v * v);
        l.wheel_j += f_drive * dx;
        if f_req < 0.0 {
            l.braking_wheel_j += -f_req * dx;
        }
        samples.push(Sample {
            t_s: t,
            v_mps: v,
            target_mps: tv.speed(t),
            x_m: x,
            z_m: z,
            fuel_ccps: pt.fuel_w / e.lhv_j_per_kg * 1000.0 / p.density_g_per_cc,
            gear: gear + 1,
            engine_rpm: rpm(we_f),
            coolant_c: tc_now,
            ..Sample::default()
        });
        thermal.step(&pt, ambient, DT_S);
        v = v1;
        x += dx;
        z += sin * dx;
        k += 1;
    }
    l.distance_m = x;
    l.time_s = k as f64 * DT_S;
    Run { samples, ledger: l, ambient_c: ambient }
}

//! The node loop (one time loop owns stepping): route → per-step demand →
//! powertrain step → energy ledger, per-node trace, warnings → summary.

use serde::{Deserialize, Serialize};

use crate::balance::{self, BalanceRow, Case, Closure, Ledger, Row};
use crate::error::{Error, Result};
use crate::fuel::{ELECTRICITY_GHG_WTW_G_PER_KWH, ELECTRICITY_PEU_WTW_KWH_PER_KWH};
use crate::powertrain::{self, phev::Mode, Demand};
use crate::route::{segment, Route};
use crate::units::*;
use crate::model::Form;
use crate::vehicle::{PowertrainKind, Vehicle};

use crate::flows::N_POWERS;
pub use crate::flows::{Flows, NotDrivable, NotDrivableWhy, State, Warning, WarningKind, Warnings};

/// One step of the per-node series (for plots and the diagnosis).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Step {
    /// Time and distance at the end of the step.
    pub time_s: f64,
    pub distance_m: f64,
    pub dt_s: f64,
    pub case: Case,
    pub speed_start_mps: f64,
    pub speed_end_mps: f64,
    pub accel_mps2: f64,
    pub grade_pct: f64,
    pub tractive_w: f64,
    pub friction_brake_w: f64,
    pub driveline_in_w: f64,
    pub transmission_in_w: f64,
    pub motor_mech_w: f64,
    pub motor_electric_w: f64,
    pub battery_terminal_w: f64,
    pub battery_internal_w: f64,
    pub engine_out_w: f64,
    pub fuel_w: f64,
    pub fuel_rate_gps: f64,
    /// 1-based gear, 0 when the vehicle has no transmission.
    pub gear: u8,
    pub mode: Option<Mode>,
    pub engine_on: bool,
    pub engine_speed_rpm: f64,
    pub engine_torque_nm: f64,
    pub motor_torque_nm: f64,
    pub soc_pct: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Initial SOC, %; default the vehicle's.
    pub soc_initial_pct: Option<f64>,
    /// Iterate the initial SOC until it equals the final SOC (Section 5).
    pub charge_balance: bool,
    /// Keep the per-node series.
    pub record_trace: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: true }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeShare {
    pub name: String,
    pub time_s: f64,
    pub pct: f64,
}

/// How the energy of a route that charge balancing could not balance
/// carries its SOC difference (`Summary::energy_kj`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Unbalanced {
    /// The battery was depleted: the grid energy to recharge it is included.
    GridRecharge,
    /// The battery was charged: the SOC correction (Eq 3-81) is included.
    SocCorrection,
}

/// Outputs of 3.5 and Appendix A.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub vehicle: String,
    pub route: String,
    pub powertrain: PowertrainKind,
    pub time_s: f64,
    pub distance_m: f64,
    pub idle_time_s: f64,
    /// Fuel energy into the engine, including start penalties, kJ.
    pub fuel_kj: f64,
    pub fuel_l: f64,
    pub fuel_gal: f64,
    /// Grid energy to restore the battery's net change through the charger
    /// (Eq 3-53), kJ; negative if the route charged the battery.
    pub grid_kj: f64,
    pub soc_initial_pct: f64,
    pub soc_final_pct: f64,
    /// Net battery internal energy drawn, kJ (positive = depleted).
    pub battery_internal_net_kj: f64,
    /// Fuel + k_SOC × battery internal energy drawn (Eq 3-81, see docs).
    pub soc_corrected_fuel_kj: f64,
    pub k_soc: f64,
    pub charge_balanced: Option<bool>,
    /// Charge balancing ended without converging (`charge_balanced` false):
    /// the route starts and ends at different SOCs, and the energy ranked
    /// carries the difference this way. Absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unbalanced: Option<Unbalanced>,
    /// The energy routes are ranked by, kJ: fuel (conventional), grid (BEV),
    /// PHEV: SOC-corrected fuel in the thesis form; in the default form fuel
    /// + grid when the battery was depleted, SOC-corrected fuel when charged.
    pub energy_kj: f64,
    pub ghg_g: f64,
    pub peu_kwh: f64,
    pub mpg: Option<f64>,
    pub mpgge: Option<f64>,
    pub wh_per_km: f64,
    pub wh_per_mi: f64,
    pub l_per_100km: Option<f64>,
    pub engine_starts: u32,
    pub gear_shifts: u32,
    pub engine_on_time_s: f64,
    pub mean_engine_speed_moving_rpm: Option<f64>,
    pub time_in_gear: Vec<TimeShare>,
    pub time_in_mode: Vec<TimeShare>,
    /// Share of fuel by drive case, ANL's definition (4.8.3): cruise is
    /// |a| < 0.2 m/s², acceleration and deceleration beyond, idle at rest.
    pub fuel_share_pct: Option<FuelShare>,
    /// Net tractive propel energy over powertrain input (Eq 4-2), %.
    pub vehicle_efficiency_pct: f64,
    /// Set when the model cannot drive the route with this vehicle
    /// (`Warnings::not_drivable`): the ranking then places it last, unranked.
    /// Absent when drivable, so drivable outputs are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub not_drivable: Option<NotDrivable>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FuelShare {
    pub acceleration: f64,
    pub cruise: f64,
    pub deceleration: f64,
    pub idle: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimResult {
    pub summary: Summary,
    pub balance: Vec<BalanceRow>,
    pub closure: Vec<Closure>,
    pub warnings: Vec<Warning>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub trace: Vec<Step>,
}

/// The Appendix A row of each power of [`Flows::powers`], in its order.
const POWER_ROWS: [Row; N_POWERS] = [
    Row::RoadLoad, Row::Grade, Row::Inertia, Row::Tractive, Row::FrictionBrakeLoss, Row::DrivelineOut, Row::DrivelineLoss,
    Row::DrivelineIn, Row::TransmissionOut, Row::TransmissionLoss, Row::TransmissionIn, Row::EngineShaft, Row::MotorMech,
    Row::MotorLoss, Row::MotorElectric, Row::AccessoryLoad, Row::BatteryTerminal, Row::BatteryLoss, Row::BatteryInternal,
    Row::EngineIdleLoss, Row::EngineDecelLoss, Row::EngineOut, Row::EngineLoss, Row::Fuel,
];
/// `Row::Fuel`'s place in [`POWER_ROWS`].
const FUEL: usize = N_POWERS - 1;

/// Which powers of [`POWER_ROWS`] the ledger adds for a powertrain: the
/// rows its balance reports (`balance::rows`, checked by a test below).
/// The others are zero in every step of that powertrain (a BEV has no
/// engine, a conventional car no battery), and a sum that starts at +0 is
/// the same with or without adding zeros, so leaving them out changes no
/// value; it saves their arithmetic in every step.
const fn powers_of(rows: &[Row]) -> [bool; N_POWERS] {
    let mut mask = [false; N_POWERS];
    let mut k = 0;
    while k < N_POWERS {
        let mut i = 0;
        while i < rows.len() {
            if rows[i] as usize == POWER_ROWS[k] as usize {
                mask[k] = true;
            }
            i += 1;
        }
        k += 1;
    }
    mask
}
const BEV_POWERS: [bool; N_POWERS] = powers_of(&[
    Row::RoadLoad, Row::Grade, Row::Inertia, Row::Tractive, Row::FrictionBrakeLoss, Row::DrivelineOut, Row::DrivelineLoss,
    Row::DrivelineIn, Row::MotorMech, Row::MotorLoss, Row::MotorElectric, Row::AccessoryLoad, Row::BatteryTerminal,
    Row::BatteryLoss, Row::BatteryInternal,
]);
const CONVENTIONAL_POWERS: [bool; N_POWERS] = powers_of(&[
    Row::RoadLoad, Row::Grade, Row::Inertia, Row::Tractive, Row::FrictionBrakeLoss, Row::DrivelineOut, Row::DrivelineLoss,
    Row::DrivelineIn, Row::TransmissionOut, Row::TransmissionLoss, Row::TransmissionIn, Row::AccessoryLoad,
    Row::EngineIdleLoss, Row::EngineDecelLoss, Row::EngineOut, Row::EngineLoss, Row::Fuel,
]);
/// A PHEV fills nearly every row (both motor positions together).
const PHEV_POWERS: [bool; N_POWERS] = [true; N_POWERS];
/// The masks above, by the index `Run::drive` is instantiated with (a
/// constant there, so the compiler leaves the masked-out rows' code out).
const POWERS: [[bool; N_POWERS]; 3] = [BEV_POWERS, CONVENTIONAL_POWERS, PHEV_POWERS];


struct Run {
    /// The ledger's energies, J, per case (propel, brake, idle) and power
    /// of `Flows::powers` (rows `POWER_ROWS`), each added to as the
    /// ledger's own row would be, in the same order; `Run::ledger` makes
    /// the ledger of them.
    energy_j: [[f64; N_POWERS]; 3],
    /// Engine start energy per case, J (`Row::EngineStartLoss`).
    start_j: [f64; 3],
    state: State,
    warnings: Warnings,
    trace: Vec<Step>,
    time_s: f64,
    idle_s: f64,
    gear_time_s: [f64; 16],
    mode_time_s: [f64; 3],
    engine_on_s: f64,
    engine_speed_time: f64,
    engine_moving_s: f64,
    fuel_by_drive_j: [f64; 4],
    /// Steps driven (idle and segments).
    steps: usize,
}

/// Runs the node loop once from an initial SOC.
fn run(v: &Vehicle, route: &Route, soc_i: f64, record: bool, engine: Option<&EngineSpeedLog>) -> Run {
    let mut r = Run {
        energy_j: [[0.0; N_POWERS]; 3],
        start_j: [0.0; 3],
        state: State::new(soc_i),
        warnings: Warnings::default(),
        trace: if record { Vec::with_capacity(route.nodes.len() * 2) } else { Vec::new() },
        time_s: 0.0,
        idle_s: 0.0,
        gear_time_s: [0.0; 16],
        mode_time_s: [0.0; 3],
        engine_on_s: 0.0,
        engine_speed_time: 0.0,
        engine_moving_s: 0.0,
        fuel_by_drive_j: [0.0; 4],
        steps: 0,
    };
    // One loop per powertrain, each with its step inlined.
    match v.kind {
        PowertrainKind::Bev => r.drive::<0>(v, route, record, engine, powertrain::bev::step),
        PowertrainKind::Conventional => r.drive::<1>(v, route, record, engine, powertrain::conventional::step),
        PowertrainKind::Phev => r.drive::<2>(v, route, record, engine, powertrain::phev::step),
    }
    r
}

/// A logged engine speed (a measured trip's OBD or CAN channel) on the
/// route's time axis, kept as its running integral so that the mean over
/// any step is exact whatever the log's rate.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineSpeedLog {
    t_s: Vec<f64>,
    /// ∫ω dt from the first sample, rad.
    angle_rad: Vec<f64>,
}

impl EngineSpeedLog {
    /// From samples at increasing times `t_s` (s, the route's clock) of
    /// engine speed, rad/s. None without at least two samples.
    pub fn new(t_s: &[f64], rad_s: &[f64]) -> Option<EngineSpeedLog> {
        let n = t_s.len().min(rad_s.len());
        if n < 2 {
            return None;
        }
        Some(EngineSpeedLog { t_s: t_s[..n].to_vec(), angle_rad: crate::numeric::cumulative(&t_s[..n], &rad_s[..n]) })
    }
    /// The mean engine speed over [t0, t1], rad/s; None outside the log.
    pub fn mean_rad_s(&self, t0: f64, t1: f64) -> Option<f64> {
        let (first, last) = (self.t_s[0], self.t_s[self.t_s.len() - 1]);
        if !(t1 > t0) || t0 < first - 1e-9 || t1 > last + 1e-9 {
            return None;
        }
        let at = |t: f64| crate::numeric::interp(&self.t_s, &self.angle_rad, t);
        Some((at(t1) - at(t0)) / (t1 - t0))
    }
}

/// Calls `f` with the demand of every step of the route in order (an idle
/// step where a node waits, then the segment to the next node) and its
/// kinematics `[start speed, end speed, acceleration, grade %]`. The demands
/// depend on the route and the glider only, never on the powertrain's state,
/// so charge balancing computes them once for all its runs.
#[inline]
fn for_each_demand(v: &Vehicle, route: &Route, mut f: impl FnMut(&Demand, [f64; 4])) {
    let nodes = &route.nodes;
    let origin = nodes[0].distance_m;
    let mut time_s = 0.0;
    for i in 0..nodes.len() {
        let n = &nodes[i];
        if n.idle_s > 0.0 {
            time_s += n.idle_s;
            let d = Demand {
                case: Case::Idle,
                dt_s: n.idle_s,
                v_mean_mps: 0.0,
                forces: Default::default(),
                tractive_w: 0.0,
                shaft_rad_s: 0.0,
                distance_m: n.distance_m - origin,
                time_s,
                engine_rad_s: None,
            };
            f(&d, [0.0, 0.0, 0.0, n.grade_pct]);
        }
        if i + 1 < nodes.len() {
            let b = &nodes[i + 1];
            if b.distance_m == n.distance_m {
                continue; // two stopped nodes at one place: nothing to drive
            }
            let s = segment(n, b);
            let forces = v.glider.forces(s.va_mps, s.vb_mps, s.accel_mps2, s.grade_pct, v.glider.headwind_mps);
            let v_mean = 0.5 * (s.va_mps + s.vb_mps);
            let p_tr = forces.tractive_n() * v_mean;
            time_s += s.dt_s;
            let d = Demand {
                case: if p_tr >= 0.0 { Case::Propel } else { Case::Brake },
                dt_s: s.dt_s,
                v_mean_mps: v_mean,
                forces,
                tractive_w: p_tr,
                shaft_rad_s: v.driveline.shaft_speed_rad_s(v_mean),
                distance_m: b.distance_m - origin,
                time_s,
                engine_rad_s: None,
            };
            f(&d, [s.va_mps, s.vb_mps, s.accel_mps2, s.grade_pct]);
        }
    }
}

/// The final SOC of a run over precomputed demands: the powertrain
/// steps alone, without the ledger, trace or accounting a full run keeps
/// (the same steps in the same order, so the same SOC as `run`).
fn final_soc(v: &Vehicle, demands: &[Demand], soc_i: f64) -> f64 {
    if v.kind == PowertrainKind::Conventional {
        return soc_i; // no battery
    }
    let soc_after = |step: fn(&Vehicle, &mut State, &Demand, &mut Warnings) -> Flows| {
        let mut state = State::new(soc_i);
        let mut warnings = Warnings::default();
        for d in demands {
            step(v, &mut state, d, &mut warnings);
        }
        state.soc_pct
    };
    if v.kind == PowertrainKind::Phev {
        soc_after(powertrain::phev::step)
    } else {
        soc_after(powertrain::bev::step)
    }
}

/// What [`run_from`] drove: time s, fuel J (starts included) and battery
/// internal energy J, the ledger's totals of those rows.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stepped {
    pub time_s: f64,
    pub fuel_j: f64,
    pub battery_internal_j: f64,
}

/// Runs the powertrain over a route from a given state, which it leaves as
/// the route's end left it: the same steps in the same order as `run`, so a
/// route cut into pieces run one after the other from the carried state
/// costs what the whole route costs (eco-routing costs a piece from the
/// state a path arrives with, docs/routing.md). No ledger, trace or warnings.
pub fn run_from(v: &Vehicle, route: &Route, state: &mut State) -> Stepped {
    let mut warnings = Warnings::default();
    let mut out = Stepped::default();
    let e0 = state.e_int_j;
    for_each_demand(v, route, |d, _| {
        let f = match v.kind {
            PowertrainKind::Bev => powertrain::bev::step(v, state, d, &mut warnings),
            PowertrainKind::Conventional => powertrain::conventional::step(v, state, d, &mut warnings),
            PowertrainKind::Phev => powertrain::phev::step(v, state, d, &mut warnings),
        };
        out.time_s += d.dt_s;
        out.fuel_j += f.fuel * d.dt_s + f.start_j;
    });
    out.battery_internal_j = state.e_int_j - e0;
    out
}

impl Run {
    /// Steps the whole route with one powertrain's `step` (inlined: one
    /// loop per powertrain), with a logged engine speed if given; the
    /// ledger adds the powers of `POWERS[P]`.
    #[inline(always)]
    fn drive<const P: usize>(&mut self, v: &Vehicle, route: &Route, record: bool, engine: Option<&EngineSpeedLog>, step: impl Fn(&Vehicle, &mut State, &Demand, &mut Warnings) -> Flows) {
        for_each_demand(v, route, |d, kin| {
            let logged;
            let d = match engine {
                Some(log) => {
                    logged = Demand { engine_rad_s: log.mean_rad_s(d.time_s - d.dt_s, d.time_s), ..*d };
                    &logged
                }
                None => d,
            };
            let f = step(v, &mut self.state, d, &mut self.warnings);
            self.account::<P>(v, d, &f, kin, record);
        });
    }

    /// The ledger of the run (Appendix A), from `energy_j` and `start_j`.
    fn ledger(&self) -> Ledger {
        let mut l = Ledger::default();
        for c in 0..3 {
            for (k, row) in POWER_ROWS.iter().enumerate() {
                l.j[*row as usize][c] = self.energy_j[c][k];
            }
            l.j[Row::EngineStartLoss as usize][c] = self.start_j[c];
        }
        l
    }

    /// Adds a step's flows `f` to the ledger, the accounting and the trace.
    /// `kin` = [start speed, end speed, acceleration, grade %] of the step.
    #[inline(always)]
    fn account<const P: usize>(&mut self, v: &Vehicle, d: &Demand, f: &Flows, kin: [f64; 4], record: bool) {
        let [va, vb, accel, grade] = kin;
        self.steps += 1;
        let dt = d.dt_s;
        let c = d.case;
        let p = f.powers();
        let e = &mut self.energy_j[c as usize];
        for k in 0..N_POWERS {
            if POWERS[P][k] {
                e[k] += p[k] * dt;
            }
        }
        // After the fuel power's energy, as the ledger's Fuel row had it.
        e[FUEL] += f.start_j;
        self.start_j[c as usize] += f.start_j;

        let st = &self.state;
        self.time_s += dt;
        let has_gears = v.transmission.is_some();
        if has_gears {
            self.gear_time_s[st.gear.min(15)] += dt;
        }
        if v.kind == PowertrainKind::Phev {
            self.mode_time_s[st.mode as usize] += dt;
        }
        if c == Case::Idle {
            self.idle_s += dt;
        }
        if st.engine_on {
            self.engine_on_s += dt;
            if c != Case::Idle {
                self.engine_speed_time += st.engine_rad_s * dt;
                self.engine_moving_s += dt;
            }
        }
        let fuel_j = f.fuel * dt + f.start_j;
        let drive = if c == Case::Idle {
            3
        } else if accel.abs() < 0.2 {
            1
        } else if accel > 0.0 {
            0
        } else {
            2
        };
        self.fuel_by_drive_j[drive] += fuel_j;
        if record {
            self.trace.push(Step {
                time_s: self.time_s,
                distance_m: d.distance_m,
                dt_s: dt,
                case: c,
                speed_start_mps: va,
                speed_end_mps: vb,
                accel_mps2: accel,
                grade_pct: grade,
                tractive_w: f.tractive,
                friction_brake_w: f.friction,
                driveline_in_w: f.dl_in,
                transmission_in_w: f.trans_in,
                motor_mech_w: f.motor_mech,
                motor_electric_w: f.motor_elec,
                battery_terminal_w: f.batt_term,
                battery_internal_w: f.batt_int,
                engine_out_w: f.eng_out,
                fuel_w: f.fuel + f.start_j / dt.max(1e-9),
                fuel_rate_gps: v.engine.as_ref().map_or(0.0, |e| e.fuel.rate_g_per_s(f.fuel)),
                gear: if has_gears { st.gear as u8 + 1 } else { 0 },
                mode: (v.kind == PowertrainKind::Phev).then_some(st.mode),
                engine_on: st.engine_on,
                engine_speed_rpm: rpm(st.engine_rad_s),
                engine_torque_nm: st.engine_torque_nm,
                motor_torque_nm: st.motor_torque_nm,
                soc_pct: st.soc_pct,
            });
        }
    }
}

/// Simulates a route. Errors only for inputs the model cannot run (an SOC
/// outside 0–100 %); a demand beyond the powertrain is a warning in the result.
pub fn simulate(v: &Vehicle, route: &Route, opts: &SimOptions) -> Result<SimResult> {
    simulate_logged(v, route, opts, None)
}

/// [`simulate`] with a logged engine speed: a conventional vehicle's engine
/// runs at it instead of at the speed of the gear the shift schedule picks
/// (the diagnosis of a measured trip that logged it). Other powertrains
/// ignore it.
pub fn simulate_logged(v: &Vehicle, route: &Route, opts: &SimOptions, engine: Option<&EngineSpeedLog>) -> Result<SimResult> {
    let base_soc = v.battery.as_ref().map_or(0.0, |b| b.soc_initial_pct);
    let soc_i = match opts.soc_initial_pct {
        Some(s) if v.battery.is_some() => crate::error::check("simulation", "soc_initial_pct", s, 0.0, 100.0)?,
        Some(_) => return Err(Error::field("simulation", "soc_initial_pct", format!("vehicle `{}` has no battery", v.id))),
        None => base_soc,
    };
    let (r, balanced) = if opts.charge_balance && v.kind == PowertrainKind::Phev {
        let (soc, ok) = charge_balance(v, route);
        (run(v, route, soc, opts.record_trace, engine), Some(ok))
    } else {
        (run(v, route, soc_i, opts.record_trace, engine), None)
    };
    Ok(finish(v, route, r, balanced))
}

/// SOC balance tolerance, percentage points.
pub const CHARGE_BALANCE_TOL_PCT: f64 = 0.05;

/// Finds the initial SOC whose final SOC equals it (Section 5: "iterated with
/// different initial SOC values until the SOC at the start and end ... are as
/// close as possible"): a root of f(s) = SOC_final(s) − s, bracketed around
/// the SOC window (else 0–100 %) and found by Illinois regula falsi with
/// bisection steps; f can jump where the mode sequence changes, so the
/// closest SOC found is returned with whether it is within the tolerance.
pub fn charge_balance(v: &Vehicle, route: &Route) -> (f64, bool) {
    let mut demands = Vec::with_capacity(2 * route.nodes.len());
    for_each_demand(v, route, |d, _| demands.push(*d));
    let f = |s: f64| final_soc(v, &demands, s) - s;
    // A charge-sustaining strategy ends near its SOC window, so the bracket
    // around the window is tried first; 0–100 % if it holds no sign change.
    let (w_lo, w_hi) = v.battery.as_ref().map_or((0.0, 100.0), |b| ((b.soc_min_pct - 10.0).max(0.0), (b.soc_max_pct + 10.0).min(100.0)));
    let (mut lo, mut hi) = (w_lo, w_hi);
    let (mut flo, mut fhi) = (f(lo), f(hi));
    if flo.signum() == fhi.signum() {
        let (l2, h2) = (0.0, 100.0);
        let (fl2, fh2) = (if lo == l2 { flo } else { f(l2) }, if hi == h2 { fhi } else { f(h2) });
        // Keep the narrowest bracket that has a sign change.
        if fl2.signum() != flo.signum() {
            hi = lo;
            fhi = flo;
            lo = l2;
            flo = fl2;
        } else if fh2.signum() != fhi.signum() {
            lo = hi;
            flo = fhi;
            hi = h2;
            fhi = fh2;
        } else {
            lo = l2;
            flo = fl2;
            hi = h2;
            fhi = fh2;
        }
    }
    let mut best = if flo.abs() < fhi.abs() { (lo, flo) } else { (hi, fhi) };
    if flo.signum() == fhi.signum() {
        return (best.0, best.1.abs() <= CHARGE_BALANCE_TOL_PCT);
    }
    // Illinois regula falsi (superlinear on smooth parts), with a bisection
    // step whenever the bracket shrinks too slowly (safe at jumps).
    let mut side = 0i8;
    for _ in 0..40 {
        let width = hi - lo;
        let mut mid = if (fhi - flo).abs() > 1e-12 { lo - flo * (hi - lo) / (fhi - flo) } else { 0.5 * (lo + hi) };
        if !(mid > lo && mid < hi) {
            mid = 0.5 * (lo + hi);
        }
        let fm = f(mid);
        if fm.abs() < best.1.abs() {
            best = (mid, fm);
        }
        if fm.abs() <= CHARGE_BALANCE_TOL_PCT || width < 1e-4 {
            break;
        }
        if fm.signum() == flo.signum() {
            lo = mid;
            flo = fm;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = mid;
            fhi = fm;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
        if hi - lo > 0.7 * width {
            // Slow progress (a jump in f): bisect once.
            let m = 0.5 * (lo + hi);
            let fmb = f(m);
            if fmb.abs() < best.1.abs() {
                best = (m, fmb);
            }
            if fmb.signum() == flo.signum() {
                lo = m;
                flo = fmb;
            } else {
                hi = m;
                fhi = fmb;
            }
            side = 0;
        }
    }
    (best.0, best.1.abs() <= CHARGE_BALANCE_TOL_PCT)
}

fn finish(v: &Vehicle, route: &Route, r: Run, charge_balanced: Option<bool>) -> SimResult {
    let mut ledger = r.ledger();
    // Charger (Eq 3-53). Thesis form, as Table A-1: each drive case's own
    // internal energy, drawn (> 0) through the charger, E/η, and returned
    // (< 0) through it, E·η (A-1's brake column: −1271 → −1106 kJ), so that
    // no charging loss is negative. Default form: the charger restores the
    // battery's net energy, E_net/η (what a wall meter sees after the
    // route); its loss is shared among the cases that drew energy.
    if let Some(b) = &v.battery {
        let eta = b.charger_efficiency;
        let cases = [Case::Propel, Case::Brake, Case::Idle];
        let int = cases.map(|c| ledger.get(Row::BatteryInternal, c));
        let grid: [f64; 3] = match v.model.charger {
            Form::Thesis => int.map(|e| if e >= 0.0 { e / eta } else { e * eta }),
            Form::Default => {
                // A route that charged the battery on the net returns it
                // through the charger (E_net·η), as the thesis form does.
                let net: f64 = int.iter().sum();
                let loss = if net >= 0.0 { net / eta - net } else { net * eta - net };
                let side: f64 = int.iter().filter(|e| (**e > 0.0) == (net >= 0.0)).sum();
                int.map(|e| if (e > 0.0) == (net >= 0.0) && side != 0.0 { e + loss * e / side } else { e })
            }
        };
        for (i, c) in cases.into_iter().enumerate() {
            ledger.add(Row::GridElectric, c, grid[i]);
            ledger.add(Row::ChargingLoss, c, grid[i] - int[i]);
        }
    }
    let position = v.control.as_ref().map(|c| c.motor_position);
    let rows = balance::rows(v.kind, position);
    let checks = balance::checks(v.kind, position);
    let l = &ledger;
    let fuel_j = l.net(Row::Fuel);
    let e_int_j = r.state.e_int_j;
    // The route's grid energy is Eq 3-53 on the battery's net energy, as
    // Chapter 5 reports it (negative if the route charged the battery). In
    // the thesis form the ledger's grid row sums Table A-1's per-case
    // charger instead, which the thesis' own net row does (10919 kJ in A-1
    // against 10430 kJ on the net); the default form's ledger is the net.
    let grid_j = v.battery.as_ref().map_or(0.0, |b| match v.model.charger {
        Form::Thesis => e_int_j / b.charger_efficiency,
        Form::Default => l.net(Row::GridElectric),
    });
    let soc_corr_j = fuel_j + v.k_soc * e_int_j;
    let distance_m = route.total_distance_m();
    let fuel = v.fuel();
    let fp = fuel.map(|f| f.properties());
    // (fuel-side energy, grid-side energy) the route is charged with, J.
    let (fuel_side_j, grid_side_j) = match v.kind {
        PowertrainKind::Conventional => (fuel_j, 0.0),
        PowertrainKind::Bev => (0.0, grid_j),
        // The thesis ranks a PHEV on SOC-corrected fuel (3.5.2, Chapter 5).
        // The default form charges a route that depleted the battery with
        // its fuel and the grid energy that restores it (what the driver
        // pays for), and corrects only a battery the route charged.
        PowertrainKind::Phev if e_int_j >= 0.0 && v.model.form == Form::Default => (fuel_j, grid_j),
        PowertrainKind::Phev => (soc_corr_j, 0.0),
    };
    let energy_j = fuel_side_j + grid_side_j;
    let ghg_g = fp.map_or(0.0, |p| p.ghg_wtw_g_per_kwh * fuel_side_j / J_PER_KWH) + ELECTRICITY_GHG_WTW_G_PER_KWH * grid_side_j / J_PER_KWH;
    let peu_kwh = fp.map_or(0.0, |p| p.peu_wtw_kwh_per_kwh * fuel_side_j / J_PER_KWH) + ELECTRICITY_PEU_WTW_KWH_PER_KWH * grid_side_j / J_PER_KWH;
    let miles = distance_m / M_PER_MILE;
    let fuel_gal = fp.map_or(0.0, |p| fuel_j / J_PER_KWH / p.energy_kwh_per_gal);
    let mpg = (fuel_gal > 0.0 && miles > 0.0).then(|| miles / fuel_gal);
    let mpgge = (energy_j > 0.0 && miles > 0.0).then(|| miles / (energy_j / J_PER_KWH / KWH_PER_GGE));
    let total = r.time_s.max(1e-12);
    let share = |name: String, t: f64| TimeShare { name, time_s: t, pct: 100.0 * t / total };
    let time_in_gear = match &v.transmission {
        Some(t) => (0..t.gear_ratios.len()).map(|g| share(format!("{}", g + 1), r.gear_time_s[g])).collect(),
        None => Vec::new(),
    };
    let time_in_mode = if v.kind == PowertrainKind::Phev {
        Mode::ALL.iter().map(|m| share(m.name().to_string(), r.mode_time_s[*m as usize])).collect()
    } else {
        Vec::new()
    };
    let fuel_share_pct = (fuel_j > 0.0).then(|| {
        let p = |k: usize| 100.0 * r.fuel_by_drive_j[k] / fuel_j;
        FuelShare { acceleration: p(0), cruise: p(1), deceleration: p(2), idle: p(3) }
    });
    let input_j = match v.kind {
        PowertrainKind::Conventional => fuel_j,
        PowertrainKind::Bev => l.net(Row::GridElectric),
        PowertrainKind::Phev => fuel_j + l.net(Row::GridElectric),
    };
    let summary = Summary {
        vehicle: v.id.clone(),
        route: route.name.clone(),
        powertrain: v.kind,
        time_s: r.time_s,
        distance_m,
        idle_time_s: r.idle_s,
        fuel_kj: fuel_j / 1000.0,
        fuel_l: fuel_gal * L_PER_GAL,
        fuel_gal,
        grid_kj: grid_j / 1000.0,
        soc_initial_pct: r.state.soc_initial_pct,
        soc_final_pct: r.state.soc_pct,
        battery_internal_net_kj: e_int_j / 1000.0,
        soc_corrected_fuel_kj: soc_corr_j / 1000.0,
        k_soc: v.k_soc,
        charge_balanced,
        unbalanced: (charge_balanced == Some(false)).then(|| if e_int_j >= 0.0 { Unbalanced::GridRecharge } else { Unbalanced::SocCorrection }),
        energy_kj: energy_j / 1000.0,
        ghg_g,
        peu_kwh,
        mpg,
        mpgge,
        wh_per_km: if distance_m > 0.0 { energy_j / J_PER_WH / (distance_m / 1000.0) } else { 0.0 },
        wh_per_mi: if miles > 0.0 { energy_j / J_PER_WH / miles } else { 0.0 },
        l_per_100km: (fuel_gal > 0.0 && distance_m > 0.0).then(|| fuel_gal * L_PER_GAL / (distance_m / 100_000.0)),
        engine_starts: r.state.starts,
        gear_shifts: r.state.shifts,
        engine_on_time_s: r.engine_on_s,
        mean_engine_speed_moving_rpm: (r.engine_moving_s > 0.0).then(|| rpm(r.engine_speed_time / r.engine_moving_s)),
        time_in_gear,
        time_in_mode,
        fuel_share_pct,
        vehicle_efficiency_pct: if input_j > 0.0 { 100.0 * l.get(Row::Tractive, Case::Propel) / input_j } else { 0.0 },
        not_drivable: r.warnings.not_drivable(r.steps, v.kind != PowertrainKind::Bev),
    };
    SimResult {
        summary,
        balance: l.table(&rows),
        closure: l.closures(&checks),
        warnings: r.warnings.list,
        trace: r.trace,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ledger adds the powers of the rows a powertrain's balance reports.
    #[test]
    fn the_powers_added_are_the_rows_reported() {
        for (kind, mask) in [(PowertrainKind::Bev, BEV_POWERS), (PowertrainKind::Conventional, CONVENTIONAL_POWERS)] {
            let reported = balance::rows(kind, None);
            for (k, row) in POWER_ROWS.iter().enumerate() {
                assert_eq!(mask[k], reported.contains(row), "{kind:?} {row:?}");
            }
        }
    }
}

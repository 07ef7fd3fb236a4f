//! What the powertrain computes at each node and carries between nodes:
//! the power at every component (`Flows`), the state (`State`), the PHEV's
//! mode, and the warnings a route raises. `sim` drives the nodes,
//! `powertrain` fills these in.

use serde::{Deserialize, Serialize};

/// Power at every component during one step, W (sign: in the direction of
/// propulsion; regeneration is negative). `start_j` is an energy, J.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Flows {
    pub road_load: f64,
    pub grade: f64,
    pub inertia: f64,
    pub tractive: f64,
    pub friction: f64,
    pub dl_out: f64,
    pub dl_loss: f64,
    pub dl_in: f64,
    pub trans_out: f64,
    pub trans_loss: f64,
    pub trans_in: f64,
    pub engine_shaft: f64,
    pub motor_mech: f64,
    pub motor_loss: f64,
    pub motor_elec: f64,
    pub accessory: f64,
    pub batt_term: f64,
    pub batt_loss: f64,
    pub batt_int: f64,
    pub eng_idle: f64,
    pub eng_decel: f64,
    pub eng_out: f64,
    pub eng_loss: f64,
    pub fuel: f64,
    pub start_j: f64,
}

/// The number of powers in [`Flows::powers`].
pub const N_POWERS: usize = 24;

impl Flows {
    /// Every power of the step (all but `start_j`), in field order: the
    /// ledger adds them × dt as one array (`sim`), which the compiler turns
    /// into vector arithmetic.
    #[inline(always)]
    pub fn powers(&self) -> [f64; N_POWERS] {
        [
            self.road_load, self.grade, self.inertia, self.tractive, self.friction, self.dl_out, self.dl_loss, self.dl_in,
            self.trans_out, self.trans_loss, self.trans_in, self.engine_shaft, self.motor_mech, self.motor_loss, self.motor_elec,
            self.accessory, self.batt_term, self.batt_loss, self.batt_int, self.eng_idle, self.eng_decel, self.eng_out,
            self.eng_loss, self.fuel,
        ]
    }
}

/// State carried from step to step.
#[derive(Debug, Clone)]
pub struct State {
    pub soc_initial_pct: f64,
    pub soc_pct: f64,
    /// Battery internal energy drawn since the start, J (Eq 3-50).
    pub e_int_j: f64,
    /// Gear index (0 = first).
    pub gear: usize,
    pub(crate) gear_known: bool,
    /// Throttle % of the two previous nodes (3.3.6.2).
    pub throttle_prev: [f64; 2],
    pub mode: Mode,
    pub mode_timer_s: f64,
    pub engine_on: bool,
    pub engine_rad_s: f64,
    pub engine_torque_nm: f64,
    pub motor_torque_nm: f64,
    pub starts: u32,
    pub shifts: u32,
}

impl State {
    /// The state a route starts from (public for eco-routing, which runs
    /// pieces of a route from the state a path arrives with).
    pub fn new(soc_initial_pct: f64) -> State {
        State {
            soc_initial_pct,
            soc_pct: soc_initial_pct,
            e_int_j: 0.0,
            gear: 0,
            gear_known: false,
            throttle_prev: [0.0; 2],
            mode: Mode::Cd,
            // 5.3: "the PHEV always starts in CD mode and then holds for at
            // least eight seconds due to the mode time delay" (t_delay).
            mode_timer_s: 0.0,
            engine_on: false,
            engine_rad_s: 0.0,
            engine_torque_nm: 0.0,
            motor_torque_nm: 0.0,
            starts: 0,
            shifts: 0,
        }
    }
    /// Mean throttle of the two previous nodes, used to pick the gear.
    #[inline]
    pub fn throttle_avg(&self) -> f64 {
        0.5 * (self.throttle_prev[0] + self.throttle_prev[1])
    }
    #[inline]
    pub fn push_throttle(&mut self, pct: f64) {
        self.throttle_prev = [pct.clamp(0.0, 100.0), self.throttle_prev[0]];
    }
    #[inline]
    pub fn set_gear(&mut self, g: usize) {
        if self.gear_known && g != self.gear {
            self.shifts += 1;
        }
        self.gear = g;
        self.gear_known = true;
    }
}

/// What a warning is about: a demand beyond a component's capability. The
/// backward model still meets the route (the energy balance stays closed);
/// the warning says where the real vehicle could not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    EngineTorque,
    EngineSpeed,
    MotorTorque,
    MotorSpeed,
    BatteryPower,
    SocEmpty,
    SocFull,
}

impl WarningKind {
    /// In plain words, with the unit of the warning's `worst` value.
    fn describe(self) -> &'static str {
        match self {
            WarningKind::EngineTorque => "the engine cannot give the torque the route asks for (N·m asked)",
            WarningKind::EngineSpeed => "the engine would have to turn faster than it can (rpm)",
            WarningKind::MotorTorque => "the motor cannot give the torque the route asks for at that speed (N·m asked)",
            WarningKind::MotorSpeed => "the motor would have to turn faster than it can (rpm)",
            WarningKind::BatteryPower => "the battery cannot deliver the power the route asks for (kW asked)",
            WarningKind::SocEmpty => "the battery would run below empty: the route needs more than its charge (state of charge, %)",
            WarningKind::SocFull => "the battery would charge beyond full (state of charge, %)",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    pub kind: WarningKind,
    pub message: String,
    /// Where it first happened.
    pub first_distance_m: f64,
    pub first_time_s: f64,
    /// How many steps it affected.
    pub steps: u32,
    /// The most extreme value seen, in the unit of `message`.
    pub worst: f64,
}

#[derive(Debug, Default, Clone)]
pub struct Warnings {
    pub(crate) list: Vec<Warning>,
}

impl Warnings {
    #[cold]
    /// Counts one step of `kind` ending at `distance_m`, `time_s`; keeps the
    /// first place and the most extreme value.
    pub fn note(&mut self, kind: WarningKind, distance_m: f64, time_s: f64, value: f64) {
        let more_extreme = |a: f64, b: f64| if kind == WarningKind::SocEmpty { a < b } else { a > b };
        if let Some(w) = self.list.iter_mut().find(|w| w.kind == kind) {
            w.steps += 1;
            if more_extreme(value, w.worst) {
                w.worst = value;
            }
            return;
        }
        self.list.push(Warning {
            kind,
            message: kind.describe().to_string(),
            first_distance_m: distance_m,
            first_time_s: time_s,
            steps: 1,
            worst: value,
        });
    }
}


/// Why the model cannot drive a route with a vehicle: the backward model
/// still meets the route (the warnings say where the real car could not),
/// but such a route is not a choice the driver has, so the ranking places it
/// after the drivable ones without a rank (`rank::rank`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NotDrivableWhy {
    /// The battery leaves its usable window: it would run below empty.
    BatteryEmpty,
    /// The route asks for more power or torque than the powertrain has, for
    /// longer than a moment (`NOT_DRIVABLE_SHARE` of its steps).
    Power,
}

/// A route the model cannot drive with this vehicle, and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NotDrivable {
    pub why: NotDrivableWhy,
    /// Where it first happened, m from the start.
    pub at_m: f64,
    /// In plain words (metric; the page writes its own in its units).
    pub reason: String,
}

/// The share of a route's steps beyond the powertrain's power or torque
/// from which the route counts as not drivable. A moment beyond (a few
/// seconds of a hard acceleration, where the real car accelerates a little
/// slower and still drives the route) is a warning only. Decision: 5 %.
pub const NOT_DRIVABLE_SHARE: f64 = 0.05;

impl Warnings {
    /// Whether a route of `steps` steps with these warnings is drivable by a
    /// `has_engine` vehicle; the reason if not. The battery running below
    /// empty always makes it not drivable; a demand beyond the motor, the
    /// battery or the engine only beyond `NOT_DRIVABLE_SHARE` of the steps.
    pub fn not_drivable(&self, steps: usize, has_engine: bool) -> Option<NotDrivable> {
        if let Some(w) = self.list.iter().find(|w| w.kind == WarningKind::SocEmpty) {
            let km = w.first_distance_m / 1000.0;
            let reason = if has_engine {
                format!("The battery runs empty {km:.1} km in: the model's hybrid control cannot keep this car's battery charged on this route")
            } else {
                format!("The battery runs empty {km:.1} km in: this car cannot drive this route on one charge")
            };
            return Some(NotDrivable { why: NotDrivableWhy::BatteryEmpty, at_m: w.first_distance_m, reason });
        }
        let power = [WarningKind::MotorTorque, WarningKind::BatteryPower, WarningKind::EngineTorque];
        let limit = (NOT_DRIVABLE_SHARE * steps as f64).max(1.0);
        let w = self.list.iter().filter(|w| power.contains(&w.kind) && f64::from(w.steps) > limit).min_by(|a, b| a.first_distance_m.total_cmp(&b.first_distance_m))?;
        let what = if w.kind == WarningKind::EngineTorque { "more power than the engine can give" } else { "more power than the motor and battery can give" };
        let share = 100.0 * f64::from(w.steps) / steps.max(1) as f64;
        Some(NotDrivable {
            why: NotDrivableWhy::Power,
            at_m: w.first_distance_m,
            reason: format!("Needs {what} for {share:.0} % of the route, from {:.1} km in", w.first_distance_m / 1000.0),
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Charge depleting: motor only.
    Cd = 0,
    EngineLoading = 1,
    EngineEfficiency = 2,
}

impl Mode {
    pub const ALL: [Mode; 3] = [Mode::Cd, Mode::EngineLoading, Mode::EngineEfficiency];
    pub fn name(self) -> &'static str {
        match self {
            Mode::Cd => "cd",
            Mode::EngineLoading => "engine_loading",
            Mode::EngineEfficiency => "engine_efficiency",
        }
    }
}

//! The per-component energy balance (3.3.1, Eq 3-20; Appendix A): every row
//! is accumulated separately for the propel, brake and idle cases (3.2.2), and
//! each component's energy in = out + loss must close in every column.

use serde::Serialize;

use crate::vehicle::{MotorPosition, PowertrainKind};

/// Tractive case of a step (3.2.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Case {
    Propel = 0,
    Brake = 1,
    Idle = 2,
}

macro_rules! rows {
    ($($v:ident => $n:literal),* $(,)?) => {
        /// A row of the Appendix A energy balance.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Row { $($v),* }
        impl Row {
            pub const ALL: &'static [Row] = &[$(Row::$v),*];
            pub fn name(self) -> &'static str { match self { $(Row::$v => $n),* } }
        }
    };
}

rows! {
    RoadLoad => "road_load",
    Grade => "grade",
    Inertia => "inertia",
    Tractive => "tractive",
    FrictionBrakeLoss => "friction_brake_loss",
    DrivelineOut => "driveline_out",
    DrivelineLoss => "driveline_loss",
    DrivelineIn => "driveline_in",
    TransmissionOut => "transmission_out",
    TransmissionLoss => "transmission_loss",
    TransmissionIn => "transmission_in",
    EngineShaft => "engine_shaft",
    MotorMech => "motor_mech",
    MotorLoss => "motor_loss",
    MotorElectric => "motor_electric",
    AccessoryLoad => "accessory_load",
    BatteryTerminal => "battery_terminal",
    BatteryLoss => "battery_loss",
    BatteryInternal => "battery_internal",
    ChargingLoss => "charging_loss",
    GridElectric => "grid_electric",
    EngineIdleLoss => "engine_idle_loss",
    EngineDecelLoss => "engine_decel_loss",
    EngineOut => "engine_out",
    EngineLoss => "engine_loss",
    EngineStartLoss => "engine_start_loss",
    Fuel => "fuel",
}

pub const N_ROWS: usize = Row::ALL.len();

/// Energy per row and case, J.
#[derive(Debug, Clone, PartialEq)]
pub struct Ledger {
    pub j: [[f64; 3]; N_ROWS],
}

impl Default for Ledger {
    fn default() -> Self {
        Ledger { j: [[0.0; 3]; N_ROWS] }
    }
}

impl Ledger {
    #[inline]
    pub fn add(&mut self, row: Row, case: Case, joules: f64) {
        self.j[row as usize][case as usize] += joules;
    }
    pub fn get(&self, row: Row, case: Case) -> f64 {
        self.j[row as usize][case as usize]
    }
    pub fn net(&self, row: Row) -> f64 {
        let r = &self.j[row as usize];
        r[0] + r[1] + r[2]
    }
}

/// One component's balance: `input` = Σ `outputs` + Σ `losses`.
#[derive(Debug, Clone, Copy)]
pub struct Check {
    pub component: &'static str,
    pub input: Row,
    pub outputs: &'static [Row],
    pub losses: &'static [Row],
}

use Row::*;

const GLIDER: Check = Check { component: "glider", input: Tractive, outputs: &[RoadLoad, Grade, Inertia], losses: &[] };
const BRAKES: Check = Check { component: "brakes", input: DrivelineOut, outputs: &[Tractive], losses: &[FrictionBrakeLoss] };
const DRIVELINE: Check = Check { component: "driveline", input: DrivelineIn, outputs: &[DrivelineOut], losses: &[DrivelineLoss] };
const TRANSMISSION: Check = Check { component: "transmission", input: TransmissionIn, outputs: &[TransmissionOut], losses: &[TransmissionLoss] };
const MOTOR: Check = Check { component: "motor", input: MotorElectric, outputs: &[MotorMech], losses: &[MotorLoss] };
const HV_BUS: Check = Check { component: "hv_bus", input: BatteryTerminal, outputs: &[MotorElectric, AccessoryLoad], losses: &[] };
const BATTERY: Check = Check { component: "battery", input: BatteryInternal, outputs: &[BatteryTerminal], losses: &[BatteryLoss] };
const CHARGER: Check = Check { component: "charger", input: GridElectric, outputs: &[BatteryInternal], losses: &[ChargingLoss] };
const ENGINE_FUEL: Check = Check { component: "engine", input: Fuel, outputs: &[EngineOut], losses: &[EngineLoss, EngineStartLoss] };

/// The component checks that apply to a powertrain.
pub fn checks(kind: PowertrainKind, position: Option<MotorPosition>) -> Vec<Check> {
    match kind {
        PowertrainKind::Bev => vec![
            GLIDER, BRAKES, DRIVELINE,
            Check { component: "single_reduction", input: MotorMech, outputs: &[DrivelineIn], losses: &[] },
            MOTOR, HV_BUS, BATTERY, CHARGER,
        ],
        PowertrainKind::Conventional => vec![
            GLIDER, BRAKES, DRIVELINE,
            Check { component: "drive_shaft", input: TransmissionOut, outputs: &[DrivelineIn], losses: &[] },
            TRANSMISSION,
            Check { component: "engine_output", input: EngineOut, outputs: &[TransmissionIn, AccessoryLoad], losses: &[EngineIdleLoss, EngineDecelLoss] },
            ENGINE_FUEL,
        ],
        PowertrainKind::Phev => match position.unwrap_or(MotorPosition::Post) {
            MotorPosition::Post => vec![
                GLIDER, BRAKES, DRIVELINE,
                Check { component: "torque_node", input: DrivelineIn, outputs: &[TransmissionOut, MotorMech], losses: &[] },
                TRANSMISSION,
                Check { component: "engine_output", input: EngineOut, outputs: &[TransmissionIn], losses: &[EngineIdleLoss, EngineDecelLoss] },
                ENGINE_FUEL, MOTOR, HV_BUS, BATTERY, CHARGER,
            ],
            MotorPosition::Pre => vec![
                GLIDER, BRAKES, DRIVELINE,
                Check { component: "drive_shaft", input: TransmissionOut, outputs: &[DrivelineIn], losses: &[] },
                TRANSMISSION,
                Check { component: "torque_node", input: TransmissionIn, outputs: &[EngineShaft, MotorMech], losses: &[] },
                Check { component: "engine_output", input: EngineOut, outputs: &[EngineShaft], losses: &[EngineIdleLoss, EngineDecelLoss] },
                ENGINE_FUEL, MOTOR, HV_BUS, BATTERY, CHARGER,
            ],
        },
    }
}

/// The rows that apply to a powertrain, in Appendix A order.
pub fn rows(kind: PowertrainKind, position: Option<MotorPosition>) -> Vec<Row> {
    let cs = checks(kind, position);
    Row::ALL
        .iter()
        .copied()
        .filter(|r| cs.iter().any(|c| c.input == *r || c.outputs.contains(r) || c.losses.contains(r)))
        .collect()
}

/// A balance row as reported (kJ), with the JSON names of the CLI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BalanceRow {
    pub row: &'static str,
    pub propel_kj: f64,
    pub brake_kj: f64,
    pub idle_kj: f64,
    pub net_kj: f64,
}

/// Worst relative closure error of a check over the three cases and net.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Closure {
    pub component: &'static str,
    /// |in − out − loss| / max(|in|, |out|, |loss|, 1 J), worst column.
    pub relative_error: f64,
}

impl Ledger {
    pub fn table(&self, rows: &[Row]) -> Vec<BalanceRow> {
        rows.iter()
            .map(|&r| BalanceRow {
                row: r.name(),
                // `+ 0.0` turns -0 into 0 for display.
                propel_kj: self.get(r, Case::Propel) / 1000.0 + 0.0,
                brake_kj: self.get(r, Case::Brake) / 1000.0 + 0.0,
                idle_kj: self.get(r, Case::Idle) / 1000.0 + 0.0,
                net_kj: self.net(r) / 1000.0 + 0.0,
            })
            .collect()
    }

    pub fn closures(&self, checks: &[Check]) -> Vec<Closure> {
        checks
            .iter()
            .map(|c| {
                let mut worst: f64 = 0.0;
                for col in 0..4 {
                    let v = |r: Row| if col < 3 { self.j[r as usize][col] } else { self.net(r) };
                    let i = v(c.input);
                    let o: f64 = c.outputs.iter().map(|&r| v(r)).sum();
                    let l: f64 = c.losses.iter().map(|&r| v(r)).sum();
                    let scale = i.abs().max(o.abs()).max(l.abs()).max(1.0);
                    worst = worst.max((i - o - l).abs() / scale);
                }
                Closure { component: c.component, relative_error: worst }
            })
            .collect()
    }
}

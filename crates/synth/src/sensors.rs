//! The "measured" side: sensor models on the true 10 Hz trace and the CSV the
//! diagnosis reads. Noise level 0 = perfect sensors (no noise, lag, drift or
//! quantisation), 1 = realistic, 2 = twice the noise σ and drift.

use super::drive::{Run, DT_S, STREAM_SENSORS};
use super::rng::{Ou, Rng};
use crate::units::{MPS_PER_KPH, MPS_PER_MPH};

/// Wheel-speed noise σ at level 1, m/s.
const SPEED_SIGMA_MPS: f64 = 0.05;
/// GPS-like elevation drift: σ at level 1, m, correlation time, s.
const ELEV_DRIFT_SIGMA_M: f64 = 1.5;
const ELEV_DRIFT_TAU_S: f64 = 300.0;
/// Pack voltage and current sensors: σ at level 1, first-order lag, quantisation.
const VOLT_SIGMA_V: f64 = 0.2;
const AMP_SIGMA_A: f64 = 0.3;
const BATT_LAG_TAU_S: f64 = 0.2;
const VOLT_Q_V: f64 = 0.01;
const AMP_Q_A: f64 = 0.1;
/// BMS SOC: constant estimation offset σ at level 1 (%), quantised to 0.1 %.
const SOC_OFFSET_SIGMA_PCT: f64 = 0.3;
/// Fuel flow meter: σ (share of reading) of each 1 Hz value at level 1, lag, quantisation.
const FUEL_SIGMA_SHARE: f64 = 0.02;
const FUEL_LAG_TAU_S: f64 = 0.5;
const FUEL_Q_CCPS: f64 = 0.001;
/// Ambient temperature sensor σ at level 1, °C.
const AMBIENT_SIGMA_C: f64 = 0.2;
/// Motor torque from the CAN bus: σ at level 1 and resolution, N·m (the
/// TU Munich logs step in whole N·m).
pub const TORQUE_SIGMA_NM: f64 = 1.0;
pub const TORQUE_Q_NM: f64 = 1.0;
/// Its own random stream, so the other channels do not change with it.
const STREAM_TORQUE: u64 = 3;
/// Engine speed as an OBD logger reads it (PID 0x0C): a snapshot at each
/// logged second, σ at level 1 and resolution, rpm.
pub const ENGINE_RPM_SIGMA: f64 = 5.0;
pub const ENGINE_RPM_Q: f64 = 1.0;
const STREAM_ENGINE_SPEED: u64 = 4;

fn quant(x: f64, q: f64, on: bool) -> f64 {
    if on {
        (x / q).round() * q
    } else {
        x
    }
}

struct Lag {
    y: Option<f64>,
    alpha: f64,
}
impl Lag {
    fn new(tau_s: f64, on: bool) -> Lag {
        Lag { y: None, alpha: if on { 1.0 - (-DT_S / tau_s).exp() } else { 1.0 } }
    }
    fn step(&mut self, x: f64) -> f64 {
        let y = match self.y {
            None => x,
            Some(y) => y + self.alpha * (x - y),
        };
        self.y = Some(y);
        y
    }
}

pub const BEV_HEADER: &str = "time_s,speed_kmh,elevation_m,battery_voltage_v,battery_current_a,soc_pct,ambient_c";
pub const CONV_HEADER: &str = "time_s,speed_mph,elevation_m,fuel_rate_ccps,ambient_c";

/// BEV CSV at 10 Hz and the measured terminal energy Σ V·I·Δt, J.
/// With `torque`, a last column `motor_torque_nm` (the CAN estimate:
/// ±[`TORQUE_SIGMA_NM`] noise, [`TORQUE_Q_NM`] steps; drawn after every
/// other channel's noise, so the other columns are those of a log without it).
pub fn bev_csv(run: &Run, level: f64, seed: u64, torque: bool) -> (String, f64) {
    let on = level > 0.0;
    let mut rng = Rng::new(seed, STREAM_SENSORS);
    let mut drift = Ou::new(&mut rng, ELEV_DRIFT_SIGMA_M * level, ELEV_DRIFT_TAU_S, DT_S);
    let soc_offset = SOC_OFFSET_SIGMA_PCT * level * rng.normal();
    let (mut lag_v, mut lag_i) = (Lag::new(BATT_LAG_TAU_S, on), Lag::new(BATT_LAG_TAU_S, on));
    let mut out = String::with_capacity(run.samples.len() * 48 + 100);
    out.push_str(BEV_HEADER);
    if torque {
        out.push_str(",motor_torque_nm");
    }
    out.push('\n');
    let mut energy = 0.0;
    let mut rng_tq = Rng::new(seed, STREAM_TORQUE);
    for s in &run.samples {
        let speed = if s.v_mps > 0.0 { (s.v_mps + SPEED_SIGMA_MPS * level * rng.normal()).max(0.0) } else { 0.0 };
        let speed_kmh = quant(speed / MPS_PER_KPH, 0.01, on);
        let elev = quant(s.z_m + drift.step(&mut rng), 1.0, on);
        let volt = quant(lag_v.step(s.voltage_v) + VOLT_SIGMA_V * level * rng.normal(), VOLT_Q_V, on);
        let amp = quant(lag_i.step(s.current_a) + AMP_SIGMA_A * level * rng.normal(), AMP_Q_A, on);
        let soc = quant(s.soc * 100.0 + soc_offset, 0.1, on);
        let amb = quant(run.ambient_c + AMBIENT_SIGMA_C * level * rng.normal(), 0.1, on);
        energy += volt * amp * DT_S;
        if on {
            out.push_str(&format!("{:.1},{:.2},{:.0},{:.2},{:.1},{:.1},{:.1}", s.t_s, speed_kmh, elev, volt, amp, soc, amb));
        } else {
            out.push_str(&format!("{:.1},{:.4},{:.3},{:.4},{:.4},{:.4},{:.2}", s.t_s, speed_kmh, elev, volt, amp, soc, amb));
        }
        if torque {
            let tq = quant(s.motor_torque_nm + TORQUE_SIGMA_NM * level * rng_tq.normal(), TORQUE_Q_NM, on);
            out.push_str(&format!(",{tq}"));
        }
        out.push('\n');
    }
    (out, energy)
}

/// Conventional CSV at 1 Hz (like the ANL D3 files: the fuel value at t is the
/// mean flow over (t − 1, t]) and the measured fuel energy Σ_{t ≥ 1} flow·1 s·ρ·LHV, J.
/// With `engine_speed`, a last column `engine_speed_rpm` (the OBD snapshot
/// at each second: ±[`ENGINE_RPM_SIGMA`] noise, [`ENGINE_RPM_Q`] steps;
/// drawn after every other channel's noise, so the other columns are those
/// of a log without it).
pub fn conv_csv(run: &Run, level: f64, seed: u64, density_g_per_cc: f64, lhv_j_per_kg: f64, engine_speed: bool) -> (String, f64) {
    let on = level > 0.0;
    let mut rng = Rng::new(seed, STREAM_SENSORS);
    let mut drift = Ou::new(&mut rng, ELEV_DRIFT_SIGMA_M * level, ELEV_DRIFT_TAU_S, 1.0);
    let mut lag = Lag::new(FUEL_LAG_TAU_S, on);
    let lagged: Vec<f64> = run.samples.iter().map(|s| lag.step(s.fuel_ccps)).collect();
    let per_s = (1.0 / DT_S).round() as usize;
    let mut out = String::with_capacity(run.samples.len() / per_s * 40 + 100);
    out.push_str(CONV_HEADER);
    if engine_speed {
        out.push_str(",engine_speed_rpm");
    }
    out.push('\n');
    let mut rng_rpm = Rng::new(seed, STREAM_ENGINE_SPEED);
    let mut energy = 0.0;
    let rows = (run.samples.len() - 1) / per_s;
    for sec in 0..=rows {
        let s = &run.samples[sec * per_s];
        let flow = if sec == 0 { lagged[0] } else { lagged[(sec - 1) * per_s..sec * per_s].iter().sum::<f64>() / per_s as f64 };
        let flow = quant((flow * (1.0 + FUEL_SIGMA_SHARE * level * rng.normal())).max(0.0), FUEL_Q_CCPS, on);
        let speed = if s.v_mps > 0.0 { (s.v_mps + SPEED_SIGMA_MPS * level * rng.normal()).max(0.0) } else { 0.0 };
        let speed_mph = quant(speed / MPS_PER_MPH, 0.01, on);
        let elev = quant(s.z_m + drift.step(&mut rng), 1.0, on);
        let amb = quant(run.ambient_c + AMBIENT_SIGMA_C * level * rng.normal(), 0.1, on);
        if sec > 0 {
            energy += flow * density_g_per_cc * lhv_j_per_kg / 1000.0;
        }
        if on {
            out.push_str(&format!("{sec},{speed_mph:.2},{elev:.0},{flow:.3},{amb:.1}"));
        } else {
            out.push_str(&format!("{sec},{speed_mph:.4},{elev:.3},{flow:.6},{amb:.2}"));
        }
        if engine_speed {
            let n = quant((s.engine_rpm + ENGINE_RPM_SIGMA * level * rng_rpm.normal()).max(0.0), ENGINE_RPM_Q, on);
            out.push_str(&format!(",{n}"));
        }
        out.push('\n');
    }
    (out, energy)
}

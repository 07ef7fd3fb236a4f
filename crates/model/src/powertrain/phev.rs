//! Parallel PHEV (3.4.4) with a post- or pre-transmission motor and the
//! three-mode strategy of 3.4.4.3 (Fig 3-24):
//! - CD: the battery alone propels the vehicle.
//! - Engine Loading (EL): the engine meets the demand plus T_eng,extra; the
//!   surplus charges the battery through the generator.
//! - Engine Efficiency (EE): the engine runs 100 kPa below its PE limit; the
//!   motor absorbs the surplus or, as a performance mode, adds what is missing.
//!
//! Transitions, with t_delay counted from the last mode change (the thesis'
//! guard against excessive starts and stops; it runs from the start, so a route begins with t_delay in CD, 5.3):
//! - CD → EL: SOC < SOC_min, delay elapsed, T_dem ≥ T_eng,min; or the motor
//!   cannot meet the demand, delay elapsed.
//! - CD → EE: SOC < SOC_min, delay elapsed, T_dem < T_eng,min.
//! - EL → CD and EE → CD: SOC > SOC_max, motor capable, delay elapsed.
//! - EL → EE (no delay): T_dem < T_eng,min, or T_dem above the engine's WOT.
//! - EE → EL (no delay): T_eng,min < T_dem ≤ WOT.
//! T_dem is the engine torque that would meet the demand alone (0 when
//! braking). Decisions where the thesis is silent:
//! - The engine is off whenever the vehicle stands still (idle stop; Table
//!   A-4 shows no engine idle energy for the PHEV); each off → on is a start.
//! - The engine torque is reduced when the generator could not absorb the
//!   surplus (motor torque limit), never below what the transmission loses.
//! - When the engine is off the transmission still tracks the gear the engine
//!   would need (3.4.4.3), from the throttle the demand alone would need.

use super::{electric_side, wheels_to_shaft, Demand};
use crate::balance::Case;
use crate::flows::{Flows, State, Warnings, WarningKind};
use crate::vehicle::{MotorPosition, Vehicle};

pub use crate::flows::Mode;


#[inline(always)]
pub fn step(v: &Vehicle, st: &mut State, d: &Demand, w: &mut Warnings) -> Flows {
    let (Some(e), Some(t), Some(m), Some(b), Some(c)) = (&v.engine, &v.transmission, &v.motor, &v.battery, &v.control) else {
        unreachable!("PHEV components are checked in Vehicle::from_spec")
    };
    let pre = c.motor_position == MotorPosition::Pre;
    // The PHEV keeps the thesis' throttle of the two previous nodes (3.4.4.3:
    // with the engine on it is the engine's actual torque, charging included).
    let thr = st.throttle_avg();
    let g = t.select_gear(st.gear, d.v_mean_mps, |_| thr);
    st.set_gear(g);
    let gr = t.gear_ratios[g];
    let moving = d.case != Case::Idle;
    let w_e = if moving { (gr * d.shaft_rad_s).max(e.idle_speed_rad_s) } else { e.idle_speed_rad_s };
    // Eq 3-79 (post) / 3-80 (pre).
    let w_m = if pre { gr * d.shaft_rad_s } else { d.shaft_rad_s };
    // The transmission's constant torque loss (thesis form; 0 in the default
    // form, whose loss is a share of the power through it, `loss_w`).
    let p_tl_fixed = t.torque_loss_nm * d.shaft_rad_s;
    let limit = m.available_torque_nm(w_m) * w_m;
    let mut f = wheels_to_shaft(v, d, limit, if pre { p_tl_fixed } else { 0.0 });
    let transmitting = f.dl_in != 0.0;
    // Pre: the loss of what the transmission carries between the motor and
    // the driveline. Post: only its fixed part here (the engine's power
    // through it sets the rest, `at_node`).
    let p_tl = if pre { t.loss_w(d.shaft_rad_s, f.dl_in) } else { p_tl_fixed };

    // Demand at the torque node: the drive shaft (post) or the transmission input (pre).
    let p_node = if pre && transmitting { f.dl_in + p_tl } else { f.dl_in };
    if pre && transmitting {
        f.trans_out = f.dl_in;
        f.trans_loss = p_tl;
        f.trans_in = p_node;
    }
    let t_wot = e.wot_torque_nm(w_e);
    let t_dem = if d.case == Case::Propel && p_node > 0.0 {
        if pre { p_node / w_e } else { (p_node + t.loss_w(d.shaft_rad_s, p_node)) / w_e }
    } else {
        0.0
    };
    let motor_capable = m.can_deliver(p_node, w_m);

    // Mode logic (Fig 3-24 as described in 3.4.4.3).
    let delayed = st.mode_timer_s >= c.t_delay_s;
    let soc = st.soc_pct;
    let next = match st.mode {
        Mode::Cd => {
            if soc < b.soc_min_pct && delayed {
                if t_dem < c.t_eng_min_nm { Mode::EngineEfficiency } else { Mode::EngineLoading }
            } else if !motor_capable && delayed {
                Mode::EngineLoading
            } else {
                Mode::Cd
            }
        }
        Mode::EngineLoading => {
            if soc > b.soc_max_pct && motor_capable && delayed {
                Mode::Cd
            } else if t_dem < c.t_eng_min_nm || t_dem > t_wot {
                Mode::EngineEfficiency
            } else {
                Mode::EngineLoading
            }
        }
        Mode::EngineEfficiency => {
            if soc > b.soc_max_pct && motor_capable && delayed {
                Mode::Cd
            } else if t_dem > c.t_eng_min_nm && t_dem <= t_wot {
                Mode::EngineLoading
            } else {
                Mode::EngineEfficiency
            }
        }
    };
    if next != st.mode {
        st.mode = next;
        st.mode_timer_s = 0.0;
    }
    st.mode_timer_s += d.dt_s;

    let engine_on = moving && st.mode != Mode::Cd;
    if engine_on && !st.engine_on {
        st.starts += 1;
        f.start_j = e.start_energy_j;
    }
    st.engine_on = engine_on;

    let throttle;
    if engine_on {
        // Engine power that reaches the torque node for an engine torque.
        let at_node = |t_e: f64| if pre { t_e * w_e } else { t.output_w(d.shaft_rad_s, t_e * w_e) };
        let t_floor = if pre { 0.0 } else { p_tl / w_e };
        let mut t_e = match st.mode {
            Mode::EngineLoading => t_dem + c.t_eng_extra_nm,
            _ => e.efficiency_torque_nm(w_e),
        }
        .min(t_wot)
        .max(t_floor);
        // The generator must be able to take the surplus.
        if p_node - at_node(t_e) < -limit {
            let p_at_node = p_node + limit;
            t_e = (if pre { p_at_node / w_e } else { (p_at_node + t.loss_w(d.shaft_rad_s, p_at_node)) / w_e }).max(t_floor);
        }
        let p_shaft = t_e * w_e;
        if pre {
            f.engine_shaft = p_shaft;
        } else {
            f.trans_in = p_shaft;
            f.trans_out = at_node(t_e);
            f.trans_loss = p_shaft - f.trans_out;
        }
        f.motor_mech = p_node - at_node(t_e);
        // 3.3.7.4's 1 kW draw while braking (thesis form); the default
        // form's engine has no extra draw in overrun (`model::Form`).
        if d.case == Case::Brake && v.model.overrun == crate::model::Form::Thesis {
            f.eng_decel = e.decel_power_w;
        }
        f.eng_out = p_shaft + f.eng_decel;
        f.fuel = e.fuel_w(f.eng_out, w_e);
        f.eng_loss = f.fuel - f.eng_out;
        if w_e > e.max_speed_rad_s * (1.0 + 1e-9) {
            w.note(WarningKind::EngineSpeed, d.distance_m, d.time_s, crate::units::rpm(w_e));
        }
        st.engine_torque_nm = t_e;
        throttle = if pre {
            // Eq 3-58.
            100.0 * (p_node / w_e) / (t_wot + m.max_torque_nm)
        } else {
            // Actual engine torque once it runs (3.4.4.3).
            100.0 * t_e / t_wot
        };
    } else {
        f.motor_mech = p_node;
        st.engine_torque_nm = 0.0;
        throttle = if pre { 100.0 * (p_node / w_e).max(0.0) / (t_wot + m.max_torque_nm) } else { 100.0 * t_dem / t_wot };
    }
    st.engine_rad_s = if engine_on { w_e } else { 0.0 };
    st.push_throttle(throttle);
    electric_side(v, st, &mut f, w_m, d, w);
    f
}

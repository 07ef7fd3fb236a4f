//! Powertrain assemblies (3.4): each turns the tractive demand of one step
//! into the power at every component. `sim` owns the loop; these own one step.

pub mod bev;
pub mod conventional;
pub mod phev;

use crate::balance::Case;
use crate::glider::Forces;
use crate::flows::{Flows, State, Warnings, WarningKind};
use crate::vehicle::Vehicle;

/// What the route asks of the vehicle in one step.
#[derive(Debug, Clone, Copy)]
pub struct Demand {
    pub case: Case,
    pub dt_s: f64,
    /// Mean speed of the segment (Eq 3-8), m/s; 0 when idle.
    pub v_mean_mps: f64,
    pub forces: Forces,
    /// P_tr = F_tr·v̄ (Eq 3-8), W.
    pub tractive_w: f64,
    /// Drive-shaft speed (Eq 3-24), rad/s.
    pub shaft_rad_s: f64,
    /// Where the step ends, for warnings.
    pub distance_m: f64,
    pub time_s: f64,
    /// The engine speed a measured trip logged over this step, rad/s
    /// (`sim::EngineSpeedLog`); None in the thesis' model, where the shift
    /// schedule sets it.
    pub engine_rad_s: Option<f64>,
}

/// Wheels to drive shaft (3.2, 3.3.2, 3.4.2): glider rows, regenerative
/// braking with friction brakes taking the rest, and the driveline's constant
/// torque loss while it transmits torque (Eq 3-21..3-28).
///
/// `absorb_limit_w` caps the regen power the motor can take at the torque
/// node; `extra_loss_w` is any further loss regen must overcome on its way
/// (the transmission of a pre-transmission motor). Regen is only used when it
/// returns more than those losses; otherwise it all goes to the brakes.
#[inline]
pub fn wheels_to_shaft(v: &Vehicle, d: &Demand, absorb_limit_w: f64, extra_loss_w: f64) -> Flows {
    let vm = d.v_mean_mps;
    let mut f = Flows {
        road_load: d.forces.road_load_n() * vm,
        grade: d.forces.grade_n * vm,
        inertia: d.forces.inertia_n * vm,
        tractive: d.tractive_w,
        ..Flows::default()
    };
    let dl = &v.driveline;
    match d.case {
        Case::Idle => {}
        Case::Propel => {
            f.dl_out = d.tractive_w;
            if d.tractive_w > 0.0 {
                f.dl_loss = dl.loss_w(d.shaft_rad_s, d.tractive_w);
            }
        }
        Case::Brake => {
            let mut captured = match &v.regen {
                Some(r) => r.captured_w(d.tractive_w, vm, dl.wheel_radius_m),
                None => 0.0,
            };
            // What reaches the motor of a capture c < 0 is −c·(1 − k) − T_loss·ω
            // − extra; it must not exceed what the motor can absorb.
            let fixed_w = dl.torque_loss_nm * d.shaft_rad_s + extra_loss_w;
            let keep = 1.0 - dl.mesh_loss_fraction;
            captured = captured.max(-(absorb_limit_w + fixed_w) / keep);
            if -captured * keep <= fixed_w {
                captured = 0.0;
            }
            f.dl_out = captured;
            f.friction = captured - d.tractive_w;
            if captured < 0.0 {
                f.dl_loss = dl.loss_w(d.shaft_rad_s, captured);
            }
        }
    }
    f.dl_in = f.dl_out + f.dl_loss;
    f
}

/// Motor, accessories and battery for a mechanical motor power at a motor
/// speed (3.3.4, 3.3.3, 3.3.5); updates SOC. Shared by BEV and PHEV.
#[inline(always)]
pub fn electric_side(v: &Vehicle, st: &mut State, f: &mut Flows, motor_rad_s: f64, d: &Demand, w: &mut Warnings) {
    let (Some(m), Some(b)) = (&v.motor, &v.battery) else { return };
    let torque = if motor_rad_s > 1e-9 { f.motor_mech / motor_rad_s } else { 0.0 };
    if f.motor_mech != 0.0 && !m.can_deliver(f.motor_mech, motor_rad_s) {
        if motor_rad_s > m.max_speed_rad_s {
            w.note(WarningKind::MotorSpeed, d.distance_m, d.time_s, crate::units::rpm(motor_rad_s));
        } else {
            w.note(WarningKind::MotorTorque, d.distance_m, d.time_s, torque.abs());
        }
    }
    st.motor_torque_nm = torque;
    f.motor_loss = m.loss_w(torque, motor_rad_s);
    f.motor_elec = f.motor_mech + f.motor_loss;
    f.accessory = v.accessory_w + v.extra_accessory_w;
    f.batt_term = f.motor_elec + f.accessory;
    let flow = b.flow(f.batt_term);
    if flow.over_limit {
        w.note(WarningKind::BatteryPower, d.distance_m, d.time_s, f.batt_term / 1000.0);
    }
    f.batt_loss = flow.loss_w;
    f.batt_int = flow.internal_w;
    st.e_int_j += f.batt_int * d.dt_s;
    st.soc_pct = st.soc_initial_pct + b.soc_delta_pct(st.e_int_j);
    if st.soc_pct < 0.0 {
        w.note(WarningKind::SocEmpty, d.distance_m, d.time_s, st.soc_pct);
    } else if st.soc_pct > 100.0 {
        w.note(WarningKind::SocFull, d.distance_m, d.time_s, st.soc_pct);
    }
}

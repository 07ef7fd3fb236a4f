//! Conventional vehicle (3.4.1): engine → transmission → driveline; the
//! engine is always on, supplies the accessories (no alternator model,
//! 3.3.3), draws 1 kW extra while braking and 0.8 kW at 600 rpm while idling
//! (3.3.7.4); all brake power goes to the friction brakes.
//!
//! Below the speed at which the engine would turn slower than idle in the
//! selected gear, the engine is held at idle speed: the thesis has no clutch
//! or torque converter (4.8.5), and this stands in for their slip.

use super::{wheels_to_shaft, Demand};
use crate::balance::Case;
use crate::model::{Form, OVERRUN_CUTOFF_MIN_SPEED_MPS};
use crate::flows::{Flows, State, Warnings, WarningKind};
use crate::vehicle::Vehicle;

#[inline(always)]
pub fn step(v: &Vehicle, st: &mut State, d: &Demand, w: &mut Warnings) -> Flows {
    let e = v.engine.as_ref().expect("conventional has an engine");
    let t = v.transmission.as_ref().expect("conventional has a transmission");
    let mut f = wheels_to_shaft(v, d, 0.0, 0.0);
    // The transmission's input power does not depend on the gear (Eq 3-55:
    // the loss is a torque at the output shaft), so it is known before the
    // gear is chosen.
    if f.dl_in > 0.0 {
        f.trans_out = f.dl_in;
        f.trans_loss = t.loss_w(d.shaft_rad_s, f.dl_in);
        f.trans_in = f.trans_out + f.trans_loss;
    }
    let idle = d.case == Case::Idle;
    let speed_in = |g: usize| if idle { e.idle_speed_rad_s } else { (t.gear_ratios[g] * d.shaft_rad_s).max(e.idle_speed_rad_s) };
    // Eq 3-57 in the gear being considered.
    let throttle_in = |g: usize| {
        let w = speed_in(g);
        (100.0 * f.trans_in / w / e.wot_torque_nm(w)).clamp(0.0, 100.0)
    };
    let logged = d.engine_rad_s.filter(|w| !idle && w.is_finite());
    let g = if logged.is_none() { t.select_gear(st.gear, d.v_mean_mps, throttle_in) } else { st.gear };
    // The diagnosis' added load: on the engine, except while braking, when
    // the braking power drives it (as far as it reaches) back through the
    // driveline and gearbox to the engine in overrun, and the friction
    // brakes take that much less (no loss is charged on that way back).
    //
    // Default form (`overrun`): the engine cuts its fuel while braking above
    // `OVERRUN_CUTOFF_MIN_SPEED_MPS`, and
    // the braking power carries the thesis' accessory load as well; fuel
    // flows only for what it cannot carry.
    let extra = v.extra_accessory_w;
    let cut_off = d.case == Case::Brake && v.model.overrun == Form::Default && d.v_mean_mps >= OVERRUN_CUTOFF_MIN_SPEED_MPS;
    let carried = if cut_off { v.accessory_w + extra } else { extra };
    if d.case == Case::Brake {
        let back = carried.clamp(0.0, f.friction.max(0.0));
        f.friction -= back;
        f.dl_out -= back;
        f.dl_in -= back;
        f.trans_out -= back;
        f.trans_in -= back;
    }
    let p_out = f.trans_in + v.accessory_w + extra;
    let w_e = match logged {
        // A logged engine speed (the diagnosis of a measured trip): the
        // engine runs where the car's own gearbox, converter and shift
        // timing put it, not at the schedule's gear; the gear reported is
        // the one whose ratio is nearest (a slipping converter lies between).
        Some(w) => {
            let w = w.max(e.idle_speed_rad_s);
            let near = (0..t.gear_ratios.len()).min_by(|&a, &b| (t.gear_ratios[a] * d.shaft_rad_s - w).abs().total_cmp(&(t.gear_ratios[b] * d.shaft_rad_s - w).abs())).unwrap_or(0);
            st.set_gear(near);
            w
        }
        None => {
            let g = t.kickdown(
                g,
                |g| f.trans_in > 0.0 && p_out / speed_in(g) > e.wot_torque_nm(speed_in(g)) * (1.0 + 1e-9),
                |g| t.gear_ratios[g] * d.shaft_rad_s <= e.max_speed_rad_s,
            );
            st.set_gear(g);
            speed_in(g)
        }
    };
    match d.case {
        Case::Idle => f.eng_idle = e.idle_power_w,
        Case::Brake if !cut_off => f.eng_decel = e.decel_power_w,
        Case::Brake | Case::Propel => {}
    }
    f.accessory = v.accessory_w + extra;
    f.eng_out = f.trans_in + f.accessory + f.eng_idle + f.eng_decel;
    f.fuel = if cut_off && f.eng_out <= 1e-9 { 0.0 } else { e.fuel_w(f.eng_out, w_e) };
    f.eng_loss = f.fuel - f.eng_out;
    let t_wot = e.wot_torque_nm(w_e);
    let t_out = f.eng_out / w_e;
    if t_out > t_wot * (1.0 + 1e-9) {
        w.note(WarningKind::EngineTorque, d.distance_m, d.time_s, t_out);
    }
    if w_e > e.max_speed_rad_s * (1.0 + 1e-9) {
        w.note(WarningKind::EngineSpeed, d.distance_m, d.time_s, crate::units::rpm(w_e));
    }
    st.engine_on = true;
    st.engine_rad_s = w_e;
    st.engine_torque_nm = t_out;
    f
}

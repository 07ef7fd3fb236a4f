//! BEV (3.4.3): battery → HV bus → motor → single reduction (the final
//! drive) → driveline; regenerative braking back the same way.

use super::{electric_side, wheels_to_shaft, Demand};
use crate::flows::{Flows, State, Warnings};
use crate::vehicle::Vehicle;

#[inline(always)]
pub fn step(v: &Vehicle, st: &mut State, d: &Demand, w: &mut Warnings) -> Flows {
    let m = v.motor.as_ref().expect("BEV has a motor (checked in Vehicle::from_spec)");
    let w_m = d.shaft_rad_s;
    let limit = m.available_torque_nm(w_m) * w_m;
    let mut f = wheels_to_shaft(v, d, limit, 0.0);
    f.motor_mech = f.dl_in;
    electric_side(v, st, &mut f, w_m, d, w);
    f
}

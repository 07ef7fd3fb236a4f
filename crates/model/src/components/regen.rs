//! Regenerative braking (3.4.2): a fixed fraction of the brake power at the
//! wheels (FWD 0.8, RWD 0.6), none below 5 mph, at most 70 kW and 2000 N·m at
//! the wheels; the rest goes to the friction brakes. In the default form the
//! fraction is 1: the driven axle takes all the braking the motor and
//! battery can absorb (the limits still apply), as ANL's Leaf does on the
//! UDDS (Table 4-1: the brake case's motor loss plus regen equal its
//! tractive energy, 0.179 + 0.544 = 0.723 kWh).

use crate::error::Result;
use crate::model::Form;
use crate::units::*;
use crate::error::check;
use ecoroute_spec::vehicle::{DrivenAxle, RegenSpec};

#[derive(Debug, Clone, PartialEq)]
pub struct Regen {
    pub fraction: f64,
    pub min_speed_mps: f64,
    pub max_power_w: f64,
    pub max_wheel_torque_nm: f64,
}

impl Regen {
    pub fn from_spec(ctx: &str, s: Option<&RegenSpec>, axle: DrivenAxle, form: Form) -> Result<Regen> {
        // AWD: the front axle sees most of the braking force; the FWD value applies.
        let default_fraction = match (form, axle) {
            (Form::Default, _) => 1.0,
            (Form::Thesis, DrivenAxle::Fwd | DrivenAxle::Awd) => 0.8,
            (Form::Thesis, DrivenAxle::Rwd) => 0.6,
        };
        let d = RegenSpec { fraction: None, min_speed_mph: None, max_power_kw: None, max_wheel_torque_nm: None };
        let s = s.unwrap_or(&d);
        Ok(Regen {
            fraction: check(ctx, "regen.fraction", s.fraction.unwrap_or(default_fraction), 0.0, 1.0)?,
            min_speed_mps: check(ctx, "regen.min_speed_mph", s.min_speed_mph.unwrap_or(5.0), 0.0, 100.0)? * MPS_PER_MPH,
            max_power_w: check(ctx, "regen.max_power_kw", s.max_power_kw.unwrap_or(70.0), 0.0, 2000.0)? * 1000.0,
            max_wheel_torque_nm: check(ctx, "regen.max_wheel_torque_nm", s.max_wheel_torque_nm.unwrap_or(2000.0), 0.0, 100_000.0)?,
        })
    }

    /// Captured brake power at the wheels, W (≤ 0), for a brake-case tractive
    /// power `p_tr_w` < 0 at mean speed `v_mps` with wheel radius `r_w`.
    #[inline]
    pub fn captured_w(&self, p_tr_w: f64, v_mps: f64, wheel_radius_m: f64) -> f64 {
        if p_tr_w >= 0.0 || v_mps < self.min_speed_mps {
            return 0.0;
        }
        let axle_rad_s = v_mps / wheel_radius_m;
        let limit_w = self.max_power_w.min(self.max_wheel_torque_nm * axle_rad_s);
        (self.fraction * p_tr_w).max(-limit_w)
    }
}

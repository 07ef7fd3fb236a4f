//! Motor/generator (3.3.4): Larminie–Lowry loss equation (Eq 3-31), scaled
//! from a reference motor by max torque and base speed (Eq 3-38). The thesis
//! form's reference is Table 3-4's "Standard" set (two motors of 2004); the
//! default form's is a 2014 BMW i3 fitted on real trips' logged torque and
//! battery power (`MotorCoefficients::i3_trips`), with its constant loss
//! only while the motor carries torque (no switching at zero torque).

use crate::error::Result;
use crate::model::Form;
use crate::units::*;
use crate::error::check;
use ecoroute_spec::vehicle::{MotorCoefficientsSpec, MotorSpec};

#[derive(Debug, Clone, PartialEq)]
pub struct MotorCoefficients {
    pub name: String,
    pub kc: f64,
    pub ki: f64,
    pub kw: f64,
    pub c_w: f64,
    pub ref_max_torque_nm: f64,
    pub ref_base_speed_rad_s: f64,
    pub scaled: bool,
}

impl MotorCoefficients {
    /// Table 3-4 "Standard": the average of the UQM PP75 and 2004 Prius sets,
    /// reference motor 270 N·m, 2400 rpm base speed.
    pub fn standard() -> Self {
        MotorCoefficients {
            name: "standard".into(),
            kc: 0.0825,
            ki: 6.15,
            kw: 54e-7,
            c_w: 200.0,
            ref_max_torque_nm: 270.0,
            ref_base_speed_rad_s: rad_per_s(2400.0),
            scaled: true,
        }
    }

    /// The default form's reference motor: the 2014 BMW i3's motor and
    /// inverter (250 N·m, 4775 rpm base speed), fitted to Eq 3-31 on the
    /// TU Munich summer trips A15, A22 and A26 (logged motor torque × speed
    /// against battery V·I less the logged fan/HVAC power and 200 W of other
    /// accessories, 1 s means; A16, in
    /// rain, loses twice as much and is left out). The iron-loss term fits
    /// to zero and is dropped. `examples/accuracy.rs` refits it from the
    /// logs (and fails if these constants drift from the fit);
    /// docs/accuracy.md judges it on other data.
    pub fn i3_trips() -> Self {
        MotorCoefficients {
            name: "i3-trips".into(),
            kc: 0.1295,
            ki: 0.0,
            kw: 8.94e-7,
            c_w: 393.0,
            ref_max_torque_nm: 250.0,
            ref_base_speed_rad_s: rad_per_s(4775.0),
            scaled: true,
        }
    }

    fn from_spec(ctx: &str, s: &MotorCoefficientsSpec) -> Result<Self> {
        Ok(MotorCoefficients {
            name: s.name.clone(),
            kc: check(ctx, "motor.coefficients.kc", s.kc, 0.0, 10.0)?,
            ki: check(ctx, "motor.coefficients.ki", s.ki, 0.0, 1000.0)?,
            kw: check(ctx, "motor.coefficients.kw", s.kw, 0.0, 1.0)?,
            c_w: check(ctx, "motor.coefficients.c_w", s.c_w, 0.0, 100_000.0)?,
            ref_max_torque_nm: check(ctx, "motor.coefficients.ref_max_torque_nm", s.ref_max_torque_nm, 1.0, 100_000.0)?,
            ref_base_speed_rad_s: rad_per_s(check(ctx, "motor.coefficients.ref_base_speed_rpm", s.ref_base_speed_rpm, 1.0, 100_000.0)?),
            scaled: s.scaled,
        })
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    pub max_torque_nm: f64,
    pub base_speed_rad_s: f64,
    pub peak_power_w: f64,
    pub max_speed_rad_s: f64,
    pub coefficients: MotorCoefficients,
    /// Factor on the whole loss (1 in the thesis' model); the diagnosis'
    /// `motor_efficiency` candidate effect varies it.
    pub loss_scale: f64,
    /// The constant loss C only while the motor carries torque (default
    /// form); the thesis charges it in every step, standstill included.
    pub constant_loss_under_torque_only: bool,
    // Precomputed Eq 3-38 factors: loss = kc'·T² + ki'·ω + kw'·ω³ + C'.
    kc_eff: f64,
    ki_eff: f64,
    kw_eff: f64,
    c_eff_w: f64,
}

impl Motor {
    pub fn from_spec(ctx: &str, s: &MotorSpec, form: Form) -> Result<Motor> {
        let t_max = check(ctx, "motor.max_torque_nm", s.max_torque_nm, 1.0, 100_000.0)?;
        let peak = s.peak_power_kw.map(|p| check(ctx, "motor.peak_power_kw", p, 0.1, 10_000.0)).transpose()?;
        let base = s.base_speed_rpm.map(|b| check(ctx, "motor.base_speed_rpm", b, 1.0, 100_000.0)).transpose()?;
        let (base_rad_s, peak_w) = match (base, peak) {
            (Some(b), Some(p)) => (rad_per_s(b), p * 1000.0),
            (Some(b), None) => (rad_per_s(b), t_max * rad_per_s(b)),
            // Eq 3-40: ω_base = P_peak / T_max.
            (None, Some(p)) => (p * 1000.0 / t_max, p * 1000.0),
            (None, None) => {
                return Err(crate::error::Error::field(ctx, "motor", "give base_speed_rpm or peak_power_kw (Eq 3-40)"))
            }
        };
        // Without a stated max speed, 2.8 × base speed (the Table 3-4
        // reference motor's 6750 / 2400 rpm) is assumed.
        let max_rad_s = match s.max_speed_rpm {
            Some(m) => rad_per_s(check(ctx, "motor.max_speed_rpm", m, 1.0, 100_000.0)?),
            None => 2.8125 * base_rad_s,
        };
        let coefficients = match &s.coefficients {
            Some(c) => MotorCoefficients::from_spec(ctx, c)?,
            None if form == Form::Thesis => MotorCoefficients::standard(),
            None => MotorCoefficients::i3_trips(),
        };
        let mut m = Motor::new(t_max, base_rad_s, peak_w, max_rad_s, coefficients);
        m.constant_loss_under_torque_only = form == Form::Default;
        Ok(m)
    }

    pub fn new(max_torque_nm: f64, base_speed_rad_s: f64, peak_power_w: f64, max_speed_rad_s: f64, c: MotorCoefficients) -> Motor {
        let (kc, ki, kw, cc) = if c.scaled {
            // Eq 3-38.
            let s = (max_torque_nm * base_speed_rad_s) / (c.ref_max_torque_nm * c.ref_base_speed_rad_s);
            let rt = c.ref_max_torque_nm / max_torque_nm;
            let rw = c.ref_base_speed_rad_s / base_speed_rad_s;
            (s * c.kc * rt * rt, s * c.ki * rw, s * c.kw * rw * rw * rw, s * c.c_w)
        } else {
            // Eq 3-31 unscaled.
            (c.kc, c.ki, c.kw, c.c_w)
        };
        Motor {
            max_torque_nm,
            base_speed_rad_s,
            peak_power_w,
            max_speed_rad_s,
            coefficients: c,
            loss_scale: 1.0,
            constant_loss_under_torque_only: false,
            kc_eff: kc,
            ki_eff: ki,
            kw_eff: kw,
            c_eff_w: cc,
        }
    }

    /// Loss of the motor system (incl. inverter) at torque `t` and speed `w`
    /// (Eq 3-38), W, always ≥ 0; a generator (T < 0) has the same loss.
    #[inline]
    pub fn loss_w(&self, torque_nm: f64, speed_rad_s: f64) -> f64 {
        let w = speed_rad_s.abs();
        let c = if self.constant_loss_under_torque_only && torque_nm == 0.0 { 0.0 } else { self.c_eff_w };
        self.loss_scale * (self.kc_eff * torque_nm * torque_nm + self.ki_eff * w + self.kw_eff * w * w * w + c)
    }

    /// Largest torque available at `w` (constant torque to base speed, then
    /// constant power), N·m.
    #[inline]
    pub fn available_torque_nm(&self, speed_rad_s: f64) -> f64 {
        if speed_rad_s <= self.base_speed_rad_s {
            self.max_torque_nm
        } else {
            (self.peak_power_w / speed_rad_s).min(self.max_torque_nm)
        }
    }

    /// Can the motor deliver (or absorb) mechanical power `p` at speed `w`?
    #[inline]
    pub fn can_deliver(&self, power_w: f64, speed_rad_s: f64) -> bool {
        if speed_rad_s > self.max_speed_rad_s * (1.0 + 1e-9) {
            return false;
        }
        if speed_rad_s <= 0.0 {
            return power_w == 0.0;
        }
        // |P/ω| ≤ T_avail(ω) ⇔ |P| ≤ T_avail(ω)·ω for ω > 0: the same test
        // without two divisions (this runs on every electric step).
        let limit_w = if speed_rad_s <= self.base_speed_rad_s {
            self.max_torque_nm * speed_rad_s
        } else {
            self.peak_power_w.min(self.max_torque_nm * speed_rad_s)
        };
        power_w.abs() <= limit_w * (1.0 + 1e-9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // model-notes item 6: the PP75 row of Table 3-4 gives 90.7 % at its
    // corner (240 N·m, 2984 rpm) with ω in rad/s and its own coefficients.
    #[test]
    fn pp75_corner_efficiency_matches_table_3_4() {
        let c = MotorCoefficients { name: "pp75".into(), kc: 0.0870, ki: 8.0, kw: 8e-7, c_w: 200.0, ref_max_torque_nm: 240.0, ref_base_speed_rad_s: rad_per_s(2984.0), scaled: false };
        let m = Motor::new(240.0, rad_per_s(2984.0), 75e3, rad_per_s(7500.0), c);
        let w = rad_per_s(2984.0);
        let p = 240.0 * w;
        let eta = p / (p + m.loss_w(240.0, w));
        assert!((eta - 0.907).abs() < 0.0015, "eta {eta}");
    }

    #[test]
    fn prius_corner_efficiency_matches_table_3_4() {
        let c = MotorCoefficients { name: "prius".into(), kc: 0.0780, ki: 4.30, kw: 100e-7, c_w: 200.0, ref_max_torque_nm: 302.0, ref_base_speed_rad_s: rad_per_s(1800.0), scaled: false };
        let m = Motor::new(302.0, rad_per_s(1800.0), 57e3, rad_per_s(6000.0), c);
        let w = rad_per_s(1800.0);
        let p = 302.0 * w;
        let eta = p / (p + m.loss_w(302.0, w));
        assert!((eta - 0.874).abs() < 0.0015, "eta {eta}");
    }

    #[test]
    fn scaling_to_the_reference_motor_is_the_identity() {
        let std = MotorCoefficients::standard();
        let m = Motor::new(270.0, rad_per_s(2400.0), 67.9e3, rad_per_s(6750.0), std);
        let w = rad_per_s(2400.0);
        let direct = 0.0825 * 270.0f64.powi(2) + 6.15 * w + 54e-7 * w.powi(3) + 200.0;
        assert!((m.loss_w(270.0, w) - direct).abs() < 1e-9);
    }
}

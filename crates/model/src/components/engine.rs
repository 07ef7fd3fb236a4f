//! Engine (3.3.7): Willans-line / BMEP model scaled by displacement only.
//!
//! P_fuel = (P_out + P_friction)/η_thermo (Eq 3-71) with FMEP = fmep0 +
//! fmep1·ω + fmep2·ω² (Eq 3-74, ω in rad/s as Table 3-9's units say), which is
//! Eq 3-75's efficiency written as powers. Idle at 600 rpm with a 0.8 kW draw,
//! a 1 kW draw while decelerating, 16 kJ per start (3.3.7.4).
//!
//! ## WOT and power-enrichment limits (reconstructed)
//! The thesis only draws them (Figs 3-17, 3-18): three linear sections in BMEP
//! over 0–22 %, 22–81 % and 81–100 % of max engine speed, the middle one
//! constant. Reconstruction used here, as fractions of peak BMEP (1200 kPa by
//! default, 3.3.7, or the BMEP of the stated max torque):
//! - WOT: 60 % at 0 rpm rising linearly to 100 % at 22 % of max speed, flat to
//!   81 %, then falling linearly to 85 % at max speed. Reasoning: a naturally
//!   aspirated V8 (the curve's source; e.g. GM's 5.3 L) makes ~80 % of peak
//!   torque near 1000 rpm and ~85–88 % at its power peak near max speed.
//! - PE: the same shape at 1000/1200 of WOT, i.e. 1000 kPa in the middle for a
//!   1200 kPa engine; 4.8.1 calls 1000 kPa "around the power enrichment level
//!   of most engines".
//! Engine Efficiency mode runs 100 kPa below the PE limit (3.4.4.3).

use crate::error::Result;
use crate::fuel::Fuel;
use crate::units::*;
use crate::error::check;
use ecoroute_spec::vehicle::EngineSpec;

use std::f64::consts::PI;

/// Default peak BMEP, kPa (3.3.7).
pub const DEFAULT_PEAK_BMEP_KPA: f64 = 1200.0;
const WOT_AT_ZERO: f64 = 0.60;
const WOT_AT_MAX: f64 = 0.85;
const SECTION_LOW: f64 = 0.22;
const SECTION_HIGH: f64 = 0.81;
const PE_OVER_WOT: f64 = 1000.0 / 1200.0;
/// Engine Efficiency mode: 100 kPa below the PE limit (3.4.4.3).
pub const EFFICIENCY_MARGIN_KPA: f64 = 100.0;

#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub displacement_l: f64,
    pub fuel: Fuel,
    pub max_torque_nm: f64,
    pub peak_bmep_kpa: f64,
    pub max_speed_rad_s: f64,
    pub lug_speed_rad_s: f64,
    pub idle_speed_rad_s: f64,
    pub idle_power_w: f64,
    pub decel_power_w: f64,
    pub start_energy_j: f64,
    pub eta_thermo: f64,
    pub fmep0_kpa: f64,
    pub fmep1_kpa_per_rad_s: f64,
    pub fmep2_kpa_per_rad_s2: f64,
    /// N·m per kPa of mean effective pressure: V/(4π) (Eq 3-67, n = 2).
    nm_per_kpa: f64,
}

impl Engine {
    pub fn from_spec(ctx: &str, s: &EngineSpec) -> Result<Engine> {
        let v = check(ctx, "engine.displacement_l", s.displacement_l, 0.05, 30.0)?;
        let nm_per_kpa = v / (4.0 * PI);
        let max_torque_nm = match s.max_torque_nm {
            Some(t) => check(ctx, "engine.max_torque_nm", t, 1.0, 10_000.0)?,
            None => DEFAULT_PEAK_BMEP_KPA * nm_per_kpa,
        };
        let opt = |name: &str, x: Option<f64>, d: f64, lo: f64, hi: f64| -> Result<f64> {
            check(ctx, &format!("engine.{name}"), x.unwrap_or(d), lo, hi)
        };
        let max_rpm = opt("max_speed_rpm", s.max_speed_rpm, 6000.0, 1000.0, 20_000.0)?;
        let lug_rpm = opt("lug_speed_rpm", s.lug_speed_rpm, 1050.0, 100.0, max_rpm)?;
        let idle_rpm = opt("idle_speed_rpm", s.idle_speed_rpm, 600.0, 100.0, max_rpm)?;
        Ok(Engine {
            displacement_l: v,
            fuel: s.fuel,
            max_torque_nm,
            peak_bmep_kpa: max_torque_nm / nm_per_kpa,
            max_speed_rad_s: rad_per_s(max_rpm),
            lug_speed_rad_s: rad_per_s(lug_rpm),
            idle_speed_rad_s: rad_per_s(idle_rpm),
            idle_power_w: opt("idle_power_kw", s.idle_power_kw, 0.8, 0.0, 100.0)? * 1000.0,
            decel_power_w: opt("decel_power_kw", s.decel_power_kw, 1.0, 0.0, 100.0)? * 1000.0,
            start_energy_j: opt("start_energy_kj", s.start_energy_kj, 16.0, 0.0, 10_000.0)? * 1000.0,
            eta_thermo: opt("eta_thermo", s.eta_thermo, 0.43, 0.05, 0.8)?,
            fmep0_kpa: opt("fmep0_kpa", s.fmep0_kpa, 127.0, 0.0, 2000.0)?,
            fmep1_kpa_per_rad_s: opt("fmep1_kpa_per_rad_s", s.fmep1_kpa_per_rad_s, 0.0, -10.0, 10.0)?,
            fmep2_kpa_per_rad_s2: opt("fmep2_kpa_per_rad_s2", s.fmep2_kpa_per_rad_s2, 0.00024, 0.0, 1.0)?,
            nm_per_kpa,
        })
    }

    /// BMEP for a torque (Eq 3-67), kPa.
    #[inline]
    pub fn bmep_kpa(&self, torque_nm: f64) -> f64 {
        torque_nm / self.nm_per_kpa
    }

    /// Torque for a mean effective pressure, N·m.
    #[inline]
    pub fn torque_for_kpa(&self, kpa: f64) -> f64 {
        kpa * self.nm_per_kpa
    }

    /// Friction power at speed `w` (FMEP of Eq 3-74 as a power), W.
    #[inline]
    pub fn friction_w(&self, speed_rad_s: f64) -> f64 {
        let w = speed_rad_s;
        let fmep = self.fmep0_kpa + self.fmep1_kpa_per_rad_s * w + self.fmep2_kpa_per_rad_s2 * w * w;
        self.torque_for_kpa(fmep) * w
    }

    /// Fuel power for an output power at a speed (Eq 3-71), W.
    #[inline]
    pub fn fuel_w(&self, out_w: f64, speed_rad_s: f64) -> f64 {
        (out_w + self.friction_w(speed_rad_s)) / self.eta_thermo
    }

    #[inline]
    fn wot_fraction(&self, speed_rad_s: f64) -> f64 {
        let s = speed_rad_s / self.max_speed_rad_s;
        let f = if s <= SECTION_LOW {
            WOT_AT_ZERO + (1.0 - WOT_AT_ZERO) * s / SECTION_LOW
        } else if s <= SECTION_HIGH {
            1.0
        } else {
            1.0 - (1.0 - WOT_AT_MAX) * (s - SECTION_HIGH) / (1.0 - SECTION_HIGH)
        };
        f.max(0.0)
    }

    /// Wide-open-throttle torque at `w` (reconstructed Fig 3-17), N·m.
    #[inline]
    pub fn wot_torque_nm(&self, speed_rad_s: f64) -> f64 {
        self.max_torque_nm * self.wot_fraction(speed_rad_s)
    }

    /// Power-enrichment limit torque at `w` (reconstructed Fig 3-18), N·m.
    #[inline]
    pub fn pe_torque_nm(&self, speed_rad_s: f64) -> f64 {
        self.wot_torque_nm(speed_rad_s) * PE_OVER_WOT
    }

    /// Engine Efficiency mode torque: 100 kPa below the PE limit, N·m.
    #[inline]
    pub fn efficiency_torque_nm(&self, speed_rad_s: f64) -> f64 {
        (self.pe_torque_nm(speed_rad_s) - self.torque_for_kpa(EFFICIENCY_MARGIN_KPA)).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camaro() -> Engine {
        let s = EngineSpec {
            displacement_l: 5.3, fuel: Fuel::E85, max_torque_nm: Some(506.0), max_speed_rpm: Some(5800.0),
            lug_speed_rpm: None, idle_speed_rpm: None, idle_power_kw: None, decel_power_kw: None, start_energy_kj: None,
            eta_thermo: None, fmep0_kpa: None, fmep1_kpa_per_rad_s: None, fmep2_kpa_per_rad_s2: None,
        };
        Engine::from_spec("test", &s).unwrap()
    }

    // model-notes item 7: 506 N·m in 5.3 L is the thesis' default 1200 kPa.
    #[test]
    fn camaro_peak_bmep_is_1200_kpa() {
        assert!((camaro().peak_bmep_kpa - 1200.0).abs() < 1.0);
    }

    #[test]
    fn efficiency_matches_eq_3_75() {
        let e = camaro();
        let w = rad_per_s(2000.0);
        let t = 300.0;
        let bmep = e.bmep_kpa(t);
        let eta_375 = 0.43 / (1.0 + (127.0 + 0.00024 * w * w) / bmep);
        let eta = t * w / e.fuel_w(t * w, w);
        assert!((eta - eta_375).abs() < 1e-12);
    }

    #[test]
    fn wot_sections_are_continuous() {
        let e = camaro();
        let m = e.max_speed_rad_s;
        for s in [SECTION_LOW, SECTION_HIGH] {
            let a = e.wot_torque_nm(m * (s - 1e-9));
            let b = e.wot_torque_nm(m * (s + 1e-9));
            assert!((a - b).abs() < 1e-3);
        }
        assert!((e.wot_torque_nm(m * 0.5) - 506.0).abs() < 1e-9);
    }
}

//! Battery (3.3.5, 4.6): open-circuit voltage behind an internal resistance
//! R_int = R0·Voc²/E_cap (Eq 3-49) with R0 from the Table 4-4 categories,
//! current from terminal power (Eq 3-44), I²R loss (Eq 3-45), SOC by
//! integrating internal power (Eq 3-50..3-52), grid energy through the 87 %
//! charger (Eq 3-53).

use crate::error::Result;
pub use ecoroute_spec::vehicle::Chemistry;
use crate::error::check;
use crate::units::J_PER_KWH;
use ecoroute_spec::vehicle::BatterySpec;

#[derive(Debug, Clone, PartialEq)]
pub struct Battery {
    pub chemistry: Chemistry,
    pub capacity_j: f64,
    pub voc_v: f64,
    pub r0_h: f64,
    pub r_int_ohm: f64,
    pub soc_initial_pct: f64,
    pub soc_min_pct: f64,
    pub soc_max_pct: f64,
    pub charger_efficiency: f64,
}

/// Table 4-4: R0 (h) by chemistry and amp-hour capacity. Li-Ion below 10 Ah
/// 0.0052, below 40 Ah 0.0113, otherwise (the "100 Ah" large category and
/// above) 0.0199; NiMH (only a ≤ 10 Ah category exists) 0.0126.
pub fn r0_category_h(chemistry: Chemistry, amp_hours: f64) -> f64 {
    match chemistry {
        Chemistry::NiMh => 0.0126,
        Chemistry::LiIon if amp_hours <= 10.0 => 0.0052,
        Chemistry::LiIon if amp_hours <= 40.0 => 0.0113,
        Chemistry::LiIon => 0.0199,
    }
}

/// Battery state for one power request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatteryFlow {
    pub current_a: f64,
    pub loss_w: f64,
    /// Internal (chemical) power, W: terminal + loss (Eq 3-46).
    pub internal_w: f64,
    /// The request exceeded the most the battery can deliver (Voc²/4R).
    pub over_limit: bool,
}

impl Battery {
    pub fn from_spec(ctx: &str, s: &BatterySpec) -> Result<Battery> {
        let cap_kwh = check(ctx, "battery.capacity_kwh", s.capacity_kwh, 0.01, 1000.0)?;
        let voc = check(ctx, "battery.voc_v", s.voc_v, 1.0, 2000.0)?;
        let cap_wh = cap_kwh * 1000.0;
        let r0 = match s.r0_h {
            Some(r) => check(ctx, "battery.r0_h", r, 0.0, 1.0)?,
            None => r0_category_h(s.chemistry, cap_wh / voc),
        };
        let r_int = match s.r_int_ohm {
            Some(r) => check(ctx, "battery.r_int_ohm", r, 0.0, 100.0)?,
            None => r0 * voc * voc / cap_wh,
        };
        Ok(Battery {
            chemistry: s.chemistry,
            capacity_j: cap_kwh * J_PER_KWH,
            voc_v: voc,
            r0_h: r0,
            r_int_ohm: r_int,
            soc_initial_pct: check(ctx, "battery.soc_initial_pct", s.soc_initial_pct, 0.0, 100.0)?,
            // Table H-2: SOC window 20–30 % for the HEVT Camaro.
            soc_min_pct: check(ctx, "battery.soc_min_pct", s.soc_min_pct.unwrap_or(20.0), 0.0, 100.0)?,
            soc_max_pct: check(ctx, "battery.soc_max_pct", s.soc_max_pct.unwrap_or(30.0), 0.0, 100.0)?,
            charger_efficiency: check(ctx, "battery.charger_efficiency", s.charger_efficiency.unwrap_or(0.87), 0.05, 1.0)?,
        })
    }

    /// Current and loss for a terminal power (positive = discharge), Eq 3-44/3-45.
    ///
    /// Beyond the maximum deliverable power Voc²/(4·R_int) there is no real
    /// solution; the current is held at Voc/(2·R_int) and `over_limit` is set,
    /// so the energy balance still closes and the caller can warn.
    #[inline]
    pub fn flow(&self, terminal_w: f64) -> BatteryFlow {
        let r = self.r_int_ohm;
        if r <= 0.0 {
            return BatteryFlow { current_a: terminal_w / self.voc_v, loss_w: 0.0, internal_w: terminal_w, over_limit: false };
        }
        let disc = self.voc_v * self.voc_v - 4.0 * r * terminal_w;
        let (i, over) = if disc >= 0.0 {
            // Numerically stable form of (Voc − √disc)/(2R) = 2P/(Voc + √disc).
            (2.0 * terminal_w / (self.voc_v + disc.sqrt()), false)
        } else {
            (self.voc_v / (2.0 * r), true)
        };
        let loss = i * i * r;
        BatteryFlow { current_a: i, loss_w: loss, internal_w: terminal_w + loss, over_limit: over }
    }

    /// SOC change (percentage points) for internal energy drawn, J (Eq 3-51).
    #[inline]
    pub fn soc_delta_pct(&self, internal_j: f64) -> f64 {
        -internal_j / self.capacity_j * 100.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // model-notes item 7 and Table 3-6: 0.01129 × 340² / 12 600 Wh = 0.104 Ω.
    #[test]
    fn camaro_internal_resistance_from_r0() {
        assert_eq!(r0_category_h(Chemistry::LiIon, 12600.0 / 340.0), 0.0113);
        let r: f64 = 0.01129 * 340.0 * 340.0 / 12600.0;
        assert!((r - 0.104).abs() < 0.0005);
    }

    #[test]
    fn current_satisfies_kirchhoff() {
        let b = Battery { chemistry: Chemistry::LiIon, capacity_j: 12.6 * 3.6e6, voc_v: 340.0, r0_h: 0.0113, r_int_ohm: 0.1, soc_initial_pct: 40.0, soc_min_pct: 20.0, soc_max_pct: 30.0, charger_efficiency: 0.87 };
        for p in [-60e3, -1e3, 0.0, 5e3, 80e3] {
            let f = b.flow(p);
            let v_term = 340.0 - f.current_a * 0.1; // Eq 3-43
            assert!((v_term * f.current_a - p).abs() < 1e-6 * p.abs().max(1.0));
            assert!(f.loss_w >= 0.0);
        }
    }
}

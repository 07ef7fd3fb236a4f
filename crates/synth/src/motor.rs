//! The synthetic BEV's traction drive: a permanent-magnet synchronous motor and
//! its inverter, described by a loss MAP (torque × speed grid, bilinear
//! interpolation) that is computed once from a physical loss model:
//! copper (∝ I², with the field-weakening current above base speed), iron
//! (hysteresis ∝ f·B^1.8 + eddy ∝ f²·B², flux weakened above base speed),
//! bearing friction and windage, and the inverter (conduction and switching
//! ∝ |I|, conduction ∝ I², gate drive). Efficiency = shaft / electrical power
//! (motoring) or electrical / shaft power (generating). Independent of
//! `crate::components::motor`.

/// Copper loss at peak torque (stall, base speed), share of peak power: automotive IPMs have 3–5 %.
const CU_SHARE_AT_PEAK: f64 = 0.04;
/// AC resistance rise of the winding at top speed (skin and proximity effects: R_ac/R_dc ≈ 1.2–1.5), ∝ ω².
const CU_AC_RISE_AT_MAX: f64 = 0.3;
/// Field-weakening (demagnetising d-axis) current at top speed, share of the peak current × (1 − ω_b/ω).
const FW_CURRENT_SHARE: f64 = 0.5;
/// No-load iron loss at base speed, share of peak power (0.27–0.35 mm NO silicon steel: ~0.6–1.2 %).
const FE_SHARE_AT_BASE: f64 = 0.01;
/// Share of the base-speed iron loss that is hysteresis (rest eddy currents) at 200–400 Hz.
const FE_HYSTERESIS_SHARE: f64 = 0.6;
/// Stator-tooth flux above base speed ∝ (ω_b/ω)^this: far less than 1/ω, because the d-axis current's own
/// flux and the slot/PWM harmonics stay (measured IPM maps lose efficiency toward top speed).
const FLUX_WEAKENING_EXP: f64 = 0.3;
/// Load-dependent rise of the iron loss at peak torque (armature reaction flux).
const FE_LOAD_RISE: f64 = 0.4;
/// Bearing and seal friction torque, N·m per 250 N·m of motor (two deep-groove bearings).
const BEARING_NM_PER_250NM: f64 = 0.15;
/// Windage at top speed, share of peak power.
const WINDAGE_SHARE_AT_MAX: f64 = 0.0012;
/// Inverter losses ∝ |I| (IGBT/diode threshold voltage + switching energy) at peak current, share of peak power.
const INV_LINEAR_SHARE: f64 = 0.0125;
/// Inverter losses ∝ I² (on-state slope resistance, DC link, busbars) at peak current, share of peak power.
const INV_SQUARE_SHARE: f64 = 0.005;
/// Gate drivers, control board and current sensing of the inverter, W.
const INV_CONSTANT_W: f64 = 30.0;
/// Modulation: peak line-line rms voltage = this × V_dc (SVPWM, 0.707), times a power factor of 0.9
/// and 95 % efficiency gives the peak phase current from peak power.
const V_LL_PER_VDC: f64 = 0.707;
/// Top speed / base speed of the map (IPM constant-power speed ratio, 2014 i3 ≈ 11,400/4,775 = 2.4).
pub const SPEED_RATIO_MAX: f64 = 2.6;

const NT: usize = 41;
const NW: usize = 53;

#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    pub t_max_nm: f64,
    pub p_max_w: f64,
    pub w_base: f64,
    pub w_max: f64,
    /// Peak phase current (rms), A.
    pub i_peak_a: f64,
    k_cu: f64,
    p_fe_base: f64,
    t_bearing: f64,
    k_wind: f64,
    inv_lin: f64,
    inv_sq: f64,
    /// Loss map on [−T_max, T_max] × [0, ω_max], W, row = torque.
    map: Vec<f64>,
}

impl Motor {
    pub fn new(t_max_nm: f64, p_max_w: f64, v_dc: f64, w_max: Option<f64>) -> Motor {
        let w_base = p_max_w / t_max_nm;
        let w_max = w_max.unwrap_or(SPEED_RATIO_MAX * w_base).max(1.2 * w_base);
        let i_peak_a = p_max_w / (3f64.sqrt() * V_LL_PER_VDC * v_dc * 0.9 * 0.95);
        let mut m = Motor {
            t_max_nm,
            p_max_w,
            w_base,
            w_max,
            i_peak_a,
            k_cu: CU_SHARE_AT_PEAK * p_max_w / (t_max_nm * t_max_nm),
            p_fe_base: FE_SHARE_AT_BASE * p_max_w,
            t_bearing: BEARING_NM_PER_250NM * t_max_nm / 250.0,
            k_wind: WINDAGE_SHARE_AT_MAX * p_max_w / w_max.powi(3),
            inv_lin: INV_LINEAR_SHARE * p_max_w / i_peak_a,
            inv_sq: INV_SQUARE_SHARE * p_max_w / (i_peak_a * i_peak_a),
            map: Vec::new(),
        };
        let mut map = Vec::with_capacity(NT * NW);
        for i in 0..NT {
            for j in 0..NW {
                map.push(m.physical_loss(m.grid_t(i), m.grid_w(j)));
            }
        }
        m.map = map;
        m
    }

    fn grid_t(&self, i: usize) -> f64 {
        -self.t_max_nm + 2.0 * self.t_max_nm * i as f64 / (NT - 1) as f64
    }
    fn grid_w(&self, j: usize) -> f64 {
        self.w_max * j as f64 / (NW - 1) as f64
    }

    /// Torque envelope (motoring and generating), N·m.
    pub fn t_limit(&self, w: f64) -> f64 {
        if w <= self.w_base {
            self.t_max_nm
        } else {
            self.p_max_w / w
        }
    }

    /// The loss model itself, W (used to fill the map).
    pub fn physical_loss(&self, t: f64, w: f64) -> f64 {
        let w = w.abs();
        let kt = self.t_max_nm / self.i_peak_a;
        let iq = t.abs() / kt;
        let id = if w > self.w_base { FW_CURRENT_SHARE * self.i_peak_a * (1.0 - self.w_base / w) } else { 0.0 };
        let i2 = iq * iq + id * id;
        let copper = self.k_cu * kt * kt * i2 * (1.0 + CU_AC_RISE_AT_MAX * (w / self.w_max).powi(2));
        let x = w / self.w_base;
        let flux = if x > 1.0 { x.powf(-FLUX_WEAKENING_EXP) } else { 1.0 };
        let tl = t.abs() / self.t_max_nm;
        let iron = self.p_fe_base
            * (FE_HYSTERESIS_SHARE * x * flux.powf(1.8) + (1.0 - FE_HYSTERESIS_SHARE) * x * x * flux * flux)
            * (1.0 + FE_LOAD_RISE * tl * tl);
        let mech = self.t_bearing * w + self.k_wind * w * w * w;
        let i = i2.sqrt();
        let inverter = self.inv_lin * i + self.inv_sq * i2 + INV_CONSTANT_W;
        copper + iron + mech + inverter
    }

    /// Loss from the map, W: bilinear interpolation, clamped to the grid.
    pub fn loss(&self, t: f64, w: f64) -> f64 {
        let ft = ((t + self.t_max_nm) / (2.0 * self.t_max_nm) * (NT - 1) as f64).clamp(0.0, (NT - 1) as f64);
        let fw = (w.abs() / self.w_max * (NW - 1) as f64).clamp(0.0, (NW - 1) as f64);
        let (i, j) = ((ft as usize).min(NT - 2), (fw as usize).min(NW - 2));
        let (u, v) = (ft - i as f64, fw - j as f64);
        let at = |a: usize, b: usize| self.map[a * NW + b];
        (1.0 - u) * (1.0 - v) * at(i, j) + u * (1.0 - v) * at(i + 1, j) + (1.0 - u) * v * at(i, j + 1) + u * v * at(i + 1, j + 1)
    }

    /// DC electrical power for shaft torque `t` at speed `w`, W (negative = generating).
    pub fn electrical(&self, t: f64, w: f64) -> f64 {
        t * w + self.loss(t, w)
    }

    /// Drive efficiency from the map (motoring: shaft/electric; generating: electric/shaft).
    pub fn efficiency(&self, t: f64, w: f64) -> f64 {
        let shaft = t * w;
        let elec = self.electrical(t, w);
        if shaft > 0.0 {
            shaft / elec
        } else if shaft < 0.0 {
            (elec / shaft).max(0.0)
        } else {
            0.0
        }
    }

    /// Largest |torque| in `[0, t_want]` (same sign) whose electrical power stays in `[p_min, p_max]`.
    pub fn limit_to_power(&self, t_want: f64, w: f64, p_min: f64, p_max: f64) -> f64 {
        let ok = |t: f64| {
            let p = self.electrical(t, w);
            p <= p_max && p >= p_min
        };
        if ok(t_want) {
            return t_want;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if ok(t_want * mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        t_want * lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn i3_like_map_peaks_near_95_percent_and_interpolates() {
        let m = Motor::new(250.0, 125_000.0, 355.0, None);
        let mut best: f64 = 0.0;
        for i in 1..60 {
            for j in 1..60 {
                let t = m.t_max_nm * i as f64 / 60.0;
                let w = m.w_max * j as f64 / 60.0;
                if t <= m.t_limit(w) {
                    best = best.max(m.efficiency(t, w));
                }
            }
        }
        assert!((0.93..0.965).contains(&best), "peak efficiency {best}");
        // The map reproduces the model between grid points to within a few %.
        let (t, w) = (37.0, 333.0);
        let rel = (m.loss(t, w) - m.physical_loss(t, w)).abs() / m.physical_loss(t, w);
        assert!(rel < 0.03, "{rel}");
        // Generating at the same point returns less than the shaft power.
        assert!(m.electrical(-100.0, 400.0) > -40_000.0);
    }
}

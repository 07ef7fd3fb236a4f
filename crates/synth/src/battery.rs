//! The synthetic BEV's traction battery: an NMC pack of `n_series` cells with
//! an OCV(SOC) curve, an ohmic resistance R0(SOC, T), one RC polarisation
//! branch, coulomb counting and a lumped temperature. Independent of
//! `crate::components::battery` (which the generator must not use).

/// NMC cell open-circuit voltage vs SOC (V), typical graphite/NMC-111/532
/// curve at 25 °C (3.30 V empty, 4.15 V full, knee below 10 % SOC).
const OCV_SOC: [f64; 12] = [0.0, 0.05, 0.10, 0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.90, 1.00];
const OCV_V: [f64; 12] = [3.30, 3.45, 3.54, 3.61, 3.65, 3.70, 3.76, 3.83, 3.90, 3.98, 4.06, 4.15];
/// Nominal NMC cell voltage, V: how the series count is read from a preset's voc_v.
pub const NOMINAL_CELL_V: f64 = 3.7;
/// Cell DC resistance × capacity at 25 °C, mid SOC, ohm·Ah: a 60 Ah automotive NMC cell has ~1.0 mΩ (R·Ah ≈ 0.06).
const R_CELL_OHM_AH: f64 = 0.060;
/// Busbars, cell connectors, contactors, fuse and cables, ohm per series cell (~0.1 mΩ per connection).
const R_CONNECT_PER_CELL_OHM: f64 = 1.0e-4;
/// Polarisation (charge transfer + diffusion) resistance as a share of the cell R0 at 25 °C.
const R1_SHARE: f64 = 0.5;
/// Polarisation time constant, s (NMC cells: tens of seconds).
const TAU1_S: f64 = 40.0;
/// Arrhenius temperature of the cell resistances, K (activation energy ≈ 25 kJ/mol).
const ARRHENIUS_K: f64 = 3000.0;
/// Pack-level specific energy, kWh/kg (2014 i3: 21.6 kWh in ~230 kg) → thermal mass.
const PACK_KWH_PER_KG: f64 = 0.095;
/// Specific heat of a pack (cells ~1.0–1.1, aluminium housing 0.9 kJ/kg·K), J/(kg·K).
const PACK_CP_J_PER_KG_K: f64 = 1000.0;
/// Cell voltage limits the BMS enforces, V.
const V_CELL_MIN: f64 = 3.0;
const V_CELL_MAX: f64 = 4.2;
/// Current limit, in C (a 60 Ah i3 cell: ~5 C pulse).
const I_MAX_C: f64 = 5.0;

#[derive(Debug, Clone, PartialEq)]
pub struct BatteryParams {
    pub n_series: f64,
    pub capacity_ah: f64,
    /// Cell R0 at 25 °C and mid SOC, ohm.
    pub r0_cell_ohm: f64,
    pub r_connect_ohm: f64,
    pub mass_kg: f64,
}

impl BatteryParams {
    pub fn new(capacity_kwh: f64, voc_v: f64) -> BatteryParams {
        let n_series = (voc_v / NOMINAL_CELL_V).round().max(1.0);
        let capacity_ah = capacity_kwh * 1000.0 / voc_v;
        BatteryParams {
            n_series,
            capacity_ah,
            r0_cell_ohm: R_CELL_OHM_AH / capacity_ah,
            r_connect_ohm: R_CONNECT_PER_CELL_OHM * n_series,
            mass_kg: capacity_kwh / PACK_KWH_PER_KG,
        }
    }

    pub fn ocv(&self, soc: f64) -> f64 {
        self.n_series * interp(&OCV_SOC, &OCV_V, soc)
    }

    fn temp_factor(temp_c: f64) -> f64 {
        (ARRHENIUS_K * (1.0 / (temp_c + 273.15) - 1.0 / 298.15)).exp()
    }

    /// Pack ohmic resistance, ohm: cells (rising at low SOC and when cold) + connections.
    pub fn r0(&self, soc: f64, temp_c: f64) -> f64 {
        let soc_factor = 1.0 + 0.6 * (-soc.max(0.0) / 0.1).exp();
        self.n_series * self.r0_cell_ohm * soc_factor * Self::temp_factor(temp_c) + self.r_connect_ohm
    }

    pub fn r1(&self, temp_c: f64) -> f64 {
        self.n_series * self.r0_cell_ohm * R1_SHARE * Self::temp_factor(temp_c)
    }
}

/// Battery state and its per-step energy flows.
#[derive(Debug, Clone)]
pub struct Battery {
    pub p: BatteryParams,
    pub soc: f64,
    /// Polarisation voltage (positive while discharging), V.
    pub v1: f64,
    pub temp_c: f64,
}

/// What one step did.
#[derive(Debug, Clone, Copy, Default)]
pub struct BatteryStep {
    pub current_a: f64,
    pub voltage_v: f64,
    /// OCV·I·dt: chemical energy released (negative when charging), J.
    pub chemical_j: f64,
    pub r0_loss_j: f64,
    /// I·V1·dt with V1 of the step start (the discrete model holds V1 over a
    /// step): what went into the RC branch (heat in R1 plus charge of C1), J.
    pub rc_j: f64,
}

impl Battery {
    pub fn new(p: BatteryParams, soc: f64, temp_c: f64) -> Battery {
        Battery { p, soc, v1: 0.0, temp_c }
    }

    /// Energy held in the polarisation capacitance, J.
    #[cfg(test)]
    pub fn rc_stored_j(&self) -> f64 {
        let r1 = self.p.r1(self.temp_c);
        let c1 = TAU1_S / r1;
        0.5 * c1 * self.v1 * self.v1
    }

    /// Largest discharge and charge terminal powers (W, both positive) the BMS allows now.
    pub fn power_limits(&self) -> (f64, f64) {
        let e = self.p.ocv(self.soc) - self.v1;
        let r0 = self.p.r0(self.soc, self.temp_c);
        let i_lim = I_MAX_C * self.p.capacity_ah;
        let i_dis = i_lim.min((e - V_CELL_MIN * self.p.n_series) / r0).max(0.0);
        let i_chg = i_lim.min((V_CELL_MAX * self.p.n_series - e) / r0).max(0.0);
        (i_dis * (e - i_dis * r0), i_chg * (e + i_chg * r0))
    }

    /// Draws terminal power `p_w` (positive = discharge) for `dt_s`: the
    /// current is held over the step (solved from P = I·(E − I·R0) with the
    /// polarisation voltage of the step start); the RC branch and SOC are then
    /// advanced exactly for that current.
    pub fn step(&mut self, p_w: f64, dt_s: f64) -> BatteryStep {
        let ocv = self.p.ocv(self.soc);
        let e = ocv - self.v1;
        let r0 = self.p.r0(self.soc, self.temp_c);
        let disc = (e * e - 4.0 * r0 * p_w).max(0.0);
        let i = 2.0 * p_w / (e + disc.sqrt());
        let v = e - i * r0;
        let r1 = self.p.r1(self.temp_c);
        let out = BatteryStep { current_a: i, voltage_v: v, chemical_j: ocv * i * dt_s, r0_loss_j: i * i * r0 * dt_s, rc_j: i * self.v1 * dt_s };
        // Exact RC update for a constant current over the step.
        let phi = (-dt_s / TAU1_S).exp();
        self.v1 = self.v1 * phi + i * r1 * (1.0 - phi);
        self.soc -= i * dt_s / (self.p.capacity_ah * 3600.0);
        // Heat of R0 and the RC branch warms the pack (no active cooling over a trip).
        let heat = out.r0_loss_j + out.rc_j;
        self.temp_c += heat / (self.p.mass_kg * PACK_CP_J_PER_KG_K);
        out
    }
}

/// Piecewise-linear interpolation in a table with increasing `xs`, clamped at the ends.
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    let n = xs.len();
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let k = xs.partition_point(|&a| a <= x) - 1;
    let f = (x - xs[k]) / (xs[k + 1] - xs[k]);
    ys[k] + f * (ys[k + 1] - ys[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn i3_pack_numbers_are_plausible() {
        let p = BatteryParams::new(21.6, 355.2);
        assert_eq!(p.n_series, 96.0);
        assert!((p.capacity_ah - 60.8).abs() < 0.1);
        let r = p.r0(0.6, 25.0);
        assert!((0.08..0.14).contains(&r), "{r}");
        assert!(p.r0(0.6, 0.0) > 1.8 * p.r0(0.6, 25.0) - p.r_connect_ohm);
        let v = p.ocv(0.6);
        assert!((360.0..375.0).contains(&v), "{v}");
    }

    #[test]
    fn step_delivers_the_power_asked_and_closes() {
        let mut b = Battery::new(BatteryParams::new(21.6, 355.2), 0.6, 25.0);
        let mut rc = 0.0;
        for k in 0..600 {
            let p = if k < 300 { 40_000.0 } else { -20_000.0 };
            let s = b.step(p, 0.1);
            assert!((s.current_a * s.voltage_v - p).abs() < 1e-6 * p.abs());
            assert!((s.chemical_j - s.r0_loss_j - s.rc_j - p * 0.1).abs() < 1e-6);
            rc += s.rc_j;
        }
        // The RC branch only dissipates (and holds a little) over a cycle.
        assert!(rc > 0.0 && b.rc_stored_j() < rc, "{rc}");
    }
}

//! Automatic transmission (3.3.6, Appendix D): in the thesis form a constant
//! torque loss of 3.2 % of max engine torque at the output shaft (Eq 3-54,
//! 3-55); in the default form a loss proportional to the power transmitted
//! (`model::TRANSMISSION_EFFICIENCY`); and the
//! hyperbolic-tangent shift schedule (Eq 3-59..3-63) whose 0 % and 100 %
//! throttle engine speeds come from Table D-2 (6-speed) or D-3 (8-speed).

use crate::components::driveline::Driveline;
use crate::components::engine::Engine;
use crate::error::{Error, Result};
use crate::model::{Form, TRANSMISSION_EFFICIENCY};
use crate::units::*;
use crate::error::check;
use ecoroute_spec::vehicle::TransmissionSpec;

/// Shift speeds of one gear, vehicle m/s, at 0 % and 100 % throttle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GearShift {
    /// Upshift to the next gear (infinite in top gear).
    pub up_low_mps: f64,
    pub up_high_mps: f64,
    /// Downshift to the previous gear (zero in first gear).
    pub down_low_mps: f64,
    pub down_high_mps: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Transmission {
    pub gear_ratios: Vec<f64>,
    pub torque_loss_nm: f64,
    /// Loss per watt at the output shaft, either way (0 in the thesis form).
    pub mesh_loss_fraction: f64,
    pub delta_h_rpm: f64,
    pub delta_l_rpm: f64,
    pub shifts: Vec<GearShift>,
}

/// One row of Tables D-2/D-3 for the current gear: downshift targets
/// (S_min − a·ΔL at 0 %, S_max − b·ΔH at 100 %) and upshift targets
/// (c·S_min post-shift at 0 %, d·S_max pre-shift at 100 %).
#[derive(Debug, Clone, Copy)]
struct Row {
    down_l: f64,
    down_h: f64,
    up_min: f64,
    up_max: f64,
}

const NA: f64 = f64::NAN;

/// Table D-2, gears 1..6.
const SIX_SPEED: [Row; 6] = [
    Row { down_l: NA, down_h: NA, up_min: 0.85, up_max: 0.71 },
    Row { down_l: 4.5, down_h: 2.3, up_min: 0.85, up_max: 0.71 },
    Row { down_l: 4.5, down_h: 2.2, up_min: 1.0, up_max: 1.0 },
    Row { down_l: 1.0, down_h: 1.35, up_min: 1.0, up_max: 1.0 },
    Row { down_l: 1.0, down_h: 1.35, up_min: 0.9, up_max: 0.98 },
    Row { down_l: 2.0, down_h: 1.35, up_min: NA, up_max: NA },
];

/// Table D-3, gears 1..8.
const EIGHT_SPEED: [Row; 8] = [
    Row { down_l: NA, down_h: NA, up_min: 0.85, up_max: 0.71 },
    Row { down_l: 4.5, down_h: 2.3, up_min: 0.85, up_max: 0.71 },
    Row { down_l: 4.5, down_h: 2.2, up_min: 1.0, up_max: 1.0 },
    Row { down_l: 1.0, down_h: 1.0, up_min: 1.0, up_max: 1.0 },
    Row { down_l: 1.0, down_h: 1.0, up_min: 0.9, up_max: 0.98 },
    Row { down_l: 2.0, down_h: 1.0, up_min: 0.87, up_max: 0.71 },
    Row { down_l: 2.0, down_h: 1.8, up_min: 0.6, up_max: 0.25 },
    Row { down_l: 5.0, down_h: 3.25, up_min: NA, up_max: NA },
];

/// v > low + (high − low)·k (Eq 3-60, k = Eq 3-59's normalised shift speed
/// in 0..1), k only evaluated when v lies between the 0 % and 100 % speeds.
#[inline]
fn above(v: f64, low: f64, high: f64, k: impl FnOnce() -> f64) -> bool {
    if v > low.max(high) {
        return true;
    }
    if v <= low.min(high) {
        return false;
    }
    v > low + (high - low) * k()
}

/// v ≥ low + (high − low)·k, as `above`.
#[inline]
fn above_or_at(v: f64, low: f64, high: f64, k: impl FnOnce() -> f64) -> bool {
    if v >= low.max(high) {
        return true;
    }
    if v < low.min(high) {
        return false;
    }
    v >= low + (high - low) * k()
}

/// Normalised shift speed (Eq 3-59).
#[inline]
pub fn normal(throttle_pct: f64) -> f64 {
    // (tanh(x) + 1)/2 = 1/(1 + e^(−2x)): the same curve with one exp, which
    // costs a fraction of tanh (the dearest call of a conventional step).
    1.0 / (1.0 + (10.0 - throttle_pct / 5.0).exp())
}

/// The gear ratios the model runs (the `gearing` sub-model). Thesis form, or
/// no N/V given: the spec's. Default form with the Test Car List's N/V (engine
/// rpm per mph in top gear): the top gear's ratio becomes N/V over the drive
/// shaft's rpm per mph, so that the engine turns at the published speed in
/// top gear; the lower gears keep theirs.
///
/// Why the top gear alone, not every gear (which is what a change of final
/// drive or wheel radius would do): N/V is measured in top gear only and
/// the Test Car List gives the axle ratio beside it, which the presets use
/// as the final drive, so with the tyre's radius the only unknown left in
/// N/V is the top ratio. Scaling every gear would also move the launch and
/// city gears, on which N/V says nothing; where the top ratio is wrong it
/// is because the gearbox is a stand-in (the thesis' Fusion 6-speed for the
/// Insight's CVT, whose overdrive is far taller) or an estimate.
fn top_gear_from_n_per_v(ctx: &str, s: &TransmissionSpec, driveline: &Driveline, gearing: Form) -> Result<Vec<f64>> {
    let mut gr = s.gear_ratios.clone();
    let Some(nv) = s.n_per_v_rpm_per_mph else { return Ok(gr) };
    let nv = check(ctx, "transmission.n_per_v_rpm_per_mph", nv, 1.0, 1000.0)?;
    if gearing == Form::Thesis {
        return Ok(gr);
    }
    let n = gr.len();
    let top = nv / driveline.n_per_v_rpm_per_mph;
    if n >= 2 && top >= gr[n - 2] {
        return Err(Error::field(ctx, "transmission.n_per_v_rpm_per_mph", format!(
            "{nv} rpm/mph in top gear needs a top ratio of {top:.3}, not below gear {}'s {}; check it against driveline.final_drive and wheel_radius_m, or set model.gearing to thesis",
            n - 1, gr[n - 2])));
    }
    check(ctx, "transmission.n_per_v_rpm_per_mph (as a top gear ratio)", top, 0.1, 20.0)?;
    gr[n - 1] = top;
    Ok(gr)
}

impl Transmission {
    /// `form` is the `transmission` sub-model's (its loss), `gearing` the
    /// `gearing` sub-model's (its top ratio).
    pub fn from_spec(ctx: &str, s: &TransmissionSpec, engine: &Engine, driveline: &Driveline, form: Form, gearing: Form) -> Result<Transmission> {
        let n = s.gear_ratios.len();
        let table: &[Row] = match n {
            6 => &SIX_SPEED,
            8 => &EIGHT_SPEED,
            _ => {
                return Err(Error::field(ctx, "transmission.gear_ratios", format!(
                    "{n} gears given; the shift schedules of Appendix D exist for 6 and 8 gears")))
            }
        };
        for (i, &gr) in s.gear_ratios.iter().enumerate() {
            check(ctx, &format!("transmission.gear_ratios[{i}]"), gr, 0.1, 20.0)?;
            if i > 0 && gr >= s.gear_ratios[i - 1] {
                return Err(Error::field(ctx, &format!("transmission.gear_ratios[{i}]"), "gear ratios must decrease from first to top gear"));
            }
        }
        let gr = top_gear_from_n_per_v(ctx, s, driveline, gearing)?;
        let torque_loss_nm = match s.torque_loss_nm {
            Some(t) => check(ctx, "transmission.torque_loss_nm", t, 0.0, 1000.0)?,
            // Eq 3-54.
            None if form == Form::Thesis => 0.032 * engine.max_torque_nm,
            None => 0.0,
        };
        let mesh_loss_fraction = if form == Form::Thesis { 0.0 } else { 1.0 - TRANSMISSION_EFFICIENCY };
        // Table H-2: ΔH 1600 rpm, ΔL 100 rpm.
        let dh = check(ctx, "transmission.delta_h_rpm", s.delta_h_rpm.unwrap_or(1600.0), 0.0, 5000.0)?;
        let dl = check(ctx, "transmission.delta_l_rpm", s.delta_l_rpm.unwrap_or(100.0), 0.0, 1000.0)?;
        let s_min = rpm(engine.lug_speed_rad_s);
        let s_max = rpm(engine.max_speed_rad_s);
        let nv = driveline.n_per_v_rpm_per_mph;
        // vehicle m/s at which the engine turns `eng_rpm` in gear `g`.
        let v = |eng_rpm: f64, g: usize| eng_rpm / (nv * gr[g]) * MPS_PER_MPH;
        let shifts = (0..n)
            .map(|g| {
                let r = table[g];
                let (up_low_mps, up_high_mps) = if g + 1 < n {
                    // 0 %: post-shift speed in gear g+1 (Eq 3-63); 100 %: pre-shift in g (Eq 3-62).
                    (v(r.up_min * s_min, g + 1), v(r.up_max * s_max, g))
                } else {
                    (f64::INFINITY, f64::INFINITY)
                };
                let (down_low_mps, down_high_mps) = if g > 0 {
                    // Eq 3-61: pre-shift engine speed in the current gear.
                    (v(s_min - r.down_l * dl, g), v(s_max - r.down_h * dh, g))
                } else {
                    (0.0, 0.0)
                };
                GearShift { up_low_mps, up_high_mps, down_low_mps, down_high_mps }
            })
            .collect();
        Ok(Transmission { gear_ratios: gr, torque_loss_nm, mesh_loss_fraction, delta_h_rpm: dh, delta_l_rpm: dl, shifts })
    }

    /// Next gear index from the current one (3.3.6.2, the Mathworks approach,
    /// Eq 3-59/3-60): above the upshift speed go up, below the downshift
    /// speed go down, repeated until stable, so sparse route nodes may skip
    /// gears. `throttle_pct(g)` is the throttle the engine would need in gear
    /// index `g` at this node.
    ///
    /// Deviation from 3.3.6.2, and why: the thesis takes the throttle of the
    /// two previous nodes in the *current* gear, so that the lower throttle
    /// after an upshift does not trigger the next shift at once. With the
    /// throttle of the gear actually being considered that feedback cannot
    /// arise, and the old one hunted (6, 6, 4, 6, 6, 4, … in a steady
    /// 19 m/s climb of the Fusion), which made the fuel *drop* under more
    /// load (tests/properties.rs). An upshift is also only taken into a gear
    /// the schedule would not leave again at once.
    ///
    /// A shift speed lies between its 0 % and 100 % values, so where the
    /// speed is outside that range the answer needs no throttle (and no
    /// tanh): most nodes decide without evaluating Eq 3-59.
    #[inline]
    pub fn select_gear(&self, current: usize, v_mps: f64, throttle_pct: impl Fn(usize) -> f64) -> usize {
        let n = self.gear_ratios.len();
        let mut g = current.min(n - 1);
        // Eq 3-59 at most once per gear and node (the up and down checks of
        // a gear share its throttle): tanh is the dearest thing in the step.
        let mut memo = [f64::NAN; 16];
        let mut k = |g: usize| {
            if memo[g].is_nan() {
                memo[g] = normal(throttle_pct(g));
            }
            memo[g]
        };
        let sh = &self.shifts;
        // v < the downshift speed of g ⇔ not (v ≥ it).
        while g + 1 < n
            && above(v_mps, sh[g].up_low_mps, sh[g].up_high_mps, || k(g))
            && above_or_at(v_mps, sh[g + 1].down_low_mps, sh[g + 1].down_high_mps, || k(g + 1))
        {
            g += 1;
        }
        while g > 0 && !above_or_at(v_mps, sh[g].down_low_mps, sh[g].down_high_mps, || k(g)) {
            g -= 1;
        }
        g
    }

    /// Kickdown: while the engine cannot deliver the torque in gear index
    /// `g` (`beyond_wot(g)`) and the next lower gear keeps it at or below its
    /// maximum speed (`within_speed(g − 1)`), take the lower gear. The thesis
    /// leaves the engine above WOT with a warning (Table D-3's 8th-gear rows
    /// hold 8th down to ~1200 rpm at full throttle); a real transmission
    /// kicks down, and without it more load could mean less fuel (a lower
    /// engine speed in a higher gear).
    #[inline]
    pub fn kickdown(&self, mut g: usize, beyond_wot: impl Fn(usize) -> bool, within_speed: impl Fn(usize) -> bool) -> usize {
        while g > 0 && beyond_wot(g) && within_speed(g - 1) {
            g -= 1;
        }
        g
    }

    /// Power lost while `out_w` (either sign) leaves the output shaft at
    /// `shaft_rad_s` (Eq 3-55 plus the mesh loss), W.
    #[inline]
    pub fn loss_w(&self, shaft_rad_s: f64, out_w: f64) -> f64 {
        self.torque_loss_nm * shaft_rad_s + self.mesh_loss_fraction * out_w.abs()
    }

    /// Output power for an input power `in_w` ≥ the torque loss (inverse of
    /// `in = out + loss_w(out)` for out ≥ 0), W.
    #[inline]
    pub fn output_w(&self, shaft_rad_s: f64, in_w: f64) -> f64 {
        (in_w - self.torque_loss_nm * shaft_rad_s) / (1.0 + self.mesh_loss_fraction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuel::Fuel;
    use crate::vehicle::{DrivelineSpec, DrivenAxle, EngineSpec};

    // Table D-4 (2012 Chrysler 300): the target engine speeds follow from
    // S_min 1050, S_max 6400, ΔH 1600, ΔL 100 with the Table D-3 formulas.
    #[test]
    fn table_d4_target_engine_speeds() {
        let down0 = [600.0, 600.0, 950.0, 950.0, 850.0, 850.0, 550.0];
        let down100 = [2720.0, 2880.0, 4800.0, 4800.0, 4800.0, 3520.0, 1200.0];
        let up0_post = [893.0, 893.0, 1050.0, 1050.0, 945.0, 914.0, 630.0];
        let up100 = [4544.0, 4544.0, 6400.0, 6400.0, 6272.0, 4544.0, 1600.0];
        let (s_min, s_max, dh, dl) = (1050.0, 6400.0, 1600.0, 100.0);
        for g in 1..8 {
            let r = EIGHT_SPEED[g];
            assert!((s_min - r.down_l * dl - down0[g - 1]).abs() < 0.5);
            assert!((s_max - r.down_h * dh - down100[g - 1]).abs() < 0.5);
        }
        for g in 0..7 {
            let r = EIGHT_SPEED[g];
            assert!((r.up_min * s_min - up0_post[g]).abs() < 1.0, "gear {g}");
            assert!((r.up_max * s_max - up100[g]).abs() < 0.5);
        }
    }

    #[test]
    fn normal_is_eq_3_59() {
        for k in 0..=200 {
            let t = k as f64 * 0.5;
            let eq = ((t / 10.0 - 5.0).tanh() + 1.0) / 2.0;
            assert!((normal(t) - eq).abs() < 1e-15, "{t}: {} vs {eq}", normal(t));
        }
    }

    /// The `gearing` sub-model: the default form sets the top ratio from the
    /// Test Car List's N/V, the lower gears and the thesis form untouched.
    #[test]
    fn gearing_sets_the_top_ratio_from_n_per_v() {
        let e = Engine::from_spec("t", &EngineSpec { displacement_l: 1.3, fuel: Fuel::Gasoline, max_torque_nm: Some(119.0), max_speed_rpm: None, lug_speed_rpm: None, idle_speed_rpm: None, idle_power_kw: None, decel_power_kw: None, start_energy_kj: None, eta_thermo: None, fmep0_kpa: None, fmep1_kpa_per_rad_s: None, fmep2_kpa_per_rad_s2: None }).unwrap();
        let d = Driveline::from_spec("t", &DrivelineSpec { driven_axle: DrivenAxle::Fwd, wheel_radius_m: Some(0.304), final_drive: Some(4.2), n_per_v_rpm_per_mph: None, torque_loss_nm: None }, None, Some(119.0), Form::Default).unwrap();
        let gears = vec![4.584, 2.964, 1.912, 1.446, 1.0, 0.746];
        let spec = TransmissionSpec { gear_ratios: gears.clone(), n_per_v_rpm_per_mph: Some(32.5), torque_loss_nm: None, delta_h_rpm: None, delta_l_rpm: None };
        let t = Transmission::from_spec("t", &spec, &e, &d, Form::Default, Form::Default).unwrap();
        assert!((t.gear_ratios[5] * d.n_per_v_rpm_per_mph - 32.5).abs() < 1e-9, "{}", t.gear_ratios[5]);
        assert_eq!(t.gear_ratios[..5], gears[..5]);
        // The top gear's shift speeds move with its ratio (the schedule is in engine speed).
        let old = Transmission::from_spec("t", &spec, &e, &d, Form::Default, Form::Thesis).unwrap();
        assert_eq!(old.gear_ratios, gears);
        assert!(t.shifts[4].up_low_mps > old.shifts[4].up_low_mps);
        assert_eq!(t.shifts[3], old.shifts[3]);
        let none = TransmissionSpec { n_per_v_rpm_per_mph: None, ..spec.clone() };
        assert_eq!(Transmission::from_spec("t", &none, &e, &d, Form::Default, Form::Default).unwrap(), old);
        let too_short = TransmissionSpec { n_per_v_rpm_per_mph: Some(60.0), ..spec };
        let err = Transmission::from_spec("t", &too_short, &e, &d, Form::Default, Form::Default).unwrap_err().to_string();
        assert!(err.contains("transmission.n_per_v_rpm_per_mph"), "{err}");
        assert!(Transmission::from_spec("t", &too_short, &e, &d, Form::Default, Form::Thesis).is_ok());
    }

    #[test]
    fn shifting_is_monotonic_in_speed() {
        let e = Engine::from_spec("t", &EngineSpec { displacement_l: 5.3, fuel: Fuel::E85, max_torque_nm: Some(506.0), max_speed_rpm: Some(5800.0), lug_speed_rpm: None, idle_speed_rpm: None, idle_power_kw: None, decel_power_kw: None, start_energy_kj: None, eta_thermo: None, fmep0_kpa: None, fmep1_kpa_per_rad_s: None, fmep2_kpa_per_rad_s2: None }).unwrap();
        let d = Driveline::from_spec("t", &DrivelineSpec { driven_axle: DrivenAxle::Rwd, wheel_radius_m: Some(0.34), final_drive: Some(3.27), n_per_v_rpm_per_mph: None, torque_loss_nm: None }, None, Some(506.0), Form::Thesis).unwrap();
        let t = Transmission::from_spec("t", &TransmissionSpec { gear_ratios: vec![4.56, 2.97, 2.08, 1.69, 1.27, 1.0, 0.85, 0.65], n_per_v_rpm_per_mph: None, torque_loss_nm: None, delta_h_rpm: None, delta_l_rpm: None }, &e, &d, Form::Thesis, Form::Thesis).unwrap();
        assert!((t.torque_loss_nm - 16.2).abs() < 0.05); // Table 3-8
        let mut g = 0;
        for k in 0..40 {
            let v = k as f64;
            g = t.select_gear(g, v, |_| 20.0);
            assert!(g < 8);
        }
        assert!(g >= 5, "at 39 m/s and light throttle expect a high gear, got {}", g + 1);
    }
}

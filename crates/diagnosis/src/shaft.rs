//! The split at the motor shaft: when a BEV's log has its motor torque,
//! the gap is cut in two where the road ends and the powertrain begins.
//!
//! - **Road side**: the measured mechanical power at the motor shaft (the
//!   logged torque × the motor speed from the measured speed, Eq 3-24)
//!   against the model's (`Step::motor_mech_w`, from the glider's road
//!   load, inertia and grade through the driveline and regen split). Road
//!   load, mass, wind, tyres, the driveline and the regen fraction act here.
//! - **Powertrain side**: the measured battery terminal energy against the
//!   model's electric side driven by the *measured* shaft power: motor and
//!   inverter losses (Eq 3-38) and accessories (3.3.3). Whatever the road
//!   did is in the torque, so an accessory load or a motor map is fitted
//!   without the road's uncertainty (wind, wet or cold tyres), which on a
//!   whole-gap fit is as large as a heater.
//!
//! Each side is diagnosed with the same candidates, folds and penalty as
//! the whole gap (`super::select`). The two parts of the battery gap add up
//! exactly: measured − model = (measured − model on the measured shaft
//! power) + (model on the measured shaft power − model).
//!
//! The thesis compares only whole-cycle energies (Ch. 4); the split is
//! ours. The motor speed comes from the vehicle speed (no wheel slip), and
//! the logged torque is taken as the motor's shaft torque as it is (a CAN
//! torque is the inverter's estimate, not a torque-meter reading).

use serde::Serialize;

use super::effects::EffectKind;
use super::fit::{self, Observer};
use super::trip::{cumulative, Channel, TripData};
use super::{effect_reports, gap_pct, select, Adjusted, EffectReport, Selection};
use crate::effects::Verdict;
use crate::io::measured::MeasuredTrip;
use crate::vehicle::{PowertrainKind, Vehicle};

/// How many of each side's candidates the report lists.
pub const SIDE_EFFECTS_LISTED: usize = 6;

/// One side of the split.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShaftSide {
    /// What is compared: "motor shaft energy" or "battery terminal energy".
    pub compared: String,
    pub measured_kj: f64,
    pub simulated_kj: f64,
    pub gap_before_pct: f64,
    /// On held-out windows with the side's verdict, %.
    pub gap_after_pct: f64,
    pub verdict: Verdict,
    pub verdict_effects: Vec<EffectKind>,
    /// The fitted magnitudes of the side's verdict (its chosen candidate).
    pub verdict_params: Vec<super::ParamReport>,
    pub verdict_reason: String,
    pub verdict_ties: Vec<EffectKind>,
    pub noise_band_pct: f64,
    /// Candidates, best first (the first [`SIDE_EFFECTS_LISTED`]).
    pub effects: Vec<EffectReport>,
}

/// The gap split at the motor shaft.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShaftSplit {
    pub road: ShaftSide,
    pub powertrain: ShaftSide,
    /// The battery energy of the model driven by the measured shaft power, kJ.
    pub battery_on_measured_shaft_kj: f64,
    /// The parts of the battery gap (measured − model), kJ: the road's
    /// (model on the measured shaft power − model) and the powertrain's
    /// (measured − model on the measured shaft power); they sum to the gap.
    pub road_part_kj: f64,
    pub powertrain_part_kj: f64,
}

/// Measured power at the motor shaft at every raw sample of the trip, W;
/// None unless the vehicle is a BEV (its motor turns with the wheels through
/// the final drive only) and the log has a motor torque.
pub fn measured_shaft_w(trip: &MeasuredTrip, v: &Vehicle) -> Option<Vec<f64>> {
    if v.kind != PowertrainKind::Bev || v.motor.is_none() {
        return None;
    }
    let tq = trip.motor_torque_nm.as_ref()?;
    Some(tq.iter().zip(&trip.speed_mps).map(|(t, s)| t * v.driveline.shaft_speed_rad_s(*s)).collect())
}

/// The powertrain side's observer: the battery windows of the trip, the
/// model's electric side driven by the logged torque at the measured speed.
pub struct OnMeasuredShaft<'a> {
    pub data: &'a TripData,
    torque_nm: Vec<f64>,
    motor_rad_s: Vec<f64>,
    /// With [`OnMeasuredShaft::with_road`]: the road side on the model and
    /// the vehicle and shaft windows it is diagnosed from.
    road: Option<RoadBehind>,
}

/// A road effect the battery shows but the logged torque does not: the
/// model's change of the shaft energy per window for the candidate, taken
/// to the battery through the motor (÷ η driving, × η recovering).
struct RoadBehind {
    road: TripData,
    base: Vehicle,
    base_post: Vec<(EffectKind, f64)>,
    base_windows_j: Vec<f64>,
}

/// The motor and inverter efficiency a road change behind the shaft passes
/// through (Table 3-4's standard motor is 0.85–0.95 over the urban map).
pub const ROAD_BEHIND_MOTOR_ETA: f64 = 0.9;

/// The parts of a vehicle a road candidate changes.
fn road_key(v: &Vehicle) -> [f64; 6] {
    let g = &v.glider;
    [g.mass_kg, g.cda_m2, g.headwind_mps, g.crr0, g.crr1_s_per_m, v.regen.as_ref().map_or(0.0, |r| r.fraction)]
}

impl<'a> OnMeasuredShaft<'a> {
    pub fn new(data: &'a TripData, trip: &MeasuredTrip, v: &Vehicle) -> Option<OnMeasuredShaft<'a>> {
        measured_shaft_w(trip, v)?;
        let tq = trip.motor_torque_nm.clone()?;
        let w = trip.speed_mps.iter().map(|s| v.driveline.shaft_speed_rad_s(*s)).collect();
        Some(OnMeasuredShaft { data, torque_nm: tq, motor_rad_s: w, road: None })
    }

    /// Road candidates act behind the shaft too: a payload, a wind or tyres
    /// that the battery shows while the logged torque does not (a torque
    /// estimated from the motor's map or the pedal, a log edited on the
    /// battery channel alone) are fitted there by their road pattern —
    /// driving and braking, speed and grade — which an accessory load
    /// (constant, standstill included) and the motor's losses do not
    /// follow.
    pub fn with_road(mut self, road: &TripData, adj: &Adjusted) -> OnMeasuredShaft<'a> {
        let base_windows_j = road.simulate(&adj.vehicle, &adj.post);
        self.road = Some(RoadBehind { road: road.clone(), base: adj.vehicle.clone(), base_post: adj.post.clone(), base_windows_j });
        self
    }
}

impl Observer for OnMeasuredShaft<'_> {
    fn measured(&self) -> &[f64] {
        &self.data.measured_j
    }
    fn fold(&self) -> &[usize] {
        &self.data.fold
    }
    fn n_folds(&self) -> usize {
        self.data.n_folds()
    }
    fn weight(&self) -> &[f64] {
        &self.data.weight
    }
    /// Battery terminal power = shaft power + motor loss (Eq 3-38, at the
    /// logged torque) + accessories (3.3.4): what `powertrain::electric_side`
    /// adds on the way to the battery.
    fn simulate(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> Vec<f64> {
        let Some(m) = &v.motor else { return vec![0.0; self.data.measured_j.len()] };
        let p: Vec<f64> = self.torque_nm.iter().zip(&self.motor_rad_s).map(|(t, w)| t * w + m.loss_w(*t, *w) + v.accessory_w + v.extra_accessory_w).collect();
        let t = &self.data.cum_t_s;
        let c = cumulative(t, &p);
        let mut windows = crate::io::window_differences(t, &c, &self.data.edges_s);
        if let Some(r) = self.road.as_ref().filter(|r| road_key(v) != road_key(&r.base) || post != r.base_post.as_slice()) {
            let d: Vec<f64> = r.road.simulate(v, post).iter().zip(&r.base_windows_j).map(|(a, b)| a - b).collect();
            // Only road energy the torque missed shows here: a road that
            // takes less than the torque says is the motor's losses
            // over-read (a calibration constant), not a trip's effect.
            if d.iter().sum::<f64>() > 0.0 {
                for (w, d) in windows.iter_mut().zip(d) {
                    *w += if d > 0.0 { d / ROAD_BEHIND_MOTOR_ETA } else { d * ROAD_BEHIND_MOTOR_ETA };
                }
            }
        }
        windows
    }
}

fn side(obs: &dyn Observer, adj: &Adjusted, compared: &str) -> (ShaftSide, Selection) {
    let sel = select(obs, adj, 0.0);
    let reports = effect_reports(&sel, obs);
    let m: f64 = obs.measured().iter().sum();
    let s: f64 = sel.baseline.full_sim.iter().sum();
    let after = match sel.chosen {
        Some(i) => gap_pct(m, sel.ranked[i].heldout_sim.iter().sum()),
        None => sel.gap_before_pct,
    };
    let chosen: Vec<EffectKind> = super::chosen_effects(&sel).iter().map(|(e, _)| *e).collect();
    let s_side = ShaftSide {
        compared: compared.to_string(),
        measured_kj: m / 1000.0,
        simulated_kj: s / 1000.0,
        gap_before_pct: sel.gap_before_pct,
        gap_after_pct: after,
        verdict: sel.verdict,
        verdict_effects: chosen,
        verdict_params: sel.chosen.map(|i| sel.ranked[i].params.iter().map(param_report).collect()).unwrap_or_default(),
        verdict_reason: sel.reason.clone(),
        verdict_ties: sel.ties.clone(),
        noise_band_pct: sel.band_pct,
        // Candidates that do not act on this side (an accessory load in
        // front of it; a road effect behind it that would take energy away,
        // `OnMeasuredShaft::with_road`) are left out of its list.
        effects: reports.into_iter().zip(&sel.ranked).filter(|(_, c)| c.full_sim.iter().zip(&sel.baseline.full_sim).any(|(a, b)| (a - b).abs() > 1e-6)).map(|(r, _)| r).take(SIDE_EFFECTS_LISTED).collect(),
    };
    (s_side, sel)
}

/// The split of a trip's gap, with both sides diagnosed, and the chosen
/// models of each side (for the combined verdict); None without a motor
/// torque or for a powertrain other than a BEV.
pub fn split(trip: &MeasuredTrip, data: &TripData, adj: &Adjusted) -> Option<(ShaftSplit, Selection, Selection)> {
    let shaft_w = measured_shaft_w(trip, &adj.vehicle)?;
    if data.channel != Channel::Battery {
        return None;
    }
    let battery_model_kj = plain(data).simulate(&adj.vehicle, &adj.post).iter().sum::<f64>() / 1000.0;
    let road_data = data.on_channel(Channel::MotorShaft, &shaft_w);
    let pt = OnMeasuredShaft::new(data, trip, &adj.vehicle)?.with_road(&road_data, adj);
    // Each side judged against how far one trip strays from another there
    // (wind and road on the road side; loads and losses behind the shaft).
    let floor = |pct: f64| Adjusted { band_floor_pct: pct, ..adj.clone() };
    let bands = adj.side_bands;
    let (road, road_sel) = side(&road_data, &floor(bands.map_or(0.0, |b| b.road_pct)), Channel::MotorShaft.name());
    let (powertrain, pt_sel) = side(&pt, &floor(bands.map_or(0.0, |b| b.powertrain_pct)), Channel::Battery.name());
    let on_shaft_kj = powertrain.simulated_kj;
    let measured_kj = powertrain.measured_kj;
    let split = ShaftSplit { road_part_kj: on_shaft_kj - battery_model_kj, powertrain_part_kj: measured_kj - on_shaft_kj, battery_on_measured_shaft_kj: on_shaft_kj, road, powertrain };
    Some((split, road_sel, pt_sel))
}

/// A trip and its way back compared at the motor shaft (both logs with the
/// torque, a BEV): their road sides fitted together (`super::out_and_back`),
/// on the split's vehicle. A wind, tyres or drag act here; the battery's
/// losses and loads do not.
pub fn out_and_back(out: (&MeasuredTrip, &TripData), back: (&MeasuredTrip, &TripData), adj: &Adjusted) -> Option<super::out_and_back::OutAndBack> {
    if out.1.channel != Channel::Battery || back.1.channel != Channel::Battery {
        return None;
    }
    let road = |(trip, data): (&MeasuredTrip, &TripData)| measured_shaft_w(trip, &adj.vehicle).map(|w| data.on_channel(Channel::MotorShaft, &w));
    Some(super::out_and_back::fit(adj, &road(out)?, &road(back)?))
}

/// The vehicle's constants for the split, fitted on a calibration trip with
/// a motor torque: the motor loss factor and the base accessory load on the
/// powertrain side, jointly (what the car's motor and its always-on loads
/// are, free of the calibration trip's wind and road), and the regen
/// fraction on the road side (how much of the braking the motor takes,
/// which the negative torque shows), then its rolling resistance and aero
/// drag there. None without a torque.
pub fn calibrate(trip: &MeasuredTrip, data: &TripData, base: &Adjusted) -> Option<(Adjusted, Vec<super::ParamReport>)> {
    let shaft_w = measured_shaft_w(trip, &base.vehicle)?;
    let v = &base.vehicle;
    let road_data = data.on_channel(Channel::MotorShaft, &shaft_w);
    let regen = fit::fit_single(&road_data, v, EffectKind::RegenFraction, EffectKind::RegenFraction.bounds(v, 0.0), EffectKind::RegenFraction.neutral(v));
    let mut reports = Vec::new();
    let mut adj = base.clone();
    if EffectKind::RegenFraction.applies(v) {
        adj = adj.with(&regen.effects());
        reports.extend(regen.params.iter().map(param_report));
    }
    // The road load the torque shows, as this car's: rolling resistance and
    // aero drag factors on the coast-down terms, jointly (a CAN torque's
    // scale and the coast-down's own error land here too). Still offered
    // as a trip's effect on top (tyres, wind).
    let v = &adj.vehicle;
    let f = |e: EffectKind| fit::fit_single(&road_data, v, e, e.bounds(v, 0.0), e.neutral(v));
    let road = fit::fit_pair(&road_data, v, &f(EffectKind::RollingResistance), &f(EffectKind::AeroDrag));
    reports.extend(road.params.iter().map(param_report));
    adj = adj.with(&road.effects());
    let pt = OnMeasuredShaft::new(data, trip, &adj.vehicle)?;
    let v = &adj.vehicle;
    let f = |e: EffectKind| fit::fit_single(&pt, v, e, e.bounds(v, 0.0), e.neutral(v));
    let pair = fit::fit_pair(&pt, v, &f(EffectKind::MotorEfficiency), &f(EffectKind::AccessoryPower));
    reports.extend(pair.params.iter().map(param_report));
    adj = adj.with(&pair.effects());
    if !adj.fixed.contains(&EffectKind::MotorEfficiency) {
        adj.fixed.push(EffectKind::MotorEfficiency);
    }
    Some((adj, reports))
}

/// Leave-one-trip-out on a calibration of at least three trips joined
/// (`MeasuredTrip::parts`): the split calibrated on all trips but one
/// (`calibrate`), and the gap of the one left out on each side. Their root
/// mean square times Student's t (a 95 % interval for one more trip from
/// so few) is how far a trip of this car strays from what the others teach
/// on that side — wind and road wetness on the road side,
/// loads and losses behind the shaft — which a trip's own blocks cannot
/// show (the 5-minute blocks of one trip share its weather). None with
/// fewer trips or without a torque.
pub fn between_trip_bands(trip: &MeasuredTrip, v: &Vehicle) -> Option<super::SideBands> {
    let parts = trip.split_parts();
    if parts.len() < MIN_TRIPS_FOR_BANDS {
        return None;
    }
    let (mut road, mut pt) = (Vec::new(), Vec::new());
    for k in 0..parts.len() {
        let others: Vec<MeasuredTrip> = parts.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, t)| t.clone()).collect();
        let joined = MeasuredTrip::join(&others).ok()?;
        let data = TripData::new(&joined, v).ok()?;
        let (adj, _) = calibrate(&joined, &data, &Adjusted::new(v))?;
        let held = TripData::new(&parts[k], v).ok()?;
        let road_data = held.on_channel(Channel::MotorShaft, &measured_shaft_w(&parts[k], &adj.vehicle)?);
        let on_shaft = OnMeasuredShaft::new(&held, &parts[k], &adj.vehicle)?;
        let gap = |obs: &dyn Observer| gap_pct(obs.measured().iter().sum(), obs.simulate(&adj.vehicle, &adj.post).iter().sum());
        road.push(gap(&road_data));
        pt.push(gap(&on_shaft));
    }
    let band = |g: &[f64]| (super::student_t975(g.len() - 1) * (g.iter().map(|x| x * x).sum::<f64>() / g.len() as f64).sqrt()).clamp(super::NOISE_GAP_PCT, MAX_SIDE_BAND_PCT);
    Some(super::SideBands { road_pct: band(&road), powertrain_pct: band(&pt), trips: parts.len() })
}

/// Fewest calibration trips to measure a between-trip band from.
pub const MIN_TRIPS_FOR_BANDS: usize = 3;
/// A between-trip band wider than this says the trips are not of one car
/// on comparable days; it is capped, %.
pub const MAX_SIDE_BAND_PCT: f64 = 40.0;

pub(crate) fn param_report(p: &fit::Param) -> super::ParamReport {
    super::ParamReport { name: p.effect.name().into(), magnitude: p.value, unit: p.effect.unit().into(), uncertainty: p.uncertainty, at_bound: p.at_bound }
}

/// The trip without a calibration's terms (the split's vehicle has its own
/// constants, `calibrate`).
pub(super) fn plain(data: &TripData) -> TripData {
    TripData { discrepancy: None, drift: None, ..data.clone() }
}

/// The verdict both sides give together.
pub struct Combined {
    pub verdict: Verdict,
    pub effects: Vec<EffectKind>,
    pub params: Vec<super::ParamReport>,
    pub reason: String,
    pub ties: Vec<EffectKind>,
    /// Battery energy per window of the whole model with both sides'
    /// effects, each window's from the values fitted without its fold, J.
    pub heldout_sim: Vec<f64>,
    /// The effects with their values fitted on all windows (on the split's
    /// vehicle), for the validation trip.
    pub effects_all: Vec<(EffectKind, f64)>,
    /// Battery energy per step of that model with them (all windows), and
    /// held out (each step from the values fitted without its window's
    /// fold), J: for the shares.
    pub steps_all: Vec<f64>,
    pub steps_heldout: Vec<f64>,
}

/// The verdict when the powertrain side chose an effect: behind the shaft
/// the log measures the powertrain itself (the torque has whatever the road
/// did), so an accessory load or a motor map found there is the verdict.
/// An effect the road side chose comes second (its part of the gap is in
/// front of the shaft) and is in the held-out gap, but never the verdict:
/// in front of the shaft the whole-gap fit, with its calibration's
/// discrepancy term, drift whitening and noise band, tells road effects
/// apart better (docs/decisions.md). None when the powertrain side chose
/// nothing: the whole-gap diagnosis stands.
pub fn combined(data: &TripData, adj: &Adjusted, sp: &ShaftSplit, road: &Selection, pt: &Selection) -> Option<Combined> {
    pt.chosen?;
    let sides: Vec<(&Selection, &ShaftSide)> = [(pt, &sp.powertrain), (road, &sp.road)].into_iter().filter(|(sel, _)| sel.chosen.is_some()).collect();
    let chosen = |sel: &Selection| sel.chosen.map(|i| sel.ranked[i].clone());
    let mut effects = Vec::new();
    let mut params = Vec::new();
    for (sel, side) in &sides {
        effects.extend(side.verdict_effects.iter().cloned());
        params.extend(chosen(sel).map(|c| c.params.iter().map(param_report).collect::<Vec<_>>()).unwrap_or_default());
    }
    // Held out: fold k's windows (and steps) from the whole model with each
    // side's values fitted without fold k; one run per fold and one on all.
    let base = plain(data);
    let run = |eff: &[(EffectKind, f64)]| {
        let a = adj.with(eff);
        base.step_energies(&a.vehicle, &a.post)
    };
    let effects_all: Vec<(EffectKind, f64)> = sides.iter().filter_map(|(sel, _)| chosen(sel)).flat_map(|c| c.effects()).collect();
    let (trace, steps_all) = run(&effects_all);
    let mut heldout = vec![0.0; data.measured_j.len()];
    let mut per_fold = Vec::new();
    for k in 0..data.n_folds() {
        let mut eff: Vec<(EffectKind, f64)> = Vec::new();
        for c in sides.iter().filter_map(|(sel, _)| chosen(sel)) {
            let vals = c.fold_values.get(k).cloned().unwrap_or_else(|| c.params.iter().map(|p| p.value).collect());
            eff.extend(c.params.iter().map(|p| p.effect).zip(vals));
        }
        let (tr, e) = run(&eff);
        let sim = base.windows_from_steps(&tr, &e);
        for (i, f) in data.fold.iter().enumerate() {
            if *f == k {
                heldout[i] = sim.get(i).copied().unwrap_or(0.0);
            }
        }
        per_fold.push(e);
    }
    let steps_heldout = super::by_window_fold(data, &trace, &per_fold);
    let part = |name: &str, kj: f64, side: &ShaftSide| format!("{name} {kj:+.0} kJ ({}: {})", side.verdict, side.verdict_reason);
    let reason = format!(
        "split at the motor shaft (the log's torque): {}; {}",
        part("powertrain side", sp.powertrain_part_kj, &sp.powertrain),
        part("road side", sp.road_part_kj, &sp.road)
    );
    Some(Combined { verdict: sp.powertrain.verdict, effects, params, reason, ties: sp.powertrain.verdict_ties.clone(), heldout_sim: heldout, effects_all, steps_all, steps_heldout })
}

//! A measured trip as the diagnosis sees it: the route the model drives (the
//! measured speed and grade, at 1 Hz), the measured energy channel, and the
//! time windows both are compared in.

use super::effects::EffectKind;
use super::fit::Observer;
use crate::balance::Case;
use crate::error::{Error, Result};
use crate::io::measured::{FuelChannel, MeasuredTrip};
use crate::route::Route;
use crate::sim::{simulate_logged, SimOptions, Step};
use crate::vehicle::{PowertrainKind, Vehicle};

/// Comparison window, s: long enough that sensor lag (≤ 1 s) and the
/// model's 1 Hz steps do not matter, short enough that a braking event or a
/// stop is its own window, which is what separates the effects' signatures.
pub const WINDOW_S: f64 = 10.0;
/// Windows are dealt to folds in blocks of this many (60 s), so a fold is
/// spread over the whole trip and neighbouring, correlated windows mostly
/// share a fold.
pub const BLOCK_WINDOWS: usize = 6;
/// Folds of the cross-validation.
pub const N_FOLDS: usize = 3;
/// Grade from elevation: least-squares slope over this distance, m (the TU
/// Munich elevation steps in whole metres).
pub const GRADE_WINDOW_M: f64 = 150.0;
/// Spread of a window's measured − model energy, for the fit's weights
/// (1/variance): FLOOR_SIGMA × the mean window energy, the same for every
/// window. A weight relative to each window's energy favours the low-power
/// windows, and a calibration then leaves the trip's net energy unmatched
/// (docs/decisions.md).
pub const FLOOR_SIGMA: f64 = 0.1;
/// Longest gap between two samples the diagnosis bridges, s: over a longer
/// one the log is not continuous (speed would be interpolated across it).
pub const MAX_SAMPLE_GAP_S: f64 = 60.0;
/// Longest trip, s (a day; 8,640 windows).
pub const MAX_TRIP_S: f64 = 86_400.0;
/// Speeds below this are standstill (sensor noise at rest), m/s.
pub const STANDSTILL_MPS: f64 = 0.1;

/// Quantities of the model's own 1 Hz trace a calibration's discrepancy
/// term is linear in (see [`Discrepancy`]), by their index in a feature row.
pub mod feature {
    /// 1 (a constant power).
    pub const CONSTANT: usize = 0;
    /// Mean speed u, u², u³ (capped at the calibration's top speed).
    pub const SPEED: usize = 1;
    pub const SPEED2: usize = 2;
    pub const SPEED3: usize = 3;
    /// Flat-road tractive power: its positive part, its negative part, and
    /// the positive part squared (capped), /10⁴.
    pub const POSITIVE_POWER: usize = 4;
    pub const NEGATIVE_POWER: usize = 5;
    pub const POSITIVE_POWER2: usize = 6;
    /// Changes per second of the channel's power, the positive power and
    /// the acceleration (a lag the model does not have).
    pub const D_CHANNEL: usize = 7;
    pub const D_POSITIVE_POWER: usize = 8;
    pub const D_ACCEL: usize = 9;
    /// Inertial power speeding up and slowing down (a·u), and braking (0/1).
    pub const ACCEL_POWER: usize = 10;
    pub const DECEL_POWER: usize = 11;
    pub const BRAKING: usize = 12;
    /// At a standstill (0/1).
    pub const IDLE: usize = 13;
}
pub const DISCREPANCY_FEATURES: usize = 14;
/// The discrepancy's groups of terms: steady (speed, flat-road power and
/// standstill), delay (changes per second), transient (inertial power,
/// braking); the combinations a calibration chooses from.
use feature::*;
const STEADY: &[usize] = &[CONSTANT, SPEED, SPEED2, SPEED3, POSITIVE_POWER, NEGATIVE_POWER, POSITIVE_POWER2, IDLE];
const DELAY: &[usize] = &[D_CHANNEL, D_POSITIVE_POWER, D_ACCEL];
const TRANSIENT: &[usize] = &[ACCEL_POWER, DECEL_POWER, BRAKING];
pub const DISCREPANCY_GROUPS: [&[&[usize]]; 4] = [&[STEADY], &[STEADY, DELAY], &[STEADY, TRANSIENT], &[STEADY, DELAY, TRANSIENT]];

/// What a calibrated model still misses on its calibration trip, as a power
/// linear in quantities of the model's own trace:
/// - a constant, v, v², v³: speed-dependent losses the motor/engine
///   coefficients and the coast-down split do not follow;
/// - a standstill indicator: what the car draws at rest apart from that
///   constant (an automatic's converter drag in Drive, another idle speed or
///   load than the thesis' 0.8 kW at 600 rpm, 3.3.7.4), which the accessory
///   load fitted on the whole drive would otherwise also run at rest;
/// - the positive and negative power to move the car on the flat, and the
///   square of the positive one: load-dependent losses;
/// - the change per second of the model's channel power and of its positive
///   flat-road power, and of its acceleration: a real powertrain follows a
///   change of demand with a delay (driver, engine and converter inertia,
///   the sensor's own lag), which the backward model's 1 Hz steps do not
///   have; summed over a window it is the delay × the change of power
///   across it;
/// - the inertial power a⁺·v and a⁻·v (per kg) and a braking indicator:
///   what the powertrain does in transients and in overrun that the
///   steady-state maps miss (overrun fuel, converter slip).
///
/// The flat-road power leaves the grade out on purpose: a calibration drive
/// is flat, and the grade there is only elevation noise, which a
/// grade-dependent term would learn to cancel (and then cancel real hills).
/// Fitted once, on the calibration trip, and added to the model for every
/// candidate of every later diagnosis: a property of the car and the model,
/// not of a trip. The terms that depend on the model's power follow every
/// candidate (a candidate changes the trace they are computed from); the
/// kinematic ones (speed, acceleration) are the same for all.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Discrepancy {
    /// Coefficient of each feature (power per unit of the feature).
    pub beta: [f64; DISCREPANCY_FEATURES],
    /// The calibration trip's highest speed, m/s, and positive flat-road
    /// power, W: the speed polynomial and the power's square are evaluated
    /// at no more than these (never extrapolated beyond what was fitted).
    #[serde(with = "unlimited")]
    pub speed_max_mps: f64,
    #[serde(with = "unlimited")]
    pub pos_max_w: f64,
}

/// A limit that may be +∞ (a closing constant has none), as `null` in JSON,
/// which has no infinity.
mod unlimited {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_infinite() && *x > 0.0 {
            s.serialize_none()
        } else {
            s.serialize_some(x)
        }
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}

/// Fuel energy a joule of a PHEV's battery terminal energy is counted as,
/// when both are logged. A wheel joule costs about 1/0.31 J of fuel by the
/// engine (η_thermo 0.43, Table 3-10, less part-load friction and the
/// transmission) and 1/0.87 J of battery energy by the motor, so weighted by
/// their ratio, 0.87/0.31 ≈ 3 (the ECMS equivalence factor's reasoning), the
/// compared energy hardly moves when the hybrid control (3.4) shifts a step
/// from one machine to the other (figures: docs/diagnosis.md).
pub const PHEV_BATTERY_FUEL_EQUIVALENT: f64 = 3.0;

/// A PHEV's fuel and battery power as one fuel-equivalent power, W.
fn fuel_equivalent_w(fuel_w: f64, battery_w: f64) -> f64 {
    fuel_w + PHEV_BATTERY_FUEL_EQUIVALENT * battery_w
}

fn channel_w(s: &Step, channel: Channel) -> f64 {
    match channel {
        Channel::Battery => s.battery_terminal_w,
        Channel::Fuel => s.fuel_w,
        Channel::FuelAndBattery => fuel_equivalent_w(s.fuel_w, s.battery_terminal_w),
        Channel::MotorShaft => s.motor_mech_w,
    }
}

/// The discrepancy features of every step of a trace (powers or
/// per-second quantities; multiply by dt for energies).
pub fn trace_features(v: &Vehicle, trace: &[Step], channel: Channel) -> Vec<[f64; DISCREPANCY_FEATURES]> {
    trace_features_within(v, trace, channel, f64::INFINITY, f64::INFINITY)
}

/// [`trace_features`] with the speed polynomial taken at no more than
/// `speed_max_mps` and the flat-road power's square at no more than
/// `pos_max_w`.
pub fn trace_features_within(v: &Vehicle, trace: &[Step], channel: Channel, speed_max_mps: f64, pos_max_w: f64) -> Vec<[f64; DISCREPANCY_FEATURES]> {
    let flat_pos = |s: &Step| {
        let u = 0.5 * (s.speed_start_mps + s.speed_end_mps);
        let g = s.grade_pct / 100.0;
        let grade_w = v.glider.mass_kg * v.glider.gravity_mps2 * g / (1.0 + g * g).sqrt() * u;
        (u, s.tractive_w - grade_w)
    };
    let mut out = Vec::with_capacity(trace.len());
    // The previous step's positive flat-road power, channel power and
    // acceleration (the first step's own for the first).
    let mut prev: Option<(f64, f64, f64)> = None;
    for s in trace {
        let (u, p) = flat_pos(s);
        let pos = p.max(0.0);
        let chan = channel_w(s, channel);
        let (pos_prev, chan_prev, accel_prev) = prev.unwrap_or((pos, chan, s.accel_mps2));
        prev = Some((pos, chan, s.accel_mps2));
        let dt = s.dt_s.max(1e-9);
        let d_channel = (chan - chan_prev) / dt;
        let d_pos = (pos - pos_prev) / dt;
        let d_accel = (s.accel_mps2 - accel_prev) / dt;
        let a = s.accel_mps2;
        let braking = if s.case == Case::Brake { 1.0 } else { 0.0 };
        let idle = if s.case == Case::Idle { 1.0 } else { 0.0 };
        let uc = u.min(speed_max_mps);
        let pc = pos.min(pos_max_w);
        let mut f = [0.0; DISCREPANCY_FEATURES];
        f[CONSTANT] = 1.0;
        (f[SPEED], f[SPEED2], f[SPEED3]) = (uc, uc * uc, uc * uc * uc);
        (f[POSITIVE_POWER], f[NEGATIVE_POWER], f[POSITIVE_POWER2]) = (pos, p.min(0.0), pc * pc / 1.0e4);
        (f[D_CHANNEL], f[D_POSITIVE_POWER], f[D_ACCEL]) = (d_channel, d_pos, d_accel);
        (f[ACCEL_POWER], f[DECEL_POWER], f[BRAKING]) = (a.max(0.0) * u, a.min(0.0) * u, braking);
        f[IDLE] = idle;
        out.push(f);
    }
    out
}

impl Discrepancy {
    /// The term's power when it is a constant alone (the calibration's
    /// closing power), W; None when it has other terms.
    pub fn constant_w(&self) -> Option<f64> {
        self.beta[feature::CONSTANT + 1..].iter().all(|b| *b == 0.0).then_some(self.beta[feature::CONSTANT])
    }

    /// The term's energy per step of a trace, J.
    pub fn energies_j(&self, v: &Vehicle, trace: &[Step], channel: Channel) -> Vec<f64> {
        trace_features_within(v, trace, channel, self.speed_max_mps, self.pos_max_w).iter().zip(trace).map(|(f, s)| f.iter().zip(&self.beta).map(|(x, b)| x * b).sum::<f64>() * s.dt_s).collect()
    }
}

/// Which measured energy the model is compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Battery terminal energy (discharge positive): BEV, PHEV.
    Battery,
    /// Fuel chemical energy: conventional, PHEV.
    Fuel,
    /// Both, as fuel-equivalent energy: fuel + [`PHEV_BATTERY_FUEL_EQUIVALENT`]
    /// × battery (a PHEV with both logged).
    FuelAndBattery,
    /// Mechanical power at the motor shaft (a logged motor torque × the
    /// motor speed): the road's side of the split (`super::shaft`).
    MotorShaft,
}

impl Channel {
    pub fn name(self) -> &'static str {
        match self {
            Channel::Battery => "battery terminal energy",
            Channel::Fuel => "fuel energy",
            Channel::FuelAndBattery => "fuel-equivalent energy (fuel + 3 × battery terminal energy)",
            Channel::MotorShaft => "motor shaft energy",
        }
    }
}

/// The measured trip prepared for the model.
#[derive(Debug, Clone)]
pub struct TripData {
    pub name: String,
    pub route: Route,
    pub channel: Channel,
    /// Window edges, s (the last is the end of the trip).
    pub edges_s: Vec<f64>,
    /// Measured energy per window, J.
    pub measured_j: Vec<f64>,
    pub fold: Vec<usize>,
    pub weight: Vec<f64>,
    /// Cumulative measured energy at the raw samples, J, and their times.
    pub cum_t_s: Vec<f64>,
    pub cum_j: Vec<f64>,
    pub notes: Vec<String>,
    pub mean_ambient_c: Option<f64>,
    /// A calibration's discrepancy term, added to the model's energy.
    pub discrepancy: Option<Discrepancy>,
    /// The log's engine speed, which a conventional car's engine is run at
    /// (`sim::simulate_logged`); None without one, or for other powertrains.
    pub engine_speed: Option<crate::sim::EngineSpeedLog>,
    /// A calibration's elevation-drift noise model, which the fits whiten for.
    pub drift: Option<super::noise::DriftNoise>,
}

/// A fuel channel as chemical power, W, with the vehicle's fuel (Table 3-11:
/// lower heating value and density); None if the vehicle has no engine.
pub fn fuel_power_w(f: &FuelChannel, v: &Vehicle) -> Option<Vec<f64>> {
    let p = v.fuel()?.properties();
    let j_per_g = p.lhv_kwh_per_kg * 3.6e6 / 1000.0;
    Some(match f {
        FuelChannel::PowerW(w) => w.clone(),
        FuelChannel::MassGps(g) => g.iter().map(|x| x * j_per_g).collect(),
        FuelChannel::VolumeCcps(c) => {
            let g_per_cc = p.density_kg_per_gal / crate::units::L_PER_GAL;
            c.iter().map(|x| x * g_per_cc * j_per_g).collect()
        }
    })
}

/// Power of the measured channel at every raw sample, W.
fn measured_power(trip: &MeasuredTrip, v: &Vehicle) -> Result<(Channel, Vec<f64>, Vec<String>)> {
    let mut notes = Vec::new();
    let batt = trip.battery_power_w.clone();
    let fuel = trip.fuel.as_ref().and_then(|f| fuel_power_w(f, v));
    let ctx = trip.file.as_str();
    match v.kind {
        PowertrainKind::Bev => match batt {
            Some(b) => Ok((Channel::Battery, b, notes)),
            None => Err(Error::input(ctx, "a BEV's trip needs a battery channel (battery_power_kw, or battery_voltage_v with battery_current_a)")),
        },
        PowertrainKind::Conventional => match fuel {
            Some(f) => Ok((Channel::Fuel, f, notes)),
            None => Err(Error::input(ctx, "a conventional vehicle's trip needs a fuel channel (fuel_rate_gps, fuel_rate_ccps or fuel_power_kw)")),
        },
        PowertrainKind::Phev => match (fuel, batt) {
            (Some(f), Some(b)) => {
                notes.push(format!("fuel and battery are compared as fuel-equivalent energy, fuel + {PHEV_BATTERY_FUEL_EQUIVALENT:.0} × battery terminal energy: a joule from the battery stands for about that much fuel at the wheels, so the share the engine and the motor each deliver (which the thesis' hybrid control decides, 3.4) moves the compared energy little"));
                Ok((Channel::FuelAndBattery, f.iter().zip(&b).map(|(&x, &y)| fuel_equivalent_w(x, y)).collect(), notes))
            }
            (Some(f), None) => {
                notes.push("only fuel was measured: the PHEV's battery energy is not compared, and how the model's hybrid control splits the drive between engine and motor (3.4) then decides the fuel; read the verdict with care (on the PHEV presets' own trips, fuel alone named the effect in 17 of 45 cases, fuel and battery together in 39: docs/diagnosis.md)".into());
                Ok((Channel::Fuel, f, notes))
            }
            (None, Some(b)) => {
                notes.push("only battery energy was measured: the PHEV's fuel is not compared, and how the model's hybrid control splits the drive between engine and motor (3.4) then decides the battery energy; read the verdict with care (on the PHEV presets' own trips, the battery alone named the effect in 21 of 45 cases, fuel and battery together in 39: docs/diagnosis.md)".into());
                Ok((Channel::Battery, b, notes))
            }
            (None, None) => Err(Error::input(ctx, "a PHEV's trip needs a fuel or a battery channel")),
        },
    }
}

/// Each window's weight in the squared error (see [`FLOOR_SIGMA`]).
fn window_weights(measured_j: &[f64]) -> Vec<f64> {
    let mean_abs = measured_j.iter().map(|e: &f64| e.abs()).sum::<f64>() / measured_j.len().max(1) as f64;
    let floor = (FLOOR_SIGMA * mean_abs).max(1.0);
    vec![1.0 / (floor * floor); measured_j.len()]
}

pub use crate::io::{cumulative, interp};

/// Centred means of `y` at whole seconds (a 10 Hz log becomes 1 Hz).
fn to_1hz(t: &[f64], y: &[f64], grid: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(grid.len());
    let mut j = 0;
    for &g in grid {
        while j < t.len() && t[j] < g - 0.5 {
            j += 1;
        }
        let (mut s, mut n) = (0.0, 0usize);
        let mut k = j;
        while k < t.len() && t[k] < g + 0.5 {
            s += y[k];
            n += 1;
            k += 1;
        }
        out.push(if n > 0 { s / n as f64 } else { interp(t, y, g) });
    }
    out
}

/// A log's samples are at most [`MAX_SAMPLE_GAP_S`] apart (the diagnosis
/// would interpolate the speed across a longer gap), else an error naming
/// the two samples.
/// The trace the model drives for a measured trip: time from 0 s, speed
/// and grade (from the elevation over [`GRADE_WINDOW_M`]) at 1 Hz (finer
/// logs averaged per second, coarser ones as they are), standstill below
/// [`STANDSTILL_MPS`]. At least 3 samples.
fn driven_trace(trip: &MeasuredTrip) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t0 = trip.time_s[0];
    let t: Vec<f64> = trip.time_s.iter().map(|x| x - t0).collect();
    let t_end = t[t.len() - 1];
    let grade = trip.grade_series_pct(GRADE_WINDOW_M);
    let median_dt = {
        let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        d.sort_by(f64::total_cmp);
        d[d.len() / 2]
    };
    let (rt, rv, rg) = if median_dt < 0.9 {
        let grid: Vec<f64> = (0..=(t_end.floor() as usize)).map(|k| k as f64).collect();
        (grid.clone(), to_1hz(&t, &trip.speed_mps, &grid), to_1hz(&t, &grade, &grid))
    } else {
        (t, trip.speed_mps.clone(), grade)
    };
    let rv: Vec<f64> = rv.into_iter().map(|s| if s < STANDSTILL_MPS { 0.0 } else { s }).collect();
    (rt, rv, rg)
}

/// A measured trip as a route to compare (a logged drive uploaded in the
/// route comparison): the route the diagnosis' model drives for it, so the
/// two views drive the same trace. The energy channels are not needed.
pub fn driven_route(trip: &MeasuredTrip) -> Result<Route> {
    let n = trip.time_s.len();
    if n < 3 {
        return Err(Error::input(&trip.file, format!("a trip log needs at least 3 samples, got {n}")));
    }
    check_gaps(trip)?;
    let (rt, rv, rg) = driven_trace(trip);
    Route::from_cycle(trip.name.clone(), &rt, &rv, Some(&rg))
}

pub fn check_gaps(trip: &MeasuredTrip) -> Result<()> {
    match trip.time_s.windows(2).position(|w| w[1] - w[0] > MAX_SAMPLE_GAP_S) {
        Some(k) => {
            let (a, b) = (trip.time_s[k], trip.time_s[k + 1]);
            Err(Error::input(
                &trip.file,
                format!("samples {} and {} (t = {a} s and {b} s) are {:.0} s apart; the diagnosis needs a continuous log (gaps up to {MAX_SAMPLE_GAP_S:.0} s): split the trip there", k + 1, k + 2, b - a),
            ))
        }
        None => Ok(()),
    }
}

/// Calibration trips as the one trip a calibration fits: each checked for
/// gaps on its own (so an error names its file and its own samples), then
/// joined end to end (`MeasuredTrip::join`).
pub fn join_for_calibration(trips: &[MeasuredTrip]) -> Result<MeasuredTrip> {
    for t in trips {
        check_gaps(t)?;
    }
    MeasuredTrip::join(trips)
}

impl TripData {
    pub fn new(trip: &MeasuredTrip, v: &Vehicle) -> Result<TripData> {
        let ctx = trip.file.as_str();
        let n = trip.time_s.len();
        if n < 3 {
            return Err(Error::input(ctx, format!("a measured trip needs at least 3 samples, got {n}")));
        }
        let t_end = trip.time_s[n - 1] - trip.time_s[0];
        if t_end < 3.0 * WINDOW_S * N_FOLDS as f64 {
            return Err(Error::input(ctx, format!("the trip lasts {t_end:.0} s; the diagnosis needs at least {:.0} s", 3.0 * WINDOW_S * N_FOLDS as f64)));
        }
        if t_end > MAX_TRIP_S {
            return Err(Error::input(ctx, format!("the trip lasts {t_end:.0} s; the diagnosis takes trips of up to {MAX_TRIP_S:.0} s (a day): split it")));
        }
        check_gaps(trip)?;
        let (channel, power, mut notes) = measured_power(trip, v)?;
        notes.extend(trip.notes.iter().cloned());
        let t0 = trip.time_s[0];
        let t: Vec<f64> = trip.time_s.iter().map(|x| x - t0).collect();
        let (rt, rv, rg) = driven_trace(trip);
        let route = Route::from_cycle(trip.name.clone(), &rt, &rv, Some(&rg))?;
        let cum_j = cumulative(&t, &power);
        // Windows over the span the model drives.
        let span = *rt.last().expect("at least 3 samples");
        let nw = ((span / WINDOW_S).floor() as usize).max(1);
        let mut edges_s: Vec<f64> = (0..=nw).map(|k| k as f64 * WINDOW_S).collect();
        if span - edges_s[nw] > 0.5 * WINDOW_S {
            edges_s.push(span);
        } else {
            edges_s[nw] = span;
        }
        let measured_j: Vec<f64> = edges_s.windows(2).map(|w| interp(&t, &cum_j, w[1]) - interp(&t, &cum_j, w[0])).collect();
        let fold = (0..measured_j.len()).map(|w| (w / BLOCK_WINDOWS) % N_FOLDS).collect();
        let weight = window_weights(&measured_j);
        let mean_ambient_c = trip.mean_ambient_c();
        if let Some(t) = mean_ambient_c {
            let (rho, rr) = crate::glider::ambient_factors(t);
            let (lo, hi) = crate::glider::AMBIENT_RANGE_C;
            let clamp = if t < lo || t > hi { format!(" (taken as {:.0} °C: the corrections hold over {lo:.0}…{hi:.0} °C)", t.clamp(lo, hi)) } else { String::new() };
            notes.push(format!(
                "mean ambient {t:.1} °C{clamp}: the model's air density × {rho:.3} and tyre rolling resistance × {rr:.3}, against the road-load coefficients' {:.0} °C",
                crate::glider::ROAD_LOAD_REFERENCE_C
            ));
        } else if let Some(t) = v.glider.ambient_c {
            notes.push(format!("no ambient temperature in the log: the model drives at the vehicle's {t:.1} °C (glider.ambient_c)"));
        }
        let engine_speed = match (&trip.engine_speed_rad_s, v.kind) {
            (None, _) => None,
            (Some(w), PowertrainKind::Conventional) => {
                notes.push("the log's engine speed is used: the model's engine runs at it instead of at the gear of the thesis' shift schedule (3.3.6), so the car's own shifts, converter slip and shift timing are no longer a source of gap".into());
                crate::sim::EngineSpeedLog::new(&t, w)
            }
            (Some(_), PowertrainKind::Phev) => {
                notes.push("the log's engine speed is not used: a PHEV's engine follows the model's own mode and gear choice".into());
                None
            }
            (Some(_), PowertrainKind::Bev) => {
                notes.push("the log's engine speed is not used: the vehicle has no engine".into());
                None
            }
        };
        Ok(TripData { name: trip.name.clone(), route, channel, edges_s, measured_j, fold, weight, cum_t_s: t, cum_j, notes, mean_ambient_c, discrepancy: None, drift: None, engine_speed })
    }

    /// Simulates with the trace; the model's energy of the compared channel
    /// per step, J, with the post effects applied.
    pub fn step_energies(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> (Vec<Step>, Vec<f64>) {
        let opts = SimOptions { soc_initial_pct: None, charge_balance: false, record_trace: true };
        // The road load at the trip's ambient temperature (glider::at_ambient).
        let at_ambient;
        let v = match self.mean_ambient_c {
            Some(t) => {
                let mut w = v.clone();
                w.glider = w.glider.at_ambient(t);
                at_ambient = w;
                &at_ambient
            }
            None => v,
        };
        let trace = match simulate_logged(v, &self.route, &opts, self.engine_speed.as_ref()) {
            Ok(r) => r.trace,
            Err(_) => Vec::new(),
        };
        let mut e: Vec<f64> = Vec::with_capacity(trace.len());
        let mut fuel: Vec<f64> = Vec::with_capacity(trace.len());
        for s in &trace {
            fuel.push(s.fuel_w * s.dt_s);
            e.push(channel_w(s, self.channel) * s.dt_s);
        }
        if let Some(d) = &self.discrepancy {
            for (ek, dk) in e.iter_mut().zip(d.energies_j(v, &trace, self.channel)) {
                *ek += dk;
            }
        }
        if matches!(self.channel, Channel::Fuel | Channel::FuelAndBattery) {
            for &(eff, x) in post {
                match eff {
                    EffectKind::ColdStart if x != 0.0 => {
                        // Extra friction fuel of an engine still warming up, scaled to x kJ in total.
                        let ambient_c = self.mean_ambient_c.or(v.glider.ambient_c).unwrap_or(crate::glider::ROAD_LOAD_REFERENCE_C);
                        let w = super::effects::cold_start_shape(v, &trace, &fuel, ambient_c);
                        let sum: f64 = w.iter().sum();
                        if sum > 0.0 {
                            for (ek, wk) in e.iter_mut().zip(&w) {
                                *ek += x * 1000.0 * wk / sum;
                            }
                        }
                    }
                    EffectKind::FuelCutoff if x != 0.0 => {
                        for ((ek, s), f) in e.iter_mut().zip(&trace).zip(&fuel) {
                            if s.case == Case::Brake {
                                *ek -= x * f;
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
        (trace, e)
    }

    /// The calibration's discrepancy term per step of `trace`, J (the part
    /// of [`Self::step_energies`] it adds; zeros without one).
    pub fn discrepancy_steps_j(&self, v: &Vehicle, trace: &[Step]) -> Vec<f64> {
        match &self.discrepancy {
            Some(d) => d.energies_j(v, trace, self.channel),
            None => vec![0.0; trace.len()],
        }
    }

    /// Energies per window from step energies (each step's energy spread
    /// evenly over its duration).
    pub fn windows_from_steps(&self, trace: &[Step], e: &[f64]) -> Vec<f64> {
        let mut t = Vec::with_capacity(trace.len() + 1);
        let mut c = Vec::with_capacity(trace.len() + 1);
        t.push(0.0);
        c.push(0.0);
        let mut acc = 0.0;
        for (s, ek) in trace.iter().zip(e) {
            acc += ek;
            t.push(s.time_s);
            c.push(acc);
        }
        crate::io::window_differences(&t, &c, &self.edges_s)
    }

    /// The same trip compared on another measured channel (`power_w` at
    /// every raw sample, W): its windows, folds and trace are this trip's,
    /// its weights from its own energies; no calibration terms.
    pub fn on_channel(&self, channel: Channel, power_w: &[f64]) -> TripData {
        let cum_j = cumulative(&self.cum_t_s, power_w);
        let t = &self.cum_t_s;
        let measured_j: Vec<f64> = self.edges_s.windows(2).map(|w| interp(t, &cum_j, w[1]) - interp(t, &cum_j, w[0])).collect();
        let weight = window_weights(&measured_j);
        TripData { channel, measured_j, weight, cum_j, discrepancy: None, drift: None, ..self.clone() }
    }

    /// Measured energy between two times, J.
    pub fn measured_between(&self, a: f64, b: f64) -> f64 {
        interp(&self.cum_t_s, &self.cum_j, b) - interp(&self.cum_t_s, &self.cum_j, a)
    }
}

impl Observer for TripData {
    fn measured(&self) -> &[f64] {
        &self.measured_j
    }
    fn fold(&self) -> &[usize] {
        &self.fold
    }
    fn n_folds(&self) -> usize {
        N_FOLDS
    }
    fn weight(&self) -> &[f64] {
        &self.weight
    }
    fn simulate(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> Vec<f64> {
        let (trace, e) = self.step_energies(v, post);
        self.windows_from_steps(&trace, &e)
    }
    fn noise(&self) -> Option<&super::noise::DriftNoise> {
        self.drift.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{simulate, SimOptions};

    /// The discrepancy's speed polynomial and the power's square are
    /// evaluated at no more than the calibration trip had: beyond it, a
    /// trip gets the term's value at the calibration's edge, not a cubic's
    /// extrapolation.
    #[test]
    fn the_discrepancy_is_not_extrapolated_beyond_its_calibration_trip() {
        let v = Vehicle::from_spec(&ecoroute_model::presets::preset("camry-2018").unwrap().in_form(crate::model::Form::Thesis)).unwrap();
        let route = |mps: f64| Route::from_cycle("steady", &[0.0, 60.0, 600.0, 660.0], &[0.0, mps, mps, 0.0], None).unwrap();
        let trace = |mps: f64| simulate(&v, &route(mps), &SimOptions { record_trace: true, ..Default::default() }).unwrap().trace;
        let mut beta = [0.0; DISCREPANCY_FEATURES];
        beta[feature::SPEED3] = 1.0; // 1 W per (m/s)³
        beta[feature::POSITIVE_POWER2] = 1.0; // 1 W per 10⁴ W² of positive flat-road power
        let d = Discrepancy { beta, speed_max_mps: 20.0, pos_max_w: 15_000.0 };
        let cruise_w = |mps: f64| {
            let t = trace(mps);
            let e = d.energies_j(&v, &t, Channel::Fuel);
            // A step in the middle of the cruise.
            let k = t.iter().position(|s| s.time_s > 300.0).unwrap();
            (e[k] / t[k].dt_s, t[k].tractive_w)
        };
        let (at_20, p_20) = cruise_w(20.0);
        let (at_30, p_30) = cruise_w(30.0);
        assert!(p_20 < 15_000.0 && p_30 > 15_000.0, "cruise powers {p_20:.0} W and {p_30:.0} W");
        let expect_20 = 20f64.powi(3) + p_20 * p_20 / 1e4;
        let expect_30 = 20f64.powi(3) + 15_000f64.powi(2) / 1e4;
        assert!((at_20 - expect_20).abs() < 1e-6 * expect_20, "{at_20} W at 20 m/s, expected {expect_20}");
        assert!((at_30 - expect_30).abs() < 1e-6 * expect_30, "{at_30} W at 30 m/s, expected {expect_30} (the edge's value)");
    }
}

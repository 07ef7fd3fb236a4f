//! Synthetic "measured" trips for testing the sim-to-real gap diagnosis.
//!
//! An independent forward-facing 10 Hz vehicle simulation with its own
//! component physics (driver PI controller, coast-down road load, PMSM loss
//! map, NMC battery with RC branch, Willans-type engine with a coolant
//! temperature state, torque converter and shift schedule, sensor models). It
//! reads only plain data from the crate (a preset's `VehicleSpec` numbers,
//! `units`, `fuel` properties, `Route` for bundled drives); it never calls
//! the model's `glider`, `components`, `powertrain`, `sim` or `balance`, so a
//! trip it generates is not the model's own output. Parameters come from
//! physics and literature (each has its reason where it is defined), never
//! from the model's results.
//!
//! A trip can carry one injected, unmodelled effect ([`Injection`]); the
//! diagnosis gets the CSV and must find it, and [`SynthTrip::truth_magnitude`]
//! says what it should find.

mod battery;
mod car;
mod drive;
mod engine;
pub mod inject;
mod motor;
pub mod rng;
mod sensors;
#[cfg(test)]
mod tests;

pub use car::{Drive, SynthCar};
pub use drive::{Ledger, Sample, DT_S};
pub use sensors::{BEV_HEADER, CONV_HEADER};

use ecoroute_spec::{error, fuel, route, units, vehicle};
use crate::error::{Error, Result};
use crate::route::Route;

/// A target drive: what the "driver" tries to follow.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    pub name: String,
    pub time_s: Vec<f64>,
    pub speed_mps: Vec<f64>,
    /// Grade (%) of the stretch from each sample to the next (a route node's "segment to come").
    pub grade_pct: Vec<f64>,
}

impl Target {
    /// From a bundled route (node form) via `Route::to_time_series`, with its grades.
    pub fn from_route(r: &Route) -> Target {
        let (time_s, speed_mps) = r.to_time_series();
        // to_time_series gives one sample per node and a second one after a node's idle time.
        let mut grade_pct = Vec::with_capacity(time_s.len());
        for n in &r.nodes {
            grade_pct.push(n.grade_pct);
            if n.idle_s > 0.0 {
                grade_pct.push(n.grade_pct);
            }
        }
        debug_assert_eq!(grade_pct.len(), time_s.len());
        grade_pct.resize(time_s.len(), 0.0);
        Target { name: r.name.clone(), time_s, speed_mps, grade_pct }
    }

    /// Distance of each sample from the start (trapezoidal; the route's segments have constant acceleration), m.
    pub fn distances_m(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.time_s.len()];
        for k in 1..x.len() {
            x[k] = x[k - 1] + 0.5 * (self.speed_mps[k - 1] + self.speed_mps[k]) * (self.time_s[k] - self.time_s[k - 1]).max(0.0);
        }
        x
    }

    /// The same drive on rolling hills: elevation `amplitude_m·sin(2π·x/wavelength_m)` added; each
    /// stretch's grade gets the hills' mean slope over it (the elevation difference over its length;
    /// the derivative where the stretch has no length).
    pub fn hilly(&self, amplitude_m: f64, wavelength_m: f64) -> Target {
        let x = self.distances_m();
        let k = 2.0 * std::f64::consts::PI / wavelength_m;
        let h = |x: f64| amplitude_m * (k * x).sin();
        let mut grade_pct = self.grade_pct.clone();
        for i in 0..x.len() {
            let dx = if i + 1 < x.len() { x[i + 1] - x[i] } else { 0.0 };
            let extra = if dx > 1e-9 { (h(x[i + 1]) - h(x[i])) / dx } else { amplitude_m * k * (k * x[i]).cos() };
            grade_pct[i] += 100.0 * extra;
        }
        Target { name: format!("{} on hills ±{amplitude_m} m / {wavelength_m} m", self.name), time_s: self.time_s.clone(), speed_mps: self.speed_mps.clone(), grade_pct }
    }

    pub fn distance_m(&self) -> f64 {
        self.distances_m().last().copied().unwrap_or(0.0)
    }

    /// The same road driven the other way: the samples in reverse order (the
    /// last place first), each stretch's grade of the opposite sign. Its
    /// speeds are the outward drive's backwards (a stop's deceleration
    /// becomes a start's acceleration), so it is the way back of a road, not
    /// a repeat of a cycle.
    pub fn reversed(&self) -> Target {
        let n = self.time_s.len();
        let end = self.time_s.last().copied().unwrap_or(0.0);
        let time_s = self.time_s.iter().rev().map(|t| end - t).collect();
        let speed_mps = self.speed_mps.iter().rev().copied().collect();
        // Stretch i → i+1 of the way back is stretch n−2−i → n−1−i out.
        let grade_pct = (0..n).map(|i| -self.grade_pct[(n.saturating_sub(2)).saturating_sub(i)]).collect();
        Target { name: format!("{}, driven back", self.name), time_s, speed_mps, grade_pct }
    }
}

/// One unmodelled effect injected into a synthetic trip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Injection {
    None,
    /// Extra constant electrical (BEV, on the HV bus) / engine accessory (conventional, mechanical) load, W.
    AccessoryPower { watts: f64 },
    /// Payload, kg (adds to the mass and, ∝ weight, to the coast-down A part).
    Mass { kg: f64 },
    /// Constant headwind, m/s (air speed = v + w in the coast-down C part).
    Headwind { mps: f64 },
    /// Share of the driver's wheel braking the BEV sends to the motor (rest to friction). BEV only.
    RegenFraction { fraction: f64 },
    /// Coast-down A and B parts × factor.
    RollingResistance { factor: f64 },
    /// Coast-down C part × factor.
    AeroDrag { factor: f64 },
    /// Conventional only: the engine starts at `ambient_c` instead of warm.
    ColdStart { ambient_c: f64 },
}

impl Injection {
    /// One injection of each kind a car can have, at a typical size (the
    /// generator's tests and its realism report).
    pub fn samples(bev: bool) -> Vec<Injection> {
        let mut v = vec![
            Injection::None,
            Injection::AccessoryPower { watts: 2500.0 },
            Injection::Mass { kg: 250.0 },
            Injection::Headwind { mps: 5.0 },
            Injection::RollingResistance { factor: 1.3 },
            Injection::AeroDrag { factor: 1.2 },
        ];
        if bev {
            v.push(Injection::RegenFraction { fraction: 0.45 });
        } else {
            v.push(Injection::ColdStart { ambient_c: 20.0 });
        }
        v
    }

    pub fn name(&self) -> &'static str {
        match self {
            Injection::None => "none",
            Injection::AccessoryPower { .. } => "accessory_power",
            Injection::Mass { .. } => "mass",
            Injection::Headwind { .. } => "headwind",
            Injection::RegenFraction { .. } => "regen_fraction",
            Injection::RollingResistance { .. } => "rolling_resistance",
            Injection::AeroDrag { .. } => "aero_drag",
            Injection::ColdStart { .. } => "cold_start",
        }
    }

    /// The injected magnitude in the diagnosis' units (cold start: None, it is measured by two runs).
    fn magnitude(&self) -> Option<f64> {
        match *self {
            Injection::None | Injection::ColdStart { .. } => None,
            Injection::AccessoryPower { watts } => Some(watts),
            Injection::Mass { kg } => Some(kg),
            Injection::Headwind { mps } => Some(mps),
            Injection::RegenFraction { fraction } => Some(fraction),
            Injection::RollingResistance { factor } | Injection::AeroDrag { factor } => Some(factor),
        }
    }

    fn check(&self, car: &SynthCar) -> Result<()> {
        let ctx = format!("injection `{}`", self.name());
        let range = |field: &str, v: f64, lo: f64, hi: f64| -> Result<()> {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(Error::field(&ctx, field, format!("expected a value from {lo} to {hi}, got {v}")))
            }
        };
        match *self {
            Injection::None => Ok(()),
            Injection::AccessoryPower { watts } => range("watts", watts, 0.0, 20_000.0),
            Injection::Mass { kg } => range("kg", kg, 0.0, 3_000.0),
            Injection::Headwind { mps } => range("mps", mps, -30.0, 30.0),
            Injection::RegenFraction { fraction } => {
                if !car.is_bev() {
                    return Err(Error::input(&ctx, format!("`{}` has no regenerative braking (BEV only)", car.id)));
                }
                range("fraction", fraction, 0.0, 1.0)
            }
            Injection::RollingResistance { factor } => range("factor", factor, 0.1, 5.0),
            Injection::AeroDrag { factor } => range("factor", factor, 0.1, 5.0),
            Injection::ColdStart { ambient_c } => {
                if car.is_bev() {
                    return Err(Error::input(&ctx, format!("`{}` has no engine (conventional only)", car.id)));
                }
                range("ambient_c", ambient_c, -40.0, 50.0)
            }
        }
    }
}

/// Sensor quality: 0 = perfect sensors, 1 = realistic, 2 = twice as noisy.
#[derive(Debug, Clone, Copy)]
pub struct Noise {
    pub level: f64,
}

/// One synthetic "measured" trip.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthTrip {
    pub name: String,
    /// The "measured" CSV, comma-separated, header exactly:
    /// BEV: `time_s,speed_kmh,elevation_m,battery_voltage_v,battery_current_a,soc_pct,ambient_c` (10 Hz, current positive = discharge);
    /// conventional: `time_s,speed_mph,elevation_m,fuel_rate_ccps,ambient_c` (1 Hz, fuel value = mean over the second before).
    pub csv: String,
    pub injection: Injection,
    /// What the diagnosis should find, in its units: accessory_power W, mass kg, headwind m/s,
    /// regen_fraction (the share of wheel braking sent to the motor), rolling_resistance and aero_drag
    /// factors, cold_start = extra fuel energy over the trip vs the same trip hot, kJ. None for `None`.
    pub truth_magnitude: Option<f64>,
    /// Measured energy of the trip from the CSV's signals (BEV: Σ V·I·Δt at the terminals;
    /// conventional: Σ fuel flow·1 s·density·LHV), J, and the same trip without the injection (same seed).
    pub energy_j: f64,
    pub energy_without_j: f64,
    /// The "measured" CSV of that same trip without the injection (same
    /// seed: the same sensor noise), which `energy_without_j` is read from.
    pub csv_without: String,
}

/// The true side of a trip: the 10 Hz trace and the energy ledger.
#[derive(Debug, Clone)]
pub struct Truth {
    pub samples: Vec<Sample>,
    pub ledger: Ledger,
    pub ambient_c: f64,
}

/// Simulates the true trip (no sensors).
pub fn simulate_truth(car: &SynthCar, target: &Target, injection: Injection, seed: u64) -> Result<Truth> {
    check_target(target)?;
    injection.check(car)?;
    let r = drive::run(car, target, injection, seed);
    Ok(Truth { samples: r.samples, ledger: r.ledger, ambient_c: r.ambient_c })
}

fn check_target(t: &Target) -> Result<()> {
    let ctx = format!("target `{}`", t.name);
    let n = t.time_s.len();
    if n < 2 || t.speed_mps.len() != n || t.grade_pct.len() != n {
        return Err(Error::input(&ctx, "needs at least 2 samples and equally long time, speed and grade columns"));
    }
    if t.time_s.iter().any(|x| !x.is_finite()) || t.time_s.windows(2).any(|w| w[1] < w[0]) {
        return Err(Error::input(&ctx, "time must be finite and never decrease"));
    }
    if t.speed_mps.iter().any(|v| !(v.is_finite() && *v >= 0.0 && *v <= 100.0)) || t.grade_pct.iter().any(|g| !(g.is_finite() && g.abs() <= 60.0)) {
        return Err(Error::input(&ctx, "speeds must be 0..100 m/s and grades -60..60 %"));
    }
    if t.time_s[n - 1] > 1e6 {
        return Err(Error::input(&ctx, "longer than 1e6 s"));
    }
    Ok(())
}

fn measured(car: &SynthCar, run: &drive::Run, noise: Noise, seed: u64) -> (String, f64) {
    let level = if noise.level.is_finite() { noise.level.max(0.0) } else { 0.0 };
    match &car.drive {
        Drive::Bev(_) => sensors::bev_csv(run, level, seed, car.log_motor_torque),
        Drive::Conventional(p) => sensors::conv_csv(run, level, seed, p.density_g_per_cc, p.engine.lhv_j_per_kg, car.log_engine_speed),
    }
}

/// Generates a trip, or says why it cannot (an injection the car cannot have, a magnitude out of range, a bad target).
pub fn try_generate(car: &SynthCar, target: &Target, injection: Injection, noise: Noise, seed: u64) -> Result<SynthTrip> {
    check_target(target)?;
    injection.check(car)?;
    let with = drive::run(car, target, injection, seed);
    // The same trip without the effect: for a cold start, the same cold day
    // (its road load and ambient column) with the engine already warm, so
    // the truth is the warm-up's fuel alone, not also the cold day's road load.
    let without = match injection {
        Injection::None => with.clone(),
        Injection::ColdStart { ambient_c } => drive::run(&SynthCar { ambient_c: Some(ambient_c), ..car.clone() }, target, Injection::None, seed),
        _ => drive::run(car, target, Injection::None, seed),
    };
    let (csv, energy_j) = measured(car, &with, noise, seed);
    let (csv_without, energy_without_j) = measured(car, &without, noise, seed);
    let truth_magnitude = match injection {
        Injection::ColdStart { .. } => Some((with.ledger.source_j - without.ledger.source_j) / 1000.0),
        other => other.magnitude(),
    };
    Ok(SynthTrip {
        name: format!("{} on {} with {} (seed {seed})", car.id, target.name, injection.name()),
        csv,
        injection,
        truth_magnitude,
        energy_j,
        energy_without_j,
        csv_without,
    })
}

/// Generates a synthetic measured trip.
///
/// # Panics
/// On a combination [`try_generate`] rejects (e.g. `RegenFraction` on a conventional car, `ColdStart` on a BEV,
/// a magnitude outside its physical range): these are mistakes of the test that asks, not data.
pub fn generate(car: &SynthCar, target: &Target, injection: Injection, noise: Noise, seed: u64) -> SynthTrip {
    match try_generate(car, target, injection, noise, seed) {
        Ok(t) => t,
        Err(e) => panic!("synth::generate: {e}"),
    }
}

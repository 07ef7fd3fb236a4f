//! Effects added to a *real* measured trip, by physics of their own: the
//! semi-synthetic check of the diagnosis (`ecoroute-lab::real_check`).
//!
//! A real trip keeps its real noise, its real wind and traffic and the
//! model's real error; one known effect is added on top, to the logged
//! battery power and, for the effects that act in front of the motor, to
//! the logged motor torque, as the car would have logged them. Nothing here
//! calls the model: the road load of the extra force is written out below
//! from the car's public data, and the battery side of it goes through a
//! fixed motor-and-inverter efficiency, so a diagnosis that finds the
//! effect is not finding its own equations.
//!
//! The car is the 2014 BMW i3 (60 Ah) of the TU Munich trips; its numbers
//! are public data sheets', not the model's preset:
//! - test mass 1,270 kg (1,195 kg DIN kerb mass + a 75 kg driver);
//! - C_D 0.29 × A 2.38 m² (BMW's figures);
//! - tyres 155/70 R19: rolling radius 0.35 m; rolling resistance 0.0085
//!   (EU label class B);
//! - single-speed reduction 9.665 (BMW's).

use crate::car::G;

/// Air density at 20 °C and 1013 hPa, kg/m³ (scaled by 293.15 / T with an
/// ambient temperature).
const RHO_20C: f64 = 1.204;

/// The car an effect is added to: the numbers the added force needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealCar {
    pub mass_kg: f64,
    pub cda_m2: f64,
    pub crr: f64,
    pub wheel_radius_m: f64,
    pub final_drive: f64,
    /// Motor and inverter together, each way (a PMSM drive at part load).
    pub motor_efficiency: f64,
    /// The reduction gear, each way.
    pub gear_efficiency: f64,
}

/// The 2014 BMW i3 (60 Ah), from the module's data-sheet figures.
pub const I3_2014: RealCar = RealCar { mass_kg: 1270.0, cda_m2: 0.29 * 2.38, crr: 0.0085, wheel_radius_m: 0.35, final_drive: 9.665, motor_efficiency: 0.90, gear_efficiency: 0.97 };

/// One effect and its size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Added {
    /// An electric load drawn throughout, W.
    Load(f64),
    /// A payload, kg.
    Payload(f64),
    /// A wind against the direction of travel, m/s, at every moment.
    Headwind(f64),
    /// Aero drag × this (a roof box, open windows).
    Drag(f64),
    /// Rolling resistance × this (soft or cold tyres, a wet road).
    Tyres(f64),
    /// The share of the braking the motor recovers × this; the friction
    /// brakes take the rest.
    Regen(f64),
}

impl Added {
    /// The diagnosis' name of the effect this is.
    pub fn effect_name(self) -> &'static str {
        match self {
            Added::Load(_) => "accessory_power",
            Added::Payload(_) => "mass",
            Added::Headwind(_) => "headwind",
            Added::Drag(_) => "aero_drag",
            Added::Tyres(_) => "rolling_resistance",
            Added::Regen(_) => "regen_fraction",
        }
    }

    /// Whether it acts in front of the motor shaft (so the logged torque
    /// changes too).
    pub fn on_the_road(self) -> bool {
        !matches!(self, Added::Load(_))
    }
}

/// A real log's channels at its own samples: what an effect is added to.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    pub time_s: Vec<f64>,
    pub speed_mps: Vec<f64>,
    pub elevation_m: Option<Vec<f64>>,
    pub ambient_c: Option<Vec<f64>>,
    /// Battery terminal power, W, positive out of the battery.
    pub battery_w: Vec<f64>,
    pub motor_torque_nm: Option<Vec<f64>>,
}

/// The log with `effect` added. `torque_too`: the logged torque changes
/// with a road effect as a real car's would; without it the torque stays
/// as logged (the battery alone carries the effect, as when the effect is
/// added to the battery channel only).
pub fn add(log: &Log, car: &RealCar, effect: Added, torque_too: bool) -> Log {
    let n = log.time_s.len();
    let mut out = log.clone();
    if let Added::Load(w) = effect {
        out.battery_w.iter_mut().for_each(|p| *p += w);
        return out;
    }
    let accel = smoothed_derivative(&log.time_s, &log.speed_mps, 1.0);
    let grade = log.elevation_m.as_ref().map(|e| grade_along(&log.time_s, &log.speed_mps, e, 50.0));
    for i in 0..n {
        let v = log.speed_mps[i];
        // The motor's speed (no slip) and the shaft power before the effect:
        // from the logged torque, else from the car's own road load.
        let omega = v / car.wheel_radius_m * car.final_drive;
        let rho = RHO_20C * 293.15 / (273.15 + log.ambient_c.as_ref().map_or(20.0, |a| a[i]));
        let sin_theta = grade.as_ref().map_or(0.0, |g| g[i].atan().sin());
        let road_n = car.mass_kg * (accel[i] + G * sin_theta) + car.mass_kg * G * car.crr * f64::from(v > 0.1) + 0.5 * rho * car.cda_m2 * v * v;
        let shaft_w = match &log.motor_torque_nm {
            Some(t) => t[i] * omega,
            None => wheel_to_shaft(road_n * v, car),
        };
        let shaft_after = match effect {
            Added::Regen(k) => {
                if shaft_w < 0.0 {
                    shaft_w * k
                } else {
                    shaft_w
                }
            }
            _ => {
                let extra_n = extra_force_n(effect, car, v, accel[i], sin_theta, rho);
                let road_after_w = (road_n + extra_n) * v;
                shaft_w + wheel_to_shaft(road_after_w, car) - wheel_to_shaft(road_n * v, car)
            }
        };
        out.battery_w[i] += shaft_to_battery(shaft_after, car) - shaft_to_battery(shaft_w, car);
        if torque_too && omega > 1e-3 {
            if let Some(t) = out.motor_torque_nm.as_mut() {
                t[i] = shaft_after / omega;
            }
        }
    }
    out
}

/// The extra road force of a force effect at speed `v`, N.
fn extra_force_n(effect: Added, car: &RealCar, v: f64, accel: f64, sin_theta: f64, rho: f64) -> f64 {
    let moving = f64::from(v > 0.1);
    match effect {
        Added::Payload(kg) => kg * (accel + G * sin_theta + G * car.crr * moving),
        Added::Headwind(w) => moving * 0.5 * rho * car.cda_m2 * ((v + w) * (v + w).abs() - v * v),
        Added::Drag(k) => (k - 1.0) * 0.5 * rho * car.cda_m2 * v * v,
        Added::Tyres(k) => (k - 1.0) * car.mass_kg * G * car.crr * moving,
        Added::Load(_) | Added::Regen(_) => 0.0,
    }
}

/// Wheel power to motor shaft power through the reduction gear.
fn wheel_to_shaft(p: f64, car: &RealCar) -> f64 {
    if p >= 0.0 {
        p / car.gear_efficiency
    } else {
        p * car.gear_efficiency
    }
}

/// Motor shaft power to battery power through the motor and inverter.
fn shaft_to_battery(p: f64, car: &RealCar) -> f64 {
    if p >= 0.0 {
        p / car.motor_efficiency
    } else {
        p * car.motor_efficiency
    }
}

/// For each sample, the first and last sample within ± `half` of it along
/// `x` (non-decreasing: time or distance).
fn spans(x: &[f64], half: f64) -> Vec<(usize, usize)> {
    let n = x.len();
    let (mut lo, mut hi) = (0usize, 0usize);
    (0..n)
        .map(|i| {
            while x[i] - x[lo] > half {
                lo += 1;
            }
            hi = hi.max(i);
            while hi + 1 < n && x[hi + 1] - x[i] <= half {
                hi += 1;
            }
            (lo, hi)
        })
        .collect()
}

/// dy/dt by a central difference over ±`half_s` (the ends one-sided).
fn smoothed_derivative(t: &[f64], y: &[f64], half_s: f64) -> Vec<f64> {
    spans(t, half_s).into_iter().map(|(lo, hi)| if t[hi] > t[lo] { (y[hi] - y[lo]) / (t[hi] - t[lo]) } else { 0.0 }).collect()
}

/// Grade (rise over run) from the elevation over ±`half_m` of distance,
/// the distance integrated from the speed; 0 where the car has moved less.
fn grade_along(t: &[f64], v: &[f64], elevation: &[f64], half_m: f64) -> Vec<f64> {
    let mut d = vec![0.0; t.len()];
    for i in 1..t.len() {
        d[i] = d[i - 1] + 0.5 * (v[i] + v[i - 1]) * (t[i] - t[i - 1]);
    }
    spans(&d, half_m).into_iter().map(|(lo, hi)| if d[hi] - d[lo] > 0.5 * half_m { (elevation[hi] - elevation[lo]) / (d[hi] - d[lo]) } else { 0.0 }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cruise(v: f64, secs: usize) -> Log {
        let n = secs * 10;
        Log {
            time_s: (0..n).map(|i| i as f64 * 0.1).collect(),
            speed_mps: vec![v; n],
            elevation_m: None,
            ambient_c: None,
            battery_w: vec![10_000.0; n],
            motor_torque_nm: None,
        }
    }

    /// At a steady 20 m/s, a 5 m/s headwind adds ½ρC_DA((25)² − 20²)·20 W at
    /// the wheel, through the gear and the motor to the battery: worked by
    /// hand, 0.5 · 1.204 · 0.6902 · 225 · 20 / 0.97 / 0.90 = 2,142 W.
    #[test]
    fn a_headwind_adds_its_drag_power_through_the_drive() {
        let log = cruise(20.0, 5);
        let after = add(&log, &I3_2014, Added::Headwind(5.0), true);
        let dp = after.battery_w[20] - log.battery_w[20];
        assert!((dp - 2142.0).abs() < 5.0, "{dp}");
    }

    /// A load is added as it is, with the torque unchanged; halving the
    /// regen halves the recovered shaft power and the torque with it.
    #[test]
    fn a_load_and_a_regen_share_act_where_they_belong() {
        let mut log = cruise(10.0, 3);
        log.motor_torque_nm = Some(vec![-50.0; log.time_s.len()]);
        let load = add(&log, &I3_2014, Added::Load(1500.0), true);
        assert_eq!(load.battery_w[5], 11_500.0);
        assert_eq!(load.motor_torque_nm, log.motor_torque_nm);
        let regen = add(&log, &I3_2014, Added::Regen(0.5), true);
        let omega = 10.0 / 0.35 * 9.665;
        let shaft = -50.0 * omega;
        assert!((regen.battery_w[5] - (10_000.0 - 0.5 * shaft * 0.90)).abs() < 1e-6);
        assert!((regen.motor_torque_nm.as_ref().unwrap()[5] + 25.0).abs() < 1e-9);
        // Without the torque: the battery alone changes.
        assert_eq!(add(&log, &I3_2014, Added::Regen(0.5), false).motor_torque_nm, log.motor_torque_nm);
    }

    /// A payload costs nothing at a standstill or a steady speed on the flat
    /// beyond its tyres' rolling resistance, and more while climbing.
    #[test]
    fn a_payload_costs_its_rolling_resistance_and_its_climb() {
        let mut log = cruise(10.0, 20);
        let flat = add(&log, &I3_2014, Added::Payload(250.0), true);
        let expect = 250.0 * G * 0.0085 * 10.0 / 0.97 / 0.90;
        assert!((flat.battery_w[100] - log.battery_w[100] - expect).abs() < 1.0);
        // A 5 % climb: elevation rising 0.5 m per second at 10 m/s.
        log.elevation_m = Some(log.time_s.iter().map(|t| 0.5 * t).collect());
        let climb = add(&log, &I3_2014, Added::Payload(250.0), true);
        let sin = (0.05f64).atan().sin();
        let expect = 250.0 * G * (0.0085 + sin) * 10.0 / 0.97 / 0.90;
        assert!((climb.battery_w[100] - log.battery_w[100] - expect).abs() < 2.0, "{}", climb.battery_w[100] - log.battery_w[100]);
    }
}

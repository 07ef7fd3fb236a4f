//! The diagnosis' shaft split on synthetic i3 trips (the generator's own
//! motor and road, never the model's).
use ecoroute_diagnosis::shaft::measured_shaft_w;
use ecoroute_diagnosis::{calibrate, diagnose, Adjusted};
use ecoroute_io::measured::{self, MeasuredTrip};
use ecoroute_lab::check;
use ecoroute_model::{presets, vehicle::Vehicle};
use ecoroute_synth::{self as synth, Injection, Noise, SynthCar, Target};

fn i3() -> (Vehicle, SynthCar) {
    let spec = presets::preset("i3-2014").unwrap().in_form(ecoroute_model::model::Form::Thesis);
    let mut car = SynthCar::from_spec(&spec).unwrap();
    car.log_motor_torque = true;
    (Vehicle::from_spec(&spec).unwrap(), car)
}

fn trip(car: &SynthCar, target: &Target, inj: Injection, seed: u64) -> MeasuredTrip {
    let t = synth::generate(car, target, inj, Noise { level: 1.0 }, seed);
    measured::parse(&t.name, &t.csv).unwrap()
}

/// The generator's own motor and road (never the model's): with the
/// torque logged, a heater lands on the powertrain side and a headwind
/// on the road side, each with its size.
#[test]
fn a_heater_is_found_behind_the_shaft_and_a_headwind_in_front_of_it() {
    let (v, car) = i3();
    let cal = trip(&car, &check::calibration_target(), Injection::None, 1000);
    assert!(cal.motor_torque_nm.is_some());
    let (adj, c) = calibrate(&v, &cal).unwrap();
    let consts = c.shaft_effects.expect("a torque calibration");
    assert_eq!(consts.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(), ["regen_fraction", "rolling_resistance", "aero_drag", "motor_efficiency", "accessory_power"]);
    let targets = check::targets(false);
    let town1 = &targets[2];
    let hwfet = &targets[1];
    let heater = trip(&car, town1, Injection::AccessoryPower { watts: 2500.0 }, 7);
    // A second heater trip of the car (UDDS) to carry the effect to.
    let other = trip(&car, &targets[0], Injection::AccessoryPower { watts: 2500.0 }, 9);
    let d = diagnose(&adj, &heater, Some(&other)).unwrap();
    let val = d.validation.as_ref().unwrap();
    assert!(val.gap_after_pct.abs() < 0.25 * val.gap_before_pct.abs(), "validation {:+.1} -> {:+.1}", val.gap_before_pct, val.gap_after_pct);
    let s = d.shaft.as_ref().expect("a split");
    assert_eq!(s.powertrain.verdict, "accessory_power", "{}", s.powertrain.verdict_reason);
    let w = s.powertrain.effects[0].magnitude;
    assert!((w - 2500.0).abs() < 0.05 * 2500.0, "{w} W");
    assert_eq!(d.verdict, "accessory_power", "{}", d.verdict_reason);
    assert!((d.verdict_params[0].magnitude - w).abs() < 1e-9);
    eprintln!("heater: {w:.0} W; parts road {:.0} kJ, powertrain {:.0} kJ", s.road_part_kj, s.powertrain_part_kj);
    // The regimes' gaps shrink with the split's model, held out.
    let regimes: Vec<_> = d.where_.iter().filter(|r| r.group == "regime").collect();
    let before: f64 = regimes.iter().map(|r| r.residual_kj.abs()).sum();
    let after: f64 = regimes.iter().map(|r| r.residual_after_heldout_kj.abs()).sum();
    assert!(after < 0.25 * before, "regime gaps {before:.0} kJ -> {after:.0} kJ held out");
    // Most of the heater's battery energy is on the powertrain side.
    assert!(s.powertrain_part_kj > 4.0 * s.road_part_kj.abs(), "{} vs {}", s.powertrain_part_kj, s.road_part_kj);

    let wind = trip(&car, hwfet, Injection::Headwind { mps: 5.0 }, 8);
    let d = diagnose(&adj, &wind, None).unwrap();
    let s = d.shaft.as_ref().expect("a split");
    assert!(["headwind", "rolling_resistance", "aero_drag"].contains(&s.road.verdict.as_str()), "{}", s.road.verdict_reason);
    assert_ne!(s.powertrain.verdict, "accessory_power", "{}", s.powertrain.verdict_reason);
    assert!(s.road_part_kj > 4.0 * s.powertrain_part_kj.abs(), "{} vs {}", s.road_part_kj, s.powertrain_part_kj);
    eprintln!("headwind: road {} {:.2}, powertrain {}; parts road {:.0} kJ, powertrain {:.0} kJ", s.road.verdict, s.road.effects[0].magnitude, s.powertrain.verdict, s.road_part_kj, s.powertrain_part_kj);
}

#[test]
fn no_split_without_a_torque_or_for_a_car_with_an_engine() {
    let (v, mut car) = i3();
    car.log_motor_torque = false;
    let t = trip(&car, &check::targets(true)[0], Injection::None, 3);
    assert!(measured_shaft_w(&t, &v).is_none());
    let d = diagnose(&Adjusted::new(&v), &t, None).unwrap();
    assert!(d.shaft.is_none());
    let mut with = t.clone();
    with.motor_torque_nm = Some(vec![10.0; t.len()]);
    let camry = Vehicle::from_spec(&presets::preset("camry-2018").unwrap().in_form(ecoroute_model::model::Form::Thesis)).unwrap();
    assert!(measured_shaft_w(&with, &camry).is_none());
    assert!(measured_shaft_w(&with, &v).is_some());
}

//! The diagnosis on data whose effect is withheld from it: synthetic trips
//! from an independent forward simulation (`ecoroute_synth`), and the real
//! measured trips in ../shared/reference/measured (a test fails when that
//! directory is absent). A target the diagnosis misses is a figure in docs/diagnosis.md, not a test.

use std::path::PathBuf;

use ecoroute_diagnosis::{self as diagnosis, Adjusted};
use ecoroute_lab::check;
use ecoroute_io::measured;
use ecoroute_model::{presets, Vehicle};

fn quick() -> check::CheckReport {
    check::run(&["i3-2014", "camry-2018"], 1.0, true).unwrap()
}

#[test]
fn withheld_effect_check_quick_set() {
    let r = quick();
    println!("{}", r.confusion_markdown());
    assert_eq!(r.cases.len(), 2 * 3 * (2 + 5));
    // Targets of the issue.
    assert!(r.none_pct >= 90.0, "none on {:.1} % of the no-effect trips (target ≥ 90 %)", r.none_pct);
    assert!(r.median_magnitude_error_pct <= 20.0, "median magnitude error {:.1} % (target ≤ 20 %)", r.median_magnitude_error_pct);
    assert!(r.median_gap_ratio <= 1.0 / 3.0, "held-out gap after/before {:.3} (target ≤ 1/3)", r.median_gap_ratio);
    // Nothing is NaN.
    for c in &r.cases {
        assert!(c.gap_before_pct.is_finite() && c.gap_after_pct.is_finite(), "{c:?}");
    }
}

/// The quick set with each trip's way back (`diagnose-check --way-back`):
/// the two fitted together name at least as many effects as the trip alone,
/// and still `none` on the no-effect pairs.
#[test]
fn withheld_effect_check_quick_set_with_the_way_back() {
    let alone = quick();
    let pairs = check::run_with(&["i3-2014", "camry-2018"], 1.0, true, 0, check::Logs { way_back: true, ..Default::default() }).unwrap();
    println!("alone {:.1} %, with the way back {:.1} %\n{}", alone.identification_pct, pairs.identification_pct, pairs.confusion_markdown());
    assert_eq!(pairs.cases.len(), alone.cases.len());
    assert!(pairs.identification_pct >= alone.identification_pct, "with the way back {:.1} %, alone {:.1} %", pairs.identification_pct, alone.identification_pct);
    assert!(pairs.none_pct >= 90.0, "none {:.1} %", pairs.none_pct);
    assert!(pairs.median_magnitude_error_pct <= 20.0 && pairs.median_gap_ratio <= 1.0 / 3.0, "{:.1} % {:.3}", pairs.median_magnitude_error_pct, pairs.median_gap_ratio);
}

/// The standard check's i3 HWFET trips with a headwind or tyres (its own
/// seeds, calibration drive included), each with the same road driven back
/// (its own seed, the wind turned round): alone, a steady highway trip
/// takes one for the other (3 of the 6 are named right, docs/diagnosis.md);
/// fitted together with the way back, all 6 are, the sizes close to the
/// truth.
#[test]
fn the_way_back_tells_the_generators_headwind_from_its_tyres() {
    use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
    let spec = presets::preset("i3-2014").unwrap().in_form(ecoroute_model::model::Form::Thesis);
    let (v, car) = (Vehicle::from_spec(&spec).unwrap(), SynthCar::from_spec(&spec).unwrap());
    let noise = Noise { level: 1.0 };
    let parse = |t: &synth::SynthTrip| measured::parse(&t.name, &t.csv).unwrap();
    let (adj, _) = diagnosis::calibrate(&v, &parse(&synth::generate(&car, &check::calibration_target(), Injection::None, noise, 1000))).unwrap();
    let hwfet = check::targets(false).into_iter().nth(1).unwrap();
    assert!(hwfet.name.contains("HWFET"), "{}", hwfet.name);
    let injections = check::injections(true, false);
    let (mut alone, mut together, mut n) = (0, 0, 0);
    for (k, inj) in injections.iter().enumerate() {
        let truth = match *inj {
            Injection::Headwind { mps } => mps,
            Injection::RollingResistance { factor } => factor,
            _ => continue,
        };
        let back = check::way_back_injection(*inj);
        // The check's seeds: its second route, after the first's trips.
        let seed = 1 + injections.len() as u64 + k as u64 + 1;
        let out = parse(&synth::generate(&car, &hwfet, *inj, noise, seed));
        let way_back = parse(&synth::generate(&car, &hwfet.reversed(), back, noise, seed + check::WAY_BACK_SEED));
        let d = diagnosis::diagnose_with(&adj, &out, Some(&way_back), true).unwrap();
        let pair = d.validation.as_ref().and_then(|v| v.out_and_back.as_ref()).expect("fitted together");
        println!("{} {truth}: alone {}, together {}", inj.name(), d.verdict, pair.text);
        n += 1;
        alone += usize::from(d.verdict == inj.name());
        if pair.verdict == inj.name() {
            together += 1;
            let fitted = pair.params.iter().find(|p| p.name == inj.name()).unwrap().magnitude;
            let err = match inj {
                Injection::Headwind { .. } => (fitted - truth).abs() / truth,
                _ => (fitted - truth).abs() / (truth - 1.0),
            };
            assert!(err < 0.25, "{}: fitted {fitted:.3} for {truth} ({:.0} % of the effect off)", inj.name(), 100.0 * err);
        }
    }
    assert_eq!(n, 6);
    assert!(together == 6 && alone < together, "named right: alone {alone} of 6, together {together} of 6");
}

/// A calibration on a highway trip diagnoses a city trip of the same car
/// with what it saw: the synthetic Camry calibrated on HWFET (at standstill
/// only at its two ends), a UDDS without an effect. Before the discrepancy's
/// terms needed support on the calibration trip, its standstill term came
/// out at +40 kW from those two windows, and the UDDS, with 221 s at rest,
/// was 22 % below the model and `unexplained`.
#[test]
fn a_highway_calibration_does_not_invent_the_idle_it_never_saw() {
    use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
    let spec = presets::preset("camry-2018").unwrap().in_form(ecoroute_model::model::Form::Thesis);
    let (v, car) = (Vehicle::from_spec(&spec).unwrap(), SynthCar::from_spec(&spec).unwrap());
    let targets = check::targets(false);
    let (udds, hwfet) = (&targets[0], &targets[1]);
    assert!(udds.name.contains("UDDS") && hwfet.name.contains("HWFET"));
    let noise = Noise { level: 1.0 };
    let parse = |t: &synth::SynthTrip| measured::parse(&t.name, &t.csv).unwrap();
    let (adj, _) = diagnosis::calibrate(&v, &parse(&synth::generate(&car, hwfet, Injection::None, noise, 6))).unwrap();
    let d = diagnosis::diagnose(&adj, &parse(&synth::generate(&car, udds, Injection::None, noise, 9)), None).unwrap();
    let idle = d.where_.iter().find(|s| s.group == "regime" && s.regime == "idle").expect("an idle regime");
    println!("gap {:+.1} %, idle measured {:.0} kJ, model {:.0} kJ, verdict {}", d.gap_before_pct, idle.measured_kj, idle.simulated_kj, d.verdict);
    // The car idles at about 10 kW of fuel; the model within a fifth of it.
    assert!((idle.simulated_kj - idle.measured_kj).abs() < 0.2 * idle.measured_kj, "idle: model {:.0} kJ, measured {:.0} kJ", idle.simulated_kj, idle.measured_kj);
    assert!(d.gap_before_pct.abs() < 5.0, "gap {:+.1} %", d.gap_before_pct);
}

/// Each part of the trip reports how much of its model energy is the
/// calibration's discrepancy term: the model with the term less that part
/// is the model without the term, row by row (the synthetic Camry
/// calibrated on HWFET, a UDDS without an effect, as above).
#[test]
fn each_regime_reports_the_discrepancy_terms_part_of_its_model_energy() {
    use ecoroute_synth::{self as synth, Injection, Noise, SynthCar};
    let spec = presets::preset("camry-2018").unwrap().in_form(ecoroute_model::model::Form::Thesis);
    let (v, car) = (Vehicle::from_spec(&spec).unwrap(), SynthCar::from_spec(&spec).unwrap());
    let targets = check::targets(false);
    let noise = Noise { level: 1.0 };
    let parse = |t: &synth::SynthTrip| measured::parse(&t.name, &t.csv).unwrap();
    let (adj, _) = diagnosis::calibrate(&v, &parse(&synth::generate(&car, &targets[1], Injection::None, noise, 6))).unwrap();
    assert!(adj.discrepancy.is_some(), "the calibration keeps a discrepancy term");
    let udds = parse(&synth::generate(&car, &targets[0], Injection::None, noise, 9));
    let with = diagnosis::diagnose(&adj, &udds, None).unwrap();
    let without = diagnosis::diagnose(&Adjusted { discrepancy: None, ..adj.clone() }, &udds, None).unwrap();
    assert_eq!(with.where_.len(), without.where_.len());
    let mut total = 0.0;
    for (a, b) in with.where_.iter().zip(&without.where_) {
        assert_eq!((&a.group, &a.regime), (&b.group, &b.regime));
        assert_eq!(b.correction_kj, 0.0);
        assert!((a.simulated_kj - a.correction_kj - b.simulated_kj).abs() < 0.01, "{} {}: {:.2} − {:.2} kJ against {:.2} kJ without the term", a.group, a.regime, a.simulated_kj, a.correction_kj, b.simulated_kj);
        if a.group == "regime" {
            total += a.correction_kj;
        }
    }
    // The regimes' parts add up to the term's whole, which is not nothing.
    let whole = with.simulated_kj - without.simulated_kj;
    assert!(whole.abs() > 10.0, "the term adds {whole:.1} kJ");
    assert!((total - whole).abs() < 0.01 * whole.abs() + 0.5, "regimes {total:.1} kJ, whole {whole:.1} kJ");
}

/// A calibration on a city trip diagnoses a faster one without
/// extrapolating its discrepancy term: the synthetic Camry calibrated on
/// UDDS (up to 25 m/s), a US06 (up to 36 m/s) without an effect. With the
/// term's speed cubic and power square extrapolated the gap was +11.7 %;
/// evaluated at the calibration's edge it is +6.2 % (the rest is the thesis
/// engine's own limit at US06's loads: enrichment above the PE limit, which
/// it does not model, 3.3.7.3).
#[test]
fn a_city_calibration_does_not_extrapolate_to_the_highway() {
    use ecoroute_synth::{self as synth, Injection, Noise};
    let spec = presets::preset("camry-2018").unwrap().in_form(ecoroute_model::model::Form::Thesis);
    let (v, car) = (Vehicle::from_spec(&spec).unwrap(), synth::SynthCar::from_spec(&spec).unwrap());
    let cycle = |name: &str| {
        let p = format!("{}/routes/cycles/{name}.csv", concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
        synth::Target::from_route(&ecoroute_io::route_csv::parse(&p, &std::fs::read_to_string(&p).unwrap()).unwrap())
    };
    let noise = Noise { level: 1.0 };
    let parse = |t: &synth::SynthTrip| measured::parse(&t.name, &t.csv).unwrap();
    let (adj, _) = diagnosis::calibrate(&v, &parse(&synth::generate(&car, &cycle("udds"), Injection::None, noise, 41))).unwrap();
    let d = diagnosis::diagnose(&adj, &parse(&synth::generate(&car, &cycle("us06"), Injection::None, noise, 42)), None).unwrap();
    println!("US06 calibrated on UDDS: gap {:+.1} %, verdict {}", d.gap_before_pct, d.verdict);
    assert!(d.gap_before_pct.abs() < 8.0, "gap {:+.1} %", d.gap_before_pct);
}

fn tum(trip: &str) -> Option<measured::MeasuredTrip> {
    let p: PathBuf = [concat!(env!("CARGO_MANIFEST_DIR"), "/../.."), "..", "shared", "reference", "measured", "bmw_i3_tum", "trips", &format!("{trip}.csv")].iter().collect();
    // Fails loudly without the shared reference data: a missing trip is a
    // broken checkout, not a pass.
    assert!(p.is_file(), "{} not found: these tests need ../shared/reference/measured next to the repository", p.display());
    Some(measured::parse_bytes(&p.to_string_lossy(), &std::fs::read(&p).unwrap()).unwrap())
}

fn i3() -> Vehicle {
    Vehicle::from_spec(&presets::preset("i3-2014").unwrap().in_form(ecoroute_model::model::Form::Thesis)).unwrap()
}

fn accessory_kw(d: &diagnosis::Diagnosis) -> Option<f64> {
    d.verdict_params.iter().find(|p| p.name == "accessory_power").map(|p| p.magnitude / 1000.0)
}

#[test]
fn real_i3_winter_heating_is_found_as_accessory_power() {
    let Some(cal) = tum("TripA22") else { return };
    let (adj, _) = diagnosis::calibrate(&i3(), &cal).unwrap();
    for t in ["TripB16", "TripB17", "TripB23"] {
        let d = diagnosis::diagnose(&adj, &tum(t).unwrap(), None).unwrap();
        assert_eq!(d.verdict, "accessory_power", "{t}: {} ({})", d.verdict, d.verdict_reason);
        // The whole-gap fit closes the gap on held-out windows...
        let whole = &d.effects[0];
        assert!(whole.params.iter().any(|p| p.name == "accessory_power"), "{t}: {}", whole.name);
        assert!(whole.heldout_gap_after_pct.abs() < 0.25 * d.gap_before_pct.abs(), "{t}: gap {:+.1} → {:+.1}", d.gap_before_pct, whole.heldout_gap_after_pct);
        // ... and so does the accessory load behind the motor shaft (the
        // logs have the motor torque): the powertrain side's gap.
        let s = d.shaft.as_ref().expect("the TU Munich logs have the motor torque");
        assert_eq!(s.powertrain.verdict, "accessory_power", "{t}");
        assert!(s.powertrain.gap_after_pct.abs() < 0.25 * s.powertrain.gap_before_pct.abs(), "{t}: {:+.1} → {:+.1}", s.powertrain.gap_before_pct, s.powertrain.gap_after_pct);
    }
}

/// The target for the HVAC trips, calibrated on A22 (the logs
/// have the motor torque, so the heating and A/C are fitted behind the
/// motor shaft): measured 2026-12-15, A07 +6 %, B16 +12 %, B17 +18 %,
/// B23 +8 %, B26 +7 % of the logged power. Calibrated on A16 it is missed
/// (−30 % to −62 %: A16 needs twice the others' motor loss for its torque;
/// docs/diagnosis.md).
#[test]
fn real_i3_hvac_magnitude_within_25_pct_of_the_logged_power() {
    // Also from A15 (−2 % … +15 %) and A26 (−2 % … +12 %): 15 of the 20 single-trip combinations.
    for c in ["TripA22", "TripA15", "TripA26"] {
        let Some(cal) = tum(c) else { return };
        let (adj, _) = diagnosis::calibrate(&i3(), &cal).unwrap();
        for (t, logged_kw) in [("TripA07", 1.33), ("TripB16", 1.45), ("TripB17", 1.27), ("TripB23", 1.94), ("TripB26", 1.20)] {
            let d = diagnosis::diagnose(&adj, &tum(t).unwrap(), None).unwrap();
            assert_eq!(d.verdict, "accessory_power", "{t} from {c}");
            let kw = accessory_kw(&d).unwrap();
            assert!((kw - logged_kw).abs() <= 0.25 * logged_kw, "{t} from {c}: {kw:.2} kW vs logged {logged_kw:.2} kW");
        }
    }
}

/// TripA26's calibration keeps no term in speed or power (none predicts its
/// windows better) and used to leave +2.4 % of its own trip, which TripA22
/// then carried (+5.4 %). Its mean power error is now kept as a constant
/// (+94 W): its own trip closes, and A22 is within 5 % (+3.5 %, 2026-12-22).
#[test]
fn real_i3_a26_calibration_keeps_its_mean_power_error_and_carries_to_a22() {
    let Some(cal) = tum("TripA26") else { return };
    let (adj, c) = diagnosis::calibrate(&i3(), &cal).unwrap();
    assert!(c.discrepancy_gain_pct.is_none(), "A26 now keeps a discrepancy term: {c:?}");
    let w = c.closing_w.expect("a closing power without a term");
    assert!(w > 0.0 && w < 300.0, "closing power {w:.0} W");
    assert!(c.gap_after_pct.abs() < 1.0, "own gap left {:+.1} %", c.gap_after_pct);
    let d = diagnosis::diagnose(&adj, &tum("TripA22").unwrap(), None).unwrap();
    assert!(d.gap_before_pct.abs() < 5.0, "A22 from A26: {:+.1} %", d.gap_before_pct);
    assert!(d.notes.iter().any(|n| n.contains("mean power error on its own trip")), "{:?}", d.notes);
}

/// A calibration that puts a constant at a bound no car reaches says so:
/// TripA15 (its motor loss factor at the floor, 0.02), not TripA22.
#[test]
fn real_i3_calibration_at_a_bound_says_so() {
    let (Some(a15), Some(a22)) = (tum("TripA15"), tum("TripA22")) else { return };
    let said = |t| diagnosis::calibrate(&i3(), t).unwrap().1.notes.into_iter().find(|n| n.contains("at its bound"));
    let n = said(&a15).expect("A15's calibration notes its bound");
    assert!(n.contains("motor_efficiency at 0.020") && !n.contains("driveline_loss"), "{n}");
    assert_eq!(said(&a22), None);
}

/// Why the summer-transfer target cannot be met from these logs
/// (docs/diagnosis.md, status): TripA15 and TripA16 are roughly the same
/// road driven the other way an hour later, in the rain, and the car drew
/// 1.38 times as much on A16. Calibrated on any one summer trip, the model
/// puts A16 at 1.100–1.105 times A15 (measured 2026-12-22), while both
/// within 5 % needs 1.25–1.53: the car's constants scale both legs alike,
/// and what parts them (a wind, by the out-and-back fit below) is not in
/// the logs.
#[test]
fn real_i3_no_one_calibration_fits_both_rainy_summer_legs_within_5_pct() {
    let (Some(a15), Some(a16)) = (tum("TripA15"), tum("TripA16")) else { return };
    for c in ["TripA15", "TripA16", "TripA22", "TripA26"] {
        let (adj, _) = diagnosis::calibrate(&i3(), &tum(c).unwrap()).unwrap();
        let (d15, d16) = (diagnosis::diagnose(&adj, &a15, None).unwrap(), diagnosis::diagnose(&adj, &a16, None).unwrap());
        let measured = d16.measured_kj / d15.measured_kj;
        let (lo, hi) = (measured * 0.95 / 1.05, measured * 1.05 / 0.95);
        assert!(measured > 1.3, "measured A16 / A15 {measured:.3}");
        let model = d16.simulated_kj / d15.simulated_kj;
        println!("calibrated on {c}: model A16 / A15 {model:.3}, measured {measured:.3} (both within 5 % needs {lo:.3}–{hi:.3})");
        assert!(model < lo, "calibrated on {c}: the model's A16 / A15 is {model:.3}, within what both legs within 5 % need ({lo:.3}–{hi:.3}): the transfer target may be reachable now");
    }
}

/// The summer pair TripA15 / TripA16 (an hour apart, roughly the reverse
/// road), fitted together as out and back: measured 2026-12-21, a headwind
/// of −2.86 ± 0.67 m/s on A15 (calibrated on A22) and −3.22 ± 1.23 m/s (on
/// A26), both legs then inside their ±4 % band; alone, A15 is called
/// `aero_drag` with the headwind tied, and with the two gaps' sum (−1.1 %
/// from A22) a pair judged on its whole gap would have needed no effect.
/// The torque does not back the wind (below).
#[test]
fn real_i3_summer_pair_fitted_as_out_and_back_names_a_wind() {
    for c in ["TripA22", "TripA26"] {
        let Some(cal) = tum(c) else { return };
        let (adj, _) = diagnosis::calibrate(&i3(), &cal).unwrap();
        let d = diagnosis::diagnose_with(&adj, &tum("TripA15").unwrap(), Some(&tum("TripA16").unwrap()), true).unwrap();
        let v = d.validation.unwrap();
        let j = v.out_and_back.unwrap();
        // At the motor shaft (the logs' torque) both legs need less than
        // the model (A15 −26 %, A16 −10 % from A22): the torque does not
        // show the wind's opposite signs (docs/diagnosis.md).
        let s = v.out_and_back_at_shaft.expect("the TU Munich logs have the motor torque");
        println!("from {c}: {}\nat the shaft: {}", j.text, s.text);
        assert!(s.out_gap_before_pct < 0.0 && s.back_gap_before_pct < 0.0, "from {c}: {}", s.text);
        assert!([s.out_gap_after_pct, s.back_gap_after_pct, s.gap_before_pct].iter().all(|x| x.is_finite()));
        assert_eq!(j.verdict, "headwind", "from {c}: {}", j.text);
        let w = j.params.iter().find(|p| p.name == "headwind").unwrap();
        assert!((-4.5..-2.0).contains(&w.magnitude) && w.uncertainty < 1.5, "from {c}: {}", j.text);
        assert!(j.out_gap_before_pct < -5.0 && j.back_gap_before_pct > 5.0, "from {c}: {}", j.text);
        assert!(j.out_gap_after_pct.abs() < 4.0 && j.back_gap_after_pct.abs() < 4.0, "from {c}: {}", j.text);
    }
}

#[test]
fn real_trips_never_give_nan_and_name_the_file_in_errors() {
    let Some(t) = tum("TripB26") else { return };
    let d = diagnosis::diagnose(&Adjusted::new(&i3()), &t, None).unwrap();
    let mut xs = vec![d.measured_kj, d.simulated_kj, d.gap_before_pct, d.gap_after_pct];
    xs.extend(d.where_.iter().flat_map(|w| [w.residual_kj, w.gap_share_pct, w.residual_after_kj, w.residual_after_heldout_kj]));
    xs.extend(d.effects.iter().flat_map(|e| e.params.iter().flat_map(|p| [p.magnitude, p.uncertainty]).chain([e.heldout_gap_after_pct, e.explained_pct])));
    xs.extend(d.windows.measured_kj.iter().chain(&d.windows.simulated_kj).chain(&d.windows.corrected_kj));
    assert!(xs.iter().all(|x| x.is_finite()), "non-finite figure");
    // A conventional car cannot be diagnosed from battery data.
    let camry = Vehicle::from_spec(&presets::preset("camry-2018").unwrap().in_form(ecoroute_model::model::Form::Thesis)).unwrap();
    let e = diagnosis::diagnose(&Adjusted::new(&camry), &t, None).unwrap_err().to_string();
    assert!(e.contains("TripB26.csv") && e.contains("fuel"), "{e}");
}

/// The ceiling any classifier has on the check's trips
/// (`diagnosis::separability`), on the quick set's i3 trips: a 2.5 kW
/// heater on UDDS stands far out of the noise and is told from every rival;
/// on the steady HWFET, tyres and a headwind are nearly the same force, and
/// under the elevation's drift even a classifier that knew the noise could
/// not always tell them apart (docs/diagnosis.md, *What any classifier could
/// reach*). Without noise, the model's own version of each effect fits the
/// generator's best.
#[test]
fn the_check_ceiling_separates_a_heater_but_not_tyres_from_a_headwind_on_the_highway() {
    use ecoroute_lab::separability;
    let cases = separability::run(&["i3-2014"], 1.0, true, 0).unwrap();
    assert_eq!(cases.len(), 3 * 5, "{cases:#?}");
    for c in &cases {
        for p in [c.p_found, c.p_beats_hardest, c.ceiling, c.independent] {
            assert!((0.0..=1.0).contains(&p), "{c:?}");
        }
        assert!(c.ceiling <= c.p_found && c.independent <= c.ceiling + 1e-12, "{c:?}");
        assert_eq!(c.noise_free_best.as_deref(), Some(c.injected.as_str()), "{c:?}");
    }
    let find = |route: &str, effect: &str| cases.iter().find(|c| c.route == route && c.injected == effect).unwrap_or_else(|| panic!("{route} {effect}"));
    let heater = find("EPA UDDS (Urban Dynamometer Driving Schedule)", "accessory_power");
    assert!(heater.ceiling > 0.99 && heater.signal_z > 10.0, "{heater:?}");
    let tyres = find("EPA HWFET (Highway Fuel Economy Test)", "rolling_resistance");
    assert!(tyres.ceiling < 0.9, "{tyres:?}");
    assert!(matches!(tyres.hardest_rival.as_deref(), Some("headwind" | "aero_drag")), "{tyres:?}");
}

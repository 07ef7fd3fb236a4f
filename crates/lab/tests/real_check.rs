//! The diagnosis on the shared real i3 trips, cross-validated
//! (`ecoroute_lab::real_check`, docs/diagnosis.md "On real trips"). The
//! real HVAC figures are issue 26's targets (≥ 80 % named `accessory_power`
//! within 30 % + 200 W of the logged power, median size error ≤ 15 %),
//! met here. The effect-free and added-effect figures miss theirs (≥ 90 %
//! `none`, ≥ 70 % named); what is asserted for them is today's count, so
//! that a change which loses a case fails — docs/diagnosis.md says why the
//! others are missed.
use ecoroute_lab::real_check::{self, tally};

#[test]
fn the_diagnosis_on_real_trips_it_was_not_calibrated_on() {
    let dir = real_check::default_dir();
    if !dir.exists() {
        panic!("the shared i3 trips are missing: {}", dir.display());
    }
    let cases = real_check::run(&dir, real_check::Torque::Moves).unwrap();
    let hvac = tally(cases.iter().filter(|c| c.kind == "hvac"));
    assert_eq!(hvac.n, 25);
    assert!(hvac.identified * 100 >= 80 * hvac.n, "real HVAC identified {} of {}", hvac.identified, hvac.n);
    let median = real_check::median_size_error_pct(cases.iter().filter(|c| c.kind == "hvac")).unwrap();
    assert!(median <= 15.0, "median HVAC size error {median:.1} %");
    let none = tally(cases.iter().filter(|c| c.kind == "none"));
    assert_eq!(none.n, 4);
    assert!(none.identified >= 3, "effect-free trips read `none`: {} of 4", none.identified);
    let added = tally(cases.iter().filter(|c| c.kind == "added"));
    assert_eq!(added.n, 24);
    assert!(added.identified >= 10, "added effects named with their size: {} of 24", added.identified);
    // The payloads the torque shows (`inertia`) are read from it.
    let mass = cases.iter().filter(|c| c.kind == "added" && c.truth == "mass" && c.identified()).count();
    assert!(mass >= 3, "payloads named from the torque: {mass} of 4");
}

/// Effects added to the battery power alone (the torque as logged): a road
/// effect shows behind the shaft, fitted there by its road pattern.
#[test]
fn effects_added_to_the_battery_alone_are_named_behind_the_shaft() {
    let cases = real_check::run(&real_check::default_dir(), real_check::Torque::Unchanged).unwrap();
    let added = tally(cases.iter().filter(|c| c.kind == "added"));
    assert!(added.identified >= 14, "added effects named with their size: {} of 24", added.identified);
    let none = tally(cases.iter().filter(|c| c.kind == "none"));
    assert!(none.identified >= 3, "effect-free trips read `none`: {} of 4", none.identified);
}

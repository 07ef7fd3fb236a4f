//! `synth` and `diagnose-check`, the development tools of `ecoroute-lab`.

use super::*;

pub(crate) fn cmd_diagnose_check(a: &DiagnoseCheckArgs) -> Result<(), Failure> {
    let noise = a.noise.unwrap_or(1.0);
    if !(0.0..=10.0).contains(&noise) {
        return Err(Failure::Usage(format!("--noise: expected a level from 0 to 10, got {noise}")));
    }
    // A developer's seed offset (other trips than the reported set), if set.
    const SEED_OFFSET: &str = "ECOROUTE_CHECK_SEED_OFFSET";
    let offset = match std::env::var(SEED_OFFSET) {
        Err(_) => 0,
        Ok(s) => s.trim().parse().map_err(|_| Error::input(SEED_OFFSET, format!("expected a whole number of at least 0, got `{s}`")))?,
    };
    let logs = ecoroute_lab::check::Logs { motor_torque: a.torque, engine_speed: a.engine_speed, way_back: a.way_back, model: a.model };
    if a.ceiling && (ecoroute_lab::check::Logs { model: None, ..logs }) != ecoroute_lab::check::Logs::default() {
        return Err(Failure::Usage("--ceiling is computed on the check's standard logs: leave out --torque, --engine-speed and --way-back".into()));
    }
    if a.ceiling && a.model.is_some_and(|m| m != Form::Thesis) {
        return Err(Failure::Usage("--ceiling is computed on the thesis form: leave out --model default".into()));
    }
    const CARS: [&str; 2] = ["i3-2014", "camry-2018"];
    let r = ecoroute_lab::check::run_with(&CARS, noise, a.quick, offset, logs)?;
    let ceiling = if a.ceiling { Some(ecoroute_lab::separability::run(&CARS, noise, a.quick, offset)?) } else { None };
    if a.json {
        match &ceiling {
            Some(c) => say!("{}", serde_json::to_string_pretty(&serde_json::json!({ "check": r, "ceiling": c })).expect("serializable")),
            None => say!("{}", serde_json::to_string_pretty(&r).expect("serializable")),
        }
        return Ok(());
    }
    for c in &r.calibrations {
        let list: Vec<String> = c.effects.iter().map(|p| format!("{} {}", p.name, diagnosis::magnitude_text(p.magnitude))).collect();
        say!("calibration on {}: {} (gap {:+.1} % -> {:+.1} %)", c.trip, list.join(", "), shown1(c.gap_before_pct), shown1(c.gap_after_pct));
    }
    say!("\n{} trips at noise level {noise}{}\n", r.cases.len(), if a.way_back { ", each with its way back, the two fitted together" } else { "" });
    say!("{}", r.confusion_markdown());
    say!("identified: {:.1} % of trips with an effect (target >= 90 %)", r.identification_pct);
    say!("  of them larger than their noise band: {} trips, {:.1} % identified", r.above_band_n, r.above_band_identification_pct);
    say!("  the effect is the verdict or a candidate it cannot be told apart from on the trip: {:.1} %", r.identified_or_tied_pct);
    say!("none: {:.1} % of trips without (target >= 90 %)", r.none_pct);
    say!("median magnitude error: {:.1} % (target <= 20 %)", r.median_magnitude_error_pct);
    say!("median held-out gap: {:.2} % before, {:.2} % after; median ratio after/before {:.2} (target <= 0.33)", r.median_gap_before_pct, r.median_gap_after_pct, r.median_gap_ratio);
    if let Some(c) = &ceiling {
        say!("\nthe ceiling: how many of these trips any classifier could name right, seeing the same windows with the same calibrated model and noise\n");
        say!("{}", ecoroute_lab::separability::markdown(c, &r.cases));
    }
    Ok(())
}

pub(crate) fn cmd_synth(a: &SynthArgs) -> Result<(), Failure> {
    use ecoroute_synth::{self as synth, Injection, Noise, SynthCar, Target};
    let spec = vehicle_spec(&a.vehicle)?;
    let car = SynthCar { log_motor_torque: a.torque, log_engine_speed: a.engine_speed, ..SynthCar::from_spec(&spec)? };
    let [route] = a.routes.as_slice() else {
        return Err(Failure::Usage("synth needs exactly one --route FILE".into()));
    };
    let target = Target::from_route(&load_route(route)?);
    let injection = match a.inject.as_deref() {
        None | Some("none") => Injection::None,
        Some(s) => {
            let (name, value) = s.split_once('=').ok_or_else(|| Failure::Usage(format!("--inject {s}: expected NAME=VALUE")))?;
            let x: f64 = value.parse().ok().filter(|x: &f64| x.is_finite()).ok_or_else(|| Failure::Usage(format!("--inject {s}: expected a number after `=`")))?;
            match name {
                "accessory_power" => Injection::AccessoryPower { watts: x },
                "mass" => Injection::Mass { kg: x },
                "headwind" => Injection::Headwind { mps: x },
                "regen_fraction" => Injection::RegenFraction { fraction: x },
                "rolling_resistance" => Injection::RollingResistance { factor: x },
                "aero_drag" => Injection::AeroDrag { factor: x },
                "cold_start" => Injection::ColdStart { ambient_c: x },
                other => return Err(Failure::Usage(format!("--inject: unknown effect `{other}`"))),
            }
        }
    };
    let noise = Noise { level: a.noise.unwrap_or(1.0) };
    let seed = a.seed.unwrap_or(1.0).max(0.0) as u64;
    let t = synth::try_generate(&car, &target, injection, noise, seed)?;
    let head = format!("# name: {}\n# synthetic: ecoroute synth, injected {} (truth {}), energy {:.0} kJ ({:.0} kJ without)\n", t.name, t.injection.name(), t.truth_magnitude.map_or("-".to_string(), |m| format!("{m:.4}")), t.energy_j / 1000.0, t.energy_without_j / 1000.0);
    write_stdout(&[&head, &t.csv])
}

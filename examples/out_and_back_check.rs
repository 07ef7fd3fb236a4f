//! Developer tool: the withheld-effect check's trips with the way back.
//! Every trip of the standard check (same seeds, so the single-trip
//! verdicts are the check's) is diagnosed alone, and fitted together with
//! the same road driven the other way (`Target::reversed`, its own seed,
//! a headwind turned round, every other effect the same) by
//! `diagnosis::out_and_back`. Prints, per injected effect, how often each
//! names it.
//!
//! `cargo run --release --example out_and_back_check -- [OFFSET] [PRESET...]`
//! (offset 0 and both presets by default; `CASES=1` lists every trip).
use std::collections::BTreeMap;

use ecoroute::diagnosis::{calibrate, check, diagnose, out_and_back};
use ecoroute::io::measured;
use ecoroute::synth::{self, Injection, Noise, SynthCar};
use ecoroute::vehicle::Vehicle;

/// Seed distance between a trip and its way back.
const BACK_SEED: u64 = 500_000;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let offset: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut ids: Vec<&str> = args.iter().skip(1).map(String::as_str).collect();
    if ids.is_empty() {
        ids = vec!["i3-2014", "camry-2018"];
    }
    let noise = Noise { level: 1.0 };
    // (vehicle, injected) → (trips, alone, together, as reported: together
    // where the trip alone named a headwind, which is when a diagnosis with
    // the way back as its validation trip fits the two together)
    let mut per: BTreeMap<(String, String), (usize, usize, usize, usize)> = BTreeMap::new();
    for id in ids {
        // The check's vehicle index, for its seeds.
        let vi = ["i3-2014", "camry-2018"].iter().position(|x| *x == id).expect("a preset of the check") as u64;
        let spec = ecoroute::presets::preset(id).expect("preset");
        let v = Vehicle::from_spec(&spec).expect("vehicle");
        let car = SynthCar::from_spec(&spec).expect("synthetic car");
        let winter = SynthCar { ambient_c: Some(check::HEATER_DAY_C), ..car.clone() };
        let bev = v.engine.is_none();
        let parse = |t: &synth::SynthTrip| measured::parse(&t.name, &t.csv).expect("synthetic log parses");
        let cal = synth::generate(&car, &check::calibration_target(), Injection::None, noise, offset + 1000 + vi);
        let (adj, _) = calibrate(&v, &parse(&cal)).expect("calibration");
        let mut seed = offset + 1 + 10_000 * vi;
        for target in check::targets(false) {
            let back_target = target.reversed();
            for inj in check::injections(bev, false) {
                seed += 1;
                let back_inj = match inj {
                    Injection::Headwind { mps } => Injection::Headwind { mps: -mps },
                    other => other,
                };
                let c = if bev && matches!(inj, Injection::AccessoryPower { .. }) { &winter } else { &car };
                let (out, back) = (parse(&synth::generate(c, &target, inj, noise, seed)), parse(&synth::generate(c, &back_target, back_inj, noise, seed + BACK_SEED)));
                let d = diagnose(&adj, &out, None).expect("diagnosis");
                let alone = d.verdict.clone();
                let wind_named = std::iter::once(&d.verdict).chain(&d.verdict_ties).any(|e| e == "headwind");
                let pair = out_and_back(&adj, &out, &back).expect("pair");
                let name = inj.name().to_string();
                let e = per.entry((id.to_string(), name.clone())).or_default();
                e.0 += 1;
                e.1 += usize::from(alone == name);
                e.2 += usize::from(pair.verdict == name);
                e.3 += usize::from(if wind_named { pair.verdict == name } else { alone == name });
                if std::env::var("CASES").is_ok() {
                    println!("case {id} {:<45} {name:<20} alone {alone:<20} together {:<20} ties {:?} | {}", target.name.chars().take(45).collect::<String>(), pair.verdict, pair.ties, pair.text);
                }
            }
        }
    }
    println!("| vehicle | injected | trips | identified alone | fitted with the way back | as reported (the pair where a headwind is named) |\n|---|---|---|---|---|---|");
    let mut tot = (0, 0, 0, 0);
    for ((id, name), (n, a, t, r)) in &per {
        println!("| {id} | {name} | {n} | {a} | {t} | {r} |");
        if name != "none" {
            tot = (tot.0 + n, tot.1 + a, tot.2 + t, tot.3 + r);
        }
    }
    let pct = |k: usize| 100.0 * k as f64 / tot.0.max(1) as f64;
    println!("\nwith an effect: {} trips, alone {} ({:.1} %), fitted with the way back {} ({:.1} %), as reported {} ({:.1} %)", tot.0, tot.1, pct(tot.1), tot.2, pct(tot.2), tot.3, pct(tot.3));
}

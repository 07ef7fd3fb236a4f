//! The diagnosis in one sentence a driver understands: how much more (or
//! less) the car used than the model predicted, and the effect that most
//! likely explains it, with its size in everyday units. No effect's code
//! name is in it (`accessory_power` is "extra load", `regen_fraction` the
//! share of the braking energy recovered).
//!
//! The sentence leads the page's diagnosis and the command's text; the
//! figures in it are the verdict's own (`Diagnosis::verdict_params`), so
//! it says what the tables below it say, in round numbers.

use crate::effects::{EffectKind, Verdict};
use crate::report::{Diagnosis, EffectReport, ParamReport};
use crate::text::{fixed, tie_hint};

/// The short name a sentence calls a bundled car by ("Your i3 used …"), by
/// preset id (a variant `id:variant` as its preset); another car is "car".
pub fn car_short_name(vehicle_id: &str) -> &'static str {
    match vehicle_id.split(':').next().unwrap_or_default() {
        "i3-2014" => "i3",
        "leaf-2013" => "Leaf",
        "camaro-bev" | "camaro-conv" | "camaro-phev" => "Camaro",
        "camry-2018" => "Camry",
        "sonata-2013" => "Sonata",
        "fusion-2012" => "Fusion",
        "chrysler300-2012" => "300",
        "volt-2012" => "Volt",
        "insight-2010" => "Insight",
        _ => "car",
    }
}

/// What the sentence is made of: the figures of a diagnosis (of a trip or of
/// a component table) that a driver needs.
#[derive(Debug, Clone)]
pub struct Said<'a> {
    /// The car's short name ([`car_short_name`]).
    pub car: &'a str,
    pub measured_kj: f64,
    pub simulated_kj: f64,
    /// The noise band the gap was judged against, ±% (None: not known).
    pub noise_band_pct: Option<f64>,
    pub mean_ambient_c: Option<f64>,
    pub verdict: Verdict,
    /// The verdict's fitted parameters, in the order of its effects.
    pub params: &'a [ParamReport],
    pub ties: &'a [EffectKind],
    /// Where a tie's magnitude is found: the candidates the verdict was
    /// chosen among, best first.
    pub candidates: &'a [EffectReport],
}

/// The diagnosis of a trip in one sentence ([`Said`] from its fields; the
/// ties' magnitudes from the candidates the verdict was chosen among: the
/// powertrain side's when the split at the motor shaft gave the verdict).
pub fn headline(d: &Diagnosis) -> String {
    let candidates = match &d.shaft {
        Some(s) if verdict_behind_shaft(d) => &s.powertrain.effects,
        _ => &d.effects,
    };
    say(&Said {
        car: car_short_name(&d.vehicle),
        measured_kj: d.measured_kj,
        simulated_kj: d.simulated_kj,
        noise_band_pct: Some(d.noise_band_pct),
        mean_ambient_c: d.mean_ambient_c,
        verdict: d.verdict,
        params: &d.verdict_params,
        ties: &d.verdict_ties,
        candidates,
    })
}

/// Fills a diagnosis' words from its figures: the headline, where each of
/// the verdict's magnitudes was fitted, and whether the split gave it.
pub fn fill(d: &mut Diagnosis) {
    d.verdict_behind_shaft = verdict_behind_shaft(d);
    d.verdict_params_where = d.verdict_params.iter().map(|p| fitted_where(d, p).to_string()).collect();
    d.headline = headline(d);
}

/// Whether the verdict is the split's (a BEV log with its motor torque):
/// the rule of `diagnose`, which takes the verdict from the split when the
/// powertrain side (behind the motor shaft) names an effect.
pub fn verdict_behind_shaft(d: &Diagnosis) -> bool {
    d.shaft.as_ref().is_some_and(|s| s.powertrain.verdict.effect().is_some() && s.powertrain.verdict == d.verdict)
}

/// Where a fitted parameter of the verdict was fitted, as a label for its
/// figure: behind the motor shaft (on the logged torque), in front of it
/// (the road's side), or on the whole gap.
pub fn fitted_where(d: &Diagnosis, p: &ParamReport) -> &'static str {
    match &d.shaft {
        Some(s) if verdict_behind_shaft(d) => {
            let on = |side: &crate::shaft::ShaftSide| side.verdict_effects.iter().any(|e| e.name() == p.name);
            if on(&s.powertrain) {
                "behind the motor shaft, fitted on the logged torque"
            } else {
                "in front of the motor shaft, on the road's side"
            }
        }
        _ => "on the whole gap",
    }
}

/// The sentence.
pub fn say(s: &Said) -> String {
    let your = format!("Your {}", s.car);
    let more = more_or_less(s.measured_kj, s.simulated_kj);
    match s.verdict {
        Verdict::None => match s.noise_band_pct {
            Some(b) => format!("{your} used what the model predicted, within ±{} % (the noise of this kind of trip)", round_pct(b)),
            None => format!("{your} used what the model predicted, within the noise of this kind of measurement"),
        },
        Verdict::Unexplained => format!("{your} used {more} than predicted, and none of the effects the diagnosis knows explains it"),
        Verdict::Effect(e) => {
            let named = effect_phrases(s, e);
            let mut out = format!("{your} used {more} than predicted: ");
            if s.ties.is_empty() {
                out += &format!("most likely {named}");
            } else {
                // "either A or B", "either A, B or C"
                let mut all: Vec<String> = vec![named];
                all.extend(s.ties.iter().map(|t| tie_phrase(s, *t)));
                let last = all.pop().unwrap_or_default();
                out += &format!("either {} or {last}", all.join(", "));
                if let Some(h) = tie_hint(s.verdict, s.ties) {
                    out += &format!("; {} would tell them apart", h.short);
                }
            }
            out
        }
    }
}

/// "31 % more" or "12 % less": the measured energy against the model's
/// (`(measured − model) / model`, as "more than predicted" reads).
fn more_or_less(measured_kj: f64, simulated_kj: f64) -> String {
    if !(simulated_kj.abs() > 0.0) {
        return "more".into();
    }
    let r = 100.0 * (measured_kj - simulated_kj) / simulated_kj.abs();
    format!("{} % {}", round_pct(r.abs()), if r >= 0.0 { "more" } else { "less" })
}

/// The verdict's effects in words, joined by "and" (a pair, or one effect
/// on each side of the motor shaft).
fn effect_phrases(s: &Said, first: EffectKind) -> String {
    let mut parts: Vec<String> = s.params.iter().filter_map(|p| EffectKind::from_name(&p.name).map(|e| phrase(e, p.magnitude, p.uncertainty, s.mean_ambient_c, used_more(s)))).collect();
    if parts.is_empty() {
        parts.push(bare(first));
    }
    parts.join(" and ")
}

/// A tie in words, with its own fit's magnitude when the candidates have it.
fn tie_phrase(s: &Said, e: EffectKind) -> String {
    s.candidates
        .iter()
        .find(|c| c.params.len() == 1 && c.params[0].name == e.name())
        .map_or_else(|| bare(e), |c| phrase(e, c.params[0].magnitude, c.params[0].uncertainty, s.mean_ambient_c, used_more(s)))
}

/// Whether the car used more than the model predicted.
fn used_more(s: &Said) -> bool {
    s.measured_kj >= s.simulated_kj
}

/// An effect in words without a size.
fn bare(e: EffectKind) -> String {
    match e {
        EffectKind::AccessoryPower => "an extra electrical or climate load",
        EffectKind::Mass => "more weight on board",
        EffectKind::AeroDrag => "more air drag",
        EffectKind::Headwind => "a headwind",
        EffectKind::RollingResistance => "tyres rolling harder",
        EffectKind::RegenFraction => "recovering another share of the braking energy",
        EffectKind::MotorEfficiency => "other motor losses",
        EffectKind::DrivelineLoss => "other losses in the gears and driveline",
        EffectKind::BatteryResistance => "another battery resistance",
        EffectKind::ColdStart => "a cold engine warming up",
        EffectKind::FuelCutoff => "the engine cutting off fuel while slowing down",
        EffectKind::EngineEfficiency => "an engine of another efficiency",
        EffectKind::EngineFriction => "other engine friction",
    }
    .into()
}

/// An effect of size `m` (± `u`, in the effect's unit) in words: its size
/// in everyday units, rounded ("about"), and what a driver may recognise it
/// as. `ambient_c` says what an extra load most likely is; `more`, that the
/// car used more than predicted (a share of braking recovered is then
/// "only" that share: less than the model's).
pub fn phrase(e: EffectKind, m: f64, u: f64, ambient_c: Option<f64>, more: bool) -> String {
    let pm = |text: String, extra: &str| -> String {
        let mut inner: Vec<String> = Vec::new();
        if !text.is_empty() {
            inner.push(format!("± {text}"));
        }
        if !extra.is_empty() {
            inner.push(extra.to_string());
        }
        if inner.is_empty() {
            String::new()
        } else {
            format!(" ({})", inner.join("; "))
        }
    };
    // A factor on a loss or a force: its change in per cent.
    let factor = |noun: &str, up: &str, down: &str, why_up: &str| -> String {
        let p = 100.0 * (m - 1.0);
        let (how, why) = if p >= 0.0 { (up, why_up) } else { (down, "") };
        format!("{noun} about {} % {how}{}", about(p.abs()), pm(unc(100.0 * u, " %"), why))
    };
    match e {
        EffectKind::AccessoryPower => {
            let size = power(m.abs());
            let what = if m < 0.0 {
                format!("about {size} less load than the model assumes")
            } else {
                let which = match ambient_c {
                    Some(t) if t < 10.0 => format!(", at {} °C probably cabin heating", fixed(t, 0)),
                    Some(t) if t > 22.0 => format!(", at {} °C probably the air conditioning", fixed(t, 0)),
                    _ => " from an accessory".to_string(),
                };
                format!("about {size} of extra load{which}")
            };
            format!("{what}{}", pm(power_unc(m.abs(), u), ""))
        }
        EffectKind::Mass => {
            let how = if m >= 0.0 { "more" } else { "less" };
            format!("about {} kg {how} on board{}", about(m.abs()), pm(unc(u, " kg"), ""))
        }
        EffectKind::Headwind => {
            let what = if m >= 0.0 { "headwind" } else { "tailwind" };
            format!("a {what} of about {} m/s{}", about(m.abs()), pm(unc(u, " m/s"), ""))
        }
        EffectKind::AeroDrag => {
            let p = 100.0 * (m - 1.0);
            let (how, why) = if p >= 0.0 { ("more", "a roof box, open windows?") } else { ("less", "") };
            format!("about {} % {how} air drag{}", about(p.abs()), pm(unc(100.0 * u, " %"), why))
        }
        EffectKind::RollingResistance => {
            let p = 100.0 * (m - 1.0);
            let (how, why) = if p >= 0.0 { ("harder", "pressure, cold or wet roads?") } else { ("more easily", "") };
            format!("tyres rolling about {} % {how}{}", about(p.abs()), pm(unc(100.0 * u, " %"), why))
        }
        EffectKind::RegenFraction => format!("recovering {}about {} % of the braking energy{}", if more { "only " } else { "" }, about(100.0 * m), pm(unc(100.0 * u, " %"), "")),
        EffectKind::MotorEfficiency => factor("motor and inverter losses", "higher", "lower", ""),
        EffectKind::DrivelineLoss => factor("losses in the gears and driveline", "higher", "lower", ""),
        EffectKind::BatteryResistance => factor("a battery resistance", "higher", "lower", "a cold or aged battery?"),
        EffectKind::EngineEfficiency => factor("an engine efficiency", "higher", "lower", ""),
        EffectKind::EngineFriction => factor("engine friction", "higher", "lower", ""),
        EffectKind::ColdStart => format!("a cold engine warming up (about {} kWh of extra fuel{})", about(m / 3600.0), comma_pm(unc(u / 3600.0, " kWh"))),
        EffectKind::FuelCutoff => format!("the engine cutting off fuel while slowing down (about {} % of the time{})", about(100.0 * m), comma_pm(unc(100.0 * u, " %"))),
    }
}

/// ", ± u" inside a parenthesis that has a size already ("" without one).
fn comma_pm(u: String) -> String {
    if u.is_empty() {
        u
    } else {
        format!(", ± {u}")
    }
}

/// A power in W or kW, to two significant digits.
fn power(w: f64) -> String {
    if w >= 1000.0 {
        format!("{} kW", about(w / 1000.0))
    } else {
        format!("{} W", about(w))
    }
}

/// A power's uncertainty in the unit [`power`] shows the power in, to one
/// significant digit ("" when not known).
fn power_unc(w: f64, u: f64) -> String {
    if w >= 1000.0 {
        unc(u / 1000.0, " kW")
    } else {
        unc(u, " W")
    }
}

/// A positive size rounded to two significant digits, as text.
pub fn about(x: f64) -> String {
    round_to(x, 2)
}

/// An uncertainty to one significant digit with its unit ("" when not known).
fn unc(u: f64, unit: &str) -> String {
    if u.is_finite() && u > 0.0 {
        format!("{}{unit}", round_to(u, 1))
    } else {
        String::new()
    }
}

/// A percentage as a sentence says it: to 0.1 below 1, else whole.
fn round_pct(p: f64) -> String {
    if p < 1.0 {
        fixed(p, 1)
    } else {
        fixed(p, 0)
    }
}

/// `x` to `sig` significant digits, without trailing zeros after the point.
fn round_to(x: f64, sig: i32) -> String {
    if !(x.is_finite()) || x == 0.0 {
        return "0".into();
    }
    let e = x.abs().log10().floor() as i32;
    let decimals = (sig - 1 - e).max(0) as usize;
    let scale = 10f64.powi(sig - 1 - e);
    let r = (x * scale).round() / scale;
    // Rounding up may add a digit (0.96 → 1.0): show it without the extra decimal.
    let d = if r.abs() >= 10f64.powi(e + 1) { decimals.saturating_sub(1) } else { decimals };
    let t = fixed(r, d);
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(name: &str, magnitude: f64, uncertainty: f64) -> ParamReport {
        ParamReport { name: name.into(), magnitude, unit: String::new(), uncertainty, at_bound: false }
    }

    fn said<'a>(verdict: &str, params: &'a [ParamReport], ties: &'a [EffectKind], candidates: &'a [EffectReport], ambient: Option<f64>) -> Said<'a> {
        Said { car: "i3", measured_kj: 11755.0, simulated_kj: 8962.0, noise_band_pct: Some(4.43), mean_ambient_c: ambient, verdict: Verdict::parse(verdict).unwrap(), params, ties, candidates }
    }

    fn single(name: &str, magnitude: f64, uncertainty: f64) -> EffectReport {
        EffectReport { name: name.into(), magnitude, unit: String::new(), uncertainty, params: vec![p(name, magnitude, uncertainty)], explained_pct: 0.0, heldout_gap_after_pct: 0.0, fit_improvement_pct: 0.0, cv_rmse_kj: 0.0, score_rel: 1.0, heldout_z: None, at_bound: false }
    }

    /// No code name of an effect (`accessory_power`, `c_rr`, ...) reaches a
    /// driver's sentence ("headwind" and "mass" are words too).
    fn no_code_names(s: &str) {
        for e in EffectKind::ALL.into_iter().filter(|e| e.name().contains('_')) {
            assert!(!s.contains(e.name()), "{s}");
        }
        for code in ["c_rr", "C_D", "_", "×"] {
            assert!(!s.contains(code), "{s}");
        }
    }

    /// A heater in winter: the extra load in kW, named as heating at 3 °C,
    /// its uncertainty in the same unit; "more" against the model's energy.
    #[test]
    fn an_extra_load_is_said_in_kilowatts_and_named_by_the_weather() {
        let params = [p("accessory_power", 1621.2, 105.2)];
        let s = say(&said("accessory_power", &params, &[], &[], Some(3.1)));
        assert_eq!(s, "Your i3 used 31 % more than predicted: most likely about 1.6 kW of extra load, at 3 °C probably cabin heating (± 0.1 kW)");
        no_code_names(&s);
        let hot = say(&said("accessory_power", &params, &[], &[], Some(28.4)));
        assert!(hot.contains("at 28 °C probably the air conditioning"), "{hot}");
        let mild = say(&said("accessory_power", &[p("accessory_power", 420.0, 60.0)], &[], &[], Some(16.0)));
        assert!(mild.ends_with("most likely about 420 W of extra load from an accessory (± 60 W)"), "{mild}");
        let unknown = say(&said("accessory_power", &params, &[], &[], None));
        assert!(unknown.contains("of extra load from an accessory"), "{unknown}");
    }

    /// Every effect is said with its size in everyday units, and none with
    /// its code name.
    #[test]
    fn every_effect_is_said_in_everyday_units() {
        let cases = [
            ("mass", 152.0, 30.0, "about 150 kg more on board (± 30 kg)"),
            ("headwind", 5.09, 2.7, "a headwind of about 5.1 m/s (± 3 m/s)"),
            ("headwind", -3.0, 1.0, "a tailwind of about 3 m/s (± 1 m/s)"),
            ("aero_drag", 1.3, 0.05, "about 30 % more air drag (± 5 %; a roof box, open windows?)"),
            ("rolling_resistance", 1.35, 0.19, "tyres rolling about 35 % harder (± 20 %; pressure, cold or wet roads?)"),
            ("rolling_resistance", 0.9, 0.0, "tyres rolling about 10 % more easily"),
            ("regen_fraction", 0.589, 0.045, "recovering only about 59 % of the braking energy (± 5 %)"),
            ("motor_efficiency", 1.4, 0.1, "motor and inverter losses about 40 % higher (± 10 %)"),
            ("driveline_loss", 1.5, 0.2, "losses in the gears and driveline about 50 % higher (± 20 %)"),
            ("battery_resistance", 1.8, 0.3, "a battery resistance about 80 % higher (± 30 %; a cold or aged battery?)"),
            ("cold_start", 900.0, 180.0, "a cold engine warming up (about 0.25 kWh of extra fuel, ± 0.05 kWh)"),
            ("fuel_cutoff", 0.8, 0.1, "the engine cutting off fuel while slowing down (about 80 % of the time, ± 10 %)"),
        ];
        for (name, m, u, words) in cases {
            let params = [p(name, m, u)];
            let s = say(&said(name, &params, &[], &[], Some(16.0)));
            assert!(s.ends_with(&format!("most likely {words}")), "{name}: {s}");
            no_code_names(&s);
        }
    }

    /// A pair is both effects joined by "and"; ties are "either … or …"
    /// with the drive that would tell them apart, each with its own size.
    #[test]
    fn a_pair_and_a_tie_are_said_as_such() {
        let pair = [p("accessory_power", 1609.0, 208.0), p("regen_fraction", 0.807, 0.032)];
        let s = say(&said("accessory_power", &pair, &[], &[], Some(3.0)));
        assert!(s.ends_with("most likely about 1.6 kW of extra load, at 3 °C probably cabin heating (± 0.2 kW) and recovering only about 81 % of the braking energy (± 3 %)"), "{s}");
        let tyres = [p("rolling_resistance", 1.2, 0.05)];
        let cands = [single("rolling_resistance", 1.2, 0.05), single("headwind", 3.2, 0.6)];
        let s = say(&said("rolling_resistance", &tyres, &[EffectKind::Headwind], &cands, Some(16.0)));
        assert!(s.ends_with("either tyres rolling about 20 % harder (± 5 %; pressure, cold or wet roads?) or a headwind of about 3.2 m/s (± 0.6 m/s); the same road driven the other way would tell them apart"), "{s}");
        no_code_names(&s);
        // Three: "either A, B or C".
        let s = say(&said("rolling_resistance", &tyres, &[EffectKind::Headwind, EffectKind::AeroDrag], &cands, Some(16.0)));
        assert!(s.contains("either tyres rolling about 20 % harder (± 5 %; pressure, cold or wet roads?), a headwind of about 3.2 m/s (± 0.6 m/s) or more air drag; the same road"), "{s}");
        // A tie the candidates do not list is named without a size.
        let s = say(&said("rolling_resistance", &tyres, &[EffectKind::AeroDrag], &[], Some(16.0)));
        assert!(s.contains("or more air drag; a drive at other speeds (town and motorway) would tell them apart"), "{s}");
    }

    /// `none` and `unexplained`, and a car that used less than predicted.
    #[test]
    fn none_unexplained_and_less_are_said_plainly() {
        let s = say(&said("none", &[], &[], &[], None));
        assert_eq!(s, "Your i3 used what the model predicted, within ±4 % (the noise of this kind of trip)");
        let mut u = said("unexplained", &[], &[], &[], None);
        u.measured_kj = 10080.0;
        u.simulated_kj = 9000.0;
        assert_eq!(say(&u), "Your i3 used 12 % more than predicted, and none of the effects the diagnosis knows explains it");
        let params = [p("regen_fraction", 0.95, 0.02)];
        let mut less = said("regen_fraction", &params, &[], &[], None);
        less.measured_kj = 8000.0;
        less.simulated_kj = 9000.0;
        assert_eq!(say(&less), "Your i3 used 11 % less than predicted: most likely recovering about 95 % of the braking energy (± 2 %)");
        let s = say(&said("accessory_power", &[p("accessory_power", -300.0, 50.0)], &[], &[], Some(3.0)));
        assert!(s.ends_with("most likely about 300 W less load than the model assumes (± 50 W)"), "{s}");
    }

    #[test]
    fn sizes_are_rounded_to_what_a_sentence_says() {
        assert_eq!(about(1.6212), "1.6");
        assert_eq!(about(139.0), "140");
        assert_eq!(about(0.963), "0.96");
        assert_eq!(about(9.96), "10");
        assert_eq!(about(0.0), "0");
        assert_eq!(about(3.0), "3");
        assert_eq!(unc(0.1052, " kW"), "0.1 kW");
        assert_eq!(unc(f64::NAN, " kW"), "");
        assert_eq!(car_short_name("i3-2014"), "i3");
        assert_eq!(car_short_name("leaf-2013:unscaled"), "Leaf");
        assert_eq!(car_short_name("my-own-car"), "car");
    }
}

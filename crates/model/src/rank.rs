//! Time-versus-energy ranking of routes (thesis Section 1 and 3.5: the route
//! is chosen "by weighting relative total energy consumption and travel
//! time"). Re-scoring needs only the summaries, never a re-simulation.
//!
//! score = w·ΔE + (1 − w)·ΔT, with ΔE = (E − E_best)/|E_best| and
//! ΔT = (T − T_best)/T_best the excess over the best route in each; w = 0
//! ranks by time alone, w = 1 by energy alone; 0 is a route best in both.
//! (|E_best| is floored at 1 kJ so routes that return energy still rank.)
//!
//! A route the model cannot drive with the vehicle (`Summary::not_drivable`:
//! the battery runs empty, or the powertrain lacks the power) is no choice
//! the driver has: it gets no rank, comes after every drivable route, and
//! the bests ΔE and ΔT are measured from are the drivable routes' (all the
//! routes' when none is drivable).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::sim::Summary;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// The energy of `Summary::energy_kj`.
    #[default]
    Energy,
    /// Well-to-wheel greenhouse gas, g.
    Ghg,
    /// Well-to-wheel petroleum energy use, kWh.
    Peu,
}

/// What ranking needs of a route's summary. The page sends the summaries of
/// its last evaluation back to re-rank; reading only these fields (the rest
/// are ignored) keeps the whole `Summary` deserializer out of its module.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RankInput {
    pub route: String,
    pub time_s: f64,
    pub energy_kj: f64,
    pub ghg_g: f64,
    pub peu_kwh: f64,
    /// Whether the summary has a `not_drivable` (its content is not read).
    #[serde(default, rename = "not_drivable", deserialize_with = "present")]
    pub not_drivable: bool,
}

/// True for any value present (a `null` is absent).
fn present<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<bool, D::Error> {
    Ok(Option::<serde::de::IgnoredAny>::deserialize(d)?.is_some())
}

impl From<&Summary> for RankInput {
    fn from(s: &Summary) -> Self {
        RankInput { route: s.route.clone(), time_s: s.time_s, energy_kj: s.energy_kj, ghg_g: s.ghg_g, peu_kwh: s.peu_kwh, not_drivable: s.not_drivable.is_some() }
    }
}

impl Objective {
    pub fn value(self, s: &RankInput) -> f64 {
        match self {
            Objective::Energy => s.energy_kj,
            Objective::Ghg => s.ghg_g,
            Objective::Peu => s.peu_kwh,
        }
    }
    /// The least |best value| a relative excess divides by (1 kJ, 0.1 g,
    /// 1e-4 kWh), so that routes that return energy still rank.
    pub fn floor(self) -> f64 {
        match self {
            Objective::Energy => 1.0,
            Objective::Ghg => 0.1,
            Objective::Peu => 1e-4,
        }
    }
    pub fn parse(s: &str) -> Result<Objective> {
        match s {
            "energy" => Ok(Objective::Energy),
            "ghg" => Ok(Objective::Ghg),
            "peu" => Ok(Objective::Peu),
            _ => Err(Error::field("rank", "objective", format!("expected energy, ghg or peu, got `{s}`"))),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ranked {
    pub route: String,
    /// 1 = best; None for a route the model cannot drive (it comes last).
    pub rank: Option<usize>,
    pub score: f64,
    pub time_s: f64,
    pub energy_kj: f64,
    pub objective_value: f64,
    /// Index of the route in the input.
    pub index: usize,
    /// Against the ranking's first route: its energy, % more (+) or less
    /// (−) than the first's, and its time, s longer (+) or shorter (−).
    /// What the page's line under each route says ("+18 % energy, +3 min").
    #[serde(default)]
    pub energy_vs_best_pct: f64,
    #[serde(default)]
    pub time_vs_best_s: f64,
}

/// Ranks summaries, best first. `weight` must be within 0..=1.
pub fn rank(summaries: &[Summary], weight: f64, objective: Objective) -> Result<Vec<Ranked>> {
    rank_inputs(&summaries.iter().map(RankInput::from).collect::<Vec<_>>(), weight, objective)
}

/// `rank` of what ranking reads from the summaries.
pub fn rank_inputs(summaries: &[RankInput], weight: f64, objective: Objective) -> Result<Vec<Ranked>> {
    if !(0.0..=1.0).contains(&weight) {
        return Err(Error::field("rank", "weight", format!("expected a number from 0 (fastest) to 1 (least energy), got {weight}")));
    }
    if summaries.is_empty() {
        return Ok(Vec::new());
    }
    let any_drivable = summaries.iter().any(|s| !s.not_drivable);
    let counted = || summaries.iter().filter(move |s| !any_drivable || !s.not_drivable);
    let e_best = counted().map(|s| objective.value(s)).fold(f64::INFINITY, f64::min);
    let t_best = counted().map(|s| s.time_s).fold(f64::INFINITY, f64::min);
    let floor = objective.floor();
    let mut out: Vec<Ranked> = summaries
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let e = objective.value(s);
            let de = (e - e_best) / e_best.abs().max(floor);
            let dt = if t_best > 0.0 { (s.time_s - t_best) / t_best } else { 0.0 };
            Ranked { route: s.route.clone(), rank: (!s.not_drivable).then_some(0), score: weight * de + (1.0 - weight) * dt, time_s: s.time_s, energy_kj: s.energy_kj, objective_value: e, index: i, energy_vs_best_pct: 0.0, time_vs_best_s: 0.0 }
        })
        .collect();
    out.sort_by(|a, b| a.rank.is_none().cmp(&b.rank.is_none()).then(a.score.total_cmp(&b.score)).then(a.index.cmp(&b.index)));
    for (k, r) in out.iter_mut().enumerate() {
        if r.rank.is_some() {
            r.rank = Some(k + 1);
        }
    }
    let (e1, t1) = (out[0].energy_kj, out[0].time_s);
    for r in &mut out {
        r.energy_vs_best_pct = if e1.abs() > 1e-9 { (r.energy_kj / e1 - 1.0) * 100.0 } else { 0.0 };
        r.time_vs_best_s = r.time_s - t1;
    }
    Ok(out)
}

/// The answer a ranking gives at first sight: the best route against the
/// runner-up, by the energy it saves and the time it costs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Versus {
    pub best: String,
    pub other: String,
    /// (1 − best's energy / other's) × 100: what the best saves, % (negative:
    /// it uses more, when time weighs more).
    pub energy_saved_pct: f64,
    /// best's time − other's, s (negative: it is faster).
    pub time_longer_s: f64,
}

/// Ranks 1 and 2 of a ranking (best first), compared; None for fewer than
/// two drivable routes.
pub fn versus(ranking: &[Ranked]) -> Option<Versus> {
    let mut drivable = ranking.iter().filter(|r| r.rank.is_some());
    let (b, o) = (drivable.next()?, drivable.next()?);
    Some(Versus { best: b.route.clone(), other: o.route.clone(), energy_saved_pct: (1.0 - b.energy_kj / o.energy_kj) * 100.0, time_longer_s: b.time_s - o.time_s })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::Route;
    use crate::{presets, simulate, SimOptions, Vehicle};

    fn input(route: &str, time_s: f64, energy_kj: f64, not_drivable: bool) -> RankInput {
        RankInput { route: route.into(), time_s, energy_kj, ghg_g: energy_kj, peu_kwh: energy_kj, not_drivable }
    }

    #[test]
    fn a_route_the_model_cannot_drive_is_last_unranked_and_not_the_best() {
        // "empty" would be best in both energy and time if it were drivable.
        let inputs = [input("slow", 900.0, 5000.0, false), input("empty", 500.0, 1000.0, true), input("fast", 600.0, 6000.0, false)];
        let r = rank_inputs(&inputs, 1.0, Objective::Energy).unwrap();
        assert_eq!(r.iter().map(|x| (x.route.as_str(), x.rank)).collect::<Vec<_>>(), vec![("slow", Some(1)), ("fast", Some(2)), ("empty", None)]);
        // The bests are the drivable routes': "slow" is 0 above the best energy.
        assert_eq!(r[0].score, 0.0);
        assert!((r[1].score - 0.2).abs() < 1e-12, "{}", r[1].score);
        assert!((r[1].energy_vs_best_pct - 20.0).abs() < 1e-9 && r[1].time_vs_best_s == -300.0, "{r:?}");
        let v = versus(&r).unwrap();
        assert_eq!((v.best.as_str(), v.other.as_str()), ("slow", "fast"));
        // By time the faster drivable route wins, never the undrivable one.
        let r = rank_inputs(&inputs, 0.0, Objective::Energy).unwrap();
        assert_eq!((r[0].route.as_str(), r[0].rank, r[0].score), ("fast", Some(1), 0.0));
        assert_eq!(r[2].rank, None);
    }

    #[test]
    fn one_drivable_route_has_no_runner_up_and_none_drivable_still_orders() {
        let r = rank_inputs(&[input("a", 600.0, 100.0, true), input("b", 700.0, 200.0, false)], 0.5, Objective::Energy).unwrap();
        assert_eq!((r[0].route.as_str(), r[0].rank), ("b", Some(1)));
        assert_eq!(versus(&r), None);
        let r = rank_inputs(&[input("a", 700.0, 300.0, true), input("b", 600.0, 200.0, true)], 1.0, Objective::Energy).unwrap();
        assert_eq!(r.iter().map(|x| (x.route.as_str(), x.rank)).collect::<Vec<_>>(), vec![("b", None), ("a", None)]);
        assert_eq!(r[0].score, 0.0);
    }

    #[test]
    fn rank_inputs_read_not_drivable_from_the_summary_json() {
        let base = r#""route":"r","time_s":1,"energy_kj":2,"ghg_g":3,"peu_kwh":4"#;
        let parse = |extra: &str| serde_json::from_str::<RankInput>(&format!("{{{base}{extra}}}")).unwrap().not_drivable;
        assert!(!parse(""));
        assert!(!parse(r#","not_drivable":null"#));
        assert!(parse(r#","not_drivable":{"why":"battery_empty","at_m":5.0,"reason":"x"}"#));
    }

    #[test]
    fn ranked_json_of_a_drivable_route_has_no_not_drivable_field() {
        let r = rank_inputs(&[input("a", 600.0, 100.0, false)], 0.5, Objective::Energy).unwrap();
        assert_eq!(serde_json::to_string(&r[0]).unwrap(), r#"{"route":"a","rank":1,"score":0.0,"time_s":600.0,"energy_kj":100.0,"objective_value":100.0,"index":0,"energy_vs_best_pct":0.0,"time_vs_best_s":0.0}"#);
    }

    /// A steady cruise of `km` at `kph`, flat.
    fn cruise(name: &str, km: f64, kph: f64) -> Route {
        let v = kph / 3.6;
        let n = |d: f64, s: f64| crate::route::Node { distance_m: d, speed_mps: s, grade_pct: 0.0, idle_s: 0.0 };
        Route::new(name, vec![n(0.0, 0.0), n(200.0, v), n(km * 1000.0 - 200.0, v), n(km * 1000.0, 0.0)]).unwrap()
    }

    #[test]
    fn a_bev_whose_battery_runs_empty_is_not_drivable_with_the_place_in_plain_words() {
        let v = Vehicle::from_spec(&presets::preset("leaf-2013").unwrap()).unwrap();
        let short = simulate(&v, &cruise("short", 20.0, 90.0), &SimOptions::default()).unwrap().summary;
        let long = simulate(&v, &cruise("long", 400.0, 90.0), &SimOptions::default()).unwrap().summary;
        assert_eq!(short.not_drivable, None);
        let nd = long.not_drivable.clone().expect("a Leaf cannot drive 400 km on one charge");
        assert_eq!(nd.why, crate::flows::NotDrivableWhy::BatteryEmpty);
        assert!(nd.at_m > 50_000.0 && nd.at_m < 400_000.0, "{}", nd.at_m);
        assert_eq!(nd.reason, format!("The battery runs empty {:.1} km in: this car cannot drive this route on one charge", nd.at_m / 1000.0));
        // The long route uses more energy, but even by time alone it is never ranked.
        let r = rank(&[long, short], 0.0, Objective::Energy).unwrap();
        assert_eq!((r[0].route.as_str(), r[0].rank, r[1].rank), ("short", Some(1), None));
    }

    #[test]
    fn the_insight_on_a_long_fast_route_is_not_drivable() {
        let v = Vehicle::from_spec(&presets::preset("insight-2010").unwrap()).unwrap();
        let s = simulate(&v, &cruise("long", 100.0, 120.0), &SimOptions::default()).unwrap().summary;
        let nd = s.not_drivable.expect("not drivable");
        assert!(nd.reason.starts_with("The battery runs empty") || nd.reason.starts_with("Needs more power"), "{}", nd.reason);
        assert!(!nd.reason.contains("Voc"), "{}", nd.reason);
    }

    #[test]
    fn a_moment_beyond_the_motor_is_a_warning_not_undrivable() {
        let mut w = crate::flows::Warnings::default();
        for _ in 0..3 {
            w.note(crate::flows::WarningKind::MotorTorque, 100.0, 10.0, 300.0);
        }
        assert_eq!(w.not_drivable(1000, false), None);
        for _ in 0..60 {
            w.note(crate::flows::WarningKind::BatteryPower, 200.0, 20.0, 90.0);
        }
        let nd = w.not_drivable(1000, false).unwrap();
        assert_eq!(nd.why, crate::flows::NotDrivableWhy::Power);
        assert_eq!(nd.reason, "Needs more power than the motor and battery can give for 6 % of the route, from 0.2 km in");
    }
}

//! Time-versus-energy ranking of routes (thesis Section 1 and 3.5: the route
//! is chosen "by weighting relative total energy consumption and travel
//! time"). Re-scoring needs only the summaries, never a re-simulation.
//!
//! score = w·ΔE + (1 − w)·ΔT, with ΔE = (E − E_best)/|E_best| and
//! ΔT = (T − T_best)/T_best the excess over the best route in each; w = 0
//! ranks by time alone, w = 1 by energy alone; 0 is a route best in both.
//! (|E_best| is floored at 1 kJ so routes that return energy still rank.)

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
}

impl From<&Summary> for RankInput {
    fn from(s: &Summary) -> Self {
        RankInput { route: s.route.clone(), time_s: s.time_s, energy_kj: s.energy_kj, ghg_g: s.ghg_g, peu_kwh: s.peu_kwh }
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
    /// 1 = best.
    pub rank: usize,
    pub score: f64,
    pub time_s: f64,
    pub energy_kj: f64,
    pub objective_value: f64,
    /// Index of the route in the input.
    pub index: usize,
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
    let e_best = summaries.iter().map(|s| objective.value(s)).fold(f64::INFINITY, f64::min);
    let t_best = summaries.iter().map(|s| s.time_s).fold(f64::INFINITY, f64::min);
    let floor = objective.floor();
    let mut out: Vec<Ranked> = summaries
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let e = objective.value(s);
            let de = (e - e_best) / e_best.abs().max(floor);
            let dt = if t_best > 0.0 { (s.time_s - t_best) / t_best } else { 0.0 };
            Ranked { route: s.route.clone(), rank: 0, score: weight * de + (1.0 - weight) * dt, time_s: s.time_s, energy_kj: s.energy_kj, objective_value: e, index: i }
        })
        .collect();
    out.sort_by(|a, b| a.score.total_cmp(&b.score).then(a.index.cmp(&b.index)));
    for (k, r) in out.iter_mut().enumerate() {
        r.rank = k + 1;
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
/// two routes.
pub fn versus(ranking: &[Ranked]) -> Option<Versus> {
    let (b, o) = (ranking.first()?, ranking.get(1)?);
    Some(Versus { best: b.route.clone(), other: o.route.clone(), energy_saved_pct: (1.0 - b.energy_kj / o.energy_kj) * 100.0, time_longer_s: b.time_s - o.time_s })
}

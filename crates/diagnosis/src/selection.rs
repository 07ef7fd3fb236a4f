//! Choosing the effect that explains a gap: each candidate fitted by
//! cross-validation and scored on held-out windows, with a penalty per
//! parameter, ties within a margin reported beside the verdict.

use crate::{effects, fit, noise};
use crate::vehicle::Vehicle;
use crate::effects::{EffectKind, Verdict};
use crate::fit::{Candidate, Observer};
use crate::text::shown1;
use crate::adjusted::Adjusted;
use crate::{STRONG_IMPROVEMENT, gap_pct, trip_band_pct};

/// Single candidates scoring within this share of the chosen model are
/// named in the verdict's reason as runners-up.
pub const RUNNER_UP_MARGIN: f64 = 0.05;

/// Pairs are tried among this many best single effects.
pub const PAIR_POOL: usize = 3;

/// The outcome of fitting every candidate to one set of observations.
pub struct Selection {
    pub baseline: Candidate,
    /// Best first (eligible ones before those at a bound).
    pub ranked: Vec<Candidate>,
    /// Index into `ranked` of the chosen model, if any.
    pub chosen: Option<usize>,
    pub verdict: Verdict,
    pub reason: String,
    pub gap_before_pct: f64,
    /// Single candidates scoring within [`RUNNER_UP_MARGIN`] of the chosen model.
    pub ties: Vec<EffectKind>,
    /// The trip's noise band, ±%.
    pub band_pct: f64,
}

/// Observer with fixed effects added first (a calibration).
pub struct WithFixed<'a> {
    pub inner: &'a dyn Observer,
    pub post: Vec<(EffectKind, f64)>,
}

impl Observer for WithFixed<'_> {
    fn measured(&self) -> &[f64] {
        self.inner.measured()
    }
    fn fold(&self) -> &[usize] {
        self.inner.fold()
    }
    fn n_folds(&self) -> usize {
        self.inner.n_folds()
    }
    fn weight(&self) -> &[f64] {
        self.inner.weight()
    }
    fn simulate(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> Vec<f64> {
        let mut all = self.post.clone();
        all.extend_from_slice(post);
        self.inner.simulate(v, &all)
    }
    fn noise(&self) -> Option<&noise::DriftNoise> {
        self.inner.noise()
    }
    fn restarts(&self) -> &[usize] {
        self.inner.restarts()
    }
}

/// Fits all candidates for `adj` to `obs` and chooses.
pub fn select(obs: &dyn Observer, adj: &Adjusted, fuel_kj: f64) -> Selection {
    select_with(obs, adj, fuel_kj, false, &[0])
}

/// Penalty per parameter when calibrating, on the held-out error: a
/// calibration fits the car's constants, so any parameter that predicts
/// unseen windows 2 % better is kept.
pub const CALIBRATION_LAMBDA: f64 = 0.02;

/// `calibrating`: candidates at a bound stay in the ranking by their score
/// and in the pool for pairs (a calibration may need an effect at its limit
/// and another on top; a diagnosis reports such a fit, it does not choose it).
///
/// `legs`: the first observation of each trip when several are fitted
/// together (`[0]` for one). Whether a gap is within the noise is judged
/// per trip, on the one furthest outside its band (two legs of one road
/// out and back can have gaps of opposite signs that cancel in their sum);
/// `gap_before_pct` is that trip's.
pub(crate) fn select_with(obs: &dyn Observer, adj: &Adjusted, fuel_kj: f64, calibrating: bool, legs: &[usize]) -> Selection {
    let wrapped = WithFixed { inner: obs, post: adj.post.clone() };
    let obs: &dyn Observer = &wrapped;
    let v = &adj.vehicle;
    let base = fit::baseline(obs, v);
    let m = obs.measured();
    let n = m.len();
    let ranges: Vec<std::ops::Range<usize>> = legs.iter().enumerate().map(|(k, &a)| a.min(n)..legs.get(k + 1).copied().unwrap_or(n).min(n)).collect();
    let leg_gap = |sim: &[f64], r: &std::ops::Range<usize>| gap_pct(m[r.clone()].iter().sum(), sim[r.clone()].iter().sum());
    // The trip furthest outside its band, its gap and band.
    let (worst, gap_before_pct, band) = ranges
        .iter()
        .enumerate()
        .map(|(k, r)| (k, leg_gap(&base.full_sim, r), trip_band_pct(adj.noise_gap_pct, r.len()).max(adj.band_floor_pct)))
        .max_by(|a, b| (a.1.abs() / a.2).total_cmp(&(b.1.abs() / b.2)))
        .unwrap_or((0, 0.0, trip_band_pct(adj.noise_gap_pct, n).max(adj.band_floor_pct)));
    let mut singles: Vec<Candidate> = offered(adj, fuel_kj, calibrating)
        .into_iter()
        .map(|e| fit::fit_single(obs, v, e, e.bounds(v, fuel_kj), e.neutral(v)))
        .collect();
    let lambda = if calibrating { CALIBRATION_LAMBDA } else { fit::LAMBDA_PER_PARAM };
    for c in singles.iter_mut() {
        c.score = c.cv_sse * (1.0 + lambda * c.params.len() as f64);
    }
    let key = |c: &Candidate| (c.any_at_bound() && !calibrating, c.score);
    singles.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal));
    let pool: Vec<&Candidate> = singles.iter().filter(|c| calibrating || !c.any_at_bound()).take(PAIR_POOL).collect();
    let mut pairs = Vec::new();
    for i in 0..pool.len() {
        for j in i + 1..pool.len() {
            pairs.push(fit::fit_pair(obs, v, pool[i], pool[j]));
        }
    }
    for c in pairs.iter_mut() {
        c.score = c.cv_sse * (1.0 + lambda * c.params.len() as f64);
    }
    let mut ranked: Vec<Candidate> = singles.into_iter().chain(pairs).collect();
    ranked.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap_or(std::cmp::Ordering::Equal));
    let improvement = |c: &Candidate| 1.0 - c.cv_sse / base.cv_sse.max(1e-300);
    let mut best_at = Some(0).filter(|_| ranked.first().is_some_and(|c| (calibrating || !c.any_at_bound()) && c.score < base.score));
    best_at = best_at.filter(|&i| calibrating || gap_before_pct.abs() > band || improvement(&ranked[i]) >= STRONG_IMPROVEMENT);
    // A gap beyond the band that no candidate follows window by window (the
    // windows' own noise is larger than the effect's shape) may still be
    // closed on held-out windows by one: the best-ranked candidate whose
    // held-out gap is within the band is named, as closing the gap only.
    let closes_only = best_at.is_none() && !calibrating && gap_before_pct.abs() > band;
    if closes_only {
        best_at = ranked.iter().position(|c| !c.any_at_bound() && ranges.get(worst).is_some_and(|r| leg_gap(&c.heldout_sim, r).abs() <= band));
    }
    let closes_only = closes_only && best_at.is_some();
    let best = best_at.map(|i| &ranked[i]);
    let mut ties = Vec::new();
    // Several trips: the one the band was judged on.
    let the_gap = if ranges.len() > 1 { format!("the gap of trip {} of {} (the furthest outside its band)", worst + 1, ranges.len()) } else { "the gap".to_string() };
    let (chosen, verdict, reason) = match best {
        Some(c) => {
            let after = ranges.get(worst).map_or(0.0, |r| leg_gap(&c.heldout_sim, r));
            // (shown as text to 0.1 %; the decisions below use the values themselves)
            let (after_shown, gap_shown) = (shown1(after), shown1(gap_before_pct));
            if !calibrating && gap_before_pct.abs() > band && after.abs() > 0.5 * gap_before_pct.abs() {
                (None, Verdict::Unexplained, format!("the best candidate, {}, leaves {after_shown:+.1} % of a {gap_shown:+.1} % gap on held-out windows", c.name()))
            } else {
                // A pair is named by its member that is best alone.
                let primary = c.params.iter().map(|p| p.effect).min_by(|a, b| {
                    let s = |e: EffectKind| ranked.iter().find(|r| r.params.len() == 1 && r.params[0].effect == e).map_or(f64::INFINITY, |r| r.score);
                    s(*a).total_cmp(&s(*b))
                });
                let name = primary.map_or(Verdict::Unexplained, Verdict::Effect);
                // Near-collinear candidates (rolling resistance, headwind,
                // aero drag, driveline loss on steady driving) can score
                // alike: they are named as runners-up, not hidden.
                ties = ranked
                    .iter()
                    .filter(|r| r.params.len() == 1 && !r.any_at_bound() && r.score <= (1.0 + RUNNER_UP_MARGIN) * c.score)
                    .map(|r| r.params[0].effect)
                    .filter(|e| !c.params.iter().any(|p| p.effect == *e))
                    .collect();
                let close: Vec<&str> = ties.iter().map(|e| e.name()).collect();
                let tie = if close.is_empty() { String::new() } else { format!("; {} score{} within {:.0} % of it (hard to tell apart on this trip)", close.join(", "), if close.len() == 1 { "s" } else { "" }, 100.0 * RUNNER_UP_MARGIN) };
                let why = if closes_only {
                    format!("{} closes the gap on held-out windows to {after_shown:+.1} % of {gap_shown:+.1} % (within the band ±{band:.1} %), though no candidate follows the windows one by one better than the model as it is{tie}", c.name())
                } else {
                    format!("{} lowers the held-out error by {:.0} % (penalty {:.0} % per parameter) and leaves {after_shown:+.1} % of the {gap_shown:+.1} % gap{tie}", c.name(), 100.0 * (1.0 - c.cv_sse / base.cv_sse.max(1e-300)), 100.0 * fit::LAMBDA_PER_PARAM)
                };
                (best_at, name, why)
            }
        }
        None if gap_before_pct.abs() <= band => (None, Verdict::None, format!("{the_gap} is {:+.1} %, within the noise band ±{band:.1} %, and no candidate predicts held-out windows more than {:.0} % better", shown1(gap_before_pct), 100.0 * STRONG_IMPROVEMENT)),
        None => (None, Verdict::Unexplained, format!("{the_gap} is {:+.1} % but no candidate predicts held-out windows better than the model as it is", shown1(gap_before_pct))),
    };
    Selection { baseline: base, ranked, chosen, verdict, reason, gap_before_pct, ties, band_pct: band }
}

/// The single effects a diagnosis (or, `calibrating`, a calibration) of a
/// trip fits for `adj`'s vehicle: a cold start and fuel cut-off only with
/// fuel in the comparison; a diagnosis never a constant the calibration
/// fixed or one only a calibration fits; a calibration no road load and no
/// cold start.
pub fn offered(adj: &Adjusted, fuel_kj: f64, calibrating: bool) -> Vec<EffectKind> {
    effects::candidates(&adj.vehicle)
        .into_iter()
        .filter(|e| !(matches!(e, EffectKind::ColdStart | EffectKind::FuelCutoff) && fuel_kj <= 0.0))
        .filter(|e| calibrating || (!e.is_calibration_only() && !adj.fixed.contains(e)))
        .filter(|e| !calibrating || !e.is_road_load())
        // A cold start is the state of one trip's engine, not a constant of
        // the car: carried into the calibration it would add warm-up fuel to
        // every trip diagnosed with it.
        .filter(|e| !calibrating || *e != EffectKind::ColdStart)
        .collect()
}

/// The chosen model's effects (empty for none/unexplained).
pub fn chosen_effects(sel: &Selection) -> Vec<(EffectKind, f64)> {
    sel.chosen.map(|i| sel.ranked[i].effects()).unwrap_or_default()
}

/// The constants a calibration fits first, by powertrain.
pub(crate) fn powertrain_constants(v: &Vehicle) -> Vec<EffectKind> {
    use crate::vehicle::PowertrainKind::*;
    match v.kind {
        Conventional => vec![EffectKind::EngineEfficiency, EffectKind::EngineFriction],
        Bev => vec![EffectKind::MotorEfficiency, EffectKind::DrivelineLoss],
        Phev => vec![EffectKind::EngineEfficiency, EffectKind::MotorEfficiency],
    }
    .into_iter()
    .filter(|e| e.applies(v))
    .collect()
}

//! Two trips of one road, one each way, fitted together.
//!
//! On one steady trip a headwind and a road-load factor (tyres, drag) are
//! nearly the same extra force, and the elevation's drift hides what little
//! tells them apart (docs/diagnosis.md, "What limits the check now"). Driven
//! back, they part: tyres, drag, a load or a heater are the same on both
//! legs, but a headwind on the way out is a tailwind on the way back. So the
//! two legs' windows are fitted as one set of observations, every candidate
//! with one magnitude for both legs — a headwind `w` on the first and `−w`
//! on the second — with the same folds, penalty and choice as one trip's
//! diagnosis (`super::select`).

use serde::Serialize;

use super::effects::EffectKind;
use super::fit::Observer;
use super::noise::DriftNoise;
use super::{chosen_effects, effect_reports, fuel_kj, gap_pct, select_with, shown1, Adjusted, ParamReport, TripData, RUNNER_UP_MARGIN};
use crate::effects::Verdict;
use crate::vehicle::Vehicle;

/// What the two legs say together.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutAndBack {
    /// An effect name, `none` or `unexplained`, as a single trip's verdict.
    pub verdict: Verdict,
    /// The chosen model's parameters (a headwind as on the first trip).
    pub params: Vec<ParamReport>,
    /// Single effects scoring within the runner-up margin of the choice.
    pub ties: Vec<EffectKind>,
    pub reason: String,
    /// Both legs together, before and with the effect (held out), %
    /// (opposite gaps of a wind cancel here: see the legs' own).
    pub gap_before_pct: f64,
    pub gap_after_pct: f64,
    /// Each leg's gap before and held out with the effect, %.
    pub out_gap_before_pct: f64,
    pub back_gap_before_pct: f64,
    pub out_gap_after_pct: f64,
    pub back_gap_after_pct: f64,
    /// The same in words, for reports.
    pub text: String,
}

/// Both legs' windows, the second run with the wind turned round.
struct Legs<'a> {
    out: &'a TripData,
    back: &'a TripData,
    measured: Vec<f64>,
    fold: Vec<usize>,
    weight: Vec<f64>,
    restarts: [usize; 1],
    /// The calibrated vehicle's own headwind (the still air of both legs), m/s.
    calm_mps: f64,
}

impl Observer for Legs<'_> {
    fn measured(&self) -> &[f64] {
        &self.measured
    }
    fn fold(&self) -> &[usize] {
        &self.fold
    }
    fn n_folds(&self) -> usize {
        self.out.n_folds()
    }
    fn weight(&self) -> &[f64] {
        &self.weight
    }
    fn simulate(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> Vec<f64> {
        let mut e = self.out.simulate(v, post);
        let mut turned = v.clone();
        turned.glider.headwind_mps = 2.0 * self.calm_mps - v.glider.headwind_mps;
        e.extend(self.back.simulate(&turned, post));
        e
    }
    fn noise(&self) -> Option<&DriftNoise> {
        self.out.noise()
    }
    fn restarts(&self) -> &[usize] {
        &self.restarts
    }
}

/// Fits `out` and `back` (the same road driven the other way, prepared as
/// a diagnosis prepares a trip: the calibration's discrepancy and drift
/// set) together for the calibrated vehicle `adj`.
pub fn fit(adj: &Adjusted, out: &TripData, back: &TripData) -> OutAndBack {
    let cat = |a: &[f64], b: &[f64]| a.iter().chain(b).copied().collect::<Vec<f64>>();
    let legs = Legs {
        out,
        back,
        measured: cat(&out.measured_j, &back.measured_j),
        fold: out.fold.iter().chain(&back.fold).copied().collect(),
        weight: cat(&out.weight, &back.weight),
        restarts: [out.measured_j.len()],
        calm_mps: adj.vehicle.glider.headwind_mps,
    };
    let n_out = out.measured_j.len();
    let sel = select_with(&legs, adj, fuel_kj(out, adj) + fuel_kj(back, adj), false, &[0, n_out]);
    let reports = effect_reports(&sel, &legs);
    let heldout = sel.chosen.map_or_else(|| sel.baseline.full_sim.clone(), |i| sel.ranked[i].heldout_sim.clone());
    let leg_gap = |m: &[f64], s: &[f64]| gap_pct(m.iter().sum(), s.iter().sum());
    let gap_after_pct = leg_gap(&legs.measured, &heldout);
    let base = &sel.baseline.full_sim;
    let (out_gap_before_pct, back_gap_before_pct) = (leg_gap(&out.measured_j, &base[..n_out]), leg_gap(&back.measured_j, &base[n_out..]));
    let out_gap_after_pct = leg_gap(&out.measured_j, &heldout[..n_out]);
    let back_gap_after_pct = leg_gap(&back.measured_j, &heldout[n_out..]);
    let params = sel.chosen.map(|i| reports[i].params.clone()).unwrap_or_default();
    let ties = sel.ties.clone();
    let said = if chosen_effects(&sel).is_empty() {
        format!("{}: {}", if sel.verdict == "none" { "no effect needed" } else { "not explained by any candidate" }, sel.reason)
    } else {
        let named: Vec<String> = params
            .iter()
            .map(|p| {
                let wind = match p.name == EffectKind::Headwind.name() {
                    true if p.magnitude >= 0.0 => " (against the first trip, behind the second)",
                    true => " (behind the first trip, against the second)",
                    false => "",
                };
                format!("{} {}", p.name, p.text()) + wind
            })
            .collect();
        let tie = if ties.is_empty() { String::new() } else { format!("; {} score{} within {:.0} % of it", ties.iter().map(|e| e.name()).collect::<Vec<_>>().join(", "), if ties.len() == 1 { "s" } else { "" }, 100.0 * RUNNER_UP_MARGIN) };
        format!("{}: on held-out windows the first trip's gap goes from {:+.1} % to {:+.1} %, the second's from {:+.1} % to {:+.1} %{tie}", named.join(" and "), shown1(out_gap_before_pct), shown1(out_gap_after_pct), shown1(back_gap_before_pct), shown1(back_gap_after_pct))
    };
    let text = format!("fitted together as one road out and back (one magnitude for both, a headwind turning round), the two trips say {said}");
    OutAndBack { verdict: sel.verdict, params, ties, reason: sel.reason.clone(), gap_before_pct: leg_gap(&legs.measured, base), gap_after_pct, out_gap_before_pct, back_gap_before_pct, out_gap_after_pct, back_gap_after_pct, text }
}


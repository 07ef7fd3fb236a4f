//! How well *any* classifier could tell the withheld-effect check's effects
//! apart, given the trip's windows and their noise: a ceiling for the
//! identification figure that does not depend on this diagnosis' choices
//! (folds, penalty, ties, band).
//!
//! For one check trip the generator gives the same trip with and without
//! its effect, with the same seed (same driver, same sensor noise). The
//! effect's own signal in the windows is then Δ = R − R₀: the calibrated
//! model's residual on the trip with the effect minus that on the trip
//! without. R₀ is what the diagnosis must see through (sensor noise, the
//! elevation's drift, the model's own error on that route); its whitened
//! size per window, s² = ‖W·R₀‖²/n (`W` the calibration's whitening,
//! `noise::DriftNoise`, and the window weights), is the noise scale.
//!
//! Each candidate b is fitted, on all windows, to the noise-free trip
//! (model + Δ), leaving a whitened misfit SSE_b; the injected effect a
//! leaves SSE_a (what the model's version of the effect cannot follow of
//! the generator's). Telling a from b with noise of scale s is a test
//! between two signals ‖W·(S_a − S_b)‖ apart; the generalised likelihood
//! ratio SSE_b − SSE_a then has mean SSE_b − SSE_a and standard deviation
//! 2·s·‖W·(S_a − S_b)‖ (linearised; for one-parameter linear signatures
//! and Δ on a's it is the textbook Φ(−d/2s)), so
//!
//!   P(a beats b) = Φ((SSE_b − SSE_a) / (2·s·‖W·(S_a − S_b)‖)).
//!
//! Being found at all is a test against no effect at a 10 % false-alarm
//! rate on one degree of freedom (the most lenient such test):
//! P(found) = Φ(‖W·S_a‖/s − 1.645).
//!
//! The trip's ceiling is min(P(found), min_b P(a beats b)): identifying a
//! needs every one of these, so no classifier that sees these windows with
//! this noise does better on average (within the Gaussian, linearised
//! picture; the bound is generous: it knows the noise, fits on all
//! windows, and takes the most lenient detection test). The product of the
//! same probabilities is the estimate for rivals that err independently.

use serde::Serialize;

use ecoroute_diagnosis::effects::EffectKind;
use ecoroute_diagnosis::fit::{self, Observer};
use ecoroute_diagnosis::noise::DriftNoise;
use ecoroute_diagnosis::{fuel_kj, offered, prepared, Adjusted, WithFixed};
use crate::error::Result;
use crate::io::measured;
use crate::synth::Noise;
use crate::vehicle::Vehicle;

/// One check trip's separability.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseSeparability {
    pub vehicle: String,
    pub route: String,
    pub injected: String,
    /// Noise scale: the no-effect residual's whitened mean square per window.
    pub noise_scale2: f64,
    /// ‖W·S_a‖/s: the injected effect's signal against the noise.
    pub signal_z: f64,
    /// P(found): the signal beats a 10 % false-alarm test.
    pub p_found: f64,
    /// The rival hardest to tell from the effect, and P(the effect beats it).
    pub hardest_rival: Option<String>,
    pub p_beats_hardest: f64,
    /// min(P(found), P(beats every rival)): the trip's ceiling.
    pub ceiling: f64,
    /// P(found) × Π_b P(a beats b).
    pub independent: f64,
    /// The candidate that fits the noise-free trip best: when it is not the
    /// injected effect, the model's version of that effect follows the
    /// generator's less well than a rival does, with no noise at all.
    pub noise_free_best: Option<String>,
}

/// Φ, the standard normal distribution function (Abramowitz–Stegun 7.1.26
/// for erfc, |error| < 1.5·10⁻⁷).
pub fn normal_cdf(x: f64) -> f64 {
    if !x.is_finite() {
        return if x > 0.0 { 1.0 } else if x < 0.0 { 0.0 } else { 0.5 };
    }
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * z);
    let poly = t * (0.254_829_592 + t * (-0.284_496_736 + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erfc = poly * (-z * z).exp();
    if x >= 0.0 {
        1.0 - 0.5 * erfc
    } else {
        0.5 * erfc
    }
}

/// The one-sided z of the 10 % false-alarm test on one degree of freedom
/// (χ²₁ at 0.90 is 2.706 = 1.645²).
pub const DETECTION_Z: f64 = 1.644_854;

/// P(a beats b) from the two misfits, the signatures' whitened distance and
/// the noise scale s (all in the same whitened units; see the module).
pub fn p_beats(sse_a: f64, sse_b: f64, distance: f64, s: f64) -> f64 {
    if distance <= 0.0 || s <= 0.0 {
        // The same signal: a coin toss, unless a fits strictly better.
        return if sse_b > sse_a { 1.0 } else if sse_b < sse_a { 0.0 } else { 0.5 };
    }
    normal_cdf((sse_b - sse_a) / (2.0 * s * distance))
}

/// An observer whose measurement is given (the noise-free trip), on another
/// observer's windows, folds, weights and noise model.
struct Given<'a> {
    inner: &'a dyn Observer,
    measured: Vec<f64>,
}

impl Observer for Given<'_> {
    fn measured(&self) -> &[f64] {
        &self.measured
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
        self.inner.simulate(v, post)
    }
    fn noise(&self) -> Option<&DriftNoise> {
        self.inner.noise()
    }
    fn restarts(&self) -> &[usize] {
        self.inner.restarts()
    }
}

/// Whitened weighted squared distance between two window series on `obs`.
fn dist2(obs: &dyn Observer, x: &[f64], y: &[f64]) -> f64 {
    let g = Given { inner: obs, measured: x.to_vec() };
    fit::sse_all(&g, y)
}

/// The separability of one trip: `with` and `without` the same trip with
/// and without `injected`, same seed.
pub fn case(adj: &Adjusted, id: &str, route: &str, injected: EffectKind, with: &measured::MeasuredTrip, without: &measured::MeasuredTrip) -> Result<Option<CaseSeparability>> {
    let (dw, d0) = (prepared(adj, with)?, prepared(adj, without)?);
    if dw.measured_j.len() != d0.measured_j.len() {
        return Ok(None);
    }
    let fuel = fuel_kj(&dw, adj);
    let ow = WithFixed { inner: &dw, post: adj.post.clone() };
    let o0 = WithFixed { inner: &d0, post: adj.post.clone() };
    let v = &adj.vehicle;
    let (mw, m0) = (fit::evaluate(&ow, v, &[]), fit::evaluate(&o0, v, &[]));
    let n = mw.len() as f64;
    let s2 = fit::sse_all(&o0, &m0) / n.max(1.0);
    let s = s2.sqrt();
    // The noise-free trip: the model plus the effect's own signal Δ.
    let clean: Vec<f64> = (0..mw.len()).map(|i| mw[i] + (dw.measured_j[i] - mw[i]) - (d0.measured_j[i] - m0[i])).collect();
    let p = Given { inner: &ow, measured: clean };
    let fits: Vec<(EffectKind, f64, Vec<f64>)> = offered(adj, fuel, false)
        .into_iter()
        .map(|e| {
            let c = fit::fit_single(&p, v, e, e.bounds(v, fuel), e.neutral(v));
            let sse = fit::sse_all(&p, &c.full_sim);
            (e, sse, c.full_sim)
        })
        .collect();
    let Some((_, sse_a, sim_a)) = fits.iter().find(|f| f.0 == injected).cloned() else {
        return Ok(Some(CaseSeparability { vehicle: id.into(), route: route.into(), injected: injected.name().into(), noise_scale2: s2, signal_z: 0.0, p_found: 0.0, hardest_rival: None, p_beats_hardest: 0.0, ceiling: 0.0, independent: 0.0, noise_free_best: None }));
    };
    let signal_z = if s > 0.0 { dist2(&p, &sim_a, &mw).sqrt() / s } else { f64::INFINITY };
    let p_found = normal_cdf(signal_z - DETECTION_Z);
    let mut hardest: Option<(String, f64)> = None;
    let mut independent = p_found;
    for (e, sse_b, sim_b) in fits.iter().filter(|f| f.0 != injected) {
        let pb = p_beats(sse_a, *sse_b, dist2(&p, &sim_a, sim_b).sqrt(), s);
        independent *= pb;
        if hardest.as_ref().map_or(true, |h| pb < h.1) {
            hardest = Some((e.name().to_string(), pb));
        }
    }
    let p_hard = hardest.as_ref().map_or(1.0, |h| h.1);
    let noise_free_best = fits.iter().min_by(|x, y| x.1.total_cmp(&y.1)).map(|f| f.0.name().to_string());
    Ok(Some(CaseSeparability {
        vehicle: id.into(),
        route: route.into(),
        injected: injected.name().into(),
        noise_scale2: s2,
        signal_z,
        p_found,
        hardest_rival: hardest.map(|h| h.0),
        p_beats_hardest: p_hard,
        ceiling: p_found.min(p_hard),
        independent,
        noise_free_best,
    }))
}

/// Every trip with an effect of the check (as `check::run_with` with the
/// standard logs) and its separability.
pub fn run(vehicle_ids: &[&str], noise_level: f64, quick: bool, offset: u64) -> Result<Vec<CaseSeparability>> {
    let mut out = Vec::new();
    crate::check::each_case(vehicle_ids, Noise { level: noise_level }, quick, offset, crate::check::Logs::default(), |_| {}, |c| {
        let Some(kind) = crate::check::truth(c.injection).effect() else { return Ok(()) };
        let st = &c.trip;
        let (mw, m0) = (measured::parse(&st.name, &st.csv)?, measured::parse(&st.name, &st.csv_without)?);
        if let Some(r) = case(c.adj, c.vehicle_id, &c.target.name, kind, &mw, &m0)? {
            out.push(r);
        }
        Ok(())
    })?;
    Ok(out)
}

/// The ceiling by car and effect, next to what the diagnosis named on the
/// same trips (`method`, the check's cases of the same seeds and noise), as
/// a markdown table, then one line per car and one for all.
pub fn markdown(cases: &[CaseSeparability], method: &[crate::check::CaseResult]) -> String {
    use std::collections::BTreeMap;
    use std::fmt::Write;
    let named = |v: &str, inj: Option<&str>| method.iter().filter(|c| c.vehicle == v && c.injected != "none" && inj.map_or(true, |i| c.injected == i) && c.identified == c.injected).count();
    let mut groups: BTreeMap<(&str, &str), Vec<&CaseSeparability>> = BTreeMap::new();
    for c in cases {
        groups.entry((c.vehicle.as_str(), c.injected.as_str())).or_default().push(c);
    }
    let own = |cs: &[&CaseSeparability]| cs.iter().filter(|c| c.noise_free_best.as_deref() == Some(c.injected.as_str())).count();
    let mut out = String::from("| vehicle | injected | trips | ceiling (any classifier) | named by the diagnosis | best fitted by its own candidate without noise |\n|---|---|---|---|---|---|\n");
    for ((v, inj), cs) in &groups {
        let ce: f64 = cs.iter().map(|c| c.ceiling).sum();
        let _ = writeln!(out, "| {v} | {inj} | {} | {ce:.1} ({:.0} %) | {} | {} |", cs.len(), 100.0 * ce / cs.len() as f64, named(v, Some(inj)), own(cs));
    }
    let mut cars: Vec<&str> = cases.iter().map(|c| c.vehicle.as_str()).collect();
    cars.dedup();
    out.push('\n');
    for v in cars {
        let cs: Vec<&CaseSeparability> = cases.iter().filter(|c| c.vehicle == v).collect();
        let ce: f64 = cs.iter().map(|c| c.ceiling).sum();
        let _ = writeln!(out, "{v}: ceiling {ce:.1} of {} trips with an effect ({:.1} %), the diagnosis named {}; best fitted by its own candidate without noise: {}", cs.len(), 100.0 * ce / cs.len().max(1) as f64, named(v, None), own(&cs));
    }
    let all: Vec<&CaseSeparability> = cases.iter().collect();
    let ce: f64 = cases.iter().map(|c| c.ceiling).sum();
    let n_named = method.iter().filter(|c| c.injected != "none" && c.identified == c.injected).count();
    let _ = write!(out, "all: ceiling {:.1} % of {} trips with an effect (the diagnosis {:.1} %; target >= 90 %); best fitted by its own candidate without noise: {}", 100.0 * ce / cases.len().max(1) as f64, cases.len(), 100.0 * n_named as f64 / cases.len().max(1) as f64, own(&all));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_distribution_function_matches_its_tables() {
        // Φ(0) = 0.5, Φ(1) = 0.841345, Φ(−1.96) = 0.024998, Φ(1.644854) = 0.95.
        for (x, want) in [(0.0, 0.5), (1.0, 0.841_345), (-1.96, 0.024_998), (DETECTION_Z, 0.95), (3.0, 0.998_650)] {
            assert!((normal_cdf(x) - want).abs() < 2e-6, "Φ({x}) = {} not {want}", normal_cdf(x));
        }
        assert_eq!(normal_cdf(f64::INFINITY), 1.0);
        assert_eq!(normal_cdf(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn two_signals_d_apart_are_told_apart_as_the_textbook_says() {
        // Δ on a's signature: SSE_a = 0, SSE_b = d² (the part of Δ off b's),
        // distance d: Φ(d/2s). d = 2, s = 1: Φ(1).
        assert!((p_beats(0.0, 4.0, 2.0, 1.0) - 0.841_345).abs() < 2e-6);
        // Twice the noise: Φ(0.5).
        assert!((p_beats(0.0, 4.0, 2.0, 2.0) - 0.691_462).abs() < 2e-6);
        // The same signal: a coin toss.
        assert_eq!(p_beats(1.0, 1.0, 0.0, 1.0), 0.5);
        // b fits the effect better than a's own signature: below one half.
        assert!(p_beats(4.0, 1.0, 1.0, 1.0) < 0.5);
    }
}

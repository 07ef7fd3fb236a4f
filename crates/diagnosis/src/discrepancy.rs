//! The discrepancy term: a speed-dependent power the model misses on the
//! calibration trip, fitted with a ridge and removed from later residuals.

use crate::{fit, trip};
use crate::fit::Observer;
use crate::trip::{Discrepancy, TripData};
use crate::adjusted::Adjusted;

/// Ridge of the discrepancy fit (relative to unit-norm columns).
pub const DISCREPANCY_RIDGE: f64 = 1e-3;

/// A term of the discrepancy is fitted only where the calibration trip
/// exercises it in at least this many windows (two of its folds' 60 s
/// blocks). A term seen in a few windows is fitted to their noise, and the
/// cross-validation cannot see what it does elsewhere (e.g. a highway
/// drive's standstill term, from a stop at each end, applied to a city trip).
pub const DISCREPANCY_MIN_SUPPORT_WINDOWS: usize = 2 * trip::BLOCK_WINDOWS;

/// Fits the discrepancy term to the calibrated model's residual on its
/// calibration trip by cross-validation; returns it with the held-out
/// simulated windows, or None if it does not predict unseen windows better.
pub(crate) fn fit_discrepancy(data: &TripData, adj: &Adjusted) -> Option<(Discrepancy, Vec<f64>, f64)> {
    let (trace, e) = data.step_energies(&adj.vehicle, &adj.post);
    let sim = data.windows_from_steps(&trace, &e);
    let feats = trip::trace_features(&adj.vehicle, &trace, data.channel);
    let cols: Vec<Vec<f64>> = (0..trip::DISCREPANCY_FEATURES)
        .map(|j| {
            let ej: Vec<f64> = feats.iter().zip(&trace).map(|(f, s)| f[j] * s.dt_s).collect();
            data.windows_from_steps(&trace, &ej)
        })
        .collect();
    let n = sim.len();
    let r: Vec<f64> = data.measured_j.iter().zip(&sim).map(|(m, s)| m - s).collect();
    let (w, fold) = (&data.weight, &data.fold);
    let sse = |s: &[f64]| (0..n).map(|i| w[i] * (data.measured_j[i] - s[i]).powi(2)).sum::<f64>();
    let e_without = sse(&sim);
    // Each group of terms is used only if it predicts held-out windows of
    // the calibration trip better (the transient terms help the Camry's
    // fuel a lot and the i3's battery energy little).
    let mut best: Option<(Vec<usize>, Vec<f64>, f64)> = None;
    let supported = |j: usize| cols[j].iter().filter(|x| x.abs() > 0.0).count() >= DISCREPANCY_MIN_SUPPORT_WINDOWS;
    for groups in trip::DISCREPANCY_GROUPS {
        let used: Vec<usize> = groups.iter().flat_map(|g| g.iter().copied()).filter(|&j| supported(j)).collect();
        let x: Vec<Vec<f64>> = (0..n).map(|i| used.iter().map(|&j| cols[j][i]).collect()).collect();
        let predict = |beta: &[f64], i: usize| x[i].iter().zip(beta).map(|(a, b)| a * b).sum::<f64>();
        let mut heldout = sim.clone();
        for k in 0..data.n_folds() {
            let beta = fit::ridge_ls(&x, &r, w, &|i| fold[i] != k, DISCREPANCY_RIDGE);
            for i in (0..n).filter(|&i| fold[i] == k) {
                heldout[i] = sim[i] + predict(&beta, i);
            }
        }
        let e_with = sse(&heldout);
        // Kept when it lowers the calibration trip's held-out error at all (its
        // coefficients fitted on two folds and scored on the third, as every
        // candidate is): its worth is less in the error than in the
        // speed-dependent shape it removes from every later residual.
        if e_with < e_without && best.as_ref().map_or(true, |b| e_with < b.2) {
            best = Some((used, heldout, e_with));
        }
    }
    let (used, heldout, e_with) = best?;
    let x: Vec<Vec<f64>> = (0..n).map(|i| used.iter().map(|&j| cols[j][i]).collect()).collect();
    let beta = fit::ridge_ls(&x, &r, w, &|_| true, DISCREPANCY_RIDGE);
    let mut b = [0.0; trip::DISCREPANCY_FEATURES];
    for (&j, v) in used.iter().zip(beta) {
        b[j] = v;
    }
    let speed_max_mps = trace.iter().map(|s| 0.5 * (s.speed_start_mps + s.speed_end_mps)).fold(0.0, f64::max);
    let pos_max_w = feats.iter().map(|f| f[trip::feature::POSITIVE_POWER]).fold(0.0, f64::max);
    Some((Discrepancy { beta: b, speed_max_mps, pos_max_w }, heldout, 100.0 * (1.0 - e_with / e_without.max(1e-300))))
}

/// When no discrepancy term predicts the calibration trip's held-out
/// windows better, what the calibrated model still misses there on the
/// whole is a bias that every later trip would carry: it is kept as the
/// term's constant alone, a power, so that the calibration reproduces its
/// own trip's energy. Returns the term and the windows' held-out
/// predictions (the constant fitted without each window's fold), as
/// `fit_discrepancy` does.
pub(crate) fn closing_power(data: &TripData, adj: &Adjusted) -> (Discrepancy, Vec<f64>) {
    let (trace, e) = data.step_energies(&adj.vehicle, &adj.post);
    let sim = data.windows_from_steps(&trace, &e);
    let dt: Vec<f64> = trace.iter().map(|s| s.dt_s).collect();
    let window_s = data.windows_from_steps(&trace, &dt);
    // The mean power error over the windows `take` keeps, W.
    let mean_w = |take: &dyn Fn(usize) -> bool| {
        let (r, t) = (0..sim.len()).filter(|&i| take(i)).fold((0.0, 0.0), |(r, t), i| (r + data.measured_j[i] - sim[i], t + window_s[i]));
        if t > 0.0 { r / t } else { 0.0 }
    };
    let mut heldout = sim.clone();
    for k in 0..data.n_folds() {
        let p = mean_w(&|i| data.fold[i] != k);
        for i in (0..sim.len()).filter(|&i| data.fold[i] == k) {
            heldout[i] = sim[i] + p * window_s[i];
        }
    }
    let mut beta = [0.0; trip::DISCREPANCY_FEATURES];
    beta[trip::feature::CONSTANT] = mean_w(&|_| true);
    // A constant has no speed or power to extrapolate from.
    (Discrepancy { beta, speed_max_mps: f64::INFINITY, pos_max_w: f64::INFINITY }, heldout)
}

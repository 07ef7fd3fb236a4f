//! Fitting candidate effects to a residual and choosing among them by
//! out-of-sample error.
//!
//! The data are a set of observations (energy per time window of a trip, or
//! per component row / per cycle of a table), each in one of K folds. Every
//! candidate is fitted K times, each time on all folds but one, and scored
//! on the fold it did not see (never on the samples it was fitted to); the
//! sum of those held-out squared errors is its cross-validated error. A
//! model with p parameters scores CV·(1 + λ·p), so an extra parameter must
//! buy at least λ of the held-out error to be chosen.

use super::effects::EffectKind;
use super::noise::DriftNoise;
use crate::vehicle::Vehicle;

/// Penalty per parameter on the cross-validated error (10 %).
pub const LAMBDA_PER_PARAM: f64 = 0.10;

/// Points of the first, coarse scan over an effect's range.
const GRID: usize = 17;
/// Golden-section steps after the scan (bracket shrinks to 0.618^n).
const GOLDEN_STEPS: usize = 11;

/// Something that turns a vehicle (with in-model effects applied) and the
/// post-simulation effects into simulated energies per observation, J.
pub trait Observer {
    fn measured(&self) -> &[f64];
    /// Fold of each observation, 0..n_folds.
    fn fold(&self) -> &[usize];
    fn n_folds(&self) -> usize;
    /// Weight of each observation in the squared error: 1/variance of what
    /// the model and the measurement may differ by there.
    fn weight(&self) -> &[f64];
    fn simulate(&self, v: &Vehicle, post: &[(EffectKind, f64)]) -> Vec<f64>;
    /// Correlated noise the squared error is whitened for (a calibration's
    /// elevation drift), if any.
    fn noise(&self) -> Option<&DriftNoise> {
        None
    }
    /// Observations at which another trip begins (several trips fitted
    /// together): a drift noise starts afresh there.
    fn restarts(&self) -> &[usize] {
        &[]
    }
}

/// Simulated energies per observation for a base vehicle plus effects.
pub fn evaluate(obs: &dyn Observer, base: &Vehicle, effects: &[(EffectKind, f64)]) -> Vec<f64> {
    let mut v = base.clone();
    let mut post = Vec::new();
    for &(e, x) in effects {
        if e.is_post() {
            post.push((e, x));
        } else {
            e.apply(&mut v, x);
        }
    }
    obs.simulate(&v, &post)
}

/// Which observations a fit may see: all but one fold, or all.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Subset {
    AllBut(usize),
    All,
}

/// Each observation's weighted squared error (0 outside the subset): of
/// the residual itself, or of its innovation when the observer has a drift
/// noise model (generalised least squares, `noise::DriftNoise`).
fn errors(obs: &dyn Observer, sim: &[f64], s: Subset) -> Vec<f64> {
    let m = obs.measured();
    let f = obs.fold();
    let w = obs.weight();
    let keep = |i: usize| match s {
        Subset::AllBut(k) => f[i] != k,
        Subset::All => true,
    };
    match obs.noise() {
        Some(n) => {
            let r: Vec<f64> = m.iter().zip(sim).map(|(a, b)| a - b).collect();
            let (t, _) = n.innovations_restarting(&r, &keep, obs.restarts());
            t.iter().zip(w).map(|(t, w)| w * t).collect()
        }
        None => (0..m.len()).map(|i| if keep(i) { w[i] * (m[i] - sim[i]).powi(2) } else { 0.0 }).collect(),
    }
}

/// Σ weighted squared error of `sim` on all observations (whitened when
/// the observer has a drift noise model).
pub fn sse_all(obs: &dyn Observer, sim: &[f64]) -> f64 {
    sse(obs, sim, Subset::All)
}

fn sse(obs: &dyn Observer, sim: &[f64], s: Subset) -> f64 {
    if obs.noise().is_some() {
        return errors(obs, sim, s).iter().sum();
    }
    let (m, f, w) = (obs.measured(), obs.fold(), obs.weight());
    (0..m.len()).filter(|&i| s != Subset::AllBut(f[i])).map(|i| w[i] * (m[i] - sim[i]).powi(2)).sum()
}

/// How sure it is that `better` predicts held-out observations better than
/// `base`: the gain in weighted squared error, summed per block of
/// consecutive observations of one fold (neighbouring windows are
/// correlated; a fold's blocks are what the cross-validation leaves out),
/// as a t statistic over the blocks — mean gain / its standard error. About
/// 0 (or below) when `better` only fits noise, large when it predicts every
/// stretch of the trip better. None with fewer than [`MIN_BLOCKS`] blocks.
pub fn heldout_z(obs: &dyn Observer, base: &[f64], better: &[f64]) -> Option<f64> {
    let f = obs.fold();
    let (e0, e1) = (errors(obs, base, Subset::All), errors(obs, better, Subset::All));
    let mut gains: Vec<f64> = Vec::new();
    for i in 0..f.len() {
        let g = e0[i] - e1[i];
        if i > 0 && f[i] == f[i - 1] {
            *gains.last_mut().expect("a block is open") += g;
        } else {
            gains.push(g);
        }
    }
    let n = gains.len();
    if n < MIN_BLOCKS {
        return None;
    }
    let mean = gains.iter().sum::<f64>() / n as f64;
    let var = gains.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    Some(if var > 0.0 { mean / (var / n as f64).sqrt() } else if mean > 0.0 { f64::INFINITY } else { 0.0 })
}

/// Fewest blocks a held-out gain's significance is judged on.
pub const MIN_BLOCKS: usize = 6;

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub effect: EffectKind,
    /// Fitted on all observations.
    pub value: f64,
    /// One standard error: the larger of the curvature estimate and the
    /// spread of the K fold fits (jackknife).
    pub uncertainty: f64,
    pub bounds: (f64, f64),
    /// The value that means "no effect".
    pub neutral: f64,
    /// Within 1 % of the range from a bound that is not its neutral value:
    /// the data want more than the physical bound allows.
    pub at_bound: bool,
}

/// A fitted candidate model (one effect or a pair).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub params: Vec<Param>,
    /// Σ held-out weighted squared error.
    pub cv_sse: f64,
    /// cv_sse · (1 + λ·p).
    pub score: f64,
    /// Simulated energy per observation with the parameters fitted on the
    /// other folds (held-out predictions), J.
    pub heldout_sim: Vec<f64>,
    /// Simulated energy per observation with the parameters fitted on all, J.
    pub full_sim: Vec<f64>,
    /// Fitted values per fold (the fold left out), for each parameter.
    pub fold_values: Vec<Vec<f64>>,
}

impl Candidate {
    pub fn name(&self) -> String {
        self.params.iter().map(|p| p.effect.name()).collect::<Vec<_>>().join("+")
    }
    pub fn any_at_bound(&self) -> bool {
        self.params.iter().any(|p| p.at_bound)
    }
    pub fn effects(&self) -> Vec<(EffectKind, f64)> {
        self.params.iter().map(|p| (p.effect, p.value)).collect()
    }
}

/// The no-effect model: the thesis' model as given.
pub fn baseline(obs: &dyn Observer, base: &Vehicle) -> Candidate {
    let sim = evaluate(obs, base, &[]);
    let cv = sse(obs, &sim, Subset::All);
    Candidate { params: Vec::new(), cv_sse: cv, score: cv, heldout_sim: sim.clone(), full_sim: sim, fold_values: Vec::new() }
}

/// Minimises `f` on [lo, hi] starting from a bracket around `x0` of
/// half-width `half`, by golden section. Returns (x, f(x)).
fn golden(f: &mut dyn FnMut(f64) -> f64, lo: f64, hi: f64, x0: f64, half: f64, fx0: f64) -> (f64, f64) {
    let (mut a, mut b) = ((x0 - half).max(lo), (x0 + half).min(hi));
    const R: f64 = 0.618_033_988_749_895;
    let mut c = b - R * (b - a);
    let mut d = a + R * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    let mut best = (x0, fx0);
    for _ in 0..GOLDEN_STEPS {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - R * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + R * (b - a);
            fd = f(d);
        }
    }
    for (x, fx) in [(c, fc), (d, fd)] {
        if fx < best.1 {
            best = (x, fx);
        }
    }
    best
}

/// Fits `effects[idx]` on subset `s` with the others held at their values,
/// from a starting value and bracket half-width.
fn fit_coord(obs: &dyn Observer, base: &Vehicle, effects: &[(EffectKind, f64)], idx: usize, bounds: (f64, f64), s: Subset, half: f64) -> f64 {
    let mut trial = effects.to_vec();
    let x0 = effects[idx].1;
    let mut f = |x: f64| {
        trial[idx].1 = x;
        sse(obs, &evaluate(obs, base, &trial), s)
    };
    let f0 = f(x0);
    golden(&mut f, bounds.0, bounds.1, x0, half, f0).0
}

fn subsets(k: usize) -> Vec<Subset> {
    (0..k).map(Subset::AllBut).chain(std::iter::once(Subset::All)).collect()
}

/// Fits one effect: a coarse scan shared by all subsets, then golden
/// section per subset.
pub fn fit_single(obs: &dyn Observer, base: &Vehicle, e: EffectKind, bounds: (f64, f64), neutral: f64) -> Candidate {
    let (lo, hi) = bounds;
    let k = obs.n_folds();
    let step = (hi - lo) / (GRID - 1) as f64;
    let mut grid: Vec<(f64, Vec<f64>)> = (0..GRID).map(|i| lo + step * i as f64).map(|x| (x, evaluate(obs, base, &[(e, x)]))).collect();
    // The neutral value is always a candidate too (no effect at all).
    if neutral > lo && neutral < hi {
        grid.push((neutral, evaluate(obs, base, &[(e, neutral)])));
    }
    let subs = subsets(k);
    let mut values = Vec::with_capacity(subs.len());
    for &s in &subs {
        let (x0, _) = grid
            .iter()
            .map(|(x, sim)| (*x, sse(obs, sim, s)))
            .fold((lo, f64::INFINITY), |best, c| if c.1 < best.1 { c } else { best });
        values.push(fit_coord(obs, base, &[(e, x0)], 0, bounds, s, step));
    }
    finish(obs, base, vec![e], vec![bounds], vec![neutral], subs.iter().zip(&values).map(|(s, v)| (*s, vec![*v])).collect())
}

/// Fits a pair by coordinate descent from the two single fits.
pub fn fit_pair(obs: &dyn Observer, base: &Vehicle, a: &Candidate, b: &Candidate) -> Candidate {
    let k = obs.n_folds();
    let (pa, pb) = (&a.params[0], &b.params[0]);
    let bounds = [pa.bounds, pb.bounds];
    let subs = subsets(k);
    let mut per = Vec::with_capacity(subs.len());
    for (si, &s) in subs.iter().enumerate() {
        let start = |c: &Candidate, p: &Param| if si < k { c.fold_values[si][0] } else { p.value };
        let mut eff = vec![(pa.effect, start(a, pa)), (pb.effect, start(b, pb))];
        let mut half = [(bounds[0].1 - bounds[0].0) / 8.0, (bounds[1].1 - bounds[1].0) / 8.0];
        for _round in 0..3 {
            for idx in 0..2 {
                eff[idx].1 = fit_coord(obs, base, &eff, idx, bounds[idx], s, half[idx]);
                half[idx] *= 0.5;
            }
        }
        per.push((s, vec![eff[0].1, eff[1].1]));
    }
    let neutral = vec![pa.neutral, pb.neutral];
    finish(obs, base, vec![pa.effect, pb.effect], bounds.to_vec(), neutral, per)
}

fn finish(obs: &dyn Observer, base: &Vehicle, effects: Vec<EffectKind>, bounds: Vec<(f64, f64)>, neutral: Vec<f64>, per: Vec<(Subset, Vec<f64>)>) -> Candidate {
    let k = obs.n_folds();
    let m = obs.measured();
    let folds = obs.fold();
    let mut heldout = vec![0.0; m.len()];
    let mut fold_values = Vec::with_capacity(k);
    let mut full = Vec::new();
    let mut full_sim = Vec::new();
    for (s, vals) in &per {
        let eff: Vec<(EffectKind, f64)> = effects.iter().copied().zip(vals.iter().copied()).collect();
        let sim = evaluate(obs, base, &eff);
        match s {
            Subset::AllBut(f) => {
                for i in 0..m.len() {
                    if folds[i] == *f {
                        heldout[i] = sim[i];
                    }
                }
                fold_values.push(vals.clone());
            }
            Subset::All => {
                full = vals.clone();
                full_sim = sim;
            }
        }
    }
    let cv = sse(obs, &heldout, Subset::All);
    let n = m.len() as f64;
    let p = effects.len() as f64;
    let sse_full = sse(obs, &full_sim, Subset::All);
    let s2 = sse_full / (n - p).max(1.0);
    let params = effects
        .iter()
        .enumerate()
        .map(|(j, &e)| {
            let (lo, hi) = bounds[j];
            let x = full[j];
            // Curvature of the full-data SSE along this parameter.
            let h = ((hi - lo) * 0.02).max(1e-9);
            let at = |x: f64| {
                let mut eff: Vec<(EffectKind, f64)> = effects.iter().copied().zip(full.iter().copied()).collect();
                eff[j].1 = x;
                sse(obs, &evaluate(obs, base, &eff), Subset::All)
            };
            let (xl, xr) = ((x - h).max(lo), (x + h).min(hi));
            let (fl, fr) = (at(xl), at(xr));
            let curv = if xr > xl { 2.0 * ((fr - sse_full) / (xr - x).max(1e-12) - (sse_full - fl) / (x - xl).max(1e-12)) / (xr - xl) } else { 0.0 };
            let sig_curv = if curv > 0.0 { (2.0 * s2 / curv).sqrt() } else { f64::INFINITY };
            let vals: Vec<f64> = fold_values.iter().map(|v| v[j]).collect();
            let mean = vals.iter().sum::<f64>() / vals.len().max(1) as f64;
            let kf = vals.len() as f64;
            let sig_jk = if kf > 1.0 { ((kf - 1.0) / kf * vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>()).sqrt() } else { 0.0 };
            let tol = 0.01 * (hi - lo);
            let nj = neutral[j];
            let at_bound = ((x - lo).abs() < tol && (nj - lo).abs() > tol) || ((hi - x).abs() < tol && (hi - nj).abs() > tol);
            Param { effect: e, value: x, uncertainty: sig_curv.max(sig_jk).min(hi - lo), bounds: (lo, hi), neutral: nj, at_bound }
        })
        .collect();
    Candidate { params, cv_sse: cv, score: cv * (1.0 + LAMBDA_PER_PARAM * p), heldout_sim: heldout, full_sim, fold_values }
}

/// Weighted least squares with a small ridge, for a linear term: minimises
/// Σ w·(y − X·β)² + ridge·Σ (β_j·‖X_j‖)² over the rows `keep` selects (each
/// column scaled to unit norm first, so the ridge treats them alike; it only
/// stops nearly collinear columns from taking huge opposite coefficients).
pub fn ridge_ls(x: &[Vec<f64>], y: &[f64], w: &[f64], keep: &dyn Fn(usize) -> bool, ridge: f64) -> Vec<f64> {
    let p = x.first().map_or(0, |r| r.len());
    let rows: Vec<usize> = (0..y.len()).filter(|&i| keep(i)).collect();
    let norm: Vec<f64> = (0..p).map(|j| rows.iter().map(|&i| w[i] * x[i][j] * x[i][j]).sum::<f64>().sqrt().max(1e-300)).collect();
    let mut a = vec![vec![0.0; p]; p];
    let mut b = vec![0.0; p];
    for &i in &rows {
        for j in 0..p {
            let xj = x[i][j] / norm[j];
            b[j] += w[i] * xj * y[i];
            for k in 0..p {
                a[j][k] += w[i] * xj * x[i][k] / norm[k];
            }
        }
    }
    for (j, row) in a.iter_mut().enumerate() {
        row[j] += ridge;
    }
    // Gaussian elimination with partial pivoting (p is small).
    for c in 0..p {
        let piv = (c..p).max_by(|&r, &s| a[r][c].abs().total_cmp(&a[s][c].abs())).unwrap_or(c);
        a.swap(c, piv);
        b.swap(c, piv);
        if a[c][c].abs() < 1e-300 {
            continue;
        }
        for r in c + 1..p {
            let f = a[r][c] / a[c][c];
            for k in c..p {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut beta = vec![0.0; p];
    for c in (0..p).rev() {
        let s: f64 = b[c] - (c + 1..p).map(|k| a[c][k] * beta[k]).sum::<f64>();
        beta[c] = if a[c][c].abs() < 1e-300 { 0.0 } else { s / a[c][c] };
    }
    beta.iter().zip(&norm).map(|(b, n)| b / n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Observations with fixed folds in blocks of 3 and unit weights.
    struct Fixed {
        m: Vec<f64>,
        f: Vec<usize>,
        w: Vec<f64>,
        noise: Option<DriftNoise>,
    }
    impl Observer for Fixed {
        fn measured(&self) -> &[f64] {
            &self.m
        }
        fn fold(&self) -> &[usize] {
            &self.f
        }
        fn n_folds(&self) -> usize {
            3
        }
        fn weight(&self) -> &[f64] {
            &self.w
        }
        fn simulate(&self, _: &Vehicle, _: &[(EffectKind, f64)]) -> Vec<f64> {
            vec![0.0; self.m.len()]
        }
        fn noise(&self) -> Option<&DriftNoise> {
            self.noise.as_ref()
        }
    }

    fn obs(n: usize, noise: Option<DriftNoise>) -> Fixed {
        // A measured 1.0 everywhere with an alternating ±0.3 on top.
        let m = (0..n).map(|i| 1.0 + if i % 2 == 0 { 0.3 } else { -0.3 }).collect();
        Fixed { m, f: (0..n).map(|i| (i / 3) % 3).collect(), w: vec![1.0; n], noise }
    }

    #[test]
    fn heldout_z_is_large_for_a_real_gain_and_small_for_none() {
        let o = obs(60, None);
        let base = vec![0.0; 60];
        let right = vec![1.0; 60];
        let z = heldout_z(&o, &base, &right).expect("20 blocks");
        assert!(z > 10.0, "{z}");
        assert!(heldout_z(&o, &base, &base).expect("20 blocks").abs() < 1e-12);
        // Better on half the blocks, much worse on the other half: negative.
        let mixed: Vec<f64> = (0..60).map(|i| if (i / 3) % 2 == 0 { 1.0 } else { -1.0 }).collect();
        assert!(heldout_z(&o, &base, &mixed).expect("20 blocks") < 0.0);
        assert!(heldout_z(&obs(9, None), &base[..9], &right[..9]).is_none(), "3 blocks are too few");
    }

    #[test]
    fn the_squared_error_is_taken_on_innovations_with_a_drift_model() {
        let plain = obs(60, None);
        let sim = vec![0.5; 60];
        let e = sse(&plain, &sim, Subset::All);
        assert!((e - plain.m.iter().map(|m| (m - 0.5).powi(2)).sum::<f64>()).abs() < 1e-12);
        let drift = obs(60, Some(DriftNoise { white_j: 0.1, drift_j: 1.0, tau_s: 300.0, window_s: 10.0 }));
        let e2 = sse(&drift, &sim, Subset::All);
        assert!(e2.is_finite() && (e2 - e).abs() > 1e-6, "{e2} vs {e}");
        // A fold left out is not counted.
        assert!(sse(&drift, &sim, Subset::AllBut(0)) < e2);
    }
}

//! What the windows' errors look like beyond independent noise: a slowly
//! drifting error of the logged elevation (GPS or barometric altitude wanders
//! by metres over minutes) puts m·g·Δh of wrong grade energy into every
//! window, as the *difference* of the drift at the window's two edges. Such
//! errors are correlated from window to window and partly cancel over a
//! stretch, so a plain sum of squares counts them as if every window were
//! wrong on its own — and they are then the largest part of a BEV's window
//! residual (docs/diagnosis.md, "What limits the check now").
//!
//! [`DriftNoise`] models a window's residual as
//! `d(t_end) − d(t_start) + w`: `d` a drift (an Ornstein–Uhlenbeck process
//! of standard deviation `drift_j`, in energy, and correlation time `tau_s`),
//! `w` independent noise of standard deviation `white_j`. Its parameters are
//! estimated once, by maximum likelihood on the calibration trip's held-out
//! residual; afterwards every fit's squared error is taken on the
//! *innovations* of a Kalman filter over the windows (the generalised least
//! squares of this noise), so the drift no longer competes with an effect's
//! signature. Windows a fit may not see (another fold) are missing
//! observations of the filter, not zeros.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriftNoise {
    /// Standard deviation of the independent part of a window's error, J.
    pub white_j: f64,
    /// Standard deviation of the drift (energy of the elevation error), J.
    pub drift_j: f64,
    /// Correlation time of the drift, s.
    pub tau_s: f64,
    /// Window length, s.
    pub window_s: f64,
}

/// Correlation times the estimate chooses from, s.
const TAUS_S: [f64; 6] = [60.0, 120.0, 300.0, 600.0, 1200.0, 3600.0];

impl DriftNoise {
    /// Runs the filter over residuals `r` (measured − model per window);
    /// `keep(i)` says whether window i is observed. Returns each observed
    /// window's squared innovation scaled to the independent part's
    /// variance (so with no drift it is the plain squared residual), 0 for
    /// the others, and Σ log S over the observed windows (for the likelihood).
    pub fn innovations(&self, r: &[f64], keep: &dyn Fn(usize) -> bool) -> (Vec<f64>, f64) {
        self.innovations_restarting(r, keep, &[])
    }

    /// [`innovations`](Self::innovations) over several trips' windows one
    /// after another: at each index in `restarts` a new trip begins, whose
    /// drift owes nothing to the last one's (the filter starts afresh there).
    pub fn innovations_restarting(&self, r: &[f64], keep: &dyn Fn(usize) -> bool, restarts: &[usize]) -> (Vec<f64>, f64) {
        let phi = (-self.window_s / self.tau_s.max(1e-9)).exp();
        let a2 = self.drift_j * self.drift_j;
        let q = a2 * (1.0 - phi * phi);
        let s_w = self.white_j * self.white_j;
        // The drift at the window's start edge: mean and variance given the
        // windows before (stationary at the first).
        let (mut mean, mut var) = (0.0, a2);
        let mut out = vec![0.0; r.len()];
        let mut log_s = 0.0;
        for (i, &y) in r.iter().enumerate() {
            if restarts.contains(&i) {
                (mean, var) = (0.0, a2);
            }
            // Prior of (d_k, d_{k+1}), d_{k+1} = φ·d_k + ε.
            let (x0, mut x1) = (mean, phi * mean);
            let (p00, p01, mut p11) = (var, phi * var, phi * phi * var + q);
            if keep(i) {
                // y = d_{k+1} − d_k + w: innovation, its variance, gain.
                let nu = y - (x1 - x0);
                let (hp0, hp1) = (p01 - p00, p11 - p01);
                let s = ((hp1 - hp0) + s_w).max(1e-300);
                let k1 = hp1 / s;
                x1 += k1 * nu;
                p11 -= k1 * hp1;
                out[i] = nu * nu * s_w / s;
                log_s += s.ln();
            }
            mean = x1;
            var = p11;
        }
        (out, log_s)
    }

    /// −2 log-likelihood of residuals under this noise (up to a constant).
    fn neg2_loglik(&self, r: &[f64]) -> f64 {
        let (terms, log_s) = self.innovations(r, &|_| true);
        let s_w = (self.white_j * self.white_j).max(1e-300);
        terms.iter().sum::<f64>() / s_w + log_s
    }

    /// Maximum-likelihood estimate from residuals of windows of `window_s`
    /// (a scan of the correlation times, and of both standard deviations on
    /// a log grid refined twice). None when there are too few windows.
    pub fn estimate(r: &[f64], window_s: f64) -> Option<DriftNoise> {
        if r.len() < 30 || r.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let rms = (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt();
        if rms <= 0.0 {
            return None;
        }
        let mut best: Option<(f64, DriftNoise)> = None;
        for &tau_s in &TAUS_S {
            let (mut lw, mut ld) = (rms.ln(), (3.0 * rms).ln());
            let mut span = 3.0_f64;
            for _ in 0..3 {
                let mut local: Option<(f64, f64, f64)> = None;
                for i in -6..=6 {
                    for j in -6..=6 {
                        let (w, d) = ((lw + span * i as f64 / 6.0).exp(), (ld + span * j as f64 / 6.0).exp());
                        let n = DriftNoise { white_j: w, drift_j: d, tau_s, window_s };
                        let f = n.neg2_loglik(r);
                        if f.is_finite() && local.map_or(true, |l| f < l.0) {
                            local = Some((f, w.ln(), d.ln()));
                        }
                    }
                }
                let (f, a, b) = local?;
                lw = a;
                ld = b;
                span /= 4.0;
                let n = DriftNoise { white_j: lw.exp(), drift_j: ld.exp(), tau_s, window_s };
                if best.as_ref().map_or(true, |(bf, _)| f < *bf) {
                    best = Some((f, n));
                }
            }
        }
        // The estimate is kept even where the likelihood tells the drift
        // from independent noise only weakly (over a 45-minute calibration
        // drive a drift's increments look almost independent; what differs
        // is that their sum stays bounded): a drift the data do not support
        // comes out small or slow, and then whitening changes little.
        best.map(|(_, n)| n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ecoroute_synth::rng::Rng;

    fn series(white: f64, drift: f64, tau: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Rng::new(seed, 7);
        let phi = (-10.0 / tau).exp();
        let mut d = drift * rng.normal();
        (0..n)
            .map(|_| {
                let d1 = phi * d + drift * (1.0 - phi * phi).sqrt() * rng.normal();
                let y = d1 - d + white * rng.normal();
                d = d1;
                y
            })
            .collect()
    }

    #[test]
    fn without_drift_the_innovations_are_the_residuals() {
        let n = DriftNoise { white_j: 2.0, drift_j: 0.0, tau_s: 300.0, window_s: 10.0 };
        let r = [1.0, -2.0, 3.5, 0.25];
        let (t, _) = n.innovations(&r, &|_| true);
        for (a, b) in t.iter().zip(&r) {
            assert!((a - b * b).abs() < 1e-12, "{a} vs {}", b * b);
        }
        let (t, _) = n.innovations(&r, &|i| i != 1);
        assert_eq!(t[1], 0.0);
    }

    #[test]
    fn estimates_a_drift_it_was_given_and_leaves_independent_noise_alone() {
        // The synthetic i3's sizes: an elevation drift of 1.5 m (≈ 19 kJ
        // for 1.3 t) with a 5-minute correlation time and 1 kJ of other
        // noise, over a long log (3,000 windows; the 270 of a calibration
        // drive identify it only weakly, see `estimate`).
        let r = series(1000.0, 19_000.0, 300.0, 3000, 3);
        let n = DriftNoise::estimate(&r, 10.0).expect("a drift");
        assert!((500.0..2000.0).contains(&n.white_j), "{n:?}");
        assert!((9_500.0..38_000.0).contains(&n.drift_j), "{n:?}");
        assert!((120.0..=1200.0).contains(&n.tau_s), "{n:?}");
        // Independent noise: the estimate is at least as likely as the
        // independent-noise model it could not tell it from (the search
        // finds the maximum), and too short a log gives none.
        let white = series(1000.0, 0.0, 300.0, 600, 4);
        let n = DriftNoise::estimate(&white, 10.0).expect("an estimate");
        let rms = (white.iter().map(|x| x * x).sum::<f64>() / 600.0).sqrt();
        let plain = DriftNoise { white_j: rms, drift_j: 0.0, tau_s: 300.0, window_s: 10.0 };
        assert!(n.neg2_loglik(&white) <= plain.neg2_loglik(&white) + 1e-6);
        assert!(DriftNoise::estimate(&white[..20], 10.0).is_none());
    }

    #[test]
    fn a_new_trip_starts_the_filter_afresh() {
        // Two trips' windows one after the other: the second trip's
        // innovations are those of the second trip alone.
        let n = DriftNoise { white_j: 1000.0, drift_j: 8000.0, tau_s: 300.0, window_s: 10.0 };
        let (a, b) = (series(1000.0, 8000.0, 300.0, 40, 5), series(1000.0, 8000.0, 300.0, 30, 6));
        let joined: Vec<f64> = a.iter().chain(&b).copied().collect();
        let (t, _) = n.innovations_restarting(&joined, &|_| true, &[40]);
        let (tb, _) = n.innovations(&b, &|_| true);
        for (x, y) in t[40..].iter().zip(&tb) {
            assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{x} vs {y}");
        }
        let (t_cont, _) = n.innovations(&joined, &|_| true);
        assert!((t_cont[40] - tb[0]).abs() > 1e-6, "without the restart the first window of the second trip owes to the first");
    }

    #[test]
    fn a_constant_offset_is_not_drift() {
        // A sustained effect (every window 3 kJ too low) must stay in the
        // innovations: the drift's bounded variance cannot absorb it.
        let n = DriftNoise { white_j: 1000.0, drift_j: 8000.0, tau_s: 300.0, window_s: 10.0 };
        let r = vec![3000.0; 300];
        let (t, _) = n.innovations(&r, &|_| true);
        let late: f64 = t[100..].iter().sum::<f64>() / 200.0;
        assert!(late > 0.2 * 3000.0 * 3000.0, "{late}");
    }
}

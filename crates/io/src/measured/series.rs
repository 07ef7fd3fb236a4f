//! What is derived from a trip's samples: distance, mean ambient, and the
//! grade smoothed from elevation over distance.

use super::{MeasuredTrip, DEFAULT_GRADE_WINDOW_M, GRADE_LIMIT_PCT};

/// Below this speed the car stands still for the grade series, m/s.
const STANDING_MPS: f64 = 0.1;

/// Running weighted sums for a least-squares line, relative to a reference
/// point (kept near the window so nothing cancels).
#[derive(Default)]
struct Sums {
    w: f64,
    x: f64,
    z: f64,
    xx: f64,
    xz: f64,
}

impl Sums {
    fn add(&mut self, w: f64, x: f64, z: f64, sign: f64) {
        let w = w * sign;
        self.w += w;
        self.x += w * x;
        self.z += w * z;
        self.xx += w * x * x;
        self.xz += w * x * z;
    }
    /// dz/dx, when the window holds weight over more than a millimetre.
    fn slope(&self) -> Option<f64> {
        if self.w <= 0.0 {
            return None;
        }
        let mx = self.x / self.w;
        let mz = self.z / self.w;
        let var = self.xx / self.w - mx * mx;
        let cov = self.xz / self.w - mx * mz;
        (var > 1e-6).then(|| cov / var)
    }
}

impl MeasuredTrip {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Distance along the trip at each sample, m (trapezoidal integral of speed).
    pub fn distance_m(&self) -> Vec<f64> {
        let n = self.time_s.len().min(self.speed_mps.len());
        let (t, v) = (&self.time_s, &self.speed_mps);
        let mut x = Vec::with_capacity(n);
        if n == 0 {
            return x;
        }
        x.push(0.0);
        for k in 1..n {
            x.push(x[k - 1] + 0.5 * (v[k - 1] + v[k]) * (t[k] - t[k - 1]));
        }
        x
    }

    /// The mean of the ambient column, °C, if the log has one: the model
    /// drives a trip at that day's road load (`glider::Glider::at_ambient`).
    pub fn mean_ambient_c(&self) -> Option<f64> {
        self.ambient_c.as_ref().map(|a| a.iter().sum::<f64>() / a.len().max(1) as f64).filter(|t| t.is_finite())
    }

    /// Grade at each sample, %: the grade column if present, else from
    /// elevation, smoothed over distance: the least-squares slope of elevation
    /// against distance within ±`window_m`/2 of each sample, each sample
    /// weighted by the distance it stands for (so a long stop, or a
    /// barometer drifting during it, does not count); where the car stands
    /// still the last moving value (before the first, the first). Elevation on
    /// real trips steps in whole metres, so use 100–200 m windows; a window
    /// that is not a positive number means [`DEFAULT_GRADE_WINDOW_M`]. Zeros
    /// if neither column is present. Clamped to ±30 %.
    pub fn grade_series_pct(&self, window_m: f64) -> Vec<f64> {
        let clamp = |g: f64| g.clamp(-GRADE_LIMIT_PCT, GRADE_LIMIT_PCT);
        if let Some(g) = &self.grade_pct {
            return g.iter().map(|&g| clamp(g)).collect();
        }
        let Some(z) = &self.elevation_m else {
            return vec![0.0; self.len()];
        };
        let x = self.distance_m();
        let n = x.len().min(z.len());
        let window_m = if window_m.is_finite() && window_m > 0.0 { window_m } else { DEFAULT_GRADE_WINDOW_M };
        let half = window_m / 2.0;
        // Weight: half the distance to each neighbour.
        let w: Vec<f64> = (0..n).map(|j| 0.5 * (x[(j + 1).min(n - 1)] - x[j.saturating_sub(1)])).collect();
        let mut out = vec![f64::NAN; n];
        let mut sums = Sums::default();
        let (mut lo, mut hi, mut reset_at) = (0usize, 0usize, 0usize);
        let (mut cx, mut cz) = (0.0, 0.0);
        let mut last: Option<f64> = None;
        let mut first: Option<f64> = None;
        for k in 0..n {
            while hi < n && x[hi] <= x[k] + half {
                sums.add(w[hi], x[hi] - cx, z[hi] - cz, 1.0);
                hi += 1;
            }
            while x[lo] < x[k] - half {
                sums.add(w[lo], x[lo] - cx, z[lo] - cz, -1.0);
                lo += 1;
            }
            if lo >= reset_at {
                // Every sample added since the last reset has left the window:
                // start afresh around here (amortised O(1) per sample).
                cx = x[k];
                cz = z[k];
                sums = Sums::default();
                for j in lo..hi {
                    sums.add(w[j], x[j] - cx, z[j] - cz, 1.0);
                }
                reset_at = hi;
            }
            let moving = self.speed_mps.get(k).is_some_and(|&v| v >= STANDING_MPS);
            if moving {
                if let Some(s) = sums.slope() {
                    let g = clamp(100.0 * s);
                    last = Some(g);
                    first.get_or_insert(g);
                }
            }
            if let Some(g) = last {
                out[k] = g;
            }
        }
        let fill = first.unwrap_or(0.0);
        for g in out.iter_mut() {
            if g.is_nan() {
                *g = fill;
            }
        }
        out
    }
}

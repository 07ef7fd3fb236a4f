//! Numeric helpers the model and the readers share.

/// Cumulative trapezoidal integral of samples `p` at increasing `t` (a
/// measured energy from its power, an engine's angle from its speed).
pub fn cumulative(t: &[f64], p: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(t.len());
    let mut acc = 0.0;
    for k in 0..t.len() {
        if k > 0 {
            acc += 0.5 * (p[k] + p[k - 1]) * (t[k] - t[k - 1]);
        }
        out.push(acc);
    }
    out
}

/// Linear interpolation of samples `y` at increasing `t`, held at the ends
/// (0 for no samples). Measured trips, tracks and the diagnosis share it.
pub fn interp(t: &[f64], y: &[f64], x: f64) -> f64 {
    if t.is_empty() {
        return 0.0;
    }
    if x <= t[0] {
        return y[0];
    }
    let n = t.len();
    if x >= t[n - 1] {
        return y[n - 1];
    }
    let i = t.partition_point(|&v| v <= x);
    let (t0, t1) = (t[i - 1], t[i]);
    y[i - 1] + (y[i] - y[i - 1]) * (x - t0) / (t1 - t0)
}

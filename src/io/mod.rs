//! Parsers and writers. The library does no I/O: these take and return text,
//! so the same code runs natively, in tests and in the browser.

pub mod gpx;
pub mod measured;
pub mod route_csv;
pub mod route_json;
pub mod track;

/// `n` with the noun for one or for many, e.g. "1 point", "3 points" (for messages).
pub fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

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

/// A route name from a file path when the file names none: the file name
/// without its directory and without `.ext` (any case), e.g. `udds`.
pub fn route_name_from_file(file: &str, ext: &str) -> String {
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    let cut = base.len().saturating_sub(ext.len() + 1);
    match base.get(cut..) {
        Some(tail) if cut > 0 && tail.eq_ignore_ascii_case(&format!(".{ext}")) => base[..cut].to_string(),
        _ => base.to_string(),
    }
}

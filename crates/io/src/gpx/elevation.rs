//! Elevation for the grade: gaps filled over distance, then smoothed by a
//! local linear fit over a window (see the module doc).

use super::build::Sample;
use super::{SMOOTH_HALF_WINDOW_M, SMOOTH_MIN_POINTS};

/// Elevation of every sample, missing ones interpolated over distance (held
/// at the ends), and how many were filled; `None` without any elevation.
pub(super) fn elevations(s: &[Sample]) -> Option<(Vec<f64>, usize)> {
    let known: Vec<usize> = (0..s.len()).filter(|&i| s[i].ele.is_some()).collect();
    let (&first, &last) = (known.first()?, known.last()?);
    let mut z = vec![0.0; s.len()];
    let mut filled = 0;
    let mut next_known = 0; // index into `known`
    for i in 0..s.len() {
        if let Some(e) = s[i].ele {
            z[i] = e;
            continue;
        }
        filled += 1;
        while known[next_known] < i && next_known + 1 < known.len() {
            next_known += 1;
        }
        z[i] = if i < first {
            s[first].ele.unwrap_or(0.0)
        } else if i > last {
            s[last].ele.unwrap_or(0.0)
        } else {
            let (a, b) = (known[next_known - 1], known[next_known]);
            let (za, zb) = (s[a].ele.unwrap_or(0.0), s[b].ele.unwrap_or(0.0));
            za + (zb - za) * (s[i].x - s[a].x) / (s[b].x - s[a].x)
        };
    }
    Some((z, filled))
}

/// Smoothed elevation at each point: z(x) (linear between points) averaged
/// over a window around the point: ±SMOOTH_HALF_WINDOW_M, widened to reach 2
/// neighbours on each side; near the ends of the track the window slides
/// inwards (same length). The value is that of the least-squares line
/// through z(x) over the window, at the point: a local linear fit, equal to
/// the plain mean where the window is centred, so that a lopsided window
/// neither biases the elevation nor flattens a uniform slope (near the ends,
/// where the window stops sliding, the grade is that line's slope). `x`
/// strictly increases.
pub(super) fn smooth(x: &[f64], z: &[f64]) -> Vec<f64> {
    let n = x.len();
    let half_pts = SMOOTH_MIN_POINTS / 2;
    let z_at = |j: usize, q: f64| z[j] + (z[j + 1] - z[j]) * ((q - x[j]) / (x[j + 1] - x[j]));
    (0..n)
        .map(|i| {
            let c = x[i];
            let mut a = (c - SMOOTH_HALF_WINDOW_M).min(x[i.saturating_sub(half_pts)]);
            let mut b = (c + SMOOTH_HALF_WINDOW_M).max(x[(i + half_pts).min(n - 1)]);
            // Near an end the window slides inwards, keeping its length.
            if a < x[0] {
                b += x[0] - a;
                a = x[0];
            }
            if b > x[n - 1] {
                a = (a - (b - x[n - 1])).max(x[0]);
                b = x[n - 1];
            }
            // Moments of 1, s and z over [a, b], with s = x − c (exact for linear z).
            let (mut s0, mut s1, mut s2, mut sz, mut ssz) = (0.0, 0.0, 0.0, 0.0, 0.0);
            let mut j = x.partition_point(|&xi| xi <= a).clamp(1, n - 1) - 1;
            while j < n - 1 && x[j] < b {
                let (p, q) = (a.max(x[j]), b.min(x[j + 1]));
                if q > p {
                    let (zp, zq) = (z_at(j, p), z_at(j, q));
                    let (sp, sq) = (p - c, q - c);
                    let l = q - p;
                    s0 += l;
                    s1 += l * (sp + sq) / 2.0;
                    s2 += l * (sp * sp + sp * sq + sq * sq) / 3.0;
                    sz += l * (zp + zq) / 2.0;
                    ssz += l * (2.0 * sp * zp + sp * zq + sq * zp + 2.0 * sq * zq) / 6.0;
                }
                j += 1;
            }
            let det = s0 * s2 - s1 * s1;
            if s0 > 0.0 && det > 1e-12 * s0 * s2 {
                (sz * s2 - s1 * ssz) / det
            } else if s0 > 0.0 {
                sz / s0
            } else {
                z[i]
            }
        })
        .collect()
}

//! Douglas–Peucker simplification of long tracks on elevation, speed and
//! shape, keeping every stop (see the module doc).

use super::build::Sample;
use super::{EARTH_RADIUS_M, SIMPLIFY_CHUNK, SIMPLIFY_ELEVATION_M, SIMPLIFY_SHAPE_M, SIMPLIFY_SPEED_MPS};

/// Indices of the samples kept by the simplification (see the module doc).
pub(super) fn simplify(s: &[Sample], zbar: Option<&[f64]>, v: Option<&[f64]>) -> Vec<usize> {
    let n = s.len();
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    for (i, k) in keep.iter_mut().enumerate() {
        let stop = v.is_some_and(|v| v[i] == 0.0) || s[i].t_dep > s[i].t_arr;
        if stop || i % SIMPLIFY_CHUNK == 0 {
            *k = true;
        }
    }
    let anchors: Vec<usize> = (0..n).filter(|&i| keep[i]).collect();
    let x: Vec<f64> = s.iter().map(|p| p.x).collect();
    // Local plane for the shape (m), longitude unwrapped across ±180°.
    let lat0 = s.iter().map(|p| p.lat).sum::<f64>() / n as f64;
    let kx = EARTH_RADIUS_M * lat0.to_radians().cos() * std::f64::consts::PI / 180.0;
    let ky = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
    let mut plane = Vec::with_capacity(n);
    let mut lon_prev = s[0].lon;
    let mut lon_acc = s[0].lon;
    for p in s {
        let mut dl = p.lon - lon_prev;
        if dl > 180.0 {
            dl -= 360.0;
        } else if dl < -180.0 {
            dl += 360.0;
        }
        lon_acc += dl;
        lon_prev = p.lon;
        plane.push((kx * (lon_acc - s[0].lon), ky * (p.lat - lat0)));
    }
    let vertical = |y: &[f64], a: usize, b: usize, k: usize| {
        let f = (x[k] - x[a]) / (x[b] - x[a]);
        (y[k] - (y[a] + f * (y[b] - y[a]))).abs()
    };
    let perpendicular = |a: usize, b: usize, k: usize| {
        let (ax, ay) = plane[a];
        let (bx, by) = plane[b];
        let (px, py) = plane[k];
        let (dx, dy) = (bx - ax, by - ay);
        let len2 = dx * dx + dy * dy;
        if len2 == 0.0 {
            ((px - ax).powi(2) + (py - ay).powi(2)).sqrt()
        } else {
            let t = (((px - ax) * dx + (py - ay) * dy) / len2).clamp(0.0, 1.0);
            ((px - ax - t * dx).powi(2) + (py - ay - t * dy).powi(2)).sqrt()
        }
    };
    for w in anchors.windows(2) {
        let (a, b) = (w[0], w[1]);
        if let Some(z) = zbar {
            douglas_peucker(a, b, SIMPLIFY_ELEVATION_M, &mut keep, &|a, b, k| vertical(z, a, b, k));
        }
        if let Some(v) = v {
            douglas_peucker(a, b, SIMPLIFY_SPEED_MPS, &mut keep, &|a, b, k| vertical(v, a, b, k));
        }
        douglas_peucker(a, b, SIMPLIFY_SHAPE_M, &mut keep, &perpendicular);
    }
    (0..n).filter(|&i| keep[i]).collect()
}

/// Marks in `keep` the points between `lo` and `hi` that deviate more than
/// `tol` (by `dev(a, b, k)`) from the line between kept neighbours. No recursion.
fn douglas_peucker(lo: usize, hi: usize, tol: f64, keep: &mut [bool], dev: &dyn Fn(usize, usize, usize) -> f64) {
    let mut stack = vec![(lo, hi)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (mut worst, mut at) = (0.0, a);
        for k in a + 1..b {
            let d = dev(a, b, k);
            if d > worst {
                worst = d;
                at = k;
            }
        }
        if worst > tol {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
}

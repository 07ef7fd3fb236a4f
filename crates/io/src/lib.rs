//! Parsers and writers. The library does no I/O: these take and return text,
//! so the same code runs natively, in tests and in the browser.

pub mod csv;
pub mod gpx;
pub mod measured;
pub mod network;
pub mod route_csv;
pub mod route_json;
pub mod track;

use ecoroute_spec::{error, route, units};

/// `n` with the noun for one or for many, e.g. "1 point", "3 points" (for messages).
pub fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

pub use ecoroute_spec::numeric::{cumulative, interp};

/// The energy between consecutive `edges` (increasing) of a cumulative
/// series `c` at increasing times `t`: `interp(edges[k+1]) − interp(edges[k])`
/// for each k, found by one walk instead of a search per edge (the same
/// arithmetic as [`interp`], so the same numbers). The diagnosis does this
/// once per model run.
pub fn window_differences(t: &[f64], c: &[f64], edges: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut i = 1;
    let mut at = |x: f64| -> f64 {
        if n == 0 {
            return 0.0;
        }
        if x <= t[0] {
            return c[0];
        }
        if x >= t[n - 1] {
            return c[n - 1];
        }
        // The first sample after x, as `interp`'s partition point; edges
        // only increase, so the walk goes on from the last one.
        while i < n - 1 && t[i] <= x {
            i += 1;
        }
        let (t0, t1) = (t[i - 1], t[i]);
        c[i - 1] + (c[i] - c[i - 1]) * (x - t0) / (t1 - t0)
    };
    let Some((&first, rest)) = edges.split_first() else { return Vec::new() };
    let mut prev = at(first);
    rest.iter()
        .map(|&e| {
            let v = at(e);
            let d = v - prev;
            prev = v;
            d
        })
        .collect()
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The walk gives exactly what `interp` gives edge by edge: edges
    /// before, between, on and after the samples, samples unevenly spaced
    /// and one time repeated.
    #[test]
    fn window_differences_are_interp_edge_by_edge() {
        let t = [0.0, 0.7, 1.0, 1.0, 2.5, 4.0, 4.1, 9.0];
        let c: Vec<f64> = t.iter().enumerate().map(|(i, x)| x * x + i as f64 * 0.3).collect();
        let edges = [-1.0, 0.0, 0.5, 0.7, 1.0, 1.2, 3.0, 3.0, 4.05, 8.9, 9.0, 12.0];
        let want: Vec<f64> = edges.windows(2).map(|w| interp(&t, &c, w[1]) - interp(&t, &c, w[0])).collect();
        let got = window_differences(&t, &c, &edges);
        assert_eq!(got.len(), edges.len() - 1);
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(g.to_bits(), w.to_bits(), "{got:?} vs {want:?}");
        }
        assert!(window_differences(&t, &c, &[]).is_empty());
        assert!(window_differences(&t, &c, &[1.0]).is_empty());
        assert_eq!(window_differences(&[], &[], &[0.0, 1.0]), vec![0.0]);
    }
}

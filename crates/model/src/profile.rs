//! Drawn routes: a route sketched as stretches (length, speed limit, grade,
//! an optional stop at the end with idle seconds) becomes nodes.
//!
//! The driver accelerates at `accel_mps2` (default 1.0 m/s², the thesis'
//! "casual" rate of 5.3) and brakes at `decel_mps2` (default 1.5 m/s²) so as
//! to be at each stretch's limit as early/late as possible, to stop at stops
//! and at the end, and never to exceed a limit: a forward pass (acceleration
//! limited) and a backward pass (braking limited) over the stretch
//! boundaries, then inside each stretch v² = min(limit², accelerating line,
//! braking line), which is exactly piecewise constant acceleration, so the
//! nodes reproduce it exactly (route.rs). Each constant-acceleration piece is
//! split into steps of at most 1 s, the resolution of the EPA cycles.

use serde::{Deserialize, Serialize};

use crate::error::{show, Error, Result};
use crate::route::{Node, Route, MAX_GRADE_PCT, MAX_NODES, MAX_SPEED_MPS};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stretch {
    pub length_m: f64,
    pub speed_limit_mps: f64,
    #[serde(default)]
    pub grade_pct: f64,
    /// Stop at the end of the stretch and idle this long (s); `None`: no stop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_s: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    pub name: String,
    pub stretches: Vec<Stretch>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accel_mps2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decel_mps2: Option<f64>,
}

/// Longest step between generated nodes, s.
const MAX_STEP_S: f64 = 1.0;

impl Profile {
    pub fn to_route(&self) -> Result<Route> {
        let ctx = format!("route `{}`", self.name);
        let ctx = ctx.as_str();
        let field = |i: usize, f: &str| format!("stretches[{i}].{f}");
        if self.stretches.is_empty() {
            return Err(Error::field(ctx, "stretches", "draw at least one stretch"));
        }
        let a = self.accel_mps2.unwrap_or(1.0);
        let d = self.decel_mps2.unwrap_or(1.5);
        if !(0.1..=5.0).contains(&a) {
            return Err(Error::field(ctx, "accel_mps2", format!("expected 0.1 to 5 m/s², got {}", show(a))));
        }
        if !(0.1..=8.0).contains(&d) {
            return Err(Error::field(ctx, "decel_mps2", format!("expected 0.1 to 8 m/s², got {}", show(d))));
        }
        for (i, s) in self.stretches.iter().enumerate() {
            if !(s.length_m.is_finite() && s.length_m >= 1.0 && s.length_m <= 1e6) {
                return Err(Error::field(ctx, &field(i, "length_m"), format!("expected 1 m to 1000 km, got {}", show(s.length_m))));
            }
            if !(s.speed_limit_mps.is_finite() && s.speed_limit_mps >= 0.5 && s.speed_limit_mps <= MAX_SPEED_MPS) {
                return Err(Error::field(ctx, &field(i, "speed_limit_mps"), format!("expected 0.5 to {MAX_SPEED_MPS} m/s, got {}", show(s.speed_limit_mps))));
            }
            if !(s.grade_pct.is_finite() && s.grade_pct.abs() <= MAX_GRADE_PCT) {
                return Err(Error::field(ctx, &field(i, "grade_pct"), format!("expected -{MAX_GRADE_PCT} to {MAX_GRADE_PCT} %, got {}", show(s.grade_pct))));
            }
            if let Some(t) = s.stop_s {
                if !(t.is_finite() && (0.0..=86_400.0).contains(&t)) {
                    return Err(Error::field(ctx, &field(i, "stop_s"), format!("expected 0 to 86400 s, got {}", show(t))));
                }
            }
        }
        let n = self.stretches.len();
        let mut x = vec![0.0; n + 1];
        for k in 0..n {
            x[k + 1] = x[k] + self.stretches[k].length_m;
        }
        // Speed allowed at each boundary (squared): 0 at the start, the end and stops.
        let mut b2 = vec![0.0; n + 1];
        for k in 1..n {
            let s = &self.stretches[k - 1];
            b2[k] = if s.stop_s.is_some() { 0.0 } else { s.speed_limit_mps.min(self.stretches[k].speed_limit_mps).powi(2) };
        }
        for k in 0..n {
            b2[k + 1] = b2[k + 1].min(b2[k] + 2.0 * a * self.stretches[k].length_m);
        }
        for k in (0..n).rev() {
            b2[k] = b2[k].min(b2[k + 1] + 2.0 * d * self.stretches[k].length_m);
        }
        let mut nodes: Vec<Node> = vec![Node { distance_m: 0.0, speed_mps: 0.0, grade_pct: self.stretches[0].grade_pct, idle_s: 0.0 }];
        for k in 0..n {
            let s = &self.stretches[k];
            let (x0, x1, c2) = (x[k], x[k + 1], s.speed_limit_mps.powi(2));
            // Breakpoints of v²(x) = min(c², b0² + 2a(x−x0), b1² + 2d(x1−x)).
            let xa = (x0 + (c2 - b2[k]) / (2.0 * a)).clamp(x0, x1);
            let xd = (x1 - (c2 - b2[k + 1]) / (2.0 * d)).clamp(x0, x1);
            let mut pts: Vec<(f64, f64)> = vec![(x0, b2[k])];
            if xa < xd {
                pts.push((xa, c2));
                pts.push((xd, c2));
            } else {
                // No cruise: the accelerating and braking lines meet.
                let xm = ((b2[k + 1] - b2[k] + 2.0 * a * x0 + 2.0 * d * x1) / (2.0 * (a + d))).clamp(x0, x1);
                pts.push((xm, b2[k] + 2.0 * a * (xm - x0)));
            }
            pts.push((x1, b2[k + 1]));
            for w in pts.windows(2) {
                let ((xs, vs2), (xe, ve2)) = (w[0], w[1]);
                let dx = xe - xs;
                if dx <= 1e-9 {
                    continue;
                }
                let (vs, ve) = (vs2.max(0.0).sqrt(), ve2.max(0.0).sqrt());
                let t = 2.0 * dx / (vs + ve);
                let steps = (t / MAX_STEP_S).ceil().max(1.0) as usize;
                let acc = (ve - vs) / t;
                for j in 1..=steps {
                    let tj = t * j as f64 / steps as f64;
                    let (xj, vj) = if j == steps { (xe, ve) } else { (xs + vs * tj + 0.5 * acc * tj * tj, vs + acc * tj) };
                    nodes.push(Node { distance_m: xj, speed_mps: vj.max(0.0), grade_pct: s.grade_pct, idle_s: 0.0 });
                    if nodes.len() > MAX_NODES {
                        return Err(Error::input(ctx, format!("the drawn route needs more than {MAX_NODES} nodes")));
                    }
                }
            }
            // The boundary node starts the next stretch: its grade applies to what follows.
            if let Some(last) = nodes.last_mut() {
                if k + 1 < n {
                    last.grade_pct = self.stretches[k + 1].grade_pct;
                } else {
                    last.grade_pct = 0.0;
                }
                if let Some(idle) = s.stop_s {
                    if last.speed_mps < 1e-9 {
                        last.speed_mps = 0.0;
                        last.idle_s += idle;
                    }
                }
            }
        }
        Route::new(self.name.clone(), nodes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::segment;

    fn town() -> Profile {
        Profile {
            name: "town".into(),
            stretches: vec![
                Stretch { length_m: 2414.016, speed_limit_mps: 13.4112, grade_pct: 0.0, stop_s: Some(5.0) },
                Stretch { length_m: 2414.016, speed_limit_mps: 20.1168, grade_pct: 0.0, stop_s: None },
                Stretch { length_m: 1207.008, speed_limit_mps: 20.1168, grade_pct: 2.0, stop_s: None },
                Stretch { length_m: 1207.008, speed_limit_mps: 20.1168, grade_pct: -2.0, stop_s: None },
                Stretch { length_m: 2414.016, speed_limit_mps: 20.1168, grade_pct: 0.0, stop_s: None },
            ],
            accel_mps2: Some(1.0),
            decel_mps2: Some(1.0),
        }
    }

    #[test]
    fn town_1_as_drawn_matches_the_thesis_time() {
        // Section 5.3.1's Town 1 drawn as stretches: Table G-1 gives 579 s.
        let r = town().to_route().unwrap();
        assert!((r.total_distance_m() - 9656.064).abs() < 1e-6);
        assert!((r.total_time_s() - 579.0).abs() < 1.0, "{}", r.total_time_s());
        // Never above a limit; accelerations within the driver's rates.
        for w in r.nodes.windows(2) {
            let s = segment(&w[0], &w[1]);
            assert!(s.accel_mps2 <= 1.0 + 1e-9 && s.accel_mps2 >= -1.0 - 1e-9, "{}", s.accel_mps2);
            assert!(w[1].speed_mps <= 20.1168 + 1e-9);
            assert!(s.dt_s <= 1.0 + 1e-9);
        }
        let stop = r.nodes.iter().find(|n| n.idle_s > 0.0).unwrap();
        assert!((stop.distance_m - 2414.016).abs() < 1e-6 && stop.idle_s == 5.0);
    }

    #[test]
    fn short_stretches_never_reach_their_limit() {
        let p = Profile { name: "p".into(), stretches: vec![Stretch { length_m: 100.0, speed_limit_mps: 40.0, grade_pct: 0.0, stop_s: None }], accel_mps2: None, decel_mps2: None };
        let r = p.to_route().unwrap();
        let vmax = r.nodes.iter().map(|n| n.speed_mps).fold(0.0, f64::max);
        // a = 1, d = 1.5 over 100 m: v² = 2·a·x_m with x_m = 60 m.
        assert!((vmax - (2.0f64 * 60.0).sqrt()).abs() < 1e-6, "{vmax}");
    }

    #[test]
    fn bad_stretches_name_the_field() {
        let mut p = town();
        p.stretches[2].grade_pct = 80.0;
        let e = p.to_route().unwrap_err().to_string();
        assert!(e.contains("stretches[2].grade_pct"), "{e}");
        p.stretches.clear();
        assert!(p.to_route().unwrap_err().to_string().contains("stretches"));
    }
}

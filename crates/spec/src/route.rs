//! Routes (thesis 3.1): nodes of distance from origin, target speed, average
//! grade of the segment to come and idle time, with constant acceleration
//! between nodes. Knows no vehicle.
//!
//! Decisions (thesis text in brackets):
//! - A segment runs from node i to node i+1, from v_i to v_{i+1} [3.1: "the
//!   segment-start velocity is the ... velocity of Node 1 ... the mode-end
//!   velocity is the ... velocity of Node 2"].
//! - The grade of node i applies to the segment i → i+1 [3.1.3: "the average
//!   slope during the entire segment to come"]. The last node's grade is unused.
//! - The idle time of node i is spent standing at node i before leaving it, and
//!   is only allowed where the node's speed is zero [3.1.4].
//! - Segment time uses the constant-acceleration solution
//!   dt = 2·dx/(v_a + v_b) (the thesis' Eq 3-5 is misprinted; this equals
//!   (−v_a + √(v_a² + 2a·dx))/a and needs no special case at a = 0, Eq 3-3).

use serde::{Deserialize, Serialize};

use crate::error::{show, Error, Result};

/// Largest accepted grade magnitude, %.
pub const MAX_GRADE_PCT: f64 = 60.0;
/// Largest accepted speed, m/s (about 360 km/h).
pub const MAX_SPEED_MPS: f64 = 100.0;
/// Largest accepted number of nodes.
pub const MAX_NODES: usize = 2_000_000;
/// The longest route accepted, m (100,000 km: a drive cycle repeated a
/// thousand times is 12,000 km); beyond it a route is a typo, and its
/// energies would overflow.
pub const MAX_DISTANCE_M: f64 = 1e8;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Node {
    pub distance_m: f64,
    pub speed_mps: f64,
    pub grade_pct: f64,
    pub idle_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Route {
    pub name: String,
    pub nodes: Vec<Node>,
}

/// Kinematics of one segment (Eq 3-1..3-5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub va_mps: f64,
    pub vb_mps: f64,
    pub dx_m: f64,
    pub dt_s: f64,
    /// a = (v_b² − v_a²)/(2·dx) (Eq 3-1).
    pub accel_mps2: f64,
    pub grade_pct: f64,
}

/// Constant-acceleration segment between two nodes.
#[inline]
pub fn segment(a: &Node, b: &Node) -> Segment {
    let dx = b.distance_m - a.distance_m;
    let vs = a.speed_mps + b.speed_mps;
    Segment {
        va_mps: a.speed_mps,
        vb_mps: b.speed_mps,
        dx_m: dx,
        dt_s: 2.0 * dx / vs,
        accel_mps2: (b.speed_mps * b.speed_mps - a.speed_mps * a.speed_mps) / (2.0 * dx),
        grade_pct: a.grade_pct,
    }
}

impl Route {
    /// Builds and validates a route. `file` names the source in errors;
    /// `first_line` is the line of the first node (for CSV files), so an
    /// error can point at the line.
    pub fn new(name: impl Into<String>, nodes: Vec<Node>) -> Result<Route> {
        let r = Route { name: name.into(), nodes };
        r.validate(&r.name.clone(), None)?;
        Ok(r)
    }

    /// Checks every node; `lines` maps node index to a source line for errors.
    pub fn validate(&self, file: &str, lines: Option<&[usize]>) -> Result<()> {
        let at = |i: usize, msg: String| -> Error {
            match lines {
                Some(l) => Error::line(file, l[i], msg),
                None => Error::input(file, format!("node {}: {msg}", i + 1)),
            }
        };
        if self.nodes.len() < 2 {
            return Err(Error::input(file, format!("a route needs at least 2 nodes, found {}", self.nodes.len())));
        }
        if self.nodes.len() > MAX_NODES {
            return Err(Error::input(file, format!("{} nodes is more than the limit of {MAX_NODES}", self.nodes.len())));
        }
        for (i, n) in self.nodes.iter().enumerate() {
            if !n.distance_m.is_finite() || n.distance_m.abs() > MAX_DISTANCE_M {
                return Err(at(i, format!("distance must be a number from -{MAX_DISTANCE_M:e} to {MAX_DISTANCE_M:e} m, got {}", show(n.distance_m))));
            }
            if !n.speed_mps.is_finite() || n.speed_mps < 0.0 || n.speed_mps > MAX_SPEED_MPS {
                return Err(at(i, format!("speed must be from 0 to {MAX_SPEED_MPS} m/s, got {} m/s", show(n.speed_mps))));
            }
            if !n.grade_pct.is_finite() || n.grade_pct.abs() > MAX_GRADE_PCT {
                return Err(at(i, format!("grade must be from -{MAX_GRADE_PCT} to {MAX_GRADE_PCT} %, got {}", show(n.grade_pct))));
            }
            if !n.idle_s.is_finite() || n.idle_s < 0.0 || n.idle_s > 1e6 {
                return Err(at(i, format!("idle time must be from 0 to 1e6 s, got {}", show(n.idle_s))));
            }
            if n.idle_s > 0.0 && n.speed_mps != 0.0 {
                return Err(at(i, format!("idle time {} s at a node with speed {} m/s: a vehicle can only idle at a stop (speed 0)", show(n.idle_s), show(n.speed_mps))));
            }
            if i > 0 {
                let p = &self.nodes[i - 1];
                let dx = n.distance_m - p.distance_m;
                if dx < 0.0 {
                    return Err(at(i, format!("distance decreases from {} m to {} m; distance from origin must never decrease", show(p.distance_m), show(n.distance_m))));
                }
                if dx == 0.0 && (p.speed_mps != 0.0 || n.speed_mps != 0.0) {
                    return Err(at(i, format!("zero-length segment at {} m with speed {} -> {} m/s: consecutive nodes at the same distance must both have speed 0", show(n.distance_m), show(p.speed_mps), show(n.speed_mps))));
                }
                if dx > 0.0 && p.speed_mps + n.speed_mps == 0.0 {
                    return Err(at(i, format!("segment of {} m between two nodes with speed 0: the vehicle cannot cover distance at zero speed", show(dx))));
                }
            }
        }
        Ok(())
    }

    /// Converts a time–speed drive cycle (optionally with grade) to nodes
    /// (3.1.5): one node per sample at the trapezoidal distance, and runs of
    /// standstill merged into idle time at one node. Constant acceleration
    /// between samples gives exactly the same kinematics.
    pub fn from_cycle(name: impl Into<String>, time_s: &[f64], speed_mps: &[f64], grade_pct: Option<&[f64]>) -> Result<Route> {
        let name = name.into();
        let n = time_s.len();
        if n != speed_mps.len() || grade_pct.is_some_and(|g| g.len() != n) {
            return Err(Error::input(&name, "time, speed and grade columns differ in length"));
        }
        let mut nodes: Vec<Node> = Vec::with_capacity(n);
        let mut x = 0.0;
        for k in 0..n {
            let g = grade_pct.map_or(0.0, |g| g[k]);
            if k == 0 {
                nodes.push(Node { distance_m: 0.0, speed_mps: speed_mps[0], grade_pct: g, idle_s: 0.0 });
                continue;
            }
            let dt = time_s[k] - time_s[k - 1];
            if !(dt > 0.0) {
                return Err(Error::input(&name, format!("sample {}: time must increase, got {} s after {} s", k + 1, time_s[k], time_s[k - 1])));
            }
            let (va, vb) = (speed_mps[k - 1], speed_mps[k]);
            if va == 0.0 && vb == 0.0 {
                // Standing still: idle at the current node.
                let last = nodes.last_mut().expect("first node pushed");
                last.idle_s += dt;
                continue;
            }
            x += 0.5 * (va + vb) * dt;
            nodes.push(Node { distance_m: x, speed_mps: vb, grade_pct: g, idle_s: 0.0 });
        }
        // A cycle that only stands still folds into one node: add its end.
        if nodes.len() == 1 && n > 1 && nodes[0].speed_mps == 0.0 {
            nodes.push(Node { idle_s: 0.0, ..nodes[0] });
        }
        let r = Route { name, nodes };
        r.validate(&r.name.clone(), None)?;
        Ok(r)
    }

    /// Drives `parts` one after the other: each part is shifted to start
    /// where the previous one ended. A part that starts where the previous
    /// one stopped (both at speed 0) joins at that node, idle times adding.
    pub fn concat(name: impl Into<String>, parts: &[&Route]) -> Result<Route> {
        let name = name.into();
        let mut nodes: Vec<Node> = Vec::with_capacity(parts.iter().map(|p| p.nodes.len()).sum());
        for p in parts {
            let origin = p.nodes.first().map_or(0.0, |n| n.distance_m);
            let offset = nodes.last().map_or(0.0, |n| n.distance_m);
            for (k, n) in p.nodes.iter().enumerate() {
                let shifted = Node { distance_m: n.distance_m - origin + offset, ..*n };
                match nodes.last_mut() {
                    Some(last) if k == 0 && last.speed_mps == 0.0 && n.speed_mps == 0.0 => last.idle_s += n.idle_s,
                    _ => nodes.push(shifted),
                }
            }
        }
        let r = Route { name, nodes };
        r.validate(&r.name.clone(), None)?;
        Ok(r)
    }

    /// The route driven `times` times in a row (e.g. the thesis' "x2" runs).
    pub fn repeat(&self, times: usize) -> Result<Route> {
        let parts: Vec<&Route> = std::iter::repeat_n(self, times.max(1)).collect();
        Route::concat(format!("{} x{}", self.name, times), &parts)
    }

    /// A shorter route for share links: every `k`-th node is kept, plus the
    /// first and last nodes and every stop with its neighbours, so stops and
    /// idle times survive exactly; speeds between kept nodes become
    /// constant-acceleration segments and the grade of the first node of a
    /// merged stretch stands for it. docs/share-links.md measures the effect.
    pub fn decimated(&self, k: usize) -> Route {
        let n = self.nodes.len();
        let k = k.max(1);
        let mut keep = vec![false; n];
        for (i, node) in self.nodes.iter().enumerate() {
            if i % k == 0 || i + 1 == n {
                keep[i] = true;
            }
            if node.speed_mps == 0.0 || node.idle_s > 0.0 {
                keep[i] = true;
                if i > 0 {
                    keep[i - 1] = true;
                }
                if i + 1 < n {
                    keep[i + 1] = true;
                }
            }
        }
        let nodes = self.nodes.iter().zip(keep).filter(|(_, k)| *k).map(|(n, _)| *n).collect();
        Route { name: self.name.clone(), nodes }
    }

    pub fn total_distance_m(&self) -> f64 {
        self.nodes.last().map_or(0.0, |l| l.distance_m) - self.nodes.first().map_or(0.0, |f| f.distance_m)
    }

    /// Moving plus idle time, s.
    pub fn total_time_s(&self) -> f64 {
        let idle: f64 = self.nodes.iter().map(|n| n.idle_s).sum();
        let moving: f64 = self.nodes.windows(2).filter(|w| w[1].distance_m > w[0].distance_m).map(|w| segment(&w[0], &w[1]).dt_s).sum();
        idle + moving
    }

    /// Time–speed samples at each node (the inverse of `from_cycle`): the
    /// time a node is reached and, for idle, the time it is left.
    pub fn to_time_series(&self) -> (Vec<f64>, Vec<f64>) {
        let mut t = Vec::with_capacity(self.nodes.len() * 2);
        let mut v = Vec::with_capacity(self.nodes.len() * 2);
        let mut now = 0.0;
        for (i, n) in self.nodes.iter().enumerate() {
            if i > 0 && n.distance_m > self.nodes[i - 1].distance_m {
                now += segment(&self.nodes[i - 1], n).dt_s;
            }
            t.push(now);
            v.push(n.speed_mps);
            if n.idle_s > 0.0 {
                now += n.idle_s;
                t.push(now);
                v.push(0.0);
            }
        }
        (t, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(x: f64, v: f64) -> Node {
        Node { distance_m: x, speed_mps: v, grade_pct: 0.0, idle_s: 0.0 }
    }

    #[test]
    fn segment_time_is_the_constant_acceleration_solution() {
        // from 0 to 10 m/s over 50 m: a = 1 m/s², t = 10 s
        let s = segment(&node(0.0, 0.0), &node(50.0, 10.0));
        assert!((s.accel_mps2 - 1.0).abs() < 1e-12);
        assert!((s.dt_s - 10.0).abs() < 1e-12);
        // Eq 3-2 check: v_b = v_a + a·dt
        assert!((s.va_mps + s.accel_mps2 * s.dt_s - s.vb_mps).abs() < 1e-12);
        // cruise (Eq 3-3)
        let c = segment(&node(0.0, 20.0), &node(100.0, 20.0));
        assert_eq!(c.accel_mps2, 0.0);
        assert!((c.dt_s - 5.0).abs() < 1e-12);
    }

    #[test]
    fn cycle_and_nodes_have_the_same_kinematics() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let v = [0.0, 0.0, 2.0, 5.0, 5.0, 0.0, 0.0];
        let r = Route::from_cycle("c", &t, &v, None).unwrap();
        assert!((r.total_time_s() - 6.0).abs() < 1e-12);
        assert!((r.total_distance_m() - (1.0 + 3.5 + 5.0 + 2.5)).abs() < 1e-12);
        assert_eq!(r.nodes[0].idle_s, 1.0);
        assert_eq!(r.nodes.last().unwrap().idle_s, 1.0);
        let (tt, vv) = r.to_time_series();
        assert_eq!(tt, t.to_vec());
        assert_eq!(vv, v.to_vec());
    }

    #[test]
    fn decimation_keeps_stops_and_ends() {
        let r = Route::from_cycle("c", &(0..40).map(f64::from).collect::<Vec<_>>(), &(0..40).map(|i| if i % 13 == 0 { 0.0 } else { 5.0 }).collect::<Vec<_>>(), None).unwrap();
        let d = r.decimated(4);
        assert!(d.nodes.len() < r.nodes.len());
        assert_eq!(d.nodes.first(), r.nodes.first());
        assert_eq!(d.nodes.last(), r.nodes.last());
        assert_eq!(d.nodes.iter().filter(|n| n.speed_mps == 0.0).count(), r.nodes.iter().filter(|n| n.speed_mps == 0.0).count());
        assert!((d.total_distance_m() - r.total_distance_m()).abs() < 1e-9);
        d.validate("d", None).unwrap();
    }

    #[test]
    fn bad_routes_are_rejected_with_the_node() {
        let e = Route::new("r", vec![node(0.0, 0.0), node(10.0, 5.0), node(5.0, 5.0)]).unwrap_err();
        assert!(e.to_string().contains("node 3") && e.to_string().contains("decreases"), "{e}");
        let e = Route::new("r", vec![node(0.0, 0.0), node(0.0, 5.0)]).unwrap_err();
        assert!(e.to_string().contains("zero-length"), "{e}");
        let e = Route::new("r", vec![node(0.0, 0.0), node(10.0, f64::NAN)]).unwrap_err();
        assert!(e.to_string().contains("speed"), "{e}");
        let e = Route::new("r", vec![node(0.0, 0.0)]).unwrap_err();
        assert!(e.to_string().contains("at least 2"), "{e}");
    }
}

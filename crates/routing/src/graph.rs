//! Searches on an edge-based graph: a state is a directed road edge, an arc
//! a transition from one edge to the next through their shared vertex. The
//! origin enters states through start arcs, the destination is reached
//! through end arcs. Costs may be negative (regen downhill): the shortest
//! path is found by label correction (SPFA, a queue-based Bellman–Ford)
//! with negative-cycle detection, and the time–energy Pareto set by a
//! label-setting search in time order (every arc takes positive time).

use std::borrow::Cow;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, VecDeque};

/// What one arc costs: time s, energy kJ, GHG g, PEU kWh (the units of
/// `rank::RankInput`).
pub type Cost = [f64; 4];

pub const TIME: usize = 0;

/// The arcs of a graph: `arcs[s]`, (next state, cost) of each transition
/// out of state s.
pub type Arcs = [Vec<(usize, Cost)>];

/// The graph with each arc's cost vector. A query's graph borrows the
/// vehicle's arcs (`cost::Costs::between`); the arcs it costs otherwise are
/// in `overlay`, so that a query never copies the network's arcs.
#[derive(Debug, Clone, Default)]
pub struct Graph<'a> {
    pub arcs: Cow<'a, Arcs>,
    /// Replaced out-lists: state → its arcs (see [`Graph::set_arc`]).
    pub overlay: HashMap<usize, Vec<(usize, Cost)>>,
    /// States the origin enters, with the cost of entering.
    pub starts: Vec<(usize, Cost)>,
    /// States the destination is reached from, with the cost of finishing.
    pub ends: Vec<(usize, Cost)>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SearchError {
    /// A cycle of negative cost: no shortest path exists (the states on it).
    NegativeCycle(Vec<usize>),
    /// The Pareto search kept more labels than its cap.
    TooManyLabels(usize),
}

/// A found path: its states in order and its summed cost vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub states: Vec<usize>,
    pub cost: Cost,
}

fn dot(k: &Cost, c: &Cost) -> f64 {
    k[0] * c[0] + k[1] * c[1] + k[2] * c[2] + k[3] * c[3]
}

fn add(a: &Cost, b: &Cost) -> Cost {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
}

/// An improvement beyond rounding: sums in different orders differ in the
/// last bits, which must neither count as a better path nor loop forever.
fn better(new: f64, old: f64) -> bool {
    new < old - 1e-12 * (1.0 + old.abs().min(new.abs()))
}

/// Each state's least `k·cost`, predecessor and summed cost vector.
type Labels = (Vec<f64>, Vec<usize>, Vec<Cost>);

/// Single-criterion label correction from several sources: for each state
/// the least `k·cost` from the sources and its predecessor. Err with the
/// cycle when a path of `n` arcs still improves (a negative cycle).
fn spfa<'g>(n: usize, out: impl Fn(usize) -> &'g [(usize, Cost)], sources: &[(usize, Cost)], k: &Cost) -> Result<Labels, SearchError> {
    let mut dist = vec![f64::INFINITY; n];
    let mut sum = vec![[0.0; 4]; n];
    let mut pred = vec![usize::MAX; n];
    let mut len = vec![0usize; n];
    let mut queued = vec![false; n];
    let mut q = VecDeque::new();
    for (s, c) in sources {
        let d = dot(k, c);
        if d < dist[*s] {
            dist[*s] = d;
            sum[*s] = *c;
            if !queued[*s] {
                queued[*s] = true;
                q.push_back(*s);
            }
        }
    }
    while let Some(u) = q.pop_front() {
        queued[u] = false;
        for (v, c) in out(u) {
            let nd = dist[u] + dot(k, c);
            if better(nd, dist[*v]) {
                dist[*v] = nd;
                sum[*v] = add(&sum[u], c);
                pred[*v] = u;
                len[*v] = len[u] + 1;
                if len[*v] >= n.max(1) {
                    return Err(SearchError::NegativeCycle(cycle_at(&pred, *v)));
                }
                if !queued[*v] {
                    queued[*v] = true;
                    q.push_back(*v);
                }
            }
        }
    }
    Ok((dist, pred, sum))
}

/// The cycle the predecessor chain from `v` runs into.
fn cycle_at(pred: &[usize], mut v: usize) -> Vec<usize> {
    for _ in 0..pred.len() {
        v = pred[v];
    }
    let (start, mut out) = (v, vec![v]);
    let mut u = pred[v];
    while u != start && u != usize::MAX && out.len() <= pred.len() {
        out.push(u);
        u = pred[u];
    }
    out.reverse();
    out
}

impl<'a> Graph<'a> {
    /// The arcs out of state u.
    #[inline]
    pub fn out(&self, u: usize) -> &[(usize, Cost)] {
        if self.overlay.is_empty() {
            return &self.arcs[u];
        }
        self.overlay.get(&u).map_or(&self.arcs[u], |l| l.as_slice())
    }

    /// Sets the cost of the arc from state u to state v (if there is one).
    pub fn set_arc(&mut self, u: usize, v: usize, c: Cost) {
        let list = self.overlay.entry(u).or_insert_with(|| self.arcs[u].clone());
        if let Some(x) = list.iter_mut().find(|(t, _)| *t == v) {
            x.1 = c;
        }
    }

    /// The number of states.
    pub fn len(&self) -> usize {
        self.arcs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.arcs.is_empty()
    }

    /// The path of least `k·cost` (k weighs time, energy, GHG and PEU), or
    /// None when the destination cannot be reached. Exact for any signs of
    /// the costs; a negative cycle is an error, never clamped. Label
    /// correction (SPFA) where some cost is negative, Dijkstra otherwise.
    pub fn shortest(&self, k: &Cost) -> Result<Option<Path>, SearchError> {
        let nonnegative = self.starts.iter().chain(&self.ends).all(|(_, c)| dot(k, c) >= 0.0) && (0..self.len()).all(|u| self.out(u).iter().all(|(_, c)| dot(k, c) >= 0.0));
        let (dist, pred, sum) = if nonnegative { self.dijkstra(k) } else { spfa(self.len(), |u| self.out(u), &self.starts, k)? };
        let best = self.ends.iter().map(|(s, c)| (dist[*s] + dot(k, c), *s, c)).filter(|(d, _, _)| d.is_finite()).min_by(|a, b| a.0.total_cmp(&b.0));
        let Some((_, last, end)) = best else { return Ok(None) };
        let mut states = vec![last];
        let mut u = last;
        while pred[u] != usize::MAX {
            u = pred[u];
            states.push(u);
        }
        states.reverse();
        Ok(Some(Path { cost: add(&sum[last], end), states }))
    }

    /// With no negative `k·cost`: Dijkstra from the starts, stopped once
    /// the least state left in the heap cannot beat the best end reached
    /// (end costs being non-negative too). The states it did not settle
    /// keep tentative labels no better than that end.
    fn dijkstra(&self, k: &Cost) -> Labels {
        #[derive(PartialEq)]
        struct Key(f64, usize);
        impl Eq for Key {}
        impl Ord for Key {
            fn cmp(&self, o: &Self) -> Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        impl PartialOrd for Key {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        let n = self.len();
        let (mut dist, mut pred, mut sum) = (vec![f64::INFINITY; n], vec![usize::MAX; n], vec![[0.0; 4]; n]);
        let mut end = vec![f64::INFINITY; n];
        for (s, c) in &self.ends {
            end[*s] = end[*s].min(dot(k, c));
        }
        let mut heap = BinaryHeap::new();
        for (s, c) in &self.starts {
            let d = dot(k, c);
            if d < dist[*s] {
                dist[*s] = d;
                sum[*s] = *c;
                heap.push(Key(d, *s));
            }
        }
        let mut best = f64::INFINITY;
        while let Some(Key(d, u)) = heap.pop() {
            if d > dist[u] {
                continue; // a stale entry
            }
            if d >= best {
                break;
            }
            best = best.min(d + end[u]);
            for (v, c) in self.out(u) {
                let nd = d + dot(k, c);
                if better(nd, dist[*v]) {
                    dist[*v] = nd;
                    sum[*v] = add(&sum[u], c);
                    pred[*v] = u;
                    heap.push(Key(nd, *v));
                }
            }
        }
        (dist, pred, sum)
    }

    /// Every path not dominated in (time, `k·cost`) by another (ties kept
    /// once), fastest first: a bi-criteria label-setting search in time
    /// order (each arc must take positive time), pruned by the least
    /// second criterion still reachable from each state. More than
    /// `max_labels` labels is an error.
    pub fn pareto(&self, k: &Cost, max_labels: usize) -> Result<Vec<Path>, SearchError> {
        let n = self.len();
        // The least second criterion from each state to the destination.
        let mut rev: Vec<Vec<(usize, Cost)>> = vec![Vec::new(); n];
        for u in 0..n {
            for (v, c) in self.out(u) {
                rev[*v].push((u, *c));
            }
        }
        let (h, _, _) = spfa(n, |u| &rev[u], &self.ends, k)?;
        struct Label {
            state: usize,
            pred: usize,
            cost: Cost,
        }
        #[derive(PartialEq)]
        struct Key(f64, f64, usize);
        impl Eq for Key {}
        impl Ord for Key {
            fn cmp(&self, o: &Self) -> Ordering {
                o.0.total_cmp(&self.0).then(o.1.total_cmp(&self.1)).then(o.2.cmp(&self.2))
            }
        }
        impl PartialOrd for Key {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        const TARGET: usize = usize::MAX;
        let mut labels: Vec<Label> = Vec::new();
        let mut heap = BinaryHeap::new();
        let push = |labels: &mut Vec<Label>, heap: &mut BinaryHeap<Key>, cost: Cost, state: usize, pred: usize| -> Result<(), SearchError> {
            if labels.len() >= max_labels {
                return Err(SearchError::TooManyLabels(max_labels));
            }
            labels.push(Label { state, pred, cost });
            heap.push(Key(cost[TIME], dot(k, &cost), labels.len() - 1));
            Ok(())
        };
        for (s, c) in &self.starts {
            push(&mut labels, &mut heap, *c, *s, usize::MAX)?;
        }
        let mut settled = vec![f64::INFINITY; n];
        let mut target_best = f64::INFINITY;
        let mut found = Vec::new();
        while let Some(Key(_, e, id)) = heap.pop() {
            let (state, sum) = (labels[id].state, labels[id].cost);
            if state == TARGET {
                if better(e, target_best) {
                    target_best = e;
                    found.push(id);
                }
                continue;
            }
            if !better(e, settled[state]) || !better(e + h[state], target_best) {
                continue;
            }
            settled[state] = e;
            for (v, c) in self.out(state) {
                let ne = e + dot(k, c);
                if better(ne, settled[*v]) {
                    push(&mut labels, &mut heap, add(&sum, c), *v, id)?;
                }
            }
            for (s, c) in &self.ends {
                if *s == state {
                    push(&mut labels, &mut heap, add(&sum, c), TARGET, id)?;
                }
            }
        }
        Ok(found
            .into_iter()
            .map(|end| {
                let cost = labels[end].cost;
                let mut id = labels[end].pred;
                let mut states = Vec::new();
                while id != usize::MAX {
                    states.push(labels[id].state);
                    id = labels[id].pred;
                }
                states.reverse();
                Path { cost, states }
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift64*).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn below(&mut self, n: usize) -> usize {
            (self.next() * n as f64) as usize % n
        }
    }

    /// A random graph whose energies are often negative but have no
    /// negative cycle: energy = a positive part + φ(to) − φ(from).
    fn random_graph(rng: &mut Rng, n: usize) -> Graph<'static> {
        let phi: Vec<f64> = (0..n).map(|_| 10.0 * rng.next() - 5.0).collect();
        let mut g = Graph { arcs: vec![Vec::new(); n].into(), ..Default::default() };
        let cost = |rng: &mut Rng, dphi: f64| -> Cost {
            let e = rng.next() * 2.0 + dphi;
            [0.1 + rng.next() * 3.0, e, 2.0 * e + rng.next(), 0.1 * e + 0.1 * rng.next()]
        };
        for u in 0..n {
            for _ in 0..rng.below(4) {
                let v = rng.below(n);
                let c = cost(rng, phi[v] - phi[u]);
                g.arcs.to_mut()[u].push((v, c));
            }
        }
        for _ in 0..1 + rng.below(3) {
            let s = rng.below(n);
            g.starts.push((s, cost(rng, phi[s])));
            let t = rng.below(n);
            g.ends.push((t, cost(rng, -phi[t])));
        }
        g
    }

    /// Every simple state path from a start to an end (brute force).
    fn all_paths(g: &Graph) -> Vec<Vec<usize>> {
        fn walk(g: &Graph, path: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
            let u = *path.last().unwrap();
            if g.ends.iter().any(|(s, _)| *s == u) {
                out.push(path.clone());
            }
            for (v, _) in &g.arcs[u] {
                if !path.contains(v) {
                    path.push(*v);
                    walk(g, path, out);
                    path.pop();
                }
            }
        }
        let mut out = Vec::new();
        for (s, _) in &g.starts {
            walk(g, &mut vec![*s], &mut out);
        }
        out
    }

    /// The least cost of a state path over its parallel arcs, by brute force.
    fn best_cost(g: &Graph, p: &[usize], k: &Cost) -> f64 {
        let pick = |list: &[(usize, Cost)], s: usize| list.iter().filter(|(t, _)| *t == s).map(|(_, c)| dot(k, c)).fold(f64::INFINITY, f64::min);
        pick(&g.starts, p[0]) + p.windows(2).map(|w| pick(&g.arcs[w[0]], w[1])).sum::<f64>() + pick(&g.ends, *p.last().unwrap())
    }

    #[test]
    fn shortest_is_the_brute_force_minimum_with_negative_costs() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut negative = 0;
        for case in 0..400 {
            let g = random_graph(&mut rng, 3 + case % 7);
            negative += g.arcs.iter().flatten().filter(|(_, c)| c[1] < 0.0).count();
            let paths = all_paths(&g);
            for k in [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.3, 0.7, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.5, 0.0, 0.0, 0.5]] {
                let want = paths.iter().map(|p| best_cost(&g, p, &k)).fold(f64::INFINITY, f64::min);
                match g.shortest(&k).unwrap() {
                    None => assert!(want.is_infinite(), "case {case}: no path found, brute force {want}"),
                    Some(p) => {
                        let got = dot(&k, &p.cost);
                        assert!((got - want).abs() < 1e-9, "case {case} k {k:?}: {got} vs brute force {want}");
                    }
                }
            }
        }
        assert!(negative > 300, "{negative} negative arcs");
    }

    #[test]
    fn pareto_is_the_brute_force_non_dominated_set() {
        let mut rng = Rng(12345);
        for case in 0..300 {
            let mut g = random_graph(&mut rng, 3 + case % 6);
            for list in g.arcs.to_mut().iter_mut().chain([&mut g.starts, &mut g.ends]) {
                let mut seen = Vec::new();
                list.retain(|(v, _)| !seen.contains(v) && { seen.push(*v); true });
            }
            let k = [0.0, 1.0, 0.0, 0.0];
            // Brute force on (time, energy): no parallel arcs, so a state path is one path.
            let pts: Vec<(f64, f64)> = all_paths(&g).iter().map(|p| (best_cost(&g, p, &[1.0, 0.0, 0.0, 0.0]), best_cost(&g, p, &k))).collect();
            let mut front: Vec<(f64, f64)> = pts.iter().copied().filter(|a| !pts.iter().any(|b| b.0 <= a.0 + 1e-12 && b.1 <= a.1 + 1e-12 && (b.0 < a.0 - 1e-12 || b.1 < a.1 - 1e-12))).collect();
            front.sort_by(|a, b| a.0.total_cmp(&b.0));
            front.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
            let got: Vec<(f64, f64)> = g.pareto(&k, 100_000).unwrap().iter().map(|p| (p.cost[0], p.cost[1])).collect();
            assert_eq!(got.len(), front.len(), "case {case}: {got:?} vs {front:?}");
            for (a, b) in got.iter().zip(&front) {
                assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9, "case {case}: {got:?} vs {front:?}");
            }
        }
    }

    #[test]
    fn a_negative_cycle_is_an_error_and_labels_are_capped() {
        let c = |t: f64, e: f64| [t, e, 0.0, 0.0];
        let g = Graph { arcs: vec![vec![(1, c(1.0, -2.0))], vec![(0, c(1.0, 1.0)), (2, c(1.0, 0.0))], vec![]].into(), starts: vec![(0, c(1.0, 0.0))], ends: vec![(2, c(1.0, 0.0))], ..Default::default() };
        assert!(matches!(g.shortest(&[0.0, 1.0, 0.0, 0.0]), Err(SearchError::NegativeCycle(ref cy)) if cy.len() == 2));
        assert_eq!(g.shortest(&[1.0, 0.0, 0.0, 0.0]).unwrap().unwrap().states, vec![0, 1, 2]);
        let big = Graph { arcs: vec![vec![(1, c(1.0, 1.0))], vec![]].into(), starts: vec![(0, c(1.0, 0.0))], ends: vec![(1, c(1.0, 0.0))], ..Default::default() };
        assert_eq!(big.pareto(&[0.0, 1.0, 0.0, 0.0], 1), Err(SearchError::TooManyLabels(1)));
        assert_eq!(big.pareto(&[0.0, 1.0, 0.0, 0.0], 10).unwrap().len(), 1);
    }
}

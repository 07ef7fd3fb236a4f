// In-page side of bench/browser/bench.mjs. Served at /__bench/harness.js on
// the same origin as dist/ (so it imports the very files the page uses:
// /pkg/ecoroute.js and /share.js). Everything here is deterministic: fixed
// routes, fixed seeds, fixed order.

import init, * as raw from '/pkg/ecoroute.js';
import initDiagnosis, * as rawDiagnosis from '/pkg-diagnose/ecoroute.js';
import { wrap, wrapOnDemand, fetchPresets, checkPresets } from '/model.js';
import { encode } from '/share.js';

let eco = null; // the module as the page calls it (web/model.js)

const now = () => performance.now();
const routes = new Map(); // file -> {name, nodes}
const specs = new Map(); // preset id -> spec
let bundled = []; // the 10 bundled routes, in index.json order
let drawn = []; // 10 drawn routes of ~2000 nodes: {name, profile, nodes}
const cases = new Map(); // case name -> () => result
const keep = []; // results kept alive so nothing is optimised away

/** Loads the module, presets and bundled routes; builds every case. Returns case metadata. */
export async function setup({ drawnTarget = 2000, longTarget = 100_000 } = {}) {
  const t0 = now();
  await init();
  const initMs = now() - t0;
  eco = wrap(raw, checkPresets(raw, await fetchPresets('/presets/')));
  for (const id of ['camaro-bev', 'camaro-conv', 'camaro-phev']) specs.set(id, eco.preset(id));
  const index = (await (await fetch('/routes/index.json')).json()).routes;
  for (const r of index) {
    const text = await (await fetch('/routes/' + r.file)).text();
    const out = eco.parse_route(r.file, text);
    routes.set(r.file, { name: r.name, nodes: out.nodes });
  }
  bundled = index.map((r) => routes.get(r.file));
  drawn = drawnRoutes(10, drawnTarget);

  const meta = [];
  const add = (name, vehicle, nodes, fn, extra = {}) => {
    const id = `${name} | ${vehicle}`;
    if (cases.has(id)) throw new Error(`two cases ${id}`);
    cases.set(id, fn);
    meta.push({ id, case: name, vehicle, nodes, ...extra });
  };
  const req = (vehicle, rs, more = {}) => ({ vehicle: specs.get(vehicle), routes: rs.map((r) => ({ name: r.name, nodes: r.nodes })), weight: 0.5, objective: 'energy', ...more });
  const count = (rs) => rs.reduce((n, r) => n + r.nodes.length, 0);

  for (const [file, label] of [['udds.csv', 'udds'], ['hwfet.csv', 'hwfet'], ['us06.csv', 'us06']]) {
    for (const v of ['camaro-bev', 'camaro-conv', 'camaro-phev']) {
      const r = req(v, [routes.get(file)]);
      add(`evaluate ${label}`, v, count([routes.get(file)]), () => eco.evaluate(r));
    }
  }
  {
    // The same call with (almost) no series out: the difference is what the plot series cost.
    const r = req('camaro-bev', [routes.get('udds.csv')], { max_series_points: 10 });
    add('evaluate udds, max_series_points 10', 'camaro-bev', routes.get('udds.csv').nodes.length, () => eco.evaluate(r));
  }
  {
    const r = req('camaro-phev', [routes.get('udds.csv')], { charge_balance: true });
    add('evaluate udds charge_balance', 'camaro-phev', routes.get('udds.csv').nodes.length, () => eco.evaluate(r));
  }
  const long = repeatRoute(routes.get('udds.csv'), longTarget);
  {
    const r = req('camaro-bev', [long.route]);
    add(`evaluate long (udds x${long.copies})`, 'camaro-bev', long.route.nodes.length, () => eco.evaluate(r));
  }
  {
    const r = req('camaro-bev', bundled);
    add('evaluate 10 bundled routes', 'camaro-bev', count(bundled), () => eco.evaluate(r));
  }
  for (const v of ['camaro-bev', 'camaro-conv', 'camaro-phev']) {
    // The page's own request for its 10 drawn routes (max_series_points 1500, as web/app.js sends).
    const r = req(v, drawn, { max_series_points: 1500 });
    add('evaluate 10 drawn routes (page request)', v, count(drawn), () => eco.evaluate(r));
  }
  {
    // Not a simulation: simplify_route with a huge k packs the whole route
    // into a Float64Array and returns only its ends and stops, so this is
    // about what crossing the boundary with 100k nodes costs on the way in.
    const r = { name: long.route.name, nodes: long.route.nodes };
    const kept = eco.simplify_route(r, 1e9).nodes.length;
    add('simplify_route long, k=1e9 (input only)', '-', long.route.nodes.length, () => eco.simplify_route(r, 1e9), { notSimulated: true, out_nodes: kept });
  }
  {
    // The diagnosis view's call on a 23-minute measured trip (the e2e heater fixture, 1 Hz):
    // parse, prepare, every candidate and pair fitted by cross-validation (about 1,800 model runs).
    await initDiagnosis();
    const diag = wrapOnDemand(rawDiagnosis);
    const trip = new Uint8Array(await (await fetch('/__bench/trip.csv')).arrayBuffer());
    const dreq = { vehicle: eco.preset('i3-2014'), measured_file: 'i3-udds-heater-2500w.csv' };
    const verdict = diag.diagnose(dreq, trip).diagnosis.verdict;
    add('diagnose a 23-min i3 UDDS trip (1 Hz)', 'i3-2014', 0, () => diag.diagnose(dreq, trip), { diagnosis: true, verdict });
  }
  {
    const summaries = eco.evaluate(req('camaro-bev', bundled)).results.map((x) => x.summary);
    add('rank 10 summaries', 'camaro-bev', count(bundled), () => eco.rank(summaries, 0.5, 'energy'), { rescoring: true });
  }
  return { initMs, crossOriginIsolated: self.crossOriginIsolated, cases: meta, drawnNodes: drawn.map((r) => r.nodes.length) };
}

/**
 * Times every case. First all cases are called round-robin for at least
 * `warmMs` (and `warmCalls` times each), so the wasm code has tiered up
 * (Liftoff -> TurboFan) before anything is timed. Then `reps` rounds: in each
 * round every case gives one sample, so a slow spell of the machine hits all
 * cases alike instead of one. A sample is a batch of `inner` back-to-back
 * calls (inner chosen so a batch lasts >= minBatchMs, which matters only for
 * sub-millisecond calls), reported as ms per call.
 */
export function runAll(reps, warmMs, warmCalls, minBatchMs = 4) {
  const list = [...cases.entries()];
  const t0 = now();
  for (let k = 0; k < warmCalls || now() - t0 < warmMs; k++) for (const [, fn] of list) keep[0] = fn();
  const warmedMs = now() - t0;
  const inner = list.map(([, fn]) => {
    const t = now();
    keep[0] = fn();
    return Math.max(1, Math.min(2000, Math.ceil(minBatchMs / Math.max(now() - t, 0.001))));
  });
  const samples = list.map(() => []);
  for (let r = 0; r < reps; r++) {
    list.forEach(([, fn], c) => {
      const t = now();
      for (let i = 0; i < inner[c]; i++) keep[0] = fn();
      samples[c].push((now() - t) / inner[c]);
    });
  }
  return { warmedMs, cases: list.map(([name], c) => ({ name, samples: samples[c], inner: inner[c] })) };
}

/** `route` repeated until it has about `target` nodes, joined as Route::concat does (a stop meeting a stop merges). */
function repeatRoute(route, target) {
  const per = route.nodes.length - 1; // each further copy merges its first (standing) node into the last one
  const copies = Math.max(1, Math.round(target / per));
  const nodes = [];
  const origin = route.nodes[0].distance_m;
  for (let c = 0; c < copies; c++) {
    const offset = nodes.length ? nodes[nodes.length - 1].distance_m : 0;
    route.nodes.forEach((n, k) => {
      const last = nodes[nodes.length - 1];
      if (k === 0 && last && last.speed_mps === 0 && n.speed_mps === 0) { last.idle_s += n.idle_s; return; }
      nodes.push({ distance_m: n.distance_m - origin + offset, speed_mps: n.speed_mps, grade_pct: n.grade_pct, idle_s: n.idle_s });
    });
  }
  return { copies, route: { name: `${route.name} x${copies}`, nodes } };
}

/** A deterministic pseudo-random sequence in [0, 1). */
function lcg(seed) {
  let s = seed >>> 0;
  return () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 4294967296);
}

/**
 * Ten drawn routes of about `target` nodes each, from mostly town (stops,
 * 30-50 km/h) to mostly highway (80-110 km/h), with hills: so they rank
 * differently by time and energy. The last stretch is trimmed so each lands
 * within a few nodes of `target`.
 */
function drawnRoutes(count, target) {
  const out = [];
  for (let i = 0; i < count; i++) {
    const rnd = lcg(1000 + 7919 * i);
    const highway = i / (count - 1);
    const name = `Bench route ${String(i + 1).padStart(2, '0')}`;
    const stretches = [];
    let nodes = [];
    while (nodes.length < target) {
      const hw = rnd() < highway;
      const s = hw
        ? { length_m: 500 + 100 * Math.floor(rnd() * 30), speed_limit_mps: [22.2, 25, 27.8, 30.6][Math.floor(rnd() * 4)], grade_pct: Math.round((rnd() * 6 - 3) * 2) / 2 }
        : { length_m: 100 + 50 * Math.floor(rnd() * 12), speed_limit_mps: [8.3, 11.1, 13.9][Math.floor(rnd() * 3)], grade_pct: Math.round((rnd() * 8 - 4) * 2) / 2 };
      if (!hw && rnd() < 0.5) s.stop_s = 5 * Math.floor(rnd() * 7);
      stretches.push(s);
      nodes = eco.route_from_profile({ name, stretches }).nodes;
    }
    // Trim the last stretch (binary search on its length, whole metres) to land closest to target.
    const last = stretches[stretches.length - 1];
    let lo = 1, hi = last.length_m;
    while (hi - lo > 1) {
      const mid = Math.floor((lo + hi) / 2);
      last.length_m = mid;
      const n = eco.route_from_profile({ name, stretches }).nodes.length;
      if (n >= target) hi = mid; else lo = mid;
    }
    last.length_m = hi;
    nodes = eco.route_from_profile({ name, stretches }).nodes;
    out.push({ name, profile: { name, stretches }, nodes });
  }
  return out;
}

/** The page's share fragment (`v1.…`, built with web/share.js's own encoder) for the 10 drawn routes. */
export async function shareFragment() {
  const state = {
    routes: drawn.map((r) => ({ kind: 'drawn', name: r.name, profile: r.profile })),
    vehicle: { preset: 'camaro-bev', overrides: {} },
    weight: 0.5, objective: 'energy', soc: null, chargeBalance: false, units: 'metric',
  };
  return encode(state);
}

// The comparison as a URL fragment: `#v1.` + base64url(deflate-raw(JSON)).
// The same encoding is kept in localStorage. Decoding is bounded (2 MB after
// inflating, read in chunks), version checked and every field validated here;
// the model then validates the values themselves (profiles, nodes, vehicle).
//
// Optional parts (v1 stays: links without them open as before):
// - `dg`: the diagnosis of a measured trip. It is diagnosed for the link's
//   vehicle (`veh`, the page has one vehicle selection), so it carries no
//   vehicle of its own. `dg.m` is the measured trip as the model's 1 Hz
//   compact copy (`{f: file, n: name, s: speed cm/s, g: grade 0.01 %,
//   b: battery 10 W, u: fuel 10 W}`, each delta-encoded as packNodes does;
//   `b`/`u` left out when not measured; `a`: its mean ambient, °C, when
//   logged) or, for a component table, its text
//   (`{f, x}`). `dg.c` / `dg.v`: the calibration / validation trips, compact
//   the same way (the page leaves them out when the link would exceed 16 KB).
//   `dg.b: 1`: the validation trip is the way back; `dg.s: 1`: the user
//   stopped the diagnosis before it finished (the page opens it stopped).
//   `dg.k`: the calibration as its result (`{f: file, x: the model's
//   CalibratedState}`, checked by the model), with or without its trip: the
//   model uses it for the vehicle it was made for.
// - `vw: 'd'`: the link opens on the diagnosis view.
// - `m`: the model's form, 'default' or 'thesis' (crates/model/src/model.rs). Every new
//   link has it. A link without it was made before the model had two forms,
//   when the page ran the thesis' sub-models: it opens in the thesis form,
//   so that it shows what its sender saw.
// - `pr`: the user's energy prices for the cost column, `[per kWh, per litre]`
//   (in € or $ by the units), only when the user set them; without it the
//   page's defaults (text.js PRICES).

import { isObj } from './dom.js';

export const PREFIX = 'v1.';
const MAX_INFLATED = 2 * 1024 * 1024;
const MAX_FRAGMENT = 4 * 1024 * 1024;
const MAX_ROUTES = 50;
const MAX_NODES = 2_000_000;
const MAX_SAMPLES = 86_400; // a compact trip: a day of 1 Hz driving (as the model's MAX_COMPACT_SAMPLES)
const MAX_TABLE = 200_000; // characters of a component table
const MAX_CALIBRATED = 50_000; // characters of a calibration's result (a few thousand in practice)
const MAX_SAMPLE_VALUE = 1e9;

// ---- node quantisation (the page uses quantised nodes for uploads, so a link reproduces them exactly) ----

const Q = { d: 10, v: 100, g: 100, i: 10 };

/** Rounds nodes to 0.1 m, 0.01 m/s, 0.01 %, 0.1 s; keeps a moving node moving and distances increasing. */
export function quantiseNodes(nodes) {
  const out = [];
  for (const n of nodes) {
    const d = Math.round(n.distance_m * Q.d);
    let v = Math.round(n.speed_mps * Q.v);
    if (v === 0 && n.speed_mps > 0) v = 1;
    const g = Math.round(n.grade_pct * Q.g);
    const i = Math.round((n.idle_s || 0) * Q.i);
    const prev = out[out.length - 1];
    if (prev && d <= prev.d) {
      // Closer than 0.1 m to the previous node: merge into it.
      prev.i += i;
      if (v === 0) prev.v = 0;
      continue;
    }
    out.push({ d, v, g, i });
  }
  return out.map((q) => ({ distance_m: q.d / Q.d, speed_mps: q.v / Q.v, grade_pct: q.g / Q.g, idle_s: q.i / Q.i }));
}

function packNodes(nodes) {
  const d = [], v = [], g = [], i = [];
  let pd = 0, pv = 0, pg = 0;
  nodes.forEach((n, k) => {
    const qd = Math.round(n.distance_m * Q.d), qv = Math.round(n.speed_mps * Q.v), qg = Math.round(n.grade_pct * Q.g), qi = Math.round(n.idle_s * Q.i);
    d.push(qd - pd); v.push(qv - pv); g.push(qg - pg);
    pd = qd; pv = qv; pg = qg;
    if (qi) i.push(k, qi);
  });
  return { d, v, g, i };
}

function unpackNodes(p, where) {
  for (const k of ['d', 'v', 'g', 'i']) intArray(p[k], `${where}.${k}`);
  const n = p.d.length;
  if (n < 2 || n > MAX_NODES) fail(`${where}: expected 2 to ${MAX_NODES} nodes, got ${n}`);
  if (p.v.length !== n || p.g.length !== n) fail(`${where}: the node columns have different lengths (${n}, ${p.v.length}, ${p.g.length})`);
  if (p.i.length % 2) fail(`${where}.i: expected index/idle pairs`);
  const nodes = new Array(n);
  let d = 0, v = 0, g = 0;
  for (let k = 0; k < n; k++) {
    d += p.d[k]; v += p.v[k]; g += p.g[k];
    nodes[k] = { distance_m: d / Q.d, speed_mps: v / Q.v, grade_pct: g / Q.g, idle_s: 0 };
  }
  for (let k = 0; k < p.i.length; k += 2) {
    const at = p.i[k];
    if (at < 0 || at >= n) fail(`${where}.i: node index ${at} out of range 0..${n - 1}`);
    nodes[at].idle_s = p.i[k + 1] / Q.i;
  }
  return nodes;
}

// ---- compact trips (the diagnosis' 1 Hz copy, integers from the model) ----

function deltas(a) {
  const out = new Array(a.length);
  let p = 0;
  for (let k = 0; k < a.length; k++) { out[k] = a[k] - p; p = a[k]; }
  return out;
}

function undelta(a, where) {
  const out = new Array(a.length);
  let v = 0;
  for (let k = 0; k < a.length; k++) {
    v += a[k];
    if (Math.abs(v) > MAX_SAMPLE_VALUE) fail(`${where}[${k}]: the value is out of range`);
    out[k] = v;
  }
  return out;
}

/** `{file, compact: {name, speed_cmps, grade_cpct, battery_dw, fuel_dw, torque_dnm, engine_rpm}}` -> wire. */
function packTrip(t) {
  const c = t.compact;
  const w = { f: t.file, n: c.name, s: deltas(c.speed_cmps), g: deltas(c.grade_cpct) };
  if (c.battery_dw.length) w.b = deltas(c.battery_dw);
  if (c.fuel_dw.length) w.u = deltas(c.fuel_dw);
  if (c.torque_dnm?.length) w.q = deltas(c.torque_dnm);
  if (c.engine_rpm?.length) w.r = deltas(c.engine_rpm);
  if (Number.isFinite(c.ambient_c)) w.a = c.ambient_c;
  return w;
}

function unpackTrip(p, where) {
  if (!isObj(p)) fail(`${where}: expected an object`);
  onlyKeys(p, ['f', 'n', 's', 'g', 'b', 'u', 'q', 'r', 'a'], where);
  const file = str(p.f, `${where}.file`, 255);
  const name = str(p.n, `${where}.name`, 500);
  const cols = {};
  for (const [k, key] of [['s', 'speed_cmps'], ['g', 'grade_cpct'], ['b', 'battery_dw'], ['u', 'fuel_dw'], ['q', 'torque_dnm'], ['r', 'engine_rpm']]) {
    const a = p[k] === undefined && (k === 'b' || k === 'u' || k === 'q' || k === 'r') ? [] : p[k];
    intArray(a, `${where}.${key}`);
    cols[key] = undelta(a, `${where}.${key}`);
  }
  const n = cols.speed_cmps.length;
  if (n < 3 || n > MAX_SAMPLES) fail(`${where}.speed_cmps: expected 3 to ${MAX_SAMPLES} samples, got ${n}`);
  for (const key of ['grade_cpct', 'battery_dw', 'fuel_dw', 'torque_dnm', 'engine_rpm']) {
    const m = cols[key].length;
    if (m !== n && !(m === 0 && key !== 'grade_cpct')) fail(`${where}.${key}: ${m} values for ${n} samples`);
  }
  if (!cols.battery_dw.length && !cols.fuel_dw.length) fail(`${where}: no energy channel (battery_dw or fuel_dw)`);
  // The log's mean ambient, °C (the model drives at that day's road load).
  if (p.a !== undefined) cols.ambient_c = numIn(p.a, `${where}.ambient_c`, -80, 80);
  return { file, compact: { name, ...cols } };
}

/** The diagnosis part: `{measured: {kind: 'trip', file, compact} | {kind: 'table', file, text}, calibrate?, validate?, wayBack?, stopped?}`. */
function packDiagnosis(d) {
  const w = { m: d.measured.kind === 'table' ? { f: d.measured.file, x: d.measured.text } : packTrip(d.measured) };
  if (d.calibrate) w.c = packTrip(d.calibrate);
  if (d.calibrated) w.k = { f: d.calibrated.file, x: d.calibrated.state };
  if (d.validate) w.v = packTrip(d.validate);
  if (d.validate && d.wayBack) w.b = 1;
  if (d.stopped) w.s = 1;
  return w;
}

function unpackDiagnosis(w) {
  if (!isObj(w)) fail('diagnosis: expected an object');
  onlyKeys(w, ['m', 'c', 'v', 'b', 's', 'k'], 'diagnosis');
  if (!isObj(w.m)) fail('diagnosis.measured: expected an object');
  let measured;
  if ('x' in w.m) {
    onlyKeys(w.m, ['f', 'x'], 'diagnosis.measured');
    measured = { kind: 'table', file: str(w.m.f, 'diagnosis.measured.file', 255), text: str(w.m.x, 'diagnosis.measured.text', MAX_TABLE) };
  } else {
    measured = { kind: 'trip', ...unpackTrip(w.m, 'diagnosis.measured') };
  }
  const out = { measured };
  if (w.c !== undefined) out.calibrate = unpackTrip(w.c, 'diagnosis.calibrate');
  if (w.v !== undefined) out.validate = unpackTrip(w.v, 'diagnosis.validate');
  if (w.k !== undefined) {
    // Its fields and values are the model's to check (`diagnosis::calibrated`).
    if (!isObj(w.k)) fail('diagnosis.calibrated: expected an object');
    onlyKeys(w.k, ['f', 'x'], 'diagnosis.calibrated');
    if (!isObj(w.k.x)) fail('diagnosis.calibrated.state: expected an object');
    if (JSON.stringify(w.k.x).length > MAX_CALIBRATED) fail(`diagnosis.calibrated.state: longer than ${MAX_CALIBRATED} characters`);
    out.calibrated = { file: str(w.k.f, 'diagnosis.calibrated.file', 255), state: w.k.x };
  }
  if (w.b !== undefined) {
    if (w.b !== 1 || !out.validate) fail('diagnosis.way_back: expected 1, with a validation trip');
    out.wayBack = true;
  }
  if (w.s !== undefined) {
    if (w.s !== 1) fail('diagnosis.stopped: expected 1');
    out.stopped = true;
  }
  return out;
}

// ---- validation helpers ----

function fail(msg) { throw new Error(`This link is not valid: ${msg}.`); }
function str(v, where, max = 200) {
  if (typeof v !== 'string') fail(`${where}: expected text`);
  if (v.length > max) fail(`${where}: longer than ${max} characters`);
  return v;
}
function numIn(v, where, lo, hi) {
  if (typeof v !== 'number' || !Number.isFinite(v)) fail(`${where}: expected a number`);
  if (v < lo || v > hi) fail(`${where}: expected ${lo} to ${hi}, got ${v}`);
  return v;
}
function intArray(a, where) {
  if (!Array.isArray(a)) fail(`${where}: expected a list of numbers`);
  for (let k = 0; k < a.length; k++) if (!Number.isInteger(a[k])) fail(`${where}[${k}]: expected a whole number`);
}
function onlyKeys(o, keys, where) {
  for (const k of Object.keys(o)) if (!keys.includes(k)) fail(`${where}: unknown field \`${k}\``);
}

// ---- comparison <-> wire object ----

/** What the map's search found a route as (route_plan's kinds). */
const MAP_PLANS = ['fastest', 'least', 'weighted', 'pareto'];

/**
 * `state` = {routes: [{name, kind: 'drawn'|'bundled'|'uploaded'|'map', profile?, file?, nodes,
 *   vertices?, network?, plan? (map: the path, its network's id, what the search found it as)}],
 *   vehicle: {preset, overrides} | {custom: spec}, weight, objective, soc, chargeBalance, units,
 *   model: 'default'|'thesis', diagnosis?: see packDiagnosis, view?: 'compare'|'diagnose'}
 */
export function toWire(state) {
  const w = {
    r: state.routes.map((r) => {
      if (r.kind === 'drawn') {
        const p = r.profile;
        const w = { k: 'd', n: r.name, s: p.stretches.map((s) => (s.stop_s === undefined || s.stop_s === null ? [s.length_m, s.speed_limit_mps, s.grade_pct] : [s.length_m, s.speed_limit_mps, s.grade_pct, s.stop_s])) };
        if (p.accel_mps2 !== undefined) w.a = p.accel_mps2;
        if (p.decel_mps2 !== undefined) w.b = p.decel_mps2;
        return w;
      }
      if (r.kind === 'bundled') return { k: 'b', f: r.file, n: r.name };
      if (r.kind === 'map') {
        // The network (when not the bundled one) and what the search found the route as.
        const m = { k: 'm', n: r.name, ...packNodes(r.nodes), x: r.vertices || [] };
        if (r.network && r.network !== 'denver') m.w = r.network;
        if (r.plan && r.plan.length) m.p = r.plan.join(',');
        return m;
      }
      return { k: 'u', n: r.name, ...packNodes(r.nodes) };
    }),
    veh: state.vehicle.custom ? { c: state.vehicle.custom } : { p: state.vehicle.preset, o: state.vehicle.overrides || {} },
    w: state.weight,
    o: state.objective,
    s: state.soc,
    cb: state.chargeBalance,
    u: state.units,
    m: state.model,
  };
  if (state.diagnosis) w.dg = packDiagnosis(state.diagnosis);
  if (state.view === 'diagnose') w.vw = 'd';
  if (state.price) w.pr = [state.price.kwh, state.price.l];
  return w;
}

/** Validates a wire object; returns the comparison with drawn/bundled routes still to be built. */
export function fromWire(w) {
  if (!isObj(w)) fail('expected an object');
  onlyKeys(w, ['r', 'veh', 'w', 'o', 's', 'cb', 'u', 'm', 'dg', 'vw', 'pr'], 'comparison');
  if (!Array.isArray(w.r)) fail('routes: expected a list');
  if (w.r.length > MAX_ROUTES) fail(`routes: at most ${MAX_ROUTES}, got ${w.r.length}`);
  const routes = w.r.map((r, i) => {
    const at = `routes[${i}]`;
    if (!isObj(r)) fail(`${at}: expected an object`);
    const name = str(r.n, `${at}.name`);
    if (r.k === 'd') {
      onlyKeys(r, ['k', 'n', 's', 'a', 'b'], at);
      if (!Array.isArray(r.s) || r.s.length === 0 || r.s.length > 10000) fail(`${at}.stretches: expected 1 to 10000 stretches`);
      const stretches = r.s.map((s, j) => {
        const sat = `${at}.stretches[${j}]`;
        if (!Array.isArray(s) || s.length < 3 || s.length > 4) fail(`${sat}: expected [length, limit, grade, stop?]`);
        const o = { length_m: numIn(s[0], `${sat}.length_m`, -1e9, 1e9), speed_limit_mps: numIn(s[1], `${sat}.speed_limit_mps`, -1e9, 1e9), grade_pct: numIn(s[2], `${sat}.grade_pct`, -1e9, 1e9) };
        if (s.length === 4) o.stop_s = numIn(s[3], `${sat}.stop_s`, -1e9, 1e9);
        return o;
      });
      const profile = { name, stretches };
      if (r.a !== undefined) profile.accel_mps2 = numIn(r.a, `${at}.accel`, -1e9, 1e9);
      if (r.b !== undefined) profile.decel_mps2 = numIn(r.b, `${at}.decel`, -1e9, 1e9);
      return { kind: 'drawn', name, profile };
    }
    if (r.k === 'b') {
      onlyKeys(r, ['k', 'n', 'f'], at);
      const file = str(r.f, `${at}.file`, 100);
      if (!/^[a-z0-9-]+\.csv$/.test(file)) fail(`${at}.file: \`${file}\` is not a bundled route file name`);
      return { kind: 'bundled', name, file };
    }
    if (r.k === 'u') {
      onlyKeys(r, ['k', 'n', 'd', 'v', 'g', 'i'], at);
      return { kind: 'uploaded', name, nodes: unpackNodes(r, at) };
    }
    if (r.k === 'm') {
      onlyKeys(r, ['k', 'n', 'd', 'v', 'g', 'i', 'x', 'w', 'p'], at);
      if (!Array.isArray(r.x) || r.x.length > 100000 || !r.x.every((x) => Number.isInteger(x) && x >= 0)) fail(`${at}.vertices: expected a list of vertex numbers`);
      const network = r.w === undefined ? 'denver' : str(r.w, `${at}.network`, 200);
      const plan = r.p === undefined ? [] : str(r.p, `${at}.plan`, 100).split(',');
      if (!plan.every((k) => MAP_PLANS.includes(k))) fail(`${at}.plan: expected ${MAP_PLANS.join(', ')}, got \`${r.p}\``);
      return { kind: 'map', name, nodes: unpackNodes(r, at), vertices: r.x, network, plan };
    }
    fail(`${at}.kind: expected d, b, u or m`);
  });
  if (!isObj(w.veh)) fail('vehicle: expected an object');
  let vehicle;
  if ('c' in w.veh) {
    onlyKeys(w.veh, ['c'], 'vehicle');
    if (!isObj(w.veh.c)) fail('vehicle.custom: expected a vehicle object');
    vehicle = { custom: w.veh.c };
  } else {
    onlyKeys(w.veh, ['p', 'o'], 'vehicle');
    const preset = str(w.veh.p, 'vehicle.preset', 100);
    if (w.veh.o !== undefined && !isObj(w.veh.o)) fail('vehicle.overrides: expected an object');
    vehicle = { preset, overrides: w.veh.o || {} };
  }
  const weight = numIn(w.w, 'weight', 0, 1);
  if (!['energy', 'ghg', 'peu'].includes(w.o)) fail('objective: expected energy, ghg or peu');
  const soc = w.s === null || w.s === undefined ? null : numIn(w.s, 'initial SOC', 0, 100);
  if (w.cb !== undefined && typeof w.cb !== 'boolean') fail('charge balance: expected true or false');
  const units = w.u === undefined ? 'metric' : w.u;
  if (!['metric', 'us'].includes(units)) fail('units: expected metric or us');
  // No form: a link from before the default form, made with the thesis' sub-models.
  const model = w.m === undefined ? 'thesis' : w.m;
  if (!['default', 'thesis'].includes(model)) fail('model: expected default or thesis');
  const diagnosis = w.dg === undefined ? null : unpackDiagnosis(w.dg);
  if (w.vw !== undefined && w.vw !== 'd') fail('view: expected d');
  let price = null;
  if (w.pr !== undefined) {
    if (!Array.isArray(w.pr) || w.pr.length !== 2) fail('prices: expected [per kWh, per litre]');
    price = { kwh: numIn(w.pr[0], 'price per kWh', 0, 1000), l: numIn(w.pr[1], 'price per litre', 0, 1000) };
  }
  return { routes, vehicle, weight, objective: w.o, soc, chargeBalance: !!w.cb, units, model, diagnosis, view: w.vw === 'd' ? 'diagnose' : 'compare', price };
}

// ---- bytes ----

function b64urlEncode(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function b64urlDecode(text) {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) fail('it contains characters that are not base64url');
  if (text.length % 4 === 1) fail('it is truncated (its length is impossible for base64url)');
  const b = text.replace(/-/g, '+').replace(/_/g, '/');
  const bin = atob(b + '='.repeat((4 - (b.length % 4)) % 4));
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

async function deflate(text) {
  const stream = new Blob([new TextEncoder().encode(text)]).stream().pipeThrough(new CompressionStream('deflate-raw'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

async function inflateLimited(bytes, limit) {
  const reader = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate-raw')).getReader();
  const chunks = [];
  let total = 0;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      total += value.length;
      if (total > limit) {
        reader.cancel().catch(() => {});
        fail(`it inflates to more than ${limit / 1024 / 1024} MB`);
      }
      chunks.push(value);
    }
  } catch (e) {
    if (e.message && e.message.startsWith('This link')) throw e;
    fail('it is truncated or damaged (the compressed data does not decompress)');
  }
  const out = new Uint8Array(total);
  let o = 0;
  for (const c of chunks) { out.set(c, o); o += c.length; }
  return out;
}

/** Whether a comparison inflates to at most the 2 MB a link or the saved state may have. */
export function withinCap(state) {
  return new TextEncoder().encode(JSON.stringify(toWire(state))).length <= MAX_INFLATED;
}

/** The fragment text (without `#`) for a comparison. */
export async function encode(state) {
  return PREFIX + b64urlEncode(await deflate(JSON.stringify(toWire(state))));
}

/** Decodes `v1.…` to a validated comparison; throws an Error with a readable message. */
export async function decode(fragment) {
  if (fragment.length > MAX_FRAGMENT) fail('it is longer than 4 MB');
  const m = /^v(\d+)\.(.*)$/s.exec(fragment);
  if (!m) fail('it does not start with a version (`#v1.`)');
  if (m[1] !== '1') fail(`it is version ${m[1]}; this page reads version 1`);
  if (!m[2]) fail('it is empty after `v1.`');
  const bytes = await inflateLimited(b64urlDecode(m[2]), MAX_INFLATED);
  let json;
  try {
    json = JSON.parse(new TextDecoder('utf-8', { fatal: true }).decode(bytes));
  } catch {
    fail('it is truncated or damaged (its content is not valid JSON)');
  }
  return fromWire(json);
}

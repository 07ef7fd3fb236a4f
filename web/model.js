// The page's side of the WebAssembly boundary (crates/wasm-route/src/lib.rs). Structured data
// crosses as JSON text (JSON.stringify here, serde_json in the module: far
// cheaper than building objects field by field across the boundary); route
// nodes go in and plot series come out as one Float64Array each. Every
// function here takes and returns plain objects, so the rest of the page
// never sees the packing. Nothing here computes a figure.

/**
 * The values of the `mode` series channel (`api::Series::mode`: a PHEV's mode
 * per step as the discriminant of `phev::Mode`, -1 none), by the mode's name
 * in the model (`phev::Mode::name`). Series cross as one Float64Array, so the
 * mode comes as a number: this is the one place that maps it.
 */
export const HYBRID_MODE = { cd: 0, engine_loading: 1, engine_efficiency: 2 };

/** Values per packed node: distance_m, speed_mps, grade_pct, idle_s. */
const NODE = 4;

/** The nodes of `routes` as one Float64Array, and each route's count. */
export function packNodes(routes) {
  const counts = new Uint32Array(routes.length);
  let n = 0;
  routes.forEach((r, i) => { counts[i] = r.nodes.length; n += r.nodes.length; });
  const packed = new Float64Array(NODE * n);
  let k = 0;
  for (const r of routes) {
    for (const x of r.nodes) {
      packed[k++] = x.distance_m; packed[k++] = x.speed_mps; packed[k++] = x.grade_pct; packed[k++] = x.idle_s;
    }
  }
  return { counts, packed };
}

function unpackNodes(packed) {
  const nodes = new Array(packed.length / NODE);
  for (let i = 0, k = 0; i < nodes.length; i++, k += NODE) {
    nodes[i] = { distance_m: packed[k], speed_mps: packed[k + 1], grade_pct: packed[k + 2], idle_s: packed[k + 3] };
  }
  return nodes;
}

/**
 * The bundled vehicles' files (data, fetched like the bundled routes:
 * scripts/build.sh bundles the files web/presets/index.json lists into
 * `presets/all.json`, one request). Needs no module, so the page starts it
 * while the module compiles. Resolves to `[{file, text}]`.
 */
export async function fetchPresets(base = 'presets/') {
  const res = await fetch(base + 'all.json');
  if (!res.ok) throw new Error(`The vehicle presets could not be loaded (HTTP ${res.status}).`);
  return (await res.json()).presets;
}

/** The fetched presets checked by the module: `[{id, name, powertrain, variants, spec}]`. */
export function checkPresets(m, fetched) {
  return fetched.map((p) => JSON.parse(m.preset_info(p.file, p.text)));
}

/** The route comparison's module `m` with plain-object calls; `presets` from `checkPresets`. */
export function wrap(m, presets) {
  const J = JSON.parse;
  const S = JSON.stringify;
  const byId = new Map(presets.map((p) => [p.id, p]));
  return {
    last_panic: () => m.last_panic(),
    self_test_panic: () => m.self_test_panic(),
    presets: () => presets,
    /** A preset's spec by `id` or `id:variant`. */
    preset: (id) => {
      const cut = id.indexOf(':');
      const base = cut < 0 ? id : id.slice(0, cut);
      const p = byId.get(base);
      if (!p) throw new Error(`unknown preset \`${base}\`; presets: ${[...byId.keys()].join(', ')}`);
      return cut < 0 ? structuredClone(p.spec) : J(m.apply_variant(S(p.spec), id.slice(cut + 1)));
    },
    check_vehicle: (spec) => J(m.check_vehicle(S(spec))),
    merge_vehicle: (base, patch) => J(m.merge_vehicle(S(base), S(patch || {}))),
    vehicle_patch: (base, cur) => J(m.vehicle_patch(S(base), S(cur))),
    spec_in_form: (spec, form) => J(m.spec_in_form(S(spec), form)),
    parse_vehicle: (file, text) => J(m.parse_vehicle(file, text)),
    /** 'gpx' (read by the on-demand module) or 'text' (CSV, route JSON). */
    route_format: (file, text) => m.route_format(file, text.trimStart().slice(0, 256)),
    parse_route: (file, text) => J(m.parse_route(file, text)),
    route_from_profile: (profile) => J(m.route_from_profile(S(profile))),
    evaluate: (req) => {
      const { counts, packed } = packNodes(req.routes);
      const out = m.evaluate(S({ ...req, routes: req.routes.map((r) => ({ name: r.name, nodes: [] })) }), counts, packed);
      let res;
      let series;
      try { res = J(out.json()); series = out.series(); } finally { out.free(); }
      let at = 0;
      res.results.forEach((r, i) => {
        const n = res.series_points[i];
        const s = {};
        for (const c of res.series_channels) { s[c] = series.subarray(at, at + n); at += n; }
        r.series = s;
      });
      delete res.series_channels;
      delete res.series_points;
      return res;
    },
    rank: (summaries, weight, objective) => J(m.rank(S(summaries), weight, objective)),
    versus: (ranking) => J(m.versus(S(ranking))),
    route_to_json: (route) => m.route_to_json(S(route)),
    route_to_csv: (route) => m.route_to_csv(S(route)),
    simplify_route: (route, k) => ({ name: route.name, nodes: unpackNodes(m.simplify_route(packNodes([route]).packed, k)) }),
  };
}

/** The on-demand module (diagnosis, GPX import) with plain-object calls. */
export function wrapOnDemand(m) {
  const J = JSON.parse;
  const S = JSON.stringify;
  return {
    last_panic: () => m.last_panic(),
    self_test_panic: () => m.self_test_panic(),
    diagnose: (req, measured, calibrate, validate) => J(m.diagnose(S(req), measured, calibrate, validate)),
    compact_trip_csv: (compact) => m.compact_trip_csv(S(compact)),
    compact_trips: (req, measured, calibrate, validate) => J(m.compact_trips(S(req), measured, calibrate, validate)),
    pair_track: (logName, log, trackName, track) => m.pair_track(logName, log, trackName, track),
    /** `files`: [{name, bytes: Uint8Array}], joined end to end into one measured-trip CSV text. */
    join_trips: (files) => {
      const data = new Uint8Array(files.reduce((n, f) => n + f.bytes.length, 0));
      let at = 0;
      for (const f of files) { data.set(f.bytes, at); at += f.bytes.length; }
      return m.join_trips(S(files.map((f) => f.name)), new Uint32Array(files.map((f) => f.bytes.length)), data);
    },
    parse_gpx: (file, text) => J(m.parse_gpx(file, text)),
    route_format: (file, text) => m.route_format(file, text.trimStart().slice(0, 256)),
    parse_route_bytes: (file, bytes) => J(m.parse_route_bytes(file, bytes)),
    /** The routes between two vertices of a network (its file's text) for `req` = {vehicle, from, to, weight, objective, form, pareto}. */
    route_plan: (network, req) => J(m.route_plan(network, S(req))),
    /** A network's drawing: {name, attribution, vertices: [[lon, lat]], edges: [{a, b, line}]}. */
    network_outline: (network) => J(m.network_outline(network)),
    /** An uploaded RouteE Compass dataset (`files`: [{name, text}], decompressed) as a network file's text. */
    compass_network: (name, files) => m.compass_network(name, S(files)),
    /** An end typed as text, `req` = {text, places: [{name, lon, lat}], end}: {vertex, lon, lat, vertex_m, road_m, place}. */
    snap_point: (network, req) => J(m.snap_point(network, S(req))),
  };
}

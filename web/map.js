// The routes panel's map: a road network (downtown Denver, bundled, or an
// uploaded RouteE Compass dataset) drawn as SVG, with wheel/pinch zoom and
// drag pan; a click sets the origin, then the destination (or they are typed:
// a named place or LON, LAT), and the on-demand module's `route_plan` finds
// the fastest, least and weighted routes between them, which join the
// comparison as ordinary routes (kind 'map'), and on request the time–energy
// trade-offs (Pareto), drawn dashed and listed to be added. The module reads
// the network, snaps typed points and computes every route; this file draws
// and picks the vertex nearest a click.

import { el, svg, clear, $, COLORS } from './dom.js';
import { T } from './text.js';
import { state, derived } from './state.js';
import { callDiagnosis } from './engine.js';
import { showError, clearError } from './messages.js';
import { quantiseNodes } from './share.js';
import { addRoutes, buildRoute } from './routes-panel.js';
import { readCompass } from './map-upload.js';

/** The bundled network and its named places (routes/networks/SOURCE.md). */
export const BUNDLED = 'denver';
const BUNDLED_URL = 'routes/networks/denver.json';
const PLACES_URL = 'routes/networks/denver-places.json';
/** SVG units per degree of latitude. */
const SCALE = 10000;

let bundled = null; // the bundled network, once fetched: {id, text, places}
let net = null; // the network shown: {id, text, places, outline, uploaded}
let pts = []; // the vertices in SVG coordinates
let byEnds = new Map(); // "a-b" → polyline in SVG coordinates, both directions
let view = null; // the viewBox {x, y, w, h}
let full = null; // the whole network's box
let ends = { a: null, b: null }; // the chosen ends: {vertex, place?, vertex_m?}
let typed = { a: '', b: '' }; // the text each end was last set from
let snapping = { a: null, b: null }; // the snap of that text under way (a promise of whether it was accepted)
let pareto = []; // the last search's trade-offs: {route (as route_plan gives it), name}
let dom = null;
let panelBox = null;

function project(lon, lat) {
  return [(lon - full.lon0) * full.k * SCALE, (full.lat1 - lat) * SCALE];
}

/** Makes `n` ({id, text, places, uploaded}) the network shown: its drawing from `network_outline`. */
async function useNetwork(n) {
  const outline = await callDiagnosis('network_outline', n.text);
  net = { ...n, outline };
  const lons = outline.vertices.map((v) => v[0]), lats = outline.vertices.map((v) => v[1]);
  let [lon0, lon1, lat0, lat1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < lons.length; i++) {
    lon0 = Math.min(lon0, lons[i]); lon1 = Math.max(lon1, lons[i]); lat0 = Math.min(lat0, lats[i]); lat1 = Math.max(lat1, lats[i]);
  }
  const k = Math.cos(((lat0 + lat1) / 2) * Math.PI / 180);
  full = { lon0, lat1, k, w: Math.max((lon1 - lon0) * k * SCALE, 1), h: Math.max((lat1 - lat0) * SCALE, 1) };
  pts = outline.vertices.map((v) => project(v[0], v[1]));
  byEnds = new Map();
  for (const e of outline.edges) {
    const line = e.line.map((p) => project(p[0], p[1]));
    byEnds.set(`${e.a}-${e.b}`, line);
    if (!byEnds.has(`${e.b}-${e.a}`)) byEnds.set(`${e.b}-${e.a}`, [...line].reverse());
  }
  ends = { a: null, b: null };
  typed = { a: '', b: '' };
  snapping = { a: null, b: null };
  pareto = [];
}

async function loadBundled() {
  if (!bundled) {
    const [res, placesRes] = await Promise.all([fetch(BUNDLED_URL), fetch(PLACES_URL)]);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const places = placesRes.ok ? (await placesRes.json()).places : [];
    bundled = { id: BUNDLED, text: await res.text(), places, uploaded: false };
  }
  await useNetwork(bundled);
}

const pathOf = (line) => line.map((p, i) => (i ? 'L' : 'M') + p[0].toFixed(1) + ',' + p[1].toFixed(1)).join('');

function setView(v) {
  view = v;
  dom.svg.setAttribute('viewBox', `${v.x} ${v.y} ${v.w} ${v.h}`);
}

function toSvg(clientX, clientY) {
  const p = new DOMPoint(clientX, clientY).matrixTransform(dom.svg.getScreenCTM().inverse());
  return [p.x, p.y];
}

function zoomAt(cx, cy, factor) {
  const [x, y] = toSvg(cx, cy);
  const w = Math.min(Math.max(view.w / factor, full.w / 40), full.w * 4);
  const f = w / view.w;
  setView({ x: x - (x - view.x) * f, y: y - (y - view.y) * f, w, h: view.h * f });
}

function nearest(x, y) {
  let best = 0, d = Infinity;
  pts.forEach((p, i) => { const q = (p[0] - x) ** 2 + (p[1] - y) ** 2; if (q < d) { d = q; best = i; } });
  return best;
}

/** An end set on the map (a click or a drag): the vertex, and its point in the text field. */
function setEndAt(key, v) {
  ends[key] = { vertex: v };
  typed[key] = T.mapPoint(net.outline.vertices[v][0], net.outline.vertices[v][1]);
  snapping[key] = null;
  dom.inputs[key].value = typed[key];
  dom.inputs[key].removeAttribute('aria-invalid');
}

/** Shows the chosen ends: the markers and what they are. */
function showEnds() {
  for (const key of ['a', 'b']) {
    const m = dom.markers[key], e = ends[key];
    m.style.display = e === null ? 'none' : '';
    if (e !== null) m.setAttribute('transform', `translate(${pts[e.vertex][0]},${pts[e.vertex][1]})`);
  }
  dom.chosen.textContent = T.mapChosen(ends.a, ends.b);
}

/** An end typed as text (a place or LON, LAT), snapped by the module; resolves to false (the message shown) if refused. */
function resolveTyped(key) {
  const input = dom.inputs[key];
  const text = input.value.trim();
  if (text === typed[key]) {
    if (snapping[key]) return snapping[key];
    // An accepted (or empty) end stays; a refused one is asked again, so that its message shows again.
    if (ends[key] !== null || text === '') return Promise.resolve(ends[key] !== null);
  }
  typed[key] = text;
  ends[key] = null;
  input.removeAttribute('aria-invalid');
  snapping[key] = (async () => {
    if (text !== '') {
      try {
        const s = await callDiagnosis('snap_point', net.text, { text, places: net.places, end: key === 'a' ? T.mapFrom : T.mapTo });
        if (typed[key] === text) ends[key] = s;
      } catch (e) {
        input.setAttribute('aria-invalid', 'true');
        showError(e.message);
      }
    }
    showEnds();
    if (typed[key] === text) snapping[key] = null;
    return ends[key] !== null;
  })();
  return snapping[key];
}

const sameNetwork = (r) => (r.network || BUNDLED) === net.id;

/** A map route's line in SVG coordinates from its vertices (null if an edge is not in the network shown). */
function lineOf(vertices) {
  let line = [];
  for (let j = 1; j < vertices.length; j++) {
    const seg = byEnds.get(`${vertices[j - 1]}-${vertices[j]}`);
    if (!seg) return null;
    line = line.concat(j === 1 ? seg : seg.slice(1));
  }
  return line;
}

/** The map routes of the comparison on the map, in the ranking's colours; the trade-offs dashed under them. */
function drawRoutes() {
  if (!dom) return;
  const g = clear(dom.routes);
  const width = (i) => 7 - Math.min(i, 4);
  state.routes.forEach((r, i) => {
    if (r.kind !== 'map' || !r.vertices || r.vertices.length < 2 || !sameNetwork(r)) return;
    const line = lineOf(r.vertices);
    if (!line) return;
    g.append(svg('path', { d: pathOf(line), fill: 'none', stroke: COLORS[i % COLORS.length], 'stroke-width': width(g.childElementCount), 'stroke-linecap': 'round', 'stroke-linejoin': 'round', 'vector-effect': 'non-scaling-stroke', opacity: 0.85, dataset: { route: r.name } }));
  });
  const p = clear(dom.pareto);
  pareto.forEach((t, i) => {
    const line = lineOf(t.route.vertices);
    if (line) p.append(svg('path', { d: pathOf(line), class: 'map-tradeoff', 'vector-effect': 'non-scaling-stroke', dataset: { pareto: String(i + 1) } }));
  });
  renderPareto();
}

/** The trade-offs' list: each with its time, distance and energy, and a button to add it (or the route it already is). */
function renderPareto() {
  const box = clear(dom.paretoList);
  box.hidden = !pareto.length;
  if (!pareto.length) return;
  box.append(el('p', { class: 'muted', text: T.mapParetoTitle(pareto.length, state.objective) }));
  box.append(el('ol', { class: 'map-pareto-list' }, pareto.map((t, i) => {
    const key = t.route.vertices.join(',');
    const inComparison = state.routes.find((r) => r.kind === 'map' && sameNetwork(r) && r.vertices && r.vertices.join(',') === key);
    return el('li', { dataset: { pareto: String(i + 1) } },
      el('span', { text: T.mapParetoRow(t.route) + ' ' }),
      inComparison
        ? el('span', { class: 'muted', text: T.mapParetoIn(inComparison.name) })
        : el('button', { type: 'button', class: 'small', 'aria-label': T.mapParetoAddLabel(i), 'data-testid': 'map-pareto-add', onclick: () => addPlanned([t.route], t.names) }, T.mapParetoAdd));
  })));
}

function marker(key) {
  // Hidden through the CSSOM: a style attribute is refused by the page's CSP.
  const m = svg('g', { class: 'map-marker', dataset: { marker: key } },
    svg('circle', { r: 9, 'vector-effect': 'non-scaling-stroke' }),
    svg('text', { y: 4, 'text-anchor': 'middle' }, key.toUpperCase()));
  m.style.display = 'none';
  return m;
}

function wirePointers() {
  const s = dom.svg;
  const down = new Map(); // pointerId → {x, y} client
  let drag = null; // {marker, moved, x0, y0}
  s.addEventListener('pointerdown', (e) => {
    s.setPointerCapture(e.pointerId);
    down.set(e.pointerId, { x: e.clientX, y: e.clientY });
    const m = e.target.closest && e.target.closest('.map-marker');
    if (down.size === 1) drag = { marker: m ? m.dataset.marker : null, moved: false, x0: e.clientX, y0: e.clientY };
    else drag = { marker: null, moved: true };
    e.preventDefault();
  });
  s.addEventListener('pointermove', (e) => {
    const prev = down.get(e.pointerId);
    if (!prev || !drag) return;
    const cur = { x: e.clientX, y: e.clientY };
    if (Math.hypot(cur.x - drag.x0, cur.y - drag.y0) > 4) drag.moved = true;
    if (down.size === 2) {
      const [other] = [...down].filter(([id]) => id !== e.pointerId).map(([, p]) => p);
      const d0 = Math.hypot(prev.x - other.x, prev.y - other.y), d1 = Math.hypot(cur.x - other.x, cur.y - other.y);
      if (d0 > 0 && d1 > 0) zoomAt((cur.x + other.x) / 2, (cur.y + other.y) / 2, d1 / d0);
    } else if (drag.marker) {
      if (drag.moved) { const [x, y] = toSvg(cur.x, cur.y); dom.markers[drag.marker].setAttribute('transform', `translate(${x},${y})`); }
    } else if (drag.moved) {
      const [x0, y0] = toSvg(prev.x, prev.y), [x1, y1] = toSvg(cur.x, cur.y);
      setView({ ...view, x: view.x - (x1 - x0), y: view.y - (y1 - y0) });
    }
    down.set(e.pointerId, cur);
  });
  const up = (e) => {
    if (!down.has(e.pointerId)) return;
    down.delete(e.pointerId);
    if (!drag || down.size) return;
    const [x, y] = toSvg(e.clientX, e.clientY);
    if (drag.marker && drag.moved) setEndAt(drag.marker, nearest(x, y));
    else if (!drag.moved && e.type === 'pointerup') {
      const v = nearest(x, y);
      if (ends.a === null || ends.b !== null) { setEndAt('a', v); ends.b = null; typed.b = ''; dom.inputs.b.value = ''; } else setEndAt('b', v);
    }
    drag = null;
    showEnds();
  };
  s.addEventListener('pointerup', up);
  s.addEventListener('pointercancel', up);
  s.addEventListener('wheel', (e) => { e.preventDefault(); zoomAt(e.clientX, e.clientY, Math.pow(1.2, -e.deltaY / 100)); }, { passive: false });
}

/** What a found route is called at its ends: the place typed, else the vertex. */
const endName = (e) => (e.place ? e.place : String(e.vertex));

/** Adds found routes (route_plan's) to the comparison, named by `names` (plan kind → name). */
async function addPlanned(routes, names) {
  const built = [];
  for (const r of routes) {
    const search = { estimate_kj: r.estimate_kj, energy_kj: r.energy_kj, delta_pct: r.delta_pct, vehicle: derived.spec.id || '' };
    built.push(await buildRoute({ kind: 'map', name: names(r), nodes: quantiseNodes(r.nodes), vertices: r.vertices, plan: r.kinds, network: net.id, search }));
  }
  addRoutes(built);
  return built.length;
}

async function findRoutes() {
  clearError();
  const ok = [await resolveTyped('a'), await resolveTyped('b')];
  if (!ok[0] || !ok[1]) {
    // A refused text has said why; an empty end has not.
    if ((!ok[0] && typed.a === '') || (!ok[1] && typed.b === '')) showError(T.mapPickBoth);
    return;
  }
  dom.find.disabled = true;
  dom.status.textContent = T.mapFinding;
  try {
    const out = await callDiagnosis('route_plan', net.text, { vehicle: derived.spec, form: state.model, from: ends.a.vertex, to: ends.b.vertex, weight: state.weight, objective: state.objective, pareto: dom.paretoBox.checked });
    const [a, b] = [endName(ends.a), endName(ends.b)];
    const names = (r) => T.mapRouteName(r.kind, out.weight, state.objective, a, b, r.index);
    // A path found twice (e.g. the fastest is also the least) is added once, with both kinds.
    const byPath = new Map();
    const main = out.routes.filter((r) => r.kind !== 'pareto');
    for (const r of main) {
      const key = r.edges.join(',');
      if (byPath.has(key)) byPath.get(key).kinds.push(r.kind);
      else byPath.set(key, { ...r, kinds: [r.kind] });
    }
    const n = await addPlanned([...byPath.values()], names);
    pareto = out.routes.filter((r) => r.kind === 'pareto').map((r, i) => ({ route: { ...r, kinds: ['pareto'], index: i + 1 }, names }));
    dom.status.textContent = T.mapFound(n, main.length - n, pareto.length);
    drawRoutes();
  } catch (e) {
    dom.status.textContent = '';
    showError(e.message);
  } finally {
    dom.find.disabled = false;
  }
}

async function openUpload(files) {
  clearError();
  if (!files || !files.length) return;
  dom.netStatus.textContent = T.mapUploading;
  try {
    const { name, text } = await readCompass(files);
    await useNetwork({ id: 'upload:' + name, text, places: [], uploaded: true });
    build(panelBox);
    dom.netStatus.textContent = T.mapUploaded(name, net.outline.vertices.length, net.outline.directed_edges);
  } catch (e) {
    dom.netStatus.textContent = '';
    showError(T.mapUploadFailed(e.message));
  }
}

/** The network line: which network is shown, and the Compass upload. */
function networkControls() {
  const fileInput = (attrs, label) => {
    const input = el('input', { type: 'file', multiple: true, ...attrs });
    input.addEventListener('change', () => { openUpload(input.files); input.value = ''; });
    return el('label', { class: 'map-upload' }, label + ' ', input);
  };
  const folder = fileInput({ 'data-testid': 'map-upload-folder', webkitdirectory: true }, T.mapUploadFolder);
  const files = fileInput({ 'data-testid': 'map-upload', accept: '.csv,.txt,.gz' }, T.mapUploadFiles);
  const back = el('button', { type: 'button', 'data-testid': 'map-bundled', hidden: !net.uploaded, onclick: async () => { clearError(); await loadBundled(); build(panelBox); } }, T.mapBackToBundled);
  const netStatus = el('span', { class: 'muted', role: 'status', 'data-testid': 'map-network-status' });
  const row = el('div', { class: 'row map-controls map-network' },
    el('span', { 'data-testid': 'map-network', text: T.mapNetwork(net.outline.name, net.uploaded) }), folder, files, back, netStatus);
  return { row, netStatus, help: el('p', { class: 'muted small-text', text: T.mapUploadHelp }) };
}

function build(panel) {
  const s = svg('svg', { class: 'map-svg', role: 'img', 'aria-label': T.mapLabel(net.outline.name), 'data-testid': 'network-map', preserveAspectRatio: 'xMidYMid meet' });
  s.append(svg('g', { class: 'map-roads' }, net.outline.edges.map((e) => svg('path', { d: pathOf(e.line.map((p) => project(p[0], p[1]))), 'vector-effect': 'non-scaling-stroke' }))));
  const paretoG = svg('g', { class: 'map-pareto', 'data-testid': 'map-pareto-lines' });
  const routes = svg('g', { class: 'map-routes', 'data-testid': 'network-routes' });
  const markers = { a: marker('a'), b: marker('b') };
  s.append(paretoG, routes, markers.a, markers.b);
  const listId = `map-places-${net.places.length}`;
  const input = (key, label, testid) => {
    const i = el('input', { type: 'text', id: `map-${key}`, 'data-testid': testid, 'aria-label': label, placeholder: T.mapPointHint, list: listId, autocomplete: 'off', spellcheck: 'false' });
    i.addEventListener('change', () => { clearError(); resolveTyped(key); });
    i.addEventListener('keydown', (e) => { if (e.key === 'Enter') { e.preventDefault(); findRoutes(); } });
    return i;
  };
  const inputs = { a: input('a', T.mapFrom, 'route-origin'), b: input('b', T.mapTo, 'route-destination') };
  const places = el('datalist', { id: listId }, net.places.map((p) => el('option', { value: p.name, text: p.at })));
  const find = el('button', { type: 'button', 'data-testid': 'map-find', onclick: findRoutes }, T.mapFind);
  const paretoBox = el('input', { type: 'checkbox', 'data-testid': 'map-pareto' });
  const status = el('span', { class: 'muted', role: 'status', 'data-testid': 'map-status' });
  const chosen = el('span', { class: 'muted', 'data-testid': 'map-chosen' });
  const paretoList = el('div', { class: 'map-pareto-box', 'data-testid': 'map-pareto-list', hidden: true });
  const netc = networkControls();
  clear(panel).append(
    el('div', { class: 'map-frame' }, s, el('div', { class: 'map-attribution', 'data-testid': 'map-attribution', text: T.mapAttribution })),
    el('p', { class: 'muted small-text', text: T.mapHelp }),
    el('div', { class: 'row map-controls' },
      el('label', {}, T.mapFrom + ' ', inputs.a), el('label', {}, T.mapTo + ' ', inputs.b), places,
      el('label', { class: 'check map-pareto-toggle' }, paretoBox, T.mapParetoToggle), find),
    el('p', { class: 'map-chosen-line' }, chosen), el('p', { class: 'map-chosen-line' }, status),
    paretoList, netc.row, netc.help);
  dom = { svg: s, routes, pareto: paretoG, paretoList, markers, inputs, find, status, chosen, paretoBox, netStatus: netc.netStatus };
  const pad = full.w * 0.03;
  setView({ x: -pad, y: -pad, w: full.w + 2 * pad, h: full.h + 2 * pad });
  wirePointers();
  showEnds();
  drawRoutes();
}

async function open(panel, button) {
  panel.hidden = false;
  button.setAttribute('aria-expanded', 'true');
  button.textContent = T.mapClose;
  if (dom) return;
  panel.textContent = T.mapLoading;
  try {
    await loadBundled();
    build(panel);
  } catch (e) {
    panel.textContent = T.mapFailed(e.message);
  }
}

/** The Map box's button and the redrawing of the map routes when the routes change. */
export function wireMap() {
  const panel = $('#map-panel'), button = $('#map-open');
  panelBox = panel;
  button.addEventListener('click', () => {
    if (panel.hidden) open(panel, button);
    else { panel.hidden = true; button.setAttribute('aria-expanded', 'false'); button.textContent = T.mapOpen; }
  });
  document.addEventListener('routes-rendered', drawRoutes);
}

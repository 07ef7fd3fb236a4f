// The routes panel's map: the Denver road network (routes/networks/denver.json)
// drawn as SVG, with wheel/pinch zoom and drag pan; a click sets the origin,
// then the destination, and the on-demand module's `route_plan` finds the
// fastest, least and weighted routes between them, which join the comparison
// as ordinary routes (kind 'map'). The module reads the network and computes
// every route; this file draws it and picks the vertex nearest a click.

import { el, svg, clear, $, COLORS } from './dom.js';
import { T } from './text.js';
import { state, derived } from './state.js';
import { callDiagnosis } from './engine.js';
import { showError, clearError } from './messages.js';
import { quantiseNodes } from './share.js';
import { addRoutes, buildRoute } from './routes-panel.js';

const NETWORK_URL = 'routes/networks/denver.json';
/** The places of the keyboard choice: vertices spread over the network (it names no streets). */
const PLACES = [0, 10, 69, 120, 215, 250, 264, 300, 318, 376, 400, 456, 481];
/** SVG units per degree of latitude. */
const SCALE = 10000;

let networkText = null;
let outline = null; // {vertices, edges, attribution}, from network_outline
let pts = []; // the vertices in SVG coordinates
let byEnds = new Map(); // "a-b" → polyline in SVG coordinates, both directions
let view = null; // the viewBox {x, y, w, h}
let full = null; // the whole network's box
let ends = { a: null, b: null }; // the chosen vertices
let dom = null;

function project(lon, lat) {
  return [(lon - full.lon0) * full.k * SCALE, (full.lat1 - lat) * SCALE];
}

async function load() {
  if (outline) return;
  const res = await fetch(NETWORK_URL);
  if (!res.ok) throw new Error(`HTTP ${res.status}`);
  networkText = await res.text();
  outline = await callDiagnosis('network_outline', networkText);
  const lons = outline.vertices.map((v) => v[0]), lats = outline.vertices.map((v) => v[1]);
  const [lon0, lon1, lat0, lat1] = [Math.min(...lons), Math.max(...lons), Math.min(...lats), Math.max(...lats)];
  const k = Math.cos(((lat0 + lat1) / 2) * Math.PI / 180);
  full = { lon0, lat1, k, w: (lon1 - lon0) * k * SCALE, h: (lat1 - lat0) * SCALE };
  pts = outline.vertices.map((v) => project(v[0], v[1]));
  for (const e of outline.edges) {
    const line = e.line.map((p) => project(p[0], p[1]));
    byEnds.set(`${e.a}-${e.b}`, line);
    if (!byEnds.has(`${e.b}-${e.a}`)) byEnds.set(`${e.b}-${e.a}`, [...line].reverse());
  }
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

function placeOption(v) {
  return el('option', { value: String(v), text: T.mapPlace(v, outline.vertices[v][0], outline.vertices[v][1]) });
}

/** Shows the chosen vertices: the markers and the two selects. */
function showEnds() {
  for (const key of ['a', 'b']) {
    const m = dom.markers[key], v = ends[key];
    m.style.display = v === null ? 'none' : '';
    if (v !== null) m.setAttribute('transform', `translate(${pts[v][0]},${pts[v][1]})`);
    const sel = dom.selects[key];
    if (v !== null && ![...sel.options].some((o) => o.value === String(v))) sel.append(placeOption(v));
    sel.value = v === null ? '' : String(v);
  }
  dom.chosen.textContent = T.mapChosen(ends.a, ends.b);
}

/** The map routes of the comparison on the map, in the ranking's colours. */
function drawRoutes() {
  if (!dom) return;
  const g = clear(dom.routes);
  const width = (i) => 7 - Math.min(i, 4);
  state.routes.forEach((r, i) => {
    if (r.kind !== 'map' || !r.vertices || r.vertices.length < 2) return;
    let line = [];
    for (let j = 1; j < r.vertices.length; j++) {
      const seg = byEnds.get(`${r.vertices[j - 1]}-${r.vertices[j]}`);
      if (!seg) return;
      line = line.concat(j === 1 ? seg : seg.slice(1));
    }
    g.append(svg('path', { d: pathOf(line), fill: 'none', stroke: COLORS[i % COLORS.length], 'stroke-width': width(g.childElementCount), 'stroke-linecap': 'round', 'stroke-linejoin': 'round', 'vector-effect': 'non-scaling-stroke', opacity: 0.85, dataset: { route: r.name } }));
  });
}

function marker(key) {
  return svg('g', { class: 'map-marker', dataset: { marker: key }, style: 'display:none' },
    svg('circle', { r: 9, 'vector-effect': 'non-scaling-stroke' }),
    svg('text', { y: 4, 'text-anchor': 'middle' }, key.toUpperCase()));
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
    if (drag.marker && drag.moved) ends[drag.marker] = nearest(x, y);
    else if (!drag.moved && e.type === 'pointerup') {
      const v = nearest(x, y);
      if (ends.a === null || ends.b !== null) { ends.a = v; ends.b = null; } else ends.b = v;
    }
    drag = null;
    showEnds();
  };
  s.addEventListener('pointerup', up);
  s.addEventListener('pointercancel', up);
  s.addEventListener('wheel', (e) => { e.preventDefault(); zoomAt(e.clientX, e.clientY, Math.pow(1.2, -e.deltaY / 100)); }, { passive: false });
}

async function findRoutes() {
  clearError();
  if (ends.a === null || ends.b === null) { showError(T.mapPickBoth); return; }
  dom.find.disabled = true;
  dom.status.textContent = T.mapFinding;
  try {
    const out = await callDiagnosis('route_plan', networkText, { vehicle: derived.spec, form: state.model, from: ends.a, to: ends.b, weight: state.weight, objective: state.objective, pareto: false });
    const seen = new Set();
    const built = [];
    let same = 0;
    for (const r of out.routes) {
      const key = r.edges.join(',');
      if (seen.has(key)) { same++; continue; }
      seen.add(key);
      const name = T.mapRouteName(r.kind, out.weight, state.objective, ends.a, ends.b);
      const search = { estimate_kj: r.estimate_kj, energy_kj: r.energy_kj, delta_pct: r.delta_pct, vehicle: derived.spec.id || '' };
      built.push(await buildRoute({ kind: 'map', name, nodes: quantiseNodes(r.nodes), vertices: r.vertices, search }));
    }
    addRoutes(built);
    dom.status.textContent = T.mapFound(built.length, same);
  } catch (e) {
    dom.status.textContent = '';
    showError(e.message);
  } finally {
    dom.find.disabled = false;
  }
}

function build(panel) {
  const s = svg('svg', { class: 'map-svg', role: 'img', 'aria-label': T.mapLabel, 'data-testid': 'map-svg', preserveAspectRatio: 'xMidYMid meet' });
  s.append(svg('g', { class: 'map-roads' }, outline.edges.map((e) => svg('path', { d: pathOf(e.line.map((p) => project(p[0], p[1]))), 'vector-effect': 'non-scaling-stroke' }))));
  const routes = svg('g', { class: 'map-routes' });
  const markers = { a: marker('a'), b: marker('b') };
  s.append(routes, markers.a, markers.b);
  const select = (key, label) => {
    const sel = el('select', { id: `map-${key}`, 'data-testid': `map-${key}`, 'aria-label': label }, el('option', { value: '', text: '—' }), PLACES.filter((v) => v < pts.length).map(placeOption));
    sel.addEventListener('change', () => { ends[key] = sel.value === '' ? null : Number(sel.value); showEnds(); });
    return sel;
  };
  const selects = { a: select('a', T.mapFrom), b: select('b', T.mapTo) };
  const find = el('button', { type: 'button', 'data-testid': 'map-find', onclick: findRoutes }, T.mapFind);
  const status = el('span', { class: 'muted', role: 'status', 'data-testid': 'map-status' });
  const chosen = el('span', { class: 'muted', 'data-testid': 'map-chosen' });
  clear(panel).append(
    el('div', { class: 'map-frame' }, s, el('div', { class: 'map-attribution', 'data-testid': 'map-attribution', text: T.mapAttribution })),
    el('p', { class: 'muted small-text', text: T.mapHelp }),
    el('div', { class: 'row map-controls' },
      el('label', {}, T.mapFrom + ' ', selects.a), el('label', {}, T.mapTo + ' ', selects.b), find, chosen, status));
  dom = { svg: s, routes, markers, selects, find, status, chosen };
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
    await load();
    build(panel);
  } catch (e) {
    panel.textContent = T.mapFailed(e.message);
  }
}

/** The Map box's button and the redrawing of the map routes when the routes change. */
export function wireMap() {
  const panel = $('#map-panel'), button = $('#map-open');
  button.addEventListener('click', () => {
    if (panel.hidden) open(panel, button);
    else { panel.hidden = true; button.setAttribute('aria-expanded', 'false'); button.textContent = T.mapOpen; }
  });
  document.addEventListener('routes-rendered', drawRoutes);
}

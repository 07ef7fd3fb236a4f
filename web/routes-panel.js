// The routes panel: the routes in the comparison (drawn, uploaded, bundled),
// the editor that draws them, uploads and the bundled routes. The model reads
// every file and turns every profile into nodes; this file only lists them.

import { el, svg, clear, $, download, COLORS } from './dom.js';
import { T, UNITS } from './text.js';
import { state, derived, MAX_UPLOAD } from './state.js';
import { call, callDiagnosis } from './engine.js';
import { showError, clearError } from './messages.js';
import { quantiseNodes } from './share.js';
import { Editor } from './editor.js';

// Fetched while the module compiles (neither needs the other).
const routeIndex = fetch('routes/index.json').then((r) => r.json());
routeIndex.catch(() => {});
let bundledIndex = [];
const bundledText = new Map();
let uidCounter = 0;
let changed = () => {}; // the page's reaction to a changed list of routes (set by wireRoutes)

/** `name` made unique among the routes (but the one with `exceptUid`). */
export function uniqueName(name, exceptUid) {
  const base = (name || T.routeDefault).trim().slice(0, 200) || T.routeDefault;
  const taken = new Set(state.routes.filter((r) => r.uid !== exceptUid).map((r) => r.name));
  if (!taken.has(base)) return base;
  for (let k = 2; ; k++) if (!taken.has(T.numbered(base, k))) return T.numbered(base, k);
}

async function bundledRoute(file) {
  if (!bundledText.has(file)) {
    const res = await fetch('routes/' + encodeURIComponent(file));
    if (!res.ok) throw new Error(T.bundledFailed(file, res.status));
    bundledText.set(file, await res.text());
  }
  return call('parse_route', file, bundledText.get(file));
}

/** Builds a full route (with nodes) from its stored description; throws with a readable message. */
export async function buildRoute(r) {
  if (r.kind === 'drawn') {
    const out = call('route_from_profile', { ...r.profile, name: r.name });
    return { kind: 'drawn', name: r.name, profile: { ...r.profile, name: r.name }, nodes: out.nodes, distance_m: out.distance_m, time_s: out.time_s };
  }
  if (r.kind === 'bundled') {
    const out = await bundledRoute(r.file);
    return { kind: 'bundled', name: r.name, file: r.file, nodes: out.nodes, distance_m: out.distance_m, time_s: out.time_s, notes: out.notes };
  }
  const out = call('parse_route', 'route.json', call('route_to_json', { name: r.name, nodes: r.nodes }));
  if (r.kind === 'map') return { kind: 'map', name: r.name, nodes: r.nodes, distance_m: out.distance_m, time_s: out.time_s, vertices: r.vertices, plan: r.plan, network: r.network, search: r.search };
  return { kind: 'uploaded', name: r.name, nodes: r.nodes, distance_m: out.distance_m, time_s: out.time_s, outline: r.outline, notes: r.notes };
}

/** Adds built routes to the comparison and tells the page (the map's Find routes). */
export function addRoutes(routes) {
  for (const r of routes) addRoute(r);
  renderRoutes();
  changed();
}

/** Adds a built route to the comparison, under a unique name. */
export function addRoute(r) {
  r.uid = ++uidCounter;
  r.name = uniqueName(r.name);
  if (r.profile) r.profile.name = r.name;
  state.routes.push(r);
}

/**
 * A route CSV or route JSON; failing that, the file again as bytes to the on-demand module, which
 * also reads a logged drive (a trip log of time, speed and elevation, any other columns, `;` or
 * Latin-1 as loggers write them) and says which message is about the file when neither reads it.
 */
async function routeOrLog(f, text) {
  try {
    return call('parse_route', f.name, text);
  } catch {
    return callDiagnosis('parse_route_bytes', f.name, new Uint8Array(await f.arrayBuffer()));
  }
}

async function uploadFiles(files) {
  clearError();
  const errors = [];
  let added = 0;
  for (const f of files) {
    try {
      if (f.size > MAX_UPLOAD) throw new Error(T.tooLarge(f));
      const text = await f.text();
      const out = call('route_format', f.name, text) === 'gpx' ? await callDiagnosis('parse_gpx', f.name, text) : await routeOrLog(f, text);
      const nodes = quantiseNodes(out.nodes);
      const name = out.name && out.name.trim() ? out.name : f.name.replace(/\.[^.]+$/, '');
      const built = await buildRoute({ kind: 'uploaded', name, nodes });
      addRoute({ ...built, outline: out.outline, notes: out.notes });
      added++;
    } catch (e) {
      errors.push(e.message.includes(f.name) ? e.message : T.inFile(f.name, e.message));
    }
  }
  if (errors.length) showError(errors.join(' '));
  if (added) { renderRoutes(); changed(); }
}

export function renderRoutes() {
  const list = clear($('#route-list'));
  const u = UNITS[state.units];
  if (!state.routes.length) list.append(el('li', { class: 'muted empty', text: T.noRoutes }));
  state.routes.forEach((r, i) => {
    const nameInput = el('input', { type: 'text', value: r.name, maxlength: 200, class: 'route-name', 'aria-label': T.routeNameLabel(i) });
    nameInput.addEventListener('change', () => {
      clearError();
      const name = uniqueName(nameInput.value, r.uid);
      r.name = name;
      if (r.profile) r.profile.name = name;
      renderRoutes();
      changed();
    });
    const kind = T.routeKind[r.kind];
    const actions = el('div', { class: 'route-actions' });
    if (r.kind === 'drawn') actions.append(el('button', { type: 'button', class: 'small', onclick: () => editor.open(r.profile, r.uid) }, T.edit));
    actions.append(
      el('button', { type: 'button', class: 'small', 'aria-label': T.duplicateLabel(r.name), onclick: () => duplicate(r) }, T.duplicate),
      el('button', { type: 'button', class: 'small', 'aria-label': T.downloadLabel(r.name, 'CSV'), onclick: () => saveRoute(r, 'csv') }, T.csv),
      el('button', { type: 'button', class: 'small', 'aria-label': T.downloadLabel(r.name, 'JSON'), onclick: () => saveRoute(r, 'json') }, T.json),
      el('button', { type: 'button', class: 'small danger', 'aria-label': T.removeLabel(r.name), onclick: () => { state.routes = state.routes.filter((x) => x !== r); renderRoutes(); changed(); } }, T.remove));
    const li = el('li', { class: 'route-card', dataset: { route: r.name } },
      el('span', { class: 'swatch-dot', 'aria-hidden': 'true', dataset: { c: String(i % COLORS.length) } }),
      el('div', { class: 'route-main' },
        nameInput,
        el('div', { class: 'muted', text: T.routeFacts(kind, r, u) }),
        // How the file was read, folded away: it matters when a figure looks wrong.
        r.notes && r.notes.length ? el('details', { class: 'route-notes muted small-text' }, el('summary', { text: T.howRead }), el('div', { text: r.notes.join('; ') })) : null),
      r.outline && r.outline.length > 1 ? outlineSvg(r.outline, r.name) : null,
      actions);
    list.append(li);
  });
  document.dispatchEvent(new CustomEvent('routes-rendered'));
}

function outlineSvg(pts, name) {
  const lat = pts.map((p) => p[0]), lon = pts.map((p) => p[1]);
  const k = Math.cos(((Math.min(...lat) + Math.max(...lat)) / 2) * Math.PI / 180);
  const xs = lon.map((v) => v * k), ys = lat;
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const s = 56 / Math.max(x1 - x0, y1 - y0, 1e-9);
  let d = '';
  const step = Math.max(1, Math.floor(pts.length / 400));
  for (let i = 0; i < pts.length; i += step) d += (d ? 'L' : 'M') + (4 + (xs[i] - x0) * s).toFixed(1) + ',' + (4 + (y1 - ys[i]) * s).toFixed(1);
  return svg('svg', { viewBox: '0 0 64 64', class: 'outline', role: 'img', 'aria-label': T.outlineLabel(name) }, svg('path', { d, fill: 'none', stroke: '#1b6ac9', 'stroke-width': 1.5 }));
}

function duplicate(r) {
  clearError();
  if (r.kind === 'drawn') {
    editor.open({ ...structuredClone(r.profile), name: uniqueName(T.copyOf(r.name)) }, null);
    return;
  }
  const copy = structuredClone(r);
  copy.name = T.copyOf(r.name);
  addRoute(copy);
  renderRoutes();
  changed();
}

function saveRoute(r, fmt) {
  try {
    const route = { name: r.name, nodes: r.nodes };
    const base = r.name.replace(/[^A-Za-z0-9._-]+/g, '_').slice(0, 60) || 'route';
    if (fmt === 'csv') download(base + '.csv', call('route_to_csv', route), 'text/csv');
    else download(base + '.json', call('route_to_json', route));
  } catch (e) { showError(e.message); }
}

// ---------------------------------------------------------------- the editor

export const editor = new Editor($('#editor-panel'), {
  units: () => state.units,
  preview(profile) {
    const route = call('route_from_profile', profile);
    let series = null;
    try {
      const res = call('evaluate', { vehicle: call('spec_in_form', derived.spec, state.model), routes: [{ name: route.name, nodes: route.nodes }], weight: 0.5, objective: 'energy', max_series_points: 400 });
      series = res.results[0].series;
    } catch { /* the elevation plot needs a valid vehicle; the route itself is fine */ }
    return { route, series };
  },
  apply(profile, uid) {
    clearError();
    try {
      if (uid) {
        const r = state.routes.find((x) => x.uid === uid);
        if (!r) throw new Error(T.routeGone);
        const name = uniqueName(profile.name, uid);
        const out = call('route_from_profile', { ...profile, name });
        Object.assign(r, { name, profile: { ...profile, name }, nodes: out.nodes, distance_m: out.distance_m, time_s: out.time_s });
      } else {
        const name = uniqueName(profile.name);
        const out = call('route_from_profile', { ...profile, name });
        addRoute({ kind: 'drawn', name, profile: { ...profile, name }, nodes: out.nodes, distance_m: out.distance_m, time_s: out.time_s });
      }
    } catch (e) { showError(e.message); return false; }
    renderRoutes();
    changed();
    return true;
  },
  close() { $('#draw-open').focus(); },
});

// ---------------------------------------------------------------- wiring

/** Fills the bundled-route choice from routes/index.json. */
export async function fillBundled() {
  try {
    const idx = await routeIndex;
    bundledIndex = idx.routes;
  } catch { showError(T.bundledListFailed); }
  const bsel = $('#bundled-select');
  for (const g of [...new Set(bundledIndex.map((b) => b.group))]) {
    bsel.append(el('optgroup', { label: g }, bundledIndex.filter((b) => b.group === g).map((b) => el('option', { value: b.file, text: b.name }))));
  }
}

/** The panel's controls; `onChange()` runs after every change of the routes. */
export function wireRoutes(onChange) {
  changed = onChange;
  $('#draw-open').addEventListener('click', () => editor.open({ name: uniqueName(T.drawnDefault), stretches: [] }, null));
  $('#route-file').addEventListener('change', async (e) => { const files = [...e.target.files]; e.target.value = ''; await uploadFiles(files); });
  const panel = $('#routes-panel');
  panel.addEventListener('dragover', (e) => { e.preventDefault(); panel.classList.add('dragging'); });
  panel.addEventListener('dragleave', () => panel.classList.remove('dragging'));
  panel.addEventListener('drop', (e) => { e.preventDefault(); panel.classList.remove('dragging'); if (e.dataTransfer?.files?.length) uploadFiles([...e.dataTransfer.files]); });
  $('#bundled-add').addEventListener('click', async () => {
    clearError();
    const item = bundledIndex.find((b) => b.file === $('#bundled-select').value);
    if (!item) return;
    try { addRoute(await buildRoute({ kind: 'bundled', file: item.file, name: item.name })); } catch (e) { showError(e.message); return; }
    renderRoutes(); changed();
  });
}

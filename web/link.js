// The share link and this browser's copy: encoding the comparison (share.js),
// fitting it under 16 KB (the diagnosis in part or not at all, uploaded routes
// simplified by the model), and opening a link or the saved comparison.

import { $ } from './dom.js';
import { T, UNITS } from './text.js';
import { state, derived, STORE_KEY, LINK_LIMIT } from './state.js';
import { call } from './engine.js';
import { showError, showNotice } from './messages.js';
import { encode, decode, withinCap } from './share.js';
import { specFor } from './vehicle-form.js';
import { buildRoute, addRoute, renderRoutes } from './routes-panel.js';
import { request, renderResults } from './results.js';

// Set by initLink: the diagnosis view, and the page's renderAll() and setView(view, save).
let page = null;

export function initLink(deps) { page = deps; }

/** `diag`: what of the diagnosis goes in: 'full' (with calibration/validation trips), 'trip' or 'none'. */
function stored(diag = 'full') {
  return { routes: state.routes, vehicle: state.vehicle, weight: state.weight, objective: state.objective, soc: state.soc, chargeBalance: state.chargeBalance, units: state.units, model: state.model, price: state.price,
    diagnosis: diag === 'none' ? null : page.diagView.shareable({ extras: diag === 'full' }), view: state.view };
}

let shareSeq = 0;
let persistTimer = null;
export function persistSoon() { clearTimeout(persistTimer); persistTimer = setTimeout(persist, 150); }
/** persist() once the next frame is painted: what a change shows comes first, its link and saved copy a frame later. */
export function persistAfterPaint() { clearTimeout(persistTimer); requestAnimationFrame(() => { clearTimeout(persistTimer); persistTimer = setTimeout(persist, 0); }); }

/** Encodes the state into the share field and localStorage; simplifies long uploads to fit 16 KB. */
export async function persist() {
  const { diagView } = page;
  clearTimeout(persistTimer);
  const seq = ++shareSeq;
  // A diagnosis that would make the link too long goes into it in part (without
  // the calibration / validation trips) or not at all; localStorage keeps all of it.
  const hasDiag = !!diagView.shareable();
  let level = 'full';
  let frag = await encode(stored('full'));
  const fullLen = linkFor(frag).length;
  let url = linkFor(frag);
  const sh = diagView.shareable();
  if (url.length > LINK_LIMIT && sh && (sh.calibrate || sh.validate)) {
    level = 'trip'; frag = await encode(stored(level)); url = linkFor(frag);
  }
  if (url.length > LINK_LIMIT && hasDiag) {
    level = 'none'; frag = await encode(stored(level)); url = linkFor(frag);
  }
  if (seq !== shareSeq) return;
  if (url.length > LINK_LIMIT) {
    const fitted = await fitLink(url.length, level);
    if (seq !== shareSeq) return;
    if (fitted) { frag = fitted; url = linkFor(frag); }
  }
  // What this browser keeps: all of the diagnosis, as long as it stays within the 2 MB a reload reads.
  const keep = ['full', 'trip', 'none'].find((l) => l === 'none' || withinCap(stored(l)));
  const local = keep === level ? frag : await encode(stored(keep));
  if (seq !== shareSeq) return;
  $('#share-url').value = url;
  $('#share-info').textContent = T.linkLength(url.length) + uploadedNetworkNote();
  diagView.setLinkInfo(hasDiag ? T.diagLinkInfo({ level, len: url.length, fullLen, keep, sh: diagView.shareable(), calibrated: !!diagView.shareable({ extras: level === 'full' })?.calibrated }) : '');
  try { localStorage.setItem(STORE_KEY, local); } catch { /* storage full or disabled: the link still works */ }
}

/** Said when sharing map routes of an uploaded network: the link cannot carry the network. */
function uploadedNetworkNote() {
  return state.routes.some((r) => r.kind === 'map' && r.network && r.network !== 'denver') ? T.linkUploadedNetwork : '';
}

function linkFor(frag) { return location.origin + location.pathname + '#' + frag; }

/** Simplifies uploaded routes (every k-th node plus stops) until the link fits; tells the user. */
async function fitLink(len0, level) {
  const ups = state.routes.filter((r) => r.kind === 'uploaded' || r.kind === 'map').sort((a, b) => b.nodes.length - a.nodes.length);
  if (!ups.length) {
    showNotice(T.cannotSimplify(len0));
    return null;
  }
  const original = new Map(ups.map((r) => [r, { nodes: r.nodes, distance_m: r.distance_m, time_s: r.time_s }]));
  for (let k = 2; k <= 4096; k = Math.ceil(k * 1.5)) {
    for (const r of ups) r.nodes = call('simplify_route', { name: r.name, nodes: original.get(r).nodes }, k).nodes;
    const frag = await encode(stored(level));
    if (linkFor(frag).length <= LINK_LIMIT) {
      const u = UNITS[state.units];
      const msgs = [];
      for (const r of ups) {
        const o = original.get(r);
        if (r.nodes.length === o.nodes.length) continue;
        const b = await buildRoute(r);
        r.distance_m = b.distance_m; r.time_s = b.time_s;
        msgs.push(T.simplifiedRoute(r.name, o, r, u));
      }
      showNotice(T.simplified(k, msgs));
      renderRoutes();
      try { derived.result = call('evaluate', request()); derived.ranking = derived.result.ranking; } catch (e) { showError(e.message); }
      renderResults();
      return frag;
    }
  }
  for (const r of ups) Object.assign(r, original.get(r));
  showNotice(T.cannotShare);
  return null;
}

export async function copyLink() {
  await persist();
  const url = $('#share-url').value;
  let ok = false;
  try { await navigator.clipboard.writeText(url); ok = true; } catch { /* not allowed here */ }
  if (!ok) { const i = $('#share-url'); i.focus(); i.select(); try { ok = document.execCommand('copy'); } catch { ok = false; } }
  $('#share-info').textContent = T.copied(ok, url.length) + uploadedNetworkNote();
}

/** Builds a decoded comparison completely (routes with nodes, vehicle spec) without touching the page state. */
export async function build(comp) {
  const vehicle = specFor(comp.vehicle);
  // Fetched in parallel (bundled routes come from the server or the cache).
  const routes = await Promise.all(comp.routes.map(buildRoute));
  const names = new Set();
  for (const r of routes) { if (names.has(r.name)) throw new Error(T.twoRoutesCalled(r.name)); names.add(r.name); }
  return { vehicle, routes };
}

/** Replaces the comparison with a decoded one, only if all of it is valid. */
export async function applyComparison(comp, what, source = 'link') {
  let built, res;
  const saved = { soc: state.soc, weight: state.weight, objective: state.objective, chargeBalance: state.chargeBalance, model: state.model };
  try {
    built = await build(comp);
    Object.assign(state, { soc: comp.soc, weight: comp.weight, objective: comp.objective, chargeBalance: comp.chargeBalance, model: comp.model });
    if (built.routes.length) res = call('evaluate', request(built.routes, built.vehicle));
  } catch (e) {
    Object.assign(state, saved);
    throw new Error(T.notOpened(what, e.message));
  }
  state.routes = [];
  for (const r of built.routes) addRoute(r);
  state.vehicle = comp.vehicle;
  state.units = comp.units;
  state.price = comp.price || null;
  derived.spec = built.vehicle;
  derived.result = res || null;
  derived.ranking = res ? res.ranking : null;
  page.renderAll();
  page.setView(comp.view || 'compare', false);
  await page.diagView.load(comp.diagnosis || null, source, what);
  persist();
}

/** Opens a link's (or the saved) fragment; shows why not and resolves to false if it cannot. */
export async function openFragment(frag, what = T.thisLink, source = 'link') {
  try {
    const comp = await decode(frag);
    await applyComparison(comp, what, source);
    return true;
  } catch (e) {
    showError(e.message.startsWith('This link') || e.message.includes('could not be opened') ? e.message : T.couldNotOpen(what, e.message));
    return false;
  }
}

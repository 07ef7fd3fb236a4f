// ecoroute page: the wiring. JS draws, Rust computes: every number shown
// comes from the model (evaluate / rank / parse_route / route_from_profile /
// diagnose). The parts, by concern:
//   state.js         the store (the comparison, and what the model made of it)
//   engine.js        the model modules' lifecycle and the worker calls
//   vehicle-form.js  the vehicle panel          routes-panel.js  the routes and the editor
//   results.js       ranking, breakdown, plots  link.js          share link and storage
//   event-mode.js    the slides                 text.js          every display text and number format
//   diagnose.js      the diagnosis view         model.js         the wasm boundary
//   map.js           the routes panel's map (route_plan on the Denver network)

import { $ } from './dom.js';
import { T, UNITS } from './text.js';
import { state, derived, DEFAULT, STORE_KEY } from './state.js';
import { start, call, callDiagnosis, cancelDiagnosis, HAS_WORKERS } from './engine.js';
import { showError, clearError } from './messages.js';
import { PREFIX } from './share.js';
import { DiagnosisView } from './diagnose.js';
import { specFor, renderVehicle, fillPresets, wireVehicle } from './vehicle-form.js';
import { renderRoutes, fillBundled, wireRoutes, editor } from './routes-panel.js';
import { wireMap } from './map.js';
import { evaluate, rerank, renderResults, renderAnswer, wireResults, renderPrices } from './results.js';
import { initLink, persist, persistSoon, persistAfterPaint, copyLink, applyComparison, openFragment } from './link.js';
import { enterEvent, exitEvent, inEvent, wireEvent } from './event-mode.js';

// Test hook: with `?selftest` in the address the page offers a way to make
// either model module trap on purpose, so the end-to-end tests can check the
// restart; without it nothing is exposed.
if (new URLSearchParams(location.search).has('selftest')) {
  window.ecorouteSelfTest = {
    panic: () => { try { call('self_test_panic'); } catch (e) { showError(e.message); } },
    panicDiagnosis: async () => { try { await callDiagnosis('self_test_panic'); } catch (e) { showError(e.message); } },
  };
}

const diagView = new DiagnosisView({
  call: (name, ...args) => call(name, ...args),
  callDiagnosis: (name, ...args) => callDiagnosis(name, ...args),
  cancelDiagnosis: () => cancelDiagnosis(),
  canStop: () => HAS_WORKERS,
  // The spec the diagnosis runs, in the page's form (a new form re-runs it, as a new vehicle does).
  spec: () => (derived.spec ? call('spec_in_form', derived.spec, state.model) : null),
  vehicleName: () => (derived.spec ? derived.spec.name : ''),
  showError, clearError,
  persist: () => persistSoon(),
  units: () => UNITS[state.units],
  shown: () => state.view === 'diagnose',
});

/**
 * After any change of the routes, the vehicle or its options: evaluate and
 * show the ranking; the charts, the link and the saved copy follow once the
 * frame that shows it is painted.
 */
function recompute() {
  diagView.vehicleChanged();
  evaluate();
  renderResults({ later: true });
  persistAfterPaint();
}

function setView(view, save = true) {
  state.view = view === 'diagnose' ? 'diagnose' : 'compare';
  $('#main').dataset.view = state.view;
  $('#main').setAttribute('aria-labelledby', `tab-${state.view}`);
  for (const b of document.querySelectorAll('.tabs [data-view]')) {
    const on = b.dataset.view === state.view;
    b.setAttribute('aria-selected', String(on));
    b.tabIndex = on ? 0 : -1;
  }
  renderAnswer();
  diagView.renderHeadline();
  if (save) persist();
}

function renderAll() {
  $('#units').value = state.units;
  $('#weight').value = String(state.weight);
  $('#objective').value = state.objective;
  renderVehicle();
  renderPrices();
  renderRoutes();
  renderResults();
}

initLink({ diagView, renderAll, setView });

function wire() {
  $('#units').addEventListener('change', (e) => { state.units = e.target.value; renderVehicle(); renderPrices(); renderRoutes(); renderResults(); diagView.render(); if (editor.profile) editor.render(); persist(); });
  wireResults(() => persistSoon());
  // The charts are drawn at the width they get (their text at its CSS size): drawn again when it changes.
  let lastWidth = window.innerWidth, resizing = 0;
  window.addEventListener('resize', () => {
    if (window.innerWidth === lastWidth) return;
    lastWidth = window.innerWidth;
    clearTimeout(resizing);
    resizing = setTimeout(() => { if (derived.result && !inEvent()) renderResults(); }, 150);
  });
  const slider = $('#weight');
  slider.addEventListener('input', () => { state.weight = Number(slider.value); if (rerank()) persistSoon(); });
  $('#objective').addEventListener('change', (e) => { state.objective = e.target.value; if (rerank()) persistSoon(); });
  wireRoutes(recompute);
  wireMap();
  wireVehicle(recompute);
  $('#share-link').addEventListener('click', copyLink);
  const tabs = [...document.querySelectorAll('.tabs [data-view]')];
  for (const b of tabs) b.addEventListener('click', () => { clearError(); setView(b.dataset.view); });
  // The tab list's keys (WAI-ARIA tabs pattern, automatic activation): arrows, Home and End.
  $('.tabs').addEventListener('keydown', (e) => {
    const at = tabs.indexOf(document.activeElement);
    if (at < 0) return;
    const to = { ArrowRight: at + 1, ArrowLeft: at - 1, Home: 0, End: tabs.length - 1 }[e.key];
    if (to === undefined) return;
    e.preventDefault();
    const b = tabs[(to + tabs.length) % tabs.length];
    b.focus();
    clearError();
    setView(b.dataset.view);
  });
  wireEvent();
  window.addEventListener('hashchange', () => route());
}

/** Follows the address' fragment: event mode, a view, or a link to open. */
async function route() {
  const h = decodeURIComponent(location.hash.slice(1));
  if (h === 'event' || h.startsWith('event.')) { await enterEvent(h.startsWith('event.') ? h.slice(6) : null); return; }
  if (inEvent()) exitEvent();
  if (h === 'diagnose' || h === 'compare') {
    setView(h);
    history.replaceState(null, '', location.pathname + location.search);
    return;
  }
  if (/^v\d+\./.test(h) || h.startsWith('v')) {
    clearError();
    await openFragment(h);
    history.replaceState(null, '', location.pathname + location.search);
  }
}

async function main() {
  await start();
  fillPresets(call('presets'));
  await fillBundled();
  wire();
  // Start from the default, then what this browser saved, then the link.
  derived.spec = specFor(DEFAULT.vehicle);
  Object.assign(state, structuredClone({ ...DEFAULT, routes: [] }));
  const saved = (() => { try { return localStorage.getItem(STORE_KEY); } catch { return null; } })();
  let ok = false;
  if (saved && saved.startsWith(PREFIX)) ok = await openFragment(saved, T.savedComparison, 'storage');
  if (!ok) {
    try { await applyComparison(structuredClone(DEFAULT), T.defaultComparison); } catch (e) { showError(e.message); renderAll(); }
  }
  await route();
  document.body.dataset.ready = '1';
  if ('serviceWorker' in navigator && location.protocol.startsWith('http')) navigator.serviceWorker.register('sw.js').catch(() => {});
}

main().catch((e) => showError(T.cannotStart(e.message)));

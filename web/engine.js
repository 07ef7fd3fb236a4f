// The two model modules' lifecycle: the route comparison's module (loaded
// with the page, called synchronously) and the on-demand module (diagnosis,
// GPX import) in a worker, called by message. A trap in either becomes a
// readable Error and the module is re-created; nothing here computes a figure.

import init, * as ecoModule from './pkg/ecoroute.js';
import { wrap, wrapOnDemand, fetchPresets, checkPresets } from './model.js';
import { T } from './text.js';

let eco = null; // the module, wrapped (model.js); set by start()
let presetData = null; // the bundled vehicles, checked once (model.js checkPresets)
// Fetched while the module compiles (neither needs the other).
const presetFiles = fetchPresets();
presetFiles.catch(() => {});

/** Compiles the module and checks the bundled presets with it. */
export async function start() {
  await init();
  presetData = checkPresets(ecoModule, await presetFiles);
  eco = wrap(ecoModule, presetData);
}

/**
 * Calls `mod[name]`. A trap (WebAssembly.RuntimeError) becomes a readable
 * Error with the module's last panic message, after `restart()` has begun
 * re-creating the module; `what` names it and `kept` says what survives.
 */
function guarded(mod, name, args, restart, what, kept) {
  try {
    return mod[name](...args);
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      let msg = e.message;
      try { msg = mod.last_panic() || msg; } catch { /* the module is gone */ }
      restart();
      throw new Error(T.restarted(what, msg, kept));
    }
    throw e instanceof Error ? e : new Error(String(e));
  }
}

/** Calls the route comparison's module (model.js `wrap`), synchronously. */
export function call(name, ...args) {
  return guarded(eco, name, args, () => { recreate(); }, T.model, T.modelKept);
}

async function recreate() {
  const m = await import('./pkg/ecoroute.js?fresh=' + Date.now());
  await m.default();
  eco = wrap(m, presetData);
}

// The on-demand module (the diagnosis view and GPX import), loaded when the
// page first needs it (the route comparison's first load stays small), in a
// worker (web/diagnose-worker.js: a diagnosis takes seconds, the page stays
// responsive); re-created after a trap. Without workers, in the page.
const RESTARTED = (msg) => T.restarted(T.diagModule, msg, T.diagKept);
let worker = null;
let callId = 0;
const pending = new Map(); // id -> {name, args, ok, fail}
function startWorker() {
  worker = new Worker(new URL('./diagnose-worker.js', import.meta.url), { type: 'module' });
  worker.onmessage = ({ data }) => {
    const p = pending.get(data.id);
    if (!p) return;
    pending.delete(data.id);
    if ('ok' in data) { p.ok(data.ok); return; }
    if (data.trap) {
      // The module's state is lost: a fresh worker, and the calls queued behind this one fail alike.
      worker.terminate();
      worker = null;
      for (const q of pending.values()) q.fail(new Error(RESTARTED(data.error)));
      pending.clear();
      p.fail(new Error(RESTARTED(data.error)));
      return;
    }
    p.fail(new Error(data.error));
  };
  worker.onerror = (e) => {
    e.preventDefault();
    const msg = T.workerFailed(e.message);
    worker?.terminate();
    worker = null;
    for (const q of pending.values()) q.fail(new Error(msg));
    pending.clear();
  };
}
function post(id, p) {
  if (!worker) startWorker();
  worker.postMessage({ id, name: p.name, args: p.args });
}

/**
 * Stops a running diagnosis (a newer run replaces it): the worker is
 * replaced, its pending diagnoses fail (their run has already been
 * superseded and ignores it), and any other call waiting in it is sent
 * again to the new one.
 */
export function cancelDiagnosis() {
  if (!worker || ![...pending.values()].some((p) => p.name === 'diagnose')) return;
  worker.terminate();
  worker = null;
  for (const [id, p] of [...pending]) {
    if (p.name === 'diagnose') {
      pending.delete(id);
      p.fail(new Error(T.superseded));
    } else {
      post(id, p);
    }
  }
}

let diag = null;
let diagLoading = null;
function loadDiagnosis(fresh) {
  diagLoading = (async () => {
    const m = await import('./pkg-diagnose/ecoroute.js' + (fresh ? '?fresh=' + Date.now() : ''));
    await m.default();
    diag = wrapOnDemand(m);
  })();
  diagLoading.catch(() => { diagLoading = null; });
  return diagLoading;
}

/** Whether the on-demand module runs in a worker (and so a diagnosis can be stopped). */
export const HAS_WORKERS = typeof Worker !== 'undefined';

/** Calls the on-demand module (model.js `wrapOnDemand`); resolves to its answer. */
export async function callDiagnosis(name, ...args) {
  if (HAS_WORKERS) {
    return new Promise((ok, fail) => {
      const id = ++callId;
      const p = { name, args, ok, fail };
      pending.set(id, p);
      post(id, p);
    });
  }
  if (!diag) await (diagLoading || loadDiagnosis(false));
  return guarded(diag, name, args, () => { diag = null; loadDiagnosis(true); }, T.diagModule, T.diagKept);
}

// The on-demand module (the diagnosis view and GPX import) in a worker of
// its own: a diagnosis of a real trip takes seconds, and the page stays
// responsive meanwhile. One message per call: `{id, name, args}` in,
// `{id, ok}` or `{id, error, trap}` out (`trap`: the module panicked; the
// page then replaces this worker). Nothing here computes a figure.
import { wrapOnDemand } from './model.js';

const ready = (async () => {
  const m = await import('./pkg-diagnose/ecoroute.js');
  await m.default();
  return wrapOnDemand(m);
})();

self.onmessage = async ({ data: { id, name, args } }) => {
  let mod;
  try {
    mod = await ready;
  } catch (e) {
    self.postMessage({ id, error: `The diagnosis module could not be loaded (${e instanceof Error ? e.message : e}).` });
    return;
  }
  try {
    self.postMessage({ id, ok: mod[name](...args) });
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      let msg = e.message;
      try { msg = mod.last_panic() || msg; } catch { /* the module is gone */ }
      self.postMessage({ id, error: msg, trap: true });
    } else {
      self.postMessage({ id, error: e instanceof Error ? e.message : String(e) });
    }
  }
};

// Offline support: caches the page, the model and the bundled routes on
// first load; afterwards the network is tried first (so updates arrive) and
// the cache answers when offline. Bump VERSION when the file list changes.
const VERSION = 'ecoroute-v10';
const ASSETS = ['./', 'index.html', 'style.css', 'app.js', 'state.js', 'text.js', 'messages.js', 'engine.js', 'vehicle-form.js', 'routes-panel.js', 'results.js', 'link.js', 'event-mode.js', 'dom.js', 'chart.js', 'share.js', 'editor.js', 'diagnose.js', 'diagnose-worker.js', 'model.js', 'pkg/ecoroute.js', 'pkg/ecoroute_bg.wasm', 'pkg-diagnose/ecoroute.js', 'pkg-diagnose/ecoroute_bg.wasm', 'routes/index.json', 'presets/all.json', 'map.js', 'map-upload.js', 'routes/networks/denver.json', 'routes/networks/denver-places.json'];

// The bundled routes as routes/index.json lists them (one list, shared with
// the page and scripts/build.sh).
async function listed() {
  return (await (await fetch('routes/index.json')).json()).routes.map((r) => 'routes/' + r.file);
}

self.addEventListener('install', (e) => {
  e.waitUntil(caches.open(VERSION).then(async (c) => c.addAll([...ASSETS, ...await listed()])).then(() => self.skipWaiting()));
});

self.addEventListener('activate', (e) => {
  e.waitUntil(caches.keys().then((keys) => Promise.all(keys.filter((k) => k.startsWith('ecoroute-') && k !== VERSION).map((k) => caches.delete(k)))).then(() => self.clients.claim()));
});

self.addEventListener('fetch', (e) => {
  const req = e.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  e.respondWith((async () => {
    const cache = await caches.open(VERSION);
    try {
      const res = await fetch(req);
      if (res.ok && !new URL(req.url).search) cache.put(req, res.clone());
      return res;
    } catch (err) {
      const hit = await cache.match(req, { ignoreSearch: true });
      if (hit) return hit;
      throw err;
    }
  })());
});

// Offline support: caches the page, the model and the bundled routes on
// first load; afterwards the network is tried first (so updates arrive) and
// the cache answers when offline. Bump VERSION when the file list changes.
const VERSION = 'ecoroute-v3';
const ROUTES = ['town1', 'bypass1', 'town2', 'bypass2', 'udds', 'hwfet', 'us06', 'us06-city', 'us06-city-2', 'us06-hwy'].map((n) => `routes/${n}.csv`);
const ASSETS = ['./', 'index.html', 'style.css', 'app.js', 'dom.js', 'chart.js', 'share.js', 'editor.js', 'diagnose.js', 'pkg/ecoroute.js', 'pkg/ecoroute_bg.wasm', 'pkg-diagnose/ecoroute.js', 'pkg-diagnose/ecoroute_bg.wasm', 'routes/index.json', ...ROUTES];

self.addEventListener('install', (e) => {
  e.waitUntil(caches.open(VERSION).then((c) => c.addAll(ASSETS)).then(() => self.skipWaiting()));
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

// The map's query time in the page: one `route_plan` call on the Denver
// network as the map makes it (through the on-demand module's worker: the
// network's text posted and compared with the one the module keeps, the three
// searches, the routes simulated whole, the answer's JSON back), for a few
// place pairs, after a first call (which also reads the network and simulates
// every piece for the car; the module keeps both). Prints the times, their
// median and the first call's.
//   node bench/browser/map-query.mjs [--dist DIR] [--repeats N] [--pareto]
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serve, launchChromium } from '../../tests/e2e/serve.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const arg = (k, d) => { const i = process.argv.indexOf(k); return i >= 0 ? process.argv[i + 1] : d; };
const dist = arg('--dist', path.join(ROOT, 'dist'));
const repeats = Number(arg('--repeats', 3));
const pareto = process.argv.includes('--pareto');

const server = await serve(dist);
const browser = await launchChromium(chromium);
try {
  const page = await (await browser.newContext({ viewport: { width: 1366, height: 768 } })).newPage();
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  const out = await page.evaluate(async ({ repeats, pareto }) => {
    const { callDiagnosis } = await import('./engine.js');
    const text = await (await fetch('routes/networks/denver.json')).text();
    const { places } = await (await fetch('routes/networks/denver-places.json')).json();
    const spec = JSON.parse((await (await fetch('presets/all.json')).json()).presets.find((p) => p.file.endsWith('camaro-bev.json')).text);
    const snap = async (name) => (await callDiagnosis('snap_point', text, { text: name, places, end: 'x' })).vertex;
    const pairs = [];
    for (let i = 0; i + 1 < places.length; i += 2) pairs.push([await snap(places[i].name), await snap(places[i + 1].name)]);
    const plan = (a, b) => callDiagnosis('route_plan', text, { vehicle: spec, form: 'default', from: a, to: b, weight: 0.5, objective: 'energy', pareto });
    // The first call also reads the network and simulates every piece for the car (kept for the next calls).
    const t = performance.now();
    await plan(...pairs[0]);
    const first = performance.now() - t;
    const ms = [];
    for (let r = 0; r < repeats; r++) {
      for (const [a, b] of pairs) {
        const t0 = performance.now();
        await plan(a, b);
        ms.push(performance.now() - t0);
      }
    }
    return { ms, first };
  }, { repeats, pareto });
  const sorted = [...out.ms].sort((a, b) => a - b);
  const median = sorted[Math.floor(sorted.length / 2)];
  console.log(JSON.stringify({ calls: out.ms.length, pareto, first_ms: +out.first.toFixed(1), median_ms: +median.toFixed(1), min_ms: +sorted[0].toFixed(1), max_ms: +sorted[sorted.length - 1].toFixed(1) }));
} finally {
  await browser.close();
  await server.close();
}

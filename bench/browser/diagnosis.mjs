// The page's diagnosis of real trips in headless Chromium: how long from the
// upload to the result, and how long the page's main thread is blocked
// meanwhile (a 50 ms heartbeat's longest gap). Not part of bench/run.sh (it
// needs the TU Munich trips); run after scripts/build.sh:
//   node bench/browser/diagnosis.mjs [TRIPS_DIR] [RUNS]
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serve } from '../../tests/e2e/serve.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const DIR = process.argv[2] || path.resolve(ROOT, '../shared/reference/measured/bmw_i3_tum/trips');
const RUNS = Number(process.argv[3] || 3);
const CASES = [['TripB23.csv', 'TripA22.csv'], ['TripA07.csv', 'TripA22.csv']];

const server = await serve(path.join(ROOT, 'dist'));
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });
const out = {};
for (let run = 0; run < RUNS; run++) {
  for (const [trip, cal] of CASES) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await ctx.newPage();
    await page.goto(server.url);
    await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
    await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
    await page.click('[data-testid=tab-diagnose]');
    await page.setInputFiles('[data-testid=calibrate-upload]', path.join(DIR, cal));
    await page.waitForSelector('#diag-calibrate-name .file-name');
    await page.evaluate(() => { window.__gaps = []; let last = performance.now(); window.__hb = setInterval(() => { const n = performance.now(); window.__gaps.push(n - last); last = n; }, 50); });
    const t0 = Date.now();
    await page.setInputFiles('[data-testid=measured-upload]', path.join(DIR, trip));
    await page.waitForSelector('[data-testid=diagnosis][data-state=done]', { timeout: 180000 });
    const ms = Date.now() - t0;
    const blocked = await page.evaluate(() => { clearInterval(window.__hb); return Math.max(...window.__gaps); });
    (out[`${trip} calibrated on ${cal}`] ||= []).push({ ms, blocked });
    await ctx.close();
  }
}
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
for (const [k, rs] of Object.entries(out)) {
  console.log(`${k}: upload to result median ${median(rs.map((r) => r.ms))} ms (${rs.map((r) => r.ms).join(', ')}); longest main-thread block median ${median(rs.map((r) => r.blocked)).toFixed(0)} ms (${rs.map((r) => r.blocked.toFixed(0)).join(', ')})`);
}
await browser.close();
await server.close();

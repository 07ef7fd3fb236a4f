// Browser benchmark of ecoroute: the wasm boundary, the page, and the sizes.
//   node bench/browser/bench.mjs --out FILE.json [--quick] [--repeats N] [--dist DIR]
// Serves dist/ (plus this directory's harness at /__bench/) on a free
// 127.0.0.1 port, drives /usr/bin/chromium with playwright-core and writes
// one JSON object (see README.md next to this file).
import { serve as serveDir, TYPES } from '../../tests/e2e/serve.mjs';
import fs from 'node:fs';
import fsp from 'node:fs/promises';
import path from 'node:path';
import zlib from 'node:zlib';
import os from 'node:os';
import { execFileSync } from 'node:child_process';
import crypto from 'node:crypto';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const T_START = Date.now();
const LOAD0 = os.loadavg()[0];

// ------------------------------------------------------------------ arguments

function parseArgs(argv) {
  const a = { out: null, quick: false, repeats: null, dist: path.join(ROOT, 'dist') };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    if (k === '--out') a.out = argv[++i];
    else if (k === '--quick') a.quick = true;
    else if (k === '--repeats') a.repeats = Number(argv[++i]);
    else if (k === '--dist') a.dist = path.resolve(argv[++i]);
    else if (k === '-h' || k === '--help') { console.log('usage: node bench/browser/bench.mjs --out FILE.json [--quick] [--repeats N] [--dist DIR]'); process.exit(0); }
    else { console.error(`bench: unknown argument ${k}`); process.exit(2); }
  }
  if (!a.out) { console.error('bench: --out FILE.json is required'); process.exit(2); }
  if (a.repeats !== null && !(Number.isInteger(a.repeats) && a.repeats >= 1 && a.repeats <= 201)) { console.error('bench: --repeats expects 1 to 201'); process.exit(2); }
  return a;
}

const args = parseArgs(process.argv.slice(2));
const N = args.repeats ?? (args.quick ? 3 : 21);
const WARM = args.quick ? 2 : 3; // unmeasured round-robin calls of every boundary case, at least
const WARM_MS = args.quick ? 1000 : 2500; // ... and for at least this long (wasm tier-up)
const PAGE_WARM = 1; // unmeasured page runs (first context, first renderer)
const DEADLINE_MS = args.quick ? 60_000 : 240_000;

if (!fs.existsSync(path.join(args.dist, 'pkg/ecoroute_bg.wasm'))) {
  console.error(`bench: ${args.dist} is not built: run bash scripts/build.sh`);
  process.exit(1);
}

// Serve and measure a private copy: a rebuild of dist/ during the run (another
// shell running scripts/build.sh) must not mix two builds in one result.
const SNAP = fs.mkdtempSync(path.join(os.tmpdir(), 'ecoroute-bench-'));
fs.cpSync(args.dist, SNAP, { recursive: true });
const removeSnap = () => fs.rmSync(SNAP, { recursive: true, force: true });
process.on('exit', removeSnap);
const WASM_SNAP = path.join(SNAP, 'pkg/ecoroute_bg.wasm');
if (!['index.html', 'app.js', 'pkg/ecoroute.js', 'pkg/ecoroute_bg.wasm'].every((f) => fs.existsSync(path.join(SNAP, f)))) {
  console.error(`bench: ${args.dist} is incomplete (being rebuilt?); try again`);
  process.exit(1);
}
const BUILD = {
  dist: path.relative(ROOT, args.dist) || '.',
  wasm_sha256: crypto.createHash('sha256').update(fs.readFileSync(WASM_SNAP)).digest('hex'),
  wasm_mtime: fs.statSync(path.join(args.dist, 'pkg/ecoroute_bg.wasm')).mtime.toISOString(),
};

// A hard bound on the run: never hang a CI job.
const watchdog = setTimeout(() => { console.error(`bench: gave up after ${DEADLINE_MS / 1000} s`); process.exit(1); }, DEADLINE_MS);
watchdog.unref();

// ------------------------------------------------------------------ server


// The boundary harness page: cross-origin isolated (COOP + COEP), so
// performance.now() has its fine (5 us) resolution there. The page itself is
// served exactly as a static host would (no such headers).
const BENCH_HTML = '<!doctype html><meta charset="utf-8"><title>ecoroute boundary bench</title><link rel="icon" href="data:,"><body>bench</body>';

/** The served dist/ plus the bench's own two files under /__bench/. */
function serve(root) {
  return serveDir(root, async (p0, res) => {
    if (p0 === '/__bench/' || p0 === '/__bench/index.html') {
      res.writeHead(200, { 'content-type': TYPES['.html'], 'cache-control': 'no-store', 'cross-origin-opener-policy': 'same-origin', 'cross-origin-embedder-policy': 'require-corp' });
      res.end(BENCH_HTML);
      return true;
    }
    if (p0 === '/__bench/trip.csv') {
      // The diagnosis case's measured trip (the e2e heater fixture: i3, UDDS, 1 Hz).
      res.writeHead(200, { 'content-type': 'text/csv', 'cache-control': 'no-store' });
      res.end(await fsp.readFile(path.join(ROOT, 'tests/e2e/fixtures/i3-udds-heater-2500w.csv')));
      return true;
    }
    if (p0 === '/__bench/harness.js') {
      res.writeHead(200, { 'content-type': TYPES['.js'], 'cache-control': 'no-store' });
      res.end(await fsp.readFile(path.join(HERE, 'harness.js')));
      return true;
    }
    return false;
  });
}

// ------------------------------------------------------------------ statistics

const r3 = (x) => Math.round(x * 1000) / 1000;
function stats(samples) {
  const s = [...samples].sort((a, b) => a - b);
  const n = s.length;
  const median = n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
  return { median_ms: r3(median), min_ms: r3(s[0]), max_ms: r3(s[n - 1]), n };
}

// ------------------------------------------------------------------ sizes

function gzip9(file) {
  try {
    return execFileSync('gzip', ['-9c', file], { maxBuffer: 64 << 20 }).length;
  } catch {
    return zlib.gzipSync(fs.readFileSync(file), { level: 9 }).length;
  }
}

function sizes(dist) {
  const wasm = path.join(dist, 'pkg/ecoroute_bg.wasm');
  const files = [];
  (function walk(dir) {
    for (const e of fs.readdirSync(dir, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))) {
      const p = path.join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else if (/\.(html|js|mjs|css|wasm|json)$/.test(e.name)) files.push(p);
    }
  })(dist);
  const all = files.map((f) => ({ file: path.relative(dist, f), bytes: fs.statSync(f).size, gzip9_bytes: gzip9(f) }));
  // The diagnosis view's module (pkg-diagnose/) is loaded only when that view is opened.
  const later = all.filter((f) => f.file.startsWith('pkg-diagnose/'));
  const perFile = all.filter((f) => !f.file.startsWith('pkg-diagnose/'));
  return {
    wasm_bytes: fs.statSync(wasm).size,
    wasm_gzip9_bytes: gzip9(wasm),
    page_bytes: perFile.reduce((n, f) => n + f.bytes, 0),
    page_gzip9_bytes: perFile.reduce((n, f) => n + f.gzip9_bytes, 0),
    page_note: 'every html/js/css/wasm/json file of dist/ loaded with the page (route CSVs and the on-demand diagnosis module excluded), each gzipped -9 on its own as a server would send it, summed',
    diagnosis_module_gzip9_bytes: later.reduce((n, f) => n + f.gzip9_bytes, 0),
    files: perFile,
    on_demand: later,
  };
}

// ------------------------------------------------------------------ browser

const LAUNCH = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const VIEWPORT = { width: 1280, height: 900 };

function watch(page, errors) {
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
}

async function boundary(browser, url) {
  const ctx = await browser.newContext({ viewport: VIEWPORT });
  const page = await ctx.newPage();
  const errors = [];
  watch(page, errors);
  await page.goto(url + '__bench/');
  await page.evaluate(async () => { window.H = await import('/__bench/harness.js'); });
  const meta = await page.evaluate(() => window.H.setup());
  if (!meta.crossOriginIsolated) console.warn('bench: the harness page is not cross-origin isolated; timer resolution is coarse');
  const run = await page.evaluate(([reps, warmMs, warmCalls]) => window.H.runAll(reps, warmMs, warmCalls), [N, WARM_MS, WARM]);
  const out = meta.cases.map((c, i) => {
    const { name, samples, inner } = run.cases[i];
    if (name !== c.id) throw new Error(`case order: ${name} != ${c.id}`);
    const st = stats(samples);
    return {
      case: c.case, vehicle: c.vehicle, nodes: c.nodes, ...st, ...(c.notSimulated ? { simulated: false, out_nodes: c.out_nodes } : {}),
      ns_per_node: c.rescoring ? null : Math.round((st.median_ms * 1e6) / c.nodes * 10) / 10,
      calls_per_sample: inner,
    };
  });
  const frag = await page.evaluate(() => window.H.shareFragment());
  if (errors.length) throw new Error(`the boundary harness reported errors:\n${errors.join('\n')}`);
  await ctx.close();
  return { cases: out, frag, drawnNodes: meta.drawnNodes, initMs: meta.initMs, warmedMs: run.warmedMs, crossOriginIsolated: meta.crossOriginIsolated };
}

// Recorded from before the page's own scripts run: when the first ranking row
// with text enters the DOM (a MutationObserver on the whole document), and the
// next frame after it (rAF + a task: roughly when it has been painted).
const FIRST_ROW_PROBE = () => {
  const has = () => { const r = document.querySelector('[data-testid=ranking] > *'); return !!(r && r.textContent.trim()); };
  const mo = new MutationObserver(() => {
    if (window.__firstRow !== undefined || !has()) return;
    window.__firstRow = performance.now();
    mo.disconnect();
    requestAnimationFrame(() => setTimeout(() => { window.__firstRowFrame = performance.now(); }, 0));
  });
  mo.observe(document, { childList: true, subtree: true, characterData: true });
};

async function firstRanking(browser, url) {
  const dom = [], frame = [], dcl = [], ttfb = [], wasm = [], wasmStart = [], app = [], idx = [];
  for (let r = 0; r < PAGE_WARM + N; r++) {
    const ctx = await browser.newContext({ viewport: VIEWPORT }); // cold: empty HTTP and code caches, no storage, no service worker
    await ctx.addInitScript(FIRST_ROW_PROBE);
    const page = await ctx.newPage();
    const errors = [];
    watch(page, errors);
    await page.goto(url, { waitUntil: 'commit' });
    await page.waitForFunction(() => window.__firstRowFrame !== undefined, null, { timeout: 20_000, polling: 50 });
    const t = await page.evaluate(() => {
      const nav = performance.getEntriesByType('navigation')[0];
      const res = performance.getEntriesByType('resource');
      const wasm = res.find((e) => e.name.endsWith('.wasm'));
      const app = res.find((e) => e.name.endsWith('/app.js'));
      const idx = res.find((e) => /\/routes\/[^/]+\.csv$/.test(e.name));
      return { dom: window.__firstRow, frame: window.__firstRowFrame, dcl: nav ? nav.domContentLoadedEventEnd : null, ttfb: nav ? nav.responseStart : null, wasm: wasm ? wasm.responseEnd : null, wasmStart: wasm ? wasm.startTime : null, app: app ? app.startTime : null, idx: idx ? idx.startTime : null, rows: document.querySelectorAll('[data-testid=ranking] > *').length };
    });
    await ctx.close();
    if (errors.length) throw new Error(`the page reported errors:\n${errors.join('\n')}`);
    if (t.rows < 1) throw new Error('the page shows no ranking');
    if (r >= PAGE_WARM) { dom.push(t.dom); frame.push(t.frame); if (t.dcl !== null) dcl.push(t.dcl); if (t.ttfb !== null) ttfb.push(t.ttfb); if (t.wasm !== null) { wasm.push(t.wasm); wasmStart.push(t.wasmStart); } if (t.app !== null) app.push(t.app); if (t.idx !== null) idx.push(t.idx); }
  }
  return {
    first_ranking_ms: stats(dom),
    first_ranking_frame_ms: stats(frame),
    // Milestones of the same cold loads (medians are of each milestone on its own):
    html_first_byte_ms: stats(ttfb),
    app_js_requested_ms: stats(app),
    dom_content_loaded_ms: stats(dcl),
    wasm_fetch_start_ms: stats(wasmStart),
    wasm_downloaded_ms: stats(wasm),
    // The first bundled route of the default comparison is requested after `await init()` and the presets' check: the module is compiled and running by then.
    wasm_ready_ms: stats(idx),
  };
}

async function interactive(browser, url, frag, drawnNodes) {
  const ctx = await browser.newContext({ viewport: VIEWPORT });
  const page = await ctx.newPage();
  const errors = [];
  watch(page, errors);
  await page.goto(url + '#' + frag);
  await page.waitForFunction(() => document.body.dataset.ready === '1' && !location.hash && document.querySelectorAll('[data-testid=ranking] > *').length === 10, null, { timeout: 20_000 });
  await page.waitForTimeout(400); // let the page's own persist() (share link + localStorage) finish
  const loaded = await page.evaluate(() => ({
    error: document.querySelector('#error').textContent.trim(),
    notice: document.querySelector('#notice').textContent.trim(),
    nodes: [...document.querySelectorAll('#route-list .route-card')].map((li) => Number((/(\d+) nodes/.exec(li.textContent) || [])[1])),
    vehicle: document.querySelector('[data-testid=vehicle-select]').value,
  }));
  if (loaded.error) throw new Error(`the page shows an error: ${loaded.error}`);
  if (loaded.notice) throw new Error(`the page changed the routes: ${loaded.notice}`);
  if (loaded.nodes.length !== 10 || loaded.nodes.some((n, i) => n !== drawnNodes[i])) throw new Error(`the page did not load the 10 routes as built: ${loaded.nodes}`);
  if (loaded.vehicle !== 'camaro-bev') throw new Error(`unexpected vehicle ${loaded.vehicle}`);

  // One timed action: t0 just before dispatching the event; `dom` when a
  // MutationObserver on the ranking <tbody> has seen it rebuilt (the page's
  // handlers are synchronous up to the ranking, so this is the end of the
  // handler's synchronous work); `frame` at the next animation frame + task.
  const timed = ([kind, reps, warm, settleMs]) => (async () => {
    const tbody = document.querySelector('[data-testid=ranking]');
    const plots = document.querySelector('#plots');
    const slider = document.querySelector('[data-testid=weight-slider]');
    const sel = document.querySelector('[data-testid=vehicle-select]');
    const errBox = document.querySelector('#error');
    const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));
    const nextFrame = () => new Promise((ok) => requestAnimationFrame(() => setTimeout(ok, 0)));
    const steps = kind === 'rerank'
      ? [{ label: 'rerank', act: () => { slider.value = '0.25'; slider.dispatchEvent(new Event('input', { bubbles: true })); } },
         { label: 'rerank', act: () => { slider.value = '0.75'; slider.dispatchEvent(new Event('input', { bubbles: true })); } }]
      : ['camaro-conv', 'camaro-phev', 'camaro-bev'].map((v) => ({ label: v, act: () => { sel.value = v; sel.dispatchEvent(new Event('change', { bubbles: true })); } }));
    const out = {};
    for (let r = 0; r < warm + reps; r++) {
      for (const s of steps) {
        await sleep(settleMs);
        let tDom = null, tCharts = null, tChartsFrame = null;
        const mo = new MutationObserver(() => { if (tDom === null) tDom = performance.now(); });
        mo.observe(tbody, { childList: true });
        // The plots redrawn (in the handler, or after the frame that shows the ranking), and the next frame after that.
        const mc = new MutationObserver(() => {
          if (tCharts !== null) return;
          tCharts = performance.now();
          requestAnimationFrame(() => setTimeout(() => { tChartsFrame = performance.now(); }, 0));
        });
        if (kind !== 'rerank') mc.observe(plots, { childList: true });
        const t0 = performance.now();
        s.act();
        await Promise.resolve();
        await nextFrame();
        const tFrame = performance.now();
        mo.disconnect();
        if (kind !== 'rerank') {
          for (let k = 0; tChartsFrame === null && k < 400; k++) await sleep(5);
          mc.disconnect();
          if (tChartsFrame === null) throw new Error(`${s.label}: the plots were not redrawn`);
        }
        if (tDom === null) throw new Error(`${s.label}: the ranking did not change`);
        if (tbody.children.length !== 10) throw new Error(`${s.label}: ${tbody.children.length} ranking rows`);
        if (errBox.textContent.trim()) throw new Error(`${s.label}: ${errBox.textContent.trim()}`);
        if (r < warm) continue;
        (out[s.label] ||= { dom: [], frame: [], charts: [], chartsFrame: [] });
        out[s.label].dom.push(tDom - t0);
        out[s.label].frame.push(tFrame - t0);
        if (kind !== 'rerank') { out[s.label].charts.push(tCharts - t0); out[s.label].chartsFrame.push(tChartsFrame - t0); }
      }
    }
    return out;
  })();

  // The slider's handler schedules persist() 150 ms later; the vehicle
  // change persists at once: wait for either before the next action.
  const rr = await page.evaluate(timed, ['rerank', Math.ceil(N / 2), 2, 220]);
  const vs = await page.evaluate(timed, ['vehicle', N, 1, 150]);
  await ctx.close();
  if (errors.length) throw new Error(`the page reported errors:\n${errors.join('\n')}`);
  const rerankDom = rr.rerank.dom.slice(0, N), rerankFrame = rr.rerank.frame.slice(0, N);
  return {
    rerank_10_ms: stats(rerankDom),
    rerank_10_frame_ms: stats(rerankFrame),
    resimulate_10x2000_ms: { ...stats(vs['camaro-conv'].dom), change: 'camaro-bev -> camaro-conv' },
    resimulate_10x2000_frame_ms: { ...stats(vs['camaro-conv'].frame), change: 'camaro-bev -> camaro-conv' },
    resimulate_10x2000_charts_ms: { ...stats(vs['camaro-conv'].charts), change: 'camaro-bev -> camaro-conv' },
    resimulate_10x2000_charts_frame_ms: { ...stats(vs['camaro-conv'].chartsFrame), change: 'camaro-bev -> camaro-conv' },
    resimulate_10x2000_by_target_ms: Object.fromEntries(Object.entries(vs).map(([v, x]) => [v, { ...stats(x.dom), frame: stats(x.frame), charts: stats(x.charts), charts_frame: stats(x.chartsFrame) }])),
    routes_nodes: loaded.nodes,
  };
}

// ------------------------------------------------------------------ main

const server = await serve(SNAP);
let browser;
try {
  browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: LAUNCH });
  const version = browser.version();
  if (LOAD0 > 0.5 * os.cpus().length) console.error(`bench: warning: load average ${LOAD0.toFixed(2)} on ${os.cpus().length} CPUs: other work is running, expect noisy numbers`);
  console.error(`bench: Chromium ${version}, ${N} repeats${args.quick ? ' (quick)' : ''}, dist ${path.relative(process.cwd(), args.dist) || '.'}`);
  const b = await boundary(browser, server.url);
  console.error(`bench: boundary done (${((Date.now() - T_START) / 1000).toFixed(1)} s)`);
  const first = await firstRanking(browser, server.url);
  console.error(`bench: first ranking done (${((Date.now() - T_START) / 1000).toFixed(1)} s)`);
  const inter = await interactive(browser, server.url, b.frag, b.drawnNodes);
  console.error(`bench: interactions done (${((Date.now() - T_START) / 1000).toFixed(1)} s)`);
  const sz = sizes(SNAP);
  const result = {
    browser: `Chromium ${version}`,
    date: new Date().toISOString(),
    build: BUILD,
    repeats: N,
    quick: args.quick,
    machine: { node: process.version, platform: `${process.platform}-${process.arch}`, cpus: os.cpus().length, loadavg_1m_at_start: r3(LOAD0), loadavg_1m_at_end: r3(os.loadavg()[0]) },
    boundary_notes: {
      timer: b.crossOriginIsolated ? 'performance.now() in a cross-origin-isolated page (5 us resolution)' : 'performance.now(), coarse (not isolated)',
      wasm_init_ms: r3(b.initMs),
      warmup: `all cases called round-robin for ${Math.round(b.warmedMs)} ms (>= ${WARM_MS} ms and >= ${WARM} calls each) before any sample (wasm tier-up)`,
      order: 'samples are taken round-robin: each of the n rounds takes one sample of every case',
      sample: 'a sample is calls_per_sample back-to-back calls (>= 4 ms), in ms per call; median/min/max over n samples',
    },
    boundary: b.cases,
    page: {
      ...first,
      ...inter,
      share_link_chars: b.frag.length + 1,
      notes: 'first_ranking: navigation start (performance.timeOrigin) to the first ranking row with text in the DOM, a fresh browser context per repeat; rerank/resimulate: from dispatching the input/change event to the ranking <tbody> rebuilt (MutationObserver); resimulate_*_charts_ms: to the plots (#plots) redrawn; *_frame_ms: to the next animation frame + task after it',
    },
    sizes: sz,
    elapsed_s: Math.round((Date.now() - T_START) / 100) / 10,
  };
  fs.mkdirSync(path.dirname(path.resolve(args.out)), { recursive: true });
  fs.writeFileSync(args.out, JSON.stringify(result, null, 2) + '\n');
  printTable(result);
  console.log(`\nwritten ${args.out} in ${result.elapsed_s} s`);
} finally {
  await browser?.close();
  await server.close();
}

function printTable(r) {
  const pad = (s, n) => String(s).padEnd(n), lpad = (s, n) => String(s).padStart(n);
  const f = (x, d = 3) => (x === null || x === undefined ? '–' : x.toFixed(d));
  console.log(`${r.browser}, ${r.date}, n=${r.repeats}`);
  console.log('\nwasm boundary (one call, ms)');
  console.log(`${pad('case', 48)}${pad('vehicle', 13)}${lpad('nodes', 8)}${lpad('median', 10)}${lpad('min', 10)}${lpad('max', 10)}${lpad('ns/node', 9)}`);
  for (const c of r.boundary) console.log(`${pad(c.case, 48)}${pad(c.vehicle, 13)}${lpad(c.nodes, 8)}${lpad(f(c.median_ms), 10)}${lpad(f(c.min_ms), 10)}${lpad(f(c.max_ms), 10)}${lpad(f(c.ns_per_node, 1), 9)}`);
  console.log('\npage (ms)');
  const row = (name, s) => console.log(`${pad(name, 40)}${lpad(f(s.median_ms, 1), 10)}${lpad(f(s.min_ms, 1), 10)}${lpad(f(s.max_ms, 1), 10)}${lpad('n=' + s.n, 6)}`);
  console.log(`${pad('', 40)}${lpad('median', 10)}${lpad('min', 10)}${lpad('max', 10)}`);
  row('first ranking row (cold)', r.page.first_ranking_ms);
  row('  next frame after it', r.page.first_ranking_frame_ms);
  row('  index.html first byte', r.page.html_first_byte_ms);
  row('  app.js requested', r.page.app_js_requested_ms);
  row('  DOMContentLoaded', r.page.dom_content_loaded_ms);
  row('  wasm fetch started', r.page.wasm_fetch_start_ms);
  row('  wasm downloaded', r.page.wasm_downloaded_ms);
  row('  wasm ready (first route requested)', r.page.wasm_ready_ms);
  row('re-rank 10 routes (slider)', r.page.rerank_10_ms);
  row('  next frame after it', r.page.rerank_10_frame_ms);
  for (const [v, s] of Object.entries(r.page.resimulate_10x2000_by_target_ms)) {
    row(`re-simulate 10x~2000 nodes -> ${v}`, s);
    row('  next frame after it', s.frame);
    row('  plots redrawn', s.charts);
    row('  next frame after them', s.charts_frame);
  }
  console.log('\nsizes (bytes)');
  console.log(`wasm ${r.sizes.wasm_bytes} raw, ${r.sizes.wasm_gzip9_bytes} gzip -9; page ${r.sizes.page_bytes} raw, ${r.sizes.page_gzip9_bytes} gzip -9 (${r.sizes.files.length} files, no route CSVs)`);
}

// A tiny static file server for the browser tests: serves a directory on a
// free 127.0.0.1 port with correct MIME types (application/wasm included).
import http from 'node:http';
import fs from 'node:fs/promises';
import { existsSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, after } from 'node:test';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
/** The built page (scripts/build.sh), and where the tests' screenshots go. */
export const DIST = process.env.ECOROUTE_DIST || path.join(ROOT, 'dist');
export const ART = path.join(ROOT, 'test-artifacts');

export const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.wasm': 'application/wasm', '.csv': 'text/csv; charset=utf-8',
  '.gpx': 'application/gpx+xml', '.png': 'image/png', '.svg': 'image/svg+xml', '.txt': 'text/plain; charset=utf-8',
};

/** Debian's Chromium, headless, without the background connections this
 * machine's closed network refuses. `chromium` is playwright-core's. */
export function launchChromium(chromium) {
  return chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

/**
 * Starts serving `root`; resolves to {url, close()}. `extra(pathname, res)`,
 * if given, may answer a request itself and return true (the benchmark's own
 * pages use it).
 */
export async function serve(root, extra = null) {
  const base = path.resolve(root);
  const server = http.createServer(async (req, res) => {
    try {
      const u = new URL(req.url, 'http://x');
      const p0 = decodeURIComponent(u.pathname);
      if (extra && await extra(p0, res)) return;
      let p = path.normalize(path.join(base, p0));
      if (!p.startsWith(base)) { res.writeHead(403).end(); return; }
      let st = await fs.stat(p).catch(() => null);
      if (st && st.isDirectory()) { p = path.join(p, 'index.html'); st = await fs.stat(p).catch(() => null); }
      if (!st) { res.writeHead(404, { 'content-type': 'text/plain' }).end('not found'); return; }
      res.writeHead(200, { 'content-type': TYPES[path.extname(p)] || 'application/octet-stream', 'cache-control': 'no-store' });
      res.end(await fs.readFile(p));
    } catch (e) {
      res.writeHead(500).end(String(e));
    }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  const { port } = server.address();
  return { url: `http://127.0.0.1:${port}/`, close: () => new Promise((ok) => { server.closeAllConnections?.(); server.close(ok); }) };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const s = await serve(process.argv[2] || 'dist');
  console.log(`serving on ${s.url}`);
}

/**
 * One test file's page: serves dist/ and launches Chromium before its tests
 * (refusing to run when `needs`, a file of the build, is missing), closes both
 * after them and fails if any page threw. `open(width, height, suffix, {ranked})`
 * opens a fresh context at that size at `suffix` (a query and/or hash), waits
 * until the page is ready (and, unless `ranked` is false, ranked) and resolves
 * to {ctx, page, errors} (that page's uncaught errors).
 */
export function pageHarness(needs = 'pkg/ecoroute_bg.wasm') {
  const h = { server: null, browser: null, errors: [] };
  before(async () => {
    assert.ok(existsSync(path.join(DIST, needs)), `${DIST} is not built: run scripts/build.sh`);
    mkdirSync(ART, { recursive: true });
    h.server = await serve(DIST);
    h.browser = await launchChromium(chromium);
  });
  after(async () => {
    await h.browser?.close();
    await h.server?.close();
    assert.deepEqual(h.errors, [], 'no uncaught page errors');
  });
  h.open = async (width, height, suffix = '', { ranked = true } = {}) => {
    const ctx = await h.browser.newContext({ viewport: { width, height } });
    const page = await ctx.newPage();
    const errors = [];
    page.on('pageerror', (e) => { errors.push(e.message); h.errors.push(e.message); });
    await page.goto(h.server.url + suffix);
    await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
    if (ranked) await page.waitForSelector('[data-testid=ranking] > *');
    return { ctx, page, errors };
  };
  return h;
}

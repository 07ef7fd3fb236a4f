// Browser tests of the page (dist/, built by scripts/build.sh): node --test tests/e2e/
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import zlib from 'node:zlib';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { launchChromium, serve } from './serve.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '../..');
const DIST = process.env.ECOROUTE_DIST || path.join(ROOT, 'dist');
const ART = path.join(ROOT, 'test-artifacts');
const FIX = path.join(HERE, 'fixtures');
const GPX = fs.existsSync(path.join(ROOT, 'tests/fixtures/hill_loop.gpx')) ? path.join(ROOT, 'tests/fixtures/hill_loop.gpx') : path.join(FIX, 'hill_loop.gpx');
const INJECT = '<img src=x onerror=alert(1)>';

let server, browser;
const foreign = []; // requests to any other host
const dialogs = [];
const pageErrors = [];

before(async () => {
  assert.ok(fs.existsSync(path.join(DIST, 'pkg/ecoroute_bg.wasm')), `${DIST} is not built: run scripts/build.sh`);
  fs.mkdirSync(ART, { recursive: true });
  server = await serve(DIST);
  browser = await launchChromium(chromium);
});

after(async () => {
  await browser?.close();
  await server?.close();
});

async function context() {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  ctx.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(server.url) && !u.startsWith('data:') && !u.startsWith('blob:')) foreign.push(u);
  });
  return ctx;
}

async function open(ctx, hash = '') {
  const page = await ctx.newPage();
  page.on('dialog', (d) => { dialogs.push(d.message()); d.dismiss().catch(() => {}); });
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(server.url + hash);
  await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  return page;
}

const rows = (page) => page.$$eval('[data-testid=ranking] > *', (els) => els.map((e) => ({
  route: e.dataset.route, rank: e.querySelector('.rank').textContent,
  ...Object.fromEntries([...e.querySelectorAll('td[data-k]')].map((td) => [td.dataset.k, td.textContent])),
})));
const names = async (page) => (await rows(page)).map((r) => r.route);
/** The comparison a first visit opens (web/state.js DEFAULT; routes/demo/README.md). */
const DEFAULT_ROUTES = ['Through the centre', 'Ring road', 'Motorway'];
const N0 = DEFAULT_ROUTES.length;
/** Removes the default routes, leaving what the test added. */
async function removeDefaults(page) {
  for (const n of DEFAULT_ROUTES) await page.click(`#route-list li[data-route="${n}"] button:text("Remove")`);
}
const errorText = (page) => page.textContent('[data-testid=error]');
const shot = (page, name) => page.screenshot({ path: path.join(ART, name + '.png'), fullPage: true });
const minutes = (t) => { const [m, s] = t.split(':'); return Number(m) * 60 + Number(s); };
const number = (t) => Number(t.replace(/,/g, ''));

async function shareUrl(page) {
  await page.click('[data-testid=share-link]');
  await page.waitForFunction(() => /Copied|Select/.test(document.querySelector('#share-info').textContent));
  return page.inputValue('[data-testid=share-url]');
}

/** Drags on the editor plot: from x fraction a to b at height fraction y (0 = top). */
async function drag(page, a, b, y) {
  const box = await page.locator('[data-testid=draw-canvas]').boundingBox();
  await page.mouse.move(box.x + box.width * a, box.y + box.height * y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * ((a + b) / 2), box.y + box.height * y, { steps: 4 });
  await page.mouse.move(box.x + box.width * b, box.y + box.height * y, { steps: 4 });
  await page.mouse.up();
}

/** Adds a drawn route of stretches [length m, limit km/h] through the editor's table. */
async function drawByTable(page, name, stretches) {
  await page.click('[data-testid=route-draw]');
  await page.fill('#editor-panel input[aria-label="Route name"]', name);
  for (let i = 0; i < stretches.length; i++) {
    await page.click('#editor-panel button:text("Add stretch")');
    await page.fill(`#editor-panel input[aria-label="Length of stretch ${i + 1}"]`, String(stretches[i][0]));
    await page.press(`#editor-panel input[aria-label="Length of stretch ${i + 1}"]`, 'Tab');
    await page.fill(`#editor-panel input[aria-label="Speed limit of stretch ${i + 1}"]`, String(stretches[i][1]));
    await page.press(`#editor-panel input[aria-label="Speed limit of stretch ${i + 1}"]`, 'Tab');
  }
  await page.click('[data-testid=editor-apply]');
  await page.waitForSelector(`[data-testid=ranking] > [data-route="${name}"]`);
}

test('the page loads and ranks the default comparison', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await page.waitForSelector('[data-testid=ranking] > *');
  assert.deepEqual((await names(page)).sort(), [...DEFAULT_ROUTES].sort());
  const r = await rows(page);
  assert.equal(r[0].rank, '#1');
  assert.equal(await errorText(page), '');
  assert.equal(await page.locator('[data-testid=breakdown] svg rect').count() > 2, true);
  assert.ok(await page.locator('#plots svg').count() >= 3);
  await shot(page, '01-default');
  // The answer at first sight: the car and its best route against the
  // runner-up, in one sentence above the page's panels.
  const answer = page.locator('[data-testid=verdict]');
  assert.match(await answer.textContent(), /^For the .+: (Through the centre|Ring road|Motorway) uses \d+ % (less|more) energy than (Through the centre|Ring road|Motorway) and takes /);
  assert.ok((await answer.boundingBox()).y < 300, 'the answer is at the top of the page');
  await page.click('[data-testid=tab-diagnose]');
  assert.equal(await answer.isVisible(), false);
  await page.click('[data-testid=tab-compare]');
  assert.equal(await answer.isVisible(), true);
  await ctx.close();
});

test('a logged drive uploads as a route: a TU Munich-style log (; and Latin-1, 10 Hz) and a synthetic battery log, ranked', async (t) => {
  // 10 minutes at 10 Hz, written as the TU Munich i3 logs are (`;`, Latin-1 `°`, a throttle column).
  const rowsOut = ['Time [s];Velocity [km/h];Elevation [m];Battery Temperature [\u00b0C];Throttle [%]'];
  for (let k = 0; k <= 6000; k++) {
    const s = k / 10;
    rowsOut.push(`${s.toFixed(1)};${(50 * Math.abs(Math.sin((s / 600) * Math.PI))).toFixed(2)};${(500 + s / 60).toFixed(1)};20;5`);
  }
  const file = path.join(ART, 'TripLike.csv');
  fs.writeFileSync(file, Buffer.from(rowsOut.join('\n') + '\n', 'latin1'));
  const ctx = await context();
  const page = await open(ctx);
  await page.setInputFiles('[data-testid=route-upload]', [file, TRIP]);
  await page.waitForSelector('[data-testid=ranking] > [data-route="TripLike"]');
  assert.equal(await errorText(page), '');
  assert.equal((await names(page)).length, N0 + 2, 'the default routes and the two logs');
  const list = await page.textContent('#route-list');
  assert.match(list, /read as a trip log: its speed and the grade from its elevation \(over 150 m\) per second/);
  assert.match(list, /the log's mean ambient temperature, [\d.]+ °C, is not part of a route/);
  assert.match(list, /read as Latin-1 text \(ISO 8859-1\)/);
  assert.doesNotMatch(list, /UTF-8/, 'a Latin-1 file read correctly is a fact, not a warning');
  const r = (await rows(page)).find((x) => x.route === 'TripLike');
  t.diagnostic(`TripLike: ${JSON.stringify(r)}`);
  assert.ok(Math.abs(minutes(r.time) - 600) < 1, r.time);
  await shot(page, '03b-logged-drives');
  // A log with a bad cell: the message names the file, the line and the column.
  const bad = path.join(ART, 'bad-log.csv');
  fs.writeFileSync(bad, 'time_s,speed_kmh,throttle_pct\n0,0,1\n1,fast,2\n2,3,4\n');
  await page.setInputFiles('[data-testid=route-upload]', bad);
  await page.waitForFunction(() => /bad-log\.csv: line 3/.test(document.querySelector('[data-testid=error]').textContent));
  assert.match(await errorText(page), /speed_kmh.*fast/);
  assert.equal((await names(page)).length, N0 + 2, 'the routes stay');
  await ctx.close();
});

test('draw a route with the mouse, edit it afterwards', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await page.click('[data-testid=route-draw]');
  await page.fill('#editor-panel input[aria-label="Route name"]', 'Sketch');
  await drag(page, 0.1, 0.45, 0.45);
  await page.fill('#editor-panel input[aria-label="Grade of the next drawn stretch, %"]', '3');
  await page.fill('#editor-panel input[aria-label="Stop at the end of the next drawn stretch, idle seconds"]', '15');
  await drag(page, 0.45, 0.8, 0.7);
  assert.equal(await page.locator('#editor-panel table.stretches tbody tr').count(), 2);
  assert.equal(await page.inputValue('#editor-panel input[aria-label="Grade of stretch 2"]'), '3');
  assert.equal(await page.inputValue('#editor-panel input[aria-label="Idle seconds of stretch 2"]'), '15');
  await page.waitForSelector('#editor-panel .editor-preview svg'); // elevation from the model
  await shot(page, '02-editor');
  await page.click('[data-testid=editor-apply]');
  await page.waitForSelector('[data-testid=ranking] > [data-route="Sketch"]');
  assert.equal((await names(page)).length, N0 + 1);
  // re-open, change the first limit, update
  await page.click('#route-list li[data-route="Sketch"] button:text("Edit")');
  await page.fill('#editor-panel input[aria-label="Speed limit of stretch 1"]', '30');
  await page.press('#editor-panel input[aria-label="Speed limit of stretch 1"]', 'Tab');
  await page.click('[data-testid=editor-apply]');
  await page.waitForSelector('#editor-panel', { state: 'hidden' });
  assert.equal((await names(page)).length, N0 + 1);
  assert.equal(await errorText(page), '');
  await ctx.close();
});

test('upload a GPX and a CSV; switch vehicles', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await page.setInputFiles('[data-testid=route-upload]', [GPX, path.join(FIX, 'errand.csv')]);
  await page.waitForSelector('[data-testid=ranking] > [data-route="Errand loop"]');
  assert.equal((await names(page)).length, N0 + 2);
  assert.equal(await page.locator('#route-list svg.outline').count(), 1, 'the GPX outline is drawn');
  assert.equal(await errorText(page), '');
  await shot(page, '03-uploads');
  const before = await rows(page);
  for (const id of ['camaro-conv', 'camaro-phev', 'leaf-2013:unscaled']) {
    await page.selectOption('[data-testid=vehicle-select]', id);
    await page.waitForFunction((id) => document.querySelector('#vehicle-desc').textContent.length > 0 && document.querySelector('[data-testid=vehicle-select]').value === id, id);
    assert.equal(await errorText(page), '');
    assert.equal((await rows(page)).length, N0 + 2);
  }
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-conv');
  const conv = await rows(page);
  const e = (rs, n) => rs.find((r) => r.route === n).energy;
  assert.notEqual(e(conv, 'Ring road'), e(before, 'Ring road'), 'another vehicle, other energy');
  assert.match(conv[0].economy, /L\/100 km/);
  await page.selectOption('[data-testid=units-toggle]', 'us');
  assert.match((await rows(page))[0].economy, /mpg/);
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-phev');
  await page.click('#vehicle-form-box summary');
  await shot(page, '04-phev-us');
  // a cold day: the road load at −10 °C (denser air, stiffer tyres) costs more on every route
  const warm = await rows(page);
  const table = await page.textContent('[data-testid=ranking]');
  await page.fill('#vf-glider-ambient_c', '-10');
  await page.press('#vf-glider-ambient_c', 'Tab');
  await page.waitForFunction((t) => document.querySelector('[data-testid=ranking]').textContent !== t, table);
  const cold = await rows(page);
  assert.equal(await errorText(page), '');
  const amount = (t) => parseFloat(t.replace(/,/g, ''));
  for (const r of warm) assert.ok(amount(e(cold, r.route)) > amount(r.energy), `${r.route}: ${e(cold, r.route)} at −10 °C vs ${r.energy}`);
  await page.fill('#vf-glider-ambient_c', '-60');
  await page.press('#vf-glider-ambient_c', 'Tab');
  assert.match(await errorText(page), /glider\.ambient_c/);
  await page.fill('#vf-glider-ambient_c', '');
  await page.press('#vf-glider-ambient_c', 'Tab');
  await page.click('[data-testid=error] button').catch(() => {});
  // an impossible vehicle input: a message naming the field, results kept
  await page.fill('#vf-glider-mass_kg', '0');
  await page.press('#vf-glider-mass_kg', 'Tab');
  assert.match(await errorText(page), /glider\.mass_kg/);
  assert.equal((await rows(page)).length, N0 + 2);
  await ctx.close();
});

test('the time-versus-energy slider flips a short slow route and a long fast one', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await drawByTable(page, 'Short slow', [[3000, 40]]);
  await drawByTable(page, 'Long fast', [[4500, 110]]);
  // keep only the pair
  await removeDefaults(page);
  assert.equal((await names(page)).length, 2);
  const slider = page.locator('[data-testid=weight-slider]');
  await slider.focus();
  await page.keyboard.press('Home');
  const atTime = await rows(page);
  await page.keyboard.press('End');
  const atEnergy = await rows(page);
  // Weight 0: the faster route (by the shown time) first; weight 1: the one with less energy.
  const fastest = [...atTime].sort((a, b) => minutes(a.time) - minutes(b.time))[0].route;
  const leanest = [...atEnergy].sort((a, b) => number(a.energy) - number(b.energy))[0].route;
  assert.equal(atTime[0].route, fastest);
  assert.equal(atEnergy[0].route, leanest);
  assert.notEqual(fastest, leanest, 'the pair must really flip');
  assert.equal(atTime[0].route, 'Long fast');
  assert.equal(atEnergy[0].route, 'Short slow');
  assert.match(await page.textContent('[data-testid=verdict]'), /: Short slow uses \d+ % less energy than Long fast and takes [\d.]+ min longer\.$/);
  // the objective changes the ranking column live too
  await page.selectOption('[data-testid=objective-select]', 'ghg');
  assert.equal((await rows(page))[0].route, 'Short slow');
  // re-ranking is instant: 50 slider steps
  const ms = await page.evaluate(() => {
    const s = document.querySelector('[data-testid=weight-slider]');
    const t0 = performance.now();
    for (let i = 0; i <= 50; i++) { s.value = String(i / 50); s.dispatchEvent(new Event('input')); }
    return (performance.now() - t0) / 51;
  });
  assert.ok(ms < 16, `re-ranking takes ${ms.toFixed(2)} ms`);
  await ctx.close();
});

test('a copied link reproduces the same ranking and numbers in a fresh page', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  await page.setInputFiles('[data-testid=route-upload]', [GPX]);
  await page.waitForFunction((n) => document.querySelectorAll('[data-testid=ranking] > *').length === n, N0 + 1);
  await drawByTable(page, 'Drawn A', [[1200, 50], [800, 70]]);
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-phev');
  await page.click('#vehicle-form-box summary');
  await page.fill('#vf-accessory_w', '900');
  await page.press('#vf-accessory_w', 'Tab');
  await page.fill('#soc-input', '35');
  await page.press('#soc-input', 'Tab');
  await page.check('#cb-input');
  await page.selectOption('[data-testid=objective-select]', 'peu');
  await page.locator('[data-testid=weight-slider]').fill('0.3');
  await page.selectOption('[data-testid=units-toggle]', 'us');
  assert.equal(await errorText(page), '');
  const want = await rows(page);
  const url = await shareUrl(page);
  t.diagnostic(`link with GPX + ${N0} bundled + 1 drawn route, PHEV with an override: ${url.length} characters`);
  assert.ok(url.includes('#v1.'));
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  assert.deepEqual(await rows(fresh), want);
  assert.equal(await fresh.inputValue('[data-testid=weight-slider]'), '0.3');
  assert.equal(await fresh.inputValue('#vf-accessory_w'), '900');
  assert.equal(await errorText(fresh), '');
  await shot(fresh, '05-from-link');
  // the state survives a reload (localStorage)
  await fresh.reload();
  await fresh.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  assert.deepEqual(await rows(fresh), want);
  await ctx2.close();
  await ctx.close();
});

test('three drawn routes with a preset vehicle fit in under 2,000 characters', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  await removeDefaults(page);
  await drawByTable(page, 'Main street', [[400, 50], [900, 50], [300, 30], [1200, 60], [500, 50]]);
  await drawByTable(page, 'Ring road', [[2500, 80], [3000, 100], [1800, 80], [700, 50]]);
  await drawByTable(page, 'Hill pass', [[1000, 60], [1500, 70], [1500, 70], [800, 50], [600, 40], [900, 60]]);
  const url = await shareUrl(page);
  t.diagnostic(`3 drawn routes (15 stretches), preset vehicle: ${url.length} characters`);
  assert.ok(url.length < 2000, `${url.length} characters`);
  const want = await rows(page);
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  assert.deepEqual(await rows(fresh), want);
  await ctx2.close();
  await ctx.close();
});

test('a link over 16 KB simplifies the long upload and says by how much', async (t) => {
  // A deterministic 2-hour drive cycle (7200 s): far too long for a link as it is.
  let s = 0, v = 0;
  const lines = ['# name: Long drive', 'time_s,speed_mps'];
  for (let i = 0; i <= 7200; i++) {
    s = (s * 1103515245 + 12345) % 2147483648;
    if (i > 5 && i < 7195) v = Math.max(0.5, Math.min(30, v + ((s / 2147483648) - 0.48) * 2));
    else v = 0;
    lines.push(`${i},${v.toFixed(2)}`);
  }
  const file = path.join(ART, 'long-drive.csv');
  fs.writeFileSync(file, lines.join('\n') + '\n');
  const ctx = await context();
  const page = await open(ctx);
  await page.setInputFiles('[data-testid=route-upload]', file);
  await page.waitForSelector('[data-testid=ranking] > [data-route="Long drive"]');
  await page.waitForFunction(() => /simplified/.test(document.querySelector('#notice').textContent));
  const notice = await page.textContent('#notice');
  t.diagnostic(notice);
  assert.match(notice, /Long drive.*nodes, distance .* time /);
  const url = await shareUrl(page);
  t.diagnostic(`link with the simplified long drive: ${url.length} characters`);
  assert.ok(url.length <= 16384);
  const want = await rows(page);
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  assert.deepEqual(await rows(fresh), want);
  await ctx2.close();
  await ctx.close();
});

test('a bad file and a bad link show a message and keep the routes', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await page.setInputFiles('[data-testid=route-upload]', path.join(FIX, 'errand.csv'));
  await page.waitForSelector('[data-testid=ranking] > [data-route="Errand loop"]');
  const want = await rows(page);
  await page.setInputFiles('[data-testid=route-upload]', path.join(FIX, 'bad.csv'));
  await page.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0);
  const msg = await errorText(page);
  assert.match(msg, /bad\.csv/);
  assert.match(msg, /line 4/);
  assert.deepEqual(await rows(page), want);
  await shot(page, '06-bad-file');
  const good = await shareUrl(page);
  // a truncated link, opened in the same browser (the saved comparison must survive)
  const frag = good.slice(good.indexOf('#'));
  for (const bad of [frag.slice(0, Math.floor(frag.length / 2)), '#v1.', '#v9.abc', '#v1.!!!!', frag.slice(0, -7)]) {
    const p2 = await open(ctx, bad);
    await p2.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0);
    assert.match(await errorText(p2), /link/i, bad);
    assert.deepEqual(await rows(p2), want, `routes kept after ${bad}`);
    if (bad === '#v1.') await shot(p2, '07-bad-link');
    await p2.close();
  }
  await ctx.close();
});

test('a route named like HTML is shown as text, from a file and from a link', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await page.setInputFiles('[data-testid=route-upload]', path.join(FIX, 'inject.csv'));
  await page.waitForFunction((n) => document.querySelectorAll('[data-testid=ranking] > *').length === n, N0 + 1);
  assert.ok((await names(page)).includes(INJECT));
  assert.ok((await page.textContent('[data-testid=ranking]')).includes(INJECT));
  assert.equal(await page.locator('img').count(), 0);
  // rename a drawn route to the same text, share, open
  await drawByTable(page, 'Plain', [[1000, 50]]);
  await page.fill('#route-list li[data-route="Plain"] input.route-name', INJECT + '"\'><script>alert(2)</script>');
  await page.press('#route-list li[data-route="Plain"] input.route-name', 'Tab');
  await page.waitForFunction(() => [...document.querySelectorAll('[data-testid=ranking] > *')].some((e) => e.dataset.route.includes('<script>')));
  const url = await shareUrl(page);
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  const n = await names(fresh);
  assert.ok(n.includes(INJECT));
  assert.ok(n.includes(INJECT + '"\'><script>alert(2)</script>'));
  assert.equal(await fresh.locator('img').count(), 0);
  assert.equal(await fresh.locator('body script').count(), 0);
  await fresh.waitForTimeout(300);
  assert.deepEqual(dialogs, []);
  await shot(fresh, '08-injection');
  await ctx2.close();
  await ctx.close();
});

test('event mode walks through the default comparison', async () => {
  const ctx = await context();
  // a long interval: the kiosk loop (tests/e2e/event.test.mjs) does not move the slides here
  const page = await open(ctx, '?event-interval=600000#event');
  await page.waitForSelector('#event:not([hidden]) .event-title');
  await shot(page, '09-event-title');
  await page.keyboard.press('ArrowRight');
  await page.waitForSelector('.event-cards');
  for (const n of DEFAULT_ROUTES) assert.match(await page.textContent('#event-slide'), new RegExp(n));
  assert.match(await page.textContent('#event-slide h2'), /^For the Toyota Camry \(2018\)$/);
  await shot(page, '10-event-vehicle');
  const pos = await page.textContent('#event-pos');
  const total = Number(pos.split('/')[1]);
  // title; the Camry's routes and breakdown; the i3's and the Volt's routes; the cars compared
  assert.equal(total, 6);
  for (let i = 2; i < total; i++) await page.click('#event-next');
  assert.match(await page.textContent('#event-slide'), /Does the car change the answer\?/);
  assert.match(await page.textContent('#event-slide'), /Toyota Camry/);
  await shot(page, '11-event-summary');
  await page.keyboard.press('Escape');
  assert.equal(await page.isVisible('[data-testid=ranking]'), true);
  await ctx.close();
});

test('a phone-sized viewport works', async () => {
  const ctx = await browser.newContext({ viewport: { width: 390, height: 800 }, isMobile: true, hasTouch: true });
  const page = await ctx.newPage();
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  assert.equal((await names(page)).length, N0);
  await shot(page, '12-phone');
  await ctx.close();
});

test('a panic inside the model becomes a message, and a fresh module instance works', async () => {
  const ctx = await context();
  const page = await open(ctx);
  const r = await page.evaluate(async () => {
    const m = await import(new URL('pkg/ecoroute.js?panic-test', location.href).href);
    await m.default();
    let trapped = false;
    let msg = null;
    try { m.self_test_panic(); } catch (e) { trapped = e instanceof WebAssembly.RuntimeError; msg = m.last_panic(); }
    const fresh = await import(new URL('pkg/ecoroute.js?after-panic', location.href).href);
    await fresh.default();
    const p = (await (await fetch(new URL('presets/all.json', location.href))).json()).presets.find((x) => x.file === 'presets/camaro-bev.json');
    return { trapped, msg, preset: JSON.parse(fresh.preset_info(p.file, p.text)).id, freshPanic: fresh.last_panic() ?? null };
  });
  assert.ok(r.trapped, 'the panic should trap');
  assert.match(r.msg, /^internal error in the model: self-test panic \(on purpose\) \(at crates\/wasm-route\/src\/lib\.rs:\d+\)$/);
  assert.equal(r.preset, 'camaro-bev');
  assert.equal(r.freshPanic, null);
  // The page itself still works after the trapped instance.
  assert.ok((await names(page)).length >= 2);
  await ctx.close();
});

// ---------------------------------------------------------------- the diagnosis view

const TRIP = path.join(FIX, 'i3-udds-heater-2500w.csv'); // ecoroute synth i3-2014, UDDS, accessory_power=2500 W, seed 3, reduced to 1 Hz
// The same car without any effect on HWFET (ecoroute synth i3-2014, seed 5, reduced to 1 Hz): the
// model is calibrated on it first, as docs/diagnosis.md does (uncalibrated, the thesis' i3 model
// is 57 % above this car, which buries a 2.5 kW heater).
const CALIB = path.join(FIX, 'i3-hwfet-calibration.csv');
// A second trip of that car without any effect, on the thesis' Town 1 (ecoroute synth i3-2014, seed 11,
// reduced to 1 Hz): chosen together with CALIB, the two are joined and calibrated on together.
const CALIB_TOWN = path.join(FIX, 'i3-town1-calibration.csv');
const NO_ENERGY = path.join(FIX, 'measured-no-energy.csv');
// Logs with the motor torque, as the TU Munich i3 logs have it: `ecoroute synth --torque` i3-2014, Town 1
// with accessory_power=2500 (seed 21) and HWFET without an effect (seed 22), reduced to 1 Hz (fixtures/to1hz.py).
const TORQUE_TRIP = path.join(FIX, 'i3-town1-heater-2500w-torque.csv');
const TORQUE_CALIB = path.join(FIX, 'i3-hwfet-calibration-torque.csv');
// Conventional logs with the engine speed, as an OBD logger reads it: `ecoroute synth --engine-speed`
// camry-2018, Town 1 with accessory_power=2500 (seed 31) and UDDS without an effect (seed 32), 1 Hz as written.
const RPM_TRIP = path.join(FIX, 'camry-town1-heater-2500w-engine-speed.csv');
const RPM_CALIB = path.join(FIX, 'camry-udds-calibration-engine-speed.csv');
// A PHEV's log with fuel and battery power: the camaro-phev's own US06 with a 2 kW load, logged at the
// cycle's seconds (cargo run --release -p ecoroute-lab --example phev_own_trips, PRESETS=camaro-phev HZ=1 WRITE_DIR=…).
const PHEV_TRIP = path.join(FIX, 'camaro-phev-us06-load-2000w.csv');
// ecoroute synth i3-2014, Bypass 1 (steady 45 mph), rolling_resistance=1.3, seed 11, reduced to 1 Hz:
// at one steady speed extra tyre drag and a headwind are the same constant force. (Seed 7 tied until
// the model drove at the logged ambient; then headwind scored 6 % better than rolling resistance, just
// outside the 5 % tie band. Seed 11 is the first from 8 on whose trip ties again; 8–10 are called
// rolling_resistance without a tie, 12 with headwind as its tie.)
// TRIP, CALIB and CALIB_TOWN were written before the generator's road load followed the ambient
// temperature: `ecoroute synth` now writes slightly other numbers for their seeds.
const STEADY_TYRES = path.join(FIX, 'i3-bypass1-tyres-1.3.csv');
// The heater trip split as two devices log it (tests/fixtures/pair/make_pair.py): a battery log with
// ISO 8601 times and no speed or elevation, and a phone's GPX track of the same trip.
const PAIR_LOG = path.join(ROOT, 'tests/fixtures/pair/i3-udds-heater-log.csv');
const PAIR_TRACK = path.join(ROOT, 'tests/fixtures/pair/i3-udds-heater-track.gpx');
const LEAF_TABLE = path.join(ROOT, 'routes/measured/thesis/leaf-2013-tables-4-1-4-2.csv');

const diagDone = (page) => page.waitForSelector('[data-testid=diagnosis][data-state=done]');
const percent = (t) => Number(t.replace(/[−–]/g, '-').replace(/[^0-9.+-]/g, ''));
const verdictName = (page) => page.textContent('[data-testid=diagnosis-verdict] .verdict-name');
/** Every `magnitude ± uncertainty W…` shown in the candidates table, as numbers. */
const wattMagnitudes = async (page) => [...(await page.textContent('[data-testid=candidates]')).matchAll(/(-?[\d,]+(?:\.\d+)?) ± [\d,.]+ W\b/g)].map((m) => number(m[1]));

/** The watts of `accessory_power` in a verdict's "Fitted:" text. */
const fittedWatts = (text) => number(text.match(/accessory_power (-?[\d,]+(?:\.\d+)?)/)[1]);

/** The i3's heater trip calibrated on its HWFET drive, in the diagnosis view: a heater found. */
async function diagnoseHeaterTrip(page) {
  await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
  await page.click('[data-testid=tab-diagnose]');
  await page.setInputFiles('[data-testid=calibrate-upload]', CALIB);
  await page.setInputFiles('[data-testid=measured-upload]', TRIP);
  await diagDone(page);
  assert.equal(await verdictName(page), 'accessory_power');
}

/** A fresh page opened from a share link, its diagnosis done without an error and naming `verdict`. */
async function diagnosisFromLink(link, verdict) {
  const ctx = await context();
  const fresh = await open(ctx, link.slice(server.url.length));
  await diagDone(fresh);
  assert.equal(await errorText(fresh), '');
  assert.equal(await verdictName(fresh), verdict);
  return { ctx, fresh };
}

async function diagnoseUpload(page, vehicle, file, calibration) {
  await page.selectOption('[data-testid=vehicle-select]', vehicle);
  await page.click('[data-testid=tab-diagnose]');
  if (calibration) {
    await page.setInputFiles('[data-testid=calibrate-upload]', calibration);
    // Several files are joined by the model first (its module loads on demand).
    await page.waitForSelector('#diag-calibrate-name .file-name');
  }
  await page.setInputFiles('[data-testid=measured-upload]', file);
  await diagDone(page);
}


test('diagnose a measured trip: the verdict, the gap closed, where and the candidates', async (t) => {
  const before = foreign.length;
  const ctx = await context();
  const page = await open(ctx);
  await page.waitForSelector('[data-testid=ranking] > *');
  const routes = await names(page);
  await diagnoseUpload(page, 'i3-2014', TRIP, CALIB);
  assert.equal(await errorText(page), '');
  const tripVerdict = await verdictName(page);
  const verdictText = await page.textContent('[data-testid=diagnosis-verdict]');
  t.diagnostic(verdictText);
  const gapBefore = percent(await page.textContent('[data-testid=gap-before]'));
  const gapAfter = percent(await page.textContent('[data-testid=gap-after]'));
  const watts = await wattMagnitudes(page);
  t.diagnostic(`gap ${gapBefore} % -> ${gapAfter} %; W magnitudes in the candidates: ${watts.join(', ')}`);
  await shot(page, '13-diagnosis');
  await page.screenshot({ path: '/tmp/diag-desktop.png', fullPage: true });
  // the same view at phone width
  await page.setViewportSize({ width: 390, height: 800 });
  await page.screenshot({ path: '/tmp/diag-phone.png', fullPage: true });
  const phoneWidth = await page.evaluate(() => document.documentElement.scrollWidth);
  await page.setViewportSize({ width: 1280, height: 900 });
  assert.equal(phoneWidth, 390, 'no horizontal scrolling of the page at phone width');
  assert.ok(Math.abs(gapAfter) < Math.abs(gapBefore), `gap ${gapBefore} -> ${gapAfter}`);
  const groups = await page.$$eval('[data-testid=where] tbody tr[data-group]', (trs) => trs.map((tr) => tr.dataset.group));
  assert.ok(groups.length >= 5, `${groups.length} where rows`);
  for (const g of ['regime', 'speed', 'distance']) assert.ok(groups.includes(g), `group ${g}`);
  assert.ok(await page.locator('[data-testid=candidates] tbody tr').count() >= 2);
  // the chosen candidate's held-out consistency is a number, and a clear one
  const z = number(await page.textContent('[data-testid=candidates] tr.chosen td[data-label="Consistency (z)"]'));
  t.diagnostic(`verdict's consistency z = ${z}`);
  assert.ok(Number.isFinite(z) && z > 2, `z ${z}`);
  assert.equal(await page.locator('[data-testid=diagnosis] svg.chart').count(), 2, 'the cumulative energy and the per-window gap');
  // the route comparison is untouched (the same routes; the i3 ranks them its own way)
  await page.click('[data-testid=tab-compare]');
  assert.deepEqual((await names(page)).sort(), [...routes].sort());
  await page.click('[data-testid=tab-diagnose]');
  const tripLink = await shareUrl(page);
  t.diagnostic(`share link with the fixture's diagnosis (i3-2014, ${N0} bundled routes): ${tripLink.length} characters`);
  assert.ok(tripLink.length <= 16384);
  assert.match(await page.textContent('[data-testid=diag-link-info]'), /1 Hz copy/);
  assert.deepEqual(foreign.slice(before), []);
  await ctx.close();
  // what the model found (the fixture injects a 2500 W accessory load)
  assert.ok(verdictText.includes(`Verdict: ${tripVerdict} `), verdictText);
  assert.equal(tripVerdict, 'accessory_power');
  assert.ok(watts.some((w) => w >= 2000 && w <= 3000), `a magnitude between 2000 and 3000 W among ${watts.join(', ')}`);
});

test('a battery log and the GPX track of the same trip, chosen together, are diagnosed as one trip and shared', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  await page.waitForSelector('[data-testid=ranking] > *');
  await diagnoseUpload(page, 'i3-2014', [PAIR_TRACK, PAIR_LOG], CALIB);
  assert.equal(await errorText(page), '');
  assert.match(await page.textContent('#diag-measured-name'), /i3-udds-heater-log\.csv \+ i3-udds-heater-track\.gpx/);
  const verdict = await verdictName(page);
  const watts = await wattMagnitudes(page);
  const notes = await page.textContent('[data-testid=diagnosis]');
  t.diagnostic(`verdict ${verdict}; W magnitudes ${watts.join(', ')}`);
  await shot(page, '17-diagnosis-log-and-track');
  assert.equal(verdict, 'accessory_power');
  assert.ok(watts.some((w) => w >= 2250 && w <= 2750), `the 2500 W heater among ${watts.join(', ')}`);
  assert.match(notes, /aligned by their clocks/);
  assert.match(notes, /speed from the track/);
  // The report downloads as the CLI's --json prints it; the trip as its 1 Hz copy.
  const [report] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid=diag-download-report]')]);
  const json = JSON.parse(fs.readFileSync(await report.path(), 'utf8'));
  assert.equal(report.suggestedFilename(), 'i3-udds-heater-log-diagnosis.json');
  assert.equal(json.verdict, 'accessory_power');
  for (const k of ['measured_kj', 'simulated_kj', 'gap_before_pct', 'gap_after_pct', 'where', 'effects', 'verdict_ties', 'noise_band_pct']) assert.ok(k in json, `report key ${k}`);
  const [trip] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid=diag-download-trip]')]);
  const csv = fs.readFileSync(await trip.path(), 'utf8');
  assert.match(csv, /^# name: battery log paired with a phone track\ntime_s,speed_mps,grade_pct,battery_power_kw,ambient_c\n0,/);
  assert.ok(csv.trim().split('\n').length > 1300, `${csv.split('\n').length} lines`);
  // The link carries the paired trip's 1 Hz copy: a fresh page gets the same verdict.
  const link = await shareUrl(page);
  await ctx.close();
  const ctx2 = await context();
  const fresh = await open(ctx2, link.slice(server.url.length));
  await diagDone(fresh);
  assert.equal(await verdictName(fresh), 'accessory_power');
  // A GPX track alone is refused with what to do, naming the file.
  await fresh.setInputFiles('[data-testid=measured-upload]', PAIR_TRACK);
  await fresh.waitForFunction(() => /this is a GPX track, not a CSV log/.test(document.body.textContent));
  assert.match(await fresh.textContent('body'), /i3-udds-heater-track\.gpx: line 1: this is a GPX track/);
  await ctx2.close();
});

test('a log with the motor torque: the gap split at the shaft, the heater behind it, kept through the link', async (t) => {
  const ctx0 = await context();
  const page = await open(ctx0);
  await page.waitForSelector('[data-testid=ranking] > *');
  await diagnoseUpload(page, 'i3-2014', TORQUE_TRIP, TORQUE_CALIB);
  assert.equal(await errorText(page), '');
  assert.equal(await verdictName(page), 'accessory_power');
  const fitted = await page.textContent('[data-testid=verdict-fitted]');
  t.diagnostic(fitted);
  const w = fittedWatts(fitted);
  assert.ok(Math.abs(w - 2500) <= 0.05 * 2500, `${w} W behind the shaft (2500 W injected)`);
  const split = page.locator('[data-testid=shaft]');
  assert.equal(await split.locator('tr[data-side]').count(), 2);
  const side = (name) => split.locator(`tr[data-side=${name}] .side-verdict`).textContent();
  assert.equal(await side('powertrain'), 'accessory_power');
  // the split's own calibration is shown with the calibration
  assert.match(await page.textContent('[data-testid=calibration-shaft]'), /motor_efficiency .* accessory_power/);
  // the sides' candidates open; each lists only what acts on its side (a
  // road effect acts behind the shaft too, as road energy the torque missed)
  await split.locator('details.shaft-side summary').nth(0).click();
  await split.locator('details.shaft-side summary').nth(1).click();
  const listed = (k) => split.locator('details.shaft-side').nth(k).locator('[data-testid=candidates] tbody tr').evaluateAll((trs) => trs.map((tr) => tr.dataset.effect));
  const road = await listed(0);
  const behind = await listed(1);
  t.diagnostic(`road side: ${road.join(', ')}; powertrain side: ${behind.join(', ')}`);
  assert.ok(road.length >= 2 && !road.includes('accessory_power'), road.join(', '));
  assert.equal(behind[0], 'accessory_power');
  assert.ok(!behind.includes('motor_efficiency'), `a calibration constant is not offered: ${behind.join(', ')}`);
  await shot(page, '17-diagnosis-shaft-split');
  const link = await shareUrl(page);
  t.diagnostic(`link with the torque: ${link.length} characters`);
  assert.ok(link.length <= 16384);
  await ctx0.close();
  // a fresh page from the link: the 1 Hz copy keeps the torque, so the split is there again
  const { ctx, fresh } = await diagnosisFromLink(link, 'accessory_power');
  assert.equal(await fresh.locator('[data-testid=shaft] tr[data-side]').count(), 2);
  assert.equal(await fresh.locator('[data-testid=shaft] tr[data-side=powertrain] .side-verdict').textContent(), 'accessory_power');
  // the same log as its own way back: the road sides at the shaft are fitted together too
  await fresh.setInputFiles('[data-testid=validate-upload]', TORQUE_TRIP);
  await fresh.waitForSelector('[data-testid=validation-carry]');
  await fresh.check('[data-testid=validate-way-back]');
  await fresh.waitForSelector('[data-testid=validation-out-and-back-shaft]');
  await diagDone(fresh);
  assert.equal(await errorText(fresh), '');
  const atShaft = await fresh.textContent('[data-testid=validation-out-and-back-shaft]');
  t.diagnostic(atShaft);
  assert.match(atShaft, /^Out and back at the motor shaft \(the logged torque\): Fitted together/);
  assert.doesNotMatch(atShaft, /trips say headwind/);
  await ctx.close();
});

test("a PHEV's fuel and battery are diagnosed as fuel-equivalent energy, by hybrid mode, and kept through the link", async (t) => {
  const ctx0 = await context();
  const page = await open(ctx0);
  await page.waitForSelector('[data-testid=ranking] > *');
  await diagnoseUpload(page, 'camaro-phev', PHEV_TRIP);
  assert.equal(await errorText(page), '');
  assert.equal(await verdictName(page), 'accessory_power');
  const w = fittedWatts(await page.textContent('[data-testid=verdict-fitted]'));
  // The CLI fits 1,989 W on this file (2,000 W put in).
  assert.ok(Math.abs(w - 2000) <= 0.1 * 2000, `${w} W (2000 W put in)`);
  assert.match(await page.textContent('#diagnosis'), /fuel-equivalent energy \(fuel \+ 3 × battery\)/);
  assert.match(await page.textContent('.diag-notes'), /compared as fuel-equivalent energy, fuel \+ 3 × battery terminal energy/);
  // the gap by the thesis' hybrid modes
  assert.match(await page.textContent('[data-testid=where]'), /Hybrid mode.*CD \(the battery alone\).*Engine Efficiency/);
  await shot(page, '22-diagnosis-phev');
  const link = await shareUrl(page);
  t.diagnostic(`PHEV link: ${link.length} characters`);
  await ctx0.close();
  const { ctx, fresh } = await diagnosisFromLink(link, 'accessory_power');
  const w2 = fittedWatts(await fresh.textContent('[data-testid=verdict-fitted]'));
  assert.ok(Math.abs(w2 - w) <= 0.05 * w, `${w2} W from the link, ${w} W from the file`);
  await ctx.close();
});

test("a log with the engine speed: the model's engine runs at it, the heater is found, kept through the link", async (t) => {
  const ctx0 = await context();
  const page = await open(ctx0);
  await page.waitForSelector('[data-testid=ranking] > *');
  await diagnoseUpload(page, 'camry-2018', RPM_TRIP, RPM_CALIB);
  assert.equal(await errorText(page), '');
  assert.equal(await verdictName(page), 'accessory_power');
  const fitted = await page.textContent('[data-testid=verdict-fitted]');
  t.diagnostic(fitted);
  const w = fittedWatts(fitted);
  // The CLI fits 2,745 W on these two files (2,855 W with the column cut off).
  assert.ok(Math.abs(w - 2500) <= 0.2 * 2500, `${w} W (2500 W injected)`);
  const usedNote = /the log's engine speed is used/;
  assert.match(await page.textContent('.diag-notes'), usedNote);
  assert.match(await page.textContent('[data-testid=calibration-notes]'), usedNote);
  await shot(page, '18-diagnosis-engine-speed');
  const link = await shareUrl(page);
  t.diagnostic(`link with the engine speed: ${link.length} characters`);
  assert.ok(link.length <= 16384);
  await ctx0.close();
  // a fresh page from the link: the 1 Hz copy keeps the engine speed
  const { ctx, fresh } = await diagnosisFromLink(link, 'accessory_power');
  assert.match(await fresh.textContent('.diag-notes'), usedNote);
  const w2 = fittedWatts(await fresh.textContent('[data-testid=verdict-fitted]'));
  assert.ok(Math.abs(w2 - w) <= 0.03 * w, `${w2} W from the link, ${w} W from the files`);
  await ctx.close();
});

test('a trip that cannot tell two effects apart says so: the tie is marked in the candidates', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  await page.waitForSelector('[data-testid=ranking] > *');
  await diagnoseUpload(page, 'i3-2014', STEADY_TYRES, CALIB);
  assert.equal(await errorText(page), '');
  const verdict = await verdictName(page);
  const reason = await page.textContent('.verdict-reason');
  t.diagnostic(`verdict ${verdict}; ${reason}`);
  const tied = await page.$$eval('[data-testid=candidates] tbody tr', (trs) => trs.filter((tr) => tr.querySelector('[data-testid=tie]')).map((tr) => tr.dataset.effect));
  await shot(page, '16-diagnosis-tie');
  assert.ok(tied.length >= 1, 'a candidate is marked as a tie');
  assert.match(reason, /hard to tell apart/);
  assert.match(await page.textContent('[data-testid=diagnosis-verdict]'), /cannot tell it apart from/);
  for (const e of tied) assert.ok(reason.includes(e), `the tie ${e} is named in the reason`);
  // the injected tyres are either the verdict or marked as its tie
  assert.ok(verdict === 'rolling_resistance' || tied.includes('rolling_resistance'), `verdict ${verdict}, ties ${tied.join(', ')}`);
  // a headwind among them: the verdict says which trip would tell them apart
  const named = [verdict, ...tied];
  const windAndCar = named.includes('headwind') && (named.includes('rolling_resistance') || named.includes('aero_drag'));
  assert.equal(/driven the other way/.test(await page.textContent('[data-testid=diagnosis-verdict]')), windAndCar, `named ${named.join(', ')}`);
  // the same log as the trip to validate on: the tyres carry over, and with
  // a headwind named the way back is also tried with it turned round
  await page.setInputFiles('[data-testid=validate-upload]', STEADY_TYRES);
  await page.waitForSelector('[data-testid=validation-carry]');
  await diagDone(page);
  const carry = await page.textContent('[data-testid=validation-carry]');
  t.diagnostic(`validation: ${carry}`);
  await page.locator('[data-testid=validation-carry]').scrollIntoViewIfNeeded();
  await shot(page, '16b-diagnosis-tie-validated');
  assert.match(carry, /^The effect carries over/);
  assert.equal(/turned round on the second/.test(carry), named.includes('headwind'), carry);
  // marked as the way back, the two are fitted together as one road out and
  // back (one tyre factor for both, a wind turning round): the same tyres
  // log both ways names the tyres, whatever the one trip tied them with
  assert.equal(await page.$('[data-testid=validation-out-and-back]'), null, 'not fitted together until marked as the way back');
  await page.check('[data-testid=validate-way-back]');
  await page.waitForSelector('[data-testid=validation-out-and-back]');
  await diagDone(page);
  assert.equal(await errorText(page), '');
  const oab = await page.textContent('[data-testid=validation-out-and-back]');
  t.diagnostic(`out and back: ${oab}`);
  assert.match(oab, /^Out and back: Fitted together as one road out and back/);
  assert.match(oab, /trips say rolling_resistance 1\.[234]\d* ± /, oab);
  // and the verdict says so next to the one trip's
  const line = await page.textContent('[data-testid=verdict-way-back]');
  assert.match(line, /^With the way back: rolling_resistance \(rolling_resistance 1\.\d+ ± [\d.]+ × c_rr\) — the two trips (agree|together name)/, line);
  assert.equal(/agree/.test(line), verdict === 'rolling_resistance', line);
  await page.locator('[data-testid=validation-out-and-back]').scrollIntoViewIfNeeded();
  await shot(page, '16c-diagnosis-out-and-back');
  // a reload keeps the mark (this link is too long for the three trips;
  // the link's own carrying of it is tested with the short trips below)
  await shareUrl(page);
  await page.reload();
  await diagDone(page);
  assert.equal(await errorText(page), '');
  assert.ok(await page.isChecked('[data-testid=validate-way-back]'));
  // (from the 1 Hz copies this browser keeps: the same verdict, the numbers close)
  assert.match(await page.textContent('[data-testid=validation-out-and-back]'), /trips say rolling_resistance 1\.[234]\d* ± /);
  // unmarked again: back to the validation alone
  await page.uncheck('[data-testid=validate-way-back]');
  await page.waitForSelector('[data-testid=validation-out-and-back]', { state: 'detached' });
  await diagDone(page);
  assert.match(await page.textContent('[data-testid=validation-carry]'), /^The effect carries over/);
  await ctx.close();
});

test('the diagnosis share link opens in a fresh page with the same verdict, and survives a reload', async (t) => {
  const ctx0 = await context();
  const first = await open(ctx0);
  await diagnoseUpload(first, 'i3-2014', TRIP, CALIB);
  const tripVerdict = await verdictName(first);
  const tripLink = await shareUrl(first);
  await ctx0.close();
  const ctx = await context();
  const page = await open(ctx, tripLink.slice(server.url.length));
  await diagDone(page);
  assert.equal(await page.getAttribute('#main', 'data-view'), 'diagnose');
  assert.equal(await page.inputValue('[data-testid=vehicle-select]'), 'i3-2014');
  assert.match(await page.textContent('[data-testid=diagnosis]'), /from the 1 Hz copy in the link/);
  const linkVerdict = await verdictName(page);
  t.diagnostic(`from the upload: ${tripVerdict}; from the 1 Hz copy in the link: ${await page.textContent('[data-testid=diagnosis-verdict]')}`);
  assert.equal(await errorText(page), '');
  // sharing it again gives the same link (the compact copy is kept as it came)
  assert.equal(await shareUrl(page), tripLink);
  await shot(page, '14-diagnosis-from-link');
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  await diagDone(page);
  assert.match(await page.textContent('[data-testid=diagnosis]'), /from the 1 Hz copy saved in this browser/);
  assert.equal(await verdictName(page), linkVerdict, 'the same copy, the same verdict');
  await ctx.close();
  assert.equal(linkVerdict, tripVerdict, 'the verdict from the link is the one of the upload');
});

test('a measured trip without an energy channel: a message naming the file, the page keeps working', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await page.waitForSelector('[data-testid=ranking] > *');
  const want = await rows(page);
  await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
  const ranked = await rows(page);
  await page.click('[data-testid=tab-diagnose]');
  await page.setInputFiles('[data-testid=measured-upload]', NO_ENERGY);
  await page.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0);
  const msg = await errorText(page);
  assert.match(msg, /measured-no-energy\.csv/);
  assert.match(msg, /energy channel/);
  assert.equal(await page.getAttribute('[data-testid=diagnosis]', 'data-state'), 'empty');
  await shot(page, '15-diagnosis-bad-file');
  // routes and vehicle kept; the comparison still ranks, also after another change
  await page.click('[data-testid=tab-compare]');
  assert.equal(await page.inputValue('[data-testid=vehicle-select]'), 'i3-2014');
  assert.deepEqual(await rows(page), ranked);
  assert.equal(want.length, ranked.length);
  await page.setInputFiles('[data-testid=route-upload]', path.join(FIX, 'errand.csv'));
  await page.waitForSelector('[data-testid=ranking] > [data-route="Errand loop"]');
  assert.equal((await names(page)).length, N0 + 1);
  assert.equal(await errorText(page), '');
  // and the view still diagnoses a good file
  await page.click('[data-testid=tab-diagnose]');
  await page.setInputFiles('[data-testid=measured-upload]', TRIP);
  await diagDone(page);
  assert.equal(await errorText(page), '');
  // a bad file now leaves that diagnosis as it was
  const verdict = await verdictName(page);
  await page.setInputFiles('[data-testid=measured-upload]', NO_ENERGY);
  await page.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0);
  assert.equal(await verdictName(page), verdict);
  assert.match(await page.textContent('#diag-measured-name'), /i3-udds-heater-2500w\.csv/);
  await ctx.close();
});

test('a trip and a file named like HTML are shown as text and nothing runs', async () => {
  const text = fs.readFileSync(TRIP, 'utf8').replace(/^# name: .*$/m, `# name: ${INJECT}`);
  const file = { name: `${INJECT}.csv`, mimeType: 'text/csv', buffer: Buffer.from(text) };
  const ctx = await context();
  const page = await open(ctx);
  await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
  await page.click('[data-testid=tab-diagnose]');
  await page.setInputFiles('[data-testid=measured-upload]', file);
  await diagDone(page);
  const shown = await page.textContent('[data-testid=diagnosis]');
  assert.ok(shown.includes(INJECT), 'the trip name as text');
  assert.ok((await page.textContent('#diag-measured-name')).includes(`${INJECT}.csv`), 'the file name as text');
  assert.equal(await page.locator('img').count(), 0);
  // the same from a link
  const url = await shareUrl(page);
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  await diagDone(fresh);
  assert.ok((await fresh.textContent('[data-testid=diagnosis]')).includes(INJECT));
  assert.equal(await fresh.locator('img').count(), 0);
  // a bad file with such a name: the message shows it as text
  await fresh.setInputFiles('[data-testid=measured-upload]', { name: `${INJECT}.csv`, mimeType: 'text/csv', buffer: fs.readFileSync(NO_ENERGY) });
  await fresh.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0);
  assert.ok((await errorText(fresh)).includes(`${INJECT}.csv`));
  assert.equal(await fresh.locator('img').count(), 0);
  await fresh.waitForTimeout(300);
  assert.deepEqual(dialogs, []);
  await ctx2.close();
  await ctx.close();
});

test('calibration and validation trips: shown, carried by the link, re-run when the vehicle changes', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  await diagnoseUpload(page, 'i3-2014', TRIP);
  await page.setInputFiles('[data-testid=calibrate-upload]', TRIP);
  await page.waitForSelector('[data-testid=calibration]');
  await page.setInputFiles('[data-testid=validate-upload]', TRIP);
  await page.waitForSelector('[data-testid=validation]');
  await diagDone(page);
  assert.equal(await errorText(page), '');
  assert.match(await page.textContent('[data-testid=calibration]'), /Calibrated first on/);
  // each part of the trip says how much of its model energy is the calibration's discrepancy term
  const termTitles = await page.locator('[data-testid=where] td[title]').evaluateAll((els) => els.map((e) => e.title));
  assert.ok(termTitles.length > 0 && termTitles.every((s) => /^of which the calibration’s discrepancy term: -?[\d,]+ kJ$/.test(s)), termTitles.join(' | '));
  assert.match(await page.textContent('[data-testid=validation]'), /Validated on/);
  assert.match(await page.textContent('[data-testid=validation]'), /By regime \(kJ\): .*cruise -?[\d,]+ → -?[\d,]+/);
  // what the second trip says of the effect, read against its noise band
  const carry = await page.textContent('[data-testid=validation-carry]');
  t.diagnostic(`validation: ${carry}`);
  assert.match(carry, /noise band ±[\d.]+ %/);
  const url = await shareUrl(page);
  t.diagnostic(`link with the measured, calibration and validation trips: ${url.length} characters`);
  assert.match(await page.textContent('[data-testid=diag-link-info]'), /calibration trip and the validation trip/);
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  await diagDone(fresh);
  assert.ok(await fresh.locator('[data-testid=calibration]').count());
  assert.ok(await fresh.locator('[data-testid=validation]').count());
  assert.equal(await fresh.textContent('[data-testid=validation-carry]'), carry);
  assert.equal(await errorText(fresh), '');
  assert.equal(await fresh.isChecked('[data-testid=validate-way-back]'), false);
  await ctx2.close();
  // marked as the way back, the link carries the mark and the pair's fit
  await page.check('[data-testid=validate-way-back]');
  await page.waitForSelector('[data-testid=validation-out-and-back]');
  await diagDone(page);
  const oab = await page.textContent('[data-testid=validation-out-and-back]');
  // (the link is rewritten when the page's state is saved: wait for it)
  await page.waitForFunction((old) => document.querySelector('[data-testid=share-url]').value !== old, url);
  const backUrl = await page.inputValue('[data-testid=share-url]');
  const ctx3 = await context();
  const fresh3 = await open(ctx3, backUrl.slice(server.url.length));
  await diagDone(fresh3);
  assert.equal(await errorText(fresh3), '');
  assert.ok(await fresh3.isChecked('[data-testid=validate-way-back]'));
  assert.equal(await fresh3.textContent('[data-testid=validation-out-and-back]'), oab);
  await ctx3.close();
  // another vehicle: the diagnosis re-runs for it
  await page.selectOption('[data-testid=vehicle-select]', 'leaf-2013');
  await page.waitForFunction(() => document.querySelector('[data-testid=diagnosis]').dataset.state === 'done' && /Nissan Leaf/.test(document.querySelector('[data-testid=diagnosis]').textContent));
  assert.ok(await page.locator('[data-testid=calibration]').count());
  assert.equal(await errorText(page), '');
  await ctx.close();
});

test('several calibration trips chosen together are joined and calibrated on; the link carries them', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  await diagnoseUpload(page, 'i3-2014', TRIP, [CALIB, CALIB_TOWN]);
  assert.equal(await errorText(page), '');
  assert.match(await page.textContent('#diag-calibrate-name'), /i3-hwfet-calibration\.csv \+ i3-town1-calibration\.csv/);
  const cal = await page.textContent('[data-testid=calibration]');
  t.diagnostic(cal);
  assert.match(cal, /HWFET.* \+ .*Town 1/);
  assert.match(await page.textContent('[data-testid=calibration-notes]'), /2 trips joined end to end, 1 s apart/);
  assert.equal(await verdictName(page), 'accessory_power');
  const watts = await wattMagnitudes(page);
  assert.ok(watts.some((w) => w >= 2375 && w <= 2625), `the 2500 W heater within 5 % among ${watts.join(', ')}`);
  await shot(page, '21-diagnosis-joined-calibration');
  // The joined calibration travels in the link as one trip and gives the same verdict in a fresh page.
  const url = await shareUrl(page);
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  await diagDone(fresh);
  assert.equal(await errorText(fresh), '');
  assert.match(await fresh.textContent('[data-testid=calibration]'), /HWFET.* \+ .*Town 1/);
  assert.equal(await verdictName(fresh), 'accessory_power');
  await ctx2.close();
  // Or one at a time: the second trip added to the first gives the same calibration.
  await page.click('[data-testid=calibrate-upload] ~ .diag-file-name button[aria-label^=Remove]');
  await diagDone(page);
  await page.setInputFiles('[data-testid=calibrate-upload]', CALIB);
  await page.waitForSelector('[data-testid=calibration]');
  await diagDone(page);
  await page.setInputFiles('[data-testid=calibrate-add-upload]', CALIB_TOWN);
  await page.waitForFunction(() => /i3-town1-calibration\.csv/.test(document.querySelector('#diag-calibrate-name').textContent));
  await diagDone(page);
  assert.match(await page.textContent('#diag-calibrate-name'), /i3-hwfet-calibration\.csv \+ i3-town1-calibration\.csv/);
  assert.equal(await page.textContent('[data-testid=calibration]'), cal, 'the same calibration as both chosen together');
  // Several files for the measured trip are refused with what to choose instead; the diagnosis stays.
  await page.setInputFiles('[data-testid=measured-upload]', [CALIB, CALIB_TOWN, TRIP]);
  await page.waitForFunction(() => /3 files chosen: choose one trip file, or a log and its GPX track/.test(document.querySelector('[data-testid=error]').textContent));
  assert.equal(await verdictName(page), 'accessory_power');
  // A track among several calibration trips: which log it belongs to is unclear.
  await page.setInputFiles('[data-testid=calibrate-upload]', [CALIB, CALIB_TOWN, PAIR_TRACK]);
  await page.waitForFunction(() => /3 files chosen: choose trip files of the same car/.test(document.querySelector('[data-testid=error]').textContent));
  await ctx.close();
});

test('a calibration too long for the link goes in as its fitted constants: the link opens calibrated, with the sender\'s verdict', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  // Three calibration trips of the car without an effect, joined: their 1 Hz copy would take the link past 16 KB.
  await diagnoseUpload(page, 'i3-2014', TRIP, [CALIB, CALIB_TOWN, TORQUE_CALIB]);
  assert.equal(await errorText(page), '');
  assert.equal(await verdictName(page), 'accessory_power');
  const fitted = await page.textContent('[data-testid=verdict-fitted]');
  const cal = await page.textContent('[data-testid=calibration]');
  await page.waitForFunction(() => /fitted constants/.test(document.querySelector('[data-testid=diag-link-info]')?.textContent || ''));
  const info = await page.textContent('[data-testid=diag-link-info]');
  t.diagnostic(info);
  assert.match(info, /with the calibration’s fitted constants \(it opens calibrated as here\), but not the calibration trip itself: with it it would be [\d,]+ characters, more than 16 KB/);
  const url = await shareUrl(page);
  assert.ok(url.length <= 16 * 1024, `${url.length} characters`);
  t.diagnostic(`link with the calibration's constants: ${url.length} characters`);
  // A fresh page: the same calibration and verdict, without the calibration trip.
  const { ctx: ctx2, fresh } = await diagnosisFromLink(url, 'accessory_power');
  assert.equal(await fresh.textContent('[data-testid=calibration]'), cal, 'the calibration as the sender saw it');
  assert.equal(await fresh.textContent('[data-testid=verdict-fitted]'), fitted, 'the same fit (the fixture is 1 Hz already)');
  assert.match(await fresh.textContent('#diag-calibrate-name'), /i3-hwfet-calibration\.csv \+ .*\(its fitted constants only, from the link: upload the trip to add trips to it or to calibrate another vehicle\)/);
  assert.equal(await fresh.locator('[data-testid=calibrate-add]').count(), 0, 'no trip to add to');
  await shot(fresh, '23-diagnosis-calibration-constants-from-link');
  // The constants are the i3's: for another vehicle they are refused by name, and the trip stays for it.
  await fresh.selectOption('[data-testid=vehicle-select]', 'leaf-2013');
  await fresh.waitForSelector('[data-testid=diagnosis][data-state=error]');
  assert.match(await errorText(fresh), /fitted constants\).*was made for another vehicle/);
  await fresh.selectOption('[data-testid=vehicle-select]', 'i3-2014');
  await diagDone(fresh);
  assert.equal(await verdictName(fresh), 'accessory_power');
  assert.equal(await fresh.textContent('[data-testid=verdict-fitted]'), fitted);
  // Sharing again from the fresh page keeps the constants.
  const again = await shareUrl(fresh);
  const { ctx: ctx3, fresh: third } = await diagnosisFromLink(again, 'accessory_power');
  assert.equal(await third.textContent('[data-testid=calibration]'), cal);
  await ctx3.close();
  await ctx2.close();
  await ctx.close();
});

test('a component measurement table is diagnosed row by row and shared as its text', async () => {
  const ctx = await context();
  const page = await open(ctx);
  await diagnoseUpload(page, 'leaf-2013', LEAF_TABLE);
  assert.equal(await errorText(page), '');
  assert.ok(await page.locator('[data-testid=rows] tbody tr').count() >= 10);
  assert.equal(await page.locator('[data-testid=diagnosis] svg.chart').count(), 0);
  const verdict = await verdictName(page);
  const url = await shareUrl(page);
  const ctx2 = await context();
  const fresh = await open(ctx2, url.slice(server.url.length));
  await diagDone(fresh);
  assert.equal(await verdictName(fresh), verdict);
  await ctx2.close();
  await ctx.close();
});

test('a damaged diagnosis part of a link: a clear message, the comparison kept', async () => {
  const link = (w) => '#v1.' + zlib.deflateRawSync(Buffer.from(JSON.stringify(w))).toString('base64url');
  const base = { r: [{ k: 'b', f: 'town1.csv', n: 'Town 1' }], veh: { p: 'i3-2014', o: {} }, w: 0.5, o: 'energy', s: null, cb: false, u: 'metric' };
  const trip = { f: 'x.csv', n: 'x', s: [0, 100, 0, 0], g: [0, 0, 0, 0], b: [300, 0, 0, 0] };
  const cases = [
    [{ ...base, dg: { m: { ...trip, g: [0, 0] } } }, /diagnosis\.measured\.grade_cpct: 2 values for 4 samples/],
    [{ ...base, dg: { m: { ...trip, b: undefined } } }, /diagnosis\.measured: no energy channel/],
    [{ ...base, dg: { m: { ...trip, s: [0, 1.5, 0, 0] } } }, /diagnosis\.measured\.speed_cmps\[1\]: expected a whole number/],
    [{ ...base, dg: { m: { ...trip, b: [1e300, 0, 0, 0] } } }, /diagnosis\.measured\.battery_dw\[0\]: the value is out of range/],
    [{ ...base, dg: { m: trip, z: 1 } }, /diagnosis: unknown field `z`/],
    [{ ...base, dg: { m: { f: 'x.csv', x: 7 } } }, /diagnosis\.measured\.text: expected text/],
    [{ ...base, vw: 'x' }, /view: expected d/],
  ];
  const ctx = await context();
  // the same link without the new parts opens as before, on the route comparison
  const old = await open(ctx, link(base));
  await old.waitForSelector('[data-testid=ranking] > [data-route="Town 1"]');
  assert.equal(await old.getAttribute('#main', 'data-view'), 'compare');
  assert.equal(await errorText(old), '');
  await old.close();
  const page = await open(ctx);
  await page.setInputFiles('[data-testid=route-upload]', path.join(FIX, 'errand.csv'));
  await page.waitForSelector('[data-testid=ranking] > [data-route="Errand loop"]');
  const want = await rows(page);
  for (const [w, re] of cases) {
    const p2 = await open(ctx, link(w));
    await p2.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0);
    const msg = await errorText(p2);
    assert.match(msg, /This link is not valid/);
    assert.match(msg, re);
    assert.deepEqual(await rows(p2), want, `routes kept after ${msg}`);
    await p2.close();
  }
  // a valid part the model refuses (too short a trip): the comparison opens, the diagnosis says why
  const p3 = await open(ctx, link({ ...base, dg: { m: { ...trip, s: [0, 0, 0], g: [0, 0, 0], b: [300, 0, 0] } }, vw: 'd' }));
  await p3.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0);
  assert.match(await errorText(p3), /the diagnosis could not be run/);
  assert.equal(await p3.getAttribute('[data-testid=diagnosis]', 'data-state'), 'error');
  assert.deepEqual(await names(p3), ['Town 1']);
  await p3.close();
  await ctx.close();
});

test('a trip too long for a link is left out of it, says so, and survives a reload', async (t) => {
  // A deterministic 3-hour trip at 1 Hz with a battery power channel.
  let s = 7, v = 0;
  const lines = ['# name: Long trip', 'time_s,speed_mps,battery_power_kw'];
  for (let i = 0; i <= 3 * 3600; i++) {
    s = (s * 1103515245 + 12345) % 2147483648;
    const a = i > 5 && i < 3 * 3600 - 5 ? ((s / 2147483648) - 0.48) * 1.5 : -v;
    v = Math.max(0, Math.min(30, v + a));
    lines.push(`${i},${v.toFixed(2)},${(0.4 + 0.012 * v * v + 1.6 * Math.max(0, a) * v / 3 - 0.8 * Math.max(0, -a) * v / 3).toFixed(2)}`);
  }
  const file = path.join(ART, 'long-trip.csv');
  fs.writeFileSync(file, lines.join('\n') + '\n');
  const ctx = await context();
  const page = await open(ctx);
  await diagnoseUpload(page, 'i3-2014', file);
  assert.equal(await errorText(page), '');
  const url = await shareUrl(page);
  const info = await page.textContent('[data-testid=diag-link-info]');
  t.diagnostic(`${url.length} characters; ${info}`);
  assert.ok(url.length <= 16384);
  assert.match(info, /not in the share link/);
  const verdict = await verdictName(page);
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  await diagDone(page);
  assert.match(await page.textContent('[data-testid=diagnosis]'), /saved in this browser/);
  t.diagnostic(`verdict ${verdict}; after the reload, from the 1 Hz copy: ${await verdictName(page)}`);
  await ctx.close();
});

// ---------------------------------------------------------------- the bad-input corpus and restarts

test('every file of the bad-input corpus is refused in the page with its message; routes and vehicle kept', async (t) => {
  const ctx = await context();
  const page = await open(ctx);
  await page.waitForSelector('[data-testid=ranking] > *');
  const routes = await names(page);
  const vehicle = await page.inputValue('[data-testid=vehicle-select]');
  const dir = path.join(ROOT, 'tests/bad_inputs');
  const lines = fs.readFileSync(path.join(dir, 'expected.txt'), 'utf8').split('\n').filter((l) => l.trim());
  let n = 0;
  for (const line of lines) {
    const [file, want] = line.split('\t');
    let input = '[data-testid=route-upload]';
    if (file.startsWith('vehicle')) input = '#vehicle-file';
    if (file.startsWith('measured')) {
      await page.click('[data-testid=tab-diagnose]');
      input = '[data-testid=measured-upload]';
    }
    if (await errorText(page)) await page.click('[data-testid=error] button');
    await page.setInputFiles(input, path.join(dir, file));
    await page.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.length > 0, null, { timeout: 20000 });
    const err = (await errorText(page)).replace(/Dismiss$/, '');
    assert.ok(err.includes(want), `${file}: "${err}" does not contain "${want}"`);
    assert.ok(err.includes(file), `${file}: the message does not name the file: ${err}`);
    assert.ok(!/panicked|internal error/.test(err), `${file}: ${err}`);
    if (file.startsWith('measured')) await page.click('[data-testid=tab-compare]');
    assert.deepEqual(await names(page), routes, `${file}: the routes are kept`);
    n++;
  }
  t.diagnostic(`${n} bad inputs refused in the page`);
  assert.ok(n >= 20);
  assert.equal(await page.inputValue('[data-testid=vehicle-select]'), vehicle);
  // the page still computes
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-conv');
  await page.waitForFunction(() => document.querySelectorAll('[data-testid=ranking] > *').length >= 2);
  await ctx.close();
});

/**
 * Counts the workers the page stops (it stops one only while a diagnosis is
 * pending in it), and holds the first diagnosis 3 s before it reaches its
 * worker, so that it is surely still running when the test acts on it
 * (`window.__held` says it is on its way).
 */
async function holdFirstDiagnosis(ctx) {
  await ctx.addInitScript(() => {
    const stop = Worker.prototype.terminate;
    const send = Worker.prototype.postMessage;
    let held = false;
    window.__terminated = 0;
    Worker.prototype.terminate = function () { window.__terminated++; return stop.call(this); };
    Worker.prototype.postMessage = function (m, ...rest) {
      if (!held && m && m.name === 'diagnose') {
        held = true;
        window.__held = true;
        setTimeout(() => send.call(this, m, ...rest), 3000);
        return;
      }
      return send.call(this, m, ...rest);
    };
  });
}

/** A fresh page diagnosing `measured` (i3, calibrated on HWFET), its diagnosis held on its way to the worker. */
async function heldDiagnosis(measured) {
  const ctx = await context();
  await holdFirstDiagnosis(ctx);
  const page = await open(ctx);
  await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
  await page.click('[data-testid=tab-diagnose]');
  await page.setInputFiles('[data-testid=calibrate-upload]', CALIB);
  await page.setInputFiles('[data-testid=measured-upload]', measured);
  await page.waitForSelector('[data-testid=diagnosis][data-state=busy]');
  await page.waitForFunction(() => window.__held === true);
  return { ctx, page };
}

test('the diagnosis runs in a worker, and a newer upload replaces one still running', async () => {
  const { ctx, page } = await heldDiagnosis(STEADY_TYRES);
  // Another trip before that one is done: the first run is stopped, not waited for.
  await page.setInputFiles('[data-testid=measured-upload]', TRIP);
  await diagDone(page);
  assert.match(await page.textContent('#diag-measured-name'), /i3-udds-heater-2500w\.csv/);
  assert.equal(await verdictName(page), 'accessory_power');
  assert.equal(await errorText(page), '', 'the replaced run leaves no message');
  assert.equal(await page.evaluate(() => window.__terminated), 1, 'the first run was still busy in its worker and that worker was stopped');
  assert.ok(page.workers().some((w) => w.url().endsWith('/diagnose-worker.js')), `the model runs in a worker (${page.workers().map((w) => w.url())})`);
  // The share link still carries the calibration trip (its 1 Hz copy now comes with the diagnosis).
  // (The link is made after the result is drawn: wait for its line.)
  await page.waitForFunction(() => /carries/.test(document.querySelector('[data-testid=diag-link-info]')?.textContent || ''));
  assert.match(await page.textContent('[data-testid=diag-link-info]'), /and the calibration trip, as 1 Hz copies too/);
  await ctx.close();
});

test('a running diagnosis can be stopped: its trips are kept, and one click diagnoses them again', async () => {
  const { ctx, page } = await heldDiagnosis(TRIP);
  await shot(page, '19-diagnosis-busy');
  await page.click('[data-testid=diag-stop]');
  await page.waitForSelector('[data-testid=diagnosis][data-state=stopped]');
  assert.match(await page.textContent('[data-testid=diagnosis]'), /Stopped: the diagnosis of i3-udds-heater-2500w\.csv was stopped before it finished/);
  await shot(page, '20-diagnosis-stopped');
  assert.equal(await page.evaluate(() => window.__terminated), 1, 'its worker was stopped');
  assert.equal(await errorText(page), '', 'a stop is no error');
  assert.equal((await page.textContent('#diag-status')).trim(), '', 'no longer busy');
  assert.match(await page.textContent('#diag-measured-name'), /i3-udds-heater-2500w\.csv/);
  assert.match(await page.textContent('#diag-calibrate-name'), /i3-hwfet-calibration\.csv/);
  assert.equal(await page.evaluate(() => document.activeElement?.dataset.testid), 'diag-again', 'the keyboard is on the next step');
  await page.click('[data-testid=diag-again]');
  await diagDone(page);
  assert.equal(await verdictName(page), 'accessory_power');
  await ctx.close();
});

test('a stopped diagnosis is kept: after a reload and from its link its trips are back, stopped, and one click diagnoses them', async () => {
  const { ctx, page } = await heldDiagnosis(TRIP);
  await page.click('[data-testid=diag-stop]');
  await page.waitForSelector('[data-testid=diagnosis][data-state=stopped]');
  // The model makes the trips' 1 Hz copies after the stop (without diagnosing them); then the link carries them.
  await page.waitForFunction(() => /carries this trip as a 1 Hz copy .* and the calibration trip, as 1 Hz copies too; opened elsewhere or after a reload, it is there stopped/.test(document.querySelector('[data-testid=diag-link-info]')?.textContent || ''));
  await shot(page, '21-diagnosis-stopped-kept');
  const link = await page.inputValue('[data-testid=share-url]');
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  await page.waitForSelector('[data-testid=diagnosis][data-state=stopped]');
  assert.match(await page.textContent('#diag-measured-name'), /i3-udds-heater-2500w\.csv \(the 1 Hz copy saved in this browser\)/);
  assert.match(await page.textContent('#diag-calibrate-name'), /i3-hwfet-calibration\.csv/);
  assert.equal(await errorText(page), '');
  await page.click('[data-testid=diag-again]');
  await diagDone(page);
  assert.equal(await verdictName(page), 'accessory_power');
  await ctx.close();
  // The link in a fresh browser: stopped too, nothing runs until asked.
  const ctx2 = await context();
  const fresh = await open(ctx2, link.slice(server.url.length));
  await fresh.waitForSelector('[data-testid=diagnosis][data-state=stopped]');
  assert.match(await fresh.textContent('#diag-measured-name'), /i3-udds-heater-2500w\.csv \(the 1 Hz copy in the link\)/);
  await fresh.click('[data-testid=diag-again]');
  await diagDone(fresh);
  assert.equal(await verdictName(fresh), 'accessory_power');
  await ctx2.close();
});

test('without Web Workers the diagnosis runs in the page, and a trap there restarts its module too', async () => {
  const ctx = await context();
  await ctx.addInitScript(() => { delete window.Worker; });
  const page = await open(ctx, '?selftest');
  assert.equal(await page.evaluate(() => typeof Worker), 'undefined');
  await diagnoseHeaterTrip(page);
  assert.equal(await errorText(page), '');
  assert.equal(page.workers().length, 0, 'no worker');
  await page.evaluate(() => window.ecorouteSelfTest.panicDiagnosis());
  await page.waitForFunction(() => /restarted/.test(document.querySelector('[data-testid=error]').textContent));
  await page.click('[data-testid=error] button');
  // The re-created module diagnoses again (the old result's verdict is marked, so the new one is told from it).
  await page.$eval('#diagnosis [data-testid=diagnosis-verdict]', (v) => v.setAttribute('data-stale', '1'));
  await page.setInputFiles('[data-testid=measured-upload]', TRIP);
  await page.waitForSelector('[data-testid=diagnosis][data-state=done] [data-testid=diagnosis-verdict]:not([data-stale])');
  assert.equal(await verdictName(page), 'accessory_power');
  assert.equal(await errorText(page), '');
  await ctx.close();
});

test('a trap inside either model module becomes a message, the module is re-created and the page keeps working', async () => {
  const ctx = await context();
  const page = await open(ctx, '?selftest');
  await page.waitForSelector('[data-testid=ranking] > *');
  const routes = await names(page);
  await page.evaluate(() => window.ecorouteSelfTest.panic());
  assert.match(await errorText(page), /internal error in the model: self-test panic.*restarted/s);
  assert.deepEqual(await names(page), routes, 'routes kept');
  // the re-created module computes: switch vehicle, the ranking is redrawn
  await page.click('[data-testid=error] button');
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-conv');
  await page.waitForFunction(() => document.querySelectorAll('[data-testid=ranking] > *').length >= 2);
  assert.equal(await errorText(page), '');
  // the diagnosis module too
  await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
  await page.click('[data-testid=tab-diagnose]');
  await page.evaluate(() => window.ecorouteSelfTest.panicDiagnosis());
  await page.waitForFunction(() => /restarted/.test(document.querySelector('[data-testid=error]').textContent));
  await page.click('[data-testid=error] button');
  await page.setInputFiles('[data-testid=calibrate-upload]', CALIB);
  await page.setInputFiles('[data-testid=measured-upload]', TRIP);
  await diagDone(page);
  assert.equal(await verdictName(page), 'accessory_power');
  await ctx.close();
});

test('offline: after one visit the page ranks and diagnoses with the server gone', async () => {
  // A server of its own, closed mid-test: a real loss of the network, not an emulation.
  const own = await serve(DIST);
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await ctx.newPage();
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(own.url);
  await page.waitForSelector('[data-testid=ranking] > *');
  const routes = await names(page);
  // The service worker has installed (its cache holds the page, both model modules and the routes).
  const cached = await page.evaluate(async () => {
    await navigator.serviceWorker.ready;
    const c = await caches.open((await caches.keys()).find((k) => k.startsWith('ecoroute-')));
    return (await c.keys()).map((r) => new URL(r.url).pathname);
  });
  for (const f of ['/pkg/ecoroute_bg.wasm', '/pkg-diagnose/ecoroute_bg.wasm', '/diagnose.js', '/model.js', '/presets/all.json', '/routes/udds.csv']) assert.ok(cached.includes(f), `${f} cached (${cached.length} entries)`);
  await own.close();
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]', { state: 'attached' });
  await page.waitForSelector('[data-testid=ranking] > *');
  assert.deepEqual(await names(page), routes, 'the same comparison, offline');
  // The diagnosis module comes from the cache too.
  await diagnoseHeaterTrip(page);
  await ctx.close();
});


test('no request went to any other host, no dialog fired, no script error', () => {
  assert.deepEqual(foreign, []);
  assert.deepEqual(pageErrors, []);
  assert.deepEqual(dialogs, []);
});

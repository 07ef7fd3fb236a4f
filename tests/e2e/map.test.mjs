// The routes panel's map (web/map.js): the Denver network drawn with its
// attribution, origin and destination picked by clicks, by named places and
// by typed coordinates, the found routes added to the comparison and ranked,
// drawn on the map, the time–energy trade-offs listed and added, a RouteE
// Compass dataset uploaded (and a broken one refused with its file and line),
// event mode's map slide, and a share link carried into a fresh page.
// node --test --test-concurrency=1 tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { ART, ROOT, pageHarness } from './serve.mjs';

const site = pageHarness('routes/networks/denver-places.json');
const COMPASS = path.join(ROOT, 'tests/e2e/fixtures/compass-denver');

const open = (width, height, hash = '') => site.open(width, height, hash);

const ranked = (page) => page.$$eval('[data-testid=ranking] > *', (els) => els.map((e) => e.dataset.route));
const mapRoutes = async (page) => (await ranked(page)).filter((n) => n.includes('→'));
const drawn = (page) => page.locator('[data-testid=network-map] [data-testid=network-routes] path').count();

async function openMap(page) {
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-bev');
  await page.waitForSelector('#ranking-head th[data-k=soc]');
  await page.click('[data-testid=map-open]');
  await page.waitForSelector('[data-testid=network-map] .map-roads path', { state: 'attached' });
}

async function find(page, before) {
  await page.click('[data-testid=map-find]');
  await page.waitForFunction((n) => [...document.querySelectorAll('[data-testid=ranking] > *')].filter((e) => e.dataset.route.includes('→')).length > n, before, { timeout: 30000 });
}

async function clickTwoPoints(page) {
  await page.locator('[data-testid=network-map]').scrollIntoViewIfNeeded();
  const box = await page.locator('[data-testid=network-map]').boundingBox();
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.3);
  await page.mouse.click(box.x + box.width * 0.7, box.y + box.height * 0.7);
  return box;
}

test('a click sets the origin, another the destination, and the found routes are ranked and drawn', async () => {
  const { ctx, page } = await open(1366, 768);
  await openMap(page);
  const attribution = page.locator('[data-testid=map-attribution]');
  assert.ok(await attribution.isVisible());
  assert.match(await attribution.textContent(), /© OpenStreetMap contributors/);
  let box = await clickTwoPoints(page);
  const chosen = await page.textContent('[data-testid=map-chosen]');
  assert.match(chosen, /^From vertex \d+ to vertex \d+$/, chosen);
  // The clicked vertices' points are in the text fields, as a user could type them.
  assert.match(await page.inputValue('[data-testid=route-origin]'), /^-104\.\d{5}, 39\.\d{5}$/);
  await find(page, 0);
  const names = await mapRoutes(page);
  // The fastest, least and weighted searches can find one path (here they
  // do): it joins the comparison once, as the fastest.
  assert.ok(names.length >= 1 && names.length <= 3, `map routes ranked: ${names}`);
  assert.ok(names.some((n) => n.startsWith('Fastest')), `${names}`);
  assert.equal(await page.textContent('[data-testid=error]'), '');
  // Drawn on the map, one line per map route, and the facts line gives the search estimate.
  assert.equal(await drawn(page), names.length);
  const facts = await page.textContent(`#route-list li[data-route="${names[0]}"] .route-main .muted`);
  assert.match(facts, /search estimate .* kJ vs simulated .* kJ \(Δ [+-]?\d/, facts);
  // A marker dragged elsewhere moves the destination (the panel may have moved as routes were added).
  await page.locator('[data-testid=network-map]').scrollIntoViewIfNeeded();
  box = await page.locator('[data-testid=network-map]').boundingBox();
  const b = await page.locator('.map-marker[data-marker=b] circle').boundingBox();
  await page.mouse.move(b.x + b.width / 2, b.y + b.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.85, { steps: 5 });
  await page.mouse.up();
  assert.notEqual(await page.textContent('[data-testid=map-chosen]'), chosen);
  // The wheel zooms (the viewBox narrows).
  const vb0 = await page.getAttribute('[data-testid=network-map]', 'viewBox');
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.wheel(0, -300);
  await page.waitForFunction((vb) => document.querySelector('[data-testid=network-map]').getAttribute('viewBox') !== vb, vb0);
  const vb1 = await page.getAttribute('[data-testid=network-map]', 'viewBox');
  assert.ok(Number(vb1.split(' ')[2]) < Number(vb0.split(' ')[2]), `${vb0} → ${vb1}`);
  await ctx.close();
});

test('named places and typed coordinates find routes from the keyboard; the link carries them into a fresh page', async () => {
  const { ctx, page } = await open(390, 844);
  await openMap(page);
  // The list offers the documented places (routes/networks/denver-places.json).
  const places = JSON.parse(fs.readFileSync(path.join(ROOT, 'routes/networks/denver-places.json'), 'utf8')).places.map((p) => p.name);
  assert.deepEqual(await page.$$eval('datalist option', (os) => [...new Set(os.map((o) => o.value))]), places);
  await page.fill('[data-testid=route-origin]', 'union station');
  await page.fill('[data-testid=route-destination]', '-104.97805, 39.75481');
  await page.press('[data-testid=route-destination]', 'Enter');
  await page.waitForFunction(() => [...document.querySelectorAll('[data-testid=ranking] > *')].some((e) => e.dataset.route.includes('Union Station→')), null, { timeout: 30000 });
  assert.match(await page.textContent('[data-testid=map-chosen]'), /^From Union Station \(vertex \d+, \d+ m away\) to vertex \d+$/);
  const names = await mapRoutes(page);
  assert.ok(names.length >= 2, `${names}`);
  assert.equal(await drawn(page), names.length);
  assert.ok(await page.locator('[data-testid=map-attribution]').isVisible());
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  assert.ok(overflow <= 1, `no sideways scrolling (${overflow} px)`);
  await page.locator('[data-testid=network-map]').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(ART, 'map-390.png') });
  // The link: network (the bundled one), origin and destination (the routes' vertices), vehicle and weight.
  await page.locator('[data-testid=weight-slider]').fill('0.8');
  const want = { ranked: await ranked(page), vehicle: await page.inputValue('[data-testid=vehicle-select]'), weight: await page.inputValue('[data-testid=weight-slider]') };
  assert.deepEqual([want.vehicle, want.weight], ['camaro-bev', '0.8']);
  await page.click('[data-testid=share-link]');
  await page.waitForFunction(() => /Copied|Select/.test(document.querySelector('#share-info').textContent));
  assert.doesNotMatch(await page.textContent('#share-info'), /uploaded road network/);
  const url = await page.inputValue('[data-testid=share-url]');
  const fresh = await open(390, 844, url.slice(site.server.url.length));
  assert.deepEqual({ ranked: await ranked(fresh.page), vehicle: await fresh.page.inputValue('[data-testid=vehicle-select]'), weight: await fresh.page.inputValue('[data-testid=weight-slider]') }, want);
  assert.equal(await fresh.page.textContent('[data-testid=error]'), '');
  // The map draws the linked routes from their vertices.
  await fresh.page.click('[data-testid=map-open]');
  await fresh.page.waitForSelector('[data-testid=network-routes] path', { state: 'attached' });
  assert.equal(await drawn(fresh.page), names.length);
  // Event mode has the map's slide: the eco route against the fast route, for this car and the others.
  await fresh.page.click('#present');
  await fresh.page.waitForSelector('#event:not([hidden]) .event-page');
  for (let i = 0; i < 12 && !(await fresh.page.$('[data-slide=map]')); i++) await fresh.page.click('#event-next');
  const verdict = await fresh.page.textContent('[data-testid=event-map-verdict]');
  assert.match(verdict, /^(\d+\.\d % (less|more) energy for \d+\.\d % (more|less) time|For the .* the fastest route is also the least-energy one)/, verdict);
  await fresh.ctx.close();
  await ctx.close();
});

test('a point beyond the roads, or text that is neither a place nor LON, LAT, is refused saying why', async () => {
  const { ctx, page } = await open(1366, 768);
  await openMap(page);
  await page.fill('[data-testid=route-origin]', 'Coors Field');
  await page.fill('[data-testid=route-destination]', '-105.1, 39.75');
  await page.click('[data-testid=map-find]');
  await page.waitForFunction(() => document.querySelector('[data-testid=error]').textContent !== '');
  assert.match(await page.textContent('[data-testid=error]'), /^To: the point -105\.1, 39\.75 is \d{4} m from the nearest road of downtown-denver \(more than 500 m\): outside the network/);
  assert.equal(await page.getAttribute('[data-testid=route-destination]', 'aria-invalid'), 'true');
  await page.fill('[data-testid=route-destination]', 'Mile High');
  await page.click('[data-testid=map-find]');
  await page.waitForFunction(() => document.querySelector('[data-testid=error]').textContent.includes('Mile High'));
  assert.match(await page.textContent('[data-testid=error]'), /To: expected a place of the list or LON, LAT in degrees \(e\.g\. -104\.99, 39\.75\), got `Mile High`/);
  assert.deepEqual(await mapRoutes(page), []);
  await ctx.close();
});

test('all time–energy trade-offs are drawn and listed, and one is added to the comparison', async () => {
  const { ctx, page } = await open(1920, 1080);
  await openMap(page);
  await page.check('[data-testid=map-pareto]');
  await page.fill('[data-testid=route-origin]', 'Coors Field');
  await page.fill('[data-testid=route-destination]', '16th Street Mall at Tremont Place');
  await find(page, 0);
  await page.waitForSelector('[data-testid=map-pareto-list] li');
  const rows = await page.$$eval('[data-testid=map-pareto-list] li', (ls) => ls.map((l) => l.textContent));
  assert.ok(rows.length >= 2, `${rows}`);
  for (const r of rows) assert.match(r, /^\d+:\d\d(\.\d)? min, \d+\.\d\d km, -?[\d,]+ kJ /, r);
  assert.equal(await page.locator('[data-testid=map-pareto-lines] path').count(), rows.length);
  // The fastest and the least-energy routes are the set's two ends, already in the comparison.
  assert.match(rows[0], /in the comparison as Fastest/, rows[0]);
  assert.match(rows[rows.length - 1], /in the comparison as (Least energy|Fastest)/, rows[rows.length - 1]);
  // Between them (8 for the BEV here, `ecoroute route --pareto` says the same) are routes to add.
  const before = (await mapRoutes(page)).length;
  const adds = page.locator('[data-testid=map-pareto-add]');
  assert.ok((await adds.count()) >= 1 && rows.length >= 4, `${rows}`);
  await adds.first().click();
  await page.waitForFunction((n) => [...document.querySelectorAll('[data-testid=ranking] > *')].filter((e) => e.dataset.route.includes('→')).length > n, before);
  assert.ok((await mapRoutes(page)).some((n) => /^Pareto \d+ Coors Field→16th Street Mall at Tremont Place$/.test(n)), `${await mapRoutes(page)}`);
  assert.equal(await drawn(page), before + 1);
  assert.equal(await page.textContent('[data-testid=error]'), '');
  await page.locator('[data-testid=network-map]').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(ART, 'map-1920.png') });
  await ctx.close();
});

test('a RouteE Compass folder is uploaded, drawn and routed; a broken one is refused naming the file and line', async () => {
  const { ctx, page } = await open(1366, 768);
  await openMap(page);
  await page.setInputFiles('[data-testid=map-upload-folder]', COMPASS);
  await page.waitForFunction(() => /Opened/.test(document.querySelector('[data-testid=map-network-status]').textContent), null, { timeout: 30000 });
  assert.match(await page.textContent('[data-testid=map-network-status]'), /^Opened compass-denver: 482 vertices, 1,342 edges/);
  assert.match(await page.textContent('[data-testid=map-network]'), /compass-denver \(uploaded: not in a share link\)/);
  assert.equal(await page.textContent('[data-testid=error]'), '');
  // No named places on an uploaded network; clicks and coordinates still work.
  await clickTwoPoints(page);
  await find(page, 0);
  const names = await mapRoutes(page);
  assert.ok(names.length >= 1, `${names}`);
  assert.equal(await drawn(page), names.length);
  await page.locator('[data-testid=network-map]').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(ART, 'map-1366.png') });
  // The share link says it cannot carry the uploaded network.
  await page.click('[data-testid=share-link]');
  await page.waitForFunction(() => /Copied|Select/.test(document.querySelector('#share-info').textContent));
  assert.match(await page.textContent('#share-info'), /An uploaded road network is not in the link/);
  // Back on Denver the uploaded network's routes are ranked but not drawn on it.
  await page.click('[data-testid=map-bundled]');
  await page.waitForFunction(() => /bundled/.test(document.querySelector('[data-testid=map-network]').textContent));
  assert.equal(await drawn(page), 0);
  // A broken grade file: the module's message names it and the line.
  const file = (n) => ({ name: n, mimeType: 'application/gzip', buffer: fs.readFileSync(path.join(COMPASS, n)) });
  const good = ['vertices-compass.csv.gz', 'edges-compass.csv.gz', 'edges-posted-speed-enumerated.txt.gz'].map(file);
  const grades = fs.readFileSync(path.join(COMPASS, 'edges-grade-enumerated.txt.gz'));
  const lines = (await import('node:zlib')).gunzipSync(grades).toString().split('\n');
  lines[6] = 'steep';
  await page.setInputFiles('[data-testid=map-upload]', [...good, { name: 'edges-grade-enumerated.txt', mimeType: 'text/plain', buffer: Buffer.from(lines.join('\n')) }]);
  await page.waitForFunction(() => document.querySelector('[data-testid=error]').textContent !== '');
  assert.match(await page.textContent('[data-testid=error]'), /^The dataset could not be opened: edges-grade-enumerated\.txt: line 7: grade: expected a number, got `steep`(Dismiss)?$/);
  // A file that is not gzip, and a dataset without its edges.
  await page.setInputFiles('[data-testid=map-upload]', [...good.slice(0, 1), { name: 'edges-compass.csv.gz', mimeType: 'application/gzip', buffer: Buffer.from('edge_id,src\n') }]);
  await page.waitForFunction(() => /cannot decompress/.test(document.querySelector('[data-testid=error]').textContent));
  assert.match(await page.textContent('[data-testid=error]'), /^The dataset could not be opened: edges-compass\.csv\.gz: cannot decompress/);
  await page.setInputFiles('[data-testid=map-upload]', good.slice(0, 1));
  await page.waitForFunction(() => /missing/.test(document.querySelector('[data-testid=error]').textContent));
  assert.match(await page.textContent('[data-testid=error]'), /edges-compass\.csv\(\.gz\), edges-grade-enumerated\.txt\(\.gz\), edges-posted-speed-enumerated\.txt\(\.gz\) missing/);
  // The bundled network is still shown after the refusals.
  assert.match(await page.textContent('[data-testid=map-network]'), /downtown-denver \(bundled\)/);
  await ctx.close();
});

// The routes panel's map (web/map.js): the Denver network drawn with its
// attribution, origin and destination picked by clicks and by the keyboard
// selects, the found routes added to the comparison and ranked, drawn on the
// map, and carried by a share link into a fresh page.
// node --test --test-concurrency=1 tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ART, pageHarness } from './serve.mjs';

const site = pageHarness('routes/networks/denver.json');

const open = (width, height, hash = '') => site.open(width, height, hash);

const ranked = (page) => page.$$eval('[data-testid=ranking] > *', (els) => els.map((e) => e.dataset.route));
const mapRoutes = async (page) => (await ranked(page)).filter((n) => n.includes('→'));

async function openMap(page) {
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-bev');
  await page.waitForSelector('#ranking-head th[data-k=soc]');
  await page.click('[data-testid=map-open]');
  await page.waitForSelector('[data-testid=map-svg] .map-roads path', { state: 'attached' });
}

async function find(page, before) {
  await page.click('[data-testid=map-find]');
  await page.waitForFunction((n) => [...document.querySelectorAll('[data-testid=ranking] > *')].filter((e) => e.dataset.route.includes('→')).length > n, before, { timeout: 30000 });
}

test('a click sets the origin, another the destination, and the found routes are ranked and drawn', async () => {
  const { ctx, page } = await open(1366, 768);
  await openMap(page);
  const attribution = page.locator('[data-testid=map-attribution]');
  assert.ok(await attribution.isVisible());
  assert.match(await attribution.textContent(), /© OpenStreetMap contributors/);
  await page.locator('[data-testid=map-svg]').scrollIntoViewIfNeeded();
  let box = await page.locator('[data-testid=map-svg]').boundingBox();
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.3);
  await page.mouse.click(box.x + box.width * 0.7, box.y + box.height * 0.7);
  const chosen = await page.textContent('[data-testid=map-chosen]');
  assert.match(chosen, /^From vertex \d+ to vertex \d+$/, chosen);
  await find(page, 0);
  const names = await mapRoutes(page);
  assert.ok(names.length >= 2, `map routes ranked: ${names}`);
  assert.ok(names.some((n) => n.startsWith('Fastest')), `${names}`);
  assert.equal(await page.textContent('[data-testid=error]'), '');
  // Drawn on the map, one line per map route, and the facts line gives the search estimate.
  assert.equal(await page.locator('[data-testid=map-svg] .map-routes path').count(), names.length);
  const facts = await page.textContent(`#route-list li[data-route="${names[0]}"] .route-main .muted`);
  assert.match(facts, /search estimate .* kJ vs simulated .* kJ \(Δ [+-]?\d/, facts);
  // A marker dragged elsewhere moves the destination (the panel may have moved as routes were added).
  await page.locator('[data-testid=map-svg]').scrollIntoViewIfNeeded();
  box = await page.locator('[data-testid=map-svg]').boundingBox();
  const b = await page.locator('.map-marker[data-marker=b] circle').boundingBox();
  await page.mouse.move(b.x + b.width / 2, b.y + b.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.85, { steps: 5 });
  await page.mouse.up();
  assert.notEqual(await page.textContent('[data-testid=map-chosen]'), chosen);
  // The wheel zooms (the viewBox narrows).
  const vb0 = await page.getAttribute('[data-testid=map-svg]', 'viewBox');
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.wheel(0, -300);
  await page.waitForFunction((vb) => document.querySelector('[data-testid=map-svg]').getAttribute('viewBox') !== vb, vb0);
  const vb1 = await page.getAttribute('[data-testid=map-svg]', 'viewBox');
  assert.ok(Number(vb1.split(' ')[2]) < Number(vb0.split(' ')[2]), `${vb0} → ${vb1}`);
  await page.screenshot({ path: path.join(ART, 'map-1366.png') });
  await ctx.close();
});

test('the keyboard selects find routes too, and a link with map routes opens in a fresh page', async () => {
  const { ctx, page } = await open(390, 844);
  await openMap(page);
  await page.selectOption('[data-testid=map-a]', '10');
  await page.selectOption('[data-testid=map-b]', '400');
  assert.equal(await page.textContent('[data-testid=map-chosen]'), 'From vertex 10 to vertex 400');
  await page.focus('[data-testid=map-find]');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => [...document.querySelectorAll('[data-testid=ranking] > *')].some((e) => e.dataset.route.includes('10→400')), null, { timeout: 30000 });
  const names = await mapRoutes(page);
  assert.ok(names.length >= 2, `${names}`);
  assert.ok(await page.locator('[data-testid=map-attribution]').isVisible());
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  assert.ok(overflow <= 1, `no sideways scrolling (${overflow} px)`);
  await page.locator('[data-testid=map-panel]').scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(ART, 'map-390.png') });
  const want = await ranked(page);
  await page.click('[data-testid=share-link]');
  await page.waitForFunction(() => /Copied|Select/.test(document.querySelector('#share-info').textContent));
  const url = await page.inputValue('[data-testid=share-url]');
  const fresh = await open(390, 844, url.slice(site.server.url.length));
  assert.deepEqual(await ranked(fresh.page), want);
  assert.equal(await fresh.page.textContent('[data-testid=error]'), '');
  // The map draws the linked routes from their vertices.
  await fresh.page.click('[data-testid=map-open]');
  await fresh.page.waitForSelector('[data-testid=map-svg] .map-routes path', { state: 'attached' });
  assert.equal(await fresh.page.locator('[data-testid=map-svg] .map-routes path').count(), names.length);
  await fresh.ctx.close();
  await ctx.close();
});

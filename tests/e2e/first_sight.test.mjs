// What a first-time visitor sees (dist/, built by scripts/build.sh): the
// answer and the ranking's first row above the fold at a laptop's and a
// phone's size, a quiet ranking (more columns on demand), a route the car
// cannot drive flagged instead of ranked, a phone layout without sideways
// scrolling and with readable charts, a route editor that follows the
// pointer, and the smaller points of the same review.
// node --test --test-concurrency=1 tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ART, ROOT, pageHarness } from './serve.mjs';
import fs from 'node:fs';

const site = pageHarness('pkg/ecoroute_bg.wasm');

const open = (width, height, hash = '') => site.open(width, height, hash);

/** Picks the electric Camaro (the page opens with a petrol car), waiting for its arrival-charge column. */
async function bev(page) {
  await page.selectOption('[data-testid=vehicle-select]', 'camaro-bev');
  await page.waitForSelector('#ranking-head th[data-k=soc]');
}

const rows = (page) => page.$$eval('[data-testid=ranking] > *', (els) => els.map((e) => ({
  route: e.dataset.route, rank: e.querySelector('.rank').textContent, cls: e.className, line: e.querySelector('.vs-best')?.textContent || '',
  ...Object.fromEntries([...e.querySelectorAll('td[data-k]')].map((td) => [td.dataset.k, td.textContent])),
})));

/** A node CSV of a steady cruise of `km` at `kph`, as a file to upload. */
function cruise(name, km, kph) {
  const v = (kph / 3.6).toFixed(3);
  const text = `distance_m,speed_mps,grade_pct,idle_s\n0,0,0,0\n300,${v},0,0\n${km * 1000 - 300},${v},0,0\n${km * 1000},0,0,0\n`;
  return { name: `${name}.csv`, mimeType: 'text/csv', buffer: Buffer.from(text) };
}

/** The positions and sizes a first look depends on. */
const layout = (page) => page.evaluate(() => {
  const r = (sel) => { const e = document.querySelector(sel); const b = e && e.getBoundingClientRect(); return b && { top: b.top, bottom: b.bottom, left: b.left, right: b.right, height: b.height }; };
  // Each chart's text at the size it is drawn: its font size times the SVG's scale on screen.
  const texts = [...document.querySelectorAll('#results-panel svg.chart text')].map((t) => parseFloat(getComputedStyle(t).fontSize) * t.ownerSVGElement.getScreenCTM().a);
  const bars = [...document.querySelectorAll('#breakdown svg.chart rect')].map((b) => b.getBoundingClientRect().height);
  const wrap = document.querySelector('#results-panel .table-wrap').getBoundingClientRect();
  const energy = document.querySelector('[data-testid=ranking] tr td[data-k=energy]').getBoundingClientRect();
  const shown = [...document.querySelectorAll('[data-testid=ranking] tr:first-child > *')].filter((c) => c.offsetParent !== null);
  const lastRight = shown[shown.length - 1].getBoundingClientRect().right;
  return {
    inner: { w: window.innerWidth, h: window.innerHeight }, scrollWidth: document.documentElement.scrollWidth,
    answer: r('[data-testid=verdict]'), firstRow: r('[data-testid=ranking] > tr'),
    minText: Math.min(...texts), minBar: Math.min(...bars), wrapRight: wrap.right, energyRight: energy.right, lastRight,
  };
});

for (const [w, h] of [[1366, 768], [390, 844], [1920, 1080]]) {
  test(`at ${w}×${h} the answer and the ranking's first row are above the fold`, async () => {
    const { ctx, page } = await open(w, h);
    const l = await layout(page);
    await page.screenshot({ path: path.join(ART, `first-sight-${w}x${h}.png`) });
    await page.screenshot({ path: path.join(ART, `first-sight-${w}x${h}-full.png`), fullPage: true });
    await page.locator('#breakdown').screenshot({ path: path.join(ART, `first-sight-${w}x${h}-breakdown.png`) });
    assert.ok(l.answer && l.answer.height > 0, 'the answer is shown');
    assert.ok(l.answer.bottom <= l.inner.h, `answer bottom ${l.answer.bottom} > ${l.inner.h}`);
    assert.ok(l.firstRow.bottom <= l.inner.h, `first row bottom ${l.firstRow.bottom} > ${l.inner.h}`);
    assert.ok(l.scrollWidth <= l.inner.w, `the page scrolls sideways: ${l.scrollWidth} > ${l.inner.w}`);
    assert.ok(l.energyRight <= l.wrapRight + 0.5, `the energy column needs a sideways scroll: ${l.energyRight} > ${l.wrapRight}`);
    assert.ok(l.lastRight <= l.wrapRight + 0.5, `the default columns need a sideways scroll: ${l.lastRight} > ${l.wrapRight}`);
    assert.ok(l.minText >= 12 - 0.01, `chart text drawn at ${l.minText.toFixed(1)} px`);
    assert.ok(l.minBar >= 16, `breakdown bars ${l.minBar.toFixed(1)} px tall`);
    await ctx.close();
  });
}

test('the ranking shows energy, the gap to the best, time, distance and CO₂; the rest behind More columns', async () => {
  const { ctx, page } = await open(1366, 900);
  // The demo's three ways across one town (7.4 to 12.3 km) are one trip: no note on lengths.
  assert.doesNotMatch(await page.textContent('[data-testid=ranking-notes]'), /differ greatly in length/);
  await bev(page);
  const heads = await page.$$eval('#ranking-head th', (ths) => ths.filter((t) => t.offsetParent !== null).map((t) => t.dataset.k));
  assert.deepEqual(heads, ['rank', 'route', 'energy', 'time', 'distance', 'ghg', 'soc', 'cost'], 'the default columns (a BEV: its arrival charge)');
  assert.equal(await page.isVisible('#ranking-head th[data-k=score]'), false, 'no unexplained score by default');
  let r = await rows(page);
  assert.equal(r[0].line, 'the best');
  assert.match(r[1].line, /^[+−-]?\d+ % energy, (same time|[+−]\d+ min)$/, r[1].line);
  assert.match(r[0].soc, /^\d+ %$/);
  assert.match(r[0].cost, /^€\d+\.\d\d$/);
  for (const x of r) assert.match(x.time, /^\d+:[0-5]\d\.\d$/, 'm:ss.s, never 9:60.0');
  assert.match(await page.textContent('[data-testid=ranking-notes]'), /kg CO₂ ≈ what a young tree takes up in \d+ days/);
  await page.click('[data-testid=more-columns]');
  assert.equal(await page.isVisible('#ranking-head th[data-k=score]'), true);
  assert.match(await page.getAttribute('#ranking-head th[data-k=score]', 'title'), /0 is the best/);
  assert.match(await page.textContent('[data-testid=ranking-notes]'), /Score: how the ranking orders the routes/);
  await page.screenshot({ path: path.join(ART, 'first-sight-more-columns.png') });
  r = await rows(page);
  assert.match(r[0].economy, /kWh\/100 km$/, 'metric: energy per 100 km');
  assert.doesNotMatch(await page.textContent('[data-testid=ranking]'), /mpg/, 'no mpgge in metric');
  await page.selectOption('[data-testid=units-toggle]', 'us');
  assert.match((await rows(page))[0].economy, /mpgge/);
  // The vehicle form in one unit system: no kg in US units, no lb in metric.
  const units = () => page.$$eval('#vehicle-form label.field span', (s) => s.map((x) => x.textContent).join(' | '));
  assert.doesNotMatch(await units(), /\(kg\)/);
  await page.selectOption('[data-testid=units-toggle]', 'metric');
  assert.doesNotMatch(await units(), /\((lb|lbf)/);
  assert.match(await units(), /Equivalent test weight \(ETW\) \(kg\)/);
  await ctx.close();
});

test('a route the car cannot drive is flagged, last and unranked, never the best', async () => {
  const { ctx, page } = await open(1366, 900);
  await page.setInputFiles('[data-testid=route-upload]', [cruise('Long motorway', 150, 120)]);
  await page.waitForSelector('[data-testid=ranking] > [data-route="Long motorway"]');
  await page.selectOption('[data-testid=vehicle-select]', 'insight-2010');
  await page.waitForFunction(() => document.querySelector('[data-testid=ranking] > [data-route="Long motorway"]')?.classList.contains('not-drivable'));
  const r = await rows(page);
  const long = r.find((x) => x.route === 'Long motorway');
  assert.equal(long.rank, '–');
  assert.match(long.line, /^Not drivable: (the battery runs empty [\d.]+ km in|needs more power than this car has)/, long.line);
  // The model's hybrid control also drains the Insight's 0.58 kWh battery on Bypass 1 (SOC below 0 %):
  // the drivable routes come first, numbered; the others after them, without a number.
  const drivable = r.filter((x) => !x.cls.includes('not-drivable'));
  assert.ok(drivable.length >= 1);
  assert.deepEqual(r.map((x) => x.rank), [...drivable.map((_, i) => `#${i + 1}`), ...r.slice(drivable.length).map(() => '–')]);
  for (const x of r.slice(drivable.length)) assert.match(x.line, /^Not drivable/);
  if (/battery runs empty/.test(long.line)) assert.equal(long.soc, 'empty', 'no negative arrival charge');
  const answer = await page.textContent('[data-testid=verdict]');
  assert.doesNotMatch(answer, /Long motorway/);
  if (drivable.length === 1) assert.match(answer, new RegExp(`only ${drivable[0].route} is drivable`));
  assert.doesNotMatch(await page.textContent('#warnings'), /Voc|4R/);
  // 150 km against town routes of a few km: the note says they are different trips.
  assert.match(await page.textContent('[data-testid=ranking-notes]'), /differ greatly in length/);
  await page.screenshot({ path: path.join(ART, 'first-sight-not-drivable.png') });
  await ctx.close();
});

for (const width of [1366, 1024]) {
  test(`at ${width} px the route editor ends a stretch where the pointer is`, async () => {
    const { ctx, page } = await open(width, 900);
    await page.click('[data-testid=route-draw]');
    const tick = (label) => page.evaluate((label) => {
      const t = [...document.querySelectorAll('[data-testid=draw-canvas] text.tick')].find((e) => e.textContent === label && e.getAttribute('text-anchor') === 'middle');
      const b = t.getBoundingClientRect();
      return b.x + b.width / 2;
    }, label);
    const x0 = await tick('0.0'), x1 = await tick('1.0');
    const box = await page.locator('[data-testid=draw-canvas]').boundingBox();
    const y = box.y + box.height * 0.5;
    await page.mouse.move(x0, y);
    await page.mouse.down();
    await page.mouse.move((x0 + x1) / 2, y, { steps: 4 });
    await page.mouse.move(x1, y, { steps: 4 });
    await page.mouse.up();
    const len = Number(await page.inputValue('#editor-panel input[aria-label="Length of stretch 1"]'));
    assert.ok(Math.abs(len - 1000) <= 20, `the stretch ends at ${len / 1000} km with the pointer at the 1.0 km tick`);
    await ctx.close();
  });
}

test('the view tabs are tabs: roles, aria-selected, arrow keys', async () => {
  const { ctx, page } = await open(1366, 900);
  assert.equal(await page.getAttribute('.tabs', 'role'), 'tablist');
  assert.equal(await page.getAttribute('[data-testid=tab-compare]', 'aria-selected'), 'true');
  assert.equal(await page.getAttribute('#main', 'role'), 'tabpanel');
  await page.focus('[data-testid=tab-compare]');
  await page.keyboard.press('ArrowRight');
  assert.equal(await page.getAttribute('[data-testid=tab-diagnose]', 'aria-selected'), 'true');
  assert.equal(await page.getAttribute('#main', 'data-view'), 'diagnose');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.testid), 'tab-diagnose');
  await page.keyboard.press('ArrowLeft');
  assert.equal(await page.getAttribute('#main', 'data-view'), 'compare');
  // The focus ring: at least 3:1 against white.
  const ratio = await page.evaluate(() => {
    const [r, g, b] = getComputedStyle(document.activeElement).outlineColor.match(/\d+/g).map(Number).map((c) => { c /= 255; return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4; });
    return 1.05 / (0.2126 * r + 0.7152 * g + 0.0722 * b + 0.05);
  });
  assert.ok(ratio >= 3, `focus ring contrast ${ratio.toFixed(2)}:1`);
  await ctx.close();
});

test('the price is the user’s, kept in the link; “Imported vehicle” without a file says what to do', async () => {
  const { ctx, page } = await open(1366, 900);
  await bev(page);
  const before = (await rows(page))[0].cost;
  await page.fill('[data-testid=price-kwh]', '0.6');
  await page.press('[data-testid=price-kwh]', 'Tab');
  const after = (await rows(page))[0].cost;
  assert.notEqual(after, before);
  await page.click('[data-testid=share-link]');
  await page.waitForFunction(() => /Copied|Select/.test(document.querySelector('#share-info').textContent));
  const url = await page.inputValue('[data-testid=share-url]');
  const { ctx: ctx2, page: p2 } = await open(1366, 900, url.slice(url.indexOf('#')));
  assert.equal(await p2.inputValue('[data-testid=price-kwh]'), '0.6');
  assert.equal((await rows(p2))[0].cost, after);
  await ctx2.close();
  await page.selectOption('[data-testid=vehicle-select]', '__custom');
  assert.match(await page.textContent('#notice'), /Import JSON/);
  assert.equal(await page.inputValue('[data-testid=vehicle-select]'), 'camaro-bev', 'the preset stays');
  await ctx.close();
});

test('a GPX track named by its start time is named after its file; one without times is refused, saying why', async () => {
  const gpx = fs.readFileSync(path.join(ROOT, 'tests/fixtures/hill_loop.gpx'), 'utf8');
  const stamped = gpx.replaceAll('<name>Hill loop</name>', '<name>2026-06-01T10:00:00Z</name>');
  const untimed = gpx.replace(/<time>[^<]*<\/time>/g, '');
  const { ctx, page } = await open(1366, 900);
  await page.setInputFiles('[data-testid=route-upload]', [{ name: 'Morning ride.gpx', mimeType: 'application/gpx+xml', buffer: Buffer.from(stamped) }]);
  await page.waitForSelector('[data-testid=ranking] > [data-route="Morning ride"]');
  await page.setInputFiles('[data-testid=route-upload]', [{ name: 'untimed.gpx', mimeType: 'application/gpx+xml', buffer: Buffer.from(untimed) }]);
  await page.waitForFunction(() => /untimed\.gpx/.test(document.querySelector('[data-testid=error]').textContent));
  assert.match(await page.textContent('[data-testid=error]'), /no <time>.*export the track with timestamps/);
  await ctx.close();
});

// Event mode for a booth (web/event-mode.js): it presents the page's own comparison, loops by
// itself, pauses on input and resumes, and fills a 1920×1080 screen. node --test tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ART, pageHarness } from './serve.mjs';

const site = pageHarness('pkg/ecoroute_bg.wasm');

/** A booth screen; `query` sets the loop's timing (?event-interval=MS&event-resume=MS). */
const open = (query = '', hash = '') => site.open(1920, 1080, query + hash, { ranked: false });
const slideAt = (page) => page.getAttribute('#event', 'data-slide').then(Number);
const loopMode = (page) => page.getAttribute('#event', 'data-loop');
const slideText = (page) => page.textContent('#event-slide');
const total = async (page) => Number((await page.textContent('#event-pos')).split('/')[1]);
/** Goes (by the Next button) to the slide of `kind` (data-slide of the slide's page). */
async function goTo(page, kind, vehicle) {
  const sel = `#event-slide [data-slide="${kind}"]${vehicle ? `[data-vehicle="${vehicle}"]` : ''}`;
  for (let i = 0; i < 12 && !(await page.$(sel)); i++) await page.click('#event-next');
  await page.waitForSelector(sel);
}
const shot = (page, name) => page.screenshot({ path: path.join(ART, name + '.png') });

test('"Present this comparison" shows the page\'s own routes and car, in plain words, across a few cars', async () => {
  // A long interval: the slides stay where the test puts them.
  const { ctx, page, errors } = await open('?event-interval=600000');
  await page.waitForSelector('[data-testid=ranking] > *');
  // the user's own comparison: an added route and another car
  await page.selectOption('#bundled-select', 'udds.csv');
  await page.click('#bundled-add');
  await page.waitForSelector('[data-testid=ranking] > [data-route="EPA UDDS"]');
  await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
  await page.waitForFunction(() => document.querySelector('[data-testid=ranking] > :first-child')?.dataset.route === 'Through the centre');
  await page.click('[data-testid=present]');
  await page.waitForSelector('#event:not([hidden]) [data-slide=title]');
  assert.match(await slideText(page), /EPA UDDS/);
  assert.match(await slideText(page), /for the BMW i3 \(2014\)/);
  await shot(page, 'event-01-title');
  // the car's slide: its friendly name, all four routes, the thesis' name one click away
  await goTo(page, 'routes', 'BMW i3 (2014)');
  const h2 = await page.textContent('#event-slide h2');
  assert.equal(h2, 'For the BMW i3 (2014)');
  assert.doesNotMatch(h2, /thesis|variant|HEVT/);
  assert.equal(await page.locator('#event-slide .event-card').count(), 4);
  assert.ok(await page.$('#event-slide .event-card[data-route="EPA UDDS"]'), 'the added route is on the slide');
  assert.equal(await page.getAttribute('#event-slide .event-card.best', 'data-route'), 'Through the centre');
  assert.equal(await page.isVisible('#event-slide details.event-about p'), false);
  await page.click('#event-slide details.event-about summary');
  assert.match(await page.textContent('#event-slide details.event-about p'), /2014 BMW i3 BEV/);
  await page.click('#event-slide details.event-about summary');
  await shot(page, 'event-02-routes');
  // the breakdown fills the screen: bars over most of the height, a legend of at least 24 px
  await goTo(page, 'breakdown');
  const bars = await page.locator('#event-slide .ebars').boundingBox();
  assert.ok(bars.height > 1080 * 0.4, `the bars use ${bars.height} px of 1080`);
  const legendPx = await page.$eval('#event-slide .event-legend', (e) => parseFloat(getComputedStyle(e).fontSize));
  assert.ok(legendPx >= 24, `legend ${legendPx} px`);
  const fig = await page.locator('#event-slide .event-figure').boundingBox();
  assert.ok(fig.y + fig.height > 1080 * 0.8, `the breakdown ends at ${fig.y + fig.height} px`);
  await shot(page, 'event-03-breakdown');
  // the same routes for other cars, and whether the car changes the answer
  await goTo(page, 'routes', 'Toyota Camry (2018)');
  assert.equal(await page.getAttribute('#event-slide .event-card.best', 'data-route'), 'Ring road');
  await shot(page, 'event-04-petrol');
  await goTo(page, 'cars');
  const cars = await page.$$eval('#event-slide tbody tr', (trs) => trs.map((tr) => [tr.dataset.vehicle, tr.querySelector('.event-winner').textContent]));
  assert.deepEqual(cars.map((c) => c[0]), ['BMW i3 (2014)', 'Toyota Camry (2018)', 'Chevrolet Volt (2012)']);
  assert.equal(cars[0][1], 'Through the centre');
  assert.equal(cars[1][1], 'Ring road');
  assert.match(await slideText(page), /Does the car change the answer\?/);
  assert.match(await slideText(page), /Yes: Through the centre for the BMW i3 \(2014\); Ring road for the Toyota Camry \(2018\)/);
  await shot(page, 'event-05-cars');
  // no thesis wording in any slide's heading or table of cars
  const n = await total(page);
  while (await slideAt(page) > 0) await page.click('#event-prev');
  for (let i = 0; i < n; i++) {
    const heads = await page.$$eval('#event-slide h2, #event-slide tbody th', (hs) => hs.map((h) => h.firstChild.textContent));
    for (const h of heads) assert.doesNotMatch(h, /thesis|variant|HEVT|Section/, h);
    if (i < n - 1) await page.click('#event-next');
  }
  assert.deepEqual(errors, []);
  // Exit: the page as it was
  await page.click('#event-exit');
  assert.equal(await page.isVisible('[data-testid=ranking]'), true);
  assert.equal(await page.inputValue('[data-testid=vehicle-select]'), 'i3-2014');
  await ctx.close();
});

test('the kiosk loop moves on by itself, pauses on a touch, click or key, and resumes after a quiet while', async () => {
  const { ctx, page, errors } = await open('?event-interval=500&event-resume=1500', '#event');
  await page.waitForSelector('#event:not([hidden]) [data-slide=title]');
  assert.equal(await loopMode(page), 'playing');
  const n = await total(page);
  assert.ok(n >= 5, `${n} slides`);
  // it moves on, and after the last slide starts again
  await page.waitForFunction(() => document.querySelector('#event').dataset.slide === '1', null, { timeout: 3000 });
  await page.waitForFunction((last) => document.querySelector('#event').dataset.slide === String(last), n - 1, { timeout: 10000 });
  await page.waitForFunction(() => document.querySelector('#event').dataset.slide === '0', null, { timeout: 3000 });
  // a click pauses it where it is
  await page.mouse.click(960, 700);
  assert.equal(await loopMode(page), 'paused');
  const at = await slideAt(page);
  await page.waitForTimeout(1000);
  assert.equal(await slideAt(page), at, 'paused: no slide change');
  assert.match(await page.textContent('[data-testid=event-loop]'), /Paused for now/);
  // ... and after 1.5 s without input it plays again
  await page.waitForFunction(() => document.querySelector('#event').dataset.loop === 'playing', null, { timeout: 3000 });
  await page.waitForFunction((a) => document.querySelector('#event').dataset.slide !== String(a), at, { timeout: 3000 });
  // a key pauses it too (and a touch: pointerdown on a touch screen is the same event)
  await page.keyboard.press('Shift');
  assert.equal(await loopMode(page), 'paused');
  await page.waitForFunction(() => document.querySelector('#event').dataset.loop === 'playing', null, { timeout: 3000 });
  // the Pause button holds it until Play
  await page.click('[data-testid=event-play]');
  assert.equal(await loopMode(page), 'held');
  const held = await slideAt(page);
  await page.waitForTimeout(2200);
  assert.equal(await loopMode(page), 'held');
  assert.equal(await slideAt(page), held);
  await page.click('[data-testid=event-play]');
  assert.equal(await loopMode(page), 'playing');
  await page.waitForFunction((a) => document.querySelector('#event').dataset.slide !== String(a), held, { timeout: 3000 });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the full-screen button uses the Fullscreen API, or says how without it', async () => {
  const { ctx, page, errors } = await open('?event-interval=600000', '#event');
  await page.waitForSelector('#event:not([hidden]) [data-slide=title]');
  await page.click('[data-testid=event-fullscreen]');
  await page.waitForFunction(() => document.fullscreenElement || document.querySelector('#event-note').textContent.length > 0);
  const on = await page.evaluate(() => document.fullscreenElement?.id || null);
  if (on) {
    assert.equal(on, 'event');
    assert.equal(await page.textContent('[data-testid=event-fullscreen]'), 'Leave full screen');
    await page.click('[data-testid=event-fullscreen]');
    await page.waitForFunction(() => !document.fullscreenElement);
  }
  // Without the API: a hint instead, and the slides still cover the window.
  await page.evaluate(() => { Element.prototype.requestFullscreen = undefined; });
  await page.click('[data-testid=event-fullscreen]');
  assert.match(await page.textContent('#event-note'), /F11/);
  const box = await page.locator('#event').boundingBox();
  assert.deepEqual([box.width, box.height], [1920, 1080]);
  assert.deepEqual(errors, []);
  await ctx.close();
});

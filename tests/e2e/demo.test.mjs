// The default demo (routes/demo/README.md): the answer depends on the car and on the
// time-versus-energy slider. node --test tests/e2e/ (dist/ built by scripts/build.sh)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { ART, pageHarness } from './serve.mjs';

const site = pageHarness('pkg/ecoroute_bg.wasm');

const open = () => site.open(1280, 900);

const first = (page) => page.getAttribute('[data-testid=ranking] > :first-child', 'data-route');
const answer = (page) => page.textContent('[data-testid=verdict]');
/** Waits until the ranking's first row is `route`; returns the answer sentence. */
async function winnerIs(page, route) {
  await page.waitForFunction((r) => document.querySelector('[data-testid=ranking] > :first-child')?.dataset.route === r, route);
  return answer(page);
}
async function vehicle(page, id) {
  await page.selectOption('[data-testid=vehicle-select]', id);
  await page.waitForFunction((v) => document.querySelector('[data-testid=vehicle-select]').value === v, id);
}
async function slider(page, key) {
  await page.locator('[data-testid=weight-slider]').focus();
  await page.keyboard.press(key);
}

test('the first view: three ways across town, a petrol car, and the longer steady ring road wins', async () => {
  const { ctx, page, errors } = await open();
  const names = await page.$$eval('[data-testid=ranking] > *', (els) => els.map((e) => e.dataset.route));
  assert.deepEqual([...names].sort(), ['Motorway', 'Ring road', 'Through the centre']);
  assert.equal(await page.inputValue('[data-testid=vehicle-select]'), 'camry-2018');
  assert.equal(await page.inputValue('[data-testid=weight-slider]'), '0.5');
  assert.equal(await first(page), 'Ring road');
  assert.match(await answer(page), /^For the .*Camry.*: Ring road uses \d+ % less energy than Through the centre and takes [\d.]+ min less\.$/);
  // the vehicle choice names the car in plain words, with its type
  assert.match(await page.textContent('[data-testid=vehicle-select] option[value="camry-2018"]'), /^Midsize petrol: Toyota Camry \(2018\)$/);
  assert.match(await page.textContent('[data-testid=vehicle-select] option[value="i3-2014"]'), /^Small EV: BMW i3 \(2014\)$/);
  await page.screenshot({ path: path.join(ART, 'demo-01-first-view.png') });
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('the car changes the winner, and so does the slider', async () => {
  const { ctx, page, errors } = await open();
  assert.equal(await first(page), 'Ring road');
  // An EV: regenerative braking and low speeds make the short stop-and-go way through the centre best.
  await vehicle(page, 'i3-2014');
  assert.match(await winnerIs(page, 'Through the centre'), /: Through the centre uses \d+ % less energy than Ring road and takes [\d.]+ min longer\.$/);
  await page.screenshot({ path: path.join(ART, 'demo-02-ev.png') });
  // The slider at "fastest": the motorway, for this car as for any.
  await slider(page, 'Home');
  assert.match(await winnerIs(page, 'Motorway'), /: Motorway uses \d+ % more energy than Ring road and takes [\d.]+ min less\.$/);
  // At "least energy" the EV stays in town; the petrol car keeps the ring road.
  await slider(page, 'End');
  await winnerIs(page, 'Through the centre');
  await vehicle(page, 'camry-2018');
  await winnerIs(page, 'Ring road');
  await slider(page, 'Home');
  await winnerIs(page, 'Motorway');
  assert.deepEqual(errors, []);
  await ctx.close();
});

test('with the slider at "fastest" the motorway wins for every bundled car', async () => {
  const { ctx, page, errors } = await open();
  await slider(page, 'Home');
  const ids = await page.$$eval('[data-testid=vehicle-select] option', (os) => os.map((o) => o.value).filter((v) => v !== '__custom' && !v.includes(':')));
  assert.ok(ids.length >= 9, ids.join(', '));
  for (const id of ids) {
    await vehicle(page, id);
    assert.equal(await winnerIs(page, 'Motorway').then(() => first(page)), 'Motorway', id);
  }
  assert.deepEqual(errors, []);
  await ctx.close();
});

// The diagnosis said in words a driver understands, on real trips: the TU
// Munich i3's winter TripB16 (3 °C, logged heating and A/C 1.45 kW, which
// the diagnosis never sees) calibrated on its summer TripA22, both uploaded
// as they are (10 Hz, `;`, Latin-1). At a laptop's, a phone's and a large
// screen's size the model's one sentence leads the diagnosis view above the
// fold, names the effect in words (kW, heating) without a code name, and the
// tables are folded below it; the figures that are different fits are
// labelled so; the Latin-1 file is a quiet fact, not a note.
// node --test --test-concurrency=1 tests/e2e/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { ART, ROOT, pageHarness } from './serve.mjs';

const site = pageHarness('pkg-diagnose/ecoroute_bg.wasm');

const TRIPS = path.join(ROOT, '../shared/reference/measured/bmw_i3_tum/trips');
const SUMMER = path.join(TRIPS, 'TripA22.csv');
const WINTER = path.join(TRIPS, 'TripB16.csv');
/** Every effect's code name (crates/diagnosis/src/effects.rs) with an underscore: none is a word. */
const CODE_NAMES = ['accessory_power', 'aero_drag', 'rolling_resistance', 'regen_fraction', 'motor_efficiency', 'driveline_loss', 'battery_resistance', 'cold_start', 'fuel_cutoff', 'engine_efficiency', 'engine_friction'];

/** Where an element is on the screen, or null when it is not rendered. */
const box = (page, sel) => page.evaluate((s) => {
  const e = document.querySelector(s);
  if (!e || e.hidden || !e.offsetParent) return null;
  const b = e.getBoundingClientRect();
  return { top: b.top, bottom: b.bottom, height: b.height };
}, sel);

for (const [w, h] of [[1366, 768], [390, 844], [1920, 1080]]) {
  test(`at ${w}×${h} a real winter trip's diagnosis leads with one sentence a driver understands, above the fold`, async (t) => {
    assert.ok(fs.existsSync(WINTER) && fs.existsSync(SUMMER), `${TRIPS} not found: this test needs ../shared/reference next to the repository`);
    const { ctx, page } = await site.open(w, h);
    await page.selectOption('[data-testid=vehicle-select]', 'i3-2014');
    await page.click('[data-testid=tab-diagnose]');
    await page.setInputFiles('[data-testid=calibrate-upload]', SUMMER);
    await page.waitForSelector('#diag-calibrate-name .file-name');
    // Scrolled to the upload, as a user is who chooses the file (on a phone it is below the first screen).
    await page.evaluate(() => document.querySelector('[data-testid=measured-upload]').scrollIntoView({ block: 'center' }));
    const scrolled = await page.evaluate(() => window.scrollY);
    await page.setInputFiles('[data-testid=measured-upload]', WINTER);
    await page.waitForSelector('[data-testid=diagnosis][data-state=done]', { timeout: 180_000 });
    assert.equal(await page.textContent('[data-testid=error]'), '');
    await page.screenshot({ path: path.join(ART, `headline-${w}x${h}.png`) });
    await page.screenshot({ path: path.join(ART, `headline-${w}x${h}-full.png`), fullPage: true });

    const headline = await page.textContent('[data-testid=diagnosis-headline]');
    t.diagnostic(headline);
    assert.match(headline, /^Your i3 used \d+ % more than predicted: most likely about [\d.]+ kW of extra load, at 3 °C probably cabin heating \(± [\d.]+ kW\)\.$/);
    for (const code of CODE_NAMES) assert.ok(!headline.includes(code), `no code name in the headline: ${headline}`);
    // Its kW is the verdict's fit, the one labelled as fitted behind the motor shaft.
    const kw = Number(headline.match(/about ([\d.]+) kW/)[1]);
    const fitted = await page.textContent('[data-testid=verdict-fitted]');
    t.diagnostic(fitted);
    assert.match(fitted, /accessory_power [\d,]+ ± [\d,]+ W added \(behind the motor shaft, fitted on the logged torque\)/);
    const watts = Number(fitted.match(/accessory_power ([\d,]+)/)[1].replace(/,/g, ''));
    assert.ok(Math.abs(watts / 1000 - kw) <= 0.05, `${kw} kW in the sentence, ${watts} W fitted`);
    // The sentence leads the view: above the diagnosis and the uploads, and in the window when the diagnosis is done.
    const [lead, inputs, panel] = [await box(page, '[data-testid=diagnosis-headline]'), await box(page, '#diag-input-panel'), await box(page, '#diagnosis-panel')];
    assert.ok(lead && lead.height > 0, 'the headline is shown');
    assert.ok(lead.top < inputs.top && lead.top < panel.top, `headline at ${lead.top}, uploads at ${inputs.top}, diagnosis at ${panel.top}`);
    assert.ok(lead.top >= -1 && lead.bottom <= h + 1, `headline ${lead.top}–${lead.bottom} px at ${w}×${h} (the uploads had scrolled the page by ${scrolled} px)`);
    // The tables are folded below it, each under its heading; the other fit's table says it is another fit.
    for (const name of ['where', 'candidates']) {
      const fold = page.locator(`[data-testid=fold-${name}]`);
      assert.equal(await fold.getAttribute('open'), null, `${name} folded`);
      assert.equal(await page.isVisible(`[data-testid=fold-${name}] [data-testid=${name}]`), false);
    }
    assert.match(await page.textContent('[data-testid=fold-candidates] summary'), /whole gap, without the split at the shaft/);
    assert.match(await page.textContent('[data-testid=diagnosis]'), /Whole-trip gap after the verdict’s fits on both sides of the motor shaft/);
    await page.click('[data-testid=fold-candidates] summary');
    assert.equal(await page.isVisible('[data-testid=fold-candidates] [data-testid=candidates]'), true);
    assert.match(await page.textContent('[data-testid=candidates] thead'), /Gap after, this candidate alone/);
    // Latin-1 read correctly: a fact of the trip, not among the notes.
    const notes = await page.textContent('[data-testid=diagnosis] .diag-notes');
    assert.ok(!/UTF-8|Latin-1/.test(notes), notes);
    assert.match(await page.textContent('[data-testid=diagnosis] .diag-trip + p'), /read as Latin-1 text \(ISO 8859-1\)/);
    // The sentence belongs to the diagnosis view: not over the route comparison.
    await page.click('[data-testid=tab-compare]');
    assert.equal(await page.isVisible('[data-testid=diagnosis-headline]'), false);
    await page.click('[data-testid=tab-diagnose]');
    assert.equal(await page.isVisible('[data-testid=diagnosis-headline]'), true);
    await ctx.close();
  });
}

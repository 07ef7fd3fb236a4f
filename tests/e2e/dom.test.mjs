// The page's number formats that need no browser: node --test tests/e2e/dom.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { duration } from '../../web/text.js';

test('a duration rounds before it carries the seconds into minutes', () => {
  assert.equal(duration(599.96), '10:00.0'); // EPA US06 (600 s) showed 9:60.0
  assert.equal(duration(599.94), '9:59.9');
  assert.equal(duration(0), '0:00.0');
  assert.equal(duration(61.25), '1:01.3');
  assert.equal(duration(3725.4), '62:05.4');
  assert.equal(duration(Number.NaN), '–');
});

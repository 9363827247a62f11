// Numbers as the page prints them: every minus sign is U+2212, the
// exponent's too, in the formatter and in what the page shows.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, useBrowser } from './harness.mjs';

const env = useBrowser();

test('every minus of a formatted number is a minus sign: −1.5e-7 prints as −1.50e−7', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  const shown = await page.evaluate(async () => {
    const { fixed, minus, num, signed } = await import('/www/format.js');
    return [num(-1.5e-7), num(1.5e-7), num(-12345), num(-0.5), fixed(-0.25, 2), signed(-0.04, 1), signed(2.5, 1), minus('-1-2-3')];
  });
  assert.deepEqual(shown, ['−1.50e−7', '1.50e−7', '−1.23e+4', '−0.5000', '−0.25', '−0.0', '+2.5', '−1−2−3']);
  // On the page: P in SI units (m², rad²) is full of small numbers, negative ones among them.
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  await page.getByRole('button', { name: 'Inside one sample', exact: true }).click();
  await page.getByLabel('SI units').check();
  await page.locator('#inside details summary').click();
  await page.locator('#inside-matrices table').first().waitFor();
  const cells = await page.locator('#inside td').allTextContents();
  assert.ok(cells.some((t) => /^−\d\.\d\de−\d+$/.test(t)), 'a negative number with a negative exponent is shown');
  assert.deepEqual(cells.filter((t) => t.includes('-')), []);
  assert.deepEqual(problems, []);
  await page.close();
});

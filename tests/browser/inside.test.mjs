// Inside one sample: the equations of the sample being filtered, in step
// with Play, Pause and Step; a slider back to any sample made so far.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, useBrowser } from './harness.mjs';

const env = useBrowser();

const button = (page, name) => page.getByRole('button', { name, exact: true });
const title = (page) => page.locator('#inside-title').textContent();

test('the panel follows Step, scrubs back to an earlier contact, shows SI on request, and never breaks', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await button(page, 'Pause').click();
  await button(page, 'Inside one sample').click();
  assert.equal(await button(page, 'Inside one sample').getAttribute('aria-pressed'), 'true');
  assert.equal(await page.locator('#heatmap').isVisible(), false, 'the panel takes the heatmap\'s place');
  let first = await title(page);
  // On a slow machine the first contact may be done, or nearly, before Pause
  // lands: Back then leaves a sample of it for Step to take.
  while (!first.endsWith('next to filter') || Number(first.match(/sample (\d+) of 200/)[1]) > 198) {
    await button(page, 'Back').click();
    first = await title(page);
  }
  const n = Number(first.match(/sample (\d+) of 200/)[1]);
  assert.match(first, /^Inside one sample: Contact 1 · sample \d+ of 200, next to filter$/);
  // What the panel shows as x̂⁺ is what Step makes the estimate.
  const post = await page.locator('#inside-states tbody tr').nth(1).locator('td').nth(2).textContent();
  await button(page, 'Step').click();
  assert.equal(await title(page), `Inside one sample: Contact 1 · sample ${n + 1} of 200, next to filter`);
  const prior = await page.locator('#inside-states tbody tr').nth(1).locator('td').nth(0).textContent();
  assert.equal(prior.split(' ± ')[0], post.split(' ± ')[0]);
  // Fy, Fz and Mx inform; the others have zero rows of H.
  const informs = await page.locator('#inside-channels tbody tr').evaluateAll((trs) => trs.map((tr) => tr.dataset.informs));
  assert.deepEqual(informs, ['false', 'true', 'true', 'true', 'false', 'false']);
  // After a Turn, the slider goes back to contact 1 and Follow returns.
  await page.locator('#speed').fill('100');
  await button(page, 'Play').click();
  await button(page, 'Turn 180°').click();
  await page.waitForFunction(() => document.querySelectorAll('#log > li').length === 2, null, { timeout: 20000 });
  assert.equal(await title(page), 'Inside one sample: Contact 2 · sample 200 of 200');
  await page.locator('#scrub').fill('150');
  assert.equal(await title(page), 'Inside one sample: Contact 1 · sample 150 of 200');
  assert.equal(await button(page, 'Follow').getAttribute('aria-pressed'), 'false');
  await page.getByLabel('SI units').check();
  assert.match(await page.locator('#inside-states tbody tr').nth(1).locator('th').textContent(), /^α \(rad\)$/);
  await page.locator('#inside details summary').click();
  await page.locator('#inside-matrices table').first().waitFor();
  assert.equal(await page.locator('#inside-matrices table').count(), 5);
  await button(page, 'Follow').click();
  assert.equal(await title(page), 'Inside one sample: Contact 2 · sample 200 of 200');
  // The key I closes it, and the heatmap is back.
  await page.keyboard.press('i');
  assert.equal(await page.locator('#heatmap').isVisible(), true);
  assert.deepEqual(problems, []);
  await page.close();
});

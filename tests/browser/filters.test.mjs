// Four filters on the page: the filter selector, and the race of all four
// on the same contacts and samples, their lines in distinct dashes and
// colours in both modes, each with its NIS against its band, and NEES only
// where a truth exists.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { openApp, output, root, useBrowser } from './harness.mjs';

const env = useBrowser();

const button = (page, name) => page.getByRole('button', { name, exact: true });
const statusMain = (page) => page.locator('#status-main').textContent();
const done = (page, n) => page.waitForFunction((n) => document.getElementById('status-main').textContent.startsWith(`Contact ${n} done`), n, { timeout: 30000 });
const drawn = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

/** How many pixels of the traces canvas are within 12 of each colour. */
function countColours(page, colours) {
  return page.evaluate((colours) => {
    const c = document.getElementById('traces');
    const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const counts = colours.map(() => 0);
    for (let i = 0; i < data.length; i += 4) {
      colours.forEach(([r, g, b], k) => {
        if (Math.abs(data[i] - r) <= 12 && Math.abs(data[i + 1] - g) <= 12 && Math.abs(data[i + 2] - b) <= 12) counts[k]++;
      });
    }
    return counts;
  }, colours);
}
const hex = (h) => [1, 3, 5].map((k) => parseInt(h.slice(k, k + 2), 16));

test('the filter selector restarts the run with that filter, and a bad one is refused', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  const select = page.locator('select[name="filter"]');
  assert.deepEqual(await select.locator('option').evaluateAll((o) => o.map((x) => x.value)), ['ekf', 'iekf', 'ukf', 'batch']);
  await select.selectOption('ukf');
  await page.locator('#speed').fill('100');
  await done(page, 1);
  assert.equal(await select.inputValue(), 'ukf');
  await select.selectOption('batch');
  await done(page, 1);
  assert.match(await statusMain(page), /^Contact 1 done/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the race runs the four filters on the same contacts, each line in its own dash and colour, with its NIS', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await button(page, 'Paper sequence 1').click();
  await page.locator('#speed').fill('100');
  await page.keyboard.press('k');
  assert.equal(await button(page, 'Race filters').getAttribute('aria-pressed'), 'true');
  await done(page, 2);
  await button(page, 'Pause').click();
  await drawn(page);
  const rows = page.locator('#race-legend li[data-filter]');
  assert.equal(await rows.count(), 4);
  const texts = await rows.allTextContents();
  for (const [k, name] of ['EKF', 'IEKF', 'UKF', 'Batch'].entries()) {
    assert.match(texts[k], new RegExp(`^${name} \\d\\.\\d\\d [✓✗] · \\d+\\.\\d\\d [✓✗]$`));
    assert.match(await rows.nth(k).getAttribute('title'), /^[A-Za-z ]+: α \d+\.\d+ ± \d\.\d+ °$/);
  }
  assert.match(await page.locator('#race-legend .bands').textContent(), /^NIS · NEES \(\d\.\d\d–\d\.\d\d · ≤ 14\.45\):$/);
  // The traces keep most of their panel.
  const box = await page.locator('#traces').boundingBox();
  assert.ok(box.height >= 240, `traces ${box.height} px high with the legend`);
  // Three dash patterns, none solid, all different; the run's own is solid.
  const dashes = await rows.locator('line').evaluateAll((ls) => ls.map((l) => l.getAttribute('stroke-dasharray')));
  assert.equal(dashes[0], null);
  assert.equal(new Set(dashes.slice(1)).size, 3);
  // Each racer's colour is on the traces canvas, and none with the race off.
  const colours = await rows.locator('line').evaluateAll((ls) => ls.map((l) => l.getAttribute('stroke')));
  const racers = colours.slice(1, 3).map(hex);
  const on = await countColours(page, racers);
  assert.ok(on.every((n) => n > 50), `racer pixels: ${on}`);
  await page.screenshot({ path: join(output, 'race.png') });
  await page.keyboard.press('p');
  await drawn(page);
  const projector = await rows.locator('line').evaluateAll((ls) => ls.map((l) => [l.getAttribute('stroke'), l.getAttribute('stroke-dasharray')]));
  assert.deepEqual(projector.map((p) => p[1]), dashes, 'the same dashes in projector mode');
  assert.notDeepEqual(projector.map((p) => p[0]), colours, 'the projector look has its own colours');
  await page.screenshot({ path: join(output, 'race-projector.png') });
  const inProjector = await page.locator('#traces').boundingBox();
  assert.ok(inProjector.height >= 200, `traces ${inProjector.height} px high in projector mode`);
  const seen = await countColours(page, projector.slice(1, 3).map((p) => hex(p[0])));
  assert.ok(seen.every((n) => n > 50), `racer pixels in projector mode: ${seen}`);
  // A projector window and a laptop's: the header on one row, the status on
  // one line, two filters or more to a legend line, and the charts keep their room.
  // (At 1280×590 the matrix's cells, printed at 18 px, take the status line's
  // row, and the traces keep 176 px.)
  // At 1024×768 the header takes two rows (the screens, the glossary and the notes).
  for (const [width, height, least, lines] of [[1280, 590, 175, 3], [1024, 768, 275, 2]]) {
    await page.setViewportSize({ width, height });
    await drawn(page);
    const traces = await page.locator('#traces').boundingBox();
    await page.screenshot({ path: join(output, `race-projector-${width}x${height}.png`) });
    assert.ok(traces.height >= least, `traces ${Math.round(traces.height)} px high at ${width}×${height} in projector mode`);
    const tops = await rows.evaluateAll((lis) => lis.map((li) => Math.round(li.getBoundingClientRect().top)));
    assert.ok(new Set(tops).size <= lines, `the four filters on ${new Set(tops).size} lines at ${width}×${height}`);
  }
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.keyboard.press('p');
  await button(page, 'Race filters').click();
  await drawn(page);
  assert.equal(await page.locator('#race-legend').isVisible(), false);
  const off = await countColours(page, racers);
  assert.ok(off.every((n) => n < 20), `racer pixels with the race off: ${off}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('racing recorded data shows NIS and no NEES, since there is no truth', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await page.setInputFiles('#csv-files', join(root, 'tests', 'data', 'paper-seq1.csv'));
  await page.locator('#import-run').waitFor();
  for (const [i, move] of ['turn', 'tilt', 'reverse'].entries()) {
    await page.getByRole('combobox', { name: `Move before contact ${i + 2}` }).selectOption(move);
    if (move === 'tilt') await page.getByRole('textbox', { name: `Tilt before contact ${i + 2} (degrees)` }).fill('26');
  }
  await button(page, 'Run recorded data').click();
  await button(page, 'Race filters').click();
  await page.locator('#speed').fill('100');
  await page.waitForFunction(() => document.getElementById('status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  await drawn(page);
  const texts = await page.locator('#race-legend li[data-filter]').allTextContents();
  assert.equal(texts.length, 4);
  for (const t of texts) assert.match(t, /^[A-Za-z ]+ \d\.\d\d [✓✗]$/, 'NIS, and no NEES');
  assert.match(await page.locator('#race-legend .bands').textContent(), /^NIS \(\d\.\d\d–\d\.\d\d\):$/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the Monte Carlo panel compares the filters chosen on the same runs, with ANEES, NIS and time a run', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  for (const name of ['greedy', 'eigen']) await page.locator(`#mc-strategies input[value="${name}"]`).uncheck();
  await page.locator('#mc-filters input[value="iekf"]').check();
  await page.locator('#mc-filters input[value="batch"]').check();
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('40');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
    // The cells as they read (a mark's tooltip, hidden, apart).
  const rows = await page.locator('#mc-table tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((td) => td.innerText.trim().replace(/\s+/g, ' '))));
  assert.deepEqual(rows.map((r) => r[0]), ['random · EKF', 'random · Iterated EKF', 'random · Batch MAP']);
  for (const r of rows) {
    assert.match(r[5], /^\d+\.\d\d [✓✗] \(\d+\.\d\d–\d+\.\d\d\)$/, 'ANEES');
    assert.match(r[6], /^\d\.\d{3} [✓✗] \(\d\.\d{3}–\d\.\d{3}\)$/, 'pooled NIS');
    assert.match(r[8], /^\d+\.\d\d ms$/, 'time a run');
  }
  // The same runs: the same contacts needed, whichever filter.
  assert.equal(new Set(rows.map((r) => r[1])).size <= 2, true, JSON.stringify(rows));
  assert.deepEqual(problems, []);
  await page.close();
});

// The app as a person uses it, in headless Chromium: buttons found by their
// visible names, results read off the page.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir } from 'node:fs/promises';
import { join } from 'node:path';
import { launch, openApp, root, serve } from './harness.mjs';

let server;
let browser;
const output = join(root, 'test-output');

before(async () => {
  server = await serve();
  browser = await launch();
  await mkdir(output, { recursive: true });
});
after(async () => {
  await browser?.close();
  await server?.close();
});

const button = (page, name) => page.getByRole('button', { name, exact: true });
const statusMain = (page) => page.locator('#status-main').textContent();
const logCount = (page) => page.locator('#log > li').count();

async function fastest(page) {
  await page.locator('#speed').fill('100');
}

/** Wait until `n` contacts are in the log and none is being filtered. */
async function contactsDone(page, n) {
  await page.waitForFunction(
    (n) => document.querySelectorAll('#log > li').length === n && !document.querySelector('#status-main').textContent.includes('filtering'),
    n,
    { timeout: 20000 },
  );
}

const pixels = (page, id) => page.evaluate((id) => document.getElementById(id).toDataURL('image/png'), id);

async function notBlank(page, id) {
  return page.evaluate((id) => {
    const c = document.getElementById(id);
    const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    for (let i = 0; i < data.length; i += 4) if (data[i] < 200 || data[i + 1] < 200 || data[i + 2] < 200) ink++;
    return ink / (data.length / 4);
  }, id);
}

test('the page loads with no console error or failed request, and draws', async () => {
  const { page, problems } = await openApp(browser, server.url);
  await contactsDone(page, 1);
  for (const id of ['scene', 'traces', 'heatmap']) {
    assert.ok((await notBlank(page, id)) > 0.01, `${id} canvas is blank`);
  }
  assert.match(await statusMain(page), /^Contact 1 done\. Known: F; only the sum α \+ β \+ γ/);
  for (const name of ['Turn 180°', 'Tilt α', 'Reverse sliding']) {
    assert.equal(await button(page, name).getAttribute('data-excites'), 'true', `${name} is not marked`);
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('pressing Next contact until the page says identified determines all six states', async () => {
  const { page, problems } = await openApp(browser, server.url);
  await fastest(page);
  await contactsDone(page, 1);
  let contacts = 1;
  while (!(await statusMain(page)).startsWith('Identified') && contacts < 10) {
    await button(page, 'Next contact').click();
    contacts += 1;
    await contactsDone(page, contacts);
  }
  assert.match(await statusMain(page), /^Identified: all six uncertainties determined after \d+ contacts$/);
  const statuses = await page.locator('#states tbody td.status').allTextContents();
  assert.deepEqual(statuses, Array(6).fill('determined'));
  // The page said which move it picked and why.
  const reasons = await page.locator('#log .reason').allTextContents();
  assert.ok(reasons.slice(1).every((r) => r.startsWith('picked at random among')), reasons.join('\n'));
  assert.deepEqual(problems, []);
  await page.close();
});

for (const [name, moves, shot] of [
  ['Paper sequence 1', ['Turn 180°', 'Tilt +26°', 'Reverse sliding'], 'app-paper-sequence-1.png'],
  ['Paper sequence 2', ['Reverse sliding', 'Turn 180°', 'Tilt +26°'], 'app-paper-sequence-2.png'],
]) {
  test(`${name} ends identified, with eq. (15) in the first P`, async () => {
    const { page, problems } = await openApp(browser, server.url);
    await fastest(page);
    await button(page, name).click();
    await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
    assert.equal(await logCount(page), 4);
    const headings = await page.locator('#log h3').allTextContents();
    assert.deepEqual(headings, ['Contact 1 — First contact', ...moves.map((m, i) => `Contact ${i + 2} — ${m}`)]);
    const first = await page.locator('#log > li').first().locator('pre').textContent();
    const angleRows = first.split('\n').slice(3, 6).join('\n');
    assert.equal((angleRows.match(/0\.0203/g) ?? []).length, 3, first);
    assert.equal((angleRows.match(/−0\.0102/g) ?? []).length, 6, first);
    if (name === 'Paper sequence 2') {
      // γ is determined right after the Reverse (paper Fig. 10).
      const second = await page.locator('#log > li').nth(1).locator('tr').filter({ hasText: 'status' }).locator('td').allTextContents();
      assert.equal(second[4], 'determined');
    }
    await page.screenshot({ path: join(output, shot) });
    assert.deepEqual(problems, []);
    await page.close();
  });
}

test('the traces and the heatmap change between contacts', async () => {
  const { page } = await openApp(browser, server.url);
  await fastest(page);
  await contactsDone(page, 1);
  const before = { traces: await pixels(page, 'traces'), heatmap: await pixels(page, 'heatmap'), scene: await pixels(page, 'scene') };
  await button(page, 'Turn 180°').click();
  await contactsDone(page, 2);
  await page.waitForFunction(() => !document.querySelector('#scene-caption').textContent.includes('…'));
  assert.notEqual(await pixels(page, 'traces'), before.traces, 'traces did not change');
  assert.notEqual(await pixels(page, 'heatmap'), before.heatmap, 'heatmap did not change');
  assert.notEqual(await pixels(page, 'scene'), before.scene, 'scene did not change');
  // The Turn determined β: its move is no longer marked.
  assert.equal(await button(page, 'Turn 180°').getAttribute('data-excites'), 'false');
  await page.close();
});

test('a bad value in an input shows an error beside it and the session keeps its state', async () => {
  const { page, problems } = await openApp(browser, server.url);
  await fastest(page);
  await contactsDone(page, 1);
  await button(page, 'Reverse sliding').click();
  await contactsDone(page, 2);
  const before = { status: await statusMain(page), log: await page.locator('#log').innerHTML(), traces: await pixels(page, 'traces') };
  const force = page.getByLabel('Force σ (N)');
  const error = force.locator('xpath=following-sibling::span[1]');
  for (const [value, message] of [
    ['-1', 'noise_sigma[0] (Fx) must be a finite number > 0, got -1'],
    ['abc', 'force noise σ: "abc" is not a number'],
    ['0', 'noise_sigma[0] (Fx) must be a finite number > 0, got 0'],
  ]) {
    await force.fill(value);
    await force.press('Tab');
    assert.equal(await error.textContent(), message);
    assert.equal(await force.getAttribute('aria-invalid'), 'true');
    assert.equal(await statusMain(page), before.status);
    assert.equal(await page.locator('#log').innerHTML(), before.log);
    assert.equal(await pixels(page, 'traces'), before.traces);
  }
  const samples = page.getByLabel('Samples per contact');
  await samples.fill('1.5');
  await samples.press('Tab');
  assert.equal(await samples.locator('xpath=following-sibling::span[1]').textContent(), 'samples per contact: expected a whole number ≥ 0, got 1.5');
  assert.equal(await logCount(page), 2);
  // A good value clears the error and starts again with it.
  await force.fill('0.3');
  await force.press('Tab');
  assert.equal(await error.textContent(), '');
  await contactsDone(page, 1);
  assert.deepEqual(problems, []);
  await page.close();
});

test('pause, step and the keyboard', async () => {
  const { page } = await openApp(browser, server.url);
  await contactsDone(page, 1);
  await button(page, 'Pause').click();
  await button(page, 'Play').waitFor();
  await button(page, 'Next contact').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 0 of 200'));
  await button(page, 'Step').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 1 of 200'));
  await page.keyboard.press('s');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 2 of 200'));
  await page.keyboard.press('?');
  assert.equal(await page.locator('#help').getAttribute('open'), '');
  await page.keyboard.press('Escape');
  await page.keyboard.press('2');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Contact 1'));
  await page.close();
});

test('a Monte Carlo batch runs in a worker, reports progress, can be cancelled, and compares strategies', async () => {
  const { page, problems } = await openApp(browser, server.url);
  await contactsDone(page, 1);
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('30000');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => {
    const p = document.getElementById('mc-progress');
    return p.value > 0 && p.value < p.max;
  }, null, { timeout: 20000 });
  // The page keeps animating meanwhile.
  const frames = await page.evaluate(() => window.contactEkf.frameTimes.length);
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction((n) => window.contactEkf.frameTimes.length > n + 20, frames);
  await button(page, 'Cancel').click();
  const cancelled = await page.locator('#mc-status').textContent();
  assert.match(cancelled, /^Cancelled after [\d,]+ of 90,000 runs\.$/);
  assert.equal(await button(page, 'Run Monte Carlo').isEnabled(), true);
  assert.equal(await button(page, 'Cancel').isEnabled(), false);

  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('300');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 30000 });
  const rows = await page.locator('#mc-table tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
  assert.deepEqual(rows.map((r) => r[0]), ['random', 'greedy', 'eigen']);
  const mean = (r) => Number(r[1]);
  assert.ok(mean(rows[1]) < mean(rows[0]) && mean(rows[2]) < mean(rows[0]), JSON.stringify(rows));
  assert.ok((await notBlank(page, 'mc-histogram')) > 0.02, 'histogram is blank');
  const [download] = await Promise.all([page.waitForEvent('download'), button(page, 'Export CSV').click()]);
  assert.equal(download.suggestedFilename(), 'contact-ekf-monte-carlo.csv');
  const csv = await (await import('node:fs/promises')).readFile(await download.path(), 'utf8');
  assert.ok(csv.startsWith('strategy,contacts,runs,share\nrandom,1,0,0.000000\n'), csv.slice(0, 80));
  assert.deepEqual(problems, []);
  await page.close();
});

test('a combined move, the greedy strategy and the consistency check', async () => {
  const { page, problems } = await openApp(browser, server.url);
  await fastest(page);
  await contactsDone(page, 1);
  // The predicted gains show beside the moves.
  assert.match(await button(page, 'Turn 180°').textContent(), /^Turn 180°\+\d+\.\d$/);
  await page.getByRole('combobox', { name: 'Combined move' }).selectOption('turn+reverse');
  await button(page, 'Combine').click();
  await contactsDone(page, 2);
  assert.equal(await page.locator('#log h3').nth(1).textContent(), 'Contact 2 — Turn 180° + Reverse sliding');
  assert.equal(await page.locator('#states tbody tr').nth(1).getAttribute('data-status'), 'determined');

  await page.getByRole('combobox', { name: 'Strategy' }).selectOption('greedy');
  await contactsDone(page, 1);
  for (let n = 2; n <= 3; n++) {
    await button(page, 'Next contact').click();
    await contactsDone(page, n);
  }
  assert.equal(await statusMain(page), 'Identified: all six uncertainties determined after 3 contacts');
  assert.match(await page.locator('#log .reason').nth(1).textContent(), /^largest predicted information gain/);
  assert.match(await page.locator('#consistency').textContent(), /^NEES \d+\.\d ✓ · NIS \d\.\d\d ✓/);

  await button(page, 'Experiment').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  assert.match(await page.locator('#consistency').textContent(), /NEES \d+\.\d ✗.*the model does not fit$/);
  assert.equal(await page.locator('#consistency').getAttribute('data-consistent'), 'false');
  assert.deepEqual(problems, []);
  await page.close();
});

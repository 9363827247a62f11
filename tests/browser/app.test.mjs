// The app as a person uses it, in headless Chromium: buttons found by their
// visible names, results read off the page.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { contactsDone, openApp, output, root, useBrowser } from './harness.mjs';

const env = useBrowser();

const button = (page, name) => page.getByRole('button', { name, exact: true });
const statusMain = (page) => page.locator('#status-main').textContent();
const logCount = (page) => page.locator('#log > li').count();

async function fastest(page) {
  await page.locator('#speed').fill('100');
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
  const { page, problems } = await openApp(env.browser, env.server.url);
  await contactsDone(page, 1, 20000);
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
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await contactsDone(page, 1, 20000);
  let contacts = 1;
  while (!(await statusMain(page)).startsWith('Identified') && contacts < 10) {
    await button(page, 'Next contact').click();
    contacts += 1;
    await contactsDone(page, contacts, 20000);
  }
  assert.match(await statusMain(page), /^Identified: all six uncertainties determined after \d+ contacts$/);
  const statuses = await page.locator('#states .status').allTextContents();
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
    const { page, problems } = await openApp(env.browser, env.server.url);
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
      assert.equal(second[3], 'determined');
    }
    // The information ledger: one row per contact, the move and its gain in nats.
    const ledger = await page.locator('#ledger tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
    assert.deepEqual(ledger.map((r) => r[1]), ['first contact', ...moves]);
    assert.ok(ledger.every((r) => /^\+\d+\.\d$/.test(r[2])), JSON.stringify(ledger));
    await page.screenshot({ path: join(output, shot) });
    assert.deepEqual(problems, []);
    await page.close();
  });
}

test('the traces and the heatmap change between contacts', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await contactsDone(page, 1, 20000);
  const before = { traces: await pixels(page, 'traces'), heatmap: await pixels(page, 'heatmap'), scene: await pixels(page, 'scene') };
  await button(page, 'Turn 180°').click();
  await contactsDone(page, 2, 20000);
  // The Turn's animation has ended when the caption names the turned peg.
  await page.waitForFunction(() => document.querySelector('#scene-caption').textContent === 'Contact 2 · after Turn 180° · peg turned 180°');
  assert.notEqual(await pixels(page, 'traces'), before.traces, 'traces did not change');
  assert.notEqual(await pixels(page, 'heatmap'), before.heatmap, 'heatmap did not change');
  assert.notEqual(await pixels(page, 'scene'), before.scene, 'scene did not change');
  // The Turn determined β: its move is no longer marked.
  assert.equal(await button(page, 'Turn 180°').getAttribute('data-excites'), 'false');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a bad value in an input shows an error beside it and the session keeps its state', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await contactsDone(page, 1, 20000);
  await button(page, 'Reverse sliding').click();
  await contactsDone(page, 2, 20000);
  const before = { status: await statusMain(page), log: await page.locator('#log').innerHTML(), traces: await pixels(page, 'traces') };
  const force = page.getByLabel('Force σ (N)');
  const error = force.locator('xpath=following-sibling::span[1]');
  for (const [value, message] of [
    ['-1', 'Force σ must be a number above 0 N and at most 1000000 N, got "-1"'],
    ['abc', 'Force σ must be a number above 0 N and at most 1000000 N, got "abc"'],
    ['0', 'Force σ must be a number above 0 N and at most 1000000 N, got "0"'],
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
  assert.equal(await samples.locator('xpath=following-sibling::span[1]').textContent(), 'Samples per contact must be a whole number from 2 to 2000, got "1.5"');
  // The page offers what it draws within a frame.
  await samples.fill('500000');
  await samples.press('Tab');
  assert.equal(await samples.locator('xpath=following-sibling::span[1]').textContent(), 'Samples per contact must be a whole number from 2 to 2000, got "500000"');
  // A count past 2³² does not wrap around to a small one.
  await samples.fill('4294967496');
  await samples.press('Tab');
  assert.match(await samples.locator('xpath=following-sibling::span[1]').textContent(), /^Samples per contact must be a whole number from 2 to 2000, got "4294967496"$/);
  const radius = page.getByLabel('Peg radius r (mm)');
  await radius.fill('-3');
  await radius.press('Tab');
  assert.equal(await radius.locator('xpath=following-sibling::span[1]').textContent(), 'Peg radius r must be a number above 0 mm and at most 10000 mm, got "-3"');
  assert.equal(await logCount(page), 2);
  // A good value clears the error and starts again with it.
  await force.fill('0.3');
  await force.press('Tab');
  assert.equal(await error.textContent(), '');
  await contactsDone(page, 1, 20000);
  assert.deepEqual(problems, []);
  await page.close();
});

test('pause, step and the keyboard', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await contactsDone(page, 1, 20000);
  await button(page, 'Pause').click();
  await button(page, 'Play').waitFor();
  await button(page, 'Next contact').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 0 of 200'));
  await button(page, 'Step').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 1 of 200'));
  await page.keyboard.press('s');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 2 of 200'));
  await page.keyboard.press('?');
  await page.locator('#help').waitFor({ state: 'visible' });
  await page.keyboard.press('Escape');
  await page.locator('#help').waitFor({ state: 'hidden' });
  assert.equal(await page.locator('#help').getAttribute('open'), null);
  // Key 2 starts paper sequence 2 from its first contact, which clears the log.
  await page.keyboard.press('2');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Contact 1: first contact')
    && document.querySelectorAll('#log > li').length === 0);
  assert.deepEqual(problems, []);
  await page.close();
});

test('shortcuts work after a click on a button, the slider or a checkbox; a screen reader hears each contact once', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  // Count what the live region says while the first contact is filtered.
  await page.evaluate(() => {
    window.announced = [];
    new MutationObserver(() => window.announced.push(document.getElementById('announce').textContent))
      .observe(document.getElementById('announce'), { childList: true, characterData: true, subtree: true });
  });
  await contactsDone(page, 1, 20000);
  const heard = await page.evaluate(() => window.announced);
  assert.deepEqual(heard, [await page.locator('#announce').textContent()], 'one announcement for the first contact');
  assert.match(heard[0], /^Contact 1 done\. Known: F; only the sum α \+ β \+ γ/);
  // After a mouse click on a button, the letter keys act (Space would press that button again).
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Contact 1: first contact'));
  await page.keyboard.press('s');
  await button(page, 'Play').waitFor();
  assert.match(await statusMain(page), /^Contact 1: first contact — filtering sample \d+ of 200/, 'the sequence did not restart');
  // After a click on the estimate checkbox or the speed slider, keys still act.
  await page.locator('#ghost').click();
  await page.keyboard.press('g');
  assert.equal(await page.locator('#ghost').isChecked(), true);
  await page.locator('#speed').click();
  await page.keyboard.press('g');
  assert.equal(await page.locator('#ghost').isChecked(), false);
  // "Determined" is dark enough to read: 5.9:1 on white.
  await fastest(page);
  await button(page, 'Play').click();
  await contactsDone(page, 1, 20000);
  const colour = await page.locator('#states li[data-status="determined"] .status').first().evaluate((td) => getComputedStyle(td).color);
  assert.equal(colour, 'rgb(0, 115, 79)');
  // From the keyboard, Enter presses the button that has the focus.
  await page.locator('#preset-seq1').focus();
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'preset-seq2');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('Reverse sliding'));
  assert.equal(await page.evaluate(() => document.activeElement.id), 'preset-seq2');
  assert.deepEqual(problems, []);
  await page.close();
});

test('with reduced motion asked for, a move jumps to its new pose instead of swinging over', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await page.emulateMedia({ reducedMotion: 'reduce' });
  await contactsDone(page, 1, 20000);
  await page.evaluate(() => {
    window.captions = [];
    new MutationObserver(() => window.captions.push(document.getElementById('scene-caption').textContent))
      .observe(document.getElementById('scene-caption'), { childList: true, characterData: true, subtree: true });
  });
  await button(page, 'Turn 180°').click();
  await page.waitForFunction(() => document.querySelector('#scene-caption').textContent === 'Contact 2 · after Turn 180° · peg turned 180°');
  const captions = await page.evaluate(() => window.captions);
  assert.ok(captions.length > 0 && captions.every((c) => !c.includes('…')), `captions: ${captions}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('axe-core finds no accessibility violation, before and after a run is identified', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await page.addScriptTag({ path: join(root, 'node_modules', 'axe-core', 'axe.min.js') });
  const violations = () => page.evaluate(async () =>
    (await window.axe.run(document, { resultTypes: ['violations'] })).violations.map((v) => `${v.id} (${v.impact}): ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`));
  await contactsDone(page, 1, 20000);
  assert.deepEqual(await violations(), []);
  await fastest(page);
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  assert.deepEqual(await violations(), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a Monte Carlo batch shared over any number of workers is the one-worker batch, bit for bit', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  const workers = page.getByRole('textbox', { name: 'Workers', exact: true });
  // One worker a core, the page's thread left free.
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  assert.equal(await workers.inputValue(), String(Math.max(1, cores - 1)));
  await page.locator('#mc-filters input[value="ukf"]').check();
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('500');
  const batches = [];
  for (const n of [1, 3, 2]) {
    await workers.fill(String(n));
    await button(page, 'Run Monte Carlo').click();
    await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
    assert.match(await page.locator('#mc-status').textContent(),
      new RegExp(`^Done: 500 runs × 3 strategies × 2 filters in \\d+\\.\\d s on ${n === 1 ? 'one worker' : `${n} workers`}\\.$`));
    const rows = await page.locator('#mc-table tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
    assert.equal(rows.length, 6);
    const { fingerprint, config } = await page.evaluate(() => window.contactEkf.monteCarlo);
    batches.push({ fingerprint, config, rows: rows.map((r) => r.slice(0, 8)) });
  }
  assert.deepEqual(batches[1], batches[0], 'three workers');
  assert.deepEqual(batches[2], batches[0], 'two workers');
  // The batch the page's workers made is the batch runMonteCarlo makes in one call.
  const direct = await page.evaluate(async (config) => (await import('/pkg/contact_ekf.js')).runMonteCarlo(config).fingerprint, batches[0].config);
  assert.equal(direct, batches[0].fingerprint);

  assert.equal(await page.locator('#mc-shown').textContent(), 'The last batch done: 500 runs × 3 strategies × 2 filters.');

  // A count that is not one keeps the last result and says what is wrong, at the field.
  const runsBox = page.getByRole('textbox', { name: 'Runs', exact: true });
  for (const [box, text, message] of [
    [workers, '0', 'Workers must be a whole number from 1 to 64, got "0".'],
    [runsBox, '1e3', 'Runs must be a whole number from 1 to 100,000, got "1e3".'],
  ]) {
    await box.fill(text);
    await button(page, 'Run Monte Carlo').click();
    assert.equal(await page.locator('#mc-status').textContent(), message);
    assert.equal(await page.locator('#mc-status').getAttribute('data-error'), 'true');
    assert.equal(await box.getAttribute('aria-invalid'), '');
    assert.equal(await page.locator('#mc-table tbody tr').count(), 6);
    assert.equal(await button(page, 'Export CSV').isEnabled(), true);
    await box.fill(box === workers ? '2' : '500');
  }
  // Enter in a field runs the batch; meanwhile the last results are greyed.
  await runsBox.press('Enter');
  assert.equal(await page.locator('#mc-results').getAttribute('data-stale'), 'true');
  assert.equal(await runsBox.getAttribute('aria-invalid'), null);
  await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
  assert.equal(await page.locator('#mc-results').getAttribute('data-stale'), 'false');
  // A pooled NIS out of its band is marked as an ANEES is.
  const marked = await page.locator('#mc-table td.bad').allTextContents();
  const unmarked = await page.locator('#mc-table td:not(.bad)').allTextContents();
  assert.ok(marked.every((t) => t.includes('✗')) && !unmarked.some((t) => t.includes('✗')), JSON.stringify(marked));
  assert.deepEqual(problems, []);
  await page.close();
});

test('a Monte Carlo batch runs in a worker, reports progress, can be cancelled, and compares strategies', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await contactsDone(page, 1, 20000);
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('30000');
  await page.getByRole('textbox', { name: 'Workers', exact: true }).fill('2');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => {
    const p = document.getElementById('mc-progress');
    return p.value > 0 && p.value < p.max;
  }, null, { timeout: 20000 });
  assert.equal(page.workers().length, 2);
  assert.match(await page.locator('#mc-status').textContent(), /^[\d,]+ of 30,000 runs on 2 workers$/);
  // The page keeps animating meanwhile.
  const frames = await page.evaluate(() => window.contactEkf.frameTimes.length);
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction((n) => window.contactEkf.frameTimes.length > n + 20, frames);
  // Cancel stops every worker, and the count stays where it stopped.
  const closed = Promise.all(page.workers().map((w) => new Promise((resolve) => w.once('close', resolve))));
  await button(page, 'Cancel').click();
  const cancelled = await page.locator('#mc-status').textContent();
  assert.match(cancelled, /^Cancelled after [\d,]+ of 30,000 runs\.$/);
  await closed;
  assert.equal(page.workers().length, 0);
  assert.equal(await page.locator('#mc-status').textContent(), cancelled);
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
  assert.ok(csv.startsWith('strategy,filter,contacts,runs,share\nrandom,ekf,1,0,0.000000\n'), csv.slice(0, 80));
  assert.deepEqual(problems, []);
  await page.close();
});

test('a combined move, the greedy strategy and the consistency check', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await contactsDone(page, 1, 20000);
  // The predicted gains show beside the moves.
  assert.match(await button(page, 'Turn 180°').textContent(), /^Turn 180°\+\d+\.\d$/);
  await page.getByRole('combobox', { name: 'Combined move' }).selectOption('turn+reverse');
  await button(page, 'Combine').click();
  await contactsDone(page, 2, 20000);
  assert.equal(await page.locator('#log h3').nth(1).textContent(), 'Contact 2 — Turn 180° + Reverse sliding');
  assert.equal(await page.locator('#states li').nth(1).getAttribute('data-status'), 'determined');

  await page.getByRole('combobox', { name: 'Strategy' }).selectOption('greedy');
  await contactsDone(page, 1, 20000);
  for (let n = 2; n <= 3; n++) {
    await button(page, 'Next contact').click();
    await contactsDone(page, n, 20000);
  }
  assert.equal(await statusMain(page), 'Identified: all six uncertainties determined after 3 contacts');
  assert.match(await page.locator('#log .reason').nth(1).textContent(), /^largest predicted information gain/);
  assert.match(await page.locator('#consistency').textContent(), /^NEES \d+\.\d ✓ · NIS \d\.\d\d ✓/);

  await button(page, 'Experiment').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  assert.match(await page.locator('#consistency').textContent(), /NEES \d+\.\d ✗.*: over-confident, the estimate is further from the truth than P claims \(NIS on 3 channels, mean 3\)$/);
  assert.equal(await page.locator('#consistency').getAttribute('data-consistent'), 'false');
  assert.deepEqual(problems, []);
  await page.close();
});

const dataFile = (name) => join(root, 'tests', 'data', name);
const readDownload = async (download) => (await import('node:fs/promises')).readFile(await download.path(), 'utf8');

async function importAndRun(page, files, moves) {
  await page.setInputFiles('#csv-files', files);
  await page.locator('#import-run').waitFor();
  for (const [i, move] of moves.entries()) {
    const [name, tilt] = String(move).split(':');
    await page.getByRole('combobox', { name: `Move before contact ${i + 2}` }).selectOption(name);
    if (tilt) await page.getByRole('textbox', { name: `Tilt before contact ${i + 2} (degrees)` }).fill(tilt);
  }
  await button(page, 'Run recorded data').click();
}

test('recorded wrench files run like simulated ones, and bad files are refused without loss', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await contactsDone(page, 1, 20000);
  const before = { status: await statusMain(page), log: await page.locator('#log').innerHTML() };
  for (const [file, message] of [
    ['bad/not-a-number.csv', 'not-a-number.csv: line 4, column 4 (Mx): "abc" is not a number'],
    ['bad/nan.csv', 'nan.csv: line 2, column 2 (Fy): NaN is not a finite number'],
    ['bad/empty-contact.csv', 'empty-contact.csv: contact 2 has no rows: contacts must be numbered 1, 2, 3, … without gaps'],
  ]) {
    await page.setInputFiles('#csv-files', dataFile(file));
    await page.waitForFunction((m) => document.getElementById('import-error').textContent === m, message);
    assert.equal(await statusMain(page), before.status);
    assert.equal(await page.locator('#log').innerHTML(), before.log);
  }
  await importAndRun(page, dataFile('paper-seq1.csv'), ['turn', 'tilt:26', 'reverse']);
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 20000 });
  assert.equal(await page.locator('#import-error').textContent(), '');
  // The recording fixed the moves: their buttons are off and say why.
  assert.equal(await button(page, 'Turn 180°').isDisabled(), true);
  assert.equal(await page.locator('#moves-note').textContent(), 'The recording fixed the moves: Next contact plays the next recorded contact.');
  assert.match(await button(page, 'Turn 180°').getAttribute('title'), /The recording fixed the moves/);
  const rows = await page.locator('#log > li').first().locator('tr td:first-child').allTextContents();
  assert.ok(!rows.includes('truth'), `recorded data shows a truth row: ${rows}`);
  assert.match(await page.locator('#consistency').textContent(), /^NIS \d\.\d\d ✓/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a log with its own column names is mapped by hand once, and a logger\'s counts, bias and spikes are read right', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await contactsDone(page, 1, 20000);
  const { readFile } = await import('node:fs/promises');
  const text = (await readFile(dataFile('paper-seq1.csv'), 'utf8'))
    .replace('contact,t,Fx,Fy,Fz,Mx,My,Mz', 'contact,time_s,force_1,force_2,force_3,moment_1,moment_2,moment_3');
  const file = { name: 'own-names.csv', mimeType: 'text/csv', buffer: Buffer.from(text) };
  await page.setInputFiles('#csv-files', file);
  const dialog = page.locator('#column-map');
  await dialog.waitFor();
  assert.match(await page.locator('#column-map-why').textContent(), /own-names\.csv: the header on line 1 does not name Fx, Fy, Fz, Mx, My, Mz\./);
  for (const [role, column] of [['Fx', 'force_1'], ['Fy', 'force_2'], ['Fz', 'force_3'], ['Mx', 'moment_1'], ['My', 'moment_2'], ['Mz', 'moment_3'], ['t', 'time_s'], ['contact', 'contact']]) {
    await dialog.locator(`select[data-role="${role}"]`).selectOption(column);
  }
  await page.screenshot({ path: join(output, 'import-column-map.png') });
  await button(page, 'Use these columns').click();
  await page.locator('#import-run').waitFor();
  assert.equal(await page.locator('#import-table tbody tr').count(), 4);
  assert.match(await page.locator('#import-summary').textContent(), /t ← “time_s” in s \(assumed\), Fx ← “force_1” in N \(assumed\).*; a sample every 1 ms\./);
  // The same header again: the map is remembered, no dialog.
  await page.setInputFiles('#csv-files', file);
  await page.locator('#import-table tbody tr').nth(3).waitFor();
  assert.equal(await dialog.isVisible(), false);
  // A unit changed reads the files again, and keeps the moves chosen.
  await page.getByRole('combobox', { name: 'Move before contact 3' }).selectOption('tilt');
  await page.getByRole('textbox', { name: 'Tilt before contact 3 (degrees)' }).fill('-20');
  await page.selectOption('#import-torque-unit', 'N·mm');
  await page.waitForFunction(() => document.getElementById('import-summary').textContent.includes('in N·mm (assumed)'));
  assert.equal(await page.getByRole('combobox', { name: 'Move before contact 3' }).inputValue(), 'tilt');
  assert.equal(await page.getByRole('textbox', { name: 'Tilt before contact 3 (degrees)' }).inputValue(), '-20');
  await page.selectOption('#import-torque-unit', '');
  // A wrong map can be undone: the dialog asks again.
  await button(page, 'Map the columns again').click();
  await dialog.waitFor();
  assert.equal(await dialog.locator('select[data-role="Fy"]').inputValue(), 'force_2');
  await dialog.locator('select[data-role="Fx"]').selectOption('force_1');
  await button(page, 'Use these columns').click();
  await page.waitForFunction(() => document.getElementById('import-summary').textContent.includes('in N·m (assumed)'));
  await importAndRun(page, file, ['turn', 'tilt:26', 'reverse']);
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 20000 });

  // ATI Net F/T's logs in counts: the file says so, and is refused until
  // the counts are given; then it runs to the same end.
  const ati = [1, 2, 3, 4].map((k) => dataFile(`logs/ati-netft-contact-${k}.csv`));
  await page.setInputFiles('#csv-files', ati);
  await page.waitForFunction(() => document.getElementById('import-error').textContent.includes('its readings may be raw counts'));
  await page.selectOption('#import-force-unit', 'counts');
  await page.selectOption('#import-torque-unit', 'counts');
  await page.fill('#import-counts-force', '1000000');
  await page.fill('#import-counts-torque', '1000000');
  // The last field's change reads the chosen files again, with the counts.
  await page.locator('#import-counts-torque').blur();
  await page.locator('#import-table tbody tr').nth(3).waitFor();
  assert.equal(await page.locator('#import-error').textContent(), '');
  await importAndRun(page, ati, ['turn', 'tilt:26', 'reverse']);
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 20000 });
  assert.match(await page.locator('#import-summary').textContent(), /left out “Status \(hex\)”, “RDT Sequence”, “F\/T Sequence”, “Time”/);

  // A biased log with spikes: as it is, not identified; with its tare
  // segment and the gate, identified.
  await page.selectOption('#import-force-unit', '');
  await page.selectOption('#import-torque-unit', '');
  const biased = dataFile('logs/biased-with-tare.csv');
  await importAndRun(page, biased, ['turn', 'tilt:26', 'reverse']);
  await page.waitForFunction(() => /Contact 4 done|Inconsistent|Diverged/.test(document.querySelector('#status-main').textContent), null, { timeout: 20000 });
  assert.doesNotMatch(await statusMain(page), /^Identified/);
  await page.setInputFiles('#csv-files', biased);
  await page.locator('#import-run').waitFor();
  await page.fill('#import-tare', '100');
  await page.check('#import-gate');
  await importAndRun(page, biased, ['turn', 'tilt:26', 'reverse']);
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 20000 });
  await page.screenshot({ path: join(output, 'import-tare-gate.png'), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

test('simulate, export the samples, import them: the same estimates', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await button(page, 'Paper sequence 2').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  const estimates = () => page.locator('#log > li').evaluateAll((lis) => lis.map((li) => li.querySelector('tr:nth-child(2)').textContent + li.querySelector('pre').textContent));
  const simulated = await estimates();
  const [download] = await Promise.all([page.waitForEvent('download'), button(page, 'Export samples CSV').click()]);
  const path = join(output, 'paper-seq2-samples.csv');
  await download.saveAs(path);
  await importAndRun(page, path, ['reverse', 'turn', 'tilt:26']);
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  assert.deepEqual(await estimates(), simulated);

  // The other exports.
  const [json] = await Promise.all([page.waitForEvent('download'), button(page, 'Export JSON').click()]);
  const result = JSON.parse(await readDownload(json));
  assert.equal(result.contacts.length, 4);
  assert.equal(result.contacts[3].trace.estimate.alpha_deg.length, 200);
  const [traces] = await Promise.all([page.waitForEvent('download'), button(page, 'Export traces CSV').click()]);
  assert.equal((await readDownload(traces)).trim().split('\n').length, 1 + 800);
  const [p] = await Promise.all([page.waitForEvent('download'), button(page, 'Export P CSV').click()]);
  assert.match(await readDownload(p), /^contact,row,force_N,alpha_rad,beta_rad,gamma_rad,y_m,z_m\n1,force_N,/);
  const pngs = [];
  page.on('download', (d) => pngs.push(d));
  await button(page, 'Save PNGs for slides').click();
  await page.waitForFunction(() => true);
  for (let i = 0; i < 50 && pngs.length < 3; i++) await page.waitForTimeout(100);
  assert.deepEqual(pngs.map((d) => d.suggestedFilename()).sort(), ['contact-ekf-heatmap.png', 'contact-ekf-scene.png', 'contact-ekf-traces.png']);
  for (const d of pngs) {
    const png = await (await import('node:fs/promises')).readFile(await d.path());
    assert.deepEqual([png.readUInt32BE(16), png.readUInt32BE(20)], [1920, 1080], d.suggestedFilename());
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('a shared link replays the run step for step; a bad link opens the default and says why', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await fastest(page);
  await contactsDone(page, 1, 20000);
  await page.getByRole('textbox', { name: 'Seed', exact: true }).fill('17');
  await page.getByRole('textbox', { name: 'Seed', exact: true }).press('Tab');
  await contactsDone(page, 1, 20000);
  await button(page, 'Next contact').click();
  await contactsDone(page, 2, 20000);
  await button(page, 'Turn 180°').click();
  await contactsDone(page, 3, 20000);
  await button(page, 'Next contact').click();
  await contactsDone(page, 4, 20000);
  await button(page, 'Copy link').click();
  const link = await page.getByRole('textbox', { name: 'Link to this run' }).inputValue();
  assert.match(link, /#run=1&config=/);
  const log = await page.locator('#log').innerHTML();

  const other = await openApp(env.browser, link);
  await contactsDone(other.page, 4, 20000);
  assert.equal(await other.page.locator('#log').innerHTML(), log);
  assert.equal(await other.page.locator('#status-error').textContent(), '');
  await other.page.close();

  for (const [hash, why] of [
    ['#run=1&config=%7Bbad', 'The link was ignored (its config or moves are not JSON); this is the default run.'],
    ['#run=0&config=%7B%7D', 'The link was ignored (it was made by another version: run=0); this is the default run.'],
    ['#run=1&config=%7B%22noise%22%3A1%7D&moves=%5B%5D', 'The link was ignored (noise: unknown field `noise`'],
    ['#run=1&config=%7B%7D&moves=%5B%22spin%22%5D', 'The link was ignored (moves[0]: unknown move "spin"'],
  ]) {
    const bad = await openApp(env.browser, env.server.url + hash);
    await bad.page.waitForFunction((w) => document.getElementById('status-error').textContent.startsWith(w), why);
    await contactsDone(bad.page, 1, 20000);
    await bad.page.close();
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('dist/contact-ekf.html works from file:// with every network request blocked', async () => {
  const context = await env.browser.newContext({ viewport: { width: 1280, height: 720 }, offline: true });
  await context.addInitScript(() => localStorage.setItem('contact-ekf-screen', 'lab'));
  const page = await context.newPage();
  const blocked = [];
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (/^(file|blob|data):/.test(url)) return route.continue();
    blocked.push(url);
    return route.abort();
  });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(`file://${join(root, 'dist', 'contact-ekf.html')}`);
  await page.waitForSelector('body[data-ready="true"]');
  await fastest(page);
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  assert.equal(await logCount(page), 4);
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('50');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 30000 });
  assert.deepEqual(blocked, []);
  assert.deepEqual(errors, []);
  await context.close();
});

// The glossary (every term defined, on hover and focus and in a dialog), the
// Monte Carlo's ✓ and ✗ explained, and the teacher notes, for a person with
// a mouse, a keyboard or a screen reader, in normal and projector mode.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { output, root, useBrowser } from './harness.mjs';

const env = useBrowser();

async function open(size = { width: 1280, height: 590 }, query = '') {
  const mobile = size.width < 500;
  const context = await env.browser.newContext({ viewport: size, deviceScaleFactor: 1, isMobile: mobile, hasTouch: mobile });
  await context.addInitScript(() => localStorage.setItem('contact-ekf-screen', 'lab'));
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.goto(env.server.url + query);
  await page.waitForSelector('body[data-ready="true"]');
  return { page, context, problems };
}

/** The text of the elements an element's aria-describedby names: its accessible description. */
const description = (locator) => locator.evaluate((e) =>
  (e.getAttribute('aria-describedby') ?? '').split(/\s+/).filter(Boolean).map((id) => document.getElementById(id)?.textContent ?? '').join(' '));

/** The tooltips shown. */
const shownTips = (page) => page.evaluate(() => [...document.querySelectorAll('[role="tooltip"]')].filter((t) => !t.hidden && t.getBoundingClientRect().width > 0).map((t) => t.id));

async function firstContact(page) {
  await page.locator('#speed').fill('100');
  await page.waitForFunction(() => document.querySelectorAll('#log > li').length === 1 && !document.querySelector('#status-main').textContent.includes('filtering'), null, { timeout: 30000 });
}

test('the Glossary lists every term the brief names, alphabetically, each under its anchor; the header button and the key D open it', async () => {
  const { page, context, problems } = await open();
  await page.getByRole('button', { name: 'Glossary', exact: true }).click();
  const dialog = page.getByRole('dialog', { name: 'Glossary' });
  assert.ok(await dialog.isVisible());
  const entries = await page.locator('#glossary-list dt').evaluateAll((dts) => dts.map((d) => ({ id: d.id, sort: d.dataset.sort, term: d.textContent })));
  const ids = entries.map((e) => e.id.replace(/^glossary-/, ''));
  for (const id of ['determined', 'undetermined', 'dependency', 'excite', 'gain', 'nats', 'band', 'sigma', 'rho', 'p', 'prior', 'tolerance', 'nees', 'nis',
    'anees', 'bounds', 'joseph', 'ekf', 'iekf', 'ukf', 'batch', 'innovation', 'gain-k', 'turn', 'tilt', 'reverse', 'combined', 'strategy', 'turn-sign', 'theta',
    'si-units', 'monte-carlo', 'power']) assert.ok(ids.includes(id), `no entry ${id}`);
  const sorted = [...entries].sort((a, b) => a.sort.localeCompare(b.sort, 'en', { sensitivity: 'base' }));
  assert.deepEqual(entries.map((e) => e.id), sorted.map((e) => e.id), 'not in alphabetical order');
  const nis = await page.locator('#glossary-nis + dd').textContent();
  assert.match(nis, /mean 3/);
  assert.match(nis, /mean is 6/);
  await page.keyboard.press('Escape');
  assert.ok(!(await dialog.isVisible()));
  await page.keyboard.press('d');
  assert.ok(await dialog.isVisible(), 'the key D opens the glossary');
  await page.keyboard.press('Escape');
  await page.keyboard.press('?');
  assert.match(await page.locator('#keys').textContent(), /DGlossary/);
  assert.deepEqual(problems, []);
  await context.close();
});

test('a marked term shows its definition on hover and on focus, in a tooltip its aria-describedby names; the pointer can move onto it; Escape dismisses it', async () => {
  const { page, context, problems } = await open();
  // Once the first contact is filtered, the key under the traces stays still.
  await firstContact(page);
  const term = page.locator('.key a.term[data-term="band"]');
  assert.match(await description(term), /^±2σ band: .*95%/);
  await term.hover();
  const tip = await term.getAttribute('aria-describedby');
  assert.deepEqual(await shownTips(page), [tip]);
  assert.equal(await page.locator(`#${tip}`).getAttribute('role'), 'tooltip');
  // Hoverable: from the term onto the tooltip, it stays.
  const from = await term.boundingBox();
  const box = await page.locator(`#${tip}`).boundingBox();
  await page.mouse.move(from.x + from.width / 2, box.y + 4, { steps: 4 });
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2, { steps: 4 });
  assert.deepEqual(await shownTips(page), [tip]);
  // Away from both, it goes.
  await page.mouse.move(2, 300);
  assert.deepEqual(await shownTips(page), []);
  await term.hover();
  await page.keyboard.press('Escape');
  assert.deepEqual(await shownTips(page), []);
  await page.mouse.move(2, 300);
  // By keyboard: the focus shows it, Escape hides it, the focus stays.
  await term.focus();
  assert.deepEqual(await shownTips(page), [tip]);
  await page.keyboard.press('Escape');
  assert.deepEqual(await shownTips(page), []);
  assert.equal(await page.evaluate(() => document.activeElement.dataset.term), 'band');
  // Enter opens the glossary at the term.
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'glossary-band');
  assert.equal(new URL(page.url()).hash, '', 'the address keeps no fragment (it holds shared runs)');
  assert.deepEqual(problems, []);
  await context.close();
});

test('the consistency line is a link to the glossary\'s NEES and NIS, its tooltip giving the run\'s bounds', async () => {
  const { page, context, problems } = await open();
  await firstContact(page);
  const line = page.locator('#consistency');
  assert.equal(await line.evaluate((e) => e.tagName), 'A');
  assert.match(await line.textContent(), /^NEES .* · NIS .*/);
  assert.match(await description(line), /NEES \d+\.\d\d ∈ \[\d+\.\d\d, \d+\.\d\d\], NIS .*consistent/);
  await line.click();
  assert.equal(await page.evaluate(() => document.activeElement.id), 'glossary-nees');
  assert.ok(await page.locator('#glossary-nis').isVisible(), 'NIS follows NEES');
  assert.deepEqual(problems, []);
  await context.close();
});

test('each ✓ and ✗ of the Monte Carlo table says what it means, naming the quantity and its band, from the run\'s numbers', async () => {
  const { page, context, problems } = await open({ width: 1280, height: 900 });
  await page.locator('#mc-runs').fill('300');
  for (const s of ['random', 'eigen']) await page.locator(`#mc-strategies input[value="${s}"]`).uncheck();
  await page.locator('#mc-filters input[value="batch"]').check();
  await page.locator('#mc-run').click();
  await page.waitForFunction(() => document.querySelector('#mc-status').textContent.startsWith('Done'), null, { timeout: 120000 });
  const cells = await page.locator('#mc-table td:has(a.verdict)').evaluateAll((tds) => tds.map((td) => {
    const mark = td.querySelector('a.verdict');
    return {
      column: td.cellIndex,
      row: td.parentElement.querySelector('th').textContent,
      value: td.firstChild.textContent.trim(),
      mark: mark.textContent,
      band: td.querySelector('.band').textContent.trim().replace(/^\(|\)$/g, ''),
      tip: document.getElementById(mark.getAttribute('aria-describedby'))?.textContent ?? '',
      role: document.getElementById(mark.getAttribute('aria-describedby'))?.getAttribute('role'),
    };
  }));
  assert.equal(cells.length, 4, 'two rows, two checks each');
  const crosses = cells.filter((c) => c.mark === '✗');
  assert.ok(crosses.some((c) => /EKF/.test(c.row) && c.column === 6), 'the EKF\'s pooled NIS is out of its band over 300 runs');
  for (const c of cells) {
    assert.equal(c.role, 'tooltip');
    assert.ok(c.tip.includes(c.column === 5 ? 'ANEES' : 'pooled NIS'), `${c.row}: ${c.tip}`);
    assert.ok(c.tip.includes(`${c.value} ${c.mark}`) && c.tip.includes(c.band), `${c.row}: "${c.tip}" does not give ${c.value} and ${c.band}`);
    if (c.mark === '✗') assert.match(c.tip, /over-confident|under-confident/);
    else assert.match(c.tip, /consistent/);
  }
  const ekfNis = crosses.find((c) => /EKF/.test(c.row) && c.column === 6);
  assert.match(ekfNis.tip, /EKF is slightly over-confident \(its one linearisation per sample makes P a little too small\)/);
  const summary = await page.locator('#mc-verdicts').textContent();
  assert.match(summary, /EKF: .*pooled NIS ✗ for 1 of 1 strategies .*over-confident/);
  await page.locator('#mc-table a.verdict').nth(1).hover();
  await page.locator('.mc-panel').screenshot({ path: join(output, 'glossary-monte-carlo.png') });
  assert.deepEqual(problems, []);
  await context.close();
});

test('the Teacher notes open from the header, with the lesson plan, the answers and the offline file', async () => {
  const { page, context, problems } = await open();
  await page.getByRole('button', { name: 'Teacher notes', exact: true }).click();
  const dialog = page.getByRole('dialog', { name: 'Teacher notes' });
  assert.ok(await dialog.isVisible());
  for (const heading of ['Learning goals', 'A 50-minute lesson', 'Discussion questions, with answers', 'Known traps', 'Running the app without a network']) {
    assert.ok(await dialog.getByRole('heading', { name: heading, exact: true }).isVisible(), heading);
  }
  assert.match(await dialog.textContent(), /dist\/contact-ekf\.html/);
  assert.deepEqual(problems, []);
  await context.close();
});

test('axe-core finds no serious or critical violation in the Glossary and the Teacher notes, normal and projector, at 1280×590 and 390×844', async () => {
  for (const size of [{ width: 1280, height: 590 }, { width: 390, height: 844 }]) {
    for (const query of ['', '?projector']) {
      const { page, context, problems } = await open(size, query);
      await page.addScriptTag({ path: join(root, 'node_modules', 'axe-core', 'axe.min.js') });
      for (const [name, id] of [['Glossary', 'glossary'], ['Teacher notes', 'teacher-notes']]) {
        await page.getByRole('button', { name, exact: true }).click();
        await page.locator(`#${id}`).screenshot({ path: join(output, `${id}-${size.width}x${size.height}${query ? '-projector' : ''}.png`) });
        const violations = await page.evaluate(async (id) =>
          (await window.axe.run(`#${id}`, { resultTypes: ['violations'] })).violations
            .filter((v) => v.impact === 'serious' || v.impact === 'critical')
            .map((v) => `${v.id} (${v.impact}): ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`), id);
        assert.deepEqual(violations, [], `${name} at ${size.width}×${size.height} ${query || 'normal'}`);
        await page.keyboard.press('Escape');
      }
      // The page with its marked terms and tooltips, one of them shown.
      await page.locator('a.term').first().focus();
      const page_violations = await page.evaluate(async () =>
        (await window.axe.run(document, { resultTypes: ['violations'] })).violations
          .filter((v) => v.impact === 'serious' || v.impact === 'critical')
          .map((v) => `${v.id} (${v.impact}): ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`));
      assert.deepEqual(page_violations, [], `the page at ${size.width}×${size.height} ${query || 'normal'}`);
      assert.deepEqual(problems, []);
      await context.close();
    }
  }
});

// The page where it is used: a phone, a laptop, a projector window, big
// monitors; projector mode; the keyboard alone; a screen reader; forced
// colours. Screenshots of every size go to test-output/ for a person to look at.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { contactsDone, output, root, useBrowser } from './harness.mjs';

const env = useBrowser();

const SIZES = [
  { name: 'phone', width: 390, height: 844, mobile: true },
  { name: 'laptop', width: 1024, height: 768 },
  { name: 'projector window', width: 1280, height: 590 },
  { name: 'laptop', width: 1366, height: 768 },
  { name: 'monitor', width: 1920, height: 1080 },
  { name: 'monitor', width: 2560, height: 1440 },
];

/** The page at `size`, on the Lab unless `screen` says another (null: as a newcomer opens it). */
async function open(size, query = '', extra = {}, screen = 'lab') {
  const context = await env.browser.newContext({
    viewport: { width: size.width, height: size.height },
    deviceScaleFactor: size.mobile ? 3 : 1,
    isMobile: Boolean(size.mobile),
    hasTouch: Boolean(size.mobile),
    ...extra,
  });
  if (screen) await context.addInitScript((name) => localStorage.setItem('contact-ekf-screen', name), screen);
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.goto(env.server.url + query);
  await page.waitForSelector('body[data-ready="true"]');
  return { page, context, problems };
}

const button = (page, name) => page.getByRole('button', { name, exact: true });
const statusMain = (page) => page.locator('#status-main').textContent();

async function fastest(page) {
  await page.locator('#speed').fill('100');
}


async function identified(page) {
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
}

/** What a person sees of the layout. */
function layout(page) {
  return page.evaluate(() => {
    const box = (e) => { const r = e.getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height, bottom: r.bottom, right: r.right }; };
    const visible = (e) => { const r = e.getBoundingClientRect(); return r.width > 0 && r.height > 0 && getComputedStyle(e).visibility !== 'hidden'; };
    const buttons = [...document.querySelectorAll('button')].filter(visible).filter((b) => !b.closest('dialog'));
    const overlaps = [];
    for (let i = 0; i < buttons.length; i++) {
      for (let j = i + 1; j < buttons.length; j++) {
        const a = buttons[i].getBoundingClientRect();
        const b = buttons[j].getBoundingClientRect();
        // Buttons in a row that scrolls sideways are clipped, not overlapping.
        const clipped = (e, r) => { const n = e.closest('nav'); if (!n) return false; const c = n.getBoundingClientRect(); return r.right > c.right + 1 || r.left < c.left - 1; };
        if (clipped(buttons[i], a) || clipped(buttons[j], b)) continue;
        if (a.left < b.right - 1 && b.left < a.right - 1 && a.top < b.bottom - 1 && b.top < a.bottom - 1) {
          overlaps.push(`${buttons[i].textContent.trim() || buttons[i].id} / ${buttons[j].textContent.trim() || buttons[j].id}`);
        }
      }
    }
    const targets = [...document.querySelectorAll('button, select, input:not([type=checkbox]):not([type=radio]):not([type=file]), label:has(input[type=checkbox])')]
      .filter(visible).filter((e) => !e.closest('dialog') && !e.closest('.visually-hidden'))
      .map((e) => ({ what: e.id || e.textContent.trim().slice(0, 30), ...box(e) }));
    const canvases = [...document.querySelectorAll('.stage canvas')].map((c) => {
      const r = c.getBoundingClientRect();
      return { id: c.id, sharp: c.width === Math.max(1, Math.round(r.width * devicePixelRatio)) && c.height === Math.max(1, Math.round(r.height * devicePixelRatio)), ...box(c) };
    });
    return {
      innerWidth, innerHeight,
      scrollWidth: document.documentElement.scrollWidth,
      overlaps,
      targets,
      canvases,
      next: box(document.getElementById('next')),
      moves: [...document.querySelectorAll('#moves button')].map(box),
    };
  });
}

/** The smallest font size of visible text within the first screen. */
function smallestText(page) {
  return page.evaluate(() => {
    let smallest = { size: Infinity, text: '' };
    const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
    for (let n = walker.nextNode(); n; n = walker.nextNode()) {
      const e = n.parentElement;
      if (!n.textContent.trim() || e.closest('.visually-hidden, dialog, script, style, option')) continue;
      const range = document.createRange();
      range.selectNodeContents(n);
      const r = range.getBoundingClientRect();
      if (r.width === 0 || r.height === 0 || r.top >= innerHeight || r.bottom <= 0) continue;
      const size = parseFloat(getComputedStyle(e).fontSize);
      if (size < smallest.size) smallest = { size, text: n.textContent.trim().slice(0, 40) };
    }
    return smallest;
  });
}

for (const size of SIZES) {
  test(`layout at ${size.width}×${size.height} (${size.name}): no sideways scroll, no overlaps, the first screen holds what it must`, async () => {
    for (const mode of ['normal', 'projector']) {
      const { page, context, problems } = await open(size, mode === 'projector' ? '?projector' : '');
      await fastest(page);
      await button(page, 'Paper sequence 1').click();
      await identified(page);
      await page.waitForTimeout(300);
      const l = await layout(page);
      const at = `${size.width}×${size.height} ${mode}`;
      assert.equal(l.innerWidth, size.width, `${at}: the page lays out ${l.innerWidth} px wide`);
      assert.ok(l.scrollWidth <= size.width, `${at}: horizontal scroll, ${l.scrollWidth} px wide`);
      assert.deepEqual(l.overlaps, [], `${at}: buttons overlap`);
      for (const c of l.canvases) assert.ok(c.sharp, `${at}: ${c.id} is not drawn at the device pixel ratio`);
      if (size.mobile) {
        const small = l.targets.filter((t) => t.h < 44 || t.w < 44);
        assert.deepEqual(small.map((t) => `${t.what} ${Math.round(t.w)}×${Math.round(t.h)}`), [], `${at}: touch targets under 44 px`);
        for (const c of l.canvases) assert.ok(c.w >= size.width - 40, `${at}: ${c.id} is ${c.w} px wide, not the full width`);
      } else {
        for (const c of l.canvases) {
          assert.ok(c.bottom <= l.innerHeight && c.h > 60, `${at}: ${c.id} (${Math.round(c.y)}–${Math.round(c.bottom)}) is not on the first screen`);
        }
        assert.ok(l.next.bottom <= l.innerHeight, `${at}: Next contact ends at ${l.next.bottom}`);
        for (const m of l.moves) assert.ok(m.bottom <= l.innerHeight, `${at}: a move button ends at ${m.bottom}`);
      }
      await page.screenshot({ path: join(output, `layout-${size.width}x${size.height}-${mode}.png`) });
      assert.deepEqual(problems, []);
      await context.close();
    }
  });
}

test('on a big monitor the canvases grow with the space', async () => {
  const widths = [];
  for (const size of [SIZES[4], SIZES[5]]) {
    const { page, context } = await open(size);
    widths.push(await page.evaluate(() => ['scene', 'traces', 'heatmap'].map((id) => document.getElementById(id).getBoundingClientRect().width)));
    await context.close();
  }
  for (let i = 0; i < 3; i++) assert.ok(widths[1][i] > widths[0][i] * 1.2, `canvas ${i}: ${widths[0][i]} → ${widths[1][i]}`);
});

test('projector mode: no text under 18 px on the first screen, heavier and darker charts, and A−/A+ scale the text', async () => {
  const size = { width: 1280, height: 720 };
  const { page, context, problems } = await open(size);
  await contactsDone(page, 1);
  const normal = await smallestText(page);
  const before = await page.locator('#traces').evaluate((c) => c.toDataURL());
  await button(page, 'Projector').click();
  assert.equal(await button(page, 'Projector').getAttribute('aria-pressed'), 'true');
  await page.waitForTimeout(200);
  const projected = await smallestText(page);
  assert.ok(projected.size >= 18, `projector text of ${projected.size} px: "${projected.text}"`);
  assert.notEqual(await page.locator('#traces').evaluate((c) => c.toDataURL()), before, 'the traces were not redrawn');
  // The key P turns it off again, and A+ makes every text larger.
  await page.keyboard.press('p');
  assert.equal(await button(page, 'Projector').getAttribute('aria-pressed'), 'false');
  assert.equal((await smallestText(page)).size, normal.size);
  await button(page, 'A+ larger text').click();
  assert.ok((await smallestText(page)).size > normal.size);
  await button(page, 'A− smaller text').click();
  await button(page, 'A− smaller text').click();
  assert.ok((await smallestText(page)).size < normal.size);
  // The choice is kept for the next visit.
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.ok((await smallestText(page)).size < normal.size);
  assert.deepEqual(problems, []);
  await context.close();
});

test('axe-core finds no serious or critical violation in either mode after a preset has run, nor under forced colours', async () => {
  const desk = { width: 1280, height: 720 };
  for (const [size, query, media] of [[desk, '', {}], [desk, '?projector', {}], [desk, '', { forcedColors: 'active' }], [SIZES[0], '', {}], [SIZES[1], '?projector', {}]]) {
    const { page, context, problems } = await open(size, query);
    await page.emulateMedia(media);
    await page.addScriptTag({ path: join(root, 'node_modules', 'axe-core', 'axe.min.js') });
    await fastest(page);
    await button(page, 'Paper sequence 2').click();
    await identified(page);
    const violations = await page.evaluate(async () =>
      (await window.axe.run(document, { resultTypes: ['violations'] })).violations
        .filter((v) => v.impact === 'serious' || v.impact === 'critical')
        .map((v) => `${v.id} (${v.impact}): ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`));
    assert.deepEqual(violations, [], `${size.width}×${size.height} ${query || 'normal'} ${JSON.stringify(media)}`);
    assert.deepEqual(problems, []);
    await context.close();
  }
});

test('under forced colours the selected view, the ±2σ swatch and each state\'s status stay distinguishable', async () => {
  const { page, context } = await open({ width: 1280, height: 720 });
  await page.emulateMedia({ forcedColors: 'active' });
  await contactsDone(page, 1);
  const look = (selector, pseudo = null) => page.locator(selector).first().evaluate((e, p) => {
    const s = getComputedStyle(e, p);
    return { bg: s.backgroundColor, border: s.borderTopWidth + ' ' + s.borderTopColor, content: s.content };
  }, pseudo);
  const pressed = await look('#views button[aria-pressed="true"]');
  const other = await look('#views button[aria-pressed="false"]');
  assert.notDeepEqual(pressed, other, 'the selected view looks like the others');
  assert.match((await look('#views button[aria-pressed="true"]', '::before')).content, /✓/);
  const band = await look('.swatch.band');
  assert.notEqual(band.bg, 'rgba(0, 0, 0, 0)', 'the ±2σ swatch has no colour');
  const marks = await page.locator('#states .status').evaluateAll((es) => es.map((e) => getComputedStyle(e, '::before').content + e.textContent));
  assert.match(marks[0], /✓.*determined/);
  assert.match(marks[1], /↔.*linked to/);
  await context.close();
});

test('the keyboard: Space presses the focused control and is Pause / Play on the page, shortcuts after the slider and the lists, and they can be turned off', async () => {
  const { page, context, problems } = await open({ width: 1280, height: 720 });
  await contactsDone(page, 1);
  const playing = async () => (await page.locator('#play').textContent()) === 'Pause';
  const spaceToggles = async (what) => {
    const was = await playing();
    await page.keyboard.press(' ');
    await page.waitForFunction((was) => (document.getElementById('play').textContent === 'Pause') !== was, was);
    assert.notEqual(await playing(), was, `Space after ${what}`);
  };
  // A button: Space presses it again, as the platform does.
  await button(page, 'Turn 180°').click();
  await page.keyboard.press(' ');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Contact 3'));
  // A click on the page lets the focus go: Space is Pause / Play.
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await spaceToggles('a click on the page');
  await page.locator('#views button').nth(1).click();
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await spaceToggles('a view button and a click on the page');
  // The estimate checkbox: Space ticks it, the run plays on as it was.
  await page.locator('#ghost').click();
  const before = await playing();
  await page.keyboard.press(' ');
  assert.equal(await page.locator('#ghost').isChecked(), true, 'Space did not tick the box');
  assert.equal(await playing(), before);
  // A list chosen with the mouse (a pointer down on it, the focus, then the choice) lets the focus go.
  const combined = page.getByRole('combobox', { name: 'Combined move' });
  await combined.dispatchEvent('pointerdown');
  await combined.focus();
  await combined.selectOption('tilt+reverse');
  assert.equal(await page.evaluate(() => document.activeElement === document.body), true);
  await spaceToggles('the combined-move list');
  // After the slider and a list, the letter keys still act.
  await page.locator('#speed').click();
  await page.keyboard.press('v');
  assert.equal(await page.locator('#views button[aria-pressed="true"]').textContent(), 'Relative');
  await page.getByRole('combobox', { name: 'Strategy' }).dispatchEvent('pointerdown');
  await page.getByRole('combobox', { name: 'Strategy' }).focus();
  await page.getByRole('combobox', { name: 'Strategy' }).selectOption('greedy');
  await contactsDone(page, 1);
  await page.keyboard.press('n');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Contact 2'));
  // While typing in a field, letters are text.
  await page.getByRole('textbox', { name: 'Seed', exact: true }).focus();
  await page.keyboard.press('n');
  assert.match(await statusMain(page), /^Contact 2/);
  // The help lists every key; a box there turns the single-key shortcuts off.
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('?');
  await page.locator('#help').waitFor({ state: 'visible' });
  const listed = await page.locator('#keys dt').allTextContents();
  for (const k of ['N', 'T', 'A', 'R', 'C', 'U', 'Space', 'S', 'B', 'P', 'F', '?']) assert.ok(listed.includes(k), `the help does not list ${k}`);
  await page.getByLabel('Single-key shortcuts on').uncheck();
  await page.keyboard.press('Escape');
  await page.locator('#help').waitFor({ state: 'hidden' });
  const status = await statusMain(page);
  const was = await playing();
  for (const key of ['n', ' ', 'v', '?', 'p']) await page.keyboard.press(key);
  await page.waitForTimeout(200);
  assert.equal(await playing(), was);
  assert.equal(await page.locator('#help').getAttribute('open'), null);
  // No contact was made (the one being filtered may finish meanwhile).
  const contactOf = (text) => text.match(/^Contact (\d+)/)?.[1];
  assert.equal(contactOf(await statusMain(page)), contactOf(status));
  assert.equal(await page.locator('#views button[aria-pressed="true"]').textContent(), 'Relative');
  // Kept off across visits, and turned on again.
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await button(page, 'Keys').click();
  assert.equal(await page.getByLabel('Single-key shortcuts on').isChecked(), false);
  await page.getByLabel('Single-key shortcuts on').check();
  await page.keyboard.press('Escape');
  await page.locator('#help').waitFor({ state: 'hidden' });
  await page.keyboard.press('v');
  assert.equal(await page.locator('#views button[aria-pressed="true"]').textContent(), 'Correlation');
  assert.deepEqual(problems, []);
  await context.close();
});

test('a skip link leads to the controls, and the full-screen button fills the screen', async () => {
  const { page, context, problems } = await open({ width: 1280, height: 720 });
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.textContent), 'Skip to the controls');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'controls');
  // The controls are on the first screen: the page neither scrolls nor takes the jump for a link.
  assert.deepEqual(await page.evaluate(() => [scrollY, location.hash]), [0, '']);
  assert.equal(await page.locator('#status-error').textContent(), '');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'next');
  await button(page, 'Full screen').click();
  await page.waitForFunction(() => document.fullscreenElement === document.documentElement);
  await page.keyboard.press('f');
  await page.waitForFunction(() => document.fullscreenElement === null);
  assert.deepEqual(problems, []);
  await context.close();
});

const exported = async (page) => {
  const [download] = await Promise.all([page.waitForEvent('download'), button(page, 'Export JSON').click()]);
  return JSON.parse(await readFile(await download.path(), 'utf8'));
};

test('Undo takes back the last contact bit for bit, Back a sample, and Reset all restores the defaults', async () => {
  const { page, context, problems } = await open({ width: 1280, height: 720 });
  const fresh = { settings: await page.locator('#settings').evaluate((f) => [...document.querySelectorAll('[form="settings"]')].map((i) => `${i.name}=${i.value}`)) };
  await fastest(page);
  await contactsDone(page, 1);
  fresh.json = await exported(page);
  await button(page, 'Turn 180°').click();
  await contactsDone(page, 2);
  const two = await exported(page);
  await button(page, 'Next contact').click();
  await contactsDone(page, 3);
  assert.notEqual((await exported(page)).fingerprint, two.fingerprint);
  await button(page, 'Undo contact').click();
  await contactsDone(page, 2);
  const undone = await exported(page);
  assert.equal(undone.fingerprint, two.fingerprint);
  assert.deepEqual(undone, two);
  // Back, paused: one sample at a time, across into the contact before.
  await button(page, 'Pause').click();
  await button(page, 'Back').click();
  assert.match(await statusMain(page), /^Contact 2: Turn 180° — filtering sample 199 of 200/);
  await page.keyboard.press('b');
  assert.match(await statusMain(page), /filtering sample 198 of 200/);
  await page.keyboard.press('s');
  await page.keyboard.press('s');
  await contactsDone(page, 2);
  assert.deepEqual(await exported(page), two);
  // Reset all: settings, strategy, view, speed and seed as the page opened.
  await page.getByRole('textbox', { name: 'Seed', exact: true }).fill('5');
  await page.getByRole('textbox', { name: 'Seed', exact: true }).press('Tab');
  await page.getByRole('combobox', { name: 'Strategy' }).selectOption('eigen');
  await page.locator('#views button').nth(2).click();
  await button(page, 'Reset all').click();
  assert.deepEqual(await page.locator('#settings').evaluate(() => [...document.querySelectorAll('[form="settings"]')].map((i) => `${i.name}=${i.value}`)), fresh.settings);
  assert.equal(await page.locator('#views button[aria-pressed="true"]').textContent(), 'Raw P');
  assert.equal(await page.locator('#speed').inputValue(), '48');
  await contactsDone(page, 1);
  assert.equal((await exported(page)).fingerprint, fresh.json.fingerprint);
  assert.deepEqual(problems, []);
  await context.close();
});

test('a screen reader hears each contact once and the canvases describe what they show', async () => {
  const { page, context, problems } = await open({ width: 1280, height: 720 });
  await page.evaluate(() => {
    window.announced = [];
    new MutationObserver(() => window.announced.push(document.getElementById('announce').textContent))
      .observe(document.getElementById('announce'), { childList: true, characterData: true, subtree: true });
  });
  await fastest(page);
  await button(page, 'Paper sequence 1').click();
  await identified(page);
  const heard = await page.evaluate(() => window.announced);
  // Reset to the preset, then four contacts, the last of them identified.
  assert.ok(heard.length <= 5, `${heard.length} announcements: ${heard.join(' | ')}`);
  assert.match(heard.at(-1), /^Identified: all six uncertainties determined after 4 contacts/);
  const label = (id) => page.locator(`#${id}`).getAttribute('aria-label');
  assert.match(await label('scene'), /^Contact 4, after Reverse sliding, peg turned 180°\. The peg touches the surface at a contact angle α of/);
  assert.match(await label('traces'), /^Estimates ± σ at contact 4, sample 200 of 200/);
  assert.match(await label('heatmap'), /^The error covariance P at contact 4.*What P says: known F, α, β, γ, y, z/);
  assert.deepEqual(problems, []);
  await context.close();
});

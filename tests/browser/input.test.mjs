// Keys, live regions and the per-contact screen as a person at the keyboard
// or with a screen reader meets them, in headless Chromium.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { contactsDone, openApp, useBrowser } from './harness.mjs';

const env = useBrowser();

const button = (page, name) => page.getByRole('button', { name, exact: true });
const statusMain = (page) => page.locator('#status-main').textContent();


/** Every text the element `id` shows from now on, in `window.heard[id]`. */
async function listen(page, id) {
  await page.evaluate((id) => {
    window.heard ??= {};
    const list = (window.heard[id] = []);
    const node = document.getElementById(id);
    new MutationObserver((records) => { for (const _ of records) list.push(node.textContent); }).observe(node, { childList: true, characterData: true, subtree: true });
  }, id);
}

test('a focused drop-down keeps its keys: letters choose an option, no shortcut fires', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await contactsDone(page, 1);
  const strategy = page.locator('select[name="strategy"]');
  await strategy.focus();
  const labels = await strategy.evaluate((s) => Object.fromEntries([...s.options].map((o) => [o.value, o.textContent])));
  // G would hide the estimate; in the list it picks the option it starts.
  await page.keyboard.press('g');
  assert.equal(await page.locator('#ghost').isChecked(), true, 'G hid the estimated pose');
  assert.match(labels[await strategy.inputValue()], /^g/i, 'G did not choose in the list');
  // E would load the Experiment (its scripted strategy), the run lost.
  // (Type-ahead may read "ge", which names no option: the choice stays.)
  await page.keyboard.press('e');
  assert.notEqual(await strategy.inputValue(), 'scripted', 'E loaded the Experiment');
  assert.equal(await page.evaluate(() => document.activeElement.name), 'strategy');
  // I would open Inside one sample; in the filter list it picks the Iterated EKF.
  const filter = page.locator('select[name="filter"]');
  await filter.focus();
  await page.keyboard.press('i');
  assert.equal(await page.locator('#inside').isHidden(), true, 'I opened Inside one sample');
  assert.equal(await filter.inputValue(), 'iekf');
  // Space is the list's, not Pause / Play.
  const playing = await page.locator('#play').textContent();
  await page.keyboard.press(' ');
  assert.equal(await page.locator('#play').textContent(), playing, 'Space in a list paused or played the run');
  await page.keyboard.press('Escape');
  assert.deepEqual(problems, []);
  await page.close();
});

test('Space presses a focused button or summary; on the page body and on a canvas it plays or pauses', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await contactsDone(page, 1);
  // On the body: Pause.
  await page.evaluate(() => document.activeElement?.blur());
  await page.keyboard.press(' ');
  await button(page, 'Play').waitFor();
  // On a focused button: that button, and the run stays paused.
  await page.locator('#help-open').focus();
  await page.keyboard.press(' ');
  await page.locator('#help').waitFor({ state: 'visible' });
  await page.keyboard.press('Escape');
  await page.locator('#help').waitFor({ state: 'hidden' });
  assert.equal(await button(page, 'Play').count(), 1, 'Space on a button played the run');
  // Space on the Step button steps, one sample a press.
  await button(page, 'Next contact').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 0 of 200'));
  await page.locator('#step').focus();
  await page.keyboard.press(' ');
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.includes('filtering sample 1 of 200'));
  assert.equal(await button(page, 'Play').count(), 1);
  // A summary opens its details.
  await page.locator('#inside-open').click();
  const summary = page.locator('#inside summary');
  await summary.focus();
  await page.keyboard.press(' ');
  assert.equal(await page.locator('#inside details').evaluate((d) => d.open), true, 'Space did not open the details');
  assert.equal(await button(page, 'Play').count(), 1);
  await page.locator('#inside-open').click();
  // A checkbox ticks, reached by mouse or by Tab.
  await page.locator('#ghost').click();
  await page.keyboard.press(' ');
  assert.equal(await page.locator('#ghost').isChecked(), true, 'Space did not tick the box');
  assert.equal(await button(page, 'Play').count(), 1);
  // On the scene's canvas: Play again.
  await page.locator('#scene').evaluate((c) => { c.tabIndex = -1; c.focus(); });
  await page.keyboard.press(' ');
  await button(page, 'Pause').waitFor();
  // The Keys dialog says so.
  assert.match(await page.locator('#help').textContent(), /Space plays or pauses when no control has the focus/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a Monte Carlo batch announces its start, each quarter and its end, not every chunk', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await contactsDone(page, 1);
  await listen(page, 'mc-status');
  await page.evaluate(() => {
    window.bar = 0;
    new MutationObserver(() => window.bar++).observe(document.getElementById('mc-progress'), { attributes: true, attributeFilter: ['value'] });
  });
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('3000');
  await page.getByRole('textbox', { name: 'Workers', exact: true }).fill('2');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
  const heard = await page.evaluate(() => window.heard['mc-status']);
  // Start, 25 %, 50 %, 75 %, the end: five at most, whatever the speed.
  assert.ok(heard.length <= 5, `${heard.length} announcements: ${JSON.stringify(heard)}`);
  assert.match(heard[0], /^0 of 3,000 runs on 2 workers$/);
  assert.match(heard.at(-1), /^Done: 3,000 runs/);
  // The progress bar still moves chunk by chunk.
  assert.ok((await page.evaluate(() => window.bar)) > 10, 'the progress bar moved too seldom');
  assert.deepEqual(problems, []);
  await page.close();
});

test('across paper sequence 1 the live region says which contact and what it changed', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await listen(page, 'announce');
  await page.locator('#speed').fill('100');
  await button(page, 'Paper sequence 1').click();
  await contactsDone(page, 4);
  // From the sequence's first contact on (the page's own first one may come before).
  const all = await page.evaluate(() => window.heard.announce);
  const from = all.findLastIndex((t) => t.startsWith('Contact 1 done') && t.endsWith('The next move of the sequence follows.'));
  const heard = [...new Set(all.slice(from))];
  assert.equal(heard.length, 4, JSON.stringify(heard));
  assert.match(heard[1], /^Contact 2 done\. .*The Turn 180° determined β, y, z\./);
  assert.match(heard[2], /^Contact 3 done\. .*The Tilt \+26° determined nothing new\./);
  assert.match(heard[3], /^Identified: .*The Reverse sliding determined α, γ\./);
  assert.equal(await page.locator('#scene-caption').textContent(), 'Contact 4 · after Reverse sliding · peg turned 180°');
  assert.deepEqual(problems, []);
  await page.close();
});

/** What the screen shows of the run: the scene's caption and description,
 *  the states strip, the consistency line, the heatmap's pixels and words. */
const screen = (page) => page.evaluate(() => ({
  caption: document.getElementById('scene-caption').textContent,
  scene: document.getElementById('scene').getAttribute('aria-label'),
  states: document.getElementById('states').textContent,
  consistency: document.getElementById('consistency').textContent,
  heatmap: document.getElementById('heatmap').toDataURL('image/png'),
  heatWords: document.getElementById('heatmap').getAttribute('aria-label'),
}));

test('Per contact moves the whole screen to the contact browsed, and back to the run', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await page.locator('#speed').fill('100');
  await button(page, 'Paper sequence 1').click();
  await contactsDone(page, 4);
  // The run as it stood when contact 2 was done, live: Undo twice.
  await button(page, 'Undo contact').click();
  await contactsDone(page, 3);
  await button(page, 'Undo contact').click();
  await contactsDone(page, 2);
  await page.waitForFunction(() => document.getElementById('scene-caption').textContent.startsWith('Contact 2'));
  const two = await screen(page);
  assert.equal(two.caption, 'Contact 2 · after Turn 180° · peg turned 180°');
  // Contact 3 made and filtered: the screen is contact 3's.
  await button(page, 'Next contact').click();
  await contactsDone(page, 3);
  await page.waitForFunction(() => document.getElementById('scene-caption').textContent.startsWith('Contact 3'));
  const three = await screen(page);
  for (const key of ['caption', 'states', 'heatmap', 'heatWords']) assert.notEqual(three[key], two[key], key);
  // Per contact, one back: contact 2 everywhere, P beside its figure.
  await page.evaluate(() => document.activeElement?.blur());
  await page.keyboard.press('w');
  await page.keyboard.press(',');
  await page.waitForFunction(() => document.getElementById('figure-which').textContent.endsWith('2 of 3'));
  await page.waitForFunction((url) => document.getElementById('heatmap').toDataURL('image/png') === url, two.heatmap);
  await page.waitForFunction((caption) => document.getElementById('scene-caption').textContent === caption, two.caption);
  assert.deepEqual(await screen(page), two);
  // In another view of P, that view of contact 2.
  await page.keyboard.press('v');
  await page.waitForFunction(() => document.getElementById('heatmap').getAttribute('aria-label').startsWith('The correlations ρ of P'));
  assert.match(await page.locator('#heatmap').getAttribute('aria-label'), /at contact 2, sample 200 of 200/);
  await page.keyboard.press('v');
  await page.waitForFunction(() => document.getElementById('heatmap').getAttribute('aria-label').startsWith('P relative to the prior'));
  assert.match(await page.locator('#heatmap').getAttribute('aria-label'), /at contact 2, sample 200 of 200/);
  await page.keyboard.press('v');
  await page.keyboard.press('v');
  await page.keyboard.press('v');
  await page.waitForFunction(() => document.getElementById('heatmap').getAttribute('aria-label').startsWith('The error covariance P'));
  // Following the current contact again, or leaving Per contact: the live run.
  await page.keyboard.press('.');
  await page.waitForFunction(() => document.getElementById('figure-which').textContent.endsWith('3 of 3'));
  // (Per contact's figure keeps its own layout, so the heatmap's canvas may
  // differ in size here: its words say what it shows; its pixels are
  // compared below, once Per contact is left.)
  await page.waitForFunction((words) => document.getElementById('heatmap').getAttribute('aria-label') === words, three.heatWords);
  // The scene's caption follows on its next frame.
  await page.waitForFunction((caption) => document.getElementById('scene-caption').textContent === caption, three.caption);
  const { heatmap: _, ...followed } = await screen(page);
  const { heatmap: __, ...live } = three;
  assert.deepEqual(followed, live);
  await page.keyboard.press(',');
  await page.waitForFunction(() => document.getElementById('scene-caption').textContent.startsWith('Contact 2'));
  await page.keyboard.press('w');
  await page.waitForFunction(() => document.getElementById('scene-caption').textContent.startsWith('Contact 3'));
  await page.waitForFunction((url) => document.getElementById('heatmap').toDataURL('image/png') === url, three.heatmap);
  await page.waitForFunction((caption) => document.getElementById('scene-caption').textContent === caption, three.caption);
  assert.deepEqual(await screen(page), three);
  assert.deepEqual(problems, []);
  await page.close();
});

// Uncertainty you can see and the paper's figures: the ellipse view and its
// pair selector, the rotatable α β γ ellipsoid, the per-contact figures with
// the paper's numbers and their PNGs, and the Paper vs this implementation
// dialog; in both modes and with the keyboard.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { openApp, output, root, useBrowser } from './harness.mjs';

const env = useBrowser();

const button = (page, name) => page.getByRole('button', { name, exact: true });
const label = (page) => page.locator('#heatmap').getAttribute('aria-label');
const pixels = (page, id) => page.evaluate((id) => document.getElementById(id).toDataURL(), id);
/** Wait until the frame loop has drawn what the last action asked for. */
const drawn = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

async function firstContact(page) {
  await page.locator('#speed').fill('100');
  await page.waitForFunction(() => document.getElementById('status-main').textContent.startsWith('Contact 1 done'), null, { timeout: 20000 });
  await button(page, 'Pause').click();
}

test('the ellipse view draws the chosen pair, y–z first, and keeps the earlier contacts', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await firstContact(page);
  await button(page, '2σ ellipse').click();
  await drawn(page);
  assert.equal(await page.locator('#pair').isVisible(), true, 'the pair selector shows with the ellipse view');
  assert.equal(await page.locator('#pair').inputValue(), '4,5');
  const yz = await label(page);
  assert.match(yz, /^2σ ellipse of y and z, the semi-axes after contact 1: \d+\.\d+ by 0\.\d+ mm\. Earlier, carried into this contact: prior: 16\.000 by 16\.000 mm\.$/);
  const yzPixels = await pixels(page, 'heatmap');
  // The second choice, α–β; every pair is offered.
  assert.equal(await page.locator('#pair option').count(), 15);
  assert.deepEqual((await page.locator('#pair option').allTextContents()).slice(0, 2), ['y – z', 'α – β']);
  await page.selectOption('#pair', '1,2');
  await drawn(page);
  assert.match(await label(page), /^2σ ellipse of α and β, the semi-axes after contact 1: 20\.000 by 11\.\d+°/);
  assert.notEqual(await pixels(page, 'heatmap'), yzPixels);
  // After the Turn, β is determined: the α–β ellipse collapses to a line along α.
  await button(page, 'Play').click();
  await button(page, 'Turn 180°').click();
  await page.waitForFunction(() => document.getElementById('status-main').textContent.startsWith('Contact 2 done'), null, { timeout: 20000 });
  await drawn(page);
  const turned = await label(page);
  assert.match(turned, /the semi-axes after contact 2 \(Turn\): \d+\.\d+ by 0\.\d+°\. Earlier, carried into this contact: prior: 20\.000 by 20\.000°; after contact 1: /);
  await page.screenshot({ path: join(output, 'ellipse-after-turn.png') });
  // Another view hides the selector and gives the heatmap its words back.
  await button(page, 'Raw P').click();
  await drawn(page);
  assert.equal(await page.locator('#pair').isVisible(), false);
  assert.match(await label(page), /^The error covariance P at /);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the α β γ ellipsoid turns by drag and arrow keys, shows the plane of the dependency, and reads the same in projector mode', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await firstContact(page);
  await button(page, 'α β γ 3-D').click();
  await drawn(page);
  assert.match(await label(page), /^2σ ellipsoid of α, β, γ, after contact 1: semi-axes 20\.00°, 20\.00°, 0\.\d+°; the remaining dependency is the plane α \+ β \+ γ = C\.$/);
  const before = await pixels(page, 'heatmap');
  // The canvas takes the focus with Tab order and turns with the arrow keys.
  assert.equal(await page.locator('#heatmap').getAttribute('tabindex'), '0');
  await page.locator('#heatmap').focus();
  await page.keyboard.press('ArrowRight');
  await drawn(page);
  const turned = await pixels(page, 'heatmap');
  assert.notEqual(turned, before, 'an arrow key turns the view');
  await page.keyboard.press('Home');
  await drawn(page);
  assert.equal(await pixels(page, 'heatmap'), before, 'Home brings the first view back');
  const box = await page.locator('#heatmap').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 20, { steps: 4 });
  await page.mouse.up();
  await drawn(page);
  assert.notEqual(await pixels(page, 'heatmap'), before, 'a drag turns the view');
  await page.screenshot({ path: join(output, 'ellipsoid-first-contact.png') });
  // In projector mode no text on either view is under 18 CSS px.
  await page.evaluate(() => {
    const sizes = (window.heatText = []);
    const fill = CanvasRenderingContext2D.prototype.fillText;
    CanvasRenderingContext2D.prototype.fillText = function (...args) {
      if (this.canvas.id === 'heatmap') sizes.push(parseFloat(this.font.match(/([\d.]+)px/)[1]) / devicePixelRatio);
      return fill.apply(this, args);
    };
  });
  await button(page, 'Projector').click();
  await drawn(page);
  await page.screenshot({ path: join(output, 'ellipsoid-projector.png') });
  assert.match(await label(page), /plane α \+ β \+ γ = C/);
  await button(page, '2σ ellipse').click();
  await drawn(page);
  await page.screenshot({ path: join(output, 'ellipse-projector.png') });
  const sizes = await page.evaluate(() => window.heatText);
  assert.ok(sizes.length > 10 && Math.min(...sizes) >= 18, `projector text: ${Math.min(...sizes)} px`);
  await button(page, 'Projector').click();
  assert.deepEqual(problems, []);
  await page.close();
});

test('per contact, each contact is a figure with the paper\'s number while a preset plays, browsed with , and . and saved as a PNG', async () => {
  const context = await env.browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
  await context.addInitScript(() => localStorage.setItem('contact-ekf-screen', 'lab'));
  const page = await context.newPage();
  await page.goto(env.server.url);
  await page.waitForSelector('body[data-ready="true"]');
  await page.locator('#speed').fill('100');
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction(() => document.getElementById('status-main').textContent.startsWith('Contact 3 done'), null, { timeout: 30000 });
  await button(page, 'Pause').click();
  const whole = await pixels(page, 'traces');
  await page.keyboard.press('w');
  assert.equal(await page.locator('#per-contact').getAttribute('aria-pressed'), 'true');
  assert.equal(await page.locator('#figure-which').textContent(), 'Fig. 7 · 3 of 3');
  assert.match(await page.locator('#traces').getAttribute('aria-label'), /^Fig\. 7, on its own axes\. Estimates/);
  await drawn(page);
  assert.notEqual(await pixels(page, 'traces'), whole);
  await page.keyboard.press(',');
  assert.equal(await page.locator('#figure-which').textContent(), 'Fig. 6 · 2 of 3');
  await button(page, 'Previous contact').click();
  assert.equal(await page.locator('#figure-which').textContent(), 'Fig. 5 · 1 of 3');
  assert.equal(await button(page, 'Previous contact').isDisabled(), true);
  const [download] = await Promise.all([page.waitForEvent('download'), button(page, 'PNG').click()]);
  assert.equal(download.suggestedFilename(), 'contact-ekf-fig-5.png');
  const png = await (await import('node:fs/promises')).readFile(await download.path());
  assert.deepEqual([...png.subarray(1, 4)].map((c) => String.fromCharCode(c)).join(''), 'PNG');
  assert.equal(png.readUInt32BE(16), 1920);
  await page.screenshot({ path: join(output, 'figure-5.png') });
  // The last figure follows the run; W goes back to the whole run.
  await page.keyboard.press('.');
  await page.keyboard.press('.');
  assert.equal(await page.locator('#figure-which').textContent(), 'Fig. 7 · 3 of 3');
  await page.keyboard.press('w');
  assert.equal(await page.locator('#figure-nav').isVisible(), false);
  await context.close();
});

test('Paper vs this implementation opens from the header and the notes, lists every row, and passes axe-core', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  await page.addScriptTag({ path: join(root, 'node_modules', 'axe-core', 'axe.min.js') });
  await button(page, 'vs paper').click();
  const dialog = page.locator('#paper');
  assert.equal(await dialog.isVisible(), true);
  const topics = await dialog.locator('#paper-table tbody th').allTextContents();
  assert.equal(topics.length, 17);
  assert.ok(topics.includes('Eqs. 15–19 together: one model?'), topics.join(' | '));
  // The fit of the unstated parameters: one column a Turn map, one row a parameter or an equation.
  const fit = dialog.locator('#fit-table');
  await fit.scrollIntoViewIfNeeded();
  assert.equal(await fit.isVisible(), true);
  assert.deepEqual(await fit.locator('thead th').allTextContents(),
    ['what', 'presets (paper-eq11)', 'paper-eq11 fit', 'fixed-force-direction fit', 'geometry fit']);
  const fitRows = await fit.locator('tbody th').allTextContents();
  assert.ok(fitRows.includes('r, peg radius') && fitRows.includes('eq. 19: entries printed as the paper\'s (largest residual)'), fitRows.join(' | '));
  const eq17 = await fit.locator('tr', { has: page.locator('th', { hasText: /^eq\. 17: entries/ }) }).locator('td').allTextContents();
  assert.equal(eq17.length, 4);
  assert.ok(eq17.every((c) => /^\d+ of 36 \(\d+\.\d\)$/.test(c)), eq17.join(' | '));
  // The maps side by side, the residuals, and the Turn's derivation.
  assert.equal(await dialog.locator('#maps-table tbody tr').count() > 5, true);
  assert.equal(await dialog.locator('#residual-table tbody tr').count(), 4);
  assert.match(await dialog.locator('#turn-derivation').textContent(), /z′ = z − 2r sin β/);
  assert.ok(topics.includes('Eq. 15: F entry, and the F entries of eqs. 17–19') && topics.includes('Sequence 2: contacts needed'), topics.join(' | '));
  const seq2 = await dialog.locator('tr', { has: page.locator('th', { hasText: 'Sequence 2: contacts needed' }) }).locator('td').allTextContents();
  assert.deepEqual(seq2.slice(0, 2), ['4', 'identified after contact 3']);
  // Keys stay with the dialog: N makes no contact while it is open (the
  // first one may finish meanwhile, as it plays on).
  await page.keyboard.press('n');
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  assert.match(await page.locator('#status-main').textContent(), /^Contact 1\b/);
  const violations = await page.evaluate(async () =>
    (await window.axe.run(document.getElementById('paper'), { resultTypes: ['violations'] })).violations
      .filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => v.id));
  assert.deepEqual(violations, []);
  await page.screenshot({ path: join(output, 'paper-dialog.png') });
  await page.keyboard.press('Escape');
  assert.equal(await dialog.isVisible(), false);
  await button(page, 'Paper vs this implementation: every printed number').click();
  assert.equal(await dialog.isVisible(), true);
  await page.setViewportSize({ width: 390, height: 844 });
  const widths = await dialog.locator('.table-box').evaluateAll((boxes) => boxes.map((d) => d.scrollWidth <= d.clientWidth + 1));
  assert.deepEqual(widths, [true, true, true, true], 'on a phone the rows of every table stack and nothing runs off the side');
  await page.screenshot({ path: join(output, 'paper-dialog-phone.png') });
  await page.keyboard.press('Escape');
  assert.deepEqual(problems, []);
  await page.close();
});

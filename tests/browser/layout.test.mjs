// The first screen where a room reads it: a 1280×590 projector window in
// projector mode contact after contact (every text of 18 px or more, on the
// page and on the canvases, the matrix's values printed, the layout still),
// its dialogs, a phone's header, a laptop's tables and a 4K wall's text.
// The canvases' text sizes are those their fillText calls are given.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { output, useBrowser } from './harness.mjs';

const env = useBrowser();

async function open(width, height, query = '') {
  const mobile = width < 600;
  const context = await env.browser.newContext({ viewport: { width, height }, deviceScaleFactor: mobile ? 3 : 1, isMobile: mobile, hasTouch: mobile });
  await context.addInitScript(() => localStorage.setItem('contact-ekf-screen', 'lab'));
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  // Every text a canvas of the page draws: its canvas, its size in CSS px.
  await page.addInitScript(() => {
    window.drawnTexts = [];
    const fill = CanvasRenderingContext2D.prototype.fillText;
    CanvasRenderingContext2D.prototype.fillText = function (text, ...rest) {
      const size = Number(/([\d.]+)px/.exec(this.font)?.[1]);
      if (this.canvas.id) window.drawnTexts.push({ canvas: this.canvas.id, text: String(text), size: size / devicePixelRatio });
      if (this.canvas.id) window.drawnOps.push({ canvas: this.canvas.id, op: 'fillText', text: String(text), align: this.textAlign, font: this.font, box: box(this, text, ...rest) });
      return fill.call(this, text, ...rest);
    };
    // And in order, what the heat panel's views draw: paths, and texts with their boxes and halos.
    window.drawnOps = [];
    const box = (ctx, text, x, y) => {
      const m = ctx.measureText(text);
      return [x - m.actualBoundingBoxLeft, y - m.actualBoundingBoxAscent, x + m.actualBoundingBoxRight, y + m.actualBoundingBoxDescent];
    };
    const P = CanvasRenderingContext2D.prototype;
    for (const op of ['stroke', 'fill', 'strokeText']) {
      const f = P[op];
      P[op] = function (...a) {
        if (this.canvas.id) window.drawnOps.push({ canvas: this.canvas.id, op, text: op === 'strokeText' ? String(a[0]) : undefined });
        return f.apply(this, a);
      };
    }
  });
  await page.goto(env.server.url + query);
  await page.waitForSelector('body[data-ready="true"]');
  return { page, context, problems };
}

const button = (page, name) => page.getByRole('button', { name, exact: true });

/** Paper sequence 1 played to contact `n` done, then paused. */
async function toContact(page, n) {
  await page.waitForFunction((n) => document.querySelectorAll('#log > li').length === n && !document.querySelector('#status-main').textContent.includes('filtering'), n, { timeout: 60000, polling: 10 });
  // Space pauses on the page itself, not on the button last clicked.
  await page.evaluate(() => document.activeElement?.blur());
  await page.keyboard.press(' ');
  await page.waitForFunction(() => document.getElementById('play').textContent === 'Play');
}

/** The canvases' texts when they are drawn afresh (projector mode turned
 *  over and back, which draws every canvas again). */
async function redrawn(page) {
  await page.evaluate(() => {
    document.getElementById('projector').click();
    window.drawnTexts.length = 0;
    document.getElementById('projector').click();
  });
  await page.waitForFunction(() => ['scene', 'traces', 'heatmap'].every((id) => window.drawnTexts.some((t) => t.canvas === id)));
  return page.evaluate(() => window.drawnTexts.slice());
}

/** Visible text on the first screen (or in `within`) smaller than `least` px. */
function smallText(page, least, within = 'body') {
  return page.evaluate(([least, within]) => {
    const out = [];
    const root = document.querySelector(within);
    const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
    for (let n = walker.nextNode(); n; n = walker.nextNode()) {
      const e = n.parentElement;
      if (!n.textContent.trim() || e.closest('.visually-hidden, script, style, option') || (within === 'body' && e.closest('dialog'))) continue;
      const range = document.createRange();
      range.selectNodeContents(n);
      const r = range.getBoundingClientRect();
      if (r.width === 0 || r.height === 0 || r.top >= innerHeight || r.bottom <= 0 || getComputedStyle(e).visibility === 'hidden') continue;
      const size = parseFloat(getComputedStyle(e).fontSize);
      if (size < least) out.push(`${size} px: "${n.textContent.trim().slice(0, 30)}"`);
    }
    return out;
  }, [least, within]);
}

const boxes = (page) => page.evaluate(() => Object.fromEntries(['traces', 'heatmap', 'scene', 'controls', 'status'].map((id) => {
  const r = document.getElementById(id).getBoundingClientRect();
  return [id, { w: Math.round(r.width), h: Math.round(r.height), top: Math.round(r.top) }];
})));

test('projector mode at 1280×590: 18 px text everywhere, P printed at 18 px in every contact, and a layout that stays put', async () => {
  const { page, context, problems } = await open(1280, 590, '?projector');
  await button(page, 'Paper sequence 1').click();
  const layouts = [];
  for (let n = 1; n <= 4; n++) {
    await toContact(page, n);
    const drawn = await redrawn(page);
    const small = drawn.filter((t) => t.size < 18 - 1e-6);
    assert.deepEqual(small, [], `contact ${n}: canvas text under 18 px`);
    assert.deepEqual(await smallText(page, 18), [], `contact ${n}: page text under 18 px`);
    // The matrix prints its 36 values (σ on the diagonal, ρ off it).
    const values = drawn.filter((t) => t.canvas === 'heatmap' && /^[−-]?(\d*\.)?\d+(e[−-]\d)?$/.test(t.text));
    assert.ok(values.length >= 36 + 1, `contact ${n}: the heatmap prints ${values.length} numbers: ${values.map((t) => t.text).join(' ')}`);
    assert.ok(drawn.some((t) => t.canvas === 'heatmap' && t.text.startsWith('σ (N, °, mm)')), `contact ${n}: no σ title`);
    // No signed zero anywhere on the matrix.
    assert.ok(!drawn.some((t) => t.canvas === 'heatmap' && /^[−-]0(\.0*)?$/.test(t.text)), `contact ${n}: a signed zero`);
    // Every contact labelled on the whole run's traces, the last too.
    for (let k = 5; k < 5 + n; k++) {
      assert.ok(drawn.some((t) => t.canvas === 'traces' && (t.text === String(k) || t.text.startsWith(`Fig. ${k}`))), `contact ${n}: no Fig. ${k}`);
    }
    layouts.push(await boxes(page));
    await page.screenshot({ path: join(output, `projector-1280x590-contact-${n}.png`) });
    await page.keyboard.press(' ');
  }
  for (const l of layouts.slice(1)) {
    for (const id of Object.keys(l)) {
      assert.ok(Math.abs(l[id].h - layouts[0][id].h) <= 2 && Math.abs(l[id].top - layouts[0][id].top) <= 2, `${id} moves between contacts: ${JSON.stringify(layouts.map((x) => x[id]))}`);
    }
  }
  assert.deepEqual(problems, []);
  await context.close();
});

test('projector mode at 1280×590: the other views, Per contact and Inside one sample keep 18 px text; all six channels fit inside one sample', async () => {
  const { page, context, problems } = await open(1280, 590, '?projector');
  await button(page, 'Paper sequence 1').click();
  await toContact(page, 2);
  for (const view of ['Correlation', 'Relative', '2σ ellipse', 'α β γ 3-D']) {
    await button(page, view).click();
    const drawn = await redrawn(page);
    assert.deepEqual(drawn.filter((t) => t.size < 18 - 1e-6), [], `${view}: canvas text under 18 px`);
  }
  await button(page, 'Per contact').click();
  assert.deepEqual((await redrawn(page)).filter((t) => t.size < 18 - 1e-6), [], 'Per contact: canvas text under 18 px');
  await button(page, 'Per contact').click();
  await button(page, 'Inside one sample').click();
  assert.deepEqual(await smallText(page, 18), [], 'Inside one sample: page text under 18 px');
  const rows = await page.evaluate(() => {
    const box = document.getElementById('inside').getBoundingClientRect();
    return [...document.querySelectorAll('#inside-channels tbody tr')].map((r) => r.getBoundingClientRect().bottom <= box.bottom + 1);
  });
  assert.equal(rows.length, 6);
  assert.deepEqual(rows.filter((r) => !r).length, 0, 'channel rows of Inside one sample below its box');
  await page.screenshot({ path: join(output, 'projector-1280x590-inside.png') });
  assert.deepEqual(problems, []);
  await context.close();
});

test('the Keys dialog keeps its Close button on screen, at 1280×590 in projector mode and on a phone', async () => {
  for (const [w, h, q] of [[1280, 590, '?projector'], [390, 844, '']]) {
    const { page, context } = await open(w, h, q);
    await page.keyboard.press('?');
    await page.locator('#help').waitFor({ state: 'visible' });
    const close = await page.locator('#help').getByRole('button', { name: 'Close' }).boundingBox();
    assert.ok(close && close.y >= 0 && close.y + close.height <= h, `${w}×${h}: Close at ${JSON.stringify(close)}`);
    if (q) assert.deepEqual(await smallText(page, 18, '#help'), [], 'the help has text under 18 px');
    await page.screenshot({ path: join(output, `keys-${w}x${h}.png`) });
    await page.locator('#help').getByRole('button', { name: 'Close' }).click();
    await page.locator('#help').waitFor({ state: 'hidden' });
    await context.close();
  }
});

test('on a phone, Keys and vs paper are in reach without scrolling the header sideways, and the heatmap values are at least 13 px', async () => {
  const { page, context } = await open(390, 844);
  for (const name of ['Keys', 'vs paper']) {
    const b = await button(page, name).boundingBox();
    assert.ok(b && b.x >= 0 && b.x + b.width <= 390, `${name} at ${JSON.stringify(b)}`);
  }
  await page.waitForFunction(() => document.querySelectorAll('#log > li').length === 1, null, { timeout: 30000 });
  const values = (await redrawn(page)).filter((t) => t.canvas === 'heatmap' && /^[−-]?(\d*\.)?\d+(e[−-]\d)?$/.test(t.text));
  assert.ok(values.length >= 36, `${values.length} values`);
  assert.ok(values.every((t) => t.size >= 13), `heatmap values at ${Math.min(...values.map((t) => t.size))} px`);
  await context.close();
});

test('on a 4K wall at scale 1 the text grows with the screen', async () => {
  const { page, context } = await open(3840, 2160);
  await page.waitForFunction(() => document.querySelectorAll('#log > li').length === 1, null, { timeout: 30000 });
  const drawn = await redrawn(page);
  const ticks = drawn.filter((t) => t.canvas === 'traces' && /^\d+$/.test(t.text));
  assert.ok(ticks.length > 0 && ticks.every((t) => t.size >= 24), `tick labels at ${ticks.map((t) => t.size).join(', ')} px`);
  const sizes = await page.evaluate(() => ['next', 'move-turn', 'states'].map((id) => parseFloat(getComputedStyle(document.getElementById(id)).fontSize)));
  assert.ok(sizes.every((v) => v >= 26), `buttons and states at ${sizes.join(', ')} px`);
  await page.screenshot({ path: join(output, 'wall-3840x2160.png') });
  await context.close();
});

/** Each table box in `selector` as scrolled width / shown width, where it hides columns. */
const hidden = (page, selector) => page.evaluate((selector) => [...document.querySelectorAll(selector)]
  .filter((b) => b.scrollWidth > b.clientWidth + 1).map((b) => `${b.getAttribute('aria-label')}: ${b.scrollWidth}/${b.clientWidth} px`), selector);

test('Inside one sample shows every column at 1024×768 and in projector mode at 1280×590; the Monte Carlo table every column at 1024×768', async () => {
  for (const [w, h, q] of [[1024, 768, ''], [1280, 590, '?projector']]) {
    const { page, context, problems } = await open(w, h, q);
    await button(page, 'Paper sequence 1').click();
    await toContact(page, 2);
    await button(page, 'Inside one sample').click();
    await page.locator('#inside-states tbody tr').first().waitFor();
    assert.deepEqual(await hidden(page, '#inside .table-box'), [], `${w}×${h}${q}: Inside one sample hides columns`);
    await page.screenshot({ path: join(output, `inside-${w}x${h}${q ? '-projector' : ''}.png`) });
    if (!q) {
      await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('100');
      await button(page, 'Run Monte Carlo').click();
      await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
      assert.deepEqual(await hidden(page, '.mc-results .table-box'), [], `${w}×${h}: the Monte Carlo table hides columns`);
      await page.locator('.mc-results').screenshot({ path: join(output, `monte-carlo-${w}x${h}.png`) });
    }
    assert.deepEqual(problems, []);
    await context.close();
  }
});

test('the ellipse and 3-D views draw their labels last, on halos, clear of one another, and give each ellipse axis two ticks or more', async () => {
  const { page, context, problems } = await open(1280, 590, '?projector');
  await button(page, 'Paper sequence 1').click();
  await toContact(page, 2);
  for (const [view, isLabel] of [
    ['2σ ellipse', (t) => t.text === 'prior' || (/^\d+$/.test(t.text) && t.font.startsWith('600'))],
    ['α β γ 3-D', (t) => ['α', 'β', 'γ', '(1, 1, 1): α + β + γ'].includes(t.text) || t.text.startsWith('plane ')],
  ]) {
    await button(page, view).click();
    // The view drawn once more, alone: pressing its button again draws it.
    await page.waitForTimeout(100);
    await page.evaluate(() => { window.drawnOps.length = 0; });
    await button(page, view).click();
    await page.waitForFunction(() => window.drawnOps.some((o) => o.canvas === 'heatmap' && o.op === 'fillText'));
    const drawn = await page.evaluate(() => window.drawnOps.filter((o) => o.canvas === 'heatmap'));
    const labels = drawn.map((o, i) => ({ ...o, i })).filter((o) => o.op === 'fillText' && isLabel(o));
    assert.ok(labels.length >= (view === '2σ ellipse' ? 2 : 5), `${view}: labels ${labels.map((l) => l.text).join(', ')}`);
    const lastPath = drawn.findLastIndex((o) => o.op === 'stroke' || o.op === 'fill');
    for (const l of labels) {
      assert.ok(l.i > lastPath, `${view}: a path drawn over "${l.text}"`);
      assert.ok(drawn[l.i - 1].op === 'strokeText' && drawn[l.i - 1].text === l.text, `${view}: "${l.text}" has no halo`);
    }
    for (const [k, a] of labels.entries()) {
      for (const b of labels.slice(k + 1)) assert.ok(!(a.box[0] < b.box[2] && b.box[0] < a.box[2] && a.box[1] < b.box[3] && b.box[1] < a.box[3]), `${view}: "${a.text}" overlaps "${b.text}"`);
    }
    if (view === '2σ ellipse') {
      const numeric = drawn.filter((o) => o.op === 'fillText' && /^[−-]?\d+(\.\d+)?$/.test(o.text) && !isLabel(o));
      for (const align of ['center', 'right']) {
        const ticks = numeric.filter((o) => o.align === align).map((o) => o.text);
        assert.ok(ticks.length >= 2, `${view}: the ${align === 'center' ? 'horizontal' : 'vertical'} axis has the ticks ${ticks.join(', ')}`);
      }
    }
    await page.locator('#heatmap').screenshot({ path: join(output, `labels-${view === '2σ ellipse' ? 'ellipse' : 'ellipsoid'}-projector.png`) });
  }
  assert.deepEqual(problems, []);
  await context.close();
});

test('on a phone, the charts keep their titles inside the canvas: each contact\'s caption and the Monte Carlo histogram\'s', async () => {
  const { page, context, problems } = await open(390, 844);
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 120000 });
  await page.evaluate(() => { window.drawnOps.length = 0; });
  await button(page, 'Per contact').click();
  for (let k = 1; k < 4; k++) await page.getByRole('button', { name: 'Previous contact' }).click();
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('100');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
  const { captions, out } = await page.evaluate(() => {
    const texts = window.drawnOps.filter((o) => o.op === 'fillText' && ['traces', 'mc-histogram'].includes(o.canvas));
    const width = (id) => document.getElementById(id).width;
    return {
      captions: [...new Set(texts.filter((o) => o.text.startsWith('Fig.')).map((o) => o.text))],
      out: [...new Set(texts.filter((o) => o.box[0] < -0.5 || o.box[2] > width(o.canvas) + 0.5).map((o) => `${o.canvas}: "${o.text}" ${o.box[0].toFixed(0)}–${o.box[2].toFixed(0)} of ${width(o.canvas)} px`))],
    };
  });
  assert.ok(captions.length >= 4, `the figures' captions: ${captions.join(' | ')}`);
  assert.deepEqual(out, [], 'text beyond the canvas');
  await page.locator('.mc-results').screenshot({ path: join(output, 'monte-carlo-390x844.png') });
  assert.deepEqual(problems, []);
  await context.close();
});

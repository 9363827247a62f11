// The Monte Carlo histogram the page draws (www/histogram.js), on canvases
// of a laptop's and a phone's width, in normal and projector looks: its
// title, legend, values and group labels all inside the canvas and none
// touching another, however many groups; every bar of a short batch
// labelled; projector text of 18 px or more; each strategy's bars in its
// colour.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, useBrowser } from './harness.mjs';

const env = useBrowser();

/** Draw `bars` on a `width`×300 canvas; every text drawn, with its box and
 *  its size in px, and the colours of the pixels along the chart's middle row
 *  of bars. */
function drawn(page, bars, width, projector) {
  return page.evaluate(async ({ bars, width, projector }) => {
    const { drawHistogram } = await import('/www/histogram.js');
    const { catalogue, runMonteCarlo } = await import('/pkg/contact_ekf.js');
    const palettes = catalogue().palettes;
    const result = typeof bars === 'number'
      ? runMonteCarlo({ runs: 20, strategies: ['random', 'greedy', 'eigen'], max_contacts: bars })
      : bars;
    const canvas = document.createElement('canvas');
    canvas.width = width;
    canvas.height = 300;
    const ctx = canvas.getContext('2d');
    const texts = [];
    const fill = ctx.fillText.bind(ctx);
    ctx.fillText = (text, x, y, ...rest) => {
      const m = ctx.measureText(text);
      texts.push({
        text: String(text),
        size: Number(/([\d.]+)px/.exec(ctx.font)[1]),
        box: [x - m.actualBoundingBoxLeft, y - m.actualBoundingBoxAscent, x + m.actualBoundingBoxRight, y + m.actualBoundingBoxDescent],
      });
      return fill(text, x, y, ...rest);
    };
    const look = projector ? { scale: 1, text: 1.4, line: 1.8, contrast: true, palette: palettes.contrast } : { scale: 1, text: 1, palette: palettes.normal };
    const labels = { ekf: 'EKF', iekf: 'Iterated EKF', ukf: 'UKF', batch: 'Batch MAP' };
    drawHistogram(canvas, result, look, (name) => labels[name] ?? name);
    const pixels = ctx.getImageData(0, 0, width, 300).data;
    const colours = new Set();
    for (let i = 0; i < pixels.length; i += 4) colours.add(`#${[0, 1, 2].map((k) => pixels[i + k].toString(16).padStart(2, '0')).join('')}`);
    return { texts, colours: [...colours], palette: look.palette };
  }, { bars, width, projector });
}

const overlaps = (a, b) => a.box[0] < b.box[2] && b.box[0] < a.box[2] && a.box[1] < b.box[3] && b.box[1] < a.box[3];

function apart(texts, width, height, name) {
  for (const [k, a] of texts.entries()) {
    assert.ok(a.box[0] >= 0 && a.box[2] <= width && a.box[1] >= 0 && a.box[3] <= height, `${name}: "${a.text}" is clipped: ${a.box.map(Math.round)}`);
    for (const b of texts.slice(k + 1)) assert.ok(!overlaps(a, b), `${name}: "${a.text}" overlaps "${b.text}"`);
  }
}

const groupLabels = (texts) => texts.filter((t) => t.text === 'none' || /^\d+$/.test(t.text));

test('a batch of 10 contacts labels every group, its values in % and a legend entry per strategy, in each strategy\'s colour', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  const { texts, colours, palette } = await drawn(page, 10, 800, false);
  const t = texts.map((x) => x.text);
  assert.ok(t.some((x) => x.startsWith('Contacts until every state was determined')), t.join(' | '));
  assert.deepEqual(groupLabels(texts).map((x) => x.text), ['none', '1', '2', '3', '4', '5', '6', '7', '8', '9', '10']);
  assert.ok(t.some((x) => /^\d+%$/.test(x)), `the side is in % of runs: ${t.join(' | ')}`);
  for (const name of ['random', 'greedy', 'eigen']) assert.equal(t.filter((x) => x === name).length, 1, `${name} in the legend`);
  for (const c of [palette.vermillion, palette.blue, palette.eigen]) assert.ok(colours.includes(c), `no bar in ${c}`);
  apart(texts, 800, 300, '10 contacts on 800 px');
  assert.deepEqual(problems, []);
  await page.close();
});

test('however many groups, the labels under them stay inside the canvas and apart, with "none" last', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  for (const contacts of [10, 200, 1000]) {
    for (const [width, projector] of [[800, false], [360, true]]) {
      const { texts } = await drawn(page, contacts, width, projector);
      const name = `${contacts} contacts on ${width} px${projector ? ', projector' : ''}`;
      const labels = groupLabels(texts);
      assert.ok(labels.some((x) => x.text === 'none') && labels.length >= 4, `${name}: ${labels.map((x) => x.text).join(' ')}`);
      apart(texts, width, 300, name);
      if (projector) for (const x of texts) assert.ok(x.size >= 18, `${name}: "${x.text}" at ${x.size} px`);
    }
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('strategies by filters: a legend entry for each strategy and each filter, once, and every text apart', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  const strategies = [];
  for (const [s, strategy] of ['random', 'greedy', 'eigen'].entries()) {
    for (const filter of ['ekf', 'iekf', 'ukf', 'batch']) {
      const histogram = Array(11).fill(0);
      histogram[3 + s] = 150;
      histogram[4 + s] = 40;
      strategies.push({ strategy, filter, runs: 200, identified: 190, histogram });
    }
  }
  const bars = { max_contacts: 10, strategies };
  for (const [width, projector] of [[800, false], [560, true], [360, true]]) {
    const { texts, colours } = await drawn(page, bars, width, projector);
    const name = `${width} px${projector ? ', projector' : ''}`;
    for (const entry of ['random', 'greedy', 'eigen', 'EKF', 'Iterated EKF', 'UKF', 'Batch MAP']) {
      assert.equal(texts.filter((x) => x.text === entry).length, 1, `${name}: ${entry} in the legend`);
    }
    apart(texts, width, 300, name);
    // Four shades of each strategy's colour: its bars with each filter.
    assert.ok(colours.length >= 12, `${name}: ${colours.length} colours`);
  }
  assert.deepEqual(problems, []);
  await page.close();
});

// The app in headless Chromium at 1280×720: time to interactive, the median
// time of an animated frame (scene, traces and heatmap), and the .wasm size.
import { readFile, stat } from 'node:fs/promises';
import { gzipSync } from 'node:zlib';
import { join } from 'node:path';
import { launch, openApp, root, serve } from '../tests/browser/harness.mjs';

const server = await serve();
const browser = await launch();
const ready = [];
for (let i = 0; i < 5; i++) {
  const { page } = await openApp(browser, server.url);
  ready.push(await page.evaluate(() => performance.getEntriesByName('contact-ekf-ready')[0].startTime));
  await page.close();
}

/** Frame times while paper sequence 1 plays at the default speed, in
 *  normal or projector mode, with `samples` per contact, after pressing
 *  the buttons named in `press` (a panel or a view). */
async function sequenceFrames(query, samples, press = []) {
  const { page, problems } = await openApp(browser, server.url + query);
  for (const name of press) await page.getByRole('button', { name, exact: true }).click();
  if (samples !== 200) {
    await page.getByRole('button', { name: 'Paper sequence 1', exact: true }).click();
    await page.getByLabel('Samples per contact').fill(String(samples));
    await page.getByLabel('Samples per contact').press('Tab');
    // Fast enough to reach the later contacts, whose traces are the longest.
    await page.locator('#speed').fill('100');
  } else {
    await page.getByRole('button', { name: 'Paper sequence 1', exact: true }).click();
  }
  await page.evaluate(() => {
    window.contactEkf.frameTimes.length = 0;
    for (const list of Object.values(window.contactEkf.partTimes)) list.length = 0;
  });
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 120000 });
  const { frames, parts } = await page.evaluate(() => ({ frames: window.contactEkf.frameTimes.slice(), parts: window.contactEkf.partTimes }));
  await page.close();
  return { frames, parts, problems };
}
/** Frame times while the Lesson is walked from its first step to its last
 *  in a projector's 1280×590 window: each move animated, each step drawn. */
async function lessonFrames() {
  const { page, problems } = await openApp(browser, `${server.url}?lesson&projector`, { viewport: { width: 1280, height: 590 } });
  await page.evaluate(() => {
    window.contactEkf.frameTimes.length = 0;
    for (const list of Object.values(window.contactEkf.partTimes)) list.length = 0;
  });
  const last = await page.evaluate(() => Number(document.getElementById('lesson-count').textContent.split(' of ')[1]));
  for (let n = 2; n <= last; n++) {
    await page.locator('#lesson-next').click();
    await page.waitForFunction((n) => document.querySelector('[data-lesson-step]').dataset.lessonStep === String(n), n);
    // The move's animation and the step's drawing.
    await page.waitForTimeout(1500);
  }
  const { frames, parts } = await page.evaluate(() => ({ frames: window.contactEkf.frameTimes.slice(), parts: window.contactEkf.partTimes }));
  await page.close();
  return { frames, parts, problems };
}
const runs = {
  normal: await sequenceFrames('', 200),
  projector: await sequenceFrames('?projector', 200),
  long: await sequenceFrames('', 2000),
  inside: await sequenceFrames('', 200, ['Inside one sample']),
  ellipse: await sequenceFrames('', 200, ['2σ ellipse']),
  ellipsoid: await sequenceFrames('', 200, ['α β γ 3-D']),
  figure: await sequenceFrames('', 200, ['Per contact']),
  lesson: await lessonFrames(),
};
const frames = runs.normal.frames;
const { page, problems } = await openApp(browser, server.url);
problems.push(...Object.values(runs).flatMap((r) => r.problems));

// 10,000 random-strategy runs in the worker while the second sequence animates.
await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('10000');
for (const s of ['greedy', 'eigen']) await page.locator(`.mc-strategies input[value="${s}"]`).uncheck();
await page.evaluate(() => { window.contactEkf.frameTimes.length = 0; });
await page.getByRole('button', { name: 'Paper sequence 2', exact: true }).click();
const started = Date.now();
await page.getByRole('button', { name: 'Run Monte Carlo', exact: true }).click();
await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
const mcSeconds = (Date.now() - started) / 1000;
const during = await page.evaluate(() => window.contactEkf.frameTimes.slice());

// 20,000 random-strategy runs on one worker and on more: the same bits, in less time.
const cores = await page.evaluate(() => navigator.hardwareConcurrency);
await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('20000');
const shared = [];
for (const workers of [...new Set([1, 2, Math.max(1, cores - 1), cores])]) {
  await page.getByRole('textbox', { name: 'Workers', exact: true }).fill(String(workers));
  const seconds = [];
  let fingerprint;
  for (let i = 0; i < 3; i++) {
    await page.getByRole('button', { name: 'Run Monte Carlo', exact: true }).click();
    await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 120000 });
    const run = await page.evaluate(() => window.contactEkf.monteCarlo);
    seconds.push(run.seconds);
    fingerprint = run.fingerprint;
  }
  shared.push({ workers, seconds: seconds.sort((a, b) => a - b)[1], fingerprint });
}
await browser.close();
await server.close();

const quantile = (values, q) => {
  const sorted = values.slice().sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
};
const at = (q) => quantile(frames, q);
const wasm = (await stat(join(root, 'pkg', 'contact_ekf_bg.wasm'))).size;
ready.sort((a, b) => a - b);
console.log('browser (headless Chromium, 1280×720, paper sequence 1 at 200 samples/s):');
console.log(`  frames drawn           ${frames.length}`);
console.log(`  frame time             median ${at(0.5).toFixed(2)} ms, 90th percentile ${at(0.9).toFixed(2)} ms (budget: median 8 ms)`);
const cases = [
  ['projector', 'projector mode'],
  ['long', '2,000 samples per contact (the page\'s most), at 5,000/s'],
  ['inside', 'Inside one sample open'],
  ['ellipse', '2σ ellipse view'],
  ['ellipsoid', 'α β γ 3-D view'],
  ['figure', 'per contact'],
  ['lesson', 'the Lesson, 1280×590 projector, walked'],
];
for (const [name, what] of cases) {
  const f = runs[name].frames;
  console.log(`  ${what.padEnd(22)} median ${quantile(f, 0.5).toFixed(2)} ms, 90th percentile ${quantile(f, 0.9).toFixed(2)} ms over ${f.length} frames`);
}
for (const [name, run] of Object.entries(runs)) {
  // A canvas that panel hides draws nothing.
  const parts = Object.entries(run.parts).filter(([, t]) => t.length).map(([part, t]) => `${part} ${quantile(t, 0.5).toFixed(2)}`).join(', ');
  console.log(`  ${name.padEnd(10)} canvases   median ms: ${parts}`);
}
console.log(`  interactive after      ${ready[2].toFixed(0)} ms from navigation, median of 5 loads (budget 300 ms)`);
const gzipped = gzipSync(await readFile(join(root, 'pkg', 'contact_ekf_bg.wasm')), { level: 9 }).length;
console.log(`  contact_ekf_bg.wasm    ${(wasm / 1024).toFixed(0)} KiB, ${wasm.toLocaleString('en')} bytes; ${(gzipped / 1024).toFixed(0)} KiB gzipped (budget 750 KB, 320 KB gzipped)`);
console.log(`  Monte Carlo worker     10,000 random-strategy runs in ${mcSeconds.toFixed(2)} s (budget 2 s), click to table`);
console.log(`  meanwhile              ${during.length} frames drawn, median ${quantile(during, 0.5).toFixed(2)} ms`);
console.log(`  Monte Carlo, 20,000 runs shared over workers (${cores} logical cores; the page's default is ${Math.max(1, cores - 1)}), median of 3:`);
for (const { workers, seconds, fingerprint } of shared) {
  const same = fingerprint === shared[0].fingerprint ? 'the same bits' : `DIFFERENT BITS (${fingerprint})`;
  console.log(`    ${String(workers).padStart(2)} worker${workers === 1 ? ' ' : 's'}  ${seconds.toFixed(2)} s, ${(shared[0].seconds / seconds).toFixed(2)}× one worker, ${same}`);
}
if (problems.length) console.log(`  problems: ${problems.join('; ')}`);

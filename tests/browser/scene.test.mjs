// The scene drawing on its own, in headless Chromium: at the canvas sizes the
// app meets (a phone, a side panel, the 1920×1080 PNG export, a big panel, a
// 4K panel) and for the paper's pose, a turned one and extreme ones, the whole
// drawing and every label are inside the canvas and no two labels overlap.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { output, useBrowser } from './harness.mjs';

const env = useBrowser();
/** The served page scene.js is imported into, opened on first use. */
let opened;
const page = () => (opened ??= env.browser.newPage().then(async (p) => {
  await p.goto(env.server.url);
  // The page's module is initialised: its catalogue holds the palette.
  await p.waitForSelector('body[data-ready="true"]');
  return p;
}));

const DEG = Math.PI / 180;
// The paper's truth, in the keys and units of draw.js's pose().
const paper = { alpha: 40 * DEG, beta: 5 * DEG, gamma: 3 * DEG, y: 0.007, z: 0.004, F: 5, r: 0.0125, l: 0.1 };
const poses = {
  paper,
  turned: { ...paper, beta: -5 * DEG, y: -0.007 },
  steep: { ...paper, alpha: 25 * DEG, beta: 10 * DEG, gamma: 12 * DEG, F: 8 },
  flat: { ...paper, alpha: 55 * DEG, beta: -10 * DEG, gamma: -12 * DEG, F: 8 },
  steepTurned: { ...paper, alpha: 25 * DEG, beta: -10 * DEG, gamma: -12 * DEG, y: -0.007, F: 8 },
  flatReversed: { ...paper, alpha: 55 * DEG, beta: 10 * DEG, gamma: 12 * DEG, F: 8 },
};
/** An estimate some way off the truth, as early in a run. */
const estimate = (q) => ({ ...q, alpha: q.alpha + 6 * DEG, beta: q.beta - 4 * DEG, gamma: q.gamma + 3 * DEG, y: q.y - 0.003, z: q.z + 0.002, F: q.F - 1 });
// As display.js's look(): text steps 0.85 to 2, projector text 1.4× and lines 1.8×.
const looks = {
  normal: { text: 1, line: 1, contrast: false },
  smallest: { text: 0.85, line: 1, contrast: false },
  largest: { text: 2, line: 1, contrast: false },
  projector: { text: 1.4, line: 1.8, contrast: true },
  projectorLargest: { text: 2.8, line: 1.8, contrast: true },
};
const canvases = [
  { name: 'phone', w: 360, h: 300, scale: 1 },
  { name: 'panel', w: 280, h: 240, scale: 1 },
  { name: 'export', w: 1920, h: 1080, scale: 2.2 },
  { name: 'big', w: 1200, h: 900, scale: 1 },
  { name: '4k', w: 3840, h: 1600, scale: 1 },
];

/**
 * Draw on a fresh canvas in the page: what drawScene returned; the width of
 * each label's text set in 13 CSS px × look.text, the least it may have; and
 * the PNG if asked.
 */
async function draw({ w, h }, look, truth, ghost, png = false) {
  return (await page()).evaluate(async ({ w, h, look, truth, ghost, png }) => {
    const { drawScene } = await import('/www/scene.js');
    // The page's palette, from Rust's catalogue (the page has initialised the module).
    const { catalogue } = await import('/pkg/contact_ekf.js');
    const { palettes } = catalogue();
    look = { ...(typeof look === 'number' ? { scale: look } : look) };
    look.palette = look.contrast ? palettes.contrast : palettes.normal;
    const canvas = document.createElement('canvas');
    canvas.width = w;
    canvas.height = h;
    const ctx = canvas.getContext('2d');
    const placed = drawScene(ctx, look, truth, ghost);
    ctx.font = `${13 * (look.text ?? 1) * (look.scale ?? 1)}px system-ui, sans-serif`;
    const least = Object.fromEntries(placed.labels.map((l) => [l.text, ctx.measureText(l.text).width]));
    return { ...placed, least, png: png ? canvas.toDataURL('image/png') : null };
  }, { w, h, look, truth, ghost, png });
}

const inside = (box, w, h) => box[0] >= 0 && box[1] >= 0 && box[2] <= w && box[3] <= h;
const overlap = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
const show = (box) => `[${box.map((v) => v.toFixed(1)).join(', ')}]`;

for (const c of canvases) {
  test(`${c.name} ${c.w}×${c.h} at scale ${c.scale}: the drawing and its labels fit, and no labels overlap`, async () => {
    for (const [lookName, look] of Object.entries(looks)) {
      for (const [poseName, truth] of Object.entries(poses)) {
        for (const ghost of [null, estimate(truth)]) {
          const at = `${lookName} look, ${poseName} pose, ${ghost ? 'with' : 'without'} estimate`;
          // Text keeps its size where a line of it is at most a tenth of the
          // canvas's short side; larger, it may shrink to fit.
          const roomy = 130 * look.text <= Math.min(c.w, c.h) / c.scale;
          const { bounds, labels, least } = await draw(c, { scale: c.scale, ...look }, truth, ghost);
          assert.ok(inside(bounds, c.w, c.h), `${at}: bounds ${show(bounds)} leave the canvas`);
          // The robot is drawn large: on a wide canvas, where the height
          // limits it, it spans most of the height.
          if (c.w >= 1.7 * c.h) assert.ok(bounds[3] - bounds[1] >= 0.85 * c.h, `${at}: bounds ${show(bounds)} span too little of the height`);
          // Where the legend finds no place off the robot on a canvas with
          // room for fewer than 15 lines of its text, it may go (the page's
          // estimate box says what the dashed outline is); no other label does.
          const tight = 200 * look.text > Math.min(c.w, c.h) / c.scale;
          const texts = labels.map((l) => l.text).filter((t) => !(tight && t === 'dashed = estimate'));
          const expected = ['α', 'β', 'γ', 'F', 'normal', 'sliding', ...(ghost && !tight ? ['dashed = estimate'] : [])];
          assert.deepEqual(texts.sort(), expected.sort(), at);
          for (const [i, a] of labels.entries()) {
            assert.ok(inside(a.box, c.w, c.h), `${at}: ${a.text} ${show(a.box)} leaves the canvas`);
            if (roomy) assert.ok(a.box[2] - a.box[0] >= least[a.text], `${at}: ${a.text} is set smaller than 13 CSS px × ${look.text}`);
            for (const b of labels.slice(i + 1)) {
              assert.ok(!overlap(a.box, b.box), `${at}: ${a.text} ${show(a.box)} overlaps ${b.text} ${show(b.box)}`);
            }
          }
        }
      }
    }
  });
}

test('a narrow scene (a 1024 px laptop, a projector window) keeps its text size and its robot, and gives up the legend and then the words normal and sliding instead', async () => {
  for (const c of [{ w: 196, h: 377, scale: 1 }, { w: 204, h: 390, scale: 1 }, { w: 238, h: 192, scale: 1 }]) {
    for (const [lookName, look] of [['normal', looks.normal], ['projector', looks.projector]]) {
      for (const [poseName, truth] of Object.entries(poses)) {
        const at = `${c.w}×${c.h}, ${lookName} look, ${poseName} pose, with estimate`;
        const { bounds, labels, least, tenCm } = await draw(c, { scale: c.scale, ...look }, truth, estimate(truth));
        assert.ok(inside(bounds, c.w, c.h), `${at}: bounds ${show(bounds)} leave the canvas`);
        const texts = labels.map((l) => l.text);
        const must = lookName === 'normal' ? ['α', 'β', 'γ', 'F', 'normal', 'sliding'] : ['α', 'β', 'γ', 'F'];
        for (const t of must) assert.ok(texts.includes(t), `${at}: no ${t}`);
        // The robot is drawn, not squeezed away by its labels.
        assert.ok(tenCm >= 0.2 * Math.min(c.w, c.h), `${at}: 10 cm of the robot is ${tenCm.toFixed(1)} px`);
        for (const [i, a] of labels.entries()) {
          assert.ok(a.box[2] - a.box[0] >= least[a.text], `${at}: ${a.text} is set smaller than 13 CSS px × ${look.text}`);
          for (const b of labels.slice(i + 1)) assert.ok(!overlap(a.box, b.box), `${at}: ${a.text} overlaps ${b.text}`);
        }
      }
    }
  }
});

test('a plain number as the look is the device-pixel ratio of the normal look', async () => {
  const c = { w: 360, h: 300 };
  const number = await draw(c, 2, paper, null);
  const object = await draw(c, { scale: 2, text: 1, line: 1, contrast: false }, paper, null);
  assert.deepEqual(number, object);
});

test('screenshots for a person to look at', async () => {
  const shots = [
    ['phone-paper', canvases[0], looks.normal, poses.paper, estimate(poses.paper)],
    ['panel-flat-projector', canvases[1], looks.projector, poses.flat, estimate(poses.flat)],
    ['export-paper', canvases[2], looks.normal, poses.paper, estimate(poses.paper)],
    ['export-paper-projector', canvases[2], looks.projector, poses.paper, estimate(poses.paper)],
    ['4k-steep-turned', canvases[4], looks.normal, poses.steepTurned, null],
  ];
  for (const [name, c, look, truth, ghost] of shots) {
    const { png } = await draw(c, { scale: c.scale, ...look }, truth, ghost, true);
    await writeFile(join(output, `scene-${name}.png`), Buffer.from(png.split(',')[1], 'base64'));
  }
});

// The 2-D set-up of the paper's Figs. 1–2, drawn in a world frame where the
// surface is level: end effector, force sensor, gripper, the peg at its
// grasp error β, the contact point, the measured force with the surface
// normal and the friction angle γ, and the sliding direction.
// Laid out by scene-layout.js; the colours are palette.js's.
import { LEGEND, clamp, extent, geometry, grow, layout } from './scene-layout.js';

/** The scene's plans, in order of preference. */
const PLANS = [{}, { strip: true }, { noLegend: true }, { noLegend: true, bare: true }];

/** The text size and plan the last drawing settled on, and for what. */
const settled = { key: '', shrink: 1, plan: 0 };

/**
 * Draw the scene.
 * @param ctx    CanvasRenderingContext2D of a canvas sized in device pixels
 * @param look   { scale: device-pixel ratio, text: text size multiplier (1
 *               normal), line: line width multiplier, contrast: projector
 *               mode, palette: the colours, catalogue().palettes.normal or
 *               .contrast (Rust's palette) }
 * @param truth  {alpha, beta, gamma, y, z, F, r, l} (radians, metres, newtons)
 * @param ghost  the estimated pose with the same keys, or null
 * @returns      { bounds: [x0, y0, x1, y1] of everything drawn, labels:
 *               [{ text, box: [x0, y0, x1, y1] }], tenCm: how long 10 cm of
 *               the robot is drawn }, in device pixels
 */
export function drawScene(ctx, look, truth, ghost) {
  const { scale, text, line, contrast, palette } = { scale: 1, text: 1, line: 1, contrast: false, ...look };
  if (!palette) throw new Error('drawScene: the look needs its palette, catalogue().palettes.normal or .contrast');
  const w = ctx.canvas.width;
  const h = ctx.canvas.height;
  // One unit is a CSS pixel on a canvas 300 CSS pixels across its short side.
  const u = scale * clamp(Math.min(w, h) / scale / 300, 0.8, 8);
  // Text is look.text times 13 CSS px, or more on a big canvas.
  const t = scale * Math.max(text, Math.max(1, u / scale) ** 0.75);
  const base = {
    w, h, u,
    lw: u * line,
    margin: 6 * u,
    pal: palette,
    g: geometry(truth),
    e: ghost ? geometry(ghost) : null,
    r: truth.r,
    F: truth.F,
  };
  const sizes = new Map();
  const size = ({ text, font }) => {
    const key = `${font}|${text}`;
    if (!sizes.has(key)) {
      ctx.font = font;
      const px = parseFloat(font.match(/([\d.]+)px/)[1]);
      sizes.set(key, [ctx.measureText(text).width + 0.3 * px, 1.3 * px]);
    }
    return sizes.get(key);
  };
  // Where the legend finds no clear corner, the drawing leaves it a strip;
  // text too large for the canvas shrinks until every label has a place and
  // the peg is at least 0.3 of the canvas's short side.
  const good = (p) => p.clear && p.k * 0.1 >= 0.3 * Math.min(w, h);
  // On a canvas with room for ten lines of text, text never shrinks below
  // 13 CSS px × look.text (18 px in projector mode): where the labels do not
  // fit at that size, the legend goes (the page's estimate box says what
  // the dashed outline is), and then the words "normal" and "sliding" (the
  // normal and the sliding arrow stay). With larger text it may shrink to fit.
  const roomy = 130 * text <= Math.min(w, h) / scale;
  const least = roomy ? (text * scale) / t : 0.3;
  const fonts = (shrink) => ({ symbol: `600 ${17 * t * shrink}px system-ui, sans-serif`, small: `${contrast ? '600 ' : ''}${13 * t * shrink}px system-ui, sans-serif` });
  // The plans, in order: everything, the legend in a strip, no legend, no words on the arrows.
  const planAt = (shrink, i) => {
    const s = { ...base, ...fonts(shrink), ...PLANS[i] };
    return layout(s, size, PLANS[i].strip ? size({ text: LEGEND, font: s.small })[1] : 0);
  };
  // While the same pose plays on the same canvas, the plan and text size the
  // last frame settled on, while they stay good: a frame lays out once, not
  // a dozen times.
  const key = [w, h, scale, text, line, contrast, truth.alpha, truth.beta, truth.gamma, Boolean(ghost)].join('|');
  let plan = settled.key === key ? planAt(settled.shrink, settled.plan) : null;
  if (settled.key !== key) Object.assign(settled, { key, shrink: 1, plan: 0 });
  if (plan && !good(plan)) plan = null;
  for (let shrink = settled.shrink; !(plan && good(plan)) && shrink >= least * 0.999; shrink = Math.max(least, shrink * 0.9)) {
    settled.shrink = shrink;
    plan = planAt(shrink, 0);
    settled.plan = 0;
    if (!good(plan) && ghost) {
      const strip = planAt(shrink, 1);
      if (good(strip)) [plan, settled.plan] = [strip, 1];
    }
    if (shrink === least) break;
  }
  for (const i of [2, 3]) {
    if (!roomy || good(plan)) break;
    [plan, settled.plan] = [planAt(settled.shrink, i), i];
  }

  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = palette.paper;
  ctx.fillRect(0, 0, w, h);
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  const bounds = [Infinity, Infinity, -Infinity, -Infinity];
  for (const shape of plan.shapes) {
    ctx.beginPath();
    ctx.moveTo(...shape.points[0]);
    for (const p of shape.points.slice(1)) ctx.lineTo(...p);
    if (shape.closed) ctx.closePath();
    if (shape.fill) {
      ctx.globalAlpha = shape.alpha ?? 1;
      ctx.fillStyle = shape.fill;
      ctx.fill();
      ctx.globalAlpha = 1;
    }
    if (shape.stroke) {
      ctx.setLineDash(shape.dash ?? []);
      ctx.strokeStyle = shape.stroke;
      ctx.lineWidth = shape.width;
      ctx.stroke();
      ctx.setLineDash([]);
    }
    grow(bounds, extent(shape));
  }
  // Text on a white halo, so that it reads where it crosses a line.
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  for (const p of plan.placed) {
    const centre = [(p.box[0] + p.box[2]) / 2, (p.box[1] + p.box[3]) / 2];
    ctx.font = p.font;
    ctx.lineWidth = (p.box[3] - p.box[1]) * 0.25;
    ctx.strokeStyle = palette.paper;
    ctx.strokeText(p.text, ...centre);
    ctx.fillStyle = p.colour;
    ctx.fillText(p.text, ...centre);
    grow(bounds, p.box);
  }
  ctx.restore();
  return { bounds, labels: plan.placed.map((p) => ({ text: p.text, box: p.box })), tenCm: plan.k * 0.1 };
}

/// Parameters between two poses, for animating a move.
export function blend(a, b, t) {
  const out = {};
  for (const key of Object.keys(a)) out[key] = a[key] + (b[key] - a[key]) * t;
  return out;
}

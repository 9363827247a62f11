// Uncertainty you can see, drawn on the heatmap's canvas from the numbers of
// App.uncertainty() (src/report/uncertainty.rs, display units):
// - drawEllipses: the 2σ ellipse of a pair of states, now (filled) and for
//   the prior and after each earlier contact (faint, numbered), all carried
//   into the current contact's frame, with the truth as a cross;
// - drawEllipsoid: the α, β, γ 2σ ellipsoid in a rotatable 3-D view with the
//   direction (1, 1, 1) of the observed sum marked (the paper's Fig. 3) and
//   the plane of the remaining dependency (Fig. 4); the page keeps the view's
//   orientation and passes it in.
import { fixed } from './format.js';

const TAU = 2 * Math.PI;

function setup(ctx, look) {
  const { scale, text, line, contrast, palette: pal } = { scale: 1, text: 1, line: 1, contrast: false, ...look };
  if (!pal) throw new Error('the look needs its palette, catalogue().palettes.normal or .contrast');
  // 13 CSS px × look.text, more on a big canvas (a 4K monitor), as the scene's.
  const big = Math.min(2, Math.max(1, Math.min(ctx.canvas.width, ctx.canvas.height) / scale / 300) ** 0.75);
  const px = 13 * text * scale * big;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = pal.paper;
  ctx.fillRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  ctx.lineJoin = 'round';
  // Projector mode keeps every text at its full size (18 px and more).
  const small = contrast ? 1 : 0.92;
  return { px, lw: scale * line, pal, small, font: (k = 1, weight = '') => `${weight} ${px * k}px system-ui, sans-serif` };
}

/** The title line and the hint line: of each, the first text that fits the
 *  width; a hint that does not fit at all is left out. */
function heading(ctx, s, titles, hints) {
  const room = ctx.canvas.width - s.px;
  const fit = (texts) => texts.find((t) => ctx.measureText(t).width <= room);
  ctx.textAlign = 'left';
  ctx.textBaseline = 'top';
  ctx.fillStyle = s.pal.ink;
  ctx.font = s.font(1, '600');
  ctx.fillText(fit(titles) ?? titles[titles.length - 1], s.px * 0.5, s.px * 0.3, room);
  ctx.font = s.font(s.small);
  ctx.fillStyle = s.pal.muted;
  const hint = fit(hints);
  if (hint) ctx.fillText(hint, s.px * 0.5, s.px * 1.75);
}

/** Round tick steps: 1, 2 or 5 times a power of ten, about `count` of them over [lo, hi]. */
export function ticks(lo, hi, count) {
  const raw = (hi - lo) / Math.max(1, count);
  const p = 10 ** Math.floor(Math.log10(raw));
  let step = [1, 2, 5, 10].map((k) => k * p).find((s) => s >= raw) || raw;
  const at = (step) => {
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return out;
  };
  // Two ticks at least, so that an axis has a scale: the next smaller round
  // step (5 → 2 → 1 → 0.5) where one alone falls in the range.
  let out = at(step);
  for (let i = 0; out.length < 2 && i < 6; i++) {
    step *= Math.round(step / 10 ** Math.floor(Math.log10(step) + 1e-9)) === 5 ? 0.4 : 0.5;
    out = at(step);
  }
  return { values: out, digits: Math.max(0, -Math.floor(Math.log10(step) + 1e-9)) };
}

/** A text's box, [x0, y0, x1, y1], where `ctx` would draw it at (x, y). */
function textBox(ctx, text, x, y) {
  const m = ctx.measureText(text);
  return [x - m.actualBoundingBoxLeft, y - m.actualBoundingBoxAscent, x + m.actualBoundingBoxRight, y + m.actualBoundingBoxDescent];
}

const overlaps = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];

/**
 * The labels drawn last, so that nothing is drawn over them, each on a halo
 * of the paper's colour where a line runs under it: moved into `area`
 * ([x0, y0, x1, y1]) and, where it would cover a label already placed, a
 * line up or down; one that finds no place is left out where `optional`.
 * Each label: { text, x, y, font, colour, align, baseline, alpha, optional }.
 */
function drawLabels(ctx, s, labels, area) {
  const placed = [];
  ctx.lineJoin = 'round';
  for (const l of labels) {
    ctx.font = l.font;
    ctx.textAlign = l.align;
    ctx.textBaseline = l.baseline;
    let box = textBox(ctx, l.text, l.x, l.y);
    const dx = Math.max(area[0] - box[0], Math.min(0, area[2] - box[2]));
    const dy = Math.max(area[1] - box[1], Math.min(0, area[3] - box[3]));
    const line = (box[3] - box[1]) * 1.2;
    const spot = [0, 1, -1, 2, -2].map((k) => [l.x + dx, l.y + dy + k * line])
      .find(([x, y]) => { const b = textBox(ctx, l.text, x, y); return b[1] >= area[1] && b[3] <= area[3] && !placed.some((p) => overlaps(p, b)); });
    if (!spot && l.optional) continue;
    const [x, y] = spot ?? [l.x + dx, l.y + dy];
    box = textBox(ctx, l.text, x, y);
    placed.push(box);
    ctx.globalAlpha = l.alpha ?? 1;
    ctx.strokeStyle = s.pal.paper;
    ctx.lineWidth = s.px * 0.3;
    ctx.strokeText(l.text, x, y);
    ctx.fillStyle = l.colour;
    ctx.fillText(l.text, x, y);
  }
  ctx.globalAlpha = 1;
}

/** Points of the curve c + cos t·a + sin t·b. */
function curve(c, a, b, n = 72) {
  return Array.from({ length: n + 1 }, (_, k) => {
    const t = (k / n) * TAU;
    return c.map((ci, i) => ci + Math.cos(t) * a[i] + Math.sin(t) * b[i]);
  });
}

function path(ctx, points, map) {
  ctx.beginPath();
  points.forEach((p, k) => {
    const [x, y] = map(p);
    if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y);
  });
}

function cross(ctx, x, y, r) {
  ctx.beginPath();
  ctx.moveTo(x - r, y - r); ctx.lineTo(x + r, y + r);
  ctx.moveTo(x - r, y + r); ctx.lineTo(x + r, y - r);
  ctx.stroke();
}

/** Faint for the earliest stage, stronger for later ones. */
const fade = (k, n) => 0.25 + 0.45 * (n > 1 ? k / (n - 1) : 1);

/**
 * The 2σ ellipses of the pair `u.pair`. `names` gives the states' symbols
 * and display units (catalogue().states).
 */
export function drawEllipses(ctx, look, u, names) {
  const s = setup(ctx, look);
  const { px, lw, pal } = s;
  const w = ctx.canvas.width;
  const h = ctx.canvas.height;
  const [a, b] = u.pair.map((i) => names[i]);
  const now = u.stages[u.stages.length - 1];
  ctx.font = s.font();
  const left = ctx.measureText('−000.0').width + px * 1.8;
  const box = { x0: left, x1: w - px, y0: px * 3.4, y1: h - px * 3 };
  // Bounds over every ellipse and the truth.
  let [xmin, xmax, ymin, ymax] = [Infinity, -Infinity, Infinity, -Infinity];
  const grow = ([x, y]) => { xmin = Math.min(xmin, x); xmax = Math.max(xmax, x); ymin = Math.min(ymin, y); ymax = Math.max(ymax, y); };
  for (const st of u.stages) curve(st.center, st.axes[0], st.axes[1], 24).forEach(grow);
  if (u.truth) grow(u.truth);
  const padX = Math.max((xmax - xmin) * 0.08, 1e-6);
  const padY = Math.max((ymax - ymin) * 0.08, 1e-6);
  xmin -= padX; xmax += padX; ymin -= padY; ymax += padY;
  let kx = (box.x1 - box.x0) / (xmax - xmin);
  let ky = (box.y1 - box.y0) / (ymax - ymin);
  // The same unit on both axes: one scale, so that the ellipse's shape is true.
  if (a.display_unit === b.display_unit) {
    const k = Math.min(kx, ky);
    const cx = (xmin + xmax) / 2;
    const cy = (ymin + ymax) / 2;
    kx = ky = k;
    xmin = cx - (box.x1 - box.x0) / k / 2; xmax = cx + (box.x1 - box.x0) / k / 2;
    ymin = cy - (box.y1 - box.y0) / k / 2; ymax = cy + (box.y1 - box.y0) / k / 2;
  }
  const map = ([x, y]) => [box.x0 + (x - xmin) * kx, box.y1 - (y - ymin) * ky];

  // Grid and ticks.
  ctx.lineWidth = lw;
  ctx.font = s.font(s.small);
  ctx.fillStyle = pal.muted;
  const tx = ticks(xmin, xmax, Math.max(2, Math.floor((box.x1 - box.x0) / (px * 4.5))));
  const ty = ticks(ymin, ymax, Math.max(2, Math.floor((box.y1 - box.y0) / (px * 3))));
  ctx.strokeStyle = pal.grid;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const v of tx.values) {
    const [x] = map([v, ymin]);
    ctx.beginPath(); ctx.moveTo(x, box.y0); ctx.lineTo(x, box.y1); ctx.stroke();
    ctx.fillText(fixed(v, tx.digits), x, box.y1 + px * 0.3);
  }
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const v of ty.values) {
    const [, y] = map([xmin, v]);
    ctx.beginPath(); ctx.moveTo(box.x0, y); ctx.lineTo(box.x1, y); ctx.stroke();
    ctx.fillText(fixed(v, ty.digits), box.x0 - px * 0.4, y);
  }
  ctx.strokeStyle = pal.muted;
  ctx.strokeRect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0);
  ctx.fillStyle = pal.ink;
  ctx.font = s.font();
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  ctx.fillText(`${a.symbol} (${a.display_unit})`, (box.x0 + box.x1) / 2, h - px * 0.2);
  ctx.save();
  ctx.translate(px * 0.9, (box.y0 + box.y1) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = 'middle';
  ctx.fillText(`${b.symbol} (${b.display_unit})`, 0, 0);
  ctx.restore();

  // Earlier stages, faint and numbered; then the current one, filled.
  ctx.save();
  ctx.beginPath();
  ctx.rect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0);
  ctx.clip();
  const earlier = u.stages.slice(0, -1);
  earlier.forEach((st, k) => {
    ctx.globalAlpha = fade(k, earlier.length);
    ctx.strokeStyle = pal.steel;
    ctx.lineWidth = 1.4 * lw;
    ctx.setLineDash([4 * lw, 3 * lw]);
    path(ctx, curve(st.center, st.axes[0], st.axes[1]), map);
    ctx.stroke();
  });
  ctx.setLineDash([]);
  ctx.globalAlpha = 1;
  ctx.fillStyle = pal.blue_fill;
  ctx.strokeStyle = pal.blue;
  ctx.lineWidth = 2.2 * lw;
  path(ctx, curve(now.center, now.axes[0], now.axes[1]), map);
  ctx.fill();
  ctx.stroke();
  const [cx, cy] = map(now.center);
  ctx.fillStyle = pal.blue;
  ctx.beginPath(); ctx.arc(cx, cy, 3 * lw, 0, TAU); ctx.fill();
  if (u.truth) {
    const [x, y] = map(u.truth);
    ctx.strokeStyle = pal.vermillion;
    ctx.lineWidth = 2 * lw;
    cross(ctx, x, y, 5 * lw);
  }
  ctx.restore();
  // Each earlier ellipse's number at its top, inside the frame, where it is clear of the others.
  drawLabels(ctx, s, earlier.map((st, k) => {
    const top = curve(st.center, st.axes[0], st.axes[1], 36).map(map).reduce((m, p) => (p[1] < m[1] ? p : m));
    return {
      text: st.contact === 0 ? 'prior' : String(st.contact), x: top[0], y: top[1] - px * 0.15, font: s.font(s.small, '600'),
      colour: pal.muted, align: 'center', baseline: 'bottom', alpha: Math.min(1, fade(k, earlier.length) + 0.3), optional: true,
    };
  }), [box.x0 + lw, box.y0 + lw, box.x1 - lw, box.y1 - lw]);

  const title = `2σ ellipse of ${a.symbol} and ${b.symbol}`;
  heading(ctx, s, [`${title} · ${now.label}`, title, `${a.symbol}–${b.symbol}`],
    ['dashed: the prior and after each earlier contact, carried into this one', 'dashed: earlier contacts', 'dashed: earlier']);
}

const size = (v) => Math.hypot(...v);

/** The ellipse view in words, for its canvas's label. */
export function describeEllipses(u, names) {
  const [a, b] = u.pair.map((i) => names[i]);
  const unit = a.display_unit !== b.display_unit ? '' : a.display_unit === '°' ? '°' : ` ${a.display_unit}`;
  const one = (st) => `${st.label}: ${fixed(size(st.axes[0]), 3)} by ${fixed(size(st.axes[1]), 3)}${unit}`;
  const earlier = u.stages.slice(0, -1).map(one);
  return `2σ ellipse of ${a.symbol} and ${b.symbol}, the semi-axes ${one(u.stages[u.stages.length - 1])}. ` +
    `Earlier, carried into this contact: ${earlier.length ? earlier.join('; ') : 'none'}.`;
}

/** The ellipsoid view in words. */
export function describeEllipsoid(u) {
  const now = u.stages[u.stages.length - 1];
  const axes = now.angle_axes.map((v) => `${fixed(size(v), 2)}°`).join(', ');
  const plane = now.plane ? `the remaining dependency is the plane ${now.plane.relation}` : 'no dependency left among the angles';
  return `2σ ellipsoid of α, β, γ, ${now.label}: semi-axes ${axes}; ${plane}.`;
}

// ----------------------------------------------------------------- 3-D view

/** The ellipsoid view's orientation as it opens, in radians: { yaw, pitch }. */
export const ORBIT_HOME = Object.freeze({ yaw: -0.6, pitch: 0.35 });

/** World (α, β, γ) to view, seen from `orbit`: turn by yaw about γ, then tilt by pitch. */
function projectFrom(orbit, v) {
  const cy = Math.cos(orbit.yaw), sy = Math.sin(orbit.yaw);
  const cp = Math.cos(orbit.pitch), sp = Math.sin(orbit.pitch);
  const x = cy * v[0] - sy * v[1];
  const d = sy * v[0] + cy * v[1];
  // Screen x right, screen y up, depth away from the viewer.
  return [x, cp * v[2] - sp * d, sp * v[2] + cp * d];
}

/** The outline of the ellipsoid with semi-axes `axes` seen along the depth of `project`. */
function silhouette(project, axes) {
  const q = axes.map(project);
  // The 2×2 shape matrix Σ qᵢ qᵢᵀ of the screen coordinates.
  let m00 = 0, m01 = 0, m11 = 0;
  for (const [x, y] of q) { m00 += x * x; m01 += x * y; m11 += y * y; }
  const mean = (m00 + m11) / 2;
  const r = Math.hypot((m00 - m11) / 2, m01);
  const l1 = Math.max(0, mean + r), l2 = Math.max(0, mean - r);
  const angle = 0.5 * Math.atan2(2 * m01, m00 - m11);
  const e1 = [Math.cos(angle), Math.sin(angle)];
  return [[e1[0] * Math.sqrt(l1), e1[1] * Math.sqrt(l1)], [-e1[1] * Math.sqrt(l2), e1[0] * Math.sqrt(l2)]];
}

/** The α, β, γ 2σ ellipsoids of `u`, seen from `orbit` ({ yaw, pitch }). */
export function drawEllipsoid(ctx, look, u, orbit) {
  const s = setup(ctx, look);
  const project = (v) => projectFrom(orbit, v);
  const { px, lw, pal } = s;
  const w = ctx.canvas.width;
  const h = ctx.canvas.height;
  const now = u.stages[u.stages.length - 1];
  const c0 = now.angle_center;
  const rel = (p) => p.map((v, i) => v - c0[i]);
  // The scale: the largest semi-axis of any stage (the prior's 2σ sphere) fills 40% of the short side.
  const reach = Math.max(1e-6, ...u.stages.flatMap((st) => st.angle_axes.map((a) => Math.hypot(...a))));
  const top = px * 3.4;
  const k = 0.4 * Math.min(w, h - top - px) / (reach * 1.25);
  const ox = w / 2;
  const oy = top + (h - top) / 2;
  const screen = (p) => { const [x, y] = project(rel(p)); return [ox + x * k, oy - y * k]; };
  const flat = ([x, y]) => [ox + x * k, oy - y * k];
  const L = reach * 1.25;

  // The labels, drawn last.
  const labels = [];
  // The plane of the remaining dependency (Fig. 4), under everything.
  if (now.plane) {
    const [p, q] = now.plane.spans;
    const corner = (a, b) => c0.map((c, i) => c + L * (a * p[i] + b * q[i]));
    const corners = [corner(1, 1), corner(-1, 1), corner(-1, -1), corner(1, -1)];
    path(ctx, [...corners, corners[0]], screen);
    ctx.fillStyle = pal.green_fill;
    ctx.fill();
    ctx.strokeStyle = pal.green;
    ctx.lineWidth = lw;
    ctx.stroke();
    const [lx, ly] = screen(corners.reduce((m, c) => (screen(c)[1] > screen(m)[1] ? c : m)));
    labels.push({ text: `plane ${now.plane.relation}`, x: lx, y: ly, font: s.font(1, '600'), colour: pal.green, align: lx < ox ? 'left' : 'right', baseline: 'bottom' });
  }

  // The axes α, β, γ from the centre.
  ['α', 'β', 'γ'].forEach((name, i) => {
    const tip = c0.map((c, j) => c + (j === i ? L : 0));
    const [x0, y0] = screen(c0);
    const [x1, y1] = screen(tip);
    ctx.strokeStyle = pal.body;
    ctx.lineWidth = 1.2 * lw;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
    const [dx, dy] = [x1 - x0, y1 - y0];
    const n = Math.hypot(dx, dy) || 1;
    labels.push({ text: name, x: x1 + (dx / n) * px * 0.8, y: y1 + (dy / n) * px * 0.8, font: s.font(1.1, '600'), colour: pal.ink, align: 'center', baseline: 'middle' });
  });

  // Earlier stages: their outlines, faint.
  const earlier = u.stages.slice(0, -1);
  earlier.forEach((st, j) => {
    const [a, b] = silhouette(project, st.angle_axes);
    ctx.globalAlpha = fade(j, earlier.length) * 0.8;
    ctx.strokeStyle = pal.steel;
    ctx.lineWidth = 1.3 * lw;
    ctx.setLineDash([4 * lw, 3 * lw]);
    path(ctx, curve(project(rel(st.angle_center)).slice(0, 2), a, b), flat);
    ctx.stroke();
  });
  ctx.setLineDash([]);
  ctx.globalAlpha = 1;

  // The current ellipsoid: its outline filled, and its three principal ellipses.
  const [a, b] = silhouette(project, now.angle_axes);
  path(ctx, curve([0, 0], a, b), flat);
  ctx.fillStyle = pal.blue_fill;
  ctx.fill();
  ctx.strokeStyle = pal.blue;
  ctx.lineWidth = 2 * lw;
  ctx.stroke();
  ctx.lineWidth = 1.1 * lw;
  for (const [i, j] of [[0, 1], [1, 2], [0, 2]]) {
    path(ctx, curve([0, 0, 0], now.angle_axes[i], now.angle_axes[j]).map(project), flat);
    ctx.stroke();
  }

  // The observed direction (1, 1, 1), as in Fig. 3.
  const d = 1 / Math.sqrt(3);
  const end = (t) => c0.map((c) => c + t * L * d);
  const [sx0, sy0] = screen(end(-1));
  const [sx1, sy1] = screen(end(1));
  ctx.strokeStyle = pal.vermillion;
  ctx.lineWidth = 1.6 * lw;
  ctx.setLineDash([6 * lw, 4 * lw]);
  ctx.beginPath(); ctx.moveTo(sx0, sy0); ctx.lineTo(sx1, sy1); ctx.stroke();
  ctx.setLineDash([]);
  labels.push({ text: '(1, 1, 1): α + β + γ', x: sx1, y: sy1, font: s.font(1, '600'), colour: pal.vermillion, align: sx1 > ox ? 'right' : 'left', baseline: sy1 < oy ? 'bottom' : 'top' });

  if (u.angle_truth) {
    const [x, y] = screen(u.angle_truth);
    ctx.strokeStyle = pal.vermillion;
    ctx.lineWidth = 2 * lw;
    cross(ctx, x, y, 5 * lw);
  }
  // The (1, 1, 1) label first among them: the axes' names give way to it.
  drawLabels(ctx, s, [labels.at(-1), ...labels.slice(0, -1)], [px * 0.5, px * 3, w - px * 0.5, h - px * 0.2]);

  heading(ctx, s, [`α, β, γ 2σ ellipsoid (Figs. 3–4) · ${now.label}`, 'α, β, γ 2σ ellipsoid (Figs. 3–4)', 'α β γ 2σ'],
    ['drag or arrow keys to turn · Home: back · dashed: earlier stages · × truth', 'drag or arrow keys to turn', 'drag to turn']);
}

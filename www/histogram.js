// A Monte Carlo batch as a histogram, drawn on the page from the batch's
// result (runMonteCarlo, or the page's MonteCarlo batch): for each strategy
// and filter, the share of runs that needed k contacts to determine every
// state, and the share never identified within the contact limit ("none").
// A strategy has its colour; comparing filters, a strategy's later filters
// are lighter shades of it. The legend's rows, the side's values and the
// labels under the groups are sized so that none touches another.
import { ticks } from './uncertainty.js';

/** A "#rrggbb" colour `t` of the way to `to`. */
function mix(from, to, t) {
  const rgb = (c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16));
  const [a, b] = [rgb(from), rgb(to)];
  return `rgb(${a.map((v, i) => Math.round(v + (b[i] - v) * t)).join(', ')})`;
}

/** Every how many groups to label: the first of 1, 2, 5, 10, 20, 50, …
 *  groups that holds `needed` groups (a label's width and a gap). */
function every(needed, groups) {
  for (let decade = 1; decade < groups; decade *= 10) {
    const k = [1, 2, 5].find((k) => k * decade >= needed);
    if (k) return k * decade;
  }
  return groups;
}

/** The items, each once, in the order they first come. */
const distinct = (items) => [...new Set(items)];

/** The lines of `text` that fit `width`, broken at spaces. */
function wrap(ctx, text, width) {
  const lines = [];
  for (const word of text.split(' ')) {
    const last = lines[lines.length - 1];
    if (last !== undefined && ctx.measureText(`${last} ${word}`).width <= width) lines[lines.length - 1] = `${last} ${word}`;
    else lines.push(word);
  }
  return lines;
}

/**
 * Draw `result` ({ max_contacts, strategies: [{ strategy, filter, runs,
 * identified, histogram }] }) on `canvas`, filling it. `look` is the page's
 * ({ scale, text, line, palette }, the palette the catalogue's); `label`
 * names a filter ("ekf" → "EKF") in the legend.
 */
export function drawHistogram(canvas, result, look, label = (name) => name) {
  const { scale = 1, text = 1, line = 1, palette: pal } = look;
  const ctx = canvas.getContext('2d');
  const { width: w, height: h } = canvas;
  const px = (v) => Math.round(v * scale);
  const tx = (v) => Math.round(v * text * scale);
  const font = (size, weight = '') => `${weight} ${Math.max(13, size) * text * scale}px sans-serif`;
  const rows = result.strategies;
  const groups = result.max_contacts + 1; // 1..=max, then "none"
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = pal.paper;
  ctx.fillRect(0, 0, w, h);

  // A strategy in its colour; comparing filters, a later filter lighter.
  const filters = distinct(rows.map((r) => r.filter));
  const hue = { random: pal.vermillion, greedy: pal.blue, eigen: pal.eigen, scripted: pal.scripted };
  const shade = (colour, filter) => mix(colour, pal.paper, (0.7 * filters.indexOf(filter)) / Math.max(1, filters.length - 1));
  const colourOf = (r) => shade(hue[r.strategy] ?? pal.muted, r.filter);
  const share = (r, g) => (100 * (g < result.max_contacts ? r.histogram[g + 1] ?? 0 : r.runs - r.identified)) / Math.max(1, r.runs);
  const top = Math.max(10, ...rows.flatMap((r) => Array.from({ length: groups }, (_, g) => share(r, g))));

  // The title, then the legend in rows, above the chart.
  ctx.textAlign = 'left';
  ctx.textBaseline = 'top';
  ctx.fillStyle = pal.ink;
  ctx.font = font(15, 'bold');
  const title = wrap(ctx, 'Contacts until every state was determined (share of runs)', w - px(16));
  const titleLine = tx(15) + px(3);
  title.forEach((t, n) => ctx.fillText(t, px(8), px(4) + n * titleLine));
  const entries = filters.length > 1
    ? [...distinct(rows.map((r) => r.strategy)).map((k) => [k, hue[k] ?? pal.muted]), ...filters.map((f) => [label(f), shade(pal.muted, f)])]
    : rows.map((r) => [r.strategy, colourOf(r)]);
  ctx.font = font(13);
  const chip = tx(12);
  const legendLine = tx(13) + px(6);
  let [x, y] = [px(8), px(8) + title.length * titleLine];
  ctx.textBaseline = 'middle';
  for (const [name, colour] of entries) {
    const entry = chip + px(4) + ctx.measureText(name).width + px(12);
    if (x + entry > w - px(8) + px(12) && x > px(8)) [x, y] = [px(8), y + legendLine];
    const middle = y + legendLine / 2;
    ctx.fillStyle = colour;
    ctx.fillRect(x, middle - chip / 2, chip, chip);
    ctx.fillStyle = pal.ink;
    ctx.fillText(name, x + chip + px(4), middle);
    x += entry;
  }

  // The chart: the share of runs up the side, a group of bars for each
  // number of contacts along the bottom.
  const area = { left: px(8) + tx(40), right: w - px(8), top: y + legendLine + px(4), bottom: h - px(8) - tx(13) - px(9) };
  const [plotW, plotH] = [area.right - area.left, area.bottom - area.top];
  const hi = top * 1.08;
  const X = (v) => area.left + (v / groups) * plotW;
  const Y = (v) => area.bottom - (v / hi) * plotH;
  const lw = Math.max(1, Math.round(line * scale));
  const values = ticks(0, hi, Math.max(1, Math.min(6, Math.floor(plotH / (1.9 * 13 * text * scale))))).values;
  ctx.textAlign = 'right';
  for (const v of values.filter((v) => v <= hi)) {
    ctx.fillStyle = pal.grid;
    ctx.fillRect(area.left, Math.round(Y(v)), plotW, lw);
    ctx.fillStyle = pal.ink;
    ctx.fillText(`${v.toFixed(0)}%`, area.left - px(6), Y(v));
  }
  ctx.fillStyle = pal.muted;
  ctx.fillRect(area.left - lw, area.top, lw, plotH + lw);
  ctx.fillRect(area.left - lw, area.bottom, plotW + lw, lw);

  // Under each group's middle, its number of contacts (every few groups
  // when they are narrow, and none too close to "none"), and "none" under
  // the last, as near its bar as the canvas allows.
  ctx.textBaseline = 'top';
  ctx.textAlign = 'left';
  ctx.fillStyle = pal.ink;
  const gap = px(6);
  const under = area.bottom + px(4);
  const middle = (g) => X(g + 0.5);
  const noneW = ctx.measureText('none').width;
  const noneLeft = Math.min(middle(groups - 1), w - px(2) - noneW / 2) - noneW / 2;
  ctx.fillText('none', noneLeft, under);
  const step = every((ctx.measureText(String(result.max_contacts)).width + gap) / (plotW / groups), groups);
  ctx.textAlign = 'center';
  for (let n = step; n < groups; n += step) {
    const t = String(n);
    if (middle(n - 1) + ctx.measureText(t).width / 2 + gap <= noneLeft) ctx.fillText(t, middle(n - 1), under);
  }

  const width = 0.8 / Math.max(1, rows.length);
  rows.forEach((r, k) => {
    ctx.fillStyle = colourOf(r);
    for (let g = 0; g < groups; g++) {
      const x0 = g + 0.1 + k * width;
      const [left, right, height] = [X(x0), X(x0 + width * 0.92), share(r, g)];
      if (height > 0) ctx.fillRect(left, Y(height), Math.max(1, right - left), area.bottom - Y(height));
    }
  });
  ctx.restore();
}

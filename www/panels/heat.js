// The heat panel: P as a heatmap (drawn in Rust), or its 2σ ellipses or
// ellipsoid (uncertainty.js), which also say in words what they show; the
// views' buttons, the ellipses' pair, and the ellipsoid turned by drag and keys.
import { sceneLook } from '../display.js';
import { $, el } from '../dom.js';
import { attempt } from '../errors.js';
import { browsed } from './figures.js';
import { ORBIT_HOME, describeEllipses, describeEllipsoid, drawEllipses, drawEllipsoid } from '../uncertainty.js';

/** The views drawn here from App.uncertainty(), not by Rust. */
const SHAPES = {
  ellipse: (ctx, lk, u, s) => drawEllipses(ctx, sceneLook(s, lk), u, s.names.states),
  ellipsoid: (ctx, lk, u, s) => drawEllipsoid(ctx, sceneLook(s, lk), u, s.orbit),
};

/** Whether the view `name` is drawn here, describing itself as it draws. */
export const drawnHere = (name) => Boolean(SHAPES[name]);

/** The heat panel's view drawn on `canvas` with the look `lk`. */
export function drawHeat(s, canvas, lk) {
  const shape = SHAPES[s.view.heat];
  const at = browsed(s);
  if (!shape) return attempt(s, () => s.app.drawHeatmap(canvas, s.view.heat, lk, at));
  const r = attempt(s, () => s.app.uncertainty(s.view.pair[0], s.view.pair[1], at));
  if (!r.ok) return r;
  // The shapes' line joins, fonts and transform stay theirs: the heatmap
  // drawn next on this canvas starts from the context's defaults.
  const ctx = canvas.getContext('2d');
  ctx.save();
  try { shape(ctx, lk, r.result, s); } finally { ctx.restore(); }
  if (canvas === s.canvases.heatmap) {
    const text = s.view.heat === 'ellipse' ? describeEllipses(r.result, s.names.states) : describeEllipsoid(r.result);
    if (canvas.getAttribute('aria-label') !== text) canvas.setAttribute('aria-label', text);
  }
  return r;
}

/** The views' buttons and the pairs of states, y–z and α–β first, from the catalogue. */
export function buildViews(s) {
  const { states } = s.names;
  const pairs = [[4, 5], [1, 2]];
  for (let a = 0; a < states.length; a++) {
    for (let b = a + 1; b < states.length; b++) if (!pairs.some(([x, y]) => x === a && y === b)) pairs.push([a, b]);
  }
  $('pair').replaceChildren(...pairs.map(([a, b]) => el('option', { value: `${a},${b}` }, `${states[a].symbol} – ${states[b].symbol}`)));
  $('views').replaceChildren(...s.names.views.map((v) =>
    el('button', { type: 'button', dataset: { view: v.name }, 'aria-pressed': String(v.name === s.view.heat), title: v.description }, v.label)));
}

export function setView(s, name) {
  s.view.heat = name;
  for (const b of $('views').querySelectorAll('button')) b.setAttribute('aria-pressed', String(b.dataset.view === name));
  $('pair-box').hidden = name !== 'ellipse';
  // The 3-D view turns with the arrow keys while its canvas has the focus.
  if (name === 'ellipsoid') s.canvases.heatmap.tabIndex = 0;
  else s.canvases.heatmap.removeAttribute('tabindex');
  s.dirty.heat = true;
}

/** The next view, after the last the first. */
export function nextView(s) {
  const views = s.names.views.map((v) => v.name);
  return views[(views.indexOf(s.view.heat) + 1) % views.length];
}

/** The ellipses' pair as the list chooses it. */
export function choosePair(s) {
  s.view.pair = $('pair').value.split(',').map(Number);
  s.dirty.heat = true;
}

/** Turn the 3-D view by (dyaw, dpitch) radians; the pitch stays within ±85°. */
function turnOrbit(s, dyaw, dpitch) {
  s.orbit.yaw += dyaw;
  s.orbit.pitch = Math.max(-1.48, Math.min(1.48, s.orbit.pitch + dpitch));
  s.dirty.heat = true;
}

/** A drag on the ellipsoid's canvas: its start, each move, its end. */
export function dragStart(s, event) {
  if (s.view.heat !== 'ellipsoid') return;
  s.drag = { x: event.clientX, y: event.clientY };
  s.canvases.heatmap.setPointerCapture(event.pointerId);
}
export function dragMove(s, event) {
  if (!s.drag) return;
  turnOrbit(s, (event.clientX - s.drag.x) * 0.01, (event.clientY - s.drag.y) * 0.01);
  s.drag = { x: event.clientX, y: event.clientY };
}
export function dragEnd(s) {
  s.drag = null;
}

const STEP = Math.PI / 18;
const TURNS = { ArrowLeft: [-STEP, 0], ArrowRight: [STEP, 0], ArrowUp: [0, STEP], ArrowDown: [0, -STEP] };

/** The arrow keys turn the ellipsoid, Home turns it back. */
export function orbitKey(s, event) {
  if (s.view.heat !== 'ellipsoid') return;
  if (event.key === 'Home') Object.assign(s.orbit, ORBIT_HOME);
  else if (TURNS[event.key]) turnOrbit(s, ...TURNS[event.key]);
  else return;
  event.preventDefault();
  s.dirty.heat = true;
}

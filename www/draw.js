// The three canvases, drawn where marked dirty: the scene (scene.js, a move
// animated), the traces (Rust) and the heat panel's view. Each drawn frame's
// time, and each canvas's share of it, goes into `s.measured`.
import { look, sceneLook } from './display.js';
import { $ } from './dom.js';
import { attempt } from './errors.js';
import { drawHeat } from './panels/heat.js';
import { shownFigure } from './panels/figures.js';
import { blend, drawScene } from './scene.js';

const DEG = Math.PI / 180;

/** A pose for scene.js from the snapshot's values of the states. */
function pose(s, values) {
  return {
    alpha: values.alpha_deg * DEG,
    beta: values.beta_deg * DEG,
    gamma: values.gamma_deg * DEG,
    y: values.y,
    z: values.z,
    F: values.force,
    r: s.snap.r,
    l: s.snap.l,
  };
}
export const truthPose = (s) => pose(s, s.shown.truth ?? s.shown.estimate);
export const ghostPose = (s) => pose(s, s.shown.estimate);

/** The last 1,000 to 2,000 of `list`, with `value`. */
function note(list, value) {
  list.push(value);
  if (list.length > 2000) list.splice(0, 1000);
}

/** Run `f`, noting its time under `part`. */
function timed(s, part, f) {
  const t0 = performance.now();
  f();
  note(s.measured.partTimes[part], performance.now() - t0);
}

/** The traces of the whole run, or of the contact shown per contact. */
export const drawTraces = (s, canvas, lk) => attempt(s, () => s.app.drawTraces(canvas, lk, s.figure.per ? shownFigure(s) : null));

/** Draw what is dirty; whether anything was. */
export function draw(s, now) {
  const { canvases, dirty, player, shown } = s;
  const lk = look(s);
  let drew = false;
  if (dirty.scene) {
    let truth = truthPose(s);
    let ghost = ghostPose(s);
    let caption = shown.caption;
    if (player.anim) {
      const t = Math.min(1, (now - player.anim.start) / player.anim.duration);
      const eased = t < 0.5 ? 2 * t * t : 1 - Math.pow(-2 * t + 2, 2) / 2;
      truth = blend(player.anim.from.truth, truth, eased);
      ghost = blend(player.anim.from.ghost, ghost, eased);
      caption = player.anim.label;
      // The move done, the caption says where it led.
      if (t >= 1) {
        player.anim = null;
        caption = shown.caption;
      }
    }
    if ($('scene-caption').textContent !== caption) $('scene-caption').textContent = caption;
    timed(s, 'scene', () => drawScene(canvases.scene.getContext('2d'), sceneLook(s, lk), truth, s.view.ghost && shown.truth ? ghost : null));
    dirty.scene = Boolean(player.anim);
    drew = true;
  }
  if (dirty.traces) {
    timed(s, 'traces', () => drawTraces(s, canvases.traces, lk));
    dirty.traces = false;
    drew = true;
  }
  if (dirty.heat && !s.inside.open) {
    timed(s, 'heatmap', () => drawHeat(s, canvases.heatmap, lk));
    dirty.heat = false;
    drew = true;
  }
  return drew;
}

/** Draw the frame at `now`; a frame drawn notes its time since `t0`, when it began. */
export function drawFrame(s, now, t0) {
  if (draw(s, now)) note(s.measured.frameTimes, performance.now() - t0);
}

/** Each canvas sized to its box in device pixels, and drawn again. */
export function fitCanvases(s) {
  const dpr = window.devicePixelRatio || 1;
  for (const c of Object.values(s.canvases)) {
    const box = c.parentElement.getBoundingClientRect();
    const w = Math.max(1, Math.round(box.width * dpr));
    const h = Math.max(1, Math.round(box.height * dpr));
    if (c.width !== w || c.height !== h) {
      c.width = w;
      c.height = h;
    }
  }
  s.dirty.scene = s.dirty.traces = s.dirty.heat = true;
  // A resized canvas is blank: draw it before this frame is painted, not in the next.
  if (s.snap) draw(s, performance.now());
}

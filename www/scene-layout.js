// The scene of scene.js laid out: the geometry and where each mark and label goes.
//
// Geometry follows the measurement model exactly. In the sensor frame
// (y lateral, z along the gripper axis, metres), before any turn:
//   contact point  p = (r − y, L + z)
//   surface normal n = (−cos(α + β), −sin(α + β))
//   force on peg   f = F·(−cos θ, −sin θ),  θ = α + β + γ
//   peg axis       tilted by β from the gripper axis
// After an odd number of turns the sensor frame is the mirror image of the
// world (the model's s = −1); mirrored back, the same formulas hold with the
// mapped state, so the picture shows the world as it is: a Turn swings the
// peg's tilt β (and offset y) to the other side, a Tilt turns the robot
// against the surface, a Reverse swings the force to the other side of the
// normal and the sliding arrow with it. The picture is turned so that n
// points up.
//
// The robot is drawn to scale, as large as the canvas allows with every mark
// and label on it; arrows, angle marks and text are sized by a pixel unit
// that grows with the canvas. Each label takes the first place near its mark
// that is clear of the other labels, the arrows, the surface and the edge,
// and off the robot; a label set away from its mark gets a
// leader line.

export const LEGEND = 'dashed = estimate';
// An arrowhead's length, in line widths.
const HEAD = 3.7;

const rot = (v, a) => [v[0] * Math.cos(a) - v[1] * Math.sin(a), v[0] * Math.sin(a) + v[1] * Math.cos(a)];
const add = (a, b) => [a[0] + b[0], a[1] + b[1]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];
const mul = (a, k) => [a[0] * k, a[1] * k];
const angleOf = (v) => Math.atan2(v[1], v[0]);
const unit = (a) => [Math.cos(a), Math.sin(a)];
export const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

/// The picture in the sensor frame for parameters in SI units and radians.
export function geometry(q) {
  const nu = q.alpha + q.beta;
  const theta = nu + q.gamma;
  const p = [q.r - q.y, q.l + q.z];
  const n = [-Math.cos(nu), -Math.sin(nu)];
  const f = [-Math.cos(theta), -Math.sin(theta)];
  const axisUp = [Math.sin(q.beta), -Math.cos(q.beta)];
  const across = [Math.cos(q.beta), Math.sin(q.beta)];
  const length = 0.1;
  const p2 = sub(p, mul(across, 2 * q.r));
  const peg = [p, p2, add(p2, mul(axisUp, length)), add(p, mul(axisUp, length))];
  return { p, n, f, peg, axisUp, tangent: [-n[1], n[0]] };
}

/// A world transform: the true contact point at `anchor`, the true normal up.
function transform(g, anchor, k) {
  const psi = -Math.PI / 2 - angleOf(g.n);
  const point = (v) => add(anchor, mul(rot(sub(v, g.p), psi), k));
  const dir = (v) => rot(v, psi);
  return { point, dir };
}

/// The signed turn from angle a0 to a1, in (−π, π].
function turn(a0, a1) {
  let d = a1 - a0;
  while (d > Math.PI) d -= 2 * Math.PI;
  while (d <= -Math.PI) d += 2 * Math.PI;
  return d;
}

function arcPoints(centre, radius, a0, d) {
  const n = Math.max(2, Math.ceil(Math.abs(d) / 0.05));
  return Array.from({ length: n + 1 }, (_, i) => add(centre, mul(unit(a0 + (d * i) / n), radius)));
}

/// Does the segment a–b come within `pad` of the box [x0, y0, x1, y1]?
function segmentHits(a, b, pad, box) {
  const d = sub(b, a);
  let t0 = 0;
  let t1 = 1;
  for (const [p, q] of [[-d[0], a[0] - box[0] + pad], [d[0], box[2] + pad - a[0]], [-d[1], a[1] - box[1] + pad], [d[1], box[3] + pad - a[1]]]) {
    if (p === 0) {
      if (q < 0) return false;
    } else if (p < 0) {
      t0 = Math.max(t0, q / p);
    } else {
      t1 = Math.min(t1, q / p);
    }
  }
  return t0 <= t1;
}

function inside(point, polygon) {
  let odd = false;
  for (let i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    const [a, b] = [polygon[i], polygon[j]];
    if ((a[1] > point[1]) !== (b[1] > point[1]) && point[0] < a[0] + ((point[1] - a[1]) * (b[0] - a[0])) / (b[1] - a[1])) odd = !odd;
  }
  return odd;
}

function polygonHits(polygon, box) {
  return inside([(box[0] + box[2]) / 2, (box[1] + box[3]) / 2], polygon)
    || polygon.some((a, i) => segmentHits(a, polygon[(i + 1) % polygon.length], 0, box));
}

const overlap = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];

/// The box of size `size` just beyond `at` in the direction `dir`, `gap` away.
function beyond(at, dir, gap, size) {
  const d = unit(angleOf(dir));
  const c = add(add(at, mul(d, gap)), mul([d[0] * size[0], d[1] * size[1]], 0.5 / Math.max(Math.abs(d[0]), Math.abs(d[1]))));
  return [c[0] - size[0] / 2, c[1] - size[1] / 2, c[0] + size[0] / 2, c[1] + size[1] / 2];
}

export function grow(bounds, box) {
  bounds[0] = Math.min(bounds[0], box[0]);
  bounds[1] = Math.min(bounds[1], box[1]);
  bounds[2] = Math.max(bounds[2], box[2]);
  bounds[3] = Math.max(bounds[3], box[3]);
}

/// The extent of a shape as drawn, its stroke included.
export function extent(shape) {
  const pad = shape.stroke ? shape.width / 2 : 0;
  const box = [Infinity, Infinity, -Infinity, -Infinity];
  for (const [x, y] of shape.points) grow(box, [x - pad, y - pad, x + pad, y + pad]);
  return box;
}

/**
 * Everything drawn for a world scale `k` (pixels per metre) with the true
 * contact point at `anchor`: the shapes in drawing order (those marked wide
 * span the canvas at any scale); the arrows and the surface as bars
 * (segments with a half-width) no label may cross; the robot and the angle
 * marks as bodies a label should keep off; and the labels, each with the mark
 * it names, the places near it to try, best first, and the side of the
 * surface it keeps to.
 */
function sketch(s, k, anchor) {
  const { u, lw, pal, g, e } = s;
  const T = transform(g, anchor, k);
  const shapes = [];
  const bars = [];
  const bodies = [];
  const labels = [];
  const stroke = (points, colour, width, more) => shapes.push({ points, stroke: colour, width, ...more });
  const fill = (points, colour, more) => shapes.push({ points, closed: true, fill: colour, ...more });
  const arrow = (from, to, colour, width) => {
    const d = sub(to, from);
    const len = Math.hypot(d[0], d[1]);
    if (len < 1e-6) return;
    const head = HEAD * width;
    const along = mul(d, 1 / len);
    const side = mul([-along[1], along[0]], head / 2);
    const base = sub(to, mul(along, head));
    stroke([from, base], colour, width);
    fill([to, add(base, side), sub(base, side)], colour);
    bars.push({ a: from, b: base, pad: width / 2 }, { a: base, b: to, pad: head / 2 });
  };
  const wedge = (centre, radius, a0, a1, colour, width) => {
    const d = turn(a0, a1);
    const rim = arcPoints(centre, radius, a0, d);
    fill([centre, ...rim], colour, { alpha: 0.3 });
    stroke(rim, colour, width);
    bodies.push([centre, ...rim]);
    return { at: add(centre, mul(unit(a0 + d / 2), radius)), out: unit(a0 + d / 2) };
  };
  const [ax, ay] = anchor;
  const top = ay - 1.5 * lw;
  const bottom = ay + 12 * u + 0.6 * lw;
  // A label keeps to its mark's side of the surface where it can.
  const label = (text, font, colour, target, near, side = [0, 0, s.w, top]) => labels.push({ text, font, colour, target, near, side });

  // The surface, level, hatched below.
  stroke([[6 * u, ay], [s.w - 6 * u, ay]], pal.ink, 3 * lw, { wide: true });
  for (let x = 14 * u; x < s.w - 6 * u; x += 12 * u) {
    stroke([[x, ay + 2 * u], [x - 9 * u, ay + 12 * u]], pal.muted, 1.2 * lw, { wide: true });
  }
  bars.push({ a: [0, (top + bottom) / 2], b: [s.w, (top + bottom) / 2], pad: (bottom - top) / 2 });

  // The estimated pose, dashed, under the true one.
  if (e) {
    const dash = [6 * u, 5 * u];
    stroke(e.peg.map(T.point), pal.blue, 2 * lw, { closed: true, dash });
    const c = T.point(e.p);
    const t = T.dir(e.tangent);
    // The estimated surface, as wide as the true one at most: on a narrow
    // canvas it must not squeeze the robot.
    let [from, to] = [-120 * u, 120 * u];
    if (Math.abs(t[0]) > 1e-9) {
      const [a, b] = [(6 * u - c[0]) / t[0], (s.w - 6 * u - c[0]) / t[0]];
      [from, to] = [Math.max(from, Math.min(a, b)), Math.min(to, Math.max(a, b))];
    }
    stroke([add(c, mul(t, from)), add(c, mul(t, to))], pal.blue, 2 * lw, { dash, wide: true });
  }

  // End effector, force sensor, gripper.
  const box = (cy, half, near, far) => [[cy - half, near], [cy + half, near], [cy + half, far], [cy - half, far]].map(T.point);
  for (const [part, colour] of [[box(0, 0.03, -0.05, -0.018), pal.body], [box(0, 0.018, -0.018, 0), pal.orange], [box(0, 0.028, 0, 0.01), pal.steel]]) {
    fill(part, colour);
    bodies.push(part);
  }

  // The peg.
  const peg = g.peg.map(T.point);
  shapes.push({ points: peg, closed: true, fill: pal.peg, stroke: pal.ink, width: 2 * lw });
  bodies.push(peg);

  // Fingers, closed on the peg where it is held.
  const held = g.peg[3][1] - g.p[1] ? (0.03 - g.p[1]) / (g.peg[3][1] - g.p[1]) : 0;
  const heldAt = add(mul(add(g.peg[0], g.peg[1]), 0.5), mul(sub(mul(add(g.peg[2], g.peg[3]), 0.5), mul(add(g.peg[0], g.peg[1]), 0.5)), held));
  const grip = s.r + 0.004;
  for (const side of [-1, 1]) {
    const finger = box(heldAt[0] + side * grip, 0.004, 0.01, 0.05);
    fill(finger, pal.finger);
    bodies.push(finger);
  }

  // Gripper axis, and β between it and the peg axis.
  stroke([T.point([0, 0.004]), T.point([0, 0.075])], pal.muted, 1.5 * lw, { dash: [8 * u, 4 * u, 2 * u, 4 * u] });
  const pegTopMid = mul(add(g.peg[2], g.peg[3]), 0.5);
  const pegBottomMid = mul(add(g.peg[0], g.peg[1]), 0.5);
  const beta = wedge(T.point(pegTopMid), 0.05 * k, angleOf(T.dir([0, 1])), angleOf(T.dir(sub(pegBottomMid, pegTopMid))), pal.green, 2.5 * lw);
  label('β', s.symbol, pal.green, beta.at, [[beta.out, 4 * u], [[-beta.out[1], beta.out[0]], 4 * u], [[beta.out[1], -beta.out[0]], 4 * u]]);

  // The normal, the force, and γ between them as a wedge out past the
  // arrow's tip, so that a friction angle of a few degrees shows.
  const up = -Math.PI / 2;
  const f = T.dir(g.f);
  const tip = add(anchor, mul(f, Math.min(110, 14 * s.F) * u));
  const reach = 130 * u;
  const gamma = wedge(anchor, reach, up, angleOf(f), pal.vermillion, 3 * lw);
  stroke([tip, add(anchor, mul(f, reach))], pal.vermillion, lw);
  const normalTop = [ax, ay - 150 * u];
  stroke([anchor, normalTop], pal.muted, 1.5 * lw, { dash: [5 * u, 4 * u] });
  bars.push({ a: anchor, b: normalTop, pad: 0.75 * lw });
  const forceWidth = 3.5 * lw;
  arrow(anchor, tip, pal.vermillion, forceWidth);
  const clearance = (HEAD * forceWidth) / 2 + 3 * u;
  // F beside the tip on the side away from the normal, beyond the tip, or
  // across the normal at the tip's height.
  const away = f[0] >= 0 ? [-f[1], f[0]] : [f[1], -f[0]];
  label('F', s.symbol, pal.vermillion, tip, [[away, clearance], [f, clearance], [[away[0] >= 0 ? -1 : 1, 0], clearance, [ax, tip[1]]]]);
  label('γ', s.symbol, pal.vermillion, gamma.at, [[gamma.out, 5 * u], [mul(away, -1), 5 * u], [away, 5 * u]]);
  const lineSide = [ax, ay - 138 * u];
  if (!s.bare) label('normal', s.small, pal.muted, normalTop, [[[-1, 0], 5 * u, lineSide], [[1, 0], 5 * u, lineSide], [[0, -1], 4 * u]]);

  // α between the surface and the peg's side.
  const side = T.dir(g.axisUp);
  const alpha = wedge(anchor, 34 * u, side[0] >= 0 ? 0 : Math.PI, angleOf(side), pal.blue, 2 * lw);
  label('α', s.symbol, pal.blue, alpha.at, [[alpha.out, 4 * u]]);

  shapes.push({ points: arcPoints(anchor, 5 * u, 0, 2 * Math.PI), closed: true, fill: pal.ink });

  // Sliding: against the tangential part of the force.
  if (Math.abs(f[0]) > 1e-6) {
    const dir = f[0] > 0 ? -1 : 1;
    const y = ay + 30 * u;
    const [from, to] = [[ax - dir * 40 * u, y], [ax + dir * 40 * u, y]];
    arrow(from, to, pal.ink, 3 * lw);
    if (!s.bare) label('sliding', s.small, pal.ink, [ax, y], [[[0, 1], 9 * u], [[dir, 0], 4 * u, to], [[-dir, 0], 4 * u, from]], [0, bottom, s.w, s.h]);
  }

  if (e && !s.noLegend) {
    const m = s.margin;
    const corners = [[[s.w - m, s.h - m], [-1, -1]], [[m, s.h - m], [1, -1]], [[s.w - m, m], [-1, 1]], [[m, m], [1, 1]]];
    labels.push({ text: LEGEND, font: s.small, colour: pal.blue, target: corners[0][0], near: corners.map(([at, d]) => [d, 0, at]), side: [0, 0, s.w, s.h], legend: true });
  }
  return { shapes, bars, bodies, labels };
}

/**
 * The drawing laid out on the canvas, a strip `reserve` high left free along
 * its bottom: the largest world scale at which everything, each label in its
 * first place, fits inside the margin, the drawing centred; then each label
 * in the first clear place. `clear` is false where some label found none;
 * `k` is the world scale.
 */
export function layout(s, size, reserve) {
  const { w, h, u, margin } = s;
  const firstBox = (l) => beyond(l.near[0][2] ?? l.target, l.near[0][0], l.near[0][1], size(l));
  const spread = (k) => {
    const b = [Infinity, Infinity, -Infinity, -Infinity];
    const { shapes, labels } = sketch(s, k, [0, 0]);
    for (const shape of shapes) {
      const x = extent(shape);
      grow(b, shape.wide ? [b[0], x[1], b[2], x[3]] : x);
    }
    for (const l of labels) if (!l.legend) grow(b, firstBox(l));
    return b;
  };
  const fits = (b) => b[2] - b[0] <= w - 2 * margin && b[3] - b[1] <= h - reserve - 2 * margin;
  // Fourteen halvings find the scale to within 0.2 % of the usual one.
  let lo = 0;
  let hi = 20 * Math.max(w, h);
  for (let i = 0; i < 14; i++) {
    const mid = (lo + hi) / 2;
    if (fits(spread(mid))) lo = mid;
    else hi = mid;
  }
  const b = spread(lo);
  const { shapes, bars, bodies, labels } = sketch(s, lo, [(w - b[0] - b[2]) / 2, (h - reserve - b[1] - b[3]) / 2]);

  // First among the places near the mark and a ring around it, off the robot
  // and on the mark's side of the surface; failing that, off the robot on
  // either side; failing that, anywhere clear, and the plan is not clear (a
  // label on the peg or the gripper hides it).
  const placed = [];
  const within = (box, area) => box[0] >= area[0] && box[1] >= area[1] && box[2] <= area[2] && box[3] <= area[3];
  const canvas = [margin / 2, margin / 2, w - margin / 2, h - margin / 2];
  const free = (box, l, side, off) =>
    within(box, canvas)
    && !placed.some((p) => overlap(p.box, box))
    && !bars.some((bar) => segmentHits(bar.a, bar.b, bar.pad, box))
    && !(side && !within(box, l.side))
    && !(off && bodies.some((body) => polygonHits(body, box)));
  let clear = true;
  for (const l of labels) {
    const sz = size(l);
    const near = l.near.map(([dir, gap, at]) => ({ box: beyond(at ?? l.target, dir, gap, sz), far: false }));
    const ring = (reach) => {
      const out = [];
      for (let r = 8 * u; r <= reach; r += 8 * u) {
        for (let i = 0; i < 16; i++) out.push({ box: beyond(l.target, unit((i * Math.PI) / 8), r, sz), far: !l.legend });
      }
      return out;
    };
    let spot = [...near, ...ring(60 * u)].find((c) => free(c.box, l, true, true));
    if (!spot) {
      const far = [...near, ...ring(Math.hypot(w, h))];
      spot = far.find((c) => free(c.box, l, false, true));
      if (!spot) {
        clear = false;
        spot = far.find((c) => free(c.box, l, false, false)) ?? near[0];
      }
    }
    placed.push({ ...l, ...spot });
  }

  // A leader from each label set away from its mark.
  for (const p of placed) {
    if (!p.far) continue;
    const end = [clamp(p.target[0], p.box[0], p.box[2]), clamp(p.target[1], p.box[1], p.box[3])];
    shapes.push({ points: [p.target, end], stroke: p.colour, width: s.lw });
  }
  return { shapes, placed, clear, k: lo };
}

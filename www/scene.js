// The 2-D set-up of the paper's Figs. 1–2, drawn in a world frame where the
// surface is level: end effector, force sensor, gripper, the peg at its
// grasp error β, the contact point, the measured force with the surface
// normal and the friction angle γ, and the sliding direction.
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

const INK = '#1e1e1e';
const MUTED = '#6b6b6b';
const BLUE = '#0072b2';
const VERMILLION = '#d55e00';
const ORANGE = '#e69f00';
const GREEN = '#009e73';
const STEEL = '#8d99a6';

const rot = (v, a) => [v[0] * Math.cos(a) - v[1] * Math.sin(a), v[0] * Math.sin(a) + v[1] * Math.cos(a)];
const add = (a, b) => [a[0] + b[0], a[1] + b[1]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];
const mul = (a, k) => [a[0] * k, a[1] * k];
const angleOf = (v) => Math.atan2(v[1], v[0]);

/// The picture in the sensor frame for parameters in SI units and radians.
function geometry(q) {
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
  return { point, dir, psi };
}

function arrow(ctx, from, to, colour, width, head) {
  const d = sub(to, from);
  const len = Math.hypot(d[0], d[1]);
  if (len < 1e-6) return;
  const u = mul(d, 1 / len);
  const side = [-u[1], u[0]];
  const base = sub(to, mul(u, head));
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineWidth = width;
  ctx.beginPath();
  ctx.moveTo(...from);
  ctx.lineTo(...base);
  ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(...to);
  ctx.lineTo(...add(base, mul(side, head * 0.5)));
  ctx.lineTo(...sub(base, mul(side, head * 0.5)));
  ctx.closePath();
  ctx.fill();
}

function arc(ctx, centre, radius, a0, a1, colour, width, label, font) {
  let d = a1 - a0;
  while (d > Math.PI) d -= 2 * Math.PI;
  while (d < -Math.PI) d += 2 * Math.PI;
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.beginPath();
  ctx.arc(centre[0], centre[1], radius, a0, a0 + d, d < 0);
  ctx.stroke();
  // A narrow angle keeps its label clear of the lines that bound it.
  const mid = a0 + (Math.abs(d) < 0.35 ? Math.sign(d || 1) * 0.35 : d / 2);
  ctx.fillStyle = colour;
  ctx.font = font;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText(label, centre[0] + Math.cos(mid) * (radius + 12 * (width / 2)), centre[1] + Math.sin(mid) * (radius + 12 * (width / 2)));
}

function polygon(ctx, points) {
  ctx.beginPath();
  ctx.moveTo(...points[0]);
  for (const p of points.slice(1)) ctx.lineTo(...p);
  ctx.closePath();
}

/**
 * Draw the scene.
 * @param ctx      CanvasRenderingContext2D of a canvas sized in device pixels
 * @param dpr      device-pixel ratio
 * @param truth    {alpha, beta, gamma, y, z, F, r, l} (radians, metres, newtons)
 * @param ghost    the estimated pose with the same keys, or null
 */
export function drawScene(ctx, dpr, truth, ghost) {
  const w = ctx.canvas.width;
  const h = ctx.canvas.height;
  const px = (v) => v * dpr;
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';

  // The robot leans right for α + β in (0°, 90°): the contact sits left of centre.
  const anchor = [w * 0.32, h * 0.76];
  const k = Math.min((h * 0.7) / 0.16, (w * 0.64) / 0.17);
  const g = geometry(truth);
  const T = transform(g, anchor, k);
  const label = `600 ${px(17)}px system-ui, sans-serif`;
  const small = `${px(13)}px system-ui, sans-serif`;

  // The surface, level, hatched below.
  ctx.strokeStyle = INK;
  ctx.lineWidth = px(3);
  ctx.beginPath();
  ctx.moveTo(px(8), anchor[1]);
  ctx.lineTo(w - px(8), anchor[1]);
  ctx.stroke();
  ctx.lineWidth = px(1.2);
  ctx.strokeStyle = MUTED;
  for (let x = px(14); x < w - px(8); x += px(12)) {
    ctx.beginPath();
    ctx.moveTo(x, anchor[1] + px(2));
    ctx.lineTo(x - px(9), anchor[1] + px(12));
    ctx.stroke();
  }

  // The estimated pose, dashed, under the true one.
  if (ghost) {
    const e = geometry(ghost);
    ctx.setLineDash([px(6), px(5)]);
    ctx.strokeStyle = BLUE;
    ctx.lineWidth = px(2);
    polygon(ctx, e.peg.map(T.point));
    ctx.stroke();
    const c = T.point(e.p);
    const t = T.dir(e.tangent);
    ctx.beginPath();
    ctx.moveTo(...add(c, mul(t, -px(120))));
    ctx.lineTo(...add(c, mul(t, px(120))));
    ctx.stroke();
    ctx.setLineDash([]);
  }

  // End effector, force sensor, gripper.
  const box = (cy, half, top, bottom) => [[cy - half, top], [cy + half, top], [cy + half, bottom], [cy - half, bottom]].map(T.point);
  ctx.fillStyle = '#4a5560';
  polygon(ctx, box(0, 0.03, -0.05, -0.018));
  ctx.fill();
  ctx.fillStyle = ORANGE;
  polygon(ctx, box(0, 0.018, -0.018, 0.0));
  ctx.fill();
  ctx.fillStyle = STEEL;
  polygon(ctx, box(0, 0.028, 0.0, 0.01));
  ctx.fill();

  // The peg.
  ctx.fillStyle = '#d9dde2';
  ctx.strokeStyle = INK;
  ctx.lineWidth = px(2);
  polygon(ctx, g.peg.map(T.point));
  ctx.fill();
  ctx.stroke();

  // Fingers, closed on the peg where it is held.
  const held = g.peg[3][1] - g.p[1] ? (0.03 - g.p[1]) / (g.peg[3][1] - g.p[1]) : 0;
  const heldAt = add(mul(add(g.peg[0], g.peg[1]), 0.5), mul(sub(mul(add(g.peg[2], g.peg[3]), 0.5), mul(add(g.peg[0], g.peg[1]), 0.5)), held));
  const grip = truth.r + 0.004;
  ctx.fillStyle = 'rgba(90, 102, 114, 0.9)';
  for (const side of [-1, 1]) {
    polygon(ctx, box(heldAt[0] + side * grip, 0.004, 0.01, 0.05));
    ctx.fill();
  }

  // Gripper axis, and β between it and the peg axis.
  const axisTop = T.point([0, 0.004]);
  const axisBottom = T.point([0, 0.075]);
  ctx.setLineDash([px(8), px(4), px(2), px(4)]);
  ctx.strokeStyle = MUTED;
  ctx.lineWidth = px(1.5);
  ctx.beginPath();
  ctx.moveTo(...axisTop);
  ctx.lineTo(...axisBottom);
  ctx.stroke();
  ctx.setLineDash([]);
  const pegTopMid = mul(add(g.peg[2], g.peg[3]), 0.5);
  const pegBottomMid = mul(add(g.peg[0], g.peg[1]), 0.5);
  const betaCentre = T.point(pegTopMid);
  const down = angleOf(T.dir([0, 1]));
  const pegDown = angleOf(T.dir(sub(pegBottomMid, pegTopMid)));
  arc(ctx, betaCentre, px(34), down, pegDown, GREEN, px(2), 'β', label);

  // Contact point, normal, force, γ.
  const up = -Math.PI / 2;
  ctx.setLineDash([px(5), px(4)]);
  ctx.strokeStyle = MUTED;
  ctx.lineWidth = px(1.5);
  ctx.beginPath();
  ctx.moveTo(...anchor);
  ctx.lineTo(anchor[0], anchor[1] - px(118));
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.fillStyle = MUTED;
  ctx.font = small;
  ctx.textAlign = 'right';
  ctx.fillText('normal', anchor[0] - px(4), anchor[1] - px(116));

  const f = T.dir(g.f);
  const forceLength = px(Math.min(120, 14 * truth.F));
  const tip = add(anchor, mul(f, forceLength));
  arrow(ctx, anchor, tip, VERMILLION, px(3.5), px(13));
  ctx.fillStyle = VERMILLION;
  ctx.font = label;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText('F', ...add(tip, mul(f, px(14))));
  arc(ctx, anchor, px(54), up, angleOf(f), VERMILLION, px(2), 'γ', label);

  // α between the surface and the peg's side.
  const pegSide = T.dir(g.axisUp);
  const along = pegSide[0] >= 0 ? 0 : Math.PI;
  arc(ctx, anchor, px(30), along, angleOf(pegSide), BLUE, px(2), 'α', label);

  ctx.fillStyle = INK;
  ctx.beginPath();
  ctx.arc(anchor[0], anchor[1], px(5), 0, 2 * Math.PI);
  ctx.fill();

  // Sliding: against the tangential part of the force.
  if (Math.abs(f[0]) > 1e-6) {
    const dir = f[0] > 0 ? -1 : 1;
    const y = anchor[1] + px(30);
    arrow(ctx, [anchor[0] - dir * px(40), y], [anchor[0] + dir * px(40), y], INK, px(3), px(11));
    ctx.fillStyle = INK;
    ctx.font = small;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    ctx.fillText('sliding', anchor[0], y + px(9));
  }

  if (ghost) {
    ctx.font = small;
    ctx.fillStyle = BLUE;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'bottom';
    ctx.fillText('dashed = estimate', w - px(6), h - px(4));
  }
  ctx.restore();
}

/// Parameters between two poses, for animating a move.
export function blend(a, b, t) {
  const out = {};
  for (const key of Object.keys(a)) out[key] = a[key] + (b[key] - a[key]) * t;
  return out;
}

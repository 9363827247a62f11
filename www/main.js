// The page: drives the frame loop, turns clicks and keys into calls on the
// WebAssembly App, and shows what it says. All estimation and drawing of the
// charts happens in Rust; the scene is drawn by scene.js.
import init, { App, catalogue, drawMonteCarlo, hasPanicked, MonteCarlo, panicMessage, parseWrenchCsv } from '../pkg/contact_ekf.js';
import { blend, drawScene } from './scene.js';
import { ORBIT_HOME, describeEllipses, describeEllipsoid, drawEllipses, drawEllipsoid, orbit } from './uncertainty.js';

const $ = (id) => document.getElementById(id);
const DEG = Math.PI / 180;
/** The names, units, moves, settings and limits, from Rust (catalogue()). */
let names;

/** An element with attributes and children (strings become text nodes). */
function el(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (v === false || v === null || v === undefined) continue;
    if (k === 'dataset') Object.assign(node.dataset, v);
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  node.append(...children.filter((c) => c !== null && c !== undefined));
  return node;
}

let app;
let snap;
let shownContacts = -1;
const view = { heat: 'raw', ghost: true, pair: [4, 5] };
/** The traces: the whole run, or one contact alone (`contact`; null follows the current one). */
const figure = { per: false, contact: null };
/** The heat panel's views drawn here from App.uncertainty(), not by Rust. */
const SHAPES = { ellipse: drawEllipses, ellipsoid: drawEllipsoid };
const player = { playing: true, speed: 200, carry: 0, auto: false, waitUntil: 0, anim: null, last: 0 };
const dirty = { scene: true, traces: true, heat: true };
const frameTimes = [];
const partTimes = { scene: [], traces: [], heatmap: [] };
// Read by `make bench`: the time each drawn frame took, and each canvas's
// share of it, in milliseconds.
window.contactEkf = { frameTimes, partTimes };
/** Run `f`, noting its time under `part`. */
function timed(part, f) {
  const t0 = performance.now();
  f();
  const list = partTimes[part];
  list.push(performance.now() - t0);
  if (list.length > 2000) list.splice(0, 1000);
}

const canvases = { scene: $('scene'), traces: $('traces'), heatmap: $('heatmap') };

// ------------------------------------------------------------------- display
// Projector mode and the text size, kept across visits; `?projector` in the
// address turns projector mode on.
const TEXT_STEPS = [0.85, 1, 1.15, 1.3, 1.5, 1.75, 2];
const display = { projector: false, text: 1 };
const stored = (key) => { try { return localStorage.getItem(`contact-ekf-${key}`); } catch { return null; } };
const store = (key, value) => { try { localStorage.setItem(`contact-ekf-${key}`, value); } catch { /* private mode: not kept */ } };

/** How the charts are drawn: device pixels, text and line sizes, colours.
 *  Projector text is 1.4× the normal, so the 13 px of a tick label becomes 18 px. */
function look(scale = window.devicePixelRatio || 1) {
  const p = display.projector;
  return { scale, text: display.text * (p ? 1.4 : 1), line: p ? 1.8 : 1, contrast: p };
}

function applyDisplay() {
  document.documentElement.classList.toggle('projector', display.projector);
  document.documentElement.style.setProperty('--text-scale', String(display.text));
  $('projector').setAttribute('aria-pressed', String(display.projector));
  $('text-smaller').disabled = display.text <= TEXT_STEPS[0];
  $('text-larger').disabled = display.text >= TEXT_STEPS[TEXT_STEPS.length - 1];
  store('projector', display.projector ? '1' : '0');
  store('text', String(display.text));
  fitCanvases();
  drawHistogram();
  if (snap) updateRace(snap);
}

function textSize(by) {
  const i = TEXT_STEPS.indexOf(display.text);
  display.text = TEXT_STEPS[Math.max(0, Math.min(TEXT_STEPS.length - 1, (i < 0 ? 1 : i) + by))];
  applyDisplay();
}

function showError(message) {
  $('status-error').textContent = message;
}

/** The module trapped or panicked: nothing more can be done but reload. */
let broken = false;
function checkBroken(err) {
  if (broken || !(err instanceof WebAssembly.RuntimeError || hasPanicked())) return false;
  broken = true;
  const why = panicMessage() ?? (err && err.message) ?? 'a fault';
  showError(`The estimator stopped working (${why}). Please reload the page; the last link copied replays the run.`);
  document.body.dataset.broken = 'true';
  return true;
}

/** Run a call on the app; an error is shown and the app stays as it was.
 *  The message stays until the next action clears it. */
function attempt(f) {
  if (broken) return { ok: false };
  try {
    return { ok: true, result: f() };
  } catch (err) {
    if (!checkBroken(err)) showError(err && err.message ? err.message : String(err));
    return { ok: false };
  }
}

function pose(values) {
  return {
    alpha: values.alpha_deg * DEG,
    beta: values.beta_deg * DEG,
    gamma: values.gamma_deg * DEG,
    y: values.y,
    z: values.z,
    F: values.force,
    r: snap.r,
    l: snap.l,
  };
}
const truthPose = () => pose(snap.truth ?? snap.estimate);
const ghostPose = () => pose(snap.estimate);

// ------------------------------------------------------------------ status
// Every word here comes from the app's snapshot; this only puts it on the page.

function updateStates(s) {
  // A narrow strip breaks a value before its "±", never inside it.
  const value = (text) => {
    const [x, sd] = text.split(' ± ');
    return sd === undefined ? text : [el('span', {}, x), ' ', el('span', {}, `± ${sd}`)];
  };
  $('states').replaceChildren(...s.states.map((row) =>
    el('li', { dataset: { status: row.standing } },
      el('span', { class: 'sym' }, row.symbol), ' ', el('span', { class: 'value' }, ...[value(row.value)].flat()), ' ', el('span', { class: 'status' }, row.label))));
  $('candidates').textContent = s.candidates;
  const c = s.consistency;
  $('consistency').textContent = c ? c.text : '';
  $('consistency').title = c ? c.detail : '';
  $('consistency').dataset.consistent = String(c ? c.consistent : true);
}

/** Race the filters, or stop; the app keeps the race across resets and settings. */
const race = { on: false };
/** The filters, as the catalogue's Filter setting lists them. */
const filterChoices = () => names.settings.find((x) => x.name === 'filter').choices;
function toggleRace() {
  race.on = !race.on;
  app.set_race(race.on ? filterChoices().map((c) => c.name) : []);
  refresh();
}

/** A χ² check as the legend prints it: "3.01 ✓". */
const check = (c) => `${c.value.toFixed(2)} ${c.within ? '✓' : '✗'}`;

/** The race's legend: each filter's line and its NIS (and NEES, with a
 *  truth); the 95% bands, the same for all of them, once at the end. */
function updateRace(s) {
  $('race').setAttribute('aria-pressed', String(race.on));
  $('race-legend').hidden = !race.on;
  // The run's own NIS and NEES are the legend's first line while it races.
  $('consistency').hidden = race.on;
  if (!race.on) return;
  if (s.race.length === 0) { app.set_race(filterChoices().map((c) => c.name)); return; }
  const colour = (r) => r.colour[display.projector ? 1 : 0];
  const rows = s.race.map((r) => {
    const line = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
    line.setAttribute('viewBox', '0 0 40 8');
    line.setAttribute('aria-hidden', 'true');
    const path = document.createElementNS('http://www.w3.org/2000/svg', 'line');
    for (const [k, v] of Object.entries({ x1: 0, y1: 4, x2: 40, y2: 4, stroke: colour(r), 'stroke-width': r.dash ? 2.5 : 3 })) path.setAttribute(k, v);
    if (r.dash) path.setAttribute('stroke-dasharray', r.dash.join(' '));
    line.append(path);
    const facts = r.stopped ? ['stopped'] : [r.nis ? check(r.nis) : '–', r.nees ? check(r.nees) : null];
    return el('li', { title: `${r.label}: ${r.stopped ?? `α ${r.alpha}`}`, dataset: { filter: r.filter, consistent: String(!r.stopped && (!r.nis || r.nis.within) && (!r.nees || r.nees.within)) } },
      line, el('strong', {}, r.short), ' ', facts.filter(Boolean).join(' · '));
  });
  // What the numbers are, and their 95% bands (the same samples, so the same for all).
  const own = s.race[0];
  const bands = own.nis ? ` (${own.nis.low.toFixed(2)}–${own.nis.high.toFixed(2)}${own.nees ? ` · ≤ ${own.nees.high.toFixed(2)}` : ''})` : ' after contact 1';
  rows.unshift(el('li', { class: 'bands' }, own.nees || !own.nis ? 'NIS · NEES' : 'NIS', el('span', { class: 'range' }, bands), ':'));
  const text = `${display.projector}|${rows.map((li) => li.textContent + li.title).join('|')}`;
  if ($('race-legend').dataset.text !== text) {
    $('race-legend').dataset.text = text;
    $('race-legend').title = rows[0].textContent;
    $('race-legend').replaceChildren(...rows);
  }
}

function updateControls(s) {
  $('next').disabled = !s.can_next;
  for (const m of s.moves) {
    const b = $(`move-${m.key}`);
    b.dataset.excites = String(m.excites);
    b.disabled = m.change === null;
    b.querySelector('.gain').textContent = m.gain;
    const why = s.moves_note ? ` (${s.moves_note})` : '';
    b.setAttribute('aria-description', m.description + why);
    b.title = `${m.description}${why} — key ${names.moves.find((n) => n.key === m.key).shortcut}`;
  }
  for (const option of $('combined').options) {
    const o = s.combined.find((c) => c.key === option.value);
    option.textContent = o.label;
    option.disabled = o.change === null;
  }
  $('move-combined').disabled = s.combined.every((c) => c.change === null);
  $('moves-note').textContent = s.moves_note ?? '';
  $('step').disabled = !s.can_step;
  $('back').disabled = !s.can_step_back;
  $('undo').disabled = !s.can_undo;
  $('play').textContent = player.playing ? 'Pause' : 'Play';
}

/** Each canvas's description, kept current for screen readers. */
function updateDescriptions(s) {
  // The ellipse views describe themselves as they draw.
  const heat = SHAPES[view.heat] ? [] : [['heatmap', s.descriptions.heatmap]];
  const traces = figure.per ? `${figureName(shownFigure())}, on its own axes. ${s.descriptions.traces}` : s.descriptions.traces;
  for (const [id, text] of [['scene', s.descriptions.scene], ['traces', traces], ...heat]) {
    if (canvases[id].getAttribute('aria-label') !== text) canvases[id].setAttribute('aria-label', text);
  }
}

function updateStatus() {
  $('status-main').textContent = snap.status.main;
  $('status-detail').textContent = snap.status.detail;
  $('status').dataset.identified = String(snap.identified);
  // Screen readers hear what a contact taught, once it is done, not every
  // sample's count while it is filtered.
  const news = snap.filtering ? null : `${snap.status.main}. ${snap.status.detail}`;
  if (news !== null && $('announce').textContent !== news) $('announce').textContent = news;
}

/** Four significant digits, the minus sign as people write it. */
function num(v) {
  const a = Math.abs(v);
  const text = v === 0 ? '0' : a >= 1e-3 && a < 1e4 ? v.toFixed(Math.max(0, Math.min(6, 3 - Math.floor(Math.log10(a))))) : v.toExponential(2);
  return text.replace('-', '−');
}

/** The information ledger, from each contact's `information`: the drop in
 *  log det P, and each state's σ before → after, ✓ where it came within
 *  its tolerance. */
function showLedger(entries) {
  const states = names.states;
  $('ledger').tHead.replaceChildren(el('tr', {}, ...['contact', 'move', 'log det P drop (nats)',
    ...states.map((k) => `σ ${k.symbol} (${k.display_unit})`)].map((h) => el('th', { scope: 'col' }, h))));
  $('ledger').tBodies[0].replaceChildren(...entries.map((c) => {
    const info = c.result.information;
    // std in the API's units: the unit on screen (N, °), else SI (m), which to_display converts.
    const shown = (k, v) => num(v * (k.unit === k.display_unit ? 1 : k.to_display));
    return el('tr', {}, el('th', { scope: 'row' }, String(c.result.index)),
      el('td', {}, c.result.move === null ? 'first contact' : c.title.split(' — ')[1]),
      el('td', {}, info.nats === null ? '—' : `+${info.nats.toFixed(1)}`.replace('+-', '−')),
      ...states.map((k) => {
        const at = info.crossed_at[k.key];
        const mark = at !== null ? ` ✓ at sample ${at}` : c.result.determined[k.key] ? ' ✓' : '';
        return el('td', {}, `${shown(k, info.std_before[k.key])} → ${shown(k, info.std_after[k.key])}${mark}`);
      }));
  }));
}

function updateLog() {
  const entries = app.log();
  shownContacts = entries.length;
  showLedger(entries);
  $('log').replaceChildren(...entries.map((c) => el('li', {},
    el('h3', {}, c.title),
    el('p', { class: 'reason' }, c.reason),
    el('div', { class: 'table-box', tabindex: 0, role: 'region', 'aria-label': `Contact ${c.result.index}: estimates, σ and status` }, el('table', {},
      el('thead', {}, el('tr', {}, ...c.header.map((h, i) => (i === 0 ? el('td', {}) : el('th', { scope: 'col' }, h))))),
      el('tbody', {}, ...c.rows.map((r) => el('tr', {}, el('th', { scope: 'row' }, r[0]), ...r.slice(1).map((v) => el('td', {}, v))))))),
    el('pre', { tabindex: 0, role: 'region', 'aria-label': `P after contact ${c.result.index}` }, c.p_text),
    el('p', {}, c.notes),
    el('p', { class: 'checks' }, c.checks))));
}

/** Read the app's state and mark what needs redrawing. */
function refresh() {
  snap = app.state();
  if (snap.contacts_done !== shownContacts) updateLog();
  updateStatus();
  updateStates(snap);
  updateRace(snap);
  updateControls(snap);
  updateFigures();
  updateDescriptions(snap);
  updateInside();
  dirty.scene = dirty.traces = dirty.heat = true;
}

// -------------------------------------------------------- inside one sample
// The sample's equations with their numbers, from the app; it follows the
// sample being filtered, or shows the one the slider picks.

const inside = { open: false, at: null };

/** The slider's position of (contact, sample), and back, over the samples made so far. */
function scrubRange() {
  const made = app.samples_made();
  return { made, total: made.reduce((a, b) => a + b, 0) };
}
function atPosition(made, position) {
  let left = position;
  for (const [i, n] of made.entries()) {
    if (left <= n) return [i + 1, left];
    left -= n;
  }
  return [made.length, made.at(-1)];
}

/** The matrices of a sample, named, in the units on screen or SI. */
function insideMatrices(e, f, si) {
  const states = names.states.map((k) => k.symbol);
  const { channels } = names;
  const units = si ? 'SI' : 'N, °, mm';
  return [
    ['H = ∂h/∂x at x̂⁻', `N or N·m per ${units}`, channels, states, (c, i) => e.H[c][i] / f[i]],
    ['S = H P⁻ Hᵀ + R', 'N², (N·m)²', channels, channels, (a, b) => e.S[a][b]],
    ['K = P⁻ Hᵀ S⁻¹', `${units} per N or N·m`, states, channels, (i, c) => e.K[i][c] * f[i]],
    ['P⁻', `products of ${units}`, states, states, (i, j) => e.P_prior[i][j] * f[i] * f[j]],
    ['P⁺', `products of ${units}`, states, states, (i, j) => e.P_post[i][j] * f[i] * f[j]],
  ];
}

function updateInside() {
  if (!inside.open) return;
  const { made, total } = scrubRange();
  const at = inside.at ?? atPosition(made, total);
  const shown = attempt(() => app.explain(at[0], at[1]));
  if (!shown.ok) return;
  const e = shown.result;
  const si = $('inside-si').checked;
  const f = names.states.map((k) => (si ? 1 : k.to_display));
  const unit = names.states.map((k) => (si ? k.si_unit : k.display_unit));
  const of = at[0] === snap.contact ? snap.samples : made[at[0] - 1];
  const title = `Contact ${e.contact} · sample ${e.sample} of ${of}`;
  $('scrub').max = String(Math.max(1, total));
  $('scrub').value = String(made.slice(0, at[0] - 1).reduce((a, b) => a + b, 0) + at[1]);
  $('scrub').setAttribute('aria-valuetext', title);
  $('follow').setAttribute('aria-pressed', String(inside.at === null));
  $('inside-title').textContent = `Inside one sample: ${title}${inside.at === null && snap.filtering ? ', next to filter' : ''}`;
  // The settings form holds the P update in use.
  $('inside-form').textContent = document.querySelector('[name="covariance_update"]').value === 'standard'
    ? 'P⁺ = (I − K H) P⁻ (the paper’s eq. 5)' : 'P⁺ = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ (Joseph form)';
  $('inside-channels').tBodies[0].replaceChildren(...names.channels.map((c, i) =>
    el('tr', { dataset: { informs: String(e.H[i].some((v) => v !== 0)) } }, el('th', { scope: 'row' }, `${c} (${c.startsWith('F') ? 'N' : 'N·m'})`),
      el('td', {}, num(e.z[i])), el('td', {}, num(e.h[i])), el('td', {}, num(e.innovation[i])), el('td', {}, num(e.S[i][i])))));
  $('inside-states').tBodies[0].replaceChildren(...names.states.map((k, i) => {
    const [sd0, sd1] = [Math.sqrt(Math.max(0, e.P_prior[i][i])), Math.sqrt(Math.max(0, e.P_post[i][i]))];
    const moved = e.x_post[i] - e.x_prior[i];
    return el('tr', {}, el('th', { scope: 'row' }, `${k.symbol} (${unit[i]})`), el('td', {}, `${num(e.x_prior[i] * f[i])} ± ${num(sd0 * f[i])}`),
      el('td', { class: 'moved', dataset: { big: String(sd0 > 0 && Math.abs(moved) >= 0.01 * sd0) } }, `${moved > 0 ? '+' : ''}${num(moved * f[i])}`),
      el('td', {}, `${num(e.x_post[i] * f[i])} ± ${num(sd1 * f[i])}`));
  }));
  $('inside-nis').textContent = `NIS = νᵀ S⁻¹ ν = ${num(e.nis)} (its mean is 6, one per channel)`;
  if ($('inside-matrices').parentElement.open) {
    $('inside-matrices').replaceChildren(...insideMatrices(e, f, si).flatMap(([name, units, rows, columns, at]) => [
      el('p', { class: 'matrix-name' }, `${name} (${units})`),
      el('div', { class: 'table-box', tabindex: 0, role: 'region', 'aria-label': name }, el('table', {},
        el('thead', {}, el('tr', {}, el('td', {}), ...columns.map((c) => el('th', { scope: 'col' }, c)))),
        el('tbody', {}, ...rows.map((r, i) => el('tr', {}, el('th', { scope: 'row' }, r), ...columns.map((_, j) => el('td', {}, num(at(i, j))))))))),
    ]));
  }
}

function toggleInside() {
  inside.open = !inside.open;
  $('inside').hidden = !inside.open;
  $('inside-open').setAttribute('aria-pressed', String(inside.open));
  updateInside();
  fitCanvases();
}
$('inside-si').addEventListener('change', updateInside);
$('inside-matrices').parentElement.addEventListener('toggle', updateInside);
$('scrub').addEventListener('input', () => {
  const { made } = scrubRange();
  inside.at = atPosition(made, Number($('scrub').value));
  updateInside();
});
$('follow').addEventListener('click', () => { inside.at = null; updateInside(); });

// ---------------------------------------------------------------- settings
// Built from the catalogue: one labelled input per setting, its error beside it.

function buildSettings() {
  for (const setting of names.settings) {
    const unit = setting.unit ? ` (${setting.unit})` : '';
    // The full label names the input for screen readers; the short one is printed.
    const named = { name: setting.name, form: 'settings', 'aria-label': setting.short === setting.label ? null : setting.label + unit };
    const error = el('span', { class: 'error', role: 'alert' });
    let input;
    if (setting.kind === 'choice') {
      input = el('select', named, ...setting.choices.map((c) => el('option', { value: c.name, title: c.description }, c.label)));
    } else {
      input = el('input', { ...named, inputmode: setting.kind === 'whole' ? 'numeric' : 'decimal', size: 5 });
    }
    const field = el('label', {}, `${setting.short}${unit} `, input, error);
    const home = setting.name === 'strategy' ? $('strategy-setting') : setting.group === 'setup' ? $('setup-settings') : $('settings');
    home.append(field);
  }
}

/** Every input of the settings form, wherever it sits on the page. */
const settingInputs = () => [...document.querySelectorAll('[form="settings"]')];

function fillSettings() {
  const values = app.settings();
  for (const input of settingInputs()) {
    const value = values[input.name];
    input.value = value === null ? '' : value;
    input.disabled = value === null; // recorded data has no simulated noise or sample count
    input.removeAttribute('aria-invalid');
    input.parentElement.querySelector('.error').textContent = '';
  }
}

function settingChanged(event) {
  const input = event.target;
  if (!input.name || input.form !== $('settings')) return;
  const error = input.parentElement.querySelector('.error');
  if (broken) return;
  try {
    app.set_setting(input.name, input.value);
    error.textContent = '';
    input.removeAttribute('aria-invalid');
    startScenario();
  } catch (err) {
    if (checkBroken(err)) return;
    // The error's path names the setting at fault.
    const at = settingInputs().find((i) => i.name === err.path) ?? input;
    at.parentElement.querySelector('.error').textContent = err.message;
    at.setAttribute('aria-invalid', 'true');
  }
}
document.addEventListener('change', settingChanged);
$('settings').addEventListener('submit', (event) => event.preventDefault());

// ------------------------------------------------------------------ player

/** Whether the reader asked for less motion: moves then jump instead of swinging over. */
const reducedMotion = window.matchMedia('(prefers-reduced-motion: reduce)');

function animationMs() {
  if (reducedMotion.matches) return 0;
  return Math.max(150, Math.min(900, 900 * 200 / player.speed));
}

/** Make the next contact: the strategy's choice, a move button's
 *  (`turn`, `tilt`, `reverse`), or the combined move chosen. */
function makeContact(kind) {
  const from = { truth: truthPose(), ghost: ghostPose() };
  const outcome = attempt(() => {
    if (kind === 'next') return app.next_contact();
    const option = kind === 'combined' ? snap.combined.find((c) => c.key === $('combined').value) : snap.moves.find((m) => m.key === kind);
    if (!option || option.change === null) return false;
    app.apply_move(option.change);
    return true;
  });
  refresh();
  if (!outcome.ok || !outcome.result) return;
  const duration = animationMs();
  player.anim = duration > 0 ? { from, start: performance.now(), duration, label: snap.doing ?? '' } : null;
  dirty.scene = true;
  player.carry = 0;
  player.waitUntil = 0;
}

/** After a new scenario: a scripted one plays through by itself. */
function startScenario() {
  player.playing = true;
  player.anim = null;
  player.carry = 0;
  player.waitUntil = 0;
  shownContacts = -1;
  fillSettings();
  refresh();
  player.auto = snap.auto_play;
}

function setSpeed(v) {
  player.speed = Math.round(10 * Math.pow(500, v / 100));
  $('speed-value').textContent = `${player.speed}/s`;
  $('speed').setAttribute('aria-valuetext', `${player.speed} samples per second`);
}

function frame(now) {
  const t0 = performance.now();
  const dt = player.last ? Math.min(0.1, (now - player.last) / 1000) : 0;
  player.last = now;
  if (player.anim) {
    dirty.scene = true;
  } else if (player.playing && snap.filtering) {
    player.carry += player.speed * dt;
    const n = Math.floor(player.carry);
    if (n > 0) {
      player.carry -= n;
      attempt(() => app.step(n));
      refresh();
    }
  } else if (player.playing && player.auto && snap.can_next) {
    if (!player.waitUntil) player.waitUntil = now + animationMs();
    else if (now >= player.waitUntil) makeContact('next');
  }
  const drew = draw(now);
  if (drew) {
    frameTimes.push(performance.now() - t0);
    if (frameTimes.length > 2000) frameTimes.splice(0, 1000);
  }
  requestAnimationFrame(frame);
}

function draw(now) {
  const dpr = window.devicePixelRatio || 1;
  let drew = false;
  if (dirty.scene) {
    let truth = truthPose();
    let ghost = ghostPose();
    let caption = snap.caption;
    if (player.anim) {
      const t = Math.min(1, (now - player.anim.start) / player.anim.duration);
      const eased = t < 0.5 ? 2 * t * t : 1 - Math.pow(-2 * t + 2, 2) / 2;
      truth = blend(player.anim.from.truth, truth, eased);
      ghost = blend(player.anim.from.ghost, ghost, eased);
      caption = player.anim.label;
      if (t >= 1) player.anim = null;
    }
    if ($('scene-caption').textContent !== caption) $('scene-caption').textContent = caption;
    timed('scene', () => drawScene(canvases.scene.getContext('2d'), look(dpr), truth, view.ghost && snap.truth ? ghost : null));
    dirty.scene = Boolean(player.anim);
    drew = true;
  }
  if (dirty.traces) {
    timed('traces', () => attempt(() => app.draw_traces(canvases.traces, look(dpr), figure.per ? shownFigure() : null)));
    dirty.traces = false;
    drew = true;
  }
  if (dirty.heat && !inside.open) {
    timed('heatmap', () => drawHeat(canvases.heatmap, look(dpr)));
    dirty.heat = false;
    drew = true;
  }
  return drew;
}

/** The heat panel's canvas in its view: P as a heatmap (drawn in Rust), or
 * its 2σ ellipses or ellipsoid (uncertainty.js), which also say in words
 * what they show. */
function drawHeat(canvas, lk) {
  const shape = SHAPES[view.heat];
  if (!shape) return attempt(() => app.draw_heatmap(canvas, view.heat, lk));
  const r = attempt(() => app.uncertainty(view.pair[0], view.pair[1]));
  if (!r.ok) return r;
  shape(canvas.getContext('2d'), lk, r.result, names.states);
  if (canvas === canvases.heatmap) {
    const text = view.heat === 'ellipse' ? describeEllipses(r.result, names.states) : describeEllipsoid(r.result);
    if (canvas.getAttribute('aria-label') !== text) canvas.setAttribute('aria-label', text);
  }
  return r;
}

/** The contact the per-contact view shows: the chosen one, else the current. */
function shownFigure() {
  const n = snap ? Math.max(1, snap.contact) : 1;
  return Math.min(figure.contact ?? n, n);
}

/** "Fig. 7" while a preset plays the paper's sequence, else "Contact 3". */
function figureName(k) {
  return k <= snap.figures_numbered ? `Fig. ${snap.first_figure + k - 1}` : `Contact ${k}`;
}

/** Whole run or per contact; the figure's place among the contacts. */
function updateFigures() {
  $('per-contact').setAttribute('aria-pressed', String(figure.per));
  $('figure-nav').hidden = !figure.per;
  if (!figure.per || !snap) return;
  const k = shownFigure();
  const n = snap.contact;
  const text = `${figureName(k)} · ${k} of ${n}`;
  if ($('figure-which').textContent !== text) $('figure-which').textContent = text;
  $('figure-prev').disabled = k <= 1;
  $('figure-next').disabled = k >= n;
}

/** Show the contact `delta` before or after the one shown; the last follows the run. */
function moveFigure(delta) {
  if (!figure.per) return;
  const n = snap.contact;
  const k = Math.max(1, Math.min(n, shownFigure() + delta));
  figure.contact = k === n ? null : k;
  updateFigures();
  updateDescriptions(snap);
  dirty.traces = true;
}

function togglePerContact() {
  figure.per = !figure.per;
  figure.contact = null;
  updateFigures();
  updateDescriptions(snap);
  dirty.traces = true;
}

function fitCanvases() {
  const dpr = window.devicePixelRatio || 1;
  for (const c of Object.values(canvases)) {
    const box = c.parentElement.getBoundingClientRect();
    const w = Math.max(1, Math.round(box.width * dpr));
    const h = Math.max(1, Math.round(box.height * dpr));
    if (c.width !== w || c.height !== h) {
      c.width = w;
      c.height = h;
    }
  }
  dirty.scene = dirty.traces = dirty.heat = true;
  // A resized canvas is blank: draw it before this frame is painted, not in the next.
  if (snap) draw(performance.now());
}

// ---------------------------------------------------------------- controls

function setView(name) {
  view.heat = name;
  for (const b of $('views').querySelectorAll('button')) b.setAttribute('aria-pressed', String(b.dataset.view === name));
  $('pair-box').hidden = name !== 'ellipse';
  // The 3-D view turns with the arrow keys while its canvas has the focus.
  if (name === 'ellipsoid') canvases.heatmap.tabIndex = 0;
  else canvases.heatmap.removeAttribute('tabindex');
  if (snap && !SHAPES[name]) updateDescriptions(snap);
  dirty.heat = true;
}

/** Turn the 3-D view by (dyaw, dpitch) radians; the pitch stays within ±85°. */
function turnOrbit(dyaw, dpitch) {
  orbit.yaw += dyaw;
  orbit.pitch = Math.max(-1.48, Math.min(1.48, orbit.pitch + dpitch));
  dirty.heat = true;
}
{
  const c = canvases.heatmap;
  let drag = null;
  c.addEventListener('pointerdown', (event) => {
    if (view.heat !== 'ellipsoid') return;
    drag = { x: event.clientX, y: event.clientY };
    c.setPointerCapture(event.pointerId);
  });
  c.addEventListener('pointermove', (event) => {
    if (!drag) return;
    turnOrbit((event.clientX - drag.x) * 0.01, (event.clientY - drag.y) * 0.01);
    drag = { x: event.clientX, y: event.clientY };
  });
  const end = () => { drag = null; };
  c.addEventListener('pointerup', end);
  c.addEventListener('pointercancel', end);
  const STEP = Math.PI / 18;
  const turns = { ArrowLeft: [-STEP, 0], ArrowRight: [STEP, 0], ArrowUp: [0, STEP], ArrowDown: [0, -STEP] };
  c.addEventListener('keydown', (event) => {
    if (view.heat !== 'ellipsoid') return;
    if (event.key === 'Home') Object.assign(orbit, ORBIT_HOME);
    else if (turns[event.key]) turnOrbit(...turns[event.key]);
    else return;
    event.preventDefault();
    dirty.heat = true;
  });
}

function togglePlay() {
  player.playing = !player.playing;
  player.waitUntil = 0;
  updateControls(snap);
}

function step() {
  if (!snap.filtering) return;
  player.playing = false;
  attempt(() => app.step(1));
  refresh();
}

/** Take back one sample (pausing), or the last contact: rebuilt from the seed and the moves. */
function takeBack(what) {
  if (what === 'sample' ? !snap.can_step_back : !snap.can_undo) return;
  player.playing = what !== 'sample' && player.playing;
  player.anim = null;
  player.waitUntil = 0;
  player.auto = false;
  if (attempt(() => (what === 'sample' ? app.step_back() : app.undo_contact())).ok) refresh();
}

function loadPreset(name) {
  if (attempt(() => app.load_preset(name)).ok) startScenario();
}

function setSpeedStep(by) {
  $('speed').value = String(Math.max(0, Math.min(100, Number($('speed').value) + by)));
  setSpeed(Number($('speed').value));
}

/** Back to the page as it opens: settings, strategy, seed, view, speed. */
function resetAll() {
  if (!attempt(() => app.reset_all()).ok) return;
  setView(names.views[0].name);
  $('speed').value = $('speed').defaultValue;
  setSpeed(Number($('speed').value));
  $('ghost').checked = true;
  view.ghost = true;
  startScenario();
}

async function fullscreen() {
  try {
    if (document.fullscreenElement) await document.exitFullscreen();
    else await document.documentElement.requestFullscreen();
  } catch (err) {
    showError(`Full screen is not available here (${err.message}).`);
  }
}

const actions = {
  next: () => makeContact('next'),
  turn: () => makeContact('turn'),
  tilt: () => makeContact('tilt'),
  reverse: () => makeContact('reverse'),
  combined: () => makeContact('combined'),
  undo: () => takeBack('contact'),
  play: togglePlay,
  step,
  back: () => takeBack('sample'),
  seq1: () => loadPreset('paper-seq1'),
  seq2: () => loadPreset('paper-seq2'),
  experiment: () => loadPreset('experiment'),
  randomise: () => attempt(() => app.randomise_truth()).ok && startScenario(),
  reset: () => attempt(() => app.reset()).ok && startScenario(),
  resetAll,
  help: () => ($('help').open ? $('help').close() : $('help').showModal()),
  paper: () => $('paper').showModal(),
  view: () => {
    const views = names.views.map((v) => v.name);
    setView(views[(views.indexOf(view.heat) + 1) % views.length]);
  },
  ghost: () => {
    $('ghost').checked = !$('ghost').checked;
    view.ghost = $('ghost').checked;
    dirty.scene = true;
  },
  faster: () => setSpeedStep(10),
  slower: () => setSpeedStep(-10),
  projector: () => { display.projector = !display.projector; applyDisplay(); },
  larger: () => textSize(1),
  smaller: () => textSize(-1),
  fullscreen,
  inside: toggleInside,
  perContact: togglePerContact,
  race: toggleRace,
  figurePrev: () => moveFigure(-1),
  figureNext: () => moveFigure(1),
  figurePng: () => {
    const k = shownFigure();
    const name = figureName(k).toLowerCase().replace(/[ .]+/g, '-');
    savePng(`contact-ekf-${name}.png`, 2.2, (c, lk) => attempt(() => app.draw_traces(c, lk, k)).ok);
  },
};

/** Every single-key shortcut: the key handler and the help dialog read this. */
const shortcuts = [
  [['n'], 'N', 'next', 'Next contact (the strategy picks)'],
  [['t'], 'T', 'turn', 'Turn 180°'],
  [['a'], 'A', 'tilt', 'Tilt α'],
  [['r'], 'R', 'reverse', 'Reverse sliding'],
  [['c'], 'C', 'combined', 'Make the combined move chosen'],
  [['u'], 'U', 'undo', 'Undo the last contact'],
  [[' '], 'Space', 'play', 'Pause / Play'],
  [['s'], 'S', 'step', 'Step one sample'],
  [['b'], 'B', 'back', 'Back one sample'],
  [['+', '='], '+ / −', 'faster', 'Faster / slower'],
  [['-'], null, 'slower', null],
  [['1'], '1, 2, E', 'seq1', 'Paper sequence 1, 2, Experiment'],
  [['2'], null, 'seq2', null],
  [['e'], null, 'experiment', null],
  [['x'], 'X', 'randomise', 'Randomise truth'],
  [['0'], '0', 'reset', 'Reset: start again from the first contact'],
  [['v'], 'V', 'view', 'Next heatmap view'],
  [['g'], 'G', 'ghost', 'Show or hide the estimated pose'],
  [['p'], 'P', 'projector', 'Projector mode on or off'],
  [[']'], '[ / ]', 'larger', 'Smaller / larger text'],
  [['['], null, 'smaller', null],
  [['f'], 'F', 'fullscreen', 'Full screen'],
  [['i'], 'I', 'inside', 'Inside one sample: the equations with their numbers'],
  [['k'], 'K', 'race', 'Race the four filters on the same contacts and samples'],
  [['w'], 'W', 'perContact', 'Traces: the whole run, or each contact on its own axes (the paper\'s figures)'],
  [[','], ', / .', 'figurePrev', 'Per contact: the contact before / after'],
  [['.'], null, 'figureNext', null],
  [['?'], '?', 'help', 'This help'],
];
const keys = Object.fromEntries(shortcuts.flatMap(([ks, , action]) => ks.map((k) => [k, action])));

function buildHelp() {
  $('keys').replaceChildren(...shortcuts.filter(([, label]) => label).flatMap(([, label, , what]) => [el('dt', {}, label), el('dd', {}, what)]));
  $('shortcuts').checked = stored('shortcuts') !== 'off';
  const changed = () => {
    store('shortcuts', $('shortcuts').checked ? 'on' : 'off');
    $('keys').dataset.off = String(!$('shortcuts').checked);
  };
  $('shortcuts').addEventListener('change', changed);
  changed();
}

const buttons = {
  next: 'next', 'move-combined': 'combined', undo: 'undo', play: 'play', step: 'step', back: 'back',
  'preset-seq1': 'seq1', 'preset-seq2': 'seq2', 'preset-experiment': 'experiment', randomise: 'randomise',
  reset: 'reset', 'reset-all': 'resetAll', 'help-open': 'help', 'paper-open': 'paper', 'paper-notes': 'paper', projector: 'projector',
  'text-smaller': 'smaller', 'text-larger': 'larger', fullscreen: 'fullscreen', 'inside-open': 'inside',
  race: 'race', 'per-contact': 'perContact', 'figure-prev': 'figurePrev', 'figure-next': 'figureNext', 'figure-png': 'figurePng',
};
/** A person's action: the last action's error goes. */
function act(action) {
  showError('');
  actions[action]();
}
for (const [id, action] of Object.entries(buttons)) $(id).addEventListener('click', () => act(action));

/** The move buttons, the combined list and the heatmap views, from the catalogue. */
function buildControls() {
  $('moves').replaceChildren(...names.moves.map((m) => {
    const b = el('button', { type: 'button', id: `move-${m.key}`, class: 'move' }, m.label, el('span', { class: 'gain', 'aria-hidden': 'true' }));
    b.addEventListener('click', () => act(m.key));
    return b;
  }));
  $('combined').replaceChildren(...names.combined.map((c) => el('option', { value: c.key }, c.label)));
  // Every pair of states, y–z and α–β first.
  const pairs = [[4, 5], [1, 2]];
  for (let a = 0; a < names.states.length; a++) {
    for (let b = a + 1; b < names.states.length; b++) if (!pairs.some(([x, y]) => x === a && y === b)) pairs.push([a, b]);
  }
  $('pair').replaceChildren(...pairs.map(([a, b]) => el('option', { value: `${a},${b}` }, `${names.states[a].symbol} – ${names.states[b].symbol}`)));
  $('pair').addEventListener('change', () => {
    view.pair = $('pair').value.split(',').map(Number);
    dirty.heat = true;
  });
  $('views').replaceChildren(...names.views.map((v) => {
    const b = el('button', { type: 'button', dataset: { view: v.name }, 'aria-pressed': String(v.name === view.heat), title: v.description }, v.label);
    b.addEventListener('click', () => setView(v.name));
    return b;
  }));
  $('mc-strategies').append(...names.strategies.map((k) =>
    el('label', {}, el('input', { type: 'checkbox', value: k.name, checked: true }), ` ${k.name}`)));
  $('mc-filters').append(...filterChoices().map((f) =>
    el('label', { title: f.description }, el('input', { type: 'checkbox', value: f.name, checked: f.name === 'ekf' }), ` ${f.label}`)));
}
$('ghost').addEventListener('change', () => { view.ghost = $('ghost').checked; dirty.scene = true; });
$('speed').addEventListener('input', () => setSpeed(Number($('speed').value)));

/** Where a key is text being typed: text inputs and text areas keep every key. */
function typing(target) {
  if (target.tagName === 'TEXTAREA' || target.isContentEditable) return true;
  return target.tagName === 'INPUT' && !['checkbox', 'radio', 'range', 'button', 'file'].includes(target.type);
}

// The skip link moves the focus to the controls, already on the first
// screen: no scroll, and no fragment for the link reader to take for a run.
$('skip').addEventListener('click', (event) => {
  event.preventDefault();
  $('controls').focus();
});

/** Whether the focus came with Tab, not with a pointer. */
let keyboardFocus = false;
document.addEventListener('pointerdown', () => { keyboardFocus = false; }, true);

document.addEventListener('keydown', (event) => {
  if (event.key === 'Tab') keyboardFocus = true;
  if (event.ctrlKey || event.metaKey || event.altKey || typing(event.target)) return;
  if (!$('shortcuts').checked) return;
  // In a dialog, only ? (to close the help) is a shortcut.
  if (document.querySelector('dialog[open]') && !($('help').open && event.key === '?')) return;
  const action = keys[event.key.toLowerCase()];
  if (!action) return;
  // Space is Pause / Play whatever has the focus (Enter presses a focused
  // button); only a checkbox reached with Tab keeps it, to tick.
  if (event.key === ' ' && event.target.type === 'checkbox' && keyboardFocus) return;
  event.preventDefault();
  act(action);
});
// A list changed with the mouse lets the focus go, so that arrow keys do not
// change it again by accident.
document.addEventListener('change', (event) => {
  if (event.target.tagName === 'SELECT' && !keyboardFocus) event.target.blur();
});

// ------------------------------------------------------------- Monte Carlo

const mc = { workers: [], batch: null, pending: new Map(), handed: 0, chunk: 0, started: 0, config: null, csv: '', result: null };
/** One worker: the single-file page (make dist) carries it as a classic
 *  script, its blob: URL in `globalThis.contactEkfWorker`; served pages start
 *  www/montecarlo.js as a module. */
function startWorker() {
  if (globalThis.contactEkfWorker) return new Worker(globalThis.contactEkfWorker);
  return new Worker(new URL('./montecarlo.js', import.meta.url), { type: 'module' });
}
/** One worker a core, the page's thread left to the page. */
const DEFAULT_WORKERS = Math.max(1, (navigator.hardwareConcurrency || 2) - 1);
const MAX_WORKERS = 64;
$('mc-workers').value = String(DEFAULT_WORKERS);

function mcButtons(running) {
  $('mc-run').disabled = running;
  $('mc-cancel').disabled = !running;
  $('mc-export').disabled = running || !mc.csv;
}

/** The table as the batch prints it, in two lines a row: a filter under its
 *  strategy, a band under its value and verdict; an ANEES or a pooled NIS
 *  out of its band is marked. */
function mcTable(rows) {
  const cell = (text) => {
    const [, value, band, verdict] = text.match(/^(.*) \((.*)\) ([✓✗])$/) ?? [];
    if (!value) return el('td', {}, text);
    return el('td', { class: verdict === '✗' ? 'bad' : null }, `${value} ${verdict}`, el('span', { class: 'band' }, ` (${band})`));
  };
  $('mc-table').tBodies[0].replaceChildren(...rows.map(([name, ...cells]) => {
    const [strategy, filter] = name.split(' · ');
    const head = filter ? [strategy, el('span', { class: 'filter' }, ` · ${filter}`)] : [strategy];
    return el('tr', {}, el('th', { scope: 'row' }, ...head), ...cells.map(cell));
  }));
}

function drawHistogram() {
  if (!mc.result) return;
  const c = $('mc-histogram');
  const dpr = window.devicePixelRatio || 1;
  const box = c.parentElement.getBoundingClientRect();
  c.width = Math.max(1, Math.round(box.width * dpr));
  c.height = Math.max(1, Math.round(box.height * dpr));
  attempt(() => drawMonteCarlo(c, mc.result, look(dpr)));
}

/** Stop every worker and forget the batch; `message` goes in the status
 *  line, an error when `field` (the input at fault, or the button) is given.
 *  The results shown stay, as the last batch done. */
function stopMonteCarlo(message, field = null) {
  for (const w of mc.workers) w.terminate();
  mc.workers = [];
  mc.pending.clear();
  mc.batch?.free();
  mc.batch = null;
  $('mc-status').textContent = message;
  $('mc-status').dataset.error = String(field !== null);
  for (const id of ['mc-runs', 'mc-workers']) $(id).toggleAttribute('aria-invalid', field?.id === id);
  $('mc-results').dataset.stale = 'false';
  mcButtons(false);
}

const count = (n, one, many = `${one}s`) => `${n.toLocaleString('en')} ${n === 1 ? one : many}`;
const onWorkers = (n) => (n === 1 ? 'one worker' : `${n} workers`);

/** "1,470 of 3,000 runs": the runs recorded for every strategy and filter, of the batch's. */
function runsDone() {
  const rows = mc.batch.total() / mc.config.runs;
  return `${Math.floor(mc.batch.done() / rows).toLocaleString('en')} of ${count(mc.config.runs, 'run')}`;
}

function mcProgress() {
  $('mc-progress').max = mc.batch.total();
  $('mc-progress').value = mc.batch.done();
  $('mc-status').textContent = `${runsDone()} on ${onWorkers(mc.workers.length)}`;
}

/** Hand the next chunk of runs to a worker. */
function hand(worker) {
  const total = mc.batch.total();
  if (mc.handed >= total) return;
  worker.postMessage({ start: mc.handed, count: mc.chunk });
  mc.handed += mc.chunk;
}

/** Record the chunks that come next in run order; at the last, show the result. */
function recordChunks() {
  const batch = mc.batch;
  let done = batch.done();
  while (mc.pending.has(done)) {
    const chunk = mc.pending.get(done);
    mc.pending.delete(done);
    done = batch.record(chunk);
  }
  mcProgress();
  if (done < batch.total()) return;
  mc.result = batch.result();
  mc.csv = batch.csv();
  const table = batch.table();
  const seconds = (performance.now() - mc.started) / 1000;
  const workers = mc.workers.length;
  const distinct = (key) => new Set(mc.result.strategies.map((s) => s[key])).size;
  const what = `${count(mc.result.runs, 'run')} × ${count(distinct('strategy'), 'strategy', 'strategies')} × ${count(distinct('filter'), 'filter')}`;
  stopMonteCarlo(`Done: ${what} in ${seconds < 0.1 ? 'under 0.1' : seconds.toFixed(1)} s on ${onWorkers(workers)}.`);
  $('mc-shown').textContent = `The last batch done: ${what}.`;
  window.contactEkf.monteCarlo = { seconds, workers, fingerprint: mc.result.fingerprint, config: mc.config };
  $('mc-results').hidden = false;
  mcTable(table);
  drawHistogram();
}

function onWorker(worker, data) {
  if (!mc.workers.includes(worker)) return; // a message from a stopped batch
  if (data.type === 'error') {
    stopMonteCarlo(data.message, $('mc-run'));
    return;
  }
  if (data.type === 'outcomes') mc.pending.set(data.outcomes.start, data.outcomes);
  // Two chunks in flight, so a worker never waits for the page between them.
  hand(worker);
  if (data.type === 'ready') hand(worker);
  try {
    recordChunks();
  } catch (err) {
    stopMonteCarlo(checkBroken(err) ? '' : err.message, $('mc-run'));
  }
}

/** A whole number from 1 to `most` typed in `input`, or an error naming it. */
function wholeIn(input, label, most) {
  const text = input.value.trim();
  const n = Number(text);
  if (/^\d+$/.test(text) && n >= 1 && n <= most) return n;
  stopMonteCarlo(`${label} must be a whole number from 1 to ${most.toLocaleString('en')}, got "${text}".`, input);
  return null;
}

function runMonteCarlo() {
  const strategies = [...document.querySelectorAll('#mc-strategies input:checked')].map((i) => i.value);
  const filters = [...document.querySelectorAll('#mc-filters input:checked')].map((i) => i.value);
  const runs = wholeIn($('mc-runs'), 'Runs', names.limits.max_runs);
  const workers = runs === null ? null : wholeIn($('mc-workers'), 'Workers', MAX_WORKERS);
  if (workers === null) return;
  stopMonteCarlo('Starting…');
  const config = { ...app.scenario_config(), runs, strategies, filters };
  // The page's own batch checks the config and records what the workers make.
  try {
    mc.batch = new MonteCarlo(config);
  } catch (err) {
    stopMonteCarlo(checkBroken(err) ? '' : err.message, $('mc-run'));
    return;
  }
  const total = mc.batch.total();
  mc.chunk = Math.max(10, Math.min(200, Math.ceil(total / 200)));
  mc.handed = 0;
  mc.started = performance.now();
  mc.config = config;
  $('mc-results').dataset.stale = 'true';
  mcButtons(true);
  for (let i = 0; i < Math.min(workers, Math.ceil(total / mc.chunk)); i++) {
    const worker = startWorker();
    worker.onmessage = ({ data }) => onWorker(worker, data);
    worker.onerror = (event) => {
      if (mc.workers.includes(worker)) stopMonteCarlo(`A Monte Carlo worker failed: ${event.message}`);
    };
    worker.postMessage({ config, wasm: wasmModule() });
    mc.workers.push(worker);
  }
  mcProgress();
}

function cancelMonteCarlo() {
  if (mc.batch) stopMonteCarlo(`Cancelled after ${runsDone()}.`);
}

function exportCsv() {
  const url = URL.createObjectURL(new Blob([mc.csv], { type: 'text/csv' }));
  const a = document.createElement('a');
  a.href = url;
  a.download = 'contact-ekf-monte-carlo.csv';
  a.click();
  URL.revokeObjectURL(url);
}

$('mc-run').addEventListener('click', runMonteCarlo);
for (const id of ['mc-runs', 'mc-workers']) {
  $(id).addEventListener('keydown', (event) => { if (event.key === 'Enter' && !$('mc-run').disabled) runMonteCarlo(); });
}
$('mc-cancel').addEventListener('click', cancelMonteCarlo);
$('mc-export').addEventListener('click', exportCsv);
new ResizeObserver(drawHistogram).observe($('mc-histogram').parentElement);

// ------------------------------------------------------- data and exports

const imported = { contacts: [] }; // { rows, file }

function download(name, text, type) {
  const url = URL.createObjectURL(text instanceof Blob ? text : new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** The move that came before contact `index + 1`, and its tilt. */
function moveSelect(index) {
  const options = [...names.moves, ...names.combined].map((m) => el('option', { value: m.key }, m.label));
  return [
    el('select', { dataset: { contact: index }, 'aria-label': `Move before contact ${index + 1}` }, ...options), ' ',
    el('input', { dataset: { tilt: index }, value: '26', inputmode: 'decimal', 'aria-label': `Tilt before contact ${index + 1} (degrees)` }), ' °',
  ];
}

function showImport() {
  const table = $('import-table');
  table.hidden = imported.contacts.length === 0;
  $('import-run').hidden = imported.contacts.length === 0;
  table.tBodies[0].replaceChildren(...imported.contacts.map((c, i) => el('tr', {},
    el('td', {}, String(i + 1)), el('td', {}, String(c.rows.length)), el('td', {}, c.file),
    el('td', {}, ...(i === 0 ? ['first contact'] : moveSelect(i))))));
}

/** Read the chosen files in name order; one bad file refuses them all. */
async function importFiles(files) {
  $('import-error').textContent = '';
  imported.contacts = [];
  showImport();
  const sorted = [...files].sort((a, b) => a.name.localeCompare(b.name, 'en', { numeric: true }));
  const contacts = [];
  for (const file of sorted) {
    const limit = names.limits.max_file_bytes;
    if (file.size > limit) {
      $('import-error').textContent = `${file.name}: the file is ${(file.size / 1048576).toFixed(1)} MB, more than the ${limit / 1048576} MB this tool reads`;
      return;
    }
    try {
      for (const rows of parseWrenchCsv(await file.text())) contacts.push({ rows, file: file.name });
    } catch (err) {
      $('import-error').textContent = `${file.name}: ${err.message}`;
      return;
    }
  }
  imported.contacts = contacts;
  showImport();
}

function runImported() {
  const moves = imported.contacts.slice(1).map((_, k) => {
    const i = k + 1;
    const key = document.querySelector(`select[data-contact="${i}"]`).value;
    const tilt = Number(document.querySelector(`input[data-tilt="${i}"]`).value);
    const keys = names.combined.find((c) => c.key === key)?.moves ?? [key];
    const change = keys.map((n) => (n === 'tilt' ? { tilt_deg: tilt } : n));
    return change.length === 1 ? change[0] : change;
  });
  const measurements = imported.contacts.map((c) => c.rows);
  try {
    app.load_recorded({ measurements, moves });
    $('import-error').textContent = '';
    startScenario();
  } catch (err) {
    if (!checkBroken(err)) $('import-error').textContent = err.message;
  }
}

$('csv-files').addEventListener('change', (e) => importFiles(e.target.files));
$('drop').addEventListener('dragover', (e) => { e.preventDefault(); $('drop').dataset.over = 'true'; });
$('drop').addEventListener('dragleave', () => { $('drop').dataset.over = 'false'; });
$('drop').addEventListener('drop', (e) => {
  e.preventDefault();
  $('drop').dataset.over = 'false';
  importFiles(e.dataTransfer.files);
});
$('import-run').addEventListener('click', runImported);

/** An export: what goes wrong is said on the page, never thrown. */
function exporter(id, name, type, make) {
  $(id).addEventListener('click', () => {
    showError('');
    const made = attempt(make);
    if (made.ok) download(name, made.result, type);
  });
}
exporter('export-json', 'contact-ekf-result.json', 'application/json', () => JSON.stringify(app.result(), null, 2));
exporter('export-samples', 'contact-ekf-samples.csv', 'text/csv', () => app.readings_csv());
exporter('export-traces', 'contact-ekf-traces.csv', 'text/csv', () => app.traces_csv());
exporter('export-p', 'contact-ekf-covariance.csv', 'text/csv', () => app.covariance_csv());
/** `file`: a canvas redrawn at 1920×1080 by `draw(canvas, look)` with its
 *  text scaled by `scale`; `draw` says whether it drew. */
function savePng(file, scale, draw) {
  const c = document.createElement('canvas');
  c.width = 1920;
  c.height = 1080;
  if (draw(c, look(scale))) c.toBlob((blob) => blob && download(file, blob));
}
$('export-png').addEventListener('click', () => {
  showError('');
  const ghost = view.ghost && snap.truth ? ghostPose() : null;
  savePng('contact-ekf-scene.png', 2.2, (c, lk) => attempt(() => drawScene(c.getContext('2d'), lk, truthPose(), ghost)).ok);
  savePng('contact-ekf-traces.png', 2.2, (c, lk) => attempt(() => app.draw_traces(c, lk, figure.per ? shownFigure() : null)).ok);
  savePng('contact-ekf-heatmap.png', 2.6, (c, lk) => drawHeat(c, lk).ok);
});

// A link: #run=1&config=<JSON>&moves=<JSON>.
const LINK_VERSION = '1';

function linkFor(state) {
  const params = new URLSearchParams({
    run: LINK_VERSION, config: JSON.stringify(state.config), moves: JSON.stringify(state.moves), hand: JSON.stringify(state.by_hand),
  });
  return `${location.origin}${location.pathname}#${params}`;
}

$('share').addEventListener('click', async () => {
  const state = app.link_state();
  const link = linkFor(state);
  history.replaceState(null, '', link);
  $('share-link').value = link;
  $('share-link').select();
  let copied = false;
  try {
    await navigator.clipboard.writeText(link);
    copied = true;
  } catch { /* the link stays selected for copying by hand */ }
  showError(state.recorded ? 'The link holds the settings and moves, not the recorded data: import the files again to replay it.' : '');
  $('status-detail').textContent = copied ? 'Link copied.' : 'Link ready: copy it from the box.';
});

/** Open the run a link describes; what cannot be read is said and ignored. */
function openLink() {
  if (!location.hash) return;
  const params = new URLSearchParams(location.hash.slice(1));
  const fail = (why) => {
    showError(`The link was ignored (${why}); this is the default run.`);
    history.replaceState(null, '', location.pathname);
  };
  if (params.get('run') !== LINK_VERSION) return fail(params.has('run') ? `it was made by another version: run=${params.get('run')}` : 'it is not a link to a run');
  let config;
  let moves;
  let hand;
  try {
    config = JSON.parse(params.get('config') ?? '');
    moves = JSON.parse(params.get('moves') ?? '[]');
    hand = JSON.parse(params.get('hand') ?? '[]');
  } catch {
    return fail('its config or moves are not JSON');
  }
  try {
    app.replay(config, moves, hand);
  } catch (err) {
    return fail(err.message);
  }
  startScenario();
  player.auto = false;
}

// ------------------------------------------------------------------- start

/** The single-file page (make dist) compiles the .wasm it carries into
 *  `globalThis.contactEkfWasm`; served pages fetch it beside the script. */
const wasmModule = () => globalThis.contactEkfWasm;

async function start() {
  await init(wasmModule() ? { module_or_path: wasmModule() } : undefined);
  names = catalogue();
  buildSettings();
  buildControls();
  buildHelp();
  const asked = new URLSearchParams(location.search).get('projector');
  display.projector = asked !== null ? asked !== '0' : stored('projector') === '1';
  display.text = TEXT_STEPS.includes(Number(stored('text'))) ? Number(stored('text')) : 1;
  applyDisplay();
  app = new App();
  setSpeed(Number($('speed').value));
  startScenario();
  openLink();
  // A link pasted into this tab changes only the fragment: open it too.
  window.addEventListener('hashchange', openLink);
  const resized = new ResizeObserver(fitCanvases);
  for (const c of Object.values(canvases)) resized.observe(c.parentElement);
  fitCanvases();
  performance.mark('contact-ekf-ready');
  document.body.dataset.ready = 'true';
  requestAnimationFrame(frame);
}

start().catch((err) => showError(`The app could not start: ${err && err.message ? err.message : err}`));
